//! `harness kinematics`: runs the real binary, checks the JSON keys, the
//! numbers against the robot library, and that bad input exits non-zero with
//! a message (never a panic).

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn harness(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("kinematics")
        .args(args)
        .output()
        .expect("run harness")
}

fn json(args: &[&str]) -> Value {
    let out = harness(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{args:?}: {e}: {}", String::from_utf8_lossy(&out.stdout)))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn fails(args: &[&str], needle: &str) {
    let out = harness(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: stderr lacks `{needle}`: {err}"
    );
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("harness-kinematics-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn ik_json_has_the_documented_keys_and_the_spec_values() {
    let v = json(&["ik", "0", "0.75", "0", "0", "--json"]);
    for key in [
        "q",
        "passive",
        "spherical",
        "within_limits",
        "omega",
        "min_omega",
        "min_pair",
        "det_j",
        "tau_g",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    let q = nums(&v["q"]);
    let want = [0.756637, 0.801115, 0.795299, 0.75];
    for k in 0..4 {
        assert!((q[k] - want[k]).abs() < 5e-7);
    }
    let p = &v["passive"];
    for key in ["q11", "q12", "q21", "q22", "q31", "q32", "q41"] {
        assert!(p[key].is_f64(), "passive.{key}");
    }
    assert!((p["q11"].as_f64().unwrap().to_degrees() - 82.405).abs() < 5e-4);
    assert_eq!(nums(&v["spherical"]).len(), 3);
    assert_eq!(v["within_limits"], Value::Bool(true));
    assert_eq!(v["min_pair"], 5);
    let omega = nums(&v["omega"]);
    assert_eq!(omega.len(), 6);
    assert!((omega[4] - 3.564).abs() < 5e-4);
    assert!((v["det_j"].as_f64().unwrap() - 0.007569).abs() < 5e-7);
    let tau = nums(&v["tau_g"]);
    assert!((tau[3] - 231.922).abs() < 5e-4);
}

#[test]
fn deg_flag_reads_angles_in_degrees() {
    let a = json(&["omega", "0", "0.75", "0", "-10", "--deg", "--json"]);
    let b = json(&[
        "omega",
        "0",
        "0.75",
        "0",
        &(-10f64).to_radians().to_string(),
        "--json",
    ]);
    assert_eq!(a["omega"], b["omega"]);
    assert!((nums(&a["omega"])[4] - 2.064).abs() < 5e-4);
}

#[test]
fn fk_returns_the_pose_with_convergence_report() {
    let v = json(&[
        "fk", "0.757841", "0.789728", "0.784452", "0.75", "--guess", "0.01", "0.74", "2", "-12",
        "--deg", "--json",
    ]);
    assert_eq!(v["converged"], Value::Bool(true));
    assert!(v["iterations"].as_u64().unwrap() >= 1);
    assert!(v["residual"].as_f64().unwrap() <= 1e-10);
    let x = nums(&v["x"]);
    assert!(x[0].abs() < 1e-5 && (x[1] - 0.75).abs() < 1e-5);
    assert!((x[3].to_degrees() + 10.0).abs() < 1e-3, "{x:?}");
    for key in ["q", "omega", "min_omega", "det_j", "tau_g", "within_limits"] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
}

#[test]
fn gravity_and_geometry_file() {
    let v = json(&["gravity", "0", "0.75", "0", "0", "--json"]);
    let tau = nums(&v["tau_g"]);
    let want = [-36.578, -29.916, -24.490, 231.922];
    for k in 0..4 {
        assert!((tau[k] - want[k]).abs() < 5e-4);
    }
    let geo = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robot/geometries/earlier.toml"
    );
    let e = json(&[
        "gravity",
        "0.0159533",
        "0.706761",
        "0.13642",
        "-0.226368",
        "--geometry",
        geo,
        "--json",
    ]);
    assert_ne!(e["q"], v["q"]);
    // Human-readable output names the quantities.
    let out = harness(&["gravity", "0", "0.75", "0", "0"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("tau_g") && text.contains("231.922"),
        "{text}"
    );
}

#[test]
fn bad_input_exits_non_zero_with_a_message() {
    fails(&["ik", "0", "abc", "0", "0"], "not a number");
    fails(&["ik", "0", "nan", "0", "0"], "not a finite number");
    fails(&["ik", "0", "0.75", "0"], "PSI");
    fails(&["ik"], "required");
    // Outside the joint limits: actuator 4 above its maximum.
    fails(&["ik", "0", "0.95", "0", "0"], "outside the joint limits");
    fails(
        &["omega", "0", "0.5", "0", "0", "--json"],
        "below its minimum",
    );
    // Unreachable lengths: FK fails cleanly.
    fails(&["fk", "0.9", "0.66", "0.66", "0.8"], "forward kinematics");
    fails(&["fk", "2.0", "0.7", "0.7", "0.75"], "outside its range");
    fails(
        &[
            "ik",
            "0",
            "0.75",
            "0",
            "0",
            "--geometry",
            "/nonexistent/geo.toml",
        ],
        "/nonexistent/geo.toml",
    );
    fails(&["map", "--x-axis", "y"], "not a pose coordinate");
    fails(
        &["map", "--x-axis", "z", "--y-axis", "z", "--no-png"],
        "two different pose coordinates",
    );
    fails(&["map", "--resolution", "1"], "resolution");
    // --ignore-limits reports the pose and exits 0.
    let v = json(&["ik", "0", "0.95", "0", "0", "--json", "--ignore-limits"]);
    assert_eq!(v["within_limits"], Value::Bool(false));
    assert!(v["limit_violation"].as_str().unwrap().contains("actuator"));
}

#[test]
fn map_writes_csv_and_png() {
    let (csv, png) = (tmp("map.csv"), tmp("map.png"));
    let v = json(&[
        "map",
        "--resolution",
        "41x11",
        "--x-range",
        "-40:0",
        "--deg",
        "--csv",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["cells"], 41 * 11);
    assert_eq!(v["det_j_changes_sign"], Value::Bool(true));
    assert!(v["min_omega"].as_f64().unwrap() < 0.5);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x_m,z_m,theta_rad,psi_rad,min_omega_deg,min_pair,det_j,within_limits,limit_margin,reachable"
    );
    assert_eq!(lines.count(), 41 * 11);
    // With --deg the default fixed pose is still the neutral pose (z = 0.75 m).
    let at = nums(&v["at"]);
    assert_eq!(at, vec![0.0, 0.75, 0.0, 0.0]);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 10_000);
}

#[test]
fn a_failed_fk_still_prints_its_json_report() {
    let out = harness(&["fk", "0.9", "0.66", "0.66", "0.8", "--json"]);
    assert!(!out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(v["x"], Value::Null);
    assert_eq!(v["converged"], Value::Bool(false));
    assert!(v["iterations"].as_u64().unwrap() >= 1);
    assert!(v["residual"].as_f64().unwrap() > 1e-3);
    assert!(v["error"].as_str().unwrap().contains("did not converge"));
    // Only the convergence keys: no pose report without a pose.
    assert_eq!(v.as_object().unwrap().len(), 5, "{v}");
}

#[test]
fn map_without_png_reports_it_and_prints_a_summary() {
    let csv = tmp("map-no-png.csv");
    let v = json(&[
        "map",
        "--x-axis",
        "psi",
        "--y-axis",
        "theta",
        "--resolution",
        "16x9",
        "--no-png",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["png"], Value::Null);
    assert_eq!(v["csv"], csv.to_str().unwrap());
    assert_eq!(
        (v["x_axis"].as_str(), v["y_axis"].as_str()),
        (Some("psi"), Some("theta"))
    );
    assert_eq!(nums(&v["resolution"]), vec![16.0, 9.0]);
    let inside = v["cells_within_limits"].as_u64().unwrap();
    assert!(inside > 0 && inside <= 144);
    assert!(v["cells_below_omega_lim"].as_u64().unwrap() <= inside);
    assert_eq!(nums(&v["min_omega_at"]).len(), 4);
    let out = harness(&[
        "map",
        "--resolution",
        "16x9",
        "--no-png",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 6, "{text}");
    assert!(lines[0].starts_with("map        min Omega over psi (16 samples) x z (9 samples)"));
    assert!(lines[4].contains("a Type II singularity is reachable"));
    assert_eq!(lines[5], format!("wrote      {}", csv.display()));
    // A PNG that cannot be written is named, after the CSV was written.
    fails(
        &[
            "map",
            "--resolution",
            "4",
            "--csv",
            csv.to_str().unwrap(),
            "--png",
            "/nonexistent/dir/m.png",
        ],
        "cannot write /nonexistent/dir/m.png",
    );
}
