//! Stepwise regression (Klein & Morelli, ch. 5): the model structure of one coefficient chosen
//! from candidate regressors by partial F, stopped by the predicted squared error.
//!
//! Starting from the bias term alone, each step enters the candidate with the largest partial F
//!
//! F = (SSE(S) − SSE(S ∪ j)) / (SSE(S ∪ j)/(N − p − 1)),
//!
//! when F ≥ F_in and it lowers the predicted squared error
//!
//! PSE = SSE/N + σ²_max p/N,   σ²_max = (1/N) Σ (zₖ − z̄)²,
//!
//! then removes any entered regressor whose partial F has fallen below F_out. F_in = F_out is
//! the (1 − significance) quantile of F(1, ∞) = χ²(1) by default. The search runs on the Gram
//! matrix of the normalised candidates (one pass over the data, then p × p Cholesky solves), so
//! its cost does not grow with the record length; the chosen model is then fitted on the data
//! themselves by QR ([`super::regression::least_squares`]).

use super::regression::{correlations, least_squares, LsFit};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// The (1 − a) quantile of χ²(1), i.e. z²(1 − a/2) (Abramowitz & Stegun 26.2.23, |error| in z
/// below 4.5e-4).
pub fn f_threshold(significance: f64) -> f64 {
    let p = (significance / 2.0).clamp(1e-300, 0.5);
    let t = (-2.0 * p.ln()).sqrt();
    let z = t
        - (2.515517 + 0.802853 * t + 0.010328 * t * t) / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
    z * z
}

/// One step of the search.
#[derive(Clone, Debug, Serialize)]
pub struct Step {
    /// "enter" or "remove".
    pub action: &'static str,
    /// The regressor.
    pub regressor: String,
    /// Its partial F.
    pub f: f64,
    /// PSE after the step.
    pub pse: f64,
}

/// The outcome of a stepwise search.
#[derive(Clone, Debug)]
pub struct Selection {
    /// Chosen candidate indices (into the candidate list), in entry order.
    pub chosen: Vec<usize>,
    /// The fit of bias + chosen (θ₀ first).
    pub fit: LsFit,
    /// PSE of the final model.
    pub pse: f64,
    /// The steps taken.
    pub steps: Vec<Step>,
    /// Candidates left out because they do not vary or duplicate others.
    pub unusable: Vec<usize>,
    /// Correlation coefficients of the chosen regressors (bias excluded), row-major.
    pub correlation: DMatrix<f64>,
    /// Usable candidates left out because they are linear combinations of the chosen ones.
    pub collinear: Vec<usize>,
}

/// Options of the search.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// F to enter.
    pub f_in: f64,
    /// F to stay.
    pub f_out: f64,
}

struct Gram {
    g: DMatrix<f64>,
    xz: DVector<f64>,
    zz: f64,
}

impl Gram {
    /// SSE of z on the columns `s` (0 = bias), or None if they are dependent.
    fn sse(&self, s: &[usize]) -> Option<f64> {
        let p = s.len();
        let gs = DMatrix::from_fn(p, p, |i, j| self.g[(s[i], s[j])]);
        let b = DVector::from_fn(p, |i, _| self.xz[s[i]]);
        let ch = gs.cholesky()?;
        let l = ch.l();
        // Dependent columns show as a tiny pivot relative to the column's own norm.
        if (0..p).any(|i| l[(i, i)] * l[(i, i)] < 1e-10 * self.g[(s[i], s[i])]) {
            return None;
        }
        let th = ch.solve(&b);
        Some((self.zz - b.dot(&th)).max(0.0))
    }
}

