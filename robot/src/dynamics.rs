//! Rigid-body dynamics of the nine bodies in the pose coordinates X:
//! `M(X) X'' + C(X,X')X' + dV/dX = J^T tau + Q_ext`.
//!
//! Method (Kane / projected Newton-Euler): for every body with centre-of-mass
//! Jacobian `Jv` and angular-velocity Jacobian `Jw` (both from one `Dual4`
//! pass of the generic body kinematics), and the velocity-product
//! accelerations `a_b = Jv' X'`, `alpha_b = Jw' X'` (one `Jet2` pass along X'),
//! `M = Σ m Jvᵀ Jv + Jwᵀ I_w Jw` and
//! `C X' = Σ m Jvᵀ a_b + Jwᵀ (I_w alpha_b + w × I_w w)`.
//! Bodies that turn together (cylinder and rod of a limb) share `Jw`, so
//! their inertia tensors are summed first.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

use crate::ad::Jet2;
use crate::bodies::{
    body_state, k_inertia, BodyState, Frames, BODY_COUNT, BODY_ROTATION, ROTATION_COUNT,
};
use crate::kinematics::{invert, KinematicsError, Points};
use crate::{Joints, Pose, Robot, GRAVITY};

/// The terms of the equations of motion at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Mass matrix M(X) (symmetric positive definite).
    pub mass: Matrix4<f64>,
    /// Coriolis and centrifugal forces `C(X,X')X'`.
    pub coriolis: Vector4<f64>,
    /// Generalised gravity `dV/dX`.
    pub gravity: Vector4<f64>,
    /// Potential energy V (J), zero at z = 0 of every centre of mass.
    pub potential: f64,
    /// Actuator lengths `q_ind(X)` (m).
    pub q: Joints,
    /// `J = dq_ind/dX` (equal to [`Robot::jacobian`], from the same AD pass).
    pub jacobian: Matrix4<f64>,
    /// `Jdot X'` (equal to [`Robot::actuator_bias`]).
    pub actuator_bias: Joints,
}

/// Masses and rotation-group inertias in each group's rotation frame.
struct Inertias {
    mass: [f64; BODY_COUNT],
    group: [Matrix3<f64>; ROTATION_COUNT],
}

impl Inertias {
    fn new(robot: &Robot) -> Inertias {
        let m = &robot.mass;
        let bodies = [
            &m.cylinders[0],
            &m.cylinders[1],
            &m.cylinders[2],
            &m.rods[0],
            &m.rods[1],
            &m.rods[2],
            &m.central_cylinder,
            &m.central_rod,
            &m.platform,
        ];
        let mut group = [Matrix3::zeros(); ROTATION_COUNT];
        for (b, body) in bodies.iter().enumerate() {
            let i = body.inertia_tensor();
            group[BODY_ROTATION[b]] += if b == 7 { k_inertia(&i) } else { i };
        }
        Inertias {
            mass: bodies.map(|b| b.mass),
            group,
        }
    }
}

fn check(x: &Pose) -> Result<[f64; 4], KinematicsError> {
    if !x.iter().all(|v| v.is_finite()) {
        return Err(KinematicsError::NonFinite);
    }
    Ok([x[0], x[1], x[2], x[3]])
}

/// Body-frame angular velocity of `R(t)` from `R0ᵀ A` (A = dR/dt or d²R/dt²):
/// the skew part as a vector, `vee((R0ᵀA - AᵀR0)/2)`.
#[inline(always)]
fn body_vee(r0: &[[f64; 3]; 3], a: &[[f64; 3]; 3]) -> [f64; 3] {
    // (R0ᵀ A)[p][q] = Σ_j R0[j][p] A[j][q]
    let m = |p: usize, q: usize| r0[0][p] * a[0][q] + r0[1][p] * a[1][q] + r0[2][p] * a[2][q];
    [
        0.5 * (m(2, 1) - m(1, 2)),
        0.5 * (m(0, 2) - m(2, 0)),
        0.5 * (m(1, 0) - m(0, 1)),
    ]
}

impl Robot {
    /// M(X), C(X,X')X', dV/dX and V at one state (plus `q_ind`, J and
    /// `Jdot X'`). Builds a [`DynamicsModel`] first; callers that evaluate
    /// the dynamics in a loop should hold one ([`Robot::dynamics_model`]).
    pub fn dynamics(&self, x: &Pose, xdot: &Pose) -> Result<Dynamics, KinematicsError> {
        self.dynamics_model().dynamics(x, xdot)
    }

    /// The constants of the closed-form dynamics (base and platform points,
    /// masses, centres of mass, inertias), computed once.
    pub fn dynamics_model(&self) -> DynamicsModel {
        DynamicsModel::new(self)
    }

    /// Kinetic energy `Σ ½ m |v_c|² + ½ wᵀ I_w w` from the body velocities
    /// (not from M, so it checks M).
    pub fn kinetic_energy(&self, x: &Pose, xdot: &Pose) -> Result<f64, KinematicsError> {
        let xa = check(x)?;
        let xd = check(xdot)?;
        let frames = Frames::new(self);
        let inert = Inertias::new(self);
        let mut sj = BodyState::zeroed();
        body_state(
            &frames,
            [0, 1, 2, 3].map(|k| Jet2::line(xa[k], xd[k])),
            &mut sj,
        )?;
        let mut t = 0.0;
        for b in 0..BODY_COUNT {
            let v = Vector3::from_fn(|i, _| sj.com[b][i].c[1]);
            t += 0.5 * inert.mass[b] * v.norm_squared();
        }
        for g in 0..ROTATION_COUNT {
            let r0 = sj.rot[g].map(|row| row.map(|e| e.c[0]));
            let r1 = sj.rot[g].map(|row| row.map(|e| e.c[1]));
            let wb = Vector3::from(body_vee(&r0, &r1));
            t += 0.5 * wb.dot(&(inert.group[g] * wb));
        }
        Ok(t)
    }

