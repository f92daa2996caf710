//! Flight computer in the loop from scripts: `sim.link(...)` (how to reach the flight computer,
//! its timing, policies and scenario commands), the run with the link as the controller, and
//! the link's report.

use super::closer::link::{LinkSpec, Peer};
use super::convert::{choice, fail, num_opt, only_keys, str_opt, R};
use super::sim_handle::{ResultsH, SimH};
use super::Context;
use crate::hil::RestartPolicy;
use crate::model::Model;
use crate::sim::record::Recording;
use crate::sim::SimSpec;
use rhai::{Array, Engine, Map};

/// The session recorder for `file`, if any: the run's header (aircraft, initial state, trim,
/// step, control `period`, wind field, turbulence, recorded columns) first.
pub fn recorder<A: Model<N, M>, const N: usize, const M: usize>(
    ctx: &Context,
    ac: &A,
    spec: &SimSpec,
    sim: &SimH,
    period: f64,
    file: Option<&str>,
) -> Result<Option<crate::hil::record::Recorder>, String> {
    use crate::hil::record::{Recorder, RunHeader};
    let Some(f) = file else { return Ok(None) };
    let header = RunHeader {
        aircraft: ac.name().into(),
        x0: spec.x0.clone(),
        u0: spec.u0.clone(),
        dt: spec.dt,
        period,
        wind: None,
        wind_field: Some(spec.wind),
        turbulence: spec.turbulence,
        record: sim.record.clone(),
        record_dt: sim.record_dt.max(spec.dt),
    };
    ctx.write_file(f, |p| Recorder::create(p, &header)).map(Some)
}

/// A run with the flight computer on the link as the controller.
pub fn run_link<A: Model<N, M>, const N: usize, const M: usize>(
    ctx: &Context,
    ac: &A,
    spec: &SimSpec,
    sim: &SimH,
    link: &LinkSpec,
    progress: &(dyn Fn(f64) + Sync),
    bar: &indicatif::ProgressBar,
) -> Result<(Recording, crate::hil::LinkStats), String> {
    use crate::hil::transport::{Serial, Tcp, Transport, Udp};
    use crate::hil::LinkController;
    crate::hil::driver::alone(spec, "link")?;
    let recorder = recorder(ctx, ac, spec, sim, link.options.period, link.record.as_deref())?;
    let patience = std::time::Duration::from_secs_f64(link.handshake_timeout);
    let transport: Box<dyn Transport> = match &link.peer {
        Peer::Udp { bind, peer } => Box::new(Udp::new(bind, peer)?),
        Peer::Serial { device, baud } => Box::new(Serial::new(device, *baud)?),
        Peer::Tcp { addr } => Box::new(Tcp::connect(addr, patience)?),
        Peer::Internal => Box::new(crate::hil::internal::Internal::new(link.options.period)),
    };
    let commands = link
        .commands
        .iter()
        .map(|c| super::api_nav::chart_command(ac.nav(), c))
        .collect::<Result<Vec<_>, String>>()?;
    let theta = spec.x0.get(7).copied().unwrap_or(0.0);
    let limits = ac.controls().iter().map(|c| (c.min, c.max)).collect();
    let mut lc = LinkController::new(transport, link.options, spec.u0.clone(), theta, commands, recorder)
        .with_limits(limits)
        .with_nav_noise(
            link.nav_noise
                .map(|(s, l, g)| dasmat_core::nav::ReceiverNoise::new(s, l, g)),
        );
    // Live statistics, once a second, on the progress bar.
    let bar = bar.clone();
    lc.live = Some(Box::new(move |s: &crate::hil::LinkStats| bar.set_message(s.live())));
    Ok(crate::hil::driver::fly(ac, spec, &mut lc, patience, progress)?)
}

/// `on_timeout`: "hold" (default) or "abort".
pub fn timeout_policy(m: &Map, what: &str) -> R<crate::hil::TimeoutPolicy> {
    use crate::hil::TimeoutPolicy;
    choice(
        m,
        "on_timeout",
        what,
        &[("hold", TimeoutPolicy::Hold), ("abort", TimeoutPolicy::Abort)],
    )
}

