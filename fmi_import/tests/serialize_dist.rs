//! FMU state serialization of the project's FMUs, through their shared
//! libraries in dist/ (built by `cargo xtask dist`, which the test command
//! runs first; a missing FMU fails the test): for every FMU and both
//! standards, a state serialized mid-run and deserialized into the same or
//! a fresh instance continues bit for bit as the uninterrupted run, and a
//! foreign, truncated or corrupted buffer is refused with the FMU's message.

use std::path::PathBuf;
use std::sync::Arc;

use fmi_import::{Causality, Fmu, InstanceOptions, LogLevel, MemorySink, VarType};

const H: f64 = 1e-3;
const STEPS: u32 = 1500;
const SAVE_AT: u32 = 611;

fn dist(standard: &str, name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../dist")
        .join(standard)
        .join(format!("{name}.fmu"));
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask dist` before these tests",
        p.display()
    );
    p
}

fn options() -> InstanceOptions {
    InstanceOptions {
        log_sink: Arc::new(MemorySink::default()),
        log_level: LogLevel::Info,
        ..InstanceOptions::default()
    }
}

/// The inputs each FMU is driven with: (input name, amplitude around its
/// start value); every other input keeps its start value.
fn drive(name: &str) -> &'static [(&'static str, f64)] {
    match name {
        // Forces that move the platform through stick and slip.
        "KneeRobot" => &[
            ("tau1", 60.0),
            ("tau2", -45.0),
            ("tau3", 50.0),
            ("tau4", 8.0),
            ("Fx_ext", 4.0),
            ("Mz_ext", 1.5),
        ],
        "PatientLeg" => &[("x", 0.01), ("psi", 0.2), ("psi_dot", 0.5), ("z_dot", 0.05)],
        // A push on the sensor: the admittance moves, the avoidance may act.
        "AdmittanceController" => &[("Fx_c", 15.0), ("Mz_c", 4.0), ("Fz_c", -10.0)],
        other => panic!("no input pattern for {other}"),
    }
}

/// Tunable parameters changed between steps before the state is saved:
/// (before step, name, value). A restored model must be rebuilt with the
/// values in force, not the start values.
fn retune(name: &str) -> &'static [(u32, &'static str, f64)] {
    match name {
        "AdmittanceController" => &[
            (300, "m_x", 1.2),
            (300, "c_psi", 0.8),
            (450, "Kp1", 21000.0),
        ],
        _ => &[],
    }
}

/// One FMU opened from dist/ with its driven inputs and its outputs.
struct Case {
    fmu: Fmu,
    inputs: Vec<(u32, f64, f64)>,
    tunables: Vec<(u32, u32, f64)>,
    reals: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
}

impl Case {
    fn open(standard: &str, name: &str) -> Case {
        let fmu = Fmu::open(&dist(standard, name)).unwrap();
        let md = &fmu.model_description;
        assert!(md.co_simulation.as_ref().unwrap().can_serialize_fmu_state);
        let inputs = drive(name)
            .iter()
            .map(|(n, amp)| {
                let v = md
                    .variable(n)
                    .unwrap_or_else(|| panic!("{name}: no input {n}"));
                let start = v.start.as_deref().map_or(0.0, |s| s.parse().unwrap());
                (v.value_reference, start, *amp)
            })
            .collect();
        let tunables = retune(name)
            .iter()
            .map(|&(k, n, x)| (k, md.variable(n).unwrap().value_reference, x))
            .collect();
        let outputs = |t: VarType| {
            md.variables
                .iter()
                .filter(|v| v.causality == Causality::Output && v.var_type == t)
                .map(|v| v.value_reference)
                .collect::<Vec<_>>()
        };
        Case {
            reals: outputs(VarType::Float64),
            // FMI 2.0 Integer is read as Int32 too.
            integers: outputs(VarType::Int32),
            booleans: outputs(VarType::Boolean),
            inputs,
            tunables,
            fmu,
        }
    }

    fn start(&self) -> fmi_import::Instance {
        let mut i = self.fmu.instantiate("run", &options()).unwrap();
        i.enter_initialization_mode(None, 0.0, None).unwrap();
        i.exit_initialization_mode().unwrap();
        i
    }

    /// Step `k` (inputs set, one step of H) and every output after it, as bits.
    fn step(&self, i: &mut fmi_import::Instance, k: u32) -> Vec<u64> {
        let t = f64::from(k) * H;
        for &(_, vr, x) in self.tunables.iter().filter(|(at, _, _)| *at == k) {
            i.set_real(&[vr], &[x]).unwrap();
        }
        for (n, &(vr, start, amp)) in self.inputs.iter().enumerate() {
            let x = start + amp * (2.0 * t + n as f64).sin();
            i.set_real(&[vr], &[x]).unwrap();
        }
        i.do_step(t, H).unwrap();
        let mut r = vec![0.0; self.reals.len()];
        let mut n = vec![0; self.integers.len()];
        let mut b = vec![false; self.booleans.len()];
        i.get_real(&self.reals, &mut r).unwrap();
        i.get_integer(&self.integers, &mut n).unwrap();
        i.get_boolean(&self.booleans, &mut b).unwrap();
        r.iter()
            .map(|x| x.to_bits())
            .chain(n.iter().map(|&x| x as u64))
            .chain(b.iter().map(|&x| u64::from(x)))
            .collect()
    }
}

fn continues_bit_for_bit(standard: &str, name: &str) {
    let case = Case::open(standard, name);
    let mut reference = case.start();
    let run: Vec<Vec<u64>> = (0..STEPS).map(|k| case.step(&mut reference, k)).collect();
    // The drive moves the outputs, so equality below is not trivially true.
    assert_ne!(run[SAVE_AT as usize], run[STEPS as usize - 1], "{name}");

    let mut a = case.start();
    for k in 0..SAVE_AT {
        assert_eq!(case.step(&mut a, k), run[k as usize]);
    }
    let state = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&state).unwrap();
    a.free_fmu_state(state).unwrap();
    for k in SAVE_AT..SAVE_AT + 200 {
        case.step(&mut a, k);
    }
    let back = a.deserialize_fmu_state(&bytes).unwrap();
    a.set_fmu_state(&back).unwrap();
    a.free_fmu_state(back).unwrap();
    for k in SAVE_AT..STEPS {
        assert_eq!(
            case.step(&mut a, k),
            run[k as usize],
            "{standard} {name}: same instance, step {k}"
        );
    }

    // A fresh instance, never initialized, continues from the bytes.
    let mut b = case.fmu.instantiate("fresh", &options()).unwrap();
    let back = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&back).unwrap();
    for k in SAVE_AT..STEPS {
        assert_eq!(
            case.step(&mut b, k),
            run[k as usize],
            "{standard} {name}: fresh instance, step {k}"
        );
    }
    // The restored state serializes to the same bytes.
    assert_eq!(b.serialize_fmu_state(&back).unwrap(), bytes);
    b.free_fmu_state(back).unwrap();
}

#[test]
fn fmi2_knee_robot_continues_from_its_serialized_state() {
    continues_bit_for_bit("fmi2", "KneeRobot");
}

#[test]
fn fmi3_knee_robot_continues_from_its_serialized_state() {
    continues_bit_for_bit("fmi3", "KneeRobot");
}

#[test]
fn fmi2_patient_leg_continues_from_its_serialized_state() {
    continues_bit_for_bit("fmi2", "PatientLeg");
}

#[test]
fn fmi3_patient_leg_continues_from_its_serialized_state() {
    continues_bit_for_bit("fmi3", "PatientLeg");
}

#[test]
fn fmi2_admittance_controller_continues_from_its_serialized_state() {
    continues_bit_for_bit("fmi2", "AdmittanceController");
}

#[test]
fn fmi3_admittance_controller_continues_from_its_serialized_state() {
    continues_bit_for_bit("fmi3", "AdmittanceController");
}

/// The bytes of a state of `name` after a few steps.
fn some_state(standard: &str, name: &str) -> Vec<u8> {
    let case = Case::open(standard, name);
    let mut i = case.start();
    for k in 0..25 {
        case.step(&mut i, k);
    }
    let s = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state(&s).unwrap();
    i.free_fmu_state(s).unwrap();
    bytes
}

#[test]
fn foreign_truncated_and_corrupted_states_are_refused_by_name() {
    for standard in ["fmi2", "fmi3"] {
        let controller = some_state(standard, "AdmittanceController");
        let case = Case::open(standard, "KneeRobot");
        let mut robot = case.start();
        let own = {
            let s = robot.get_fmu_state().unwrap();
            let b = robot.serialize_fmu_state(&s).unwrap();
            robot.free_fmu_state(s).unwrap();
            b
        };
        let mut flipped = own.clone();
        let mid = flipped.len() / 2;
        flipped[mid] ^= 0x01;
        for (what, bytes, needle) in [
            (
                "another FMU's state",
                controller,
                "\"AdmittanceController\", not by this FMU \"KneeRobot\"",
            ),
            (
                "a truncated state",
                own[..own.len() - 8].to_vec(),
                "truncated",
            ),
            ("a corrupted state", flipped, "corrupted"),
            (
                "no state at all",
                b"hello".to_vec(),
                "not a serialized FMU state",
            ),
        ] {
            let e = robot
                .deserialize_fmu_state(&bytes)
                .expect_err(what)
                .to_string();
            assert!(e.contains(needle), "{standard} {what}: {e}");
        }
        // The instance goes on: nothing was changed by the refusals.
        for k in 0..10 {
            case.step(&mut robot, k);
        }
    }
}