    /// `Jdot X'`: the actuator accelerations the platform velocity alone
    /// produces, `q'' = J X'' + Jdot X'` (for reflecting actuator masses).
    pub fn actuator_bias(&self, x: &Pose, xdot: &Pose) -> Result<Joints, KinematicsError> {
        let xa = check(x)?;
        let xd = check(xdot)?;
        let frames = Frames::new(self);
        let mut sj = BodyState::zeroed();
        body_state(
            &frames,
            [0, 1, 2, 3].map(|k| Jet2::line(xa[k], xd[k])),
            &mut sj,
        )?;
        Ok(Joints::from_fn(|i, _| 2.0 * sj.q[i].c[2]))
    }
}

// ---------------------------------------------------------------------------
// The closed-form dynamics (the hot path).
//
// The AD formulation above differentiates every body's position and rotation
// matrix through the IK (square roots, divisions, two passes of 5- and
// 3-component numbers). The same quantities have short closed forms, because
// every UPS limb depends on X only through its vector `d_l = O_m + R M_l - F_l`
// and its frame is built from `z_l2 = d_l / q_l`:
//
// - with `(u, v, z)` the limb frame's columns, the limb moves with the three
//   rates `xi = (a, b, p) = (v·ż, u·ż, q')`: `ż = a v + b u`, and the
//   universal joint fixes the spin, so the body-frame angular velocity is
//   `w_b = (-a, b, -t a)`, `t = z_y / |(z_x, z_z)|` (from `ω·z = u̇·v`);
// - `xi = B ḋ` with B's rows `v/q, u/q, z`, and `ḋ`, `d̈` (velocity product)
//   are those of a point fixed to the platform;
// - the cylinder turns about the fixed point F_l and the rod with it while
//   sliding out by q, so both fold into the limb's inertia about F_l
//   (parallel axes) plus the rod's sliding terms: the limb's kinetic energy
//   is `½ xiᵀ G xi` with a 3x3 `G`, its velocity-product forces a 3-vector
//   `f`; they reach X as `J_dᵀ (Bᵀ G B) J_d` and `J_dᵀ Bᵀ f`, instead of
//   two 3x4 centre-of-mass Jacobians and a 3x4 angular one per limb.
//
// The central limb turns about Y_f by `phi = atan2(x_m - d_s, z_m)` and moves
// with `xi = (phi', q42')`; the platform's body-frame angular velocity is
// `theta' (sin psi, cos psi, 0) + psi' e_z`. All velocity-product
// accelerations are the derivatives of these rates with X'' = 0. The unit
// tests below check every output against the AD formulation to rounding.
// ---------------------------------------------------------------------------

type V3 = [f64; 3];

#[inline(always)]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn mat_vec(m: &[V3; 3], v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

/// `I alpha + w × I w`: Euler's equations in body axes.
#[inline(always)]
fn euler_torque(i: &[V3; 3], w: V3, alpha: V3) -> V3 {
    let iw = mat_vec(i, w);
    let ia = mat_vec(i, alpha);
    let c = cross(w, iw);
    [ia[0] + c[0], ia[1] + c[1], ia[2] + c[2]]
}

/// `e_y × c`.
#[inline(always)]
fn ey_cross(c: V3) -> V3 {
    [c[2], 0.0, -c[0]]
}

/// One UPS limb: cylinder and rod, both in the limb frame (origin F_l).
#[derive(Clone, Copy, Debug, PartialEq)]
struct UpsLimb {
    base: V3,
    /// Platform point M_l (mobile frame, z = 0).
    plat: [f64; 2],
    m_cyl: f64,
    c_cyl: V3,
    m_rod: f64,
    /// Rod centre of mass at zero length (it moves out by `q_l e_z`).
    c_rod: V3,
    /// Cylinder + rod inertias about their centres of mass plus the
    /// cylinder's parallel-axis term: the part of the limb's inertia about
    /// the fixed point F_l that does not depend on `q_l` (limb axes).
    inertia_fixed: [V3; 3],
}

/// The central RPU limb: cylinder (origin D0) and rod (origin O_m), both
/// turning with `Ry(-q41)` (the rod's constant K already applied).
#[derive(Clone, Copy, Debug, PartialEq)]
struct CentralLimb {
    d_s: f64,
    m_cyl: f64,
    c_cyl: V3,
    m_rod: f64,
    c_rod: V3,
    /// `I_yy` of cylinder + rod: the only inertia a rotation about Y_f sees.
    i_yy: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct PlatformBody {
    mass: f64,
    com: V3,
    inertia: [V3; 3],
}

/// The constants of the closed-form dynamics of one robot, computed once
/// ([`Robot::dynamics_model`]); [`DynamicsModel::dynamics`] is the same as
/// [`Robot::dynamics`] without the set-up (the base and platform points'
/// trigonometry, the inertia tensors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsModel {
    limbs: [UpsLimb; 3],
    central: CentralLimb,
    platform: PlatformBody,
    /// The kinematics' own base and platform points, for
    /// [`DynamicsModel::q_and_jacobian`].
    points: Points,
}

