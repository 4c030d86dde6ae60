//! Transmission wrench screws, Output Twist Screws and the index `Omega_ij`.
//!
//! Two methods, which agree to about 1e-6°:
//! - the spec's definition: each Output Twist Screw is the one-dimensional null
//!   space of a 4x5 linear system ([`Robot::output_twists`]);
//! - the derived, cheaper one ([`Robot::omega`]): `$O_i` is column i of `J⁻¹`
//!   up to scale, and its angular velocity lies in span{Y_f, Z_m}, so
//!   `Omega_ij` is the angle between the `(theta', psi')` parts of columns i
//!   and j of `adj(J)`. The adjugate stays defined at `det J = 0`.

use nalgebra::{Matrix4, Vector3};

use crate::kinematics::{Ik, KinematicsError};
use crate::{Pose, Robot};

/// The pairs of limbs behind `Omega_ij`, 1-based, in the spec's order
/// `[Omega_12, Omega_13, Omega_14, Omega_23, Omega_24, Omega_34]`.
pub const M_PA: [[usize; 2]; 6] = [[1, 2], [1, 3], [1, 4], [2, 3], [2, 4], [3, 4]];

/// The six `Omega_ij` of one pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OmegaReport {
    /// Degrees, in the order of [`M_PA`].
    pub omega: [f64; 6],
    /// Smallest of `omega` (deg).
    pub min: f64,
    /// Row of [`M_PA`] behind the minimum, 1..6 (the first one on a tie).
    pub min_pair: usize,
    pub det_j: f64,
}

/// A unit screw `(direction ; moment about O_m)`, fixed-frame components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screw {
    pub direction: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// Output Twist Screw `$O_i = (omega ; v)` of actuator i, with `|omega| = 1`,
/// the sign chosen so that actuator i extends along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputTwist {
    pub omega: Vector3<f64>,
    pub v: Vector3<f64>,
}

fn det3(a: [[f64; 3]; 3]) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// Adjugate of a 4x4 matrix by cofactors (defined at `det = 0` too).
pub fn adjugate(j: &Matrix4<f64>) -> Matrix4<f64> {
    // The three indices left when one is struck out (a table, not a
    // filtered iterator: the plant computes this at every communication step).
    const REST: [[usize; 3]; 4] = [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]];
    let mut adj = Matrix4::zeros();
    for row in 0..4 {
        let rs = REST[row];
        for col in 0..4 {
            let cs = REST[col];
            let mut m = [[0.0; 3]; 3];
            for (mr, &r) in m.iter_mut().zip(&rs) {
                for (e, &c) in mr.iter_mut().zip(&cs) {
                    *e = j[(r, c)];
                }
            }
            let sign = if (row + col) % 2 == 0 { 1.0 } else { -1.0 };
            adj[(col, row)] = sign * det3(m);
        }
    }
    adj
}

/// Angle (deg) between two lines with directions `a`, `b`, folded into [0, 90].
fn line_angle(dot: f64, na: f64, nb: f64) -> f64 {
    let n = na * nb;
    if !(n > 0.0) {
        return 0.0;
    }
    (dot.abs() / n).min(1.0).acos().to_degrees()
}

/// Minimum and its pair (1-based row of [`M_PA`], first on a tie).
fn minimum(omega: &[f64; 6]) -> (f64, usize) {
    let mut k = 0;
    for i in 1..6 {
        if omega[i] < omega[k] {
            k = i;
        }
    }
    (omega[k], k + 1)
}

/// The six `Omega_ij` from four output twists' angular parts.
pub fn omega_from_twists(twists: &[OutputTwist; 4]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (k, [i, j]) in M_PA.iter().enumerate() {
        let (a, b) = (&twists[i - 1].omega, &twists[j - 1].omega);
        out[k] = line_angle(a.dot(b), a.norm(), b.norm());
    }
    out
}

/// `Omega_ij`, minimum, pair and `det J` by the adjugate method from `J`
/// itself ([`Robot::omega_from_ik`] without the inverse kinematics, for
/// callers that already hold J, e.g. from [`Robot::q_and_jacobian`]).
pub fn omega_from_jacobian(j: &Matrix4<f64>) -> OmegaReport {
    let adj = adjugate(j);
    let det_j = (0..4).map(|k| j[(0, k)] * adj[(k, 0)]).sum::<f64>();
    // The (theta', psi') part of each column and its length, once per column.
    let col = |c: usize| (adj[(2, c)], adj[(3, c)]);
    let norm = [0, 1, 2, 3].map(|c| {
        let (t, p) = col(c);
        t.hypot(p)
    });
    let mut omega = [0.0; 6];
    for (k, [i, jj]) in M_PA.iter().enumerate() {
        let (ci, cj) = (i - 1, jj - 1);
        let ((ti, pi), (tj, pj)) = (col(ci), col(cj));
        omega[k] = line_angle(ti * tj + pi * pj, norm[ci], norm[cj]);
    }
    let (min, min_pair) = minimum(&omega);
    OmegaReport {
        omega,
        min,
        min_pair,
        det_j,
    }
}

