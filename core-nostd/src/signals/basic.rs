use super::{InputSignal, SignalError};
use crate::Scalar;

/// How a frequency sweep moves from f0 to f1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SweepKind {
    /// f(τ) = f0 + (f1 − f0) τ/T.
    Linear,
    /// f(τ) = f0 (f1/f0)^(τ/T).
    Logarithmic,
}

/// A basic input signal. Times in s, frequencies in Hz, amplitudes in the input's unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Signal<S> {
    /// u = value.
    Constant {
        /// The value.
        value: S,
    },
    /// u = 0 for t < t0, amplitude from t0 on.
    Step {
        /// Start time.
        t0: S,
        /// Height.
        amplitude: S,
    },
    /// u = amplitude for t0 ≤ t < t0 + width, else 0.
    Block {
        /// Start time.
        t0: S,
        /// Duration.
        width: S,
        /// Height.
        amplitude: S,
    },
    /// +amplitude for one width, then −amplitude for one width.
    Doublet {
        /// Start time.
        t0: S,
        /// Duration of each half.
        width: S,
        /// Height.
        amplitude: S,
    },
    /// The 3-2-1-1 multistep: +a for 3Δ, −a for 2Δ, +a for Δ, −a for Δ.
    Multistep3211 {
        /// Start time.
        t0: S,
        /// The unit interval Δ.
        unit: S,
        /// Height a.
        amplitude: S,
    },
    /// 0 before t0, rising linearly to amplitude at t1, held after.
    Ramp {
        /// Start of the ramp.
        t0: S,
        /// End of the ramp (> t0).
        t1: S,
        /// Final value.
        amplitude: S,
    },
    /// a sin(2π f (t − t0) + phase) for t0 ≤ t < t0 + duration, else 0.
    Sine {
        /// Start time.
        t0: S,
        /// Duration.
        duration: S,
        /// Amplitude a.
        amplitude: S,
        /// Frequency f (Hz).
        frequency: S,
        /// Phase (rad).
        phase: S,
    },
    /// a sin(φ(t − t0)) for t0 ≤ t < t0 + duration, with φ(τ) = 2π ∫₀^τ f dτ and f moving from
    /// f0 to f1 over the duration.
    Sweep {
        /// Start time.
        t0: S,
        /// Duration T.
        duration: S,
        /// Amplitude a.
        amplitude: S,
        /// Start frequency f0 (Hz).
        f0: S,
        /// End frequency f1 (Hz).
        f1: S,
        /// Linear or logarithmic.
        kind: SweepKind,
    },
}

impl<S: Scalar> Signal<S> {
    /// Checks the parameters: finite, positive durations, sensible frequencies.
    pub fn validate(&self) -> Result<(), SignalError> {
        let fin = |v: &[S]| {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(SignalError::NotFinite)
            }
        };
        let pos = |d: S| {
            if d > S::ZERO {
                Ok(())
            } else {
                Err(SignalError::NonPositiveDuration)
            }
        };
        match *self {
            Self::Constant { value } => fin(&[value]),
            Self::Step { t0, amplitude } => fin(&[t0, amplitude]),
            Self::Block { t0, width, amplitude } | Self::Doublet { t0, width, amplitude } => {
                fin(&[t0, width, amplitude])?;
                pos(width)
            }
            Self::Multistep3211 { t0, unit, amplitude } => {
                fin(&[t0, unit, amplitude])?;
                pos(unit)
            }
            Self::Ramp { t0, t1, amplitude } => {
                fin(&[t0, t1, amplitude])?;
                pos(t1 - t0)
            }
            Self::Sine {
                t0,
                duration,
                amplitude,
                frequency,
                phase,
            } => {
                fin(&[t0, duration, amplitude, frequency, phase])?;
                pos(duration)?;
                if frequency < S::ZERO {
                    return Err(SignalError::BadFrequency);
                }
                Ok(())
            }
            Self::Sweep {
                t0,
                duration,
                amplitude,
                f0,
                f1,
                kind,
            } => {
                fin(&[t0, duration, amplitude, f0, f1])?;
                pos(duration)?;
                let bad =
                    f0 < S::ZERO || f1 < S::ZERO || (kind == SweepKind::Logarithmic && !(f0 > S::ZERO && f1 > S::ZERO));
                if bad {
                    return Err(SignalError::BadFrequency);
                }
                Ok(())
            }
        }
    }

    /// The instantaneous frequency of a sweep (Hz) at time t, 0 outside it and for other
    /// signals but the sine.
    pub fn frequency(&self, t: S) -> S {
        match *self {
            Self::Sine { frequency, .. } => frequency,
            Self::Sweep {
                t0,
                duration,
                f0,
                f1,
                kind,
                ..
            } if t >= t0 && t < t0 + duration => {
                let tau = (t - t0) / duration;
                match kind {
                    SweepKind::Linear => f0 + (f1 - f0) * tau,
                    SweepKind::Logarithmic => f0 * (f1 / f0).powf(tau),
                }
            }
            _ => S::ZERO,
        }
    }
}

impl<S: Scalar> InputSignal<S> for Signal<S> {
    fn value(&self, t: S) -> S {
        let within = |t0: S, d: S| t >= t0 && t < t0 + d;
        match *self {
            Self::Constant { value } => value,
            Self::Step { t0, amplitude } => {
                if t >= t0 {
                    amplitude
                } else {
                    S::ZERO
                }
            }
            Self::Block { t0, width, amplitude } => {
                if within(t0, width) {
                    amplitude
                } else {
                    S::ZERO
                }
            }
            Self::Doublet { t0, width, amplitude } => {
                if within(t0, width) {
                    amplitude
                } else if within(t0 + width, width) {
                    -amplitude
                } else {
                    S::ZERO
                }
            }
            Self::Multistep3211 { t0, unit, amplitude } => {
                if !within(t0, S::c(7.0) * unit) {
                    return S::ZERO;
                }
                let k = (t - t0) / unit;
                if k < S::c(3.0) || (k >= S::c(5.0) && k < S::c(6.0)) {
                    amplitude
                } else {
                    -amplitude
                }
            }
            Self::Ramp { t0, t1, amplitude } => {
                if t <= t0 {
                    S::ZERO
                } else if t >= t1 {
                    amplitude
                } else {
                    amplitude * (t - t0) / (t1 - t0)
                }
            }
            Self::Sine {
                t0,
                duration,
                amplitude,
                frequency,
                phase,
            } => {
                if within(t0, duration) {
                    amplitude * (S::c(2.0) * S::PI * frequency * (t - t0) + phase).sin()
                } else {
                    S::ZERO
                }
            }
            Self::Sweep {
                t0,
                duration,
                amplitude,
                f0,
                f1,
                kind,
            } => {
                if !within(t0, duration) {
                    return S::ZERO;
                }
                let tau = t - t0;
                let two_pi = S::c(2.0) * S::PI;
                // φ(τ) = 2π ∫ f: linear f0 τ + (f1 − f0) τ²/(2T); logarithmic
                // f0 T (r^(τ/T) − 1)/ln r with r = f1/f0 (→ f0 τ as r → 1).
                let phase = match kind {
                    SweepKind::Linear => two_pi * (f0 * tau + (f1 - f0) * tau * tau / (S::c(2.0) * duration)),
                    SweepKind::Logarithmic => {
                        let lr = (f1 / f0).ln();
                        if lr.abs() < S::c(1e-9) {
                            two_pi * f0 * tau
                        } else {
                            two_pi * f0 * duration * ((lr * tau / duration).exp() - S::ONE) / lr
                        }
                    }
                };
                amplitude * phase.sin()
            }
        }
    }
}
