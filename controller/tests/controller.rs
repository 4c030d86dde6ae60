//! The cycle as a whole: input rejection, parameter validation, tunable
//! changes, reset, the admittance gate in closed loop, PD+G and volts.

use controller::params::{FORCE_PER_VOLT_SPEC, KD_SPEC, KP_SPEC};
use controller::robot::{Joints, Pose, Robot};
use controller::{Controller, Inputs, ParamError, Params, StepError, Tunable};

const NEUTRAL: [f64; 4] = Pose::NEUTRAL.to_array();

fn inputs_at(robot: &Robot, x: [f64; 4], f_c: [f64; 4]) -> Inputs {
    let q = robot.ik(&Pose::from(x)).unwrap().q;
    Inputs {
        x_r: NEUTRAL,
        f_r: [0.0; 4],
        f_c,
        x_c: x,
        q_c: [q[0], q[1], q[2], q[3]],
    }
}

#[test]
fn non_finite_inputs_are_rejected_by_name_and_outputs_held() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let mut twin = ctl.clone();
    let robot = ctl.robot().clone();
    let good = inputs_at(&robot, NEUTRAL, [1.0, -2.0, 0.1, 3.0]);
    for _ in 0..20 {
        ctl.step(&good).unwrap();
        twin.step(&good).unwrap();
    }
    let held = *ctl.outputs();
    type Case = (&'static str, fn(&mut Inputs));
    let cases: [Case; 6] = [
        ("Mz_c", |i| i.f_c[3] = f64::NAN),
        ("x_r", |i| i.x_r[0] = f64::INFINITY),
        ("Fz_r", |i| i.f_r[1] = f64::NEG_INFINITY),
        ("psi_c", |i| i.x_c[3] = f64::NAN),
        ("q3_c", |i| i.q_c[2] = f64::NAN),
        ("theta_r", |i| i.x_r[2] = f64::NAN),
    ];
    for (name, spoil) in cases {
        let mut bad = good;
        spoil(&mut bad);
        match ctl.step(&bad) {
            Err(StepError::NonFiniteInput { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: expected NonFiniteInput, got {other:?}"),
        }
        assert_eq!(*ctl.outputs(), held, "{name}: outputs held");
    }
    // The rejected cycles left no trace in the state.
    for _ in 0..20 {
        let a = *ctl.step(&good).unwrap();
        let b = *twin.step(&good).unwrap();
        assert_eq!(a, b);
    }
}

#[test]
fn overflowing_results_are_rejected_and_outputs_held() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let robot = ctl.robot().clone();
    let good = inputs_at(&robot, NEUTRAL, [0.0; 4]);
    ctl.step(&good).unwrap();
    let mut huge = good;
    huge.f_c = [1e308, -1e308, 1e308, -1e308];
    // e_F is finite but the admittance state overflows within a few cycles.
    // Each cycle must either complete with finite commands (an X_a without
    // valid kinematics is flagged and q_a held) or be rejected with the
    // previous outputs held unchanged.
    for _ in 0..5 {
        let before = *ctl.outputs();
        match ctl.step(&huge) {
            Ok(out) => {
                assert!(out.u.iter().chain(&out.tau).all(|v| v.is_finite()));
                assert!(out.status.x_a_invalid || out.x_a.iter().all(|v| v.is_finite()));
            }
            Err(StepError::NonFiniteOutput { .. }) => assert_eq!(*ctl.outputs(), before),
            Err(e) => panic!("{e}"),
        }
    }
    // By now X_a has overflowed: the controller must say so, not move.
    let out = *ctl.outputs();
    assert!(
        out.status.x_a_invalid,
        "overflowed X_a not flagged: {:?}",
        out.x_a
    );
    assert!(out.u.iter().all(|v| v.is_finite()));
}

#[test]
fn parameters_are_validated_with_their_names() {
    let bad = |f: fn(&mut Params)| {
        let mut p = Params::default();
        f(&mut p);
        Controller::new(p).unwrap_err()
    };
    assert_eq!(
        bad(|p| p.t_s = 0.0),
        ParamError::NotPositive {
            name: "t_s",
            value: 0.0
        }
    );
    assert!(matches!(
        bad(|p| p.tunable.admittance.k[3] = -1.0),
        ParamError::Negative { name: "k_psi", .. }
    ));
    assert!(matches!(
        bad(|p| p.tunable.admittance.c[1] = f64::NAN),
        ParamError::NotFinite { name: "c_z", .. }
    ));
    assert_eq!(
        bad(|p| {
            p.tunable.admittance.m[2] = 0.0;
            p.tunable.admittance.c[2] = 0.0
        }),
        ParamError::StaticAdmittance { axis: "theta" }
    );
    assert!(matches!(
        bad(|p| p.tunable.v_d = 0.0),
        ParamError::NotPositive { name: "v_d", .. }
    ));
    assert!(matches!(
        bad(|p| p.tunable.omega_lim_deg = 95.0),
        ParamError::OutOfRange {
            name: "Omega_lim",
            ..
        }
    ));
    assert!(matches!(
        bad(|p| p.tunable.kp[1] = -5.0),
        ParamError::Negative { name: "Kp2", .. }
    ));
    assert!(matches!(
        bad(|p| p.tunable.kd[3] = f64::INFINITY),
        ParamError::NotFinite { name: "Kd4", .. }
    ));
    assert!(matches!(
        bad(|p| p.tunable.force_per_volt[0] = 0.0),
        ParamError::NotPositive {
            name: "forcePerVolt1",
            ..
        }
    ));
    assert!(matches!(
        bad(|p| p.tunable.u_max = -1.0),
        ParamError::NotPositive { name: "u_max", .. }
    ));
    assert!(matches!(
        bad(|p| p.tunable.dead_zone[3] = -0.1),
        ParamError::Negative {
            name: "deadZone_Mz",
            ..
        }
    ));
    assert!(matches!(
        bad(|p| p.tunable.derivative_filter_time = -1.0),
        ParamError::Negative {
            name: "derivative_filter_time",
            ..
        }
    ));
    assert!(matches!(
        bad(|p| p.robot.limits.q_max[1] = p.robot.limits.q_min[1]),
        ParamError::InvalidLimits { actuator: 2, .. }
    ));
    // A rejected tunable change leaves the old parameters in place.
    let mut ctl = Controller::new(Params::default()).unwrap();
    let t = Tunable {
        v_d: -1.0,
        ..Tunable::default()
    };
    assert!(ctl.set_tunable(t).is_err());
    assert_eq!(ctl.params().tunable, Tunable::default());
    // First-order axes (m = 0, c > 0) are accepted.
    let mut p = Params::default();
    p.tunable.admittance.m = [0.0; 4];
    assert!(Controller::new(p).is_ok());
}

#[test]
fn defaults_are_the_papers_and_the_specs() {
    let p = Params::default();
    assert_eq!(p.t_s, 0.01);
    assert_eq!(p.tunable.v_d, 0.01);
    assert_eq!(p.tunable.omega_lim_deg, 2.0);
    assert_eq!(p.tunable.admittance.k, [250.0, 500.0, 25.0, 25.0]);
    assert_eq!(p.tunable.admittance.c, [894.0, 894.0, 89.4, 89.4]);
    assert_eq!(p.tunable.admittance.m, [200.0, 200.0, 20.0, 20.0]);
    assert_eq!(p.tunable.kp, [27394.2, 27394.2, 27394.2, 255168.2]);
    assert_eq!(p.tunable.kd, [109.75, 109.75, 109.75, 17927.45]);
    assert_eq!(
        p.tunable.force_per_volt,
        [28.4628, 28.4628, 28.4628, 246.6779]
    );
    assert_eq!(p.tunable.u_max, 9.5);
    assert_eq!(p.tunable.dead_zone, [0.0; 4]);
    assert!(p.tunable.avoidance);
    assert_eq!(p.robot.limits, controller::robot::Limits::PAPER);
}

#[test]
fn reset_returns_to_the_fresh_state() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let fresh = ctl.clone();
    let robot = ctl.robot().clone();
    let push = inputs_at(&robot, NEUTRAL, [0.0, 0.0, 0.0, 20.0]);
    for _ in 0..300 {
        ctl.step(&push).unwrap();
    }
    assert_ne!(ctl.outputs().x_a, NEUTRAL);
    ctl.reset();
    let mut fresh = fresh;
    assert_eq!(ctl.outputs(), fresh.outputs());
    for _ in 0..50 {
        assert_eq!(*ctl.step(&push).unwrap(), *fresh.step(&push).unwrap());
    }
}

