//! Integrators over fixed-size states `[S; N]`.
//!
//! The system is a function f(t, x) → ẋ that may fail (`Result<[S; N], E>`); a failure stops
//! the integration and is returned to the caller unchanged. All integrators are deterministic:
//! the same inputs give the same bits.
//!
//! - [`euler_step`]: x⁺ = x + h f(t, x) (order 1);
//! - [`rk4_step`]: the classical fourth-order Runge–Kutta method (order 4);
//! - [`DormandPrince54`]: the embedded 5(4) pair of Dormand and Prince with error control, for
//!   offline runs.

mod dopri54;

pub use dopri54::{AdaptiveError, AdaptiveStats, DormandPrince54};

use crate::Scalar;

/// A fixed-step integration method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FixedStep {
    /// Forward Euler, order 1.
    Euler,
    /// Classical Runge–Kutta, order 4.
    #[default]
    Rk4,
}

impl FixedStep {
    /// One step of size `h` from (t, x).
    #[inline]
    pub fn step<S: Scalar, const N: usize, E>(
        self,
        f: &mut impl FnMut(S, &[S; N]) -> Result<[S; N], E>,
        t: S,
        x: &[S; N],
        h: S,
    ) -> Result<[S; N], E> {
        match self {
            Self::Euler => euler_step(f, t, x, h),
            Self::Rk4 => rk4_step(f, t, x, h),
        }
    }
    /// Derivative evaluations per step.
    pub fn evaluations_per_step(self) -> usize {
        match self {
            Self::Euler => 1,
            Self::Rk4 => 4,
        }
    }
}

/// x + h·k, element-wise.
#[inline(always)]
pub fn axpy<S: Scalar, const N: usize>(x: &[S; N], h: S, k: &[S; N]) -> [S; N] {
    core::array::from_fn(|i| x[i] + h * k[i])
}

/// One forward-Euler step: x⁺ = x + h f(t, x).
#[inline]
pub fn euler_step<S: Scalar, const N: usize, E>(
    f: &mut impl FnMut(S, &[S; N]) -> Result<[S; N], E>,
    t: S,
    x: &[S; N],
    h: S,
) -> Result<[S; N], E> {
    Ok(axpy(x, h, &f(t, x)?))
}

/// One classical Runge–Kutta step:
/// k1 = f(t, x), k2 = f(t + h/2, x + h k1/2), k3 = f(t + h/2, x + h k2/2), k4 = f(t + h, x + h k3),
/// x⁺ = x + h (k1 + 2 k2 + 2 k3 + k4)/6.
#[inline]
pub fn rk4_step<S: Scalar, const N: usize, E>(
    f: &mut impl FnMut(S, &[S; N]) -> Result<[S; N], E>,
    t: S,
    x: &[S; N],
    h: S,
) -> Result<[S; N], E> {
    let half = S::c(0.5) * h;
    let k1 = f(t, x)?;
    let k2 = f(t + half, &axpy(x, half, &k1))?;
    let k3 = f(t + half, &axpy(x, half, &k2))?;
    let k4 = f(t + h, &axpy(x, h, &k3))?;
    let h6 = h / S::c(6.0);
    Ok(core::array::from_fn(|i| {
        x[i] + h6 * (k1[i] + S::c(2.0) * (k2[i] + k3[i]) + k4[i])
    }))
}
