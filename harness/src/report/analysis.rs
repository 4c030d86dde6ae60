//! What a recorded knee-rotation run shows: whether and when control was
//! lost (issue 7's definition), the warning the index gave, and the paper's
//! metrics (16)-(18) over the avoidance periods (computed by
//! `controller::metrics`, never here).

use controller::{metrics, Metrics, RunView};
use robot::{Pose, Robot};
use serde_json::{json, Value};

use super::table::RunTable;
use super::ReportError;

/// Every column [`analyse`] and [`super::label_of`] read from a run of the
/// knee system besides `time` (the fallbacks for other recordings, such as
/// `robot.x_c` without `robot.x`, are not needed): a run recorded with only
/// these gives the same report as one with every variable (a test checks
/// it), so a run that is only analysed (a sweep's) records just these.
pub const ANALYSED_COLUMNS: [&str; 41] = [
    "controller.cycles",
    "controller.x_a",
    "controller.z_a",
    "controller.theta_a",
    "controller.psi_a",
    "controller.q1_a",
    "controller.q2_a",
    "controller.q3_a",
    "controller.q4_a",
    "controller.q1_d",
    "controller.q2_d",
    "controller.q3_d",
    "controller.q4_d",
    "controller.tau1",
    "controller.tau2",
    "controller.tau3",
    "controller.tau4",
    "controller.dIota1",
    "controller.dIota2",
    "controller.dIota3",
    "controller.dIota4",
    "controller.minOmega_a",
    "controller.minOmega_c",
    "controller.q1_c",
    "controller.q2_c",
    "controller.q3_c",
    "controller.q4_c",
    "controller.Mz_c",
    "controller.ext_pin",
    "controller.t_s",
    "controller.Omega_lim",
    "controller.avoidance",
    "controller.ext_pin_gate_c",
    "controller.anti_chatter",
    "controller.v_d",
    "robot.x",
    "robot.z",
    "robot.theta",
    "robot.psi",
    "robot.detJ",
    "robot.minOmega",
];

/// The thresholds of "lost control": while Δι = 0 the true pose may not
/// depart from `X_a` by more than these (translation as the distance in the
/// x-z plane; each angle on its own).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criteria {
    pub translation_m: f64,
    pub angle_rad: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            translation_m: 0.020,
            angle_rad: 5f64.to_radians(),
        }
    }
}

impl Criteria {
    /// Departure of the true pose from `X_a`: (distance in the x-z plane,
    /// the larger of |θ| and |ψ|).
    pub fn departure(x_true: &[f64; 4], x_a: &[f64; 4]) -> (f64, f64) {
        let e: [f64; 4] = std::array::from_fn(|k| x_true[k] - x_a[k]);
        (e[0].hypot(e[1]), e[2].abs().max(e[3].abs()))
    }

    /// Whether one controller cycle shows control lost, and why: det J of
    /// the true pose against its start value `det0` (0: unknown), then,
    /// while Δι = 0, the departure from `X_a`.
    pub fn loss(
        &self,
        det0: f64,
        det_j: f64,
        d_iota: [i32; 4],
        x_true: &[f64; 4],
        x_a: &[f64; 4],
    ) -> Option<LossReason> {
        if det0 != 0.0 && det_j * det0 < 0.0 {
            return Some(LossReason::DetJSignChange);
        }
        let (tr, ang) = Criteria::departure(x_true, x_a);
        (d_iota == [0; 4] && (tr > self.translation_m || ang > self.angle_rad))
            .then_some(LossReason::DepartedFromXa)
    }
}

/// The definition as it is printed in every report.
pub const LOST_CONTROL_DEFINITION: &str = "Control is lost at the first controller cycle where either (a) det J of the robot's true pose \
has the opposite sign to its value at the start (the platform crossed the Type II singularity), or (b) the avoidance is \
inactive (Δι = 0, so q_d = q_a) and the true pose departs from the admittance reference X_a by more than 20 mm (distance \
in the x-z plane) or by more than 5° in θ or in ψ.";

/// Why control was lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LossReason {
    DetJSignChange,
    DepartedFromXa,
}

impl LossReason {
    pub fn as_str(self) -> &'static str {
        match self {
            LossReason::DetJSignChange => "det J of the true pose changed sign",
            LossReason::DepartedFromXa => {
                "true pose departed from X_a while the avoidance was inactive"
            }
        }
    }
}

