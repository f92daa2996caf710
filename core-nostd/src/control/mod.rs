//! Control blocks for control laws, actuators and sensors: discrete-time, fixed size, no heap,
//! usable on a flight computer. Each block is stepped once per sample with the sample time
//! `dt` (s) fixed at construction; continuous-time designs are discretized here (Tustin or
//! exact zero-order hold, as each block says).
//!
//! - [`Gain`], [`Saturation`] (position limit), [`RateLimit`];
//! - [`Pid`]: parallel PID with filtered derivative, output limits and anti-windup;
//! - [`LeadLag`] and [`TransferFunction`] (Tustin);
//! - [`StateSpace`] (continuous A, B, C, D discretized by Tustin);
//! - [`FirstOrder`] and [`SecondOrder`] actuators/filters (exact discretization for the first
//!   order; the second order with optional rate and position limits);
//! - [`Delay`] (whole samples, ring buffer);
//! - [`GainSchedule`]: a gain interpolated in a table of a scheduling variable.

mod blocks;
mod dynamic;

pub use blocks::{Delay, Gain, GainSchedule, RateLimit, Saturation};
pub use dynamic::{FirstOrder, LeadLag, Pid, SecondOrder, StateSpace, TransferFunction};

use crate::Scalar;

/// Why a block could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BlockError {
    /// A parameter is NaN or infinite.
    NotFinite,
    /// The sample time is not positive.
    BadSampleTime,
    /// A time constant, frequency or damping is not positive.
    NotPositive,
    /// Lower limit above upper limit.
    BadLimits,
    /// The transfer function's denominator has a zero leading coefficient, or its order is
    /// beyond the block's capacity, or the system is singular after discretization.
    BadSystem,
    /// A delay longer than the buffer.
    TooLong,
}

impl core::fmt::Display for BlockError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::NotFinite => "a block parameter is NaN or infinite",
            Self::BadSampleTime => "the sample time must be positive",
            Self::NotPositive => "time constants, frequencies and damping ratios must be positive",
            Self::BadLimits => "the lower limit must not exceed the upper limit",
            Self::BadSystem => "the transfer function or state-space system is invalid (zero leading denominator coefficient, order beyond capacity, or singular after discretization)",
            Self::TooLong => "the delay is longer than the block's buffer",
        })
    }
}

/// A single-input single-output discrete-time block.
pub trait Block<S: Scalar> {
    /// Advances one sample with input `u` and returns the output.
    fn step(&mut self, u: S) -> S;
    /// Returns to the initial (zero) state, or to the steady state for input `u` where the
    /// block knows one (so a loop can start in trim).
    fn reset(&mut self, u: S);
}

fn finite<S: Scalar>(v: &[S]) -> Result<(), BlockError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(BlockError::NotFinite)
    }
}

fn positive<S: Scalar>(v: &[S]) -> Result<(), BlockError> {
    if v.iter().all(|x| *x > S::ZERO) {
        Ok(())
    } else {
        Err(BlockError::NotPositive)
    }
}

/// Checked position limits: finite, lo ≤ hi.
fn checked_limits<S: Scalar>(lo: S, hi: S) -> Result<(S, S), BlockError> {
    finite(&[lo, hi])?;
    if lo > hi {
        return Err(BlockError::BadLimits);
    }
    Ok((lo, hi))
}

/// A checked rate limit: finite and positive.
fn checked_rate<S: Scalar>(rate: S) -> Result<S, BlockError> {
    finite(&[rate])?;
    positive(&[rate])?;
    Ok(rate)
}
