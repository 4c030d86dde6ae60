//! Live parameter changes through the control socket, with the real
//! components: the controller FMU from dist/ hosted in the real child
//! process (`hw_adapter host-controller`), the loopback robot (NatNet and
//! RDT servers, stand-in cards), a real Unix socket and the real client.
//! A change is applied between two doSteps and shows from the cycle whose
//! doStep first ran with it; a refused one keeps the old value, is logged
//! and answered, and the loop runs on without a fault.

mod common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::{
    daq_lock, free_udp_port, hosted_config, loopback_robot, run_for, scratch, Log, RigOptions, NPV,
};
use hw_adapter::config::Config;
use hw_adapter::isolation::{ControllerLink, Hosted};
use hw_adapter::live::{ChangeRecord, Client, ServerOptions};
use hw_adapter::runner::{self, NoHook, Summary};

const PERIOD: f64 = 0.01;

/// Waits for the socket, then connects.
fn connect(socket: &Path) -> Client {
    let until = Instant::now() + Duration::from_secs(10);
    loop {
        match Client::connect(socket) {
            Ok(c) => return c,
            Err(e) if Instant::now() > until => panic!("{}: {e}", socket.display()),
            Err(_) => std::thread::sleep(Duration::from_millis(5)),
        }
    }
}

struct Run {
    summary: Summary,
    changes: Vec<ChangeRecord>,
    answers: Vec<String>,
    log: Log,
    events: String,
}

/// Runs the loop for `seconds` with a control server on a real socket;
/// `client` talks to it from another thread while the loop runs.
fn run_with_client(
    cfg: &Config,
    controller: &mut dyn ControllerLink,
    backend: &mut dyn hw_adapter::backend::Backend,
    seconds: f64,
    client: impl FnOnce(&mut Client) -> Vec<String> + Send + 'static,
) -> Run {
    run_with(cfg, controller, backend, seconds, None, client)
}

/// `run_with_client`, also watching `parameter_file`.
fn run_with(
    cfg: &Config,
    controller: &mut dyn ControllerLink,
    backend: &mut dyn hw_adapter::backend::Backend,
    seconds: f64,
    parameter_file: Option<PathBuf>,
    client: impl FnOnce(&mut Client) -> Vec<String> + Send + 'static,
) -> Run {
    let tag = free_udp_port();
    let log_path = scratch(&format!("live-{tag}.csv"));
    let socket = scratch(&format!("live-{tag}.sock"));
    let events = hw_adapter::session::parameter_log(&log_path);
    let o = ServerOptions {
        socket: Some(socket.clone()),
        parameter_file,
        events: Some(events.clone()),
        period_s: cfg.r#loop.period_s,
        max_per_cycle: cfg.control.max_per_cycle,
    };
    let s = socket.clone();
    let talker = std::thread::spawn(move || client(&mut connect(&s)));
    let summary = runner::run_live(
        cfg,
        backend,
        controller,
        &run_for(seconds),
        Some(&log_path),
        &mut NoHook,
        Some(&o),
    )
    .unwrap();
    let answers = talker.join().unwrap();
    let changes = summary.parameter_changes.clone();
    assert_eq!(summary.control_socket, Some(socket.display().to_string()));
    assert!(!socket.exists(), "the socket is removed at the end");
    Run {
        summary,
        changes,
        answers,
        log: Log::read(&log_path),
        events: std::fs::read_to_string(&events).unwrap(),
    }
}

fn change<'a>(r: &'a Run, name: &str, requested: &str) -> &'a ChangeRecord {
    r.changes
        .iter()
        .find(|c| c.name == name && c.requested == requested)
        .unwrap_or_else(|| panic!("no record of {name}={requested}: {:?}", r.changes))
}