/// One run's controller-cycle signals, the ones the report needs.
#[derive(Debug, Clone)]
pub struct Signals {
    pub time: Vec<f64>,
    pub x_a: Vec<[f64; 4]>,
    pub x_true: Vec<[f64; 4]>,
    pub q_a: Vec<[f64; 4]>,
    pub q_d: Vec<[f64; 4]>,
    pub q_c: Option<Vec<[f64; 4]>>,
    pub tau: Vec<[f64; 4]>,
    pub d_iota: Vec<[i32; 4]>,
    pub min_omega_a: Vec<f64>,
    pub min_omega_c: Vec<f64>,
    pub true_min_omega: Vec<f64>,
    pub true_det_j: Vec<f64>,
    pub mz: Option<Vec<f64>>,
    pub ext_pin: Option<Vec<f64>>,
}

/// Everything the report says about one run.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub label: String,
    pub source: String,
    /// Controller cycles analysed.
    pub cycles: usize,
    pub duration_s: f64,
    pub t_s: f64,
    pub omega_lim_deg: f64,
    /// `controller.avoidance` if the run recorded it.
    pub avoidance: Option<bool>,
    pub lost_control_time: Option<f64>,
    pub lost_control_reason: Option<LossReason>,
    pub metrics: Metrics,
    pub min_true_omega_deg: f64,
    pub min_true_omega_time_s: f64,
    /// First cycle with `minOmega_c < Omega_lim`.
    pub first_warning_time_s: Option<f64>,
    /// First time det J of the true pose had the opposite sign to its start
    /// value (the singularity crossed), even after control was lost otherwise.
    pub crossing_time_s: Option<f64>,
    /// `lost_control_time - first_warning_time_s` (None if control was kept or no warning came first).
    pub warning_time_s: Option<f64>,
    pub min_true_psi_deg: f64,
    /// Largest departure of the true pose from X_a before control was lost (m, rad).
    pub max_departure_translation_m: f64,
    pub max_departure_angle_rad: f64,
    /// Time with the admittance gated off (`ext_pin = 0`), s.
    pub gated_time_s: Option<f64>,
    /// Whether det J / min Omega of the true pose came from the recording
    /// (`robot.detJ`, `robot.minOmega`) or were computed from `robot.x..psi`.
    pub true_index_recorded: bool,
    /// Which columns gave the true pose (`robot.x..psi`, or the measured pose in a live log).
    pub true_pose_source: String,
    pub signals: Signals,
}

impl RunReport {
    pub fn lost_control(&self) -> bool {
        self.lost_control_time.is_some()
    }

    /// The report.json object of this run.
    pub fn to_json(&self) -> Value {
        let m = &self.metrics;
        let mm = |v: Option<f64>| v.map(|x| x * 1e3);
        let periods: Vec<Value> = m
            .periods
            .iter()
            .map(|p| {
                json!({
                    "start_s": p.start_time_s, "end_s": p.end_time_s, "duration_s": p.duration_s, "samples": p.samples,
                    "mae_mm": p.mae_m * 1e3, "mape_percent": p.mape_percent, "avr_n": p.avr_n,
                    "mae_mm_per_actuator": p.mae_m_per_actuator.map(|v| v * 1e3),
                    "max_abs_d_iota": self.max_abs_d_iota(p.start, p.samples),
                })
            })
            .collect();
        json!({
            "source": self.source,
            "avoidance": self.avoidance,
            "lost_control": self.lost_control(),
            "lost_control_time": self.lost_control_time,
            "lost_control_reason": self.lost_control_reason.map(LossReason::as_str),
            "avoidance_periods": m.count,
            "avoidance_time_s": m.total_duration_s,
            "mae_mm": mm(m.mae_m),
            "mape_percent": m.mape_percent,
            "avr_n": m.avr_n,
            "mae_mm_summed": m.mae_m_summed * 1e3 + 0.0,
            "mape_percent_summed": m.mape_percent_summed + 0.0,
            "avr_n_summed": m.avr_n_summed + 0.0,
            "min_true_omega_deg": self.min_true_omega_deg,
            "min_true_omega_time_s": self.min_true_omega_time_s,
            "first_warning_time_s": self.first_warning_time_s,
            "singularity_crossed_time_s": self.crossing_time_s,
            "warning_time_s": self.warning_time_s,
            "min_true_psi_deg": self.min_true_psi_deg,
            "max_departure_mm": self.max_departure_translation_m * 1e3,
            "max_departure_deg": self.max_departure_angle_rad.to_degrees(),
            "gated_time_s": self.gated_time_s,
            "omega_lim_deg": self.omega_lim_deg,
            "t_s": self.t_s,
            "cycles": self.cycles,
            "duration_s": self.duration_s,
            "true_index_recorded": self.true_index_recorded,
            "true_pose_columns": self.true_pose_source,
            "periods": periods,
        })
    }

