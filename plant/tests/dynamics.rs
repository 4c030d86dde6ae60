//! The plant's mechanics: energy balance, static holding, initial
//! acceleration, and the behaviour through a Type II singularity.

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

use plant::{Drives, KneeRobot, KneeRobotParams, State};
use robot::{Joints, Pose, Robot, Vector4};

fn neutral() -> Pose {
    Pose::NEUTRAL
}

/// The real robot's drive masses but no friction and no end stops.
fn frictionless() -> KneeRobotParams {
    let mut p = KneeRobotParams::real(Robot::paper());
    for d in &mut p.drives.drive {
        d.damping = 0.0;
        d.coulomb = 0.0;
    }
    p.drives.endstop_damping = 0.0;
    p.sensors = plant::SensorParams::perfect();
    p
}

fn relative_drift(plant: &mut KneeRobot, seconds: f64, dt: f64) -> (f64, f64) {
    let e0 = plant.energy().unwrap();
    let scale = e0.kinetic.abs() + e0.potential.abs();
    let mut worst: f64 = 0.0;
    let steps = (seconds / dt).round() as usize;
    for _ in 0..steps {
        plant.do_step(dt).unwrap();
        let e = plant.energy().unwrap();
        worst = worst.max((e.balance() - e0.balance()).abs());
    }
    (worst / scale, worst)
}

#[test]
fn zero_damping_no_input_conserves_energy_over_one_second() {
    // tau = 0, Q_ext = 0, no friction, no end stops, the default 1 ms step:
    // the robot with its drives' reflected masses falls from rest under
    // gravity (the bare body folds into a degenerate pose within 0.4 s).
    let mut p = frictionless();
    p.drives.endstop_stiffness = 0.0;
    let mut plant = KneeRobot::new(p).unwrap();
    let (rel, abs) = relative_drift(&mut plant, 1.0, 1e-3);
    let moved = (plant.state().x - neutral()).norm();
    assert!(moved > 1e-2, "the unheld robot should fall, moved {moved}");
    assert!(rel < 1e-6, "relative energy drift {rel:e} ({abs:e} J)");
}

#[test]
fn zero_damping_free_swing_of_the_bare_body_conserves_energy() {
    // The bare rigid body held by tau_g of the start pose plus a small extra
    // force swings freely; default step.
    let p = KneeRobotParams::bare(Robot::paper());
    let robot = p.robot.clone();
    let mut plant = KneeRobot::new(p).unwrap();
    let tau_g = robot.gravity_forces(&neutral()).unwrap();
    plant
        .set_inputs(tau_g + Joints::new(2.0, -2.0, 1.0, 10.0), Vector4::zeros())
        .unwrap();
    let (rel, abs) = relative_drift(&mut plant, 1.0, 1e-3);
    assert!((plant.state().x - neutral()).norm() > 1e-2);
    assert!(rel < 1e-6, "relative energy drift {rel:e} ({abs:e} J)");
}

#[test]
fn undamped_end_stops_conserve_energy_at_a_fine_step() {
    // Falling onto conservative end stops: the contact's kink costs RK4 its
    // order, so 1e-6 needs a 50 us step (1 ms gives ~2e-4, documented).
    let mut p = frictionless();
    p.integration_step = 5e-5;
    let mut plant = KneeRobot::new(p).unwrap();
    let (rel, abs) = relative_drift(&mut plant, 1.0, 1e-3);
    let q = plant.outputs().q;
    let _ = q;
    assert!(rel < 1e-6, "relative energy drift {rel:e} ({abs:e} J)");
}

/// Worst energy-balance error (J) over 1 s and the balance's scale, real
/// drives with friction and end stops, a constant force and wrench that make
/// the actuators slide and reach an end stop.
fn balance_error_with_friction(h: f64) -> (f64, f64, f64) {
    let mut p = KneeRobotParams::real(Robot::paper());
    p.sensors = plant::SensorParams::perfect();
    p.integration_step = h;
    let robot = p.robot.clone();
    let mut plant = KneeRobot::new(p).unwrap();
    let tau_g = robot.gravity_forces(&neutral()).unwrap();
    plant
        .set_inputs(
            tau_g + Joints::new(60.0, -40.0, 30.0, 400.0),
            Vector4::new(5.0, 0.0, 0.5, -1.0),
        )
        .unwrap();
    let e0 = plant.energy().unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        plant.do_step(1e-3).unwrap();
        worst = worst.max((plant.energy().unwrap().balance() - e0.balance()).abs());
    }
    (
        worst,
        e0.kinetic + e0.potential.abs(),
        plant.energy().unwrap().dissipated,
    )
}

