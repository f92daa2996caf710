//! Atmospheric turbulence: the interface, and the zero model.
//!
//! A turbulence model is a discrete-time system advanced once per integration step by the
//! caller, with white noise from a seeded generator the caller owns; between steps it holds its
//! gust outputs, which add to the wind inputs of the equations of motion.

use crate::wind::WindInput;
use crate::Scalar;

/// A turbulence model.
pub trait Turbulence<S: Scalar> {
    /// The gusts now: velocities and their rates along body axes, and rotary gusts.
    fn gusts(&self) -> WindInput<S>;
    /// Advances the model by `dt` (s) at true airspeed `v` (m/s) and altitude `h` (m), drawing
    /// its white noise from `noise` (each call returns one standard-normal sample).
    fn advance(&mut self, dt: S, v: S, h: S, noise: &mut dyn FnMut() -> S);
}

/// No turbulence.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoTurbulence;

impl<S: Scalar> Turbulence<S> for NoTurbulence {
    fn gusts(&self) -> WindInput<S> {
        WindInput::CALM
    }
    fn advance(&mut self, _: S, _: S, _: S, _: &mut dyn FnMut() -> S) {}
}
