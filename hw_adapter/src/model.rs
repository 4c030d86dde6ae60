//! What the loop moves in a co-simulation component (the controller FMU,
//! and the tests' controller double): the variables by name, kind and role,
//! typed get/set by value reference, initialisation and doStep, over
//! cosim's one component abstraction ([`cosim::AnyComponent`]: a loaded FMU,
//! or a model in this program). `FmuModel::open` opens the FMU; a test
//! double implements [`cosim::Component`] and names its variables.

use std::sync::Arc;

use cosim::{AnyComponent, Component, ComponentError, ComponentModel};
use fmi_import::{Causality, InstanceOptions, StepEnd, Value, VarType, Variable};
/// The type of a variable as the loop moves it (everything as f64 in logs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    /// Strings and other types: not moved by the loop.
    Other,
}

/// The causality classes the loop cares about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Input,
    Output,
    Parameter,
    Other,
}

#[derive(Debug, Clone, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub role: Role,
}

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{model}: {source}")]
    Fmi {
        model: String,
        source: fmi_import::Error,
    },
    #[error("{model}: no variable `{name}`")]
    NoVariable { model: String, name: String },
    #[error("{model}: variable `{name}`: {reason}")]
    BadValue {
        model: String,
        name: String,
        reason: String,
    },
    /// The sim's system (its wiring, parameters or a step of the master).
    #[error("sim: {0}")]
    System(Box<cosim::CosimError>),
    #[error("{model}: {source}")]
    Component {
        model: String,
        source: Box<cosim::ComponentError>,
    },
    #[error("{model}: doStep at t = {time} s: {reason}")]
    Step {
        model: String,
        time: f64,
        reason: String,
    },
}

/// A component instance with the variables the loop moves.
pub struct Model {
    name: String,
    inst: AnyComponent,
    vars: Vec<VarInfo>,
    /// The model description's variables (start values of any type), when
    /// the component has one.
    described: Vec<Variable>,
    /// Keeps an FMU's unpacked archive and library alive with its instance.
    _model: Option<Arc<dyn ComponentModel>>,
    initialized: bool,
}

/// How the loop moves a variable of type `t`.
pub fn kind(t: VarType) -> Kind {
    if t.is_real() {
        Kind::Real
    } else if t.is_integer() {
        Kind::Integer
    } else if t == VarType::Boolean {
        Kind::Boolean
    } else {
        Kind::Other
    }
}

impl Model {
    /// Instantiates `model` (an FMU, or a model in process) as `instance_name`.
    pub fn instantiate(
        model: Arc<dyn ComponentModel>,
        instance_name: &str,
    ) -> Result<Model, ModelError> {
        let inst = model
            .instantiate(instance_name, &InstanceOptions::default())
            .map_err(|e| component_error(instance_name, e))?;
        let described: Vec<Variable> = model
            .model_description()
            .variables
            .iter()
            .filter(|v| !v.is_array)
            .cloned()
            .collect();
        let vars = described
            .iter()
            .map(|v| VarInfo {
                name: v.name.clone(),
                vr: v.value_reference,
                kind: kind(v.var_type),
                role: match v.causality {
                    Causality::Input => Role::Input,
                    Causality::Output => Role::Output,
                    Causality::Parameter | Causality::StructuralParameter => Role::Parameter,
                    _ => Role::Other,
                },
            })
            .collect();
        Ok(Model {
            name: instance_name.to_string(),
            inst,
            vars,
            described,
            _model: Some(model),
            initialized: false,
        })
    }

    /// A component without a model description (a test double), with the
    /// variables it has.
    pub fn from_component(name: &str, inst: AnyComponent, vars: Vec<VarInfo>) -> Model {
        Model {
            name: name.to_string(),
            inst,
            vars,
            described: Vec::new(),
            _model: None,
            initialized: false,
        }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn variables(&self) -> &[VarInfo] {
        &self.vars
    }

    pub fn find(&self, name: &str) -> Result<&VarInfo, ModelError> {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| ModelError::NoVariable {
                model: self.name.clone(),
                name: name.to_string(),
            })
    }