/// `m (|c|² 1 - c cᵀ)`: a point mass's inertia about the origin.
#[inline(always)]
fn parallel_axis(m: f64, c: V3) -> Matrix3<f64> {
    let c = Vector3::from(c);
    (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m
}

fn rows(m: &Matrix3<f64>) -> [V3; 3] {
    [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]])
}

/// Add `Jᵀ G J` (J with `N` rows of 4, G symmetric N x N) to the upper triangle of `m`.
#[inline(always)]
fn add_quadratic<const N: usize>(m: &mut [[f64; 4]; 4], j: &[[f64; 4]; N], g: &[[f64; N]; N]) {
    for l in 0..4 {
        let mut gj = [0.0; N];
        for (r, gr) in gj.iter_mut().zip(g) {
            for s in 0..N {
                *r += gr[s] * j[s][l];
            }
        }
        for k in 0..=l {
            let mut acc = 0.0;
            for s in 0..N {
                acc += j[s][k] * gj[s];
            }
            m[k][l] += acc;
        }
    }
}

/// Add `Jᵀ f` to `h`.
#[inline(always)]
fn add_transposed<const N: usize>(h: &mut [f64; 4], j: &[[f64; 4]; N], f: &[f64; N]) {
    for (k, hk) in h.iter_mut().enumerate() {
        for s in 0..N {
            *hk += j[s][k] * f[s];
        }
    }
}

/// A point fixed to the platform at world offset `r` from O_m: its
/// Jacobian columns for theta and psi (those for x_m, z_m are e_x, e_z), its
/// velocity and velocity-product acceleration.
struct PlatformPoint {
    j_theta: V3,
    j_psi: V3,
    vel: V3,
    acc: V3,
}

/// The platform's motion at one state.
struct PlatformMotion {
    rot: [V3; 3],
    /// `Z_m`, the psi axis.
    z_m: V3,
    /// Angular velocity and its velocity-product derivative, fixed frame.
    w: V3,
    wdot: V3,
    v_o: V3,
}

impl PlatformMotion {
    #[inline(always)]
    fn point(&self, r: V3) -> PlatformPoint {
        let wr = cross(self.w, r);
        let www = cross(self.w, wr);
        let ar = cross(self.wdot, r);
        PlatformPoint {
            j_theta: ey_cross(r),
            j_psi: cross(self.z_m, r),
            vel: [self.v_o[0] + wr[0], wr[1], self.v_o[2] + wr[2]],
            acc: [ar[0] + www[0], ar[1] + www[1], ar[2] + www[2]],
        }
    }
}

/// Add `J_dᵀ N J_d` (N symmetric 3x3), `J_dᵀ f` and `J_dᵀ g` for the
/// Jacobian `J_d = [e_x, e_z, j_theta, j_psi]` of a platform point.
#[inline(always)]
fn add_point_terms(s: &mut Sums, n: &[V3; 3], f: V3, g: V3, pt: &PlatformPoint) {
    let (jt, jp) = (pt.j_theta, pt.j_psi);
    let (nt, np) = (mat_vec(n, jt), mat_vec(n, jp));
    let m = &mut s.m;
    m[0][0] += n[0][0];
    m[0][1] += n[0][2];
    m[1][1] += n[2][2];
    m[0][2] += nt[0];
    m[0][3] += np[0];
    m[1][2] += nt[2];
    m[1][3] += np[2];
    m[2][2] += dot(jt, nt);
    m[2][3] += dot(jt, np);
    m[3][3] += dot(jp, np);
    for (acc, v) in [(&mut s.h, f), (&mut s.grav, g)] {
        acc[0] += v[0];
        acc[1] += v[2];
        acc[2] += dot(jt, v);
        acc[3] += dot(jp, v);
    }
}

/// Accumulators of the equations of motion (upper triangle of M).
struct Sums {
    m: [[f64; 4]; 4],
    h: [f64; 4],
    grav: [f64; 4],
    potential: f64,
}

impl DynamicsModel {
    pub fn new(robot: &Robot) -> DynamicsModel {
        let g = &robot.geometry;
        let base = g.base_points();
        let plat = g.platform_points();
        let m = &robot.mass;
        let limbs = [0, 1, 2].map(|l| UpsLimb {
            base: base[l].into(),
            plat: [plat[l].x, plat[l].y],
            m_cyl: m.cylinders[l].mass,
            c_cyl: m.cylinders[l].com,
            m_rod: m.rods[l].mass,
            c_rod: m.rods[l].com,
            inertia_fixed: {
                let cyl = &m.cylinders[l];
                rows(
                    &(cyl.inertia_tensor()
                        + m.rods[l].inertia_tensor()
                        + parallel_axis(cyl.mass, cyl.com)),
                )
            },
        });
        let rod_k = k_inertia(&m.central_rod.inertia_tensor());
        let central = CentralLimb {
            d_s: g.d_s,
            m_cyl: m.central_cylinder.mass,
            c_cyl: m.central_cylinder.com,
            m_rod: m.central_rod.mass,
            c_rod: {
                let c = m.central_rod.com;
                [-c[0], -c[2], -c[1]] // K c
            },
            i_yy: m.central_cylinder.inertia_tensor()[(1, 1)] + rod_k[(1, 1)],
        };
        let platform = PlatformBody {
            mass: m.platform.mass,
            com: m.platform.com,
            inertia: rows(&m.platform.inertia_tensor()),
        };
        DynamicsModel {
            limbs,
            central,
            platform,
            points: Points::new(robot),
        }
    }

