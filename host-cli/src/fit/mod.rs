//! System identification: fitting an aircraft's aerodynamic model to flight data (DASMAT's
//! "fitting of aerodynamic model"; the methods of Klein & Morelli, *Aircraft System
//! Identification*, AIAA 2006, and NASA's SIDPAC).
//!
//! - [`data`]: flight data from recordings and CSV files (column maps), checked;
//! - [`model`]: the model structure, a template definition file's body-axis polynomial;
//! - [`coefficients`]: the coefficients the data measure (for equation error);
//! - [`regression`] and [`stepwise`]: least squares (nalgebra QR/SVD), standard errors for
//!   coloured residuals, partial-F stepwise selection stopped by the PSE;
//! - [`equation_error`]: stepwise regression of every coefficient;
//! - [`output_error`]: maximum likelihood with the nonlinear model in the loop;
//! - [`filter_error`]: the same with process noise (turbulence), a Kalman filter in the loop;
//! - [`reconstruction`]: data compatibility, an EKF and RTS smoother on the kinematics;
//! - [`validate`]: prediction of held-out manoeuvres, Theil's inequality, residuals, plots;
//! - [`model_file`]: the fitted model as a definition file; [`report`]: JSON and tables.

pub mod coefficients;
pub mod data;
pub mod equation_error;
pub mod filter_error;
pub mod model;
pub mod model_file;
pub mod output_error;
pub mod reconstruction;
pub mod regression;
pub mod report;
pub mod stepwise;
pub mod validate;

use data::FlightData;
use equation_error::EeOptions;
use model::{Monomial, Polynomial, Template, AXES};
use output_error::OeOptions;
use report::FitReport;

/// The outputs output error compares by default.
pub const DEFAULT_OUTPUTS: [&str; 11] = ["V", "alpha", "beta", "p", "q", "r", "phi", "theta", "Ax", "Ay", "Az"];

/// Which methods to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Equation error only.
    EquationError,
    /// Output error from the template's values.
    OutputError,
    /// Equation error for the structure and start values, then output error.
    Both,
    /// Filter error (output error with process noise) from the template's or the start values.
    FilterError,
}

/// A whole fit.
#[derive(Clone, Debug)]
pub struct FitRequest {
    /// The template.
    pub template: Template,
    /// Manoeuvres to fit.
    pub data: Vec<FlightData>,
    /// Held-out manoeuvres to predict.
    pub validate: Vec<FlightData>,
    /// Methods.
    pub method: Method,
    /// Equation-error options.
    pub ee: EeOptions,
    /// Output error's free parameters; None: the terms equation error chose (or, without it,
    /// the template's non-zero terms of the fitted coefficients).
    pub oe_free: Option<Vec<(Monomial, usize)>>,
    /// Output error's outputs.
    pub outputs: Vec<String>,
    /// Output error estimates output biases.
    pub biases: bool,
    /// Output error's most iterations.
    pub max_iter: usize,
    /// The model output error starts from (None: equation error's, or the template's); with
    /// `oe_free` given, only the free parameters' values are taken from it.
    pub start: Option<Polynomial>,
}

/// Parses `CX:alpha` (coefficient:monomial).
pub fn parse_param(text: &str, t: &Template) -> Result<(Monomial, usize), String> {
    let (a, m) = text
        .split_once(':')
        .ok_or_else(|| format!("parameter `{text}`: write COEFFICIENT:MONOMIAL, e.g. Cm:alpha or CZ:1"))?;
    let axis = AXES
        .iter()
        .position(|x| x == &a.trim())
        .ok_or_else(|| format!("parameter `{text}`: `{a}` is not one of {}", AXES.join(", ")))?;
    Ok((Monomial::parse(m, &t.controls)?, axis))
}

