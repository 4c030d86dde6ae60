//! The per-cycle CSV log, written by its own thread so the loop never waits
//! on the disk: rows travel in preallocated buffers that the writer hands
//! back, and a row is dropped (and counted) rather than block the loop.
//! The writer hands its buffer to the OS at least every `flush_interval`
//! (rows are written as they arrive), so a hard kill of the adapter loses
//! at most that window; a failed write is reported to the loop at once
//! (`failure`) and ends the writer.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, RecvTimeoutError, SyncSender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

const POOL: usize = 512;

#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("log {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("log writer thread panicked")]
    WriterPanicked,
}

/// A write error seen by the writer thread, for the loop.
#[derive(Default)]
struct Failure {
    failed: AtomicBool,
    text: Mutex<Option<String>>,
}

pub struct CsvLog {
    failure: Arc<Failure>,
    reported: bool,
    full: Option<SyncSender<Vec<f64>>>,
    free: Receiver<Vec<f64>>,
    writer: Option<JoinHandle<Result<u64, LogError>>>,
    pub dropped: u64,
}

impl CsvLog {
    pub fn create(
        path: &Path,
        columns: &[String],
        flush_interval: Duration,
    ) -> Result<CsvLog, LogError> {
        let io = |source| LogError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = File::create(path).map_err(io)?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        writeln!(w, "{}", columns.join(",")).map_err(io)?;
        w.flush().map_err(io)?;
        let failure = Arc::new(Failure::default());
        let seen = failure.clone();
        let (full_tx, full_rx) = sync_channel::<Vec<f64>>(POOL);
        let (free_tx, free_rx) = sync_channel::<Vec<f64>>(POOL);
        for _ in 0..POOL {
            let _ = free_tx.send(Vec::with_capacity(columns.len()));
        }
        let p = path.to_path_buf();
        let writer = std::thread::Builder::new()
            .name("hw_adapter-log".into())
            .spawn(move || -> Result<u64, LogError> {
                let io = |source| LogError::Io {
                    path: p.clone(),
                    source,
                };
                let mut rows = 0u64;
                let mut line = String::with_capacity(4096);
                let mut last_flush = Instant::now();
                let fail = |e: std::io::Error| {
                    let e = io(e);
                    *seen.text.lock().unwrap_or_else(|p| p.into_inner()) = Some(e.to_string());
                    seen.failed.store(true, Ordering::Release);
                    e
                };
                loop {
                    let wait = flush_interval.saturating_sub(last_flush.elapsed());
                    match full_rx.recv_timeout(wait) {
                        Ok(mut row) => {
                            line.clear();
                            for (i, v) in row.iter().enumerate() {
                                if i > 0 {
                                    line.push(',');
                                }
                                use std::fmt::Write as _;
                                let _ = write!(line, "{v}");
                            }
                            line.push('\n');
                            w.write_all(line.as_bytes()).map_err(fail)?;
                            rows += 1;
                            row.clear();
                            let _ = free_tx.send(row);
                        }
                        Err(RecvTimeoutError::Timeout) => {}
                        Err(RecvTimeoutError::Disconnected) => break,
                    }
                    if last_flush.elapsed() >= flush_interval {
                        w.flush().map_err(fail)?;
                        last_flush = Instant::now();
                    }
                }
                w.flush().map_err(fail)?;
                Ok(rows)
            })
            .map_err(io)?;
        Ok(CsvLog {
            failure,
            reported: false,
            full: Some(full_tx),
            free: free_rx,
            writer: Some(writer),
            dropped: 0,
        })
    }

    /// The writer's error, reported once, as soon as it happened.
    pub fn failure(&mut self) -> Option<String> {
        if self.reported || !self.failure.failed.load(Ordering::Acquire) {
            return None;
        }
        self.reported = true;
        self.failure
            .text
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
    }

    /// A cleared row buffer to fill, or None when the writer is behind.
    pub fn row(&mut self) -> Option<Vec<f64>> {
        match self.free.try_recv() {
            Ok(r) => Some(r),
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => {
                self.dropped += 1;
                None
            }
        }
    }

    pub fn push(&mut self, row: Vec<f64>) {
        if let Some(tx) = &self.full {
            if tx.try_send(row).is_err() {
                self.dropped += 1;
            }
        }
    }

    /// Flushes and closes the file; returns the rows written.
    pub fn finish(mut self) -> Result<u64, LogError> {
        self.full.take();
        match self.writer.take().map(|h| h.join()) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(LogError::WriterPanicked),
            None => Ok(0),
        }
    }
}
