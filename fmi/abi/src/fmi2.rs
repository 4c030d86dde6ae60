//! FMI 2.0: `fmi2TypesPlatform.h`, `fmi2FunctionTypes.h` and the function
//! names of `fmi2Functions.h` (2.0.4).

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};

// fmi2TypesPlatform.h

/// The `fmi2TypesPlatform` every FMU of the default platform reports.
pub const fmi2TypesPlatform: &CStr = c"default";
/// `fmi2Version`, what `fmi2GetVersion` returns.
pub const fmi2Version: &CStr = c"2.0";

/// Pointer to an FMU instance.
pub type fmi2Component = *mut c_void;
/// Pointer to the importer's environment, passed back to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Pointer to an FMU's saved internal state.
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
/// A C `int`: any non-zero value is true.
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

// fmi2FunctionTypes.h: enumerations

/// `fmi2Status` (a C enum).
pub type fmi2Status = c_int;
pub const fmi2OK: fmi2Status = 0;
pub const fmi2Warning: fmi2Status = 1;
pub const fmi2Discard: fmi2Status = 2;
pub const fmi2Error: fmi2Status = 3;
pub const fmi2Fatal: fmi2Status = 4;
pub const fmi2Pending: fmi2Status = 5;

/// `fmi2Type`: the interface requested from `fmi2Instantiate`.
pub type fmi2Type = c_int;
pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind`: what `fmi2Get*Status` is asked for.
pub type fmi2StatusKind = c_int;
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2Terminated: fmi2StatusKind = 3;

// fmi2FunctionTypes.h: callbacks and structs

/// `fmi2CallbackLogger`: printf-like, variadic (`message` is a format).
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        component_environment: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(component_environment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// `fmi2CallbackFunctions` (fields in the header's order, snake_case).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocate_memory: fmi2CallbackAllocateMemory,
    pub free_memory: fmi2CallbackFreeMemory,
    pub step_finished: fmi2StepFinished,
    pub component_environment: fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (Model Exchange).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct fmi2EventInfo {
    pub new_discrete_states_needed: fmi2Boolean,
    pub terminate_simulation: fmi2Boolean,
    pub nominals_of_continuous_states_changed: fmi2Boolean,
    pub values_of_continuous_states_changed: fmi2Boolean,
    pub next_event_time_defined: fmi2Boolean,
    pub next_event_time: fmi2Real,
}

// fmi2FunctionTypes.h: functions

crate::functions! {
    fmi2;
    /// Functions of both interfaces ("Types for Common Functions").
    COMMON / assert_fmi2_common_exports {
        fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = fn() -> *const c_char;
        fmi2GetVersion: fmi2GetVersionTYPE = fn() -> *const c_char;
        fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE = fn(c: fmi2Component, logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String) -> fmi2Status;
        fmi2Instantiate: fmi2InstantiateTYPE = fn(instance_name: fmi2String, fmu_type: fmi2Type, fmu_guid: fmi2String, fmu_resource_location: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component;
        fmi2FreeInstance: fmi2FreeInstanceTYPE = fn(c: fmi2Component);
        fmi2SetupExperiment: fmi2SetupExperimentTYPE = fn(c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status;
        fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2Terminate: fmi2TerminateTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2Reset: fmi2ResetTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2GetReal: fmi2GetRealTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
        fmi2GetInteger: fmi2GetIntegerTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
        fmi2GetBoolean: fmi2GetBooleanTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
        fmi2GetString: fmi2GetStringTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
        fmi2SetReal: fmi2SetRealTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
        fmi2SetInteger: fmi2SetIntegerTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
        fmi2SetBoolean: fmi2SetBooleanTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
        fmi2SetString: fmi2SetStringTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
        fmi2GetFMUstate: fmi2GetFMUstateTYPE = fn(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
        fmi2SetFMUstate: fmi2SetFMUstateTYPE = fn(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status;
        fmi2FreeFMUstate: fmi2FreeFMUstateTYPE = fn(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
        fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE = fn(c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize) -> fmi2Status;
        fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE = fn(c: fmi2Component, fmu_state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize) -> fmi2Status;
        fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE = fn(c: fmi2Component, serialized_state: *const fmi2Byte, size: usize, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
        fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE = fn(c: fmi2Component, v_unknown_ref: *const fmi2ValueReference, n_unknown: usize, v_known_ref: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status;
    }
    /// Functions of Model Exchange only.
    MODEL_EXCHANGE / assert_fmi2_model_exchange_exports {
        fmi2EnterEventMode: fmi2EnterEventModeTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE = fn(c: fmi2Component, fmi2event_info: *mut fmi2EventInfo) -> fmi2Status;
        fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE = fn(c: fmi2Component, no_set_fmu_state_prior_to_current_point: fmi2Boolean, enter_event_mode: *mut fmi2Boolean, terminate_simulation: *mut fmi2Boolean) -> fmi2Status;
        fmi2SetTime: fmi2SetTimeTYPE = fn(c: fmi2Component, time: fmi2Real) -> fmi2Status;
        fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE = fn(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status;
        fmi2GetDerivatives: fmi2GetDerivativesTYPE = fn(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status;
        fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE = fn(c: fmi2Component, event_indicators: *mut fmi2Real, ni: usize) -> fmi2Status;
        fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE = fn(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status;
        fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE = fn(c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status;
    }
    /// Functions of Co-Simulation only.
    CO_SIMULATION / assert_fmi2_co_simulation_exports {
        fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status;
        fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE = fn(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status;
        fmi2DoStep: fmi2DoStepTYPE = fn(c: fmi2Component, current_communication_point: fmi2Real, communication_step_size: fmi2Real, no_set_fmu_state_prior_to_current_point: fmi2Boolean) -> fmi2Status;
        fmi2CancelStep: fmi2CancelStepTYPE = fn(c: fmi2Component) -> fmi2Status;
        fmi2GetStatus: fmi2GetStatusTYPE = fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
        fmi2GetRealStatus: fmi2GetRealStatusTYPE = fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
        fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE = fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
        fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE = fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
        fmi2GetStringStatus: fmi2GetStringStatusTYPE = fn(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
    }
}
