//! The whole loop on the `robot` backend: stand-in DAQNavi cards, loopback
#![allow(clippy::needless_range_loop)] // index loops over the four pose / wrench components read clearer
//! NatNet and RDT servers, and a Rust controller double. Each injected fault
//! must be named and must put the drives into the safe state in the very
//! cycle in which it is detected.

mod common;

use common::{
    daq_lock, free_udp_port, loopback_robot, pd_controller, robot_config, run_for, scratch, Log,
    PdDouble, Rig, RigOptions, Timing, NPV, Q_NEUTRAL,
};
use hw_adapter::loopback::{bodies_at, RdtScene};
use hw_adapter::natnet::wire::Version;
use hw_adapter::robot_io::RobotIo;
use hw_adapter::runner::{self, CycleHook, RunError, Summary};
use hw_adapter::safety::Safety;

struct Hook<'a> {
    rig: &'a Rig,
    at: u64,
    inject: Box<dyn FnMut(&Rig) + 'a>,
}

impl CycleHook for Hook<'_> {
    fn before_read(&mut self, cycle: u64, _s: &mut Safety) {
        if cycle == self.at {
            (self.inject)(self.rig);
        }
    }
}

/// Runs `cycles` cycles, injecting at cycle 20; returns the summary, the log
/// and the first cycle with a fault.
fn run(
    name: &str,
    cycles: u64,
    inject: impl FnMut(&Rig) + 'static,
    tweak: impl FnOnce(&mut PdDouble),
) -> (Summary, Log, Option<usize>) {
    run_timed(name, cycles, Timing::Loaded, inject, tweak)
}

/// `run` with the sensor ages of `timing`.
fn run_timed(
    name: &str,
    cycles: u64,
    timing: Timing,
    inject: impl FnMut(&Rig) + 'static,
    tweak: impl FnOnce(&mut PdDouble),
) -> (Summary, Log, Option<usize>) {
    let _g = daq_lock();
    let (rig, cfg, mut backend) = loopback_robot(RigOptions {
        rdt: RdtScene {
            counts: [1_000_000, 0, -2_000_000, 0, 0, 500_000],
            ..RdtScene::default()
        },
        timing,
        ..RigOptions::default()
    });
    let mut pd = PdDouble::new([
        Q_NEUTRAL[0] + 0.001,
        Q_NEUTRAL[1],
        Q_NEUTRAL[2],
        Q_NEUTRAL[3] - 0.0005,
    ]);
    tweak(&mut pd);
    let mut ctl = pd_controller(pd);
    let log = scratch(&format!("loop-{name}-{}.csv", free_udp_port()));
    let mut hook = Hook {
        rig: &rig,
        at: 20,
        inject: Box::new(inject),
    };
    let opts = run_for(cycles as f64 * 0.01);
    let s = runner::run(&cfg, &mut backend, &mut ctl, &opts, Some(&log), &mut hook).unwrap();
    drop(backend);
    for ch in 0..4 {
        assert!(
            rig.fake.ao_volts(ch).abs() <= 10.0 / 4095.0 + 1e-12,
            "zero volts at the end on channel {ch}"
        );
    }
    let l = Log::read(&log);
    let first = l.col("hw.fault_count").iter().position(|&n| n > 0.0);
    (s, l, first)
}

/// The row where the fault appears is already the safe state, and the one
/// before it was still running the controller.
fn assert_safe_in_same_cycle(l: &Log, first: usize, want_state: f64) {
    let state = l.col("hw.state");
    assert_eq!(
        state[first], want_state,
        "safe state in the detecting cycle {first}"
    );
    assert!(
        first > 0 && state[first - 1] == 0.0,
        "running before the fault"
    );
    assert!(
        state[first..].iter().all(|&s| s == want_state),
        "fault latched"
    );
    let u: Vec<Vec<f64>> = (1..=4).map(|i| l.col(&format!("hw.u{i}"))).collect();
    if want_state == 2.0 {
        for ch in &u {
            assert!(
                ch[first..].iter().all(|&v| v == 0.0),
                "zero volts from the detecting cycle on"
            );
        }
    } else {
        // Position hold with gravity: near tau_g / (N/V) with the robot at rest.
        let tau_g = [-36.578, -29.916, -24.490, 231.922];
        for i in 0..4 {
            let v = u[i][first];
            let controller_v = l.col(&format!("controller.u{}", i + 1))[first];
            assert!(
                (v - tau_g[i] / NPV[i]).abs() < 0.05,
                "hold u{} = {v} vs {} (controller wanted {controller_v})",
                i + 1,
                tau_g[i] / NPV[i]
            );
        }
    }
}

