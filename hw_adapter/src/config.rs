//! The TOML configuration: one file chooses the backend and carries every
//! hardware fact the adapter needs (scales, devices, addresses, limits).
//! Unknown keys are errors, so a misspelt limit never silently falls back.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// Errors reading or checking a configuration file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read config {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("config {path}: {source}")]
    Parse {
        path: PathBuf,
        source: toml::de::Error,
    },
    #[error("config {path}: `{field}` = {value}: {allowed}")]
    Invalid {
        path: PathBuf,
        field: String,
        value: String,
        /// The allowed range or the consistency rule broken.
        allowed: String,
    },
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    #[serde(default)]
    pub r#loop: LoopConfig,
    pub controller: ControllerConfig,
    #[serde(default)]
    pub reference: ReferenceConfig,
    pub io: IoConfig,
    pub drives: DriveConfig,
    pub safety: SafetyConfig,
    pub sim: Option<SimConfig>,
    pub daqnavi: Option<DaqNaviConfig>,
    pub natnet: Option<NatNetConfig>,
    pub netft: Option<NetFtConfig>,
    #[serde(default)]
    pub estop: EStopConfig,
    #[serde(default)]
    pub watchdog: WatchdogConfig,
    #[serde(default)]
    pub log: LogConfig,
    #[serde(default)]
    pub control: ControlConfig,
    /// Directory the relative paths in this file are resolved against.
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The file this configuration was read from (the controller host
    /// process reads the same file).
    #[serde(skip)]
    pub source: PathBuf,
}

/// Where the controller FMU runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Isolation {
    /// In a child process (`hw_adapter host-controller`) exchanging one
    /// message per cycle with the loop over shared memory: a crash, hang or
    /// exit of the FMU cannot stop the safe state. The default.
    Process,
    /// In the loop's own thread. UNSAFE: an FMU that crashes takes the
    /// adapter with it and one that hangs stops the loop with the drives
    /// energised (the watchdog process still zeroes them). For benchmarks.
    InProcess,
}

/// The last line of defence: a process forked before the drives are
/// energised that writes zero volts when the loop's heartbeat stops.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WatchdogConfig {
    /// Heartbeat silence (s) after which the drives are zeroed.
    #[serde(default = "default_watchdog_timeout")]
    pub timeout_s: f64,
}

impl Default for WatchdogConfig {
    fn default() -> Self {
        WatchdogConfig {
            timeout_s: default_watchdog_timeout(),
        }
    }
}

fn default_watchdog_timeout() -> f64 {
    0.05
}

/// Live parameter changes through the control socket.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// Take changes of the controller's tunable parameters while the loop
    /// runs (false: no control socket).
    #[serde(default = "yes")]
    pub enabled: bool,
    /// The control socket's path. Default: beside the session log
    /// (`--log run.csv` listens on `run.sock`); without either, none.
    #[serde(default)]
    pub socket: Option<PathBuf>,
    /// A TOML file of `NAME = value` tunables, watched while the loop
    /// runs: its entries that differ from the controller's values are
    /// asked for at the start, and every entry that changes later.
    #[serde(default)]
    pub parameter_file: Option<PathBuf>,
    /// Changes applied in one cycle at most, between two doSteps (the rest
    /// wait for the next cycle).
    #[serde(default = "default_max_per_cycle")]
    pub max_per_cycle: usize,
}

impl Default for ControlConfig {
    fn default() -> Self {
        ControlConfig {
            enabled: true,
            socket: None,
            parameter_file: None,
            max_per_cycle: default_max_per_cycle(),
        }
    }
}

fn yes() -> bool {
    true
}

fn default_max_per_cycle() -> usize {
    4
}

/// What a failing log does to the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LogErrorPolicy {
    /// End the run in that cycle with zero volts (stop reason `log_write`).
    Stop,
    /// Record the `log_write` fault and go on without a log.
    Continue,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LogConfig {
    /// The writer thread hands its buffer to the OS at least this often (s).
    #[serde(default = "default_flush")]
    pub flush_interval_s: f64,
    #[serde(default = "default_log_policy")]
    pub on_error: LogErrorPolicy,
}

impl Default for LogConfig {
    fn default() -> Self {
        LogConfig {
            flush_interval_s: default_flush(),
            on_error: default_log_policy(),
        }
    }
}

fn default_flush() -> f64 {
    0.5
}

