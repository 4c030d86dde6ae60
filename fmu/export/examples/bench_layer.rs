//! The FMI layer's own cost: one communication step of the SampledLag test
//! model through the C API (set 1 input, doStep, get 1 output) against the
//! same step on the model directly.
//!
//! `cargo run --release -p fmu_export --example bench_layer`

use std::ffi::CString;
use std::hint::black_box;
use std::time::Instant;

use fmu_export::fmi_abi::fmi2::fmi2CallbackFunctions;
use fmu_export::sampled_lag::table as t;
use fmu_export::sampled_lag::SampledLag;
use fmu_export::{Model, Values};

fmu_export::export_fmi!(SampledLag);

fn stats(mut ns: Vec<f64>) -> (f64, f64, f64) {
    ns.sort_by(f64::total_cmp);
    (ns[ns.len() / 2], ns[ns.len() * 99 / 100], ns[ns.len() - 1])
}

const N: usize = 200_000;
const H: f64 = 0.01;

fn main() {
    // Direct: the model on its value store.
    let d = SampledLag::description();
    let mut values = Values::from_description(&d);
    let mut model = SampledLag::initialize(&mut values, 0.0).unwrap();
    let mut direct = Vec::with_capacity(N);
    for i in 0..N {
        let t0 = Instant::now();
        values.set_real(t::U, black_box((i % 7) as f64 * 0.1));
        model.do_step(&mut values, i as f64 * H, H).unwrap();
        black_box(values.real(t::Y));
        direct.push(t0.elapsed().as_nanos() as f64);
    }

    // Through the C API.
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
    // SAFETY: in-process calls of this test binary's FMI functions: the instance is live (or freed, which the registry rejects) and every other pointer is null or a live local of the given length.
    unsafe {
        use __fmi2_exports::*;
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        let mut y = 0.0;
        for i in 0..N {
            let u = black_box((i % 7) as f64 * 0.1);
            let t0 = Instant::now();
            fmi2SetReal(c, &t::U, 1, &u);
            fmi2DoStep(c, i as f64 * H, H, 1);
            fmi2GetReal(c, &t::Y, 1, &mut y);
            fmi.push(t0.elapsed().as_nanos() as f64);
            black_box(y);
        }
        fmi2FreeInstance(c);
    }
    let (dm, d99, dmax) = stats(direct);
    let (fm, f99, fmax) = stats(fmi);
    println!("SampledLag, {N} steps of {H} s (one sample each), ns per step:");
    println!("  direct model          median {dm:8.0}  p99 {d99:8.0}  max {dmax:9.0}");
    println!("  FMI 2.0 C API         median {fm:8.0}  p99 {f99:8.0}  max {fmax:9.0}");
    println!("  layer overhead        median {:8.0}", fm - dm);
}
