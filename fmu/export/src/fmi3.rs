//! The FMI 3.0 C API: all 75 functions of `fmi3Functions.h`. Co-Simulation
//! without event mode is supported; Model Exchange, Scheduled Execution,
//! clocks, configuration mode and derivatives return `fmi3Error` with a
//! logged reason. [`crate::export_fmi!`] emits the symbols.

use std::ffi::c_char;

use fmi_abi::fmi3::{
    fmi3Boolean, fmi3Byte, fmi3FMUState, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment,
    fmi3IntermediateUpdateCallback, fmi3LogMessageCallback, fmi3Status, fmi3String,
    fmi3ValueReference, fmi3Version,
};
use model_description::TableError;

use crate::boundary::{guarded, with_instance};
use crate::error::FmiError;
use crate::instance::Instance;
use crate::lifecycle;
use crate::logging::{early_error, Log, Sink, Status};
use crate::registry::Kind;
use crate::table::Table;
use crate::Model;

const KIND: Kind = Kind::Fmi3Instance;

fn st(s: Status) -> fmi3Status {
    s as fmi3Status
}

pub fn get_version() -> *const c_char {
    fmi3Version.as_ptr()
}

/// # Safety
/// Arguments as in the FMI 3.0 standard.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    table: &'static Result<Table, TableError>,
    instance_name: fmi3String,
    token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    guarded(std::ptr::null_mut(), || {
        let sink = Sink::Fmi3 {
            logger: log_message,
            env,
        };
        // SAFETY: FMI strings.
        let Some(name) = (unsafe { lifecycle::instance_name(sink, F, instance_name) }) else {
            return std::ptr::null_mut();
        };
        let Some(table) = lifecycle::valid_table(sink, name, F, table) else {
            return std::ptr::null_mut();
        };
        // SAFETY: FMI string.
        if !unsafe { lifecycle::token_matches(sink, name, F, lifecycle::FMI3_TOKEN, token, table) }
        {
            return std::ptr::null_mut();
        }
        if event_mode_used {
            early_error(
                sink,
                name,
                &format!("{F}: eventModeUsed = true, but this FMU has hasEventMode = false"),
            );
            return std::ptr::null_mut();
        }
        if n_required_intermediate != 0 {
            early_error(
                sink,
                name,
                &format!("{F}: {n_required_intermediate} requiredIntermediateVariables given, but providesIntermediateUpdate is false"),
            );
            return std::ptr::null_mut();
        }
        lifecycle::create::<M>(table, Log::new(sink, name, logging_on), KIND)
    })
}

/// Model Exchange and Scheduled Execution: refused, reported through the
/// callback the importer gave.
///
/// # Safety
/// FMI 3.0 contract.
pub unsafe fn instantiate_refused(
    function: &'static str,
    interface: &'static str,
    instance_name: fmi3String,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    guarded(std::ptr::null_mut(), || {
        // SAFETY: FMI string.
        let name = unsafe { lifecycle::c_str(instance_name) }.unwrap_or("");
        early_error(
            Sink::Fmi3 {
                logger: log_message,
                env,
            },
            name,
            &format!(
                "{function}: this FMU does not provide {interface}; it is a Co-Simulation FMU"
            ),
        );
        std::ptr::null_mut()
    })
}

