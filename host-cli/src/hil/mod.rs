//! Flight computer in the loop: the simulator's side of the link.
//!
//! [`LinkController`] is the closed-loop shell's controller when the flight computer is real
//! (or the emulated firmware, or the software-in-the-loop process): at each control sample it
//! sends a sensor frame for step k and, in lockstep, waits for the actuator frame that answers k,
//! with a bounded wait and a policy on timeout (hold the last command, or abort); in real time
//! it paces the samples by the wall clock instead and measures the jitter. It handshakes
//! (protocol version and schema hash), sends the trim and the scenario's commands, notices a
//! restart of the flight computer (a handshake with a new session id, or its handshake
//! answering a sensor frame) and resynchronises or stops, drops other frames of unknown sessions,
//! counts everything and measures the round-trip latency; it can record every frame and every
//! applied command, and `dasmat replay` ([`replay`]) re-runs a recorded session bit for bit.

pub mod driver;
pub mod internal;
pub mod measure;
pub mod pacing;
pub mod record;
pub mod replay;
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
use transport::{Direction, Transport, TransportError};

/// Why the link stopped: typed, so that control flow never reads error texts.
#[derive(Debug)]
pub enum LinkError {
    /// The transport failed (the far end went away, the device was unplugged, …).
    Transport(TransportError),
    /// The flight computer restarted: a handshake of session `0` (new, or the same one
    /// answering a sensor frame with its handshake) came.
    Restart(u32),
    /// Anything else; the text says what happened and what to do.
    Failed(String),
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Transport(e) => e.fmt(f),
            Self::Restart(id) => write!(f, "link: the flight computer restarted (session {id:08x})"),
            Self::Failed(m) => f.write_str(m),
        }
    }
}

impl From<TransportError> for LinkError {
    fn from(e: TransportError) -> Self {
        Self::Transport(e)
    }
}

impl From<String> for LinkError {
    fn from(m: String) -> Self {
        Self::Failed(m)
    }
}

impl From<LinkError> for String {
    fn from(e: LinkError) -> String {
        e.to_string()
    }
}

