//! ArduPilot JSON SITL from scripts: `sim.ardupilot(...)` (where to listen, ArduPilot's frame
//! rate, timing, policies, the servo channels' mapping to controls, recording); the run then has
//! ArduPilot as its loop closer.

use super::closer::ardupilot::ArduPilotSpec;
use super::convert::{fail, num_opt, only_keys, str_opt, R};
use super::sim_handle::SimH;
use crate::ardupilot::link::{ArduPilotController, ArduPilotOptions};
use crate::ardupilot::PwmChannel;
use crate::hil::driver::fly;
use crate::hil::LinkStats;
use crate::model::Model;
use crate::sim::record::Recording;
use crate::sim::SimSpec;
use dasmat_core::model::ControlRole;
use rhai::{Engine, Map};
use std::time::Duration;

/// The default channels, as ArduPlane's default servo functions: SERVO1 aileron, SERVO2
/// elevator, SERVO3 throttle, SERVO4 rudder. A surface is at its trim value at 1500 µs; PWM above
/// that rolls right, pitches up and yaws right (the Beaver's positive deflections do the
/// opposite), 500 µs being the smaller of the distances from the trim to the control's two
/// limits. The throttle runs from its lower limit at 1000 µs to its upper at 2000 µs.
fn default_channels(s: &SimH) -> Vec<PwmChannel> {
    let controls = s.ac.controls();
    let mut v = vec![];
    for (role, channel) in [
        (ControlRole::Roll, 0),
        (ControlRole::Pitch, 1),
        (ControlRole::Throttle, 2),
        (ControlRole::Yaw, 3),
    ] {
        if let Some(i) = controls.iter().position(|c| c.role == role) {
            let c = &controls[i];
            let (at_1000, at_2000) = if role == ControlRole::Throttle {
                (c.min, c.max)
            } else {
                let u0 = s.spec.u0.get(i).copied().unwrap_or(0.0).clamp(c.min, c.max);
                let full = (u0 - c.min).min(c.max - u0);
                (u0 + full, u0 - full)
            };
            v.push(PwmChannel {
                control: i,
                channel,
                at_1000,
                at_2000,
            });
        }
    }
    v
}

fn channels(s: &SimH, m: &Map) -> R<Vec<PwmChannel>> {
    let Some(c) = m.get("channels") else {
        return Ok(default_channels(s));
    };
    let names: Vec<String> = s.ac.controls().iter().map(|c| c.name.to_string()).collect();
    let cm = c
        .read_lock::<Map>()
        .ok_or("ardupilot: channels must be a map: #{ deltae: #{ channel: 1, at_1000: 0.35, at_2000: -0.35 }, … }")?
        .clone();
    let mut v: Vec<PwmChannel> = vec![];
    for (name, spec) in cm {
        let w = format!("ardupilot channels.{name}");
        let control = names.iter().position(|n| n == name.as_str()).map_or_else(
            || {
                fail(format!(
                    "ardupilot channels: unknown control `{name}`; the controls are: {}",
                    names.join(", ")
                ))
            },
            Ok,
        )?;
        let sm = spec
            .read_lock::<Map>()
            .ok_or(format!("{w} must be a map #{{ channel, at_1000, at_2000 }}"))?
            .clone();
        only_keys(&sm, &["channel", "at_1000", "at_2000"], &w)?;
        let ch = num_opt(&sm, "channel", &w)?.ok_or(format!("{w} needs channel (0 for SERVO1 … 31)"))?;
        if !(0.0..=31.0).contains(&ch) || ch.fract() != 0.0 {
            return fail(format!("{w}: channel must be 0..31 (0 is SERVO1), got {ch}"));
        }
        let ctl = &s.ac.controls()[control];
        let (lo, hi) = (ctl.min, ctl.max);
        let at = |k: &str| -> R<f64> {
            let x = num_opt(&sm, k, &w)?.ok_or(format!("{w} needs {k} (the control's value at that PWM)"))?;
            if !(lo..=hi).contains(&x) {
                return fail(format!("{w}: {k} = {x} is outside the control's limits {lo} … {hi}"));
            }
            Ok(x)
        };
        let (at_1000, at_2000) = (at("at_1000")?, at("at_2000")?);
        if let Some(o) = v.iter().find(|o| o.channel == ch as usize) {
            return fail(format!("{w}: channel {ch} drives `{}` already", names[o.control]));
        }
        v.push(PwmChannel {
            control,
            channel: ch as usize,
            at_1000,
            at_2000,
        });
    }
    Ok(v)
}

