//! Controller parameters: defaults from the paper and the spec, validation
//! with errors that name the parameter, and the split between structural
//! parameters (fixed at construction) and tunable ones (changeable between
//! steps).

use robot::{Robot, POSE_AXES};
use thiserror::Error;

use crate::admittance::AdmittanceModel;
use crate::anti_chatter::AntiChatter;
use crate::wrench::WrenchConditioning;

/// A parameter value the controller cannot run with. `name` is the FMU
/// parameter name (`k_psi`, `Kp2`, `v_d`, ...).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    #[error("parameter {name} = {value} is not a finite number")]
    NotFinite { name: &'static str, value: f64 },
    #[error("parameter {name} = {value} must not be negative")]
    Negative { name: &'static str, value: f64 },
    #[error("parameter {name} = {value} must be positive")]
    NotPositive { name: &'static str, value: f64 },
    #[error("parameter {name} = {value} is outside [{min}, {max}]")]
    OutOfRange {
        name: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("admittance axis {axis}: m and c are both zero (a static gain would let X_a jump); set m > 0 or c > 0")]
    StaticAdmittance { axis: &'static str },
    #[error("joint limits of actuator {actuator}: q_min = {min} is not below q_max = {max}")]
    InvalidLimits { actuator: usize, min: f64, max: f64 },
    #[error("unknown axis \"{name}\" in selected_axes (the axes are x, z, theta, psi)")]
    UnknownAxis { name: String },
    #[error("unknown parameter \"{name}\"")]
    UnknownParameter { name: String },
    #[error("parameter {name} is structural (fixed at construction); build a new controller to change it")]
    Structural { name: &'static str },
    #[error("parameter {name} = \"{text}\": expected {expected}")]
    BadValue {
        name: &'static str,
        text: String,
        expected: &'static str,
    },
}

/// How `ext_pin` (the admittance gate) is decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ExtPinGate {
    /// Algorithm 1 as published: `ext_pin = minOmega_a > Omega_lim`.
    #[default]
    Published,
    /// Not in the paper, off by default: `ext_pin = minOmega_a > Omega_lim
    /// AND minOmega_c > Omega_lim`, i.e. the admittance is also gated while
    /// the measured pose is near the singularity.
    OmegaAAndC,
}

/// PD gains used on the real robot at 100 Hz (spec, "Drive chain").
pub const KP_SPEC: [f64; 4] = [27394.2, 27394.2, 27394.2, 255168.2];
/// Derivative gains used on the real robot at 100 Hz (spec, "Drive chain").
pub const KD_SPEC: [f64; 4] = [109.75, 109.75, 109.75, 17927.45];
/// Force per drive volt (N/V) of the four drives (spec, "Drive chain").
pub const FORCE_PER_VOLT_SPEC: [f64; 4] = [28.4628, 28.4628, 28.4628, 246.6779];
/// Saturation of the drive command (V) (spec, "Drive chain").
pub const U_MAX_SPEC: f64 = 9.5;
/// `Omega_lim` (degrees), Table A.1: the singularity threshold of Algorithm 1.
pub const OMEGA_LIM_DEG_PAPER: f64 = 2.0;
/// `v_d` (m/s), Table A.1: the avoidance velocity per actuator.
pub const V_D_PAPER: f64 = 0.01;
/// Default time constant of the derivative filter (s); see the README for
/// why it is small.
pub const DERIVATIVE_FILTER_TIME_DEFAULT: f64 = 0.002;

/// Parameters that may change between two steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tunable {
    /// Diagonal admittance model (Table 1). A change re-discretises it.
    pub admittance: AdmittanceModel,
    /// Dead zone half-widths on the measured wrench `Fx_c, Fz_c, My_c, Mz_c`
    /// (N, N, N·m, N·m). Default 0; set to the sensor's 3-sigma band.
    pub dead_zone: [f64; 4],
    /// `false`: the conventional admittance controller (`q_d = q_a`,
    /// `ext_pin = 1`).
    pub avoidance: bool,
    /// Avoidance velocity `v_d` per actuator (m/s), Table A.1.
    pub v_d: f64,
    /// `Omega_lim` (degrees), Table A.1.
    pub omega_lim_deg: f64,
    /// The rule for `ext_pin`; the published one by default.
    pub ext_pin_gate: ExtPinGate,
    /// Proportional gains Kp (N/m).
    pub kp: [f64; 4],
    /// Derivative gains Kd (N·s/m).
    pub kd: [f64; 4],
    /// Time constant of the first-order filter on the error derivative (s);
    /// 0 gives the plain backward difference.
    pub derivative_filter_time: f64,
    /// Drive constants (N/V): `u = tau / force_per_volt`.
    pub force_per_volt: [f64; 4],
    /// Drive command saturation (V), symmetric.
    pub u_max: f64,
    /// Conditioning of the measured wrench (filter, bias, end-effector
    /// weight, saturation); the default passes the reading through.
    pub wrench: WrenchConditioning,
    /// Axes `x, z, theta, psi` on which the admittance acts; a deselected
    /// axis gets no force (`e_F = 0`), so at rest it holds `X_a = X_r`.
    pub selected_axes: [bool; 4],
    /// An option against the avoid/return chatter of Algorithm 1, off by
    /// default (the published algorithm).
    pub anti_chatter: AntiChatter,
}

impl Default for Tunable {
    fn default() -> Self {
        Tunable {
            admittance: AdmittanceModel::PAPER,
            dead_zone: [0.0; 4],
            avoidance: true,
            v_d: V_D_PAPER,
            omega_lim_deg: OMEGA_LIM_DEG_PAPER,
            ext_pin_gate: ExtPinGate::Published,
            kp: KP_SPEC,
            kd: KD_SPEC,
            derivative_filter_time: DERIVATIVE_FILTER_TIME_DEFAULT,
            force_per_volt: FORCE_PER_VOLT_SPEC,
            u_max: U_MAX_SPEC,
            wrench: WrenchConditioning::default(),
            selected_axes: [true; 4],
            anti_chatter: AntiChatter::OFF,
        }
    }
}

pub const DEAD_ZONE_NAMES: [&str; 4] = ["deadZone_Fx", "deadZone_Fz", "deadZone_My", "deadZone_Mz"];
pub const KP_NAMES: [&str; 4] = ["Kp1", "Kp2", "Kp3", "Kp4"];
pub const KD_NAMES: [&str; 4] = ["Kd1", "Kd2", "Kd3", "Kd4"];
pub const NV_NAMES: [&str; 4] = [
    "forcePerVolt1",
    "forcePerVolt2",
    "forcePerVolt3",
    "forcePerVolt4",
];

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::NotFinite { name, value })
    }
}

pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), ParamError> {
    if finite(name, value)? < 0.0 {
        return Err(ParamError::Negative { name, value });
    }
    Ok(())
}

fn positive(name: &'static str, value: f64) -> Result<(), ParamError> {
    if finite(name, value)? <= 0.0 {
        return Err(ParamError::NotPositive { name, value });
    }
    Ok(())
}

impl Tunable {
    /// Checks every field; the error names the first bad parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.admittance.validate()?;
        for i in 0..4 {
            non_negative(DEAD_ZONE_NAMES[i], self.dead_zone[i])?;
            non_negative(KP_NAMES[i], self.kp[i])?;
            non_negative(KD_NAMES[i], self.kd[i])?;
            positive(NV_NAMES[i], self.force_per_volt[i])?;
        }
        positive("v_d", self.v_d)?;
        let lim = finite("Omega_lim", self.omega_lim_deg)?;
        if !(lim > 0.0 && lim < 90.0) {
            return Err(ParamError::OutOfRange {
                name: "Omega_lim",
                value: lim,
                min: 0.0,
                max: 90.0,
            });
        }
        non_negative("derivative_filter_time", self.derivative_filter_time)?;
        positive("u_max", self.u_max)?;
        self.wrench.validate()?;
        self.anti_chatter.validate()?;
        Ok(())
    }
}

/// All controller parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Structural: geometry and limits (Table A.1's limits are the rounded
    /// spec values; the spec's, held by `robot::Limits::PAPER`, win).
    pub robot: Robot,
    /// Structural: controller sample time `t_s` (s), Table A.1.
    pub t_s: f64,
    /// Tunable between steps.
    pub tunable: Tunable,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            robot: Robot::paper(),
            t_s: 0.01,
            tunable: Tunable::default(),
        }
    }
}

pub const Q_MIN_NAMES: [&str; 4] = ["q_min1", "q_min2", "q_min3", "q_min4"];
pub const Q_MAX_NAMES: [&str; 4] = ["q_max1", "q_max2", "q_max3", "q_max4"];

impl Params {
    /// Checks `t_s`, the joint limits the avoidance relies on, and every
    /// tunable parameter. (The geometry itself is the robot crate's to check.)
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("t_s", self.t_s)?;
        let limits = &self.robot.limits;
        for i in 0..4 {
            let lo = finite(Q_MIN_NAMES[i], limits.q_min[i])?;
            let hi = finite(Q_MAX_NAMES[i], limits.q_max[i])?;
            if lo >= hi {
                return Err(ParamError::InvalidLimits {
                    actuator: i + 1,
                    min: lo,
                    max: hi,
                });
            }
        }
        positive("spherical_max", limits.spherical_max)?;
        positive("universal_max", limits.universal_max)?;
        self.tunable.validate()
    }
}

/// Parses a list of axis names (`"x, z, psi"`, separated by commas or
/// spaces; `""` or `"none"` selects none) into the `selected_axes` mask.
pub fn parse_selected_axes(text: &str) -> Result<[bool; 4], ParamError> {
    let mut mask = [false; 4];
    for word in text.split([',', ' ']).filter(|w| !w.is_empty()) {
        if word == "none" {
            continue;
        }
        match POSE_AXES.iter().position(|a| *a == word) {
            Some(i) => mask[i] = true,
            None => {
                return Err(ParamError::UnknownAxis {
                    name: word.to_string(),
                })
            }
        }
    }
    Ok(mask)
}

/// The `selected_axes` mask as the text [`parse_selected_axes`] reads.
pub fn format_selected_axes(mask: &[bool; 4]) -> String {
    let names: Vec<&str> = (0..4).filter(|&i| mask[i]).map(|i| POSE_AXES[i]).collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(",")
    }
}
