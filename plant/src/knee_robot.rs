//! `KneeRobot`: the robot's rigid body with its drives and sensors, stepped
//! by a fixed-step RK4 with the inputs held over each communication step.

use robot::{DynamicsModel, Joints, Pose, Robot, Vector4};

use crate::drive::Drives;
use crate::error::PlantError;
use crate::motion::{self, Energy, Load, MotionError, State, RK4_REAL_LIMIT};
use crate::sensors::{
    Encoders, ForceTorque, ForceTorqueMemory, MocapMemory, MotionCapture, SensorParams,
};

/// Everything that defines a plant before it starts.
#[derive(Debug, Clone)]
pub struct KneeRobotParams {
    pub robot: Robot,
    pub drives: Drives,
    /// Initial pose (the plant starts at rest).
    pub start: Pose,
    /// Internal fixed step, s: a communication step is split into
    /// `ceil(dt / integration_step)` equal RK4 steps.
    pub integration_step: f64,
    pub sensors: SensorParams,
}

impl KneeRobotParams {
    /// The real robot's drives and sensors on `robot`, starting at the neutral pose.
    pub fn real(robot: Robot) -> KneeRobotParams {
        let drives = Drives::real_robot(robot.limits.q_min, robot.limits.q_max);
        KneeRobotParams {
            robot,
            drives,
            start: Pose::NEUTRAL,
            integration_step: 1e-3,
            sensors: SensorParams::default(),
        }
    }

    /// The bare rigid body: no drive mass, friction or end stops, perfect sensors.
    pub fn bare(robot: Robot) -> KneeRobotParams {
        let drives = Drives::bare(robot.limits.q_min, robot.limits.q_max);
        KneeRobotParams {
            drives,
            sensors: SensorParams::perfect(),
            ..KneeRobotParams::real(robot)
        }
    }

    pub fn validate(&self) -> Result<(), PlantError> {
        self.drives.validate()?;
        self.sensors.validate()?;
        let h = self.integration_step;
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::InvalidParameter {
                name: "integration_step".into(),
                value: h,
                reason: "must be finite and > 0",
            });
        }
        let rate = self.drives.stiff_rate();
        if h * rate > RK4_REAL_LIMIT {
            return Err(PlantError::StepTooLarge {
                step: h,
                rate,
                limit: RK4_REAL_LIMIT,
                max_step: RK4_REAL_LIMIT / rate,
            });
        }
        const NAMES: [&str; 4] = ["x_start", "z_start", "theta_start", "psi_start"];
        for (i, v) in self.start.iter().enumerate() {
            if !v.is_finite() {
                return Err(PlantError::InvalidParameter {
                    name: NAMES[i].into(),
                    value: *v,
                    reason: "must be finite",
                });
            }
        }
        Ok(())
    }
}

impl Default for KneeRobotParams {
    fn default() -> Self {
        KneeRobotParams::real(Robot::paper())
    }
}

/// The plant's outputs at the current communication point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// True pose and velocity.
    pub x: Pose,
    pub xd: Pose,
    /// True actuator lengths, m.
    pub q: Joints,
    /// Encoder readings, m.
    pub q_c: Joints,
    /// Motion-capture pose.
    pub x_c: Pose,
    /// F/T reading (Fx, Fz, My, Mz) of the limb's wrench: `-F_ext` + errors.
    pub f_c: Vector4<f64>,
    /// Minimum Omega_ij of the true pose, deg.
    pub min_omega: f64,
    /// det(dq/dX) of the true pose.
    pub det_j: f64,
}

/// Velocity (m/s, rad/s) below which a robot whose actuators static
/// friction holds counts as at rest.
const AT_REST: f64 = 1e-9;

/// A state that one internal step of length `h` under `load` maps onto
/// itself, because static friction holds all four actuators (with J
/// regular, the platform cannot move). Repeating that step from that state
/// with that load gives the same state again, so the plant skips it: a robot
/// at rest costs almost nothing to simulate. Any change of state, load or
/// step voids it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RestPoint {
    state: State,
    load: Load,
    h: f64,
}

/// Everything a [`KneeRobot`] carries from one step to the next besides
/// its parameters (from which its dynamics constants and sensor settings
/// follow): what saving and restoring a plant mid-run needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeRobotMemory {
    /// The rest point noted by the last internal step: `(state, load, h)`.
    pub rest: Option<(State, Load, f64)>,
    /// Internal steps integrated and skipped at rest points.
    pub steps: [u64; 2],
    /// Whether `outputs.q`, `min_omega`, `det_j` belong to `outputs.x`.
    pub kinematics_valid: bool,
    pub state: State,
    /// Actuators held by static friction at the end of the last internal step.
    pub held: [bool; 4],
    pub time: f64,
    pub load: Load,
    pub mocap: MocapMemory,
    pub ft: ForceTorqueMemory,
    pub outputs: Outputs,
}

