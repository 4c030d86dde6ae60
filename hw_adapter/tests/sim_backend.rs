//! The `sim` backend on the knee system's plant side with the real models
//! in process (the FMUs' own model code; the FMUs themselves are covered by
//! fmu_e2e and the loop benchmarks when dist/ has them): volts become
//! actuator forces through N/V, the leg sees the plant's pose and velocity,
//! the plant the leg's wrench, and the loop runs on it with the harness
//! columns.
#![allow(clippy::needless_range_loop)]

mod common;

use std::sync::Arc;

use common::{pd_controller, run_for, scratch, Log, PdDouble, NPV, Q_NEUTRAL};
use cosim::{AnyComponent, Component, ComponentModel};
use fmi_import::InstanceOptions;
use hw_adapter::backend::Backend;
use hw_adapter::config::Config;
use hw_adapter::robot_io::EStopFile;
use hw_adapter::runner::{self, NoHook};
use hw_adapter::sim::Sim;

const PERIOD: f64 = 0.01;

#[global_allocator]
static GLOBAL: alloc_count::CountingAllocator = alloc_count::CountingAllocator;

fn models() -> (Arc<dyn ComponentModel>, Arc<dyn ComponentModel>) {
    (
        knee_system::in_process_model(knee_system::ROBOT_FMU).unwrap(),
        knee_system::in_process_model(knee_system::LEG_FMU).unwrap(),
    )
}

/// The sim backend on the in-process robot and leg, no e-stop.
fn sim(plant_parameters: &toml::Table) -> Sim {
    let (robot, leg) = models();
    Sim::new(
        robot,
        leg,
        plant_parameters,
        &toml::Table::new(),
        NPV,
        PERIOD,
        EStopFile(None),
    )
    .unwrap()
}

