//! The safety layer between the controller and the drives: it watches every
//! sensor and every command, latches the first fault, and from the cycle in
//! which a fault is seen writes the safe state instead of the controller's
//! voltages: a position hold with gravity compensation on the last sound
//! encoder reading, or zero volts when the encoders (or the drives) cannot be
//! trusted or the operator stopped the robot. Only an explicit reset, in a
//! cycle whose readings are all sound and in which the controller's joint
//! command agrees with the actuator lengths (so control resumes without a
//! jump), returns control to the controller.

mod fault;
mod reset;

pub use fault::Fault;
pub use reset::{RefusalReason, ResetRefusal};

use crate::backend::Reading;
use crate::config::SafetyConfig;

/// Where the hold's gravity compensation comes from.
pub enum Gravity {
    /// Fixed actuator forces (N), from the configuration.
    Fixed([f64; 4]),
    /// The robot model: tau_g = J^-T dV/dX at the FK pose of the held lengths,
    /// with the closed-form dynamics built once (not per held cycle).
    Model(Box<(robot::Robot, robot::DynamicsModel)>),
}

impl Gravity {
    /// The robot model named by `geometry` ("paper", "earlier" or a TOML file),
    /// or the fixed override when one is configured.
    pub fn from_config(
        cfg: &SafetyConfig,
        resolve: impl Fn(&str) -> std::path::PathBuf,
    ) -> Result<Gravity, robot::GeometryError> {
        if let Some(g) = cfg.hold_gravity {
            return Ok(Gravity::Fixed(g));
        }
        let r = match cfg.geometry.as_str() {
            "paper" => robot::Robot::paper(),
            "earlier" => robot::Robot::earlier(),
            path => robot::Robot::from_toml_file(&resolve(path))?,
        };
        let dynamics = r.dynamics_model();
        Ok(Gravity::Model(Box::new((r, dynamics))))
    }

    /// Actuator forces holding the robot still at lengths `q`, with `guess`
    /// the pose to start FK from. None where the model has no answer
    /// (FK fails, singular pose): the hold then runs without it.
    fn forces(&self, q: [f64; 4], guess: [f64; 4]) -> Option<[f64; 4]> {
        match self {
            Gravity::Fixed(g) => Some(*g),
            Gravity::Model(model) => {
                let (r, dynamics) = &**model;
                let fk = r
                    .fk(&robot::Joints::from(q), &robot::Pose::from(guess))
                    .ok()?;
                let t = dynamics.gravity_forces(&fk.x).ok()?.to_array();
                t.iter().all(|v| v.is_finite()).then_some(t)
            }
        }
    }
}

/// What the drives are doing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveState {
    /// The controller's voltages go to the drives.
    Run,
    /// Position hold around these actuator lengths (m).
    Hold([f64; 4]),
    /// Zero volts.
    Zero,
}

impl DriveState {
    pub fn code(&self) -> f64 {
        match self {
            DriveState::Run => 0.0,
            DriveState::Hold(_) => 1.0,
            DriveState::Zero => 2.0,
        }
    }
}

/// A fault with when it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultRecord {
    pub fault: Fault,
    pub cycle: u64,
    pub time: f64,
}

pub struct Safety {
    cfg: SafetyConfig,
    gravity: Gravity,
    hold_gravity: [f64; 4],
    last_sound_x: [f64; 4],
    newton_per_volt: [f64; 4],
    period: f64,
    state: DriveState,
    /// Every fault seen, in order (repeats of an active fault are not added).
    pub history: Vec<FaultRecord>,
    active: Vec<Fault>,
    last_sound_q: Option<[f64; 4]>,
    prev_q: Option<[f64; 4]>,
    last_out: [f64; 4],
    /// Cycles left in which the written volts slew from the last written
    /// ones toward the controller's command (at the start, from the 0 V of
    /// the open, and after a reset, from the hold); None: not ramping.
    ramp_left: Option<u32>,
    reset_requested: bool,
    /// The controller's latest joint command q_d (None: not reported).
    joint_command: Option<[f64; 4]>,
    /// Resets granted and refused.
    pub resets: u32,
    pub resets_refused: u32,
    /// Every refused reset with its reason, in order.
    pub reset_refusals: Vec<ResetRefusal>,
    cycle: u64,
    time: f64,
}

