//! Rows as a Dymola result file: MAT v4 matrices `Aclass`, `name`,
//! `description`, `dataInfo`, `data_1` and `data_2`, in the transposed
//! ("binTrans") layout, as Dymola and OpenModelica write them and DyMat,
//! scipy's `loadmat` and the Modelica tools read them.
//!
//! `data_2` holds one column per communication point (time, then each
//! recorded variable), and a MAT v4 matrix is stored column by column, so
//! each row of the run is appended as it is computed and memory stays
//! bounded. Only two numbers are unknown until the end: the number of
//! columns of `data_2` (its header) and the first and last time in
//! `data_1`; [`seal`] sets them from the file itself, so a file cut short
//! (a run that failed, was killed, or whose process crashed) is sealed the
//! same way, keeping every whole row.
//!
//! Values are stored as doubles: integers beyond 2^53 are rounded, as
//! Dymola's own files do (the CSV keeps them exact). String and Binary
//! columns have no place in `data_2`: a row holding one is refused, naming
//! the column.

use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom, Write};

use super::{Cell, RowSink};

/// MAT v4 type codes (`MOPT`, little-endian): double, int32, and uint8 text.
const DOUBLE: i32 = 0;
const INT32: i32 = 20;
const TEXT: i32 = 51;

/// The most columns a MAT v4 matrix can have (its dimensions are int32).
pub const MAX_ROWS: u64 = i32::MAX as u64;

fn header(out: &mut impl Write, kind: i32, rows: usize, cols: usize, name: &str) -> io::Result<()> {
    let dims = |n: usize| {
        i32::try_from(n).map_err(|_| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("matrix {name}: dimension {n} does not fit MAT v4 (int32)"),
            )
        })
    };
    for v in [kind, dims(rows)?, dims(cols)?, 0, dims(name.len() + 1)?] {
        out.write_all(&v.to_le_bytes())?;
    }
    out.write_all(name.as_bytes())?;
    out.write_all(&[0])
}

/// A text matrix with one string per column, padded with blanks.
fn text_columns(out: &mut impl Write, name: &str, strings: &[&str]) -> io::Result<()> {
    let rows = strings.iter().map(|s| s.len()).max().unwrap_or(0).max(1);
    header(out, TEXT, rows, strings.len(), name)?;
    for s in strings {
        out.write_all(s.as_bytes())?;
        out.write_all(&vec![b' '; rows - s.len()])?;
    }
    Ok(())
}

/// Writes rows as `data_2` columns; the file needs [`seal`] at the end.
pub struct MatSink<W: Write> {
    out: W,
    columns: Vec<String>,
    width: usize,
    row: Vec<u8>,
    rows: u64,
    last_time: Option<f64>,
}

impl<W: Write> MatSink<W> {
    /// Writes straight to `out`, one write per row (buffer `out` if it is
    /// a plain file).
    pub fn new(out: W) -> MatSink<W> {
        MatSink {
            out,
            columns: Vec::new(),
            width: 0,
            row: Vec::new(),
            rows: 0,
            last_time: None,
        }
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The time of the last row written.
    pub fn last_time(&self) -> Option<f64> {
        self.last_time
    }

    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<W: Write> RowSink for MatSink<W> {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.width = columns.len() + 1;
        self.columns = columns.to_vec();
        self.row = Vec::with_capacity(8 * self.width);
        let mut head = Vec::new();
        // Aclass: 4 rows of 11 characters, stored column by column.
        let lines = [
            b"Atrajectory",
            b"1.1        ",
            b"           ",
            b"binTrans   ",
        ];
        header(&mut head, TEXT, 4, 11, "Aclass")?;
        for c in 0..11 {
            for line in &lines {
                head.push(line[c]);
            }
        }
        let mut names = vec!["time"];
        names.extend(columns.iter().map(String::as_str));
        text_columns(&mut head, "name", &names)?;
        let mut descriptions = vec!["Time in [s]"];
        descriptions.extend(std::iter::repeat("").take(columns.len()));
        text_columns(&mut head, "description", &descriptions)?;
        // dataInfo, one column per variable: [matrix, column (1-based; 1 is
        // time), interpolation (0: linear), -1: not defined outside the time
        // range]; time is the abscissa (matrix 0).
        header(&mut head, INT32, 4, self.width, "dataInfo")?;
        for (k, info) in std::iter::once([0, 1, 0, -1])
            .chain((2..=self.width as i32).map(|c| [2, c, 0, -1]))
            .enumerate()
        {
            debug_assert!(k < self.width);
            for v in info {
                head.extend_from_slice(&v.to_le_bytes());
            }
        }
        // data_1: the time span only (no parameters recorded); set by seal.
        header(&mut head, DOUBLE, 1, 2, "data_1")?;
        for _ in 0..2 {
            head.extend_from_slice(&f64::NAN.to_le_bytes());
        }
        // data_2: `width` rows, one column per row of the run; the column
        // count is set by seal.
        header(&mut head, DOUBLE, self.width, 0, "data_2")?;
        self.out.write_all(&head)
    }

    fn write_row(&mut self, time: f64, values: &[Cell]) -> io::Result<()> {
        if self.rows >= MAX_ROWS {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("a MAT v4 result holds at most {MAX_ROWS} rows; write CSV for longer runs"),
            ));
        }
        self.row.clear();
        self.row.extend_from_slice(&time.to_le_bytes());
        for (i, v) in values.iter().enumerate() {
            if let Cell::String(_) | Cell::Binary(_) = v {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!(
                        "column {} is not a number: a MAT result holds numbers only; leave it out with --outputs or write CSV",
                        self.columns.get(i).map_or("?", String::as_str)
                    ),
                ));
            }
            self.row.extend_from_slice(&v.as_f64().to_le_bytes());
        }
        self.out.write_all(&self.row)?;
        self.rows += 1;
        self.last_time = Some(time);
        Ok(())
    }

    fn finish(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

fn invalid(what: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, what)
}

