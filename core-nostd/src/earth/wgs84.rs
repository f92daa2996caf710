//! The WGS-84 ellipsoid (NIMA TR8350.2): geodetic ↔ ECEF conversions and gravitation.

use crate::math::Vec3;
use crate::Scalar;

/// The WGS-84 defining constants and the ones derived from them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wgs84;

impl Wgs84 {
    /// Semi-major axis a (m).
    pub const A: f64 = 6_378_137.0;
    /// Flattening f = 1/298.257223563.
    pub const F: f64 = 1.0 / 298.257_223_563;
    /// Earth's gravitational constant GM (m³/s²), atmosphere included.
    pub const GM: f64 = 3.986_004_418e14;
    /// Earth's rotation rate ω (rad/s).
    pub const OMEGA: f64 = 7.292_115e-5;
    /// Second zonal harmonic J2 (-) (the normalised C̄₂₀ = −4.84166774985e-4 times −√5).
    pub const J2: f64 = 1.082_629_821_313_3e-3;
    /// Semi-minor axis b = a (1 − f) (m).
    pub const B: f64 = Self::A * (1.0 - Self::F);
    /// First eccentricity squared e² = f (2 − f).
    pub const E2: f64 = Self::F * (2.0 - Self::F);
}

/// A geodetic position: latitude φ and longitude λ (rad), height above the ellipsoid h (m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Geodetic<S> {
    /// Geodetic latitude φ (rad), −π/2 … π/2.
    pub latitude: S,
    /// Longitude λ (rad), −π … π, east positive.
    pub longitude: S,
    /// Height above the ellipsoid h (m).
    pub height: S,
}

/// The ECEF position (m) of a geodetic position:
/// N = a/√(1 − e² sin²φ); x = (N + h) cos φ cos λ, y = (N + h) cos φ sin λ,
/// z = (N (1 − e²) + h) sin φ.
pub fn geodetic_to_ecef<S: Scalar>(g: &Geodetic<S>) -> Vec3<S> {
    let (sp, cp) = g.latitude.sin_cos();
    let (sl, cl) = g.longitude.sin_cos();
    let a = S::c(Wgs84::A);
    let e2 = S::c(Wgs84::E2);
    let n = a / (S::ONE - e2 * sp * sp).sqrt();
    Vec3::new(
        (n + g.height) * cp * cl,
        (n + g.height) * cp * sl,
        (n * (S::ONE - e2) + g.height) * sp,
    )
}

/// A geodetic position with the sines and cosines of its latitude and longitude, which the
/// conversion from ECEF finds without further trigonometric calls: the local north-east-down
/// frame is made of them ([`crate::earth::attitude::dcm_ecef_to_ned_of`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GeodeticPoint<S> {
    /// The position.
    pub geodetic: Geodetic<S>,
    /// sin φ.
    pub sin_latitude: S,
    /// cos φ.
    pub cos_latitude: S,
    /// sin λ.
    pub sin_longitude: S,
    /// cos λ.
    pub cos_longitude: S,
}

/// The geodetic position of an ECEF position (m), or `None` for a non-finite one or one within
/// 1 km of the Earth's centre (where latitude has no meaning for a vehicle); see
/// [`ecef_to_geodetic_point`].
pub fn ecef_to_geodetic<S: Scalar>(r: &Vec3<S>) -> Option<Geodetic<S>> {
    ecef_to_geodetic_point(r).map(|g| g.geodetic)
}

/// Distance from the Earth's centre (m) beyond which [`ecef_to_geodetic_point`] takes two
/// steps of Bowring's form: everything above about 1,350 km below the surface.
const TWO_STEPS_BEYOND: f64 = 5_000_000.0;

