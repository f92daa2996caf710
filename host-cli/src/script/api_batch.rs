//! Batches in scripts: parameter sweeps and Monte Carlo runs of a simulation, on all cores,
//! sharded across machines with `dasmat run --shard K/N`.
//!
//! `let b = batch(sim); b.monte_carlo(200, 42); b.vary("x0.alpha", "normal", 0.0, deg(0.5));
//! b.metric("max_abs", "phi"); let r = b.run(60.0); r.write_csv("mc.csv");` (each job flies
//! 60 s, as `sim.run(60.0)` would).

use super::convert::{array, fail, finite, lift, numbers, R};
use super::sim_handle::{progress_bar, resolved, SimH};
use super::Context;
use crate::dispatch;
use crate::model::{control_index, Model};
use crate::sim::batch::{BatchResult, BatchSpec, Draw, Param, Statistic, MAX_JOBS};
use rhai::{Array, Dynamic, Engine, Map};
use std::sync::Arc;

/// A batch being set up.
#[derive(Clone, Debug)]
pub struct BatchH {
    sim: SimH,
    sweep: Option<(String, Vec<f64>)>,
    monte_carlo: Option<(usize, u64)>,
    draws: Vec<(String, Draw)>,
    metrics: Vec<(Statistic, String)>,
    runs_to: Option<String>,
}

/// Batch results.
#[derive(Clone, Debug)]
pub struct BatchResultsH(pub Arc<BatchResult>);

fn param<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, key: &str) -> Result<Param, String> {
    let states: Vec<&str> = (0..N).map(|i| ac.state_name(i)).collect();
    let bad = || {
        format!(
            "unknown batch parameter `{key}`; use x0.<state> (offset), u0.<control> (offset), input_scale.<control>, wind.speed or wind.from"
        )
    };
    match key.split_once('.') {
        Some(("x0", s)) => states
            .iter()
            .position(|n| *n == s)
            .map(Param::InitialState)
            .ok_or_else(|| format!("{}{}", bad(), crate::names::suggest(s, &states))),
        Some(("u0", c)) => control_index(ac.controls(), c).map(Param::Control),
        Some(("input_scale", c)) => control_index(ac.controls(), c).map(Param::InputScale),
        Some(("wind", "speed")) => Ok(Param::WindSpeed),
        Some(("wind", "from")) => Ok(Param::WindFrom),
        _ => Err(bad()),
    }
}

fn run_batch(ctx: &Context, b: &BatchH, t_end: f64) -> R<BatchResultsH> {
    if !(t_end.is_finite() && t_end > 0.0) {
        return fail(format!(
            "batch run: each job's duration must be a positive number of seconds, got {t_end}; e.g. b.run(60.0)"
        ));
    }
    if matches!(b.sim.closer, super::closer::LoopCloser::Closure(..)) {
        return fail("batch: runs in parallel need a native controller (built from blocks), not a script closure");
    }
    if b.sim.closer.is_flight_computer() {
        return fail(
            "batch: a flight computer on a link flies one run at a time; run the cases in a loop with sim.run instead",
        );
    }
    if b.sim.spec.stream.is_some() {
        return fail("batch: FlightGear shows one run at a time; take sim.flightgear off the batch's simulation");
    }
    if b.sim.spec.stream_to.is_some() {
        return fail(
            "batch: the jobs keep their samples for the metrics; take sim.record_to off the batch's simulation",
        );
    }
    if b.metrics.is_empty() {
        return fail("batch: add at least one metric, e.g. b.metric(\"max\", \"H\")");
    }
    let result = dispatch!(&b.sim.ac, ac => {
        let ac = ac.as_ref();
        let mut sim = b.sim.clone();
        // Every metric's signal is recorded.
        for (_, name) in &b.metrics {
            if !sim.record.contains(name) {
                sim.record.push(name.clone());
            }
        }
        let mut base = lift(resolved(ac, &sim))?;
        base.t_end = t_end;
        lift(crate::sim::whole_steps(t_end, base.dt, "batch run: each job's duration").map(|_| ()))?;
        let names: Vec<String> = sim.record.clone();
        let metrics = b
            .metrics
            .iter()
            .map(|(s, n)| (*s, names.iter().position(|x| x == n).unwrap_or(0)))
            .collect();
        let sweep = match &b.sweep {
            Some((key, vals)) => Some((key.clone(), lift(param(ac, key))?, vals.clone())),
            None => None,
        };
        let monte_carlo = match b.monte_carlo {
            Some((n, seed)) => {
                let draws = b.draws.iter().map(|(k, d)| Ok((k.clone(), lift(param(ac, k))?, d.clone()))).collect::<R<Vec<_>>>()?;
                Some(crate::sim::batch::MonteCarlo { runs: n, seed, draws })
            }
            None => None,
        };
        if sweep.is_none() && monte_carlo.is_none() {
            return fail("batch: call sweep(...) or monte_carlo(...) first");
        }
        if sweep.is_some() && monte_carlo.is_some() {
            return fail("batch: a batch is either a sweep or a Monte Carlo run, not both");
        }
        let runs_to = match &b.runs_to {
            Some(d) => Some(lift(ctx.output_path(d))?),
            None => None,
        };
        let spec = BatchSpec { base, sweep, monte_carlo, metrics, runs_to };
        let mine = match ctx.shard {
            Some((k, n)) => (0..spec.jobs()).filter(|j| j % n == k - 1).count(),
            None => spec.jobs(),
        };
        let pb = progress_bar(ctx, mine as u64, "batch runs");
        let r = spec.run(ac, ctx.shard, &|done, _| pb.set_position(done as u64));
        pb.finish_and_clear();
        r
    });
    Ok(BatchResultsH(Arc::new(result)))
}

