//! The complemented admittance controller: one `step` per sample.
//!
//! Cycle order (all at sample instant `t_n`):
//! 1. reject non-finite inputs (outputs and state held);
//! 2. `X_a = X_r + DeltaX(t_n)`, the admittance state depending on earlier
//!    samples only (strictly proper model, exact ZOH);
//! 3. IK and Omega of `X_a`, Omega of `X_c`;
//! 4. Algorithm 1 (or the conventional `q_d = q_a`, `ext_pin = 1`);
//! 5. the wrench conditioning ([`crate::wrench`]): low-pass, bias (tare),
//!    end-effector weight at `X_c`, saturation check;
//!    `e_F = ext_pin · (F_r - deadzone(F_cond))` on the selected axes (0 on
//!    the others), held over the coming sample; while saturated the
//!    admittance holds instead;
//! 6. PD+G with gravity at `X_c`, volts with saturation;
//! 7. if every output is finite, commit the new state; otherwise report an
//!    error and hold the previous outputs.
//!
//! A cycle is a function of the committed state and the inputs only, so
//! [`Controller::prime`] can show the outputs of the coming cycle (the
//! FMU's values at initialization) without committing anything.

use robot::{DynamicsModel, Ik, Joints, OmegaReport, Pose, Robot};
use thiserror::Error;

use crate::admittance::{dead_zone, Admittance};
use crate::avoidance::{algorithm1, AvoidanceInput, AvoidanceReport, Branch};
use crate::inner_loop::{filter_coefficient, pd_g, volts, PdState};
use crate::params::{ParamError, Params, Tunable};
use crate::wrench::{Conditioner, ConditionerState};

/// The signals the controller samples each cycle (SI units, angles in rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Reference pose `X_r = [x_r, z_r, theta_r, psi_r]`.
    pub x_r: [f64; 4],
    /// Reference wrench `F_r = [Fx_r, Fz_r, My_r, Mz_r]`.
    pub f_r: [f64; 4],
    /// Measured wrench `F_c = [Fx_c, Fz_c, My_c, Mz_c]` (F/T sensor).
    pub f_c: [f64; 4],
    /// Measured pose `X_c = [x_c, z_c, theta_c, psi_c]` (motion capture).
    pub x_c: [f64; 4],
    /// Measured actuator lengths `[q1_c .. q4_c]` (encoders).
    pub q_c: [f64; 4],
}

/// The names of the inputs, in the order of the fields of [`Inputs`] and of
/// their components: the AdmittanceController FMU's input variables (its
/// table names them from here), the names a non-finite input is reported by.
pub const INPUT_NAMES: [[&str; 4]; 5] = [
    ["x_r", "z_r", "theta_r", "psi_r"],
    ["Fx_r", "Fz_r", "My_r", "Mz_r"],
    ["Fx_c", "Fz_c", "My_c", "Mz_c"],
    ["x_c", "z_c", "theta_c", "psi_c"],
    ["q1_c", "q2_c", "q3_c", "q4_c"],
];

/// Conditions of a completed cycle that the outputs alone do not show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Status {
    /// `X_a` has no inverse kinematics: `q_a` held at its last value and
    /// `minOmega_a` taken as 0 (singular), so `ext_pin = 0`.
    pub x_a_invalid: bool,
    /// `X_c` has no inverse kinematics: the Omega_c outputs are held, no
    /// avoidance branch runs (Δι held).
    pub x_c_invalid: bool,
    /// `q_a` lies outside the actuator limits (the published controller
    /// still commands it; the flag is for the safety layer).
    pub q_a_outside_limits: bool,
    /// `tau_g(X_c)` could not be computed (X_c invalid or det J ~ 0); the
    /// last valid gravity force (or `tau_g(X_a)`, or zero) was used.
    pub gravity_fallback: bool,
    /// At least one drive command was clipped to `±u_max`.
    pub u_saturated: bool,
    /// The conditioned wrench was beyond a saturation limit: the admittance
    /// held (`DeltaX` kept, its rate zero) instead of integrating.
    pub wrench_saturated: bool,
    /// This cycle captured the tare offset.
    pub tared: bool,
}

