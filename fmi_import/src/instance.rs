//! One API over FMI 2 and FMI 3 instances.

use crate::error::{Error, Result};
use crate::fmi2::{FmuState2, Instance2};
use crate::fmi3::{FmuState3, Instance3};
use crate::model_description::{FmiVersion, VarType, Variable};
use crate::DoStepOutcome;

/// A variable's value, whatever its type. Integers of every width travel as
/// i64 (u64 values above i64::MAX are not representable and are refused).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

impl Value {
    /// Parses text (a start value, a `--set` argument) as a value of type `t`.
    pub fn parse(t: VarType, text: &str) -> Option<Value> {
        let s = text.trim();
        if t.is_real() {
            match s {
                "INF" | "inf" => Some(Value::Real(f64::INFINITY)),
                "-INF" | "-inf" => Some(Value::Real(f64::NEG_INFINITY)),
                _ => s.parse().ok().map(Value::Real),
            }
        } else if t.is_integer() {
            s.parse().ok().map(Value::Integer)
        } else if t == VarType::Boolean {
            match s {
                "true" | "1" => Some(Value::Boolean(true)),
                "false" | "0" => Some(Value::Boolean(false)),
                _ => None,
            }
        } else if t == VarType::String {
            Some(Value::String(text.to_string()))
        } else {
            None
        }
    }

    /// The value as f64 (booleans as 0/1), `None` for strings.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Real(x) => Some(*x),
            Value::Integer(i) => Some(*i as f64),
            Value::Boolean(b) => Some(f64::from(u8::from(*b))),
            Value::String(_) => None,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            // Shortest representation that reads back to the same f64.
            Value::Real(x) => write!(f, "{x:?}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{}", if *b { 1 } else { 0 }),
            Value::String(s) => f.write_str(s),
        }
    }
}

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

    /// Reads one variable of any supported type.
    pub fn get_value(&mut self, var: &Variable) -> Result<Value> {
        let vr = [var.value_reference];
        let t = var.var_type;
        let name = self.name().to_string();
        let unsupported = |what: &str| Error::Usage {
            instance: name.clone(),
            function: "get",
            message: format!("variable \"{}\": type {what} is not supported", var.name),
        };
        Ok(match (self, t) {
            (s, VarType::Float64) => {
                let mut v = [0.0];
                s.get_real(&vr, &mut v)?;
                Value::Real(v[0])
            }
            (s, VarType::Boolean) => {
                let mut v = [false];
                s.get_boolean(&vr, &mut v)?;
                Value::Boolean(v[0])
            }
            (s, VarType::String) => Value::String(s.get_string(&vr)?.pop().unwrap_or_default()),
            (Instance::V2(i), VarType::Int32 | VarType::Enumeration) => {
                let mut v = [0];
                i.get_integer(&vr, &mut v)?;
                Value::Integer(i64::from(v[0]))
            }
            (Instance::V3(i), t) => {
                macro_rules! get {
                    ($f:ident, $ty:ty) => {{
                        let mut v: [$ty; 1] = [Default::default()];
                        i.$f(&vr, &mut v)?;
                        v[0]
                    }};
                }
                match t {
                    VarType::Float32 => Value::Real(f64::from(get!(get_float32, f32))),
                    VarType::Int8 => Value::Integer(get!(get_int8, i8).into()),
                    VarType::UInt8 => Value::Integer(get!(get_uint8, u8).into()),
                    VarType::Int16 => Value::Integer(get!(get_int16, i16).into()),
                    VarType::UInt16 => Value::Integer(get!(get_uint16, u16).into()),
                    VarType::Int32 => Value::Integer(get!(get_int32, i32).into()),
                    VarType::UInt32 => Value::Integer(get!(get_uint32, u32).into()),
                    VarType::Int64 | VarType::Enumeration => Value::Integer(get!(get_int64, i64)),
                    VarType::UInt64 => {
                        let u = get!(get_uint64, u64);
                        Value::Integer(
                            i64::try_from(u).map_err(|_| unsupported("UInt64 above i64::MAX"))?,
                        )
                    }
                    other => return Err(unsupported(other.xml_name(FmiVersion::V3))),
                }
            }
            (_, other) => return Err(unsupported(other.xml_name(FmiVersion::V2))),
        })
    }

    /// Writes one variable of any supported type; the value must fit the type.
    pub fn set_value(&mut self, var: &Variable, value: &Value) -> Result<()> {
        let vr = [var.value_reference];
        let name = self.name().to_string();
        let mismatch = || Error::Usage {
            instance: name.clone(),
            function: "set",
            message: format!(
                "variable \"{}\" of type {:?} cannot take the value {value:?}",
                var.name, var.var_type
            ),
        };
        let int = |lo: i128, hi: i128| -> Result<i64> {
            match value {
                Value::Integer(i) if (*i as i128) >= lo && (*i as i128) <= hi => Ok(*i),
                _ => Err(mismatch()),
            }
        };
        match (self, var.var_type) {
            (s, VarType::Float64) => match value {
                Value::Real(x) => s.set_real(&vr, &[*x]),
                Value::Integer(i) => s.set_real(&vr, &[*i as f64]),
                _ => Err(mismatch()),
            },
            (s, VarType::Boolean) => match value {
                Value::Boolean(b) => s.set_boolean(&vr, &[*b]),
                Value::Integer(i @ (0 | 1)) => s.set_boolean(&vr, &[*i == 1]),
                _ => Err(mismatch()),
            },
            (s, VarType::String) => match value {
                Value::String(t) => s.set_string(&vr, &[t.as_str()]),
                _ => Err(mismatch()),
            },
            (Instance::V2(i), VarType::Int32 | VarType::Enumeration) => {
                i.set_integer(&vr, &[int(i32::MIN.into(), i32::MAX.into())? as i32])
            }
            (Instance::V3(i), t) => match t {
                VarType::Float32 => match value {
                    Value::Real(x) => i.set_float32(&vr, &[*x as f32]),
                    Value::Integer(n) => i.set_float32(&vr, &[*n as f32]),
                    _ => Err(mismatch()),
                },
                VarType::Int8 => i.set_int8(&vr, &[int(i8::MIN.into(), i8::MAX.into())? as i8]),
                VarType::UInt8 => i.set_uint8(&vr, &[int(0, u8::MAX.into())? as u8]),
                VarType::Int16 => {
                    i.set_int16(&vr, &[int(i16::MIN.into(), i16::MAX.into())? as i16])
                }
                VarType::UInt16 => i.set_uint16(&vr, &[int(0, u16::MAX.into())? as u16]),
                VarType::Int32 => {
                    i.set_int32(&vr, &[int(i32::MIN.into(), i32::MAX.into())? as i32])
                }
                VarType::UInt32 => i.set_uint32(&vr, &[int(0, u32::MAX.into())? as u32]),
                VarType::Int64 | VarType::Enumeration => {
                    i.set_int64(&vr, &[int(i64::MIN.into(), i64::MAX.into())?])
                }
                VarType::UInt64 => i.set_uint64(&vr, &[int(0, i64::MAX.into())? as u64]),
                _ => Err(mismatch()),
            },
            _ => Err(mismatch()),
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
