//! SSP 1.0 system structure: `.ssp` archives and `.ssd` files.
//!
//! Read: one `<ssd:System>` with `<ssd:Component>`s (FMUs), their connectors
//! and parameter bindings (inline `<ssd:ParameterValues>` or an `.ssv` file),
//! `<ssd:Connection>`s with an optional `<ssc:LinearTransformation>`, and
//! `<ssd:DefaultExperiment>`. Not supported, and refused with an error naming
//! the element: nested systems, connections to system connectors, parameter
//! mappings. Steps are read from the Open Simulation Platform's annotations
//! (libcosim's, the form other tools read): a component's own step from
//! `<ssd:Component><ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint value="0.01"/>`,
//! the base step from `<ssd:DefaultExperiment><ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.001"/>`.
//! Archives written before these carry
//! `<ssc:Annotation type="org.kneerehab.harness"><ComponentStep component="controller" stepSize="0.01"/></ssc:Annotation>`,
//! still read; where both give a component's step they must agree.

use std::path::{Path, PathBuf};

use fmi_import::xml::{self, Element};

use crate::error::{CosimError, Result};

pub mod write;

pub use write::{ComponentDecl, Link, SystemDescription};

/// The annotation type of the per-component steps in archives written before
/// the OSP annotations were (still read).
pub const HARNESS_ANNOTATION: &str = "org.kneerehab.harness";

/// The annotation type of the Open Simulation Platform (libcosim).
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";

/// The XML namespace of the `osp:` elements.
pub const OSP_NAMESPACE: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// A parameter value as SSV writes it.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub value: ParameterValue,
    /// Where the value was written (file:line), for error messages.
    pub origin: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: String,
    /// `Real`, `Integer`, `Boolean`, `String`, `Enumeration`, `Binary`, if given.
    pub type_name: Option<String>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    /// The `source` attribute as written.
    pub source: String,
    /// The FMU it resolves to.
    pub source_path: PathBuf,
    pub connectors: Vec<Connector>,
    pub parameters: Vec<Parameter>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
    pub factor: f64,
    pub offset: f64,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Ssd {
    /// The `.ssd` file (inside the unpacked archive for `.ssp`).
    pub file: PathBuf,
    /// The `.ssp` or `.ssd` the user named.
    pub origin: PathBuf,
    pub name: String,
    pub system_name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub component_steps: Vec<(String, f64)>,
    /// The default experiment's `osp:FixedStepAlgorithm baseStepSize`.
    pub base_step: Option<f64>,
}

/// The `com.opensimulationplatform` annotations directly under `el`.
fn osp_annotations(el: &Element) -> impl Iterator<Item = &Element> {
    el.child("Annotations")
        .into_iter()
        .flat_map(|a| a.children_named("Annotation"))
        .filter(|a| a.attr("type") == Some(OSP_ANNOTATION))
}

