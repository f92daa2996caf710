//! The lockstep loop with ArduPilot as the closed-loop shell's controller.
//!
//! The simulator listens on UDP (ArduPilot's default: port 9002) and learns ArduPilot's address
//! from its first servo packet. That packet's PWM drives the first step; after each control
//! step the simulator sends the state at the new time and waits for the next servo packet,
//! which drives the step after: ArduPilot's "receive servo outputs, step the physics by 1 /
//! frame_rate, answer with the state". In real time the states leave by the wall clock instead
//! (the link's pacer) and the first new servo packet before the next sample is due is applied.
//!
//! The sender is checked first: a datagram from an address other than ArduPilot's (the peer's)
//! is counted and refused, whatever it holds, with one exception: a servo packet whose frame
//! counter is below the last one applied claims that ArduPilot restarted (its own process may
//! send from a new port). Such a claim is held, and taken only once the peer has been silent
//! for [`ArduPilotOptions::restart_silence`] (no datagram from it for that long while it owed
//! an answer to a state); every change of the peer is printed and listed in the report. A
//! restart from the peer's own address is taken at once.
//!
//! Refused without stopping the run (counted, the last controls held, by the timeout policy):
//! packets that are not servo packets (bad magic, wrong size), frames older than the last one
//! applied (out of order), and frames whose mapped channels carry a PWM outside 800–2200 µs. The
//! same frame again (ArduPilot re-sends when no answer came) is answered again with the last
//! state. A frame rate other than the simulation's, from the peer, stops the run with what to
//! set.

use super::{encode_state, parse, PacketError, PwmChannel, ServoPacket, PWM_RANGE};
use crate::hil::driver::FlightComputer;
use crate::hil::measure::measure;
use crate::hil::pacing::Pacer;
use crate::hil::record::Recorder;
use crate::hil::transport::{recv_hybrid, MAX_DATAGRAM, RECV_BUFFER};
use crate::hil::{LinkError, LinkStats, Pacing, RestartPolicy, TimeoutPolicy};
use crate::sim::ClosureController;
use crate::site::Site;
use dasmat_core::outputs::Outputs;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

/// How the ArduPilot link runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ArduPilotOptions {
    /// ArduPilot's frame rate (Hz): the control period is its inverse.
    pub rate_hz: f64,
    /// Longest wait for a servo packet after a state.
    pub timeout: Duration,
    /// What to do when none comes.
    pub on_timeout: TimeoutPolicy,
    /// What to do when ArduPilot restarts (its frame counter starts again, as ArduPilot's
    /// description of the interface has it, from the same or a new address).
    pub on_restart: RestartPolicy,
    /// Lockstep or real time.
    pub pacing: Pacing,
    /// Servo channels driving controls.
    pub channels: Vec<PwmChannel>,
    /// How long ArduPilot's address must have been silent (no datagram while it owed an answer
    /// to a state) before a restart claimed from a new address (a frame counter that starts
    /// again) is taken: until then, such packets are held and the peer flies on. 0 takes the
    /// claim at once (a trusted network only: any sender can take over the aircraft).
    pub restart_silence: Duration,
}

impl ArduPilotOptions {
    /// The default of [`Self::restart_silence`]: 1 s, hundreds of times as long as ArduPilot
    /// takes to answer a state (milliseconds, in lockstep and in real time), and short against
    /// a restart (a restarted ArduPilot waits for the answer to its first frame, sending it
    /// again every 10 s).
    pub const DEFAULT_RESTART_SILENCE: Duration = Duration::from_secs(1);
}

/// A change of ArduPilot's address: a restart claimed from a new address, taken after the old
/// address fell silent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeerChange {
    /// Simulation time (s).
    pub t: f64,
    /// The old address.
    pub from: SocketAddr,
    /// The new address.
    pub to: SocketAddr,
    /// How long the old address had been silent (s).
    pub silent: f64,
}

