//! The controller FMU's side of the loop: its public variable names (from
//! the FMU's table, `fmu/admittance_controller/table`) and one control
//! cycle, set inputs, doStep, get outputs.

use std::sync::LazyLock;

use admittance_controller_table as t;

use crate::backend::Reading;
use crate::config::ReferenceConfig;
use crate::model::{apply_parameters, Group, Model, ModelError, Role};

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

pub struct Controller {
    model: Box<dyn Model>,
    inputs: Group,
    volts: Group,
    logged: Group,
    log_names: Vec<String>,
    input_values: [f64; 20],
    log_values: Vec<f64>,
    /// Where q1_d..q4_d sit in `log_values` (None: the model lacks them).
    joint_command_at: Option<[usize; 4]>,
    stepped: bool,
    u: [f64; 4],
}

impl Controller {
    /// Applies the parameters, initialises at t = 0 and resolves every
    /// variable the loop moves. The FMU's own `t_s` is left alone: the
    /// session refuses to start when it differs from the loop period
    /// (`session::check_controller`), it is never overridden silently.
    pub fn new(
        mut model: Box<dyn Model>,
        parameters: &toml::Table,
    ) -> Result<Controller, ModelError> {
        apply_parameters(model.as_mut(), parameters)?;
        let names = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let inputs = Group::new(model.as_ref(), &names(&*INPUTS))?;
        let volts = Group::new(model.as_ref(), &names(&*VOLTS))?;
        let logged_names: Vec<String> = model
            .variables()
            .iter()
            .filter(|v| {
                matches!(v.role, Role::Input | Role::Output) && v.kind != crate::model::Kind::Other
            })
            .map(|v| v.name.clone())
            .collect();
        let logged = Group::new(model.as_ref(), &logged_names)?;
        // Parameters (e.g. `avoidance`, which `harness report` labels runs by)
        // are constant: read once after initialisation, logged on every row.
        let param_names: Vec<String> = model
            .variables()
            .iter()
            .filter(|v| v.role == Role::Parameter && v.kind != crate::model::Kind::Other)
            .map(|v| v.name.clone())
            .collect();
        let mut params = Group::new(model.as_ref(), &param_names)?;
        model.initialize(0.0)?;
        let n = logged.len();
        let mut log_values = vec![f64::NAN; n + params.len()];
        params.get(model.as_mut(), &mut log_values[n..])?;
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
        self.inputs.set(self.model.as_mut(), &self.input_values)?;
        self.model.do_step(t, h)?;
        let mut u = [0.0; 4];
        self.volts.get(self.model.as_mut(), &mut u)?;
        self.u = u;
        let n = self.logged.len();
        self.logged
            .get(self.model.as_mut(), &mut self.log_values[..n])?;
        self.stepped = true;
        Ok(u)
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
