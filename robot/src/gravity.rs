//! Potential energy, its gradient and the gravity-compensation forces.

use nalgebra::{Matrix4, Vector4};

use crate::ad::Dual4;
use crate::bodies::{body_state, BodyState, Frames, BODY_COUNT};
use crate::kinematics::{invert, KinematicsError};
use crate::{Joints, Pose, Robot};

/// Gravitational acceleration (m/s²), along -Z_f.
pub const GRAVITY: f64 = 9.81;

fn masses(robot: &Robot) -> [f64; BODY_COUNT] {
    let m = &robot.mass;
    [
        m.cylinders[0].mass,
        m.cylinders[1].mass,
        m.cylinders[2].mass,
        m.rods[0].mass,
        m.rods[1].mass,
        m.rods[2].mass,
        m.central_cylinder.mass,
        m.central_rod.mass,
        m.platform.mass,
    ]
}

fn finite(x: &Pose) -> Result<[f64; 4], KinematicsError> {
    if !x.iter().all(|v| v.is_finite()) {
        return Err(KinematicsError::NonFinite);
    }
    Ok([x[0], x[1], x[2], x[3]])
}

impl Robot {
    /// Potential energy `V = g Σ m_b z_b` (J).
    pub fn potential_energy(&self, x: &Pose) -> Result<f64, KinematicsError> {
        let mut st = BodyState::zeroed();
        body_state(&Frames::new(self), finite(x)?, &mut st)?;
        let m = masses(self);
        Ok((0..BODY_COUNT).map(|b| m[b] * GRAVITY * st.com[b][2]).sum())
    }

    /// `dV/dX` (generalised gravity in the pose coordinates).
    pub fn potential_gradient(&self, x: &Pose) -> Result<Vector4<f64>, KinematicsError> {
        Ok(self.gravity_pass(x)?.0)
    }

    /// One `Dual4` pass: `dV/dX` and `J = dq/dX` together.
    fn gravity_pass(&self, x: &Pose) -> Result<(Vector4<f64>, Matrix4<f64>), KinematicsError> {
        let xa = finite(x)?;
        let mut st = BodyState::zeroed();
        body_state(
            &Frames::new(self),
            [0, 1, 2, 3].map(|k| Dual4::var(xa[k], k)),
            &mut st,
        )?;
        let m = masses(self);
        let mut g = Vector4::zeros();
        for b in 0..BODY_COUNT {
            let w = m[b] * GRAVITY;
            for k in 0..4 {
                g[k] += st.com[b][2].d[k] * w;
            }
        }
        let j = Matrix4::from_fn(|i, k| st.q[i].d[k]);
        Ok((g, j))
    }

    /// Gravity compensation `tau_g = J⁻ᵀ dV/dX` (N, positive extends the
    /// actuator): the actuator forces that hold the robot still at `x`.
    /// `Singular` where `|det J|` is below [`crate::DET_SINGULAR`]. The
    /// closed form ([`crate::DynamicsModel::gravity_forces`]; callers in a
    /// loop should hold the model).
    pub fn gravity_forces(&self, x: &Pose) -> Result<Joints, KinematicsError> {
        self.dynamics_model().gravity_forces(x)
    }

    /// [`Robot::gravity_forces`] by automatic differentiation (one `Dual4`
    /// pass of the body kinematics for `dV/dX` and J): the definition the
    /// closed form is tested against.
    pub fn gravity_forces_ad(&self, x: &Pose) -> Result<Joints, KinematicsError> {
        let (g, j) = self.gravity_pass(x)?;
        let jinv = invert(&j).ok_or(KinematicsError::Singular)?;
        Ok(Joints(jinv.transpose() * g))
    }
}

/// Number of gravitational base parameters of the 3UPS+RPU robot.
pub const GRAVITY_BASE_PARAMETERS: usize = 15;

impl Robot {
    /// The 15 gravitational base parameters `beta_k` (kg·m or kg), with
    /// `V = g Σ beta_k f_k(X)` ([`Robot::gravity_regressor`]): the form in
    /// which the real robot's gravity model is identified.
    ///
    /// Order: for limbs 1..3 the first moments `m c` of cylinder + rod in the
    /// limb frame (3 each); the central limb's first moments along the x and
    /// z axes of `Ry(-q41)` (2); the mass that moves with `z_m` (1); the
    /// platform's first moments in the mobile frame, including the rods'
    /// masses at the platform points (3). Nine per-body masses and 27 first
    /// moments reduce to these 15 because all base points lie in z = 0 and a
    /// rod's `q_l3 z_l2` term is `d_l = O_m + R M_l - F_l`.
    pub fn gravity_base_parameters(&self) -> [f64; GRAVITY_BASE_PARAMETERS] {
        let m = &self.mass;
        let plat = self.geometry.platform_points();
        let mut beta = [0.0; GRAVITY_BASE_PARAMETERS];
        for l in 0..3 {
            let (c, r) = (&m.cylinders[l], &m.rods[l]);
            for i in 0..3 {
                beta[3 * l + i] = c.mass * c.com[i] + r.mass * r.com[i];
            }
        }
        let kc = [
            -m.central_rod.com[0],
            -m.central_rod.com[2],
            -m.central_rod.com[1],
        ];
        let cc = &m.central_cylinder;
        beta[9] = cc.mass * cc.com[0] + m.central_rod.mass * kc[0];
        beta[10] = cc.mass * cc.com[2] + m.central_rod.mass * kc[2];
        beta[11] =
            m.central_rod.mass + m.platform.mass + m.rods.iter().map(|r| r.mass).sum::<f64>();
        for i in 0..3 {
            beta[12 + i] = m.platform.mass * m.platform.com[i]
                + (0..3).map(|l| m.rods[l].mass * plat[l][i]).sum::<f64>();
        }
        beta
    }

    /// `f_k(X)` of `V = g Σ beta_k f_k(X)` and its gradient `df_k/dX`
    /// (row k), so that `dV/dX = g Σ beta_k df_k/dX`.
    pub fn gravity_regressor(
        &self,
        x: &Pose,
    ) -> Result<
        (
            [f64; GRAVITY_BASE_PARAMETERS],
            [[f64; 4]; GRAVITY_BASE_PARAMETERS],
        ),
        KinematicsError,
    > {
        let xa = finite(x)?;
        let mut st = BodyState::zeroed();
        body_state(
            &Frames::new(self),
            [0, 1, 2, 3].map(|k| Dual4::var(xa[k], k)),
            &mut st,
        )?;
        let mut f = [Dual4::var(0.0, 0); GRAVITY_BASE_PARAMETERS];
        for l in 0..3 {
            for i in 0..3 {
                f[3 * l + i] = st.rot[l][2][i];
            }
        }
        f[9] = st.rot[3][2][0];
        f[10] = st.rot[3][2][2];
        f[11] = Dual4::var(xa[1], 1);
        f[12..15].copy_from_slice(&st.rot[4][2]);
        Ok((f.map(|v| v.v), f.map(|v| v.d)))
    }
}