    /// [`Robot::q_and_jacobian`] (the same bits) without recomputing the
    /// base and platform points: for a plant's outputs at every step.
    pub fn q_and_jacobian(&self, x: &Pose) -> Result<(Joints, Matrix4<f64>), KinematicsError> {
        let core = self.points.core(x)?;
        Ok((core.q, core.jacobian(x)))
    }

    /// Gravity compensation `tau_g = J⁻ᵀ dV/dX` (N, positive extends the
    /// actuator): the actuator forces that hold the robot still at `x`, with
    /// `dV/dX` and J from the closed form (the plant's equations of motion
    /// use the same terms). `Singular` where `|det J|` is below
    /// [`crate::DET_SINGULAR`]. [`Robot::gravity_forces_ad`] is its oracle.
    pub fn gravity_forces(&self, x: &Pose) -> Result<Joints, KinematicsError> {
        let d = self.dynamics(x, &Pose::zeros())?;
        let jinv = invert(&d.jacobian).ok_or(KinematicsError::Singular)?;
        Ok(Joints(jinv.transpose() * d.gravity))
    }

    /// M(X), C(X,X')X', dV/dX, V, `q_ind`, J and `Jdot X'` at one state
    /// (the same values as the AD formulation, to rounding).
    pub fn dynamics(&self, x: &Pose, xdot: &Pose) -> Result<Dynamics, KinematicsError> {
        let [x_m, z_m, theta, psi] = check(x)?;
        let [vx, vz, thd, psd] = check(xdot)?;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let pm = PlatformMotion {
            rot: [
                [ct * cp, -(ct * sp), st],
                [sp, cp, 0.0],
                [-(st * cp), st * sp, ct],
            ],
            z_m: [st, 0.0, ct],
            w: [psd * st, thd, psd * ct],
            wdot: [psd * thd * ct, 0.0, -(psd * thd * st)],
            v_o: [vx, 0.0, vz],
        };
        let mut sums = Sums {
            m: [[0.0; 4]; 4],
            h: [0.0; 4],
            grav: [0.0; 4],
            potential: 0.0,
        };
        let mut q = [0.0; 4];
        let mut jac = [[0.0; 4]; 4];
        let mut bias = [0.0; 4];
        for (l, limb) in self.limbs.iter().enumerate() {
            let (ql, row, qdd) = limb.add_to(&pm, [x_m, z_m], &mut sums)?;
            q[l] = ql;
            jac[l] = row;
            bias[l] = qdd;
        }
        let (q4, row4, qdd4) = self.central.add_to([x_m, z_m], [vx, vz], &mut sums)?;
        q[3] = q4;
        jac[3] = row4;
        bias[3] = qdd4;
        self.platform
            .add_to(&pm, [z_m, sp, cp], [thd, psd], &mut sums);

        let m = &sums.m;
        // Finite inputs can still overflow (absurd velocities): never hand out
        // inf/NaN. `v * 0` is 0 for every finite v and NaN otherwise.
        let mut probe = 0.0;
        for v in m.iter().flatten().chain(&sums.h) {
            probe += v * 0.0;
        }
        if probe != 0.0 {
            return Err(KinematicsError::NonFinite);
        }
        let mass = Matrix4::from_fn(|k, l| if k <= l { m[k][l] } else { m[l][k] });
        Ok(Dynamics {
            mass,
            coriolis: Vector4::from(sums.h),
            gravity: Vector4::from(sums.grav),
            potential: sums.potential,
            q: Joints::from(q),
            jacobian: Matrix4::from_fn(|i, k| jac[i][k]),
            actuator_bias: Joints::from(bias),
        })
    }
}