/// Cycles a ramp may take: the time to slew the full voltage range.
fn ramp_cycles(cfg: &SafetyConfig, period: f64) -> u32 {
    let step = cfg.voltage_rate_limit * period;
    (2.0 * cfg.voltage_limit / step).ceil().clamp(1.0, 10_000.0) as u32
}

fn limit_names() -> [&'static str; 4] {
    ["Fx", "Fz", "My", "Mz"]
}

impl Safety {
    pub fn new(
        cfg: &SafetyConfig,
        gravity: Gravity,
        newton_per_volt: [f64; 4],
        period: f64,
    ) -> Safety {
        Safety {
            cfg: cfg.clone(),
            gravity,
            hold_gravity: [0.0; 4],
            last_sound_x: [0.0, 0.75, 0.0, 0.0],
            newton_per_volt,
            period,
            state: DriveState::Run,
            history: Vec::new(),
            active: Vec::new(),
            last_sound_q: None,
            prev_q: None,
            last_out: [0.0; 4],
            ramp_left: Some(ramp_cycles(cfg, period)),
            reset_requested: false,
            joint_command: None,
            resets: 0,
            resets_refused: 0,
            // Reserved so that refusals in the running loop do not allocate.
            reset_refusals: Vec::with_capacity(64),
            cycle: 0,
            time: 0.0,
        }
    }

    pub fn state(&self) -> DriveState {
        self.state
    }

    /// Whether a fault is latched (the controller's output is not applied).
    pub fn faulted(&self) -> bool {
        !matches!(self.state, DriveState::Run)
    }

    pub fn active_faults(&self) -> &[Fault] {
        &self.active
    }

    /// Asks for a reset; it is judged in the next cycle (see `observe`).
    pub fn request_reset(&mut self) {
        self.reset_requested = true;
    }

    /// The controller's joint command q_d of the cycle just stepped (None
    /// when the controller has no q1_d..q4_d outputs or its step failed).
    /// While a fault is latched the controller keeps stepping on the real
    /// wrench, so its q_d can drift from the held pose; a reset waits until
    /// it agrees again.
    pub fn note_command(&mut self, q_d: Option<[f64; 4]>) {
        self.joint_command = q_d;
    }

