//! Errors of loading systems and running simulations.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum CosimError {
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
    #[error("{file}: malformed XML at {source}")]
    Xml {
        file: PathBuf,
        source: fmi_import::xml::XmlError,
    },
    #[error("{file}: line {line}: {message}")]
    Ssp {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error("component \"{component}\": {message}")]
    Component { component: String, message: String },
    #[error("component \"{component}\", variable \"{variable}\": {message}")]
    Variable {
        component: String,
        variable: String,
        message: String,
    },
    #[error("component \"{component}\" ({file}): {source}")]
    Fmu {
        component: String,
        file: PathBuf,
        source: Box<crate::component::ComponentError>,
    },
    #[error("t = {time} s: component \"{component}\": {source}")]
    Step {
        component: String,
        time: f64,
        source: Box<crate::component::ComponentError>,
    },
    #[error("t = {time} s: component \"{component}\": {message}")]
    StepRefused {
        component: String,
        time: f64,
        message: String,
    },
    #[error("algebraic loop: {0} (Gauss-Seidel cannot order it; use --algorithm jacobi)")]
    AlgebraicLoop(String),
    #[error("initialization did not reach a fixed point after {iterations} iterations (largest change {change:e} at {variable})")]
    InitializationDiverged {
        iterations: usize,
        change: f64,
        variable: String,
    },
    #[error("{input}: {message}")]
    Input { input: PathBuf, message: String },
    #[error("{0}")]
    Usage(String),
    #[error("t = {time} s: writing the results failed: {source}")]
    Write { time: f64, source: std::io::Error },
    #[error("t = {time} s: interrupted")]
    Interrupted { time: f64 },
}

pub type Result<T> = std::result::Result<T, CosimError>;
