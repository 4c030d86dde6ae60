//! Messages to the importer, through its callback, under the categories
//! declared in `LogCategories`.

use std::ffi::{c_void, CString};

use fmi_abi::fmi2::{
    fmi2CallbackLogger, fmi2Discard, fmi2Error, fmi2Fatal, fmi2OK, fmi2Status, fmi2Warning,
};
use fmi_abi::fmi3::{
    fmi3Discard, fmi3Error, fmi3Fatal, fmi3LogMessageCallback, fmi3OK, fmi3Warning,
};
use model_description::{LOG_CALLS, LOG_CATEGORIES, LOG_ERROR, LOG_WARNING};

/// The statuses this layer returns, numbered as both standards number them
/// (`fmi2Pending` is never returned: steps are synchronous).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    Ok = fmi2OK,
    Warning = fmi2Warning,
    Discard = fmi2Discard,
    Error = fmi2Error,
    Fatal = fmi2Fatal,
}

// One enum serves both standards because their numbering agrees.
const _: () = assert!(
    fmi2OK == fmi3OK
        && fmi2Warning == fmi3Warning
        && fmi2Discard == fmi3Discard
        && fmi2Error == fmi3Error
        && fmi2Fatal == fmi3Fatal
);

#[derive(Debug, Clone, Copy)]
pub(crate) enum Sink {
    /// `fmi2CallbackLogger` is variadic in C (a printf format and its
    /// arguments); the layer always passes the format `"%s"` and the
    /// finished text, so no `%` in a message is ever interpreted.
    Fmi2 {
        logger: fmi2CallbackLogger,
        env: *mut c_void,
    },
    Fmi3 {
        logger: fmi3LogMessageCallback,
        env: *mut c_void,
    },
}

/// The logger of one instance with the enabled categories.
#[derive(Debug)]
pub(crate) struct Log {
    sink: Sink,
    instance_name: CString,
    category_names: [CString; LOG_CATEGORIES.len()],
    enabled: [bool; LOG_CATEGORIES.len()],
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).unwrap_or_default()
}

impl Log {
    /// Errors and warnings are reported from the start whatever `loggingOn`
    /// says, so an importer always learns why a call failed; `loggingOn`
    /// switches on the debug trace of calls (`logCalls`).
    pub(crate) fn new(sink: Sink, instance_name: &str, logging_on: bool) -> Self {
        let mut enabled = [true; LOG_CATEGORIES.len()];
        enabled[LOG_CALLS] = logging_on;
        Log {
            sink,
            instance_name: c_text(instance_name),
            category_names: LOG_CATEGORIES.map(|c| c_text(c.name)),
            enabled,
        }
    }

    /// `SetDebugLogging`: with no categories `on` applies to all of them
    /// (as the standard says); otherwise to the named ones. Unknown names
    /// are returned as an error, nothing changed.
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let mut idx = Vec::with_capacity(categories.len());
        for name in categories {
            match LOG_CATEGORIES.iter().position(|c| c.name == *name) {
                Some(i) => idx.push(i),
                None => return Err((*name).to_string()),
            }
        }
        for i in idx {
            self.enabled[i] = on;
        }
        Ok(())
    }

    pub(crate) fn calls_enabled(&self) -> bool {
        self.enabled[LOG_CALLS]
    }

    pub(crate) fn error(&self, message: &str) {
        self.emit(Status::Error, LOG_ERROR, message);
    }

    pub(crate) fn warning(&self, message: &str) {
        self.emit(Status::Warning, LOG_WARNING, message);
    }

    pub(crate) fn call(&self, message: &str) {
        self.emit(Status::Ok, LOG_CALLS, message);
    }

    pub(crate) fn emit(&self, status: Status, category: usize, message: &str) {
        if !self.enabled[category] {
            return;
        }
        emit_to(
            self.sink,
            &self.instance_name,
            status,
            &self.category_names[category],
            message,
        );
    }
}

/// Send one message to a sink (also used before an instance exists, e.g. to
/// report a wrong GUID from Instantiate).
pub(crate) fn emit_to(
    sink: Sink,
    instance_name: &CString,
    status: Status,
    category: &CString,
    message: &str,
) {
    let text = c_text(message);
    // SAFETY: the importer gave these callbacks for exactly this use; every
    // string passed is a valid NUL-terminated C string that outlives the call.
    unsafe {
        match sink {
            Sink::Fmi2 {
                logger: Some(f),
                env,
            } => f(
                env,
                instance_name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            ),
            Sink::Fmi3 {
                logger: Some(f),
                env,
            } => f(env, status as fmi2Status, category.as_ptr(), text.as_ptr()),
            _ => {}
        }
    }
}

/// Report an error before an instance exists.
pub(crate) fn early_error(sink: Sink, instance_name: &str, message: &str) {
    emit_to(
        sink,
        &c_text(instance_name),
        Status::Error,
        &c_text(LOG_CATEGORIES[LOG_ERROR].name),
        message,
    );
}
