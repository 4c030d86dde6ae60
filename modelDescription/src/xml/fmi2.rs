//! FMI 2.0 Co-Simulation modelDescription.xml.

use super::{
    boolean, default_experiment, dependency_list, header_attrs, is_initial_unknown, log_categories,
    outputs, type_attrs, unit_definitions, variable_attrs, Attrs, Out, WriteError,
};
use crate::model_info::FmuDescription;
use crate::variable::{Dependencies, Variable};
use fmi_schema::FmiVersion;

/// 1-based `ScalarVariable` index of a variable.
fn index_of(fmu: &FmuDescription, vr: u32) -> u32 {
    let pos = fmu
        .variables
        .iter()
        .position(|v| v.value_reference == vr)
        .expect("dependencies are validated to name existing inputs");
    pos as u32 + 1
}

fn dependencies(fmu: &FmuDescription, d: &Dependencies) -> String {
    dependency_list(d, |vr| index_of(fmu, vr))
}

fn scalar_variable(out: &mut Out, v: &Variable) -> Result<(), std::io::Error> {
    out.open("ScalarVariable", variable_attrs(v))?;
    let element = v
        .var_type
        .schema()
        .element_name(FmiVersion::V2)
        .expect("every table type exists in FMI 2.0");
    out.empty(element, type_attrs(v))?;
    out.close("ScalarVariable")
}

pub(super) fn write(fmu: &FmuDescription) -> Result<String, WriteError> {
    let mut out = Out::new()?;
    let mut attrs: Attrs = vec![("fmiVersion", "2.0".to_string())];
    attrs.extend(header_attrs(fmu));
    attrs.insert(2, ("guid", fmu.guid()));
    attrs.push(("numberOfEventIndicators", "0".to_string()));
    out.open("fmiModelDescription", attrs)?;

    let caps = &fmu.info.capabilities;
    out.empty(
        "CoSimulation",
        vec![
            ("modelIdentifier", fmu.info.model_identifier.to_string()),
            ("needsExecutionTool", boolean(false)),
            (
                "canHandleVariableCommunicationStepSize",
                boolean(caps.can_handle_variable_communication_step_size),
            ),
            ("canInterpolateInputs", boolean(false)),
            ("maxOutputDerivativeOrder", "0".to_string()),
            ("canRunAsynchronuously", boolean(false)),
            ("canBeInstantiatedOnlyOncePerProcess", boolean(false)),
            ("canNotUseMemoryManagementFunctions", boolean(true)),
            (
                "canGetAndSetFMUstate",
                boolean(caps.can_get_and_set_fmu_state),
            ),
            (
                "canSerializeFMUstate",
                boolean(caps.can_serialize_fmu_state),
            ),
            ("providesDirectionalDerivative", boolean(false)),
        ],
    )?;
    unit_definitions(&mut out, &fmu.units()?)?;
    log_categories(&mut out)?;
    default_experiment(&mut out, fmu)?;

    out.open("ModelVariables", vec![])?;
    // No `time` variable: it is optional in FMI 2.0, and the FMI Library
    // (libcosim) reports an error for an independent variable without start.
    for (i, v) in fmu.variables.iter().enumerate() {
        out.comment(&format!(" Index {} ", i + 1))?;
        scalar_variable(&mut out, v)?;
    }
    out.close("ModelVariables")?;

    out.open("ModelStructure", vec![])?;
    let outputs = outputs(fmu);
    if !outputs.is_empty() {
        out.open("Outputs", vec![])?;
        for (i, v) in &outputs {
            out.empty(
                "Unknown",
                vec![
                    ("index", (i + 1).to_string()),
                    ("dependencies", dependencies(fmu, &v.output_dependencies)),
                ],
            )?;
        }
        out.close("Outputs")?;
        out.open("InitialUnknowns", vec![])?;
        for (i, v) in outputs.iter().filter(|(_, v)| is_initial_unknown(v)) {
            out.empty(
                "Unknown",
                vec![
                    ("index", (i + 1).to_string()),
                    ("dependencies", dependencies(fmu, &v.initial_dependencies)),
                ],
            )?;
        }
        out.close("InitialUnknowns")?;
    }
    out.close("ModelStructure")?;
    out.close("fmiModelDescription")?;
    Ok(out.finish())
}