#[test]
fn sound_sensors_run_the_controller_every_cycle() {
    let (s, l, first) = run("sound", 40, |_| {}, |_| {});
    assert_eq!(first, None, "faults: {:?}", s.fault_details);
    assert_eq!(s.cycles, 40);
    assert!(s.faults.is_empty());
    // The measured wrench reaches the controller in its frame: Fx 1 N, Fz -2 N, Mz 0.5 N m.
    let fx = l.col("controller.Fx_c");
    let mz = l.col("robot.Mz_c");
    assert!((fx[39] - 1.0).abs() < 1e-9 && (mz[39] - 0.5).abs() < 1e-9);
    // The controller's volts are written unchanged.
    assert_eq!(l.col("hw.u1")[39], l.col("controller.u1")[39]);
    assert!(l.col("hw.u1")[39] > 0.5);
    assert!((l.col("robot.z_c")[39] - 0.75).abs() < 1e-6);
}

#[test]
fn tracking_lost_holds_position() {
    let (s, l, first) = run(
        "tracking",
        40,
        |r| r.natnet.set(|sc| sc.bodies[1].params = 0),
        |_| {},
    );
    assert_eq!(s.faults, vec!["mocap_tracking_lost"]);
    assert_safe_in_same_cycle(&l, first.unwrap(), 1.0);
}

#[test]
fn silent_mocap_stream_holds_within_the_watchdog() {
    let (s, l, first) = run_timed(
        "silent",
        40,
        Timing::Strict,
        |r| r.natnet.set(|sc| sc.silent = true),
        |_| {},
    );
    assert_eq!(s.faults, vec!["mocap_stale"]);
    let first = first.unwrap();
    assert!(
        first <= 20 + 7,
        "stale detected at cycle {first} (max_age 50 ms)"
    );
    assert_safe_in_same_cycle(&l, first, 1.0);
}

#[test]
fn malformed_mocap_packets_hold() {
    let (s, l, first) = run(
        "malformed",
        40,
        |r| r.natnet.set(|sc| sc.malformed = 3),
        |_| {},
    );
    assert_eq!(s.faults, vec!["mocap_malformed"]);
    assert_safe_in_same_cycle(&l, first.unwrap(), 1.0);
}

#[test]
fn mocap_packet_loss_within_the_watchdog_is_tolerated() {
    // Every third frame of 120 Hz dropped: 25 ms gaps inside the 50 ms age.
    let (s, _l, first) = run_timed(
        "loss",
        40,
        Timing::Strict,
        |r| r.natnet.set(|sc| sc.drop_every = 3),
        |_| {},
    );
    assert_eq!(first, None, "{:?}", s.fault_details);
}

#[test]
fn rdt_status_fault_holds() {
    let (s, l, first) = run(
        "status",
        40,
        |r| r.rdt.set(|sc| sc.status = 0x4000_0000),
        |_| {},
    );
    assert_eq!(s.faults, vec!["ft_status"]);
    assert_safe_in_same_cycle(&l, first.unwrap(), 1.0);
}

#[test]
fn rdt_sequence_gap_holds() {
    let (s, l, first) = run("gap", 40, |r| r.rdt.set(|sc| sc.skip = 100), |_| {});
    assert_eq!(s.faults, vec!["ft_sequence_gap"]);
    assert_safe_in_same_cycle(&l, first.unwrap(), 1.0);
}

#[test]
fn wrench_beyond_its_limit_holds() {
    let (s, l, first) = run(
        "wrench",
        40,
        |r| r.rdt.set(|sc| sc.counts[5] = 90_000_000),
        |_| {},
    );
    assert_eq!(s.faults, vec!["wrench_limit"]);
    assert_safe_in_same_cycle(&l, first.unwrap(), 1.0);
}

#[test]
fn encoder_jump_gives_zero_volts() {
    let (s, l, first) = run("jump", 40, |r| r.fake.set_count(1, 5000), |_| {});
    assert_eq!(s.faults, vec!["encoder_jump"]);
    assert_eq!(first, Some(20), "detected in the cycle the counter jumped");
    assert_safe_in_same_cycle(&l, 20, 2.0);
}

