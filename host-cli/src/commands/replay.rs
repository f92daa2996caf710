//! `dasmat replay FILE`: re-runs a recorded flight-computer-in-the-loop session against its
//! recorded commands; the trajectory is the original's, bit for bit.

use crate::aircraft;
use crate::dispatch;
use crate::hil::record::{read, ReadOptions, Recording};
use crate::script::api_sim_columns;
use crate::sim::{simulate, ClosureController, SimSpec};
use dasmat_core::outputs::Outputs;
use dasmat_core::wind::{AnyWind, ConstantWind};
use std::path::PathBuf;

/// Flags of `dasmat replay`.
#[derive(clap::Args)]
pub struct Args {
    /// A recording written by a run with `record` in its link settings.
    file: PathBuf,
    /// CSV file for the replayed trajectory.
    #[arg(long, short, value_name = "FILE")]
    out: PathBuf,
    /// Replay a recording that stops early (the run failed or was killed) or is damaged, up to
    /// its last intact recorded command.
    #[arg(long)]
    partial: bool,
    /// Replay a version-1 recording, which carries no checksums (its damage cannot be seen).
    #[arg(long)]
    unverified: bool,
}

struct Replay {
    period: f64,
    applied: Vec<Vec<f64>>,
    next: usize,
}

impl ClosureController for Replay {
    fn period(&self) -> f64 {
        self.period
    }
    fn call(&mut self, t: f64, _: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        let a = self
            .applied
            .get(self.next)
            .ok_or(format!("the recording ends before t = {t} s"))?;
        for (d, v) in dev.iter_mut().zip(a) {
            *d = *v;
        }
        self.next += 1;
        Ok(())
    }
}

/// Replays the recording.
pub fn run(a: &Args) -> Result<(), String> {
    let rec = read(
        &a.file,
        ReadOptions {
            partial: a.partial,
            unverified: a.unverified,
        },
    )?;
    if let Some(d) = &rec.damage {
        eprintln!(
            "warning: {d}; replaying the {} control samples before it",
            rec.applied.len()
        );
    }
    if rec.applied.is_empty() {
        return Err(format!(
            "{}: the recording holds no applied command to replay",
            a.file.display()
        ));
    }
    replay_recording(&rec, Some(a.out.clone()))?;
    println!(
        "replayed {} control samples{} ({} frames sent, {} received) from {} into {}",
        rec.applied.len(),
        match (rec.complete, &rec.damage) {
            (true, _) => "",
            (false, None) => " (partial recording)",
            (false, Some(_)) => " (partial recording, up to its damage)",
        },
        rec.frames.0,
        rec.frames.1,
        a.file.display(),
        a.out.display()
    );
    Ok(())
}

/// Re-runs a read recording against its applied commands (the path `dasmat replay` and
/// `dasmat view` share): the samples are streamed to `stream_to` when given (memory that does
/// not grow with the recording; the returned recording then keeps only the last sample), else
/// kept in the returned recording.
pub fn replay_recording(rec: &Recording, stream_to: Option<PathBuf>) -> Result<crate::sim::record::Recording, String> {
    let run = &rec.run;
    let any = aircraft::lookup(&run.aircraft)?;
    let n = rec.applied.len();
    dispatch!(&any, ac => {
        let ac = ac.as_ref();
        let mut spec = SimSpec::new(run.x0.clone(), run.u0.clone());
        spec.dt = run.dt;
        spec.t_end = n as f64 * run.period;
        spec.wind = match (run.wind_field, run.wind) {
            (Some(w), _) => w,
            (None, Some((v, from))) => AnyWind::Constant(ConstantWind::from_direction(v, from)),
            (None, None) => AnyWind::Zero,
        };
        spec.turbulence = run.turbulence;
        spec.record = api_sim_columns(ac, &run.record)?;
        spec.record_every = crate::sim::whole_steps(run.record_dt, run.dt, "the recording interval")?.max(1);
        spec.stream_to = stream_to;
        let mut r = Replay { period: run.period, applied: rec.applied.clone(), next: 0 };
        simulate(ac, &spec, Some(&mut r), &|_| {})
    })
}
