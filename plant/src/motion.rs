//! The equations of motion in the pose coordinates X:
//!
//! `(M(X) + Jᵀ M_act J) X'' = Jᵀ (tau - f_friction + f_stop) + Q_ext - C(X,X')X' - dV/dX - Jᵀ M_act J' X'`
//!
//! with `q' = J X'`. Integrating in X (not q) keeps the left-hand matrix
//! positive definite through a Type II singularity: `M(X)` alone is, and the
//! drives' term `Jᵀ M_act J` only adds a semidefinite part there.

use robot::{DynamicsModel, Joints, Matrix4, Pose, Robot, Vector4};

use crate::drive::Drives;
use crate::solve4::{lu_solve4, Cholesky4};

/// What drives the robot during one internal step (held constant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Actuator forces, N (positive extends).
    pub tau: Joints,
    /// Generalised forces conjugate to X that the limb applies (N, N, N m, N m).
    pub q_ext: Vector4<f64>,
}

impl Load {
    pub const ZERO: Load = Load {
        tau: Joints::new(0.0, 0.0, 0.0, 0.0),
        q_ext: Vector4::new(0.0, 0.0, 0.0, 0.0),
    };
}

/// The mechanical state plus the two energy integrals that check it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub x: Pose,
    pub xd: Pose,
    /// Energy dissipated by friction and end-stop dampers since the start, J.
    pub dissipated: f64,
    /// Work done by tau and Q_ext since the start, J.
    pub work_in: f64,
}

/// Time derivative of [`State`].
#[derive(Debug, Clone, Copy)]
pub struct Rate {
    pub xd: Pose,
    pub xdd: Pose,
    pub dissipation: f64,
    pub power_in: f64,
}

/// Why the right-hand side has no value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionError {
    Kinematics(robot::KinematicsError),
    MassMatrix,
}

impl From<robot::KinematicsError> for MotionError {
    fn from(e: robot::KinematicsError) -> Self {
        MotionError::Kinematics(e)
    }
}

/// The right-hand side: accelerations and energy rates at `s` under `load`.
pub fn rate(
    model: &DynamicsModel,
    drives: &Drives,
    s: &State,
    load: &Load,
) -> Result<Rate, MotionError> {
    rate_full(model, drives, s, load).map(|(r, _)| r)
}

/// A stage's `Cholesky(M + Jᵀ M_act J)` and `J`, which the stick-slip
/// friction step reuses.
pub struct Point {
    pub chol: Cholesky4,
    pub jacobian: Matrix4<f64>,
    /// J at the step's start (set by the RK4 step; else equal to `jacobian`).
    pub start_jacobian: Matrix4<f64>,
}

/// As [`rate`], also returning the stage's [`Point`].
pub fn rate_full(
    model: &DynamicsModel,
    drives: &Drives,
    s: &State,
    load: &Load,
) -> Result<(Rate, Point), MotionError> {
    let dynamics = model.dynamics(&s.x, &s.xd)?;
    let j = dynamics.jacobian;
    let q = dynamics.q;
    let qd = j * s.xd;

    // The left-hand matrix as a row-major array, lower triangle (all the
    // Cholesky factorisation reads).
    let mut mass = [[0.0; 4]; 4];
    for (k, row) in mass.iter_mut().enumerate() {
        for (l, e) in row.iter_mut().enumerate().take(k + 1) {
            *e = dynamics.mass[(k, l)];
        }
    }
    // Per actuator: the force along q_i (tau - friction + end stop) minus
    // the drive's reflected inertia force on the velocity product,
    // `m_i (J' X')_i`; its `m_i q_i''` part `m_i (J X'')_i` goes to the left.
    let mut actuator_force = Vector4::zeros();
    let mut dissipation = 0.0;
    for i in 0..4 {
        let f = drives.forces(i, q[i], qd[i]);
        dissipation += f.dissipation(qd[i]);
        let m = drives.drive[i].mass;
        actuator_force[i] = load.tau[i] + f.stop - f.friction - m * dynamics.actuator_bias[i];
        if m > 0.0 {
            // + m J_iᵀ J_i (a rank-one term of Jᵀ M_act J).
            let ji = [j[(i, 0)], j[(i, 1)], j[(i, 2)], j[(i, 3)]];
            for (k, row) in mass.iter_mut().enumerate() {
                let mk = m * ji[k];
                for (e, jl) in row.iter_mut().zip(ji).take(k + 1) {
                    *e += mk * jl;
                }
            }
        }
    }
    let rhs = j.tr_mul(&actuator_force) + load.q_ext - dynamics.coriolis - dynamics.gravity;
    let chol = Cholesky4::from_lower(&mass).ok_or(MotionError::MassMatrix)?;
    let xdd = chol.solve(&rhs);
    let power_in = load.tau.dot(&qd) + load.q_ext.dot(&s.xd);
    Ok((
        Rate {
            xd: s.xd,
            xdd: Pose::from(xdd),
            dissipation,
            power_in,
        },
        Point {
            chol,
            jacobian: j,
            start_jacobian: j,
        },
    ))
}

