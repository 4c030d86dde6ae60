//! The parameters by name: the FMU's variable names, for live changes from
//! text (`set Kp4 250000` on a control socket, a watched parameter file,
//! `--set controller.Kp4=250000`). Every tunable parameter of [`Tunable`] has
//! one name here; the structural ones are known so they can be refused as
//! such.

use crate::admittance::PARAM_NAMES;
use crate::anti_chatter::AntiChatterMode;
use crate::params::{
    format_selected_axes, parse_selected_axes, ExtPinGate, ParamError, Tunable, DEAD_ZONE_NAMES,
    KD_NAMES, KP_NAMES, NV_NAMES, Q_MAX_NAMES, Q_MIN_NAMES,
};
use crate::wrench::{BIAS_NAMES, COM_NAMES, CUTOFF_NAMES, SENSOR_ANGLE_NAMES, SENSOR_ORIGIN_NAMES};

/// FMU names of the per-axis admittance enables.
pub const SELECTED_NAMES: [&str; 4] =
    ["selected_x", "selected_z", "selected_theta", "selected_psi"];

/// Structural parameters (fixed at construction) besides the geometry
/// (`robot::GEOMETRY_NAMES`) and the joint limits: the passive-joint limits
/// and `t_s`.
const STRUCTURAL_OTHER: [&str; 3] = ["spherical_max", "universal_max", "t_s"];

/// The structural parameter of that name, if it is one.
pub fn structural(name: &str) -> Option<&'static str> {
    robot::GEOMETRY_NAMES
        .iter()
        .chain(STRUCTURAL_OTHER.iter())
        .chain(Q_MIN_NAMES.iter())
        .chain(Q_MAX_NAMES.iter())
        .find(|n| **n == name)
        .copied()
}

fn find(names: &[&'static str], name: &str) -> Option<(usize, &'static str)> {
    names.iter().position(|n| *n == name).map(|i| (i, names[i]))
}

/// Where a real-valued tunable parameter lives in [`Tunable`].
#[derive(Clone, Copy)]
enum Real {
    /// `m`, `c` or `k` (0, 1, 2) of an axis.
    Admittance(usize, usize),
    /// Element of a four-vector (dead zone, Kp, Kd, N/V, cutoff, bias).
    Quad(usize, usize),
    /// Element of a three-vector (centre of mass, sensor origin, angles).
    Triple(usize, usize),
    Single(usize),
}

const QUADS: [&[&str; 4]; 6] = [
    &DEAD_ZONE_NAMES,
    &KP_NAMES,
    &KD_NAMES,
    &NV_NAMES,
    &CUTOFF_NAMES,
    &BIAS_NAMES,
];
const TRIPLES: [&[&str; 3]; 3] = [&COM_NAMES, &SENSOR_ORIGIN_NAMES, &SENSOR_ANGLE_NAMES];
const SINGLES: [&str; 8] = [
    "v_d",
    "Omega_lim",
    "derivative_filter_time",
    "u_max",
    "ee_mass",
    "wrench_limit_force",
    "wrench_limit_moment",
    "anti_chatter_band",
];

/// The real-valued tunable parameter of that name, with its canonical name.
fn real_of(name: &str) -> Option<(&'static str, Real)> {
    for (axis, names) in PARAM_NAMES.iter().enumerate() {
        if let Some((k, n)) = find(names, name) {
            return Some((n, Real::Admittance(k, axis)));
        }
    }
    for (g, names) in QUADS.iter().enumerate() {
        if let Some((i, n)) = find(&names[..], name) {
            return Some((n, Real::Quad(g, i)));
        }
    }
    for (g, names) in TRIPLES.iter().enumerate() {
        if let Some((i, n)) = find(&names[..], name) {
            return Some((n, Real::Triple(g, i)));
        }
    }
    find(&SINGLES, name).map(|(i, n)| (n, Real::Single(i)))
}

fn real_field(t: &mut Tunable, slot: Real) -> &mut f64 {
    match slot {
        Real::Admittance(0, axis) => &mut t.admittance.m[axis],
        Real::Admittance(1, axis) => &mut t.admittance.c[axis],
        Real::Admittance(_, axis) => &mut t.admittance.k[axis],
        Real::Quad(g, i) => match g {
            0 => &mut t.dead_zone[i],
            1 => &mut t.kp[i],
            2 => &mut t.kd[i],
            3 => &mut t.force_per_volt[i],
            4 => &mut t.wrench.cutoff_hz[i],
            _ => &mut t.wrench.bias[i],
        },
        Real::Triple(g, i) => {
            let ee = &mut t.wrench.end_effector;
            match g {
                0 => &mut ee.com[i],
                1 => &mut ee.sensor_origin[i],
                _ => &mut ee.sensor_rpy[i],
            }
        }
        Real::Single(i) => match i {
            0 => &mut t.v_d,
            1 => &mut t.omega_lim_deg,
            2 => &mut t.derivative_filter_time,
            3 => &mut t.u_max,
            4 => &mut t.wrench.end_effector.mass,
            5 => &mut t.wrench.force_limit,
            6 => &mut t.wrench.moment_limit,
            _ => &mut t.anti_chatter.band_deg,
        },
    }
}

fn parse_bool(name: &'static str, text: &str) -> Result<bool, ParamError> {
    match text.trim() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(ParamError::BadValue {
            name,
            text: text.to_string(),
            expected: "true/false or 1/0",
        }),
    }
}

fn parse_real(name: &'static str, text: &str) -> Result<f64, ParamError> {
    let value: f64 = text.trim().parse().map_err(|_| ParamError::BadValue {
        name,
        text: text.to_string(),
        expected: "a number",
    })?;
    if !value.is_finite() {
        return Err(ParamError::NotFinite { name, value });
    }
    Ok(value)
}

