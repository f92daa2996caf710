//! The approach autopilots after FDC's APILOT2 (ILS: localizer and glideslope coupling) and
//! APILOT3 (VOR-NAV), in f32: mode logic and guidance laws that sit above the basic
//! attitude loops of [`super::Autopilot`] and give them a bank and a pitch-attitude command.
//!
//! Inputs: the receivers' readings in the sensor frame ([`crate::link::NavSample`]: localizer
//! and glideslope dots with their flags, the VOR radial, the DME range) and the chart data the
//! approach command carries ([`IlsChart`], [`VorChart`]); the GNSS ground velocity gives the
//! track χ = atan2(v_E, v_N) and the flight-path angle γ = atan2(−v_D, v_hor).
//!
//! Mode logic (criteria in dots of the 2-dot ILS scale, 5-dot VOR scale):
//! - **LOC**: armed by the approach command (the basic lateral mode flies on); **captured** when
//!   the localizer is valid and |dev| ≤ [`LOC_CAPTURE_DOTS`] (1.5 dots); **track** once
//!   |dev| ≤ 0.25 dot with the track within 5° of the course;
//! - **G/S**: armed with LOC; **captured** when LOC is captured, the glideslope valid and
//!   |dev| ≤ [`GS_CAPTURE_DOTS`] (0.4 dot; an approach from below reaches it first);
//!   **track** once |dev| ≤ 0.1 dot;
//! - **VOR-NAV**: armed by its command; **captured** when the VOR is valid and the needle is
//!   off its stop (|dev| < 10°); **track** once |dev| ≤ 1 dot (2°); **station passage** when the
//!   flag drops (cone of confusion) or TO turns FROM while tracking: the course is held without
//!   deviation feedback until the flag is back, FROM, for 5 s;
//! - a coupled mode whose flag stays down for [`SIGNAL_LOST_S`] reverts to heading hold (LOC,
//!   VOR track) or altitude hold (G/S) at the values of that moment, and says so in the mode
//!   word; the decision height is flagged when the height above the threshold (barometric
//!   altitude − threshold elevation) falls below it in G/S track. There is no flare: the laws
//!   fly the glide path on below the decision height (the model has no ground).
//!
//! Guidance laws:
//! - lateral displacement from the deviation and the distance: y = R·tan(dev), R the DME
//!   range plus the chart's DME-to-localizer distance (ILS) or the DME range (VOR-DME; 10 km
//!   without DME); track command χ_c = course − clamp(K_y·y, ±30°) (±45° VOR), bank command
//!   φ_c = K_χ·(χ_c − χ) limited to the autopilot's bank limit; in LOC track y is replaced by
//!   y + (1/T_i)∫y dt (T_i = 30 s), so that a steady bank leaves no offset;
//! - glide path: height above the path z = R_gs·tan(dev), R_gs the DME range plus the chart's
//!   DME-to-glideslope distance; γ_c = −θ_gp − K_z·z (limited to −θ_gp ± 3°), pitch command
//!   θ_c = θ_trim + γ_c + PI_γ(γ_c − γ); the autothrottle holds the speed.

use super::modes::{Lateral, Vertical};
use crate::control::{Block, Pid};
use crate::link::{nav_flags, SensorFrame};
use crate::nav::vor::{course_deviation, ToFrom};
use crate::Scalar;

/// Localizer capture: |deviation| at most this (dots).
pub const LOC_CAPTURE_DOTS: f32 = 1.5;
/// Localizer track: |deviation| at most this (dots).
pub const LOC_TRACK_DOTS: f32 = 0.25;
/// Glideslope capture: |deviation| at most this (dots).
pub const GS_CAPTURE_DOTS: f32 = 0.4;
/// Glideslope track: |deviation| at most this (dots).
pub const GS_TRACK_DOTS: f32 = 0.1;
/// VOR track: |deviation| at most this (rad, 2°).
pub const VOR_TRACK_RAD: f32 = 0.034_906_6;
/// A coupled mode whose flag stays down this long reverts to a basic hold (s).
pub const SIGNAL_LOST_S: f32 = 2.0;

