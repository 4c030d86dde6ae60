//! The sharded sweep on a real Slurm cluster: the one-node cluster of
//! `scripts/slurm-up.sh` (started here when it is not up; root and Debian's
//! packages needed), the shipped `harness/slurm/submit.sh` with its array
//! and merge scripts, a co-simulated sweep over `dist/systems/knee_rotation.ssp`.
//! The merged rows must equal, byte for byte, those of `harness sweep --jobs 2`
//! on this machine; a task cancelled mid-run leaves no shard, the merge
//! refuses the gap, and a resubmission runs only that shard, reusing the
//! runs the cancelled task had finished. Run with `--release --include-ignored`
//! after `cargo xtask dist` (as `scripts/test.sh` does).

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use harness::sweep::slurm::{describe, Slurm};
use support::{dist_ssp as ssp, ok, run as harness, scratch as dir};

/// The cluster is shared: one Slurm test at a time.
static CLUSTER: Mutex<Option<PathBuf>> = Mutex::new(None);

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Starts (or reuses) the local cluster; its `slurm.conf`.
fn cluster_up(slot: &mut Option<PathBuf>) -> PathBuf {
    if let Some(conf) = slot {
        return conf.clone();
    }
    let o = Command::new("bash")
        .arg(root().join("scripts/slurm-up.sh"))
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "scripts/slurm-up.sh failed: {stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let conf = stdout
        .lines()
        .find_map(|l| l.strip_prefix("export SLURM_CONF="))
        .unwrap_or_else(|| panic!("slurm-up.sh printed no SLURM_CONF: {stdout}"));
    *slot = Some(PathBuf::from(conf));
    PathBuf::from(conf)
}

/// `harness/slurm/submit.sh SPEC N OUT`: (array job id if any, merge job id).
fn submit(conf: &Path, spec: &Path, n: usize, out: &Path) -> (Option<String>, String, String) {
    let o = Command::new("bash")
        .arg(root().join("harness/slurm/submit.sh"))
        .arg(spec)
        .arg(n.to_string())
        .arg(out)
        .env("SLURM_CONF", conf)
        .env("HARNESS", env!("CARGO_BIN_EXE_harness"))
        .output()
        .unwrap();
    let text = ok(o, "submit.sh");
    let id = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .map(|s| s.trim().to_string())
    };
    let merge = id("merge ").unwrap_or_else(|| panic!("no merge job id in: {text}"));
    (id("array "), merge, text)
}

fn logs(out: &Path) -> String {
    let mut s = String::new();
    if let Ok(rd) = std::fs::read_dir(out.join("logs")) {
        for e in rd.flatten() {
            s.push_str(&format!(
                "--- {}\n{}\n",
                e.path().display(),
                std::fs::read_to_string(e.path()).unwrap_or_default()
            ));
        }
    }
    s
}

const WAIT: Duration = Duration::from_secs(240);

fn cosim_spec(name: &str, stop_time: f64, samples: usize) -> String {
    format!(
        "name = \"{name}\"\nsystem = {:?}\nstop_time = {stop_time}\nvariants = [\"conventional\", \"complemented\"]\nseed = 5\n\
         [grid]\n\"leg.effort_scale\" = [0.6, 1.4]\n\"robot.coulomb_scale\" = [1.0, 2.0]\n\
         [random]\nsamples = {samples}\n\"robot.noise_seed\" = {{ int_min = 1, int_max = 100000 }}\n",
        ssp().display().to_string()
    )
}

