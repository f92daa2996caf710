//! Ordinary least squares z = X θ + v with nalgebra: the estimate by QR, the condition number
//! by the SVD of R, standard errors for white and for coloured residuals, R², and the
//! regressors' pairwise correlations.
//!
//! - θ̂ = R⁻¹ Qᵀ z (X = Q R, thin), s² = vᵀv/(N − p);
//! - white residuals: Cov θ̂ = s² (XᵀX)⁻¹;
//! - coloured residuals (Morelli & Klein): Cov θ̂ = (XᵀX)⁻¹ [Σᵢ Σⱼ xᵢ R̂ᵥᵥ(i − j) xⱼᵀ] (XᵀX)⁻¹,
//!   R̂ᵥᵥ(τ) = (1/N) Σₖ vₖ vₖ₊τ, summed to lag L with Bartlett weights 1 − τ/(L + 1) (which
//!   keeps the matrix positive semi-definite);
//! - R² = 1 − vᵀv / Σ (zₖ − z̄)².

use nalgebra::{DMatrix, DVector};

/// A least-squares fit.
#[derive(Clone, Debug)]
pub struct LsFit {
    /// θ̂.
    pub theta: Vec<f64>,
    /// Standard errors corrected for coloured residuals.
    pub se: Vec<f64>,
    /// Standard errors as for white residuals.
    pub se_white: Vec<f64>,
    /// Residuals v = z − X θ̂.
    pub residuals: Vec<f64>,
    /// s² = vᵀv/(N − p).
    pub s2: f64,
    /// R².
    pub r2: f64,
    /// cond(X) (ratio of the extreme singular values).
    pub condition: f64,
}

/// The lag to which the residuals' autocorrelation is summed: four times the first lag where
/// it falls below 0.05 R(0), at most N/4 and 500.
pub fn correlation_lag(v: &[f64]) -> usize {
    let n = v.len();
    let r0: f64 = v.iter().map(|x| x * x).sum();
    let cap = (n / 4).min(500);
    for tau in 1..=cap {
        let r: f64 = v[..n - tau].iter().zip(&v[tau..]).map(|(a, b)| a * b).sum();
        if r < 0.05 * r0 {
            return (4 * tau).min(cap);
        }
    }
    cap
}

/// Σᵢ Σⱼ wᵢⱼ R̂(i − j) aᵢ bⱼᵀ for the sample vectors (rows) of `a`, `b` (N × p each), the
/// residual autocorrelation of `v` to lag `lag` with Bartlett weights.
pub fn coloured_sum(a: &DMatrix<f64>, v: &[f64], lag: usize) -> DMatrix<f64> {
    let n = v.len();
    let p = a.ncols();
    let r: Vec<f64> = (0..=lag.min(n.saturating_sub(1)))
        .map(|tau| {
            let w = 1.0 - tau as f64 / (lag as f64 + 1.0);
            w * v[..n - tau].iter().zip(&v[tau..]).map(|(x, y)| x * y).sum::<f64>() / n as f64
        })
        .collect();
    // Y = R a: each column convolved with the symmetric kernel r.
    let mut y = DMatrix::<f64>::zeros(n, p);
    for c in 0..p {
        let col = a.column(c);
        for k in 0..n {
            let mut s = r[0] * col[k];
            for (tau, &rt) in r.iter().enumerate().skip(1) {
                if k >= tau {
                    s += rt * col[k - tau];
                }
                if k + tau < n {
                    s += rt * col[k + tau];
                }
            }
            y[(k, c)] = s;
        }
    }
    a.transpose() * y
}

/// The form of [`coloured_sum`] for several outputs at once: Xᵀ Y with
/// Y_t = Σ_τ w_τ (R̂(τ) X_{t+τ} + R̂(τ)ᵀ X_{t−τ}) (τ from 1; R̂(0) X_t at τ = 0), where X_t is
/// the `ny` × p block of sample t in `x` (rows t·ny … t·ny + ny − 1), R̂(τ) the residuals' ny × ny
/// cross-correlation at lag τ, R̂_jk(τ) = (1/N) Σ_s e_j(s) e_k(s + τ), of `e` (ny × N), and w_τ the
/// Bartlett weights to `lag`. It keeps the lagged cross-correlation of outputs that one
/// disturbance drives together (a vertical gust moves α, q and the normal acceleration at once),
/// which the output-by-output sum drops; for one output it is [`coloured_sum`].
pub fn coloured_sum_outputs(x: &DMatrix<f64>, e: &DMatrix<f64>, lag: usize) -> DMatrix<f64> {
    let (ny, n) = e.shape();
    let p = x.ncols();
    if n == 0 || ny == 0 || x.nrows() != n * ny {
        return DMatrix::zeros(p, p);
    }
    let lag = lag.min(n - 1);
    let r: Vec<DMatrix<f64>> = (0..=lag)
        .map(|tau| {
            let w = 1.0 - tau as f64 / (lag as f64 + 1.0);
            DMatrix::from_fn(ny, ny, |j, k| {
                w * (0..n - tau).map(|s| e[(j, s)] * e[(k, s + tau)]).sum::<f64>() / n as f64
            })
        })
        .collect();
    let mut y = DMatrix::<f64>::zeros(n * ny, p);
    for c in 0..p {
        for t in 0..n {
            for j in 0..ny {
                let mut sum = 0.0;
                for k in 0..ny {
                    sum += r[0][(j, k)] * x[(t * ny + k, c)];
                    for (tau, rt) in r.iter().enumerate().skip(1) {
                        if t + tau < n {
                            sum += rt[(j, k)] * x[((t + tau) * ny + k, c)];
                        }
                        if t >= tau {
                            sum += rt[(k, j)] * x[((t - tau) * ny + k, c)];
                        }
                    }
                }
                y[(t * ny + j, c)] = sum;
            }
        }
    }
    x.transpose() * y
}