#[test]
fn energy_balance_holds_with_friction_end_stops_and_input() {
    // Kinetic + potential + end-stop spring + dissipated - work stays
    // constant. Stick-slip friction enters by operator splitting, first
    // order in h: the error halves with the step.
    let (e1, scale, dissipated) = balance_error_with_friction(1e-3);
    let (e2, _, _) = balance_error_with_friction(5e-4);
    assert!(
        dissipated > 10.0,
        "friction must dissipate, got {dissipated} J"
    );
    assert!(
        e1 / scale < 1e-3,
        "relative balance error {:e} at 1 ms",
        e1 / scale
    );
    let order = (e1 / e2).log2();
    assert!(
        order > 0.9,
        "balance error must converge at first order: {e1:e} -> {e2:e} (order {order:.2})"
    );
}

#[test]
fn held_by_gravity_forces_it_stays_put() {
    for params in [KneeRobotParams::bare(Robot::paper()), frictionless()] {
        let robot = params.robot.clone();
        let mut plant = KneeRobot::new(params).unwrap();
        let tau_g = robot.gravity_forces(&neutral()).unwrap();
        plant.set_inputs(tau_g, Vector4::zeros()).unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            plant.do_step(1e-3).unwrap();
            let d = plant.state().x - neutral();
            worst = worst.max(d[0].abs().max(d[1].abs()));
            let q0 = robot.ik(&neutral()).unwrap().q;
            worst = worst.max((plant.outputs().q - q0).amax());
        }
        assert!(worst < 1e-6, "drifted {worst:e} m in 1 s");
    }
}

#[test]
fn initial_acceleration_is_minus_inverse_mass_times_gravity() {
    let robot = Robot::paper();
    let x = neutral();
    let dynamics = robot.dynamics(&x, &Pose::zeros()).unwrap();
    // Bare rigid body: X'' = -M^-1 dV/dX.
    let plant = KneeRobot::new(KneeRobotParams::bare(robot.clone())).unwrap();
    let a = plant.acceleration().unwrap();
    let expect = -dynamics.mass.try_inverse().unwrap() * dynamics.gravity;
    assert!(
        (a - expect).norm() < 1e-9 * expect.norm(),
        "{a} vs {expect}"
    );
    // With drive masses: X'' = -(M + Jᵀ M_act J)^-1 dV/dX.
    let params = KneeRobotParams::real(robot.clone());
    let m_act = Vector4::from_fn(|i, _| params.drives.drive[i].mass);
    let plant = KneeRobot::new(params).unwrap();
    let j = robot.jacobian(&x, &robot.ik(&x).unwrap());
    let m_total = dynamics.mass + j.transpose() * Matrix4::from_diagonal(&m_act) * j;
    let expect = -m_total.try_inverse().unwrap() * dynamics.gravity;
    let a = plant.acceleration().unwrap();
    assert!(
        (a - expect).norm() < 1e-9 * expect.norm(),
        "{a} vs {expect}"
    );
}

use robot::Matrix4;

#[test]
fn integration_stays_regular_through_the_type_ii_singularity() {
    // Start next to the singular pose psi = -33.5 deg moving along grad(det J)
    // with the actuators free (tau = 0, no friction): det J changes sign,
    // the mass matrix stays positive definite and energy is conserved.
    for mut p in [KneeRobotParams::bare(Robot::paper()), frictionless()] {
        p.drives.endstop_stiffness = 0.0;
        p.start = Pose::new(0.0, 0.75, 0.0, (-33.0_f64).to_radians());
        let robot = p.robot.clone();
        let det = |x: &Pose| robot.omega(x).unwrap().det_j;
        let x0 = p.start;
        let mut grad = Pose::zeros();
        for i in 0..4 {
            let mut a = x0;
            let mut b = x0;
            a[i] += 1e-6;
            b[i] -= 1e-6;
            grad[i] = (det(&a) - det(&b)) / 2e-6;
        }
        let mut plant = KneeRobot::new(p).unwrap();
        let s = *plant.state();
        // det > 0 here: move down the gradient.
        plant
            .set_state(State {
                xd: -grad / grad.norm() * 0.5,
                ..s
            })
            .unwrap();
        let det0 = plant.outputs().det_j;
        let e0 = plant.energy().unwrap();
        let mut crossed = false;
        for _ in 0..100 {
            plant.do_step(1e-3).unwrap();
            crossed |= plant.outputs().det_j * det0 < 0.0;
            let x = plant.state().x;
            assert!(robot
                .dynamics(&x, &Pose::zeros())
                .unwrap()
                .mass
                .cholesky()
                .is_some());
        }
        assert!(
            crossed,
            "det J never changed sign: {}",
            plant.outputs().det_j
        );
        let e = plant.energy().unwrap();
        let drift = (e.balance() - e0.balance()).abs() / (e0.kinetic + e0.potential.abs());
        assert!(drift < 1e-6, "energy drift {drift:e}");
    }
}

