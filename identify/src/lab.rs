//! The lab's experiment folder: one tab-separated file per stream, header
//! `time_sec time_nanosec <name>_0 .. <name>_3`, and a `controller.toml`
//! saying how `control_action.txt` was produced.
//!
//! Alignment (the folder README's rule): the tick is a `joint_position`
//! line; the line of any other stream for tick k is the first one published
//! after that position line and before the next one. Pairing with the last
//! line before the tick instead breaks the controller law on most ticks of a
//! moving limb, because each node stamps with its own clock when it publishes.

use std::path::{Path, PathBuf};

use robot::Robot;
use serde::Deserialize;

use crate::error::{io, IdentifyError, Result};
use crate::log::{
    grid, ControllerLaw, DriveConstants, DriveLog, Encoders, ReadCounts, Segment, Tick,
};

/// Limb 4's encoder step (m); its 6-digit rounded lengths are restored to
/// this grid around the first reference line.
const LIMB4_STEP: f64 = 2.325e-6;

/// One stream file: times (s since the epoch) and the four values per line
/// (`None` where a value is not finite).
pub(crate) struct Stream {
    pub t: Vec<f64>,
    pub v: Vec<Option<[f64; 4]>>,
    pub non_finite: usize,
}

pub(crate) fn read_stream(path: &Path, name: &str) -> Result<Stream> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let mut lines = text.lines();
    let expected = format!("time_sec\ttime_nanosec\t{name}_0\t{name}_1\t{name}_2\t{name}_3");
    let header = lines.next().unwrap_or("");
    if header.split_whitespace().collect::<Vec<_>>() != expected.split('\t').collect::<Vec<_>>() {
        return Err(IdentifyError::Header {
            path: path.into(),
            found: header.into(),
            expected,
        });
    }
    let mut s = Stream {
        t: Vec::new(),
        v: Vec::new(),
        non_finite: 0,
    };
    let line_err = |line: usize, reason: String| IdentifyError::Line {
        path: path.into(),
        line,
        reason,
    };
    for (i, line) in lines.enumerate() {
        let lineno = i + 2;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 6 {
            return Err(line_err(
                lineno,
                format!("{} fields, expected 6 (truncated line?)", f.len()),
            ));
        }
        let sec: i64 = f[0]
            .parse()
            .map_err(|_| line_err(lineno, format!("time_sec {:?} is not an integer", f[0])))?;
        let nsec: i64 = f[1]
            .parse()
            .map_err(|_| line_err(lineno, format!("time_nanosec {:?} is not an integer", f[1])))?;
        if !(0..1_000_000_000).contains(&nsec) {
            return Err(line_err(
                lineno,
                format!("time_nanosec {nsec} out of range"),
            ));
        }
        let t = sec as f64 + nsec as f64 * 1e-9;
        if let Some(&prev) = s.t.last() {
            if t < prev {
                return Err(IdentifyError::TimeBackwards {
                    path: path.into(),
                    line: lineno,
                    t,
                    prev,
                });
            }
        }
        let mut v = [0.0f64; 4];
        for j in 0..4 {
            v[j] = f[2 + j].parse().map_err(|_| {
                line_err(lineno, format!("{name}_{j} {:?} is not a number", f[2 + j]))
            })?;
        }
        s.t.push(t);
        if v.iter().all(|x| x.is_finite()) {
            s.v.push(Some(v));
        } else {
            s.non_finite += 1;
            s.v.push(None);
        }
    }
    Ok(s)
}

