//! The modelDescription.xml vocabulary of FMI 2.0 and FMI 3.0, written once
//! for the writer (`model_description`) and the reader (`fmi_import`): the
//! enumerations with their XML spellings, the variable types with their
//! element names per standard, and the table of legal combinations of
//! causality, variability and initial (FMI 2.0.4 section 2.2.7, FMI 3.0.2
//! section 2.4.7.4, as FMPy's validation applies it).

mod combinations;

pub use combinations::{
    check as check_combination, default_initial, legal_initials, CombinationError,
};

/// Declares an enumeration and its XML spellings from one list.
macro_rules! vocabulary {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $variant:ident = $xml:literal,)* }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $($(#[$vm])* $variant,)*
        }

        impl $name {
            /// Every value, in the standard's order.
            pub const ALL: &'static [$name] = &[$($name::$variant),*];

            /// The attribute value as the XML writes it.
            pub const fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $xml,)*
                }
            }

            /// The value an attribute spells, `None` for anything else.
            pub fn from_xml(text: &str) -> Option<$name> {
                match text {
                    $($xml => Some($name::$variant),)*
                    _ => None,
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

/// The FMI major version of a modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    V2,
    V3,
}

vocabulary! {
    /// `causality`. `structuralParameter` is FMI 3.0 only.
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        StructuralParameter = "structuralParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
}

vocabulary! {
    /// `variability`.
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
}

vocabulary! {
    /// `initial`.
    Initial {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
}

vocabulary! {
    /// The kinds of `dependenciesKind` (FMI 2.0 and 3.0; `independent` is
    /// FMI 3.0 only).
    DependenciesKind {
        Dependent = "dependent",
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Independent = "independent",
    }
}

/// The type of a variable. FMI 2.0 `Real` is `Float64` and `Integer` is
/// `Int32`; FMI 2.0 knows only those, `Boolean`, `String` and `Enumeration`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    Float64,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    /// FMI 2: an fmi2Integer; FMI 3: an fmi3Int64.
    Enumeration,
    Binary,
    Clock,
}

impl VariableType {
    /// Every type.
    pub const ALL: [VariableType; 15] = [
        VariableType::Float64,
        VariableType::Float32,
        VariableType::Int8,
        VariableType::UInt8,
        VariableType::Int16,
        VariableType::UInt16,
        VariableType::Int32,
        VariableType::UInt32,
        VariableType::Int64,
        VariableType::UInt64,
        VariableType::Boolean,
        VariableType::String,
        VariableType::Enumeration,
        VariableType::Binary,
        VariableType::Clock,
    ];

    /// The type's element name in the standard's XML: FMI 2.0's type
    /// element inside `ScalarVariable`, FMI 3.0's variable element. Types
    /// FMI 2.0 does not have are `None` there.
    pub const fn element_name(self, version: FmiVersion) -> Option<&'static str> {
        use VariableType::*;
        Some(match (self, version) {
            (Float64, FmiVersion::V2) => "Real",
            (Int32, FmiVersion::V2) => "Integer",
            (Boolean, _) => "Boolean",
            (String, _) => "String",
            (Enumeration, _) => "Enumeration",
            (_, FmiVersion::V2) => return None,
            (Float64, _) => "Float64",
            (Float32, _) => "Float32",
            (Int8, _) => "Int8",
            (UInt8, _) => "UInt8",
            (Int16, _) => "Int16",
            (UInt16, _) => "UInt16",
            (Int32, _) => "Int32",
            (UInt32, _) => "UInt32",
            (Int64, _) => "Int64",
            (UInt64, _) => "UInt64",
            (Binary, _) => "Binary",
            (Clock, _) => "Clock",
        })
    }

    /// The type's name for messages: its element name in `version`, or
    /// FMI 3.0's name for a type FMI 2.0 does not have.
    pub const fn xml_name(self, version: FmiVersion) -> &'static str {
        match self.element_name(version) {
            Some(name) => name,
            None => match self.element_name(FmiVersion::V3) {
                Some(name) => name,
                None => "?",
            },
        }
    }

    /// The type an element name of the standard's XML spells.
    pub fn from_xml(version: FmiVersion, name: &str) -> Option<VariableType> {
        VariableType::ALL
            .into_iter()
            .find(|t| t.element_name(version) == Some(name))
    }

    /// Floating-point types (values exchanged as f64).
    pub fn is_real(self) -> bool {
        matches!(self, VariableType::Float64 | VariableType::Float32)
    }

    /// Integer and enumeration types (values exchanged as i64).
    pub fn is_integer(self) -> bool {
        use VariableType::*;
        matches!(
            self,
            Int8 | UInt8 | Int16 | UInt16 | Int32 | UInt32 | Int64 | UInt64 | Enumeration
        )
    }

    /// The variability a variable of this type has when the XML gives
    /// none: continuous for floating-point types, discrete otherwise.
    pub fn default_variability(self) -> Variability {
        if self.is_real() {
            Variability::Continuous
        } else {
            Variability::Discrete
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_read_back() {
        for c in Causality::ALL {
            assert_eq!(Causality::from_xml(c.as_str()), Some(*c));
        }
        for v in Variability::ALL {
            assert_eq!(Variability::from_xml(v.as_str()), Some(*v));
        }
        for i in Initial::ALL {
            assert_eq!(Initial::from_xml(i.as_str()), Some(*i));
        }
        for k in DependenciesKind::ALL {
            assert_eq!(DependenciesKind::from_xml(k.as_str()), Some(*k));
        }
        assert_eq!(Causality::from_xml("Input"), None);
        for version in [FmiVersion::V2, FmiVersion::V3] {
            for t in VariableType::ALL {
                if let Some(name) = t.element_name(version) {
                    assert_eq!(VariableType::from_xml(version, name), Some(t));
                }
            }
        }
        assert_eq!(
            VariableType::Float64.element_name(FmiVersion::V2),
            Some("Real")
        );
        assert_eq!(
            VariableType::Int32.element_name(FmiVersion::V3),
            Some("Int32")
        );
        assert_eq!(VariableType::UInt8.element_name(FmiVersion::V2), None);
        assert_eq!(VariableType::UInt8.xml_name(FmiVersion::V2), "UInt8");
    }
}