impl UpsLimb {
    /// Adds the limb's terms; returns `q_l`, row l of J and `(Jdot X')_l`.
    #[inline(always)]
    fn add_to(
        &self,
        pm: &PlatformMotion,
        [x_m, z_m]: [f64; 2],
        s: &mut Sums,
    ) -> Result<(f64, [f64; 4], f64), KinematicsError> {
        let [mx, my] = self.plat;
        let r = [
            pm.rot[0][0] * mx + pm.rot[0][1] * my,
            pm.rot[1][0] * mx + pm.rot[1][1] * my,
            pm.rot[2][0] * mx + pm.rot[2][1] * my,
        ];
        let d = [
            x_m + r[0] - self.base[0],
            r[1] - self.base[1],
            z_m + r[2] - self.base[2],
        ];
        let q = dot(d, d).sqrt();
        let h = (d[0] * d[0] + d[2] * d[2]).sqrt();
        if !(h > 1e-9 && q.is_finite()) {
            return Err(KinematicsError::Degenerate);
        }
        // The limb frame from z_l2 (as in bodies.rs); two divisions, since
        // s2 = h / q makes t = z_y / s2 = d_y / h.
        let iq = 1.0 / q;
        let ih = 1.0 / h;
        let z = [d[0] * iq, d[1] * iq, d[2] * iq];
        let (c1, s1) = (d[0] * ih, d[2] * ih);
        let (c2, s2) = (-z[1], h * iq);
        let u = [c1 * c2, s2, s1 * c2];
        let v = [-s1, 0.0, c1];
        let t = d[1] * ih;
        let inv_s2 = q * ih;

        let pt = pm.point(r);
        // xi = (a, b, p) = B ḋ, B's rows v/q, u/q, z.
        let bm = [v.map(|e| e * iq), u.map(|e| e * iq), z];
        let a = dot(v, pt.vel) * iq;
        let b = dot(u, pt.vel) * iq;
        let p = dot(z, pt.vel);
        // Velocity-product rates: q'', a', b', t' (see the section comment).
        let qdd = dot(z, pt.acc) + q * (a * a + b * b);
        let ad = (dot(v, pt.acc) - 2.0 * p * a) * iq + t * a * b;
        let bd = (dot(u, pt.acc) - 2.0 * p * b) * iq - t * a * a;
        let td = b * inv_s2 * inv_s2;
        let w = [-a, b, -(t * a)];
        let alpha = [-ad, bd, -(td * a) - t * ad];

        // The cylinder turns about the fixed point F_l and the rod with it,
        // sliding out along z by q: both fold into the limb's inertia about
        // F_l (parallel axes; the rod's term depends on q) plus the rod's
        // sliding terms. With v_rod = w × c' + p e_z (c' = c_rod + q e_z), the
        // kinetic energy is ½ wᵀ I w + p w·kappa + ½ m_rod p²,
        // kappa = m_rod c' × e_z (independent of q).
        let mr = self.m_rod;
        let cr = [self.c_rod[0], self.c_rod[1], self.c_rod[2] + q];
        let i = {
            let (c, n) = (cr, mr * dot(cr, cr));
            let f = &self.inertia_fixed;
            let e = |r: usize, k: usize| f[r][k] - mr * c[r] * c[k];
            [
                [e(0, 0) + n, e(0, 1), e(0, 2)],
                [e(1, 0), e(1, 1) + n, e(1, 2)],
                [e(2, 0), e(2, 1), e(2, 2) + n],
            ]
        };
        let kappa = [mr * cr[1], -(mr * cr[0]), 0.0];
        // xi-space inertia: w = a f_a + b e_y, f_a = (-1, 0, -t).
        let g_aa = i[0][0] + t * (i[0][2] + i[2][0]) + t * t * i[2][2];
        let g_ab = -(i[0][1] + t * i[2][1]);
        let (g_ap, g_bp) = (-kappa[0], kappa[1]);
        let gm = [[g_aa, g_ab, g_ap], [g_ab, i[1][1], g_bp], [g_ap, g_bp, mr]];
        // Velocity-product forces: the rotation's Euler torque about F_l,
        // the rod's Coriolis term 2 p c' × (w × e_z) and q'' kappa, and along
        // the rod m_rod (alpha × c' + w × (w × c'))_z + m_rod q''.
        let tau = {
            let e = euler_torque(&i, w, alpha);
            let wez = [w[1], -w[0], 0.0];
            let cor = cross(cr, wez);
            let k = 2.0 * mr * p;
            [
                e[0] + k * cor[0] + qdd * kappa[0],
                e[1] + k * cor[1] + qdd * kappa[1],
                e[2] + k * cor[2],
            ]
        };
        let along =
            (alpha[0] * cr[1] - alpha[1] * cr[0]) + (w[2] * dot(w, cr) - cr[2] * dot(w, w)) + qdd;
        let f = [-tau[0] - t * tau[2], tau[1], mr * along];
        // Gravity: V = g ((m_cyl + m_rod) F_z + beta·zeta), beta the first
        // moment about F_l and zeta = Z_f in limb axes; zeta' = zeta × w and
        // beta' = m_rod p e_z give the gradient.
        let zeta = [u[2], v[2], z[2]];
        let mc = self.m_cyl;
        let beta = [
            mc * self.c_cyl[0] + mr * cr[0],
            mc * self.c_cyl[1] + mr * cr[1],
            mc * self.c_cyl[2] + mr * cr[2],
        ];
        let bz = cross(beta, zeta);
        let gr = [
            GRAVITY * (-bz[0] - t * bz[2]),
            GRAVITY * bz[1],
            GRAVITY * mr * zeta[2],
        ];
        s.potential += GRAVITY * ((mc + mr) * self.base[2] + dot(beta, zeta));
        // Back from xi to d (xi = B ḋ): N = Bᵀ G B, forces Bᵀ f. J_d's
        // columns e_x, e_z are trivial, so this is cheaper than J_xi = B J_d.
        let mut gb = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                gb[r][c] = gm[r][0] * bm[0][c] + gm[r][1] * bm[1][c] + gm[r][2] * bm[2][c];
            }
        }
        let mut n = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in r..3 {
                n[r][c] = bm[0][r] * gb[0][c] + bm[1][r] * gb[1][c] + bm[2][r] * gb[2][c];
                n[c][r] = n[r][c];
            }
        }
        let mut fd = [0.0; 3];
        let mut gd = [0.0; 3];
        for c in 0..3 {
            fd[c] = f[0] * bm[0][c] + f[1] * bm[1][c] + f[2] * bm[2][c];
            gd[c] = gr[0] * bm[0][c] + gr[1] * bm[1][c] + gr[2] * bm[2][c];
        }
        add_point_terms(s, &n, fd, gd, &pt);
        Ok((q, [z[0], z[2], dot(z, pt.j_theta), dot(z, pt.j_psi)], qdd))
    }
}

