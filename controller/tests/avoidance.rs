//! The second layer in a kinematic "perfect tracking" loop: the robot's pose
//! is `X_c = FK(q_d)` (from the previous pose), the encoders read `q_c = q_d`.

use controller::robot::{Joints, Pose, Robot, M_PA};
use controller::{Branch, Controller, Inputs, Outputs, Params, M_AV};

const NEUTRAL: [f64; 4] = Pose::NEUTRAL.to_array();

struct Loop {
    ctl: Controller,
    robot: Robot,
    x_c: Pose,
    q_c: [f64; 4],
}

impl Loop {
    fn new(params: Params, start: [f64; 4]) -> Loop {
        let ctl = Controller::new(params).unwrap();
        let robot = ctl.robot().clone();
        let x_c = Pose::from(start);
        let q = robot.ik(&x_c).unwrap().q;
        Loop {
            ctl,
            robot,
            x_c,
            q_c: [q[0], q[1], q[2], q[3]],
        }
    }

    /// One cycle with reference `x_r` and measured wrench `f_c`; then the
    /// "robot" moves exactly to q_d.
    fn cycle(&mut self, x_r: [f64; 4], f_c: [f64; 4]) -> Outputs {
        let inputs = Inputs {
            x_r,
            f_r: [0.0; 4],
            f_c,
            x_c: [self.x_c[0], self.x_c[1], self.x_c[2], self.x_c[3]],
            q_c: self.q_c,
        };
        let out = *self.ctl.step(&inputs).unwrap();
        let q_d = Joints::from(out.q_d);
        self.x_c = self
            .robot
            .fk(&q_d, &self.x_c)
            .expect("perfect tracking: FK(q_d)")
            .x;
        self.q_c = out.q_d;
        out
    }
}

fn det_j(robot: &Robot, x: &Pose) -> f64 {
    robot.omega(x).unwrap().det_j
}

fn assert_inside_limits(robot: &Robot, q: &[f64; 4], n: usize) {
    for i in 0..4 {
        assert!(
            robot.limits.q_min[i] < q[i] && q[i] < robot.limits.q_max[i],
            "cycle {n}: q_d{} = {} outside the limits",
            i + 1,
            q[i]
        );
    }
}

/// The patient pushes toward internal rotation (negative psi) with a
/// constant moment: `Mz_c > 0` is the platform's reaction, so
/// `e_F = -Mz_c < 0` drives `psi_a` toward the singularity near -33.5 deg.
const PUSH: [f64; 4] = [0.0, 0.0, 0.0, 20.0];

#[test]
fn avoiding_moves_exactly_the_min_pair_rows_one_unit_per_cycle() {
    let mut lp = Loop::new(Params::default(), NEUTRAL);
    let det0 = det_j(&lp.robot, &lp.x_c);
    let mut prev = [0i32; 4];
    let (mut avoiding, mut returning) = (0, 0);
    for n in 0..1500 {
        let min_c_before = lp.ctl.outputs().min_omega_c;
        let out = lp.cycle(NEUTRAL, PUSH);
        let diff: Vec<i32> = (0..4).map(|i| out.d_iota[i] - prev[i]).collect();
        match out.avoidance.branch {
            Branch::Avoiding => {
                avoiding += 1;
                assert!(
                    out.min_omega_c < 2.0,
                    "avoiding needs minOmega_c < Omega_lim"
                );
                let pair = M_PA[out.min_pair_c as usize - 1];
                assert_eq!(out.avoidance.pair, Some(pair));
                let k = out.avoidance.chosen.expect("a feasible move exists here");
                for i in 0..4 {
                    if i + 1 == pair[0] {
                        assert_eq!(diff[i], M_AV[k][0], "cycle {n}");
                    } else if i + 1 == pair[1] {
                        assert_eq!(diff[i], M_AV[k][1], "cycle {n}");
                    } else {
                        assert_eq!(
                            diff[i],
                            0,
                            "cycle {n}: row {} outside the pair changed",
                            i + 1
                        );
                    }
                    assert!(diff[i].abs() <= 1);
                }
                let _ = min_c_before;
            }
            Branch::Returning => {
                returning += 1;
                let pair = out.avoidance.pair.unwrap();
                for i in 0..4 {
                    assert!(diff[i].abs() <= 1);
                    if i + 1 != pair[0] && i + 1 != pair[1] {
                        assert_eq!(diff[i], 0);
                    }
                }
                let s = |d: &[i32; 4]| d[pair[0] - 1].abs() + d[pair[1] - 1].abs();
                if out.avoidance.chosen.is_some() {
                    assert!(
                        s(&out.d_iota) < s(&prev),
                        "returning reduces |Δι| of the pair"
                    );
                }
            }
            _ => assert!(
                diff.iter().all(|&d| d == 0),
                "cycle {n}: Δι changed outside a branch"
            ),
        }
        assert_inside_limits(&lp.robot, &out.q_d, n);
        // Algorithm 1's output, eq. (15).
        for i in 0..4 {
            let want = out.q_a[i] + 0.01 * 0.01 * out.d_iota[i] as f64;
            assert!((out.q_d[i] - want).abs() < 1e-15, "eq. 15");
        }
        // ext_pin as published: gated by minOmega_a only.
        assert_eq!(out.ext_pin, out.min_omega_a > 2.0);
        // The platform never crosses the Type II singularity.
        assert!(
            det_j(&lp.robot, &lp.x_c) * det0 > 0.0,
            "cycle {n}: det J changed sign"
        );
        prev = out.d_iota;
    }
    assert!(
        avoiding > 0 && returning > 0,
        "the push must trigger both branches"
    );
    // In this geometry Omega_24 (pair row 5) is the responsible pair, as in
    // the paper's experiment.
    assert_eq!(lp.ctl.outputs().min_pair_c, 5);
}

