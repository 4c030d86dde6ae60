//! `harness sweep`: many in-process knee-rotation runs over a parameter grid
//! and seeded random samples, in parallel over the cores, deterministic
//! (a row depends only on the spec and its run index, never on `--jobs` or
//! `--shard`), one CSV row per run with the report.json numbers; shards for
//! job arrays and their merge; the loss-of-control map.

pub mod map;
pub mod shards;
pub mod slurm;
pub mod spec;
pub mod stage;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use thiserror::Error;

pub use spec::SweepSpec;

use crate::experiment::{self, Recording, RunControl, Variant};
use crate::report::{self, RunTable};
use cosim::SystemSpec;

#[derive(Debug, Error)]
pub enum SweepError {
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    #[error("{file}: {field}: {message}")]
    Spec {
        file: String,
        field: String,
        message: String,
    },
    #[error("--shard \"{0}\": expected I/N with 0 <= I < N")]
    Shard(String),
    #[error("run {index} ({params}): {message}")]
    Run {
        index: usize,
        params: String,
        message: String,
    },
    #[error("merge: {0}")]
    Merge(String),
    #[error("{path}, line {line}: {message}")]
    Rows {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{missing} of {total} runs missing: {runs}")]
    Incomplete {
        missing: usize,
        total: usize,
        runs: String,
    },
    #[error(transparent)]
    Report(#[from] report::ReportError),
}

/// A slice of the runs: those with `index % count == part`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub part: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = SweepError;
    fn from_str(s: &str) -> Result<Shard, SweepError> {
        let (a, b) = s
            .split_once('/')
            .ok_or_else(|| SweepError::Shard(s.into()))?;
        let part: usize = a.trim().parse().map_err(|_| SweepError::Shard(s.into()))?;
        let count: usize = b.trim().parse().map_err(|_| SweepError::Shard(s.into()))?;
        if count == 0 || part >= count {
            return Err(SweepError::Shard(s.into()));
        }
        Ok(Shard { part, count })
    }
}

/// The result columns after `run`, `variant`, `point` and the parameters.
pub const RESULT_COLUMNS: [&str; 16] = [
    "lost_control",
    "lost_control_time",
    "avoidance_periods",
    "mae_mm",
    "mape_percent",
    "avr_n",
    "mae_mm_summed",
    "mape_percent_summed",
    "avr_n_summed",
    "min_true_omega_deg",
    "first_warning_time_s",
    "warning_time_s",
    "min_true_psi_deg",
    "max_departure_mm",
    "end_time_s",
    "crossed_singularity",
];

/// One run's row (text fields, so merged files compare byte for byte).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub index: usize,
    pub fields: Vec<String>,
    pub wall_s: f64,
    pub variant: Variant,
    pub params: Vec<f64>,
    pub lost: bool,
}

pub fn header(spec: &SweepSpec) -> String {
    let mut h = vec!["run".to_string(), "variant".into(), "point".into()];
    h.extend(spec.parameter_names());
    h.extend(RESULT_COLUMNS.iter().map(|s| s.to_string()));
    h.join(",")
}

fn num(v: f64) -> String {
    let mut s = String::new();
    // `+ 0.0` turns -0 (an empty float sum) into 0.
    cosim::results::push_number(&mut s, v + 0.0);
    s
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), num)
}

/// Runs and analyses run `index`: the spec's `system`, else the knee system
/// with its models in process ([`knee_system::in_process_system`], the same
/// wiring, master and numbers), with the spec's `set`, the run's parameters
/// and its variant.
pub fn run_one(spec: &SweepSpec, index: usize) -> Result<Row, SweepError> {
    let started = Instant::now();
    let names = spec.parameter_names();
    let (values, variant, point) = spec.run_point(index);
    let fail = |message: String| SweepError::Run {
        index,
        params: names
            .iter()
            .zip(&values)
            .map(|(n, v)| format!("{n}={v}"))
            .collect::<Vec<_>>()
            .join(" "),
        message,
    };
    let (sys, source) = match &spec.system {
        None => (
            knee_system::in_process_system(),
            "sweep (in process)".to_string(),
        ),
        Some(ssp) => (SystemSpec::open(ssp), format!("sweep ({})", ssp.display())),
    };
    let sys = sys.map_err(|e| fail(e.to_string()))?;
    let mut sets: Vec<String> = spec.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
    sets.extend(names.iter().zip(&values).map(|(n, v)| format!("{n}={v}")));
    let control = RunControl {
        stop_time: Some(spec.stop_time),
        stop_after_loss: spec.stop_after_loss,
        recording: Recording::Analysed,
    };
    let run = experiment::cosim::run_system(sys, &source, variant, &sets, control)
        .map_err(|e| fail(e.to_string()))?;
    if let Some((t, m)) = &run.failure {
        return Err(fail(format!("the co-simulation failed at t = {t} s: {m}")));
    }
    let end_time = run
        .table
        .column("time")
        .and_then(|c| c.last().copied())
        .unwrap_or(0.0);
    let rep = run.report;
    let m = &rep.metrics;
    let mut fields = vec![
        index.to_string(),
        variant.label().to_string(),
        point.to_string(),
    ];
    fields.extend(values.iter().map(|v| num(*v)));
    fields.extend([
        (rep.lost_control() as u8).to_string(),
        opt(rep.lost_control_time),
        m.count.to_string(),
        opt(m.mae_m.map(|v| v * 1e3)),
        opt(m.mape_percent),
        opt(m.avr_n),
        num(m.mae_m_summed * 1e3),
        num(m.mape_percent_summed),
        num(m.avr_n_summed),
        num(rep.min_true_omega_deg),
        opt(rep.first_warning_time_s),
        opt(rep.warning_time_s),
        num(rep.min_true_psi_deg),
        num(rep.max_departure_translation_m * 1e3),
        num(end_time),
        ((rep.lost_control_reason == Some(report::LossReason::DetJSignChange)) as u8).to_string(),
    ]);
    Ok(Row {
        index,
        fields,
        wall_s: started.elapsed().as_secs_f64(),
        variant,
        params: values,
        lost: rep.lost_control(),
    })
}

