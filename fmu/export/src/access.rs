//! The get/set bodies shared by FMI 2.0 and FMI 3.0: one generic body per
//! direction, over the variable type ([`Scalar`]) and its C representation
//! ([`CValue`]). The standards differ only in what [`Api`] names. The
//! `extern "C"` wrappers that `export_fmi!` emits call these directly.

use std::ffi::{c_int, c_void};

use crate::boundary::{slice, slice_mut, with_instance, CValue};
use crate::call_sequence::Call;
use crate::error::FmiError;
use crate::logging::Status;
use crate::registry::Kind;
use crate::values::Scalar;
use crate::Model;

/// What differs between the standards' get/set calls.
pub struct Api {
    pub(crate) kind: Kind,
    /// Argument names used in error messages, as the standard's header names them.
    vr_arg: &'static str,
    values_arg: &'static str,
    /// The rule of the standard's get functions (FMI 3.0 also reads start
    /// values before initialization mode).
    get: Call,
}

pub const FMI2: Api = Api {
    kind: Kind::Fmi2Instance,
    vr_arg: "vr",
    values_arg: "value",
    get: Call::GetFmi2,
};

pub const FMI3: Api = Api {
    kind: Kind::Fmi3Instance,
    vr_arg: "valueReferences",
    values_arg: "values",
    get: Call::GetFmi3,
};

/// `fmi2Status` and `fmi3Status` are both C `int` enums with the same values.
fn status(s: Status) -> c_int {
    s as c_int
}

impl Api {
    /// The value references of a get/set call, after checking the counts.
    ///
    /// # Safety
    /// `vr` points to `nvr` value references (FMI contract).
    unsafe fn value_references<'a>(
        &self,
        function: &'static str,
        vr: *const u32,
        nvr: usize,
        n_values: usize,
    ) -> Result<&'a [u32], FmiError> {
        counts(function, nvr, n_values)?;
        // SAFETY: `vr` points to `nvr` value references (the caller's contract); `slice` rejects null.
        unsafe { slice(function, self.vr_arg, vr, nvr) }
    }
}

/// FMI 3.0 passes the length of the values array separately; FMI 2.0 calls
/// pass `n_values == n_vr`, which always agrees.
fn counts(function: &'static str, n_vr: usize, n_values: usize) -> Result<(), FmiError> {
    if n_vr == n_values {
        Ok(())
    } else {
        Err(FmiError::CountMismatch {
            function,
            n_values,
            n_value_references: n_vr,
        })
    }
}

/// # Safety
/// `vr`/`values` as the standard's Get function receives them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get<M: Model, T: Scalar, C: CValue<T>>(
    api: &Api,
    instance: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut C,
    n_values: usize,
) -> c_int {
    // SAFETY: the instance is looked up in the registry; the arrays are checked for null and read with the importer's counts.
    status(unsafe {
        with_instance::<M>(instance, api.kind, function, |inst| {
            let vrs = api.value_references(function, vr, nvr, n_values)?;
            let out = slice_mut(function, api.values_arg, values, n_values)?;
            inst.get::<T, C>(function, api.get, vrs, out)?;
            Ok(Status::Ok)
        })
    })
}

/// # Safety
/// `vr`/`values` as the standard's Set function receives them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn set<M: Model, T: Scalar, C: CValue<T>>(
    api: &Api,
    instance: *mut c_void,
    function: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *const C,
    n_values: usize,
) -> c_int {
    // SAFETY: the instance is looked up in the registry; the arrays are checked for null and read with the importer's counts.
    status(unsafe {
        with_instance::<M>(instance, api.kind, function, |inst| {
            let vrs = api.value_references(function, vr, nvr, n_values)?;
            let vals = slice(function, api.values_arg, values, n_values)?;
            inst.set::<T, C>(function, vrs, vals)?;
            Ok(Status::Ok)
        })
    })
}

/// Get of a type this FMU has no variables of (String, and FMI 3.0's
/// Float32, 8/16/64-bit and unsigned integers, Binary, Clock): checked like
/// any get, then every value reference is reported as unknown or of another type.
///
/// # Safety
/// `vr`/`values` as the standard's Get function receives them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_absent<M: Model>(
    api: &Api,
    instance: *mut c_void,
    function: &'static str,
    type_name: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *mut c_void,
    n_values: usize,
) -> c_int {
    // SAFETY: the instance is looked up in the registry; the arrays are checked for null and read with the importer's counts.
    status(unsafe {
        with_instance::<M>(instance, api.kind, function, |inst| {
            let vrs = api.value_references(function, vr, nvr, n_values)?;
            let _ = slice_mut(function, api.values_arg, values as *mut u8, n_values)?;
            inst.check_get(function, api.get)?;
            inst.no_such_type(function, vrs, type_name)?;
            Ok(Status::Ok)
        })
    })
}

/// Set of a type this FMU has no variables of; see [`get_absent`].
///
/// # Safety
/// `vr`/`values` as the standard's Set function receives them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn set_absent<M: Model>(
    api: &Api,
    instance: *mut c_void,
    function: &'static str,
    type_name: &'static str,
    vr: *const u32,
    nvr: usize,
    values: *const c_void,
    n_values: usize,
) -> c_int {
    // SAFETY: the instance is looked up in the registry; the arrays are checked for null and read with the importer's counts.
    status(unsafe {
        with_instance::<M>(instance, api.kind, function, |inst| {
            let vrs = api.value_references(function, vr, nvr, n_values)?;
            let _ = slice(function, api.values_arg, values as *const u8, n_values)?;
            inst.require_settable_state(function)?;
            inst.no_such_type(function, vrs, type_name)?;
            Ok(Status::Ok)
        })
    })
}
