//! `dasmat modes`: the modes of a saved linear model.

use crate::files::linear_model::LinearModelFile;
use dasmat_core::aircraft::beaver::NX;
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
    if lin.a.len() != NX {
        return Err(format!(
            "{}: A is {}×{}; this dasmat analyses {NX}-state models",
            a.file.display(),
            lin.a.len(),
            lin.a.len()
        ));
    }
    let m: [[f64; NX]; NX] = core::array::from_fn(|i| core::array::from_fn(|j| lin.a[i][j]));
    let modes = analyse(&m).map_err(|e| format!("{}: eigenvalues failed: {e:?}", a.file.display()))?;
    println!("Modes of {} ({})", a.file.display(), lin.aircraft);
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
