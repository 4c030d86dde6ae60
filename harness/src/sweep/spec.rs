//! The sweep description (TOML): fixed settings, a grid, seeded random
//! samples, the controllers to run, and the axes of the loss-of-control map.
//!
//! ```toml
//! name = "effort-friction"
//! stop_time = 60.0
//! stop_after_loss = 2.0          # end a run 2 s after control was lost
//! # system = "dist/systems/knee_rotation.ssp"   # co-simulate the SSP instead
//! variants = ["conventional", "complemented"]
//! seed = 7
//! [set]                          # applied to every run
//! "controller.Omega_lim" = 2.0
//! [grid]                         # Cartesian product, axes sorted by name
//! "leg.effort_scale" = [0.5, 0.75, 1.0]
//! "robot.coulomb_scale" = { from = 0.0, to = 4.0, steps = 5 }
//! [random]                       # per grid point, `samples` seeded draws
//! samples = 3
//! "robot.noise_seed" = { int_min = 1, int_max = 1000000 }
//! "controller.v_d" = { min = 0.005, max = 0.02 }
//! [map]                          # axes of the PNG map (grid keys)
//! x = "robot.coulomb_scale"
//! y = "leg.effort_scale"
//! ```

use std::path::Path;

use serde::Deserialize;
use toml::Value;

use super::SweepError;
use crate::experiment::Variant;

/// One axis of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    pub name: String,
    pub values: Vec<f64>,
}

/// A random parameter: uniform real in [min, max) or integer in [int_min, int_max].
#[derive(Debug, Clone, PartialEq)]
pub enum Draw {
    Uniform { min: f64, max: f64 },
    Integer { min: i64, max: i64 },
}

#[derive(Debug, Clone, PartialEq)]
pub struct RandomParam {
    pub name: String,
    pub draw: Draw,
}

/// A parsed, checked sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub name: String,
    pub stop_time: f64,
    pub stop_after_loss: Option<f64>,
    /// Co-simulate this SSP system (its FMUs) instead of the knee system
    /// with its models in process.
    pub system: Option<std::path::PathBuf>,
    pub variants: Vec<Variant>,
    pub seed: u64,
    pub set: Vec<(String, String)>,
    pub grid: Vec<GridAxis>,
    pub samples: usize,
    pub random: Vec<RandomParam>,
    pub map: Option<(String, String)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    #[serde(default)]
    stop_time: Option<f64>,
    #[serde(default)]
    stop_after_loss: Option<f64>,
    #[serde(default)]
    system: Option<String>,
    #[serde(default)]
    variants: Option<Vec<String>>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    set: Option<toml::Table>,
    #[serde(default)]
    grid: Option<toml::Table>,
    #[serde(default)]
    random: Option<toml::Table>,
    #[serde(default)]
    map: Option<RawMap>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    x: String,
    y: String,
}

