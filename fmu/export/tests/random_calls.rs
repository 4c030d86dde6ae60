//! Random call sequences through both C APIs (seeded, reproducible): every
//! function, valid and invalid arguments, stale handles. Nothing may crash,
//! every status must be a valid one, and a well-formed sequence afterwards
//! must still work.

mod common;

use std::ffi::{c_int, c_void};
use std::ptr::{null, null_mut};

use common::{cstr, fmi2_callbacks, fmi3_logger, instantiate_cs3, Captured, Rng};
use fmu_export::sampled_lag::SampledLag;
use fmu_export::Model;

fmu_export::export_fmi!(SampledLag);
use __fmi2_exports::*;
use __fmi3_exports::*;

fn random_vr(r: &mut Rng) -> u32 {
    match r.below(10) {
        0 => u32::MAX,
        1 => 10_000,
        _ => r.below(12) as u32,
    }
}

fn random_real(r: &mut Rng) -> f64 {
    match r.below(8) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => -1e300,
        3 => 1e-300,
        _ => (r.next_f64() - 0.5) * 4.0,
    }
}

fn valid(status: c_int) -> bool {
    (0..=4).contains(&status)
}

#[test]
fn random_fmi2_sequences_never_crash() {
    let guid = cstr(&SampledLag::description().guid());
    let mut cap = Box::<Captured>::default();
    let cb = Box::new(fmi2_callbacks(&mut cap));
    let mut r = Rng::new(0x9e37_79b9_7f4a_7c15);
    let mut handles: Vec<*mut c_void> = Vec::new();
    let mut times = vec![0.0f64; 0];
    let mut states: Vec<*mut c_void> = Vec::new();
    for _ in 0..40_000 {
        if handles.is_empty() || r.below(50) == 0 {
            let g = if r.below(10) == 0 {
                cstr("{wrong}")
            } else {
                guid.clone()
            };
            // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
            let c = unsafe {
                fmi2Instantiate(
                    cstr("r").as_ptr(),
                    1,
                    g.as_ptr(),
                    null(),
                    &*cb,
                    0,
                    (r.below(2)) as c_int,
                )
            };
            if !c.is_null() {
                handles.push(c);
                times.push(0.0);
            }
            continue;
        }
        let k = r.below(handles.len() as u64) as usize;
        let c = handles[k];
        let vr = random_vr(&mut r);
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        let s = unsafe {
            match r.below(22) {
                0 => fmi2SetupExperiment(c, 0, 0.0, 0.0, r.below(2) as c_int, 10.0),
                1 => fmi2EnterInitializationMode(c),
                2 => fmi2ExitInitializationMode(c),
                3..=5 => {
                    let h = if r.below(5) == 0 {
                        random_real(&mut r)
                    } else {
                        0.001 + r.next_f64() * 0.05
                    };
                    let tt = if r.below(6) == 0 {
                        random_real(&mut r)
                    } else {
                        times[k]
                    };
                    let s = fmi2DoStep(c, tt, h, 0);
                    if s == 0 {
                        times[k] = tt + h;
                    }
                    s
                }
                6 => fmi2SetReal(c, &vr, 1, &random_real(&mut r)),
                7 => {
                    let mut x = 0.0;
                    fmi2GetReal(c, &vr, 1, &mut x)
                }
                8 => fmi2SetInteger(c, &vr, 1, &(r.next_u64() as c_int)),
                9 => {
                    let mut x = 0;
                    fmi2GetInteger(c, &vr, 1, &mut x)
                }
                10 => fmi2SetBoolean(c, &vr, 1, &(r.next_u64() as c_int)),
                11 => {
                    let mut x = 0;
                    fmi2GetBoolean(c, &vr, 1, &mut x)
                }
                12 => fmi2Terminate(c),
                13 => {
                    times[k] = 0.0;
                    fmi2Reset(c)
                }
                14 => {
                    let mut s = null_mut();
                    let st = fmi2GetFMUstate(c, &mut s);
                    if !s.is_null() {
                        states.push(s);
                    }
                    st
                }
                15 if !states.is_empty() => {
                    let s = states[r.below(states.len() as u64) as usize];
                    fmi2SetFMUstate(c, s)
                }
                16 if !states.is_empty() => {
                    let i = r.below(states.len() as u64) as usize;
                    let mut s = states.swap_remove(i);
                    fmi2FreeFMUstate(c, &mut s)
                }
                17 => fmi2SetReal(c, null(), r.below(3) as usize, null()),
                18 => {
                    let mut x = 0.0;
                    fmi2GetRealStatus(c, r.below(5) as c_int, &mut x)
                }
                19 => fmi2CancelStep(c),
                20 if r.below(10) == 0 => {
                    fmi2FreeInstance(c);
                    // keep the stale handle around for a while: calls on it must fail safely
                    if r.below(2) == 0 {
                        handles.swap_remove(k);
                        times.swap_remove(k);
                    }
                    0
                }
                _ => fmi2GetStatus(c, r.below(4) as c_int, &mut 0),
            }
        };
        assert!(valid(s), "status {s}");
        // Restore a known time when the FMU's own time is not tracked (after rollback).
        if s == 0 {
            let mut now = 0.0;
            // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
            if unsafe { fmi2GetReal(c, &0, 1, &mut now) } == 0 {
                times[k] = now;
            }
        }
    }
    for c in handles {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2FreeInstance(c) };
    }
    // A clean sequence still works after all that.
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    let c = unsafe { fmi2Instantiate(cstr("ok").as_ptr(), 1, guid.as_ptr(), null(), &*cb, 0, 0) };
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, 0), 0);
        fmi2FreeInstance(c);
    }
    assert!(
        cap.errors() > 1000,
        "the random calls produced logged errors: {}",
        cap.errors()
    );
}

