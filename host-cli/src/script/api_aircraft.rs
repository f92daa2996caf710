//! Aircraft, operating points and linear models in scripts.
//!
//! `aircraft(name)` or `aircraft(name, #{ atmosphere, engine, engine_time_constant, sensors,
//! limits })`; `ac.trim(#{...})`, `ac.operating_point(#{states}, #{controls})`,
//! `ac.derivatives(op)`, `ac.outputs(op, names)`, `ac.linearize(op[, outputs])`.

use super::convert::{array, fail, field, finite, lift, num_opt, numbers, only_keys, str_opt, strings, R};
use super::Context;
use crate::aircraft;
use crate::dispatch;
use crate::fileio::write_json;
use crate::files::linear_model::LinearModelFile;
use crate::files::operating_point::OperatingPoint;
use crate::model::{control_index, default_controls, AnyAircraft, Model};
use dasmat_core::atmosphere::SelectableAtmosphere;
use dasmat_core::math::Vec3;
use dasmat_core::modes::analyse;
use dasmat_core::outputs::{find, SignalId, SIGNALS};
use dasmat_core::trim::{Airspeed, FlightPath, RollAxis, TrimKind, TrimRequest, Turn};
use dasmat_core::wind::WindInput;
use rhai::{Array, Dynamic, Engine, Map};
use std::sync::Arc;

/// A script's aircraft.
#[derive(Clone, Debug)]
pub struct AircraftH(pub AnyAircraft);

/// A script's operating point: the full state and controls of one aircraft.
#[derive(Clone, Debug, PartialEq)]
pub struct OpPoint {
    /// Aircraft name.
    pub aircraft: String,
    /// State names.
    pub states: Vec<String>,
    /// Control names.
    pub controls: Vec<String>,
    /// State values.
    pub x: Vec<f64>,
    /// Control values.
    pub u: Vec<f64>,
    /// The file form (for saving), with the trim's details.
    pub file: OperatingPoint,
}

/// A script's linear model.
#[derive(Clone, Debug)]
pub struct LinModel(pub Arc<LinearModelFile>);

/// The signal id of a catalogue name, or an error with the nearest names.
pub fn signal_id(name: &str) -> Result<SignalId, String> {
    find(name).map(|s| s.id).ok_or_else(|| {
        let all: Vec<&str> = SIGNALS.iter().map(|s| s.name).collect();
        format!(
            "unknown signal `{name}`{}; `dasmat signals` lists the {} signals",
            crate::names::suggest(name, &all),
            all.len()
        )
    })
}

