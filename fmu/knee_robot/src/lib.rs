//! The `KneeRobot` FMU: adapts `plant::KneeRobot` to the FMI export layer.
//! Variables: [`table`].
//!
//! A `doStep(t, h)` holds the inputs set before it (tau, the limb's wrench)
//! over `[t, t + h)`, integrates with the internal step, and writes the
//! outputs at `t + h`; no output depends on an input of the same instant.

pub mod reference;
pub use knee_robot_table as table;

use crate::table as t;
use fmu_export::{Model, Values};
use model_description::FmuDescription;
use plant::robot::{Limits, RParam, Robot};
use plant::{Drive, Drives, KneeRobot, KneeRobotParams, PlantError, SensorParams};

/// Plant parameters from the value store.
pub fn params_from(values: &Values) -> KneeRobotParams {
    let geometry = RParam::from_array(values.reals(t::GEOMETRY_VRS));
    let q_min = values.reals(t::Q_MIN_VRS);
    let q_max = values.reals(t::Q_MAX_VRS);
    // The plant has no passive-joint stops: the spherical and universal
    // limits only matter to the controller's feasibility check.
    let limits = Limits {
        q_min,
        q_max,
        ..Limits::PAPER
    };
    let (m, b, c, s) = (
        values.reals(t::MASS_VRS),
        values.reals(t::DAMPING_VRS),
        values.reals(t::COULOMB_VRS),
        values.reals(t::BREAKAWAY_VRS),
    );
    let drives = Drives {
        drive: [0, 1, 2, 3].map(|i| Drive {
            mass: m[i],
            damping: b[i],
            coulomb: c[i],
            breakaway: s[i],
        }),
        coulomb_velocity: values.real(t::COULOMB_VELOCITY),
        endstop_stiffness: values.real(t::ENDSTOP_STIFFNESS),
        endstop_damping: values.real(t::ENDSTOP_DAMPING),
        q_min,
        q_max,
    };
    let sensors = SensorParams {
        noise_enabled: values.boolean(t::NOISE_ENABLED),
        noise_seed: values.integer(t::NOISE_SEED) as i64 as u64,
        encoder_quantization: values.boolean(t::ENCODER_QUANTIZATION),
        encoder_resolution: values.reals(t::ENCODER_RES_VRS),
        mocap_rate: values.real(t::MOCAP_RATE),
        mocap_latency: values.real(t::MOCAP_LATENCY),
        mocap_noise_position: values.real(t::MOCAP_NOISE_POSITION),
        mocap_noise_angle: values.real(t::MOCAP_NOISE_ANGLE),
        ft_quantization: values.boolean(t::FT_QUANTIZATION),
        ft_resolution: values.reals(t::FT_RES_VRS),
        ft_noise: values.reals(t::FT_NOISE_VRS),
        ft_tare: values.boolean(t::FT_TARE),
    };
    KneeRobotParams {
        robot: Robot::new(geometry, limits),
        drives,
        start: values.reals(t::START_VRS).into(),
        integration_step: values.real(t::INTEGRATION_STEP),
        sensors,
    }
}

fn v4(v: &plant::robot::Vector4<f64>) -> [f64; 4] {
    [v[0], v[1], v[2], v[3]]
}

/// Write the plant's outputs (and energy terms) to the value store.
pub fn write_outputs(
    values: &mut Values,
    plant: &KneeRobot,
    energy: bool,
) -> Result<(), PlantError> {
    let o = plant.outputs();
    values.set_reals(t::X_VRS, v4(&o.x));
    values.set_reals(t::XD_VRS, v4(&o.xd));
    values.set_reals(t::Q_VRS, v4(&o.q));
    values.set_reals(t::Q_C_VRS, v4(&o.q_c));
    values.set_reals(t::X_C_VRS, v4(&o.x_c));
    values.set_reals(t::F_C_VRS, v4(&o.f_c));
    values.set_real(t::MIN_OMEGA, o.min_omega);
    values.set_real(t::DET_J, o.det_j);
    let s = plant.state();
    values.set_real(t::E_DISSIPATED, s.dissipated);
    values.set_real(t::W_IN, s.work_in);
    if energy {
        let e = plant.energy()?;
        values.set_real(t::E_KINETIC, e.kinetic);
        values.set_real(t::E_POTENTIAL, e.potential + e.endstop);
    }
    Ok(())
}

/// The plant of the FMU.
#[derive(Clone, Debug)]
pub struct KneeRobotFmu {
    plant: KneeRobot,
    energy_outputs: bool,
}

impl KneeRobotFmu {
    fn read_inputs(&mut self, values: &Values) -> Result<(), PlantError> {
        self.plant.set_inputs(
            values.reals(t::TAU_VRS).into(),
            values.reals(t::F_EXT_VRS).into(),
        )
    }
}

impl Model for KneeRobotFmu {
    type Error = PlantError;

    fn description() -> FmuDescription {
        t::description()
    }

    fn initialize(values: &mut Values, _start_time: f64) -> Result<Self, PlantError> {
        let plant = KneeRobot::new(params_from(values))?;
        let mut fmu = KneeRobotFmu {
            plant,
            energy_outputs: values.boolean(t::ENERGY_OUTPUTS),
        };
        fmu.read_inputs(values)?;
        fmu.plant.refresh_outputs()?;
        write_outputs(values, &fmu.plant, fmu.energy_outputs)?;
        Ok(fmu)
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), PlantError> {
        self.read_inputs(values)?;
        self.plant.do_step(h)?;
        write_outputs(values, &self.plant, self.energy_outputs)
    }

    fn snapshot(&self) -> Option<Self> {
        Some(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_defaults_are_the_libraries_defaults() {
        let values = Values::from_description(&t::description());
        let p = params_from(&values);
        let d = KneeRobotParams::default();
        assert_eq!(p.drives, d.drives);
        assert_eq!(p.sensors, d.sensors);
        assert_eq!(p.start, d.start);
        assert_eq!(p.integration_step, d.integration_step);
        assert_eq!(p.robot.geometry, d.robot.geometry);
    }
}