    fn err(&self) -> impl Fn(ComponentError) -> ModelError + '_ {
        |e| component_error(&self.name, e)
    }

    /// Sets a parameter (or start value) before initialisation.
    pub fn set_start(&mut self, name: &str, value: &toml::Value) -> Result<(), ModelError> {
        let info = self.find(name)?.clone();
        let bad = |reason: String| ModelError::BadValue {
            model: self.name.clone(),
            name: name.into(),
            reason,
        };
        let v = match (info.kind, value) {
            (Kind::Real, toml::Value::Float(x)) => Value::Real(*x),
            (Kind::Real, toml::Value::Integer(i)) => Value::Real(*i as f64),
            (Kind::Integer, toml::Value::Integer(i)) => Value::Integer(*i),
            (Kind::Boolean, toml::Value::Boolean(b)) => Value::Boolean(*b),
            (Kind::Other, toml::Value::String(s)) => Value::String(s.clone()),
            _ => {
                return Err(bad(format!(
                    "value {value:?} does not fit type {:?}",
                    info.kind
                )))
            }
        };
        if let Some(var) = self.described.iter().find(|v| v.name == name) {
            let var = var.clone();
            return self.inst.set_value(&var, &v).map_err(self.err());
        }
        let vr = [info.vr];
        let r = match v {
            Value::Real(x) => self.inst.set_real(&vr, &[x]),
            Value::Integer(i) => {
                let i = i32::try_from(i).map_err(|_| bad(format!("{i} is out of range")))?;
                self.inst.set_integer(&vr, &[i])
            }
            Value::Boolean(b) => self.inst.set_boolean(&vr, &[b]),
            _ => return Err(bad("strings need a model description".into())),
        };
        r.map_err(self.err())
    }

    /// Enters and leaves initialisation mode at `t0`.
    pub fn initialize(&mut self, t0: f64) -> Result<(), ModelError> {
        let r = self.inst.enter_initialization_mode(None, t0, None);
        r.map_err(self.err())?;
        let r = self.inst.exit_initialization_mode();
        r.map_err(self.err())?;
        self.initialized = true;
        Ok(())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let r = self.inst.do_step(t, h);
        let out = r.map_err(self.err())?;
        match out.end {
            StepEnd::Completed => Ok(()),
            other => Err(ModelError::Step {
                model: self.name.clone(),
                time: t,
                reason: format!("{other:?}"),
            }),
        }
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ModelError> {
        let r = self.inst.get_real(vrs, out);
        r.map_err(self.err())
    }
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ModelError> {
        let r = self.inst.set_real(vrs, values);
        r.map_err(self.err())
    }
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ModelError> {
        let r = self.inst.get_integer(vrs, out);
        r.map_err(self.err())
    }
    /// Integer and Boolean writes are needed only for a live parameter
    /// change (every input is Real).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ModelError> {
        let r = self.inst.set_integer(vrs, values);
        r.map_err(self.err())
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ModelError> {
        let r = self.inst.get_boolean(vrs, out);
        r.map_err(self.err())
    }
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ModelError> {
        let r = self.inst.set_boolean(vrs, values);
        r.map_err(self.err())
    }

    /// Terminates once, if initialised (errors ignored: the loop is ending).
    pub fn terminate(&mut self) {
        if std::mem::replace(&mut self.initialized, false) {
            let _ = self.inst.terminate();
        }
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        self.terminate();
    }
}

/// A loaded FMU's errors keep their `fmi_import` form (a status an FMU
/// returned is a refusal the loop can tell apart); others are named.
fn component_error(model: &str, e: ComponentError) -> ModelError {
    match e {
        ComponentError::Fmu(source) => ModelError::Fmi {
            model: model.to_string(),
            source,
        },
        other => ModelError::Component {
            model: model.to_string(),
            source: Box::new(other),
        },
    }
}

