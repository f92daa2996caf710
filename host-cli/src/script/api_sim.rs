//! Simulations in scripts: the open- and closed-loop shells, controllers built from blocks or a
//! script closure, the engine-only shell, and results.

use super::api_aircraft::{signal_id, AircraftH, OpPoint};
use super::closer::LoopCloser;
use super::convert::{array, fail, finite, lift, num_opt, numbers, only_keys, str_opt, strings, R};
use super::sim_handle::{default_record, progress_bar, resolved, OutputsH, ResultsH, SimH};
use super::Context;
use crate::dispatch;
use crate::model::{control_index, Model};
use crate::sim::controller::{ActuatorSpec, BlockSpec, ControllerSpec, LawSpec};
use crate::sim::file_law::FileLawSpec;
use crate::sim::signal::HostSignal;
use crate::sim::{columns, simulate, ClosureController, Method, SimSpec, TurbulenceSpec};
use dasmat_core::outputs::{Outputs, SignalId, SIGNALS};
use dasmat_core::turbulence::{AirspeedMode, DrydenParameters, Intensity, Severity};
use dasmat_core::wind::{AnyWind, ConstantWind, Downburst, Profile, ProfileWind};
use rhai::{Array, Dynamic, Engine, FnPtr, Map, NativeCallContext};
use std::sync::Arc;

/// A chain of blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockH(pub Vec<BlockSpec>);

/// A controller being set up.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerH(pub ControllerSpec);

struct ScriptController<'a, 'b> {
    ctx: &'a NativeCallContext<'b>,
    f: FnPtr,
    period: f64,
    controls: Vec<String>,
}