/// # Safety
/// `instance` as returned by [`instantiate_co_simulation`].
pub unsafe fn free_instance<M: Model>(instance: fmi3Instance) {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { lifecycle::free::<M>(instance, KIND) }
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn set_debug_logging<M: Model>(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::set_debug_logging::<M>(instance, KIND, F, logging_on, n_categories, categories)
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn enter_initialization_mode<M: Model>(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        with_instance::<M>(instance, KIND, F, |inst| {
            inst.setup_experiment(F, start_time, stop_time_defined.then_some(stop_time))?;
            inst.enter_initialization_mode(F)?;
            Ok(Status::Ok)
        })
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn exit_initialization_mode<M: Model>(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    st(
        // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
        unsafe {
            lifecycle::transition::<M>(instance, KIND, F, Instance::exit_initialization_mode)
        },
    )
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn terminate<M: Model>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::transition::<M>(instance, KIND, "fmi3Terminate", Instance::terminate) })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn reset<M: Model>(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::reset::<M>(instance, KIND, "fmi3Reset") })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn get_fmu_state<M: Model>(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::get_state::<M>(instance, KIND, "fmi3GetFMUState", state) })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn set_fmu_state<M: Model>(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::set_state::<M>(instance, KIND, "fmi3SetFMUState", state) })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn free_fmu_state<M: Model>(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::free_state::<M>(instance, KIND, "fmi3FreeFMUState", state) })
}

/// # Safety
/// FMI 3.0 contract.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    instance: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        with_instance::<M>(instance, KIND, F, |inst| {
            for (p, name) in [
                (event_handling_needed.is_null(), "eventHandlingNeeded"),
                (terminate_simulation.is_null(), "terminateSimulation"),
                (early_return.is_null(), "earlyReturn"),
                (last_successful_time.is_null(), "lastSuccessfulTime"),
            ] {
                if p {
                    return Err(FmiError::NullPointer {
                        function: F,
                        argument: name,
                    });
                }
            }
            let result = inst.do_step(F, t, h);
            // Checked non-null above: the importer's out arguments.
            *event_handling_needed = false;
            *terminate_simulation = false;
            *early_return = false;
            *last_successful_time = inst.time();
            result.map(|_| Status::Ok)
        })
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance and the state up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::serialized_size::<M>(instance, KIND, "fmi3SerializedFMUStateSize", state, size)
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn serialize_fmu_state<M: Model>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    n: usize,
) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance and the state up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::serialize::<M>(instance, KIND, "fmi3SerializeFMUState", state, bytes, n)
    })
}

/// # Safety
/// FMI 3.0 contract.
pub unsafe fn deserialize_fmu_state<M: Model>(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    n: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::deserialize::<M>(instance, KIND, "fmi3DeserializeFMUState", bytes, n, state)
    })
}

/// Every function this FMU does not provide: an error naming the capability.
///
/// # Safety
/// FMI 3.0 contract.
pub unsafe fn unsupported<M: Model>(
    instance: fmi3Instance,
    function: &'static str,
    reason: &'static str,
) -> fmi3Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::unsupported::<M>(instance, KIND, function, reason) })
}

pub const NO_ME: &str = "Model Exchange is not provided; this is a Co-Simulation FMU";
pub const NO_EVENTS: &str = "hasEventMode is false: the FMU has no event mode and no clocks";
pub const NO_CONFIG: &str = "the FMU has no structural parameters, so no configuration mode";
pub const NO_DERIV: &str =
    "providesDirectionalDerivatives and providesAdjointDerivatives are false";
pub const NO_PER_ELEMENT: &str =
    "providesPerElementDependencies is false; dependencies are in ModelStructure";
pub const NO_OUTPUT_DERIV: &str = "maxOutputDerivativeOrder is 0";
pub const NO_STEP_MODE_ENTRY: &str =
    "eventModeUsed is false: fmi3ExitInitializationMode enters Step Mode directly";
pub const NO_SE: &str = "Scheduled Execution is not provided; this is a Co-Simulation FMU";

/// One `fmi3Get<Type>`/`fmi3Set<Type>` symbol: passes the arrays to
/// `$body`, a generic body of [`crate::access`], which reads them as its
/// own element type (FMI 3.0 Booleans as bytes); used by [`crate::__export_fmi3!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_values_fn {
    ($name:ident, $ptr:ty, $body:path $(, $type_name:literal)?) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            i: fmi3Instance,
            vr: *const fmi3ValueReference,
            n: usize,
            v: $ptr,
            nv: usize,
        ) -> fmi3Status {
            let (api, name) = (&$crate::access::FMI3, stringify!($name));
            // SAFETY: the importer's arrays as the standard defines them;
            // the body checks the instance and every pointer before use.
            unsafe { $body(api, i, name, $($type_name,)? vr, n, v.cast(), nv) }
        }
    };
}

