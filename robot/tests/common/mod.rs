//! Shared helpers for the property tests: the seeded PRNG and pose sampling.
#![allow(dead_code)]

use robot::{Pose, Robot};

/// The project's seeded SplitMix64.
pub use prng::SplitMix64 as Rng;

/// A random pose inside the joint limits, on the regular side of the Type II
/// singularity and with min Omega above `min_omega` degrees.
pub fn workspace_pose(robot: &Robot, rng: &mut Rng, min_omega: f64) -> Pose {
    loop {
        let x = Pose::new(
            rng.uniform(-0.08, 0.08),
            rng.uniform(0.66, 0.84),
            rng.uniform(-20f64, 20.0).to_radians(),
            rng.uniform(-30f64, 30.0).to_radians(),
        );
        let Ok(ik) = robot.ik(&x) else { continue };
        if robot.check_limits(&x, &ik).is_err() {
            continue;
        }
        let rep = robot.omega_from_ik(&x, &ik);
        if rep.det_j > 0.0 && rep.min > min_omega {
            return x;
        }
    }
}

/// A random velocity of typical size (m/s, rad/s).
pub fn velocity(rng: &mut Rng) -> Pose {
    Pose::new(
        rng.uniform(-0.3, 0.3),
        rng.uniform(-0.3, 0.3),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-1.5, 1.5),
    )
}
