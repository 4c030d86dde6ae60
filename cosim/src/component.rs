//! The one component abstraction the master runs, and its two kinds: an
//! FMU loaded through [`fmi_import`], and a model linked into this program
//! and called in-process over the same [`fmu_export::Model`] its FMU
//! exports ([`InProcessModel`]).
//!
//! Both go through the FMI 2.0 / 3.0 Co-Simulation call sequence with the
//! same value references, checks and value store; a system of in-process
//! models runs through the same master code as the system of their FMUs and
//! gives the same numbers, bit for bit.

use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

use fmi_import::{
    DoStepOutcome, FmiVersion, Fmu, Instance, InstanceOptions, ModelDescription, StepEnd, Value,
    VarType, Variable,
};
use fmu_export::{FmiError, InProcess, Model};

/// Why a component refused a call.
#[derive(Debug, thiserror::Error)]
pub enum ComponentError {
    /// A loaded FMU (its own log message included).
    #[error(transparent)]
    Fmu(#[from] fmi_import::Error),
    /// An in-process model or the export layer's checks.
    #[error("{instance}: {source}")]
    Model { instance: String, source: FmiError },
    /// An in-process model's description (its table or the XML made of it).
    #[error("in-process model {model}: {message}")]
    Description { model: String, message: String },
    /// A component of another kind (a test double, a model of the caller's)
    /// that failed, with its reason.
    #[error("{instance}: {message}")]
    Failed { instance: String, message: String },
    /// A value of a type the component does not have.
    #[error("{instance}: variable \"{variable}\": {message}")]
    Value {
        instance: String,
        variable: String,
        message: String,
    },
}

/// One instance in a running system.
pub trait Component {
    /// The instance name.
    fn name(&self) -> &str;
    fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ComponentError>;
    fn exit_initialization_mode(&mut self) -> Result<(), ComponentError>;
    /// One communication step from `t` to `t + h`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<DoStepOutcome, ComponentError>;
    fn terminate(&mut self) -> Result<(), ComponentError>;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ComponentError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ComponentError>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ComponentError>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ComponentError>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ComponentError>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ComponentError>;

    /// Saves the current state for a rollback ([`Component::restore_state`]);
    /// `None` when the component cannot save its state.
    fn save_state(&mut self) -> Result<Option<fmi_import::FmuState>, ComponentError> {
        Ok(None)
    }
    /// Returns to a state [`Component::save_state`] gave, and frees it.
    fn restore_state(&mut self, state: fmi_import::FmuState) -> Result<(), ComponentError> {
        self.free_state(state)
    }
    /// Frees a saved state that is no longer needed.
    fn free_state(&mut self, _state: fmi_import::FmuState) -> Result<(), ComponentError> {
        Ok(())
    }

    /// Reads one variable of any type the component has. The default covers
    /// FMI 2.0's Real, Integer, Enumeration and Boolean.
    fn get_value(&mut self, var: &Variable) -> Result<Value, ComponentError> {
        let vr = [var.value_reference];
        Ok(match var.var_type {
            VarType::Float64 => {
                let mut v = [0.0];
                self.get_real(&vr, &mut v)?;
                Value::Real(v[0])
            }
            VarType::Int32 | VarType::Enumeration => {
                let mut v = [0];
                self.get_integer(&vr, &mut v)?;
                Value::Integer(i64::from(v[0]))
            }
            VarType::Boolean => {
                let mut v = [false];
                self.get_boolean(&vr, &mut v)?;
                Value::Boolean(v[0])
            }
            other => return Err(self.value_error(var, other, None)),
        })
    }

    /// As [`Component::get_value`], into `out`, reusing what it holds
    /// (a string's capacity) where the component can.
    fn get_value_into(&mut self, var: &Variable, out: &mut Value) -> Result<(), ComponentError> {
        *out = self.get_value(var)?;
        Ok(())
    }

    /// Reads all `len` elements of an FMI 3 array variable as a
    /// [`Value::Array`]; components without arrays refuse.
    fn get_array(&mut self, var: &Variable, _len: usize) -> Result<Value, ComponentError> {
        Err(self.value_error(var, var.var_type, None))
    }

    /// FMI 3 Configuration Mode, in which structural parameters are set;
    /// components without structural parameters refuse.
    fn enter_configuration_mode(&mut self) -> Result<(), ComponentError> {
        Err(ComponentError::Value {
            instance: self.name().to_string(),
            variable: String::new(),
            message: "has no configuration mode (no FMI 3 structural parameters)".into(),
        })
    }
    fn exit_configuration_mode(&mut self) -> Result<(), ComponentError> {
        self.enter_configuration_mode()
    }