/// One FMI 3.0 function this FMU does not provide: the C signature after
/// the instance, and the reason ([`crate::fmi3`] constant) it logs.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($m:ty, $name:ident($($arg:ident: $t:ty),* $(,)?), $reason:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(i: fmi3Instance $(, $arg: $t)*) -> fmi3Status {
            let name = stringify!($name);
            // SAFETY: `i` is only looked up in the registry, never trusted.
            unsafe { $crate::fmi3::unsupported::<$m>(i, name, $crate::fmi3::$reason) }
        }
    };
}

/// Emits the 75 FMI 3.0 symbols, each checked at compile time against its
/// type in `fmi_abi`; used by [`crate::export_fmi!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3 {
    ($m:ty, $table:ident) => {
        #[doc(hidden)]
        pub mod __fmi3_exports {
            use super::*;
            use $crate::access as a;
            use $crate::fmi3 as f;
            use $crate::fmi_abi::fmi3::*;
            type Vr = *const fmi3ValueReference;

            /// For a type the FMU has variables of: variable type, the C
            /// element type of the signature, the element type read.
            macro_rules! get {
                ($name:ident, $t:ty, $sig:ty, $c:ty) => {
                    $crate::__fmi3_values_fn!($name, *mut $sig, a::get::<$m, $t, $c>);
                };
            }
            macro_rules! set {
                ($name:ident, $t:ty, $sig:ty, $c:ty) => {
                    $crate::__fmi3_values_fn!($name, *const $sig, a::set::<$m, $t, $c>);
                };
            }
            /// For a type the FMU has no variables of.
            macro_rules! absent_get {
                ($name:ident, $sig:ty, $ty:literal) => {
                    $crate::__fmi3_values_fn!($name, *mut $sig, a::get_absent::<$m>, $ty);
                };
            }
            macro_rules! absent_set {
                ($name:ident, $sig:ty, $ty:literal) => {
                    $crate::__fmi3_values_fn!($name, *const $sig, a::set_absent::<$m>, $ty);
                };
            }

            // Common functions
            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
                f::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                i: fmi3Instance,
                on: fmi3Boolean,
                n: usize,
                cats: *const fmi3String,
            ) -> fmi3Status {
                // SAFETY: the importer's arguments, checked by the body.
                unsafe { f::set_debug_logging::<$m>(i, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: fmi3String,
                _token: fmi3String,
                _res: fmi3String,
                _visible: fmi3Boolean,
                _logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's arguments, checked by the body.
                unsafe {
                    f::instantiate_refused(
                        "fmi3InstantiateModelExchange",
                        "Model Exchange",
                        name,
                        env,
                        log,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String,
                token: fmi3String,
                res: fmi3String,
                visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                early_return_allowed: fmi3Boolean,
                required: Vr,
                n_required: usize,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                intermediate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's arguments, checked by the body.
                unsafe {
                    f::instantiate_co_simulation::<$m>(
                        $table(),
                        name,
                        token,
                        res,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        required,
                        n_required,
                        env,
                        log,
                        intermediate,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: fmi3String,
                _token: fmi3String,
                _res: fmi3String,
                _visible: fmi3Boolean,
                _logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _clock: fmi3ClockUpdateCallback,
                _lock: fmi3LockPreemptionCallback,
                _unlock: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer's arguments, checked by the body.
                unsafe {
                    f::instantiate_refused(
                        "fmi3InstantiateScheduledExecution",
                        "Scheduled Execution",
                        name,
                        env,
                        log,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(i: fmi3Instance) {
                // SAFETY: `i` is only freed if the registry knows it.
                unsafe { f::free_instance::<$m>(i) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                i: fmi3Instance,
                tol_def: fmi3Boolean,
                tol: fmi3Float64,
                start: fmi3Float64,
                stop_def: fmi3Boolean,
                stop: fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: `i` is only looked up in the registry, never trusted.
                unsafe {
                    f::enter_initialization_mode::<$m>(i, tol_def, tol, start, stop_def, stop)
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(i: fmi3Instance) -> fmi3Status {
                // SAFETY: `i` is only looked up in the registry, never trusted.
                unsafe { f::exit_initialization_mode::<$m>(i) }
            }
            $crate::__fmi3_unsupported!($m, fmi3EnterEventMode(), NO_EVENTS);
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(i: fmi3Instance) -> fmi3Status {
                // SAFETY: `i` is only looked up in the registry, never trusted.
                unsafe { f::terminate::<$m>(i) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(i: fmi3Instance) -> fmi3Status {
                // SAFETY: `i` is only looked up in the registry, never trusted.
                unsafe { f::reset::<$m>(i) }
            }

            // Getting and setting variable values
            absent_get!(fmi3GetFloat32, fmi3Float32, "Float32");
            get!(fmi3GetFloat64, f64, fmi3Float64, f64);
            absent_get!(fmi3GetInt8, fmi3Int8, "Int8");
            absent_get!(fmi3GetUInt8, fmi3UInt8, "UInt8");
            absent_get!(fmi3GetInt16, fmi3Int16, "Int16");
            absent_get!(fmi3GetUInt16, fmi3UInt16, "UInt16");
            get!(fmi3GetInt32, i32, fmi3Int32, i32);
            absent_get!(fmi3GetUInt32, fmi3UInt32, "UInt32");
            absent_get!(fmi3GetInt64, fmi3Int64, "Int64");
            absent_get!(fmi3GetUInt64, fmi3UInt64, "UInt64");
            get!(fmi3GetBoolean, bool, fmi3Boolean, u8);
            absent_get!(fmi3GetString, fmi3String, "String");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                i: fmi3Instance,
                vr: Vr,
                n: usize,
                _sizes: *mut usize,
                v: *mut fmi3Binary,
                nv: usize,
            ) -> fmi3Status {
                let name = "fmi3GetBinary";
                // SAFETY: the importer's arrays, checked by the body.
                unsafe { a::get_absent::<$m>(&a::FMI3, i, name, "Binary", vr, n, v.cast(), nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                i: fmi3Instance,
                vr: Vr,
                n: usize,
                v: *mut fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the importer's arrays, checked by the body.
                unsafe { a::get_absent::<$m>(&a::FMI3, i, "fmi3GetClock", "Clock", vr, n, v.cast(), n) }
            }
            absent_set!(fmi3SetFloat32, fmi3Float32, "Float32");
            set!(fmi3SetFloat64, f64, fmi3Float64, f64);
            absent_set!(fmi3SetInt8, fmi3Int8, "Int8");
            absent_set!(fmi3SetUInt8, fmi3UInt8, "UInt8");
            absent_set!(fmi3SetInt16, fmi3Int16, "Int16");
            absent_set!(fmi3SetUInt16, fmi3UInt16, "UInt16");
            set!(fmi3SetInt32, i32, fmi3Int32, i32);
            absent_set!(fmi3SetUInt32, fmi3UInt32, "UInt32");
            absent_set!(fmi3SetInt64, fmi3Int64, "Int64");
            absent_set!(fmi3SetUInt64, fmi3UInt64, "UInt64");
            set!(fmi3SetBoolean, bool, fmi3Boolean, u8);
            absent_set!(fmi3SetString, fmi3String, "String");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                i: fmi3Instance,
                vr: Vr,
                n: usize,
                _sizes: *const usize,
                v: *const fmi3Binary,
                nv: usize,
            ) -> fmi3Status {
                let name = "fmi3SetBinary";
                // SAFETY: the importer's arrays, checked by the body.
                unsafe { a::set_absent::<$m>(&a::FMI3, i, name, "Binary", vr, n, v.cast(), nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                i: fmi3Instance,
                vr: Vr,
                n: usize,
                v: *const fmi3Clock,
            ) -> fmi3Status {
                // SAFETY: the importer's arrays, checked by the body.
                unsafe { a::set_absent::<$m>(&a::FMI3, i, "fmi3SetClock", "Clock", vr, n, v.cast(), n) }
            }

            // Variable dependencies
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetNumberOfVariableDependencies(_vr: fmi3ValueReference, _n: *mut usize),
                NO_PER_ELEMENT
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetVariableDependencies(
                    _dep: fmi3ValueReference,
                    _ed: *mut usize,
                    _ind: *mut fmi3ValueReference,
                    _ei: *mut usize,
                    _kinds: *mut fmi3DependencyKind,
                    _n: usize,
                ),
                NO_PER_ELEMENT
            );

            // FMU state
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(
                i: fmi3Instance,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: `i` and `s` are checked by the body before use.
                unsafe { f::get_fmu_state::<$m>(i, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(i: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                // SAFETY: `i` and `s` are only used if the registry knows them.
                unsafe { f::set_fmu_state::<$m>(i, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                i: fmi3Instance,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: `i` and `s` are checked by the body before use.
                unsafe { f::free_fmu_state::<$m>(i, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                i: fmi3Instance,
                s: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                // SAFETY: `i`, `s` and `size` are checked by the body before use.
                unsafe { f::serialized_fmu_state_size::<$m>(i, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                i: fmi3Instance,
                s: fmi3FMUState,
                b: *mut fmi3Byte,
                n: usize,
            ) -> fmi3Status {
                // SAFETY: `i`, `s` and `b` are checked by the body before use.
                unsafe { f::serialize_fmu_state::<$m>(i, s, b, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                i: fmi3Instance,
                b: *const fmi3Byte,
                n: usize,
                s: *mut fmi3FMUState,
            ) -> fmi3Status {
                // SAFETY: `i`, `b` and `s` are checked by the body before use.
                unsafe { f::deserialize_fmu_state::<$m>(i, b, n, s) }
            }

            // Partial derivatives
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetDirectionalDerivative(
                    _u: Vr,
                    _nu: usize,
                    _k: Vr,
                    _nk: usize,
                    _seed: *const fmi3Float64,
                    _ns: usize,
                    _sens: *mut fmi3Float64,
                    _nsens: usize,
                ),
                NO_DERIV
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetAdjointDerivative(
                    _u: Vr,
                    _nu: usize,
                    _k: Vr,
                    _nk: usize,
                    _seed: *const fmi3Float64,
                    _ns: usize,
                    _sens: *mut fmi3Float64,
                    _nsens: usize,
                ),
                NO_DERIV
            );

            // Configuration mode
            $crate::__fmi3_unsupported!($m, fmi3EnterConfigurationMode(), NO_CONFIG);
            $crate::__fmi3_unsupported!($m, fmi3ExitConfigurationMode(), NO_CONFIG);

            // Clocks
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetIntervalDecimal(
                    _vr: Vr,
                    _n: usize,
                    _iv: *mut fmi3Float64,
                    _q: *mut fmi3IntervalQualifier,
                ),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetIntervalFraction(
                    _vr: Vr,
                    _n: usize,
                    _c: *mut fmi3UInt64,
                    _r: *mut fmi3UInt64,
                    _q: *mut fmi3IntervalQualifier,
                ),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetShiftDecimal(_vr: Vr, _n: usize, _s: *mut fmi3Float64),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetShiftFraction(_vr: Vr, _n: usize, _c: *mut fmi3UInt64, _r: *mut fmi3UInt64),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3SetIntervalDecimal(_vr: Vr, _n: usize, _iv: *const fmi3Float64),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3SetIntervalFraction(
                    _vr: Vr,
                    _n: usize,
                    _c: *const fmi3UInt64,
                    _r: *const fmi3UInt64,
                ),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3SetShiftDecimal(_vr: Vr, _n: usize, _s: *const fmi3Float64),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3SetShiftFraction(
                    _vr: Vr,
                    _n: usize,
                    _c: *const fmi3UInt64,
                    _r: *const fmi3UInt64,
                ),
                NO_EVENTS
            );
            $crate::__fmi3_unsupported!($m, fmi3EvaluateDiscreteStates(), NO_EVENTS);
            $crate::__fmi3_unsupported!(
                $m,
                fmi3UpdateDiscreteStates(
                    _a: *mut fmi3Boolean,
                    _b: *mut fmi3Boolean,
                    _c: *mut fmi3Boolean,
                    _d: *mut fmi3Boolean,
                    _e: *mut fmi3Boolean,
                    _t: *mut fmi3Float64,
                ),
                NO_EVENTS
            );

            // Model Exchange
            $crate::__fmi3_unsupported!($m, fmi3EnterContinuousTimeMode(), NO_ME);
            $crate::__fmi3_unsupported!(
                $m,
                fmi3CompletedIntegratorStep(
                    _no_prior: fmi3Boolean,
                    _enter: *mut fmi3Boolean,
                    _term: *mut fmi3Boolean,
                ),
                NO_ME
            );
            $crate::__fmi3_unsupported!($m, fmi3SetTime(_t: fmi3Float64), NO_ME);
            $crate::__fmi3_unsupported!(
                $m,
                fmi3SetContinuousStates(_x: *const fmi3Float64, _n: usize),
                NO_ME
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetContinuousStateDerivatives(_dx: *mut fmi3Float64, _n: usize),
                NO_ME
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetEventIndicators(_z: *mut fmi3Float64, _n: usize),
                NO_ME
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetContinuousStates(_x: *mut fmi3Float64, _n: usize),
                NO_ME
            );
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetNominalsOfContinuousStates(_x: *mut fmi3Float64, _n: usize),
                NO_ME
            );
            $crate::__fmi3_unsupported!($m, fmi3GetNumberOfEventIndicators(_n: *mut usize), NO_ME);
            $crate::__fmi3_unsupported!($m, fmi3GetNumberOfContinuousStates(_n: *mut usize), NO_ME);

            // Co-Simulation
            $crate::__fmi3_unsupported!($m, fmi3EnterStepMode(), NO_STEP_MODE_ENTRY);
            $crate::__fmi3_unsupported!(
                $m,
                fmi3GetOutputDerivatives(
                    _vr: Vr,
                    _n: usize,
                    _o: *const fmi3Int32,
                    _v: *mut fmi3Float64,
                    _nv: usize,
                ),
                NO_OUTPUT_DERIV
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                i: fmi3Instance,
                t: fmi3Float64,
                h: fmi3Float64,
                no_prior: fmi3Boolean,
                ev: *mut fmi3Boolean,
                term: *mut fmi3Boolean,
                early: *mut fmi3Boolean,
                last: *mut fmi3Float64,
            ) -> fmi3Status {
                // SAFETY: `i` and the out pointers are checked by the body before use.
                unsafe { f::do_step::<$m>(i, t, h, no_prior, ev, term, early, last) }
            }

            // Scheduled Execution
            $crate::__fmi3_unsupported!(
                $m,
                fmi3ActivateModelPartition(_clock: fmi3ValueReference, _t: fmi3Float64),
                NO_SE
            );

            // Every function above has the header's signature, and none is missing.
            $crate::fmi_abi::assert_fmi3_common_exports!();
            $crate::fmi_abi::assert_fmi3_model_exchange_exports!();
            $crate::fmi_abi::assert_fmi3_co_simulation_exports!();
            $crate::fmi_abi::assert_fmi3_scheduled_execution_exports!();
        }
    };
}