/// A fixed set of variables read or written together each cycle, with the
/// scratch buffers to do it without allocating.
#[derive(Debug, Clone)]
pub struct Group {
    pub names: Vec<String>,
    reals: Vec<(u32, usize)>,
    ints: Vec<(u32, usize)>,
    bools: Vec<(u32, usize)>,
    real_vrs: Vec<u32>,
    int_vrs: Vec<u32>,
    bool_vrs: Vec<u32>,
    rbuf: Vec<f64>,
    ibuf: Vec<i32>,
    bbuf: Vec<bool>,
}

impl Group {
    pub fn new(m: &Model, names: &[String]) -> Result<Group, ModelError> {
        let mut g = Group {
            names: names.to_vec(),
            reals: Vec::new(),
            ints: Vec::new(),
            bools: Vec::new(),
            real_vrs: Vec::new(),
            int_vrs: Vec::new(),
            bool_vrs: Vec::new(),
            rbuf: Vec::new(),
            ibuf: Vec::new(),
            bbuf: Vec::new(),
        };
        for (pos, n) in names.iter().enumerate() {
            let v = m.find(n)?;
            match v.kind {
                Kind::Real => g.reals.push((v.vr, pos)),
                Kind::Integer => g.ints.push((v.vr, pos)),
                Kind::Boolean => g.bools.push((v.vr, pos)),
                Kind::Other => {
                    return Err(ModelError::BadValue {
                        model: m.name().into(),
                        name: n.clone(),
                        reason: "not a number".into(),
                    })
                }
            }
        }
        g.real_vrs = g.reals.iter().map(|r| r.0).collect();
        g.int_vrs = g.ints.iter().map(|r| r.0).collect();
        g.bool_vrs = g.bools.iter().map(|r| r.0).collect();
        g.rbuf = vec![0.0; g.reals.len()];
        g.ibuf = vec![0; g.ints.len()];
        g.bbuf = vec![false; g.bools.len()];
        Ok(g)
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Reads every variable of the group into `out` (integers and booleans as f64).
    pub fn get(&mut self, m: &mut Model, out: &mut [f64]) -> Result<(), ModelError> {
        if !self.reals.is_empty() {
            m.get_real(&self.real_vrs, &mut self.rbuf)?;
            for (k, &(_, pos)) in self.reals.iter().enumerate() {
                out[pos] = self.rbuf[k];
            }
        }
        if !self.ints.is_empty() {
            m.get_integer(&self.int_vrs, &mut self.ibuf)?;
            for (k, &(_, pos)) in self.ints.iter().enumerate() {
                out[pos] = f64::from(self.ibuf[k]);
            }
        }
        if !self.bools.is_empty() {
            m.get_boolean(&self.bool_vrs, &mut self.bbuf)?;
            for (k, &(_, pos)) in self.bools.iter().enumerate() {
                out[pos] = f64::from(u8::from(self.bbuf[k]));
            }
        }
        Ok(())
    }

    /// Writes the group's Real variables from `values` (a group to write
    /// holds Reals only: every input of the three FMUs is Real).
    pub fn set(&mut self, m: &mut Model, values: &[f64]) -> Result<(), ModelError> {
        if let Some(&(vr, pos)) = self.ints.first().or(self.bools.first()) {
            let name = self.names[pos].clone();
            return Err(ModelError::BadValue {
                model: m.name().into(),
                name,
                reason: format!("vr {vr} is not Real; only Real inputs are written"),
            });
        }
        for (k, &(_, pos)) in self.reals.iter().enumerate() {
            self.rbuf[k] = values[pos];
        }
        m.set_real(&self.real_vrs, &self.rbuf)
    }
}

/// Applies a TOML table of parameter overrides.
pub fn apply_parameters(m: &mut Model, table: &toml::Table) -> Result<(), ModelError> {
    for (name, value) in table {
        m.set_start(name, value)?;
    }
    Ok(())
}
