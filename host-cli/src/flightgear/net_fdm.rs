//! FlightGear's native FDM packet (`FGNetFDM`, `src/Network/net_fdm.hxx`), versions 24 and 25:
//! one fixed-layout struct per UDP datagram, every field in network byte order (big-endian;
//! doubles too), 408 bytes in version 24 and 552 in version 25 (which adds per-tank data after
//! the fuel quantities). FlightGear ignores a packet whose version is not the one it was built
//! with: JSBSim emits 24, current FlightGear expects 25.

/// Engines, wheels and tanks in the fixed arrays.
pub const MAX_ENGINES: usize = 4;
/// Wheels.
pub const MAX_WHEELS: usize = 3;
/// Tanks.
pub const MAX_TANKS: usize = 4;

/// The packet's contents (SI where FlightGear uses SI; the imperial fields are converted on
/// encoding from the SI fields named here).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fdm {
    /// Geodetic longitude, latitude (rad); altitude above sea level (m).
    pub lon: f64,
    /// Latitude (rad).
    pub lat: f64,
    /// Altitude (m).
    pub alt: f64,
    /// Height above ground level (m).
    pub agl: f32,
    /// Euler angles φ, θ, ψ (rad).
    pub phi: f32,
    /// θ (rad).
    pub theta: f32,
    /// ψ (rad).
    pub psi: f32,
    /// Angle of attack and sideslip (rad).
    pub alpha: f32,
    /// β (rad).
    pub beta: f32,
    /// Euler angle rates (rad/s).
    pub euler_rates: [f32; 3],
    /// Calibrated airspeed (m/s; sent in knots).
    pub vcas: f32,
    /// Rate of climb (m/s; sent in ft/s).
    pub climb_rate: f32,
    /// Ground velocity north, east, down (m/s; sent in ft/s).
    pub v_ned: [f32; 3],
    /// Ground velocity in body axes (m/s; sent in ft/s).
    pub v_body: [f32; 3],
    /// Specific force at the pilot, body axes (m/s²; sent in ft/s²).
    pub a_pilot: [f32; 3],
    /// Stall warning, 0..1.
    pub stall_warning: f32,
    /// Slip-ball deflection (deg).
    pub slip_deg: f32,
    /// Engines present.
    pub num_engines: u32,
    /// Engine state (0 off, 1 cranking, 2 running).
    pub eng_state: [u32; MAX_ENGINES],
    /// Engine speed (RPM).
    pub rpm: [f32; MAX_ENGINES],
    /// Manifold pressure (inHg).
    pub mp: [f32; MAX_ENGINES],
    /// Wheels present.
    pub num_wheels: u32,
    /// Weight on wheels.
    pub wow: [u32; MAX_WHEELS],
    /// Gear position (0 up, 1 down).
    pub gear_pos: [f32; MAX_WHEELS],
    /// Unix time (s).
    pub cur_time: u32,
    /// Visibility (m).
    pub visibility: f32,
    /// Surfaces, normalised to −1..1 (flaps 0..1): elevator, elevator trim tab, left flap,
    /// right flap, left aileron, right aileron, rudder, nose wheel, speed brake, spoilers.
    pub surfaces: [f32; 10],
}

const KT: f32 = 0.514_444;
const FT: f32 = 0.3048;

/// The packet's size for `version` (24 or 25).
pub fn size(version: u32) -> Option<usize> {
    match version {
        24 => Some(408),
        25 => Some(552),
        _ => None,
    }
}

