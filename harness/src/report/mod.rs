//! `harness report`: the paper's Table 2, the lost-control verdict and
//! Figures 9 to 13 from recorded knee-rotation runs (co-simulation, the
//! in-process experiment, or a live log of the hardware adapter).
//!
//! - [`table`]: a run as named columns, read from / written to CSV;
//! - [`analysis`]: lost control, warning time, min Omega of the true pose,
//!   and MAE / MAPE / AVR through `controller::metrics`;
//! - [`figures`]: the PNG figures;
//! - this file: the report set (report.json, report.md, figure files).

pub mod analysis;
pub mod figures;
pub mod markdown;
pub mod table;

use std::path::{Path, PathBuf};

use robot::Robot;
use serde_json::{json, Map, Value};
use thiserror::Error;

pub use analysis::{
    analyse, Criteria, LossReason, RunReport, ANALYSED_COLUMNS, LOST_CONTROL_DEFINITION,
};
pub use table::RunTable;

use figures::{Panel, Series, Stroke, BLUE_C, GREEN_C, GREY_C, ORANGE_C, PURPLE_C, RED_C};

/// Why a report could not be made.
#[derive(Debug, Error)]
pub enum ReportError {
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    #[error("{file}, line {line}: {message}")]
    Csv {
        file: String,
        line: usize,
        message: String,
    },
    #[error("{file}: no column \"{column}\" (a knee-rotation run needs time, controller.* and robot.* columns)")]
    MissingColumn { file: String, column: String },
    #[error("{file}: only {cycles} controller cycles recorded; a report needs at least 2")]
    TooShort { file: String, cycles: usize },
    #[error("{file}: metrics: {message}")]
    Metrics { file: String, message: String },
    #[error("figure {path}: {message}")]
    Plot { path: PathBuf, message: String },
    #[error("{0}")]
    Usage(String),
}

/// The paper's published figures, for side-by-side tables.
pub mod paper {
    /// Table 2, Phase I (mannequin) and Phase II (human limb).
    pub const MAE_MM: [f64; 2] = [2.30, 1.02];
    pub const MAPE_PERCENT: [f64; 2] = [0.31, 0.12];
    pub const AVR_N: [f64; 2] = [3.42, 3.83];
    /// The bounds the text draws from Table 2.
    pub const MAE_BOUND_MM: f64 = 2.5;
    pub const MAPE_BOUND_PERCENT: f64 = 0.4;
    pub const AVR_BOUND_N: f64 = 5.0;
    /// Section 4.2, Phase I with the conventional controller.
    pub const LOST_CONTROL_TIME_S: f64 = 11.46;
    pub const FIRST_WARNING_TIME_S: f64 = 9.77;
    pub const WARNING_TIME_S: f64 = 1.69;
    /// Avoidance periods in Fig. 11 (Phase II).
    pub const AVOIDANCE_PERIODS: usize = 3;
}

/// What the caller knows about how the runs were made.
#[derive(Debug, Clone, Default)]
pub struct Context {
    pub title: String,
    /// Lines for the report's "How this was run" section.
    pub notes: Vec<String>,
    /// Extra top-level keys for report.json (e.g. the mode, the parameters).
    pub extra: Map<String, Value>,
}

/// The files a report wrote.
#[derive(Debug, Clone)]
pub struct Written {
    pub json: PathBuf,
    pub markdown: PathBuf,
    pub figures: Vec<PathBuf>,
    pub report: Value,
}

