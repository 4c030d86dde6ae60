//! `PatientLeg`: the limb on the foot plate. Its wrench on the platform is
//! passive (joint stiffness and damping about a rest pose, the weight of the
//! foot and shank) plus a voluntary effort that is a function of time.
//!
//! All wrenches are generalised forces conjugate to X = (x, z, theta, psi),
//! the wrench the limb applies to the platform (`F*_ext`).

use robot::{Pose, Vector4, GRAVITY};

use crate::error::PlantError;

/// Peak internal-rotation moment of the default patient's pushes, N m.
pub const PATIENT_PUSH_MZ: f64 = -9.0;

/// One smooth push: zero until `start`, a half-cosine rise over `rise` s to
/// `amplitude`, held for `hold` s, a half-cosine fall over `fall` s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    pub start: f64,
    pub rise: f64,
    pub hold: f64,
    pub fall: f64,
    /// (Fx, Fz, My, Mz) at the top of the push.
    pub amplitude: Vector4<f64>,
}

impl Push {
    /// A push of the internal-external rotation moment only.
    pub fn mz(start: f64, rise: f64, hold: f64, fall: f64, mz: f64) -> Push {
        Push {
            start,
            rise,
            hold,
            fall,
            amplitude: Vector4::new(0.0, 0.0, 0.0, mz),
        }
    }

    /// The push's shape factor in [0, 1] at time t.
    pub fn shape(&self, t: f64) -> f64 {
        let s = |u: f64| 0.5 - 0.5 * (std::f64::consts::PI * u.clamp(0.0, 1.0)).cos();
        let t_rise = t - self.start;
        let t_fall = t_rise - self.rise - self.hold;
        if t_rise <= 0.0 {
            0.0
        } else if t_rise < self.rise {
            s(t_rise / self.rise)
        } else if t_fall <= 0.0 {
            1.0
        } else if t_fall < self.fall {
            1.0 - s(t_fall / self.fall)
        } else {
            0.0
        }
    }

    pub fn end(&self) -> f64 {
        self.start + self.rise + self.hold + self.fall
    }

    fn validate(&self, k: usize) -> Result<(), PlantError> {
        for (name, v) in [
            ("start", self.start),
            ("rise", self.rise),
            ("hold", self.hold),
            ("fall", self.fall),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PlantError::InvalidParameter {
                    name: format!("push{k}_{name}"),
                    value: v,
                    reason: "must be finite and >= 0",
                });
            }
        }
        if let Some(a) = self.amplitude.iter().find(|a| !a.is_finite()) {
            return Err(PlantError::InvalidParameter {
                name: format!("push{k} amplitude"),
                value: *a,
                reason: "must be finite",
            });
        }
        Ok(())
    }
}

/// A voluntary effort given as samples, linearly interpolated, held
/// constant before the first and after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct EffortTable {
    times: Vec<f64>,
    values: Vec<Vector4<f64>>,
}

impl EffortTable {
    /// From rows `(t, Fx, Fz, My, Mz)`, strictly increasing in t.
    pub fn new(rows: &[[f64; 5]]) -> Result<EffortTable, PlantError> {
        if rows.is_empty() {
            return Err(PlantError::EffortTable("no rows".into()));
        }
        for (i, r) in rows.iter().enumerate() {
            if r.iter().any(|v| !v.is_finite()) {
                return Err(PlantError::EffortTable(format!(
                    "row {}: a value is not finite",
                    i + 1
                )));
            }
            if i > 0 && r[0] <= rows[i - 1][0] {
                return Err(PlantError::EffortTable(format!(
                    "row {}: time {} does not increase",
                    i + 1,
                    r[0]
                )));
            }
        }
        Ok(EffortTable {
            times: rows.iter().map(|r| r[0]).collect(),
            values: rows
                .iter()
                .map(|r| Vector4::new(r[1], r[2], r[3], r[4]))
                .collect(),
        })
    }

