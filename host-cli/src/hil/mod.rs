//! Flight computer in the loop: the simulator's side of the link.
//!
//! [`LinkController`] is the closed-loop shell's controller when the flight computer is real
//! (or the emulated firmware, or the software-in-the-loop process): at each control sample it
//! sends a sensor frame for step k and, in lockstep, waits for the actuator frame that answers k,
//! with a bounded wait and a policy on timeout (hold the last command, or abort); in real time
//! it paces the samples by the wall clock instead and measures the jitter. It handshakes
//! (protocol version and schema hash), sends the trim and the scenario's commands, notices a
//! restart of the flight computer (its session id changes) and resynchronises or stops, counts
//! everything and measures the round-trip latency; it can record every frame and every applied
//! command, and `dasmat replay` (`crate::commands::replay`) re-runs a recorded session bit for bit.

pub mod pacing;
pub mod record;
pub mod stats;
pub mod transport;

use crate::sim::ClosureController;
use dasmat_core::fc::sensor_frame;
use dasmat_core::fc::session::command;
use dasmat_core::link::{
    encode, schema_hash, Command, Decoder, Handshake, Header, Message, MAX_ACTUATORS, MAX_WIRE, PROTOCOL_VERSION,
};
use dasmat_core::outputs::Outputs;
use record::Recorder;
pub use stats::LinkStats;
use std::time::{Duration, Instant};
use transport::Transport;

/// What to do when the actuator frame does not come in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeoutPolicy {
    /// Keep the last command.
    Hold,
    /// Stop the run with a report.
    Abort,
}

/// What to do when the flight computer restarts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RestartPolicy {
    /// Handshake again, send the trim again, carry on.
    Resync,
    /// Stop the run.
    Stop,
}

/// How the samples are paced.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pacing {
    /// The simulation waits for each answer (as fast as the flight computer answers).
    Lockstep,
    /// Sample k leaves at k·period of wall-clock time after the first; an answer that misses
    /// the next sample's start is given up (held) and counted late when it comes.
    RealTime,
}

/// Faults the simulator injects into the sensor frames it sends, to test how the flight
/// computer and the link cope: every Nth frame not sent, every Mth sent with a byte flipped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Faults {
    /// Drop every Nth sensor frame (0: never).
    pub drop_every: u64,
    /// Corrupt one byte of every Mth sensor frame (0: never).
    pub corrupt_every: u64,
}

/// How a link runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkOptions {
    /// Control period (s).
    pub period: f64,
    /// The longest wait for an answer.
    pub timeout: Duration,
    /// What to do when it does not come.
    pub on_timeout: TimeoutPolicy,
    /// What to do when the flight computer restarts.
    pub on_restart: RestartPolicy,
    /// Lockstep or real time.
    pub pacing: Pacing,
    /// Injected faults.
    pub faults: Faults,
}

impl LinkOptions {
    /// Lockstep at `period` with a 200 ms timeout, holding on timeout, resynchronising after a
    /// restart, no faults.
    pub fn lockstep(period: f64) -> Self {
        Self {
            period,
            timeout: Duration::from_millis(200),
            on_timeout: TimeoutPolicy::Hold,
            on_restart: RestartPolicy::Resync,
            pacing: Pacing::Lockstep,
            faults: Faults::default(),
        }
    }
}

/// A scenario command at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scheduled {
    /// When (s).
    pub t: f64,
    /// The command.
    pub command: Command,
}

/// A receiver of live statistics (a progress bar's message, a log line).
pub type LiveReport = Box<dyn FnMut(&LinkStats)>;

