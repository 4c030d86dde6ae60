//! The wrench conditioning through `Controller::step`: the low-pass filter
//! against the continuous response, deselected axes, the end effector's
//! weight at several poses, the tare, the saturation; and the outputs of
//! `prime` at initialization.

use controller::robot::{rotation, Matrix3, Pose, Vector3, GRAVITY};
use controller::{Controller, EndEffector, Inputs, Params, Tunable};

const NEUTRAL: [f64; 4] = Pose::NEUTRAL.to_array();
const T_S: f64 = 0.01;

fn inputs(ctl: &Controller, x_c: [f64; 4], f_c: [f64; 4]) -> Inputs {
    let q = ctl.robot().ik(&Pose::from(x_c)).unwrap().q;
    Inputs {
        x_r: NEUTRAL,
        f_r: [0.0; 4],
        f_c,
        x_c,
        q_c: [q[0], q[1], q[2], q[3]],
    }
}

fn with(tunable: impl FnOnce(&mut Tunable)) -> Controller {
    let mut p = Params::default();
    tunable(&mut p.tunable);
    Controller::new(p).unwrap()
}

#[test]
fn lowpass_step_response_is_the_continuous_one() {
    let cutoff = [3.0, 0.7, 12.0, 25.0];
    let mut ctl = with(|t| t.wrench.cutoff_hz = cutoff);
    let step_at = 20;
    let amplitude = [5.0, -40.0, 0.8, -9.0];
    let mut worst = 0.0f64;
    for n in 0..400 {
        let f = if n >= step_at { amplitude } else { [0.0; 4] };
        let out = *ctl.step(&inputs(&ctl, NEUTRAL, f)).unwrap();
        for i in 0..4 {
            // The filter's output at t_n is the continuous response at
            // t_n + t_s to the reading held from t_n (ZOH).
            let w = 2.0 * std::f64::consts::PI * cutoff[i];
            let want = if n >= step_at {
                let tau = (n - step_at) as f64 * T_S + T_S;
                amplitude[i] * (1.0 - (-w * tau).exp())
            } else {
                0.0
            };
            let err = (out.f_conditioned[i] - want).abs();
            if want != 0.0 {
                worst = worst.max(err / want.abs());
            } else {
                assert_eq!(out.f_conditioned[i], 0.0);
            }
        }
    }
    assert!(worst < 1e-9, "worst relative error {worst:e}");
}

#[test]
fn lowpass_sine_response_is_the_continuous_one() {
    // A 1.5 Hz sine sampled at 100 Hz and held: the continuous filter's
    // response is the superposition of the held steps' responses.
    let cutoff = 2.0;
    let f_sine = 1.5;
    let mut ctl = with(|t| t.wrench.cutoff_hz = [cutoff; 4]);
    let w = 2.0 * std::f64::consts::PI * cutoff;
    let u = |n: usize| 30.0 * (2.0 * std::f64::consts::PI * f_sine * n as f64 * T_S).sin();
    let n_cycles = 600;
    let mut got = Vec::new();
    for n in 0..n_cycles {
        let out = ctl
            .step(&inputs(&ctl, NEUTRAL, [u(n), 0.0, 0.0, 0.0]))
            .unwrap();
        got.push(out.f_conditioned[0]);
    }
    let mut worst = 0.0f64;
    let mut peak = 0.0f64;
    for (n, y) in got.iter().enumerate() {
        let t = n as f64 * T_S + T_S;
        // u_0 = 0: the filter starts at rest on its first reading.
        let want: f64 = (1..=n)
            .map(|k| (u(k) - u(k - 1)) * (1.0 - (-w * (t - k as f64 * T_S)).exp()))
            .sum();
        worst = worst.max((y - want).abs());
        peak = peak.max(want.abs());
    }
    assert!(peak > 10.0, "the response has an amplitude ({peak})");
    assert!(
        worst / peak < 1e-9,
        "worst error {worst:e} relative to the amplitude {peak}"
    );
}

#[test]
fn cutoff_zero_passes_the_reading_and_a_live_cutoff_change_is_continuous() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let f = [1.25, -3.5, 0.125, 7.0];
    let out = ctl.step(&inputs(&ctl, NEUTRAL, f)).unwrap();
    assert_eq!(out.f_conditioned, f);
    // Off -> 5 Hz while the reading steps: the filter starts from the
    // reading it tracked while off (no jump back to zero).
    ctl.set_parameter("wrench_cutoff_Mz", "5").unwrap();
    let g = [1.25, -3.5, 0.125, 17.0];
    let out = *ctl.step(&inputs(&ctl, NEUTRAL, g)).unwrap();
    let a = (-2.0 * std::f64::consts::PI * 5.0 * T_S).exp();
    assert!((out.f_conditioned[3] - (a * 7.0 + (1.0 - a) * 17.0)).abs() < 1e-12);
    assert_eq!(&out.f_conditioned[..3], &g[..3]);
}

