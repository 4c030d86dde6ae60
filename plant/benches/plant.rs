//! Plant benchmark (a bench binary printing figures; `cargo bench -p plant`).
//!
//! 1. Speed: simulated seconds per wall-clock second of the default plant
//!    (1 ms RK4, stick-slip friction, all sensors) held by tau_g against the
//!    default patient, stepped at 1 ms communication steps as in the
//!    co-simulation. Target >= 500.
//! 2. Accuracy bought at that step:
//!    - energy drift over 60 s with zero damping (no friction, no end stops)
//!      on a bounded conservative motion: the platform swinging about the
//!      equilibrium that tau_g(X0) and a linear spring in X hold (the spring
//!      enters as a state-dependent Q_ext evaluated inside the integrator,
//!      so the motion is exactly conservative);
//!    - the difference to a run at a 10x smaller internal step (the default
//!      plant, 10 s of the patient's first push, held by a PD+G law).

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

use std::time::Instant;

use plant::motion::{self, Load, State};
use plant::{KneeRobot, KneeRobotParams, LegParams, PatientLeg};
use robot::{Joints, Pose, Robot, Vector4};

/// 60 s of the plant at 1 ms communication steps under a PD+G law at
/// 100 Hz on the true state (a stand-in for the controller, whose cost is
/// counted: one tau_g per 10 ms, from a dynamics model built once, as the
/// controller holds it), the leg as given. Returns the wall time.
fn closed_loop_wall(p: &KneeRobotParams, leg: &LegParams) -> f64 {
    let gravity = p.robot.dynamics_model();
    let leg = PatientLeg::new(leg.clone()).unwrap();
    let kp = Joints::new(27394.2, 27394.2, 27394.2, 255168.2);
    let kd = Joints::new(109.75, 109.75, 109.75, 17927.45);
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let mut plant = KneeRobot::new(p.clone()).unwrap();
        let q0 = plant.outputs().q;
        let mut prev_q = q0;
        let t0 = Instant::now();
        let mut t = 0.0;
        for _ in 0..6000 {
            let o = *plant.outputs();
            let tau = Joints::from(
                kp.component_mul(&(q0 - o.q_c)) - kd.component_mul(&((o.q_c - prev_q) / 0.01)),
            ) + gravity.gravity_forces(&o.x_c).unwrap();
            prev_q = o.q_c;
            for _ in 0..10 {
                let s = plant.state();
                let f = leg.wrench(t, &s.x, &s.xd);
                plant.set_inputs(tau, f).unwrap();
                plant.do_step(1e-3).unwrap();
                t += 1e-3;
            }
        }
        best = best.min(t0.elapsed().as_secs_f64());
    }
    best
}

fn speed() {
    let p = KneeRobotParams::default();
    let robot = p.robot.clone();
    let tau_g = robot.gravity_forces(&p.start).unwrap();
    // The same with friction off: every step integrated.
    let mut nf = p.clone();
    for d in &mut nf.drives.drive {
        d.coulomb = 0.0;
    }
    // For profiling (`perf record`, callgrind): one scenario only.
    if std::env::var_os("PLANT_BENCH_FRICTIONLESS_ONLY").is_some() {
        let wall = closed_loop_wall(&nf, &LegParams::patient());
        println!("patient pushing, no Coulomb: {:.1} ms wall", wall * 1e3);
        std::process::exit(0);
    }
    if std::env::var_os("PLANT_BENCH_DEFAULT_ONLY").is_some() {
        let wall = closed_loop_wall(&p, &LegParams::patient());
        println!("patient pushing: {:.1} ms wall", wall * 1e3);
        std::process::exit(0);
    }
    let frictionless = closed_loop_wall(&nf, &LegParams::patient());
    // The patient pushing (-9 N m three times): the robot moves.
    let moving = closed_loop_wall(&p, &LegParams::patient());
    // A still leg: static friction holds the robot most of the time.
    let still = closed_loop_wall(
        &p,
        &LegParams {
            effort: plant::Effort::None,
            ..LegParams::patient()
        },
    );
    println!("speed (60 s, 1 ms RK4 + stick-slip friction + sensors, 1 ms communication steps, PD+G at 100 Hz):");
    println!(
        "  patient pushing:           {:6.1} ms wall, {:5.0} simulated s per wall s",
        moving * 1e3,
        60.0 / moving
    );
    println!(
        "  patient pushing, no Coulomb:{:5.1} ms wall, {:5.0} simulated s per wall s",
        frictionless * 1e3,
        60.0 / frictionless
    );
    println!("  still patient:             {:6.1} ms wall, {:5.0} simulated s per wall s (rest points skipped)", still * 1e3, 60.0 / still);
    // Per internal step cost of the pieces.
    let s = State {
        x: p.start,
        xd: Pose::new(0.01, -0.01, 0.02, -0.03),
        dissipated: 0.0,
        work_in: 0.0,
    };
    let load = Load {
        tau: tau_g,
        q_ext: Vector4::zeros(),
    };
    let model = robot.dynamics_model();
    let n = 200_000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += motion::rate(&model, &p.drives, std::hint::black_box(&s), &load)
            .unwrap()
            .xdd[0];
    }
    let rate_ns = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..n {
        acc += motion::friction_impulse(&model, &p.drives, std::hint::black_box(&s), 1e-3)
            .unwrap()
            .xd[0];
    }
    let fric_ns = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..n {
        acc += model
            .dynamics(std::hint::black_box(&s.x), &s.xd)
            .unwrap()
            .mass[0];
    }
    let dyn_ns = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..n {
        let ik = robot.ik(std::hint::black_box(&s.x)).unwrap();
        acc += robot.jacobian(&s.x, &ik)[0];
    }
    let ikj_ns = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
    let t0 = Instant::now();
    for _ in 0..n {
        acc += robot
            .actuator_bias(std::hint::black_box(&s.x), &s.xd)
            .unwrap()[0];
    }
    let bias_ns = t0.elapsed().as_secs_f64() / n as f64 * 1e9;
    println!(
        "robot: dynamics {dyn_ns:.0} ns, ik+jacobian {ikj_ns:.0} ns, actuator_bias {bias_ns:.0} ns"
    );
    std::hint::black_box(acc);
    println!("cost: one right-hand side {rate_ns:.0} ns (x4 per RK4 step), one stick-slip friction step {fric_ns:.0} ns");
}