fn trim_request<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, m: &Map) -> R<TrimRequest<f64, M>> {
    const KEYS: [&str; 18] = [
        "tas",
        "eas",
        "cas",
        "mach",
        "altitude",
        "heading",
        "gamma",
        "power",
        "turn_rate",
        "turn_radius",
        "bank",
        "sideslip",
        "pitch_rate",
        "roll_rate",
        "roll_axis",
        "controls",
        "allow_outside_envelope",
        "fuel",
    ];
    only_keys(m, &KEYS, "trim")?;
    let w = "trim";
    let speeds: Vec<Airspeed<f64>> = [
        num_opt(m, "tas", w)?.map(Airspeed::Tas),
        num_opt(m, "eas", w)?.map(Airspeed::Eas),
        num_opt(m, "cas", w)?.map(Airspeed::Cas),
        num_opt(m, "mach", w)?.map(Airspeed::Mach),
    ]
    .into_iter()
    .flatten()
    .collect();
    let airspeed = match speeds.as_slice() {
        [a] => *a,
        [] => return fail("trim: give the airspeed as one of tas, eas, cas (m/s) or mach, e.g. #{ tas: 45.0 }"),
        _ => return fail("trim: give only one of tas, eas, cas, mach"),
    };
    let mut u = default_controls(ac.controls());
    if let Some(c) = field(m, "controls") {
        let cm = c
            .read_lock::<Map>()
            .ok_or("trim: controls must be a map, e.g. #{ n: 1800.0, deltaf: deg(10.0) }")?;
        for (k, v) in cm.iter() {
            let i = lift(control_index(ac.controls(), k).map_err(|e| format!("trim: {e}")))?;
            u[i] = finite(v, &format!("trim.controls.{k}"))?;
        }
    }
    let altitude = num_opt(m, "altitude", w)?.ok_or("trim: give the altitude (m), e.g. altitude: 1828.8")?;
    let mut req = TrimRequest::level(0.0, altitude, 0.0, u);
    req.airspeed = airspeed;
    req.heading = num_opt(m, "heading", w)?.unwrap_or(0.0);
    req.fuel = num_opt(m, "fuel", w)?;
    req.flight_path = match (num_opt(m, "gamma", w)?, num_opt(m, "power", w)?) {
        (Some(_), Some(_)) => return fail("trim: give gamma or power, not both"),
        (_, Some(p)) => FlightPath::Power(p),
        // No power control: the glide angle is solved.
        (None, None) if ac.trim_controls().is_some_and(|t| t.power.is_none()) => FlightPath::Power(0.0),
        (g, None) => FlightPath::Gamma(g.unwrap_or(0.0)),
    };
    let sideslip = num_opt(m, "sideslip", w)?;
    let bank = num_opt(m, "bank", w)?;
    req.kind =
        match (
            num_opt(m, "turn_rate", w)?,
            num_opt(m, "turn_radius", w)?,
            num_opt(m, "pitch_rate", w)?,
            num_opt(m, "roll_rate", w)?,
        ) {
            (None, None, None, None) if bank.is_some() => TrimKind::Turn {
                turn: Turn::Bank(bank.unwrap_or(0.0)),
                sideslip,
            },
            _ if bank.is_some() => return fail(
                "trim: give the turn by one of bank, turn_rate, turn_radius (and no pitch_rate or roll_rate with it)",
            ),
            (None, None, None, None) => TrimKind::WingsLevel,
            (Some(r), None, None, None) => TrimKind::Turn {
                turn: Turn::Rate(r),
                sideslip,
            },
            (None, Some(r), None, None) => TrimKind::Turn {
                turn: Turn::Radius(r),
                sideslip,
            },
            (None, None, Some(q), None) => TrimKind::PullUp { q },
            (None, None, None, Some(p)) => {
                let axis = match str_opt(m, "roll_axis", w)?.as_deref() {
                    None | Some("stability") => RollAxis::Stability,
                    Some("body") => RollAxis::Body,
                    Some(o) => {
                        return fail(format!(
                            "trim: roll_axis must be \"stability\" or \"body\", got \"{o}\""
                        ))
                    }
                };
                TrimKind::Roll { p, axis }
            }
            _ => return fail("trim: give at most one of turn_rate, turn_radius, pitch_rate, roll_rate"),
        };
    if sideslip.is_some() && !matches!(req.kind, TrimKind::Turn { .. }) {
        return fail("trim: sideslip applies to turns (with bank, turn_rate or turn_radius)");
    }
    if let Some(v) = field(m, "allow_outside_envelope") {
        req.allow_outside_envelope = v
            .as_bool()
            .map_err(|_| "trim: allow_outside_envelope must be true or false")?;
    }
    Ok(req)
}

fn op_from<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, file: OperatingPoint) -> OpPoint {
    OpPoint {
        aircraft: ac.name().into(),
        states: (0..N).map(|i| ac.state_name(i).to_string()).collect(),
        controls: ac.controls().iter().map(|c| c.name.to_string()).collect(),
        x: file.states.values.clone(),
        u: file.inputs.values.clone(),
        file,
    }
}

impl OpPoint {
    /// Checks that this point belongs to the aircraft.
    pub fn check_for(&self, ac: &AnyAircraft) -> R<()> {
        if self.aircraft != ac.name() {
            return fail(format!(
                "the operating point is for `{}`, not `{}`",
                self.aircraft,
                ac.name()
            ));
        }
        Ok(())
    }
    /// The value of a state or control by name.
    pub fn get(&self, name: &str) -> R<f64> {
        if let Some(i) = self.states.iter().position(|s| s == name) {
            return Ok(self.x[i]);
        }
        if let Some(i) = self.controls.iter().position(|s| s == name) {
            return Ok(self.u[i]);
        }
        let all: Vec<&str> = self.states.iter().chain(&self.controls).map(String::as_str).collect();
        fail(format!(
            "`{name}` is neither a state nor a control{}; they are: {}",
            crate::names::suggest(name, &all),
            all.join(", ")
        ))
    }
    /// Sets a state or control by name.
    pub fn set(&mut self, name: &str, v: f64) -> R<()> {
        if !v.is_finite() {
            return fail(format!("{name} must be finite"));
        }
        if let Some(i) = self.states.iter().position(|s| s == name) {
            self.x[i] = v;
            self.file.states.values[i] = v;
            return Ok(());
        }
        if let Some(i) = self.controls.iter().position(|s| s == name) {
            self.u[i] = v;
            self.file.inputs.values[i] = v;
            return Ok(());
        }
        self.get(name).map(|_| ())
    }
}

