//! `dasmat modes`: the modes of a saved linear model.

use crate::files::linear_model::LinearModelFile;
use dasmat_core::modes::analyse;
use std::path::PathBuf;

/// Flags of `dasmat modes`.
#[derive(clap::Args)]
pub struct Args {
    /// A linear-model file written by `dasmat linearize --out`.
    file: PathBuf,
}

/// Loads the file, recomputes the eigen-decomposition of its A and prints the modes.
pub fn run(a: &Args) -> Result<(), String> {
    let lin = LinearModelFile::load(&a.file)?;
    println!("Modes of {} ({})", a.file.display(), lin.aircraft);
    match lin.a.len() {
        12 => print_modes::<12>(&lin, a),
        13 => print_modes::<13>(&lin, a),
        n => Err(format!(
            "{}: A is {n}×{n}; modes are analysed for 12- and 13-state models",
            a.file.display()
        )),
    }
}

fn print_modes<const N: usize>(lin: &LinearModelFile, a: &Args) -> Result<(), String> {
    let m: [[f64; N]; N] = core::array::from_fn(|i| core::array::from_fn(|j| lin.a[i][j]));
    let modes = analyse(&m).map_err(|e| format!("{}: eigenvalues failed: {e:?}", a.file.display()))?;
    for m in modes.iter() {
        let p = m.period.map(|p| format!(", period {p:.3} s")).unwrap_or_default();
        let t = m
            .time_constant
            .map(|t| format!(", time constant {t:.3} s"))
            .unwrap_or_default();
        println!(
            "  {:<28} lambda = {:.5} {:+.5}i, wn {:.4} rad/s, zeta {:.4}{p}{t}",
            m.kind.name(),
            m.eigenvalue.re,
            m.eigenvalue.im,
            m.natural_frequency,
            m.damping
        );
    }
    Ok(())
}