/// Parses a coefficient list (`CX,CZ,Cm` or `all`, `longitudinal`, `lateral`).
pub fn parse_axes(text: &str) -> Result<Vec<usize>, String> {
    match text.trim() {
        "all" => return Ok((0..6).collect()),
        "longitudinal" => return Ok(vec![0, 2, 4]),
        "lateral" => return Ok(vec![1, 3, 5]),
        _ => {}
    }
    text.split(',')
        .map(|a| {
            AXES.iter().position(|x| x == &a.trim()).ok_or_else(|| {
                format!(
                    "`{a}` is not a coefficient; use {} (or all, longitudinal, lateral)",
                    AXES.join(", ")
                )
            })
        })
        .collect()
}

/// The non-zero terms of `poly` in the coefficients `axes`.
pub fn nonzero_terms(poly: &Polynomial, axes: &[usize]) -> Vec<(Monomial, usize)> {
    let mut v = Vec::new();
    for &a in axes {
        for (m, k) in poly.terms.iter().zip(&poly.coef) {
            if k[a] != 0.0 {
                v.push((m.clone(), a));
            }
        }
    }
    v
}

/// Runs the fit; returns the report and the fitted polynomial (with the output biases by
/// name).
pub fn run(req: &FitRequest) -> Result<(FitReport, Polynomial), String> {
    let t = &req.template;
    let mut warnings = Vec::new();
    // With an explicit list of free parameters, the rest of the model is the template's and
    // the free ones start from the start model (0 where it lacks them); without one, output
    // error refines the start model's own structure.
    let mut poly = match (&req.start, &req.oe_free) {
        (Some(s), Some(free)) if matches!(req.method, Method::OutputError | Method::FilterError) => {
            let mut p = t.poly.clone();
            for (m, a) in free {
                let r = p.row_or_add(m);
                p.coef[r][*a] = s.row(m).map_or(0.0, |i| s.coef[i][*a]);
            }
            p
        }
        (Some(s), _) => s.clone(),
        _ => t.poly.clone(),
    };
    let mut ee_result = None;
    if matches!(req.method, Method::EquationError | Method::Both) {
        let r = equation_error::fit(&req.data, t, &req.ee)?;
        warnings.extend(r.warnings.iter().cloned());
        poly = r.poly.clone();
        ee_result = Some(r);
    }
    let mut oe_result = None;
    let mut biases: Vec<(String, f64)> = Vec::new();
    if req.method != Method::EquationError {
        let free = match &req.oe_free {
            Some(f) => f.clone(),
            None => nonzero_terms(&poly, &req.ee.axes)
                .into_iter()
                .filter(|(m, a)| {
                    // Unexcited terms keep their values (equation error said so).
                    !warnings
                        .iter()
                        .any(|w| w.starts_with(&format!("{}: `{}` does not vary", AXES[*a], m.name)))
                })
                .collect(),
        };
        let opt = OeOptions {
            free,
            outputs: req.outputs.clone(),
            biases: req.biases,
            max_iter: req.max_iter,
        };
        let r = if req.method == Method::FilterError {
            filter_error::fit(&req.data, t, &poly, &opt)?
        } else {
            output_error::fit(&req.data, t, &poly, &opt)?
        };
        warnings.extend(r.warnings.iter().cloned());
        poly = r.poly.clone();
        if req.biases {
            biases = req.outputs.iter().cloned().zip(r.biases.iter().copied()).collect();
        }
        oe_result = Some(r);
    }
    let outputs: Vec<String> = req.outputs.clone();
    let mut validation = Vec::new();
    for d in &req.validate {
        validation.push(validate::validate(d, t, &poly, &outputs, &biases)?);
    }
    let biases_out = biases;
    Ok((
        FitReport {
            template: t.path.display().to_string(),
            fitted: req.data.iter().map(|d| d.name.clone()).collect(),
            equation_error: ee_result,
            output_error: oe_result,
            validation,
            warnings,
            biases: biases_out,
            outputs,
        },
        poly,
    ))
}
