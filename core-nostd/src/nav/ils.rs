//! The ILS as the receiver sees it: localizer and glideslope deviations as angles, as the
//! difference in depth of modulation (DDM) and as the receiver's deviation current (µA), in
//! dots, with their coverage and validity flags.
//!
//! Signal model (ICAO Annex 10 Vol. I; the receiver's full scale from ARINC 578):
//! - **Localizer**: azimuth θ of the aircraft seen from the localizer antenna, off the course
//!   line (positive right of the course as flown on the approach). DDM = 0.155·θ/θ_fs with θ_fs
//!   the runway's full-scale half-width, linear up to DDM 0.180; then 0.180 out to ±10° and
//!   0.155 from ±10° to ±35° (the clearance signal, 3.1.3.7.4). Coverage (3.1.3.3.1): ±10° to
//!   25 NM, ±35° to 17 NM, up to 7° above the antenna's horizontal; outside, the flag drops.
//! - **Glideslope**: elevation ε of the aircraft above the glideslope antenna; deviation
//!   ε − θ_gp (positive above the path). DDM = 0.0875 at ±0.12·θ_gp (3.1.5.6.2), linear, held at
//!   0.22 beyond (the fly-up/fly-down guarantee of 3.1.5.6.5, applied on both sides). Coverage
//!   (3.1.5.3.1): ±8° in azimuth about the centre line, to 10 NM, 0.45·θ_gp … 1.75·θ_gp in
//!   elevation; outside, the flag drops. The false glide paths a real null-reference array
//!   radiates above 1.75·θ_gp are **not** modelled: there the flag is down.
//! - **Receiver**: 150 µA full scale ↔ DDM 0.155 (localizer) and 0.175 (glideslope); the
//!   deviation indicator has **2 dots each side** at full scale (1 dot = 75 µA, the EFIS
//!   convention): localizer 1 dot = θ_fs/2, glideslope 1 dot = 0.12·θ_gp (0.36° at 3°).
//! - **Beam bends** ([`Bends`]): a seeded sum of three sinusoids of the distance along the
//!   approach, in DDM, added where the signal is valid. ICAO's Category I limits (95 %): course
//!   bends 0.031 DDM out to point A (3.1.3.4.1), path bends 0.035 DDM (3.1.5.4.1).
//!
//! A reading with its flag down has DDM, current and dots 0 (the needle centred, the flag in
//! view); its geometric angles are still given, for plots.

use super::stations::Runway;
use crate::math::Vec3;
use crate::random::Rng;
use crate::Scalar;

/// One nautical mile (m).
pub const NM: f64 = 1852.0;
/// Localizer DDM at full scale.
pub const LOC_DDM_FULL_SCALE: f64 = 0.155;
/// Localizer DDM where the linear sector ends.
pub const LOC_DDM_LINEAR_END: f64 = 0.180;
/// Glideslope DDM at full scale (2 × 0.0875).
pub const GS_DDM_FULL_SCALE: f64 = 0.175;
/// Glideslope DDM held beyond the linear sector.
pub const GS_DDM_LIMIT: f64 = 0.22;
/// Glideslope angular displacement at DDM 0.0875, as a fraction of θ_gp.
pub const GS_HALF_SCALE_FRACTION: f64 = 0.12;
/// Receiver current at full scale (µA).
pub const FULL_SCALE_UA: f64 = 150.0;
/// Dots at full scale, each side.
pub const DOTS_FULL_SCALE: f64 = 2.0;

/// Beam bends of an ILS: `amplitude` × Σₖ wₖ sin(2π x/λₖ + φₖ), with x the distance to the
/// threshold along the approach and weights 0.5, 0.3, 0.2 (so the bend never exceeds its
/// amplitude), wavelengths and phases drawn from a seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bends<S> {
    /// Localizer bend amplitude (DDM).
    pub loc_ddm: S,
    /// Glideslope bend amplitude (DDM).
    pub gs_ddm: S,
    /// Wavelengths along the approach (m).
    pub wavelength: [S; 3],
    /// Phases of the localizer's components (rad).
    pub loc_phase: [S; 3],
    /// Phases of the glideslope's components (rad).
    pub gs_phase: [S; 3],
}

const BEND_WEIGHTS: [f64; 3] = [0.5, 0.3, 0.2];

