//! The spread of a bench figure's repeated measurements: the best, the median and the worst,
//! so that a figure is printed with how steady it was, not only its best repetition.

/// Repeated measurements of one figure, in the figure's own unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// The best repetition (the highest rate, the shortest time): the least disturbed by the
    /// machine's other work.
    pub best: f64,
    /// The median repetition.
    pub median: f64,
    /// The worst repetition.
    pub worst: f64,
    /// How many repetitions.
    pub n: usize,
}

impl Spread {
    /// The spread of rates (higher is better); `None` when there is no sample.
    pub fn of_rates(samples: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = samples.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Self {
            best: v[n - 1],
            median,
            worst: v[0],
            n,
        })
    }

    /// The smallest and the largest repetition, whichever is the best.
    pub fn min_max(&self) -> (f64, f64) {
        (self.best.min(self.worst), self.best.max(self.worst))
    }

    /// `k / self` for each repetition: a rate (1/s) as a time per operation (k = 1e6: µs).
    pub fn per(self, k: f64) -> Self {
        Self {
            best: k / self.best,
            median: k / self.median,
            worst: k / self.worst,
            n: self.n,
        }
    }
}

/// A figure's value: one number, or the best of repeated measurements with their spread.
#[derive(Clone, Copy, Debug)]
pub struct Value {
    /// The figure (the best repetition when repeated).
    pub value: f64,
    /// The repetitions, when repeated.
    pub spread: Option<Spread>,
}

impl From<f64> for Value {
    fn from(value: f64) -> Self {
        Self { value, spread: None }
    }
}

impl From<Spread> for Value {
    fn from(s: Spread) -> Self {
        Self {
            value: s.best,
            spread: Some(s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_best_worst_and_per() {
        let s = Spread::of_rates(&[3.0, 1.0, 2.0, f64::NAN]).unwrap();
        assert_eq!((s.best, s.median, s.worst, s.n), (3.0, 2.0, 1.0, 3));
        let t = s.per(6.0);
        assert_eq!((t.best, t.median, t.worst), (2.0, 3.0, 6.0));
        assert_eq!(t.min_max(), (2.0, 6.0));
        assert_eq!(Spread::of_rates(&[4.0, 1.0]).unwrap().median, 2.5);
        assert!(Spread::of_rates(&[]).is_none());
    }
}
