//! FMI 3.0 Co-Simulation: the C API table and a safe instance over it.

use std::ffi::{c_char, c_int, c_void, CString};
use std::path::Path;
use std::sync::Arc;

use fmi_abi::fmi3::{fmi3Instance, fmi3Status, fmi3ValueReference};
use libloading::Library;

use crate::call::{api_table, c_string, owned_strings, Calls, SerializationNames};
use crate::error::{Error, Result};
use crate::logging::{deliver_to_env, LogContext};
use crate::status::Status;
use crate::{DoStepOutcome, StepEnd};

type Inst = fmi3Instance;
type Vr = fmi3ValueReference;

unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the LogContext boxed by Instance3, alive while the instance is.
    unsafe { deliver_to_env(env, status, category, message) }
}

api_table! {
    fmi3;
    required {
        instantiate: fmi3InstantiateCoSimulation;
        free_instance: fmi3FreeInstance;
        enter_initialization_mode: fmi3EnterInitializationMode;
        exit_initialization_mode: fmi3ExitInitializationMode;
        terminate: fmi3Terminate;
        reset: fmi3Reset;
        get_float64: fmi3GetFloat64;
        set_float64: fmi3SetFloat64;
        get_boolean: fmi3GetBoolean;
        set_boolean: fmi3SetBoolean;
        get_string: fmi3GetString;
        set_string: fmi3SetString;
        do_step: fmi3DoStep;
    }
    optional {
        set_debug_logging: fmi3SetDebugLogging;
        get_float32: fmi3GetFloat32;
        set_float32: fmi3SetFloat32;
        get_int8: fmi3GetInt8;
        set_int8: fmi3SetInt8;
        get_uint8: fmi3GetUInt8;
        set_uint8: fmi3SetUInt8;
        get_int16: fmi3GetInt16;
        set_int16: fmi3SetInt16;
        get_uint16: fmi3GetUInt16;
        set_uint16: fmi3SetUInt16;
        get_int32: fmi3GetInt32;
        set_int32: fmi3SetInt32;
        get_uint32: fmi3GetUInt32;
        set_uint32: fmi3SetUInt32;
        get_int64: fmi3GetInt64;
        set_int64: fmi3SetInt64;
        get_uint64: fmi3GetUInt64;
        set_uint64: fmi3SetUInt64;
        enter_event_mode: fmi3EnterEventMode;
        enter_step_mode: fmi3EnterStepMode;
        update_discrete_states: fmi3UpdateDiscreteStates;
        get_fmu_state: fmi3GetFMUState;
        set_fmu_state: fmi3SetFMUState;
        free_fmu_state: fmi3FreeFMUState;
        serialized_fmu_state_size: fmi3SerializedFMUStateSize;
        serialize_fmu_state: fmi3SerializeFMUState;
        deserialize_fmu_state: fmi3DeserializeFMUState;
        get_binary: fmi3GetBinary;
        set_binary: fmi3SetBinary;
        enter_configuration_mode: fmi3EnterConfigurationMode;
        exit_configuration_mode: fmi3ExitConfigurationMode;
    }
}

const SERIALIZATION: SerializationNames = SerializationNames {
    size: "fmi3SerializedFMUStateSize",
    write: "fmi3SerializeFMUState",
    read: "fmi3DeserializeFMUState",
};

/// A saved FMU state (fmi3GetFMUState).
#[derive(Debug)]
pub struct FmuState3(*mut c_void);

/// One FMI 3.0 Co-Simulation instance.
pub struct Instance3 {
    api: Arc<Api>,
    inst: Inst,
    calls: Calls,
    event_mode_used: bool,
    strings: Vec<CString>,
    /// Held while the instance lives when the FMU may be instantiated once per process.
    pub(crate) once: Option<crate::OnceGuard>,
}

// SAFETY: an FMI instance may be used from any one thread at a time.
unsafe impl Send for Instance3 {}

pub(crate) struct Instantiate3<'a> {
    pub name: &'a str,
    pub token: &'a str,
    pub resource_path: &'a str,
    pub visible: bool,
    pub logging_on: bool,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
}

/// The shape of every `fmi3Get<Type>TYPE` / `fmi3Set<Type>TYPE` of a numeric or Boolean type.
type GetFn<T> = unsafe extern "C" fn(Inst, *const Vr, usize, *mut T, usize) -> fmi3Status;
type SetFn<T> = unsafe extern "C" fn(Inst, *const Vr, usize, *const T, usize) -> fmi3Status;

