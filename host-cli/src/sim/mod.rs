//! The operating shells: open loop (inputs → aircraft → outputs) and closed loop (references →
//! controller → actuators → aircraft → sensors), on one native loop generic over the aircraft.
//!
//! Time is t_k = k·dt (computed, not accumulated). Open-loop inputs are functions of time; the
//! fixed-step integrators hold them over each step at their value at the step's start (zero-
//! order hold on the step grid), the adaptive one evaluates them at every stage. A controller's
//! outputs are held between its samples.
//! Recording samples the state and the observation outputs every `record_every` steps.

pub mod batch;
pub mod controller;
pub mod engine;
pub mod file_law;
pub mod record;
pub mod sensors;
pub mod signal;

use crate::model::Model;
use controller::{Controller, ControllerSpec};
use dasmat_core::frames::{body_velocity, EulerAngles};
use dasmat_core::integrators::{euler_step, rk4_step, DormandPrince54};
use dasmat_core::math::Vec3;
use dasmat_core::outputs::{Outputs, SignalId};
use dasmat_core::random::Rng;
use dasmat_core::turbulence::{AirspeedMode, Dryden, GustTrack, Intensity, Turbulence};
use dasmat_core::wind::{body_wind, AnyWind, WindField, WindInput};
use record::Recording;
use signal::HostSignal;

/// Integration method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Forward Euler.
    Euler,
    /// Classical Runge–Kutta.
    Rk4,
    /// Dormand–Prince 5(4), adaptive within each output interval, with this relative tolerance.
    Dp54 {
        /// Relative tolerance (absolute: 1e-3 of it).
        rtol: f64,
    },
}

/// What a column of the recording holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Column {
    /// An observation output.
    Output(SignalId),
    /// A control input (its actual value).
    Control(usize),
    /// An engine state (index from 12).
    EngineState(usize),
}

/// A condition that ends a run: the column's value goes above (or below) a threshold.
#[derive(Clone, Debug, PartialEq)]
pub struct StopCondition {
    /// The watched value.
    pub column: Column,
    /// True: stop when it exceeds `value`; false: when it falls below.
    pub above: bool,
    /// The threshold.
    pub value: f64,
    /// The condition as the script wrote it (for the recording's `ended`).
    pub text: String,
}

/// A closure controller: called at its period with the time and the outputs, it sets control
/// deviations (from trim) through `set(index, value)`.
pub trait ClosureController {
    /// Control period (s).
    fn period(&self) -> f64;
    /// One sample.
    fn call(&mut self, t: f64, outputs: &Outputs<f64>, deviations: &mut [f64]) -> Result<(), String>;
}

/// A simulation run, fully described.
#[derive(Clone, Debug)]
pub struct SimSpec {
    /// Initial state.
    pub x0: Vec<f64>,
    /// Trim (base) controls.
    pub u0: Vec<f64>,
    /// Open-loop inputs added to the controls: (control index, signal).
    pub inputs: Vec<(usize, HostSignal)>,
    /// Integration method.
    pub method: Method,
    /// Step (s); for Dp54 the output interval.
    pub dt: f64,
    /// End time (s).
    pub t_end: f64,
    /// Recorded columns.
    pub record: Vec<Column>,
    /// Record every this many steps.
    pub record_every: usize,
    /// Stop conditions.
    pub stop: Vec<StopCondition>,
    /// The wind field.
    pub wind: AnyWind<f64>,
    /// Turbulence, if any.
    pub turbulence: Option<TurbulenceSpec>,
    /// A native controller.
    pub controller: Option<ControllerSpec>,
    /// A sink fed as the run goes (FlightGear's view, …).
    pub stream: Option<Stream>,
    /// Stream the recorded samples to this CSV file as the run goes (bounded memory; see
    /// [`record::CsvStream`]) instead of keeping them.
    pub stream_to: Option<std::path::PathBuf>,
}

/// Something that follows a run as it goes: a 3-D view, a telemetry stream.
pub trait Sink: Send {
    /// One sample: time (s), the outputs, and the controls applied.
    fn sample(&mut self, t: f64, outputs: &Outputs<f64>, controls: &[f64]) -> Result<(), String>;
}

/// A sink and how often it is fed.
#[derive(Clone)]
pub struct Stream {
    /// Feeding interval (s; rounded to whole steps).
    pub period: f64,
    /// The sink.
    pub sink: std::sync::Arc<std::sync::Mutex<dyn Sink>>,
}

impl std::fmt::Debug for Stream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Stream {{ period: {} }}", self.period)
    }
}