    /// Writes one variable; the value must fit its type (an integer into a
    /// Real, 0 or 1 into a Boolean are accepted, as `fmi_import` does).
    fn set_value(&mut self, var: &Variable, value: &Value) -> Result<(), ComponentError> {
        let vr = [var.value_reference];
        match (var.var_type, value) {
            (VarType::Float64, Value::Real(x)) => self.set_real(&vr, &[*x]),
            (VarType::Float64, Value::Integer(i)) => self.set_real(&vr, &[*i as f64]),
            (VarType::Boolean, Value::Boolean(b)) => self.set_boolean(&vr, &[*b]),
            (VarType::Boolean, Value::Integer(i @ (0 | 1))) => self.set_boolean(&vr, &[*i == 1]),
            (VarType::Int32 | VarType::Enumeration, Value::Integer(i)) => match i32::try_from(*i) {
                Ok(i) => self.set_integer(&vr, &[i]),
                Err(_) => Err(self.value_error(var, var.var_type, Some(value))),
            },
            (t, _) => Err(self.value_error(var, t, Some(value))),
        }
    }

    #[doc(hidden)]
    fn value_error(&self, var: &Variable, t: VarType, value: Option<&Value>) -> ComponentError {
        ComponentError::Value {
            instance: self.name().to_string(),
            variable: var.name.clone(),
            message: match value {
                Some(v) => format!("type {t:?} cannot take the value {v:?}"),
                None => format!("type {t:?} is not supported"),
            },
        }
    }
}

/// What a component is an instance of: an FMU, or a model in this program.
pub trait ComponentModel: fmt::Debug {
    /// Variables, capabilities and default experiment, as an FMU declares them.
    fn model_description(&self) -> &ModelDescription;
    /// Where it comes from, for messages: the FMU file, or `in-process:<model>`.
    fn location(&self) -> &Path;
    fn instantiate(
        &self,
        instance_name: &str,
        options: &InstanceOptions,
    ) -> Result<AnyComponent, ComponentError>;
    /// The loaded FMU, when it is one (for its binary and archive details).
    fn fmu(&self) -> Option<&Fmu> {
        None
    }
    fn version(&self) -> FmiVersion {
        self.model_description().fmi_version
    }
}

impl ComponentModel for Fmu {
    fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }
    fn location(&self) -> &Path {
        &self.path
    }
    fn instantiate(
        &self,
        instance_name: &str,
        options: &InstanceOptions,
    ) -> Result<AnyComponent, ComponentError> {
        Ok(AnyComponent::Fmu(Fmu::instantiate(
            self,
            instance_name,
            options,
        )?))
    }
    fn fmu(&self) -> Option<&Fmu> {
        Some(self)
    }
}

impl Component for Instance {
    fn name(&self) -> &str {
        Instance::name(self)
    }
    fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ComponentError> {
        Ok(Instance::enter_initialization_mode(
            self, tolerance, start_time, stop_time,
        )?)
    }
    fn exit_initialization_mode(&mut self) -> Result<(), ComponentError> {
        Ok(Instance::exit_initialization_mode(self)?)
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<DoStepOutcome, ComponentError> {
        Ok(Instance::do_step(self, t, h)?)
    }
    fn terminate(&mut self) -> Result<(), ComponentError> {
        Ok(Instance::terminate(self)?)
    }
    #[inline]
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ComponentError> {
        Ok(Instance::get_real(self, vrs, out)?)
    }
    #[inline]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ComponentError> {
        Ok(Instance::set_real(self, vrs, values)?)
    }
    #[inline]
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ComponentError> {
        Ok(Instance::get_integer(self, vrs, out)?)
    }
    #[inline]
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ComponentError> {
        Ok(Instance::set_integer(self, vrs, values)?)
    }
    #[inline]
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ComponentError> {
        Ok(Instance::get_boolean(self, vrs, out)?)
    }
    #[inline]
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ComponentError> {
        Ok(Instance::set_boolean(self, vrs, values)?)
    }
    fn save_state(&mut self) -> Result<Option<fmi_import::FmuState>, ComponentError> {
        if !self.can_get_set_state() {
            return Ok(None);
        }
        Ok(Some(self.get_fmu_state()?))
    }
    fn restore_state(&mut self, state: fmi_import::FmuState) -> Result<(), ComponentError> {
        let set = self.set_fmu_state(&state);
        self.free_fmu_state(state)?;
        Ok(set?)
    }
    fn free_state(&mut self, state: fmi_import::FmuState) -> Result<(), ComponentError> {
        Ok(self.free_fmu_state(state)?)
    }
    // Every FMI 2.0 / 3.0 type, strings included.
    fn get_value(&mut self, var: &Variable) -> Result<Value, ComponentError> {
        Ok(Instance::get_value(self, var)?)
    }
    fn set_value(&mut self, var: &Variable, value: &Value) -> Result<(), ComponentError> {
        Ok(Instance::set_value(self, var, value)?)
    }
    fn get_value_into(&mut self, var: &Variable, out: &mut Value) -> Result<(), ComponentError> {
        Ok(Instance::get_value_into(self, var, out)?)
    }
    fn get_array(&mut self, var: &Variable, len: usize) -> Result<Value, ComponentError> {
        Ok(Instance::get_array(self, var, len)?)
    }
    fn enter_configuration_mode(&mut self) -> Result<(), ComponentError> {
        Ok(Instance::enter_configuration_mode(self)?)
    }
    fn exit_configuration_mode(&mut self) -> Result<(), ComponentError> {
        Ok(Instance::exit_configuration_mode(self)?)
    }
}