fn read_i32s<const N: usize>(f: &mut File) -> io::Result<[i32; N]> {
    let mut buf = [0u8; 4];
    let mut out = [0; N];
    for v in &mut out {
        f.read_exact(&mut buf)?;
        *v = i32::from_le_bytes(buf);
    }
    Ok(out)
}

/// Sets the row count of `data_2` and the time span of `data_1` from the
/// rows the file holds, dropping a partly written last row; returns the
/// number of rows and the time of the last one.
pub fn seal(file: &mut File) -> io::Result<(u64, Option<f64>)> {
    let len = file.metadata()?.len();
    file.seek(SeekFrom::Start(0))?;
    let mut data_1 = None;
    loop {
        let at = file.stream_position()?;
        let [kind, rows, cols, imag, name_len] = read_i32s::<5>(file)?;
        let mut name = vec![0u8; usize::try_from(name_len).unwrap_or(0)];
        file.read_exact(&mut name)?;
        let name = String::from_utf8_lossy(name.strip_suffix(&[0]).unwrap_or(&name)).into_owned();
        let size = match (kind / 10) % 10 {
            0 => 8,
            1 | 2 => 4,
            3 | 4 => 2,
            5 => 1,
            _ => {
                return Err(invalid(format!(
                    "matrix {name}: unknown MAT v4 type {kind}"
                )))
            }
        };
        let data = file.stream_position()?;
        let (rows, cols) = (rows.max(0) as u64, cols.max(0) as u64);
        match name.as_str() {
            "data_1" => {
                if kind != DOUBLE || rows < 1 || cols != 2 {
                    return Err(invalid(
                        "data_1 is not the 1-by-2 time span written by this program".into(),
                    ));
                }
                data_1 = Some((data, rows));
            }
            "data_2" => {
                let (start, rows1) =
                    data_1.ok_or_else(|| invalid("data_2 before data_1".into()))?;
                if kind != DOUBLE || imag != 0 || rows == 0 {
                    return Err(invalid("data_2 is not a real double matrix".into()));
                }
                let column = rows * 8;
                let count = len.saturating_sub(data) / column;
                let count = count.min(MAX_ROWS);
                file.set_len(data + count * column)?;
                file.seek(SeekFrom::Start(at + 8))?;
                file.write_all(&(count as i32).to_le_bytes())?;
                if count == 0 {
                    return Ok((0, None));
                }
                let mut time = |col: u64| -> io::Result<f64> {
                    let mut b = [0u8; 8];
                    file.seek(SeekFrom::Start(data + col * column))?;
                    file.read_exact(&mut b)?;
                    Ok(f64::from_le_bytes(b))
                };
                let (first, last) = (time(0)?, time(count - 1)?);
                // data_1 column-major: [first; p1; ...] then [last; p1; ...].
                file.seek(SeekFrom::Start(start))?;
                file.write_all(&first.to_le_bytes())?;
                file.seek(SeekFrom::Start(start + rows1 * 8))?;
                file.write_all(&last.to_le_bytes())?;
                return Ok((count, Some(last)));
            }
            _ => {}
        }
        let bytes = rows * cols * size * if imag != 0 { 2 } else { 1 };
        if data + bytes > len {
            return Err(invalid(format!(
                "matrix {name} runs past the end of the file"
            )));
        }
        file.seek(SeekFrom::Start(data + bytes))?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(bytes: &[u8]) -> Vec<(String, i32, usize, usize, Vec<u8>)> {
        let mut out = Vec::new();
        let mut p = 0;
        let i = |p: usize| i32::from_le_bytes(bytes[p..p + 4].try_into().unwrap());
        while p < bytes.len() {
            let (kind, rows, cols, name_len) = (
                i(p),
                i(p + 4) as usize,
                i(p + 8) as usize,
                i(p + 16) as usize,
            );
            let name = String::from_utf8(bytes[p + 20..p + 20 + name_len - 1].to_vec()).unwrap();
            p += 20 + name_len;
            let size = match kind {
                0 => 8,
                20 => 4,
                _ => 1,
            };
            let n = rows * cols * size;
            out.push((name, kind, rows, cols, bytes[p..p + n].to_vec()));
            p += n;
        }
        out
    }

    #[test]
    fn rows_stream_as_data_2_columns_and_seal_sets_the_count_and_span() {
        let path = std::env::temp_dir().join(format!("cosim_mat4_{}.mat", std::process::id()));
        let mut f = File::options()
            .create(true)
            .truncate(true)
            .read(true)
            .write(true)
            .open(&path)
            .unwrap();
        let mut sink = MatSink::new(&f);
        sink.begin(&["a.x".into(), "flag".into()]).unwrap();
        for k in 0..5 {
            let t = 0.5 + k as f64 * 0.25;
            sink.write_row(t, &[Cell::Real(-t), Cell::Bool(k % 2 == 1)])
                .unwrap();
        }
        sink.finish().unwrap();
        // Half a row more, as from a process killed while writing.
        (&f).write_all(&[1, 2, 3]).unwrap();
        assert_eq!(seal(&mut f).unwrap(), (5, Some(1.5)));
        let m = parse(&std::fs::read(&path).unwrap());
        let names: Vec<&str> = m.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "Aclass",
                "name",
                "description",
                "dataInfo",
                "data_1",
                "data_2"
            ]
        );
        // Aclass, column by column.
        let aclass = &m[0].4;
        let row = |r: usize| {
            (0..11)
                .map(|c| aclass[c * 4 + r] as char)
                .collect::<String>()
        };
        assert_eq!(
            (row(0), row(1), row(3)),
            (
                "Atrajectory".into(),
                "1.1        ".into(),
                "binTrans   ".into()
            )
        );
        assert_eq!((m[1].2, m[1].3), (4, 3));
        assert_eq!(&m[1].4[..], b"timea.x flag");
        let info: Vec<i32> = m[3]
            .4
            .chunks(4)
            .map(|b| i32::from_le_bytes(b.try_into().unwrap()))
            .collect();
        assert_eq!(info, [0, 1, 0, -1, 2, 2, 0, -1, 2, 3, 0, -1]);
        let f64s = |b: &[u8]| {
            b.chunks(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect::<Vec<_>>()
        };
        assert_eq!(f64s(&m[4].4), [0.5, 1.5]);
        assert_eq!((m[5].2, m[5].3), (3, 5));
        let d = f64s(&m[5].4);
        assert_eq!(&d[..6], &[0.5, -0.5, 0.0, 0.75, -0.75, 1.0]);
        let _ = std::fs::remove_file(path);
    }

    #[test]
    fn a_string_column_is_refused_by_name() {
        let mut sink = MatSink::new(Vec::new());
        sink.begin(&["n".into(), "label".into()]).unwrap();
        let e = sink
            .write_row(0.0, &[Cell::Int(1), Cell::String("a".into())])
            .unwrap_err();
        assert!(
            e.to_string().contains("column label is not a number"),
            "{e}"
        );
        assert_eq!(sink.rows(), 0);
    }

    #[test]
    fn a_file_with_no_rows_seals_to_an_empty_data_2_and_a_foreign_file_is_refused() {
        let path =
            std::env::temp_dir().join(format!("cosim_mat4_empty_{}.mat", std::process::id()));
        let mut f = File::options()
            .create(true)
            .truncate(true)
            .read(true)
            .write(true)
            .open(&path)
            .unwrap();
        MatSink::new(&f).begin(&["y".into()]).unwrap();
        assert_eq!(seal(&mut f).unwrap(), (0, None));
        std::fs::write(&path, b"time,y\n0,1\n").unwrap();
        let mut f = File::options().read(true).write(true).open(&path).unwrap();
        assert!(seal(&mut f).is_err());
        let _ = std::fs::remove_file(path);
    }
}
