//! Second layer of the outer loop: the Type II singularity avoidance,
//! Algorithms 1 and 2 of the paper's Appendix A, with `M_av` (A.1) and
//! `M_pa` (A.2, owned by the robot crate as [`robot::M_PA`]).
//!
//! Readings of the pseudo-code (see the README for the full list):
//! - Algorithm 2 line 3 writes `q_ind_ch(i_ch)` on the right-hand side; the
//!   only vector in scope is `q_ind_d`, so the candidate is
//!   `q_ch = q_d; q_ch(i_ch) = q_d(i_ch) + v_d t_s M_ch(:, k)`.
//! - `minq < q_ch < maxq` is strict and on all four actuators, with the
//!   spec's limits (Table A.1 prints rounded values and only three minima).
//! - FK from `X_c` that fails (no convergence, singular J, degenerate) makes
//!   the candidate infeasible, and so does a solution in another assembly
//!   mode (det J of the other sign than at `X_c`). The limit check on `X_ch` is the robot's full
//!   check: spherical joints (Table A.1's alpha_lim) and also the central
//!   universal joint, which the paper's table omits.
//! - The candidate's score is `Omega` of the pair `i_ch` only, as printed.
//! - "row of maximum element": the first maximum wins a tie (MATLAB `max`).
//! - A candidate that fails a check has `VOmega = 0` in the paper, and when
//!   every candidate fails, `max` of all zeros would apply column 1 of `M_av`
//!   (an infeasible move). Here infeasible candidates are never chosen; if
//!   none is feasible Δι is held for this cycle.
//! - `M_re(1:2, k) = M_av(:, c)` is garbled; its intent, read from the text,
//!   is "the columns of `M_av` that reduce `sum |Δι(i_re)|`", in `M_av`
//!   order. The text also asks the returning move to "generate a
//!   non-singular pose", so a returning candidate must also have its pair's
//!   Omega at or above `Omega_lim`; otherwise Δι is held, which stops the
//!   avoid/return chatter at the threshold.
//! - `ext_pin` is gated by `minOmega_a` only, as published; a non-published
//!   option gates it by `minOmega_c` too ([`crate::ExtPinGate`]).

use robot::{Ik, Joints, Matrix4, OmegaReport, Pose, Robot, DET_SINGULAR, M_PA};

use crate::anti_chatter::AntiChatter;
use crate::params::ExtPinGate;

/// `M_av` (A.1) by columns: the eight unit modifications of the two rows of
/// Δι named by the responsible pair.
pub const M_AV: [[i32; 2]; 8] = [
    [1, 1],
    [-1, -1],
    [1, -1],
    [-1, 1],
    [1, 0],
    [-1, 0],
    [0, 1],
    [0, -1],
];

/// Which branch of Algorithm 1 ran this cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Branch {
    /// Avoidance disabled (conventional admittance controller).
    #[default]
    Disabled,
    /// Neither condition held (Δι unchanged).
    Idle,
    /// `minOmega_c < Omega_lim`: a move of the responsible pair.
    Avoiding,
    /// `minOmega_a > Omega_lim` and Δι != 0: a move of Δι toward zero.
    Returning,
    /// `X_c` has no valid kinematics this cycle, so no branch can run.
    NoMeasuredPose,
}

/// Outcome of Algorithm 2 for one candidate column.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Candidate {
    /// Not part of this cycle's candidate set.
    #[default]
    Unused,
    /// `q_ch` outside the actuator limits.
    ActuatorLimit,
    /// Forward kinematics from `X_c` found no pose.
    FkFailed,
    /// `X_ch` violates a spherical (or the universal) joint limit.
    JointLimit,
    /// Feasible, with Omega of the pair at `X_ch` (deg).
    Feasible { omega: f64 },
}

impl Candidate {
    /// `VOmega_ch(k)` of the paper: the pair's Omega if feasible, 0 otherwise.
    pub fn v_omega(&self) -> f64 {
        match self {
            Candidate::Feasible { omega } => *omega,
            _ => 0.0,
        }
    }
}

