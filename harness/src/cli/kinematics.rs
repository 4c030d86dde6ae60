//! `harness kinematics ik|fk|omega|gravity|map`: the robot model on the
//! command line, human-readable or `--json`.
//!
//! JSON keys (stable, other tools rely on them): `q` (m), `passive`
//! (q11..q41, rad), `spherical` (rad), `within_limits`, `limit_violation`,
//! `omega` (deg, spec order), `min_omega`, `min_pair` (1..6), `det_j`,
//! `tau_g` (N, null at a singularity); for `fk` also `x`, `converged`,
//! `iterations`, `residual`. `--deg` only changes how pose angles are read
//! from the command line; JSON stays in SI units (rad), Omega in degrees.

use std::io::Write;
use std::path::{Path, PathBuf};

use harness::plot::{write_png, PlotError};
use plotters::prelude::*;
use robot::{
    GeometryError, GridAxis, Joints, KinematicsError, LimitViolation, MapCell, MapError, Pose,
    Robot, M_PA, POSE_AXES,
};
use serde_json::{json, Value};

/// The paper's Table A.1 singularity threshold, used as the map's default contour.
const DEFAULT_OMEGA_LIM_DEG: f64 = controller::params::OMEGA_LIM_DEG_PAPER;
/// The spec's neutral pose, the default FK guess and fixed pose of a map.
const NEUTRAL: [f64; 4] = Pose::NEUTRAL.to_array();

#[derive(clap::Args)]
pub struct Args {
    /// Geometry TOML file (keys R1..beta_MI, lengths in m, angles in deg; optional
    /// q_min, q_max, spherical_max, universal_max). Default: the paper's configuration.
    #[arg(long, global = true, value_name = "FILE")]
    geometry: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long, global = true)]
    json: bool,
    /// Pose angles (theta, psi) on the command line are in degrees, not radians.
    #[arg(long, global = true)]
    deg: bool,
    /// Report a pose outside the joint limits without failing (exit 0).
    #[arg(long, global = true)]
    ignore_limits: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Inverse kinematics: actuator lengths, passive joints, spherical angles, limit status.
    Ik(PoseArgs),
    /// Forward kinematics (Newton-Raphson) from a guess.
    Fk(FkArgs),
    /// The six Omega_ij (deg), their minimum and pair, and det J.
    Omega(PoseArgs),
    /// Gravity-compensation forces tau_g = J^-T dV/dX (N).
    Gravity(PoseArgs),
    /// min Omega and det J over a grid of two pose coordinates: CSV and PNG heat map.
    Map(MapArgs),
}

#[derive(clap::Args)]
struct PoseArgs {
    /// x_m (m)
    #[arg(value_parser = finite, allow_negative_numbers = true)]
    x: f64,
    /// z_m (m)
    #[arg(value_parser = finite, allow_negative_numbers = true)]
    z: f64,
    /// theta (rad, or deg with --deg)
    #[arg(value_parser = finite, allow_negative_numbers = true)]
    theta: f64,
    /// psi (rad, or deg with --deg)
    #[arg(value_parser = finite, allow_negative_numbers = true)]
    psi: f64,
}

#[derive(clap::Args)]
struct FkArgs {
    /// Actuator lengths q13 q23 q33 q42 (m).
    #[arg(value_parser = finite, allow_negative_numbers = true, num_args = 4, required = true,
          value_names = ["Q1", "Q2", "Q3", "Q4"])]
    q: Vec<f64>,
    /// Initial pose X Z THETA PSI (angles in rad, or deg with --deg). Default: 0 0.75 0 0.
    #[arg(long, value_parser = finite, allow_negative_numbers = true, num_args = 4,
          value_names = ["X", "Z", "THETA", "PSI"])]
    guess: Option<Vec<f64>>,
}

