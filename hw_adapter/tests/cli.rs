//! The `hw_adapter` binary end to end: `run` against loopback sensors served
//! by `hw_adapter loopback`, the stand-in DAQNavi library and the real
//! controller FMU; SIGINT ends the run with zero volts and a summary, and a
//! missing vendor library fails the start with the fault named.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{daq_lock, fake_biodaq, free_udp_port, Log};

const BIN: &str = env!("CARGO_BIN_EXE_hw_adapter");

/// The packaged controller FMU from dist/.
fn controller_fmu() -> PathBuf {
    common::dist("AdmittanceController.fmu")
}

fn config(dir: &Path, library: &str, natnet: u16, netft: u16, fmu: &Path) -> PathBuf {
    let robot =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/robot.toml")).unwrap();
    // The shipped robot config, pointed at loopback and the stand-ins.
    let text = robot
        .lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match key {
                "library" => format!("library = \"{library}\""),
                "fmu" => format!("fmu = \"{}\"", fmu.display()),
                "server" => format!("server = \"127.0.0.1\"\ncommand_port = {natnet}"),
                "local_address" => "local_address = \"127.0.0.1\"".into(),
                "multicast" => "multicast = false".into(),
                "address" => "address = \"127.0.0.1\"".into(),
                "port" => format!("port = {netft}"),
                "cpu" | "di_device" | "di_port" | "di_bit" | "di_active_high" => String::new(),
                "fifo_priority" => "fifo_priority = 0".into(),
                "lock_memory" => "lock_memory = false".into(),
                "home_m" => "home_m = [0.756637, 0.801115, 0.795299, 0.75]".into(),
                // The shared test VM stalls a loop for tens of milliseconds at
                // times; the shipped 50 ms would then (rightly) zero the drives.
                "timeout_s" => "timeout_s = 0.1".into(),
                "step_deadline_s" => "step_deadline_s = 0.05".into(),
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let p = dir.join(format!("cli-{natnet}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn run_ends_on_sigint_with_zero_volts_and_a_summary() {
    let fmu = controller_fmu();
    let _g = daq_lock();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let (np, fp) = (free_udp_port(), free_udp_port());
    let mut nn = Command::new(BIN)
        .args([
            "loopback",
            "natnet",
            "--port",
            &np.to_string(),
            "--duration",
            "20",
        ])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut ft = Command::new(BIN)
        .args([
            "loopback",
            "netft",
            "--port",
            &fp.to_string(),
            "--duration",
            "20",
        ])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let cfg = config(&dir, &fake_biodaq().display().to_string(), np, fp, &fmu);
    let (log, summary) = (
        dir.join(format!("cli-{np}.csv")),
        dir.join(format!("cli-{np}.json")),
    );
    // A log left by an earlier run on the same port would look like a start.
    let _ = std::fs::remove_file(&log);
    let run = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&cfg)
        .arg("--log")
        .arg(&log)
        .arg("--summary")
        .arg(&summary)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The log file is created right after the signal handlers are installed:
    // wait for it (a loaded machine may take long to load the FMU), then let
    // the loop run about a second before the signal.
    let ready = std::time::Instant::now();
    while !log.exists() && ready.elapsed() < Duration::from_secs(30) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        log.exists(),
        "the adapter did not start its loop within 30 s"
    );
    std::thread::sleep(Duration::from_millis(1000));
    // SAFETY: signalling our own child.
    unsafe { libc::kill(run.id() as i32, libc::SIGINT) };
    let out = run.wait_with_output().unwrap();
    let _ = (nn.kill(), ft.kill(), nn.wait(), ft.wait());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(s["stop_reason"], "SIGINT", "{s}");
    assert_eq!(s["faults"], serde_json::json!(["signal"]), "{s}");
    assert_eq!(s["final_volts"], serde_json::json!([0.0, 0.0, 0.0, 0.0]));
    for k in [
        "cycles",
        "overruns",
        "wake_latency_median_us",
        "wake_latency_max_us",
        "cycle_time_max_us",
    ] {
        assert!(s[k].is_number(), "{k} in {s}");
    }
    let cycles = s["cycles"].as_u64().unwrap();
    assert!(cycles > 50, "{cycles} cycles in about 1 s");
    let l = Log::read(&log);
    assert_eq!(l.rows.len() as u64, cycles, "one row a cycle");
    let col = |n: &str| l.last(n);
    assert_eq!(col("hw.state"), 2.0, "the signal cycle writes zero volts");
    for i in 1..=4 {
        assert_eq!(col(&format!("hw.u{i}")), 0.0);
    }
    assert!(stderr.contains("wake-up latency median"), "{stderr}");
}

#[test]
fn a_missing_vendor_library_exits_nonzero_naming_the_fault() {
    let fmu = controller_fmu();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let np = free_udp_port();
    let cfg = config(&dir, "/nonexistent/libbiodaq.so", np, free_udp_port(), &fmu);
    let summary = dir.join(format!("cli-missing-{np}.json"));
    let out = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&cfg)
        .arg("--summary")
        .arg(&summary)
        .arg("--duration")
        .arg("1")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("vendor_library") && stderr.contains("/nonexistent/libbiodaq.so"),
        "{stderr}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(s["faults"], serde_json::json!(["vendor_library"]));
    assert_eq!(s["stop_reason"], "setup_failed");
}

