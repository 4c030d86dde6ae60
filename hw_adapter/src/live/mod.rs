//! Live parameter changes while the loop runs.
//!
//! A client asks on the control socket (`server`, a Unix domain socket,
//! one line per request); the server thread checks the change against the
//! controller FMU's table (`table`) and queues it; the loop takes at most
//! `control.max_per_cycle` changes per cycle from the queue, between two
//! doSteps, hands each to the controller (in the host process: a
//! SET_PARAMETER exchange, see `isolation::shm`), and queues the answer
//! back. The server answers the client and writes the change, accepted or
//! refused, with its cycle and time to the parameter log and the summary.
//!
//! The two queues are bounded `sync_channel`s used without blocking on
//! both ends (`try_send`/`try_recv`, the server polls): the loop never
//! waits on them, never allocates for them, and no waker lock is taken.

pub mod client;
pub mod server;
pub mod table;

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender};
use std::sync::Arc;

use crate::isolation::{Reason, SetOutcome};

pub use client::Client;
pub use server::{ChangeRecord, ControlServer, LiveError, ServerOptions};
pub use table::{Checked, Refusal, Tunables};

/// The controller's parameter values by name, from its log columns and
/// values as opened (what `get` answers before any change).
pub fn parameter_values(columns: &[String], values: &[f64]) -> HashMap<String, f64> {
    let t = Tunables::new();
    columns
        .iter()
        .zip(values)
        .filter_map(|(c, v)| {
            let name = c.strip_prefix("controller.")?;
            t.parameter(name).map(|_| (name.to_string(), *v))
        })
        .collect()
}

/// A checked change on its way to the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetRequest {
    pub id: u64,
    pub change: Checked,
    /// The loop's cycle when the server received it.
    pub received_cycle: u64,
}

/// What became of a change.
// The refusal's text is carried inline so that the loop never allocates
// for it (boxing it would).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    Applied {
        old: f64,
        new: f64,
    },
    /// The FMU refused it and kept `old`.
    Refused {
        old: f64,
        reason: Reason,
    },
    /// The controller failed on it (the fault is in the summary) or was
    /// already gone, or the run stopped first.
    NotApplied {
        reason: Reason,
    },
}

/// The loop's answer: the cycle whose doStep first ran with the change
/// (it was applied right before it) and that cycle's time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetAnswer {
    pub request: SetRequest,
    pub cycle: u64,
    pub time: f64,
    pub outcome: Outcome,
}

/// The loop's end of the queues.
pub struct LoopSide {
    requests: Receiver<SetRequest>,
    answers: SyncSender<SetAnswer>,
    cycle: Arc<AtomicU64>,
    /// Changes applied per cycle at most; the rest wait for the next one.
    pub max_per_cycle: usize,
    /// Answers the server had no room for (it always has: the queue of
    /// answers is longer than that of requests).
    pub answers_dropped: u64,
}

impl LoopSide {
    /// Says which cycle is running (for the times of refusals the server
    /// gives itself).
    pub fn publish_cycle(&self, cycle: u64) {
        self.cycle.store(cycle, Ordering::Relaxed);
    }

    /// The next queued change, if any (never waits).
    pub fn next(&self) -> Option<SetRequest> {
        self.requests.try_recv().ok()
    }

    /// Queues the answer to `request` (never waits).
    pub fn answer(&mut self, request: SetRequest, cycle: u64, time: f64, outcome: &SetOutcome) {
        let outcome = match outcome {
            SetOutcome::Applied { old, new } => Outcome::Applied {
                old: *old,
                new: *new,
            },
            SetOutcome::Refused { old, reason } => Outcome::Refused {
                old: *old,
                reason: *reason,
            },
            // A failure is rare and the fault's text is built anyway.
            SetOutcome::Failed(f) => Outcome::NotApplied {
                reason: Reason::new(&format!("the controller failed on it: {f}")),
            },
            SetOutcome::Unavailable => Outcome::NotApplied {
                reason: Reason::new("the controller is no longer running"),
            },
            SetOutcome::Stopped(_) => Outcome::NotApplied {
                reason: Reason::new("the run was stopping"),
            },
        };
        let a = SetAnswer {
            request,
            cycle,
            time,
            outcome,
        };
        if self.answers.try_send(a).is_err() {
            self.answers_dropped += 1;
        }
    }
}
