//! The closed-loop shell's controller: references, sensor models, control laws and actuators,
//! composed from the core's control blocks and evaluated natively at the control rate.
//!
//! Signal flow at each control sample:
//! 1. sensors: each measured output (a catalogue signal) passes through its sensor model;
//! 2. laws from files ([`super::file_law`]), in the order defined, on references, measured
//!    outputs and earlier file laws' outputs (`law.varID`);
//! 3. laws, in the order defined: input = Σ gainᵢ · sourceᵢ, output = blocks(input); a source is
//!    a reference, a measured output, a file law's output, or an earlier law;
//! 4. actuators: command = trim value + source + open-loop input (or, for an absolute actuator,
//!    source + open-loop input), output = blocks(command) is the control input the aircraft
//!    gets, held until the next sample.

use super::file_law::{FileLaw, FileLawSpec};
use super::signal::HostSignal;
use crate::names::suggest;
use dasmat_core::control::{
    Block, Delay, FirstOrder, Gain, LeadLag, Pid, RateLimit, Saturation, SecondOrder, StateSpace, TransferFunction,
};
use dasmat_core::outputs::{find, Outputs, SignalId, SIGNALS};

/// Largest transfer-function and state-space order.
pub const MAX_ORDER: usize = 8;
/// Longest delay, in samples.
pub const MAX_DELAY: usize = 1024;

/// A block as a script describes it, before the sample time is known.
#[derive(Clone, Debug, PartialEq)]
pub enum BlockSpec {
    /// y = k u.
    Gain(f64),
    /// Position limit [lo, hi].
    Saturation(f64, f64),
    /// Rate limit (units/s).
    RateLimit(f64),
    /// PID with derivative filter `tf` and optional output limits.
    Pid {
        kp: f64,
        ki: f64,
        kd: f64,
        tf: f64,
        limits: Option<(f64, f64)>,
    },
    /// k (t1 s + 1)/(t2 s + 1).
    LeadLag { k: f64, t1: f64, t2: f64 },
    /// num(s)/den(s), highest power first.
    Tf { num: Vec<f64>, den: Vec<f64> },
    /// Continuous state space, SISO.
    StateSpace {
        a: Vec<Vec<f64>>,
        b: Vec<f64>,
        c: Vec<f64>,
        d: f64,
    },
    /// First-order lag with optional limits.
    FirstOrder {
        tau: f64,
        limits: Option<(f64, f64)>,
        rate: Option<f64>,
    },
    /// Second-order system with optional limits.
    SecondOrder {
        wn: f64,
        zeta: f64,
        limits: Option<(f64, f64)>,
        rate: Option<f64>,
    },
    /// Pure delay (s), rounded to whole samples.
    Delay(f64),
    /// Gain scheduled on a source: k(σ) from a table.
    Schedule {
        source: String,
        at: Vec<f64>,
        gains: Vec<f64>,
    },
}

impl BlockSpec {
    /// A short name for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Gain(_) => "gain",
            Self::Saturation(..) => "saturation",
            Self::RateLimit(_) => "rate_limit",
            Self::Pid { .. } => "pid",
            Self::LeadLag { .. } => "lead_lag",
            Self::Tf { .. } => "tf",
            Self::StateSpace { .. } => "ss",
            Self::FirstOrder { .. } => "first_order",
            Self::SecondOrder { .. } => "second_order",
            Self::Delay(_) => "delay",
            Self::Schedule { .. } => "schedule",
        }
    }
}

/// A block ready to run.
#[derive(Clone, Debug)]
enum AnyBlock {
    Gain(Gain<f64>),
    Saturation(Saturation<f64>),
    RateLimit(RateLimit<f64>),
    Pid(Pid<f64>),
    LeadLag(LeadLag<f64>),
    Tf(TransferFunction<f64, MAX_ORDER>),
    StateSpace(Box<StateSpace<f64, MAX_ORDER>>),
    FirstOrder(FirstOrder<f64>),
    SecondOrder(SecondOrder<f64>),
    Delay(Box<Delay<f64, MAX_DELAY>>),
    Schedule(Src, HostSignal),
}

/// Where a value comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Src {
    Reference(usize),
    Measured(usize),
    Law(usize),
    /// Output k of the file laws, counted over all of them.
    FileOutput(usize),
}

