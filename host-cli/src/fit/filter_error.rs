//! Filter error: maximum likelihood with process noise (Maine & Iliff; Klein & Morelli ch. 6;
//! Jategaonkar's "mixed formulation"). In turbulence the aircraft's motion is not a function of
//! the controls alone, so output error's residuals carry the gusts' effect and its estimates are
//! biased. Filter error puts a steady-state Kalman filter in the loop: the nonlinear model is
//! flown from sample to sample from the filter's corrected state, and the residuals are the
//! innovations, white when the model is right.
//!
//! Model, per manoeuvre (sample interval Δt, controls held over a step):
//!
//! x̃ₖ₊₁ = x̂ₖ + ∫ f(x, uₖ; θ) dt (RK4),  ỹₖ = h(x̃ₖ, uₖ; θ) + b,  νₖ = zₖ − ỹₖ,
//! x̂ₖ = x̃ₖ + K νₖ,
//!
//! the state extended by the rotary gusts p_g, q_g, r_g (first-order, the Dryden time constants,
//! entering the aerodynamics as the core's rotary wind), white process noise of density F Fᵀ as
//! the turbulence drives it (see [`Plan::for_outputs`]: on V̇, on α̇ and through it on q_g, on β̇
//! and through it on r_g, on p_g) and white measurement noise G Gᵀ = diag(gⱼ²). The gain is
//! the steady-state Kalman gain of the model linearized at the start of the record (A = ∂f/∂x,
//! C = ∂h/∂x over the filtered states V, α, q, θ, q_g and β, p, r, φ, p_g, r_g; Φ = e^{AΔt},
//! Q = ½(Φ F Fᵀ Φᵀ + F Fᵀ)Δt): the a-priori covariance P
//! solves P = Φ P (I + Cᵀ(GGᵀ)⁻¹C P)⁻¹ Φᵀ + Q (structure-preserving doubling), the innovation
//! covariance is S = C P Cᵀ + G Gᵀ and K = P Cᵀ S⁻¹.
//!
//! The negative log-likelihood L = ½ Σₖ νₖᵀ S⁻¹ νₖ + ½ N ln det S is minimized over β = (θ,
//! b, ln f, κ, ln g) by Levenberg–Marquardt on the Fisher information
//! Mₐ₆ = Σₖ ∂νₖᵀ/∂βₐ S⁻¹ ∂νₖ/∂β₆ + ½ N tr(S⁻¹ ∂S/∂βₐ S⁻¹ ∂S/∂β₆), the sensitivities by forward
//! differences of whole filter runs. The Cramér–Rao bounds are √diag M⁻¹, and corrected for
//! coloured innovations as output error's are (the whitened innovations' autocorrelation).

use super::data::FlightData;
use super::model::{FitAircraft, Polynomial, Template};
use super::output_error::{prepare, OeOptions, OeResult, Param, Prepared, Setup};
use super::regression::{coloured_sum_outputs, correlation_lag};
use crate::definition::data_aircraft::MAX_CONTROLS;
use crate::sim::Column;
use dasmat_core::math::Vec3;
use dasmat_core::wind::WindInput;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// The filter's states by name: the model's twelve, then the rotary gusts p_g, q_g, r_g.
pub const STATES: [&str; NA] = [
    "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H", "p_gust", "q_gust", "r_gust",
];
/// The filter's state size.
const NA: usize = 15;
/// The outputs that tell of the lateral-directional motion; every other is longitudinal.
const LATERAL_OUTPUTS: [&str; 6] = ["beta", "p", "r", "phi", "psi", "Ay"];

/// One white process noise: standard deviation f (per √s, estimated as ln f) on the state
/// equation of `state`, and, where `gust` names a rotary gust, the same noise driving that
/// gust's equation as κ f / τ (κ estimated too).
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// The state whose equation the noise enters (index into [`STATES`]).
    pub state: usize,
    /// The rotary gust the same noise drives, with κ's start value.
    pub gust: Option<(usize, f64)>,
}

