//! Input signals on the host: the core's generators, tables of any length, sums and scaling.

use dasmat_core::signals::{InputSignal, Signal};

/// A signal u(t).
#[derive(Clone, Debug, PartialEq)]
pub enum HostSignal {
    /// One of the core's generators (validated when built).
    Basic(Signal<f64>),
    /// Piecewise-linear through (tᵢ, uᵢ), held before the first and after the last point.
    Table(Vec<f64>, Vec<f64>),
    /// A sum of signals.
    Sum(Vec<HostSignal>),
    /// k · signal.
    Scaled(f64, Box<HostSignal>),
}

impl HostSignal {
    /// A table, checked: same lengths, at least one point, finite, times strictly increasing.
    pub fn table(t: Vec<f64>, u: Vec<f64>) -> Result<Self, String> {
        if t.len() != u.len() {
            return Err(format!("table: {} times but {} values", t.len(), u.len()));
        }
        if t.is_empty() {
            return Err("table: no points".into());
        }
        if let Some(i) = t.iter().chain(&u).position(|v| !v.is_finite()) {
            return Err(format!("table: value {i} is not a finite number"));
        }
        if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "table: times must increase strictly; point {} ({}) does not",
                i + 1,
                t[i + 1]
            ));
        }
        Ok(Self::Table(t, u))
    }

    /// u(t).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Self::Basic(s) => s.value(t),
            Self::Table(ts, us) => {
                let n = ts.len();
                if n == 0 {
                    return 0.0;
                }
                if t <= ts[0] {
                    return us[0];
                }
                if t >= ts[n - 1] {
                    return us[n - 1];
                }
                let i = ts.partition_point(|&x| x <= t).saturating_sub(1).min(n - 2);
                us[i] + (us[i + 1] - us[i]) * (t - ts[i]) / (ts[i + 1] - ts[i])
            }
            Self::Sum(v) => v.iter().fold(0.0, |acc, s| acc + s.value(t)),
            Self::Scaled(k, s) => k * s.value(t),
        }
    }
}
