//! The AdmittanceController FMU through its exported FMI 2.0 functions,
//! in-process: defaults equal the library's, timing, parameter rules,
//! state rollback, the conventional mode.

use std::ptr::null_mut;

// The FMU's exported functions, in this program.
fmu_export::export_fmi!(admittance_controller::AdmittanceControllerFmu);
use __fmi2_exports::*;
use admittance_controller::table as t;
use admittance_controller::{params_from, AdmittanceControllerFmu};
use controller::Params;
use fmu_export::{Model, Values};

#[allow(dead_code)] // not every test uses every helper
mod fmi2 {
    pub use crate::__fmi2_exports::*;
    include!("../../export/tests/common/fmi2_instance.rs");
}
use fmi2::Fmu;

fn instantiate() -> Fmu {
    Fmu::instantiate::<AdmittanceControllerFmu>("ctl")
}

#[test]
fn start_values_are_the_library_defaults() {
    let d = AdmittanceControllerFmu::description();
    let values = Values::from_description(&d);
    assert_eq!(params_from(&values).unwrap(), Params::default());
}

#[test]
fn interface_names_of_the_spec_are_all_there() {
    let d = AdmittanceControllerFmu::description();
    let spec = [
        "x_r",
        "z_r",
        "theta_r",
        "psi_r",
        "Fx_r",
        "Fz_r",
        "My_r",
        "Mz_r",
        "Fx_c",
        "Fz_c",
        "My_c",
        "Mz_c",
        "x_c",
        "z_c",
        "theta_c",
        "psi_c",
        "q1_c",
        "q2_c",
        "q3_c",
        "q4_c",
        "x_a",
        "z_a",
        "theta_a",
        "psi_a",
        "q1_a",
        "q2_a",
        "q3_a",
        "q4_a",
        "q1_d",
        "q2_d",
        "q3_d",
        "q4_d",
        "tau1",
        "tau2",
        "tau3",
        "tau4",
        "u1",
        "u2",
        "u3",
        "u4",
        "minOmega_a",
        "minOmega_c",
        "Omega_12_c",
        "Omega_13_c",
        "Omega_14_c",
        "Omega_23_c",
        "Omega_24_c",
        "Omega_34_c",
        "minPair_c",
        "ext_pin",
        "dIota1",
        "dIota2",
        "dIota3",
        "dIota4",
        "avoidance",
        "m_x",
        "m_z",
        "m_theta",
        "m_psi",
        "c_x",
        "c_z",
        "c_theta",
        "c_psi",
        "k_x",
        "k_z",
        "k_theta",
        "k_psi",
        "v_d",
        "t_s",
        "Omega_lim",
        "R1",
        "R2",
        "R3",
        "d_s",
        "beta_FD",
        "beta_FI",
        "Rm1",
        "Rm2",
        "Rm3",
        "beta_MD",
        "beta_MI",
    ];
    for name in spec {
        assert!(d.variable_by_name(name).is_some(), "{name} missing");
    }
    d.validate().unwrap();
}

#[test]
fn one_cycle_per_sample_time_whatever_the_step() {
    for (h, steps) in [(0.001, 100), (0.01, 10), (0.05, 2), (0.025, 4)] {
        let f = instantiate();
        assert_eq!(f.init(), 0);
        for i in 0..steps {
            assert_eq!(f.step(i as f64 * h, h), 0);
        }
        assert_eq!(f.int(t::CYCLES), 10, "h = {h}");
    }
}