#[test]
fn a_deselected_axis_never_moves() {
    let mut ctl = with(|t| t.selected_axes = [false, true, false, true]);
    let push = [-30.0, 20.0, 4.0, 6.0];
    for n in 0..3000 {
        // The measured pose follows X_a, as a tracking robot would.
        let x_c = if n == 0 { NEUTRAL } else { ctl.outputs().x_a };
        let out = *ctl.step(&inputs(&ctl, x_c, push)).unwrap();
        assert_eq!(out.x_a[0], NEUTRAL[0], "cycle {n}: x moved");
        assert_eq!(out.x_a[2], NEUTRAL[2], "cycle {n}: theta moved");
        assert_eq!(out.delta_x[0], 0.0);
        assert_eq!(out.delta_x[2], 0.0);
    }
    let out = ctl.outputs();
    assert!((out.x_a[1] - NEUTRAL[1]).abs() > 1e-3, "z yields");
    assert!((out.x_a[3] - NEUTRAL[3]).abs() > 1e-3, "psi yields");
    assert_eq!(
        ctl.params().tunable.value_text("selected_axes").unwrap(),
        "z,psi"
    );
}

#[test]
fn deselecting_a_deflected_axis_returns_it_without_a_jump() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let push = [0.0, 0.0, 0.0, -4.0];
    for _ in 0..300 {
        ctl.step(&inputs(&ctl, NEUTRAL, push)).unwrap();
    }
    let before = ctl.outputs().x_a[3];
    assert!(before > 0.01);
    ctl.set_parameter("selected_psi", "false").unwrap();
    let mut prev = before;
    let mut largest_move = 0.0f64;
    for _ in 0..6000 {
        let x = ctl.step(&inputs(&ctl, NEUTRAL, push)).unwrap().x_a[3];
        largest_move = largest_move.max((x - prev).abs());
        prev = x;
    }
    // The free response of Table 1's psi axis: at most ~1 mrad per cycle,
    // back to X_r within 60 s.
    assert!(largest_move < 2e-3, "largest move per cycle {largest_move}");
    assert!(prev.abs() < 1e-3 * before, "psi_a = {prev} after 60 s");
}

/// The support wrench of a mass `m` at `c_platform` (platform frame), as
/// generalised forces: the weight `(0, 0, -m g)` at `r = R c` from `O_m`,
/// projected on the axes of `x, z` and the rotation axes of `theta` (`Y_f`)
/// and `psi` (`Z_m = R e_z`), with the sign of a support (`F_c` is what the
/// platform applies).
fn plate_reading(m: f64, c_platform: [f64; 3], theta: f64, psi: f64) -> [f64; 4] {
    let r = rotation(theta, psi);
    let c = Vector3::from(c_platform);
    let arm = r * c;
    let weight = Vector3::new(0.0, 0.0, -m * GRAVITY);
    let moment = arm.cross(&weight);
    let y_f = Vector3::new(0.0, 1.0, 0.0);
    let z_m = r * Vector3::new(0.0, 0.0, 1.0);
    [-weight[0], -weight[2], -moment.dot(&y_f), -moment.dot(&z_m)]
}