/// Which states the filter corrects and which noises drive them.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The corrected states (indices into [`STATES`]).
    pub filtered: Vec<usize>,
    /// The process noises (their states among `filtered`).
    pub noises: Vec<Source>,
}

impl Plan {
    /// The plan for `outputs`: the longitudinal states (V, α, q, θ, q_g) when an output is
    /// longitudinal, the lateral ones (β, p, r, φ, p_g, r_g) when one is lateral. The noises
    /// follow the Dryden model (MIL-F-8785C) with the vertical and lateral gusts' rates white:
    /// one on V̇ (u̇_g); one on α̇ (−ẇ_g/V) that also drives q_g = (s/V)/(1 + τ_q s) w_g, i.e.
    /// q̇_g = (κ_q ξ_α − q_g)/τ_q with κ_q = −1; one on β̇ (−v̇_g/V) that drives
    /// r_g = −(s/V)/(1 + τ_r s) v_g (κ_r = +1); and p_g's own.
    pub fn for_outputs(outputs: &[String]) -> Self {
        let lat = outputs.iter().any(|o| LATERAL_OUTPUTS.contains(&o.as_str()));
        let lon = outputs.iter().any(|o| !LATERAL_OUTPUTS.contains(&o.as_str()));
        let mut filtered = Vec::new();
        let mut noises = Vec::new();
        if lon {
            filtered.extend([0, 1, 4, 7, 13]);
            noises.push(Source { state: 0, gust: None });
            noises.push(Source {
                state: 1,
                gust: Some((13, -1.0)),
            });
        }
        if lat {
            filtered.extend([2, 3, 5, 8, 12, 14]);
            noises.push(Source {
                state: 2,
                gust: Some((14, 1.0)),
            });
            noises.push(Source { state: 12, gust: None });
        }
        Self { filtered, noises }
    }

    /// The states of one axis the outputs leave open loop (flown without the filter's
    /// corrections), with the outputs that would filter them; None when both axes are filtered.
    fn open_loop(&self) -> Option<(&'static str, &'static str)> {
        match (self.filtered.contains(&0), self.filtered.contains(&2)) {
            (true, false) => Some(("lateral-directional (β, p, r, φ)", "beta, p, r, phi")),
            (false, true) => Some(("longitudinal (V, α, q, θ)", "V, alpha, q, theta")),
            _ => None,
        }
    }

    /// The process-noise parameters: ln f of each noise, then κ of each coupled gust.
    fn parameters(&self) -> usize {
        self.noises.len() + self.couplings()
    }

    fn couplings(&self) -> usize {
        self.noises.iter().filter(|n| n.gust.is_some()).count()
    }
}

/// One filter run over a manoeuvre: the innovations (outputs × samples) and their covariance.
struct Run {
    nu: DMatrix<f64>,
    s: DMatrix<f64>,
}

/// e^{M} by scaling and squaring of the Taylor series.
fn expm(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    let norm = m.abs().row_sum().max();
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.25 {
        scale *= 0.5;
        squarings += 1;
    }
    let a = m * scale;
    let mut term = DMatrix::<f64>::identity(n, n);
    let mut sum = term.clone();
    for k in 1..=12 {
        term = &term * &a / k as f64;
        sum += &term;
    }
    for _ in 0..squarings {
        sum = &sum * &sum;
    }
    sum
}

/// The stabilizing solution P of the filter's Riccati equation
/// P = Φ P (I + Cᵀ R⁻¹ C P)⁻¹ Φᵀ + Q by the structure-preserving doubling algorithm (Chu, Fan
/// and Lin, 2005), which converges quadratically; None if it does not (the noisy states are
/// not detectable through the outputs).
pub fn steady_state_covariance(
    phi: &DMatrix<f64>,
    c: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = phi.nrows();
    let rinv = r.clone().try_inverse()?;
    let id = DMatrix::<f64>::identity(n, n);
    let mut a = phi.transpose();
    let mut g = c.transpose() * rinv * c;
    let mut h = q.clone();
    for _ in 0..80 {
        let w = (&id + &g * &h).try_inverse()?;
        let aw = &a * &w;
        let a1 = &aw * &a;
        let g1 = &g + &aw * &g * a.transpose();
        let h1 = &h + a.transpose() * &h * &w * &a;
        let change = (&h1 - &h).norm();
        let size = h1.norm();
        a = a1;
        g = g1;
        h = h1;
        if !size.is_finite() {
            return None;
        }
        if change <= 1e-12 * size.max(1e-300) {
            return Some((&h + h.transpose()) * 0.5);
        }
    }
    None
}

