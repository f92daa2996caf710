//! `dasmat`: the host tool of dasmat-rs. This file only parses the command line; the work is
//! the library's (`dasmat::commands`, one file per subcommand).

use clap::{Parser, Subcommand};
use dasmat::commands;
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
    /// Run a Rhai script with the dasmat API (simulations, analyses, plots, batches).
    Run(commands::run::Args),
    /// Fly the standard flight-computer-in-the-loop scenario (scripts/hil_udp_sil.rhai, built in)
    /// against a flight computer over UDP, TCP or a serial line, in lockstep or real time; or,
    /// with --protocol ardupilot-json, ArduPilot over its JSON SITL interface
    /// (scripts/hil_ardupilot.rhai).
    #[command(allow_negative_numbers = true)]
    Hil(commands::hil::Args),
    /// Run the flight computer's logic (autopilot and link session) as a host process on UDP,
    /// TCP or a pseudo-terminal: software in the loop, and the stand-in flight computer for
    /// tests and benchmarks (with fault injection).
    FcSil(commands::fc_sil::Args),
    /// Re-run a recorded flight-computer-in-the-loop session against its recorded commands.
    Replay(commands::replay::Args),
    /// Merge the tables of a sharded batch run (NAME.shard-K-of-N.csv) into one.
    Merge(commands::merge::Args),
    /// Measure the speed of the core: derivative evaluations and RK4 steps per second, f64 and
    /// f32, on one core.
    Bench(commands::bench::Args),
    /// Trim the aircraft for steady flight (wings level, climbing, turning, pulling up, rolling);
    /// one condition with a report and an operating-point file, or a sweep to CSV.
    #[command(allow_negative_numbers = true)]
    Trim(commands::trim::Args),
    /// Linearize about a trim or a saved operating point: A, B, C, D, the decoupled models and
    /// the modes; saved as JSON and CSV matrices.
    #[command(allow_negative_numbers = true)]
    Linearize(commands::linearize::Args),
    /// Print the modes of a saved linear model (from `dasmat linearize --out`).
    Modes(commands::modes::Args),
    /// List the observation outputs of the signal catalogue (name, unit, group, description).
    Signals(commands::signals::Args),
    /// Aircraft definition files: check one (every problem, its DAVE-ML static shots, a
    /// summary), list the built-in ones, compile one for a flight computer.
    Aircraft(commands::aircraft::Args),
    /// Write one self-contained HTML page that replays a run, a `.hil` recording or a batch:
    /// a 3-D view, flight instruments, synchronised plots, play, pause, speed, a time slider.
    View(commands::view::Args),
    /// Identifies an aircraft's aerodynamic model from flight data (equation error, output error).
    Fit(commands::fit::Args),
    /// NASA's NESC six-degree-of-freedom check cases (1-13.4, 15, 16) on the rotating Earth: per
    /// case and output, the largest distance outside the participants' spread; CSV and plots.
    Nesc(commands::nesc::Args),
}

/// The heap, counted (for the scripts' memory budget).
#[global_allocator]
static ALLOCATOR: dasmat::memory::Counting = dasmat::memory::Counting;

fn main() -> ExitCode {
    // SIGPIPE stays ignored (Rust's default): a reader that goes away (`| head -1`) closes
    // stdout, the library's printing stops, and the command finishes its files and
    // exits normally instead of dying half-way.
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => commands::run::run(&a),
        Command::Merge(a) => commands::merge::run(&a),
        Command::FcSil(a) => commands::fc_sil::run(&a),
        Command::Hil(a) => commands::hil::run(&a),
        Command::Replay(a) => commands::replay::run(&a),
        Command::View(a) => commands::view::run(&a),
        Command::Bench(a) => commands::bench::run(&a),
        Command::Signals(a) => commands::signals::run(&a),
        Command::Trim(a) => commands::trim::run(&a),
        Command::Linearize(a) => commands::linearize::run(&a),
        Command::Modes(a) => commands::modes::run(&a),
        Command::Aircraft(a) => commands::aircraft::run(&a),
        Command::Fit(a) => commands::fit::run(&a),
        Command::Nesc(a) => commands::nesc::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            dasmat::output::stderr_fmt(format_args!("error: {e}\n"));
            ExitCode::FAILURE
        }
    }
}
