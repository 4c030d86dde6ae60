//! The call sequence as one table: for every C function of both standards,
//! the rule it follows ([`Call`]), and for every rule the states it is
//! allowed in ([`allowed`], a bit set like the Reference-FMUs'
//! `MASK_fmi3*` constants). The state machine in `instance` asks only this
//! table; `tests/call_sequence.rs` walks it against the standards' state
//! diagrams.

use crate::instance::State;

/// A set of [`State`]s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct States(u8);

const fn bit(s: State) -> u8 {
    1 << s as u8
}

impl States {
    /// No state: the call never succeeds (a function this FMU does not
    /// provide is refused with its reason in every state).
    pub const NONE: States = States(0);
    /// Every state of an instance.
    pub const ANY: States = States::of(&State::ALL);

    /// The set of `states`.
    pub const fn of(states: &[State]) -> States {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= bit(states[i]);
            i += 1;
        }
        States(bits)
    }

    /// Whether `state` is in the set.
    pub const fn contains(self, state: State) -> bool {
        self.0 & bit(state) != 0
    }
}

/// The rules of the call sequence; several C functions share one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// Version and platform inquiries: no instance involved.
    Inquiry,
    /// Creates an instance (no instance state yet).
    Instantiate,
    /// Free, reset, debug logging, FMU state get/set/free and
    /// (de)serialization: any state, also Error (to recover or to clean up;
    /// FMI 2.0's table allows the state functions in error, FMI 3.0 lists
    /// SetFMUState).
    Housekeeping,
    /// FMI 2.0 `SetupExperiment`.
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    DoStep,
    Terminate,
    /// FMI 2.0 `fmi2Get<Type>`: from initialization mode on.
    GetFmi2,
    /// FMI 3.0 `fmi3Get<Type>`: also in Instantiated (the start values).
    GetFmi3,
    /// `Set<Type>` (which variables may be set in which state is decided
    /// per variable from its causality and variability).
    Set,
    /// FMI 2.0 `fmi2Get<Type>Status`: after a step.
    GetStatus,
    /// A function this FMU does not provide (capability, interface or mode
    /// it does not have): refused in every state, naming the reason.
    Unsupported,
}

/// The states a rule allows: the one table the state machine checks.
pub const fn allowed(call: Call) -> States {
    use State::*;
    match call {
        Call::Inquiry | Call::Housekeeping => States::ANY,
        Call::Instantiate | Call::Unsupported => States::NONE,
        Call::SetupExperiment | Call::EnterInitializationMode => States::of(&[Instantiated]),
        Call::ExitInitializationMode => States::of(&[InitializationMode]),
        Call::DoStep | Call::Terminate => States::of(&[StepMode]),
        Call::GetFmi2 => States::of(&[InitializationMode, StepMode, Terminated, Error]),
        Call::GetFmi3 => States::of(&[
            Instantiated,
            InitializationMode,
            StepMode,
            Terminated,
            Error,
        ]),
        Call::Set => States::of(&[Instantiated, InitializationMode, StepMode]),
        Call::GetStatus => States::of(&[StepMode, Terminated]),
    }
}

use Call::*;

/// Every FMI 2.0 function this layer exports (common and Co-Simulation),
/// with its rule.
pub const FMI2: [(&str, Call); 34] = [
    ("fmi2GetTypesPlatform", Inquiry),
    ("fmi2GetVersion", Inquiry),
    ("fmi2SetDebugLogging", Housekeeping),
    ("fmi2Instantiate", Instantiate),
    ("fmi2FreeInstance", Housekeeping),
    ("fmi2SetupExperiment", SetupExperiment),
    ("fmi2EnterInitializationMode", EnterInitializationMode),
    ("fmi2ExitInitializationMode", ExitInitializationMode),
    ("fmi2Terminate", Terminate),
    ("fmi2Reset", Housekeeping),
    ("fmi2GetReal", GetFmi2),
    ("fmi2GetInteger", GetFmi2),
    ("fmi2GetBoolean", GetFmi2),
    ("fmi2GetString", GetFmi2),
    ("fmi2SetReal", Set),
    ("fmi2SetInteger", Set),
    ("fmi2SetBoolean", Set),
    ("fmi2SetString", Set),
    ("fmi2GetFMUstate", Housekeeping),
    ("fmi2SetFMUstate", Housekeeping),
    ("fmi2FreeFMUstate", Housekeeping),
    ("fmi2SerializedFMUstateSize", Housekeeping),
    ("fmi2SerializeFMUstate", Housekeeping),
    ("fmi2DeSerializeFMUstate", Housekeeping),
    ("fmi2GetDirectionalDerivative", Unsupported),
    ("fmi2SetRealInputDerivatives", Unsupported),
    ("fmi2GetRealOutputDerivatives", Unsupported),
    ("fmi2DoStep", DoStep),
    ("fmi2CancelStep", Unsupported),
    ("fmi2GetStatus", GetStatus),
    ("fmi2GetRealStatus", GetStatus),
    ("fmi2GetIntegerStatus", GetStatus),
    ("fmi2GetBooleanStatus", GetStatus),
    ("fmi2GetStringStatus", GetStatus),
];

