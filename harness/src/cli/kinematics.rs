//! `harness kinematics ik|fk|omega|gravity|map`: the robot model on the
//! command line, human-readable or `--json`. This module reads the command
//! line; [`robot`] computes, [`harness::kinematics`] words the answer (the
//! JSON reports and their keys in `kinematics::json`). `--deg` only changes
//! how pose angles are read from the command line; JSON stays in SI units
//! (rad), Omega in degrees.

use std::path::PathBuf;

use harness::kinematics::json::{FkJson, MapJson, PoseJson};
use harness::kinematics::map::{self as map_output, MapGrid, MapOutputError, MapReport};
use harness::kinematics::text;
use robot::{
    GeometryError, GridAxis, Joints, KinematicsError, LimitViolation, MapError, MapSummary, Pose,
    PoseReport, Robot, DEFAULT_MAP_RANGES, POSE_AXES,
};

/// The paper's Table A.1 singularity threshold, used as the map's default contour.
const DEFAULT_OMEGA_LIM_DEG: f64 = controller::params::OMEGA_LIM_DEG_PAPER;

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
    #[error(transparent)]
    MapOutput(#[from] MapOutputError),
    #[error("cannot write the JSON report: {0}")]
    Json(#[from] serde_json::Error),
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

fn print_json(report: &impl serde::Serialize) -> Result<(), KinematicsCliError> {
    println!("{}", serde_json::to_string_pretty(report)?);
    Ok(())
}

impl Ctx {
    /// A pose from the command line (angles in degrees with --deg), or the
    /// neutral pose.
    fn pose(&self, v: Option<&[f64]>) -> Pose {
        let Some(v) = v else {
            return Pose::NEUTRAL;
        };
        let k = if self.deg {
            std::f64::consts::PI / 180.0
        } else {
            1.0
        };
        Pose::new(v[0], v[1], v[2] * k, v[3] * k)
    }

    fn report(&self, x: &Pose) -> Result<PoseReport, KinematicsCliError> {
        self.robot
            .pose_report(x)
            .map_err(|source| KinematicsCliError::Kinematics {
                pose: text::pose(x),
                source,
            })
    }

    fn pose_command(&self, p: &PoseArgs, cmd: PoseCommand) -> Result<(), KinematicsCliError> {
        let x = self.pose(Some(&[p.x, p.z, p.theta, p.psi]));
        let rep = self.report(&x)?;
        if self.json {
            print_json(&PoseJson::from(&rep))?;
        } else {
            print!(
                "{}",
                match cmd {
                    PoseCommand::Ik => text::ik(&self.robot, &rep),
                    PoseCommand::Omega => text::omega(&rep),
                    PoseCommand::Gravity => text::gravity(&rep),
                }
            );
        }
        if cmd == PoseCommand::Gravity {
            if let Err(source) = rep.tau_g {
                return Err(KinematicsCliError::Kinematics {
                    pose: text::pose(&x),
                    source,
                });
            }
        }
        self.limit_verdict(&rep)
    }

    fn limit_verdict(&self, rep: &PoseReport) -> Result<(), KinematicsCliError> {
        match rep.limits {
            Err(violation) if !self.ignore_limits => Err(KinematicsCliError::OutsideLimits {
                pose: text::pose(&rep.x),
                violation,
            }),
            _ => Ok(()),
        }
    }

    fn fk(&self, f: &FkArgs) -> Result<(), KinematicsCliError> {
        let q = Joints::new(f.q[0], f.q[1], f.q[2], f.q[3]);
        let guess = self.pose(f.guess.as_deref());
        if !self.ignore_limits {
            if let Err(
                LimitViolation::ActuatorMin { actuator, q, .. }
                | LimitViolation::ActuatorMax { actuator, q, .. },
            ) = self.robot.limits.check_actuators(&q)
            {
                let range = self.robot.limits.actuator(actuator - 1);
                return Err(KinematicsCliError::ActuatorRange {
                    actuator,
                    q,
                    min: range.min,
                    max: range.max,
                });
            }
        }
        match self.robot.fk(&q, &guess) {
            Ok(sol) => {
                let rep = self.report(&sol.x)?;
                if self.json {
                    print_json(&FkJson::solved(&sol, &rep))?;
                } else {
                    print!("{}", text::fk(&sol, &guess, &rep));
                }
                self.limit_verdict(&rep)
            }
            Err(source) => {
                if self.json {
                    print_json(&FkJson::failed(&source))?;
                }
                Err(KinematicsCliError::Fk {
                    q: text::joints(&q),
                    source,
                })
            }
        }
    }

    fn map(&self, m: &MapArgs) -> Result<(), KinematicsCliError> {
        let at = self.pose(m.at.as_deref());
        let axis = |coord: usize, r: Option<(f64, f64)>, steps: usize| {
            let (min, max) = match r {
                Some((a, b)) if coord >= 2 && self.deg => (a.to_radians(), b.to_radians()),
                Some(ab) => ab,
                None => DEFAULT_MAP_RANGES[coord],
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
        let grid = MapGrid {
            x: a,
            y: b,
            at,
            omega_lim: m.omega_lim,
        };
        map_output::write_csv(&m.csv, &cells)?;
        let png = (!m.no_png).then_some(m.png.as_path());
        if let Some(png) = png {
            map_output::write_png(png, &cells, &grid)?;
        }
        let report = MapReport {
            grid,
            summary: MapSummary::new(&cells, m.omega_lim),
            csv: &m.csv,
            png,
        };
        if self.json {
            print_json(&MapJson::from(&report))?;
        } else {
            print!("{}", text::map(&report));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
