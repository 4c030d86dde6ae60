//! The in-process experiment's parameters, and `--set comp.var=value`
//! applied to them with the FMU variable names (spec `fmu-interfaces.md`)
//! plus a few sweep conveniences (`robot.coulomb_scale`, `leg.effort_scale`).

use controller::{ExtPinGate, Params};
use plant::{Effort, KneeRobotParams, LegParams};
use robot::{Pose, Robot};

use super::ExperimentError;

/// Everything one closed-loop run needs.
#[derive(Debug, Clone)]
pub struct ExperimentConfig {
    pub robot: KneeRobotParams,
    pub leg: LegParams,
    pub controller: Params,
    /// Reference pose X_r (constant, the start pose by default) and wrench F_r.
    pub x_r: [f64; 4],
    pub f_r: [f64; 4],
    pub stop_time: f64,
    /// Communication step of the plant and the leg (s); the controller
    /// runs every `controller.t_s`, an integer multiple of it.
    pub plant_step: f64,
    /// End the run this long after control was lost (sweeps); `None` runs to `stop_time`.
    pub stop_after_loss: Option<f64>,
    /// Plant steps between a controller cycle's sampling instant and its
    /// command reaching the drives (0: the real robot's read-compute-write
    /// within the cycle; a Jacobi master with the controller stepping at
    /// t_s delays by t_s / plant_step).
    pub command_delay_steps: usize,
    /// Drive forces are the saturated volts times the N/V constants (the
    /// real drive chain); `false` applies the unsaturated PD+G force `tau`.
    pub saturate_drives: bool,
    /// The Coulomb friction of the defaults, kept so `robot.coulomb_scale` is relative to it.
    base_coulomb: [f64; 4],
    base_efforts: Vec<[f64; 4]>,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig::paper()
    }
}

fn pushes(leg: &LegParams) -> Vec<[f64; 4]> {
    match &leg.effort {
        Effort::Pushes(p) => p
            .iter()
            .map(|p| {
                [
                    p.amplitude[0],
                    p.amplitude[1],
                    p.amplitude[2],
                    p.amplitude[3],
                ]
            })
            .collect(),
        _ => Vec::new(),
    }
}

fn parse_bool(name: &str, v: &str) -> Result<bool, ExperimentError> {
    match v.trim() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(ExperimentError::BadValue {
            name: name.into(),
            value: v.into(),
            expected: "true/false or 1/0",
        }),
    }
}

fn parse_f64(name: &str, v: &str) -> Result<f64, ExperimentError> {
    v.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| ExperimentError::BadValue {
            name: name.into(),
            value: v.into(),
            expected: "a finite number",
        })
}

fn indexed<'a>(var: &'a str, prefixes: &[&'a str]) -> Option<(&'a str, usize)> {
    for p in prefixes {
        if let Some(rest) = var.strip_prefix(p) {
            if let Ok(i) = rest.parse::<usize>() {
                if (1..=4).contains(&i) {
                    return Some((p, i - 1));
                }
            }
        }
    }
    None
}

const AXES: [&str; 4] = ["x", "z", "theta", "psi"];
const WRENCH: [&str; 4] = ["Fx", "Fz", "My", "Mz"];

impl ExperimentConfig {
    /// The paper's experiment on the project's defaults: the real drives and
    /// sensors of `plant`, the default patient, Table 1 / Table A.1, 60 s.
    pub fn paper() -> ExperimentConfig {
        let robot = KneeRobotParams::real(Robot::paper());
        let leg = LegParams::patient();
        let start = robot.start;
        ExperimentConfig {
            base_coulomb: robot.drives.drive.map(|d| d.coulomb),
            base_efforts: pushes(&leg),
            x_r: [start[0], start[1], start[2], start[3]],
            f_r: [0.0; 4],
            plant_step: robot.integration_step,
            robot,
            leg,
            controller: Params::default(),
            stop_time: 60.0,
            stop_after_loss: None,
            command_delay_steps: 0,
            saturate_drives: true,
        }
    }

