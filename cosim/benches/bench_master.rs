//! The master-cost benchmark of issue 6: a sine source feeding three chained
//! Feedthrough FMUs (the project's C test FMUs, FMI 2), 60 000 Jacobi steps
//! of 1 ms, run three ways in one process run:
//!
//! 1. the master (`cosim::Master`, recording the chain's end every step),
//! 2. a Python master over FMPy's `FMU2Slave` classes (cosim/bench/fmpy_master.py),
//! 3. a plain Rust loop calling the FMUs' doStep/get/set directly through fmi_import.
//!
//! usage: bench_master [--steps N] [--python PATH] [--repeat R]
//! Needs the test FMUs (built with tests/fixtures/build_fmus.py by this program).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use cosim::system::{ComponentSpec, SystemSpec};
use cosim::{Algorithm, Master, RunOptions};
use fmi_import::{Fmu, InstanceOptions};

const H: f64 = 1e-3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut steps: u64 = 60_000;
    let mut repeat = 3;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    let mut python = std::env::var_os("PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv/bin/python"));
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--steps" => steps = args.next().ok_or("--steps N")?.parse()?,
            "--repeat" => repeat = args.next().ok_or("--repeat R")?.parse()?,
            "--python" => python = PathBuf::from(args.next().ok_or("--python PATH")?),
            // `cargo bench` passes it to every bench binary.
            "--bench" => {}
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let st = Command::new(&python)
        .arg(root.join("tests/fixtures/build_fmus.py"))
        .args(["--only", "c"])
        .stdout(std::process::Stdio::null())
        .status()?;
    if !st.success() {
        return Err("tests/fixtures/build_fmus.py failed".into());
    }
    let fmus = root.join("tests/.cache/fmus");

    let mut best = [f64::INFINITY; 3];
    let mut sums = [0.0; 3];
    for _ in 0..repeat {
        let (w, s) = run_harness(&fmus, steps)?;
        best[0] = best[0].min(w);
        sums[0] = s;
        let (w, s) = run_plain(&fmus, steps)?;
        best[2] = best[2].min(w);
        sums[2] = s;
    }
    let out = Command::new(&python)
        .arg(root.join("cosim/bench/fmpy_master.py"))
        .arg(&fmus)
        .arg(steps.to_string())
        .arg(H.to_string())
        .output()?;
    if !out.status.success() {
        return Err(format!(
            "fmpy_master.py failed: {}",
            String::from_utf8_lossy(&out.stderr)
        )
        .into());
    }
    let text = String::from_utf8(out.stdout)?;
    let json: serde_json::Value = serde_json::from_str(text.trim())?;
    best[1] = json["wall"]
        .as_f64()
        .ok_or("no wall time from fmpy_master.py")?;
    sums[1] = json["checksum"]
        .as_f64()
        .ok_or("no checksum from fmpy_master.py")?;

    println!("chain: CSource2 -> CFeedthrough2 x3, {steps} Jacobi steps of {H} s (best of {repeat} for the Rust runs, 1 Python run)");
    println!(
        "  cosim master        {:9.4} s  {:8.3} us/step",
        best[0],
        best[0] / steps as f64 * 1e6
    );
    println!(
        "  FMPy Python master  {:9.4} s  {:8.3} us/step",
        best[1],
        best[1] / steps as f64 * 1e6
    );
    println!(
        "  plain Rust loop     {:9.4} s  {:8.3} us/step",
        best[2],
        best[2] / steps as f64 * 1e6
    );
    println!(
        "  master vs FMPy master: {:.1}x faster (target >= 20x)",
        best[1] / best[0]
    );
    println!(
        "  master vs plain loop  : {:.2}x the time (target <= 3x)",
        best[0] / best[2]
    );
    let agree = (sums[0] - sums[1]).abs() <= 1e-9 * sums[0].abs().max(1.0)
        && (sums[0] - sums[2]).abs() <= 1e-9 * sums[0].abs().max(1.0);
    println!(
        "  checksums (sum of ft3.real_out): master {:.12} fmpy {:.12} plain {:.12} -> {}",
        sums[0],
        sums[1],
        sums[2],
        if agree { "agree" } else { "DIFFER" }
    );
    if !agree {
        return Err("the three masters computed different trajectories".into());
    }
    knee(&root.join("dist/systems/knee_rotation.ssp"), repeat)
}

