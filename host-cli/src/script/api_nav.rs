//! Radio-navigation stations from scripts: runways with their ILS, VOR and DME stations on an
//! aircraft (`ac.add_runway`, `ac.add_vor`, `ac.add_dme`, `ac.tune`, `ac.set_ils_bends`,
//! `ac.clear_nav`), and the approach commands' chart data taken from the tuned stations.

use super::api_aircraft::AircraftH;
use super::convert::{fail, field, num_opt, numbers, only_keys, R};
use crate::hil::Scheduled;
use crate::site::{flat_position, Site};
use dasmat_core::fc::modes::ModeWord;
use dasmat_core::fc::session::command;
use dasmat_core::math::Vec3;
use dasmat_core::nav::{Bends, Dme, NavAids, Runway, Vor, MAX_STATIONS};
use rhai::{Dynamic, Engine, Map};

/// Default decision height (m above the threshold): 200 ft.
pub const DEFAULT_DECISION_HEIGHT_M: f64 = 60.96;

/// A station's horizontal position (north, east, m): `position: [n, e]`, or
/// `lat_lon: [deg, deg]` (WGS-84) relative to the simulation's site (`site: #{ lat, lon }`,
/// degrees; default Delft, the site of the MAVLink and FlightGear outputs).
fn horizontal(m: &Map, key: &str, what: &str, elevation: f64) -> R<(f64, f64)> {
    match (field(m, key), field(m, "lat_lon")) {
        (Some(p), None) => match numbers(p, &format!("{what}.{key}"))?[..] {
            [n, e] => Ok((n, e)),
            _ => fail(format!("{what}.{key} must be [north, east] (m)")),
        },
        (None, Some(ll)) => {
            let [lat, lon] = numbers(ll, &format!("{what}.lat_lon"))?[..] else {
                return fail(format!("{what}.lat_lon must be [latitude, longitude] (degrees)"));
            };
            if !(lat.abs() <= 90.0 && lon.abs() <= 180.0) {
                return fail(format!("{what}.lat_lon: latitude within ±90°, longitude within ±180°"));
            }
            let mut site = Site::default();
            if let Some(s) = field(m, "site") {
                let sm = s
                    .read_lock::<Map>()
                    .ok_or(format!("{what}.site must be #{{ lat, lon }} (degrees)"))?
                    .clone();
                site.lat = num_opt(&sm, "lat", what)?.unwrap_or(site.lat.to_degrees()).to_radians();
                site.lon = num_opt(&sm, "lon", what)?.unwrap_or(site.lon.to_degrees()).to_radians();
            }
            Ok(flat_position(&site, lat.to_radians(), lon.to_radians(), elevation))
        }
        (Some(_), Some(_)) => fail(format!("{what}: give {key} or lat_lon, not both")),
        (None, None) => fail(format!("{what} needs {key}: [north, east] (m) or lat_lon: [deg, deg]")),
    }
}

fn point3(m: &Map, key: &str, what: &str) -> R<Option<Vec3<f64>>> {
    match field(m, key) {
        None => Ok(None),
        Some(p) => match numbers(p, &format!("{what}.{key}"))?[..] {
            [n, e, h] => Ok(Some(Vec3::new(n, e, h))),
            _ => fail(format!("{what}.{key} must be [north, east, elevation] (m)")),
        },
    }
}

fn slot<T>(list: &[Option<T>], what: &str) -> R<usize> {
    list.iter()
        .position(|s| s.is_none())
        .ok_or_else(|| format!("{what}: at most {MAX_STATIONS} of them; ac.clear_nav() removes all stations").into())
}

fn add_runway(nav: &mut NavAids<f64>, m: &Map) -> R<i64> {
    let w = "add_runway";
    only_keys(
        m,
        &[
            "threshold",
            "lat_lon",
            "site",
            "elevation",
            "heading",
            "glide_path",
            "length",
            "localizer",
            "glideslope",
            "tune",
        ],
        w,
    )?;
    let elevation = num_opt(m, "elevation", w)?.unwrap_or(0.0);
    let (n, e) = horizontal(m, "threshold", w, elevation)?;
    let heading = num_opt(m, "heading", w)?.ok_or("add_runway needs heading (true, rad, 0 … 2π)")?;
    let gp = num_opt(m, "glide_path", w)?.unwrap_or(3f64.to_radians());
    let length = num_opt(m, "length", w)?.unwrap_or(1000.0);
    let mut rw = Runway::new(Vec3::new(n, e, elevation), heading, gp, length).map_err(|e| format!("{w}: {e}"))?;
    let (loc, gs) = (point3(m, "localizer", w)?, point3(m, "glideslope", w)?);
    if loc.is_some() || gs.is_some() {
        rw = rw
            .with_antennas(loc.unwrap_or(rw.localizer), gs.unwrap_or(rw.glideslope))
            .map_err(|e| format!("{w}: {e}"))?;
    }
    let i = slot(&nav.runways, "add_runway")?;
    nav.runways[i] = Some(rw);
    if tune(m, w)? {
        nav.tuned_ils = Some(i);
    }
    Ok(i as i64)
}

