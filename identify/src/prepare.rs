//! From a log to regression samples: fill and flag missing ticks, filter,
//! differentiate, take the pose by forward kinematics and the rigid body's
//! share of the actuator force from the robot model at that pose, and sort
//! each actuator's ticks into sliding samples, stuck ticks and breakaway
//! events. Every tick set aside is counted under one reason.

use robot::{omega_from_jacobian, Joints, Matrix4, Pose, Robot};

use crate::error::{IdentifyError, Result};
use crate::log::{DriveLog, Encoders, Segment};
use crate::signal::{derivatives, filtfilt};

/// Settings of the preparation (defaults: [`Settings::default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Low-pass cutoff for lengths and forces (Hz).
    pub cutoff_hz: f64,
    /// Ticks set aside on each side of a missing, saturated or
    /// mis-posed tick and at the ends of a segment (the filter's reach).
    pub guard: usize,
    /// A command at or above this fraction of the saturation counts as saturated.
    pub saturation_fraction: f64,
    /// Smallest min Omega (deg) at which the model's J^-T is trusted.
    pub min_omega_deg: f64,
    /// Our FK pose against motion capture: beyond these it is the wrong pose (m, rad).
    pub mocap_tolerance: (f64, f64),
    /// An actuator is sliding when |q'| is at least this many encoder counts per tick,
    /// on this tick and the `stick_guard` ticks either side.
    pub slide_counts_per_tick: f64,
    pub stick_guard: usize,
    /// Unchanged encoder ticks before a start that count as stuck.
    pub stuck_ticks: usize,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            cutoff_hz: 5.0,
            guard: 15,
            saturation_fraction: 0.98,
            min_omega_deg: 5.0,
            mocap_tolerance: (0.010, 3f64.to_radians()),
            slide_counts_per_tick: 1.0,
            stick_guard: 15,
            stuck_ticks: 10,
        }
    }
}

/// Encoder step of each actuator (m per count), the fact the plant's encoder model owns.
pub use plant::drive::ENCODER_RESOLUTION;

/// Why a tick was not used (first reason that applies, in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Skip {
    /// No position or command line (or a non-finite one), or within the guard of one.
    Missing,
    /// A command at the saturation, or within the guard of one.
    Saturated,
    /// Within the guard of a segment's start or end.
    SegmentEdge,
    /// Forward kinematics found no pose for the lengths.
    FkFailed,
    /// Our FK pose disagrees with motion capture even when started from it.
    MocapDisagrees,
    /// min Omega below the limit: J^-T (gravity, inertia) is not trustworthy.
    NearSingular,
}

impl Skip {
    pub const ALL: [Skip; 6] = [
        Skip::Missing,
        Skip::Saturated,
        Skip::SegmentEdge,
        Skip::FkFailed,
        Skip::MocapDisagrees,
        Skip::NearSingular,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Skip::Missing => "missing",
            Skip::Saturated => "saturated",
            Skip::SegmentEdge => "segment_edge",
            Skip::FkFailed => "fk_failed",
            Skip::MocapDisagrees => "fk_mocap_disagree",
            Skip::NearSingular => "near_singular",
        }
    }
}

/// One sliding sample of one actuator (filtered signals).
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// Segment and tick in it (the bootstrap's blocks follow them).
    pub seg: u32,
    pub n: u32,
    /// Actuator force from the command (N).
    pub force: f64,
    /// The rigid body's share `J^-T (M X'' + C X' + dV/dX)` (0 for relative encoders).
    pub rigid: f64,
    pub q: f64,
    pub v: f64,
    pub a: f64,
    /// Filtered sign of the velocity (the Coulomb regressor).
    pub s: f64,
}

/// A start from standstill: the force that broke the actuator loose.
#[derive(Debug, Clone, Copy)]
pub struct Start {
    /// Direction of the motion (+1 extends).
    pub dir: f64,
    /// Command force minus the rigid body's share at the last stuck ticks, along `dir` (N).
    pub net: f64,
    /// Length there (relative logs: where the fitted gravity is read).
    pub q: f64,
    /// Raw command force (N).
    pub force: f64,
}

#[derive(Debug, Clone, Default)]
pub struct ActuatorSamples {
    pub rows: Vec<Row>,
    pub starts: Vec<Start>,
    /// Usable ticks with the actuator slower than the sliding threshold.
    pub stuck: usize,
    /// Usable ticks within `stick_guard` of such a tick.
    pub near_stuck: usize,
}

