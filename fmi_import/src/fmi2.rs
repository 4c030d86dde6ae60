//! FMI 2.0 Co-Simulation: the C API table and a safe instance over it.

use std::ffi::{c_char, c_int, c_void, CString};
use std::path::Path;
use std::sync::Arc;

use fmi_abi::fmi2::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2False,
    fmi2LastSuccessfulTime, fmi2Status, fmi2Terminated, fmi2ValueReference,
};
use libloading::Library;

use crate::call::{api_table, c_string, owned_strings, Calls, SerializationNames};
use crate::error::{Error, Result};
use crate::logging::{deliver_to_env, LogContext};
use crate::status::Status;
use crate::{DoStepOutcome, StepEnd};

type Component = fmi2Component;
type Vr = fmi2ValueReference;

unsafe extern "C" {
    fn fmi_import_fmi2_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Called by the C shim with the formatted message.
#[unsafe(no_mangle)]
extern "C" fn fmi_import_fmi2_deliver(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = instance;
    // SAFETY: env is the LogContext boxed by Instance2, alive while the instance is.
    unsafe { deliver_to_env(env, status, category, message) }
}

api_table! {
    fmi2;
    required {
        instantiate: fmi2Instantiate;
        free_instance: fmi2FreeInstance;
        setup_experiment: fmi2SetupExperiment;
        enter_initialization_mode: fmi2EnterInitializationMode;
        exit_initialization_mode: fmi2ExitInitializationMode;
        terminate: fmi2Terminate;
        reset: fmi2Reset;
        get_real: fmi2GetReal;
        get_integer: fmi2GetInteger;
        get_boolean: fmi2GetBoolean;
        get_string: fmi2GetString;
        set_real: fmi2SetReal;
        set_integer: fmi2SetInteger;
        set_boolean: fmi2SetBoolean;
        set_string: fmi2SetString;
        do_step: fmi2DoStep;
    }
    optional {
        set_debug_logging: fmi2SetDebugLogging;
        get_fmu_state: fmi2GetFMUstate;
        set_fmu_state: fmi2SetFMUstate;
        free_fmu_state: fmi2FreeFMUstate;
        serialized_fmu_state_size: fmi2SerializedFMUstateSize;
        serialize_fmu_state: fmi2SerializeFMUstate;
        deserialize_fmu_state: fmi2DeSerializeFMUstate;
        get_boolean_status: fmi2GetBooleanStatus;
        get_real_status: fmi2GetRealStatus;
    }
}

const BOOL_CHUNK: usize = 64;

const SERIALIZATION: SerializationNames = SerializationNames {
    size: "fmi2SerializedFMUstateSize",
    write: "fmi2SerializeFMUstate",
    read: "fmi2DeSerializeFMUstate",
};

/// A saved FMU state (fmi2GetFMUstate); free it with [`Instance2::free_fmu_state`]
/// or leave it to fmi2FreeInstance.
#[derive(Debug)]
pub struct FmuState2(*mut c_void);

/// One FMI 2.0 Co-Simulation instance.
pub struct Instance2 {
    api: Arc<Api>,
    component: Component,
    calls: Calls,
    // The FMU keeps a pointer to it for its whole life.
    _callbacks: Box<fmi2CallbackFunctions>,
    /// Held while the instance lives when the FMU may be instantiated once per process.
    pub(crate) once: Option<crate::OnceGuard>,
    strings: Vec<CString>,
}

// SAFETY: an FMI instance may be used from any one thread at a time.
unsafe impl Send for Instance2 {}

pub(crate) struct Instantiate2<'a> {
    pub name: &'a str,
    pub guid: &'a str,
    pub resource_uri: &'a str,
    pub visible: bool,
    pub logging_on: bool,
}