/// What the avoidance did in one cycle (for outputs, logs and tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AvoidanceReport {
    pub branch: Branch,
    /// The two actuators (1-based) whose Δι rows the branch works on.
    pub pair: Option<[usize; 2]>,
    /// The candidate columns evaluated, `columns[..n_candidates]`.
    pub columns: [[i32; 2]; 8],
    pub candidates: [Candidate; 8],
    pub n_candidates: usize,
    /// Index into `columns` of the applied move, `None` if Δι was held.
    pub chosen: Option<usize>,
}

/// Result of one pass of Algorithm 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AvoidanceStep {
    pub q_d: Joints,
    pub d_iota: [i32; 4],
    pub ext_pin: bool,
    pub report: AvoidanceReport,
}

/// The Newton-Raphson predictor every candidate shares: all start from
/// `X_c`, so `q(X_c)`, `J(X_c)` and its inverse are computed once per cycle.
struct Predictor {
    x_c: Pose,
    q_c_model: Joints,
    j_inv: Matrix4<f64>,
    det_sign: f64,
}

/// Largest first Newton step (pose units, m or rad) taken as a start for
/// `robot.fk`; a longer one (J(X_c) nearly singular) starts from `X_c`.
const MAX_PREDICTED_STEP: f64 = 0.05;

impl Predictor {
    fn new(robot: &Robot, x_c: &Pose, ik_c: &Ik) -> Option<Predictor> {
        let j = robot.jacobian(x_c, ik_c);
        let det = j.determinant();
        if det.is_nan() || det.abs() <= DET_SINGULAR {
            return None;
        }
        let j_inv = j.try_inverse()?;
        j_inv.iter().all(|v| v.is_finite()).then_some(Predictor {
            x_c: *x_c,
            q_c_model: ik_c.q,
            j_inv,
            det_sign: det.signum(),
        })
    }

    /// The first Newton step from `X_c` toward `q`:
    /// `X_c - J(X_c)^-1 (q(X_c) - q)`.
    fn first_step(&self, q: &Joints) -> Pose {
        self.x_c - Pose::from(self.j_inv * (self.q_c_model - q))
    }
}

/// Algorithm 2, `FnFeasibility`: evaluates each column of `columns` as a
/// move of the actuators `pair` (0-based) from `q_d`; `pair_row` is the
/// pair's row of `M_pa` (0-based), whose Omega scores a candidate.
///
/// Forward kinematics starts from `X_c`, as printed. Its first Newton step
/// is the same for every candidate up to the candidate's offset, so it is
/// computed from one `J(X_c)^-1` and `robot.fk` continues from there; if
/// that step is long (more than 5 cm / 0.05 rad) or `robot.fk` fails from
/// it, `robot.fk` runs from `X_c` itself, with its own step halving. A solution on the other side of
/// `det J = 0` from `X_c` (another assembly mode) is infeasible: moving
/// there means crossing the singularity.
#[allow(clippy::too_many_arguments)]
pub fn fn_feasibility(
    robot: &Robot,
    x_c: &Pose,
    ik_c: &Ik,
    q_d: &Joints,
    columns: &[[i32; 2]],
    pair: [usize; 2],
    pair_row: usize,
    step: f64,
    out: &mut [Candidate; 8],
) {
    let lim = &robot.limits;
    let predictor = Predictor::new(robot, x_c, ik_c);
    let x_c_sign = match &predictor {
        Some(p) => p.det_sign,
        None => robot.omega_from_ik(x_c, ik_c).det_j.signum(),
    };
    for (k, col) in columns.iter().enumerate().take(8) {
        let mut q_ch = *q_d;
        q_ch[pair[0]] += step * col[0] as f64;
        q_ch[pair[1]] += step * col[1] as f64;
        let inside = (0..4).all(|i| lim.actuator(i).contains_strictly(q_ch[i]));
        if !inside {
            out[k] = Candidate::ActuatorLimit;
            continue;
        }
        out[k] = match solve_fk(robot, &predictor, x_c, &q_ch) {
            None => Candidate::FkFailed,
            Some((x_ch, ik)) => {
                if robot.check_limits(&x_ch, &ik).is_err() {
                    Candidate::JointLimit
                } else {
                    let rep = robot.omega_from_ik(&x_ch, &ik);
                    let omega = rep.omega[pair_row];
                    if !omega.is_finite() || rep.det_j.signum() != x_c_sign {
                        Candidate::FkFailed
                    } else {
                        Candidate::Feasible { omega }
                    }
                }
            }
        };
    }
}