/// An instance of either kind, as the master holds it. A loaded FMU is
/// called directly: the match below is inlined into the master's loops, so
/// the FMU's C functions are one indirect call away (through its function
/// table), as with a plain loop over `fmi_import`. An in-process model goes
/// through one virtual call to its generic instance; its calls run a whole
/// Rust model step, beside which that call does not count.
pub enum AnyComponent {
    Fmu(Instance),
    InProcess(Box<dyn Component>),
}

macro_rules! delegate {
    ($self:ident, $c:ident => $call:expr) => {
        match $self {
            AnyComponent::Fmu($c) => $call,
            AnyComponent::InProcess(b) => {
                let $c = &mut **b;
                $call
            }
        }
    };
}

impl Component for AnyComponent {
    #[inline]
    fn name(&self) -> &str {
        match self {
            AnyComponent::Fmu(c) => Component::name(c),
            AnyComponent::InProcess(c) => c.name(),
        }
    }
    #[inline]
    fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ComponentError> {
        delegate!(self, c => Component::enter_initialization_mode(c, tolerance, start_time, stop_time))
    }
    #[inline]
    fn exit_initialization_mode(&mut self) -> Result<(), ComponentError> {
        delegate!(self, c => Component::exit_initialization_mode(c))
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<DoStepOutcome, ComponentError> {
        delegate!(self, c => Component::do_step(c, t, h))
    }
    #[inline]
    fn terminate(&mut self) -> Result<(), ComponentError> {
        delegate!(self, c => Component::terminate(c))
    }
    #[inline]
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ComponentError> {
        delegate!(self, c => Component::get_real(c, vrs, out))
    }
    #[inline]
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ComponentError> {
        delegate!(self, c => Component::set_real(c, vrs, values))
    }
    #[inline]
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ComponentError> {
        delegate!(self, c => Component::get_integer(c, vrs, out))
    }
    #[inline]
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ComponentError> {
        delegate!(self, c => Component::set_integer(c, vrs, values))
    }
    #[inline]
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ComponentError> {
        delegate!(self, c => Component::get_boolean(c, vrs, out))
    }
    #[inline]
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ComponentError> {
        delegate!(self, c => Component::set_boolean(c, vrs, values))
    }
    fn save_state(&mut self) -> Result<Option<fmi_import::FmuState>, ComponentError> {
        delegate!(self, c => Component::save_state(c))
    }
    fn restore_state(&mut self, state: fmi_import::FmuState) -> Result<(), ComponentError> {
        delegate!(self, c => Component::restore_state(c, state))
    }
    fn free_state(&mut self, state: fmi_import::FmuState) -> Result<(), ComponentError> {
        delegate!(self, c => Component::free_state(c, state))
    }
    fn get_value(&mut self, var: &Variable) -> Result<Value, ComponentError> {
        delegate!(self, c => Component::get_value(c, var))
    }
    fn set_value(&mut self, var: &Variable, value: &Value) -> Result<(), ComponentError> {
        delegate!(self, c => Component::set_value(c, var, value))
    }
    fn get_value_into(&mut self, var: &Variable, out: &mut Value) -> Result<(), ComponentError> {
        delegate!(self, c => Component::get_value_into(c, var, out))
    }
    fn get_array(&mut self, var: &Variable, len: usize) -> Result<Value, ComponentError> {
        delegate!(self, c => Component::get_array(c, var, len))
    }
    fn enter_configuration_mode(&mut self) -> Result<(), ComponentError> {
        delegate!(self, c => Component::enter_configuration_mode(c))
    }
    fn exit_configuration_mode(&mut self) -> Result<(), ComponentError> {
        delegate!(self, c => Component::exit_configuration_mode(c))
    }
}

/// A model linked into this program, described by the FMI 2.0
/// modelDescription its FMU carries (generated from the same table).
pub struct InProcessModel<M> {
    description: ModelDescription,
    location: PathBuf,
    model: PhantomData<fn() -> M>,
}

impl<M> fmt::Debug for InProcessModel<M> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("InProcessModel")
            .field("location", &self.location)
            .finish()
    }
}

