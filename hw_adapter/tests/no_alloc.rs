//! The loop does not allocate once running: 100 cycles on the robot backend
//! (loopback NatNet and RDT, stand-in cards, a Rust controller double, CSV
//! log on; the real controller FMU out of process, also while parameters
//! change through the control socket) are counted by a
//! global allocator that counts the loop thread only.

mod common;

use common::{
    daq_lock, free_udp_port, hosted_config, loopback_robot, pd_controller, run_for, scratch,
    PdDouble, RigOptions, Q_NEUTRAL,
};
use hw_adapter::runner::{self, CycleHook};
use hw_adapter::safety::Safety;

#[global_allocator]
static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;

/// Counts cycles 20 to 120 (the loop runs on the calling thread).
#[derive(Default)]
struct Window {
    watch: Option<alloc_count::Watch>,
    allocations: Option<usize>,
}

impl CycleHook for Window {
    fn before_read(&mut self, cycle: u64, _s: &mut Safety) {
        match cycle {
            20 => self.watch = Some(alloc_count::watch()),
            120 => self.allocations = self.watch.take().map(alloc_count::Watch::stop),
            _ => {}
        }
    }
}

#[test]
fn the_running_loop_does_not_allocate() {
    // The counter sees this thread's allocations.
    let (probe, allocations) = alloc_count::count(|| std::hint::black_box(vec![1u8; 64]));
    assert!(allocations >= 1);
    drop(probe);

    let _g = daq_lock();
    let (_rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let mut ctl = pd_controller(PdDouble::new(Q_NEUTRAL));
    let log = scratch(&format!("noalloc-{}.csv", free_udp_port()));
    let opts = run_for(1.3);
    let mut window = Window::default();
    let s = runner::run(&cfg, &mut backend, &mut ctl, &opts, Some(&log), &mut window).unwrap();
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    assert_eq!(s.log_rows_dropped, 0);
    assert_eq!(
        window.allocations,
        Some(0),
        "allocations in 100 running cycles"
    );
}

/// The same with the real controller FMU out of process: the loop's side
/// of the shared-memory exchange allocates nothing either.
#[test]
fn the_running_loop_does_not_allocate_with_the_controller_out_of_process() {
    let _g = daq_lock();
    let (_rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let cfg = hosted_config(&cfg, "");
    let mut ctl = hw_adapter::isolation::Hosted::spawn(
        &cfg,
        std::path::Path::new(env!("CARGO_BIN_EXE_hw_adapter")),
    )
    .unwrap();
    let log = scratch(&format!("noalloc-hosted-{}.csv", free_udp_port()));
    let mut window = Window::default();
    let s = runner::run(
        &cfg,
        &mut backend,
        &mut ctl,
        &run_for(1.3),
        Some(&log),
        &mut window,
    )
    .unwrap();
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    assert_eq!(s.controller_isolation, "process");
    assert!(s.exchange.as_ref().is_some_and(|x| x.exchanges >= 120));
    assert_eq!(
        window.allocations,
        Some(0),
        "allocations in 100 running cycles"
    );
}

/// Opens a gate at cycle 30, inside the counted window, for the client.
struct Gated {
    window: Window,
    gate: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl CycleHook for Gated {
    fn before_read(&mut self, cycle: u64, s: &mut Safety) {
        self.window.before_read(cycle, s);
        if cycle == 30 {
            self.gate.store(true, std::sync::atomic::Ordering::Release);
        }
    }
}

/// The same with live parameter changes arriving through the control
/// socket inside the counted window: the loop's side of the queues and of
/// the SET_PARAMETER exchange allocates nothing, for an applied change and
/// for one the FMU refuses.
#[test]
fn the_running_loop_does_not_allocate_while_parameters_change() {
    use hw_adapter::live::{Client, ServerOptions};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;

    let _g = daq_lock();
    let (_rig, cfg, mut backend) = loopback_robot(RigOptions::default());
    let cfg = hosted_config(&cfg, "");
    let tag = free_udp_port();
    let mut ctl = hw_adapter::isolation::Hosted::spawn(
        &cfg,
        std::path::Path::new(env!("CARGO_BIN_EXE_hw_adapter")),
    )
    .unwrap();
    let socket = scratch(&format!("noalloc-live-{tag}.sock"));
    let o = ServerOptions {
        socket: Some(socket.clone()),
        parameter_file: None,
        events: None,
        period_s: cfg.r#loop.period_s,
        max_per_cycle: cfg.control.max_per_cycle,
    };
    let gate = Arc::new(AtomicBool::new(false));
    let open = gate.clone();
    let talker = std::thread::spawn(move || {
        let until = std::time::Instant::now() + std::time::Duration::from_secs(10);
        let mut c = loop {
            match Client::connect(&socket) {
                Ok(c) => break c,
                Err(e) if std::time::Instant::now() > until => panic!("{e}"),
                Err(_) => std::thread::sleep(std::time::Duration::from_millis(2)),
            }
        };
        while !open.load(Ordering::Acquire) {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        [
            "Kp4=260000",
            "k_z=600",
            "selected_psi=false",
            "anti_chatter_dwell=0",
        ]
        .map(|a| c.set(a).unwrap())
    });
    let mut hook = Gated {
        window: Window::default(),
        gate,
    };
    let log = scratch(&format!("noalloc-live-{tag}.csv"));
    let s = runner::run_live(
        &cfg,
        &mut backend,
        &mut ctl,
        &run_for(1.3),
        Some(&log),
        &mut hook,
        Some(&o),
    )
    .unwrap();
    let answers = talker.join().unwrap();
    let changes = &s.parameter_changes;
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    assert_eq!(changes.len(), 4, "{changes:?}");
    for c in &changes[..3] {
        assert_eq!(c.outcome, "applied", "{c:?}");
    }
    assert_eq!(changes[3].outcome, "refused", "{:?}", changes[3]);
    for c in changes {
        assert!(
            c.cycle > 20 && c.cycle < 120,
            "{} answered in cycle {}, outside the counted window",
            c.name,
            c.cycle
        );
    }
    println!("{answers:?}");
    assert_eq!(
        hook.window.allocations,
        Some(0),
        "allocations in 100 running cycles with 4 parameter changes"
    );
}
