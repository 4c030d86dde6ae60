//! The call-sequence table (`fmu_export::call_sequence`) against the
//! standards' state diagrams, written here as data from the standards'
//! text, and against the exported functions' behaviour in every state.
//!
//! FMI 2.0.4, section 4.2.4, table of allowed calls for Co-Simulation; the
//! layer's states map to its columns `instantiated`, `Initialization Mode`,
//! `stepComplete`, `terminated`, `error` (steps are synchronous, so
//! `stepInProgress`, `stepFailed` and `stepCanceled` never occur).
//! FMI 3.0.2, section 2.3 (common states) and 4.2 (Co-Simulation): the
//! "Allowed Function Calls" of Instantiated, Initialization Mode, Step
//! Mode and Terminated, the super states "FMU State Settable" and
//! "Initialized", and for Error the text of `fmi3Error` (section 2.2.3).

mod common;

use std::collections::BTreeSet;
use std::ffi::c_void;
use std::ptr::{null, null_mut};

use common::{cstr, fmi2_callbacks, fmi3_logger, instantiate_cs3, Captured};
use fmu_export::call_sequence::{allowed, Call, FMI2, FMI3};
use fmu_export::model_description::FmuDescription;
use fmu_export::sampled_lag::table as t;
use fmu_export::sampled_lag::SampledLag;
use fmu_export::{Model, State, StateError, StateFields, Values};

use State::{
    Error as Err_, InitializationMode as Init, Instantiated as Inst, StepMode as Step,
    Terminated as Term,
};

/// The states each implemented FMI 2.0 function is allowed in, read off
/// the standard's table (columns instantiated, Initialization Mode,
/// stepComplete, terminated, error; conditions 1-8 of the table count as
/// allowed: they restrict variables, not states).
const FMI2_STANDARD: &[(&str, &[State])] = &[
    ("fmi2GetTypesPlatform", &[Inst, Init, Step, Term, Err_]),
    ("fmi2GetVersion", &[Inst, Init, Step, Term, Err_]),
    ("fmi2SetDebugLogging", &[Inst, Init, Step, Term, Err_]),
    ("fmi2FreeInstance", &[Inst, Init, Step, Term, Err_]),
    ("fmi2SetupExperiment", &[Inst]),
    ("fmi2EnterInitializationMode", &[Inst]),
    ("fmi2ExitInitializationMode", &[Init]),
    ("fmi2Terminate", &[Step]),
    ("fmi2Reset", &[Inst, Init, Step, Term, Err_]),
    ("fmi2GetReal", &[Init, Step, Term, Err_]),
    ("fmi2GetInteger", &[Init, Step, Term, Err_]),
    ("fmi2GetBoolean", &[Init, Step, Term, Err_]),
    ("fmi2GetString", &[Init, Step, Term, Err_]),
    ("fmi2SetReal", &[Inst, Init, Step]),
    ("fmi2SetInteger", &[Inst, Init, Step]),
    ("fmi2SetBoolean", &[Inst, Init, Step]),
    ("fmi2SetString", &[Inst, Init, Step]),
    ("fmi2GetFMUstate", &[Inst, Init, Step, Term, Err_]),
    ("fmi2SetFMUstate", &[Inst, Init, Step, Term, Err_]),
    ("fmi2FreeFMUstate", &[Inst, Init, Step, Term, Err_]),
    (
        "fmi2SerializedFMUstateSize",
        &[Inst, Init, Step, Term, Err_],
    ),
    ("fmi2SerializeFMUstate", &[Inst, Init, Step, Term, Err_]),
    ("fmi2DeSerializeFMUstate", &[Inst, Init, Step, Term, Err_]),
    ("fmi2DoStep", &[Step]),
    ("fmi2GetStatus", &[Step, Term]),
    ("fmi2GetRealStatus", &[Step, Term]),
    ("fmi2GetIntegerStatus", &[Step, Term]),
    ("fmi2GetBooleanStatus", &[Step, Term]),
    ("fmi2GetStringStatus", &[Step, Term]),
];