#[test]
fn structural_before_initialization_tunable_between_steps() {
    let f = instantiate();
    assert_eq!(f.set(t::T_S, 0.005), 0);
    assert_eq!(f.set(t::R1, 0.31), 0);
    assert_eq!(f.init(), 0);
    assert_eq!(f.set(t::T_S, 0.01), 3, "t_s is fixed after initialization");
    assert_eq!(
        f.set(t::BETA_MD, 1.0),
        3,
        "geometry is fixed after initialization"
    );
    assert_eq!(f.step(0.0, 0.01), 0);
    assert_eq!(f.int(t::CYCLES), 2, "t_s = 5 ms took effect");
    let tau_before = f.real(t::TAU1);
    assert_eq!(f.set(t::KP1, 0.0), 0, "gains are tunable");
    assert_eq!(f.set(t::KD1, 0.0), 0);
    assert_eq!(f.set(t::Q1_C, f.real(t::Q1_D) - 0.01), 0);
    assert_eq!(f.step(0.01, 0.01), 0);
    assert_eq!(
        f.real(t::TAU1),
        f.real(t::TAU_G1),
        "Kp1 = Kd1 = 0 leaves gravity only"
    );
    assert_ne!(f.real(t::TAU1), tau_before);
}

#[test]
fn invalid_structural_parameters_fail_initialization() {
    let f = instantiate();
    assert_eq!(f.set(t::Q_MIN1, 0.99), 0);
    assert_eq!(f.init(), 3);
}

#[test]
fn conventional_mode_never_changes_q_d() {
    let f = instantiate();
    assert_eq!(f.init(), 0);
    let deg = std::f64::consts::PI / 180.0;
    assert_eq!(f.set(t::PSI_C, -20.0 * deg), 0);
    assert_eq!(f.set(t::MZ_C, 20.0), 0);
    for i in 0..50 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), 0);
    }
    assert!(
        (0..4).any(|i| f.int(t::D_IOTA_VRS[i]) != 0),
        "near the singularity the avoidance acts"
    );
    let flag = 0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetBoolean(f.0, &t::AVOIDANCE, 1, &flag) }, 0);
    for i in 50..80 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), 0);
        for k in 0..4 {
            assert_eq!(f.real(t::Q_D_VRS[k]), f.real(t::Q_A_VRS[k]));
            assert_eq!(f.int(t::D_IOTA_VRS[k]), 0);
        }
    }
}

#[test]
fn fmu_state_rollback_reproduces_the_outputs() {
    let f = instantiate();
    assert_eq!(f.init(), 0);
    assert_eq!(f.set(t::MZ_C, 5.0), 0);
    for i in 0..20 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), 0);
    }
    let mut s = null_mut();
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2GetFMUstate(f.0, &mut s) }, 0);
    for i in 20..40 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), 0);
    }
    let after = (f.real(t::PSI_A), f.real(t::U4));
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2SetFMUstate(f.0, s) }, 0);
    for i in 20..40 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), 0);
    }
    assert_eq!(
        (f.real(t::PSI_A), f.real(t::U4)),
        after,
        "replay after rollback is identical"
    );
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut s) }, 0);
}

/// Every output's value: Reals and Integers as f64, Booleans as 0/1.
fn outputs(f: &Fmu) -> Vec<(&'static str, f64)> {
    use model_description::{Causality, VarType};
    AdmittanceControllerFmu::description()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let vr = v.value_reference;
            let x = match v.var_type {
                VarType::Real => f.real(vr),
                VarType::Integer => f64::from(f.int(vr)),
                VarType::Boolean => {
                    let mut b = -1;
                    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
                    assert_eq!(unsafe { fmi2GetBoolean(f.0, &vr, 1, &mut b) }, 0);
                    f64::from(b)
                }
            };
            (v.name, x)
        })
        .collect()
}

