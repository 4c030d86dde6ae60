//! Inverse kinematics (closed form), joint limits, the analytic Jacobian
//! `J = dq_ind/dX` and forward kinematics (Newton-Raphson).

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::{Joints, Pose, Robot};

/// Passive joint angles (rad): `q_l1`, `q_l2` of the three UPS limbs'
/// universal joints and `q41` of the central limb's revolute joint.
/// Serialises as an object with these field names.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Passive {
    pub q11: f64,
    pub q12: f64,
    pub q21: f64,
    pub q22: f64,
    pub q31: f64,
    pub q32: f64,
    pub q41: f64,
}

impl Passive {
    /// `[q11, q12, q21, q22, q31, q32, q41]`, the order the JSON output uses.
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.q11, self.q12, self.q21, self.q22, self.q31, self.q32, self.q41,
        ]
    }
}

/// Everything the closed-form inverse kinematics yields for one pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ik {
    /// Actuator lengths `[q13, q23, q33, q42]` (m).
    pub q: Joints,
    pub passive: Passive,
    /// Unit limb directions `z_l2` (fixed frame).
    pub z: [Vector3<f64>; 3],
    /// Central limb direction `z41 = [-sin q41, 0, cos q41]`.
    pub z41: Vector3<f64>,
    /// Platform points relative to O_m in the fixed frame, `r_l = R·M_l`.
    pub r: [Vector3<f64>; 3],
    /// Angles between each `z_l2` and the platform normal (rad).
    pub spherical: [f64; 3],
}

/// The joint limit a pose violates (actuators and limbs numbered from 1).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LimitViolation {
    #[error("actuator {actuator} length {q:.6} m is below its minimum {min:.6} m")]
    ActuatorMin { actuator: usize, q: f64, min: f64 },
    #[error("actuator {actuator} length {q:.6} m is above its maximum {max:.6} m")]
    ActuatorMax { actuator: usize, q: f64, max: f64 },
    #[error(
        "spherical joint of limb {limb} at {:.3} deg exceeds its limit {:.3} deg",
        angle.to_degrees(),
        max.to_degrees()
    )]
    Spherical { limb: usize, angle: f64, max: f64 },
    #[error(
        "central universal joint |theta + q41| = {:.3} deg exceeds its limit {:.3} deg",
        angle.to_degrees(),
        max.to_degrees()
    )]
    Universal { angle: f64, max: f64 },
}

/// Why a kinematic computation has no answer.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    #[error("input is not finite (NaN or infinite)")]
    NonFinite,
    #[error("degenerate configuration: a limb has zero length or the geometry folds onto itself")]
    Degenerate,
    #[error("forward kinematics did not converge after {iterations} iterations (residual {residual:.3e} m)")]
    FkNotConverged { iterations: u32, residual: f64 },
    #[error("the Jacobian is singular (Type II singularity, det J ~ 0)")]
    Singular,
}

/// Result of forward kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FkSolution {
    pub x: Pose,
    /// Newton-Raphson updates taken.
    pub iterations: u32,
    /// `max_i |q_i(x) - q_meas_i|` at the returned pose (m).
    pub residual: f64,
}

/// Forward-kinematics tolerance on the actuator lengths (m).
pub const FK_TOLERANCE: f64 = 1e-10;
/// Forward-kinematics iteration cap.
pub const FK_MAX_ITERATIONS: u32 = 30;
/// `|det J|` below which J is treated as singular for inversion.
pub const DET_SINGULAR: f64 = 1e-12;
/// Shortest limb length the model accepts (m).
const MIN_LENGTH: f64 = 1e-9;

/// Platform orientation `R = Ry(theta) · Rz(psi)`.
pub fn rotation(theta: f64, psi: f64) -> Matrix3<f64> {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Matrix3::new(ct * cp, -ct * sp, st, sp, cp, 0.0, -st * cp, st * sp, ct)
}

/// Pose angles from a full rotation matrix (motion capture):
/// `theta = atan2(R13, R33)`, `psi = atan2(R21, R22)`.
pub fn angles_from_rotation(r: &Matrix3<f64>) -> (f64, f64) {
    (r[(0, 2)].atan2(r[(2, 2)]), r[(1, 0)].atan2(r[(1, 1)]))
}

/// Platform angular velocity per unit `(theta', psi')`: `omega = theta' Y_f + psi' Z_m`.
pub(crate) fn platform_normal(theta: f64) -> Vector3<f64> {
    Vector3::new(theta.sin(), 0.0, theta.cos())
}