/// The energy terms of a state, J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// Rigid bodies' kinetic energy plus the drives' `½ q'ᵀ M_act q'`.
    pub kinetic: f64,
    /// Gravity potential of all bodies.
    pub potential: f64,
    /// Energy in the end-stop springs.
    pub endstop: f64,
    pub dissipated: f64,
    pub work_in: f64,
}

impl Energy {
    /// `kinetic + potential + endstop + dissipated - work_in`: constant along an exact solution.
    pub fn balance(&self) -> f64 {
        self.kinetic + self.potential + self.endstop + self.dissipated - self.work_in
    }
}

pub fn energy(robot: &Robot, drives: &Drives, s: &State) -> Result<Energy, MotionError> {
    let ik = robot.ik(&s.x)?;
    let j = robot.jacobian(&s.x, &ik);
    let qd = j * s.xd;
    let mut kinetic = robot.kinetic_energy(&s.x, &s.xd)?;
    let mut endstop = 0.0;
    for i in 0..4 {
        kinetic += 0.5 * drives.drive[i].mass * qd[i] * qd[i];
        endstop += drives.forces(i, ik.q[i], qd[i]).stop_energy;
    }
    Ok(Energy {
        kinetic,
        potential: robot.potential_energy(&s.x)?,
        endstop,
        dissipated: s.dissipated,
        work_in: s.work_in,
    })
}

/// One classical fourth-order Runge-Kutta step of length `h`, the load held.
pub fn rk4_step(
    model: &DynamicsModel,
    drives: &Drives,
    s: &State,
    load: &Load,
    h: f64,
) -> Result<State, MotionError> {
    rk4_step_point(model, drives, s, load, h).map(|(s, _)| s)
}

/// As [`rk4_step`], also returning the last stage's point (at `x + h x'_3`,
/// O(h²) from the step's end), which the friction step reuses.
pub fn rk4_step_point(
    model: &DynamicsModel,
    drives: &Drives,
    s: &State,
    load: &Load,
    h: f64,
) -> Result<(State, Point), MotionError> {
    let (k1, p1) = rate_full(model, drives, s, load)?;
    let k2 = rate(model, drives, &advance(s, &k1, 0.5 * h), load)?;
    let k3 = rate(model, drives, &advance(s, &k2, 0.5 * h), load)?;
    let (k4, mut point) = rate_full(model, drives, &advance(s, &k3, h), load)?;
    point.start_jacobian = p1.jacobian;
    let w = h / 6.0;
    Ok((
        State {
            x: s.x + (k1.xd + 2.0 * k2.xd + 2.0 * k3.xd + k4.xd) * w,
            xd: s.xd + (k1.xdd + 2.0 * k2.xdd + 2.0 * k3.xdd + k4.xdd) * w,
            dissipated: s.dissipated
                + (k1.dissipation + 2.0 * k2.dissipation + 2.0 * k3.dissipation + k4.dissipation)
                    * w,
            work_in: s.work_in
                + (k1.power_in + 2.0 * k2.power_in + 2.0 * k3.power_in + k4.power_in) * w,
        },
        point,
    ))
}

fn advance(s: &State, r: &Rate, h: f64) -> State {
    State {
        x: s.x + r.xd * h,
        xd: s.xd + r.xdd * h,
        dissipated: s.dissipated + r.dissipation * h,
        work_in: s.work_in + r.power_in * h,
    }
}

/// Stick-slip Coulomb friction over one internal step of length `h`, applied
/// after the smooth RK4 step (operator splitting, first order in h).
///
/// The friction impulses `p` (N s) on the actuators solve the box-constrained
/// problem `min ½ pᵀ W p - pᵀ v*` with `|p_i| <= h F_c,i`, where
/// `W = J M_tot⁻¹ Jᵀ` is the actuators' inverse mass and `v* = J X'` their
/// velocity before friction. Its optimality conditions are Coulomb's law: an
/// actuator whose impulse is inside the box ends the step at rest (sticks),
/// one at the bound slides on with the full friction force against it. The
/// kinetic energy it removes, `p·(v* + v)/2 >= 0`, goes to `dissipated`, so
/// the energy balance stays exact.
pub fn friction_impulse(
    model: &DynamicsModel,
    drives: &Drives,
    s: &State,
    h: f64,
) -> Result<State, MotionError> {
    if !needs_friction_step(drives) {
        return Ok(*s);
    }
    let (_, point) = rate_full(model, drives, s, &Load::ZERO)?;
    Ok(friction_impulse_at(drives, s, &s.x, &point, h, &[false; 4]).state)
}

