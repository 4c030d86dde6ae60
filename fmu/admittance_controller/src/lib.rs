//! The `AdmittanceController` FMU: adapts `controller::Controller` to the
//! FMI export layer. Variables: [`table`].
//!
//! Timing: one control cycle at every `start + k * t_s` inside a
//! communication step `[t, t + h)` (several for a long step, none for a
//! short one: the outputs hold). A cycle samples the inputs as set before
//! the step, so outputs have no direct feedthrough (`dependencies=""`).

pub mod reference;
pub use admittance_controller_table as table;

use crate::table as t;
use controller::robot::{Limits, RParam, Robot};
use controller::{
    AdmittanceModel, AntiChatter, AntiChatterMode, Branch, Candidate, Controller, ControllerMemory,
    EndEffector, ExtPinGate, Inputs, Outputs, ParamError, Params, StepError, Tunable,
    WrenchConditioning,
};
use fmu_export::sample_clock::SampleClock;
use fmu_export::{Model, StateError, StateFields, Values};
use model_description::FmuDescription;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ControllerFmuError {
    #[error("invalid parameter: {0}")]
    Param(#[from] ParamError),
    #[error("anti_chatter = {0} is not one of 0 (off), 1 (hysteresis), 2 (dwell)")]
    AntiChatterCode(i32),
    #[error("anti_chatter_dwell = {0} is not a positive number of cycles")]
    Dwell(i32),
    #[error("the outputs at initialization: {0}")]
    Prime(StepError),
    #[error("control cycle at t = {t}: {source}")]
    Step { t: f64, source: StepError },
}

/// The controller, its sample clock and the last value of the tare input
/// (a rising edge takes the tare).
#[derive(Clone, Debug)]
pub struct AdmittanceControllerFmu {
    controller: Controller,
    clock: SampleClock,
    tare_input: bool,
}

/// Structural and tunable parameters from the value store.
pub fn params_from(values: &Values) -> Result<Params, ControllerFmuError> {
    let geometry = RParam::from_array(values.reals(t::GEOMETRY_VRS));
    let limits = Limits {
        q_min: values.reals(t::Q_MIN_VRS),
        q_max: values.reals(t::Q_MAX_VRS),
        spherical_max: values.real(t::SPHERICAL_MAX),
        universal_max: values.real(t::UNIVERSAL_MAX),
    };
    Ok(Params {
        robot: Robot::new(geometry, limits),
        t_s: values.real(t::T_S),
        tunable: tunable_from(values)?,
    })
}

/// The tunable parameters from the value store.
pub fn tunable_from(values: &Values) -> Result<Tunable, ControllerFmuError> {
    let code = values.integer(t::ANTI_CHATTER);
    let dwell = values.integer(t::ANTI_CHATTER_DWELL);
    let mut selected_axes = [true; 4];
    for (sel, vr) in selected_axes.iter_mut().zip(t::SELECTED_VRS) {
        *sel = values.boolean(vr);
    }
    Ok(Tunable {
        admittance: AdmittanceModel {
            m: values.reals(t::M_VRS),
            c: values.reals(t::C_VRS),
            k: values.reals(t::K_VRS),
        },
        dead_zone: values.reals(t::DEAD_ZONE_VRS),
        avoidance: values.boolean(t::AVOIDANCE),
        v_d: values.real(t::V_D),
        omega_lim_deg: values.real(t::OMEGA_LIM),
        ext_pin_gate: if values.boolean(t::GATE_ON_OMEGA_C) {
            ExtPinGate::OmegaAAndC
        } else {
            ExtPinGate::Published
        },
        kp: values.reals(t::KP_VRS),
        kd: values.reals(t::KD_VRS),
        derivative_filter_time: values.real(t::DERIVATIVE_FILTER_TIME),
        force_per_volt: values.reals(t::NV_VRS),
        u_max: values.real(t::U_MAX),
        wrench: WrenchConditioning {
            cutoff_hz: values.reals(t::WRENCH_CUTOFF_VRS),
            bias: values.reals(t::FT_BIAS_VRS),
            end_effector: EndEffector {
                mass: values.real(t::EE_MASS),
                com: values.reals(t::EE_COM_VRS),
                sensor_origin: values.reals(t::FT_ORIGIN_VRS),
                sensor_rpy: values.reals(t::FT_ANGLE_VRS),
            },
            force_limit: values.real(t::WRENCH_LIMIT_FORCE),
            moment_limit: values.real(t::WRENCH_LIMIT_MOMENT),
        },
        selected_axes,
        anti_chatter: AntiChatter {
            mode: AntiChatterMode::from_code(code)
                .ok_or(ControllerFmuError::AntiChatterCode(code))?,
            band_deg: values.real(t::ANTI_CHATTER_BAND),
            dwell_cycles: u32::try_from(dwell).map_err(|_| ControllerFmuError::Dwell(dwell))?,
        },
    })
}

/// The inputs of one cycle from the value store.
pub fn inputs_from(values: &Values) -> Inputs {
    Inputs {
        x_r: values.reals(t::X_R_VRS),
        f_r: values.reals(t::F_R_VRS),
        f_c: values.reals(t::F_C_VRS),
        x_c: values.reals(t::X_C_VRS),
        q_c: values.reals(t::Q_C_VRS),
    }
}

/// Write a cycle's outputs to the value store.
pub fn write_outputs(values: &mut Values, o: &Outputs) {
    values.set_reals(t::X_A_VRS, o.x_a);
    values.set_reals(t::Q_A_VRS, o.q_a);
    values.set_reals(t::Q_D_VRS, o.q_d);
    values.set_reals(t::TAU_VRS, o.tau);
    values.set_reals(t::TAU_G_VRS, o.tau_g);
    values.set_reals(t::U_VRS, o.u);
    values.set_real(t::MIN_OMEGA_A, o.min_omega_a);
    values.set_real(t::MIN_OMEGA_C, o.min_omega_c);
    values.set_reals(t::OMEGA_C_VRS, o.omega_c);
    values.set_integer(t::MIN_PAIR_C, i32::from(o.min_pair_c));
    values.set_integer(t::MIN_PAIR_A, i32::from(o.min_pair_a));
    values.set_boolean(t::EXT_PIN, o.ext_pin);
    for (vr, d) in t::D_IOTA_VRS.into_iter().zip(o.d_iota) {
        values.set_integer(vr, d);
    }
    values.set_boolean(t::U_SATURATED, o.status.u_saturated);
    values.set_reals(t::F_COND_VRS, o.f_conditioned);
    values.set_boolean(t::WRENCH_SATURATED, o.status.wrench_saturated);
    values.set_integer(t::CYCLES, i32::try_from(o.cycle).unwrap_or(i32::MAX));
}

impl Model for AdmittanceControllerFmu {
    type Error = ControllerFmuError;

    fn description() -> FmuDescription {
        t::description()
    }

    /// Builds the controller and shows the cycle at the start time computed
    /// from the start inputs (not committed: the first doStep runs it with
    /// the inputs as they are then), so every output is a controller state
    /// from initialization on.
    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, ControllerFmuError> {
        let mut fmu = AdmittanceControllerFmu::new(values, start_time)?;
        // A tare asked for at initialization is taken by the first cycle
        // (and shown by the outputs at initialization).
        fmu.tare_input = values.boolean(t::FT_TARE);
        if fmu.tare_input {
            fmu.controller.tare();
        }
        fmu.controller
            .prime(&inputs_from(values))
            .map_err(ControllerFmuError::Prime)?;
        write_outputs(values, fmu.controller.outputs());
        Ok(fmu)
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), ControllerFmuError> {
        let end = t + h;
        if self.clock.next_before(end).is_none() {
            return Ok(());
        }
        let inputs = inputs_from(values);
        let tare = values.boolean(t::FT_TARE);
        if tare && !self.tare_input {
            self.controller.tare();
        }
        self.tare_input = tare;
        while let Some(time) = self.clock.next_before(end) {
            self.controller
                .step(&inputs)
                .map_err(|source| ControllerFmuError::Step { t: time, source })?;
            self.clock.advance();
        }
        write_outputs(values, self.controller.outputs());
        Ok(())
    }

    fn tunables_changed(&mut self, values: &Values) -> Result<(), ControllerFmuError> {
        Ok(self.controller.set_tunable(tunable_from(values)?)?)
    }

    fn snapshot(&self) -> Option<Self> {
        Some(self.clone())
    }

    fn rebuild(values: &Values, start_time: f64) -> Option<Result<Self, ControllerFmuError>> {
        Some(AdmittanceControllerFmu::new(values, start_time))
    }

    fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
        self.clock.state_fields("clock.next", f)?;
        f.bool("tare_input", &mut self.tare_input)?;
        let mut m = self.controller.memory();
        memory_fields(f, &mut m)?;
        if f.is_reading() {
            self.controller.restore_memory(m);
        }
        Ok(())
    }
}