/// Base and platform points of a geometry (trigonometry of the beta
/// angles done once per call, not once per Newton iteration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Points {
    base: [Vector3<f64>; 3],
    plat: [Vector3<f64>; 3],
    d_s: f64,
}

/// The part of the inverse kinematics that the Jacobian needs (no angles).
pub(crate) struct Core {
    pub(crate) q: Joints,
    z: [Vector3<f64>; 3],
    z41: Vector3<f64>,
    r: [Vector3<f64>; 3],
}

impl Points {
    pub(crate) fn new(robot: &Robot) -> Points {
        let g = &robot.geometry;
        Points {
            base: g.base_points(),
            plat: g.platform_points(),
            d_s: g.d_s,
        }
    }

    pub(crate) fn core(&self, x: &Pose) -> Result<Core, KinematicsError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let rot = rotation(x[2], x[3]);
        let om = Vector3::new(x[0], 0.0, x[1]);
        let mut q = Joints::zeros();
        let mut z = [Vector3::zeros(); 3];
        let mut r = [Vector3::zeros(); 3];
        for l in 0..3 {
            r[l] = rot * self.plat[l];
            let d = om + r[l] - self.base[l];
            let len = d.norm();
            if !(len > MIN_LENGTH && len.is_finite()) {
                return Err(KinematicsError::Degenerate);
            }
            q[l] = len;
            z[l] = d / len;
        }
        let dx = x[0] - self.d_s;
        let q42 = dx.hypot(x[1]);
        if !(q42 > MIN_LENGTH && q42.is_finite()) {
            return Err(KinematicsError::Degenerate);
        }
        q[3] = q42;
        let z41 = Vector3::new(dx / q42, 0.0, x[1] / q42);
        Ok(Core { q, z, z41, r })
    }
}

impl Core {
    pub(crate) fn jacobian(&self, x: &Pose) -> Matrix4<f64> {
        jacobian_rows(x, &self.z, &self.z41, &self.r)
    }

    /// Add the passive joint angles and spherical-joint angles.
    fn complete(self, x: &Pose) -> Ik {
        let zm = platform_normal(x[2]);
        let mut ang = [0.0; 6];
        let mut spherical = [0.0; 3];
        for (l, z) in self.z.iter().enumerate() {
            ang[2 * l] = z.z.atan2(z.x);
            ang[2 * l + 1] = z.x.hypot(z.z).atan2(-z.y);
            spherical[l] = z.dot(&zm).clamp(-1.0, 1.0).acos();
        }
        // q41 = atan2(d_s - x_m, z_m), and z41 = (-sin q41, 0, cos q41).
        let q41 = (-self.z41.x).atan2(self.z41.z);
        Ik {
            q: self.q,
            passive: Passive {
                q11: ang[0],
                q12: ang[1],
                q21: ang[2],
                q22: ang[3],
                q31: ang[4],
                q32: ang[5],
                q41,
            },
            z: self.z,
            z41: self.z41,
            r: self.r,
            spherical,
        }
    }
}

/// Row l: `(r_l × z_l2)·omega + z_l2·v`; row 4: `z41·v`.
fn jacobian_rows(
    x: &Pose,
    z: &[Vector3<f64>; 3],
    z41: &Vector3<f64>,
    r: &[Vector3<f64>; 3],
) -> Matrix4<f64> {
    let zm = platform_normal(x[2]);
    let mut j = Matrix4::zeros();
    for l in 0..3 {
        let m = r[l].cross(&z[l]);
        j[(l, 0)] = z[l].x;
        j[(l, 1)] = z[l].z;
        j[(l, 2)] = m.y;
        j[(l, 3)] = m.dot(&zm);
    }
    j[(3, 0)] = z41.x;
    j[(3, 1)] = z41.z;
    j
}

impl Robot {
    /// Closed-form inverse kinematics with passive joints and spherical angles.
    pub fn ik(&self, x: &Pose) -> Result<Ik, KinematicsError> {
        let core = Points::new(self).core(x)?;
        Ok(core.complete(x))
    }

    /// `q_ind` and J without the passive and spherical angles (their
    /// trigonometry is most of [`Robot::ik`]'s cost); the same values as
    /// `ik` followed by `jacobian`.
    pub fn q_and_jacobian(&self, x: &Pose) -> Result<(Joints, Matrix4<f64>), KinematicsError> {
        let core = Points::new(self).core(x)?;
        Ok((core.q, core.jacobian(x)))
    }

