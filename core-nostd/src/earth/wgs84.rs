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

/// Distance from the Earth's centre (m) beyond which [`ecef_to_geodetic_point`] uses the
/// closed form: outside the region around the centre (radius about e² a ≈ 43 km) where its
/// cube root's argument loses meaning.
const CLOSED_FORM_BEYOND: f64 = 100_000.0;

/// The geodetic position of an ECEF position (m) with the sines and cosines of its latitude and
/// longitude, or `None` for a non-finite position or one within 1 km of the centre.
///
/// Beyond 100 km from the centre (every vehicle), Vermeille's closed form (J. Geodesy 76, 2002),
/// one cube root and no iteration: with p = (x² + y²)/a², q = (1 − e²) z²/a², r = (p + q − e⁴)/6,
/// s = e⁴ p q/(4 r³), t = ∛(1 + s + √(s (2 + s))), u = r (1 + t + 1/t), v = √(u² + e⁴ q),
/// w = e² (u + v − q)/(2 v), k = √(u + v + w²) − w and D = k √(x² + y²)/(k + e²):
/// φ = atan2(z, D) (so sin φ = z/√(D² + z²), cos φ = D/√(D² + z²)) and
/// h = (k + e² − 1)/k · √(D² + z²): exact to far below 1 mm at any latitude, across the poles
/// and the date line (λ = atan2(y, x); sin λ = y/√(x² + y²), cos λ = x/√(x² + y²), and λ = 0
/// on the polar axis). Nearer the centre, where nothing flies, the fixed-point iteration
/// φ ← atan((z + e² N sin φ)/√(x² + y²)) from Bowring's start, at most 64 steps: it converges
/// by about e² a/|r| per step, so it is exact beyond about 60 km and only approximate within
/// the 43 km where that factor reaches 1.
pub fn ecef_to_geodetic_point<S: Scalar>(r: &Vec3<S>) -> Option<GeodeticPoint<S>> {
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
    let longitude = y.atan2(x);
    let (latitude, sin_latitude, cos_latitude, height) = if distance > S::c(CLOSED_FORM_BEYOND) {
        closed_form(rho2, rho, z)
    } else {
        iterated(rho, z)
    };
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

/// sin λ = y/ρ and cos λ = x/ρ of an ECEF position's x, y and its distance from the axis
/// ρ = √(x² + y²) (m); (0, 1) on the axis, where λ = atan2(0, 0) = 0.
pub(super) fn longitude_sin_cos<S: Scalar>(x: S, y: S, rho: S) -> (S, S) {
    if rho > S::ZERO {
        (y / rho, x / rho)
    } else {
        (S::ZERO, S::ONE)
    }
}

/// Vermeille's closed form (see [`ecef_to_geodetic_point`]): (φ, sin φ, cos φ, h) of the
/// distance from the axis ρ (with ρ²) and z (m).
fn closed_form<S: Scalar>(rho2: S, rho: S, z: S) -> (S, S, S, S) {
    let a = S::c(Wgs84::A);
    let e2 = S::c(Wgs84::E2);
    let e4 = e2 * e2;
    let p = rho2 / (a * a);
    let q = (S::ONE - e2) * z * z / (a * a);
    let r = (p + q - e4) / S::c(6.0);
    let s = e4 * p * q / (S::c(4.0) * r * r * r);
    let t = (S::ONE + s + (s * (S::c(2.0) + s)).sqrt()).cbrt();
    let u = r * (S::ONE + t + S::ONE / t);
    let v = (u * u + e4 * q).sqrt();
    let w = e2 * (u + v - q) / (S::c(2.0) * v);
    let k = (u + v + w * w).sqrt() - w;
    let d = k * rho / (k + e2);
    let hyp = (d * d + z * z).sqrt();
    (z.atan2(d), z / hyp, d / hyp, (k + e2 - S::ONE) / k * hyp)
}

/// The fixed-point iteration on Bowring's form from the parametric latitude (see
/// [`ecef_to_geodetic_point`]): (φ, sin φ, cos φ, h) of the distance from the axis ρ and z (m).
fn iterated<S: Scalar>(rho: S, z: S) -> (S, S, S, S) {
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
    (phi, sp, cp, height)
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
    let d = d2.sqrt();
    let a = S::c(Wgs84::A);
    let k = S::c(1.5 * Wgs84::J2) * a * a / d2;
    let zz = S::c(5.0) * r.z * r.z / d2;
    let m = -S::c(Wgs84::GM) / (d2 * d);
    Vec3::new(
        m * r.x * (S::ONE - k * (zz - S::ONE)),
        m * r.y * (S::ONE - k * (zz - S::ONE)),
        m * r.z * (S::ONE - k * (zz - S::c(3.0))),
    )
}