/// Loads an `.ssp` archive (unpacked once into the fmi_import cache) or an `.ssd` file.
pub fn load(path: &Path) -> Result<Ssd> {
    if !path.exists() {
        return Err(CosimError::File {
            path: path.to_path_buf(),
            message: "no such file".into(),
        });
    }
    let is_ssp = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
    let file = if is_ssp {
        let dir = fmi_import::archive::unpack_archive(
            path,
            &fmi_import::archive::cache_root(),
            "SystemStructure.ssd",
        )
        .map_err(|e| CosimError::File {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        dir.join("SystemStructure.ssd")
    } else {
        path.to_path_buf()
    };
    let text = std::fs::read_to_string(&file).map_err(|e| CosimError::File {
        path: file.clone(),
        message: e.to_string(),
    })?;
    let shown = if is_ssp {
        path.join("SystemStructure.ssd")
    } else {
        file.clone()
    };
    parse(&text, &shown, file.parent().unwrap_or(Path::new(".")), path)
}

/// Parses SSD text. `shown` names the file in errors, `base` resolves relative sources.
pub fn parse(text: &str, shown: &Path, base: &Path, origin: &Path) -> Result<Ssd> {
    let root = xml::parse(text).map_err(|source| CosimError::Xml {
        file: shown.to_path_buf(),
        source,
    })?;
    let p = Parser { file: shown, base };
    p.ssd(&root, origin)
}

/// Reads a standalone SSP parameter-value file (`.ssv`, an
/// `<ssv:ParameterSet>`), each name prefixed with `prefix` (e.g. `robot.`).
pub fn read_parameter_set(path: &Path, prefix: &str) -> Result<Vec<Parameter>> {
    let text = std::fs::read_to_string(path).map_err(|e| CosimError::File {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let root = xml::parse(&text).map_err(|source| CosimError::Xml {
        file: path.to_path_buf(),
        source,
    })?;
    let p = Parser {
        file: path,
        base: path.parent().unwrap_or(Path::new(".")),
    };
    let mut out = Vec::new();
    p.parameter_set(&root, prefix, &mut out)?;
    Ok(out)
}

/// The `--set` texts (`component.name=value`, bare `name=value` for an
/// empty component) of an `.ssv` file's parameters, applied before any
/// `--set` of the command line so those still override them.
pub fn parameter_assignments(path: &Path, component: &str) -> Result<Vec<String>> {
    let prefix = if component.is_empty() {
        String::new()
    } else {
        format!("{component}.")
    };
    Ok(read_parameter_set(path, &prefix)?
        .into_iter()
        .map(|p| {
            let v = match p.value {
                ParameterValue::Real(v) => format!("{v:e}"),
                ParameterValue::Integer(v) => v.to_string(),
                ParameterValue::Boolean(v) => v.to_string(),
                ParameterValue::String(v) => v,
            };
            format!("{}={v}", p.name)
        })
        .collect())
}

struct Parser<'a> {
    file: &'a Path,
    base: &'a Path,
}

impl Parser<'_> {
    fn err(&self, el: &Element, message: impl Into<String>) -> CosimError {
        CosimError::Ssp {
            file: self.file.to_path_buf(),
            line: el.line,
            message: format!("<{}>: {}", el.name, message.into()),
        }
    }

    fn req<'e>(&self, el: &'e Element, attr: &str) -> Result<&'e str> {
        el.attr(attr)
            .ok_or_else(|| self.err(el, format!("missing attribute `{attr}`")))
    }

    fn num(&self, el: &Element, attr: &str) -> Result<Option<f64>> {
        match el.attr(attr) {
            None => Ok(None),
            Some(s) => s
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| self.err(el, format!("`{attr}` = \"{s}\" is not a number"))),
        }
    }

    fn ssd(&self, root: &Element, origin: &Path) -> Result<Ssd> {
        if root.name != "SystemStructureDescription" {
            return Err(self.err(
                root,
                "the root element must be <ssd:SystemStructureDescription>",
            ));
        }
        let version = self.req(root, "version")?;
        if !version.starts_with("1.") && version != "Draft20171219" {
            return Err(self.err(
                root,
                format!("SSP version \"{version}\" is not supported (1.0)"),
            ));
        }
        let system = root
            .child("System")
            .ok_or_else(|| self.err(root, "missing <ssd:System>"))?;
        let mut components = Vec::new();
        if let Some(elements) = system.child("Elements") {
            for el in &elements.children {
                match el.name.as_str() {
                    "Component" => components.push(self.component(el)?),
                    "System" => return Err(self.err(el, "nested systems are not supported")),
                    "SignalDictionaryReference" => {
                        return Err(self.err(el, "signal dictionaries are not supported"))
                    }
                    _ => {}
                }
            }
        }
        let mut connections = Vec::new();
        if let Some(conns) = system.child("Connections") {
            for c in conns.children_named("Connection") {
                connections.push(self.connection(c)?);
            }
        }
        if let Some(pb) = system.child("ParameterBindings") {
            if !pb.children.is_empty() {
                return Err(self.err(pb, "parameter bindings on the system level are not supported; bind them to components"));
            }
        }
        let (mut start_time, mut stop_time, mut base_step) = (None, None, None);
        if let Some(de) = root.child("DefaultExperiment") {
            start_time = self.num(de, "startTime")?;
            stop_time = self.num(de, "stopTime")?;
            for a in osp_annotations(de) {
                for alg in a.children_named("Algorithm") {
                    for f in alg.children_named("FixedStepAlgorithm") {
                        base_step = Some(self.step_attr(f, "baseStepSize", "the base step")?);
                    }
                }
            }
        }
        let mut component_steps = Vec::new();
        for (c, el) in components.iter().zip(
            system
                .child("Elements")
                .into_iter()
                .flat_map(|e| e.children_named("Component")),
        ) {
            for a in osp_annotations(el) {
                for hint in a.children_named("StepSizeHint") {
                    let h =
                        self.step_attr(hint, "value", &format!("the step of \"{}\"", c.name))?;
                    component_steps.push((c.name.clone(), h));
                }
            }
        }
        for holder in [root, system] {
            if let Some(anns) = holder.child("Annotations") {
                for a in anns.children_named("Annotation") {
                    if a.attr("type") != Some(HARNESS_ANNOTATION) {
                        continue;
                    }
                    for cs in a.children_named("ComponentStep") {
                        let comp = self.req(cs, "component")?.to_string();
                        let step = self
                            .num(cs, "stepSize")?
                            .ok_or_else(|| self.err(cs, "missing attribute `stepSize`"))?;
                        if !(step.is_finite() && step > 0.0) {
                            return Err(
                                self.err(cs, format!("stepSize of \"{comp}\" must be positive"))
                            );
                        }
                        match component_steps.iter().find(|(n, _)| *n == comp) {
                            Some((_, h)) if *h != step => {
                                return Err(self.err(cs, format!("the step of \"{comp}\" is {step} s here and {h} s in its osp:StepSizeHint")));
                            }
                            Some(_) => {}
                            None => component_steps.push((comp, step)),
                        }
                    }
                }
            }
        }
        let mut names = std::collections::HashSet::new();
        for c in &components {
            if !names.insert(c.name.as_str()) {
                return Err(CosimError::Ssp {
                    file: self.file.to_path_buf(),
                    line: c.line,
                    message: format!("component name \"{}\" is used twice", c.name),
                });
            }
        }
        Ok(Ssd {
            file: self.file.to_path_buf(),
            origin: origin.to_path_buf(),
            name: root.attr("name").unwrap_or("").to_string(),
            system_name: system.attr("name").unwrap_or("").to_string(),
            components,
            connections,
            start_time,
            stop_time,
            component_steps,
            base_step,
        })
    }

    /// A positive, finite step size from attribute `attr` of `el`.
    fn step_attr(&self, el: &Element, attr: &str, what: &str) -> Result<f64> {
        let h = self
            .num(el, attr)?
            .ok_or_else(|| self.err(el, format!("missing attribute `{attr}`")))?;
        if h.is_finite() && h > 0.0 {
            Ok(h)
        } else {
            Err(self.err(
                el,
                format!("{what} {attr}=\"{h}\" must be a positive number of seconds"),
            ))
        }
    }

    fn resolve(&self, uri: &str) -> PathBuf {
        let path = uri
            .strip_prefix("file://")
            .or_else(|| uri.strip_prefix("file:"))
            .unwrap_or(uri);
        let path = percent_decode(path);
        let p = Path::new(&path);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base.join(p)
        }
    }

    fn component(&self, el: &Element) -> Result<Component> {
        let name = self.req(el, "name")?.to_string();
        let source = self.req(el, "source")?.to_string();
        if let Some(t) = el.attr("type") {
            if t != "application/x-fmu-sharedlibrary" {
                return Err(self.err(
                    el,
                    format!("component \"{name}\": type \"{t}\" is not supported (FMUs only)"),
                ));
            }
        }
        let mut connectors = Vec::new();
        if let Some(cs) = el.child("Connectors") {
            for c in cs.children_named("Connector") {
                let type_name = c
                    .children
                    .iter()
                    .find(|t| {
                        matches!(
                            t.name.as_str(),
                            "Real" | "Integer" | "Boolean" | "String" | "Enumeration" | "Binary"
                        )
                    })
                    .map(|t| t.name.clone());
                connectors.push(Connector {
                    name: self.req(c, "name")?.to_string(),
                    kind: self.req(c, "kind")?.to_string(),
                    type_name,
                    line: c.line,
                });
            }
        }
        let mut parameters = Vec::new();
        if let Some(pbs) = el.child("ParameterBindings") {
            for pb in pbs.children_named("ParameterBinding") {
                self.binding(pb, &mut parameters)?;
            }
        }
        Ok(Component {
            source_path: self.resolve(&source),
            name,
            source,
            connectors,
            parameters,
            line: el.line,
        })
    }

    fn binding(&self, pb: &Element, out: &mut Vec<Parameter>) -> Result<()> {
        if pb.child("ParameterMapping").is_some() {
            return Err(self.err(pb, "parameter mappings are not supported"));
        }
        if let Some(t) = pb.attr("type") {
            if t != "application/x-ssp-parameter-set" {
                return Err(self.err(
                    pb,
                    format!("parameter binding type \"{t}\" is not supported"),
                ));
            }
        }
        let prefix = pb.attr("prefix").unwrap_or("");
        if let Some(src) = pb.attr("source") {
            let path = self.resolve(src);
            let text = std::fs::read_to_string(&path).map_err(|e| CosimError::File {
                path: path.clone(),
                message: format!(
                    "parameter values (line {} of {}): {e}",
                    pb.line,
                    self.file.display()
                ),
            })?;
            let root = xml::parse(&text).map_err(|source| CosimError::Xml {
                file: path.clone(),
                source,
            })?;
            let ssv = Parser {
                file: &path,
                base: self.base,
            };
            ssv.parameter_set(&root, prefix, out)
        } else if let Some(values) = pb.child("ParameterValues") {
            let set = values
                .child("ParameterSet")
                .ok_or_else(|| self.err(values, "missing <ssv:ParameterSet>"))?;
            self.parameter_set(set, prefix, out)
        } else {
            Err(self.err(pb, "neither `source` nor <ssd:ParameterValues>"))
        }
    }

    fn parameter_set(&self, set: &Element, prefix: &str, out: &mut Vec<Parameter>) -> Result<()> {
        if set.name != "ParameterSet" {
            return Err(self.err(set, "expected <ssv:ParameterSet>"));
        }
        let Some(params) = set.child("Parameters") else {
            return Ok(());
        };
        for p in params.children_named("Parameter") {
            let name = self.req(p, "name")?;
            let v = p
                .children
                .first()
                .ok_or_else(|| self.err(p, format!("parameter \"{name}\" has no value element")))?;
            let text = self.req(v, "value")?;
            let bad = || {
                self.err(
                    v,
                    format!("parameter \"{name}\": \"{text}\" is not a valid {}", v.name),
                )
            };
            let value = match v.name.as_str() {
                "Real" => ParameterValue::Real(text.trim().parse().map_err(|_| bad())?),
                "Integer" => ParameterValue::Integer(text.trim().parse().map_err(|_| bad())?),
                "Boolean" => ParameterValue::Boolean(match text.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad()),
                }),
                "String" => ParameterValue::String(text.to_string()),
                other => {
                    return Err(self.err(
                        v,
                        format!("parameter \"{name}\": value type {other} is not supported"),
                    ))
                }
            };
            out.push(Parameter {
                name: format!("{prefix}{name}"),
                value,
                origin: format!("{}:{}", self.file.display(), p.line),
            });
        }
        Ok(())
    }

    fn connection(&self, c: &Element) -> Result<Connection> {
        let (Some(se), Some(ee)) = (c.attr("startElement"), c.attr("endElement")) else {
            return Err(self.err(c, "connections to the system's own connectors are not supported (give startElement and endElement)"));
        };
        let (mut factor, mut offset) = (1.0, 0.0);
        if let Some(lt) = c.child("LinearTransformation") {
            factor = self.num(lt, "factor")?.unwrap_or(1.0);
            offset = self.num(lt, "offset")?.unwrap_or(0.0);
            for (name, v) in [("factor", factor), ("offset", offset)] {
                if !v.is_finite() {
                    return Err(self.err(
                        lt,
                        format!("LinearTransformation {name} = {v} is not a finite number"),
                    ));
                }
            }
        }
        for other in [
            "BooleanMappingTransformation",
            "IntegerMappingTransformation",
            "EnumerationMappingTransformation",
        ] {
            if let Some(t) = c.child(other) {
                return Err(self.err(t, "only linear transformations are supported"));
            }
        }
        Ok(Connection {
            start_element: se.to_string(),
            start_connector: self.req(c, "startConnector")?.to_string(),
            end_element: ee.to_string(),
            end_connector: self.req(c, "endConnector")?.to_string(),
            factor,
            offset,
            line: c.line,
        })
    }
}

fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let Ok(v) = u8::from_str_radix(&s[i + 1..i + 3], 16) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="demo"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="sys">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/A%20B.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
            <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="resources/B.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">
        <ssc:LinearTransformation factor="-2" offset="0.5"/>
      </ssd:Connection>
    </ssd:Connections>
    <ssd:Annotations><ssc:Annotation type="org.kneerehab.harness"><ComponentStep component="a" stepSize="0.01"/></ssc:Annotation></ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="60"/>
</ssd:SystemStructureDescription>"#;

    #[test]
    fn reads_components_connections_parameters_experiment() {
        let ssd = parse(
            SSD,
            Path::new("x.ssd"),
            Path::new("/base"),
            Path::new("x.ssd"),
        )
        .unwrap();
        assert_eq!(ssd.components.len(), 2);
        assert_eq!(
            ssd.components[0].source_path,
            PathBuf::from("/base/resources/A B.fmu")
        );
        assert_eq!(
            ssd.components[0].parameters[0].value,
            ParameterValue::Real(2.5)
        );
        assert_eq!(
            ssd.components[0].parameters[1].value,
            ParameterValue::Boolean(true)
        );
        assert_eq!(ssd.connections[0].factor, -2.0);
        assert_eq!(ssd.connections[0].offset, 0.5);
        assert_eq!(ssd.stop_time, Some(60.0));
        assert_eq!(ssd.component_steps, vec![("a".to_string(), 0.01)]);
    }

    #[test]
    fn errors_name_file_line_and_element() {
        let bad = SSD.replace(r#"startElement="a" "#, "");
        let err = parse(&bad, Path::new("x.ssd"), Path::new("."), Path::new("x.ssd"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("x.ssd: line 20") && err.contains("Connection"),
            "{err}"
        );
        let bad = SSD.replace(r#"value="2.5""#, r#"value="fast""#);
        let err = parse(&bad, Path::new("x.ssd"), Path::new("."), Path::new("x.ssd"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("\"k\"") && err.contains("fast"), "{err}");
        let err = parse(
            "<ssd:SystemStructureDescription",
            Path::new("x.ssd"),
            Path::new("."),
            Path::new("x.ssd"),
        )
        .unwrap_err();
        assert!(matches!(err, CosimError::Xml { .. }));
    }

    fn parsed(text: &str) -> Result<Ssd> {
        parse(
            text,
            Path::new("x.ssd"),
            Path::new("/base"),
            Path::new("x.ssd"),
        )
    }

    #[test]
    fn the_written_osp_steps_are_read_back() {
        use crate::ssp::{ComponentDecl, Link, SystemDescription};
        let d = SystemDescription {
            name: "s".into(),
            description: "d".into(),
            components: ["a", "b"]
                .iter()
                .map(|n| ComponentDecl {
                    name: n.to_string(),
                    fmu_file: format!("{n}.fmu"),
                })
                .collect(),
            links: vec![Link::new(("a", "y"), ("b", "u"), Some(2.0))],
            component_steps: vec![("a".into(), 0.01)],
            start_time: 0.0,
            stop_time: 10.0,
        };
        let text = d.ssd_text_with(Some(1e-3));
        assert!(
            text.contains(r#"<ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint value="0.01"/></ssc:Annotation>"#)
                && text.contains(r#"<osp:FixedStepAlgorithm baseStepSize="0.001"/>"#)
                && text.contains(r#"xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations""#),
            "{text}"
        );
        let ssd = parsed(&text).unwrap();
        assert_eq!(ssd.component_steps, vec![("a".to_string(), 0.01)]);
        assert_eq!(ssd.base_step, Some(1e-3));
        // Without a base step there is no algorithm annotation.
        assert_eq!(parsed(&d.ssd_text()).unwrap().base_step, None);
    }

    #[test]
    fn a_legacy_step_annotation_must_agree_with_the_osp_hint() {
        let both = SSD.replace(
            "</ssd:ParameterBindings>\n      </ssd:Component>",
            "</ssd:ParameterBindings>\n        <ssd:Annotations><ssc:Annotation type=\"com.opensimulationplatform\"><osp:StepSizeHint value=\"0.02\"/></ssc:Annotation></ssd:Annotations>\n      </ssd:Component>",
        );
        let err = parsed(&both).unwrap_err().to_string();
        assert!(err.contains("0.01 s here and 0.02 s"), "{err}");
        let agree = both.replace("value=\"0.02\"", "value=\"0.01\"");
        assert_eq!(
            parsed(&agree).unwrap().component_steps,
            vec![("a".to_string(), 0.01)]
        );
        let zero = agree.replace("value=\"0.01\"", "value=\"0\"");
        assert!(parsed(&zero)
            .unwrap_err()
            .to_string()
            .contains("must be a positive"));
    }

    #[test]
    fn a_non_finite_linear_transformation_is_refused() {
        for bad in [
            "factor=\"NaN\"",
            "factor=\"inf\"",
            "factor=\"-2\" offset=\"nan\"",
        ] {
            let text = SSD.replace("factor=\"-2\" offset=\"0.5\"", bad);
            let err = parsed(&text).unwrap_err().to_string();
            assert!(
                err.contains("not a finite number") && err.contains("line 21"),
                "{bad}: {err}"
            );
        }
    }
}
