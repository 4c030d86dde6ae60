//! The robot's coordinates and their names, declared once: the pose `X`, the
//! actuator lengths `q_ind`, the wrench on the platform, the neutral pose, the
//! 11 geometry names and a typed range for the joint limits.
//!
//! [`Pose`] and [`Joints`] are distinct types over the same `Vector4<f64>`, so
//! a pose cannot be passed where actuator lengths are expected:
//!
//! ```
//! use robot::{Joints, Pose, Robot};
//! let robot = Robot::paper();
//! let q: Joints = robot.ik(&Pose::NEUTRAL).unwrap().q;
//! let fk = robot.fk(&q, &Pose::NEUTRAL).unwrap();
//! assert!((fk.x - Pose::NEUTRAL).amax() < 1e-9);
//! ```
//!
//! ```compile_fail
//! use robot::{Joints, Pose, Robot};
//! let robot = Robot::paper();
//! let q = robot.ik(&Pose::NEUTRAL).unwrap().q;
//! // fk(q, guess) with the arguments swapped does not compile:
//! let _ = robot.fk(&Pose::NEUTRAL, &q);
//! ```
//!
//! Both dereference to the vector, so its methods (`norm`, indexing,
//! `iter`, `as_slice`) apply unchanged; arithmetic stays within one type.

use std::ops::{Add, AddAssign, Deref, DerefMut, Div, Mul, Neg, Sub, SubAssign};

use nalgebra::{Matrix4, Vector4};

/// Names of the pose coordinates `X = [x_m, z_m, theta, psi]` as the FMUs,
/// the CSV columns and the command lines spell them.
pub const POSE_AXES: [&str; 4] = ["x", "z", "theta", "psi"];
/// Names of the wrench components on the platform, conjugate to the pose
/// coordinates: `[Fx, Fz, My, Mz]` (N, N, N·m, N·m).
pub const WRENCH_AXES: [&str; 4] = ["Fx", "Fz", "My", "Mz"];
/// Whether pose axis `axis` (an index into [`POSE_AXES`]) is a rotation:
/// `x`, `z` are translations (m), `theta`, `psi` rotations (rad); the
/// conjugate wrench components (see [`WRENCH_AXES`]) are forces on the
/// first two and moments on the last two.
pub const fn is_rotation(axis: usize) -> bool {
    axis >= 2
}
/// Names of the 11 geometry parameters, in the spec's order of `RParam`
/// (and of [`crate::RParam::from_array`]).
pub const GEOMETRY_NAMES: [&str; 11] = [
    "R1", "R2", "R3", "d_s", "beta_FD", "beta_FI", "Rm1", "Rm2", "Rm3", "beta_MD", "beta_MI",
];

/// `a op b` for the four combinations of values and references.
macro_rules! binary {
    ($name:ident, $trait:ident, $method:ident, $op:tt) => {
        impl $trait for $name {
            type Output = $name;
            #[inline]
            fn $method(self, o: $name) -> $name {
                $name(self.0 $op o.0)
            }
        }
        impl $trait<&$name> for $name {
            type Output = $name;
            #[inline]
            fn $method(self, o: &$name) -> $name {
                $name(self.0 $op o.0)
            }
        }
        impl $trait<Vector4<f64>> for $name {
            type Output = $name;
            #[inline]
            fn $method(self, o: Vector4<f64>) -> $name {
                $name(self.0 $op o)
            }
        }
        impl $trait<&Vector4<f64>> for $name {
            type Output = $name;
            #[inline]
            fn $method(self, o: &Vector4<f64>) -> $name {
                $name(self.0 $op o)
            }
        }
        impl $trait<$name> for &$name {
            type Output = $name;
            #[inline]
            fn $method(self, o: $name) -> $name {
                $name(self.0 $op o.0)
            }
        }
        impl $trait<&$name> for &$name {
            type Output = $name;
            #[inline]
            fn $method(self, o: &$name) -> $name {
                $name(self.0 $op o.0)
            }
        }
    };
}

/// A 4x4 matrix (a Jacobian, a mass matrix) times the values: a plain
/// vector, as the product may be in the other coordinates.
macro_rules! matrix_product {
    ($name:ident, $m:ty, $v:ty) => {
        impl Mul<$v> for $m {
            type Output = Vector4<f64>;
            #[inline]
            fn mul(self, v: $v) -> Vector4<f64> {
                self * v.0
            }
        }
    };
}

