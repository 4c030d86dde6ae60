//! The in-process experiment's parameters, and `--set comp.var=value`
//! applied to them: `var` is looked up in the component's FMU table (type,
//! unit, bounds; see [`super::parameter`]) and applied by its value
//! reference, plus the few documented sweep conveniences of
//! [`super::parameter::EXTRAS`] (`robot.coulomb_scale`, `leg.effort_scale`, ...).

use controller::{ExtPinGate, Params};
use plant::{Effort, KneeRobotParams, LegParams};
use robot::{Pose, Robot};

use model_description::Variability;

use super::parameter::{Component, Target, Value};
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

/// Where `vr` sits in a group of value references.
fn slot<const N: usize>(group: &[u32; N], vr: u32) -> Option<usize> {
    group.iter().position(|&g| g == vr)
}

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

    /// Sets one parameter by its qualified name: a variable of the
    /// component's FMU table (parsed and range-checked as the table
    /// declares it) or one of the documented [`super::parameter::EXTRAS`].
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), ExperimentError> {
        let target = Target::lookup(name)?;
        let v = target.parse(name, value)?;
        match target {
            Target::Extra(e) => self.set_extra(e.component, e.name, v),
            Target::Variable {
                component,
                variable,
            } => {
                let vr = variable.value_reference;
                let applied = match component {
                    Component::Controller => {
                        // The tunables without a field here (the wrench
                        // conditioning, the selected axes, the anti-chatter
                        // option) by their name, the FMU's and the library's.
                        // Only the FMU's tunables: a structural parameter
                        // (geometry, limits) is refused by name below.
                        self.set_controller(vr, v)
                            || (variable.variability == Variability::Tunable
                                && self
                                    .controller
                                    .tunable
                                    .set_from_text(variable.name, value)
                                    .map(|()| true)
                                    .map_err(|e| ExperimentError::Controller(e.to_string()))?)
                    }
                    Component::Robot => self.set_robot(vr, v),
                    Component::Leg => self.set_leg(vr, v),
                    Component::Experiment => false,
                };
                if applied {
                    Ok(())
                } else {
                    Err(ExperimentError::NotSettable {
                        name: name.into(),
                        reason: "the in-process experiment does not vary this FMU variable",
                    })
                }
            }
        }
    }

    fn set_extra(
        &mut self,
        component: Component,
        name: &str,
        v: Value,
    ) -> Result<(), ExperimentError> {
        let x = v.real();
        match (component, name) {
            (Component::Robot, "coulomb_scale") => {
                for (k, drive) in self.robot.drives.drive.iter_mut().enumerate() {
                    drive.coulomb = self.base_coulomb[k] * x;
                }
            }
            (Component::Leg, "effort_scale") => {
                let base = self.base_efforts.clone();
                if let Effort::Pushes(p) = &mut self.leg.effort {
                    for (push, b) in p.iter_mut().zip(base) {
                        for (a, b) in push.amplitude.iter_mut().zip(b) {
                            *a = b * x;
                        }
                    }
                }
            }
            (Component::Leg, "push_Mz") => {
                if let Effort::Pushes(p) = &mut self.leg.effort {
                    for push in p.iter_mut() {
                        push.amplitude[3] = x;
                    }
                }
                self.base_efforts = pushes(&self.leg);
            }
            (Component::Leg, "push_rise" | "push_hold" | "push_fall") => {
                if let Effort::Pushes(p) = &mut self.leg.effort {
                    for push in p.iter_mut() {
                        match name {
                            "push_rise" => push.rise = x,
                            "push_hold" => push.hold = x,
                            _ => push.fall = x,
                        }
                    }
                }
            }
            (Component::Experiment, "stop_time") => self.stop_time = x,
            (Component::Experiment, "command_delay_steps") => self.command_delay_steps = x as usize,
            (Component::Experiment, "saturate_drives") => self.saturate_drives = v.boolean(),
            (Component::Experiment, "stop_after_loss") => self.stop_after_loss = Some(x),
            _ => {
                return Err(ExperimentError::NotSettable {
                    name: format!("{}.{name}", component.name()),
                    reason: "an extra without an effect (a defect of EXTRAS)",
                })
            }
        }
        Ok(())
    }

    /// A variable of the AdmittanceController table; false if the
    /// in-process loop has no field for it.
    fn set_controller(&mut self, vr: u32, v: Value) -> bool {
        use admittance_controller_table as c;
        let x = v.real();
        let t = &mut self.controller.tunable;
        match vr {
            c::AVOIDANCE => t.avoidance = v.boolean(),
            c::GATE_ON_OMEGA_C => {
                t.ext_pin_gate = if v.boolean() {
                    ExtPinGate::OmegaAAndC
                } else {
                    ExtPinGate::Published
                }
            }
            c::OMEGA_LIM => t.omega_lim_deg = x,
            c::V_D => t.v_d = x,
            c::T_S => self.controller.t_s = x,
            c::U_MAX => t.u_max = x,
            c::DERIVATIVE_FILTER_TIME => t.derivative_filter_time = x,
            _ => {
                let groups: [(&[u32; 4], &mut [f64; 4]); 9] = [
                    (&c::M_VRS, &mut t.admittance.m),
                    (&c::C_VRS, &mut t.admittance.c),
                    (&c::K_VRS, &mut t.admittance.k),
                    (&c::KP_VRS, &mut t.kp),
                    (&c::KD_VRS, &mut t.kd),
                    (&c::NV_VRS, &mut t.force_per_volt),
                    (&c::DEAD_ZONE_VRS, &mut t.dead_zone),
                    (&c::X_R_VRS, &mut self.x_r),
                    (&c::F_R_VRS, &mut self.f_r),
                ];
                for (group, field) in groups {
                    if let Some(i) = slot(group, vr) {
                        field[i] = x;
                        return true;
                    }
                }
                return false;
            }
        }
        true
    }

    /// A variable of the KneeRobot table.
    fn set_robot(&mut self, vr: u32, v: Value) -> bool {
        use knee_robot_table as k;
        let x = v.real();
        let d = &mut self.robot.drives;
        match vr {
            k::COULOMB_VELOCITY => d.coulomb_velocity = x,
            k::INTEGRATION_STEP => {
                self.robot.integration_step = x;
                self.plant_step = x;
            }
            k::NOISE_ENABLED => self.robot.sensors.noise_enabled = v.boolean(),
            // As the FMU reads its Integer seed.
            k::NOISE_SEED => self.robot.sensors.noise_seed = x as i64 as u64,
            k::MOCAP_LATENCY => self.robot.sensors.mocap_latency = x,
            _ => {
                if let Some(i) = slot(&k::MASS_VRS, vr) {
                    d.drive[i].mass = x;
                } else if let Some(i) = slot(&k::DAMPING_VRS, vr) {
                    d.drive[i].damping = x;
                } else if let Some(i) = slot(&k::BREAKAWAY_VRS, vr) {
                    d.drive[i].breakaway = x;
                } else if let Some(i) = slot(&k::COULOMB_VRS, vr) {
                    d.drive[i].coulomb = x;
                    self.base_coulomb[i] = x;
                } else if let Some(i) = slot(&k::START_VRS, vr) {
                    let mut s: Pose = self.robot.start;
                    s[i] = x;
                    self.robot.start = s;
                    self.x_r[i] = x;
                } else {
                    return false;
                }
            }
        }
        true
    }

    /// A variable of the PatientLeg table.
    fn set_leg(&mut self, vr: u32, v: Value) -> bool {
        use patient_leg_table as l;
        let x = v.real();
        if vr == l::LEG_MASS {
            self.leg.mass = x;
        } else if let Some(i) = slot(&l::STIFFNESS_VRS, vr) {
            self.leg.stiffness[i] = x;
        } else if let Some(i) = slot(&l::DAMPING_VRS, vr) {
            self.leg.damping[i] = x;
        } else if let Some((k, field)) = l::PUSH_VRS
            .iter()
            .enumerate()
            .find_map(|(k, push)| Some((k, slot(push, vr)?)))
        {
            // push{k}_start, _rise, _hold, _fall, _Fx, _Fz, _My, _Mz.
            let Effort::Pushes(p) = &mut self.leg.effort else {
                return false;
            };
            let Some(push) = p.get_mut(k) else {
                return false;
            };
            match field {
                0 => push.start = x,
                1 => push.rise = x,
                2 => push.hold = x,
                3 => push.fall = x,
                axis => push.amplitude[axis - 4] = x,
            }
            self.base_efforts = pushes(&self.leg);
        } else {
            return false;
        }
        true
    }

    /// The peak internal-rotation moment of the strongest push (N m, negative).
    pub fn peak_push_mz(&self) -> f64 {
        pushes(&self.leg).iter().map(|a| a[3]).fold(0.0, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot::{POSE_AXES, WRENCH_AXES};

    /// Every name the experiment has accepted keeps working, and lands in
    /// the field it always did.
    #[test]
    fn the_names_of_the_tables_reach_their_fields() {
        let mut names: Vec<String> = [
            "controller.avoidance=0",
            "controller.ext_pin_gate_c=1",
            "controller.Omega_lim=2.5",
            "controller.v_d=0.004",
            "controller.t_s=0.02",
            "controller.u_max=9",
            "controller.derivative_filter_time=0.003",
            "robot.coulomb_scale=0.5",
            "robot.coulomb_velocity=0.001",
            "robot.integration_step=0.0005",
            "robot.noise_enabled=false",
            "robot.noise_seed=12345",
            "robot.mocap_latency=0.0123",
            "leg.effort_scale=1.1",
            "leg.push_Mz=-8",
            "leg.push_rise=1",
            "leg.push_hold=1",
            "leg.push_fall=1",
            "leg.leg_mass=5",
            "experiment.stop_time=10",
            "experiment.command_delay_steps=2",
            "experiment.saturate_drives=false",
            "experiment.stop_after_loss=1",
        ]
        .map(String::from)
        .to_vec();
        for a in POSE_AXES {
            for p in ["m_", "c_", "k_"] {
                names.push(format!("controller.{p}{a}=3"));
            }
            names.push(format!("controller.{a}_r=0.01"));
            names.push(format!("robot.{a}_start=0.01"));
            names.push(format!("leg.stiffness_{a}=10"));
            names.push(format!("leg.damping_{a}=10"));
        }
        for w in WRENCH_AXES {
            names.push(format!("controller.deadZone_{w}=0.1"));
            names.push(format!("controller.{w}_r=0.1"));
            names.push(format!("leg.push1_{w}=0.1"));
        }
        for i in 1..=4 {
            for p in ["Kp", "Kd", "forcePerVolt"] {
                names.push(format!("controller.{p}{i}=10"));
            }
            for p in ["mass", "damping", "coulomb", "breakaway"] {
                names.push(format!("robot.actuator_{p}{i}=1"));
            }
        }
        for f in ["start", "rise", "hold", "fall"] {
            names.push(format!("leg.push2_{f}=1"));
        }
        let paper = ExperimentConfig::paper();
        for n in &names {
            let mut c = ExperimentConfig::paper();
            c.set_from_text(n).unwrap_or_else(|e| panic!("{n}: {e}"));
            let changed = format!("{:?}", c.controller) != format!("{:?}", paper.controller)
                || format!("{:?}", c.robot) != format!("{:?}", paper.robot)
                || format!("{:?}", c.leg) != format!("{:?}", paper.leg)
                || c.x_r != paper.x_r
                || c.f_r != paper.f_r
                || c.stop_time != paper.stop_time
                || c.command_delay_steps != paper.command_delay_steps
                || c.saturate_drives != paper.saturate_drives
                || c.stop_after_loss != paper.stop_after_loss;
            assert!(changed, "{n} changed nothing");
        }
        let mut c = ExperimentConfig::paper();
        c.set("controller.Kp3", "12.5").unwrap();
        assert_eq!(c.controller.tunable.kp[2], 12.5);
        c.set("robot.actuator_coulomb2", "40").unwrap();
        c.set("robot.coulomb_scale", "0.5").unwrap();
        assert_eq!(c.robot.drives.drive[1].coulomb, 20.0);
        c.set("leg.push2_Mz", "-4").unwrap();
        let Effort::Pushes(p) = &c.leg.effort else {
            panic!("the paper's patient pushes")
        };
        assert_eq!(p[1].amplitude[3], -4.0);
    }

    #[test]
    fn bad_names_and_values_are_named() {
        let mut c = ExperimentConfig::paper();
        for (a, want) in [
            ("controller.nonsense=1", "unknown parameter"),
            ("controller.minOmega_c=1", "an output"),
            ("controller.R1=0.3", "does not vary"),
            ("robot.integration_step=1", "outside"),
            ("controller.avoidance=maybe", "true/false"),
            ("robot.noise_seed=1.5", "whole number"),
            ("leg.leg_mass=NaN", "finite"),
            ("nocomponent=1", "unknown parameter"),
        ] {
            let e = c.set_from_text(a).unwrap_err().to_string();
            assert!(e.contains(want), "{a}: {e}");
        }
    }
}
