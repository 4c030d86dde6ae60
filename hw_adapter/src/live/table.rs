//! A live change checked against the controller FMU's variable table
//! (`fmu/admittance_controller/table`, the table its modelDescription is
//! generated from): the name must be a tunable parameter, the text must
//! be a value of its type, finite and within its bounds. What passes goes
//! to the FMU, which has the last word (it validates the whole parameter
//! set with the controller library and keeps the old value when it
//! refuses).

use model_description::{Causality, VarType, Variability, Variable};

/// Why a change is refused before it reaches the controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refusal {
    #[error(
        "`{name}`: no such variable in the controller FMU (`list` names the tunable parameters)"
    )]
    UnknownParameter { name: String },
    #[error("`{name}` is an {causality} of the controller FMU, not a parameter")]
    NotAParameter {
        name: &'static str,
        causality: &'static str,
    },
    #[error(
        "`{name}` is structural (fixed at initialization): it cannot change while the loop runs"
    )]
    Structural { name: &'static str },
    #[error("`{name}` = `{text}`: expected {expected}")]
    BadValue {
        name: &'static str,
        text: String,
        expected: &'static str,
    },
    #[error("`{name}` = {value}: not a finite number")]
    NotFinite { name: &'static str, value: f64 },
    #[error("`{name}` = {value}: must not be negative")]
    Negative { name: &'static str, value: f64 },
    #[error("`{name}` = {value}: outside its range {range}")]
    OutOfRange {
        name: &'static str,
        value: f64,
        range: String,
    },
}

/// A change that passed the table: the parameter and its value (Integer
/// and Boolean as whole numbers, as the exchange carries them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checked {
    pub name: &'static str,
    pub vr: u32,
    pub value: f64,
}

/// The controller FMU's variables, for checking changes by name.
pub struct Tunables {
    vars: Vec<Variable>,
}

impl Default for Tunables {
    fn default() -> Self {
        Tunables::new()
    }
}

impl Tunables {
    pub fn new() -> Tunables {
        Tunables {
            vars: admittance_controller_table::variables(),
        }
    }

    /// The tunable parameters' names, in value-reference order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.vars.iter().filter(|v| is_tunable(v)).map(|v| v.name)
    }

    /// The parameter of that name, tunable or not.
    pub fn parameter(&self, name: &str) -> Option<&Variable> {
        self.vars
            .iter()
            .find(|v| v.name == name && v.causality == Causality::Parameter)
    }

    /// Checks `name = text`.
    pub fn check(&self, name: &str, text: &str) -> Result<Checked, Refusal> {
        let Some(v) = self.vars.iter().find(|v| v.name == name) else {
            return Err(Refusal::UnknownParameter {
                name: name.to_string(),
            });
        };
        let name = v.name;
        match v.causality {
            Causality::Parameter => {}
            Causality::Input => {
                return Err(Refusal::NotAParameter {
                    name,
                    causality: "input",
                })
            }
            Causality::Output => {
                return Err(Refusal::NotAParameter {
                    name,
                    causality: "output",
                })
            }
            _ => {
                return Err(Refusal::NotAParameter {
                    name,
                    causality: "internal variable",
                })
            }
        }
        if !is_tunable(v) {
            return Err(Refusal::Structural { name });
        }
        let text = text.trim();
        let bad = |expected| Refusal::BadValue {
            name,
            text: text.to_string(),
            expected,
        };
        let value = match v.var_type {
            VarType::Real => {
                let x: f64 = text.parse().map_err(|_| bad("a number"))?;
                if !x.is_finite() {
                    return Err(Refusal::NotFinite { name, value: x });
                }
                x
            }
            VarType::Integer => match text.parse::<i32>() {
                Ok(i) => f64::from(i),
                // The anti-chatter mode also by its label (off, hysteresis, dwell).
                Err(_) if name == "anti_chatter" => {
                    controller::anti_chatter::AntiChatterMode::from_label(text)
                        .map(|m| f64::from(m.code()))
                        .ok_or_else(|| bad("off, hysteresis or dwell (0, 1, 2)"))?
                }
                Err(_) => return Err(bad("a whole number")),
            },
            VarType::Boolean => match text {
                "true" | "1" => 1.0,
                "false" | "0" => 0.0,
                _ => return Err(bad("true/false or 1/0")),
            },
        };
        if let Some(min) = v.min.filter(|m| value < *m) {
            if min == 0.0 {
                return Err(Refusal::Negative { name, value });
            }
            return Err(Refusal::OutOfRange {
                name,
                value,
                range: range_text(v),
            });
        }
        if v.max.is_some_and(|m| value > m) {
            return Err(Refusal::OutOfRange {
                name,
                value,
                range: range_text(v),
            });
        }
        Ok(Checked {
            name,
            vr: v.value_reference,
            value,
        })
    }

    /// One line per tunable parameter: name, type, bounds.
    pub fn describe(&self) -> Vec<String> {
        self.vars
            .iter()
            .filter(|v| is_tunable(v))
            .map(|v| {
                let t = match v.var_type {
                    VarType::Real => "Real",
                    VarType::Integer => "Integer",
                    VarType::Boolean => "Boolean",
                };
                match (v.min, v.max) {
                    (None, None) => format!("{} {t}", v.name),
                    _ => format!("{} {t} {}", v.name, range_text(v)),
                }
            })
            .collect()
    }
}