fn ardupilot_spec(s: &SimH, m: &Map) -> R<ArduPilotSpec> {
    let w = "ardupilot";
    only_keys(
        m,
        &[
            "bind",
            "rate",
            "timeout",
            "on_timeout",
            "mode",
            "channels",
            "connect_timeout",
            "on_restart",
            "restart_silence",
            "record",
        ],
        w,
    )?;
    let rate = num_opt(m, "rate", w)?.unwrap_or(400.0);
    if !(1.0..=10_000.0).contains(&rate) || rate.fract() != 0.0 {
        return fail(format!(
            "ardupilot: rate is ArduPilot's SIM_RATE_HZ, a whole number of Hz from 1 to 10000, got {rate}"
        ));
    }
    let timeout = num_opt(m, "timeout", w)?.unwrap_or(0.2);
    if !(timeout > 0.0 && timeout <= 60.0) {
        return fail("ardupilot: timeout must be between 0 and 60 s");
    }
    let connect_timeout = num_opt(m, "connect_timeout", w)?.unwrap_or(10.0);
    if !(connect_timeout > 0.0 && connect_timeout <= 600.0) {
        return fail("ardupilot: connect_timeout must be between 0 and 600 s");
    }
    let restart_silence =
        num_opt(m, "restart_silence", w)?.unwrap_or(ArduPilotOptions::DEFAULT_RESTART_SILENCE.as_secs_f64());
    if !(0.0..=3600.0).contains(&restart_silence) {
        return fail(format!(
            "ardupilot: restart_silence (s) is how long ArduPilot's address must have been silent before a restart claimed from a new address is taken; give 0 to 3600 (0: at once, a trusted network only), got {restart_silence}"
        ));
    }
    Ok(ArduPilotSpec {
        bind: str_opt(m, "bind", w)?.unwrap_or_else(|| "127.0.0.1:9002".into()),
        options: ArduPilotOptions {
            rate_hz: rate,
            timeout: Duration::from_secs_f64(timeout),
            on_timeout: super::api_link::timeout_policy(m, w)?,
            on_restart: super::api_link::restart_policy(m, w)?,
            pacing: super::api_link::pacing(m, w)?,
            channels: channels(s, m)?,
            restart_silence: Duration::from_secs_f64(restart_silence),
        },
        connect_timeout,
        record: str_opt(m, "record", w)?,
    })
}

/// A run with ArduPilot as the loop closer.
pub fn run_ardupilot<A: Model<N, M>, const N: usize, const M: usize>(
    ctx: &super::Context,
    ac: &A,
    spec: &SimSpec,
    sim: &SimH,
    ap: &ArduPilotSpec,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<(Recording, LinkStats), String> {
    crate::hil::driver::alone(spec, "ardupilot")?;
    let period = 1.0 / ap.options.rate_hz;
    let recorder = super::api_link::recorder(ctx, ac, spec, sim, period, ap.record.as_deref())?;
    let mut c = ArduPilotController::new(&ap.bind, ap.options.clone(), spec.u0.clone(), recorder)?;
    Ok(fly(
        ac,
        spec,
        &mut c,
        Duration::from_secs_f64(ap.connect_timeout),
        progress,
    )?)
}

/// Registers the ArduPilot API.
pub fn register(e: &mut Engine) {
    e.register_fn("ardupilot", |s: &mut SimH, m: Map| -> R<()> {
        let spec = ardupilot_spec(s, &m)?;
        s.close_loop(super::closer::LoopCloser::ArduPilot(Box::new(spec)))
    });
}
