//! Conditioning of the measured wrench before the admittance model:
//! low-pass filter, bias (tare), the end effector's weight, saturation.
//!
//! Per cycle, on `F_c = (Fx_c, Fz_c, My_c, Mz_c)`:
//!
//! 1. **Low-pass**, first order per component, cutoff `f_c` in Hz (0: off):
//!    `z_n = a z_{n−1} + (1 − a) F_n`, `a = exp(−2π f_c t_s)`. This is the
//!    exact discretisation of `1 / (s / (2π f_c) + 1)` with the reading held
//!    over the coming sample (zero-order hold, the admittance model's own
//!    assumption): `z_n` is the value the continuous filter reaches at
//!    `t_n + t_s`. It adds no sample of delay, so `f_c → ∞` tends to "off".
//!    The filter runs on the raw reading, so a change of the bias or a tare
//!    acts at once and never needs the filter state shifted.
//! 2. **Bias**: minus the bias parameter and minus the offset captured by the
//!    last tare (the filtered reading at that cycle, less the bias parameter
//!    and the end effector's weight there, so the conditioned wrench is zero
//!    at the tare pose).
//! 3. **End-effector weight**: what is mounted after the sensor (mass `m`,
//!    centre of mass `c` in the sensor frame; the sensor frame placed on the
//!    platform by an origin and roll-pitch-yaw angles) hangs on the sensor.
//!    At the measured pose `X_c` the sensor reads its support, the
//!    generalised force `m g ∂z_com/∂X` conjugate to `X = (x, z, theta, psi)`
//!    (the spec's wrench convention), which is removed. With
//!    `R = Ry(theta) Rz(psi)` and `p = (p_x, p_y, p_z)` the centre of mass in
//!    the platform frame, `z_com = z + (R p)_z` and
//!    `∂(R p)_z/∂theta = −cθ cψ p_x + cθ sψ p_y − sθ p_z`,
//!    `∂(R p)_z/∂psi = sθ sψ p_x + sθ cψ p_y`.
//!
//! The result is the conditioned wrench (an output). The admittance is
//! **saturated** while its force part `|(Fx, Fz)|` or its moment part
//! `|(My, Mz)|` exceeds its limit (0: no limit): the model stops
//! integrating (see `Admittance::held`).
//!
//! With every parameter at its default (no filter, no bias, no mass, no
//! limits) the conditioned wrench is the reading, bit for bit.

use robot::GRAVITY;

use crate::params::{finite, non_negative, ParamError};

/// FMU names of the filter cutoffs, per wrench component.
pub const CUTOFF_NAMES: [&str; 4] = [
    "wrench_cutoff_Fx",
    "wrench_cutoff_Fz",
    "wrench_cutoff_My",
    "wrench_cutoff_Mz",
];
/// FMU names of the bias parameters, per wrench component.
pub const BIAS_NAMES: [&str; 4] = ["ft_bias_Fx", "ft_bias_Fz", "ft_bias_My", "ft_bias_Mz"];
/// FMU names of the end effector's centre of mass in the sensor frame.
pub const COM_NAMES: [&str; 3] = ["ee_com_x", "ee_com_y", "ee_com_z"];
/// FMU names of the sensor frame's origin in the platform frame.
pub const SENSOR_ORIGIN_NAMES: [&str; 3] = ["ft_origin_x", "ft_origin_y", "ft_origin_z"];
/// FMU names of the sensor frame's roll, pitch, yaw about the platform axes.
pub const SENSOR_ANGLE_NAMES: [&str; 3] = ["ft_roll", "ft_pitch", "ft_yaw"];

/// Largest accepted distance of a frame origin or centre of mass
/// coordinate from the platform origin (m): the robot is well under a metre
/// across, so anything larger is a unit error.
pub const MAX_OFFSET: f64 = 2.0;
/// Largest accepted end-effector mass (kg): a foot plate with fixtures is a
/// few kilograms; 50 kg is beyond anything the platform carries.
pub const MAX_MASS: f64 = 50.0;