#[test]
fn a_bad_config_is_refused_naming_the_field() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let sim =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/sim.toml")).unwrap();
    let p = dir.join("bad-period.toml");
    std::fs::write(&p, sim.replace("period_s = 0.01", "period_s = -1.0")).unwrap();
    let out = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("loop.period_s") && e.contains("-1"), "{e}");
    let robot =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/robot.toml")).unwrap();
    let p = dir.join("bad-channels.toml");
    std::fs::write(
        &p,
        robot.replace(
            "counter_channels = [0, 1, 2, 3]",
            "counter_channels = [0, 1, 1, 3]",
        ),
    )
    .unwrap();
    let out = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("daqnavi.counter_channels") && e.contains("distinct"),
        "{e}"
    );
    let p = dir.join("bad-key.toml");
    std::fs::write(
        &p,
        sim.replace("voltage_limit = 9.51", "voltage_limt = 9.51"),
    )
    .unwrap();
    let out = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&p)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("voltage_limt"), "{e}");
}

/// `hw_adapter set` against a running `hw_adapter run` (sim backend: the
/// controller, plant and leg FMUs from dist/ in real time): the control
/// socket beside the log, changes applied and refused with their answers,
/// the summary and the parameter log beside the session log.
#[test]
fn set_changes_a_running_controller_through_its_control_socket() {
    controller_fmu();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let tag = free_udp_port();
    let shipped =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/sim.toml")).unwrap();
    let estop = dir.join(format!("set-{tag}.estop"));
    let text = shipped
        .replace(
            "isolation = \"process\"",
            // The shared test VM stalls processes for milliseconds at times.
            "isolation = \"process\"\nstep_deadline_s = 0.05",
        )
        .replace("/tmp/hw_adapter.estop", &estop.display().to_string());
    // In target/tmp the config's relative dist/ paths resolve upwards.
    let cfg = dir.join(format!("set-{tag}.toml"));
    std::fs::write(&cfg, text).unwrap();
    let log = dir.join(format!("set-{tag}.csv"));
    let summary = dir.join(format!("set-{tag}.json"));
    let socket = log.with_extension("sock");
    let mut run = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&cfg)
        .args(["--duration", "3", "--log"])
        .arg(&log)
        .arg("--summary")
        .arg(&summary)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let until = std::time::Instant::now() + Duration::from_secs(30);
    while !socket.exists() {
        assert!(
            std::time::Instant::now() < until,
            "no control socket at {}",
            socket.display()
        );
        assert!(run.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(10));
    }
    // Changes made once the loop runs (rows in the log, flushed every
    // 0.5 s), so that the log shows a value before and after.
    while std::fs::read_to_string(&log).map_or(0, |t| t.lines().count()) < 10 {
        assert!(std::time::Instant::now() < until, "the log stays empty");
        assert!(run.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(10));
    }
    let set = |args: &[&str]| {
        let out = Command::new(BIN)
            .args(["set", "--socket"])
            .arg(&socket)
            .args(args)
            .output()
            .unwrap();
        (out.status.success(), String::from_utf8(out.stdout).unwrap())
    };
    let (ok, out) = set(&["Kp4=260000", "deadZone_Fz=1.5"]);
    assert!(ok, "{out}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2, "{out}");
    assert!(
        lines[0].starts_with("applied Kp4 old=255168.2 new=260000 cycle="),
        "{out}"
    );
    assert!(
        lines[1].starts_with("applied deadZone_Fz old=0 new=1.5 cycle="),
        "{out}"
    );
    let (ok, out) = set(&["R1=0.35"]);
    assert!(!ok, "a refused change fails the command");
    assert!(
        out.starts_with("refused R1 value=0.35 cycle=") && out.contains("structural"),
        "{out}"
    );
    let (ok, out) = set(&["--list"]);
    assert!(ok, "{out}");
    assert!(
        out.lines()
            .any(|l| l == "tunable Kp4 Real [0, inf] value=260000"),
        "{out}"
    );
    assert!(
        !out.contains("tunable R1 "),
        "structural parameters are not listed"
    );
    let (ok, _) = set(&["Kp4"]);
    assert!(
        !ok,
        "an assignment without a value is refused by the client"
    );

    let status = run.wait().unwrap();
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut run.stderr.take().unwrap(), &mut stderr).unwrap();
    assert!(status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "live parameter changes: hw_adapter set --socket {}",
            socket.display()
        )),
        "{stderr}"
    );
    assert!(!socket.exists(), "the socket is removed at the end");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(s["faults"], serde_json::json!([]), "{s}");
    assert_eq!(s["control_socket"], socket.display().to_string());
    let changes = s["parameter_changes"].as_array().unwrap();
    assert_eq!(changes.len(), 3, "{s}");
    let kp = changes.iter().find(|c| c["name"] == "Kp4").unwrap();
    assert_eq!(kp["outcome"], "applied");
    let cycle = kp["cycle"].as_u64().unwrap() as usize;
    let l = Log::read(&log);
    let kp4 = l.col("controller.Kp4");
    assert_eq!(kp4[cycle - 1], 255168.2);
    assert_eq!(kp4[cycle], 260000.0);
    let events = std::fs::read_to_string(log.with_extension("parameters.csv")).unwrap();
    assert_eq!(events.lines().count(), 4, "{events}");
    assert!(events.starts_with("cycle,time,name,requested,old,new,outcome,reason"));
    assert!(
        events.lines().any(|r| r.starts_with(&format!("{cycle},"))
            && r.contains(",Kp4,260000,255168.2,260000,applied,")),
        "{events}"
    );
}
