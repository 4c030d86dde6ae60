//! The `harness info` and `harness run` command lines.

#[path = "../../cosim/tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::process::{Command, Output};

fn harness() -> Command {
    Command::new(env!("CARGO_BIN_EXE_harness"))
}

/// `harness run` of the CSource2 test FMU with `args`, and `--output FILE`
/// when given.
fn run_source(args: &[&str], output: Option<&Path>) -> Output {
    let mut cmd = harness();
    cmd.arg("run").arg(common::fmu("CSource2")).args(args);
    if let Some(out) = output {
        cmd.arg("--output").arg(out);
    }
    cmd.output().unwrap()
}

#[test]
fn run_single_fmu_writes_bare_column_names() {
    let dir = common::temp_dir("cli_single");
    let out = dir.join("out.csv");
    let st = run_source(&["--stop-time", "0.1", "--step", "0.05"], Some(&out));
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "time,y,steps");
    assert_eq!(csv.lines().count(), 4);
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("2 steps") && err.contains("real-time factor"),
        "{err}"
    );
}

#[test]
fn a_failed_run_writes_its_rows_and_exits_non_zero() {
    let dir = common::temp_dir("cli_fail");
    let out = dir.join("out.csv");
    let st = run_source(&["--step", "0.1", "--set", "fail_time=0.5"], Some(&out));
    assert!(!st.status.success());
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("t = 0.5 s")
            && err.contains("component \"CSource2\"")
            && err.contains("fmi2DoStep"),
        "{err}"
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    // Header plus t = 0 .. 0.5.
    assert_eq!(csv.lines().count(), 7, "{csv}");
}

#[test]
fn ssp_system_columns_are_component_dot_variable_and_outputs_filter() {
    let dir = common::temp_dir("cli_ssp");
    let ssd = common::write_ssd(
        &dir,
        &[
            common::Comp("src", "CSource2"),
            common::Comp("ft", "CFeedthrough2"),
        ],
        &[common::Conn("src", "y", "ft", "real_in", 2.0, 1.0)],
        &[],
        0.2,
    );
    let st = harness()
        .arg("run")
        .arg(&ssd)
        .args([
            "--outputs",
            "src.y,ft.real_out",
            "--algorithm",
            "gauss-seidel",
        ])
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let csv = String::from_utf8(st.stdout).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "time,src.y,ft.real_out");
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((v[2] - (2.0 * v[1] + 1.0)).abs() < 1e-12, "{l}");
    }
    let info = harness().arg("info").arg(&ssd).output().unwrap();
    let text = String::from_utf8(info.stdout).unwrap();
    assert!(
        text.contains("src.y -> ft.real_in  (x 2 + 1)") && text.contains("Component ft"),
        "{text}"
    );
}

#[test]
fn bad_input_gives_clear_errors() {
    let st = harness()
        .args(["run", "no/such/system.ssp"])
        .output()
        .unwrap();
    assert!(!st.status.success());
    assert!(String::from_utf8_lossy(&st.stderr).contains("no/such/system.ssp"));
    let st = run_source(&["--set", "nope=1"], None);
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(!st.status.success() && err.contains("\"nope\""), "{err}");
    let st = run_source(&["--outputs", "y,zz"], None);
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(!st.status.success() && err.contains("zz"), "{err}");
}

#[test]
fn info_lists_variables_like_fmpy() {
    let st = harness()
        .arg("info")
        .arg(common::fmu("CFeedthrough2"))
        .output()
        .unwrap();
    let text = String::from_utf8(st.stdout).unwrap();
    assert!(text.contains("FMI Version          2.0"), "{text}");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("real_in"))
        .unwrap();
    for word in ["Real", "input", "continuous", "0", "m", "Real input"] {
        assert!(line.contains(word), "{line}");
    }
}
