//! Link statistics: counters, round-trip latency, injected faults, the flight computer's own
//! counters and, in real time, the pacing jitter.

use dasmat_core::link::Counters;

/// Link statistics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinkStats {
    /// Sensor frames sent.
    pub sent: u64,
    /// Actuator frames received in time.
    pub received: u64,
    /// Control samples without an answer in time.
    pub lost: u64,
    /// Actuator frames that came after their sample was given up.
    pub late: u64,
    /// Actuator commands refused (non-finite, out of the control's limits, wrong channel
    /// count): handled as no answer, by the timeout policy.
    pub rejected: u64,
    /// The first refused command: its step and what was wrong.
    pub first_rejection: Option<String>,
    /// Frames of the flight computer's earlier sessions (before a restart) dropped.
    pub stale: u64,
    /// Intact frames of a session that is neither the flight computer's nor one a restart
    /// retired (a stray sender on the line), other than a handshake: dropped, the live session
    /// kept.
    pub foreign: u64,
    /// The decoder's counters (corrupt frames, resynchronisations …).
    pub decoder: Counters,
    /// Flight-computer restarts noticed.
    pub restarts: u64,
    /// Round-trip times (s), one per answered sample.
    pub latencies: Vec<f64>,
    /// Sensor frames the simulator dropped on purpose ([`super::Faults`]).
    pub injected_drops: u64,
    /// Sensor frames the simulator corrupted on purpose.
    pub injected_corruptions: u64,
    /// The flight computer's own counters, from its latest status answer.
    pub peer: Option<Counters>,
    /// The flight computer's autopilot mode words (`dasmat_core::fc::ModeWord`) as its status
    /// answers reported them, each with the simulation time it first came: one entry per change.
    pub modes: Vec<(f64, u32)>,
    /// Real time: how late each sensor frame left against the wall-clock schedule (s).
    pub jitter: Vec<f64>,
    /// Real time: samples that started after their whole period had passed.
    pub overruns: u64,
    /// The flight computer's session ids, in the order met (one more after each restart).
    pub sessions: Vec<u32>,
    /// Protocol-specific lines appended to the report (MAVLink counters, …).
    pub notes: Vec<String>,
}

impl LinkStats {
    /// The latency quantile q ∈ [0, 1] (s).
    pub fn latency(&self, q: f64) -> f64 {
        quantile(&self.latencies, q)
    }
    /// The real-time jitter quantile q ∈ [0, 1] (s); NaN in lockstep.
    pub fn jitter(&self, q: f64) -> f64 {
        quantile(&self.jitter, q)
    }
    /// Corrupt frames: CRC, COBS, oversize and malformed.
    pub fn corrupt(&self) -> u64 {
        let c = &self.decoder;
        (c.crc_errors + c.cobs_errors + c.oversize + c.malformed) as u64
    }
    /// A short line for live display.
    pub fn live(&self) -> String {
        format!(
            "{} sent, {} lost, {} late, {} rejected, {} corrupt, {} restarts, p50 {:.2} ms",
            self.sent,
            self.lost,
            self.late,
            self.rejected,
            self.corrupt(),
            self.restarts,
            1e3 * self.latency(0.5)
        )
    }
    /// A one-paragraph report.
    pub fn report(&self) -> String {
        let mut s = format!(
            "link: {} sent, {} answered, {} lost, {} late, {} corrupt, {} rejected, {} oversize, {} resynchronisations, {} restarts, {} stale, {} foreign; ",
            self.sent,
            self.received,
            self.lost,
            self.late,
            self.corrupt(),
            self.rejected,
            self.decoder.oversize,
            self.decoder.resyncs,
            self.restarts,
            self.stale,
            self.foreign,
        );
        if let Some(r) = &self.first_rejection {
            s += &format!("first rejected command at {r}; ");
        }
        s += &if self.latencies.is_empty() {
            "no round trips".to_string()
        } else {
            format!(
                "round trip p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms",
                1e3 * self.latency(0.5),
                1e3 * self.latency(0.99),
                1e3 * self.latency(1.0)
            )
        };
        if self.injected_drops + self.injected_corruptions > 0 {
            s += &format!(
                "; injected: {} sensor frames dropped, {} corrupted",
                self.injected_drops, self.injected_corruptions
            );
        }
        if let Some(p) = &self.peer {
            s += &format!(
                "; the flight computer received {} frames, {} corrupt ({} CRC, {} COBS, {} oversize, {} malformed), {} rejected",
                p.frames,
                p.crc_errors + p.cobs_errors + p.oversize + p.malformed,
                p.crc_errors,
                p.cobs_errors,
                p.oversize,
                p.malformed,
                p.rejected
            );
        }
        if self.sessions.len() > 1 {
            let ids: Vec<String> = self.sessions.iter().map(|s| format!("{s:08x}")).collect();
            s += &format!("; flight computer sessions {}", ids.join(" → "));
        }
        if !self.jitter.is_empty() {
            s += &format!(
                "; real time: send jitter p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms, {} overruns",
                1e3 * self.jitter(0.5),
                1e3 * self.jitter(0.99),
                1e3 * self.jitter(1.0),
                self.overruns
            );
        }
        for n in &self.notes {
            s += "\n";
            s += n;
        }
        s
    }
}

/// The q-quantile (nearest rank) of `v`; NaN when empty.
fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize]
}
