//! MAVLink HIL from scripts: `sim.mavlink(...)` sets up a PX4-style flight computer on a
//! MAVLink 2 link (transport, message rates, actuator channels, site); the run then has it as
//! the controller.

use super::closer::mavlink::{MavPeer, MavlinkSpec};
use super::convert::{fail, num_opt, numbers, only_keys, str_opt, R};
use super::sim_handle::SimH;
use crate::hil::driver::fly;
use crate::hil::transport::{Serial, Tcp, Transport, Udp};
use crate::hil::LinkStats;
use crate::mavlink::hil::{Channel, MavlinkController, MavlinkOptions};
use crate::model::Model;
use crate::sim::record::Recording;
use crate::sim::SimSpec;
use crate::site::Site;
use rhai::{Engine, Map};
use std::time::Duration;

/// Bytes per second the simulator sends: HIL_SENSOR 77, HIL_GPS 51, HIL_STATE_QUATERNION 76 and
/// HEARTBEAT 21 bytes a packet (MAVLink 2 with full payloads), at their rates.
pub fn uplink_bytes_per_s(o: &MavlinkOptions) -> f64 {
    77.0 / o.period + 51.0 / o.gps_period + 76.0 / o.state_period + 21.0
}

fn mavlink_spec(s: &SimH, m: &Map) -> R<MavlinkSpec> {
    let w = "mavlink";
    only_keys(
        m,
        &[
            "transport",
            "bind",
            "peer",
            "listen",
            "device",
            "baud",
            "period",
            "gps_period",
            "state_period",
            "timeout",
            "on_timeout",
            "channels",
            "site",
            "heartbeat_timeout",
            "record",
            "mode",
        ],
        w,
    )?;
    let addr = |k: &str, eg: &str| -> R<String> {
        Ok(str_opt(m, k, w)?.ok_or(format!("mavlink: give {k}, e.g. {k}: \"{eg}\""))?)
    };
    let mut baud = None;
    let peer = match str_opt(m, "transport", w)?.as_deref() {
        None | Some("udp") => MavPeer::Udp {
            bind: str_opt(m, "bind", w)?.unwrap_or_else(|| "127.0.0.1:0".into()),
            peer: addr("peer", "127.0.0.1:14560")?,
        },
        Some("tcp") => MavPeer::TcpClient(addr("peer", "127.0.0.1:5760")?),
        Some("tcp_server") => MavPeer::TcpServer(addr("listen", "127.0.0.1:4560")?),
        Some("serial") => {
            let b = num_opt(m, "baud", w)?.unwrap_or(921_600.0);
            if !(1200.0..=20_000_000.0).contains(&b) {
                return fail("mavlink: baud must be between 1200 and 20000000");
            }
            baud = Some(b as u32);
            MavPeer::Serial {
                device: addr("device", "/dev/ttyACM0")?,
                baud: b as u32,
            }
        }
        Some(o) => {
            return fail(format!(
                "mavlink: transport must be \"udp\", \"tcp\", \"tcp_server\" or \"serial\", got \"{o}\""
            ))
        }
    };
    let period = num_opt(m, "period", w)?.unwrap_or(0.01);
    let gps_period = num_opt(m, "gps_period", w)?.unwrap_or(0.1);
    let state_period = num_opt(m, "state_period", w)?.unwrap_or(period);
    let timeout = num_opt(m, "timeout", w)?.unwrap_or(0.2);
    for (k, v) in [
        ("period", period),
        ("gps_period", gps_period),
        ("state_period", state_period),
    ] {
        if !(v.is_finite() && v > 0.0 && v <= 10.0) {
            return fail(format!("mavlink: {k} must be between 0 and 10 s, got {v}"));
        }
    }
    if !(timeout > 0.0 && timeout <= 60.0) {
        return fail("mavlink: timeout must be between 0 and 60 s");
    }
    let on_timeout = super::api_link::timeout_policy(m, w)?;
    let names: Vec<String> = s.ac.controls().iter().map(|c| c.name.to_string()).collect();
    let index = |name: &str| -> R<usize> {
        names.iter().position(|n| n == name).map_or_else(
            || {
                fail(format!(
                    "mavlink channels: unknown control `{name}`; the controls are: {}",
                    names.join(", ")
                ))
            },
            Ok,
        )
    };
    let channels = match m.get("channels") {
        None => {
            // Positive roll, pitch and yaw controls roll right, pitch up and yaw right; the
            // Beaver's positive deflections do the opposite. ±1 is ±15°.
            let full = 15f64.to_radians();
            let mut v = vec![];
            use dasmat_core::model::ControlRole;
            let controls = s.ac.controls();
            for (role, ch) in [(ControlRole::Roll, 0), (ControlRole::Pitch, 1), (ControlRole::Yaw, 2)] {
                if let Some(i) = controls.iter().position(|c| c.role == role) {
                    v.push(Channel {
                        control: i,
                        channel: ch,
                        scale: -full,
                    });
                }
            }
            v
        }
        Some(c) => {
            let cm = c
                .read_lock::<Map>()
                .ok_or("mavlink: channels must be a map: #{ deltae: #{ channel: 1, scale: -0.26 }, … }")?
                .clone();
            let mut v = vec![];
            for (name, spec) in cm {
                let sm = spec
                    .read_lock::<Map>()
                    .ok_or(format!("mavlink channels.{name} must be a map #{{ channel, scale }}"))?
                    .clone();
                only_keys(&sm, &["channel", "scale"], "mavlink channel")?;
                let ch = num_opt(&sm, "channel", w)?.ok_or(format!("mavlink channels.{name} needs channel"))?;
                if !(0.0..=15.0).contains(&ch) || ch.fract() != 0.0 {
                    return fail(format!("mavlink channels.{name}: channel must be 0..15, got {ch}"));
                }
                let scale = num_opt(&sm, "scale", w)?.ok_or(format!("mavlink channels.{name} needs scale"))?;
                if !scale.is_finite() {
                    return fail(format!("mavlink channels.{name}: scale must be finite"));
                }
                v.push(Channel {
                    control: index(&name)?,
                    channel: ch as usize,
                    scale,
                });
            }
            v
        }
    };
    let site = match m.get("site") {
        Some(x) => site(x, "mavlink site")?,
        None => Site::default(),
    };
    let pacing = super::api_link::pacing(m, w)?;
    let heartbeat_timeout = num_opt(m, "heartbeat_timeout", w)?.unwrap_or(10.0);
    if !(heartbeat_timeout > 0.0 && heartbeat_timeout <= 600.0) {
        return fail("mavlink: heartbeat_timeout must be between 0 and 600 s");
    }
    let options = MavlinkOptions {
        period,
        gps_period,
        state_period,
        timeout: Duration::from_secs_f64(timeout),
        on_timeout,
        pacing,
        freewheel: Duration::from_secs_f64(heartbeat_timeout),
        channels,
        site,
    };
    if let Some(b) = baud {
        // 8N1: ten bits a byte.
        let capacity = b as f64 / 10.0;
        let need = uplink_bytes_per_s(&options);
        if need > capacity {
            return fail(format!(
                "mavlink: at {b} baud the line carries {capacity:.0} B/s, but HIL_SENSOR every {period} s, HIL_GPS every {gps_period} s and HIL_STATE_QUATERNION every {state_period} s need {need:.0} B/s: lower the rates or raise the baud rate"
            ));
        }
    }
    Ok(MavlinkSpec {
        peer,
        options,
        heartbeat_timeout,
        record: str_opt(m, "record", w)?,
    })
}

