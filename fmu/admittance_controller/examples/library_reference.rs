//! Writes an input table and the controller library's own outputs for it,
//! so the FMU (through FMPy) can be compared with the library:
//!
//! `cargo run --release -p admittance_controller --example library_reference -- OUT_DIR`
//!
//! - `OUT_DIR/inputs.csv`: `time` and the 20 input names; the values are
//!   piecewise constant, changing only at multiples of 50 ms, written as
//!   two rows per segment (FMPy's convention for a step at a repeated time),
//!   so communication steps of 1, 10 and 50 ms all sample the same values.
//! - `OUT_DIR/reference.csv`: `time = n * t_s` and every output after `n`
//!   control cycles of `controller::Controller` with the default parameters;
//!   at `time = 0` the outputs `prime` shows for the first inputs (the FMU's
//!   values after initialization).
//!
//! The scenario drives the measured pose toward the singularity (psi_c down
//! to -24 deg, where Omega_24 falls below Omega_lim) while the limb pushes
//! toward internal rotation, so the avoidance branch is active.

use std::fmt::Write as _;
use std::path::PathBuf;

use admittance_controller::AdmittanceControllerFmu;
use controller::robot::{Pose, Robot};
use controller::{Controller, Inputs, Outputs, Params};
use fmu_export::Model;
use model_description::Causality;

const SEGMENT: f64 = 0.05;
const DURATION: f64 = 3.0;

/// The inputs of segment `j` (all SI units).
fn segment_inputs(robot: &Robot, j: usize) -> Inputs {
    let time = j as f64 * SEGMENT;
    let deg = std::f64::consts::PI / 180.0;
    // psi_c: down to -24 deg over 1.5 s, back to 0 over the next 1.5 s.
    let psi = -24.0 * deg * (1.0 - ((time - 1.5) / 1.5).abs()).max(0.0);
    let x_c = [
        0.002 * (time * 3.0).sin(),
        0.75,
        0.01 * (time * 2.0).sin(),
        psi,
    ];
    let ik = robot
        .ik(&Pose::new(x_c[0], x_c[1], x_c[2], x_c[3]))
        .expect("scenario poses are reachable");
    // Encoders: the IK lengths with a small tracking error.
    let q_c = [ik.q[0] + 1e-4, ik.q[1] - 2e-4, ik.q[2], ik.q[3] + 5e-5];
    // The limb pushes toward internal rotation (Mz_ext < 0, so Mz_c > 0):
    // X_a heads for the singularity and the avoidance gates ext_pin.
    let mz = if time < 2.0 { 20.0 } else { 0.0 };
    Inputs {
        x_r: [0.0, 0.75, 0.0, 0.0],
        f_r: [0.0; 4],
        f_c: [1.5 * (time * 4.0).cos(), -2.0, 0.3, mz],
        x_c,
        q_c,
    }
}

/// An input by its FMU name, read from the library's struct (independent of
/// the FMU crate's own mapping, which this comparison checks).
fn input_value(name: &str, i: &Inputs) -> f64 {
    let axis = |names: [&str; 4]| names.iter().position(|n| *n == name);
    for (names, arr) in [
        (["x_r", "z_r", "theta_r", "psi_r"], &i.x_r),
        (["Fx_r", "Fz_r", "My_r", "Mz_r"], &i.f_r),
        (["Fx_c", "Fz_c", "My_c", "Mz_c"], &i.f_c),
        (["x_c", "z_c", "theta_c", "psi_c"], &i.x_c),
        (["q1_c", "q2_c", "q3_c", "q4_c"], &i.q_c),
    ] {
        if let Some(k) = axis(names) {
            return arr[k];
        }
    }
    match name {
        // The scenario takes no tare.
        "ft_tare" => 0.0,
        _ => panic!("unknown input {name}"),
    }
}

