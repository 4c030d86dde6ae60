//! The FMI 2.0 Co-Simulation C API (common functions and CS functions, 34 in
//! all). Each function here converts C arguments and calls the shared
//! state machine in `instance`; [`crate::export_fmi!`] emits the
//! `#[no_mangle] extern "C"` symbols that call these.

use std::ffi::c_char;

use fmi_abi::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2FMUstate,
    fmi2False, fmi2Integer, fmi2LastSuccessfulTime, fmi2ModelExchange, fmi2Real, fmi2Status,
    fmi2StatusKind, fmi2String, fmi2Terminated, fmi2Type, fmi2TypesPlatform, fmi2Version,
};
use model_description::TableError;

use crate::boundary::{guarded, with_instance};
use crate::call_sequence::Call;
use crate::error::FmiError;
use crate::instance::Instance;
use crate::lifecycle;
use crate::logging::{early_error, Log, Sink, Status};
use crate::registry::Kind;
use crate::table::Table;
use crate::Model;

const KIND: Kind = Kind::Fmi2Instance;

fn st(s: Status) -> fmi2Status {
    s as fmi2Status
}

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr()
}

/// # Safety
/// Arguments as in the FMI 2.0 standard.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn instantiate<M: Model>(
    table: &'static Result<Table, TableError>,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const F: &str = "fmi2Instantiate";
    guarded(std::ptr::null_mut(), || {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null callbacks struct given by the importer.
        let f = unsafe { &*functions };
        let sink = Sink::Fmi2 {
            logger: f.logger,
            env: f.component_environment,
        };
        // SAFETY: FMI strings.
        let Some(name) = (unsafe { lifecycle::instance_name(sink, F, instance_name) }) else {
            return std::ptr::null_mut();
        };
        let Some(table) = lifecycle::valid_table(sink, name, F, table) else {
            return std::ptr::null_mut();
        };
        if fmu_type != fmi2CoSimulation {
            let what = if fmu_type == fmi2ModelExchange {
                "Model Exchange"
            } else {
                "an unknown fmuType"
            };
            early_error(
                sink,
                name,
                &format!("{F}: {what} was requested; this FMU supports Co-Simulation only"),
            );
            return std::ptr::null_mut();
        }
        // SAFETY: FMI string.
        if !unsafe { lifecycle::token_matches(sink, name, F, lifecycle::FMI2_GUID, guid, table) } {
            return std::ptr::null_mut();
        }
        lifecycle::create::<M>(table, Log::new(sink, name, logging_on != 0), KIND)
    })
}

/// # Safety
/// `c` as returned by [`instantiate`].
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { lifecycle::free::<M>(c, KIND) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    let on = logging_on != 0;
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::set_debug_logging::<M>(c, KIND, F, on, n_categories, categories) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        with_instance::<M>(c, KIND, F, |inst| {
            inst.setup_experiment(F, start_time, (stop_time_defined != 0).then_some(stop_time))?;
            Ok(Status::Ok)
        })
    })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2EnterInitializationMode";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::transition::<M>(c, KIND, F, Instance::enter_initialization_mode) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::transition::<M>(c, KIND, F, Instance::exit_initialization_mode) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::transition::<M>(c, KIND, "fmi2Terminate", Instance::terminate) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::reset::<M>(c, KIND, "fmi2Reset") })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::get_state::<M>(c, KIND, "fmi2GetFMUstate", state) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::set_state::<M>(c, KIND, "fmi2SetFMUstate", state) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::free_state::<M>(c, KIND, "fmi2FreeFMUstate", state) })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance and the state up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::serialized_size::<M>(c, KIND, "fmi2SerializedFMUstateSize", state, size)
    })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    n: usize,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance and the state up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::serialize::<M>(c, KIND, "fmi2SerializeFMUstate", state, bytes.cast(), n)
    })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    n: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        lifecycle::deserialize::<M>(c, KIND, "fmi2DeSerializeFMUstate", bytes.cast(), n, state)
    })
}

/// Every function this FMU does not provide: an error naming the capability.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn unsupported<M: Model>(
    c: fmi2Component,
    function: &'static str,
    reason: &'static str,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { lifecycle::unsupported::<M>(c, KIND, function, reason) })
}

pub const NO_DERIV: &str = "providesDirectionalDerivative is false";
pub const NO_INPUT_DERIV: &str =
    "canInterpolateInputs is false: inputs are held constant over a step";
