//! FMU state serialization of the SampledLag test model through the
//! exported C functions of both standards: a state serialized mid-run and
//! deserialized into the same or a fresh instance continues bit for bit as
//! the uninterrupted run; every damaged or foreign buffer is refused by
//! name with an error status, the instance unchanged.

mod common;

use std::ffi::{c_int, c_void};
use std::ptr::{null, null_mut};

use common::{cstr, fmi2_callbacks, fmi3_logger, instantiate_cs3, Captured};
use fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions;
use fmu_export::sampled_lag::table as t;
use fmu_export::sampled_lag::SampledLag;
use fmu_export::{Model, FORMAT_VERSION, MAGIC};

fmu_export::export_fmi!(SampledLag);
use __fmi2_exports::*;
use __fmi3_exports::*;

const OK: c_int = 0;
const ERROR: c_int = 3;
const H: f64 = 0.003;

/// One instance of either standard, driven through the same few calls.
struct Lag {
    fmi3: bool,
    c: *mut c_void,
    cap: Box<Captured>,
    _cb: Box<fmi2CallbackFunctions>,
}

fn token() -> String {
    SampledLag::description().guid()
}

impl Lag {
    fn new(fmi3: bool) -> Lag {
        let mut cap = Box::<Captured>::default();
        let cb = Box::new(fmi2_callbacks(&mut cap));
        let env = &mut *cap as *mut Captured as *mut c_void;
        let (name, token) = (cstr("lag"), cstr(&token()));
        // SAFETY: in-process calls of this test binary's FMI functions with live locals.
        let c = unsafe {
            if fmi3 {
                instantiate_cs3(
                    "lag",
                    token.to_str().unwrap(),
                    false,
                    false,
                    env,
                    Some(fmi3_logger),
                )
            } else {
                fmi2Instantiate(name.as_ptr(), 1, token.as_ptr(), null(), &*cb, 0, 0)
            }
        };
        assert!(!c.is_null());
        Lag {
            fmi3,
            c,
            cap,
            _cb: cb,
        }
    }

    fn init(&self) {
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        unsafe {
            if self.fmi3 {
                assert_eq!(
                    fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0),
                    OK
                );
                assert_eq!(fmi3ExitInitializationMode(self.c), OK);
            } else {
                assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!(fmi2EnterInitializationMode(self.c), OK);
                assert_eq!(fmi2ExitInitializationMode(self.c), OK);
            }
        }
    }

    fn set_u(&self, u: f64) {
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        let s = unsafe {
            if self.fmi3 {
                fmi3SetFloat64(self.c, &t::U, 1, &u, 1)
            } else {
                fmi2SetReal(self.c, &t::U, 1, &u)
            }
        };
        assert_eq!(s, OK);
    }

    /// One step from the FMU's own time with input `u`; returns (time, y).
    fn step(&self, k: u32) -> (f64, f64) {
        self.set_u((f64::from(k) * 0.37).sin());
        let t0 = self.reals([0])[0];
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        let s = unsafe {
            if self.fmi3 {
                fmi3DoStep(self.c, t0, H, true, &mut a, &mut b, &mut c, &mut last)
            } else {
                fmi2DoStep(self.c, t0, H, 1)
            }
        };
        assert_eq!(s, OK, "{:?}", self.cap.messages);
        let [time, y] = self.reals([0, t::Y]);
        (time, y)
    }

    fn reals<const N: usize>(&self, vrs: [u32; N]) -> [f64; N] {
        let mut out = [f64::NAN; N];
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        let s = unsafe {
            if self.fmi3 {
                fmi3GetFloat64(self.c, vrs.as_ptr(), N, out.as_mut_ptr(), N)
            } else {
                fmi2GetReal(self.c, vrs.as_ptr(), N, out.as_mut_ptr())
            }
        };
        assert_eq!(s, OK);
        out
    }

    fn get_state(&self) -> *mut c_void {
        let mut s = null_mut();
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        let st = unsafe {
            if self.fmi3 {
                fmi3GetFMUState(self.c, &mut s)
            } else {
                fmi2GetFMUstate(self.c, &mut s)
            }
        };
        assert_eq!(st, OK);
        s
    }

    fn set_state(&self, s: *mut c_void) -> c_int {
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        unsafe {
            if self.fmi3 {
                fmi3SetFMUState(self.c, s)
            } else {
                fmi2SetFMUstate(self.c, s)
            }
        }
    }

    fn free_state(&self, mut s: *mut c_void) {
        // SAFETY: in-process calls of this test binary's FMI functions on a live instance.
        let st = unsafe {
            if self.fmi3 {
                fmi3FreeFMUState(self.c, &mut s)
            } else {
                fmi2FreeFMUstate(self.c, &mut s)
            }
        };
        assert_eq!(st, OK);
    }

    fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: in-process calls of this test binary's FMI functions; the buffer has `n` bytes.
        unsafe {
            if self.fmi3 {
                assert_eq!(fmi3SerializedFMUStateSize(self.c, s, &mut n), OK);
                let mut buf = vec![0u8; n];
                assert_eq!(fmi3SerializeFMUState(self.c, s, buf.as_mut_ptr(), n), OK);
                buf
            } else {
                assert_eq!(fmi2SerializedFMUstateSize(self.c, s, &mut n), OK);
                let mut buf = vec![0u8; n];
                assert_eq!(
                    fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr().cast(), n),
                    OK
                );
                buf
            }
        }
    }

    fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, String> {
        let mut s = null_mut();
        let before = self.cap.messages.len();
        // SAFETY: in-process calls of this test binary's FMI functions; `bytes` is a live slice.
        let st = unsafe {
            if self.fmi3 {
                fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s)
            } else {
                fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
            }
        };
        if st == OK {
            Ok(s)
        } else {
            assert_eq!(st, ERROR);
            assert!(s.is_null());
            Err(self.cap.messages[before..]
                .iter()
                .map(|m| m.2.clone())
                .collect::<Vec<_>>()
                .join("; "))
        }
    }
}

