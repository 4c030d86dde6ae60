//! First layer of the outer loop: the diagonal admittance model
//! `DeltaX(s) = e_F(s) / (k + c s + m s²)` (paper eq. 7), one independent
//! axis per pose coordinate, discretised exactly with a zero-order hold on
//! `e_F`.
//!
//! Each axis is the continuous system `m x'' + c x' + k x = e_F` with state
//! `(x, x')`. With `e_F` held constant over a sample of length `t_s`, the
//! exact sampled system is `s_{n+1} = Ad s_n + Bd e_n` with
//! `[[Ad, Bd], [0, 1]] = exp([[A, B], [0, 0]] t_s)`. The exponential is
//! computed once, when the model or `t_s` changes, never per step. Because
//! it is one matrix exponential, the overdamped, critically damped and
//! underdamped cases (and `k = 0`) need no case distinction; the tests check
//! every case against the closed-form continuous response.
//!
//! `m = 0` with `c > 0` is the first-order model `c x' + k x = e_F`;
//! `m = c = 0` (a static gain, which would let `X_a` jump with the force and
//! with `ext_pin`) is rejected by parameter validation.

use crate::params::ParamError;
use robot::POSE_AXES;

/// Diagonal admittance model, one entry per pose coordinate `x, z, theta, psi`.
/// Units: `m` in kg (kg·m² for the angles), `c` in N·s/m (N·m·s/rad),
/// `k` in N/m (N·m/rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdmittanceModel {
    pub m: [f64; 4],
    pub c: [f64; 4],
    pub k: [f64; 4],
}

impl AdmittanceModel {
    /// Table 1 of the paper.
    pub const PAPER: AdmittanceModel = AdmittanceModel {
        m: [200.0, 200.0, 20.0, 20.0],
        c: [894.0, 894.0, 89.4, 89.4],
        k: [250.0, 500.0, 25.0, 25.0],
    };

    /// Checks every coefficient: finite, non-negative, and per axis `m > 0`
    /// or `c > 0` (a dynamic model, so `DeltaX` is continuous in time).
    pub fn validate(&self) -> Result<(), ParamError> {
        for axis in 0..4 {
            let names = &PARAM_NAMES[axis];
            for (name, value) in [
                (names[0], self.m[axis]),
                (names[1], self.c[axis]),
                (names[2], self.k[axis]),
            ] {
                if !value.is_finite() {
                    return Err(ParamError::NotFinite { name, value });
                }
                if value < 0.0 {
                    return Err(ParamError::Negative { name, value });
                }
            }
            if self.m[axis] == 0.0 && self.c[axis] == 0.0 {
                return Err(ParamError::StaticAdmittance {
                    axis: POSE_AXES[axis],
                });
            }
        }
        Ok(())
    }
}

impl Default for AdmittanceModel {
    fn default() -> Self {
        Self::PAPER
    }
}

/// FMU parameter names of the coefficients, per axis: `[m_*, c_*, k_*]`.
pub const PARAM_NAMES: [[&str; 3]; 4] = [
    ["m_x", "c_x", "k_x"],
    ["m_z", "c_z", "k_z"],
    ["m_theta", "c_theta", "k_theta"],
    ["m_psi", "c_psi", "k_psi"],
];

/// The exact zero-order-hold discretisation of one axis:
/// `(x, v)_{n+1} = ad (x, v)_n + bd e_n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisZoh {
    pub ad: [[f64; 2]; 2],
    pub bd: [f64; 2],
}

impl AxisZoh {
    /// Discretises `m x'' + c x' + k x = u` for a sample time `t_s`.
    /// Expects validated coefficients (`m > 0` or `c > 0`) and `t_s > 0`.
    pub fn new(m: f64, c: f64, k: f64, t_s: f64) -> AxisZoh {
        if m > 0.0 {
            // State (x, v), input u: x' = v, v' = (u - k x - c v) / m.
            let aug = [
                [0.0, t_s, 0.0],
                [-k / m * t_s, -c / m * t_s, t_s / m],
                [0.0, 0.0, 0.0],
            ];
            let e = expm3(&aug);
            AxisZoh {
                ad: [[e[0][0], e[0][1]], [e[1][0], e[1][1]]],
                bd: [e[0][2], e[1][2]],
            }
        } else {
            // First order c x' + k x = u; the velocity state is not used and
            // stays zero.
            let aug = [
                [-k / c * t_s, 0.0, t_s / c],
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
            ];
            let e = expm3(&aug);
            AxisZoh {
                ad: [[e[0][0], 0.0], [0.0, 0.0]],
                bd: [e[0][2], 0.0],
            }
        }
    }

    #[inline]
    fn advance(&self, state: [f64; 2], u: f64) -> [f64; 2] {
        [
            self.ad[0][0] * state[0] + self.ad[0][1] * state[1] + self.bd[0] * u,
            self.ad[1][0] * state[0] + self.ad[1][1] * state[1] + self.bd[1] * u,
        ]
    }
}

type M3 = [[f64; 3]; 3];

fn mul3(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

/// `exp(a)` for a 3x3 matrix: scaling and squaring with a Taylor series.
/// The argument is scaled until its infinity norm is at most 1/4; 20 Taylor
/// terms then leave a truncation error below 1e-30 relative, far under
/// rounding. With the paper's values and `t_s = 10 ms` the norm is ~0.05 and
/// no squaring happens at all.
pub fn expm3(a: &M3) -> M3 {
    let norm = a
        .iter()
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    let mut squarings = 0_u32;
    let mut scale = 1.0;
    while norm * scale > 0.25 && squarings < 64 {
        scale *= 0.5;
        squarings += 1;
    }
    let mut x = *a;
    for row in x.iter_mut() {
        for v in row.iter_mut() {
            *v *= scale;
        }
    }
    // Horner form: I + x (I + x/2 (I + x/3 (...))).
    let mut e: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for n in (1..=20).rev() {
        let mut t = mul3(&x, &e);
        for (i, row) in t.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v /= n as f64;
                if i == j {
                    *v += 1.0;
                }
            }
        }
        e = t;
    }
    for _ in 0..squarings {
        e = mul3(&e, &e);
    }
    e
}