#[test]
fn counter_vendor_error_gives_zero_volts_and_is_named() {
    let (s, l, first) = run("ioerror", 40, |r| r.fake.fail_read(0xE000_001C), |_| {});
    assert_eq!(s.faults, vec!["encoder_read"]);
    assert!(s.fault_details[0].detail.contains("ErrorDeviceIoTimeOut"));
    assert_safe_in_same_cycle(&l, first.unwrap(), 2.0);
}

#[test]
fn controller_error_holds() {
    let (s, l, first) = run("controller", 40, |_| {}, |pd| pd.fail_at_step = Some(20));
    assert_eq!(s.faults, vec!["controller_error"]);
    assert_eq!(first, Some(20));
    assert_safe_in_same_cycle(&l, 20, 1.0);
}

#[test]
fn estop_input_ends_the_run_with_zero_volts() {
    let (s, l, first) = run_estop();
    assert_eq!(s.faults, vec!["estop"]);
    assert_eq!(s.stop_reason, "estop");
    assert_eq!(
        first,
        Some(l.rows.len() - 1),
        "the e-stop cycle is the last"
    );
    assert_eq!(l.col("hw.state")[first.unwrap()], 2.0);
}

fn run_estop() -> (Summary, Log, Option<usize>) {
    // The e-stop as a file (the DI path is covered by the daqnavi test of
    // the input); created at cycle 20.
    let file = scratch(&format!("estop-{}", free_udp_port()));
    let _ = std::fs::remove_file(&file);
    let f2 = file.clone();
    let _g = daq_lock();
    let (rig, cfg, mut backend) = loopback_robot(RigOptions {
        extra_config: format!("[estop]\nfile = \"{}\"\n", file.display()),
        ..RigOptions::default()
    });
    let mut ctl = pd_controller(PdDouble::new(Q_NEUTRAL));
    let log = scratch(&format!("loop-estop-{}.csv", free_udp_port()));
    let mut hook = Hook {
        rig: &rig,
        at: 20,
        inject: Box::new(move |_| std::fs::write(&f2, b"stop").unwrap()),
    };
    let opts = run_for(1.0);
    let s = runner::run(&cfg, &mut backend, &mut ctl, &opts, Some(&log), &mut hook).unwrap();
    drop(backend);
    let _ = std::fs::remove_file(&file);
    for ch in 0..4 {
        assert!(rig.fake.ao_volts(ch).abs() <= 10.0 / 4095.0 + 1e-12);
    }
    let l = Log::read(&log);
    let first = l.col("hw.fault_count").iter().position(|&n| n > 0.0);
    (s, l, first)
}

#[test]
fn a_version_mismatch_is_a_named_malformed_fault_not_a_wrong_pose() {
    // Server streams 3.1 while the config pins 4.1: every frame is rejected,
    // so motion capture never has a valid sample and the loop never starts.
    let _g = daq_lock();
    let (rig, mut cfg, mut backend) = loopback_robot(RigOptions {
        natnet_version: Version::new(3, 1),
        ..RigOptions::default()
    });
    cfg.io.sensor_ready_timeout_s = 0.2;
    let mut ctl = pd_controller(PdDouble::new(Q_NEUTRAL));
    let opts = run_for(0.1);
    let log = scratch(&format!("loop-mismatch-{}.csv", free_udp_port()));
    let begin = std::time::Instant::now();
    let err = runner::run(
        &cfg,
        &mut backend,
        &mut ctl,
        &opts,
        Some(&log),
        &mut runner::NoHook,
    )
    .unwrap_err();
    let waited = begin.elapsed().as_secs_f64();
    let RunError::SensorsNotReady { timeout_s, detail } = &err else {
        panic!("{err}");
    };
    assert_eq!(*timeout_s, 0.2);
    assert!(
        detail.starts_with("motion capture: mocap_") && detail.contains("mocap_malformed: "),
        "{err}"
    );
    assert!(
        !detail.contains("encoders") && !detail.contains("F/T"),
        "{err}"
    );
    assert!((0.2..1.0).contains(&waited), "waited {waited} s");
    assert!(
        !log.exists(),
        "no cycle ran (the log is created just before the first)"
    );
    drop(backend);
    for ch in 0..4 {
        // Zero volts on the 12-bit card: within one code of 0 V.
        assert!(
            rig.fake.ao_volts(ch).abs() <= 10.0 / 4095.0 + 1e-12,
            "channel {ch} never energised"
        );
    }
}

