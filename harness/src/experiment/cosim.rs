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

use super::settings::{Assignments, Recording, RunControl};
use super::{ExperimentError, Variant, VariantRun};
use crate::report::{self, Criteria, RunTable};
use cosim::{Cell, CosimError, Master, RowSink, RunOptions, SystemSpec};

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
    let control = RunControl {
        stop_time,
        ..RunControl::default()
    };
    run_system(sys, &source, variant, sets, control)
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
    let control = RunControl {
        stop_time,
        ..RunControl::default()
    };
    run_system(sys, &source, variant, sets, control)
}

/// Runs `sys` (the knee-rotation wiring, whatever its components are) with
/// `variant`, then `sets` (FMU variables and [`super::parameter::EXTRAS`],
/// checked against the FMU tables), as long as `control` says; `source`
/// names the run in its report. A failed run keeps its rows: the report
/// covers them and `failure` says when and why it stopped.
pub fn run_system(
    mut sys: SystemSpec,
    source: &str,
    variant: Variant,
    sets: &[String],
    control: RunControl,
) -> Result<VariantRun, ExperimentError> {
    let mut assign = Assignments::new(&mut sys, control);
    for s in variant
        .sets()
        .iter()
        .copied()
        .chain(sets.iter().map(String::as_str))
    {
        assign.apply(s)?;
    }
    let control = assign.control;
    let mut opts = RunOptions::for_system(&sys);
    opts.algorithm = cosim::Algorithm::GaussSeidel;
    if let Some(t) = control.stop_time {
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
        .filter(|&(ci, vi)| match control.recording {
            Recording::Everything => true,
            Recording::Analysed => {
                let name = sys.column_name(ci, vi);
                report::ANALYSED_COLUMNS.contains(&name.as_str())
            }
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
    let mut recorder = Recorder {
        table: RunTable::default(),
        row: Vec::new(),
        watch: control.stop_after_loss.map(LossWatch::new),
    };
    let failure = match Master::new(&sys, opts) {
        Err(e) => Some((0.0, e.to_string())),
        Ok(master) => match master.run_into(&mut recorder, &mut |_| {}) {
            Ok(_) => None,
            Err(CosimError::Write { source, .. })
                if source.get_ref().is_some_and(|e| e.is::<StopAfterLoss>()) =>
            {
                None
            }
            Err(e) => {
                let t = recorder
                    .table
                    .column("time")
                    .and_then(|c| c.last().copied())
                    .unwrap_or(0.0);
                Some((t, e.to_string()))
            }
        },
    };
    let wall = started.elapsed();
    if recorder.table.rows() == 0 {
        let (t, m) = failure.unwrap_or((0.0, "no rows".into()));
        return Err(ExperimentError::Cosim(format!("{source}: t = {t} s: {m}")));
    }
    let table = recorder.table;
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

/// What a [`Recorder`] returns from its write to end the run: the master
/// stops at the sink's first error, and this one is a requested end.
#[derive(Debug, thiserror::Error)]
#[error("the run ended {0} s after control was lost (stop_after_loss)")]
struct StopAfterLoss(f64);

/// The loss-of-control test of the report, cycle by cycle, to end a run
/// `after` seconds past the first loss.
struct LossWatch {
    after: f64,
    /// Columns (in the master's row, after `time`): detJ, the true pose,
    /// X_a, Δι.
    det_j: usize,
    x: [usize; 4],
    x_a: [usize; 4],
    d_iota: [usize; 4],
    det0: Option<f64>,
    lost_at: Option<f64>,
}

impl LossWatch {
    fn new(after: f64) -> LossWatch {
        LossWatch {
            after,
            det_j: 0,
            x: [0; 4],
            x_a: [0; 4],
            d_iota: [0; 4],
            det0: None,
            lost_at: None,
        }
    }

    fn locate(&mut self, columns: &[String]) -> std::io::Result<()> {
        let find = |name: String| {
            columns.iter().position(|c| *c == name).ok_or_else(|| {
                std::io::Error::other(format!(
                    "stop_after_loss needs the column {name}, which the run does not record"
                ))
            })
        };
        let quad = |comp: &str, names: [&str; 4], suffix: &str| -> std::io::Result<[usize; 4]> {
            let mut out = [0; 4];
            for (o, n) in out.iter_mut().zip(names) {
                *o = find(format!("{comp}.{n}{suffix}"))?;
            }
            Ok(out)
        };
        self.det_j = find("robot.detJ".into())?;
        self.x = quad("robot", robot::POSE_AXES, "")?;
        self.x_a = quad("controller", robot::POSE_AXES, "_a")?;
        self.d_iota = quad("controller", ["dIota1", "dIota2", "dIota3", "dIota4"], "")?;
        Ok(())
    }

    fn check(&mut self, time: f64, values: &[Cell]) -> std::io::Result<()> {
        let at = |i: usize| values[i].as_f64();
        let det_j = at(self.det_j);
        // As the report: the first finite, non-zero det J is the start's sign.
        if self.det0.is_none() && det_j.is_finite() && det_j != 0.0 {
            self.det0 = Some(det_j);
        }
        let det0 = self.det0.unwrap_or(0.0);
        if self.lost_at.is_none() {
            let x = self.x.map(at);
            let x_a = self.x_a.map(at);
            let d_iota = self.d_iota.map(|i| at(i).round() as i32);
            if Criteria::default()
                .loss(det0, det_j, d_iota, &x, &x_a)
                .is_some()
            {
                self.lost_at = Some(time);
            }
        }
        match self.lost_at {
            Some(tl) if time > tl + self.after => {
                Err(std::io::Error::other(StopAfterLoss(self.after)))
            }
            _ => Ok(()),
        }
    }
}

/// The run's rows as a [`RunTable`], `time` first, as the master computes them.
struct Recorder {
    table: RunTable,
    row: Vec<f64>,
    watch: Option<LossWatch>,
}

impl RowSink for Recorder {
    fn begin(&mut self, columns: &[String]) -> std::io::Result<()> {
        let mut names = vec!["time".to_string()];
        names.extend(columns.iter().cloned());
        self.table = RunTable::new(names);
        match &mut self.watch {
            Some(w) => w.locate(columns),
            None => Ok(()),
        }
    }

    fn write_row(&mut self, time: f64, values: &[Cell]) -> std::io::Result<()> {
        self.row.clear();
        self.row.push(time);
        self.row.extend(values.iter().map(|c| c.as_f64()));
        self.table.push_row(&self.row);
        match &mut self.watch {
            Some(w) => w.check(time, values),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(variant: Variant, control: RunControl) -> VariantRun {
        let sys = knee_system::in_process_system().unwrap();
        run_system(sys, "test", variant, &[], control).unwrap()
    }

    /// A run recorded with only the analysed columns gives the report of
    /// the run recorded in full; stopping after the loss keeps the loss.
    #[test]
    fn the_analysed_columns_and_the_early_stop_keep_the_report() {
        let full = RunControl {
            stop_time: Some(12.0),
            ..RunControl::default()
        };
        let everything = run(Variant::Conventional, full);
        let analysed = run(
            Variant::Conventional,
            RunControl {
                recording: Recording::Analysed,
                ..full
            },
        );
        assert!(everything.failure.is_none() && analysed.failure.is_none());
        assert_eq!(
            analysed.table.names().len(),
            report::ANALYSED_COLUMNS.len() + 1
        );
        assert!(everything.table.names().len() > 3 * analysed.table.names().len());
        assert_eq!(
            everything.report.to_json(),
            analysed.report.to_json(),
            "the report of the analysed columns"
        );
        let lost = everything
            .report
            .lost_control_time
            .expect("the conventional controller loses control within 12 s");

        let stopped = run(
            Variant::Conventional,
            RunControl {
                stop_after_loss: Some(0.5),
                recording: Recording::Analysed,
                ..full
            },
        );
        assert!(stopped.failure.is_none(), "{:?}", stopped.failure);
        assert_eq!(stopped.report.lost_control_time, Some(lost));
        assert_eq!(
            stopped.report.lost_control_reason,
            everything.report.lost_control_reason
        );
        let end = *stopped.table.column("time").unwrap().last().unwrap();
        assert!(
            end > lost + 0.5 && end < lost + 0.5 + 0.0101,
            "ended at {end} s, control lost at {lost} s"
        );
    }
}