/// The ILS approach's chart data, carried by the approach command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IlsChart {
    /// Localizer course (true, rad, 0 … 2π).
    pub course: f32,
    /// Localizer full-scale half-width (rad).
    pub half_width: f32,
    /// Distance from the DME to the localizer antenna along the course (m).
    pub dme_to_loc: f32,
    /// Glide-path angle (rad).
    pub glide_path: f32,
    /// Threshold elevation (m).
    pub threshold_elevation: f32,
    /// Decision height above the threshold (m).
    pub decision_height: f32,
    /// Distance from the DME to the glideslope antenna along the course (m).
    pub dme_to_gs: f32,
}

fn within(v: f32, lo: f32, hi: f32) -> bool {
    v >= lo && v <= hi
}

impl IlsChart {
    /// The chart from an approach command: `course` its value, `v` its values (half-width,
    /// DME-to-localizer, glide path, threshold elevation, decision height, DME-to-glideslope);
    /// `None` for a value missing, not finite or out of range (course 0 … 2π, half-width
    /// 0.5 … 6°, glide path 1 … 8°, decision height 0 … 1000 m, distances within 50 km).
    pub fn from_command(course: f32, v: &[f32]) -> Option<Self> {
        let [half_width, dme_to_loc, glide_path, threshold_elevation, decision_height, dme_to_gs] =
            <[f32; 6]>::try_from(v.get(..6)?).ok()?;
        let deg = core::f32::consts::PI / 180.0;
        let ok = within(course, 0.0, 2.0 * core::f32::consts::PI)
            && within(half_width, 0.5 * deg, 6.0 * deg)
            && within(dme_to_loc, -5.0e4, 5.0e4)
            && within(glide_path, 1.0 * deg, 8.0 * deg)
            && within(threshold_elevation, -2000.0, 1.0e4)
            && within(decision_height, 0.0, 1000.0)
            && within(dme_to_gs, -5.0e4, 5.0e4);
        ok.then_some(Self {
            course,
            half_width,
            dme_to_loc,
            glide_path,
            threshold_elevation,
            decision_height,
            dme_to_gs,
        })
    }

    /// The chart as command values (the inverse of [`IlsChart::from_command`]).
    pub fn values(&self) -> [f32; 6] {
        [
            self.half_width,
            self.dme_to_loc,
            self.glide_path,
            self.threshold_elevation,
            self.decision_height,
            self.dme_to_gs,
        ]
    }
}

/// The VOR-NAV leg: the selected course and the station's declination.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VorChart {
    /// Selected course (magnetic, rad, 0 … 2π).
    pub course: f32,
    /// Station declination (rad, east positive, ±π).
    pub declination: f32,
}

impl VorChart {
    /// The leg from a VOR-NAV command; `None` for values not finite or out of range.
    pub fn from_command(course: f32, v: &[f32]) -> Option<Self> {
        let declination = *v.first()?;
        let pi = core::f32::consts::PI;
        (within(course, 0.0, 2.0 * pi) && within(declination, -pi, pi)).then_some(Self { course, declination })
    }
}

/// Gains of the guidance laws (for the Beaver at 40–50 m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CouplerGains {
    /// Track command per metre of lateral displacement (rad/m).
    pub k_y: f32,
    /// Bank command per radian of track error.
    pub k_chi: f32,
    /// Integral time of the lateral displacement in LOC track (s; 0: none).
    pub t_iy: f32,
    /// Flight-path command per metre above the glide path (rad/m).
    pub k_z: f32,
    /// Flight-path PI (rad of pitch per rad, per rad·s).
    pub gamma: (f32, f32),
}

