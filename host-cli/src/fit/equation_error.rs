//! Equation error: each measured coefficient ([`super::coefficients`]) regressed on candidate
//! monomials by stepwise regression ([`super::stepwise`]), every manoeuvre stacked into one
//! regression; the chosen terms replace the template's in that coefficient.

use super::coefficients::{measure, Measured, NEEDED};
use super::data::FlightData;
use super::model::{Monomial, Polynomial, Template, Var, AXES};
use super::stepwise::{f_threshold, stepwise, Options, Step};
use nalgebra::DMatrix;
use serde::Serialize;

/// What to fit.
#[derive(Clone, Debug)]
pub struct EeOptions {
    /// Which coefficients (indices into [`AXES`]).
    pub axes: Vec<usize>,
    /// Candidate monomials (the bias term is always in).
    pub candidates: Vec<Monomial>,
    /// Data channels added as raw candidate regressors (not model terms: a diagnostic, e.g.
    /// noise-only regressors that must not be chosen).
    pub extra: Vec<String>,
    /// Significance of the partial-F test.
    pub significance: f64,
    /// The controls were held between samples (simulated data) rather than sampled.
    pub hold: bool,
}

/// One estimated term.
#[derive(Clone, Debug, Serialize)]
pub struct Term {
    /// Monomial (or extra channel).
    pub term: String,
    /// Estimate.
    pub value: f64,
    /// Standard error, corrected for coloured residuals.
    pub se: f64,
    /// Standard error for white residuals.
    pub se_white: f64,
    /// The template's value (0 where it has no such term).
    pub template: f64,
}

/// One coefficient's result.
#[derive(Clone, Debug, Serialize)]
pub struct AxisResult {
    /// CX … Cn.
    pub coefficient: &'static str,
    /// Bias term first.
    pub terms: Vec<Term>,
    /// R².
    pub r2: f64,
    /// Residual standard deviation.
    pub s: f64,
    /// PSE.
    pub pse: f64,
    /// cond(X) of the chosen regressors.
    pub condition: f64,
    /// The search.
    pub steps: Vec<Step>,
    /// Pairs of chosen regressors with |r| > 0.9: (a, b, r).
    pub correlated: Vec<(String, String, f64)>,
    /// Largest |r| between chosen regressors.
    pub max_correlation: f64,
}

/// The result of an equation-error fit.
#[derive(Clone, Debug, Serialize)]
pub struct EeResult {
    /// Per coefficient.
    pub axes: Vec<AxisResult>,
    /// Samples used.
    pub samples: usize,
    /// Warnings (unexcited candidates, held controls, …).
    pub warnings: Vec<String>,
    /// The fitted model (the template's polynomial with the fitted coefficients replaced).
    #[serde(skip)]
    pub poly: Polynomial,
}

/// Default candidates: the template's own monomials and every product of at most two of α, β,
/// p̂, q̂, r̂ and the pitch, roll and yaw controls.
pub fn default_candidates(t: &Template) -> Vec<Monomial> {
    let mut out: Vec<Monomial> = t.poly.terms.iter().filter(|m| !m.factors.is_empty()).cloned().collect();
    let mut vars: Vec<(Var, String)> = vec![
        (Var::Alpha, "alpha".into()),
        (Var::Beta, "beta".into()),
        (Var::PHat, "p_hat".into()),
        (Var::QHat, "q_hat".into()),
        (Var::RHat, "r_hat".into()),
    ];
    for role in [
        dasmat_core::model::ControlRole::Pitch,
        dasmat_core::model::ControlRole::Roll,
        dasmat_core::model::ControlRole::Yaw,
    ] {
        if let Some(i) = t.aircraft.controls.iter().position(|c| c.role == role) {
            vars.push((Var::Control(i), t.controls[i].clone()));
        }
    }
    let mut push = |m: Monomial| {
        if !out.iter().any(|o| o.same(&m)) {
            out.push(m);
        }
    };
    for (i, (a, na)) in vars.iter().enumerate() {
        push(Monomial {
            name: na.clone(),
            factors: vec![(*a, 1)],
        });
        for (b, nb) in vars.iter().skip(i) {
            let (name, factors) = if a == b {
                (format!("{na}^2"), vec![(*a, 2)])
            } else {
                (format!("{na}*{nb}"), vec![(*a, 1), (*b, 1)])
            };
            push(Monomial { name, factors });
        }
    }
    out
}