fn tune(m: &Map, w: &str) -> R<bool> {
    match field(m, "tune") {
        None => Ok(true),
        Some(v) => v
            .as_bool()
            .map_err(|_| format!("{w}.tune must be true or false").into()),
    }
}

fn add_vor(nav: &mut NavAids<f64>, m: &Map) -> R<i64> {
    let w = "add_vor";
    only_keys(
        m,
        &[
            "position",
            "lat_lon",
            "site",
            "elevation",
            "declination",
            "range",
            "dme",
            "course",
            "tune",
        ],
        w,
    )?;
    let elevation = num_opt(m, "elevation", w)?.unwrap_or(0.0);
    let (n, e) = horizontal(m, "position", w, elevation)?;
    let range = num_opt(m, "range", w)?.unwrap_or(dasmat_core::nav::dme::DEFAULT_RANGE_M);
    let pos = Vec3::new(n, e, elevation);
    let v = Vor::new(pos, num_opt(m, "declination", w)?.unwrap_or(0.0), range).map_err(|e| format!("{w}: {e}"))?;
    let course = num_opt(m, "course", w)?.unwrap_or(0.0);
    if !(0.0..=std::f64::consts::TAU).contains(&course) {
        return fail(format!("{w}.course (magnetic, rad) must be between 0 and 2π"));
    }
    let with_dme = match field(m, "dme") {
        None => true,
        Some(d) => d.as_bool().map_err(|_| format!("{w}.dme must be true or false"))?,
    };
    let i = slot(&nav.vors, w)?;
    let di = if with_dme {
        Some(slot(&nav.dmes, "add_vor (its DME)")?)
    } else {
        None
    };
    nav.vors[i] = Some(v);
    let t = tune(m, w)?;
    if let Some(d) = di {
        nav.dmes[d] = Some(Dme::new(pos, range).map_err(|e| format!("{w}: {e}"))?);
        if t {
            nav.tuned_dme = Some(d);
        }
    }
    if t {
        nav.tuned_vor = Some(i);
        nav.vor_course = course;
    }
    Ok(i as i64)
}

fn add_dme(nav: &mut NavAids<f64>, m: &Map) -> R<i64> {
    let w = "add_dme";
    only_keys(m, &["position", "lat_lon", "site", "elevation", "range", "tune"], w)?;
    let elevation = num_opt(m, "elevation", w)?.unwrap_or(0.0);
    let (n, e) = horizontal(m, "position", w, elevation)?;
    let range = num_opt(m, "range", w)?.unwrap_or(dasmat_core::nav::dme::DEFAULT_RANGE_M);
    let d = Dme::new(Vec3::new(n, e, elevation), range).map_err(|e| format!("{w}: {e}"))?;
    let i = slot(&nav.dmes, w)?;
    nav.dmes[i] = Some(d);
    if tune(m, w)? {
        nav.tuned_dme = Some(i);
    }
    Ok(i as i64)
}

fn tune_map(nav: &mut NavAids<f64>, m: &Map) -> R<()> {
    let w = "tune";
    only_keys(m, &["ils", "vor", "dme", "vor_course"], w)?;
    fn pick<T>(list: &[Option<T>], m: &Map, key: &str) -> R<Option<Option<usize>>> {
        match num_opt(m, key, "tune")? {
            None => Ok(None),
            Some(v) if v < 0.0 => Ok(Some(None)),
            Some(v) => {
                let i = v as usize;
                if v.fract() != 0.0 || list.get(i).is_none_or(|s| s.is_none()) {
                    return fail(format!(
                        "tune.{key}: no station {v}; use the index add_* returned, or -1 for none"
                    ));
                }
                Ok(Some(Some(i)))
            }
        }
    }
    if let Some(i) = pick(&nav.runways, m, "ils")? {
        nav.tuned_ils = i;
    }
    if let Some(i) = pick(&nav.vors, m, "vor")? {
        nav.tuned_vor = i;
    }
    if let Some(i) = pick(&nav.dmes, m, "dme")? {
        nav.tuned_dme = i;
    }
    if let Some(c) = num_opt(m, "vor_course", w)? {
        if !(0.0..=std::f64::consts::TAU).contains(&c) {
            return fail("tune.vor_course (magnetic, rad) must be between 0 and 2π");
        }
        nav.vor_course = c;
    }
    Ok(())
}

