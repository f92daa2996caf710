//! The lockstep loop with ArduPilot as the closed-loop shell's controller.
//!
//! The simulator listens on UDP (ArduPilot's default: port 9002) and learns ArduPilot's address
//! from its first servo packet. That packet's PWM drives the first step; after each control
//! step the simulator sends the state at the new time and waits for the next servo packet,
//! which drives the step after: ArduPilot's "receive servo outputs, step the physics by 1 /
//! frame_rate, answer with the state". In real time the states leave by the wall clock instead
//! (the link's pacer) and the first new servo packet before the next sample is due is applied.
//!
//! Refused without stopping the run (counted, the last controls held, by the timeout policy):
//! packets that are not servo packets (bad magic, wrong size), packets from another address,
//! frames older than the last one applied (out of order), and frames whose mapped channels carry
//! a PWM outside 800–2200 µs. The same frame again (ArduPilot re-sends when no answer came) is
//! answered again with the last state. A frame rate other than the simulation's stops the run
//! with what to set.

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
    /// Datagrams from an address other than the one ArduPilot spoke from first.
    pub other_sender: u64,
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

    /// Judges one datagram.
    fn judge(&mut self, bytes: &[u8], from: SocketAddr, t: f64) -> Result<Got, String> {
        if let Some(r) = self.recorder.as_mut() {
            r.frame(1, t, bytes)?;
        }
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
        if (f64::from(p.frame_rate) - self.opt.rate_hz).abs() > 1e-9 * self.opt.rate_hz {
            return Err(format!(
                "ardupilot: ArduPilot runs at {} Hz (its SIM_RATE_HZ) but this simulation at {} Hz: give the simulation rate: {} (and an integration step that divides 1/{} s), or set SIM_RATE_HZ {}",
                p.frame_rate, self.opt.rate_hz, p.frame_rate, p.frame_rate, self.opt.rate_hz
            ));
        }
        if let Some(last) = self.last_frame {
            if p.frame_count < last {
                // ArduPilot's frame counter starts again when it is restarted (its own process
                // may send from a new port): the restart policy every protocol shares decides.
                if self.opt.on_restart == RestartPolicy::Stop {
                    return Err(format!(
                        "ardupilot: ArduPilot restarted at t = {t} s (frame {} after frame {last}, from {from}) and on_restart is \"stop\"; give on_restart: \"resync\" to fly on with the restarted ArduPilot",
                        p.frame_count
                    ));
                }
                self.stats.restarts += 1;
                self.peer = Some(from);
                self.last_frame = None;
            } else if self.peer.is_some_and(|q| q != from) {
                self.counters.other_sender += 1;
                return Ok(Got::Refused);
            } else if p.frame_count == last {
                self.counters.repeated += 1;
                return Ok(Got::Repeat);
            } else {
                self.counters.skipped += u64::from(p.frame_count - last - 1);
            }
        } else if self.peer.is_some_and(|q| q != from) {
            self.counters.other_sender += 1;
            return Ok(Got::Refused);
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

    fn note_rejection(&mut self, t: f64, what: &str) {
        if self.stats.first_rejection.is_none() {
            self.stats.first_rejection = Some(format!("t = {t} s: {what}"));
        }
    }

    /// Receives until a new frame comes or `deadline` passes; a repeated frame is answered
    /// with the last state again.
    fn wait(&mut self, deadline: Instant, t: f64) -> Result<Option<ServoPacket>, String> {
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Ok(None);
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
        format!(
            "ardupilot: {} Hz; last frame {}; {} 32-channel packets; refused: {} bad magic, {} wrong size, {} zero rate, {} from another address; {} repeated frames answered again, {} frames skipped by ArduPilot",
            self.opt.rate_hz,
            self.last_frame.map_or("none".into(), |f| f.to_string()),
            c.wide,
            c.bad_magic,
            c.bad_size,
            c.zero_rate,
            c.other_sender,
            c.repeated,
            c.skipped
        )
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
