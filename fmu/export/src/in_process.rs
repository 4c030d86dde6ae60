//! One instance of a [`Model`] called from Rust in the same process: the
//! same state machine, argument checks and value store as the exported C
//! functions (the FMI 2.0 Co-Simulation call sequence), without the C
//! boundary. A co-simulation master that links a model's crate runs it
//! through this exactly as it runs the model's FMU, so both give the same
//! numbers.

use std::any::TypeId;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use model_description::TableError;

use crate::boundary::CValue;
use crate::call_sequence::Call;
use crate::error::FmiError;
use crate::instance::Instance;
use crate::logging::{Log, Sink};
use crate::table::Table;
use crate::Model;

/// The prepared table of `M`, built once per process like an FMU's.
fn table_of<M: Model>() -> Result<&'static Table, TableError> {
    static TABLES: OnceLock<Mutex<HashMap<TypeId, &'static Table>>> = OnceLock::new();
    // A panic while the lock was held cannot leave the map inconsistent
    // (one lookup, one insert), so poison is ignored.
    let mut tables = TABLES
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(t) = tables.get(&TypeId::of::<M>()) {
        return Ok(t);
    }
    // One table per model type for the life of the process, as a loaded FMU keeps it.
    let table: &'static Table = Box::leak(Box::new(Table::new(M::description())?));
    tables.insert(TypeId::of::<M>(), table);
    Ok(table)
}

impl CValue<bool> for bool {
    fn from_value(x: bool) -> Self {
        x
    }
    fn to_value(self) -> bool {
        self
    }
}

/// As the C functions check `nvr` against the values passed.
fn counts(function: &'static str, n_vr: usize, n_values: usize) -> Result<(), FmiError> {
    if n_vr == n_values {
        Ok(())
    } else {
        Err(FmiError::CountMismatch {
            function,
            n_values,
            n_value_references: n_vr,
        })
    }
}

/// An instance of `M` in this process. Errors are returned, not logged:
/// there is no importer callback.
pub struct InProcess<M: Model> {
    inner: Instance<M>,
}

impl<M: Model> InProcess<M> {
    /// Instantiates `M` (state "instantiated", start values) as `instance_name`.
    pub fn new(instance_name: &str) -> Result<Self, TableError> {
        let table = table_of::<M>()?;
        let sink = Sink::Fmi2 {
            logger: None,
            env: std::ptr::null_mut(),
        };
        Ok(InProcess {
            inner: Instance::new(table, Log::new(sink, instance_name, false)),
        })
    }

    /// The model's prepared table (its description and value references).
    pub fn table(&self) -> &'static Table {
        self.inner.table
    }

    /// `fmi2SetupExperiment` then `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), FmiError> {
        self.inner
            .setup_experiment("fmi2SetupExperiment", start_time, stop_time)?;
        self.inner
            .enter_initialization_mode("fmi2EnterInitializationMode")
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), FmiError> {
        self.inner
            .exit_initialization_mode("fmi2ExitInitializationMode")
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmiError> {
        self.inner.do_step("fmi2DoStep", t, h)
    }

    pub fn terminate(&mut self) -> Result<(), FmiError> {
        self.inner.terminate("fmi2Terminate")
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        counts("fmi2GetReal", vrs.len(), out.len())?;
        self.inner
            .get::<f64, f64>("fmi2GetReal", Call::GetFmi2, vrs, out)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        counts("fmi2GetInteger", vrs.len(), out.len())?;
        self.inner
            .get::<i32, i32>("fmi2GetInteger", Call::GetFmi2, vrs, out)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError> {
        counts("fmi2GetBoolean", vrs.len(), out.len())?;
        self.inner
            .get::<bool, bool>("fmi2GetBoolean", Call::GetFmi2, vrs, out)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        counts("fmi2SetReal", vrs.len(), values.len())?;
        self.inner.set::<f64, f64>("fmi2SetReal", vrs, values)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        counts("fmi2SetInteger", vrs.len(), values.len())?;
        self.inner.set::<i32, i32>("fmi2SetInteger", vrs, values)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        counts("fmi2SetBoolean", vrs.len(), values.len())?;
        self.inner.set::<bool, bool>("fmi2SetBoolean", vrs, values)
    }
}
