//! A control law from a DAVE-ML file (ANSI/AIAA S-119), run by the closed-loop controller at
//! its control rate: the file's calculations are compiled once into the core's program
//! ([`dasmat_core::calc::Program`], as an aircraft's are), its inputs are bound to the
//! controller's signals, and its outputs are sources for actuators and later laws, named
//! `law.varID` (`gnc.el`).
//!
//! DAVE-ML has no states, so such a law is a static map u = f(y, r) evaluated at each control
//! sample (NESC's F-16 stability augmentation and autopilot, `F16_control.dml` and
//! `F16_gnc.dml`, are of this kind).
//!
//! Units, at the law's edge:
//! - a bound input receives its signal (SI, or the catalogue output's unit) converted to the
//!   variable's declared unit, then limited to the variable's `minValue`/`maxValue`;
//! - a `set` value is in the variable's own unit (as in an aircraft file's `set`);
//! - an output reads in SI: `el` declared in deg reads in rad, `PWR` in pct as a fraction.

use crate::definition::compile::{Bindings, Compiler, OwnedProgram};
use crate::definition::daveml::{self, DaveVar};
use crate::definition::units;
use crate::names::suggest;
use dasmat_core::calc::Program;
use std::collections::HashMap;
use std::path::PathBuf;

/// A file law as a script describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct FileLawSpec {
    /// Its name: its outputs are the sources `name.varID`.
    pub name: String,
    /// The DAVE-ML file.
    pub path: PathBuf,
    /// The file's input variables bound to the controller's signals: (varID, source name).
    pub bind: Vec<(String, String)>,
    /// Inputs and constants of the file given a value, in the variable's unit: (varID, value).
    pub set: Vec<(String, f64)>,
    /// Trimmed through the law: (input or constant varID, output varID). At the start of a run
    /// the input is solved so that the output equals the trim value of the control it drives
    /// (through an absolute actuator), so the loop starts in equilibrium (the NESC F-16's
    /// `longStkTrim` for `el`, `throttleTrim` for `PWR`).
    pub trim: Vec<(String, String)>,
}

/// One bound input: where its value goes and how it is converted.
#[derive(Clone, Debug)]
struct Bound {
    /// The source's name (resolved by the controller).
    source: String,
    /// Input register.
    register: u16,
    /// Factor from the source's unit to the variable's.
    factor: f64,
    /// The variable's limits.
    min: Option<f64>,
    max: Option<f64>,
}

/// One output: its register and its factor to SI.
#[derive(Clone, Debug)]
pub struct LawOutput {
    /// `law.varID`.
    pub name: String,
    register: u16,
    factor: f64,
}

/// A file law ready to run.
#[derive(Clone, Debug)]
pub struct FileLaw {
    /// Its name.
    pub name: String,
    program: OwnedProgram,
    registers: Vec<f64>,
    /// Values of the unbound inputs and constants, copied in before each run: (register, value).
    fixed: Vec<(u16, f64)>,
    bound: Vec<Bound>,
    /// Its outputs, in file order.
    pub outputs: Vec<LawOutput>,
    /// Trim pairs: (index into `fixed`, index into `outputs`, input varID).
    trim: Vec<(usize, usize, String)>,
}

/// The unit a source's value is in: the catalogue output's, or, for a reference (an absolute
/// value of what it is compared with), the SI unit of the variable's quantity.
pub type SourceUnit<'a> = &'a dyn Fn(&str) -> Option<&'static str>;

