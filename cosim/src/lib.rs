//! Co-simulation of FMI 2.0 / 3.0 Co-Simulation FMUs: SSP 1.0 systems run
//! with fixed-step Jacobi, Gauss-Seidel or multi-rate master algorithms,
//! their results as CSV, and the `info` and `run` command lines.
//!
//! Nothing here knows a particular model: systems come from SSP files (or a
//! lone FMU) and every name is looked up in the components' model
//! descriptions. A component is a loaded FMU or a model linked into the
//! program ([`component`]); the master runs both the same way.

pub mod cli;
pub mod component;
pub mod error;
pub mod graph;
pub mod input;
pub mod master;
pub mod results;
pub mod ssp;
pub mod system;

pub use component::{AnyComponent, Component, ComponentError, ComponentModel, InProcessModel};
pub use error::{CosimError, Result};
pub use master::{simulate, Algorithm, Master, RunFailure, RunOptions, RunStats, RunSummary};
pub use results::mat4::MatSink;
pub use results::{Cell, CsvSink, Results, RowSink};
pub use system::SystemSpec;