impl Drop for Lag {
    fn drop(&mut self) {
        // SAFETY: in-process calls of this test binary's FMI functions; freeing a live instance.
        unsafe {
            if self.fmi3 {
                fmi3FreeInstance(self.c)
            } else {
                fmi2FreeInstance(self.c)
            }
        }
    }
}

fn continues_bit_for_bit(fmi3: bool) {
    let reference = Lag::new(fmi3);
    reference.init();
    let run: Vec<(f64, f64)> = (0..200).map(|k| reference.step(k)).collect();

    let a = Lag::new(fmi3);
    a.init();
    for k in 0..77 {
        assert_eq!(a.step(k), run[k as usize]);
    }
    let s = a.get_state();
    let bytes = a.serialize(s);
    a.free_state(s);
    assert_eq!(&bytes[..8], &MAGIC);
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
        FORMAT_VERSION
    );
    for k in 77..130 {
        a.step(k);
    }
    // Into the same instance, which has moved on.
    let s = a.deserialize(&bytes).unwrap();
    assert_eq!(a.set_state(s), OK);
    for k in 77..200 {
        assert_eq!(a.step(k), run[k as usize], "same instance, step {k}");
    }
    a.free_state(s);
    // Into a fresh instance that was never initialized.
    let b = Lag::new(fmi3);
    let s = b.deserialize(&bytes).unwrap();
    assert_eq!(b.set_state(s), OK);
    b.free_state(s);
    for k in 77..200 {
        assert_eq!(b.step(k), run[k as usize], "fresh instance, step {k}");
    }
    // Serializing the restored state gives the same bytes again.
    let b2 = Lag::new(fmi3);
    let s = b2.deserialize(&bytes).unwrap();
    assert_eq!(b2.serialize(s), bytes);
    b2.free_state(s);
}

#[test]
fn fmi2_state_from_bytes_continues_bit_for_bit() {
    continues_bit_for_bit(false);
}

#[test]
fn fmi3_state_from_bytes_continues_bit_for_bit() {
    continues_bit_for_bit(true);
}

#[test]
fn a_state_serialized_by_one_standard_is_read_by_the_other() {
    let two = Lag::new(false);
    two.init();
    for k in 0..10 {
        two.step(k);
    }
    let s = two.get_state();
    let bytes = two.serialize(s);
    two.free_state(s);
    let three = Lag::new(true);
    let s = three.deserialize(&bytes).unwrap();
    assert_eq!(three.set_state(s), OK);
    three.free_state(s);
    assert_eq!(three.step(10), two.step(10));
}

#[test]
fn a_state_before_initialization_round_trips() {
    let a = Lag::new(true);
    let s = a.get_state();
    let bytes = a.serialize(s);
    a.free_state(s);
    let b = Lag::new(true);
    let s = b.deserialize(&bytes).unwrap();
    assert_eq!(b.set_state(s), OK);
    b.free_state(s);
    b.init();
    a.init();
    assert_eq!(b.step(0), a.step(0));
}

/// A copy of `bytes` with `edit` applied and the checksum made right
/// again, as a state written by another FMU or build would be.
fn forged(bytes: &[u8], edit: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    let mut b = bytes.to_vec();
    edit(&mut b);
    let mut h = crc32fast::Hasher::new();
    h.update(&b[..28]);
    h.update(&b[32..]);
    let crc = h.finalize();
    b[28..32].copy_from_slice(&crc.to_le_bytes());
    b
}