impl FileLaw {
    /// Reads and compiles the law; `unit_of` gives the unit of a catalogue output (`None` for
    /// references and earlier laws, taken as SI). Every problem is reported at once.
    pub fn load(spec: &FileLawSpec, unit_of: SourceUnit<'_>) -> Result<Self, String> {
        let what = format!("law_file `{}` ({})", spec.name, spec.path.display());
        let model = daveml::read_file(&spec.path).map_err(|p| format!("{what}:\n{p}"))?;
        let by_id: HashMap<&str, &DaveVar> = model.vars.iter().map(|v| (v.var_id.as_str(), v)).collect();
        let mut problems: Vec<String> = vec![];
        let settable: Vec<&str> = model
            .vars
            .iter()
            .filter(|v| !v.computed)
            .map(|v| v.var_id.as_str())
            .collect();
        let check_name = |id: &str, how: &str, problems: &mut Vec<String>| -> bool {
            match by_id.get(id) {
                Some(v) if !v.computed => true,
                Some(_) => {
                    problems.push(format!(
                        "`{id}` is computed by the file; only its inputs and constants can be {how}"
                    ));
                    false
                }
                None => {
                    problems.push(format!(
                        "`{id}` is not a variable of the file{}; its inputs are: {}",
                        suggest(id, &settable),
                        settable.join(", ")
                    ));
                    false
                }
            }
        };
        for (id, _) in &spec.bind {
            check_name(id, "bound", &mut problems);
            if spec.set.iter().any(|(s, _)| s == id) {
                problems.push(format!("`{id}` is both bound and set: give it one of the two"));
            }
        }
        for (id, out) in &spec.trim {
            if check_name(id, "trimmed", &mut problems) && spec.bind.iter().any(|(b, _)| b == id) {
                problems.push(format!(
                    "`{id}` is bound to a signal; only an unbound input or constant can be trimmed"
                ));
            }
            if !model.vars.iter().any(|v| v.var_id == *out && v.is_output && v.computed) {
                problems.push(format!("trim: `{out}` is not an output of the file"));
            }
        }
        for (id, v) in &spec.set {
            if check_name(id, "set", &mut problems) && !v.is_finite() {
                problems.push(format!("`{id}`: the value must be finite, got {v}"));
            }
        }
        // Every input and constant gets a register; bound ones are written at each sample.
        let mut bind = Bindings::default();
        let mut fixed = vec![];
        let mut bound = vec![];
        for (k, var) in settable.iter().filter_map(|id| by_id.get(id)).enumerate() {
            let register = k as u16;
            bind.inputs.insert(var.var_id.clone(), register);
            if let Some((_, source)) = spec.bind.iter().find(|(id, _)| *id == var.var_id) {
                let from = unit_of(source).unwrap_or_else(|| crate::definition::native::si_unit(&var.units));
                match units::conversion(from, &var.units) {
                    Ok(factor) => bound.push(Bound {
                        source: source.clone(),
                        register,
                        factor,
                        min: var.min_value,
                        max: var.max_value,
                    }),
                    Err(m) => problems.push(format!(
                        "`{}` [{}] cannot be bound to `{source}` [{from}]: {m}",
                        var.var_id, var.units
                    )),
                }
            } else if let Some((_, v)) = spec.set.iter().find(|(id, _)| *id == var.var_id) {
                fixed.push((register, var.limit(*v)));
            } else if let Some(v) = var.initial {
                fixed.push((register, var.limit(v)));
            } else if var.is_input {
                problems.push(format!(
                    "input `{}` [{}] ({}) has no initial value in the file: bind it to a signal or set it",
                    var.var_id, var.units, var.loc
                ));
            } else {
                fixed.push((register, var.limit(0.0)));
            }
        }
        let outputs: Vec<&DaveVar> = model.vars.iter().filter(|v| v.is_output && v.computed).collect();
        if outputs.is_empty() {
            problems.push("the file marks no computed variable <isOutput/>: a law needs outputs".into());
        }
        if !problems.is_empty() {
            return Err(format!("{what}:\n  {}", problems.join("\n  ")));
        }
        let mut c = Compiler::new(&model.calcs, &bind, settable.len() as u16);
        let results: Vec<Option<u32>> = outputs.iter().map(|v| c.variable(&v.var_id, &v.loc)).collect();
        let (program, registers) = c.finish(&results).map_err(|p| format!("{what}:\n{p}"))?;
        let mut out = vec![];
        for (v, register) in outputs.iter().zip(registers) {
            let factor = units::conversion(&v.units, crate::definition::native::si_unit(&v.units))
                .map_err(|m| format!("{what}: output `{}` [{}]: {m}", v.var_id, v.units))?;
            out.push(LawOutput {
                name: format!("{}.{}", spec.name, v.var_id),
                register,
                factor,
            });
        }
        let mut trim = vec![];
        for (id, out) in &spec.trim {
            let reg = bind.inputs.get(id).copied();
            let f = fixed.iter().position(|(r, _)| Some(*r) == reg);
            let o = outputs.iter().position(|v| v.var_id == *out);
            if let (Some(f), Some(o)) = (f, o) {
                trim.push((f, o, id.clone()));
            } else {
                return Err(format!(
                    "{what}: trim: `{id}` has no value to trim (give it one with set)"
                ));
            }
        }
        let n = program.registers as usize;
        Ok(Self {
            trim,
            name: spec.name.clone(),
            program,
            registers: vec![0.0; n],
            fixed,
            bound,
            outputs: out,
        })
    }

