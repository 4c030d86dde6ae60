//! Singularity maps: min Omega and det J over a grid of two pose coordinates,
//! the other two held fixed (what `harness kinematics map` draws).

use crate::kinematics::KinematicsError;
use crate::{Pose, Robot};

/// One axis of a map grid: pose coordinate `coord` (0 = x, 1 = z, 2 = theta,
/// 3 = psi) from `min` to `max` (m or rad) in `steps` samples (both ends included).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridAxis {
    pub coord: usize,
    pub min: f64,
    pub max: f64,
    pub steps: usize,
}

impl GridAxis {
    /// Sample `i` of `steps`.
    pub fn value(&self, i: usize) -> f64 {
        if self.steps <= 1 {
            return self.min;
        }
        self.min + (self.max - self.min) * i as f64 / (self.steps - 1) as f64
    }
}

/// One grid point of a map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapCell {
    /// The full pose of the cell.
    pub x: Pose,
    /// Indices along the first and second axis.
    pub i: usize,
    pub j: usize,
    /// Minimum Omega (deg) and its pair (1..6); NaN / 0 where IK fails.
    pub min_omega: f64,
    pub min_pair: usize,
    pub det_j: f64,
    /// IK exists and every joint limit holds.
    pub within_limits: bool,
    /// Smallest normalised slack to any joint limit (actuator slack over the
    /// stroke, angle slack over the angle limit): positive inside, zero on
    /// the boundary, smooth, so its zero contour draws the limit boundary.
    pub limit_margin: f64,
    /// The inverse kinematics has a solution at all.
    pub reachable: bool,
}

/// The range of each pose coordinate a map spans unless told otherwise
/// (m, m, rad, rad): the workspace around the neutral pose, a little beyond
/// the joint limits, with the singularity at psi ~ -34 deg inside.
pub const DEFAULT_MAP_RANGES: [(f64, f64); 4] = [
    (-0.1, 0.1),
    (0.65, 0.85),
    ((-30f64).to_radians(), 30f64.to_radians()),
    ((-45f64).to_radians(), 15f64.to_radians()),
];

/// What a map says about the reachable workspace within the joint limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapSummary {
    pub cells: usize,
    /// Cells whose pose keeps every joint limit.
    pub within_limits: usize,
    /// Cells within the limits whose min Omega is below the threshold.
    pub below_omega_lim: usize,
    /// The cell within the limits with the smallest min Omega (the first on a tie).
    pub lowest: Option<MapCell>,
    /// det J takes both signs within the limits: a Type II singularity is
    /// reachable without leaving them.
    pub det_j_changes_sign: bool,
}

impl MapSummary {
    /// Summarises `cells` against the singularity threshold `omega_lim` (deg).
    pub fn new(cells: &[MapCell], omega_lim: f64) -> MapSummary {
        let inside = || cells.iter().filter(|c| c.within_limits);
        MapSummary {
            cells: cells.len(),
            within_limits: inside().count(),
            below_omega_lim: inside().filter(|c| c.min_omega < omega_lim).count(),
            lowest: inside()
                .min_by(|p, q| p.min_omega.total_cmp(&q.min_omega))
                .copied(),
            det_j_changes_sign: inside().any(|c| c.det_j < 0.0) && inside().any(|c| c.det_j > 0.0),
        }
    }
}

/// Why a map request was rejected.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MapError {
    #[error("map axes must be two different pose coordinates (0..3), got {0} and {1}")]
    Axes(usize, usize),
    #[error("map axis {coord}: range [{min}, {max}] must be finite with min < max and at least 2 steps (got {steps})")]
    Range {
        coord: usize,
        min: f64,
        max: f64,
        steps: usize,
    },
    #[error("the fixed pose is not finite")]
    Base(#[from] KinematicsError),
}

impl Robot {
    /// Smallest normalised distance to a joint limit at `x` (negative outside);
    /// `check_limits` is the authoritative test, this is its smooth measure.
    pub fn limit_margin(&self, x: &Pose, ik: &crate::Ik) -> f64 {
        let lim = &self.limits;
        let mut m = f64::INFINITY;
        for i in 0..4 {
            let stroke = lim.q_max[i] - lim.q_min[i];
            m = m
                .min((ik.q[i] - lim.q_min[i]) / stroke)
                .min((lim.q_max[i] - ik.q[i]) / stroke);
        }
        for a in ik.spherical {
            m = m.min((lim.spherical_max - a) / lim.spherical_max);
        }
        m.min((lim.universal_max - (x[2] + ik.passive.q41).abs()) / lim.universal_max)
    }