impl Instance2 {
    pub(crate) fn new(
        api: Arc<Api>,
        ctx: Box<LogContext>,
        args: Instantiate2<'_>,
    ) -> Result<Instance2> {
        let cstr = |s: &str, what| c_string(args.name, "fmi2Instantiate", s, what);
        let name = cstr(args.name, "instance name")?;
        let guid = cstr(args.guid, "GUID")?;
        let uri = cstr(args.resource_uri, "resource location")?;
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(fmi_import_fmi2_logger),
            allocate_memory: Some(calloc),
            free_memory: Some(free),
            step_finished: None,
            component_environment: &*ctx as *const LogContext as *mut c_void,
        });
        // SAFETY: all pointers are valid NUL-terminated strings / live boxes.
        let component = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                args.visible as fmi2Boolean,
                args.logging_on as fmi2Boolean,
            )
        };
        if component.is_null() {
            return Err(Error::Instantiate {
                instance: args.name.into(),
                function: "fmi2Instantiate",
                message: ctx.take_problem(),
            });
        }
        Ok(Instance2 {
            api,
            component,
            calls: Calls::new(ctx),
            _callbacks: callbacks,
            once: None,
            strings: Vec::new(),
        })
    }

    pub fn name(&self) -> &str {
        self.calls.name()
    }

    pub fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        self.calls.ensure_alive("fmi2SetDebugLogging")?;
        let Some(f) = self.api.set_debug_logging else {
            return Ok(());
        };
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.component, on as fmi2Boolean, 0, std::ptr::null()) };
        self.calls.check(raw, "fmi2SetDebugLogging").map(|_| ())
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.calls.ensure_alive("fmi2SetupExperiment")?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.setup_experiment)(
                self.component,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.calls.check(raw, "fmi2SetupExperiment").map(|_| ())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        self.calls.ensure_alive("fmi2EnterInitializationMode")?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { (self.api.enter_initialization_mode)(self.component) };
        self.calls.needs_terminate = true;
        self.calls
            .check(raw, "fmi2EnterInitializationMode")
            .map(|_| ())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let (f, c) = (self.api.exit_initialization_mode, self.component);
        self.calls.plain("fmi2ExitInitializationMode", f, c, false)
    }

    pub fn terminate(&mut self) -> Result<()> {
        let (f, c) = (self.api.terminate, self.component);
        self.calls.plain("fmi2Terminate", f, c, true)
    }

    pub fn reset(&mut self) -> Result<()> {
        let (f, c) = (self.api.reset, self.component);
        self.calls.plain("fmi2Reset", f, c, true)
    }

    fn same_len(&self, function: &'static str, a: usize, b: usize) -> Result<()> {
        if a != b {
            return Err(Error::Usage {
                instance: self.calls.name().into(),
                function,
                message: format!("{a} value references but {b} values"),
            });
        }
        Ok(())
    }

    /// fmi2GetReal / fmi2GetInteger: C arrays of the Rust type.
    fn get_values<T>(
        &mut self,
        function: &'static str,
        f: unsafe extern "C" fn(Component, *const Vr, usize, *mut T) -> fmi2Status,
        vrs: &[u32],
        values: &mut [T],
    ) -> Result<()> {
        self.same_len(function, vrs.len(), values.len())?;
        self.calls.ensure_alive(function)?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.calls.check(raw, function).map(|_| ())
    }

    /// fmi2SetReal / fmi2SetInteger; see [`Instance2::get_values`].
    fn set_values<T>(
        &mut self,
        function: &'static str,
        f: unsafe extern "C" fn(Component, *const Vr, usize, *const T) -> fmi2Status,
        vrs: &[u32],
        values: &[T],
    ) -> Result<()> {
        self.same_len(function, vrs.len(), values.len())?;
        self.calls.ensure_alive(function)?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.calls.check(raw, function).map(|_| ())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        self.get_values("fmi2GetReal", self.api.get_real, vrs, values)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.set_values("fmi2SetReal", self.api.set_real, vrs, values)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        self.get_values("fmi2GetInteger", self.api.get_integer, vrs, values)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        self.set_values("fmi2SetInteger", self.api.set_integer, vrs, values)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<()> {
        self.same_len("fmi2GetBoolean", vrs.len(), values.len())?;
        self.calls.ensure_alive("fmi2GetBoolean")?;
        // fmi2Boolean is a C int: convert through a stack buffer, in chunks,
        // so that exchanging booleans allocates nothing.
        let mut raw_values = [0 as fmi2Boolean; BOOL_CHUNK];
        for (vr, out) in vrs.chunks(BOOL_CHUNK).zip(values.chunks_mut(BOOL_CHUNK)) {
            // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
            let raw = unsafe {
                (self.api.get_boolean)(
                    self.component,
                    vr.as_ptr(),
                    vr.len(),
                    raw_values.as_mut_ptr(),
                )
            };
            self.calls.check(raw, "fmi2GetBoolean")?;
            for (v, r) in out.iter_mut().zip(&raw_values) {
                *v = *r != 0;
            }
        }
        Ok(())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        self.same_len("fmi2SetBoolean", vrs.len(), values.len())?;
        self.calls.ensure_alive("fmi2SetBoolean")?;
        let mut raw_values = [0 as fmi2Boolean; BOOL_CHUNK];
        for (vr, inp) in vrs.chunks(BOOL_CHUNK).zip(values.chunks(BOOL_CHUNK)) {
            for (r, v) in raw_values.iter_mut().zip(inp) {
                *r = fmi2Boolean::from(*v);
            }
            // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
            let raw = unsafe {
                (self.api.set_boolean)(self.component, vr.as_ptr(), vr.len(), raw_values.as_ptr())
            };
            self.calls.check(raw, "fmi2SetBoolean")?;
        }
        Ok(())
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        self.calls.ensure_alive("fmi2GetString")?;
        let mut ptrs = vec![std::ptr::null::<c_char>(); vrs.len()];
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.get_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr())
        };
        self.calls.check(raw, "fmi2GetString")?;
        // SAFETY: the FMU returned NUL-terminated strings (or null) that it owns until its next call; they are copied now.
        Ok(unsafe { owned_strings(ptrs) })
    }

    /// One string into `out`, reusing its capacity (no allocation once it
    /// is long enough).
    pub fn get_string_into(&mut self, vr: u32, out: &mut String) -> Result<()> {
        self.calls.ensure_alive("fmi2GetString")?;
        let mut ptr = [std::ptr::null::<c_char>()];
        // SAFETY: a live instance of this binary and arguments valid for the call: one value reference, one out pointer.
        let raw = unsafe { (self.api.get_string)(self.component, &vr, 1, ptr.as_mut_ptr()) };
        self.calls.check(raw, "fmi2GetString")?;
        out.clear();
        // SAFETY: the FMU returned a NUL-terminated string (or null) that it owns until its next call; it is copied now.
        out.push_str(&unsafe { crate::logging::c_text(ptr[0]) });
        Ok(())
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        self.same_len("fmi2SetString", vrs.len(), values.len())?;
        self.calls.ensure_alive("fmi2SetString")?;
        let ptrs = self
            .calls
            .c_strings("fmi2SetString", &mut self.strings, values)?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.set_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        };
        self.calls.check(raw, "fmi2SetString").map(|_| ())
    }

    /// fmi2DoStep. fmi2Discard is an outcome, not an error: the FMU stopped
    /// early (at `last_successful_time` when it can say) or asks to terminate.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior_state: bool) -> Result<DoStepOutcome> {
        self.calls.ensure_alive("fmi2DoStep")?;
        let raw =
            // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
            unsafe { (self.api.do_step)(self.component, t, h, no_set_prior_state as fmi2Boolean) };
        let status = Status::from_raw(raw);
        if status == Status::Discard {
            let mut terminated: fmi2Boolean = fmi2False;
            if let Some(f) = self.api.get_boolean_status {
                // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
                unsafe { f(self.component, fmi2Terminated, &mut terminated) };
            }
            let mut last = f64::NAN;
            if let Some(f) = self.api.get_real_status {
                // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
                if Status::from_raw(unsafe { f(self.component, fmi2LastSuccessfulTime, &mut last) })
                    != Status::Ok
                {
                    last = f64::NAN;
                }
            }
            let _ = self.calls.ctx.take_problem();
            return Ok(DoStepOutcome {
                end: if terminated != 0 {
                    StepEnd::Terminate
                } else {
                    StepEnd::Discarded
                },
                last_successful_time: if last.is_finite() { last } else { t },
                event_handling_needed: false,
            });
        }
        self.calls.check(raw, "fmi2DoStep")?;
        Ok(DoStepOutcome {
            end: StepEnd::Completed,
            last_successful_time: t + h,
            event_handling_needed: false,
        })
    }

    pub fn can_get_set_state(&self) -> bool {
        self.api.get_fmu_state.is_some()
            && self.api.set_fmu_state.is_some()
            && self.api.free_fmu_state.is_some()
    }

    pub fn get_fmu_state(&mut self) -> Result<FmuState2> {
        let (f, c) = (self.api.get_fmu_state, self.component);
        self.calls.get_state("fmi2GetFMUstate", f, c).map(FmuState2)
    }

    pub fn set_fmu_state(&mut self, state: &FmuState2) -> Result<()> {
        let (f, c) = (self.api.set_fmu_state, self.component);
        self.calls.set_state("fmi2SetFMUstate", f, c, state.0)
    }

    pub fn free_fmu_state(&mut self, state: FmuState2) -> Result<()> {
        let (f, c) = (self.api.free_fmu_state, self.component);
        self.calls.free_state("fmi2FreeFMUstate", f, c, state.0)
    }

    /// Whether the FMU exports the three serialization functions.
    pub fn can_serialize_state(&self) -> bool {
        self.api.serialized_fmu_state_size.is_some()
            && self.api.serialize_fmu_state.is_some()
            && self.api.deserialize_fmu_state.is_some()
    }

    /// The bytes of `state` (fmi2SerializedFMUstateSize and fmi2SerializeFMUstate).
    pub fn serialize_fmu_state(&mut self, state: &FmuState2) -> Result<Vec<u8>> {
        let f = (
            self.api.serialized_fmu_state_size,
            self.api.serialize_fmu_state,
        );
        self.calls
            .serialize_state(&SERIALIZATION, f, self.component, state.0)
    }

    /// A new state from bytes that fmi2SerializeFMUstate wrote (fmi2DeSerializeFMUstate).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState2> {
        let f = self.api.deserialize_fmu_state;
        self.calls
            .deserialize_state(&SERIALIZATION, f, self.component, bytes)
            .map(FmuState2)
    }
}

impl Drop for Instance2 {
    fn drop(&mut self) {
        if self.calls.fatal {
            return;
        }
        self.calls
            .free_live_states(self.api.free_fmu_state, self.component);
        // SAFETY: the instance is live (nothing is called after a fatal status) and is freed once, here.
        unsafe {
            if self.calls.needs_terminate {
                (self.api.terminate)(self.component);
            }
            (self.api.free_instance)(self.component);
        }
    }
}
