//! The plant in closed loop with the controller library (PD+G at 100 Hz,
//! the spec's gains): holding a still patient, tracking a slow reference,
//! and the servo's psi stiffness collapsing toward the Type II singularity.

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

mod common;

use common::Loop;
use controller::Params;
use plant::{Effort, KneeRobotParams, LegParams, SensorParams};
use robot::{Pose, Robot, Vector4};

fn neutral() -> Pose {
    Pose::NEUTRAL
}

/// Perfect sensors, except the F/T tare, which makes a resting leg read zero.
fn perfect_plant() -> KneeRobotParams {
    let mut p = KneeRobotParams::real(Robot::paper());
    p.sensors = SensorParams {
        ft_tare: true,
        ..SensorParams::perfect()
    };
    p
}

#[test]
fn pd_g_holds_a_still_patient_at_the_neutral_pose() {
    let leg = LegParams {
        effort: Effort::None,
        ..LegParams::patient()
    };
    let mut lp = Loop::new(perfect_plant(), leg, Params::default());
    let mut worst_pos: f64 = 0.0;
    let mut worst_ang: f64 = 0.0;
    for _ in 0..500 {
        lp.cycle().unwrap();
        let d = lp.x() - neutral();
        worst_pos = worst_pos.max(d[0].abs()).max(d[1].abs());
        worst_ang = worst_ang.max(d[2].abs()).max(d[3].abs());
    }
    let v = lp.plant.state().xd;
    assert!(worst_pos < 1e-3, "position error {worst_pos:e} m");
    // The leg's weight (tared away for the admittance) still loads the servo.
    assert!(
        worst_ang < 0.25_f64.to_radians(),
        "angle error {} deg",
        worst_ang.to_degrees()
    );
    eprintln!(
        "still patient: position {:.3} mm, angle {:.3} deg",
        worst_pos * 1e3,
        worst_ang.to_degrees()
    );
    assert!(v.norm() < 1e-4, "still moving: {v}");
}

#[test]
fn pd_g_tracks_a_slow_reference_within_a_millimetre() {
    let mut lp = Loop::new(perfect_plant(), LegParams::none(), Params::default());
    let mut worst_pos: f64 = 0.0;
    let mut worst_ang: f64 = 0.0;
    let mut worst_q: f64 = 0.0;
    let robot = Robot::paper();
    for k in 0..2000 {
        let t = k as f64 * 0.01;
        let w = 2.0 * std::f64::consts::PI * 0.05;
        let s = (w * t).sin();
        lp.x_r = [
            0.01 * s,
            0.75 + 0.02 * (1.0 - (w * t).cos()),
            0.05 * s,
            -0.05 * s,
        ];
        lp.cycle().unwrap();
        let xr = Pose::from(lp.x_r);
        let d = lp.x() - xr;
        if t > 1.0 {
            worst_pos = worst_pos.max(d[0].abs()).max(d[1].abs());
            worst_ang = worst_ang.max(d[2].abs()).max(d[3].abs());
            let q_r = robot.ik(&xr).unwrap().q;
            worst_q = worst_q.max((lp.plant.outputs().q - q_r).amax());
        }
    }
    eprintln!(
        "tracking: position {:.3} mm, angle {:.3} deg, actuators {:.3} mm",
        worst_pos * 1e3,
        worst_ang.to_degrees(),
        worst_q * 1e3
    );
    // The PD+G servo regulates the actuator lengths: its tracking error is
    // the Coulomb friction over Kp (20 N / 27394 N/m = 0.74 mm on limbs 1-3)
    // plus the viscous lag. Near the neutral pose J is ill-conditioned
    // (Omega_24 = 3.6 deg), so the pose error is larger than the joint error.
    assert!(worst_q < 1e-3, "actuator error {} mm", worst_q * 1e3);
    assert!(worst_pos < 2e-3, "position error {} mm", worst_pos * 1e3);
}

/// Static psi stiffness of the PD+G loop at the reference psi0 (deg):
/// the moment difference over the psi deflection difference of two constant
/// pushes ±dm, Coulomb friction off (it would add stiction), the admittance
/// held still by a dead zone wider than any reading.
fn measured_psi_stiffness(psi0: f64, dm: f64) -> f64 {
    let mut psi = [0.0; 2];
    for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
        let mut p = perfect_plant();
        p.sensors.ft_tare = false;
        p.start = Pose::new(0.0, 0.75, 0.0, psi0.to_radians());
        for d in &mut p.drives.drive {
            d.coulomb = 0.0;
        }
        let mut c = Params::default();
        c.tunable.dead_zone = [1e9; 4];
        // The servo alone: the avoidance would move q_d below Omega_lim.
        c.tunable.avoidance = false;
        let leg = LegParams {
            effort: Effort::Table(
                plant::EffortTable::new(&[[0.0, 0.0, 0.0, 0.0, sign * dm]]).unwrap(),
            ),
            ..LegParams::none()
        };
        let mut lp = Loop::new(p, leg, c);
        // The psi mode rings slowly (heavy drives, soft servo): average the
        // last 4 s of 8 s.
        let mut sum = 0.0;
        for n in 0..800 {
            lp.cycle().unwrap();
            if n >= 400 {
                sum += lp.x()[3];
            }
        }
        psi[k] = sum / 400.0;
    }
    2.0 * dm / (psi[0] - psi[1])
}

