//! The flight computer's portable logic: an autopilot after FDC's APILOT1 in f32, built from the
//! core's control blocks. It takes sensor frames and gives actuator commands; the hardware edge
//! (UART, timers) stays in the firmware, so the same logic runs on the Cortex-M4F and as a host
//! process (software in the loop).
//!
//! Modes (APILOT1's basic modes):
//! - longitudinal: pitch-attitude hold, altitude hold, altitude select (the altitude reference
//!   moves toward the selected altitude at a limited climb rate and is then held);
//! - lateral: roll-attitude hold, heading hold, heading select (the heading reference turns
//!   toward the selected heading at a limited rate).
//!
//! Control laws (angles in rad; positive δe pitches down, positive δa rolls left, positive δr
//! yaws left, as the Beaver's data define them):
//! - θ_cmd = θ_trim + PID_h(h_ref − h) (limited), in altitude modes; θ_ref in pitch hold;
//! - δe = δe_trim + PI_θ(θ − θ_cmd) + K_q q;
//! - φ_cmd = K_ψ wrap(ψ_ref − ψ) (limited) in heading modes; φ_ref in roll hold;
//! - δa = δa_trim + PI_φ(φ − φ_cmd) + K_p p;
//! - δr = δr_trim + K_r r + K_ari (δa − δa_trim) (yaw damper and aileron-rudder interconnect);
//! - autothrottle: power = power_trim + PI_V(V_ref − V), V_ref the airspeed at engagement,
//!   limited to the power control's range (so climbs and descents keep their speed);
//! - the configuration controls hold their trim values.
//!
//! Above these, the approach coupler ([`approach`], APILOT2 and APILOT3) gives the bank and
//! pitch-attitude commands in its ILS and VOR-NAV modes; [`modes`] packs the active modes into
//! the word the link's status frames carry.

pub mod approach;
pub mod modes;
pub mod session;

pub use approach::{Coupler, CouplerGains, IlsChart, VorChart};
pub use modes::{Lateral, ModeWord, Vertical};
pub use session::{FcSession, Reply};

use crate::control::{Block, Pid, RateLimit};
use crate::link::{ActuatorFrame, SensorFrame, MAX_ACTUATORS};
use crate::Scalar;

/// Longitudinal mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PitchMode {
    /// Hold this pitch attitude (rad).
    PitchHold(f32),
    /// Hold the altitude the mode was engaged at.
    AltitudeHold,
    /// Climb or descend to this altitude (m), then hold it.
    AltitudeSelect(f32),
}

/// Lateral mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RollMode {
    /// Hold this roll attitude (rad).
    RollHold(f32),
    /// Hold the heading the mode was engaged at.
    HeadingHold,
    /// Turn to this heading (rad), then hold it.
    HeadingSelect(f32),
}

/// Gains and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Altitude loop PID (rad/m, rad/(m s), rad s/m).
    pub h: (f32, f32, f32),
    /// Pitch loop PI (rad of δe per rad, per rad·s).
    pub theta: (f32, f32),
    /// Pitch-rate damping (rad of δe per rad/s).
    pub q: f32,
    /// Heading gain (rad of φ per rad of heading error).
    pub psi: f32,
    /// Roll loop PI.
    pub phi: (f32, f32),
    /// Roll-rate damping.
    pub p: f32,
    /// Yaw damper.
    pub r: f32,
    /// Aileron-to-rudder interconnect (rad of δr per rad of δa from trim), against adverse yaw.
    pub ari: f32,
    /// Largest pitch-attitude command relative to trim (rad).
    pub theta_limit: f32,
    /// Largest bank command (rad).
    pub phi_limit: f32,
    /// Climb rate of altitude select (m/s).
    pub climb_rate: f32,
    /// Turn rate of heading select (rad/s).
    pub turn_rate: f32,
    /// Autothrottle PI (power units per m/s, per m).
    pub v: (f32, f32),
    /// The power channel, its lower and upper limit; `None`: no autothrottle.
    pub power: Option<(usize, f32, f32)>,
}