macro_rules! coordinates {
    ($(#[$meta:meta])* $name:ident) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Default)]
        #[repr(transparent)]
        pub struct $name(pub Vector4<f64>);

        impl $name {
            #[inline]
            pub const fn new(a: f64, b: f64, c: f64, d: f64) -> $name {
                $name(Vector4::new(a, b, c, d))
            }

            #[inline]

            pub fn zeros() -> $name {
                $name(Vector4::zeros())
            }

            #[inline]

            pub fn from_fn(f: impl FnMut(usize, usize) -> f64) -> $name {
                $name(Vector4::from_fn(f))
            }

            /// The four values as an array.
            #[inline]
            pub const fn to_array(&self) -> [f64; 4] {
                self.0.data.0[0]
            }
        }

        impl Deref for $name {
            type Target = Vector4<f64>;
            #[inline]
            fn deref(&self) -> &Vector4<f64> {
                &self.0
            }
        }

        impl DerefMut for $name {
            #[inline]
            fn deref_mut(&mut self) -> &mut Vector4<f64> {
                &mut self.0
            }
        }

        impl From<Vector4<f64>> for $name {
            #[inline]
            fn from(v: Vector4<f64>) -> $name {
                $name(v)
            }
        }

        impl From<[f64; 4]> for $name {
            #[inline]
            fn from(v: [f64; 4]) -> $name {
                $name(Vector4::from(v))
            }
        }

        impl From<$name> for Vector4<f64> {
            #[inline]
            fn from(v: $name) -> Vector4<f64> {
                v.0
            }
        }

        impl From<$name> for [f64; 4] {
            #[inline]
            fn from(v: $name) -> [f64; 4] {
                v.to_array()
            }
        }

        binary!($name, Add, add, +);
        binary!($name, Sub, sub, -);

        impl Mul<f64> for &$name {
            type Output = $name;
            #[inline]
            fn mul(self, s: f64) -> $name {
                $name(self.0 * s)
            }
        }

        matrix_product!($name, Matrix4<f64>, $name);
        matrix_product!($name, Matrix4<f64>, &$name);
        matrix_product!($name, &Matrix4<f64>, $name);
        matrix_product!($name, &Matrix4<f64>, &$name);

        impl std::fmt::Display for $name {
            #[inline]
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                self.0.fmt(f)
            }
        }

        impl Div<f64> for $name {
            type Output = $name;
            #[inline]
            fn div(self, s: f64) -> $name {
                $name(self.0 / s)
            }
        }

        impl Mul<f64> for $name {
            type Output = $name;
            #[inline]
            fn mul(self, s: f64) -> $name {
                $name(self.0 * s)
            }
        }

        impl Mul<$name> for f64 {
            type Output = $name;
            #[inline]
            fn mul(self, v: $name) -> $name {
                $name(self * v.0)
            }
        }

        impl Neg for $name {
            type Output = $name;
            #[inline]
            fn neg(self) -> $name {
                $name(-self.0)
            }
        }

        impl AddAssign for $name {
            #[inline]
            fn add_assign(&mut self, o: $name) {
                self.0 += o.0;
            }
        }

        impl AddAssign<Vector4<f64>> for $name {
            #[inline]
            fn add_assign(&mut self, o: Vector4<f64>) {
                self.0 += o;
            }
        }

        impl SubAssign for $name {
            #[inline]
            fn sub_assign(&mut self, o: $name) {
                self.0 -= o.0;
            }
        }
    };
}

coordinates! {
    /// Pose `X = [x_m, z_m, theta, psi]` (m, m, rad, rad), also its rates
    /// `X'` and `X''` and generalised forces conjugate to it.
    Pose
}

coordinates! {
    /// Actuator lengths `q_ind = [q13, q23, q33, q42]` (m), also their rates
    /// and the actuator forces `tau` (N).
    Joints
}

impl Pose {
    /// The spec's neutral pose `[0, 0.75, 0, 0]`: the platform level and
    /// centred 0.75 m above the base (the start and rest pose of the study).
    pub const NEUTRAL: Pose = Pose::new(0.0, 0.75, 0.0, 0.0);
}

/// A closed interval `[min, max]` of a joint coordinate (m or rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointRange {
    pub min: f64,
    pub max: f64,
}

impl JointRange {
    #[inline]
    pub const fn new(min: f64, max: f64) -> JointRange {
        JointRange { min, max }
    }

    /// `min <= v <= max` (false for NaN).
    #[inline]
    pub fn contains(&self, v: f64) -> bool {
        v >= self.min && v <= self.max
    }

    /// `min < v < max` (false for NaN).
    #[inline]
    pub fn contains_strictly(&self, v: f64) -> bool {
        v > self.min && v < self.max
    }

    /// `v` moved into the range (NaN stays NaN; never panics).
    #[inline]
    pub fn clamp(&self, v: f64) -> f64 {
        if v < self.min {
            self.min
        } else if v > self.max {
            self.max
        } else {
            v
        }
    }

    /// `max - min`.
    #[inline]
    pub fn width(&self) -> f64 {
        self.max - self.min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_contains_its_ends_and_clamps_into_them() {
        let r = JointRange::new(0.6537, 0.9337);
        assert!(r.contains(0.6537) && r.contains(0.9337) && r.contains(0.8));
        assert!(!r.contains(0.65) && !r.contains(0.94) && !r.contains(f64::NAN));
        assert!(r.contains_strictly(0.8) && !r.contains_strictly(0.6537));
        assert_eq!(r.clamp(0.5), 0.6537);
        assert_eq!(r.clamp(1.0), 0.9337);
        assert_eq!(r.clamp(0.7), 0.7);
        assert!(r.clamp(f64::NAN).is_nan());
        assert!((r.width() - 0.28).abs() < 1e-15);
    }

    #[test]
    fn pose_arithmetic_is_the_vectors() {
        let a = Pose::new(1.0, 2.0, 3.0, 4.0);
        let b = Pose::from([0.5; 4]);
        assert_eq!((a + b).0, a.0 + b.0);
        assert_eq!((a - b * 2.0).to_array(), [0.0, 1.0, 2.0, 3.0]);
        assert_eq!(a[3], 4.0);
        assert_eq!(Pose::NEUTRAL.to_array(), [0.0, 0.75, 0.0, 0.0]);
    }
}
