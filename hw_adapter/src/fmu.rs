//! The controller FMU as the loop's [`Model`]: the same `.fmu` the
//! co-simulation ran, unchanged, loaded by `fmi_import` (FMI 2 or 3
//! Co-Simulation) and instantiated through cosim's component abstraction.

use std::path::Path;
use std::sync::Arc;

use fmi_import::Fmu;

use crate::model::{Model, ModelError};

pub struct FmuModel;

impl FmuModel {
    /// Opens `path` and instantiates it as `instance_name`.
    pub fn open(path: &Path, instance_name: &str) -> Result<Model, ModelError> {
        let fmu = Fmu::open(path).map_err(|source| ModelError::Fmi {
            model: instance_name.to_string(),
            source,
        })?;
        Model::instantiate(Arc::new(fmu), instance_name)
    }
}
