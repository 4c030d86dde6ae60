//! From a configuration to a finished run: open the backend and the
//! controller FMU, run the loop, and say which fault stopped a run that
//! could not start.

// The errors of opening a session are returned once, at start-up: their size
// does not matter, and boxing would only hide the source chain.
#![allow(clippy::result_large_err)]

use std::path::{Path, PathBuf};

use crate::backend::Backend;
use crate::config::{Backend as BackendKind, Config, Isolation, SimConfig};
use crate::controller::Controller;
use crate::fmu::FmuModel;
use crate::isolation::{ControllerLink, Hosted, HostedError};
use crate::live::ServerOptions;
use crate::model::ModelError;
use crate::robot_io::{EStopFile, RobotIo, RobotIoError};
use crate::runner::{self, NoHook, RunError, RunOptions, Summary};
use crate::safety::Fault;
use crate::sim::Sim;

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("controller FMU {path}: {source}")]
    Controller { path: String, source: ModelError },
    #[error("sim: {0}")]
    Sim(ModelError),
    #[error(transparent)]
    Robot(#[from] RobotIoError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Hosted(#[from] HostedError),
    #[error("controller FMU {path} does not fit config {config}: {detail}")]
    Inconsistent {
        path: String,
        config: String,
        detail: String,
    },
    #[error("controller.isolation = \"process\" needs the hw_adapter executable to host the FMU")]
    NoHostExecutable,
}

impl SessionError {
    /// The fault a failed start stands for (listed in the summary).
    pub fn fault(&self) -> Fault {
        match self {
            SessionError::Controller { source, .. } => Fault::Controller {
                detail: source.to_string(),
            },
            SessionError::Sim(e) => Fault::Simulation {
                detail: e.to_string(),
            },
            SessionError::Robot(e) => e.fault(),
            SessionError::Run(RunError::Log(e)) => Fault::LogWrite {
                detail: e.to_string(),
            },
            SessionError::Run(RunError::Control(e)) => Fault::ControlSocket {
                detail: e.to_string(),
            },
            SessionError::Run(e @ RunError::SensorsNotReady { .. }) => Fault::SensorsNotReady {
                detail: e.to_string(),
            },
            SessionError::Run(RunError::StoppedBeforeStart(signal)) => Fault::Signal { signal },
            e @ (SessionError::Run(_)
            | SessionError::Hosted(_)
            | SessionError::Inconsistent { .. }
            | SessionError::NoHostExecutable) => Fault::Controller {
                detail: e.to_string(),
            },
        }
    }
}

/// The sim plant's parameters: the values of `sim.plant_parameter_set`
/// (an SSP `.ssv`), then `sim.plant_parameters` over them.
pub fn plant_parameters(cfg: &Config, s: &SimConfig) -> Result<toml::Table, SessionError> {
    let mut t = toml::Table::new();
    if let Some(p) = &s.plant_parameter_set {
        let path = cfg.resolve(p);
        let set = cosim::ssp::read_parameter_set(&path, "").map_err(|e| {
            SessionError::Sim(ModelError::BadValue {
                model: "robot".into(),
                name: "sim.plant_parameter_set".into(),
                reason: e.to_string(),
            })
        })?;
        for prm in set {
            let v = match prm.value {
                cosim::ssp::ParameterValue::Real(v) => toml::Value::Float(v),
                cosim::ssp::ParameterValue::Integer(v) => toml::Value::Integer(v),
                cosim::ssp::ParameterValue::Boolean(v) => toml::Value::Boolean(v),
                cosim::ssp::ParameterValue::String(v) => toml::Value::String(v),
            };
            t.insert(prm.name, v);
        }
    }
    for (k, v) in &s.plant_parameters {
        t.insert(k.clone(), v.clone());
    }
    Ok(t)
}

