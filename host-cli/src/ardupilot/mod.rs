//! ArduPilot's JSON SITL interface, the physics side (ArduPilot's `libraries/SITL/SIM_JSON.cpp`
//! and `examples/JSON/readme.md`): ArduPilot sends binary servo packets over UDP, the simulator
//! answers each with the vehicle's state as one line of JSON, to the address the packet came
//! from.
//!
//! Servo packet, little-endian: `uint16 magic` (18458 with 16 channels, 29569 with 32),
//! `uint16 frame_rate` (Hz, ArduPilot's `SIM_RATE_HZ`: the time step the physics should take),
//! `uint32 frame_count` (one more each frame; it starts again when ArduPilot restarts, and
//! ArduPilot sends the same frame again when no answer came for a while), `uint16 pwm[16|32]`
//! (µs, typically 1000 to 2000). State: `{"timestamp": s, "imu": {"gyro": [p, q, r],
//! "accel_body": [x, y, z]}, "position": [n, e, d], "velocity": [n, e, d], "attitude":
//! [roll, pitch, yaw], "quaternion": [w, x, y, z], ...}` with a newline before and after.
//! [`link`] runs the lockstep loop.

pub mod link;

use crate::hil::measure::Measured;

/// Magic number of the 16-channel servo packet.
pub const MAGIC_16: u16 = 18458;
/// Magic number of the 32-channel servo packet.
pub const MAGIC_32: u16 = 29569;
/// Bytes before the PWM values: magic, frame rate, frame count.
const HEAD: usize = 2 + 2 + 4;

/// One servo packet from ArduPilot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoPacket {
    /// The simulation rate ArduPilot asks for (Hz).
    pub frame_rate: u16,
    /// The frame counter.
    pub frame_count: u32,
    /// Channels in the packet: 16 or 32.
    pub channels: usize,
    /// PWM values (µs); the last 16 are 0 in a 16-channel packet.
    pub pwm: [u16; 32],
}

/// Why bytes are not a servo packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PacketError {
    /// Shorter than the smallest packet's header.
    Short(usize),
    /// The magic number is neither ArduPilot's 16- nor its 32-channel one.
    Magic(u16),
    /// The length does not match the magic number's channel count.
    Size {
        /// The magic number read.
        magic: u16,
        /// The packet's length.
        len: usize,
        /// The length that magic number has.
        want: usize,
    },
    /// A frame rate of 0 Hz.
    ZeroRate,
}

impl std::fmt::Display for PacketError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Short(n) => write!(
                f,
                "a {n}-byte packet is shorter than a servo packet's {HEAD}-byte header"
            ),
            Self::Magic(m) => write!(
                f,
                "magic number {m} is not ArduPilot's ({MAGIC_16}: 16 channels, {MAGIC_32}: 32 channels)"
            ),
            Self::Size { magic, len, want } => {
                write!(f, "a packet with magic {magic} is {want} bytes long, this one {len}")
            }
            Self::ZeroRate => f.write_str("the frame rate is 0 Hz"),
        }
    }
}

/// The length of a servo packet with `channels` channels.
pub const fn packet_len(channels: usize) -> usize {
    HEAD + 2 * channels
}

/// Reads a servo packet.
pub fn parse(b: &[u8]) -> Result<ServoPacket, PacketError> {
    if b.len() < HEAD {
        return Err(PacketError::Short(b.len()));
    }
    let u16_at = |i: usize| u16::from_le_bytes([b[i], b[i + 1]]);
    let magic = u16_at(0);
    let channels = match magic {
        MAGIC_16 => 16,
        MAGIC_32 => 32,
        m => return Err(PacketError::Magic(m)),
    };
    let want = packet_len(channels);
    if b.len() != want {
        return Err(PacketError::Size {
            magic,
            len: b.len(),
            want,
        });
    }
    let frame_rate = u16_at(2);
    if frame_rate == 0 {
        return Err(PacketError::ZeroRate);
    }
    let mut pwm = [0u16; 32];
    for (k, p) in pwm.iter_mut().take(channels).enumerate() {
        *p = u16_at(HEAD + 2 * k);
    }
    Ok(ServoPacket {
        frame_rate,
        frame_count: u32::from_le_bytes([b[4], b[5], b[6], b[7]]),
        channels,
        pwm,
    })
}

