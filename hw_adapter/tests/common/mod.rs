//! Shared by the integration tests: the stand-in libbiodaq.so built from
//! tests/support/fake_biodaq.c, configs, and a Rust controller double.
#![allow(dead_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, MutexGuard, OnceLock};

use cosim::{AnyComponent, Component, ComponentError};
use fmi_import::{DoStepOutcome, StepEnd};
use hw_adapter::config::Config;
use hw_adapter::controller::Controller;
use hw_adapter::loopback::{
    bodies_at, NatNetScene, NatNetServer, NatNetServerOptions, RdtScene, RdtServer,
};
use hw_adapter::model::{Kind, Model, Role, VarInfo};
use hw_adapter::natnet::wire::Version;
use hw_adapter::robot_io::RobotIo;
use hw_adapter::runner::RunOptions;

/// The fake library keeps global state: tests using it take this lock.
pub fn daq_lock() -> MutexGuard<'static, ()> {
    static L: Mutex<()> = Mutex::new(());
    L.lock().unwrap_or_else(|e| e.into_inner())
}

fn compile(src: &str, out: &Path) {
    let status = Command::new("cc")
        .args(["-shared", "-fPIC", "-O1", "-Wall", "-o"])
        .arg(out)
        .arg(src)
        .status()
        .expect("a C compiler (cc) is needed to build the stand-in libbiodaq.so");
    assert!(status.success(), "compiling {src} failed");
}

/// Builds (once) and returns the stand-in `libbiodaq.so`.
pub fn fake_biodaq() -> PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fake_biodaq");
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("libbiodaq.so");
        compile(
            concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/fake_biodaq.c"),
            &out,
        );
        out
    })
    .clone()
}

/// A shared library that is not DAQNavi (no AdxDaqNaviLibInitialize).
pub fn wrong_library() -> PathBuf {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fake_biodaq");
        std::fs::create_dir_all(&dir).unwrap();
        let src = dir.join("not_biodaq.c");
        std::fs::write(
            &src,
            "int some_other_library_function(void) { return 42; }\n",
        )
        .unwrap();
        let out = dir.join("libnotbiodaq.so");
        compile(src.to_str().unwrap(), &out);
        out
    })
    .clone()
}

/// The test controls of the stand-in library.
pub struct Fake {
    lib: libloading::Library,
}

impl Fake {
    pub fn open() -> Fake {
        // SAFETY: the stand-in library built above; same path as the adapter
        // loads, so dlopen returns the same instance and state.
        let lib = unsafe { libloading::Library::new(fake_biodaq()) }.unwrap();
        let f = Fake { lib };
        f.call0("fake_reset");
        f
    }
    fn call0(&self, name: &str) {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn()>(name.as_bytes())
                .unwrap()()
        }
    }
    pub fn set_count(&self, ch: i32, v: i32) {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(i32, i32)>(b"fake_set_count")
                .unwrap()(ch, v)
        }
    }
    pub fn fail_read(&self, code: u32) {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(u32)>(b"fake_fail_read")
                .unwrap()(code)
        }
    }
    pub fn fail_write(&self, code: u32) {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(u32)>(b"fake_fail_write")
                .unwrap()(code)
        }
    }
    pub fn ao_volts(&self, ch: i32) -> f64 {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(i32) -> f64>(b"fake_ao_volts")
                .unwrap()(ch)
        }
    }
    pub fn value_range(&self, ch: i32) -> i32 {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(i32) -> i32>(b"fake_value_range")
                .unwrap()(ch)
        }
    }
    pub fn counting_type(&self, ch: i32) -> i32 {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(i32) -> i32>(b"fake_counting_type")
                .unwrap()(ch)
        }
    }
    pub fn ao_writes(&self) -> i64 {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn() -> i64>(b"fake_ao_writes")
                .unwrap()()
        }
    }
    pub fn value_resets(&self) -> i32 {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn() -> i32>(b"fake_value_resets")
                .unwrap()()
        }
    }
    pub fn open_objects(&self) -> i32 {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn() -> i32>(b"fake_open_objects")
                .unwrap()()
        }
    }
    pub fn set_di(&self, level: u8) {
        // SAFETY: the stand-in vendor library built for the tests; the symbol has exactly this C signature in its source.
        unsafe {
            self.lib
                .get::<unsafe extern "C" fn(u8)>(b"fake_set_di")
                .unwrap()(level)
        }
    }
}