/// The parameters of one evaluation, split: the polynomial, output biases, process noise per
/// source, the gusts' couplings κ and measurement noise per output (standard deviations).
struct Split {
    poly: Polynomial,
    b: Vec<f64>,
    f: Vec<f64>,
    kappa: Vec<f64>,
    g: Vec<f64>,
}

fn split(s: &Setup, base: &Polynomial, beta: &[f64], plan: &Plan) -> Split {
    let np = s.rows.len() + s.nb;
    let (poly, b) = s.split_on(base, &beta[..np]);
    let (nf, nq) = (plan.noises.len(), plan.parameters());
    Split {
        poly,
        b,
        f: beta[np..np + nf].iter().map(|v| v.exp()).collect(),
        kappa: beta[np + nf..np + nq].to_vec(),
        g: beta[np + nq..].iter().map(|v| v.exp()).collect(),
    }
}

fn controls_at(p: &Prepared, t: f64) -> [f64; MAX_CONTROLS] {
    let mut u = [0.0; MAX_CONTROLS];
    for (i, v) in p.u0.iter().enumerate().take(MAX_CONTROLS) {
        u[i] = *v;
    }
    for (i, sig) in &p.inputs {
        if *i < MAX_CONTROLS {
            u[*i] += sig.value(t);
        }
    }
    u
}

/// The rotary gusts of the filter's state as wind input.
fn wind(x: &[f64; NA]) -> WindInput<f64> {
    WindInput {
        rotary: Vec3::new(x[12], x[13], x[14]),
        ..WindInput::CALM
    }
}

fn model_state(x: &[f64; NA]) -> [f64; 12] {
    core::array::from_fn(|i| x[i])
}

fn outputs(ac: &FitAircraft, p: &Prepared, x: &[f64; NA], u: &[f64; MAX_CONTROLS]) -> Result<Vec<f64>, String> {
    let xm = model_state(x);
    let e = ac.evaluate(&xm, u, &wind(x)).map_err(|e| e.to_string())?;
    let o = ac.observe(&xm, &e);
    Ok(p.signals
        .iter()
        .map(|c| match c {
            Column::Output(id) => o.get(*id),
            _ => f64::NAN,
        })
        .collect())
}

/// ẋ of the filter's state: the model's equations with the rotary gusts as wind, the gusts
/// first-order Markov processes with the Dryden filters' time constants `tau` (s).
fn derivatives(ac: &FitAircraft, x: &[f64; NA], u: &[f64; MAX_CONTROLS], tau: &[f64; 3]) -> Result<[f64; NA], String> {
    let d = ac
        .derivatives(&model_state(x), u, &wind(x))
        .map_err(|e| e.to_string())?;
    Ok(core::array::from_fn(
        |i| if i < 12 { d[i] } else { -x[i] / tau[i - 12] },
    ))
}

fn rk4(ac: &FitAircraft, x: &[f64; NA], u: &[f64; MAX_CONTROLS], tau: &[f64; 3], dt: f64) -> Result<[f64; NA], String> {
    let f = |x: &[f64; NA]| derivatives(ac, x, u, tau);
    let add = |a: &[f64; NA], k: &[f64; NA], h: f64| -> [f64; NA] { core::array::from_fn(|i| a[i] + h * k[i]) };
    let k1 = f(x)?;
    let k2 = f(&add(x, &k1, 0.5 * dt))?;
    let k3 = f(&add(x, &k2, 0.5 * dt))?;
    let k4 = f(&add(x, &k3, dt))?;
    Ok(core::array::from_fn(|i| {
        x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    }))
}