/// The parameter log's rows as (column -> text) maps.
fn event_rows(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            // Reasons with commas are quoted: split the quoted field whole.
            let mut fields = Vec::new();
            let mut cur = String::new();
            let mut quoted = false;
            for ch in l.chars() {
                match ch {
                    '"' => quoted = !quoted,
                    ',' if !quoted => fields.push(std::mem::take(&mut cur)),
                    c => cur.push(c),
                }
            }
            fields.push(cur);
            header.iter().map(|h| h.to_string()).zip(fields).collect()
        })
        .collect()
}

/// The loopback robot at rest with X_r 1 mm above the measured (static)
/// pose, so the PD law has an error e4 = q4_d - q4_c for Kp4 to act on;
/// the conventional controller, so q_d = IK(X_a) stays put.
fn offset_reference_rig() -> (common::Rig, Config, hw_adapter::robot_io::RobotIo) {
    let (rig, cfg, backend) = loopback_robot(RigOptions::default());
    let cfg = hosted_config(
        &cfg,
        "[reference]\npose = [0.0, 0.751, 0.0, 0.0]\nwrench = [0.0, 0.0, 0.0, 0.0]\n\
         [controller.parameters]\navoidance = false\n",
    );
    (rig, cfg, backend)
}

#[test]
fn a_gain_change_applies_from_the_next_cycle_and_refusals_keep_the_old_value() {
    let _g = daq_lock();
    let (_rig, cfg, mut backend) = offset_reference_rig();
    let mut ctl = Hosted::spawn(&cfg, Path::new(env!("CARGO_BIN_EXE_hw_adapter"))).unwrap();
    let r = run_with_client(&cfg, &mut ctl, &mut backend, 1.5, |c| {
        std::thread::sleep(Duration::from_millis(400));
        let mut answers = vec![c.set("Kp4=300000").unwrap()];
        for bad in [
            "Kp9=1",
            "R1=0.35",
            "Kp4=NaN",
            "Kp4=-5",
            "Omega_lim=120",
            "x_a=0.1",
            // Passes the table (no bounds there); the FMU refuses it.
            "anti_chatter_dwell=0",
        ] {
            answers.push(c.set(bad).unwrap());
        }
        answers.push(c.request("get Kp4").unwrap().remove(0));
        answers
    });
    let s = &r.summary;
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    assert_eq!(s.cycles, 150, "the loop ran every cycle");
    assert_eq!(r.log.rows.len(), 150);

    // The accepted change: answered, recorded with its cycle and time.
    let kp = change(&r, "Kp4", "300000");
    assert_eq!(kp.outcome, "applied", "{kp:?}");
    assert_eq!(kp.new, 300000.0);
    let c = kp.cycle as usize;
    assert!(c > 10 && c < 140, "applied at cycle {c}");
    assert!((kp.time - c as f64 * PERIOD).abs() < 1e-12);
    assert!(
        kp.cycle - kp.received_cycle <= 2,
        "applied {} cycles after it arrived",
        kp.cycle - kp.received_cycle
    );
    assert!(
        r.answers[0].starts_with(&format!(
            "applied Kp4 old={} new=300000 cycle={c} time=",
            kp.old
        )),
        "{}",
        r.answers[0]
    );
    println!(
        "Kp4 set: received in cycle {}, applied before the doStep of cycle {c} ({:.2} ms from arrival to answer)",
        kp.received_cycle, kp.latency_ms
    );

    // The log: the parameter column changes in the cycle of the change,
    // and so does u4, by exactly dKp4 e4 / forcePerVolt4 (e4 constant: the
    // robot does not move, X_a stays at X_r); X_a and q_d do not move.
    let kp4 = r.log.col("controller.Kp4");
    let u4 = r.log.col("controller.u4");
    assert!(kp4[..c].iter().all(|&k| k == kp.old), "before cycle {c}");
    assert!(kp4[c..].iter().all(|&k| k == 300000.0), "from cycle {c}");
    let q4_d = r.log.col("controller.q4_d");
    let q4_c = r.log.col("robot.q4_c");
    let e4 = q4_d[c] - q4_c[c];
    assert!(e4.abs() > 5e-4, "e4 = {e4}");
    let expected = (300000.0 - kp.old) * e4 / NPV[3];
    assert!(
        ((u4[c] - u4[c - 1]) - expected).abs() < 1e-9,
        "u4 {} -> {}: expected a change of {expected}",
        u4[c - 1],
        u4[c]
    );
    assert!(
        (u4[c - 1] - u4[c - 2]).abs() < 1e-12,
        "u4 steady before the change"
    );
    assert!(
        (u4[c + 1] - u4[c]).abs() < 1e-12,
        "u4 steady after the change"
    );
    for col in ["controller.z_a", "controller.q4_d", "controller.q1_d"] {
        let v = r.log.col(col);
        assert_eq!(v[c], v[c - 1], "{col} does not jump with a gain change");
    }

    // Every refusal: answered with the reason, recorded, the value kept.
    for (name, value, why) in [
        ("Kp9", "1", "no such variable"),
        ("R1", "0.35", "structural"),
        ("Kp4", "NaN", "not a finite number"),
        ("Kp4", "-5", "must not be negative"),
        ("Omega_lim", "120", "outside its range [0, 90]"),
        ("x_a", "0.1", "is an output"),
        ("anti_chatter_dwell", "0", "anti_chatter_dwell"),
    ] {
        let rec = change(&r, name, value);
        assert_eq!(rec.outcome, "refused", "{rec:?}");
        assert!(rec.reason.contains(why), "{name}={value}: {}", rec.reason);
        let answer = r
            .answers
            .iter()
            .find(|a| a.starts_with(&format!("refused {name} value={value} ")))
            .unwrap_or_else(|| panic!("no answer for {name}={value}: {:?}", r.answers));
        assert!(answer.contains(why), "{answer}");
        if rec.old.is_finite() {
            assert_eq!(rec.new, rec.old, "{name}: the old value is kept");
        }
    }
    // The FMU's own refusal: made in the host, the old value read back.
    let dwell = change(&r, "anti_chatter_dwell", "0");
    assert!(
        dwell.reason.contains("previous value is kept"),
        "{}",
        dwell.reason
    );
    assert!(r
        .log
        .col("controller.anti_chatter_dwell")
        .iter()
        .all(|&d| d == dwell.old));
    // The refusals came after the gain change: Kp4 is still 300000.
    assert_eq!(r.log.last("controller.Kp4"), 300000.0);
    assert_eq!(r.answers.last().unwrap(), "value Kp4=300000");

    // The parameter log beside the session log has every change.
    let rows = event_rows(&r.events);
    assert_eq!(rows.len(), r.changes.len());
    assert_eq!(rows.len(), 8);
    let kp_row = rows
        .iter()
        .find(|row| row["name"] == "Kp4" && row["outcome"] == "applied")
        .unwrap();
    assert_eq!(kp_row["cycle"], c.to_string());
    assert_eq!(kp_row["time"].parse::<f64>().unwrap(), kp.time);
    assert_eq!(kp_row["new"], "300000");
    assert_eq!(
        rows.iter()
            .filter(|row| row["outcome"] == "refused")
            .count(),
        7
    );
}