/// The wrench conditioning parameters (all tunable).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchConditioning {
    /// Low-pass cutoff per component (Hz); 0 turns the filter off.
    pub cutoff_hz: [f64; 4],
    /// Bias subtracted from the reading (N, N, N·m, N·m).
    pub bias: [f64; 4],
    /// The end effector after the sensor; mass 0 removes nothing.
    pub end_effector: EndEffector,
    /// Saturation of the admittance on the conditioned wrench; 0 = none.
    pub force_limit: f64,
    pub moment_limit: f64,
}

impl Default for WrenchConditioning {
    fn default() -> Self {
        WrenchConditioning {
            cutoff_hz: [0.0; 4],
            bias: [0.0; 4],
            end_effector: EndEffector::default(),
            force_limit: 0.0,
            moment_limit: 0.0,
        }
    }
}

/// What hangs on the sensor: mass and centre of mass in the sensor frame,
/// and where the sensor sits on the platform.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EndEffector {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the sensor frame (m).
    pub com: [f64; 3],
    /// Origin of the sensor frame in the platform (mobile) frame (m).
    pub sensor_origin: [f64; 3],
    /// Orientation of the sensor frame: `R_s = Rz(yaw) Ry(pitch) Rx(roll)`
    /// (rad), about the platform axes.
    pub sensor_rpy: [f64; 3],
}

impl EndEffector {
    /// The centre of mass in the platform frame, `origin + R_s com`.
    pub fn com_in_platform(&self) -> [f64; 3] {
        let r = rpy_matrix(self.sensor_rpy);
        let mut p = self.sensor_origin;
        for i in 0..3 {
            for j in 0..3 {
                p[i] += r[i][j] * self.com[j];
            }
        }
        p
    }
}

/// `Rz(yaw) Ry(pitch) Rx(roll)` as rows.
pub fn rpy_matrix(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The generalised support force `m g ∂z_com/∂X` of a mass `m` whose centre
/// of mass is `p` in the platform frame, at the pose angles `theta, psi`:
/// what the sensor reads from the end effector alone.
#[inline]
pub fn weight_reading(mass: f64, p: &[f64; 3], theta: f64, psi: f64) -> [f64; 4] {
    let w = mass * GRAVITY;
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    [
        0.0,
        w,
        w * (-ct * cp * p[0] + ct * sp * p[1] - st * p[2]),
        w * (st * sp * p[0] + st * cp * p[1]),
    ]
}

/// Filter coefficient `a = exp(−2π f_c t_s)`; 0 (no filter) for `f_c = 0`.
pub fn lowpass_coefficient(cutoff_hz: f64, t_s: f64) -> f64 {
    if cutoff_hz > 0.0 {
        (-2.0 * std::f64::consts::PI * cutoff_hz * t_s).exp()
    } else {
        0.0
    }
}

impl WrenchConditioning {
    /// Checks every field; the error names the parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        for i in 0..4 {
            non_negative(CUTOFF_NAMES[i], self.cutoff_hz[i])?;
            finite(BIAS_NAMES[i], self.bias[i])?;
        }
        let ee = &self.end_effector;
        non_negative("ee_mass", ee.mass)?;
        in_range("ee_mass", ee.mass, 0.0, MAX_MASS)?;
        for i in 0..3 {
            in_range(COM_NAMES[i], ee.com[i], -MAX_OFFSET, MAX_OFFSET)?;
            in_range(
                SENSOR_ORIGIN_NAMES[i],
                ee.sensor_origin[i],
                -MAX_OFFSET,
                MAX_OFFSET,
            )?;
            let pi = std::f64::consts::PI;
            in_range(SENSOR_ANGLE_NAMES[i], ee.sensor_rpy[i], -pi, pi)?;
        }
        non_negative("wrench_limit_force", self.force_limit)?;
        non_negative("wrench_limit_moment", self.moment_limit)?;
        Ok(())
    }
}

fn in_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
    if !(finite(name, value)? >= min && value <= max) {
        return Err(ParamError::OutOfRange {
            name,
            value,
            min,
            max,
        });
    }
    Ok(())
}

/// The conditioning's per-cycle coefficients, derived from the parameters
/// when they change (never per cycle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioner {
    lowpass_a: [f64; 4],
    bias: [f64; 4],
    mass: f64,
    com_platform: [f64; 3],
    force_limit: f64,
    moment_limit: f64,
}

