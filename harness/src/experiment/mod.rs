//! The paper's knee-rotation experiment: the conventional and the
//! complemented controller on the same simulated patient, twice the same
//! system with `controller.avoidance` false and true.
//!
//! One wiring, `knee_system`'s, through the `cosim` master ([`cosim`]), with
//! two kinds of components that give the same numbers bit for bit:
//! `dist/systems/knee_rotation.ssp` (the FMUs), or the same system with the
//! FMUs' models linked in (no FMU built or loaded: sweeps, tests, and the
//! fallback while the FMUs are not built). Columns `component.variable`, one
//! row per controller cycle.

pub mod cosim;
pub mod parameter;
pub mod settings;

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde_json::{json, Map, Value};
use thiserror::Error;

pub use settings::{Assignments, Recording, RunControl};

use crate::report::{self, Context, ReportError, RunReport, RunTable};

#[derive(Debug, Error)]
pub enum ExperimentError {
    #[error("unknown parameter \"{0}\" (see `harness experiment --help` for the names)")]
    UnknownParameter(String),
    #[error("parameter {name} = \"{value}\": expected {expected}")]
    BadValue {
        name: String,
        value: String,
        expected: &'static str,
    },
    #[error("parameter {name} = {value} is outside [{min}, {max}] (its FMU table's bounds)")]
    OutOfRange {
        name: String,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("parameter {name} cannot be set: {reason}")]
    NotSettable { name: String, reason: &'static str },
    #[error("co-simulation: {0}")]
    Cosim(String),
    #[error(transparent)]
    Report(#[from] ReportError),
}

/// One controller setting of the experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    Conventional,
    /// The published Algorithm 1.
    Complemented,
    /// Not in the paper, off by default: `ext_pin` also gated on `minOmega_c`.
    ComplementedGateC,
    /// The published algorithm with `v_d = 4 mm/s` (Table A.1: 10 mm/s), just above the
    /// actuators' average speed in this exercise, as section 4.1 says to set it.
    ComplementedSlowVd,
    /// Not in the paper, off by default: Table A.1's `v_d` with the anti-chatter
    /// hysteresis (`anti_chatter = 1`: return only while minOmega_a > Omega_lim + band).
    ComplementedAntiChatter,
}

/// `v_d` of [`Variant::ComplementedSlowVd`] (m/s).
pub const SLOW_V_D: f64 = 0.004;

impl Variant {
    pub const ALL: [Variant; 5] = [
        Variant::Conventional,
        Variant::Complemented,
        Variant::ComplementedGateC,
        Variant::ComplementedSlowVd,
        Variant::ComplementedAntiChatter,
    ];

    pub fn from_label(s: &str) -> Option<Variant> {
        Variant::ALL.into_iter().find(|v| v.label() == s.trim())
    }

    pub fn label(self) -> &'static str {
        match self {
            Variant::Conventional => "conventional",
            Variant::Complemented => "complemented",
            Variant::ComplementedGateC => "complemented_gate_c",
            Variant::ComplementedSlowVd => "complemented_slow_vd",
            Variant::ComplementedAntiChatter => "complemented_anti_chatter",
        }
    }

    /// The `--set` assignments that select it.
    pub fn sets(self) -> &'static [&'static str] {
        match self {
            Variant::Conventional => &["controller.avoidance=false"],
            Variant::Complemented => &[
                "controller.avoidance=true",
                "controller.ext_pin_gate_c=false",
            ],
            Variant::ComplementedGateC => &[
                "controller.avoidance=true",
                "controller.ext_pin_gate_c=true",
            ],
            Variant::ComplementedSlowVd => &[
                "controller.avoidance=true",
                "controller.ext_pin_gate_c=false",
                "controller.v_d=0.004",
            ],
            Variant::ComplementedAntiChatter => &[
                "controller.avoidance=true",
                "controller.ext_pin_gate_c=false",
                "controller.anti_chatter=1",
            ],
        }
    }
}

/// One run's table, analysis and cost.
#[derive(Debug, Clone)]
pub struct VariantRun {
    pub variant: Variant,
    pub table: RunTable,
    pub report: RunReport,
    pub wall: Duration,
    pub failure: Option<(f64, String)>,
}

/// The engine that made the runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Engine {
    Cosim { ssp: PathBuf },
    InProcess { reason: String },
}

/// Writes `<label>.csv` for each run and the report into `out`.
pub fn write_outputs(
    runs: &[VariantRun],
    engine: &Engine,
    sets: &[String],
    parameters: Option<&Path>,
    out: &Path,
) -> Result<report::Written, ExperimentError> {
    std::fs::create_dir_all(out).map_err(|e| ReportError::Io {
        path: out.to_path_buf(),
        message: e.to_string(),
    })?;
    for r in runs {
        r.table
            .write_csv(&out.join(format!("{}.csv", r.variant.label())))?;
    }
    let mut extra = Map::new();
    let (mode, notes) = match engine {
        Engine::Cosim { ssp } => (
            json!({"engine": "co-simulation", "system": ssp.display().to_string()}),
            vec![format!("Co-simulation of `{}` by the harness's multi-rate Gauss-Seidel master (controller at t_s, plant and leg at their step; each command drives the robot over its own cycle).", ssp.display())],
        ),
        Engine::InProcess { reason } => (
            json!({"engine": "in-process", "reason": reason}),
            vec![
                format!("**In process**: the SSP's system (`knee_system::in_process_system`) with the AdmittanceController, KneeRobot and PatientLeg models linked into harness instead of loaded as FMUs, through the same multi-rate Gauss-Seidel master (its numbers equal the FMU co-simulation's bit for bit): {reason}."),
            ],
        ),
    };
    extra.insert("mode".into(), mode);
    extra.insert("sets".into(), Value::from(sets.to_vec()));
    if let Some(p) = parameters {
        extra.insert("parameters".into(), Value::from(p.display().to_string()));
    }
    let mut walls = Map::new();
    for r in runs {
        walls.insert(r.variant.label().into(), json!({"wall_time_s": r.wall.as_secs_f64(), "failure": r.failure.as_ref().map(|(t, m)| json!({"time": t, "message": m}))}));
    }
    extra.insert("runs".into(), Value::Object(walls));
    let mut notes = notes;
    if let Some(p) = parameters {
        notes.push(format!(
            "Parameter set: `{}` (its values are the first of the settings below).",
            p.display()
        ));
    }
    if !sets.is_empty() {
        notes.push(format!("Settings: `{}`.", sets.join("`, `")));
    }
    for r in runs {
        notes.push(format!(
            "`{}`: {:.2} s wall time{}",
            r.variant.label(),
            r.wall.as_secs_f64(),
            r.failure.as_ref().map_or(String::new(), |(t, m)| format!(
                "; the run stopped at t = {t:.3} s: {m}"
            ))
        ));
    }
    let ctx = Context { title: "The paper's knee-rotation experiment: conventional vs complemented admittance controller".into(), notes, extra };
    let reports: Vec<RunReport> = runs.iter().map(|r| r.report.clone()).collect();
    Ok(report::write_report(&reports, out, &ctx)?)
}
