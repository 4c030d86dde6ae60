//! `comp.var=value` applied to a knee system: each name is looked up in its
//! component's FMU table ([`super::parameter`]: type, bounds, causality), so
//! a bad name or value is refused before the run, naming it; FMU variables
//! are bound to the system's component, the [`super::parameter::EXTRAS`]
//! are expanded into the FMU variables they stand for, and `experiment.*`
//! go to the run's own [`RunControl`].

use cosim::SystemSpec;
use model_description::Start;

use super::parameter::{Component, Extra, Target, Value};
use super::ExperimentError;

/// What a run records, one row per controller cycle.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Recording {
    /// Every number and boolean variable of every component (the CSVs).
    #[default]
    Everything,
    /// Only [`crate::report::ANALYSED_COLUMNS`], what the report needs
    /// (a sweep's runs, whose tables are analysed and dropped).
    Analysed,
}

/// How long a run goes, what ends it early and what it records.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunControl {
    /// Simulated time (s); `None`: the system's stop time.
    pub stop_time: Option<f64>,
    /// End the run this long (s) after control was lost (sweeps: the rest
    /// of a lost run says nothing more); `None` runs to the stop time.
    pub stop_after_loss: Option<f64>,
    pub recording: Recording,
}

/// Applies assignments in order to one system and one run.
#[derive(Debug)]
pub struct Assignments<'a> {
    sys: &'a mut SystemSpec,
    pub control: RunControl,
    /// The drives' Coulomb forces set by name so far, which
    /// `robot.coulomb_scale` scales (else the FMU's start values).
    coulomb: [Option<f64>; 4],
}

/// The name of the table variable with value reference `vr`.
fn name_of(component: Component, vr: u32) -> Result<&'static str, ExperimentError> {
    component
        .table()
        .and_then(|t| t.variables.iter().find(|v| v.value_reference == vr))
        .map(|v| v.name)
        .ok_or_else(|| {
            ExperimentError::Cosim(format!(
                "the {} table has no value reference {vr}",
                component.name()
            ))
        })
}

