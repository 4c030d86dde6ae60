//! A model that panics: the panic is caught at the C boundary, reported as
//! an error with a message, and the instance goes to the error state.

mod common;

use std::ffi::c_void;
use std::ptr::null;

use common::{cstr, fmi2_callbacks, Captured};
use fmu_export::model_description::FmuDescription;
use fmu_export::sampled_lag::table as t;
use fmu_export::{Model, Values};

#[derive(Debug, thiserror::Error)]
#[error("never")]
struct Never;

struct Panicky;

impl Model for Panicky {
    type Error = Never;
    fn description() -> FmuDescription {
        t::description()
    }
    fn initialize(_values: &mut Values, _start: f64) -> Result<Self, Never> {
        Ok(Panicky)
    }
    fn do_step(&mut self, values: &mut Values, _t: f64, _h: f64) -> Result<(), Never> {
        if values.real(t::U) > 0.5 {
            panic!("u above 0.5 is a bug in this test model");
        }
        Ok(())
    }
}

fmu_export::export_fmi!(Panicky);
use __fmi2_exports::*;

#[test]
fn panic_becomes_an_error_status_and_the_error_state() {
    let mut cap = Captured::default();
    let cb = fmi2_callbacks(&mut cap);
    let guid = t::description().guid();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let c: *mut c_void = unsafe {
        fmi2Instantiate(
            cstr("p").as_ptr(),
            1,
            cstr(&guid).as_ptr(),
            null(),
            &cb,
            0,
            0,
        )
    };
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, 0), 0);
        assert_eq!(fmi2SetReal(c, &t::U, 1, &1.0), 0);
        assert_eq!(fmi2DoStep(c, 0.01, 0.01, 0), 3);
        assert_eq!(fmi2DoStep(c, 0.01, 0.01, 0), 3, "error state");
        assert_eq!(fmi2Reset(c), 0);
        assert_eq!(
            fmi2EnterInitializationMode(c),
            0,
            "usable again after reset"
        );
        fmi2FreeInstance(c);
    }
    assert!(cap.contains("internal error (panic)"));
    assert!(cap.contains("u above 0.5 is a bug"));
    assert!(cap.contains("error state"));
}

#[test]
fn get_fmu_state_is_refused_when_the_model_cannot_copy_itself() {
    let mut cap = Captured::default();
    let cb = fmi2_callbacks(&mut cap);
    let guid = t::description().guid();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let c = unsafe {
        fmi2Instantiate(
            cstr("p").as_ptr(),
            1,
            cstr(&guid).as_ptr(),
            null(),
            &cb,
            0,
            0,
        )
    };
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        let mut s = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), 3);
        fmi2FreeInstance(c);
    }
    assert!(cap.contains("the model cannot copy its state"));
}
