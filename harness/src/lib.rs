//! The knee-rehabilitation study over the generic co-simulation core
//! ([`cosim`]): the paper's experiment, its report and figures, parameter
//! sweeps, and what the robot-kinematics command writes (reports, heat maps).

pub mod experiment;
pub mod heatmap;
pub mod kinematics;
pub mod plot;
pub mod report;
pub mod sweep;
