//! The one FMI 2.0 / FMI 3.0 Co-Simulation export layer shared by every FMU of the project.
//!
//! A model implements [`Model`]; one line, `fmu_export::export_fmi!(MyModel);`,
//! in its cdylib crate exports all 34 FMI 2.0 functions (common + CS) and all
//! 75 functions of `fmi3Functions.h` from the same shared library. The layer
//! owns the call-sequence state machine, the value-reference dispatch from
//! the model's table, the checks of every argument, logging through the
//! importer's callback, `catch_unwind` at every entry point, and FMU state
//! get/set and its serialization (a versioned, checked byte format). See
//! README.md.

#[doc(hidden)]
pub mod access;
mod boundary;
pub mod call_sequence;
mod error;
pub mod fmi2;
pub mod fmi3;
mod in_process;
mod instance;
mod lifecycle;
mod logging;
pub mod reference;
mod registry;
pub mod sample_clock;
pub mod sampled_lag;
mod state_fields;
mod state_format;
mod table;
mod values;

pub use boundary::CValue;
pub use error::{FmiError, StateError};
pub use fmi_abi;
pub use in_process::InProcess;
pub use instance::State;
pub use instance::MAX_COMMUNICATION_STEP;
pub use logging::Status;
pub use model_description;
pub use state_fields::StateFields;
pub use state_format::{FORMAT_VERSION, MAGIC};
pub use table::Table;
pub use values::{Scalar, Values};

use model_description::FmuDescription;

/// A model the layer can export.
///
/// Lifecycle: the layer creates the value store from the table's start
/// values at instantiation, lets the importer set parameters and inputs, and
/// calls [`Model::initialize`] when the model is needed (at
/// `exitInitializationMode`, or earlier when outputs are read in
/// initialization mode). Each `doStep` calls [`Model::do_step`]. `Reset`
/// drops the model and restores the start values.
pub trait Model: Sized + 'static {
    /// Why the model refused a step or an initialization.
    type Error: std::error::Error;

    /// The FMU's information and variable table (its folder's `table` crate).
    fn description() -> FmuDescription;

    /// Build the model from the parameter and input values and write the
    /// initial outputs into `values`. Allocate everything here.
    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, Self::Error>;

    /// Advance from `t` to `t + h`: read inputs (and tunable parameters)
    /// from `values`, write outputs. Must not allocate.
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64) -> Result<(), Self::Error>;

    /// A tunable parameter was set between steps; called by the set call
    /// itself, with the new value in `values`. An error refuses the value:
    /// the layer puts the previous one back and the instance goes on (the
    /// importer gets an error status and the message). The default accepts
    /// everything (models that read parameters from `values` in every step
    /// need nothing).
    fn tunables_changed(&mut self, _values: &Values) -> Result<(), Self::Error> {
        Ok(())
    }

    /// A copy of the internal state for `GetFMUState`/`SetFMUState`, or
    /// `None` if the model cannot copy itself (then the table must say
    /// `can_get_and_set_fmu_state: false`).
    fn snapshot(&self) -> Option<Self> {
        None
    }

    /// Raise it when a field listed by [`Model::state_fields`] keeps its
    /// name and type but changes its meaning: the layout hash of a
    /// serialized state covers names, types and lengths, and this number.
    const STATE_REVISION: u32 = 1;

    /// For `DeserializeFMUState`: the model built from the parameters in
    /// `values` as [`Model::initialize`] builds it, without writing any
    /// output; its state then comes from [`Model::state_fields`]. `None` if
    /// the model cannot be serialized (then the table must say
    /// `can_serialize_fmu_state: false`).
    fn rebuild(_values: &Values, _start_time: f64) -> Option<Result<Self, Self::Error>> {
        None
    }

    /// Every field of the internal state that is not rebuilt from the
    /// parameters, one [`StateFields`] call each, in a fixed order that does
    /// not depend on the values. The one list serves the size, the write,
    /// the read and the layout hash of `SerializeFMUState`.
    fn state_fields(&mut self, _fields: &mut StateFields) -> Result<(), StateError> {
        Err(StateError::NotSerializable)
    }
}

/// Export every FMI 2.0 and FMI 3.0 function for a [`Model`] type from the
/// calling crate (a `cdylib`). Use it once per crate.
#[macro_export]
macro_rules! export_fmi {
    ($model:ty) => {
        static __FMU_EXPORT_TABLE: ::std::sync::OnceLock<
            ::std::result::Result<$crate::Table, $crate::model_description::TableError>,
        > = ::std::sync::OnceLock::new();

        fn __fmu_export_table(
        ) -> &'static ::std::result::Result<$crate::Table, $crate::model_description::TableError> {
            __FMU_EXPORT_TABLE
                .get_or_init(|| $crate::Table::new(<$model as $crate::Model>::description()))
        }

        $crate::__export_fmi2!($model, __fmu_export_table);
        $crate::__export_fmi3!($model, __fmu_export_table);
    };
}