/// The run indices of `shard` (every run without one).
pub fn shard_runs(spec: &SweepSpec, shard: Option<Shard>) -> Vec<usize> {
    (0..spec.runs())
        .filter(|i| shard.is_none_or(|s| i % s.count == s.part))
        .collect()
}

/// Runs the runs of `shard` (all without one) on `jobs` threads; rows in run order.
pub fn run_sweep(
    spec: &SweepSpec,
    jobs: usize,
    shard: Option<Shard>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Row>, SweepError> {
    run_runs(spec, &shard_runs(spec, shard), jobs, &|_| {}, progress)
        .into_iter()
        .collect()
}

/// Runs `indices` on `jobs` threads, handing each finished row to `on_row`
/// as it comes (in completion order); the results in the order of `indices`.
pub fn run_runs(
    spec: &SweepSpec,
    indices: &[usize],
    jobs: usize,
    on_row: &(dyn Fn(&Row) + Sync),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<Result<Row, SweepError>> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Row, SweepError>>>> =
        Mutex::new((0..indices.len()).map(|_| None).collect());
    let jobs = jobs.max(1).min(indices.len().max(1));
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= indices.len() {
                    break;
                }
                let r = run_one(spec, indices[k]);
                if let Ok(row) = &r {
                    on_row(row);
                }
                results.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, indices.len());
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every run was taken by a thread"))
        .collect()
}

/// The rows as CSV text (header from the spec).
pub fn rows_text(spec: &SweepSpec, rows: &[Row]) -> String {
    let mut text = header(spec);
    text.push('\n');
    for r in rows {
        text.push_str(&r.fields.join(","));
        text.push('\n');
    }
    text
}

/// Writes the rows as CSV, atomically (a reader sees the old file or all of it).
pub fn write_rows(spec: &SweepSpec, rows: &[Row], path: &Path) -> Result<(), SweepError> {
    shards::write_atomic(path, &rows_text(spec, rows))
}

/// Parses a rows CSV back (for the map after a merge).
pub fn read_rows(spec: &SweepSpec, path: &Path) -> Result<Vec<Row>, SweepError> {
    let table = RunTable::parse_csv(&read_without_variant(path)?, &path.display().to_string())?;
    let text = std::fs::read_to_string(path).map_err(|e| SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let names = spec.parameter_names();
    let mut rows = Vec::new();
    for (i, line) in text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .enumerate()
    {
        let f: Vec<String> = line.split(',').map(String::from).collect();
        let variant = spec::variant_from_name(&f[1]).ok_or_else(|| {
            SweepError::Merge(format!("{}: unknown variant {}", path.display(), f[1]))
        })?;
        let params = names
            .iter()
            .map(|n| table.column(n).map_or(f64::NAN, |c| c[i]))
            .collect();
        let lost = table.column("lost_control").is_some_and(|c| c[i] != 0.0);
        rows.push(Row {
            index: f[0].parse().unwrap_or(i),
            fields: f,
            wall_s: f64::NAN,
            variant,
            params,
            lost,
        });
    }
    Ok(rows)
}

/// The rows CSV with the text `variant` column blanked to 0 and empty fields as NaN, so it parses as numbers.
fn read_without_variant(path: &Path) -> Result<String, SweepError> {
    let text = std::fs::read_to_string(path).map_err(|e| SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut out = String::with_capacity(text.len());
    for (n, line) in text.lines().enumerate() {
        if n == 0 {
            out.push_str(line);
        } else {
            let f: Vec<&str> = line
                .split(',')
                .enumerate()
                .map(|(j, x)| {
                    if j == 1 {
                        "0"
                    } else if x.is_empty() {
                        "NaN"
                    } else {
                        x
                    }
                })
                .collect();
            out.push_str(&f.join(","));
        }
        out.push('\n');
    }
    Ok(out)
}

/// Loss-of-control rate per variant and value of one axis (over all other axes and samples).
pub fn rates_by(spec: &SweepSpec, rows: &[Row], axis: &str) -> Vec<(Variant, f64, usize, usize)> {
    let Some(k) = spec.parameter_names().iter().position(|n| n == axis) else {
        return Vec::new();
    };
    let mut out: Vec<(Variant, f64, usize, usize)> = Vec::new();
    for r in rows {
        let v = r.params[k];
        match out
            .iter_mut()
            .find(|(var, x, _, _)| *var == r.variant && *x == v)
        {
            Some(e) => {
                e.2 += r.lost as usize;
                e.3 += 1;
            }
            None => out.push((r.variant, v, r.lost as usize, 1)),
        }
    }
    out.sort_by(|a, b| a.0.label().cmp(b.0.label()).then(a.1.total_cmp(&b.1)));
    out
}
