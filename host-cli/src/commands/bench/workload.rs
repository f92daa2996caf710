//! The workloads the bench's figures share: the Beaver at FDC's cruise trim.

use dasmat_core::aircraft::beaver::{cruise_request, Beaver, NU, NX};

/// The Beaver trimmed at FDC's cruise ([`cruise_request`]).
pub fn cruise_trim(ac: &Beaver<f64>) -> Result<dasmat_core::trim::TrimResult<f64, NX, NU>, String> {
    ac.trim(&cruise_request()).map_err(|e| e.to_string())
}
