//! report.md: the paper's Table 2 beside this run's figures, the
//! lost-control verdicts with the definition, the periods, the figures.

use std::fmt::Write;

use super::analysis::{RunReport, LOST_CONTROL_DEFINITION};
use super::{paper, Context};

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

pub fn render(runs: &[RunReport], ctx: &Context, figures: &[String]) -> String {
    let mut s = String::new();
    let title = if ctx.title.is_empty() {
        "Knee-rotation report"
    } else {
        &ctx.title
    };
    let _ = writeln!(s, "# {title}\n");
    if !ctx.notes.is_empty() {
        let _ = writeln!(s, "## How this was run\n");
        for n in &ctx.notes {
            let _ = writeln!(s, "- {n}");
        }
        s.push('\n');
    }
    for r in runs {
        let _ = writeln!(s, "- `{}`: {}", r.label, r.source);
    }
    s.push('\n');

    let _ = writeln!(s, "## Table 2: performance during the avoidance periods\n");
    let _ = write!(s, "| | paper Phase I | paper Phase II |");
    let with_periods: Vec<&RunReport> = runs.iter().filter(|r| r.metrics.count > 0).collect();
    for r in &with_periods {
        let _ = write!(
            s,
            " `{}` | `{}` summed (eqs. as printed) |",
            r.label, r.label
        );
    }
    s.push('\n');
    let _ = write!(s, "|---|---|---|");
    for _ in &with_periods {
        s.push_str("---|---|");
    }
    s.push('\n');
    type Row<'a> = (
        &'a str,
        [f64; 2],
        Box<dyn Fn(&RunReport) -> (Option<f64>, f64)>,
        usize,
    );
    let rows: Vec<Row> = vec![
        (
            "MAE (mm)",
            paper::MAE_MM,
            Box::new(|r: &RunReport| {
                (
                    r.metrics.mae_m.map(|v| v * 1e3),
                    r.metrics.mae_m_summed * 1e3,
                )
            }),
            3,
        ),
        (
            "MAPE (%)",
            paper::MAPE_PERCENT,
            Box::new(|r: &RunReport| (r.metrics.mape_percent, r.metrics.mape_percent_summed)),
            3,
        ),
        (
            "AVR (N)",
            paper::AVR_N,
            Box::new(|r: &RunReport| (r.metrics.avr_n, r.metrics.avr_n_summed)),
            2,
        ),
    ];
    for (name, p, f, d) in &rows {
        let _ = write!(s, "| {name} | {:.2} | {:.2} |", p[0], p[1]);
        for r in &with_periods {
            let (m, sum) = f(r);
            let _ = write!(s, " {} | {:.d$} |", opt(m, *d), sum);
        }
        s.push('\n');
    }
    let _ = write!(
        s,
        "| avoidance periods | – | {} (Fig. 11) |",
        paper::AVOIDANCE_PERIODS
    );
    for r in &with_periods {
        let _ = write!(s, " {} | |", r.metrics.count);
    }
    s.push('\n');
    let _ = writeln!(
        s,
        "\nPaper's bounds: MAE < {} mm, MAPE < {} %, AVR < {} N. The headline figures read equations (16)-(18) as the mean over each \
period's samples, then the mean over the periods, averaged over the four actuators, with the deviation q_d − q_a (the change the \
avoidance makes, as the text before (16) and Fig. 13 say); the printed equations sum over the periods, given as *summed*. \
Computed by `controller::metrics`.\n",
        paper::MAE_BOUND_MM,
        paper::MAPE_BOUND_PERCENT,
        paper::AVR_BOUND_N
    );

    let _ = writeln!(
        s,
        "Run keys: `conventional` (`controller.avoidance = false`), `complemented` (the published Algorithm 1 with \
Table A.1's v_d = 10 mm/s), and two options that are not in the paper: `complemented_gate_c` (ext_pin also requires \
min Ω_c > Ω_lim) and `complemented_slow_vd` (the published algorithm with v_d = 4 mm/s, near the actuators' average \
speed in this exercise as section 4.1 says to choose it; every Δι step moves tau4 by Kp4·v_d·t_s, 25.5 N at 10 mm/s, \
which is what drives AVR), and `complemented_anti_chatter` (Table A.1's v_d with the anti-chatter hysteresis: the \
returning branch waits until min Ω_a > Ω_lim + 0.5°, so the avoid/return limit cycle under a sustained push does not \
start). See harness/README.md, *Findings*, and controller/README.md.\n"
    );
    let _ = writeln!(s, "## Loss of control\n\n{LOST_CONTROL_DEFINITION}\n");
    let _ = writeln!(s, "| run | lost control | at (s) | reason | first min Ω_c < Ω_lim (s) | warning time (s) | det J changed sign at (s) | min Ω of the true pose (deg) | min ψ (deg) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    let _ = writeln!(
        s,
        "| paper, Phase I, conventional | yes | {:.2} | the platform fell | {:.2} | {:.2} | – | – | – |",
        paper::LOST_CONTROL_TIME_S,
        paper::FIRST_WARNING_TIME_S,
        paper::WARNING_TIME_S
    );
    for r in runs {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {} | {} | {} | {:.3} | {:.2} |",
            r.label,
            if r.lost_control() { "**yes**" } else { "no" },
            opt(r.lost_control_time, 2),
            r.lost_control_reason.map_or("–", |x| x.as_str()),
            opt(r.first_warning_time_s, 2),
            opt(r.warning_time_s, 2),
            opt(r.crossing_time_s, 2),
            r.min_true_omega_deg,
            r.min_true_psi_deg
        );
    }
    s.push('\n');

    for r in runs.iter().filter(|r| r.metrics.count > 0) {
        let _ = writeln!(s, "### Avoidance periods of `{}`\n", r.label);
        let _ = writeln!(
            s,
            "| # | start (s) | end (s) | duration (s) | MAE (mm) | MAPE (%) | AVR (N) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|");
        for (k, p) in r.metrics.periods.iter().enumerate() {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.2} | {:.3} | {:.3} | {:.2} |",
                k + 1,
                opt(p.start_time_s, 2),
                opt(p.end_time_s, 2),
                p.duration_s,
                p.mae_m * 1e3,
                p.mape_percent,
                p.avr_n
            );
        }
        s.push('\n');
    }

    let _ = writeln!(s, "## Figures\n");
    for f in figures {
        let _ = writeln!(s, "![{f}]({f})\n");
    }
    s
}