/// Least squares of z on the columns of x.
pub fn least_squares(x: &DMatrix<f64>, z: &[f64]) -> Result<LsFit, String> {
    let (n, p) = x.shape();
    if n <= p {
        return Err(format!(
            "{n} samples for {p} parameters: a fit needs more samples than parameters (give more data or fewer regressors)"
        ));
    }
    let zv = DVector::from_column_slice(z);
    let qr = x.clone().qr();
    let rm = qr.r();
    let sv = rm.clone().svd(false, false).singular_values;
    let (smax, smin) = (sv.max(), sv.min());
    let condition = if smin > 0.0 { smax / smin } else { f64::INFINITY };
    if condition.is_nan() || condition >= 1e12 {
        return Err(format!(
            "the regressors are linearly dependent (condition number {condition:.3e}): the manoeuvre does not excite them independently; fly inputs that move them apart or remove some"
        ));
    }
    let qtz = qr.q().transpose() * &zv;
    let theta = rm
        .solve_upper_triangular(&qtz)
        .ok_or("least squares: R is singular (collinear regressors)")?;
    let res = &zv - x * &theta;
    let sse = res.norm_squared();
    let s2 = sse / (n - p) as f64;
    let rinv = rm
        .clone()
        .try_inverse()
        .ok_or("least squares: R is singular (collinear regressors)")?;
    let xtx_inv = &rinv * rinv.transpose();
    let se_white: Vec<f64> = (0..p).map(|i| (s2 * xtx_inv[(i, i)]).sqrt()).collect();
    let v: Vec<f64> = res.iter().copied().collect();
    let lag = correlation_lag(&v);
    let mid = coloured_sum(x, &v, lag);
    let cov = &xtx_inv * mid * &xtx_inv;
    // The coloured-residual estimate uses the sample autocorrelation (divisor N): scaled by
    // N/(N − p) like s², and never below the white-residual value.
    let k = n as f64 / (n - p) as f64;
    let se: Vec<f64> = (0..p)
        .map(|i| (k * cov[(i, i)]).max(0.0).sqrt().max(se_white[i]))
        .collect();
    let mean = z.iter().sum::<f64>() / n as f64;
    let sst: f64 = z.iter().map(|v| (v - mean) * (v - mean)).sum();
    Ok(LsFit {
        theta: theta.iter().copied().collect(),
        se,
        se_white,
        residuals: v,
        s2,
        r2: if sst > 0.0 { 1.0 - sse / sst } else { f64::NAN },
        condition,
    })
}

/// Pairwise correlation coefficients of the columns of x (a constant column gives 0).
pub fn correlations(x: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, p) = x.shape();
    let mut c = DMatrix::<f64>::zeros(p, p);
    let cols: Vec<(Vec<f64>, f64)> = (0..p)
        .map(|j| {
            let m = x.column(j).sum() / n as f64;
            let d: Vec<f64> = x.column(j).iter().map(|v| v - m).collect();
            let s = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            (d, s)
        })
        .collect();
    for i in 0..p {
        for j in 0..p {
            let (a, sa) = &cols[i];
            let (b, sb) = &cols[j];
            c[(i, j)] = if *sa > 0.0 && *sb > 0.0 {
                a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() / (sa * sb)
            } else if i == j {
                1.0
            } else {
                0.0
            };
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pseudo-random sequence (xorshift) in [−1, 1).
    fn noise(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn the_outputs_coloured_sum_is_the_one_output_sum_for_one_output() {
        let mut seed = 7u64;
        let n = 200;
        // A coloured residual (first-order filter) and three sensitivities.
        let mut v = vec![0.0; n];
        for k in 1..n {
            v[k] = 0.8 * v[k - 1] + noise(&mut seed);
        }
        let a = DMatrix::from_fn(n, 3, |_, _| noise(&mut seed));
        let e = DMatrix::from_row_slice(1, n, &v);
        let one = coloured_sum(&a, &v, 12);
        let many = coloured_sum_outputs(&a, &e, 12);
        assert!((&one - &many).amax() < 1e-12 * one.amax(), "{one} vs {many}");
    }

    #[test]
    fn the_outputs_coloured_sum_keeps_lagged_cross_correlation() {
        // Two outputs driven by one coloured disturbance, the second a sample later; the
        // sensitivities of one parameter follow the same pattern. The cross terms add what
        // the output-by-output sum leaves out, and the sum stays symmetric.
        let mut seed = 11u64;
        let n = 400;
        let mut d = vec![0.0; n + 1];
        for k in 1..=n {
            d[k] = 0.9 * d[k - 1] + noise(&mut seed);
        }
        let e = DMatrix::from_fn(2, n, |j, k| d[k + 1 - j]);
        let x = DMatrix::from_fn(
            2 * n,
            2,
            |r, c| if c == 0 { d[r / 2 + 1 - r % 2] } else { noise(&mut seed) },
        );
        let both = coloured_sum_outputs(&x, &e, 20);
        let mut separate = DMatrix::<f64>::zeros(2, 2);
        for j in 0..2 {
            let v: Vec<f64> = (0..n).map(|k| e[(j, k)]).collect();
            let a = DMatrix::from_fn(n, 2, |k, c| x[(2 * k + j, c)]);
            separate += coloured_sum(&a, &v, 20);
        }
        assert!((both[(0, 1)] - both[(1, 0)]).abs() < 1e-9 * both.amax());
        assert!(
            both[(0, 0)] > 1.5 * separate[(0, 0)],
            "cross terms: {} against {}",
            both[(0, 0)],
            separate[(0, 0)]
        );
    }
}
