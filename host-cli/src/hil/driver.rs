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

    /// The error when the flight computer answered none of the `sent` samples: what was sent,
    /// what should have come back, what to check.
    fn silent(&self, sent: u64) -> String;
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
            "{} (and the report):\n{}",
            fc.silent(stats.sent),
            stats.report()
        )));
    }
    Ok((rec, stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hil::internal::Internal;
    use crate::hil::{LinkController, LinkOptions};
    use crate::sim::signal::HostSignal;
    use dasmat_core::aircraft::beaver::{beaver, cruise_request, Beaver};

    fn cruise(seconds: f64) -> (Beaver<f64>, SimSpec) {
        let ac = beaver::<f64>();
        let t = ac.trim(&cruise_request()).unwrap();
        let mut spec = SimSpec::new(t.x.to_vec(), t.u.to_vec());
        spec.dt = 0.01;
        spec.t_end = seconds;
        spec.record = crate::sim::columns(&ac, &["H".to_string()]).unwrap();
        (ac, spec)
    }

    fn in_process(spec: &SimSpec) -> LinkController<Internal> {
        LinkController::new(
            Internal::new(0.02),
            LinkOptions::lockstep(0.02),
            spec.u0.clone(),
            spec.x0[7],
            vec![],
            None,
        )
    }

    /// The flight computer's own logic, in this process, flown through the one driver: every
    /// sample answered, none lost, the trimmed Beaver still at its trimmed height.
    #[test]
    fn the_in_process_flight_computer_flies_through_the_shared_driver() {
        let (ac, spec) = cruise(2.0);
        let mut fc = in_process(&spec);
        let (rec, stats) = fly(&ac, &spec, &mut fc, Duration::from_secs(5), &|_| {}).unwrap();
        assert_eq!(
            (stats.sent, stats.received, stats.lost),
            (100, 100, 0),
            "{}",
            stats.report()
        );
        assert_eq!(fc.protocol(), "link");
        assert!((rec.time.last().copied().unwrap() - 2.0).abs() < 1e-9);
        let h = rec.names.iter().position(|n| n == "H").unwrap();
        let drift = rec.data[h].iter().map(|v| (v - spec.x0[11]).abs()).fold(0.0, f64::max);
        assert!(drift < 1.0, "height drifted {drift} m in 2 s from the trim");
    }

    /// Open-loop inputs or a native controller beside a flight computer: refused before a
    /// packet is sent.
    #[test]
    fn a_second_way_to_close_the_loop_is_refused_before_anything_is_sent() {
        let (ac, mut spec) = cruise(1.0);
        spec.inputs.push((0, HostSignal::Table(vec![0.0], vec![0.01])));
        let mut fc = in_process(&spec);
        let e = fly(&ac, &spec, &mut fc, Duration::from_secs(5), &|_| {}).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("link: with a flight computer in the loop the run has no other controller"),
            "{e}"
        );
        assert_eq!(fc.stats().sent, 0);
    }
}
