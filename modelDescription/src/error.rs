//! Problems found in a variable table before any XML is written.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum TableError {
    #[error("{fmu}: variable name {name:?} is used twice")]
    DuplicateName {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: value reference {vr} is used by {first:?} and {second:?}")]
    DuplicateValueReference {
        fmu: &'static str,
        vr: u32,
        first: &'static str,
        second: &'static str,
    },
    #[error("{fmu}: value reference 0 of {name:?} is reserved for `time`")]
    ReservedValueReference {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: variable {name:?} needs a start value (it is an input or a parameter)")]
    MissingStart {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: variable {name:?} is an output and must not have a start value")]
    UnexpectedStart {
        fmu: &'static str,
        name: &'static str,
    },
    #[error(
        "{fmu}: start value of {name:?} has type {found:?}, the variable has type {expected:?}"
    )]
    StartTypeMismatch {
        fmu: &'static str,
        name: &'static str,
        expected: crate::VarType,
        found: crate::VarType,
    },
    #[error("{fmu}: variable {name:?} has a non-finite start, min or max")]
    NotFinite {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: start value {start} of {name:?} is outside [{min}, {max}]")]
    StartOutOfRange {
        fmu: &'static str,
        name: &'static str,
        start: f64,
        min: f64,
        max: f64,
    },
    #[error("{fmu}: display unit {display:?} of {name:?} is not a display unit of {unit:?}")]
    UnknownDisplayUnit {
        fmu: &'static str,
        name: &'static str,
        display: &'static str,
        unit: &'static str,
    },
    #[error("{fmu}: variable {name:?} has a display unit but no unit")]
    DisplayUnitWithoutUnit {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: variable {name:?} has min/max/unit, which only Real variables may have")]
    AttributeOnNonReal {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: output {name:?} depends on value reference {vr}, which is not an input")]
    DependencyNotInput {
        fmu: &'static str,
        name: &'static str,
        vr: u32,
    },
    #[error("{fmu}: variable {name:?} has an empty description")]
    MissingDescription {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: variable name {name:?} is empty or has control characters")]
    BadName {
        fmu: &'static str,
        name: &'static str,
    },
    #[error("{fmu}: variable {name:?}: {problem}")]
    IllegalCombination {
        fmu: &'static str,
        name: &'static str,
        problem: fmi_schema::CombinationError,
    },
    #[error("{fmu}: {} problems:{}", problems.len(), list(problems))]
    Several {
        fmu: &'static str,
        problems: Vec<TableError>,
    },
    #[error("{fmu}: two units are named {name:?} with different definitions")]
    ConflictingUnits {
        fmu: &'static str,
        name: &'static str,
    },
}

/// One problem per line, for [`TableError::Several`].
fn list(problems: &[TableError]) -> String {
    problems.iter().map(|p| format!("\n  {p}")).collect()
}
