//! FMI 3.0: `fmi3PlatformTypes.h`, `fmi3FunctionTypes.h` and the function
//! names of `fmi3Functions.h` (3.0.2).

use std::ffi::{c_char, c_int, c_void, CStr};

// fmi3PlatformTypes.h

/// `fmi3Version`, what `fmi3GetVersion` returns.
pub const fmi3Version: &CStr = c"3.0";

/// Pointer to an FMU instance.
pub type fmi3Instance = *mut c_void;
/// Pointer to the importer's environment, passed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// Pointer to an FMU's saved internal state.
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool`. A foreign binary may store any byte in one; read values it
/// wrote through a byte pointer when that matters.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;
pub const fmi3ClockActive: fmi3Clock = true;
pub const fmi3ClockInactive: fmi3Clock = false;

// fmi3FunctionTypes.h: enumerations

/// `fmi3Status` (a C enum).
pub type fmi3Status = c_int;
pub const fmi3OK: fmi3Status = 0;
pub const fmi3Warning: fmi3Status = 1;
pub const fmi3Discard: fmi3Status = 2;
pub const fmi3Error: fmi3Status = 3;
pub const fmi3Fatal: fmi3Status = 4;

/// `fmi3DependencyKind` (a C enum).
pub type fmi3DependencyKind = c_int;
pub const fmi3Independent: fmi3DependencyKind = 0;
pub const fmi3Constant: fmi3DependencyKind = 1;
pub const fmi3Fixed: fmi3DependencyKind = 2;
pub const fmi3Tunable: fmi3DependencyKind = 3;
pub const fmi3Discrete: fmi3DependencyKind = 4;
pub const fmi3Dependent: fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier` (a C enum).
pub type fmi3IntervalQualifier = c_int;
pub const fmi3IntervalNotYetKnown: fmi3IntervalQualifier = 0;
pub const fmi3IntervalUnchanged: fmi3IntervalQualifier = 1;
pub const fmi3IntervalChanged: fmi3IntervalQualifier = 2;

// fmi3FunctionTypes.h: callbacks

pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        instance_environment: fmi3InstanceEnvironment,
        status: fmi3Status,
        category: fmi3String,
        message: fmi3String,
    ),
>;
pub type fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instance_environment: fmi3InstanceEnvironment)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instance_environment: fmi3InstanceEnvironment,
        intermediate_update_time: fmi3Float64,
        intermediate_variable_set_requested: fmi3Boolean,
        intermediate_variable_get_allowed: fmi3Boolean,
        intermediate_step_finished: fmi3Boolean,
        can_return_early: fmi3Boolean,
        early_return_requested: *mut fmi3Boolean,
        early_return_time: *mut fmi3Float64,
    ),
>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

// fmi3FunctionTypes.h: functions

