//! The `KneeRobot` FMU: adapts `plant::KneeRobot` to the FMI export layer.
//! Variables: [`table`].
//!
//! A `doStep(t, h)` holds the inputs set before it (tau, the limb's wrench)
//! over `[t, t + h)`, integrates with the internal step, and writes the
//! outputs at `t + h`; no output depends on an input of the same instant.

pub mod reference;
pub use knee_robot_table as table;

use crate::table as t;
use fmu_export::{Model, StateError, StateFields, Values};
use model_description::FmuDescription;
use plant::robot::{Limits, RParam, Robot};
use plant::{
    Drive, Drives, KneeRobot, KneeRobotMemory, KneeRobotParams, Load, PlantError, SensorParams,
    State,
};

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
        let mut fmu = KneeRobotFmu::new(values)?;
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

    fn rebuild(values: &Values, _start_time: f64) -> Option<Result<Self, PlantError>> {
        Some(KneeRobotFmu::new(values))
    }

    fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
        let mut m = self.plant.memory();
        memory_fields(f, &mut m)?;
        if f.is_reading() {
            self.plant
                .restore_memory(&m)
                .map_err(|e| StateError::Rebuild {
                    message: e.to_string(),
                })?;
        }
        Ok(())
    }
}

fn mechanical_fields(f: &mut StateFields, prefix: Names, s: &mut State) -> Result<(), StateError> {
    f.f64s(prefix.x, s.x.as_mut_slice())?;
    f.f64s(prefix.xd, s.xd.as_mut_slice())?;
    f.f64(prefix.dissipated, &mut s.dissipated)?;
    f.f64(prefix.work_in, &mut s.work_in)
}

fn load_fields(f: &mut StateFields, prefix: Names, l: &mut Load) -> Result<(), StateError> {
    f.f64s(prefix.tau, l.tau.as_mut_slice())?;
    f.f64s(prefix.q_ext, l.q_ext.as_mut_slice())
}

/// Field names of a state and a load, for the plant's and its rest point's.
#[derive(Clone, Copy)]
struct Names {
    x: &'static str,
    xd: &'static str,
    dissipated: &'static str,
    work_in: &'static str,
    tau: &'static str,
    q_ext: &'static str,
}

const PLANT: Names = Names {
    x: "plant.state.x",
    xd: "plant.state.xd",
    dissipated: "plant.state.dissipated",
    work_in: "plant.state.work_in",
    tau: "plant.load.tau",
    q_ext: "plant.load.q_ext",
};

const REST: Names = Names {
    x: "plant.rest.state.x",
    xd: "plant.rest.state.xd",
    dissipated: "plant.rest.state.dissipated",
    work_in: "plant.rest.state.work_in",
    tau: "plant.rest.load.tau",
    q_ext: "plant.rest.load.q_ext",
};

fn rng_fields(
    f: &mut StateFields,
    (words, spare): (&'static str, &'static str),
    rng: &mut ([u64; 4], Option<f64>),
) -> Result<(), StateError> {
    f.u64s(words, &mut rng.0)?;
    f.option_f64(spare, &mut rng.1)
}

/// The plant's memory, every field in a fixed order (see `StateFields`).
fn memory_fields(f: &mut StateFields, m: &mut KneeRobotMemory) -> Result<(), StateError> {
    let mut has_rest = m.rest.is_some();
    let (mut rest_state, mut rest_load, mut rest_h) = m.rest.unwrap_or((m.state, Load::ZERO, 0.0));
    f.bool("plant.rest", &mut has_rest)?;
    mechanical_fields(f, REST, &mut rest_state)?;
    load_fields(f, REST, &mut rest_load)?;
    f.f64("plant.rest.h", &mut rest_h)?;
    m.rest = has_rest.then_some((rest_state, rest_load, rest_h));
    f.u64s("plant.steps", &mut m.steps)?;
    f.bool("plant.kinematics_valid", &mut m.kinematics_valid)?;
    mechanical_fields(f, PLANT, &mut m.state)?;
    f.bools("plant.held", &mut m.held)?;
    f.f64("plant.time", &mut m.time)?;
    load_fields(f, PLANT, &mut m.load)?;

    let mc = &mut m.mocap;
    rng_fields(f, ("mocap.rng", "mocap.rng.spare"), &mut mc.rng)?;
    f.u64("mocap.next_frame", &mut mc.next_frame)?;
    for (time, pose) in mc.queue.iter_mut() {
        f.f64("mocap.queue.time", time)?;
        f.f64s("mocap.queue.pose", pose.as_mut_slice())?;
    }
    let slots = mc.queue.len();
    f.index("mocap.head", &mut mc.head, slots)?;
    f.index("mocap.len", &mut mc.len, slots + 1)?;
    f.f64s("mocap.output", mc.output.as_mut_slice())?;
    f.f64("mocap.output_time", &mut mc.output_time)?;

    let mut bias = m.ft.bias.map(|b| [b[0], b[1], b[2], b[3]]);
    f.option_f64s("ft.bias", &mut bias)?;
    m.ft.bias = bias.map(plant::robot::Vector4::from);
    rng_fields(f, ("ft.rng", "ft.rng.spare"), &mut m.ft.rng)?;

    let o = &mut m.outputs;
    for (name, v) in [
        ("outputs.x", o.x.as_mut_slice()),
        ("outputs.xd", o.xd.as_mut_slice()),
        ("outputs.q", o.q.as_mut_slice()),
        ("outputs.q_c", o.q_c.as_mut_slice()),
        ("outputs.x_c", o.x_c.as_mut_slice()),
        ("outputs.f_c", o.f_c.as_mut_slice()),
    ] {
        f.f64s(name, v)?;
    }
    f.f64("outputs.min_omega", &mut o.min_omega)?;
    f.f64("outputs.det_j", &mut o.det_j)
}

impl KneeRobotFmu {
    /// At rest at the start pose, before any input is read.
    fn new(values: &Values) -> Result<KneeRobotFmu, PlantError> {
        Ok(KneeRobotFmu {
            plant: KneeRobot::new(params_from(values))?,
            energy_outputs: values.boolean(t::ENERGY_OUTPUTS),
        })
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