impl<M: Model> InProcessModel<M> {
    pub fn new() -> Result<Self, ComponentError> {
        let table = M::description();
        let name = table.info.model_name.to_string();
        let err = |message: String| ComponentError::Description {
            model: name.clone(),
            message,
        };
        let location = PathBuf::from(format!("in-process:{name}"));
        let xml = table.fmi2_xml().map_err(|e| err(e.to_string()))?;
        let description =
            ModelDescription::parse(&xml, &location).map_err(|e| err(e.to_string()))?;
        Ok(InProcessModel {
            description,
            location,
            model: PhantomData,
        })
    }
}

impl<M: Model> ComponentModel for InProcessModel<M> {
    fn model_description(&self) -> &ModelDescription {
        &self.description
    }
    fn location(&self) -> &Path {
        &self.location
    }
    fn instantiate(
        &self,
        instance_name: &str,
        _options: &InstanceOptions,
    ) -> Result<AnyComponent, ComponentError> {
        let instance =
            InProcess::<M>::new(instance_name).map_err(|e| ComponentError::Description {
                model: self.description.model_name.clone(),
                message: e.to_string(),
            })?;
        Ok(AnyComponent::InProcess(Box::new(InProcessComponent {
            name: instance_name.to_string(),
            instance,
            time: 0.0,
        })))
    }
}

/// An instance of an in-process model.
struct InProcessComponent<M: Model> {
    name: String,
    instance: InProcess<M>,
    /// Where the last step ended (the FMU's `lastSuccessfulTime`).
    time: f64,
}

impl<M: Model> InProcessComponent<M> {
    fn err(&self) -> impl Fn(FmiError) -> ComponentError + '_ {
        |source| ComponentError::Model {
            instance: self.name.clone(),
            source,
        }
    }
}

impl<M: Model> Component for InProcessComponent<M> {
    fn name(&self) -> &str {
        &self.name
    }
    fn enter_initialization_mode(
        &mut self,
        _tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), ComponentError> {
        self.time = start_time;
        let r = self
            .instance
            .enter_initialization_mode(start_time, stop_time);
        r.map_err(self.err())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), ComponentError> {
        let r = self.instance.exit_initialization_mode();
        r.map_err(self.err())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<DoStepOutcome, ComponentError> {
        let r = self.instance.do_step(t, h);
        r.map_err(self.err())?;
        self.time = t + h;
        Ok(DoStepOutcome {
            end: StepEnd::Completed,
            last_successful_time: self.time,
            event_handling_needed: false,
        })
    }
    fn terminate(&mut self) -> Result<(), ComponentError> {
        let r = self.instance.terminate();
        r.map_err(self.err())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), ComponentError> {
        let r = self.instance.get_real(vrs, out);
        r.map_err(self.err())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), ComponentError> {
        let r = self.instance.set_real(vrs, values);
        r.map_err(self.err())
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), ComponentError> {
        let r = self.instance.get_integer(vrs, out);
        r.map_err(self.err())
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), ComponentError> {
        let r = self.instance.set_integer(vrs, values);
        r.map_err(self.err())
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), ComponentError> {
        let r = self.instance.get_boolean(vrs, out);
        r.map_err(self.err())
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), ComponentError> {
        let r = self.instance.set_boolean(vrs, values);
        r.map_err(self.err())
    }
}
