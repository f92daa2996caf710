//! Output error by maximum likelihood (Klein & Morelli, ch. 6): the nonlinear model (the
//! template's aircraft with the polynomial being fitted, the core's equations of motion and
//! RK4) flown with the measured controls from the measured initial state; its outputs y(θ)
//! compared with the measurements z. With the noise covariance R estimated from the residuals
//! v = z − y at each iteration (R = diag(Σₖ vₖvₖᵀ/N)), the cost
//!
//! J(θ) = ½ Σₖ vₖᵀ R⁻¹ vₖ
//!
//! is minimised by Levenberg–Marquardt on the Gauss–Newton information matrix
//! M = Σₖ Sₖᵀ R⁻¹ Sₖ, step (M + λ diag M) Δθ = Σₖ Sₖᵀ R⁻¹ vₖ, with the output sensitivities
//! Sₖ = ∂yₖ/∂θ by forward differences of the simulation. Parameters are polynomial
//! coefficients and, per output, a measurement bias (which also corrects the initial state it
//! is read from). Several manoeuvres are fitted at once (sums over all of them). The
//! Cramér–Rao bounds are √diag M⁻¹ and, corrected for coloured residuals,
//! √diag(M⁻¹ [Σⱼ Σᵢ Σₗ sᵢⱼ R̂ⱼ(i − l)/Rⱼⱼ² sₗⱼᵀ] M⁻¹) (each output's residual autocorrelation,
//! Bartlett-weighted). The simulations of one iteration's sensitivities run in parallel.

use super::data::FlightData;
use super::model::{FitAircraft, Monomial, Polynomial, Template, AXES};
use super::regression::{coloured_sum, correlation_lag};
use crate::definition::data_aircraft::MAX_CONTROLS;
use crate::sim::signal::HostSignal;
use crate::sim::{simulate, Column, Method, SimSpec};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

/// The state channels, in the model's state order (V, α, β, p, q, r, ψ, θ, φ, xe, ye, H).
const STATE_CHANNELS: [&str; 12] = [
    "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
];

/// What to fit.
#[derive(Clone, Debug)]
pub struct OeOptions {
    /// Free coefficients: (monomial, axis index into [`AXES`]).
    pub free: Vec<(Monomial, usize)>,
    /// Output channels compared (standard names: `alpha`, `q`, `V`, …).
    pub outputs: Vec<String>,
    /// Estimate a bias per output.
    pub biases: bool,
    /// Most iterations.
    pub max_iter: usize,
}

/// One estimated parameter.
#[derive(Clone, Debug, Serialize)]
pub struct Param {
    /// `Cm:alpha` or `bias:alpha`.
    pub name: String,
    /// Estimate.
    pub value: f64,
    /// Cramér–Rao bound corrected for coloured residuals.
    pub crb: f64,
    /// Cramér–Rao bound for white residuals.
    pub crb_white: f64,
    /// Start value.
    pub start: f64,
}

/// The result.
#[derive(Clone, Debug, Serialize)]
pub struct OeResult {
    /// The method: `output error` or `filter error`.
    pub method: String,
    /// The parameters.
    pub params: Vec<Param>,
    /// Estimated noise standard deviations per output.
    pub noise: Vec<(String, f64)>,
    /// Filter error's process noise: the white noise's standard deviation on each state
    /// equation, as (state, √(spectral density)), the state's unit per √s; empty for output
    /// error.
    pub process_noise: Vec<(String, f64)>,
    /// Iterations taken.
    pub iterations: usize,
    /// Cost per iteration.
    pub cost: Vec<f64>,
    /// True when the relative cost change fell below 1e-6 (or the steps below 1e-4 bounds).
    pub converged: bool,
    /// Samples used.
    pub samples: usize,
    /// Warnings.
    pub warnings: Vec<String>,
    /// The fitted polynomial.
    #[serde(skip)]
    pub poly: Polynomial,
    /// Biases by output (0 where not estimated).
    #[serde(skip)]
    pub biases: Vec<f64>,
}

/// A manoeuvre prepared for simulation.
pub struct Prepared<'a> {
    pub(super) data: &'a FlightData,
    /// The model outputs compared, in the order of `z`.
    pub(super) signals: Vec<Column>,
    /// The measurements, per output.
    pub(super) z: Vec<Vec<f64>>,
    /// The measured controls as signals of the time from the record's start.
    pub(super) inputs: Vec<(usize, HostSignal)>,
    /// The controls the inputs add to (0 where measured, else the template's default).
    pub(super) u0: Vec<f64>,
    /// The initial state (the steady start's mean).
    pub(super) x0: Vec<f64>,
    /// (state index, output index) of the outputs that are states.
    pub(super) state_of: Vec<(usize, usize)>,
    pub(super) dt: f64,
    t_end: f64,
}

