//! The PatientLeg FMU through its exported FMI 2.0 functions, in-process.

use patient_leg::table as t;
// The FMU's exported functions, in this program.
fmu_export::export_fmi!(patient_leg::PatientLegFmu);
use __fmi2_exports::*;
use patient_leg::PatientLegFmu;
use plant::robot::Pose;
use plant::{LegParams, PatientLeg};

#[allow(dead_code)] // not every test uses every helper
mod fmi2 {
    pub use crate::__fmi2_exports::*;
    include!("../../export/tests/common/fmi2_instance.rs");
}
use fmi2::Fmu;

fn instantiate() -> Fmu {
    let f = Fmu::instantiate::<PatientLegFmu>("leg");
    f.enter_init();
    f
}

#[test]
fn the_wrench_is_the_librarys_at_the_step_end() {
    let f = instantiate();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.0) }, 0);
    let leg = PatientLeg::new(LegParams::patient()).unwrap();
    let x = Pose::new(0.002, 0.748, 0.01, -0.12);
    let xd = Pose::new(0.0, 0.001, 0.0, -0.05);
    for i in 0..4 {
        assert_eq!(f.set(t::X_VRS[i], x[i]), 0);
        assert_eq!(f.set(t::XD_VRS[i], xd[i]), 0);
    }
    for k in 0..1200 {
        let time = k as f64 * 0.01;
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        assert_eq!(unsafe { fmi2DoStep(f.0, time, 0.01, 1) }, 0);
        let expect = leg.wrench(time + 0.01, &x, &xd);
        for i in 0..4 {
            assert_eq!(
                f.real(t::F_EXT_VRS[i]),
                expect[i],
                "t = {time}, component {i}"
            );
        }
    }
    assert!(
        f.real(t::MZ_VOLUNTARY) < -8.0,
        "inside the first push at 12 s"
    );
}

#[test]
fn effort_scale_scales_the_pushes_and_a_bad_count_fails() {
    let f = instantiate();
    let vr = t::EFFORT_SCALE;
    assert_eq!(f.set(vr, 0.5), 0);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.0) }, 0);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2DoStep(f.0, 0.0, 12.0, 1) }, 0);
    assert_eq!(f.real(t::MZ_VOLUNTARY), 0.5 * plant::leg::PATIENT_PUSH_MZ);

    let f = instantiate();
    let n = 9;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetInteger(f.0, &t::PUSH_COUNT, 1, &n) }, 0);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_ne!(unsafe { fmi2ExitInitializationMode(f.0) }, 0);
}