/// Soft dead zone on one measured wrench component: zero inside
/// `[-width, width]`, shifted by `width` outside. The shifted (continuous)
/// form is used rather than a hard gate so that `e_F` never jumps by `width`
/// when a reading crosses the band edge.
#[inline]
pub fn dead_zone(value: f64, width: f64) -> f64 {
    if value > width {
        value - width
    } else if value < -width {
        value + width
    } else {
        0.0
    }
}

/// The four-axis admittance filter with its state.
#[derive(Clone, Debug)]
pub struct Admittance {
    zoh: [AxisZoh; 4],
    state: [[f64; 2]; 4],
}

impl Admittance {
    /// Discretises `model` for `t_s`; the state starts at rest (DeltaX = 0).
    pub fn new(model: &AdmittanceModel, t_s: f64) -> Admittance {
        let mut a = Admittance {
            zoh: [AxisZoh::new(1.0, 1.0, 1.0, t_s); 4],
            state: [[0.0; 2]; 4],
        };
        a.set_model(model, t_s);
        a
    }

    /// Re-discretises for a new model; the state (DeltaX and its rate) is
    /// kept, so `X_a` stays continuous across the change.
    pub fn set_model(&mut self, model: &AdmittanceModel, t_s: f64) {
        for axis in 0..4 {
            self.zoh[axis] = AxisZoh::new(model.m[axis], model.c[axis], model.k[axis], t_s);
            if model.m[axis] == 0.0 {
                self.state[axis][1] = 0.0;
            }
        }
    }

    /// The discretisation in use (for inspection and tests).
    pub fn discretisation(&self) -> &[AxisZoh; 4] {
        &self.zoh
    }

    /// DeltaX at the current sample instant (depends on `e_F` of earlier
    /// samples only: the model is strictly proper).
    #[inline]
    pub fn delta_x(&self) -> [f64; 4] {
        [
            self.state[0][0],
            self.state[1][0],
            self.state[2][0],
            self.state[3][0],
        ]
    }

    /// d(DeltaX)/dt at the current sample instant.
    #[inline]
    pub fn delta_x_rate(&self) -> [f64; 4] {
        [
            self.state[0][1],
            self.state[1][1],
            self.state[2][1],
            self.state[3][1],
        ]
    }

    /// The state after holding `e_f` over one sample, without committing it.
    #[inline]
    pub fn advanced(&self, e_f: &[f64; 4]) -> [[f64; 2]; 4] {
        let mut next = self.state;
        for axis in 0..4 {
            next[axis] = self.zoh[axis].advance(self.state[axis], e_f[axis]);
        }
        next
    }

    /// The state that stops integrating: `DeltaX` held where it is, its rate
    /// zero (`X_a` continuous; the reference stops yielding at once).
    #[inline]
    pub fn held(&self) -> [[f64; 2]; 4] {
        let mut next = self.state;
        for axis in next.iter_mut() {
            axis[1] = 0.0;
        }
        next
    }

    /// Commits a state produced by [`Admittance::advanced`].
    #[inline]
    pub fn set_state(&mut self, state: [[f64; 2]; 4]) {
        self.state = state;
    }

    /// Holds `e_f` over one sample.
    #[inline]
    pub fn advance(&mut self, e_f: &[f64; 4]) {
        self.state = self.advanced(e_f);
    }

    /// The raw state `(DeltaX_i, DeltaX_i')` per axis.
    pub fn state(&self) -> [[f64; 2]; 4] {
        self.state
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.state = [[0.0; 2]; 4];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm3_of_nilpotent_is_exact() {
        // exp([[0,1,0],[0,0,1],[0,0,0]] t) = [[1,t,t²/2],[0,1,t],[0,0,1]]
        let t = 3.0;
        let e = expm3(&[[0.0, t, 0.0], [0.0, 0.0, t], [0.0, 0.0, 0.0]]);
        let want = [[1.0, t, t * t / 2.0], [0.0, 1.0, t], [0.0, 0.0, 1.0]];
        for i in 0..3 {
            for j in 0..3 {
                assert!((e[i][j] - want[i][j]).abs() < 1e-13, "{i}{j}: {}", e[i][j]);
            }
        }
    }

    #[test]
    fn expm3_of_rotation_needs_squaring_and_is_accurate() {
        let w = 7.0;
        let e = expm3(&[[0.0, w, 0.0], [-w, 0.0, 0.0], [0.0, 0.0, 0.0]]);
        assert!((e[0][0] - w.cos()).abs() < 1e-13);
        assert!((e[0][1] - w.sin()).abs() < 1e-13);
        assert!((e[1][0] + w.sin()).abs() < 1e-13);
        assert!((e[2][2] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn dead_zone_is_continuous_and_shifted() {
        assert_eq!(dead_zone(0.5, 1.0), 0.0);
        assert_eq!(dead_zone(-1.0, 1.0), 0.0);
        assert_eq!(dead_zone(3.0, 1.0), 2.0);
        assert_eq!(dead_zone(-3.0, 1.0), -2.0);
        assert_eq!(dead_zone(-3.0, 0.0), -3.0);
    }
}