impl AdmittanceControllerFmu {
    /// The controller at rest from the parameters, before its first cycle.
    fn new(values: &Values, start_time: f64) -> Result<Self, ControllerFmuError> {
        let params = params_from(values)?;
        let t_s = params.t_s;
        Ok(AdmittanceControllerFmu {
            controller: Controller::new(params)?,
            clock: SampleClock::new(start_time, t_s),
            tare_input: false,
        })
    }
}

/// An enum by its position in `all`: stored as that index.
fn enum_field<T: Copy + PartialEq>(
    f: &mut StateFields,
    name: &'static str,
    x: &mut T,
    all: &[T],
) -> Result<(), StateError> {
    let mut i = all.iter().position(|v| v == x).unwrap_or(0);
    f.index(name, &mut i, all.len())?;
    *x = all[i];
    Ok(())
}

const BRANCHES: [Branch; 5] = [
    Branch::Disabled,
    Branch::Idle,
    Branch::Avoiding,
    Branch::Returning,
    Branch::NoMeasuredPose,
];

/// A candidate's kind (the position of its variant) and its Omega (0 unless feasible).
fn candidate_field(f: &mut StateFields, c: &mut Candidate) -> Result<(), StateError> {
    let mut kind = match c {
        Candidate::Unused => 0,
        Candidate::ActuatorLimit => 1,
        Candidate::FkFailed => 2,
        Candidate::JointLimit => 3,
        Candidate::Feasible { .. } => 4,
    };
    let mut omega = c.v_omega();
    f.index("outputs.avoidance.candidate", &mut kind, 5)?;
    f.f64("outputs.avoidance.candidate.omega", &mut omega)?;
    *c = match kind {
        0 => Candidate::Unused,
        1 => Candidate::ActuatorLimit,
        2 => Candidate::FkFailed,
        3 => Candidate::JointLimit,
        _ => Candidate::Feasible { omega },
    };
    Ok(())
}