/// RK4 with the conservative spring `Q = -K (X - X0)` inside the right-hand side.
fn spring_step(
    model: &robot::DynamicsModel,
    p: &KneeRobotParams,
    s: &State,
    tau: Joints,
    k: &Vector4<f64>,
    h: f64,
) -> State {
    let x0 = p.start;
    let f = |s: &State| {
        let q_ext = -k.component_mul(&(s.x - x0));
        motion::rate(model, &p.drives, s, &Load { tau, q_ext }).unwrap()
    };
    let adv = |s: &State, r: &motion::Rate, h: f64| State {
        x: s.x + r.xd * h,
        xd: s.xd + r.xdd * h,
        dissipated: s.dissipated + r.dissipation * h,
        work_in: s.work_in,
    };
    let k1 = f(s);
    let k2 = f(&adv(s, &k1, 0.5 * h));
    let k3 = f(&adv(s, &k2, 0.5 * h));
    let k4 = f(&adv(s, &k3, h));
    State {
        x: s.x + (k1.xd + 2.0 * k2.xd + 2.0 * k3.xd + k4.xd) * (h / 6.0),
        xd: s.xd + (k1.xdd + 2.0 * k2.xdd + 2.0 * k3.xdd + k4.xdd) * (h / 6.0),
        dissipated: 0.0,
        work_in: 0.0,
    }
}

fn energy_drift() {
    let mut p = KneeRobotParams::real(Robot::paper());
    for d in &mut p.drives.drive {
        d.damping = 0.0;
        d.coulomb = 0.0;
    }
    p.drives.endstop_stiffness = 0.0;
    let robot = p.robot.clone();
    let tau = robot.gravity_forces(&p.start).unwrap();
    let k = Vector4::new(5000.0, 5000.0, 200.0, 200.0);
    let spring = |x: &Pose| 0.5 * (x - p.start).component_mul(&k).dot(&(x - p.start));
    let total = |s: &State| {
        let e = motion::energy(&robot, &p.drives, s).unwrap();
        let q = robot.ik(&s.x).unwrap().q;
        e.kinetic + e.potential - tau.dot(&q) + spring(&s.x)
    };
    let mut s = State {
        x: p.start,
        xd: Pose::new(0.02, 0.01, 0.05, -0.05),
        dissipated: 0.0,
        work_in: 0.0,
    };
    let model = robot.dynamics_model();
    let e0 = total(&s);
    let scale = motion::energy(&robot, &p.drives, &s).unwrap().kinetic;
    let mut worst: f64 = 0.0;
    for _ in 0..60_000 {
        s = spring_step(&model, &p, &s, tau, &k, 1e-3);
        worst = worst.max((total(&s) - e0).abs());
    }
    let e = total(&s);
    println!(
        "energy: 60 s, zero damping, 1 ms RK4: drift {:.3e} J at the end, worst {:.3e} J, relative to the kinetic energy of the motion {:.3e} (to |V| {:.3e})",
        (e - e0).abs(),
        worst,
        worst / scale,
        worst / motion::energy(&robot, &p.drives, &s).unwrap().potential.abs()
    );
}

fn step_convergence() {
    let run = |h: f64| {
        let mut p = KneeRobotParams::default();
        p.integration_step = h;
        p.sensors = plant::SensorParams::perfect();
        let robot = p.robot.clone();
        let leg = PatientLeg::new(LegParams::patient()).unwrap();
        let mut plant = KneeRobot::new(p.clone()).unwrap();
        let q0 = plant.outputs().q;
        let kp = Joints::new(27394.2, 27394.2, 27394.2, 255168.2);
        let kd = Joints::new(109.75, 109.75, 109.75, 17927.45);
        let mut t = 0.0;
        let mut prev_q = q0;
        let mut traj = Vec::new();
        for _ in 0..1000 {
            // PD+G at 100 Hz on the true state (a simple stand-in controller).
            let o = *plant.outputs();
            let tau = Joints::from(
                kp.component_mul(&(q0 - o.q)) - kd.component_mul(&((o.q - prev_q) / 0.01)),
            ) + robot.gravity_forces(&o.x).unwrap();
            prev_q = o.q;
            for _ in 0..10 {
                let s = plant.state();
                let f = leg.wrench(t + 5.0, &s.x, &s.xd);
                plant.set_inputs(tau, f).unwrap();
                plant.do_step(1e-3).unwrap();
                t += 1e-3;
            }
            traj.push(plant.state().x);
        }
        traj
    };
    let a = run(1e-3);
    let b = run(1e-4);
    let mut pos: f64 = 0.0;
    let mut ang: f64 = 0.0;
    for (x, y) in a.iter().zip(&b) {
        let d = x - y;
        pos = pos.max(d[0].abs()).max(d[1].abs());
        ang = ang.max(d[2].abs()).max(d[3].abs());
    }
    println!(
        "step: 10 s closed loop (PD+G, patient push, stick-slip friction), 1 ms vs 0.1 ms internal step: max difference {:.3e} m, {:.3e} deg",
        pos,
        ang.to_degrees()
    );
}

fn main() {
    speed();
    energy_drift();
    step_convergence();
}