fn is_tunable(v: &Variable) -> bool {
    v.causality == Causality::Parameter && v.variability == Variability::Tunable
}

fn range_text(v: &Variable) -> String {
    let bound = |b: Option<f64>, inf: &str| b.map_or(inf.to_string(), |x| x.to_string());
    format!("[{}, {}]", bound(v.min, "-inf"), bound(v.max, "inf"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_are_checked_by_name_type_and_bounds() {
        let t = Tunables::new();
        let ok = t.check("Kp4", " 300000 ").unwrap();
        assert_eq!((ok.name, ok.value), ("Kp4", 300000.0));
        assert_eq!(ok.vr, admittance_controller_table::KP4);
        assert_eq!(t.check("selected_z", "false").unwrap().value, 0.0);
        assert_eq!(t.check("anti_chatter", "hysteresis").unwrap().value, 1.0);
        assert_eq!(t.check("anti_chatter_dwell", "40").unwrap().value, 40.0);

        let refused = |n: &str, v: &str| t.check(n, v).unwrap_err();
        assert!(matches!(
            refused("Kp9", "1"),
            Refusal::UnknownParameter { .. }
        ));
        assert_eq!(refused("R1", "0.3"), Refusal::Structural { name: "R1" });
        assert_eq!(refused("t_s", "0.02"), Refusal::Structural { name: "t_s" });
        assert!(matches!(
            refused("x_a", "0"),
            Refusal::NotAParameter {
                causality: "output",
                ..
            }
        ));
        assert!(matches!(refused("Kp4", "NaN"), Refusal::NotFinite { .. }));
        assert!(matches!(refused("Kp4", "inf"), Refusal::NotFinite { .. }));
        assert!(matches!(refused("Kp4", "-1"), Refusal::Negative { .. }));
        assert!(matches!(refused("Kp4", "fast"), Refusal::BadValue { .. }));
        let e = refused("Omega_lim", "120");
        assert!(e.to_string().contains("outside its range [0, 90]"), "{e}");
        assert!(matches!(
            refused("selected_x", "2"),
            Refusal::BadValue { .. }
        ));
        assert!(matches!(
            refused("anti_chatter_dwell", "1.5"),
            Refusal::BadValue { .. }
        ));
        assert!(t.names().any(|n| n == "k_z"));
        assert!(!t.names().any(|n| n == "R1"));
        assert!(t.describe().iter().any(|l| l == "Omega_lim Real [0, 90]"));
    }
}