/// The same for FMI 3.0 Co-Simulation. "FMU State Settable" (every state
/// after instantiation) allows SetDebugLogging, Reset, FreeInstance and the
/// FMU state functions; after `fmi3Error` the standard names SetFMUState
/// and Reset (and the instance must still be freed).
const FMI3_STANDARD: &[(&str, &[State])] = &[
    ("fmi3GetVersion", &[Inst, Init, Step, Term, Err_]),
    ("fmi3SetDebugLogging", &[Inst, Init, Step, Term]),
    ("fmi3FreeInstance", &[Inst, Init, Step, Term, Err_]),
    ("fmi3EnterInitializationMode", &[Inst]),
    ("fmi3ExitInitializationMode", &[Init]),
    ("fmi3Terminate", &[Step]),
    ("fmi3Reset", &[Inst, Init, Step, Term, Err_]),
    ("fmi3GetFloat64", &[Init, Step, Term]),
    ("fmi3SetFloat64", &[Inst, Init, Step]),
    ("fmi3GetFMUState", &[Inst, Init, Step, Term]),
    ("fmi3SetFMUState", &[Inst, Init, Step, Term, Err_]),
    ("fmi3FreeFMUState", &[Inst, Init, Step, Term]),
    ("fmi3SerializedFMUStateSize", &[Inst, Init, Step, Term]),
    ("fmi3SerializeFMUState", &[Inst, Init, Step, Term]),
    ("fmi3DeserializeFMUState", &[Inst, Init, Step, Term]),
    ("fmi3DoStep", &[Step]),
];

/// Where the layer accepts a call the state diagram does not list, and
/// why. The test fails if the table and the diagram differ anywhere else.
const FMI3_EXTENSIONS: &[(&str, State, &str)] = &[
    (
        "fmi3GetFloat64",
        Inst,
        "start values before initialization (FMI 2.0's get does not allow it)",
    ),
    (
        "fmi3GetFloat64",
        Err_,
        "values for diagnosis, as FMI 2.0's table allows in error",
    ),
    (
        "fmi3SetDebugLogging",
        Err_,
        "turning on the trace to diagnose, as FMI 2.0 allows in error",
    ),
    ("fmi3GetFMUState", Err_, "as FMI 2.0 allows in error"),
    (
        "fmi3SerializedFMUStateSize",
        Err_,
        "as FMI 2.0 allows in error (the state, not the instance, is read)",
    ),
    (
        "fmi3SerializeFMUState",
        Err_,
        "as FMI 2.0 allows in error (the state, not the instance, is read)",
    ),
    (
        "fmi3DeserializeFMUState",
        Err_,
        "as FMI 2.0 allows in error (a new state; SetFMUState recovers with it)",
    ),
    (
        "fmi3FreeFMUState",
        Err_,
        "the importer must be able to free the states it holds",
    ),
];

fn rule(table: &[(&str, Call)], name: &str) -> Call {
    table
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("{name} is not in the table"))
        .1
}

