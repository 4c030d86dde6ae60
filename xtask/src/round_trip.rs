//! Write-then-read: every table-generated modelDescription.xml (FMI 2.0
//! and 3.0) read back by the importer's reader gives the table's facts.
//! Writer and reader share one vocabulary (`fmi_schema`); this checks that
//! they also agree on everything else the XML carries.

use std::path::Path;

use fmi_import::{FmiVersion, ModelDescription};
use model_description::{Dependencies, FmuDescription, Start};

/// What differs between `fmu` and its `version` XML read back, if anything.
fn differences(fmu: &FmuDescription, version: FmiVersion) -> Vec<String> {
    let (xml, name) = match version {
        FmiVersion::V2 => (fmu.fmi2_xml(), "FMI 2.0"),
        FmiVersion::V3 => (fmu.fmi3_xml(), "FMI 3.0"),
    };
    let xml = xml.expect("the project's tables are valid");
    let md = ModelDescription::parse(&xml, Path::new(name)).expect("the reader reads the writer");
    let mut d = Vec::new();
    let mut check = |what: String, ok: bool| {
        if !ok {
            d.push(format!("{} {name}: {what}", fmu.info.model_name));
        }
    };
    check("fmiVersion".into(), md.fmi_version == version);
    check("modelName".into(), md.model_name == fmu.info.model_name);
    check("guid".into(), md.instantiation_token == fmu.guid());
    check(
        "modelIdentifier".into(),
        md.model_identifier() == Some(fmu.info.model_identifier),
    );
    let cs = md.co_simulation.as_ref().expect("a Co-Simulation FMU");
    let caps = &fmu.info.capabilities;
    check(
        "canGetAndSetFMUstate".into(),
        cs.can_get_and_set_fmu_state == caps.can_get_and_set_fmu_state,
    );
    check(
        "canHandleVariableCommunicationStepSize".into(),
        cs.can_handle_variable_communication_step_size
            == caps.can_handle_variable_communication_step_size,
    );
    let de = md.default_experiment.clone().unwrap_or_default();
    let t = &fmu.info.default_experiment;
    check(
        "DefaultExperiment".into(),
        de.start_time == Some(t.start_time)
            && de.stop_time == Some(t.stop_time)
            && de.step_size == Some(t.step_size),
    );
    check(
        "illegal combinations".into(),
        md.illegal_combinations().is_empty(),
    );
    // FMI 3.0 lists `time` first; FMI 2.0 has no time variable.
    let read: Vec<_> = md.variables.iter().filter(|v| v.name != "time").collect();
    check(
        format!(
            "{} variables read, {} in the table",
            read.len(),
            fmu.variables.len()
        ),
        read.len() == fmu.variables.len(),
    );
    for (v, r) in fmu.variables.iter().zip(&read) {
        let n = v.name;
        check(format!("{n}: name {}", r.name), r.name == n);
        check(
            format!("{n}: valueReference"),
            r.value_reference == v.value_reference,
        );
        check(
            format!("{n}: type {:?}", r.var_type),
            r.var_type == v.var_type.schema(),
        );
        check(
            format!("{n}: causality {}", r.causality),
            r.causality == v.causality,
        );
        check(
            format!("{n}: variability {}", r.variability),
            r.variability == v.variability,
        );
        check(
            format!("{n}: initial {:?}", r.initial),
            r.initial == v.initial,
        );
        check(
            format!("{n}: description"),
            r.description.as_deref() == Some(v.description),
        );
        check(
            format!("{n}: unit {:?}", r.unit),
            r.unit.as_deref() == v.unit.map(|u| u.name),
        );
        // Start values are written unless initial = calculated.
        let start = if v.initial == Some(model_description::Initial::Calculated) {
            None
        } else {
            v.start
        };
        let read_back = match (start, r.start.as_deref()) {
            (None, None) => true,
            (Some(Start::Real(x)), Some(s)) => s.parse::<f64>().ok() == Some(x),
            (Some(Start::Integer(x)), Some(s)) => s.parse::<i32>().ok() == Some(x),
            (Some(Start::Boolean(x)), Some(s)) => s == if x { "true" } else { "false" },
            _ => false,
        };
        check(
            format!("{n}: start {:?} read as {:?}", start, r.start),
            read_back,
        );
    }
    // ModelStructure: each output's direct dependencies, by variable.
    for (v, r) in fmu.variables.iter().zip(&read) {
        if v.causality != model_description::Causality::Output {
            continue;
        }
        let index = md.variables.iter().position(|x| x.name == v.name);
        let deps = md
            .output_dependencies
            .iter()
            .find(|(o, _)| Some(*o) == index)
            .and_then(|(_, d)| d.clone());
        let mut expected: Vec<u32> = match &v.output_dependencies {
            Dependencies::None => Vec::new(),
            Dependencies::On(vrs) => vrs.clone(),
        };
        expected.sort_unstable();
        expected.dedup();
        let mut got: Vec<u32> = deps
            .unwrap_or_default()
            .iter()
            .map(|&i| md.variables[i].value_reference)
            .collect();
        got.sort_unstable();
        check(
            format!("{}: dependencies {got:?}, table {expected:?}", r.name),
            got == expected,
        );
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmus::FMUS;

    #[test]
    fn every_table_reads_back_from_both_xml_files() {
        let mut all = Vec::new();
        for fmu in FMUS {
            let description = (fmu.description)();
            for version in [FmiVersion::V2, FmiVersion::V3] {
                all.extend(differences(&description, version));
            }
        }
        assert!(
            all.is_empty(),
            "write-then-read differences:\n{}",
            all.join("\n")
        );
        assert!(!FMUS.is_empty());
    }
}
