//! The C-level bodies FMI 2.0 and FMI 3.0 share: the checks of
//! instantiation, freeing, debug logging, the simple state transitions and
//! FMU state snapshots. Each standard's module composes these in the order
//! its standard prescribes; the rules themselves live in `instance`.

use std::any::TypeId;
use std::ffi::{c_char, c_void, CStr};

use model_description::TableError;

use crate::boundary::{guarded, slice, slice_mut, with_instance};
use crate::error::FmiError;
use crate::instance::{Instance, Snapshot};
use crate::logging::{early_error, Log, Sink, Status};
use crate::registry::{self, Kind};
use crate::state_format;
use crate::table::Table;
use crate::Model;

/// A C string argument; `None` for null or non-UTF-8.
///
/// # Safety
/// A non-null `p` is NUL-terminated (FMI contract for fmi2String / fmi3String).
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: see the function's contract.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// The instance name, or `None` after logging why it is unusable.
///
/// # Safety
/// `instance_name` as in [`c_str`].
pub(crate) unsafe fn instance_name<'a>(
    sink: Sink,
    function: &'static str,
    instance_name: *const c_char,
) -> Option<&'a str> {
    // SAFETY: FMI string.
    match unsafe { c_str(instance_name) } {
        Some(n) if !n.is_empty() => Some(n),
        _ => {
            early_error(
                sink,
                "",
                &format!("{function}: instanceName must be a non-empty string"),
            );
            None
        }
    }
}

/// The FMU's table, or `None` after logging why it is invalid.
pub(crate) fn valid_table(
    sink: Sink,
    name: &str,
    function: &'static str,
    table: &'static Result<Table, TableError>,
) -> Option<&'static Table> {
    match table {
        Ok(t) => Some(t),
        Err(e) => {
            early_error(
                sink,
                name,
                &format!("{function}: the FMU's variable table is invalid: {e}"),
            );
            None
        }
    }
}

/// How a standard names the string that ties a binary to its
/// modelDescription.xml: (argument, what the FMU has).
pub(crate) type TokenWords = (&'static str, &'static str);
pub(crate) const FMI2_GUID: TokenWords = ("GUID", "GUID");
pub(crate) const FMI3_TOKEN: TokenWords = ("instantiationToken", "token");

/// Whether the importer's GUID / instantiationToken is this FMU's; logs if not.
///
/// # Safety
/// `token` as in [`c_str`].
pub(crate) unsafe fn token_matches(
    sink: Sink,
    name: &str,
    function: &'static str,
    (argument, noun): TokenWords,
    token: *const c_char,
    table: &Table,
) -> bool {
    // SAFETY: FMI string.
    match unsafe { c_str(token) } {
        Some(g) if g == table.guid() => true,
        other => {
            early_error(
                sink,
                name,
                &format!(
                    "{function}: {argument} {:?} does not match this FMU's {noun} {:?} (modelDescription.xml and binary differ)",
                    other.unwrap_or("<null>"),
                    table.guid()
                ),
            );
            false
        }
    }
}

/// A new instance, registered as a live instance of `M` for standard `kind`.
pub(crate) fn create<M: Model>(table: &'static Table, log: Log, kind: Kind) -> *mut c_void {
    let ptr = Box::into_raw(Box::new(Instance::<M>::new(table, log)));
    registry::insert(ptr as usize, TypeId::of::<M>(), kind);
    ptr as *mut c_void
}

/// # Safety
/// `ptr` as returned by [`create`] (or null, or already freed: then nothing happens).
pub(crate) unsafe fn free<M: Model>(ptr: *mut c_void, kind: Kind) {
    guarded((), || {
        if !ptr.is_null() && registry::remove(ptr as usize, TypeId::of::<M>(), kind) {
            // SAFETY: the registry said this is a live Box<Instance<M>>, now removed.
            drop(unsafe { Box::from_raw(ptr as *mut Instance<M>) });
        }
    })
}

/// # Safety
/// `categories` points to `n_categories` C strings (FMI contract).
pub(crate) unsafe fn set_debug_logging<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            let cats = slice(function, "categories", categories, n_categories)?;
            let mut names = Vec::with_capacity(cats.len());
            for &p in cats {
                // SAFETY: FMI strings.
                match c_str(p) {
                    Some(s) => names.push(s),
                    None => {
                        return Err(FmiError::NullPointer {
                            function,
                            argument: "categories[i]",
                        })
                    }
                }
            }
            inst.log
                .set_debug_logging(logging_on, &names)
                .map_err(|name| FmiError::BadArgument {
                    function,
                    argument: "categories",
                    value: name,
                    reason: "not a log category of this FMU (see LogCategories)",
                })?;
            Ok(Status::Ok)
        })
    }
}