#[test]
fn ext_pin_zero_lets_delta_x_decay_smoothly_in_closed_loop() {
    // Perfect tracking X_c = FK(q_d); a constant moment drives psi_a below
    // Omega_lim, ext_pin drops, and DeltaX must then evolve as the model's
    // free response (state times Ad, no input), continuous in value and rate.
    let mut ctl = Controller::new(Params::default()).unwrap();
    let robot = ctl.robot().clone();
    let mut x_c = Pose::from(NEUTRAL);
    let mut q_c = robot.ik(&x_c).unwrap().q;
    let mut prev_state = ctl.admittance().state();
    let mut prev_dx: Vec<[f64; 4]> = vec![];
    let mut gated_cycles = 0;
    let mut pins: Vec<bool> = vec![];
    for _ in 0..600 {
        let out = *ctl
            .step(&Inputs {
                x_r: NEUTRAL,
                f_r: [0.0; 4],
                f_c: [0.0, 0.0, 0.0, 20.0],
                x_c: [x_c[0], x_c[1], x_c[2], x_c[3]],
                q_c: [q_c[0], q_c[1], q_c[2], q_c[3]],
            })
            .unwrap();
        let state = ctl.admittance().state();
        if !out.ext_pin {
            gated_cycles += 1;
            let zoh = ctl.admittance().discretisation();
            for a in 0..4 {
                let want0 = zoh[a].ad[0][0] * prev_state[a][0] + zoh[a].ad[0][1] * prev_state[a][1];
                let want1 = zoh[a].ad[1][0] * prev_state[a][0] + zoh[a].ad[1][1] * prev_state[a][1];
                assert!((state[a][0] - want0).abs() <= 1e-15 + 1e-12 * want0.abs());
                assert!((state[a][1] - want1).abs() <= 1e-15 + 1e-12 * want1.abs());
            }
        }
        prev_dx.push(out.delta_x);
        pins.push(out.ext_pin);
        prev_state = state;
        x_c = robot.fk(&Joints::from(out.q_d), &x_c).unwrap().x;
        q_c = Joints::from(out.q_d);
    }
    assert!(
        gated_cycles > 10,
        "the gate must have been closed for a while"
    );
    // At every switch of the gate (either way), the gate acts on the next
    // sample's DeltaX; its second difference there is bounded by the
    // acceleration change |e_F|/m · t_s² = 20/20 · 1e-4 (with margin), while
    // a jump to zero would be |DeltaX_psi| ~ 0.19 rad: no jump, no kink.
    let mut switches = 0;
    for j in 2..pins.len() - 2 {
        if pins[j] != pins[j - 1] {
            switches += 1;
            for k in [j, j + 1, j + 2] {
                let d2 = prev_dx[k][3] - 2.0 * prev_dx[k - 1][3] + prev_dx[k - 2][3];
                assert!(d2.abs() <= 2.0e-4, "switch at {j}: second difference {d2}");
            }
        }
    }
    assert!(switches >= 1);
}

