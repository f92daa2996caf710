//! Batch throughput in `dasmat bench`: the Monte Carlo batch of `scripts/monte_carlo.rhai`
//! (Beaver released from its cruise trim with drawn attitude, sideslip and a steady wind, RK4
//! at 0.02 s, 60 s each, four signals recorded every 0.2 s, four metrics), run on one thread
//! and on every CPU this process may use, in runs per second, and the parallel efficiency
//! rate(k threads) / (k · rate(one thread)).

use super::spread::Spread;
use crate::sim::batch::{BatchSpec, Draw, MonteCarlo, Param, Statistic};
use crate::sim::{Column, Method, SimSpec};
use dasmat_core::outputs::SignalId;
use std::time::{Duration, Instant};

/// Jobs per repetition.
const JOBS: usize = 48;

/// Batch runs per second on one thread, on `threads` threads, and the thread count.
pub struct BatchFigures {
    /// Runs per second, one thread.
    pub one: Spread,
    /// Runs per second, `threads` threads.
    pub all: Spread,
    /// The threads of the second measurement (the CPUs this process may use).
    pub threads: usize,
}

fn spec() -> Result<BatchSpec, String> {
    let ac = dasmat_core::aircraft::beaver::beaver::<f64>();
    let t = super::workload::cruise_trim(&ac)?;
    let mut base = SimSpec::new(t.x.to_vec(), t.u.to_vec());
    base.method = Method::Rk4;
    base.dt = 0.02;
    base.t_end = 60.0;
    base.record = [SignalId::H, SignalId::Phi, SignalId::V, SignalId::Beta]
        .map(Column::Output)
        .to_vec();
    base.record_every = 10;
    let deg = 1f64.to_radians();
    Ok(BatchSpec {
        base,
        sweep: None,
        monte_carlo: Some(MonteCarlo {
            runs: JOBS,
            seed: 20261213,
            draws: vec![
                ("x0.theta".into(), Param::InitialState(7), Draw::Normal(0.0, 2.0 * deg)),
                ("x0.phi".into(), Param::InitialState(8), Draw::Normal(0.0, 5.0 * deg)),
                ("x0.beta".into(), Param::InitialState(2), Draw::Normal(0.0, 2.0 * deg)),
                ("wind.speed".into(), Param::WindSpeed, Draw::Uniform(0.0, 8.0)),
                ("wind.from".into(), Param::WindFrom, Draw::Uniform(0.0, 360.0 * deg)),
            ],
        }),
        metrics: vec![
            (Statistic::MaxAbs, 1),
            (Statistic::Min, 0),
            (Statistic::Max, 2),
            (Statistic::Final, 0),
        ],
        runs_to: None,
    })
}

/// Runs per second of the batch on a pool of `threads` threads, repeated for about `seconds`.
fn runs_per_s(spec: &BatchSpec, threads: usize, seconds: f64) -> Result<Spread, String> {
    let ac = dasmat_core::aircraft::beaver::beaver::<f64>();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("bench: cannot start {threads} threads: {e}"))?;
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let mut rates = vec![];
    while Instant::now() < deadline || rates.len() < 3 {
        let t0 = Instant::now();
        let r = pool.install(|| spec.run(&ac, None, &|_, _| {}));
        let rate = JOBS as f64 / t0.elapsed().as_secs_f64();
        if let Some(bad) = r.rows.iter().find(|row| row.status != "ok") {
            return Err(format!("bench: batch job {} failed: {}", bad.job, bad.status));
        }
        rates.push(rate);
    }
    Spread::of_rates(&rates).ok_or_else(|| "bench: no batch measured".into())
}

/// The batch's throughput on one thread and on every CPU.
pub fn measure(seconds: f64) -> Result<BatchFigures, String> {
    let spec = spec()?;
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    Ok(BatchFigures {
        one: runs_per_s(&spec, 1, seconds)?,
        all: runs_per_s(&spec, threads, seconds)?,
        threads,
    })
}
