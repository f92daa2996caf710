//! A recorded flight-computer session flown again: the recording's run (aircraft, initial state,
//! step, wind, turbulence, recorded columns) against its applied commands, sample by sample, so
//! that the trajectory is the original's bit for bit (`dasmat replay`, `dasmat view` of a
//! `.hil` file).

use super::record::Recording;
use crate::aircraft;
use crate::dispatch;
use crate::sim::{simulate, ClosureController, SimSpec};
use dasmat_core::outputs::Outputs;
use dasmat_core::wind::{AnyWind, ConstantWind};
use std::path::PathBuf;

/// The recorded commands as a controller: the k-th call applies the k-th recorded sample.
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
        spec.record = crate::sim::columns(ac, &run.record)?;
        spec.record_every = crate::sim::whole_steps(run.record_dt, run.dt, "the recording interval")?.max(1);
        spec.stream_to = stream_to;
        let mut r = Replay { period: run.period, applied: rec.applied.clone(), next: 0 };
        simulate(ac, &spec, Some(&mut r), &|_| {})
    })
}