/// `get_<type>` / `set_<type>` for one FMI 3.0 type. The API field is a
/// function (required by this importer) or an `Option` of one (optional);
/// `.into()` makes both an `Option`.
macro_rules! typed_access {
    ($get:ident, $set:ident, $t:ty, $gname:literal, $sname:literal) => {
        pub fn $get(&mut self, vrs: &[u32], values: &mut [$t]) -> Result<()> {
            self.get_values($gname, self.api.$get.into(), vrs, values)
        }
        pub fn $set(&mut self, vrs: &[u32], values: &[$t]) -> Result<()> {
            self.set_values($sname, self.api.$set.into(), vrs, values)
        }
    };
}

impl Instance3 {
    pub(crate) fn new(
        api: Arc<Api>,
        ctx: Box<LogContext>,
        args: Instantiate3<'_>,
    ) -> Result<Instance3> {
        let cstr = |s: &str, what| c_string(args.name, "fmi3InstantiateCoSimulation", s, what);
        let name = cstr(args.name, "instance name")?;
        let token = cstr(args.token, "instantiation token")?;
        let path = cstr(args.resource_path, "resource path")?;
        let env = &*ctx as *const LogContext as *mut c_void;
        // SAFETY: valid strings, a live boxed environment, a non-unwinding callback.
        let inst = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                args.visible,
                args.logging_on,
                args.event_mode_used,
                args.early_return_allowed,
                std::ptr::null(),
                0,
                env,
                Some(log_message),
                None,
            )
        };
        if inst.is_null() {
            return Err(Error::Instantiate {
                instance: args.name.into(),
                function: "fmi3InstantiateCoSimulation",
                message: ctx.take_problem(),
            });
        }
        Ok(Instance3 {
            api,
            inst,
            calls: Calls::new(ctx),
            event_mode_used: args.event_mode_used,
            strings: Vec::new(),
            once: None,
        })
    }

    pub fn name(&self) -> &str {
        self.calls.name()
    }

    /// Every fmi3Get<Type> of a numeric or Boolean type: C arrays of the
    /// Rust type, with the values' count passed separately. `f` is `None`
    /// when the (optional) function is not exported.
    fn get_values<T>(
        &mut self,
        function: &'static str,
        f: Option<GetFn<T>>,
        vrs: &[u32],
        values: &mut [T],
    ) -> Result<()> {
        self.calls.ensure_alive(function)?;
        let f = f.ok_or_else(|| self.calls.unsupported(function))?;
        let (n, nv) = (vrs.len(), values.len());
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.inst, vrs.as_ptr(), n, values.as_mut_ptr(), nv) };
        self.calls.check(raw, function).map(|_| ())
    }

    /// Every fmi3Set<Type>; see [`Instance3::get_values`].
    fn set_values<T>(
        &mut self,
        function: &'static str,
        f: Option<SetFn<T>>,
        vrs: &[u32],
        values: &[T],
    ) -> Result<()> {
        self.calls.ensure_alive(function)?;
        let f = f.ok_or_else(|| self.calls.unsupported(function))?;
        let (n, nv) = (vrs.len(), values.len());
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.inst, vrs.as_ptr(), n, values.as_ptr(), nv) };
        self.calls.check(raw, function).map(|_| ())
    }

    pub fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        self.calls.ensure_alive("fmi3SetDebugLogging")?;
        let Some(f) = self.api.set_debug_logging else {
            return Ok(());
        };
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.inst, on, 0, std::ptr::null()) };
        self.calls.check(raw, "fmi3SetDebugLogging").map(|_| ())
    }

    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.calls.ensure_alive("fmi3EnterInitializationMode")?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.enter_initialization_mode)(
                self.inst,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.calls.needs_terminate = true;
        self.calls
            .check(raw, "fmi3EnterInitializationMode")
            .map(|_| ())
    }

    /// Leaves initialization mode. With event mode in use the FMU is then in
    /// event mode: the discrete states are updated and step mode entered here.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let (f, c) = (self.api.exit_initialization_mode, self.inst);
        self.calls
            .plain("fmi3ExitInitializationMode", f, c, false)?;
        if self.event_mode_used {
            self.update_discrete_states()?;
            self.enter_step_mode()?;
        }
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<()> {
        let (f, c) = (self.api.terminate, self.inst);
        self.calls.plain("fmi3Terminate", f, c, true)
    }

    pub fn reset(&mut self) -> Result<()> {
        let (f, c) = (self.api.reset, self.inst);
        self.calls.plain("fmi3Reset", f, c, true)
    }

    typed_access!(
        get_float64,
        set_float64,
        f64,
        "fmi3GetFloat64",
        "fmi3SetFloat64"
    );
    typed_access!(
        get_float32,
        set_float32,
        f32,
        "fmi3GetFloat32",
        "fmi3SetFloat32"
    );
    typed_access!(get_int8, set_int8, i8, "fmi3GetInt8", "fmi3SetInt8");
    typed_access!(get_uint8, set_uint8, u8, "fmi3GetUInt8", "fmi3SetUInt8");
    typed_access!(get_int16, set_int16, i16, "fmi3GetInt16", "fmi3SetInt16");
    typed_access!(
        get_uint16,
        set_uint16,
        u16,
        "fmi3GetUInt16",
        "fmi3SetUInt16"
    );
    typed_access!(get_int32, set_int32, i32, "fmi3GetInt32", "fmi3SetInt32");
    typed_access!(
        get_uint32,
        set_uint32,
        u32,
        "fmi3GetUInt32",
        "fmi3SetUInt32"
    );
    typed_access!(get_int64, set_int64, i64, "fmi3GetInt64", "fmi3SetInt64");
    typed_access!(
        get_uint64,
        set_uint64,
        u64,
        "fmi3GetUInt64",
        "fmi3SetUInt64"
    );

    typed_access!(
        get_boolean,
        set_boolean,
        bool,
        "fmi3GetBoolean",
        "fmi3SetBoolean"
    );

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        self.get_strings(vrs, vrs.len())
    }

    /// fmi3GetString of `n_values` strings in all (array variables hold
    /// several each).
    pub fn get_strings(&mut self, vrs: &[u32], n_values: usize) -> Result<Vec<String>> {
        self.calls.ensure_alive("fmi3GetString")?;
        let mut ptrs = vec![std::ptr::null::<c_char>(); n_values];
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.get_string)(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_mut_ptr(),
                ptrs.len(),
            )
        };
        self.calls.check(raw, "fmi3GetString")?;
        // SAFETY: the FMU returned NUL-terminated strings (or null) that it owns until its next call; they are copied now.
        Ok(unsafe { owned_strings(ptrs) })
    }

    /// One string into `out`, reusing its capacity.
    pub fn get_string_into(&mut self, vr: u32, out: &mut String) -> Result<()> {
        self.calls.ensure_alive("fmi3GetString")?;
        let mut ptr = [std::ptr::null::<c_char>()];
        // SAFETY: a live instance of this binary and arguments valid for the call: one value reference, one out pointer.
        let raw = unsafe { (self.api.get_string)(self.inst, &vr, 1, ptr.as_mut_ptr(), 1) };
        self.calls.check(raw, "fmi3GetString")?;
        out.clear();
        // SAFETY: the FMU returned a NUL-terminated string (or null) that it owns until its next call; it is copied now.
        out.push_str(&unsafe { crate::logging::c_text(ptr[0]) });
        Ok(())
    }

    /// One binary into `out`, reusing its capacity.
    pub fn get_binary_into(&mut self, vr: u32, out: &mut Vec<u8>) -> Result<()> {
        const F: &str = "fmi3GetBinary";
        self.calls.ensure_alive(F)?;
        let f = self
            .api
            .get_binary
            .ok_or_else(|| self.calls.unsupported(F))?;
        let (mut size, mut ptr) = (0usize, std::ptr::null::<u8>());
        // SAFETY: a live instance of this binary; one value reference, one size and one pointer out.
        let raw = unsafe { f(self.inst, &vr, 1, &mut size, &mut ptr, 1) };
        self.calls.check(raw, F)?;
        out.clear();
        if !ptr.is_null() && size > 0 {
            // SAFETY: the FMU returned `size` readable bytes at `ptr`, valid until its next call; copied now.
            out.extend_from_slice(unsafe { std::slice::from_raw_parts(ptr, size) });
        }
        Ok(())
    }

    /// fmi3GetBinary of `n_values` values in all, each copied out of the
    /// FMU's memory (valid only until its next call).
    pub fn get_binary(&mut self, vrs: &[u32], n_values: usize) -> Result<Vec<Vec<u8>>> {
        const F: &str = "fmi3GetBinary";
        self.calls.ensure_alive(F)?;
        let f = self
            .api
            .get_binary
            .ok_or_else(|| self.calls.unsupported(F))?;
        let mut sizes = vec![0usize; n_values];
        let mut ptrs = vec![std::ptr::null::<u8>(); n_values];
        // SAFETY: a live instance of this binary; the size and pointer arrays both hold n_values entries.
        let raw = unsafe {
            f(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_mut_ptr(),
                ptrs.as_mut_ptr(),
                n_values,
            )
        };
        self.calls.check(raw, F)?;
        Ok(ptrs
            .iter()
            .zip(&sizes)
            .map(|(&p, &n)| {
                if p.is_null() || n == 0 {
                    Vec::new()
                } else {
                    // SAFETY: the FMU returned `n` readable bytes at `p`, valid until its next call; copied now.
                    unsafe { std::slice::from_raw_parts(p, n) }.to_vec()
                }
            })
            .collect())
    }

    /// fmi3SetBinary, one byte string per value.
    pub fn set_binary(&mut self, vrs: &[u32], values: &[&[u8]]) -> Result<()> {
        const F: &str = "fmi3SetBinary";
        self.calls.ensure_alive(F)?;
        let f = self
            .api
            .set_binary
            .ok_or_else(|| self.calls.unsupported(F))?;
        let sizes: Vec<usize> = values.iter().map(|v| v.len()).collect();
        let ptrs: Vec<*const u8> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: a live instance of this binary; each pointer addresses its size in bytes, alive for the call.
        let raw = unsafe {
            f(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                sizes.as_ptr(),
                ptrs.as_ptr(),
                values.len(),
            )
        };
        self.calls.check(raw, F).map(|_| ())
    }

    /// fmi3EnterConfigurationMode: from Instantiated, structural parameters
    /// may then be set.
    pub fn enter_configuration_mode(&mut self) -> Result<()> {
        self.calls.ensure_alive("fmi3EnterConfigurationMode")?;
        self.mode_change(
            "fmi3EnterConfigurationMode",
            self.api.enter_configuration_mode,
        )
    }

    pub fn exit_configuration_mode(&mut self) -> Result<()> {
        self.calls.ensure_alive("fmi3ExitConfigurationMode")?;
        self.mode_change(
            "fmi3ExitConfigurationMode",
            self.api.exit_configuration_mode,
        )
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        self.calls.ensure_alive("fmi3SetString")?;
        let ptrs = self
            .calls
            .c_strings("fmi3SetString", &mut self.strings, values)?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.set_string)(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        };
        self.calls.check(raw, "fmi3SetString").map(|_| ())
    }

    /// fmi3DoStep. The outputs `terminateSimulation`, `earlyReturn`,
    /// `lastSuccessfulTime` and `eventHandlingNeeded` become a [`DoStepOutcome`];
    /// when event mode is used and the FMU asks for it, the event is handled
    /// here (event mode, discrete-state update to a fixed point, step mode).
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior_state: bool) -> Result<DoStepOutcome> {
        self.calls.ensure_alive("fmi3DoStep")?;
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last = t + h;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe {
            (self.api.do_step)(
                self.inst,
                t,
                h,
                no_set_prior_state,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        let status = Status::from_raw(raw);
        if status == Status::Discard {
            let _ = self.calls.ctx.take_problem();
            return Ok(DoStepOutcome {
                end: if terminate {
                    StepEnd::Terminate
                } else {
                    StepEnd::Discarded
                },
                last_successful_time: last,
                event_handling_needed: event,
            });
        }
        self.calls.check(raw, "fmi3DoStep")?;
        if event && self.event_mode_used && !terminate {
            self.enter_event_mode()?;
            terminate = self.update_discrete_states()?;
            if !terminate {
                self.enter_step_mode()?;
            }
        }
        let end = if terminate {
            StepEnd::Terminate
        } else if early {
            StepEnd::EarlyReturn
        } else {
            StepEnd::Completed
        };
        Ok(DoStepOutcome {
            end,
            last_successful_time: if early || terminate { last } else { t + h },
            event_handling_needed: event,
        })
    }

    fn enter_event_mode(&mut self) -> Result<()> {
        self.mode_change("fmi3EnterEventMode", self.api.enter_event_mode)
    }

    fn enter_step_mode(&mut self) -> Result<()> {
        self.mode_change("fmi3EnterStepMode", self.api.enter_step_mode)
    }

    /// An optional function of the instance alone that changes its mode.
    fn mode_change(
        &mut self,
        function: &'static str,
        f: Option<unsafe extern "C" fn(Inst) -> c_int>,
    ) -> Result<()> {
        let f = f.ok_or_else(|| self.calls.unsupported(function))?;
        // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
        let raw = unsafe { f(self.inst) };
        self.calls.check(raw, function).map(|_| ())
    }

    /// Iterates fmi3UpdateDiscreteStates until no further update is needed;
    /// returns whether the FMU asked to terminate.
    fn update_discrete_states(&mut self) -> Result<bool> {
        let f = self
            .api
            .update_discrete_states
            .ok_or_else(|| self.calls.unsupported("fmi3UpdateDiscreteStates"))?;
        // A bound against FMUs that never settle; the standard requires that they do.
        for _ in 0..1000 {
            let (mut again, mut terminate, mut nominals, mut values, mut next_defined) =
                (false, false, false, false, false);
            let mut next = 0.0;
            // SAFETY: a live instance of this binary and arguments valid for the call: slices with their lengths, NUL-terminated strings, out pointers to locals.
            let raw = unsafe {
                f(
                    self.inst,
                    &mut again,
                    &mut terminate,
                    &mut nominals,
                    &mut values,
                    &mut next_defined,
                    &mut next,
                )
            };
            self.calls.check(raw, "fmi3UpdateDiscreteStates")?;
            if terminate {
                return Ok(true);
            }
            if !again {
                return Ok(false);
            }
        }
        Err(Error::Usage {
            instance: self.calls.name().into(),
            function: "fmi3UpdateDiscreteStates",
            message: "discrete states did not settle after 1000 updates".into(),
        })
    }

    pub fn can_get_set_state(&self) -> bool {
        self.api.get_fmu_state.is_some()
            && self.api.set_fmu_state.is_some()
            && self.api.free_fmu_state.is_some()
    }

    pub fn get_fmu_state(&mut self) -> Result<FmuState3> {
        let (f, c) = (self.api.get_fmu_state, self.inst);
        self.calls.get_state("fmi3GetFMUState", f, c).map(FmuState3)
    }

    pub fn set_fmu_state(&mut self, state: &FmuState3) -> Result<()> {
        let (f, c) = (self.api.set_fmu_state, self.inst);
        self.calls.set_state("fmi3SetFMUState", f, c, state.0)
    }

    pub fn free_fmu_state(&mut self, state: FmuState3) -> Result<()> {
        let (f, c) = (self.api.free_fmu_state, self.inst);
        self.calls.free_state("fmi3FreeFMUState", f, c, state.0)
    }

    /// Whether the FMU exports the three serialization functions.
    pub fn can_serialize_state(&self) -> bool {
        self.api.serialized_fmu_state_size.is_some()
            && self.api.serialize_fmu_state.is_some()
            && self.api.deserialize_fmu_state.is_some()
    }

    /// The bytes of `state` (fmi3SerializedFMUStateSize and fmi3SerializeFMUState).
    pub fn serialize_fmu_state(&mut self, state: &FmuState3) -> Result<Vec<u8>> {
        let f = (
            self.api.serialized_fmu_state_size,
            self.api.serialize_fmu_state,
        );
        self.calls
            .serialize_state(&SERIALIZATION, f, self.inst, state.0)
    }

    /// A new state from bytes that fmi3SerializeFMUState wrote (fmi3DeserializeFMUState).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState3> {
        let f = self.api.deserialize_fmu_state;
        self.calls
            .deserialize_state(&SERIALIZATION, f, self.inst, bytes)
            .map(FmuState3)
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        if self.calls.fatal {
            return;
        }
        self.calls
            .free_live_states(self.api.free_fmu_state, self.inst);
        // SAFETY: the instance is live (nothing is called after a fatal status) and is freed once, here.
        unsafe {
            if self.calls.needs_terminate {
                (self.api.terminate)(self.inst);
            }
            (self.api.free_instance)(self.inst);
        }
    }
}
