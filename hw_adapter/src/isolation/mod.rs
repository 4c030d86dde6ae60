//! Where the controller FMU runs, seen from the loop: `ControllerLink` is
//! one control step with a deadline (and a live parameter change before
//! it), implemented in-process by
//! `Controller` (unsafe: the FMU shares the loop's thread) and out of
//! process by `Hosted` (the FMU in `hw_adapter host-controller`, one
//! shared-memory exchange per cycle, see `shm`).

pub mod host;
pub mod parent;
pub mod shm;

pub use parent::{Hosted, HostedError};

use crate::backend::Reading;
use crate::config::ReferenceConfig;
use crate::controller::{Controller, SetResult};
use crate::rt::stats::Histogram;
use crate::safety::Fault;

/// What one step of the controller gave the loop.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// The drive voltages it asks for (judged by the safety layer).
    Volts([f64; 4]),
    /// It failed this cycle (error status, crash, hang, exit, NaN): the
    /// fault to latch. A hosted controller is killed and reaped before this
    /// returns.
    Failed(Fault),
    /// It failed earlier and is no longer stepped.
    Unavailable,
    /// A stop signal arrived while waiting for it.
    Stopped(&'static str),
}

/// What the controller made of a live parameter change.
// The refusal's text is carried inline so that the loop never allocates
// for it (boxing it would).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum SetOutcome {
    /// Applied: the value before and the value read back after.
    Applied { old: f64, new: f64 },
    /// The FMU refused the value and kept `old`; not a fault.
    Refused { old: f64, reason: Reason },
    /// The controller failed on it (crash, hang, fatal status): the fault
    /// to latch, as for a failed step.
    Failed(Fault),
    /// It failed earlier and is no longer stepped.
    Unavailable,
    /// A stop signal arrived while waiting for it.
    Stopped(&'static str),
}

/// A refusal's text in a fixed buffer, so that the loop can carry it to
/// the control socket without allocating (longer texts are cut at a
/// character boundary).
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Reason {
    len: usize,
    bytes: [u8; Reason::CAPACITY],
}

impl Reason {
    pub const CAPACITY: usize = 480;

    pub fn from_bytes(b: &[u8]) -> Reason {
        let text = String::from_utf8_lossy(b);
        Reason::new(&text)
    }

    pub fn new(text: &str) -> Reason {
        let mut len = text.len().min(Reason::CAPACITY);
        while !text.is_char_boundary(len) {
            len -= 1;
        }
        let mut bytes = [0; Reason::CAPACITY];
        bytes[..len].copy_from_slice(&text.as_bytes()[..len]);
        Reason { len, bytes }
    }

    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl std::fmt::Debug for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The exchange's cost, for the summary and the bench.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct ExchangeSummary {
    pub exchanges: u64,
    /// Request published to answer seen, in the loop (us).
    pub round_trip_median_us: f64,
    pub round_trip_p99_us: f64,
    pub round_trip_max_us: f64,
    /// The host's time in set inputs + doStep + get outputs (us).
    pub host_step_median_us: f64,
    /// Round trip minus the host's step: what isolation costs per cycle (us).
    pub overhead_median_us: f64,
    pub overhead_p99_us: f64,
}

/// Round trips, host step times and their difference.
#[derive(Debug, Clone, Default)]
pub struct ExchangeTiming {
    round_trip: Histogram,
    host_step: Histogram,
    overhead: Histogram,
}

impl ExchangeTiming {
    pub fn record(&mut self, round_trip_ns: i64, host_step_ns: i64) {
        self.round_trip.add(round_trip_ns);
        self.host_step.add(host_step_ns);
        self.overhead.add(round_trip_ns - host_step_ns);
    }

    pub fn summary(&self) -> ExchangeSummary {
        ExchangeSummary {
            exchanges: self.round_trip.count(),
            round_trip_median_us: self.round_trip.percentile_us(0.5),
            round_trip_p99_us: self.round_trip.percentile_us(0.99),
            round_trip_max_us: self.round_trip.max_us(),
            host_step_median_us: self.host_step.percentile_us(0.5),
            overhead_median_us: self.overhead.percentile_us(0.5),
            overhead_p99_us: self.overhead.percentile_us(0.99),
        }
    }
}

