//! Bad input: a named error or a counted skip, never a panic or a silent fit.

mod common;

use std::path::Path;

use common::*;
use identify::{identify, read_log, IdentifyError, Options};

fn lab_folder(name: &str, seconds: f64) -> std::path::PathBuf {
    let run = simulate(drives(1.0, 1.0), seconds);
    let dir = scratch(name).join("exp");
    write_lab(&run, &dir, &[]);
    dir
}

fn edit(path: &Path, f: impl FnOnce(String) -> String) {
    let s = std::fs::read_to_string(path).unwrap();
    std::fs::write(path, f(s)).unwrap();
}

fn replace_line(path: &Path, line: usize, with: &str) {
    edit(path, |s| {
        let mut lines: Vec<String> = s.lines().map(String::from).collect();
        lines[line - 1] = with.to_string();
        lines.join("\n") + "\n"
    });
}

#[test]
fn a_missing_stream_is_named() {
    let dir = lab_folder("missing-stream", 5.0);
    std::fs::remove_file(dir.join("control_action.txt")).unwrap();
    let e = read_log(&dir, None).unwrap_err();
    assert!(
        matches!(&e, IdentifyError::MissingStream { stream, .. } if stream == "control_action"),
        "{e}"
    );
    assert!(e.to_string().contains("control_action"), "{e}");
}

#[test]
fn a_truncated_line_names_file_and_line() {
    let dir = lab_folder("truncated", 5.0);
    replace_line(
        &dir.join("joint_position.txt"),
        40,
        "1615000000\t390000000\t0.71",
    );
    let e = read_log(&dir, None).unwrap_err().to_string();
    assert!(
        e.contains("joint_position.txt:40") && e.contains("truncated"),
        "{e}"
    );
}

#[test]
fn a_non_numeric_value_names_file_line_and_field() {
    let dir = lab_folder("non-numeric", 5.0);
    replace_line(
        &dir.join("control_action.txt"),
        12,
        "1615000000\t112000000\t0.1\tx0.2\t0.3\t0.4",
    );
    let e = read_log(&dir, None).unwrap_err().to_string();
    assert!(
        e.contains("control_action.txt:12") && e.contains("control_action_1") && e.contains("x0.2"),
        "{e}"
    );
}

