//! The `sim` backend: the plant side of the knee system
//! ([`knee_system::plant_system`]: KneeRobot and PatientLeg with the SSP's
//! connections between them) stepped by the co-simulation master one loop
//! period at a time, in real time, in place of the robot. The components are
//! the FMUs of the configuration or, for tests, the models they are built
//! from ([`knee_system::in_process_model`]); the master runs either the same
//! way. Each period is one Jacobi communication step of the loop's period:
//! the controller outside the system reads the sensors and writes the
//! drives at its start, then robot and leg each take one doStep of the
//! period from the outputs the other published at its start (the plant
//! integrates inside its step, as on the robot the mechanics run between
//! two cycles of the loop).
//!
//! The drives see volts, as on the real robot: the plant's actuator forces
//! are the written voltages times the amplifiers' N/V constants, so the
//! safety layer's limits act here too.

use std::path::Path;
use std::sync::Arc;

use cosim::{Algorithm, Component, ComponentModel, Master, RunOptions, SystemSpec};
use fmi_import::{Causality, Value, VarType};

use crate::backend::{Backend, Reading, SensorValue};
use crate::model::ModelError;
use crate::robot_io::EStopFile;
use crate::safety::Fault;

/// The master's stop time in loop periods: the sim runs until the loop
/// ends (2^40 periods of 10 ms are 348 years), with every communication
/// point still an exact multiple of the step.
const PERIODS: f64 = (1u64 << 40) as f64;

pub struct Sim {
    master: Master,
    robot: usize,
    /// Value references of the robot's `tau1..4`.
    tau: [u32; 4],
    newton_per_volt: [f64; 4],
    period: f64,
    /// Periods stepped.
    cycles: u64,
    /// (component, variable) of the 12 measured signals (q_c, X_c, F_c).
    sensors: [(usize, usize); 12],
    /// (component, variable) of the logged outputs beyond the sensors.
    logged: Vec<(usize, usize)>,
    columns: Vec<String>,
    failed: Option<String>,
    last: [f64; 12],
    estop: EStopFile,
}

fn fmu(path: &Path) -> Result<Arc<dyn ComponentModel>, ModelError> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    let fmu = fmi_import::Fmu::open(path).map_err(|source| ModelError::Fmi {
        model: name.to_string(),
        source,
    })?;
    Ok(Arc::new(fmu))
}

/// A TOML parameter value as the master sets it.
fn value(v: &toml::Value) -> Option<Value> {
    Some(match v {
        toml::Value::Float(x) => Value::Real(*x),
        toml::Value::Integer(i) => Value::Integer(*i),
        toml::Value::Boolean(b) => Value::Boolean(*b),
        toml::Value::String(s) => Value::String(s.clone()),
        _ => return None,
    })
}

fn bind(
    sys: &mut SystemSpec,
    component: &str,
    table: &toml::Table,
    origin: &str,
) -> Result<(), ModelError> {
    let ci = sys
        .component_index(component)
        .ok_or_else(|| ModelError::NoVariable {
            model: "sim".into(),
            name: component.into(),
        })?;
    for (name, v) in table {
        let bad = |reason: String| ModelError::BadValue {
            model: component.into(),
            name: name.clone(),
            reason,
        };
        let v = value(v).ok_or_else(|| bad(format!("{v:?} is not a number, boolean or string")))?;
        sys.components[ci]
            .bind(name, v, origin)
            .map_err(|e| bad(e.to_string()))?;
    }
    Ok(())
}

impl Sim {
    /// The sim on the plant and leg FMUs at these paths.
    pub fn open(
        plant_fmu: &Path,
        leg_fmu: &Path,
        plant_parameters: &toml::Table,
        leg_parameters: &toml::Table,
        newton_per_volt: [f64; 4],
        period: f64,
        estop: EStopFile,
    ) -> Result<Sim, ModelError> {
        Sim::new(
            fmu(plant_fmu)?,
            fmu(leg_fmu)?,
            plant_parameters,
            leg_parameters,
            newton_per_volt,
            period,
            estop,
        )
    }