    /// Starts a cycle: takes the readings, raises watchdog and limit faults,
    /// and handles a pending reset. Returns whether the controller's output
    /// may be applied this cycle (before the command checks).
    pub fn observe(&mut self, cycle: u64, time: f64, r: &Reading, estop: bool) -> bool {
        self.cycle = cycle;
        self.time = time;
        let mut faults: Vec<Fault> = Vec::new();
        for s in [&r.q_c, &r.x_c, &r.f_c] {
            if let Some(f) = &s.fault {
                faults.push(f.clone());
            }
        }
        if estop {
            faults.push(Fault::EStop);
        }
        if r.q_c.is_ok() {
            for (i, &q) in r.q_c.value.iter().enumerate() {
                if !q.is_finite() {
                    faults.push(Fault::NonFinite {
                        what: format!("q{}_c", i + 1),
                    });
                } else if q < self.cfg.q_min[i] || q > self.cfg.q_max[i] {
                    faults.push(Fault::JointRange {
                        limb: i + 1,
                        q,
                        min: self.cfg.q_min[i],
                        max: self.cfg.q_max[i],
                    });
                }
            }
        }
        if r.f_c.is_ok() {
            for (i, axis) in limit_names().into_iter().enumerate() {
                let v = r.f_c.value[i];
                if !v.is_finite() {
                    faults.push(Fault::NonFinite {
                        what: format!("{axis}_c"),
                    });
                } else if v.abs() > self.cfg.wrench_limit[i] {
                    faults.push(Fault::WrenchLimit {
                        axis,
                        value: v,
                        limit: self.cfg.wrench_limit[i],
                    });
                }
            }
        }
        if r.x_c.is_ok() && r.x_c.value.iter().any(|v| !v.is_finite()) {
            faults.push(Fault::NonFinite { what: "X_c".into() });
        }
        let encoders_ok = r.q_c.is_ok() && r.q_c.value.iter().all(|v| v.is_finite());
        if encoders_ok && !self.faulted() {
            self.last_sound_q = Some(r.q_c.value);
        }
        if r.x_c.is_ok() && r.x_c.value.iter().all(|v| v.is_finite()) && !self.faulted() {
            self.last_sound_x = r.x_c.value;
        }
        // A reset request is judged once, in the next cycle: refused when that
        // cycle is not sound, or when the controller's command q_d (of the
        // previous step; the held robot barely moves in one cycle) is not
        // within `reset_tolerance_m` of the measured lengths, since the
        // controller would then pull the robot toward it at once. A refused
        // request is forgotten, so a stale one never resets later on its own.
        if std::mem::take(&mut self.reset_requested) && self.faulted() {
            let refusal = match (faults.first(), self.joint_command) {
                (Some(f), _) => Some(RefusalReason::Unsound { fault: f.name() }),
                (None, Some(q_d)) if q_d.iter().all(|v| v.is_finite()) => {
                    reset::command_away(q_d, r.q_c.value, self.cfg.reset_tolerance_m)
                }
                (None, _) => Some(RefusalReason::NoCommand),
            };
            match refusal {
                None => {
                    self.active.clear();
                    self.state = DriveState::Run;
                    self.ramp_left = Some(ramp_cycles(&self.cfg, self.period));
                    self.last_sound_q = Some(r.q_c.value);
                    self.resets += 1;
                }
                Some(reason) => {
                    self.resets_refused += 1;
                    self.reset_refusals.push(ResetRefusal {
                        reason,
                        cycle,
                        time,
                    });
                }
            }
        }
        for f in faults {
            self.raise(f);
        }
        !self.faulted()
    }

    /// Records a fault in the history without touching the drive state
    /// (a failed log under `log.on_error = "continue"`).
    pub fn record(&mut self, f: Fault) {
        if !self.history.iter().any(|r| r.fault.name() == f.name()) {
            self.history.push(FaultRecord {
                fault: f,
                cycle: self.cycle,
                time: self.time,
            });
        }
    }

    /// Latches a fault and moves to the safe state it calls for.
    pub fn raise(&mut self, f: Fault) {
        let zero = f.demands_zero_volts() || !f.encoders_sound();
        if !self.active.iter().any(|a| a.name() == f.name()) {
            self.history.push(FaultRecord {
                fault: f.clone(),
                cycle: self.cycle,
                time: self.time,
            });
            self.active.push(f);
        }
        self.state = match (self.state, zero, self.last_sound_q) {
            (DriveState::Zero, _, _) => DriveState::Zero,
            (_, true, _) | (_, _, None) => DriveState::Zero,
            (DriveState::Hold(q), false, _) => DriveState::Hold(q),
            (DriveState::Run, false, Some(q)) => {
                self.hold_gravity = self
                    .gravity
                    .forces(q, self.last_sound_x)
                    .unwrap_or([0.0; 4]);
                DriveState::Hold(q)
            }
        };
    }

    /// Checks the controller's command; a bad one is latched here.
    pub fn check_command(&mut self, u: [f64; 4]) {
        for (i, &v) in u.iter().enumerate() {
            if !v.is_finite() {
                self.raise(Fault::NonFinite {
                    what: format!("u{}", i + 1),
                });
            } else if v.abs() > self.cfg.voltage_limit {
                self.raise(Fault::VoltageLimit {
                    channel: i + 1,
                    volts: v,
                    limit: self.cfg.voltage_limit,
                });
            } else if self.ramp_left.is_none() {
                let rate = (v - self.last_out[i]) / self.period;
                if rate.abs() > self.cfg.voltage_rate_limit {
                    self.raise(Fault::VoltageRate {
                        channel: i + 1,
                        volts_per_s: rate,
                        limit: self.cfg.voltage_rate_limit,
                    });
                }
            }
        }
    }