/// The file name a sharded batch writes: `name.shard-K-of-N.csv`.
pub fn shard_file(name: &str, shard: Option<(usize, usize)>) -> String {
    match shard {
        None => name.to_string(),
        Some((k, n)) => match name.rsplit_once('.') {
            Some((stem, ext)) => format!("{stem}.shard-{k}-of-{n}.{ext}"),
            None => format!("{name}.shard-{k}-of-{n}"),
        },
    }
}

/// Registers the batch API; `script` is the script's identity (written in shard tables).
pub fn register(e: &mut Engine, ctx: Arc<Context>, script: String) {
    e.register_type_with_name::<BatchH>("Batch");
    e.register_type_with_name::<BatchResultsH>("BatchResults");
    e.register_fn("batch", |s: SimH| BatchH {
        sim: s,
        sweep: None,
        monte_carlo: None,
        draws: vec![],
        metrics: vec![],
        runs_to: None,
    });
    e.register_fn("record_runs", |b: &mut BatchH, folder: &str| {
        b.runs_to = Some(folder.to_string());
    });
    e.register_fn("sweep", |b: &mut BatchH, key: &str, values: Dynamic| -> R<()> {
        let v = numbers(&values, "sweep: values")?;
        if v.is_empty() {
            return fail("sweep: give at least one value");
        }
        b.sweep = Some((key.into(), v));
        Ok(())
    });
    e.register_fn("monte_carlo", |b: &mut BatchH, runs: Dynamic, seed: i64| -> R<()> {
        let runs = match (runs.as_int(), runs.as_float()) {
            (Ok(n), _) => n,
            (_, Ok(x)) if x.fract() == 0.0 && x.abs() < 9.0e18 => x as i64,
            _ => {
                return fail(format!(
                    "monte_carlo: the number of runs must be a whole number, got {runs}"
                ))
            }
        };
        if runs <= 0 || runs > MAX_JOBS as i64 {
            return fail(format!(
                "monte_carlo: the number of runs must be 1 to {MAX_JOBS}, got {runs}; split a larger campaign into batches with their own seeds"
            ));
        }
        b.monte_carlo = Some((runs as usize, seed as u64));
        Ok(())
    });
    e.register_fn(
        "vary",
        |b: &mut BatchH, key: &str, dist: &str, p1: Dynamic, p2: Dynamic| -> R<()> {
            let (p1, p2) = (finite(&p1, "vary")?, finite(&p2, "vary")?);
            let d = match dist {
                "normal" => {
                    if p2 < 0.0 {
                        return fail("vary: the standard deviation must not be negative");
                    }
                    Draw::Normal(p1, p2)
                }
                "uniform" => {
                    if p2 < p1 {
                        return fail("vary: uniform needs lo ≤ hi");
                    }
                    Draw::Uniform(p1, p2)
                }
                o => {
                    return fail(format!(
                        "vary: the distribution must be \"normal\" (mean, sigma) or \"uniform\" (lo, hi), got \"{o}\""
                    ))
                }
            };
            b.draws.push((key.into(), d));
            Ok(())
        },
    );
    e.register_fn("metric", |b: &mut BatchH, stat: &str, signal: &str| -> R<()> {
        b.metrics.push((lift(Statistic::parse(stat))?, signal.into()));
        Ok(())
    });
    let c = ctx.clone();
    e.register_fn("run", move |b: &mut BatchH, t_end: Dynamic| {
        run_batch(&c, b, finite(&t_end, "batch run: duration")?)
    });
    e.register_fn("run", |_: &mut BatchH| -> R<BatchResultsH> {
        fail("batch run: give each job's duration in seconds, as for sim.run: b.run(60.0)")
    });
    e.register_get("len", |r: &mut BatchResultsH| r.0.rows.len() as i64);
    e.register_get("jobs", |r: &mut BatchResultsH| r.0.jobs as i64);
    e.register_fn("metric", |r: &mut BatchResultsH, name: &str| -> R<Array> {
        Ok(array(&lift(r.0.metric(name))?))
    });
    e.register_get("rows", |r: &mut BatchResultsH| -> Array {
        r.0.rows
            .iter()
            .map(|row| {
                let mut m = Map::new();
                m.insert("job".into(), Dynamic::from_int(row.job as i64));
                for (n, v) in r.0.param_names.iter().zip(&row.params) {
                    m.insert(n.as_str().into(), Dynamic::from_float(*v));
                }
                for (n, v) in r.0.metric_names.iter().zip(&row.metrics) {
                    m.insert(n.as_str().into(), Dynamic::from_float(*v));
                }
                m.insert("status".into(), row.status.clone().into());
                Dynamic::from_map(m)
            })
            .collect()
    });
    let c = ctx;
    e.register_fn("write_csv", move |r: &mut BatchResultsH, file: &str| -> R<()> {
        let name = shard_file(file, c.shard);
        let text = match r.0.shard {
            Some(_) => r.0.to_shard_csv(&script),
            None => r.0.to_csv(),
        };
        lift(c.write_file(&name, |p| crate::sim::record::write_text(p, &text)))
    });
}