/// FK of `q` from `X_c` (see [`fn_feasibility`]), with the IK of the result.
fn solve_fk(
    robot: &Robot,
    predictor: &Option<Predictor>,
    x_c: &Pose,
    q: &Joints,
) -> Option<(Pose, Ik)> {
    let predicted = predictor.as_ref().and_then(|p| {
        let x1 = p.first_step(q);
        let short = (x1 - x_c).amax() <= MAX_PREDICTED_STEP;
        short.then(|| robot.fk_with_ik(q, &x1).ok()).flatten()
    });
    let (sol, ik) = match predicted {
        Some(found) => found,
        None => robot.fk_with_ik(q, x_c).ok()?,
    };
    Some((sol.x, ik))
}

/// First index of the largest feasible score (ties: the first, as MATLAB's
/// `max`); `min_omega` excludes feasible candidates scoring below it.
fn best(candidates: &[Candidate], min_omega: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, c) in candidates.iter().enumerate() {
        if let Candidate::Feasible { omega } = *c {
            let better = match best {
                None => true,
                Some((_, b)) => omega > b,
            };
            if omega >= min_omega && better {
                best = Some((k, omega));
            }
        }
    }
    best.map(|(k, _)| k)
}

#[inline]
fn q_desired(q_a: &Joints, d_iota: &[i32; 4], step: f64) -> Joints {
    let mut q = *q_a;
    for i in 0..4 {
        q[i] += step * d_iota[i] as f64;
    }
    q
}

/// The decision inputs of one cycle of Algorithm 1.
#[derive(Clone, Copy, Debug)]
pub struct AvoidanceInput<'a> {
    pub q_a: &'a Joints,
    pub x_c: &'a Pose,
    /// `minOmega_a` (deg); pass 0 when X_a has no valid kinematics, so it
    /// counts as singular.
    pub min_omega_a: f64,
    /// IK and Omega report of X_c, `None` when X_c has no valid kinematics.
    pub measured: Option<(&'a Ik, &'a OmegaReport)>,
    pub d_iota: [i32; 4],
    pub omega_lim_deg: f64,
    /// `v_d · t_s` (m).
    pub step: f64,
    pub gate: ExtPinGate,
    /// The returning branch's extra condition (`AntiChatterMode::Off`: none).
    pub anti_chatter: AntiChatter,
    /// Cycles since the avoiding branch last moved Δι (saturating).
    pub cycles_since_avoiding: u32,
}

