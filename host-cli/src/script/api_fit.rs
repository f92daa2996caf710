//! Identification in scripts: sensor models on a simulation (`sim.sensors`), flight data
//! (`flight_data`, `read_flight_data`), the fits (`fit_equation_error`, `fit_output_error`,
//! `fit_filter_error`)
//! and what a fit gives (`params`, `validate`, `write_model`, `write_report`, `plot_fit`).

use super::convert::{array, fail, field, lift, num_opt, num_or, only_keys, str_opt, strings, R};
use super::sim_handle::{ResultsH, SimH};
use super::Context;
use crate::fit::data::{parse_map, FlightData};
use crate::fit::equation_error::{default_candidates, EeOptions};
use crate::fit::model::{Monomial, Polynomial, Template};
use crate::fit::report::FitReport;
use crate::fit::{self, model_file, parse_axes, parse_param, validate, FitRequest, Method, DEFAULT_OUTPUTS};
use crate::sim::sensors::{SensorModel, SensorSet};
use dasmat_core::math::Vec3;
use rhai::{Array, Dynamic, Engine, Map};
use std::sync::Arc;

/// A manoeuvre's flight data in a script.
#[derive(Clone, Debug)]
pub struct DataH(pub Arc<FlightData>);

/// A fit's outcome in a script.
#[derive(Clone, Debug)]
pub struct FitH {
    /// The template.
    pub template: Arc<Template>,
    /// The report.
    pub report: FitReport,
    /// The fitted polynomial.
    pub poly: Polynomial,
}

fn sensors(s: &mut SimH, m: &Map) -> R<()> {
    let mut set = SensorSet {
        seed: num_or(m, "seed", 1.0, "sensors")? as u64,
        sensors: vec![],
    };
    for (name, v) in m {
        if name.as_str() == "seed" {
            continue;
        }
        let what = format!("sensor `{name}`");
        let sm = v.read_lock::<Map>().ok_or(format!(
            "{what}: give a map, e.g. #{{ noise: deg(0.1), bias: deg(0.2) }}"
        ))?;
        only_keys(&sm, &["noise", "bias", "scale", "delay", "rate", "position"], &what)?;
        let model = SensorModel {
            noise: num_or(&sm, "noise", 0.0, &what)?,
            bias: num_or(&sm, "bias", 0.0, &what)?,
            scale: num_or(&sm, "scale", 0.0, &what)?,
            delay: num_or(&sm, "delay", 0.0, &what)?,
            rate: num_or(&sm, "rate", 0.0, &what)?,
        };
        lift(model.check(name))?;
        if let Some(p) = field(&sm, "position") {
            let v = super::convert::numbers(p, &format!("{what}.position"))?;
            if v.len() != 3 {
                return fail(format!("{what}.position: give [x, y, z] (m, the datum frame)"));
            }
            let p = Vec3::new(v[0], v[1], v[2]);
            let loc = s.ac.sensors_mut();
            match name.as_str() {
                "alpha_vane" | "V_vane" => loc.alpha_vane = p,
                "beta_vane" => loc.beta_vane = p,
                "H_sensor" => loc.static_port = p,
                n if n.ends_with("_s") => loc.accelerometer = p,
                n => {
                    return fail(format!(
                        "{what}: `{n}` is computed at the c.g.; a position applies to alpha_vane, V_vane, beta_vane, H_sensor and the accelerometer outputs (Ax_s, nz_s, …)"
                    ))
                }
            }
        }
        if !s.record.iter().any(|r| r == name.as_str()) {
            s.record.push(name.to_string());
        }
        set.sensors.push((name.to_string(), model));
    }
    s.sensors = Some(set);
    Ok(())
}

fn data_list(v: &Dynamic) -> R<Vec<FlightData>> {
    if let Some(d) = v.read_lock::<DataH>() {
        return Ok(vec![(*d.0).clone()]);
    }
    if let Some(a) = v.read_lock::<Array>() {
        return a
            .iter()
            .map(|x| {
                x.read_lock::<DataH>()
                    .map(|d| (*d.0).clone())
                    .ok_or_else(|| "give flight data (from `flight_data`) or an array of them".into())
            })
            .collect();
    }
    fail("give flight data (from `flight_data`) or an array of them")
}

fn window(d: FlightData, m: &Map, what: &str) -> R<FlightData> {
    let (a, b) = (num_opt(m, "from", what)?, num_opt(m, "to", what)?);
    Ok(match (a, b) {
        (None, None) => d,
        (a, b) => d.window(a.unwrap_or(f64::NEG_INFINITY), b.unwrap_or(f64::INFINITY)),
    })
}

