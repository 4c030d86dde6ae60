//! The reference scenario of `reference/KneeRobot.csv`: the drives push
//! with the gravity forces of the neutral pose (open loop, no controller)
//! and the limb's internal-rotation moment ramps to -12 N·m over 1 s: the
//! robot starts at rest at the neutral pose, held by static friction until
//! the moment breaks it loose; 1 s in 1 ms steps, recorded every 10 ms
//! (sensor noise on, seeded).

use fmu_export::reference::{self, Recording, ReferenceError, Scenario};
use plant::robot::{Pose, Robot};

use crate::table as t;
use crate::KneeRobotFmu;

/// The committed file, relative to this crate's folder.
pub const FILE: &str = "reference/KneeRobot.csv";

pub fn run() -> Result<Recording, ReferenceError> {
    let tau_g = Robot::paper()
        .gravity_forces(&Pose::NEUTRAL)
        .expect("the neutral pose is regular")
        .to_array();
    let inputs = move |time: f64| {
        let mut v: Vec<(u32, f64)> = t::TAU_VRS.iter().copied().zip(tau_g).collect();
        v.push((t::MZ_EXT, -12.0 * time.min(1.0)));
        v
    };
    let outputs: Vec<u32> = [t::X_VRS, t::Q_VRS, t::Q_C_VRS, t::X_C_VRS, t::F_C_VRS]
        .concat()
        .into_iter()
        .chain([t::MIN_OMEGA, t::DET_J, t::E_DISSIPATED, t::W_IN])
        .collect();
    reference::run::<KneeRobotFmu>(&Scenario {
        parameters: &[],
        inputs: &inputs,
        outputs: &outputs,
        step: 0.001,
        steps: 1000,
        every: 10,
    })
}