impl Default for Gains {
    /// Gains for the Beaver at 35–55 m/s.
    fn default() -> Self {
        Self {
            h: (0.008, 0.0008, 0.004),
            theta: (1.6, 0.25),
            q: 0.48,
            psi: 1.0,
            phi: (0.6, 0.05),
            p: 0.06,
            r: 0.5,
            ari: 0.5,
            theta_limit: 0.17,
            phi_limit: 0.35,
            climb_rate: 1.0,
            turn_rate: 0.05,
            v: (1.0, 0.1),
            power: Some((5, 10.0, 30.0)),
        }
    }
}

/// Wraps an angle to (−π, π].
pub(crate) fn wrap(a: f32) -> f32 {
    let two_pi = 2.0 * core::f32::consts::PI;
    let mut x = libm::fmodf(a, two_pi);
    if x > core::f32::consts::PI {
        x -= two_pi;
    } else if x <= -core::f32::consts::PI {
        x += two_pi;
    }
    x
}

/// The most a sensor sample's fields may be, by magnitude (beyond: refused): specific force
/// (m/s², 100 g), rates (rad/s), pressures (Pa), altitudes (m), speeds (m/s), unwrapped angles
/// φ and ψ (rad), position (m).
mod bound {
    pub const SPECIFIC_FORCE: f32 = 1000.0;
    pub const RATE: f32 = 50.0;
    pub const PRESSURE: f32 = 2.0e5;
    pub const ALTITUDE_MIN: f32 = -2000.0;
    pub const ALTITUDE_MAX: f32 = 100_000.0;
    pub const SPEED: f32 = 1000.0;
    pub const UNWRAPPED_ANGLE: f32 = 1.0e4;
    pub const POSITION: f32 = 1.0e8;
    /// Navigation deviations (dots).
    pub const DOTS: f32 = 100.0;
    /// Trim command values (any unit): a sane bound.
    pub const TRIM_VALUE: f32 = 1.0e6;
}

fn within(v: f32, lo: f32, hi: f32) -> bool {
    // False for NaN.
    v >= lo && v <= hi
}

fn all_within(v: &[f32], m: f32) -> bool {
    v.iter().all(|&x| within(x, -m, m))
}

/// Whether every field of a sensor sample is finite and physically possible (see `bound`):
/// a sample that is not must not reach the control laws.
pub fn plausible(s: &SensorFrame) -> bool {
    use core::f32::consts::{FRAC_PI_2, PI};
    let [phi, theta, psi] = s.attitude;
    all_within(&s.specific_force, bound::SPECIFIC_FORCE)
        && all_within(&s.rates, bound::RATE)
        && within(s.static_pressure, 0.0, bound::PRESSURE)
        && within(s.impact_pressure, -bound::PRESSURE, bound::PRESSURE)
        && within(s.baro_altitude, bound::ALTITUDE_MIN, bound::ALTITUDE_MAX)
        && within(s.ias, -bound::SPEED, bound::SPEED)
        && within(s.tas, 0.0, bound::SPEED)
        && all_within(&[s.alpha, s.beta], PI)
        && within(theta, -FRAC_PI_2 - 1e-3, FRAC_PI_2 + 1e-3)
        && all_within(&[phi, psi], bound::UNWRAPPED_ANGLE)
        && all_within(&s.position[..2], bound::POSITION)
        && within(s.position[2], bound::ALTITUDE_MIN, bound::ALTITUDE_MAX)
        && all_within(&s.velocity, bound::SPEED)
        && all_within(&[s.nav.loc_dots, s.nav.gs_dots], bound::DOTS)
        && within(s.nav.vor_radial, -bound::UNWRAPPED_ANGLE, bound::UNWRAPPED_ANGLE)
        && within(s.nav.dme, 0.0, bound::POSITION)
}

/// Whether a longitudinal mode's value is usable: an altitude within the altitude bounds, a
/// pitch attitude within ±90°.
pub fn pitch_mode_ok(m: PitchMode) -> bool {
    match m {
        PitchMode::PitchHold(t) => within(t, -core::f32::consts::FRAC_PI_2, core::f32::consts::FRAC_PI_2),
        PitchMode::AltitudeHold => true,
        PitchMode::AltitudeSelect(h) => within(h, bound::ALTITUDE_MIN, bound::ALTITUDE_MAX),
    }
}

