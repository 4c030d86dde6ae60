//! Identification of the 3UPS+RPU robot's drives from its logs.
//!
//! Readers for the lab's experiment folders ([`lab`]) and `hw_adapter`'s
//! CSV logs with their summaries ([`adapter`]), the preparation of
//! regression samples ([`prepare`]: alignment, skips, FK pose, the rigid
//! body's share from the robot model), the robust per-actuator fit with
//! block-bootstrap intervals ([`fit`]), out-of-sample validation
//! ([`validate`]: held-out days, closed-loop replay in the plant's drive
//! model) and the outputs ([`output`]: identified.json, an SSP parameter
//! set, report.md).

// Four actuators' parallel arrays are indexed together throughout.
#![allow(clippy::needless_range_loop)]

pub mod adapter;
pub mod error;
pub mod fit;
pub mod lab;
pub mod log;
pub mod output;
pub mod prepare;
pub mod signal;
pub mod validate;

use std::path::Path;

pub use error::{IdentifyError, Result};
pub use fit::{ActuatorFit, Estimate, FitSettings};
pub use log::{ControllerLaw, DriveLog};
use plant::Drives;
pub use prepare::{Prepared, Settings, Skip};
use robot::Robot;

/// Cutoffs (x the chosen one) of the filter-sensitivity fits that widen the intervals.
pub const SENSITIVITY_CUTOFFS: [f64; 2] = [0.7, 1.4];

/// The actuators in the order of every array here.
pub const ACTUATOR_NAMES: [&str; 4] = ["q13", "q23", "q33", "q42"];

/// Read a log: a lab experiment folder (with its `controller.toml`) or an
/// `hw_adapter` CSV log (with its summary JSON next to it).
pub fn read_log(path: &Path, geometry: Option<&Robot>) -> Result<DriveLog> {
    if path.is_dir() {
        lab::read_lab_folder(path, geometry)
    } else if path.is_file() {
        adapter::read_adapter_log(path, geometry)
    } else {
        Err(IdentifyError::Io {
            path: path.into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such folder or log"),
        })
    }
}

#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    pub prepare: Settings,
    pub fit: FitSettings,
    /// Skip the closed-loop replays (the slowest part).
    pub no_replay: bool,
}

/// What each log contributed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct LogSummary {
    pub path: String,
    pub name: String,
    pub day: String,
    pub controller: String,
    pub encoders: &'static str,
    pub ticks: usize,
    pub ticks_used: usize,
    pub ticks_skipped: usize,
    pub skipped: std::collections::BTreeMap<&'static str, usize>,
    pub position_lines: usize,
    pub missing_position_lines: usize,
    pub missing_command: usize,
    pub non_finite_lines: usize,
    pub gaps: usize,
    pub fk_reseeded_from_mocap: usize,
    pub lab_fk_disagrees_with_mocap: usize,
    /// Sliding samples / stuck ticks / starts per actuator.
    pub sliding: [usize; 4],
    pub stuck: [usize; 4],
    pub starts: [usize; 4],
}

/// The estimates of one group of logs (an experiment or a day).
#[derive(Debug, Clone, serde::Serialize)]
pub struct GroupFit {
    pub group: String,
    pub actuators: Vec<ActuatorFit>,
}

/// Replay rms (mm) per actuator for the three parameter sets.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReplayRms {
    pub identified: [Option<f64>; 4],
    pub defaults: [Option<f64>; 4],
    pub no_coulomb: [Option<f64>; 4],
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct ReplayLog {
    pub log: String,
    pub ticks: usize,
    pub identified_mm: [f64; 4],
    pub defaults_mm: [f64; 4],
    pub no_coulomb_mm: [f64; 4],
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub stopped: Vec<String>,
}

#[derive(Debug, Clone)]
pub struct Identification {
    pub actuators: [ActuatorFit; 4],
    pub logs: Vec<LogSummary>,
    pub per_experiment: Vec<GroupFit>,
    pub per_day: Vec<GroupFit>,
    pub holdout: validate::Holdout,
    pub replay_rms: ReplayRms,
    pub replays: Vec<ReplayLog>,
    pub not_replayed: Vec<(String, String)>,
    /// First replayed log's traces (identified, defaults, no Coulomb), for the figures.
    pub replay_traces: Vec<(String, [validate::ReplayTrace; 3])>,
    /// Friction samples per actuator `(q', F - F_rigid - m q'' - F_0)`, thinned, for the figures.
    pub friction_points: [Vec<(f64, f64)>; 4],
    /// Replicates of (viscous, Coulomb) per actuator, for the figures' band.
    pub friction_band: [Vec<(f64, f64)>; 4],
    /// The plant parameters the identification leads to.
    pub drives_identified: Drives,
    pub drives_default: Drives,
}

