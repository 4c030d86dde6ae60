//! Every packaged library must export all FMI 2.0 (common + CS) and FMI 3.0
//! functions. The names are the headers' function lists, from `fmi_abi`.

use std::path::Path;

use crate::TaskError;

/// What every packaged binary exports: FMI 2.0's common and Co-Simulation
/// functions and every function of `fmi3Functions.h`, as `fmi_abi` lists them.
pub fn required() -> impl Iterator<Item = &'static str> {
    [
        fmi_abi::fmi2::COMMON,
        fmi_abi::fmi2::CO_SIMULATION,
        fmi_abi::fmi3::COMMON,
        fmi_abi::fmi3::MODEL_EXCHANGE,
        fmi_abi::fmi3::CO_SIMULATION,
        fmi_abi::fmi3::SCHEDULED_EXECUTION,
    ]
    .into_iter()
    .flatten()
    .copied()
}

pub fn check(fmu: &'static str, path: &Path) -> Result<(), TaskError> {
    // SAFETY: loading our own freshly built FMU library; its initialisers
    // are Rust statics with no side effects.
    let lib = unsafe { libloading::Library::new(path) }.map_err(|e| TaskError::Load {
        fmu,
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let missing: Vec<&str> = required()
        // SAFETY: only the symbol's presence is checked; it is never called.
        .filter(|name| unsafe { lib.get::<*const ()>(name.as_bytes()) }.is_err())
        .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(TaskError::MissingSymbols {
            fmu,
            path: path.to_path_buf(),
            missing: missing.join(", "),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_binary_must_export_34_fmi2_and_75_fmi3_functions_each_once() {
        let names: Vec<&str> = required().collect();
        assert_eq!(names.iter().filter(|n| n.starts_with("fmi2")).count(), 34);
        assert_eq!(names.iter().filter(|n| n.starts_with("fmi3")).count(), 75);
        let unique: std::collections::BTreeSet<_> = names.iter().collect();
        assert_eq!(unique.len(), names.len());
        assert!(names.contains(&"fmi2DoStep") && names.contains(&"fmi3ActivateModelPartition"));
        // FMI 2.0 Model Exchange functions are not exported (Co-Simulation only).
        assert!(!names.contains(&"fmi2NewDiscreteStates"));
    }
}
