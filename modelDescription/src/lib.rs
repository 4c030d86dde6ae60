//! The variable-table builder and the FMI 2.0 / FMI 3.0 modelDescription.xml
//! writers, generic over any FMU (no model of its own).
//!
//! An FMU's table is declared once, in its own crate (`fmu/<name>/src/table.rs`),
//! with its value-reference constants, by [`variable_table!`]. From it come the two modelDescription.xml files
//! ([`FmuDescription::fmi2_xml`], [`FmuDescription::fmi3_xml`]), the
//! documentation page ([`FmuDescription::html`]), the GUID /
//! instantiationToken ([`FmuDescription::guid`]) and, in `fmu_export`, the
//! C-API's value-reference dispatch.

mod error;
mod fingerprint;
mod html;
mod model_info;
pub mod units;
mod validate;
mod variable;
mod xml;

pub use error::TableError;
pub use model_info::{
    Capabilities, DefaultExperiment, FmuDescription, LogCategory, ModelInfo,
    GENERATION_DATE_AND_TIME, GENERATION_TOOL, LOG_CALLS, LOG_CATEGORIES, LOG_ERROR, LOG_WARNING,
};
pub use units::{AxisQuantity, DisplayUnit, Unit};
pub use validate::TIME_VALUE_REFERENCE;
pub use variable::{Causality, Dependencies, Initial, Start, VarType, Variability, Variable};
pub use xml::WriteError;
