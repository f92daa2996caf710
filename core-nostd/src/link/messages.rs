//! The link's messages and their byte layout (little-endian, fixed sizes).

/// A sensor frame: what a flight computer's sensors see, from the simulator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorFrame {
    /// Specific force at the IMU, body axes (m/s²).
    pub specific_force: [f32; 3],
    /// Angular rates p, q, r (rad/s).
    pub rates: [f32; 3],
    /// Static pressure (Pa).
    pub static_pressure: f32,
    /// Impact pressure (Pa).
    pub impact_pressure: f32,
    /// Barometric (pressure) altitude (m).
    pub baro_altitude: f32,
    /// Indicated airspeed (m/s).
    pub ias: f32,
    /// True airspeed (m/s).
    pub tas: f32,
    /// Angle of attack at the vane (rad).
    pub alpha: f32,
    /// Sideslip at the vane (rad).
    pub beta: f32,
    /// Roll, pitch, heading φ, θ, ψ (rad).
    pub attitude: [f32; 3],
    /// Position north, east (m) and altitude (m), as a GNSS receiver gives them.
    pub position: [f32; 3],
    /// Ground velocity north, east, down (m/s).
    pub velocity: [f32; 3],
    /// The radio-navigation receivers (version 4 on).
    pub nav: NavSample,
}

/// What the radio-navigation receivers give the flight computer (the catalogue's navigation
/// outputs of the tuned stations, `crate::nav`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NavSample {
    /// Localizer deviation (dots, 2 at full scale, positive right of the course).
    pub loc_dots: f32,
    /// Glideslope deviation (dots, 2 at full scale, positive above the path).
    pub gs_dots: f32,
    /// VOR radial (magnetic, rad).
    pub vor_radial: f32,
    /// DME slant range (m).
    pub dme: f32,
    /// Validity flags ([`nav_flags`]).
    pub flags: u8,
}

/// Bits of [`NavSample::flags`].
pub mod nav_flags {
    /// Localizer valid.
    pub const LOC: u8 = 1;
    /// Glideslope valid.
    pub const GS: u8 = 2;
    /// VOR valid.
    pub const VOR: u8 = 4;
    /// DME valid.
    pub const DME: u8 = 8;
}

/// Most actuator channels in a frame.
pub const MAX_ACTUATORS: usize = 8;

/// An actuator frame: the flight computer's commands, answering one sensor frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ActuatorFrame {
    /// The simulation step of the sensor frame this answers.
    pub echo_step: u64,
    /// Number of channels used.
    pub count: u8,
    /// Commands (the aircraft's control units: rad, RPM, inHg for the Beaver).
    pub commands: [f32; MAX_ACTUATORS],
}

/// Link counters, sent once a second.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Frames received intact.
    pub frames: u32,
    /// Frames sent.
    pub sent: u32,
    /// Frames whose CRC did not match.
    pub crc_errors: u32,
    /// Frames whose COBS coding was broken.
    pub cobs_errors: u32,
    /// Frames too long for the buffer.
    pub oversize: u32,
    /// Frames intact but with a bad header or payload.
    pub malformed: u32,
    /// Times a good frame followed bad bytes (the decoder found its way back).
    pub resyncs: u32,
    /// Intact frames whose values the receiver refused: non-finite or out-of-range sensor
    /// samples and commands on the flight computer, actuator commands on the simulator.
    pub rejected: u32,
    /// The flight computer's autopilot modes (`crate::fc::modes::ModeWord`; version 4 on,
    /// 0 from the simulator).
    pub modes: u32,
}

/// A handshake: protocol version, schema hash and role.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Handshake {
    /// Protocol version.
    pub version: u8,
    /// Hash of the message schema ([`super::schema_hash`]).
    pub schema: u32,
    /// 0: simulator, 1: flight computer.
    pub role: u8,
    /// The sender's control period (s): the simulator's sampling period; the flight
    /// computer's, for which its control laws are discretised. The simulator refuses a
    /// flight computer whose period differs from its own.
    pub period: f32,
}