    /// Evaluate the map, row by row: `j` (second axis) outer, `i` inner.
    pub fn omega_map(
        &self,
        base: &Pose,
        a: GridAxis,
        b: GridAxis,
    ) -> Result<Vec<MapCell>, MapError> {
        if a.coord > 3 || b.coord > 3 || a.coord == b.coord {
            return Err(MapError::Axes(a.coord, b.coord));
        }
        for ax in [a, b] {
            if !(ax.min.is_finite() && ax.max.is_finite() && ax.min < ax.max && ax.steps >= 2) {
                return Err(MapError::Range {
                    coord: ax.coord,
                    min: ax.min,
                    max: ax.max,
                    steps: ax.steps,
                });
            }
        }
        if !base.iter().all(|v| v.is_finite()) {
            return Err(MapError::Base(KinematicsError::NonFinite));
        }
        let mut out = Vec::with_capacity(a.steps * b.steps);
        for j in 0..b.steps {
            for i in 0..a.steps {
                let mut x = *base;
                x[a.coord] = a.value(i);
                x[b.coord] = b.value(j);
                let cell = match self.ik(&x) {
                    Ok(ik) => {
                        let rep = self.omega_from_ik(&x, &ik);
                        MapCell {
                            x,
                            i,
                            j,
                            min_omega: rep.min,
                            min_pair: rep.min_pair,
                            det_j: rep.det_j,
                            within_limits: self.check_limits(&x, &ik).is_ok(),
                            limit_margin: self.limit_margin(&x, &ik),
                            reachable: true,
                        }
                    }
                    Err(_) => MapCell {
                        x,
                        i,
                        j,
                        min_omega: f64::NAN,
                        min_pair: 0,
                        det_j: f64::NAN,
                        within_limits: false,
                        limit_margin: f64::NAN,
                        reachable: false,
                    },
                };
                out.push(cell);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// psi from -40 to 0 deg (41 samples) by z from 0.70 to `z_max` (3 samples).
    fn axes(z_max: f64) -> (GridAxis, GridAxis) {
        let a = GridAxis {
            coord: 3,
            min: -40f64.to_radians(),
            max: 0.0,
            steps: 41,
        };
        let b = GridAxis {
            coord: 1,
            min: 0.70,
            max: z_max,
            steps: 3,
        };
        (a, b)
    }

    #[test]
    fn map_covers_the_grid_and_finds_the_singularity() {
        let r = Robot::paper();
        let (a, b) = axes(0.80);
        let cells = r.omega_map(&Pose::NEUTRAL, a, b).unwrap();
        assert_eq!(cells.len(), 41 * 3);
        assert_eq!((cells[42].i, cells[42].j), (1, 1));
        assert!((cells[42].x[3] - a.value(1)).abs() < 1e-15 && cells[42].x[1] == 0.75);
        // det J changes sign between psi = -34 and -33 deg on every row.
        for j in 0..3 {
            let row = &cells[j * 41..(j + 1) * 41];
            assert!(row[6].det_j < 0.0 && row[7].det_j > 0.0, "row {j}");
        }
        assert!(r
            .omega_map(&Pose::zeros(), a, GridAxis { coord: 3, ..b })
            .is_err());
        assert!(r
            .omega_map(&Pose::zeros(), a, GridAxis { steps: 1, ..b })
            .is_err());
    }

    #[test]
    fn the_summary_counts_the_cells_within_the_limits() {
        let r = Robot::paper();
        // z up to 0.90 m: the top row is above actuator 4's stroke.
        let (a, b) = axes(0.90);
        let cells = r.omega_map(&Pose::NEUTRAL, a, b).unwrap();
        let s = MapSummary::new(&cells, 2.0);
        assert_eq!(s.cells, 123);
        let inside: Vec<&MapCell> = cells.iter().filter(|c| c.within_limits).collect();
        assert!(!inside.is_empty() && inside.len() < 123 && !cells[122].within_limits);
        assert_eq!(s.within_limits, inside.len());
        let below = inside.iter().filter(|c| c.min_omega < 2.0).count();
        assert!(below > 0 && below < inside.len());
        assert_eq!(s.below_omega_lim, below);
        let lowest = s.lowest.unwrap();
        assert!(lowest.within_limits && inside.iter().all(|c| c.min_omega >= lowest.min_omega));
        assert!(s.det_j_changes_sign);
        // Right of the singularity only: det J keeps its sign.
        let right = GridAxis {
            min: -20f64.to_radians(),
            ..a
        };
        let cells = r.omega_map(&Pose::NEUTRAL, right, b).unwrap();
        assert!(!MapSummary::new(&cells, 2.0).det_j_changes_sign);
        let none = MapSummary::new(&[], 2.0);
        assert_eq!((none.cells, none.lowest), (0, None));
    }

    #[test]
    fn the_default_ranges_are_in_radians() {
        assert_eq!(DEFAULT_MAP_RANGES[2].1, 30f64.to_radians());
        assert_eq!(DEFAULT_MAP_RANGES[3].0, -(45f64.to_radians()));
    }
}