impl<S: Scalar> Bends<S> {
    /// No bends.
    pub fn none() -> Self {
        Self {
            loc_ddm: S::ZERO,
            gs_ddm: S::ZERO,
            wavelength: [S::ONE; 3],
            loc_phase: [S::ZERO; 3],
            gs_phase: [S::ZERO; 3],
        }
    }

    /// Bends of the given amplitudes (DDM; negative or non-finite taken as 0), wavelengths
    /// drawn uniformly in 300 … 3000 m and phases in 0 … 2π from `seed`.
    pub fn seeded(seed: u64, loc_ddm: S, gs_ddm: S) -> Self {
        let mut rng = Rng::new(seed);
        let tau = 2.0 * core::f64::consts::PI;
        let ok = |a: S| {
            if a.is_finite() && a > S::ZERO {
                a.min(S::c(0.1))
            } else {
                S::ZERO
            }
        };
        Self {
            loc_ddm: ok(loc_ddm),
            gs_ddm: ok(gs_ddm),
            wavelength: core::array::from_fn(|_| S::c(rng.uniform_in(300.0, 3000.0))),
            loc_phase: core::array::from_fn(|_| S::c(rng.uniform() * tau)),
            gs_phase: core::array::from_fn(|_| S::c(rng.uniform() * tau)),
        }
    }

    fn at(amplitude: S, wavelength: &[S; 3], phase: &[S; 3], x: S) -> S {
        if amplitude == S::ZERO {
            return S::ZERO;
        }
        let tau = S::c(2.0) * S::PI;
        let mut sum = S::ZERO;
        for k in 0..3 {
            sum += S::c(BEND_WEIGHTS[k]) * (tau * x / wavelength[k] + phase[k]).sin();
        }
        amplitude * sum
    }

    /// The localizer bend (DDM) at distance `x` (m) along the approach.
    pub fn loc_at(&self, x: S) -> S {
        Self::at(self.loc_ddm, &self.wavelength, &self.loc_phase, x)
    }

    /// The glideslope bend (DDM) at distance `x` (m) along the approach.
    pub fn gs_at(&self, x: S) -> S {
        Self::at(self.gs_ddm, &self.wavelength, &self.gs_phase, x)
    }
}

/// What the ILS receiver reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IlsReading<S> {
    /// Localizer azimuth off the course line, seen from the localizer antenna (rad, positive
    /// right of the course).
    pub loc_angle: S,
    /// Localizer DDM (positive right: the 150 Hz tone predominates).
    pub loc_ddm: S,
    /// Localizer deviation current (µA, positive right).
    pub loc_ua: S,
    /// Localizer deviation in dots (2 at full scale, positive right).
    pub loc_dots: S,
    /// Localizer signal valid (inside its coverage).
    pub loc_valid: bool,
    /// Glideslope deviation ε − θ_gp (rad, positive above the path).
    pub gs_angle: S,
    /// Glideslope DDM (positive above: the 90 Hz tone predominates).
    pub gs_ddm: S,
    /// Glideslope deviation current (µA, positive above).
    pub gs_ua: S,
    /// Glideslope deviation in dots (2 at full scale, positive above).
    pub gs_dots: S,
    /// Glideslope signal valid.
    pub gs_valid: bool,
    /// Distance from the centre line (m, positive right).
    pub loc_offset: S,
    /// Height above the nominal glide path (m).
    pub gs_offset: S,
    /// Horizontal distance to the glideslope antenna (m).
    pub gs_distance: S,
    /// Height above the glideslope antenna (m).
    pub gs_height: S,
    /// Distance to the threshold along the approach (m, positive before it).
    pub threshold_distance: S,
    /// Height above the threshold (m).
    pub threshold_height: S,
}

impl<S: Scalar> IlsReading<S> {
    /// No ILS tuned: every value 0, both flags down.
    pub fn invalid() -> Self {
        Self {
            loc_angle: S::ZERO,
            loc_ddm: S::ZERO,
            loc_ua: S::ZERO,
            loc_dots: S::ZERO,
            loc_valid: false,
            gs_angle: S::ZERO,
            gs_ddm: S::ZERO,
            gs_ua: S::ZERO,
            gs_dots: S::ZERO,
            gs_valid: false,
            loc_offset: S::ZERO,
            gs_offset: S::ZERO,
            gs_distance: S::ZERO,
            gs_height: S::ZERO,
            threshold_distance: S::ZERO,
            threshold_height: S::ZERO,
        }
    }
}

