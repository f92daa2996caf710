//! The MAVLink 2 messages of hardware/software-in-the-loop simulation (common dialect), with
//! their ids, CRC_EXTRA and payload layouts. On the wire the fields are little-endian and sorted
//! by type size (8, 4, 2, 1 bytes; arrays by their element size; stable within a size);
//! extension fields follow in definition order.

/// HEARTBEAT (0).
pub const HEARTBEAT: u32 = 0;
/// HIL_ACTUATOR_CONTROLS (93).
pub const HIL_ACTUATOR_CONTROLS: u32 = 93;
/// HIL_SENSOR (107).
pub const HIL_SENSOR: u32 = 107;
/// HIL_GPS (113).
pub const HIL_GPS: u32 = 113;
/// HIL_STATE_QUATERNION (115).
pub const HIL_STATE_QUATERNION: u32 = 115;

/// CRC_EXTRA of the messages known here.
pub fn crc_extra(msgid: u32) -> Option<u8> {
    match msgid {
        HEARTBEAT => Some(50),
        HIL_ACTUATOR_CONTROLS => Some(47),
        HIL_SENSOR => Some(108),
        HIL_GPS => Some(124),
        HIL_STATE_QUATERNION => Some(4),
        _ => None,
    }
}

/// HIL_SENSOR_UPDATED_FLAGS: accelerometer, gyroscope, magnetometer (3 bits each), absolute
/// and differential pressure, pressure altitude and temperature: every group this simulator
/// fills in.
pub const SENSOR_ALL_UPDATED: u32 = 0x1FFF;
/// HIL_ACTUATOR_CONTROLS_FLAGS: the sender runs in lockstep.
pub const FLAG_LOCKSTEP: u64 = 1;

/// A little-endian payload writer.
#[derive(Default)]
struct W(Vec<u8>);

impl W {
    fn u8(&mut self, v: u8) -> &mut Self {
        self.0.push(v);
        self
    }
    fn u16(&mut self, v: u16) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn i16(&mut self, v: i16) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn u32(&mut self, v: u32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn i32(&mut self, v: i32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn u64(&mut self, v: u64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    fn f32(&mut self, v: f32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
}

/// A little-endian payload reader over a payload extended with zeros (MAVLink 2 truncation).
struct Rd<'a> {
    b: &'a [u8],
    at: usize,
}

impl Rd<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.b.get(self.at + i).copied().unwrap_or(0);
        }
        self.at += N;
        out
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
}

/// HEARTBEAT.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Heartbeat {
    /// Autopilot-specific mode.
    pub custom_mode: u32,
    /// MAV_TYPE (1 fixed wing, 2 quadrotor, …).
    pub mav_type: u8,
    /// MAV_AUTOPILOT (12 PX4, 3 ArduPilot, 8 invalid/none).
    pub autopilot: u8,
    /// MAV_MODE_FLAG bits.
    pub base_mode: u8,
    /// MAV_STATE.
    pub system_status: u8,
}

impl Heartbeat {
    /// Payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = W::default();
        w.u32(self.custom_mode)
            .u8(self.mav_type)
            .u8(self.autopilot)
            .u8(self.base_mode)
            .u8(self.system_status)
            .u8(3);
        w.0
    }
    /// From a payload.
    pub fn decode(p: &[u8]) -> Self {
        let mut r = Rd { b: p, at: 0 };
        Self {
            custom_mode: r.u32(),
            mav_type: r.u8(),
            autopilot: r.u8(),
            base_mode: r.u8(),
            system_status: r.u8(),
        }
    }
}

/// HIL_SENSOR: the IMU, magnetometer and air-data sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HilSensor {
    /// Time (µs).
    pub time_usec: u64,
    /// Specific force, body axes (m/s²).
    pub acc: [f32; 3],
    /// Angular rates, body axes (rad/s).
    pub gyro: [f32; 3],
    /// Magnetic field, body axes (gauss).
    pub mag: [f32; 3],
    /// Static pressure (hPa).
    pub abs_pressure: f32,
    /// Impact (differential) pressure (hPa).
    pub diff_pressure: f32,
    /// Pressure altitude (m).
    pub pressure_alt: f32,
    /// Static air temperature (°C).
    pub temperature: f32,
    /// Which groups are filled in (HIL_SENSOR_UPDATED_FLAGS).
    pub fields_updated: u32,
    /// Sensor instance (extension; 0 sets the flight computer's clock in lockstep).
    pub id: u8,
}