#[test]
#[ignore = "needs root, Debian's Slurm packages and dist/ (scripts/test.sh)"]
fn a_four_shard_array_merges_to_the_rows_of_a_local_sweep() {
    let mut slot = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let conf = cluster_up(&mut slot);
    let slurm = Slurm::new(Some(conf.clone()));
    let d = dir("array");
    let spec = d.join("spec.toml");
    std::fs::write(&spec, cosim_spec("slurm-array", 12.0, 1)).unwrap();
    ok(
        harness(&["sweep", "spec.toml", "--out", "local", "--jobs", "2"], &d),
        "local sweep",
    );
    let local = std::fs::read_to_string(d.join("local/rows.csv")).unwrap();
    assert_eq!(local.lines().count(), 9, "header + 8 runs");

    let out = d.join("slurm");
    let (array, merge, text) = submit(&conf, &spec, 4, &out);
    let array = array.unwrap_or_else(|| panic!("no array submitted: {text}"));
    let tasks = slurm
        .wait(&array, WAIT)
        .unwrap_or_else(|e| panic!("{e}\n{}", logs(&out)));
    assert_eq!(tasks.len(), 4, "{}", describe(&tasks));
    assert!(
        tasks.iter().all(|t| t.state == "COMPLETED"),
        "{}\n{}",
        describe(&tasks),
        logs(&out)
    );
    let m = slurm
        .wait(&merge, WAIT)
        .unwrap_or_else(|e| panic!("{e}\n{}", logs(&out)));
    assert_eq!(m[0].state, "COMPLETED", "{}\n{}", describe(&m), logs(&out));

    // The inputs were staged once, the spec pointing at the staged archive.
    let staged = std::fs::read_to_string(out.join("stage/spec.toml")).unwrap();
    let copy = out.join("stage/knee_rotation.ssp");
    assert!(copy.is_file());
    assert!(
        staged.starts_with(&format!("system = {:?}", copy.display().to_string())),
        "{staged}"
    );
    for i in 0..4 {
        let shard = out.join(format!("shard-{i}-of-4.csv"));
        assert_eq!(
            std::fs::read_to_string(&shard).unwrap().lines().count(),
            3,
            "{}",
            shard.display()
        );
        assert!(!out.join(format!("shard-{i}-of-4.csv.partial")).exists());
    }
    let merged = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    assert_eq!(merged, local, "Slurm rows vs harness sweep --jobs 2");
    let st = ok(
        harness(
            &[
                "sweep",
                "status",
                "slurm",
                "--spec",
                "slurm/stage/spec.toml",
            ],
            &d,
        ),
        "status",
    );
    assert!(
        st.contains("present: 8 of 8") && st.contains("missing: none"),
        "{st}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
#[ignore = "needs root, Debian's Slurm packages and dist/ (scripts/test.sh)"]
fn a_task_cancelled_mid_run_is_resubmitted_alone_and_the_rows_are_the_same() {
    let mut slot = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let conf = cluster_up(&mut slot);
    let slurm = Slurm::new(Some(conf.clone()));
    let d = dir("cancel");
    let spec = d.join("spec.toml");
    // 32 runs, 8 per shard: a shard takes several seconds, long enough to
    // cancel its task after its first finished run.
    std::fs::write(&spec, cosim_spec("slurm-cancel", 20.0, 4)).unwrap();
    ok(
        harness(&["sweep", "spec.toml", "--out", "local", "--jobs", "2"], &d),
        "local sweep",
    );
    let local = std::fs::read_to_string(d.join("local/rows.csv")).unwrap();
    assert_eq!(local.lines().count(), 33, "header + 32 runs");

    let out = d.join("slurm");
    let (array, merge, text) = submit(&conf, &spec, 4, &out);
    let array = array.unwrap_or_else(|| panic!("no array submitted: {text}"));
    // Cancel task 0 once its journal holds a finished run.
    let journal = out.join("shard-0-of-4.csv.partial");
    let start = Instant::now();
    let finished_runs = |p: &Path| {
        std::fs::read_to_string(p)
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0)
    };
    while finished_runs(&journal) < 1 {
        assert!(
            start.elapsed() < WAIT,
            "task 0 never started: {}\n{}",
            describe(&slurm.tasks(&array).unwrap_or_default()),
            logs(&out)
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    slurm.cancel(&format!("{array}_0")).unwrap();
    let tasks = slurm
        .wait(&array, WAIT)
        .unwrap_or_else(|e| panic!("{e}\n{}", logs(&out)));
    let state = |i: &str| {
        tasks
            .iter()
            .find(|t| t.array_task.as_deref() == Some(i))
            .map(|t| t.state.clone())
            .unwrap_or_default()
    };
    assert_eq!(state("0"), "CANCELLED", "{}", describe(&tasks));
    for i in ["1", "2", "3"] {
        assert_eq!(
            state(i),
            "COMPLETED",
            "{}\n{}",
            describe(&tasks),
            logs(&out)
        );
    }
    // The merge depended on every task: it is cancelled, not run on a gap.
    let m = slurm.wait(&merge, WAIT).unwrap();
    assert_eq!(m[0].state, "CANCELLED", "{}", describe(&m));
    assert!(!out.join("rows.csv").exists());

    // No shard 0, only its journal with the runs it finished.
    assert!(!out.join("shard-0-of-4.csv").exists());
    let kept = finished_runs(&journal);
    assert!((1..8).contains(&kept), "{kept} runs in the journal");
    let o = harness(
        &[
            "sweep",
            "status",
            "slurm",
            "--spec",
            "slurm/stage/spec.toml",
        ],
        &d,
    );
    let st = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(!o.status.success(), "status of an incomplete sweep: {st}");
    assert!(
        st.contains("present: 24 of 32")
            && st.contains("missing: 8 (runs 0, 4, 8, 12, 16, 20, 24, 28)")
            && st.contains("missing shards (of 4): 0")
            && st.contains("shard-0-of-4.csv.partial"),
        "{st}"
    );
    let shards: Vec<String> = (1..4)
        .map(|i| format!("slurm/shard-{i}-of-4.csv"))
        .collect();
    let mut args = vec!["sweep", "merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--spec", "slurm/stage/spec.toml", "--out", "gap.csv"]);
    let o = harness(&args, &d);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success()
            && e.contains("8 of 32 runs missing: 0, 4, 8")
            && e.contains("shard(s) 0 of 4"),
        "{e}"
    );
    assert!(!d.join("gap.csv").exists());

    // Submitting again runs shard 0 only, from where its task stopped.
    let (array2, merge2, text) = submit(&conf, &spec, 4, &out);
    assert!(text.contains("reusing the staged inputs"), "{text}");
    let array2 = array2.unwrap_or_else(|| panic!("no array submitted: {text}"));
    let tasks = slurm
        .wait(&array2, WAIT)
        .unwrap_or_else(|e| panic!("{e}\n{}", logs(&out)));
    assert_eq!(
        tasks
            .iter()
            .map(|t| (t.array_task.clone(), t.state.clone()))
            .collect::<Vec<_>>(),
        vec![(Some("0".to_string()), "COMPLETED".to_string())],
        "{}",
        logs(&out)
    );
    let m = slurm
        .wait(&merge2, WAIT)
        .unwrap_or_else(|e| panic!("{e}\n{}", logs(&out)));
    assert_eq!(m[0].state, "COMPLETED", "{}\n{}", describe(&m), logs(&out));
    let log0 =
        std::fs::read_to_string(out.join(format!("logs/knee-sweep-{array2}_0.out"))).unwrap();
    assert!(
        log0.contains(&format!("{} of 32 runs", 8 - kept))
            && log0.contains(&format!("({kept} already in")),
        "{log0}"
    );
    assert!(!journal.exists());
    let merged = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    assert_eq!(
        merged, local,
        "resumed Slurm rows vs harness sweep --jobs 2"
    );
    let _ = std::fs::remove_dir_all(&d);
}
