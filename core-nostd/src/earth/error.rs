//! Why an Earth-model set-up or a rotating-Earth evaluation was refused.

use crate::atmosphere::AtmosphereError;
use core::fmt;

/// A rotating-Earth set-up or evaluation that could not give meaningful numbers. The Earth
/// models never panic and never return NaN silently: they return one of these.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EarthError {
    /// The Earth-model name is none of those [`super::EarthModel::from_name`] knows.
    UnknownModel,
    /// The gravitation-model name is none of those [`super::Gravitation::from_name`] knows.
    UnknownGravitation,
    /// A latitude beyond ±90°.
    LatitudeOutOfRange,
    /// A position within 1 km of the Earth's centre (or below it: a height under −R).
    BelowCentre,
    /// A height above the top of the atmosphere model (or below its bottom).
    OutsideAtmosphere,
    /// An attitude quaternion of (near) zero norm: it gives no attitude.
    ZeroQuaternion,
    /// State element `index` (or an initial condition) is NaN or infinite.
    NonFiniteState(usize),
    /// The vehicle's forces or moments came out NaN or infinite.
    NonFiniteLoads,
    /// The derivatives came out NaN or infinite.
    NonFiniteResult,
    /// The flat non-rotating Earth has no Earth-centred position: it runs the flat-Earth
    /// equations of [`crate::model`], not the rotating-Earth ones.
    FlatHasNoCentre,
}

impl fmt::Display for EarthError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownModel => write!(
                f,
                "unknown Earth model; use flat, sphere, sphere-rotating or wgs84 (rotating)"
            ),
            Self::UnknownGravitation => write!(f, "unknown gravitation model; use inverse-square or j2"),
            Self::LatitudeOutOfRange => write!(f, "latitude beyond ±90°; give a geodetic latitude in [-90, 90] degrees"),
            Self::BelowCentre => write!(
                f,
                "position within 1 km of the Earth's centre; give a height above the surface (metres, not kilometres below)"
            ),
            Self::OutsideAtmosphere => write!(
                f,
                "height outside the atmosphere model (US 1976: −5 km to 86 km geometric); fly within it"
            ),
            Self::ZeroQuaternion => write!(f, "attitude quaternion of zero norm; give a non-zero quaternion or Euler angles"),
            Self::NonFiniteState(i) => write!(f, "state element {i} is NaN or infinite; check the initial conditions"),
            Self::NonFiniteLoads => write!(f, "the vehicle's forces or moments are NaN or infinite"),
            Self::NonFiniteResult => write!(f, "the rotating-Earth equations produced a NaN or infinite derivative"),
            Self::FlatHasNoCentre => write!(
                f,
                "the flat Earth has no Earth-centred position; it runs the flat-Earth equations of motion"
            ),
        }
    }
}

impl From<AtmosphereError> for EarthError {
    fn from(e: AtmosphereError) -> Self {
        match e {
            AtmosphereError::NotFinite => Self::NonFiniteState(0),
            AtmosphereError::OutOfRange => Self::OutsideAtmosphere,
        }
    }
}
