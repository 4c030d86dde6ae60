//! `harness run` with FMUs that take their process down (SIGSEGV, abort,
//! exit(0), exit(3)) inside a call: the simulation runs in a supervised
//! child process, so the command reports it by name, keeps every row
//! computed before, and exits non-zero.

#[path = "../../cosim/tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::process::{Command, Output};

fn harness(fmu: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .arg(fmu)
        .args(args)
        .output()
        .unwrap()
}

/// The CSV's rows: `time,y` with y = time, every 1 ms from 0.
fn check_rows(csv: &str, rows: usize) {
    assert!(csv.starts_with("time,y\n"), "{}", &csv[..csv.len().min(80)]);
    assert!(csv.ends_with('\n'));
    let body: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(body.len(), rows);
    for (k, line) in body.iter().enumerate() {
        let (t, y) = line.split_once(',').unwrap();
        let (t, y): (f64, f64) = (t.parse().unwrap(), y.parse().unwrap());
        assert!((t - k as f64 * 1e-3).abs() < 1e-9, "row {k}: {line}");
        assert_eq!(t, y, "row {k}: {line}");
    }
}

fn crash(how: u32, code: i32, crash_time: &str, out: &Path) -> Output {
    harness(
        &common::fmu("CCrash2"),
        &[
            "--stop-time",
            "100",
            "--step",
            "0.001",
            "--set",
            &format!("crash_time={crash_time}"),
            "--set",
            &format!("how={how}"),
            "--set",
            &format!("exit_code={code}"),
            "--output",
            out.to_str().unwrap(),
        ],
    )
}

#[test]
fn a_crash_or_exit_inside_the_fmu_is_reported_by_name_and_every_row_is_kept() {
    let dir = common::temp_dir("supervised_crash");
    let cases: [(u32, i32, &str); 4] = [
        (1, 0, "killed by SIGSEGV (segmentation fault"),
        (2, 0, "killed by SIGABRT (abort() called"),
        (3, 0, "ended with exit code 0"),
        (3, 3, "ended with exit code 3"),
    ];
    for (how, code, death) in cases {
        let out = dir.join(format!("crash_{how}_{code}.csv"));
        let o = crash(how, code, "0.5", &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "how={how}: {err}");
        assert!(err.contains(death), "how={how}: {err}");
        assert!(
            err.contains("in a step after the row at t = 0.5 s, before the run completed"),
            "{err}"
        );
        assert!(err.contains("CCrash2.fmu"), "{err}");
        // Where: the backtrace's FMI function of the FMU (glibc Linux).
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        assert!(err.contains(" in fmi2DoStep"), "{err}");
        if how == 3 {
            assert!(
                err.contains(&format!("exit({code}) was called inside FMU")),
                "{err}"
            );
        }
        assert!(
            err.contains(&format!(
                "the 501 rows up to t = 0.5 s are in {}",
                out.display()
            )),
            "{err}"
        );
        check_rows(&std::fs::read_to_string(&out).unwrap(), 501);
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        cases.len(),
        "no temporary file left"
    );
}