#[test]
fn avoidance_raises_min_omega_c_then_returns_delta_iota_to_zero() {
    // X_r held at psi = -12 deg where minOmega < 2 deg, no force: X_a stays
    // singular by the index, ext_pin = 0, and the avoidance must lift X_c.
    let singular_ref = [0.0, 0.75, 0.0, (-12.0f64).to_radians()];
    let mut lp = Loop::new(Params::default(), singular_ref);
    let start = lp.robot.omega(&lp.x_c).unwrap().min;
    assert!(start < 2.0);
    let mut history = vec![start];
    let mut reached = None;
    for n in 0..400 {
        let out = lp.cycle(singular_ref, [0.0; 4]);
        assert!(!out.ext_pin);
        assert_inside_limits(&lp.robot, &out.q_d, n);
        let now = lp.robot.omega(&lp.x_c).unwrap().min;
        if reached.is_none() {
            assert_eq!(out.avoidance.branch, Branch::Avoiding, "cycle {n}");
            // Only rows 2 and 4 (pair Omega_24) ever move.
            assert_eq!(out.d_iota[0], 0);
            assert_eq!(out.d_iota[2], 0);
            assert!(out.d_iota[1].abs() + out.d_iota[3].abs() <= 2 * (n as i32 + 1));
            if now >= 2.0 {
                reached = Some(n);
            }
        } else {
            // X_c non-singular, X_a singular: neither branch, Δι held.
            assert!(matches!(
                out.avoidance.branch,
                Branch::Idle | Branch::Avoiding
            ));
        }
        history.push(now);
    }
    let n_reach = reached.expect("min Omega_c reaches Omega_lim");
    // Raised over the cycles: every avoiding cycle ended higher than the
    // starting index, and the final index is above the limit.
    assert!(history[1..=n_reach + 1].iter().all(|&w| w > start));
    assert!(
        history.last().unwrap() >= &(2.0 - 0.05),
        "stays near or above Omega_lim"
    );
    let held = lp.ctl.outputs().d_iota;
    assert_ne!(held, [0; 4]);

    // Now the reference moves back to the neutral pose (0.05 deg per cycle):
    // once X_a is non-singular the returning branch brings Δι to zero and
    // q_d = q_a again.
    let mut psi = singular_ref[3];
    let mut zero_at = None;
    for n in 0..2000 {
        psi = (psi + 0.05f64.to_radians()).min(0.0);
        let out = lp.cycle([0.0, 0.75, 0.0, psi], [0.0; 4]);
        assert_inside_limits(&lp.robot, &out.q_d, n);
        if out.d_iota == [0; 4] && zero_at.is_none() {
            zero_at = Some(n);
        }
        if zero_at.is_some() {
            assert_eq!(out.d_iota, [0; 4], "Δι stays zero once returned");
            assert_eq!(out.q_d, out.q_a);
        }
    }
    assert!(zero_at.is_some(), "Δι returned to zero");
}