    /// The voltages to write this cycle: the controller's in Run, the safe
    /// state otherwise. `q` is this cycle's encoder reading (used by the hold).
    pub fn output(&mut self, controller_u: [f64; 4], q: [f64; 4]) -> [f64; 4] {
        let ramped = match self.state {
            DriveState::Run => self.ramped(controller_u),
            _ => None,
        };
        let out = match (ramped, self.state) {
            (Some(u), _) => u,
            (None, DriveState::Hold(q_hold)) => self.hold(q_hold, q),
            (None, _) => [0.0; 4],
        };
        self.prev_q = q.iter().all(|v| v.is_finite()).then_some(q);
        self.last_out = out;
        out
    }

    /// The position hold around `q_hold` at this cycle's lengths `q`.
    fn hold(&self, q_hold: [f64; 4], q: [f64; 4]) -> [f64; 4] {
        let mut u = [0.0; 4];
        for i in 0..4 {
            let qdot = self.prev_q.map_or(0.0, |p| (q[i] - p[i]) / self.period);
            let force = self.cfg.hold_kp[i] * (q_hold[i] - q[i]) - self.cfg.hold_kd[i] * qdot
                + self.hold_gravity[i];
            let v = force / self.newton_per_volt[i];
            u[i] = if v.is_finite() {
                v.clamp(-self.cfg.voltage_limit, self.cfg.voltage_limit)
            } else {
                0.0
            };
        }
        u
    }

    /// The controller's command slewed from the last written volts by at
    /// most one rate-limit step while a ramp lasts; the ramp ends in the
    /// first cycle the command is within one step, and a ramp that has not
    /// converged in the time the full range takes is a `voltage_rate` fault.
    fn ramped(&mut self, u: [f64; 4]) -> Option<[f64; 4]> {
        let Some(left) = self.ramp_left else {
            return Some(u);
        };
        let step = self.cfg.voltage_rate_limit * self.period;
        let mut out = u;
        let mut converged = true;
        for i in 0..4 {
            let d = u[i] - self.last_out[i];
            if d.abs() > step {
                converged = false;
                out[i] = self.last_out[i] + step.copysign(d);
            }
        }
        if converged {
            self.ramp_left = None;
        } else if left == 0 {
            let i = (0..4)
                .max_by(|&a, &b| {
                    (u[a] - self.last_out[a])
                        .abs()
                        .total_cmp(&(u[b] - self.last_out[b]).abs())
                })
                .unwrap_or(0);
            self.ramp_left = None;
            self.raise(Fault::VoltageRate {
                channel: i + 1,
                volts_per_s: (u[i] - self.last_out[i]) / self.period,
                limit: self.cfg.voltage_rate_limit,
            });
            return None;
        } else {
            self.ramp_left = Some(left - 1);
        }
        Some(out)
    }

    /// The last volts handed out by `output` (what the loop writes).
    pub fn last_output(&self) -> [f64; 4] {
        self.last_out
    }