/// A value as the cosim binding parses it back exactly (`{}` of an f64 is
/// its shortest round-trip text).
fn text(v: Value) -> String {
    match v {
        Value::Real(x) => format!("{x}"),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

impl<'a> Assignments<'a> {
    pub fn new(sys: &'a mut SystemSpec, control: RunControl) -> Assignments<'a> {
        Assignments {
            sys,
            control,
            coulomb: [None; 4],
        }
    }

    /// Applies `comp.var=value`.
    pub fn apply(&mut self, assignment: &str) -> Result<(), ExperimentError> {
        let (name, value) =
            assignment
                .split_once('=')
                .ok_or_else(|| ExperimentError::BadValue {
                    name: assignment.into(),
                    value: String::new(),
                    expected: "comp.var=value",
                })?;
        let (name, value) = (name.trim(), value.trim());
        let target = Target::lookup(name)?;
        let v = target.parse(name, value)?;
        match target {
            Target::Extra(e) => self.extra(e, v),
            Target::Variable {
                component,
                variable,
            } => {
                if component == Component::Robot {
                    if let Some(i) = knee_robot_table::COULOMB_VRS
                        .iter()
                        .position(|&vr| vr == variable.value_reference)
                    {
                        self.coulomb[i] = Some(v.real());
                    }
                }
                self.bind(component, variable.name, v)
            }
        }
    }

    fn bind(&mut self, component: Component, var: &str, v: Value) -> Result<(), ExperimentError> {
        let assignment = format!("{}.{var}={}", component.name(), text(v));
        self.sys
            .set_from_text(&assignment)
            .map_err(|e| ExperimentError::Cosim(format!("--set {assignment}: {e}")))
    }

    /// The start value of a Real table variable.
    fn start(component: Component, vr: u32) -> Result<f64, ExperimentError> {
        component
            .table()
            .and_then(|t| t.variables.iter().find(|v| v.value_reference == vr))
            .and_then(|v| match v.start {
                Some(Start::Real(x)) => Some(x),
                _ => None,
            })
            .ok_or_else(|| {
                ExperimentError::Cosim(format!(
                    "{}: value reference {vr} has no Real start value",
                    component.name()
                ))
            })
    }

    fn extra(&mut self, e: &Extra, v: Value) -> Result<(), ExperimentError> {
        let x = v.real();
        match (e.component, e.name) {
            (Component::Robot, "coulomb_scale") => {
                for (i, &vr) in knee_robot_table::COULOMB_VRS.iter().enumerate() {
                    let base = match self.coulomb[i] {
                        Some(c) => c,
                        None => Self::start(Component::Robot, vr)?,
                    };
                    let name = name_of(Component::Robot, vr)?;
                    self.bind(Component::Robot, name, Value::Real(base * x))?;
                }
            }
            (Component::Leg, "push_Mz" | "push_rise" | "push_hold" | "push_fall") => {
                // push{k}_start, _rise, _hold, _fall, _Fx, _Fz, _My, _Mz.
                let field = match e.name {
                    "push_rise" => 1,
                    "push_hold" => 2,
                    "push_fall" => 3,
                    _ => 7,
                };
                for push in patient_leg_table::PUSH_VRS {
                    let name = name_of(Component::Leg, push[field])?;
                    self.bind(Component::Leg, name, Value::Real(x))?;
                }
            }
            (Component::Experiment, "stop_time") => self.control.stop_time = Some(x),
            (Component::Experiment, "stop_after_loss") => self.control.stop_after_loss = Some(x),
            _ => {
                return Err(ExperimentError::NotSettable {
                    name: format!("{}.{}", e.component.name(), e.name),
                    reason: "an extra without an effect (a defect of EXTRAS)",
                })
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot::{POSE_AXES, WRENCH_AXES};

    fn system() -> SystemSpec {
        knee_system::in_process_system().unwrap()
    }

    /// The value bound to `comp.var`, if any.
    fn bound(sys: &SystemSpec, comp: &str, var: &str) -> Option<fmi_import::Value> {
        let ci = sys.component_index(comp).unwrap();
        let c = &sys.components[ci];
        let vi = c.variables().iter().position(|v| v.name == var).unwrap();
        c.parameters
            .iter()
            .find(|(i, _, _)| *i == vi)
            .map(|(_, v, _)| v.clone())
    }

    fn real(sys: &SystemSpec, comp: &str, var: &str) -> f64 {
        match bound(sys, comp, var) {
            Some(fmi_import::Value::Real(x)) => x,
            other => panic!("{comp}.{var}: {other:?}"),
        }
    }

    /// Every name the experiment and the sweeps take is bound to the
    /// system's component.
    #[test]
    fn the_names_of_the_tables_and_the_extras_are_applied() {
        let mut names: Vec<String> = [
            "controller.avoidance=0",
            "controller.ext_pin_gate_c=1",
            "controller.anti_chatter=1",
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
            "robot.noise_seed=3.0",
            "robot.mocap_latency=0.0123",
            "leg.effort_scale=1.1",
            "leg.push_Mz=-8",
            "leg.push_rise=1",
            "leg.push_hold=1",
            "leg.push_fall=1",
            "leg.leg_mass=5",
            "experiment.stop_time=10",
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
        for n in &names {
            let mut sys = system();
            let before = format!("{:?}", sys.components);
            let mut a = Assignments::new(&mut sys, RunControl::default());
            a.apply(n).unwrap_or_else(|e| panic!("{n}: {e}"));
            let control = a.control;
            let changed =
                format!("{:?}", sys.components) != before || control != RunControl::default();
            assert!(changed, "{n} changed nothing");
        }
    }

    #[test]
    fn the_extras_expand_into_the_fmu_variables() {
        let mut sys = system();
        let mut a = Assignments::new(&mut sys, RunControl::default());
        a.apply("robot.actuator_coulomb2=40").unwrap();
        a.apply("robot.coulomb_scale=0.5").unwrap();
        // Twice: relative to the configured forces, not compounded.
        a.apply("robot.coulomb_scale=0.5").unwrap();
        a.apply("leg.push_Mz=-4").unwrap();
        a.apply("leg.push_hold=2.5").unwrap();
        a.apply("experiment.stop_time=12").unwrap();
        a.apply("experiment.stop_after_loss=1.5").unwrap();
        assert_eq!(
            a.control,
            RunControl {
                stop_time: Some(12.0),
                stop_after_loss: Some(1.5),
                recording: Recording::Everything,
            }
        );
        let start = |i: usize| {
            Assignments::start(Component::Robot, knee_robot_table::COULOMB_VRS[i]).unwrap()
        };
        assert!(start(0) > 0.0);
        assert_eq!(real(&sys, "robot", "actuator_coulomb1"), start(0) * 0.5);
        assert_eq!(real(&sys, "robot", "actuator_coulomb2"), 20.0);
        assert_eq!(real(&sys, "robot", "actuator_coulomb4"), start(3) * 0.5);
        for k in 1..=patient_leg_table::PUSH_VRS.len() {
            assert_eq!(real(&sys, "leg", &format!("push{k}_Mz")), -4.0);
            assert_eq!(real(&sys, "leg", &format!("push{k}_hold")), 2.5);
        }
    }

    #[test]
    fn bad_names_and_values_are_named() {
        let mut sys = system();
        let mut a = Assignments::new(&mut sys, RunControl::default());
        for (s, want) in [
            ("controller.nonsense=1", "unknown parameter"),
            ("controller.minOmega_c=1", "an output"),
            ("robot.integration_step=1", "outside"),
            ("controller.avoidance=maybe", "true/false"),
            ("robot.noise_seed=1.5", "whole number"),
            ("leg.leg_mass=NaN", "finite"),
            ("experiment.command_delay_steps=2", "unknown parameter"),
            ("nocomponent=1", "unknown parameter"),
            ("controller.v_d", "comp.var=value"),
        ] {
            let e = a.apply(s).unwrap_err().to_string();
            assert!(e.contains(want), "{s}: {e}");
        }
    }
}
