//! Trim: steady flight conditions (FDC's ACTRIM, DASMAT's trim tool), with the flight-path
//! constraints of Stevens & Lewis.
//!
//! A trim fixes the condition (airspeed, altitude, heading, flight path, turn, pull-up or roll
//! rate) and the configuration (the controls the aircraft does not trim with: for the Beaver the
//! flaps and the engine speed), and solves for α, β (and φ in a turn), the trim controls
//! (elevator, aileron, rudder, and power or the flight-path angle) and any engine states, so that
//! the dynamic state derivatives V̇, α̇, β̇, ṗ, q̇, ṙ (and the engine states') vanish. The
//! kinematic constraints are met exactly by construction:
//!
//! - flight path: sin γ = a sin θ − b cos θ with a = cos α cos β,
//!   b = sin φ sin β + cos φ sin α cos β, solved for θ (Stevens & Lewis, rate-of-climb constraint);
//! - steady turn at rate Ω about the vertical: (p, q, r) = Ω (−sin θ, sin φ cos θ, cos φ cos θ);
//! - pull-up: (p, q, r) = (0, q, 0); roll about the stability axis: (p cos α, 0, p sin α), about
//!   the body axis: (p, 0, 0). Pull-up and roll are instantaneous (quasi-steady) conditions:
//!   gravity turns the flight path, so they stay steady only as long as the attitude allows.
//!
//! The fuel state of an aircraft that has one ([`crate::propulsion::FuelTank`]) is held, not
//! trimmed: it has no steady value (ṁ_f = −Σ fuel flows ≠ 0 in powered flight). The trim puts
//! it at [`TrimRequest::fuel`] (or the tank's initial fuel), computes the mass from it, and
//! leaves its derivative, the fuel flow, out of the residuals.
//!
//! A coordinated turn has no lateral specific force at the c.g. (the ball centred); a turn can
//! instead be flown at a given sideslip.
//!
//! The solver is Newton's method with a Levenberg–Marquardt fallback, on fixed-size matrices,
//! with a central-difference Jacobian.

mod kinematics;
mod solver;

pub use kinematics::{body_rates, pitch_for_flight_path};
pub use solver::{solve, SolveError, SolveStats, MAX_UNKNOWNS};

use crate::aero::Aerodynamics;
use crate::airdata::{tas_from_cas, tas_from_eas, tas_from_mach};
use crate::atmosphere::Atmosphere;
use crate::mass::MassModel;
use crate::model::state::{ALPHA, BETA, H, P, PHI, PSI, Q, R, RIGID_BODY_STATES, THETA, V};
use crate::model::{envelope_flags, Aircraft, ModelError};
use crate::propulsion::Propulsion;
use crate::wind::WindInput;
use crate::Scalar;
use core::fmt;

/// How the airspeed of a trim is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Airspeed<S> {
    /// True airspeed (m/s).
    Tas(S),
    /// Equivalent airspeed (m/s).
    Eas(S),
    /// Calibrated airspeed (m/s).
    Cas(S),
    /// Mach number (-).
    Mach(S),
}

/// The flight-path part of a trim: γ given (power free) or power given (γ free).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlightPath<S> {
    /// Flight-path angle γ (rad), positive climbing; the power control is solved for.
    Gamma(S),
    /// The power control's value (its own unit); γ is solved for.
    Power(S),
}

/// How a turn is specified.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Turn<S> {
    /// Turn rate ψ̇ (rad/s), positive to the right.
    Rate(S),
    /// Turn radius of the horizontal path (m), positive to the right.
    Radius(S),
    /// Bank angle φ (rad), positive right wing down: the turn rate is solved for, so that a
    /// coordinated turn asked at 30° flies at exactly φ = 30° (the rate g·tan φ / V is only the
    /// start of the solution: with sideslip, pitch and climb it differs).
    Bank(S),
}

