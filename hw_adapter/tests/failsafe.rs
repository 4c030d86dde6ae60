//! The drives stay safe whatever the hosted controller FMU does. The
//! `hw_adapter` binary runs on the robot backend against loopback NatNet
//! and RDT servers and the stand-in `libbiodaq.so` (which appends every
//! analog write, with its time and process, to a card log), hosting a
//! controller FMU built here from `tests/support/misbehaving_controller.c`
//! that commands 2.0 V and, at its 300th doStep, segfaults, aborts, calls
//! exit(0), spins forever, sleeps past the deadline, returns fmi2Error or
//! outputs NaN. In every case: the cycle of the fault already writes the
//! hold, the fault is named in the summary, the log has every row, the run
//! goes on logging, and the last write on every channel is zero volts.
//! SIGINT/SIGTERM end a run whose controller hangs at once, and SIGKILL of
//! the adapter ends with the drives at zero from the watchdog process.

mod common;

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Mutex, MutexGuard, OnceLock};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use common::{free_udp_port, Log, RobotConfigText, NPV};

const BIN: &str = env!("CARGO_BIN_EXE_hw_adapter");
/// The loop period of the shared robot config.
const PERIOD: f64 = common::PERIOD_S;
const DEADLINE: f64 = 0.05;
/// The doStep that misbehaves, and the log row of its cycle.
const AT_STEP: usize = 300;
const FAULT_ROW: usize = AT_STEP - 1;

/// One adapter at a time: the assertions are about cycles, and a loaded
/// two-core machine running several loops at once makes them late.
fn serial() -> MutexGuard<'static, ()> {
    static L: Mutex<()> = Mutex::new(());
    L.lock().unwrap_or_else(|e| e.into_inner())
}

fn tmp() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("failsafe")
}

/// Builds (once per t_s) the misbehaving controller as an unpacked FMU
/// directory: modelDescription.xml and binaries/linux64/Misbehaving.so.
fn misbehaving_fmu(t_s: f64) -> PathBuf {
    static BUILT: OnceLock<Mutex<Vec<(String, PathBuf)>>> = OnceLock::new();
    let key = t_s.to_string();
    let built = BUILT.get_or_init(|| Mutex::new(Vec::new()));
    let mut built = built.lock().unwrap();
    if let Some((_, p)) = built.iter().find(|(k, _)| *k == key) {
        return p.clone();
    }
    let dir = tmp().join(format!("Misbehaving-ts{key}"));
    let bin = dir.join("binaries/linux64");
    std::fs::create_dir_all(&bin).unwrap();
    let status = Command::new("cc")
        .args(["-shared", "-fPIC", "-O1", "-Wall", "-Werror"])
        .arg(format!("-DT_S_START={t_s:?}"))
        .arg(format!("-DVR_KP4={}", admittance_controller_table::KP4))
        .arg("-o")
        .arg(bin.join("Misbehaving.so"))
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/support/misbehaving_controller.c"
        ))
        .arg("-lm")
        .status()
        .expect("a C compiler (cc) builds the misbehaving controller FMU");
    assert!(
        status.success(),
        "compiling misbehaving_controller.c failed"
    );
    std::fs::write(dir.join("modelDescription.xml"), model_description(t_s)).unwrap();
    built.push((key, dir.clone()));
    dir
}