/// The most restarts handled within one control sample before the run stops (a flight computer
/// restarting over and over).
const MAX_RESTARTS_PER_SAMPLE: u32 = 5;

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
    /// Sessions of the flight computer that a restart replaced: their frames are stale.
    retired: Vec<u32>,
    decoder: Decoder,
    /// The receive buffer (larger than any datagram).
    rx: Vec<u8>,
    /// Each control's (lowest, highest) value: commands outside are refused.
    limits: Vec<(f64, f64)>,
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
    /// The time of the last sample (s): the final status exchange is stamped with it.
    last_t: f64,
    /// Seeded noise on the navigation receivers' deviations in the sensor frames.
    nav_noise: Option<dasmat_core::nav::ReceiverNoise>,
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
            retired: vec![],
            decoder: Decoder::new(),
            rx: vec![0; transport::RECV_BUFFER],
            limits: vec![(f64::NEG_INFINITY, f64::INFINITY); n],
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
            last_t: 0.0,
            nav_noise: None,
        }
    }

    /// Adds seeded receiver noise to the navigation deviations of every sensor frame.
    pub fn with_nav_noise(mut self, noise: Option<dasmat_core::nav::ReceiverNoise>) -> Self {
        self.nav_noise = noise;
        self
    }

    /// Refuses actuator commands outside each control's `(lowest, highest)` values (the
    /// aircraft's control limits), in the aircraft's control order.
    pub fn with_limits(mut self, limits: Vec<(f64, f64)>) -> Self {
        self.limits = limits;
        self
    }

    /// What is wrong with an actuator frame's commands, if anything: the wrong channel count,
    /// a non-finite value, one outside its control's limits.
    fn refuse(&self, a: &dasmat_core::link::ActuatorFrame) -> Option<String> {
        // Controls beyond the frame's capacity keep their trim.
        let n = self.trim.len().min(MAX_ACTUATORS);
        if a.count as usize != n {
            return Some(format!("{} channels, the aircraft has {n} controls", a.count));
        }
        for (i, &c) in a.commands.iter().take(n).enumerate() {
            let c = c as f64;
            let (lo, hi) = self
                .limits
                .get(i)
                .copied()
                .unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
            // A sane bound for a control without limits, and f32 rounding of the limits.
            let slack = 1e-6 * lo.abs().max(hi.abs()).clamp(1.0, 1e9);
            if !c.is_finite() || c.abs() > 1e9 || c < lo - slack || c > hi + slack {
                return Some(format!("channel {i} is {c}, outside {lo} … {hi}"));
            }
        }
        None
    }

    fn send(&mut self, step: u64, time: f64, m: &Message) -> Result<(), LinkError> {
        self.seq = self.seq.wrapping_add(1);
        let h = Header {
            session: self.session,
            seq: self.seq,
            step,
            time,
        };
        let mut buf = [0u8; MAX_WIRE];
        let n = encode(&h, m, &mut buf).map_err(|e| LinkError::Failed(format!("link: cannot encode a frame: {e}")))?;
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
        self.transport.send(&buf[..n]).map_err(|error| {
            LinkError::Transport(TransportError {
                what: "link",
                direction: Direction::Send,
                error,
            })
        })
    }

    /// Receives until `want` accepts a frame or `deadline` passes; returns that frame. Frames
    /// of retired sessions (a restarted flight computer's old self) are counted stale and
    /// dropped. A handshake of an unknown session is the flight computer announcing that it
    /// restarted ([`LinkError::Restart`]); any other frame of an unknown session is a stray (a
    /// second sender on the line): counted foreign and dropped, the live session kept. A restarted flight computer that
    /// only echoes a command is found by the handshake [`Self::command`] sends after them.
    fn wait(
        &mut self,
        deadline: Instant,
        time: f64,
        mut want: impl FnMut(&Header, &Message) -> bool,
    ) -> Result<Option<(Header, Message)>, LinkError> {
        let mut found = None;
        let datagrams = self.transport.datagrams();
        let (recorder, decoder, stats, peer, retired) = (
            &mut self.recorder,
            &mut self.decoder,
            &mut self.stats,
            self.peer,
            &self.retired,
        );
        transport::recv_until(&mut self.transport, &mut self.rx, deadline, "link", |bytes| {
            if let Some(r) = recorder.as_mut() {
                r.frame(1, time, bytes)?;
            }
            let mut frames = vec![];
            if datagrams && bytes.len() > transport::MAX_DATAGRAM {
                // A datagram is a unit: one longer than any the link sends is dropped whole.
                decoder.count_oversize_unit();
            } else {
                decoder.feed(bytes, |h, m| frames.push((h, m)));
                if datagrams {
                    // A frame cut by the datagram's end must not swallow the next datagram.
                    decoder.end_unit();
                }
            }
            stats.decoder = decoder.counters;
            for (h, m) in frames {
                if retired.contains(&h.session) {
                    stats.stale += 1;
                    continue;
                }
                if let Some(p) = peer {
                    if h.session != p {
                        if !matches!(m, Message::Handshake(_)) {
                            stats.foreign += 1;
                        } else if found.is_none() {
                            return Err(LinkError::Restart(h.session));
                        }
                        continue;
                    }
                }
                if let Message::Status(c) = m {
                    if stats.modes.last().map(|m| m.1) != Some(c.modes) {
                        stats.modes.push((time, c.modes));
                    }
                    stats.peer = Some(c);
                }
                if found.is_none() && want(&h, &m) {
                    found = Some((h, m));
                } else if let Message::Actuator(_) = m {
                    // Not the answer waited for: one that comes after its sample was given up.
                    stats.late += 1;
                }
            }
            Ok(found.is_some())
        })?;
        Ok(found)
    }

    /// This side's handshake: protocol, schema, the simulator's role and the run's period.
    fn our_handshake(&self) -> Message {
        Message::Handshake(Handshake {
            version: PROTOCOL_VERSION,
            schema: schema_hash(),
            role: 0,
            period: self.opt.period as f32,
        })
    }

    /// Handshake (repeated every 300 ms until answered, for at most `patience`), then the trim.
    /// A session other than the one before that answers retires that one: its frames still
    /// on the way are stale from then on.
    fn handshake(&mut self, patience: Duration) -> Result<(), LinkError> {
        let start = Instant::now();
        let before = self.peer.take();
        loop {
            if start.elapsed() > patience {
                return Err(LinkError::Failed(format!(
                    "link: no handshake answer from the flight computer in {:.1} s; is it running and reachable?",
                    patience.as_secs_f64()
                )));
            }
            self.send(0, 0.0, &self.our_handshake())?;
            // Paced by the clock: the next handshake leaves 300 ms after this one, whatever the
            // socket returns meanwhile.
            let got = self.wait(Instant::now() + Duration::from_millis(300), 0.0, |_, m| {
                matches!(m, Message::Handshake(_))
            })?;
            if let Some((h, Message::Handshake(hs))) = got {
                if hs.version != PROTOCOL_VERSION || hs.schema != schema_hash() {
                    return Err(LinkError::Failed(format!(
                        "link: the flight computer speaks protocol {} with schema {:08x}; this simulator speaks {} with {:08x}: rebuild one side",
                        hs.version,
                        hs.schema,
                        PROTOCOL_VERSION,
                        schema_hash()
                    )));
                }
                if !(hs.period.is_finite() && hs.period >= 0.0) {
                    return Err(LinkError::Failed(format!(
                        "link: the flight computer announces a control period of {} s in its handshake; it must be a positive number: check its configuration",
                        hs.period
                    )));
                }
                // The control laws are discretised for the flight computer's period: sampling
                // at another one would run them at the wrong rate.
                let ours = self.opt.period as f32;
                if hs.period > 0.0 && (hs.period - ours).abs() > 1e-6 * ours {
                    return Err(LinkError::Failed(format!(
                        "link: the flight computer runs its control laws every {} s, this run samples every {} s: set the link's period to {}",
                        hs.period, ours, hs.period
                    )));
                }
                if let Some(old) = before.filter(|&old| old != h.session) {
                    if !self.retired.contains(&old) {
                        self.retired.push(old);
                    }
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

    /// Sends a command and waits for its acknowledgement; a refusal (the echo with
    /// [`command::REFUSED`] set) is an error saying what was refused.
    ///
    /// An attempt that went unanswered while frames of an unknown session came is followed by
    /// this side's handshake before the command again: a flight computer that restarted (and
    /// echoes the command under its new session) answers it with its own, which announces the
    /// restart; a live one answers under its session and the strays stay ignored.
    fn command(&mut self, c: &Command, time: f64) -> Result<(), LinkError> {
        let mut foreign = self.stats.foreign;
        for _ in 0..10 {
            if self.stats.foreign != foreign && self.peer.is_some() {
                foreign = self.stats.foreign;
                self.send(0, time, &self.our_handshake())?;
            }
            self.send(0, time, &Message::Command(*c))?;
            let kind = c.kind;
            let got = self.wait(
                Instant::now() + Duration::from_millis(300),
                time,
                |_, m| matches!(m, Message::Command(a) if a.kind & !command::REFUSED == kind),
            )?;
            match got {
                Some((_, Message::Command(a))) if a.kind & command::REFUSED != 0 => {
                    let values: Vec<String> = c.values[..(c.count as usize).min(MAX_ACTUATORS)]
                        .iter()
                        .map(|v| v.to_string())
                        .collect();
                    return Err(LinkError::Failed(format!(
                        "link: the flight computer refused the {} command (value {}, values [{}]): a value is not finite or out of its range; check the trim and the scenario's commands",
                        command::name(kind),
                        c.value,
                        values.join(", ")
                    )));
                }
                Some(_) => return Ok(()),
                None => {}
            }
        }
        Err(LinkError::Failed(format!(
            "link: the flight computer did not acknowledge the {} command",
            command::name(c.kind)
        )))
    }

    /// Ends the session: asks the flight computer to stop and waits for its acknowledgement.
    fn goodbye(&mut self) -> Result<(), LinkError> {
        self.exchange_status(self.last_t)?;
        let c = Command {
            kind: command::SHUTDOWN,
            ..Default::default()
        };
        match self.command(&c, 0.0) {
            // A flight computer that stops as asked may close the line before its
            // acknowledgement is read (an emulator exiting closes its pseudo-terminal).
            Err(LinkError::Transport(TransportError {
                direction: Direction::Receive,
                ..
            })) if self.closed_after_shutdown() => {}
            other => other?,
        }
        if let Some(r) = self.recorder.as_mut() {
            r.finish()?;
        }
        Ok(())
    }

    /// Ends a run that failed with `why`: tells the flight computer the session is over (one
    /// short try: it may be gone), flushes the recording (without its end mark: `dasmat replay
    /// --partial` replays it) and returns `why` with the report and where the flight so far is.
    fn goodbye_after_failure(&mut self, why: String) -> String {
        let c = Command {
            kind: command::SHUTDOWN,
            ..Default::default()
        };
        if self.send(0, 0.0, &Message::Command(c)).is_ok() {
            let _ = self.wait(
                Instant::now() + Duration::from_millis(200),
                0.0,
                |_, m| matches!(m, Message::Command(a) if a.kind == command::SHUTDOWN),
            );
        }
        let mut s = format!("{why}\n{}", self.stats.report());
        if let Some(r) = self.recorder.as_mut() {
            s += &r.keep_partial();
        }
        s
    }

    /// Whether the transport now reports the far end gone (after a shutdown was sent).
    fn closed_after_shutdown(&mut self) -> bool {
        let mut buf = [0u8; 64];
        self.transport.recv(&mut buf, Duration::from_millis(1)).is_err()
    }

    /// Sends this side's counters and waits (briefly) for the flight computer's.
    fn exchange_status(&mut self, time: f64) -> Result<(), LinkError> {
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

    fn sample(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), LinkError> {
        self.last_t = t;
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
        let mut frame = sensor_frame(outputs);
        if let Some(n) = self.nav_noise.as_mut() {
            n.apply(&mut frame.nav);
        }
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
            return Err(LinkError::Restart(h.session));
        }
        match got {
            Some((_, Message::Actuator(a))) => match self.refuse(&a) {
                None => {
                    self.stats.received += 1;
                    self.stats.latencies.push(sent_at.elapsed().as_secs_f64());
                    for ((h, c), t) in self.held.iter_mut().zip(a.commands).zip(&self.trim) {
                        *h = c as f64 - t;
                    }
                }
                Some(why) => {
                    // An unusable command is no command: the timeout policy decides.
                    self.stats.rejected += 1;
                    // In the decoder's counters, so that the status this side sends carries it.
                    self.decoder.counters.rejected = self.decoder.counters.rejected.wrapping_add(1);
                    self.stats.decoder = self.decoder.counters;
                    if self.stats.first_rejection.is_none() {
                        self.stats.first_rejection = Some(format!("step {step}: {why}"));
                    }
                    if self.opt.on_timeout == TimeoutPolicy::Abort {
                        return Err(LinkError::Failed(format!(
                            "link: the flight computer's command for step {step} is unusable ({why}); timeout policy: abort"
                        )));
                    }
                }
            },
            _ => {
                self.stats.lost += 1;
                if self.opt.on_timeout == TimeoutPolicy::Abort {
                    return Err(LinkError::Failed(format!(
                        "link: no actuator frame for step {step} within {:.0} ms (timeout policy: abort)",
                        1e3 * (deadline - sent_at).as_secs_f64(),
                    )));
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

impl<T: Transport> LinkController<T> {
    /// A control sample, resynchronising after restarts as the restart policy says.
    fn sample_or_resync(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), LinkError> {
        let mut session = match self.sample(t, outputs, dev) {
            Err(LinkError::Restart(session)) => session,
            other => return other,
        };
        let mut restarts = 0;
        loop {
            self.stats.restarts += 1;
            restarts += 1;
            if self.opt.on_restart == RestartPolicy::Stop {
                return Err(LinkError::Failed(format!(
                    "link: the flight computer restarted (new session {session:08x}); stopping as asked (on_restart: \"stop\")"
                )));
            }
            if restarts > MAX_RESTARTS_PER_SAMPLE {
                return Err(LinkError::Failed(format!(
                    "link: the flight computer restarted {restarts} times at t = {t} s; it keeps restarting: check its power and logs"
                )));
            }
            // The old session's frames still on the way are stale from now on.
            if let Some(old) = self.peer {
                if old != session && !self.retired.contains(&old) {
                    self.retired.push(old);
                }
            }
            // A restarted flight computer knows nothing: trim, then the scenario's commands so
            // far, in order; then the sample again.
            let again = match self.resync(t) {
                Ok(()) => self.sample(t, outputs, dev),
                Err(e) => Err(e),
            };
            match again {
                Err(LinkError::Restart(s)) => session = s,
                other => return other,
            }
        }
    }

    fn resync(&mut self, t: f64) -> Result<(), LinkError> {
        self.handshake(Duration::from_secs(10))?;
        self.pacer.restart();
        for i in 0..self.next {
            let c = self.schedule[i].command;
            self.command(&c, t)?;
        }
        Ok(())
    }
}

impl<T: Transport> ClosureController for LinkController<T> {
    fn period(&self) -> f64 {
        self.opt.period
    }
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        self.sample_or_resync(t, outputs, dev).map_err(String::from)
    }
}

impl<T: Transport> driver::FlightComputer for LinkController<T> {
    fn protocol(&self) -> &'static str {
        "link"
    }
    /// The handshake (protocol version and schema hash), repeated every 300 ms until answered.
    fn connect(&mut self, patience: Duration) -> Result<(), LinkError> {
        self.handshake(patience)
    }
    fn recorder(&mut self) -> Option<&mut Recorder> {
        self.recorder.as_mut()
    }
    /// The last status exchange and the shutdown command, then the recording's end mark.
    fn shutdown(&mut self) -> Result<(), LinkError> {
        self.goodbye()
    }
    /// The shutdown command (one short try) and the report, then the partial recording.
    fn abandon(&mut self, why: String) -> String {
        self.goodbye_after_failure(why)
    }
    fn stats(&self) -> LinkStats {
        self.stats.clone()
    }
    fn silent(&self, sent: u64) -> String {
        format!("link: the flight computer answered none of the {sent} sensor frames with a usable command; check that it runs its control laws")
    }
}