/// `on_restart`: "resync" (default: carry on with the restarted flight computer) or "stop".
pub fn restart_policy(m: &Map, what: &str) -> R<RestartPolicy> {
    choice(
        m,
        "on_restart",
        what,
        &[("resync", RestartPolicy::Resync), ("stop", RestartPolicy::Stop)],
    )
}

/// `mode`: "lockstep" (default) or "realtime".
pub fn pacing(m: &Map, what: &str) -> R<crate::hil::Pacing> {
    use crate::hil::Pacing;
    choice(
        m,
        "mode",
        what,
        &[("lockstep", Pacing::Lockstep), ("realtime", Pacing::RealTime)],
    )
}

/// A sensor frame's length on the wire (COBS and delimiter included).
pub fn sensor_wire_bytes() -> usize {
    use dasmat_core::link::{encode, Header, Message, MAX_WIRE};
    let mut buf = [0u8; MAX_WIRE];
    encode(&Header::default(), &Message::Sensor(Default::default()), &mut buf).unwrap_or(MAX_WIRE)
}

fn link_spec(m: &Map) -> R<LinkSpec> {
    use crate::hil::{Faults, LinkOptions, Scheduled};
    use dasmat_core::fc::session::command;
    use dasmat_core::link::Command;
    let w = "link";
    only_keys(
        m,
        &[
            "transport",
            "bind",
            "peer",
            "device",
            "baud",
            "period",
            "timeout",
            "on_timeout",
            "on_restart",
            "mode",
            "faults",
            "record",
            "commands",
            "handshake_timeout",
            "nav_noise",
        ],
        w,
    )?;
    let address = || -> R<String> {
        Ok(str_opt(m, "peer", w)?.ok_or("link: give the flight computer's address, e.g. peer: \"127.0.0.1:9001\"")?)
    };
    let peer = match str_opt(m, "transport", w)?.as_deref() {
        None | Some("udp") => Peer::Udp {
            bind: str_opt(m, "bind", w)?.unwrap_or_else(|| "127.0.0.1:0".into()),
            peer: address()?,
        },
        Some("tcp") => Peer::Tcp { addr: address()? },
        Some("internal") => Peer::Internal,
        Some("serial") => {
            let baud = num_opt(m, "baud", w)?.unwrap_or(921_600.0);
            if !(1.0..=20_000_000.0).contains(&baud) {
                return fail("link: baud must be between 1 and 20000000");
            }
            Peer::Serial {
                device: str_opt(m, "device", w)?
                    .ok_or("link: give the serial device, e.g. device: \"/dev/ttyUSB0\"")?,
                baud: baud as u32,
            }
        }
        Some(o) => {
            return fail(format!(
                "link: transport must be \"udp\", \"tcp\", \"serial\" or \"internal\", got \"{o}\""
            ))
        }
    };
    let period = num_opt(m, "period", w)?.unwrap_or(0.02);
    let timeout = num_opt(m, "timeout", w)?.unwrap_or(0.2);
    if !(period > 0.0 && timeout > 0.0 && timeout <= 60.0) {
        return fail("link: period must be positive and timeout between 0 and 60 s");
    }
    let on_timeout = timeout_policy(m, w)?;
    let on_restart = restart_policy(m, w)?;
    let pacing = pacing(m, w)?;
    let mut faults = Faults::default();
    if let Some(f) = m.get("faults") {
        let f = f
            .read_lock::<Map>()
            .ok_or("link: faults must be a map #{ drop_every: N, corrupt_every: M }")?
            .clone();
        only_keys(&f, &["drop_every", "corrupt_every"], "link faults")?;
        let every = |k: &str| -> R<u64> {
            match num_opt(&f, k, "link faults")? {
                None => Ok(0),
                Some(v) if v >= 0.0 && v.fract() == 0.0 && v < 1e15 => Ok(v as u64),
                Some(v) => fail(format!(
                    "link faults: {k} must be a whole number ≥ 0 (0: never), got {v}"
                )),
            }
        };
        faults = Faults {
            drop_every: every("drop_every")?,
            corrupt_every: every("corrupt_every")?,
        };
    }
    if let Peer::Serial { baud, .. } = &peer {
        // Budget the line before starting: a sensor frame every period and a status frame a
        // second, at ten bits a byte (8N1).
        let frame = sensor_wire_bytes() as f64;
        let need = frame / period + 40.0;
        let capacity = *baud as f64 / 10.0;
        if need > capacity {
            return fail(format!(
                "link: at {baud} baud the line carries {capacity:.0} B/s, but a {frame:.0}-byte sensor frame every {period} s needs {need:.0} B/s: lengthen the period or raise the baud rate"
            ));
        }
    }
    let options = LinkOptions {
        period,
        timeout: std::time::Duration::from_secs_f64(timeout),
        on_timeout,
        on_restart,
        pacing,
        faults,
    };
    let mut commands = vec![];
    if let Some(c) = m.get("commands") {
        let arr = c
            .read_lock::<Array>()
            .ok_or("link: commands must be an array of #{ t, kind, value } maps")?
            .clone();
        for (i, e) in arr.iter().enumerate() {
            let cm = e
                .read_lock::<Map>()
                .ok_or(format!("link: commands[{i}] must be a map"))?
                .clone();
            only_keys(&cm, &["t", "kind", "value", "decision_height"], "link command")?;
            let t = num_opt(&cm, "t", w)?.ok_or(format!("link: commands[{i}] needs t"))?;
            let kind = match str_opt(&cm, "kind", w)?.as_deref() {
                Some("altitude") => command::ALTITUDE_SELECT,
                Some("heading") => command::HEADING_SELECT,
                Some("altitude_hold") => command::ALTITUDE_HOLD,
                Some("heading_hold") => command::HEADING_HOLD,
                Some("pitch") => command::PITCH_HOLD,
                Some("roll") => command::ROLL_HOLD,
                Some("approach") => command::APPROACH,
                Some("vor_nav") => command::VOR_NAV,
                o => {
                    return fail(format!(
                    "link: commands[{i}].kind {o:?}: use altitude, heading, altitude_hold, heading_hold, pitch, roll, approach or vor_nav"
                ))
                }
            };
            let value = num_opt(&cm, "value", w)?.unwrap_or(0.0) as f32;
            // The approach's chart comes from the tuned runway when the run starts; its
            // decision height (m above the threshold, default 200 ft) travels in values[4].
            let mut values = [0.0f32; dasmat_core::link::MAX_ACTUATORS];
            let mut count = 0;
            if kind == command::APPROACH {
                let dh = num_opt(&cm, "decision_height", w)?.unwrap_or(super::api_nav::DEFAULT_DECISION_HEIGHT_M);
                if !(0.0..=1000.0).contains(&dh) {
                    return fail(format!("link: commands[{i}].decision_height must be 0 to 1000 m"));
                }
                values[4] = dh as f32;
                count = 6;
            }
            commands.push(Scheduled {
                t,
                command: Command {
                    kind,
                    value,
                    count,
                    values,
                },
            });
        }
    }
    commands.sort_by(|a, b| a.t.total_cmp(&b.t));
    Ok(LinkSpec {
        peer,
        options,
        record: str_opt(m, "record", w)?,
        commands,
        handshake_timeout: num_opt(m, "handshake_timeout", w)?.unwrap_or(10.0).max(0.1),
        nav_noise: match m.get("nav_noise") {
            None => None,
            Some(v) => {
                let nm = v
                    .read_lock::<Map>()
                    .ok_or("link: nav_noise must be #{ seed, loc_ddm, gs_ddm } (standard deviations, DDM)")?
                    .clone();
                only_keys(&nm, &["seed", "loc_ddm", "gs_ddm"], "link.nav_noise")?;
                let seed = num_opt(&nm, "seed", w)?.unwrap_or(1.0);
                let (l, g) = (
                    num_opt(&nm, "loc_ddm", w)?.unwrap_or(0.0),
                    num_opt(&nm, "gs_ddm", w)?.unwrap_or(0.0),
                );
                if !(0.0..=0.05).contains(&l) || !(0.0..=0.05).contains(&g) || seed.is_nan() || seed < 0.0 {
                    return fail("link: nav_noise: loc_ddm and gs_ddm are standard deviations 0 … 0.05 DDM, seed ≥ 0");
                }
                Some((seed as u64, l, g))
            }
        },
    })
}