/// The knee-rotation system with its default steps and stop time (what
/// `harness run dist/systems/knee_rotation.ssp` does), best and median wall
/// time of `repeat` runs. Target: 60 s in under 0.3 s.
fn knee(ssp: &Path, repeat: usize) -> Result<(), Box<dyn std::error::Error>> {
    if !ssp.is_file() {
        println!(
            "knee_rotation: {} missing, run `cargo xtask dist` first",
            ssp.display()
        );
        return Ok(());
    }
    let sys = SystemSpec::open(ssp)?;
    let mut walls = Vec::with_capacity(repeat);
    let mut simulated = 0.0;
    for _ in 0..repeat.max(1) {
        let opts = RunOptions::for_system(&sys);
        simulated = opts.stop_time - opts.start_time;
        let t = Instant::now();
        cosim::simulate(&sys, opts, &mut |_| {}).map_err(|f| f.error.to_string())?;
        walls.push(t.elapsed().as_secs_f64());
    }
    walls.sort_by(f64::total_cmp);
    println!(
        "knee_rotation.ssp: {simulated} s simulated, wall time best {:.3} s, median {:.3} s over {} runs (target < 0.3 s); real-time factor {:.0}",
        walls[0],
        walls[walls.len() / 2],
        walls.len(),
        simulated / walls[walls.len() / 2]
    );
    Ok(())
}

fn chain_system(fmus: &Path) -> Result<SystemSpec, Box<dyn std::error::Error>> {
    let src = std::sync::Arc::new(Fmu::open(&fmus.join("CSource2.fmu"))?);
    let ft: std::sync::Arc<dyn cosim::ComponentModel> =
        std::sync::Arc::new(Fmu::open(&fmus.join("CFeedthrough2.fmu"))?);
    let mut sys = SystemSpec {
        origin: fmus.to_path_buf(),
        components: vec![ComponentSpec {
            name: "src".into(),
            model: src,
            parameters: vec![],
        }],
        connections: vec![],
        start_time: Some(0.0),
        stop_time: None,
        step_size: Some(H),
        component_steps: vec![],
        single_fmu: false,
    };
    for i in 1..=3 {
        sys.components.push(ComponentSpec {
            name: format!("ft{i}"),
            model: ft.clone(),
            parameters: vec![],
        });
    }
    let out = |sys: &SystemSpec, c: &str, v: &str| sys.resolve(&format!("{c}.{v}"));
    let links = [
        ("src", "y", "ft1"),
        ("ft1", "real_out", "ft2"),
        ("ft2", "real_out", "ft3"),
    ];
    for (a, av, b) in links {
        let from = out(&sys, a, av)?;
        let to = out(&sys, b, "real_in")?;
        sys.connect(from, to, 1.0, 0.0)?;
    }
    Ok(sys)
}

fn run_harness(fmus: &Path, steps: u64) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let sys = chain_system(fmus)?;
    let mut o = RunOptions::for_system(&sys);
    o.stop_time = steps as f64 * H;
    o.step = H;
    o.algorithm = Algorithm::Jacobi;
    o.outputs = Some(vec![sys.resolve("ft3.real_out")?]);
    let master = Master::new(&sys, o).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let summary = master.run(&mut |_| {}).map_err(|f| f.error.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    // Row 0 is the initial point; the Python master records after each step.
    let col = summary.results.column("ft3.real_out").ok_or("no column")?;
    Ok((wall, col[1..].iter().sum()))
}

fn run_plain(fmus: &Path, steps: u64) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let src = Fmu::open(&fmus.join("CSource2.fmu"))?;
    let ft = Fmu::open(&fmus.join("CFeedthrough2.fmu"))?;
    let opts = InstanceOptions::default();
    let mut s = src.instantiate("src", &opts)?;
    let mut f: Vec<_> = (1..=3)
        .map(|i| ft.instantiate(&format!("ft{i}"), &opts))
        .collect::<Result<_, _>>()?;
    let y = [src.model_description.variable("y").unwrap().value_reference];
    let x_in = [ft
        .model_description
        .variable("real_in")
        .unwrap()
        .value_reference];
    let x_out = [ft
        .model_description
        .variable("real_out")
        .unwrap()
        .value_reference];
    let stop = Some(steps as f64 * H);
    s.enter_initialization_mode(None, 0.0, stop)?;
    s.exit_initialization_mode()?;
    for i in f.iter_mut() {
        i.enter_initialization_mode(None, 0.0, stop)?;
        i.exit_initialization_mode()?;
    }
    let mut outs = [0.0f64; 4];
    let mut v = [0.0];
    s.get_real(&y, &mut v)?;
    outs[0] = v[0];
    for (k, i) in f.iter_mut().enumerate() {
        i.get_real(&x_out, &mut v)?;
        outs[k + 1] = v[0];
    }
    let mut record = Vec::with_capacity(steps as usize);
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * H;
        for (j, i) in f.iter_mut().enumerate() {
            i.set_real(&x_in, &[outs[j]])?;
        }
        s.do_step(t, H)?;
        for i in f.iter_mut() {
            i.do_step(t, H)?;
        }
        s.get_real(&y, &mut v)?;
        outs[0] = v[0];
        for (j, i) in f.iter_mut().enumerate() {
            i.get_real(&x_out, &mut v)?;
            outs[j + 1] = v[0];
        }
        record.push(outs[3]);
    }
    let wall = start.elapsed().as_secs_f64();
    Ok((wall, record.iter().sum()))
}