impl Tunable {
    /// Sets the parameter `name` from text (numbers as Rust parses them,
    /// booleans `true/false/1/0`, `selected_axes` a list of axis names,
    /// `anti_chatter` one of `off, hysteresis, dwell`) and validates the
    /// result. On an error nothing is changed.
    pub fn set_from_text(&mut self, name: &str, text: &str) -> Result<(), ParamError> {
        let mut t = *self;
        if let Some((canonical, slot)) = real_of(name) {
            *real_field(&mut t, slot) = parse_real(canonical, text)?;
        } else if let Some((i, n)) = find(&SELECTED_NAMES, name) {
            t.selected_axes[i] = parse_bool(n, text)?;
        } else {
            match name {
                "avoidance" => t.avoidance = parse_bool("avoidance", text)?,
                "ext_pin_gate_c" => {
                    t.ext_pin_gate = if parse_bool("ext_pin_gate_c", text)? {
                        ExtPinGate::OmegaAAndC
                    } else {
                        ExtPinGate::Published
                    }
                }
                "selected_axes" => t.selected_axes = parse_selected_axes(text.trim())?,
                "anti_chatter" => {
                    let word = text.trim();
                    t.anti_chatter.mode = AntiChatterMode::from_label(word)
                        .or_else(|| {
                            word.parse::<i32>()
                                .ok()
                                .and_then(AntiChatterMode::from_code)
                        })
                        .ok_or_else(|| ParamError::BadValue {
                            name: "anti_chatter",
                            text: text.to_string(),
                            expected: "off, hysteresis or dwell (0, 1, 2)",
                        })?
                }
                "anti_chatter_dwell" => {
                    t.anti_chatter.dwell_cycles =
                        text.trim().parse().map_err(|_| ParamError::BadValue {
                            name: "anti_chatter_dwell",
                            text: text.to_string(),
                            expected: "a whole number of cycles",
                        })?
                }
                _ => {
                    return Err(ParamError::UnknownParameter {
                        name: name.to_string(),
                    })
                }
            }
        }
        t.validate()?;
        *self = t;
        Ok(())
    }

    /// The value of the tunable parameter `name` as text, `None` for a name
    /// that is not one.
    pub fn value_text(&self, name: &str) -> Option<String> {
        let mut t = *self;
        if let Some((_, slot)) = real_of(name) {
            return Some(real_field(&mut t, slot).to_string());
        }
        if let Some((i, _)) = find(&SELECTED_NAMES, name) {
            return Some(self.selected_axes[i].to_string());
        }
        Some(match name {
            "avoidance" => self.avoidance.to_string(),
            "ext_pin_gate_c" => (self.ext_pin_gate == ExtPinGate::OmegaAAndC).to_string(),
            "selected_axes" => format_selected_axes(&self.selected_axes),
            "anti_chatter" => self.anti_chatter.mode.label().to_string(),
            "anti_chatter_dwell" => self.anti_chatter.dwell_cycles.to_string(),
            _ => return None,
        })
    }

    /// Every tunable parameter's name.
    pub fn names() -> Vec<&'static str> {
        let mut v: Vec<&'static str> = PARAM_NAMES.iter().flatten().copied().collect();
        for group in QUADS {
            v.extend_from_slice(group);
        }
        for group in TRIPLES {
            v.extend_from_slice(group);
        }
        v.extend_from_slice(&SINGLES);
        v.extend_from_slice(&SELECTED_NAMES);
        v.extend_from_slice(&[
            "avoidance",
            "ext_pin_gate_c",
            "selected_axes",
            "anti_chatter",
            "anti_chatter_dwell",
        ]);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot::POSE_AXES;

    #[test]
    fn every_name_reads_back_and_sets_to_its_own_value() {
        for name in Tunable::names() {
            let mut t = Tunable::default();
            let text = t
                .value_text(name)
                .unwrap_or_else(|| panic!("{name} has no value"));
            t.set_from_text(name, &text)
                .unwrap_or_else(|e| panic!("{name} = {text}: {e}"));
            assert_eq!(t, Tunable::default(), "{name}");
        }
        assert_eq!(POSE_AXES.len(), SELECTED_NAMES.len());
    }

    #[test]
    fn refusals_name_the_parameter_and_change_nothing() {
        let mut t = Tunable::default();
        let cases: [(&str, &str, &str); 8] = [
            ("wrench_cutoff_Fx", "-1", "wrench_cutoff_Fx"),
            ("wrench_cutoff_Mz", "NaN", "wrench_cutoff_Mz"),
            ("ee_mass", "-0.5", "ee_mass"),
            ("ft_roll", "4", "ft_roll"),
            ("ft_origin_z", "inf", "ft_origin_z"),
            ("wrench_limit_force", "-3", "wrench_limit_force"),
            ("Kp4", "fast", "Kp4"),
            ("anti_chatter", "sometimes", "anti_chatter"),
        ];
        for (name, text, named) in cases {
            let err = t.set_from_text(name, text).unwrap_err();
            assert!(err.to_string().contains(named), "{name}={text}: {err}");
            assert_eq!(t, Tunable::default());
        }
        let err = t.set_from_text("selected_axes", "x,yaw").unwrap_err();
        assert_eq!(err, ParamError::UnknownAxis { name: "yaw".into() });
        let err = t.set_from_text("Kp9", "1").unwrap_err();
        assert!(matches!(err, ParamError::UnknownParameter { .. }));
        assert_eq!(structural("t_s"), Some("t_s"));
        assert_eq!(structural("q_max3"), Some("q_max3"));
        assert_eq!(structural("Kp1"), None);
    }
}