#[test]
fn outputs_after_initialization_are_the_first_cycle() {
    let f = instantiate();
    f.enter_init();
    let deg = std::f64::consts::PI / 180.0;
    assert_eq!(f.set(t::PSI_C, -3.0 * deg), 0);
    assert_eq!(f.set(t::MZ_C, 4.0), 0);
    let q = controller::robot::Robot::paper()
        .ik(&controller::robot::Pose::NEUTRAL)
        .unwrap()
        .q;
    assert_eq!(f.set(t::Q2_C, q[1] - 0.01), 0);
    assert_eq!(f.exit_init(), 0);
    let at_init = outputs(&f);
    let get = |name: &str| at_init.iter().find(|(n, _)| *n == name).unwrap().1;
    // A controller state, not zeros: X_a = X_r, Omega of X_c, PD+G.
    assert_eq!(get("z_a"), 0.75);
    assert!(get("minOmega_a") > 2.0 && get("minOmega_c") > 2.0);
    assert!(get("minOmega_c") < get("minOmega_a"), "X_c is rotated");
    assert!(get("tau2").abs() > 100.0, "q2_c is off: the P term acts");
    assert_eq!(get("ext_pin"), 1.0);
    assert_eq!(get("Mz_cond"), 4.0);
    // The first cycle (at t = 0, inputs unchanged) gives the same values.
    assert_eq!(f.step(0.0, 0.01), 0);
    assert_eq!(outputs(&f), at_init);
    assert_eq!(f.int(t::CYCLES), 1);
}

#[test]
fn a_refused_tunable_keeps_the_old_value_and_the_instance_runs() {
    let f = instantiate();
    assert_eq!(f.init(), 0);
    assert_eq!(f.set(t::MZ_C, 5.0), 0);
    assert_eq!(f.step(0.0, 0.01), 0);
    // Inside the declared range but refused by the controller: m_x = c_x = 0
    // is a static gain, a zero band is no hysteresis, Omega_lim = 0 no limit.
    assert_eq!(f.set(t::M_X, 0.0), 0, "m = 0 with c > 0 is first order");
    for (vr, bad, old) in [
        (t::C_X, 0.0, 894.0),
        (t::ANTI_CHATTER_BAND, 0.0, 0.5),
        (t::OMEGA_LIM, 0.0, 2.0),
    ] {
        assert_eq!(f.set(vr, bad), 3, "vr {vr} refused");
        assert_eq!(f.real(vr), old, "vr {vr}: the previous value is kept");
    }
    // Out of the declared range: refused before the model sees it.
    assert_eq!(f.set(t::WRENCH_CUTOFF_FX, -1.0), 3);
    assert_eq!(f.set(t::EE_MASS, f64::NAN), 3);
    let code = 7;
    // SAFETY: a live instance of this test, one value reference and one live local value.
    let refused = unsafe { fmi2SetInteger(f.0, &t::ANTI_CHATTER, 1, &code) };
    assert_eq!(refused, 3, "no such anti-chatter rule");
    // Still usable, with the accepted values in force.
    for i in 1..20 {
        assert_eq!(f.step(i as f64 * 0.01, 0.01), 0);
    }
    assert_eq!(f.real(t::M_X), 0.0);
    assert_eq!(f.int(t::CYCLES), 20);
}

#[test]
fn a_gain_change_between_steps_acts_from_the_next_cycle() {
    let a = instantiate();
    let b = instantiate();
    for f in [&a, &b] {
        assert_eq!(f.init(), 0);
        assert_eq!(f.set(t::Q4_C, f.real(t::Q4_A) - 1e-3), 0);
        assert_eq!(f.set(t::MZ_C, 3.0), 0);
    }
    for i in 0..30 {
        if i == 15 {
            assert_eq!(a.set(t::KP4, 300_000.0), 0);
        }
        assert_eq!(a.step(i as f64 * 0.01, 0.01), 0);
        assert_eq!(b.step(i as f64 * 0.01, 0.01), 0);
        let (ta, tb) = (a.real(t::TAU4), b.real(t::TAU4));
        if i < 15 {
            assert_eq!(ta, tb, "step {i}");
        } else {
            let e = a.real(t::Q4_D) - (a.real(t::Q4_A) - 1e-3);
            let want = tb + (300_000.0 - 255_168.2) * e;
            assert!(
                (ta - want).abs() < 1e-6 * want.abs(),
                "step {i}: {ta} vs {want}"
            );
        }
        assert_eq!(a.real(t::PSI_A), b.real(t::PSI_A));
    }
}
