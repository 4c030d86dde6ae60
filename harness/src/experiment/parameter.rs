//! `comp.var=value` looked up in the FMUs' variable tables: the table says
//! whether `var` exists, its type, unit and bounds, and whether it is a
//! parameter or an input (which the experiment holds constant). The value is
//! parsed and checked here, once, from that declaration; only the few sweep
//! conveniences that are not FMU variables are named in this crate
//! ([`EXTRAS`]).

use std::sync::OnceLock;

use model_description::{Causality, FmuDescription, VarType, Variable};

use super::ExperimentError;

/// The components of the knee system, by the names of `--set comp.var`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    /// `controller.*`: the AdmittanceController FMU's variables.
    Controller,
    /// `robot.*`: the KneeRobot FMU's variables.
    Robot,
    /// `leg.*`: the PatientLeg FMU's variables.
    Leg,
    /// `experiment.*`: settings of the run itself (no FMU).
    Experiment,
}

impl Component {
    pub fn from_name(name: &str) -> Option<Component> {
        Some(match name {
            "controller" => Component::Controller,
            "robot" => Component::Robot,
            "leg" => Component::Leg,
            "experiment" => Component::Experiment,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Component::Controller => "controller",
            Component::Robot => "robot",
            Component::Leg => "leg",
            Component::Experiment => "experiment",
        }
    }

    /// The component's FMU table (`None` for `experiment`).
    pub fn table(self) -> Option<&'static FmuDescription> {
        static CONTROLLER: OnceLock<FmuDescription> = OnceLock::new();
        static ROBOT: OnceLock<FmuDescription> = OnceLock::new();
        static LEG: OnceLock<FmuDescription> = OnceLock::new();
        Some(match self {
            Component::Controller => {
                CONTROLLER.get_or_init(admittance_controller_table::description)
            }
            Component::Robot => ROBOT.get_or_init(knee_robot_table::description),
            Component::Leg => LEG.get_or_init(patient_leg_table::description),
            Component::Experiment => return None,
        })
    }
}

/// A named setting that is not an FMU variable: what it does, its type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extra {
    pub component: Component,
    pub name: &'static str,
    pub var_type: VarType,
    pub min: Option<f64>,
    pub description: &'static str,
}

const fn extra(
    component: Component,
    name: &'static str,
    var_type: VarType,
    min: Option<f64>,
    description: &'static str,
) -> Extra {
    Extra {
        component,
        name,
        var_type,
        min,
        description,
    }
}

/// The conveniences of `--set` and sweep specs beyond the FMUs' variables
/// (checked before the tables), each expanded into the FMU variables it
/// stands for or a setting of the run ([`super::settings`]).
pub const EXTRAS: [Extra; 7] = [
    extra(
        Component::Robot,
        "coulomb_scale",
        VarType::Real,
        Some(0.0),
        "Coulomb friction of all four drives as a multiple of the configured (default) values",
    ),
    extra(
        Component::Leg,
        "push_Mz",
        VarType::Real,
        None,
        "the peak internal-rotation moment Mz of every push (N m)",
    ),
    extra(
        Component::Leg,
        "push_rise",
        VarType::Real,
        Some(0.0),
        "the rise time of every push (s)",
    ),
    extra(
        Component::Leg,
        "push_hold",
        VarType::Real,
        Some(0.0),
        "the hold time of every push (s)",
    ),
    extra(
        Component::Leg,
        "push_fall",
        VarType::Real,
        Some(0.0),
        "the fall time of every push (s)",
    ),
    extra(
        Component::Experiment,
        "stop_time",
        VarType::Real,
        Some(0.0),
        "simulated time of a run (s)",
    ),
    extra(
        Component::Experiment,
        "stop_after_loss",
        VarType::Real,
        Some(0.0),
        "end a run this long after control was lost (s)",
    ),
];

/// A parsed value, typed as its declaration says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    /// The number (Booleans as 0 / 1).
    pub fn real(self) -> f64 {
        match self {
            Value::Real(v) => v,
            Value::Integer(v) => v as f64,
            Value::Boolean(b) => f64::from(u8::from(b)),
        }
    }

    pub fn boolean(self) -> bool {
        match self {
            Value::Boolean(b) => b,
            other => other.real() != 0.0,
        }
    }
}