#[derive(Debug, Clone)]
pub struct Prepared {
    pub name: String,
    pub day: String,
    pub relative: bool,
    pub ticks: usize,
    pub usable: usize,
    pub skipped: std::collections::BTreeMap<Skip, usize>,
    /// Ticks where our FK needed the motion capture as start (the previous pose's branch was wrong).
    pub fk_reseeded: usize,
    /// Ticks where the logging side's own FK disagreed with motion capture.
    pub lab_fk_disagrees: usize,
    pub actuators: [ActuatorSamples; 4],
}

impl Prepared {
    pub fn skipped_total(&self) -> usize {
        self.skipped.values().sum()
    }
}

fn interpolate_holes(x: &mut [Option<[f64; 4]>]) -> Option<Vec<[f64; 4]>> {
    let known: Vec<usize> = (0..x.len()).filter(|&k| x[k].is_some()).collect();
    let (&first, &last) = (known.first()?, known.last()?);
    let mut out = vec![[0.0; 4]; x.len()];
    for k in 0..x.len() {
        out[k] = match x[k] {
            Some(v) => v,
            None if k < first => x[first].unwrap_or_default(),
            None if k > last => x[last].unwrap_or_default(),
            None => {
                let i = known.partition_point(|&j| j < k);
                let (a, b) = (known[i - 1], known[i]);
                let (va, vb) = (x[a].unwrap_or_default(), x[b].unwrap_or_default());
                let w = (k - a) as f64 / (b - a) as f64;
                std::array::from_fn(|j| va[j] + w * (vb[j] - va[j]))
            }
        };
    }
    Some(out)
}

fn spread(flags: &mut [bool], guard: usize) {
    let src: Vec<usize> = (0..flags.len()).filter(|&k| flags[k]).collect();
    for k in src {
        let lo = k.saturating_sub(guard);
        let hi = (k + guard + 1).min(flags.len());
        flags[lo..hi].iter_mut().for_each(|f| *f = true);
    }
}

fn pose_close(a: &Pose, b: &[f64; 4], tol: (f64, f64)) -> bool {
    (a[0] - b[0]).abs() <= tol.0
        && (a[1] - b[1]).abs() <= tol.0
        && (a[2] - b[2]).abs() <= tol.1
        && (a[3] - b[3]).abs() <= tol.1
}

/// The rigid body's share of the actuator forces at (q, q', q'') measured,
/// the pose from FK: `J^-T (M X'' + C X' + dV/dX)` with `X' = J^-1 q'`,
/// `X'' = J^-1 (q'' - J' X')`, and min Omega there.
fn rigid_forces(
    model: &robot::DynamicsModel,
    x: &Pose,
    qd: &Joints,
    qdd: &Joints,
) -> Option<(Joints, f64)> {
    let (_, j) = model.q_and_jacobian(x).ok()?;
    let lu = j.lu();
    let xd = lu.solve(qd)?;
    let d = model.dynamics(x, &Pose::from(xd)).ok()?;
    let xdd = lu.solve(&(qdd - d.actuator_bias))?;
    let w = d.mass * xdd + d.coriolis + d.gravity;
    let jt: Matrix4<f64> = j.transpose();
    let tau = jt.lu().solve(&w)?;
    Some((Joints::from(tau), omega_from_jacobian(&j).min))
}

/// Prepare one log.
pub fn prepare(log: &DriveLog, st: &Settings) -> Result<Prepared> {
    let mut p = Prepared {
        name: log.name.clone(),
        day: log.day.clone(),
        relative: matches!(log.encoders, Encoders::Relative),
        ticks: log.tick_count(),
        usable: 0,
        skipped: Skip::ALL.iter().map(|&s| (s, 0)).collect(),
        fk_reseeded: 0,
        lab_fk_disagrees: 0,
        actuators: Default::default(),
    };
    let mut first_fk_error = None;
    let mut fk_ok = 0usize;
    for (si, seg) in log.segments.iter().enumerate() {
        prepare_segment(log, si, seg, st, &mut p, &mut first_fk_error, &mut fk_ok);
    }
    if let (Encoders::Absolute(_), Some((time, source))) = (&log.encoders, first_fk_error) {
        if fk_ok == 0 {
            return Err(IdentifyError::FkFailed {
                path: log.path.clone(),
                time,
                source,
            });
        }
    }
    if p.actuators.iter().all(|a| a.rows.is_empty()) {
        return Err(IdentifyError::NoMotion {
            path: log.path.clone(),
        });
    }
    Ok(p)
}