/// The Dryden rotary gusts' time constants at airspeed `v` (m/s) and span `b` (m): 4b/(πV) for
/// p_g and q_g, 3b/(πV) for r_g (MIL-F-8785C).
fn gust_time_constants(v: f64, b: f64) -> [f64; 3] {
    let k = b / (std::f64::consts::PI * v.max(1.0));
    [4.0 * k, 4.0 * k, 3.0 * k]
}

/// The steady-state gain and innovation covariance of the model linearized at (x, u).
fn gain(
    ac: &FitAircraft,
    p: &Prepared,
    plan: &Plan,
    x: &[f64; NA],
    u: &[f64; MAX_CONTROLS],
    tau: &[f64; 3],
    sp: &Split,
) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    let nf = plan.filtered.len();
    let ny = p.z.len();
    let mut a = DMatrix::<f64>::zeros(nf, nf);
    let mut c = DMatrix::<f64>::zeros(ny, nf);
    for (j, &sj) in plan.filtered.iter().enumerate() {
        let e = 1e-6 * x[sj].abs().max(1e-2);
        let e = if sj >= 12 { 1e-6 } else { e };
        let (mut x1, mut x2) = (*x, *x);
        x1[sj] += e;
        x2[sj] -= e;
        let d1 = derivatives(ac, &x1, u, tau)?;
        let d2 = derivatives(ac, &x2, u, tau)?;
        for (i, &si) in plan.filtered.iter().enumerate() {
            a[(i, j)] = (d1[si] - d2[si]) / (2.0 * e);
        }
        let (y1, y2) = (outputs(ac, p, &x1, u)?, outputs(ac, p, &x2, u)?);
        for (i, (a1, a2)) in y1.iter().zip(&y2).enumerate() {
            c[(i, j)] = (a1 - a2) / (2.0 * e);
        }
    }
    let phi = expm(&(a * p.dt));
    // Qc = Σ F Fᵀ over the noises, F the noise's column (f on its state, κ f/τ on its gust).
    let mut qc = DMatrix::<f64>::zeros(nf, nf);
    let at = |s: usize| plan.filtered.iter().position(|&x| x == s);
    let mut kappa = sp.kappa.iter();
    for (src, f) in plan.noises.iter().zip(&sp.f) {
        let mut col = DVector::<f64>::zeros(nf);
        if let Some(i) = at(src.state) {
            col[i] = *f;
        }
        if let Some((gust, _)) = src.gust {
            let k = kappa.next().copied().unwrap_or(0.0);
            if let Some(i) = at(gust) {
                col[i] = k * f / tau[gust - 12];
            }
        }
        qc += &col * col.transpose();
    }
    let q = (&phi * &qc * phi.transpose() + &qc) * (0.5 * p.dt);
    let r = DMatrix::from_diagonal(&DVector::from_iterator(ny, sp.g.iter().map(|g| g * g)));
    let pm = steady_state_covariance(&phi, &c, &q, &r).ok_or_else(|| {
        format!(
            "{}: filter error: the Kalman filter has no steady state: the outputs do not observe the states {}; compare outputs that do (e.g. alpha, q, theta for the longitudinal motion, beta, p, r, phi for the lateral)",
            p.data.name,
            plan.filtered.iter().map(|&i| STATES[i]).collect::<Vec<_>>().join(", ")
        )
    })?;
    let s = &c * &pm * c.transpose() + &r;
    let sinv = s
        .clone()
        .try_inverse()
        .ok_or_else(|| format!("{}: filter error: singular innovation covariance", p.data.name))?;
    let k = &pm * c.transpose() * sinv;
    Ok((k, s))
}

