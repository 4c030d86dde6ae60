//! The FMI 2.0 C API of the SampledLag test model, called in-process through
//! the symbols `export_fmi!` generates: the normal sequence, every kind of
//! bad call, FMU state rollback and independent instances.

mod common;

use std::ffi::{c_char, c_int, c_void};
use std::ptr::{null, null_mut};

use common::{cstr, fmi2_callbacks, Captured};
use fmu_export::sampled_lag::table as t;
use fmu_export::sampled_lag::SampledLag;
use fmu_export::Model;

fmu_export::export_fmi!(SampledLag);
use __fmi2_exports::*;

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

struct Fmu {
    c: *mut c_void,
    cap: Box<Captured>,
    _cb: Box<fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions>,
}

fn guid() -> String {
    SampledLag::description().guid()
}

fn instantiate_with(guid: &str, fmu_type: c_int) -> Fmu {
    let mut cap = Box::<Captured>::default();
    let cb = Box::new(fmi2_callbacks(&mut cap));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let c = unsafe {
        fmi2Instantiate(
            cstr("lag").as_ptr(),
            fmu_type,
            cstr(guid).as_ptr(),
            null(),
            &*cb,
            0,
            0,
        )
    };
    Fmu { c, cap, _cb: cb }
}

fn instantiate() -> Fmu {
    let f = instantiate_with(&guid(), 1);
    assert!(!f.c.is_null());
    f
}

impl Fmu {
    fn init(&self) {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), OK);
        }
    }
    fn set_real(&self, vr: u32, x: f64) -> c_int {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }
    fn real(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        assert_eq!(unsafe { fmi2GetReal(self.c, &vr, 1, &mut x) }, OK);
        x
    }
    fn integer(&self, vr: u32) -> i32 {
        let mut x = -1;
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        assert_eq!(unsafe { fmi2GetInteger(self.c, &vr, 1, &mut x) }, OK);
        x
    }
    fn step(&self, t: f64, h: f64) -> c_int {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

#[test]
fn version_and_platform() {
    // SAFETY: the function returns a static NUL-terminated string.
    let v = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "2.0");
    // SAFETY: the function returns a static NUL-terminated string.
    let p = unsafe { std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()) };
    assert_eq!(p.to_str().unwrap(), "default");
}

#[test]
fn lag_follows_exact_discretisation_whatever_the_communication_step() {
    // One sample per t_s = 10 ms: steps of 1, 10 and 50 ms give the same y at common instants.
    let tau: f64 = 0.1;
    let ts: f64 = 0.01;
    for h in [0.001f64, 0.01, 0.05] {
        let f = instantiate();
        f.init();
        assert_eq!(f.set_real(t::U, 1.0), OK);
        let n = (0.2 / h).round() as usize;
        for i in 0..n {
            assert_eq!(f.step(i as f64 * h, h), OK, "h = {h}, step {i}");
        }
        // Samples at 0, 10, ..., 190 ms: 20 cycles.
        assert_eq!(f.integer(t::CYCLES), 20, "h = {h}");
        let expected = 1.0 - (-20.0 * ts / tau).exp();
        assert!(
            (f.real(t::Y) - expected).abs() < 1e-12,
            "h = {h}: {} vs {expected}",
            f.real(t::Y)
        );
        assert_eq!(f.cap.errors(), 0);
    }
}

#[test]
fn wrong_guid_is_refused_with_a_message() {
    let f = instantiate_with("{00000000-0000-0000-0000-000000000000}", 1);
    assert!(f.c.is_null());
    assert!(
        f.cap.contains("does not match this FMU's GUID"),
        "{:?}",
        f.cap.messages
    );
}

#[test]
fn model_exchange_is_refused() {
    let f = instantiate_with(&guid(), 0);
    assert!(f.c.is_null());
    assert!(f.cap.contains("Co-Simulation only"));
}