fn default_log_policy() -> LogErrorPolicy {
    LogErrorPolicy::Stop
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoopConfig {
    /// Control period (s); the controller FMU's `t_s` must equal it.
    pub period_s: f64,
    /// Ask for SCHED_FIFO at this priority (1..99); 0 keeps SCHED_OTHER.
    pub fifo_priority: i32,
    /// Lock all memory (mlockall) before the loop starts.
    pub lock_memory: bool,
    /// Pin the loop thread to this CPU.
    pub cpu: Option<usize>,
}

impl Default for LoopConfig {
    fn default() -> Self {
        LoopConfig {
            period_s: 0.01,
            fifo_priority: 80,
            lock_memory: true,
            cpu: None,
        }
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// The controller `.fmu` (FMI 2 or 3 Co-Simulation).
    pub fmu: PathBuf,
    /// Parameter overrides by variable name (Real, Integer or Boolean).
    #[serde(default)]
    pub parameters: toml::Table,
    /// Where the FMU runs (default: a child process).
    #[serde(default = "default_isolation")]
    pub isolation: Isolation,
    /// How long after the cycle's wake-up the loop waits for the hosted
    /// controller's outputs (s); later is `controller_hung`. Default: one
    /// loop period; longer lets a cycle overrun (the deadlines it passes
    /// are skipped) rather than fault on a host that is late once.
    #[serde(default)]
    pub step_deadline_s: Option<f64>,
}

fn default_isolation() -> Isolation {
    Isolation::Process
}

impl ControllerConfig {
    /// The step deadline in effect (s).
    pub fn deadline(&self, period: f64) -> f64 {
        self.step_deadline_s.unwrap_or(period)
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceConfig {
    /// X_r = [x, z, theta, psi] (m, rad).
    pub pose: [f64; 4],
    /// F_r = [Fx, Fz, My, Mz] (N, N m).
    pub wrench: [f64; 4],
}

impl Default for ReferenceConfig {
    fn default() -> Self {
        ReferenceConfig {
            pose: [0.0, 0.75, 0.0, 0.0],
            wrench: [0.0; 4],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// Plant and leg FMUs in real time (the default).
    Sim,
    /// The real robot: DAQNavi cards, NatNet motion capture, Net F/T.
    Robot,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IoConfig {
    #[serde(default = "default_backend")]
    pub backend: Backend,
    /// How long the start waits for a valid sample of every sensor
    /// (encoders, motion capture, F/T) before the first cycle (s); nothing
    /// is written to the drives but zero until then, and a sensor still
    /// without one at the end is `sensors_not_ready`, the run does not start.
    #[serde(default = "default_sensor_ready_timeout")]
    pub sensor_ready_timeout_s: f64,
}

fn default_backend() -> Backend {
    Backend::Sim
}
fn default_sensor_ready_timeout() -> f64 {
    1.0
}

/// The servo amplifiers: force per volt of each actuator.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriveConfig {
    pub newton_per_volt: [f64; 4],
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyConfig {
    /// |u_i| above this (V) is a fault (the controller saturates below it).
    pub voltage_limit: f64,
    /// |du_i/dt| above this (V/s) is a fault.
    pub voltage_rate_limit: f64,
    /// |[Fx, Fz, My, Mz]| limits of the measured wrench.
    pub wrench_limit: [f64; 4],
    /// Actuator length range (m).
    pub q_min: [f64; 4],
    pub q_max: [f64; 4],
    /// Largest plausible encoder change in one cycle (m).
    pub encoder_max_step: [f64; 4],
    /// Position-hold gains of the safe state (N/m, N s/m).
    pub hold_kp: [f64; 4],
    pub hold_kd: [f64; 4],
    /// Gravity compensation of the hold (N). When absent it is computed by
    /// the `robot` model at the hold pose (FK of the held encoder lengths);
    /// give it only to override the model.
    #[serde(default)]
    pub hold_gravity: Option<[f64; 4]>,
    /// Robot geometry and mass model for that computation: "paper",
    /// "earlier", or a TOML file read by `robot::Robot::from_toml_file`.
    #[serde(default = "paper")]
    pub geometry: String,
    /// A fault reset is granted only when the controller's joint command
    /// q_d is within this distance (m) of the measured actuator lengths on
    /// every actuator, so that control resumes without a jump.
    #[serde(default = "default_reset_tolerance")]
    pub reset_tolerance_m: f64,
}

fn default_reset_tolerance() -> f64 {
    0.002
}

fn paper() -> String {
    "paper".into()
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    pub plant_fmu: PathBuf,
    pub leg_fmu: PathBuf,
    /// An SSP 1.0 parameter set (`.ssv`, e.g. `harness identify`'s
    /// identified.ssv) for the plant, applied before `plant_parameters`
    /// (which override it).
    #[serde(default)]
    pub plant_parameter_set: Option<PathBuf>,
    #[serde(default)]
    pub plant_parameters: toml::Table,
    #[serde(default)]
    pub leg_parameters: toml::Table,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DaqNaviConfig {
    /// Path or name of `libbiodaq.so`.
    pub library: PathBuf,
    /// Counter card description string, e.g. "PCI-1784,BID#0".
    pub counter_device: String,
    /// Analog output card description string, e.g. "PCI-1720,BID#0".
    pub ao_device: String,
    pub counter_channels: [i32; 4],
    pub ao_channels: [i32; 4],
    /// Encoder scale (m per count, sign gives the direction).
    pub metres_per_count: [f64; 4],
    /// Actuator length (m) at the homing position, where the counters are reset.
    pub home_m: [f64; 4],
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NatNetConfig {
    /// Motive's address (the command port is there).
    pub server: String,
    #[serde(default = "nn_cmd_port")]
    pub command_port: u16,
    #[serde(default = "nn_data_port")]
    pub data_port: u16,
    /// Local interface address to bind and to join the group on.
    #[serde(default = "loopback")]
    pub local_address: String,
    /// Receive the multicast stream instead of asking for unicast.
    #[serde(default)]
    pub multicast: bool,
    #[serde(default = "nn_group")]
    pub multicast_group: String,
    /// "auto" (ask the server) or "3.1", "4.1", ...
    #[serde(default = "auto")]
    pub version: String,
    pub fixed_body_id: i32,
    pub mobile_body_id: i32,
    /// O_f in the fixed body's frame and O_m in the mobile body's frame (m).
    #[serde(default)]
    pub fixed_origin_in_body: [f64; 3],
    #[serde(default)]
    pub mobile_origin_in_body: [f64; 3],
    /// Watchdog: the newest valid frame may be at most this old (s).
    pub max_age_s: f64,
}

fn nn_cmd_port() -> u16 {
    crate::natnet::wire::DEFAULT_COMMAND_PORT
}
fn nn_data_port() -> u16 {
    crate::natnet::wire::DEFAULT_DATA_PORT
}
fn nn_group() -> String {
    crate::natnet::wire::DEFAULT_MULTICAST_GROUP.to_string()
}
fn loopback() -> String {
    "127.0.0.1".into()
}
fn auto() -> String {
    "auto".into()
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NetFtConfig {
    pub address: String,
    #[serde(default = "rdt_port")]
    pub port: u16,
    /// From the sensor's calibration (netftapi2.xml: cfgcpf, cfgcpt), with
    /// force in N and torque in N m.
    pub counts_per_force: f64,
    pub counts_per_torque: f64,
    /// Send the software bias command after the stream starts.
    #[serde(default)]
    pub bias_on_start: bool,
    /// Sensor axes to platform axes (row-major rotation) and the sensor
    /// origin in the platform frame (m), for moments about O_m.
    #[serde(default = "identity")]
    pub rotation: [[f64; 3]; 3],
    #[serde(default)]
    pub origin_in_platform: [f64; 3],
    /// +1 when the sensor reads the wrench the platform applies to the limb
    /// (the controller's F_c convention), -1 for the opposite mounting.
    #[serde(default = "one")]
    pub sign: f64,
    pub max_age_s: f64,
    /// Records that may be lost between two received ones.
    #[serde(default = "max_gap")]
    pub max_sequence_gap: u32,
}

fn rdt_port() -> u16 {
    crate::netft::wire::RDT_PORT
}
fn identity() -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}
fn one() -> f64 {
    1.0
}
fn max_gap() -> u32 {
    10
}

/// Where the e-stop is read.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EStopConfig {
    /// An e-stop that is a file: the stop is active while the file exists
    /// (for the sim and for bench tests).
    pub file: Option<PathBuf>,
    /// A DAQNavi digital input: device description, port, bit, active level.
    pub di_device: Option<String>,
    #[serde(default)]
    pub di_port: i32,
    #[serde(default)]
    pub di_bit: i32,
    #[serde(default)]
    pub di_active_high: bool,
}

impl Config {
    pub fn from_file(path: &Path) -> Result<Config, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.into(),
            source,
        })?;
        let mut cfg: Config = toml::from_str(&text).map_err(|source| ConfigError::Parse {
            path: path.into(),
            source,
        })?;
        cfg.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        cfg.source = path.to_path_buf();
        cfg.validate(path)?;
        Ok(cfg)
    }

    /// Resolves a path of this file against the file's directory, falling
    /// back to the working directory when it exists there (so configs that
    /// name `dist/...` work from the repository root).
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() || p.exists() {
            return p.to_path_buf();
        }
        let joined = self.base_dir.join(p);
        if joined.exists() {
            return joined;
        }
        // Walk up from the config's directory: a shipped config at
        // hw_adapter/config/ naming dist/... finds the repository's dist/.
        let mut dir = self.base_dir.clone();
        while let Some(parent) = dir.parent().map(Path::to_path_buf) {
            let c = parent.join(p);
            if c.exists() {
                return c;
            }
            if parent.as_os_str().is_empty() {
                break;
            }
            dir = parent;
        }
        p.to_path_buf()
    }

    fn validate(&self, path: &Path) -> Result<(), ConfigError> {
        crate::validate::check(self).map_err(|e| e.at(path))
    }
}