/// Whether the stick-slip step has anything to do.
#[inline]
pub fn needs_friction_step(drives: &Drives) -> bool {
    !drives.smooth_coulomb() && drives.drive.iter().any(|d| d.coulomb > 0.0)
}

/// The friction step with a given left-hand matrix and J (the plant
/// passes those of the RK4 step's last stage, saving a dynamics evaluation;
/// they differ from the step end's by O(h²)).
///
/// The impulse is the friction force acting over the whole step, so besides
/// the velocity it moves the pose by `½ h ΔX'`: without that, an actuator
/// held by static friction would creep by the smooth step's `½ h² X''`
/// every step. With it a stuck robot stays put to O(h⁴). The energy the
/// friction takes is the work of the constant friction force `p/h` over
/// the step's actuator displacement, `(p/h)·J̄ (x_end - x_start)` with J̄ the
/// mean of J at the step's start and last stage (trapezoidal in q).
///
/// `held[i]`: actuator i ended the previous step held by static friction;
/// its bound is then the breakaway force (`Drive::static_friction`), else
/// the Coulomb force. `Friction::held` says the same of this step.
pub fn friction_impulse_at(
    drives: &Drives,
    s: &State,
    x_start: &Pose,
    point: &Point,
    h: f64,
    held: &[bool; 4],
) -> Friction {
    let bound = Vector4::from_fn(|i, _| {
        let d = &drives.drive[i];
        h * if held[i] {
            d.static_friction()
        } else {
            d.coulomb
        }
    });
    let j = &point.jacobian;
    let y = point.chol.solve_matrix(&j.transpose()); // M_tot⁻¹ Jᵀ
    let w = j * y;
    let v_star = j * s.xd;
    let (p, stuck, held) = box_qp(&w, &v_star, &bound);
    let dxd = -(y * p);
    let dx = dxd * (0.5 * h);
    let x = s.x + dx;
    let dq = (point.start_jacobian + j) * 0.5 * (x - x_start);
    let dissipated = s.dissipated + p.dot(&dq) / h;
    Friction {
        state: State {
            x,
            xd: s.xd + dxd,
            dissipated,
            work_in: s.work_in,
        },
        all_stuck: stuck,
        held,
    }
}

/// The result of a friction step.
#[derive(Debug, Clone, Copy)]
pub struct Friction {
    pub state: State,
    /// Every actuator with friction ended the step held by static friction.
    pub all_stuck: bool,
    /// Which actuators ended the step held (impulse strictly inside its bound).
    pub held: [bool; 4],
}

#[derive(Clone, Copy, PartialEq)]
enum Bound {
    Free,
    Upper,
    Lower,
    /// No friction on this actuator: impulse 0.
    Zero,
}

