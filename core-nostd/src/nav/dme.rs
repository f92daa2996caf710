//! DME: the slant range from the aircraft to the station's antenna, valid inside the station's
//! range and the radio horizon (ICAO Annex 10 Vol. I, 3.5; the range is the geometric slant
//! range, no transponder delay error modelled).

use super::stations::{radio_horizon, Dme};
use crate::math::Vec3;
use crate::Scalar;

/// Default designated range of a DME or VOR (m): 200 NM.
pub const DEFAULT_RANGE_M: f64 = 200.0 * 1852.0;

/// What the DME interrogator reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DmeReading<S> {
    /// Slant range (m): geometric, also with the flag down.
    pub range: S,
    /// Range valid.
    pub valid: bool,
}

impl<S: Scalar> DmeReading<S> {
    /// No DME tuned.
    pub fn invalid() -> Self {
        Self {
            range: S::ZERO,
            valid: false,
        }
    }
}

/// The DME `d` at position `pos` (north, east, altitude, m): range |pos − station|.
pub fn dme<S: Scalar>(d: &Dme<S>, pos: Vec3<S>) -> DmeReading<S> {
    if !pos.is_finite() {
        return DmeReading::invalid();
    }
    let v = pos - d.position;
    let rh = (v.x.sq() + v.y.sq()).sqrt();
    DmeReading {
        range: v.norm(),
        valid: rh <= d.range && rh <= radio_horizon(v.z, S::ZERO),
    }
}