#[test]
fn an_admittance_stiffness_change_is_bumpless() {
    let _g = daq_lock();
    // A constant 2 N push on z (RDT counts at 1e6 per N): the admittance
    // deflects X_a toward F / k_z; a stiffer k_z mid-run changes the
    // acceleration at once and the position not at all.
    let mut rdt = hw_adapter::loopback::RdtScene::default();
    rdt.counts[2] = 2_000_000;
    let (_rig, cfg, mut backend) = loopback_robot(RigOptions {
        rdt,
        ..RigOptions::default()
    });
    let cfg = hosted_config(&cfg, "[controller.parameters]\navoidance = false\n");
    let mut ctl = Hosted::spawn(&cfg, Path::new(env!("CARGO_BIN_EXE_hw_adapter"))).unwrap();
    let r = run_with_client(&cfg, &mut ctl, &mut backend, 1.5, |c| {
        std::thread::sleep(Duration::from_millis(700));
        vec![c.set("k_z=2000").unwrap()]
    });
    let s = &r.summary;
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    assert_eq!(s.cycles, 150);
    let k = change(&r, "k_z", "2000");
    assert_eq!(k.outcome, "applied", "{k:?}");
    let c = k.cycle as usize;
    assert!(c > 20 && c < 140, "applied at cycle {c}");
    let z = r.log.col("controller.z_a");
    let x = z[c - 1] - 0.75;
    assert!(x.abs() > 2e-4, "deflected by {x} m before the change");
    // Increments (velocity * t_s) and their differences (acceleration * t_s^2).
    let d = |n: usize| z[n] - z[n - 1];
    let dd = |n: usize| d(n) - d(n - 1);
    // What the new value implies for one sample: the spring force changes
    // by dk x, the position over one sample by about dk x t_s^2 / (2 m).
    let m_z = r.log.last("controller.m_z");
    let implied = (2000.0 - k.old) * x.abs() * PERIOD * PERIOD / (2.0 * m_z);
    let step_in_accel = (c..c + 3)
        .map(|n| (dd(n) - dd(n - 1)).abs())
        .fold(0.0, f64::max);
    let smooth_before = (c - 10..c - 1)
        .map(|n| (dd(n) - dd(n - 1)).abs())
        .fold(0.0, f64::max);
    println!(
        "k_z 500 -> 2000 at cycle {c}: x = {x:.6} m, increment {:.3e} -> {:.3e} m, \
         largest change of the second difference {step_in_accel:.3e} m (implied {implied:.3e}, \
         before {smooth_before:.3e})",
        d(c - 1),
        d(c)
    );
    // No jump: the position moves on from where it was, its increment
    // changes by no more than the new stiffness implies.
    assert!(
        (d(c) - d(c - 1)).abs() <= (dd(c - 1)).abs() + 2.0 * implied,
        "z_a jumps: increment {} -> {} (implied {implied})",
        d(c - 1),
        d(c)
    );
    // And the change acts: the second difference steps by about the
    // implied amount at the change, far more than the smooth motion before.
    assert!(
        step_in_accel > 0.5 * implied && step_in_accel < 2.0 * implied,
        "step {step_in_accel} vs implied {implied}"
    );
    assert!(
        smooth_before < 0.1 * implied,
        "{smooth_before} vs {implied}"
    );
    for i in 1..=4 {
        let q = r.log.col(&format!("controller.q{i}_d"));
        assert!(
            (q[c] - q[c - 1]).abs() <= (q[c - 1] - q[c - 2]).abs() + 1e-6,
            "q{i}_d jumps at the change"
        );
    }
}

