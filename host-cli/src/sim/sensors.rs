//! Sensor models: what a flight-test instrumentation system records of a signal.
//!
//! A sensor of the signal x(t) records, at its own sample instants tₛ = k/fₛ (held until the
//! next one on the recording's time grid),
//!
//! y(tₛ) = (1 + k) · x(tₛ − τ) + b + σ · n(tₛ),
//!
//! with scale-factor error k (-), bias b and noise standard deviation σ (the signal's unit),
//! time delay τ (s; x interpolated linearly between recorded samples, held before the first)
//! and n a standard normal sequence from a seeded generator (one stream per sensor, so adding a
//! sensor does not change the noise of the others). Where a sensor sits is the aircraft's
//! business: the vane, static-port and accelerometer outputs (`alpha_vane`, `beta_vane`,
//! `V_vane`, `H_sensor`, `Ax_s`, …) are computed at the positions in the aircraft's
//! [`dasmat_core::model::SensorLocations`], which a sensor's `position` sets.

use super::record::Recording;
use dasmat_core::random::Rng;

/// One sensor's errors.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorModel {
    /// Noise standard deviation σ (the signal's unit).
    pub noise: f64,
    /// Bias b (the signal's unit).
    pub bias: f64,
    /// Scale-factor error k (-): 0.01 reads 1 % high.
    pub scale: f64,
    /// Time delay τ (s), ≥ 0.
    pub delay: f64,
    /// Sample rate fₛ (Hz); 0: every recorded sample.
    pub rate: f64,
}

impl Default for SensorModel {
    fn default() -> Self {
        Self {
            noise: 0.0,
            bias: 0.0,
            scale: 0.0,
            delay: 0.0,
            rate: 0.0,
        }
    }
}

impl SensorModel {
    /// Checks the numbers: finite, σ, τ, fₛ not negative.
    pub fn check(&self, name: &str) -> Result<(), String> {
        let all = [self.noise, self.bias, self.scale, self.delay, self.rate];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(format!("sensor `{name}`: every number must be finite"));
        }
        if self.noise < 0.0 || self.delay < 0.0 || self.rate < 0.0 {
            return Err(format!(
                "sensor `{name}`: noise, delay and rate cannot be negative (noise {}, delay {} s, rate {} Hz)",
                self.noise, self.delay, self.rate
            ));
        }
        Ok(())
    }
}

/// The instrumentation: sensors by recorded signal name, and the noise seed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SensorSet {
    /// (signal name, its sensor), in the order given.
    pub sensors: Vec<(String, SensorModel)>,
    /// Seed of the noise generator.
    pub seed: u64,
}

/// x(t) of a recorded column, linear between samples, held outside.
fn interpolate(time: &[f64], x: &[f64], t: f64) -> f64 {
    let n = time.len();
    if n == 0 {
        return f64::NAN;
    }
    if t <= time[0] {
        return x[0];
    }
    if t >= time[n - 1] {
        return x[n - 1];
    }
    let i = time.partition_point(|&s| s <= t).saturating_sub(1).min(n - 2);
    x[i] + (x[i + 1] - x[i]) * (t - time[i]) / (time[i + 1] - time[i])
}

/// The recording as the sensors measure it: each sensed column replaced by its measurement,
/// the exact signal kept beside it as `NAME_true`.
pub fn measure(rec: &Recording, set: &SensorSet) -> Result<Recording, String> {
    rec.streamed.as_ref().map_or(Ok(()), |p| {
        Err(format!(
            "sensors: the run streamed its samples to {}; sensors need them in memory (remove `record_to`)",
            p.display()
        ))
    })?;
    let mut out = rec.clone();
    for (index, (name, s)) in set.sensors.iter().enumerate() {
        s.check(name)?;
        let c = rec.column(name).ok_or_else(|| {
            format!(
                "sensor `{name}`: no such recorded signal; the recorded ones are {} (add it with `sim.record`)",
                rec.names.join(", ")
            )
        })?;
        let x = &rec.data[c];
        let mut rng = Rng::stream(set.seed, index as u64);
        let mut y = Vec::with_capacity(x.len());
        let mut held = f64::NAN;
        let mut next_sample = f64::NEG_INFINITY;
        for &t in &rec.time {
            if s.rate == 0.0 || t >= next_sample - 1e-9 {
                let v = interpolate(&rec.time, x, t - s.delay);
                held = (1.0 + s.scale) * v + s.bias + s.noise * rng.normal();
                if s.rate > 0.0 {
                    // The next instant on the sensor's own clock k/fₛ.
                    next_sample = ((t * s.rate + 1e-9).floor() + 1.0) / s.rate;
                }
            }
            y.push(held);
        }
        out.data[c] = y;
        out.names.push(format!("{name}_true"));
        out.units.push(rec.units[c].clone());
        out.data.push(x.clone());
    }
    Ok(out)
}
