//! Real-time pacing: sample k leaves at k·period of wall-clock time after the first, and the
//! answer window closes when the next sample is due.

use super::LinkStats;
use std::time::{Duration, Instant};

/// The wall clock of a real-time run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pacer {
    /// The wall-clock instant of simulation time `epoch.1`.
    epoch: Option<(Instant, f64)>,
}

impl Pacer {
    /// Starts again from the next sample (after a resynchronisation).
    pub fn restart(&mut self) {
        self.epoch = None;
    }

    /// Sleeps until the sample at simulation time `t` is due, records how late it is (jitter)
    /// and whether its whole period had passed (overrun) in `stats`, and returns the instant its
    /// answer must have come by: the next sample's, less a millisecond (waking up costs about
    /// that), at most `timeout` from now. An instant, not a duration, so that a stall of this
    /// thread before the wait cannot lengthen it.
    pub fn wait(&mut self, t: f64, period: f64, timeout: Duration, stats: &mut LinkStats) -> Instant {
        let (t0, s0) = *self.epoch.get_or_insert((Instant::now(), t));
        let due = t0 + Duration::from_secs_f64((t - s0).max(0.0));
        let next = due + Duration::from_secs_f64(period);
        // Sleep to within a millisecond of the start, then spin, yielding the CPU between
        // looks at the clock (a flight computer on this CPU runs meanwhile): sleeps overshoot.
        loop {
            let now = Instant::now();
            if now >= due {
                break;
            }
            let left = due - now;
            if left > Duration::from_millis(1) {
                std::thread::sleep(left - Duration::from_millis(1));
            } else {
                std::thread::yield_now();
            }
        }
        let now = Instant::now();
        stats.jitter.push((now - due).as_secs_f64());
        if now >= next {
            stats.overruns += 1;
        }
        (next - Duration::from_millis(1)).max(now).min(now + timeout)
    }
}