/// The localizer DDM (positive right) at azimuth `theta` off the course (rad), for a
/// full-scale half-width `theta_fs`: linear to 0.180, then 0.180 out to 10°, 0.155 beyond.
pub fn localizer_ddm<S: Scalar>(theta: S, theta_fs: S) -> S {
    let lin = S::c(LOC_DDM_FULL_SCALE) * theta / theta_fs;
    let a = theta.abs();
    let sign = theta.signum0();
    if lin.abs() <= S::c(LOC_DDM_LINEAR_END) {
        lin
    } else if a <= S::c(10f64.to_radians()) {
        sign * S::c(LOC_DDM_LINEAR_END)
    } else {
        sign * S::c(LOC_DDM_FULL_SCALE)
    }
}

/// The glideslope DDM (positive above) at `dev` = ε − θ_gp (rad) for glide path `gp`: linear,
/// 0.0875 at 0.12·θ_gp, held at ±0.22.
pub fn glideslope_ddm<S: Scalar>(dev: S, gp: S) -> S {
    let k = S::c(GS_DDM_FULL_SCALE / 2.0) / (S::c(GS_HALF_SCALE_FRACTION) * gp);
    (k * dev).clamp_to(-S::c(GS_DDM_LIMIT), S::c(GS_DDM_LIMIT))
}

/// The ILS of runway `rw` at position `pos` (north, east, altitude, m), with beam bends.
pub fn ils<S: Scalar>(rw: &Runway<S>, pos: Vec3<S>, bends: &Bends<S>) -> IlsReading<S> {
    if !pos.is_finite() {
        return IlsReading::invalid();
    }
    let (s, c) = rw.heading.sin_cos();
    // Along the runway heading and to its right, relative to a point p.
    let axes = |p: Vec3<S>| {
        let d = pos - p;
        (d.x * c + d.y * s, -d.x * s + d.y * c, d.z)
    };
    let (a_thr, _, h_thr) = axes(rw.threshold);
    let x_app = -a_thr;
    let mut r = IlsReading::invalid();
    r.threshold_distance = x_app;
    r.threshold_height = h_thr;

    // Localizer.
    let (a_loc, l_loc, h_loc) = axes(rw.localizer);
    let r_loc = (a_loc.sq() + l_loc.sq()).sqrt();
    let az = l_loc.atan2(-a_loc);
    r.loc_angle = az;
    r.loc_offset = l_loc;
    let ten = S::c(10f64.to_radians());
    let in_range = (az.abs() <= ten && r_loc <= S::c(25.0 * NM))
        || (az.abs() <= S::c(35f64.to_radians()) && r_loc <= S::c(17.0 * NM));
    let below_ceiling = h_loc.atan2(r_loc) <= S::c(7f64.to_radians());
    r.loc_valid = in_range && below_ceiling && rw.course_half_width > S::ZERO;
    if r.loc_valid {
        let mut ddm = localizer_ddm(az, rw.course_half_width);
        ddm += bends.loc_at(x_app);
        r.loc_ddm = ddm;
        r.loc_ua = ddm * S::c(FULL_SCALE_UA / LOC_DDM_FULL_SCALE);
        r.loc_dots = ddm * S::c(DOTS_FULL_SCALE / LOC_DDM_FULL_SCALE);
    }

    // Glideslope.
    let (a_gs, l_gs, h_gs) = axes(rw.glideslope);
    let r_gs = (a_gs.sq() + l_gs.sq()).sqrt();
    let eps = h_gs.atan2(r_gs);
    let gp = rw.glide_path;
    r.gs_angle = eps - gp;
    r.gs_offset = h_gs - r_gs * gp.tan();
    r.gs_distance = r_gs;
    r.gs_height = h_gs;
    let az_gs = l_gs.atan2(-a_gs);
    r.gs_valid = a_gs < S::ZERO
        && az_gs.abs() <= S::c(8f64.to_radians())
        && r_gs <= S::c(10.0 * NM)
        && eps >= S::c(0.45) * gp
        && eps <= S::c(1.75) * gp;
    if r.gs_valid {
        let ddm = (glideslope_ddm(eps - gp, gp) + bends.gs_at(x_app)).clamp_to(-S::c(GS_DDM_LIMIT), S::c(GS_DDM_LIMIT));
        r.gs_ddm = ddm;
        r.gs_ua = ddm * S::c(FULL_SCALE_UA / GS_DDM_FULL_SCALE);
        r.gs_dots = ddm * S::c(DOTS_FULL_SCALE / GS_DDM_FULL_SCALE);
    }
    r
}
