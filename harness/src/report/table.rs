//! A recorded run as named columns of numbers: read from the CSV the master,
//! the in-process experiment or the hardware adapter writes (`time` first,
//! then `component.variable` columns), or built in memory.

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;

use super::ReportError;

/// Columns of equal length, addressed by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunTable {
    names: Vec<String>,
    index: HashMap<String, usize>,
    data: Vec<Vec<f64>>,
}

impl RunTable {
    /// An empty table with these columns.
    pub fn new(names: Vec<String>) -> RunTable {
        let index = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let data = vec![Vec::new(); names.len()];
        RunTable { names, index, data }
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn rows(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// Appends one row; `row` has one value per column, in column order.
    pub fn push_row(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.names.len());
        for (col, v) in self.data.iter_mut().zip(row) {
            col.push(*v);
        }
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.index.get(name).map(|&i| self.data[i].as_slice())
    }

    pub fn has(&self, name: &str) -> bool {
        self.index.contains_key(name)
    }

    /// The column or an error naming it and the file it should be in.
    pub fn require(&self, name: &str, source: &str) -> Result<&[f64], ReportError> {
        self.column(name).ok_or_else(|| ReportError::MissingColumn {
            file: source.to_string(),
            column: name.to_string(),
        })
    }

    /// Reads a CSV file: a header line, then numbers (`true`/`false` read as 1/0).
    pub fn read_csv(path: &Path) -> Result<RunTable, ReportError> {
        let text = std::fs::read_to_string(path).map_err(|e| ReportError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        RunTable::parse_csv(&text, &path.display().to_string())
    }

    /// Parses CSV text; `source` names it in errors.
    pub fn parse_csv(text: &str, source: &str) -> Result<RunTable, ReportError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| ReportError::Csv {
            file: source.into(),
            line: 1,
            message: "the file is empty".into(),
        })?;
        let names: Vec<String> = split_fields(header)
            .into_iter()
            .map(|s| s.trim().to_string())
            .collect();
        let mut seen = HashMap::new();
        for (i, n) in names.iter().enumerate() {
            if let Some(j) = seen.insert(n.clone(), i) {
                return Err(ReportError::Csv {
                    file: source.into(),
                    line: 1,
                    message: format!(
                        "column \"{n}\" appears twice (columns {} and {})",
                        j + 1,
                        i + 1
                    ),
                });
            }
        }
        let mut table = RunTable::new(names);
        let width = table.names.len();
        let mut row = Vec::with_capacity(width);
        for (n, line) in lines {
            row.clear();
            for (j, field) in line.split(',').enumerate() {
                let f = field.trim();
                let v = match f {
                    "true" => 1.0,
                    "false" => 0.0,
                    _ => f.parse::<f64>().map_err(|_| ReportError::Csv {
                        file: source.into(),
                        line: n + 1,
                        message: format!(
                            "column \"{}\": \"{f}\" is not a number",
                            table.names.get(j).map_or("?", |s| s.as_str())
                        ),
                    })?,
                };
                row.push(v);
            }
            if row.len() != width {
                return Err(ReportError::Csv {
                    file: source.into(),
                    line: n + 1,
                    message: format!("{} fields, the header has {width}", row.len()),
                });
            }
            table.push_row(&row);
        }
        Ok(table)
    }

    /// Writes the table as CSV (shortest round-trip number text).
    pub fn write_csv(&self, path: &Path) -> Result<(), ReportError> {
        let io = |e: std::io::Error| ReportError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "{}", self.names.join(",")).map_err(io)?;
        let mut buf = String::new();
        for r in 0..self.rows() {
            buf.clear();
            for (j, col) in self.data.iter().enumerate() {
                if j > 0 {
                    buf.push(',');
                }
                cosim::results::push_number(&mut buf, col[r]);
            }
            buf.push('\n');
            w.write_all(buf.as_bytes()).map_err(io)?;
        }
        w.flush().map_err(io)
    }

    /// The rows at `keep` (sorted indices) as a new table.
    pub fn select_rows(&self, keep: &[usize]) -> RunTable {
        let mut t = RunTable::new(self.names.clone());
        for (dst, src) in t.data.iter_mut().zip(&self.data) {
            dst.extend(keep.iter().map(|&i| src[i]));
        }
        t
    }
}

/// Splits a CSV header line, honouring double quotes.
fn split_fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_numbers_booleans_and_names_bad_fields() {
        let t = RunTable::parse_csv("time,a.x,\"b,y\"\n0,1.5,true\n0.01,-2e-3,false\n", "t.csv")
            .unwrap();
        assert_eq!(t.rows(), 2);
        assert_eq!(t.column("a.x").unwrap(), &[1.5, -2e-3]);
        assert_eq!(t.column("b,y").unwrap(), &[1.0, 0.0]);
        let e = RunTable::parse_csv("time,a\n0,x\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv") && e.contains("line 2") && e.contains("\"a\""),
            "{e}"
        );
        let e = RunTable::parse_csv("time,a\n0,1,2\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 fields"), "{e}");
        let e = RunTable::parse_csv("time,a,a\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("twice"), "{e}");
    }
}