fn vr(model: &dyn ComponentModel, name: &str) -> u32 {
    model
        .model_description()
        .variable(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// The plant loop wired by hand, as the backend did before it ran the
/// knee system through the master: tau = u * N/V into the robot, leg and
/// robot each one doStep of the period from the other's outputs at its
/// start, then the robot's pose and velocity to the leg and the leg's
/// wrench to the robot. (The backend then summed the periods into its
/// clock; here the steps run on the master's grid of exact points.)
struct HandWired {
    robot: AnyComponent,
    leg: AnyComponent,
    tau: Vec<u32>,
    pose_vel: (Vec<u32>, Vec<u32>),
    ext: (Vec<u32>, Vec<u32>),
    sensors: Vec<u32>,
    /// Every output of robot, then leg, as the backend logs them.
    outputs: (Vec<u32>, Vec<u32>),
    k: u64,
}

impl HandWired {
    fn new() -> HandWired {
        let (rm, lm) = models();
        let (rm, lm) = (rm.as_ref(), lm.as_ref());
        let opts = InstanceOptions::default();
        let mut robot = rm.instantiate("robot", &opts).unwrap();
        let mut leg = lm.instantiate("leg", &opts).unwrap();
        let names = |m: &dyn ComponentModel, n: &[String]| -> Vec<u32> {
            n.iter().map(|n| vr(m, n)).collect()
        };
        let pv: Vec<String> = ["x", "z", "theta", "psi"]
            .iter()
            .flat_map(|p| [p.to_string(), format!("{p}_dot")])
            .collect();
        let ext: Vec<String> = ["Fx", "Fz", "My", "Mz"]
            .iter()
            .map(|w| format!("{w}_ext"))
            .collect();
        let outputs = |m: &dyn ComponentModel| -> Vec<u32> {
            m.model_description()
                .variables
                .iter()
                .filter(|v| v.causality == fmi_import::Causality::Output && !v.is_array)
                .map(|v| v.value_reference)
                .collect()
        };
        for c in [&mut robot, &mut leg] {
            c.enter_initialization_mode(None, 0.0, None).unwrap();
            c.exit_initialization_mode().unwrap();
        }
        let mut me = HandWired {
            tau: names(rm, &knee_system::drive_inputs()),
            pose_vel: (names(rm, &pv), names(lm, &pv)),
            ext: (names(lm, &ext), names(rm, &ext)),
            sensors: names(rm, &knee_system::sensor_outputs()),
            outputs: (outputs(rm), outputs(lm)),
            robot,
            leg,
            k: 0,
        };
        me.exchange();
        me
    }

    fn exchange(&mut self) {
        let mut pv = [0.0; 8];
        self.robot.get_real(&self.pose_vel.0, &mut pv).unwrap();
        self.leg.set_real(&self.pose_vel.1, &pv).unwrap();
        let mut ext = [0.0; 4];
        self.leg.get_real(&self.ext.0, &mut ext).unwrap();
        self.robot.set_real(&self.ext.1, &ext).unwrap();
    }

    fn write(&mut self, volts: [f64; 4]) {
        let tau: Vec<f64> = (0..4).map(|i| volts[i] * NPV[i]).collect();
        self.robot.set_real(&self.tau, &tau).unwrap();
        // The master's grid: exact points k h, each step to the next point.
        let (t, t1) = (self.k as f64 * PERIOD, (self.k + 1) as f64 * PERIOD);
        self.leg.do_step(t, t1 - t).unwrap();
        self.robot.do_step(t, t1 - t).unwrap();
        self.k += 1;
        self.exchange();
    }

    fn sensors(&mut self) -> Vec<f64> {
        let mut s = vec![0.0; 12];
        self.robot.get_real(&self.sensors, &mut s).unwrap();
        s
    }

    /// The robot's outputs except the sensors, then the leg's.
    fn extras(&mut self) -> Vec<f64> {
        let mut r = vec![0.0; self.outputs.0.len()];
        self.robot.get_real(&self.outputs.0, &mut r).unwrap();
        let mut l = vec![0.0; self.outputs.1.len()];
        self.leg.get_real(&self.outputs.1, &mut l).unwrap();
        let sensors = self.sensors.clone();
        let mut out: Vec<f64> = r
            .into_iter()
            .zip(&self.outputs.0)
            .filter(|(_, vr)| !sensors.contains(vr))
            .map(|(v, _)| v)
            .collect();
        out.extend(l);
        out
    }
}

/// Volts of a slow excursion of every drive and back.
fn volts(k: u64) -> [f64; 4] {
    let s = (k as f64 * PERIOD * 0.8).sin();
    [1.5 * s, -s, 0.5 * s, 2.0 * s]
}

#[test]
fn the_sim_runs_the_plant_loop_of_the_knee_system_bit_for_bit() {
    // 7 s: past the start of the patient's first push (the leg's wrench
    // then depends on time).
    let mut sim = sim(&toml::Table::new());
    let mut hand = HandWired::new();
    let cols = sim.extra_columns();
    let mut extras = Vec::with_capacity(cols.len());
    for k in 0..700 {
        let r = sim.read(k as f64 * PERIOD);
        let s = hand.sensors();
        let got: Vec<f64> = [r.q_c.value, r.x_c.value, r.f_c.value].concat();
        assert!(r.q_c.is_ok() && r.x_c.is_ok() && r.f_c.is_ok());
        for i in 0..12 {
            assert_eq!(got[i].to_bits(), s[i].to_bits(), "cycle {k}, sensor {i}");
        }
        extras.clear();
        sim.extra_values(&mut extras);
        let want = hand.extras();
        assert_eq!(extras.len(), want.len());
        for (i, (a, b)) in extras.iter().zip(&want).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "cycle {k}, {}", cols[i]);
        }
        sim.write(volts(k)).unwrap();
        hand.write(volts(k));
    }
    // The drives moved the robot, and the patient pushed.
    let r = sim.read(7.0);
    assert!(r
        .q_c
        .value
        .iter()
        .zip(Q_NEUTRAL)
        .any(|(q, n)| (q - n).abs() > 1e-3));
    let mz_voluntary = cols.iter().position(|c| c == "leg.Mz_voluntary").unwrap();
    extras.clear();
    sim.extra_values(&mut extras);
    assert!(extras[mz_voluntary].abs() > 0.1, "{}", extras[mz_voluntary]);
}

