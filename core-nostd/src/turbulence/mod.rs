//! Atmospheric turbulence: the interface, and the zero model.
//!
//! A turbulence model is a discrete-time system advanced once per integration step by the
//! caller, with white noise from a seeded generator the caller owns; between steps it holds its
//! gust outputs, which add to the wind inputs of the equations of motion.

mod dryden;

pub use dryden::{AirspeedMode, Dryden, DrydenParameters, GustTrack, Intensity, Severity};

use crate::random::Rng;
use crate::wind::WindInput;
use crate::Scalar;

/// A turbulence model.
pub trait Turbulence<S: Scalar> {
    /// The gusts now: velocities and their rates along body axes, and rotary gusts.
    fn gusts(&self) -> WindInput<S>;
    /// Advances the model by one step at true airspeed `v` (m/s) and altitude `h` (m), drawing
    /// its white noise from `rng`. The step `dt` (s) is the one the model was built for.
    fn advance(&mut self, dt: S, v: S, h: S, rng: &mut Rng);
}

/// No turbulence.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoTurbulence;

impl<S: Scalar> Turbulence<S> for NoTurbulence {
    fn gusts(&self) -> WindInput<S> {
        WindInput::CALM
    }
    fn advance(&mut self, _: S, _: S, _: S, _: &mut Rng) {}
}
