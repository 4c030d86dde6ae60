//! Why a call of the FMI API failed. Every variant becomes an error status
//! and a log message through the importer's callback; none is a panic.

use thiserror::Error;

use crate::instance::State;
use model_description::{Causality, VarType, Variability};

#[derive(Debug, Error, Clone, PartialEq)]
pub enum FmiError {
    #[error("{function} is not allowed in state {state:?}")]
    WrongState {
        function: &'static str,
        state: State,
    },
    #[error("{function}: argument {argument} is a null pointer")]
    NullPointer {
        function: &'static str,
        argument: &'static str,
    },
    #[error("{function}: value reference {vr} does not exist")]
    UnknownValueReference { function: &'static str, vr: u32 },
    #[error("{function}: value reference {vr} ({name}) is of type {actual:?}, not {requested}")]
    TypeMismatch {
        function: &'static str,
        vr: u32,
        name: &'static str,
        actual: VarType,
        requested: &'static str,
    },
    #[error("{function}: {name} (causality {causality:?}, variability {variability:?}) cannot be set in state {state:?}")]
    NotSettable {
        function: &'static str,
        name: &'static str,
        causality: Causality,
        variability: Variability,
        state: State,
    },
    #[error("{function}: the value of {name} must be a finite number, got {value}")]
    NotFinite {
        function: &'static str,
        name: &'static str,
        value: f64,
    },
    #[error("{function}: {name} = {value} is outside its range [{min}, {max}]")]
    OutOfRange {
        function: &'static str,
        name: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("{function}: nValues = {n_values} does not match nValueReferences = {n_value_references} (all variables are scalars)")]
    CountMismatch {
        function: &'static str,
        n_values: usize,
        n_value_references: usize,
    },
    #[error("{function}: {reason}")]
    Unsupported {
        function: &'static str,
        reason: &'static str,
    },
    #[error("{function}: currentCommunicationPoint {t} differs from the FMU's time {time}")]
    TimeMismatch {
        function: &'static str,
        t: f64,
        time: f64,
    },
    #[error("{function}: communicationStepSize {h} must be positive and finite")]
    BadStepSize { function: &'static str, h: f64 },
    #[error("{function}: communicationStepSize {h:e} s exceeds the largest step these FMUs take in one call ({max} s); split it into shorter steps")]
    StepTooLong {
        function: &'static str,
        h: f64,
        max: f64,
    },
    #[error("{function}: the model computed {name} = {value} at t = {time} s (outputs must be finite); the instance is now in the error state")]
    NonFiniteOutput {
        function: &'static str,
        name: &'static str,
        value: f64,
        time: f64,
    },
    #[error("{function}: the step would end at {end}, after the stop time {stop}")]
    PastStopTime {
        function: &'static str,
        end: f64,
        stop: f64,
    },
    #[error("{function}: {argument} = {value} is not valid: {reason}")]
    BadArgument {
        function: &'static str,
        argument: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("{function}: value refused, the previous value is kept: {message}")]
    Refused {
        function: &'static str,
        message: String,
    },
    #[error("{function}: the model failed: {message}")]
    Model {
        function: &'static str,
        message: String,
    },
    #[error("{function}: internal error (panic) in the model or the FMI layer: {message}; the instance is now in the error state")]
    Panic {
        function: &'static str,
        message: String,
    },
    #[error("{function}: the instance is in the error state after an earlier failure; call Reset, SetFMUState or FreeInstance")]
    InErrorState { function: &'static str },
}

impl FmiError {
    /// Model failures and panics leave the instance unusable until reset;
    /// misuse by the importer (wrong state, bad arguments) leaves it as it was.
    pub fn is_fatal_to_instance(&self) -> bool {
        matches!(
            self,
            FmiError::Model { .. } | FmiError::Panic { .. } | FmiError::NonFiniteOutput { .. }
        )
    }
}