/// Prepares `d` for the outputs `outputs` with the template `t`.
pub fn prepare<'a>(d: &'a FlightData, t: &Template, outputs: &[String], params: usize) -> Result<Prepared<'a>, String> {
    let mut need: Vec<&str> = outputs.iter().map(|s| s.as_str()).collect();
    need.extend(["V", "alpha", "beta", "p", "q", "r", "theta", "phi", "H"]);
    need.sort();
    need.dedup();
    d.check(&need, params)?;
    let mut signals = Vec::new();
    let mut z = Vec::new();
    for o in outputs {
        let name = d
            .sources
            .get(o)
            .filter(|s| dasmat_core::outputs::find(s).is_some())
            .unwrap_or(o);
        let id = dasmat_core::outputs::find(name)
            .map(|s| s.id)
            .ok_or_else(|| format!("output `{o}`: the model has no such output (`dasmat signals` lists them)"))?;
        signals.push(Column::Output(id));
        z.push(d.get(o)?.to_vec());
    }
    let n = d.len();
    // The initial state: the mean of the samples before the first control moves (the steady
    // flight the manoeuvre starts from), at most 2 s, at least one sample.
    let mut m = ((2.0 / d.dt()).round() as usize).clamp(1, n);
    for c in &t.controls {
        if let Some(v) = d.channels.get(c) {
            if let Some(k) = v.iter().position(|x| (x - v[0]).abs() > 1e-9 * v[0].abs().max(1e-3)) {
                m = m.min(k.max(1));
            }
        }
    }
    let first = |c: &str| -> f64 {
        d.channels
            .get(c)
            .map_or(0.0, |v| v[..m.min(n)].iter().sum::<f64>() / m.min(n) as f64)
    };
    let x0: Vec<f64> = STATE_CHANNELS.iter().map(|c| first(c)).collect();
    let state_of = outputs
        .iter()
        .enumerate()
        .filter_map(|(j, o)| STATE_CHANNELS.iter().position(|s| s == o).map(|i| (i, j)))
        .collect();
    let t0 = d.time[0];
    let mut inputs = Vec::new();
    let mut u0 = t.defaults.clone();
    for (i, c) in t.controls.iter().enumerate() {
        if let Some(v) = d.channels.get(c) {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(format!(
                    "{}: the control `{c}` has samples that are not numbers",
                    d.name
                ));
            }
            u0[i] = 0.0;
            inputs.push((
                i,
                HostSignal::table(d.time.iter().map(|x| x - t0).collect(), v.clone())?,
            ));
        }
    }
    let dt = d.dt();
    Ok(Prepared {
        data: d,
        signals,
        z,
        inputs,
        u0,
        x0,
        state_of,
        dt,
        t_end: dt * (n - 1) as f64,
    })
}

/// The model outputs (without biases) of a prepared manoeuvre.
pub fn outputs_of(ac: &FitAircraft, p: &Prepared, biases: &[f64]) -> Result<Vec<Vec<f64>>, String> {
    let mut x0 = p.x0.clone();
    for &(i, j) in &p.state_of {
        x0[i] -= biases[j];
    }
    let mut spec = SimSpec::new(x0, p.u0.clone());
    spec.inputs = p.inputs.clone();
    spec.method = Method::Rk4;
    spec.dt = p.dt;
    spec.t_end = p.t_end;
    spec.record = p.signals.clone();
    let rec = simulate::<FitAircraft, 12, MAX_CONTROLS>(ac, &spec, None, &|_| {})?;
    let n = p.data.len();
    if rec.time.len() < n || rec.data.iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(format!(
            "{}: the model's simulation ended at t = {:.2} s of {:.2} s (diverged)",
            p.data.name,
            rec.time.last().copied().unwrap_or(0.0),
            p.t_end
        ));
    }
    Ok(rec.data.into_iter().map(|c| c[..n].to_vec()).collect())
}

/// The free parameters: polynomial entries (row, axis), then `nb` output biases of `no`
/// outputs.
pub(super) struct Setup<'t> {
    pub(super) t: &'t Template,
    pub(super) rows: Vec<(usize, usize)>,
    pub(super) nb: usize,
    pub(super) no: usize,
}