/// What a `comp.var` names.
#[derive(Debug, Clone, Copy)]
pub enum Target {
    /// A variable of the component's FMU table.
    Variable {
        component: Component,
        variable: &'static Variable,
    },
    /// One of [`EXTRAS`].
    Extra(&'static Extra),
}

impl Target {
    /// Looks `comp.var` up: an extra, else the component's table (its
    /// parameters and inputs; outputs cannot be set).
    pub fn lookup(name: &str) -> Result<Target, ExperimentError> {
        let unknown = || ExperimentError::UnknownParameter(name.into());
        let (comp, var) = name.split_once('.').ok_or_else(unknown)?;
        let component = Component::from_name(comp).ok_or_else(unknown)?;
        if let Some(e) = EXTRAS
            .iter()
            .find(|e| e.component == component && e.name == var)
        {
            return Ok(Target::Extra(e));
        }
        let variable = component
            .table()
            .and_then(|t| t.variables.iter().find(|v| v.name == var))
            .ok_or_else(unknown)?;
        match variable.causality {
            Causality::Parameter | Causality::Input => Ok(Target::Variable {
                component,
                variable,
            }),
            _ => Err(ExperimentError::NotSettable {
                name: name.into(),
                reason: "an output of the FMU",
            }),
        }
    }

    fn declaration(&self) -> (VarType, Option<f64>, Option<f64>) {
        match self {
            Target::Variable { variable, .. } => (variable.var_type, variable.min, variable.max),
            Target::Extra(e) => (e.var_type, e.min, None),
        }
    }

    /// Parses `text` as the declaration's type and checks it against its bounds.
    pub fn parse(&self, name: &str, text: &str) -> Result<Value, ExperimentError> {
        let (var_type, min, max) = self.declaration();
        let bad = |expected| ExperimentError::BadValue {
            name: name.into(),
            value: text.into(),
            expected,
        };
        let t = text.trim();
        let value = match var_type {
            VarType::Boolean => Value::Boolean(match t {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad("true/false or 1/0")),
            }),
            VarType::Real => Value::Real(
                t.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad("a finite number"))?,
            ),
            VarType::Integer => {
                // Sweep specs write their numbers as floats ("3" or "3.0").
                let x = t
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX))
                    .ok_or_else(|| bad("a whole number"))?;
                Value::Integer(x as i32)
            }
        };
        let x = value.real();
        if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
            return Err(ExperimentError::OutOfRange {
                name: name.into(),
                value: x,
                min: min.unwrap_or(f64::NEG_INFINITY),
                max: max.unwrap_or(f64::INFINITY),
            });
        }
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extras_are_not_fmu_variables() {
        for e in &EXTRAS {
            let in_table = e
                .component
                .table()
                .is_some_and(|t| t.variables.iter().any(|v| v.name == e.name));
            assert!(!in_table, "{}.{}", e.component.name(), e.name);
        }
    }

    #[test]
    fn lookups_follow_the_tables() {
        let t = Target::lookup("controller.Omega_lim").unwrap();
        assert_eq!(
            t.parse("controller.Omega_lim", "2.5").unwrap(),
            Value::Real(2.5)
        );
        assert!(matches!(
            Target::lookup("controller.minOmega_c"),
            Err(ExperimentError::NotSettable { .. })
        ));
        assert!(matches!(
            Target::lookup("robot.nonsense"),
            Err(ExperimentError::UnknownParameter(_))
        ));
        let seed = Target::lookup("robot.noise_seed").unwrap();
        assert_eq!(
            seed.parse("robot.noise_seed", "3.0").unwrap(),
            Value::Integer(3)
        );
        assert!(seed.parse("robot.noise_seed", "3.5").is_err());
        let step = Target::lookup("robot.integration_step").unwrap();
        assert!(matches!(
            step.parse("robot.integration_step", "1"),
            Err(ExperimentError::OutOfRange { .. })
        ));
        let b = Target::lookup("controller.avoidance").unwrap();
        assert_eq!(
            b.parse("controller.avoidance", "0").unwrap(),
            Value::Boolean(false)
        );
        assert!(b.parse("controller.avoidance", "yes").is_err());
    }
}
