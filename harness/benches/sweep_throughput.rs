//! Sweep throughput: co-simulated runs of the 60 s knee-rotation experiment
//! (`dist/systems/knee_rotation.ssp`, multi-rate Gauss-Seidel) per second
//! and per core, by `harness sweep` on this machine with 1 and 2 threads, and
//! as a job array through Slurm (`harness/slurm/sweep-array.sbatch`) with 1
//! task at a time (`--array=...%1`) and with 2 at once; the scheduler's cost
//! per task is the difference. The merged rows of each Slurm array must
//! equal the local rows byte for byte.
//!
//!     bash scripts/slurm-up.sh        # prints: export SLURM_CONF=...
//!     export SLURM_CONF=/tmp/knee-slurm/slurm.conf
//!     cargo bench -p harness --bench sweep_throughput [-- --seeds 8 --shards 8 --rounds 3]
//!
//! `HARNESS=PATH` runs another `harness` binary instead of this build's.
//!
//! Figures on the 2-core build machine are in harness/README.md.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use harness::sweep::slurm::{describe, Slurm};

struct Options {
    runs: usize,
    shards: usize,
    rounds: usize,
    stop_time: f64,
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        runs: 16,
        shards: 8,
        rounds: 3,
        stop_time: 60.0,
        out: std::env::temp_dir().join(format!("sweep-throughput-{}", std::process::id())),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            // Both controllers per noise seed: two runs each.
            "--seeds" => {
                o.runs = 2 * value("--seeds")?
                    .parse::<usize>()
                    .map_err(|e| format!("--seeds: {e}"))?
            }
            "--shards" => {
                o.shards = value("--shards")?
                    .parse()
                    .map_err(|e| format!("--shards: {e}"))?
            }
            "--rounds" => {
                o.rounds = value("--rounds")?
                    .parse()
                    .map_err(|e| format!("--rounds: {e}"))?
            }
            "--stop-time" => {
                o.stop_time = value("--stop-time")?
                    .parse()
                    .map_err(|e| format!("--stop-time: {e}"))?
            }
            "--out" => o.out = PathBuf::from(value("--out")?),
            // cargo bench passes --bench to every bench binary.
            "--bench" => {}
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if o.runs == 0 || o.shards == 0 || o.shards > o.runs || o.rounds == 0 {
        return Err(
            "--seeds and --rounds must be at least 1, --shards between 1 and twice --seeds".into(),
        );
    }
    Ok(o)
}

fn run_local(harness: &Path, spec: &Path, out: &Path, jobs: usize) -> Result<f64, String> {
    let start = Instant::now();
    let o = Command::new(harness)
        .args([
            "sweep",
            &spec.to_string_lossy(),
            "--out",
            &out.to_string_lossy(),
        ])
        .args(["--jobs", &jobs.to_string()])
        .output()
        .map_err(|e| format!("{}: {e}", harness.display()))?;
    let wall = start.elapsed().as_secs_f64();
    if !o.status.success() {
        return Err(format!(
            "harness sweep --jobs {jobs}: {}",
            String::from_utf8_lossy(&o.stderr)
        ));
    }
    Ok(wall)
}

/// The shards as separate `harness sweep --shard` processes, one after
/// another: what a task costs without the scheduler.
fn run_local_shards(harness: &Path, spec: &Path, out: &Path, shards: usize) -> Result<f64, String> {
    let start = Instant::now();
    for i in 0..shards {
        let o = Command::new(harness)
            .args([
                "sweep",
                &spec.to_string_lossy(),
                "--out",
                &out.to_string_lossy(),
            ])
            .args(["--jobs", "1", "--shard", &format!("{i}/{shards}")])
            .output()
            .map_err(|e| format!("{}: {e}", harness.display()))?;
        if !o.status.success() {
            return Err(format!(
                "harness sweep --shard {i}/{shards}: {}",
                String::from_utf8_lossy(&o.stderr)
            ));
        }
    }
    Ok(start.elapsed().as_secs_f64())
}

/// Submits the array (at most `at_once` tasks running), waits, merges; the
/// wall time from submission until the last task finished.
fn run_slurm(
    slurm: &Slurm,
    harness: &Path,
    spec: &Path,
    shards: usize,
    out: &Path,
    at_once: Option<usize>,
) -> Result<f64, String> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("slurm/sweep-array.sbatch");
    std::fs::create_dir_all(out.join("logs")).map_err(|e| e.to_string())?;
    let array = match at_once {
        Some(k) => format!("--array=0-{}%{k}", shards - 1),
        None => format!("--array=0-{}", shards - 1),
    };
    let options = vec![
        array,
        format!("--output={}/logs/%A_%a.out", out.display()),
        format!("--export=ALL,HARNESS={}", harness.display()),
        format!("--chdir={}", out.display()),
    ];
    let args = vec![
        spec.display().to_string(),
        shards.to_string(),
        out.display().to_string(),
    ];
    let start = Instant::now();
    let job = slurm
        .submit(&options, &script, &args)
        .map_err(|e| e.to_string())?;
    let tasks = slurm
        .wait(&job, Duration::from_secs(1800))
        .map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    if tasks.iter().any(|t| t.state != "COMPLETED") {
        return Err(format!("array {job}: {}", describe(&tasks)));
    }
    let mut merge = Command::new(harness);
    merge.args(["sweep", "merge"]);
    for i in 0..shards {
        merge.arg(out.join(format!("shard-{i}-of-{shards}.csv")));
    }
    let o = merge
        .arg("--spec")
        .arg(spec)
        .arg("--out")
        .arg(out.join("rows.csv"))
        .output()
        .map_err(|e| e.to_string())?;
    if !o.status.success() {
        return Err(format!("merge: {}", String::from_utf8_lossy(&o.stderr)));
    }
    Ok(wall)
}

