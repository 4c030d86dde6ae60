//! The FMI 2.0 and FMI 3.0 modelDescription.xml writers.
//!
//! Both write the same facts from the same [`FmuDescription`]; only element
//! and attribute names differ. Output is deterministic: the same table gives
//! the same bytes, which is what lets the committed files be checked.

mod fmi2;
mod fmi3;

use std::io::Cursor;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

use crate::model_info::FmuDescription;
use crate::units::Unit;
use crate::variable::{Causality, Dependencies, Initial, Start, Variable};
use crate::TableError;

/// Errors of the writers: a table that fails validation, or (never expected
/// for an in-memory buffer) an I/O error of the XML writer.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("XML writer: {0}")]
    Xml(#[from] std::io::Error),
}

impl FmuDescription {
    /// The FMI 2.0 modelDescription.xml.
    pub fn fmi2_xml(&self) -> Result<String, WriteError> {
        self.validate()?;
        fmi2::write(self)
    }

    /// The FMI 3.0 modelDescription.xml.
    pub fn fmi3_xml(&self) -> Result<String, WriteError> {
        self.validate()?;
        fmi3::write(self)
    }
}

/// A thin layer over quick-xml that keeps the writers short.
pub(crate) struct Out {
    w: Writer<Cursor<Vec<u8>>>,
}

pub(crate) type Attrs<'a> = Vec<(&'a str, String)>;

impl Out {
    pub(crate) fn new() -> Result<Self, std::io::Error> {
        let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        Ok(Out { w })
    }

    fn element(name: &str, attrs: &Attrs) -> BytesStart<'static> {
        let mut e = BytesStart::new(name.to_string());
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        e
    }

    pub(crate) fn open(&mut self, name: &str, attrs: Attrs) -> Result<(), std::io::Error> {
        self.w
            .write_event(Event::Start(Self::element(name, &attrs)))
    }

    pub(crate) fn close(&mut self, name: &str) -> Result<(), std::io::Error> {
        self.w
            .write_event(Event::End(BytesEnd::new(name.to_string())))
    }

    pub(crate) fn empty(&mut self, name: &str, attrs: Attrs) -> Result<(), std::io::Error> {
        self.w
            .write_event(Event::Empty(Self::element(name, &attrs)))
    }

    pub(crate) fn comment(&mut self, text: &str) -> Result<(), std::io::Error> {
        self.w.write_event(Event::Comment(BytesText::new(text)))
    }

    pub(crate) fn finish(self) -> String {
        let mut s = String::from_utf8(self.w.into_inner().into_inner())
            .expect("quick-xml writes the UTF-8 it is given");
        s.push('\n');
        s
    }
}

/// xs:double text that reads back to the same f64 (Rust's shortest
/// round-trip form; exponent notation for very large or small magnitudes).
pub(crate) fn real(x: f64) -> String {
    format!("{x:?}")
}

pub(crate) fn boolean(b: bool) -> String {
    if b { "true" } else { "false" }.to_string()
}

/// `UnitDefinitions`, identical in FMI 2.0 and 3.0.
pub(crate) fn unit_definitions(out: &mut Out, units: &[&Unit]) -> Result<(), std::io::Error> {
    if units.is_empty() {
        return Ok(());
    }
    out.open("UnitDefinitions", vec![])?;
    for u in units {
        out.open("Unit", vec![("name", u.name.to_string())])?;
        let mut base: Attrs = Vec::new();
        for (k, e) in [
            ("kg", u.kg),
            ("m", u.m),
            ("s", u.s),
            ("A", u.a),
            ("rad", u.rad),
        ] {
            if e != 0 {
                base.push((k, e.to_string()));
            }
        }
        if u.factor != 1.0 {
            base.push(("factor", real(u.factor)));
        }
        out.empty("BaseUnit", base)?;
        for d in u.display_units {
            let mut attrs = vec![("name", d.name.to_string()), ("factor", real(d.factor))];
            if d.offset != 0.0 {
                attrs.push(("offset", real(d.offset)));
            }
            out.empty("DisplayUnit", attrs)?;
        }
        out.close("Unit")?;
    }
    out.close("UnitDefinitions")
}