pub fn open_backend(cfg: &Config) -> Result<Box<dyn Backend>, SessionError> {
    let estop = EStopFile(cfg.estop.file.as_ref().map(|p| cfg.resolve(p)));
    match cfg.io.backend {
        BackendKind::Sim => {
            let Some(s) = cfg.sim.as_ref() else {
                return Err(SessionError::Sim(ModelError::NoVariable {
                    model: "sim".into(),
                    name: "[sim] section".into(),
                }));
            };
            let plant_parameters = plant_parameters(cfg, s)?;
            let sim = Sim::open(
                &cfg.resolve(&s.plant_fmu),
                &cfg.resolve(&s.leg_fmu),
                &plant_parameters,
                &s.leg_parameters,
                cfg.drives.newton_per_volt,
                cfg.r#loop.period_s,
                estop,
            )
            .map_err(SessionError::Sim)?;
            Ok(Box::new(sim))
        }
        BackendKind::Robot => Ok(Box::new(RobotIo::open(cfg)?)),
    }
}

/// Opens the controller FMU in this process (what the host process runs,
/// and the `in_process` mode).
pub fn open_controller_in_process(cfg: &Config) -> Result<Controller, SessionError> {
    let path = cfg.resolve(&cfg.controller.fmu);
    let shown = path.display().to_string();
    let model = FmuModel::open(&path, "controller").map_err(|source| SessionError::Controller {
        path: shown.clone(),
        source,
    })?;
    Controller::new(model, &cfg.controller.parameters).map_err(|source| SessionError::Controller {
        path: shown,
        source,
    })
}

/// Opens the controller where `controller.isolation` says, and checks it
/// against the configuration (`check_controller`). `host` is the
/// `hw_adapter` executable that hosts an out-of-process FMU.
pub fn open_controller(
    cfg: &Config,
    host: Option<&Path>,
) -> Result<Box<dyn ControllerLink>, SessionError> {
    let link: Box<dyn ControllerLink> = match cfg.controller.isolation {
        Isolation::InProcess => {
            eprintln!(
                "hw_adapter: warning: controller.isolation = \"in_process\" is unsafe: a crash of \
                 the FMU ends the adapter, a hang stops the loop (only the watchdog process then \
                 zeroes the drives)"
            );
            Box::new(open_controller_in_process(cfg)?)
        }
        Isolation::Process => {
            let exe = host.ok_or(SessionError::NoHostExecutable)?;
            Box::new(Hosted::spawn(cfg, exe)?)
        }
    };
    check_controller(cfg, &link.log_columns(), link.log_values()).map_err(|detail| {
        SessionError::Inconsistent {
            path: cfg.resolve(&cfg.controller.fmu).display().to_string(),
            config: cfg.source.display().to_string(),
            detail,
        }
    })?;
    Ok(link)
}

/// What the controller FMU must agree on with the configuration, from its
/// parameters as initialised: its sample time `t_s` is the loop period (no
/// silent override: the run does not start otherwise), its PD gains
/// `Kp1..4` / `Kd1..4` have the sign of the hold's, its `forcePerVolt1..4`
/// are the drives' `newton_per_volt`, and its saturation `u_max` lies
/// within `safety.voltage_limit`. A parameter the FMU lacks is not checked.
pub fn check_controller(cfg: &Config, columns: &[String], values: &[f64]) -> Result<(), String> {
    let get = |name: &str| {
        let col = format!("controller.{name}");
        columns.iter().position(|c| *c == col).map(|i| values[i])
    };
    let period = cfg.r#loop.period_s;
    if let Some(t_s) = get("t_s") {
        if (t_s - period).abs() > 1e-9 * period {
            return Err(format!(
                "its t_s = {t_s} s differs from loop.period_s = {period} s; set \
                 controller.parameters.t_s = {period} or loop.period_s = {t_s} (the controller \
                 must step once per loop cycle)"
            ));
        }
    }
    let s = &cfg.safety;
    for i in 0..4 {
        for (gain, hold, key) in [
            ("Kp", s.hold_kp[i], "hold_kp"),
            ("Kd", s.hold_kd[i], "hold_kd"),
        ] {
            if let Some(k) = get(&format!("{gain}{}", i + 1)) {
                if !k.is_finite() || k.signum() != hold.signum() {
                    return Err(format!(
                        "its {gain}{} = {k} has not the sign of safety.{key}[{i}] = {hold}",
                        i + 1
                    ));
                }
            }
        }
        if let Some(k) = get(&format!("forcePerVolt{}", i + 1)) {
            let npv = cfg.drives.newton_per_volt[i];
            if (k - npv).abs() > 1e-6 * npv.abs() {
                return Err(format!(
                    "its forcePerVolt{} = {k} N/V differs from drives.newton_per_volt[{i}] = {npv}",
                    i + 1
                ));
            }
        }
    }
    if let Some(u_max) = get("u_max") {
        if !(u_max.is_finite() && u_max <= s.voltage_limit) {
            return Err(format!(
                "its u_max = {u_max} V exceeds safety.voltage_limit = {} V (every saturated \
                 command would be a fault)",
                s.voltage_limit
            ));
        }
    }
    Ok(())
}

