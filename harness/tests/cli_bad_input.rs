//! `harness run` on hostile arguments: each refused by name, before running.

#[path = "../../cosim/tests/common/mod.rs"]
mod common;

use std::process::{Command, Output};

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
