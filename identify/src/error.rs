//! Why a log could not be read or identified. Every variant names the file
//! (and where it applies the line, field and value).

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{dir}: stream `{stream}` is missing ({stream}.txt not found)")]
    MissingStream { dir: PathBuf, stream: String },
    #[error("{path}: header {found:?}, expected {expected:?}")]
    Header {
        path: PathBuf,
        found: String,
        expected: String,
    },
    #[error("{path}:{line}: {reason}")]
    Line {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error("{path}:{line}: time goes backwards ({t:.9} s after {prev:.9} s)")]
    TimeBackwards {
        path: PathBuf,
        line: usize,
        t: f64,
        prev: f64,
    },
    #[error("{path}: field `{field}`: {reason}")]
    Field {
        path: PathBuf,
        field: String,
        reason: String,
    },
    #[error("{path}: unknown controller kind {kind:?} (known: \"pdg\", \"voltage\")")]
    UnknownController { path: PathBuf, kind: String },
    #[error("{path}: geometry: {source}")]
    Geometry {
        path: PathBuf,
        source: robot::GeometryError,
    },
    #[error("{path}: no actuator moves (no tick faster than one encoder count per tick after the skips): nothing to identify")]
    NoMotion { path: PathBuf },
    #[error("{path}: forward kinematics failed on every usable tick (first failure at {time:.3} s: {source}); is the geometry right?")]
    FkFailed {
        path: PathBuf,
        time: f64,
        source: robot::KinematicsError,
    },
    #[error("{path}: {reason}")]
    Unusable { path: PathBuf, reason: String },
    #[error("no log given")]
    NoLogs,
    #[error("{path}: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
}

pub type Result<T> = std::result::Result<T, IdentifyError>;

pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> IdentifyError + '_ {
    move |source| IdentifyError::Io {
        path: path.to_path_buf(),
        source,
    }
}