/// Whether a lateral mode's value is usable: a roll attitude within ±90°, a finite heading.
pub fn roll_mode_ok(m: RollMode) -> bool {
    match m {
        RollMode::RollHold(f) => within(f, -core::f32::consts::FRAC_PI_2, core::f32::consts::FRAC_PI_2),
        RollMode::HeadingHold => true,
        RollMode::HeadingSelect(p) => within(p, -bound::UNWRAPPED_ANGLE, bound::UNWRAPPED_ANGLE),
    }
}

/// The autopilot. Control indices follow the Beaver: δe, δa, δr, δf, n, pz.
#[derive(Clone, Copy, Debug)]
pub struct Autopilot {
    /// Trim commands (all channels).
    pub trim: [f32; MAX_ACTUATORS],
    /// Number of channels.
    pub channels: u8,
    /// Trim pitch attitude (rad).
    pub theta_trim: f32,
    /// Longitudinal mode.
    pub pitch_mode: PitchMode,
    /// Lateral mode.
    pub roll_mode: RollMode,
    gains: Gains,
    dt: f32,
    h_pid: Pid<f32>,
    theta_pi: Pid<f32>,
    phi_pi: Pid<f32>,
    v_pi: Pid<f32>,
    v_hold: f32,
    h_ref: Option<RateLimit<f32>>,
    psi_ref: f32,
    h_hold: f32,
    psi_hold: f32,
    engaged: bool,
    /// The last commands given (the trim before the first sample): held when a sample is
    /// refused.
    last: [f32; MAX_ACTUATORS],
    /// Sensor samples refused (not [`plausible`]): each answered with the last commands, no
    /// state touched.
    pub rejected: u32,
    /// The approach coupler (APILOT2, APILOT3).
    pub coupler: Coupler,
}

impl Autopilot {
    /// An autopilot running every `dt` seconds, around trim commands `trim` (first `channels`
    /// used) and trim pitch attitude `theta_trim`; starts in altitude hold and heading hold.
    /// `None` for a trim that cannot be flown: a value not finite or beyond any control's range,
    /// a pitch attitude beyond ±90°, the power channel's trim outside the autothrottle's limits,
    /// fewer channels than the laws drive.
    pub fn new(dt: f32, trim: &[f32], theta_trim: f32, gains: Gains) -> Option<Self> {
        let n = trim.len().min(MAX_ACTUATORS);
        let half_pi = core::f32::consts::FRAC_PI_2;
        if n < 3 || !all_within(&trim[..n], bound::TRIM_VALUE) || !within(theta_trim, -half_pi, half_pi) {
            return None;
        }
        if let Some((c, lo, hi)) = gains.power {
            if c >= n || !within(trim[c], lo, hi) {
                return None;
            }
        }
        let mut t = [0.0; MAX_ACTUATORS];
        t[..n].copy_from_slice(&trim[..n]);
        let (kp, ki, kd) = gains.h;
        let h_pid = Pid::new(kp, ki, kd, 0.5, dt)
            .ok()?
            .with_limits(-gains.theta_limit, gains.theta_limit)
            .ok()?;
        let theta_pi = Pid::new(gains.theta.0, gains.theta.1, 0.0, 0.05, dt).ok()?;
        let phi_pi = Pid::new(gains.phi.0, gains.phi.1, 0.0, 0.05, dt).ok()?;
        let v_pi = match gains.power {
            Some((c, lo, hi)) => {
                let base = t.get(c).copied().unwrap_or(0.0);
                Pid::new(gains.v.0, gains.v.1, 0.0, 0.05, dt)
                    .ok()?
                    .with_limits(lo - base, hi - base)
                    .ok()?
            }
            None => Pid::new(0.0, 0.0, 0.0, 0.05, dt).ok()?,
        };
        Some(Self {
            trim: t,
            channels: n as u8,
            theta_trim,
            pitch_mode: PitchMode::AltitudeHold,
            roll_mode: RollMode::HeadingHold,
            gains,
            dt,
            h_pid,
            theta_pi,
            phi_pi,
            v_pi,
            v_hold: 0.0,
            h_ref: None,
            psi_ref: 0.0,
            h_hold: 0.0,
            psi_hold: 0.0,
            engaged: false,
            last: t,
            rejected: 0,
            coupler: Coupler::new(dt, CouplerGains::default()),
        })
    }