fn build(spec: &BlockSpec, dt: f64, resolve: &dyn Fn(&str) -> Result<Src, String>) -> Result<AnyBlock, String> {
    let e = |err: dasmat_core::control::BlockError| format!("{}: {err}", spec.name());
    Ok(match spec {
        BlockSpec::Gain(k) => {
            if !k.is_finite() {
                return Err("gain: the gain must be finite".into());
            }
            AnyBlock::Gain(Gain { k: *k })
        }
        BlockSpec::Saturation(lo, hi) => AnyBlock::Saturation(Saturation::new(*lo, *hi).map_err(e)?),
        BlockSpec::RateLimit(r) => AnyBlock::RateLimit(RateLimit::new(*r, dt).map_err(e)?),
        BlockSpec::Pid { kp, ki, kd, tf, limits } => {
            let mut p = Pid::new(*kp, *ki, *kd, *tf, dt).map_err(e)?;
            if let Some((lo, hi)) = limits {
                p = p.with_limits(*lo, *hi).map_err(e)?;
            }
            AnyBlock::Pid(p)
        }
        BlockSpec::LeadLag { k, t1, t2 } => AnyBlock::LeadLag(LeadLag::new(*k, *t1, *t2, dt).map_err(e)?),
        BlockSpec::Tf { num, den } => AnyBlock::Tf(TransferFunction::new(num, den, dt).map_err(e)?),
        BlockSpec::StateSpace { a, b, c, d } => {
            let n = a.len();
            if n == 0 || n > MAX_ORDER || a.iter().any(|r| r.len() != n) || b.len() != n || c.len() != n {
                return Err(format!(
                    "ss: A must be square n×n with 1 ≤ n ≤ {MAX_ORDER}, B and C of length n"
                ));
            }
            let mut am = [[0.0; MAX_ORDER]; MAX_ORDER];
            let (mut bm, mut cm) = ([0.0; MAX_ORDER], [0.0; MAX_ORDER]);
            for i in 0..n {
                am[i][..n].copy_from_slice(&a[i]);
                bm[i] = b[i];
                cm[i] = c[i];
            }
            AnyBlock::StateSpace(Box::new(StateSpace::new(am, bm, cm, *d, dt).map_err(e)?))
        }
        BlockSpec::FirstOrder { tau, limits, rate } => {
            let mut f = FirstOrder::new(*tau, dt).map_err(e)?;
            if let Some((lo, hi)) = limits {
                f = f.with_limits(*lo, *hi).map_err(e)?;
            }
            if let Some(r) = rate {
                f = f.with_rate_limit(*r).map_err(e)?;
            }
            AnyBlock::FirstOrder(f)
        }
        BlockSpec::SecondOrder { wn, zeta, limits, rate } => {
            let mut f = SecondOrder::new(*wn, *zeta, dt).map_err(e)?;
            if let Some((lo, hi)) = limits {
                f = f.with_limits(*lo, *hi).map_err(e)?;
            }
            if let Some(r) = rate {
                f = f.with_rate_limit(*r).map_err(e)?;
            }
            AnyBlock::SecondOrder(f)
        }
        BlockSpec::Delay(s) => {
            if !(s.is_finite() && *s >= 0.0) {
                return Err("delay: the delay must be a non-negative number of seconds".into());
            }
            let n = (s / dt).round() as usize;
            AnyBlock::Delay(Box::new(Delay::new(n).map_err(|_| {
                format!(
                    "delay: {s} s is {n} samples at the control period {dt} s; at most {} are possible",
                    MAX_DELAY - 1
                )
            })?))
        }
        BlockSpec::Schedule { source, at, gains } => AnyBlock::Schedule(
            resolve(source).map_err(|m| format!("schedule: {m}"))?,
            HostSignal::table(at.clone(), gains.clone()).map_err(|m| format!("schedule: {m}"))?,
        ),
    })
}

/// A control law as specified.
#[derive(Clone, Debug, PartialEq)]
pub struct LawSpec {
    /// Its name (a source for later laws and actuators).
    pub name: String,
    /// (source name, gain) pairs summed into the input.
    pub inputs: Vec<(String, f64)>,
    /// Blocks, in series.
    pub blocks: Vec<BlockSpec>,
}