impl SimSpec {
    /// A run from (x0, u0), RK4 at 0.01 s, recording nothing yet.
    pub fn new(x0: Vec<f64>, u0: Vec<f64>) -> Self {
        Self {
            x0,
            u0,
            inputs: vec![],
            method: Method::Rk4,
            dt: 0.01,
            t_end: 10.0,
            record: vec![],
            record_every: 1,
            stop: vec![],
            wind: AnyWind::Zero,
            turbulence: None,
            controller: None,
            stream: None,
            stream_to: None,
        }
    }
}

/// Dryden turbulence for a run.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TurbulenceSpec {
    /// Intensities and scale lengths.
    pub intensity: Intensity,
    /// Fixed or actual airspeed for the filter coefficients.
    pub airspeed: AirspeedMode,
    /// Seed of the white noise.
    pub seed: u64,
    /// Ground altitude (m) for the height above ground.
    pub ground_altitude: f64,
}

/// Steps in `span` seconds at `dt`, when `span` is a whole multiple of `dt`.
pub fn whole_steps(span: f64, dt: f64, what: &str) -> Result<usize, String> {
    let n = (span / dt).round();
    if !(n.is_finite() && n >= 0.0) || ((n * dt - span).abs() > 1e-9 * span.abs().max(1.0)) {
        return Err(format!("{what} ({span} s) must be a whole multiple of the step {dt} s"));
    }
    Ok(n as usize)
}

/// A recorded column's name and unit as the recording and a batch's metrics show them: the
/// output's, the control's (`deltae`, rad) or the engine state's.
pub fn column_name_unit<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, col: &Column) -> (String, String) {
    match col {
        Column::Output(id) => (id.info().name.to_string(), id.info().unit.to_string()),
        Column::Control(c) => (ac.controls()[*c].name.to_string(), ac.controls()[*c].unit.to_string()),
        Column::EngineState(k) => (ac.state_name(*k).to_string(), ac.state_unit(*k).to_string()),
    }
}

