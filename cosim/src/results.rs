//! Recorded trajectories: rows of `time` plus one value per column, handed
//! to a [`RowSink`] as they are computed.
//!
//! Two sinks: [`Results`] keeps every row in memory (for callers that
//! analyse a run), [`CsvSink`] writes each row as it comes through a fixed
//! buffer, so a run's memory does not grow with its length; [`mat4::MatSink`]
//! streams them as a Dymola MAT v4 result file.

pub mod mat4;

use std::io::Write;
use std::path::Path;

use crate::error::{CosimError, Result};

/// One recorded value, in its variable's own type: integers stay integers
/// (FMI 3 Int64/UInt64 exactly), Float32 keeps its f32 (written in the
/// shortest form that reads back to it), booleans are written as 0/1,
/// strings quoted as CSV fields, binaries as hex.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Real(f64),
    Float32(f32),
    Int(i64),
    UInt(u64),
    Bool(bool),
    String(String),
    Binary(Vec<u8>),
}

impl Cell {
    /// The value as f64 (booleans 0/1; integers beyond 2^53 rounded;
    /// strings and binaries NaN).
    pub fn as_f64(&self) -> f64 {
        match *self {
            Cell::Real(x) => x,
            Cell::Float32(x) => f64::from(x),
            Cell::Int(i) => i as f64,
            Cell::UInt(u) => u as f64,
            Cell::Bool(b) => f64::from(u8::from(b)),
            Cell::String(_) | Cell::Binary(_) => f64::NAN,
        }
    }

    fn push_to(&self, buf: &mut String) {
        use std::fmt::Write as _;
        match self {
            Cell::Real(x) => push_number(buf, *x),
            Cell::Float32(x) => push_number32(buf, *x),
            Cell::Int(i) => {
                let _ = write!(buf, "{i}");
            }
            Cell::UInt(u) => {
                let _ = write!(buf, "{u}");
            }
            Cell::Bool(b) => buf.push(if *b { '1' } else { '0' }),
            Cell::String(s) => push_quoted(buf, s),
            Cell::Binary(b) => {
                for byte in b {
                    let _ = write!(buf, "{byte:02x}");
                }
            }
        }
    }
}

/// Where a run's rows go, one at a time.
pub trait RowSink {
    /// Called once, before the first row, with the value columns (after `time`).
    fn begin(&mut self, columns: &[String]) -> std::io::Result<()>;
    /// One communication point.
    fn write_row(&mut self, time: f64, values: &[Cell]) -> std::io::Result<()>;
    /// Called once after the last row (also after a failed run).
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Rows of `time` plus one value per column, kept in memory, stored flat.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Results {
    pub columns: Vec<String>,
    data: Vec<f64>,
}

/// [`Results`] reserves room for at most this many values up front; beyond,
/// it grows as rows come (a run's length says nothing about available memory).
const RESERVE_LIMIT: usize = 1 << 22;

impl Results {
    pub fn new(columns: Vec<String>) -> Results {
        Results {
            columns,
            data: Vec::new(),
        }
    }

    pub fn width(&self) -> usize {
        self.columns.len() + 1
    }

    pub fn rows(&self) -> usize {
        self.data.len() / self.width()
    }

    /// Reserves room for `rows` more rows (so recording does not reallocate),
    /// up to `RESERVE_LIMIT` values.
    pub fn reserve(&mut self, rows: usize) {
        let values = rows.saturating_mul(self.width()).min(RESERVE_LIMIT);
        self.data.reserve(values);
    }

    /// Row `i`: time then values.
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.width();
        &self.data[i * w..(i + 1) * w]
    }

    pub fn time(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.rows()).map(|i| self.row(i)[0])
    }

    /// The column named `name` as a vector.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.columns.iter().position(|n| n == name)? + 1;
        Some((0..self.rows()).map(|i| self.row(i)[c]).collect())
    }

    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let io = |e: std::io::Error| CosimError::File {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        self.write_to(&mut w).map_err(io)?;
        w.flush().map_err(io)
    }

    pub fn write_to(&self, w: &mut impl Write) -> std::io::Result<()> {
        write_header(w, &self.columns)?;
        let mut buf = String::new();
        for i in 0..self.rows() {
            buf.clear();
            for (j, v) in self.row(i).iter().enumerate() {
                if j > 0 {
                    buf.push(',');
                }
                push_number(&mut buf, *v);
            }
            buf.push('\n');
            w.write_all(buf.as_bytes())?;
        }
        Ok(())
    }
}

impl RowSink for Results {
    fn begin(&mut self, columns: &[String]) -> std::io::Result<()> {
        if self.columns.is_empty() {
            self.columns = columns.to_vec();
        }
        Ok(())
    }

    fn write_row(&mut self, time: f64, values: &[Cell]) -> std::io::Result<()> {
        self.data.push(time);
        self.data.extend(values.iter().map(|c| c.as_f64()));
        Ok(())
    }
}

/// Writes rows as CSV as they come, through a buffer of fixed size: memory
/// stays bounded whatever the run's length. Counts what it wrote, so a
/// failed run can say how far its file goes.
pub struct CsvSink<W: Write> {
    out: std::io::BufWriter<W>,
    line: String,
    rows: u64,
    last_time: Option<f64>,
}

