//! One API over FMI 2 and FMI 3 instances.

use crate::error::{Error, Result};
use crate::fmi2::{FmuState2, Instance2};
use crate::fmi3::{FmuState3, Instance3};
use crate::model_description::{FmiVersion, VarType, Variable};
use crate::value::{integer_range, Value};
use crate::DoStepOutcome;

/// A saved FMU state.
#[derive(Debug)]
pub enum FmuState {
    V2(FmuState2),
    V3(FmuState3),
}

/// A Co-Simulation instance of an FMI 2 or FMI 3 FMU. Dropping it terminates
/// (when initialised and not yet terminated) and frees it.
pub enum Instance {
    V2(Instance2),
    V3(Instance3),
}

macro_rules! both {
    ($self:ident, $i:ident => $e:expr) => {
        match $self {
            Instance::V2($i) => $e,
            Instance::V3($i) => $e,
        }
    };
}

impl Instance {
    pub fn version(&self) -> FmiVersion {
        match self {
            Instance::V2(_) => FmiVersion::V2,
            Instance::V3(_) => FmiVersion::V3,
        }
    }

    pub fn name(&self) -> &str {
        both!(self, i => i.name())
    }

    pub fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        both!(self, i => i.set_debug_logging(on))
    }

    /// FMI 2: fmi2SetupExperiment then fmi2EnterInitializationMode; FMI 3:
    /// fmi3EnterInitializationMode with the same arguments.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        match self {
            Instance::V2(i) => {
                i.setup_experiment(tolerance, start, stop)?;
                i.enter_initialization_mode()
            }
            Instance::V3(i) => i.enter_initialization_mode(tolerance, start, stop),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        both!(self, i => i.exit_initialization_mode())
    }

    pub fn terminate(&mut self) -> Result<()> {
        both!(self, i => i.terminate())
    }

    pub fn reset(&mut self) -> Result<()> {
        both!(self, i => i.reset())
    }

    /// FMI 2 Real / FMI 3 Float64.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        match self {
            Instance::V2(i) => i.get_real(vrs, values),
            Instance::V3(i) => i.get_float64(vrs, values),
        }
    }

    /// FMI 2 Real / FMI 3 Float64.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        match self {
            Instance::V2(i) => i.set_real(vrs, values),
            Instance::V3(i) => i.set_float64(vrs, values),
        }
    }

    /// FMI 2 Integer / FMI 3 Int32.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        match self {
            Instance::V2(i) => i.get_integer(vrs, values),
            Instance::V3(i) => i.get_int32(vrs, values),
        }
    }

    /// FMI 2 Integer / FMI 3 Int32.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        match self {
            Instance::V2(i) => i.set_integer(vrs, values),
            Instance::V3(i) => i.set_int32(vrs, values),
        }
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<()> {
        both!(self, i => i.get_boolean(vrs, values))
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        both!(self, i => i.set_boolean(vrs, values))
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        both!(self, i => i.get_string(vrs))
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        both!(self, i => i.set_string(vrs, values))
    }

    /// Reads one scalar variable of any type (Clocks excepted), in its
    /// type's own representation ([`Value`]). An array variable is read
    /// with [`Instance::get_array`].
    pub fn get_value(&mut self, var: &Variable) -> Result<Value> {
        if var.is_array {
            return Err(self.value_usage(
                "get",
                var,
                "is an array; it is read with get_array and its element count".into(),
            ));
        }
        self.read(var, 1, false)
    }

    /// As [`Instance::get_value`], into `out`: a String or Binary scalar
    /// reuses the capacity `out` already has, so reading one every step
    /// allocates nothing once its buffer is large enough.
    pub fn get_value_into(&mut self, var: &Variable, out: &mut Value) -> Result<()> {
        match (var.var_type, var.is_array, &mut *self) {
            (VarType::String, false, inst) => {
                if !matches!(out, Value::String(_)) {
                    *out = Value::String(String::new());
                }
                let Value::String(text) = out else {
                    unreachable!("made a String above")
                };
                both!(inst, i => i.get_string_into(var.value_reference, text))
            }
            (VarType::Binary, false, Instance::V3(i)) => {
                if !matches!(out, Value::Binary(_)) {
                    *out = Value::Binary(Vec::new());
                }
                let Value::Binary(bytes) = out else {
                    unreachable!("made a Binary above")
                };
                i.get_binary_into(var.value_reference, bytes)
            }
            _ => {
                *out = self.get_value(var)?;
                Ok(())
            }
        }
    }

    /// Reads all `len` elements (the product of its dimensions) of an FMI 3
    /// array variable, row-major, as a [`Value::Array`].
    pub fn get_array(&mut self, var: &Variable, len: usize) -> Result<Value> {
        self.read(var, len, true)
    }

    fn value_usage(&self, function: &'static str, var: &Variable, message: String) -> Error {
        Error::Usage {
            instance: self.name().to_string(),
            function,
            message: format!("variable \"{}\" ({:?}): {message}", var.name, var.var_type),
        }
    }

    /// `len` values of `var` (one get call): a scalar when `!array`.
    fn read(&mut self, var: &Variable, len: usize, array: bool) -> Result<Value> {
        let vr = [var.value_reference];
        // A scalar is read into a local (no allocation per call), an array
        // into a vector of its length.
        macro_rules! read {
            ($inst:expr, $f:ident, $ty:ty, $wrap:expr) => {{
                if array {
                    let mut v: Vec<$ty> = vec![Default::default(); len];
                    $inst.$f(&vr, &mut v)?;
                    Value::Array(v.into_iter().map($wrap).collect())
                } else {
                    let mut v: [$ty; 1] = [Default::default()];
                    $inst.$f(&vr, &mut v)?;
                    $wrap(v[0])
                }
            }};
        }
        let strings = |v: Vec<String>| {
            if array {
                Value::Array(v.into_iter().map(Value::String).collect())
            } else {
                Value::String(v.into_iter().next().unwrap_or_default())
            }
        };
        Ok(match (&mut *self, var.var_type) {
            (Instance::V2(i), VarType::Float64) => read!(i, get_real, f64, Value::Real),
            (Instance::V2(i), VarType::Int32 | VarType::Enumeration) => {
                read!(i, get_integer, i32, |x: i32| Value::Integer(x.into()))
            }
            (Instance::V2(i), VarType::Boolean) => read!(i, get_boolean, bool, Value::Boolean),
            (Instance::V2(i), VarType::String) => strings(i.get_string(&vr)?),
            (Instance::V3(i), t) => match t {
                VarType::Float64 => read!(i, get_float64, f64, Value::Real),
                VarType::Float32 => read!(i, get_float32, f32, Value::Float32),
                VarType::Int8 => read!(i, get_int8, i8, |x: i8| Value::Integer(x.into())),
                VarType::UInt8 => read!(i, get_uint8, u8, |x: u8| Value::UInt(x.into())),
                VarType::Int16 => read!(i, get_int16, i16, |x: i16| Value::Integer(x.into())),
                VarType::UInt16 => read!(i, get_uint16, u16, |x: u16| Value::UInt(x.into())),
                VarType::Int32 => read!(i, get_int32, i32, |x: i32| Value::Integer(x.into())),
                VarType::UInt32 => read!(i, get_uint32, u32, |x: u32| Value::UInt(x.into())),
                VarType::Int64 | VarType::Enumeration => {
                    read!(i, get_int64, i64, Value::Integer)
                }
                VarType::UInt64 => read!(i, get_uint64, u64, Value::UInt),
                VarType::Boolean => read!(i, get_boolean, bool, Value::Boolean),
                VarType::String => strings(i.get_strings(&vr, len)?),
                VarType::Binary => {
                    let v = i.get_binary(&vr, len)?;
                    if array {
                        Value::Array(v.into_iter().map(Value::Binary).collect())
                    } else {
                        Value::Binary(v.into_iter().next().unwrap_or_default())
                    }
                }
                VarType::Clock => {
                    return Err(self.value_usage(
                        "get",
                        var,
                        "Clocks are not read: clocked (scheduled and event) co-simulation is not supported".into(),
                    ))
                }
            },
            (s, t) => {
                return Err(s.value_usage(
                    "get",
                    var,
                    format!("type {} is not an FMI 2.0 type", t.xml_name(FmiVersion::V3)),
                ))
            }
        })
    }

    /// Writes one variable of any type (Clocks excepted): a scalar value to a
    /// scalar, a [`Value::Array`] of every element to an array variable. Each
    /// value must fit the type: an integer into a float, 0 or 1 into a
    /// Boolean, integers only within the type's range (checked before the
    /// FMU is called).
    pub fn set_value(&mut self, var: &Variable, value: &Value) -> Result<()> {
        let vr = [var.value_reference];
        let t = var.var_type;
        let elements: &[Value] = match (value, var.is_array) {
            (Value::Array(items), true) => items,
            (Value::Array(items), false) => {
                return Err(self.value_usage(
                    "set",
                    var,
                    format!(
                        "is a scalar and cannot take an array of {} elements",
                        items.len()
                    ),
                ))
            }
            (v, true) => {
                return Err(self.value_usage(
                    "set",
                    var,
                    format!("is an array and cannot take the scalar {v}"),
                ))
            }
            (v, false) => std::slice::from_ref(v),
        };
        let bad = |s: &Instance, v: &Value| {
            s.value_usage("set", var, format!("cannot take the value {v:?}"))
        };
        // Each element converted to the Rust type of the call; a scalar
        // goes through a one-element local (no allocation per call).
        macro_rules! write {
            ($inst:expr, $f:ident, $ty:ty, $conv:expr) => {{
                let conv = $conv;
                if let [v] = elements {
                    let x: $ty = match conv(v) {
                        Some(x) => x,
                        None => return Err(bad(self, v)),
                    };
                    $inst.$f(&vr, &[x])
                } else {
                    let mut xs: Vec<$ty> = Vec::with_capacity(elements.len());
                    for v in elements {
                        match conv(v) {
                            Some(x) => xs.push(x),
                            None => return Err(bad(self, v)),
                        }
                    }
                    $inst.$f(&vr, &xs)
                }
            }};
        }
        let f64_of = |v: &Value| match v {
            Value::Real(x) => Some(*x),
            Value::Float32(x) => Some(f64::from(*x)),
            Value::Integer(_) | Value::UInt(_) => v.as_f64(),
            _ => None,
        };
        let f32_of = |v: &Value| match v {
            Value::Float32(x) => Some(*x),
            Value::Real(x) => Some(*x as f32),
            Value::Integer(_) | Value::UInt(_) => v.as_f64().map(|x| x as f32),
            _ => None,
        };
        let bool_of = |v: &Value| match v {
            Value::Boolean(b) => Some(*b),
            Value::Integer(i @ (0 | 1)) => Some(*i == 1),
            Value::UInt(u @ (0 | 1)) => Some(*u == 1),
            _ => None,
        };
        // The integer of `v` if it lies inside type `ty`'s range.
        let int_of = |ty: VarType, v: &Value| {
            let (lo, hi) = integer_range(ty)?;
            v.as_i128().filter(|n| *n >= lo && *n <= hi)
        };
        match (&mut *self, t) {
            (Instance::V2(i), VarType::Float64) => write!(i, set_real, f64, f64_of),
            (Instance::V2(i), VarType::Int32 | VarType::Enumeration) => {
                write!(i, set_integer, i32, |v| int_of(VarType::Int32, v).map(|n| n as i32))
            }
            (Instance::V2(i), VarType::Boolean) => write!(i, set_boolean, bool, bool_of),
            (s @ Instance::V2(_), VarType::String) | (s @ Instance::V3(_), VarType::String) => {
                let mut texts = Vec::with_capacity(elements.len());
                for v in elements {
                    match v {
                        Value::String(x) => texts.push(x.as_str()),
                        other => return Err(bad(s, other)),
                    }
                }
                s.set_string(&vr, &texts)
            }
            (Instance::V3(i), t) => match t {
                VarType::Float64 => write!(i, set_float64, f64, f64_of),
                VarType::Float32 => write!(i, set_float32, f32, f32_of),
                VarType::Int8 => write!(i, set_int8, i8, |v| int_of(t, v).map(|n| n as i8)),
                VarType::UInt8 => write!(i, set_uint8, u8, |v| int_of(t, v).map(|n| n as u8)),
                VarType::Int16 => write!(i, set_int16, i16, |v| int_of(t, v).map(|n| n as i16)),
                VarType::UInt16 => {
                    write!(i, set_uint16, u16, |v| int_of(t, v).map(|n| n as u16))
                }
                VarType::Int32 => write!(i, set_int32, i32, |v| int_of(t, v).map(|n| n as i32)),
                VarType::UInt32 => {
                    write!(i, set_uint32, u32, |v| int_of(t, v).map(|n| n as u32))
                }
                VarType::Int64 | VarType::Enumeration => {
                    write!(i, set_int64, i64, |v| int_of(t, v).map(|n| n as i64))
                }
                VarType::UInt64 => {
                    write!(i, set_uint64, u64, |v| int_of(t, v).map(|n| n as u64))
                }
                VarType::Boolean => write!(i, set_boolean, bool, bool_of),
                VarType::Binary => {
                    let mut bytes = Vec::with_capacity(elements.len());
                    for v in elements {
                        match v {
                            Value::Binary(b) => bytes.push(b.as_slice()),
                            other => return Err(bad(self, other)),
                        }
                    }
                    match self {
                        Instance::V3(i) => i.set_binary(&vr, &bytes),
                        Instance::V2(_) => unreachable!("matched as FMI 3 above"),
                    }
                }
                VarType::Clock => Err(self.value_usage(
                    "set",
                    var,
                    "Clocks are not set: clocked (scheduled and event) co-simulation is not supported".into(),
                )),
                VarType::String => unreachable!("matched above"),
            },
            (s, t) => Err(s.value_usage(
                "set",
                var,
                format!("type {} is not an FMI 2.0 type", t.xml_name(FmiVersion::V3)),
            )),
        }
    }

    /// FMI 3 Configuration Mode (from Instantiated): structural parameters
    /// can be set in it. FMI 2 has none.
    pub fn enter_configuration_mode(&mut self) -> Result<()> {
        match self {
            Instance::V3(i) => i.enter_configuration_mode(),
            Instance::V2(i) => Err(Error::Usage {
                instance: i.name().into(),
                function: "enterConfigurationMode",
                message: "FMI 2.0 has no configuration mode (structural parameters are FMI 3)"
                    .into(),
            }),
        }
    }

    pub fn exit_configuration_mode(&mut self) -> Result<()> {
        match self {
            Instance::V3(i) => i.exit_configuration_mode(),
            Instance::V2(i) => Err(Error::Usage {
                instance: i.name().into(),
                function: "exitConfigurationMode",
                message: "FMI 2.0 has no configuration mode".into(),
            }),
        }
    }

    /// One communication step from `t` to `t + h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<DoStepOutcome> {
        both!(self, i => i.do_step(t, h, true))
    }

    /// One step with the `noSetFMUStatePriorToCurrentPoint` flag false (the
    /// master may roll back with [`Instance::set_fmu_state`]).
    pub fn do_step_rollback_possible(&mut self, t: f64, h: f64) -> Result<DoStepOutcome> {
        both!(self, i => i.do_step(t, h, false))
    }

    pub fn can_get_set_state(&self) -> bool {
        both!(self, i => i.can_get_set_state())
    }

    pub fn get_fmu_state(&mut self) -> Result<FmuState> {
        match self {
            Instance::V2(i) => i.get_fmu_state().map(FmuState::V2),
            Instance::V3(i) => i.get_fmu_state().map(FmuState::V3),
        }
    }

    fn other_version(&self, function: &'static str) -> Error {
        Error::Usage {
            instance: self.name().into(),
            function,
            message: "state of another FMI version".into(),
        }
    }

    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<()> {
        match (self, state) {
            (Instance::V2(i), FmuState::V2(s)) => i.set_fmu_state(s),
            (Instance::V3(i), FmuState::V3(s)) => i.set_fmu_state(s),
            (s, _) => Err(s.other_version("setFMUState")),
        }
    }

    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<()> {
        match (self, state) {
            (Instance::V2(i), FmuState::V2(s)) => i.free_fmu_state(s),
            (Instance::V3(i), FmuState::V3(s)) => i.free_fmu_state(s),
            (s, _) => Err(s.other_version("freeFMUState")),
        }
    }

    /// Whether the FMU exports the serialization functions (its
    /// modelDescription's `canSerializeFMUstate` says whether they work).
    pub fn can_serialize_state(&self) -> bool {
        both!(self, i => i.can_serialize_state())
    }

    /// The bytes of `state` (SerializedFMUstateSize + SerializeFMUstate),
    /// to keep it beyond the process or hand it to another instance.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        match (self, state) {
            (Instance::V2(i), FmuState::V2(s)) => i.serialize_fmu_state(s),
            (Instance::V3(i), FmuState::V3(s)) => i.serialize_fmu_state(s),
            (s, _) => Err(s.other_version("serializeFMUState")),
        }
    }

    /// A new state of this instance from serialized bytes
    /// (DeSerializeFMUstate); apply it with [`Instance::set_fmu_state`]. The
    /// FMU checks the bytes; a refusal is an error with the FMU's message.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        match self {
            Instance::V2(i) => i.deserialize_fmu_state(bytes).map(FmuState::V2),
            Instance::V3(i) => i.deserialize_fmu_state(bytes).map(FmuState::V3),
        }
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name())
            .field("version", &self.version())
            .finish()
    }
}