#[test]
fn pd_g_and_volts_at_rest_hold_gravity() {
    // At rest on the reference, the command is pure gravity compensation
    // tau_g(X_c), and u = tau / (N/V).
    let mut params = Params::default();
    params.tunable.avoidance = false;
    let mut ctl = Controller::new(params).unwrap();
    let robot = ctl.robot().clone();
    let inp = inputs_at(&robot, NEUTRAL, [0.0; 4]);
    let out = *ctl.step(&inp).unwrap();
    let g = robot.gravity_forces(&Pose::from(NEUTRAL)).unwrap();
    for i in 0..4 {
        assert!((out.tau_g[i] - g[i]).abs() < 1e-9);
        assert!(
            (out.tau[i] - g[i]).abs() < 1e-6,
            "tau {i}: {} vs {}",
            out.tau[i],
            g[i]
        );
        assert!((out.u[i] - out.tau[i] / FORCE_PER_VOLT_SPEC[i]).abs() < 1e-12);
    }
    // The spec's check value of tau_g at the neutral pose.
    let spec = [-36.578, -29.916, -24.490, 231.922];
    for i in 0..4 {
        assert!((out.tau_g[i] - spec[i]).abs() < 1e-2);
    }

    // An encoder error of 1 mm on actuator 1 for two cycles: P and D terms.
    let mut inp2 = inp;
    inp2.q_c[0] -= 0.001;
    let out = *ctl.step(&inp2).unwrap();
    let a = (-0.01f64 / 0.002).exp();
    let deriv = (1.0 - a) * 0.001 / 0.01;
    let want = KP_SPEC[0] * 0.001 + KD_SPEC[0] * deriv + g[0];
    assert!((out.tau[0] - want).abs() < 1e-6, "{} vs {want}", out.tau[0]);
    // A 10 mm error saturates limb 1's drive.
    inp2.q_c[0] -= 0.009;
    let out = *ctl.step(&inp2).unwrap();
    assert_eq!(out.u[0], 9.5);
    assert!(out.status.u_saturated);
}

