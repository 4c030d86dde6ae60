//! The status codes FMI functions return (same numbering in FMI 2 and 3).

use fmi_abi::fmi2::{fmi2Discard, fmi2Error, fmi2OK, fmi2Pending, fmi2Status, fmi2Warning};
use fmi_abi::fmi3::{fmi3Discard, fmi3Error, fmi3Fatal, fmi3OK, fmi3Warning};

// One decoding serves both standards because their numbering agrees.
const _: () = assert!(
    fmi2OK == fmi3OK
        && fmi2Warning == fmi3Warning
        && fmi2Discard == fmi3Discard
        && fmi2Error == fmi3Error
        && fmi_abi::fmi2::fmi2Fatal == fmi3Fatal
);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    /// FMI 2 only (asynchronous doStep).
    Pending,
}

impl Status {
    /// A status as an FMU returned it (`fmi2Status` and `fmi3Status` are
    /// numbered alike; only FMI 2 has `fmi2Pending`).
    #[allow(non_upper_case_globals)] // the header's enumerator names as patterns
    pub(crate) fn from_raw(raw: fmi2Status) -> Status {
        match raw {
            fmi2OK => Status::Ok,
            fmi2Warning => Status::Warning,
            fmi2Discard => Status::Discard,
            fmi2Error => Status::Error,
            fmi2Pending => Status::Pending,
            // fmi2Fatal and anything out of range: treat as the worst case.
            _ => Status::Fatal,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "OK",
            Status::Warning => "Warning",
            Status::Discard => "Discard",
            Status::Error => "Error",
            Status::Fatal => "Fatal",
            Status::Pending => "Pending",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