/// A scheduled command with its chart data filled in from the tuned stations: the approach
/// (APILOT2) from the tuned runway and DME, VOR-NAV (APILOT3) from the tuned VOR; an error
/// when nothing is tuned.
pub fn chart_command(nav: &NavAids<f64>, s: &Scheduled) -> Result<Scheduled, String> {
    let mut s = *s;
    let c = &mut s.command;
    match c.kind {
        command::APPROACH => {
            let rw = nav.runway().ok_or(format!(
                "link: the approach commanded at t = {} s has no ILS tuned: add a runway first (ac.add_runway(#{{ threshold, heading, … }}) tunes it)",
                s.t
            ))?;
            let (sn, cs) = rw.heading.sin_cos();
            let dme = nav.dme().map(|d| d.position);
            let along = |p: Vec3<f64>| match dme {
                Some(d) => (p.x - d.x) * cs + (p.y - d.y) * sn,
                None => 0.0,
            };
            let dh = c.values[4];
            c.value = rw.heading as f32;
            c.values[..6].copy_from_slice(&[
                rw.course_half_width as f32,
                along(rw.localizer) as f32,
                rw.glide_path as f32,
                rw.threshold.z as f32,
                dh,
                along(rw.glideslope) as f32,
            ]);
            c.count = 6;
        }
        command::VOR_NAV => {
            let v = nav.vor().ok_or(format!(
                "link: the VOR-NAV commanded at t = {} s has no VOR tuned: add one first (ac.add_vor(#{{ position, … }}) tunes it)",
                s.t
            ))?;
            if !(0.0..=std::f32::consts::TAU).contains(&c.value) {
                return Err(format!(
                    "link: the VOR-NAV course at t = {} s must be 0 … 2π (magnetic, rad)",
                    s.t
                ));
            }
            c.values[0] = v.declination as f32;
            c.count = 1;
        }
        _ => {}
    }
    Ok(s)
}

/// A mode word as a script map: `t`, `lateral`, `vertical`, `transitions`,
/// `decision_height`, `signal_lost`.
pub fn mode_map(t: f64, w: u32) -> Dynamic {
    let mut m = Map::new();
    m.insert("t".into(), t.into());
    match ModeWord::unpack(w) {
        Some(mw) => {
            m.insert("lateral".into(), mw.lateral.name().into());
            m.insert("vertical".into(), mw.vertical.name().into());
            m.insert("transitions".into(), (mw.transitions as i64).into());
            m.insert("decision_height".into(), mw.decision_height.into());
            m.insert("signal_lost".into(), mw.signal_lost.into());
        }
        None => {
            m.insert("lateral".into(), "unknown".into());
            m.insert("vertical".into(), "unknown".into());
        }
    }
    m.into()
}

/// Registers the navigation API.
pub fn register(e: &mut Engine) {
    e.register_fn("add_runway", |a: &mut AircraftH, m: Map| add_runway(a.0.nav_mut(), &m));
    e.register_fn("add_vor", |a: &mut AircraftH, m: Map| add_vor(a.0.nav_mut(), &m));
    e.register_fn("add_dme", |a: &mut AircraftH, m: Map| add_dme(a.0.nav_mut(), &m));
    e.register_fn("tune", |a: &mut AircraftH, m: Map| tune_map(a.0.nav_mut(), &m));
    e.register_fn("clear_nav", |a: &mut AircraftH| *a.0.nav_mut() = NavAids::empty());
    e.register_fn("set_ils_bends", |a: &mut AircraftH, m: Map| -> R<()> {
        only_keys(&m, &["seed", "loc_ddm", "gs_ddm"], "set_ils_bends")?;
        let seed = num_opt(&m, "seed", "set_ils_bends")?.unwrap_or(1.0);
        let l = num_opt(&m, "loc_ddm", "set_ils_bends")?.unwrap_or(0.0);
        let g = num_opt(&m, "gs_ddm", "set_ils_bends")?.unwrap_or(0.0);
        if !(0.0..=0.1).contains(&l) || !(0.0..=0.1).contains(&g) || seed < 0.0 {
            return fail(
                "set_ils_bends: loc_ddm and gs_ddm are DDM amplitudes 0 … 0.1 (ICAO Cat I: 0.031 and 0.035), seed ≥ 0",
            );
        }
        a.0.nav_mut().bends = Bends::seeded(seed as u64, l, g);
        Ok(())
    });
}
