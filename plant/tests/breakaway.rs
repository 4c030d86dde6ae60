//! Breakaway (static) friction above the Coulomb force: a held actuator
//! stays held until the force exceeds its breakaway force, then slides
//! against the Coulomb force; at its default (0) nothing changes.

use plant::{KneeRobot, KneeRobotParams, SensorParams};
use robot::{Joints, Robot, Vector4};

/// Length change of actuator 1 after 0.5 s with gravity compensated and
/// `extra` N on actuator 1.
fn travel(breakaway_factor: f64, extra_factor: f64) -> f64 {
    let mut p = KneeRobotParams::real(Robot::paper());
    p.sensors = SensorParams::perfect();
    for d in p.drives.drive.iter_mut() {
        d.breakaway = breakaway_factor * d.coulomb;
    }
    let fc = p.drives.drive[0].coulomb;
    let mut plant = KneeRobot::new(p).unwrap();
    let q0 = plant.outputs().q[0];
    for _ in 0..50 {
        let g = plant
            .params()
            .robot
            .gravity_forces(&plant.state().x)
            .unwrap();
        let tau = g + Joints::new(extra_factor * fc, 0.0, 0.0, 0.0);
        plant.set_inputs(tau, Vector4::zeros()).unwrap();
        plant.do_step(0.01).unwrap();
    }
    plant.outputs().q[0] - q0
}

#[test]
fn a_held_actuator_needs_the_breakaway_force_to_start() {
    // 1.5 x Coulomb: moves without breakaway friction, held with 2 x.
    assert!(travel(0.0, 1.5) > 1e-4, "{}", travel(0.0, 1.5));
    assert!(travel(2.0, 1.5).abs() < 1e-9, "{}", travel(2.0, 1.5));
    // Above the breakaway force it starts.
    assert!(travel(2.0, 2.5) > 1e-4);
    // Breakaway at or below Coulomb changes nothing.
    assert_eq!(travel(0.5, 1.5), travel(0.0, 1.5));
}

#[test]
fn once_sliding_the_coulomb_force_applies() {
    // Started at 2.5 x Coulomb with breakaway 2 x: the same motion as with
    // breakaway 1 x after the start, so more travel than at the edge.
    let with = travel(2.0, 2.5);
    let without = travel(0.0, 2.5);
    assert!(
        (with - without).abs() < 0.05 * without,
        "{with} vs {without}"
    );
}

#[test]
fn a_negative_breakaway_is_named() {
    let mut p = KneeRobotParams::real(Robot::paper());
    p.drives.drive[1].breakaway = -1.0;
    let e = KneeRobot::new(p).err().unwrap().to_string();
    assert!(e.contains("actuator_breakaway2"), "{e}");
}