    fn max_abs_d_iota(&self, start: usize, len: usize) -> i32 {
        self.signals.d_iota[start..start + len]
            .iter()
            .flat_map(|d| d.iter().map(|v| v.abs()))
            .max()
            .unwrap_or(0)
    }
}

fn quad(t: &RunTable, src: &str, names: [&str; 4]) -> Result<Vec<[f64; 4]>, ReportError> {
    let cols = [
        t.require(names[0], src)?,
        t.require(names[1], src)?,
        t.require(names[2], src)?,
        t.require(names[3], src)?,
    ];
    Ok((0..t.rows())
        .map(|i| [cols[0][i], cols[1][i], cols[2][i], cols[3][i]])
        .collect())
}

fn quad_opt(t: &RunTable, names: [&str; 4]) -> Option<Vec<[f64; 4]>> {
    names
        .iter()
        .all(|n| t.has(n))
        .then(|| quad(t, "", names).expect("columns checked"))
}

/// The rows that are controller cycles: where `controller.cycles` advanced
/// (rows recorded between cycles repeat held outputs), without the rows
/// before the first cycle. Without that column every row is a cycle.
fn cycle_rows(t: &RunTable) -> Vec<usize> {
    match t.column("controller.cycles") {
        Some(c) => (0..c.len())
            .filter(|&i| c[i] > 0.0 && (i == 0 || c[i] != c[i - 1]))
            .collect(),
        None => (0..t.rows()).collect(),
    }
}

fn last_or(t: &RunTable, name: &str, default: f64) -> f64 {
    t.column(name)
        .and_then(|c| c.last().copied())
        .filter(|v| v.is_finite())
        .unwrap_or(default)
}