fn refusals(fmi3: bool) {
    let a = Lag::new(fmi3);
    a.init();
    for k in 0..20 {
        a.step(k);
    }
    let s = a.get_state();
    let bytes = a.serialize(s);
    a.free_state(s);
    let expected: Vec<(f64, f64)> = {
        let s = a.get_state();
        let out = (20..30).map(|k| a.step(k)).collect();
        assert_eq!(a.set_state(s), OK);
        a.free_state(s);
        out
    };
    let name_at = 36;
    let name_len = usize::from(u16::from_le_bytes([bytes[32], bytes[33]]));
    let token_at = name_at + name_len;
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", Vec::new(), "not a serialized FMU state"),
        ("truncated header", bytes[..20].to_vec(), "truncated"),
        (
            "truncated payload",
            bytes[..bytes.len() - 1].to_vec(),
            "truncated",
        ),
        ("trailing bytes", [&bytes[..], &[0]].concat(), "more than"),
        ("other magic", [b"NOTSTATE", &bytes[8..]].concat(), "magic"),
        (
            "bit flip",
            {
                let mut b = bytes.clone();
                *b.last_mut().unwrap() ^= 0x10;
                b
            },
            "corrupted",
        ),
        (
            "format version 2",
            {
                let mut b = bytes.clone();
                b[8..12].copy_from_slice(&2u32.to_le_bytes());
                b
            },
            "format version 2",
        ),
        (
            "another FMU",
            forged(&bytes, |b| b[name_at] = b'X'),
            "not by this FMU \"SampledLag\"",
        ),
        (
            "another version",
            forged(&bytes, |b| b[token_at + 1] ^= 1),
            "another version of SampledLag",
        ),
        ("another layout", forged(&bytes, |b| b[12] ^= 1), "layout"),
        (
            "bad state code",
            forged(&bytes, |b| b[token_at + token().len()] = 9),
            "instance.state",
        ),
    ];
    for (what, buf, needle) in cases {
        let e = a.deserialize(&buf).expect_err(what);
        assert!(e.contains(needle), "{what}: {e}");
        let function = if fmi3 {
            "fmi3DeserializeFMUState"
        } else {
            "fmi2DeSerializeFMUstate"
        };
        assert!(e.contains(function), "{what}: {e}");
    }
    // Nothing changed: the instance goes on as before the refusals.
    let after: Vec<(f64, f64)> = (20..30).map(|k| a.step(k)).collect();
    assert_eq!(after, expected);
}

#[test]
fn fmi2_refuses_damaged_and_foreign_states_by_name() {
    refusals(false);
}

#[test]
fn fmi3_refuses_damaged_and_foreign_states_by_name() {
    refusals(true);
}

#[test]
fn a_short_buffer_and_a_stale_state_are_errors() {
    let a = Lag::new(true);
    a.init();
    let s = a.get_state();
    let mut n = 0;
    let mut buf = [0u8; 16];
    // SAFETY: in-process calls of this test binary's FMI functions; the buffer has 16 bytes.
    unsafe {
        assert_eq!(fmi3SerializedFMUStateSize(a.c, s, &mut n), OK);
        assert_eq!(
            fmi3SerializeFMUState(a.c, s, buf.as_mut_ptr(), buf.len()),
            ERROR
        );
        assert!(a.cap.contains("needs"));
        assert_eq!(fmi3SerializedFMUStateSize(a.c, s, null_mut()), ERROR);
    }
    a.free_state(s);
    // SAFETY: a freed state pointer is only looked up in the registry.
    unsafe {
        assert_eq!(fmi3SerializedFMUStateSize(a.c, s, &mut n), ERROR);
    }
    assert!(a.cap.contains("not a state of this FMU"));
}

#[test]
fn a_live_state_passed_to_deserialize_is_overwritten() {
    let a = Lag::new(false);
    a.init();
    let early = a.get_state();
    for k in 0..30 {
        a.step(k);
    }
    let late = a.get_state();
    let bytes = a.serialize(late);
    let mut s = early;
    // SAFETY: in-process calls of this test binary's FMI functions; `bytes` is a live slice.
    let st = unsafe { fmi2DeSerializeFMUstate(a.c, bytes.as_ptr().cast(), bytes.len(), &mut s) };
    assert_eq!(st, OK);
    assert_eq!(s, early, "the state passed in is reused");
    assert_eq!(a.serialize(s), bytes);
    // A refused buffer leaves the handle alone.
    // SAFETY: as above.
    let st = unsafe { fmi2DeSerializeFMUstate(a.c, bytes.as_ptr().cast(), 10, &mut s) };
    assert_eq!(st, ERROR);
    assert_eq!(s, early);
    a.free_state(s);
    a.free_state(late);
}

#[test]
fn random_damage_is_always_refused_and_never_panics() {
    let a = Lag::new(true);
    a.init();
    for k in 0..40 {
        a.step(k);
    }
    let s = a.get_state();
    let bytes = a.serialize(s);
    let expected = a.step(40);
    assert_eq!(a.set_state(s), OK);
    a.free_state(s);
    let mut rng = common::Rng::new(14);
    for round in 0..3000 {
        let mut b = bytes.clone();
        match rng.below(3) {
            0 => b.truncate(rng.below(bytes.len() as u64) as usize),
            1 => {
                for _ in 0..=rng.below(4) {
                    let i = rng.below(b.len() as u64) as usize;
                    b[i] ^= 1 << rng.below(8);
                }
            }
            _ => b = (0..rng.below(400)).map(|_| rng.below(256) as u8).collect(),
        }
        let e = a.deserialize(&b).expect_err("a damaged state");
        assert!(!e.contains("panic"), "round {round}: {e}");
    }
    // Still the instance it was.
    assert_eq!(a.step(40), expected);
}
