use super::{sutherland_viscosity, Atmosphere, AtmosphereError, AtmosphereState, G0, GAMMA_AIR, P0, T0};
use crate::Scalar;

/// The U.S. Standard Atmosphere 1976 (identical to ICAO ISA below 32 km).
///
/// Temperature is linear in geopotential altitude h = r0 H / (r0 + H) within each layer,
/// T = Tb + λb (h − hb). Pressure follows the hydrostatic equation with standard g0:
/// p = pb (Tb / T)^(g0 / (R λb)) for λb ≠ 0, p = pb exp(−g0 (h − hb) / (R Tb)) for λb = 0.
/// ρ = p / (R T), a = √(γ R T), μ by Sutherland's law.
///
/// Gravity for the equations of motion is the inverse-square law g = g0 (r0 / (r0 + H))² with the
/// standard's r0 = 6356766 m. R = R*/M0 = 8.31432 / 0.0289644 = 287.0531 J/(kg K).
///
/// Range: −5 km to 86 km geometric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isa1976 {
    /// Base temperature (K) and pressure (Pa) of each layer, derived once from the sea-level
    /// values by the layer equations.
    bases: [(f64, f64); 7],
}

impl Default for Isa1976 {
    fn default() -> Self {
        Self::new()
    }
}

/// Effective earth radius of the 1976 standard for geopotential altitude (m).
pub const ISA_EARTH_RADIUS: f64 = 6_356_766.0;
/// Gas constant of the 1976 standard, R*/M0 (J/(kg K)).
pub const ISA_R: f64 = 8.31432 / 0.0289644;

/// Layer bases: geopotential altitude hb (m) and lapse rate λb (K/m).
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
/// Top of the model, geopotential (m).
const TOP: f64 = 84_852.0;

/// Base temperature (K) and pressure (Pa) of each layer, from the sea-level values.
fn layer_bases() -> [(f64, f64); 7] {
    let mut out = [(T0, P0); 7];
    for i in 1..LAYERS.len() {
        let (hb, lb) = LAYERS[i - 1];
        let (tb, pb) = out[i - 1];
        let dh = LAYERS[i].0 - hb;
        let t = tb + lb * dh;
        let p = if lb == 0.0 {
            pb * libm::exp(-G0 * dh / (ISA_R * tb))
        } else {
            pb * libm::pow(tb / t, G0 / (ISA_R * lb))
        };
        out[i] = (t, p);
    }
    out
}

impl Isa1976 {
    /// The standard atmosphere, with its layer bases computed.
    pub fn new() -> Self {
        Self { bases: layer_bases() }
    }
    /// Geopotential altitude h = r0 H / (r0 + H) (m) of a geometric altitude H (m).
    #[inline]
    pub fn geopotential<S: Scalar>(h_geometric: S) -> S {
        let r0 = S::c(ISA_EARTH_RADIUS);
        r0 * h_geometric / (r0 + h_geometric)
    }
}

impl<S: Scalar> Atmosphere<S> for Isa1976 {
    fn at(&self, h: S) -> Result<AtmosphereState<S>, AtmosphereError> {
        if !h.is_finite() {
            return Err(AtmosphereError::NotFinite);
        }
        let (lo, hi) = <Self as Atmosphere<S>>::altitude_range(self);
        if h < lo || h > hi {
            return Err(AtmosphereError::OutOfRange);
        }
        let hg = Self::geopotential(h);
        let mut i = 0;
        while i + 1 < LAYERS.len() && hg >= S::c(LAYERS[i + 1].0) {
            i += 1;
        }
        let (hb, lb) = LAYERS[i];
        let (tb, pb) = self.bases[i];
        let dh = hg - S::c(hb);
        let (tb, pb, lb) = (S::c(tb), S::c(pb), S::c(lb));
        let t = tb + lb * dh;
        let p = if lb == S::ZERO {
            pb * (-S::c(G0) * dh / (S::c(ISA_R) * tb)).exp()
        } else {
            pb * (tb / t).pow_positive(S::c(G0) / (S::c(ISA_R) * lb))
        };
        let r0 = S::c(ISA_EARTH_RADIUS);
        Ok(AtmosphereState {
            temperature: t,
            pressure: p,
            density: p / (S::c(ISA_R) * t),
            viscosity: sutherland_viscosity(t),
            speed_of_sound: (S::c(GAMMA_AIR * ISA_R) * t).sqrt(),
            gravity: S::c(G0) * (r0 / (r0 + h)).sq(),
        })
    }
    fn altitude_range(&self) -> (S, S) {
        let r0 = ISA_EARTH_RADIUS;
        (S::c(-5000.0), S::c(r0 * TOP / (r0 - TOP)))
    }
}