/// The geodetic position of an ECEF position (m) with the sines and cosines of its latitude and
/// longitude, or `None` for a non-finite position or one within 1 km of the centre.
///
/// Beyond 5,000 km from the centre (every vehicle, down to about 1,350 km below the surface),
/// two steps of Bowring's form (Survey Review 23, 1976) written in ratios, with no trigonometric
/// call and no cube root. From the parametric latitude β of tan β = a z/(b ρ),
/// ρ = √(x² + y²), each step is
///
/// ```text
/// (cos φ, sin φ) ∝ (ρ − e² a cos³β,  z + e'² b sin³β),      e'² = e²/(1 − e²)
/// (cos β, sin β) ∝ (a cos φ,  b sin φ)                      (tan β = (1 − f) tan φ)
/// ```
///
/// each pair scaled to unit length, and the height is h = ρ cos φ + z sin φ − a √(1 − e² sin²φ)
/// = (ρ − N cos φ) cos φ + (z − N (1 − e²) sin φ) sin φ, N = a/√(1 − e² sin²φ) (no division by
/// cos φ, so it holds at the poles, and no cancellation of Earth-sized terms). One step is
/// Bowring's formula (97 m off at 5,000 km from the centre); the second brings it to the
/// rounding of f64: a round trip through [`geodetic_to_ecef`] closes within 4·10⁻⁹ m at
/// heights from −1,400 km to 1,000 km and 3·10⁻⁸ m out to 40,000 km (checked over 600,000
/// random points), at any latitude, across the poles and the date line (λ = atan2(y, x); sin λ = y/ρ, cos λ = x/ρ, and λ = 0 on the polar
/// axis). Nearer the centre, where nothing flies, the fixed-point iteration
/// φ ← atan((z + e² N sin φ)/ρ) from Bowring's start, at most 64 steps: it converges by about
/// e² a/|r| per step, so it is exact beyond about 60 km and only approximate within the 43 km
/// where that factor reaches 1.
pub fn ecef_to_geodetic_point<S: Scalar>(r: &Vec3<S>) -> Option<GeodeticPoint<S>> {
    ecef_to_geodetic_point_with(r, true)
}

/// [`ecef_to_geodetic_point`], with the angles φ and λ themselves (two `atan2`) found only when
/// `angles` is true; NaN otherwise (their sines and cosines and the height are always found).
pub fn ecef_to_geodetic_point_with<S: Scalar>(r: &Vec3<S>, angles: bool) -> Option<GeodeticPoint<S>> {
    let (x, y, z) = (r.x, r.y, r.z);
    if !(x.is_finite() && y.is_finite() && z.is_finite()) {
        return None;
    }
    let rho2 = x * x + y * y;
    let rho = rho2.sqrt();
    let distance = (rho2 + z * z).sqrt();
    if !(distance > S::c(1000.0)) {
        return None;
    }
    let (sin_longitude, cos_longitude) = longitude_sin_cos(x, y, rho);
    let (sin_latitude, cos_latitude, height) = if distance > S::c(TWO_STEPS_BEYOND) {
        bowring_two_steps(rho, z)
    } else {
        iterated(rho, z)
    };
    let (latitude, longitude) = angles_or_nan(angles, (sin_latitude, cos_latitude), (y, x));
    Some(GeodeticPoint {
        geodetic: Geodetic {
            latitude,
            longitude,
            height,
        },
        sin_latitude,
        cos_latitude,
        sin_longitude,
        cos_longitude,
    })
}

/// (φ, λ) = (atan2 of `latitude`'s pair, atan2 of `longitude`'s pair) when `angles` is true,
/// (NaN, NaN) otherwise (see [`ecef_to_geodetic_point_with`]).
pub(super) fn angles_or_nan<S: Scalar>(angles: bool, latitude: (S, S), longitude: (S, S)) -> (S, S) {
    if angles {
        (latitude.0.atan2(latitude.1), longitude.0.atan2(longitude.1))
    } else {
        (S::c(f64::NAN), S::c(f64::NAN))
    }
}

/// sin λ = y/ρ and cos λ = x/ρ of an ECEF position's x, y and its distance from the axis
/// ρ = √(x² + y²) (m); (0, 1) on the axis, where λ = atan2(0, 0) = 0.
pub(super) fn longitude_sin_cos<S: Scalar>(x: S, y: S, rho: S) -> (S, S) {
    if rho > S::ZERO {
        let k = S::ONE / rho;
        (y * k, x * k)
    } else {
        (S::ZERO, S::ONE)
    }
}

/// (s, c)/√(s² + c²); the caller's (s, c) is never (0, 0).
fn unit<S: Scalar>(s: S, c: S) -> (S, S) {
    let k = S::ONE / (s * s + c * c).sqrt();
    (s * k, c * k)
}

