//! doStep, and the set/get calls around it, allocate nothing: a counting
//! global allocator brackets many steps of the exported C functions.

mod common;

use std::ptr::null;

use common::{cstr, fmi2_callbacks, fmi3_logger, instantiate_cs3, Captured};
use fmu_export::sampled_lag::table as t;
use fmu_export::sampled_lag::SampledLag;
use fmu_export::Model;

#[global_allocator]
static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;

fmu_export::export_fmi!(SampledLag);

// One test function, so no other test thread allocates while counting.
#[test]
fn stepping_allocates_nothing_in_either_standard() {
    use __fmi2_exports::*;
    use __fmi3_exports::*;
    let guid = cstr(&SampledLag::description().guid());
    let mut cap = Captured::default();
    cap.messages.reserve(16);
    let cb = fmi2_callbacks(&mut cap);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let c = unsafe { fmi2Instantiate(cstr("a").as_ptr(), 1, guid.as_ptr(), null(), &cb, 0, 0) };
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
    }
    let in_vrs = [t::U, t::TAU];
    let out_vrs = [t::Y];
    let mut y = [0.0];
    let mut n = [0];
    let ((), fmi2_allocs) = alloc_count::count(|| {
        for i in 0..10_000 {
            let u = [(i as f64 * 0.01).sin(), 0.1];
            // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
            unsafe {
                assert_eq!(fmi2SetReal(c, in_vrs.as_ptr(), 2, u.as_ptr()), 0);
                assert_eq!(fmi2SetBoolean(c, &t::ENABLE, 1, &1), 0);
                assert_eq!(fmi2DoStep(c, i as f64 * 0.01, 0.01, 1), 0);
                assert_eq!(fmi2GetReal(c, out_vrs.as_ptr(), 1, y.as_mut_ptr()), 0);
                assert_eq!(fmi2GetInteger(c, &t::CYCLES, 1, n.as_mut_ptr()), 0);
            }
        }
    });
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe { fmi2FreeInstance(c) };

    let env = &mut cap as *mut Captured as *mut std::ffi::c_void;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let i3 = unsafe {
        instantiate_cs3(
            "b",
            guid.to_str().unwrap(),
            false,
            false,
            env,
            Some(fmi3_logger),
        )
    };
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(i3, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!(fmi3ExitInitializationMode(i3), 0);
    }
    let ((), fmi3_allocs) = alloc_count::count(|| {
        for i in 0..10_000 {
            let u = [(i as f64 * 0.01).cos(), 0.2];
            let (mut a, mut b, mut e, mut last) = (false, false, false, 0.0);
            // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
            unsafe {
                assert_eq!(fmi3SetFloat64(i3, in_vrs.as_ptr(), 2, u.as_ptr(), 2), 0);
                assert_eq!(
                    fmi3DoStep(
                        i3,
                        i as f64 * 0.01,
                        0.01,
                        true,
                        &mut a,
                        &mut b,
                        &mut e,
                        &mut last
                    ),
                    0
                );
                assert_eq!(
                    fmi3GetFloat64(i3, out_vrs.as_ptr(), 1, y.as_mut_ptr(), 1),
                    0
                );
            }
        }
    });
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe { fmi3FreeInstance(i3) };
    assert_eq!(
        (fmi2_allocs, fmi3_allocs),
        (0, 0),
        "heap allocations during 10 000 steps"
    );
    assert!(cap.messages.is_empty(), "{:?}", cap.messages);
}
