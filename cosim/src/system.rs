//! A checked system: components with their FMUs opened and every connection
//! and parameter resolved to variables, ready for a master algorithm.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use fmi_import::model_description::Dimension;
use fmi_import::{Causality, Fmu, Value, VarType, Variable};

use crate::component::{ComponentError, ComponentModel};

use crate::error::{CosimError, Result};
use crate::ssp::{self, ParameterValue};

/// One component: a named instance of an FMU or of an in-process model.
#[derive(Debug)]
pub struct ComponentSpec {
    pub name: String,
    pub model: Arc<dyn ComponentModel>,
    /// Values applied after instantiation (SSP parameter bindings, then `--set`).
    pub parameters: Vec<(usize, Value, String)>,
}

impl ComponentSpec {
    pub fn variables(&self) -> &[Variable] {
        &self.model.model_description().variables
    }
}

/// A connection resolved to variable indices.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionSpec {
    pub from: (usize, usize),
    pub to: (usize, usize),
    pub factor: f64,
    pub offset: f64,
}

#[derive(Debug)]
pub struct SystemSpec {
    /// What the user opened (.ssp, .ssd or .fmu).
    pub origin: PathBuf,
    pub components: Vec<ComponentSpec>,
    pub connections: Vec<ConnectionSpec>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    /// Default communication step (an FMU's DefaultExperiment stepSize).
    pub step_size: Option<f64>,
    pub component_steps: Vec<(usize, f64)>,
    /// Opened from a lone FMU: result columns use bare variable names.
    pub single_fmu: bool,
}

fn type_class(t: VarType) -> &'static str {
    if t.is_real() {
        "Real"
    } else if t.is_integer() {
        "Integer"
    } else {
        match t {
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Binary => "Binary",
            _ => "Clock",
        }
    }
}