/// Writes a servo packet (the 16- or 32-channel form by `p.channels`): for the tests.
#[cfg(test)]
pub fn encode_packet(p: &ServoPacket) -> Vec<u8> {
    let n = if p.channels > 16 { 32 } else { 16 };
    let mut v = Vec::with_capacity(packet_len(n));
    v.extend_from_slice(&(if n == 32 { MAGIC_32 } else { MAGIC_16 }).to_le_bytes());
    v.extend_from_slice(&p.frame_rate.to_le_bytes());
    v.extend_from_slice(&p.frame_count.to_le_bytes());
    for w in &p.pwm[..n] {
        v.extend_from_slice(&w.to_le_bytes());
    }
    v
}

/// One PWM channel driving one control: the control's value is `at_1000` at 1000 µs and
/// `at_2000` at 2000 µs, linear between, held at those ends beyond them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PwmChannel {
    /// Index of the control in the aircraft's controls.
    pub control: usize,
    /// Servo channel (0-based: ArduPilot's SERVO1 is 0).
    pub channel: usize,
    /// The control's value at 1000 µs.
    pub at_1000: f64,
    /// The control's value at 2000 µs.
    pub at_2000: f64,
}

/// The PWM values a channel may carry: outside (a channel ArduPilot does not drive sends 0),
/// the packet is refused.
pub const PWM_RANGE: std::ops::RangeInclusive<u16> = 800..=2200;

impl PwmChannel {
    /// The control's value for `pwm` µs.
    pub fn value(&self, pwm: u16) -> f64 {
        let s = ((f64::from(pwm) - 1000.0) / 1000.0).clamp(0.0, 1.0);
        self.at_1000 + s * (self.at_2000 - self.at_1000)
    }
}

/// A number as JSON: the shortest text that reads back as the same f64; `null` when not finite
/// (ArduPilot then refuses the frame rather than flying on a wrong value).
fn num(out: &mut String, v: f64) {
    use std::fmt::Write;
    if v.is_finite() {
        let _ = write!(out, "{v:?}");
    } else {
        out.push_str("null");
    }
}

fn arr(out: &mut String, v: &[f64]) {
    out.push('[');
    for (k, x) in v.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        num(out, *x);
    }
    out.push(']');
}