/// Stepwise selection of the columns of `cand` (N × m, no bias column) for z.
pub fn stepwise(cand: &DMatrix<f64>, z: &[f64], opt: Options) -> Result<Selection, String> {
    let (n, m) = cand.shape();
    if n < 3 {
        return Err("stepwise regression needs data".into());
    }
    // Normalised columns (bias first): centred-free scaling by the RMS keeps the Gram matrix
    // well conditioned for monomials of very different sizes.
    let mut scale = vec![1.0; m + 1];
    let mut unusable = Vec::new();
    for j in 0..m {
        let c = cand.column(j);
        let mean = c.sum() / n as f64;
        let rms = (c.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        let sd = (c.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64).sqrt();
        if sd.is_nan() || sd <= 1e-9 * rms.max(1e-300) || rms.is_nan() || rms <= 0.0 {
            unusable.push(j);
        } else {
            scale[j + 1] = 1.0 / rms;
        }
    }
    let mut xs = DMatrix::<f64>::zeros(n, m + 1);
    xs.column_mut(0).fill(1.0);
    for j in 0..m {
        let k = scale[j + 1];
        for (d, s) in xs.column_mut(j + 1).iter_mut().zip(cand.column(j).iter()) {
            *d = s * k;
        }
    }
    let zv = DVector::from_column_slice(z);
    let gram = Gram {
        g: xs.tr_mul(&xs),
        xz: xs.tr_mul(&zv),
        zz: zv.norm_squared(),
    };
    let mean = z.iter().sum::<f64>() / n as f64;
    let s2max = z.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
    let pse = |sse: f64, p: usize| sse / n as f64 + s2max * p as f64 / n as f64;
    let mut set: Vec<usize> = vec![0];
    let mut sse = gram.sse(&set).ok_or("the bias term alone cannot be fitted")?;
    let mut steps = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for _ in 0..(4 * m + 4) {
        // Entry.
        let p = set.len();
        let mut best: Option<(usize, f64, f64)> = None;
        for j in 1..=m {
            if set.contains(&j) || unusable.contains(&(j - 1)) || n <= p + 2 {
                continue;
            }
            let mut s = set.clone();
            s.push(j);
            let Some(e) = gram.sse(&s) else { continue };
            let f = (sse - e) / (e.max(1e-300) / (n - p - 1) as f64);
            if best.is_none_or(|b| f > b.1) {
                best = Some((j, f, e));
            }
        }
        let Some((j, f, e)) = best else { break };
        if f < opt.f_in || pse(e, p + 1) >= pse(sse, p) {
            break;
        }
        set.push(j);
        let mut key = set.clone();
        key.sort();
        if !seen.insert(key) {
            set.pop();
            break;
        }
        sse = e;
        steps.push(Step {
            action: "enter",
            regressor: format!("#{}", j - 1),
            f,
            pse: pse(sse, set.len()),
        });
        // Removal.
        loop {
            let p = set.len();
            let mut worst: Option<(usize, f64, f64)> = None;
            for (i, &c) in set.iter().enumerate().skip(1) {
                let s: Vec<usize> = set.iter().copied().filter(|&x| x != c).collect();
                let Some(e) = gram.sse(&s) else { continue };
                let f = (e - sse) / (sse.max(1e-300) / (n - p) as f64);
                if worst.is_none_or(|w| f < w.1) {
                    worst = Some((i, f, e));
                }
            }
            match worst {
                Some((i, f, e)) if f < opt.f_out => {
                    let c = set.remove(i);
                    sse = e;
                    steps.push(Step {
                        action: "remove",
                        regressor: format!("#{}", c - 1),
                        f,
                        pse: pse(sse, set.len()),
                    });
                }
                _ => break,
            }
        }
    }
    let chosen: Vec<usize> = set.iter().skip(1).map(|c| c - 1).collect();
    let collinear: Vec<usize> = (1..=m)
        .filter(|j| !set.contains(j) && !unusable.contains(&(j - 1)))
        .filter(|&j| {
            let mut s = set.clone();
            s.push(j);
            gram.sse(&s).is_none()
        })
        .map(|j| j - 1)
        .collect();
    let mut x = DMatrix::<f64>::zeros(n, chosen.len() + 1);
    x.column_mut(0).fill(1.0);
    for (i, &c) in chosen.iter().enumerate() {
        x.column_mut(i + 1).copy_from(&cand.column(c));
    }
    let fit = least_squares(&x, z)?;
    let sse_final: f64 = fit.residuals.iter().map(|v| v * v).sum();
    let correlation = correlations(&x.columns(1, chosen.len()).into_owned());
    Ok(Selection {
        pse: pse(sse_final, chosen.len() + 1),
        chosen,
        fit,
        steps,
        unusable,
        correlation,
        collinear,
    })
}