impl Default for CouplerGains {
    fn default() -> Self {
        Self {
            k_y: 0.0012,
            k_chi: 1.2,
            t_iy: 30.0,
            k_z: 0.0025,
            gamma: (1.0, 0.3),
        }
    }
}

/// What the coupler asks of the basic loops.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Guidance {
    /// Bank command (rad), when a lateral nav mode is coupled.
    pub phi_cmd: Option<f32>,
    /// Pitch-attitude command (rad), when the glideslope is coupled.
    pub theta_cmd: Option<f32>,
    /// The lateral mode reverted: engage heading hold.
    pub revert_lateral: bool,
    /// The vertical mode reverted: engage altitude hold.
    pub revert_vertical: bool,
}

/// The approach coupler's state.
#[derive(Clone, Copy, Debug)]
pub struct Coupler {
    /// Active lateral nav mode (`None`: the basic mode flies).
    pub lateral: Option<Lateral>,
    /// Active vertical nav mode.
    pub vertical: Option<Vertical>,
    /// Mode transitions so far.
    pub transitions: u8,
    /// Decision height reached.
    pub decision_height: bool,
    /// A signal was lost while coupled.
    pub signal_lost: bool,
    ils: Option<IlsChart>,
    vor: Option<VorChart>,
    gains: CouplerGains,
    dt: f32,
    gamma_pi: Option<Pid<f32>>,
    loc_lost: f32,
    y_int: f32,
    gs_lost: f32,
    vor_lost: f32,
    passage: f32,
    last_to_from: ToFrom,
}

fn wrap(a: f32) -> f32 {
    super::wrap(a)
}

impl Coupler {
    /// An idle coupler for an autopilot running every `dt` s.
    pub fn new(dt: f32, gains: CouplerGains) -> Self {
        Self {
            lateral: None,
            vertical: None,
            transitions: 0,
            decision_height: false,
            signal_lost: false,
            ils: None,
            vor: None,
            gains,
            dt,
            gamma_pi: None,
            loc_lost: 0.0,
            y_int: 0.0,
            gs_lost: 0.0,
            vor_lost: 0.0,
            passage: 0.0,
            last_to_from: ToFrom::Off,
        }
    }

    fn set_lateral(&mut self, m: Option<Lateral>) {
        if self.lateral != m {
            self.lateral = m;
            self.transitions = self.transitions.wrapping_add(1);
        }
    }

    fn set_vertical(&mut self, m: Option<Vertical>) {
        if self.vertical != m {
            self.vertical = m;
            self.transitions = self.transitions.wrapping_add(1);
        }
    }

    /// Arms the ILS approach (LOC and G/S) with its chart.
    pub fn arm_ils(&mut self, chart: IlsChart) {
        self.ils = Some(chart);
        self.vor = None;
        self.decision_height = false;
        self.loc_lost = 0.0;
        self.y_int = 0.0;
        self.gs_lost = 0.0;
        self.set_lateral(Some(Lateral::LocArmed));
        self.set_vertical(Some(Vertical::GsArmed));
    }

    /// Arms VOR-NAV on a leg.
    pub fn arm_vor(&mut self, chart: VorChart) {
        self.vor = Some(chart);
        self.ils = None;
        self.vor_lost = 0.0;
        self.passage = 0.0;
        self.last_to_from = ToFrom::Off;
        self.set_lateral(Some(Lateral::VorArmed));
        if matches!(self.vertical, Some(Vertical::GsArmed)) {
            self.set_vertical(None);
        }
    }

    /// Cancels the lateral nav mode (a basic lateral mode was selected).
    pub fn cancel_lateral(&mut self) {
        self.set_lateral(None);
        if self.vertical.is_some() && self.ils.is_some() {
            // The glideslope needs the localizer.
            self.set_vertical(None);
        }
    }

    /// Cancels the vertical nav mode (a basic vertical mode was selected).
    pub fn cancel_vertical(&mut self) {
        self.set_vertical(None);
    }

