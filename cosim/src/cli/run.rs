//! `run SYSTEM.ssp|FILE.fmu`: simulate, write the CSV, summarise on stderr.
//!
//! The arguments, the system and the output file are checked here, before
//! any FMU is loaded; the simulation itself then runs in a supervised child
//! process (`super::supervise`) unless `--in-process` is given.

use std::error::Error;
use std::path::PathBuf;
use std::sync::Arc;

use crate::input::InputTable;
use crate::{Algorithm, CosimError, CsvSink, Master, MatSink, RowSink, RunOptions, SystemSpec};
use fmi_import::{InstanceOptions, LogLevel, StderrSink, VarType};

use super::interrupt;
use super::output::{Format, Output};
use super::progress::Progress;

#[derive(clap::Args)]
pub struct Args {
    /// An SSP system (.ssp, .ssd) or a single FMU (.fmu).
    pub file: PathBuf,
    /// Simulated stop time in s (default: the system's default experiment).
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// Start time in s (default: the default experiment, else 0).
    #[arg(long)]
    pub start_time: Option<f64>,
    /// Base communication step in s (default: the smallest default step of the FMUs).
    #[arg(long)]
    pub step: Option<f64>,
    /// Master algorithm.
    #[arg(long, default_value = "jacobi")]
    pub algorithm: Algorithm,
    /// Component step for multi-rate runs: COMPONENT=SECONDS (an integer multiple of --step).
    #[arg(long = "component-step", value_name = "COMP=S")]
    pub component_steps: Vec<String>,
    /// Start or parameter value: comp.var=value (bare var for a single FMU). Repeatable.
    #[arg(long = "set", value_name = "COMP.VAR=VALUE")]
    pub sets: Vec<String>,
    /// SSP parameter set (.ssv) for component --parameters-component, applied before the --set values.
    #[arg(long, value_name = "FILE.ssv")]
    pub parameters: Option<PathBuf>,
    /// The component the --parameters file is for ("" for a single FMU).
    #[arg(long, default_value = "robot")]
    pub parameters_component: String,
    /// CSV with `time` and input columns, applied to unconnected inputs.
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Where to write the results (default: stdout): CSV, or a Dymola MAT v4
    /// result file for a name ending in `.mat`.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Variables to record, comma separated (default: every output).
    #[arg(long, value_delimiter = ',')]
    pub outputs: Vec<String>,
    /// Record every N-th communication point.
    #[arg(long, default_value_t = 1)]
    pub record_every: u64,
    /// FMU log messages shown: off, error, warning, info, debug.
    #[arg(long, default_value = "warning")]
    pub log_level: LogLevel,
    /// Allow FMI 3 FMUs to return early from doStep at events.
    #[arg(long)]
    pub early_return: bool,
    /// Use FMI 3 event mode with FMUs that have it (events handled by the master).
    #[arg(long)]
    pub event_mode: bool,
    /// Retry a step an FMU discards from the state saved before it, in two
    /// halves, up to N halvings deep (FMUs that can get and set their state).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub retry_discarded: u32,
    /// Simulate in this process instead of a supervised child process (for
    /// a debugger; an FMU that crashes or calls exit() then takes the run
    /// down with it).
    #[arg(long)]
    pub in_process: bool,
}

pub fn run(args: Args, prog: &str) -> Result<(), Box<dyn Error>> {
    let (sys, opts) = plan(&args, prog)?;
    // Before anything is instantiated: an unwritable path fails here, and
    // an existing file is replaced only once the run has started.
    let output = Output::prepare(args.output.as_deref())?;
    #[cfg(unix)]
    if !args.in_process {
        return super::supervise::run(&sys, opts, output, prog);
    }
    run_here(&sys, opts, output, prog)
}

/// The system with its parameters and `--set` values, and the run's
/// options, every name and number checked.
fn plan(args: &Args, prog: &str) -> Result<(SystemSpec, RunOptions), Box<dyn Error>> {
    let mut sys = SystemSpec::open(&args.file)?;
    if let Some(p) = &args.parameters {
        let assignments = crate::ssp::parameter_assignments(p, &args.parameters_component)?;
        sys.set_all_from_text(&assignments)?;
    }
    sys.set_all_from_text(&args.sets)?;
    let mut opts = RunOptions::for_system(&sys);
    if let Some(t) = args.start_time {
        opts.start_time = t;
    }
    if let Some(t) = args.stop_time {
        opts.stop_time = t;
    }
    if let Some(h) = args.step {
        opts.step = h;
    }
    opts.algorithm = args.algorithm;
    for cs in &args.component_steps {
        let (comp, h) = cs.split_once('=').ok_or_else(|| {
            CosimError::Usage(format!(
                "--component-step \"{cs}\": expected COMPONENT=SECONDS"
            ))
        })?;
        let ci = sys.component_index(comp.trim()).ok_or_else(|| {
            CosimError::Usage(format!(
                "--component-step: the system has no component \"{comp}\""
            ))
        })?;
        let h: f64 = h.trim().parse().map_err(|_| {
            CosimError::Usage(format!(
                "--component-step \"{cs}\": \"{h}\" is not a number"
            ))
        })?;
        opts.component_steps.retain(|(i, _)| *i != ci);
        opts.component_steps.push((ci, h));
    }
    if !args.outputs.is_empty() {
        opts.outputs = Some(
            args.outputs
                .iter()
                .map(|o| sys.resolve_output(o.trim()))
                .collect::<Result<Vec<_>, _>>()?,
        );
    }
    if opts.outputs.is_none() && Format::of(args.output.as_deref()) == Format::Mat {
        // A MAT result holds numbers only: by default every other output
        // is left out, and said so (named with --outputs, it is refused).
        let mut numbers = Vec::new();
        let mut left_out = Vec::new();
        for (ci, c) in sys.components.iter().enumerate() {
            for (vi, v) in c.variables().iter().enumerate() {
                if v.causality != fmi_import::Causality::Output {
                    continue;
                }
                match v.var_type {
                    VarType::String | VarType::Binary | VarType::Clock => left_out.push(format!(
                        "{} ({})",
                        sys.column_name(ci, vi),
                        crate::system::shape_text(v)
                    )),
                    _ => numbers.push((ci, vi)),
                }
            }
        }
        if !left_out.is_empty() {
            eprintln!(
                "{prog}: not recorded (a MAT result holds numbers only): {}",
                left_out.join(", ")
            );
        }
        opts.outputs = Some(numbers);
    }
    if let Some(path) = &args.input {
        opts.input = Some(InputTable::load(path, &sys)?);
    }
    opts.record_every = args.record_every;
    opts.early_return = args.early_return;
    opts.retry_discarded = args.retry_discarded;
    opts.instance = InstanceOptions {
        log_sink: Arc::new(StderrSink),
        log_level: args.log_level,
        event_mode_used: args.event_mode,
        ..InstanceOptions::default()
    };
    opts.cancel = Some(&interrupt::REQUESTED);
    Ok((sys, opts))
}

