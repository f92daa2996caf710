//! Observation outputs: every signal of the [`SIGNALS`] catalogue, computed from one model
//! evaluation.
//!
//! Sensor models here are geometric (no noise, lags or errors): the accelerometer sees
//! f_s = f_cg + ω̇ × r + ω × (ω × r), a vane at r sees the local air velocity v + ω × r.

mod catalogue;
pub mod nesc;
mod observe;

pub use catalogue::{find, Group, SignalId, SignalInfo, COUNT, SIGNALS};

use crate::Scalar;

/// Values of all observation outputs, indexed by [`SignalId`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs<S> {
    /// The values, in catalogue order.
    pub values: [S; COUNT],
}

impl<S: Scalar> Outputs<S> {
    /// The value of one signal.
    #[inline(always)]
    pub fn get(&self, id: SignalId) -> S {
        self.values.get(id as usize).copied().unwrap_or(S::ZERO)
    }
    #[inline(always)]
    fn set(&mut self, id: SignalId, v: S) {
        if let Some(slot) = self.values.get_mut(id as usize) {
            *slot = v;
        }
    }
}