fn request(ctx: &Context, data: &Dynamic, m: &Map, method: Method) -> R<FitRequest> {
    let what = match method {
        Method::EquationError => "fit_equation_error",
        Method::FilterError => "fit_filter_error",
        _ => "fit_output_error",
    };
    only_keys(
        m,
        &[
            "aircraft",
            "coefficients",
            "candidates",
            "extra",
            "significance",
            "free",
            "outputs",
            "biases",
            "max_iter",
            "start",
            "sensors",
            "controls",
        ],
        what,
    )?;
    let name = str_opt(m, "aircraft", what)?.unwrap_or_else(|| "beaver-file".into());
    let path = if name.ends_with(".toml") || name.contains('/') {
        lift(ctx.input_path(&name))?
    } else {
        lift(crate::aircraft::definition_path(&name))?
    };
    let mut template = lift(Template::load(&path))?;
    if let Some(sv) = field(m, "sensors") {
        let sm = sv.read_lock::<Map>().ok_or(format!(
            "{what}: sensors must be a map of name: [x, y, z] (datum frame, m)"
        ))?;
        for (k, v) in sm.iter() {
            let p = super::convert::numbers(v, &format!("{what}.sensors.{k}"))?;
            if p.len() != 3 {
                return fail(format!("{what}.sensors.{k}: give [x, y, z] (m)"));
            }
            lift(template.place_sensor(k, [p[0], p[1], p[2]]))?;
        }
    }
    let axes = lift(parse_axes(
        &str_opt(m, "coefficients", what)?.unwrap_or_else(|| "all".into()),
    ))?;
    let candidates = match field(m, "candidates") {
        Some(c) => lift(
            strings(c, "candidates")?
                .iter()
                .map(|c| Monomial::parse(c, &template.controls))
                .collect::<Result<Vec<_>, _>>(),
        )?,
        None => default_candidates(&template),
    };
    let extra = match field(m, "extra") {
        Some(c) => strings(c, "extra")?,
        None => vec![],
    };
    let oe_free = match field(m, "free") {
        Some(f) => Some(lift(
            strings(f, "free")?
                .iter()
                .map(|p| parse_param(p, &template))
                .collect::<Result<Vec<_>, _>>(),
        )?),
        None => None,
    };
    let outputs = match field(m, "outputs") {
        Some(o) => strings(o, "outputs")?,
        None => DEFAULT_OUTPUTS.iter().map(|s| s.to_string()).collect(),
    };
    let start = match field(m, "start") {
        Some(s) => Some(
            s.read_lock::<FitH>()
                .ok_or(format!("{what}: `start` must be a fit (from fit_equation_error)"))?
                .poly
                .clone(),
        ),
        None => None,
    };
    let significance = num_or(m, "significance", 0.001, what)?;
    if !(significance > 0.0 && significance < 0.5) {
        return fail(format!(
            "{what}: significance {significance}: give a probability between 0 and 0.5"
        ));
    }
    let biases = match field(m, "biases") {
        Some(b) => b
            .as_bool()
            .map_err(|_| format!("{what}: biases must be true or false"))?,
        None => true,
    };
    Ok(FitRequest {
        data: data_list(data)?,
        validate: vec![],
        method,
        ee: EeOptions {
            axes,
            candidates,
            extra,
            significance,
            hold: str_opt(m, "controls", what)?.is_some_and(|c| c == "hold"),
        },
        oe_free,
        outputs,
        biases,
        max_iter: num_or(m, "max_iter", 20.0, what)? as usize,
        start,
        template,
    })
}