/// The simulator's side of the link, as a controller of the closed-loop shell.
pub struct LinkController<T: Transport> {
    transport: T,
    opt: LinkOptions,
    session: u32,
    seq: u32,
    peer: Option<u32>,
    decoder: Decoder,
    trim: Vec<f64>,
    theta_trim: f32,
    schedule: Vec<Scheduled>,
    next: usize,
    held: Vec<f64>,
    /// Sensor frames offered to the transport (for fault injection).
    offered: u64,
    /// Real time: the wall clock.
    pacer: pacing::Pacer,
    /// Statistics.
    pub stats: LinkStats,
    recorder: Option<Recorder>,
    /// Called about once a second of wall-clock time with the statistics so far.
    pub live: Option<LiveReport>,
    last_live: Instant,
}

impl<T: Transport> LinkController<T> {
    /// A controller over `transport`, run as `opt` says; `trim` are the trim controls,
    /// `theta_trim` the trim pitch attitude, `schedule` the scenario's commands.
    pub fn new(
        transport: T,
        opt: LinkOptions,
        trim: Vec<f64>,
        theta_trim: f64,
        schedule: Vec<Scheduled>,
        recorder: Option<Recorder>,
    ) -> Self {
        let session = (std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(1)
            ^ std::process::id())
            | 1;
        let n = trim.len();
        Self {
            transport,
            opt,
            session,
            seq: 0,
            peer: None,
            decoder: Decoder::new(),
            trim,
            theta_trim: theta_trim as f32,
            schedule,
            next: 0,
            held: vec![0.0; n],
            offered: 0,
            pacer: pacing::Pacer::default(),
            stats: LinkStats::default(),
            recorder,
            live: None,
            last_live: Instant::now(),
        }
    }

    fn send(&mut self, step: u64, time: f64, m: &Message) -> Result<(), String> {
        self.seq = self.seq.wrapping_add(1);
        let h = Header {
            session: self.session,
            seq: self.seq,
            step,
            time,
        };
        let mut buf = [0u8; MAX_WIRE];
        let n = encode(&h, m, &mut buf).map_err(|e| format!("link: cannot encode a frame: {e}"))?;
        if let Message::Sensor(_) = m {
            self.offered += 1;
            let f = self.opt.faults;
            if f.drop_every > 0 && self.offered % f.drop_every == 0 {
                self.stats.injected_drops += 1;
                return Ok(());
            }
            if f.corrupt_every > 0 && self.offered % f.corrupt_every == 0 {
                // A byte in the payload, changed to a value that is not the delimiter.
                let b = &mut buf[n / 2];
                *b = if *b == 0x55 { 0xAA } else { *b ^ 0x55 };
                self.stats.injected_corruptions += 1;
            }
        }
        if let Some(r) = self.recorder.as_mut() {
            r.frame(0, time, &buf[..n])?;
        }
        self.transport
            .send(&buf[..n])
            .map_err(|e| format!("link: send failed: {e}"))
    }

    /// Receives until `want` accepts a frame or `deadline` passes; returns that frame.
    fn wait(
        &mut self,
        deadline: Instant,
        time: f64,
        mut want: impl FnMut(&Header, &Message) -> bool,
    ) -> Result<Option<(Header, Message)>, String> {
        let mut found = None;
        let (recorder, decoder, stats, peer) = (&mut self.recorder, &mut self.decoder, &mut self.stats, self.peer);
        transport::recv_until(&mut self.transport, deadline, "link", |bytes| {
            if let Some(r) = recorder.as_mut() {
                r.frame(1, time, bytes)?;
            }
            let mut frames = vec![];
            decoder.feed(bytes, |h, m| frames.push((h, m)));
            for (h, m) in frames {
                if let (Some(p), Message::Actuator(_) | Message::Handshake(_)) = (peer, &m) {
                    if h.session != p && found.is_none() {
                        return Err(format!("restart:{}", h.session));
                    }
                }
                if let Message::Status(c) = m {
                    stats.peer = Some(c);
                }
                if found.is_none() && want(&h, &m) {
                    found = Some((h, m));
                } else if let Message::Actuator(_) = m {
                    // Not the answer waited for: one that comes after its sample was given up.
                    stats.late += 1;
                }
            }
            stats.decoder = decoder.counters;
            Ok(found.is_some())
        })?;
        Ok(found)
    }

