//! Reading a modelDescription.xml of 40 000 variables (each an output with one
//! dependency), side by side with FMPy's `read_model_description` on the same
//! file when a Python with FMPy is at hand (`$PYTHON`, else `.venv/bin/python`).
//!
//! `cargo bench -p fmi_import --bench model_description`

use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi_import::ModelDescription;

const VARIABLES: usize = 40_000;

fn document(n: usize) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\" modelName=\"Big\" instantiationToken=\"{big}\">\n  <CoSimulation modelIdentifier=\"Big\"/>\n  <ModelVariables>\n    <Float64 name=\"time\" valueReference=\"0\" causality=\"independent\" variability=\"continuous\"/>\n",
    );
    for i in 1..=n {
        s.push_str(&format!(
            "    <Float64 name=\"x{i}\" valueReference=\"{i}\" causality=\"output\" variability=\"continuous\" start=\"0\" initial=\"exact\" description=\"state {i}\"/>\n"
        ));
    }
    s.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for i in 1..=n {
        s.push_str(&format!(
            "    <Output valueReference=\"{i}\" dependencies=\"{}\"/>\n",
            n + 1 - i
        ));
    }
    s.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    s
}

fn python() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("PYTHON") {
        return Some(p.into());
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    venv.is_file().then_some(venv)
}

fn main() {
    let text = document(VARIABLES);
    let path = std::env::temp_dir().join(format!("fmi_import-bench-md-{}.xml", std::process::id()));
    std::fs::write(&path, &text).expect("write the document");
    let runs = 3;
    let mut best = f64::INFINITY;
    for _ in 0..runs {
        let t = Instant::now();
        let md = ModelDescription::from_file(&path).expect("the document is valid");
        best = best.min(t.elapsed().as_secs_f64());
        assert_eq!(md.variables.len(), VARIABLES + 1);
    }
    println!(
        "fmi_import ModelDescription::from_file, {VARIABLES} variables ({} kB): {best:.3} s (best of {runs})",
        text.len() / 1000
    );
    match python() {
        Some(py) => {
            let script = "import sys, time\nfrom fmpy import read_model_description\nbest = 1e9\nfor _ in range(3):\n    t = time.perf_counter()\n    md = read_model_description(sys.argv[1], validate=False)\n    best = min(best, time.perf_counter() - t)\nassert len(md.modelVariables) == int(sys.argv[2]) + 1\nprint(f'{best:.3f}')\n";
            let out = std::process::Command::new(&py)
                .args(["-c", script])
                .arg(&path)
                .arg(VARIABLES.to_string())
                .output();
            match out {
                Ok(o) if o.status.success() => println!(
                    "FMPy read_model_description(validate=False), same file: {} s (best of 3)",
                    String::from_utf8_lossy(&o.stdout).trim()
                ),
                Ok(o) => println!(
                    "FMPy not measured: {}",
                    String::from_utf8_lossy(&o.stderr)
                        .lines()
                        .last()
                        .unwrap_or("failed")
                ),
                Err(e) => println!("FMPy not measured: {}: {e}", py.display()),
            }
        }
        None => println!("FMPy not measured: no $PYTHON and no .venv/bin/python"),
    }
    let _ = std::fs::remove_file(&path);
}
