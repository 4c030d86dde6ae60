//! modelDescription.xml of FMI 2.0 and FMI 3.0 Co-Simulation FMUs.
//!
//! Only what an importer needs to instantiate, address and describe a
//! Co-Simulation FMU is kept; Model Exchange and Scheduled Execution
//! interfaces are recognised but not loaded.

use std::path::{Path, PathBuf};

use crate::xml::{self, Element};

/// The schema vocabulary shared with the writer (`fmi_schema`): FMI
/// version, variable types (FMI 2 `Real` is `Float64`, `Integer` is
/// `Int32`), causality, variability, initial, and their XML spellings.
pub use fmi_schema::{Causality, FmiVersion, Initial, Variability, VariableType as VarType};

/// One model variable (scalar; FMI 3 arrays are kept with `is_array` set).
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` when the XML does not say (the standard's default then applies).
    pub initial: Option<Initial>,
    /// The start value as written in the XML (FMI 3 String: the first `<Start value>`).
    pub start: Option<String>,
    pub unit: Option<String>,
    pub declared_type: Option<String>,
    pub description: Option<String>,
    /// FMI 3 variables with `<Dimension>` children.
    pub is_array: bool,
    /// FMI 3 `<Dimension>`s, outermost first (empty for a scalar).
    pub dimensions: Vec<Dimension>,
    /// FMI 3 `<Alias>`: the name of the variable this one is an alias of (same
    /// value reference, type and causality; its own name and description).
    pub alias_of: Option<String>,
}

/// The extent of one dimension of an FMI 3 array variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// `<Dimension start="n"/>`.
    Fixed(u64),
    /// `<Dimension valueReference="vr"/>`: the size is the value of that
    /// (structural parameter) variable.
    Variable(u32),
}

impl Variable {
    /// The start value as f64 for Real/Float types, `None` otherwise or when absent.
    pub fn start_f64(&self) -> Option<f64> {
        if self.var_type.is_real() {
            self.start.as_deref().and_then(|s| s.trim().parse().ok())
        } else {
            None
        }
    }
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// `<CoSimulation>` capabilities.
#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub can_handle_variable_communication_step_size: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub needs_execution_tool: bool,
    /// FMI 3 only.
    pub has_event_mode: bool,
    /// FMI 3 only.
    pub can_return_early_after_intermediate_update: bool,
    /// FMI 3 only.
    pub fixed_internal_step_size: Option<f64>,
    /// FMI 2 only.
    pub can_interpolate_inputs: bool,
    /// FMI 2 only.
    pub max_output_derivative_order: u32,
}

/// The parts of modelDescription.xml an importer uses.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: FmiVersion,
    /// The `fmiVersion` attribute as written, e.g. "2.0" or "3.0".
    pub fmi_version_text: String,
    pub model_name: String,
    /// FMI 2 `guid` or FMI 3 `instantiationToken`.
    pub instantiation_token: String,
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    pub co_simulation: Option<CoSimulation>,
    pub has_model_exchange: bool,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<Variable>,
    /// `<ModelStructure>` outputs: (index of the output in `variables`, the
    /// indices it depends on; `None` when not declared, i.e. possibly all).
    pub output_dependencies: Vec<OutputDependency>,
}

/// An output (index into `variables`) and the variables it depends on
/// directly (`None`: not declared, so possibly all).
pub type OutputDependency = (usize, Option<Vec<usize>>);

/// Why a modelDescription.xml was rejected. Each names the file and, where
/// there is one, the element, its line and the offending attribute.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelDescriptionError {
    #[error("{file}: cannot be read: {message}")]
    Read { file: PathBuf, message: String },
    #[error("{file}: malformed XML at {source}")]
    Xml {
        file: PathBuf,
        source: xml::XmlError,
    },
    #[error("{file}: line {line}: <{element}>: {message}")]
    Invalid {
        file: PathBuf,
        element: String,
        line: usize,
        message: String,
    },
}

impl ModelDescription {
    /// Reads and checks a modelDescription.xml file.
    pub fn from_file(path: &Path) -> Result<ModelDescription, ModelDescriptionError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelDescriptionError::Read {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        ModelDescription::parse(&text, path)
    }

    /// Parses modelDescription.xml text; `file` names the source in errors.
    pub fn parse(text: &str, file: &Path) -> Result<ModelDescription, ModelDescriptionError> {
        let root = xml::parse(text).map_err(|source| ModelDescriptionError::Xml {
            file: file.to_path_buf(),
            source,
        })?;
        Parser { file }.model_description(&root)
    }

    /// The variable named `name`.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Whether output `output` (index into `variables`) may depend directly on
    /// `input` (feedthrough). Undeclared dependencies count as dependent.
    pub fn output_depends_on(&self, output: usize, input: usize) -> bool {
        match self.output_dependencies.iter().find(|(o, _)| *o == output) {
            Some((_, Some(deps))) => deps.contains(&input),
            _ => true,
        }
    }

    /// FMPy's check of every variable's (causality, variability, initial)
    /// against the standard's table of legal combinations: every illegal
    /// one, in variable order (the reader itself accepts them, as many
    /// importers do).
    pub fn illegal_combinations(&self) -> Vec<(&str, fmi_schema::CombinationError)> {
        self.variables
            .iter()
            .filter_map(|v| {
                fmi_schema::check_combination(
                    self.fmi_version,
                    v.causality,
                    v.variability,
                    v.initial,
                )
                .err()
                .map(|e| (v.name.as_str(), e))
            })
            .collect()
    }

    /// The model identifier of the Co-Simulation interface.
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()
            .map(|c| c.model_identifier.as_str())
    }
}

struct Parser<'a> {
    file: &'a Path,
}

impl Parser<'_> {
    fn invalid(&self, el: &Element, message: impl Into<String>) -> ModelDescriptionError {
        ModelDescriptionError::Invalid {
            file: self.file.to_path_buf(),
            element: el.name.clone(),
            line: el.line,
            message: message.into(),
        }
    }

    fn required<'e>(&self, el: &'e Element, attr: &str) -> Result<&'e str, ModelDescriptionError> {
        el.attr(attr)
            .ok_or_else(|| self.invalid(el, format!("missing attribute `{attr}`")))
    }

    fn bool_attr(&self, el: &Element, attr: &str) -> Result<bool, ModelDescriptionError> {
        match el.attr(attr) {
            None => Ok(false),
            Some("true") | Some("1") => Ok(true),
            Some("false") | Some("0") => Ok(false),
            Some(other) => Err(self.invalid(
                el,
                format!("attribute `{attr}` = \"{other}\" is not a boolean"),
            )),
        }
    }

    fn f64_attr(&self, el: &Element, attr: &str) -> Result<Option<f64>, ModelDescriptionError> {
        match el.attr(attr) {
            None => Ok(None),
            Some(s) => s.trim().parse().map(Some).map_err(|_| {
                self.invalid(el, format!("attribute `{attr}` = \"{s}\" is not a number"))
            }),
        }
    }

    fn model_description(&self, root: &Element) -> Result<ModelDescription, ModelDescriptionError> {
        if root.name != "fmiModelDescription" {
            return Err(self.invalid(root, "the root element must be <fmiModelDescription>"));
        }
        let version_text = self.required(root, "fmiVersion")?.to_string();
        let fmi_version = if version_text.starts_with("2.") {
            FmiVersion::V2
        } else if version_text.starts_with("3.") {
            FmiVersion::V3
        } else {
            return Err(self.invalid(
                root,
                format!("fmiVersion \"{version_text}\" is not supported (2.0 or 3.0)"),
            ));
        };
        let token_attr = match fmi_version {
            FmiVersion::V2 => "guid",
            FmiVersion::V3 => "instantiationToken",
        };
        let instantiation_token = self.required(root, token_attr)?.to_string();
        let model_name = self.required(root, "modelName")?.to_string();

        let co_simulation = match root.child("CoSimulation") {
            Some(cs) => Some(self.co_simulation(cs, fmi_version)?),
            None => None,
        };
        let default_experiment = match root.child("DefaultExperiment") {
            Some(de) => Some(DefaultExperiment {
                start_time: self.f64_attr(de, "startTime")?,
                stop_time: self.f64_attr(de, "stopTime")?,
                tolerance: self.f64_attr(de, "tolerance")?,
                step_size: self.f64_attr(de, "stepSize")?,
            }),
            None => None,
        };
        let units = self.type_units(root, fmi_version);
        let variables = match root.child("ModelVariables") {
            Some(mv) => match fmi_version {
                FmiVersion::V2 => self.variables_fmi2(mv, &units)?,
                FmiVersion::V3 => self.variables_fmi3(mv, &units)?,
            },
            None => return Err(self.invalid(root, "missing <ModelVariables>")),
        };
        let output_dependencies = self.output_dependencies(root, fmi_version, &variables)?;
        Ok(ModelDescription {
            output_dependencies,
            fmi_version,
            fmi_version_text: version_text,
            model_name,
            instantiation_token,
            description: root.attr("description").map(str::to_string),
            generation_tool: root.attr("generationTool").map(str::to_string),
            co_simulation,
            has_model_exchange: root.child("ModelExchange").is_some(),
            default_experiment,
            variables,
        })
    }

    fn output_dependencies(
        &self,
        root: &Element,
        version: FmiVersion,
        vars: &[Variable],
    ) -> Result<Vec<OutputDependency>, ModelDescriptionError> {
        let Some(ms) = root.child("ModelStructure") else {
            return Ok(Vec::new());
        };
        let mut out = Vec::new();
        // The first variable of each value reference (aliases come after it).
        let mut by_vr = std::collections::HashMap::new();
        for (i, v) in vars.iter().enumerate() {
            by_vr.entry(v.value_reference as usize).or_insert(i);
        }
        // FMI 2 addresses variables by 1-based index, FMI 3 by value reference.
        let resolve = |el: &Element, text: &str| -> Result<usize, ModelDescriptionError> {
            let n: usize = text
                .trim()
                .parse()
                .map_err(|_| self.invalid(el, format!("\"{text}\" is not a variable index")))?;
            match version {
                FmiVersion::V2 => (n >= 1 && n <= vars.len())
                    .then(|| n - 1)
                    .ok_or_else(|| self.invalid(el, format!("variable index {n} out of range"))),
                FmiVersion::V3 => by_vr.get(&n).copied().ok_or_else(|| {
                    self.invalid(el, format!("no variable with valueReference {n}"))
                }),
            }
        };
        let unknowns: Vec<&Element> = match version {
            FmiVersion::V2 => ms
                .child("Outputs")
                .map(|o| o.children_named("Unknown").collect())
                .unwrap_or_default(),
            FmiVersion::V3 => ms.children_named("Output").collect(),
        };
        let key = match version {
            FmiVersion::V2 => "index",
            FmiVersion::V3 => "valueReference",
        };
        for u in unknowns {
            let idx = resolve(u, self.required(u, key)?)?;
            let deps = match u.attr("dependencies") {
                None => None,
                Some(list) => Some(
                    list.split_whitespace()
                        .map(|d| resolve(u, d))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
            };
            out.push((idx, deps));
        }
        Ok(out)
    }

    fn co_simulation(
        &self,
        cs: &Element,
        version: FmiVersion,
    ) -> Result<CoSimulation, ModelDescriptionError> {
        let state_attr = match version {
            FmiVersion::V2 => "canGetAndSetFMUstate",
            FmiVersion::V3 => "canGetAndSetFMUState",
        };
        let serialize_attr = match version {
            FmiVersion::V2 => "canSerializeFMUstate",
            FmiVersion::V3 => "canSerializeFMUState",
        };
        let max_order = match cs.attr("maxOutputDerivativeOrder") {
            None => 0,
            Some(s) => s.trim().parse().map_err(|_| {
                self.invalid(
                    cs,
                    format!("maxOutputDerivativeOrder \"{s}\" is not an integer"),
                )
            })?,
        };
        let id = self.required(cs, "modelIdentifier")?;
        if id.is_empty() || id.contains(['/', '\\']) || id.contains("..") {
            return Err(self.invalid(
                cs,
                format!("modelIdentifier \"{id}\" is not a valid file name"),
            ));
        }
        Ok(CoSimulation {
            model_identifier: id.to_string(),
            can_handle_variable_communication_step_size: self
                .bool_attr(cs, "canHandleVariableCommunicationStepSize")?,
            can_get_and_set_fmu_state: self.bool_attr(cs, state_attr)?,
            can_serialize_fmu_state: self.bool_attr(cs, serialize_attr)?,
            can_be_instantiated_only_once_per_process: self
                .bool_attr(cs, "canBeInstantiatedOnlyOncePerProcess")?,
            needs_execution_tool: self.bool_attr(cs, "needsExecutionTool")?,
            has_event_mode: self.bool_attr(cs, "hasEventMode")?,
            can_return_early_after_intermediate_update: self
                .bool_attr(cs, "canReturnEarlyAfterIntermediateUpdate")?,
            fixed_internal_step_size: self.f64_attr(cs, "fixedInternalStepSize")?,
            can_interpolate_inputs: self.bool_attr(cs, "canInterpolateInputs")?,
            max_output_derivative_order: max_order,
        })
    }

    /// Units of declared types: FMI 2 `<SimpleType name><Real unit>`, FMI 3 `<Float64Type name unit>`.
    fn type_units(&self, root: &Element, version: FmiVersion) -> Vec<(String, String)> {
        let mut out = Vec::new();
        if let Some(td) = root.child("TypeDefinitions") {
            for t in &td.children {
                let (name, unit) = match version {
                    FmiVersion::V2 => {
                        (t.attr("name"), t.child("Real").and_then(|r| r.attr("unit")))
                    }
                    FmiVersion::V3 => (t.attr("name"), t.attr("unit")),
                };
                if let (Some(n), Some(u)) = (name, unit) {
                    out.push((n.to_string(), u.to_string()));
                }
            }
        }
        out
    }

    fn common(
        &self,
        el: &Element,
        var_type: VarType,
        version: FmiVersion,
    ) -> Result<(String, u32, Causality, Variability, Option<Initial>), ModelDescriptionError> {
        let name = self.required(el, "name")?.to_string();
        let vr_text = self.required(el, "valueReference")?;
        let vr: u32 = vr_text.trim().parse().map_err(|_| {
            self.invalid(
                el,
                format!(
                    "variable \"{name}\": valueReference \"{vr_text}\" is not an unsigned integer"
                ),
            )
        })?;
        let causality = match el.attr("causality") {
            None => Causality::Local,
            Some(s) => Causality::from_xml(s).ok_or_else(|| {
                self.invalid(
                    el,
                    format!("variable \"{name}\": unknown causality \"{s}\""),
                )
            })?,
        };
        if version == FmiVersion::V2 && causality == Causality::StructuralParameter {
            return Err(self.invalid(
                el,
                format!("variable \"{name}\": structuralParameter is FMI 3 only"),
            ));
        }
        let variability = match el.attr("variability") {
            // Default per the standards: continuous for Real/Float, discrete otherwise.
            None if var_type.is_real() => Variability::Continuous,
            None => Variability::Discrete,
            Some(s) => Variability::from_xml(s).ok_or_else(|| {
                self.invalid(
                    el,
                    format!("variable \"{name}\": unknown variability \"{s}\""),
                )
            })?,
        };
        let initial = match el.attr("initial") {
            None => None,
            Some(s) => Some(Initial::from_xml(s).ok_or_else(|| {
                self.invalid(el, format!("variable \"{name}\": unknown initial \"{s}\""))
            })?),
        };
        Ok((name, vr, causality, variability, initial))
    }

    fn variables_fmi2(
        &self,
        mv: &Element,
        units: &[(String, String)],
    ) -> Result<Vec<Variable>, ModelDescriptionError> {
        let mut vars = Vec::new();
        let mut names = std::collections::HashSet::new();
        for sv in mv.children_named("ScalarVariable") {
            let type_el = sv
                .children
                .iter()
                .find(|c| VarType::from_xml(FmiVersion::V2, &c.name).is_some())
                .ok_or_else(|| self.invalid(sv, format!("variable \"{}\" has no type element (Real, Integer, Boolean, String, Enumeration)", sv.attr("name").unwrap_or("?"))))?;
            let var_type = VarType::from_xml(FmiVersion::V2, &type_el.name).expect("checked above");
            let (name, value_reference, causality, variability, initial) =
                self.common(sv, var_type, FmiVersion::V2)?;
            if !names.insert(name.clone()) {
                return Err(self.invalid(sv, format!("variable name \"{name}\" is used twice")));
            }
            let declared_type = type_el.attr("declaredType").map(str::to_string);
            let unit = unit_of(type_el, declared_type.as_deref(), units);
            let start = type_el.attr("start").map(str::to_string);
            if let Some(s) = &start {
                check_start(self, type_el, &name, var_type, s)?;
            }
            vars.push(Variable {
                name,
                value_reference,
                var_type,
                causality,
                variability,
                initial,
                start,
                unit,
                declared_type,
                description: sv.attr("description").map(str::to_string),
                is_array: false,
                dimensions: Vec::new(),
                alias_of: None,
            });
        }
        Ok(vars)
    }

    fn variables_fmi3(
        &self,
        mv: &Element,
        units: &[(String, String)],
    ) -> Result<Vec<Variable>, ModelDescriptionError> {
        let mut vars: Vec<(Variable, &Element)> = Vec::new();
        let mut by_vr = std::collections::HashMap::new();
        for el in &mv.children {
            let var_type = VarType::from_xml(FmiVersion::V3, &el.name).ok_or_else(|| {
                self.invalid(el, format!("unknown variable element <{}>", el.name))
            })?;
            let (name, value_reference, causality, variability, initial) =
                self.common(el, var_type, FmiVersion::V3)?;
            let declared_type = el.attr("declaredType").map(str::to_string);
            let unit = unit_of(el, declared_type.as_deref(), units);
            let dimensions = el
                .children_named("Dimension")
                .map(|d| self.dimension(d, &name))
                .collect::<Result<Vec<_>, _>>()?;
            let is_array = !dimensions.is_empty();
            let start = match var_type {
                VarType::String | VarType::Binary => el
                    .child("Start")
                    .and_then(|s| s.attr("value"))
                    .or_else(|| el.attr("start"))
                    .map(str::to_string),
                _ => el.attr("start").map(str::to_string),
            };
            if let (Some(s), false) = (&start, is_array) {
                check_start(self, el, &name, var_type, s)?;
            }
            // FMI 3 value references are unique; aliases are <Alias> children.
            if let Some(first) = by_vr.insert(value_reference, name.clone()) {
                return Err(self.invalid(
                    el,
                    format!(
                        "variable \"{name}\": valueReference {value_reference} is already used by \"{first}\" (FMI 3 declares aliases as <Alias> elements)"
                    ),
                ));
            }
            let base = Variable {
                name,
                value_reference,
                var_type,
                causality,
                variability,
                initial,
                start,
                unit,
                declared_type,
                description: el.attr("description").map(str::to_string),
                is_array,
                dimensions,
                alias_of: None,
            };
            let aliases = el
                .children_named("Alias")
                .map(|a| {
                    Ok((
                        Variable {
                            name: self.required(a, "name")?.to_string(),
                            description: a.attr("description").map(str::to_string),
                            alias_of: Some(base.name.clone()),
                            ..base.clone()
                        },
                        a,
                    ))
                })
                .collect::<Result<Vec<_>, ModelDescriptionError>>()?;
            vars.push((base, el));
            vars.extend(aliases);
        }
        let mut names = std::collections::HashSet::new();
        for (v, el) in &vars {
            if !names.insert(v.name.as_str()) {
                return Err(self.invalid(el, format!("variable name \"{}\" is used twice", v.name)));
            }
        }
        Ok(vars.into_iter().map(|(v, _)| v).collect())
    }

    fn dimension(&self, d: &Element, name: &str) -> Result<Dimension, ModelDescriptionError> {
        let parse = |attr: &str, text: &str| {
            text.trim().parse::<u64>().map_err(|_| {
                self.invalid(
                    d,
                    format!("variable \"{name}\": Dimension {attr} \"{text}\" is not an unsigned integer"),
                )
            })
        };
        match (d.attr("start"), d.attr("valueReference")) {
            (Some(n), None) => Ok(Dimension::Fixed(parse("start", n)?)),
            (None, Some(vr)) => {
                let vr = parse("valueReference", vr)?;
                u32::try_from(vr).map(Dimension::Variable).map_err(|_| {
                    self.invalid(d, format!("variable \"{name}\": Dimension valueReference {vr} out of range"))
                })
            }
            _ => Err(self.invalid(
                d,
                format!("variable \"{name}\": a Dimension needs exactly one of start and valueReference"),
            )),
        }
    }
}

fn check_start(
    p: &Parser,
    el: &Element,
    name: &str,
    t: VarType,
    s: &str,
) -> Result<(), ModelDescriptionError> {
    let ok = if t.is_real() {
        s.trim().parse::<f64>().is_ok() || matches!(s.trim(), "INF" | "-INF" | "NaN")
    } else if t.is_integer() {
        s.trim().parse::<i128>().is_ok()
    } else if t == VarType::Boolean {
        matches!(s.trim(), "true" | "false" | "1" | "0")
    } else {
        true
    };
    if ok {
        Ok(())
    } else {
        Err(p.invalid(
            el,
            format!("variable \"{name}\": start \"{s}\" is not a valid {t:?}"),
        ))
    }
}

/// A variable's unit: its own `unit` attribute, else its declared type's.
fn unit_of(
    el: &Element,
    declared_type: Option<&str>,
    units: &[(String, String)],
) -> Option<String> {
    el.attr("unit").map(str::to_string).or_else(|| {
        declared_type.and_then(|d| units.iter().find(|(n, _)| n == d).map(|(_, u)| u.clone()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI2: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{abc}">
  <CoSimulation modelIdentifier="m" canGetAndSetFMUstate="true"/>
  <TypeDefinitions><SimpleType name="Angle"><Real unit="rad"/></SimpleType></TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="1" causality="output" description="pos"><Real start="1.5" declaredType="Angle"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="fixed"><Integer start="3"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn fmi2_variables_units_defaults() {
        let md = ModelDescription::parse(FMI2, Path::new("m.xml")).unwrap();
        assert_eq!(md.fmi_version, FmiVersion::V2);
        assert_eq!(md.instantiation_token, "{abc}");
        assert_eq!(md.model_identifier(), Some("m"));
        assert!(md.co_simulation.as_ref().unwrap().can_get_and_set_fmu_state);
        let x = md.variable("x").unwrap();
        assert_eq!(x.unit.as_deref(), Some("rad"));
        assert_eq!(x.variability, Variability::Continuous);
        assert_eq!(x.start_f64(), Some(1.5));
        let n = md.variable("n").unwrap();
        assert_eq!(n.var_type, VarType::Int32);
        assert_eq!(
            md.default_experiment.as_ref().unwrap().step_size,
            Some(0.01)
        );
        // No ModelStructure: conservatively dependent.
        assert!(md.output_depends_on(0, 1));
    }

    #[test]
    fn illegal_combinations_are_all_listed() {
        let bad = FMI2
            .replace(
                "name=\"x\" valueReference=\"1\" causality=\"output\"",
                "name=\"x\" valueReference=\"1\" causality=\"output\" variability=\"fixed\"",
            )
            .replace(
                "causality=\"parameter\" variability=\"fixed\"",
                "causality=\"parameter\" variability=\"fixed\" initial=\"calculated\"",
            );
        let md = ModelDescription::parse(&bad, Path::new("m.xml")).unwrap();
        let problems = md.illegal_combinations();
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert_eq!(problems[0].0, "x");
        assert_eq!(
            problems[1].1.to_string(),
            "initial=\"calculated\" is not allowed with causality=\"parameter\" and variability=\"fixed\" (allowed: exact)"
        );
        let good = ModelDescription::parse(FMI2, Path::new("m.xml")).unwrap();
        assert!(good.illegal_combinations().is_empty());
    }

    #[test]
    fn fmi3_string_start_and_types() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="t">
  <CoSimulation modelIdentifier="m" hasEventMode="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <UInt16 name="u" valueReference="3" causality="input" start="7"/>
    <String name="s" valueReference="4" causality="parameter" variability="fixed"><Start value="hi"/></String>
  </ModelVariables>
</fmiModelDescription>"#;
        let md = ModelDescription::parse(xml, Path::new("m.xml")).unwrap();
        assert_eq!(md.variable("u").unwrap().var_type, VarType::UInt16);
        assert_eq!(md.variable("s").unwrap().start.as_deref(), Some("hi"));
        assert!(md.co_simulation.unwrap().has_event_mode);
    }

    #[test]
    fn errors_name_file_element_and_attribute() {
        let bad = FMI2.replace("valueReference=\"2\"", "valueReference=\"two\"");
        let err = ModelDescription::parse(&bad, Path::new("dir/m.xml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("dir/m.xml") && err.contains("ScalarVariable") && err.contains("two"),
            "{err}"
        );
        let err = ModelDescription::parse("<fmiModelDescription", Path::new("m.xml")).unwrap_err();
        assert!(matches!(err, ModelDescriptionError::Xml { .. }), "{err}");
        let dup = FMI2.replace("name=\"n\"", "name=\"x\"");
        let err = ModelDescription::parse(&dup, Path::new("m.xml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("used twice"), "{err}");
    }

    const FMI3_HEAD: &str = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="t">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>"#;

    fn fmi3(vars: &str, structure: &str) -> String {
        format!("{FMI3_HEAD}\n{vars}\n  </ModelVariables>\n  <ModelStructure>{structure}</ModelStructure>\n</fmiModelDescription>")
    }

    #[test]
    fn fmi3_aliases_are_variables_of_the_same_value_reference() {
        let xml = fmi3(
            r#"<Float64 name="h" valueReference="1" causality="output" unit="m"><Alias name="h_ft" description="in feet"/></Float64>
    <Float64 name="v" valueReference="2" causality="output"/>"#,
            r#"<Output valueReference="1"/><Output valueReference="2" dependencies="1"/>"#,
        );
        let md = ModelDescription::parse(&xml, Path::new("m.xml")).unwrap();
        let names: Vec<_> = md.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "h", "h_ft", "v"]);
        let alias = md.variable("h_ft").unwrap();
        assert_eq!(alias.value_reference, 1);
        assert_eq!(alias.alias_of.as_deref(), Some("h"));
        assert_eq!(alias.unit.as_deref(), Some("m"));
        assert_eq!(alias.description.as_deref(), Some("in feet"));
        // Dependencies by value reference resolve to the variable, not its alias.
        assert_eq!(md.output_dependencies, [(1, None), (3, Some(vec![1]))]);
    }

    #[test]
    fn fmi3_duplicate_value_references_are_refused_by_name() {
        let xml = fmi3(
            r#"<Float64 name="a" valueReference="5"/>
    <Int32 name="b" valueReference="5"/>"#,
            "",
        );
        let err = ModelDescription::parse(&xml, Path::new("m.xml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("valueReference 5") && err.contains("\"a\"") && err.contains("\"b\""),
            "{err}"
        );
        let alias_clash = fmi3(
            r#"<Float64 name="a" valueReference="5"><Alias name="t"/></Float64>"#,
            "",
        )
        .replace("name=\"t\"", "name=\"time\"");
        let err = ModelDescription::parse(&alias_clash, Path::new("m.xml")).unwrap_err();
        assert!(err.to_string().contains("used twice"), "{err}");
    }

    #[test]
    fn fmi3_dimensions_fixed_and_by_structural_parameter() {
        let xml = fmi3(
            r#"<UInt64 name="n" valueReference="1" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="y" valueReference="2" causality="output"><Dimension valueReference="1"/></Float64>
    <Float64 name="A" valueReference="3" causality="parameter" variability="fixed" start="1 2 3 4 5 6"><Dimension start="2"/><Dimension start="3"/></Float64>"#,
            "",
        );
        let md = ModelDescription::parse(&xml, Path::new("m.xml")).unwrap();
        assert_eq!(
            md.variable("y").unwrap().dimensions,
            [Dimension::Variable(1)]
        );
        let a = md.variable("A").unwrap();
        assert!(a.is_array);
        assert_eq!(a.dimensions, [Dimension::Fixed(2), Dimension::Fixed(3)]);
        let bad = xml.replace("<Dimension start=\"2\"/>", "<Dimension start=\"-2\"/>");
        let err = ModelDescription::parse(&bad, Path::new("m.xml")).unwrap_err();
        assert!(err.to_string().contains("\"-2\""), "{err}");
    }

    #[test]
    fn forty_thousand_variables_with_dependencies_are_read() {
        let n = 40_000;
        let mut vars = String::new();
        let mut outs = String::new();
        for i in 1..=n {
            vars.push_str(&format!(
                "    <Float64 name=\"x{i}\" valueReference=\"{i}\" causality=\"output\"/>\n"
            ));
            outs.push_str(&format!(
                "<Output valueReference=\"{i}\" dependencies=\"{}\"/>\n",
                n + 1 - i
            ));
        }
        let md = ModelDescription::parse(&fmi3(&vars, &outs), Path::new("m.xml")).unwrap();
        assert_eq!(md.variables.len(), n + 1);
        assert_eq!(md.output_dependencies[0], (1, Some(vec![n])));
    }
}
