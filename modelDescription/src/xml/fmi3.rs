//! FMI 3.0 Co-Simulation modelDescription.xml.

use super::{
    boolean, default_experiment, dependency_list, header_attrs, is_initial_unknown, log_categories,
    outputs, type_attrs, unit_definitions, variable_attrs, Attrs, Out, WriteError,
};
use crate::model_info::FmuDescription;
use crate::validate::TIME_VALUE_REFERENCE;
use crate::variable::{Causality, Dependencies, Variability, Variable};
use fmi_schema::{FmiVersion, VariableType};

fn dependencies(d: &Dependencies) -> String {
    dependency_list(d, |vr| vr)
}

fn variable(out: &mut Out, v: &Variable) -> Result<(), std::io::Error> {
    let element = v
        .var_type
        .schema()
        .element_name(FmiVersion::V3)
        .expect("every table type exists in FMI 3.0");
    let mut attrs = variable_attrs(v);
    attrs.extend(type_attrs(v));
    out.empty(element, attrs)
}

pub(super) fn write(fmu: &FmuDescription) -> Result<String, WriteError> {
    let mut out = Out::new()?;
    let mut attrs: Attrs = vec![("fmiVersion", "3.0".to_string())];
    attrs.extend(header_attrs(fmu));
    attrs.insert(2, ("instantiationToken", fmu.guid()));
    out.open("fmiModelDescription", attrs)?;

    let caps = &fmu.info.capabilities;
    out.empty(
        "CoSimulation",
        vec![
            ("modelIdentifier", fmu.info.model_identifier.to_string()),
            ("needsExecutionTool", boolean(false)),
            ("canBeInstantiatedOnlyOncePerProcess", boolean(false)),
            (
                "canGetAndSetFMUState",
                boolean(caps.can_get_and_set_fmu_state),
            ),
            (
                "canSerializeFMUState",
                boolean(caps.can_serialize_fmu_state),
            ),
            ("providesDirectionalDerivatives", boolean(false)),
            ("providesAdjointDerivatives", boolean(false)),
            ("providesPerElementDependencies", boolean(false)),
            (
                "canHandleVariableCommunicationStepSize",
                boolean(caps.can_handle_variable_communication_step_size),
            ),
            ("maxOutputDerivativeOrder", "0".to_string()),
            ("providesIntermediateUpdate", boolean(false)),
            ("mightReturnEarlyFromDoStep", boolean(false)),
            ("canReturnEarlyAfterIntermediateUpdate", boolean(false)),
            ("hasEventMode", boolean(false)),
            ("providesEvaluateDiscreteStates", boolean(false)),
        ],
    )?;
    unit_definitions(&mut out, &fmu.units()?)?;
    log_categories(&mut out)?;
    default_experiment(&mut out, fmu)?;

    out.open("ModelVariables", vec![])?;
    out.empty(
        VariableType::Float64
            .element_name(FmiVersion::V3)
            .expect("Float64 is an FMI 3.0 type"),
        vec![
            ("name", "time".to_string()),
            ("valueReference", TIME_VALUE_REFERENCE.to_string()),
            ("description", "Simulation time".to_string()),
            ("causality", Causality::Independent.as_str().to_string()),
            ("variability", Variability::Continuous.as_str().to_string()),
        ],
    )?;
    for v in &fmu.variables {
        variable(&mut out, v)?;
    }
    out.close("ModelVariables")?;

    out.open("ModelStructure", vec![])?;
    let outputs = outputs(fmu);
    for (_, v) in &outputs {
        out.empty(
            "Output",
            vec![
                ("valueReference", v.value_reference.to_string()),
                ("dependencies", dependencies(&v.output_dependencies)),
            ],
        )?;
    }
    for (_, v) in outputs.iter().filter(|(_, v)| is_initial_unknown(v)) {
        out.empty(
            "InitialUnknown",
            vec![
                ("valueReference", v.value_reference.to_string()),
                ("dependencies", dependencies(&v.initial_dependencies)),
            ],
        )?;
    }
    out.close("ModelStructure")?;
    out.close("fmiModelDescription")?;
    Ok(out.finish())
}