/// The loop's view of the controller.
pub trait ControllerLink {
    /// "process" or "in_process".
    fn isolation(&self) -> &'static str;
    /// `controller.<name>` log columns.
    fn log_columns(&self) -> Vec<String>;
    /// One control step at loop time `t`. `deadline_ns` (CLOCK_MONOTONIC)
    /// is when the outputs must be there; `stop` reports a stop signal.
    /// An in-process controller cannot be interrupted and ignores both.
    fn step(
        &mut self,
        t: f64,
        h: f64,
        reference: &ReferenceConfig,
        reading: &Reading,
        deadline_ns: i64,
        stop: &dyn Fn() -> Option<&'static str>,
    ) -> StepOutcome;
    /// Sets the parameter `vr` to `value` (Integer and Boolean as whole
    /// numbers) between two steps, by `deadline_ns` like a step.
    fn set_parameter(
        &mut self,
        vr: u32,
        value: f64,
        deadline_ns: i64,
        stop: &dyn Fn() -> Option<&'static str>,
    ) -> SetOutcome;
    /// q1_d..q4_d of the last successful step.
    fn joint_command(&self) -> Option<[f64; 4]>;
    /// The values of `log_columns` (NaN once the controller is gone).
    fn log_values(&self) -> &[f64];
    /// Ends the controller (fmi2Terminate; a host process is also reaped).
    fn finish(&mut self);
    /// The exchange's cost (out of process only).
    fn exchange(&self) -> Option<ExchangeSummary> {
        None
    }
}

impl ControllerLink for Controller {
    fn isolation(&self) -> &'static str {
        "in_process"
    }
    fn log_columns(&self) -> Vec<String> {
        Controller::log_columns(self)
    }
    fn step(
        &mut self,
        t: f64,
        h: f64,
        reference: &ReferenceConfig,
        reading: &Reading,
        _deadline_ns: i64,
        _stop: &dyn Fn() -> Option<&'static str>,
    ) -> StepOutcome {
        match Controller::step(self, t, h, reference, reading) {
            Ok(u) => StepOutcome::Volts(u),
            Err(e) => StepOutcome::Failed(Fault::Controller {
                detail: e.to_string(),
            }),
        }
    }
    fn set_parameter(
        &mut self,
        vr: u32,
        value: f64,
        _deadline_ns: i64,
        _stop: &dyn Fn() -> Option<&'static str>,
    ) -> SetOutcome {
        match Controller::set_parameter(self, vr, value) {
            Ok(SetResult::Applied { old, new }) => SetOutcome::Applied { old, new },
            Ok(SetResult::Refused { old, reason }) => SetOutcome::Refused {
                old,
                reason: Reason::new(&reason.to_string()),
            },
            Err(e) => SetOutcome::Failed(Fault::Controller {
                detail: e.to_string(),
            }),
        }
    }
    fn joint_command(&self) -> Option<[f64; 4]> {
        Controller::joint_command(self)
    }
    fn log_values(&self) -> &[f64] {
        Controller::log_values(self)
    }
    fn finish(&mut self) {
        self.terminate();
    }
}

/// The controller's 20 inputs in `controller::INPUTS` order.
pub fn pack_inputs(reference: &ReferenceConfig, r: &Reading) -> [f64; 20] {
    let mut v = [0.0; 20];
    v[0..4].copy_from_slice(&reference.pose);
    v[4..8].copy_from_slice(&reference.wrench);
    v[8..12].copy_from_slice(&r.f_c.value);
    v[12..16].copy_from_slice(&r.x_c.value);
    v[16..20].copy_from_slice(&r.q_c.value);
    v
}

/// Short names of the signals a host may die of.
pub fn signal_name(sig: i32) -> String {
    let n = match sig {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGBUS => "SIGBUS",
        libc::SIGFPE => "SIGFPE",
        libc::SIGILL => "SIGILL",
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        libc::SIGPIPE => "SIGPIPE",
        libc::SIGTRAP => "SIGTRAP",
        _ => return format!("signal {sig}"),
    };
    n.to_string()
}
