//! The 100 Hz loop: absolute deadlines, per cycle read sensors -> safety ->
//! controller doStep -> safety -> write drives -> log, and the summary.

use std::path::Path;

use serde::Serialize;

use crate::backend::Backend;
use crate::config::Config;
use crate::controller::Controller;
use crate::csvlog::{CsvLog, LogError};
use crate::rt::{self, clock, signals, stats::Timing, stats::TimingSummary, RtSetup};
use crate::safety::{Fault, Gravity, Safety};

/// Options of one run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Stop after this many seconds (None: until a signal or the e-stop).
    pub duration: Option<f64>,
    /// Install SIGINT/SIGTERM/SIGUSR1 handlers (off in library tests).
    pub handle_signals: bool,
    /// Apply mlockall / SCHED_FIFO from the config.
    pub realtime: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct FaultEntry {
    pub name: String,
    pub detail: String,
    pub cycle: u64,
    pub time: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct RefusalEntry {
    pub reason: String,
    pub cycle: u64,
    pub time: f64,
}

/// What the run reports (the summary JSON).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub backend: String,
    pub period_s: f64,
    pub cycles: u64,
    pub overruns: u64,
    pub missed_deadlines: u64,
    pub wake_latency_median_us: f64,
    pub wake_latency_p99_us: f64,
    pub wake_latency_max_us: f64,
    pub cycle_time_median_us: f64,
    pub cycle_time_max_us: f64,
    pub faults: Vec<String>,
    pub fault_details: Vec<FaultEntry>,
    /// How the run ended: "duration", "SIGINT", "SIGTERM", "estop".
    pub stop_reason: String,
    pub final_volts: [f64; 4],
    pub realtime: RtSetup,
    pub log_rows: u64,
    pub log_rows_dropped: u64,
    pub resets: u32,
    pub resets_refused: u32,
    /// Every refused reset: why, and when.
    pub reset_refusals: Vec<RefusalEntry>,
    pub backend_statistics: serde_json::Map<String, serde_json::Value>,
    /// The drive facts a log needs to turn volts into actuator force
    /// (`drives.newton_per_volt`, `safety.voltage_limit`, `safety.geometry`),
    /// so a live run can be identified from its log and summary alone.
    pub newton_per_volt: [f64; 4],
    pub voltage_limit: f64,
    pub geometry: String,
}