/// What one cycle produces; held until the next cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// `X_a = X_r + DeltaX`.
    pub x_a: [f64; 4],
    /// `DeltaX`, the admittance model's output.
    pub delta_x: [f64; 4],
    /// The measured wrench after conditioning (filter, bias, tare,
    /// end-effector weight), before the dead zone.
    pub f_conditioned: [f64; 4],
    /// IK of `X_a` (m).
    pub q_a: [f64; 4],
    /// The singularity-free joint reference `q_ind_d` (m).
    pub q_d: [f64; 4],
    /// PD+G actuator force command (N), before voltage saturation.
    pub tau: [f64; 4],
    /// The gravity term used in `tau` (N).
    pub tau_g: [f64; 4],
    /// Drive voltages `tau / (N/V)`, saturated at `±u_max` (V).
    pub u: [f64; 4],
    /// The six Omega_ij of `X_a` and `X_c` (deg), order of `M_pa`.
    pub omega_a: [f64; 6],
    pub omega_c: [f64; 6],
    pub min_omega_a: f64,
    pub min_omega_c: f64,
    /// Row of `M_pa` (1..6) behind the minimum; 0 before any valid pose.
    pub min_pair_a: u8,
    pub min_pair_c: u8,
    /// Admittance enabled (`true`) or gated off.
    pub ext_pin: bool,
    /// The integer deviation vector Δι.
    pub d_iota: [i32; 4],
    /// The avoidance's decision this cycle.
    pub avoidance: AvoidanceReport,
    pub status: Status,
    /// The number of the cycle these outputs come from (1 for the first
    /// after construction or reset; [`Controller::prime`] shows cycle 1
    /// before it is committed).
    pub cycle: u64,
}

/// Why a cycle was rejected (outputs and state are then unchanged).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum StepError {
    #[error("input {name} = {value} is not finite; previous outputs held")]
    NonFiniteInput { name: &'static str, value: f64 },
    #[error("output {name} came out non-finite (inputs too large?); previous outputs held")]
    NonFiniteOutput { name: &'static str },
}

/// Omega of the last valid `X_c`, held while `X_c` has no kinematics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OmegaHold {
    pub omega: [f64; 6],
    pub min: f64,
    pub pair: u8,
}

/// The loop's state from one cycle to the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopState {
    pub cycle: u64,
    pub d_iota: [i32; 4],
    pub cycles_since_avoiding: u32,
    pub pd: PdState,
    pub last_tau_g: Option<[f64; 4]>,
    pub last_q_a: Option<[f64; 4]>,
    pub last_omega_c: OmegaHold,
    pub wrench: ConditionerState,
}

/// Everything a controller carries from one cycle to the next besides its
/// parameters (from which the discretisation and filter coefficients
/// follow): what saving and restoring a controller mid-run needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerMemory {
    /// The admittance filter's state (DeltaX and its rate per axis).
    pub admittance: [[f64; 2]; 4],
    pub loop_state: LoopState,
    /// The outputs of the last cycle (held until the next).
    pub outputs: Outputs,
    /// A tare asked for and not yet taken.
    pub tare_pending: bool,
}

impl LoopState {
    const START: LoopState = LoopState {
        cycle: 0,
        d_iota: [0; 4],
        cycles_since_avoiding: u32::MAX,
        pd: PdState {
            prev_error: None,
            derivative: [0.0; 4],
        },
        last_tau_g: None,
        last_q_a: None,
        last_omega_c: OmegaHold {
            omega: [0.0; 6],
            min: 0.0,
            pair: 0,
        },
        wrench: ConditionerState {
            filtered: None,
            tare: [0.0; 4],
        },
    };
}

/// The complemented admittance controller.
#[derive(Clone, Debug)]
pub struct Controller {
    params: Params,
    /// The closed-form dynamics of `params.robot`, built once: the gravity
    /// term of every cycle, as the plant's equations of motion compute it.
    dynamics: DynamicsModel,
    admittance: Admittance,
    conditioner: Conditioner,
    filter_a: f64,
    state: LoopState,
    outputs: Outputs,
    tare_pending: bool,
}

