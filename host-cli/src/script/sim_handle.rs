//! A script simulation as it is being set up (`SimH`: aircraft, run, recording, stop
//! conditions, its one loop closer), its resolution into a run of the simulation shell, and the
//! results a run hands back (`ResultsH`). The protocols' script setup (`api_link`, `api_mavlink`,
//! `api_ardupilot`, `api_flightgear`) builds on these types, and `api_sim` runs them.

use super::closer::LoopCloser;
use super::convert::{fail, R};
use super::Context;
use crate::model::{AnyAircraft, Model};
use crate::sim::record::Recording;
use crate::sim::{columns, whole_steps, SimSpec, StopCondition};
use dasmat_core::outputs::Outputs;
use std::sync::Arc;

/// A simulation being set up.
#[derive(Clone, Debug)]
pub struct SimH {
    /// The aircraft.
    pub ac: AnyAircraft,
    /// The run.
    pub spec: SimSpec,
    /// Recorded names (resolved against the aircraft at run time).
    pub record: Vec<String>,
    /// Recording interval (s); 0: every step.
    pub record_dt: f64,
    /// Stop conditions: (name, above, value, text).
    pub stop: Vec<(String, bool, f64, String)>,
    /// How the loop is closed: one choice (open loop, a native controller, a closure, a flight
    /// computer behind a protocol).
    pub closer: LoopCloser,
    /// The instrumentation's errors (`sim.sensors`), applied to the recording.
    pub sensors: Option<crate::sim::sensors::SensorSet>,
}

/// Simulation results (and the link's statistics when a flight computer flew).
#[derive(Clone, Debug)]
pub struct ResultsH(pub Arc<Recording>, pub Option<Arc<crate::hil::LinkStats>>);

/// Outputs handed to a closure controller.
#[derive(Clone, Debug)]
pub struct OutputsH(pub Arc<Outputs<f64>>);

/// The recorded columns: default all 12 states (and engine states) and the controls.
pub fn default_record(ac: &AnyAircraft) -> Vec<String> {
    let mut v: Vec<String> = ac.state_names().iter().map(|s| s.to_string()).collect();
    v.extend(ac.controls().iter().map(|c| c.name.to_string()));
    v
}

/// The complete run for an aircraft: columns and stop conditions resolved.
pub fn resolved<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, sim: &SimH) -> Result<SimSpec, String> {
    let mut spec = sim.spec.clone();
    spec.controller = match &sim.closer {
        LoopCloser::Native(c) => Some(c.clone()),
        _ => None,
    };
    spec.record = columns(ac, &sim.record)?;
    spec.record_every = if sim.record_dt > 0.0 {
        whole_steps(sim.record_dt, spec.dt, "the recording interval")?.max(1)
    } else {
        1
    };
    spec.stop = vec![];
    for (name, above, value, text) in &sim.stop {
        let col = columns(ac, std::slice::from_ref(name))?[0];
        spec.stop.push(StopCondition {
            column: col,
            above: *above,
            value: *value,
            text: text.clone(),
        });
    }
    Ok(spec)
}

/// A progress bar on stderr when enabled.
pub fn progress_bar(ctx: &Context, len: u64, what: &str) -> indicatif::ProgressBar {
    if !ctx.progress {
        return indicatif::ProgressBar::hidden();
    }
    let pb = indicatif::ProgressBar::new(len);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:12} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    pb.set_prefix(what.to_string());
    pb
}

impl SimH {
    /// Closes the loop by `new` ([`LoopCloser::set`]: a second closer is an error naming both);
    /// a flight computer is refused as well when the simulation has open-loop inputs, since it
    /// produces every control itself.
    pub fn close_loop(&mut self, new: LoopCloser) -> R<()> {
        if new.is_flight_computer() && !self.spec.inputs.is_empty() {
            return fail(format!(
                "this simulation has open-loop inputs ({}); {} produces every control itself: fly the manoeuvre from the flight computer (its scenario commands), or drop the inputs",
                self.spec.inputs.len(),
                new.describe()
            ));
        }
        self.closer.set(new)
    }
}
