//! The simulator's side of MAVLink HIL, as PX4's SITL simulator does it: the closed-loop
//! shell's controller is a flight computer speaking MAVLink 2.
//!
//! The flight computer sends a HEARTBEAT first. Then, every control period, the simulator sends
//! HIL_STATE_QUATERNION (the truth, at its own rate), HIL_GPS (at its rate) and HIL_SENSOR
//! (always last, `id` 0: in lockstep its `time_usec` sets the flight computer's clock), and waits
//! for one HIL_ACTUATOR_CONTROLS before the physics steps. Until the first actuator message the
//! simulator freewheels (samples without an answer are not counted lost), for a bounded time.
//! Actuator channels map
//! to control deviations from the trim: `u = u_trim + scale · c`.

use super::frame::{encode, Parser, Source};
use super::messages::{self as msg, HilActuatorControls, HilGps, HilSensor, HilStateQuaternion};
use crate::hil::driver::FlightComputer;
use crate::hil::measure::measure;
use crate::hil::pacing::Pacer;
use crate::hil::record::Recorder;
use crate::hil::transport::Transport;
use crate::hil::{LinkError, LinkStats, Pacing, TimeoutPolicy};
use crate::sim::ClosureController;
use crate::site::Site;
use dasmat_core::outputs::Outputs;
use std::time::{Duration, Instant};

/// One actuator channel driving one control.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// Index of the control in the aircraft's controls.
    pub control: usize,
    /// HIL_ACTUATOR_CONTROLS channel (0..15).
    pub channel: usize,
    /// Control deviation per unit of the channel.
    pub scale: f64,
}

/// How the MAVLink HIL link runs.
#[derive(Clone, Debug, PartialEq)]
pub struct MavlinkOptions {
    /// HIL_SENSOR period (s): the control period.
    pub period: f64,
    /// HIL_GPS period (s).
    pub gps_period: f64,
    /// HIL_STATE_QUATERNION period (s).
    pub state_period: f64,
    /// Longest wait for an actuator message.
    pub timeout: Duration,
    /// What to do when it does not come.
    pub on_timeout: TimeoutPolicy,
    /// Lockstep (PX4 SITL: one HIL_ACTUATOR_CONTROLS per HIL_SENSOR, matched by time) or real
    /// time (PX4 HITL: samples paced by the wall clock, the newest actuator message applied).
    pub pacing: Pacing,
    /// How long (wall clock) the simulator freewheels at the start while no actuator message
    /// has come yet; after that, missing answers count as lost.
    pub freewheel: Duration,
    /// Actuator channels.
    pub channels: Vec<Channel>,
    /// Site.
    pub site: Site,
}

/// The simulator's side of MAVLink HIL, as a controller of the closed-loop shell.
pub struct MavlinkController<T: Transport> {
    transport: T,
    opt: MavlinkOptions,
    parser: Parser,
    seq: u8,
    out: Vec<u8>,
    held: Vec<f64>,
    answered_once: bool,
    started: Option<Instant>,
    pacer: Pacer,
    next_gps: f64,
    next_state: f64,
    next_heartbeat: f64,
    /// Messages sent: HIL_SENSOR, HIL_GPS, HIL_STATE_QUATERNION.
    pub sent: [u64; 3],
    /// Samples before the first actuator message (freewheeling).
    pub freewheel: u64,
    /// Actuator messages without the lockstep flag.
    pub not_lockstep: u64,
    /// The flight computer's HEARTBEAT.
    pub peer: Option<msg::Heartbeat>,
    /// Statistics, as for the project's own link.
    pub stats: LinkStats,
    recorder: Option<Recorder>,
    /// The receive buffer (larger than any datagram).
    rx: Vec<u8>,
}

const SELF: Source = Source {
    system: 1,
    component: 51,
};

fn cm(v: f64) -> i16 {
    (v * 100.0).round().clamp(i16::MIN as f64, i16::MAX as f64) as i16
}

fn deg_e7(rad: f64) -> i32 {
    (rad.to_degrees() * 1e7).round() as i32
}