impl<'t> Setup<'t> {
    /// The setup, the start polynomial with the free rows added, θ and the names.
    pub(super) fn new(
        t: &'t Template,
        start: &Polynomial,
        opt: &OeOptions,
    ) -> (Self, Polynomial, Vec<f64>, Vec<String>) {
        let mut poly = start.clone();
        let mut rows = Vec::new();
        let mut names = Vec::new();
        for (m, a) in &opt.free {
            let r = poly.row_or_add(m);
            rows.push((r, *a));
            names.push(format!("{}:{}", AXES[*a], m.name));
        }
        let mut th: Vec<f64> = rows.iter().map(|&(r, a)| poly.coef[r][a]).collect();
        let nb = if opt.biases { opt.outputs.len() } else { 0 };
        for o in opt.outputs.iter().take(nb) {
            names.push(format!("bias:{o}"));
            th.push(0.0);
        }
        (
            Self {
                t,
                rows,
                nb,
                no: opt.outputs.len(),
            },
            poly,
            th,
            names,
        )
    }
}

/// Everything one evaluation of θ gives: model outputs (biases added) per manoeuvre.
fn predict(s: &Setup, base: &Polynomial, preps: &[Prepared], th: &[f64]) -> Result<Vec<Vec<Vec<f64>>>, String> {
    let (poly, b) = s.split_on(base, th);
    let ac = s.t.with(&poly);
    preps
        .iter()
        .map(|p| {
            let mut y = outputs_of(&ac, p, &b)?;
            for (j, yj) in y.iter_mut().enumerate() {
                yj.iter_mut().for_each(|v| *v += b[j]);
            }
            Ok(y)
        })
        .collect()
}

impl Setup<'_> {
    /// The polynomial and the output biases of θ.
    pub(super) fn split_on(&self, base: &Polynomial, th: &[f64]) -> (Polynomial, Vec<f64>) {
        let mut poly = base.clone();
        for (k, &(r, a)) in self.rows.iter().enumerate() {
            poly.coef[r][a] = th[k];
        }
        let mut b = vec![0.0; self.no];
        if self.nb > 0 {
            b.copy_from_slice(&th[self.rows.len()..]);
        }
        (poly, b)
    }
}

fn cost(preps: &[Prepared], y: &[Vec<Vec<f64>>], rinv: &[f64]) -> f64 {
    let mut j = 0.0;
    for (p, yp) in preps.iter().zip(y) {
        for (o, (zo, yo)) in p.z.iter().zip(yp).enumerate() {
            j += 0.5 * rinv[o] * zo.iter().zip(yo).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
        }
    }
    j
}

fn noise_of(preps: &[Prepared], y: &[Vec<Vec<f64>>], no: usize) -> Vec<f64> {
    let mut r = vec![0.0; no];
    let mut n = 0usize;
    for (p, yp) in preps.iter().zip(y) {
        n += p.data.len();
        for (o, (zo, yo)) in p.z.iter().zip(yp).enumerate() {
            r[o] += zo.iter().zip(yo).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
        }
    }
    r.iter().map(|v| (v / n as f64).max(1e-30)).collect()
}

