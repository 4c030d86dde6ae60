//! The `info` and `run` command lines, for any binary that embeds them
//! (`harness info`, `harness run`).

pub mod info;
pub mod interrupt;
pub mod output;
pub mod progress;
pub mod run;
#[cfg(unix)]
pub mod supervise;