    /// The sim on these models of the robot and the leg (FMUs, or the
    /// models in process), the parameters applied, initialized at t = 0.
    pub fn new(
        plant: Arc<dyn ComponentModel>,
        leg: Arc<dyn ComponentModel>,
        plant_parameters: &toml::Table,
        leg_parameters: &toml::Table,
        newton_per_volt: [f64; 4],
        period: f64,
        estop: EStopFile,
    ) -> Result<Sim, ModelError> {
        let system = |e: cosim::CosimError| ModelError::System(Box::new(e));
        let mut sys = knee_system::plant_system(&mut |c| match c.name.as_str() {
            "robot" => Ok(plant.clone()),
            _ => Ok(leg.clone()),
        })
        .map_err(system)?;
        bind(&mut sys, "robot", plant_parameters, "sim.plant_parameters")?;
        bind(&mut sys, "leg", leg_parameters, "sim.leg_parameters")?;
        let robot = sys.component_index("robot").unwrap_or(0);
        let find = |ci: usize, name: &str| {
            sys.components[ci]
                .variables()
                .iter()
                .position(|v| v.name == name)
                .ok_or_else(|| ModelError::NoVariable {
                    model: sys.components[ci].name.clone(),
                    name: name.to_string(),
                })
        };
        let sensor_names = knee_system::sensor_outputs();
        let mut sensors = [(robot, 0); 12];
        for (s, name) in sensors.iter_mut().zip(&sensor_names) {
            s.1 = find(robot, name)?;
        }
        let mut tau = [0; 4];
        for (vr, name) in tau.iter_mut().zip(knee_system::drive_inputs()) {
            *vr = sys.components[robot].variables()[find(robot, &name)?].value_reference;
        }
        // Every number and boolean output is published at each point, the
        // sensors read from them and the rest logged.
        let mut outputs = Vec::new();
        let (mut logged, mut columns) = (Vec::new(), Vec::new());
        for (ci, c) in sys.components.iter().enumerate() {
            for (vi, v) in c.variables().iter().enumerate() {
                let number = v.var_type.is_real()
                    || v.var_type.is_integer()
                    || v.var_type == VarType::Boolean;
                if v.causality != Causality::Output || v.is_array || !number {
                    continue;
                }
                outputs.push((ci, vi));
                if !sensors.contains(&(ci, vi)) {
                    logged.push((ci, vi));
                    columns.push(format!("{}.{}", c.name, v.name));
                }
            }
        }
        let mut opts = RunOptions::for_system(&sys);
        opts.algorithm = Algorithm::Jacobi;
        opts.start_time = 0.0;
        opts.step = period;
        opts.stop_time = period * PERIODS;
        opts.component_steps = Vec::new();
        opts.outputs = Some(outputs);
        let mut master = Master::new(&sys, opts).map_err(system)?;
        master.initialize().map_err(system)?;
        Ok(Sim {
            master,
            robot,
            tau,
            newton_per_volt,
            period,
            cycles: 0,
            sensors,
            logged,
            columns,
            failed: None,
            last: [f64::NAN; 12],
            estop,
        })
    }

    /// The drive forces from the volts, then the master stepped to the end
    /// of the period.
    fn advance(&mut self, volts: [f64; 4]) -> Result<(), ModelError> {
        let tau: [f64; 4] = std::array::from_fn(|i| volts[i] * self.newton_per_volt[i]);
        self.master
            .component_mut(self.robot)
            .set_real(&self.tau, &tau)
            .map_err(|e| ModelError::Component {
                model: "robot".into(),
                source: Box::new(e),
            })?;
        let end = (self.cycles + 1) as f64 * self.period;
        let reached = self
            .master
            .step_until(end)
            .map_err(|e| ModelError::System(Box::new(e)))?;
        self.cycles += 1;
        if let Some((who, at)) = self.master.terminated_by() {
            return Err(ModelError::Step {
                model: who.to_string(),
                time: at,
                reason: "the model asked to end the simulation".into(),
            });
        }
        debug_assert!((reached - end).abs() <= 1e-9 * end.max(1.0));
        Ok(())
    }

    fn output(&self, at: (usize, usize)) -> f64 {
        self.master
            .value(at.0, at.1)
            .map_or(f64::NAN, |c| c.as_f64())
    }
}

impl Backend for Sim {
    fn name(&self) -> &'static str {
        "sim"
    }

    fn read(&mut self, _t: f64) -> Reading {
        if let Some(reason) = &self.failed {
            let f = Fault::Simulation {
                detail: reason.clone(),
            };
            let v = |k: usize| {
                [
                    self.last[k],
                    self.last[k + 1],
                    self.last[k + 2],
                    self.last[k + 3],
                ]
            };
            return Reading {
                q_c: SensorValue::fault(v(0), f.clone()),
                x_c: SensorValue::fault(v(4), f.clone()),
                f_c: SensorValue::fault(v(8), f),
            };
        }
        let s: [f64; 12] = std::array::from_fn(|k| self.output(self.sensors[k]));
        self.last = s;
        Reading {
            q_c: SensorValue::ok([s[0], s[1], s[2], s[3]]),
            x_c: SensorValue::ok([s[4], s[5], s[6], s[7]]),
            f_c: SensorValue::ok([s[8], s[9], s[10], s[11]]),
        }
    }

    fn write(&mut self, volts: [f64; 4]) -> Result<(), Fault> {
        if let Some(reason) = &self.failed {
            return Err(Fault::Simulation {
                detail: reason.clone(),
            });
        }
        self.advance(volts).map_err(|e| {
            self.failed = Some(e.to_string());
            Fault::Simulation {
                detail: e.to_string(),
            }
        })
    }

    fn estop_active(&mut self) -> bool {
        self.estop.active()
    }

    fn extra_columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    fn extra_values(&mut self, out: &mut Vec<f64>) {
        let ok = self.failed.is_none();
        for &at in &self.logged {
            out.push(if ok { self.output(at) } else { f64::NAN });
        }
    }
}