/// Fits the coefficients `opt.axes` of the template to the manoeuvres.
pub fn fit(data: &[FlightData], t: &Template, opt: &EeOptions) -> Result<EeResult, String> {
    if data.is_empty() {
        return Err("equation error: no flight data".into());
    }
    let mut warnings = Vec::new();
    let mut parts: Vec<Measured> = Vec::new();
    let mut extra: Vec<Vec<f64>> = vec![Vec::new(); opt.extra.len()];
    let mut z: [Vec<f64>; 6] = Default::default();
    let ncand = opt.candidates.len() + opt.extra.len();
    for d in data {
        let mut need: Vec<&str> = NEEDED.to_vec();
        need.extend(
            t.controls
                .iter()
                .filter(|c| d.channels.contains_key(*c))
                .map(|c| c.as_str()),
        );
        need.extend(opt.extra.iter().map(|c| c.as_str()));
        d.check(&need, 1 + ncand.min(10))?;
        let part = measure(d, t, opt.hold, &mut warnings)?;
        for (e, name) in extra.iter_mut().zip(&opt.extra) {
            e.extend(super::coefficients::box_mean(d.get(name)?, part.h));
        }
        for (a, b) in z.iter_mut().zip(&part.z) {
            a.extend_from_slice(b);
        }
        parts.push(part);
    }
    let n = z[0].len();
    let mut cand = DMatrix::<f64>::zeros(n, ncand);
    for (j, m) in opt.candidates.iter().enumerate() {
        let col: Vec<f64> = parts.iter().flat_map(|p| p.column(m)).collect();
        cand.column_mut(j).copy_from_slice(&col);
    }
    for (j, e) in extra.iter().enumerate() {
        for k in 0..n {
            cand[(k, opt.candidates.len() + j)] = e[k];
        }
    }
    let names: Vec<String> = opt
        .candidates
        .iter()
        .map(|m| m.name.clone())
        .chain(opt.extra.iter().map(|e| format!("{e} (channel)")))
        .collect();
    let f = f_threshold(opt.significance);
    let mut poly = t.poly.clone();
    let mut axes = Vec::new();
    for &a in &opt.axes {
        let sel = stepwise(&cand, &z[a], Options { f_in: f, f_out: f }).map_err(|e| format!("{}: {e}", AXES[a]))?;
        if sel.unusable.len() == ncand {
            return Err(format!(
                "{}: the data excite none of the candidate regressors (every one is constant): the manoeuvre excites nothing; fly 3211 or doublet inputs on the axes to identify",
                AXES[a]
            ));
        }
        for &c in &sel.collinear {
            warnings.push(format!(
                "{}: `{}` is a linear combination of the chosen regressors in these data (collinear inputs): it cannot be told apart from them; fly inputs that move it independently",
                AXES[a], names[c]
            ));
        }
        for &u in &sel.unusable {
            if u < opt.candidates.len() {
                let m = &opt.candidates[u];
                let kept = t.poly.row(m).map_or(0.0, |r| t.poly.coef[r][a]);
                if kept != 0.0 {
                    warnings.push(format!(
                        "{}: `{}` does not vary in the data (not excited): it cannot be identified and keeps the template's value {kept}",
                        AXES[a], m.name
                    ));
                }
            }
        }
        // The template's terms of this coefficient are replaced, except unexcited ones.
        for (r, m) in t.poly.terms.iter().enumerate() {
            let unexcited = opt
                .candidates
                .iter()
                .position(|c| c.same(m))
                .is_some_and(|u| sel.unusable.contains(&u));
            if !unexcited {
                poly.coef[r][a] = 0.0;
            }
        }
        let one = Monomial::parse("1", &t.controls)?;
        let r0 = poly.row_or_add(&one);
        poly.coef[r0][a] = sel.fit.theta[0];
        let template_of = |m: &Monomial| t.poly.row(m).map_or(0.0, |r| t.poly.coef[r][a]);
        let mut terms = vec![Term {
            term: "1".into(),
            value: sel.fit.theta[0],
            se: sel.fit.se[0],
            se_white: sel.fit.se_white[0],
            template: template_of(&one),
        }];
        for (i, &c) in sel.chosen.iter().enumerate() {
            let (value, se, se_white) = (sel.fit.theta[i + 1], sel.fit.se[i + 1], sel.fit.se_white[i + 1]);
            if c < opt.candidates.len() {
                let m = &opt.candidates[c];
                let r = poly.row_or_add(m);
                poly.coef[r][a] = value;
                terms.push(Term {
                    term: m.name.clone(),
                    value,
                    se,
                    se_white,
                    template: template_of(m),
                });
            } else {
                warnings.push(format!(
                    "{}: the channel `{}` was chosen as a regressor (partial F above the threshold): it is not a model term and is left out of the fitted model",
                    AXES[a],
                    opt.extra[c - opt.candidates.len()]
                ));
                terms.push(Term {
                    term: names[c].clone(),
                    value,
                    se,
                    se_white,
                    template: 0.0,
                });
            }
        }
        let mut correlated = Vec::new();
        let mut max_correlation: f64 = 0.0;
        for i in 0..sel.chosen.len() {
            for j in 0..i {
                let r = sel.correlation[(i, j)];
                max_correlation = max_correlation.max(r.abs());
                if r.abs() > 0.9 {
                    correlated.push((names[sel.chosen[i]].clone(), names[sel.chosen[j]].clone(), r));
                }
            }
        }
        if !correlated.is_empty() {
            warnings.push(format!(
                "{}: correlated regressors ({}): their estimates are uncertain; fly inputs that separate them",
                AXES[a],
                correlated
                    .iter()
                    .map(|(x, y, r)| format!("{x}/{y} r = {r:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        let steps = sel
            .steps
            .iter()
            .map(|s| Step {
                regressor: s
                    .regressor
                    .trim_start_matches('#')
                    .parse::<usize>()
                    .ok()
                    .and_then(|i| names.get(i).cloned())
                    .unwrap_or_default(),
                ..s.clone()
            })
            .collect();
        axes.push(AxisResult {
            coefficient: AXES[a],
            terms,
            r2: sel.fit.r2,
            s: sel.fit.s2.sqrt(),
            pse: sel.pse,
            condition: sel.fit.condition,
            steps,
            correlated,
            max_correlation,
        });
    }
    warnings.sort();
    warnings.dedup();
    Ok(EeResult {
        axes,
        samples: n,
        warnings,
        poly,
    })
}
