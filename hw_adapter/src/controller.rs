//! The controller FMU's side of the loop: its public variable names (from
//! the FMU's table, `fmu/admittance_controller/table`), one control
//! cycle (set inputs, doStep, get outputs), and a live parameter change
//! between two cycles.

use std::sync::LazyLock;

use admittance_controller_table as t;

use crate::backend::Reading;
use crate::config::ReferenceConfig;
use crate::model::{apply_parameters, Group, Kind, Model, ModelError, Role};

/// The names of `vrs` in the controller FMU's table.
fn names<const N: usize>(vrs: [u32; N]) -> [&'static str; N] {
    let variables = t::variables();
    vrs.map(|vr| {
        variables
            .iter()
            .find(|v| v.value_reference == vr)
            .map(|v| v.name)
            .expect("the table's own value-reference groups name its variables")
    })
}

/// The controller's inputs, in the order `Controller::step` fills them:
/// X_r, F_r, F_c, X_c, q_c, named by the FMU's table.
pub static INPUTS: LazyLock<[&'static str; 20]> = LazyLock::new(|| {
    let g = [t::X_R_VRS, t::F_R_VRS, t::F_C_VRS, t::X_C_VRS, t::Q_C_VRS];
    let mut vrs = [0; 20];
    for (k, vr) in g.iter().flatten().enumerate() {
        vrs[k] = *vr;
    }
    names(vrs)
});
/// The drive voltages it outputs.
pub static VOLTS: LazyLock<[&'static str; 4]> = LazyLock::new(|| names(t::U_VRS));
/// Its joint command q_d (the safety layer compares it with the held
/// lengths before granting a fault reset).
pub static JOINT_COMMAND: LazyLock<[&'static str; 4]> = LazyLock::new(|| names(t::Q_D_VRS));

/// What the FMU made of a live parameter change.
#[derive(Debug)]
pub enum SetResult {
    /// Applied: the value before, and the value read back after.
    Applied { old: f64, new: f64 },
    /// Refused by the FMU, which kept `old` (read back to be sure).
    Refused { old: f64, reason: ModelError },
}

/// A parameter of the model: where it is, and where it is logged.
#[derive(Debug, Clone, Copy)]
struct Parameter {
    vr: u32,
    kind: Kind,
    log_at: usize,
}

pub struct Controller {
    model: Model,
    inputs: Group,
    volts: Group,
    logged: Group,
    log_names: Vec<String>,
    input_values: [f64; 20],
    log_values: Vec<f64>,
    /// Where q1_d..q4_d sit in `log_values` (None: the model lacks them).
    joint_command_at: Option<[usize; 4]>,
    parameters: Vec<Parameter>,
    stepped: bool,
    u: [f64; 4],
}

/// Whether an error of a set call leaves the instance usable: a status the
/// FMU returned short of fmi2Fatal is a refusal of that value.
fn is_refusal(e: &ModelError) -> bool {
    match e {
        ModelError::Fmi {
            source: fmi_import::Error::Status { status, .. },
            ..
        } => *status != fmi_import::Status::Fatal,
        ModelError::BadValue { .. } => true,
        _ => false,
    }
}

impl Controller {
    /// Applies the parameters, initialises at t = 0 and resolves every
    /// variable the loop moves. The FMU's own `t_s` is left alone: the
    /// session refuses to start when it differs from the loop period
    /// (`session::check_controller`), it is never overridden silently.
    pub fn new(mut model: Model, parameters: &toml::Table) -> Result<Controller, ModelError> {
        apply_parameters(&mut model, parameters)?;
        let names = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let inputs = Group::new(&model, &names(&*INPUTS))?;
        let volts = Group::new(&model, &names(&*VOLTS))?;
        let logged_names: Vec<String> = model
            .variables()
            .iter()
            .filter(|v| {
                matches!(v.role, Role::Input | Role::Output) && v.kind != crate::model::Kind::Other
            })
            .map(|v| v.name.clone())
            .collect();
        let logged = Group::new(&model, &logged_names)?;
        // Parameters (e.g. `avoidance`, which `harness report` labels runs by)
        // are constant: read once after initialisation, logged on every row.
        let param_names: Vec<String> = model
            .variables()
            .iter()
            .filter(|v| v.role == Role::Parameter && v.kind != crate::model::Kind::Other)
            .map(|v| v.name.clone())
            .collect();
        let mut params = Group::new(&model, &param_names)?;
        let n = logged.len();
        let parameters = param_names
            .iter()
            .enumerate()
            .map(|(k, name)| {
                model.find(name).map(|v| Parameter {
                    vr: v.vr,
                    kind: v.kind,
                    log_at: n + k,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        model.initialize(0.0)?;
        let mut log_values = vec![f64::NAN; n + params.len()];
        params.get(&mut model, &mut log_values[n..])?;
        let mut log_names = logged.names.clone();
        log_names.extend(param_names);
        let position = |n: &str| logged.names.iter().position(|m| m == n);
        let joint_command_at = match JOINT_COMMAND.map(position) {
            [Some(a), Some(b), Some(c), Some(d)] => Some([a, b, c, d]),
            _ => None,
        };
        Ok(Controller {
            model,
            inputs,
            volts,
            logged,
            log_names,
            input_values: [0.0; 20],
            log_values,
            joint_command_at,
            parameters,
            stepped: false,
            u: [0.0; 4],
        })
    }

    /// One control cycle at time `t`: inputs from the reference and the
    /// readings, doStep(t, h), and the new drive voltages.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        reference: &ReferenceConfig,
        r: &Reading,
    ) -> Result<[f64; 4], ModelError> {
        self.stepped = false;
        let v = &mut self.input_values;
        v[0..4].copy_from_slice(&reference.pose);
        v[4..8].copy_from_slice(&reference.wrench);
        v[8..12].copy_from_slice(&r.f_c.value);
        v[12..16].copy_from_slice(&r.x_c.value);
        v[16..20].copy_from_slice(&r.q_c.value);
        // Before a sensor's first value (the safety layer holds the drives
        // then anyway) the controller sees a neutral input, not NaN.
        for i in 0..4 {
            if !v[8 + i].is_finite() {
                v[8 + i] = 0.0;
            }
            if !v[12 + i].is_finite() {
                v[12 + i] = reference.pose[i];
            }
        }
        self.inputs.set(&mut self.model, &self.input_values)?;
        self.model.do_step(t, h)?;
        let mut u = [0.0; 4];
        self.volts.get(&mut self.model, &mut u)?;
        self.u = u;
        let n = self.logged.len();
        self.logged
            .get(&mut self.model, &mut self.log_values[..n])?;
        self.stepped = true;
        Ok(u)
    }

    /// Sets the parameter `vr` between two steps (Integer and Boolean
    /// values carried as whole numbers) and reads it back. The FMU is the
    /// judge: a value it refuses is `Refused` with its reason and the old
    /// value kept; `Err` is a failure of the controller itself (fmi2Fatal,
    /// a refused value that changed anyway, a read that fails), which the
    /// loop treats as a controller fault. A refusal builds its message
    /// (allocates); an accepted change does not.
    pub fn set_parameter(&mut self, vr: u32, value: f64) -> Result<SetResult, ModelError> {
        let Some(p) = self.parameters.iter().copied().find(|p| p.vr == vr) else {
            return Ok(SetResult::Refused {
                old: f64::NAN,
                reason: ModelError::BadValue {
                    model: self.model.name().into(),
                    name: format!("vr {vr}"),
                    reason: "not a parameter of this FMU".into(),
                },
            });
        };
        let old = self.read(p)?;
        let written = match p.kind {
            Kind::Real => self.model.set_real(&[vr], &[value]),
            Kind::Integer if value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX) => {
                self.model.set_integer(&[vr], &[value as i32])
            }
            Kind::Boolean if value == 0.0 || value == 1.0 => {
                self.model.set_boolean(&[vr], &[value == 1.0])
            }
            _ => Err(ModelError::BadValue {
                model: self.model.name().into(),
                name: format!("vr {vr}"),
                reason: format!("{value} is not a {:?} value", p.kind),
            }),
        };
        let now = self.read(p)?;
        self.log_values[p.log_at] = now;
        match written {
            Ok(()) => Ok(SetResult::Applied { old, new: now }),
            Err(e) if is_refusal(&e) && now.to_bits() == old.to_bits() => {
                Ok(SetResult::Refused { old, reason: e })
            }
            Err(e) if is_refusal(&e) => Err(ModelError::BadValue {
                model: self.model.name().into(),
                name: format!("vr {vr}"),
                reason: format!(
                    "the FMU refused {value} ({e}) but the value changed from {old} to {now}"
                ),
            }),
            Err(e) => Err(e),
        }
    }

    fn read(&mut self, p: Parameter) -> Result<f64, ModelError> {
        Ok(match p.kind {
            Kind::Real => {
                let mut v = [0.0];
                self.model.get_real(&[p.vr], &mut v)?;
                v[0]
            }
            Kind::Integer => {
                let mut v = [0];
                self.model.get_integer(&[p.vr], &mut v)?;
                f64::from(v[0])
            }
            Kind::Boolean => {
                let mut v = [false];
                self.model.get_boolean(&[p.vr], &mut v)?;
                f64::from(u8::from(v[0]))
            }
            Kind::Other => f64::NAN,
        })
    }

    /// The joint command q_d of the last successful step; None before one,
    /// after a failed one, or when the model has no q1_d..q4_d outputs.
    pub fn joint_command(&self) -> Option<[f64; 4]> {
        let at = self.joint_command_at?;
        self.stepped.then(|| at.map(|i| self.log_values[i]))
    }

    /// `controller.<name>` column names of the logged variables (inputs and
    /// outputs every cycle, then the parameters, read once).
    pub fn log_columns(&self) -> Vec<String> {
        self.log_names
            .iter()
            .map(|n| format!("controller.{n}"))
            .collect()
    }

    pub fn log_values(&self) -> &[f64] {
        &self.log_values
    }

    /// How many of `log_values` change every step (inputs and outputs); the
    /// rest are the parameters, read once.
    pub fn varying_len(&self) -> usize {
        self.logged.len()
    }

    pub fn terminate(&mut self) {
        self.model.terminate();
    }
}
