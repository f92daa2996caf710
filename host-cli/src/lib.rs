//! `dasmat`, the host side of dasmat-rs as a library: the aircraft the host knows and loads from
//! definition files, the simulation shell and its loop closers, the flight-computer links and
//! their protocols (the project's own, MAVLink HIL, ArduPilot's JSON SITL, FlightGear's output),
//! the Rhai scripting API, identification, the NASA check cases, files, plots and the replay
//! view. The `dasmat` binary (`main.rs`) only parses its arguments and calls [`commands`].
//!
//! Layers, lowest first (a module uses only those below it): [`output`], [`memory`], [`names`],
//! [`fileio`], [`site`], [`nav_flags`], [`envelope`]; [`definition`] (aircraft files: the
//! native format, DAVE-ML, compilation, machine code); [`model`] and [`aircraft`] (the host's
//! aircraft and the catalogue); [`files`] (operating points, linear models, FDC and MAT
//! layouts); [`sim`] (the simulation shell); [`hil`], [`mavlink`], [`ardupilot`], [`flightgear`]
//! (links and protocols); [`fit`], [`nesc`], [`plot`], [`plot_xy`], [`view`]; [`script`] (the
//! Rhai API); [`commands`] (one file per subcommand).

// Printing that survives a closed stdout or stderr (`dasmat trim | head -1`): these shadow std's
// macros in every module of the library (textual scope), see `output`.
macro_rules! println {
    () => { $crate::output::stdout_fmt(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::output::stdout_fmt(format_args!("{}\n", format_args!($($arg)*))) };
}
macro_rules! print {
    ($($arg:tt)*) => { $crate::output::stdout_fmt(format_args!($($arg)*)) };
}
macro_rules! eprintln {
    () => { $crate::output::stderr_fmt(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::output::stderr_fmt(format_args!("{}\n", format_args!($($arg)*))) };
}

pub mod output;

pub mod aircraft;
pub mod ardupilot;
pub mod commands;
pub mod definition;
pub mod envelope;
pub mod fileio;
pub mod files;
pub mod fit;
pub mod flightgear;
#[cfg(test)]
mod fuzz;
pub mod hil;
pub mod mavlink;
pub mod memory;
pub mod model;
pub mod names;
pub mod nav_flags;
pub mod nesc;
pub mod plot;
pub mod plot_xy;
pub mod script;
pub mod sim;
pub mod site;
pub mod view;

/// The heap, counted, in the library's own unit tests as in the binary (the scripts' memory
/// budget needs it).
#[cfg(test)]
#[global_allocator]
static ALLOCATOR: memory::Counting = memory::Counting;
