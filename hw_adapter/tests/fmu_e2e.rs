//! End to end with the project's FMUs from dist/ (built by `cargo xtask
//! dist`): the controller FMU on the loopback robot, and the sim backend.
//! The test command builds dist/ first; a missing FMU fails the test.

mod common;

use std::path::PathBuf;

use common::{daq_lock, dist, loopback_robot, run_for, scratch, Log, RigOptions};
use hw_adapter::config::Config;
use hw_adapter::controller::Controller;
use hw_adapter::fmu::FmuModel;
use hw_adapter::runner::{self, NoHook};

#[test]
fn controller_fmu_runs_live_on_the_loopback_robot() {
    let fmu = dist("AdmittanceController.fmu");
    let _g = daq_lock();
    let (rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let model = FmuModel::open(&fmu, "controller").unwrap();
    let mut ctl = Controller::new(model, &toml::Table::new()).unwrap();
    let cols = ctl.log_columns();
    for c in [
        "controller.x_a",
        "controller.q1_d",
        "controller.u4",
        "controller.minOmega_c",
        "controller.ext_pin",
        "controller.Mz_c",
    ] {
        assert!(cols.iter().any(|n| n == c), "missing column {c}");
    }
    let log = scratch("fmu-loopback.csv");
    let opts = run_for(1.0);
    let s = runner::run(&cfg, &mut backend, &mut ctl, &opts, Some(&log), &mut NoHook).unwrap();
    assert_eq!(s.cycles, 100);
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    let l = Log::read(&log);
    let col = |n: &str| l.last(n);
    // At rest at the neutral pose with no wrench the adapted pose stays put
    // and Omega_c is the spec's 3.564 deg minimum (Omega_24).
    assert!(
        (col("controller.z_a") - 0.75).abs() < 1e-3,
        "z_a {}",
        col("controller.z_a")
    );
    assert!(
        (col("controller.minOmega_c") - 3.564).abs() < 0.01,
        "minOmega_c {}",
        col("controller.minOmega_c")
    );
    for i in 1..=4 {
        let u = col(&format!("hw.u{i}"));
        assert!(u.is_finite() && u.abs() <= 9.5);
        assert_eq!(
            u,
            col(&format!("controller.u{i}")),
            "the controller's volts are written"
        );
    }
    // The safety layer sees the FMU's joint command (for a bumpless reset);
    // at rest it agrees with the encoders, so a reset would be granted.
    let q_d = ctl.joint_command().expect("q1_d..q4_d resolved");
    for i in 0..4 {
        assert_eq!(q_d[i], col(&format!("controller.q{}_d", i + 1)));
        let q_c = col(&format!("robot.q{}_c", i + 1));
        assert!(
            (q_d[i] - q_c).abs() < cfg.safety.reset_tolerance_m,
            "q{}_d {} vs q_c {q_c}",
            i + 1,
            q_d[i]
        );
    }
    drop(backend);
    assert!(rig.fake.ao_volts(3).abs() < 0.01);
}

#[test]
fn sim_backend_runs_the_three_fmus_in_real_time() {
    for name in [
        "AdmittanceController.fmu",
        "KneeRobot.fmu",
        "PatientLeg.fmu",
    ] {
        dist(name);
    }
    let mut cfg =
        Config::from_file(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/sim.toml"))
            .unwrap();
    // The shipped one-period step deadline is for a real-time robot PC; on
    // a shared, possibly loaded test machine without SCHED_FIFO a stall of
    // the hosted controller is a real `controller_hung`. This test is about
    // the three FMUs running together, so it gives the host the longest
    // deadline allowed (the loop's side reads it; see `Timing::Loaded`).
    cfg.controller.step_deadline_s = Some(common::LOADED_STEP_DEADLINE_S);
    let log = scratch("sim-e2e.csv");
    let opts = run_for(3.0);
    let s = hw_adapter::session::run(&cfg, &opts, Some(&log)).unwrap();
    assert_eq!(s.cycles, 300);
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    let l = Log::read(&log);
    for c in [
        "time",
        "controller.u1",
        "controller.avoidance",
        "robot.q1_c",
        "robot.x_c",
        "robot.detJ",
        "leg.Mz_ext",
        "hw.wake_latency_us",
    ] {
        assert!(l.has(c), "missing column {c}");
    }
    assert_eq!(l.rows.len(), 300);
}