impl<W: Write> CsvSink<W> {
    /// Buffers up to 256 kB before writing to `out`.
    pub fn new(out: W) -> CsvSink<W> {
        CsvSink::with_buffer(out, 1 << 18)
    }

    /// Buffers up to `bytes` before writing to `out`; 0 hands each row to
    /// `out` whole, as one write (for a writer that buffers by itself).
    pub fn with_buffer(out: W, bytes: usize) -> CsvSink<W> {
        CsvSink {
            out: std::io::BufWriter::with_capacity(bytes, out),
            line: String::with_capacity(256),
            rows: 0,
            last_time: None,
        }
    }

    /// Rows written so far (handed to the writer; flushed by [`RowSink::finish`]).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The time of the last row written.
    pub fn last_time(&self) -> Option<f64> {
        self.last_time
    }

    /// Flushes and returns the writer.
    pub fn into_inner(self) -> std::io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }
}

impl<W: Write> RowSink for CsvSink<W> {
    fn begin(&mut self, columns: &[String]) -> std::io::Result<()> {
        write_header(&mut self.out, columns)
    }

    fn write_row(&mut self, time: f64, values: &[Cell]) -> std::io::Result<()> {
        self.line.clear();
        push_number(&mut self.line, time);
        for v in values {
            self.line.push(',');
            v.push_to(&mut self.line);
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())?;
        self.rows += 1;
        self.last_time = Some(time);
        Ok(())
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

fn write_header(w: &mut impl Write, columns: &[String]) -> std::io::Result<()> {
    write!(w, "time")?;
    for c in columns {
        write!(w, ",{}", csv_field(c))?;
    }
    writeln!(w)
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        let mut out = String::with_capacity(s.len() + 2);
        push_quoted(&mut out, s);
        out
    } else {
        s.to_string()
    }
}

/// `s` as a quoted CSV field (RFC 4180: inner quotes doubled), whatever it holds.
fn push_quoted(buf: &mut String, s: &str) {
    buf.push('"');
    for c in s.chars() {
        if c == '"' {
            buf.push('"');
        }
        buf.push(c);
    }
    buf.push('"');
}

/// Shortest text that reads back to the same f32 (so 0.1f32 is `0.1`, not
/// its f64 expansion); exponent form as [`push_number`].
pub fn push_number32(buf: &mut String, v: f32) {
    use std::fmt::Write as _;
    let a = v.abs();
    if v == 0.0 || (1e-5..1e16).contains(&a) || !v.is_finite() {
        let _ = write!(buf, "{v}");
    } else {
        let _ = write!(buf, "{v:e}");
    }
}

/// Shortest text that reads back to the same f64; exponent form for very
/// large or small magnitudes.
pub fn push_number(buf: &mut String, v: f64) {
    use std::fmt::Write as _;
    let a = v.abs();
    if v == 0.0 || (1e-5..1e16).contains(&a) || !v.is_finite() {
        let _ = write!(buf, "{v}");
    } else {
        let _ = write!(buf, "{v:e}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_numbers() {
        let mut r = Results::new(vec!["a.x".into(), "b,y".into(), "c\rz".into()]);
        for v in [0.1 + 0.2, 1e-300, -3.0e20] {
            r.write_row(
                1.0,
                &[Cell::Real(v), Cell::Real(f64::NAN), Cell::Bool(true)],
            )
            .unwrap();
        }
        let mut out = Vec::new();
        r.write_to(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,a.x,\"b,y\",\"c\rz\"");
        let parsed: Vec<f64> = lines[1..]
            .iter()
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect();
        assert_eq!(parsed, vec![0.1 + 0.2, 1e-300, -3.0e20]);
    }

    #[test]
    fn the_csv_sink_writes_every_type_in_its_own_form() {
        let mut s = CsvSink::new(Vec::new());
        s.begin(&["f".into(), "s".into(), "b".into(), "e".into()])
            .unwrap();
        s.write_row(
            0.0,
            &[
                Cell::Float32(0.1),
                Cell::String("a,\"b\"\nc".into()),
                Cell::Binary(vec![0x00, 0xfe, 0x1a]),
                Cell::String(String::new()),
            ],
        )
        .unwrap();
        s.finish().unwrap();
        let text = String::from_utf8(s.into_inner().unwrap()).unwrap();
        assert_eq!(text, "time,f,s,b,e\n0,0.1,\"a,\"\"b\"\"\nc\",00fe1a,\"\"\n");
    }

    #[test]
    fn the_csv_sink_writes_integers_exactly() {
        let mut s = CsvSink::new(Vec::new());
        s.begin(&["i".into(), "u".into(), "b".into()]).unwrap();
        s.write_row(
            0.5,
            &[
                Cell::Int(9_007_199_254_740_993),
                Cell::UInt(u64::MAX),
                Cell::Bool(false),
            ],
        )
        .unwrap();
        s.finish().unwrap();
        assert_eq!((s.rows(), s.last_time()), (1, Some(0.5)));
        let text = String::from_utf8(s.into_inner().unwrap()).unwrap();
        assert_eq!(
            text,
            "time,i,u,b\n0.5,9007199254740993,18446744073709551615,0\n"
        );
    }
}
