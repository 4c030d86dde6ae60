//! One controller cycle, timed with std::time over many cycles: with the
//! avoidance active (the avoiding branch, 8 candidate forward kinematics)
//! and, for comparison, an idle cycle. Prints median, 99th percentile and
//! worst case. Run: `cargo bench -p controller`.

use std::hint::black_box;
use std::time::Instant;

use controller::robot::{Joints, Pose};
use controller::{AntiChatterMode, Branch, Candidate, Controller, EndEffector, Inputs, Params};

fn summary(name: &str, mut ns: Vec<u64>) {
    ns.sort_unstable();
    let pct = |p: f64| ns[((ns.len() - 1) as f64 * p) as usize] as f64 / 1000.0;
    let over = ns.iter().filter(|&&t| t > 50_000).count();
    println!(
        "{name:<42} n={:<6} median {:>6.2} us  p99 {:>6.2} us  p99.9 {:>7.2} us  worst {:>8.2} us  >50us: {over}",
        ns.len(),
        pct(0.5),
        pct(0.99),
        pct(0.999),
        *ns.last().unwrap() as f64 / 1000.0
    );
}

/// Times `ctl.step(inp)` `reps` times from the same state (restored from a
/// clone, not timed) and returns the fastest: the cycle's own cost with
/// preemption by other processes filtered out. Leaves `ctl` stepped once.
fn intrinsic(ctl: &mut Controller, inp: &Inputs, reps: usize) -> u64 {
    let start = ctl.clone();
    let mut best = u64::MAX;
    for r in 0..reps {
        if r > 0 {
            *ctl = start.clone();
        }
        let t0 = Instant::now();
        black_box(ctl.step(black_box(inp)).unwrap());
        best = best.min(t0.elapsed().as_nanos() as u64);
    }
    best
}

fn inputs(ctl: &Controller, x: [f64; 4], f_c: [f64; 4]) -> Inputs {
    let q = ctl.robot().ik(&Pose::from(x)).unwrap().q;
    Inputs {
        x_r: x,
        f_r: [0.0; 4],
        f_c,
        x_c: x,
        q_c: [q[0], q[1], q[2], q[3]],
    }
}

/// Every wrench conditioning option on (filter, bias, end-effector weight,
/// saturation limits, one deselected axis) and the hysteresis option.
fn all_conditioning() -> Params {
    let mut params = Params::default();
    let t = &mut params.tunable;
    t.wrench.cutoff_hz = [5.0, 5.0, 10.0, 10.0];
    t.wrench.bias = [0.1, -0.2, 0.01, 0.02];
    t.wrench.end_effector = EndEffector {
        mass: 2.5,
        com: [0.01, 0.0, 0.08],
        sensor_origin: [0.0, 0.0, 0.05],
        sensor_rpy: [0.0, 0.1, 0.3],
    };
    t.wrench.force_limit = 200.0;
    t.wrench.moment_limit = 40.0;
    t.selected_axes = [true, true, false, true];
    t.anti_chatter.mode = AntiChatterMode::Hysteresis;
    params
}

fn main() {
    let cycles = 50_000;
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        println!("load average: {}", load.trim());
    }
    for (label, params) in [
        ("defaults", Params::default()),
        ("all conditioning on", all_conditioning()),
    ] {
        println!("-- {label}");
        avoiding_scenarios(&params, cycles);
    }
    idle_and_parts(cycles);
}

