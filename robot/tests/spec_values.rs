//! The spec's check values (paper configuration), its geometry files and
//! the limit checks.

use robot::{KinematicsError, LimitViolation, Pose, RParam, Robot, M_PA};

fn deg(v: f64) -> f64 {
    v.to_radians()
}

struct Check {
    x: Pose,
    q: [f64; 4],
    omega: [f64; 6],
    det_j: f64,
}

fn checks() -> [Check; 3] {
    [
        Check {
            x: Pose::NEUTRAL,
            q: [0.756637, 0.801115, 0.795299, 0.750000],
            omega: [21.262, 39.323, 17.699, 18.061, 3.564, 21.624],
            det_j: 0.007569,
        },
        Check {
            x: Pose::new(0.05, 0.75, 0.1, 0.1),
            q: [0.784981, 0.789418, 0.797818, 0.751665],
            omega: [25.048, 42.937, 20.364, 17.888, 4.685, 22.573],
            det_j: 0.009399,
        },
        Check {
            x: Pose::new(0.0, 0.75, 0.0, deg(-10.0)),
            q: [0.757841, 0.789728, 0.784452, 0.750000],
            omega: [15.485, 33.764, 13.420, 18.279, 2.064, 20.343],
            det_j: 0.004966,
        },
    ]
}

/// The spec prints 6 decimals for lengths and det J, 3 for Omega: agreement
/// is to half a unit of the last printed digit.
#[test]
fn q_ind_omega_and_det_j_match_the_spec() {
    let r = Robot::paper();
    for c in checks() {
        let ik = r.ik(&c.x).unwrap();
        for k in 0..4 {
            assert!(
                (ik.q[k] - c.q[k]).abs() <= 5e-7,
                "{:?}: q[{k}] = {}",
                c.x,
                ik.q[k]
            );
        }
        let rep = r.omega(&c.x).unwrap();
        for k in 0..6 {
            assert!(
                (rep.omega[k] - c.omega[k]).abs() <= 5e-4,
                "{:?}: Omega[{k}] = {}",
                c.x,
                rep.omega[k]
            );
        }
        assert!(
            (rep.det_j - c.det_j).abs() <= 5e-7,
            "{:?}: det J = {}",
            c.x,
            rep.det_j
        );
        // Omega_24 is the minimum in all three, as the spec notes.
        assert_eq!(rep.min_pair, 5);
        assert_eq!(M_PA[rep.min_pair - 1], [2, 4]);
        assert_eq!(rep.min, rep.omega[4]);
        // The null-space definition agrees with the adjugate method.
        let ns = r.omega_null_space(&c.x).unwrap();
        for k in 0..6 {
            assert!((ns[k] - rep.omega[k]).abs() < 1e-6);
        }
        assert!((rep.det_j - r.jacobian(&c.x, &ik).determinant()).abs() < 1e-15);
    }
}

#[test]
fn passive_joints_at_neutral_match_the_spec() {
    let r = Robot::paper();
    let ik = r.ik(&Pose::NEUTRAL).unwrap();
    let want = [82.405, 90.000, 107.081, 101.651, 76.996, 104.565, 0.0];
    for (k, (got, want)) in ik.passive.to_array().iter().zip(want).enumerate() {
        assert!(
            (got.to_degrees() - want).abs() <= 5e-4,
            "passive[{k}] = {} deg",
            got.to_degrees()
        );
    }
    // z_l2 is consistent with the passive angles.
    let p = ik.passive.to_array();
    for l in 0..3 {
        let (q1, q2) = (p[2 * l], p[2 * l + 1]);
        let z = robot::Vector3::new(q1.cos() * q2.sin(), -q2.cos(), q1.sin() * q2.sin());
        assert!((z - ik.z[l]).norm() < 1e-14);
    }
}

#[test]
fn gravity_compensation_matches_the_spec() {
    let r = Robot::paper();
    let tau = r.gravity_forces(&Pose::NEUTRAL).unwrap();
    let want = [-36.578, -29.916, -24.490, 231.922];
    for k in 0..4 {
        assert!((tau[k] - want[k]).abs() <= 5e-4, "tau_g[{k}] = {}", tau[k]);
    }
}