/// The report.json document of `runs` (keys are the run labels).
pub fn report_json(runs: &[RunReport], ctx: &Context) -> Value {
    let mut root = Map::new();
    for r in runs {
        root.insert(r.label.clone(), r.to_json());
    }
    root.insert(
        "lost_control_definition".into(),
        Value::String(LOST_CONTROL_DEFINITION.into()),
    );
    root.insert(
        "paper".into(),
        json!({
            "table2": {"phase_I": {"mae_mm": paper::MAE_MM[0], "mape_percent": paper::MAPE_PERCENT[0], "avr_n": paper::AVR_N[0]},
                       "phase_II": {"mae_mm": paper::MAE_MM[1], "mape_percent": paper::MAPE_PERCENT[1], "avr_n": paper::AVR_N[1]}},
            "bounds": {"mae_mm": paper::MAE_BOUND_MM, "mape_percent": paper::MAPE_BOUND_PERCENT, "avr_n": paper::AVR_BOUND_N},
            "conventional_lost_control_time_s": paper::LOST_CONTROL_TIME_S,
            "conventional_warning_time_s": paper::WARNING_TIME_S,
        }),
    );
    root.insert(
        "metrics_reading".into(),
        Value::String("MAE/MAPE/AVR: deviation q_d - q_a; mean over each avoidance period's samples, then mean over the periods, averaged over the four actuators (controller::metrics). *_summed: the printed equations' sum over the periods.".into()),
    );
    for (k, v) in &ctx.extra {
        root.insert(k.clone(), v.clone());
    }
    Value::Object(root)
}

/// Reads each CSV, analyses it and writes the report into `out`. Labels
/// come from `labels` or, when empty, from the recorded controller settings.
pub fn report_from_csvs(
    paths: &[PathBuf],
    labels: &[String],
    out: &Path,
    ctx: &Context,
) -> Result<Written, ReportError> {
    if paths.is_empty() {
        return Err(ReportError::Usage("no run given".into()));
    }
    if !labels.is_empty() && labels.len() != paths.len() {
        return Err(ReportError::Usage(format!(
            "{} labels for {} runs",
            labels.len(),
            paths.len()
        )));
    }
    let mut tables = Vec::new();
    for p in paths {
        tables.push((RunTable::read_csv(p)?, p.display().to_string()));
    }
    let mut used: Vec<String> = Vec::new();
    let mut reports = Vec::new();
    for (i, (t, src)) in tables.iter().enumerate() {
        let mut label = labels.get(i).cloned().unwrap_or_else(|| label_of(t));
        if used.contains(&label) {
            let mut k = 2;
            while used.contains(&format!("{label}_{k}")) {
                k += 1;
            }
            label = format!("{label}_{k}");
        }
        used.push(label.clone());
        reports.push(analyse(
            t,
            &label,
            src,
            &Robot::paper(),
            &Criteria::default(),
        )?);
    }
    write_report(&reports, out, ctx)
}

/// `conventional`, `complemented`, `complemented_gate_c` (the option that
/// also gates the admittance on Omega_c) or `complemented_slow_vd` (v_d =
/// 4 mm/s), from the recorded parameters.
pub fn label_of(t: &RunTable) -> String {
    let flag = |n: &str| t.column(n).and_then(|c| c.first().copied());
    match flag("controller.avoidance") {
        Some(0.0) => "conventional".into(),
        Some(_) if flag("controller.ext_pin_gate_c").is_some_and(|g| g != 0.0) => {
            "complemented_gate_c".into()
        }
        Some(_) if flag("controller.anti_chatter").is_some_and(|g| g != 0.0) => {
            "complemented_anti_chatter".into()
        }
        Some(_)
            if flag("controller.v_d")
                .is_some_and(|v| (v - crate::experiment::SLOW_V_D).abs() < 1e-12) =>
        {
            "complemented_slow_vd".into()
        }
        Some(_) => "complemented".into(),
        None => "run".into(),
    }
}

/// Writes report.json, report.md and the figures of `runs` into `out`.
pub fn write_report(runs: &[RunReport], out: &Path, ctx: &Context) -> Result<Written, ReportError> {
    std::fs::create_dir_all(out).map_err(|e| ReportError::Io {
        path: out.to_path_buf(),
        message: e.to_string(),
    })?;
    let figures = write_figures(runs, out)?;
    let report = report_json(runs, ctx);
    let json_path = out.join("report.json");
    let text = serde_json::to_string_pretty(&report).expect("a JSON value serialises");
    std::fs::write(&json_path, text + "\n").map_err(|e| ReportError::Io {
        path: json_path.clone(),
        message: e.to_string(),
    })?;
    let md_path = out.join("report.md");
    let names: Vec<String> = figures
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let md = markdown::render(runs, ctx, &names);
    std::fs::write(&md_path, md).map_err(|e| ReportError::Io {
        path: md_path.clone(),
        message: e.to_string(),
    })?;
    Ok(Written {
        json: json_path,
        markdown: md_path,
        figures,
        report,
    })
}