#[test]
fn rows_not_yet_written_when_the_fmu_crashed_are_written_by_the_supervisor() {
    // 30 001 rows are about 0.4 MB: more than the 256 kB buffer, so part of
    // them was written by the simulation process and the rest was still in
    // its buffer at the crash.
    let dir = common::temp_dir("supervised_buffer");
    let out = dir.join("long.csv");
    let o = crash(1, 0, "30", &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("the 30001 rows up to t = 30 s"), "{err}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.len() > 1 << 18, "{} bytes", csv.len());
    check_rows(&csv, 30001);
}

#[test]
fn rows_on_stdout_are_kept_too_and_fmi3_exit_is_caught() {
    let o = harness(
        &common::fmu("CExit3"),
        &[
            "--step",
            "0.001",
            "--set",
            "exit_time=0.25",
            "--set",
            "exit_code=0",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("ended with exit code 0"), "{err}");
    assert!(err.contains("exit(0) was called inside FMU"), "{err}");
    assert!(err.contains("CExit3.fmu"), "{err}");
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    assert!(err.contains("CExit3.fmu in fmi3DoStep"), "{err}");
    assert!(
        err.contains("the 251 rows up to t = 0.25 s are in stdout"),
        "{err}"
    );
    check_rows(&String::from_utf8(o.stdout).unwrap(), 251);
}

#[test]
fn a_crash_in_a_system_names_its_components() {
    let dir = common::temp_dir("supervised_ssp");
    let ssd = common::write_ssd(
        &dir,
        &[
            common::Comp("src", "CSource2"),
            common::Comp("good", "CCrash2"),
            common::Comp("bad", "CCrash2"),
        ],
        &[],
        &[("bad", "crash_time", "Real", "0.1")],
        1.0,
    );
    let out = dir.join("sys.csv");
    let o = harness(
        &ssd,
        &[
            "--step",
            "0.01",
            "--outputs",
            "src.y,good.y,bad.y",
            "--output",
            out.to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("killed by SIGSEGV"), "{err}");
    // Two instances of one binary cannot be told apart; the other FMU is
    // not blamed.
    assert!(
        err.contains("CCrash2.fmu (components \"good\", \"bad\") crashed in fmi2DoStep"),
        "{err}"
    );
    assert!(!err.contains("CSource2"), "{err}");
    assert!(err.contains("the 11 rows up to t = 0.1 s"), "{err}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 12, "{csv}");
}

#[test]
fn a_run_that_completes_is_the_same_supervised_and_in_process() {
    let fmu = common::fmu("CSource2");
    let args = ["--stop-time", "2", "--step", "0.001"];
    let a = harness(&fmu, &args);
    let b = harness(&fmu, &[&args[..], &["--in-process"]].concat());
    assert!(a.status.success() && b.status.success());
    assert!(!a.stdout.is_empty());
    assert_eq!(a.stdout, b.stdout);
    // The summary line, but for the wall time.
    let summary = |o: &Output| {
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        e.split(" s simulated in ").next().unwrap().to_string()
    };
    assert_eq!(summary(&a), summary(&b));
    assert_eq!(summary(&a), "harness: 2000 steps, 2.000");
    // An error the simulation reports is relayed as it was.
    let fail = ["--stop-time", "2", "--set", "fail_time=1"];
    let a = harness(&fmu, &fail);
    let b = harness(&fmu, &[&fail[..], &["--in-process"]].concat());
    assert!(!a.status.success() && !b.status.success());
    assert_eq!(a.stdout, b.stdout);
    assert_eq!(a.stderr, b.stderr);
    assert!(String::from_utf8_lossy(&a.stderr).contains("failing on purpose"));
}

#[cfg(target_os = "linux")]
#[test]
fn a_hung_fmu_is_ended_by_a_second_sigint_and_its_rows_are_kept() {
    use std::time::Duration;
    let dir = common::temp_dir("supervised_hang");
    let out = dir.join("hang.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .arg(common::fmu("CCrash2"))
        .args(["--stop-time", "100", "--step", "0.001"])
        .args(["--set", "crash_time=0.5", "--set", "how=4", "--output"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let kill = |pid: u32| {
        let st = Command::new("kill")
            .args(["-INT", &pid.to_string()])
            .status()
            .unwrap();
        assert!(st.success());
    };
    let pid = child.id();
    // Until the simulation process sleeps in the FMU's pause() (state S
    // several times in a row), however loaded the machine is.
    let state = || -> Option<char> {
        let kids = std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/children")).ok()?;
        let kid = kids.split_whitespace().next()?.to_string();
        let stat = std::fs::read_to_string(format!("/proc/{kid}/stat")).ok()?;
        stat.rsplit(')')
            .next()?
            .split_whitespace()
            .next()?
            .chars()
            .next()
    };
    let mut asleep = 0;
    for _ in 0..400 {
        asleep = if state() == Some('S') { asleep + 1 } else { 0 };
        if asleep == 4 {
            break;
        }
        std::thread::sleep(Duration::from_millis(25));
    }
    assert_eq!(asleep, 4, "the simulation process never waited in the FMU");
    kill(pid);
    // The FMU does not return, so the first SIGINT cannot stop the run at a
    // communication point: the command is still there.
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        child.try_wait().unwrap().is_none(),
        "ended at the first SIGINT"
    );
    kill(pid);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("was killed at the second SIGINT"), "{err}");
    assert!(
        err.contains("had not returned to the master since the first SIGINT"),
        "{err}"
    );
    assert!(err.contains("the 501 rows up to t = 0.5 s"), "{err}");
    check_rows(&std::fs::read_to_string(&out).unwrap(), 501);
}

#[cfg(target_os = "linux")]
#[test]
fn the_simulation_process_ends_with_a_supervisor_killed_outright() {
    use std::time::Duration;
    let dir = common::temp_dir("supervised_orphan");
    let mut parent = Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .arg(common::fmu("CSource2"))
        .args(["--stop-time", "1e7", "--step", "1e-3", "--output"])
        .arg(dir.join("out.csv"))
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let pid = parent.id();
    let mut child = None;
    for _ in 0..400 {
        child = std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/children"))
            .ok()
            .and_then(|k| k.split_whitespace().next().map(str::to_string));
        if child.is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(25));
    }
    let child = child.expect("the simulation process started");
    parent.kill().unwrap();
    parent.wait().unwrap();
    // Gone, or a zombie waiting to be reaped by init: not running on.
    let running = || {
        std::fs::read_to_string(format!("/proc/{child}/stat"))
            .ok()
            .and_then(|s| {
                s.rsplit(')')
                    .next()?
                    .split_whitespace()
                    .next()
                    .map(str::to_string)
            })
            .is_some_and(|state| state != "Z" && state != "X")
    };
    for _ in 0..200 {
        if !running() {
            break;
        }
        std::thread::sleep(Duration::from_millis(25));
    }
    assert!(
        !running(),
        "the simulation process {child} kept running without its supervisor"
    );
}