#[test]
fn shipped_geometry_files_equal_the_constants() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("geometries");
    let paper = Robot::from_toml_file(&dir.join("paper.toml")).unwrap();
    let earlier = Robot::from_toml_file(&dir.join("earlier.toml")).unwrap();
    let close = |a: &RParam, b: &RParam| {
        let fa = [
            a.r1, a.r2, a.r3, a.d_s, a.beta_fd, a.beta_fi, a.rm1, a.rm2, a.rm3, a.beta_md,
            a.beta_mi,
        ];
        let fb = [
            b.r1, b.r2, b.r3, b.d_s, b.beta_fd, b.beta_fi, b.rm1, b.rm2, b.rm3, b.beta_md,
            b.beta_mi,
        ];
        fa.iter().zip(fb).all(|(x, y)| (x - y).abs() < 1e-15)
    };
    assert!(close(&paper.geometry, &RParam::PAPER));
    assert!(close(&earlier.geometry, &RParam::EARLIER));
    for k in 0..4 {
        assert!((paper.limits.q_max[k] - robot::Limits::PAPER.q_max[k]).abs() < 1e-12);
        assert_eq!(earlier.limits.q_min[k], robot::Limits::PAPER.q_min[k]);
    }
    assert!((paper.limits.spherical_max - deg(38.0)).abs() < 1e-15);
    assert_eq!(Robot::default(), Robot::paper());
}

#[test]
fn bad_geometry_is_rejected_with_the_field_named() {
    let base = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("geometries/earlier.toml"),
    )
    .unwrap();
    let e = Robot::from_toml_str(&base.replace("R2 = 0.4", "R2 = -0.4")).unwrap_err();
    assert!(e.to_string().contains("R2"), "{e}");
    let e = Robot::from_toml_str(&base.replace("Rm3 = 0.3\n", "")).unwrap_err();
    assert!(e.to_string().contains("Rm3"), "{e}");
    let e = Robot::from_toml_str(&format!("{base}\nbogus = 1\n")).unwrap_err();
    assert!(e.to_string().contains("bogus"), "{e}");
    let e = Robot::from_toml_str(&format!(
        "{base}\nq_min = [0.6, 0.6, 0.6, 0.5]\nq_max = [0.9, 0.5, 0.9, 0.8]\n"
    ))
    .unwrap_err();
    assert!(e.to_string().contains("q_max"), "{e}");
    let e =
        Robot::from_toml_str(&base.replace("beta_MI = 90.0", "beta_MI = \"ninety\"")).unwrap_err();
    assert!(
        e.to_string().contains("beta_MI") || e.to_string().contains("ninety"),
        "{e}"
    );
    let e = Robot::from_toml_file(std::path::Path::new("/nonexistent/geometry.toml")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/geometry.toml"), "{e}");
    let ok = Robot::from_toml_str(&format!(
        "{base}\nq_min = [0.6, 0.6, 0.6, 0.5]\nspherical_max = 40.0\n"
    ))
    .unwrap();
    assert!((ok.limits.q_max[1] - 0.88).abs() < 1e-12);
    assert!((ok.limits.spherical_max - deg(40.0)).abs() < 1e-15);
}

