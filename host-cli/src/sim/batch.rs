//! Batches: many runs of one simulation with parameters swept or drawn at random (Monte Carlo),
//! run on all cores, optionally one shard of a cluster job.
//!
//! Job j of a Monte Carlo batch draws its parameters from the generator stream (seed, j), so a
//! job's result does not depend on which machine or shard runs it; shards run the jobs with
//! j mod N = K − 1, and merging the shards' tables gives the unsharded table.

use super::record::Recording;
use super::{simulate, SimSpec};
use crate::model::Model;
use dasmat_core::random::Rng;
use dasmat_core::wind::{AnyWind, ConstantWind};
use rayon::prelude::*;

/// A parameter a batch varies.
#[derive(Clone, Debug, PartialEq)]
pub enum Param {
    /// Offset added to an initial state.
    InitialState(usize),
    /// Offset added to a trim control.
    Control(usize),
    /// Wind speed (m/s).
    WindSpeed,
    /// Wind direction it blows from (rad).
    WindFrom,
    /// Scale factor on the open-loop inputs of a control.
    InputScale(usize),
}

/// How a parameter varies.
#[derive(Clone, Debug, PartialEq)]
pub enum Draw {
    /// Normal with this mean and standard deviation.
    Normal(f64, f64),
    /// Uniform in [lo, hi).
    Uniform(f64, f64),
}

/// A per-run figure of merit, computed from a recorded column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Statistic {
    /// Largest value.
    Max,
    /// Smallest value.
    Min,
    /// Largest |value|.
    MaxAbs,
    /// Last value.
    Final,
    /// Mean.
    Mean,
    /// Root mean square.
    Rms,
}

impl Statistic {
    /// From its name.
    pub fn parse(s: &str) -> Result<Self, String> {
        Ok(match s {
            "max" => Self::Max,
            "min" => Self::Min,
            "max_abs" => Self::MaxAbs,
            "final" => Self::Final,
            "mean" => Self::Mean,
            "rms" => Self::Rms,
            _ => {
                let all = ["max", "min", "max_abs", "final", "mean", "rms"];
                return Err(format!(
                    "unknown statistic `{s}`{}; use one of {}",
                    crate::names::suggest(s, &all),
                    all.join(", ")
                ));
            }
        })
    }
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Max => "max",
            Self::Min => "min",
            Self::MaxAbs => "max_abs",
            Self::Final => "final",
            Self::Mean => "mean",
            Self::Rms => "rms",
        }
    }
    /// The statistic of a series.
    pub fn of(self, v: &[f64]) -> f64 {
        let n = v.len().max(1) as f64;
        match self {
            Self::Max => v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            Self::Min => v.iter().cloned().fold(f64::INFINITY, f64::min),
            Self::MaxAbs => v.iter().fold(0.0, |m, x| m.max(x.abs())),
            Self::Final => v.last().copied().unwrap_or(f64::NAN),
            Self::Mean => v.iter().sum::<f64>() / n,
            Self::Rms => (v.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        }
    }
}

/// A Monte Carlo set-up: number of runs, seed, and the drawn parameters (name, parameter,
/// distribution).
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarlo {
    /// Number of runs.
    pub runs: usize,
    /// Seed of the generator streams.
    pub seed: u64,
    /// The drawn parameters.
    pub draws: Vec<(String, Param, Draw)>,
}

/// A batch: the base run, what varies, and what is measured.
#[derive(Clone, Debug)]
pub struct BatchSpec {
    /// The run every job starts from.
    pub base: SimSpec,
    /// Swept parameter and its values (one job per value), if a sweep.
    pub sweep: Option<(String, Param, Vec<f64>)>,
    /// Monte Carlo, if one.
    pub monte_carlo: Option<MonteCarlo>,
    /// Statistics: (statistic, column index in the base run's record).
    pub metrics: Vec<(Statistic, usize)>,
    /// A folder for each job's trajectory, `job-NNNNN.csv` (the CSV of `r.write_csv`), for
    /// `dasmat view`; None keeps only the metrics.
    pub runs_to: Option<std::path::PathBuf>,
}