/// `Rz(yaw) Ry(pitch) Rx(roll)` by multiplying the three elementary rotations.
fn rpy(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

#[test]
fn a_plate_of_known_mass_is_removed_at_every_pose() {
    let ee = EndEffector {
        mass: 2.7,
        com: [0.03, -0.02, 0.085],
        sensor_origin: [0.05, 0.01, 0.04],
        sensor_rpy: [0.2, -0.35, 1.1],
    };
    let c_platform = {
        let c = rpy(ee.sensor_rpy[0], ee.sensor_rpy[1], ee.sensor_rpy[2]) * Vector3::from(ee.com);
        [
            ee.sensor_origin[0] + c[0],
            ee.sensor_origin[1] + c[1],
            ee.sensor_origin[2] + c[2],
        ]
    };
    let poses: [[f64; 4]; 6] = [
        NEUTRAL,
        [0.02, 0.76, 0.25, 0.0],
        [-0.03, 0.72, -0.3, 0.2],
        [0.0, 0.75, 0.1, -0.45],
        [0.04, 0.78, -0.2, -0.3],
        [0.0, 0.7, 0.4, 0.5],
    ];
    let mut readings = Vec::new();
    for x in poses {
        let mut ctl = with(|t| t.wrench.end_effector = ee);
        let reading = plate_reading(ee.mass, c_platform, x[2], x[3]);
        let out = ctl.step(&inputs(&ctl, x, reading)).unwrap();
        let scale = ee.mass * GRAVITY;
        for i in 0..4 {
            assert!(
                out.f_conditioned[i].abs() < 1e-9 * scale,
                "pose {x:?}: component {i} left {:e}",
                out.f_conditioned[i]
            );
        }
        readings.push(reading);
    }
    // The weight's moments change with the pose: the compensation is not a
    // constant offset.
    assert!((readings[1][2] - readings[2][2]).abs() > 0.1);
    assert!((readings[3][3] - readings[5][3]).abs() > 0.05);
}

#[test]
fn the_tare_zeroes_its_cycle_and_keeps_the_offset_until_reset() {
    let mut ctl = with(|t| t.wrench.bias = [0.5, 0.0, 0.0, -0.25]);
    let resting = [3.0, -2.0, 0.5, 1.0];
    let out = ctl.step(&inputs(&ctl, NEUTRAL, resting)).unwrap();
    assert_eq!(out.f_conditioned, [2.5, -2.0, 0.5, 1.25]);
    ctl.tare();
    let out = *ctl.step(&inputs(&ctl, NEUTRAL, resting)).unwrap();
    assert!(out.status.tared);
    assert_eq!(out.f_conditioned, [0.0; 4]);
    let pushed = [3.0, -2.0, 0.5, 4.0];
    let out = *ctl.step(&inputs(&ctl, NEUTRAL, pushed)).unwrap();
    assert!(!out.status.tared);
    assert_eq!(out.f_conditioned, [0.0, 0.0, 0.0, 3.0]);
    ctl.reset();
    let out = ctl.step(&inputs(&ctl, NEUTRAL, pushed)).unwrap();
    assert_eq!(out.f_conditioned, [2.5, -2.0, 0.5, 4.25]);
}

#[test]
fn beyond_the_wrench_limit_the_admittance_holds() {
    let mut ctl = with(|t| {
        t.wrench.force_limit = 25.0;
        t.wrench.moment_limit = 8.0;
    });
    let moderate = [-10.0, 5.0, 0.0, 2.0];
    for _ in 0..100 {
        let out = ctl.step(&inputs(&ctl, NEUTRAL, moderate)).unwrap();
        assert!(!out.status.wrench_saturated);
    }
    let moving = ctl.outputs().delta_x;
    assert!(moving[0] > 1e-4);
    // |(Fx, Fz)| = 30 N > 25 N: held from the next sample on.
    let strong = [-30.0, 0.0, 0.0, 2.0];
    let first = *ctl.step(&inputs(&ctl, NEUTRAL, strong)).unwrap();
    assert!(first.status.wrench_saturated);
    for _ in 0..50 {
        let out = ctl.step(&inputs(&ctl, NEUTRAL, strong)).unwrap();
        assert!(out.status.wrench_saturated);
        assert_eq!(out.delta_x, first.delta_x.map(|v| v), "held");
    }
    // The moment limit acts on |(My, Mz)|.
    let twisting = [-10.0, 5.0, 6.0, 6.0];
    assert!(
        ctl.step(&inputs(&ctl, NEUTRAL, twisting))
            .unwrap()
            .status
            .wrench_saturated
    );
    // Back under both limits: integrating again.
    ctl.step(&inputs(&ctl, NEUTRAL, moderate)).unwrap();
    let out = ctl.step(&inputs(&ctl, NEUTRAL, moderate)).unwrap();
    assert!(!out.status.wrench_saturated);
    assert_ne!(out.delta_x, first.delta_x);
}

#[test]
fn prime_shows_the_first_cycle_without_committing_it() {
    let mut ctl = Controller::new(Params::default()).unwrap();
    let mut twin = ctl.clone();
    let x_c = [0.01, 0.76, 0.05, -0.1];
    let start = inputs(&ctl, x_c, [1.0, -2.0, 0.2, 3.0]);
    let primed = *ctl.prime(&start).unwrap();
    // A real controller state: X_a = X_r + 0, q_a = IK(X_a), Omega of X_c,
    // PD+G from the measured lengths.
    assert_eq!(primed.x_a, NEUTRAL);
    let q_a = ctl.robot().ik(&Pose::from(NEUTRAL)).unwrap().q;
    for i in 0..4 {
        assert_eq!(primed.q_a[i], q_a[i]);
    }
    let omega_c = ctl.robot().omega(&Pose::from(x_c)).unwrap();
    assert_eq!(primed.min_omega_c, omega_c.min);
    assert!(primed.min_omega_a > 2.0 && primed.ext_pin);
    assert!(primed.tau.iter().all(|t| t.abs() > 0.0));
    assert_eq!(primed.cycle, 1);
    // Stepping with the same inputs gives the same outputs, and the state
    // was not advanced: the controller and a twin that was never primed
    // agree from then on.
    assert_eq!(*ctl.step(&start).unwrap(), primed);
    assert_eq!(*twin.step(&start).unwrap(), primed);
    for _ in 0..50 {
        assert_eq!(ctl.step(&start).unwrap(), twin.step(&start).unwrap());
    }
}