    /// From CSV text with columns `time, Fx, Fz, My, Mz` (a header line is allowed).
    pub fn from_csv(text: &str) -> Result<EffortTable, PlantError> {
        let mut rows = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != 5 {
                return Err(PlantError::EffortTable(format!(
                    "line {}: {} columns, expected 5",
                    n + 1,
                    fields.len()
                )));
            }
            let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
            match parsed {
                Ok(v) => rows.push([v[0], v[1], v[2], v[3], v[4]]),
                Err(_) if rows.is_empty() && n == 0 => continue, // header
                Err(_) => {
                    return Err(PlantError::EffortTable(format!(
                        "line {}: not a number in {line:?}",
                        n + 1
                    )))
                }
            }
        }
        EffortTable::new(&rows)
    }

    pub fn at(&self, t: f64) -> Vector4<f64> {
        let n = self.times.len();
        if t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        let i = self.times.partition_point(|&ti| ti <= t); // times[i-1] <= t < times[i]
        let (t0, t1) = (self.times[i - 1], self.times[i]);
        let a = (t - t0) / (t1 - t0);
        self.values[i - 1] + (self.values[i] - self.values[i - 1]) * a
    }
}

/// The voluntary (or, for a mannequin, the experimenter's) effort.
#[derive(Debug, Clone, PartialEq)]
pub enum Effort {
    None,
    /// The sum of the pushes.
    Pushes(Vec<Push>),
    Table(EffortTable),
}

impl Effort {
    pub fn at(&self, t: f64) -> Vector4<f64> {
        match self {
            Effort::None => Vector4::zeros(),
            Effort::Pushes(p) => p
                .iter()
                .fold(Vector4::zeros(), |acc, p| acc + p.amplitude * p.shape(t)),
            Effort::Table(tab) => tab.at(t),
        }
    }
}

/// The leg's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct LegParams {
    /// Pose at which the passive joints exert nothing.
    pub rest: Pose,
    /// Passive stiffness per pose coordinate: N/m, N/m, N m/rad, N m/rad.
    pub stiffness: Vector4<f64>,
    /// Passive damping: N s/m, N s/m, N m s/rad, N m s/rad.
    pub damping: Vector4<f64>,
    /// Mass of foot and shank the plate carries, kg.
    pub mass: f64,
    /// Its centre of mass in the mobile frame (x, z), m; y is 0.
    pub com: [f64; 2],
    pub effort: Effort,
}

impl LegParams {
    /// The paper's Phase II patient: three pushes of the foot toward
    /// internal rotation (psi < 0) of -9 N m. Under the conventional
    /// admittance controller this drives the compliant robot through the
    /// Type II singularity at psi = -33.5 deg: the servo's psi stiffness
    /// collapses (118 N m/rad at 0, 11 at -25 deg), so the true pose runs
    /// away from X_a (psi_a would settle at -9 / (25 + 5) = -17 deg). See
    /// the README for the region of efforts where the paper's result holds.
    pub fn patient() -> LegParams {
        LegParams {
            rest: Pose::NEUTRAL,
            stiffness: Vector4::new(100.0, 200.0, 2.0, 5.0),
            damping: Vector4::new(20.0, 40.0, 0.3, 0.5),
            mass: 2.8,
            com: [0.0, 0.05],
            effort: Effort::Pushes(vec![
                Push::mz(5.0, 4.0, 6.0, 3.0, PATIENT_PUSH_MZ),
                Push::mz(22.0, 4.0, 6.0, 3.0, PATIENT_PUSH_MZ),
                Push::mz(39.0, 4.0, 6.0, 3.0, PATIENT_PUSH_MZ),
            ]),
        }
    }

    /// The paper's Phase I mannequin leg: passive only (a limp, lighter
    /// leg), twisted by the experimenter with one slow ramp of Mz.
    pub fn mannequin() -> LegParams {
        LegParams {
            rest: Pose::NEUTRAL,
            stiffness: Vector4::new(50.0, 100.0, 1.0, 1.0),
            damping: Vector4::new(10.0, 20.0, 0.2, 0.2),
            mass: 2.0,
            com: [0.0, 0.05],
            effort: Effort::Pushes(vec![Push::mz(2.0, 10.0, 10.0, 3.0, PATIENT_PUSH_MZ)]),
        }
    }

