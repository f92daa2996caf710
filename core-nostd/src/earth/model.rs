//! The Earth models one simulation chooses from: their shape, rotation and gravitation behind
//! one interface ([`EarthModel`]).

use super::wgs84::{
    angles_or_nan, ecef_to_geodetic_point_with, geodetic_to_ecef, gravitation_j2, gravitation_point, longitude_sin_cos,
    Geodetic, GeodeticPoint, Wgs84,
};
use super::EarthError;
use crate::math::Vec3;
use crate::Scalar;

/// Radius of the spherical Earth (m): the WGS-84 authalic radius R₂ (the sphere of the
/// ellipsoid's surface area), 6 371 007.1809 m. The NESC check cases 4 and 5 fly over this
/// sphere: their published gravitation at 30 000 ft, 32.1263120705 ft/s², is GM/(R₂ + h)².
pub const SPHERE_RADIUS: f64 = 6_371_007.180_9;

/// The shape and rotation of the Earth.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EarthShape {
    /// Flat and non-rotating, constant gravity (DASMAT's and FDC's Earth, the default): the
    /// flat-Earth equations of [`crate::model`], unchanged.
    #[default]
    Flat,
    /// A non-rotating sphere of radius [`SPHERE_RADIUS`].
    Sphere,
    /// A sphere of radius [`SPHERE_RADIUS`] rotating at ω = [`Wgs84::OMEGA`].
    SphereRotating,
    /// The WGS-84 ellipsoid rotating at ω = [`Wgs84::OMEGA`].
    Wgs84Rotating,
}

/// The gravitation of a round Earth.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Gravitation {
    /// A point mass: g = −GM r/|r|³.
    InverseSquare,
    /// A point mass with the J2 oblateness term ([`gravitation_j2`]).
    #[default]
    J2,
}

impl Gravitation {
    /// The gravitation named `inverse-square` (also `1/r2`, `point`) or `j2`.
    pub fn from_name(name: &str) -> Result<Self, EarthError> {
        match name {
            "inverse-square" | "1/r2" | "point" => Ok(Self::InverseSquare),
            "j2" | "J2" => Ok(Self::J2),
            _ => Err(EarthError::UnknownGravitation),
        }
    }
    /// The name [`Self::from_name`] reads.
    pub const fn name(self) -> &'static str {
        match self {
            Self::InverseSquare => "inverse-square",
            Self::J2 => "j2",
        }
    }
}

/// An Earth model: shape, rotation and gravitation, chosen per simulation.
///
/// Every round model gives the same interface: the Earth's rotation rate, the geodetic position
/// of an Earth-centred, Earth-fixed (ECEF) position and back, the local north-east-down frame,
/// and the gravitational acceleration (ECEF axes). Over the sphere, "geodetic" latitude is the
/// geocentric one and the height is |r| − R.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EarthModel {
    /// Shape and rotation.
    pub shape: EarthShape,
    /// Gravitation (unused by the flat Earth, which has constant g).
    pub gravitation: Gravitation,
}

impl EarthModel {
    /// The flat non-rotating Earth (the default).
    pub const FLAT: Self = Self {
        shape: EarthShape::Flat,
        gravitation: Gravitation::J2,
    };
    /// The WGS-84 rotating Earth with J2 gravitation (the NESC check cases' default).
    pub const WGS84: Self = Self {
        shape: EarthShape::Wgs84Rotating,
        gravitation: Gravitation::J2,
    };

    /// A model of this shape and gravitation.
    pub const fn new(shape: EarthShape, gravitation: Gravitation) -> Self {
        Self { shape, gravitation }
    }

