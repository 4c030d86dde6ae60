//! `--input CSV`: time series applied to unconnected inputs.
//!
//! Real inputs of continuous variability are interpolated linearly between
//! rows (as FMPy does); every other input holds the value of the last row at
//! or before the current time. Before the first row the first row applies.

use std::path::{Path, PathBuf};

use fmi_import::{Causality, Value, VarType, Variability};

use crate::error::{CosimError, Result};
use crate::system::SystemSpec;

#[derive(Debug, Clone)]
pub struct InputColumn {
    pub component: usize,
    pub variable: usize,
    pub var_type: VarType,
    pub interpolate: bool,
}

#[derive(Debug, Clone)]
pub struct InputTable {
    pub file: PathBuf,
    pub times: Vec<f64>,
    pub columns: Vec<InputColumn>,
    /// Row-major values, `times.len() * columns.len()`.
    pub values: Vec<f64>,
}

impl InputTable {
    pub fn load(path: &Path, sys: &SystemSpec) -> Result<InputTable> {
        let err = |message: String| CosimError::Input {
            input: path.to_path_buf(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| err("empty file".into()))?;
        let names: Vec<&str> = header
            .split(',')
            .map(|s| s.trim().trim_matches('"'))
            .collect();
        if names.first() != Some(&"time") {
            return Err(err("the first column must be `time`".into()));
        }
        let mut columns = Vec::new();
        for name in &names[1..] {
            let (ci, vi) = sys
                .resolve(name)
                .map_err(|e| err(format!("column \"{name}\": {e}")))?;
            let var = &sys.components[ci].variables()[vi];
            if var.causality != Causality::Input {
                return Err(err(format!(
                    "column \"{name}\": {} is a {}, not an input",
                    var.name,
                    var.causality.as_str()
                )));
            }
            if sys.connections.iter().any(|c| c.to == (ci, vi)) {
                return Err(err(format!(
                    "column \"{name}\": this input is already connected"
                )));
            }
            if var.var_type == VarType::String
                || var.var_type == VarType::Binary
                || var.var_type == VarType::Clock
            {
                return Err(err(format!(
                    "column \"{name}\": {:?} inputs cannot come from a CSV",
                    var.var_type
                )));
            }
            columns.push(InputColumn {
                component: ci,
                variable: vi,
                var_type: var.var_type,
                interpolate: var.var_type.is_real() && var.variability == Variability::Continuous,
            });
        }
        let mut times = Vec::new();
        let mut values = Vec::new();
        for (ln, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(err(format!(
                    "line {}: {} cells, the header has {}",
                    ln + 1,
                    cells.len(),
                    names.len()
                )));
            }
            let mut nums = cells.iter().map(|c| {
                let c = c.trim();
                match c {
                    "true" => Ok(1.0),
                    "false" => Ok(0.0),
                    _ => c
                        .parse::<f64>()
                        .map_err(|_| err(format!("line {}: \"{c}\" is not a number", ln + 1))),
                }
            });
            let t = nums.next().expect("time cell")?;
            if let Some(&prev) = times.last() {
                if t < prev {
                    return Err(err(format!("line {}: time {t} goes backwards", ln + 1)));
                }
            }
            times.push(t);
            for v in nums {
                values.push(v?);
            }
        }
        if times.is_empty() {
            return Err(err("no rows".into()));
        }
        Ok(InputTable {
            file: path.to_path_buf(),
            times,
            columns,
            values,
        })
    }

    /// The value of column `j` at time `t`.
    pub fn value_at(&self, j: usize, t: f64) -> Value {
        let w = self.columns.len();
        let at = |i: usize| self.values[i * w + j];
        let n = self.times.len();
        // Index of the last row with time <= t.
        let i = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        let col = &self.columns[j];
        let v = if col.interpolate && i + 1 < n && self.times[i] <= t {
            let (t0, t1) = (self.times[i], self.times[i + 1]);
            if t1 > t0 {
                at(i) + (at(i + 1) - at(i)) * (t - t0) / (t1 - t0)
            } else {
                at(i + 1)
            }
        } else {
            at(i)
        };
        if col.var_type.is_real() {
            Value::Real(v)
        } else if col.var_type == VarType::Boolean {
            Value::Boolean(v != 0.0)
        } else {
            Value::Integer(v.round() as i64)
        }
    }
}