/// Plant drives with the identified values where identified, the
/// defaults elsewhere.
pub fn identified_drives(fits: &[ActuatorFit; 4]) -> Drives {
    let mut d = Drives::real_robot([0.0; 4], [1.0; 4]);
    for (i, f) in fits.iter().enumerate() {
        if let Some(v) = f.coulomb_n.value {
            d.drive[i].coulomb = v.max(0.0);
        }
        if let Some(v) = f.viscous_n_s_per_m.value {
            d.drive[i].damping = v.max(0.0);
        }
        if let Some(v) = f.reflected_mass_kg.value {
            d.drive[i].mass = v.max(0.0);
        }
        if let Some(v) = f.breakaway_n.value {
            d.drive[i].breakaway = v.max(0.0);
        }
    }
    d
}

fn summary(log: &DriveLog, p: &Prepared) -> LogSummary {
    LogSummary {
        path: log.path.display().to_string(),
        name: log.name.clone(),
        day: log.day.clone(),
        controller: log.controller.name().into(),
        encoders: if p.relative { "relative" } else { "absolute" },
        ticks: p.ticks,
        ticks_used: p.usable,
        ticks_skipped: p.skipped_total(),
        skipped: p.skipped.iter().map(|(k, v)| (k.name(), *v)).collect(),
        position_lines: log.counts.lines,
        missing_position_lines: log.counts.missing_ticks,
        missing_command: log.counts.missing_command,
        non_finite_lines: log.counts.non_finite,
        gaps: log.counts.gaps,
        fk_reseeded_from_mocap: p.fk_reseeded,
        lab_fk_disagrees_with_mocap: p.lab_fk_disagrees,
        sliding: std::array::from_fn(|i| p.actuators[i].rows.len()),
        stuck: std::array::from_fn(|i| p.actuators[i].stuck),
        starts: std::array::from_fn(|i| p.actuators[i].starts.len()),
    }
}

fn fit_group(name: String, logs: &[&Prepared], fs: &FitSettings) -> GroupFit {
    GroupFit {
        group: name,
        actuators: (0..4)
            .map(|i| fit::fit_actuator(logs, i, fs, &[]).0)
            .collect(),
    }
}