#[test]
fn with_a_small_omega_lim_the_index_stays_above_half_of_it() {
    // Omega_lim = 0.2 deg lets X_a go much deeper (Omega_24 dips to ~0.006
    // deg near psi = -24 deg here, before det J = 0 at -33.5 deg); the
    // avoidance must still hold min Omega of X_c above Omega_lim / 2 and
    // keep det J's sign.
    let mut params = Params::default();
    params.tunable.omega_lim_deg = 0.2;
    let mut lp = Loop::new(params, NEUTRAL);
    let det0 = det_j(&lp.robot, &lp.x_c);
    let mut min_seen = f64::INFINITY;
    let mut avoiding = 0;
    for n in 0..3000 {
        let out = lp.cycle(NEUTRAL, PUSH);
        assert!(
            det_j(&lp.robot, &lp.x_c) * det0 > 0.0,
            "cycle {n}: crossed det J = 0"
        );
        assert_inside_limits(&lp.robot, &out.q_d, n);
        min_seen = min_seen.min(lp.robot.omega(&lp.x_c).unwrap().min);
        if out.avoidance.branch == Branch::Avoiding {
            avoiding += 1;
        }
    }
    assert!(avoiding > 0);
    assert!(min_seen > 0.1, "min Omega_c fell to {min_seen} deg");
    assert!(
        lp.x_c[3].to_degrees() < -20.0,
        "the patient still drove psi past -20 deg"
    );
}

#[test]
fn conventional_mode_never_changes_q_d() {
    let mut params = Params::default();
    params.tunable.avoidance = false;
    let mut ctl = Controller::new(params).unwrap();
    let robot = ctl.robot().clone();
    let mut x_c = NEUTRAL;
    let mut below = 0;
    for _ in 0..1500 {
        let q = robot.ik(&Pose::from(x_c)).unwrap().q;
        let out = *ctl
            .step(&Inputs {
                x_r: NEUTRAL,
                f_r: [0.0; 4],
                f_c: PUSH,
                x_c,
                q_c: [q[0], q[1], q[2], q[3]],
            })
            .unwrap();
        assert_eq!(out.q_d, out.q_a);
        assert_eq!(out.d_iota, [0; 4]);
        assert!(out.ext_pin);
        assert_eq!(out.avoidance.branch, Branch::Disabled);
        if out.min_omega_a < 2.0 {
            below += 1;
        }
        x_c = out.x_a; // perfect tracking in pose
    }
    assert!(
        below > 0,
        "the conventional controller follows the patient into the singular region"
    );
}

/// Runs a push toward the singularity, then the reference back to neutral;
/// returns every cycle's outputs.
fn push_and_release(params: Params) -> Vec<Outputs> {
    let mut lp = Loop::new(params, NEUTRAL);
    let mut outs = Vec::new();
    for _ in 0..1500 {
        outs.push(lp.cycle(NEUTRAL, PUSH));
    }
    for _ in 0..3000 {
        outs.push(lp.cycle(NEUTRAL, [0.0; 4]));
    }
    outs
}

#[test]
fn hysteresis_returns_only_clear_of_the_band_and_still_returns_to_zero() {
    let mut params = Params::default();
    params.tunable.anti_chatter.mode = controller::AntiChatterMode::Hysteresis;
    params.tunable.anti_chatter.band_deg = 0.5;
    let lim = params.tunable.omega_lim_deg;
    let outs = push_and_release(params);
    let mut returning = 0;
    for (n, o) in outs.iter().enumerate() {
        if o.avoidance.branch == Branch::Returning {
            returning += 1;
            assert!(
                o.min_omega_a > lim + 0.5,
                "cycle {n}: returned inside the band"
            );
        }
    }
    assert!(outs.iter().any(|o| o.avoidance.branch == Branch::Avoiding));
    assert!(returning > 0);
    let last = outs.last().unwrap();
    assert_eq!(last.d_iota, [0; 4], "Δι back to zero after the release");
    assert_eq!(last.q_d, last.q_a);
}

#[test]
fn dwell_returns_only_after_the_dwell_without_avoiding() {
    let mut params = Params::default();
    params.tunable.anti_chatter.mode = controller::AntiChatterMode::Dwell;
    params.tunable.anti_chatter.dwell_cycles = 40;
    let outs = push_and_release(params);
    let mut last_avoid: Option<usize> = None;
    for (n, o) in outs.iter().enumerate() {
        match o.avoidance.branch {
            Branch::Avoiding if o.avoidance.chosen.is_some() => last_avoid = Some(n),
            Branch::Returning => {
                if let Some(k) = last_avoid {
                    assert!(
                        n - k > 40,
                        "cycle {n}: returned {} cycles after avoiding",
                        n - k
                    );
                }
            }
            _ => {}
        }
    }
    assert!(last_avoid.is_some());
    assert_eq!(outs.last().unwrap().d_iota, [0; 4]);
}
