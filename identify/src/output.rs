//! What an identification writes: identified.json, identified.ssv (an SSP
//! 1.0 parameter set of the KneeRobot FMU's drive parameters) and report.md.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::{json, Value};

use crate::error::{IdentifyError, Result};
use crate::fit::{ActuatorFit, Estimate};
use crate::Identification;

/// KneeRobot FMU parameter names of actuator `i` (1-based in the name).
pub fn coulomb_name(i: usize) -> String {
    format!("actuator_coulomb{}", i + 1)
}
pub fn damping_name(i: usize) -> String {
    format!("actuator_damping{}", i + 1)
}
pub fn mass_name(i: usize) -> String {
    format!("actuator_mass{}", i + 1)
}
pub fn breakaway_name(i: usize) -> String {
    format!("actuator_breakaway{}", i + 1)
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|source| IdentifyError::Write {
        path: path.into(),
        source,
    })
}

pub fn to_json(id: &Identification) -> Value {
    json!({
        "actuators": id.actuators,
        "validation": {
            "replay_rms_mm": id.replay_rms,
            "holdout_force_rms_n": id.holdout.identified_rms_n,
            "holdout_force_rms_n_defaults": id.holdout.defaults_rms_n,
            "holdout_folds": id.holdout.folds,
            "holdout_samples": id.holdout.samples,
            "replays": id.replays,
            "not_replayed": id.not_replayed.iter().map(|(l, w)| json!({"log": l, "reason": w})).collect::<Vec<_>>(),
        },
        "logs": id.logs,
        "per_experiment": id.per_experiment,
        "per_day": id.per_day,
    })
}

/// The identified values as an SSP 1.0 ParameterSet; parameters the data
/// do not determine are left out (the FMU's defaults apply) and listed in
/// a comment.
pub fn to_ssv(id: &Identification, name: &str) -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        s,
        "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{name}\">"
    );
    let mut left_out = Vec::new();
    s.push_str("  <ssv:Parameters>\n");
    for (i, a) in id.actuators.iter().enumerate() {
        for (pname, e, what) in [
            (coulomb_name(i), &a.coulomb_n, "Coulomb friction (N)"),
            (
                damping_name(i),
                &a.viscous_n_s_per_m,
                "viscous friction (N s/m)",
            ),
            (
                mass_name(i),
                &a.reflected_mass_kg,
                "reflected drive mass (kg)",
            ),
            (breakaway_name(i), &a.breakaway_n, "breakaway friction (N)"),
        ] {
            match (e.identified, e.value) {
                (true, Some(v)) if v >= 0.0 => {
                    let _ = writeln!(
                        s,
                        "    <ssv:Parameter name=\"{pname}\" description=\"{what} of {}, identified: 95 % interval {:.6} .. {:.6}\"><ssv:Real value=\"{v:.6}\"/></ssv:Parameter>",
                        a.name,
                        e.low.unwrap_or(f64::NAN),
                        e.high.unwrap_or(f64::NAN),
                    );
                }
                _ => left_out.push(pname),
            }
        }
    }
    s.push_str("  </ssv:Parameters>\n");
    if !left_out.is_empty() {
        let _ = writeln!(
            s,
            "  <!-- not identified by these logs, the FMU's defaults apply: {} -->",
            left_out.join(", ")
        );
    }
    s.push_str("</ssv:ParameterSet>\n");
    s
}

fn p(e: &Estimate, digits: usize) -> String {
    match (e.value, e.low, e.high) {
        (Some(v), Some(l), Some(h)) => format!("**{v:.digits$}** [{l:.digits$}, {h:.digits$}]"),
        (None, Some(l), Some(h)) if l.is_finite() => {
            format!("not identified ([{l:.digits$}, {h:.digits$}])")
        }
        _ => "not identified".into(),
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "–".into())
}