/// The JSON state for physics time `t` (s): the mandatory fields (timestamp, IMU gyro and
/// specific force, position and velocity NED, attitude and quaternion) and the optional
/// airspeed (true airspeed), wind vane (apparent wind direction clockwise from the nose, i.e. the
/// sideslip, and speed) and `rng_1` (a downward rangefinder's distance to flat ground at 0 m,
/// while it points at it). A newline before and after, as ArduPilot's description asks.
pub fn encode_state(out: &mut String, t: f64, m: &Measured) {
    out.clear();
    out.push_str("\n{\"timestamp\":");
    num(out, t);
    out.push_str(",\"imu\":{\"gyro\":");
    arr(out, &m.gyro);
    out.push_str(",\"accel_body\":");
    arr(out, &m.accel_body);
    out.push_str("},\"position\":");
    arr(out, &m.position_ned);
    out.push_str(",\"velocity\":");
    arr(out, &m.velocity_ned);
    out.push_str(",\"attitude\":");
    arr(out, &m.euler);
    out.push_str(",\"quaternion\":");
    arr(out, &m.quaternion);
    out.push_str(",\"airspeed\":");
    num(out, m.tas);
    out.push_str(",\"windvane\":{\"direction\":");
    num(out, m.beta);
    out.push_str(",\"speed\":");
    num(out, m.tas);
    out.push('}');
    let tilt = m.euler[0].cos() * m.euler[1].cos();
    if tilt > 0.1 && m.altitude > 0.0 {
        out.push_str(",\"rng_1\":");
        num(out, m.altitude / tilt);
    }
    out.push_str("}\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn packet(channels: usize) -> ServoPacket {
        let mut pwm = [0u16; 32];
        for (k, p) in pwm.iter_mut().take(channels).enumerate() {
            *p = 1000 + 10 * k as u16;
        }
        ServoPacket {
            frame_rate: 400,
            frame_count: 77,
            channels,
            pwm,
        }
    }

    #[test]
    fn both_packet_forms_read_back() {
        for n in [16, 32] {
            let p = packet(n);
            let b = encode_packet(&p);
            assert_eq!(b.len(), packet_len(n));
            assert_eq!(parse(&b), Ok(p));
        }
        assert_eq!(packet_len(16), 40);
        assert_eq!(packet_len(32), 72);
    }

    #[test]
    fn bad_packets_are_typed_errors() {
        let mut b = encode_packet(&packet(16));
        assert_eq!(parse(&b[..5]), Err(PacketError::Short(5)));
        assert_eq!(
            parse(&b[..39]),
            Err(PacketError::Size {
                magic: MAGIC_16,
                len: 39,
                want: 40
            })
        );
        b[0] ^= 1;
        assert!(matches!(parse(&b), Err(PacketError::Magic(_))));
        // A 16-channel packet under the 32-channel magic number.
        let mut b = encode_packet(&packet(16));
        b[..2].copy_from_slice(&MAGIC_32.to_le_bytes());
        assert!(matches!(parse(&b), Err(PacketError::Size { want: 72, .. })));
        let mut p = packet(16);
        p.frame_rate = 0;
        assert_eq!(parse(&encode_packet(&p)), Err(PacketError::ZeroRate));
        assert!(parse(&[]).is_err());
    }

    #[test]
    fn pwm_maps_linearly_and_holds_at_the_ends() {
        let c = PwmChannel {
            control: 0,
            channel: 1,
            at_1000: 0.2,
            at_2000: -0.2,
        };
        assert_eq!(c.value(1500), 0.0);
        assert_eq!(c.value(1000), 0.2);
        assert_eq!(c.value(2000), -0.2);
        assert_eq!(c.value(2200), -0.2);
        assert_eq!(c.value(800), 0.2);
    }

    #[test]
    fn the_state_is_one_json_line_that_reads_back_exactly() {
        let m = Measured {
            gyro: [0.1, -0.2, 1e-9],
            accel_body: [1.4, 0.0, -9.7],
            position_ned: [10.0, -5.5, -1828.8],
            velocity_ned: [45.0, 0.1, -0.3],
            euler: [0.01, 0.144_388_06, 3.0],
            quaternion: [1.0, 0.0, 0.0, 0.0],
            tas: 45.0,
            beta: -0.0147,
            altitude: 1828.8,
            ..Default::default()
        };
        let mut s = String::new();
        encode_state(&mut s, 12.5, &m);
        assert!(s.starts_with('\n') && s.ends_with("}\n"));
        let v: serde_json::Value = serde_json::from_str(s.trim()).unwrap();
        assert_eq!(v["timestamp"], 12.5);
        assert_eq!(v["imu"]["gyro"][2].as_f64(), Some(1e-9));
        assert_eq!(v["attitude"][1].as_f64(), Some(0.144_388_06));
        assert_eq!(v["position"][2].as_f64(), Some(-1828.8));
        assert_eq!(v["windvane"]["direction"].as_f64(), Some(-0.0147));
        assert!(v["rng_1"].as_f64().unwrap() > 1828.8);
        let mut bad = m;
        bad.tas = f64::NAN;
        encode_state(&mut s, 0.0, &bad);
        assert!(serde_json::from_str::<serde_json::Value>(s.trim()).unwrap()["airspeed"].is_null());
    }
}
