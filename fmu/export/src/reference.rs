//! Reference outputs of a model: a fixed scenario run in process through
//! [`InProcess`] (the FMU's own state machine and value store), written as
//! CSV (`time` and the named Real outputs, Rust's shortest round-trip
//! floats) and compared with a committed file to a stated tolerance. Each
//! FMU folder keeps one such file in `reference/` and a test that
//! reproduces it; `cargo xtask gen-md` rewrites them.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::{FmiError, InProcess, Model};

/// A scenario: parameters set before initialization, inputs set before
/// every step, `steps` communication steps of `step` seconds from t = 0,
/// the outputs recorded at t = 0 and after every `every`-th step.
pub struct Scenario<'a> {
    pub parameters: &'a [(u32, f64)],
    pub inputs: &'a dyn Fn(f64) -> Vec<(u32, f64)>,
    pub outputs: &'a [u32],
    pub step: f64,
    pub steps: usize,
    pub every: usize,
}

/// Recorded outputs: a header (`time`, then the variables' names) and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// The tolerance of [`check_committed`]: the same build gives the same bits;
/// the margin is for another CPU's or libm's rounding of sin, cos, exp.
pub const ABS_TOLERANCE: f64 = 1e-12;
pub const REL_TOLERANCE: f64 = 1e-9;

#[derive(Debug, Error)]
pub enum ReferenceError {
    #[error("{path}: {source} (run `cargo xtask gen-md`)")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("the model's table: {0}")]
    Table(#[from] model_description::TableError),
    #[error("the scenario has no variable with value reference {0}")]
    UnknownVariable(u32),
    #[error("the model refused a call: {0}")]
    Fmi(#[from] FmiError),
    #[error("reference CSV line {line}: {message}")]
    Parse { line: usize, message: String },
    #[error("the header differs from the reference: {actual:?} vs {expected:?}")]
    Header {
        actual: Vec<String>,
        expected: Vec<String>,
    },
    #[error("{actual} rows, the reference has {expected}")]
    Rows { actual: usize, expected: usize },
    #[error("{column} at t = {time}: {actual} differs from the reference {expected} by more than {abs} + {rel} x |reference|")]
    Value {
        column: String,
        time: f64,
        actual: f64,
        expected: f64,
        abs: f64,
        rel: f64,
    },
}

/// Compares `actual` with the committed reference file at `path` to
/// [`ABS_TOLERANCE`] + [`REL_TOLERANCE`] times the reference value.
pub fn check_committed(path: &Path, actual: &Recording) -> Result<(), ReferenceError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReferenceError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    actual.compare(&Recording::from_csv(&text)?, ABS_TOLERANCE, REL_TOLERANCE)
}

/// Runs `scenario` on a fresh in-process instance of `M`.
pub fn run<M: Model>(scenario: &Scenario<'_>) -> Result<Recording, ReferenceError> {
    let mut fmu = InProcess::<M>::new("reference")?;
    let description = &fmu.table().description;
    let mut header = vec!["time".to_string()];
    for &vr in scenario.outputs {
        let v = description
            .variables
            .iter()
            .find(|v| v.value_reference == vr)
            .ok_or(ReferenceError::UnknownVariable(vr))?;
        header.push(v.name.to_string());
    }
    for &(vr, x) in scenario.parameters {
        fmu.set_real(&[vr], &[x])?;
    }
    let set_inputs = |fmu: &mut InProcess<M>, t: f64| -> Result<(), FmiError> {
        for (vr, x) in (scenario.inputs)(t) {
            fmu.set_real(&[vr], &[x])?;
        }
        Ok(())
    };
    set_inputs(&mut fmu, 0.0)?;
    fmu.enter_initialization_mode(0.0, None)?;
    fmu.exit_initialization_mode()?;
    let mut out = vec![0.0; scenario.outputs.len()];
    let mut record = |fmu: &mut InProcess<M>, t: f64, rows: &mut Vec<Vec<f64>>| {
        fmu.get_real(scenario.outputs, &mut out)?;
        let mut row = vec![t];
        row.extend_from_slice(&out);
        rows.push(row);
        Ok::<(), FmiError>(())
    };
    let mut rows = Vec::new();
    record(&mut fmu, 0.0, &mut rows)?;
    for k in 0..scenario.steps {
        let t = k as f64 * scenario.step;
        set_inputs(&mut fmu, t)?;
        fmu.do_step(t, scenario.step)?;
        if (k + 1) % scenario.every.max(1) == 0 {
            record(&mut fmu, (k + 1) as f64 * scenario.step, &mut rows)?;
        }
    }
    fmu.terminate()?;
    Ok(Recording { header, rows })
}

impl Recording {
    /// CSV text: a header line, then one line per row.
    pub fn to_csv(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:?}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    pub fn from_csv(text: &str) -> Result<Recording, ReferenceError> {
        let mut lines = text.lines().enumerate();
        let (_, head) = lines.next().ok_or(ReferenceError::Parse {
            line: 1,
            message: "empty file".into(),
        })?;
        let header: Vec<String> = head.split(',').map(str::to_string).collect();
        let mut rows = Vec::new();
        for (i, line) in lines {
            let row = line
                .split(',')
                .map(|c| c.parse::<f64>())
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|e| ReferenceError::Parse {
                    line: i + 1,
                    message: e.to_string(),
                })?;
            if row.len() != header.len() {
                return Err(ReferenceError::Parse {
                    line: i + 1,
                    message: format!("{} cells, the header has {}", row.len(), header.len()),
                });
            }
            rows.push(row);
        }
        Ok(Recording { header, rows })
    }

    /// Every value within `abs + rel |reference|` of the reference.
    pub fn compare(&self, reference: &Recording, abs: f64, rel: f64) -> Result<(), ReferenceError> {
        if self.header != reference.header {
            return Err(ReferenceError::Header {
                actual: self.header.clone(),
                expected: reference.header.clone(),
            });
        }
        if self.rows.len() != reference.rows.len() {
            return Err(ReferenceError::Rows {
                actual: self.rows.len(),
                expected: reference.rows.len(),
            });
        }
        for (a, e) in self.rows.iter().zip(&reference.rows) {
            for (k, (&x, &y)) in a.iter().zip(e).enumerate() {
                if !((x - y).abs() <= abs + rel * y.abs()) {
                    return Err(ReferenceError::Value {
                        column: self.header[k].clone(),
                        time: e[0],
                        actual: x,
                        expected: y,
                        abs,
                        rel,
                    });
                }
            }
        }
        Ok(())
    }
}
