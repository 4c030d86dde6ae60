//! One module per `harness` subcommand.

pub mod cache;
pub mod experiment;
pub mod identify;
pub mod kinematics;
pub mod report;
pub mod sweep;