#[test]
fn the_first_cycle_waits_for_a_late_motion_capture_stream() {
    // The first NatNet frame comes 150 ms after the backend opened (Motive
    // starting its stream late); the F/T stream and the encoders are there.
    // The loop must start on a valid pose, not fault on "no frame yet".
    let _g = daq_lock();
    let (rig, cfg, mut backend) = loopback_robot(RigOptions {
        natnet_silent: true,
        ..RigOptions::default()
    });
    assert_eq!(cfg.io.sensor_ready_timeout_s, 1.0, "the default");
    let log = scratch(&format!("loop-late-{}.csv", free_udp_port()));
    let mut ctl = pd_controller(PdDouble::new(Q_NEUTRAL));
    let begin = std::time::Instant::now();
    let s = std::thread::scope(|scope| {
        scope.spawn(|| {
            std::thread::sleep(std::time::Duration::from_millis(150));
            rig.natnet.set(|sc| sc.silent = false);
        });
        runner::run(
            &cfg,
            &mut backend,
            &mut ctl,
            &run_for(0.2),
            Some(&log),
            &mut runner::NoHook,
        )
        .unwrap()
    });
    assert!(
        begin.elapsed().as_secs_f64() >= 0.15 + 0.2,
        "waited for the stream, then ran 20 cycles"
    );
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    assert_eq!(s.cycles, 20);
    let l = Log::read(&log);
    assert_eq!(l.col("hw.state")[0], 0.0, "running from the first cycle");
    assert!(
        (l.col("robot.z_c")[0] - 0.75).abs() < 1e-6,
        "a measured pose in the first row"
    );
}

#[test]
fn a_missing_vendor_library_stops_the_start_with_a_named_fault() {
    let _g = daq_lock();
    let mut cfg = robot_config(free_udp_port(), free_udp_port(), "");
    cfg.daqnavi.as_mut().unwrap().library = "/nonexistent/dir/libbiodaq.so".into();
    let e = RobotIo::open(&cfg).err().unwrap();
    assert_eq!(e.fault().name(), "vendor_library");
    cfg.daqnavi.as_mut().unwrap().library = common::wrong_library();
    let e = RobotIo::open(&cfg).err().unwrap();
    assert_eq!(e.fault().name(), "vendor_library");
    assert!(e.to_string().contains("AdxDaqNaviLibInitialize"), "{e}");
}

/// A hook that injects at cycle 20, clears the cause at 40 and asks for a
/// reset at 50.
struct ResetHook<'a> {
    rig: &'a Rig,
}

impl CycleHook for ResetHook<'_> {
    fn before_read(&mut self, cycle: u64, s: &mut Safety) {
        match cycle {
            20 => self.rig.natnet.set(|sc| sc.bodies[1].params = 0),
            30 => s.request_reset(), // refused: the body is still not tracked
            40 => self
                .rig
                .natnet
                .set(|sc| sc.bodies = bodies_at([0.0, 0.75, 0.0, 0.0], 1, 2)),
            50 => s.request_reset(),
            _ => {}
        }
    }
}

#[test]
fn a_latched_fault_needs_an_explicit_reset_with_sound_readings() {
    let _g = daq_lock();
    let (rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let mut ctl = pd_controller(PdDouble::new(Q_NEUTRAL));
    let log = scratch(&format!("loop-reset-{}.csv", free_udp_port()));
    let opts = run_for(0.7);
    let s = runner::run(
        &cfg,
        &mut backend,
        &mut ctl,
        &opts,
        Some(&log),
        &mut ResetHook { rig: &rig },
    )
    .unwrap();
    assert_eq!(s.faults, vec!["mocap_tracking_lost"]);
    assert_eq!((s.resets, s.resets_refused), (1, 1));
    let state = Log::read(&log).col("hw.state");
    let first = state.iter().position(|&v| v != 0.0).unwrap();
    assert!((20..=23).contains(&first), "fault seen at {first}");
    assert!(
        state[first..50].iter().all(|&v| v == 1.0),
        "held through the refused reset and until the reset at 50"
    );
    assert!(
        state[50..].iter().all(|&v| v == 0.0),
        "running again after the reset"
    );
}

/// Mocap tracking lost at 20 and restored at 40; the controller's command
/// has drifted 7.3 mm on actuator 2 by then (its admittance kept integrating
/// the real wrench during the hold) and returns to the held lengths at its
/// step 52. Resets asked at 50 (refused) and 60 (granted).
struct BumplessHook<'a> {
    rig: &'a Rig,
}