/// Two steps of Bowring's form in ratios (see [`ecef_to_geodetic_point`]): (sin φ, cos φ, h) of
/// the distance from the axis ρ and z (m), for a point beyond 5,000 km from the centre.
fn bowring_two_steps<S: Scalar>(rho: S, z: S) -> (S, S, S) {
    let a = S::c(Wgs84::A);
    let b = S::c(Wgs84::B);
    let e2 = S::c(Wgs84::E2);
    let ep2_b = S::c(Wgs84::E2 / (1.0 - Wgs84::E2) * Wgs84::B);
    let e2_a = S::c(Wgs84::E2 * Wgs84::A);
    let latitude_of = |(sb, cb): (S, S)| unit(z + ep2_b * sb * sb * sb, rho - e2_a * cb * cb * cb);
    let (sp, cp) = latitude_of(unit(a * z, b * rho));
    let (sp, cp) = latitude_of(unit(b * sp, a * cp));
    // h = ρ cos φ + z sin φ − a √(1 − e² sin²φ), written as the distances from the surface
    // point (N cos φ, N (1 − e²) sin φ) so that no two Earth-sized terms cancel (in f32 each
    // rounds by a quarter metre).
    let n = a / (S::ONE - e2 * sp * sp).sqrt();
    (sp, cp, (rho - n * cp) * cp + (z - n * (S::ONE - e2) * sp) * sp)
}

/// The fixed-point iteration on Bowring's form from the parametric latitude (see
/// [`ecef_to_geodetic_point`]): (sin φ, cos φ, h) of the distance from the axis ρ and z (m).
fn iterated<S: Scalar>(rho: S, z: S) -> (S, S, S) {
    let a = S::c(Wgs84::A);
    let b = S::c(Wgs84::B);
    let e2 = S::c(Wgs84::E2);
    let ep2 = (a * a - b * b) / (b * b);
    // Bowring's start: the parametric latitude β.
    let beta = (z * a).atan2(rho * b);
    let (sb, cb) = beta.sin_cos();
    let mut phi = (z + ep2 * b * sb * sb * sb).atan2(rho - e2 * a * cb * cb * cb);
    for _ in 0..64 {
        let sp = phi.sin();
        let n = a / (S::ONE - e2 * sp * sp).sqrt();
        let next = (z + e2 * n * sp).atan2(rho);
        let done = (next - phi).abs() < S::c(1e-15);
        phi = next;
        if done {
            break;
        }
    }
    let (sp, cp) = phi.sin_cos();
    let n = a / (S::ONE - e2 * sp * sp).sqrt();
    let height = if cp.abs() > S::c(0.1) {
        rho / cp - n
    } else {
        z / sp - n * (S::ONE - e2)
    };
    (sp, cp, height)
}

/// Gravitational acceleration of a point mass at ECEF position `r` (m): −GM r/|r|³ (m/s²).
pub fn gravitation_point<S: Scalar>(r: &Vec3<S>) -> Vec3<S> {
    let d = r.norm();
    r.scale(-S::c(Wgs84::GM) / (d * d * d))
}

/// Gravitational acceleration with the J2 term at ECEF position `r` (m), in ECEF axes (m/s²):
///
/// g = −(GM/|r|³) (x (1 − k (5 z²/|r|² − 1)), y (1 − k (5 z²/|r|² − 1)), z (1 − k (5 z²/|r|² − 3))),
/// k = (3/2) J2 (a/|r|)².
pub fn gravitation_j2<S: Scalar>(r: &Vec3<S>) -> Vec3<S> {
    let d2 = r.dot(*r);
    let inv_d2 = S::ONE / d2;
    let inv_d = inv_d2.sqrt();
    let k = S::c(1.5 * Wgs84::J2 * Wgs84::A * Wgs84::A) * inv_d2;
    let zz = S::c(5.0) * r.z * r.z * inv_d2;
    let m = -S::c(Wgs84::GM) * inv_d2 * inv_d;
    Vec3::new(
        m * r.x * (S::ONE - k * (zz - S::ONE)),
        m * r.y * (S::ONE - k * (zz - S::ONE)),
        m * r.z * (S::ONE - k * (zz - S::c(3.0))),
    )
}