/// An actuator as specified.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorSpec {
    /// The control input it drives.
    pub control: String,
    /// The law (or reference) whose output it follows, added to the trim value.
    pub source: String,
    /// Actuator model blocks.
    pub blocks: Vec<BlockSpec>,
    /// The source is the whole command, not a deviation from the trim value (a control law
    /// that computes the surface deflection itself, as a file law does).
    pub absolute: bool,
}

/// A whole controller.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControllerSpec {
    /// Control period (s).
    pub period: f64,
    /// Named reference signals (functions of time). A reference is an absolute value of what
    /// it is compared with (θ in rad, H in m), unless it is listed in `relative`.
    pub references: Vec<(String, HostSignal)>,
    /// References given relative to the trim (`c.reference_from_trim`): reference name → the
    /// catalogue output whose value at the trim is added to the signal.
    pub relative: Vec<(String, String)>,
    /// Sensor models: measured catalogue signal → blocks.
    pub sensors: Vec<(String, Vec<BlockSpec>)>,
    /// Laws from DAVE-ML files, evaluated before [`ControllerSpec::laws`].
    pub file_laws: Vec<FileLawSpec>,
    /// Laws.
    pub laws: Vec<LawSpec>,
    /// Actuators.
    pub actuators: Vec<ActuatorSpec>,
}

/// A law ready to run: weighted inputs, then blocks.
type Law = (Vec<(Src, f64)>, Vec<AnyBlock>);

/// A controller ready to run.
#[derive(Clone, Debug)]
pub struct Controller {
    /// Control period (s).
    pub period: f64,
    references: Vec<HostSignal>,
    measured: Vec<(SignalId, Vec<AnyBlock>)>,
    /// File laws with the sources of their bound inputs and, per trim pair, the control the
    /// trimmed output drives.
    file_laws: Vec<(FileLaw, Vec<Src>, Vec<usize>)>,
    laws: Vec<Law>,
    /// (control, source, blocks, absolute).
    actuators: Vec<(usize, Src, Vec<AnyBlock>, bool)>,
    values_measured: Vec<f64>,
    values_files: Vec<f64>,
    values_laws: Vec<f64>,
    /// Samples at which a file law looked a table up outside its breakpoints.
    pub file_law_extrapolated: u64,
    values_refs: Vec<f64>,
    /// Per reference: the output whose trim value is added (relative references), and that
    /// value (set at [`Controller::reset`]).
    ref_base: Vec<(Option<SignalId>, f64)>,
}

/// The values sources read: references, measured outputs, chain laws, file laws' outputs.
type Vals<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a [f64]);

fn run_chain(blocks: &mut [AnyBlock], mut v: f64, vals: Vals<'_>) -> f64 {
    for b in blocks.iter_mut() {
        v = match b {
            AnyBlock::Gain(x) => x.step(v),
            AnyBlock::Saturation(x) => x.step(v),
            AnyBlock::RateLimit(x) => x.step(v),
            AnyBlock::Pid(x) => x.step(v),
            AnyBlock::LeadLag(x) => x.step(v),
            AnyBlock::Tf(x) => x.step(v),
            AnyBlock::StateSpace(x) => x.step(v),
            AnyBlock::FirstOrder(x) => x.step(v),
            AnyBlock::SecondOrder(x) => x.step(v),
            AnyBlock::Delay(x) => x.step(v),
            AnyBlock::Schedule(src, table) => table.value(get(*src, vals)) * v,
        };
    }
    v
}

fn reset_chain(blocks: &mut [AnyBlock], v: f64) {
    for b in blocks.iter_mut() {
        match b {
            AnyBlock::Gain(x) => x.reset(v),
            AnyBlock::Saturation(x) => x.reset(v),
            AnyBlock::RateLimit(x) => x.reset(v),
            AnyBlock::Pid(x) => x.reset(v),
            AnyBlock::LeadLag(x) => x.reset(v),
            AnyBlock::Tf(x) => x.reset(v),
            AnyBlock::StateSpace(x) => x.reset(v),
            AnyBlock::FirstOrder(x) => x.reset(v),
            AnyBlock::SecondOrder(x) => x.reset(v),
            AnyBlock::Delay(x) => x.reset(v),
            AnyBlock::Schedule(..) => {}
        }
    }
}

fn get(src: Src, (refs, meas, laws, files): Vals<'_>) -> f64 {
    match src {
        Src::Reference(i) => refs[i],
        Src::Measured(i) => meas[i],
        Src::Law(i) => laws[i],
        Src::FileOutput(i) => files[i],
    }
}

