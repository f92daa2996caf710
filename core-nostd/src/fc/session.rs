//! The flight computer's side of the link: answers the handshake, takes scenario commands,
//! and answers each sensor frame with the autopilot's actuator frame. Portable: the firmware
//! feeds it UART bytes, the software-in-the-loop process UDP datagrams.

use super::{Autopilot, Gains, IlsChart, PitchMode, RollMode, VorChart};
use crate::link::{encode, schema_hash, Decoder, Handshake, Header, Message, TimeSync, MAX_WIRE, PROTOCOL_VERSION};

/// Command kinds.
pub mod command {
    /// Trim commands and pitch attitude: (re)starts the autopilot in altitude and heading hold.
    pub const TRIM: u8 = 1;
    /// Altitude select (m).
    pub const ALTITUDE_SELECT: u8 = 2;
    /// Heading select (rad).
    pub const HEADING_SELECT: u8 = 3;
    /// Altitude hold.
    pub const ALTITUDE_HOLD: u8 = 4;
    /// Heading hold.
    pub const HEADING_HOLD: u8 = 5;
    /// Pitch-attitude hold (rad).
    pub const PITCH_HOLD: u8 = 6;
    /// Roll-attitude hold (rad).
    pub const ROLL_HOLD: u8 = 7;
    /// End of the session: the flight computer acknowledges and stops.
    pub const SHUTDOWN: u8 = 8;
    /// ILS approach (APILOT2): value the localizer course (true, rad); values the chart
    /// ([`crate::fc::IlsChart::from_command`]). Arms LOC and G/S.
    pub const APPROACH: u8 = 9;
    /// VOR-NAV (APILOT3): value the selected course (magnetic, rad); `values[0]` the station's
    /// declination (rad).
    pub const VOR_NAV: u8 = 10;
    /// Set in the kind of a command's echo when the flight computer refused it (a value not
    /// finite or out of range, an unknown kind, a mode command before the trim).
    pub const REFUSED: u8 = 0x80;

    /// A command kind's name, for messages.
    pub fn name(kind: u8) -> &'static str {
        match kind & !REFUSED {
            TRIM => "trim",
            ALTITUDE_SELECT => "altitude select",
            HEADING_SELECT => "heading select",
            ALTITUDE_HOLD => "altitude hold",
            HEADING_HOLD => "heading hold",
            PITCH_HOLD => "pitch hold",
            ROLL_HOLD => "roll hold",
            SHUTDOWN => "shutdown",
            APPROACH => "approach",
            VOR_NAV => "VOR-NAV",
            _ => "unknown",
        }
    }
}

/// What the session wants done after a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reply {
    /// Nothing to send.
    None,
    /// Send the first `n` bytes of the output buffer.
    Send(usize),
    /// Send them, then stop (shutdown acknowledged).
    SendAndStop(usize),
}

/// The flight computer's session state.
#[derive(Clone, Debug)]
pub struct FcSession {
    /// This side's session id (set at start; a restart draws a new one).
    pub session: u32,
    seq: u32,
    dt: f32,
    gains: Gains,
    autopilot: Option<Autopilot>,
    /// The stream decoder (for byte transports).
    pub decoder: Decoder,
    /// Sensor frames answered.
    pub answered: u32,
}

impl FcSession {
    /// A session with id `session`, the autopilot running every `dt` seconds.
    pub fn new(session: u32, dt: f32, gains: Gains) -> Self {
        Self {
            session,
            seq: 0,
            dt,
            gains,
            autopilot: None,
            decoder: Decoder::new(),
            answered: 0,
        }
    }

    /// The autopilot's mode word ([`super::ModeWord`], packed); 0 before the trim.
    pub fn modes(&self) -> u32 {
        self.autopilot.as_ref().map(|a| a.modes().pack()).unwrap_or(0)
    }

    fn send(&mut self, step: u64, time: f64, m: &Message, out: &mut [u8; MAX_WIRE]) -> usize {
        self.seq = self.seq.wrapping_add(1);
        let h = Header {
            session: self.session,
            seq: self.seq,
            step,
            time,
        };
        encode(&h, m, out).unwrap_or(0)
    }

    /// This side's handshake: protocol, schema, role and the autopilot's period.
    fn handshake(&self) -> Message {
        Message::Handshake(Handshake {
            version: PROTOCOL_VERSION,
            schema: schema_hash(),
            role: 1,
            period: self.dt,
        })
    }