fn prepare_segment(
    log: &DriveLog,
    si: usize,
    seg: &Segment,
    st: &Settings,
    p: &mut Prepared,
    first_fk_error: &mut Option<(f64, robot::KinematicsError)>,
    fk_ok: &mut usize,
) {
    let n = seg.ticks.len();
    let h = log.drive.t_s;
    let mut skip: Vec<Option<Skip>> = vec![None; n];
    let mut q_raw: Vec<Option<[f64; 4]>> = seg.ticks.iter().map(|t| t.q).collect();
    let mut u_raw: Vec<Option<[f64; 4]>> = seg
        .ticks
        .iter()
        .map(|t| if t.q.is_some() { t.volts } else { None })
        .collect();
    let mut missing: Vec<bool> = (0..n)
        .map(|k| q_raw[k].is_none() || u_raw[k].is_none())
        .collect();
    let (Some(q), Some(u)) = (interpolate_holes(&mut q_raw), interpolate_holes(&mut u_raw)) else {
        *p.skipped.get_mut(&Skip::Missing).expect("all reasons") += n;
        return;
    };
    let sat = log.drive.saturation_v * st.saturation_fraction;
    let mut saturated: Vec<bool> = (0..n)
        .map(|k| !missing[k] && u[k].iter().any(|v| v.abs() >= sat))
        .collect();
    spread(&mut missing, st.guard);
    spread(&mut saturated, st.guard);
    for k in 0..n {
        if missing[k] {
            skip[k] = Some(Skip::Missing);
        } else if saturated[k] {
            skip[k] = Some(Skip::Saturated);
        } else if k < st.guard || k + st.guard >= n {
            skip[k] = Some(Skip::SegmentEdge);
        }
    }
    // Filtered lengths and forces, their derivatives.
    let rate = 1.0 / h;
    let mut qf = [vec![], vec![], vec![], vec![]];
    let mut vf = [vec![], vec![], vec![], vec![]];
    let mut af = [vec![], vec![], vec![], vec![]];
    let mut ff = [vec![], vec![], vec![], vec![]];
    let mut sf = [vec![], vec![], vec![], vec![]];
    let mut vmin = [0.0; 4];
    for i in 0..4 {
        let qi: Vec<f64> = q.iter().map(|v| v[i]).collect();
        // The command of tick k is held until tick k+1, so the central
        // differences at tick k see the mean of the forces held before and
        // after it: pair them with that, not with the command of tick k
        // (half a tick of lag otherwise, which reads as extra inertia).
        let held: Vec<f64> = u
            .iter()
            .map(|v| log.drive.force_per_volt[i] * log.drive.sat(v[i]))
            .collect();
        let fi: Vec<f64> = (0..n)
            .map(|k| {
                if k == 0 {
                    held[0]
                } else {
                    0.5 * (held[k - 1] + held[k])
                }
            })
            .collect();
        qf[i] = filtfilt(&qi, st.cutoff_hz, rate);
        let (v, a) = derivatives(&qf[i], h);
        vmin[i] = st.slide_counts_per_tick * ENCODER_RESOLUTION[i] / h;
        let sign: Vec<f64> = v
            .iter()
            .map(|&x| if x.abs() >= vmin[i] { x.signum() } else { 0.0 })
            .collect();
        sf[i] = filtfilt(&sign, st.cutoff_hz, rate);
        vf[i] = v;
        af[i] = a;
        ff[i] = filtfilt(&fi, st.cutoff_hz, rate);
    }
    // Pose and the rigid body's share.
    let mut rigid = vec![Joints::zeros(); n];
    if let Encoders::Absolute(robot) = &log.encoders {
        let model = robot.dynamics_model();
        let mut prev: Option<Pose> = None;
        for k in 0..n {
            let t = &seg.ticks[k];
            if let (Some(xl), Some(xm)) = (t.x_lab, t.x_mocap) {
                if !pose_close(&Pose::from(xl), &xm, st.mocap_tolerance) {
                    p.lab_fk_disagrees += 1;
                }
            }
            if skip[k].is_some() {
                continue;
            }
            let qk = Joints::from_fn(|i, _| qf[i][k]);
            let guess = prev
                .or(t.x_mocap.map(Pose::from))
                .or(t.x_lab.map(Pose::from))
                .unwrap_or_else(|| neutral_guess(robot));
            let mut sol = robot.fk(&qk, &guess).map(|s| s.x);
            if let (Some(xm), Ok(x)) = (t.x_mocap, &sol) {
                if !pose_close(x, &xm, st.mocap_tolerance) {
                    sol = robot.fk(&qk, &Pose::from(xm)).map(|s| s.x);
                    match &sol {
                        Ok(x2) if pose_close(x2, &xm, st.mocap_tolerance) => p.fk_reseeded += 1,
                        _ => {
                            skip[k] = Some(Skip::MocapDisagrees);
                            prev = None;
                            continue;
                        }
                    }
                }
            }
            let x = match sol {
                Ok(x) => x,
                Err(e) => {
                    first_fk_error.get_or_insert((seg.t0 + k as f64 * h, e));
                    skip[k] = Some(Skip::FkFailed);
                    prev = None;
                    continue;
                }
            };
            *fk_ok += 1;
            prev = Some(x);
            let qd = Joints::from_fn(|i, _| vf[i][k]);
            let qdd = Joints::from_fn(|i, _| af[i][k]);
            match rigid_forces(&model, &x, &qd, &qdd) {
                Some((tau, om)) if om >= st.min_omega_deg && tau.iter().all(|v| v.is_finite()) => {
                    rigid[k] = tau
                }
                _ => skip[k] = Some(Skip::NearSingular),
            }
        }
    }
    for s in skip.iter().flatten() {
        *p.skipped.get_mut(s).expect("all reasons") += 1;
    }
    p.usable += skip.iter().filter(|s| s.is_none()).count();

    for i in 0..4 {
        let a = &mut p.actuators[i];
        let slow: Vec<bool> = (0..n).map(|k| vf[i][k].abs() < vmin[i]).collect();
        let mut near = slow.clone();
        spread(&mut near, st.stick_guard);
        for k in 0..n {
            if skip[k].is_some() {
                continue;
            }
            if slow[k] {
                a.stuck += 1;
            } else if near[k] {
                a.near_stuck += 1;
            } else {
                a.rows.push(Row {
                    seg: si as u32,
                    n: k as u32,
                    force: ff[i][k],
                    rigid: rigid[k][i],
                    q: qf[i][k],
                    v: vf[i][k],
                    a: af[i][k],
                    s: sf[i][k],
                });
            }
        }
        // Starts: the raw encoder still for `stuck_ticks`, then moving on.
        let mut still = 0usize;
        for k in 1..n {
            if missing[k] || missing[k - 1] {
                still = 0;
                continue;
            }
            if q[k][i] == q[k - 1][i] {
                still += 1;
                continue;
            }
            let was_still = still;
            still = 0;
            if was_still < st.stuck_ticks || k < 3 || k + 10 >= n {
                continue;
            }
            let dir = (q[k][i] - q[k - 1][i]).signum();
            let moving_on = (k..k + 10).all(|m| vf[i][m] * dir >= vmin[i]);
            let clean = (k - 2..=k).all(|m| skip[m].is_none());
            if !(moving_on && clean) {
                continue;
            }
            let (mut best, mut at) = (f64::NEG_INFINITY, k);
            for m in k - 2..=k {
                let f = log.drive.force_per_volt[i] * log.drive.sat(u[m][i]);
                let net = dir * (f - rigid[m][i]);
                if net > best {
                    best = net;
                    at = m;
                }
            }
            a.starts.push(Start {
                dir,
                net: best,
                q: q[at][i],
                force: log.drive.force_per_volt[i] * log.drive.sat(u[at][i]),
            });
        }
    }
}

/// A start for FK when neither motion capture nor the logging side's own
/// FK is available: the paper's neutral pose (the platform level at mid
/// height; Newton converges from it for lengths inside the strokes).
fn neutral_guess(_robot: &Robot) -> Pose {
    Pose::NEUTRAL
}
