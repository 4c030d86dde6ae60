//! The typed value store of one instance: every variable's current value,
//! indexed by value reference. The C API writes inputs and parameters into
//! it and reads outputs from it; the model reads and writes it through the
//! value-reference constants of its table. It is sized once at instantiation.

use model_description::{FmuDescription, Start, VarType, TIME_VALUE_REFERENCE};

use crate::error::StateError;
use crate::state_fields::StateFields;

/// Values of one instance. Slots whose value reference belongs to another
/// type (or to no variable) are unused; value references are small and dense.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    real: Vec<f64>,
    integer: Vec<i32>,
    boolean: Vec<bool>,
}

impl Values {
    /// Start values of every variable (outputs 0 / false until computed).
    pub fn from_description(fmu: &FmuDescription) -> Self {
        let len = fmu
            .variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(1)
            .max(1);
        let mut values = Values {
            real: vec![0.0; len],
            integer: vec![0; len],
            boolean: vec![false; len],
        };
        for v in &fmu.variables {
            let i = v.value_reference as usize;
            match (v.var_type, v.start) {
                (VarType::Real, Some(Start::Real(x))) => values.real[i] = x,
                (VarType::Integer, Some(Start::Integer(x))) => values.integer[i] = x,
                (VarType::Boolean, Some(Start::Boolean(x))) => values.boolean[i] = x,
                _ => {}
            }
        }
        values
    }

    /// Copy every value of `other` (same table) without allocating.
    pub fn copy_from(&mut self, other: &Values) {
        self.real.copy_from_slice(&other.real);
        self.integer.copy_from_slice(&other.integer);
        self.boolean.copy_from_slice(&other.boolean);
    }

    /// Every slot, for a serialized FMU state (the lengths are the table's,
    /// and enter the layout hash).
    pub(crate) fn state_fields(&mut self, f: &mut StateFields) -> Result<(), StateError> {
        f.f64s("values.real", &mut self.real)?;
        f.i32s("values.integer", &mut self.integer)?;
        f.bools("values.boolean", &mut self.boolean)
    }

    /// The current simulation time (value reference 0).
    pub fn time(&self) -> f64 {
        self.real[TIME_VALUE_REFERENCE as usize]
    }

    pub(crate) fn set_time(&mut self, t: f64) {
        self.real[TIME_VALUE_REFERENCE as usize] = t;
    }

    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.get(vr)
    }

    #[inline]
    pub fn integer(&self, vr: u32) -> i32 {
        self.get(vr)
    }

    #[inline]
    pub fn boolean(&self, vr: u32) -> bool {
        self.get(vr)
    }

    #[inline]
    pub fn set_real(&mut self, vr: u32, x: f64) {
        self.set(vr, x);
    }

    #[inline]
    pub fn set_integer(&mut self, vr: u32, x: i32) {
        self.set(vr, x);
    }

    #[inline]
    pub fn set_boolean(&mut self, vr: u32, x: bool) {
        self.set(vr, x);
    }

    /// The value of `vr` in the slots of type `T`.
    #[inline]
    pub fn get<T: Scalar>(&self, vr: u32) -> T {
        T::slot(self)[vr as usize]
    }

    #[inline]
    pub fn set<T: Scalar>(&mut self, vr: u32, x: T) {
        T::slot_mut(self)[vr as usize] = x;
    }

    /// Several consecutive Real values, e.g. the four components of a pose
    /// whose value references are declared consecutively.
    #[inline]
    pub fn reals<const N: usize>(&self, vrs: [u32; N]) -> [f64; N] {
        vrs.map(|vr| self.real(vr))
    }

    #[inline]
    pub fn set_reals<const N: usize>(&mut self, vrs: [u32; N], xs: [f64; N]) {
        for (vr, x) in vrs.into_iter().zip(xs) {
            self.set_real(vr, x);
        }
    }
}

/// A variable type the store holds: its FMI type and its slots. The C API
/// is written once over this trait instead of once per type.
pub trait Scalar: Copy + 'static {
    const VAR_TYPE: VarType;
    fn slot(values: &Values) -> &[Self];
    fn slot_mut(values: &mut Values) -> &mut [Self];
    /// The value as a Real, for the bounds checks only Reals have (min/max, finite).
    fn as_real(self) -> Option<f64> {
        None
    }
}

impl Scalar for f64 {
    const VAR_TYPE: VarType = VarType::Real;
    fn slot(values: &Values) -> &[Self] {
        &values.real
    }
    fn slot_mut(values: &mut Values) -> &mut [Self] {
        &mut values.real
    }
    fn as_real(self) -> Option<f64> {
        Some(self)
    }
}

impl Scalar for i32 {
    const VAR_TYPE: VarType = VarType::Integer;
    fn slot(values: &Values) -> &[Self] {
        &values.integer
    }
    fn slot_mut(values: &mut Values) -> &mut [Self] {
        &mut values.integer
    }
}

impl Scalar for bool {
    const VAR_TYPE: VarType = VarType::Boolean;
    fn slot(values: &Values) -> &[Self] {
        &values.boolean
    }
    fn slot_mut(values: &mut Values) -> &mut [Self] {
        &mut values.boolean
    }
}