/// The simulated robot.
#[derive(Debug, Clone)]
pub struct KneeRobot {
    rest: Option<RestPoint>,
    steps: [u64; 2],
    /// `outputs.q`, `min_omega`, `det_j` belong to `outputs.x`.
    kinematics_valid: bool,
    params: KneeRobotParams,
    /// `params.robot`'s dynamics constants, computed once.
    model: DynamicsModel,
    state: State,
    /// Actuators held by static friction at the end of the last internal
    /// step (their breakaway force applies to the next one).
    held: [bool; 4],
    time: f64,
    load: Load,
    encoders: Encoders,
    mocap: MotionCapture,
    ft: ForceTorque,
    outputs: Outputs,
}

impl KneeRobot {
    /// A plant at rest at `params.start`, time 0.
    pub fn new(params: KneeRobotParams) -> Result<KneeRobot, PlantError> {
        params.validate()?;
        let state = State {
            x: params.start,
            xd: Pose::zeros(),
            dissipated: 0.0,
            work_in: 0.0,
        };
        let mut mocap = MotionCapture::new(&params.sensors, &params.start);
        mocap.expose(0.0, &params.start, 0.0, &params.start);
        mocap.deliver(0.0);
        let mut plant = KneeRobot {
            rest: None,
            steps: [0; 2],
            kinematics_valid: false,
            encoders: Encoders::new(&params.sensors),
            ft: ForceTorque::new(&params.sensors),
            mocap,
            state,
            // At rest at the start: every actuator held.
            held: [true; 4],
            time: 0.0,
            load: Load::ZERO,
            model: params.robot.dynamics_model(),
            outputs: Outputs {
                x: params.start,
                xd: Pose::zeros(),
                q: Joints::zeros(),
                q_c: Joints::zeros(),
                x_c: params.start,
                f_c: Vector4::zeros(),
                min_omega: 0.0,
                det_j: 0.0,
            },
            params,
        };
        plant.refresh_outputs()?;
        Ok(plant)
    }

