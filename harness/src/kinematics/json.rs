//! The `--json` reports of `harness kinematics`, one struct per command.
//!
//! Keys are stable (other tools read them): SI units (m, rad; `--deg` only
//! changes how the command line is read), Omega in degrees, `null` where a
//! value is undefined (`tau_g` at a singularity, a map without PNG).

use robot::{FkSolution, KinematicsError, Passive, PoseReport, M_PA, POSE_AXES};
use serde::Serialize;

use super::map::{MapGrid, MapReport};

/// `ik`, `omega` and `gravity`: everything about one pose.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PoseJson {
    /// `[x_m, z_m, theta, psi]` (m, m, rad, rad).
    pub pose: [f64; 4],
    /// Actuator lengths `[q13, q23, q33, q42]` (m).
    pub q: [f64; 4],
    /// `q11 .. q41` (rad).
    pub passive: Passive,
    /// Spherical joint angles of limbs 1..3 (rad).
    pub spherical: [f64; 3],
    pub within_limits: bool,
    /// The first violated limit, in words.
    pub limit_violation: Option<String>,
    /// `Omega_ij` (deg) in the spec's pair order.
    pub omega: [f64; 6],
    pub min_omega: f64,
    /// The minimum's pair, 1..6, and its two limbs.
    pub min_pair: usize,
    pub min_pair_limbs: [usize; 2],
    pub det_j: f64,
    /// Gravity compensation forces (N); `null` at a singularity.
    pub tau_g: Option<[f64; 4]>,
}

impl From<&PoseReport> for PoseJson {
    fn from(r: &PoseReport) -> PoseJson {
        PoseJson {
            pose: r.x.to_array(),
            q: r.ik.q.to_array(),
            passive: r.ik.passive,
            spherical: r.ik.spherical,
            within_limits: r.limits.is_ok(),
            limit_violation: r.limits.err().map(|v| v.to_string()),
            omega: r.omega.omega,
            min_omega: r.omega.min,
            min_pair: r.omega.min_pair,
            min_pair_limbs: M_PA[r.omega.min_pair - 1],
            det_j: r.omega.det_j,
            tau_g: r.tau_g.ok().map(|t| t.to_array()),
        }
    }
}

/// `fk`: the solved pose and its convergence, then the pose's report; on
/// failure `x` is `null`, `converged` false and `error` says why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FkJson {
    pub x: Option<[f64; 4]>,
    pub converged: bool,
    /// Newton-Raphson updates taken (`null` if the solve stopped before).
    pub iterations: Option<u32>,
    /// `max |q(x) - q|` (m) at the last iterate.
    pub residual: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    #[serde(flatten)]
    pub report: Option<PoseJson>,
}

impl FkJson {
    pub fn solved(sol: &FkSolution, report: &PoseReport) -> FkJson {
        FkJson {
            x: Some(sol.x.to_array()),
            converged: true,
            iterations: Some(sol.iterations),
            residual: Some(sol.residual),
            error: None,
            report: Some(report.into()),
        }
    }

    pub fn failed(e: &KinematicsError) -> FkJson {
        let (iterations, residual) = match *e {
            KinematicsError::FkNotConverged {
                iterations,
                residual,
            } => (Some(iterations), Some(residual)),
            _ => (None, None),
        };
        FkJson {
            x: None,
            converged: false,
            iterations,
            residual,
            error: Some(e.to_string()),
            report: None,
        }
    }
}

/// `map`: the grid, the files written and what the map says within the
/// joint limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MapJson {
    pub x_axis: &'static str,
    pub y_axis: &'static str,
    /// `[min, max]` (m or rad).
    pub x_range: [f64; 2],
    pub y_range: [f64; 2],
    pub resolution: [usize; 2],
    /// The fixed pose supplying the two coordinates not mapped.
    pub at: [f64; 4],
    pub omega_lim: f64,
    pub cells: usize,
    pub cells_within_limits: usize,
    pub cells_below_omega_lim: usize,
    /// The smallest min Omega within the limits (deg) and its pose.
    pub min_omega: Option<f64>,
    pub min_omega_at: Option<[f64; 4]>,
    pub det_j_changes_sign: bool,
    pub csv: String,
    pub png: Option<String>,
}

impl From<&MapReport<'_>> for MapJson {
    fn from(r: &MapReport<'_>) -> MapJson {
        let MapGrid { x, y, at, .. } = r.grid;
        let s = &r.summary;
        MapJson {
            x_axis: POSE_AXES[x.coord],
            y_axis: POSE_AXES[y.coord],
            x_range: [x.min, x.max],
            y_range: [y.min, y.max],
            resolution: [x.steps, y.steps],
            at: at.to_array(),
            omega_lim: r.grid.omega_lim,
            cells: s.cells,
            cells_within_limits: s.within_limits,
            cells_below_omega_lim: s.below_omega_lim,
            min_omega: s.lowest.map(|c| c.min_omega),
            min_omega_at: s.lowest.map(|c| c.x.to_array()),
            det_j_changes_sign: s.det_j_changes_sign,
            csv: r.csv.display().to_string(),
            png: r.png.map(|p| p.display().to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robot::{Pose, Robot};
    use serde_json::Value;

    #[test]
    fn the_pose_report_has_the_documented_keys_in_si_units() {
        let r = Robot::paper();
        let rep = r.pose_report(&Pose::new(0.0, 0.75, 0.0, -0.2)).unwrap();
        let v: Value = serde_json::to_value(PoseJson::from(&rep)).unwrap();
        // (A `Value` lists its keys sorted.)
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        assert_eq!(
            keys,
            [
                "det_j",
                "limit_violation",
                "min_omega",
                "min_pair",
                "min_pair_limbs",
                "omega",
                "passive",
                "pose",
                "q",
                "spherical",
                "tau_g",
                "within_limits"
            ]
        );
        assert_eq!(v["pose"][3], -0.2);
        assert_eq!(v["passive"]["q41"], rep.ik.passive.q41);
        assert_eq!(
            v["min_pair_limbs"],
            serde_json::json!(M_PA[rep.omega.min_pair - 1])
        );
        assert_eq!(v["limit_violation"], Value::Null);
        assert_eq!(v["tau_g"][3], rep.tau_g.unwrap()[3]);
    }

    #[test]
    fn a_failed_fk_has_no_pose_keys_and_says_why() {
        let e = KinematicsError::FkNotConverged {
            iterations: 8,
            residual: 0.11,
        };
        let v: Value = serde_json::to_value(FkJson::failed(&e)).unwrap();
        assert_eq!(
            v,
            serde_json::json!({
                "x": null, "converged": false, "iterations": 8, "residual": 0.11,
                "error": e.to_string(),
            })
        );
        let v = serde_json::to_value(FkJson::failed(&KinematicsError::Singular)).unwrap();
        assert_eq!(
            (&v["iterations"], &v["residual"]),
            (&Value::Null, &Value::Null)
        );
    }

    #[test]
    fn a_solved_fk_carries_the_pose_report_beside_the_convergence() {
        let r = Robot::paper();
        let q = r.ik(&Pose::NEUTRAL).unwrap().q;
        let sol = r.fk(&q, &Pose::new(0.01, 0.74, 0.02, -0.1)).unwrap();
        let rep = r.pose_report(&sol.x).unwrap();
        let v = serde_json::to_value(FkJson::solved(&sol, &rep)).unwrap();
        assert_eq!(v["converged"], true);
        assert_eq!(v["x"], v["pose"]);
        assert!(v.get("error").is_none() && v["q"].is_array() && v["omega"].is_array());
    }
}
