//! Helpers for calling the exported C functions in-process: a log-capturing
//! callback for each standard, passed the test's own message buffer as the
//! instance environment.
#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};

use fmu_export::fmi_abi::fmi2::{fmi2CallbackFunctions, fmi2CallbackLogger};

/// Messages one instance logged: (status, category, text).
#[derive(Default, Debug)]
pub struct Captured {
    pub messages: Vec<(i32, String, String)>,
}

impl Captured {
    pub fn contains(&self, needle: &str) -> bool {
        self.messages.iter().any(|(_, _, m)| m.contains(needle))
    }
    pub fn errors(&self) -> usize {
        self.messages.iter().filter(|(s, _, _)| *s == 3).count()
    }
}

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the caller's contract: `p` is a NUL-terminated string.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Stable Rust cannot define a C-variadic function. The layer always calls
/// the FMI 2.0 logger as `(env, name, status, category, "%s", text)`; on
/// x86_64 System V a variadic call passes these six integer-class arguments
/// in the same registers as a non-variadic one, so this fixed-arity function
/// receives them unchanged.
unsafe extern "C" fn fmi2_logger_fixed(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    // SAFETY: `env` is the test's `Captured`, given as the instance environment; it outlives the instance.
    let cap = unsafe { &mut *(env as *mut Captured) };
    // SAFETY: the layer passes NUL-terminated strings that are valid during the callback.
    let fmt = unsafe { text(format) };
    assert_eq!(fmt, "%s", "the layer must pass its text as a %s argument");
    cap.messages
        // SAFETY: the layer passes NUL-terminated strings that are valid during the callback.
        .push((status, unsafe { text(category) }, unsafe { text(arg) }));
}

pub fn fmi2_callbacks(cap: &mut Captured) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    let logger: Fixed = fmi2_logger_fixed;
    fmi2CallbackFunctions {
        // SAFETY: see `fmi2_logger_fixed` (same calling convention for these arguments).
        logger: unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(logger) },
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: cap as *mut Captured as *mut c_void,
    }
}

pub unsafe extern "C" fn fmi3_logger(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is the test's `Captured`, given as the instance environment; it outlives the instance.
    let cap = unsafe { &mut *(env as *mut Captured) };
    cap.messages
        // SAFETY: the layer passes NUL-terminated strings that are valid during the callback.
        .push((status, unsafe { text(category) }, unsafe { text(message) }));
}

pub fn cstr(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// The project's seeded PRNG, so random tests are reproducible.
#[allow(unused_imports)] // each test binary that includes this module uses a part of it
pub use prng::SplitMix64 as Rng;

/// `fmi3InstantiateCoSimulation` of this test binary's exports (every
/// test that uses this module calls `export_fmi!`), as the tests call it:
/// not visible, no resource location, no required intermediate variables,
/// no early return, no intermediate-update callback; `env` is handed back
/// to `logger`.
///
/// # Safety
/// `env` must stay valid for the instance's life (or `logger` be `None`).
pub unsafe fn instantiate_cs3(
    name: &str,
    token: &str,
    logging_on: bool,
    event_mode: bool,
    env: *mut c_void,
    logger: fmu_export::fmi_abi::fmi3::fmi3LogMessageCallback,
) -> fmu_export::fmi_abi::fmi3::fmi3Instance {
    let (name, token) = (cstr(name), cstr(token));
    // SAFETY: NUL-terminated strings that live through the call, null for
    // the optional pointers with a zero count; `env` is the caller's contract.
    unsafe {
        crate::__fmi3_exports::fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            logging_on,
            event_mode,
            false,
            std::ptr::null(),
            0,
            env,
            logger,
            None,
        )
    }
}