impl Controller {
    /// Builds a controller for an aircraft with these control names; checks every name.
    pub fn new(spec: &ControllerSpec, controls: &[&str]) -> Result<Self, String> {
        let dt = spec.period;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(format!("controller: the control period must be positive, got {dt}"));
        }
        let mut names: Vec<String> = vec![];
        let ref_names: Vec<&str> = spec.references.iter().map(|r| r.0.as_str()).collect();
        let mut measured: Vec<(SignalId, Vec<AnyBlock>)> = vec![];
        // Sensor models first (they define how outputs are measured).
        let sensor_specs = spec.sensors.clone();
        let all_signals: Vec<&str> = SIGNALS.iter().map(|s| s.name).collect();
        let resolve_signal = |name: &str| -> Result<SignalId, String> {
            find(name)
                .map(|s| s.id)
                .ok_or_else(|| format!("unknown signal `{name}`{}", suggest(name, &all_signals)))
        };
        let no_src =
            |n: &str| -> Result<Src, String> { Err(format!("`{n}`: a sensor model cannot depend on other signals")) };
        for (name, blocks) in &sensor_specs {
            let id = resolve_signal(name).map_err(|m| format!("sensor: {m}"))?;
            let chain = blocks
                .iter()
                .map(|b| build(b, dt, &no_src))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|m| format!("sensor {name}: {m}"))?;
            measured.push((id, chain));
        }
        // Signals that gain schedules look up are measured like any other.
        for law in &spec.laws {
            for b in &law.blocks {
                if let BlockSpec::Schedule { source, .. } = b {
                    if !ref_names.contains(&source.as_str()) {
                        let id = resolve_signal(source).map_err(|m| format!("law `{}`: schedule: {m}", law.name))?;
                        if !measured.iter().any(|m| m.0 == id) {
                            measured.push((id, vec![]));
                        }
                    }
                }
            }
        }
        // File laws: their inputs are references, measured outputs and earlier file laws'
        // outputs; their outputs are named `law.varID`.
        let mut file_laws = vec![];
        let mut file_outputs: Vec<String> = vec![];
        for fl in &spec.file_laws {
            if ref_names.contains(&fl.name.as_str())
                || file_laws.iter().any(|(l, _, _): &(FileLaw, _, _)| l.name == fl.name)
            {
                return Err(format!(
                    "law_file `{}`: the name is already used by a reference or another law",
                    fl.name
                ));
            }
            let unit_of = |n: &str| -> Option<&'static str> {
                if ref_names.contains(&n) || file_outputs.iter().any(|o| o == n) {
                    None
                } else {
                    find(n).map(|s| s.unit)
                }
            };
            let law = FileLaw::load(fl, &unit_of)?;
            let mut sources = vec![];
            for src in law.sources() {
                let s = resolve(src, &ref_names, &file_outputs, &[], &mut measured, &resolve_signal)
                    .map_err(|m| format!("law_file `{}`: {m}", fl.name))?;
                sources.push(s);
            }
            file_outputs.extend(law.outputs.iter().map(|o| o.name.clone()));
            file_laws.push((law, sources, vec![]));
        }
        let mut laws = vec![];
        for law in &spec.laws {
            if ref_names.contains(&law.name.as_str()) || names.contains(&law.name) {
                return Err(format!(
                    "law `{}`: the name is already used by a reference or another law",
                    law.name
                ));
            }
            let mut inputs = vec![];
            for (src, gain) in &law.inputs {
                let s = resolve(src, &ref_names, &file_outputs, &names, &mut measured, &resolve_signal)
                    .map_err(|m| format!("law `{}`: {m}", law.name))?;
                if !gain.is_finite() {
                    return Err(format!("law `{}`: the gain of `{src}` must be finite", law.name));
                }
                inputs.push((s, *gain));
            }
            let chain = law
                .blocks
                .iter()
                .map(|b| {
                    build(b, dt, &|n: &str| {
                        // Schedules may use references and measured outputs (not laws).
                        if let Some(i) = ref_names.iter().position(|r| *r == n) {
                            return Ok(Src::Reference(i));
                        }
                        let id = resolve_signal(n)?;
                        measured
                            .iter()
                            .position(|m| m.0 == id)
                            .map(Src::Measured)
                            .ok_or_else(|| format!("`{n}` is not measured"))
                    })
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(|m| format!("law `{}`: {m}", law.name))?;
            names.push(law.name.clone());
            laws.push((inputs, chain));
        }
        let mut actuators = vec![];
        for a in &spec.actuators {
            let c = controls.iter().position(|n| *n == a.control).ok_or_else(|| {
                format!(
                    "actuator: unknown control `{}`{}; the controls are: {}",
                    a.control,
                    suggest(&a.control, controls),
                    controls.join(", ")
                )
            })?;
            if actuators.iter().any(|(k, _, _, _)| *k == c) {
                return Err(format!("actuator: `{}` has two actuators", a.control));
            }
            let s = resolve(
                &a.source,
                &ref_names,
                &file_outputs,
                &names,
                &mut measured,
                &resolve_signal,
            )
            .map_err(|m| format!("actuator `{}`: {m}", a.control))?;
            let no_sched = |n: &str| -> Result<Src, String> { Err(format!("`{n}`: actuators cannot be scheduled")) };
            let chain = a
                .blocks
                .iter()
                .map(|b| build(b, dt, &no_sched))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|m| format!("actuator `{}`: {m}", a.control))?;
            actuators.push((c, s, chain, a.absolute));
        }
        // Each trimmed output must drive a control through an absolute actuator.
        let mut first = 0;
        for (law, _, controls_of) in file_laws.iter_mut() {
            for (o, id) in law.trim_pairs() {
                let name = &law.outputs[o].name;
                let c = actuators
                    .iter()
                    .find(|(_, s, _, absolute)| *absolute && *s == Src::FileOutput(first + o))
                    .map(|(c, ..)| *c)
                    .ok_or_else(|| {
                        format!(
                            "law_file `{}`: trim `{id}` → `{name}`: no absolute actuator follows `{name}` (c.actuator_absolute(control, \"{name}\"))",
                            law.name
                        )
                    })?;
                controls_of.push(c);
            }
            first += law.outputs.len();
        }
        let (nm, nl, nr) = (measured.len(), laws.len(), spec.references.len());
        let mut ref_base = vec![(None, 0.0); nr];
        for (name, output) in &spec.relative {
            let i = spec
                .references
                .iter()
                .position(|r| &r.0 == name)
                .ok_or_else(|| format!("reference_from_trim: no reference `{name}`"))?;
            let id = find(output).map(|s| s.id).ok_or_else(|| {
                let all: Vec<&str> = SIGNALS.iter().map(|s| s.name).collect();
                format!(
                    "reference_from_trim `{name}`: no output `{output}`{}",
                    suggest(output, &all)
                )
            })?;
            ref_base[i] = (Some(id), 0.0);
        }
        Ok(Self {
            ref_base,
            period: dt,
            references: spec.references.iter().map(|r| r.1.clone()).collect(),
            measured,
            file_laws,
            laws,
            actuators,
            values_measured: vec![0.0; nm],
            values_files: vec![0.0; file_outputs.len()],
            values_laws: vec![0.0; nl],
            file_law_extrapolated: 0,
            values_refs: vec![0.0; nr],
        })
    }

    /// Starts in steady state: sensor models at the measured values, actuators at the trim
    /// controls, laws at rest, file laws' trimmed inputs solved for the trim controls.
    pub fn reset(&mut self, outputs: &Outputs<f64>, u_trim: &[f64]) -> Result<(), String> {
        for (id, base) in self.ref_base.iter_mut() {
            if let Some(id) = id {
                *base = outputs.get(*id);
            }
        }
        for (i, (id, chain)) in self.measured.iter_mut().enumerate() {
            let v = outputs.get(*id);
            reset_chain(chain, v);
            self.values_measured[i] = v;
        }
        for (_, chain) in self.laws.iter_mut() {
            reset_chain(chain, 0.0);
        }
        for (c, _, chain, _) in self.actuators.iter_mut() {
            reset_chain(chain, u_trim[*c]);
        }
        self.file_law_extrapolated = 0;
        for (i, r) in self.references.iter().enumerate() {
            self.values_refs[i] = r.value(0.0) + self.ref_base.get(i).map_or(0.0, |b| b.1);
        }
        let mut first = 0;
        for (law, sources, controls_of) in self.file_laws.iter_mut() {
            let vals = (
                self.values_refs.as_slice(),
                self.values_measured.as_slice(),
                &[][..],
                self.values_files.as_slice(),
            );
            let inputs: Vec<f64> = sources.iter().map(|s| get(*s, vals)).collect();
            if !controls_of.is_empty() {
                let targets: Vec<f64> = controls_of.iter().map(|&c| u_trim[c]).collect();
                law.trim_to(&inputs, &targets)?;
            }
            let n = law.outputs.len();
            law.step(&inputs, &mut self.values_files[first..first + n]);
            first += n;
        }
        Ok(())
    }

    /// One control sample at time t: updates `u` (the aircraft's controls) for the actuated
    /// controls from the trim values and the open-loop inputs `u_open` (deviations).
    pub fn step(&mut self, t: f64, outputs: &Outputs<f64>, u_trim: &[f64], u_open: &[f64], u: &mut [f64]) {
        for (i, r) in self.references.iter().enumerate() {
            self.values_refs[i] = r.value(t) + self.ref_base.get(i).map_or(0.0, |b| b.1);
        }
        for (i, (id, chain)) in self.measured.iter_mut().enumerate() {
            let raw = outputs.get(*id);
            self.values_measured[i] = run_chain(chain, raw, (&[], &[], &[], &[]));
        }
        let mut first = 0;
        for (law, sources, _) in self.file_laws.iter_mut() {
            let n = law.outputs.len();
            let inputs: Vec<f64> = sources
                .iter()
                .map(|s| get(*s, (&self.values_refs, &self.values_measured, &[], &self.values_files)))
                .collect();
            if law.step(&inputs, &mut self.values_files[first..first + n]) {
                self.file_law_extrapolated += 1;
            }
            first += n;
        }
        for i in 0..self.laws.len() {
            let vals = (
                self.values_refs.as_slice(),
                self.values_measured.as_slice(),
                self.values_laws.as_slice(),
                self.values_files.as_slice(),
            );
            let input: f64 = self.laws[i].0.iter().map(|(s, g)| g * get(*s, vals)).sum();
            let out = run_chain(&mut self.laws[i].1, input, vals);
            self.values_laws[i] = out;
        }
        let vals = (
            self.values_refs.as_slice(),
            self.values_measured.as_slice(),
            self.values_laws.as_slice(),
            self.values_files.as_slice(),
        );
        for (c, s, chain, absolute) in self.actuators.iter_mut() {
            let base = if *absolute { 0.0 } else { u_trim[*c] };
            let cmd = base + get(*s, vals) + u_open[*c];
            u[*c] = run_chain(chain, cmd, vals);
        }
    }

    /// True when control `c` is driven by an actuator.
    pub fn drives(&self, c: usize) -> bool {
        self.actuators.iter().any(|(k, _, _, _)| *k == c)
    }
}

