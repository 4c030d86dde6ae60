//! `harness run` and `harness info` on FMI 3 types exactly: integers of
//! every width end to end (UInt64 up to 2^64 - 1), Float32 as f32, String
//! and Binary recorded, arrays as `name[i]` / `name[i,j]` columns set from
//! literals or CSV columns, structural parameters resized in configuration
//! mode.

#[path = "../../cosim/tests/common/mod.rs"]
mod common;

use std::process::{Command, Output};

fn harness(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(args)
        .output()
        .unwrap()
}

fn run(fmu: &str, args: &[&str]) -> Vec<Vec<String>> {
    let path = common::fmu(fmu);
    let mut all = vec!["run", path.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = harness(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    parse_csv(&String::from_utf8_lossy(&o.stdout))
}

/// RFC 4180 fields (quoted fields may hold commas and doubled quotes).
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|line| {
            let mut fields = vec![String::new()];
            let (mut quoted, mut chars) = (false, line.chars().peekable());
            while let Some(c) = chars.next() {
                match (c, quoted) {
                    ('"', true) if chars.peek() == Some(&'"') => {
                        chars.next();
                        fields.last_mut().unwrap().push('"');
                    }
                    ('"', _) => quoted = !quoted,
                    (',', false) => fields.push(String::new()),
                    (c, _) => fields.last_mut().unwrap().push(c),
                }
            }
            fields
        })
        .collect()
}

fn column<'a>(rows: &'a [Vec<String>], name: &str) -> Vec<&'a str> {
    let j = rows[0]
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", rows[0]));
    rows[1..].iter().map(|r| r[j].as_str()).collect()
}

#[test]
fn every_scalar_type_is_set_and_recorded_exactly() {
    let rows = run(
        "CFeedthrough3",
        &[
            "--stop-time",
            "0.1",
            "--set",
            "uint64_in=18446744073709551615",
            "--set",
            "int64_in=-9223372036854775808",
            "--set",
            "uint32_in=4294967295",
            "--set",
            "int8_in=-128",
            "--set",
            "float32_in=0.1",
            "--set",
            "string_in=a, \"quoted\" text",
            "--set",
            "binary_in=0xDEADbeef00",
        ],
    );
    let last = |n: &str| column(&rows, n)[1].to_string();
    assert_eq!(last("uint64_out"), "18446744073709551615");
    assert_eq!(last("int64_out"), "-9223372036854775808");
    assert_eq!(last("uint32_out"), "4294967295");
    assert_eq!(last("int8_out"), "-128");
    // The f32 nearest 0.1, written as the shortest text that reads back to it.
    assert_eq!(last("float32_out"), "0.1");
    assert_eq!(last("string_out"), "a, \"quoted\" text");
    assert_eq!(last("binary_out"), "deadbeef00");

    // 2^63, the first UInt64 beyond i64::MAX.
    let rows = run(
        "CFeedthrough3",
        &[
            "--stop-time",
            "0.1",
            "--outputs",
            "uint64_out",
            "--set",
            "uint64_in=9223372036854775808",
        ],
    );
    assert_eq!(
        column(&rows, "uint64_out"),
        ["9223372036854775808", "9223372036854775808"]
    );
}

