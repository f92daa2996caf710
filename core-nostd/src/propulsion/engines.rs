//! N engines, each at a position with toe and tilt angles and a failure input, driven by one
//! engine model: static, dynamic (with states) or feed-through (thrust given as an input).

use super::{Propulsion, PropulsionInput, PropulsionOutput};
use crate::atmosphere::RHO0;
use crate::frames::datum_to_body_offset;
use crate::math::Vec3;
use crate::Scalar;

/// Where and how an engine is mounted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EngineMount<S> {
    /// Thrust point in the datum frame (m).
    pub position: Vec3<S>,
    /// Toe angle (rad): rotation of the thrust line about zb, positive pointing the thrust to
    /// the right.
    pub toe: S,
    /// Tilt angle (rad): rotation of the thrust line about yb, positive pointing the thrust up.
    pub tilt: S,
    /// Control input that fails the engine when it is ≥ 0.5 (`None`: never fails).
    pub failure_input: Option<usize>,
}

impl<S: Scalar> EngineMount<S> {
    /// Unit thrust direction in body axes: (cos tilt cos toe, sin toe cos tilt, −sin tilt).
    pub fn direction(&self) -> Vec3<S> {
        let (st, ct) = self.tilt.sin_cos();
        let (sy, cy) = self.toe.sin_cos();
        Vec3::new(ct * cy, ct * sy, -st)
    }
    /// True when the failure input says the engine has failed.
    pub fn failed<const M: usize>(&self, u: &[S; M]) -> bool {
        self.failure_input
            .and_then(|k| u.get(k))
            .is_some_and(|&f| f >= S::c(0.5))
    }
}

/// What one engine delivers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EngineOutput<S> {
    /// Thrust along the engine axis (N).
    pub thrust: S,
    /// Shaft power (W).
    pub power: S,
}

/// An engine model. `STATES` states per engine; `running` is false for a failed engine, which
/// delivers no thrust (its states still evolve, e.g. spool down).
pub trait EngineModel<S: Scalar, const M: usize> {
    /// Number of states per engine.
    const STATES: usize;
    /// Output of engine number `i`, and the derivatives `dx` of its states `x`.
    fn evaluate(
        &self,
        i: usize,
        input: &PropulsionInput<S>,
        u: &[S; M],
        running: bool,
        x: &[S],
        dx: &mut [S],
    ) -> EngineOutput<S>;
}

/// Static thrust: T = δt · T_max (ρ/ρ0)^k, with δt = u\[throttle_input\] limited to [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StaticThrust<S> {
    /// Control input holding the throttle setting (0..1).
    pub throttle_input: usize,
    /// Sea-level maximum thrust (N).
    pub max_thrust: S,
    /// Density exponent k (-).
    pub density_exponent: S,
}

impl<S: Scalar> StaticThrust<S> {
    fn available<const M: usize>(&self, input: &PropulsionInput<S>, u: &[S; M]) -> S {
        let dt = u
            .get(self.throttle_input)
            .copied()
            .unwrap_or(S::ZERO)
            .clamp_to(S::ZERO, S::ONE);
        dt * self.max_thrust * (input.atmosphere.density / S::c(RHO0)).powf(self.density_exponent)
    }
}

impl<S: Scalar, const M: usize> EngineModel<S, M> for StaticThrust<S> {
    const STATES: usize = 0;
    fn evaluate(
        &self,
        _: usize,
        input: &PropulsionInput<S>,
        u: &[S; M],
        running: bool,
        _: &[S],
        _: &mut [S],
    ) -> EngineOutput<S> {
        let thrust = if running { self.available(input, u) } else { S::ZERO };
        EngineOutput {
            thrust,
            power: thrust * input.v,
        }
    }
}

/// Dynamic thrust, one state per engine (the thrust itself, N): Ṫ = (T_cmd − T)/τ with T_cmd the
/// static thrust of [`StaticThrust`] (0 for a failed engine).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FirstOrderThrust<S> {
    /// The commanded (steady-state) thrust.
    pub steady: StaticThrust<S>,
    /// Time constant τ (s), > 0.
    pub time_constant: S,
}

impl<S: Scalar, const M: usize> EngineModel<S, M> for FirstOrderThrust<S> {
    const STATES: usize = 1;
    fn evaluate(
        &self,
        _: usize,
        input: &PropulsionInput<S>,
        u: &[S; M],
        running: bool,
        x: &[S],
        dx: &mut [S],
    ) -> EngineOutput<S> {
        let cmd = if running {
            self.steady.available(input, u)
        } else {
            S::ZERO
        };
        let t = x.first().copied().unwrap_or(S::ZERO);
        if let Some(d) = dx.first_mut() {
            *d = (cmd - t) / self.time_constant;
        }
        EngineOutput {
            thrust: t,
            power: t * input.v,
        }
    }
}

/// Feed-through thrust: T = u[thrust_input + i] (N) for engine i, e.g. from an external engine
/// simulation or a flight computer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FeedThroughThrust {
    /// Control input holding the thrust of engine 0; engine i uses the next ones.
    pub thrust_input: usize,
}

impl<S: Scalar, const M: usize> EngineModel<S, M> for FeedThroughThrust {
    const STATES: usize = 0;
    fn evaluate(
        &self,
        i: usize,
        input: &PropulsionInput<S>,
        u: &[S; M],
        running: bool,
        _: &[S],
        _: &mut [S],
    ) -> EngineOutput<S> {
        let t = if running {
            u.get(self.thrust_input + i).copied().unwrap_or(S::ZERO)
        } else {
            S::ZERO
        };
        EngineOutput {
            thrust: t,
            power: t * input.v,
        }
    }
}

/// `NE` engines of one model. Force = Σ Tᵢ dᵢ, moment = Σ rᵢ × Tᵢ dᵢ with rᵢ the thrust point
/// relative to the c.g. in body axes and dᵢ the unit thrust direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineSet<S, E, const NE: usize> {
    /// The mounts.
    pub mounts: [EngineMount<S>; NE],
    /// The engine model shared by all engines.
    pub model: E,
}

impl<S: Scalar, E: EngineModel<S, M>, const NE: usize, const M: usize> Propulsion<S, M> for EngineSet<S, E, NE> {
    const STATES: usize = NE * E::STATES;
    fn evaluate(&self, input: &PropulsionInput<S>, u: &[S; M], x: &[S], dx: &mut [S]) -> PropulsionOutput<S> {
        let mut out = PropulsionOutput::default();
        let ns = E::STATES;
        for (i, mount) in self.mounts.iter().enumerate() {
            let xi = x.get(i * ns..(i + 1) * ns).unwrap_or(&[]);
            let mut none: [S; 0] = [];
            let dxi = match dx.get_mut(i * ns..(i + 1) * ns) {
                Some(d) => d,
                None => &mut none,
            };
            let running = !mount.failed(u);
            let e = self.model.evaluate(i, input, u, running, xi, dxi);
            if let Some(slot) = out.engines.get_mut(i) {
                *slot = super::PerEngine {
                    thrust: e.thrust,
                    power: e.power,
                    fuel_flow: S::ZERO,
                    running,
                };
            }
            let f = mount.direction().scale(e.thrust);
            let r = datum_to_body_offset(mount.position, input.cg);
            out.force += f;
            out.moment += r.cross(f);
            out.power += e.power;
            out.thrust += e.thrust;
        }
        out.engine_count = NE;
        out
    }
}