    /// A leg that does nothing: no stiffness, no weight, no effort.
    pub fn none() -> LegParams {
        LegParams {
            rest: Pose::NEUTRAL,
            stiffness: Vector4::zeros(),
            damping: Vector4::zeros(),
            mass: 0.0,
            com: [0.0, 0.0],
            effort: Effort::None,
        }
    }

    pub fn validate(&self) -> Result<(), PlantError> {
        const K: [&str; 4] = [
            "stiffness_x",
            "stiffness_z",
            "stiffness_theta",
            "stiffness_psi",
        ];
        const C: [&str; 4] = ["damping_x", "damping_z", "damping_theta", "damping_psi"];
        const R: [&str; 4] = ["x_rest", "z_rest", "theta_rest", "psi_rest"];
        for i in 0..4 {
            for (name, v, nonneg) in [
                (K[i], self.stiffness[i], true),
                (C[i], self.damping[i], true),
                (R[i], self.rest[i], false),
            ] {
                if !v.is_finite() || (nonneg && v < 0.0) {
                    return Err(PlantError::InvalidParameter {
                        name: name.into(),
                        value: v,
                        reason: if nonneg {
                            "must be finite and >= 0"
                        } else {
                            "must be finite"
                        },
                    });
                }
            }
        }
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err(PlantError::InvalidParameter {
                name: "leg_mass".into(),
                value: self.mass,
                reason: "must be finite and >= 0",
            });
        }
        for (name, v) in [("com_x", self.com[0]), ("com_z", self.com[1])] {
            if !v.is_finite() {
                return Err(PlantError::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: "must be finite",
                });
            }
        }
        if let Effort::Pushes(p) = &self.effort {
            for (k, push) in p.iter().enumerate() {
                push.validate(k + 1)?;
            }
        }
        Ok(())
    }
}

impl Default for LegParams {
    fn default() -> Self {
        LegParams::patient()
    }
}

/// The limb: a pure function of time, pose and velocity.
#[derive(Debug, Clone)]
pub struct PatientLeg {
    params: LegParams,
}

/// The parts of the limb's wrench, each conjugate to X.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegWrench {
    pub passive: Vector4<f64>,
    pub weight: Vector4<f64>,
    pub effort: Vector4<f64>,
}

impl LegWrench {
    pub fn total(&self) -> Vector4<f64> {
        self.passive + self.weight + self.effort
    }
}

impl PatientLeg {
    pub fn new(params: LegParams) -> Result<PatientLeg, PlantError> {
        params.validate()?;
        Ok(PatientLeg { params })
    }

    pub fn params(&self) -> &LegParams {
        &self.params
    }

    /// The wrench the limb applies to the platform at time `t`.
    pub fn wrench(&self, t: f64, x: &Pose, xd: &Pose) -> Vector4<f64> {
        self.parts(t, x, xd).total()
    }

    pub fn parts(&self, t: f64, x: &Pose, xd: &Pose) -> LegWrench {
        let p = &self.params;
        let passive = -p.stiffness.component_mul(&(x - p.rest)) - p.damping.component_mul(xd);
        LegWrench {
            passive,
            weight: self.weight(x),
            effort: p.effort.at(t),
        }
    }

    /// `-dV/dX` of the foot's weight, its centre at `(cx, 0, cz)` in the
    /// mobile frame: height `z + cz cos(theta) - cx sin(theta) cos(psi)`.
    pub fn weight(&self, x: &Pose) -> Vector4<f64> {
        let p = &self.params;
        let w = p.mass * GRAVITY;
        let [cx, cz] = p.com;
        let (st, ct) = x[2].sin_cos();
        let (sp, cp) = x[3].sin_cos();
        Vector4::new(0.0, -w, w * (cz * st + cx * ct * cp), -w * cx * st * sp)
    }

