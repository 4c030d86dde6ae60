//! Out-of-sample checks of an identification: force prediction on held-out
//! days, and closed-loop replay of each log's reference through its own
//! controller law into the plant crate's drive model.

use plant::{Drives, KneeRobot, KneeRobotParams, SensorParams};
use robot::{Joints, Pose, Vector4};

use crate::fit::{regress, FitSettings};
use crate::log::{ControllerLaw, DriveLog, Encoders};
use crate::prepare::{Prepared, ENCODER_RESOLUTION};

/// Force prediction error on held-out days (rms per actuator, N), for the
/// parameters fitted without that day and for the plant's defaults.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Holdout {
    pub identified_rms_n: [Option<f64>; 4],
    pub defaults_rms_n: [Option<f64>; 4],
    /// Days held out in turn, and the samples predicted per actuator.
    pub folds: Vec<String>,
    pub samples: [usize; 4],
}

/// Leave one day out (one experiment when all logs share a day). Only
/// absolute-encoder logs are predicted: a relative log's gravity is only
/// known from its own fit.
pub fn holdout(prepared: &[Prepared], fs: &FitSettings) -> Holdout {
    let mut days: Vec<String> = prepared.iter().map(|p| p.day.clone()).collect();
    days.sort();
    days.dedup();
    let key = |p: &Prepared| {
        if days.len() > 1 {
            p.day.clone()
        } else {
            p.name.clone()
        }
    };
    let mut folds: Vec<String> = prepared.iter().filter(|p| !p.relative).map(key).collect();
    folds.sort();
    folds.dedup();
    let quick = FitSettings {
        bootstrap: 0,
        ..*fs
    };
    let mut se = [0.0; 4];
    let mut se_def = [0.0; 4];
    let mut count = [0usize; 4];
    for fold in &folds {
        let train: Vec<&Prepared> = prepared.iter().filter(|p| key(p) != *fold).collect();
        let test: Vec<&Prepared> = prepared
            .iter()
            .filter(|p| key(p) == *fold && !p.relative)
            .collect();
        for i in 0..4 {
            let Some(reg) = regress(&train, i, &quick) else {
                continue;
            };
            let d = Drives::real_robot([0.0; 4], [1.0; 4]).drive[i];
            for t in &test {
                for r in &t.actuators[i].rows {
                    let e = r.force - (r.rigid + reg.predict_absolute(r));
                    let e_def =
                        r.force - (r.rigid + d.mass * r.a + d.damping * r.v + d.coulomb * r.s);
                    se[i] += e * e;
                    se_def[i] += e_def * e_def;
                    count[i] += 1;
                }
            }
        }
    }
    let rms = |s: [f64; 4]| {
        std::array::from_fn(|i| (count[i] > 0).then(|| (s[i] / count[i] as f64).sqrt()))
    };
    Holdout {
        identified_rms_n: rms(se),
        defaults_rms_n: rms(se_def),
        folds,
        samples: count,
    }
}

/// A time series of logged and simulated lengths (for the overlay figures).
#[derive(Debug, Clone)]
pub struct ReplayTrace {
    pub t: Vec<f64>,
    pub logged: Vec<[f64; 4]>,
    pub simulated: Vec<[f64; 4]>,
}

#[derive(Debug, Clone)]
pub struct Replay {
    /// rms of simulated minus logged length per actuator (mm).
    pub rms_mm: [f64; 4],
    pub ticks: usize,
    /// Where the plant refused to go on (time in the segment, the error).
    pub stopped: Option<(f64, String)>,
    pub trace: ReplayTrace,
}

/// Why a log is not replayed.
pub fn replay_unavailable(log: &DriveLog) -> Option<&'static str> {
    if matches!(log.encoders, Encoders::Relative) {
        return Some("relative encoders: the start pose is unknown");
    }
    if matches!(log.controller, ControllerLaw::AdmittanceFmu) {
        return Some("the admittance-controller FMU's law is not replayed here (replay it with `harness run`)");
    }
    None
}