impl CycleHook for BumplessHook<'_> {
    fn before_read(&mut self, cycle: u64, s: &mut Safety) {
        match cycle {
            20 => self.rig.natnet.set(|sc| sc.bodies[1].params = 0),
            40 => self
                .rig
                .natnet
                .set(|sc| sc.bodies = bodies_at([0.0, 0.75, 0.0, 0.0], 1, 2)),
            50 | 60 => s.request_reset(),
            _ => {}
        }
    }
}

#[test]
fn a_reset_is_refused_until_the_controller_command_agrees_with_the_hold() {
    let _g = daq_lock();
    let (rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let mut drifted = Q_NEUTRAL;
    drifted[1] += 0.0073;
    let mut pd = PdDouble::new(Q_NEUTRAL);
    pd.retarget = vec![(25, drifted), (52, Q_NEUTRAL)];
    let mut ctl = pd_controller(pd);
    let log = scratch(&format!("loop-bumpless-{}.csv", free_udp_port()));
    let s = runner::run(
        &cfg,
        &mut backend,
        &mut ctl,
        &run_for(0.8),
        Some(&log),
        &mut BumplessHook { rig: &rig },
    )
    .unwrap();
    assert_eq!(
        s.faults,
        vec!["mocap_tracking_lost"],
        "{:?}",
        s.fault_details
    );
    assert_eq!((s.resets, s.resets_refused), (1, 1));
    let refusal = &s.reset_refusals[0];
    assert_eq!(refusal.cycle, 50);
    assert!(
        refusal.reason.starts_with(
            "reset refused: controller command 7.3 mm from the held position on actuator 2"
        ),
        "{}",
        refusal.reason
    );
    let l = Log::read(&log);
    let state = l.col("hw.state");
    assert!(state[24..60].iter().all(|&v| v == 1.0), "held until 60");
    assert!(state[60..].iter().all(|&v| v == 0.0), "running after 60");
    // The refusal mattered: at 50 the controller asked for a jump beyond
    // what the rate limit allows in one cycle.
    let max_step = cfg.safety.voltage_rate_limit * cfg.r#loop.period_s;
    let (ctl_u2, hw_u2) = (l.col("controller.u2"), l.col("hw.u2"));
    assert!(
        (ctl_u2[50] - hw_u2[49]).abs() > max_step,
        "{} -> {}",
        hw_u2[49],
        ctl_u2[50]
    );
    // Granted at 60: every later cycle's volts continue without a jump.
    for ch in 1..=4 {
        let u = l.col(&format!("hw.u{ch}"));
        for k in 60..u.len() {
            assert!(
                (u[k] - u[k - 1]).abs() <= max_step,
                "u{ch} jumps {} -> {} V at cycle {k}",
                u[k - 1],
                u[k]
            );
        }
    }
}

#[test]
fn the_reset_tolerance_must_be_a_positive_length() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let sim =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/sim.toml")).unwrap();
    assert!(sim.contains("reset_tolerance_m = 0.002"));
    for bad in ["0.0", "-0.001", "nan", "inf"] {
        let p = dir.join(format!("bad-reset-tolerance-{bad}.toml"));
        std::fs::write(
            &p,
            sim.replace(
                "reset_tolerance_m = 0.002",
                &format!("reset_tolerance_m = {bad}"),
            ),
        )
        .unwrap();
        let e = hw_adapter::config::Config::from_file(&p)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("safety.reset_tolerance_m"), "{bad}: {e}");
    }
    // Absent: the default, 2 mm.
    let p = dir.join("default-reset-tolerance.toml");
    std::fs::write(&p, sim.replace("reset_tolerance_m = 0.002", "")).unwrap();
    let cfg = hw_adapter::config::Config::from_file(&p).unwrap();
    assert_eq!(cfg.safety.reset_tolerance_m, 0.002);
}