/// Registers the link API.
/// Whether `path` names a serial device: on Unix a character device (a link to one, as socat
/// makes, included), told by what it is, not by its name; elsewhere a `COMn` name.
pub fn is_serial_device(path: &str) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        std::fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device())
    }
    #[cfg(not(unix))]
    {
        let p = path.trim_start_matches(r"\\.\");
        p.len() > 3 && p[..3].eq_ignore_ascii_case("COM") && p[3..].bytes().all(|b| b.is_ascii_digit())
    }
}

pub fn register(e: &mut Engine) {
    e.register_fn("is_serial_device", is_serial_device);
    e.register_fn("link", |s: &mut SimH, m: Map| -> R<()> {
        let spec = link_spec(&m)?;
        s.close_loop(super::closer::LoopCloser::Link(Box::new(spec)))
    });
    e.register_fn("link_modes", |r: &mut ResultsH| -> R<Array> {
        let s =
            r.1.as_ref()
                .ok_or("link_modes: this run had no flight computer on a link")?;
        Ok(s.modes.iter().map(|&(t, w)| super::api_nav::mode_map(t, w)).collect())
    });
    e.register_fn("link_report", |r: &mut ResultsH| -> String {
        r.1.as_ref().map(|s| s.report()).unwrap_or_else(|| "no link".into())
    });
    e.register_fn("link_stat", |r: &mut ResultsH, name: &str| -> R<f64> {
        let s =
            r.1.as_ref()
                .ok_or("link_stat: this run had no flight computer on a link")?;
        Ok(match name {
            "sent" => s.sent as f64,
            "received" => s.received as f64,
            "lost" => s.lost as f64,
            "late" => s.late as f64,
            "rejected" => s.rejected as f64,
            "stale" => s.stale as f64,
            "foreign" => s.foreign as f64,
            "oversize" => s.decoder.oversize as f64,
            "peer_rejected" => s.peer.map_or(f64::NAN, |p| p.rejected as f64),
            "corrupt" => s.corrupt() as f64,
            "resyncs" => s.decoder.resyncs as f64,
            "restarts" => s.restarts as f64,
            "injected_drops" => s.injected_drops as f64,
            "injected_corruptions" => s.injected_corruptions as f64,
            "peer_frames" => s.peer.map_or(f64::NAN, |p| p.frames as f64),
            "peer_corrupt" => s
                .peer
                .map_or(f64::NAN, |p| (p.crc_errors + p.cobs_errors + p.oversize + p.malformed) as f64),
            "jitter_p50" => s.jitter(0.5),
            "jitter_p99" => s.jitter(0.99),
            "jitter_max" => s.jitter(1.0),
            "overruns" => s.overruns as f64,
            "p50" => s.latency(0.5),
            "p99" => s.latency(0.99),
            "max" => s.latency(1.0),
            o => {
                return fail(format!(
                "link_stat: unknown `{o}`; use sent, received, lost, late, rejected, stale, foreign, oversize, peer_rejected, corrupt, resyncs, restarts, p50, p99, max, injected_drops, injected_corruptions, peer_frames, peer_corrupt, jitter_p50, jitter_p99, jitter_max, overruns"
            ))
            }
        })
    });
}

#[cfg(all(test, unix))]
mod tests {
    use super::is_serial_device;

    /// A serial device is told by what it is (issue 38, item 9): a character device and a link
    /// to one are; an address, a regular file and a missing path are not, whatever their names.
    #[test]
    fn a_serial_device_is_told_by_what_it_is() {
        let dir = std::env::temp_dir().join(format!("dasmat-serial-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let link = dir.join("ttyV0");
        std::os::unix::fs::symlink("/dev/null", &link).unwrap();
        let file = dir.join("ttyUSB0");
        std::fs::write(&file, "").unwrap();
        assert!(is_serial_device("/dev/null"));
        assert!(is_serial_device(link.to_str().unwrap()));
        assert!(!is_serial_device(file.to_str().unwrap()));
        assert!(!is_serial_device("127.0.0.1:9001"));
        assert!(!is_serial_device("/dev/no-such-port"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