fn shading(r: &RunReport) -> Vec<(f64, f64)> {
    r.metrics
        .periods
        .iter()
        .filter_map(|p| Some((p.start_time_s?, p.end_time_s? + r.t_s)))
        .collect()
}

fn markers(r: &RunReport) -> Vec<(f64, String)> {
    r.lost_control_time
        .map(|t| vec![(t, format!("control lost, t = {t:.2} s"))])
        .unwrap_or_default()
}

fn run_title(r: &RunReport) -> String {
    let what = match r.label.as_str() {
        "conventional" => "conventional admittance controller".to_string(),
        "complemented" => "complemented admittance controller (published Algorithm 1)".to_string(),
        "complemented_gate_c" => "complemented, option: ext_pin also gated on min Ω_c".to_string(),
        "complemented_slow_vd" => "complemented (published Algorithm 1), v_d = 4 mm/s".to_string(),
        "complemented_anti_chatter" => "complemented, option: anti-chatter hysteresis".to_string(),
        other => other.to_string(),
    };
    match r.lost_control_time {
        Some(t) => format!("{what}: control lost at {t:.2} s"),
        None => format!("{what}: control kept"),
    }
}

fn series(
    label: &str,
    t: &[f64],
    y: Vec<f64>,
    color: plotters::style::RGBColor,
    stroke: Stroke,
    width: u32,
) -> Series {
    Series {
        label: label.into(),
        t: t.to_vec(),
        y,
        color,
        stroke,
        width,
    }
}

fn omega_panel(r: &RunReport, others: &[&RunReport]) -> Panel {
    let s = &r.signals;
    let mut series_v = vec![
        series(
            "min Ω_a (reference X_a)",
            &s.time,
            s.min_omega_a.clone(),
            BLUE_C,
            Stroke::Solid,
            2,
        ),
        series(
            "min Ω_c (measured X_c)",
            &s.time,
            s.min_omega_c.clone(),
            ORANGE_C,
            Stroke::Dashed,
            2,
        ),
    ];
    for o in others {
        series_v.push(series(
            &format!("min Ω_c, {}", o.label),
            &o.signals.time,
            o.signals.min_omega_c.clone(),
            GREY_C,
            Stroke::Solid,
            1,
        ));
    }
    let start = s
        .min_omega_a
        .iter()
        .chain(&s.min_omega_c)
        .copied()
        .find(|v| v.is_finite())
        .unwrap_or(4.0);
    Panel {
        title: run_title(r),
        y_label: "min Ω (deg)".into(),
        series: series_v,
        hlines: vec![(r.omega_lim_deg, format!("Ω_lim = {} deg", r.omega_lim_deg))],
        shaded: shading(r),
        markers: markers(r),
        y_range: Some((0.0, (1.6 * start).max(2.0 * r.omega_lim_deg))),
    }
}

