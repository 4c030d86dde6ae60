//! Signal slots and exchange lanes: where the master keeps every published
//! value by type, and the per-component arrays it gets and sets them through.

use fmi_import::{FmiVersion, Value, VarType};

use crate::component::ComponentError;
use crate::results::Cell;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
    Real,
    Int,
    Bool,
    Other,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Slot {
    pub(super) kind: Kind,
    pub(super) index: usize,
}

pub(super) fn kind_of(t: VarType, version: FmiVersion) -> Kind {
    match t {
        VarType::Float64 => Kind::Real,
        VarType::Int32 => Kind::Int,
        VarType::Enumeration if version == FmiVersion::V2 => Kind::Int,
        VarType::Boolean => Kind::Bool,
        _ => Kind::Other,
    }
}

#[derive(Default)]
pub(super) struct Signals {
    pub(super) real: Vec<f64>,
    pub(super) int: Vec<i32>,
    pub(super) boolean: Vec<bool>,
    pub(super) other: Vec<Value>,
}

impl Signals {
    /// `len` consecutive slots (an array's elements); the first is returned.
    pub(super) fn alloc_n(&mut self, kind: Kind, len: usize) -> Slot {
        let first = self.alloc(kind);
        for _ in 1..len {
            self.alloc(kind);
        }
        first
    }

    pub(super) fn alloc(&mut self, kind: Kind) -> Slot {
        let index = match kind {
            Kind::Real => {
                self.real.push(0.0);
                self.real.len() - 1
            }
            Kind::Int => {
                self.int.push(0);
                self.int.len() - 1
            }
            Kind::Bool => {
                self.boolean.push(false);
                self.boolean.len() - 1
            }
            Kind::Other => {
                self.other.push(Value::Real(0.0));
                self.other.len() - 1
            }
        };
        Slot { kind, index }
    }

    #[inline]
    pub(super) fn cell(&self, s: Slot) -> Cell {
        match s.kind {
            Kind::Real => Cell::Real(self.real[s.index]),
            Kind::Int => Cell::Int(self.int[s.index].into()),
            Kind::Bool => Cell::Bool(self.boolean[s.index]),
            Kind::Other => match &self.other[s.index] {
                Value::Real(x) => Cell::Real(*x),
                Value::Float32(x) => Cell::Float32(*x),
                Value::Integer(i) => Cell::Int(*i),
                Value::UInt(u) => Cell::UInt(*u),
                Value::Boolean(b) => Cell::Bool(*b),
                Value::String(t) => Cell::String(t.clone()),
                Value::Binary(b) => Cell::Binary(b.clone()),
                // Slots hold elements: an array is spread over its slots.
                Value::Array(_) => Cell::Real(f64::NAN),
            },
        }
    }

    /// Slot `s` into `cell`, reusing a string's or binary's buffer the
    /// cell already has (recording allocates nothing per row).
    #[inline]
    pub(super) fn cell_into(&self, s: Slot, cell: &mut Cell) {
        if s.kind == Kind::Other {
            match (&self.other[s.index], &mut *cell) {
                (Value::String(t), Cell::String(c)) => return c.clone_from(t),
                (Value::Binary(b), Cell::Binary(c)) => return c.clone_from(b),
                _ => {}
            }
        }
        *cell = self.cell(s);
    }

    pub(super) fn value(&self, s: Slot) -> Value {
        match s.kind {
            Kind::Real => Value::Real(self.real[s.index]),
            Kind::Int => Value::Integer(self.int[s.index].into()),
            Kind::Bool => Value::Boolean(self.boolean[s.index]),
            Kind::Other => self.other[s.index].clone(),
        }
    }
}

/// Value references and slots for one direction and type of exchange.
#[derive(Default)]
pub(super) struct Lane<T> {
    pub(super) vrs: Vec<u32>,
    pub(super) slots: Vec<usize>,
    pub(super) buf: Vec<T>,
}

impl<T: Copy> Lane<T> {
    /// Reads the lane's outputs with `get` into their slots of `signals`.
    pub(super) fn publish(
        &mut self,
        signals: &mut [T],
        get: impl FnOnce(&[u32], &mut [T]) -> std::result::Result<(), ComponentError>,
    ) -> std::result::Result<(), ComponentError> {
        if self.vrs.is_empty() {
            return Ok(());
        }
        get(&self.vrs, &mut self.buf)?;
        for (v, &s) in self.buf.iter().zip(&self.slots) {
            signals[s] = *v;
        }
        Ok(())
    }

    /// Sets the lane's inputs with `set` from their slots of `signals`, each
    /// value passed through `convert(k, value)` for the lane's k-th input.
    pub(super) fn apply(
        &mut self,
        signals: &[T],
        convert: impl Fn(usize, T) -> T,
        set: impl FnOnce(&[u32], &[T]) -> std::result::Result<(), ComponentError>,
    ) -> std::result::Result<(), ComponentError> {
        if self.vrs.is_empty() {
            return Ok(());
        }
        for (k, (b, &s)) in self.buf.iter_mut().zip(&self.slots).enumerate() {
            *b = convert(k, signals[s]);
        }
        set(&self.vrs, &self.buf)
    }
}