/// A call that only moves the state machine (exitInitializationMode, terminate, ...).
///
/// # Safety
/// `ptr` as the standard's function receives it.
pub(crate) unsafe fn transition<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    step: fn(&mut Instance<M>, &'static str) -> Result<(), FmiError>,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            step(inst, function).map(|_| Status::Ok)
        })
    }
}

/// # Safety
/// `ptr` as the standard's Reset receives it.
pub(crate) unsafe fn reset<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            inst.reset();
            Ok(Status::Ok)
        })
    }
}

/// A function this FMU does not provide: an error naming the capability.
///
/// # Safety
/// `ptr` as the standard's function receives it.
pub(crate) unsafe fn unsupported<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    reason: &'static str,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe {
        with_instance::<M>(ptr, kind, function, |_| {
            Err(FmiError::Unsupported { function, reason })
        })
    }
}

/// GetFMUstate: write a snapshot into `*state`, reusing a state the
/// importer passes back in.
///
/// # Safety
/// `state` is null or points to the importer's state handle.
pub(crate) unsafe fn get_state<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            store_state(inst, function, state)
        })
    }
}

/// SetFMUstate.
///
/// # Safety
/// `state` is any pointer; only registered states are dereferenced.
pub(crate) unsafe fn set_state<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    state: *mut c_void,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            restore_state(inst, function, state)
        })
    }
}

/// FreeFMUstate.
///
/// # Safety
/// `state` is null or points to the importer's state handle.
pub(crate) unsafe fn free_state<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); the other pointers are checked by the body before use.
    unsafe { with_instance::<M>(ptr, kind, function, |_| release_state::<M>(function, state)) }
}

fn non_null_state<T>(function: &'static str, state: *mut T) -> Result<(), FmiError> {
    if state.is_null() {
        Err(FmiError::NullPointer {
            function,
            argument: "FMUstate",
        })
    } else {
        Ok(())
    }
}

unsafe fn store_state<M: Model>(
    inst: &mut Instance<M>,
    function: &'static str,
    state: *mut *mut c_void,
) -> Result<Status, FmiError> {
    non_null_state(function, state)?;
    let snap = inst.snapshot(function)?;
    // SAFETY: non-null out pointer from the importer.
    let existing = unsafe { *state };
    if !existing.is_null() && registry::contains(existing as usize, TypeId::of::<M>(), Kind::State)
    {
        // SAFETY: registered as a live Box<Snapshot<M>>.
        unsafe { *(existing as *mut Snapshot<M>) = snap };
    } else {
        let p = Box::into_raw(Box::new(snap));
        registry::insert(p as usize, TypeId::of::<M>(), Kind::State);
        // SAFETY: non-null out pointer.
        unsafe { *state = p as *mut c_void };
    }
    Ok(Status::Ok)
}

unsafe fn restore_state<M: Model>(
    inst: &mut Instance<M>,
    function: &'static str,
    state: *mut c_void,
) -> Result<Status, FmiError> {
    non_null_state(function, state)?;
    if !registry::contains(state as usize, TypeId::of::<M>(), Kind::State) {
        return Err(FmiError::BadArgument {
            function,
            argument: "FMUstate",
            value: format!("{state:p}"),
            reason: "not a state of this FMU (freed, or never returned by GetFMUstate)",
        });
    }
    // SAFETY: registered as a live Box<Snapshot<M>>.
    let snap = unsafe { &*(state as *const Snapshot<M>) };
    inst.restore(function, snap)?;
    Ok(Status::Ok)
}

unsafe fn release_state<M: Model>(
    function: &'static str,
    state: *mut *mut c_void,
) -> Result<Status, FmiError> {
    non_null_state(function, state)?;
    // SAFETY: non-null pointer to the importer's handle.
    let p = unsafe { *state };
    if p.is_null() {
        return Ok(Status::Ok);
    }
    if !registry::remove(p as usize, TypeId::of::<M>(), Kind::State) {
        return Err(FmiError::BadArgument {
            function,
            argument: "FMUstate",
            value: format!("{p:p}"),
            reason: "not a state of this FMU (already freed?)",
        });
    }
    // SAFETY: was registered as a live Box<Snapshot<M>>, now removed.
    drop(unsafe { Box::from_raw(p as *mut Snapshot<M>) });
    // SAFETY: non-null pointer to the importer's handle.
    unsafe { *state = std::ptr::null_mut() };
    Ok(Status::Ok)
}