impl<T: Transport> MavlinkController<T> {
    /// A controller over `transport`; `controls` is the number of the aircraft's controls;
    /// `recorder` records every byte both ways and every applied command (`dasmat replay`).
    pub fn new(transport: T, opt: MavlinkOptions, controls: usize, recorder: Option<Recorder>) -> Self {
        Self {
            transport,
            opt,
            parser: Parser::new(msg::crc_extra),
            seq: 0,
            out: Vec::with_capacity(512),
            held: vec![0.0; controls],
            answered_once: false,
            started: None,
            pacer: Pacer::default(),
            next_gps: 0.0,
            next_state: 0.0,
            next_heartbeat: 0.0,
            sent: [0; 3],
            freewheel: 0,
            not_lockstep: 0,
            peer: None,
            stats: LinkStats::default(),
            recorder,
            rx: vec![0; crate::hil::transport::RECV_BUFFER],
        }
    }

    fn queue(&mut self, msgid: u32, payload: &[u8]) {
        let extra = msg::crc_extra(msgid).unwrap_or(0);
        encode(&mut self.out, self.seq, SELF, msgid, extra, payload);
        self.seq = self.seq.wrapping_add(1);
    }

    fn flush(&mut self, time: f64) -> Result<(), String> {
        if let Some(r) = self.recorder.as_mut() {
            r.frame(0, time, &self.out)?;
        }
        let r = self.transport.send(&self.out);
        self.out.clear();
        r.map_err(|e| format!("mavlink: send failed: {e}"))
    }

    /// Receives packets for up to `timeout`, handing each to `f` until it returns true.
    /// Receives packets until `deadline`, handing each to `f` until it returns true; actuator
    /// messages it does not take count as late when `count_late`.
    fn wait(
        &mut self,
        deadline: Instant,
        time: f64,
        count_late: bool,
        mut f: impl FnMut(&super::frame::Packet) -> bool,
    ) -> Result<Option<super::frame::Packet>, String> {
        let mut found = None;
        let datagrams = self.transport.datagrams();
        let (parser, stats, recorder) = (&mut self.parser, &mut self.stats, &mut self.recorder);
        crate::hil::transport::recv_until(&mut self.transport, &mut self.rx, deadline, "mavlink", |bytes| {
            if let Some(r) = recorder.as_mut() {
                r.frame(1, time, bytes)?;
            }
            if datagrams && bytes.len() > crate::hil::transport::MAX_DATAGRAM {
                // A datagram is a unit: one longer than any MAVLink peer sends is dropped whole.
                stats.decoder.oversize += 1;
                return Ok::<bool, String>(false);
            }
            parser.feed(bytes, |p| {
                if found.is_none() && f(&p) {
                    found = Some(p);
                } else if count_late && p.msgid == msg::HIL_ACTUATOR_CONTROLS {
                    stats.late += 1;
                }
            });
            if datagrams {
                // Whole packets in each datagram: a cut one must not swallow the next datagram.
                parser.end_unit();
            }
            stats.decoder.crc_errors = parser.counters.crc_errors as u32;
            stats.decoder.frames = parser.counters.packets as u32;
            Ok(found.is_some())
        })?;
        Ok(found)
    }

    /// Waits (for at most `patience`) for the flight computer's HEARTBEAT, sending this side's
    /// every 300 ms meanwhile (a flight computer listening on UDP learns the address from it).
    fn connect_heartbeat(&mut self, patience: Duration) -> Result<(), String> {
        let start = Instant::now();
        while start.elapsed() < patience {
            let hb = msg::Heartbeat {
                mav_type: 6, // MAV_TYPE_GCS: a simulator, not a vehicle
                autopilot: 8,
                ..Default::default()
            };
            self.queue(msg::HEARTBEAT, &hb.encode());
            self.flush(0.0)?;
            let wait = Duration::from_millis(300).min(patience.saturating_sub(start.elapsed()));
            if let Some(p) = self.wait(Instant::now() + wait, 0.0, false, |p| p.msgid == msg::HEARTBEAT)? {
                self.peer = Some(msg::Heartbeat::decode(&p.payload));
                return Ok(());
            }
        }
        Err(format!(
            "mavlink: no HEARTBEAT from the flight computer in {:.1} s; is it running, and does it speak MAVLink 2 (pymavlink: MAVLINK20=1)?",
            patience.as_secs_f64()
        ))
    }