/// State of the conditioning that lives across cycles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ConditionerState {
    /// Filtered raw reading; `None` before the first cycle (the filter then
    /// starts at the first reading, without a transient).
    pub filtered: Option<[f64; 4]>,
    /// Offset captured by the last tare (zero before any).
    pub tare: [f64; 4],
}

/// One cycle's conditioned wrench.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioned {
    /// The wrench the admittance model sees (before its dead zone).
    pub wrench: [f64; 4],
    /// Above a limit: the admittance holds this cycle.
    pub saturated: bool,
    pub next: ConditionerState,
}

impl Conditioner {
    pub fn new(p: &WrenchConditioning, t_s: f64) -> Conditioner {
        let mut lowpass_a = [0.0; 4];
        for i in 0..4 {
            lowpass_a[i] = lowpass_coefficient(p.cutoff_hz[i], t_s);
        }
        Conditioner {
            lowpass_a,
            bias: p.bias,
            mass: p.end_effector.mass,
            com_platform: p.end_effector.com_in_platform(),
            force_limit: p.force_limit,
            moment_limit: p.moment_limit,
        }
    }

    /// Conditions one reading at the measured pose angles; with `tare` the
    /// offset is captured so this cycle's conditioned wrench is zero.
    #[inline]
    pub fn condition(
        &self,
        state: &ConditionerState,
        reading: &[f64; 4],
        theta_c: f64,
        psi_c: f64,
        tare: bool,
    ) -> Conditioned {
        let prev = state.filtered.unwrap_or(*reading);
        let mut filtered = [0.0; 4];
        for i in 0..4 {
            let a = self.lowpass_a[i];
            filtered[i] = if a > 0.0 {
                a * prev[i] + (1.0 - a) * reading[i]
            } else {
                reading[i]
            };
        }
        let weight = if self.mass > 0.0 {
            weight_reading(self.mass, &self.com_platform, theta_c, psi_c)
        } else {
            [0.0; 4]
        };
        let mut next = ConditionerState {
            filtered: Some(filtered),
            tare: state.tare,
        };
        let mut wrench = [0.0; 4];
        for i in 0..4 {
            let compensated = filtered[i] - self.bias[i] - weight[i];
            if tare {
                next.tare[i] = compensated;
            }
            wrench[i] = compensated - next.tare[i];
        }
        let force = wrench[0].hypot(wrench[1]);
        let moment = wrench[2].hypot(wrench[3]);
        let saturated = (self.force_limit > 0.0 && force > self.force_limit)
            || (self.moment_limit > 0.0 && moment > self.moment_limit);
        Conditioned {
            wrench,
            saturated,
            next,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_pass_the_reading_through_bit_for_bit() {
        let c = Conditioner::new(&WrenchConditioning::default(), 0.01);
        let r = [1.0e-300, -3.5, 0.1 + 0.2, -7.25];
        let out = c.condition(&ConditionerState::default(), &r, 0.3, -0.4, false);
        assert_eq!(out.wrench, r);
        assert!(!out.saturated);
    }

    #[test]
    fn rpy_matrix_is_a_rotation_and_composes_z_y_x() {
        let r = rpy_matrix([0.3, -0.7, 1.9]);
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| r[i][k] * r[j][k]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < 1e-15);
            }
        }
        // A pure yaw of 90 deg maps x onto y.
        let yaw = rpy_matrix([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        assert!((yaw[1][0] - 1.0).abs() < 1e-15 && yaw[0][0].abs() < 1e-15);
    }

    #[test]
    fn tare_zeroes_the_cycle_it_is_taken_on_and_keeps_the_offset() {
        let c = Conditioner::new(&WrenchConditioning::default(), 0.01);
        let s0 = ConditionerState::default();
        let taken = c.condition(&s0, &[2.0, 3.0, 4.0, 5.0], 0.0, 0.0, true);
        assert_eq!(taken.wrench, [0.0; 4]);
        let after = c.condition(&taken.next, &[3.0, 3.0, 4.0, 4.0], 0.0, 0.0, false);
        assert_eq!(after.wrench, [1.0, 0.0, 0.0, -1.0]);
    }
}
