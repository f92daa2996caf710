//! Gridded N-dimensional tables with linear interpolation, as DAVE-ML defines them.
//!
//! A table of `d` dimensions holds Π nₖ values in row-major order (the last dimension varies
//! fastest). Each dimension is located in its breakpoint set once per evaluation
//! ([`crate::calc::Op::Locate`]: interval index i and fraction t); the table then blends the
//! 2ᵈ corners of its cell: y = Σ_c Π_k (t_k if c_k = 1 else 1 − t_k) · Y[i + c].

use crate::Scalar;

/// Largest number of dimensions of a table.
pub const MAX_DIMS: usize = 6;

/// What a lookup does beyond the ends of a breakpoint set (DAVE-ML's `extrapolate` attribute).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Extrapolate {
    /// Hold the end value (DAVE-ML `neither`, the default).
    #[default]
    Neither,
    /// Extrapolate linearly below the first breakpoint, hold above the last (`min`).
    Min,
    /// Hold below, extrapolate above (`max`).
    Max,
    /// Extrapolate linearly at both ends (`both`).
    Both,
}

/// A set of strictly increasing breakpoints: `numbers[offset .. offset + len]`, with the
/// extrapolation rule of the lookups that use it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BreakpointSet {
    /// First breakpoint in the number store.
    pub offset: u32,
    /// Number of breakpoints (≥ 1).
    pub len: u16,
    /// Beyond the ends.
    pub extrapolate: Extrapolate,
}

impl BreakpointSet {
    /// The interval index i (0 ≤ i ≤ len − 2, 0 for a single point), the fraction
    /// t = (x − xᵢ)/(xᵢ₊₁ − xᵢ) (in [0, 1] inside, beyond it only where the rule extrapolates)
    /// and whether x lies outside [x₀, x_last]. NaN gives t = NaN.
    #[inline]
    pub fn locate<S: Scalar>(&self, numbers: &[S], x: S) -> (usize, S, bool) {
        let start = self.offset as usize;
        let bp = match numbers.get(start..start + self.len as usize) {
            Some(b) if b.len() >= 2 => b,
            Some(b) if b.len() == 1 => return (0, S::ZERO, x != b[0]),
            _ => return (0, S::ZERO, true),
        };
        let n = bp.len();
        let at = |k: usize| bp.get(k).copied().unwrap_or(S::ZERO);
        let (lo, hi) = (at(0), at(n - 1));
        let below = x < lo;
        let above = x > hi;
        // Interval: largest i ≤ n − 2 with bp[i] ≤ x (0 below the range).
        let i = if below {
            0
        } else if x >= hi {
            n - 2
        } else {
            // First guess: where x would lie on evenly spaced breakpoints (most tables' are);
            // kept when it brackets x, since that interval is the only one that does.
            let guess = ((x - lo) / (hi - lo) * S::c((n - 1) as f64)).to_index().min(n - 2);
            if at(guess) <= x && x < at(guess + 1) {
                return self.finish(bp, guess, x, below, above);
            }
            let (mut a, mut b) = (0, n - 1);
            while b > a + 1 {
                let m = a + (b - a) / 2;
                if x >= at(m) {
                    a = m;
                } else {
                    b = m;
                }
            }
            a
        };
        self.finish(bp, i, x, below, above)
    }

    /// [`Self::locate`]'s result for interval `i` of the breakpoints `bp` (at least two).
    #[inline(always)]
    fn finish<S: Scalar>(&self, bp: &[S], i: usize, x: S, below: bool, above: bool) -> (usize, S, bool) {
        let at = |k: usize| bp.get(k).copied().unwrap_or(S::ZERO);
        let (x0, x1) = (at(i), at(i + 1));
        let t = (x - x0) / (x1 - x0);
        let t = match self.extrapolate {
            _ if !(below || above) => t,
            Extrapolate::Both => t,
            Extrapolate::Min if below => t,
            Extrapolate::Max if above => t,
            _ if below => S::ZERO,
            _ => S::ONE,
        };
        (i, t, below || above)
    }
}

/// A gridded table: `dims` dimensions, each located in the register pair `located[k]` (index,
/// fraction), `lengths[k]` points each, values at `numbers[values ..]` in row-major order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TableDef {
    /// Number of dimensions (1 ..= [`MAX_DIMS`]).
    pub dims: u8,
    /// Per dimension: the register holding the interval index (the fraction follows it).
    pub located: [u16; MAX_DIMS],
    /// Per dimension: the number of breakpoints.
    pub lengths: [u16; MAX_DIMS],
    /// First value in the number store.
    pub values: u32,
}

