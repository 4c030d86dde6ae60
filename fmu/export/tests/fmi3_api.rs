//! The FMI 3.0 C API of the SampledLag test model, in-process.

mod common;

use std::ffi::{c_int, c_void};
use std::ptr::{null, null_mut};

use common::{cstr, fmi3_logger, instantiate_cs3, Captured};
use fmu_export::sampled_lag::table as t;
use fmu_export::sampled_lag::SampledLag;
use fmu_export::Model;

fmu_export::export_fmi!(SampledLag);
use __fmi3_exports::*;

const OK: c_int = 0;
const ERROR: c_int = 3;

struct Fmu {
    i: *mut c_void,
    cap: Box<Captured>,
}

fn token() -> String {
    SampledLag::description().guid()
}

fn instantiate_with(token: &str, event_mode: bool) -> Fmu {
    let mut cap = Box::<Captured>::default();
    let env = &mut *cap as *mut Captured as *mut c_void;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let i = unsafe { instantiate_cs3("lag3", token, false, event_mode, env, Some(fmi3_logger)) };
    Fmu { i, cap }
}

fn instantiate() -> Fmu {
    let f = instantiate_with(&token(), false);
    assert!(!f.i.is_null(), "{:?}", f.cap.messages);
    f
}

impl Fmu {
    fn init(&self) {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.i, false, 0.0, 0.0, false, 0.0),
                OK
            );
            assert_eq!(fmi3ExitInitializationMode(self.i), OK);
        }
    }
    fn step(&self, t: f64, h: f64) -> c_int {
        let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        let s = unsafe {
            fmi3DoStep(
                self.i, t, h, true, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        if s == OK {
            assert_eq!((ev, term, early), (false, false, false));
            assert!((last - (t + h)).abs() < 1e-12);
        }
        s
    }
    fn real(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        assert_eq!(unsafe { fmi3GetFloat64(self.i, &vr, 1, &mut x, 1) }, OK);
        x
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3FreeInstance(self.i) };
    }
}

#[test]
fn version() {
    // SAFETY: the function returns a static NUL-terminated string.
    let v = unsafe { std::ffi::CStr::from_ptr(fmi3GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
}

#[test]
fn normal_sequence_with_all_types() {
    let f = instantiate();
    assert_eq!(
        f.real(t::TAU),
        0.1,
        "FMI 3.0 allows reading start values after instantiation"
    );
    f.init();
    let u = 1.0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetFloat64(f.i, &t::U, 1, &u, 1) }, OK);
    let off = false;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetBoolean(f.i, &t::ENABLE, 1, &off, 1) }, OK);
    assert_eq!(f.step(0.0, 0.03), OK);
    assert_eq!(f.real(t::Y), 0.0, "disabled: y holds");
    let on = true;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetBoolean(f.i, &t::ENABLE, 1, &on, 1) }, OK);
    assert_eq!(f.step(0.03, 0.01), OK);
    let mut cycles = 0i32;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3GetInt32(f.i, &t::CYCLES, 1, &mut cycles, 1) },
        OK
    );
    assert_eq!(cycles, 4);
    let mut sat = 9u8;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3GetBoolean(f.i, &t::SATURATED, 1, (&mut sat as *mut u8).cast(), 1) },
        OK
    );
    assert_eq!(sat, 0);
    let mut time = 0.0;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3GetFloat64(f.i, &0, 1, &mut time, 1) },
        OK,
        "vr 0 is time"
    );
    assert!((time - 0.04).abs() < 1e-15);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3Terminate(f.i) }, OK);
    assert_eq!(f.cap.errors(), 0, "{:?}", f.cap.messages);
}

#[test]
fn wrong_token_event_mode_and_other_interfaces_are_refused() {
    let f = instantiate_with("{bad}", false);
    assert!(f.i.is_null());
    assert!(f
        .cap
        .contains("instantiationToken \"{bad}\" does not match"));
    let f = instantiate_with(&token(), true);
    assert!(f.i.is_null());
    assert!(f.cap.contains("hasEventMode = false"));
    let mut cap = Captured::default();
    let env = &mut cap as *mut Captured as *mut c_void;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let me = unsafe {
        fmi3InstantiateModelExchange(
            cstr("me").as_ptr(),
            cstr(&token()).as_ptr(),
            null(),
            false,
            false,
            env,
            Some(fmi3_logger),
        )
    };
    assert!(me.is_null());
    assert!(cap.contains("does not provide Model Exchange"));
}