#[test]
fn volts_become_forces_through_the_amplifier_gain() {
    // Without noise: only the drive differs between the two runs.
    let mut quiet = toml::Table::new();
    quiet.insert("noise_enabled".into(), toml::Value::Boolean(false));
    let (mut idle, mut driven) = (sim(&quiet), sim(&quiet));
    for _ in 0..20 {
        idle.write([0.0; 4]).unwrap();
        driven.write([0.0, 0.0, 0.0, 2.0]).unwrap();
    }
    let (a, b) = (idle.read(0.2).q_c.value, driven.read(0.2).q_c.value);
    // 2 V on drive 4 is 493 N up the central limb: it extends.
    assert!(b[3] - a[3] > 1e-4, "q4 {} vs {}", b[3], a[3]);
    // The extras name the robot's and the leg's outputs, not the sensors again.
    let cols = idle.extra_columns();
    assert!(
        cols.contains(&"robot.detJ".to_string()) && cols.contains(&"leg.Mz_ext".to_string()),
        "{cols:?}"
    );
    assert!(!cols.contains(&"robot.q1_c".to_string()), "{cols:?}");
    // A parameter the plant does not have is refused by name.
    let mut bad = toml::Table::new();
    bad.insert("no_such_parameter".into(), toml::Value::Float(1.0));
    let (robot, leg) = models();
    let e = Sim::new(
        robot,
        leg,
        &bad,
        &toml::Table::new(),
        NPV,
        PERIOD,
        EStopFile(None),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("no_such_parameter"), "{e}");
}

/// A running sim cycle (read the sensors, write the drives, the logged
/// values into a buffer of the right size) allocates nothing.
#[test]
fn a_sim_cycle_does_not_allocate() {
    // The counter sees this thread's allocations.
    let (probe, n) = alloc_count::count(|| std::hint::black_box(vec![1u8; 64]));
    assert!(n >= 1);
    drop(probe);
    let mut sim = sim(&toml::Table::new());
    let mut extras = Vec::with_capacity(sim.extra_columns().len());
    // Warm up, then count 100 cycles on this thread.
    for k in 0..10 {
        sim.read(k as f64 * PERIOD);
        sim.write(volts(k)).unwrap();
    }
    let ((), allocations) = alloc_count::count(|| {
        for k in 10..110 {
            let r = sim.read(k as f64 * PERIOD);
            std::hint::black_box(&r);
            extras.clear();
            sim.extra_values(&mut extras);
            sim.write(volts(k)).unwrap();
        }
    });
    assert_eq!(allocations, 0, "allocations in 100 sim cycles");
}

fn sim_config() -> Config {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/sim.toml")).unwrap();
    let text = text
        .replace("fifo_priority = 80", "fifo_priority = 0")
        .replace("lock_memory = true", "lock_memory = false");
    let p = scratch("sim-inprocess.toml");
    std::fs::write(&p, text).unwrap();
    Config::from_file(&p).unwrap()
}

#[test]
fn the_loop_runs_on_sim() {
    let cfg = sim_config();
    let mut sim = sim(&toml::Table::new());
    let mut ctl = pd_controller(PdDouble::new(Q_NEUTRAL));
    let log = scratch("sim-inprocess.csv");
    let opts = run_for(0.3);
    let s = runner::run(&cfg, &mut sim, &mut ctl, &opts, Some(&log), &mut NoHook).unwrap();
    assert_eq!(s.cycles, 30);
    assert!(s.faults.is_empty(), "{:?}", s.fault_details);
    let l = Log::read(&log);
    for c in [
        "time",
        "controller.u1",
        "robot.q4_c",
        "robot.Mz_c",
        "robot.detJ",
        "leg.Fz_ext",
        "hw.state",
    ] {
        assert!(l.has(c), "missing column {c}");
    }
}
