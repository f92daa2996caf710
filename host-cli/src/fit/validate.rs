//! Validation: the identified model flown with a manoeuvre's measured controls from its
//! measured initial state, compared output by output with the measurements.
//!
//! Theil's inequality coefficient of measured z and predicted y over N samples,
//!
//! TIC = √(Σ (zₖ − yₖ)²/N) / (√(Σ zₖ²/N) + √(Σ yₖ²/N)),
//!
//! is 0 for a perfect prediction and 1 for none; below 0.25–0.3 is a good fit (Jategaonkar),
//! and the residual statistics (mean, standard deviation, lag-one autocorrelation) say whether
//! what is left is noise.

use super::data::FlightData;
use super::model::{Polynomial, Template};
use super::output_error::{outputs_of, prepare};
use crate::plot::{plot, Panel, PlotSpec};
use crate::sim::record::Recording;
use serde::Serialize;
use std::path::Path;

/// One output's agreement.
#[derive(Clone, Debug, Serialize)]
pub struct OutputFit {
    /// The channel.
    pub output: String,
    /// Theil's inequality coefficient.
    pub theil: f64,
    /// Residual mean.
    pub mean: f64,
    /// Residual standard deviation.
    pub std: f64,
    /// Residual lag-one autocorrelation coefficient (near 0: white).
    pub lag1: f64,
}

/// A manoeuvre predicted by a model.
#[derive(Clone, Debug, Serialize)]
pub struct Validation {
    /// Which manoeuvre.
    pub data: String,
    /// Per output.
    pub outputs: Vec<OutputFit>,
    /// Measured (`NAME`), predicted (`NAME_model`) and residual (`NAME_residual`) columns.
    #[serde(skip)]
    pub recording: Recording,
}

/// Theil's inequality coefficient of z and y.
pub fn theil(z: &[f64], y: &[f64]) -> f64 {
    let n = z.len().max(1) as f64;
    let e = (z.iter().zip(y).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / n).sqrt();
    let a = (z.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let b = (y.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    if a + b > 0.0 {
        e / (a + b)
    } else {
        0.0
    }
}

/// Predicts `d` with `poly` (and the output biases `biases`, by output name) and compares.
pub fn validate(
    d: &FlightData,
    t: &Template,
    poly: &Polynomial,
    outputs: &[String],
    biases: &[(String, f64)],
) -> Result<Validation, String> {
    let p = prepare(d, t, outputs, 1)?;
    let b: Vec<f64> = outputs
        .iter()
        .map(|o| biases.iter().find(|x| &x.0 == o).map_or(0.0, |x| x.1))
        .collect();
    let y = outputs_of(&t.with(poly), &p, &b)?;
    let mut rec = Recording {
        time: d.time.clone(),
        ended: "end".into(),
        ..Default::default()
    };
    let mut fits = Vec::new();
    for (j, o) in outputs.iter().enumerate() {
        let z = d.get(o)?;
        let yj: Vec<f64> = y[j].iter().map(|v| v + b[j]).collect();
        let v: Vec<f64> = z.iter().zip(&yj).map(|(a, b)| a - b).collect();
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
        let lag1 = v.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / (n * var.max(1e-300));
        fits.push(OutputFit {
            output: o.clone(),
            theil: theil(z, &yj),
            mean,
            std: var.sqrt(),
            lag1,
        });
        let unit = dasmat_core::outputs::find(o).map_or("-", |s| s.unit).to_string();
        for (suffix, col) in [("", z.to_vec()), ("_model", yj), ("_residual", v)] {
            rec.names.push(format!("{o}{suffix}"));
            rec.units.push(unit.clone());
            rec.data.push(col);
        }
    }
    Ok(Validation {
        data: d.name.clone(),
        outputs: fits,
        recording: rec,
    })
}

/// Plots measured against predicted (one panel per output) into `stem.png` and the residuals
/// into `stem_residuals.png`.
pub fn plot_validation(v: &Validation, stem: &Path) -> Result<Vec<std::path::PathBuf>, String> {
    let outs: Vec<&String> = v.outputs.iter().map(|o| &o.output).collect();
    let a = stem.with_extension("png");
    plot(
        &v.recording,
        &PlotSpec {
            title: format!("{}: measured and identified model", v.data),
            panels: outs
                .iter()
                .map(|o| Panel {
                    signals: vec![o.to_string(), format!("{o}_model")],
                    label: None,
                    unit: None,
                })
                .collect(),
            size: (1200, 250 * outs.len().max(1) as u32),
            // Angles and rates as flight-test engineers read them.
            unit: crate::plot::DisplayUnit::Degrees,
        },
        &a,
    )?;
    let name = stem.file_name().and_then(|s| s.to_str()).unwrap_or("fit");
    let b = stem.with_file_name(format!("{name}_residuals.png"));
    plot(
        &v.recording,
        &PlotSpec {
            title: format!("{}: residuals (measured − model)", v.data),
            panels: outs
                .iter()
                .map(|o| Panel {
                    signals: vec![format!("{o}_residual")],
                    label: None,
                    unit: None,
                })
                .collect(),
            size: (1200, 200 * outs.len().max(1) as u32),
            unit: crate::plot::DisplayUnit::Degrees,
        },
        &b,
    )?;
    Ok(vec![a, b])
}