#[test]
fn the_tables_name_every_exported_function_once() {
    fn names(t: &[(&'static str, Call)]) -> BTreeSet<&'static str> {
        t.iter().map(|(n, _)| *n).collect()
    }
    let fmi2: BTreeSet<&str> = [fmi_abi_names::FMI2_COMMON, fmi_abi_names::FMI2_CS]
        .into_iter()
        .flatten()
        .copied()
        .collect();
    assert_eq!(names(&FMI2), fmi2);
    let fmi3: BTreeSet<&str> = fmi_abi_names::FMI3.into_iter().flatten().copied().collect();
    assert_eq!(names(&FMI3), fmi3);
}

mod fmi_abi_names {
    use fmu_export::fmi_abi::{fmi2, fmi3};
    pub const FMI2_COMMON: &[&str] = fmi2::COMMON;
    pub const FMI2_CS: &[&str] = fmi2::CO_SIMULATION;
    pub const FMI3: [&[&str]; 4] = [
        fmi3::COMMON,
        fmi3::MODEL_EXCHANGE,
        fmi3::CO_SIMULATION,
        fmi3::SCHEDULED_EXECUTION,
    ];
}

fn walk(
    table: &[(&'static str, Call)],
    standard: &[(&'static str, &[State])],
    extensions: &[(&'static str, State, &str)],
) {
    let mut differences = Vec::new();
    for (name, states) in standard {
        let call = rule(table, name);
        for s in State::ALL {
            let layer = allowed(call).contains(s);
            let diagram = states.contains(&s);
            if layer != diagram {
                differences.push((*name, s, layer));
            }
        }
    }
    let mut expected: Vec<_> = extensions.iter().map(|(n, s, _)| (*n, *s, true)).collect();
    let key = |d: &(&'static str, State, bool)| (d.0, d.1 as u8);
    differences.sort_by_key(key);
    expected.sort_by_key(key);
    assert_eq!(
        differences, expected,
        "(function, state, the layer allows it)"
    );
    // Every function the diagram lists as implemented is in `standard`;
    // every other one (besides Instantiate) is refused in every state.
    for (name, call) in table {
        if !standard.iter().any(|(n, _)| n == name) {
            let derived = [
                Call::Unsupported,
                Call::Instantiate,
                Call::GetFmi2,
                Call::GetFmi3,
                Call::Set,
            ];
            assert!(
                derived.contains(call),
                "{name}: {call:?} has no row in the diagram data"
            );
        }
    }
}

#[test]
fn fmi2_table_is_the_standards_co_simulation_table() {
    walk(&FMI2, FMI2_STANDARD, &[]);
}

#[test]
fn fmi3_table_is_the_standards_co_simulation_state_machine() {
    walk(&FMI3, FMI3_STANDARD, FMI3_EXTENSIONS);
    // Every typed get/set of FMI 3.0 follows the Float64 rule.
    let types = [
        "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64",
        "UInt64", "Boolean", "String", "Binary", "Clock",
    ];
    for ty in types {
        let get = rule(&FMI3, &format!("fmi3Get{ty}"));
        assert_eq!(get, rule(&FMI3, "fmi3GetFloat64"), "fmi3Get{ty}");
        let set = rule(&FMI3, &format!("fmi3Set{ty}"));
        assert_eq!(set, rule(&FMI3, "fmi3SetFloat64"), "fmi3Set{ty}");
    }
}

/// SampledLag, failing (a panic caught at the boundary) when `u > 0.5`:
/// the way into the error state.
struct Failing(SampledLag);

impl Model for Failing {
    type Error = <SampledLag as Model>::Error;
    fn description() -> FmuDescription {
        SampledLag::description()
    }
    fn initialize(v: &mut Values, start: f64) -> Result<Self, Self::Error> {
        SampledLag::initialize(v, start).map(Failing)
    }
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), Self::Error> {
        if v.real(t::U) > 0.5 {
            panic!("u above 0.5 (the test's way into the error state)");
        }
        self.0.do_step(v, t, h)
    }
    fn snapshot(&self) -> Option<Self> {
        self.0.snapshot().map(Failing)
    }
    fn rebuild(v: &Values, start: f64) -> Option<Result<Self, Self::Error>> {
        SampledLag::rebuild(v, start).map(|r| r.map(Failing))
    }
    fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
        self.0.state_fields(f)
    }
}

fmu_export::export_fmi!(Failing);

const OK: i32 = 0;

/// FMI 2.0: bring a fresh instance into `state`, then make one call.
mod fmi2_walk {
    use super::*;
    use crate::__fmi2_exports::*;

    pub struct Fmu {
        pub c: *mut c_void,
        _cap: Box<Captured>,
        _cb: Box<fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions>,
    }

    impl Drop for Fmu {
        fn drop(&mut self) {
            // SAFETY: an instance of this library, freed once.
            unsafe { fmi2FreeInstance(self.c) };
        }
    }

    pub fn in_state(state: State) -> Fmu {
        let mut cap = Box::<Captured>::default();
        let cb = Box::new(fmi2_callbacks(&mut cap));
        let guid = cstr(&Failing::description().guid());
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c =
            unsafe { fmi2Instantiate(cstr("w").as_ptr(), 1, guid.as_ptr(), null(), &*cb, 0, 0) };
        assert!(!c.is_null());
        // SAFETY: a live instance; scalar arguments.
        unsafe {
            if state != Inst {
                assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
                assert_eq!(fmi2EnterInitializationMode(c), OK);
            }
            if matches!(state, Step | Term | Err_) {
                assert_eq!(fmi2ExitInitializationMode(c), OK);
            }
            if state == Term {
                assert_eq!(fmi2Terminate(c), OK);
            }
            if state == Err_ {
                assert_eq!(fmi2SetReal(c, &t::U, 1, &1.0), OK);
                assert_ne!(fmi2DoStep(c, 0.0, 0.01, 1), OK);
            }
        }
        Fmu {
            c,
            _cap: cap,
            _cb: cb,
        }
    }

    /// One representative call per rule, with arguments valid in its state.
    pub fn call(name: &str, f: &Fmu) -> i32 {
        let (mut x, mut kind_answer) = (0.0, 0.0);
        // SAFETY: a live instance, arrays of the given lengths.
        unsafe {
            match name {
                "fmi2SetupExperiment" => fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0),
                "fmi2EnterInitializationMode" => fmi2EnterInitializationMode(f.c),
                "fmi2ExitInitializationMode" => fmi2ExitInitializationMode(f.c),
                "fmi2DoStep" => fmi2DoStep(f.c, 0.0, 0.01, 1),
                "fmi2Terminate" => fmi2Terminate(f.c),
                "fmi2GetReal" => fmi2GetReal(f.c, &t::Y, 1, &mut x),
                "fmi2SetReal" => fmi2SetReal(f.c, &t::U, 1, &0.25),
                "fmi2GetRealStatus" => fmi2GetRealStatus(f.c, 2, &mut kind_answer),
                "fmi2Reset" => fmi2Reset(f.c),
                other => panic!("no representative call for {other}"),
            }
        }
    }
}

/// FMI 3.0: the same.
mod fmi3_walk {
    use super::*;
    use crate::__fmi3_exports::*;

    pub struct Fmu {
        pub i: *mut c_void,
        _cap: Box<Captured>,
    }

    impl Drop for Fmu {
        fn drop(&mut self) {
            // SAFETY: an instance of this library, freed once.
            unsafe { fmi3FreeInstance(self.i) };
        }
    }

    fn step(i: *mut c_void) -> i32 {
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        // SAFETY: a live instance and valid out pointers.
        unsafe { fmi3DoStep(i, 0.0, 0.01, true, &mut a, &mut b, &mut c, &mut last) }
    }

    pub fn in_state(state: State) -> Fmu {
        let mut cap = Box::<Captured>::default();
        let env = &mut *cap as *mut Captured as *mut c_void;
        // SAFETY: the environment outlives the instance.
        let i = unsafe {
            instantiate_cs3(
                "w",
                &Failing::description().guid(),
                false,
                false,
                env,
                Some(fmi3_logger),
            )
        };
        assert!(!i.is_null());
        // SAFETY: a live instance; scalar arguments.
        unsafe {
            if state != Inst {
                assert_eq!(
                    fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0),
                    OK
                );
            }
            if matches!(state, Step | Term | Err_) {
                assert_eq!(fmi3ExitInitializationMode(i), OK);
            }
            if state == Term {
                assert_eq!(fmi3Terminate(i), OK);
            }
            if state == Err_ {
                assert_eq!(fmi3SetFloat64(i, &t::U, 1, &1.0, 1), OK);
                assert_ne!(step(i), OK);
            }
        }
        Fmu { i, _cap: cap }
    }

    pub fn call(name: &str, f: &Fmu) -> i32 {
        let mut x = 0.0;
        let mut s = null_mut();
        // SAFETY: a live instance, arrays of the given lengths.
        unsafe {
            match name {
                "fmi3EnterInitializationMode" => {
                    fmi3EnterInitializationMode(f.i, false, 0.0, 0.0, false, 0.0)
                }
                "fmi3ExitInitializationMode" => fmi3ExitInitializationMode(f.i),
                "fmi3DoStep" => step(f.i),
                "fmi3Terminate" => fmi3Terminate(f.i),
                "fmi3GetFloat64" => fmi3GetFloat64(f.i, &t::Y, 1, &mut x, 1),
                "fmi3SetFloat64" => fmi3SetFloat64(f.i, &t::U, 1, &0.25, 1),
                "fmi3GetFMUState" => {
                    let st = fmi3GetFMUState(f.i, &mut s);
                    if st == OK {
                        assert_eq!(fmi3FreeFMUState(f.i, &mut s), OK);
                    }
                    st
                }
                "fmi3SerializeFMUState" => {
                    // Get a state, serialize it, deserialize the bytes: every step must succeed.
                    let st = fmi3GetFMUState(f.i, &mut s);
                    if st != OK {
                        return st;
                    }
                    let mut n = 0;
                    let mut st = fmi3SerializedFMUStateSize(f.i, s, &mut n);
                    let mut buf = vec![0u8; n];
                    if st == OK {
                        st = fmi3SerializeFMUState(f.i, s, buf.as_mut_ptr(), n);
                    }
                    let mut back = null_mut();
                    if st == OK {
                        st = fmi3DeserializeFMUState(f.i, buf.as_ptr(), n, &mut back);
                        assert_eq!(fmi3FreeFMUState(f.i, &mut back), OK);
                    }
                    assert_eq!(fmi3FreeFMUState(f.i, &mut s), OK);
                    st
                }
                "fmi3Reset" => fmi3Reset(f.i),
                other => panic!("no representative call for {other}"),
            }
        }
    }
}

#[test]
fn every_call_succeeds_exactly_in_the_states_the_table_allows() {
    let fmi2 = [
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2DoStep",
        "fmi2Terminate",
        "fmi2GetReal",
        "fmi2SetReal",
        "fmi2GetRealStatus",
        "fmi2Reset",
    ];
    let fmi3 = [
        "fmi3EnterInitializationMode",
        "fmi3ExitInitializationMode",
        "fmi3DoStep",
        "fmi3Terminate",
        "fmi3GetFloat64",
        "fmi3SetFloat64",
        "fmi3GetFMUState",
        "fmi3SerializeFMUState",
        "fmi3Reset",
    ];
    for state in State::ALL {
        for name in fmi2 {
            let f = fmi2_walk::in_state(state);
            let ok = fmi2_walk::call(name, &f) == OK;
            assert_eq!(
                ok,
                allowed(rule(&FMI2, name)).contains(state),
                "{name} in {state:?}"
            );
        }
        for name in fmi3 {
            let f = fmi3_walk::in_state(state);
            let ok = fmi3_walk::call(name, &f) == OK;
            assert_eq!(
                ok,
                allowed(rule(&FMI3, name)).contains(state),
                "{name} in {state:?}"
            );
        }
    }
}
