//! A flight computer behind a protocol, as the simulation shell flies it. Every protocol (the
//! project's own link, MAVLink HIL, ArduPilot's JSON SITL) is a [`FlightComputer`]: a sampled
//! controller ([`ClosureController`]) that can wait for its far end, owns the run's session
//! recorder and keeps [`LinkStats`]. [`fly`] is the one run of them all: the refusal of a second
//! way to close the loop, the connection, the run, the recording's end mark (or, after a failed
//! run, the partial recording `dasmat replay --partial` reads), the statistics and the check that
//! the flight computer answered at all. What each protocol adds is its packets and its
//! counters; the pacing (`pacing`), the timeout and restart policies ([`super::TimeoutPolicy`],
//! [`super::RestartPolicy`]), the recorder (`record`) and replay (`replay`) are shared.

use super::record::Recorder;
use super::{LinkError, LinkStats};
use crate::model::Model;
use crate::sim::record::Recording;
use crate::sim::{simulate, ClosureController, SimSpec};
use std::time::Duration;

/// A flight computer on a protocol, driven by the simulation shell.
pub trait FlightComputer: ClosureController {
    /// The protocol's name, as messages start with it (`link`, `mavlink`, `ardupilot`).
    fn protocol(&self) -> &'static str;

    /// Waits up to `patience` for the flight computer: the handshake, its heartbeat or its
    /// first packet, as the protocol has it.
    fn connect(&mut self, patience: Duration) -> Result<(), LinkError>;

    /// The session recorder, when the run records.
    fn recorder(&mut self) -> Option<&mut Recorder>;

    /// After a complete run: the protocol's goodbye, if it has one, then the recording's end
    /// mark. The default has no goodbye.
    fn shutdown(&mut self) -> Result<(), LinkError> {
        match self.recorder() {
            Some(r) => Ok(r.finish()?),
            None => Ok(()),
        }
    }

    /// After a run that failed with `why`: the protocol's goodbye, if any (one short try), and
    /// the recording flushed without its end mark; the message to show, saying where the flight
    /// so far is kept. The default has no goodbye.
    fn abandon(&mut self, why: String) -> String {
        let kept = self.recorder().map(Recorder::keep_partial).unwrap_or_default();
        format!("{why}{kept}")
    }

    /// The statistics, with the protocol's own counters as a note.
    fn stats(&self) -> LinkStats;

    /// What to check when the flight computer answered none of the samples (after "the flight
    /// computer answered none of the N samples").
    fn silent_advice(&self) -> &'static str;
}

/// Refuses a run that has a native controller or open-loop inputs besides its flight computer
/// (on `protocol`): checked before a recording file is made or a packet sent.
pub fn alone(spec: &SimSpec, protocol: &str) -> Result<(), LinkError> {
    if spec.controller.is_some() || !spec.inputs.is_empty() {
        return Err(LinkError::Failed(format!(
            "{protocol}: with a flight computer in the loop the run has no other controller and no open-loop inputs"
        )));
    }
    Ok(())
}

/// Flies `spec` with the flight computer `fc` closing the loop: connects (waiting up to
/// `patience`), runs, ends the recording, and hands back the recording and the statistics. A run
/// that also has a native controller or open-loop inputs is refused before anything is sent; a
/// flight computer that answered none of the samples is an error with the report.
pub fn fly<A: Model<N, M>, F: FlightComputer, const N: usize, const M: usize>(
    ac: &A,
    spec: &SimSpec,
    fc: &mut F,
    patience: Duration,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<(Recording, LinkStats), LinkError> {
    alone(spec, fc.protocol())?;
    fc.connect(patience)?;
    let rec = simulate(ac, spec, Some(&mut *fc), progress).map_err(|e| LinkError::Failed(fc.abandon(e)))?;
    fc.shutdown()?;
    let stats = fc.stats();
    if stats.received == 0 && stats.sent > 0 {
        return Err(LinkError::Failed(format!(
            "{}: the flight computer answered none of the {} samples; {} (and the report):\n{}",
            fc.protocol(),
            stats.sent,
            fc.silent_advice(),
            stats.report()
        )));
    }
    Ok((rec, stats))
}