impl CentralLimb {
    /// Adds the central limb's terms; returns `q42`, row 4 of J and `(Jdot X')_4`.
    #[inline(always)]
    fn add_to(
        &self,
        [x_m, z_m]: [f64; 2],
        [vx, vz]: [f64; 2],
        s: &mut Sums,
    ) -> Result<(f64, [f64; 4], f64), KinematicsError> {
        let dx = x_m - self.d_s;
        let q = (dx * dx + z_m * z_m).sqrt();
        if !(q > 1e-9 && q.is_finite()) {
            return Err(KinematicsError::Degenerate);
        }
        let iq = 1.0 / q;
        let (nx, nz) = (dx * iq, z_m * iq);
        // xi = (phi', q42'), phi = atan2(x_m - d_s, z_m) about Y_f.
        let jxi = [[nz * iq, -(nx * iq), 0.0, 0.0], [nx, nz, 0.0, 0.0]];
        let phid = (nz * vx - nx * vz) * iq;
        let qd = nx * vx + nz * vz;
        let phidd = -2.0 * phid * qd * iq;
        let qdd = (vx * vx + vz * vz - qd * qd) * iq;
        // In the limb frame: the rod's origin O_m moves with (q phi', 0, q').
        let e_c = ey_cross(self.c_cyl);
        let e_r = {
            let e = ey_cross(self.c_rod);
            [e[0] + q, e[1], e[2]]
        };
        let pp = phid * phid;
        let acc = |c: V3| {
            let e = ey_cross(c);
            [phidd * e[0] - pp * c[0], 0.0, phidd * e[2] - pp * c[2]]
        };
        let (acc_c, acc_r) = (acc(self.c_cyl), acc(self.c_rod));
        let (mc, mr) = (self.m_cyl, self.m_rod);
        let g00 = mc * dot(e_c, e_c) + mr * dot(e_r, e_r) + self.i_yy;
        let gm = [[g00, mr * e_r[2]], [mr * e_r[2], mr]];
        add_quadratic(&mut s.m, &jxi, &gm);
        let f = [
            mc * dot(e_c, acc_c) + mr * dot(e_r, acc_r) + self.i_yy * phidd,
            mr * acc_r[2],
        ];
        add_transposed(&mut s.h, &jxi, &f);
        let zeta = [-nx, 0.0, nz];
        let gr = [
            GRAVITY * (mc * dot(e_c, zeta) + mr * dot(e_r, zeta)),
            GRAVITY * mr * nz,
        ];
        add_transposed(&mut s.grav, &jxi, &gr);
        s.potential += GRAVITY * (mc * dot(zeta, self.c_cyl) + mr * (z_m + dot(zeta, self.c_rod)));
        Ok((q, jxi[1], qdd))
    }
}