/// `min ½ pᵀ W p - pᵀ r` subject to `|p_i| <= b_i`, W symmetric positive
/// semidefinite, by a primal active-set iteration (exact for 4 unknowns;
/// a handful of 4x4 solves). Singular free blocks (W at a Type II
/// singularity) get a tiny diagonal regularisation. Also says whether every
/// impulse with a bound > 0 ended strictly inside it (all stuck), and which did.
fn box_qp(w: &Matrix4<f64>, r: &Vector4<f64>, b: &Vector4<f64>) -> (Vector4<f64>, bool, [bool; 4]) {
    let mut set = [Bound::Free; 4];
    for i in 0..4 {
        if b[i] == 0.0 {
            set[i] = Bound::Zero;
        }
    }
    let eps = 1e-12 * (w.trace().abs() + 1e-300);
    let mut p = Vector4::zeros();
    for _ in 0..32 {
        // Solve the free rows with the bound impulses pinned.
        let mut a = Matrix4::identity();
        let mut rhs = Vector4::zeros();
        for i in 0..4 {
            match set[i] {
                Bound::Free => {
                    for k in 0..4 {
                        a[(i, k)] = w[(i, k)];
                    }
                    a[(i, i)] += eps;
                    rhs[i] = r[i];
                }
                Bound::Upper => rhs[i] = b[i],
                Bound::Lower => rhs[i] = -b[i],
                Bound::Zero => rhs[i] = 0.0,
            }
        }
        p = match lu_solve4(&a, &rhs) {
            Some(p) => p,
            None => return (p.zip_map(b, |v, bi| v.clamp(-bi, bi)), false, [false; 4]),
        };
        // A free impulse beyond its bound: pin the worst one.
        let mut worst = None;
        let mut worst_ratio = 1.0 + 1e-12;
        for i in 0..4 {
            if set[i] == Bound::Free && p[i].abs() > worst_ratio * b[i] {
                worst_ratio = p[i].abs() / b[i];
                worst = Some(i);
            }
        }
        if let Some(i) = worst {
            set[i] = if p[i] > 0.0 {
                Bound::Upper
            } else {
                Bound::Lower
            };
            continue;
        }
        // A pinned impulse whose actuator would reverse: free the worst one.
        let v = r - w * p;
        let tol = 1e-12 * (r.amax() + 1e-300);
        let mut worst = None;
        let mut worst_v = tol;
        for i in 0..4 {
            let wrong = match set[i] {
                Bound::Upper => -v[i],
                Bound::Lower => v[i],
                _ => 0.0,
            };
            if wrong > worst_v {
                worst_v = wrong;
                worst = Some(i);
            }
        }
        match worst {
            Some(i) => set[i] = Bound::Free,
            None => {
                let stuck = (0..4).all(|i| set[i] != Bound::Upper && set[i] != Bound::Lower);
                let held = std::array::from_fn(|i| set[i] == Bound::Free);
                return (p, stuck, held);
            }
        }
    }
    (p.zip_map(b, |v, bi| v.clamp(-bi, bi)), false, [false; 4])
}

/// RK4's stability limit on the negative real axis (|R(z)| = 1 at z ≈ -2.785);
/// the plant keeps `h x stiff rate` below this with a margin.
pub const RK4_REAL_LIMIT: f64 = 2.5;

#[cfg(test)]
mod tests {
    use super::*;

    fn kkt_holds(w: &Matrix4<f64>, r: &Vector4<f64>, b: &Vector4<f64>, p: &Vector4<f64>) {
        let v = r - w * p;
        for i in 0..4 {
            assert!(p[i].abs() <= b[i] * (1.0 + 1e-9), "bound {i}: {p}");
            let tol = 1e-9 * (r.amax() + 1.0);
            if b[i] == 0.0 {
                assert_eq!(p[i], 0.0);
            } else if p[i].abs() < b[i] * (1.0 - 1e-9) {
                assert!(
                    v[i].abs() < tol,
                    "inside the box, actuator {i} must stick: v {v}"
                );
            } else if p[i] > 0.0 {
                assert!(v[i] > -tol, "at +bound actuator {i} slides forward: v {v}");
            } else {
                assert!(v[i] < tol, "at -bound actuator {i} slides back: v {v}");
            }
        }
    }

    #[test]
    fn box_qp_solves_stick_slip_exactly() {
        let a = Matrix4::new(
            2.0, 0.3, -0.2, 0.1, 0.0, 1.5, 0.4, -0.3, 0.0, 0.0, 1.0, 0.2, 0.0, 0.0, 0.0, 0.7,
        );
        let w = a * a.transpose();
        for (r, b) in [
            (
                Vector4::new(0.1, -0.2, 0.05, 0.0),
                Vector4::new(10.0, 10.0, 10.0, 10.0),
            ), // all stick
            (
                Vector4::new(5.0, -3.0, 1.0, 2.0),
                Vector4::new(0.1, 0.2, 0.05, 0.3),
            ), // all slide
            (
                Vector4::new(1.0, -0.5, 0.2, 0.0),
                Vector4::new(0.2, 1.0, 0.0, 0.4),
            ), // mixed, one frictionless
        ] {
            let (p, _, _) = box_qp(&w, &r, &b);
            kkt_holds(&w, &r, &b, &p);
        }
        // Singular W (rank 3, as at a Type II singularity).
        let mut s = a;
        for k in 0..4 {
            s[(3, k)] = s[(2, k)];
        }
        let w = s * s.transpose();
        let r = w * Vector4::new(0.3, -0.1, 0.2, 0.4);
        let b = Vector4::new(1.0, 1.0, 1.0, 1.0);
        let (p, stuck, _) = box_qp(&w, &r, &b);
        assert!(stuck);
        let v = r - w * p;
        assert!(v.amax() < 1e-6, "{v}");
    }
}
