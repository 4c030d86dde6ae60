//! `--input CSV`: time series applied to unconnected inputs.
//!
//! Real inputs of continuous variability are interpolated linearly between
//! rows (as FMPy does); every other input holds the value of the last row at
//! or before the current time. Before the first row the first row applies.
//! Integers are kept exactly (a UInt64 column up to 2^64 - 1), Float32
//! columns as f32. An FMI 3 array input is given by one column per element,
//! named as the results name them (`u[1]`, `u[2]`, `A[1,2]`), all of them.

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
    /// The element of an array input this column holds (row-major index).
    pub element: Option<usize>,
}

/// An input variable the table feeds: its columns, one per element.
#[derive(Debug, Clone)]
pub struct InputVariable {
    pub component: usize,
    pub variable: usize,
    /// Table columns of the elements in row-major order (one for a scalar).
    pub columns: Vec<usize>,
}

#[derive(Debug, Clone)]
pub struct InputTable {
    pub file: PathBuf,
    pub times: Vec<f64>,
    pub columns: Vec<InputColumn>,
    /// The input variables, in the order of their first column.
    pub inputs: Vec<InputVariable>,
    /// Row-major values, `times.len() * columns.len()`, each of its column's type.
    pub values: Vec<Value>,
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
        let mut inputs: Vec<(InputVariable, Vec<String>)> = Vec::new();
        for (j, name) in names[1..].iter().enumerate() {
            let (ci, vi, element) =
                resolve_column(sys, name).map_err(|e| err(format!("column \"{name}\": {e}")))?;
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
            if matches!(
                var.var_type,
                VarType::String | VarType::Binary | VarType::Clock
            ) {
                return Err(err(format!(
                    "column \"{name}\": {:?} inputs cannot come from a CSV",
                    var.var_type
                )));
            }
            let slot = match inputs
                .iter_mut()
                .find(|(v, _)| (v.component, v.variable) == (ci, vi))
            {
                Some(found) => found,
                None => {
                    let n = if var.is_array {
                        sys.shape(ci, vi)?.iter().product()
                    } else {
                        1
                    };
                    let names = sys.element_names(ci, vi, &sys.shape(ci, vi)?);
                    inputs.push((
                        InputVariable {
                            component: ci,
                            variable: vi,
                            columns: vec![usize::MAX; n],
                        },
                        names,
                    ));
                    inputs.last_mut().expect("just pushed")
                }
            };
            let k = element.unwrap_or(0);
            if slot.0.columns[k] != usize::MAX {
                return Err(err(format!("column \"{name}\" is given twice")));
            }
            slot.0.columns[k] = j;
            columns.push(InputColumn {
                component: ci,
                variable: vi,
                var_type: var.var_type,
                interpolate: var.var_type.is_real() && var.variability == Variability::Continuous,
                element,
            });
        }
        for (input, element_names) in &inputs {
            let missing: Vec<&str> = input
                .columns
                .iter()
                .zip(element_names)
                .filter(|(c, _)| **c == usize::MAX)
                .map(|(_, n)| n.as_str())
                .collect();
            if !missing.is_empty() {
                let var = &sys.components[input.component].variables()[input.variable];
                let shape = sys.shape(input.component, input.variable)?;
                return Err(err(format!(
                    "the array input {} ({}) needs a column for every element; missing: {}",
                    sys.column_name(input.component, input.variable),
                    crate::system::array_text(var, &shape),
                    missing.join(", ")
                )));
            }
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
            let t: f64 = cells[0].trim().parse().map_err(|_| {
                err(format!(
                    "line {}: time \"{}\" is not a number",
                    ln + 1,
                    cells[0].trim()
                ))
            })?;
            if let Some(&prev) = times.last() {
                if t < prev {
                    return Err(err(format!("line {}: time {t} goes backwards", ln + 1)));
                }
            }
            times.push(t);
            for (cell, col) in cells[1..].iter().zip(&columns) {
                let c = cell.trim();
                values.push(parse_cell(col.var_type, c).ok_or_else(|| {
                    err(format!(
                        "line {}: \"{c}\" is not a {:?} value (column \"{}\")",
                        ln + 1,
                        col.var_type,
                        names[values.len() % columns.len() + 1]
                    ))
                })?);
            }
        }
        if times.is_empty() {
            return Err(err("no rows".into()));
        }
        Ok(InputTable {
            file: path.to_path_buf(),
            times,
            columns,
            inputs: inputs.into_iter().map(|(v, _)| v).collect(),
            values,
        })
    }

    /// The value of column `j` at time `t`.
    pub fn value_at(&self, j: usize, t: f64) -> Value {
        let w = self.columns.len();
        let at = |i: usize| &self.values[i * w + j];
        let n = self.times.len();
        // Index of the last row with time <= t.
        let i = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        let col = &self.columns[j];
        if col.interpolate && i + 1 < n && self.times[i] <= t {
            let (t0, t1) = (self.times[i], self.times[i + 1]);
            let (a, b) = (at(i), at(i + 1));
            if t1 > t0 {
                let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
                let x = f(a) + (f(b) - f(a)) * (t - t0) / (t1 - t0);
                return match a {
                    Value::Float32(_) => Value::Float32(x as f32),
                    _ => Value::Real(x),
                };
            }
            return b.clone();
        }
        at(i).clone()
    }

    /// The value of input `k` (of [`InputTable::inputs`]) at time `t`: a
    /// scalar, or an array of its element columns.
    pub fn input_value_at(&self, k: usize, t: f64, is_array: bool) -> Value {
        let input = &self.inputs[k];
        if is_array {
            Value::Array(input.columns.iter().map(|&j| self.value_at(j, t)).collect())
        } else {
            self.value_at(input.columns[0], t)
        }
    }
}

/// A CSV cell as a value of type `t`: integers exactly (whole numbers
/// written as floats, `3.0`, accepted up to 2^53), booleans as
/// `true`/`false` or 1/0.
fn parse_cell(t: VarType, c: &str) -> Option<Value> {
    if let Some(v) = Value::parse(t, c) {
        return Some(v);
    }
    match t {
        VarType::Boolean => {
            let x: f64 = c.parse().ok()?;
            (x == 0.0 || x == 1.0).then_some(Value::Boolean(x == 1.0))
        }
        t if t.is_integer() => {
            let x: f64 = c.parse().ok()?;
            if x.fract() != 0.0 || x.abs() > 9_007_199_254_740_992.0 {
                return None;
            }
            Value::parse(t, &format!("{}", x as i64))
        }
        _ => None,
    }
}

/// A column name: a variable, or an element `name[i]` / `name[i,j]`
/// (1-based) of an array variable. A name the FMU has as it stands (FMI 2
/// structured names like `x[1]`) is that variable.
fn resolve_column(sys: &SystemSpec, name: &str) -> Result<(usize, usize, Option<usize>)> {
    let whole = match sys.resolve(name) {
        Ok((ci, vi)) => {
            if sys.components[ci].variables()[vi].is_array {
                let shape = sys.shape(ci, vi)?;
                return Err(CosimError::Variable {
                    component: sys.components[ci].name.clone(),
                    variable: sys.components[ci].variables()[vi].name.clone(),
                    message: format!(
                        "is a {}; give one column per element: {}",
                        crate::system::array_text(&sys.components[ci].variables()[vi], &shape),
                        sys.element_names(ci, vi, &shape).join(", ")
                    ),
                });
            }
            return Ok((ci, vi, None));
        }
        Err(e) => e,
    };
    let Some((ci, vi, index)) = sys.resolve_element(name)? else {
        return Err(whole);
    };
    Ok((ci, vi, Some(index)))
}
