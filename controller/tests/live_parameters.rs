//! Parameters changed between two cycles: the response changes from the
//! next cycle by what the new value implies and nothing else; refused
//! values change nothing.

use controller::robot::Pose;
use controller::{Controller, Inputs, ParamError, Params};

const NEUTRAL: [f64; 4] = Pose::NEUTRAL.to_array();

/// A robot lagging 1 mm behind on every actuator, pushed on every axis.
fn inputs(ctl: &Controller, n: usize) -> Inputs {
    let x_c = [0.002, 0.748, 0.01, -0.02];
    let q = ctl.robot().ik(&Pose::from(x_c)).unwrap().q;
    let push = 5.0 * (n as f64 * 0.01).sin();
    Inputs {
        x_r: NEUTRAL,
        f_r: [0.0; 4],
        f_c: [push, -2.0 * push, 0.1 * push, 0.5 * push],
        x_c,
        q_c: [q[0] - 1e-3, q[1] - 1e-3, q[2] - 1e-3, q[3] - 1e-3],
    }
}

#[test]
fn a_gain_change_acts_from_the_next_cycle_by_exactly_its_term() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let mut twin = ctl.clone();
    let change_at = 150;
    let old_kp = ctl.params().tunable.kp[3];
    let new_kp = 1.5 * old_kp;
    for n in 0..300 {
        if n == change_at {
            let now = ctl.set_parameter("Kp4", &new_kp.to_string()).unwrap();
            assert_eq!(now, new_kp.to_string());
        }
        let inp = inputs(&ctl, n);
        let a = *ctl.step(&inp).unwrap();
        let b = *twin.step(&inp).unwrap();
        // The gain is not in the outer loop: X_a, q_d are untouched.
        assert_eq!(a.x_a, b.x_a);
        assert_eq!(a.q_d, b.q_d);
        if n < change_at {
            assert_eq!(a.tau, b.tau, "cycle {n}");
        } else {
            let e = a.q_d[3] - inp.q_c[3];
            let want = b.tau[3] + (new_kp - old_kp) * e;
            assert!((a.tau[3] - want).abs() < 1e-9 * want.abs(), "cycle {n}");
            assert_eq!(&a.tau[..3], &b.tau[..3]);
        }
    }
}

#[test]
fn an_admittance_change_keeps_x_a_continuous_and_acts_from_the_next_sample() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let mut twin = ctl.clone();
    let change_at = 200;
    for n in 0..400 {
        if n == change_at {
            ctl.set_parameter("k_psi", "60").unwrap();
            ctl.set_parameter("c_x", "400").unwrap();
        }
        let inp = inputs(&ctl, n);
        let a = *ctl.step(&inp).unwrap();
        let b = *twin.step(&inp).unwrap();
        if n <= change_at {
            // DeltaX(t_n) depends on e_F up to t_{n-1} only: the cycle of the
            // change still shows the old model's X_a (no jump).
            assert_eq!(a.x_a, b.x_a, "cycle {n}");
        } else {
            assert_ne!(a.x_a[3], b.x_a[3], "cycle {n}: the new k_psi acts");
            assert_ne!(a.x_a[0], b.x_a[0], "cycle {n}: the new c_x acts");
            if n == change_at + 1 {
                // One sample of the new model from the same state: about
                // (Δk · DeltaX / m) t_s² / 2, the new stiffness's pull over
                // that sample, not a jump.
                let d = (a.x_a[3] - b.x_a[3]).abs();
                let pull = (60.0 - 25.0) * b.delta_x[3].abs() / 20.0 * 0.01f64.powi(2);
                assert!(
                    d > 0.0 && d < pull,
                    "cycle {n}: psi_a differs by {d} (bound {pull})"
                );
            }
        }
    }
}

#[test]
fn refused_changes_name_the_parameter_and_keep_the_old_value() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let before = ctl.params().clone();
    let cases: [(&str, &str); 9] = [
        ("wrench_cutoff_Fz", "-2"),
        ("wrench_cutoff_My", "NaN"),
        ("ee_mass", "-1"),
        ("ft_pitch", "NaN"),
        ("ft_origin_x", "12"),
        ("wrench_limit_moment", "-0.1"),
        ("Omega_lim", "120"),
        ("anti_chatter_band", "0"),
        ("v_d", "0"),
    ];
    for (name, text) in cases {
        let err = ctl.set_parameter(name, text).unwrap_err();
        assert!(err.to_string().contains(name), "{name} = {text}: {err}");
        assert_eq!(ctl.params(), &before, "{name}: nothing changed");
    }
    assert_eq!(
        ctl.set_parameter("selected_axes", "x,roll"),
        Err(ParamError::UnknownAxis {
            name: "roll".into()
        })
    );
    assert_eq!(
        ctl.set_parameter("t_s", "0.005"),
        Err(ParamError::Structural { name: "t_s" })
    );
    assert_eq!(
        ctl.set_parameter("R1", "0.4"),
        Err(ParamError::Structural { name: "R1" })
    );
    assert!(matches!(
        ctl.set_parameter("Kq1", "1"),
        Err(ParamError::UnknownParameter { .. })
    ));
    assert_eq!(ctl.params(), &before);
    // Still usable, and a good change is taken.
    ctl.step(&inputs(&ctl, 0)).unwrap();
    assert_eq!(
        ctl.set_parameter("selected_axes", "z psi").unwrap(),
        "z,psi"
    );
    assert_eq!(
        ctl.params().tunable.selected_axes,
        [false, true, false, true]
    );
    assert_eq!(
        ctl.set_parameter("anti_chatter", "hysteresis").unwrap(),
        "hysteresis"
    );
}