/// Every FMI 3.0 function, with its rule.
pub const FMI3: [(&str, Call); 75] = [
    ("fmi3GetVersion", Inquiry),
    ("fmi3SetDebugLogging", Housekeeping),
    ("fmi3InstantiateModelExchange", Unsupported),
    ("fmi3InstantiateCoSimulation", Instantiate),
    ("fmi3InstantiateScheduledExecution", Unsupported),
    ("fmi3FreeInstance", Housekeeping),
    ("fmi3EnterInitializationMode", EnterInitializationMode),
    ("fmi3ExitInitializationMode", ExitInitializationMode),
    ("fmi3EnterEventMode", Unsupported),
    ("fmi3Terminate", Terminate),
    ("fmi3Reset", Housekeeping),
    ("fmi3GetFloat32", GetFmi3),
    ("fmi3GetFloat64", GetFmi3),
    ("fmi3GetInt8", GetFmi3),
    ("fmi3GetUInt8", GetFmi3),
    ("fmi3GetInt16", GetFmi3),
    ("fmi3GetUInt16", GetFmi3),
    ("fmi3GetInt32", GetFmi3),
    ("fmi3GetUInt32", GetFmi3),
    ("fmi3GetInt64", GetFmi3),
    ("fmi3GetUInt64", GetFmi3),
    ("fmi3GetBoolean", GetFmi3),
    ("fmi3GetString", GetFmi3),
    ("fmi3GetBinary", GetFmi3),
    ("fmi3GetClock", GetFmi3),
    ("fmi3SetFloat32", Set),
    ("fmi3SetFloat64", Set),
    ("fmi3SetInt8", Set),
    ("fmi3SetUInt8", Set),
    ("fmi3SetInt16", Set),
    ("fmi3SetUInt16", Set),
    ("fmi3SetInt32", Set),
    ("fmi3SetUInt32", Set),
    ("fmi3SetInt64", Set),
    ("fmi3SetUInt64", Set),
    ("fmi3SetBoolean", Set),
    ("fmi3SetString", Set),
    ("fmi3SetBinary", Set),
    ("fmi3SetClock", Set),
    ("fmi3GetNumberOfVariableDependencies", Unsupported),
    ("fmi3GetVariableDependencies", Unsupported),
    ("fmi3GetFMUState", Housekeeping),
    ("fmi3SetFMUState", Housekeeping),
    ("fmi3FreeFMUState", Housekeeping),
    ("fmi3SerializedFMUStateSize", Housekeeping),
    ("fmi3SerializeFMUState", Housekeeping),
    ("fmi3DeserializeFMUState", Housekeeping),
    ("fmi3GetDirectionalDerivative", Unsupported),
    ("fmi3GetAdjointDerivative", Unsupported),
    ("fmi3EnterConfigurationMode", Unsupported),
    ("fmi3ExitConfigurationMode", Unsupported),
    ("fmi3GetIntervalDecimal", Unsupported),
    ("fmi3GetIntervalFraction", Unsupported),
    ("fmi3GetShiftDecimal", Unsupported),
    ("fmi3GetShiftFraction", Unsupported),
    ("fmi3SetIntervalDecimal", Unsupported),
    ("fmi3SetIntervalFraction", Unsupported),
    ("fmi3SetShiftDecimal", Unsupported),
    ("fmi3SetShiftFraction", Unsupported),
    ("fmi3EvaluateDiscreteStates", Unsupported),
    ("fmi3UpdateDiscreteStates", Unsupported),
    ("fmi3EnterContinuousTimeMode", Unsupported),
    ("fmi3CompletedIntegratorStep", Unsupported),
    ("fmi3SetTime", Unsupported),
    ("fmi3SetContinuousStates", Unsupported),
    ("fmi3GetContinuousStateDerivatives", Unsupported),
    ("fmi3GetEventIndicators", Unsupported),
    ("fmi3GetContinuousStates", Unsupported),
    ("fmi3GetNominalsOfContinuousStates", Unsupported),
    ("fmi3GetNumberOfEventIndicators", Unsupported),
    ("fmi3GetNumberOfContinuousStates", Unsupported),
    ("fmi3EnterStepMode", Unsupported),
    ("fmi3GetOutputDerivatives", Unsupported),
    ("fmi3DoStep", DoStep),
    ("fmi3ActivateModelPartition", Unsupported),
];

/// The rule of the function named `function` in `table`, at compile time
/// (`const C: Call = rule_of(&FMI2, "fmi2DoStep");`); a name that is not
/// in the table does not compile.
pub const fn rule_of(table: &[(&str, Call)], function: &str) -> Call {
    let mut i = 0;
    while i < table.len() {
        if eq(table[i].0.as_bytes(), function.as_bytes()) {
            return table[i].1;
        }
        i += 1;
    }
    panic!("function not in the call-sequence table")
}

const fn eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
