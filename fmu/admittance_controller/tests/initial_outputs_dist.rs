//! The packaged FMU from dist/ (`cargo xtask dist`, which the test command
//! runs first; a missing FMU fails the test) through `fmi_import`, the
//! importer of the co-simulation and the adapter: after
//! exitInitializationMode every output holds the cycle at the start time,
//! computed from the start inputs, so the first doStep (same inputs) gives
//! the same values. FMI 3.0 here as FMI 2.0 in `tests/fmu.rs` (in process),
//! and both standards' binaries agree bit for bit.

use std::path::PathBuf;

use admittance_controller::table as t;
use fmi_import::{Causality, Fmu, Instance, InstanceOptions, VarType};

fn dist(standard: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../dist")
        .join(standard)
        .join("AdmittanceController.fmu");
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask dist` before these tests",
        p.display()
    );
    p
}

/// Every output by name: Reals and Integers as f64, Booleans as 0/1.
type Outputs = Vec<(String, f64)>;

fn outputs(fmu: &Fmu, inst: &mut Instance) -> Outputs {
    fmu.model_description
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let vr = [v.value_reference];
            let x = if v.var_type.is_real() {
                let mut x = [f64::NAN];
                inst.get_real(&vr, &mut x).unwrap();
                x[0]
            } else if v.var_type.is_integer() {
                let mut x = [-1];
                inst.get_integer(&vr, &mut x).unwrap();
                f64::from(x[0])
            } else {
                assert_eq!(v.var_type, VarType::Boolean, "{}", v.name);
                let mut x = [false];
                inst.get_boolean(&vr, &mut x).unwrap();
                f64::from(u8::from(x[0]))
            };
            (v.name.clone(), x)
        })
        .collect()
}

/// Outputs after exitInitializationMode and after the first doStep, with
/// the start inputs moved off the neutral pose (rotated X_c, a moment, an
/// actuator 1 cm short) so every group of outputs has something to show.
fn first_cycle(standard: &str) -> (Outputs, Outputs, i32) {
    let fmu = Fmu::open(&dist(standard)).unwrap();
    let mut inst = fmu.instantiate("ctl", &InstanceOptions::default()).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    let deg = std::f64::consts::PI / 180.0;
    let q = controller::robot::Robot::paper()
        .ik(&controller::robot::Pose::NEUTRAL)
        .unwrap()
        .q;
    inst.set_real(
        &[t::PSI_C, t::MZ_C, t::Q2_C],
        &[-3.0 * deg, 4.0, q[1] - 0.01],
    )
    .unwrap();
    inst.exit_initialization_mode().unwrap();
    let at_init = outputs(&fmu, &mut inst);
    inst.do_step(0.0, 0.01).unwrap();
    let after = outputs(&fmu, &mut inst);
    let mut cycles = [0];
    inst.get_integer(&[t::CYCLES], &mut cycles).unwrap();
    (at_init, after, cycles[0])
}

#[test]
fn fmi3_outputs_after_initialization_are_the_first_cycle() {
    let (at_init, after, cycles) = first_cycle("fmi3");
    let table_outputs = t::variables()
        .iter()
        .filter(|v| v.causality == model_description::Causality::Output)
        .count();
    assert_eq!(at_init.len(), table_outputs, "every output of the table");
    let get = |name: &str| at_init.iter().find(|(n, _)| n == name).unwrap().1;
    // A controller state, not zeros: X_a = X_r, Omega of X_c, PD+G.
    assert_eq!(get("z_a"), 0.75);
    assert!(get("minOmega_a") > 2.0 && get("minOmega_c") > 2.0);
    assert!(get("minOmega_c") < get("minOmega_a"), "X_c is rotated");
    assert!(get("tau2").abs() > 100.0, "q2_c is off: the P term acts");
    assert_eq!(get("ext_pin"), 1.0);
    assert_eq!(get("Mz_cond"), 4.0);
    assert!(get("minPair_c") >= 1.0, "a valid X_c names its pair");
    // The first cycle (at t = 0, inputs unchanged) gives the same values,
    // bit for bit, for every output.
    for ((name, a), (_, b)) in at_init.iter().zip(&after) {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{name}: {a} at init, {b} after the first cycle"
        );
    }
    assert_eq!(cycles, 1);
}

#[test]
fn fmi2_and_fmi3_binaries_agree_from_initialization_on() {
    let (init3, after3, _) = first_cycle("fmi3");
    let (init2, after2, _) = first_cycle("fmi2");
    assert_eq!(init2, init3);
    assert_eq!(after2, after3);
}