#[test]
fn out_of_order_calls_are_errors_and_leave_the_instance_usable() {
    let f = instantiate();
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert!(
        f.cap
            .contains("fmi2DoStep is not allowed in state Instantiated"),
        "{:?}",
        f.cap.messages
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2Terminate(f.c) }, ERROR);
    let mut x = 0.0;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2GetReal(f.c, &t::Y, 1, &mut x) },
        ERROR,
        "no get before initialization in FMI 2.0"
    );
    f.init();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, ERROR);
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
        ERROR
    );
    assert_eq!(f.step(0.0, 0.01), OK);
    assert_eq!(
        f.step(0.5, 0.01),
        ERROR,
        "communication point must be the FMU's time"
    );
    assert!(f.cap.contains("differs from the FMU's time"));
    assert_eq!(f.step(0.01, 0.0), ERROR);
    assert_eq!(f.step(0.01, f64::NAN), ERROR);
    assert_eq!(f.step(0.01, 0.01), OK);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2Terminate(f.c) }, OK);
    assert_eq!(f.step(0.02, 0.01), ERROR);
    assert_eq!(
        f.real(t::Y),
        f.real(t::Y),
        "outputs readable after terminate"
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2Reset(f.c) }, OK);
    f.init();
    assert_eq!(f.integer(t::CYCLES), 0);
}

#[test]
fn unknown_value_references_and_wrong_types_are_errors() {
    let f = instantiate();
    f.init();
    assert_eq!(f.set_real(9999, 1.0), ERROR);
    assert!(f.cap.contains("value reference 9999 does not exist"));
    let mut i = 0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetInteger(f.c, &t::Y, 1, &mut i) }, ERROR);
    assert!(f.cap.contains("is of type Real"));
    let mut s: *const c_char = null();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetString(f.c, &t::Y, 1, &mut s) }, ERROR);
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2GetString(f.c, null(), 0, null_mut()) },
        OK,
        "zero values is a valid no-op"
    );
    let mut x = 0.0;
    let vrs = [t::Y, 4242];
    let mut out = [0.0; 2];
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2GetReal(f.c, vrs.as_ptr(), 2, out.as_mut_ptr()) },
        ERROR
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetReal(f.c, &t::Y, 1, &mut x) }, OK);
}

#[test]
fn null_pointers_are_errors() {
    let f = instantiate();
    f.init();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetReal(f.c, null(), 1, &1.0) }, ERROR);
    assert!(f.cap.contains("argument vr is a null pointer"));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetReal(f.c, &t::Y, 1, null_mut()) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetReal(f.c, null(), 0, null()) }, OK);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2DoStep(null_mut(), 0.0, 0.01, 0) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, null_mut()) }, ERROR);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert!(unsafe {
        fmi2Instantiate(
            cstr("x").as_ptr(),
            1,
            cstr(&guid()).as_ptr(),
            null(),
            null(),
            0,
            0,
        )
    }
    .is_null());
}

#[test]
fn nan_and_out_of_range_inputs_are_rejected_and_change_nothing() {
    let f = instantiate();
    f.init();
    assert_eq!(f.set_real(t::U, 0.5), OK);
    assert_eq!(f.set_real(t::U, f64::NAN), ERROR);
    assert!(
        f.cap.contains("the value of u must be a finite number"),
        "{:?}",
        f.cap.messages
    );
    assert_eq!(f.set_real(t::U, f64::INFINITY), ERROR);
    assert_eq!(f.set_real(t::TAU, -1.0), ERROR);
    assert!(f.cap.contains("outside its range"));
    // A call with one bad value sets none of its values.
    let vrs = [t::U, t::TAU];
    let vals = [0.9, f64::NAN];
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, vals.as_ptr()) },
        ERROR
    );
    assert_eq!(f.real(t::U), 0.5);
    assert_eq!(
        f.step(0.0, 0.01),
        OK,
        "a rejected set leaves the instance usable"
    );
}

