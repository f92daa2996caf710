//! Ground stations as data: runways with their ILS, VOR and DME stations, each checked when
//! made (positions finite, angles in their ranges), so that nothing downstream sees a NaN.
//!
//! Choices (ICAO Annex 10 Vol. I and Annex 14 give the usual siting):
//! - the localizer antenna stands on the centre line beyond the stop end, 300 m past it;
//! - the glideslope antenna stands beside the touchdown zone at the setback that puts the
//!   glide path 15 m (50 ft, the ILS reference datum height, Annex 10 3.1.5.1.4) over the
//!   threshold: setback = 15 m / tan θ_gp (286 m at 3°), on the centre line unless set;
//! - the localizer's full-scale half-width (DDM 0.155) is the angle that puts full scale
//!   105 m either side of the centre line at the threshold (Annex 10 3.1.3.7.1), at most 3°.

use crate::math::Vec3;
use crate::Scalar;

/// What is wrong with a station.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NavError {
    /// A position or value is not finite (`what` names it).
    NotFinite(&'static str),
    /// The glide-path angle is outside 1° … 8° (0 or 90° cannot be flown).
    GlidePath,
    /// A heading or course is outside 0 … 360°.
    Heading,
    /// A length, range or distance is not positive (`what` names it).
    NotPositive(&'static str),
    /// A magnetic declination beyond ±180°.
    Declination,
    /// The localizer antenna is not ahead of the threshold along the runway heading.
    LocalizerBehind,
}

impl core::fmt::Display for NavError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NotFinite(w) => write!(f, "{w} is not a finite number"),
            Self::GlidePath => f.write_str("the glide-path angle must be between 1 and 8 degrees (3 is standard)"),
            Self::Heading => f.write_str("a heading or course must be between 0 and 360 degrees"),
            Self::NotPositive(w) => write!(f, "{w} must be a positive number of metres"),
            Self::Declination => f.write_str("the magnetic declination must be between -180 and 180 degrees"),
            Self::LocalizerBehind => {
                f.write_str("the localizer antenna must stand ahead of the threshold, along the runway heading")
            }
        }
    }
}

fn finite<S: Scalar>(v: Vec3<S>, what: &'static str) -> Result<(), NavError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(NavError::NotFinite(what))
    }
}

fn heading_ok<S: Scalar>(h: S) -> Result<(), NavError> {
    if !h.is_finite() {
        return Err(NavError::NotFinite("the heading"));
    }
    // 360° itself is north: accepted.
    if !(h >= S::ZERO && h <= S::c(2.0) * S::PI) {
        return Err(NavError::Heading);
    }
    Ok(())
}

/// Reference datum height of the glide path over the threshold (m): 15 m (50 ft).
pub const REFERENCE_DATUM_HEIGHT_M: f64 = 15.0;
/// Distance of the localizer antenna past the stop end (m).
pub const LOCALIZER_PAST_END_M: f64 = 300.0;
/// Half-width of the localizer course at the threshold at full scale (m).
pub const COURSE_HALF_WIDTH_AT_THRESHOLD_M: f64 = 105.0;

/// A runway with its ILS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Runway<S> {
    /// Threshold: north, east (m), elevation (m above sea level).
    pub threshold: Vec3<S>,
    /// Runway heading (true, rad, 0 … 2π): the direction of the approach and landing.
    pub heading: S,
    /// Nominal glide-path angle θ_gp (rad, positive).
    pub glide_path: S,
    /// Localizer antenna (north, east, elevation), on the centre line beyond the stop end.
    pub localizer: Vec3<S>,
    /// Glideslope antenna (north, east, elevation): the glide path's apex.
    pub glideslope: Vec3<S>,
    /// Angle off the course line at which the localizer reads full scale (DDM 0.155), rad.
    pub course_half_width: S,
}

impl<S: Scalar> Runway<S> {
    /// A runway of `length` m from its threshold (north, east, elevation), heading (true, rad,
    /// 0 … 2π) and glide-path angle (rad, 1° … 8°), with its antennas sited as the module says.
    pub fn new(threshold: Vec3<S>, heading: S, glide_path: S, length: S) -> Result<Self, NavError> {
        finite(threshold, "the threshold position")?;
        heading_ok(heading)?;
        if !glide_path.is_finite() {
            return Err(NavError::NotFinite("the glide-path angle"));
        }
        if !(glide_path >= S::c(1f64.to_radians()) && glide_path <= S::c(8f64.to_radians())) {
            return Err(NavError::GlidePath);
        }
        if !length.is_finite() {
            return Err(NavError::NotFinite("the runway length"));
        }
        if !(length > S::ZERO) {
            return Err(NavError::NotPositive("the runway length"));
        }
        let (s, c) = heading.sin_cos();
        let along = |d: S| Vec3::new(threshold.x + d * c, threshold.y + d * s, threshold.z);
        let loc_d = length + S::c(LOCALIZER_PAST_END_M);
        let setback = S::c(REFERENCE_DATUM_HEIGHT_M) / glide_path.tan();
        let mut rw = Self {
            threshold,
            heading,
            glide_path,
            localizer: along(loc_d),
            glideslope: along(setback),
            course_half_width: S::ZERO,
        };
        rw.course_half_width = rw.standard_half_width();
        Ok(rw)
    }