fn model_description(t_s: f64) -> String {
    let mut vars = String::new();
    let mut index = 0;
    let mut outputs = String::new();
    let mut var = |name: &str, vr: u32, body: String, vars: &mut String| {
        index += 1;
        vars.push_str(&format!(
            "    <ScalarVariable name=\"{name}\" valueReference=\"{vr}\" {body}\n"
        ));
        index
    };
    for (vr, name) in hw_adapter::controller::INPUTS.iter().enumerate() {
        var(
            name,
            vr as u32,
            "causality=\"input\" variability=\"continuous\"><Real start=\"0.0\"/></ScalarVariable>"
                .into(),
            &mut vars,
        );
    }
    let out_names = hw_adapter::controller::VOLTS
        .iter()
        .chain(hw_adapter::controller::JOINT_COMMAND.iter());
    for (k, name) in out_names.enumerate() {
        let i = var(
            name,
            20 + k as u32,
            "causality=\"output\" variability=\"continuous\" initial=\"calculated\"><Real/></ScalarVariable>".into(),
            &mut vars,
        );
        outputs.push_str(&format!("      <Unknown index=\"{i}\"/>\n"));
    }
    var(
        "t_s",
        28,
        format!("causality=\"parameter\" variability=\"fixed\" initial=\"exact\"><Real start=\"{t_s:?}\"/></ScalarVariable>"),
        &mut vars,
    );
    var(
        "Kp4",
        admittance_controller_table::KP4,
        "causality=\"parameter\" variability=\"tunable\" initial=\"exact\"><Real start=\"255168.2\"/></ScalarVariable>".into(),
        &mut vars,
    );
    for (name, vr, start) in [
        ("mode", 100, 0),
        ("at_step", 101, AT_STEP as i32),
        ("sleep_ms", 102, 200),
    ] {
        var(
            name,
            vr,
            format!("causality=\"parameter\" variability=\"fixed\" initial=\"exact\"><Integer start=\"{start}\"/></ScalarVariable>"),
            &mut vars,
        );
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Misbehaving" guid="{{8c4e1d2a-5b7f-4a3e-9c61-0f2d3b4a5e6f}}" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Misbehaving" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
{vars}  </ModelVariables>
  <ModelStructure>
    <Outputs>
{outputs}    </Outputs>
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

/// The loopback sensors for one run.
struct Sensors {
    natnet: Child,
    netft: Child,
    natnet_port: u16,
    netft_port: u16,
}

impl Sensors {
    fn start() -> Sensors {
        let (natnet_port, netft_port) = (free_udp_port(), free_udp_port());
        let serve = |args: &[&str]| {
            Command::new(BIN)
                .args(args)
                .stdout(Stdio::null())
                .spawn()
                .unwrap()
        };
        let natnet = serve(&[
            "loopback",
            "natnet",
            "--port",
            &natnet_port.to_string(),
            "--duration",
            "60",
        ]);
        let netft = serve(&[
            "loopback",
            "netft",
            "--port",
            &netft_port.to_string(),
            "--duration",
            "60",
        ]);
        std::thread::sleep(Duration::from_millis(300));
        Sensors {
            natnet,
            netft,
            natnet_port,
            netft_port,
        }
    }
}

impl Drop for Sensors {
    fn drop(&mut self) {
        let _ = (self.natnet.kill(), self.netft.kill());
        let _ = (self.natnet.wait(), self.netft.wait());
    }
}

/// A robot config on the loopback sensors and the stand-in cards hosting
/// `fmu`; `extra` is appended (more sections), `parameters` go into
/// [controller.parameters].
fn config(name: &str, s: &Sensors, fmu: &Path, parameters: &str, extra: &str) -> PathBuf {
    // The step deadline is five periods, not the default one: this test
    // machine is a VM whose vCPUs stall for milliseconds even under
    // SCHED_FIFO, which must not read as a hang of a controller that
    // answers in microseconds.
    let controller = format!(
        "fmu = \"{}\"\nstep_deadline_s = {DEADLINE}\n[controller.parameters]\n{parameters}",
        fmu.display()
    );
    let extra = format!("[watchdog]\ntimeout_s = 0.1\n{extra}");
    let text = RobotConfigText {
        natnet_port: s.natnet_port,
        netft_port: s.netft_port,
        // SCHED_FIFO where this machine grants it (the controller host runs
        // one priority below): other work on a loaded test machine then
        // does not make the loop or the host late. Best effort otherwise.
        fifo_priority: 80,
        controller: &controller,
        // Generous sensor watchdogs: the loopback servers run under
        // SCHED_OTHER on a loaded two-core machine (and a spinning
        // controller holds a core at SCHED_FIFO until its deadline); these
        // tests are about the controller.
        sensor_max_age_s: 0.5,
        max_sequence_gap: 100,
        extra: &extra,
    }
    .text();
    std::fs::create_dir_all(tmp()).unwrap();
    let p = tmp().join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// One write the stand-in card logged.
#[derive(Debug, Clone, Copy)]
struct CardWrite {
    ns: i64,
    pid: u32,
    channel: usize,
    volts: f64,
}

fn card_log(p: &Path) -> Vec<CardWrite> {
    std::fs::read_to_string(p)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split(' ').collect();
            (f.len() == 4).then(|| CardWrite {
                ns: f[0].parse().unwrap(),
                pid: f[1].parse().unwrap(),
                channel: f[2].parse().unwrap(),
                volts: f[3].parse::<f64>().unwrap() / 1e6,
            })
        })
        .collect()
}

/// The writes of one process in cycles: the open's zero volts, then one
/// group of four channels per loop cycle, then the final zero.
fn groups(writes: &[CardWrite], pid: u32) -> Vec<[CardWrite; 4]> {
    let mine: Vec<CardWrite> = writes.iter().copied().filter(|w| w.pid == pid).collect();
    assert_eq!(mine.len() % 4, 0, "whole groups of four channels");
    mine.chunks(4)
        .map(|c| {
            for (i, w) in c.iter().enumerate() {
                assert_eq!(w.channel, i, "channels written in order");
            }
            [c[0], c[1], c[2], c[3]]
        })
        .collect()
}

struct Run {
    name: String,
    log: PathBuf,
    summary: PathBuf,
    card: PathBuf,
}

impl Run {
    fn new(name: &str) -> Run {
        let d = tmp();
        std::fs::create_dir_all(&d).unwrap();
        let r = Run {
            name: name.into(),
            log: d.join(format!("{name}.csv")),
            summary: d.join(format!("{name}.json")),
            card: d.join(format!("{name}.card")),
        };
        for p in [&r.log, &r.summary, &r.card] {
            let _ = std::fs::remove_file(p);
        }
        r
    }

    fn command(&self, cfg: &Path, duration: Option<f64>) -> Command {
        let mut c = Command::new(BIN);
        c.args(["run", "--config"])
            .arg(cfg)
            .arg("--log")
            .arg(&self.log)
            .arg("--summary")
            .arg(&self.summary)
            .env("FAKE_BIODAQ_WRITE_LOG", &self.card)
            .stderr(Stdio::piped());
        if let Some(d) = duration {
            c.arg("--duration").arg(d.to_string());
        }
        c
    }

    fn summary(&self) -> serde_json::Value {
        let text = std::fs::read_to_string(&self.summary)
            .unwrap_or_else(|e| panic!("{}: summary {}: {e}", self.name, self.summary.display()));
        serde_json::from_str(&text).unwrap()
    }

    /// Waits for the loop to have logged `rows` rows (the log is flushed
    /// every 0.5 s), at most `limit`.
    fn wait_rows(&self, rows: usize, limit: Duration) {
        let t0 = Instant::now();
        while t0.elapsed() < limit {
            let n = std::fs::read_to_string(&self.log)
                .map(|t| t.lines().count().saturating_sub(1))
                .unwrap_or(0);
            if n >= rows {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        panic!(
            "{}: the loop did not log {rows} rows within {limit:?}",
            self.name
        );
    }
}

fn hold_volts() -> [f64; 4] {
    // Gravity of the hold at the neutral pose, tau_g / (N/V) (spec).
    let tau_g = [-36.578, -29.916, -24.490, 231.922];
    std::array::from_fn(|i| tau_g[i] / NPV[i])
}

/// Runs the adapter 3.5 s with the controller misbehaving as `mode` at its
/// 300th doStep, and checks the safe state, the log, the summary and the
/// card's writes; returns the summary for the case's own checks.
fn misbehaving_run(mode: i32, name: &str, want_fault: &str) -> serde_json::Value {
    let _g = serial();
    let sensors = Sensors::start();
    let fmu = misbehaving_fmu(PERIOD);
    let cfg = config(name, &sensors, &fmu, &format!("mode = {mode}"), "");
    let run = Run::new(name);
    let started = Instant::now();
    let out = run.command(&cfg, Some(3.5)).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name}: {stderr}");
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{name}: ran {:?}",
        started.elapsed()
    );
    let s = run.summary();
    let cycles = s["cycles"].as_u64().unwrap() as usize;
    assert_eq!(cycles, 350, "{name}: the run lasts its duration: {s}");
    assert_eq!(s["stop_reason"], "duration", "{name}: {s}");
    assert_eq!(s["controller_isolation"], "process");
    let faults: Vec<&str> = s["faults"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(faults, vec![want_fault], "{name}: {s}");
    let detail = &s["fault_details"][0];
    assert_eq!(
        detail["cycle"].as_u64(),
        Some(FAULT_ROW as u64),
        "{name}: detected in the cycle of the 300th doStep: {s}"
    );
    assert_eq!(
        s["final_volts"],
        serde_json::json!([0.0, 0.0, 0.0, 0.0]),
        "{name}"
    );

    // The log: every cycle's row, the ones before the fault running at 2 V,
    // from the fault's own row on the hold, logged to the end.
    let l = Log::read(&run.log);
    assert_eq!(l.rows.len(), cycles, "{name}: one row a cycle");
    assert_eq!(s["log_rows"].as_u64(), Some(cycles as u64));
    let time = l.col("time");
    for (k, t) in time.iter().enumerate() {
        assert!(
            (t - k as f64 * PERIOD).abs() < 1e-9,
            "{name}: row {k} at t = {t}"
        );
    }
    let state = l.col("hw.state");
    let count = l.col("hw.fault_count");
    assert!(
        state[..FAULT_ROW].iter().all(|&v| v == 0.0),
        "{name}: running before the fault"
    );
    assert!(count[..FAULT_ROW].iter().all(|&v| v == 0.0));
    assert!(
        state[FAULT_ROW..].iter().all(|&v| v == 1.0),
        "{name}: hold from the fault's cycle on: {:?}",
        &state[FAULT_ROW - 2..FAULT_ROW + 3]
    );
    assert_eq!(count[FAULT_ROW], 1.0);
    let hold = hold_volts();
    for ch in 0..4 {
        let u = l.col(&format!("hw.u{}", ch + 1));
        assert!(
            u[1..FAULT_ROW].iter().all(|&v| v == 2.0),
            "{name}: the controller's 2 V before"
        );
        for (k, &v) in u.iter().enumerate().skip(FAULT_ROW) {
            assert!(
                (v - hold[ch]).abs() < 0.05,
                "{name}: u{} = {v} V at row {k}, hold {}",
                ch + 1,
                hold[ch]
            );
        }
        // The controller's columns: its 2 V before, nothing (NaN) once it is gone.
        let c = l.col(&format!("controller.u{}", ch + 1));
        assert_eq!(c[FAULT_ROW - 1], 2.0);
        assert!(
            c[FAULT_ROW + 1..].iter().all(|v| v.is_nan()),
            "{name}: controller.u{} after its end",
            ch + 1
        );
    }

    // The card: the open's zero, one group a cycle as logged, then zero.
    let writes = card_log(&run.card);
    let pids: std::collections::BTreeSet<u32> = writes.iter().map(|w| w.pid).collect();
    assert_eq!(
        pids.len(),
        1,
        "{name}: only the adapter wrote (the watchdog stayed quiet): {pids:?}"
    );
    let g = groups(&writes, *pids.iter().next().unwrap());
    // The open's zero, one write a cycle, the final zero, and the zero of
    // closing the card.
    assert_eq!(g.len(), cycles + 3, "{name}: one write a cycle");
    assert!(
        g[0].iter().all(|w| w.volts == 0.0),
        "zero volts at the open"
    );
    for k in 0..cycles {
        for ch in 0..4 {
            let logged = l.col(&format!("hw.u{}", ch + 1))[k];
            assert!(
                (g[k + 1][ch].volts - logged).abs() < 1e-6,
                "{name}: card and log agree at cycle {k}"
            );
        }
    }
    assert!(
        g[FAULT_ROW].iter().all(|w| w.volts == 2.0),
        "the last 2 V write"
    );
    let gap_ms = (g[FAULT_ROW + 1][0].ns - g[FAULT_ROW][0].ns) as f64 / 1e6;
    // At most the step deadline after the next cycle's start (a hang is
    // known only then; a crash, an exit or an error at once).
    assert!(
        gap_ms < (2.0 * PERIOD + DEADLINE) * 1e3,
        "{name}: the hold follows the last 2 V write {gap_ms:.1} ms later"
    );
    assert!(
        g[cycles + 1..].iter().flatten().all(|w| w.volts == 0.0),
        "{name}: the last writes are zero volts"
    );
    eprintln!("{name}: {want_fault} at cycle {FAULT_ROW}, hold written {gap_ms:.1} ms after the last 2 V write; {}", detail["detail"]);
    s
}

#[test]
fn a_segfaulting_controller_is_a_named_crash_and_the_drives_hold() {
    let s = misbehaving_run(1, "segfault", "controller_crashed");
    assert!(
        s["fault_details"][0]["detail"]
            .as_str()
            .unwrap()
            .contains("SIGSEGV"),
        "{s}"
    );
}

#[test]
fn an_aborting_controller_is_a_named_crash_and_the_drives_hold() {
    let s = misbehaving_run(2, "abort", "controller_crashed");
    assert!(
        s["fault_details"][0]["detail"]
            .as_str()
            .unwrap()
            .contains("SIGABRT"),
        "{s}"
    );
}

#[test]
fn a_controller_calling_exit_is_named_with_its_status() {
    let s = misbehaving_run(3, "exit0", "controller_exited");
    assert!(
        s["fault_details"][0]["detail"]
            .as_str()
            .unwrap()
            .contains("status 0"),
        "{s}"
    );
}

#[test]
fn a_controller_spinning_forever_is_hung_and_killed() {
    misbehaving_run(4, "spin", "controller_hung");
}

#[test]
fn a_controller_sleeping_past_its_deadline_is_hung_and_killed() {
    misbehaving_run(5, "sleep", "controller_hung");
}

#[test]
fn a_controller_returning_fmi2error_is_a_controller_error() {
    misbehaving_run(6, "fmi2error", "controller_error");
}

#[test]
fn a_controller_outputting_nan_is_non_finite() {
    let s = misbehaving_run(7, "nan", "non_finite");
    assert!(
        s["fault_details"][0]["detail"]
            .as_str()
            .unwrap()
            .contains("u1"),
        "{s}"
    );
}

/// SIGINT or SIGTERM while the controller spins forever ends the run within
/// a second, with zero volts last.
fn stop_a_hung_run(sig: i32, sig_name: &str) {
    let _g = serial();
    let sensors = Sensors::start();
    let fmu = misbehaving_fmu(PERIOD);
    let name = format!("hung-{sig_name}");
    // The controller spins forever from its 100th step on; the loop has
    // killed it at that cycle's deadline and holds when the signal comes.
    let cfg = config(&name, &sensors, &fmu, "mode = 4\nat_step = 100", "");
    let run = Run::new(&name);
    let child = run.command(&cfg, None).spawn().unwrap();
    run.wait_rows(150, Duration::from_secs(30));
    let t0 = Instant::now();
    // SAFETY: signalling our own child.
    unsafe { libc::kill(child.id() as i32, sig) };
    let out = child.wait_with_output().unwrap();
    let took = t0.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(took < Duration::from_secs(1), "{sig_name} took {took:?}");
    let s = run.summary();
    assert_eq!(s["stop_reason"], sig_name, "{s}");
    assert_eq!(
        s["faults"],
        serde_json::json!(["controller_hung", "signal"]),
        "{s}"
    );
    let writes = card_log(&run.card);
    for ch in 0..4 {
        let last = writes.iter().rev().find(|w| w.channel == ch).unwrap();
        assert_eq!(last.volts, 0.0, "channel {ch} ends at zero");
    }
    eprintln!(
        "{sig_name} ended the run {:.1} ms after it was sent",
        took.as_secs_f64() * 1e3
    );
}

#[test]
fn sigint_ends_a_run_with_a_hung_controller_within_a_second() {
    stop_a_hung_run(libc::SIGINT, "SIGINT");
}

#[test]
fn sigterm_ends_a_run_with_a_hung_controller_within_a_second() {
    stop_a_hung_run(libc::SIGTERM, "SIGTERM");
}

fn host_processes_of(cfg: &Path) -> Vec<u32> {
    let want = cfg.display().to_string();
    std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().to_str()?.parse::<u32>().ok())
        .filter(|pid| {
            std::fs::read(format!("/proc/{pid}/cmdline"))
                .map(|c| {
                    let c = String::from_utf8_lossy(&c).replace('\0', " ");
                    c.contains("host-controller") && c.contains(&want)
                })
                .unwrap_or(false)
        })
        .collect()
}

#[test]
fn sigkill_of_the_adapter_leaves_the_drives_at_zero_from_the_watchdog() {
    let _g = serial();
    let sensors = Sensors::start();
    let fmu = misbehaving_fmu(PERIOD);
    let cfg = config("sigkill", &sensors, &fmu, "mode = 0", "");
    let run = Run::new("sigkill");
    let mut child = run.command(&cfg, None).spawn().unwrap();
    run.wait_rows(100, Duration::from_secs(30));
    std::thread::sleep(Duration::from_millis(400));
    assert_eq!(host_processes_of(&cfg).len(), 1, "the controller host runs");
    let killed_ns = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_nanos() as i64;
    child.kill().unwrap();
    child.wait().unwrap();
    std::thread::sleep(Duration::from_millis(500));

    let writes = card_log(&run.card);
    let adapter = child.id();
    let after: Vec<&CardWrite> = writes.iter().filter(|w| w.pid != adapter).collect();
    assert!(!after.is_empty(), "the watchdog wrote to the card");
    let before_kill = writes
        .iter()
        .filter(|w| w.pid == adapter && w.ns < killed_ns)
        .count();
    assert!(
        before_kill > 4 * 100,
        "the loop ran and wrote 2 V before the kill"
    );
    assert!(
        writes
            .iter()
            .filter(|w| w.pid == adapter)
            .any(|w| w.volts == 2.0),
        "the drives were energised"
    );
    for ch in 0..4 {
        let last = writes.iter().rev().find(|w| w.channel == ch).unwrap();
        assert_ne!(
            last.pid, adapter,
            "channel {ch}: the last write is the watchdog's"
        );
        assert_eq!(last.volts, 0.0, "channel {ch}: zero volts");
        let first_zero = writes
            .iter()
            .find(|w| w.channel == ch && w.pid != adapter && w.volts == 0.0)
            .unwrap();
        let ms = (first_zero.ns - killed_ns) as f64 / 1e3 / 1e3;
        assert!(
            ms < 100.0,
            "channel {ch}: zeroed {ms:.1} ms after the SIGKILL"
        );
        eprintln!("channel {ch}: the watchdog wrote zero {ms:.1} ms after the SIGKILL");
    }
    assert!(
        host_processes_of(&cfg).is_empty(),
        "the controller host died with the adapter"
    );
    // The summary written at the start says the run never ended cleanly.
    assert_eq!(run.summary()["stop_reason"], "running");
    // The log kept its rows up to the last flush (at most 0.5 s old).
    let text = std::fs::read_to_string(&run.log).unwrap();
    let rows = text.lines().skip(1).filter(|l| !l.is_empty()).count();
    assert!(rows >= 100, "{rows} rows on disk after the kill");
}

/// A run that cannot report or log does not start: nothing is written to
/// the card but the zero volts of opening it, if it is opened at all.
#[test]
fn unwritable_summary_or_log_paths_stop_the_start_before_energising() {
    let _g = serial();
    let sensors = Sensors::start();
    let fmu = misbehaving_fmu(PERIOD);
    let cfg = config("paths", &sensors, &fmu, "mode = 0", "");
    let run = Run::new("paths");
    let out = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&cfg)
        .args([
            "--summary",
            "/nonexistent-dir/summary.json",
            "--duration",
            "1",
        ])
        .env("FAKE_BIODAQ_WRITE_LOG", &run.card)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("/nonexistent-dir/summary.json"),
        "{e}"
    );
    assert!(
        card_log(&run.card).is_empty(),
        "the card was not even opened"
    );

    let out = Command::new(BIN)
        .args(["run", "--config"])
        .arg(&cfg)
        .args([
            "--log",
            "/nonexistent-dir/log.csv",
            "--duration",
            "1",
            "--summary",
        ])
        .arg(&run.summary)
        .env("FAKE_BIODAQ_WRITE_LOG", &run.card)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("/nonexistent-dir/log.csv"),
        "{e}"
    );
    let s = run.summary();
    assert_eq!(s["stop_reason"], "setup_failed", "{s}");
    assert_eq!(s["faults"], serde_json::json!(["log_write"]), "{s}");
    assert!(
        card_log(&run.card).iter().all(|w| w.volts == 0.0),
        "nothing but zero volts written"
    );
}

