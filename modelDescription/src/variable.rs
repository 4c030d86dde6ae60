//! One model variable: everything the XML writers, the C-API dispatch and the
//! documentation need to know about it.

use crate::units::{AxisQuantity, Unit};

/// The value type. FMI 2.0 names are `Real`, `Integer`, `Boolean`; FMI 3.0
/// names are `Float64`, `Int32`, `Boolean`. The storage types are the same.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

/// Causality, variability and initial, spelled as the XML spells them.
/// Geometry ("structural" in the FMU interface spec) is written as
/// `parameter` with `variability="fixed"` in both standards: FMI 3.0's
/// `structuralParameter` is meant for parameters that change array sizes and
/// may only be set in Configuration Mode, which no importer of ours uses.
pub use fmi_schema::{Causality, Initial, Variability};

impl VarType {
    /// The type in the shared vocabulary (its element names per standard).
    pub fn schema(self) -> fmi_schema::VariableType {
        match self {
            VarType::Real => fmi_schema::VariableType::Float64,
            VarType::Integer => fmi_schema::VariableType::Int32,
            VarType::Boolean => fmi_schema::VariableType::Boolean,
        }
    }
}

/// A start value, typed like the variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Start {
    pub fn var_type(&self) -> VarType {
        match self {
            Start::Real(_) => VarType::Real,
            Start::Integer(_) => VarType::Integer,
            Start::Boolean(_) => VarType::Boolean,
        }
    }
}

/// Which knowns an output depends on (FMI `dependencies` attribute), as value
/// references of inputs. `None` means "no direct dependency" (written as an
/// empty list): the usual case of a sampled model whose outputs are set by
/// `doStep` and hold until the next step.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Dependencies {
    #[default]
    None,
    On(Vec<u32>),
}

/// One scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` writes no `initial` attribute (inputs, where FMI forbids it).
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub unit: Option<&'static Unit>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: the inputs they depend on directly at a communication point.
    pub output_dependencies: Dependencies,
    /// For outputs: the inputs their value after initialization depends on.
    pub initial_dependencies: Dependencies,
}

impl Variable {
    fn new(name: &'static str, var_type: VarType, description: &'static str) -> Self {
        Variable {
            name,
            value_reference: 0,
            var_type,
            causality: Causality::Local,
            variability: match var_type {
                VarType::Real => Variability::Continuous,
                _ => Variability::Discrete,
            },
            initial: Some(Initial::Calculated),
            start: None,
            unit: None,
            display_unit: None,
            description,
            min: None,
            max: None,
            output_dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    }

    /// A `Real` (FMI 3.0 `Float64`) variable; pick its role with `input()`,
    /// `output()`, `fixed()` or `tunable()`.
    pub fn real(name: &'static str, description: &'static str) -> Self {
        Self::new(name, VarType::Real, description)
    }

    /// An `Integer` (FMI 3.0 `Int32`) variable.
    pub fn integer(name: &'static str, description: &'static str) -> Self {
        Self::new(name, VarType::Integer, description)
    }

    /// A `Boolean` variable.
    pub fn boolean(name: &'static str, description: &'static str) -> Self {
        Self::new(name, VarType::Boolean, description)
    }

    /// Value reference; the `variable_table!` macro sets it from the constant.
    pub fn with_vr(mut self, vr: u32) -> Self {
        self.value_reference = vr;
        self
    }

    /// An input. Real inputs are continuous, Integer/Boolean ones discrete.
    pub fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self.variability = match self.var_type {
            VarType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        };
        self.initial = None;
        self
    }

    /// An output, `initial="calculated"`. Real outputs are continuous unless
    /// `discrete()` is called.
    pub fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self.variability = match self.var_type {
            VarType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        };
        self.initial = Some(Initial::Calculated);
        self.start = None;
        self
    }

    /// A sampled output that only changes at communication points (a
    /// controller output held between its cycles).
    pub fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    /// A parameter that may only be set before the end of initialization
    /// (geometry, limits, sample time).
    pub fn fixed(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self
    }

    /// A parameter that may also be changed between steps (gains, admittance).
    pub fn tunable(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self.initial = Some(Initial::Exact);
        self
    }

    pub fn start_real(mut self, v: f64) -> Self {
        self.start = Some(Start::Real(v));
        self
    }

    pub fn start_integer(mut self, v: i32) -> Self {
        self.start = Some(Start::Integer(v));
        self
    }

    pub fn start_bool(mut self, v: bool) -> Self {
        self.start = Some(Start::Boolean(v));
        self
    }

    pub fn unit(mut self, unit: &'static Unit) -> Self {
        self.unit = Some(unit);
        self
    }

    /// The unit with its first display unit (e.g. `rad` shown in `deg`).
    pub fn unit_displayed(mut self, unit: &'static Unit, display: &'static str) -> Self {
        self.unit = Some(unit);
        self.display_unit = Some(display);
        self
    }

    /// The unit (and display unit) of `quantity` on a translation
    /// (`rotation == false`) or a rotation: see [`AxisQuantity::unit`].
    pub fn axis_unit(mut self, quantity: AxisQuantity, rotation: bool) -> Self {
        let (unit, display) = quantity.unit(rotation);
        self.unit = Some(unit);
        self.display_unit = display;
        self
    }

    pub fn min(mut self, v: f64) -> Self {
        self.min = Some(v);
        self
    }

    pub fn max(mut self, v: f64) -> Self {
        self.max = Some(v);
        self
    }

    /// Direct feedthrough from these inputs (at communication points).
    pub fn depends_on(mut self, inputs: &[u32]) -> Self {
        self.output_dependencies = Dependencies::On(inputs.to_vec());
        self
    }

    /// The value after initialization depends on these inputs.
    pub fn initially_depends_on(mut self, inputs: &[u32]) -> Self {
        self.initial_dependencies = Dependencies::On(inputs.to_vec());
        self
    }

    /// May an importer set this variable before `exitInitializationMode`?
    pub fn settable_before_init(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Parameter)
            && self.variability != Variability::Constant
    }

    /// May an importer set this variable between steps?
    pub fn settable_in_step(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// Declares the value-reference constants of one FMU and the function that
/// lists its variables, from one list, so the two cannot drift apart:
///
/// ```
/// use model_description::{variable_table, Variable, units};
/// variable_table! {
///     /// Input signal.
///     U = 1 => Variable::real("u", "Input signal").input().start_real(0.0);
///     Y = 2 => Variable::real("y", "Output").output().unit(&units::METRE);
/// }
/// assert_eq!(variables()[1].value_reference, Y);
/// ```
#[macro_export]
macro_rules! variable_table {
    ($( $(#[$meta:meta])* $konst:ident = $vr:literal => $builder:expr ; )*) => {
        $( $(#[$meta])* pub const $konst: u32 = $vr; )*

        /// Every variable of this FMU, in value-reference order of declaration.
        pub fn variables() -> ::std::vec::Vec<$crate::Variable> {
            ::std::vec![ $( ($builder).with_vr($konst) ),* ]
        }
    };
}
