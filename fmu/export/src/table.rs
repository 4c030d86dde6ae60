//! The dispatch table of one FMU, built once per process from its
//! [`FmuDescription`]: value reference -> variable, the GUID to check at
//! instantiation, and the start values an instance begins with and returns
//! to on reset.

use std::sync::OnceLock;

use model_description::{Causality, FmuDescription, TableError, VarType, Variability, Variable};

use crate::error::StateError;

use crate::values::Values;

/// What the C API needs to know about one value reference.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Entry {
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub name: &'static str,
    pub min: f64,
    pub max: f64,
    /// Index into `FmuDescription::variables`.
    pub index: usize,
}

/// The prepared table of one FMU.
#[derive(Debug)]
pub struct Table {
    pub description: FmuDescription,
    pub(crate) guid: String,
    entries: Vec<Option<Entry>>,
    pub(crate) start: Values,
    /// Value references of the Real outputs, checked finite after each step.
    pub(crate) real_outputs: Vec<u32>,
    /// The layout hash of this FMU's serialized state, computed once from
    /// a model built from the start values (`state_format`).
    pub(crate) state_layout: OnceLock<Result<u64, StateError>>,
}

impl Table {
    /// Validate the description and build the dispatch table.
    pub fn new(description: FmuDescription) -> Result<Self, TableError> {
        description.validate()?;
        let len = description
            .variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(1);
        let mut entries = vec![None; len.max(1)];
        for (index, v) in description.variables.iter().enumerate() {
            entries[v.value_reference as usize] = Some(Entry {
                var_type: v.var_type,
                causality: v.causality,
                variability: v.variability,
                name: v.name,
                min: v.min.unwrap_or(f64::NEG_INFINITY),
                max: v.max.unwrap_or(f64::INFINITY),
                index,
            });
        }
        let guid = description.guid();
        let real_outputs = description
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.var_type == VarType::Real)
            .map(|v| v.value_reference)
            .collect();
        Ok(Table {
            state_layout: OnceLock::new(),
            real_outputs,
            guid,
            start: Values::from_description(&description),
            entries,
            description,
        })
    }

    /// The variable of a value reference (value reference 0 is `time`, not listed).
    pub(crate) fn entry(&self, vr: u32) -> Option<&Entry> {
        self.entries.get(vr as usize).and_then(Option::as_ref)
    }

    pub(crate) fn variable(&self, entry: &Entry) -> &Variable {
        &self.description.variables[entry.index]
    }

    /// The GUID / instantiationToken of this FMU.
    pub fn guid(&self) -> &str {
        &self.guid
    }
}