fn run_fit(ctx: &Context, data: &Dynamic, m: &Map, method: Method) -> R<FitH> {
    let req = request(ctx, data, m, method)?;
    let (mut report, poly) = lift(fit::run(&req))?;
    // A fit started from another keeps that one's output biases and outputs for the outputs
    // it did not compare itself (a lateral fit after a longitudinal one predicts both).
    if let Some(s) = field(m, "start").and_then(|s| s.read_lock::<FitH>().map(|f| f.report.clone())) {
        for (o, b) in &s.biases {
            if !report.biases.iter().any(|x| &x.0 == o) {
                report.biases.push((o.clone(), *b));
            }
        }
        for o in &s.outputs {
            if !report.outputs.contains(o) {
                report.outputs.push(o.clone());
            }
        }
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(FitH {
        template: Arc::new(req.template),
        report,
        poly,
    })
}

fn param_map(name: &str, value: f64, se: f64, template: f64) -> Dynamic {
    let mut m = Map::new();
    m.insert("name".into(), name.into());
    m.insert("value".into(), value.into());
    m.insert("se".into(), se.into());
    m.insert("template".into(), template.into());
    m.into()
}

fn validate_on(f: &mut FitH, d: &DataH, outputs: &[String]) -> R<Map> {
    let v = lift(validate::validate(
        &d.0,
        &f.template,
        &f.poly,
        outputs,
        &f.report.biases,
    ))?;
    let mut m = Map::new();
    for o in &v.outputs {
        m.insert(o.output.as_str().into(), o.theil.into());
    }
    f.report.validation.push(v);
    Ok(m)
}

/// Registers the identification API.
pub fn register(e: &mut Engine, ctx: Arc<Context>) {
    e.register_type_with_name::<DataH>("FlightData");
    e.register_type_with_name::<FitH>("Fit");
    e.register_fn("sensors", |s: &mut SimH, m: Map| sensors(s, &m));
    e.register_fn("flight_data", |r: ResultsH| -> R<DataH> {
        let rec = &r.0;
        let cols = rec.names.iter().cloned().zip(rec.data.iter().cloned()).collect();
        Ok(DataH(Arc::new(lift(FlightData::from_columns(
            "simulation",
            rec.time.clone(),
            cols,
            &[],
        ))?)))
    });
    e.register_fn("flight_data", |r: ResultsH, m: Map| -> R<DataH> {
        only_keys(&m, &["map", "from", "to", "name"], "flight_data")?;
        let rec = &r.0;
        let map = lift(parse_map(&str_opt(&m, "map", "flight_data")?.unwrap_or_default()))?;
        let name = str_opt(&m, "name", "flight_data")?.unwrap_or_else(|| "simulation".into());
        let cols = rec.names.iter().cloned().zip(rec.data.iter().cloned()).collect();
        let d = lift(FlightData::from_columns(&name, rec.time.clone(), cols, &map))?;
        Ok(DataH(Arc::new(window(d, &m, "flight_data")?)))
    });
    let c = ctx.clone();
    e.register_fn("read_flight_data", move |file: &str, m: Map| -> R<DataH> {
        only_keys(&m, &["map", "from", "to"], "read_flight_data")?;
        let path = lift(c.input_path(file))?;
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{file}: {e}"))?;
        let map = lift(parse_map(&str_opt(&m, "map", "read_flight_data")?.unwrap_or_default()))?;
        let d = lift(FlightData::from_csv(&text, file, &map))?;
        Ok(DataH(Arc::new(window(d, &m, "read_flight_data")?)))
    });
    e.register_fn("samples", |d: &mut DataH| d.0.len() as i64);
    // Flight-path reconstruction: #{ data: the reconstructed data, biases: #{ Ax: #{ value, sd }, … } }.
    e.register_fn("reconstruct", |d: DataH, m: Map| -> R<Map> {
        only_keys(&m, &["sensors", "noise"], "reconstruct")?;
        let mut pos = [[0.0; 3]; 3];
        if let Some(sv) = field(&m, "sensors") {
            let sm = sv
                .read_lock::<Map>()
                .ok_or("reconstruct: sensors must be a map of name: [x, y, z] (from the c.g., m)")?;
            for (k, v) in sm.iter() {
                let p = super::convert::numbers(v, &format!("reconstruct.sensors.{k}"))?;
                let i = ["alpha_vane", "beta_vane", "accelerometer"]
                    .iter()
                    .position(|n| *n == k.as_str())
                    .ok_or(format!(
                        "reconstruct.sensors: `{k}`; use alpha_vane, beta_vane, accelerometer"
                    ))?;
                if p.len() != 3 {
                    return fail(format!("reconstruct.sensors.{k}: give [x, y, z]"));
                }
                pos[i] = [p[0], p[1], p[2]];
            }
        }
        let mut noise = crate::fit::reconstruction::Noise::default();
        if let Some(nv) = field(&m, "noise") {
            let nm = nv.read_lock::<Map>().ok_or("reconstruct: noise must be a map")?;
            only_keys(
                &nm,
                &["accel", "gyro", "airspeed", "vane", "attitude", "altitude", "position"],
                "reconstruct.noise",
            )?;
            noise.accel = num_or(&nm, "accel", noise.accel, "reconstruct.noise")?;
            noise.gyro = num_or(&nm, "gyro", noise.gyro, "reconstruct.noise")?;
            noise.airspeed = num_or(&nm, "airspeed", noise.airspeed, "reconstruct.noise")?;
            noise.vane = num_or(&nm, "vane", noise.vane, "reconstruct.noise")?;
            noise.attitude = num_or(&nm, "attitude", noise.attitude, "reconstruct.noise")?;
            noise.altitude = num_or(&nm, "altitude", noise.altitude, "reconstruct.noise")?;
            noise.position = num_or(&nm, "position", noise.position, "reconstruct.noise")?;
        }
        let r = lift(crate::fit::reconstruction::reconstruct(
            &d.0, &noise, pos[0], pos[1], pos[2],
        ))?;
        let mut b = Map::new();
        for x in &r.biases {
            let mut e = Map::new();
            e.insert("value".into(), x.value.into());
            e.insert("sd".into(), x.sd.into());
            b.insert(x.channel.into(), e.into());
        }
        let mut out = Map::new();
        out.insert("data".into(), Dynamic::from(DataH(Arc::new(r.data))));
        out.insert("biases".into(), b.into());
        Ok(out)
    });
    let c = ctx.clone();
    e.register_fn("fit_equation_error", move |d: Dynamic, m: Map| {
        run_fit(&c, &d, &m, Method::EquationError)
    });
    let c = ctx.clone();
    e.register_fn("fit_output_error", move |d: Dynamic, m: Map| {
        run_fit(&c, &d, &m, Method::OutputError)
    });
    // Output error with process noise (turbulence): a Kalman filter in the loop.
    let c = ctx.clone();
    e.register_fn("fit_filter_error", move |d: Dynamic, m: Map| {
        run_fit(&c, &d, &m, Method::FilterError)
    });
    // Every estimate: #{ name, value, se (standard error or Cramér–Rao bound), template }.
    e.register_fn("params", |f: &mut FitH| -> Array {
        let mut out = Array::new();
        if let Some(oe) = &f.report.output_error {
            for p in &oe.params {
                let tv = p
                    .name
                    .split_once(':')
                    .and_then(|(a, mn)| {
                        let m = Monomial::parse(mn, &f.template.controls).ok()?;
                        let ax = crate::fit::model::AXES.iter().position(|x| *x == a)?;
                        Some(f.template.poly.row(&m).map_or(0.0, |r| f.template.poly.coef[r][ax]))
                    })
                    .unwrap_or(0.0);
                out.push(param_map(&p.name, p.value, p.crb, tv));
            }
        } else if let Some(ee) = &f.report.equation_error {
            for a in &ee.axes {
                for t in &a.terms {
                    out.push(param_map(
                        &format!("{}:{}", a.coefficient, t.term),
                        t.value,
                        t.se,
                        t.template,
                    ));
                }
            }
        }
        out
    });
    // The chosen terms of a coefficient (equation error).
    e.register_fn("chosen", |f: &mut FitH, coefficient: &str| -> R<Array> {
        let ee = f
            .report
            .equation_error
            .as_ref()
            .ok_or("chosen: not an equation-error fit")?;
        let a = ee
            .axes
            .iter()
            .find(|a| a.coefficient == coefficient)
            .ok_or(format!("chosen: `{coefficient}` was not fitted"))?;
        Ok(a.terms.iter().map(|t| Dynamic::from(t.term.clone())).collect())
    });
    e.register_fn("warnings", |f: &mut FitH| -> Array {
        f.report.warnings.iter().map(|w| Dynamic::from(w.clone())).collect()
    });
    // Prediction of a manoeuvre: #{ output: Theil inequality }, kept for the report.
    e.register_fn("validate", |f: &mut FitH, d: DataH| -> R<Map> {
        let outputs = f.report.outputs.clone();
        validate_on(f, &d, &outputs)
    });
    e.register_fn("validate", |f: &mut FitH, d: DataH, outputs: Array| -> R<Map> {
        let outputs = strings(&Dynamic::from(outputs), "validate: outputs")?;
        validate_on(f, &d, &outputs)
    });
    let c = ctx.clone();
    e.register_fn("write_model", move |f: &mut FitH, file: &str| -> R<()> {
        let note = format!(
            "The polynomial below was identified by a script's fit from {}.",
            f.report.fitted.join(", ")
        );
        lift(c.write_file(file, |p| model_file::write_fitted(&f.template, &f.poly, p, &note)))
    });
    let c = ctx.clone();
    e.register_fn("write_report", move |f: &mut FitH, stem: &str| -> R<()> {
        let json = f.report.to_json();
        let text = f.report.to_text();
        lift(c.write_file(&format!("{stem}.json"), |p| crate::sim::record::write_text(p, &json)))?;
        lift(c.write_file(&format!("{stem}.txt"), |p| crate::sim::record::write_text(p, &text)))?;
        for (k, v) in f.report.validation.iter().enumerate() {
            let stem_k = format!("{stem}_prediction_{}", k + 1);
            let files = lift(c.write_file(&format!("{stem_k}.png"), |p| {
                validate::plot_validation(v, &p.with_extension(""))
            }))?;
            for p in files {
                c.wrote(p);
            }
        }
        Ok(())
    });
    e.register_fn("report", |f: &mut FitH| f.report.to_text());
    e.register_fn("theil", |z: Array, y: Array| -> R<f64> {
        let z = super::convert::numbers(&Dynamic::from(z), "theil")?;
        let y = super::convert::numbers(&Dynamic::from(y), "theil")?;
        if z.len() != y.len() {
            return fail("theil: the two arrays differ in length");
        }
        Ok(validate::theil(&z, &y))
    });
    let _ = array;
}