/// The control socket of a run: `control.socket`, else beside the log
/// (`run.csv` -> `run.sock`); None when `control.enabled` is false or
/// there is neither. A path beside the log too long for a socket address
/// gives no socket and a warning (a configured one is checked at load).
pub fn control_socket(cfg: &Config, log: Option<&Path>) -> Option<PathBuf> {
    if !cfg.control.enabled {
        return None;
    }
    if let Some(p) = &cfg.control.socket {
        return Some(p.clone());
    }
    let p = log?.with_extension("sock");
    if p.as_os_str().len() > crate::validate::MAX_SOCKET_PATH {
        eprintln!(
            "hw_adapter: warning: no control socket: {} (beside the log) is longer than a Unix \
             socket address allows ({} bytes); set control.socket or --control-socket",
            p.display(),
            crate::validate::MAX_SOCKET_PATH
        );
        return None;
    }
    Some(p)
}

/// The parameter log beside the session log (`run.csv` ->
/// `run.parameters.csv`): one row per live change.
pub fn parameter_log(log: &Path) -> PathBuf {
    log.with_extension("parameters.csv")
}

/// Opens everything and runs the loop. The controller is opened first and
/// the drives last, so a bad FMU never energises anything; the control
/// socket (when there is one) listens from just before the first cycle
/// until the loop has ended.
pub fn run(cfg: &Config, opts: &RunOptions, log: Option<&Path>) -> Result<Summary, SessionError> {
    let mut controller = open_controller(cfg, opts.host_executable.as_deref())?;
    let mut backend = open_backend(cfg)?;
    let socket = control_socket(cfg, log);
    let parameter_file = cfg
        .control
        .parameter_file
        .as_ref()
        .filter(|_| cfg.control.enabled)
        .map(|p| cfg.resolve(p));
    let control = (socket.is_some() || parameter_file.is_some()).then(|| ServerOptions {
        socket,
        parameter_file,
        events: log.map(parameter_log),
        period_s: cfg.r#loop.period_s,
        max_per_cycle: cfg.control.max_per_cycle,
    });
    if let Some(p) = control.as_ref().and_then(|o| o.socket.as_ref()) {
        eprintln!(
            "hw_adapter: live parameter changes: hw_adapter set --socket {} NAME=VALUE",
            p.display()
        );
    }
    if let Some(p) = control.as_ref().and_then(|o| o.parameter_file.as_ref()) {
        eprintln!(
            "hw_adapter: live parameter changes: watching {}",
            p.display()
        );
    }
    Ok(runner::run_live(
        cfg,
        backend.as_mut(),
        controller.as_mut(),
        opts,
        log,
        &mut NoHook,
        control.as_ref(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parameter_set_goes_under_the_explicit_plant_parameters() {
        let dir = std::env::temp_dir().join(format!("hw-adapter-ssv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ssv = dir.join("identified.ssv");
        std::fs::write(
            &ssv,
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="identified">
  <ssv:Parameters>
    <ssv:Parameter name="actuator_coulomb1"><ssv:Real value="33.2"/></ssv:Parameter>
    <ssv:Parameter name="actuator_damping3"><ssv:Real value="257"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#,
        )
        .unwrap();
        let text = format!(
            "[sim]\nplant_fmu = \"p.fmu\"\nleg_fmu = \"l.fmu\"\nplant_parameter_set = {:?}\n[sim.plant_parameters]\nactuator_damping3 = 100.0\n",
            ssv.display().to_string()
        );
        let sim: SimConfig = toml::from_str::<toml::Table>(&text).unwrap()["sim"]
            .clone()
            .try_into()
            .unwrap();
        let cfg = Config::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("config/sim.toml"))
            .unwrap();
        let t = plant_parameters(&cfg, &sim).unwrap();
        assert_eq!(t["actuator_coulomb1"].as_float(), Some(33.2));
        assert_eq!(t["actuator_damping3"].as_float(), Some(100.0));
        let bad = SimConfig {
            plant_parameter_set: Some(dir.join("missing.ssv")),
            ..sim
        };
        let e = plant_parameters(&cfg, &bad).unwrap_err().to_string();
        assert!(
            e.contains("sim.plant_parameter_set") && e.contains("missing.ssv"),
            "{e}"
        );
    }

    fn sim() -> Config {
        Config::from_file(
            &std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/sim.toml"),
        )
        .unwrap()
    }

    /// The controller's parameters as the loop sees them after opening it.
    fn check(pairs: &[(&str, f64)]) -> Result<(), String> {
        let cols: Vec<String> = pairs
            .iter()
            .map(|(n, _)| format!("controller.{n}"))
            .collect();
        let vals: Vec<f64> = pairs.iter().map(|(_, v)| *v).collect();
        check_controller(&sim(), &cols, &vals)
    }

    #[test]
    fn the_control_socket_lies_beside_the_log_unless_configured() {
        let mut cfg = sim();
        assert_eq!(control_socket(&cfg, None), None);
        assert_eq!(
            control_socket(&cfg, Some(Path::new("results/run.csv"))),
            Some(PathBuf::from("results/run.sock"))
        );
        let deep = format!("/{}/run.csv", "d".repeat(120));
        assert_eq!(
            control_socket(&cfg, Some(Path::new(&deep))),
            None,
            "too long for a socket address: none, with a warning"
        );
        cfg.control.socket = Some("/run/ctl.sock".into());
        assert_eq!(
            control_socket(&cfg, Some(Path::new(&deep))),
            Some(PathBuf::from("/run/ctl.sock"))
        );
        cfg.control.enabled = false;
        assert_eq!(control_socket(&cfg, Some(Path::new("run.csv"))), None);
        assert_eq!(
            parameter_log(Path::new("results/run.csv")),
            PathBuf::from("results/run.parameters.csv")
        );
    }

    #[test]
    fn the_controller_must_agree_with_the_configuration() {
        let good = [
            ("t_s", 0.01),
            ("Kp1", 27394.2),
            ("Kd4", 17927.45),
            ("forcePerVolt4", 246.6779),
            ("u_max", 9.5),
        ];
        assert_eq!(check(&good), Ok(()));
        // A controller without these parameters is not checked.
        assert_eq!(check(&[("avoidance", 1.0)]), Ok(()));
        let bad = |name: &str, v: f64| {
            let mut p = good.to_vec();
            p.iter_mut().find(|(n, _)| *n == name).unwrap().1 = v;
            check(&p).unwrap_err()
        };
        let e = bad("t_s", 0.02);
        assert!(
            e.contains("t_s = 0.02 s differs from loop.period_s = 0.01"),
            "{e}"
        );
        let e = bad("Kp1", -27394.2);
        assert!(
            e.contains("Kp1 = -27394.2 has not the sign of safety.hold_kp[0]"),
            "{e}"
        );
        let e = bad("Kd4", f64::NAN);
        assert!(e.contains("Kd4 = NaN"), "{e}");
        let e = bad("forcePerVolt4", 200.0);
        assert!(e.contains("drives.newton_per_volt[3] = 246.6779"), "{e}");
        let e = bad("u_max", 10.0);
        assert!(
            e.contains("u_max = 10 V exceeds safety.voltage_limit = 9.51"),
            "{e}"
        );
    }
}
