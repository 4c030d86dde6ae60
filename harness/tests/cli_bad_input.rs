//! `harness run` on hostile arguments: each refused by name, before running.

#[path = "../../cosim/tests/common/mod.rs"]
mod common;

use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn run_source(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .arg(common::fmu("CSource2"))
        .args(args)
        .output()
        .unwrap()
}

fn refused(args: &[&str], needles: &[&str]) {
    let o = run_source(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} ran: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {err}");
    }
    assert!(o.stdout.is_empty(), "{args:?} wrote to stdout");
}

#[test]
fn non_finite_times_and_steps_are_refused_by_name() {
    refused(
        &["--stop-time", "inf"],
        &["stop time inf s", "not a finite number"],
    );
    refused(&["--start-time", "NaN"], &["start time NaN s"]);
    refused(&["--step", "nan"], &["step NaN s"]);
    refused(&["--stop-time=-inf"], &["stop time -inf s"]);
}

#[test]
fn a_run_of_more_than_2_pow_53_steps_is_refused_before_it_starts() {
    refused(
        &["--stop-time", "1e308", "--step", "1e-3"],
        &[
            "to 1e308 s in steps of 1e-3 s",
            "more than 2^53 = 9007199254740992 steps",
        ],
    );
}

#[test]
fn a_usage_error_leaves_an_existing_output_untouched() {
    let dir = common::temp_dir("keep_output");
    let out = dir.join("old.csv");
    std::fs::write(&out, "time,y\n0,1\n").unwrap();
    let o = run_source(&[
        "--stop-time",
        "1",
        "--outputs",
        "no_such_variable",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "time,y\n0,1\n");
    let o = run_source(&["--stop-time=-1", "--output", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "time,y\n0,1\n");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "no temporary file left"
    );
}

#[test]
fn an_unwritable_output_is_found_before_the_run() {
    let o = run_source(&["--stop-time", "1e6", "--output", "/nonexistent-dir/out.csv"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("/nonexistent-dir/out.csv"), "{err}");
    assert!(!err.contains("steps"), "the run started: {err}");
}

#[cfg(unix)]
#[test]
fn sigint_and_sigterm_keep_every_row_and_say_where_the_run_stopped() {
    for (sig, name) in [(libc_sig::SIGINT, "SIGINT"), (libc_sig::SIGTERM, "SIGTERM")] {
        let dir = common::temp_dir(&format!("signal_{name}"));
        let out = dir.join("out.csv");
        let child = Command::new(env!("CARGO_BIN_EXE_harness"))
            .arg("run")
            .arg(common::fmu("CSource2"))
            .args(["--stop-time", "1e7", "--step", "1e-3", "--output"])
            .arg(&out)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Until rows reach the file (the writer's buffer is 256 kB).
        let tmp = dir.join(format!(".out.csv.{}.partial", child.id()));
        for _ in 0..200 {
            if std::fs::metadata(&tmp).is_ok_and(|m| m.len() > 0) {
                break;
            }
            std::thread::sleep(Duration::from_millis(25));
        }
        let status = Command::new("kill")
            .args([format!("-{sig}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{err}");
        assert!(err.contains(&format!("stopped by {name} at t = ")), "{err}");
        let csv = std::fs::read_to_string(&out).unwrap();
        let rows = csv.lines().count() - 1;
        assert!(rows > 1000, "{rows} rows");
        assert!(
            err.contains(&format!("the {rows} rows up to t = ")),
            "{err}"
        );
        // Every row is whole and in order.
        let times: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert!(times.windows(2).all(|w| w[1] > w[0]));
        assert!(csv.ends_with('\n'));
    }
}

#[cfg(unix)]
mod libc_sig {
    pub const SIGINT: i32 = 2;
    pub const SIGTERM: i32 = 15;
}

fn run_fmu(fmu: &str, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .arg(common::fmu(fmu))
        .args(["--stop-time", "0.2"])
        .args(args)
        .output()
        .unwrap()
}

fn fails_with(o: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "ran: {err}");
    for n in needles {
        assert!(err.contains(n), "{n:?} not in: {err}");
    }
}

#[test]
fn single_fmu_errors_name_the_variable_and_what_is_wrong() {
    let ft = "CShapes3";
    fails_with(
        &run_fmu(ft, &["--set", "nope=1"]),
        &["variable \"nope\": no such variable in", "CShapes3.fmu"],
    );
    fails_with(
        &run_fmu(ft, &["--outputs", "h,nope.x"]),
        &["variable \"nope.x\": no such variable"],
    );
    fails_with(
        &run_fmu(ft, &["--set", "A=1"]),
        &["variable \"A\": is a Float64 array of shape [2,2]; give every element as an array literal"],
    );
    fails_with(
        &run_fmu(ft, &["--set", "A=[1,2,3]"]),
        &["variable \"A\": has shape [2,2] (4 elements), the literal has shape [3] (3 elements)"],
    );
    fails_with(
        &run_fmu(ft, &["--set", "A=[[1,2],[3]]"]),
        &["variable \"A\"", "ragged array literal"],
    );
    fails_with(
        &run_fmu(ft, &["--set", "u=[1,2,3]"]),
        &["variable \"u\": is a scalar Float64, \"[1,2,3]\" is an array literal"],
    );
    fails_with(
        &run_fmu(ft, &["--outputs", "y[2]"]),
        &["variable \"y[2]\": is an element of the array y; arrays are recorded whole"],
    );
    fails_with(
        &run_fmu(ft, &["--set", "u=abc"]),
        &["variable \"u\": \"abc\" is not a valid Float64 value"],
    );
    fails_with(
        &run_fmu(ft, &["--outputs", "tick"]),
        &["variable \"tick\": is a Clock; clocked", "not supported"],
    );
}

#[test]
fn aliases_are_listed_and_recordable_under_every_name() {
    let info = Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("info")
        .arg(common::fmu("CShapes3"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(
        text.lines()
            .any(|l| l.trim_start().starts_with("h_ft") && l.contains("(alias of h)")),
        "{text}"
    );
    assert!(text.contains("Float64[2,2]"), "{text}");
    let o = run_fmu("CShapes3", &["--outputs", "h_ft,h", "--set", "u=1.5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8_lossy(&o.stdout);
    assert_eq!(csv.lines().next(), Some("time,h_ft,h"));
    assert_eq!(csv.lines().nth(1), Some("0,3,3"));
    // Every output is recorded by default, an array as one column per element.
    let o = run_fmu("CShapes3", &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("not recorded"), "{err}");
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).lines().next(),
        Some("time,h,h_ft,y[1],y[2],y[3]")
    );
}

#[test]
fn ssp_errors_name_the_component_and_dotted_component_names_resolve() {
    let dir = common::temp_dir("dotted");
    let ssd = common::write_ssd(
        &dir,
        &[
            common::Comp("a.b", "CSource2"),
            common::Comp("a", "CFeedthrough2"),
        ],
        &[common::Conn("a.b", "y", "a", "real_in", 1.0, 0.0)],
        &[],
        0.2,
    );
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_harness"))
            .arg("run")
            .arg(&ssd)
            .args(["--step", "0.1"])
            .args(args)
            .output()
            .unwrap()
    };
    let o = run(&["--outputs", "a.b.y,a.real_out"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).lines().next(),
        Some("time,a.b.y,a.real_out")
    );
    fails_with(
        &run(&["--outputs", "a.b.nope"]),
        &["component \"a.b\", variable \"nope\": no such variable"],
    );
    fails_with(
        &run(&["--outputs", "c.y"]),
        &["\"c.y\": no component", "components: a.b, a"],
    );
    fails_with(
        &run(&["--set", "y=1"]),
        &["\"y\": no component", "write component.variable"],
    );
}

#[test]
fn a_discarded_step_is_retried_from_the_saved_state_in_halves() {
    // k = 50: explicit Euler needs k h <= 1, so a 0.05 s step is discarded
    // twice before 4 steps of 0.0125 s make it: x = (1 - 0.625)^4 per step.
    let o = run_fmu("CStiff2", &["--step", "0.05", "--retry-discarded", "3"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("component \"CStiff2\" discarded 12 steps, each retried from its saved state in two halves"),
        "{err}"
    );
    let csv = String::from_utf8_lossy(&o.stdout);
    let x: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(x.len(), 5);
    for (k, v) in x.iter().enumerate() {
        let want = 0.375f64.powi(4 * k as i32);
        assert!(
            (v - want).abs() <= 1e-12 * want,
            "x[{k}] = {v}, want {want}"
        );
    }
    // Without retries, or with too few halvings, the discard ends the run by name.
    fails_with(
        &run_fmu("CStiff2", &["--step", "0.05"]),
        &["discarded the step to t = 0.05", "--retry-discarded N"],
    );
    fails_with(
        &run_fmu("CStiff2", &["--step", "0.05", "--retry-discarded", "1"]),
        &["after 1 halvings"],
    );
}