impl SystemSpec {
    /// Opens `.ssp`, `.ssd` or `.fmu` by extension.
    pub fn open(path: &Path) -> Result<SystemSpec> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("fmu") => SystemSpec::from_fmu(path),
            Some("ssp") | Some("ssd") => SystemSpec::from_ssd(&ssp::load(path)?),
            _ => Err(CosimError::File {
                path: path.to_path_buf(),
                message: "expected a .fmu, .ssp or .ssd file".into(),
            }),
        }
    }

    /// A system of one FMU, named after its model.
    pub fn from_fmu(path: &Path) -> Result<SystemSpec> {
        let fmu = Fmu::open(path).map_err(|source| CosimError::Fmu {
            component: file_stem(path),
            file: path.to_path_buf(),
            source: Box::new(ComponentError::from(source)),
        })?;
        let de = fmu
            .model_description
            .default_experiment
            .clone()
            .unwrap_or_default();
        let name = fmu.model_description.model_name.clone();
        Ok(SystemSpec {
            origin: path.to_path_buf(),
            components: vec![ComponentSpec {
                name,
                model: Arc::new(fmu),
                parameters: Vec::new(),
            }],
            connections: Vec::new(),
            start_time: de.start_time,
            stop_time: de.stop_time,
            step_size: de.step_size,
            component_steps: Vec::new(),
            single_fmu: true,
        })
    }

    /// The system of an SSD with each component's FMU opened from its `source`.
    pub fn from_ssd(ssd: &ssp::Ssd) -> Result<SystemSpec> {
        SystemSpec::from_ssd_with(ssd, &mut |c| {
            let fmu = Fmu::open(&c.source_path).map_err(|source| CosimError::Fmu {
                component: c.name.clone(),
                file: c.source_path.clone(),
                source: Box::new(ComponentError::from(source)),
            })?;
            Ok(Arc::new(fmu))
        })
    }

    /// The system of an SSD with each component's model given by `resolve`
    /// (an FMU, or a model linked into this program): the same connections,
    /// parameter bindings, checks and steps whatever runs the components.
    pub fn from_ssd_with(
        ssd: &ssp::Ssd,
        resolve: &mut dyn FnMut(&ssp::Component) -> Result<Arc<dyn ComponentModel>>,
    ) -> Result<SystemSpec> {
        let mut components = Vec::new();
        for c in &ssd.components {
            let model = resolve(c)?;
            let mut spec = ComponentSpec {
                name: c.name.clone(),
                model,
                parameters: Vec::new(),
            };
            check_connectors(&spec, c, &ssd.file)?;
            for p in &c.parameters {
                let value = match &p.value {
                    ParameterValue::Real(x) => Value::Real(*x),
                    ParameterValue::Integer(i) => Value::Integer(*i),
                    ParameterValue::Boolean(b) => Value::Boolean(*b),
                    ParameterValue::String(s) => Value::String(s.clone()),
                };
                spec.bind(&p.name, value, &p.origin)?;
            }
            components.push(spec);
        }
        // The base step: the smallest of the components' default steps.
        let step_size = components
            .iter()
            .filter_map(|c| {
                c.model
                    .model_description()
                    .default_experiment
                    .as_ref()
                    .and_then(|d| d.step_size)
            })
            .filter(|h| *h > 0.0)
            .reduce(f64::min);
        let mut sys = SystemSpec {
            origin: ssd.origin.clone(),
            components,
            connections: Vec::new(),
            start_time: ssd.start_time,
            stop_time: ssd.stop_time,
            step_size: ssd.base_step.or(step_size),
            component_steps: Vec::new(),
            single_fmu: false,
        };
        for c in &ssd.connections {
            let from = sys.lookup(&c.start_element, &c.start_connector, &ssd.file, c.line)?;
            let to = sys.lookup(&c.end_element, &c.end_connector, &ssd.file, c.line)?;
            sys.connect(from, to, c.factor, c.offset)?;
        }
        for (name, step) in &ssd.component_steps {
            let idx = sys
                .component_index(name)
                .ok_or_else(|| CosimError::Component {
                    component: name.clone(),
                    message: "a ComponentStep annotation names no component of the system".into(),
                })?;
            sys.component_steps.push((idx, *step));
        }
        Ok(sys)
    }

    pub fn component_index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    fn lookup(&self, comp: &str, var: &str, file: &Path, line: usize) -> Result<(usize, usize)> {
        let ci = self.component_index(comp).ok_or_else(|| CosimError::Ssp {
            file: file.to_path_buf(),
            line,
            message: format!(
                "connection names component \"{comp}\", which the system does not have"
            ),
        })?;
        let vi = self.components[ci]
            .variables()
            .iter()
            .position(|v| v.name == var)
            .ok_or_else(|| CosimError::Variable {
                component: comp.to_string(),
                variable: var.to_string(),
                message: format!(
                    "no such variable in {} (connection at {}:{line})",
                    self.components[ci].model.location().display(),
                    file.display()
                ),
            })?;
        Ok((ci, vi))
    }

    /// Adds a checked connection: an output (or calculated parameter) into an
    /// input of the same type class, at most one source per input.
    pub fn connect(
        &mut self,
        from: (usize, usize),
        to: (usize, usize),
        factor: f64,
        offset: f64,
    ) -> Result<()> {
        let (src_c, dst_c) = (&self.components[from.0], &self.components[to.0]);
        let (src, dst) = (&src_c.variables()[from.1], &dst_c.variables()[to.1]);
        let var_err = |c: &ComponentSpec, v: &Variable, message: String| CosimError::Variable {
            component: c.name.clone(),
            variable: v.name.clone(),
            message,
        };
        if !matches!(
            src.causality,
            Causality::Output | Causality::CalculatedParameter
        ) {
            return Err(var_err(
                src_c,
                src,
                format!(
                    "has causality {} and cannot be the start of a connection (outputs only)",
                    src.causality.as_str()
                ),
            ));
        }
        if dst.causality != Causality::Input {
            return Err(var_err(
                dst_c,
                dst,
                format!(
                    "has causality {} and cannot be the end of a connection (inputs only)",
                    dst.causality.as_str()
                ),
            ));
        }
        let (ts, td) = (type_class(src.var_type), type_class(dst.var_type));
        if ts != td {
            return Err(var_err(
                dst_c,
                dst,
                format!("is {td} but its source {}.{} is {ts}", src_c.name, src.name),
            ));
        }
        if (factor != 1.0 || offset != 0.0) && ts != "Real" {
            return Err(var_err(
                dst_c,
                dst,
                format!("a linear transformation needs Real variables, this connection is {ts}"),
            ));
        }
        if let Some(prev) = self.connections.iter().find(|c| c.to == to) {
            let p = &self.components[prev.from.0];
            return Err(var_err(
                dst_c,
                dst,
                format!(
                    "has two sources: {}.{} and {}.{}",
                    p.name,
                    p.variables()[prev.from.1].name,
                    src_c.name,
                    src.name
                ),
            ));
        }
        self.connections.push(ConnectionSpec {
            from,
            to,
            factor,
            offset,
        });
        Ok(())
    }

    /// Resolves `comp.var` (or a bare `var` in a single-FMU system).
    pub fn resolve(&self, qualified: &str) -> Result<(usize, usize)> {
        let index_in = |ci: usize, var: &str| {
            self.components[ci]
                .variables()
                .iter()
                .position(|v| v.name == var)
        };
        if self.single_fmu {
            // Bare names, as FMPy writes them; `component.variable` also works.
            let c = &self.components[0];
            let bare = index_in(0, qualified).or_else(|| {
                qualified
                    .strip_prefix(c.name.as_str())
                    .and_then(|rest| rest.strip_prefix('.'))
                    .and_then(|var| index_in(0, var))
            });
            return bare.map(|vi| (0, vi)).ok_or_else(|| CosimError::Variable {
                component: c.name.clone(),
                variable: qualified.to_string(),
                message: format!("no such variable in {}", c.model.location().display()),
            });
        }
        // Component and variable names may both contain '.' (FMI structured
        // names, a component called "a.b"): every split at a '.' whose left
        // side names a component is tried, the longest component name first.
        let mut candidates: Vec<(usize, &str)> = qualified
            .match_indices('.')
            .filter_map(|(at, _)| {
                let ci = self.component_index(&qualified[..at])?;
                Some((ci, &qualified[at + 1..]))
            })
            .collect();
        candidates.sort_by_key(|(ci, _)| std::cmp::Reverse(self.components[*ci].name.len()));
        if let Some(found) = candidates
            .iter()
            .find_map(|&(ci, var)| index_in(ci, var).map(|vi| (ci, vi)))
        {
            return Ok(found);
        }
        match candidates.first() {
            Some(&(ci, var)) => {
                let c = &self.components[ci];
                Err(CosimError::Variable {
                    component: c.name.clone(),
                    variable: var.to_string(),
                    message: format!("no such variable in {}", c.model.location().display()),
                })
            }
            None => {
                let names: Vec<&str> = self.components.iter().map(|c| c.name.as_str()).collect();
                Err(CosimError::Usage(format!(
                    "\"{qualified}\": no component of the system is named by its part before a '.' \
                     (components: {}); write component.variable",
                    names.join(", ")
                )))
            }
        }
    }

    /// Applies `comp.var=value` assignments (as `--set` gives them):
    /// structural parameters first, so an array's literal is checked
    /// against the extents they give whatever the order on the command line.
    pub fn set_all_from_text(&mut self, assignments: &[String]) -> Result<()> {
        let structural = |sys: &SystemSpec, a: &str| {
            a.split_once('=')
                .and_then(|(lhs, _)| sys.resolve(lhs.trim()).ok())
                .is_some_and(|(ci, vi)| {
                    sys.components[ci].variables()[vi].causality == Causality::StructuralParameter
                })
        };
        let (first, rest): (Vec<&String>, Vec<&String>) =
            assignments.iter().partition(|a| structural(self, a));
        for a in first.into_iter().chain(rest) {
            self.set_from_text(a)?;
        }
        Ok(())
    }

    /// Applies `comp.var=value` (as `--set` gives it). An array variable
    /// takes a literal of every element, nested (`[[1, 2], [3, 4]]`) or flat
    /// in row-major order (`[1, 2, 3, 4]`); Binary takes hex digits.
    pub fn set_from_text(&mut self, assignment: &str) -> Result<()> {
        let (lhs, rhs) = assignment.split_once('=').ok_or_else(|| {
            CosimError::Usage(format!(
                "--set \"{assignment}\": expected component.variable=value"
            ))
        })?;
        let (ci, vi) = self.resolve(lhs.trim())?;
        let expected = if self.components[ci].variables()[vi].is_array {
            Some(self.shape(ci, vi)?)
        } else {
            None
        };
        let comp = &mut self.components[ci];
        let var = &comp.variables()[vi];
        let refuse = |message: String| CosimError::Variable {
            component: comp.name.clone(),
            variable: var.name.clone(),
            message,
        };
        if var.var_type == VarType::Clock {
            return Err(refuse(
                "is a Clock; clocked (FMI 3 scheduled and event) co-simulation is not supported, so it cannot be set"
                    .into(),
            ));
        }
        let literal = rhs.trim_start().starts_with('[');
        let value = if let Some(expected) = expected {
            if !literal {
                return Err(refuse(format!(
                    "is a {}; give every element as an array literal, e.g. {}=[1, 2, 3]",
                    array_text(var, &expected),
                    var.name
                )));
            }
            let (shape, items) = Value::parse_array(var.var_type, rhs)
                .map_err(|e| refuse(format!("\"{}\": {e}", rhs.trim())))?;
            let count: usize = expected.iter().product();
            let flat = shape.len() == 1 && shape[0] == count;
            if shape != expected && !flat {
                return Err(refuse(format!(
                    "has shape {} ({} elements), the literal has shape {} ({} elements)",
                    fmi_import::value::shape_text(&expected),
                    count,
                    fmi_import::value::shape_text(&shape),
                    items.len()
                )));
            }
            Value::Array(items)
        } else {
            if literal {
                return Err(refuse(format!(
                    "is a scalar {:?}, \"{}\" is an array literal",
                    var.var_type,
                    rhs.trim()
                )));
            }
            Value::parse(var.var_type, rhs).ok_or_else(|| {
                refuse(format!(
                    "\"{rhs}\" is not a valid {:?} value{}",
                    var.var_type,
                    match var.var_type {
                        VarType::Binary => " (hex digits, e.g. 0x00ff)",
                        t if fmi_import::value::integer_range(t).is_some() => {
                            " (an integer within the type's range)"
                        }
                        _ => "",
                    }
                ))
            })?
        };
        let name = var.name.clone();
        comp.bind(&name, value, "--set")
    }

    /// The extents of variable `vi` of component `ci`, outermost first
    /// (empty for a scalar). A dimension given by a structural parameter
    /// (or constant) takes the value bound to it (`--set`, an SSP binding),
    /// else its start value.
    pub fn shape(&self, ci: usize, vi: usize) -> Result<Vec<usize>> {
        let c = &self.components[ci];
        let var = &c.variables()[vi];
        let refuse = |message: String| CosimError::Variable {
            component: c.name.clone(),
            variable: var.name.clone(),
            message,
        };
        var.dimensions
            .iter()
            .map(|d| match *d {
                Dimension::Fixed(n) => usize::try_from(n)
                    .map_err(|_| refuse(format!("dimension {n} is too large"))),
                Dimension::Variable(vr) => {
                    let (pi, p) = c
                        .variables()
                        .iter()
                        .enumerate()
                        .find(|(_, v)| v.value_reference == vr && v.alias_of.is_none())
                        .ok_or_else(|| {
                            refuse(format!(
                                "a dimension names valueReference {vr}, which no variable of {} has",
                                c.model.location().display()
                            ))
                        })?;
                    let bound = c.parameters.iter().find(|(i, _, _)| *i == pi);
                    let value = match bound {
                        Some((_, v, _)) => Some(v.clone()),
                        None => p
                            .start
                            .as_deref()
                            .and_then(|s| Value::parse(p.var_type, s)),
                    };
                    let n = value.as_ref().and_then(Value::as_i128).ok_or_else(|| {
                        refuse(format!(
                            "its dimension is the value of {} ({:?}), which has no integer value to size it",
                            p.name, p.var_type
                        ))
                    })?;
                    usize::try_from(n).map_err(|_| {
                        refuse(format!("its dimension {} = {n} is not a valid size", p.name))
                    })
                }
            })
            .collect()
    }

    /// A variable to record (`--outputs`): as [`SystemSpec::resolve`]; an
    /// array is recorded whole, so an element names its array in the error.
    pub fn resolve_output(&self, qualified: &str) -> Result<(usize, usize)> {
        let e = match self.resolve(qualified) {
            Ok(found) => return Ok(found),
            Err(e) => e,
        };
        match self.resolve_element(qualified) {
            Ok(Some((ci, vi, _))) => Err(CosimError::Variable {
                component: self.components[ci].name.clone(),
                variable: qualified.to_string(),
                message: format!(
                    "is an element of the array {}; arrays are recorded whole: name {} to record every element",
                    self.column_name(ci, vi),
                    self.column_name(ci, vi)
                ),
            }),
            Ok(None) => Err(e),
            Err(element) => Err(element),
        }
    }

    /// An element `name[i]` / `name[i,j]` (1-based, as the result columns
    /// are named) of an array variable: its component, variable and
    /// row-major index. `Ok(None)` when `text` has no `[...]` suffix or its
    /// base names no array; an index out of the shape is an error.
    pub fn resolve_element(&self, text: &str) -> Result<Option<(usize, usize, usize)>> {
        let Some((base, rest)) = text.trim().rsplit_once('[') else {
            return Ok(None);
        };
        let Some(list) = rest.strip_suffix(']') else {
            return Ok(None);
        };
        let Ok((ci, vi)) = self.resolve(base) else {
            return Ok(None);
        };
        let c = &self.components[ci];
        let var = &c.variables()[vi];
        if !var.is_array {
            return Ok(None);
        }
        let shape = self.shape(ci, vi)?;
        let bad = |message: String| CosimError::Variable {
            component: c.name.clone(),
            variable: var.name.clone(),
            message,
        };
        let index: Vec<usize> = list
            .split(',')
            .map(|i| i.trim().parse::<usize>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad(format!("\"{text}\": the indices are not whole numbers")))?;
        if index.len() != shape.len() || index.iter().zip(&shape).any(|(i, n)| *i < 1 || i > n) {
            return Err(bad(format!(
                "\"{text}\" is not an element of this {} (indices start at 1)",
                array_text(var, &shape)
            )));
        }
        let flat = index
            .iter()
            .zip(&shape)
            .fold(0, |acc, (i, n)| acc * n + (i - 1));
        Ok(Some((ci, vi, flat)))
    }

    /// The column names of variable `vi` of component `ci` with shape
    /// `shape`: the variable's own name for a scalar, `name[i]` (1-based)
    /// and `name[i,j]` (row-major, the last index fastest) for an array.
    pub fn element_names(&self, ci: usize, vi: usize, shape: &[usize]) -> Vec<String> {
        let base = self.column_name(ci, vi);
        if shape.is_empty() {
            return vec![base];
        }
        let count: usize = shape.iter().product();
        let mut index = vec![1usize; shape.len()];
        let mut names = Vec::with_capacity(count);
        for _ in 0..count {
            let parts: Vec<String> = index.iter().map(|i| i.to_string()).collect();
            names.push(format!("{base}[{}]", parts.join(",")));
            for d in (0..shape.len()).rev() {
                if index[d] < shape[d] {
                    index[d] += 1;
                    break;
                }
                index[d] = 1;
            }
        }
        names
    }

    /// The display name of a variable: bare for a single FMU, else `component.variable`.
    pub fn column_name(&self, ci: usize, vi: usize) -> String {
        let c = &self.components[ci];
        if self.single_fmu {
            c.variables()[vi].name.clone()
        } else {
            format!("{}.{}", c.name, c.variables()[vi].name)
        }
    }
}