fn num(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn value_text(v: &Value) -> Option<String> {
    match v {
        Value::Float(f) => Some(format!("{f}")),
        Value::Integer(i) => Some(i.to_string()),
        Value::Boolean(b) => Some(b.to_string()),
        Value::String(s) => Some(s.clone()),
        _ => None,
    }
}

pub fn variant_from_name(s: &str) -> Option<Variant> {
    Variant::from_label(s)
}

impl SweepSpec {
    pub fn load(path: &Path) -> Result<SweepSpec, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        SweepSpec::parse(&text, &path.display().to_string())
    }

    pub fn parse(text: &str, file: &str) -> Result<SweepSpec, SweepError> {
        let bad = |field: String, message: String| SweepError::Spec {
            file: file.into(),
            field,
            message,
        };
        let raw: Raw = toml::from_str(text).map_err(|e| bad("(document)".into(), e.to_string()))?;
        let variants = match raw.variants {
            None => vec![Variant::Conventional, Variant::Complemented],
            Some(v) => v
                .iter()
                .map(|s| {
                    variant_from_name(s).ok_or_else(|| {
                        bad(
                            "variants".into(),
                            format!(
                                "\"{s}\" is not conventional, complemented, complemented_gate_c, complemented_slow_vd or complemented_anti_chatter"
                            ),
                        )
                    })
                })
                .collect::<Result<_, _>>()?,
        };
        if variants.is_empty() {
            return Err(bad("variants".into(), "empty".into()));
        }
        let mut set = Vec::new();
        for (k, v) in raw.set.unwrap_or_default() {
            set.push((
                k.clone(),
                value_text(&v).ok_or_else(|| {
                    bad(
                        format!("set.{k}"),
                        "expected a number, boolean or string".into(),
                    )
                })?,
            ));
        }
        let mut grid = Vec::new();
        for (k, v) in raw.grid.unwrap_or_default() {
            let field = format!("grid.{k}");
            let values = match &v {
                Value::Array(a) => a
                    .iter()
                    .map(|x| {
                        num(x).ok_or_else(|| {
                            bad(field.clone(), "array values must be numbers".into())
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?,
                Value::Table(t) => {
                    let get = |n: &str| {
                        t.get(n).and_then(num).ok_or_else(|| {
                            bad(
                                field.clone(),
                                format!("needs a number \"{n}\" (from, to, steps)"),
                            )
                        })
                    };
                    let (from, to, steps) = (get("from")?, get("to")?, get("steps")?);
                    if !(steps >= 1.0 && steps.fract() == 0.0) {
                        return Err(bad(
                            field,
                            format!("steps = {steps} must be a positive integer"),
                        ));
                    }
                    let n = steps as usize;
                    (0..n)
                        .map(|i| {
                            if n == 1 {
                                from
                            } else {
                                from + (to - from) * i as f64 / (n - 1) as f64
                            }
                        })
                        .collect()
                }
                _ => {
                    return Err(bad(
                        field,
                        "expected an array of numbers or { from, to, steps }".into(),
                    ))
                }
            };
            if values.is_empty() || values.iter().any(|x| !x.is_finite()) {
                return Err(bad(field, "needs at least one finite value".into()));
            }
            grid.push(GridAxis { name: k, values });
        }
        let mut samples = 0;
        let mut random = Vec::new();
        for (k, v) in raw.random.unwrap_or_default() {
            if k == "samples" {
                samples = match v {
                    Value::Integer(i) if i >= 0 => i as usize,
                    _ => {
                        return Err(bad(
                            "random.samples".into(),
                            "must be a non-negative integer".into(),
                        ))
                    }
                };
                continue;
            }
            let field = format!("random.{k}");
            let Value::Table(t) = &v else {
                return Err(bad(
                    field,
                    "expected { min, max } or { int_min, int_max }".into(),
                ));
            };
            let draw = if let (Some(a), Some(b)) =
                (t.get("min").and_then(num), t.get("max").and_then(num))
            {
                if !(a.is_finite() && b.is_finite() && a <= b) {
                    return Err(bad(field, format!("min = {a} must not exceed max = {b}")));
                }
                Draw::Uniform { min: a, max: b }
            } else if let (Some(Value::Integer(a)), Some(Value::Integer(b))) =
                (t.get("int_min"), t.get("int_max"))
            {
                if a > b {
                    return Err(bad(
                        field,
                        format!("int_min = {a} must not exceed int_max = {b}"),
                    ));
                }
                Draw::Integer { min: *a, max: *b }
            } else {
                return Err(bad(
                    field,
                    "expected { min, max } or { int_min, int_max }".into(),
                ));
            };
            random.push(RandomParam { name: k, draw });
        }
        if !random.is_empty() && samples == 0 {
            return Err(bad(
                "random.samples".into(),
                "random parameters given but samples = 0".into(),
            ));
        }
        let map = match raw.map {
            Some(m) => {
                for a in [&m.x, &m.y] {
                    if !grid.iter().any(|g| &g.name == a) {
                        return Err(bad("map".into(), format!("\"{a}\" is not a grid axis")));
                    }
                }
                Some((m.x, m.y))
            }
            None => None,
        };
        let stop_time = raw.stop_time.unwrap_or(60.0);
        if !(stop_time.is_finite() && stop_time > 0.0) {
            return Err(bad(
                "stop_time".into(),
                format!("{stop_time} must be positive"),
            ));
        }
        Ok(SweepSpec {
            name: raw.name,
            stop_time,
            stop_after_loss: raw.stop_after_loss,
            system: raw.system.map(std::path::PathBuf::from),
            variants,
            seed: raw.seed.unwrap_or(1),
            set,
            grid,
            samples,
            random,
            map,
        })
    }

    /// Number of parameter points (grid points × samples).
    pub fn points(&self) -> usize {
        self.grid.iter().map(|g| g.values.len()).product::<usize>() * self.samples.max(1)
    }

    /// Number of runs (points × variants).
    pub fn runs(&self) -> usize {
        self.points() * self.variants.len()
    }

    /// The parameter names of a row, in column order.
    pub fn parameter_names(&self) -> Vec<String> {
        self.grid
            .iter()
            .map(|g| g.name.clone())
            .chain(self.random.iter().map(|r| r.name.clone()))
            .collect()
    }

    /// Run `index`'s point: its grid values then its random values, and its variant.
    /// A pure function of the index and the seed, so shards and thread counts agree.
    pub fn run_point(&self, index: usize) -> (Vec<f64>, Variant, usize) {
        let nv = self.variants.len();
        let variant = self.variants[index % nv];
        let point = index / nv;
        let mut g = point / self.samples.max(1);
        // Last grid axis varies fastest.
        let mut values = vec![0.0; self.grid.len()];
        for (k, axis) in self.grid.iter().enumerate().rev() {
            values[k] = axis.values[g % axis.values.len()];
            g /= axis.values.len();
        }
        // The same draws for every variant of a point: the controllers see the same patient.
        let mut rng =
            prng::SplitMix64::new(self.seed ^ (point as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        for r in &self.random {
            values.push(match r.draw {
                Draw::Uniform { min, max } => min + (max - min) * rng.next_f64(),
                Draw::Integer { min, max } => {
                    (min + (rng.next_u64() % ((max - min) as u64 + 1)) as i64) as f64
                }
            });
        }
        (values, variant, point)
    }
}
