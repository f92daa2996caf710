//! The fit's report: everything estimated, with its uncertainty and the diagnostics, as JSON
//! (for programs) and as a readable table (for the engineer).

use super::equation_error::EeResult;
use super::output_error::OeResult;
use super::validate::Validation;
use serde::Serialize;
use std::fmt::Write;

/// A fit's report.
#[derive(Clone, Debug, Serialize)]
pub struct FitReport {
    /// The template file.
    pub template: String,
    /// The manoeuvres fitted.
    pub fitted: Vec<String>,
    /// Equation error, if run.
    pub equation_error: Option<EeResult>,
    /// Output error, if run.
    pub output_error: Option<OeResult>,
    /// Predictions of the manoeuvres (held-out ones first named in `validation_data`).
    pub validation: Vec<Validation>,
    /// Every warning.
    pub warnings: Vec<String>,
    /// The output biases output error estimated, by output.
    pub biases: Vec<(String, f64)>,
    /// The outputs compared.
    pub outputs: Vec<String>,
}

impl FitReport {
    /// As JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// As text tables.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "template: {}", self.template);
        let _ = writeln!(s, "fitted:   {}", self.fitted.join(", "));
        if let Some(ee) = &self.equation_error {
            let _ = writeln!(s, "\nequation error (stepwise regression), {} samples", ee.samples);
            for a in &ee.axes {
                let _ = writeln!(
                    s,
                    "\n  {}: R² = {:.4}, s = {:.3e}, PSE = {:.3e}, cond = {:.1}, max |r| = {:.3}",
                    a.coefficient, a.r2, a.s, a.pse, a.condition, a.max_correlation
                );
                let _ = writeln!(
                    s,
                    "    {:<18} {:>13} {:>11} {:>7} {:>13}",
                    "term", "estimate", "s.e.", "|t|", "template"
                );
                for t in &a.terms {
                    let _ = writeln!(
                        s,
                        "    {:<18} {:>13.6} {:>11.2e} {:>7.1} {:>13.6}",
                        t.term,
                        t.value,
                        t.se,
                        (t.value / t.se).abs(),
                        t.template
                    );
                }
            }
        }
        if let Some(oe) = &self.output_error {
            let _ = writeln!(
                s,
                "\n{} (maximum likelihood), {} samples, {} iterations{}",
                oe.method,
                oe.samples,
                oe.iterations,
                if oe.converged { "" } else { " (NOT converged)" }
            );
            let _ = writeln!(
                s,
                "    {:<22} {:>13} {:>11} {:>11} {:>13}",
                "parameter", "estimate", "CRB", "CRB white", "start"
            );
            for p in &oe.params {
                let _ = writeln!(
                    s,
                    "    {:<22} {:>13.6} {:>11.2e} {:>11.2e} {:>13.6}",
                    p.name, p.value, p.crb, p.crb_white, p.start
                );
            }
            let _ = writeln!(
                s,
                "    noise std: {}",
                oe.noise
                    .iter()
                    .map(|(o, v)| format!("{o} {v:.3e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if !oe.process_noise.is_empty() {
                let _ = writeln!(
                    s,
                    "    process noise (per √s): {}",
                    oe.process_noise
                        .iter()
                        .map(|(o, v)| format!("{o} {v:.3e}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
            }
        }
        for v in &self.validation {
            let _ = writeln!(s, "\nprediction of {}", v.data);
            let _ = writeln!(
                s,
                "    {:<10} {:>8} {:>12} {:>12} {:>8}",
                "output", "Theil", "mean res.", "std res.", "lag-1 r"
            );
            for o in &v.outputs {
                let _ = writeln!(
                    s,
                    "    {:<10} {:>8.4} {:>12.3e} {:>12.3e} {:>8.3}",
                    o.output, o.theil, o.mean, o.std, o.lag1
                );
            }
        }
        if !self.warnings.is_empty() {
            let _ = writeln!(s, "\nwarnings:");
            for w in &self.warnings {
                let _ = writeln!(s, "  - {w}");
            }
        }
        s
    }
}
