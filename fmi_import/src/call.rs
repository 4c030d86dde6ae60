//! What the FMI 2.0 and FMI 3.0 instances share on the importing side: the
//! bookkeeping of one instance's calls (fatal, needs-terminate), turning a
//! returned status into a result, C string conversions, and the macro that
//! loads a standard's table of C functions.

use std::ffi::{c_char, c_int, c_void, CString};

use crate::error::{Error, Result};
use crate::logging::{c_text, LogContext};
use crate::status::Status;

/// A function of the instance alone.
pub(crate) type InstanceOnly = unsafe extern "C" fn(*mut c_void) -> c_int;
/// fmi2/fmi3 Get- and FreeFMUstate: (instance, in/out state handle).
pub(crate) type StateOut = unsafe extern "C" fn(*mut c_void, *mut *mut c_void) -> c_int;
/// fmi2/fmi3 SetFMUstate: (instance, state).
pub(crate) type StateIn = unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int;

/// fmi2/fmi3 SerializedFMUstateSize: (instance, state, out size).
pub(crate) type StateSize = unsafe extern "C" fn(*mut c_void, *mut c_void, *mut usize) -> c_int;
/// fmi2/fmi3 SerializeFMUstate: (instance, state, buffer, size); the byte
/// type is the standard's (`char` in FMI 2.0, `uint8_t` in FMI 3.0).
pub(crate) type StateWrite<B> =
    unsafe extern "C" fn(*mut c_void, *mut c_void, *mut B, usize) -> c_int;
/// fmi2/fmi3 DeSerializeFMUstate: (instance, bytes, size, out state).
pub(crate) type StateRead<B> =
    unsafe extern "C" fn(*mut c_void, *const B, usize, *mut *mut c_void) -> c_int;

/// The names of a standard's three serialization functions.
pub(crate) struct SerializationNames {
    pub size: &'static str,
    pub write: &'static str,
    pub read: &'static str,
}

/// The state of one instance's calls that both standards keep alike.
pub(crate) struct Calls {
    /// The FMU keeps a pointer to it for its whole life (its environment).
    pub(crate) ctx: Box<LogContext>,
    /// After a fatal status nothing may be called, not even FreeInstance.
    pub(crate) fatal: bool,
    /// Initialised and not yet terminated: dropping the instance terminates it.
    pub(crate) needs_terminate: bool,
    /// FMU states got and not yet freed: freed with the instance.
    pub(crate) live_states: Vec<*mut c_void>,
}

impl Calls {
    pub(crate) fn new(ctx: Box<LogContext>) -> Calls {
        Calls {
            ctx,
            fatal: false,
            needs_terminate: false,
            live_states: Vec::new(),
        }
    }

    /// Frees every state still live, before the instance is freed (the
    /// states belong to it; the standards do not free them with it).
    pub(crate) fn free_live_states(&mut self, f: Option<StateOut>, instance: *mut c_void) {
        let Some(f) = f else { return };
        for state in std::mem::take(&mut self.live_states) {
            let mut p = state;
            // SAFETY: `state` came from this instance's GetFMUstate and was
            // not freed (FreeFMUstate removes it from the list); the instance
            // is alive (not yet freed, not fatal).
            unsafe { f(instance, &mut p) };
        }
    }

    pub(crate) fn name(&self) -> &str {
        &self.ctx.instance
    }

    /// `Ok` and `Warning` pass; every other status is an error quoting the
    /// FMU's last logged problem.
    pub(crate) fn check(&mut self, raw: c_int, function: &'static str) -> Result<Status> {
        let status = Status::from_raw(raw);
        match status {
            Status::Ok | Status::Warning => Ok(status),
            _ => {
                if status == Status::Fatal {
                    self.fatal = true;
                }
                if status == Status::Error {
                    // After an Error only Reset or FreeInstance are allowed.
                    self.needs_terminate = false;
                }
                Err(Error::Status {
                    instance: self.ctx.instance.clone(),
                    function,
                    status,
                    message: self.ctx.take_problem(),
                })
            }
        }
    }

