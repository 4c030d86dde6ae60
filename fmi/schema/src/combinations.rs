//! Which (causality, variability, initial) combinations the standards
//! allow: FMI 2.0.4 section 2.2.7 (the causality x variability table with
//! cases a-g and the table of `initial` per case), FMI 3.0.2 section
//! 2.4.7.4 (the same cases, plus `structuralParameter` like `parameter`).
//! FMPy's validation rejects every other combination.

use crate::{Causality, FmiVersion, Initial, Variability};

/// Why a combination is not allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CombinationError {
    /// No variable may have this causality with this variability.
    CausalityVariability {
        causality: Causality,
        variability: Variability,
    },
    /// The pair is legal but not with this `initial` (a missing `initial`
    /// always is: it takes the default).
    Initial {
        causality: Causality,
        variability: Variability,
        initial: Initial,
        allowed: &'static [Initial],
    },
    /// `structuralParameter` in an FMI 2.0 file.
    NotInVersion { causality: Causality },
}

impl std::fmt::Display for CombinationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CombinationError::CausalityVariability {
                causality,
                variability,
            } => write!(
                f,
                "causality=\"{causality}\" with variability=\"{variability}\" is not allowed"
            ),
            CombinationError::Initial {
                causality,
                variability,
                initial,
                allowed,
            } => {
                let allowed: Vec<&str> = allowed.iter().map(|i| i.as_str()).collect();
                if allowed.is_empty() {
                    write!(
                        f,
                        "initial=\"{initial}\" is not allowed with causality=\"{causality}\" and variability=\"{variability}\" (no initial may be given)"
                    )
                } else {
                    write!(
                        f,
                        "initial=\"{initial}\" is not allowed with causality=\"{causality}\" and variability=\"{variability}\" (allowed: {})",
                        allowed.join(", ")
                    )
                }
            }
            CombinationError::NotInVersion { causality } => {
                write!(f, "causality=\"{causality}\" is FMI 3.0 only")
            }
        }
    }
}

impl std::error::Error for CombinationError {}

use Initial::{Approx, Calculated, Exact};

/// The `initial` values a legal (causality, variability) allows, the
/// default first; `None` when the pair itself is illegal. An empty list
/// means no `initial` may be given (inputs, the independent variable).
pub fn legal_initials(
    causality: Causality,
    variability: Variability,
) -> Option<&'static [Initial]> {
    use Causality as C;
    use Variability as V;
    Some(match (causality, variability) {
        // (a) constants: only exact.
        (C::Output | C::Local, V::Constant) => &[Exact],
        // (b) parameters: only exact.
        (C::Parameter | C::StructuralParameter, V::Fixed | V::Tunable) => &[Exact],
        // (c) computed from parameters: calculated (default) or approx.
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => &[Calculated, Approx],
        // (d) inputs: no initial.
        (C::Input, V::Discrete | V::Continuous) => &[],
        // (e), (f) outputs and locals: calculated (default), exact or approx.
        (C::Output | C::Local, V::Discrete | V::Continuous) => &[Calculated, Exact, Approx],
        // (g) the independent variable: continuous, no initial.
        (C::Independent, V::Continuous) => &[],
        _ => return None,
    })
}

/// The `initial` a variable has when the XML gives none, if any.
pub fn default_initial(causality: Causality, variability: Variability) -> Option<Initial> {
    legal_initials(causality, variability).and_then(|l| l.first().copied())
}

/// Checks one variable's combination; `initial` as written (`None`: absent).
pub fn check(
    version: FmiVersion,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
) -> Result<(), CombinationError> {
    if version == FmiVersion::V2 && causality == Causality::StructuralParameter {
        return Err(CombinationError::NotInVersion { causality });
    }
    let allowed =
        legal_initials(causality, variability).ok_or(CombinationError::CausalityVariability {
            causality,
            variability,
        })?;
    match initial {
        Some(i) if !allowed.contains(&i) => Err(CombinationError::Initial {
            causality,
            variability,
            initial: i,
            allowed,
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_of_the_standard() {
        use Causality as C;
        use Variability as V;
        // The 7 x 5 grid: which pairs are legal at all (FMI 3.0 names).
        let legal = [
            (C::Parameter, [false, true, true, false, false]),
            (C::CalculatedParameter, [false, true, true, false, false]),
            (C::StructuralParameter, [false, true, true, false, false]),
            (C::Input, [false, false, false, true, true]),
            (C::Output, [true, false, false, true, true]),
            (C::Local, [true, true, true, true, true]),
            (C::Independent, [false, false, false, false, true]),
        ];
        for (c, row) in legal {
            for (v, ok) in Variability::ALL.iter().zip(row) {
                assert_eq!(legal_initials(c, *v).is_some(), ok, "{c} {v}");
            }
        }
        assert_eq!(default_initial(C::Parameter, V::Fixed), Some(Exact));
        assert_eq!(default_initial(C::Output, V::Continuous), Some(Calculated));
        assert_eq!(default_initial(C::Local, V::Tunable), Some(Calculated));
        assert_eq!(default_initial(C::Input, V::Continuous), None);
        assert!(check(FmiVersion::V3, C::Input, V::Continuous, Some(Exact)).is_err());
        assert!(check(FmiVersion::V3, C::Parameter, V::Tunable, Some(Calculated)).is_err());
        assert!(check(FmiVersion::V3, C::Output, V::Discrete, Some(Exact)).is_ok());
        assert!(check(FmiVersion::V2, C::StructuralParameter, V::Fixed, None).is_err());
        assert!(check(FmiVersion::V3, C::StructuralParameter, V::Fixed, None).is_ok());
        let e = check(FmiVersion::V2, C::Input, V::Fixed, None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "causality=\"input\" with variability=\"fixed\" is not allowed"
        );
    }
}
