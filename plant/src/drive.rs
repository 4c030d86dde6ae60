//! The ball-screw drives between the servo amplifiers' force and the
//! actuator lengths: reflected rotor mass, viscous and Coulomb friction, and
//! the stroke end stops.
//!
//! Every force law here acts along an actuator coordinate `q_i`; the plant
//! maps them to the pose coordinates through `J^T`.

use crate::error::PlantError;

/// Encoder resolution of the real robot, metres per count (limbs 1-3, limb 4),
/// from the spec's drive chain. The plant's encoder model owns this fact.
pub const ENCODER_RESOLUTION: [f64; 4] = [2e-5, 2e-5, 2e-5, 2.325e-6];

/// Encoder counts per motor revolution: the paper's "500 counts per turn"
/// (Section 4.1), counted by the PCI-1784 in its x4 mode.
pub const COUNTS_PER_MOTOR_TURN: f64 = 500.0;

/// Equivalent inertia on the motor shaft (kg m²): the rotor of a 150 W class
/// brushed motor of the size an ESCON 50/5 drives (a maxon RE 40 rotor is
/// about 1.35e-5 kg m²) plus coupling and encoder disc. An assumption, argued
/// in the README; the defaults below follow from it.
pub const MOTOR_SHAFT_INERTIA: f64 = 1.5e-5;

/// Drag torque on the motor side (N m) that becomes the Coulomb force
/// `T_c 2 pi / lead`: a preloaded ball-screw nut and the motor's brushes.
/// Chosen as a moderate 7.5 % of the limbs' saturation force (see README).
pub const MOTOR_SIDE_DRAG_TORQUE: f64 = 0.032_25;

/// Viscous friction of the screw, nut, guide and seals (N s/m), on the
/// actuator side, the same on every limb.
pub const SCREW_VISCOUS: f64 = 150.0;

/// Transmission ratio of each drive, rad of motor per metre of stroke:
/// `2 pi / lead` with the lead (stroke per motor turn) = counts per turn x
/// metres per count. Limb 4's ratio is 8.6 times the others', matching the
/// 8.7 of its force-per-volt constant.
pub fn transmission_ratio() -> [f64; 4] {
    let mut n = [0.0; 4];
    for (ni, res) in n.iter_mut().zip(ENCODER_RESOLUTION) {
        *ni = 2.0 * std::f64::consts::PI / (COUNTS_PER_MOTOR_TURN * res);
    }
    n
}

/// One actuator's drive parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Reflected mass of the rotating parts, kg (`J n²`).
    pub mass: f64,
    /// Viscous friction coefficient, N s/m.
    pub damping: f64,
    /// Coulomb friction force magnitude, N.
    pub coulomb: f64,
    /// Breakaway (static) friction, N: the force a held actuator must
    /// overcome to start, when above `coulomb` (stick-slip model only; at or
    /// below it, the default 0 included, a held actuator starts at the
    /// Coulomb force as before).
    pub breakaway: f64,
}

impl Drive {
    /// The friction bound of a held actuator (N).
    #[inline]
    pub fn static_friction(&self) -> f64 {
        self.breakaway.max(self.coulomb)
    }
}

/// The four drives and the shared friction and end-stop laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drives {
    pub drive: [Drive; 4],
    /// Coulomb friction model. `0` (the default): stick-slip, the friction
    /// impulse of each internal step solved exactly over the four coupled
    /// actuators (true sticking, no stiffness limit on the step). `> 0`:
    /// the smooth law `f = F_c tanh(q'/v_s)` with this velocity (m/s),
    /// integrated inside RK4 (its rate `F_c / (v_s m)` bounds the step).
    pub coulomb_velocity: f64,
    /// End-stop spring beyond q_min / q_max, N/m.
    pub endstop_stiffness: f64,
    /// End-stop damper (acts only while penetrating, never pulls), N s/m.
    pub endstop_damping: f64,
    /// Stroke limits the end stops sit at, m.
    pub q_min: [f64; 4],
    pub q_max: [f64; 4],
}

