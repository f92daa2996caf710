//! FlightGear from scripts: `sim.flightgear(#{ peer, version, rate, realtime, site })` shows
//! the run in FlightGear as it goes (FlightGear started with
//! `--native-fdm=socket,in,RATE,,PORT,udp --fdm=null`).

use super::api_mavlink::site;
use super::convert::{fail, num_opt, only_keys, str_opt, R};
use super::sim_handle::SimH;
use crate::flightgear::sink::{FlightGearSink, Surfaces};
use crate::sim::Stream;
use crate::site::Site;
use rhai::{Engine, Map};
use std::sync::{Arc, Mutex};

fn flightgear(s: &mut SimH, m: &Map) -> R<()> {
    let w = "flightgear";
    only_keys(m, &["peer", "version", "rate", "realtime", "site"], w)?;
    let peer = str_opt(m, "peer", w)?.unwrap_or_else(|| "127.0.0.1:5502".into());
    let version = num_opt(m, "version", w)?.unwrap_or(25.0);
    if version != 24.0 && version != 25.0 {
        return fail(format!(
            "flightgear: version must be 24 (JSBSim, older FlightGear) or 25 (FlightGear 2020.3 and later), got {version}"
        ));
    }
    let rate = num_opt(m, "rate", w)?.unwrap_or(30.0);
    if !(rate.is_finite() && rate > 0.0 && rate <= 1000.0) {
        return fail(format!("flightgear: rate must be between 0 and 1000 Hz, got {rate}"));
    }
    let realtime = match m.get("realtime") {
        None => true,
        Some(v) => v
            .as_bool()
            .map_err(|_| format!("flightgear: realtime must be true or false, got {}", v.type_name()))?,
    };
    let site = match m.get("site") {
        Some(x) => site(x, "flightgear site")?,
        None => Site::default(),
    };
    // The aircraft's controls by their roles (its definition names them).
    use dasmat_core::model::ControlRole;
    let controls = s.ac.controls();
    let find = |role: ControlRole| controls.iter().position(|c| c.role == role);
    let full = |role: ControlRole| {
        find(role).map(|i| {
            let c = &controls[i];
            (i, c.min.abs().max(c.max.abs()).max(1e-9))
        })
    };
    let surfaces = Surfaces {
        elevator: full(ControlRole::Pitch),
        aileron: full(ControlRole::Roll),
        rudder: full(ControlRole::Yaw),
        flaps: find(ControlRole::Flaps).map(|i| (i, controls[i].max.max(1e-9))),
        rpm: find(ControlRole::EngineSpeed),
        // Manifold pressure is what FlightGear's net_fdm carries of the power setting.
        mp: find(ControlRole::Throttle).filter(|&i| controls[i].unit == "inHg"),
    };
    let sink = FlightGearSink::new(&peer, version as u32, site, surfaces, realtime)?;
    s.spec.stream = Some(Stream {
        period: 1.0 / rate,
        sink: Arc::new(Mutex::new(sink)),
    });
    Ok(())
}

/// Registers the FlightGear API.
pub fn register(e: &mut Engine) {
    e.register_fn("flightgear", |s: &mut SimH, m: Map| -> R<()> { flightgear(s, &m) });
}