/// Time synchronisation: the sender's clock when it sent, and the echo of the peer's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimeSync {
    /// Sender's clock (s).
    pub sent: f64,
    /// The peer's `sent` this answers (s), 0 if none.
    pub echo: f64,
}

/// A scenario command from the simulator to the flight computer.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// What: 1 trim (values: commands, value: pitch attitude), 2 altitude select (m),
    /// 3 heading select (rad), 4 altitude hold, 5 heading hold, 6 pitch hold (rad), 7 roll hold
    /// (rad).
    pub kind: u8,
    /// The command's value.
    pub value: f32,
    /// Number of values used.
    pub count: u8,
    /// Values (trim commands).
    pub values: [f32; MAX_ACTUATORS],
}

/// A message.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Message {
    /// Handshake.
    Handshake(Handshake),
    /// Sensor frame.
    Sensor(SensorFrame),
    /// Actuator frame.
    Actuator(ActuatorFrame),
    /// Status counters.
    Status(Counters),
    /// Time sync.
    TimeSync(TimeSync),
    /// Scenario command.
    Command(Command),
}

impl Message {
    /// The type byte.
    pub fn kind(&self) -> u8 {
        match self {
            Self::Handshake(_) => 1,
            Self::Sensor(_) => 2,
            Self::Actuator(_) => 3,
            Self::Status(_) => 4,
            Self::TimeSync(_) => 5,
            Self::Command(_) => 6,
        }
    }
}

/// A bounds-checked little-endian writer.
pub(crate) struct Writer<'a> {
    pub buf: &'a mut [u8],
    pub at: usize,
    pub ok: bool,
}

impl Writer<'_> {
    pub fn bytes(&mut self, b: &[u8]) {
        match self.buf.get_mut(self.at..self.at + b.len()) {
            Some(d) => {
                d.copy_from_slice(b);
                self.at += b.len();
            }
            None => self.ok = false,
        }
    }
    pub fn u8(&mut self, v: u8) {
        self.bytes(&[v]);
    }
    pub fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    pub fn f32(&mut self, v: f32) {
        self.bytes(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.bytes(&v.to_le_bytes());
    }
    pub fn f32s(&mut self, v: &[f32]) {
        for x in v {
            self.f32(*x);
        }
    }
}

/// A bounds-checked little-endian reader.
pub(crate) struct Reader<'a> {
    pub buf: &'a [u8],
    pub at: usize,
    pub ok: bool,
}

impl Reader<'_> {
    fn take<const K: usize>(&mut self) -> [u8; K] {
        match self
            .buf
            .get(self.at..self.at + K)
            .and_then(|s| <[u8; K]>::try_from(s).ok())
        {
            Some(a) => {
                self.at += K;
                a
            }
            None => {
                self.ok = false;
                [0; K]
            }
        }
    }
    pub fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    pub fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    pub fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
    pub fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
    pub fn f32s<const K: usize>(&mut self) -> [f32; K] {
        core::array::from_fn(|_| self.f32())
    }
    /// A count n, then n values (the rest zero); `None` when n exceeds [`MAX_ACTUATORS`].
    pub fn counted_f32s(&mut self) -> Option<(u8, [f32; MAX_ACTUATORS])> {
        let count = self.u8();
        if count as usize > MAX_ACTUATORS {
            return None;
        }
        let mut v = [0.0; MAX_ACTUATORS];
        for x in v.iter_mut().take(count as usize) {
            *x = self.f32();
        }
        Some((count, v))
    }
}