/// Analyses one recorded run. `label` names it in the report; `robot` is
/// used only when the run lacks `robot.detJ` / `robot.minOmega`.
pub fn analyse(
    full: &RunTable,
    label: &str,
    source: &str,
    robot: &Robot,
    criteria: &Criteria,
) -> Result<RunReport, ReportError> {
    let rows = cycle_rows(full);
    if rows.len() < 2 {
        return Err(ReportError::TooShort {
            file: source.into(),
            cycles: rows.len(),
        });
    }
    let t = full.select_rows(&rows);
    let n = t.rows();
    let time = t.require("time", source)?.to_vec();
    let x_a = quad(
        &t,
        source,
        [
            "controller.x_a",
            "controller.z_a",
            "controller.theta_a",
            "controller.psi_a",
        ],
    )?;
    // The robot's true pose: recorded in simulation; a live log has only the
    // measured (motion-capture) pose, which then stands for it.
    let pose_sets = [
        ["robot.x", "robot.z", "robot.theta", "robot.psi"],
        ["robot.x_c", "robot.z_c", "robot.theta_c", "robot.psi_c"],
        [
            "controller.x_c",
            "controller.z_c",
            "controller.theta_c",
            "controller.psi_c",
        ],
    ];
    let pose_set = pose_sets
        .iter()
        .find(|names| names.iter().all(|n| t.has(n)))
        .unwrap_or(&pose_sets[0]);
    let x_true = quad(&t, source, *pose_set)?;
    let true_pose_source = format!(
        "{}..{}{}",
        pose_set[0],
        pose_set[3],
        if pose_set[0].ends_with("_c") {
            " (measured pose)"
        } else {
            ""
        }
    );
    let q_a = quad(
        &t,
        source,
        [
            "controller.q1_a",
            "controller.q2_a",
            "controller.q3_a",
            "controller.q4_a",
        ],
    )?;
    let q_d = quad(
        &t,
        source,
        [
            "controller.q1_d",
            "controller.q2_d",
            "controller.q3_d",
            "controller.q4_d",
        ],
    )?;
    let tau = quad(
        &t,
        source,
        [
            "controller.tau1",
            "controller.tau2",
            "controller.tau3",
            "controller.tau4",
        ],
    )?;
    let di = quad(
        &t,
        source,
        [
            "controller.dIota1",
            "controller.dIota2",
            "controller.dIota3",
            "controller.dIota4",
        ],
    )?;
    let d_iota: Vec<[i32; 4]> = di.iter().map(|r| r.map(|v| v.round() as i32)).collect();
    let min_omega_a = t.require("controller.minOmega_a", source)?.to_vec();
    let min_omega_c = t.require("controller.minOmega_c", source)?.to_vec();
    let q_c = quad_opt(
        &t,
        [
            "controller.q1_c",
            "controller.q2_c",
            "controller.q3_c",
            "controller.q4_c",
        ],
    )
    .or_else(|| quad_opt(&t, ["robot.q1_c", "robot.q2_c", "robot.q3_c", "robot.q4_c"]));
    let mz = t
        .column("controller.Mz_c")
        .or_else(|| t.column("robot.Mz_c"))
        .map(<[f64]>::to_vec);
    let ext_pin = t.column("controller.ext_pin").map(<[f64]>::to_vec);

    // The true pose's index: recorded, or from the robot model.
    let recorded = t.has("robot.detJ") && t.has("robot.minOmega");
    let (true_det_j, true_min_omega) = if recorded {
        (
            t.column("robot.detJ").unwrap().to_vec(),
            t.column("robot.minOmega").unwrap().to_vec(),
        )
    } else {
        let mut d = Vec::with_capacity(n);
        let mut o = Vec::with_capacity(n);
        for x in &x_true {
            match robot.omega(&Pose::new(x[0], x[1], x[2], x[3])) {
                Ok(r) => {
                    d.push(r.det_j);
                    o.push(r.min);
                }
                Err(_) => {
                    d.push(f64::NAN);
                    o.push(f64::NAN);
                }
            }
        }
        (d, o)
    };

    let t_s = t
        .column("controller.t_s")
        .and_then(|c| c.first().copied())
        .filter(|v| *v > 0.0)
        .unwrap_or_else(|| median_step(&time));
    let omega_lim_deg = last_or(
        &t,
        "controller.Omega_lim",
        controller::Tunable::default().omega_lim_deg,
    );
    let avoidance = t
        .column("controller.avoidance")
        .and_then(|c| c.first())
        .map(|v| *v != 0.0);

    // Lost control.
    let det0 = true_det_j
        .iter()
        .copied()
        .find(|d| d.is_finite() && *d != 0.0)
        .unwrap_or(0.0);
    let mut lost = None;
    let (mut max_tr, mut max_ang) = (0.0f64, 0.0f64);
    for i in 0..n {
        if let Some(reason) = criteria.loss(det0, true_det_j[i], d_iota[i], &x_true[i], &x_a[i]) {
            lost = Some((time[i], reason));
            break;
        }
        if d_iota[i] == [0; 4] {
            let (tr, ang) = Criteria::departure(&x_true[i], &x_a[i]);
            max_tr = max_tr.max(tr);
            max_ang = max_ang.max(ang);
        }
    }
    let crossing = (det0 != 0.0)
        .then(|| {
            (0..n)
                .find(|&i| true_det_j[i] * det0 < 0.0)
                .map(|i| time[i])
        })
        .flatten();
    let first_warning = (0..n)
        .find(|&i| min_omega_c[i] < omega_lim_deg)
        .map(|i| time[i]);
    let warning_time_s = match (lost, first_warning) {
        (Some((tl, _)), Some(tw)) if tw <= tl => Some(tl - tw),
        _ => None,
    };
    let (mut min_o, mut min_o_t) = (f64::INFINITY, time[0]);
    let mut min_psi = f64::INFINITY;
    for i in 0..n {
        if true_min_omega[i] < min_o {
            min_o = true_min_omega[i];
            min_o_t = time[i];
        }
        min_psi = min_psi.min(x_true[i][3]);
    }
    let view = RunView {
        time: Some(&time),
        q_a: &q_a,
        q_d: &q_d,
        tau: &tau,
        d_iota: &d_iota,
    };
    let metrics = metrics(&view, t_s).map_err(|e| ReportError::Metrics {
        file: source.into(),
        message: e.to_string(),
    })?;
    let gated_time_s = ext_pin
        .as_ref()
        .map(|e| e.iter().filter(|v| **v == 0.0).count() as f64 * t_s);

    Ok(RunReport {
        label: label.into(),
        source: source.into(),
        cycles: n,
        duration_s: time[n - 1] - time[0] + t_s,
        t_s,
        omega_lim_deg,
        avoidance,
        lost_control_time: lost.map(|l| l.0),
        lost_control_reason: lost.map(|l| l.1),
        metrics,
        min_true_omega_deg: min_o,
        min_true_omega_time_s: min_o_t,
        first_warning_time_s: first_warning,
        crossing_time_s: crossing,
        warning_time_s,
        min_true_psi_deg: min_psi.to_degrees(),
        max_departure_translation_m: max_tr,
        max_departure_angle_rad: max_ang,
        gated_time_s,
        true_index_recorded: recorded,
        true_pose_source,
        signals: Signals {
            time,
            x_a,
            x_true,
            q_a,
            q_d,
            q_c,
            tau,
            d_iota,
            min_omega_a,
            min_omega_c,
            true_min_omega,
            true_det_j,
            mz,
            ext_pin,
        },
    })
}

fn median_step(time: &[f64]) -> f64 {
    let mut d: Vec<f64> = time
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        return 0.01;
    }
    d.sort_by(|a, b| a.total_cmp(b));
    d[d.len() / 2]
}