    pub(crate) fn ensure_alive(&self, function: &'static str) -> Result<()> {
        if self.fatal {
            return Err(Error::Usage {
                instance: self.ctx.instance.clone(),
                function,
                message: "the instance had a fatal error".into(),
            });
        }
        Ok(())
    }

    /// An optional function the FMU does not export.
    pub(crate) fn unsupported(&self, function: &'static str) -> Error {
        Error::Unsupported {
            instance: self.ctx.instance.clone(),
            function,
        }
    }

    /// A call of the instance alone (exitInitializationMode, terminate,
    /// reset: the same C signature in both standards). `ends_run`: after it
    /// the instance no longer needs terminating, even if the call fails.
    pub(crate) fn plain(
        &mut self,
        function: &'static str,
        f: InstanceOnly,
        instance: *mut c_void,
        ends_run: bool,
    ) -> Result<()> {
        self.ensure_alive(function)?;
        if ends_run {
            self.needs_terminate = false;
        }
        // SAFETY: `f` is this API's function of the binary that created `instance`, which is live; out pointers are locals.
        let raw = unsafe { f(instance) };
        self.check(raw, function).map(|_| ())
    }

    /// GetFMUstate (the same C signature in both standards): a new state.
    pub(crate) fn get_state(
        &mut self,
        function: &'static str,
        f: Option<StateOut>,
        instance: *mut c_void,
    ) -> Result<*mut c_void> {
        self.ensure_alive(function)?;
        let f = f.ok_or_else(|| self.unsupported(function))?;
        let mut state = std::ptr::null_mut();
        // SAFETY: `f` is this API's function of the binary that created `instance`, which is live; out pointers are locals.
        let raw = unsafe { f(instance, &mut state) };
        self.check(raw, function)?;
        if !state.is_null() {
            self.live_states.push(state);
        }
        Ok(state)
    }

    /// SetFMUstate.
    pub(crate) fn set_state(
        &mut self,
        function: &'static str,
        f: Option<StateIn>,
        instance: *mut c_void,
        state: *mut c_void,
    ) -> Result<()> {
        self.ensure_alive(function)?;
        let f = f.ok_or_else(|| self.unsupported(function))?;
        // SAFETY: `f` is this API's function of the binary that created `instance`, which is live; out pointers are locals.
        let raw = unsafe { f(instance, state) };
        self.check(raw, function).map(|_| ())
    }

    /// FreeFMUstate.
    pub(crate) fn free_state(
        &mut self,
        function: &'static str,
        f: Option<StateOut>,
        instance: *mut c_void,
        state: *mut c_void,
    ) -> Result<()> {
        self.ensure_alive(function)?;
        let f = f.ok_or_else(|| self.unsupported(function))?;
        let mut p = state;
        // SAFETY: `f` is this API's function of the binary that created `instance`, which is live; out pointers are locals.
        let raw = unsafe { f(instance, &mut p) };
        self.live_states.retain(|s| *s != state);
        self.check(raw, function).map(|_| ())
    }

    /// SerializedFMUstateSize, then SerializeFMUstate into a buffer of
    /// exactly that size: the state's bytes.
    pub(crate) fn serialize_state<B>(
        &mut self,
        names: &SerializationNames,
        (size, write): (Option<StateSize>, Option<StateWrite<B>>),
        instance: *mut c_void,
        state: *mut c_void,
    ) -> Result<Vec<u8>> {
        self.ensure_alive(names.size)?;
        let size = size.ok_or_else(|| self.unsupported(names.size))?;
        let write = write.ok_or_else(|| self.unsupported(names.write))?;
        let mut n = 0usize;
        // SAFETY: `size` is this API's function of the binary that created `instance`, which is live; `state` came from it; the out pointer is a local.
        let raw = unsafe { size(instance, state, &mut n) };
        self.check(raw, names.size)?;
        let mut bytes = vec![0u8; n];
        // SAFETY: as above; the buffer has the `n` bytes the FMU asked for,
        // and `B` is a one-byte type (char / uint8_t).
        let raw = unsafe { write(instance, state, bytes.as_mut_ptr().cast::<B>(), n) };
        self.check(raw, names.write)?;
        Ok(bytes)
    }

