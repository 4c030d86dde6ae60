//! `loop_bench`: the loop's figures with the controller FMU in process and
//! out of process (hosted by `hw_adapter host-controller`, one
//! shared-memory exchange a cycle), side by side in one run, on a backend
//! that reads the robot at rest at the neutral pose and discards the volts
//! (so the figures are the loop's and the controller's, not the sensors').
//!
//! `loop_bench [--fmu dist/fmi2/AdmittanceController.fmu] [--cycles 2000]
//!  [--rounds 2] [--fifo 80] [--host target/release/hw_adapter]`
//!
//! Each round runs the two modes one after the other, `--cycles` cycles
//! each, at the 10 ms period with SCHED_FIFO and mlockall where granted.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

use hw_adapter::backend::{Backend, Reading, SensorValue};
use hw_adapter::config::Config;
use hw_adapter::runner::{self, NoHook, RunOptions, Summary};
use hw_adapter::safety::Fault;
use hw_adapter::session;

#[derive(Parser)]
#[command(
    name = "loop_bench",
    about = "The loop with the controller FMU in and out of process"
)]
struct Args {
    #[arg(long, default_value = "dist/fmi2/AdmittanceController.fmu")]
    fmu: PathBuf,
    #[arg(long, default_value_t = 2000)]
    cycles: u64,
    #[arg(long, default_value_t = 2)]
    rounds: u32,
    #[arg(long, default_value_t = 80)]
    fifo: i32,
    /// The hw_adapter executable hosting the FMU (default: next to this one).
    #[arg(long)]
    host: Option<PathBuf>,
}

/// The spec's actuator lengths at the neutral pose [0, 0.75, 0, 0].
const Q_NEUTRAL: [f64; 4] = [0.756637, 0.801115, 0.795299, 0.75];

/// The robot at rest: the same readings every cycle, volts discarded.
struct AtRest;

impl Backend for AtRest {
    fn name(&self) -> &'static str {
        "at_rest"
    }
    fn read(&mut self, _t: f64) -> Reading {
        Reading {
            q_c: SensorValue::ok(Q_NEUTRAL),
            x_c: SensorValue::ok([0.0, 0.75, 0.0, 0.0]),
            f_c: SensorValue::ok([0.0; 4]),
        }
    }
    fn write(&mut self, _volts: [f64; 4]) -> Result<(), Fault> {
        Ok(())
    }
    fn estop_active(&mut self) -> bool {
        false
    }
}

/// Writes the bench's configuration for `isolation` and loads it (the
/// host process reads the same file, so it stays until the run ends).
fn config(a: &Args, isolation: &str) -> Result<(Config, PathBuf), String> {
    let fmu = std::fs::canonicalize(&a.fmu)
        .map_err(|e| format!("{}: {e} (run `cargo xtask dist`)", a.fmu.display()))?;
    let text = format!(
        r#"[loop]
period_s = 0.01
fifo_priority = {fifo}
lock_memory = true
[controller]
fmu = "{fmu}"
isolation = "{isolation}"
[io]
backend = "sim"
[sim]
plant_fmu = "unused"
leg_fmu = "unused"
[drives]
newton_per_volt = [28.4628, 28.4628, 28.4628, 246.6779]
[safety]
voltage_limit = 9.51
voltage_rate_limit = 500.0
wrench_limit = [300.0, 500.0, 60.0, 60.0]
q_min = [0.6537, 0.6474, 0.6502, 0.549]
q_max = [0.9337, 0.9274, 0.9302, 0.829]
encoder_max_step = [0.005, 0.005, 0.005, 0.005]
hold_kp = [27394.2, 27394.2, 27394.2, 255168.2]
hold_kd = [109.75, 109.75, 109.75, 17927.45]
"#,
        fifo = a.fifo,
        fmu = fmu.display(),
    );
    let p = std::env::temp_dir().join(format!(
        "loop_bench-{}-{isolation}.toml",
        std::process::id()
    ));
    std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
    let cfg = Config::from_file(&p).map_err(|e| e.to_string())?;
    Ok((cfg, p))
}

fn run(a: &Args, isolation: &str, host: &std::path::Path) -> Result<Summary, String> {
    let (cfg, file) = config(a, isolation)?;
    let opts = RunOptions {
        duration: Some(a.cycles as f64 * cfg.r#loop.period_s),
        handle_signals: false,
        realtime: true,
        host_executable: Some(host.to_path_buf()),
    };
    let s = session::open_controller(&cfg, opts.host_executable.as_deref())
        .map_err(|e| e.to_string())
        .and_then(|mut ctl| {
            runner::run(&cfg, &mut AtRest, ctl.as_mut(), &opts, None, &mut NoHook)
                .map_err(|e| e.to_string())
        });
    let _ = std::fs::remove_file(&file);
    s
}

fn main() -> ExitCode {
    let a = Args::parse();
    let host = a.host.clone().unwrap_or_else(|| {
        std::env::current_exe()
            .map(|p| p.with_file_name("hw_adapter"))
            .unwrap_or_else(|_| PathBuf::from("hw_adapter"))
    });
    println!(
        "loop_bench: {} cycles of 10 ms per mode and round, {} rounds, FMU {}, host {}",
        a.cycles,
        a.rounds,
        a.fmu.display(),
        host.display()
    );
    println!(
        "{:<11} {:>5} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "controller",
        "round",
        "cycles",
        "wake med",
        "wake p99",
        "wake max",
        "cycle med",
        "cycle max",
        "xchg med",
        "xchg p99",
        "host step",
        "overhead"
    );
    for round in 1..=a.rounds {
        for isolation in ["in_process", "process"] {
            match run(&a, isolation, &host) {
                Ok(s) => {
                    let x = s.exchange.clone().unwrap_or_default();
                    let dash = |v: f64| {
                        if s.exchange.is_some() {
                            format!("{v:.1}")
                        } else {
                            "-".into()
                        }
                    };
                    println!(
                        "{:<11} {:>5} {:>6} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9} {:>9} {:>9} {:>9}",
                        isolation,
                        round,
                        s.cycles,
                        s.wake_latency_median_us,
                        s.wake_latency_p99_us,
                        s.wake_latency_max_us,
                        s.cycle_time_median_us,
                        s.cycle_time_max_us,
                        dash(x.round_trip_median_us),
                        dash(x.round_trip_p99_us),
                        dash(x.host_step_median_us),
                        dash(x.overhead_median_us),
                    );
                    if !s.faults.is_empty() {
                        println!("            faults: {:?}", s.faults);
                    }
                    if round == 1 && isolation == "in_process" {
                        println!(
                            "            SCHED_FIFO {}, memory locked {} ({} warnings)",
                            s.realtime.sched_fifo,
                            s.realtime.memory_locked,
                            s.realtime.warnings.len()
                        );
                    }
                }
                Err(e) => {
                    eprintln!("loop_bench: {isolation}: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
    }
    println!("all figures in us; xchg = request published to answer seen in the loop; host step = set inputs + doStep + get outputs in the host; overhead = xchg - host step (median)");
    ExitCode::SUCCESS
}