#[test]
fn the_in_process_controller_takes_the_same_changes() {
    let _g = daq_lock();
    let (_rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let cfg = hosted_config(&cfg, "[controller.parameters]\navoidance = false\n");
    let mut ctl = hw_adapter::session::open_controller_in_process(&cfg).unwrap();
    // The FMU itself refuses what the table would have stopped: a
    // structural parameter between steps, NaN, a vr that is no parameter.
    let r1 = admittance_controller_table::R1;
    for (vr, value) in [
        (r1, 0.35),
        (admittance_controller_table::KP4, f64::NAN),
        (9999, 1.0),
    ] {
        match ctl.set_parameter(vr, value).unwrap() {
            hw_adapter::controller::SetResult::Refused { old, reason } => {
                println!("vr {vr} = {value}: refused ({reason}), kept {old}");
            }
            other => panic!("vr {vr} = {value}: {other:?}"),
        }
    }
    let r = run_with_client(&cfg, &mut ctl, &mut backend, 0.8, |c| {
        std::thread::sleep(Duration::from_millis(300));
        vec![
            c.set("k_x=300").unwrap(),
            c.set("selected_psi=false").unwrap(),
            c.set("anti_chatter=hysteresis").unwrap(),
            c.set("ft_roll=4").unwrap(),
        ]
    });
    assert!(r.summary.faults.is_empty(), "{:?}", r.summary.fault_details);
    assert_eq!(r.summary.controller_isolation, "in_process");
    assert_eq!(r.summary.cycles, 80);
    for (name, value, new) in [
        ("k_x", "300", 300.0),
        ("selected_psi", "false", 0.0),
        ("anti_chatter", "hysteresis", 1.0),
    ] {
        let rec = change(&r, name, value);
        assert_eq!(rec.outcome, "applied", "{rec:?}");
        assert_eq!(rec.new, new);
        let col = r.log.col(&format!("controller.{name}"));
        let c = rec.cycle as usize;
        assert!(col[..c].iter().all(|&v| v == rec.old), "{name} before");
        assert!(col[c..].iter().all(|&v| v == new), "{name} after");
    }
    let roll = change(&r, "ft_roll", "4");
    assert_eq!(roll.outcome, "refused");
    assert!(roll.reason.contains("outside its range"), "{}", roll.reason);
    assert!(r.answers[0].starts_with("applied k_x "), "{:?}", r.answers);
}

/// Writes `text` to `path` as an editor does: a new file renamed over it.
fn write_file(path: &Path, text: &str) {
    let tmp = path.with_extension("toml.tmp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

#[test]
fn a_watched_parameter_file_applies_what_changes_in_it() {
    let _g = daq_lock();
    let (_rig, cfg, mut backend) = offset_reference_rig();
    let file = scratch(&format!("tunables-{}.toml", free_udp_port()));
    // Kp4 as the controller has it (not asked for), a dead zone that differs.
    std::fs::write(&file, "Kp4 = 255168.2\ndeadZone_Fz = 0.5\n").unwrap();
    let mut ctl = Hosted::spawn(&cfg, Path::new(env!("CARGO_BIN_EXE_hw_adapter"))).unwrap();
    let f = file.clone();
    let r = run_with(
        &cfg,
        &mut ctl,
        &mut backend,
        1.5,
        Some(file.clone()),
        move |_| {
            std::thread::sleep(Duration::from_millis(400));
            write_file(&f, "Kp4 = 280000\ndeadZone_Fz = 0.5\nOmega_lim = 120\n");
            std::thread::sleep(Duration::from_millis(400));
            write_file(&f, "Kp4 = \n");
            std::thread::sleep(Duration::from_millis(300));
            Vec::new()
        },
    );
    assert!(r.summary.faults.is_empty(), "{:?}", r.summary.fault_details);
    assert_eq!(r.summary.cycles, 150);
    assert!(
        r.changes.iter().all(|c| c.source == "file"),
        "{:?}",
        r.changes
    );
    assert_eq!(r.changes.len(), 4, "{:?}", r.changes);
    // At the start: only what differs from the controller.
    let dz = change(&r, "deadZone_Fz", "0.5");
    assert_eq!((dz.outcome.as_str(), dz.cycle, dz.new), ("applied", 0, 0.5));
    // The edit: the changed entries only; the refused one keeps its value.
    let kp = change(&r, "Kp4", "280000");
    assert_eq!(kp.outcome, "applied", "{kp:?}");
    let c = kp.cycle as usize;
    assert!(c > 10, "applied at cycle {c}");
    let kp4 = r.log.col("controller.Kp4");
    assert!(kp4[..c].iter().all(|&k| k == kp.old) && kp4[c..].iter().all(|&k| k == 280000.0));
    let lim = change(&r, "Omega_lim", "120");
    assert_eq!(lim.outcome, "refused");
    assert!(lim.reason.contains("outside its range"), "{}", lim.reason);
    // A version that does not parse: refused naming the file, nothing applied.
    let bad = change(&r, "parameter_file", &file.display().to_string());
    assert_eq!(bad.outcome, "refused");
    assert!(
        bad.reason.contains("nothing of this version is applied"),
        "{}",
        bad.reason
    );
    assert_eq!(r.log.last("controller.Kp4"), 280000.0);
    let rows = event_rows(&r.events);
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|row| row["source"] == "file"));
}