fn main() {
    if let Err(e) = bench() {
        eprintln!("sweep_throughput: {e}");
        std::process::exit(1);
    }
}

fn bench() -> Result<(), String> {
    let o = options()?;
    // `HARNESS=PATH` measures another build (side by side with this one).
    let harness = std::env::var_os("HARNESS")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_harness")));
    println!("harness: {}", harness.display());
    let ssp = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist/systems/knee_rotation.ssp");
    if !ssp.is_file() {
        return Err(format!("{} missing: run `cargo xtask dist`", ssp.display()));
    }
    let slurm = Slurm::from_env();
    if slurm.conf().is_none() {
        return Err("SLURM_CONF is not set: start the local cluster with `bash scripts/slurm-up.sh` and export what it prints".into());
    }
    let _ = std::fs::remove_dir_all(&o.out);
    std::fs::create_dir_all(&o.out).map_err(|e| e.to_string())?;
    // The default experiment over sensor-noise seeds, both controllers.
    let spec_text = format!(
        "name = \"throughput\"\nsystem = {:?}\nstop_time = {}\nvariants = [\"conventional\", \"complemented\"]\nseed = 3\n\
         [random]\nsamples = {}\n\"robot.noise_seed\" = {{ int_min = 1, int_max = 1000000 }}\n",
        ssp.display().to_string(),
        o.stop_time,
        o.runs / 2
    );
    let spec = o.out.join("spec.toml");
    std::fs::write(&spec, spec_text).map_err(|e| e.to_string())?;
    let per_task = o.runs as f64 / o.shards as f64;
    println!(
        "sweep throughput: {} co-simulated runs of {} s (knee_rotation.ssp), {} array tasks of {per_task} runs",
        o.runs, o.stop_time, o.shards
    );
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load average before: {}", load().trim());
    // Unpack the archive into the cache once, outside the timings.
    run_local(&harness, &spec, &o.out.join("warm-up"), 2)?;

    // Each configuration once per round, interleaved so that other load on
    // the machine falls on all alike; the best of the rounds counts.
    let mut best = [f64::INFINITY; 5];
    for round in 0..o.rounds {
        for d in ["local-1", "local-2", "local-shards", "slurm-1", "slurm-2"] {
            let _ = std::fs::remove_dir_all(o.out.join(d));
        }
        let walls = [
            run_local(&harness, &spec, &o.out.join("local-1"), 1)?,
            run_local(&harness, &spec, &o.out.join("local-2"), 2)?,
            run_local_shards(&harness, &spec, &o.out.join("local-shards"), o.shards)?,
            run_slurm(
                &slurm,
                &harness,
                &spec,
                o.shards,
                &o.out.join("slurm-1"),
                Some(1),
            )?,
            run_slurm(
                &slurm,
                &harness,
                &spec,
                o.shards,
                &o.out.join("slurm-2"),
                None,
            )?,
        ];
        println!(
            "round {}: {}",
            round + 1,
            walls
                .iter()
                .map(|w| format!("{w:.2} s"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for (b, w) in best.iter_mut().zip(walls) {
            *b = b.min(w);
        }
    }
    let [local1, local2, shards1, slurm1, slurm2] = best;

    let rows =
        |d: &str| std::fs::read_to_string(o.out.join(d).join("rows.csv")).unwrap_or_default();
    let reference = rows("local-1");
    for d in ["local-2", "slurm-1", "slurm-2"] {
        if rows(d) != reference {
            return Err(format!("{d}/rows.csv differs from local-1/rows.csv"));
        }
    }
    println!("load average after: {}", load().trim());
    println!(
        "rows: the four runs' rows.csv are byte-identical ({} rows)",
        reference.lines().count() - 1
    );
    println!();
    println!("best of {} rounds:", o.rounds);
    println!("| where | cores | wall time | runs/s | runs/s per core |");
    println!("|---|---|---|---|---|");
    let r = o.runs as f64;
    for (name, cores, wall) in [
        ("local `harness sweep`", 1, local1),
        ("local `harness sweep`", 2, local2),
        ("local, one process per shard", 1, shards1),
        ("Slurm array", 1, slurm1),
        ("Slurm array", 2, slurm2),
    ] {
        println!(
            "| {name} | {cores} | {wall:.2} s | {:.2} | {:.2} |",
            r / wall,
            r / wall / cores as f64
        );
    }
    // Tasks run one after another on each core: the extra wall time spread over the tasks per core.
    let over1 = (slurm1 - local1) / o.shards as f64;
    let over2 = (slurm2 - local2) / (o.shards as f64 / 2.0);
    let run_s = local1 / r;
    println!();
    println!("one run on one core: {run_s:.3} s");
    let per_process = (shards1 - local1) / o.shards as f64;
    println!(
        "extra wall time per array task over one local process: {over1:.2} s on 1 core, {over2:.2} s on 2 cores"
    );
    println!("  a process per shard without Slurm (start, spec, SSP, FMUs): {per_process:.2} s");
    println!(
        "  Slurm itself (dispatch, slurmstepd, batch shell, completion): {:.2} s",
        over1 - per_process
    );
    let overhead = over1.max(over2).max(0.0);
    println!();
    println!(
        "runs per hour on N cores, tasks of k runs (k * {run_s:.3} s + {overhead:.2} s each):"
    );
    for k in [1usize, 10, 100] {
        let per_core_hour = 3600.0 * k as f64 / (k as f64 * run_s + overhead);
        println!("  k = {k:>3}: {per_core_hour:>8.0} x N");
    }
    let _ = std::fs::remove_dir_all(&o.out);
    Ok(())
}