    fn queue_sensors(&mut self, t: f64, o: &Outputs<f64>) {
        let us = (t * 1e6).round() as u64;
        let m = measure(o, &self.opt.site);
        if t + 1e-9 >= self.next_heartbeat {
            self.next_heartbeat += 1.0;
            let hb = msg::Heartbeat {
                mav_type: 6,
                autopilot: 8,
                ..Default::default()
            };
            self.queue(msg::HEARTBEAT, &hb.encode());
        }
        let (lat, lon) = m.lat_lon;
        let h = m.altitude;
        let vned = m.velocity_ned;
        let fs = m.accel_body;
        if t + 1e-9 >= self.next_state {
            self.next_state += self.opt.state_period;
            let mg = |a: f64| {
                (a / dasmat_core::atmosphere::G0 * 1000.0)
                    .round()
                    .clamp(-32768.0, 32767.0) as i16
            };
            let s = HilStateQuaternion {
                time_usec: us,
                q: m.quaternion.map(|v| v as f32),
                rates: m.gyro.map(|v| v as f32),
                lat: deg_e7(lat),
                lon: deg_e7(lon),
                alt: (h * 1000.0).round() as i32,
                v: vned.map(cm),
                ias: (m.ias * 100.0).round().clamp(0.0, 65535.0) as u16,
                tas: (m.tas * 100.0).round().clamp(0.0, 65535.0) as u16,
                acc: fs.map(mg),
            };
            self.queue(msg::HIL_STATE_QUATERNION, &s.encode());
            self.sent[2] += 1;
        }
        if t + 1e-9 >= self.next_gps {
            self.next_gps += self.opt.gps_period;
            let vel = (vned[0] * vned[0] + vned[1] * vned[1]).sqrt();
            let cog = vned[1].atan2(vned[0]).to_degrees().rem_euclid(360.0);
            let gps = HilGps {
                time_usec: us,
                fix_type: 3,
                lat: deg_e7(lat),
                lon: deg_e7(lon),
                alt: (h * 1000.0).round() as i32,
                eph: 100,
                epv: 100,
                vel: (vel * 100.0).round().clamp(0.0, 65534.0) as u16,
                vned: vned.map(cm),
                cog: ((cog * 100.0).round() as u16) % 36000,
                satellites: 10,
            };
            self.queue(msg::HIL_GPS, &gps.encode());
            self.sent[1] += 1;
        }
        let s = HilSensor {
            time_usec: us,
            acc: fs.map(|v| v as f32),
            gyro: m.gyro.map(|v| v as f32),
            mag: m.mag_body.map(|v| v as f32),
            abs_pressure: (m.static_pressure / 100.0) as f32,
            diff_pressure: (m.impact_pressure / 100.0) as f32,
            pressure_alt: m.pressure_altitude as f32,
            temperature: (m.temperature - 273.15) as f32,
            fields_updated: msg::SENSOR_ALL_UPDATED,
            id: 0,
        };
        self.queue(msg::HIL_SENSOR, &s.encode());
        self.sent[0] += 1;
    }

    /// The MAVLink-specific part of the report.
    pub fn report(&self) -> String {
        let c = &self.parser.counters;
        let who = self
            .peer
            .map(|h| {
                format!(
                    "flight computer MAV_TYPE {}, MAV_AUTOPILOT {}; ",
                    h.mav_type, h.autopilot
                )
            })
            .unwrap_or_default();
        format!(
            "mavlink: {who}sent {} HIL_SENSOR, {} HIL_GPS, {} HIL_STATE_QUATERNION; {} freewheeling samples; received {} packets, {} CRC errors, {} of unknown messages, {} MAVLink 1 skipped, {} sequence gaps, {} actuator messages without the lockstep flag",
            self.sent[0], self.sent[1], self.sent[2], self.freewheel, c.packets, c.crc_errors, c.unknown, c.v1, c.seq_gaps, self.not_lockstep
        )
    }
}