    /// Actuator lengths only (no passive joints).
    pub fn q_ind(&self, x: &Pose) -> Result<Joints, KinematicsError> {
        self.ik(x).map(|ik| ik.q)
    }

    /// First violated limit, in the order actuators, spherical joints, universal joint.
    pub fn check_limits(&self, x: &Pose, ik: &Ik) -> Result<(), LimitViolation> {
        let lim = &self.limits;
        lim.check_actuators(&ik.q)?;
        for (l, &angle) in ik.spherical.iter().enumerate() {
            if !(angle < lim.spherical_max) {
                return Err(LimitViolation::Spherical {
                    limb: l + 1,
                    angle,
                    max: lim.spherical_max,
                });
            }
        }
        let angle = (x[2] + ik.passive.q41).abs();
        if !(angle < lim.universal_max) {
            return Err(LimitViolation::Universal {
                angle,
                max: lim.universal_max,
            });
        }
        Ok(())
    }

    /// Analytic `J = dq_ind/dX`: row l is `(r_l × z_l2)·omega + z_l2·v` with
    /// `omega = (psi' sin theta, theta', psi' cos theta)`, `v = (x', 0, z')`;
    /// row 4 is `z41·v`.
    pub fn jacobian(&self, x: &Pose, ik: &Ik) -> Matrix4<f64> {
        jacobian_rows(x, &ik.z, &ik.z41, &ik.r)
    }

    /// Forward kinematics: Newton-Raphson on `q_ind(X) - q = 0` from `guess`,
    /// with step halving when a full step does not reduce the residual.
    /// Never returns a non-finite pose.
    pub fn fk(&self, q: &Joints, guess: &Pose) -> Result<FkSolution, KinematicsError> {
        self.fk_with_ik(q, guess).map(|(sol, _)| sol)
    }

    /// As [`Robot::fk`], also returning the inverse kinematics of the
    /// solution (already computed by the last iteration), for callers that
    /// need its spherical angles or Jacobian (the controller's Algorithm 2).
    pub fn fk_with_ik(
        &self,
        q: &Joints,
        guess: &Pose,
    ) -> Result<(FkSolution, Ik), KinematicsError> {
        if !q.iter().chain(guess.iter()).all(|v| v.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let pts = Points::new(self);
        let mut x = *guess;
        let mut core = pts.core(&x)?;
        let mut err = core.q - *q;
        let mut residual = err.amax();
        let mut iterations = 0;
        while residual > FK_TOLERANCE {
            if iterations >= FK_MAX_ITERATIONS {
                return Err(KinematicsError::FkNotConverged {
                    iterations,
                    residual,
                });
            }
            iterations += 1;
            let Some(jinv) = invert(&core.jacobian(&x)) else {
                return Err(KinematicsError::Singular);
            };
            let step = jinv * err.0;
            let mut scale = 1.0;
            let mut accepted = false;
            // Halving keeps Newton from jumping to the other assembly mode
            // near a Type II singularity.
            for _ in 0..12 {
                let trial = x - Pose(step * scale);
                if let Ok(tcore) = pts.core(&trial) {
                    let terr = tcore.q - *q;
                    let tres = terr.amax();
                    if tres.is_finite() && (tres < residual || tres <= FK_TOLERANCE) {
                        x = trial;
                        core = tcore;
                        err = terr;
                        residual = tres;
                        accepted = true;
                        break;
                    }
                }
                scale *= 0.5;
            }
            if !accepted {
                return Err(KinematicsError::FkNotConverged {
                    iterations,
                    residual,
                });
            }
        }
        Ok((
            FkSolution {
                x,
                iterations,
                residual,
            },
            core.complete(&x),
        ))
    }
}

/// `J⁻¹`, or None when `|det J|` is below [`DET_SINGULAR`] or the result is not finite.
pub(crate) fn invert(j: &Matrix4<f64>) -> Option<Matrix4<f64>> {
    let det = det4(j);
    if !(det.abs() > DET_SINGULAR) {
        return None;
    }
    let inv = j.try_inverse()?;
    inv.iter().all(|v| v.is_finite()).then_some(inv)
}

/// Closed-form 4x4 determinant (Laplace expansion by 2x2 minors); nalgebra's
/// generic path goes through an LU decomposition, several times slower.
pub fn det4(m: &Matrix4<f64>) -> f64 {
    let a = |i: usize, j: usize| m[(i, j)];
    let s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
    let s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
    let s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
    let s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
    let s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
    let s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
    let c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
    let c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
    let c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
    let c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
    let c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
    let c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
    s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0
}