/// A restart claimed from a new address, held until the peer is silent.
#[derive(Clone, Copy, Debug)]
struct Claim {
    from: SocketAddr,
    packet: ServoPacket,
}

/// Counters of the ArduPilot side.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ArduPilotCounters {
    /// Datagrams that are not servo packets: bad magic.
    pub bad_magic: u64,
    /// Datagrams with ArduPilot's magic but the wrong length.
    pub bad_size: u64,
    /// Servo packets with a 0 Hz frame rate.
    pub zero_rate: u64,
    /// Datagrams from an address other than ArduPilot's (the first sender's, or the one a taken
    /// restart moved it to), refused; restart claims are counted in `restart_claims` instead.
    pub other_sender: u64,
    /// Servo packets from a new address whose frame counter started again (a restart claimed):
    /// held, and taken only after ArduPilot's address had been silent long enough.
    pub restart_claims: u64,
    /// The same frame again (answered with the last state again).
    pub repeated: u64,
    /// Frames ArduPilot skipped (the counter jumped by more than one).
    pub skipped: u64,
    /// 32-channel packets.
    pub wide: u64,
}

/// ArduPilot JSON SITL as a controller of the closed-loop shell.
pub struct ArduPilotController {
    sock: UdpSocket,
    mode: u64,
    peer: Option<SocketAddr>,
    opt: ArduPilotOptions,
    u0: Vec<f64>,
    held: Vec<f64>,
    last_frame: Option<u32>,
    pending: Option<ServoPacket>,
    pacer: Pacer,
    json: String,
    rx: Vec<u8>,
    /// Statistics, as for the other protocols.
    pub stats: LinkStats,
    /// The ArduPilot-specific counters.
    pub counters: ArduPilotCounters,
    /// Every change of ArduPilot's address, in order.
    pub peer_changes: Vec<PeerChange>,
    /// Since when the peer owes an answer: the first state sent after its last datagram.
    owed_since: Option<Instant>,
    /// The newest restart claim from a new address, while the peer is not yet silent.
    claim: Option<Claim>,
    recorder: Option<Recorder>,
}

/// What one received datagram was.
enum Got {
    /// A new frame to apply.
    Frame(ServoPacket),
    /// The frame answered last, again.
    Repeat,
    /// Nothing usable.
    Refused,
}

impl ArduPilotController {
    /// Listens on `bind`; `u0` are the trim controls (PWM maps to absolute control values);
    /// `recorder` records every datagram both ways and every applied command.
    pub fn new(bind: &str, opt: ArduPilotOptions, u0: Vec<f64>, recorder: Option<Recorder>) -> Result<Self, String> {
        let sock = UdpSocket::bind(bind).map_err(|e| format!("ardupilot: cannot listen on {bind}: {e}"))?;
        Ok(Self {
            sock,
            mode: u64::MAX,
            peer: None,
            held: vec![0.0; u0.len()],
            u0,
            opt,
            last_frame: None,
            pending: None,
            pacer: Pacer::default(),
            json: String::with_capacity(1024),
            rx: vec![0; RECV_BUFFER],
            stats: LinkStats::default(),
            counters: ArduPilotCounters::default(),
            peer_changes: vec![],
            owed_since: None,
            claim: None,
            recorder,
        })
    }

    /// The address the simulator listens on.
    pub fn local_addr(&self) -> Result<SocketAddr, String> {
        self.sock.local_addr().map_err(|e| format!("ardupilot: {e}"))
    }

    fn period(&self) -> f64 {
        1.0 / self.opt.rate_hz
    }

