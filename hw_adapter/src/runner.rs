//! The 100 Hz loop: absolute deadlines, per cycle read sensors -> safety ->
//! live parameter changes -> controller doStep -> safety -> write drives ->
//! log, and the summary.

use std::path::Path;
use std::time::Duration;

use serde::Serialize;

use crate::backend::Backend;
use crate::config::{Config, LogErrorPolicy};
use crate::csvlog::{CsvLog, LogError};
use crate::isolation::{ControllerLink, ExchangeSummary, SetOutcome, StepOutcome};
use crate::live::{self, ChangeRecord, ControlServer, LiveError, ServerOptions};
use crate::rt::{self, clock, signals, stats::Timing, stats::TimingSummary, RtSetup};
use crate::safety::{Fault, Gravity, Safety};
use crate::watchdog::Watchdog;

/// Options of one run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Stop after this many seconds (None: until a signal or the e-stop).
    pub duration: Option<f64>,
    /// Install SIGINT/SIGTERM/SIGUSR1 handlers (off in library tests).
    pub handle_signals: bool,
    /// Apply mlockall / SCHED_FIFO from the config.
    pub realtime: bool,
    /// The `hw_adapter` executable that hosts an out-of-process controller.
    pub host_executable: Option<std::path::PathBuf>,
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
    /// How the run ended: "duration", "SIGINT", "SIGTERM", "estop",
    /// "watchdog", "log_write".
    pub stop_reason: String,
    /// The volts last written successfully to each drive.
    pub final_volts: [f64; 4],
    /// Where the controller ran: "process" or "in_process".
    pub controller_isolation: String,
    /// The shared-memory exchange's cost per cycle (out of process).
    pub exchange: Option<ExchangeSummary>,
    pub realtime: RtSetup,
    pub log_rows: u64,
    pub log_rows_dropped: u64,
    pub resets: u32,
    pub resets_refused: u32,
    /// Every refused reset: why, and when.
    pub reset_refusals: Vec<RefusalEntry>,
    pub backend_statistics: serde_json::Map<String, serde_json::Value>,
    /// The control socket the run listened on (live parameter changes).
    pub control_socket: Option<String>,
    /// Every live parameter change asked for, applied or refused, in order.
    pub parameter_changes: Vec<ChangeRecord>,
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
            controller_isolation: String::new(),
            exchange: None,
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
            control_socket: None,
            parameter_changes: Vec::new(),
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
    #[error("cannot start the watchdog process: {0}")]
    Watchdog(std::io::Error),
    #[error(transparent)]
    Control(#[from] LiveError),
    #[error("sensors not ready: no valid sample within io.sensor_ready_timeout_s = {timeout_s} s: {detail}")]
    SensorsNotReady { timeout_s: f64, detail: String },
    #[error("{0} received while waiting for the sensors; the loop never ran")]
    StoppedBeforeStart(&'static str),
}

/// Waits, before the first cycle and with the drives at zero, until one
/// reading has a valid value of every sensor (a stream's first frame may
/// arrive some milliseconds after its start request; the loop must not
/// begin on "no sample yet"). Bounded by `timeout_s`; on expiry the error
/// names each sensor without a valid value, its last fault and, when that
/// is only "stale", the last other fault it gave (e.g. every frame
/// malformed), which says why.
fn await_sensors(
    backend: &mut dyn Backend,
    timeout_s: f64,
    stop_signal: &dyn Fn() -> Option<&'static str>,
) -> Result<(), RunError> {
    let begin = clock::now_ns();
    let timeout_ns = (timeout_s * 1e9).round() as i64;
    let mut cause: [Option<Fault>; 3] = [None, None, None];
    loop {
        let Some(reading) = backend.read_before_start() else {
            return Ok(());
        };
        let sensors = reading.sensors();
        if sensors.iter().all(|(_, v)| v.is_ok()) {
            return Ok(());
        }
        for ((_, v), c) in sensors.iter().zip(&mut cause) {
            if let Some(f) = v.fault.as_ref().filter(|f| !f.is_stale()) {
                *c = Some(f.clone());
            }
        }
        if let Some(sig) = stop_signal() {
            return Err(RunError::StoppedBeforeStart(sig));
        }
        if clock::now_ns() - begin >= timeout_ns {
            let detail = sensors
                .iter()
                .zip(&cause)
                .filter_map(|((name, v), c)| {
                    let f = v.fault.as_ref()?;
                    Some(match c {
                        Some(c) if f.is_stale() => format!("{name}: {f}, after {c}"),
                        _ => format!("{name}: {f}"),
                    })
                })
                .collect::<Vec<_>>()
                .join("; ");
            return Err(RunError::SensorsNotReady { timeout_s, detail });
        }
        std::thread::sleep(Duration::from_millis(1));
    }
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
/// every way out, zero volts are written last. Errors are returned only for
/// what fails before the loop starts (nothing energised then); whatever
/// fails later is a fault in the summary.
pub fn run(
    cfg: &Config,
    backend: &mut dyn Backend,
    controller: &mut dyn ControllerLink,
    opts: &RunOptions,
    log_path: Option<&Path>,
    hook: &mut dyn CycleHook,
) -> Result<Summary, RunError> {
    run_live(cfg, backend, controller, opts, log_path, hook, None)
}

/// `run` with a control socket (`control`): live parameter changes are
/// taken from its queue, at most `max_per_cycle` per cycle, each handed to
/// the controller after the readings are judged and before the cycle's
/// doStep, so that doStep is the first to run with it. A refused change is
/// answered and leaves the loop as it was; a controller that fails on one
/// is a controller fault, as for a failed step. The socket listens from
/// just before the first cycle (after the watchdog's fork and the log's
/// creation) until the loop has ended; the summary lists every change.
pub fn run_live(
    cfg: &Config,
    backend: &mut dyn Backend,
    controller: &mut dyn ControllerLink,
    opts: &RunOptions,
    log_path: Option<&Path>,
    hook: &mut dyn CycleHook,
    control: Option<&ServerOptions>,
) -> Result<Summary, RunError> {
    let period = cfg.r#loop.period_s;
    let period_ns = (period * 1e9).round() as i64;
    let step_deadline_ns = (cfg.controller.deadline(period) * 1e9).round() as i64;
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
    let stop_signal = || {
        if opts.handle_signals {
            signals::stop_signal()
        } else {
            None
        }
    };
    await_sensors(backend, cfg.io.sensor_ready_timeout_s, &stop_signal)?;
    // The watchdog is forked before the log thread exists and before any
    // volts but zero are written; it shares the open output card.
    let watchdog = if backend.drives_hardware() {
        let zero = &mut || backend.write([0.0; 4]).is_ok();
        Some(Watchdog::start(cfg.watchdog.timeout_s, zero).map_err(RunError::Watchdog)?)
    } else {
        None
    };
    // The log, then the control socket; if either fails nothing runs.
    let opened = (|| -> Result<_, RunError> {
        let log = match log_path {
            Some(p) => Some(CsvLog::create(
                p,
                &columns,
                Duration::from_secs_f64(cfg.log.flush_interval_s),
            )?),
            None => None,
        };
        let server = match control {
            Some(o) => {
                let current =
                    live::parameter_values(&controller.log_columns(), controller.log_values());
                Some(ControlServer::start(o, current)?)
            }
            None => None,
        };
        Ok((log, server))
    })();
    let (mut log, mut server) = match opened {
        Ok(opened) => opened,
        Err(e) => {
            if let Some(w) = watchdog {
                w.finish();
            }
            return Err(e);
        }
    };
    let mut live = server.as_mut().map(|(_, side)| side);
    let mut step: u64 = 0;
    let mut missed: u64 = 0;
    let mut slot: i64 = 1;
    let mut stop_reason = String::from("duration");
    let mut last_written = [0.0; 4];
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
        let mut stop: Option<String> = None;
        if let Some(sig) = stop_signal() {
            safety.raise(Fault::Signal { signal: sig });
            stop = Some(sig.to_string());
        }
        if let Some(silent_ms) = watchdog.as_ref().and_then(|w| w.tripped()) {
            safety.raise(Fault::Watchdog { silent_ms });
            stop.get_or_insert_with(|| "watchdog".into());
        }
        if let Some(detail) = log.as_mut().and_then(|l| l.failure()) {
            let f = Fault::LogWrite { detail };
            match cfg.log.on_error {
                LogErrorPolicy::Stop => {
                    safety.raise(f);
                    stop.get_or_insert_with(|| "log_write".into());
                }
                LogErrorPolicy::Continue => safety.record(f),
            }
        }
        if let Some(live) = live.as_deref_mut() {
            live.publish_cycle(step);
            for _ in 0..live.max_per_cycle {
                if stop.is_some() {
                    break;
                }
                let Some(req) = live.next() else { break };
                let c = req.change;
                let outcome =
                    controller.set_parameter(c.vr, c.value, wake + step_deadline_ns, &stop_signal);
                live.answer(req, step, t, &outcome);
                match outcome {
                    SetOutcome::Failed(f) => safety.raise(f),
                    SetOutcome::Stopped(sig) => {
                        safety.raise(Fault::Signal { signal: sig });
                        stop = Some(sig.to_string());
                    }
                    SetOutcome::Applied { .. }
                    | SetOutcome::Refused { .. }
                    | SetOutcome::Unavailable => {}
                }
            }
        }
        // Once the run is ending the controller's answer is not needed.
        let outcome = if stop.is_some() {
            StepOutcome::Unavailable
        } else {
            controller.step(
                t,
                period,
                &cfg.reference,
                &reading,
                wake + step_deadline_ns,
                &stop_signal,
            )
        };
        let u = match outcome {
            StepOutcome::Volts(u) => {
                safety.note_command(controller.joint_command());
                if !safety.faulted() {
                    safety.check_command(u);
                }
                u
            }
            StepOutcome::Failed(f) => {
                safety.note_command(None);
                safety.raise(f);
                [0.0; 4]
            }
            StepOutcome::Unavailable => {
                safety.note_command(None);
                [0.0; 4]
            }
            StepOutcome::Stopped(sig) => {
                safety.note_command(None);
                safety.raise(Fault::Signal { signal: sig });
                stop = Some(sig.to_string());
                [0.0; 4]
            }
        };
        let mut volts = safety.output(u, reading.q_c.value);
        match backend.write(volts) {
            Ok(()) => last_written = volts,
            Err(f) => {
                safety.raise(f);
                volts = [0.0; 4];
                // A failed write leaves the outputs unknown: try zero once more.
                if backend.write(volts).is_ok() {
                    last_written = volts;
                }
            }
        }
        // The heartbeat says "the drives were written this cycle": the
        // watchdog's silence starts after the first write.
        if let Some(w) = &watchdog {
            w.beat();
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
        if let Some(reason) = stop {
            stop_reason = reason;
            break;
        }
        if estop {
            stop_reason = "estop".into();
            break;
        }
    }
    // Whatever ended the run, the drives get zero volts last.
    let final_write = backend.write([0.0; 4]);
    if final_write.is_ok() {
        last_written = [0.0; 4];
    }
    if let Some(w) = watchdog {
        w.finish();
    }
    controller.finish();
    let mut summary = Summary::new(backend.name(), period, timing.summary(), &safety, rt);
    if let Some((server, side)) = server {
        // The loop's side goes first: the server then answers what the
        // loop never took.
        drop(side);
        summary.control_socket = server.socket.as_ref().map(|p| p.display().to_string());
        summary.parameter_changes = server.finish();
    }
    summary.stop_reason = stop_reason;
    summary.missed_deadlines = missed;
    summary.newton_per_volt = cfg.drives.newton_per_volt;
    summary.voltage_limit = cfg.safety.voltage_limit;
    summary.geometry = cfg.safety.geometry.clone();
    summary.final_volts = last_written;
    summary.controller_isolation = controller.isolation().into();
    summary.exchange = controller.exchange();
    let mut late_fault = |f: Fault| {
        // Recorded, not raised: the run is over and nothing else can be written.
        if !summary.faults.iter().any(|n| n == f.name()) {
            summary.faults.push(f.name().into());
        }
        summary.fault_details.push(FaultEntry {
            name: f.name().into(),
            detail: f.to_string(),
            cycle: step,
            time: step as f64 * period,
        });
    };
    if let Err(f) = final_write {
        late_fault(f);
    }
    let mut log_rows = (0, 0);
    if let Some(l) = log {
        let dropped = l.dropped;
        match l.finish() {
            Ok(rows) => log_rows = (rows, dropped),
            Err(e) => late_fault(Fault::LogWrite {
                detail: e.to_string(),
            }),
        }
    }
    summary.log_rows = log_rows.0;
    summary.log_rows_dropped = log_rows.1;
    summary.backend_statistics = backend.statistics();
    Ok(summary)
}
