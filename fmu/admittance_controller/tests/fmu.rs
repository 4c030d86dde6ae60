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
    assert_eq!(params_from(&values), Params::default());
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