    /// Judges one datagram: its sender first, then what it holds.
    fn judge(&mut self, bytes: &[u8], from: SocketAddr, t: f64) -> Result<Got, String> {
        if let Some(r) = self.recorder.as_mut() {
            r.frame(1, t, bytes)?;
        }
        if let Some(peer) = self.peer.filter(|&q| q != from) {
            // Not ArduPilot's address: refused, unless it claims a restart (held meanwhile).
            match parse(bytes) {
                Ok(p) if bytes.len() <= MAX_DATAGRAM && self.last_frame.is_some_and(|l| p.frame_count < l) => {
                    self.counters.restart_claims += 1;
                    if self.counters.restart_claims == 1 {
                        eprintln!(
                            "ardupilot: at t = {t} s a servo packet from {from} claims that ArduPilot restarted (frame {} after frame {}); held until ArduPilot's address {} has been silent for {:.2} s (restart_silence), packets from others meanwhile refused",
                            p.frame_count,
                            self.last_frame.unwrap_or(0),
                            peer,
                            self.opt.restart_silence.as_secs_f64()
                        );
                    }
                    self.claim = Some(Claim { from, packet: p });
                }
                _ => self.counters.other_sender += 1,
            }
            return Ok(Got::Refused);
        }
        // The peer (or the first sender) spoke: it is not silent, and a claim to have
        // restarted elsewhere is void.
        self.owed_since = None;
        self.claim = None;
        if bytes.len() > MAX_DATAGRAM {
            self.stats.decoder.oversize += 1;
            return Ok(Got::Refused);
        }
        let p = match parse(bytes) {
            Ok(p) => p,
            Err(e) => {
                match e {
                    PacketError::Magic(_) => self.counters.bad_magic += 1,
                    PacketError::Short(_) | PacketError::Size { .. } => self.counters.bad_size += 1,
                    PacketError::ZeroRate => self.counters.zero_rate += 1,
                }
                self.stats.decoder.malformed += 1;
                self.note_rejection(t, &format!("ardupilot: {e}"));
                return Ok(Got::Refused);
            }
        };
        self.check(p, from, t)
    }

    /// Judges a servo packet of ArduPilot's address: its rate, its frame counter (a restart,
    /// a repeat, skipped frames) and its channels.
    fn check(&mut self, p: ServoPacket, from: SocketAddr, t: f64) -> Result<Got, String> {
        if (f64::from(p.frame_rate) - self.opt.rate_hz).abs() > 1e-9 * self.opt.rate_hz {
            return Err(format!(
                "ardupilot: ArduPilot runs at {} Hz (its SIM_RATE_HZ) but this simulation at {} Hz: give the simulation rate: {} (and an integration step that divides 1/{} s), or set SIM_RATE_HZ {}",
                p.frame_rate, self.opt.rate_hz, p.frame_rate, p.frame_rate, self.opt.rate_hz
            ));
        }
        if let Some(last) = self.last_frame {
            if p.frame_count < last {
                // ArduPilot's frame counter starts again when it is restarted: the restart
                // policy every protocol shares decides.
                self.restarted(&p, last, from, t)?;
            } else if p.frame_count == last {
                self.counters.repeated += 1;
                return Ok(Got::Repeat);
            } else {
                self.counters.skipped += u64::from(p.frame_count - last - 1);
            }
        }
        if let Some((ch, pwm)) = self
            .opt
            .channels
            .iter()
            .map(|c| (c.channel, p.pwm.get(c.channel).copied().unwrap_or(0)))
            .find(|&(ch, pwm)| ch >= p.channels || !PWM_RANGE.contains(&pwm))
        {
            self.stats.rejected += 1;
            self.note_rejection(
                t,
                &format!(
                    "ardupilot: frame {}: channel {} (SERVO{}) carries {pwm} µs, outside {}–{} µs",
                    p.frame_count,
                    ch,
                    ch + 1,
                    PWM_RANGE.start(),
                    PWM_RANGE.end()
                ),
            );
            return Ok(Got::Refused);
        }
        if p.channels == 32 {
            self.counters.wide += 1;
        }
        if self.peer.is_none() {
            self.peer = Some(from);
        }
        Ok(Got::Frame(p))
    }