fn avoiding_scenarios(params: &Params, cycles: usize) {
    let new = || Controller::new(params.clone()).unwrap();
    // Avoiding: X_c held at psi = -12 deg, where minOmega_c < Omega_lim, so
    // every cycle runs Algorithm 2 on all eight columns of M_av. A reset
    // every 25 cycles (not timed) keeps Δι, and so the distance between
    // q_d and X_c that FK must bridge, realistic.
    let mut ctl = new();
    let singular = [0.0, 0.75, 0.0, (-12.0f64).to_radians()];
    let inp = inputs(&ctl, singular, [0.5, -1.0, 0.1, 3.0]);
    let mut times = Vec::with_capacity(cycles);
    let mut fks = 0usize;
    let mut feasible = 0usize;
    for n in 0..cycles {
        if n % 25 == 0 {
            ctl.reset();
        }
        let t0 = Instant::now();
        let out = ctl.step(black_box(&inp)).unwrap();
        let dt = t0.elapsed().as_nanos() as u64;
        assert_eq!(out.avoidance.branch, Branch::Avoiding);
        assert_eq!(out.avoidance.n_candidates, 8);
        for c in &out.avoidance.candidates[..8] {
            if !matches!(c, Candidate::ActuatorLimit) {
                fks += 1;
            }
            if matches!(c, Candidate::Feasible { .. }) {
                feasible += 1;
            }
        }
        times.push(dt);
    }
    println!(
        "avoiding cycles: {:.2} FK calls and {:.2} feasible candidates per cycle",
        fks as f64 / cycles as f64,
        feasible as f64 / cycles as f64
    );
    summary("cycle, avoidance active (8 candidate FKs)", times);

    // Avoiding in a tracking loop: the robot follows q_d exactly
    // (X_c = FK(q_d), q_c = q_d, computed outside the timing), so each
    // candidate is one step v_d t_s from X_c, as on a robot whose servo
    // tracks. Restarted from psi = -12 deg every 10 cycles so that
    // minOmega_c stays below Omega_lim.
    let mut ctl = new();
    let robot = ctl.robot().clone();
    let mut inp = inputs(&ctl, singular, [0.5, -1.0, 0.1, 3.0]);
    let start = inp;
    let mut times = Vec::with_capacity(cycles);
    let mut n = 0;
    while times.len() < cycles {
        if n % 10 == 0 {
            ctl.reset();
            inp = start;
        }
        n += 1;
        let t0 = Instant::now();
        let out = *ctl.step(black_box(&inp)).unwrap();
        let dt = t0.elapsed().as_nanos() as u64;
        if out.avoidance.branch == Branch::Avoiding {
            times.push(dt);
        }
        let x_c = robot
            .fk(&Joints::from(out.q_d), &Pose::from(inp.x_c))
            .unwrap()
            .x;
        inp.x_c = [x_c[0], x_c[1], x_c[2], x_c[3]];
        inp.q_c = out.q_d;
    }
    summary("cycle, avoidance active, tracking loop", times);

    // The same two scenarios, each cycle timed 20 times from the same state
    // and the fastest kept: the worst case of the computation itself.
    let mut ctl = new();
    let held = inputs(&ctl, singular, [0.5, -1.0, 0.1, 3.0]);
    let mut times = Vec::with_capacity(10_000);
    for n in 0..10_000 {
        if n % 25 == 0 {
            ctl.reset();
        }
        times.push(intrinsic(&mut ctl, &held, 20));
    }
    summary("  same, best of 20 per cycle (held X_c)", times);
    let mut ctl = new();
    let mut inp = start;
    let mut times = Vec::with_capacity(10_000);
    let mut n = 0;
    while times.len() < 10_000 {
        if n % 10 == 0 {
            ctl.reset();
            inp = start;
        }
        n += 1;
        let dt = intrinsic(&mut ctl, &inp, 20);
        let out = *ctl.outputs();
        if out.avoidance.branch == Branch::Avoiding {
            times.push(dt);
        }
        let x_c = robot
            .fk(&Joints::from(out.q_d), &Pose::from(inp.x_c))
            .unwrap()
            .x;
        inp.x_c = [x_c[0], x_c[1], x_c[2], x_c[3]];
        inp.q_c = out.q_d;
    }
    summary("  same, best of 20 per cycle (tracking)", times);
}

fn idle_and_parts(cycles: usize) {
    let singular = [0.0, 0.75, 0.0, (-12.0f64).to_radians()];
    // Idle: the neutral pose, no branch runs (IK, two Omega, gravity, PD).
    let mut ctl = Controller::new(Params::default()).unwrap();
    let inp = inputs(&ctl, Pose::NEUTRAL.to_array(), [0.5, -1.0, 0.1, 0.3]);
    let mut times = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let t0 = Instant::now();
        let out = ctl.step(black_box(&inp)).unwrap();
        let dt = t0.elapsed().as_nanos() as u64;
        black_box(out);
        times.push(dt);
    }
    summary("cycle, idle (no avoidance branch)", times);

    // Parts, for orientation.
    let robot = ctl.robot().clone();
    let x = Pose::from(singular);
    let q = robot.ik(&x).unwrap().q + Joints::new(1e-4, 0.0, 0.0, -1e-4);
    let mut times = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let t0 = Instant::now();
        black_box(robot.fk(black_box(&q), black_box(&x)).unwrap());
        times.push(t0.elapsed().as_nanos() as u64);
    }
    summary("robot.fk, 0.1 mm from the guess", times);
    let dynamics = robot.dynamics_model();
    let mut times = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let t0 = Instant::now();
        black_box(dynamics.gravity_forces(black_box(&x)).unwrap());
        times.push(t0.elapsed().as_nanos() as u64);
    }
    summary(
        "DynamicsModel::gravity_forces (closed form, the cycle's)",
        times,
    );
    let mut times = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let t0 = Instant::now();
        black_box(robot.gravity_forces_ad(black_box(&x)).unwrap());
        times.push(t0.elapsed().as_nanos() as u64);
    }
    summary("Robot::gravity_forces_ad (the test oracle)", times);
}