impl HilSensor {
    /// Payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = W::default();
        w.u64(self.time_usec);
        for v in self.acc.iter().chain(&self.gyro).chain(&self.mag) {
            w.f32(*v);
        }
        w.f32(self.abs_pressure)
            .f32(self.diff_pressure)
            .f32(self.pressure_alt)
            .f32(self.temperature)
            .u32(self.fields_updated)
            .u8(self.id);
        w.0
    }
}

/// HIL_GPS: what a GNSS receiver reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HilGps {
    /// Time (µs).
    pub time_usec: u64,
    /// 0–1 no fix, 2 2-D, 3 3-D.
    pub fix_type: u8,
    /// Latitude (degE7).
    pub lat: i32,
    /// Longitude (degE7).
    pub lon: i32,
    /// Altitude above mean sea level (mm).
    pub alt: i32,
    /// HDOP × 100.
    pub eph: u16,
    /// VDOP × 100.
    pub epv: u16,
    /// Ground speed (cm/s).
    pub vel: u16,
    /// Velocity north, east, down (cm/s).
    pub vned: [i16; 3],
    /// Course over ground (cdeg, 0..35999).
    pub cog: u16,
    /// Satellites visible.
    pub satellites: u8,
}

impl HilGps {
    /// Payload (extensions id = 0, yaw = 0: not available).
    pub fn encode(&self) -> Vec<u8> {
        let mut w = W::default();
        w.u64(self.time_usec)
            .i32(self.lat)
            .i32(self.lon)
            .i32(self.alt)
            .u16(self.eph)
            .u16(self.epv)
            .u16(self.vel);
        for v in self.vned {
            w.i16(v);
        }
        w.u16(self.cog).u8(self.fix_type).u8(self.satellites).u8(0).u16(0);
        w.0
    }
}

/// HIL_STATE_QUATERNION: the simulated truth.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HilStateQuaternion {
    /// Time (µs).
    pub time_usec: u64,
    /// Attitude quaternion w, x, y, z (body to NED).
    pub q: [f32; 4],
    /// Body rates p, q, r (rad/s).
    pub rates: [f32; 3],
    /// Latitude (degE7).
    pub lat: i32,
    /// Longitude (degE7).
    pub lon: i32,
    /// Altitude (mm).
    pub alt: i32,
    /// Ground velocity north, east, down (cm/s).
    pub v: [i16; 3],
    /// Indicated airspeed (cm/s).
    pub ias: u16,
    /// True airspeed (cm/s).
    pub tas: u16,
    /// Specific force, body axes (mG).
    pub acc: [i16; 3],
}

impl HilStateQuaternion {
    /// Payload.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = W::default();
        w.u64(self.time_usec);
        for v in self.q.iter().chain(&self.rates) {
            w.f32(*v);
        }
        w.i32(self.lat).i32(self.lon).i32(self.alt);
        for v in self.v {
            w.i16(v);
        }
        w.u16(self.ias).u16(self.tas);
        for v in self.acc {
            w.i16(v);
        }
        w.0
    }
}

/// HIL_ACTUATOR_CONTROLS: the flight computer's outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HilActuatorControls {
    /// Time (µs): in lockstep, the time of the sensor sample answered.
    pub time_usec: u64,
    /// HIL_ACTUATOR_CONTROLS_FLAGS (bit 0: lockstep).
    pub flags: u64,
    /// Controls, −1..1 (motors 0..1).
    pub controls: [f32; 16],
    /// MAV_MODE_FLAG bits.
    pub mode: u8,
}

impl HilActuatorControls {
    /// Payload (the flight computer's side; used by the tests).
    #[cfg(test)]
    pub fn encode(&self) -> Vec<u8> {
        let mut w = W::default();
        w.u64(self.time_usec).u64(self.flags);
        for c in self.controls {
            w.f32(c);
        }
        w.u8(self.mode);
        w.0
    }
    /// From a payload.
    pub fn decode(p: &[u8]) -> Self {
        let mut r = Rd { b: p, at: 0 };
        let time_usec = r.u64();
        let flags = r.u64();
        let controls = core::array::from_fn(|_| r.f32());
        Self {
            time_usec,
            flags,
            controls,
            mode: r.u8(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_lengths_match_the_definitions() {
        assert_eq!(Heartbeat::default().encode().len(), 9);
        assert_eq!(HilSensor::default().encode().len(), 65);
        assert_eq!(HilGps::default().encode().len(), 39);
        assert_eq!(HilStateQuaternion::default().encode().len(), 64);
        let a = HilActuatorControls {
            time_usec: 5,
            flags: 1,
            controls: core::array::from_fn(|i| i as f32 / 10.0),
            mode: 160,
        };
        assert_eq!(a.encode().len(), 81);
        assert_eq!(HilActuatorControls::decode(&a.encode()), a);
    }
}