    /// One sample: the guidance for the basic loops.
    pub fn step(&mut self, s: &SensorFrame, theta_trim: f32, phi_limit: f32, theta_limit: f32) -> Guidance {
        let mut g = Guidance::default();
        let n = &s.nav;
        let [vn, ve, vd] = s.velocity;
        let vhor = libm::sqrtf(vn * vn + ve * ve);
        let chi = libm::atan2f(ve, vn);
        let gamma = libm::atan2f(-vd, vhor);
        let dme_ok = n.flags & nav_flags::DME != 0 && n.dme.is_finite();
        let k = self.gains;
        let dt = self.dt;
        let bank = |chi_cmd: f32| (k.k_chi * wrap(chi_cmd - chi)).clamp_to(-phi_limit, phi_limit);

        if let Some(c) = self.ils {
            let loc_ok = n.flags & nav_flags::LOC != 0 && n.loc_dots.is_finite();
            let gs_ok = n.flags & nav_flags::GS != 0 && n.gs_dots.is_finite();
            // Lateral.
            match self.lateral {
                Some(Lateral::LocArmed) if loc_ok && n.loc_dots.abs() <= LOC_CAPTURE_DOTS => {
                    self.set_lateral(Some(Lateral::LocCapture));
                }
                Some(Lateral::LocCapture) | Some(Lateral::LocTrack) => {
                    self.loc_lost = if loc_ok { 0.0 } else { self.loc_lost + dt };
                    if self.loc_lost >= SIGNAL_LOST_S {
                        self.signal_lost = true;
                        self.set_lateral(None);
                        g.revert_lateral = true;
                    }
                }
                _ => {}
            }
            if matches!(self.lateral, Some(Lateral::LocCapture) | Some(Lateral::LocTrack)) {
                let dev = n.loc_dots * c.half_width / 2.0;
                let r = if dme_ok { n.dme + c.dme_to_loc } else { 10_000.0 };
                let y = if loc_ok { r.max(100.0) * libm::tanf(dev) } else { 0.0 };
                let lim = 30.0f32.to_radians();
                // In track, an integral of the displacement removes the offset a steady bank
                // (propeller slipstream, crosswind) would leave; limited to 10° of track.
                if self.lateral == Some(Lateral::LocTrack) && k.t_iy > 0.0 {
                    let ilim = 10.0f32.to_radians() / k.k_y.max(1e-9);
                    self.y_int = (self.y_int + y * dt / k.t_iy).clamp_to(-ilim, ilim);
                }
                let chi_cmd = c.course - (k.k_y * (y + self.y_int)).clamp_to(-lim, lim);
                g.phi_cmd = Some(bank(chi_cmd));
                if self.lateral == Some(Lateral::LocCapture)
                    && loc_ok
                    && n.loc_dots.abs() <= LOC_TRACK_DOTS
                    && wrap(chi - c.course).abs() <= 5.0f32.to_radians()
                {
                    self.set_lateral(Some(Lateral::LocTrack));
                }
            }
            // Vertical.
            let loc_coupled = matches!(self.lateral, Some(Lateral::LocCapture) | Some(Lateral::LocTrack));
            match self.vertical {
                Some(Vertical::GsArmed) if loc_coupled && gs_ok && n.gs_dots.abs() <= GS_CAPTURE_DOTS => {
                    self.set_vertical(Some(Vertical::GsCapture));
                    let (kp, ki) = k.gamma;
                    self.gamma_pi = Pid::new(kp, ki, 0.0, 0.05, dt)
                        .ok()
                        .and_then(|p| p.with_limits(-theta_limit, theta_limit).ok());
                }
                Some(Vertical::GsCapture) | Some(Vertical::GsTrack) => {
                    self.gs_lost = if gs_ok { 0.0 } else { self.gs_lost + dt };
                    if self.gs_lost >= SIGNAL_LOST_S || !loc_coupled {
                        self.signal_lost |= self.gs_lost >= SIGNAL_LOST_S;
                        self.set_vertical(None);
                        g.revert_vertical = true;
                    }
                }
                _ => {}
            }
            if matches!(self.vertical, Some(Vertical::GsCapture) | Some(Vertical::GsTrack)) {
                let dev = n.gs_dots * 0.12 * c.glide_path;
                let r = if dme_ok { n.dme + c.dme_to_gs } else { 5_000.0 };
                let z = if gs_ok { r.max(50.0) * libm::tanf(dev) } else { 0.0 };
                let lim = 3.0f32.to_radians();
                let gamma_cmd = -c.glide_path - (k.k_z * z).clamp_to(-lim, lim);
                let pi = match self.gamma_pi.as_mut() {
                    Some(p) => p.step(gamma_cmd - gamma),
                    None => 0.0,
                };
                g.theta_cmd = Some(theta_trim + gamma_cmd + pi);
                if self.vertical == Some(Vertical::GsCapture) && gs_ok && n.gs_dots.abs() <= GS_TRACK_DOTS {
                    self.set_vertical(Some(Vertical::GsTrack));
                }
                if self.vertical == Some(Vertical::GsTrack)
                    && s.baro_altitude - c.threshold_elevation <= c.decision_height
                {
                    self.decision_height = true;
                }
            }
        }

        if let Some(c) = self.vor {
            let vor_ok = n.flags & nav_flags::VOR != 0 && n.vor_radial.is_finite();
            let course_true = c.course + c.declination;
            let (dev, to_from) = if vor_ok {
                course_deviation(n.vor_radial, c.course)
            } else {
                (0.0, ToFrom::Off)
            };
            match self.lateral {
                Some(Lateral::VorArmed) if vor_ok && dev.abs() < 10.0f32.to_radians() => {
                    self.set_lateral(Some(Lateral::VorCapture));
                }
                Some(Lateral::VorCapture) | Some(Lateral::VorTrack) => {
                    let passage = !vor_ok || (self.last_to_from == ToFrom::To && to_from == ToFrom::From);
                    if passage {
                        self.passage = 0.0;
                        self.set_lateral(Some(Lateral::VorPassage));
                    } else if self.lateral == Some(Lateral::VorCapture) && dev.abs() <= VOR_TRACK_RAD {
                        self.set_lateral(Some(Lateral::VorTrack));
                    }
                }
                Some(Lateral::VorPassage) => {
                    if vor_ok && to_from == ToFrom::From {
                        self.passage += dt;
                        self.vor_lost = 0.0;
                        if self.passage >= 5.0 {
                            self.set_lateral(Some(Lateral::VorTrack));
                        }
                    } else {
                        self.passage = 0.0;
                        self.vor_lost = if vor_ok { 0.0 } else { self.vor_lost + dt };
                        // Over the station the flag is down for a while; far from it, a lost
                        // signal ends the coupling.
                        let far = !dme_ok || n.dme > 5000.0;
                        if far && self.vor_lost >= SIGNAL_LOST_S {
                            self.signal_lost = true;
                            self.set_lateral(None);
                            g.revert_lateral = true;
                        }
                    }
                }
                _ => {}
            }
            if to_from != ToFrom::Off {
                self.last_to_from = to_from;
            }
            match self.lateral {
                Some(Lateral::VorCapture) | Some(Lateral::VorTrack) => {
                    let r = if dme_ok { n.dme } else { 10_000.0 };
                    let y = r * libm::sinf(dev);
                    let lim = 45.0f32.to_radians();
                    g.phi_cmd = Some(bank(course_true - (k.k_y * y).clamp_to(-lim, lim)));
                }
                Some(Lateral::VorPassage) => g.phi_cmd = Some(bank(course_true)),
                _ => {}
            }
        }
        g
    }
}
