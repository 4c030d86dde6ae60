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
    #[error("{function}: {source}")]
    State {
        function: &'static str,
        #[source]
        source: StateError,
    },
}

/// Why an FMU state could not be serialized or a byte vector could not be
/// deserialized into one. Deserialization checks the whole buffer before
/// anything is built, so a refused buffer changes nothing.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StateError {
    #[error("the serialized state has {size} bytes, fewer than the {needed} its header declares (truncated)")]
    Truncated { size: usize, needed: usize },
    #[error("the serialized state has {size} bytes, more than the {needed} its header declares")]
    TooLong { size: usize, needed: usize },
    #[error("not a serialized FMU state of this exporter (the buffer does not start with the magic {expected:?})")]
    NotAState { expected: &'static str },
    #[error(
        "the serialized state is in format version {found}; this FMU reads version {supported}"
    )]
    FormatVersion { found: u32, supported: u32 },
    #[error("the serialized state is corrupted: its CRC-32 is {computed:08x}, the header says {stored:08x}")]
    Corrupted { stored: u32, computed: u32 },
    #[error("the state was serialized by FMU {found:?}, not by this FMU {expected:?}")]
    OtherModel {
        found: String,
        expected: &'static str,
    },
    #[error("the state was serialized by another version of {model}: instantiationToken/GUID {found} instead of this FMU's {expected}")]
    OtherVersion {
        model: &'static str,
        found: String,
        expected: String,
    },
    #[error("the state's layout (hash {found:016x}) is not this build's layout of {model}'s state (hash {expected:016x}): another version of its internal state")]
    Layout {
        model: &'static str,
        found: u64,
        expected: u64,
    },
    #[error("field {name} of the serialized state holds {value}: {reason}")]
    BadField {
        name: &'static str,
        value: u64,
        reason: &'static str,
    },
    #[error("field {name} lies past the end of the serialized state's payload")]
    Overrun { name: &'static str },
    #[error("the payload declares {declared} bytes but its fields take {used}")]
    PayloadLength { declared: usize, used: usize },
    #[error("the model could not be rebuilt from the state's parameters: {message}")]
    Rebuild { message: String },
    #[error("the buffer has {size} bytes; the serialized state needs {needed} (see SerializedFMUStateSize)")]
    BufferTooSmall { size: usize, needed: usize },
    #[error("this model does not serialize its state (canSerializeFMUstate must be false)")]
    NotSerializable,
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