/// The spec's q_ind at the neutral pose [0, 0.75, 0, 0].
pub const Q_NEUTRAL: [f64; 4] = [0.756637, 0.801115, 0.795299, 0.75];
pub const NPV: [f64; 4] = [28.4628, 28.4628, 28.4628, 246.6779];

/// The loop period of the tests' robot configs (s).
pub const PERIOD_S: f64 = 0.01;

/// The sensor ages a loopback robot's config allows.
///
/// These tests run with SCHED_OTHER on a shared two-core machine that may be
/// loaded (CI, parallel builds): a stall of the test process of tens of
/// milliseconds is then a real overrun, and the adapter rightly reports it
/// (a stream from a starved loopback server thread goes stale, a hosted
/// controller misses its step deadline, the loop's heartbeat goes silent).
/// Every loopback config therefore has the watchdog's longest timeout
/// (`LOADED_WATCHDOG_S`; no test here is about that timeout, `failsafe.rs`
/// covers the watchdog) and `hosted_config` the longest step deadline
/// (`LOADED_STEP_DEADLINE_S`). Whatever fault still occurs is reported and
/// fails the test: nothing is hidden.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timing {
    /// 50 ms sensor ages: for the tests of the sensor watchdogs themselves,
    /// which must see a stall (or tolerate a gap) of a few cycles.
    Strict,
    /// Sensor ages of `LOADED_SENSOR_MAX_AGE_S`, for the tests of what
    /// happens with sound sensors (an injected fault, parameter changes,
    /// allocations, an FMU's outputs): the default.
    Loaded,
}

/// `natnet.max_age_s` / `netft.max_age_s` of `Timing::Loaded` (s).
pub const LOADED_SENSOR_MAX_AGE_S: f64 = 0.5;
/// `watchdog.timeout_s` of every loopback config: the longest allowed (s).
pub const LOADED_WATCHDOG_S: f64 = 0.1;
/// `controller.step_deadline_s` of `hosted_config`: ten loop periods, the
/// longest allowed (s).
pub const LOADED_STEP_DEADLINE_S: f64 = 0.1;

/// What the tests' robot configs (loopback sensors, stand-in cards) vary.
pub struct RobotConfigText<'a> {
    pub natnet_port: u16,
    pub netft_port: u16,
    /// `loop.fifo_priority`.
    pub fifo_priority: i32,
    /// The `[controller]` section's keys (and sub-tables).
    pub controller: &'a str,
    /// `natnet.max_age_s` and `netft.max_age_s`.
    pub sensor_max_age_s: f64,
    pub max_sequence_gap: u32,
    /// Appended (more sections).
    pub extra: &'a str,
}