/// The axis of a steady roll.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollAxis {
    /// About the stability x axis (the velocity vector's projection): p = pₛ cos α, r = pₛ sin α.
    Stability,
    /// About the body x axis.
    Body,
}

/// The kind of steady flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimKind<S> {
    /// Straight, wings-level flight (climbing, level or descending per the flight path).
    WingsLevel,
    /// Steady turn, coordinated (`sideslip: None`) or at a given sideslip β (rad).
    Turn {
        /// Turn rate or radius.
        turn: Turn<S>,
        /// `None`: coordinated (no lateral specific force); `Some(β)`: this sideslip.
        sideslip: Option<S>,
    },
    /// Steady pull-up at pitch rate q (rad/s), wings level.
    PullUp {
        /// Pitch rate (rad/s).
        q: S,
    },
    /// Steady roll at roll rate p (rad/s) about the given axis, at the instant φ = 0.
    Roll {
        /// Roll rate (rad/s).
        p: S,
        /// About which axis.
        axis: RollAxis,
    },
}

/// A trim request.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrimRequest<S, const M: usize> {
    /// Airspeed.
    pub airspeed: Airspeed<S>,
    /// Altitude H (m).
    pub altitude: S,
    /// Heading ψ (rad).
    pub heading: S,
    /// γ given or power given.
    pub flight_path: FlightPath<S>,
    /// The kind of steady flight.
    pub kind: TrimKind<S>,
    /// All control inputs: the fixed ones at their values (e.g. flaps, engine speed), the trimmed
    /// ones at their initial guesses.
    pub controls: [S; M],
    /// Convergence: every residual below this (f64: 1e-10 or less; f32: about 1e-4).
    pub tolerance: S,
    /// Most Newton/LM iterations.
    pub max_iterations: usize,
    /// Allow a trim outside the aircraft's data envelope (it is still flagged in the result).
    pub allow_outside_envelope: bool,
    /// The fuel on board (kg) for an aircraft with a fuel state, held during the trim; `None`:
    /// the tank's initial fuel. Must be `None` for an aircraft without one.
    pub fuel: Option<S>,
}

impl<S: Scalar, const M: usize> TrimRequest<S, M> {
    /// Wings-level flight at true airspeed `v` (m/s), altitude `h` (m), flight-path angle
    /// `gamma` (rad), heading 0, with the given controls; tolerance 1e-12 in f64 (1e-4 in f32).
    pub fn level(v: S, h: S, gamma: S, controls: [S; M]) -> Self {
        let tolerance = if S::EPSILON < S::c(1e-10) {
            S::c(1e-12)
        } else {
            S::c(1e-4)
        };
        Self {
            airspeed: Airspeed::Tas(v),
            altitude: h,
            heading: S::ZERO,
            flight_path: FlightPath::Gamma(gamma),
            kind: TrimKind::WingsLevel,
            controls,
            tolerance,
            max_iterations: 50,
            allow_outside_envelope: false,
            fuel: None,
        }
    }
}

/// A converged trim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrimResult<S, const N: usize, const M: usize> {
    /// The trimmed state.
    pub x: [S; N],
    /// The trimmed controls.
    pub u: [S; M],
    /// The state derivatives at the trim (the dynamic ones are the residuals).
    pub xdot: [S; N],
    /// The largest |residual| of the solved equations.
    pub max_residual: S,
    /// Newton/LM iterations used.
    pub iterations: usize,
    /// Evaluations of the model used.
    pub evaluations: usize,
    /// Flight-path angle γ (rad).
    pub gamma: S,
    /// Turn rate ψ̇ (rad/s).
    pub turn_rate: S,
    /// Envelope flags of the trimmed condition (0 inside).
    pub envelope: u8,
}