    /// A restart (frame `p` after frame `last`, from `from`), as the restart policy says.
    fn restarted(&mut self, p: &ServoPacket, last: u32, from: SocketAddr, t: f64) -> Result<(), String> {
        if self.opt.on_restart == RestartPolicy::Stop {
            return Err(format!(
                "ardupilot: ArduPilot restarted at t = {t} s (frame {} after frame {last}, from {from}) and on_restart is \"stop\"; give on_restart: \"resync\" to fly on with the restarted ArduPilot",
                p.frame_count
            ));
        }
        self.stats.restarts += 1;
        self.last_frame = None;
        Ok(())
    }

    /// Whether the peer has owed an answer for at least the restart silence (at `now`); the
    /// time left until then otherwise (`None`: it owes none).
    fn silence_left(&self, now: Instant) -> Option<Duration> {
        self.owed_since.map(|since| {
            self.opt
                .restart_silence
                .saturating_sub(now.saturating_duration_since(since))
        })
    }

    /// Takes the held restart claim once the peer is silent: the claimant becomes ArduPilot's
    /// address (printed, and listed in the report) and its packet is judged as ArduPilot's.
    fn take_claim(&mut self, t: f64) -> Result<Option<Got>, String> {
        let now = Instant::now();
        let (Some(claim), Some(old), Some(since)) = (self.claim, self.peer, self.owed_since) else {
            return Ok(None);
        };
        if !self.silence_left(now).is_some_and(|d| d.is_zero()) {
            return Ok(None);
        }
        self.claim = None;
        let last = self.last_frame.unwrap_or(0);
        let silent = now.saturating_duration_since(since).as_secs_f64();
        // The policy first: "stop" ends the run before anything changes hands.
        self.restarted(&claim.packet, last, claim.from, t)?;
        self.peer = Some(claim.from);
        self.owed_since = None;
        self.peer_changes.push(PeerChange {
            t,
            from: old,
            to: claim.from,
            silent,
        });
        eprintln!(
            "ardupilot: at t = {t} s ArduPilot restarted from a new address: {old} → {} (frame {} after frame {last}; {old} silent for {silent:.2} s)",
            claim.from, claim.packet.frame_count
        );
        self.check(claim.packet, claim.from, t).map(Some)
    }

    fn note_rejection(&mut self, t: f64, what: &str) {
        if self.stats.first_rejection.is_none() {
            self.stats.first_rejection = Some(format!("t = {t} s: {what}"));
        }
    }

    /// Receives until a new frame comes or `deadline` passes; a repeated frame is answered
    /// with the last state again. A held restart claim is taken as soon as the peer has been
    /// silent long enough.
    fn wait(&mut self, deadline: Instant, t: f64) -> Result<Option<ServoPacket>, String> {
        loop {
            match self.take_claim(t)? {
                Some(Got::Frame(p)) => return Ok(Some(p)),
                Some(Got::Repeat) if !self.json.is_empty() => self.send_json(t)?,
                _ => {}
            }
            let now = Instant::now();
            let mut left = deadline.saturating_duration_since(now);
            if left.is_zero() {
                return Ok(None);
            }
            if self.claim.is_some() {
                // Wake up when the claim may be taken.
                if let Some(d) = self.silence_left(now) {
                    left = left.min(d.max(Duration::from_micros(100)));
                }
            }
            let mut rx = std::mem::take(&mut self.rx);
            let got = recv_hybrid(&self.sock, &mut rx, left, &mut self.mode)
                .map_err(|e| format!("ardupilot: receive failed: {e}"));
            let judged = match got {
                Ok(Some((n, from))) => self.judge(&rx[..n.min(rx.len())], from, t).map(Some),
                Ok(None) => Ok(None),
                Err(e) => Err(e),
            };
            self.rx = rx;
            match judged? {
                Some(Got::Frame(p)) => return Ok(Some(p)),
                Some(Got::Repeat) if !self.json.is_empty() => self.send_json(t)?,
                Some(_) | None => {}
            }
        }
    }

