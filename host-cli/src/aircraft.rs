//! The aircraft the host knows by name, and name suggestions for every kind of name.

use crate::model::AnyAircraft;
use dasmat_core::aircraft::beaver::{beaver, beaver_lagged};

/// Names of the known aircraft.
pub const NAMES: [&str; 2] = ["beaver", "beaver-lagged"];

/// Default time constant of the Beaver's manifold-pressure lag (s).
pub const BEAVER_LAG_S: f64 = 0.5;

/// The aircraft called `name`, or an error naming the known ones and the nearest.
///
/// - `beaver`: the FDC DHC-2 Beaver (static engine);
/// - `beaver-lagged`: the same with a first-order manifold-pressure lag (τ = 0.5 s), an engine
///   state.
pub fn lookup(name: &str) -> Result<AnyAircraft, String> {
    match name.to_ascii_lowercase().as_str() {
        "beaver" | "dhc-2" | "dhc2" => Ok(AnyAircraft::Beaver(Box::new(beaver()))),
        "beaver-lagged" => Ok(AnyAircraft::BeaverLagged(Box::new(beaver_lagged(BEAVER_LAG_S)))),
        _ => Err(format!(
            "unknown aircraft `{name}`{}; the known aircraft are: {}",
            suggest(name, &NAMES),
            NAMES.join(", ")
        )),
    }
}

/// The Beaver with a dynamic engine of time constant `tau` (s).
pub fn beaver_with_engine_lag(tau: f64) -> Result<AnyAircraft, String> {
    if !(tau.is_finite() && tau > 0.0) {
        return Err(format!("the engine time constant must be positive, got {tau}"));
    }
    Ok(AnyAircraft::BeaverLagged(Box::new(beaver_lagged(tau))))
}

/// Levenshtein distance between two strings (by characters).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// " (did you mean `x`?)" for the nearest candidate within a small distance, else "".
pub fn suggest(name: &str, candidates: &[&str]) -> String {
    let lower = name.to_ascii_lowercase();
    candidates
        .iter()
        .map(|c| (edit_distance(&lower, &c.to_ascii_lowercase()), c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}
