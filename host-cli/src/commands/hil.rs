//! `dasmat hil PEER`: the standard flight-computer-in-the-loop flight without writing a script.
//! It runs the scenario of `scripts/hil_udp_sil.rhai` (built in): the Beaver trimmed at 45 m/s,
//! 1828.8 m, flown for 140 s by the flight computer at PEER, which holds altitude and heading
//! and captures +50 m and a 30° heading commanded at 40 s; every frame recorded for
//! `dasmat replay`. For anything else, copy the script and change it.
//!
//! `--protocol ardupilot-json` flies `scripts/hil_ardupilot.rhai` (built in) instead: ArduPilot
//! over its JSON SITL interface, PEER being where the simulator listens for ArduPilot's servo
//! packets (127.0.0.1:9002 for `--model JSON:127.0.0.1`).

use super::run::{context, report_written};
use rhai::Map;
use std::path::PathBuf;

/// The scenario.
const SCENARIO: &str = include_str!("../../../scripts/hil_udp_sil.rhai");
/// The ArduPilot JSON SITL scenario.
const ARDUPILOT: &str = include_str!("../../../scripts/hil_ardupilot.rhai");

/// The flight computer's protocol.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Protocol {
    /// The project's own link (`docs/link-protocol.md`).
    Link,
    /// ArduPilot's JSON SITL interface (servo packets in, JSON state out, over UDP).
    ArdupilotJson,
}

/// Flags of `dasmat hil`.
#[derive(clap::Args)]
pub struct Args {
    /// The flight computer: a UDP address (host:port), tcp:host:port, or a serial device
    /// (/dev/ttyUSB0, /dev/pts/N, COM4) at 921600 baud; with `--protocol ardupilot-json`, the
    /// address the simulator listens on (default 127.0.0.1:9002).
    peer: Option<String>,
    /// The flight computer's protocol.
    #[arg(long, value_enum, default_value_t = Protocol::Link)]
    protocol: Protocol,
    /// ArduPilot JSON: the flight's length (s).
    #[arg(long, default_value_t = 60.0)]
    seconds: f64,
    /// ArduPilot JSON: ArduPilot's frame rate (its SIM_RATE_HZ).
    #[arg(long, default_value_t = 400)]
    rate_hz: u32,
    /// Longest wait for each answer (s); the last command is held when it does not come.
    #[arg(long, default_value_t = 0.2)]
    timeout: f64,
    /// Pace the samples by the wall clock instead of lockstep.
    #[arg(long)]
    realtime: bool,
    /// Fault injection: drop every Nth sensor frame.
    #[arg(long, value_name = "N")]
    drop_every: Option<u64>,
    /// Fault injection: corrupt every Mth sensor frame.
    #[arg(long, value_name = "M")]
    corrupt_every: Option<u64>,
    /// Stop when the flight computer restarts (default: resynchronise and go on).
    #[arg(long)]
    stop_on_restart: bool,
    /// ArduPilot JSON: how long ArduPilot's address must have been silent before a restart
    /// from a new address (its frame counter starting again) is taken (s; default 1; 0: at
    /// once, on a trusted network only). Packets from others meanwhile are refused and counted.
    #[arg(long, value_name = "S")]
    restart_silence: Option<f64>,
    /// Constant wind: SPEED@FROM_DEG (m/s, degrees), e.g. 8@270.
    #[arg(long, value_name = "SPEED@FROM_DEG")]
    wind: Option<String>,
    /// Dryden turbulence: light, moderate or severe, optionally :SEED.
    #[arg(long, value_name = "SEVERITY[:SEED]")]
    turbulence: Option<String>,
    /// Folder for the trajectory (hil_udp.csv, .png) and the recording (hil_udp.hil).
    #[arg(long, value_name = "DIR", default_value = "out/hil")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

/// Flies the scenario.
pub fn run(a: &Args) -> Result<(), String> {
    if !(a.timeout.is_finite() && a.timeout > 0.0) {
        return Err(format!("--timeout must be positive, got {}", a.timeout));
    }
    if a.protocol == Protocol::ArdupilotJson {
        return ardupilot(a);
    }
    if a.restart_silence.is_some() {
        return Err(
            "--restart-silence is for --protocol ardupilot-json (the project's link tells a restart by its session id)"
                .into(),
        );
    }
    let peer = a
        .peer
        .clone()
        .ok_or("give the flight computer's address (host:port, tcp:host:port or a serial device)")?;
    let mut o = Map::new();
    o.insert("peer".into(), peer.into());
    o.insert("timeout".into(), a.timeout.into());
    o.insert("mode".into(), mode(a).into());
    o.insert("on_restart".into(), on_restart(a).into());
    if let Some(n) = a.drop_every {
        o.insert("drop_every".into(), whole(n, "--drop-every")?.into());
    }
    if let Some(n) = a.corrupt_every {
        o.insert("corrupt_every".into(), whole(n, "--corrupt-every")?.into());
    }
    fly(a, SCENARIO, "hil_udp_sil.rhai (built in)", o)
}

/// ArduPilot over its JSON SITL interface.
fn ardupilot(a: &Args) -> Result<(), String> {
    if a.drop_every.is_some() || a.corrupt_every.is_some() {
        return Err(
            "--drop-every and --corrupt-every are the project link's fault injection; ArduPilot's JSON interface has no such faults here"
                .into(),
        );
    }
    if !(a.seconds.is_finite() && a.seconds > 0.0) {
        return Err(format!("--seconds must be positive, got {}", a.seconds));
    }
    let mut o = Map::new();
    o.insert(
        "bind".into(),
        a.peer.clone().unwrap_or_else(|| "127.0.0.1:9002".into()).into(),
    );
    o.insert("seconds".into(), a.seconds.into());
    o.insert("rate".into(), rhai::Dynamic::from(f64::from(a.rate_hz)));
    o.insert("timeout".into(), a.timeout.into());
    o.insert("mode".into(), mode(a).into());
    o.insert("on_restart".into(), on_restart(a).into());
    if let Some(s) = a.restart_silence {
        if !(s.is_finite() && (0.0..=3600.0).contains(&s)) {
            return Err(format!("--restart-silence must be 0 to 3600 s, got {s}"));
        }
        o.insert("restart_silence".into(), s.into());
    }
    fly(a, ARDUPILOT, "hil_ardupilot.rhai (built in)", o)
}

fn mode(a: &Args) -> &'static str {
    if a.realtime {
        "realtime"
    } else {
        "lockstep"
    }
}

fn on_restart(a: &Args) -> &'static str {
    if a.stop_on_restart {
        "stop"
    } else {
        "resync"
    }
}

/// A count as the script's integer.
fn whole(n: u64, flag: &str) -> Result<i64, String> {
    i64::try_from(n).map_err(|_| format!("{flag} {n}: give at most {}", i64::MAX))
}

/// Runs the built-in `source` with the flags as its typed `OPTIONS`.
fn fly(a: &Args, source: &str, name: &str, options: Map) -> Result<(), String> {
    let ctx = context(
        a.out.clone(),
        a.out.clone(),
        None,
        a.quiet,
        crate::script::limits::OPERATIONS,
        a.wind.as_deref(),
        a.turbulence.as_deref(),
    )?;
    let result = crate::script::run_source_with(source, name, ctx.clone(), &[], Some(options));
    report_written(&ctx);
    result?;
    Ok(())
}
