//! Forward-mode automatic differentiation for the body kinematics.
//!
//! The kinematics of every body is written once, generic over [`Real`], and
//! evaluated with three number types:
//! - `f64`: values;
//! - [`Dual4`]: value and the four partial derivatives `d/dX_k` (gives the
//!   Jacobians of every centre of mass and body rotation);
//! - [`Jet2`]: a second-order Taylor polynomial along `X(t) = X + t X'`
//!   (gives the velocity-product accelerations `Jdot X'` without any second
//!   partial derivatives).
//!
//! All types are `Copy` and fixed size: nothing allocates.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the body kinematics needs.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    fn cst(v: f64) -> Self;
    fn value(self) -> f64;
    fn sqrt(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
}

impl Real for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
}

/// A value with four tangents: `v + Σ d_k ε_k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual4 {
    pub v: f64,
    pub d: [f64; 4],
}

impl Dual4 {
    /// The k-th independent variable with value `v`.
    #[inline(always)]
    pub fn var(v: f64, k: usize) -> Dual4 {
        let mut d = [0.0; 4];
        d[k] = 1.0;
        Dual4 { v, d }
    }
}

#[inline(always)]
fn zip4(a: [f64; 4], b: [f64; 4], f: impl Fn(f64, f64) -> f64) -> [f64; 4] {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])]
}

impl Add for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    fn add(self, o: Dual4) -> Dual4 {
        Dual4 {
            v: self.v + o.v,
            d: zip4(self.d, o.d, |a, b| a + b),
        }
    }
}
impl Sub for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    fn sub(self, o: Dual4) -> Dual4 {
        Dual4 {
            v: self.v - o.v,
            d: zip4(self.d, o.d, |a, b| a - b),
        }
    }
}
impl Mul for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    #[allow(clippy::suspicious_arithmetic_impl)] // the product rule has a sum
    fn mul(self, o: Dual4) -> Dual4 {
        let (a, b) = (self.v, o.v);
        Dual4 {
            v: a * b,
            d: zip4(self.d, o.d, |da, db| a * db + da * b),
        }
    }
}
impl Div for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    fn div(self, o: Dual4) -> Dual4 {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        Dual4 {
            v,
            d: zip4(self.d, o.d, |da, db| (da - v * db) * inv),
        }
    }
}
impl Neg for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    fn neg(self) -> Dual4 {
        Dual4 {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl Add<f64> for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    fn add(self, o: f64) -> Dual4 {
        Dual4 {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Mul<f64> for Dual4 {
    type Output = Dual4;
    #[inline(always)]
    fn mul(self, o: f64) -> Dual4 {
        Dual4 {
            v: self.v * o,
            d: self.d.map(|x| x * o),
        }
    }
}
impl Real for Dual4 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Dual4 { v, d: [0.0; 4] }
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        let k = 0.5 / s;
        Dual4 {
            v: s,
            d: self.d.map(|x| x * k),
        }
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (
            Dual4 {
                v: s,
                d: self.d.map(|x| x * c),
            },
            Dual4 {
                v: c,
                d: self.d.map(|x| -x * s),
            },
        )
    }
}

/// Truncated Taylor polynomial `c0 + c1 t + c2 t²` (c1 is the first time
/// derivative, `2 c2` the second).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet2 {
    pub c: [f64; 3],
}

impl Jet2 {
    /// `value + rate · t`.
    #[inline(always)]
    pub fn line(value: f64, rate: f64) -> Jet2 {
        Jet2 {
            c: [value, rate, 0.0],
        }
    }
}

impl Add for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn add(self, o: Jet2) -> Jet2 {
        let (a, b) = (self.c, o.c);
        Jet2 {
            c: [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
        }
    }
}
impl Sub for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn sub(self, o: Jet2) -> Jet2 {
        let (a, b) = (self.c, o.c);
        Jet2 {
            c: [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
        }
    }
}
impl Mul for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn mul(self, o: Jet2) -> Jet2 {
        let (a, b) = (self.c, o.c);
        Jet2 {
            c: [
                a[0] * b[0],
                a[0] * b[1] + a[1] * b[0],
                a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
            ],
        }
    }
}
impl Div for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn div(self, o: Jet2) -> Jet2 {
        let (a, b) = (self.c, o.c);
        let inv = 1.0 / b[0];
        let c0 = a[0] * inv;
        let c1 = (a[1] - c0 * b[1]) * inv;
        let c2 = (a[2] - c0 * b[2] - c1 * b[1]) * inv;
        Jet2 { c: [c0, c1, c2] }
    }
}
impl Neg for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn neg(self) -> Jet2 {
        Jet2 {
            c: self.c.map(|x| -x),
        }
    }
}
impl Add<f64> for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn add(self, o: f64) -> Jet2 {
        Jet2 {
            c: [self.c[0] + o, self.c[1], self.c[2]],
        }
    }
}
impl Mul<f64> for Jet2 {
    type Output = Jet2;
    #[inline(always)]
    fn mul(self, o: f64) -> Jet2 {
        Jet2 {
            c: self.c.map(|x| x * o),
        }
    }
}
impl Real for Jet2 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Jet2 { c: [v, 0.0, 0.0] }
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self.c[0]
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s0 = self.c[0].sqrt();
        let k = 0.5 / s0;
        let s1 = self.c[1] * k;
        let s2 = (self.c[2] - s1 * s1) * k;
        Jet2 { c: [s0, s1, s2] }
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.c[0].sin_cos();
        let (a1, a2) = (self.c[1], self.c[2]);
        let h = 0.5 * a1 * a1;
        (
            Jet2 {
                c: [s, a1 * c, a2 * c - h * s],
            },
            Jet2 {
                c: [c, -a1 * s, -a2 * s - h * c],
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Real>(x: T, y: T) -> T {
        let (s, c) = (x * y).sin_cos();
        (x * x + y * 0.3).sqrt() * s / (c + 2.0) - y
    }

    #[test]
    fn dual_matches_central_differences() {
        let (x, y) = (0.7, -0.4);
        let d = f(Dual4::var(x, 0), Dual4::var(y, 1));
        let h = 1e-6;
        let fx = (f(x + h, y) - f(x - h, y)) / (2.0 * h);
        let fy = (f(x, y + h) - f(x, y - h)) / (2.0 * h);
        assert!((d.v - f(x, y)).abs() < 1e-15);
        assert!((d.d[0] - fx).abs() < 1e-8, "{} vs {fx}", d.d[0]);
        assert!((d.d[1] - fy).abs() < 1e-8);
        assert_eq!(d.d[2], 0.0);
    }

    #[test]
    fn jet_matches_second_difference() {
        let (x, y, vx, vy) = (0.7, -0.4, 0.3, -1.1);
        let j = f(Jet2::line(x, vx), Jet2::line(y, vy));
        let g = |t: f64| f(x + vx * t, y + vy * t);
        let h = 1e-4;
        let d1 = (g(h) - g(-h)) / (2.0 * h);
        let d2 = (g(h) - 2.0 * g(0.0) + g(-h)) / (h * h);
        assert!((j.c[1] - d1).abs() < 1e-7);
        assert!((2.0 * j.c[2] - d2).abs() < 1e-5, "{} vs {d2}", 2.0 * j.c[2]);
    }
}
