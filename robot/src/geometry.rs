//! Geometry parameters, joint limits and the `Robot` value that carries them.
//!
//! Geometry is data: the paper's configuration is the default, any other one
//! loads from a small TOML file (keys named as the spec's `RParam`, lengths in
//! metres, angles in degrees).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use crate::coordinates::{JointRange, Joints, GEOMETRY_NAMES};
use crate::kinematics::LimitViolation;
use crate::mass::MassProperties;

/// `RParam = [R1, R2, R3, d_s, beta_FD, beta_FI, Rm1, Rm2, Rm3, beta_MD, beta_MI]`
/// (metres and radians), as the spec defines it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RParam {
    pub r1: f64,
    pub r2: f64,
    pub r3: f64,
    pub d_s: f64,
    pub beta_fd: f64,
    pub beta_fi: f64,
    pub rm1: f64,
    pub rm2: f64,
    pub rm3: f64,
    pub beta_md: f64,
    pub beta_mi: f64,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

impl RParam {
    /// The paper's configuration `[0.3, 0.3, 0.3, 0, 5°, 90°, 0.2, 0.2, 0.2, 70°, 30°]`.
    pub const PAPER: RParam = RParam {
        r1: 0.3,
        r2: 0.3,
        r3: 0.3,
        d_s: 0.0,
        beta_fd: 5.0 * DEG,
        beta_fi: 90.0 * DEG,
        rm1: 0.2,
        rm2: 0.2,
        rm3: 0.2,
        beta_md: 70.0 * DEG,
        beta_mi: 30.0 * DEG,
    };

    /// The research group's earlier experiments (2020-2021 robot logs):
    /// `[0.4, 0.4, 0.4, 0.15, 90°, 45°, 0.3, 0.3, 0.3, 50°, 90°]`.
    pub const EARLIER: RParam = RParam {
        r1: 0.4,
        r2: 0.4,
        r3: 0.4,
        d_s: 0.15,
        beta_fd: 90.0 * DEG,
        beta_fi: 45.0 * DEG,
        rm1: 0.3,
        rm2: 0.3,
        rm3: 0.3,
        beta_md: 50.0 * DEG,
        beta_mi: 90.0 * DEG,
    };

    /// From the spec's vector `RParam = [R1, R2, R3, d_s, beta_FD, beta_FI,
    /// Rm1, Rm2, Rm3, beta_MD, beta_MI]` (metres and radians), the order in
    /// which the FMUs declare their geometry parameters.
    pub fn from_array(p: [f64; 11]) -> RParam {
        let [r1, r2, r3, d_s, beta_fd, beta_fi, rm1, rm2, rm3, beta_md, beta_mi] = p;
        RParam {
            r1,
            r2,
            r3,
            d_s,
            beta_fd,
            beta_fi,
            rm1,
            rm2,
            rm3,
            beta_md,
            beta_mi,
        }
    }

    /// The spec's vector `RParam` (metres and radians), named by
    /// [`GEOMETRY_NAMES`]; the inverse of [`RParam::from_array`].
    pub fn to_array(&self) -> [f64; 11] {
        [
            self.r1,
            self.r2,
            self.r3,
            self.d_s,
            self.beta_fd,
            self.beta_fi,
            self.rm1,
            self.rm2,
            self.rm3,
            self.beta_md,
            self.beta_mi,
        ]
    }

    /// Base points `F_l` of the three UPS limbs (A0, B0, C0), fixed frame.
    pub fn base_points(&self) -> [Vector3<f64>; 3] {
        [
            Vector3::new(-self.r1, 0.0, 0.0),
            Vector3::new(
                self.r2 * self.beta_fd.cos(),
                self.r2 * self.beta_fd.sin(),
                0.0,
            ),
            Vector3::new(
                self.r3 * self.beta_fi.cos(),
                -self.r3 * self.beta_fi.sin(),
                0.0,
            ),
        ]
    }

    /// Base point D0 of the central RPU limb.
    pub fn central_base(&self) -> Vector3<f64> {
        Vector3::new(self.d_s, 0.0, 0.0)
    }