pub const NO_OUTPUT_DERIV: &str = "maxOutputDerivativeOrder is 0";
pub const NO_CANCEL: &str =
    "doStep is synchronous (never returns fmi2Pending), so there is no step to cancel";

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: f64,
    h: f64,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe { with_instance::<M>(c, KIND, F, |inst| inst.do_step(F, t, h).map(|_| Status::Ok)) })
}

fn status_kind_unsupported(function: &'static str) -> FmiError {
    FmiError::Unsupported {
        function,
        reason:
            "this status kind is not available: doStep is synchronous and never returns fmi2Pending",
    }
}

fn discard<M: Model>(inst: &Instance<M>, function: &'static str) -> Result<Status, FmiError> {
    inst.log
        .warning(&status_kind_unsupported(function).to_string());
    Ok(Status::Discard)
}

/// The one status kind a typed status query answers, and its answer.
type Known<M, V> = (fmi2StatusKind, fn(&Instance<M>) -> V);

/// The body of every `fmi2Get*Status`: `known` is the status kind that
/// function can answer (if any); every other kind is discarded.
///
/// # Safety
/// FMI 2.0 contract.
unsafe fn status_query<M: Model, V>(
    c: fmi2Component,
    function: &'static str,
    kind: fmi2StatusKind,
    value: *mut V,
    known: Option<Known<M, V>>,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    st(unsafe {
        with_instance::<M>(c, KIND, function, |inst| {
            inst.require(function, Call::GetStatus)?;
            let Some((known_kind, answer)) = known else {
                return discard(inst, function);
            };
            if value.is_null() {
                return Err(FmiError::NullPointer {
                    function,
                    argument: "value",
                });
            }
            if kind == known_kind {
                // SAFETY: non-null out pointer.
                *value = answer(inst);
                Ok(Status::Ok)
            } else {
                discard(inst, function)
            }
        })
    })
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { status_query::<M, _>(c, "fmi2GetStatus", kind, value, None) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let known: Known<M, f64> = (fmi2LastSuccessfulTime, |inst| inst.time());
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { status_query(c, "fmi2GetRealStatus", kind, value, Some(known)) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { status_query::<M, _>(c, "fmi2GetIntegerStatus", kind, value, None) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // The FMU never asks to end the simulation.
    let known: Known<M, fmi2Boolean> = (fmi2Terminated, |_| fmi2False);
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { status_query(c, "fmi2GetBooleanStatus", kind, value, Some(known)) }
}

/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the importer's arguments as the standard defines them; the body looks the instance up in the registry and checks every pointer before use.
    unsafe { status_query::<M, _>(c, "fmi2GetStringStatus", kind, value, None) }
}

/// One `fmi2Get<Type>`/`fmi2Set<Type>` symbol: passes the arrays to
/// `$body`, a generic body of [`crate::access`] (FMI 2.0 has no separate
/// count of values: it is the count of value references); used by
/// [`crate::__export_fmi2!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_values_fn {
    ($name:ident, $ptr:ty, $body:path $(, $type_name:literal)?) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: $ptr,
        ) -> fmi2Status {
            let (api, name) = (&$crate::access::FMI2, stringify!($name));
            // SAFETY: the importer's arrays as the standard defines them;
            // the body checks the instance and every pointer before use.
            unsafe { $body(api, c, name, $($type_name,)? vr, n, v.cast(), n) }
        }
    };
}

/// One FMI 2.0 function this FMU does not provide: the C signature after
/// the instance, and the reason ([`crate::fmi2`] constant) it logs.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_unsupported {
    ($m:ty, $name:ident($($arg:ident: $t:ty),* $(,)?), $reason:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: fmi2Component $(, $arg: $t)*) -> fmi2Status {
            let name = stringify!($name);
            // SAFETY: `c` is only looked up in the registry, never trusted.
            unsafe { $crate::fmi2::unsupported::<$m>(c, name, $crate::fmi2::$reason) }
        }
    };
}

