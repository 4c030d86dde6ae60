//! `hw_adapter`: the controller FMU live at 100 Hz.
//!
//! `hw_adapter run --config FILE [--duration S] [--log CSV] [--summary JSON]
//! [--control-socket P]` runs the loop; `hw_adapter set --socket P
//! NAME=VALUE...` changes the running controller's tunable parameters;
//! `hw_adapter loopback natnet|netft ...` serves the sensor wire formats on
//! 127.0.0.1 for bench checks and the cross-check tests.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};

use hw_adapter::config::Config;
use hw_adapter::loopback::{
    self, NatNetScene, NatNetServer, NatNetServerOptions, RdtScene, RdtServer,
};
use hw_adapter::natnet;
use hw_adapter::runner::RunOptions;
use hw_adapter::session;

#[derive(Parser)]
#[command(
    name = "hw_adapter",
    version,
    about = "Runs the controller FMU live at 100 Hz against the robot or the plant FMU"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the real-time loop.
    Run {
        #[arg(long)]
        config: PathBuf,
        /// Seconds to run (default: until SIGINT/SIGTERM or the e-stop).
        #[arg(long)]
        duration: Option<f64>,
        /// CSV log, one row per cycle (harness column names).
        #[arg(long)]
        log: Option<PathBuf>,
        /// Summary JSON (cycles, overruns, latencies, faults).
        #[arg(long)]
        summary: Option<PathBuf>,
        /// Listen for live parameter changes here (overrides
        /// `control.socket`; default: beside the log, `run.csv` -> `run.sock`).
        #[arg(long)]
        control_socket: Option<PathBuf>,
        /// Watch this TOML file of NAME = value tunables (overrides
        /// `control.parameter_file`).
        #[arg(long)]
        parameter_file: Option<PathBuf>,
    },
    /// Change tunable parameters of a running `run` through its control socket.
    Set {
        /// The run's control socket.
        #[arg(long)]
        socket: PathBuf,
        /// List the tunable parameters with their bounds and values instead.
        #[arg(long)]
        list: bool,
        /// NAME=VALUE, applied in this order (each from the next cycle on).
        assignments: Vec<String>,
    },
    /// Host the controller FMU for a running `run` (started by it, not by hand).
    #[command(hide = true)]
    HostController {
        #[arg(long)]
        config: PathBuf,
        /// The shared region's file descriptor.
        #[arg(long)]
        shm_fd: i32,
    },
    /// Serve a sensor's wire format on 127.0.0.1.
    Loopback {
        #[command(subcommand)]
        server: Loopback,
    },
}

#[derive(Subcommand)]
enum Loopback {
    /// A NatNet (Motive) server streaming two rigid bodies (ids 1 and 2).
    Natnet {
        #[arg(long, default_value_t = 1510)]
        port: u16,
        #[arg(long, default_value = "4.1")]
        version: String,
        #[arg(long, default_value_t = 120.0)]
        rate: f64,
        /// Pose of the mobile body relative to the fixed one: x,z,theta,psi.
        #[arg(long, default_value = "0,0.75,0,0", value_delimiter = ',')]
        pose: Vec<f64>,
        /// Stream to this multicast group on the given data port instead.
        #[arg(long)]
        multicast: Option<String>,
        #[arg(long, default_value_t = 1511)]
        data_port: u16,
        #[arg(long, default_value_t = 10.0)]
        duration: f64,
    },
    /// A Net F/T RDT server.
    Netft {
        #[arg(long, default_value_t = 49152)]
        port: u16,
        #[arg(long, default_value_t = 1000.0)]
        rate: f64,
        /// Load in counts: Fx,Fy,Fz,Tx,Ty,Tz.
        #[arg(
            long,
            default_value = "0,0,0,0,0,0",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        counts: Vec<i32>,
        #[arg(long, default_value_t = 10.0)]
        duration: f64,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            config,
            duration,
            log,
            summary,
            control_socket,
            parameter_file,
        } => run(
            config,
            duration,
            log,
            summary,
            control_socket,
            parameter_file,
        ),
        Command::Set {
            socket,
            list,
            assignments,
        } => set(&socket, list, &assignments),
        Command::HostController { config, shm_fd } => {
            match hw_adapter::isolation::host::serve(&config, shm_fd) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("hw_adapter host-controller: error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Command::Loopback { server } => match serve(server) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("hw_adapter: error: {e}");
                ExitCode::FAILURE
            }
        },
    }
}

