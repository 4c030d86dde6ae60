//! The master's whole-process cost with its results written: a sine source
//! and three chained Feedthrough FMUs (the project's C test FMUs, FMI 2) as
//! one `.ssp`, 60 000 Jacobi steps of 1 ms, every step's four signals written
//! as CSV, each tool started as its own process and timed from outside:
//!
//! 1. `harness run chain.ssp --output chain.csv` (streamed CSV), supervised
//!    (the default) and `--in-process`, alternating, ten times as often as
//!    the others (best and median),
//! 2. FMPy's `fmpy.ssp.simulate_ssp` plus `fmpy.util.write_csv`,
//! 3. libcosim (libcosimpy) `from_ssp_file` with its file observer (a CSV per
//!    component with every variable, every step),
//!
//! the Python ones through cosim/bench/process_chain.py, each started
//! `--repeat` times (best kept) and their interpreter start-up measured
//! apart (`python -c pass`, with the tool's imports).
//!
//! usage: bench_process [--repeat R] [--python PATH] [--harness PATH]
//! Needs `target/release/harness` (`cargo build --release -p harness`).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

const STEPS: u64 = 60_000;

fn timed(cmd: &mut Command) -> Result<f64, Box<dyn std::error::Error>> {
    let t = Instant::now();
    let out = cmd.stdout(Stdio::null()).stderr(Stdio::piped()).output()?;
    let wall = t.elapsed().as_secs_f64();
    if !out.status.success() {
        return Err(format!(
            "{cmd:?} failed: {}",
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        )
        .into());
    }
    Ok(wall)
}