/// Emits the 34 FMI 2.0 symbols (common and Co-Simulation functions), each
/// checked at compile time against its type in `fmi_abi`; used by
/// [`crate::export_fmi!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2 {
    ($m:ty, $table:ident) => {
        #[doc(hidden)]
        pub mod __fmi2_exports {
            use super::*;
            use $crate::access as a;
            use $crate::fmi2 as f;
            use $crate::fmi_abi::fmi2::*;

            /// For a type the FMU has variables of: variable type, C element type.
            macro_rules! get {
                ($name:ident, $t:ty, $c:ty) => {
                    $crate::__fmi2_values_fn!($name, *mut $c, a::get::<$m, $t, $c>);
                };
            }
            macro_rules! set {
                ($name:ident, $t:ty, $c:ty) => {
                    $crate::__fmi2_values_fn!($name, *const $c, a::set::<$m, $t, $c>);
                };
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                f::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                f::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the importer's arguments, checked by the body.
                unsafe { f::set_debug_logging::<$m>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                cb: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer's arguments, checked by the body.
                unsafe {
                    f::instantiate::<$m>($table(), name, ty, guid, res, cb, visible, logging_on)
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: `c` is only freed if the registry knows it.
                unsafe { f::free_instance::<$m>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_def: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_def: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: `c` is only looked up in the registry, never trusted.
                unsafe { f::setup_experiment::<$m>(c, tol_def, tol, start, stop_def, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: `c` is only looked up in the registry, never trusted.
                unsafe { f::enter_initialization_mode::<$m>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: `c` is only looked up in the registry, never trusted.
                unsafe { f::exit_initialization_mode::<$m>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: `c` is only looked up in the registry, never trusted.
                unsafe { f::terminate::<$m>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: `c` is only looked up in the registry, never trusted.
                unsafe { f::reset::<$m>(c) }
            }
            get!(fmi2GetReal, f64, fmi2Real);
            get!(fmi2GetInteger, i32, fmi2Integer);
            get!(fmi2GetBoolean, bool, fmi2Boolean);
            // This FMU has no String variables.
            $crate::__fmi2_values_fn!(fmi2GetString, *mut fmi2String, a::get_absent::<$m>, "String");
            set!(fmi2SetReal, f64, fmi2Real);
            set!(fmi2SetInteger, i32, fmi2Integer);
            set!(fmi2SetBoolean, bool, fmi2Boolean);
            $crate::__fmi2_values_fn!(
                fmi2SetString,
                *const fmi2String,
                a::set_absent::<$m>,
                "String"
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: `c` and `s` are checked by the body before use.
                unsafe { f::get_fmu_state::<$m>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: `c` and `s` are only used if the registry knows them.
                unsafe { f::set_fmu_state::<$m>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: `c` and `s` are checked by the body before use.
                unsafe { f::free_fmu_state::<$m>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: `c`, `s` and `size` are checked by the body before use.
                unsafe { f::serialized_fmu_state_size::<$m>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: `c`, `s` and `b` are checked by the body before use.
                unsafe { f::serialize_fmu_state::<$m>(c, s, b, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                n: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: `c`, `b` and `s` are checked by the body before use.
                unsafe { f::deserialize_fmu_state::<$m>(c, b, n, s) }
            }
            $crate::__fmi2_unsupported!(
                $m,
                fmi2GetDirectionalDerivative(
                    _u: *const fmi2ValueReference,
                    _nu: usize,
                    _k: *const fmi2ValueReference,
                    _nk: usize,
                    _dk: *const fmi2Real,
                    _du: *mut fmi2Real,
                ),
                NO_DERIV
            );
            $crate::__fmi2_unsupported!(
                $m,
                fmi2SetRealInputDerivatives(
                    _vr: *const fmi2ValueReference,
                    _n: usize,
                    _o: *const fmi2Integer,
                    _v: *const fmi2Real,
                ),
                NO_INPUT_DERIV
            );
            $crate::__fmi2_unsupported!(
                $m,
                fmi2GetRealOutputDerivatives(
                    _vr: *const fmi2ValueReference,
                    _n: usize,
                    _o: *const fmi2Integer,
                    _v: *mut fmi2Real,
                ),
                NO_OUTPUT_DERIV
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: `c` is only looked up in the registry, never trusted.
                unsafe { f::do_step::<$m>(c, t, h, no_prior) }
            }
            $crate::__fmi2_unsupported!($m, fmi2CancelStep(), NO_CANCEL);
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: `c` and `v` are checked by the body before use.
                unsafe { f::get_status::<$m>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: `c` and `v` are checked by the body before use.
                unsafe { f::get_real_status::<$m>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: `c` and `v` are checked by the body before use.
                unsafe { f::get_integer_status::<$m>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: `c` and `v` are checked by the body before use.
                unsafe { f::get_boolean_status::<$m>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: `c` and `v` are checked by the body before use.
                unsafe { f::get_string_status::<$m>(c, k, v) }
            }

            // Every function above has the header's signature, and none is missing.
            $crate::fmi_abi::assert_fmi2_common_exports!();
            $crate::fmi_abi::assert_fmi2_co_simulation_exports!();
        }
    };
}
