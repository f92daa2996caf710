//! What a flight computer measures, from the model's outputs, in one place: rates and specific
//! force in body axes (IMU), position and velocity north-east-down, attitude (Euler angles and
//! quaternion), air data, the site's magnetic field in body axes and the position on the globe.
//! Every flight-computer protocol but the project's own link (whose sensor frame the core makes,
//! `dasmat_core::fc::sensor_frame`, in f32 as the firmware does) encodes from this.

use crate::site::{lat_lon, Site};
use dasmat_core::frames::EulerAngles;
use dasmat_core::math::Vec3;
use dasmat_core::outputs::{Outputs, SignalId as Id};

/// One sample of what the flight computer's sensors see (SI units, radians).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measured {
    /// Body rates p, q, r (rad/s).
    pub gyro: [f64; 3],
    /// Specific force along the body axes at the accelerometer (m/s²; −g along z in level flight).
    pub accel_body: [f64; 3],
    /// Position north, east, down from the origin (m).
    pub position_ned: [f64; 3],
    /// Velocity north, east, down (m/s).
    pub velocity_ned: [f64; 3],
    /// Roll, pitch, yaw (rad).
    pub euler: [f64; 3],
    /// Attitude quaternion (scalar first).
    pub quaternion: [f64; 4],
    /// True airspeed (m/s).
    pub tas: f64,
    /// Indicated (calibrated) airspeed (m/s).
    pub ias: f64,
    /// Sideslip angle (rad).
    pub beta: f64,
    /// Altitude above the datum (m).
    pub altitude: f64,
    /// Latitude and longitude (rad) over the site.
    pub lat_lon: (f64, f64),
    /// The site's magnetic field in body axes (gauss).
    pub mag_body: [f64; 3],
    /// Static pressure (Pa).
    pub static_pressure: f64,
    /// Impact pressure (Pa).
    pub impact_pressure: f64,
    /// Pressure altitude (m).
    pub pressure_altitude: f64,
    /// Static air temperature (K).
    pub temperature: f64,
}

/// The sensors' sample from the model's outputs over `site`.
pub fn measure(o: &Outputs<f64>, site: &Site) -> Measured {
    let g = |id: Id| o.get(id);
    let euler = [g(Id::Phi), g(Id::Theta), g(Id::Psi)];
    let e = EulerAngles {
        psi: euler[2],
        theta: euler[1],
        phi: euler[0],
    };
    let [mn, me, md] = site.mag_ned;
    let mag = e.dcm_earth_to_body().mul_vec(Vec3 { x: mn, y: me, z: md });
    let (xe, ye, h) = (g(Id::Xe), g(Id::Ye), g(Id::H));
    Measured {
        gyro: [g(Id::P), g(Id::Q), g(Id::R)],
        accel_body: [g(Id::FxS), g(Id::FyS), g(Id::FzS)],
        position_ned: [xe, ye, -h],
        velocity_ned: [g(Id::XeDot), g(Id::YeDot), -g(Id::HDot)],
        euler,
        quaternion: [g(Id::Q0), g(Id::Q1), g(Id::Q2), g(Id::Q3)],
        tas: g(Id::V),
        ias: g(Id::Vias),
        beta: g(Id::Beta),
        altitude: h,
        lat_lon: lat_lon(site, xe, ye, h),
        mag_body: [mag.x, mag.y, mag.z],
        static_pressure: g(Id::StaticPressure),
        impact_pressure: g(Id::Qc),
        pressure_altitude: g(Id::HSensor),
        temperature: g(Id::Temperature),
    }
}