#[test]
fn count_mismatch_absent_types_and_unsupported_calls() {
    let f = instantiate();
    f.init();
    let mut out = [0.0; 2];
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3GetFloat64(f.i, &t::Y, 1, out.as_mut_ptr(), 2) },
        ERROR
    );
    assert!(f
        .cap
        .contains("nValues = 2 does not match nValueReferences = 1"));
    let mut x32 = 0f32;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3GetFloat32(f.i, &t::Y, 1, &mut x32, 1) }, ERROR);
    assert!(f.cap.contains("is of type Real, not Float32"));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3GetInt64(f.i, null(), 0, null_mut(), 0) }, OK);
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3SetString(f.i, &12345, 1, null(), 1) },
        ERROR,
        "null values with n = 1"
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3EnterEventMode(f.i) }, ERROR);
    assert!(f.cap.contains("hasEventMode is false"));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3EnterStepMode(f.i) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3EnterConfigurationMode(f.i) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetTime(f.i, 1.0) }, ERROR);
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3GetNumberOfContinuousStates(f.i, null_mut()) },
        ERROR
    );
    assert!(f.cap.contains("Model Exchange is not provided"));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3ActivateModelPartition(f.i, 0, 0.0) }, ERROR);
    assert_eq!(
        f.step(0.0, 0.01),
        OK,
        "unsupported calls leave the instance usable"
    );
}

#[test]
fn misuse_is_reported() {
    let f = instantiate();
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert!(f
        .cap
        .contains("fmi3DoStep is not allowed in state Instantiated"));
    f.init();
    let nan = f64::NAN;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetFloat64(f.i, &t::U, 1, &nan, 1) }, ERROR);
    assert!(f.cap.contains("must be a finite number"));
    let ts = 0.5;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetFloat64(f.i, &t::T_S, 1, &ts, 1) }, ERROR);
    assert!(f.cap.contains("cannot be set in state StepMode"));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetFloat64(f.i, &777, 1, &ts, 1) }, ERROR);
    assert!(f.cap.contains("value reference 777 does not exist"));
    let (mut a, mut b, mut c) = (false, false, false);
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3DoStep(f.i, 0.0, 0.01, false, &mut a, &mut b, &mut c, null_mut()) },
        ERROR
    );
    assert!(f.cap.contains("lastSuccessfulTime is a null pointer"));
}

#[test]
fn fmu_state_round_trip() {
    let f = instantiate();
    f.init();
    let u = 1.0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetFloat64(f.i, &t::U, 1, &u, 1) }, OK);
    assert_eq!(f.step(0.0, 0.02), OK);
    let y = f.real(t::Y);
    let mut s = null_mut();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3GetFMUState(f.i, &mut s) }, OK);
    assert_eq!(f.step(0.02, 0.02), OK);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3SetFMUState(f.i, s) }, OK);
    assert_eq!(f.real(t::Y), y);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3FreeFMUState(f.i, &mut s) }, OK);
    let mut size = 0;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3SerializedFMUStateSize(f.i, s, &mut size) },
        ERROR
    );
}

#[test]
fn an_fmi2_pointer_is_not_an_fmi3_instance() {
    use common::fmi2_callbacks;
    let mut cap = Captured::default();
    let cb = fmi2_callbacks(&mut cap);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let c = unsafe {
        __fmi2_exports::fmi2Instantiate(
            cstr("two").as_ptr(),
            1,
            cstr(&token()).as_ptr(),
            null(),
            &cb,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi3ExitInitializationMode(c) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe { fmi3FreeInstance(c) }; // ignored: not an FMI 3.0 instance
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { __fmi2_exports::fmi2EnterInitializationMode(c) },
        0,
        "still alive"
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe { __fmi2_exports::fmi2FreeInstance(c) };
}

#[test]
fn a_null_log_callback_is_allowed() {
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let i = unsafe { instantiate_cs3("quiet", &token(), false, false, null_mut(), None) };
    assert!(!i.is_null());
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(
            fmi3DoStep(i, 0.0, 0.01, false, &mut false, &mut false, &mut false, &mut 0.0),
            ERROR,
            "errors without a logger"
        );
        fmi3FreeInstance(i);
    }
}
