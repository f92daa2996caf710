//! The Dormand–Prince 5(4) embedded Runge–Kutta pair with step-size control
//! (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–5).

use crate::Scalar;

/// Why an adaptive integration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdaptiveError<E> {
    /// The system function failed.
    System(E),
    /// The step size fell below `h_min` while the error was still too large.
    StepTooSmall,
    /// More than `max_steps` steps (accepted and rejected) were needed.
    TooManySteps,
    /// Tolerances or step limits are not positive and finite, or `t_end < t0`.
    BadSettings,
}

/// Counts of one adaptive integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AdaptiveStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the system function.
    pub evaluations: usize,
}

/// Settings of the adaptive integrator. The error of a step is the RMS over the components of
/// eᵢ / (atol + rtol max(|xᵢ|, |xᵢ⁺|)) with e the difference of the 5th- and 4th-order
/// solutions; a step is accepted when that is ≤ 1, and the next step is
/// h · min(5, max(0.2, 0.9 err^(−1/5))).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DormandPrince54<S> {
    /// Relative tolerance.
    pub rtol: S,
    /// Absolute tolerance.
    pub atol: S,
    /// Smallest step allowed (s).
    pub h_min: S,
    /// Largest step allowed (s).
    pub h_max: S,
    /// Largest number of steps (accepted + rejected).
    pub max_steps: usize,
}

impl<S: Scalar> Default for DormandPrince54<S> {
    fn default() -> Self {
        Self {
            rtol: S::c(1e-8),
            atol: S::c(1e-10),
            h_min: S::c(1e-10),
            h_max: S::c(1.0),
            max_steps: 10_000_000,
        }
    }
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// 5th-order weights (also the last stage's row: first-same-as-last).
const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// 5th-order minus 4th-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// x + h Σ aⱼ kⱼ.
#[inline(always)]
fn combo<S: Scalar, const N: usize>(x: &[S; N], h: S, a: &[f64], k: &[[S; N]]) -> [S; N] {
    core::array::from_fn(|i| {
        let mut s = S::ZERO;
        for (aj, kj) in a.iter().zip(k) {
            s += S::c(*aj) * kj[i];
        }
        x[i] + h * s
    })
}

impl<S: Scalar> DormandPrince54<S> {
    /// One attempted step of size `h` from (t, x) with k1 = f(t, x) given: the 5th-order
    /// solution, its derivative (the next step's k1) and the scaled error norm.
    pub fn attempt<const N: usize, E2>(
        &self,
        f: &mut impl FnMut(S, &[S; N]) -> Result<[S; N], E2>,
        t: S,
        x: &[S; N],
        k1: &[S; N],
        h: S,
    ) -> Result<([S; N], [S; N], S), E2> {
        let mut k = [[S::ZERO; N]; 7];
        k[0] = *k1;
        k[1] = f(t + S::c(C[1]) * h, &combo(x, h, &A2, &k[..1]))?;
        k[2] = f(t + S::c(C[2]) * h, &combo(x, h, &A3, &k[..2]))?;
        k[3] = f(t + S::c(C[3]) * h, &combo(x, h, &A4, &k[..3]))?;
        k[4] = f(t + S::c(C[4]) * h, &combo(x, h, &A5, &k[..4]))?;
        k[5] = f(t + h, &combo(x, h, &A6, &k[..5]))?;
        let x5 = combo(x, h, &B[..6], &k[..6]);
        k[6] = f(t + h, &x5)?;
        let mut sum = S::ZERO;
        for i in 0..N {
            let mut e = S::ZERO;
            for (ej, kj) in E.iter().zip(&k) {
                e += S::c(*ej) * kj[i];
            }
            let sc = self.atol + self.rtol * x[i].abs().max(x5[i].abs());
            sum += (h * e / sc).sq();
        }
        let err = if N > 0 { (sum / S::c(N as f64)).sqrt() } else { S::ZERO };
        Ok((x5, k[6], err))
    }

    /// Integrates from (t0, x0) to t_end starting with step `h0`, calling `observe(t, x)` at t0
    /// and after every accepted step. Returns the final state and the counts.
    pub fn integrate<const N: usize, E2>(
        &self,
        f: &mut impl FnMut(S, &[S; N]) -> Result<[S; N], E2>,
        t0: S,
        x0: &[S; N],
        t_end: S,
        h0: S,
        observe: &mut impl FnMut(S, &[S; N]),
    ) -> Result<([S; N], AdaptiveStats), AdaptiveError<E2>> {
        let ok = |v: S| v.is_finite() && v > S::ZERO;
        if !(ok(self.rtol) || ok(self.atol))
            || !ok(self.h_min)
            || !ok(self.h_max)
            || !ok(h0)
            || !t0.is_finite()
            || !(t_end >= t0)
        {
            return Err(AdaptiveError::BadSettings);
        }
        let mut stats = AdaptiveStats::default();
        let (mut t, mut x) = (t0, *x0);
        let mut k1 = f(t, &x).map_err(AdaptiveError::System)?;
        stats.evaluations += 1;
        observe(t, &x);
        let mut h = h0.min(self.h_max);
        while t < t_end {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(AdaptiveError::TooManySteps);
            }
            let last = t + h >= t_end;
            let hs = if last { t_end - t } else { h };
            let (x5, k7, err) = self.attempt(f, t, &x, &k1, hs).map_err(AdaptiveError::System)?;
            stats.evaluations += 6;
            let factor = if err > S::ZERO {
                (S::c(0.9) * err.powf(S::c(-0.2))).clamp_to(S::c(0.2), S::c(5.0))
            } else {
                S::c(5.0)
            };
            if err <= S::ONE && err.is_finite() {
                t = if last { t_end } else { t + hs };
                x = x5;
                k1 = k7;
                stats.accepted += 1;
                observe(t, &x);
                if !last {
                    h = (hs * factor).min(self.h_max);
                }
            } else {
                stats.rejected += 1;
                if hs <= self.h_min {
                    return Err(AdaptiveError::StepTooSmall);
                }
                let shrink = if err.is_finite() {
                    factor.min(S::c(0.9))
                } else {
                    S::c(0.2)
                };
                h = (hs * shrink).max(self.h_min);
            }
        }
        Ok((x, stats))
    }
}