#[test]
fn out_of_range_and_malformed_values_are_refused_by_name() {
    let path = common::fmu("CFeedthrough3");
    for (set, needle) in [
        (
            "uint64_in=18446744073709551616",
            "variable \"uint64_in\": \"18446744073709551616\" is not a valid UInt64 value (an integer within the type's range)",
        ),
        ("uint8_in=-1", "variable \"uint8_in\": \"-1\" is not a valid UInt8"),
        ("int64_in=9223372036854775808", "variable \"int64_in\""),
        ("binary_in=0xabc", "variable \"binary_in\": \"0xabc\" is not a valid Binary value (hex digits"),
    ] {
        let o = harness(&["run", path.to_str().unwrap(), "--set", set]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{set} ran");
        assert!(err.contains(needle), "{set}: {err}");
    }
}

#[test]
fn arrays_are_recorded_set_and_resized() {
    let rows = run("CArrays3", &["--stop-time", "0.1"]);
    assert_eq!(
        rows[0],
        [
            "time",
            "y[1]",
            "y[2]",
            "y[3]",
            "x[1]",
            "x[2]",
            "x[3]",
            "counts[1]",
            "counts[2]",
            "M[1,1]",
            "M[1,2]",
            "M[1,3]",
            "M[2,1]",
            "M[2,2]",
            "M[2,3]",
            "flags[1]",
            "flags[2]",
            "f32[1]",
            "f32[2]"
        ]
    );
    assert_eq!(rows[2][1..4], ["1.1", "2.2", "3.3"]);
    // Row-major: the last index runs fastest.
    assert_eq!(rows[1][9..15], ["11", "12", "13", "21", "22", "23"]);
    assert_eq!(
        column(&rows, "counts[2]"),
        ["18446744073709551615", "18446744073709551614"]
    );
    // The UInt64 parameter seed set above i64::MAX: counts[2] = seed - steps.
    let rows = run(
        "CArrays3",
        &[
            "--stop-time",
            "0.1",
            "--outputs",
            "counts",
            "--set",
            "seed=9223372036854775809",
        ],
    );
    assert_eq!(
        column(&rows, "counts[2]"),
        ["9223372036854775809", "9223372036854775808"]
    );

    // n resized in configuration mode (given after the arrays it sizes:
    // structural parameters are applied first), A nested, u flat.
    let rows = run(
        "CArrays3",
        &[
            "--stop-time",
            "0.1",
            "--outputs",
            "y,u",
            "--set",
            "A=[[1, 2], [3, 4]]",
            "--set",
            "u=[5, 6]",
            "--set",
            "n=2",
        ],
    );
    assert_eq!(rows[0], ["time", "y[1]", "y[2]", "u[1]", "u[2]"]);
    assert_eq!(rows[1][1..], ["17", "39", "5", "6"]);
}

#[test]
fn array_inputs_come_from_one_csv_column_per_element() {
    let dir = common::temp_dir("array_input");
    let csv = dir.join("u.csv");
    std::fs::write(&csv, "time,u[1],u[2],u[3]\n0,1,2,3\n0.1,2,4,6\n").unwrap();
    let rows = run(
        "CArrays3",
        &[
            "--stop-time",
            "0.1",
            "--step",
            "0.05",
            "--outputs",
            "u",
            "--input",
            csv.to_str().unwrap(),
        ],
    );
    // An input is recorded as the FMU reports it after the step it was
    // applied for (as FMPy records it): the value set at the step's start.
    assert_eq!(column(&rows, "u[3]"), ["3", "3", "4.5"]);
    let path = common::fmu("CArrays3");
    std::fs::write(&csv, "time,u[1],u[3]\n0,1,3\n").unwrap();
    let o = harness(&[
        "run",
        path.to_str().unwrap(),
        "--input",
        csv.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("the array input u (Float64 array of shape [3]) needs a column for every element; missing: u[2]"),
        "{err}"
    );
}

#[test]
fn info_shows_every_type_and_start_exactly() {
    for (fmu, needles) in [
        (
            "CFeedthrough3",
            &["UInt64", "Float32", "Binary", "String", "Int8"][..],
        ),
        (
            "CArrays3",
            &[
                "Float64[n]",
                "Float64[n,n]",
                "Int32[2,3]",
                "UInt64[2]",
                "18446744073709551615",
            ][..],
        ),
    ] {
        let path = common::fmu(fmu);
        let o = harness(&["info", path.to_str().unwrap()]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success());
        for n in needles {
            assert!(text.contains(n), "{n} not in {text}");
        }
    }
}