    /// Selects a longitudinal mode; altitude hold holds the altitude of the next sample. False
    /// (and the mode unchanged) for a value that is not usable ([`pitch_mode_ok`]).
    pub fn set_pitch_mode(&mut self, m: PitchMode) -> bool {
        if !pitch_mode_ok(m) {
            return false;
        }
        if matches!(m, PitchMode::AltitudeHold) {
            self.engaged = false;
        }
        self.pitch_mode = m;
        self.coupler.cancel_vertical();
        true
    }

    /// Selects a lateral mode; heading hold holds the heading of the next sample. False (and the
    /// mode unchanged) for a value that is not usable ([`roll_mode_ok`]).
    pub fn set_roll_mode(&mut self, m: RollMode) -> bool {
        if !roll_mode_ok(m) {
            return false;
        }
        if matches!(m, RollMode::HeadingHold) {
            self.engaged = false;
        }
        self.roll_mode = m;
        self.coupler.cancel_lateral();
        true
    }

    /// Arms the ILS approach (APILOT2): LOC and G/S, captured by the criteria of [`approach`].
    pub fn arm_ils(&mut self, chart: IlsChart) {
        self.coupler.arm_ils(chart);
    }

    /// Arms VOR-NAV (APILOT3) on a leg.
    pub fn arm_vor(&mut self, chart: VorChart) {
        self.coupler.arm_vor(chart);
    }

    /// The active modes.
    pub fn modes(&self) -> ModeWord {
        let lateral = self.coupler.lateral.unwrap_or(match self.roll_mode {
            RollMode::RollHold(_) => Lateral::RollHold,
            RollMode::HeadingHold => Lateral::HeadingHold,
            RollMode::HeadingSelect(_) => Lateral::HeadingSelect,
        });
        let vertical = match (self.coupler.vertical, self.pitch_mode) {
            (Some(v @ (Vertical::GsCapture | Vertical::GsTrack)), _) => v,
            // Armed: the basic mode flies, and the word shows the arming.
            (Some(Vertical::GsArmed), _) => Vertical::GsArmed,
            (_, PitchMode::PitchHold(_)) => Vertical::PitchHold,
            (_, PitchMode::AltitudeHold) => Vertical::AltitudeHold,
            (_, PitchMode::AltitudeSelect(_)) => Vertical::AltitudeSelect,
        };
        ModeWord {
            lateral,
            vertical,
            transitions: self.coupler.transitions,
            decision_height: self.coupler.decision_height,
            signal_lost: self.coupler.signal_lost,
        }
    }

