//! `harness experiment knee-rotation` end to end (in-process engine, the
//! project's default plant and patient), asserted on the files it writes.
//! Run with `--release` (as CI does): four 60 s closed-loop runs.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("harness-exp-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_experiment(out: &Path, extra: &[&str]) -> Value {
    let bin = env!("CARGO_BIN_EXE_harness");
    let mut cmd = Command::new(bin);
    cmd.args([
        "experiment",
        "knee-rotation",
        "--engine",
        "in-process",
        "--out",
    ])
    .arg(out)
    .args(extra);
    let o = cmd.output().expect("harness runs");
    assert!(
        o.status.success(),
        "harness experiment failed: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("in-process"),
        "the output must say which engine ran: {text}"
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

/// A CSV as (header, rows of numbers); `true`/`false` as 1/0.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|f| match f {
                    "true" => 1.0,
                    "false" => 0.0,
                    _ => f.parse().unwrap(),
                })
                .collect()
        })
        .collect();
    (header, rows)
}

fn col(h: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let j = h
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r[j]).collect()
}

/// MAE (mm), MAPE (%), AVR (N) and the period count, written here from the
/// paper's equations (16)-(18) without the controller crate: periods are
/// maximal runs of cycles with any dIota != 0; per period the mean over its
/// samples; then the mean over the periods and the four actuators.
fn independent_metrics(csv: &Path) -> (usize, f64, f64, f64) {
    let (h, rows) = read_csv(csv);
    let cycles = col(&h, &rows, "controller.cycles");
    let keep: Vec<usize> = (0..rows.len())
        .filter(|&i| cycles[i] > 0.0 && (i == 0 || cycles[i] != cycles[i - 1]))
        .collect();
    let get = |n: &str| -> Vec<f64> {
        let c = col(&h, &rows, n);
        keep.iter().map(|&i| c[i]).collect()
    };
    let qa: Vec<Vec<f64>> = (1..=4)
        .map(|i| get(&format!("controller.q{i}_a")))
        .collect();
    let qd: Vec<Vec<f64>> = (1..=4)
        .map(|i| get(&format!("controller.q{i}_d")))
        .collect();
    let tau: Vec<Vec<f64>> = (1..=4)
        .map(|i| get(&format!("controller.tau{i}")))
        .collect();
    let di: Vec<Vec<f64>> = (1..=4)
        .map(|i| get(&format!("controller.dIota{i}")))
        .collect();
    let n = keep.len();
    let active: Vec<bool> = (0..n).map(|j| (0..4).any(|i| di[i][j] != 0.0)).collect();
    let mut periods = Vec::new();
    let mut j = 0;
    while j < n {
        if active[j] {
            let s = j;
            while j < n && active[j] {
                j += 1;
            }
            periods.push((s, j));
        } else {
            j += 1;
        }
    }
    let (mut mae, mut mape, mut avr) = (0.0, 0.0, 0.0);
    for &(s, e) in &periods {
        for i in 0..4 {
            let len = (e - s) as f64;
            mae += (s..e).map(|k| (qd[i][k] - qa[i][k]).abs()).sum::<f64>() / len;
            mape += (s..e)
                .map(|k| ((qd[i][k] - qa[i][k]) / qa[i][k]).abs())
                .sum::<f64>()
                / len
                * 100.0;
            let from = s.max(1);
            avr += (from..e)
                .map(|k| (tau[i][k] - tau[i][k - 1]).abs())
                .sum::<f64>()
                / (e - from) as f64;
        }
    }
    let d = 4.0 * periods.len() as f64;
    (periods.len(), mae / d * 1e3, mape / d, avr / d)
}

