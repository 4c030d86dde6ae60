//! `harness identify LOG... [--geometry FILE] [--out DIR]`: fit the drives
//! to lab experiment folders or `hw_adapter` logs (the `identify` crate) and
//! write identified.json, identified.ssv, report.md and the figures.

use std::path::{Path, PathBuf};

use identify::Identification;
use plotters::prelude::*;

use harness::plot::write_png;
use harness::report::figures::{
    draw, Panel, Series, Stroke, BLUE_C, GREEN_C, GREY_C, ORANGE_C, RED_C,
};

#[derive(clap::Args)]
pub struct Args {
    /// Lab experiment folders (with controller.toml) or hw_adapter CSV logs (summary JSON next to each).
    #[arg(required = true)]
    pub logs: Vec<PathBuf>,
    /// Robot geometry TOML for every log (default: each log's own).
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "results/identify")]
    pub out: PathBuf,
    /// Leave out the closed-loop replays.
    #[arg(long)]
    pub no_replay: bool,
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let geometry = match &args.geometry {
        Some(p) => {
            Some(robot::Robot::from_toml_file(p).map_err(|e| format!("{}: {e}", p.display()))?)
        }
        None => None,
    };
    let logs = args
        .logs
        .iter()
        .map(|p| identify::read_log(p, geometry.as_ref()))
        .collect::<Result<Vec<_>, _>>()?;
    let opts = identify::Options {
        no_replay: args.no_replay,
        ..Default::default()
    };
    let id = identify::identify(&logs, &opts)?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let figures = write_figures(&id, &args.out)?;
    identify::output::write_all(&id, &args.out, &figures)?;
    for a in &id.actuators {
        let f = |e: &identify::Estimate| {
            e.value
                .map(|v| format!("{v:.2}"))
                .unwrap_or_else(|| "n.i.".into())
        };
        eprintln!(
            "{}: Coulomb {} N, viscous {} N s/m, breakaway {} N, mass {} kg, offset {} N",
            a.name,
            f(&a.coulomb_n),
            f(&a.viscous_n_s_per_m),
            f(&a.breakaway_n),
            f(&a.reflected_mass_kg),
            f(&a.offset_n)
        );
    }
    eprintln!(
        "wrote {}/identified.json, identified.ssv, report.md and {} figures",
        args.out.display(),
        figures.len()
    );
    Ok(())
}

