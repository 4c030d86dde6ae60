//! The `PatientLeg` FMU: adapts `plant::PatientLeg` to the FMI export layer.
//! Variables: [`table`].
//!
//! The limb's wrench is a function of time, pose and velocity. The export
//! layer updates outputs in `doStep` only, so a `doStep(t, h)` writes the
//! wrench at `t + h` from the pose and velocity set before it (in a
//! co-simulation with a 1 ms step, the passive forces lag the pose by one
//! step; with the default leg that is far inside its time constants).

pub mod reference;
pub use patient_leg_table as table;

use crate::table as t;
use fmu_export::{Model, StateError, StateFields, Values};
use model_description::FmuDescription;
use plant::robot::{Pose, Vector4};
use plant::{Effort, LegParams, PatientLeg, PlantError, Push};

/// Leg parameters from the value store.
pub fn params_from(values: &Values) -> Result<LegParams, PlantError> {
    let count = values.integer(t::PUSH_COUNT);
    if !(0..=t::PUSH_SLOTS as i32).contains(&count) {
        return Err(PlantError::InvalidParameter {
            name: "push_count".into(),
            value: f64::from(count),
            reason: "must be 0..4",
        });
    }
    let scale = values.real(t::EFFORT_SCALE);
    if !scale.is_finite() {
        return Err(PlantError::InvalidParameter {
            name: "effort_scale".into(),
            value: scale,
            reason: "must be finite",
        });
    }
    let pushes = t::PUSH_VRS[..count as usize]
        .iter()
        .map(|vrs| {
            let v = values.reals(*vrs);
            Push {
                start: v[0],
                rise: v[1],
                hold: v[2],
                fall: v[3],
                amplitude: Vector4::new(v[4], v[5], v[6], v[7]) * scale,
            }
        })
        .collect();
    Ok(LegParams {
        rest: values.reals(t::REST_VRS).into(),
        stiffness: values.reals(t::STIFFNESS_VRS).into(),
        damping: values.reals(t::DAMPING_VRS).into(),
        mass: values.real(t::LEG_MASS),
        com: [values.real(t::COM_X), values.real(t::COM_Z)],
        effort: Effort::Pushes(pushes),
    })
}

/// The leg and the time since the start.
#[derive(Clone, Debug)]
pub struct PatientLegFmu {
    leg: PatientLeg,
    start_time: f64,
}

impl PatientLegFmu {
    fn new(values: &Values, start_time: f64) -> Result<Self, PlantError> {
        Ok(PatientLegFmu {
            leg: PatientLeg::new(params_from(values)?)?,
            start_time,
        })
    }

    fn write_outputs(&self, values: &mut Values, time: f64) -> Result<(), PlantError> {
        const NAMES: [&str; 8] = [
            "x",
            "z",
            "theta",
            "psi",
            "x_dot",
            "z_dot",
            "theta_dot",
            "psi_dot",
        ];
        let x: Pose = values.reals(t::X_VRS).into();
        let xd: Pose = values.reals(t::XD_VRS).into();
        for (i, v) in x.iter().chain(xd.iter()).enumerate() {
            if !v.is_finite() {
                return Err(PlantError::NonFiniteInput {
                    name: NAMES[i],
                    value: *v,
                });
            }
        }
        let parts = self.leg.parts(time - self.start_time, &x, &xd);
        let f = parts.total();
        values.set_reals(t::F_EXT_VRS, [f[0], f[1], f[2], f[3]]);
        values.set_real(t::MZ_VOLUNTARY, parts.effort[3]);
        Ok(())
    }
}

impl Model for PatientLegFmu {
    type Error = PlantError;

    fn description() -> FmuDescription {
        t::description()
    }

    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, PlantError> {
        let fmu = PatientLegFmu::new(values, start_time)?;
        fmu.write_outputs(values, start_time)?;
        Ok(fmu)
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), PlantError> {
        self.write_outputs(values, t + h)
    }

    fn snapshot(&self) -> Option<Self> {
        Some(self.clone())
    }

    fn rebuild(values: &Values, start_time: f64) -> Option<Result<Self, PlantError>> {
        Some(PatientLegFmu::new(values, start_time))
    }

    /// The leg is a function of time, pose and velocity: its parameters
    /// (rebuilt from the value store) and the start time are all it has.
    fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
        f.f64("start_time", &mut self.start_time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_defaults_are_the_patient() {
        let values = Values::from_description(&t::description());
        assert_eq!(params_from(&values).unwrap(), LegParams::patient());
    }

    #[test]
    fn a_bad_push_count_is_named() {
        let mut values = Values::from_description(&t::description());
        values.set_integer(t::PUSH_COUNT, 7);
        let e = params_from(&values).unwrap_err().to_string();
        assert!(e.contains("push_count"), "{e}");
    }
}
