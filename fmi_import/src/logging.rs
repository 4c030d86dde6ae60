//! Routing of FMU log messages to a sink, with the instance name and status.

use std::sync::{Arc, Mutex};

use crate::status::Status;

/// How much of what FMUs log is passed on. Ordered from quiet to verbose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum LogLevel {
    Off,
    Error,
    Warning,
    Info,
    /// Also switches the FMU's own debug logging on (`loggingOn = true`).
    Debug,
}

impl LogLevel {
    /// The level at which a message with this status is shown.
    pub fn of_status(status: Status) -> LogLevel {
        match status {
            Status::Error | Status::Fatal => LogLevel::Error,
            Status::Warning | Status::Discard => LogLevel::Warning,
            Status::Ok | Status::Pending => LogLevel::Info,
        }
    }
}

impl std::str::FromStr for LogLevel {
    type Err = String;
    fn from_str(s: &str) -> Result<LogLevel, String> {
        Ok(match s.to_ascii_lowercase().as_str() {
            "off" | "none" => LogLevel::Off,
            "error" => LogLevel::Error,
            "warning" | "warn" => LogLevel::Warning,
            "info" => LogLevel::Info,
            "debug" => LogLevel::Debug,
            _ => {
                return Err(format!(
                    "unknown log level \"{s}\" (off, error, warning, info, debug)"
                ))
            }
        })
    }
}

/// One message an FMU logged.
#[derive(Debug, Clone, Copy)]
pub struct LogRecord<'a> {
    pub instance: &'a str,
    pub status: Status,
    pub category: &'a str,
    pub message: &'a str,
}

/// Where log messages go. Called from inside FMU calls, on the calling thread.
pub trait LogSink: Send + Sync {
    fn log(&self, record: &LogRecord<'_>);
}

/// Writes `[status] instance (category): message` lines to stderr.
#[derive(Debug, Default, Clone, Copy)]
pub struct StderrSink;

impl LogSink for StderrSink {
    fn log(&self, r: &LogRecord<'_>) {
        eprintln!(
            "[{}] {} ({}): {}",
            r.status.as_str(),
            r.instance,
            r.category,
            r.message
        );
    }
}

/// Keeps every record in memory (for tests and for tools that show logs later).
#[derive(Debug, Default)]
pub struct MemorySink {
    pub records: Mutex<Vec<(String, Status, String, String)>>,
}

impl LogSink for MemorySink {
    fn log(&self, r: &LogRecord<'_>) {
        if let Ok(mut v) = self.records.lock() {
            v.push((
                r.instance.to_string(),
                r.status,
                r.category.to_string(),
                r.message.to_string(),
            ));
        }
    }
}

/// Per-instance context the FMU gets as its environment pointer. Boxed by the
/// instance so its address stays fixed for the instance's lifetime.
pub(crate) struct LogContext {
    pub instance: String,
    pub sink: Arc<dyn LogSink>,
    pub level: LogLevel,
    /// The last message of status Warning or worse: status errors quote it.
    pub last_problem: Mutex<Option<String>>,
}

impl LogContext {
    pub(crate) fn deliver(&self, status: Status, category: &str, message: &str) {
        if status != Status::Ok && status != Status::Pending {
            if let Ok(mut last) = self.last_problem.lock() {
                *last = Some(message.to_string());
            }
        }
        if LogLevel::of_status(status) <= self.level {
            self.sink.log(&LogRecord {
                instance: &self.instance,
                status,
                category,
                message,
            });
        }
    }

    pub(crate) fn take_problem(&self) -> Option<String> {
        self.last_problem.lock().ok().and_then(|mut m| m.take())
    }
}

/// A message from an FMU's logger callback, delivered to the [`LogContext`]
/// behind its environment pointer. Never unwinds into the FMU.
///
/// # Safety
/// `env` is null or the `LogContext` an instance boxed and passed as its
/// environment, alive while the instance is; the strings are null or
/// NUL-terminated.
pub(crate) unsafe fn deliver_to_env(
    env: *mut std::ffi::c_void,
    status: std::os::raw::c_int,
    category: *const std::os::raw::c_char,
    message: *const std::os::raw::c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: see the function's contract.
        let ctx = unsafe { &*(env as *const LogContext) };
        // SAFETY: the FMU passes NUL-terminated strings (or null) that are valid during the callback.
        let category = unsafe { c_text(category) };
        // SAFETY: the FMU passes NUL-terminated strings (or null) that are valid during the callback.
        let message = unsafe { c_text(message) };
        ctx.deliver(Status::from_raw(status), &category, &message);
    });
}

/// Turns C strings from an FMU into text; null becomes "".
pub(crate) unsafe fn c_text<'a>(p: *const std::os::raw::c_char) -> std::borrow::Cow<'a, str> {
    if p.is_null() {
        std::borrow::Cow::Borrowed("")
    } else {
        // SAFETY: the FMU passes NUL-terminated strings valid for the call.
        unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy()
    }
}