fn arr<const K: usize>(v: &[f64]) -> R<[f64; K]> {
    v.try_into()
        .map_err(|_| format!("expected {K} values, got {}", v.len()).into())
}

/// A control vector: the used controls' values, the unused slots (aircraft from files) 0.
fn arr_u<const K: usize>(v: &[f64]) -> R<[f64; K]> {
    if v.len() > K {
        return fail(format!("expected at most {K} control values, got {}", v.len()));
    }
    Ok(core::array::from_fn(|i| v.get(i).copied().unwrap_or(0.0)))
}

fn outputs_map<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, op: &OpPoint, names: &[String]) -> R<Map> {
    let (x, u) = (arr::<N>(&op.x)?, arr_u::<M>(&op.u)?);
    let e = lift(ac.evaluate(&x, &u, &WindInput::CALM).map_err(|e| e.to_string()))?;
    let o = ac.observe(&x, &e);
    let mut m = Map::new();
    for n in names {
        let id = lift(signal_id(n))?;
        m.insert(n.as_str().into(), Dynamic::from_float(o.get(id)));
    }
    Ok(m)
}

fn linearize<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, op: &OpPoint, outputs: &[String]) -> R<LinModel> {
    let (x, u) = (arr::<N>(&op.x)?, arr_u::<M>(&op.u)?);
    let ids = outputs.iter().map(|n| lift(signal_id(n))).collect::<R<Vec<_>>>()?;
    let hl = lift(
        ac.linearize_outputs(&x, &u, &ids)
            .map_err(|e| format!("linearize: {e}")),
    )?;
    let modes = analyse(&hl.base.a).map_err(|e| format!("linearize: eigenvalues failed: {e:?}"))?;
    Ok(LinModel(Arc::new(LinearModelFile::new(ac, &hl, &modes))))
}

fn configure(ac: &mut AnyAircraft, m: &Map) -> R<()> {
    only_keys(
        m,
        &["atmosphere", "engine", "engine_time_constant", "sensors", "limits"],
        "aircraft",
    )?;
    if let Some(kind) = str_opt(m, "engine", "aircraft")? {
        match kind.as_str() {
            "static" => {}
            "dynamic" => {
                let tau = num_opt(m, "engine_time_constant", "aircraft")?.unwrap_or(aircraft::BEAVER_LAG_S);
                if !matches!(ac, AnyAircraft::Beaver(_)) {
                    return fail("aircraft: engine = \"dynamic\" is available for the beaver");
                }
                *ac = lift(aircraft::beaver_with_engine_lag(tau))?;
            }
            o => {
                return fail(format!(
                    "aircraft: engine must be \"static\" or \"dynamic\", got \"{o}\""
                ))
            }
        }
    }
    if let Some(a) = str_opt(m, "atmosphere", "aircraft")? {
        ac.set_atmosphere(lift(atmosphere(&a))?);
    }
    if let Some(s) = field(m, "sensors") {
        let sm = s
            .read_lock::<Map>()
            .ok_or("aircraft: sensors must be a map of name: [x, y, z] (datum frame, m)")?;
        for (k, v) in sm.iter() {
            set_sensor(ac, k, &numbers(v, &format!("aircraft.sensors.{k}"))?)?;
        }
    }
    if let Some(l) = field(m, "limits") {
        let lm = l
            .read_lock::<Map>()
            .ok_or("aircraft: limits must be a map of control: [lo, hi]")?;
        for (k, v) in lm.iter() {
            let lh = numbers(v, &format!("aircraft.limits.{k}"))?;
            set_limits(ac, k, &lh)?;
        }
    }
    Ok(())
}

fn atmosphere(name: &str) -> Result<SelectableAtmosphere, String> {
    match name {
        "isa" | "isa1976" => Ok(SelectableAtmosphere::isa()),
        "fdc" => Ok(SelectableAtmosphere::fdc()),
        o => Err(format!(
            "unknown atmosphere `{o}`{}; use \"isa\" or \"fdc\"",
            crate::names::suggest(o, &["isa", "fdc"])
        )),
    }
}