    /// Platform points `M_l` (A1, B1, C1), mobile frame.
    pub fn platform_points(&self) -> [Vector3<f64>; 3] {
        [
            Vector3::new(-self.rm1, 0.0, 0.0),
            Vector3::new(
                self.rm2 * self.beta_md.cos(),
                self.rm2 * self.beta_md.sin(),
                0.0,
            ),
            Vector3::new(
                self.rm3 * self.beta_mi.cos(),
                -self.rm3 * self.beta_mi.sin(),
                0.0,
            ),
        ]
    }
}

impl Default for RParam {
    fn default() -> Self {
        RParam::PAPER
    }
}

/// Stroke of every actuator (m): the spec gives `max = min + 0.28`.
pub const ACTUATOR_STROKE: f64 = 0.28;

/// Joint limits of the spec.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Minimum actuator lengths `[q13, q23, q33, q42]` (m).
    pub q_min: [f64; 4],
    /// Maximum actuator lengths (m).
    pub q_max: [f64; 4],
    /// Largest angle between a limb direction `z_l2` and the platform normal (rad).
    pub spherical_max: f64,
    /// Largest `|theta + q41|` of the central universal joint (rad).
    pub universal_max: f64,
}

impl Limits {
    /// The spec's limits (the paper's Table A.1 rounds the maxima to
    /// `[0.93, 0.92, 0.93, 0.82]`; these are the unrounded values).
    pub const PAPER: Limits = Limits {
        q_min: [0.6537, 0.6474, 0.6502, 0.549],
        q_max: [
            0.6537 + ACTUATOR_STROKE,
            0.6474 + ACTUATOR_STROKE,
            0.6502 + ACTUATOR_STROKE,
            0.549 + ACTUATOR_STROKE,
        ],
        spherical_max: 38.0 * DEG,
        universal_max: 90.0 * DEG,
    };
}

impl Limits {
    /// The stroke of actuator `i` (0-based, `[q13, q23, q33, q42]`).
    pub fn actuator(&self, i: usize) -> JointRange {
        JointRange::new(self.q_min[i], self.q_max[i])
    }

    /// The strokes of the four actuators.
    pub fn actuators(&self) -> [JointRange; 4] {
        [0, 1, 2, 3].map(|i| self.actuator(i))
    }

    /// The first actuator (1-based in the error) whose length in `q` is
    /// outside its stroke; NaN is outside. (Inline: the controller checks
    /// the limits every cycle.)
    #[inline]
    pub fn check_actuators(&self, q: &Joints) -> Result<(), LimitViolation> {
        for (i, range) in self.actuators().iter().enumerate() {
            let q = q[i];
            if range.contains(q) {
                continue;
            }
            return Err(if q > range.max {
                LimitViolation::ActuatorMax {
                    actuator: i + 1,
                    q,
                    max: range.max,
                }
            } else {
                LimitViolation::ActuatorMin {
                    actuator: i + 1,
                    q,
                    min: range.min,
                }
            });
        }
        Ok(())
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits::PAPER
    }
}

/// The robot model: geometry, joint limits and the bodies' mass properties.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub geometry: RParam,
    pub limits: Limits,
    pub mass: MassProperties,
}

impl Default for Robot {
    fn default() -> Self {
        Robot::paper()
    }
}

/// Why a geometry file or string was rejected.
#[derive(Debug, thiserror::Error)]
pub enum GeometryError {
    #[error("cannot read geometry file {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("geometry {origin}: {message}")]
    Parse { origin: String, message: String },
    #[error("geometry {origin}: field `{field}` = {value}: {reason}")]
    InvalidValue {
        origin: String,
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
}

/// The TOML file format: `RParam` names, lengths in m, angles in degrees.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GeometryFile {
    #[serde(rename = "R1")]
    r1: f64,
    #[serde(rename = "R2")]
    r2: f64,
    #[serde(rename = "R3")]
    r3: f64,
    d_s: f64,
    #[serde(rename = "beta_FD")]
    beta_fd: f64,
    #[serde(rename = "beta_FI")]
    beta_fi: f64,
    #[serde(rename = "Rm1")]
    rm1: f64,
    #[serde(rename = "Rm2")]
    rm2: f64,
    #[serde(rename = "Rm3")]
    rm3: f64,
    #[serde(rename = "beta_MD")]
    beta_md: f64,
    #[serde(rename = "beta_MI")]
    beta_mi: f64,
    /// Optional: minimum actuator lengths (m); the maxima then default to min + stroke.
    q_min: Option<[f64; 4]>,
    /// Optional: maximum actuator lengths (m).
    q_max: Option<[f64; 4]>,
    /// Optional: spherical-joint limit (deg).
    spherical_max: Option<f64>,
    /// Optional: central universal-joint limit (deg).
    universal_max: Option<f64>,
}