/// Replay the longest segment of `log` with `drives` in the plant.
pub fn replay(log: &DriveLog, drives: &Drives) -> Result<Replay, String> {
    if let Some(why) = replay_unavailable(log) {
        return Err(why.into());
    }
    let Encoders::Absolute(robot) = &log.encoders else {
        unreachable!("checked above")
    };
    let seg = log
        .segments
        .iter()
        .max_by_key(|s| s.ticks.len())
        .ok_or("no segment")?;
    let k0 = seg
        .ticks
        .iter()
        .position(|t| t.q.is_some() && t.reference.is_some())
        .ok_or("no tick with both lengths and reference")?;
    let t0 = seg.ticks[k0];
    let q0 = Joints::from(t0.q.expect("checked"));
    let guess = t0
        .x_mocap
        .or(t0.x_lab)
        .map(Pose::from)
        .unwrap_or(Pose::NEUTRAL);
    let x0 = robot
        .fk(&q0, &guess)
        .map_err(|e| format!("start pose: {e}"))?
        .x;
    let h = log.drive.t_s;
    let mut dr = *drives;
    dr.q_min = robot.limits.q_min;
    dr.q_max = robot.limits.q_max;
    let rate = dr.stiff_rate();
    let step = if rate > 0.0 {
        (0.9 * plant::motion::RK4_REAL_LIMIT / rate).min(1e-3)
    } else {
        1e-3
    };
    let params = KneeRobotParams {
        robot: (**robot).clone(),
        drives: dr,
        start: x0,
        integration_step: step,
        sensors: SensorParams::perfect(),
    };
    let mut plant = KneeRobot::new(params).map_err(|e| e.to_string())?;
    let fpv = log.drive.force_per_volt;
    let encoder = |q: &Joints| -> Joints {
        Joints::from_fn(|i, _| {
            q0[i] + ((q[i] - q0[i]) / ENCODER_RESOLUTION[i]).round() * ENCODER_RESOLUTION[i]
        })
    };
    let mut reference = Joints::from(t0.reference.expect("checked"));
    let mut q_prev = q0;
    let mut ref_prev = reference;
    let (k1, k2) = match log.controller {
        ControllerLaw::Voltage { k1, k2 } => (k1, k2),
        _ => (0.0, 0.0),
    };
    let mut up1_prev = (reference - q0) * (1.0 - k1) / h;
    let mut pose_guess = x0;
    let mut trace = ReplayTrace {
        t: Vec::new(),
        logged: Vec::new(),
        simulated: Vec::new(),
    };
    let mut se = [0.0; 4];
    let mut stopped = None;
    for (k, tick) in seg.ticks.iter().enumerate().skip(k0) {
        if let Some(r) = tick.reference {
            reference = Joints::from(r);
        }
        let q_true = plant.outputs().q;
        if let Some(ql) = tick.q {
            let t = (k - k0) as f64 * h;
            trace.t.push(t);
            trace.logged.push(ql);
            trace
                .simulated
                .push([q_true[0], q_true[1], q_true[2], q_true[3]]);
            for i in 0..4 {
                se[i] += (q_true[i] - ql[i]).powi(2);
            }
        }
        let q = encoder(&q_true);
        let v = (q - q_prev) / h;
        let volts: Vector4<f64> = match &log.controller {
            ControllerLaw::Voltage { .. } => {
                let up1 = (reference - ref_prev * k1 - q_prev * (1.0 - k1)) / h;
                let u = (up1 - up1_prev * k2 - v * (1.0 - k2)) / h;
                up1_prev = up1;
                u.0
            }
            ControllerLaw::Pdg { kp, kd } => {
                let g = match robot.fk(&q, &pose_guess) {
                    Ok(s) => {
                        pose_guess = s.x;
                        robot
                            .gravity_forces(&s.x)
                            .unwrap_or_else(|_| Joints::zeros())
                    }
                    Err(_) => Joints::zeros(),
                };
                Vector4::from_fn(|i, _| {
                    (kp[i] * (reference[i] - q[i]) - kd[i] * v[i] + g[i]) / fpv[i]
                })
            }
            ControllerLaw::AdmittanceFmu => unreachable!("checked above"),
        };
        ref_prev = reference;
        q_prev = q;
        let tau = Joints::from_fn(|i, _| fpv[i] * log.drive.sat(volts[i]));
        if let Err(e) = plant
            .set_inputs(tau, Vector4::zeros())
            .and_then(|_| plant.do_step(h))
        {
            stopped = Some(((k - k0) as f64 * h, e.to_string()));
            break;
        }
    }
    let n = trace.t.len().max(1);
    Ok(Replay {
        rms_mm: std::array::from_fn(|i| 1e3 * (se[i] / n as f64).sqrt()),
        ticks: trace.t.len(),
        stopped,
        trace,
    })
}