/// The servo's Cartesian stiffness `Jᵀ Kp J` reduced to psi (the other
/// coordinates free to move): `1 / [(Jᵀ Kp J)^-1]_ψψ`.
fn analytic_psi_stiffness(psi0: f64) -> f64 {
    let robot = Robot::paper();
    let x = Pose::new(0.0, 0.75, 0.0, psi0.to_radians());
    let j = robot.jacobian(&x, &robot.ik(&x).unwrap());
    let kp = Vector4::from(controller::params::KP_SPEC);
    let k = j.transpose() * robot::Matrix4::from_diagonal(&kp) * j;
    1.0 / k.try_inverse().unwrap()[(3, 3)]
}

#[test]
fn psi_stiffness_of_the_loop_collapses_toward_the_singularity() {
    // (psi0 in deg, the spec's figure in N m/rad)
    let spec = [
        (0.0, 118.0),
        (-10.0, 68.0),
        (-20.0, 26.0),
        (-25.0, 11.0),
        (-30.0, 2.0),
    ];
    let mut rows = Vec::new();
    for (psi0, k_spec) in spec {
        let k_analytic = analytic_psi_stiffness(psi0);
        // Push so the deflection stays near 0.1 deg.
        let k_meas = measured_psi_stiffness(psi0, k_spec * 0.1_f64.to_radians());
        rows.push((psi0, k_spec, k_analytic, k_meas));
    }
    for (psi0, k_spec, k_analytic, k_meas) in &rows {
        eprintln!("psi {psi0:>6.1} deg: spec {k_spec:>6.1}  J^T Kp J {k_analytic:>7.2}  loop {k_meas:>7.2} N m/rad");
    }
    for (psi0, k_spec, k_analytic, k_meas) in rows {
        assert!(
            (k_meas - k_analytic).abs() < 0.05 * k_analytic,
            "psi {psi0}: loop {k_meas} vs JᵀKpJ {k_analytic}"
        );
        let tol = (0.15 * k_spec).max(1.0);
        assert!(
            (k_meas - k_spec).abs() < tol,
            "psi {psi0}: loop {k_meas} vs spec {k_spec}"
        );
    }
}

#[test]
fn default_experiment_shows_the_papers_result() {
    // The default plant (drives, friction, sensors with noise) and the
    // default patient: the conventional admittance controller loses control
    // (the platform runs into the Type II singularity), the complemented one
    // keeps it, its true min Omega above Omega_lim / 2.
    let run = |avoidance: bool| {
        let mut c = Params::default();
        c.tunable.avoidance = avoidance;
        common::knee_rotation(KneeRobotParams::default(), LegParams::patient(), c, 60.0)
    };
    let conventional = run(false);
    let complemented = run(true);
    eprintln!("conventional: {conventional:?}\ncomplemented: {complemented:?}");
    assert!(conventional.lost.is_some(), "{conventional:?}");
    assert!(conventional.min_true_omega < 0.1, "{conventional:?}");
    assert!(complemented.lost.is_none(), "{complemented:?}");
    assert!(complemented.min_true_omega > 1.0, "{complemented:?}");
    assert!(complemented.avoidance_periods >= 3, "{complemented:?}");
}

#[test]
fn mannequin_preset_shows_the_phase_one_result() {
    // Phase I: the mannequin leg, twisted once by the experimenter.
    let run = |avoidance: bool| {
        let mut c = Params::default();
        c.tunable.avoidance = avoidance;
        common::knee_rotation(KneeRobotParams::default(), LegParams::mannequin(), c, 30.0)
    };
    let conventional = run(false);
    let complemented = run(true);
    eprintln!("mannequin conventional: {conventional:?}\nmannequin complemented: {complemented:?}");
    assert!(conventional.lost.is_some(), "{conventional:?}");
    assert!(complemented.lost.is_none(), "{complemented:?}");
    assert!(complemented.min_true_omega > 1.0, "{complemented:?}");
}