    /// The sources its bound inputs read, in the order [`FileLaw::step`] takes their values.
    pub fn sources(&self) -> impl Iterator<Item = &str> {
        self.bound.iter().map(|b| b.source.as_str())
    }

    /// The trim pairs: (output index, input varID).
    pub fn trim_pairs(&self) -> impl Iterator<Item = (usize, &str)> {
        self.trim.iter().map(|(_, o, id)| (*o, id.as_str()))
    }

    /// Solves each trim pair's input so that its output (SI) equals `targets[k]` (one per pair,
    /// in [`FileLaw::trim_pairs`] order) at the bound inputs `inputs`: secant iterations, the
    /// pairs in turn, repeated until all agree to 1e-12 (relative) or 100 sweeps.
    pub fn trim_to(&mut self, inputs: &[f64], targets: &[f64]) -> Result<(), String> {
        let mut out = vec![0.0; self.outputs.len()];
        if targets.len() != self.trim.len() {
            return Err(format!(
                "law_file `{}`: trim: {} targets for {} trimmed inputs",
                self.name,
                targets.len(),
                self.trim.len()
            ));
        }
        let residual = |law: &mut Self, out: &mut [f64], k: usize, target: f64| -> f64 {
            law.step(inputs, out);
            out[law.trim[k].1] - target
        };
        for _sweep in 0..100 {
            let mut worst: f64 = 0.0;
            for (k, &target) in targets.iter().enumerate() {
                let f = self.trim[k].0;
                let mut x0 = self.fixed[f].1;
                let mut r0 = residual(self, &mut out, k, target);
                let mut x1 = x0 + 1e-3 * x0.abs().max(1.0);
                for _ in 0..50 {
                    self.fixed[f].1 = x1;
                    let r1 = residual(self, &mut out, k, target);
                    if r1 == 0.0 || (x1 - x0).abs() <= 1e-14 * x1.abs().max(1.0) {
                        break;
                    }
                    if r1 == r0 {
                        let id = &self.trim[k].2;
                        return Err(format!(
                            "law_file `{}`: trim: the output does not change with `{id}` (the law ignores it here)",
                            self.name
                        ));
                    }
                    let x2 = x1 - r1 * (x1 - x0) / (r1 - r0);
                    (x0, r0, x1) = (x1, r1, x2);
                }
                self.fixed[f].1 = x1;
                let r = residual(self, &mut out, k, target);
                if !r.is_finite() {
                    return Err(format!(
                        "law_file `{}`: trim: `{}` found no finite value (the law's output is not finite there)",
                        self.name, self.trim[k].2
                    ));
                }
                worst = worst.max(r.abs() / target.abs().max(1e-3));
            }
            if worst <= 1e-12 {
                return Ok(());
            }
        }
        Err(format!(
            "law_file `{}`: trim: no input values make the outputs equal the trim controls (the law saturates or the inputs are coupled too strongly)",
            self.name
        ))
    }

    /// One evaluation: `inputs` are the bound sources' values (in [`FileLaw::sources`] order);
    /// the outputs, in SI, go to `out` (in [`FileLaw::outputs`] order). Returns true when a
    /// table was looked up outside its breakpoints.
    pub fn step(&mut self, inputs: &[f64], out: &mut [f64]) -> bool {
        self.registers.iter_mut().for_each(|r| *r = 0.0);
        for &(r, v) in &self.fixed {
            self.registers[r as usize] = v;
        }
        for (b, &x) in self.bound.iter().zip(inputs) {
            let mut v = x * b.factor;
            if let Some(lo) = b.min {
                v = v.max(lo);
            }
            if let Some(hi) = b.max {
                v = v.min(hi);
            }
            self.registers[b.register as usize] = v;
        }
        let outside = self.program.program().run(&mut self.registers);
        for (o, y) in self.outputs.iter().zip(out.iter_mut()) {
            *y = Program::read(&self.registers, o.register) * o.factor;
        }
        outside
    }
}
