//! Flight computer in the loop: the simulator's side of the link.
//!
//! [`LinkController`] is the closed-loop shell's controller when the flight computer is real
//! (or the emulated firmware, or the software-in-the-loop process): at each control sample it
//! sends a sensor frame for step k and, in lockstep, waits for the actuator frame that answers k,
//! with a bounded wait and a policy on timeout (hold the last command, or abort). It handshakes
//! (protocol version and schema hash), sends the trim and the scenario's commands, notices a
//! restart of the flight computer (its session id changes) and resynchronises or stops, counts
//! everything and measures the round-trip latency; it can record every frame and every applied
//! command, and [`replay`] re-runs a recorded session bit for bit.

pub mod record;
pub mod transport;

use crate::sim::ClosureController;
use dasmat_core::fc::sensor_frame;
use dasmat_core::fc::session::command;
use dasmat_core::link::{
    encode, schema_hash, Command, Counters, Decoder, Handshake, Header, Message, MAX_ACTUATORS, MAX_WIRE,
    PROTOCOL_VERSION,
};
use dasmat_core::outputs::Outputs;
use record::Recorder;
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
    /// The decoder's counters (corrupt frames, resynchronisations …).
    pub decoder: Counters,
    /// Flight-computer restarts noticed.
    pub restarts: u64,
    /// Round-trip times (s), one per answered sample.
    pub latencies: Vec<f64>,
}

impl LinkStats {
    /// The latency quantile q ∈ [0, 1] (s).
    pub fn latency(&self, q: f64) -> f64 {
        if self.latencies.is_empty() {
            return f64::NAN;
        }
        let mut v = self.latencies.clone();
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q).round() as usize]
    }
    /// Corrupt frames: CRC, COBS, oversize and malformed.
    pub fn corrupt(&self) -> u64 {
        let c = &self.decoder;
        (c.crc_errors + c.cobs_errors + c.oversize + c.malformed) as u64
    }
    /// A one-paragraph report.
    pub fn report(&self) -> String {
        format!(
            "link: {} sent, {} answered, {} lost, {} late, {} corrupt, {} resynchronisations, {} restarts; round trip p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms",
            self.sent,
            self.received,
            self.lost,
            self.late,
            self.corrupt(),
            self.decoder.resyncs,
            self.restarts,
            1e3 * self.latency(0.5),
            1e3 * self.latency(0.99),
            1e3 * self.latency(1.0)
        )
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

/// The simulator's side of the link, as a controller of the closed-loop shell.
pub struct LinkController<T: Transport> {
    transport: T,
    period: f64,
    timeout: Duration,
    policy: TimeoutPolicy,
    restart: RestartPolicy,
    session: u32,
    seq: u32,
    peer: Option<u32>,
    decoder: Decoder,
    trim: Vec<f64>,
    theta_trim: f32,
    schedule: Vec<Scheduled>,
    next: usize,
    held: Vec<f64>,
    /// Statistics.
    pub stats: LinkStats,
    recorder: Option<Recorder>,
}

impl<T: Transport> LinkController<T> {
    /// A controller over `transport`, sampling every `period` s, waiting `timeout` for each
    /// answer; `trim` are the trim controls, `theta_trim` the trim pitch attitude.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        transport: T,
        period: f64,
        timeout: Duration,
        policy: TimeoutPolicy,
        restart: RestartPolicy,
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
            period,
            timeout,
            policy,
            restart,
            session,
            seq: 0,
            peer: None,
            decoder: Decoder::new(),
            trim,
            theta_trim: theta_trim as f32,
            schedule,
            next: 0,
            held: vec![0.0; n],
            stats: LinkStats::default(),
            recorder,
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
        if let Some(r) = self.recorder.as_mut() {
            r.frame(0, time, &buf[..n])?;
        }
        self.transport
            .send(&buf[..n])
            .map_err(|e| format!("link: send failed: {e}"))
    }

    /// Receives until `want` accepts a frame or `timeout` passes; returns that frame.
    fn wait(
        &mut self,
        timeout: Duration,
        time: f64,
        mut want: impl FnMut(&Header, &Message, &mut LinkStats) -> bool,
    ) -> Result<Option<(Header, Message)>, String> {
        let deadline = Instant::now() + timeout;
        let mut buf = [0u8; 2048];
        loop {
            let now = Instant::now();
            if now >= deadline {
                return Ok(None);
            }
            let Some(n) = self
                .transport
                .recv(&mut buf, deadline - now)
                .map_err(|e| format!("link: receive failed: {e}"))?
            else {
                return Ok(None);
            };
            if let Some(r) = self.recorder.as_mut() {
                r.frame(1, time, &buf[..n])?;
            }
            let mut found = None;
            let mut frames = vec![];
            self.decoder.feed(&buf[..n], |h, m| frames.push((h, m)));
            for (h, m) in frames {
                if let (Some(p), Message::Actuator(_) | Message::Handshake(_)) = (self.peer, &m) {
                    if h.session != p && found.is_none() {
                        return Err(format!("restart:{}", h.session));
                    }
                }
                if found.is_none() && want(&h, &m, &mut self.stats) {
                    found = Some((h, m));
                }
            }
            self.stats.decoder = self.decoder.counters;
            if found.is_some() {
                return Ok(found);
            }
        }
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
                }),
            )?;
            let got = self.wait(Duration::from_millis(300), 0.0, |_, m, _| {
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
                self.peer = Some(h.session);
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
                    Duration::from_millis(300),
                    time,
                    |_, m, _| matches!(m, Message::Command(a) if a.kind == kind),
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
        let c = Command {
            kind: command::SHUTDOWN,
            ..Default::default()
        };
        self.command(&c, 0.0)?;
        if let Some(r) = self.recorder.as_mut() {
            r.finish()?;
        }
        Ok(())
    }

    fn sample(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        while self.next < self.schedule.len() && self.schedule[self.next].t <= t + 1e-9 {
            let c = self.schedule[self.next].command;
            self.command(&c, t)?;
            self.next += 1;
        }
        let step = (t / self.period).round() as u64;
        let frame = sensor_frame(outputs);
        let sent_at = Instant::now();
        self.send(step, t, &Message::Sensor(frame))?;
        self.stats.sent += 1;
        let got = self.wait(self.timeout, t, |_, m, stats| match m {
            Message::Actuator(a) if a.echo_step == step => true,
            Message::Actuator(a) if a.echo_step < step => {
                stats.late += 1;
                false
            }
            _ => false,
        })?;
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
                if self.policy == TimeoutPolicy::Abort {
                    return Err(format!(
                        "link: no actuator frame for step {step} within {:.0} ms (timeout policy: abort); {}",
                        1e3 * self.timeout.as_secs_f64(),
                        self.stats.report()
                    ));
                }
            }
        }
        dev.copy_from_slice(&self.held[..dev.len()]);
        if let Some(r) = self.recorder.as_mut() {
            r.applied(step, dev)?;
        }
        Ok(())
    }
}

impl<T: Transport> ClosureController for LinkController<T> {
    fn period(&self) -> f64 {
        self.period
    }
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        match self.sample(t, outputs, dev) {
            Err(e) if e.starts_with("restart:") => {
                self.stats.restarts += 1;
                match self.restart {
                    RestartPolicy::Stop => Err(format!(
                        "link: the flight computer restarted (new session {}); stopping as asked",
                        &e[8..]
                    )),
                    RestartPolicy::Resync => {
                        // A restarted flight computer knows nothing: trim, then the scenario's
                        // commands so far, in order.
                        self.connect(Duration::from_secs(10))?;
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