impl<T: Transport> FlightComputer for MavlinkController<T> {
    fn protocol(&self) -> &'static str {
        "mavlink"
    }
    fn connect(&mut self, patience: Duration) -> Result<(), LinkError> {
        Ok(self.connect_heartbeat(patience)?)
    }
    fn recorder(&mut self) -> Option<&mut Recorder> {
        self.recorder.as_mut()
    }
    /// Statistics with the MAVLink report attached.
    fn stats(&self) -> LinkStats {
        let mut s = self.stats.clone();
        s.notes.push(self.report());
        s
    }
    fn silent(&self, sent: u64) -> String {
        format!("mavlink: the flight computer answered none of the {sent} HIL_SENSOR samples with a usable HIL_ACTUATOR_CONTROLS; check that it runs in HIL mode and sends them")
    }
}

impl<T: Transport> ClosureController for MavlinkController<T> {
    fn period(&self) -> f64 {
        self.opt.period
    }
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        let us = (t * 1e6).round() as u64;
        let started = *self.started.get_or_insert_with(Instant::now);
        let lockstep = self.opt.pacing == Pacing::Lockstep;
        let paced = (!lockstep).then(|| self.pacer.wait(t, self.opt.period, self.opt.timeout, &mut self.stats));
        self.queue_sensors(t, outputs);
        let sent_at = Instant::now();
        self.flush(t)?;
        self.stats.sent += 1;
        let deadline = paced.unwrap_or_else(|| Instant::now() + self.opt.timeout);
        let got = self.wait(deadline, t, lockstep, |p| {
            p.msgid == msg::HIL_ACTUATOR_CONTROLS && {
                // In lockstep, the answer to this sample (a flight computer that does not echo
                // the time sends 0 or its own, later clock); in real time, whatever comes.
                let a = HilActuatorControls::decode(&p.payload);
                !lockstep || a.time_usec >= us || a.time_usec == 0
            }
        })?;
        match got {
            Some(p) => {
                self.answered_once = true;
                let latency = sent_at.elapsed().as_secs_f64();
                let a = HilActuatorControls::decode(&p.payload);
                if a.flags & msg::FLAG_LOCKSTEP == 0 {
                    self.not_lockstep += 1;
                }
                // A channel outside −1 … 1 (a little rounding allowed) or not finite makes the
                // whole message unusable: counted, and the last commands held.
                let bad = self.opt.channels.iter().find_map(|ch| {
                    let c = a.controls[ch.channel];
                    (c.is_nan() || c.abs() > 1.0 + 1e-4).then_some((ch.channel, c))
                });
                match bad {
                    None => {
                        self.stats.received += 1;
                        self.stats.latencies.push(latency);
                        for ch in &self.opt.channels {
                            if let Some(h) = self.held.get_mut(ch.control) {
                                *h = ch.scale * (a.controls[ch.channel] as f64).clamp(-1.0, 1.0);
                            }
                        }
                    }
                    Some((channel, c)) => {
                        self.stats.rejected += 1;
                        if self.stats.first_rejection.is_none() {
                            self.stats.first_rejection = Some(format!(
                                "t = {t} s: HIL_ACTUATOR_CONTROLS channel {channel} is {c}, outside -1 … 1"
                            ));
                        }
                        if self.opt.on_timeout == TimeoutPolicy::Abort {
                            return Err(format!(
                                "mavlink: unusable HIL_ACTUATOR_CONTROLS for t = {t} s (channel {channel} is {c}, outside -1 … 1); timeout policy: abort; {}",
                                self.stats.report()
                            ));
                        }
                    }
                }
            }
            None if !self.answered_once && started.elapsed() < self.opt.freewheel => self.freewheel += 1,
            None => {
                self.stats.lost += 1;
                if self.opt.on_timeout == TimeoutPolicy::Abort {
                    return Err(format!(
                        "mavlink: no HIL_ACTUATOR_CONTROLS for t = {t} s within {:.0} ms (timeout policy: abort); {}",
                        1e3 * self.opt.timeout.as_secs_f64(),
                        self.stats.report()
                    ));
                }
            }
        }
        dev.copy_from_slice(&self.held[..dev.len()]);
        if let Some(r) = self.recorder.as_mut() {
            r.applied((t / self.opt.period).round() as u64, dev)?;
        }
        Ok(())
    }
}