/// The log's file grows past RLIMIT_FSIZE during the run (SIGXFSZ is
/// ignored by the adapter, so the write fails with EFBIG): the `log_write`
/// fault is raised in the run, which stops with zero volts (`stop`) or
/// goes on (`continue`).
fn log_fails_during_the_run(policy: &str) -> serde_json::Value {
    let _g = serial();
    let sensors = Sensors::start();
    let fmu = misbehaving_fmu(PERIOD);
    let name = format!("logfull-{policy}");
    let cfg = config(
        &name,
        &sensors,
        &fmu,
        "mode = 0",
        &format!("[log]\nflush_interval_s = 0.1\non_error = \"{policy}\""),
    );
    let run = Run::new(&name);
    // The CSV (about 220 bytes a row) reaches the limit near row 225; the
    // card log (about 145 bytes a cycle) stays below it for 320 cycles.
    let mut cmd = run.command(&cfg, Some(3.2));
    // SAFETY: setrlimit is async-signal-safe.
    unsafe {
        cmd.pre_exec(|| {
            let lim = libc::rlimit {
                rlim_cur: 50_000,
                rlim_max: 50_000,
            };
            libc::setrlimit(libc::RLIMIT_FSIZE, &lim);
            Ok(())
        });
    }
    let out = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
    let s = run.summary();
    assert!(
        s["faults"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "log_write"),
        "{s}"
    );
    let at = s["fault_details"][0]["cycle"].as_u64().unwrap();
    assert!(at < 320, "raised during the run, at cycle {at}: {s}");
    let writes = card_log(&run.card);
    for ch in 0..4 {
        let last = writes.iter().rev().find(|w| w.channel == ch).unwrap();
        assert_eq!(last.volts, 0.0);
    }
    s
}