    /// Waits (for at most `patience`) for ArduPilot's first servo packet.
    fn connect_first(&mut self, patience: Duration) -> Result<(), String> {
        let addr = self.local_addr()?;
        match self.wait(Instant::now() + patience, 0.0)? {
            Some(p) => {
                self.pending = Some(p);
                Ok(())
            }
            None => Err(format!(
                "ardupilot: no servo packet came to {addr} in {:.1} s; is ArduPilot running with --model JSON:{} (it sends to port 9002 of that address)?{}",
                patience.as_secs_f64(),
                addr.ip(),
                self.stats
                    .first_rejection
                    .as_ref()
                    .map(|r| format!(" (refused: {r})"))
                    .unwrap_or_default()
            )),
        }
    }

    fn send_json(&mut self, t: f64) -> Result<(), String> {
        let Some(peer) = self.peer else { return Ok(()) };
        if let Some(r) = self.recorder.as_mut() {
            r.frame(0, t, self.json.as_bytes())?;
        }
        // From the first state after its last datagram, the peer owes an answer.
        self.owed_since.get_or_insert_with(Instant::now);
        match self.sock.send_to(self.json.as_bytes(), peer) {
            Ok(_) => Ok(()),
            // ArduPilot not listening (yet, or any more): the state is lost like any other.
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => Ok(()),
            Err(e) => Err(format!("ardupilot: send to {peer} failed: {e}")),
        }
    }

    fn apply(&mut self, p: &ServoPacket) {
        self.last_frame = Some(p.frame_count);
        for c in &self.opt.channels {
            if let (Some(h), Some(u0)) = (self.held.get_mut(c.control), self.u0.get(c.control)) {
                *h = c.value(p.pwm[c.channel]) - u0;
            }
        }
    }

    /// The ArduPilot-specific part of the report.
    pub fn report(&self) -> String {
        let c = &self.counters;
        let mut s = format!(
            "ardupilot: {} Hz; last frame {}; {} 32-channel packets; refused: {} bad magic, {} wrong size, {} zero rate, {} from another address; {} repeated frames answered again, {} frames skipped by ArduPilot; {} restart claims from a new address, {} taken (after {:.2} s of silence)",
            self.opt.rate_hz,
            self.last_frame.map_or("none".into(), |f| f.to_string()),
            c.wide,
            c.bad_magic,
            c.bad_size,
            c.zero_rate,
            c.other_sender,
            c.repeated,
            c.skipped,
            c.restart_claims,
            self.peer_changes.len(),
            self.opt.restart_silence.as_secs_f64()
        );
        for p in &self.peer_changes {
            s += &format!(
                "; ArduPilot moved from {} to {} at t = {} s ({} silent for {:.2} s)",
                p.from, p.to, p.t, p.from, p.silent
            );
        }
        s
    }
}

impl FlightComputer for ArduPilotController {
    fn protocol(&self) -> &'static str {
        "ardupilot"
    }
    fn connect(&mut self, patience: Duration) -> Result<(), LinkError> {
        Ok(self.connect_first(patience)?)
    }
    fn recorder(&mut self) -> Option<&mut Recorder> {
        self.recorder.as_mut()
    }
    /// Statistics with the ArduPilot report attached.
    fn stats(&self) -> LinkStats {
        let mut s = self.stats.clone();
        s.notes.push(self.report());
        s
    }
    fn silent(&self, sent: u64) -> String {
        format!("ardupilot: ArduPilot answered none of the {sent} states with a usable servo packet; check its servo outputs (SERVOn_FUNCTION) and the channels' mapping")
    }
}