    /// DeSerializeFMUstate: a new state from `bytes`, freed with the
    /// instance unless freed before.
    pub(crate) fn deserialize_state<B>(
        &mut self,
        names: &SerializationNames,
        read: Option<StateRead<B>>,
        instance: *mut c_void,
        bytes: &[u8],
    ) -> Result<*mut c_void> {
        self.ensure_alive(names.read)?;
        let read = read.ok_or_else(|| self.unsupported(names.read))?;
        let mut state = std::ptr::null_mut();
        // SAFETY: `read` is this API's function of the binary that created
        // `instance`, which is live; `bytes` is a live slice of one-byte
        // values of the given length; the out pointer is a local.
        let raw = unsafe {
            read(
                instance,
                bytes.as_ptr().cast::<B>(),
                bytes.len(),
                &mut state,
            )
        };
        self.check(raw, names.read)?;
        if !state.is_null() {
            self.live_states.push(state);
        }
        Ok(state)
    }

    /// `values` as C strings, kept in `store` until the next call (the FMU
    /// may read them until then); returns the pointers to pass.
    pub(crate) fn c_strings(
        &self,
        function: &'static str,
        store: &mut Vec<CString>,
        values: &[&str],
    ) -> Result<Vec<*const c_char>> {
        store.clear();
        for v in values {
            store.push(c_string(&self.ctx.instance, function, v, "value")?);
        }
        Ok(store.iter().map(|c| c.as_ptr()).collect())
    }
}

/// `s` as a C string; a NUL byte inside is a usage error naming `what`.
pub(crate) fn c_string(
    instance: &str,
    function: &'static str,
    s: &str,
    what: &'static str,
) -> Result<CString> {
    CString::new(s).map_err(|_| Error::Usage {
        instance: instance.into(),
        function,
        message: format!("{what} contains a NUL byte"),
    })
}

/// Strings a Get call returned. The FMU owns them until its next call, so
/// they are copied now.
///
/// # Safety
/// Each pointer is null or a NUL-terminated string.
pub(crate) unsafe fn owned_strings(ptrs: Vec<*const c_char>) -> Vec<String> {
    ptrs.into_iter()
        // SAFETY: the caller's contract: each pointer is null or NUL-terminated.
        .map(|p| unsafe { c_text(p) }.into_owned())
        .collect()
}

/// The table of a standard's C functions, loaded from the binary: required
/// functions are an error when missing, optional ones `None`. Each line
/// names a field and a function of `fmi_abi::<standard>::symbol`, which
/// gives both the symbol's name and its C type.
macro_rules! api_table {
    ($std:ident;
     required { $($name:ident : $sym:ident;)* }
     optional { $($oname:ident : $osym:ident;)* }) => {
        pub(crate) struct Api {
            $(pub $name: <fmi_abi::$std::symbol::$sym as fmi_abi::Function>::Type,)*
            $(pub $oname: Option<<fmi_abi::$std::symbol::$osym as fmi_abi::Function>::Type>,)*
            _lib: Arc<Library>,
        }
        impl Api {
            pub(crate) fn load(lib: Arc<Library>, binary: &Path) -> Result<Api> {
                use fmi_abi::Function;
                // SAFETY: each symbol is read with its type from fmi_abi,
                // the standard's fmi*FunctionTypes.h; `_lib` keeps the
                // library loaded as long as the pointers are held.
                unsafe {
                    Ok(Api {
                        $($name: *lib
                            .get::<<fmi_abi::$std::symbol::$sym as Function>::Type>(
                                fmi_abi::$std::symbol::$sym::NAME.to_bytes_with_nul(),
                            )
                            .map_err(|_| Error::MissingSymbol {
                                binary: binary.to_path_buf(),
                                symbol: stringify!($sym),
                            })?,)*
                        $($oname: lib
                            .get::<<fmi_abi::$std::symbol::$osym as Function>::Type>(
                                fmi_abi::$std::symbol::$osym::NAME.to_bytes_with_nul(),
                            )
                            .ok()
                            .map(|s| *s),)*
                        _lib: lib,
                    })
                }
            }
        }
    };
}
pub(crate) use api_table;