/// `LogCategories`, identical in FMI 2.0 and 3.0.
pub(crate) fn log_categories(out: &mut Out) -> Result<(), std::io::Error> {
    out.open("LogCategories", vec![])?;
    for c in crate::LOG_CATEGORIES {
        out.empty(
            "Category",
            vec![
                ("name", c.name.to_string()),
                ("description", c.description.to_string()),
            ],
        )?;
    }
    out.close("LogCategories")
}

/// `DefaultExperiment`, identical in FMI 2.0 and 3.0.
pub(crate) fn default_experiment(
    out: &mut Out,
    fmu: &FmuDescription,
) -> Result<(), std::io::Error> {
    let d = &fmu.info.default_experiment;
    out.empty(
        "DefaultExperiment",
        vec![
            ("startTime", real(d.start_time)),
            ("stopTime", real(d.stop_time)),
            ("stepSize", real(d.step_size)),
        ],
    )
}

/// The attributes of `fmiModelDescription` common to both standards.
pub(crate) fn header_attrs(fmu: &FmuDescription) -> Attrs<'static> {
    let i = &fmu.info;
    vec![
        ("modelName", i.model_name.to_string()),
        ("description", i.description.to_string()),
        ("author", i.author.to_string()),
        ("version", i.version.to_string()),
        ("license", i.license.to_string()),
        ("generationTool", crate::GENERATION_TOOL.to_string()),
        (
            "generationDateAndTime",
            crate::GENERATION_DATE_AND_TIME.to_string(),
        ),
        ("variableNamingConvention", "flat".to_string()),
    ]
}

/// The attributes that say what a variable is, in both standards (on
/// `ScalarVariable` in FMI 2.0, on the typed element in FMI 3.0).
pub(crate) fn variable_attrs(v: &Variable) -> Attrs<'static> {
    let mut attrs: Attrs = vec![
        ("name", v.name.to_string()),
        ("valueReference", v.value_reference.to_string()),
        ("description", v.description.to_string()),
        ("causality", v.causality.as_str().to_string()),
        ("variability", v.variability.as_str().to_string()),
    ];
    if let Some(i) = v.initial {
        attrs.push(("initial", i.as_str().to_string()));
    }
    attrs
}

/// The attributes of a variable's type: unit, bounds, start (on the type
/// element in FMI 2.0, after [`variable_attrs`] in FMI 3.0).
pub(crate) fn type_attrs(v: &Variable) -> Attrs<'static> {
    let mut t: Attrs = Vec::new();
    if let Some(u) = v.unit {
        t.push(("unit", u.name.to_string()));
    }
    if let Some(d) = v.display_unit {
        t.push(("displayUnit", d.to_string()));
    }
    if let Some(x) = v.min {
        t.push(("min", real(x)));
    }
    if let Some(x) = v.max {
        t.push(("max", real(x)));
    }
    // Both standards forbid a start value where initial = calculated.
    if v.initial != Some(Initial::Calculated) {
        match v.start {
            Some(Start::Real(x)) => t.push(("start", real(x))),
            Some(Start::Integer(x)) => t.push(("start", x.to_string())),
            Some(Start::Boolean(x)) => t.push(("start", boolean(x))),
            None => {}
        }
    }
    t
}

/// The outputs in ModelStructure order, with their 0-based position in
/// `fmu.variables` (FMI 2.0 refers to variables by index).
pub(crate) fn outputs(fmu: &FmuDescription) -> Vec<(usize, &Variable)> {
    fmu.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect()
}

/// Outputs whose initial value is computed: the initial unknowns.
pub(crate) fn is_initial_unknown(v: &Variable) -> bool {
    v.initial != Some(Initial::Exact)
}

/// A `dependencies` attribute: each value reference mapped by `key` (to
/// itself in FMI 3.0, to its index in FMI 2.0), sorted, without repeats.
pub(crate) fn dependency_list(d: &Dependencies, key: impl Fn(u32) -> u32) -> String {
    match d {
        Dependencies::None => String::new(),
        Dependencies::On(vrs) => {
            let mut keys: Vec<u32> = vrs.iter().map(|&vr| key(vr)).collect();
            keys.sort_unstable();
            keys.dedup();
            list(keys)
        }
    }
}

/// Space-separated list of numbers (FMI `dependencies`).
fn list(items: impl IntoIterator<Item = u32>) -> String {
    items
        .into_iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}
