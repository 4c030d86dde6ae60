//! `Model` over an FMU loaded by `fmi_import` (FMI 2 or 3 Co-Simulation):
//! the same `.fmu` the co-simulation ran, unchanged.

use std::path::Path;

use fmi_import::{Causality, Fmu, Instance, InstanceOptions, StepEnd, Value, VarType};

use crate::model::{Kind, Model, ModelError, Role, VarInfo};

pub struct FmuModel {
    name: String,
    // Keeps the unpacked FMU (and its modelDescription) alive with the instance.
    fmu: Fmu,
    inst: Instance,
    vars: Vec<VarInfo>,
    initialized: bool,
}

fn kind(t: VarType) -> Kind {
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

impl FmuModel {
    /// Opens `path` and instantiates it as `instance_name`.
    pub fn open(path: &Path, instance_name: &str) -> Result<FmuModel, ModelError> {
        let err = |source| ModelError::Fmi {
            model: instance_name.to_string(),
            source,
        };
        let fmu = Fmu::open(path).map_err(err)?;
        let inst = fmu
            .instantiate(instance_name, &InstanceOptions::default())
            .map_err(err)?;
        let vars = fmu
            .model_description
            .variables
            .iter()
            .filter(|v| !v.is_array)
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
        Ok(FmuModel {
            name: instance_name.to_string(),
            fmu,
            inst,
            vars,
            initialized: false,
        })
    }

    fn fmi(&self, source: fmi_import::Error) -> ModelError {
        ModelError::Fmi {
            model: self.name.clone(),
            source,
        }
    }
}

impl Model for FmuModel {
    fn name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[VarInfo] {
        &self.vars
    }
    fn set_start(&mut self, name: &str, value: &toml::Value) -> Result<(), ModelError> {
        let var = self
            .fmu
            .model_description
            .variable(name)
            .ok_or_else(|| ModelError::NoVariable {
                model: self.name.clone(),
                name: name.into(),
            })?
            .clone();
        let bad = |reason: &str| ModelError::BadValue {
            model: self.name.clone(),
            name: name.into(),
            reason: reason.into(),
        };
        let v = match (kind(var.var_type), value) {
            (Kind::Real, toml::Value::Float(x)) => Value::Real(*x),
            (Kind::Real, toml::Value::Integer(i)) => Value::Real(*i as f64),
            (Kind::Integer, toml::Value::Integer(i)) => Value::Integer(*i),
            (Kind::Boolean, toml::Value::Boolean(b)) => Value::Boolean(*b),
            (Kind::Other, toml::Value::String(s)) if var.var_type == VarType::String => {
                Value::String(s.clone())
            }
            _ => {
                return Err(bad(&format!(
                    "value {value:?} does not fit type {:?}",
                    var.var_type
                )))
            }
        };
        self.inst.set_value(&var, &v).map_err(|e| self.fmi(e))
    }
    fn initialize(&mut self, t0: f64) -> Result<(), ModelError> {
        self.inst
            .enter_initialization_mode(None, t0, None)
            .map_err(|e| self.fmi(e))?;
        self.inst
            .exit_initialization_mode()
            .map_err(|e| self.fmi(e))?;
        self.initialized = true;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let out = self.inst.do_step(t, h).map_err(|e| self.fmi(e))?;
        match out.end {
            StepEnd::Completed => Ok(()),
            other => Err(ModelError::Step {
                model: self.name.clone(),
                time: t,
                reason: format!("{other:?}"),
            }),
        }
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ModelError> {
        self.inst.get_real(vrs, out).map_err(|e| self.fmi(e))
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ModelError> {
        self.inst.set_real(vrs, values).map_err(|e| self.fmi(e))
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ModelError> {
        self.inst.get_integer(vrs, out).map_err(|e| self.fmi(e))
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ModelError> {
        self.inst.get_boolean(vrs, out).map_err(|e| self.fmi(e))
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ModelError> {
        self.inst.set_integer(vrs, values).map_err(|e| self.fmi(e))
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ModelError> {
        self.inst.set_boolean(vrs, values).map_err(|e| self.fmi(e))
    }
    fn terminate(&mut self) {
        if self.initialized {
            let _ = self.inst.terminate();
            self.initialized = false;
        }
    }
}

impl Drop for FmuModel {
    fn drop(&mut self) {
        self.terminate();
    }
}