/// Writes a message's payload.
pub(crate) fn write_payload(w: &mut Writer, m: &Message) {
    match m {
        Message::Handshake(h) => {
            w.u8(h.version);
            w.u32(h.schema);
            w.u8(h.role);
            w.f32(h.period);
        }
        Message::Sensor(s) => {
            w.f32s(&s.specific_force);
            w.f32s(&s.rates);
            w.f32s(&[
                s.static_pressure,
                s.impact_pressure,
                s.baro_altitude,
                s.ias,
                s.tas,
                s.alpha,
                s.beta,
            ]);
            w.f32s(&s.attitude);
            w.f32s(&s.position);
            w.f32s(&s.velocity);
            w.f32s(&[s.nav.loc_dots, s.nav.gs_dots, s.nav.vor_radial, s.nav.dme]);
            w.u8(s.nav.flags);
        }
        Message::Actuator(a) => {
            w.u64(a.echo_step);
            let n = (a.count as usize).min(MAX_ACTUATORS);
            w.u8(n as u8);
            w.f32s(&a.commands[..n]);
        }
        Message::Status(c) => {
            for v in [
                c.frames,
                c.sent,
                c.crc_errors,
                c.cobs_errors,
                c.oversize,
                c.malformed,
                c.resyncs,
                c.rejected,
                c.modes,
            ] {
                w.u32(v);
            }
        }
        Message::TimeSync(t) => {
            w.f64(t.sent);
            w.f64(t.echo);
        }
        Message::Command(c) => {
            w.u8(c.kind);
            w.f32(c.value);
            let n = (c.count as usize).min(MAX_ACTUATORS);
            w.u8(n as u8);
            w.f32s(&c.values[..n]);
        }
    }
}

/// Reads the handshake of a peer of any protocol version: version, schema hash and role (the
/// fields every version starts with); the period when present, else 0.
pub(crate) fn read_handshake_any_version(kind: u8, payload: &[u8]) -> Option<Message> {
    if kind != 1 || payload.len() < 6 {
        return None;
    }
    let mut r = Reader {
        buf: payload,
        at: 0,
        ok: true,
    };
    let (version, schema, role) = (r.u8(), r.u32(), r.u8());
    let period = if payload.len() >= 10 { r.f32() } else { 0.0 };
    r.ok.then_some(Message::Handshake(Handshake {
        version,
        schema,
        role,
        period,
    }))
}

/// Reads a payload of type `kind`; `None` for an unknown type, a wrong length or bad values.
pub(crate) fn read_payload(kind: u8, payload: &[u8]) -> Option<Message> {
    let mut r = Reader {
        buf: payload,
        at: 0,
        ok: true,
    };
    let m = match kind {
        1 => Message::Handshake(Handshake {
            version: r.u8(),
            schema: r.u32(),
            role: r.u8(),
            period: r.f32(),
        }),
        2 => {
            let specific_force = r.f32s::<3>();
            let rates = r.f32s::<3>();
            let [static_pressure, impact_pressure, baro_altitude, ias, tas, alpha, beta] = r.f32s::<7>();
            Message::Sensor(SensorFrame {
                specific_force,
                rates,
                static_pressure,
                impact_pressure,
                baro_altitude,
                ias,
                tas,
                alpha,
                beta,
                attitude: r.f32s::<3>(),
                position: r.f32s::<3>(),
                velocity: r.f32s::<3>(),
                nav: {
                    let [loc_dots, gs_dots, vor_radial, dme] = r.f32s::<4>();
                    NavSample {
                        loc_dots,
                        gs_dots,
                        vor_radial,
                        dme,
                        flags: r.u8(),
                    }
                },
            })
        }
        3 => {
            let echo_step = r.u64();
            let (count, commands) = r.counted_f32s()?;
            Message::Actuator(ActuatorFrame {
                echo_step,
                count,
                commands,
            })
        }
        4 => {
            let v: [u32; 9] = core::array::from_fn(|_| r.u32());
            Message::Status(Counters {
                frames: v[0],
                sent: v[1],
                crc_errors: v[2],
                cobs_errors: v[3],
                oversize: v[4],
                malformed: v[5],
                resyncs: v[6],
                rejected: v[7],
                modes: v[8],
            })
        }
        5 => Message::TimeSync(TimeSync {
            sent: r.f64(),
            echo: r.f64(),
        }),
        6 => {
            let (kind, value) = (r.u8(), r.f32());
            let (count, values) = r.counted_f32s()?;
            Message::Command(Command {
                kind,
                value,
                count,
                values,
            })
        }
        _ => return None,
    };
    (r.ok && r.at == payload.len()).then_some(m)
}