/// One cycle of Algorithm 1.
pub fn algorithm1(robot: &Robot, input: &AvoidanceInput<'_>) -> AvoidanceStep {
    let lim = input.omega_lim_deg;
    let mut d_iota = input.d_iota;
    let q_d = q_desired(input.q_a, &d_iota, input.step);
    let mut report = AvoidanceReport {
        branch: Branch::Idle,
        ..AvoidanceReport::default()
    };

    match input.measured {
        None => report.branch = Branch::NoMeasuredPose,
        // A pair index outside 1..6 cannot come from the robot crate; it is
        // treated like a pose without kinematics rather than trusted.
        Some((_, oc)) if !(1..=M_PA.len()).contains(&oc.min_pair) => {
            report.branch = Branch::NoMeasuredPose
        }
        Some((ik_c, oc)) if oc.min < lim => {
            report.branch = Branch::Avoiding;
            let row = oc.min_pair - 1;
            let pair = [M_PA[row][0] - 1, M_PA[row][1] - 1];
            report.pair = Some(M_PA[row]);
            report.columns = M_AV;
            report.n_candidates = M_AV.len();
            fn_feasibility(
                robot,
                input.x_c,
                ik_c,
                &q_d,
                &M_AV,
                pair,
                row,
                input.step,
                &mut report.candidates,
            );
            report.chosen = best(&report.candidates[..report.n_candidates], f64::NEG_INFINITY);
            if let Some(k) = report.chosen {
                d_iota[pair[0]] = d_iota[pair[0]].saturating_add(M_AV[k][0]);
                d_iota[pair[1]] = d_iota[pair[1]].saturating_add(M_AV[k][1]);
            }
        }
        Some((ik_c, _))
            if d_iota != [0; 4]
                && input.anti_chatter.allows_return(
                    input.min_omega_a,
                    input.measured.map_or(f64::NAN, |(_, oc)| oc.min),
                    lim,
                    input.cycles_since_avoiding,
                ) =>
        {
            report.branch = Branch::Returning;
            // The pair with the largest sum |Δι|; the first such row of M_pa
            // on ties (strict >, as printed).
            let sum_abs = |p: &[usize; 2]| d_iota[p[0] - 1].abs() + d_iota[p[1] - 1].abs();
            let mut row = 0;
            let mut max_delta = sum_abs(&M_PA[0]);
            for (k, p) in M_PA.iter().enumerate().skip(1) {
                let s = sum_abs(p);
                if s > max_delta {
                    max_delta = s;
                    row = k;
                }
            }
            let pair = [M_PA[row][0] - 1, M_PA[row][1] - 1];
            report.pair = Some(M_PA[row]);
            for col in M_AV.iter() {
                let s = (d_iota[pair[0]] + col[0]).abs() + (d_iota[pair[1]] + col[1]).abs();
                if s < max_delta {
                    report.columns[report.n_candidates] = *col;
                    report.n_candidates += 1;
                }
            }
            let n = report.n_candidates;
            let columns = report.columns;
            fn_feasibility(
                robot,
                input.x_c,
                ik_c,
                &q_d,
                &columns[..n],
                pair,
                row,
                input.step,
                &mut report.candidates,
            );
            report.chosen = best(&report.candidates[..n], lim);
            if let Some(k) = report.chosen {
                d_iota[pair[0]] += columns[k][0];
                d_iota[pair[1]] += columns[k][1];
            }
        }
        Some(_) => {}
    }

    let q_d = q_desired(input.q_a, &d_iota, input.step);
    let ext_pin = match input.gate {
        ExtPinGate::Published => input.min_omega_a > lim,
        ExtPinGate::OmegaAAndC => {
            input.min_omega_a > lim && input.measured.is_some_and(|(_, oc)| oc.min > lim)
        }
    };
    AvoidanceStep {
        q_d,
        d_iota,
        ext_pin,
        report,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn m_av_is_a1() {
        // Row 1 and row 2 of (A.1).
        let r1: Vec<i32> = M_AV.iter().map(|c| c[0]).collect();
        let r2: Vec<i32> = M_AV.iter().map(|c| c[1]).collect();
        assert_eq!(r1, [1, -1, 1, -1, 1, -1, 0, 0]);
        assert_eq!(r2, [1, -1, -1, 1, 0, 0, 1, -1]);
    }

    #[test]
    fn best_prefers_first_of_ties_and_skips_infeasible() {
        let c = [
            Candidate::ActuatorLimit,
            Candidate::Feasible { omega: 3.0 },
            Candidate::Feasible { omega: 3.0 },
            Candidate::FkFailed,
        ];
        assert_eq!(best(&c, f64::NEG_INFINITY), Some(1));
        assert_eq!(best(&c, 3.5), None);
        assert_eq!(
            best(
                &[Candidate::FkFailed, Candidate::JointLimit],
                f64::NEG_INFINITY
            ),
            None
        );
    }
}
