//! `dasmat`: the host tool of dasmat-rs.
//!
//! Subcommands live in `commands/`, one file each.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// dasmat — flight-dynamics simulation and analysis, in the line of DASMAT and FDC.
///
/// The same aircraft models and integrators run here, in scripts, and on a flight computer
/// (the `dasmat-core` crate, no_std). Units are SI with angles in radians unless a flag's name
/// says otherwise.
#[derive(Parser)]
#[command(name = "dasmat", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Measure the speed of the core: derivative evaluations and RK4 steps per second, f64 and
    /// f32, on one core.
    Bench(commands::bench::Args),
    /// List the observation outputs of the signal catalogue (name, unit, group, description).
    Signals(commands::signals::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bench(a) => commands::bench::run(&a),
        Command::Signals(a) => commands::signals::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