#[test]
fn limit_check_names_the_violated_limit() {
    let r = Robot::paper();
    let check = |x: Pose| r.check_limits(&x, &r.ik(&x).unwrap());
    assert_eq!(check(Pose::NEUTRAL), Ok(()));
    match check(Pose::new(0.0, 0.55, 0.0, 0.0)) {
        Err(LimitViolation::ActuatorMin { actuator, .. }) => assert_eq!(actuator, 1),
        other => panic!("{other:?}"),
    }
    match check(Pose::new(0.0, 0.95, 0.0, 0.0)) {
        Err(LimitViolation::ActuatorMax { actuator, q, max }) => {
            assert!(q > max);
            assert!((1..=4).contains(&actuator));
        }
        other => panic!("{other:?}"),
    }
    // A strong tilt drives a spherical joint past 38 degrees before any actuator limit.
    let mut found = false;
    for t in 0..60 {
        let x = Pose::new(0.0, 0.75, deg(t as f64), 0.0);
        match check(x) {
            Ok(()) => continue,
            Err(LimitViolation::Spherical { limb, angle, max }) => {
                assert!((1..=3).contains(&limb) && angle >= max);
                found = true;
            }
            Err(_) => {}
        }
        break;
    }
    assert!(found, "no spherical violation found on the theta sweep");
    // Universal joint |theta + q41| with the joint limit lowered to make it reachable.
    let mut low = r.clone();
    low.limits.universal_max = deg(5.0);
    let x = Pose::new(-0.1, 0.75, 0.0, 0.0);
    match low.check_limits(&x, &low.ik(&x).unwrap()) {
        Err(LimitViolation::Universal { angle, max }) => {
            assert!(angle > max);
            let msg = LimitViolation::Universal { angle, max }.to_string();
            assert!(msg.contains("universal"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_input_is_an_error_not_a_nan() {
    let r = Robot::paper();
    let nan = Pose::new(f64::NAN, 0.75, 0.0, 0.0);
    assert_eq!(r.ik(&nan).unwrap_err(), KinematicsError::NonFinite);
    assert_eq!(r.omega(&nan).unwrap_err(), KinematicsError::NonFinite);
    assert_eq!(
        r.gravity_forces(&nan).unwrap_err(),
        KinematicsError::NonFinite
    );
    assert!(r.dynamics(&nan, &Pose::zeros()).is_err());
    assert!(r
        .dynamics(&Pose::NEUTRAL, &Pose::new(0.0, f64::INFINITY, 0.0, 0.0))
        .is_err());
    let q = r.ik(&Pose::NEUTRAL).unwrap().q;
    assert_eq!(r.fk(&q, &nan).unwrap_err(), KinematicsError::NonFinite);
}

#[test]
fn unreachable_q_fails_cleanly() {
    let r = Robot::paper();
    let guess = Pose::NEUTRAL;
    // Leg lengths no platform can take: limb 1 far longer than the others allow.
    let q = robot::Joints::new(2.5, 0.70, 0.70, 0.75);
    match r.fk(&q, &guess) {
        Err(KinematicsError::FkNotConverged {
            iterations,
            residual,
        }) => {
            assert!(iterations <= robot::FK_MAX_ITERATIONS);
            assert!(residual.is_finite() && residual > robot::FK_TOLERANCE);
        }
        Err(KinematicsError::Singular) | Err(KinematicsError::Degenerate) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn fk_converges_from_a_guess_1cm_2deg_away() {
    let r = Robot::paper();
    let x = Pose::new(0.0, 0.75, 0.0, deg(-20.0));
    let q = r.ik(&x).unwrap().q;
    let sol = r
        .fk(&q, &(x + Pose::new(0.01, -0.01, deg(2.0), deg(-2.0))))
        .unwrap();
    assert!((sol.x - x).amax() < 1e-9, "{:?}", sol.x - x);
    assert!(sol.iterations >= 2 && sol.iterations <= robot::FK_MAX_ITERATIONS);
}

#[test]
fn huge_finite_input_is_rejected_not_propagated_as_nan() {
    let r = Robot::paper();
    let x = Pose::new(1e300, 1e300, 0.0, 0.0);
    assert_eq!(r.ik(&x).unwrap_err(), KinematicsError::Degenerate);
    assert!(r.dynamics(&x, &Pose::zeros()).is_err());
    assert!(r.gravity_forces(&x).is_err());
    let x0 = Pose::NEUTRAL;
    assert_eq!(
        r.dynamics(&x0, &Pose::new(0.0, 0.0, 1e200, 1e200))
            .unwrap_err(),
        KinematicsError::NonFinite
    );
    let q = robot::Joints::new(1e300, 0.7, 0.7, 0.75);
    assert!(r.fk(&q, &Pose::NEUTRAL).is_err());
}