impl ClosureController for ArduPilotController {
    fn period(&self) -> f64 {
        ArduPilotController::period(self)
    }
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        let period = ArduPilotController::period(self);
        let paced = (self.opt.pacing == Pacing::RealTime)
            .then(|| self.pacer.wait(t, period, self.opt.timeout, &mut self.stats));
        let step = (t / period).round() as u64;
        if let Some(p) = self.pending.take() {
            // The first frame (from connect) drives the first step.
            self.stats.received += 1;
            self.apply(&p);
        } else {
            encode_state(&mut self.json, t, &measure(outputs, &Site::default()));
            let sent_at = Instant::now();
            self.send_json(t)?;
            self.stats.sent += 1;
            let deadline = paced.unwrap_or_else(|| sent_at + self.opt.timeout);
            match self.wait(deadline, t)? {
                Some(p) => {
                    self.stats.received += 1;
                    self.stats.latencies.push(sent_at.elapsed().as_secs_f64());
                    self.apply(&p);
                }
                None => {
                    self.stats.lost += 1;
                    if self.opt.on_timeout == TimeoutPolicy::Abort {
                        return Err(format!(
                            "ardupilot: no servo packet for t = {t} s within {:.0} ms (timeout policy: abort); {}; {}",
                            1e3 * self.opt.timeout.as_secs_f64(),
                            self.stats.report(),
                            self.report()
                        ));
                    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ardupilot::encode_packet;
    use crate::hil::driver::fly;
    use crate::sim::SimSpec;
    use dasmat_core::aircraft::beaver::{beaver, cruise_request, Beaver};
    use std::thread::JoinHandle;

    /// ArduPilot's rate in these tests (Hz).
    const RATE: u16 = 400;

    fn packet(rate: u16, frame: u32) -> Vec<u8> {
        let mut pwm = [0u16; 32];
        pwm[..16].fill(1500);
        encode_packet(&ServoPacket {
            frame_rate: rate,
            frame_count: frame,
            channels: 16,
            pwm,
        })
    }

    /// What a stand-in ArduPilot does besides flying.
    #[derive(Clone, Copy, Debug)]
    enum Scene {
        /// At frame 100, one packet of this rate and frame count from another socket.
        Stranger { rate: u16, count: u32 },
        /// At frame 100 another socket claims a restart (frame 0) and answers every state that
        /// comes to it: a hijacker.
        Hijacker,
        /// At frame 100 ArduPilot restarts on a new socket, frame counter from 1, and sends
        /// that frame once (it waits for the answer).
        RestartNewAddress,
        /// At frame 100 ArduPilot restarts on the same socket.
        RestartSameAddress,
    }

    /// What the stand-ins saw: states received by ArduPilot (all its sockets) and by the
    /// stranger.
    #[derive(Debug, Default)]
    struct Seen {
        ardupilot: u64,
        stranger: u64,
    }

    /// Answers every state that comes to `sock` with the next frame, counted on from `frame`,
    /// until 1.5 s pass without one; the states received. `before(k)` is called with each
    /// frame's number and gives the number to send instead (a restart), or `None` to stop.
    fn answer(sock: &UdpSocket, sim: SocketAddr, mut frame: u32, mut before: impl FnMut(u32) -> Option<u32>) -> u64 {
        sock.set_read_timeout(Some(Duration::from_millis(1500))).unwrap();
        let mut buf = [0u8; 4096];
        let mut states = 0;
        while let Ok(n) = sock.recv(&mut buf) {
            if n == 0 {
                continue;
            }
            states += 1;
            match before(frame + 1) {
                Some(k) => frame = k,
                None => break,
            }
            let _ = sock.send_to(&packet(RATE, frame), sim);
        }
        states
    }

    /// A stand-in ArduPilot (lockstep, 16 channels at 1500 µs) on a fresh socket, sending to
    /// `sim`, playing `scene`.
    fn ardupilot(sim: SocketAddr, scene: Scene) -> JoinHandle<Seen> {
        std::thread::spawn(move || {
            let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
            let stranger = UdpSocket::bind("127.0.0.1:0").unwrap();
            sock.send_to(&packet(RATE, 1), sim).unwrap();
            let mut seen = Seen::default();
            let mut hijacker = None;
            let (mut restart, mut played) = (false, false);
            seen.ardupilot = answer(&sock, sim, 1, |frame| {
                if frame != 100 || played {
                    return Some(frame);
                }
                played = true;
                match scene {
                    Scene::Stranger { rate, count } => {
                        stranger.send_to(&packet(rate, count), sim).unwrap();
                    }
                    Scene::Hijacker => {
                        let s = stranger.try_clone().unwrap();
                        s.send_to(&packet(RATE, 0), sim).unwrap();
                        hijacker = Some(std::thread::spawn(move || answer(&s, sim, 0, Some)));
                    }
                    Scene::RestartNewAddress => {
                        restart = true;
                        return None;
                    }
                    Scene::RestartSameAddress => return Some(1),
                }
                Some(frame)
            });
            if restart {
                let fresh = UdpSocket::bind("127.0.0.1:0").unwrap();
                fresh.send_to(&packet(RATE, 1), sim).unwrap();
                seen.ardupilot += answer(&fresh, sim, 1, Some);
            }
            if let Some(h) = hijacker {
                seen.stranger = h.join().unwrap();
            }
            seen
        })
    }

    fn cruise(seconds: f64) -> (Beaver<f64>, SimSpec) {
        let ac = beaver::<f64>();
        let t = ac.trim(&cruise_request()).unwrap();
        let mut spec = SimSpec::new(t.x.to_vec(), t.u.to_vec());
        spec.dt = 1.0 / f64::from(RATE);
        spec.t_end = seconds;
        spec.record = crate::sim::columns(&ac, &["H".to_string()]).unwrap();
        (ac, spec)
    }

    fn options(restart_silence: Duration, on_restart: RestartPolicy) -> ArduPilotOptions {
        ArduPilotOptions {
            rate_hz: f64::from(RATE),
            timeout: Duration::from_secs(2),
            on_timeout: TimeoutPolicy::Hold,
            on_restart,
            pacing: Pacing::Lockstep,
            // The elevator on SERVO2, at its trim at 1500 µs.
            channels: vec![PwmChannel {
                control: 0,
                channel: 1,
                at_1000: -0.05,
                at_2000: -0.05,
            }],
            restart_silence,
        }
    }

    /// A 1 s flight (400 frames) against the stand-in playing `scene`: the outcome, the
    /// controller, what the stand-ins saw, the wall time.
    fn flight(scene: Scene, opt: ArduPilotOptions) -> (Result<LinkStats, String>, ArduPilotController, Seen, Duration) {
        let (ac, spec) = cruise(1.0);
        let mut c = ArduPilotController::new("127.0.0.1:0", opt, spec.u0.clone(), None).unwrap();
        let fc = ardupilot(c.local_addr().unwrap(), scene);
        let start = Instant::now();
        let r = fly(&ac, &spec, &mut c, Duration::from_secs(5), &|_| {})
            .map(|(_, s)| s)
            .map_err(String::from);
        let wall = start.elapsed();
        // The stand-ins stop 1.5 s after their last state.
        let seen = fc.join().unwrap();
        (r, c, seen, wall)
    }

    /// Item 13: a packet of another rate from another address is refused and counted: the
    /// sender is checked before the rate, and ArduPilot flies on.
    #[test]
    fn a_packet_from_another_sender_is_refused_before_its_rate_is_read() {
        for (rate, count) in [(50, 101), (50, 0), (RATE, 101), (0, 101)] {
            let what = format!("rate {rate}, frame {count}");
            let opt = options(ArduPilotOptions::DEFAULT_RESTART_SILENCE, RestartPolicy::Resync);
            let (r, c, seen, _) = flight(Scene::Stranger { rate, count }, opt);
            let s = r.unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_eq!((s.received, s.lost, s.restarts), (400, 0, 0), "{what}: {}", s.report());
            let claims = u64::from(count == 0 && rate != 0);
            assert_eq!(
                (c.counters.other_sender, c.counters.restart_claims),
                (1 - claims, claims),
                "{what}: {}",
                c.report()
            );
            assert!(c.peer_changes.is_empty(), "{what}: {}", c.report());
            assert_eq!(seen.ardupilot, 399, "{what}");
            assert!(c.report().contains("from another address"), "{what}");
        }
    }

    /// Item 14: a restart claimed from another address while ArduPilot still answers is held
    /// and never taken: the hijacker gets no state, ArduPilot every one, under either restart
    /// policy (a claim does not stop the run either).
    #[test]
    fn a_restart_claimed_from_another_address_while_ardupilot_answers_is_refused() {
        for policy in [RestartPolicy::Resync, RestartPolicy::Stop] {
            let opt = options(ArduPilotOptions::DEFAULT_RESTART_SILENCE, policy);
            let (r, c, seen, _) = flight(Scene::Hijacker, opt);
            let s = r.unwrap_or_else(|e| panic!("{policy:?}: {e}"));
            assert_eq!(
                (s.received, s.lost, s.restarts),
                (400, 0, 0),
                "{policy:?}: {}",
                s.report()
            );
            assert_eq!(c.counters.restart_claims, 1, "{}", c.report());
            assert!(c.peer_changes.is_empty(), "{}", c.report());
            assert_eq!((seen.ardupilot, seen.stranger), (399, 0), "{policy:?}");
            assert!(
                c.report().contains("1 restart claims from a new address, 0 taken"),
                "{}",
                c.report()
            );
        }
    }

    /// A real restart from a new address (the old one silent from then on) is taken once the
    /// old address has been silent for the restart silence, reported, and flown on; a
    /// restart silence of 0 takes it at once.
    #[test]
    fn a_restart_from_a_new_address_is_taken_after_the_old_one_fell_silent() {
        for silence in [0.0, 0.3, 1.0] {
            let opt = options(Duration::from_secs_f64(silence), RestartPolicy::Resync);
            let (r, c, seen, wall) = flight(Scene::RestartNewAddress, opt);
            let s = r.unwrap_or_else(|e| panic!("{silence} s: {e}"));
            assert_eq!(
                (s.received, s.lost, s.restarts),
                (400, 0, 1),
                "{silence} s: {}",
                s.report()
            );
            assert_eq!(c.peer_changes.len(), 1, "{}", c.report());
            let p = c.peer_changes[0];
            assert_ne!(p.from, p.to);
            assert!(p.silent >= silence && p.silent < silence + 0.5, "{silence} s: {p:?}");
            assert!(wall.as_secs_f64() >= silence, "{wall:?}");
            assert!(c.report().contains("ArduPilot moved from"), "{}", c.report());
            // 99 states to the first socket, 300 to the second (frames 2 to 301 after 1).
            assert_eq!(seen.ardupilot, 399, "{silence} s");
            assert!(c.report().contains("last frame 301"), "{}", c.report());
        }
    }

    /// A restart from ArduPilot's own address is taken at once, as before: no change of
    /// address, nothing held, nothing lost.
    #[test]
    fn a_restart_from_the_same_address_is_taken_at_once() {
        let opt = options(ArduPilotOptions::DEFAULT_RESTART_SILENCE, RestartPolicy::Resync);
        let (r, c, seen, _) = flight(Scene::RestartSameAddress, opt);
        let s = r.unwrap();
        assert_eq!((s.received, s.lost, s.restarts), (400, 0, 1), "{}", s.report());
        assert!(s.latency(1.0) < 0.5, "{}", s.report());
        assert!(
            c.peer_changes.is_empty() && c.counters.restart_claims == 0,
            "{}",
            c.report()
        );
        assert_eq!(seen.ardupilot, 399);
        assert!(c.report().contains("last frame 301"), "{}", c.report());
    }
}
