use super::{sutherland_viscosity, Atmosphere, AtmosphereError, AtmosphereState, G0, GAMMA_AIR, P0, R_AIR, T0};
use crate::Scalar;

/// FDC 1.3's troposphere (`reference/beaver/README.md`):
///
/// - T = 288.15 − 0.0065 H (K)
/// - g = 9.80665 (6371020 / (6371020 + H))² (m/s²), altitude-dependent
/// - ps = 101325 (T / 288.15)^(g / 1.86584) (Pa) — the *local* g in the exponent
///   (1.86584 = λ R with λ = 0.0065 K/m, R = 287.053 J/(kg K)); in f64 from tabulated
///   polynomials of h (`pressure_f64`), in f32 as e^(y ln x)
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

/// FDC's static pressure ps(h) (Pa) in f64, for h in the model's range, −1000 m … 11000 m.
///
/// The power p₀ (T/T₀)^(g/(λR)) in a shorter chain of dependent operations: it heads the
/// longest chain of an evaluation of the aircraft (height → pressure → density → dynamic
/// pressure → loads → ẋ), and in an RK4 step each stage waits for the last one's ẋ. As a
/// logarithm and an exponential ([`crate::math::power`]) it took about 110 cycles from h; here
/// about 40: ps is a polynomial of degree 6 in d = h − Hₖ about the nearest of 33 centres
/// Hₖ = −812.5 + 375 k (m), computed by `tools/fdc_pressure_table.py` from FDC's equations
/// above in decimal arithmetic (the interpolants within 6.5 · 10⁻²⁰ of ps, relative, over
/// |d| ≤ 190 m).
///
/// - k = round((h + 812.5)/375) by adding 1.5 · 2⁵² and reading the bits (only which row is
///   taken; both neighbours cover a rounding near the half-way altitude), the low byte read as
///   signed and held to the rows (beyond the model's range, never reached, the end rows);
/// - d = h − (375 k − 812.5), exact but for the last bit of d (|d| ≤ 190 m: under 5 · 10⁻¹⁸
///   of ps);
/// - ps = c₀ + d (c₁ + c₂ d + … + c₆ d⁵), the inner part in Estrin's order, c₀ in two
///   doubles and added last, so that ps is within 0.61 ulp of the exact pressure: 0.5 of the
///   last rounding, and under 0.11 from the coefficients' rounding (2.4 · 10⁻¹⁸ of ps at
///   most) and the inner part's, largest at |d| near 185 m in rows 25–29, where ps is just
///   under 2¹⁵ Pa (an independent review's search of 1.2 million altitudes found 0.604;
///   `tests/tests/atmosphere.rs` checks 3,767). p₀ e^(y ln(T/T₀)) in doubles was up to 9.2
///   ulp off on the same altitudes (T/T₀'s rounding, times y ≈ 5.26, and the power's own).
#[inline(always)]
fn pressure_f64(h: f64) -> f64 {
    use super::fdc_pressure_table::{Row, FIRST_CENTRE, ROWS, WIDTH};
    /// 1.5 · 2⁵²: v + SHIFT rounds v to an integer held in the low mantissa bits.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let kd = (h - FIRST_CENTRE) * (1.0 / WIDTH) + SHIFT;
    let k = kd - SHIFT;
    let d = h - (k * WIDTH + FIRST_CENTRE);
    let Row(c) = &ROWS[(kd.to_bits() as i8).clamp(0, ROWS.len() as i8 - 1) as usize];
    let d2 = d * d;
    let q = ((c[2] + c[3] * d) + d2 * (c[4] + c[5] * d)) + (d2 * d2) * (c[6] + c[7] * d);
    c[0] + (c[1] + d * q)
}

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
        let ps = if S::DOUBLE {
            S::c(pressure_f64(h.to_f64()))
        } else {
            S::c(P0) * (t / S::c(T0)).pow_positive(g / S::c(1.86584))
        };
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