/// Writes the summary atomically: a temporary file in the same directory,
/// then a rename over the target, so a reader sees the old or the new
/// summary, never half of one.
fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    let name = path
        .file_name()
        .ok_or_else(|| format!("summary {}: not a file name", path.display()))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.write_all(b"\n")?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot write summary {}: {e}", path.display())
    })
}

/// `hw_adapter set`: prints every answer; fails when one is not `applied`.
fn set(socket: &Path, list: bool, assignments: &[String]) -> ExitCode {
    if !list && assignments.is_empty() {
        eprintln!("hw_adapter set: give NAME=VALUE assignments or --list");
        return ExitCode::FAILURE;
    }
    let mut client = match hw_adapter::live::Client::connect(socket) {
        Ok(c) => c,
        Err(e) => {
            eprintln!(
                "hw_adapter set: cannot connect to the control socket {}: {e}",
                socket.display()
            );
            return ExitCode::FAILURE;
        }
    };
    let mut all_applied = true;
    let mut ask = |line: String| match client.request(&line) {
        Ok(answers) => {
            for a in answers {
                all_applied &= list || a.starts_with("applied ");
                println!("{a}");
            }
            true
        }
        Err(e) => {
            eprintln!("hw_adapter set: {}: {e}", socket.display());
            false
        }
    };
    if list && !ask("list".into()) {
        return ExitCode::FAILURE;
    }
    for a in assignments {
        if !a.contains('=') {
            eprintln!("hw_adapter set: `{a}`: expected NAME=VALUE");
            return ExitCode::FAILURE;
        }
        if !ask(format!("set {a}")) {
            return ExitCode::FAILURE;
        }
    }
    if all_applied {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn run(
    config: PathBuf,
    duration: Option<f64>,
    log: Option<PathBuf>,
    summary: Option<PathBuf>,
    control_socket: Option<PathBuf>,
    parameter_file: Option<PathBuf>,
) -> ExitCode {
    hw_adapter::rt::signals::ignore_file_size_limit();
    let cfg = match Config::from_file(&config) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("hw_adapter: error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut cfg = cfg;
    // A path given on the command line asks for live changes.
    cfg.control.enabled |= control_socket.is_some() || parameter_file.is_some();
    cfg.control.socket = control_socket.or(cfg.control.socket);
    cfg.control.parameter_file = parameter_file.or(cfg.control.parameter_file);
    if duration.is_some_and(|d| !d.is_finite() || d <= 0.0) {
        eprintln!("hw_adapter: error: --duration must be positive");
        return ExitCode::FAILURE;
    }
    // The summary's place is proven writable before anything is opened: a
    // run that cannot report does not start. It says "running" until the
    // end, so a killed adapter leaves that, not nothing.
    if let Some(p) = &summary {
        let v = serde_json::json!({
            "stop_reason": "running",
            "config": config.display().to_string(),
        });
        if let Err(e) = write_json(p, &v) {
            eprintln!("hw_adapter: error: {e}; nothing was opened");
            return ExitCode::FAILURE;
        }
    }
    let host_executable = match std::env::current_exe() {
        Ok(p) => Some(p),
        Err(e) => {
            eprintln!("hw_adapter: warning: cannot find this executable ({e}): only controller.isolation = \"in_process\" can run");
            None
        }
    };
    let opts = RunOptions {
        duration,
        handle_signals: true,
        realtime: true,
        host_executable,
    };
    match session::run(&cfg, &opts, log.as_deref()) {
        Ok(s) => {
            eprintln!(
                "hw_adapter: {} cycles of {} ms ({}, controller {}), {} overruns, {} missed deadlines; wake-up latency median {:.1} us, \
                 p99 {:.1} us, worst {:.1} us; worst cycle time {:.1} us; SCHED_FIFO {}, memory locked {}; stop: {}",
                s.cycles,
                s.period_s * 1e3,
                s.backend,
                s.controller_isolation,
                s.overruns,
                s.missed_deadlines,
                s.wake_latency_median_us,
                s.wake_latency_p99_us,
                s.wake_latency_max_us,
                s.cycle_time_max_us,
                s.realtime.sched_fifo,
                s.realtime.memory_locked,
                s.stop_reason,
            );
            for f in &s.fault_details {
                eprintln!(
                    "hw_adapter: fault at t = {:.2} s (cycle {}): {}",
                    f.time, f.cycle, f.detail
                );
            }
            for c in &s.parameter_changes {
                eprintln!(
                    "hw_adapter: parameter {} at t = {:.2} s (cycle {}): {} {} -> {}{}{}",
                    c.outcome,
                    c.time,
                    c.cycle,
                    c.name,
                    c.old,
                    c.new,
                    if c.reason.is_empty() { "" } else { ": " },
                    c.reason
                );
            }
            if let Some(p) = &summary {
                let v = match serde_json::to_value(&s) {
                    Ok(v) => v,
                    Err(e) => {
                        eprintln!("hw_adapter: error: {e}");
                        return ExitCode::FAILURE;
                    }
                };
                if let Err(e) = write_json(p, &v) {
                    eprintln!("hw_adapter: error: {e}");
                    return ExitCode::FAILURE;
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            let fault = e.fault();
            eprintln!("hw_adapter: error: {e}");
            eprintln!("hw_adapter: the loop did not start, nothing was energised; fault: {fault}");
            if let Some(p) = &summary {
                let v = serde_json::json!({
                    "cycles": 0,
                    "faults": [fault.name()],
                    "fault_details": [{"name": fault.name(), "detail": fault.to_string(), "cycle": 0, "time": 0.0}],
                    "stop_reason": "setup_failed",
                    "final_volts": [0.0, 0.0, 0.0, 0.0],
                    "error": e.to_string(),
                });
                if let Err(e) = write_json(p, &v) {
                    eprintln!("hw_adapter: error: {e}");
                }
            }
            ExitCode::FAILURE
        }
    }
}

fn serve(server: Loopback) -> Result<(), String> {
    match server {
        Loopback::Natnet {
            port,
            version,
            rate,
            pose,
            multicast,
            data_port,
            duration,
        } => {
            let v = natnet::parse_version(&version)
                .ok_or(format!("bad NatNet version {version} (3.x or 4.x)"))?;
            if pose.len() != 4 {
                return Err("--pose needs x,z,theta,psi".into());
            }
            let multicast = match multicast {
                Some(g) => Some((g.parse().map_err(|_| format!("bad group {g}"))?, data_port)),
                None => None,
            };
            let scene = NatNetScene {
                bodies: loopback::bodies_at([pose[0], pose[1], pose[2], pose[3]], 1, 2),
                silent: false,
                drop_every: 0,
                malformed: 0,
            };
            let s = NatNetServer::start(
                NatNetServerOptions {
                    version: v,
                    command_port: port,
                    rate_hz: rate,
                    multicast,
                },
                scene,
            )
            .map_err(|e| format!("cannot serve NatNet on 127.0.0.1:{port}: {e}"))?;
            println!("natnet {} on {} ({} Hz)", v, s.command_addr, rate);
            std::thread::sleep(Duration::from_secs_f64(duration));
            println!("frames sent: {}", s.frames_sent());
            Ok(())
        }
        Loopback::Netft {
            port,
            rate,
            counts,
            duration,
        } => {
            if counts.len() != 6 {
                return Err("--counts needs Fx,Fy,Fz,Tx,Ty,Tz".into());
            }
            let scene = RdtScene {
                counts: std::array::from_fn(|i| counts[i]),
                ..RdtScene::default()
            };
            let s = RdtServer::start(port, rate, scene)
                .map_err(|e| format!("cannot serve RDT on 127.0.0.1:{port}: {e}"))?;
            println!("netft rdt on {} ({} Hz)", s.addr, rate);
            let t0 = Instant::now();
            while t0.elapsed().as_secs_f64() < duration {
                std::thread::sleep(Duration::from_millis(50));
            }
            println!("commands: {:?}", s.commands());
            Ok(())
        }
    }
}
