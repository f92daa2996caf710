//! Newton's method with a Levenberg–Marquardt fallback for square nonlinear systems
//! r(z) = 0 of up to [`MAX_UNKNOWNS`] unknowns, on fixed-size arrays.

use crate::math::dense::solve_in_place;
use crate::Scalar;

/// Largest number of unknowns.
pub const MAX_UNKNOWNS: usize = 12;

/// Why the solve failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolveError<E> {
    /// The residual function failed.
    System(E),
    /// No convergence within the iteration limit.
    NotConverged {
        /// Iterations used.
        iterations: usize,
        /// Largest |residual| reached.
        residual: f64,
    },
}

/// Counts of a solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// Iterations (Jacobian evaluations).
    pub iterations: usize,
    /// Residual evaluations.
    pub evaluations: usize,
    /// Largest |residual| at the solution.
    pub residual: f64,
}

type Vector<S> = [S; MAX_UNKNOWNS];

fn max_abs<S: Scalar>(r: &Vector<S>, n: usize) -> S {
    r.iter()
        .take(n)
        .fold(S::ZERO, |m, v| if v.abs() > m || !v.is_finite() { v.abs() } else { m })
}

fn norm2<S: Scalar>(r: &Vector<S>, n: usize) -> S {
    r.iter().take(n).fold(S::ZERO, |s, v| s + *v * *v)
}

/// Solves the first `n` equations r(z) = 0 in the first `n` unknowns, from `z0`, until every
/// |rᵢ| ≤ `tol`. `typical[j]` is the scale of unknown j; the Jacobian uses central differences
/// with steps ε^(1/3)·max(|zⱼ|, typical\[j\]).
///
/// Each iteration first tries the Newton step J δ = −r; if that does not reduce ‖r‖ (or J is
/// singular), Levenberg–Marquardt steps (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr with growing λ.
pub fn solve<S: Scalar, E>(
    r: &impl Fn(&Vector<S>) -> Result<Vector<S>, E>,
    z0: Vector<S>,
    typical: &Vector<S>,
    n: usize,
    tol: S,
    max_iterations: usize,
) -> Result<(Vector<S>, SolveStats), SolveError<E>> {
    let n = n.min(MAX_UNKNOWNS);
    let mut stats = SolveStats::default();
    let mut z = z0;
    let mut res = r(&z).map_err(SolveError::System)?;
    stats.evaluations += 1;
    let eps3 = S::EPSILON.powf(S::c(1.0 / 3.0));
    let mut lambda = S::c(1e-3);
    loop {
        let worst = max_abs(&res, n);
        if worst <= tol {
            stats.residual = worst.to_f64();
            return Ok((z, stats));
        }
        if stats.iterations >= max_iterations {
            return Err(SolveError::NotConverged {
                iterations: stats.iterations,
                residual: worst.to_f64(),
            });
        }
        stats.iterations += 1;
        // Central-difference Jacobian.
        let mut jac = [[S::ZERO; MAX_UNKNOWNS]; MAX_UNKNOWNS];
        for j in 0..n {
            let h = eps3 * z[j].abs().max(typical[j]);
            let (mut zp, mut zm) = (z, z);
            zp[j] += h;
            zm[j] -= h;
            let rp = r(&zp).map_err(SolveError::System)?;
            let rm = r(&zm).map_err(SolveError::System)?;
            stats.evaluations += 2;
            let inv = S::ONE / (zp[j] - zm[j]);
            for i in 0..n {
                jac[i][j] = (rp[i] - rm[i]) * inv;
            }
        }
        let f0 = norm2(&res, n);
        // Newton step.
        let mut a = jac;
        let mut b = [S::ZERO; MAX_UNKNOWNS];
        for i in 0..n {
            b[i] = -res[i];
        }
        let mut accepted = false;
        if solve_in_place(&mut a, &mut b, n) {
            let mut zn = z;
            for j in 0..n {
                zn[j] += b[j];
            }
            if let Ok(rn) = r(&zn) {
                stats.evaluations += 1;
                if norm2(&rn, n) < f0 {
                    z = zn;
                    res = rn;
                    accepted = true;
                }
            }
        }
        // Levenberg–Marquardt fallback.
        while !accepted {
            if lambda > S::c(1e12) {
                return Err(SolveError::NotConverged {
                    iterations: stats.iterations,
                    residual: max_abs(&res, n).to_f64(),
                });
            }
            let mut jtj = [[S::ZERO; MAX_UNKNOWNS]; MAX_UNKNOWNS];
            let mut g = [S::ZERO; MAX_UNKNOWNS];
            for i in 0..n {
                for j in 0..n {
                    let mut s = S::ZERO;
                    for k in 0..n {
                        s += jac[k][i] * jac[k][j];
                    }
                    jtj[i][j] = s;
                }
                let mut s = S::ZERO;
                for k in 0..n {
                    s += jac[k][i] * res[k];
                }
                g[i] = -s;
            }
            for i in 0..n {
                jtj[i][i] += lambda * jtj[i][i].max(S::c(1e-12));
            }
            if solve_in_place(&mut jtj, &mut g, n) {
                let mut zn = z;
                for j in 0..n {
                    zn[j] += g[j];
                }
                if let Ok(rn) = r(&zn) {
                    stats.evaluations += 1;
                    if norm2(&rn, n) < f0 {
                        z = zn;
                        res = rn;
                        lambda = (lambda * S::c(0.1)).max(S::c(1e-9));
                        accepted = true;
                        continue;
                    }
                }
            }
            lambda *= S::c(10.0);
        }
    }
}