#[derive(clap::Args)]
struct MapArgs {
    /// Pose coordinate along the horizontal axis: x, z, theta or psi.
    #[arg(long, default_value = "psi", value_parser = coord)]
    x_axis: usize,
    /// Pose coordinate along the vertical axis.
    #[arg(long, default_value = "z", value_parser = coord)]
    y_axis: usize,
    /// Horizontal range MIN:MAX (m, or rad / deg with --deg). Default per coordinate.
    #[arg(long, value_parser = range, allow_hyphen_values = true)]
    x_range: Option<(f64, f64)>,
    /// Vertical range MIN:MAX.
    #[arg(long, value_parser = range, allow_hyphen_values = true)]
    y_range: Option<(f64, f64)>,
    /// Grid samples, `N` or `NXxNY` (each 2..2000).
    #[arg(long, default_value = "121x81", value_parser = resolution)]
    resolution: (usize, usize),
    /// The fixed pose X Z THETA PSI supplying the two coordinates not mapped.
    #[arg(long, value_parser = finite, allow_negative_numbers = true, num_args = 4,
          value_names = ["X", "Z", "THETA", "PSI"])]
    at: Option<Vec<f64>>,
    /// Omega threshold drawn as a contour (deg).
    #[arg(long, default_value_t = DEFAULT_OMEGA_LIM_DEG, value_parser = finite)]
    omega_lim: f64,
    /// CSV output file.
    #[arg(long, default_value = "kinematics_map.csv")]
    csv: PathBuf,
    /// PNG heat map output file.
    #[arg(long, default_value = "kinematics_map.png")]
    png: PathBuf,
    /// Write only the CSV.
    #[arg(long)]
    no_png: bool,
}

/// Why a `harness kinematics` command failed.
#[derive(Debug, thiserror::Error)]
pub enum KinematicsCliError {
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error("pose {pose}: {source}")]
    Kinematics {
        pose: String,
        source: KinematicsError,
    },
    #[error("pose {pose} is outside the joint limits: {violation} (use --ignore-limits to report it anyway)")]
    OutsideLimits {
        pose: String,
        violation: LimitViolation,
    },
    #[error("actuator {actuator} length {q} m is outside its range [{min}, {max}] m (use --ignore-limits to try anyway)")]
    ActuatorRange {
        actuator: usize,
        q: f64,
        min: f64,
        max: f64,
    },
    #[error("forward kinematics of q = {q}: {source}; q may be unreachable, or try a --guess closer to the pose")]
    Fk { q: String, source: KinematicsError },
    #[error(transparent)]
    Map(#[from] MapError),
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw {path}: {message}")]
    Plot { path: PathBuf, message: String },
}

fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{s}` is not a finite number"));
    }
    Ok(v)
}

fn coord(s: &str) -> Result<usize, String> {
    POSE_AXES
        .iter()
        .position(|n| n.eq_ignore_ascii_case(s.trim()))
        .ok_or_else(|| format!("`{s}` is not a pose coordinate (x, z, theta, psi)"))
}

fn range(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("`{s}` is not MIN:MAX"))?;
    let (a, b) = (finite(a)?, finite(b)?);
    if !(a < b) {
        return Err(format!("range `{s}`: MIN must be below MAX"));
    }
    Ok((a, b))
}

fn resolution(s: &str) -> Result<(usize, usize), String> {
    let one = |t: &str| -> Result<usize, String> {
        let n: usize = t
            .trim()
            .parse()
            .map_err(|_| format!("`{t}` is not a whole number"))?;
        if !(2..=2000).contains(&n) {
            return Err(format!("resolution {n} must be in 2..2000"));
        }
        Ok(n)
    };
    match s.split_once(['x', 'X']) {
        Some((a, b)) => Ok((one(a)?, one(b)?)),
        None => one(s).map(|n| (n, n)),
    }
}

pub fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    Ok(run_typed(args)?)
}

fn run_typed(args: Args) -> Result<(), KinematicsCliError> {
    let robot = match &args.geometry {
        Some(p) => Robot::from_toml_file(p)?,
        None => Robot::paper(),
    };
    let ctx = Ctx {
        robot,
        json: args.json,
        deg: args.deg,
        ignore_limits: args.ignore_limits,
    };
    match &args.command {
        Command::Ik(p) => ctx.pose_command(p, PoseCommand::Ik),
        Command::Omega(p) => ctx.pose_command(p, PoseCommand::Omega),
        Command::Gravity(p) => ctx.pose_command(p, PoseCommand::Gravity),
        Command::Fk(f) => ctx.fk(f),
        Command::Map(m) => ctx.map(m),
    }
}

#[derive(Clone, Copy, PartialEq)]
enum PoseCommand {
    Ik,
    Omega,
    Gravity,
}

struct Ctx {
    robot: Robot,
    json: bool,
    deg: bool,
    ignore_limits: bool,
}

fn fmt_pose(x: &Pose) -> String {
    format!(
        "[{:.6} m, {:.6} m, {:.4} deg, {:.4} deg]",
        x[0],
        x[1],
        x[2].to_degrees(),
        x[3].to_degrees()
    )
}

fn fmt_q(q: &Joints) -> String {
    format!("[{:.6}, {:.6}, {:.6}, {:.6}] m", q[0], q[1], q[2], q[3])
}

/// Everything known about one pose, for output.
struct Report {
    x: Pose,
    ik: robot::Ik,
    limits: Result<(), LimitViolation>,
    omega: robot::OmegaReport,
    tau_g: Result<Joints, KinematicsError>,
}

impl Ctx {
    fn pose(&self, v: [f64; 4]) -> Pose {
        let k = if self.deg {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        };
        Pose::new(v[0], v[1], v[2] * k, v[3] * k)
    }

    /// The neutral pose in command-line units (angles in degrees with --deg),
    /// so that [`Ctx::pose`] maps it back to SI.
    fn neutral_input(&self) -> [f64; 4] {
        let k = if self.deg {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        [NEUTRAL[0], NEUTRAL[1], NEUTRAL[2] * k, NEUTRAL[3] * k]
    }

    fn report(&self, x: &Pose) -> Result<Report, KinematicsCliError> {
        let ik = self
            .robot
            .ik(x)
            .map_err(|source| KinematicsCliError::Kinematics {
                pose: fmt_pose(x),
                source,
            })?;
        Ok(Report {
            x: *x,
            ik,
            limits: self.robot.check_limits(x, &ik),
            omega: self.robot.omega_from_ik(x, &ik),
            tau_g: self.robot.gravity_forces(x),
        })
    }

    fn pose_command(&self, p: &PoseArgs, cmd: PoseCommand) -> Result<(), KinematicsCliError> {
        let x = self.pose([p.x, p.z, p.theta, p.psi]);
        let rep = self.report(&x)?;
        if self.json {
            print_json(&report_json(&rep));
        } else {
            match cmd {
                PoseCommand::Ik => print_ik(&self.robot, &rep),
                PoseCommand::Omega => print_omega(&rep),
                PoseCommand::Gravity => print_gravity(&rep),
            }
        }
        if cmd == PoseCommand::Gravity {
            if let Err(source) = rep.tau_g {
                return Err(KinematicsCliError::Kinematics {
                    pose: fmt_pose(&x),
                    source,
                });
            }
        }
        self.limit_verdict(&rep)
    }

    fn limit_verdict(&self, rep: &Report) -> Result<(), KinematicsCliError> {
        match rep.limits {
            Err(violation) if !self.ignore_limits => Err(KinematicsCliError::OutsideLimits {
                pose: fmt_pose(&rep.x),
                violation,
            }),
            _ => Ok(()),
        }
    }

    fn fk(&self, f: &FkArgs) -> Result<(), KinematicsCliError> {
        let q = Joints::new(f.q[0], f.q[1], f.q[2], f.q[3]);
        let guess = self.pose(match &f.guess {
            Some(g) => [g[0], g[1], g[2], g[3]],
            None => self.neutral_input(),
        });
        if !self.ignore_limits {
            let lim = &self.robot.limits;
            for i in 0..4 {
                if !(q[i] >= lim.q_min[i] && q[i] <= lim.q_max[i]) {
                    return Err(KinematicsCliError::ActuatorRange {
                        actuator: i + 1,
                        q: q[i],
                        min: lim.q_min[i],
                        max: lim.q_max[i],
                    });
                }
            }
        }
        match self.robot.fk(&q, &guess) {
            Ok(sol) => {
                let rep = self.report(&sol.x)?;
                if self.json {
                    let mut v = report_json(&rep);
                    v["x"] = json!(sol.x.as_slice());
                    v["converged"] = json!(true);
                    v["iterations"] = json!(sol.iterations);
                    v["residual"] = json!(sol.residual);
                    print_json(&v);
                } else {
                    println!("pose       {}", fmt_pose(&sol.x));
                    println!(
                        "           x = {:.9} m, z = {:.9} m, theta = {:.9} rad, psi = {:.9} rad",
                        sol.x[0], sol.x[1], sol.x[2], sol.x[3]
                    );
                    println!(
                        "converged  in {} iterations, residual {:.3e} m (from guess {})",
                        sol.iterations,
                        sol.residual,
                        fmt_pose(&guess)
                    );
                    print_limits(&rep);
                    println!(
                        "min Omega  {:.3} deg (pair {}), det J {}",
                        rep.omega.min,
                        rep.omega.min_pair,
                        fmt_det(rep.omega.det_j)
                    );
                }
                self.limit_verdict(&rep)
            }
            Err(source) => {
                if self.json {
                    let (iterations, residual) = match source {
                        KinematicsError::FkNotConverged {
                            iterations,
                            residual,
                        } => (json!(iterations), json!(residual)),
                        _ => (Value::Null, Value::Null),
                    };
                    print_json(&json!({
                        "x": Value::Null,
                        "converged": false,
                        "iterations": iterations,
                        "residual": residual,
                        "error": source.to_string(),
                    }));
                }
                Err(KinematicsCliError::Fk {
                    q: fmt_q(&q),
                    source,
                })
            }
        }
    }

    fn map(&self, m: &MapArgs) -> Result<(), KinematicsCliError> {
        let at = self.pose(match &m.at {
            Some(a) => [a[0], a[1], a[2], a[3]],
            None => self.neutral_input(),
        });
        let axis = |coord: usize, r: Option<(f64, f64)>, steps: usize| {
            let (min, max) = match r {
                Some((a, b)) if coord >= 2 && self.deg => (a.to_radians(), b.to_radians()),
                Some(ab) => ab,
                None => default_range(coord),
            };
            GridAxis {
                coord,
                min,
                max,
                steps,
            }
        };
        let a = axis(m.x_axis, m.x_range, m.resolution.0);
        let b = axis(m.y_axis, m.y_range, m.resolution.1);
        let cells = self.robot.omega_map(&at, a, b)?;
        write_csv(&m.csv, &cells)?;
        if !m.no_png {
            draw_map(&m.png, &cells, a, b, &at, m.omega_lim)?;
        }
        let inside: Vec<&MapCell> = cells.iter().filter(|c| c.within_limits).collect();
        let lowest = inside
            .iter()
            .min_by(|p, q| p.min_omega.total_cmp(&q.min_omega));
        let sign_change =
            inside.iter().any(|c| c.det_j < 0.0) && inside.iter().any(|c| c.det_j > 0.0);
        let below = inside.iter().filter(|c| c.min_omega < m.omega_lim).count();
        if self.json {
            print_json(&json!({
                "csv": m.csv.display().to_string(),
                "png": if m.no_png { Value::Null } else { json!(m.png.display().to_string()) },
                "x_axis": POSE_AXES[a.coord], "y_axis": POSE_AXES[b.coord],
                "x_range": [a.min, a.max], "y_range": [b.min, b.max],
                "resolution": [a.steps, b.steps],
                "at": at.as_slice(),
                "cells": cells.len(),
                "cells_within_limits": inside.len(),
                "cells_below_omega_lim": below,
                "omega_lim": m.omega_lim,
                "min_omega": lowest.map(|c| c.min_omega),
                "min_omega_at": lowest.map(|c| c.x.as_slice().to_vec()),
                "det_j_changes_sign": sign_change,
            }));
        } else {
            println!(
                "map        min Omega over {} ({} samples) x {} ({} samples), others at {}",
                POSE_AXES[a.coord],
                a.steps,
                POSE_AXES[b.coord],
                b.steps,
                fmt_pose(&at)
            );
            println!(
                "inside     {} of {} cells within the joint limits",
                inside.len(),
                cells.len()
            );
            if let Some(c) = lowest {
                println!(
                    "lowest     min Omega {:.3} deg at {} (pair {})",
                    c.min_omega,
                    fmt_pose(&c.x),
                    c.min_pair
                );
            }
            println!(
                "below      {below} cells within limits have min Omega < {} deg",
                m.omega_lim
            );
            println!(
                "det J      {}",
                if sign_change {
                    "changes sign inside the joint limits: a Type II singularity is reachable"
                } else {
                    "keeps its sign inside the joint limits"
                }
            );
            println!("wrote      {}", m.csv.display());
            if !m.no_png {
                println!("wrote      {}", m.png.display());
            }
        }
        Ok(())
    }
}

fn default_range(coord: usize) -> (f64, f64) {
    match coord {
        0 => (-0.1, 0.1),
        1 => (0.65, 0.85),
        2 => (-30f64.to_radians(), 30f64.to_radians()),
        _ => (-45f64.to_radians(), 15f64.to_radians()),
    }
}

fn print_json(v: &Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(v).unwrap_or_else(|_| v.to_string())
    );
}

fn report_json(r: &Report) -> Value {
    let p = r.ik.passive;
    json!({
        "pose": r.x.as_slice(),
        "q": r.ik.q.as_slice(),
        "passive": {
            "q11": p.q11, "q12": p.q12, "q21": p.q21, "q22": p.q22,
            "q31": p.q31, "q32": p.q32, "q41": p.q41,
        },
        "spherical": r.ik.spherical,
        "within_limits": r.limits.is_ok(),
        "limit_violation": r.limits.err().map(|v| v.to_string()),
        "omega": r.omega.omega,
        "min_omega": r.omega.min,
        "min_pair": r.omega.min_pair,
        "min_pair_limbs": M_PA[r.omega.min_pair - 1],
        "det_j": r.omega.det_j,
        "tau_g": r.tau_g.ok().map(|t| t.as_slice().to_vec()),
    })
}

/// det J in fixed notation, or scientific near a singularity.
fn fmt_det(d: f64) -> String {
    if d.abs() >= 1e-4 {
        format!("{d:.6}")
    } else {
        format!("{d:.3e} (near a Type II singularity)")
    }
}

fn print_limits(r: &Report) {
    match &r.limits {
        Ok(()) => println!("limits     within the joint limits"),
        Err(v) => println!("limits     OUTSIDE: {v}"),
    }
}

fn print_ik(robot: &Robot, r: &Report) {
    let p = r.ik.passive.to_array().map(f64::to_degrees);
    println!("pose       {}", fmt_pose(&r.x));
    println!(
        "actuators  q13 = {:.6} m, q23 = {:.6} m, q33 = {:.6} m, q42 = {:.6} m",
        r.ik.q[0], r.ik.q[1], r.ik.q[2], r.ik.q[3]
    );
    println!(
        "passive    q11 = {:.3}, q12 = {:.3}, q21 = {:.3}, q22 = {:.3}, q31 = {:.3}, q32 = {:.3}, q41 = {:.3} deg",
        p[0], p[1], p[2], p[3], p[4], p[5], p[6]
    );
    let s = r.ik.spherical.map(f64::to_degrees);
    println!(
        "spherical  {:.3}, {:.3}, {:.3} deg (limit {:.1} deg)",
        s[0],
        s[1],
        s[2],
        robot.limits.spherical_max.to_degrees()
    );
    print_limits(r);
}

fn print_omega(r: &Report) {
    println!("pose       {}", fmt_pose(&r.x));
    for (k, [i, j]) in M_PA.iter().enumerate() {
        let mark = if k + 1 == r.omega.min_pair {
            "  <- min"
        } else {
            ""
        };
        println!("Omega_{i}{j}   {:8.3} deg{mark}", r.omega.omega[k]);
    }
    let [i, j] = M_PA[r.omega.min_pair - 1];
    println!(
        "min Omega  {:.3} deg, pair {} (limbs {i} and {j})",
        r.omega.min, r.omega.min_pair
    );
    println!("det J      {}", fmt_det(r.omega.det_j));
    print_limits(r);
}

fn print_gravity(r: &Report) {
    println!("pose       {}", fmt_pose(&r.x));
    match &r.tau_g {
        Ok(t) => println!(
            "tau_g      {:.3} N, {:.3} N, {:.3} N, {:.3} N (positive extends the actuator)",
            t[0], t[1], t[2], t[3]
        ),
        Err(e) => println!("tau_g      undefined: {e}"),
    }
    println!("det J      {}", fmt_det(r.omega.det_j));
    print_limits(r);
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> KinematicsCliError + '_ {
    move |source| KinematicsCliError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn write_csv(path: &Path, cells: &[MapCell]) -> Result<(), KinematicsCliError> {
    let file = std::fs::File::create(path).map_err(io_err(path))?;
    let mut w = std::io::BufWriter::new(file);
    let mut body = || -> std::io::Result<()> {
        writeln!(
            w,
            "x_m,z_m,theta_rad,psi_rad,min_omega_deg,min_pair,det_j,within_limits,limit_margin,reachable"
        )?;
        for c in cells {
            let num = |v: f64| {
                if v.is_finite() {
                    format!("{v:.9}")
                } else {
                    String::new()
                }
            };
            writeln!(
                w,
                "{:.9},{:.9},{:.9},{:.9},{},{},{},{},{},{}",
                c.x[0],
                c.x[1],
                c.x[2],
                c.x[3],
                num(c.min_omega),
                c.min_pair,
                num(c.det_j),
                c.within_limits,
                num(c.limit_margin),
                c.reachable
            )?;
        }
        w.flush()
    };
    body().map_err(io_err(path))
}

// ---------------------------------------------------------------------------
// The PNG heat map.

/// Display value of a pose coordinate: lengths in m, angles in deg.
fn display(coord: usize, v: f64) -> f64 {
    if coord >= 2 {
        v.to_degrees()
    } else {
        v
    }
}

fn axis_label(coord: usize) -> String {
    match coord {
        0 => "x_m (m)".into(),
        1 => "z_m (m)".into(),
        2 => "θ (deg)".into(),
        _ => "ψ (deg)".into(),
    }
}

/// A perceptual blue-green-yellow scale (viridis control points), t in [0, 1].
fn colormap(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

fn fade(c: RGBColor, amount: f64) -> RGBColor {
    let f = |v: u8| (v as f64 + (255.0 - v as f64) * amount).round() as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

type Segment = ((f64, f64), (f64, f64));

/// Marching squares over a row-major grid (`na` columns), at `level`, in
/// fractional grid coordinates. Cells with a NaN corner are skipped.
fn contour(values: &[f64], na: usize, nb: usize, level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    let v = |i: usize, j: usize| values[j * na + i] - level;
    for j in 0..nb.saturating_sub(1) {
        for i in 0..na.saturating_sub(1) {
            // Corners counter-clockwise; edges between consecutive corners.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let vals = corners.map(|(a, b)| v(a, b));
            if vals.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut pts: [(f64, f64); 4] = [(0.0, 0.0); 4];
            let mut n = 0;
            for e in 0..4 {
                let (p, q) = (e, (e + 1) % 4);
                let (vp, vq) = (vals[p], vals[q]);
                if (vp < 0.0) != (vq < 0.0) {
                    let t = vp / (vp - vq);
                    let (a, b) = (corners[p], corners[q]);
                    pts[n] = (
                        a.0 as f64 + t * (b.0 as f64 - a.0 as f64),
                        a.1 as f64 + t * (b.1 as f64 - a.1 as f64),
                    );
                    n += 1;
                }
            }
            if n >= 2 {
                out.push((pts[0], pts[1]));
            }
            if n == 4 {
                out.push((pts[2], pts[3]));
            }
        }
    }
    out
}

fn draw_map(
    path: &Path,
    cells: &[MapCell],
    a: GridAxis,
    b: GridAxis,
    at: &Pose,
    omega_lim: f64,
) -> Result<(), KinematicsCliError> {
    let size = (1000u32, 720u32);
    write_png(path, size, |buf| {
        render(buf, size, cells, a, b, at, omega_lim)
    })
    .map_err(|e| match e {
        PlotError::Create(e) => io_err(path)(e),
        PlotError::Draw(message) => KinematicsCliError::Plot {
            path: path.to_path_buf(),
            message,
        },
    })
}

fn render(
    buf: &mut [u8],
    size: (u32, u32),
    cells: &[MapCell],
    a: GridAxis,
    b: GridAxis,
    at: &Pose,
    omega_lim: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::with_buffer(buf, size).into_drawing_area();
    root.fill(&WHITE)?;
    let (main, bar) = root.split_horizontally(size.0 - 130);

    let (x0, x1) = (display(a.coord, a.min), display(a.coord, a.max));
    let (y0, y1) = (display(b.coord, b.min), display(b.coord, b.max));
    let (dx, dy) = (
        (x1 - x0) / (a.steps - 1) as f64,
        (y1 - y0) / (b.steps - 1) as f64,
    );
    let fixed: Vec<String> = (0..4)
        .filter(|&k| k != a.coord && k != b.coord)
        .map(|k| match k {
            0 | 1 => format!("{} = {:.3} m", POSE_AXES[k], at[k]),
            _ => format!(
                "{} = {:.1}°",
                if k == 2 { "θ" } else { "ψ" },
                at[k].to_degrees()
            ),
        })
        .collect();
    let title = format!(
        "min Ω (deg) over {} × {}, {}",
        POSE_AXES[a.coord],
        POSE_AXES[b.coord],
        fixed.join(", ")
    );
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (x0 - dx / 2.0)..(x1 + dx / 2.0),
            (y0 - dy / 2.0)..(y1 + dy / 2.0),
        )?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(axis_label(a.coord))
        .y_desc(axis_label(b.coord))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()?;

    let vmax = cells
        .iter()
        .filter(|c| c.reachable && c.min_omega.is_finite())
        .map(|c| c.min_omega)
        .fold(0.0f64, f64::max)
        .max(omega_lim * 2.0)
        .min(90.0);
    chart.draw_series(cells.iter().map(|c| {
        let (cx, cy) = (
            display(a.coord, c.x[a.coord]),
            display(b.coord, c.x[b.coord]),
        );
        let color = if !c.reachable {
            RGBColor(200, 200, 200)
        } else {
            let base = colormap(c.min_omega / vmax);
            if c.within_limits {
                base
            } else {
                fade(base, 0.65)
            }
        };
        Rectangle::new(
            [
                (cx - dx / 2.0, cy - dy / 2.0),
                (cx + dx / 2.0, cy + dy / 2.0),
            ],
            color.filled(),
        )
    }))?;

    let to_plot = |(i, j): (f64, f64)| (x0 + i * dx, y0 + j * dy);
    let omega_vals: Vec<f64> = cells.iter().map(|c| c.min_omega).collect();
    let det_vals: Vec<f64> = cells.iter().map(|c| c.det_j).collect();
    let limit_vals: Vec<f64> = cells.iter().map(|c| c.limit_margin).collect();
    let layers: [(&[f64], f64, RGBColor, u32, String); 3] = [
        (
            &limit_vals,
            0.0,
            BLACK,
            3,
            "joint-limit boundary (faded: outside)".to_string(),
        ),
        (
            &omega_vals,
            omega_lim,
            RGBColor(230, 30, 30),
            3,
            format!("min Ω = Ω_lim = {omega_lim}°"),
        ),
        (
            &det_vals,
            0.0,
            RGBColor(255, 0, 255),
            2,
            "det J = 0 (Type II singularity)".to_string(),
        ),
    ];
    for (vals, level, color, width, label) in layers {
        let segs = contour(vals, a.steps, b.steps, level);
        let style = ShapeStyle::from(&color).stroke_width(width);
        chart
            .draw_series(
                segs.into_iter()
                    .map(move |(p, q)| PathElement::new(vec![to_plot(p), to_plot(q)], style)),
            )?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;

    // Colour bar.
    let bar = bar.margin(60, 60, 20, 50);
    let (bw, bh) = bar.dim_in_pixel();
    let steps = bh.max(1) as i32;
    for k in 0..steps {
        let t = 1.0 - k as f64 / (steps - 1).max(1) as f64;
        bar.draw(&Rectangle::new([(0, k), (24, k + 1)], colormap(t).filled()))?;
    }
    bar.draw(&Rectangle::new(
        [(0, 0), (24, steps)],
        BLACK.stroke_width(1),
    ))?;
    let font = ("sans-serif", 14).into_font();
    for k in 0..=4 {
        let v = vmax * (4 - k) as f64 / 4.0;
        let y = (k as f64 / 4.0 * (steps - 1) as f64) as i32;
        bar.draw(&Text::new(format!("{v:.1}°"), (30, y - 7), font.clone()))?;
    }
    let ylim = ((1.0 - omega_lim / vmax) * (steps - 1) as f64) as i32;
    bar.draw(&PathElement::new(
        vec![(0, ylim), (24, ylim)],
        RGBColor(230, 30, 30).stroke_width(3),
    ))?;
    let _ = bw;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_of_a_ramp_is_a_straight_line() {
        // f = i on a 5x3 grid: the level 1.5 crosses every row between i = 1 and 2.
        let vals: Vec<f64> = (0..3).flat_map(|_| (0..5).map(|i| i as f64)).collect();
        let segs = contour(&vals, 5, 3, 1.5);
        assert_eq!(segs.len(), 2);
        for (p, q) in segs {
            assert!((p.0 - 1.5).abs() < 1e-12 && (q.0 - 1.5).abs() < 1e-12);
        }
    }

    #[test]
    fn parsers_reject_bad_values() {
        assert!(finite("nan").is_err());
        assert!(finite("inf").is_err());
        assert!(finite("abc").is_err());
        assert_eq!(finite("-0.5"), Ok(-0.5));
        assert_eq!(range("-40:10"), Ok((-40.0, 10.0)));
        assert!(range("10:-40").is_err());
        assert_eq!(resolution("31x21"), Ok((31, 21)));
        assert_eq!(resolution("50"), Ok((50, 50)));
        assert!(resolution("1").is_err());
        assert_eq!(coord("Psi"), Ok(3));
        assert!(coord("y").is_err());
    }
}