/// Figures 9 to 13 of `runs`; returns the files written.
pub fn write_figures(runs: &[RunReport], out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let mm = |v: &[[f64; 4]], k: usize| v.iter().map(|x| x[k] * 1e3).collect::<Vec<f64>>();

    // Figure 9: height z_a against the true z.
    let panels: Vec<Panel> = runs
        .iter()
        .map(|r| {
            let s = &r.signals;
            Panel {
                title: run_title(r),
                y_label: "z (mm)".into(),
                series: vec![
                    series(
                        "z_a (admittance reference)",
                        &s.time,
                        mm(&s.x_a, 1),
                        BLUE_C,
                        Stroke::Solid,
                        2,
                    ),
                    series(
                        "z (true pose)",
                        &s.time,
                        mm(&s.x_true, 1),
                        RED_C,
                        Stroke::Dashed,
                        2,
                    ),
                ],
                shaded: shading(r),
                markers: markers(r),
                ..Panel::default()
            }
        })
        .collect();
    let p = out.join("fig09_height_z.png");
    figures::draw(
        &p,
        "Fig. 9: platform height, reference z_a and true z",
        &panels,
    )?;
    files.push(p);

    // Figures 10 and 11: min Omega of X_a and X_c with Omega_lim.
    let conv = runs.iter().position(|r| r.label == "conventional");
    for (i, r) in runs.iter().enumerate() {
        let others: Vec<&RunReport> = runs
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, o)| o)
            .collect();
        let (name, title) = if Some(i) == conv || (conv.is_none() && r.avoidance == Some(false)) {
            (
                "fig10_min_omega_conventional.png".to_string(),
                format!("Fig. 10: index min Ω, {}", r.label),
            )
        } else {
            (
                format!("fig11_min_omega_{}.png", r.label),
                format!("Fig. 11: index min Ω, {}", r.label),
            )
        };
        let p = out.join(name);
        figures::draw(&p, &title, &[omega_panel(r, &others)])?;
        files.push(p);
    }

    // Figure 12: the moment about Z_f measured by the F/T sensor.
    let panels: Vec<Panel> = runs
        .iter()
        .filter(|r| r.signals.mz.is_some())
        .map(|r| {
            let s = &r.signals;
            Panel {
                title: run_title(r),
                y_label: "Mz_c (N·m)".into(),
                series: vec![series(
                    "Mz_c (F/T sensor, platform on the limb)",
                    &s.time,
                    s.mz.clone().unwrap(),
                    PURPLE_C,
                    Stroke::Solid,
                    2,
                )],
                shaded: shading(r),
                markers: markers(r),
                ..Panel::default()
            }
        })
        .collect();
    if !panels.is_empty() {
        let p = out.join("fig12_moment_mz.png");
        figures::draw(&p, "Fig. 12: moment about Z_f", &panels)?;
        files.push(p);
    }

    // Figure 13: limb-2 actuator q_a, q_d, q_c.
    let panels: Vec<Panel> = runs
        .iter()
        .map(|r| {
            let s = &r.signals;
            let mut v = vec![
                series(
                    "q2_a (IK of X_a)",
                    &s.time,
                    mm(&s.q_a, 1),
                    BLUE_C,
                    Stroke::Solid,
                    2,
                ),
                series(
                    "q2_d (avoidance output)",
                    &s.time,
                    mm(&s.q_d, 1),
                    ORANGE_C,
                    Stroke::Dashed,
                    2,
                ),
            ];
            if let Some(qc) = &s.q_c {
                v.push(series(
                    "q2_c (encoder)",
                    &s.time,
                    mm(qc, 1),
                    GREEN_C,
                    Stroke::Solid,
                    1,
                ));
            }
            // Zoom on the control phase: after a loss the actuator runs to its end stop.
            let end = r.lost_control_time.map_or(s.time.len(), |tl| {
                s.time.partition_point(|t| *t <= tl + 1.0)
            });
            let end = end.max(2).min(s.q_a.len());
            let qc = s.q_c.as_deref().map_or(&[][..], |q| &q[..end]);
            let (lo, hi) = s.q_a[..end]
                .iter()
                .chain(&s.q_d[..end])
                .chain(qc)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                    (a.min(q[1]), b.max(q[1]))
                });
            let pad = (0.1 * (hi - lo)).max(0.5e-3);
            Panel {
                title: run_title(r),
                y_label: "q2 (mm)".into(),
                series: v,
                shaded: shading(r),
                markers: markers(r),
                y_range: Some(((lo - pad) * 1e3, (hi + pad) * 1e3)),
                ..Panel::default()
            }
        })
        .collect();
    let p = out.join("fig13_limb2_actuator.png");
    figures::draw(&p, "Fig. 13: actuator of limb 2, q_a, q_d and q_c", &panels)?;
    files.push(p);
    Ok(files)
}