fn spread(values: &[f64]) -> String {
    if values.is_empty() {
        return "–".into();
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    format!("{mean:.2} ± {sd:.2} ({lo:.2}..{hi:.2}, n={})", values.len())
}

type Getter = fn(&ActuatorFit) -> &Estimate;

const PARAMS: [(&str, Getter, usize); 5] = [
    ("Coulomb (N)", |a| &a.coulomb_n, 2),
    ("viscous (N s/m)", |a| &a.viscous_n_s_per_m, 1),
    ("breakaway (N)", |a| &a.breakaway_n, 2),
    ("reflected mass (kg)", |a| &a.reflected_mass_kg, 2),
    ("offset (N)", |a| &a.offset_n, 2),
];

pub fn to_report(id: &Identification, figures: &[String]) -> String {
    let mut r = String::new();
    let _ = writeln!(r, "# Drive identification\n");
    let _ = writeln!(
        r,
        "{} log(s), {} ticks, {} used. Per actuator: `F - F_rigid = m q'' + b q' + F_c sgn(q') + F_0` \
         on sliding ticks, `F = force_per_volt x sat(V)`, `F_rigid = J^-T (M X'' + C X' + dV/dX)` from the robot \
         model at the FK pose of the filtered encoder lengths (5 Hz zero-phase Butterworth). Relative-encoder logs \
         (pose unknown) replace `F_rigid + F_0` by a piecewise-linear function of their own length (2 cm hat \
         functions) and get their own lumped inertia: with one actuator moving, strokes in both directions at the \
         same length separate Coulomb friction from gravity without the model's gravity. Huber IRLS; 95 % intervals \
         from a stratified block bootstrap (1 s blocks resampled within each log). A parameter is *identified* when \
         the data excite it (>= 100 sliding ticks each way; absolute encoders for mass and offset; >= 8 starts for \
         breakaway) and its interval is narrower than half of max(|value|, the plant's argued default).\n",
        id.logs.len(),
        id.logs.iter().map(|l| l.ticks).sum::<usize>(),
        id.logs.iter().map(|l| l.ticks_used).sum::<usize>(),
    );
    let _ = writeln!(r, "## Identified parameters\n");
    let _ = writeln!(r, "| actuator | Coulomb F_c (N) | viscous b (N s/m) | breakaway (N) | reflected mass (kg) | offset F_0 (N) | sliding ticks (+/-) | starts |");
    let _ = writeln!(r, "|---|---|---|---|---|---|---|---|");
    for a in &id.actuators {
        let _ = writeln!(
            r,
            "| {} | {} | {} | {} | {} | {} | {} ({}/{}) | {} |",
            a.name,
            p(&a.coulomb_n, 2),
            p(&a.viscous_n_s_per_m, 1),
            p(&a.breakaway_n, 2),
            p(&a.reflected_mass_kg, 2),
            p(&a.offset_n, 2),
            a.samples,
            a.samples_extending,
            a.samples_retracting,
            a.starts
        );
    }
    let d = &id.drives_default;
    let _ = writeln!(
        r,
        "\nPlant defaults for comparison: Coulomb {:.1} / {:.1} N (limbs 1-3 / 4), viscous {:.0} N s/m, reflected mass {:.2} / {:.1} kg.\n",
        d.drive[0].coulomb, d.drive[3].coulomb, d.drive[0].damping, d.drive[0].mass, d.drive[3].mass
    );
    let notes: Vec<String> = id
        .actuators
        .iter()
        .flat_map(|a| {
            PARAMS.iter().filter_map(move |(name, get, _)| {
                let e = get(a);
                e.note
                    .as_ref()
                    .map(|n| format!("- {} {}: {}", a.name, name, n))
            })
        })
        .collect();
    if !notes.is_empty() {
        let _ = writeln!(r, "Not identified, and why:\n\n{}\n", notes.join("\n"));
    }

    let _ = writeln!(r, "## Validation (out of sample)\n");
    let _ = writeln!(
        r,
        "Force prediction on held-out data (leave one {} out, folds: {}; fitted without the fold, predicted on its \
         absolute-encoder sliding ticks):\n",
        if id.holdout.folds.len() > 1 && id.logs.iter().map(|l| &l.day).collect::<std::collections::BTreeSet<_>>().len() > 1 { "day" } else { "experiment" },
        id.holdout.folds.join(", ")
    );
    let _ = writeln!(
        r,
        "| actuator | identified rms (N) | plant defaults rms (N) | samples |"
    );
    let _ = writeln!(r, "|---|---|---|---|");
    for i in 0..4 {
        let _ = writeln!(
            r,
            "| {} | {} | {} | {} |",
            crate::ACTUATOR_NAMES[i],
            opt(id.holdout.identified_rms_n[i], 2),
            opt(id.holdout.defaults_rms_n[i], 2),
            id.holdout.samples[i]
        );
    }
    let _ = writeln!(
        r,
        "\nClosed-loop replay: each log's reference through its own controller law (controller.toml) into the \
         plant crate's `KneeRobot` (the KneeRobot FMU's code: rigid body, drives, stick-slip friction), started at \
         the FK pose of the first logged lengths, the encoders quantised as the robot's; rms of simulated minus \
         logged actuator length over the longest segment. *identified*: the identified values where identified, \
         the defaults elsewhere; *no Coulomb*: the same with Coulomb and breakaway friction 0.\n"
    );
    let _ = writeln!(
        r,
        "| log | ticks | identified (mm) q13/q23/q33/q42 | defaults (mm) | no Coulomb (mm) |"
    );
    let _ = writeln!(r, "|---|---|---|---|---|");
    let f4 = |v: &[f64; 4]| format!("{:.2} / {:.2} / {:.2} / {:.2}", v[0], v[1], v[2], v[3]);
    let o4 = |v: &[Option<f64>; 4]| v.iter().map(|x| opt(*x, 2)).collect::<Vec<_>>().join(" / ");
    for l in &id.replays {
        let _ = writeln!(
            r,
            "| {} | {} | {} | {} | {} |",
            l.log,
            l.ticks,
            f4(&l.identified_mm),
            f4(&l.defaults_mm),
            f4(&l.no_coulomb_mm)
        );
    }
    let _ = writeln!(
        r,
        "| **all** | {} | **{}** | **{}** | **{}** |\n",
        id.replays.iter().map(|l| l.ticks).sum::<usize>(),
        o4(&id.replay_rms.identified),
        o4(&id.replay_rms.defaults),
        o4(&id.replay_rms.no_coulomb)
    );
    for l in &id.replays {
        for s in &l.stopped {
            let _ = writeln!(r, "- {}: {}", l.log, s);
        }
    }
    for (l, why) in &id.not_replayed {
        let _ = writeln!(r, "- not replayed: {l}: {why}");
    }

    let _ = writeln!(r, "\n## Per experiment and per day\n");
    for (title, groups) in [("experiment", &id.per_experiment), ("day", &id.per_day)] {
        let _ = writeln!(r, "Estimates per {title} (identified values only; the same model and criteria, 100 bootstrap replicates):\n");
        let _ = writeln!(r, "| {title} | actuator | Coulomb (N) | viscous (N s/m) | breakaway (N) | mass (kg) | offset (N) |");
        let _ = writeln!(r, "|---|---|---|---|---|---|---|");
        for g in groups.iter() {
            for a in &g.actuators {
                let _ = writeln!(
                    r,
                    "| {} | {} | {} | {} | {} | {} | {} |",
                    g.group,
                    a.name,
                    p(&a.coulomb_n, 2),
                    p(&a.viscous_n_s_per_m, 1),
                    p(&a.breakaway_n, 2),
                    p(&a.reflected_mass_kg, 2),
                    p(&a.offset_n, 2)
                );
            }
        }
        let _ = writeln!(
            r,
            "\nSpread over the {title}s where identified (mean ± sd, min..max):\n"
        );
        let _ = writeln!(
            r,
            "| actuator | Coulomb (N) | viscous (N s/m) | breakaway (N) | mass (kg) | offset (N) |"
        );
        let _ = writeln!(r, "|---|---|---|---|---|---|");
        for i in 0..4 {
            let cells: Vec<String> = PARAMS
                .iter()
                .map(|(_, get, _)| {
                    let v: Vec<f64> = groups
                        .iter()
                        .filter_map(|g| get(&g.actuators[i]).value)
                        .collect();
                    spread(&v)
                })
                .collect();
            let _ = writeln!(
                r,
                "| {} | {} |",
                crate::ACTUATOR_NAMES[i],
                cells.join(" | ")
            );
        }
        let _ = writeln!(r);
    }

    let _ = writeln!(r, "## Logs\n");
    let _ = writeln!(r, "| log | day | controller | encoders | ticks | used | skipped (reasons) | missing position lines | sliding ticks q13/q23/q33/q42 | stuck ticks | starts | FK restarted from mocap | lab FK off mocap |");
    let _ = writeln!(r, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for l in &id.logs {
        let reasons: Vec<String> = l
            .skipped
            .iter()
            .filter(|(_, v)| **v > 0)
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        let j = |a: &[usize; 4]| format!("{}/{}/{}/{}", a[0], a[1], a[2], a[3]);
        let _ = writeln!(
            r,
            "| {} | {} | {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} |",
            l.name,
            l.day,
            l.controller,
            l.encoders,
            l.ticks,
            l.ticks_used,
            l.ticks_skipped,
            reasons.join(", "),
            l.missing_position_lines,
            j(&l.sliding),
            j(&l.stuck),
            j(&l.starts),
            l.fk_reseeded_from_mocap,
            l.lab_fk_disagrees_with_mocap
        );
    }
    if !figures.is_empty() {
        let _ = writeln!(r, "\n## Figures\n");
        for f in figures {
            let _ = writeln!(r, "![{f}]({f})");
        }
    }
    r
}

/// Write identified.json, identified.ssv and report.md into `dir`.
pub fn write_all(id: &Identification, dir: &Path, figures: &[String]) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| IdentifyError::Write {
        path: dir.into(),
        source,
    })?;
    let json = serde_json::to_string_pretty(&to_json(id)).expect("JSON of plain data");
    write(&dir.join("identified.json"), &json)?;
    write(&dir.join("identified.ssv"), &to_ssv(id, "identified"))?;
    write(&dir.join("report.md"), &to_report(id, figures))
}