impl ComponentSpec {
    /// Binds a start/parameter value, checking the variable can take it.
    pub fn bind(&mut self, name: &str, value: Value, origin: &str) -> Result<()> {
        let err = |message: String| CosimError::Variable {
            component: self.name.clone(),
            variable: name.to_string(),
            message: format!("{message} ({origin})"),
        };
        let vi = self
            .variables()
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| {
                err(format!(
                    "no such variable in {}",
                    self.model.location().display()
                ))
            })?;
        let var = &self.variables()[vi];
        let settable = matches!(
            var.causality,
            Causality::Parameter | Causality::Input | Causality::StructuralParameter
        ) || (var.causality == Causality::Local && var.start.is_some());
        if !settable || var.variability == fmi_import::Variability::Constant {
            return Err(err(format!(
                "is a {} {} variable and cannot be set",
                var.variability.as_str(),
                var.causality.as_str()
            )));
        }
        let elements: &[Value] = match &value {
            Value::Array(items) => items,
            v => std::slice::from_ref(v),
        };
        if matches!(value, Value::Array(_)) != var.is_array {
            return Err(err(format!(
                "is a {} and cannot take {value}",
                shape_text(var)
            )));
        }
        let class = type_class(var.var_type);
        let fits = |v: &Value| {
            matches!(
                (v, class),
                (Value::Real(_) | Value::Float32(_), "Real")
                    | (Value::Integer(_) | Value::UInt(_), "Real" | "Integer")
                    | (Value::Boolean(_), "Boolean")
                    | (Value::String(_), "String")
                    | (Value::Binary(_), "Binary")
                    | (Value::Integer(0 | 1) | Value::UInt(0 | 1), "Boolean")
            )
        };
        if let Some(v) = elements.iter().find(|v| !fits(v)) {
            return Err(err(format!("is {class} and cannot take {v:?}")));
        }
        self.parameters.retain(|(i, _, _)| *i != vi);
        self.parameters.push((vi, value, origin.to_string()));
        Ok(())
    }
}

