//! A controller doStep through the C API allocates nothing, also with the
//! avoidance active (candidate forward kinematics every cycle).

use std::ffi::CString;
use std::ptr::{null, null_mut};

// The FMU's exported functions, in this program.
fmu_export::export_fmi!(admittance_controller::AdmittanceControllerFmu);
use __fmi2_exports::*;
use admittance_controller::table as t;
use admittance_controller::AdmittanceControllerFmu;
use controller::robot::{Pose, Robot};
use fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions;
use fmu_export::Model;

#[global_allocator]
static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;

#[test]
fn do_step_with_avoidance_active_allocates_nothing() {
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    let guid = CString::new(AdmittanceControllerFmu::description().guid()).unwrap();
    let name = CString::new("alloc").unwrap();
    let robot = Robot::paper();
    let deg = std::f64::consts::PI / 180.0;
    let poses: Vec<[f64; 8]> = (0..500)
        .map(|i| {
            let psi = (-20.0 + 3.0 * (i as f64 * 0.02).sin()) * deg;
            let ik = robot.ik(&Pose::new(0.0, 0.75, 0.0, psi)).unwrap();
            [0.0, 0.75, 0.0, psi, ik.q[0], ik.q[1], ik.q[2], ik.q[3]]
        })
        .collect();
    let vrs = [
        t::X_C,
        t::Z_C,
        t::THETA_C,
        t::PSI_C,
        t::Q1_C,
        t::Q2_C,
        t::Q3_C,
        t::Q4_C,
    ];
    let mut u = [0.0; 4];
    let mut d_iota = [0; 4];
    let mut active = 0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), &cb, 0, 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2SetReal(c, &t::MZ_C, 1, &20.0), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        let ((), allocations) = alloc_count::count(|| {
            for (i, p) in poses.iter().enumerate() {
                assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 8, p.as_ptr()), 0);
                assert_eq!(fmi2DoStep(c, i as f64 * 0.01, 0.01, 1), 0);
                assert_eq!(fmi2GetReal(c, t::U_VRS.as_ptr(), 4, u.as_mut_ptr()), 0);
                assert_eq!(
                    fmi2GetInteger(c, t::D_IOTA_VRS.as_ptr(), 4, d_iota.as_mut_ptr()),
                    0
                );
                active += usize::from(d_iota != [0; 4]);
            }
        });
        fmi2FreeInstance(c);
        assert_eq!(allocations, 0, "heap allocations in 500 control cycles");
    }
    assert!(active > 100, "the avoidance was active in {active} cycles");
}