    /// The model named `flat`, `sphere`, `sphere-rotating` or `wgs84` (also `wgs84-rotating`),
    /// with the gravitation given.
    pub fn from_name(name: &str, gravitation: Gravitation) -> Result<Self, EarthError> {
        let shape = match name {
            "flat" => EarthShape::Flat,
            "sphere" => EarthShape::Sphere,
            "sphere-rotating" => EarthShape::SphereRotating,
            "wgs84" | "wgs84-rotating" => EarthShape::Wgs84Rotating,
            _ => return Err(EarthError::UnknownModel),
        };
        Ok(Self { shape, gravitation })
    }

    /// The name [`Self::from_name`] reads.
    pub const fn name(&self) -> &'static str {
        match self.shape {
            EarthShape::Flat => "flat",
            EarthShape::Sphere => "sphere",
            EarthShape::SphereRotating => "sphere-rotating",
            EarthShape::Wgs84Rotating => "wgs84",
        }
    }

    /// True for the flat Earth (which runs the flat-Earth equations of [`crate::model`]).
    pub const fn is_flat(&self) -> bool {
        matches!(self.shape, EarthShape::Flat)
    }

    /// The Earth's rotation rate ω (rad/s) about the ECEF z axis: [`Wgs84::OMEGA`] for the
    /// rotating models, 0 otherwise.
    pub fn rotation_rate<S: Scalar>(&self) -> S {
        match self.shape {
            EarthShape::SphereRotating | EarthShape::Wgs84Rotating => S::c(Wgs84::OMEGA),
            EarthShape::Flat | EarthShape::Sphere => S::ZERO,
        }
    }

    /// The ECEF position (m) of a geodetic position; an error for a latitude beyond ±90°, a
    /// non-finite value, a point within 1 km of the centre, or the flat Earth.
    pub fn to_ecef<S: Scalar>(&self, g: &Geodetic<S>) -> Result<Vec3<S>, EarthError> {
        if self.is_flat() {
            return Err(EarthError::FlatHasNoCentre);
        }
        if !(g.latitude.is_finite() && g.longitude.is_finite() && g.height.is_finite()) {
            return Err(EarthError::NonFiniteState(0));
        }
        if g.latitude.abs() > S::PI * S::c(0.5) * S::c(1.0 + 1e-12) {
            return Err(EarthError::LatitudeOutOfRange);
        }
        let least_radius = match self.shape {
            EarthShape::Wgs84Rotating => Wgs84::B,
            _ => SPHERE_RADIUS,
        };
        if !(g.height > S::c(1000.0 - least_radius)) {
            return Err(EarthError::BelowCentre);
        }
        let r = match self.shape {
            EarthShape::Flat => return Err(EarthError::FlatHasNoCentre),
            EarthShape::Sphere | EarthShape::SphereRotating => {
                let (sp, cp) = g.latitude.sin_cos();
                let (sl, cl) = g.longitude.sin_cos();
                let d = S::c(SPHERE_RADIUS) + g.height;
                Vec3::new(d * cp * cl, d * cp * sl, d * sp)
            }
            EarthShape::Wgs84Rotating => geodetic_to_ecef(g),
        };
        if !(r.norm() > S::c(1000.0)) {
            return Err(EarthError::BelowCentre);
        }
        Ok(r)
    }

    /// The geodetic position of an ECEF position (m): latitude, longitude (atan2(y, x), valid
    /// across the date line; 0 on the polar axis) and height. Over the sphere, φ = atan2(z, p)
    /// and h = |r| − R; over WGS-84, [`super::ecef_to_geodetic`] (exact to far below 1 mm).
    pub fn to_geodetic<S: Scalar>(&self, r: &Vec3<S>) -> Result<Geodetic<S>, EarthError> {
        self.to_geodetic_point(r).map(|g| g.geodetic)
    }

    /// [`Self::to_geodetic`] with the sines and cosines of the latitude and longitude (the
    /// local frame's, [`super::dcm_ecef_to_ned_of`]), found without trigonometric calls.
    pub fn to_geodetic_point<S: Scalar>(&self, r: &Vec3<S>) -> Result<GeodeticPoint<S>, EarthError> {
        self.to_geodetic_point_with(r, true)
    }

    /// [`Self::to_geodetic_point`], with the latitude and longitude themselves (two `atan2`)
    /// found only when `angles` is true and NaN otherwise: the equations of motion need only
    /// their sines and cosines and the height.
    pub fn to_geodetic_point_with<S: Scalar>(&self, r: &Vec3<S>, angles: bool) -> Result<GeodeticPoint<S>, EarthError> {
        if !r.is_finite() {
            return Err(EarthError::NonFiniteState(0));
        }
        match self.shape {
            EarthShape::Flat => Err(EarthError::FlatHasNoCentre),
            EarthShape::Sphere | EarthShape::SphereRotating => {
                let p = (r.x * r.x + r.y * r.y).sqrt();
                let d = r.norm();
                if !(d > S::c(1000.0)) {
                    return Err(EarthError::BelowCentre);
                }
                let (sin_longitude, cos_longitude) = longitude_sin_cos(r.x, r.y, p);
                let (latitude, longitude) = angles_or_nan(angles, (r.z, p), (r.y, r.x));
                Ok(GeodeticPoint {
                    geodetic: Geodetic {
                        latitude,
                        longitude,
                        height: d - S::c(SPHERE_RADIUS),
                    },
                    sin_latitude: r.z / d,
                    cos_latitude: p / d,
                    sin_longitude,
                    cos_longitude,
                })
            }
            EarthShape::Wgs84Rotating => ecef_to_geodetic_point_with(r, angles).ok_or(EarthError::BelowCentre),
        }
    }

    /// The gravitational acceleration (m/s², ECEF axes) at ECEF position `r` (m): the mass
    /// attraction only, without the centrifugal term of the rotating frame. The flat Earth's is
    /// −g₀ along the radius (it has no centre; callers of the flat model do not ask).
    pub fn gravitation_at<S: Scalar>(&self, r: &Vec3<S>) -> Vec3<S> {
        match (self.shape, self.gravitation) {
            (EarthShape::Flat, _) => {
                let d = r.norm();
                if d > S::ZERO {
                    r.scale(-S::c(crate::atmosphere::G0) / d)
                } else {
                    Vec3::ZERO
                }
            }
            (_, Gravitation::InverseSquare) => gravitation_point(r),
            (_, Gravitation::J2) => gravitation_j2(r),
        }
    }

    /// The radii of curvature (m) at latitude φ: meridian M = a (1 − e²)/(1 − e² sin²φ)^{3/2}
    /// and prime vertical N = a/√(1 − e² sin²φ) over WGS-84; both R over the sphere.
    pub fn radii_of_curvature<S: Scalar>(&self, latitude: S) -> (S, S) {
        match self.shape {
            EarthShape::Wgs84Rotating => {
                let e2 = S::c(Wgs84::E2);
                let s = latitude.sin();
                let w = S::ONE - e2 * s * s;
                let n = S::c(Wgs84::A) / w.sqrt();
                (n * (S::ONE - e2) / w, n)
            }
            _ => (S::c(SPHERE_RADIUS), S::c(SPHERE_RADIUS)),
        }
    }

    /// The transport rate ω_en (rad/s, north-east-down axes): the turn of the local
    /// north-east-down frame for a velocity v_NED (m/s) over the Earth at `at`,
    /// ω_en = (v_E/(N + h), −v_N/(M + h), −v_E tan φ/(N + h)). Singular at the poles (tan φ).
    pub fn transport_rate<S: Scalar>(&self, at: &Geodetic<S>, v_ned: Vec3<S>) -> Vec3<S> {
        let (m, n) = self.radii_of_curvature(at.latitude);
        let (rm, rn) = (m + at.height, n + at.height);
        Vec3::new(v_ned.y / rn, -v_ned.x / rm, -v_ned.y * at.latitude.tan() / rn)
    }
}