#[test]
fn a_failing_log_stops_the_run_with_zero_volts() {
    let s = log_fails_during_the_run("stop");
    assert_eq!(s["stop_reason"], "log_write", "{s}");
    assert!(s["cycles"].as_u64().unwrap() < 320, "{s}");
}

#[test]
fn a_failing_log_may_be_configured_to_let_the_run_go_on() {
    let s = log_fails_during_the_run("continue");
    assert_eq!(s["stop_reason"], "duration", "{s}");
    assert_eq!(s["cycles"], 320, "{s}");
}

#[test]
fn a_controller_whose_t_s_differs_from_the_loop_period_does_not_start() {
    let _g = serial();
    let sensors = Sensors::start();
    let fmu = misbehaving_fmu(0.02);
    let cfg = config("ts", &sensors, &fmu, "mode = 0", "");
    let run = Run::new("ts");
    let out = run.command(&cfg, Some(1.0)).output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{e}");
    assert!(
        e.contains("t_s = 0.02") && e.contains("loop.period_s = 0.01"),
        "{e}"
    );
    assert_eq!(run.summary()["stop_reason"], "setup_failed");
    assert!(card_log(&run.card).is_empty(), "the card was not opened");
    // Nor may the configuration override it to something else.
    let cfg = config(
        "ts-param",
        &sensors,
        &misbehaving_fmu(PERIOD),
        "mode = 0\nt_s = 0.02",
        "",
    );
    let out = run.command(&cfg, Some(1.0)).output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("controller.parameters.t_s"),
        "{e}"
    );
}