impl ClosureController for ScriptController<'_, '_> {
    fn period(&self) -> f64 {
        self.period
    }
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, dev: &mut [f64]) -> Result<(), String> {
        let r: Dynamic = self
            .f
            .call_within_context(self.ctx, (t, OutputsH(Arc::new(*outputs))))
            .map_err(|e| super::describe("controller closure", &e))?;
        let m = r
            .read_lock::<Map>()
            .ok_or("the controller closure must return a map of control deviations, e.g. #{ deltae: 0.01 }")?;
        for (k, v) in m.iter() {
            let i = self.controls.iter().position(|c| c == k.as_str()).ok_or_else(|| {
                let all: Vec<&str> = self.controls.iter().map(String::as_str).collect();
                format!(
                    "controller returned unknown control `{k}`{}",
                    crate::names::suggest(k, &all)
                )
            })?;
            dev[i] = super::convert::num(v, k).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

fn run_sim(ctx: &Context, call: &NativeCallContext, sim: &SimH, t_end: f64) -> R<ResultsH> {
    // The streamed file's folders checked again now that it is opened (a link may have been
    // put on the way since `record_to`).
    if let Some(p) = &sim.spec.stream_to {
        if let Ok(rel) = p.strip_prefix(&ctx.out_dir) {
            lift(crate::fileio::paths::no_links(
                &ctx.out_dir,
                rel,
                &rel.display().to_string(),
            ))?;
        }
    }
    let mut sim = sim.clone();
    sim.spec.t_end = t_end;
    let steps = (t_end / sim.spec.dt).max(1.0) as u64;
    let pb = progress_bar(ctx, steps, "simulating");
    let mut link_stats = None;
    let started = std::time::SystemTime::now();
    // Where a failed streamed run left its samples (a `.partial` this run wrote).
    let partial_hint = |e: Box<rhai::EvalAltResult>| -> Box<rhai::EvalAltResult> {
        let partial = sim
            .spec
            .stream_to
            .as_deref()
            .map(crate::fileio::partial_path)
            .filter(|p| {
                std::fs::metadata(p)
                    .and_then(|m| m.modified())
                    .is_ok_and(|m| m >= started)
            });
        match &partial {
            Some(p) => format!(
                "{}; the samples recorded before the failure are in {} (incomplete)",
                match &*e {
                    rhai::EvalAltResult::ErrorRuntime(v, _) => v.to_string(),
                    other => other.to_string(),
                },
                p.display()
            )
            .into(),
            None => e,
        }
    };
    let rec = (|| -> R<crate::sim::record::Recording> {
        Ok(dispatch!(&sim.ac, ac => {
            let ac = ac.as_ref();
            let spec = lift(resolved(ac, &sim))?;
            let progress = |f: f64| pb.set_position((f * steps as f64) as u64);
            match &sim.closer {
                LoopCloser::Link(link) => {
                    let (rec, stats) = lift(super::api_link::run_link(ctx, ac, &spec, &sim, link, &progress, &pb))?;
                    link_stats = Some(Arc::new(stats));
                    rec
                }
                LoopCloser::Mavlink(mav) => {
                    let (rec, stats) = lift(super::api_mavlink::run_mavlink(ctx, ac, &spec, &sim, mav, &progress))?;
                    link_stats = Some(Arc::new(stats));
                    rec
                }
                LoopCloser::ArduPilot(ap) => {
                    let (rec, stats) = lift(super::api_ardupilot::run_ardupilot(ctx, ac, &spec, &sim, ap, &progress))?;
                    link_stats = Some(Arc::new(stats));
                    rec
                }
                LoopCloser::Closure(period, f) => {
                    let mut c = ScriptController {
                        ctx: call,
                        f: f.clone(),
                        period: *period,
                        controls: ac.controls().iter().map(|c| c.name.to_string()).collect(),
                    };
                    lift(simulate(ac, &spec, Some(&mut c), &progress))?
                }
                LoopCloser::Open | LoopCloser::Native(_) => lift(simulate(ac, &spec, None, &progress))?,
            }
        }))
    })()
    .map_err(partial_hint)?;
    pb.finish_and_clear();
    let rec = match &sim.sensors {
        Some(set) => lift(crate::sim::sensors::measure(&rec, set))?,
        None => rec,
    };
    if let Some(p) = &rec.streamed {
        ctx.wrote(p.clone());
    }
    // Leaving the aircraft's data envelope is said, not only flagged in a column.
    if let Some(s) = rec.envelope.summary() {
        eprintln!("warning: {s}");
    }
    let rec = Arc::new(rec);
    if let Ok(mut runs) = ctx.runs.lock() {
        if let Some(runs) = runs.as_mut() {
            runs.push(rec.clone());
        }
    }
    Ok(ResultsH(rec, link_stats))
}

fn chain(v: &Dynamic, what: &str) -> R<Vec<BlockSpec>> {
    if let Some(b) = v.read_lock::<BlockH>() {
        return Ok(b.0.clone());
    }
    if let Some(a) = v.read_lock::<Array>() {
        let mut out = vec![];
        for (i, x) in a.iter().enumerate() {
            out.extend(chain(x, &format!("{what}[{i}]"))?);
        }
        return Ok(out);
    }
    fail(format!(
        "{what} must be a block (gain, pid, tf, first_order, …) or an array of blocks, got {}",
        v.type_name()
    ))
}

fn block(b: BlockSpec) -> BlockH {
    BlockH(vec![b])
}

fn wind_field(m: &Map) -> R<AnyWind<f64>> {
    let w = "wind_field";
    let kind = str_opt(m, "kind", w)?
        .ok_or("wind_field: give the kind: \"constant\", \"boundary_layer\", \"log\", \"power\" or \"downburst\"")?;
    let from = num_opt(m, "from", w)?.unwrap_or(0.0);
    let ground = num_opt(m, "ground", w)?.unwrap_or(0.0);
    let need =
        |k: &str| -> R<f64> { num_opt(m, k, w)?.ok_or_else(|| format!("wind_field \"{kind}\": give `{k}`").into()) };
    let profile = |p: Profile<f64>| {
        AnyWind::Profile(ProfileWind {
            profile: p,
            from_direction: from,
            ground_altitude: ground,
        })
    };
    Ok(match kind.as_str() {
        "none" => {
            only_keys(m, &["kind"], w)?;
            AnyWind::Zero
        }
        "constant" => {
            only_keys(m, &["kind", "speed", "from"], w)?;
            AnyWind::Constant(ConstantWind::from_direction(need("speed")?, from))
        }
        "boundary_layer" => {
            only_keys(m, &["kind", "from", "ground"], w)?;
            profile(Profile::FdcBoundaryLayer)
        }
        "log" => {
            only_keys(m, &["kind", "speed", "height", "z0", "from", "ground"], w)?;
            let (z0, h) = (need("z0")?, need("height")?);
            if !(z0 > 0.0 && h > z0) {
                return fail("wind_field \"log\": need 0 < z0 < height");
            }
            profile(Profile::Logarithmic {
                v_ref: need("speed")?,
                h_ref: h,
                z0,
            })
        }
        "power" => {
            only_keys(m, &["kind", "speed", "height", "exponent", "from", "ground"], w)?;
            let h = need("height")?;
            if h <= 0.0 {
                return fail("wind_field \"power\": the reference height must be positive");
            }
            profile(Profile::Power {
                v_ref: need("speed")?,
                h_ref: h,
                exponent: need("exponent")?,
            })
        }
        "downburst" => {
            only_keys(
                m,
                &[
                    "kind",
                    "x",
                    "y",
                    "radius",
                    "z_star",
                    "epsilon",
                    "max_outflow",
                    "ground",
                    "speed",
                    "from",
                ],
                w,
            )?;
            let (r, zs, ep, um) = (need("radius")?, need("z_star")?, need("epsilon")?, need("max_outflow")?);
            if !(r > 0.0 && ep > 0.0 && zs > ep) {
                return fail("wind_field \"downburst\": need radius > 0 and z_star > epsilon > 0");
            }
            let d = Downburst::with_max_outflow(need("x")?, need("y")?, ground, r, zs, ep, um);
            AnyWind::Downburst(
                d,
                ConstantWind::from_direction(num_opt(m, "speed", w)?.unwrap_or(0.0), from),
            )
        }
        o => {
            let all = ["none", "constant", "boundary_layer", "log", "power", "downburst"];
            return fail(format!(
                "wind_field: unknown kind `{o}`{}; use one of {}",
                crate::names::suggest(o, &all),
                all.join(", ")
            ));
        }
    })
}

fn turbulence(m: &Map) -> R<TurbulenceSpec> {
    let w = "turbulence";
    only_keys(
        m,
        &["severity", "wind20", "sigma", "scale", "airspeed", "seed", "ground"],
        w,
    )?;
    let intensity = match (
        str_opt(m, "severity", w)?,
        num_opt(m, "wind20", w)?,
        m.get("sigma"),
        m.get("scale"),
    ) {
        (Some(s), None, None, None) => Intensity::Severity(match s.as_str() {
            "light" => Severity::Light,
            "moderate" => Severity::Moderate,
            "severe" => Severity::Severe,
            o => {
                return fail(format!(
                    "turbulence: severity must be \"light\", \"moderate\" or \"severe\", got \"{o}\""
                ))
            }
        }),
        (None, Some(w20), None, None) => Intensity::Wind20(w20),
        (None, None, Some(s), Some(l)) => {
            let (s, l) = (numbers(s, "turbulence.sigma")?, numbers(l, "turbulence.scale")?);
            let (Ok(sigma), Ok(length)) = (<[f64; 3]>::try_from(s.as_slice()), <[f64; 3]>::try_from(l.as_slice()))
            else {
                return fail("turbulence: sigma and scale are [u, v, w] triples (m/s, m)");
            };
            if sigma.iter().any(|x| *x < 0.0) || length.iter().any(|x| *x <= 0.0) {
                return fail("turbulence: sigma must not be negative, scale lengths must be positive");
            }
            Intensity::Given(DrydenParameters { sigma, length })
        }
        _ => return fail("turbulence: give severity, or wind20 (m/s), or both sigma and scale"),
    };
    let airspeed = match m.get("airspeed") {
        None => AirspeedMode::Actual,
        Some(v) if v.clone().into_string().is_ok_and(|s| s == "actual") => AirspeedMode::Actual,
        Some(v) => AirspeedMode::Fixed(finite(v, "turbulence.airspeed (m/s or \"actual\")")?),
    };
    let seed = match m.get("seed") {
        None => 1,
        Some(v) => v.as_int().map_err(|_| "turbulence: seed must be an integer")? as u64,
    };
    Ok(TurbulenceSpec {
        intensity,
        airspeed,
        seed,
        ground_altitude: num_opt(m, "ground", w)?.unwrap_or(0.0),
    })
}

/// Registers the simulation API.
/// A control-law file: in the script's folders, else below the built-in aircraft folder
/// (`f16/F16_gnc.dml`), by a relative path without `..` and not through links.
fn law_file_path(ctx: &Context, file: &str) -> Result<std::path::PathBuf, String> {
    match ctx.input_path(file) {
        Ok(p) => Ok(p),
        Err(first) => {
            let base = crate::aircraft::builtin_dir();
            let rel = std::path::Path::new(file);
            if rel.components().all(|c| matches!(c, std::path::Component::Normal(_))) {
                crate::fileio::paths::readable(&base, rel, file)?;
                let full = base.join(rel);
                if full.is_file() {
                    return Ok(full);
                }
            }
            Err(format!(
                "{first}, nor in the built-in aircraft folder ({})",
                base.display()
            ))
        }
    }
}

pub fn register(e: &mut Engine, ctx: Arc<Context>) {
    e.register_type_with_name::<SimH>("Simulation");
    e.register_type_with_name::<BlockH>("Block");
    e.register_type_with_name::<ControllerH>("Controller");
    e.register_type_with_name::<ResultsH>("Results");
    e.register_type_with_name::<OutputsH>("Outputs");

    // Simulations.
    let c = ctx.clone();
    e.register_fn("simulation", move |a: AircraftH, op: OpPoint| -> R<SimH> {
        op.check_for(&a.0)?;
        let record = default_record(&a.0);
        let mut spec = SimSpec::new(op.x.clone(), op.u.clone());
        spec.wind = c.default_wind;
        spec.turbulence = c.default_turbulence;
        Ok(SimH {
            spec,
            ac: a.0,
            record,
            record_dt: 0.0,
            stop: vec![],
            closer: LoopCloser::Open,
            sensors: None,
        })
    });
    e.register_fn("input", |s: &mut SimH, control: &str, sig: HostSignal| -> R<()> {
        let i = dispatch!(&s.ac, ac => lift(control_index(ac.controls(), control).map_err(|m| format!("input: {m}"))))?;
        if s.closer.is_flight_computer() {
            return fail(format!(
                "input: this simulation's loop is closed by {}, which produces every control itself: fly the manoeuvre from the flight computer (its scenario commands), or give the input to a simulation without it",
                s.closer.describe()
            ));
        }
        s.spec.inputs.push((i, sig));
        Ok(())
    });
    e.register_fn("integrator", |s: &mut SimH, method: &str, dt: Dynamic| -> R<()> {
        let dt = finite(&dt, "integrator: step")?;
        if dt <= 0.0 {
            return fail(format!("integrator: the step must be positive, got {dt}"));
        }
        s.spec.method = match method {
            "rk4" => Method::Rk4,
            "euler" => Method::Euler,
            "dp54" => Method::Dp54 { rtol: 1e-8 },
            o => {
                return fail(format!(
                    "integrator: unknown method `{o}`{}; use \"rk4\", \"euler\" or \"dp54\"",
                    crate::names::suggest(o, &["rk4", "euler", "dp54"])
                ))
            }
        };
        s.spec.dt = dt;
        Ok(())
    });
    e.register_fn(
        "integrator",
        |s: &mut SimH, method: &str, dt: Dynamic, rtol: Dynamic| -> R<()> {
            if method != "dp54" {
                return fail("integrator: a tolerance applies to \"dp54\" only");
            }
            let (dt, rtol) = (
                finite(&dt, "integrator: output interval")?,
                finite(&rtol, "integrator: rtol")?,
            );
            if dt <= 0.0 || rtol <= 0.0 {
                return fail("integrator: the output interval and the tolerance must be positive");
            }
            s.spec.method = Method::Dp54 { rtol };
            s.spec.dt = dt;
            Ok(())
        },
    );
    e.register_fn("record", |s: &mut SimH, names: Dynamic| -> R<()> {
        s.record = strings(&names, "record: names")?;
        dispatch!(&s.ac, ac => lift(columns(ac.as_ref(), &s.record)))?;
        Ok(())
    });
    e.register_fn("record", |s: &mut SimH, names: Dynamic, dt: Dynamic| -> R<()> {
        s.record = strings(&names, "record: names")?;
        dispatch!(&s.ac, ac => lift(columns(ac.as_ref(), &s.record)))?;
        let dt = finite(&dt, "record: interval")?;
        if dt <= 0.0 {
            return fail("record: the interval must be positive");
        }
        s.record_dt = dt;
        Ok(())
    });
    let c = ctx.clone();
    e.register_fn("record_to", move |s: &mut SimH, file: &str| -> R<()> {
        if !file.to_ascii_lowercase().ends_with(".csv") {
            return fail(format!("record_to: the file must end in .csv, got `{file}`"));
        }
        s.spec.stream_to = Some(lift(c.output_path(file))?);
        Ok(())
    });
    e.register_fn("stop_when", |s: &mut SimH, name: &str, op: &str, v: Dynamic| -> R<()> {
        let above = match op {
            ">" => true,
            "<" => false,
            o => return fail(format!("stop_when: the comparison must be \">\" or \"<\", got \"{o}\"")),
        };
        let v = finite(&v, "stop_when: value")?;
        dispatch!(&s.ac, ac => lift(columns(ac.as_ref(), &[name.to_string()]).map_err(|m| format!("stop_when: {m}"))))?;
        s.stop.push((name.to_string(), above, v, format!("{name} {op} {v}")));
        Ok(())
    });
    e.register_fn("wind", |s: &mut SimH, speed: Dynamic, from: Dynamic| -> R<()> {
        s.spec.wind = AnyWind::Constant(ConstantWind::from_direction(
            finite(&speed, "wind: speed (m/s)")?,
            finite(&from, "wind: direction it blows from (rad)")?,
        ));
        Ok(())
    });
    e.register_fn("wind_field", |s: &mut SimH, m: Map| -> R<()> {
        s.spec.wind = wind_field(&m)?;
        Ok(())
    });
    e.register_fn("turbulence", |s: &mut SimH, m: Map| -> R<()> {
        s.spec.turbulence = Some(turbulence(&m)?);
        Ok(())
    });
    e.register_fn("controller", |s: &mut SimH, c: ControllerH| -> R<()> {
        s.close_loop(LoopCloser::Native(c.0))
    });
    e.register_fn("controller", |s: &mut SimH, period: Dynamic, f: FnPtr| -> R<()> {
        let p = finite(&period, "controller: period")?;
        if p <= 0.0 {
            return fail("controller: the period must be positive");
        }
        s.close_loop(LoopCloser::Closure(p, f))
    });
    let c = ctx.clone();
    e.register_fn(
        "run",
        move |call: NativeCallContext, s: &mut SimH, t_end: Dynamic| -> R<ResultsH> {
            run_sim(&c, &call, s, finite(&t_end, "run: end time")?)
        },
    );

    // The engine-only shell.
    e.register_fn("engine_run", |a: AircraftH, op: OpPoint, inputs: Map, t_end: Dynamic, dt: Dynamic| -> R<ResultsH> {
        op.check_for(&a.0)?;
        let (t_end, dt) = (finite(&t_end, "engine_run: end time")?, finite(&dt, "engine_run: step")?);
        dispatch!(&a.0, ac => {
            let ac = ac.as_ref();
            let mut ins = vec![];
            for (k, v) in inputs.iter() {
                let i = lift(control_index(ac.controls(), k).map_err(|m| format!("engine_run: {m}")))?;
                let s = v.read_lock::<HostSignal>().ok_or(format!("engine_run: the input for {k} must be a signal"))?.clone();
                ins.push((i, s));
            }
            Ok(ResultsH(Arc::new(lift(crate::sim::engine::engine_run(ac, &op.x, &op.u, &ins, t_end, dt))?), None))
        })
    });

    // Blocks.
    e.register_fn("gain", |k: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::Gain(finite(&k, "gain")?)))
    });
    e.register_fn("saturation", |lo: Dynamic, hi: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::Saturation(
            finite(&lo, "saturation: lo")?,
            finite(&hi, "saturation: hi")?,
        )))
    });
    e.register_fn("rate_limit", |r: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::RateLimit(finite(&r, "rate_limit")?)))
    });
    let pid = |kp: &Dynamic, ki: &Dynamic, kd: &Dynamic, tf: f64| -> R<BlockH> {
        Ok(block(BlockSpec::Pid {
            kp: finite(kp, "pid: kp")?,
            ki: finite(ki, "pid: ki")?,
            kd: finite(kd, "pid: kd")?,
            tf,
            limits: None,
        }))
    };
    e.register_fn("pid", move |kp: Dynamic, ki: Dynamic, kd: Dynamic| {
        pid(&kp, &ki, &kd, 0.05)
    });
    e.register_fn(
        "pid",
        move |kp: Dynamic, ki: Dynamic, kd: Dynamic, tf: Dynamic| -> R<BlockH> {
            pid(&kp, &ki, &kd, finite(&tf, "pid: derivative filter time constant")?)
        },
    );
    e.register_fn("lead_lag", |k: Dynamic, t1: Dynamic, t2: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::LeadLag {
            k: finite(&k, "lead_lag: k")?,
            t1: finite(&t1, "lead_lag: t1")?,
            t2: finite(&t2, "lead_lag: t2")?,
        }))
    });
    e.register_fn("tf", |num: Dynamic, den: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::Tf {
            num: numbers(&num, "tf: numerator")?,
            den: numbers(&den, "tf: denominator")?,
        }))
    });
    e.register_fn("ss", |a: Dynamic, b: Dynamic, c: Dynamic, d: Dynamic| -> R<BlockH> {
        let rows = a.read_lock::<Array>().ok_or("ss: A must be an array of rows")?.clone();
        let a = rows
            .iter()
            .enumerate()
            .map(|(i, r)| numbers(r, &format!("ss: A[{i}]")))
            .collect::<R<Vec<_>>>()?;
        Ok(block(BlockSpec::StateSpace {
            a,
            b: numbers(&b, "ss: B")?,
            c: numbers(&c, "ss: C")?,
            d: finite(&d, "ss: D")?,
        }))
    });
    e.register_fn("first_order", |tau: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::FirstOrder {
            tau: finite(&tau, "first_order: tau")?,
            limits: None,
            rate: None,
        }))
    });
    e.register_fn("second_order", |wn: Dynamic, z: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::SecondOrder {
            wn: finite(&wn, "second_order: wn")?,
            zeta: finite(&z, "second_order: zeta")?,
            limits: None,
            rate: None,
        }))
    });
    e.register_fn("delay", |s: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::Delay(finite(&s, "delay (s)")?)))
    });
    e.register_fn("schedule", |source: &str, at: Dynamic, gains: Dynamic| -> R<BlockH> {
        Ok(block(BlockSpec::Schedule {
            source: source.into(),
            at: numbers(&at, "schedule: breakpoints")?,
            gains: numbers(&gains, "schedule: gains")?,
        }))
    });
    e.register_fn("limits", |b: BlockH, lo: Dynamic, hi: Dynamic| -> R<BlockH> {
        let (lo, hi) = (finite(&lo, "limits: lo")?, finite(&hi, "limits: hi")?);
        let mut v = b.0;
        match v.last_mut() {
            Some(
                BlockSpec::Pid { limits, .. }
                | BlockSpec::FirstOrder { limits, .. }
                | BlockSpec::SecondOrder { limits, .. },
            ) => *limits = Some((lo, hi)),
            _ => v.push(BlockSpec::Saturation(lo, hi)),
        }
        Ok(BlockH(v))
    });
    e.register_fn("rate_limit", |b: BlockH, r: Dynamic| -> R<BlockH> {
        let r = finite(&r, "rate_limit")?;
        let mut v = b.0;
        match v.last_mut() {
            Some(BlockSpec::FirstOrder { rate, .. } | BlockSpec::SecondOrder { rate, .. }) => *rate = Some(r),
            _ => v.push(BlockSpec::RateLimit(r)),
        }
        Ok(BlockH(v))
    });
    e.register_fn("then", |a: BlockH, b: BlockH| -> BlockH {
        BlockH(a.0.into_iter().chain(b.0).collect())
    });
    e.register_fn("chain", |v: Array| -> R<BlockH> {
        Ok(BlockH(chain(&Dynamic::from_array(v), "chain")?))
    });

    // Controllers.
    e.register_fn("controller", |period: Dynamic| -> R<ControllerH> {
        let p = finite(&period, "controller: period")?;
        if p <= 0.0 {
            return fail("controller: the period must be positive");
        }
        Ok(ControllerH(ControllerSpec {
            period: p,
            ..Default::default()
        }))
    });
    e.register_fn("reference", |c: &mut ControllerH, name: &str, s: HostSignal| {
        c.0.references.push((name.into(), s))
    });
    e.register_fn("reference", |c: &mut ControllerH, name: &str, v: Dynamic| -> R<()> {
        let v = finite(&v, "reference: value")?;
        c.0.references.push((
            name.into(),
            HostSignal::Basic(dasmat_core::signals::Signal::Constant { value: v }),
        ));
        Ok(())
    });
    // A reference relative to the trim: the output's value at the trim plus the signal
    // (`c.reference_from_trim("theta_ref", "theta", step(2.0, deg(5.0)))`: θ 5° above trim).
    e.register_fn(
        "reference_from_trim",
        |c: &mut ControllerH, name: &str, output: &str, s: HostSignal| -> R<()> {
            lift(signal_id(output).map_err(|m| format!("reference_from_trim: {m}")))?;
            c.0.references.push((name.into(), s));
            c.0.relative.push((name.into(), output.into()));
            Ok(())
        },
    );
    e.register_fn("sensor", |c: &mut ControllerH, name: &str, b: Dynamic| -> R<()> {
        lift(signal_id(name).map_err(|m| format!("sensor: {m}")))?;
        c.0.sensors.push((name.into(), chain(&b, "sensor model")?));
        Ok(())
    });
    e.register_fn(
        "law",
        |c: &mut ControllerH, name: &str, b: Dynamic, inputs: Map| -> R<()> {
            let inputs = inputs
                .iter()
                .map(|(k, v)| Ok((k.to_string(), finite(v, &format!("law {name}: gain of {k}"))?)))
                .collect::<R<Vec<_>>>()?;
            if inputs.is_empty() {
                return fail(format!(
                    "law {name}: give its inputs as a map of source: gain, e.g. #{{ theta_ref: 1.0, theta: -1.0 }}"
                ));
            }
            c.0.laws.push(LawSpec {
                name: name.into(),
                inputs,
                blocks: chain(&b, &format!("law {name}"))?,
            });
            Ok(())
        },
    );
    e.register_fn(
        "actuator",
        |c: &mut ControllerH, control: &str, source: &str, b: Dynamic| -> R<()> {
            c.0.actuators.push(ActuatorSpec {
                control: control.into(),
                source: source.into(),
                blocks: chain(&b, "actuator model")?,
                absolute: false,
            });
            Ok(())
        },
    );
    e.register_fn("actuator", |c: &mut ControllerH, control: &str, source: &str| {
        c.0.actuators.push(ActuatorSpec {
            control: control.into(),
            source: source.into(),
            blocks: vec![],
            absolute: false,
        });
    });
    // An actuator whose source is the whole command (a file law's surface deflection), not a
    // deviation from the trim value.
    e.register_fn(
        "actuator_absolute",
        |c: &mut ControllerH, control: &str, source: &str| {
            c.0.actuators.push(ActuatorSpec {
                control: control.into(),
                source: source.into(),
                blocks: vec![],
                absolute: true,
            });
        },
    );
    e.register_fn(
        "actuator_absolute",
        |c: &mut ControllerH, control: &str, source: &str, b: Dynamic| -> R<()> {
            c.0.actuators.push(ActuatorSpec {
                control: control.into(),
                source: source.into(),
                blocks: chain(&b, "actuator model")?,
                absolute: true,
            });
            Ok(())
        },
    );
    // A control law from a DAVE-ML file: `c.law_file("gnc", "f16/F16_gnc.dml",
    // #{ bind: #{ altMsl: "H", ... }, set: #{ apOn: 1.0, ... } })`; its outputs are `gnc.varID`.
    let law_ctx = ctx.clone();
    e.register_fn(
        "law_file",
        move |c: &mut ControllerH, name: &str, file: &str, m: Map| -> R<()> {
            let what = format!("law_file `{name}`");
            for k in m.keys() {
                if !["bind", "set", "trim"].contains(&k.as_str()) {
                    return fail(format!(
                        "{what}: unknown key `{k}`; the keys are bind (varID: source), set (varID: value) and trim (input varID: output varID)"
                    ));
                }
            }
            let mut bind = vec![];
            if let Some(b) = m.get("bind") {
                let b = b
                    .clone()
                    .try_cast::<Map>()
                    .ok_or_else(|| format!("{what}: bind must be a map of varID: source name"))?;
                for (k, v) in b {
                    let src = v
                        .into_string()
                        .map_err(|_| format!("{what}: bind.{k} must be the name of a signal, reference or law output"))?;
                    bind.push((k.to_string(), src));
                }
            }
            let mut set = vec![];
            if let Some(b) = m.get("set") {
                let b = b
                    .clone()
                    .try_cast::<Map>()
                    .ok_or_else(|| format!("{what}: set must be a map of varID: value (in the variable's unit)"))?;
                for (k, v) in b {
                    set.push((k.to_string(), finite(&v, &format!("{what}: set.{k}"))?));
                }
            }
            let mut trim = vec![];
            if let Some(b) = m.get("trim") {
                let b = b
                    .clone()
                    .try_cast::<Map>()
                    .ok_or_else(|| format!("{what}: trim must be a map of input varID: output varID"))?;
                for (k, v) in b {
                    let out = v
                        .into_string()
                        .map_err(|_| format!("{what}: trim.{k} must name an output of the file"))?;
                    trim.push((k.to_string(), out));
                }
            }
            let path = lift(law_file_path(&law_ctx, file).map_err(|m| format!("{what}: {m}")))?;
            if c.0.file_laws.iter().any(|l| l.name == name) {
                return fail(format!("{what}: the controller has a file law of that name already"));
            }
            c.0.file_laws.push(FileLawSpec {
                name: name.into(),
                path,
                bind,
                set,
                trim,
            });
            Ok(())
        },
    );

    // Outputs inside a closure controller: y["theta"] and y.theta.
    e.register_indexer_get(|o: &mut OutputsH, name: &str| -> R<f64> { Ok(o.0.get(lift(signal_id(name))?)) });
    for s in SIGNALS {
        let id: SignalId = s.id;
        e.register_get(s.name, move |o: &mut OutputsH| o.0.get(id));
    }

    // Results.
    e.register_fn("get", |r: &mut ResultsH, name: &str| -> R<Array> {
        Ok(array(lift(r.0.get(name))?))
    });
    e.register_get("time", |r: &mut ResultsH| array(&r.0.time));
    // When and how far the run left the data envelope: #{ left, first_time_s, what, samples,
    // samples_outside, furthest: [#{ name, unit, limit, value }] }.
    e.register_fn("envelope", |r: &mut ResultsH| -> Dynamic {
        rhai::serde::to_dynamic(r.0.envelope.to_json()).unwrap_or(Dynamic::UNIT)
    });
    e.register_get("names", |r: &mut ResultsH| -> Array {
        r.0.names.iter().map(|n| Dynamic::from(n.clone())).collect()
    });
    e.register_get("ended", |r: &mut ResultsH| r.0.ended.clone());
    e.register_get("len", |r: &mut ResultsH| r.0.len() as i64);
    let stat = |f: fn(&[f64]) -> f64| move |r: &mut ResultsH, name: &str| -> R<f64> { Ok(f(lift(r.0.get(name))?)) };
    // The last sample is kept even when the run streamed its samples to a file.
    e.register_fn("last", |r: &mut ResultsH, name: &str| -> R<f64> {
        Ok(lift(r.0.last_sample(name))?.last().copied().unwrap_or(f64::NAN))
    });
    e.register_fn("first", stat(|v| v.first().copied().unwrap_or(f64::NAN)));
    e.register_fn("max", stat(|v| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)));
    e.register_fn("min", stat(|v| v.iter().cloned().fold(f64::INFINITY, f64::min)));
    e.register_fn("mean", stat(|v| v.iter().sum::<f64>() / v.len().max(1) as f64));
    e.register_fn(
        "rms",
        stat(|v| (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()),
    );
    e.register_fn("at", |r: &mut ResultsH, name: &str, t: Dynamic| -> R<f64> {
        let t = finite(&t, "at: time")?;
        let col = lift(r.0.get(name))?;
        let ts = &r.0.time;
        if r.0.is_empty() {
            return fail("at: the results are empty");
        }
        Ok(HostSignal::Table(ts.clone(), col.to_vec()).value(t))
    });
    let c = ctx.clone();
    e.register_fn("write_csv", move |r: &mut ResultsH, file: &str| -> R<()> {
        lift(c.write_file(file, |p| r.0.write_csv(p)))
    });
    let c = ctx;
    e.register_fn("write_json", move |r: &mut ResultsH, file: &str| -> R<()> {
        lift(c.write_file(file, |p| r.0.write_json(p)))
    });
}