/// One job's row.
#[derive(Clone, Debug, PartialEq)]
pub struct JobResult {
    /// Job index.
    pub job: usize,
    /// Parameter values used.
    pub params: Vec<f64>,
    /// Metric values (NaN when the run failed).
    pub metrics: Vec<f64>,
    /// `ok` or the error.
    pub status: String,
}

/// A batch's results.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchResult {
    /// Column names of the parameters.
    pub param_names: Vec<String>,
    /// Column names of the metrics (`max:H`, …).
    pub metric_names: Vec<String>,
    /// One row per job run here, in job order.
    pub rows: Vec<JobResult>,
    /// Total jobs in the batch (all shards).
    pub jobs: usize,
    /// The shard (K, N) this result covers, if sharded.
    pub shard: Option<(usize, usize)>,
    /// The Monte Carlo seed (None for a sweep).
    pub seed: Option<u64>,
}

/// The most jobs one batch may have (all shards together): 10⁷ runs of a minute each are
/// about four months of one core; a larger campaign is several batches with their own seeds.
pub const MAX_JOBS: usize = 10_000_000;

/// First word of a shard table's identity line.
pub const SHARD_MAGIC: &str = "# dasmat-batch-shard";
/// Version of the shard table layout.
pub const SHARD_VERSION: u32 = 1;

impl BatchSpec {
    /// Number of jobs.
    pub fn jobs(&self) -> usize {
        match (&self.sweep, &self.monte_carlo) {
            (Some((_, _, v)), _) => v.len(),
            (None, Some(mc)) => mc.runs,
            (None, None) => 1,
        }
    }

    /// The run and parameters of job j.
    fn job(&self, j: usize) -> (SimSpec, Vec<f64>) {
        let mut spec = self.base.clone();
        let mut values = vec![];
        let apply = |p: &Param, v: f64, spec: &mut SimSpec| match p {
            Param::InitialState(i) => spec.x0[*i] += v,
            Param::Control(c) => spec.u0[*c] += v,
            Param::WindSpeed | Param::WindFrom => {
                let (speed, from) = match spec.wind {
                    AnyWind::Constant(w) => {
                        let e = w.velocity();
                        ((e.x * e.x + e.y * e.y).sqrt(), (-e.y).atan2(-e.x))
                    }
                    _ => (0.0, 0.0),
                };
                let (speed, from) = if *p == Param::WindSpeed { (v, from) } else { (speed, v) };
                spec.wind = AnyWind::Constant(ConstantWind::from_direction(speed, from));
            }
            Param::InputScale(c) => {
                for (k, s) in spec.inputs.iter_mut() {
                    if k == c {
                        *s = super::signal::HostSignal::Scaled(v, Box::new(s.clone()));
                    }
                }
            }
        };
        if let Some((_, p, vals)) = &self.sweep {
            apply(p, vals[j], &mut spec);
            values.push(vals[j]);
        } else if let Some(mc) = &self.monte_carlo {
            let mut rng = Rng::stream(mc.seed, j as u64);
            // Each run flies through its own turbulence.
            if let Some(t) = spec.turbulence.as_mut() {
                t.seed = rng.next_u64();
            }
            for (_, p, d) in &mc.draws {
                let v = match d {
                    Draw::Normal(m, s) => m + s * rng.normal(),
                    Draw::Uniform(lo, hi) => rng.uniform_in(*lo, *hi),
                };
                apply(p, v, &mut spec);
                values.push(v);
            }
        }
        (spec, values)
    }