    /// Handshake (repeated every 300 ms until answered, for at most `patience`), then the trim.
    pub fn connect(&mut self, patience: Duration) -> Result<(), String> {
        let start = Instant::now();
        self.peer = None;
        loop {
            if start.elapsed() > patience {
                return Err(format!(
                    "link: no handshake answer from the flight computer in {:.1} s; is it running and reachable?",
                    patience.as_secs_f64()
                ));
            }
            self.send(
                0,
                0.0,
                &Message::Handshake(Handshake {
                    version: PROTOCOL_VERSION,
                    schema: schema_hash(),
                    role: 0,
                    period: self.opt.period as f32,
                }),
            )?;
            let got = self.wait(Instant::now() + Duration::from_millis(300), 0.0, |_, m| {
                matches!(m, Message::Handshake(_))
            })?;
            if let Some((h, Message::Handshake(hs))) = got {
                if hs.version != PROTOCOL_VERSION || hs.schema != schema_hash() {
                    return Err(format!(
                        "link: the flight computer speaks protocol {} with schema {:08x}; this simulator speaks {} with {:08x}: rebuild one side",
                        hs.version,
                        hs.schema,
                        PROTOCOL_VERSION,
                        schema_hash()
                    ));
                }
                // The control laws are discretised for the flight computer's period: sampling
                // at another one would run them at the wrong rate.
                let ours = self.opt.period as f32;
                if hs.period > 0.0 && (hs.period - ours).abs() > 1e-6 * ours {
                    return Err(format!(
                        "link: the flight computer runs its control laws every {} s, this run samples every {} s: set the link's period to {}",
                        hs.period, ours, hs.period
                    ));
                }
                self.peer = Some(h.session);
                self.stats.sessions.push(h.session);
                break;
            }
        }
        let mut values = [0.0f32; MAX_ACTUATORS];
        for (v, t) in values.iter_mut().zip(&self.trim) {
            *v = *t as f32;
        }
        let trim = Command {
            kind: command::TRIM,
            value: self.theta_trim,
            count: self.trim.len().min(MAX_ACTUATORS) as u8,
            values,
        };
        self.command(&trim, 0.0)
    }

    /// Sends a command and waits for its acknowledgement.
    fn command(&mut self, c: &Command, time: f64) -> Result<(), String> {
        for _ in 0..10 {
            self.send(0, time, &Message::Command(*c))?;
            let kind = c.kind;
            if self
                .wait(
                    Instant::now() + Duration::from_millis(300),
                    time,
                    |_, m| matches!(m, Message::Command(a) if a.kind == kind),
                )?
                .is_some()
            {
                return Ok(());
            }
        }
        Err(format!(
            "link: the flight computer did not acknowledge command {}",
            c.kind
        ))
    }

    /// Ends the session: asks the flight computer to stop and waits for its acknowledgement.
    pub fn shutdown(&mut self) -> Result<(), String> {
        self.exchange_status(0.0)?;
        let c = Command {
            kind: command::SHUTDOWN,
            ..Default::default()
        };
        match self.command(&c, 0.0) {
            // A flight computer that stops as asked may close the line before its
            // acknowledgement is read (an emulator exiting closes its pseudo-terminal).
            Err(e) if e.starts_with("link: receive failed") && self.closed_after_shutdown() => {}
            other => other?,
        }
        if let Some(r) = self.recorder.as_mut() {
            r.finish()?;
        }
        Ok(())
    }

    /// Whether the transport now reports the far end gone (after a shutdown was sent).
    fn closed_after_shutdown(&mut self) -> bool {
        let mut buf = [0u8; 64];
        self.transport.recv(&mut buf, Duration::from_millis(1)).is_err()
    }