/// Identify the drives from `logs`.
pub fn identify(logs: &[DriveLog], opts: &Options) -> Result<Identification> {
    if logs.is_empty() {
        return Err(IdentifyError::NoLogs);
    }
    let prepared: Vec<Prepared> = logs
        .iter()
        .map(|l| prepare::prepare(l, &opts.prepare))
        .collect::<Result<_>>()?;
    let all: Vec<&Prepared> = prepared.iter().collect();
    // The same fit on samples filtered at other cutoffs: the filter's share
    // of the uncertainty.
    let mut sensitivity: [Vec<[f64; fit::SHARED]>; 4] = Default::default();
    for factor in SENSITIVITY_CUTOFFS {
        let st = Settings {
            cutoff_hz: opts.prepare.cutoff_hz * factor,
            ..opts.prepare
        };
        let Ok(alt) = logs
            .iter()
            .map(|l| prepare::prepare(l, &st))
            .collect::<Result<Vec<_>>>()
        else {
            continue;
        };
        let alt: Vec<&Prepared> = alt.iter().collect();
        let quick = FitSettings {
            bootstrap: 0,
            ..opts.fit
        };
        for (i, s) in sensitivity.iter_mut().enumerate() {
            if let Some(r) = fit::regress(&alt, i, &quick) {
                s.push(r.shared());
            }
        }
    }
    let mut regs = Vec::new();
    let mut fits = Vec::new();
    for i in 0..4 {
        let (f, r) = fit::fit_actuator(&all, i, &opts.fit, &sensitivity[i]);
        fits.push(f);
        regs.push(r);
    }
    let actuators: [ActuatorFit; 4] = fits.try_into().expect("four actuators");

    // Figures' data: friction part of each sample, thinned to ~4000 points.
    let mut friction_points: [Vec<(f64, f64)>; 4] = Default::default();
    let mut friction_band: [Vec<(f64, f64)>; 4] = Default::default();
    for i in 0..4 {
        let Some(reg) = &regs[i] else { continue };
        let b = reg.shared();
        let n: usize = prepared
            .iter()
            .filter(|p| !p.relative)
            .map(|p| p.actuators[i].rows.len())
            .sum();
        let every = (n / 4000).max(1);
        for r in prepared
            .iter()
            .filter(|p| !p.relative)
            .flat_map(|p| &p.actuators[i].rows)
            .step_by(every)
        {
            friction_points[i].push((r.v, r.force - r.rigid - b[0] * r.a - b[3]));
        }
        friction_band[i] = reg.replicates.iter().map(|r| (r[1], r[2])).collect();
    }

    let per_experiment = prepared
        .iter()
        .map(|p| {
            fit_group(
                p.name.clone(),
                &[p],
                &FitSettings {
                    bootstrap: 100,
                    ..opts.fit
                },
            )
        })
        .collect();
    let mut days: Vec<String> = prepared.iter().map(|p| p.day.clone()).collect();
    days.sort();
    days.dedup();
    let per_day = days
        .iter()
        .map(|d| {
            let g: Vec<&Prepared> = prepared.iter().filter(|p| &p.day == d).collect();
            fit_group(
                d.clone(),
                &g,
                &FitSettings {
                    bootstrap: 100,
                    ..opts.fit
                },
            )
        })
        .collect();
    let holdout = validate::holdout(&prepared, &opts.fit);

    let drives_default = Drives::real_robot([0.0; 4], [1.0; 4]);
    let drives_identified = identified_drives(&actuators);
    let mut no_coulomb = drives_identified;
    for d in no_coulomb.drive.iter_mut() {
        d.coulomb = 0.0;
        d.breakaway = 0.0;
    }
    let mut replays = Vec::new();
    let mut not_replayed = Vec::new();
    let mut replay_traces = Vec::new();
    let mut se = [[0.0; 4]; 3];
    let mut count = [0usize; 3];
    for log in logs {
        if opts.no_replay {
            break;
        }
        if let Some(why) = validate::replay_unavailable(log) {
            not_replayed.push((log.name.clone(), why.to_string()));
            continue;
        }
        let sets = [&drives_identified, &drives_default, &no_coulomb];
        let mut out = Vec::new();
        for d in sets {
            match validate::replay(log, d) {
                Ok(r) => out.push(r),
                Err(e) => {
                    not_replayed.push((log.name.clone(), e));
                    break;
                }
            }
        }
        if out.len() != 3 {
            continue;
        }
        let n = out[0].ticks;
        for (s, r) in out.iter().enumerate() {
            count[s] += r.ticks;
            for i in 0..4 {
                se[s][i] += r.rms_mm[i].powi(2) * r.ticks as f64;
            }
        }
        replays.push(ReplayLog {
            log: log.name.clone(),
            ticks: n,
            identified_mm: out[0].rms_mm,
            defaults_mm: out[1].rms_mm,
            no_coulomb_mm: out[2].rms_mm,
            stopped: out
                .iter()
                .zip(["identified", "defaults", "no_coulomb"])
                .filter_map(|(r, name)| {
                    r.stopped
                        .as_ref()
                        .map(|(t, e)| format!("{name}: plant stopped at {t:.2} s: {e}"))
                })
                .collect(),
        });
        if replay_traces.is_empty() {
            let mut it = out.into_iter().map(|r| r.trace);
            let traces = [
                it.next().expect("3"),
                it.next().expect("3"),
                it.next().expect("3"),
            ];
            replay_traces.push((log.name.clone(), traces));
        }
    }
    // Pooled over the replayed ticks of every log.
    let pooled = |s: usize| -> [Option<f64>; 4] {
        std::array::from_fn(|i| (count[s] > 0).then(|| (se[s][i] / count[s] as f64).sqrt()))
    };
    let replay_rms = ReplayRms {
        identified: pooled(0),
        defaults: pooled(1),
        no_coulomb: pooled(2),
    };
    let logs_out = logs
        .iter()
        .zip(&prepared)
        .map(|(l, p)| summary(l, p))
        .collect();
    Ok(Identification {
        actuators,
        logs: logs_out,
        per_experiment,
        per_day,
        holdout,
        replay_rms,
        replays,
        not_replayed,
        replay_traces,
        friction_points,
        friction_band,
        drives_identified,
        drives_default,
    })
}