impl Drives {
    /// The physically argued defaults of the real robot's drives (README).
    pub fn real_robot(q_min: [f64; 4], q_max: [f64; 4]) -> Drives {
        let n = transmission_ratio();
        let mut drive = [Drive {
            mass: 0.0,
            damping: 0.0,
            coulomb: 0.0,
            breakaway: 0.0,
        }; 4];
        for (d, ni) in drive.iter_mut().zip(n) {
            d.mass = MOTOR_SHAFT_INERTIA * ni * ni;
            d.damping = SCREW_VISCOUS;
            d.coulomb = MOTOR_SIDE_DRAG_TORQUE * ni;
        }
        Drives {
            drive,
            coulomb_velocity: 0.0,
            endstop_stiffness: 2e6,
            endstop_damping: 2e3,
            q_min,
            q_max,
        }
    }

    /// No drive at all: the bare rigid body (end stops kept at the limits
    /// but with zero stiffness, so they do nothing).
    pub fn bare(q_min: [f64; 4], q_max: [f64; 4]) -> Drives {
        Drives {
            drive: [Drive {
                mass: 0.0,
                damping: 0.0,
                coulomb: 0.0,
                breakaway: 0.0,
            }; 4],
            coulomb_velocity: 0.0,
            endstop_stiffness: 0.0,
            endstop_damping: 0.0,
            q_min,
            q_max,
        }
    }

    /// Reject values no drive can have, naming the field.
    pub fn validate(&self) -> Result<(), PlantError> {
        for (i, d) in self.drive.iter().enumerate() {
            check_nonneg(&format!("actuator_mass{}", i + 1), d.mass)?;
            check_nonneg(&format!("actuator_damping{}", i + 1), d.damping)?;
            check_nonneg(&format!("actuator_coulomb{}", i + 1), d.coulomb)?;
            check_nonneg(&format!("actuator_breakaway{}", i + 1), d.breakaway)?;
            if !(self.q_min[i].is_finite()
                && self.q_max[i].is_finite()
                && self.q_min[i] < self.q_max[i])
            {
                return Err(PlantError::InvalidParameter {
                    name: format!("q_min{0}/q_max{0}", i + 1),
                    value: self.q_min[i],
                    reason: "stroke limits must be finite with q_min < q_max",
                });
            }
        }
        if !(self.coulomb_velocity.is_finite() && self.coulomb_velocity >= 0.0) {
            return Err(PlantError::InvalidParameter {
                name: "coulomb_velocity".into(),
                value: self.coulomb_velocity,
                reason: "must be finite and >= 0 (0 selects stick-slip)",
            });
        }
        check_nonneg("endstop_stiffness", self.endstop_stiffness)?;
        check_nonneg("endstop_damping", self.endstop_damping)?;
        Ok(())
    }

    /// Whether Coulomb friction is the smooth tanh law (else stick-slip).
    #[inline]
    pub fn smooth_coulomb(&self) -> bool {
        self.coulomb_velocity > 0.0
    }

    /// Largest rate (1/s) of the drive-local stiff terms: viscous `b/m`,
    /// smoothed Coulomb `F_c/(v_s m)` (tanh model only), end stop `sqrt(k/m)` and `c/m`. Only
    /// drives with a reflected mass count; the rigid body adds mass, so this
    /// bounds the true rate from above.
    pub fn stiff_rate(&self) -> f64 {
        let mut r: f64 = 0.0;
        for d in &self.drive {
            if d.mass > 0.0 {
                if self.smooth_coulomb() {
                    r = r.max(d.coulomb / (self.coulomb_velocity * d.mass));
                }
                r = r
                    .max(d.damping / d.mass)
                    .max((self.endstop_stiffness / d.mass).sqrt())
                    .max(self.endstop_damping / d.mass);
            }
        }
        r
    }

    /// Forces of the drives on actuator `i` at length `q` and rate `qd`
    /// (Coulomb friction only in the smooth model; stick-slip acts as an
    /// impulse after each step, see `motion::friction_impulse`).
    #[inline]
    pub fn forces(&self, i: usize, q: f64, qd: f64) -> DriveForce {
        let d = &self.drive[i];
        let viscous = d.damping * qd;
        let coulomb = if d.coulomb > 0.0 && self.smooth_coulomb() {
            d.coulomb * (qd / self.coulomb_velocity).tanh()
        } else {
            0.0
        };
        let k = self.endstop_stiffness;
        let c = self.endstop_damping;
        let (stop, stop_spring, stop_energy) = if q < self.q_min[i] {
            let pen = self.q_min[i] - q;
            ((k * pen - c * qd).max(0.0), k * pen, 0.5 * k * pen * pen)
        } else if q > self.q_max[i] {
            let pen = q - self.q_max[i];
            (-(k * pen + c * qd).max(0.0), -k * pen, 0.5 * k * pen * pen)
        } else {
            (0.0, 0.0, 0.0)
        };
        DriveForce {
            friction: viscous + coulomb,
            stop,
            stop_spring,
            stop_energy,
        }
    }
}