/// Why a trim failed. Each names the reason in its message.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimError {
    /// The aircraft definition names no trim controls.
    NoTrimControls,
    /// The request is inconsistent; the text says how.
    BadRequest(&'static str),
    /// The airspeed could not be converted to a true airspeed at the altitude.
    Airspeed,
    /// The requested airspeed or altitude is outside the aircraft's data envelope.
    OutsideEnvelope {
        /// Envelope flags.
        flags: u8,
    },
    /// The model could not be evaluated at the initial guess.
    Model(ModelError),
    /// The flight-path angle is unreachable at this attitude (|sin γ| too large).
    FlightPathInfeasible,
    /// The iteration did not converge.
    NotConverged {
        /// Iterations used.
        iterations: usize,
        /// Largest residual reached.
        residual: f64,
    },
    /// The solution needs an angle of attack beyond the envelope (stall).
    Stall {
        /// The angle of attack (rad).
        alpha: f64,
        /// The largest valid angle of attack (rad).
        limit: f64,
    },
    /// A trimmed control lies beyond its limit.
    ControlLimit {
        /// Index of the control.
        input: usize,
        /// Its name.
        name: &'static str,
        /// The value the trim needs.
        value: f64,
        /// Its lower limit.
        min: f64,
        /// Its upper limit.
        max: f64,
    },
}

impl fmt::Display for TrimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoTrimControls => write!(f, "this aircraft names no trim controls; it cannot be trimmed"),
            Self::BadRequest(why) => write!(f, "invalid trim request: {why}"),
            Self::Airspeed => write!(f, "the airspeed cannot be converted to a true airspeed at this altitude"),
            Self::OutsideEnvelope { flags } => {
                write!(f, "the requested condition is outside the aircraft's data envelope (")?;
                let mut first = true;
                for (bit, name) in envelope_flags::NAMES {
                    if flags & bit != 0 {
                        write!(f, "{}{name}", if first { "" } else { ", " })?;
                        first = false;
                    }
                }
                write!(f, "); choose a condition inside it or allow trimming outside the envelope")
            }
            Self::Model(e) => write!(f, "the model cannot be evaluated at the trim condition: {e}"),
            Self::FlightPathInfeasible => write!(f, "the flight-path angle cannot be reached at this attitude"),
            Self::NotConverged { iterations, residual } => {
                write!(f, "trim did not converge in {iterations} iterations (largest residual {residual:.3e}); the condition may be infeasible")
            }
            Self::Stall { alpha, limit } => write!(
                f,
                "the trim needs alpha = {:.2} deg, beyond the envelope's {:.2} deg: below stall speed for this condition",
                alpha.to_degrees(),
                limit.to_degrees()
            ),
            Self::ControlLimit { name, value, min, max, .. } => {
                write!(f, "the trim needs {name} = {value:.5}, outside its limits [{min:.5}, {max:.5}]")
            }
        }
    }
}

/// Where each unknown sits in the unknown vector.
#[derive(Clone, Copy, Debug)]
struct Layout {
    beta: Option<usize>,
    phi: Option<usize>,
    power_or_gamma: usize,
    engines: usize,
    n: usize,
}

