//! Checks of a variable table: the rules of FMI 2.0/3.0 and of FMPy's
//! validation that can be decided from the table alone (among them the
//! legal causality/variability/initial combinations), so that a mistake
//! fails a unit test naming the variable rather than an importer at run
//! time. Every problem is reported, not only the first.

use std::collections::BTreeMap;

use crate::error::TableError;
use crate::model_info::FmuDescription;
use crate::units::Unit;
use crate::variable::{Causality, Dependencies, Start, VarType};
use fmi_schema::{check_combination, FmiVersion};

/// Value reference of the independent variable `time`, added by the writers.
pub const TIME_VALUE_REFERENCE: u32 = 0;

impl FmuDescription {
    /// Every rule a table must satisfy. All problems are reported, not the
    /// first: one is returned as itself, several as [`TableError::Several`].
    pub fn validate(&self) -> Result<(), TableError> {
        let mut problems = self.problems();
        match problems.len() {
            0 => Ok(()),
            1 => Err(problems.remove(0)),
            _ => Err(TableError::Several {
                fmu: self.info.model_name,
                problems,
            }),
        }
    }

    /// Every violation of the rules, in table order.
    pub fn problems(&self) -> Vec<TableError> {
        let fmu = self.info.model_name;
        let mut problems = Vec::new();
        let mut names = BTreeMap::new();
        let mut vrs: BTreeMap<u32, &'static str> = BTreeMap::new();
        for v in &self.variables {
            let mut report = |e: TableError| problems.push(e);
            if v.name.is_empty() || v.name.chars().any(char::is_control) || v.name == "time" {
                report(TableError::BadName { fmu, name: v.name });
            }
            if names.insert(v.name, ()).is_some() {
                report(TableError::DuplicateName { fmu, name: v.name });
            }
            if v.value_reference == TIME_VALUE_REFERENCE {
                report(TableError::ReservedValueReference { fmu, name: v.name });
            }
            if let Some(first) = vrs.insert(v.value_reference, v.name) {
                report(TableError::DuplicateValueReference {
                    fmu,
                    vr: v.value_reference,
                    first,
                    second: v.name,
                });
            }
            if v.description.trim().is_empty() {
                report(TableError::MissingDescription { fmu, name: v.name });
            }
            // FMPy's table of legal (causality, variability, initial), the
            // same for both standards for the causalities a table can have.
            if let Err(problem) =
                check_combination(FmiVersion::V3, v.causality, v.variability, v.initial)
            {
                report(TableError::IllegalCombination {
                    fmu,
                    name: v.name,
                    problem,
                });
            }
            let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter);
            match (&v.start, needs_start) {
                (None, true) => report(TableError::MissingStart { fmu, name: v.name }),
                (Some(_), false) if v.causality == Causality::Output => {
                    report(TableError::UnexpectedStart { fmu, name: v.name })
                }
                _ => {}
            }
            if let Some(start) = &v.start {
                if start.var_type() != v.var_type {
                    report(TableError::StartTypeMismatch {
                        fmu,
                        name: v.name,
                        expected: v.var_type,
                        found: start.var_type(),
                    });
                }
            }
            if v.var_type != VarType::Real
                && (v.unit.is_some() || v.min.is_some() || v.max.is_some())
            {
                report(TableError::AttributeOnNonReal { fmu, name: v.name });
            }
            let start_real = match v.start {
                Some(Start::Real(x)) => Some(x),
                _ => None,
            };
            if [start_real, v.min, v.max]
                .iter()
                .flatten()
                .any(|x| !x.is_finite())
            {
                report(TableError::NotFinite { fmu, name: v.name });
            } else if let Some(x) = start_real {
                let (lo, hi) = (
                    v.min.unwrap_or(f64::NEG_INFINITY),
                    v.max.unwrap_or(f64::INFINITY),
                );
                if x < lo || x > hi {
                    report(TableError::StartOutOfRange {
                        fmu,
                        name: v.name,
                        start: x,
                        min: lo,
                        max: hi,
                    });
                }
            }
            match (v.unit, v.display_unit) {
                (None, Some(_)) => report(TableError::DisplayUnitWithoutUnit { fmu, name: v.name }),
                (Some(u), Some(d)) if !u.display_units.iter().any(|x| x.name == d) => {
                    report(TableError::UnknownDisplayUnit {
                        fmu,
                        name: v.name,
                        display: d,
                        unit: u.name,
                    })
                }
                _ => {}
            }
        }
        for v in &self.variables {
            for deps in [&v.output_dependencies, &v.initial_dependencies] {
                if let Dependencies::On(list) = deps {
                    for vr in list {
                        let is_input = self
                            .variables
                            .iter()
                            .any(|w| w.value_reference == *vr && w.causality == Causality::Input);
                        if !is_input {
                            problems.push(TableError::DependencyNotInput {
                                fmu,
                                name: v.name,
                                vr: *vr,
                            });
                        }
                    }
                }
            }
        }
        if let Err(e) = self.units() {
            problems.push(e);
        }
        problems
    }

    /// The units the variables use, sorted by name, each once.
    pub fn units(&self) -> Result<Vec<&'static Unit>, TableError> {
        let mut units: BTreeMap<&'static str, &'static Unit> = BTreeMap::new();
        for u in self.variables.iter().filter_map(|v| v.unit) {
            if let Some(prev) = units.insert(u.name, u) {
                if prev != u {
                    return Err(TableError::ConflictingUnits {
                        fmu: self.info.model_name,
                        name: u.name,
                    });
                }
            }
        }
        Ok(units.into_values().collect())
    }

    /// The variable with this value reference.
    pub fn variable(&self, vr: u32) -> Option<&crate::Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The variable with this name.
    pub fn variable_by_name(&self, name: &str) -> Option<&crate::Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}