/// A controller that segfaults, or spins forever, inside fmi2SetReal when a
/// live change of `Kp4` reaches it through the control socket: the change
/// is answered `not_applied` naming the fault, the fault is latched in the
/// cycle of the change (the hold from that row on), the run goes on to its
/// end, and the last writes are zero volts.
#[test]
fn a_controller_that_fails_on_a_live_change_is_a_controller_fault() {
    for (mode, name, want) in [
        (8, "set-crash", "controller_crashed"),
        (9, "set-hang", "controller_hung"),
    ] {
        let _g = serial();
        let sensors = Sensors::start();
        let fmu = misbehaving_fmu(PERIOD);
        let cfg = config(name, &sensors, &fmu, &format!("mode = {mode}"), "");
        let run = Run::new(name);
        let mut child = run.command(&cfg, Some(2.5)).spawn().unwrap();
        run.wait_rows(50, Duration::from_secs(30));
        let out = Command::new(BIN)
            .args(["set", "--socket"])
            .arg(run.log.with_extension("sock"))
            .arg("Kp4=300000")
            .output()
            .unwrap();
        let answer = String::from_utf8_lossy(&out.stdout);
        assert!(!out.status.success(), "{name}: {answer}");
        assert!(
            answer.starts_with("not_applied Kp4 value=300000 cycle=") && answer.contains(want),
            "{name}: {answer}"
        );
        let status = child.wait().unwrap();
        assert!(status.success(), "{name}");
        let s = run.summary();
        assert_eq!(s["faults"], serde_json::json!([want]), "{name}: {s}");
        assert_eq!(s["cycles"], 250, "{name}: the run lasts its duration");
        let change = &s["parameter_changes"][0];
        assert_eq!(change["outcome"], "not_applied", "{name}: {s}");
        let c = change["cycle"].as_u64().unwrap() as usize;
        assert_eq!(s["fault_details"][0]["cycle"].as_u64(), Some(c as u64));
        let l = Log::read(&run.log);
        let state = l.col("hw.state");
        assert!(
            state[..c].iter().all(|&v| v == 0.0),
            "{name}: running before"
        );
        assert!(
            state[c..].iter().all(|&v| v == 1.0),
            "{name}: hold from row {c}"
        );
        assert_eq!(l.rows.len(), 250, "{name}: one row a cycle");
        let writes = card_log(&run.card);
        let last = groups(&writes, writes[0].pid);
        assert!(
            last.last().unwrap().iter().all(|w| w.volts == 0.0),
            "{name}: zero volts last"
        );
    }
}
