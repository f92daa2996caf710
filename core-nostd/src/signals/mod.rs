//! Input-signal generators, usable on a flight computer as well as on the host: fixed sizes, no
//! allocation. Each gives a value u(t) at time t (s); outside their active interval they are 0
//! (except the step, ramp and table, which hold their last value).
//!
//! - [`Signal`]: constant, step, block (pulse), doublet, 3211, ramp, sine, frequency sweep;
//! - [`PiecewiseLinear`]: a table of (t, u) points of fixed capacity;
//! - [`Sum`]: a fixed-capacity sum of signals.

mod basic;
mod sum;
mod table;

pub use basic::{Signal, SweepKind};
pub use sum::{Sum, Term};
pub use table::PiecewiseLinear;

use crate::Scalar;

/// Why a signal was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalError {
    /// A parameter is NaN or infinite.
    NotFinite,
    /// A duration, width or period is not positive.
    NonPositiveDuration,
    /// A frequency is negative, or a logarithmic sweep starts at 0 Hz.
    BadFrequency,
    /// Table times are not strictly increasing (at this point).
    NotIncreasing(usize),
    /// A table or sum is full (its capacity is fixed).
    Full,
}

impl core::fmt::Display for SignalError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NotFinite => write!(f, "a signal parameter is NaN or infinite"),
            Self::NonPositiveDuration => {
                write!(f, "a signal duration, width or period must be positive")
            }
            Self::BadFrequency => write!(
                f,
                "frequencies must be non-negative, and a logarithmic sweep must start above 0 Hz"
            ),
            Self::NotIncreasing(i) => {
                write!(f, "table times must increase strictly; point {i} does not")
            }
            Self::Full => write!(f, "the table or sum is full; its capacity is fixed"),
        }
    }
}

/// Anything that gives an input value u(t).
pub trait InputSignal<S: Scalar> {
    /// The value at time `t` (s).
    fn value(&self, t: S) -> S;
}
