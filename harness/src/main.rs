//! `harness`: the project's command line.
//!
//! Each subcommand lives in its own module under `cli/`; this file only parses
//! and dispatches, and turns every error into a message and a non-zero exit.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

#[derive(Parser)]
#[command(
    name = "harness",
    version,
    about = "Model-based design toolkit for singularity-safe admittance control of the 3UPS+RPU knee rehabilitation robot"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Robot kinematics: ik, fk, omega, gravity, map.
    Kinematics(cli::kinematics::Args),
    /// Variables of an FMU or the components and connections of an SSP system.
    Info(cosim::cli::info::Args),
    /// Simulate an SSP system or a single FMU and write the results as CSV.
    Run(cosim::cli::run::Args),
    /// The paper's experiment (knee-rotation): conventional vs complemented controller, report and figures.
    Experiment(cli::experiment::Args),
    /// Report (report.json, report.md, Figures 9-13) from recorded runs.
    Report(cli::report::Args),
    /// Many in-process runs over parameter grids / seeded samples, in parallel, sharded, merged.
    Sweep(cli::sweep::Args),
    /// The cache of unpacked FMUs and SSP systems: `cache clean`.
    Cache(cli::cache::Args),
    /// Fit the drives (friction, breakaway, reflected mass, offset) to robot logs; identified.json/.ssv, report.md, figures.
    Identify(cli::identify::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Kinematics(args) => cli::kinematics::run(args),
        Command::Info(args) => cosim::cli::info::run(args),
        Command::Run(args) => cosim::cli::run::run(args, "harness"),
        Command::Experiment(args) => cli::experiment::run(args),
        Command::Report(args) => cli::report::run(args),
        Command::Sweep(args) => cli::sweep::run(args),
        Command::Cache(args) => cli::cache::run(args),
        Command::Identify(args) => cli::identify::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("harness: error: {err}");
            ExitCode::FAILURE
        }
    }
}
