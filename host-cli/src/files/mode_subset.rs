//! Modes of a chosen subset of a linear model's states: A restricted to those states (rows
//! and columns of the others left out), e.g. FDC's 8 states without ψ, xe, ye and H
//! ([`FDC_8`]), or the decoupled longitudinal and lateral models.
//!
//! The default modes (`dasmat linearize`, `dasmat modes`, `lin.modes()`) come from all the
//! model's states, with the positions xe, ye (and ψ in still air) taken out as pure integrators
//! and the height H kept: H couples into the phugoid through the density gradient, so the
//! phugoid's frequency differs from one computed without H (FDC's `Aac_s`) by about half a
//! percent for the Beaver at 45 m/s.

use super::linear_model::{modes_of, ModeRecord};

/// FDC's reduced state set (`Aac_s`): the 12 states without ψ, xe, ye and H.
pub const FDC_8: [&str; 8] = ["V", "alpha", "beta", "p", "q", "r", "theta", "phi"];
/// The decoupled longitudinal model's states.
pub const LONGITUDINAL: [&str; 6] = ["V", "alpha", "theta", "q", "H", "xe"];
/// The decoupled lateral model's states.
pub const LATERAL: [&str; 6] = ["beta", "phi", "p", "r", "psi", "ye"];

/// Parses a state list: names separated by commas, or `fdc8`, `long`, `lat`.
pub fn parse_states(spec: &str) -> Vec<String> {
    match spec.trim() {
        "fdc8" | "fdc" => FDC_8.iter().map(|s| s.to_string()).collect(),
        "long" | "longitudinal" => LONGITUDINAL.iter().map(|s| s.to_string()).collect(),
        "lat" | "lateral" => LATERAL.iter().map(|s| s.to_string()).collect(),
        s => s
            .split(',')
            .map(|n| n.trim().to_string())
            .filter(|n| !n.is_empty())
            .collect(),
    }
}

/// The modes of A restricted to `subset` (names of `states`): the other states' rows and
/// columns are zeroed, which leaves them as pure integrators that the analysis takes out; their
/// neutral modes are not reported. Eigenvector magnitudes stay in the model's state order
/// (0 for the states left out).
pub fn modes_of_subset(a: &[Vec<f64>], states: &[String], subset: &[String]) -> Result<Vec<ModeRecord>, String> {
    if subset.is_empty() {
        return Err("give at least one state for the modes".into());
    }
    let mut keep = vec![false; states.len()];
    for s in subset {
        let i = states.iter().position(|n| n == s).ok_or_else(|| {
            let all: Vec<&str> = states.iter().map(String::as_str).collect();
            format!(
                "no state `{s}`{}; the model's states are {}",
                crate::names::suggest(s, &all),
                all.join(", ")
            )
        })?;
        keep[i] = true;
    }
    let masked: Vec<Vec<f64>> = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            row.iter()
                .enumerate()
                .map(|(j, v)| if keep[i] && keep[j] { *v } else { 0.0 })
                .collect()
        })
        .collect();
    let modes = modes_of(&masked)?;
    Ok(modes
        .into_iter()
        .filter(|m| {
            // A left-out state's own zero: its eigenvector is that state alone.
            let lead = m
                .eigenvector_magnitude
                .iter()
                .enumerate()
                .max_by(|x, y| x.1.total_cmp(y.1))
                .map(|(i, _)| i);
            let zero = m.eigenvalue[0].abs().max(m.eigenvalue[1].abs()) <= 1e-9;
            let on_kept = m.eigenvector_magnitude.iter().zip(&keep).any(|(v, k)| *k && *v > 1e-6);
            !(zero && m.kind.starts_with("neutral") && (lead.is_some_and(|i| !keep[i]) || !on_kept))
        })
        .collect())
}