#[test]
fn nan_lines_are_counted_and_their_ticks_skipped() {
    let dir = lab_folder("nan", 30.0);
    let p = dir.join("control_action.txt");
    let lines: Vec<String> = std::fs::read_to_string(&p)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let mut f: Vec<String> = lines[100].split('\t').map(String::from).collect();
    f[3] = "nan".into();
    replace_line(&p, 101, &f.join("\t"));
    let log = read_log(&dir, None).unwrap();
    assert_eq!(log.counts.non_finite, 1);
    assert_eq!(log.counts.missing_command, 1);
    let id = identify(
        &[log],
        &Options {
            no_replay: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(id.logs[0].skipped["missing"] > 0);
}

#[test]
fn time_going_backwards_is_an_error() {
    let dir = lab_folder("backwards", 5.0);
    replace_line(
        &dir.join("ref_pose.txt"),
        30,
        "1615000000\t1000\t0.7\t0.7\t0.7\t0.6",
    );
    let e = read_log(&dir, None).unwrap_err();
    assert!(
        matches!(e, IdentifyError::TimeBackwards { line: 30, .. }),
        "{e}"
    );
}

#[test]
fn an_unknown_controller_kind_is_named() {
    let dir = lab_folder("unknown-controller", 5.0);
    edit(&dir.join("controller.toml"), |s| {
        s.replace("controller = \"voltage\"", "controller = \"mpc\"")
    });
    let e = read_log(&dir, None).unwrap_err();
    assert!(
        matches!(&e, IdentifyError::UnknownController { kind, .. } if kind == "mpc"),
        "{e}"
    );
}

#[test]
fn a_missing_controller_field_is_named() {
    let dir = lab_folder("no-k2", 5.0);
    edit(&dir.join("controller.toml"), |s| {
        s.replace("k2 = 0.5\n", "")
    });
    let e = read_log(&dir, None).unwrap_err().to_string();
    assert!(e.contains("k2"), "{e}");
}

#[test]
fn a_log_without_motion_is_an_error() {
    let dir = lab_folder("still", 5.0);
    // Every length held at its first value: the robot never moved.
    let p = dir.join("joint_position.txt");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split('\t').map(String::from).collect())
        .collect();
    let first = rows[0].clone();
    let mut out = header + "\n";
    for r in &rows {
        out += &format!(
            "{}\t{}\t{}\t{}\t{}\t{}\n",
            r[0], r[1], first[2], first[3], first[4], first[5]
        );
    }
    std::fs::write(&p, out).unwrap();
    let log = read_log(&dir, None).unwrap();
    let e = identify(&[log], &Options::default()).unwrap_err();
    assert!(matches!(e, IdentifyError::NoMotion { .. }), "{e}");
}

#[test]
fn a_geometry_under_which_fk_fails_is_an_error() {
    let dir = lab_folder("bad-geometry", 5.0);
    // Base and platform five times too wide: no pose has these lengths.
    let g = std::fs::read_to_string(geometry_file()).unwrap();
    let wide: String = g
        .lines()
        .map(|l| match l.split_once('=') {
            Some((k, v)) if ["R1", "R2", "R3", "Rm1", "Rm2", "Rm3"].contains(&k.trim()) => {
                format!("{k}= {}", v.trim().parse::<f64>().unwrap() * 5.0)
            }
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    let gp = dir.join("wide.toml");
    std::fs::write(&gp, wide).unwrap();
    let robot = robot::Robot::from_toml_file(&gp).unwrap();
    let log = read_log(&dir, Some(&robot)).unwrap();
    let e = identify(&[log], &Options::default()).unwrap_err();
    assert!(matches!(e, IdentifyError::FkFailed { .. }), "{e}");
}

#[test]
fn an_adapter_summary_without_the_drive_facts_is_named() {
    let run = simulate(drives(1.0, 1.0), 5.0);
    let csv = scratch("adapter-no-npv").join("live.csv");
    write_adapter(&run, &csv);
    edit(&csv.with_extension("json"), |s| {
        s.replace("newton_per_volt", "gains")
    });
    let e = read_log(&csv, None).unwrap_err().to_string();
    assert!(
        e.contains("newton_per_volt") && e.contains("live.json"),
        "{e}"
    );
    std::fs::remove_file(csv.with_extension("json")).unwrap();
    let e = read_log(&csv, None).unwrap_err().to_string();
    assert!(e.contains("summary"), "{e}");
}

#[test]
fn an_adapter_log_missing_a_column_or_with_a_short_row_is_named() {
    let run = simulate(drives(1.0, 1.0), 5.0);
    let csv = scratch("adapter-columns").join("live.csv");
    write_adapter(&run, &csv);
    let orig = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, orig.replacen("hw.u3", "hw.u9", 1)).unwrap();
    let e = read_log(&csv, None).unwrap_err().to_string();
    assert!(e.contains("hw.u3"), "{e}");
    let mut lines: Vec<&str> = orig.lines().collect();
    let short = lines[7].rsplit_once(',').unwrap().0.to_string();
    lines[7] = &short;
    std::fs::write(&csv, lines.join("\n")).unwrap();
    let e = read_log(&csv, None).unwrap_err().to_string();
    assert!(e.contains("live.csv:8") && e.contains("truncated"), "{e}");
}

#[test]
fn saturated_and_missing_ticks_are_counted() {
    let run = simulate(drives(1.0, 1.0), 30.0);
    let dir = scratch("saturated").join("exp");
    write_lab(&run, &dir, &[300, 301, 302]);
    // A short burst at the saturation on actuator 2.
    let p = dir.join("control_action.txt");
    let text = std::fs::read_to_string(&p).unwrap();
    let out: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if (1000..1010).contains(&k) {
                let mut f: Vec<String> = l.split('\t').map(String::from).collect();
                f[3] = "12.0".into();
                f.join("\t")
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(&p, out.join("\n") + "\n").unwrap();
    let log = read_log(&dir, None).unwrap();
    assert_eq!(log.counts.missing_ticks, 3);
    let id = identify(
        &[log],
        &Options {
            no_replay: true,
            ..Default::default()
        },
    )
    .unwrap();
    let l = &id.logs[0];
    assert!(l.skipped["saturated"] >= 10, "{:?}", l.skipped);
    assert!(l.skipped["missing"] >= 3, "{:?}", l.skipped);
    assert_eq!(l.ticks, l.ticks_used + l.ticks_skipped);
}
