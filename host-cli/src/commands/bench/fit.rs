//! `dasmat bench`'s identification figures: stepwise regression on 10⁵ samples × 30 candidate
//! regressors, and one output-error and one filter-error fit of the longitudinal Beaver (8
//! coefficients, 60 s at 50 Hz), each on one core.

use crate::definition::data_aircraft::MAX_CONTROLS;
use crate::fit::data::FlightData;
use crate::fit::model::{Monomial, Template};
use crate::fit::output_error::{fit, OeOptions};
use crate::fit::stepwise::{f_threshold, stepwise, Options};
use crate::sim::signal::HostSignal;
use crate::sim::{simulate, Column, Method, SimSpec};
use dasmat_core::outputs::find;
use dasmat_core::random::Rng;
use dasmat_core::signals::Signal;
use nalgebra::DMatrix;
use std::time::Instant;

/// Seconds of one stepwise regression: 10⁵ samples, 30 random candidates, 5 of them in the
/// model, white noise (best of three).
pub fn equation_error_seconds() -> Result<f64, String> {
    let (n, m) = (100_000, 30);
    let mut rng = Rng::new(7);
    let x = DMatrix::<f64>::from_fn(n, m, |_, _| rng.normal());
    let z: Vec<f64> = (0..n)
        .map(|k| {
            0.5 + 1.0 * x[(k, 0)] - 2.0 * x[(k, 3)] + 0.7 * x[(k, 7)] + 0.2 * x[(k, 11)] - 0.1 * x[(k, 20)]
                + 0.3 * rng.normal()
        })
        .collect();
    let f = f_threshold(0.001);
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        let s = stepwise(&x, &z, Options { f_in: f, f_out: f })?;
        best = best.min(t.elapsed().as_secs_f64());
        if s.chosen.len() < 5 {
            return Err(format!("bench: stepwise regression chose {:?}", s.chosen));
        }
    }
    Ok(best)
}

/// Seconds of one output-error fit of the longitudinal Beaver (from the Beaver's definition
/// file): 8 coefficients of CX, CZ, Cm started 10 % off, outputs V, α, q, θ with noise, 60 s
/// of a 3211 and a doublet on the elevator at 50 Hz, on one thread.
pub fn output_error_seconds() -> Result<f64, String> {
    timed_fit(false)
}

/// Seconds of one filter-error fit of the same case flown in light turbulence (σ = 0.3 m/s,
/// L = 533 m): the 8 coefficients, the process noise (on V̇, on α̇ and the pitch gust's
/// coupling) and the four outputs' noise, on one thread. (In calm air the process noise runs
/// towards zero and the fit does not converge in its 20 iterations: output error is the method
/// there.)
pub fn filter_error_seconds() -> Result<f64, String> {
    timed_fit(true)
}

fn timed_fit(filter: bool) -> Result<f64, String> {
    let path = crate::commands::fit::template_path("beaver-file")?;
    let t = Template::load(&path)?;
    let ac = &t.aircraft;
    // Cruise: the trim of the file's aircraft.
    let req = dasmat_core::trim::TrimRequest::<f64, MAX_CONTROLS>::level(
        45.0,
        1828.8,
        0.0,
        crate::model::default_controls(&ac.controls),
    );
    let tr = crate::model::Model::trim(ac, &req).map_err(|e| format!("bench: trim: {e:?}"))?;
    let ie = t
        .controls
        .iter()
        .position(|c| c == "deltae")
        .ok_or("bench: no deltae")?;
    let mut spec = SimSpec::new(tr.x.to_vec(), tr.u[..t.controls.len()].to_vec());
    spec.inputs = vec![
        (
            ie,
            HostSignal::Basic(Signal::Multistep3211 {
                t0: 2.0,
                unit: 0.6,
                amplitude: 0.05,
            }),
        ),
        (
            ie,
            HostSignal::Basic(Signal::Doublet {
                t0: 30.0,
                width: 1.0,
                amplitude: -0.05,
            }),
        ),
    ];
    spec.method = Method::Rk4;
    spec.dt = 0.02;
    spec.t_end = 60.0;
    if filter {
        spec.turbulence = Some(crate::sim::TurbulenceSpec {
            intensity: dasmat_core::turbulence::Intensity::Given(dasmat_core::turbulence::DrydenParameters {
                sigma: [0.3; 3],
                length: [533.0; 3],
            }),
            airspeed: dasmat_core::turbulence::AirspeedMode::Actual,
            seed: 1,
            ground_altitude: 0.0,
        });
    }
    let names = ["V", "alpha", "q", "theta", "H", "beta", "p", "r", "phi"];
    spec.record = names
        .iter()
        .map(|n| find(n).map(|s| Column::Output(s.id)).ok_or("bench: signal"))
        .collect::<Result<_, _>>()?;
    spec.record.extend((0..t.controls.len()).map(Column::Control));
    let rec = simulate::<_, 12, MAX_CONTROLS>(ac, &spec, None, &|_| {})?;
    let mut rng = Rng::new(3);
    let noise = [0.2, 0.0017, 0.0017, 0.0017, 1.0, 0.0017, 0.0017, 0.0017, 0.0017];
    let mut cols: Vec<(String, Vec<f64>)> = names
        .iter()
        .zip(noise)
        .enumerate()
        .map(|(i, (n, s))| {
            (
                n.to_string(),
                rec.data[i].iter().map(|v| v + s * rng.normal()).collect(),
            )
        })
        .collect();
    for (i, c) in t.controls.iter().enumerate() {
        cols.push((c.clone(), rec.data[names.len() + i].clone()));
    }
    let d = FlightData::from_columns("bench", rec.time.clone(), cols, &[])?;
    let free: Vec<(Monomial, usize)> = [
        "CX:alpha^2",
        "CX:q_hat",
        "CZ:alpha",
        "CZ:q_hat",
        "CZ:deltae",
        "Cm:alpha",
        "Cm:q_hat",
        "Cm:deltae",
    ]
    .iter()
    .map(|p| crate::fit::parse_param(p, &t))
    .collect::<Result<_, _>>()?;
    let mut start = t.poly.clone();
    for (m, a) in &free {
        if let Some(r) = start.row(m) {
            start.coef[r][*a] *= 1.1;
        }
    }
    let opt = OeOptions {
        free,
        outputs: vec!["V".into(), "alpha".into(), "q".into(), "theta".into()],
        biases: false,
        max_iter: 20,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| format!("bench: {e}"))?;
    let started = Instant::now();
    let r = pool.install(|| {
        if filter {
            crate::fit::filter_error::fit(std::slice::from_ref(&d), &t, &start, &opt)
        } else {
            fit(std::slice::from_ref(&d), &t, &start, &opt)
        }
    })?;
    let s = started.elapsed().as_secs_f64();
    if !r.converged {
        return Err(format!("bench: the {} fit did not converge", r.method));
    }
    Ok(s)
}
