//! Errors of loading and calling FMUs.

use std::path::PathBuf;

use crate::model_description::ModelDescriptionError;
use crate::status::Status;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a valid FMU archive: {message}")]
    Archive { path: PathBuf, message: String },
    #[error("{path}: the archive unpacks to more than {limit} bytes (the cap; FMI_IMPORT_MAX_UNPACKED_BYTES raises it)")]
    ArchiveTooLarge { path: PathBuf, limit: u64 },
    #[error("{path}: the archive has {entries} entries, more than the cap of {limit} (FMI_IMPORT_MAX_ENTRIES raises it)")]
    ArchiveTooManyEntries {
        path: PathBuf,
        entries: usize,
        limit: usize,
    },
    #[error(transparent)]
    ModelDescription(#[from] ModelDescriptionError),
    #[error(
        "{file}: the FMU has no Co-Simulation interface (only Co-Simulation FMUs can be imported)"
    )]
    NotCoSimulation { file: PathBuf },
    #[error("{file}: no binary for this platform ({platform}): {binary} is missing")]
    MissingBinary {
        file: PathBuf,
        platform: &'static str,
        binary: PathBuf,
    },
    #[error("{binary}: cannot be loaded: {message}")]
    LoadLibrary { binary: PathBuf, message: String },
    #[error("{binary}: not a loadable shared library for this platform: {message}")]
    BadBinary { binary: PathBuf, message: String },
    #[error("{binary}: the required function {symbol} is not exported")]
    MissingSymbol {
        binary: PathBuf,
        symbol: &'static str,
    },
    #[error("{file}: the FMU can be instantiated only once per process and already is")]
    OnlyOncePerProcess { file: PathBuf },
    #[error("instance \"{instance}\": {function} failed{}", message.as_ref().map(|m| format!(": {m}")).unwrap_or_default())]
    Instantiate {
        instance: String,
        function: &'static str,
        message: Option<String>,
    },
    #[error("instance \"{instance}\": {function} returned {status}{}", message.as_ref().map(|m| format!(" ({m})")).unwrap_or_default())]
    Status {
        instance: String,
        function: &'static str,
        status: Status,
        message: Option<String>,
    },
    #[error("instance \"{instance}\": {function} is not supported by this FMU")]
    Unsupported {
        instance: String,
        function: &'static str,
    },
    #[error("instance \"{instance}\": {function}: {message}")]
    Usage {
        instance: String,
        function: &'static str,
        message: String,
    },
}

pub type Result<T> = std::result::Result<T, Error>;
