//! Recorded trajectories and their CSV form (`time` then one column per variable).

use std::io::Write;
use std::path::Path;

use crate::error::{CosimError, Result};

/// Rows of `time` plus one value per column, stored flat.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Results {
    pub columns: Vec<String>,
    data: Vec<f64>,
}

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

    /// Reserves room for `rows` more rows (so recording does not reallocate).
    pub fn reserve(&mut self, rows: usize) {
        self.data.reserve(rows * self.width());
    }

    pub(crate) fn push_time(&mut self, t: f64) {
        self.data.push(t);
    }

    pub(crate) fn push_value(&mut self, v: f64) {
        self.data.push(v);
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
        write!(w, "time")?;
        for c in &self.columns {
            write!(w, ",{}", csv_field(c))?;
        }
        writeln!(w)?;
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

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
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
            r.push_time(1.0);
            r.push_value(v);
            r.push_value(f64::NAN);
            r.push_value(0.0);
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
}