    pub fn params(&self) -> &KneeRobotParams {
        &self.params
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    pub fn load(&self) -> &Load {
        &self.load
    }

    /// Set the inputs held over the next steps: actuator forces (N) and the
    /// limb's wrench on the platform (Fx, Fz, My, Mz).
    pub fn set_inputs(&mut self, tau: Joints, f_ext: Vector4<f64>) -> Result<(), PlantError> {
        const TAU: [&str; 4] = ["tau1", "tau2", "tau3", "tau4"];
        const EXT: [&str; 4] = ["Fx_ext", "Fz_ext", "My_ext", "Mz_ext"];
        for i in 0..4 {
            if !tau[i].is_finite() {
                return Err(PlantError::NonFiniteInput {
                    name: TAU[i],
                    value: tau[i],
                });
            }
            if !f_ext[i].is_finite() {
                return Err(PlantError::NonFiniteInput {
                    name: EXT[i],
                    value: f_ext[i],
                });
            }
        }
        self.load = Load { tau, q_ext: f_ext };
        Ok(())
    }

    /// Overwrite the mechanical state (tests, and FMU state restore).
    pub fn set_state(&mut self, state: State) -> Result<(), PlantError> {
        self.state = state;
        // A state at rest starts held (breakaway applies), a moving one sliding.
        self.held = [state.xd == Pose::zeros(); 4];
        self.refresh_outputs()
    }

    /// What the plant carries from step to step (see [`KneeRobotMemory`]).
    pub fn memory(&self) -> KneeRobotMemory {
        KneeRobotMemory {
            rest: self.rest.map(|r| (r.state, r.load, r.h)),
            steps: self.steps,
            kinematics_valid: self.kinematics_valid,
            state: self.state,
            held: self.held,
            time: self.time,
            load: self.load,
            mocap: self.mocap.memory(),
            ft: self.ft.memory(),
            outputs: self.outputs,
        }
    }

    /// Continue from `m`, saved from a plant with the same parameters: the
    /// next steps are those the saved plant would take. A motion-capture
    /// queue index out of range is refused and nothing changes.
    pub fn restore_memory(&mut self, m: &KneeRobotMemory) -> Result<(), PlantError> {
        self.mocap.restore_memory(&m.mocap)?;
        self.rest = m.rest.map(|(state, load, h)| RestPoint { state, load, h });
        self.steps = m.steps;
        self.kinematics_valid = m.kinematics_valid;
        self.state = m.state;
        self.held = m.held;
        self.time = m.time;
        self.load = m.load;
        self.ft.restore_memory(&m.ft);
        self.outputs = m.outputs;
        Ok(())
    }

    /// Advance by `dt` seconds with the inputs held. On error the plant is
    /// left exactly as before the call.
    pub fn do_step(&mut self, dt: f64) -> Result<(), PlantError> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(PlantError::BadStep(dt));
        }
        if dt == 0.0 {
            return self.refresh_outputs();
        }
        if self.ft.tare_pending() {
            // The wrench of the first step is the resting limb's.
            self.ft.tare(&self.load.q_ext);
        }
        let n = ((dt / self.params.integration_step) - 1e-9).ceil().max(1.0) as u64;
        let h = dt / n as f64;
        let saved_mocap = self.mocap.mark();
        let saved_held = self.held;
        let t_start = self.time;
        let mut s = self.state;
        for k in 0..n {
            let t0 = t_start + k as f64 * h;
            let t1 = t_start + (k + 1) as f64 * h;
            let next = if self
                .rest
                .is_some_and(|r| r.state == s && r.load == self.load && r.h == h)
            {
                // Held by static friction with nothing changed: the step
                // would return its start (see `RestPoint`).
                self.steps[1] += 1;
                s
            } else {
                self.steps[0] += 1;
                match self.integrate(&s, h) {
                    Ok(next) => next,
                    Err(e) => {
                        self.mocap.restore(saved_mocap);
                        self.held = saved_held;
                        return Err(self.motion_error(e, t0, &s.x));
                    }
                }
            };
            if !(next.x.iter().chain(next.xd.iter()).all(|v| v.is_finite())) {
                self.mocap.restore(saved_mocap);
                self.held = saved_held;
                return Err(PlantError::NonFiniteState { time: t1 });
            }
            self.mocap.expose(t0, &s.x, t1, &next.x);
            self.mocap.deliver(t1);
            s = next;
        }
        let saved_state = self.state;
        self.state = s;
        self.time = t_start + dt;
        if let Err(e) = self.refresh_outputs() {
            self.state = saved_state;
            self.time = t_start;
            self.mocap.restore(saved_mocap);
            self.held = saved_held;
            return Err(e);
        }
        Ok(())
    }

    /// One internal step: RK4, then the stick-slip friction step. Notes a
    /// rest point when static friction holds every actuator of a robot at rest.
    fn integrate(&mut self, s: &State, h: f64) -> Result<State, MotionError> {
        let drives = &self.params.drives;
        let (n, point) = motion::rk4_step_point(&self.model, drives, s, &self.load, h)?;
        if !motion::needs_friction_step(drives) {
            return Ok(n);
        }
        let f = motion::friction_impulse_at(drives, &n, &s.x, &point, h, &self.held);
        self.held = f.held;
        let all_held = f.all_stuck && drives.drive.iter().all(|d| d.coulomb > 0.0);
        if all_held && s.xd.amax() < AT_REST {
            // Static friction holds every actuator of a robot at rest: with
            // J regular the platform cannot move at all. Exactly so, not
            // to the splitting's O(h²) per step (which would let a held
            // robot creep under its viscous and Coriolis terms).
            let held = State {
                xd: Pose::zeros(),
                ..*s
            };
            self.rest = Some(RestPoint {
                state: held,
                load: self.load,
                h,
            });
            return Ok(held);
        }
        Ok(f.state)
    }

    /// Accelerations X'' of the current state under the current inputs.
    pub fn acceleration(&self) -> Result<Pose, PlantError> {
        motion::rate(&self.model, &self.params.drives, &self.state, &self.load)
            .map(|r| r.xdd)
            .map_err(|e| self.motion_error(e, self.time, &self.state.x))
    }

    /// The energy terms of the current state.
    pub fn energy(&self) -> Result<Energy, PlantError> {
        motion::energy(&self.params.robot, &self.params.drives, &self.state)
            .map_err(|e| self.motion_error(e, self.time, &self.state.x))
    }

    /// Read every sensor at the current state and inputs. The F/T sensor
    /// (with `ft_tare`) biases itself on the limb's wrench at the start of
    /// the first step.
    pub fn refresh_outputs(&mut self) -> Result<(), PlantError> {
        let x = self.state.x;
        // At rest the pose repeats exactly: its kinematics need no new evaluation.
        let (q, min_omega, det_j) = if self.kinematics_valid && x == self.outputs.x {
            (self.outputs.q, self.outputs.min_omega, self.outputs.det_j)
        } else {
            // q and J without the passive angles (the same bits as `ik`).
            let (q, j) = self
                .model
                .q_and_jacobian(&x)
                .map_err(|e| self.motion_error(e.into(), self.time, &x))?;
            let omega = robot::omega_from_jacobian(&j);
            (q, omega.min, omega.det_j)
        };
        let f_c = self.ft.read(&self.load.q_ext);
        self.outputs = Outputs {
            x,
            xd: self.state.xd,
            q,
            q_c: self.encoders.read(&q),
            x_c: self.mocap.output(),
            f_c,
            min_omega,
            det_j,
        };
        self.kinematics_valid = true;
        Ok(())
    }

    /// Internal steps integrated and skipped at rest points since the start.
    pub fn step_counts(&self) -> (u64, u64) {
        (self.steps[0], self.steps[1])
    }

    /// Exposure time of the motion-capture frame on `x_c` (NaN while it shows the start pose).
    pub fn mocap_frame_time(&self) -> f64 {
        self.mocap.output_time()
    }

    fn motion_error(&self, e: MotionError, time: f64, x: &Pose) -> PlantError {
        let pose = [x[0], x[1], x[2], x[3]];
        match e {
            MotionError::Kinematics(source) => PlantError::Kinematics { time, pose, source },
            MotionError::MassMatrix => PlantError::MassMatrix { time, pose },
        }
    }
}