    /// One sample: the commands for sensor frame `s` answering simulation step `step`. A sample
    /// that is not [`plausible`] is refused: counted in [`Autopilot::rejected`], answered with the
    /// last commands, and no filter, integrator or reference touched.
    pub fn step(&mut self, s: &SensorFrame, step: u64) -> ActuatorFrame {
        if !plausible(s) {
            self.rejected = self.rejected.wrapping_add(1);
            return ActuatorFrame {
                echo_step: step,
                count: self.channels,
                commands: self.last,
            };
        }
        let g = self.gains;
        let (h, psi) = (s.baro_altitude, s.attitude[2]);
        let [phi, theta, _] = s.attitude;
        let [p, q, r] = s.rates;
        if !self.engaged {
            self.h_hold = h;
            self.psi_hold = psi;
            if self.v_hold == 0.0 {
                self.v_hold = s.tas;
            }
            self.engaged = true;
            let mut rl = RateLimit::new(g.climb_rate, self.dt).ok();
            if let Some(rl) = rl.as_mut() {
                rl.reset(h);
            }
            self.h_ref = rl;
            self.psi_ref = psi;
        }
        // The approach coupler; a reverted mode holds the values of this moment.
        let guidance = self.coupler.step(s, self.theta_trim, g.phi_limit, g.theta_limit);
        if guidance.revert_lateral {
            self.roll_mode = RollMode::HeadingHold;
            self.psi_hold = psi;
            self.psi_ref = psi;
        }
        if guidance.revert_vertical {
            self.pitch_mode = PitchMode::AltitudeHold;
            self.h_hold = h;
            if let Some(rl) = self.h_ref.as_mut() {
                rl.reset(h);
            }
            self.h_pid.reset(0.0);
        }
        // Longitudinal.
        let basic_theta_cmd = match self.pitch_mode {
            PitchMode::PitchHold(t) => t,
            PitchMode::AltitudeHold | PitchMode::AltitudeSelect(_) => {
                let target = match self.pitch_mode {
                    PitchMode::AltitudeSelect(t) => t,
                    _ => self.h_hold,
                };
                let href = match self.h_ref.as_mut() {
                    Some(rl) => rl.step(target),
                    None => target,
                };
                self.theta_trim + self.h_pid.step(href - h)
            }
        };
        let theta_cmd = guidance.theta_cmd.unwrap_or(basic_theta_cmd);
        let de = self.trim[0] + self.theta_pi.step(theta - theta_cmd) + g.q * q;
        // Lateral.
        let basic_phi_cmd = match self.roll_mode {
            RollMode::RollHold(f) => f,
            RollMode::HeadingHold | RollMode::HeadingSelect(_) => {
                let target = match self.roll_mode {
                    RollMode::HeadingSelect(t) => t,
                    _ => self.psi_hold,
                };
                let step_max = g.turn_rate * self.dt;
                self.psi_ref = wrap(self.psi_ref + wrap(target - self.psi_ref).clamp_to(-step_max, step_max));
                (g.psi * wrap(self.psi_ref - psi)).clamp_to(-g.phi_limit, g.phi_limit)
            }
        };
        let phi_cmd = guidance.phi_cmd.unwrap_or(basic_phi_cmd);
        let da = self.trim[1] + self.phi_pi.step(phi - phi_cmd) + g.p * p;
        let dr = self.trim[2] + g.r * r + g.ari * (da - self.trim[1]);
        let mut commands = self.trim;
        commands[0] = de;
        commands[1] = da;
        commands[2] = dr;
        if let Some((c, _, _)) = g.power {
            if let Some(slot) = commands.get_mut(c) {
                *slot = self.trim[c.min(MAX_ACTUATORS - 1)] + self.v_pi.step(self.v_hold - s.tas);
            }
        }
        self.last = commands;
        ActuatorFrame {
            echo_step: step,
            count: self.channels,
            commands,
        }
    }
}

/// A sensor frame from the simulator's observation outputs.
pub fn sensor_frame<S: crate::Scalar>(o: &crate::outputs::Outputs<S>) -> SensorFrame {
    use crate::outputs::SignalId as Id;
    let g = |id: Id| o.get(id).to_f64() as f32;
    SensorFrame {
        specific_force: [g(Id::FxS), g(Id::FyS), g(Id::FzS)],
        rates: [g(Id::P), g(Id::Q), g(Id::R)],
        static_pressure: g(Id::StaticPressure),
        impact_pressure: g(Id::Qc),
        baro_altitude: g(Id::HSensor),
        ias: g(Id::Vias),
        tas: g(Id::V),
        alpha: g(Id::AlphaVane),
        beta: g(Id::BetaVane),
        attitude: [g(Id::Phi), g(Id::Theta), g(Id::Psi)],
        position: [g(Id::Xe), g(Id::Ye), g(Id::H)],
        velocity: [g(Id::XeDot), g(Id::YeDot), -g(Id::HDot)],
        nav: nav_sample(o),
    }
}

/// The radio-navigation part of a sensor frame from the observation outputs (the tuned
/// receivers of `crate::nav`).
pub fn nav_sample<S: crate::Scalar>(o: &crate::outputs::Outputs<S>) -> crate::link::NavSample {
    use crate::link::nav_flags;
    use crate::outputs::SignalId as Id;
    let g = |id: Id| o.get(id).to_f64() as f32;
    let on = |id: Id, bit: u8| if o.get(id).to_f64() > 0.5 { bit } else { 0 };
    crate::link::NavSample {
        loc_dots: g(Id::LocDots),
        gs_dots: g(Id::GsDots),
        vor_radial: g(Id::VorRadial),
        dme: g(Id::DmeRange),
        flags: on(Id::LocValid, nav_flags::LOC)
            | on(Id::GsValid, nav_flags::GS)
            | on(Id::VorValid, nav_flags::VOR)
            | on(Id::DmeValid, nav_flags::DME),
    }
}