impl<S, Atm, Aero, Prop, Mass, const N: usize, const M: usize> Aircraft<S, Atm, Aero, Prop, Mass, N, M>
where
    S: Scalar,
    Atm: Atmosphere<S>,
    Aero: Aerodynamics<S, M>,
    Prop: Propulsion<S, M>,
    Mass: MassModel<S>,
{
    /// Trims the aircraft for `req` (see the [module docs](crate::trim)).
    pub fn trim(&self, req: &TrimRequest<S, M>) -> Result<TrimResult<S, N, M>, TrimError> {
        let tc = self.trim_controls.ok_or(TrimError::NoTrimControls)?;
        for idx in [Some(tc.elevator), Some(tc.aileron), Some(tc.rudder), tc.power]
            .into_iter()
            .flatten()
        {
            if idx >= M {
                return Err(TrimError::BadRequest(
                    "a trim control index is beyond the control vector",
                ));
            }
        }
        let fin = |v: S| v.is_finite();
        if !(fin(req.altitude) && fin(req.heading) && req.controls.iter().all(|c| c.is_finite())) {
            return Err(TrimError::BadRequest("altitude, heading and controls must be finite"));
        }
        if !(req.tolerance > S::ZERO) || req.max_iterations == 0 {
            return Err(TrimError::BadRequest("tolerance and iteration limit must be positive"));
        }
        let atm = self
            .atmosphere
            .at(req.altitude)
            .map_err(|e| TrimError::Model(ModelError::Atmosphere(e)))?;
        let v = match req.airspeed {
            Airspeed::Tas(v) => v,
            Airspeed::Eas(v) => tas_from_eas(v, &atm),
            Airspeed::Cas(v) => tas_from_cas(v, &atm),
            Airspeed::Mach(m) => tas_from_mach(m, &atm),
        };
        if !(v.is_finite() && v > S::ZERO) {
            return Err(TrimError::Airspeed);
        }
        let env = &self.envelope;
        let mut flags = 0;
        if v < env.airspeed.0 {
            flags |= envelope_flags::AIRSPEED_LOW;
        }
        if v > env.airspeed.1 {
            flags |= envelope_flags::AIRSPEED_HIGH;
        }
        if req.altitude < env.altitude.0 || req.altitude > env.altitude.1 {
            flags |= envelope_flags::ALTITUDE;
        }
        if flags != 0 && !req.allow_outside_envelope {
            return Err(TrimError::OutsideEnvelope { flags });
        }
        match (req.flight_path, tc.power) {
            (FlightPath::Gamma(g), _) if !(g.is_finite() && g.abs() < S::c(1.5)) => {
                return Err(TrimError::BadRequest(
                    "flight-path angle must be finite and within ±86 deg",
                ))
            }
            // Without a power control the flight-path angle is what the trim solves (a glide);
            // FlightPath::Power then asks for exactly that (its value is unused).
            (FlightPath::Gamma(_), None) => {
                return Err(TrimError::BadRequest(
                    "the aircraft has no power control: the trim solves its glide angle; do not give gamma",
                ))
            }
            _ => {}
        }
        let coordinated = matches!(req.kind, TrimKind::Turn { sideslip: None, .. });
        if let TrimKind::Turn { turn, sideslip } = req.kind {
            let ok = match turn {
                Turn::Rate(w) => w.is_finite(),
                Turn::Radius(r) => r.is_finite() && r.abs() > S::ZERO,
                Turn::Bank(b) => b.is_finite() && b.abs() < S::c(1.5),
            };
            if !ok || sideslip.is_some_and(|b| !(b.abs() < S::c(1.5))) {
                return Err(TrimError::BadRequest(
                    "turn rate/radius must be finite (radius non-zero), bank and sideslip within ±86 deg",
                ));
            }
        }

        // The fuel state (the last state), held.
        let tank = Propulsion::<S, M>::fuel(&self.propulsion);
        let fuel = match (tank, req.fuel) {
            (Some(t), Some(f)) if !(f >= S::ZERO && f <= t.capacity) => {
                return Err(TrimError::BadRequest(
                    "the fuel on board must be between 0 and the tank's capacity",
                ))
            }
            (Some(_), Some(f)) => f,
            (Some(t), None) => t.initial,
            (None, Some(_)) => {
                return Err(TrimError::BadRequest(
                    "the aircraft has no fuel state: do not give the fuel on board",
                ))
            }
            (None, None) => S::ZERO,
        };
        // Unknowns: α, [β], [φ, or ψ̇ when the bank angle is given], δe, δa, δr,
        // power-or-γ, engine states (not the fuel).
        let engines = (N - RIGID_BODY_STATES).saturating_sub(usize::from(tank.is_some()));
        let mut n = 1;
        let beta = if matches!(req.kind, TrimKind::Turn { sideslip: Some(_), .. }) {
            None
        } else {
            n += 1;
            Some(n - 1)
        };
        let phi = if matches!(req.kind, TrimKind::Turn { .. }) {
            n += 1;
            Some(n - 1)
        } else {
            None
        };
        let first_control = n;
        n += 3;
        let layout = Layout {
            beta,
            phi,
            power_or_gamma: n,
            engines: n + 1,
            n: n + 1 + engines,
        };
        if layout.n > MAX_UNKNOWNS {
            return Err(TrimError::BadRequest("too many engine states for the trim solver"));
        }
        let neq_rb = 6 + usize::from(coordinated);
        if neq_rb + engines != layout.n {
            return Err(TrimError::BadRequest("the trim problem is not square"));
        }

        // Initial guess.
        let mut z = [S::ZERO; MAX_UNKNOWNS];
        z[0] = S::c(0.05);
        // Every index below is in range (the trim controls were checked against M, the layout
        // against MAX_UNKNOWNS): `get`, `get_mut` and `set` keep them free of panic paths.
        let ctl = |k: usize| req.controls.get(k).copied().unwrap_or_default();
        let range = |k: usize| {
            self.controls
                .get(k)
                .map_or(S::ZERO, |c| (c.max - c.min).max(S::c(1e-3)))
        };
        if let (Some(i), TrimKind::Turn { turn, .. }) = (phi, req.kind) {
            let start = match turn {
                Turn::Rate(w) => (w * v / atm.gravity).atan(),
                Turn::Radius(r) => (v / r * v / atm.gravity).atan(),
                // The slot holds the turn rate: start from the level coordinated turn's.
                Turn::Bank(b) => atm.gravity * b.tan() / v,
            };
            set(&mut z, i, start);
        }
        set(&mut z, first_control, ctl(tc.elevator));
        set(&mut z, first_control + 1, ctl(tc.aileron));
        set(&mut z, first_control + 2, ctl(tc.rudder));
        let power_or_gamma = match (req.flight_path, tc.power) {
            (FlightPath::Gamma(_), Some(p)) => ctl(p),
            _ => S::ZERO,
        };
        set(&mut z, layout.power_or_gamma, power_or_gamma);
        let mut typical = [S::ONE; MAX_UNKNOWNS];
        for (k, idx) in [tc.elevator, tc.aileron, tc.rudder].iter().enumerate() {
            set(&mut typical, first_control + k, range(*idx));
        }
        if let (FlightPath::Gamma(_), Some(p)) = (req.flight_path, tc.power) {
            set(&mut typical, layout.power_or_gamma, range(p));
        }

        // The condition for a vector of unknowns.
        let build = |z: &[S; MAX_UNKNOWNS]| -> Result<([S; N], [S; M], S, S), TrimError> {
            let zk = |k: usize| z.get(k).copied().unwrap_or_default();
            let alpha = z[0];
            let beta = match (layout.beta, req.kind) {
                (Some(i), _) => zk(i),
                (None, TrimKind::Turn { sideslip: Some(b), .. }) => b,
                _ => S::ZERO,
            };
            let phi = match req.kind {
                TrimKind::Turn {
                    turn: Turn::Bank(b), ..
                } => b,
                _ => layout.phi.map(zk).unwrap_or(S::ZERO),
            };
            let mut u = req.controls;
            set(&mut u, tc.elevator, zk(first_control));
            set(&mut u, tc.aileron, zk(first_control + 1));
            set(&mut u, tc.rudder, zk(first_control + 2));
            let gamma = match (req.flight_path, tc.power) {
                (FlightPath::Gamma(g), Some(p)) => {
                    set(&mut u, p, zk(layout.power_or_gamma));
                    g
                }
                (FlightPath::Power(pv), Some(p)) => {
                    set(&mut u, p, pv);
                    zk(layout.power_or_gamma)
                }
                _ => zk(layout.power_or_gamma),
            };
            let theta = pitch_for_flight_path(alpha, beta, phi, gamma).ok_or(TrimError::FlightPathInfeasible)?;
            let turn_rate = match req.kind {
                TrimKind::Turn {
                    turn: Turn::Rate(w), ..
                } => w,
                TrimKind::Turn {
                    turn: Turn::Radius(r), ..
                } => v * gamma.cos() / r,
                TrimKind::Turn {
                    turn: Turn::Bank(_), ..
                } => layout.phi.map(zk).unwrap_or(S::ZERO),
                _ => S::ZERO,
            };
            let (p, q, r) = match req.kind {
                TrimKind::WingsLevel => (S::ZERO, S::ZERO, S::ZERO),
                TrimKind::Turn { .. } => body_rates(turn_rate, theta, phi),
                TrimKind::PullUp { q } => (S::ZERO, q, S::ZERO),
                TrimKind::Roll {
                    p,
                    axis: RollAxis::Body,
                } => (p, S::ZERO, S::ZERO),
                TrimKind::Roll {
                    p,
                    axis: RollAxis::Stability,
                } => (p * alpha.cos(), S::ZERO, p * alpha.sin()),
            };
            let mut x = [S::ZERO; N];
            x[V] = v;
            x[ALPHA] = alpha;
            x[BETA] = beta;
            x[P] = p;
            x[Q] = q;
            x[R] = r;
            x[PSI] = req.heading;
            x[THETA] = theta;
            x[PHI] = phi;
            x[H] = req.altitude;
            for (k, xk) in x.iter_mut().skip(RIGID_BODY_STATES).enumerate() {
                *xk = if k < engines { zk(layout.engines + k) } else { fuel };
            }
            Ok((x, u, gamma, turn_rate))
        };
        let residual = |z: &[S; MAX_UNKNOWNS]| -> Result<[S; MAX_UNKNOWNS], TrimError> {
            let (x, u, _, _) = build(z)?;
            let e = self.evaluate(&x, &u, &WindInput::CALM).map_err(TrimError::Model)?;
            let mut r = [S::ZERO; MAX_UNKNOWNS];
            r[..6].copy_from_slice(&e.xdot[..6]);
            let mut k = 6;
            if coordinated {
                r[k] = (e.aero_force.y + e.propulsion.force.y) / e.mass.mass;
                k += 1;
            }
            for (dst, src) in r
                .iter_mut()
                .skip(k)
                .zip(e.xdot.iter().skip(RIGID_BODY_STATES).take(engines))
            {
                *dst = *src;
            }
            Ok(r)
        };
        let (z, stats) =
            solve(&residual, z, &typical, layout.n, req.tolerance, req.max_iterations).map_err(|e| match e {
                SolveError::System(e) => e,
                SolveError::NotConverged { iterations, residual } => TrimError::NotConverged { iterations, residual },
            })?;
        let (x, u, gamma, turn_rate) = build(&z)?;
        let e = self.evaluate(&x, &u, &WindInput::CALM).map_err(TrimError::Model)?;
        if x[ALPHA] > env.alpha.1 && !req.allow_outside_envelope {
            return Err(TrimError::Stall {
                alpha: x[ALPHA].to_f64(),
                limit: env.alpha.1.to_f64(),
            });
        }
        for (i, c) in self.controls.iter().enumerate() {
            if u[i] < c.min || u[i] > c.max {
                return Err(TrimError::ControlLimit {
                    input: i,
                    name: c.name,
                    value: u[i].to_f64(),
                    min: c.min.to_f64(),
                    max: c.max.to_f64(),
                });
            }
        }
        if e.envelope != 0 && !req.allow_outside_envelope {
            return Err(TrimError::OutsideEnvelope { flags: e.envelope });
        }
        Ok(TrimResult {
            x,
            u,
            xdot: e.xdot,
            max_residual: S::c(stats.residual),
            iterations: stats.iterations,
            evaluations: stats.evaluations,
            gamma,
            turn_rate,
            envelope: e.envelope,
        })
    }
}

/// `a[i] = v`, nothing when `i` is out of range.
#[inline(always)]
fn set<T>(a: &mut [T], i: usize, v: T) {
    if let Some(e) = a.get_mut(i) {
        *e = v;
    }
}
