use super::{InputSignal, SignalError};
use crate::Scalar;

/// A piecewise-linear signal through up to `CAP` points (tᵢ, uᵢ), tᵢ strictly increasing.
/// Before the first point it holds u₀, after the last it holds the last value; an empty table
/// gives 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiecewiseLinear<S, const CAP: usize> {
    t: [S; CAP],
    u: [S; CAP],
    len: usize,
}

impl<S: Scalar, const CAP: usize> Default for PiecewiseLinear<S, CAP> {
    fn default() -> Self {
        Self {
            t: [S::ZERO; CAP],
            u: [S::ZERO; CAP],
            len: 0,
        }
    }
}

impl<S: Scalar, const CAP: usize> PiecewiseLinear<S, CAP> {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }
    /// A table from points; fails if they do not fit, are not finite or not increasing in t.
    pub fn from_points(points: &[(S, S)]) -> Result<Self, SignalError> {
        let mut tab = Self::new();
        for &(t, u) in points {
            tab.push(t, u)?;
        }
        Ok(tab)
    }
    /// Appends a point (t, u).
    pub fn push(&mut self, t: S, u: S) -> Result<(), SignalError> {
        if !(t.is_finite() && u.is_finite()) {
            return Err(SignalError::NotFinite);
        }
        if let Some(&last) = self.len.checked_sub(1).and_then(|k| self.t.get(k)) {
            if !(t > last) {
                return Err(SignalError::NotIncreasing(self.len));
            }
        }
        let (Some(ts), Some(us)) = (self.t.get_mut(self.len), self.u.get_mut(self.len)) else {
            return Err(SignalError::Full);
        };
        *ts = t;
        *us = u;
        self.len += 1;
        Ok(())
    }
    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }
    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The capacity.
    pub const fn capacity(&self) -> usize {
        CAP
    }
}

impl<S: Scalar, const CAP: usize> InputSignal<S> for PiecewiseLinear<S, CAP> {
    fn value(&self, tq: S) -> S {
        let n = self.len.min(CAP);
        // Indices below are all < n; `get` keeps them free of bounds-check panics.
        let t = |k: usize| self.t.get(k).copied().unwrap_or_default();
        let u = |k: usize| self.u.get(k).copied().unwrap_or_default();
        match n {
            0 => return S::ZERO,
            _ if !(tq > t(0)) => return u(0),
            _ if tq >= t(n - 1) => return u(n - 1),
            _ => {}
        }
        let (mut lo, mut hi) = (0, n - 1);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if tq >= t(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        u(lo) + (u(hi) - u(lo)) * (tq - t(lo)) / (t(hi) - t(lo))
    }
}
