//! One module per `harness` subcommand.

pub mod cache;
pub mod experiment;
pub mod info;
pub mod kinematics;
pub mod progress;
pub mod report;
pub mod run;
pub mod sweep;