/// Runs `spec` on `ac`. `progress(fraction)` is called about a hundred times.
pub fn simulate<A: Model<N, M>, const N: usize, const M: usize>(
    ac: &A,
    spec: &SimSpec,
    mut closure: Option<&mut dyn ClosureController>,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<Recording, String> {
    let x0: [f64; N] = spec
        .x0
        .as_slice()
        .try_into()
        .map_err(|_| format!("initial state needs {N} values, got {}", spec.x0.len()))?;
    // The used controls' values; unused slots (aircraft from files) stay 0.
    let m = ac.controls().len();
    if spec.u0.len() != m {
        return Err(format!("controls need {m} values, got {}", spec.u0.len()));
    }
    let u_trim: [f64; M] = core::array::from_fn(|i| spec.u0.get(i).copied().unwrap_or(0.0));
    let dt = spec.dt;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(format!("the step must be positive, got {dt}"));
    }
    if !(spec.t_end.is_finite() && spec.t_end >= 0.0) {
        return Err(format!(
            "the end time must be a non-negative number, got {}",
            spec.t_end
        ));
    }
    let steps = whole_steps(spec.t_end, dt, "the run length")?;
    let record_every = spec.record_every.max(1);
    // Memory (or disk) from what is actually recorded, checked before any work.
    let rows = (steps / record_every) as u64 + 2;
    record::check_size(steps as u64, rows, spec.record.len(), spec.stream_to.as_deref())?;
    let names: Vec<&str> = ac.controls().iter().map(|c| c.name).collect();
    let mut controller = match &spec.controller {
        Some(c) => Some(Controller::new(c, &names)?),
        None => None,
    };
    let ctl_every = match (&controller, &closure) {
        (Some(_), Some(_)) => return Err("a run has one controller: a native controller or a closure, not both".into()),
        (Some(c), None) => Some(whole_steps(c.period, dt, "the control period")?.max(1)),
        (None, Some(c)) => Some(whole_steps(c.period(), dt, "the control period")?.max(1)),
        (None, None) => None,
    };
    let calm = matches!(spec.wind, AnyWind::Zero);
    // The wind inputs at state x and time t: the field's wind in body axes plus the gusts.
    let wind_at = |x: &[f64; N], t: f64, gust: &WindInput<f64>| -> WindInput<f64> {
        let mut w = if calm {
            WindInput::CALM
        } else {
            let c_be = EulerAngles::new(x[6], x[7], x[8]).dcm_earth_to_body();
            let sample = spec.wind.sample(Vec3::new(x[9], x[10], -x[11]), t);
            body_wind(
                &sample,
                &c_be,
                Vec3::new(x[3], x[4], x[5]),
                body_velocity(x[0], x[1], x[2]),
            )
        };
        w.velocity += gust.velocity;
        w.rate += gust.rate;
        w.rotary += gust.rotary;
        w.gust += gust.gust;
        w
    };
    let mut turbulence = spec.turbulence.map(|t| {
        (
            Dryden::new(ac.span(), dt, t.airspeed, t.intensity, t.ground_altitude),
            Rng::new(t.seed),
        )
    });
    let mut track = GustTrack {
        dt,
        ..Default::default()
    };
    if let Some((d, rng)) = turbulence.as_mut() {
        Turbulence::<f64>::advance(d, dt, x0[0], x0[11], rng);
        track.from = d.gusts_now();
        track.to = track.from;
    }
    // Controls now: trim + open-loop inputs (controls without an actuator) + held controller
    // outputs.
    let open_at = |t: f64| -> [f64; M] {
        let mut d = [0.0; M];
        for (c, s) in &spec.inputs {
            d[*c] += s.value(t);
        }
        d
    };
    // Held between controller samples: the actuators' outputs (absolute control values) for the
    // controls they drive, the closure's deviations from trim for the others.
    let mut held = [0.0; M];
    let driven: [bool; M] = core::array::from_fn(|c| controller.as_ref().is_some_and(|k| k.drives(c)));
    let controls_at = |t: f64, held: &[f64; M]| -> [f64; M] {
        let open = open_at(t);
        core::array::from_fn(|c| {
            if driven[c] {
                held[c]
            } else {
                u_trim[c] + open[c] + held[c]
            }
        })
    };

    let mut rec = Recording::default();
    for col in &spec.record {
        let (name, unit) = column_name_unit(ac, col);
        rec.names.push(name);
        rec.units.push(unit);
        // In memory: room for every sample at once (a reservation: pages are only taken as
        // rows come, so a run stopped early costs no more), never grown by doubling.
        rec.data.push(Vec::with_capacity(if spec.stream_to.is_some() {
            1
        } else {
            rows as usize
        }));
    }
    if spec.stream_to.is_none() {
        rec.time.reserve_exact(rows as usize);
    }
    let mut stream = match &spec.stream_to {
        Some(p) => Some(record::CsvStream::create(p, &rec.names, &rec.units)?),
        None => None,
    };
    let mut row = vec![0.0; spec.record.len()];
    // One recorded sample: kept, or streamed (only the last one kept).
    let mut push = |rec: &mut Recording, t: f64, row: &[f64]| -> Result<(), String> {
        if let Some(s) = stream.as_mut() {
            s.row(t, row)?;
            rec.time.clear();
            rec.data.iter_mut().for_each(Vec::clear);
        }
        rec.time.push(t);
        for (c, v) in rec.data.iter_mut().zip(row) {
            c.push(*v);
        }
        Ok(())
    };
    let value = |col: &Column, x: &[f64; N], u: &[f64; M], o: &Outputs<f64>| match col {
        Column::Output(id) => o.get(*id),
        Column::Control(c) => u[*c],
        Column::EngineState(k) => x.get(*k).copied().unwrap_or(f64::NAN),
    };
    let observe = |t: f64, x: &[f64; N], u: &[f64; M], gust: &WindInput<f64>| -> Result<Outputs<f64>, String> {
        let e = ac
            .evaluate(x, u, &wind_at(x, t, gust))
            .map_err(|e| format!("t = {t:.4} s: {e}"))?;
        Ok(ac.observe(x, &e))
    };

    let mut x = x0;
    if let Some(c) = controller.as_mut() {
        let o = observe(0.0, &x, &u_trim, &track.at(0.0))?;
        c.reset(&o, &u_trim)?;
        for (k, h) in held.iter_mut().enumerate() {
            if driven[k] {
                *h = u_trim[k];
            }
        }
    }
    let dp = match spec.method {
        Method::Dp54 { rtol } => {
            if !(rtol.is_finite() && rtol > 0.0) {
                return Err(format!("dp54: the tolerance must be positive, got {rtol}"));
            }
            Some(DormandPrince54 {
                rtol,
                atol: rtol * 1e-3,
                h_min: 1e-9,
                h_max: dt,
                max_steps: 1_000_000_000,
            })
        }
        _ => None,
    };
    let stream_every = spec.stream.as_ref().map(|s| ((s.period / dt).round() as usize).max(1));
    let report_every = (steps / 100).max(1);
    rec.ended = "end".into();
    for k in 0..=steps {
        let t = k as f64 * dt;
        let need_ctl = ctl_every.is_some_and(|n| k % n == 0) && k < steps;
        let need_rec = k % record_every == 0 || k == steps;
        let need_stop = !spec.stop.is_empty();
        let need_stream = stream_every.is_some_and(|n| k % n == 0);
        if need_ctl || need_rec || need_stop || need_stream {
            let u_now = controls_at(t, &held);
            let o = observe(t, &x, &u_now, &track.at(0.0))?;
            if let (true, Some(s)) = (need_stream, &spec.stream) {
                s.sink
                    .lock()
                    .map_err(|_| "the stream's sink failed earlier".to_string())?
                    .sample(t, &o, &u_now)?;
            }
            if need_ctl {
                if let Some(c) = controller.as_mut() {
                    c.step(t, &o, &u_trim, &open_at(t), &mut held);
                } else if let Some(cl) = closure.as_deref_mut() {
                    let mut dev = [0.0; M];
                    cl.call(t, &o, &mut dev)
                        .map_err(|m| format!("controller at t = {t:.4} s: {m}"))?;
                    held = dev;
                }
            }
            if need_rec {
                let u_rec = controls_at(t, &held);
                let flags = o.get(dasmat_core::outputs::SignalId::Envelope) as u8;
                rec.envelope
                    .observe(t, flags, &x, &u_rec, &ac.envelope(), ac.controls());
                for (r, col) in row.iter_mut().zip(&spec.record) {
                    *r = value(col, &x, &u_rec, &o);
                }
                push(&mut rec, t, &row)?;
            }
            if let Some(s) = spec.stop.iter().find(|s| {
                let v = value(&s.column, &x, &u_now, &o);
                if s.above {
                    v > s.value
                } else {
                    v < s.value
                }
            }) {
                if !need_rec {
                    let u_rec = controls_at(t, &held);
                    for (r, col) in row.iter_mut().zip(&spec.record) {
                        *r = value(col, &x, &u_rec, &o);
                    }
                    push(&mut rec, t, &row)?;
                }
                rec.ended = format!("stopped at t = {t} s: {}", s.text);
                break;
            }
        }
        if k == steps {
            break;
        }
        let held_now = held;
        // The gusts over this step: from the sample at its start to the next one.
        if let Some((d, rng)) = turbulence.as_mut() {
            Turbulence::<f64>::advance(d, dt, x[0], x[11], rng);
            track.to = d.gusts_now();
        }
        let tr = track;
        // Fixed-step methods hold the inputs over the step (sampled at its start, so inputs that
        // switch on the step grid cause no discontinuity inside a step); the adaptive method
        // follows them in continuous time.
        let u_step = controls_at(t, &held_now);
        let mut f_held = |ts: f64, xs: &[f64; N]| -> Result<[f64; N], String> {
            let w = wind_at(xs, ts, &tr.at((ts - t) / dt));
            ac.derivatives(xs, &u_step, &w)
                .map_err(|e| format!("t = {ts:.4} s: {e}"))
        };
        let mut f = |ts: f64, xs: &[f64; N]| -> Result<[f64; N], String> {
            let u = controls_at(ts, &held_now);
            let w = wind_at(xs, ts, &tr.at((ts - t) / dt));
            ac.derivatives(xs, &u, &w).map_err(|e| format!("t = {ts:.4} s: {e}"))
        };
        x = match (spec.method, &dp) {
            (Method::Euler, _) => euler_step(&mut f_held, t, &x, dt)?,
            (Method::Rk4, _) => rk4_step(&mut f_held, t, &x, dt)?,
            (Method::Dp54 { .. }, dp) => {
                let dp = dp.as_ref().ok_or("dp54 settings missing")?;
                let (x1, _) = dp
                    .integrate(&mut f, t, &x, t + dt, dt, &mut |_, _| {})
                    .map_err(|e| match e {
                        dasmat_core::integrators::AdaptiveError::System(m) => m,
                        other => format!("t = {t:.4} s: dp54: {other:?}"),
                    })?;
                x1
            }
        };
        track.from = track.to;
        if k % report_every == 0 {
            progress(k as f64 / steps as f64);
        }
    }
    progress(1.0);

    if let Some(s) = stream.as_mut() {
        rec.streamed = Some(s.finish()?);
    }
    Ok(rec)
}

/// Resolves recorded names to columns.
pub fn columns<A: Model<N, M>, const N: usize, const M: usize>(
    ac: &A,
    names: &[String],
) -> Result<Vec<Column>, String> {
    names
        .iter()
        .map(|n| {
            if let Some(i) = ac.controls().iter().position(|c| c.name == n) {
                return Ok(Column::Control(i));
            }
            if let Some(k) = (12..N).find(|&k| ac.state_name(k) == n) {
                return Ok(Column::EngineState(k));
            }
            if let Some(s) = dasmat_core::outputs::find(n) {
                return Ok(Column::Output(s.id));
            }
            let mut all: Vec<&str> = dasmat_core::outputs::SIGNALS.iter().map(|s| s.name).collect();
            all.extend(ac.controls().iter().map(|c| c.name));
            Err(format!(
                "cannot record `{n}`{}: not an output signal, a control or an engine state",
                crate::names::suggest(n, &all)
            ))
        })
        .collect()
}
