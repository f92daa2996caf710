//! The Earth: its models (flat, spherical, WGS-84; rotating or not; gravitation 1/R² or with
//! J2), geodetic and Earth-fixed positions, the local north-east-down frame, and the
//! rigid-body equations of motion over a round, rotating Earth.
//!
//! The simulation's default remains DASMAT's and FDC's flat, non-rotating Earth
//! ([`crate::model`], unchanged). The round models ([`EarthModel`]) run the rotating-Earth
//! equations of [`eom`]: ECEF position, quaternion attitude, body rates relative to the inertial
//! frame, Coriolis and centrifugal terms; NASA's NESC check cases are their acceptance test.

mod attitude;
pub mod eom;
mod error;
mod model;
mod wgs84;

pub use attitude::{
    dcm_ecef_to_ned, dcm_ecef_to_ned_of, euler_wrt_ned, normalized, quaternion_from_dcm, quaternion_rate,
};
pub use error::EarthError;
pub use model::{EarthModel, EarthShape, Gravitation, SPHERE_RADIUS};
pub use wgs84::{
    ecef_to_geodetic, ecef_to_geodetic_point, ecef_to_geodetic_point_with, geodetic_to_ecef, gravitation_j2,
    gravitation_point, Geodetic, GeodeticPoint, Wgs84,
};
