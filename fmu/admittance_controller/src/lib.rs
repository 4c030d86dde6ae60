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
    AdmittanceModel, AntiChatter, AntiChatterMode, Controller, EndEffector, ExtPinGate, Inputs,
    Outputs, ParamError, Params, StepError, Tunable, WrenchConditioning,
};
use fmu_export::sample_clock::SampleClock;
use fmu_export::{Model, Values};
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
        let params = params_from(values)?;
        let t_s = params.t_s;
        let mut controller = Controller::new(params)?;
        // A tare asked for at initialization is taken by the first cycle
        // (and shown by the outputs at initialization).
        let tare_input = values.boolean(t::FT_TARE);
        if tare_input {
            controller.tare();
        }
        controller
            .prime(&inputs_from(values))
            .map_err(ControllerFmuError::Prime)?;
        write_outputs(values, controller.outputs());
        Ok(AdmittanceControllerFmu {
            controller,
            clock: SampleClock::new(start_time, t_s),
            tare_input,
        })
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
}