    /// Handles one received message; the reply goes into `out`.
    pub fn on_message(&mut self, h: &Header, m: &Message, out: &mut [u8; MAX_WIRE]) -> Reply {
        let n = match m {
            Message::Handshake(_) => {
                let reply = self.handshake();
                self.send(h.step, h.time, &reply, out)
            }
            Message::Command(c) => {
                let accepted = match c.kind {
                    command::TRIM => {
                        let n = (c.count as usize).min(c.values.len());
                        // A trim that cannot be flown is refused and changes nothing (without a
                        // trim yet, sensor frames are still answered with the handshake).
                        match Autopilot::new(self.dt, &c.values[..n], c.value, self.gains) {
                            Some(ap) => {
                                self.autopilot = Some(ap);
                                true
                            }
                            None => false,
                        }
                    }
                    command::SHUTDOWN => {
                        let n = self.send(h.step, h.time, m, out);
                        return Reply::SendAndStop(n);
                    }
                    kind => match self.autopilot.as_mut() {
                        Some(ap) => match kind {
                            command::ALTITUDE_SELECT => ap.set_pitch_mode(PitchMode::AltitudeSelect(c.value)),
                            command::HEADING_SELECT => ap.set_roll_mode(RollMode::HeadingSelect(c.value)),
                            command::ALTITUDE_HOLD => ap.set_pitch_mode(PitchMode::AltitudeHold),
                            command::HEADING_HOLD => ap.set_roll_mode(RollMode::HeadingHold),
                            command::PITCH_HOLD => ap.set_pitch_mode(PitchMode::PitchHold(c.value)),
                            command::ROLL_HOLD => ap.set_roll_mode(RollMode::RollHold(c.value)),
                            command::APPROACH => {
                                let n = (c.count as usize).min(c.values.len());
                                match IlsChart::from_command(c.value, &c.values[..n]) {
                                    Some(chart) => {
                                        ap.arm_ils(chart);
                                        true
                                    }
                                    None => false,
                                }
                            }
                            command::VOR_NAV => {
                                let n = (c.count as usize).min(c.values.len());
                                match VorChart::from_command(c.value, &c.values[..n]) {
                                    Some(chart) => {
                                        ap.arm_vor(chart);
                                        true
                                    }
                                    None => false,
                                }
                            }
                            _ => false,
                        },
                        None => false,
                    },
                };
                // Acknowledge every command by echoing it; a refused one with its kind marked.
                if accepted {
                    self.send(h.step, h.time, m, out)
                } else {
                    let mut echo = *c;
                    echo.kind |= command::REFUSED;
                    self.decoder.counters.rejected = self.decoder.counters.rejected.wrapping_add(1);
                    self.send(h.step, h.time, &Message::Command(echo), out)
                }
            }
            Message::Sensor(s) => match self.autopilot.as_mut() {
                Some(ap) => {
                    let before = ap.rejected;
                    let a = ap.step(s, h.step);
                    // A refused sample (answered with the last commands) counts in the status.
                    let refused = ap.rejected.wrapping_sub(before);
                    self.decoder.counters.rejected = self.decoder.counters.rejected.wrapping_add(refused);
                    self.answered = self.answered.wrapping_add(1);
                    self.send(h.step, h.time, &Message::Actuator(a), out)
                }
                // Not set up (just started or restarted): announce this session instead, so the
                // simulator notices and sends the trim again.
                None => {
                    let reply = self.handshake();
                    self.send(h.step, h.time, &reply, out)
                }
            },
            Message::TimeSync(t) => {
                let reply = Message::TimeSync(TimeSync {
                    sent: h.time,
                    echo: t.sent,
                });
                self.send(h.step, h.time, &reply, out)
            }
            // The simulator's status (about once a second): answer with this side's counters,
            // so that faults the flight computer saw reach the simulator's report.
            Message::Status(_) => {
                let mut c = self.decoder.counters;
                c.sent = self.seq.wrapping_add(1);
                c.modes = self.modes();
                self.send(h.step, h.time, &Message::Status(c), out)
            }
            Message::Actuator(_) => 0,
        };
        if n == 0 {
            Reply::None
        } else {
            Reply::Send(n)
        }
    }
}