/// An optional index below `bound`, stored as a flag and the index.
fn option_index(
    f: &mut StateFields,
    name: &'static str,
    x: &mut Option<usize>,
    bound: usize,
) -> Result<(), StateError> {
    let mut some = x.is_some();
    let mut i = x.unwrap_or(0);
    f.bool(name, &mut some)?;
    f.index(name, &mut i, bound)?;
    *x = some.then_some(i);
    Ok(())
}

/// The controller's memory, every field in a fixed order (see `StateFields`).
fn memory_fields(f: &mut StateFields, m: &mut ControllerMemory) -> Result<(), StateError> {
    for x in m.admittance.iter_mut() {
        f.f64s("admittance.state", x)?;
    }
    let l = &mut m.loop_state;
    f.u64("loop.cycle", &mut l.cycle)?;
    f.i32s("loop.d_iota", &mut l.d_iota)?;
    f.u32("loop.cycles_since_avoiding", &mut l.cycles_since_avoiding)?;
    f.option_f64s("loop.pd.prev_error", &mut l.pd.prev_error)?;
    f.f64s("loop.pd.derivative", &mut l.pd.derivative)?;
    f.option_f64s("loop.last_tau_g", &mut l.last_tau_g)?;
    f.option_f64s("loop.last_q_a", &mut l.last_q_a)?;
    f.f64s("loop.last_omega_c.omega", &mut l.last_omega_c.omega)?;
    f.f64("loop.last_omega_c.min", &mut l.last_omega_c.min)?;
    f.u8("loop.last_omega_c.pair", &mut l.last_omega_c.pair)?;
    f.option_f64s("loop.wrench.filtered", &mut l.wrench.filtered)?;
    f.f64s("loop.wrench.tare", &mut l.wrench.tare)?;
    f.bool("tare_pending", &mut m.tare_pending)?;
    outputs_fields(f, &mut m.outputs)
}

