//! The KneeRobot FMU through its exported FMI 2.0 functions, in-process:
//! the spec's names, defaults equal to the library's, the same trajectory as
//! the library, rollback, errors for bad use.

use std::ptr::null_mut;

use fmu_export::Model;
// The FMU's exported functions, in this program.
fmu_export::export_fmi!(knee_robot::KneeRobotFmu);
use __fmi2_exports::*;
use knee_robot::table as t;
use knee_robot::KneeRobotFmu;
use plant::robot::{Joints, Vector4};
use plant::{KneeRobot, KneeRobotParams};

#[allow(dead_code)] // not every test uses every helper
mod fmi2 {
    pub use crate::__fmi2_exports::*;
    include!("../../export/tests/common/fmi2_instance.rs");
}
use fmi2::Fmu;

fn instantiate() -> Fmu {
    Fmu::instantiate::<KneeRobotFmu>("robot")
}

#[test]
fn interface_names_of_the_spec_are_all_there() {
    let d = KneeRobotFmu::description();
    let mut spec: Vec<String> = Vec::new();
    for s in [
        "tau1",
        "tau2",
        "tau3",
        "tau4",
        "Fx_ext",
        "Fz_ext",
        "My_ext",
        "Mz_ext",
        "minOmega",
        "detJ",
        "integration_step",
    ] {
        spec.push(s.into());
    }
    for a in ["x", "z", "theta", "psi"] {
        spec.push(a.into());
        spec.push(format!("{a}_dot"));
        spec.push(format!("{a}_c"));
        spec.push(format!("{a}_start"));
    }
    for i in 1..=4 {
        spec.extend([
            format!("q{i}"),
            format!("q{i}_c"),
            format!("actuator_mass{i}"),
            format!("actuator_damping{i}"),
            format!("actuator_coulomb{i}"),
        ]);
    }
    for w in [
        "Fx_c",
        "Fz_c",
        "My_c",
        "Mz_c",
        "noise_enabled",
        "noise_seed",
    ] {
        spec.push(w.into());
    }
    for g in [
        "R1", "R2", "R3", "d_s", "beta_FD", "beta_FI", "Rm1", "Rm2", "Rm3", "beta_MD", "beta_MI",
    ] {
        spec.push(g.into());
    }
    for name in &spec {
        assert!(
            d.variables.iter().any(|v| v.name == name.as_str()),
            "{name} missing"
        );
    }
}

#[test]
fn fmu_steps_reproduce_the_library_exactly() {
    let f = instantiate();
    f.enter_init();
    let tau = [-36.0, -30.0, -24.0, 240.0];
    let f_ext = [1.0, -20.0, 0.1, -2.0];
    for i in 0..4 {
        assert_eq!(f.set(t::TAU_VRS[i], tau[i]), 0);
        assert_eq!(f.set(t::F_EXT_VRS[i], f_ext[i]), 0);
    }
    assert_eq!(f.exit_init(), 0);
    let mut lib = KneeRobot::new(KneeRobotParams::default()).unwrap();
    lib.set_inputs(Joints::from(tau), Vector4::from(f_ext))
        .unwrap();
    // The FMU reads its sensors once more at initialization, with the inputs set.
    lib.refresh_outputs().unwrap();
    for k in 0..300 {
        // A variable communication step: 1, 2 or 3 ms.
        let h = 1e-3 * (1 + k % 3) as f64;
        let time = lib.time();
        assert_eq!(f.step(time, h), 0);
        lib.do_step(h).unwrap();
    }
    let o = lib.outputs();
    for i in 0..4 {
        assert_eq!(f.real(t::X_VRS[i]), o.x[i]);
        assert_eq!(f.real(t::XD_VRS[i]), o.xd[i]);
        assert_eq!(f.real(t::Q_C_VRS[i]), o.q_c[i]);
        assert_eq!(f.real(t::X_C_VRS[i]), o.x_c[i]);
        assert_eq!(f.real(t::F_C_VRS[i]), o.f_c[i]);
    }
    assert_eq!(f.real(t::DET_J), o.det_j);
    assert_eq!(f.real(t::E_DISSIPATED), lib.state().dissipated);
    assert_eq!(f.real(t::W_IN), lib.state().work_in);
}

#[test]
fn energy_outputs_close_the_balance() {
    let f = instantiate();
    f.enter_init();
    let on = 1;
    assert_eq!(
        // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
        unsafe { fmi2SetBoolean(f.0, &t::ENERGY_OUTPUTS, 1, &on) },
        0
    );
    assert_eq!(f.set(t::TAU4, 300.0), 0);
    assert_eq!(f.exit_init(), 0);
    let total = |f: &Fmu| {
        f.real(t::E_KINETIC) + f.real(t::E_POTENTIAL) + f.real(t::E_DISSIPATED) - f.real(t::W_IN)
    };
    let e0 = total(&f);
    for i in 0..200 {
        assert_eq!(f.step(i as f64 * 1e-3, 1e-3), 0);
    }
    assert!(f.real(t::E_KINETIC) > 0.0);
    assert!(
        (total(&f) - e0).abs() < 1e-3 * f.real(t::E_POTENTIAL).abs(),
        "{} vs {}",
        total(&f),
        e0
    );
}

#[test]
fn fmu_state_rollback_reproduces_the_outputs() {
    let f = instantiate();
    f.enter_init();
    assert_eq!(f.exit_init(), 0);
    for i in 0..20 {
        assert_eq!(f.step(i as f64 * 1e-3, 1e-3), 0);
    }
    let mut s = null_mut();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetFMUstate(f.0, &mut s) }, 0);
    for i in 20..60 {
        assert_eq!(f.step(i as f64 * 1e-3, 1e-3), 0);
    }
    let after = (f.real(t::Z), f.real(t::PSI_C), f.real(t::FZ_C));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetFMUstate(f.0, s) }, 0);
    for i in 20..60 {
        assert_eq!(f.step(i as f64 * 1e-3, 1e-3), 0);
    }
    assert_eq!((f.real(t::Z), f.real(t::PSI_C), f.real(t::FZ_C)), after);
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut s) }, 0);
}

#[test]
fn bad_parameters_and_inputs_are_errors_not_crashes() {
    // A step too large for the drives' stiff terms fails at initialization.
    let f = instantiate();
    f.enter_init();
    assert_eq!(f.set(t::INTEGRATION_STEP, 0.01), 0);
    assert_ne!(f.exit_init(), 0);
    // A fixed parameter after initialization is refused.
    let f = instantiate();
    f.enter_init();
    assert_eq!(f.exit_init(), 0);
    assert_ne!(f.set(t::MASS1, 1.0), 0);
    // A NaN input makes the step fail.
    let f = instantiate();
    f.enter_init();
    assert_eq!(f.exit_init(), 0);
    let r = f.set(t::TAU1, f64::NAN);
    assert!(r != 0 || f.step(0.0, 1e-3) != 0, "NaN tau1 must be refused");
}