impl PlatformBody {
    #[inline(always)]
    fn add_to(
        &self,
        pm: &PlatformMotion,
        [z_m, sp, cp]: [f64; 3],
        [thd, psd]: [f64; 2],
        s: &mut Sums,
    ) {
        let r = mat_vec(&pm.rot, self.com);
        let pt = pm.point(r);
        let m = self.mass;
        // Translation, fixed frame: columns e_x, e_z, j_theta, j_psi.
        let (jt, jp) = (pt.j_theta, pt.j_psi);
        let mm = &mut s.m;
        mm[0][0] += m;
        mm[1][1] += m;
        mm[0][2] += m * jt[0];
        mm[0][3] += m * jp[0];
        mm[1][2] += m * jt[2];
        mm[1][3] += m * jp[2];
        // Rotation, body axes: w_b = theta' f + psi' e_z, f = (sin psi, cos psi, 0).
        let i = &self.inertia;
        let f = [sp, cp, 0.0];
        let i_f = mat_vec(i, f);
        mm[2][2] += m * dot(jt, jt) + dot(f, i_f);
        mm[2][3] += m * dot(jt, jp) + i_f[2];
        mm[3][3] += m * dot(jp, jp) + i[2][2];
        let w = [thd * sp, thd * cp, psd];
        let alpha = [thd * psd * cp, -(thd * psd * sp), 0.0];
        let tau = euler_torque(i, w, alpha);
        let a = pt.acc;
        s.h[0] += m * a[0];
        s.h[1] += m * a[2];
        s.h[2] += m * dot(jt, a) + dot(f, tau);
        s.h[3] += m * dot(jp, a) + tau[2];
        let mg = m * GRAVITY;
        s.grav[1] += mg;
        s.grav[2] += mg * jt[2];
        s.grav[3] += mg * jp[2];
        s.potential += mg * (z_m + r[2]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::Dual4;

    #[inline(always)]
    fn mat3_vec(i: &Matrix3<f64>, v: [f64; 3]) -> [f64; 3] {
        [
            i[(0, 0)] * v[0] + i[(0, 1)] * v[1] + i[(0, 2)] * v[2],
            i[(1, 0)] * v[0] + i[(1, 1)] * v[1] + i[(1, 2)] * v[2],
            i[(2, 0)] * v[0] + i[(2, 1)] * v[1] + i[(2, 2)] * v[2],
        ]
    }

    /// Add `Aᵀ W A` (A 3x4 as columns `a[k]`, `wa[k] = W a[k]`) to the upper triangle of `m`.
    #[inline(always)]
    fn add_gram(m: &mut [[f64; 4]; 4], a: &[[f64; 3]; 4], wa: &[[f64; 3]; 4]) {
        for k in 0..4 {
            for l in k..4 {
                m[k][l] += a[k][0] * wa[l][0] + a[k][1] * wa[l][1] + a[k][2] * wa[l][2];
            }
        }
    }

    /// The AD formulation of `dynamics` (the one the README describes),
    /// the oracle of the closed form.
    fn dynamics_ad(robot: &Robot, x: &Pose, xdot: &Pose) -> Result<Dynamics, KinematicsError> {
        let xa = check(x)?;
        let xd = check(xdot)?;
        let frames = Frames::new(robot);
        let inert = Inertias::new(robot);

        let mut sd = BodyState::zeroed();
        body_state(&frames, [0, 1, 2, 3].map(|k| Dual4::var(xa[k], k)), &mut sd)?;
        let mut sj = BodyState::zeroed();
        body_state(
            &frames,
            [0, 1, 2, 3].map(|k| Jet2::line(xa[k], xd[k])),
            &mut sj,
        )?;

        let mut m = [[0.0; 4]; 4];
        let mut h = [0.0; 4];
        let mut grav = [0.0; 4];
        let mut potential = 0.0;
        for b in 0..BODY_COUNT {
            let mass = inert.mass[b];
            let c = &sd.com[b];
            // Columns of the centre-of-mass Jacobian.
            let mut jv = [[0.0; 3]; 4];
            let mut wjv = [[0.0; 3]; 4];
            for k in 0..4 {
                for i in 0..3 {
                    jv[k][i] = c[i].d[k];
                    wjv[k][i] = c[i].d[k] * mass;
                }
            }
            add_gram(&mut m, &jv, &wjv);
            let cj = &sj.com[b];
            let acc = [2.0 * cj[0].c[2], 2.0 * cj[1].c[2], 2.0 * cj[2].c[2]];
            for k in 0..4 {
                h[k] += wjv[k][0] * acc[0] + wjv[k][1] * acc[1] + wjv[k][2] * acc[2];
                grav[k] += wjv[k][2] * GRAVITY;
            }
            potential += mass * GRAVITY * c[2].v;
        }
        for g in 0..ROTATION_COUNT {
            let r = &sd.rot[g];
            let rj = &sj.rot[g];
            let mut r0 = [[0.0; 3]; 3];
            let mut r1 = [[0.0; 3]; 3];
            let mut r2 = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    r0[i][j] = r[i][j].v;
                    r1[i][j] = rj[i][j].c[1];
                    r2[i][j] = 2.0 * rj[i][j].c[2];
                }
            }
            // Body-frame angular-velocity Jacobian: [w_b] = Rᵀ dR/dX_k (exactly skew).
            let mut jw = [[0.0; 3]; 4];
            let ib = &inert.group[g];
            let mut ijw = [[0.0; 3]; 4];
            for k in 0..4 {
                let col = |p: usize, q: usize| {
                    r0[0][p] * r[0][q].d[k] + r0[1][p] * r[1][q].d[k] + r0[2][p] * r[2][q].d[k]
                };
                jw[k] = [col(2, 1), col(0, 2), col(1, 0)];
                ijw[k] = mat3_vec(ib, jw[k]);
            }
            add_gram(&mut m, &jw, &ijw);
            let w = body_vee(&r0, &r1);
            let alpha = body_vee(&r0, &r2);
            let iw = mat3_vec(ib, w);
            let ia = mat3_vec(ib, alpha);
            // Euler's equations in body axes: I alpha + w × I w.
            let e = [
                ia[0] + w[1] * iw[2] - w[2] * iw[1],
                ia[1] + w[2] * iw[0] - w[0] * iw[2],
                ia[2] + w[0] * iw[1] - w[1] * iw[0],
            ];
            for k in 0..4 {
                h[k] += jw[k][0] * e[0] + jw[k][1] * e[1] + jw[k][2] * e[2];
            }
        }
        let mass = Matrix4::from_fn(|k, l| if k <= l { m[k][l] } else { m[l][k] });
        // Finite inputs can still overflow (absurd velocities): never hand out inf/NaN.
        if !(mass.iter().chain(h.iter()).all(|v| v.is_finite())) {
            return Err(KinematicsError::NonFinite);
        }
        Ok(Dynamics {
            mass,
            coriolis: Vector4::from(h),
            gravity: Vector4::from(grav),
            potential,
            q: Joints::from_fn(|i, _| sd.q[i].v),
            jacobian: Matrix4::from_fn(|i, k| sd.q[i].d[k]),
            actuator_bias: Joints::from_fn(|i, _| 2.0 * sj.q[i].c[2]),
        })
    }

    #[test]
    fn closed_form_equals_the_ad_formulation() {
        let mut rng = prng::SplitMix64::new(7);
        let mut u = |lo: f64, hi: f64| rng.uniform(lo, hi);
        for robot in [Robot::paper(), Robot::earlier()] {
            let model = robot.dynamics_model();
            for _ in 0..500 {
                let x = Pose::new(u(-0.1, 0.1), u(0.6, 0.9), u(-0.5, 0.5), u(-0.8, 0.8));
                let xd = Pose::new(u(-0.5, 0.5), u(-0.5, 0.5), u(-3.0, 3.0), u(-3.0, 3.0));
                let a = dynamics_ad(&robot, &x, &xd).unwrap();
                let b = model.dynamics(&x, &xd).unwrap();
                let close = |p: &[f64], q: &[f64], what: &str| {
                    let scale = p.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                    for (i, (pa, qb)) in p.iter().zip(q).enumerate() {
                        assert!(
                            (pa - qb).abs() <= 1e-13 * scale,
                            "{what}[{i}]: {pa} vs {qb} at x {x:?} xd {xd:?}"
                        );
                    }
                };
                close(a.mass.as_slice(), b.mass.as_slice(), "M");
                close(a.coriolis.as_slice(), b.coriolis.as_slice(), "C X'");
                close(a.gravity.as_slice(), b.gravity.as_slice(), "dV/dX");
                close(&[a.potential], &[b.potential], "V");
                close(a.q.as_slice(), b.q.as_slice(), "q");
                close(a.jacobian.as_slice(), b.jacobian.as_slice(), "J");
                close(
                    a.actuator_bias.as_slice(),
                    b.actuator_bias.as_slice(),
                    "Jdot X'",
                );
            }
        }
    }