/// The drive forces on one actuator, N, positive along +q.
#[derive(Debug, Clone, Copy, Default)]
pub struct DriveForce {
    /// Viscous + Coulomb friction, opposing q' (subtracted from tau).
    pub friction: f64,
    /// End-stop force, added to tau.
    pub stop: f64,
    /// Its conservative (spring) part; `stop - stop_spring` dissipates.
    pub stop_spring: f64,
    /// Energy stored in the end-stop spring, J.
    pub stop_energy: f64,
}

impl DriveForce {
    /// Power the drive dissipates at rate `qd`, W (>= 0).
    #[inline]
    pub fn dissipation(&self, qd: f64) -> f64 {
        self.friction * qd - (self.stop - self.stop_spring) * qd
    }
}

fn check_nonneg(name: &str, v: f64) -> Result<(), PlantError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(PlantError::InvalidParameter {
            name: name.into(),
            value: v,
            reason: "must be finite and >= 0",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const QMIN: [f64; 4] = [0.6537, 0.6474, 0.6502, 0.549];
    const QMAX: [f64; 4] = [0.9337, 0.9274, 0.9302, 0.829];

    #[test]
    fn defaults_follow_the_drive_chain() {
        let d = Drives::real_robot(QMIN, QMAX);
        let n = transmission_ratio();
        // Lead 10 mm per motor turn on limbs 1-3, 1.1625 mm on limb 4.
        assert!((2.0 * std::f64::consts::PI / n[0] - 0.01).abs() < 1e-12);
        assert!((2.0 * std::f64::consts::PI / n[3] - 0.0011625).abs() < 1e-12);
        // Limb 4's ratio is 8.6x (the N/V constants say 8.67x).
        assert!((n[3] / n[0] - 8.602).abs() < 1e-3);
        assert!((d.drive[0].mass - 5.92).abs() < 0.01, "{}", d.drive[0].mass);
        assert!((d.drive[3].mass - 438.2).abs() < 0.1, "{}", d.drive[3].mass);
        // Coulomb about 7.5 % of the saturation force (270 N / 2343 N).
        assert!((d.drive[0].coulomb / 270.4 - 0.075).abs() < 0.002);
        assert!((d.drive[3].coulomb / 2343.4 - 0.075).abs() < 0.002);
        d.validate().unwrap();
    }

    #[test]
    fn friction_opposes_motion_and_end_stops_push_back() {
        let mut d = Drives::real_robot(QMIN, QMAX);
        d.coulomb_velocity = 1e-3;
        let f = d.forces(0, 0.8, 0.01);
        assert!(f.friction > 0.0 && f.stop == 0.0);
        let f = d.forces(0, 0.8, -0.01);
        assert!(f.friction < 0.0);
        let below = d.forces(0, QMIN[0] - 1e-3, 0.0);
        assert!((below.stop - 2e3).abs() < 1e-9 && below.stop_energy > 0.0);
        let above = d.forces(0, QMAX[0] + 1e-3, 0.0);
        assert!((above.stop + 2e3).abs() < 1e-9);
        // Leaving the stop fast: the damper may not pull the actuator back in.
        let leaving = d.forces(0, QMIN[0] - 1e-4, 10.0);
        assert_eq!(leaving.stop, 0.0);
        assert!(leaving.dissipation(10.0) >= 0.0);
    }

    #[test]
    fn bad_values_are_named() {
        let mut d = Drives::real_robot(QMIN, QMAX);
        d.drive[2].damping = -1.0;
        let e = d.validate().unwrap_err().to_string();
        assert!(e.contains("actuator_damping3"), "{e}");
    }
}
