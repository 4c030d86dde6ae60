//! What a run is asked to do and what it reports: the algorithm, the run
//! options and the summaries of a finished or failed run, apart from the master that uses them.

use std::time::Duration;

use fmi_import::InstanceOptions;

use crate::error::CosimError;
use crate::input::InputTable;
use crate::results::Results;
use crate::system::SystemSpec;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// All components step from the same inputs (outputs of the previous communication point).
    Jacobi,
    /// Components step one after another in connection order, each using the newest outputs.
    GaussSeidel,
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Algorithm, String> {
        match s {
            "jacobi" => Ok(Algorithm::Jacobi),
            "gauss-seidel" | "gs" => Ok(Algorithm::GaussSeidel),
            _ => Err(format!("unknown algorithm \"{s}\" (jacobi, gauss-seidel)")),
        }
    }
}

#[derive(Clone)]
pub struct RunOptions {
    pub start_time: f64,
    pub stop_time: f64,
    /// The base communication step.
    pub step: f64,
    pub algorithm: Algorithm,
    /// Component steps (integer multiples of `step`); others use `step`.
    pub component_steps: Vec<(usize, f64)>,
    /// Variables to record; `None` records every output.
    pub outputs: Option<Vec<(usize, usize)>>,
    /// Record every n-th communication point (0: only start and end).
    pub record_every: u64,
    pub input: Option<InputTable>,
    pub instance: InstanceOptions,
    pub init_tolerance: f64,
    pub max_init_iterations: usize,
    /// FMI 3: let FMUs return early at events (the master then completes the step).
    pub early_return: bool,
    /// Set from elsewhere (a signal handler) to stop the run at the next
    /// communication point; the run then ends with [`CosimError::Interrupted`].
    pub cancel: Option<&'static std::sync::atomic::AtomicBool>,
    /// A step an FMU discards is retried from the state saved before it, in
    /// two halves, up to this many times nested (0: a discard ends the run).
    /// Only for components that can get and set their state; costs a state
    /// save per step of those components.
    pub retry_discarded: u32,
}

impl RunOptions {
    /// Options from the system's defaults: its experiment, else 0..1 s with 1 ms steps.
    pub fn for_system(sys: &SystemSpec) -> RunOptions {
        let start = sys.start_time.unwrap_or(0.0);
        let stop = sys.stop_time.unwrap_or(start + 1.0);
        let step = sys.step_size.unwrap_or(((stop - start) / 500.0).min(1e-3));
        RunOptions {
            start_time: start,
            stop_time: stop,
            step,
            algorithm: Algorithm::Jacobi,
            component_steps: sys.component_steps.clone(),
            outputs: None,
            record_every: 1,
            input: None,
            instance: InstanceOptions::default(),
            init_tolerance: 1e-10,
            max_init_iterations: 1000,
            early_return: false,
            cancel: None,
            retry_discarded: 0,
        }
    }
}

/// What a finished run reports when its rows went to a [`RowSink`](crate::results::RowSink).
#[derive(Debug, Clone)]
pub struct RunStats {
    /// Base communication steps taken.
    pub steps: u64,
    pub wall: Duration,
    pub init_iterations: usize,
    /// Simulated time reached.
    pub end_time: f64,
    /// A component that asked to end the simulation, and when.
    pub terminated_by: Option<(String, f64)>,
    /// Components whose discarded steps were retried, and how many times.
    pub retried: Vec<(String, u64)>,
}

impl RunStats {
    pub fn real_time_factor(&self, start: f64) -> f64 {
        (self.end_time - start) / self.wall.as_secs_f64().max(1e-12)
    }
}

/// What a finished run reports.
#[derive(Debug)]
pub struct RunSummary {
    pub results: Results,
    /// Base communication steps taken.
    pub steps: u64,
    pub wall: Duration,
    pub init_iterations: usize,
    /// Simulated time reached.
    pub end_time: f64,
    /// A component that asked to end the simulation, and when.
    pub terminated_by: Option<(String, f64)>,
}

impl RunSummary {
    pub fn real_time_factor(&self, start: f64) -> f64 {
        (self.end_time - start) / self.wall.as_secs_f64().max(1e-12)
    }
}

/// A run that failed, with the rows it computed before the failure.
#[derive(Debug)]
pub struct RunFailure {
    pub error: CosimError,
    pub results: Results,
}