impl RobotConfigText<'_> {
    /// The config's text.
    pub fn text(&self) -> String {
        format!(
            r#"
[loop]
period_s = {PERIOD_S}
fifo_priority = {fifo}
lock_memory = false
[controller]
{controller}
[io]
backend = "robot"
[daqnavi]
library = "{lib}"
counter_device = "PCI-1784,BID#0"
ao_device = "PCI-1720,BID#0"
counter_channels = [0, 1, 2, 3]
ao_channels = [0, 1, 2, 3]
metres_per_count = [2e-5, 2e-5, 2e-5, 2.325e-6]
home_m = [{q0}, {q1}, {q2}, {q3}]
[natnet]
server = "127.0.0.1"
command_port = {natnet_port}
version = "4.1"
fixed_body_id = 1
mobile_body_id = 2
max_age_s = {age}
[netft]
address = "127.0.0.1"
port = {netft_port}
counts_per_force = 1000000.0
counts_per_torque = 1000000.0
max_age_s = {age}
max_sequence_gap = {gap}
[drives]
newton_per_volt = [28.4628, 28.4628, 28.4628, 246.6779]
[safety]
voltage_limit = 9.51
voltage_rate_limit = 500.0
wrench_limit = [300.0, 500.0, 60.0, 60.0]
q_min = [0.6537, 0.6474, 0.6502, 0.549]
q_max = [0.9337, 0.9274, 0.9302, 0.829]
encoder_max_step = [0.005, 0.005, 0.005, 0.005]
hold_kp = [27394.2, 27394.2, 27394.2, 255168.2]
hold_kd = [109.75, 109.75, 109.75, 17927.45]
{extra}
"#,
            fifo = self.fifo_priority,
            controller = self.controller,
            lib = fake_biodaq().display(),
            q0 = Q_NEUTRAL[0],
            q1 = Q_NEUTRAL[1],
            q2 = Q_NEUTRAL[2],
            q3 = Q_NEUTRAL[3],
            natnet_port = self.natnet_port,
            netft_port = self.netft_port,
            age = self.sensor_max_age_s,
            gap = self.max_sequence_gap,
            extra = self.extra,
        )
    }
}

/// A robot config for the loopback sensors and the stand-in cards, with
/// the controller given to the loop by the test (`hosted_config` points
/// it at the real FMU).
pub fn robot_config(natnet_port: u16, netft_port: u16, extra: &str) -> Config {
    robot_config_timed(natnet_port, netft_port, Timing::Strict, extra)
}

/// `robot_config` with the sensor and watchdog limits of `timing`.
pub fn robot_config_timed(
    natnet_port: u16,
    netft_port: u16,
    timing: Timing,
    extra: &str,
) -> Config {
    let extra = format!("[watchdog]\ntimeout_s = {LOADED_WATCHDOG_S}\n{extra}");
    let text = RobotConfigText {
        natnet_port,
        netft_port,
        fifo_priority: 0,
        controller: "fmu = \"unused-by-these-tests.fmu\"",
        sensor_max_age_s: match timing {
            Timing::Strict => 0.05,
            Timing::Loaded => LOADED_SENSOR_MAX_AGE_S,
        },
        max_sequence_gap: 10,
        extra: &extra,
    }
    .text();
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join(format!("robot-{natnet_port}-{netft_port}.toml"));
    std::fs::write(&path, text).unwrap();
    Config::from_file(&path).unwrap()
}

/// A controller double with the FMU interface's variable names: a PD law
/// on the encoders toward `target` (reported as its joint command q1_d..q4_d;
/// no FMU needed), plus `steps` counting
/// doStep calls. Used to exercise the loop without the real controller.
pub struct PdDouble {
    vars: Vec<VarInfo>,
    values: Vec<f64>,
    pub target: [f64; 4],
    /// (step, target): from that doStep on the double commands the new
    /// target (stands in for an admittance reference drifting and returning).
    pub retarget: Vec<(u64, [f64; 4])>,
    pub fail_at_step: Option<u64>,
    steps: u64,
    time: f64,
}

impl PdDouble {
    pub fn new(target: [f64; 4]) -> PdDouble {
        let mut vars = Vec::new();
        let mut push = |n: &str, role: Role| {
            let vr = vars.len() as u32;
            vars.push(VarInfo {
                name: n.into(),
                vr,
                kind: Kind::Real,
                role,
            });
        };
        for n in *hw_adapter::controller::INPUTS {
            push(n, Role::Input);
        }
        for n in *hw_adapter::controller::VOLTS {
            push(n, Role::Output);
        }
        for n in *hw_adapter::controller::JOINT_COMMAND {
            push(n, Role::Output);
        }
        push("t_s", Role::Parameter);
        let n = vars.len();
        PdDouble {
            vars,
            values: vec![0.0; n],
            target,
            retarget: Vec::new(),
            fail_at_step: None,
            steps: 0,
            time: 0.0,
        }
    }
}