    /// Names of every fault seen, first occurrence order, without repeats.
    pub fn fault_names(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for r in &self.history {
            if !names.iter().any(|n| n == r.fault.name()) {
                names.push(r.fault.name().to_string());
            }
        }
        names
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::SensorValue;

    fn cfg() -> SafetyConfig {
        SafetyConfig {
            voltage_limit: 9.5,
            voltage_rate_limit: 300.0,
            wrench_limit: [200.0, 300.0, 30.0, 30.0],
            q_min: [0.6537, 0.6474, 0.6502, 0.549],
            q_max: [0.9337, 0.9274, 0.9302, 0.829],
            encoder_max_step: [0.005; 4],
            hold_kp: [27394.2, 27394.2, 27394.2, 255168.2],
            hold_kd: [109.75, 109.75, 109.75, 17927.45],
            hold_gravity: None,
            geometry: "paper".into(),
            reset_tolerance_m: 0.002,
        }
    }
    const NPV: [f64; 4] = [28.4628, 28.4628, 28.4628, 246.6779];
    const Q: [f64; 4] = [0.756637, 0.801115, 0.795299, 0.75];
    /// The spec's tau_g at [0, 0.75, 0, 0], whose q_ind is Q.
    const TAU_G: [f64; 4] = [-36.578, -29.916, -24.490, 231.922];

    fn safety() -> Safety {
        Safety::new(
            &cfg(),
            Gravity::from_config(&cfg(), |p| p.into()).unwrap(),
            NPV,
            0.01,
        )
    }

    fn reading() -> Reading {
        Reading {
            q_c: SensorValue::ok(Q),
            x_c: SensorValue::ok([0.0, 0.75, 0.0, 0.0]),
            f_c: SensorValue::ok([0.0; 4]),
        }
    }

    #[test]
    fn sound_readings_run() {
        let mut s = safety();
        assert!(s.observe(0, 0.0, &reading(), false));
        s.check_command([1.0; 4]);
        assert_eq!(s.output([1.0; 4], Q), [1.0; 4]);
        assert!(s.history.is_empty());
    }

    #[test]
    fn a_mocap_fault_holds_position_with_gravity_in_the_same_cycle() {
        let mut s = safety();
        s.observe(0, 0.0, &reading(), false);
        s.output([0.5; 4], Q);
        let mut r = reading();
        r.x_c = SensorValue::fault(r.x_c.value, Fault::MocapTrackingLost { body: 2 });
        assert!(!s.observe(1, 0.01, &r, false));
        assert_eq!(s.state(), DriveState::Hold(Q));
        let u = s.output([3.0; 4], Q);
        for i in 0..4 {
            assert!(
                (u[i] - TAU_G[i] / NPV[i]).abs() < 1e-3,
                "{i}: {}",
                u[i] * NPV[i]
            );
        }
        assert_eq!(s.fault_names(), vec!["mocap_tracking_lost"]);
        // Latched: sound readings alone do not return to Run.
        assert!(!s.observe(2, 0.02, &reading(), false));
        // A reset asked in an unsound cycle is refused and forgotten.
        s.note_command(Some(Q));
        s.request_reset();
        assert!(!s.observe(3, 0.03, &r, false));
        assert!(!s.observe(4, 0.04, &reading(), false));
        s.request_reset();
        assert!(s.observe(5, 0.05, &reading(), false));
        assert_eq!((s.resets, s.resets_refused), (1, 1));
        assert_eq!(
            s.reset_refusals[0].reason,
            RefusalReason::Unsound {
                fault: "mocap_tracking_lost"
            }
        );
    }

    #[test]
    fn a_reset_waits_for_the_controller_command_to_agree_with_the_hold() {
        let mut s = safety();
        s.observe(0, 0.0, &reading(), false);
        s.raise(Fault::MocapStale { age_ms: 60.0 });
        // No command reported (a controller without q_d, or a failed step).
        s.request_reset();
        assert!(!s.observe(1, 0.01, &reading(), false));
        assert_eq!(s.reset_refusals[0].reason, RefusalReason::NoCommand);
        // The admittance drifted 7.3 mm on actuator 2 (and less on 4).
        let mut q_d = Q;
        q_d[1] += 0.0073;
        q_d[3] -= 0.0015;
        s.note_command(Some(q_d));
        s.request_reset();
        assert!(!s.observe(2, 0.02, &reading(), false));
        let text = s.reset_refusals[1].reason.to_string();
        assert_eq!(
            text,
            "reset refused: controller command 7.3 mm from the held position on actuator 2 \
             (tolerance 2.0 mm)"
        );
        assert_eq!(s.reset_refusals[1].cycle, 2);
        assert!(matches!(s.state(), DriveState::Hold(_)));
        // A NaN command is no command.
        s.note_command(Some([f64::NAN; 4]));
        s.request_reset();
        assert!(!s.observe(3, 0.03, &reading(), false));
        assert_eq!(s.reset_refusals[2].reason, RefusalReason::NoCommand);
        // Within the tolerance: granted.
        q_d[1] = Q[1] + 0.0019;
        s.note_command(Some(q_d));
        s.request_reset();
        assert!(s.observe(4, 0.04, &reading(), false));
        assert_eq!((s.resets, s.resets_refused), (1, 3));
        assert_eq!(s.state(), DriveState::Run);
    }

    #[test]
    fn an_encoder_fault_gives_zero_volts() {
        let mut s = safety();
        s.observe(0, 0.0, &reading(), false);
        let mut r = reading();
        r.q_c = SensorValue::fault(
            Q,
            Fault::EncoderJump {
                limb: 3,
                jump_m: 0.02,
            },
        );
        s.observe(1, 0.01, &r, false);
        assert_eq!(s.state(), DriveState::Zero);
        assert_eq!(s.output([3.0; 4], Q), [0.0; 4]);
    }

    #[test]
    fn limits_raise_named_faults() {
        let mut s = safety();
        let mut r = reading();
        r.f_c.value[3] = -45.0;
        s.observe(0, 0.0, &r, false);
        assert_eq!(s.fault_names(), vec!["wrench_limit"]);
        let mut s = safety();
        let mut r = reading();
        r.q_c.value[1] = 0.6;
        s.observe(0, 0.0, &r, false);
        assert_eq!(s.fault_names(), vec!["joint_range"]);
        let mut s = safety();
        s.observe(0, 0.0, &reading(), false);
        s.check_command([9.6, 0.0, 0.0, 0.0]);
        assert_eq!(s.fault_names(), vec!["voltage_limit"]);
        let mut s = safety();
        s.observe(0, 0.0, &reading(), false);
        s.output([0.0; 4], Q);
        s.observe(1, 0.01, &reading(), false);
        s.check_command([0.0, 4.0, 0.0, 0.0]); // 400 V/s
        assert_eq!(s.fault_names(), vec!["voltage_rate"]);
        assert!(matches!(s.state(), DriveState::Hold(_)));
    }

    #[test]
    fn a_reset_ramps_from_the_hold_at_the_rate_limit() {
        // 300 V/s at 10 ms: at most 3 V per cycle.
        let mut s = safety();
        s.observe(0, 0.0, &reading(), false);
        // The start ramps from the 0 V of the open too: 9 V is reached in steps.
        assert_eq!(s.output([9.0; 4], Q), [3.0; 4]);
        s.raise(Fault::MocapStale { age_ms: 60.0 });
        let hold = s.output([9.0; 4], Q);
        assert!((hold[0] - TAU_G[0] / NPV[0]).abs() < 1e-3);
        s.note_command(Some(Q));
        s.request_reset();
        assert!(s.observe(2, 0.02, &reading(), false));
        // The controller asks for 9 V at once: the written volts ramp from
        // the hold, and the ramp is not a fault.
        let mut last = hold;
        for k in 0..5 {
            s.check_command([9.0; 4]);
            let u = s.output([9.0; 4], Q);
            for i in 0..4 {
                assert!(
                    (u[i] - last[i]).abs() <= 3.0 + 1e-9,
                    "cycle {k}: u{} {} -> {}",
                    i + 1,
                    last[i],
                    u[i]
                );
            }
            last = u;
        }
        assert_eq!(last, [9.0; 4]);
        assert_eq!(s.fault_names(), vec!["mocap_stale"]);
        // Once the ramp has converged, a jump is a voltage_rate fault.
        s.check_command([0.0; 4]);
        assert_eq!(s.fault_names(), vec!["mocap_stale", "voltage_rate"]);
    }

    #[test]
    fn estop_is_zero_volts() {
        let mut s = safety();
        s.observe(0, 0.0, &reading(), true);
        assert_eq!(s.state(), DriveState::Zero);
        assert_eq!(s.fault_names(), vec!["estop"]);
    }
}