    /// Applies `comp.var=value`.
    pub fn set_from_text(&mut self, assignment: &str) -> Result<(), ExperimentError> {
        let (name, value) =
            assignment
                .split_once('=')
                .ok_or_else(|| ExperimentError::BadValue {
                    name: assignment.into(),
                    value: String::new(),
                    expected: "comp.var=value",
                })?;
        self.set(name.trim(), value.trim())
    }

    /// Sets one parameter by its qualified name.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), ExperimentError> {
        let (comp, var) = name
            .split_once('.')
            .ok_or_else(|| ExperimentError::UnknownParameter(name.into()))?;
        let num = || parse_f64(name, value);
        let unknown = || ExperimentError::UnknownParameter(name.into());
        match comp {
            "controller" => {
                let t = &mut self.controller.tunable;
                match var {
                    "avoidance" => t.avoidance = parse_bool(name, value)?,
                    "ext_pin_gate_c" => {
                        t.ext_pin_gate = if parse_bool(name, value)? {
                            ExtPinGate::OmegaAAndC
                        } else {
                            ExtPinGate::Published
                        }
                    }
                    "Omega_lim" => t.omega_lim_deg = num()?,
                    "v_d" => t.v_d = num()?,
                    "t_s" => self.controller.t_s = num()?,
                    "u_max" => t.u_max = num()?,
                    "derivative_filter_time" => t.derivative_filter_time = num()?,
                    _ => {
                        if let Some(axis) = AXES.iter().position(|a| var.get(2..) == Some(*a)) {
                            let v = num()?;
                            match var.get(..2).unwrap_or("") {
                                "m_" => t.admittance.m[axis] = v,
                                "c_" => t.admittance.c[axis] = v,
                                "k_" => t.admittance.k[axis] = v,
                                _ => return Err(unknown()),
                            }
                        } else if let Some((p, i)) = indexed(var, &["Kp", "Kd", "forcePerVolt"]) {
                            let v = num()?;
                            match p {
                                "Kp" => t.kp[i] = v,
                                "Kd" => t.kd[i] = v,
                                _ => t.force_per_volt[i] = v,
                            }
                        } else if let Some(i) =
                            WRENCH.iter().position(|w| var == format!("deadZone_{w}"))
                        {
                            t.dead_zone[i] = num()?;
                        } else if let Some(i) = AXES.iter().position(|a| var == format!("{a}_r")) {
                            self.x_r[i] = num()?;
                        } else if let Some(i) = WRENCH.iter().position(|w| var == format!("{w}_r"))
                        {
                            self.f_r[i] = num()?;
                        } else {
                            // Every other tunable parameter by its FMU name.
                            t.set_from_text(var, value).map_err(|e| match e {
                                controller::ParamError::UnknownParameter { .. } => unknown(),
                                e => ExperimentError::Controller(e.to_string()),
                            })?;
                        }
                    }
                }
            }
            "robot" => {
                let d = &mut self.robot.drives;
                match var {
                    "coulomb_scale" => {
                        let s = num()?;
                        for (k, drive) in d.drive.iter_mut().enumerate() {
                            drive.coulomb = self.base_coulomb[k] * s;
                        }
                    }
                    "coulomb_velocity" => d.coulomb_velocity = num()?,
                    "integration_step" => {
                        self.robot.integration_step = num()?;
                        self.plant_step = self.robot.integration_step;
                    }
                    "noise_enabled" => self.robot.sensors.noise_enabled = parse_bool(name, value)?,
                    "noise_seed" => self.robot.sensors.noise_seed = num()? as u64,
                    "mocap_latency" => self.robot.sensors.mocap_latency = num()?,
                    _ => {
                        if let Some((p, i)) = indexed(
                            var,
                            &[
                                "actuator_mass",
                                "actuator_damping",
                                "actuator_breakaway",
                                "actuator_coulomb",
                            ],
                        ) {
                            let v = num()?;
                            match p {
                                "actuator_mass" => d.drive[i].mass = v,
                                "actuator_damping" => d.drive[i].damping = v,
                                "actuator_breakaway" => d.drive[i].breakaway = v,
                                _ => {
                                    d.drive[i].coulomb = v;
                                    self.base_coulomb[i] = v;
                                }
                            }
                        } else if let Some(i) =
                            AXES.iter().position(|a| var == format!("{a}_start"))
                        {
                            let mut s: Pose = self.robot.start;
                            s[i] = num()?;
                            self.robot.start = s;
                            self.x_r[i] = s[i];
                        } else {
                            return Err(unknown());
                        }
                    }
                }
            }
            "leg" => match var {
                // Every push scaled relative to the defaults (all components).
                "effort_scale" => {
                    let s = num()?;
                    let base = self.base_efforts.clone();
                    if let Effort::Pushes(p) = &mut self.leg.effort {
                        for (push, b) in p.iter_mut().zip(base) {
                            for (a, b) in push.amplitude.iter_mut().zip(b) {
                                *a = b * s;
                            }
                        }
                    }
                }
                // The peak internal-rotation moment of every push (N m).
                "push_Mz" => {
                    let v = num()?;
                    if let Effort::Pushes(p) = &mut self.leg.effort {
                        for push in p.iter_mut() {
                            push.amplitude[3] = v;
                        }
                    }
                    self.base_efforts = pushes(&self.leg);
                }
                "push_rise" | "push_hold" | "push_fall" => {
                    let v = num()?;
                    if let Effort::Pushes(p) = &mut self.leg.effort {
                        for push in p.iter_mut() {
                            match var {
                                "push_rise" => push.rise = v,
                                "push_hold" => push.hold = v,
                                _ => push.fall = v,
                            }
                        }
                    }
                }
                "leg_mass" => self.leg.mass = num()?,
                _ => {
                    if let Some(i) = AXES.iter().position(|a| var == format!("stiffness_{a}")) {
                        self.leg.stiffness[i] = num()?;
                    } else if let Some(i) = AXES.iter().position(|a| var == format!("damping_{a}"))
                    {
                        self.leg.damping[i] = num()?;
                    } else if let Some((k, field)) = var
                        .strip_prefix("push")
                        .and_then(|r| r.split_once('_'))
                        .and_then(|(k, f)| Some((k.parse::<usize>().ok()?, f)))
                    {
                        // The PatientLeg FMU's names: push{k}_start/rise/hold/fall/Fx/Fz/My/Mz.
                        let v = num()?;
                        let Effort::Pushes(p) = &mut self.leg.effort else {
                            return Err(unknown());
                        };
                        let push = p.get_mut(k.wrapping_sub(1)).ok_or_else(unknown)?;
                        match field {
                            "start" => push.start = v,
                            "rise" => push.rise = v,
                            "hold" => push.hold = v,
                            "fall" => push.fall = v,
                            _ => {
                                let i = WRENCH
                                    .iter()
                                    .position(|w| *w == field)
                                    .ok_or_else(unknown)?;
                                push.amplitude[i] = v;
                            }
                        }
                        self.base_efforts = pushes(&self.leg);
                    } else {
                        return Err(unknown());
                    }
                }
            },
            "experiment" => match var {
                "stop_time" => self.stop_time = num()?,
                "command_delay_steps" => self.command_delay_steps = num()? as usize,
                "saturate_drives" => self.saturate_drives = parse_bool(name, value)?,
                "stop_after_loss" => self.stop_after_loss = Some(num()?),
                _ => return Err(unknown()),
            },
            _ => return Err(unknown()),
        }
        Ok(())
    }

    /// The peak internal-rotation moment of the strongest push (N m, negative).
    pub fn peak_push_mz(&self) -> f64 {
        pushes(&self.leg).iter().map(|a| a[3]).fold(0.0, f64::min)
    }
}