impl TableDef {
    /// The multilinear interpolation of the table at the located cell.
    #[inline]
    pub fn interpolate<S: Scalar>(&self, numbers: &[S], regs: &[S]) -> S {
        // The common shapes first (the same arithmetic as the general blend below, in the same
        // order, so the result does not depend on which path computed it).
        match self.dims {
            1 => return self.interpolate_1(numbers, regs),
            2 => return self.interpolate_2(numbers, regs),
            _ => {}
        }
        self.interpolate_n(numbers, regs)
    }

    #[inline(always)]
    fn cell<S: Scalar>(&self, regs: &[S], k: usize) -> (usize, S) {
        let at = self.located[k] as usize;
        let i = regs.get(at).map_or(0, |v| v.to_f64() as usize);
        (i, regs.get(at.saturating_add(1)).copied().unwrap_or(S::ZERO))
    }

    #[inline(always)]
    fn interpolate_1<S: Scalar>(&self, numbers: &[S], regs: &[S]) -> S {
        let (i, t) = self.cell(regs, 0);
        let v = |k: usize| {
            numbers
                .get((self.values as usize).saturating_add(k))
                .copied()
                .unwrap_or(S::ZERO)
        };
        let second = if self.lengths[0] > 1 { 1 } else { 0 };
        let mut y = S::ZERO;
        y += (S::ONE - t) * v(i);
        y += t * v(i.saturating_add(second));
        y
    }

    #[inline(always)]
    fn interpolate_2<S: Scalar>(&self, numbers: &[S], regs: &[S]) -> S {
        let (i0, t0) = self.cell(regs, 0);
        let (i1, t1) = self.cell(regs, 1);
        let n1 = self.lengths[1] as usize;
        let s0 = if self.lengths[0] > 1 { n1 } else { 0 };
        let s1 = if n1 > 1 { 1 } else { 0 };
        let base = (self.values as usize)
            .saturating_add(i0.saturating_mul(n1))
            .saturating_add(i1);
        let v = |k: usize| numbers.get(base.saturating_add(k)).copied().unwrap_or(S::ZERO);
        let (u0, u1) = (S::ONE - t0, S::ONE - t1);
        // Corners in the general order: bit 0 is dimension 0, bit 1 dimension 1.
        let mut y = S::ZERO;
        y += u0 * u1 * v(0);
        y += t0 * u1 * v(s0);
        y += u0 * t1 * v(s1);
        y += t0 * t1 * v(s0.saturating_add(s1));
        y
    }

    fn interpolate_n<S: Scalar>(&self, numbers: &[S], regs: &[S]) -> S {
        let d = (self.dims as usize).min(MAX_DIMS);
        let mut base = 0usize;
        let mut stride = [0usize; MAX_DIMS];
        let mut t = [S::ZERO; MAX_DIMS];
        let mut s = 1usize;
        for k in (0..d).rev() {
            let (Some(&at), Some(&len)) = (self.located.get(k), self.lengths.get(k)) else {
                continue;
            };
            let at = at as usize;
            let i = regs.get(at).map_or(0, |v| v.to_f64() as usize);
            let tk = regs.get(at + 1).copied().unwrap_or(S::ZERO);
            base = base.saturating_add(i.saturating_mul(s));
            // A dimension of one point has no second corner.
            if let (Some(tt), Some(st)) = (t.get_mut(k), stride.get_mut(k)) {
                *tt = tk;
                *st = if len > 1 { s } else { 0 };
            }
            s = s.saturating_mul(len as usize);
        }
        let mut y = S::ZERO;
        for corner in 0..(1usize << d) {
            let mut w = S::ONE;
            let mut idx = base;
            for (k, (&tk, &sk)) in t.iter().zip(&stride).enumerate().take(d) {
                if corner >> k & 1 == 1 {
                    w *= tk;
                    idx = idx.saturating_add(sk);
                } else {
                    w *= S::ONE - tk;
                }
            }
            let v = numbers
                .get((self.values as usize).saturating_add(idx))
                .copied()
                .unwrap_or(S::ZERO);
            y += w * v;
        }
        y
    }
}