/// An output by its FMU name, as text, from the library's struct.
fn output_value(name: &str, o: &Outputs) -> String {
    let four =
        |names: [&str; 4], arr: &[f64; 4]| names.iter().position(|n| *n == name).map(|k| arr[k]);
    let reals = [
        four(["x_a", "z_a", "theta_a", "psi_a"], &o.x_a),
        four(["q1_a", "q2_a", "q3_a", "q4_a"], &o.q_a),
        four(["q1_d", "q2_d", "q3_d", "q4_d"], &o.q_d),
        four(["tau1", "tau2", "tau3", "tau4"], &o.tau),
        four(["tau_g1", "tau_g2", "tau_g3", "tau_g4"], &o.tau_g),
        four(["u1", "u2", "u3", "u4"], &o.u),
        four(
            ["Fx_cond", "Fz_cond", "My_cond", "Mz_cond"],
            &o.f_conditioned,
        ),
    ];
    if let Some(x) = reals.into_iter().flatten().next() {
        return format!("{x:?}");
    }
    let omega = [
        "Omega_12_c",
        "Omega_13_c",
        "Omega_14_c",
        "Omega_23_c",
        "Omega_24_c",
        "Omega_34_c",
    ];
    if let Some(k) = omega.iter().position(|n| *n == name) {
        return format!("{:?}", o.omega_c[k]);
    }
    if let Some(k) = ["dIota1", "dIota2", "dIota3", "dIota4"]
        .iter()
        .position(|n| *n == name)
    {
        return o.d_iota[k].to_string();
    }
    match name {
        "minOmega_a" => format!("{:?}", o.min_omega_a),
        "minOmega_c" => format!("{:?}", o.min_omega_c),
        "minPair_c" => o.min_pair_c.to_string(),
        "minPair_a" => o.min_pair_a.to_string(),
        "ext_pin" => u8::from(o.ext_pin).to_string(),
        "u_saturated" => u8::from(o.status.u_saturated).to_string(),
        "wrench_saturated" => u8::from(o.status.wrench_saturated).to_string(),
        "cycles" => o.cycle.to_string(),
        _ => panic!("unknown output {name}"),
    }
}

fn main() {
    let out: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(&out).expect("output directory");
    let description = AdmittanceControllerFmu::description();
    let inputs: Vec<&str> = description
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.name)
        .collect();
    let outputs: Vec<&str> = description
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect();

    let params = Params::default();
    let t_s = params.t_s;
    let robot = params.robot.clone();
    let mut controller = Controller::new(params).expect("default parameters are valid");

    let mut input_csv = format!("time,{}\n", inputs.join(","));
    let mut ref_csv = format!("time,{}\n", outputs.join(","));
    let write_ref = |csv: &mut String, time: f64, o: &Outputs| {
        let cells: Vec<String> = outputs.iter().map(|n| output_value(n, o)).collect();
        let _ = writeln!(csv, "{time:?},{}", cells.join(","));
    };

    let first = controller
        .prime(&segment_inputs(&robot, 0))
        .expect("scenario inputs are finite");
    write_ref(&mut ref_csv, 0.0, first);
    let segments = (DURATION / SEGMENT).round() as usize;
    let cycles_per_segment = (SEGMENT / t_s).round() as usize;
    let mut n = 0usize;
    let mut active_cycles = 0usize;
    for j in 0..segments {
        let seg = segment_inputs(&robot, j);
        for time in [j as f64 * SEGMENT, (j + 1) as f64 * SEGMENT] {
            let cells: Vec<String> = inputs
                .iter()
                .map(|name| format!("{:?}", input_value(name, &seg)))
                .collect();
            let _ = writeln!(input_csv, "{time:?},{}", cells.join(","));
        }
        for _ in 0..cycles_per_segment {
            let o = controller.step(&seg).expect("scenario inputs are finite");
            if o.d_iota != [0; 4] {
                active_cycles += 1;
            }
            n += 1;
            write_ref(&mut ref_csv, n as f64 * t_s, controller.outputs());
        }
    }
    std::fs::write(out.join("inputs.csv"), input_csv).expect("write inputs.csv");
    std::fs::write(out.join("reference.csv"), ref_csv).expect("write reference.csv");
    println!(
        "{n} cycles, avoidance active (dIota != 0) in {active_cycles}; wrote {}",
        out.display()
    );
}