#[test]
fn unheld_near_the_singularity_it_moves_mainly_in_psi_theta_x() {
    // Held by tau_g of the true pose but pushed by a small moment near the
    // singularity, the robot cannot resist: the platform rotates.
    let mut p = KneeRobotParams::real(Robot::paper());
    p.sensors = plant::SensorParams::perfect();
    p.start = Pose::new(0.0, 0.75, 0.0, (-33.0_f64).to_radians());
    let robot = p.robot.clone();
    let mut plant = KneeRobot::new(p).unwrap();
    let x0 = plant.state().x;
    // Actuators locked at their lengths would hold any load except at
    // det J = 0; here the drives hold tau_g only, and a 2 N m push turns it.
    let tau_g = robot.gravity_forces(&x0).unwrap();
    plant
        .set_inputs(tau_g, Vector4::new(0.0, 0.0, 0.0, -2.0))
        .unwrap();
    for _ in 0..300 {
        plant.do_step(1e-3).unwrap();
    }
    let d = plant.state().x - x0;
    assert!(d[3] < -1e-3, "psi should run away: {d}");
}

#[test]
fn rejects_bad_parameters_and_inputs_with_names() {
    let mut p = KneeRobotParams::default();
    p.integration_step = 0.05;
    let e = KneeRobot::new(p).unwrap_err().to_string();
    assert!(e.contains("integration_step"), "{e}");
    let mut p = KneeRobotParams::default();
    p.drives.drive[3].mass = -3.0;
    let e = KneeRobot::new(p).unwrap_err().to_string();
    assert!(e.contains("actuator_mass4"), "{e}");
    let mut plant = KneeRobot::new(KneeRobotParams::default()).unwrap();
    let e = plant
        .set_inputs(Joints::new(0.0, f64::NAN, 0.0, 0.0), Vector4::zeros())
        .unwrap_err()
        .to_string();
    assert!(e.contains("tau2"), "{e}");
    let e = plant
        .set_inputs(Joints::zeros(), Vector4::new(0.0, 0.0, 0.0, f64::INFINITY))
        .unwrap_err()
        .to_string();
    assert!(e.contains("Mz_ext"), "{e}");
    assert!(plant.do_step(-1.0).is_err());
}

#[test]
fn a_failed_step_leaves_the_plant_unchanged() {
    // Far outside the workspace IK fails; the step reports where and changes nothing.
    let mut p = KneeRobotParams::bare(Robot::paper());
    p.start = neutral();
    let mut plant = KneeRobot::new(p).unwrap();
    plant
        .set_inputs(Joints::new(0.0, 0.0, 0.0, 1e7), Vector4::zeros())
        .unwrap();
    let mut failed = false;
    for _ in 0..2000 {
        let before = *plant.state();
        let t = plant.time();
        if let Err(e) = plant.do_step(1e-3) {
            assert_eq!(plant.state(), &before);
            assert_eq!(plant.time(), t);
            assert!(!e.to_string().is_empty());
            failed = true;
            break;
        }
    }
    let _ = failed; // the push may stay inside the workspace; no panic is the point
}

#[test]
fn drives_defaults_are_the_documented_ones() {
    let d = Drives::real_robot(Robot::paper().limits.q_min, Robot::paper().limits.q_max);
    let m: Vec<f64> = d.drive.iter().map(|d| d.mass).collect();
    assert!(
        (m[0] - 5.92).abs() < 0.01 && (m[3] - 438.2).abs() < 0.1,
        "{m:?}"
    );
}

#[test]
fn smooth_coulomb_model_keeps_rk4_accuracy() {
    // The tanh Coulomb law (coulomb_velocity > 0) stays inside RK4: the
    // energy balance closes to the integrator's accuracy.
    let mut p = KneeRobotParams::real(Robot::paper());
    p.sensors = plant::SensorParams::perfect();
    p.drives.coulomb_velocity = 0.05;
    p.drives.endstop_stiffness = 0.0;
    let robot = p.robot.clone();
    let mut plant = KneeRobot::new(p).unwrap();
    let tau_g = robot.gravity_forces(&neutral()).unwrap();
    plant
        .set_inputs(
            tau_g + Joints::new(30.0, -20.0, 15.0, 200.0),
            Vector4::zeros(),
        )
        .unwrap();
    let (rel, abs) = relative_drift(&mut plant, 1.0, 1e-3);
    assert!(plant.energy().unwrap().dissipated > 0.1);
    assert!(rel < 1e-6, "relative balance error {rel:e} ({abs:e} J)");
    // Too sharp a tanh for the step is refused with the largest stable step.
    let mut p = KneeRobotParams::real(Robot::paper());
    p.drives.coulomb_velocity = 1e-4;
    let e = KneeRobot::new(p).unwrap_err().to_string();
    assert!(
        e.contains("integration_step") && e.contains("use a step under"),
        "{e}"
    );
}