fn check_connectors(spec: &ComponentSpec, c: &ssp::Component, file: &Path) -> Result<()> {
    for con in &c.connectors {
        let var = spec
            .variables()
            .iter()
            .find(|v| v.name == con.name)
            .ok_or_else(|| CosimError::Variable {
                component: c.name.clone(),
                variable: con.name.clone(),
                message: format!(
                    "connector declared at {}:{} but {} has no such variable",
                    file.display(),
                    con.line,
                    spec.model.location().display()
                ),
            })?;
        let kind_ok = match con.kind.as_str() {
            "input" => var.causality == Causality::Input,
            "output" => var.causality == Causality::Output,
            "parameter" => matches!(
                var.causality,
                Causality::Parameter | Causality::StructuralParameter
            ),
            "calculatedParameter" => var.causality == Causality::CalculatedParameter,
            "inout" => matches!(var.causality, Causality::Input | Causality::Output),
            _ => true,
        };
        if !kind_ok {
            return Err(CosimError::Variable {
                component: c.name.clone(),
                variable: con.name.clone(),
                message: format!(
                    "connector kind \"{}\" ({}:{}) but the FMU's causality is {}",
                    con.kind,
                    file.display(),
                    con.line,
                    var.causality.as_str()
                ),
            });
        }
        if let Some(t) = &con.type_name {
            let class = type_class(var.var_type);
            let t_class = if t == "Enumeration" {
                "Integer"
            } else {
                t.as_str()
            };
            if class != t_class {
                return Err(CosimError::Variable {
                    component: c.name.clone(),
                    variable: con.name.clone(),
                    message: format!(
                        "connector type {t} ({}:{}) but the FMU's variable is {class}",
                        file.display(),
                        con.line
                    ),
                });
            }
        }
    }
    Ok(())
}

fn file_stem(p: &Path) -> String {
    p.file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("fmu")
        .to_string()
}

/// An array variable with its extents resolved, as a user reads it:
/// `Float64 array of shape [2,3]`.
pub fn array_text(v: &Variable, shape: &[usize]) -> String {
    format!(
        "{:?} array of shape {}",
        v.var_type,
        fmi_import::value::shape_text(shape)
    )
}

/// A variable's type and shape as a user reads it: `Float64`, `Float64[3]`,
/// `Float64[2,2]`, `UInt64[n]` (a dimension given by the variable of value
/// reference n shows as `vr n`).
pub fn shape_text(v: &Variable) -> String {
    let t = format!("{:?}", v.var_type);
    if v.dimensions.is_empty() {
        return t;
    }
    let dims: Vec<String> = v
        .dimensions
        .iter()
        .map(|d| match d {
            Dimension::Fixed(n) => n.to_string(),
            Dimension::Variable(vr) => format!("vr {vr}"),
        })
        .collect();
    format!("{t}[{}] array", dims.join(","))
}