fn pose(a: &[f64; 4]) -> Pose {
    Pose::new(a[0], a[1], a[2], a[3])
}

impl Controller {
    /// Validates `params` and builds a controller at rest (DeltaX = 0,
    /// Δι = 0, `ext_pin = 1`, outputs zero).
    pub fn new(params: Params) -> Result<Controller, ParamError> {
        params.validate()?;
        let admittance = Admittance::new(&params.tunable.admittance, params.t_s);
        let filter_a = filter_coefficient(params.t_s, params.tunable.derivative_filter_time);
        let conditioner = Conditioner::new(&params.tunable.wrench, params.t_s);
        let outputs = Outputs {
            ext_pin: true,
            ..Outputs::default()
        };
        Ok(Controller {
            dynamics: params.robot.dynamics_model(),
            params,
            admittance,
            conditioner,
            filter_a,
            state: LoopState::START,
            outputs,
            tare_pending: false,
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn robot(&self) -> &Robot {
        &self.params.robot
    }

    /// The outputs of the last completed cycle (held after a rejected one).
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// The admittance filter (state and discretisation).
    pub fn admittance(&self) -> &Admittance {
        &self.admittance
    }

    /// Changes the tunable parameters between steps. A new admittance model
    /// is re-discretised with the state kept (X_a stays continuous).
    /// Switching `avoidance` off clears Δι, so `q_d` returns to `q_a` at the
    /// next cycle (a jump of at most `v_d t_s |Δι|`).
    pub fn set_tunable(&mut self, tunable: Tunable) -> Result<(), ParamError> {
        tunable.validate()?;
        let old = self.params.tunable;
        if tunable.admittance != old.admittance {
            self.admittance
                .set_model(&tunable.admittance, self.params.t_s);
        }
        self.filter_a = filter_coefficient(self.params.t_s, tunable.derivative_filter_time);
        self.conditioner = Conditioner::new(&tunable.wrench, self.params.t_s);
        if !tunable.avoidance {
            self.state.d_iota = [0; 4];
        }
        self.params.tunable = tunable;
        Ok(())
    }

    /// Changes one tunable parameter by its name (`Kp4`, `wrench_cutoff_Mz`,
    /// `selected_axes`, ...; see [`Tunable::set_from_text`]) between steps.
    /// A refused value (unknown or structural name, bad text, out of range)
    /// changes nothing. Returns the value now in force, as text.
    pub fn set_parameter(&mut self, name: &str, text: &str) -> Result<String, ParamError> {
        if let Some(structural) = crate::names::structural(name) {
            return Err(ParamError::Structural { name: structural });
        }
        let mut tunable = self.params.tunable;
        tunable.set_from_text(name, text)?;
        self.set_tunable(tunable)?;
        Ok(self
            .params
            .tunable
            .value_text(name)
            .unwrap_or_else(|| text.to_string()))
    }

    /// Takes the tare at the next committed cycle: the offset that makes
    /// that cycle's conditioned wrench zero is kept until the next tare or
    /// a reset.
    pub fn tare(&mut self) {
        self.tare_pending = true;
    }

    /// What the controller carries from cycle to cycle (see [`ControllerMemory`]).
    pub fn memory(&self) -> ControllerMemory {
        ControllerMemory {
            admittance: self.admittance.state(),
            loop_state: self.state,
            outputs: self.outputs,
            tare_pending: self.tare_pending,
        }
    }

    /// Continue from `memory`, saved from a controller with the same
    /// parameters: the next cycles are those the saved controller would run.
    pub fn restore_memory(&mut self, memory: ControllerMemory) {
        self.admittance.set_state(memory.admittance);
        self.state = memory.loop_state;
        self.outputs = memory.outputs;
        self.tare_pending = memory.tare_pending;
    }

    /// Back to the state after construction (parameters kept).
    pub fn reset(&mut self) {
        self.admittance.reset();
        self.state = LoopState::START;
        self.tare_pending = false;
        self.outputs = Outputs {
            ext_pin: true,
            ..Outputs::default()
        };
    }

    /// The outputs the next cycle would produce from `inputs`, made the
    /// current outputs without committing anything: the state, and so the
    /// next [`Controller::step`], is as before. Used at initialization so the
    /// outputs are a real controller state (`X_a = X_r + DeltaX`, Omega of
    /// `X_c`, `q_a = IK(X_a)`, PD+G) before the first cycle runs; stepping
    /// with the same inputs then gives these outputs again.
    pub fn prime(&mut self, inputs: &Inputs) -> Result<&Outputs, StepError> {
        let (out, _, _) = self.cycle(inputs)?;
        self.outputs = out;
        Ok(&self.outputs)
    }

    /// One control cycle. Allocates nothing and never panics.
    pub fn step(&mut self, inputs: &Inputs) -> Result<&Outputs, StepError> {
        let (out, next, admittance) = self.cycle(inputs)?;
        self.admittance.set_state(admittance);
        self.state = next;
        self.outputs = out;
        self.tare_pending = false;
        Ok(&self.outputs)
    }

    /// One cycle from the committed state: its outputs, the loop state and
    /// the admittance state after it.
    fn cycle(&self, inputs: &Inputs) -> Result<(Outputs, LoopState, [[f64; 2]; 4]), StepError> {
        let fields = [
            &inputs.x_r,
            &inputs.f_r,
            &inputs.f_c,
            &inputs.x_c,
            &inputs.q_c,
        ];
        for (group, values) in fields.iter().enumerate() {
            for (i, &value) in values.iter().enumerate() {
                if !value.is_finite() {
                    return Err(StepError::NonFiniteInput {
                        name: INPUT_NAMES[group][i],
                        value,
                    });
                }
            }
        }

        let robot = &self.params.robot;
        let tun = &self.params.tunable;
        let mut out = Outputs {
            cycle: self.state.cycle + 1,
            ..Outputs::default()
        };

        // First layer: X_a from the admittance state at t_n.
        let delta_x = self.admittance.delta_x();
        for i in 0..4 {
            out.delta_x[i] = delta_x[i];
            out.x_a[i] = inputs.x_r[i] + delta_x[i];
        }
        let x_a = pose(&out.x_a);
        let x_c = pose(&inputs.x_c);

        // Kinematics of X_a.
        let ik_a: Option<Ik> = robot.ik(&x_a).ok();
        let q_a = match &ik_a {
            Some(ik) => {
                out.q_a = ik.q.to_array();
                let rep = robot.omega_from_ik(&x_a, ik);
                out.omega_a = rep.omega;
                out.min_omega_a = rep.min;
                out.min_pair_a = rep.min_pair as u8;
                out.status.q_a_outside_limits = robot.check_limits(&x_a, ik).is_err();
                ik.q
            }
            None => {
                // Hold the last valid q_a; before any, hold the measured
                // lengths (never command zero lengths).
                out.status.x_a_invalid = true;
                out.q_a = self.state.last_q_a.unwrap_or(inputs.q_c);
                out.min_omega_a = 0.0;
                Joints::from(out.q_a)
            }
        };

        // Omega of X_c.
        let ik_c: Option<Ik> = robot.ik(&x_c).ok();
        let omega_c: Option<OmegaReport> = ik_c
            .as_ref()
            .map(|ik| robot.omega_from_ik(&x_c, ik))
            .filter(|r| r.min.is_finite());
        match &omega_c {
            Some(rep) => {
                out.omega_c = rep.omega;
                out.min_omega_c = rep.min;
                out.min_pair_c = rep.min_pair as u8;
            }
            None => {
                out.status.x_c_invalid = true;
                let held = &self.state.last_omega_c;
                out.omega_c = held.omega;
                out.min_omega_c = held.min;
                out.min_pair_c = held.pair;
            }
        }

        // Second layer.
        let mut next = self.state;
        next.cycle = out.cycle;
        if omega_c.is_some() {
            next.last_omega_c = OmegaHold {
                omega: out.omega_c,
                min: out.min_omega_c,
                pair: out.min_pair_c,
            };
        }
        if ik_a.is_some() {
            next.last_q_a = Some(out.q_a);
        }
        if tun.avoidance {
            let step = algorithm1(
                robot,
                &AvoidanceInput {
                    q_a: &q_a,
                    x_c: &x_c,
                    min_omega_a: out.min_omega_a,
                    measured: ik_c.as_ref().zip(omega_c.as_ref()),
                    d_iota: self.state.d_iota,
                    omega_lim_deg: tun.omega_lim_deg,
                    step: tun.v_d * self.params.t_s,
                    gate: tun.ext_pin_gate,
                    anti_chatter: tun.anti_chatter,
                    cycles_since_avoiding: self.state.cycles_since_avoiding,
                },
            );
            out.q_d = step.q_d.to_array();
            out.d_iota = step.d_iota;
            out.ext_pin = step.ext_pin;
            out.avoidance = step.report;
        } else {
            out.q_d = out.q_a;
            out.d_iota = [0; 4];
            out.ext_pin = true;
            out.avoidance.branch = Branch::Disabled;
        }
        next.d_iota = out.d_iota;
        next.cycles_since_avoiding =
            if out.avoidance.branch == Branch::Avoiding && out.avoidance.chosen.is_some() {
                0
            } else {
                self.state.cycles_since_avoiding.saturating_add(1)
            };

        // The conditioned wrench, and e_F with this cycle's ext_pin on the
        // selected axes, held over the coming sample.
        let cond = self.conditioner.condition(
            &self.state.wrench,
            &inputs.f_c,
            inputs.x_c[2],
            inputs.x_c[3],
            self.tare_pending,
        );
        next.wrench = cond.next;
        out.f_conditioned = cond.wrench;
        out.status.wrench_saturated = cond.saturated;
        out.status.tared = self.tare_pending;
        let gate = if out.ext_pin { 1.0 } else { 0.0 };
        let mut e_f = [0.0; 4];
        for i in 0..4 {
            if tun.selected_axes[i] {
                e_f[i] = gate * (inputs.f_r[i] - dead_zone(cond.wrench[i], tun.dead_zone[i]));
            }
        }
        let adm_next = if cond.saturated {
            self.admittance.held()
        } else {
            self.admittance.advanced(&e_f)
        };

        // Gravity at the measured pose, with a continuous fallback.
        let tau_g = match self.dynamics.gravity_forces(&x_c) {
            Ok(g) if g.iter().all(|v| v.is_finite()) => g.to_array(),
            _ => {
                out.status.gravity_fallback = true;
                match self.state.last_tau_g {
                    Some(g) => g,
                    None => match self.dynamics.gravity_forces(&x_a) {
                        Ok(g) if !out.status.x_a_invalid && g.iter().all(|v| v.is_finite()) => {
                            g.to_array()
                        }
                        _ => [0.0; 4],
                    },
                }
            }
        };
        if !out.status.gravity_fallback {
            next.last_tau_g = Some(tau_g);
        }
        out.tau_g = tau_g;

        // Inner loop.
        let (tau, pd_next) = pd_g(
            &self.state.pd,
            &out.q_d,
            &inputs.q_c,
            &tau_g,
            &tun.kp,
            &tun.kd,
            self.filter_a,
            self.params.t_s,
        );
        next.pd = pd_next;
        out.tau = tau;
        let (u, saturated) = volts(&tau, &tun.force_per_volt, tun.u_max);
        out.u = u;
        out.status.u_saturated = saturated;

        // Commit only a fully finite cycle.
        let checks: [(&'static str, &[f64]); 7] = [
            ("x_a", &out.x_a),
            ("q_a", &out.q_a),
            ("q_d", &out.q_d),
            ("tau", &out.tau),
            ("u", &out.u),
            ("F_conditioned", &out.f_conditioned),
            ("DeltaX", adm_next.as_flattened()),
        ];
        for (name, values) in checks {
            if values.iter().any(|v| !v.is_finite()) {
                return Err(StepError::NonFiniteOutput { name });
            }
        }
        Ok((out, next, adm_next))
    }
}
