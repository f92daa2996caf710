//! The VOR as the receiver sees it: the radial, the bearing to the station, the TO/FROM flag
//! and the course deviation for a selected course, with the cone of confusion and coverage.
//!
//! Model (ICAO Annex 10 Vol. I, 3.3; receiver after ARINC 711):
//! - radial = true bearing from the station − the station's declination (magnetic, 0 … 2π);
//!   bearing to the station = radial + 180°;
//! - coverage: within the station's designated range and the radio horizon
//!   ([`super::stations::radio_horizon`]) and up to 40° of elevation (3.3.3.1); above 40° the
//!   aircraft is in the **cone of confusion** over the station: flag down, radial not given;
//! - TO/FROM for the selected course: FROM when the radial is within 90° of the course, TO
//!   beyond; OFF within 1° of abeam (the ambiguity sector) and whenever the flag is down;
//! - deviation: the angle between the course and the aircraft's radial (FROM) or reciprocal
//!   bearing (TO), positive when the aircraft is right of the course as flown; full scale 10°
//!   with 5 dots each side (1 dot = 2°), the dots held at ±5.

use super::stations::{radio_horizon, Vor};
use super::{wrap_2pi, wrap_pi};
use crate::math::Vec3;
use crate::Scalar;

/// Elevation above which the VOR is in its cone of confusion (rad): 40°.
pub const CONE_ELEVATION_DEG: f64 = 40.0;
/// Course deviation at full scale (deg).
pub const FULL_SCALE_DEG: f64 = 10.0;
/// Dots at full scale, each side.
pub const DOTS_FULL_SCALE: f64 = 5.0;
/// Half-width of the TO/FROM ambiguity sector abeam the station (deg).
pub const AMBIGUITY_DEG: f64 = 1.0;

/// The TO/FROM flag.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToFrom {
    /// The selected course leads to the station.
    To,
    /// The selected course leads away from the station.
    From,
    /// Neither: abeam, over the station or no signal.
    Off,
}

impl ToFrom {
    /// As a number: +1 TO, −1 FROM, 0 OFF.
    pub fn value<S: Scalar>(self) -> S {
        match self {
            Self::To => S::ONE,
            Self::From => -S::ONE,
            Self::Off => S::ZERO,
        }
    }
}

/// What the VOR receiver reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VorReading<S> {
    /// Radial the aircraft is on (magnetic, rad, 0 … 2π); 0 with the flag down.
    pub radial: S,
    /// Magnetic bearing to the station (rad, 0 … 2π).
    pub bearing_to: S,
    /// TO/FROM for the selected course.
    pub to_from: ToFrom,
    /// Course deviation (rad, positive right of the course).
    pub deviation: S,
    /// Course deviation in dots (±5 at 10°, held there).
    pub dots: S,
    /// Signal valid (inside coverage, outside the cone of confusion).
    pub valid: bool,
    /// Horizontal distance to the station (m; geometric, also with the flag down).
    pub distance: S,
    /// Elevation angle above the station (rad).
    pub elevation: S,
}

impl<S: Scalar> VorReading<S> {
    /// No VOR tuned.
    pub fn invalid() -> Self {
        Self {
            radial: S::ZERO,
            bearing_to: S::ZERO,
            to_from: ToFrom::Off,
            deviation: S::ZERO,
            dots: S::ZERO,
            valid: false,
            distance: S::ZERO,
            elevation: S::ZERO,
        }
    }
}

/// The radial (magnetic, 0 … 2π) of position `pos` from station `v`, with no coverage check.
pub fn radial<S: Scalar>(v: &Vor<S>, pos: Vec3<S>) -> S {
    let d = pos - v.position;
    wrap_2pi(d.y.atan2(d.x) - v.declination)
}

/// Deviation (rad, positive right of the course) and TO/FROM of the radial `radial` for the
/// selected magnetic course `course`.
pub fn course_deviation<S: Scalar>(radial: S, course: S) -> (S, ToFrom) {
    let from = wrap_pi(radial - course);
    let abeam = S::c(core::f64::consts::FRAC_PI_2);
    let amb = S::c(AMBIGUITY_DEG.to_radians());
    if from.abs() <= abeam {
        let flag = if abeam - from.abs() < amb {
            ToFrom::Off
        } else {
            ToFrom::From
        };
        (from, flag)
    } else {
        let to = wrap_pi(course + S::PI - radial);
        let flag = if from.abs() - abeam < amb {
            ToFrom::Off
        } else {
            ToFrom::To
        };
        (to, flag)
    }
}

/// The VOR `v` at position `pos` (north, east, altitude, m) for the selected course `course`
/// (magnetic, rad).
pub fn vor<S: Scalar>(v: &Vor<S>, pos: Vec3<S>, course: S) -> VorReading<S> {
    let mut r = VorReading::invalid();
    if !pos.is_finite() || !course.is_finite() {
        return r;
    }
    let d = pos - v.position;
    let rh = (d.x.sq() + d.y.sq()).sqrt();
    r.distance = rh;
    r.elevation = d.z.atan2(rh);
    r.valid = rh <= v.range
        && rh <= radio_horizon(d.z, S::ZERO)
        && r.elevation <= S::c(CONE_ELEVATION_DEG.to_radians())
        && d.z > S::ZERO;
    if r.valid {
        r.radial = radial(v, pos);
        r.bearing_to = wrap_2pi(r.radial + S::PI);
        let (dev, flag) = course_deviation(r.radial, course);
        r.deviation = dev;
        r.to_from = flag;
        let per_dot = S::c((FULL_SCALE_DEG / DOTS_FULL_SCALE).to_radians());
        let lim = S::c(DOTS_FULL_SCALE);
        r.dots = (dev / per_dot).clamp_to(-lim, lim);
    }
    r
}