impl Summary {
    fn new(
        backend: &str,
        period: f64,
        timing: TimingSummary,
        safety: &Safety,
        rt: RtSetup,
    ) -> Summary {
        Summary {
            backend: backend.to_string(),
            period_s: period,
            cycles: timing.cycles,
            overruns: timing.overruns,
            missed_deadlines: 0,
            wake_latency_median_us: timing.wake_latency_median_us,
            wake_latency_p99_us: timing.wake_latency_p99_us,
            wake_latency_max_us: timing.wake_latency_max_us,
            cycle_time_median_us: timing.cycle_time_median_us,
            cycle_time_max_us: timing.cycle_time_max_us,
            faults: safety.fault_names(),
            fault_details: safety
                .history
                .iter()
                .map(|r| FaultEntry {
                    name: r.fault.name().into(),
                    detail: r.fault.to_string(),
                    cycle: r.cycle,
                    time: r.time,
                })
                .collect(),
            stop_reason: String::new(),
            final_volts: [0.0; 4],
            realtime: rt,
            log_rows: 0,
            log_rows_dropped: 0,
            resets: safety.resets,
            resets_refused: safety.resets_refused,
            reset_refusals: safety
                .reset_refusals
                .iter()
                .map(|r| RefusalEntry {
                    reason: r.reason.to_string(),
                    cycle: r.cycle,
                    time: r.time,
                })
                .collect(),
            backend_statistics: serde_json::Map::new(),
            newton_per_volt: [0.0; 4],
            voltage_limit: 0.0,
            geometry: String::new(),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Log(#[from] LogError),
    #[error("safety.geometry: {0}")]
    Geometry(robot::GeometryError),
    #[error("cannot install signal handlers: {0}")]
    Signals(std::io::Error),
}

/// The robot.* columns of the measured signals, in the order of Reading.
pub const MEASURED: [&str; 12] = [
    "q1_c", "q2_c", "q3_c", "q4_c", "x_c", "z_c", "theta_c", "psi_c", "Fx_c", "Fz_c", "My_c",
    "Mz_c",
];

/// Hooks the tests use to act on the loop at a given cycle (fault injection
/// from outside, reset requests).
pub trait CycleHook {
    fn before_read(&mut self, _cycle: u64, _safety: &mut Safety) {}
}

pub struct NoHook;
impl CycleHook for NoHook {}

/// Runs the loop until the duration, a signal or the e-stop ends it. On
/// every way out, zero volts are written last.
pub fn run(
    cfg: &Config,
    backend: &mut dyn Backend,
    controller: &mut Controller,
    opts: &RunOptions,
    log_path: Option<&Path>,
    hook: &mut dyn CycleHook,
) -> Result<Summary, RunError> {
    let period = cfg.r#loop.period_s;
    let period_ns = (period * 1e9).round() as i64;
    if opts.handle_signals {
        signals::install().map_err(RunError::Signals)?;
    }
    let mut columns = vec!["time".to_string()];
    columns.extend(controller.log_columns());
    columns.extend(MEASURED.iter().map(|n| format!("robot.{n}")));
    columns.extend(backend.extra_columns());
    columns.extend(
        [
            "hw.state",
            "hw.u1",
            "hw.u2",
            "hw.u3",
            "hw.u4",
            "hw.wake_latency_us",
            "hw.cycle_time_us",
            "hw.fault_count",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let mut log = match log_path {
        Some(p) => Some(CsvLog::create(p, &columns)?),
        None => None,
    };
    let max_cycles = opts.duration.map(|d| (d / period).round() as u64);
    let mut timing = Timing::new();
    let rt = if opts.realtime {
        rt::setup(
            cfg.r#loop.lock_memory,
            cfg.r#loop.fifo_priority,
            cfg.r#loop.cpu,
        )
    } else {
        RtSetup::default()
    };
    for w in &rt.warnings {
        eprintln!("hw_adapter: warning: {w}");
    }
    let gravity = Gravity::from_config(&cfg.safety, |p| cfg.resolve(std::path::Path::new(p)))
        .map_err(RunError::Geometry)?;
    let mut safety = Safety::new(&cfg.safety, gravity, cfg.drives.newton_per_volt, period);
    let mut step: u64 = 0;
    let mut missed: u64 = 0;
    let mut slot: i64 = 1;
    let mut stop_reason = String::from("duration");
    let start = clock::now_ns();
    loop {
        if max_cycles.is_some_and(|m| step >= m) {
            break;
        }
        let deadline = start + slot * period_ns;
        clock::sleep_until(deadline, || signals::stop_signal().is_some());
        let wake = clock::now_ns();
        let latency = wake - deadline;
        let t = step as f64 * period;

        hook.before_read(step, &mut safety);
        if opts.handle_signals && signals::take_reset() {
            safety.request_reset();
        }
        let reading = backend.read(t);
        let estop = backend.estop_active();
        safety.observe(step, t, &reading, estop);
        let stop = if opts.handle_signals {
            signals::stop_signal()
        } else {
            None
        };
        if let Some(sig) = stop {
            safety.raise(Fault::Signal { signal: sig });
        }
        let stepped = controller.step(t, period, &cfg.reference, &reading);
        safety.note_command(controller.joint_command());
        let u = match stepped {
            Ok(u) => {
                if !safety.faulted() {
                    safety.check_command(u);
                }
                u
            }
            Err(e) => {
                safety.raise(Fault::Controller {
                    detail: e.to_string(),
                });
                [0.0; 4]
            }
        };
        let mut volts = safety.output(u, reading.q_c.value);
        if let Err(f) = backend.write(volts) {
            safety.raise(f);
            volts = [0.0; 4];
            // A failed write leaves the outputs unknown: try zero once more.
            let _ = backend.write(volts);
        }
        let end = clock::now_ns();
        let cycle_ns = end - wake;
        let overrun = end > deadline + period_ns;
        timing.record(latency, cycle_ns, overrun);

        if let Some(l) = log.as_mut() {
            if let Some(mut row) = l.row() {
                row.push(t);
                row.extend_from_slice(controller.log_values());
                row.extend_from_slice(&reading.q_c.value);
                row.extend_from_slice(&reading.x_c.value);
                row.extend_from_slice(&reading.f_c.value);
                backend.extra_values(&mut row);
                row.push(safety.state().code());
                row.extend_from_slice(&volts);
                row.push(latency as f64 / 1e3);
                row.push(cycle_ns as f64 / 1e3);
                row.push(safety.history.len() as f64);
                l.push(row);
            }
        }

        step += 1;
        slot += 1;
        // After an overrun, skip the deadlines already past instead of
        // running a burst of late cycles; the FMU time stays continuous.
        let now = clock::now_ns();
        while start + slot * period_ns < now {
            slot += 1;
            missed += 1;
        }
        if let Some(sig) = stop {
            stop_reason = sig.to_string();
            break;
        }
        if estop {
            stop_reason = "estop".into();
            break;
        }
    }
    // Whatever ended the run, the drives get zero volts last.
    let final_write = backend.write([0.0; 4]);
    controller.terminate();
    let mut summary = Summary::new(backend.name(), period, timing.summary(), &safety, rt);
    summary.stop_reason = stop_reason;
    summary.missed_deadlines = missed;
    summary.newton_per_volt = cfg.drives.newton_per_volt;
    summary.voltage_limit = cfg.safety.voltage_limit;
    summary.geometry = cfg.safety.geometry.clone();
    summary.final_volts = [0.0; 4];
    if let Err(f) = final_write {
        // Recorded, not raised: the run is over and nothing else can be written.
        summary.fault_details.push(FaultEntry {
            name: f.name().into(),
            detail: f.to_string(),
            cycle: step,
            time: step as f64 * period,
        });
    }
    summary.backend_statistics = backend.statistics();
    if let Some(l) = log {
        summary.log_rows_dropped = l.dropped;
        summary.log_rows = l.finish()?;
    }
    Ok(summary)
}