#[test]
fn gravity_falls_back_to_the_last_valid_value_at_det_j_zero() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let robot = ctl.robot().clone();
    // Bisect det J = 0 along psi at [0, 0.75, 0, psi].
    let det = |psi: f64| robot.omega(&Pose::new(0.0, 0.75, 0.0, psi)).unwrap().det_j;
    let (mut lo, mut hi) = ((-33.0f64).to_radians(), (-34.0f64).to_radians());
    assert!(det(lo) * det(hi) < 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(mid) * det(lo) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let singular = [0.0, 0.75, 0.0, lo];
    assert!(robot.gravity_forces(&Pose::from(singular)).is_err());

    let good = inputs_at(&robot, NEUTRAL, [0.0; 4]);
    let before = *ctl.step(&good).unwrap();
    assert!(!before.status.gravity_fallback);
    let mut bad = good;
    bad.x_c = singular;
    let out = *ctl.step(&bad).unwrap();
    assert!(out.status.gravity_fallback);
    assert_eq!(out.tau_g, before.tau_g);
    assert!(out.u.iter().all(|v| v.is_finite()));
}

#[test]
fn unreachable_x_a_holds_q_a_and_gates_the_admittance() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let robot = ctl.robot().clone();
    let good = inputs_at(&robot, NEUTRAL, [0.0; 4]);
    let first = *ctl.step(&good).unwrap();
    // O_m on the base plane with limb 1's platform point on its base point:
    // zero limb length, no inverse kinematics.
    let mut bad = good;
    bad.x_r = [-0.1, 0.0, 0.0, 0.0];
    match robot.ik(&Pose::from(bad.x_r)) {
        Err(_) => {
            let out = *ctl.step(&bad).unwrap();
            assert!(out.status.x_a_invalid);
            assert_eq!(out.q_a, first.q_a);
            assert!(!out.ext_pin);
            assert_eq!(out.min_omega_a, 0.0);
        }
        Ok(_) => panic!("expected a degenerate pose"),
    }
}

#[test]
fn dead_zone_removes_small_wrenches() {
    let mut params = Params::default();
    params.tunable.avoidance = false;
    params.tunable.dead_zone = [1.0, 1.0, 0.1, 0.1];
    let mut ctl = Controller::new(params).unwrap();
    let robot = ctl.robot().clone();
    let inp = inputs_at(&robot, NEUTRAL, [0.9, -0.5, 0.05, -0.09]);
    for _ in 0..100 {
        ctl.step(&inp).unwrap();
    }
    assert_eq!(ctl.outputs().delta_x, [0.0; 4]);
}

#[test]
fn switching_avoidance_off_clears_delta_iota() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let robot = ctl.robot().clone();
    let singular = [0.0, 0.75, 0.0, (-12.0f64).to_radians()];
    let mut inp = inputs_at(&robot, singular, [0.0; 4]);
    inp.x_r = singular;
    let out = *ctl.step(&inp).unwrap();
    assert_ne!(out.d_iota, [0; 4]);
    let mut t = ctl.params().tunable;
    t.avoidance = false;
    ctl.set_tunable(t).unwrap();
    let out = *ctl.step(&inp).unwrap();
    assert_eq!(out.d_iota, [0; 4]);
    assert_eq!(out.q_d, out.q_a);
    assert!(out.ext_pin);
}