/// Runs the filter over one manoeuvre.
fn run_one(t: &Template, p: &Prepared, plan: &Plan, sp: &Split) -> Result<Run, String> {
    let ac = t.with(&sp.poly);
    let mut x: [f64; NA] = core::array::from_fn(|i| p.x0.get(i).copied().unwrap_or(0.0));
    let tau = gust_time_constants(x[0], ac.geometry.span);
    for &(i, j) in &p.state_of {
        x[i] -= sp.b[j];
    }
    let n = p.data.len();
    let ny = p.z.len();
    let u0 = controls_at(p, 0.0);
    let (k, s) = gain(&ac, p, plan, &x, &u0, &tau, sp)?;
    let mut nu = DMatrix::<f64>::zeros(ny, n);
    for step in 0..n {
        let u = controls_at(p, step as f64 * p.dt);
        let y = outputs(&ac, p, &x, &u)
            .map_err(|e| format!("{}: filter error at t = {:.2} s: {e}", p.data.name, step as f64 * p.dt))?;
        for (j, (z, (yj, bj))) in p.z.iter().zip(y.iter().zip(&sp.b)).enumerate() {
            nu[(j, step)] = z[step] - yj - bj;
        }
        let corr = &k * nu.column(step);
        for (i, &si) in plan.filtered.iter().enumerate() {
            x[si] += corr[i];
        }
        if x.iter().any(|v| !v.is_finite()) || nu.column(step).iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "{}: the filter diverged at t = {:.2} s (check the data's units and signs, or start from an equation-error fit)",
                p.data.name,
                step as f64 * p.dt
            ));
        }
        if step + 1 < n {
            x = rk4(&ac, &x, &u, &tau, p.dt)
                .map_err(|e| format!("{}: filter error at t = {:.2} s: {e}", p.data.name, step as f64 * p.dt))?;
        }
    }
    Ok(Run { nu, s })
}

fn run_all(t: &Template, preps: &[Prepared], plan: &Plan, sp: &Split) -> Result<Vec<Run>, String> {
    preps.iter().map(|p| run_one(t, p, plan, sp)).collect()
}

/// L = Σ over manoeuvres of ½ Σₖ νₖᵀ S⁻¹ νₖ + ½ N ln det S.
fn neg_log_likelihood(runs: &[Run]) -> Option<f64> {
    let mut l = 0.0;
    for r in runs {
        let ch = r.s.clone().cholesky()?;
        let w = ch.l().solve_lower_triangular(&r.nu)?;
        let logdet: f64 = 2.0 * ch.l().diagonal().iter().map(|d| d.ln()).sum::<f64>();
        l += 0.5 * w.norm_squared() + 0.5 * r.nu.ncols() as f64 * logdet;
    }
    l.is_finite().then_some(l)
}

/// ∂ν/∂β and ∂S/∂β of one manoeuvre's run.
type RunDerivative = (DMatrix<f64>, DMatrix<f64>);

/// The derivatives of the runs with respect to each parameter (forward differences).
struct Sens {
    /// Indexed by parameter, then by manoeuvre.
    d: Vec<Vec<RunDerivative>>,
}

/// What every evaluation needs: the template, the free parameters, the manoeuvres and the
/// filter's plan.
struct Problem<'a> {
    t: &'a Template,
    s: Setup<'a>,
    base: Polynomial,
    preps: Vec<Prepared<'a>>,
    plan: Plan,
    /// Coefficients and biases (before the noise parameters).
    coefficients: usize,
}

