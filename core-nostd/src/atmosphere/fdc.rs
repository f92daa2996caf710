use super::{sutherland_viscosity, Atmosphere, AtmosphereError, AtmosphereState, G0, GAMMA_AIR, P0, R_AIR, T0};
use crate::Scalar;

/// FDC 1.3's troposphere (`reference/beaver/README.md`):
///
/// - T = 288.15 − 0.0065 H (K)
/// - g = 9.80665 (6371020 / (6371020 + H))² (m/s²), altitude-dependent
/// - ps = 101325 (T / 288.15)^(g / 1.86584) (Pa) — the *local* g in the exponent
///   (1.86584 = λ R with λ = 0.0065 K/m, R = 287.053 J/(kg K))
/// - ρ = ps / (287.053 T), μ by Sutherland's law, a = √(1.4 · 287.053 T).
///
/// Valid in the troposphere: −1000 m to 11000 m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FdcAtmosphere;

/// Earth radius used by FDC's gravity model (m).
pub const FDC_EARTH_RADIUS: f64 = 6_371_020.0;
/// FDC's gravity at altitude `h` (m): g = g₀ (R / (R + h))² (m/s²), g₀ = 9.80665 m/s²,
/// R = [`FDC_EARTH_RADIUS`].
#[inline(always)]
pub fn fdc_gravity<S: Scalar>(h: S) -> S {
    let r = S::c(FDC_EARTH_RADIUS);
    S::c(G0) * (r / (r + h)).sq()
}

/// Tropospheric lapse rate λ = 0.0065 K/m.
const LAPSE: f64 = 0.0065;

impl<S: Scalar> Atmosphere<S> for FdcAtmosphere {
    #[inline(always)]
    fn at(&self, h: S) -> Result<AtmosphereState<S>, AtmosphereError> {
        if !h.is_finite() {
            return Err(AtmosphereError::NotFinite);
        }
        let (lo, hi) = <Self as Atmosphere<S>>::altitude_range(self);
        if h < lo || h > hi {
            return Err(AtmosphereError::OutOfRange);
        }
        let t = S::c(T0) - S::c(LAPSE) * h;
        let g = fdc_gravity(h);
        let ps = S::c(P0) * (t / S::c(T0)).pow_positive(g / S::c(1.86584));
        let rho = ps * (S::ONE / (S::c(R_AIR) * t));
        Ok(AtmosphereState {
            temperature: t,
            pressure: ps,
            density: rho,
            viscosity: sutherland_viscosity(t),
            speed_of_sound: (S::c(GAMMA_AIR * R_AIR) * t).sqrt(),
            gravity: g,
        })
    }
    fn altitude_range(&self) -> (S, S) {
        (S::c(-1000.0), S::c(11_000.0))
    }
}
