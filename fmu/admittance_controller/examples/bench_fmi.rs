//! One control cycle with the singularity avoidance active, called through
//! the FMI 2.0 C API (set the 20 inputs, doStep of t_s, get every output)
//! against `controller::Controller::step` on the same input sequence.
//!
//! `cargo run --release -p admittance_controller --example bench_fmi`

use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

// The FMU's exported functions, in this program.
fmu_export::export_fmi!(admittance_controller::AdmittanceControllerFmu);
use __fmi2_exports::*;
use admittance_controller::table as t;
use admittance_controller::AdmittanceControllerFmu;
use controller::robot::{Pose, Robot};
use controller::{Controller, Inputs, Params};
use fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions;
use fmu_export::Model;
use model_description::{Causality, VarType};

const N: usize = 20_000;

/// Inputs with X_c near the singularity (psi_c about -20 deg, minOmega_c
/// below Omega_lim) and a push toward internal rotation: avoidance active.
fn inputs(robot: &Robot, i: usize) -> Inputs {
    let deg = std::f64::consts::PI / 180.0;
    let psi = (-20.0 + 2.0 * ((i as f64) * 0.01).sin()) * deg;
    let x_c = [0.0, 0.75, 0.0, psi];
    let ik = robot
        .ik(&Pose::new(x_c[0], x_c[1], x_c[2], x_c[3]))
        .unwrap();
    Inputs {
        x_r: [0.0, 0.75, 0.0, 0.0],
        f_r: [0.0; 4],
        f_c: [0.0, 0.0, 0.0, 20.0],
        x_c,
        q_c: [ik.q[0], ik.q[1], ik.q[2], ik.q[3]],
    }
}

fn stats(mut ns: Vec<f64>) -> (f64, f64, f64) {
    ns.sort_by(f64::total_cmp);
    (ns[ns.len() / 2], ns[ns.len() * 99 / 100], ns[ns.len() - 1])
}

fn main() {
    let params = Params::default();
    let t_s = params.t_s;
    let robot = params.robot.clone();
    let seq: Vec<Inputs> = (0..N).map(|i| inputs(&robot, i)).collect();

    let mut controller = Controller::new(params).unwrap();
    let mut direct = Vec::with_capacity(N);
    let mut active = 0;
    for inp in &seq {
        let t0 = Instant::now();
        let o = controller.step(black_box(inp)).unwrap();
        black_box(o.u);
        direct.push(t0.elapsed().as_nanos() as f64);
        active += usize::from(o.d_iota != [0; 4] || !o.ext_pin);
    }

    let d = AdmittanceControllerFmu::description();
    let in_vrs: Vec<u32> = [t::X_R_VRS, t::F_R_VRS, t::F_C_VRS, t::X_C_VRS, t::Q_C_VRS].concat();
    let out_real: Vec<u32> = d
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect();
    let out_int: Vec<u32> = d
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Integer)
        .map(|v| v.value_reference)
        .collect();
    let mut reals = vec![0.0; out_real.len()];
    let mut ints = vec![0; out_int.len()];
    let mut ext_pin = 0;
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let guid = CString::new(d.guid()).unwrap();
    let name = CString::new("bench").unwrap();
    let mut fmi = Vec::with_capacity(N);
    let mut last_u1 = 0.0;
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        for (i, inp) in seq.iter().enumerate() {
            let vals: [f64; 20] = {
                let mut a = [0.0; 20];
                for (k, x) in inp
                    .x_r
                    .iter()
                    .chain(&inp.f_r)
                    .chain(&inp.f_c)
                    .chain(&inp.x_c)
                    .chain(&inp.q_c)
                    .enumerate()
                {
                    a[k] = *x;
                }
                a
            };
            let t0 = Instant::now();
            assert_eq!(fmi2SetReal(c, in_vrs.as_ptr(), 20, vals.as_ptr()), 0);
            assert_eq!(fmi2DoStep(c, i as f64 * t_s, t_s, 1), 0);
            fmi2GetReal(c, out_real.as_ptr(), out_real.len(), reals.as_mut_ptr());
            fmi2GetInteger(c, out_int.as_ptr(), out_int.len(), ints.as_mut_ptr());
            fmi2GetBoolean(c, &t::EXT_PIN, 1, &mut ext_pin);
            fmi.push(t0.elapsed().as_nanos() as f64);
            last_u1 = reals[out_real.iter().position(|&v| v == t::U1).unwrap()];
        }
        fmi2FreeInstance(c);
    }
    assert_eq!(
        last_u1,
        controller.outputs().u[0],
        "both paths computed the same cycles"
    );
    let (dm, d99, dmax) = stats(direct);
    let (fm, f99, fmax) = stats(fmi);
    println!("AdmittanceController, {N} cycles, avoidance active (dIota != 0 or ext_pin = 0) in {active}; ns per cycle:");
    println!(
        "  Controller::step                     median {dm:8.0}  p99 {d99:8.0}  max {dmax:9.0}"
    );
    println!(
        "  FMI 2.0: set 20, doStep, get {:2} all  median {fm:8.0}  p99 {f99:8.0}  max {fmax:9.0}",
        out_real.len() + out_int.len() + 1
    );
    println!(
        "  layer overhead                       median {:8.0}",
        fm - dm
    );
}