    /// The same runway with its antennas at the given positions (the half-width follows the
    /// localizer's distance to the threshold).
    pub fn with_antennas(mut self, localizer: Vec3<S>, glideslope: Vec3<S>) -> Result<Self, NavError> {
        finite(localizer, "the localizer antenna position")?;
        finite(glideslope, "the glideslope antenna position")?;
        let d = localizer - self.threshold;
        let (s, c) = self.heading.sin_cos();
        if !(d.x * c + d.y * s > S::ONE) {
            return Err(NavError::LocalizerBehind);
        }
        self.localizer = localizer;
        self.glideslope = glideslope;
        self.course_half_width = self.standard_half_width();
        Ok(self)
    }

    /// The full-scale half-width that puts DDM 0.155 at ±105 m at the threshold, at most 3°:
    /// atan(105 m / distance from the localizer antenna to the threshold).
    pub fn standard_half_width(&self) -> S {
        let d = self.localizer - self.threshold;
        let r = (d.x.sq() + d.y.sq()).sqrt();
        S::c(COURSE_HALF_WIDTH_AT_THRESHOLD_M)
            .atan2(r)
            .min(S::c(3f64.to_radians()))
    }

    /// The runway the project used before stations were data: threshold at the origin
    /// heading north, 3° glide path, localizer 2 km ahead of the threshold, glideslope antenna
    /// 300 m past it.
    pub fn historical() -> Self {
        let gp = S::c(3f64.to_radians());
        let mut rw = Self {
            threshold: Vec3::c(0.0, 0.0, 0.0),
            heading: S::ZERO,
            glide_path: gp,
            localizer: Vec3::c(2000.0, 0.0, 0.0),
            glideslope: Vec3::c(300.0, 0.0, 0.0),
            course_half_width: S::ZERO,
        };
        rw.course_half_width = rw.standard_half_width();
        rw
    }
}

/// A VOR station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vor<S> {
    /// Position: north, east (m), antenna elevation (m above sea level).
    pub position: Vec3<S>,
    /// Station declination (rad, east positive): the angle from true north to the station's
    /// 0° radial; radial = true bearing from the station − declination.
    pub declination: S,
    /// Designated operational coverage (m, horizontal); the radio horizon also limits it.
    pub range: S,
}

impl<S: Scalar> Vor<S> {
    /// A VOR at `position` with declination (rad, ±π) and coverage `range` (m).
    pub fn new(position: Vec3<S>, declination: S, range: S) -> Result<Self, NavError> {
        finite(position, "the VOR position")?;
        if !declination.is_finite() {
            return Err(NavError::NotFinite("the declination"));
        }
        if !(declination.abs() <= S::PI) {
            return Err(NavError::Declination);
        }
        positive(range, "the VOR range")?;
        Ok(Self {
            position,
            declination,
            range,
        })
    }
}

/// A DME station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dme<S> {
    /// Position: north, east (m), antenna elevation (m above sea level).
    pub position: Vec3<S>,
    /// Coverage (m, horizontal); the radio horizon also limits it.
    pub range: S,
}

impl<S: Scalar> Dme<S> {
    /// A DME at `position` with coverage `range` (m).
    pub fn new(position: Vec3<S>, range: S) -> Result<Self, NavError> {
        finite(position, "the DME position")?;
        positive(range, "the DME range")?;
        Ok(Self { position, range })
    }
}

fn positive<S: Scalar>(v: S, what: &'static str) -> Result<(), NavError> {
    if !v.is_finite() {
        return Err(NavError::NotFinite(what));
    }
    if !(v > S::ZERO) {
        return Err(NavError::NotPositive(what));
    }
    Ok(())
}

/// Radio horizon (m) between antennas `h1` and `h2` m above the ground, with the 4/3-Earth
/// refraction model: d = √(2·(4/3)·R_e)·(√h1 + √h2) ≈ 4124 m·(√h1 + √h2), heights in m.
pub fn radio_horizon<S: Scalar>(h1: S, h2: S) -> S {
    let k = S::c((2.0 * 4.0 / 3.0 * 6_371_000.0f64).sqrt());
    k * (h1.max(S::ZERO).sqrt() + h2.max(S::ZERO).sqrt())
}