#[test]
fn parameters_follow_their_variability() {
    let f = instantiate();
    assert_eq!(
        f.set_real(t::T_S, 0.02),
        OK,
        "fixed parameter before initialization"
    );
    f.init();
    assert_eq!(f.set_real(t::T_S, 0.05), ERROR);
    assert!(f
        .cap
        .contains("t_s (causality Parameter, variability Fixed) cannot be set in state StepMode"));
    assert_eq!(f.set_real(t::Y, 1.0), ERROR, "outputs are never set");
    assert_eq!(
        f.set_real(t::TAU, 0.2),
        OK,
        "tunable parameter between steps"
    );
    assert_eq!(f.set_real(t::U, 1.0), OK);
    assert_eq!(f.step(0.0, 0.02), OK);
    assert_eq!(f.integer(t::CYCLES), 1, "t_s = 0.02 took effect");
    let expected = 1.0 - (-0.02f64 / 0.2).exp();
    assert!((f.real(t::Y) - expected).abs() < 1e-12);
}

#[test]
fn outputs_in_initialization_mode_are_the_initial_values() {
    let f = instantiate();
    assert_eq!(f.set_real(t::Y0, 0.25), OK);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
    }
    assert_eq!(f.real(t::Y), 0.25);
    assert_eq!(
        f.set_real(t::Y0, 0.5),
        OK,
        "fixed parameters may change in initialization mode"
    );
    assert_eq!(f.real(t::Y), 0.5, "initial outputs follow the change");
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, OK);
    assert_eq!(f.real(t::Y), 0.5);
}

#[test]
fn a_failing_model_puts_the_instance_in_the_error_state_until_reset() {
    let f = instantiate();
    f.init();
    assert_eq!(f.set_real(t::U, 200.0), OK);
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert!(
        f.cap
            .contains("the model failed: input u = 200 exceeds u_max = 100"),
        "{:?}",
        f.cap.messages
    );
    assert_eq!(f.set_real(t::U, 0.0), ERROR);
    assert!(f.cap.contains("error state"));
    assert_eq!(f.real(t::Y), 0.0, "values stay readable in the error state");
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2Reset(f.c) }, OK);
    f.init();
    assert_eq!(f.step(0.0, 0.01), OK);
}

#[test]
fn fmu_state_rolls_back_and_can_be_reused_and_freed() {
    let f = instantiate();
    f.init();
    assert_eq!(f.set_real(t::U, 1.0), OK);
    assert_eq!(f.step(0.0, 0.05), OK);
    let (y1, c1) = (f.real(t::Y), f.integer(t::CYCLES));
    let mut s: *mut c_void = null_mut();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, OK);
    assert!(!s.is_null());
    assert_eq!(f.step(0.05, 0.05), OK);
    assert_ne!(f.real(t::Y), y1);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, OK);
    assert_eq!((f.real(t::Y), f.integer(t::CYCLES)), (y1, c1));
    assert_eq!(f.step(0.05, 0.05), OK, "time was rolled back too");
    let s_before = s;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2GetFMUstate(f.c, &mut s) },
        OK,
        "an existing state is overwritten"
    );
    assert_eq!(s, s_before);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.c, &mut s) }, OK);
    assert!(s.is_null());
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetFMUstate(f.c, s_before) },
        ERROR,
        "a freed state is rejected"
    );
    let mut size = 0usize;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SerializedFMUstateSize(f.c, s_before, &mut size) },
        ERROR
    );
    assert!(f.cap.contains("not a state of this FMU"));
}

#[test]
fn unsupported_functions_say_why() {
    let f = instantiate();
    f.init();
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()) },
        ERROR
    );
    assert!(f.cap.contains("providesDirectionalDerivative is false"));
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null()) },
        ERROR
    );
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut()) },
        ERROR
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2CancelStep(f.c) }, ERROR);
    let mut st = 0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetStatus(f.c, 0, &mut st) }, DISCARD);
    assert_eq!(f.step(0.0, 0.01), OK);
    let mut time = 0.0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, 2, &mut time) }, OK);
    assert!((time - 0.01).abs() < 1e-15);
    let mut b = 7;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetBooleanStatus(f.c, 3, &mut b) }, OK);
    assert_eq!(b, 0);
}