    /// Runs the jobs of this shard (all when `shard` is None) on all cores. `progress(done,
    /// total)` is called as jobs finish.
    pub fn run<A: Model<N, M>, const N: usize, const M: usize>(
        &self,
        ac: &A,
        shard: Option<(usize, usize)>,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> BatchResult {
        let jobs = self.jobs();
        let mine: Vec<usize> = (0..jobs)
            .filter(|j| shard.is_none_or(|(k, n)| j % n == k - 1))
            .collect();
        let done = std::sync::atomic::AtomicUsize::new(0);
        let total = mine.len();
        let mut rows: Vec<JobResult> = mine
            .par_iter()
            .map(|&j| {
                let (spec, params) = self.job(j);
                let result: Result<Recording, String> = simulate(ac, &spec, None, &|_| {});
                let result = match (result, &self.runs_to) {
                    (Ok(rec), Some(dir)) => rec.write_csv(&dir.join(format!("job-{j:05}.csv"))).map(|_| rec),
                    (r, _) => r,
                };
                let (metrics, status) = match result {
                    Ok(rec) => (
                        self.metrics.iter().map(|(s, c)| s.of(&rec.data[*c])).collect(),
                        "ok".to_string(),
                    ),
                    Err(e) => (vec![f64::NAN; self.metrics.len()], e),
                };
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(d, total);
                JobResult {
                    job: j,
                    params,
                    metrics,
                    status,
                }
            })
            .collect();
        rows.sort_by_key(|r| r.job);
        let param_names = match (&self.sweep, &self.monte_carlo) {
            (Some((n, _, _)), _) => vec![n.clone()],
            (None, Some(mc)) => mc.draws.iter().map(|x| x.0.clone()).collect(),
            _ => vec![],
        };
        let metric_names = self
            .metrics
            .iter()
            .map(|(s, c)| {
                let name = match self.base.record.get(*c) {
                    Some(col) => super::column_name_unit(ac, col).0,
                    None => format!("column{c}"),
                };
                format!("{}:{name}", s.name())
            })
            .collect();
        BatchResult {
            param_names,
            metric_names,
            rows,
            jobs,
            shard,
            seed: self.monte_carlo.as_ref().map(|mc| mc.seed),
        }
    }
}

impl BatchResult {
    /// CSV: `job`, parameters, metrics, `status`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("job");
        for n in self.param_names.iter().chain(&self.metric_names) {
            s.push(',');
            s.push_str(n);
        }
        s.push_str(",status\n");
        for r in &self.rows {
            s.push_str(&r.job.to_string());
            for v in r.params.iter().chain(&r.metrics) {
                s.push_str(&format!(",{v:?}"));
            }
            s.push_str(&format!(",\"{}\"\n", r.status.replace('"', "'")));
        }
        s
    }

    /// A shard table (`docs/file-formats.md`): the identity line `# dasmat-batch-shard 1
    /// script=HASH seed=SEED jobs=J shard=K/N`, the CSV of [`BatchResult::to_csv`], and the end
    /// line `# end rows=R crc32c=XXXXXXXX` (CRC-32C of every byte before it). `script` is the
    /// script's identity ([`crate::script::script_hash`]).
    pub fn to_shard_csv(&self, script: &str) -> String {
        let (k, n) = self.shard.unwrap_or((1, 1));
        let seed = self.seed.map(|s| s.to_string()).unwrap_or_else(|| "-".into());
        let mut s = format!(
            "{SHARD_MAGIC} {SHARD_VERSION} script={script} seed={seed} jobs={} shard={k}/{n}\n",
            self.jobs
        );
        s.push_str(&self.to_csv());
        let crc = dasmat_core::link::crc32c(s.as_bytes());
        s.push_str(&format!("# end rows={} crc32c={crc:08x}\n", self.rows.len()));
        s
    }

    /// The values of one metric over the rows (by name, e.g. `max:H`).
    pub fn metric(&self, name: &str) -> Result<Vec<f64>, String> {
        let names: Vec<&str> = self.metric_names.iter().map(String::as_str).collect();
        let i = self.metric_names.iter().position(|n| n == name).ok_or_else(|| {
            format!(
                "no metric `{name}`{}; the metrics are {}",
                crate::names::suggest(name, &names),
                names.join(", ")
            )
        })?;
        Ok(self.rows.iter().map(|r| r.metrics[i]).collect())
    }
}