    /// Sends this side's counters and waits (briefly) for the flight computer's.
    fn exchange_status(&mut self, time: f64) -> Result<(), String> {
        for _ in 0..3 {
            let mut c = self.stats.decoder;
            c.sent = self.seq.wrapping_add(1);
            self.send(0, time, &Message::Status(c))?;
            let got = self.wait(Instant::now() + Duration::from_millis(300), time, |_, m| {
                matches!(m, Message::Status(_))
            })?;
            if got.is_some() {
                return Ok(());
            }
        }
        Ok(())
    }

    fn sample(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        while self.next < self.schedule.len() && self.schedule[self.next].t <= t + 1e-9 {
            let c = self.schedule[self.next].command;
            self.command(&c, t)?;
            self.next += 1;
        }
        let step = (t / self.opt.period).round() as u64;
        // About once a second, counters both ways (the flight computer's answer comes in
        // with the next frames).
        let per_second = (1.0 / self.opt.period).round().max(1.0) as u64;
        if step > 0 && step % per_second == 0 {
            let mut c = self.stats.decoder;
            c.sent = self.seq.wrapping_add(1);
            self.send(step, t, &Message::Status(c))?;
        }
        let frame = sensor_frame(outputs);
        let deadline = match self.opt.pacing {
            Pacing::Lockstep => None,
            Pacing::RealTime => Some(self.pacer.wait(t, self.opt.period, self.opt.timeout, &mut self.stats)),
        };
        let sent_at = Instant::now();
        self.send(step, t, &Message::Sensor(frame))?;
        self.stats.sent += 1;
        let deadline = deadline.unwrap_or_else(|| Instant::now() + self.opt.timeout);
        let got = self.wait(deadline, t, |h, m| match m {
            Message::Actuator(a) => a.echo_step == step,
            // A handshake answering this very frame: the flight computer lost its set-up
            // (it restarted, even if its session id did not change).
            Message::Handshake(_) => h.step == step,
            _ => false,
        })?;
        if let Some((h, Message::Handshake(_))) = got {
            return Err(format!("restart:{}", h.session));
        }
        match got {
            Some((_, Message::Actuator(a))) => {
                self.stats.received += 1;
                self.stats.latencies.push(sent_at.elapsed().as_secs_f64());
                for (i, h) in self.held.iter_mut().enumerate() {
                    if i < a.count as usize {
                        *h = a.commands[i] as f64 - self.trim[i];
                    }
                }
            }
            _ => {
                self.stats.lost += 1;
                if self.opt.on_timeout == TimeoutPolicy::Abort {
                    return Err(format!(
                        "link: no actuator frame for step {step} within {:.0} ms (timeout policy: abort); {}",
                        1e3 * (deadline - sent_at).as_secs_f64(),
                        self.stats.report()
                    ));
                }
            }
        }
        dev.copy_from_slice(&self.held[..dev.len()]);
        if let Some(r) = self.recorder.as_mut() {
            r.applied(step, dev)?;
        }
        if self.last_live.elapsed() >= Duration::from_secs(1) {
            self.last_live = Instant::now();
            if let Some(f) = self.live.as_mut() {
                f(&self.stats);
            }
        }
        Ok(())
    }
}

impl<T: Transport> ClosureController for LinkController<T> {
    fn period(&self) -> f64 {
        self.opt.period
    }
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        match self.sample(t, outputs, dev) {
            Err(e) if e.starts_with("restart:") => {
                self.stats.restarts += 1;
                match self.opt.on_restart {
                    RestartPolicy::Stop => Err(format!(
                        "link: the flight computer restarted (new session {}); stopping as asked",
                        &e[8..]
                    )),
                    RestartPolicy::Resync => {
                        // A restarted flight computer knows nothing: trim, then the scenario's
                        // commands so far, in order.
                        self.connect(Duration::from_secs(10))?;
                        self.pacer.restart();
                        for i in 0..self.next {
                            let c = self.schedule[i].command;
                            self.command(&c, t)?;
                        }
                        self.sample(t, outputs, dev)
                    }
                }
            }
            other => other,
        }
    }
}