crate::functions! {
    fmi3;
    /// Functions of every interface ("Types for Common Functions").
    COMMON / assert_fmi3_common_exports {
        fmi3GetVersion: fmi3GetVersionTYPE = fn() -> *const c_char;
        fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE = fn(instance: fmi3Instance, logging_on: fmi3Boolean, n_categories: usize, categories: *const fmi3String) -> fmi3Status;
        fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE = fn(instance_name: fmi3String, instantiation_token: fmi3String, resource_path: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean, instance_environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback) -> fmi3Instance;
        fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE = fn(instance_name: fmi3String, instantiation_token: fmi3String, resource_path: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean, event_mode_used: fmi3Boolean, early_return_allowed: fmi3Boolean, required_intermediate_variables: *const fmi3ValueReference, n_required_intermediate_variables: usize, instance_environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback, intermediate_update: fmi3IntermediateUpdateCallback) -> fmi3Instance;
        fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE = fn(instance_name: fmi3String, instantiation_token: fmi3String, resource_path: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean, instance_environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback, clock_update: fmi3ClockUpdateCallback, lock_preemption: fmi3LockPreemptionCallback, unlock_preemption: fmi3UnlockPreemptionCallback) -> fmi3Instance;
        fmi3FreeInstance: fmi3FreeInstanceTYPE = fn(instance: fmi3Instance);
        fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE = fn(instance: fmi3Instance, tolerance_defined: fmi3Boolean, tolerance: fmi3Float64, start_time: fmi3Float64, stop_time_defined: fmi3Boolean, stop_time: fmi3Float64) -> fmi3Status;
        fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3EnterEventMode: fmi3EnterEventModeTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3Terminate: fmi3TerminateTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3Reset: fmi3ResetTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3GetFloat32: fmi3GetFloat32TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Float32, n_values: usize) -> fmi3Status;
        fmi3GetFloat64: fmi3GetFloat64TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Float64, n_values: usize) -> fmi3Status;
        fmi3GetInt8: fmi3GetInt8TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Int8, n_values: usize) -> fmi3Status;
        fmi3GetUInt8: fmi3GetUInt8TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3UInt8, n_values: usize) -> fmi3Status;
        fmi3GetInt16: fmi3GetInt16TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Int16, n_values: usize) -> fmi3Status;
        fmi3GetUInt16: fmi3GetUInt16TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3UInt16, n_values: usize) -> fmi3Status;
        fmi3GetInt32: fmi3GetInt32TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Int32, n_values: usize) -> fmi3Status;
        fmi3GetUInt32: fmi3GetUInt32TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3UInt32, n_values: usize) -> fmi3Status;
        fmi3GetInt64: fmi3GetInt64TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Int64, n_values: usize) -> fmi3Status;
        fmi3GetUInt64: fmi3GetUInt64TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3UInt64, n_values: usize) -> fmi3Status;
        fmi3GetBoolean: fmi3GetBooleanTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Boolean, n_values: usize) -> fmi3Status;
        fmi3GetString: fmi3GetStringTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3String, n_values: usize) -> fmi3Status;
        fmi3GetBinary: fmi3GetBinaryTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, value_sizes: *mut usize, values: *mut fmi3Binary, n_values: usize) -> fmi3Status;
        fmi3GetClock: fmi3GetClockTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *mut fmi3Clock) -> fmi3Status;
        fmi3SetFloat32: fmi3SetFloat32TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Float32, n_values: usize) -> fmi3Status;
        fmi3SetFloat64: fmi3SetFloat64TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Float64, n_values: usize) -> fmi3Status;
        fmi3SetInt8: fmi3SetInt8TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Int8, n_values: usize) -> fmi3Status;
        fmi3SetUInt8: fmi3SetUInt8TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3UInt8, n_values: usize) -> fmi3Status;
        fmi3SetInt16: fmi3SetInt16TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Int16, n_values: usize) -> fmi3Status;
        fmi3SetUInt16: fmi3SetUInt16TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3UInt16, n_values: usize) -> fmi3Status;
        fmi3SetInt32: fmi3SetInt32TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Int32, n_values: usize) -> fmi3Status;
        fmi3SetUInt32: fmi3SetUInt32TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3UInt32, n_values: usize) -> fmi3Status;
        fmi3SetInt64: fmi3SetInt64TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Int64, n_values: usize) -> fmi3Status;
        fmi3SetUInt64: fmi3SetUInt64TYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3UInt64, n_values: usize) -> fmi3Status;
        fmi3SetBoolean: fmi3SetBooleanTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Boolean, n_values: usize) -> fmi3Status;
        fmi3SetString: fmi3SetStringTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3String, n_values: usize) -> fmi3Status;
        fmi3SetBinary: fmi3SetBinaryTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, value_sizes: *const usize, values: *const fmi3Binary, n_values: usize) -> fmi3Status;
        fmi3SetClock: fmi3SetClockTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, values: *const fmi3Clock) -> fmi3Status;
        fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE = fn(instance: fmi3Instance, value_reference: fmi3ValueReference, n_dependencies: *mut usize) -> fmi3Status;
        fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE = fn(instance: fmi3Instance, dependent: fmi3ValueReference, element_indices_of_dependent: *mut usize, independents: *mut fmi3ValueReference, element_indices_of_independents: *mut usize, dependency_kinds: *mut fmi3DependencyKind, n_dependencies: usize) -> fmi3Status;
        fmi3GetFMUState: fmi3GetFMUStateTYPE = fn(instance: fmi3Instance, fmu_state: *mut fmi3FMUState) -> fmi3Status;
        fmi3SetFMUState: fmi3SetFMUStateTYPE = fn(instance: fmi3Instance, fmu_state: fmi3FMUState) -> fmi3Status;
        fmi3FreeFMUState: fmi3FreeFMUStateTYPE = fn(instance: fmi3Instance, fmu_state: *mut fmi3FMUState) -> fmi3Status;
        fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE = fn(instance: fmi3Instance, fmu_state: fmi3FMUState, size: *mut usize) -> fmi3Status;
        fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE = fn(instance: fmi3Instance, fmu_state: fmi3FMUState, serialized_state: *mut fmi3Byte, size: usize) -> fmi3Status;
        fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE = fn(instance: fmi3Instance, serialized_state: *const fmi3Byte, size: usize, fmu_state: *mut fmi3FMUState) -> fmi3Status;
        fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE = fn(instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status;
        fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE = fn(instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status;
        fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status;
        fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status;
        fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, shifts: *mut fmi3Float64) -> fmi3Status;
        fmi3GetShiftFraction: fmi3GetShiftFractionTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) -> fmi3Status;
        fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, intervals: *const fmi3Float64) -> fmi3Status;
        fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status;
        fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, shifts: *const fmi3Float64) -> fmi3Status;
        fmi3SetShiftFraction: fmi3SetShiftFractionTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status;
        fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE = fn(instance: fmi3Instance, discrete_states_need_update: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean, nominals_of_continuous_states_changed: *mut fmi3Boolean, values_of_continuous_states_changed: *mut fmi3Boolean, next_event_time_defined: *mut fmi3Boolean, next_event_time: *mut fmi3Float64) -> fmi3Status;
    }
    /// Functions of Model Exchange only.
    MODEL_EXCHANGE / assert_fmi3_model_exchange_exports {
        fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE = fn(instance: fmi3Instance, no_set_fmu_state_prior_to_current_point: fmi3Boolean, enter_event_mode: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean) -> fmi3Status;
        fmi3SetTime: fmi3SetTimeTYPE = fn(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status;
        fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE = fn(instance: fmi3Instance, continuous_states: *const fmi3Float64, n_continuous_states: usize) -> fmi3Status;
        fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE = fn(instance: fmi3Instance, derivatives: *mut fmi3Float64, n_continuous_states: usize) -> fmi3Status;
        fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE = fn(instance: fmi3Instance, event_indicators: *mut fmi3Float64, n_event_indicators: usize) -> fmi3Status;
        fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE = fn(instance: fmi3Instance, continuous_states: *mut fmi3Float64, n_continuous_states: usize) -> fmi3Status;
        fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE = fn(instance: fmi3Instance, nominals: *mut fmi3Float64, n_continuous_states: usize) -> fmi3Status;
        fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE = fn(instance: fmi3Instance, n_event_indicators: *mut usize) -> fmi3Status;
        fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE = fn(instance: fmi3Instance, n_continuous_states: *mut usize) -> fmi3Status;
    }
    /// Functions of Co-Simulation only.
    CO_SIMULATION / assert_fmi3_co_simulation_exports {
        fmi3EnterStepMode: fmi3EnterStepModeTYPE = fn(instance: fmi3Instance) -> fmi3Status;
        fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE = fn(instance: fmi3Instance, value_references: *const fmi3ValueReference, n_value_references: usize, orders: *const fmi3Int32, values: *mut fmi3Float64, n_values: usize) -> fmi3Status;
        fmi3DoStep: fmi3DoStepTYPE = fn(instance: fmi3Instance, current_communication_point: fmi3Float64, communication_step_size: fmi3Float64, no_set_fmu_state_prior_to_current_point: fmi3Boolean, event_handling_needed: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean, early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64) -> fmi3Status;
    }
    /// Functions of Scheduled Execution only.
    SCHEDULED_EXECUTION / assert_fmi3_scheduled_execution_exports {
        fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE = fn(instance: fmi3Instance, clock_reference: fmi3ValueReference, activation_time: fmi3Float64) -> fmi3Status;
    }
}