    /// Gravity potential of the foot and shank, J (for energy checks).
    pub fn weight_potential(&self, x: &Pose) -> f64 {
        let p = &self.params;
        let [cx, cz] = p.com;
        p.mass * GRAVITY * (x[1] + cz * x[2].cos() - cx * x[2].sin() * x[3].cos())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_shape_is_smooth_and_bounded() {
        let p = Push::mz(1.0, 2.0, 3.0, 2.0, -10.0);
        assert_eq!(p.shape(0.5), 0.0);
        assert!((p.shape(2.0) - 0.5).abs() < 1e-12);
        assert_eq!(p.shape(4.0), 1.0);
        assert!((p.shape(7.0) - 0.5).abs() < 1e-12);
        assert_eq!(p.shape(9.0), 0.0);
        assert_eq!(p.end(), 8.0);
        // Continuous at the joins.
        for t in [1.0, 3.0, 6.0, 8.0] {
            assert!((p.shape(t - 1e-9) - p.shape(t + 1e-9)).abs() < 1e-6);
        }
    }

    #[test]
    fn patient_pushes_three_times_toward_internal_rotation() {
        let leg = PatientLeg::new(LegParams::patient()).unwrap();
        let x = Pose::NEUTRAL;
        let mz: Vec<f64> = (0..600)
            .map(|k| leg.params().effort.at(k as f64 * 0.1)[3])
            .collect();
        let mut peaks = 0;
        let mut inside = false;
        for &m in &mz {
            if m < PATIENT_PUSH_MZ + 0.01 && !inside {
                peaks += 1;
            }
            inside = m < PATIENT_PUSH_MZ + 0.01;
            assert!(m <= 0.0);
        }
        assert_eq!(peaks, 3);
        // At rest and before any push only the weight acts.
        let w = leg.wrench(0.0, &x, &Pose::zeros());
        assert!((w[1] + 2.8 * GRAVITY).abs() < 1e-12 && w[3] == 0.0);
    }

    #[test]
    fn weight_is_minus_gradient_of_its_potential() {
        let mut p = LegParams::patient();
        p.com = [0.03, 0.07];
        let leg = PatientLeg::new(p).unwrap();
        let x = Pose::new(0.01, 0.74, 0.2, -0.3);
        let w = leg.weight(&x);
        for i in 0..4 {
            let h = 1e-6;
            let mut a = x;
            let mut b = x;
            a[i] += h;
            b[i] -= h;
            let g = -(leg.weight_potential(&a) - leg.weight_potential(&b)) / (2.0 * h);
            assert!((g - w[i]).abs() < 1e-6, "component {i}: {g} vs {}", w[i]);
        }
    }

    #[test]
    fn passive_forces_oppose_deflection_and_motion() {
        let leg = PatientLeg::new(LegParams::mannequin()).unwrap();
        let parts = leg.parts(
            0.0,
            &Pose::new(0.01, 0.75, 0.0, -0.1),
            &Pose::new(0.0, 0.0, 0.0, -0.2),
        );
        assert!(parts.passive[0] < 0.0);
        assert!(parts.passive[3] > 0.0);
    }

    #[test]
    fn table_interpolates_and_reports_bad_rows() {
        let tab = EffortTable::from_csv("time,Fx,Fz,My,Mz\n0,0,0,0,0\n2,2,0,0,-4\n").unwrap();
        assert_eq!(tab.at(1.0), Vector4::new(1.0, 0.0, 0.0, -2.0));
        assert_eq!(tab.at(5.0)[3], -4.0);
        let e = EffortTable::from_csv("0,0,0,0,0\n0,1,1,1,1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") || e.contains("row 2"), "{e}");
        let e = EffortTable::from_csv("0,0,0,0\n").unwrap_err().to_string();
        assert!(e.contains("4 columns"), "{e}");
    }

    #[test]
    fn bad_leg_parameter_is_named() {
        let mut p = LegParams::patient();
        p.damping[3] = f64::NAN;
        let e = PatientLeg::new(p).unwrap_err().to_string();
        assert!(e.contains("damping_psi"), "{e}");
    }
}