fn outputs_fields(f: &mut StateFields, o: &mut Outputs) -> Result<(), StateError> {
    for (name, v) in [
        ("outputs.x_a", &mut o.x_a),
        ("outputs.delta_x", &mut o.delta_x),
        ("outputs.f_conditioned", &mut o.f_conditioned),
        ("outputs.q_a", &mut o.q_a),
        ("outputs.q_d", &mut o.q_d),
        ("outputs.tau", &mut o.tau),
        ("outputs.tau_g", &mut o.tau_g),
        ("outputs.u", &mut o.u),
    ] {
        f.f64s(name, v)?;
    }
    f.f64s("outputs.omega_a", &mut o.omega_a)?;
    f.f64s("outputs.omega_c", &mut o.omega_c)?;
    f.f64("outputs.min_omega_a", &mut o.min_omega_a)?;
    f.f64("outputs.min_omega_c", &mut o.min_omega_c)?;
    f.u8("outputs.min_pair_a", &mut o.min_pair_a)?;
    f.u8("outputs.min_pair_c", &mut o.min_pair_c)?;
    f.bool("outputs.ext_pin", &mut o.ext_pin)?;
    f.i32s("outputs.d_iota", &mut o.d_iota)?;
    let a = &mut o.avoidance;
    enum_field(f, "outputs.avoidance.branch", &mut a.branch, &BRANCHES)?;
    let mut has_pair = a.pair.is_some();
    let mut pair = a.pair.map_or([0; 2], |p| p.map(|i| i as u64));
    f.bool("outputs.avoidance.pair", &mut has_pair)?;
    f.u64s("outputs.avoidance.pair", &mut pair)?;
    a.pair = has_pair.then_some(pair.map(|i| i as usize));
    for column in a.columns.iter_mut() {
        f.i32s("outputs.avoidance.columns", column)?;
    }
    for c in a.candidates.iter_mut() {
        candidate_field(f, c)?;
    }
    let slots = a.candidates.len();
    f.index(
        "outputs.avoidance.n_candidates",
        &mut a.n_candidates,
        slots + 1,
    )?;
    option_index(f, "outputs.avoidance.chosen", &mut a.chosen, slots)?;
    let st = &mut o.status;
    for (name, b) in [
        ("outputs.status.x_a_invalid", &mut st.x_a_invalid),
        ("outputs.status.x_c_invalid", &mut st.x_c_invalid),
        (
            "outputs.status.q_a_outside_limits",
            &mut st.q_a_outside_limits,
        ),
        ("outputs.status.gravity_fallback", &mut st.gravity_fallback),
        ("outputs.status.u_saturated", &mut st.u_saturated),
        ("outputs.status.wrench_saturated", &mut st.wrench_saturated),
        ("outputs.status.tared", &mut st.tared),
    ] {
        f.bool(name, b)?;
    }
    f.u64("outputs.cycle", &mut o.cycle)
}
