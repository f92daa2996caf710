//! `dasmat modes`: the modes of a saved linear model, of a subset of its states, and of its
//! decoupled models.

use crate::files::linear_model::{LinearModelFile, ModeRecord};
use crate::files::mode_subset::{modes_of_subset, parse_states, LATERAL, LONGITUDINAL};
use std::path::PathBuf;

/// Flags of `dasmat modes`.
#[derive(clap::Args)]
pub struct Args {
    /// A linear-model file: JSON from `dasmat linearize --out`, a `.mat` from `--mat`, or
    /// FDC 1.3's `.lin`.
    file: PathBuf,
    /// The modes of these states only (comma-separated names, or `fdc8` for FDC's 8 states
    /// without psi, xe, ye, H, as FDC's Aac_s). By default the modes come from every state,
    /// the positions (and psi in still air) taken out as pure integrators and H kept.
    #[arg(long, value_name = "NAMES")]
    states: Option<String>,
    /// Also print the modes of the decoupled longitudinal (V, alpha, theta, q, H, xe) and
    /// lateral (beta, phi, p, r, psi, ye) models.
    #[arg(long)]
    decoupled: bool,
}

/// Loads the file, recomputes the eigen-decomposition of its A and prints the modes.
pub fn run(a: &Args) -> Result<(), String> {
    let lin = LinearModelFile::load(&a.file)?;
    let shown = a.file.display();
    println!(
        "Modes of {shown} ({}), all {} states",
        lin.aircraft,
        lin.states.names.len()
    );
    print_modes(&lin.modes);
    let subset =
        |names: Vec<String>| modes_of_subset(&lin.a, &lin.states.names, &names).map_err(|e| format!("{shown}: {e}"));
    if let Some(spec) = &a.states {
        let names = parse_states(spec);
        println!("Modes of the states {}", names.join(", "));
        print_modes(&subset(names)?);
    }
    if a.decoupled {
        for (what, names) in [("longitudinal", &LONGITUDINAL[..]), ("lateral", &LATERAL[..])] {
            println!("Modes of the decoupled {what} model ({})", names.join(", "));
            print_modes(&subset(names.iter().map(|s| s.to_string()).collect())?);
        }
    }
    Ok(())
}

/// One line per mode ([`ModeRecord::line`]).
pub fn print_modes(modes: &[ModeRecord]) {
    for m in modes {
        println!("  {}", m.line());
    }
}
