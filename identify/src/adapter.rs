//! A live run of `hw_adapter`: its CSV log (one row per cycle, the harness's
//! column names) and its summary JSON next to it (`run.csv` -> `run.json`),
//! which carries the drive facts: `newton_per_volt`, `voltage_limit`,
//! `geometry`, `period_s`.
//!
//! The volts are `hw.u1..u4`, what was written to the drives (the safe
//! state's volts while a fault is latched), so the force is known on every
//! row; the encoders are `robot.q1_c..q4_c`, the motion capture
//! `robot.x_c..psi_c`.

use std::path::{Path, PathBuf};

use robot::Robot;

use crate::error::{io, IdentifyError, Result};
use crate::log::{
    grid, ControllerLaw, DriveConstants, DriveLog, Encoders, ReadCounts, Segment, Tick,
};

const Q: [&str; 4] = ["robot.q1_c", "robot.q2_c", "robot.q3_c", "robot.q4_c"];
const U: [&str; 4] = ["hw.u1", "hw.u2", "hw.u3", "hw.u4"];
const X: [&str; 4] = ["robot.x_c", "robot.z_c", "robot.theta_c", "robot.psi_c"];

/// The summary that belongs to `csv` (same name, `.json`).
pub fn summary_path(csv: &Path) -> PathBuf {
    csv.with_extension("json")
}

fn resolve_geometry(spec: &str, summary: &Path) -> Result<Robot> {
    match spec {
        "paper" | "" => Ok(Robot::paper()),
        "earlier" => Ok(Robot::earlier()),
        file => {
            let p = Path::new(file);
            let p = if p.is_absolute() || p.is_file() {
                p.to_path_buf()
            } else {
                summary.parent().unwrap_or(Path::new(".")).join(p)
            };
            Robot::from_toml_file(&p).map_err(|source| IdentifyError::Geometry { path: p, source })
        }
    }
}

/// Read an adapter log and its summary. `geometry` overrides the summary's.
pub fn read_adapter_log(csv: &Path, geometry: Option<&Robot>) -> Result<DriveLog> {
    let sp = summary_path(csv);
    if !sp.is_file() {
        return Err(IdentifyError::MissingStream {
            dir: csv.into(),
            stream: format!("summary {}", sp.display()),
        });
    }
    let text = std::fs::read_to_string(&sp).map_err(io(&sp))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| IdentifyError::Line {
            path: sp.clone(),
            line: e.line(),
            reason: e.to_string(),
        })?;
    let field = |name: &str, reason: &str| IdentifyError::Field {
        path: sp.clone(),
        field: name.into(),
        reason: reason.into(),
    };
    let num = |name: &str| -> Result<f64> {
        summary
            .get(name)
            .and_then(|v| v.as_f64())
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| field(name, "missing or not a positive number (a summary of an adapter that predates the drive facts? give them in the summary)"))
    };
    let t_s = num("period_s")?;
    let saturation_v = num("voltage_limit")?;
    let npv = summary
        .get("newton_per_volt")
        .and_then(|v| v.as_array())
        .filter(|a| a.len() == 4)
        .ok_or_else(|| field("newton_per_volt", "missing or not 4 numbers"))?;
    let mut force_per_volt = [0.0; 4];
    for (f, v) in force_per_volt.iter_mut().zip(npv) {
        *f = v
            .as_f64()
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| field("newton_per_volt", "not 4 positive numbers"))?;
    }
    let robot = match geometry {
        Some(r) => r.clone(),
        None => resolve_geometry(
            summary
                .get("geometry")
                .and_then(|g| g.as_str())
                .unwrap_or("paper"),
            &sp,
        )?,
    };

    let text = std::fs::read_to_string(csv).map_err(io(csv))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let need = |name: &str| {
        col(name).ok_or_else(|| IdentifyError::MissingStream {
            dir: csv.into(),
            stream: format!("column {name}"),
        })
    };
    let it = need("time")?;
    let mut qc = [0usize; 4];
    let mut uc = [0usize; 4];
    for i in 0..4 {
        qc[i] = need(Q[i])?;
        uc[i] = need(U[i])?;
    }
    let xc: Option<Vec<usize>> = X.iter().map(|n| col(n)).collect();

    let mut times = Vec::new();
    let mut rows: Vec<Tick> = Vec::new();
    let mut counts = ReadCounts::default();
    for (i, line) in lines.enumerate() {
        let lineno = i + 2;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != header.len() {
            return Err(IdentifyError::Line {
                path: csv.into(),
                line: lineno,
                reason: format!(
                    "{} fields, header has {} (truncated line?)",
                    f.len(),
                    header.len()
                ),
            });
        }
        let get = |c: usize| -> Result<f64> {
            f[c].trim().parse::<f64>().map_err(|_| IdentifyError::Line {
                path: csv.into(),
                line: lineno,
                reason: format!("{} {:?} is not a number", header[c], f[c]),
            })
        };
        let t = get(it)?;
        if !t.is_finite() {
            return Err(IdentifyError::Line {
                path: csv.into(),
                line: lineno,
                reason: format!("time {t} is not finite"),
            });
        }
        if let Some(&prev) = times.last() {
            if t < prev {
                return Err(IdentifyError::TimeBackwards {
                    path: csv.into(),
                    line: lineno,
                    t,
                    prev,
                });
            }
        }
        let four = |c: &[usize; 4]| -> Result<Option<[f64; 4]>> {
            let v = [get(c[0])?, get(c[1])?, get(c[2])?, get(c[3])?];
            Ok(v.iter().all(|x| x.is_finite()).then_some(v))
        };
        let q = four(&qc)?;
        let volts = four(&uc)?;
        if q.is_none() || volts.is_none() {
            counts.non_finite += 1;
        }
        let x_mocap = match &xc {
            Some(c) => four(&[c[0], c[1], c[2], c[3]])?,
            None => None,
        };
        times.push(t);
        rows.push(Tick {
            q,
            volts,
            x_mocap,
            ..Tick::default()
        });
    }
    if times.is_empty() {
        return Err(IdentifyError::Unusable {
            path: csv.into(),
            reason: "no rows".into(),
        });
    }
    counts.lines = times.len();
    let (at, segs, gaps) = grid(&times, t_s);
    counts.gaps = gaps;
    let mut segments: Vec<Segment> = segs
        .iter()
        .map(|&(t0, n)| Segment {
            t0,
            ticks: vec![Tick::default(); n],
        })
        .collect();
    for (k, row) in rows.into_iter().enumerate() {
        let (s, n) = at[k];
        segments[s].ticks[n] = row;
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
    let name = csv
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(DriveLog {
        path: csv.into(),
        day: format!("adapter:{name}"),
        name,
        controller: ControllerLaw::AdmittanceFmu,
        drive: DriveConstants {
            force_per_volt,
            saturation_v,
            t_s,
        },
        encoders: Encoders::Absolute(Box::new(robot)),
        segments,
        counts,
    })
}