/// A site from a script's `#{ lat, lon, mag_ned }` (degrees, gauss; each optional, defaults
/// from [`Site::default`]).
pub fn site(x: &rhai::Dynamic, what: &str) -> R<Site> {
    let mut site = Site::default();
    let sm = x
        .read_lock::<Map>()
        .ok_or(format!("{what} must be a map #{{ lat, lon, mag_ned }}"))?
        .clone();
    only_keys(&sm, &["lat", "lon", "mag_ned"], what)?;
    if let Some(lat) = num_opt(&sm, "lat", what)? {
        if !(-89.0..=89.0).contains(&lat) {
            return fail(format!("{what}: lat must be within ±89°, got {lat}"));
        }
        site.lat = lat.to_radians();
    }
    if let Some(lon) = num_opt(&sm, "lon", what)? {
        if !(-180.0..=180.0).contains(&lon) {
            return fail(format!("{what}: lon must be within ±180°, got {lon}"));
        }
        site.lon = lon.to_radians();
    }
    if let Some(v) = sm.get("mag_ned") {
        let v = numbers(v, &format!("{what}: mag_ned"))?;
        if v.len() != 3 {
            return fail(format!("{what}: mag_ned is [north, east, down] in gauss"));
        }
        site.mag_ned = [v[0], v[1], v[2]];
    }
    Ok(site)
}

/// A run with the MAVLink flight computer as the controller.
pub fn run_mavlink<A: Model<N, M>, const N: usize, const M: usize>(
    ctx: &super::Context,
    ac: &A,
    spec: &SimSpec,
    sim: &SimH,
    mav: &MavlinkSpec,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<(Recording, LinkStats), String> {
    crate::hil::driver::alone(spec, "mavlink")?;
    let patience = Duration::from_secs_f64(mav.heartbeat_timeout);
    let transport: Box<dyn Transport> = match &mav.peer {
        MavPeer::Udp { bind, peer } => Box::new(Udp::new(bind, peer)?),
        MavPeer::TcpClient(a) => Box::new(Tcp::connect(a, patience)?),
        MavPeer::TcpServer(a) => Box::new(Tcp::accept(a, patience)?),
        MavPeer::Serial { device, baud } => Box::new(Serial::new(device, *baud)?),
    };
    let recorder = super::api_link::recorder(ctx, ac, spec, sim, mav.options.period, mav.record.as_deref())?;
    let mut c = MavlinkController::new(transport, mav.options.clone(), M, recorder);
    Ok(fly(ac, spec, &mut c, patience, progress)?)
}

/// Registers the MAVLink API.
pub fn register(e: &mut Engine) {
    e.register_fn("mavlink", |s: &mut SimH, m: Map| -> R<()> {
        let spec = mavlink_spec(s, &m)?;
        s.close_loop(super::closer::LoopCloser::Mavlink(Box::new(spec)))
    });
}
