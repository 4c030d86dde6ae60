//! The knee-rehabilitation study over the generic co-simulation core
//! ([`cosim`]): the paper's experiment, its report and figures, parameter
//! sweeps, and the robot-kinematics command line.

pub mod experiment;
pub mod plot;
pub mod report;
pub mod sweep;