fn set_sensor(ac: &mut AnyAircraft, name: &str, p: &[f64]) -> R<()> {
    let [x, y, z] = p[..] else {
        return fail(format!("sensor {name}: give [x, y, z] in the datum frame (m)"));
    };
    let v = Vec3::new(x, y, z);
    let s = ac.sensors_mut();
    match name {
        "accelerometer" => s.accelerometer = v,
        "alpha_vane" => s.alpha_vane = v,
        "beta_vane" => s.beta_vane = v,
        "static_port" => s.static_port = v,
        o => {
            let all = ["accelerometer", "alpha_vane", "beta_vane", "static_port"];
            return fail(format!(
                "unknown sensor `{o}`{}; the sensors are: {}",
                crate::names::suggest(o, &all),
                all.join(", ")
            ));
        }
    }
    Ok(())
}

fn set_limits(ac: &mut AnyAircraft, name: &str, lh: &[f64]) -> R<()> {
    let [lo, hi] = lh[..] else {
        return fail(format!("limits of {name}: give [lo, hi]"));
    };
    if lo > hi {
        return fail(format!(
            "limits of {name}: the lower limit {lo} is above the upper {hi}"
        ));
    }
    let i = dispatch!(&*ac, a => lift(control_index(a.controls(), name)))?;
    ac.set_limits(i, lo, hi);
    Ok(())
}

