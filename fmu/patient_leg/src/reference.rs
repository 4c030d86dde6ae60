//! The reference scenario of `reference/PatientLeg.csv`: the platform
//! turned slowly from the neutral pose toward internal rotation (psi from 0
//! to -20° over 20 s) while the default patient pushes; 20 s in 10 ms
//! steps, recorded every 100 ms.

use fmu_export::reference::{self, Recording, ReferenceError, Scenario};
use plant::robot::Pose;

use crate::table as t;
use crate::PatientLegFmu;

/// The committed file, relative to this crate's folder.
pub const FILE: &str = "reference/PatientLeg.csv";

pub fn run() -> Result<Recording, ReferenceError> {
    let rate = -20f64.to_radians() / 20.0;
    let inputs = move |time: f64| {
        let mut x = Pose::NEUTRAL.to_array();
        x[3] = rate * time;
        let mut v: Vec<(u32, f64)> = t::X_VRS.iter().copied().zip(x).collect();
        v.extend(t::XD_VRS.iter().copied().zip([0.0, 0.0, 0.0, rate]));
        v
    };
    let outputs: Vec<u32> = t::F_EXT_VRS.into_iter().chain([t::MZ_VOLUNTARY]).collect();
    reference::run::<PatientLegFmu>(&Scenario {
        parameters: &[],
        inputs: &inputs,
        outputs: &outputs,
        step: 0.01,
        steps: 2000,
        every: 10,
    })
}
