//! SI units used by the project's FMUs, with their display units.
//!
//! Each unit is declared once here; the XML writers emit `UnitDefinitions`
//! for exactly the units the variables of an FMU use.

/// A display unit: `display = factor * value + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// A unit and its exponents of the SI base units (FMI `BaseUnit`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub rad: i8,
    /// `value_SI = factor * value` (1 for SI units; pi/180 for `deg`).
    pub factor: f64,
    pub display_units: &'static [DisplayUnit],
}

const fn unit(name: &'static str, kg: i8, m: i8, s: i8, a: i8, rad: i8) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        a,
        rad,
        factor: 1.0,
        display_units: &[],
    }
}

/// 180/pi, the factor from rad to deg (checked against `std` in the tests).
pub const DEG_PER_RAD: f64 = 57.295_779_513_082_32;

pub const DEGREE: DisplayUnit = DisplayUnit {
    name: "deg",
    factor: DEG_PER_RAD,
    offset: 0.0,
};
pub const MILLIMETRE: DisplayUnit = DisplayUnit {
    name: "mm",
    factor: 1000.0,
    offset: 0.0,
};
pub const DEGREE_PER_SECOND: DisplayUnit = DisplayUnit {
    name: "deg/s",
    factor: DEG_PER_RAD,
    offset: 0.0,
};
pub const MILLISECOND: DisplayUnit = DisplayUnit {
    name: "ms",
    factor: 1000.0,
    offset: 0.0,
};

pub const METRE: Unit = Unit {
    display_units: &[MILLIMETRE],
    ..unit("m", 0, 1, 0, 0, 0)
};
pub const RADIAN: Unit = Unit {
    display_units: &[DEGREE],
    ..unit("rad", 0, 0, 0, 0, 1)
};
pub const SECOND: Unit = Unit {
    display_units: &[MILLISECOND],
    ..unit("s", 0, 0, 1, 0, 0)
};
pub const METRE_PER_SECOND: Unit = unit("m/s", 0, 1, -1, 0, 0);
pub const RADIAN_PER_SECOND: Unit = Unit {
    display_units: &[DEGREE_PER_SECOND],
    ..unit("rad/s", 0, 0, -1, 0, 1)
};
pub const KILOGRAM: Unit = unit("kg", 1, 0, 0, 0, 0);
pub const NEWTON: Unit = unit("N", 1, 1, -2, 0, 0);
pub const NEWTON_METRE: Unit = unit("N.m", 1, 2, -2, 0, 0);
/// Volt: kg m^2 s^-3 A^-1.
pub const VOLT: Unit = unit("V", 1, 2, -3, -1, 0);
/// Force per drive volt, N/V = m^-1 s A.
pub const NEWTON_PER_VOLT: Unit = unit("N/V", 0, -1, 1, 1, 0);
/// Degree as a unit of its own, for quantities the interface gives in
/// degrees (the Omega indices, `Omega_lim`): BaseUnit rad with factor pi/180.
pub const DEGREE_UNIT: Unit = Unit {
    factor: 0.017_453_292_519_943_295,
    ..unit("deg", 0, 0, 0, 0, 1)
};
/// Translational stiffness N/m.
pub const NEWTON_PER_METRE: Unit = unit("N/m", 1, 0, -2, 0, 0);
/// Translational damping N.s/m.
pub const NEWTON_SECOND_PER_METRE: Unit = unit("N.s/m", 1, 0, -1, 0, 0);
/// Rotational stiffness N.m/rad.
pub const NEWTON_METRE_PER_RADIAN: Unit = unit("N.m/rad", 1, 2, -2, 0, -1);
/// Rotational damping N.m.s/rad.
pub const NEWTON_METRE_SECOND_PER_RADIAN: Unit = unit("N.m.s/rad", 1, 2, -1, 0, -1);
/// Rotational inertia kg.m^2 (the admittance model's "mass" on angles).
pub const KILOGRAM_METRE_SQUARED: Unit = unit("kg.m2", 1, 2, 0, 0, 0);
/// A rate, 1/s.
pub const PER_SECOND: Unit = unit("1/s", 0, 0, -1, 0, 0);

/// A quantity along one generalized coordinate whose unit depends on whether
/// the coordinate is a translation or a rotation: a pose's position and
/// velocity, the conjugate force or moment, and the stiffness, damping and
/// inertia of a mass-spring-damper on that coordinate. Rotations are shown
/// in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisQuantity {
    Position,
    Velocity,
    Force,
    Stiffness,
    Damping,
    Inertia,
}

impl AxisQuantity {
    /// The unit and display unit on a translation (`rotation == false`) or
    /// a rotation.
    pub const fn unit(self, rotation: bool) -> (&'static Unit, Option<&'static str>) {
        match (self, rotation) {
            (AxisQuantity::Position, false) => (&METRE, None),
            (AxisQuantity::Position, true) => (&RADIAN, Some(DEGREE.name)),
            (AxisQuantity::Velocity, false) => (&METRE_PER_SECOND, None),
            (AxisQuantity::Velocity, true) => (&RADIAN_PER_SECOND, Some(DEGREE_PER_SECOND.name)),
            (AxisQuantity::Force, false) => (&NEWTON, None),
            (AxisQuantity::Force, true) => (&NEWTON_METRE, None),
            (AxisQuantity::Stiffness, false) => (&NEWTON_PER_METRE, None),
            (AxisQuantity::Stiffness, true) => (&NEWTON_METRE_PER_RADIAN, None),
            (AxisQuantity::Damping, false) => (&NEWTON_SECOND_PER_METRE, None),
            (AxisQuantity::Damping, true) => (&NEWTON_METRE_SECOND_PER_RADIAN, None),
            (AxisQuantity::Inertia, false) => (&KILOGRAM, None),
            (AxisQuantity::Inertia, true) => (&KILOGRAM_METRE_SQUARED, None),
        }
    }
}
