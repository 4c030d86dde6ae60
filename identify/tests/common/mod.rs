//! Synthetic robot logs with a known drive: the plant crate's `KneeRobot`
//! (earlier geometry) under the lab's two-loop voltage law at 100 Hz,
//! written in the lab's folder format or as an `hw_adapter` log + summary.

#![allow(dead_code)]

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plant::{Drives, KneeRobot, KneeRobotParams, SensorParams};
use robot::{Joints, Pose, Robot, Vector4};

pub const FPV: [f64; 4] = [28.4628, 28.4628, 28.4628, 246.6779];
pub const SAT: f64 = 9.5;
pub const K1: f64 = 0.75;
pub const K2: f64 = 0.5;
pub const T_S: f64 = 0.01;
/// A pose of the earlier geometry's experiments (their x_coord at rest).
pub const START: [f64; 4] = [0.0533, 0.648, 0.0415, -0.0303];

pub fn geometry_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../robot/geometries/earlier.toml")
}

pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("identify-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The plant's default drives with Coulomb and viscous friction scaled.
pub fn drives(coulomb_scale: f64, viscous_scale: f64) -> Drives {
    let r = Robot::earlier();
    let mut d = Drives::real_robot(r.limits.q_min, r.limits.q_max);
    for x in d.drive.iter_mut() {
        x.coulomb *= coulomb_scale;
        x.damping *= viscous_scale;
    }
    d
}

/// Strokes of actuator i: moves between dwells at a few speeds (m).
fn reference(i: usize, t: f64) -> f64 {
    // A stroke pattern: (duration of move, displacement) then a dwell of 0.8 s.
    let amp = if i == 3 { 0.03 } else { 0.04 };
    let speeds = [0.01, 0.03, 0.06, 0.02, 0.045, 0.015];
    let phase = 0.37 * i as f64;
    let mut tt = t + phase;
    let mut pos = 0.0f64;
    let mut dir = 1.0;
    let mut k = i;
    loop {
        let v = speeds[k % speeds.len()] * if i == 3 { 0.75 } else { 1.0 };
        let d = amp / v;
        if tt < d {
            return pos + dir * v * tt;
        }
        tt -= d;
        pos += dir * amp;
        if tt < 0.8 {
            return pos;
        }
        tt -= 0.8;
        dir = -dir;
        k += 1;
        if pos.abs() > 1e-9 && dir * pos > 0.0 {
            // never drift: alternate around the start
        }
        pos = pos.clamp(-amp, amp);
    }
}

pub struct Run {
    pub t: Vec<f64>,
    pub q: Vec<[f64; 4]>,
    pub v: Vec<[f64; 4]>,
    pub volts: Vec<[f64; 4]>,
    pub reference: Vec<[f64; 4]>,
    pub x: Vec<[f64; 4]>,
}

/// Simulate `seconds` of the closed loop with `drives`.
pub fn simulate(drives: Drives, seconds: f64) -> Run {
    let robot = Robot::earlier();
    let mut sensors = SensorParams::perfect();
    sensors.encoder_quantization = true;
    let params = KneeRobotParams {
        robot: robot.clone(),
        drives,
        start: Pose::from(START),
        integration_step: 1e-3,
        sensors,
    };
    let mut plant = KneeRobot::new(params).unwrap();
    let q0 = plant.outputs().q_c;
    let mut run = Run {
        t: vec![],
        q: vec![],
        v: vec![],
        volts: vec![],
        reference: vec![],
        x: vec![],
    };
    let mut q_prev = q0;
    let mut ref_prev = q0;
    let mut up1_prev = Joints::zeros();
    let n = (seconds / T_S) as usize;
    for k in 0..n {
        let t = k as f64 * T_S;
        let q = plant.outputs().q_c;
        let r = Joints::from_fn(|i, _| q0[i] + reference(i, t));
        let v = (q - q_prev) / T_S;
        let up1 = (r - ref_prev * K1 - q_prev * (1.0 - K1)) / T_S;
        let u: Joints = (up1 - up1_prev * K2 - v * (1.0 - K2)) / T_S;
        up1_prev = up1;
        ref_prev = r;
        q_prev = q;
        let tau = Joints::from_fn(|i, _| FPV[i] * u[i].clamp(-SAT, SAT));
        let x = plant.state().x;
        run.t.push(t);
        run.q.push([q[0], q[1], q[2], q[3]]);
        run.v.push([v[0], v[1], v[2], v[3]]);
        run.volts.push([u[0], u[1], u[2], u[3]]);
        run.reference.push([r[0], r[1], r[2], r[3]]);
        run.x.push([x[0], x[1], x[2], x[3]]);
        plant.set_inputs(tau, Vector4::zeros()).unwrap();
        plant.do_step(T_S).unwrap();
    }
    run
}

/// Epoch of the synthetic runs (s) and each stream's publishing delay after the tick.
const EPOCH: i64 = 1_615_000_000;

fn stream(dir: &Path, name: &str, delay: f64, t: &[f64], v: &[[f64; 4]], skip: &[usize]) {
    let mut s = format!("time_sec\ttime_nanosec\t{name}_0\t{name}_1\t{name}_2\t{name}_3\n");
    for (k, (t, v)) in t.iter().zip(v).enumerate() {
        if skip.contains(&k) {
            continue;
        }
        let ns = ((t + delay) * 1e9).round() as i64;
        let _ = writeln!(
            s,
            "{}\t{}\t{}\t{}\t{}\t{}",
            EPOCH + ns / 1_000_000_000,
            ns % 1_000_000_000,
            v[0],
            v[1],
            v[2],
            v[3]
        );
    }
    std::fs::write(dir.join(format!("{name}.txt")), s).unwrap();
}

/// Write `run` as a lab folder (voltage controller, absolute encoders);
/// `missing` position lines are left out.
pub fn write_lab(run: &Run, dir: &Path, missing: &[usize]) {
    std::fs::create_dir_all(dir).unwrap();
    stream(dir, "joint_position", 0.0, &run.t, &run.q, missing);
    stream(dir, "joint_velocity", 0.0005, &run.t, &run.v, &[]);
    stream(dir, "control_action", 0.002, &run.t, &run.volts, &[]);
    stream(dir, "ref_pose", 0.0008, &run.t, &run.reference, &[]);
    stream(dir, "x_coord", 0.003, &run.t, &run.x, &[]);
    let toml = format!(
        "date = \"2021-01-01\"\ncontroller = \"voltage\"\nk1 = {K1}\nk2 = {K2}\nreference = \"ref_pose\"\n\
         saturation_v = {SAT}\nforce_per_volt = {FPV:?}\nt_s = {T_S}\nencoders = \"absolute\"\ngeometry = {:?}\n",
        geometry_file().display().to_string()
    );
    std::fs::write(dir.join("controller.toml"), toml).unwrap();
}

/// Write `run` as an hw_adapter log + summary (the volts as written).
pub fn write_adapter(run: &Run, csv: &Path) {
    let mut s = String::from("time,robot.q1_c,robot.q2_c,robot.q3_c,robot.q4_c,robot.x_c,robot.z_c,robot.theta_c,robot.psi_c,hw.state,hw.u1,hw.u2,hw.u3,hw.u4\n");
    for k in 0..run.t.len() {
        let (q, x, u) = (run.q[k], run.x[k], run.volts[k].map(|v| v.clamp(-SAT, SAT)));
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},0,{},{},{},{}",
            run.t[k], q[0], q[1], q[2], q[3], x[0], x[1], x[2], x[3], u[0], u[1], u[2], u[3]
        );
    }
    std::fs::write(csv, s).unwrap();
    let summary = serde_json::json!({
        "period_s": T_S,
        "newton_per_volt": FPV,
        "voltage_limit": SAT,
        "geometry": geometry_file().display().to_string(),
    });
    std::fs::write(csv.with_extension("json"), summary.to_string()).unwrap();
}