fn chain_ssp(fmus: &Path, dir: &Path) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let comps = [
        ("src", "CSource2"),
        ("ft1", "CFeedthrough2"),
        ("ft2", "CFeedthrough2"),
        ("ft3", "CFeedthrough2"),
    ];
    let links = [
        ("src", "y", "ft1"),
        ("ft1", "real_out", "ft2"),
        ("ft2", "real_out", "ft3"),
    ];
    let mut x = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription version=\"1.0\" name=\"chain\" xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\">\n  <ssd:System name=\"chain\">\n    <ssd:Elements>\n",
    );
    for (name, fmu) in comps {
        x.push_str(&format!("      <ssd:Component name=\"{name}\" source=\"resources/{fmu}.fmu\" type=\"application/x-fmu-sharedlibrary\">\n        <ssd:Connectors>\n"));
        for (a, av, b) in links {
            if a == name {
                x.push_str(&format!("          <ssd:Connector name=\"{av}\" kind=\"output\"><ssc:Real/></ssd:Connector>\n"));
            }
            if b == name {
                x.push_str("          <ssd:Connector name=\"real_in\" kind=\"input\"><ssc:Real/></ssd:Connector>\n");
            }
        }
        if name == "ft3" {
            x.push_str("          <ssd:Connector name=\"real_out\" kind=\"output\"><ssc:Real/></ssd:Connector>\n");
        }
        x.push_str("        </ssd:Connectors>\n      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (a, av, b) in links {
        x.push_str(&format!("      <ssd:Connection startElement=\"{a}\" startConnector=\"{av}\" endElement=\"{b}\" endConnector=\"real_in\"/>\n"));
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"60\"/>\n</ssd:SystemStructureDescription>\n");
    let path = dir.join("chain.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&path)?);
    let o = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    z.start_file("SystemStructure.ssd", o)?;
    z.write_all(x.as_bytes())?;
    for fmu in ["CSource2", "CFeedthrough2"] {
        z.start_file(format!("resources/{fmu}.fmu"), o)?;
        z.write_all(&std::fs::read(fmus.join(format!("{fmu}.fmu")))?)?;
    }
    z.finish()?;
    Ok(path)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf();
    let mut repeat = 3;
    let mut python = std::env::var_os("PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join(".venv/bin/python"));
    let mut harness = root.join("target/release/harness");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--repeat" => repeat = args.next().ok_or("--repeat R")?.parse()?,
            "--python" => python = PathBuf::from(args.next().ok_or("--python PATH")?),
            "--harness" => harness = PathBuf::from(args.next().ok_or("--harness PATH")?),
            "--bench" => {}
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    if !harness.is_file() {
        return Err(format!(
            "{} is missing: cargo build --release -p harness",
            harness.display()
        )
        .into());
    }
    let st = Command::new(&python)
        .arg(root.join("tests/fixtures/build_fmus.py"))
        .args(["--only", "c"])
        .stdout(Stdio::null())
        .status()?;
    if !st.success() {
        return Err("tests/fixtures/build_fmus.py failed".into());
    }
    let dir = std::env::temp_dir().join(format!("cosim-bench-process-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let ssp = chain_ssp(&root.join("tests/.cache/fmus"), &dir)?;
    let script = root.join("cosim/bench/process_chain.py");
    let csv = dir.join("harness.csv");
    let mut best = [f64::INFINITY; 3];
    // harness's two modes are cheap: run 10 times as often, alternating,
    // for a supervision cost above the machine's noise.
    let (mut supervised, mut in_process) = (Vec::new(), Vec::new());
    let mut startup = [f64::INFINITY; 2];
    let harness_run = |extra: &[&str]| {
        let mut c = Command::new(&harness);
        c.args(["run"])
            .arg(&ssp)
            .args([
                "--step",
                "0.001",
                "--stop-time",
                "60",
                "--outputs",
                "src.y,ft1.real_out,ft2.real_out,ft3.real_out",
            ])
            .args(extra)
            .arg("--output")
            .arg(&csv);
        c
    };
    for _ in 0..repeat {
        // Supervised (the default: the simulation in a child process) and
        // in this process, one after the other under the same load.
        for _ in 0..10 {
            supervised.push(timed(&mut harness_run(&[]))?);
            in_process.push(timed(&mut harness_run(&["--in-process"]))?);
        }
        best[1] = best[1].min(timed(
            Command::new(&python)
                .arg(&script)
                .arg("fmpy")
                .arg(&ssp)
                .arg(dir.join("fmpy.csv")),
        )?);
        let lc = dir.join("libcosim");
        let _ = std::fs::remove_dir_all(&lc);
        std::fs::create_dir_all(&lc)?;
        best[2] = best[2].min(timed(
            Command::new(&python)
                .arg(&script)
                .arg("libcosim")
                .arg(&ssp)
                .arg(&lc),
        )?);
        startup[0] = startup[0].min(timed(
            Command::new(&python).args(["-c", "import fmpy.ssp.simulation, fmpy.util"]),
        )?);
        startup[1] = startup[1].min(timed(Command::new(&python).args([
            "-c",
            "import libcosimpy.CosimExecution, libcosimpy.CosimObserver",
        ]))?);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (sup_median, inp_median) = (median(&mut supervised), median(&mut in_process));
    best[0] = supervised[0];
    let in_process_best = in_process[0];
    let rows = std::fs::read_to_string(&csv)?.lines().count() - 1;
    assert_eq!(rows as u64, STEPS + 1, "harness wrote every step");
    println!("chain: CSource2 + 3 CFeedthrough2 (FMI 2), {STEPS} steps of 1 ms, CSV of every step; whole process, best of {repeat} (harness: of {})", supervised.len());
    println!("| tool | wall time | per step | interpreter + imports |");
    println!("|---|---|---|---|");
    let row = |name: &str, w: f64, s: Option<f64>| {
        println!(
            "| {name} | {w:.3} s | {:.2} µs | {} |",
            w / STEPS as f64 * 1e6,
            s.map_or("-".to_string(), |s| format!("{s:.3} s"))
        )
    };
    row(
        "harness run (streamed CSV, supervised child)",
        best[0],
        None,
    );
    row("harness run --in-process", in_process_best, None);
    row("FMPy simulate_ssp + write_csv", best[1], Some(startup[0]));
    row(
        "libcosim from_ssp_file + file observer",
        best[2],
        Some(startup[1]),
    );
    println!(
        "supervision ({} runs each, alternating): best {:+.1} ms ({:+.1} %), median {:.3} s vs {:.3} s ({:+.1} ms, {:+.1} %)",
        supervised.len(),
        (best[0] - in_process_best) * 1e3,
        (best[0] / in_process_best - 1.0) * 100.0,
        sup_median,
        inp_median,
        (sup_median - inp_median) * 1e3,
        (sup_median / inp_median - 1.0) * 100.0
    );
    println!(
        "harness is {:.0}x faster than FMPy and {:.1}x faster than libcosim, whole process",
        best[1] / best[0],
        best[2] / best[0]
    );
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