/// Registers the aircraft API.
pub fn register(e: &mut Engine, ctx: Arc<Context>) {
    e.register_type_with_name::<AircraftH>("Aircraft");
    e.register_type_with_name::<OpPoint>("OperatingPoint");
    e.register_type_with_name::<LinModel>("LinearModel");
    // A definition file a script names is read as every file a script reads: below its folder
    // or the output folder, no `..`, no links. Built-in names are the project's own files.
    let c = ctx.clone();
    let find = move |name: &str| -> Result<crate::model::AnyAircraft, String> {
        if name.ends_with(".toml") || name.contains('/') || name.contains('\\') {
            let path = c.input_path(name)?;
            aircraft::lookup(&path.display().to_string())
        } else {
            aircraft::lookup(name)
        }
    };
    let find2 = find.clone();
    let nav = ctx.default_nav;
    e.register_fn("aircraft", move |name: &str| -> R<AircraftH> {
        let mut ac = lift(find(name))?;
        if let Some(n) = nav {
            *ac.nav_mut() = n;
        }
        Ok(AircraftH(ac))
    });
    e.register_fn("aircraft", move |name: &str, m: Map| -> R<AircraftH> {
        let mut ac = lift(find2(name))?;
        if let Some(n) = nav {
            *ac.nav_mut() = n;
        }
        configure(&mut ac, &m)?;
        Ok(AircraftH(ac))
    });
    e.register_get("name", |a: &mut AircraftH| a.0.name().to_string());
    e.register_get("atmosphere", |a: &mut AircraftH| a.0.atmosphere_name().to_string());
    e.register_get("controls", |a: &mut AircraftH| -> Array {
        a.0.controls()
            .iter()
            .map(|c| Dynamic::from(c.name.to_string()))
            .collect()
    });
    e.register_get("states", |a: &mut AircraftH| -> Array {
        a.0.state_names().iter().map(|s| Dynamic::from(s.to_string())).collect()
    });
    e.register_fn("set_atmosphere", |a: &mut AircraftH, name: &str| -> R<()> {
        a.0.set_atmosphere(lift(atmosphere(name))?);
        Ok(())
    });
    e.register_fn("set_sensor", |a: &mut AircraftH, name: &str, p: Dynamic| -> R<()> {
        set_sensor(&mut a.0, name, &numbers(&p, "set_sensor: position")?)
    });
    e.register_fn(
        "set_limits",
        |a: &mut AircraftH, name: &str, lo: Dynamic, hi: Dynamic| -> R<()> {
            set_limits(
                &mut a.0,
                name,
                &[finite(&lo, "set_limits: lo")?, finite(&hi, "set_limits: hi")?],
            )
        },
    );
    e.register_fn("trim", |a: &mut AircraftH, m: Map| -> R<OpPoint> {
        dispatch!(&a.0, ac => {
            let ac = ac.as_ref();
            let req = trim_request(ac, &m)?;
            let t = ac.trim(&req).map_err(|e| format!("trim failed: {e}"))?;
            Ok(op_from(ac, OperatingPoint::from_trim(ac, &t, crate::files::operating_point::describe(&req))))
        })
    });
    e.register_fn(
        "operating_point",
        |a: &mut AircraftH, states: Map, controls: Map| -> R<OpPoint> {
            dispatch!(&a.0, ac => {
                let ac = ac.as_ref();
                let t = dasmat_core::trim::TrimResult {
                    x: core::array::from_fn(|_| 0.0),
                    u: default_controls(ac.controls()),
                    xdot: core::array::from_fn(|_| 0.0),
                    max_residual: f64::NAN,
                    iterations: 0,
                    evaluations: 0,
                    gamma: f64::NAN,
                    turn_rate: f64::NAN,
                    envelope: 0,
                };
                let mut op = op_from(ac, OperatingPoint::from_trim(ac, &t, "given by the script".into()));
                for (k, v) in states.iter() {
                    if !op.states.iter().any(|s| s == k.as_str()) {
                        let all: Vec<&str> = op.states.iter().map(String::as_str).collect();
                        return fail(format!("operating_point: unknown state `{k}`{}", crate::names::suggest(k, &all)));
                    }
                    op.set(k, finite(v, &format!("operating_point: {k}"))?)?;
                }
                for (k, v) in controls.iter() {
                    lift(control_index(ac.controls(), k))?;
                    op.set(k, finite(v, &format!("operating_point: {k}"))?)?;
                }
                Ok(op)
            })
        },
    );
    e.register_fn("derivatives", |a: &mut AircraftH, op: OpPoint| -> R<Map> {
        op.check_for(&a.0)?;
        dispatch!(&a.0, ac => {
            let ac = ac.as_ref();
            let (x, u) = (arr(&op.x)?, arr_u(&op.u)?);
            let e = lift(ac.evaluate(&x, &u, &WindInput::CALM).map_err(|e| e.to_string()))?;
            let mut m = Map::new();
            for (i, v) in e.xdot.iter().enumerate() {
                m.insert(format!("{}dot", ac.state_name(i)).into(), Dynamic::from_float(*v));
            }
            Ok(m)
        })
    });
    e.register_fn("outputs", |a: &mut AircraftH, op: OpPoint, names: Dynamic| -> R<Map> {
        op.check_for(&a.0)?;
        let names = strings(&names, "outputs: names")?;
        dispatch!(&a.0, ac => outputs_map(ac.as_ref(), &op, &names))
    });
    e.register_fn("output", |a: &mut AircraftH, op: OpPoint, name: &str| -> R<f64> {
        op.check_for(&a.0)?;
        let m = dispatch!(&a.0, ac => outputs_map(ac.as_ref(), &op, &[name.to_string()]))?;
        Ok(m.get(name).and_then(|v| v.as_float().ok()).unwrap_or(f64::NAN))
    });
    e.register_fn("linearize", |a: &mut AircraftH, op: OpPoint| -> R<LinModel> {
        op.check_for(&a.0)?;
        dispatch!(&a.0, ac => linearize(ac.as_ref(), &op, &[]))
    });
    e.register_fn(
        "linearize",
        |a: &mut AircraftH, op: OpPoint, outputs: Dynamic| -> R<LinModel> {
            op.check_for(&a.0)?;
            let names = strings(&outputs, "linearize: outputs")?;
            dispatch!(&a.0, ac => linearize(ac.as_ref(), &op, &names))
        },
    );
    // Operating points.
    e.register_fn("get", |op: &mut OpPoint, name: &str| op.get(name));
    e.register_fn("set", |op: &mut OpPoint, name: &str, v: Dynamic| -> R<()> {
        op.set(name, finite(&v, name)?)
    });
    e.register_get("x", |op: &mut OpPoint| array(&op.x));
    e.register_get("u", |op: &mut OpPoint| array(&op.u));
    e.register_get("residual", |op: &mut OpPoint| op.file.max_residual);
    e.register_get("iterations", |op: &mut OpPoint| op.file.iterations as i64);
    e.register_get("gamma", |op: &mut OpPoint| op.file.gamma);
    e.register_fn("to_string", |op: &mut OpPoint| op_text(op));
    let c = ctx.clone();
    e.register_fn("save", move |op: &mut OpPoint, file: &str| -> R<()> {
        lift(c.write_file(file, |p| write_json(p, &op.file)))
    });
    // Linear models.
    let rows = |m: &[Vec<f64>]| -> Array { m.iter().map(|r| Dynamic::from_array(array(r))).collect() };
    e.register_get("a", move |l: &mut LinModel| rows(&l.0.a));
    e.register_get("b", move |l: &mut LinModel| rows(&l.0.b));
    e.register_get("c", move |l: &mut LinModel| rows(&l.0.c));
    e.register_get("d", move |l: &mut LinModel| rows(&l.0.d));
    let names = |v: &[String]| -> Array { v.iter().map(|s| Dynamic::from(s.clone())).collect() };
    e.register_get("states", move |l: &mut LinModel| names(&l.0.states.names));
    e.register_get("inputs", move |l: &mut LinModel| names(&l.0.inputs.names));
    e.register_get("outputs", move |l: &mut LinModel| names(&l.0.outputs.names));
    e.register_fn("modes", |l: &mut LinModel| -> Array { mode_maps(&l.0.modes) });
    e.register_fn("modes", |l: &mut LinModel, states: Dynamic| -> R<Array> {
        let names = match states.read_lock::<rhai::ImmutableString>() {
            Some(s) => crate::files::mode_subset::parse_states(s.as_str()),
            None => strings(&states, "modes: states")?,
        };
        let m = lift(
            crate::files::mode_subset::modes_of_subset(&l.0.a, &l.0.states.names, &names)
                .map_err(|e| format!("modes: {e}")),
        )?;
        Ok(mode_maps(&m))
    });
    fn mode_maps(modes: &[crate::files::linear_model::ModeRecord]) -> Array {
        modes
            .iter()
            .map(|m| {
                let mut d = Map::new();
                let opt = |v: Option<f64>| v.map(Dynamic::from_float).unwrap_or(Dynamic::UNIT);
                d.insert("kind".into(), m.kind.clone().into());
                d.insert("re".into(), Dynamic::from_float(m.eigenvalue[0]));
                d.insert("im".into(), Dynamic::from_float(m.eigenvalue[1]));
                d.insert("wn".into(), Dynamic::from_float(m.natural_frequency_rad_s));
                d.insert("zeta".into(), Dynamic::from_float(m.damping));
                d.insert("period".into(), opt(m.period_s));
                d.insert("time_constant".into(), opt(m.time_constant_s));
                d.insert("t_half".into(), opt(m.time_to_half_s));
                d.insert("t_double".into(), opt(m.time_to_double_s));
                Dynamic::from_map(d)
            })
            .collect()
    }
    e.register_fn("print_modes", |l: &mut LinModel| {
        for m in &l.0.modes {
            println!("{}", m.line());
        }
    });
    let c = ctx.clone();
    e.register_fn("save", move |l: &mut LinModel, file: &str| -> R<()> {
        lift(c.write_file(file, |p| write_json(p, &*l.0)))
    });
    let c = ctx;
    e.register_fn("save_csv", move |l: &mut LinModel, dir: &str| -> R<()> {
        let paths = lift(l.0.write_csv_matrices(&lift(c.output_path(dir))?))?;
        for p in paths {
            c.wrote(p);
        }
        Ok(())
    });
}

/// `print(op)`: every state and control with its unit, and angles also in degrees, as
/// `dasmat trim` prints them: `alpha = 0.144389 rad (8.2729 deg)`.
pub fn op_text(op: &OpPoint) -> String {
    fn one(name: &str, v: f64, unit: &str) -> String {
        match unit {
            "rad" => format!("{name} = {v:.6} rad ({:.4} deg)", v.to_degrees()),
            "rad/s" => format!("{name} = {v:.6} rad/s ({:.4} deg/s)", v.to_degrees()),
            "" | "-" => format!("{name} = {v:.6}"),
            u => format!("{name} = {v:.6} {u}"),
        }
    }
    let unit = |units: &[String], i: usize| units.get(i).cloned().unwrap_or_default();
    let xs: Vec<String> = (0..op.states.len().min(op.x.len()))
        .map(|i| one(&op.states[i], op.x[i], &unit(&op.file.states.units, i)))
        .collect();
    let us: Vec<String> = (0..op.controls.len().min(op.u.len()))
        .map(|i| one(&op.controls[i], op.u[i], &unit(&op.file.inputs.units, i)))
        .collect();
    format!("{} operating point: {}; {}", op.aircraft, xs.join(", "), us.join(", "))
}