/// Encodes `f` as a version-`version` packet (24 or 25).
pub fn encode(f: &Fdm, version: u32) -> Result<Vec<u8>, String> {
    let n = size(version).ok_or(format!(
        "flightgear: net_fdm version {version} is not known here; use 24 (JSBSim, older FlightGear) or 25 (FlightGear 2020.3 and later)"
    ))?;
    let mut b = Vec::with_capacity(n);
    let u32s = |b: &mut Vec<u8>, v: &[u32]| v.iter().for_each(|x| b.extend_from_slice(&x.to_be_bytes()));
    let f32s = |b: &mut Vec<u8>, v: &[f32]| v.iter().for_each(|x| b.extend_from_slice(&x.to_be_bytes()));
    let f64s = |b: &mut Vec<u8>, v: &[f64]| v.iter().for_each(|x| b.extend_from_slice(&x.to_be_bytes()));
    u32s(&mut b, &[version, 0]);
    f64s(&mut b, &[f.lon, f.lat, f.alt]);
    f32s(&mut b, &[f.agl, f.phi, f.theta, f.psi, f.alpha, f.beta]);
    f32s(&mut b, &f.euler_rates);
    f32s(&mut b, &[f.vcas / KT, f.climb_rate / FT]);
    f32s(&mut b, &f.v_ned.map(|v| v / FT));
    f32s(&mut b, &f.v_body.map(|v| v / FT));
    f32s(&mut b, &f.a_pilot.map(|v| v / FT));
    f32s(&mut b, &[f.stall_warning, f.slip_deg]);
    u32s(&mut b, &[f.num_engines]);
    u32s(&mut b, &f.eng_state);
    f32s(&mut b, &f.rpm);
    // fuel flow, fuel pressure, EGT, CHT: not modelled.
    f32s(&mut b, &[0.0; 4 * MAX_ENGINES]);
    f32s(&mut b, &f.mp);
    // turbine inlet temperature, oil temperature and pressure: not modelled.
    f32s(&mut b, &[0.0; 3 * MAX_ENGINES]);
    // Tanks: none modelled (the mass is constant).
    u32s(&mut b, &[0]);
    f32s(&mut b, &[0.0; MAX_TANKS]);
    if version >= 25 {
        u32s(&mut b, &[0; MAX_TANKS]);
        f64s(&mut b, &[0.0; 4 * MAX_TANKS]);
    }
    u32s(&mut b, &[f.num_wheels]);
    u32s(&mut b, &f.wow);
    f32s(&mut b, &f.gear_pos);
    // gear steering and compression
    f32s(&mut b, &[0.0; 2 * MAX_WHEELS]);
    u32s(&mut b, &[f.cur_time, 0]);
    f32s(&mut b, &[f.visibility]);
    f32s(&mut b, &f.surfaces);
    debug_assert_eq!(b.len(), n);
    Ok(b)
}

/// The version of a received packet (used by the tests), with a clear error for the wrong byte order (version 24
/// read little-endian is 402653184) or an unknown version.
#[cfg(test)]
pub fn version_of(packet: &[u8]) -> Result<u32, String> {
    let head: [u8; 4] = packet
        .get(..4)
        .and_then(|h| h.try_into().ok())
        .ok_or("flightgear: a packet shorter than its version field")?;
    let be = u32::from_be_bytes(head);
    if size(be).is_some() {
        if size(be) != Some(packet.len()) {
            return Err(format!(
                "flightgear: a version {be} packet must be {} bytes, got {}",
                size(be).unwrap_or(0),
                packet.len()
            ));
        }
        return Ok(be);
    }
    let le = u32::from_le_bytes(head);
    if size(le).is_some() {
        return Err(format!(
            "flightgear: version field {be} is version {le} in the wrong byte order: net_fdm is big-endian"
        ));
    }
    Err(format!("flightgear: unknown net_fdm version {be}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_byte_order() {
        let f = Fdm {
            lat: 0.9,
            alt: 1828.8,
            ..Default::default()
        };
        for v in [24, 25] {
            let b = encode(&f, v).unwrap();
            assert_eq!(b.len(), size(v).unwrap());
            assert_eq!(version_of(&b), Ok(v));
            // Latitude: the second double, after version, padding and longitude.
            assert_eq!(f64::from_be_bytes(b[16..24].try_into().unwrap()), 0.9);
        }
        let mut swapped = encode(&f, 24).unwrap();
        swapped[..4].copy_from_slice(&24u32.to_le_bytes());
        let e = version_of(&swapped).unwrap_err();
        assert!(e.contains("402653184") && e.contains("wrong byte order"), "{e}");
        assert!(encode(&f, 23).unwrap_err().contains("use 24"));
    }
}