fn write_figures(
    id: &Identification,
    out: &Path,
) -> Result<Vec<String>, Box<dyn std::error::Error>> {
    let mut names = Vec::new();
    let name = "friction.png";
    friction_figure(id, &out.join(name))
        .map_err(|e| format!("{}: {e}", out.join(name).display()))?;
    names.push(name.to_string());
    for (log, traces) in &id.replay_traces {
        let name = "replay.png".to_string();
        let mut panels = Vec::new();
        for i in 0..4 {
            let t = traces[0].t.clone();
            let mm = |v: &[[f64; 4]]| v.iter().map(|q| q[i] * 1e3).collect::<Vec<_>>();
            let s = |label: &str, y: Vec<f64>, t: &[f64], color, stroke| Series {
                label: label.into(),
                t: t.to_vec(),
                y,
                color,
                stroke,
                width: 2,
            };
            panels.push(Panel {
                title: format!("{} ({log})", identify::ACTUATOR_NAMES[i]),
                y_label: "length (mm)".into(),
                series: vec![
                    s("logged", mm(&traces[0].logged), &t, GREY_C, Stroke::Solid),
                    s(
                        "identified",
                        mm(&traces[0].simulated),
                        &t,
                        BLUE_C,
                        Stroke::Solid,
                    ),
                    s(
                        "defaults",
                        mm(&traces[1].simulated),
                        &traces[1].t,
                        ORANGE_C,
                        Stroke::Dashed,
                    ),
                    s(
                        "no Coulomb",
                        mm(&traces[2].simulated),
                        &traces[2].t,
                        RED_C,
                        Stroke::Dashed,
                    ),
                ],
                ..Panel::default()
            });
        }
        draw(
            &out.join(&name),
            "Closed-loop replay: logged vs simulated actuator lengths",
            &panels,
        )?;
        names.push(name);
    }
    // Estimates per experiment (index on the x axis, one panel per parameter and actuator group).
    let name = "per_experiment.png".to_string();
    let mut panels = Vec::new();
    for (title, get, unit) in [
        (
            "Coulomb friction",
            (|a: &identify::ActuatorFit| a.coulomb_n.value)
                as fn(&identify::ActuatorFit) -> Option<f64>,
            "N",
        ),
        ("viscous friction", |a| a.viscous_n_s_per_m.value, "N s/m"),
    ] {
        let colors = [BLUE_C, ORANGE_C, GREEN_C, RED_C];
        let mut series = Vec::new();
        for i in 0..4 {
            let (mut t, mut y) = (Vec::new(), Vec::new());
            for (k, g) in id.per_experiment.iter().enumerate() {
                if let Some(v) = get(&g.actuators[i]) {
                    t.push(k as f64 + 1.0);
                    y.push(if i == 3 { v / 10.0 } else { v });
                }
            }
            series.push(Series {
                label: format!(
                    "{}{}",
                    identify::ACTUATOR_NAMES[i],
                    if i == 3 { " / 10" } else { "" }
                ),
                t,
                y,
                color: colors[i],
                stroke: Stroke::Solid,
                width: 2,
            });
        }
        panels.push(Panel {
            title: format!("{title} per experiment (x: experiment number in report.md; identified values only)"),
            y_label: unit.into(),
            series,
            ..Panel::default()
        });
    }
    draw(&out.join(&name), "Estimates per experiment", &panels)?;
    names.push(name);
    Ok(names)
}

/// Friction force against velocity per actuator: the samples, the fit and
/// its bootstrap band.
fn friction_figure(id: &Identification, path: &Path) -> Result<(), harness::plot::PlotError> {
    let size = (1200u32, 900u32);
    write_png(path, size, |buf| {
        let root = BitMapBackend::with_buffer(buf, size).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(
            "Friction force against velocity (F - F_rigid - m q'' - F_0)",
            ("sans-serif", 22),
        )?;
        for (i, area) in root.split_evenly((2, 2)).iter().enumerate() {
            let pts = &id.friction_points[i];
            let a = &id.actuators[i];
            let (mut v0, mut v1, mut f0, mut f1) = (-1e-3, 1e-3, -1.0, 1.0);
            for &(v, f) in pts {
                v0 = f64::min(v0, v);
                v1 = f64::max(v1, v);
                f0 = f64::min(f0, f);
                f1 = f64::max(f1, f);
            }
            let mut chart = ChartBuilder::on(area)
                .caption(
                    format!("{} (n.i. = not identified)", a.name),
                    ("sans-serif", 18),
                )
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(60)
                .build_cartesian_2d(v0 * 1e3..v1 * 1e3, f0..f1)?;
            chart
                .configure_mesh()
                .x_desc("q' (mm/s)")
                .y_desc("N")
                .draw()?;
            chart.draw_series(
                pts.iter()
                    .map(|&(v, f)| Circle::new((v * 1e3, f), 1, GREY_C.mix(0.4).filled())),
            )?;
            let line = |b: f64, fc: f64| {
                (0..=100).map(move |k| {
                    let v = v0 + (v1 - v0) * k as f64 / 100.0;
                    (v * 1e3, b * v + fc * v.signum())
                })
            };
            for &(b, fc) in id.friction_band[i].iter().step_by(10) {
                chart.draw_series(LineSeries::new(line(b, fc), BLUE_C.mix(0.15)))?;
            }
            if let (Some(b), Some(fc)) = (a.viscous_n_s_per_m.value, a.coulomb_n.value) {
                chart.draw_series(LineSeries::new(line(b, fc), BLUE_C.stroke_width(3)))?;
            }
        }
        root.present()?;
        Ok(())
    })
}
