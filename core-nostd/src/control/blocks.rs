//! Static and memory blocks: gain, limits, delay, gain schedule.

use super::{checked_limits, finite, Block, BlockError};
use crate::aero::Table1;
use crate::Scalar;

/// y = k u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gain<S> {
    /// The gain.
    pub k: S,
}

impl<S: Scalar> Block<S> for Gain<S> {
    fn step(&mut self, u: S) -> S {
        self.k * u
    }
    fn reset(&mut self, _: S) {}
}

/// Position limit: y = min(max(u, lo), hi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation<S> {
    lo: S,
    hi: S,
}

impl<S: Scalar> Saturation<S> {
    /// Limits [lo, hi].
    pub fn new(lo: S, hi: S) -> Result<Self, BlockError> {
        let (lo, hi) = checked_limits(lo, hi)?;
        Ok(Self { lo, hi })
    }
}

impl<S: Scalar> Block<S> for Saturation<S> {
    fn step(&mut self, u: S) -> S {
        u.clamp_to(self.lo, self.hi)
    }
    fn reset(&mut self, _: S) {}
}

/// Rate limit: the output moves toward the input by at most `rate · dt` per sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateLimit<S> {
    max_step: S,
    y: S,
}

impl<S: Scalar> RateLimit<S> {
    /// Rate limit `rate` (units/s, > 0) at sample time `dt` (s).
    pub fn new(rate: S, dt: S) -> Result<Self, BlockError> {
        finite(&[rate, dt])?;
        if !(dt > S::ZERO) {
            return Err(BlockError::BadSampleTime);
        }
        if !(rate > S::ZERO) {
            return Err(BlockError::NotPositive);
        }
        Ok(Self {
            max_step: rate * dt,
            y: S::ZERO,
        })
    }
}

impl<S: Scalar> Block<S> for RateLimit<S> {
    fn step(&mut self, u: S) -> S {
        self.y += (u - self.y).clamp_to(-self.max_step, self.max_step);
        self.y
    }
    fn reset(&mut self, u: S) {
        self.y = u;
    }
}

/// A pure delay of `n` samples (n < CAP).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Delay<S, const CAP: usize> {
    buf: [S; CAP],
    n: usize,
    head: usize,
}

impl<S: Scalar, const CAP: usize> Delay<S, CAP> {
    /// A delay of `samples` samples (0 passes the input through).
    pub fn new(samples: usize) -> Result<Self, BlockError> {
        if samples >= CAP {
            return Err(BlockError::TooLong);
        }
        Ok(Self {
            buf: [S::ZERO; CAP],
            n: samples,
            head: 0,
        })
    }
}

impl<S: Scalar, const CAP: usize> Block<S> for Delay<S, CAP> {
    fn step(&mut self, u: S) -> S {
        if self.n == 0 || CAP == 0 {
            return u;
        }
        // n < CAP (`new`): the bound, stated so that `len` cannot wrap to zero.
        let len = self.n.min(CAP.saturating_sub(1)) + 1;
        self.buf[self.head % CAP] = u;
        let out = self.buf[(self.head + 1) % len % CAP];
        self.head = (self.head + 1) % len;
        out
    }
    fn reset(&mut self, u: S) {
        self.buf = [u; CAP];
        self.head = 0;
    }
}

/// y = k(σ) u with k interpolated linearly in a table over the scheduling variable σ (held at
/// the end values). Set σ with [`GainSchedule::schedule`] before each step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GainSchedule<S, const K: usize> {
    table: Table1<S, K>,
    sigma: S,
}

impl<S: Scalar, const K: usize> GainSchedule<S, K> {
    /// Gains `gains` at breakpoints `at` (strictly increasing).
    pub fn new(at: [S; K], gains: [S; K]) -> Result<Self, BlockError> {
        let table = Table1::new(at, gains).map_err(|_| BlockError::BadSystem)?;
        Ok(Self { table, sigma: at[0] })
    }
    /// Sets the scheduling variable.
    pub fn schedule(&mut self, sigma: S) {
        self.sigma = sigma;
    }
    /// The current gain.
    pub fn gain(&self) -> S {
        self.table.eval(self.sigma)
    }
}

impl<S: Scalar, const K: usize> Block<S> for GainSchedule<S, K> {
    fn step(&mut self, u: S) -> S {
        self.gain() * u
    }
    fn reset(&mut self, _: S) {}
}
