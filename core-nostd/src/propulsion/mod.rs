//! Propulsion: the interface for engines and propellers, and a set of N mounted engines.
//!
//! A propulsion system returns body-axis forces and moments about the c.g., and may also return
//! coefficient increments dimensioned like the aerodynamic ones (the way the FDC Beaver models
//! its propeller slipstream). Engine states (spool-up dynamics and the like) are appended to the
//! aircraft state after the 12 rigid-body states.

mod engines;
mod program;

pub use engines::{
    EngineModel, EngineMount, EngineOutput, EngineSet, FeedThroughThrust, FirstOrderThrust, StaticThrust,
};
pub use program::{ProgramEngine, ProgramPropulsion, NO_REGISTERS};

/// How many engines [`PropulsionOutput::engines`] reports one by one (the totals count all).
pub const REPORTED_ENGINES: usize = 4;

/// What one engine delivers, as the outputs report it (engine k of the definition's order).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PerEngine<S> {
    /// Thrust along the engine's axis (N).
    pub thrust: S,
    /// Shaft power (W).
    pub power: S,
    /// Fuel flow ṁ_f (kg/s): zero for a failed engine and with the tanks empty.
    pub fuel_flow: S,
    /// False while the engine is failed (its failure input ≥ 0.5) or has no fuel.
    pub running: bool,
}

/// The fuel on board of an aircraft with a fuel state: the last of its propulsion states, m_f
/// (kg), with ṁ_f = −Σ engine fuel flows. Hosts and the trim read it; it has no steady value,
/// so a trim holds it ([`crate::trim`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FuelTank<S> {
    /// Usable capacity (kg), > 0.
    pub capacity: S,
    /// Fuel on board at the start (kg), 0 ≤ initial ≤ capacity: the trim's value when the
    /// request gives none.
    pub initial: S,
}

use crate::aero::Coeffs6;
use crate::atmosphere::AtmosphereState;
use crate::math::Vec3;
use crate::Scalar;

/// What a propulsion system sees.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PropulsionInput<S> {
    /// The air at the aircraft.
    pub atmosphere: AtmosphereState<S>,
    /// True airspeed V (m/s).
    pub v: S,
    /// Angle of attack α (rad).
    pub alpha: S,
    /// Sideslip angle β (rad).
    pub beta: S,
    /// Dynamic pressure q̄ (Pa).
    pub qdyn: S,
    /// Position of the c.g. in the datum frame (m), for engine moment arms.
    pub cg: Vec3<S>,
    /// Altitude H (m).
    pub altitude: S,
}

/// What a propulsion system produces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PropulsionOutput<S> {
    /// Force along body axes (N).
    pub force: Vec3<S>,
    /// Moment about the c.g., body axes (N m).
    pub moment: Vec3<S>,
    /// Coefficient increments, body axes about the c.g., dimensioned like the aerodynamic ones
    /// (q̄ S, q̄ S b, q̄ S c̄); zero for systems that produce plain forces.
    pub coefficients: Coeffs6<S>,
    /// Shaft power of all engines (W).
    pub power: S,
    /// Total thrust along the engines' axes (N), where the model knows it.
    pub thrust: S,
    /// A dimensionless thrust coefficient (for the Beaver: the propeller pressure jump dpt).
    pub thrust_coefficient: S,
    /// True when the model looked up a table outside its breakpoints.
    pub outside_data: bool,
    /// Total fuel flow of all engines (kg/s).
    pub fuel_flow: S,
    /// The first [`REPORTED_ENGINES`] engines one by one; the slots past `engine_count` are
    /// zero.
    pub engines: [PerEngine<S>; REPORTED_ENGINES],
    /// Number of engines the system has (0 for propulsion given as coefficients or forces).
    pub engine_count: usize,
}

/// A propulsion system for an aircraft with `M` control inputs.
pub trait Propulsion<S: Scalar, const M: usize> {
    /// Number of engine states this system appends to the 12 rigid-body states.
    const STATES: usize;
    /// Forces, moments and coefficients, and the time derivatives `dx` of the engine states `x`
    /// (both of length [`Propulsion::STATES`]).
    fn evaluate(&self, input: &PropulsionInput<S>, u: &[S; M], x: &[S], dx: &mut [S]) -> PropulsionOutput<S>;
    /// The fuel tank when the last of the system's states is the fuel on board (kg); `None`
    /// (the default) when the system has no fuel state.
    fn fuel(&self) -> Option<FuelTank<S>> {
        None
    }
}

/// No propulsion (gliders, ballistic flight, tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoPropulsion;

impl<S: Scalar, const M: usize> Propulsion<S, M> for NoPropulsion {
    const STATES: usize = 0;
    fn evaluate(&self, _: &PropulsionInput<S>, _: &[S; M], _: &[S], _: &mut [S]) -> PropulsionOutput<S> {
        PropulsionOutput::default()
    }
}
