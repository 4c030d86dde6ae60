//! Where `run` writes its CSV: stdout, or a file written under a temporary
//! name beside it and renamed into place at the end.
//!
//! The temporary file is created before the system is instantiated, so an
//! unwritable path is found before anything runs; a usage error or a failed
//! set-up removes it and never touches an existing file of the same name.
//! Once the run has started, what it wrote is renamed into place whether the
//! run completed or not (a failed run keeps its rows).
//!
//! A file named `*.mat` gets a Dymola MAT v4 result instead of CSV; its
//! header's row count is set when the file is moved into place.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::CosimError;

/// How the rows are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    /// Dymola's MAT v4 result file (`crate::results::mat4`).
    Mat,
}

impl Format {
    /// The format of an output at `path` (`None`: stdout, CSV).
    pub fn of(path: Option<&Path>) -> Format {
        match path.and_then(|p| p.extension()) {
            Some(e) if e.eq_ignore_ascii_case("mat") => Format::Mat,
            _ => Format::Csv,
        }
    }
}

/// The results' destination, prepared before the run.
pub enum Output {
    Stdout,
    File(PendingFile),
}

/// A file being written under a temporary name; removed when dropped unless
/// `PendingFile::persist`ed.
pub struct PendingFile {
    target: PathBuf,
    temp: PathBuf,
    file: Option<File>,
}

fn file_err(path: &Path, e: std::io::Error) -> CosimError {
    CosimError::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

impl Output {
    /// Stdout for `None`, else a temporary file beside `path` (created now).
    pub fn prepare(path: Option<&Path>) -> Result<Output, CosimError> {
        let Some(target) = path else {
            return Ok(Output::Stdout);
        };
        if target.is_dir() {
            return Err(CosimError::File {
                path: target.to_path_buf(),
                message: "is a directory, not a file to write the results to".into(),
            });
        }
        let name = target
            .file_name()
            .ok_or_else(|| CosimError::File {
                path: target.to_path_buf(),
                message: "names no file".into(),
            })?
            .to_string_lossy();
        let temp = target.with_file_name(format!(".{name}.{}.partial", std::process::id()));
        // Readable too: a MAT file's header is completed from its rows.
        let file = File::options()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(&temp)
            .map_err(|e| file_err(target, e))?;
        Ok(Output::File(PendingFile {
            target: target.to_path_buf(),
            temp,
            file: Some(file),
        }))
    }

    /// The writer the rows go to.
    pub fn writer(&mut self) -> Box<dyn Write + '_> {
        match self {
            Output::Stdout => Box::new(std::io::stdout().lock()),
            Output::File(p) => Box::new(p.file.as_ref().expect("not yet persisted")),
        }
    }

    /// The file the results end up in, `None` for stdout.
    pub fn target(&self) -> Option<&Path> {
        match self {
            Output::Stdout => None,
            Output::File(p) => Some(&p.target),
        }
    }

    /// CSV, or MAT for a file named `*.mat`.
    pub fn format(&self) -> Format {
        Format::of(self.target())
    }

    /// How messages name it: the file's path, or "stdout".
    pub fn describe(&self) -> String {
        self.target()
            .map_or("stdout".to_string(), |p| p.display().to_string())
    }

    /// The file descriptor the rows are written to (the temporary file, or
    /// stdout's), shared with a child process forked to write them.
    #[cfg(unix)]
    pub fn raw_fd(&self) -> std::os::fd::RawFd {
        use std::os::fd::AsRawFd;
        match self {
            Output::Stdout => std::io::stdout().as_raw_fd(),
            Output::File(p) => p.file.as_ref().expect("not yet persisted").as_raw_fd(),
        }
    }

    /// Moves the written file into place (nothing to do for stdout).
    pub fn persist(self) -> Result<(), CosimError> {
        let format = self.format();
        match self {
            Output::Stdout => std::io::stdout()
                .flush()
                .map_err(|e| file_err(Path::new("<stdout>"), e)),
            Output::File(p) => p.persist(format),
        }
    }
}

impl PendingFile {
    fn persist(mut self, format: Format) -> Result<(), CosimError> {
        let mut file = self.file.take().expect("persisted once");
        if format == Format::Mat {
            crate::results::mat4::seal(&mut file).map_err(|e| file_err(&self.temp, e))?;
        }
        file.sync_all().map_err(|e| file_err(&self.temp, e))?;
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(|e| file_err(&self.target, e))?;
        self.temp = PathBuf::new();
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.temp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}