/// The simulation in this process.
pub(crate) fn run_here(
    sys: &SystemSpec,
    opts: RunOptions,
    mut output: Output,
    prog: &str,
) -> Result<(), Box<dyn Error>> {
    interrupt::install();
    let where_ = output.describe();
    let format = output.format();
    let outcome = {
        let w = output.writer();
        let mut sink: Box<dyn Tally> = match format {
            Format::Csv => Box::new(CsvSink::new(w)),
            Format::Mat => Box::new(MatSink::new(std::io::BufWriter::with_capacity(1 << 18, w))),
        };
        simulate(sys, opts, &mut *sink, prog, &where_, &mut || {})
    };
    match outcome {
        Outcome::SetUp(error) => Err(error),
        Outcome::Ran { report, error } => {
            output.persist()?;
            for line in report {
                eprintln!("{line}");
            }
            error.map_or(Ok(()), Err)
        }
    }
}

/// A row sink that says how far it got.
pub(crate) trait Tally: RowSink {
    fn rows(&self) -> u64;
    fn last_time(&self) -> Option<f64>;
}

impl<W: std::io::Write> Tally for MatSink<W> {
    fn rows(&self) -> u64 {
        MatSink::rows(self)
    }
    fn last_time(&self) -> Option<f64> {
        MatSink::last_time(self)
    }
}

impl<W: std::io::Write> Tally for CsvSink<W> {
    fn rows(&self) -> u64 {
        CsvSink::rows(self)
    }
    fn last_time(&self) -> Option<f64> {
        CsvSink::last_time(self)
    }
}

/// How a simulation ended.
pub(crate) enum Outcome {
    /// Before the run started (instantiation): nothing of it is kept.
    SetUp(Box<dyn Error>),
    /// The run started: its rows are kept and `report` is printed once
    /// they are in place, then `error`, if any, ends the command.
    Ran {
        report: Vec<String>,
        error: Option<Box<dyn Error>>,
    },
}

/// Instantiates the system (`started` is called once that worked), runs it
/// into `sink` and says how it went; `where_` names the output in messages.
pub(crate) fn simulate(
    sys: &SystemSpec,
    opts: RunOptions,
    sink: &mut dyn Tally,
    prog: &str,
    where_: &str,
    started: &mut dyn FnMut(),
) -> Outcome {
    let start = opts.start_time;
    let stop = opts.stop_time;
    let master = match Master::new(sys, opts) {
        Ok(m) => m,
        Err(e) => return Outcome::SetUp(Box::new(e)),
    };
    started();
    if !master.unrecorded().is_empty() {
        eprintln!(
            "{prog}: not recorded (clocks): {}",
            master.unrecorded().join(", ")
        );
    }
    let mut progress = Progress::new(start, stop);
    let outcome = master.run_into(&mut *sink, &mut |f| progress.update(f));
    progress.finish();
    let (rows, last) = (sink.rows(), sink.last_time());
    if let Err(e) = sink.finish() {
        return Outcome::Ran {
            report: Vec::new(),
            error: Some(Box::new(CosimError::Write {
                time: last.unwrap_or(start),
                source: e,
            })),
        };
    }
    let mut report = Vec::new();
    match outcome {
        Ok(stats) => {
            report.push(format!(
                "{prog}: {} steps, {:.3} s simulated in {:.3} s wall time (real-time factor {:.1}), {} initialization passes",
                stats.steps,
                stats.end_time - start,
                stats.wall.as_secs_f64(),
                stats.real_time_factor(start),
                stats.init_iterations
            ));
            for (who, n) in &stats.retried {
                report.push(format!(
                    "{prog}: component \"{who}\" discarded {n} steps, each retried from its saved state in two halves"
                ));
            }
            if let Some((who, at)) = &stats.terminated_by {
                report.push(format!(
                    "{prog}: component \"{who}\" ended the simulation at t = {at} s"
                ));
            }
            Outcome::Ran {
                report,
                error: None,
            }
        }
        Err(error) => {
            let upto = last.map_or(String::new(), |t| format!(" up to t = {t} s"));
            let why = match (&error, interrupt::received()) {
                (CosimError::Interrupted { time }, Some(sig)) => {
                    format!("stopped by {sig} at t = {time} s")
                }
                _ => "stopped by the error below".to_string(),
            };
            report.push(format!(
                "{prog}: the run {why}; the {rows} rows{upto} are in {where_}"
            ));
            Outcome::Ran {
                report,
                error: Some(Box::new(error)),
            }
        }
    }
}