/// Resolves a source name: reference, earlier law, or a measured catalogue signal (added to the
/// measured list, raw, if it has no sensor model).
fn resolve(
    name: &str,
    refs: &[&str],
    files: &[String],
    laws: &[String],
    measured: &mut Vec<(SignalId, Vec<AnyBlock>)>,
    resolve_signal: &dyn Fn(&str) -> Result<SignalId, String>,
) -> Result<Src, String> {
    if let Some(i) = refs.iter().position(|r| *r == name) {
        return Ok(Src::Reference(i));
    }
    if let Some(i) = files.iter().position(|l| l == name) {
        return Ok(Src::FileOutput(i));
    }
    if let Some(i) = laws.iter().position(|l| l == name) {
        return Ok(Src::Law(i));
    }
    match resolve_signal(name) {
        Ok(id) => Ok(Src::Measured(match measured.iter().position(|m| m.0 == id) {
            Some(i) => i,
            None => {
                measured.push((id, vec![]));
                measured.len() - 1
            }
        })),
        Err(_) => {
            let mut all: Vec<&str> = refs.to_vec();
            all.extend(files.iter().map(String::as_str));
            all.extend(laws.iter().map(String::as_str));
            all.extend(SIGNALS.iter().map(|s| s.name));
            Err(format!(
                "unknown source `{name}`{}: not a reference, an earlier law or an output signal",
                suggest(name, &all)
            ))
        }
    }
}