#[test]
fn debug_logging_categories() {
    let f = instantiate();
    let cats = [cstr("logCalls")];
    let ptrs: Vec<*const c_char> = cats.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetDebugLogging(f.c, 1, 1, ptrs.as_ptr()) }, OK);
    f.init();
    assert!(
        f.cap.contains("fmi2ExitInitializationMode"),
        "calls are traced"
    );
    let bad = [cstr("noSuchCategory")];
    let bad_ptrs: Vec<*const c_char> = bad.iter().map(|c| c.as_ptr()).collect();
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetDebugLogging(f.c, 1, 1, bad_ptrs.as_ptr()) },
        ERROR
    );
    assert!(f.cap.contains("noSuchCategory"));
}

#[test]
fn instances_are_independent_and_freed_pointers_are_rejected() {
    let a = instantiate();
    let b = instantiate();
    a.init();
    b.init();
    assert_eq!(a.set_real(t::U, 1.0), OK);
    assert_eq!(b.set_real(t::U, -1.0), OK);
    for i in 0..10 {
        assert_eq!(a.step(i as f64 * 0.01, 0.01), OK);
    }
    assert_eq!(b.step(0.0, 0.01), OK);
    assert!(a.real(t::Y) > 0.0 && b.real(t::Y) < 0.0);
    assert_eq!(a.integer(t::CYCLES), 10);
    assert_eq!(b.integer(t::CYCLES), 1);
    let stale = b.c;
    drop(b);
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2DoStep(stale, 0.01, 0.01, 0) },
        ERROR,
        "freed instance"
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe { fmi2FreeInstance(stale) }; // double free is ignored
    assert_eq!(a.step(0.1, 0.01), OK);
}

#[test]
fn stop_time_is_enforced() {
    let f = instantiate();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 1, 0.02), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.step(0.0, 0.02), OK);
    assert_eq!(f.step(0.02, 0.01), ERROR);
    assert!(f.cap.contains("after the stop time"));
}

#[test]
fn instances_on_parallel_threads_give_the_single_threaded_result() {
    // libcosim steps its slaves on worker threads: each instance must be
    // self-contained (the shared pointer registry is only read per call).
    let run = |u: f64| -> (f64, i32) {
        let f = instantiate();
        f.init();
        assert_eq!(f.set_real(t::U, u), OK);
        for i in 0..2000 {
            assert_eq!(f.step(i as f64 * 0.005, 0.005), OK);
        }
        (f.real(t::Y), f.integer(t::CYCLES))
    };
    let inputs = [0.1, -0.4, 0.9, 0.0, 0.3, -0.7];
    let serial: Vec<_> = inputs.iter().map(|&u| run(u)).collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = inputs.iter().map(|&u| s.spawn(move || run(u))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(serial, parallel);
    assert!(serial.iter().all(|&(_, n)| n == 1000));
}

#[test]
fn an_absurd_step_is_refused_by_name_and_changes_nothing() {
    let f = instantiate();
    f.init();
    assert_eq!(f.step(0.0, 1e300), ERROR);
    assert!(
        f.cap.contains("communicationStepSize 1e300 s exceeds")
            && f.cap
                .contains(&format!("({} s)", fmu_export::MAX_COMMUNICATION_STEP)),
        "{:?}",
        f.cap.messages
    );
    assert_eq!(f.step(0.0, 0.01), OK, "misuse leaves the instance usable");
}

#[test]
fn a_non_finite_output_is_an_error_not_a_number() {
    let f = instantiate();
    assert_eq!(f.set_real(t::Y0, 1.7e308), OK);
    assert_eq!(f.set_real(t::U_MAX, f64::MAX), OK);
    f.init();
    // y = u + (y - u) a overflows: (1.7e308 + 1.7e308) is inf.
    assert_eq!(f.set_real(t::U, -1.7e308), OK);
    assert_eq!(f.step(0.0, 0.01), ERROR);
    assert!(
        f.cap.contains("the model computed y = inf at t = 0.01 s"),
        "{:?}",
        f.cap.messages
    );
    assert_eq!(
        f.step(0.01, 0.01),
        ERROR,
        "the instance is in the error state"
    );
}