impl Problem<'_> {
    fn runs(&self, beta: &[f64]) -> Result<Vec<Run>, String> {
        run_all(
            self.t,
            &self.preps,
            &self.plan,
            &split(&self.s, &self.base, beta, &self.plan),
        )
    }

    fn sensitivities(&self, beta: &[f64], runs: &[Run]) -> Result<Sens, String> {
        let d = (0..beta.len())
            .into_par_iter()
            .map(|i| {
                // Coefficients and biases: a relative step; log noise parameters and the
                // gusts' couplings: absolute.
                let h = if i < self.coefficients {
                    1e-5 * beta[i].abs().max(1e-2)
                } else {
                    1e-4
                };
                let mut bp = beta.to_vec();
                bp[i] += h;
                let rp = self.runs(&bp)?;
                Ok(rp
                    .iter()
                    .zip(runs)
                    .map(|(a, b)| ((&a.nu - &b.nu) / h, (&a.s - &b.s) / h))
                    .collect())
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(Sens { d })
    }
}

/// The Fisher information, the gradient of L, and the coloured-innovation middle matrix of
/// the bounds.
fn information(runs: &[Run], sens: &Sens, coloured: bool) -> Option<(DMatrix<f64>, DVector<f64>, DMatrix<f64>)> {
    let np = sens.d.len();
    let mut info = DMatrix::<f64>::zeros(np, np);
    let mut grad = DVector::<f64>::zeros(np);
    let mut mid = DMatrix::<f64>::zeros(np, np);
    for (m, r) in runs.iter().enumerate() {
        let n = r.nu.ncols();
        let ny = r.nu.nrows();
        let ch = r.s.clone().cholesky()?;
        let l = ch.l();
        let sinv = ch.inverse();
        let eps = l.solve_lower_triangular(&r.nu)?;
        // Whitened sensitivities: one column per parameter, samples × outputs as rows.
        let mut x = DMatrix::<f64>::zeros(n * ny, np);
        let mut ts = Vec::with_capacity(np);
        for a in 0..np {
            let (dnu, ds) = &sens.d[a][m];
            let w = l.solve_lower_triangular(dnu)?;
            for k in 0..n {
                for j in 0..ny {
                    x[(k * ny + j, a)] = w[(j, k)];
                }
            }
            ts.push(&sinv * ds);
        }
        let e = DVector::from_iterator(
            n * ny,
            (0..n)
                .flat_map(|k| (0..ny).map(move |j| (k, j)))
                .map(|(k, j)| eps[(j, k)]),
        );
        let xtx = x.transpose() * &x;
        info += &xtx;
        let g_nu = x.transpose() * &e;
        let cmat = &r.nu * r.nu.transpose();
        let sc = &sinv * &cmat;
        let mut trace = DMatrix::<f64>::zeros(np, np);
        for a in 0..np {
            grad[a] += g_nu[a] - 0.5 * (&ts[a] * &sc).trace() + 0.5 * n as f64 * ts[a].trace();
            for b in a..np {
                let v = 0.5 * n as f64 * (&ts[a] * &ts[b]).trace();
                trace[(a, b)] = v;
                trace[(b, a)] = v;
            }
        }
        info += &trace;
        mid += &trace;
        if coloured {
            // The whitened innovations' auto- and cross-correlation, to the longest lag any
            // output needs.
            let lag = (0..ny)
                .map(|j| correlation_lag(&(0..n).map(|k| eps[(j, k)]).collect::<Vec<_>>()))
                .max()
                .unwrap_or(0);
            mid += coloured_sum_outputs(&x, &eps, lag);
        } else {
            mid += &xtx;
        }
    }
    Some((info, grad, mid))
}

/// Adds a unit ridge to the noise parameters' diagonal (from `from` on): a noise the data do
/// not determine (its standard deviation gone to zero, the likelihood flat in its logarithm)
/// keeps the information matrix invertible; for a determined one the ridge is negligible
/// (its information is about 2N per ln g).
fn ridge(info: &mut DMatrix<f64>, from: usize) {
    for i in from..info.nrows() {
        info[(i, i)] += 1.0;
    }
}

/// Fits by filter error, starting from the polynomial `start`.
pub fn fit(data: &[FlightData], t: &Template, start: &Polynomial, opt: &OeOptions) -> Result<OeResult, String> {
    if data.is_empty() {
        return Err("filter error: no flight data".into());
    }
    if opt.outputs.is_empty() {
        return Err("filter error: no outputs to compare (give e.g. alpha, q, theta, V)".into());
    }
    let (s, base, mut beta, names) = Setup::new(t, start, opt);
    let coefficients = beta.len();
    let plan = Plan::for_outputs(&opt.outputs);
    let nq = plan.parameters();
    let no = opt.outputs.len();
    let np = coefficients + nq + no;
    let preps: Vec<Prepared> = data
        .iter()
        .map(|d| prepare(d, t, &opt.outputs, np))
        .collect::<Result<_, _>>()?;
    let samples: usize = preps.iter().map(|p| p.data.len()).sum();
    if samples <= np * 10 {
        return Err(format!(
            "filter error: {samples} samples for {np} parameters (coefficients, biases, process and measurement noise); give at least 10 samples per parameter"
        ));
    }
    // Start values of the noise: each output's white noise from its first differences; the
    // process noise as much as moves a state by half its measurement noise in one step.
    let mut g0 = vec![0.0; no];
    let mut count = 0usize;
    for p in &preps {
        for (j, z) in p.z.iter().enumerate() {
            g0[j] += z.windows(2).map(|w| (w[1] - w[0]) * (w[1] - w[0])).sum::<f64>();
        }
        count += p.data.len() - 1;
    }
    let g0: Vec<f64> = g0.iter().map(|v| (v / (2.0 * count as f64)).sqrt().max(1e-6)).collect();
    let dt = preps[0].dt;
    for src in &plan.noises {
        let f = opt
            .outputs
            .iter()
            .position(|o| o == STATES[src.state])
            .map_or(3e-3, |j| 0.5 * g0[j] / dt.sqrt());
        beta.push(f.ln());
    }
    // The couplings from the Dryden model's relation.
    beta.extend(plan.noises.iter().filter_map(|n| n.gust.map(|(_, k)| k)));
    beta.extend(g0.iter().map(|g| g.ln()));
    let start_beta = beta.clone();
    let pb = Problem {
        t,
        s,
        base,
        preps,
        plan,
        coefficients,
    };
    let mut runs = pb
        .runs(&beta)
        .map_err(|e| format!("filter error, the start model: {e}"))?;
    let mut l0 = neg_log_likelihood(&runs).ok_or("filter error: the start model's innovations are not finite")?;
    let mut lambda = 1e-3;
    let mut costs = Vec::new();
    let mut converged = false;
    let mut warnings = Vec::new();
    if let Some((axis, outputs)) = pb.plan.open_loop() {
        // Measured on the Beaver script's 15 s manoeuvres (docs/fitting.md): a longitudinal
        // fit that left the lateral states open loop had Cm_δe's bound 1.7 × too small.
        warnings.push(format!(
            "filter error: the outputs leave the {axis} states open loop (flown from the controls without the filter's corrections): in turbulence their drift enters the compared outputs through the couplings and the Cramér–Rao bounds come out too small; compare {outputs} too"
        ));
    }
    let mut iterations = 0;
    for it in 0..opt.max_iter.max(1) {
        iterations = it + 1;
        costs.push(l0);
        let sens = pb.sensitivities(&beta, &runs)?;
        let (mut info, grad, _) = information(&runs, &sens, false)
            .ok_or("filter error: the innovation covariance is not positive definite")?;
        ridge(&mut info, coefficients);
        if info.clone().cholesky().is_none() {
            return Err(format!(
                "filter error: the parameters are not identifiable from these data (the information matrix is singular): the manoeuvres do not excite {}; fly inputs that do or fix those parameters",
                (0..coefficients)
                    .filter(|&a| info[(a, a)] <= 1e-12 * info.diagonal().max())
                    .map(|a| names[a].clone())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = info.clone();
            for i in 0..np {
                a[(i, i)] *= 1.0 + lambda;
            }
            let Some(mut step) = a.cholesky().map(|c| c.solve(&(-&grad))) else {
                lambda *= 10.0;
                continue;
            };
            // A trust region on the noise: the likelihood's curvature in ln F, ln G at a start
            // far from the optimum overstates the step (a factor e at most per iteration).
            let big = step.iter().skip(coefficients).fold(0.0f64, |m, v| m.max(v.abs()));
            if big > 1.0 {
                step /= big;
            }
            let bn: Vec<f64> = beta.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            let trial = pb.runs(&bn).ok().and_then(|r| neg_log_likelihood(&r).map(|l| (r, l)));
            match trial {
                Some((rn, ln)) if ln < l0 => {
                    let inv = info.clone().try_inverse().unwrap_or_else(|| DMatrix::identity(np, np));
                    let small = (0..np).all(|i| step[i].abs() < 1e-3 * inv[(i, i)].abs().sqrt().max(1e-300));
                    let dl = l0 - ln;
                    beta = bn;
                    runs = rn;
                    l0 = ln;
                    lambda = (lambda / 10.0).max(1e-9);
                    accepted = true;
                    if dl < 1e-3 || small {
                        converged = true;
                    }
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        if !accepted {
            // No step lowers the likelihood: at the minimum within the differences' accuracy.
            converged = true;
        }
        if converged {
            break;
        }
    }
    costs.push(l0);
    if !converged {
        warnings.push(format!(
            "filter error did not converge in {iterations} iterations; the estimates are the last iterate (raise max_iter or start from an equation-error fit)"
        ));
    }
    // Bounds at the estimate.
    let sens = pb.sensitivities(&beta, &runs)?;
    let (mut info, _, mid) = information(&runs, &sens, true)
        .ok_or("filter error: the innovation covariance is not positive definite at the estimate")?;
    ridge(&mut info, coefficients);
    let minv = info
        .try_inverse()
        .ok_or("filter error: the information matrix is singular at the estimate")?;
    let cov = &minv * mid * &minv;
    let sp = split(&pb.s, &pb.base, &beta, &pb.plan);
    let params = (0..coefficients)
        .map(|i| Param {
            name: names[i].clone(),
            value: beta[i],
            crb: cov[(i, i)].max(0.0).sqrt().max(minv[(i, i)].max(0.0).sqrt()),
            crb_white: minv[(i, i)].max(0.0).sqrt(),
            start: start_beta[i],
        })
        .collect();
    Ok(OeResult {
        method: "filter error".into(),
        params,
        noise: opt.outputs.iter().cloned().zip(sp.g.iter().copied()).collect(),
        process_noise: pb
            .plan
            .noises
            .iter()
            .map(|n| STATES[n.state].to_string())
            .zip(sp.f.iter().copied())
            .chain(
                pb.plan
                    .noises
                    .iter()
                    .filter_map(|n| n.gust.map(|(g, _)| format!("{} coupling", STATES[g])))
                    .zip(sp.kappa.iter().copied()),
            )
            .collect(),
        iterations,
        cost: costs,
        converged,
        samples,
        warnings,
        poly: sp.poly,
        biases: sp.b,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_of_one_axis_are_told_they_leave_the_other_open_loop() {
        let plan = |o: &[&str]| Plan::for_outputs(&o.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        let lon = plan(&["V", "alpha", "q", "theta", "Ax", "Az"]).open_loop();
        assert_eq!(lon.map(|(axis, _)| axis), Some("lateral-directional (β, p, r, φ)"));
        let lat = plan(&["beta", "p", "r", "phi", "Ay"]).open_loop();
        assert_eq!(lat.map(|(_, o)| o), Some("V, alpha, q, theta"));
        assert_eq!(
            plan(&["V", "alpha", "q", "theta", "beta", "p", "r", "phi"]).open_loop(),
            None
        );
    }

    #[test]
    fn doubling_solves_the_riccati_equation() {
        // A lightly damped oscillator sampled at 0.05 s, position measured.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]);
        let phi = expm(&(a * 0.05));
        let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let q = DMatrix::from_diagonal(&DVector::from_column_slice(&[0.0, 0.01]));
        let r = DMatrix::from_element(1, 1, 1e-4);
        let p = steady_state_covariance(&phi, &c, &q, &r).expect("converges");
        // The fixed point of the plain iteration.
        let mut it = q.clone();
        for _ in 0..20000 {
            let s = &c * &it * c.transpose() + &r;
            let k = &phi * &it * c.transpose() * s.try_inverse().unwrap();
            it = &phi * &it * phi.transpose() - &k * &c * &it * phi.transpose() + &q;
        }
        assert!((&p - &it).norm() < 1e-9 * it.norm(), "{p} vs {it}");
        // e^{A t} of a rotation.
        let rot = expm(&DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]));
        assert!((rot[(0, 0)] - 1f64.cos()).abs() < 1e-12 && (rot[(0, 1)] - 1f64.sin()).abs() < 1e-12);
    }
}