#[test]
fn conventional_loses_control_complemented_keeps_it_within_the_papers_bounds() {
    let out = out_dir("main");
    let rep = run_experiment(&out, &[]);
    for f in [
        "conventional.csv",
        "complemented.csv",
        "report.md",
        "fig09_height_z.png",
        "fig10_min_omega_conventional.png",
        "fig11_min_omega_complemented.png",
        "fig12_moment_mz.png",
        "fig13_limb2_actuator.png",
    ] {
        let bytes = std::fs::read(out.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        if f.ends_with(".png") {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f} is not a PNG");
        }
    }
    let conv = &rep["conventional"];
    assert_eq!(conv["lost_control"], true, "{conv}");
    assert!(conv["lost_control_time"].as_f64().unwrap() > 5.0);
    assert!(
        conv["warning_time_s"].as_f64().unwrap() >= 0.0,
        "min Omega_c warned before the loss"
    );

    let lim = rep["complemented"]["omega_lim_deg"].as_f64().unwrap();
    // The published algorithm keeps control, far from the singularity.
    let publ = &rep["complemented"];
    assert_eq!(publ["lost_control"], false, "{publ}");
    assert!(publ["lost_control_time"].is_null() && publ["warning_time_s"].is_null());
    assert!(
        publ["min_true_omega_deg"].as_f64().unwrap() > lim / 2.0,
        "{publ}"
    );
    assert!(publ["avoidance_periods"].as_u64().unwrap() >= 1);
    assert!(
        publ["mae_mm"].as_f64().unwrap() < 2.5 && publ["mape_percent"].as_f64().unwrap() < 0.4,
        "{publ}"
    );
    // With Table A.1's v_d = 10 mm/s every Δι step moves tau4 by Kp4 v_d t_s = 25.5 N,
    // so the published AVR exceeds 5 N here (see harness/README.md); the option
    // with v_d = 4 mm/s meets all three bounds of the paper.
    let slow = &rep["complemented_slow_vd"];
    assert_eq!(slow["lost_control"], false, "{slow}");
    assert!(
        slow["min_true_omega_deg"].as_f64().unwrap() > lim / 2.0,
        "{slow}"
    );
    assert!(slow["mae_mm"].as_f64().unwrap() < 2.5, "{slow}");
    assert!(slow["mape_percent"].as_f64().unwrap() < 0.4, "{slow}");
    assert!(slow["avr_n"].as_f64().unwrap() < 5.0, "{slow}");
    assert_eq!(rep["mode"]["engine"], "in-process");

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("Table 2")
            && md.contains("| MAE (mm) | 2.30 | 1.02 |")
            && md.contains("det J of the robot's true pose")
    );
    assert!(md.contains("![fig13_limb2_actuator.png](fig13_limb2_actuator.png)"));

    // The metrics recomputed here from the CSVs agree with report.json.
    for label in [
        "complemented",
        "complemented_slow_vd",
        "complemented_gate_c",
    ] {
        let (n, mae, mape, avr) = independent_metrics(&out.join(format!("{label}.csv")));
        let r = &rep[label];
        assert_eq!(
            n as u64,
            r["avoidance_periods"].as_u64().unwrap(),
            "{label}"
        );
        for (mine, key) in [(mae, "mae_mm"), (mape, "mape_percent"), (avr, "avr_n")] {
            let theirs = r[key].as_f64().unwrap();
            assert!(
                (mine - theirs).abs() <= 1e-9 * theirs.abs().max(1.0),
                "{label} {key}: {mine} vs {theirs}"
            );
        }
        let summed = r["mae_mm_summed"].as_f64().unwrap();
        assert!((summed - mae * n as f64).abs() < 1e-9 * summed.max(1.0));
    }

    // `harness report` on the written CSVs gives the same numbers.
    let again = out.join("again");
    let o = Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(["report"])
        .arg(out.join("conventional.csv"))
        .arg(out.join("complemented.csv"))
        .arg("--out")
        .arg(&again)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rep2: Value =
        serde_json::from_str(&std::fs::read_to_string(again.join("report.json")).unwrap()).unwrap();
    for label in ["conventional", "complemented"] {
        for key in [
            "lost_control",
            "lost_control_time",
            "avoidance_periods",
            "mae_mm",
            "mape_percent",
            "avr_n",
            "min_true_omega_deg",
            "warning_time_s",
        ] {
            assert_eq!(rep[label][key], rep2[label][key], "{label}.{key}");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_settings_are_named() {
    let out = out_dir("bad");
    for (arg, expect) in [
        ("robot.no_such=1", "robot.no_such"),
        ("controller.v_d=fast", "controller.v_d"),
        ("leg.effort_scale", "comp.var=value"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_harness"))
            .args([
                "experiment",
                "knee-rotation",
                "--engine",
                "in-process",
                "--stop-time",
                "0.1",
                "--set",
                arg,
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expect), "{arg}: {err}");
    }
    let o = Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(["experiment", "ankle"])
        .output()
        .unwrap();
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("unknown experiment")
    );
}

/// The co-simulation of dist/systems/knee_rotation.ssp (when `cargo xtask
/// dist` has written it): the paper's result with the FMUs too.
#[test]
fn co_simulation_of_the_ssp_shows_the_papers_result() {
    let ssp = support::dist_ssp();
    let out = out_dir("cosim");
    let o = Command::new(env!("CARGO_BIN_EXE_harness"))
        .args([
            "experiment",
            "knee-rotation",
            "--engine",
            "cosim",
            "--no-build",
            "--variants",
            "conventional,complemented,complemented_slow_vd",
            "--system",
        ])
        .arg(&ssp)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let rep: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(rep["mode"]["engine"], "co-simulation");
    let lim = rep["complemented"]["omega_lim_deg"].as_f64().unwrap();
    assert_eq!(rep["conventional"]["lost_control"], true);
    for label in ["complemented", "complemented_slow_vd"] {
        let r = &rep[label];
        assert_eq!(r["lost_control"], false, "{label}: {r}");
        assert!(
            r["min_true_omega_deg"].as_f64().unwrap() > lim / 2.0,
            "{label}: {r}"
        );
        assert!(
            r["mae_mm"].as_f64().unwrap() < 2.5 && r["mape_percent"].as_f64().unwrap() < 0.4,
            "{label}: {r}"
        );
    }
    assert!(rep["complemented_slow_vd"]["avr_n"].as_f64().unwrap() < 5.0);
    // Every variable of the three components is in the CSV.
    let header = std::fs::read_to_string(out.join("complemented.csv"))
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    for c in [
        "controller.q2_d",
        "controller.Omega_lim",
        "robot.detJ",
        "robot.actuator_coulomb4",
        "leg.Mz_ext",
        "leg.effort_scale",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