    /// The controller's and the plant's gravity path (closed form) against
    /// the AD formulation over the workspace, near the singularity included:
    /// `tau_g` to 1e-14 of its largest component times the condition of J
    /// (`J⁻ᵀ` amplifies the 1e-16 rounding of `dV/dX` and J by it), and
    /// the same error where J is singular.
    #[test]
    fn closed_form_gravity_forces_equal_the_ad_formulation() {
        let mut rng = prng::SplitMix64::new(13);
        let mut u = |lo: f64, hi: f64| rng.uniform(lo, hi);
        let (mut worst, mut compared, mut singular) = (0.0f64, 0, 0);
        for robot in [Robot::paper(), Robot::earlier()] {
            let model = robot.dynamics_model();
            for k in 0..5000 {
                // Every fifth pose along the internal rotation to det J = 0.
                let x = if k % 5 == 0 {
                    Pose::new(0.0, 0.75, 0.0, u(-0.7, 0.2))
                } else {
                    Pose::new(u(-0.1, 0.1), u(0.6, 0.9), u(-0.5, 0.5), u(-0.8, 0.8))
                };
                let (a, b) = (robot.gravity_forces_ad(&x), model.gravity_forces(&x));
                let (a, b) = match (a, b) {
                    (Ok(a), Ok(b)) => (a, b),
                    (Err(ea), Err(eb)) => {
                        assert_eq!(ea, eb, "at {x:?}");
                        singular += 1;
                        continue;
                    }
                    (a, b) => panic!("at {x:?}: AD {a:?}, closed form {b:?}"),
                };
                let j = robot.q_and_jacobian(&x).unwrap().1;
                let jinv = j.try_inverse().unwrap();
                let cond = j.norm() * jinv.norm();
                let scale = a.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                let err = (a.0 - b.0).amax() / (scale * cond);
                assert!(err <= 1e-14, "{a:?} vs {b:?} at {x:?} (cond {cond:.3e})");
                worst = worst.max(err);
                compared += 1;
            }
        }
        // Measured: worst 5.5e-17 (relative 9.8e-13 at cond J = 3.1e5).
        assert!(compared + singular == 10_000 && compared > 9_000 && worst > 0.0);
    }

    #[test]
    fn closed_form_rejects_what_the_ad_formulation_rejects() {
        let robot = Robot::paper();
        let model = robot.dynamics_model();
        let bad = Pose::new(f64::NAN, 0.75, 0.0, 0.0);
        assert_eq!(
            model.dynamics(&bad, &Pose::zeros()),
            Err(KinematicsError::NonFinite)
        );
        let huge = Pose::new(1e200, 1e200, 1e200, 1e200);
        let x = Pose::NEUTRAL;
        assert_eq!(model.dynamics(&x, &huge), Err(KinematicsError::NonFinite));
        assert_eq!(
            dynamics_ad(&robot, &x, &huge),
            Err(KinematicsError::NonFinite)
        );
        // z_m = 0 at x_m = d_s: the central limb has zero length.
        let flat = Pose::new(robot.geometry.d_s, 0.0, 0.0, 0.0);
        assert_eq!(
            model.dynamics(&flat, &Pose::zeros()),
            Err(KinematicsError::Degenerate)
        );
    }

    #[test]
    fn light_kinematics_paths_are_bit_identical_to_ik() {
        // The plant's outputs use q_and_jacobian + omega_from_jacobian in place
        // of ik + omega_from_ik; adjugate uses index tables. Same bits.
        fn adjugate_by_filters(j: &Matrix4<f64>) -> Matrix4<f64> {
            let mut adj = Matrix4::zeros();
            for row in 0..4 {
                for col in 0..4 {
                    let mut m = [[0.0; 3]; 3];
                    for (mi, r) in (0..4).filter(|&r| r != row).enumerate() {
                        for (mj, c) in (0..4).filter(|&c| c != col).enumerate() {
                            m[mi][mj] = j[(r, c)];
                        }
                    }
                    let d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
                    adj[(col, row)] = if (row + col) % 2 == 0 { d } else { -d };
                }
            }
            adj
        }
        let mut rng = prng::SplitMix64::new(11);
        let mut u = |lo: f64, hi: f64| rng.uniform(lo, hi);
        let robot = Robot::paper();
        for _ in 0..300 {
            let x = Pose::new(u(-0.1, 0.1), u(0.6, 0.9), u(-0.5, 0.5), u(-0.8, 0.8));
            let ik = robot.ik(&x).unwrap();
            let j = robot.jacobian(&x, &ik);
            let (q, j2) = robot.q_and_jacobian(&x).unwrap();
            assert_eq!((q, j2), (ik.q, j));
            assert_eq!(robot.dynamics_model().q_and_jacobian(&x).unwrap(), (q, j2));
            assert_eq!(crate::adjugate(&j), adjugate_by_filters(&j));
            assert_eq!(crate::omega_from_jacobian(&j), robot.omega_from_ik(&x, &ik));
        }
    }
}