/// The state behind an importer's FMU state pointer, if it is a live state of `M`.
///
/// # Safety
/// Only registered pointers are dereferenced; the importer does not use
/// the state from elsewhere during the call (FMI contract).
unsafe fn registered_state<'a, M: Model>(
    function: &'static str,
    state: *mut c_void,
) -> Result<&'a mut Snapshot<M>, FmiError> {
    non_null_state(function, state)?;
    if !registry::contains(state as usize, TypeId::of::<M>(), Kind::State) {
        return Err(FmiError::BadArgument {
            function,
            argument: "FMUstate",
            value: format!("{state:p}"),
            reason: "not a state of this FMU (freed, or never returned by GetFMUstate or DeserializeFMUstate)",
        });
    }
    // SAFETY: registered as a live Box<Snapshot<M>>; see the contract.
    Ok(unsafe { &mut *(state as *mut Snapshot<M>) })
}

/// Serialization needs both capability flags (FMI 2.0 section 2.1.8, FMI
/// 3.0 section 2.2.6.6).
fn require_serialization<M: Model>(
    inst: &Instance<M>,
    function: &'static str,
) -> Result<(), FmiError> {
    let caps = &inst.table.description.info.capabilities;
    if !(caps.can_get_and_set_fmu_state && caps.can_serialize_fmu_state) {
        return Err(FmiError::Unsupported {
            function,
            reason: "canSerializeFMUstate is false for this FMU",
        });
    }
    Ok(())
}

fn state_error(function: &'static str) -> impl Fn(crate::error::StateError) -> FmiError {
    move |source| FmiError::State { function, source }
}

/// SerializedFMUstateSize.
///
/// # Safety
/// `state` is any pointer (only registered states are used); `size` is
/// null or writable.
pub(crate) unsafe fn serialized_size<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); `state` only if registered, `size` only if non-null.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            require_serialization(inst, function)?;
            let snap = registered_state::<M>(function, state)?;
            if size.is_null() {
                return Err(FmiError::NullPointer {
                    function,
                    argument: "size",
                });
            }
            let n = state_format::size(inst.table, snap).map_err(state_error(function))?;
            *size = n;
            Ok(Status::Ok)
        })
    }
}

/// SerializeFMUstate: writes into the importer's buffer, allocating nothing.
///
/// # Safety
/// `bytes` points to `n` writable bytes (FMI contract); `state` as in
/// [`serialized_size`].
pub(crate) unsafe fn serialize<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    state: *mut c_void,
    bytes: *mut u8,
    n: usize,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); `state` only if registered; `bytes` through a checked slice of the importer's length.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            require_serialization(inst, function)?;
            let snap = registered_state::<M>(function, state)?;
            let out = slice_mut(function, "serializedState", bytes, n)?;
            state_format::write(inst.table, snap, out).map_err(state_error(function))?;
            Ok(Status::Ok)
        })
    }
}

/// DeSerializeFMUstate: an FMU state from the bytes, after every check of
/// the format; the instance itself is not touched (SetFMUstate applies it).
/// A refused buffer leaves `*state` as it was.
///
/// # Safety
/// `bytes` points to `n` readable bytes (FMI contract); `state` is null or
/// points to the importer's state handle.
pub(crate) unsafe fn deserialize<M: Model>(
    ptr: *mut c_void,
    kind: Kind,
    function: &'static str,
    bytes: *const u8,
    n: usize,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: `ptr` is dereferenced only after the registry confirms a live instance of `M` (with_instance); `bytes` through a checked slice of the importer's length, `state` only if non-null.
    unsafe {
        with_instance::<M>(ptr, kind, function, |inst| {
            require_serialization(inst, function)?;
            non_null_state(function, state)?;
            let input = slice(function, "serializedState", bytes, n)?;
            let snap = state_format::read::<M>(inst.table, input).map_err(state_error(function))?;
            // A live state passed in is overwritten, as GetFMUstate does
            // (FMPy, and the Reference FMUs, reuse one); anything else gets
            // a new one.
            let existing = *state;
            if !existing.is_null()
                && registry::contains(existing as usize, TypeId::of::<M>(), Kind::State)
            {
                *(existing as *mut Snapshot<M>) = snap;
            } else {
                let p = Box::into_raw(Box::new(snap));
                registry::insert(p as usize, TypeId::of::<M>(), Kind::State);
                *state = p as *mut c_void;
            }
            Ok(Status::Ok)
        })
    }
}
