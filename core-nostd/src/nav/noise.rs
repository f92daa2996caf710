//! Receiver noise: seeded white Gaussian noise on the deviations a receiver hands the flight
//! computer (in DDM, converted to the dots of [`crate::link::NavSample`]), added where the
//! signal is valid. The catalogue's outputs stay noise-free (they are a function of the state);
//! the noise is what the receiver adds on top, sample by sample.

use super::ils::{DOTS_FULL_SCALE, GS_DDM_FULL_SCALE, LOC_DDM_FULL_SCALE};
use crate::link::{nav_flags, NavSample};
use crate::random::Rng;

/// Seeded receiver noise.
#[derive(Clone, Debug)]
pub struct ReceiverNoise {
    rng: Rng,
    /// Standard deviation of the localizer DDM noise.
    pub loc_ddm: f64,
    /// Standard deviation of the glideslope DDM noise.
    pub gs_ddm: f64,
}

impl ReceiverNoise {
    /// Noise of these standard deviations (DDM; negative or not finite taken as 0, at most 0.05)
    /// drawn from `seed`.
    pub fn new(seed: u64, loc_ddm: f64, gs_ddm: f64) -> Self {
        let ok = |a: f64| if a.is_finite() && a > 0.0 { a.min(0.05) } else { 0.0 };
        Self {
            rng: Rng::new(seed),
            loc_ddm: ok(loc_ddm),
            gs_ddm: ok(gs_ddm),
        }
    }

    /// Adds one sample's noise to the valid deviations of `n`.
    pub fn apply(&mut self, n: &mut NavSample) {
        let (a, b) = (self.rng.normal(), self.rng.normal());
        if n.flags & nav_flags::LOC != 0 {
            n.loc_dots += (a * self.loc_ddm * DOTS_FULL_SCALE / LOC_DDM_FULL_SCALE) as f32;
        }
        if n.flags & nav_flags::GS != 0 {
            n.gs_dots += (b * self.gs_ddm * DOTS_FULL_SCALE / GS_DDM_FULL_SCALE) as f32;
        }
    }
}