impl Robot {
    /// The paper's configuration with the spec's limits and the CAD mass properties.
    pub fn paper() -> Robot {
        Robot::new(RParam::PAPER, Limits::PAPER)
    }

    /// The group's earlier geometry (robot logs) with the spec's limits.
    pub fn earlier() -> Robot {
        Robot::new(RParam::EARLIER, Limits::PAPER)
    }

    pub fn new(geometry: RParam, limits: Limits) -> Robot {
        Robot {
            geometry,
            limits,
            mass: MassProperties::CAD,
        }
    }

    /// Parse a geometry from TOML text.
    pub fn from_toml_str(s: &str) -> Result<Robot, GeometryError> {
        Self::parse(s, "<string>")
    }

    /// Load a geometry from a TOML file.
    pub fn from_toml_file(path: &Path) -> Result<Robot, GeometryError> {
        let text = std::fs::read_to_string(path).map_err(|source| GeometryError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    fn parse(s: &str, origin: &str) -> Result<Robot, GeometryError> {
        let f: GeometryFile = toml::from_str(s).map_err(|e| GeometryError::Parse {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let invalid =
            |field: &'static str, value: f64, reason: &'static str| GeometryError::InvalidValue {
                origin: origin.to_string(),
                field,
                value,
                reason,
            };
        // As read (angles in degrees), in the order of GEOMETRY_NAMES.
        let read = [
            f.r1, f.r2, f.r3, f.d_s, f.beta_fd, f.beta_fi, f.rm1, f.rm2, f.rm3, f.beta_md,
            f.beta_mi,
        ];
        // The radii first, then the offset and the angles: the order of the checks.
        for k in [0, 1, 2, 6, 7, 8] {
            if !read[k].is_finite() || read[k] <= 0.0 {
                return Err(invalid(
                    GEOMETRY_NAMES[k],
                    read[k],
                    "must be a positive length in metres",
                ));
            }
        }
        for k in [3, 4, 5, 9, 10] {
            if !read[k].is_finite() {
                return Err(invalid(GEOMETRY_NAMES[k], read[k], "must be finite"));
            }
        }
        let geometry = RParam {
            r1: f.r1,
            r2: f.r2,
            r3: f.r3,
            d_s: f.d_s,
            beta_fd: f.beta_fd * DEG,
            beta_fi: f.beta_fi * DEG,
            rm1: f.rm1,
            rm2: f.rm2,
            rm3: f.rm3,
            beta_md: f.beta_md * DEG,
            beta_mi: f.beta_mi * DEG,
        };
        let mut limits = Limits::PAPER;
        if let Some(q_min) = f.q_min {
            limits.q_min = q_min;
            limits.q_max = q_min.map(|m| m + ACTUATOR_STROKE);
        }
        if let Some(q_max) = f.q_max {
            limits.q_max = q_max;
        }
        for i in 0..4 {
            let (lo, hi) = (limits.q_min[i], limits.q_max[i]);
            if !lo.is_finite() || lo <= 0.0 {
                return Err(invalid("q_min", lo, "must be positive lengths in metres"));
            }
            if !hi.is_finite() || hi <= lo {
                return Err(invalid("q_max", hi, "must be finite and above q_min"));
            }
        }
        if let Some(v) = f.spherical_max {
            if !(v > 0.0 && v <= 180.0) {
                return Err(invalid("spherical_max", v, "must be in (0, 180] degrees"));
            }
            limits.spherical_max = v * DEG;
        }
        if let Some(v) = f.universal_max {
            if !(v > 0.0 && v <= 180.0) {
                return Err(invalid("universal_max", v, "must be in (0, 180] degrees"));
            }
            limits.universal_max = v * DEG;
        }
        Ok(Robot::new(geometry, limits))
    }
}