#[test]
fn random_fmi3_sequences_never_crash() {
    let token = cstr(&SampledLag::description().guid());
    let mut cap = Box::<Captured>::default();
    let env = &mut *cap as *mut Captured as *mut c_void;
    let mut r = Rng::new(0x1234_5678_9abc_def1);
    let mut handles: Vec<*mut c_void> = Vec::new();
    for _ in 0..40_000 {
        if handles.is_empty() || r.below(60) == 0 {
            // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
            let i = unsafe {
                instantiate_cs3(
                    "r3",
                    token.to_str().unwrap(),
                    r.below(2) == 0,
                    r.below(8) == 0,
                    env,
                    Some(fmi3_logger),
                )
            };
            if !i.is_null() {
                handles.push(i);
            }
            continue;
        }
        let k = r.below(handles.len() as u64) as usize;
        let i = handles[k];
        let vr = random_vr(&mut r);
        let n = r.below(3) as usize;
        let nv = if r.below(4) == 0 {
            r.below(3) as usize
        } else {
            n
        };
        let vrs = [vr, random_vr(&mut r), random_vr(&mut r)];
        let mut buf = [0u64; 4];
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        let s = unsafe {
            match r.below(16) {
                0 => fmi3EnterInitializationMode(
                    i,
                    false,
                    0.0,
                    random_real(&mut r),
                    r.below(2) == 0,
                    5.0,
                ),
                1 => fmi3ExitInitializationMode(i),
                2..=4 => {
                    let mut now = 0.0;
                    let _ = fmi3GetFloat64(i, &0, 1, &mut now, 1);
                    let t0 = if r.below(5) == 0 {
                        random_real(&mut r)
                    } else {
                        now
                    };
                    let h = if r.below(5) == 0 {
                        random_real(&mut r)
                    } else {
                        0.004 + r.next_f64() * 0.03
                    };
                    let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
                    fmi3DoStep(i, t0, h, false, &mut a, &mut b, &mut c, &mut d)
                }
                5 => {
                    let x = [
                        random_real(&mut r),
                        random_real(&mut r),
                        random_real(&mut r),
                    ];
                    fmi3SetFloat64(i, vrs.as_ptr(), n, x.as_ptr(), nv)
                }
                6 => fmi3GetFloat64(i, vrs.as_ptr(), n, buf.as_mut_ptr() as *mut f64, nv),
                7 => fmi3GetInt32(i, vrs.as_ptr(), n, buf.as_mut_ptr() as *mut i32, nv),
                8 => {
                    let b = [r.next_u64() as u8, r.next_u64() as u8, r.next_u64() as u8];
                    // Any byte: the layer reads FMI 3.0 Booleans as bytes.
                    fmi3SetBoolean(i, vrs.as_ptr(), n, b.as_ptr().cast(), nv)
                }
                9 => fmi3GetUInt16(i, vrs.as_ptr(), n, buf.as_mut_ptr().cast(), nv),
                10 => fmi3Terminate(i),
                11 => fmi3Reset(i),
                12 => fmi3EnterEventMode(i),
                13 => fmi3UpdateDiscreteStates(
                    i,
                    null_mut(),
                    null_mut(),
                    null_mut(),
                    null_mut(),
                    null_mut(),
                    null_mut(),
                ),
                14 if r.below(10) == 0 => {
                    fmi3FreeInstance(i);
                    handles.swap_remove(k);
                    0
                }
                _ => fmi3GetBoolean(i, vrs.as_ptr(), n, buf.as_mut_ptr().cast(), nv),
            }
        };
        assert!(valid(s), "status {s}");
    }
    for i in handles {
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi3FreeInstance(i) };
    }
    assert!(cap.errors() > 1000);
}
