//! The experiment as a co-simulation of the knee-rotation system through
//! the `cosim` master, either `dist/systems/knee_rotation.ssp` (the FMUs)
//! or the same system with the FMUs' models in process
//! ([`knee_system::in_process_system`], the same numbers bit for bit):
//! multi-rate (the controller at its sample
//! time, plant and leg at the base step, as the SSP's annotation says) and
//! Gauss-Seidel, so each controller cycle reads the sensors at its instant
//! and its command drives the robot over the same cycle, as on the real
//! robot (Jacobi would apply every command one controller step late).

use std::path::Path;
use std::time::Instant;

use fmi_import::VarType;

use super::{ExperimentError, Variant, VariantRun};
use crate::report::{self, Criteria, RunTable};
use cosim::{RunOptions, SystemSpec};

/// Runs `ssp` once with `variant` and the user's `sets`; records every
/// number and boolean variable of every component, one row per controller cycle.
pub fn run_variant(
    ssp: &Path,
    variant: Variant,
    sets: &[String],
    stop_time: Option<f64>,
) -> Result<VariantRun, ExperimentError> {
    let sys = SystemSpec::open(ssp).map_err(|e| ExperimentError::Cosim(e.to_string()))?;
    let source = format!("{} ({})", ssp.display(), variant.label());
    run_system(sys, &source, variant, sets, stop_time)
}

/// The same run with the system's three models in process (no FMU loaded).
pub fn run_variant_in_process(
    variant: Variant,
    sets: &[String],
    stop_time: Option<f64>,
) -> Result<VariantRun, ExperimentError> {
    let sys =
        knee_system::in_process_system().map_err(|e| ExperimentError::Cosim(e.to_string()))?;
    let source = format!("knee_rotation in process ({})", variant.label());
    run_system(sys, &source, variant, sets, stop_time)
}

/// Runs `sys` (the knee-rotation wiring, whatever its components are) with
/// `variant` and `sets`; `source` names the run in its report.
pub fn run_system(
    mut sys: SystemSpec,
    source: &str,
    variant: Variant,
    sets: &[String],
    stop_time: Option<f64>,
) -> Result<VariantRun, ExperimentError> {
    let err = |e: cosim::CosimError| ExperimentError::Cosim(e.to_string());
    for s in variant.sets() {
        sys.set_from_text(s).map_err(err)?;
    }
    for s in sets {
        for s in expand(&sys, s)? {
            sys.set_from_text(&s)
                .map_err(|e| ExperimentError::Cosim(format!("--set {s}: {e}")))?;
        }
    }
    let mut opts = RunOptions::for_system(&sys);
    opts.algorithm = cosim::Algorithm::GaussSeidel;
    if let Some(t) = stop_time {
        opts.stop_time = t;
    }
    let recorded: Vec<(usize, usize)> = sys
        .components
        .iter()
        .enumerate()
        .flat_map(|(ci, c)| {
            c.variables()
                .iter()
                .enumerate()
                .filter(|(_, v)| {
                    !v.is_array
                        && (v.var_type.is_real()
                            || v.var_type.is_integer()
                            || v.var_type == VarType::Boolean)
                })
                .map(move |(vi, _)| (ci, vi))
        })
        .collect();
    opts.outputs = Some(recorded);
    // One row per controller cycle: the controller's step in base steps.
    let ctl = sys
        .component_index("controller")
        .ok_or_else(|| ExperimentError::Cosim(format!("{source}: no component \"controller\"")))?;
    let ctl_step = opts
        .component_steps
        .iter()
        .find(|(c, _)| *c == ctl)
        .map(|(_, h)| *h)
        .unwrap_or(opts.step);
    opts.record_every = ((ctl_step / opts.step).round() as u64).max(1);
    let started = Instant::now();
    let (results, failure) = match cosim::simulate(&sys, opts, &mut |_| {}) {
        Ok(s) => (s.results, None),
        Err(f) => {
            let t = f.results.time().last().unwrap_or(0.0);
            (f.results, Some((t, f.error.to_string())))
        }
    };
    let wall = started.elapsed();
    let mut names = vec!["time".to_string()];
    names.extend(results.columns.iter().cloned());
    let mut table = RunTable::new(names);
    for i in 0..results.rows() {
        table.push_row(results.row(i));
    }
    let robot = robot::Robot::paper();
    let rep = report::analyse(
        &table,
        variant.label(),
        source,
        &robot,
        &Criteria::default(),
    )?;
    Ok(VariantRun {
        variant,
        table,
        report: rep,
        wall,
        failure,
    })
}

/// The in-process loop's convenience `robot.coulomb_scale=S` as the FMU's
/// `robot.actuator_coulomb1..4` = S times their start values; anything else as given.
fn expand(sys: &SystemSpec, assignment: &str) -> Result<Vec<String>, ExperimentError> {
    let Some((lhs, rhs)) = assignment.split_once('=') else {
        return Err(ExperimentError::BadValue {
            name: assignment.to_string(),
            value: String::new(),
            expected: "comp.var=value",
        });
    };
    if lhs.trim() != "robot.coulomb_scale" {
        return Ok(vec![assignment.to_string()]);
    }
    let scale: f64 = rhs.trim().parse().map_err(|_| ExperimentError::BadValue {
        name: "robot.coulomb_scale".into(),
        value: rhs.into(),
        expected: "a number",
    })?;
    let robot = sys
        .component_index("robot")
        .ok_or_else(|| ExperimentError::Cosim("the system has no component \"robot\"".into()))?;
    let vars = sys.components[robot].variables();
    (1..=4)
        .map(|i| {
            let name = format!("actuator_coulomb{i}");
            let start = vars
                .iter()
                .find(|v| v.name == name)
                .and_then(|v| v.start.as_deref())
                .and_then(|s| s.trim().parse::<f64>().ok());
            start
                .map(|f| format!("robot.{name}={}", f * scale))
                .ok_or_else(|| {
                    ExperimentError::Cosim(format!(
                        "robot.{name} has no numeric start value to scale"
                    ))
                })
        })
        .collect()
}
