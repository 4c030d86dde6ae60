//! The reference scenario of `reference/AdmittanceController.csv`: the
//! measured pose and lengths held at the neutral pose while the measured
//! moment Mz_c ramps to 6 N·m over 2 s and holds (the admittance moves X_a
//! toward internal rotation, the avoidance acts as min Omega of X_a
//! falls); 4 s at the controller's 100 Hz, every cycle recorded.

use controller::robot::{Pose, Robot};
use fmu_export::reference::{self, Recording, ReferenceError, Scenario};

use crate::table as t;
use crate::AdmittanceControllerFmu;

/// The committed file, relative to this crate's folder.
pub const FILE: &str = "reference/AdmittanceController.csv";

pub fn run() -> Result<Recording, ReferenceError> {
    let x = Pose::NEUTRAL.to_array();
    let q = Robot::paper()
        .ik(&Pose::NEUTRAL)
        .expect("the neutral pose has inverse kinematics")
        .q
        .to_array();
    let inputs = move |time: f64| {
        let mut v: Vec<(u32, f64)> = t::X_R_VRS.iter().copied().zip(x).collect();
        v.extend(t::X_C_VRS.iter().copied().zip(x));
        v.extend(t::Q_C_VRS.iter().copied().zip(q));
        v.push((t::MZ_C, 6.0 * (time / 2.0).min(1.0)));
        v
    };
    let outputs: Vec<u32> = [t::X_A_VRS, t::Q_A_VRS, t::Q_D_VRS, t::TAU_VRS, t::U_VRS]
        .concat()
        .into_iter()
        .chain([t::MIN_OMEGA_A, t::MIN_OMEGA_C])
        .collect();
    reference::run::<AdmittanceControllerFmu>(&Scenario {
        parameters: &[],
        inputs: &inputs,
        outputs: &outputs,
        step: 0.01,
        steps: 400,
        every: 1,
    })
}