/// Fits by output error, starting from the polynomial `start`.
pub fn fit(data: &[FlightData], t: &Template, start: &Polynomial, opt: &OeOptions) -> Result<OeResult, String> {
    if data.is_empty() {
        return Err("output error: no flight data".into());
    }
    if opt.outputs.is_empty() {
        return Err("output error: no outputs to compare (give e.g. alpha, q, theta, V)".into());
    }
    let (s, base, mut th, names) = Setup::new(t, start, opt);
    let np = th.len();
    let preps: Vec<Prepared> = data
        .iter()
        .map(|d| prepare(d, t, &opt.outputs, np))
        .collect::<Result<_, _>>()?;
    let samples: usize = preps.iter().map(|p| p.data.len()).sum();
    let no = opt.outputs.len();
    if samples <= np * 10 {
        return Err(format!(
            "output error: {samples} samples for {np} parameters; give at least 10 samples per parameter"
        ));
    }
    let start_th = th.clone();
    let mut y = predict(&s, &base, &preps, &th).map_err(|e| format!("output error, the start model: {e}"))?;
    let mut r = noise_of(&preps, &y, no);
    let mut lambda = 1e-3;
    let mut costs = Vec::new();
    let mut converged = false;
    let mut warnings = Vec::new();
    let mut iterations = 0;
    let mut info = DMatrix::<f64>::zeros(np, np);
    let mut sens: Vec<Vec<Vec<Vec<f64>>>> = Vec::new();
    for it in 0..opt.max_iter.max(1) {
        iterations = it + 1;
        let rinv: Vec<f64> = r.iter().map(|v| 1.0 / v).collect();
        let j0 = cost(&preps, &y, &rinv);
        costs.push(j0);
        // Sensitivities by forward differences.
        sens = (0..np)
            .into_par_iter()
            .map(|i| {
                let h = 1e-5 * th[i].abs().max(1e-2);
                let mut tp = th.clone();
                tp[i] += h;
                let yp = predict(&s, &base, &preps, &tp)?;
                Ok(yp
                    .iter()
                    .zip(&y)
                    .map(|(a, b)| {
                        a.iter()
                            .zip(b)
                            .map(|(ao, bo)| ao.iter().zip(bo).map(|(x, z)| (x - z) / h).collect())
                            .collect()
                    })
                    .collect())
            })
            .collect::<Result<_, String>>()?;
        info = DMatrix::<f64>::zeros(np, np);
        let mut grad = DVector::<f64>::zeros(np);
        for (m, p) in preps.iter().enumerate() {
            for o in 0..no {
                for k in 0..p.data.len() {
                    let v = p.z[o][k] - y[m][o][k];
                    for a in 0..np {
                        let sa = sens[a][m][o][k] * rinv[o];
                        grad[a] += sa * v;
                        for b in a..np {
                            info[(a, b)] += sa * sens[b][m][o][k];
                        }
                    }
                }
            }
        }
        for a in 0..np {
            for b in 0..a {
                info[(a, b)] = info[(b, a)];
            }
        }
        if info.clone().cholesky().is_none() {
            return Err(format!(
                "output error: the parameters are not identifiable from these data (the information matrix is singular): the manoeuvres do not excite {}; fly inputs that do or fix those parameters",
                (0..np).filter(|&a| info[(a, a)] <= 1e-12 * info.diagonal().max()).map(|a| names[a].clone()).collect::<Vec<_>>().join(", ")
            ));
        }
        // Levenberg–Marquardt: shrink the step until the cost falls.
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = info.clone();
            for i in 0..np {
                a[(i, i)] *= 1.0 + lambda;
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&grad)) else {
                lambda *= 10.0;
                continue;
            };
            let tn: Vec<f64> = th.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            match predict(&s, &base, &preps, &tn) {
                Ok(yn) if cost(&preps, &yn, &rinv) < j0 => {
                    let dj = (j0 - cost(&preps, &yn, &rinv)) / j0;
                    let inv = info.clone().try_inverse().unwrap_or_else(|| DMatrix::identity(np, np));
                    let small = (0..np).all(|i| step[i].abs() < 1e-4 * inv[(i, i)].abs().sqrt().max(1e-300));
                    th = tn;
                    y = yn;
                    lambda = (lambda / 10.0).max(1e-9);
                    accepted = true;
                    if dj < 1e-6 || small {
                        converged = true;
                    }
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        r = noise_of(&preps, &y, no);
        if !accepted {
            // No step lowers the cost: at the minimum within the differences' accuracy.
            converged = true;
        }
        if converged {
            break;
        }
    }
    if !converged {
        warnings.push(format!(
            "output error did not converge in {iterations} iterations; the estimates are the last iterate (raise max_iter or start from an equation-error fit)"
        ));
    }
    // Bounds at the estimate, with the final R.
    let rinv: Vec<f64> = r.iter().map(|v| 1.0 / v).collect();
    let minv = info
        .clone()
        .try_inverse()
        .ok_or("output error: the information matrix is singular at the estimate")?;
    let mut mid = DMatrix::<f64>::zeros(np, np);
    for (m, p) in preps.iter().enumerate() {
        let n = p.data.len();
        for o in 0..no {
            let v: Vec<f64> = (0..n).map(|k| p.z[o][k] - y[m][o][k]).collect();
            let lag = correlation_lag(&v);
            let sm = DMatrix::from_fn(n, np, |k, a| sens[a][m][o][k] * rinv[o]);
            mid += coloured_sum(&sm, &v, lag);
        }
    }
    let cov = &minv * mid * &minv;
    let (poly, biases) = s.split_on(&base, &th);
    let params = (0..np)
        .map(|i| Param {
            name: names[i].clone(),
            value: th[i],
            crb: cov[(i, i)].max(0.0).sqrt().max(minv[(i, i)].max(0.0).sqrt()),
            crb_white: minv[(i, i)].max(0.0).sqrt(),
            start: start_th[i],
        })
        .collect();
    Ok(OeResult {
        method: "output error".into(),
        params,
        noise: opt.outputs.iter().cloned().zip(r.iter().map(|v| v.sqrt())).collect(),
        process_noise: vec![],
        iterations,
        cost: costs,
        converged,
        samples,
        warnings,
        poly,
        biases,
    })
}