impl Robot {
    /// `Omega_ij`, minimum, pair and `det J` by the adjugate method.
    pub fn omega(&self, x: &Pose) -> Result<OmegaReport, KinematicsError> {
        let ik = self.ik(x)?;
        Ok(self.omega_from_ik(x, &ik))
    }

    /// As [`Robot::omega`], reusing an inverse-kinematics result of `x`.
    pub fn omega_from_ik(&self, x: &Pose, ik: &Ik) -> OmegaReport {
        omega_from_jacobian(&self.jacobian(x, ik))
    }

    /// Transmission wrench screws `$T_l = (z_l2 ; r_l × z_l2)`, `$T4 = (z41 ; 0)`.
    pub fn transmission_wrenches(&self, _x: &Pose, ik: &Ik) -> [Screw; 4] {
        let t = |l: usize| Screw {
            direction: ik.z[l],
            moment: ik.r[l].cross(&ik.z[l]),
        };
        [
            t(0),
            t(1),
            t(2),
            Screw {
                direction: ik.z41,
                moment: Vector3::zeros(),
            },
        ]
    }

    /// The four Output Twist Screws by the spec's null-space definition:
    /// unknowns `(omega_x, omega_y, omega_z, v_x, v_z)`, `$T_j ∘ $O_i = 0` for
    /// `j != i`, `omega_x cos theta - omega_z sin theta = 0`, `|omega| = 1`.
    pub fn output_twists(&self, x: &Pose) -> Result<[OutputTwist; 4], KinematicsError> {
        let ik = self.ik(x)?;
        let wrenches = self.transmission_wrenches(x, &ik);
        let row = |s: &Screw| {
            [
                s.moment.x,
                s.moment.y,
                s.moment.z,
                s.direction.x,
                s.direction.z,
            ]
        };
        let (st, ct) = x[2].sin_cos();
        let motion = [ct, 0.0, -st, 0.0, 0.0];
        let mut out = [OutputTwist {
            omega: Vector3::zeros(),
            v: Vector3::zeros(),
        }; 4];
        for (i, twist) in out.iter_mut().enumerate() {
            let mut a = [[0.0; 5]; 4];
            let mut r = 0;
            for (j, w) in wrenches.iter().enumerate() {
                if j != i {
                    a[r] = row(w);
                    r += 1;
                }
            }
            a[3] = motion;
            let n = null_vector(&a);
            let w = Vector3::new(n[0], n[1], n[2]);
            let norm = w.norm();
            let scale_ref = n.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if !(norm > 1e-12 * scale_ref.max(1e-300)) || !norm.is_finite() {
                return Err(KinematicsError::Degenerate);
            }
            let mut omega = w / norm;
            let mut v = Vector3::new(n[3], 0.0, n[4]) / norm;
            // Orient so that actuator i extends: $T_i ∘ $O_i > 0.
            let own = wrenches[i].direction.dot(&v) + wrenches[i].moment.dot(&omega);
            if own < 0.0 {
                omega = -omega;
                v = -v;
            }
            *twist = OutputTwist { omega, v };
        }
        Ok(out)
    }

    /// `Omega_ij` by the null-space method (slower; for checks and tools).
    pub fn omega_null_space(&self, x: &Pose) -> Result<[f64; 6], KinematicsError> {
        Ok(omega_from_twists(&self.output_twists(x)?))
    }
}

/// Null vector of a 4x5 matrix of rank 4: the signed 4x4 minors (the
/// generalised cross product).
fn null_vector(a: &[[f64; 5]; 4]) -> [f64; 5] {
    let mut n = [0.0; 5];
    for (k, nk) in n.iter_mut().enumerate() {
        let mut m = Matrix4::zeros();
        for r in 0..4 {
            for (c2, c) in (0..5).filter(|&c| c != k).enumerate() {
                m[(r, c2)] = a[r][c];
            }
        }
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        *nk = sign * crate::kinematics::det4(&m);
    }
    n
}
