//! Everything the model says about one pose at once: the inverse kinematics,
//! whether every joint limit holds, the Omega indices and the gravity forces
//! (what `harness kinematics ik|fk|omega|gravity` prints).

use crate::kinematics::{Ik, KinematicsError, LimitViolation};
use crate::omega::OmegaReport;
use crate::{Joints, Pose, Robot};

/// One pose's kinematic report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseReport {
    pub x: Pose,
    pub ik: Ik,
    /// The first violated joint limit ([`Robot::check_limits`]).
    pub limits: Result<(), LimitViolation>,
    pub omega: OmegaReport,
    /// `tau_g = J⁻ᵀ dV/dX` (N); `Singular` where J cannot be inverted.
    pub tau_g: Result<Joints, KinematicsError>,
}

impl Robot {
    /// The report of pose `x`; an error only where the inverse kinematics has
    /// no solution (a pose outside the joint limits still has a report).
    pub fn pose_report(&self, x: &Pose) -> Result<PoseReport, KinematicsError> {
        let ik = self.ik(x)?;
        Ok(PoseReport {
            x: *x,
            ik,
            limits: self.check_limits(x, &ik),
            omega: self.omega_from_ik(x, &ik),
            tau_g: self.gravity_forces(x),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_of_the_neutral_pose_holds_the_spec_values() {
        let r = Robot::paper();
        let rep = r.pose_report(&Pose::NEUTRAL).unwrap();
        let q = [0.756637, 0.801115, 0.795299, 0.75];
        for k in 0..4 {
            assert!(
                (rep.ik.q[k] - q[k]).abs() < 5e-7,
                "q[{k}] = {}",
                rep.ik.q[k]
            );
        }
        assert_eq!(rep.limits, Ok(()));
        assert_eq!(rep.omega.min_pair, 5);
        assert!((rep.omega.min - 3.564).abs() < 5e-4);
        assert!((rep.tau_g.unwrap()[3] - 231.922).abs() < 5e-4);
        assert_eq!(rep.omega, r.omega(&Pose::NEUTRAL).unwrap());
    }

    #[test]
    fn a_pose_outside_the_limits_is_reported_not_refused() {
        let r = Robot::paper();
        let rep = r.pose_report(&Pose::new(0.0, 0.95, 0.0, 0.0)).unwrap();
        assert!(matches!(
            rep.limits,
            Err(LimitViolation::ActuatorMax { actuator: 1, .. })
        ));
        assert!(rep.tau_g.is_ok());
        assert_eq!(
            r.pose_report(&Pose::new(f64::NAN, 0.75, 0.0, 0.0)),
            Err(KinematicsError::NonFinite)
        );
    }

    #[test]
    fn actuator_lengths_are_checked_against_their_strokes() {
        let lim = Robot::paper().limits;
        let inside = Joints::new(0.75, 0.75, 0.75, 0.75);
        assert_eq!(lim.check_actuators(&inside), Ok(()));
        let long = Joints::new(0.75, 2.0, 0.75, 0.75);
        assert!(matches!(
            lim.check_actuators(&long),
            Err(LimitViolation::ActuatorMax { actuator: 2, q, .. }) if q == 2.0
        ));
        let short = Joints::new(0.75, 0.75, 0.75, 0.5);
        assert!(matches!(
            lim.check_actuators(&short),
            Err(LimitViolation::ActuatorMin { actuator: 4, .. })
        ));
        let nan = Joints::new(f64::NAN, 0.75, 0.75, 0.75);
        assert!(lim.check_actuators(&nan).is_err());
    }
}
