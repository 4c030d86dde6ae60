//! `harness sweep`: 50 runs over Omega_lim and the patient's effort (plus a
//! seeded random sensor-noise seed), run with one and with three threads and
//! as two shards merged, give byte-identical rows. Run with `--release`.

mod support;

use std::path::Path;
use std::process::Command;

use support::{dist_ssp, ok, run, scratch as dir};

const SPEC: &str = r#"
name = "omega-lim-effort-test"
stop_time = 12.0
stop_after_loss = 1.0
variants = ["conventional", "complemented"]
seed = 11
[grid]
"controller.Omega_lim" = [1.0, 1.5, 2.0, 2.5, 3.0]
"leg.effort_scale" = { from = 0.6, to = 1.4, steps = 5 }
[random]
samples = 1
"robot.noise_seed" = { int_min = 1, int_max = 100000 }
[map]
x = "controller.Omega_lim"
y = "leg.effort_scale"
"#;

fn harness(args: &[&str], dir: &Path) -> String {
    ok(run(args, dir), "harness")
}

#[test]
fn rows_do_not_depend_on_threads_or_shards() {
    let d = dir("det");
    std::fs::write(d.join("spec.toml"), SPEC).unwrap();
    let one = harness(&["sweep", "spec.toml", "--out", "j1", "--jobs", "1"], &d);
    harness(&["sweep", "spec.toml", "--out", "j3", "--jobs", "3"], &d);
    harness(
        &[
            "sweep",
            "spec.toml",
            "--out",
            "sh",
            "--jobs",
            "2",
            "--shard",
            "0/2",
        ],
        &d,
    );
    harness(
        &[
            "sweep",
            "spec.toml",
            "--out",
            "sh",
            "--jobs",
            "2",
            "--shard",
            "1/2",
        ],
        &d,
    );
    harness(
        &[
            "sweep",
            "merge",
            "sh/shard-0-of-2.csv",
            "sh/shard-1-of-2.csv",
            "--out",
            "merged.csv",
            "--spec",
            "spec.toml",
        ],
        &d,
    );

    let rows = std::fs::read_to_string(d.join("j1/rows.csv")).unwrap();
    assert_eq!(rows.lines().count(), 51, "header + 50 runs");
    assert_eq!(
        rows,
        std::fs::read_to_string(d.join("j3/rows.csv")).unwrap(),
        "--jobs 1 vs --jobs 3"
    );
    assert_eq!(
        rows,
        std::fs::read_to_string(d.join("merged.csv")).unwrap(),
        "two merged shards"
    );
    let shard0 = std::fs::read_to_string(d.join("sh/shard-0-of-2.csv")).unwrap();
    assert_eq!(shard0.lines().count(), 26);
    assert!(d.join("j1/map.png").exists() && d.join("merged.png").exists());

    // Columns: run, variant, point, the parameters, the report.json numbers.
    let header: Vec<&str> = rows.lines().next().unwrap().split(',').collect();
    assert_eq!(
        &header[..5],
        &[
            "run",
            "variant",
            "point",
            "controller.Omega_lim",
            "leg.effort_scale"
        ]
    );
    for key in [
        "lost_control",
        "lost_control_time",
        "avoidance_periods",
        "mae_mm",
        "mape_percent",
        "avr_n",
        "mae_mm_summed",
        "min_true_omega_deg",
        "warning_time_s",
    ] {
        assert!(header.contains(&key), "{key}");
    }
    // Both controllers of a point see the same patient (same random draw).
    let body: Vec<Vec<&str>> = rows
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    for pair in body.chunks(2) {
        assert_eq!(pair[0][2], pair[1][2]);
        assert_eq!(&pair[0][3..6], &pair[1][3..6]);
        assert_eq!((pair[0][1], pair[1][1]), ("conventional", "complemented"));
    }
    // The stronger the push, the more often the conventional controller loses control.
    let lost_at = |variant: &str, effort: &str| {
        body.iter()
            .filter(|r| r[1] == variant && r[4] == effort && r[6] == "1")
            .count()
    };
    assert!(
        lost_at("conventional", "1.4") > lost_at("conventional", "0.6"),
        "{one}"
    );
    assert!(one.contains("loss-of-control rate by leg.effort_scale"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn merge_rejects_duplicates_and_gaps_and_specs_are_checked() {
    let d = dir("merge");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        d.join("a.csv"),
        "run,variant,point\n0,conventional,0\n1,complemented,0\n",
    )
    .unwrap();
    std::fs::write(d.join("b.csv"), "run,variant,point\n1,complemented,0\n").unwrap();
    std::fs::write(d.join("c.csv"), "run,x\n2,1\n").unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_harness"))
            .args(args)
            .current_dir(&d)
            .output()
            .unwrap()
    };
    let o = run(&[
        "sweep",
        "merge",
        "a.csv",
        "b.csv",
        "--out",
        "o.csv",
        "--partial",
    ]);
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("run 1 appears twice")
    );
    // Without the spec nothing says the set is complete: refused unless partial.
    let o = run(&["sweep", "merge", "a.csv", "--out", "o.csv"]);
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--spec"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = run(&[
        "sweep",
        "merge",
        "a.csv",
        "c.csv",
        "--out",
        "o.csv",
        "--partial",
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("another header"));
    std::fs::write(
        d.join("bad.toml"),
        "name = \"x\"\n[grid]\n\"leg.effort_scale\" = { from = 0, to = 1, steps = 0.5 }\n",
    )
    .unwrap();
    let o = run(&["sweep", "bad.toml"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && e.contains("bad.toml") && e.contains("grid.leg.effort_scale"),
        "{e}"
    );
    std::fs::write(d.join("bad2.toml"), "name = \"x\"\nvariants = [\"fast\"]\n").unwrap();
    let e = String::from_utf8_lossy(&run(&["sweep", "bad2.toml"]).stderr).into_owned();
    assert!(e.contains("variants") && e.contains("fast"), "{e}");
    let o = run(&["sweep", "bad2.toml", "--shard", "2/2"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--shard"));
    // An unknown parameter is named with the run it broke.
    std::fs::write(
        d.join("bad3.toml"),
        "name = \"x\"\nstop_time = 0.05\n[grid]\n\"robot.warp\" = [1.0]\n",
    )
    .unwrap();
    let e =
        String::from_utf8_lossy(&run(&["sweep", "bad3.toml", "--out", "o3"]).stderr).into_owned();
    assert!(e.contains("robot.warp") && e.contains("run 0"), "{e}");
}

/// The same sweep machinery over the co-simulation of the SSP (when `cargo
/// xtask dist` has written it): deterministic over threads, FMU names.
#[test]
fn a_co_simulation_sweep_is_deterministic_too() {
    let ssp = dist_ssp();
    let d = dir("cosim");
    let spec = format!(
        "name = \"cosim\"\nsystem = {:?}\nstop_time = 12.0\nvariants = [\"conventional\", \"complemented\"]\n[grid]\n\"leg.effort_scale\" = [0.6, 1.4]\n\"robot.coulomb_scale\" = [1.0, 2.0]\n",
        ssp.display().to_string()
    );
    std::fs::write(d.join("spec.toml"), spec).unwrap();
    harness(&["sweep", "spec.toml", "--out", "a", "--jobs", "1"], &d);
    harness(&["sweep", "spec.toml", "--out", "b", "--jobs", "2"], &d);
    let a = std::fs::read_to_string(d.join("a/rows.csv")).unwrap();
    assert_eq!(a, std::fs::read_to_string(d.join("b/rows.csv")).unwrap());
    assert_eq!(a.lines().count(), 9);
    let body: Vec<Vec<&str>> = a.lines().skip(1).map(|l| l.split(',').collect()).collect();
    // Conventional at the strong push loses control; at the weak one it does not.
    assert!(
        body.iter()
            .any(|r| r[1] == "conventional" && r[3] == "1.4" && r[5] == "1"),
        "{a}"
    );
    assert!(
        body.iter()
            .all(|r| !(r[1] == "conventional" && r[3] == "0.6") || r[5] == "0"),
        "{a}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