/// For every tick time `ticks[k]`, the index of the first line of `stream`
/// strictly after it and before `ticks[k + 1]` (the last tick: within
/// `1.5 t_s`).
pub(crate) fn align(ticks: &[f64], stream: &[f64], t_s: f64) -> Vec<Option<usize>> {
    let mut out = Vec::with_capacity(ticks.len());
    let mut j = 0;
    for k in 0..ticks.len() {
        let end = ticks.get(k + 1).copied().unwrap_or(ticks[k] + 1.5 * t_s);
        while j < stream.len() && stream[j] <= ticks[k] {
            j += 1;
        }
        out.push((j < stream.len() && stream[j] < end).then_some(j));
    }
    out
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ControllerToml {
    date: String,
    controller: String,
    kp: Option<[f64; 4]>,
    kd: Option<[f64; 4]>,
    k1: Option<f64>,
    k2: Option<f64>,
    reference: String,
    saturation_v: f64,
    force_per_volt: [f64; 4],
    t_s: f64,
    encoders: String,
    geometry: Option<String>,
}

/// Read a lab experiment folder. `geometry` overrides the one its
/// `controller.toml` names.
pub fn read_lab_folder(dir: &Path, geometry: Option<&Robot>) -> Result<DriveLog> {
    let toml_path = dir.join("controller.toml");
    if !toml_path.is_file() {
        return Err(IdentifyError::MissingStream {
            dir: dir.into(),
            stream: "controller.toml".into(),
        });
    }
    let text = std::fs::read_to_string(&toml_path).map_err(io(&toml_path))?;
    let c: ControllerToml = toml::from_str(&text).map_err(|e| IdentifyError::Field {
        path: toml_path.clone(),
        field: e
            .span()
            .map(|s| text[s].to_string())
            .unwrap_or_else(|| "?".into()),
        reason: e.message().to_string(),
    })?;
    let field = |field: &str, reason: String| IdentifyError::Field {
        path: toml_path.clone(),
        field: field.into(),
        reason,
    };
    let need = |v: Option<[f64; 4]>, name: &str| {
        v.ok_or_else(|| field(name, format!("required by controller = {:?}", c.controller)))
    };
    let controller = match c.controller.as_str() {
        "pdg" => ControllerLaw::Pdg {
            kp: need(c.kp, "kp")?,
            kd: need(c.kd, "kd")?,
        },
        "voltage" => {
            let k = |v: Option<f64>, n: &str| {
                v.ok_or_else(|| field(n, "required by controller = \"voltage\"".into()))
            };
            ControllerLaw::Voltage {
                k1: k(c.k1, "k1")?,
                k2: k(c.k2, "k2")?,
            }
        }
        other => {
            return Err(IdentifyError::UnknownController {
                path: toml_path,
                kind: other.into(),
            })
        }
    };
    if !(c.t_s.is_finite() && c.t_s > 0.0) {
        return Err(field("t_s", format!("{} is not a positive period", c.t_s)));
    }
    if !(c.saturation_v.is_finite() && c.saturation_v > 0.0) {
        return Err(field(
            "saturation_v",
            format!("{} is not a positive voltage", c.saturation_v),
        ));
    }
    if !c.force_per_volt.iter().all(|v| v.is_finite() && *v > 0.0) {
        return Err(field(
            "force_per_volt",
            format!("{:?} must be positive", c.force_per_volt),
        ));
    }
    let encoders = match c.encoders.as_str() {
        "relative" => Encoders::Relative,
        "absolute" => {
            let robot = match (geometry, &c.geometry) {
                (Some(r), _) => r.clone(),
                (None, Some(g)) => {
                    let p = dir.join(g);
                    Robot::from_toml_file(&p)
                        .map_err(|source| IdentifyError::Geometry { path: p, source })?
                }
                (None, None) => {
                    return Err(field(
                        "geometry",
                        "absolute encoders need a geometry (here or --geometry)".into(),
                    ))
                }
            };
            Encoders::Absolute(Box::new(robot))
        }
        other => {
            return Err(field(
                "encoders",
                format!("{other:?} is neither \"absolute\" nor \"relative\""),
            ))
        }
    };
    if !matches!(c.reference.as_str(), "ref_pose" | "ref_pose_mod") {
        return Err(field(
            "reference",
            format!(
                "{:?} is neither \"ref_pose\" nor \"ref_pose_mod\"",
                c.reference
            ),
        ));
    }
    let drive = DriveConstants {
        force_per_volt: c.force_per_volt,
        saturation_v: c.saturation_v,
        t_s: c.t_s,
    };

    let stream = |name: &str, required: bool| -> Result<Option<Stream>> {
        let p = dir.join(format!("{name}.txt"));
        if !p.is_file() {
            return if required {
                Err(IdentifyError::MissingStream {
                    dir: dir.into(),
                    stream: name.into(),
                })
            } else {
                Ok(None)
            };
        }
        read_stream(&p, name).map(Some)
    };
    let req = |name: &str| stream(name, true).map(|s| s.expect("required"));
    let jp = req("joint_position")?;
    let ca = req("control_action")?;
    let reference = req(&c.reference)?;
    let pdg = matches!(controller, ControllerLaw::Pdg { .. });
    let absolute = matches!(encoders, Encoders::Absolute(_));
    // PD+G needs the gravity it added; absolute runs have the lab's FK.
    let q_grav = stream("q_grav", pdg)?;
    let x_coord = stream("x_coord", false)?;
    let x_mocap = stream("x_mocap", false)?;
    if jp.t.is_empty() {
        return Err(IdentifyError::Unusable {
            path: dir.join("joint_position.txt"),
            reason: "no position lines".into(),
        });
    }

    let mut counts = ReadCounts {
        lines: jp.t.len(),
        non_finite: jp.non_finite + ca.non_finite + reference.non_finite,
        ..ReadCounts::default()
    };
    // Limb 4's lengths back on the encoder grid around the first reference.
    let ref0 = reference.v.iter().flatten().next().map(|r| r[3]);
    let (at, segs, gaps) = grid(&jp.t, c.t_s);
    counts.gaps = gaps;
    let mut segments: Vec<Segment> = segs
        .iter()
        .map(|&(t0, n)| Segment {
            t0,
            ticks: vec![Tick::default(); n],
        })
        .collect();
    let pick = |s: &Option<Stream>| s.as_ref().map(|s| align(&jp.t, &s.t, c.t_s));
    let a_ca = align(&jp.t, &ca.t, c.t_s);
    let a_ref = align(&jp.t, &reference.t, c.t_s);
    let a_g = pick(&q_grav);
    let a_x = pick(&x_coord);
    let a_m = pick(&x_mocap);
    let val = |s: &Option<Stream>, a: &Option<Vec<Option<usize>>>, k: usize| {
        let (s, a) = (s.as_ref()?, a.as_ref()?);
        a[k].and_then(|j| s.v[j])
    };
    for k in 0..jp.t.len() {
        let (s, n) = at[k];
        let tick = &mut segments[s].ticks[n];
        tick.q = jp.v[k].map(|mut q| {
            if let Some(r0) = ref0 {
                q[3] = r0 + ((q[3] - r0) / LIMB4_STEP).round() * LIMB4_STEP;
            }
            q
        });
        tick.volts = a_ca[k].and_then(|j| ca.v[j]).map(|u| match controller {
            ControllerLaw::Pdg { .. } => {
                let mut v = [0.0; 4];
                for i in 0..4 {
                    v[i] = u[i] / c.force_per_volt[i];
                }
                v
            }
            _ => u,
        });
        tick.reference = a_ref[k].and_then(|j| reference.v[j]);
        tick.q_grav = val(&q_grav, &a_g, k);
        if absolute {
            tick.x_lab = val(&x_coord, &a_x, k);
            tick.x_mocap = val(&x_mocap, &a_m, k);
        }
    }
    for seg in &segments {
        for t in &seg.ticks {
            if t.q.is_none() {
                counts.missing_ticks += 1;
            } else if t.volts.is_none() {
                counts.missing_command += 1;
            }
        }
    }
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| dir.display().to_string());
    Ok(DriveLog {
        path: PathBuf::from(dir),
        name,
        day: c.date,
        controller,
        drive,
        encoders,
        segments,
        counts,
    })
}