impl PdDouble {
    fn failed(&self, t: f64, reason: String) -> ComponentError {
        ComponentError::Failed {
            instance: "pd-double".into(),
            message: format!("doStep at t = {t} s: {reason}"),
        }
    }
}

impl Component for PdDouble {
    fn name(&self) -> &str {
        "pd-double"
    }
    fn enter_initialization_mode(
        &mut self,
        _tolerance: Option<f64>,
        _start_time: f64,
        _stop_time: Option<f64>,
    ) -> Result<(), ComponentError> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), ComponentError> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<DoStepOutcome, ComponentError> {
        if (t - self.time).abs() > 1e-9 {
            return Err(self.failed(t, format!("expected t = {}", self.time)));
        }
        if self.fail_at_step == Some(self.steps) {
            return Err(self.failed(t, "injected failure".into()));
        }
        for &(at, target) in &self.retarget {
            if at == self.steps {
                self.target = target;
            }
        }
        for (i, npv) in NPV.iter().enumerate() {
            self.values[24 + i] = self.target[i];
            let q = self.values[16 + i];
            let f = 27394.2 * (self.target[i] - q);
            self.values[20 + i] = (f / npv).clamp(-9.5, 9.5);
        }
        self.steps += 1;
        self.time = t + h;
        Ok(DoStepOutcome {
            end: StepEnd::Completed,
            last_successful_time: self.time,
            event_handling_needed: false,
        })
    }
    fn terminate(&mut self) -> Result<(), ComponentError> {
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ComponentError> {
        for (o, &v) in out.iter_mut().zip(vrs) {
            *o = self.values[v as usize];
        }
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ComponentError> {
        for (&v, &x) in vrs.iter().zip(values) {
            self.values[v as usize] = x;
        }
        Ok(())
    }
    fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<(), ComponentError> {
        Ok(())
    }
    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<(), ComponentError> {
        Err(self.failed(self.time, "has no Integer variables".into()))
    }
    fn get_boolean(&mut self, _: &[u32], _: &mut [bool]) -> Result<(), ComponentError> {
        Ok(())
    }
    fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<(), ComponentError> {
        Err(self.failed(self.time, "has no Boolean variables".into()))
    }
}

/// A packaged FMU (FMI 2.0) from dist/; the test command builds dist/ with
/// `cargo xtask dist` first, and a missing FMU fails the test.
pub fn dist(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../dist/fmi2")
        .join(name);
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask dist` before these tests",
        p.display()
    );
    p
}

/// A loopback robot's config (`robot_config`) pointed at the real
/// controller FMU from dist/, with `extra` appended, in a file of its own
/// (the controller host process reads the file).
pub fn hosted_config(cfg: &Config, extra: &str) -> Config {
    let text = std::fs::read_to_string(&cfg.source).unwrap().replace(
        "fmu = \"unused-by-these-tests.fmu\"",
        // A stall of the test machine must not read as a hung controller
        // (see `Timing::Loaded`).
        &format!(
            "fmu = \"{}\"\nstep_deadline_s = {LOADED_STEP_DEADLINE_S}",
            dist("AdmittanceController.fmu").display()
        ),
    );
    let path = scratch(&format!("hosted-{}.toml", free_udp_port()));
    std::fs::write(&path, format!("{text}\n{extra}\n")).unwrap();
    Config::from_file(&path).unwrap()
}

/// A free UDP port on 127.0.0.1.
pub fn free_udp_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A file named `name` in the test target's scratch directory.
pub fn scratch(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// A bounded run as the tests drive it: no signal handlers, no real-time
/// setup; a controller out of process is hosted by the built binary.
pub fn run_for(duration_s: f64) -> RunOptions {
    RunOptions {
        duration: Some(duration_s),
        handle_signals: false,
        realtime: false,
        host_executable: Some(env!("CARGO_BIN_EXE_hw_adapter").into()),
    }
}

/// The loop's controller around a controller double, at the config's 10 ms period.
pub fn pd_controller(pd: PdDouble) -> Controller {
    let vars = pd.vars.clone();
    let model = Model::from_component("pd-double", AnyComponent::InProcess(Box::new(pd)), vars);
    Controller::new(model, &toml::Table::new()).unwrap()
}

/// The loopback sensors and the stand-in cards behind one robot backend.
pub struct Rig {
    pub natnet: NatNetServer,
    pub rdt: RdtServer,
    pub fake: Fake,
}

/// What the tests vary in the loopback robot.
pub struct RigOptions {
    /// The NatNet version the server streams (the config pins 4.1).
    pub natnet_version: Version,
    pub rdt: RdtScene,
    /// Appended to the robot config.
    pub extra_config: String,
    /// The sensor and watchdog limits.
    pub timing: Timing,
    /// The NatNet server sends no frame until the test lets it
    /// (`rig.natnet.set(|sc| sc.silent = false)`).
    pub natnet_silent: bool,
}

impl Default for RigOptions {
    fn default() -> RigOptions {
        RigOptions {
            natnet_version: Version::new(4, 1),
            rdt: RdtScene::default(),
            extra_config: String::new(),
            timing: Timing::Loaded,
            natnet_silent: false,
        }
    }
}

/// Starts the loopback robot at the neutral pose [0, 0.75, 0, 0] (bodies 1
/// and 2) and opens the robot backend on it.
/// The caller holds `daq_lock()`: the stand-in cards are reset here.
pub fn loopback_robot(o: RigOptions) -> (Rig, Config, RobotIo) {
    let fake = Fake::open();
    let natnet = NatNetServer::start(
        NatNetServerOptions {
            version: o.natnet_version,
            command_port: 0,
            rate_hz: 120.0,
            multicast: None,
        },
        NatNetScene {
            bodies: bodies_at([0.0, 0.75, 0.0, 0.0], 1, 2),
            silent: o.natnet_silent,
            drop_every: 0,
            malformed: 0,
        },
    )
    .unwrap();
    let rdt = RdtServer::start(0, 1000.0, o.rdt).unwrap();
    let cfg = robot_config_timed(
        natnet.command_addr.port(),
        rdt.addr.port(),
        o.timing,
        &o.extra_config,
    );
    // The loop itself waits for the first frame and record before its
    // first cycle (`io.sensor_ready_timeout_s`).
    let backend = RobotIo::open(&cfg).unwrap();
    (Rig { natnet, rdt, fake }, cfg, backend)
}

/// A CSV log the loop wrote: columns by name, every cell a number.
pub struct Log {
    cols: HashMap<String, usize>,
    pub rows: Vec<Vec<f64>>,
}

impl Log {
    pub fn read(p: &Path) -> Log {
        let text = std::fs::read_to_string(p).unwrap();
        let mut lines = text.lines();
        let cols = lines
            .next()
            .unwrap()
            .split(',')
            .enumerate()
            .map(|(i, c)| (c.to_string(), i))
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
            .collect();
        Log { cols, rows }
    }
    pub fn has(&self, name: &str) -> bool {
        self.cols.contains_key(name)
    }
    fn index(&self, name: &str) -> usize {
        *self
            .cols
            .get(name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
    pub fn col(&self, name: &str) -> Vec<f64> {
        let i = self.index(name);
        self.rows.iter().map(|r| r[i]).collect()
    }
    /// The column's value in the last row.
    pub fn last(&self, name: &str) -> f64 {
        self.rows.last().unwrap()[self.index(name)]
    }
}
