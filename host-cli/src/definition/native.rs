//! The native aircraft definition format (TOML; `docs/aircraft-format.md` describes it) and
//! its reading into a [`Definition`]: everything the generic model needs, its calculations
//! compiled, every problem reported at once with file:line:column.

use super::compile::{check_all, Bindings, Compiler, OwnedProgram};
use super::daveml;
use super::expr;
use super::ir::{Binary, Calculations, Expr, Extrapolate, LineIndex, Loc, Problems, Table, Variable};
use super::units;
use dasmat_core::aero::CoefficientAxes;
use dasmat_core::calc::{CONDITION_INPUTS, MODEL_INPUTS};
use dasmat_core::math::Vec3;
use dasmat_core::model::RateTermCoupling;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Deepest nesting of table values.
const MAX_NESTING: usize = 16;

/// Largest definition file read (bytes).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

pub use dasmat_core::model::ControlRole as Role;

/// The role a file names (`pitch`, `roll`, `yaw`, `throttle`/`power`, `flaps`, `engine-speed`,
/// `failure`, `other`).
fn parse_role(s: &str) -> Option<Role> {
    Some(match s {
        "pitch" => Role::Pitch,
        "roll" => Role::Roll,
        "yaw" => Role::Yaw,
        "throttle" | "power" => Role::Throttle,
        "flaps" => Role::Flaps,
        "engine-speed" => Role::EngineSpeed,
        "failure" => Role::Failure,
        "other" => Role::Other,
        _ => return None,
    })
}

/// One control as the file defines it (limits and default in its own unit).
#[derive(Clone, Debug, PartialEq)]
pub struct ControlDef {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Description.
    pub description: String,
    /// Role.
    pub role: Role,
    /// Lower limit.
    pub min: f64,
    /// Upper limit.
    pub max: f64,
    /// Default setting (trim guess, or the fixed setting of a held control).
    pub default: f64,
}

/// An engine state.
#[derive(Clone, Debug, PartialEq)]
pub struct StateDef {
    /// Name.
    pub name: String,
    /// Unit.
    pub unit: String,
}

/// One engine's mount and registers.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineDef {
    /// Position, datum frame (m).
    pub position: [f64; 3],
    /// Toe (rad).
    pub toe: f64,
    /// Tilt (rad).
    pub tilt: f64,
    /// Register of the thrust.
    pub thrust: u16,
    /// Register of the power.
    pub power: u16,
    /// Register of the fuel flow (kg/s).
    pub fuel_flow: u16,
    /// Register that is 0 while the engine is off (failed or out of fuel), or NONE.
    pub running: u16,
}

/// A static shot of an imported DAVE-ML file, to check the compiled model against.
#[derive(Clone, Debug)]
pub struct ShotCheck {
    /// Import name.
    pub import: String,
    /// The file's compiled calculations (inputs: the file's input variables, in order).
    pub program: Arc<OwnedProgram>,
    /// The file's input variables (varIDs), in register order.
    pub inputs: Vec<String>,
    /// The shots.
    pub shots: Vec<daveml::StaticShot>,
    /// signalName → varID.
    pub names: HashMap<String, String>,
    /// varID → register of every variable.
    pub registers: HashMap<String, u16>,
    /// varID → initial value of the inputs.
    pub initial: HashMap<String, f64>,
}

/// Everything an aircraft definition says, compiled.
#[derive(Clone, Debug)]
pub struct Definition {
    /// The file.
    pub path: PathBuf,
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Atmosphere model (`fdc` or `isa`).
    pub atmosphere: String,
    /// α̇/β̇ coupling.
    pub coupling: RateTermCoupling,
    /// Smallest airspeed (m/s).
    pub min_airspeed: f64,
    /// c̄, b, S (m, m, m²).
    pub geometry: [f64; 3],
    /// Mass (kg), c.g. (datum, m), Ix, Iy, Iz, Jxy, Jxz, Jyz (kg m²), at the controls'
    /// defaults.
    pub mass: (f64, [f64; 3], [f64; 6]),
    /// When the mass depends on controls: its program and the registers of m, c.g. (3), Ix,
    /// Iy, Iz, Jxy, Jxz, Jyz.
    pub mass_program: Option<(OwnedProgram, [u16; 10])>,
    /// Envelope: V range, α range, |β| max, altitude range.
    pub envelope: ([f64; 2], [f64; 2], f64, [f64; 2]),
    /// Controls.
    pub controls: Vec<ControlDef>,
    /// Engine states, then the fuel state when there is one.
    pub states: Vec<StateDef>,
    /// The fuel state (the last of `states`), if any.
    pub fuel: Option<FuelDef>,
    /// Aerodynamic program and its 18 output registers.
    pub aero: (OwnedProgram, [u16; 18]),
    /// Axes of the aerodynamic coefficients.
    pub axes: CoefficientAxes,
    /// Aerodynamic reference point (datum, m).
    pub aero_reference: [f64; 3],
    /// Propulsion program.
    pub prop: OwnedProgram,
    /// Propulsion registers: force 3, moment 3, coefficients 6, thrust coefficient, power.
    pub prop_outputs: [u16; 14],
    /// Engine-state derivative registers.
    pub state_derivatives: Vec<u16>,
    /// Engines.
    pub engines: Vec<EngineDef>,
    /// Point where the propulsion force acts (datum, m).
    pub prop_reference: [f64; 3],
    /// Static shots of the imported DAVE-ML files.
    pub shots: Vec<ShotCheck>,
    /// What the file says, as read (imports merged in): for writing it out again.
    pub source: Source,
}

/// A definition's calculations and expressions as read, before compilation
/// ([`super::export`] writes them as one native file).
#[derive(Clone, Debug, Default)]
pub struct Source {
    /// Variables and tables (imported ones under `NAME::varID`).
    pub calcs: Calculations,
    /// Named constants (the file's and the imported files' constants and set values).
    pub constants: Vec<(String, f64)>,
    /// Names bound to expressions (imported inputs, `NAME.varID` in SI).
    pub aliases: Vec<(String, Expr)>,
    /// C₀ (6), α̇ (6), β̇ (6) expressions.
    pub aero: Vec<Option<Expr>>,
    /// Force (3), moment (3), coefficients (6), thrust coefficient, power.
    pub prop: Vec<Option<Expr>>,
    /// Engine-state derivatives (not the fuel state's: it follows from the engines).
    pub states: Vec<Expr>,
    /// Engines: position (datum, m), toe, tilt (rad), thrust and power expressions.
    pub engines: Vec<EngineSrc>,
    /// The mass expressions (`mass_kg`, `cg_x`, …, `jyz_kg_m2`).
    pub mass: Vec<(String, Expr)>,
}

/// A view of the parsed TOML with the file's name and text, for located problems.
struct Doc<'t> {
    file: Arc<str>,
    text: &'t str,
    lines: LineIndex,
    problems: Problems,
}

type Val<'i> = Spanned<DeValue<'i>>;

impl<'t> Doc<'t> {
    /// The place `offset` bytes into the file.
    fn loc_at(&self, offset: usize) -> Loc {
        let (line, col) = self.lines.pos(self.text, offset);
        Loc::new(&self.file, line, col)
    }
    fn loc(&self, v: &Val<'_>) -> Loc {
        self.loc_at(v.span().start)
    }
    fn bad(&mut self, v: &Val<'_>, msg: impl Into<String>) {
        let l = self.loc(v);
        self.problems.push(&l, msg);
    }
    fn num(&mut self, v: &Val<'_>, what: &str) -> Option<f64> {
        let x = match v.get_ref() {
            DeValue::Integer(i) => i.as_str().replace('_', "").parse::<f64>().ok(),
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            _ => None,
        };
        match x {
            Some(x) if x.is_finite() => Some(x),
            Some(_) => {
                self.bad(v, format!("{what} must be a finite number"));
                None
            }
            None => {
                self.bad(v, format!("{what} must be a number, found {}", v.get_ref().type_str()));
                None
            }
        }
    }
    fn nums(&mut self, v: &Val<'_>, what: &str, n: Option<usize>) -> Option<Vec<f64>> {
        let Some(arr) = v.get_ref().as_array() else {
            self.bad(v, format!("{what} must be an array of numbers"));
            return None;
        };
        if let Some(n) = n {
            if arr.len() != n {
                self.bad(v, format!("{what} must have {n} numbers, found {}", arr.len()));
                return None;
            }
        }
        let mut out = Vec::with_capacity(arr.len());
        for x in arr.iter() {
            out.push(self.num(x, what)?);
        }
        Some(out)
    }
    fn str<'v>(&mut self, v: &'v Val<'_>, what: &str) -> Option<&'v str> {
        match v.get_ref().as_str() {
            Some(s) => Some(s),
            None => {
                self.bad(v, format!("{what} must be a string"));
                None
            }
        }
    }
    /// An expression: a number, or a string holding one.
    fn expr(&mut self, v: &Val<'_>, what: &str) -> Option<Expr> {
        if let Some(s) = v.get_ref().as_str() {
            // The string's text starts one character after its opening quote.
            let start = v.span().start + 1;
            let l = self.loc_at(start);
            return match expr::parse(s, &self.file, (l.line, l.col)) {
                Ok(e) => Some(e),
                Err(e) => {
                    let l = Loc::new(&self.file, l.line, l.col + e.offset as u32);
                    self.problems.push(&l, format!("{what}: {}", e.message));
                    None
                }
            };
        }
        self.num(v, what).map(Expr::Num)
    }
}

fn get<'a, 'i>(t: &'a DeTable<'i>, key: &str) -> Option<&'a Val<'i>> {
    t.iter().find(|(k, _)| k.get_ref().as_ref() == key).map(|(_, v)| v)
}

/// Checks that `t` has only the keys `known`.
fn only_keys(doc: &mut Doc<'_>, t: &DeTable<'_>, known: &[&str], section: &str) {
    for (k, _) in t.iter() {
        let name = k.get_ref().as_ref();
        if !known.contains(&name) {
            let l = doc.loc_at(k.span().start);
            let hint = crate::names::suggest(name, known);
            doc.problems.push(
                &l,
                format!(
                    "unknown key `{name}` in {section}{hint}; expected one of: {}",
                    known.join(", ")
                ),
            );
        }
    }
}

/// The coefficient names of the aerodynamic columns.
const COEFFS: [&str; 6] = ["CX", "CY", "CZ", "Cl", "Cm", "Cn"];

/// Reads, checks and compiles the definition file at `path`.
pub fn load(path: &Path) -> Result<Definition, Problems> {
    let label: Arc<str> = Arc::from(path.display().to_string());
    let whole = Loc::new(&label, 0, 0);
    let fail = |m: String| {
        let mut p = Problems::default();
        p.push(&whole, m);
        p
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(fail("not a file".into()));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(fail(format!(
            "the file is {} bytes; definition files of at most {MAX_FILE_BYTES} bytes are read",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        fail(format!(
            "not UTF-8 text (invalid byte at offset {}): an aircraft definition is a TOML text file",
            e.utf8_error().valid_up_to()
        ))
    })?;
    parse(path, &label, &text)
}

pub(crate) fn parse(path: &Path, label: &Arc<str>, text: &str) -> Result<Definition, Problems> {
    let mut doc = Doc {
        file: label.clone(),
        text,
        lines: LineIndex::new(text),
        problems: Problems::default(),
    };
    let root = match DeTable::parse(text) {
        Ok(r) => r,
        Err(e) => {
            let l = Loc::at_offset(label, text, e.span().map_or(0, |s| s.start));
            let mut p = Problems::default();
            p.push(&l, format!("not valid TOML: {}", e.message().trim()));
            return Err(p);
        }
    };
    let root = root.get_ref();
    const TOP: [&str; 18] = [
        "format",
        "name",
        "description",
        "atmosphere",
        "rate_term_coupling",
        "min_airspeed_m_s",
        "geometry",
        "mass",
        "envelope",
        "controls",
        "constants",
        "variables",
        "tables",
        "imports",
        "aerodynamics",
        "propulsion",
        "states",
        "fuel",
    ];
    match get(root, "format").and_then(|v| Some((v, v.get_ref().as_str()?))) {
        Some((_, "dasmat-aircraft 1")) => {}
        Some((v, other)) => {
            doc.bad(
                v,
                format!("format `{other}` is not known; this version reads `dasmat-aircraft 1`"),
            );
        }
        None => {
            let mut p = Problems::default();
            p.push(
                &Loc::new(label, 1, 1),
                "not an aircraft definition: the file must start with `format = \"dasmat-aircraft 1\"`",
            );
            return Err(p);
        }
    }
    only_keys(&mut doc, root, &TOP, "the file");
    let name = get(root, "name")
        .and_then(|v| doc.str(v, "name").map(str::to_string))
        .unwrap_or_else(|| {
            doc.problems.push(&Loc::new(label, 1, 1), "missing `name`");
            String::new()
        });
    let description = get(root, "description")
        .and_then(|v| doc.str(v, "description").map(str::to_string))
        .unwrap_or_default();
    let atmosphere = match get(root, "atmosphere") {
        Some(v) => match doc.str(v, "atmosphere") {
            Some(s @ ("fdc" | "isa")) => s.to_string(),
            Some(s) => {
                doc.bad(v, format!("unknown atmosphere `{s}`; expected `fdc` or `isa`"));
                "isa".into()
            }
            None => "isa".into(),
        },
        None => "isa".into(),
    };
    let coupling = match get(root, "rate_term_coupling") {
        Some(v) => match doc.str(v, "rate_term_coupling") {
            Some("exact") | None => RateTermCoupling::Exact,
            Some("fdc") => RateTermCoupling::FdcVdot,
            Some(s) => {
                doc.bad(
                    v,
                    format!("unknown rate_term_coupling `{s}`; expected `exact` or `fdc`"),
                );
                RateTermCoupling::Exact
            }
        },
        None => RateTermCoupling::Exact,
    };
    let min_airspeed = get(root, "min_airspeed_m_s")
        .and_then(|v| doc.num(v, "min_airspeed_m_s"))
        .unwrap_or(1.0);

    let table_of = |doc: &mut Doc<'_>, key: &str| -> Option<DeTable<'_>> {
        let v = get(root, key)?;
        match v.get_ref().as_table() {
            Some(t) => Some(t.clone()),
            None => {
                doc.bad(v, format!("`{key}` must be a table"));
                None
            }
        }
    };

    // Geometry and mass: numbers or expressions of constants and imported variables, evaluated
    // once at load.
    let mut geometry_exprs: Vec<(Expr, Loc, &str)> = vec![];
    let mut mass_exprs: Vec<(Expr, Loc, &str)> = vec![];
    match table_of(&mut doc, "geometry") {
        Some(g) => {
            only_keys(&mut doc, &g, &["chord_m", "span_m", "area_m2"], "[geometry]");
            for k in ["chord_m", "span_m", "area_m2"] {
                match get(&g, k) {
                    Some(v) => {
                        if let Some(e) = doc.expr(v, k) {
                            geometry_exprs.push((e, doc.loc(v), k));
                        }
                    }
                    None => doc
                        .problems
                        .push(&Loc::new(label, 1, 1), format!("[geometry] needs `{k}`")),
                }
            }
        }
        None => doc
            .problems
            .push(&Loc::new(label, 1, 1), "missing [geometry] (chord_m, span_m, area_m2)"),
    }

    // Constants, imports, variables and tables: the calculations.
    let mut calcs = Calculations::default();
    let mut bind = Bindings::default();
    for (i, (_, n, _)) in MODEL_INPUTS.iter().enumerate() {
        bind.inputs.insert(n.to_string(), i as u16);
    }
    if let Some(c) = table_of(&mut doc, "constants") {
        for (k, v) in c.iter() {
            if bind.inputs.contains_key(k.get_ref().as_ref()) {
                let l = doc.loc_at(k.span().start);
                doc.problems.push(
                    &l,
                    format!(
                        "constant `{}` has the name of a flight-condition input; rename it",
                        k.get_ref()
                    ),
                );
                continue;
            }
            if let Some(x) = doc.num(v, k.get_ref()) {
                bind.constants.insert(k.get_ref().to_string(), x);
            }
        }
    }
    // Controls.
    let mut controls = vec![];
    match get(root, "controls").map(|v| (v, v.get_ref().as_array())) {
        Some((_, Some(arr))) => {
            for c in arr.iter() {
                if let Some(cd) = control(&mut doc, c) {
                    if controls.iter().any(|x: &ControlDef| x.name == cd.name) {
                        doc.bad(c, format!("control `{}` is defined twice", cd.name));
                    }
                    controls.push(cd);
                }
            }
        }
        Some((v, None)) => doc.bad(v, "`controls` must be an array of tables ([[controls]])"),
        None => doc.problems.push(
            &Loc::new(label, 1, 1),
            "missing [[controls]]: an aircraft needs its controls",
        ),
    }
    for (k, c) in controls.iter().enumerate() {
        if bind.inputs.contains_key(&c.name) {
            doc.problems.push(
                &Loc::new(label, 1, 1),
                format!(
                    "control `{}` has the name of a flight-condition input; rename it",
                    c.name
                ),
            );
        }
        bind.inputs.insert(c.name.clone(), (CONDITION_INPUTS + k) as u16);
    }
    // Engine states.
    let mut states = vec![];
    let mut state_derivs = vec![];
    if let Some(v) = get(root, "states") {
        match v.get_ref().as_array() {
            Some(arr) => {
                for s in arr.iter() {
                    let Some(t) = s.get_ref().as_table() else {
                        doc.bad(s, "each [[states]] entry must be a table");
                        continue;
                    };
                    only_keys(&mut doc, t, &["name", "unit", "derivative"], "[[states]]");
                    let n = get(t, "name").and_then(|v| doc.str(v, "name").map(str::to_string));
                    let u = get(t, "unit").and_then(|v| doc.str(v, "unit").map(str::to_string));
                    let d = get(t, "derivative").and_then(|v| doc.expr(v, "derivative"));
                    match (n, d) {
                        (Some(n), Some(_))
                            if bind.inputs.contains_key(&n)
                                || bind.constants.contains_key(&n)
                                || states.iter().any(|x: &StateDef| x.name == n) =>
                        {
                            doc.bad(
                                s,
                                format!("state `{n}` has the name of an input, control, constant or state; rename it"),
                            );
                        }
                        (Some(n), Some(d)) => {
                            states.push(StateDef {
                                name: n,
                                unit: u.unwrap_or_else(|| "-".into()),
                            });
                            state_derivs.push(d);
                        }
                        _ => doc.bad(s, "a state needs `name` and `derivative`"),
                    }
                }
            }
            None => doc.bad(v, "`states` must be an array of tables ([[states]])"),
        }
    }
    // The fuel state: the last state, after the engine states.
    let fuel = table_of(&mut doc, "fuel").and_then(|f| {
        let at = get(root, "fuel")
            .map(|v| doc.loc(v))
            .unwrap_or_else(|| Loc::new(label, 1, 1));
        only_keys(&mut doc, &f, &["name", "capacity_kg", "initial_kg"], "[fuel]");
        let name = match get(&f, "name") {
            Some(v) => doc.str(v, "name")?.to_string(),
            None => "fuel".to_string(),
        };
        if bind.inputs.contains_key(&name)
            || bind.constants.contains_key(&name)
            || states.iter().any(|x: &StateDef| x.name == name)
        {
            let v = get(&f, "name");
            let l = v.map(|v| doc.loc(v)).unwrap_or_else(|| at.clone());
            doc.problems.push(
                &l,
                format!("fuel state `{name}` has the name of an input, control, constant or state; rename it"),
            );
        }
        let capacity = match get(&f, "capacity_kg") {
            Some(v) => {
                let c = doc.num(v, "capacity_kg")?;
                if !(c.is_finite() && c > 0.0) {
                    doc.bad(v, format!("capacity_kg must be a positive number of kg, is {c}"));
                }
                c
            }
            None => {
                doc.problems
                    .push(&at, "[fuel] needs `capacity_kg` (the usable fuel, kg, > 0)");
                return None;
            }
        };
        let initial = match get(&f, "initial_kg") {
            Some(v) => {
                let i = doc.num(v, "initial_kg")?;
                if !(i >= 0.0 && i <= capacity) {
                    doc.bad(
                        v,
                        format!("initial_kg is {i} kg; it must lie between 0 and capacity_kg ({capacity} kg)"),
                    );
                }
                i
            }
            None => capacity,
        };
        Some(FuelDef {
            name,
            capacity,
            initial,
            loc: at,
        })
    });
    if let Some(f) = &fuel {
        states.push(StateDef {
            name: f.name.clone(),
            unit: "kg".into(),
        });
    }
    let n_inputs = CONDITION_INPUTS + controls.len() + states.len();
    for (j, s) in states.iter().enumerate() {
        bind.inputs
            .insert(s.name.clone(), (CONDITION_INPUTS + controls.len() + j) as u16);
    }
    if let Some(v) = table_of(&mut doc, "variables") {
        for (k, e) in v.iter() {
            if let Some(expr) = doc.expr(e, k.get_ref()) {
                calcs.variables.push(Variable {
                    name: k.get_ref().to_string(),
                    expr,
                    unit: None,
                    loc: doc.loc_at(k.span().start),
                });
            }
        }
    }
    if let Some(t) = table_of(&mut doc, "tables") {
        for (k, v) in t.iter() {
            if let Some(tab) = table(&mut doc, k.get_ref(), v) {
                calcs.tables.push(tab);
            }
        }
    }
    let mut shots = vec![];
    if let Some(imports) = table_of(&mut doc, "imports") {
        for (k, v) in imports.iter() {
            import(&mut doc, path, k.get_ref(), v, &mut calcs, &mut bind, &mut shots);
        }
    }
    // Names are unique across inputs, constants, variables and tables.
    {
        let mut seen: HashMap<&str, ()> = HashMap::new();
        for n in bind.inputs.keys().chain(bind.constants.keys()) {
            seen.insert(n, ());
        }
        for v in &calcs.variables {
            if seen.insert(&v.name, ()).is_some() {
                doc.problems.push(
                    &v.loc,
                    format!(
                        "`{}` is already defined (as an input, control, state or constant)",
                        v.name
                    ),
                );
            }
        }
        for t in &calcs.tables {
            if seen.insert(&t.name, ()).is_some() {
                doc.problems.push(&t.loc, format!("`{}` is already defined", t.name));
            }
        }
    }

    match table_of(&mut doc, "mass") {
        Some(m) => {
            const KEYS: [&str; 8] = [
                "mass_kg",
                "cg_m",
                "ix_kg_m2",
                "iy_kg_m2",
                "iz_kg_m2",
                "jxy_kg_m2",
                "jxz_kg_m2",
                "jyz_kg_m2",
            ];
            only_keys(&mut doc, &m, &KEYS, "[mass]");
            for k in KEYS {
                match get(&m, k) {
                    Some(v) if k == "cg_m" => match v.get_ref().as_array() {
                        Some(a) if a.len() == 3 => {
                            for (i, x) in a.iter().enumerate() {
                                if let Some(e) = doc.expr(x, "cg_m") {
                                    mass_exprs.push((e, doc.loc(x), ["cg_x", "cg_y", "cg_z"][i]));
                                }
                            }
                        }
                        _ => doc.bad(
                            v,
                            "cg_m must be an array of 3 numbers (datum frame x aft, y right, z up)",
                        ),
                    },
                    Some(v) => {
                        if let Some(e) = doc.expr(v, k) {
                            mass_exprs.push((e, doc.loc(v), k));
                        }
                    }
                    None if k.starts_with('j') || k == "cg_m" => {}
                    None => doc.problems.push(&Loc::new(label, 1, 1), format!("[mass] needs `{k}`")),
                }
            }
        }
        None => doc.problems.push(&Loc::new(label, 1, 1), "missing [mass]"),
    }

    // Envelope.
    let mut envelope = ([0.0, 1e30], [-1e30, 1e30], 1e30, [-1e30, 1e30]);
    if let Some(e) = table_of(&mut doc, "envelope") {
        only_keys(
            &mut doc,
            &e,
            &["airspeed_m_s", "alpha_deg", "beta_max_deg", "altitude_m"],
            "[envelope]",
        );
        let pair = |doc: &mut Doc<'_>, k: &str, scale: f64| -> Option<[f64; 2]> {
            let v = get(&e, k)?;
            let p = doc.nums(v, k, Some(2))?;
            if !(p[1] > p[0]) {
                doc.bad(v, format!("{k}: the upper end must be above the lower"));
            }
            Some([p[0] * scale, p[1] * scale])
        };
        let d = std::f64::consts::PI / 180.0;
        if let Some(p) = pair(&mut doc, "airspeed_m_s", 1.0) {
            envelope.0 = p;
        }
        if let Some(p) = pair(&mut doc, "alpha_deg", d) {
            envelope.1 = p;
        }
        if let Some(b) = get(&e, "beta_max_deg").and_then(|v| doc.num(v, "beta_max_deg")) {
            envelope.2 = b * d;
        }
        if let Some(p) = pair(&mut doc, "altitude_m", 1.0) {
            envelope.3 = p;
        }
    }

    // Aerodynamics.
    let mut aero_exprs: Vec<Option<Expr>> = vec![None; 18];
    let mut axes = CoefficientAxes::Body;
    let mut aero_reference = [0.0; 3];
    if let Some(a) = table_of(&mut doc, "aerodynamics") {
        let mut known: Vec<&str> = vec!["axes", "reference_point_m", "polynomial", "alpha_dot", "beta_dot"];
        known.extend(COEFFS);
        only_keys(&mut doc, &a, &known, "[aerodynamics]");
        if let Some(v) = get(&a, "axes") {
            axes = match doc.str(v, "axes") {
                Some("body") => CoefficientAxes::Body,
                Some("stability") => CoefficientAxes::Stability,
                Some("air-path") | Some("wind") => CoefficientAxes::AirPath,
                Some(s) => {
                    doc.bad(v, format!("unknown axes `{s}`; expected body, stability or air-path"));
                    CoefficientAxes::Body
                }
                None => CoefficientAxes::Body,
            };
        }
        if let Some(v) = get(&a, "reference_point_m") {
            if let Some(p) = doc.nums(v, "reference_point_m", Some(3)) {
                aero_reference = [p[0], p[1], p[2]];
            }
        }
        let add = |slot: &mut Option<Expr>, e: Expr| {
            *slot = Some(match slot.take() {
                None => e,
                Some(acc) => Expr::bin(Binary::Add, acc, e),
            });
        };
        if let Some(v) = get(&a, "polynomial") {
            match v.get_ref().as_array() {
                Some(rows) => {
                    for row in rows.iter() {
                        let Some(cells) = row.get_ref().as_array() else {
                            doc.bad(row, "each polynomial row is [\"monomial\", CX, CY, CZ, Cl, Cm, Cn]");
                            continue;
                        };
                        if cells.len() != 7 {
                            doc.bad(
                                row,
                                format!(
                                    "a polynomial row has 7 entries (the monomial and CX, CY, CZ, Cl, Cm, Cn), found {}",
                                    cells.len()
                                ),
                            );
                            continue;
                        }
                        let Some(m) = doc.expr(&cells[0], "monomial") else {
                            continue;
                        };
                        for k in 0..6 {
                            if let Some(c) = doc.num(&cells[k + 1], COEFFS[k]) {
                                if c != 0.0 {
                                    let term = match &m {
                                        Expr::Num(x) if *x == 1.0 => Expr::Num(c),
                                        m => Expr::bin(Binary::Mul, m.clone(), Expr::Num(c)),
                                    };
                                    add(&mut aero_exprs[k], term);
                                }
                            }
                        }
                    }
                }
                None => doc.bad(v, "`polynomial` must be an array of rows"),
            }
        }
        for (k, c) in COEFFS.iter().enumerate() {
            if let Some(v) = get(&a, c) {
                if let Some(e) = doc.expr(v, c) {
                    add(&mut aero_exprs[k], e);
                }
            }
        }
        for (part, base) in [("alpha_dot", 6), ("beta_dot", 12)] {
            if let Some(v) = get(&a, part) {
                let Some(t) = v.get_ref().as_table() else {
                    doc.bad(v, format!("`{part}` must be a table of coefficients (CX = …)"));
                    continue;
                };
                only_keys(&mut doc, t, &COEFFS, &format!("[aerodynamics.{part}]"));
                for (k, c) in COEFFS.iter().enumerate() {
                    if let Some(x) = get(t, c) {
                        aero_exprs[base + k] = doc.expr(x, c);
                    }
                }
            }
        }
    } else {
        doc.problems.push(&Loc::new(label, 1, 1), "missing [aerodynamics]");
    }

    // Propulsion.
    let mut prop_exprs: Vec<Option<Expr>> = vec![None; 14];
    let mut engines_src: Vec<EngineSrc> = vec![];
    let mut prop_reference = [0.0; 3];
    if let Some(p) = table_of(&mut doc, "propulsion") {
        only_keys(
            &mut doc,
            &p,
            &[
                "force_n",
                "moment_n_m",
                "reference_point_m",
                "coefficients",
                "thrust_coefficient",
                "power_w",
                "engines",
            ],
            "[propulsion]",
        );
        for (key, base, n) in [("force_n", 0, 3), ("moment_n_m", 3, 3)] {
            if let Some(v) = get(&p, key) {
                match v.get_ref().as_array() {
                    Some(a) if a.len() == n => {
                        for (i, x) in a.iter().enumerate() {
                            prop_exprs[base + i] = doc.expr(x, key);
                        }
                    }
                    _ => doc.bad(v, format!("{key} must be an array of {n} expressions (body x, y, z)")),
                }
            }
        }
        if let Some(v) = get(&p, "reference_point_m") {
            if let Some(r) = doc.nums(v, "reference_point_m", Some(3)) {
                prop_reference = [r[0], r[1], r[2]];
            }
        }
        if let Some(v) = get(&p, "coefficients") {
            match v.get_ref().as_table() {
                Some(t) => {
                    only_keys(&mut doc, t, &COEFFS, "[propulsion.coefficients]");
                    for (k, c) in COEFFS.iter().enumerate() {
                        if let Some(x) = get(t, c) {
                            prop_exprs[6 + k] = doc.expr(x, c);
                        }
                    }
                }
                None => doc.bad(v, "`coefficients` must be a table (CX = …)"),
            }
        }
        if let Some(v) = get(&p, "thrust_coefficient") {
            prop_exprs[12] = doc.expr(v, "thrust_coefficient");
        }
        if let Some(v) = get(&p, "power_w") {
            prop_exprs[13] = doc.expr(v, "power_w");
        }
        if let Some(v) = get(&p, "engines") {
            match v.get_ref().as_array() {
                Some(arr) => {
                    for e in arr.iter() {
                        if let Some(x) = engine(&mut doc, e) {
                            engines_src.push(x);
                        }
                    }
                }
                None => doc.bad(v, "`engines` must be an array of tables ([[propulsion.engines]])"),
            }
        }
    }

    if !doc.problems.is_empty() {
        return Err(doc.problems);
    }
    // Every calculation checked as a whole (unknown names, cycles, tables).
    let mut problems = check_all(&calcs, &bind, n_inputs as u16);
    // Aerodynamics: everything but engine states; propulsion: no rates, gusts or thrust
    // coefficient; geometry and mass: none of the flight condition, controls or states.
    let aero_bind = bind.without(
        states.iter().map(|s| s.name.as_str()),
        "the aerodynamics do not see the engine states (give the propulsion coefficient increments instead)",
    );
    let prop_bind = bind.without(
        [
            "p",
            "q",
            "r",
            "p_hat",
            "q_hat",
            "r_hat",
            "thrust_coefficient",
            "u_gust",
            "alpha_gust",
            "beta_gust",
            "u_gust_asym",
            "alpha_gust_asym",
        ],
        "the propulsion does not see the body rates, the gusts or the thrust coefficient",
    );
    // Geometry: fixed at load. Mass: of the controls at most (a fuel quantity or a payload
    // given as an input), never of the flight condition or the states.
    let fixed_names: Vec<String> = bind.inputs.keys().cloned().collect();
    let geometry_bind = bind.without(
        fixed_names.iter().map(String::as_str),
        "the geometry is evaluated once, when the file is loaded: it cannot depend on the flight condition, the controls or the states",
    );
    let mut mass_names: Vec<&str> = controls.iter().map(|c| c.name.as_str()).collect();
    if let Some(f) = &fuel {
        mass_names.push(f.name.as_str());
    }
    let mass_bind = bind.without(
        fixed_names
            .iter()
            .map(String::as_str)
            .filter(|n| !mass_names.contains(n)),
        "the mass may depend on the fuel state and the controls (a payload), not on the flight condition or the engine states",
    );
    let compile = |b: &Bindings, exprs: &[Option<Expr>], problems: &mut Problems| -> Option<(OwnedProgram, Vec<u16>)> {
        let mut c = Compiler::new(&calcs, b, n_inputs as u16);
        let regs: Vec<Option<u32>> = exprs.iter().map(|e| e.as_ref().and_then(|e| c.expr(e))).collect();
        match c.finish(&regs) {
            Ok(x) => Some(x),
            Err(p) => {
                problems.0.extend(p.0);
                None
            }
        }
    };
    let aero = compile(&aero_bind, &aero_exprs, &mut problems);
    let mut all_prop = prop_exprs.clone();
    all_prop.extend(state_derivs.iter().cloned().map(Some));
    // The fuel state's derivative: ṁ_f = −Σ the engines' fuel flows, each zero while its engine
    // is failed or the tanks are empty.
    if let Some(f) = &fuel {
        let flows = engines_src
            .iter()
            .filter_map(|e| Some(e.gated(e.fuel_flow.as_ref()?, Some(f))))
            .reduce(|a, b| Expr::bin(Binary::Add, a, b));
        match flows {
            Some(sum) => all_prop.push(Some(Expr::un(super::ir::Unary::Neg, sum))),
            None => {
                problems.push(
                    &f.loc,
                    "[fuel]: no engine burns it: give the engines `fuel_flow_kg_s` (an expression, kg/s)",
                );
                all_prop.push(None);
            }
        }
    }
    for e in &engines_src {
        let f = fuel.as_ref();
        all_prop.push(Some(e.gated(&e.thrust, f)));
        all_prop.push(e.power.as_ref().map(|p| e.gated(p, f)));
        all_prop.push(e.fuel_flow.as_ref().map(|p| e.gated(p, f)));
        all_prop.push(e.off(f).map(|off| Expr::un(super::ir::Unary::Not, off)));
    }
    let prop = compile(&prop_bind, &all_prop, &mut problems);
    let exprs_of =
        |list: &[(Expr, Loc, &str)]| -> Vec<Option<Expr>> { list.iter().map(|m| Some(m.0.clone())).collect() };
    let geometry_prog = compile(&geometry_bind, &exprs_of(&geometry_exprs), &mut problems);
    let mass_prog = compile(&mass_bind, &exprs_of(&mass_exprs), &mut problems);
    problems.dedup();
    if !problems.is_empty() {
        return Err(problems);
    }
    let (Some(aero), Some(prop), Some(geometry_prog), Some(mass_prog)) = (aero, prop, geometry_prog, mass_prog) else {
        return Err(problems);
    };
    // Evaluated at the controls' default settings (the mass the summary shows, and the constant
    // mass of an aircraft whose mass depends on no control).
    let mut at_defaults = vec![0.0; n_inputs];
    for (k, c) in controls.iter().enumerate() {
        at_defaults[CONDITION_INPUTS + k] = c.default;
    }
    if let Some(f) = &fuel {
        at_defaults[n_inputs - 1] = f.initial;
    }
    let mut geometry = [0.0; 3];
    let (gv, _) = geometry_prog.0.eval(&at_defaults, &geometry_prog.1);
    for ((_, loc, k), v) in geometry_exprs.iter().zip(gv) {
        if let Some(i) = ["chord_m", "span_m", "area_m2"].iter().position(|g| g == k) {
            geometry[i] = v;
        }
        if !(v.is_finite() && v > 0.0) {
            problems.push(loc, format!("{k} must be a positive number, is {v}"));
        }
    }
    // m, c.g. (3), Ix, Iy, Iz, Jxy, Jxz, Jyz: the order of the mass program's outputs.
    const MASS_KEYS: [&str; 10] = [
        "mass_kg",
        "cg_x",
        "cg_y",
        "cg_z",
        "ix_kg_m2",
        "iy_kg_m2",
        "iz_kg_m2",
        "jxy_kg_m2",
        "jxz_kg_m2",
        "jyz_kg_m2",
    ];
    let mut m = [0.0; 10];
    let mut mass_registers = [dasmat_core::calc::NONE; 10];
    let (mv, _) = mass_prog.0.eval(&at_defaults, &mass_prog.1);
    for (((_, loc, k), v), r) in mass_exprs.iter().zip(mv).zip(&mass_prog.1) {
        if let Some(i) = MASS_KEYS.iter().position(|g| g == k) {
            m[i] = v;
            mass_registers[i] = *r;
        }
        if !v.is_finite() {
            problems.push(loc, format!("{k} evaluates to {v}"));
        }
    }
    let mass = (m[0], [m[1], m[2], m[3]], [m[4], m[5], m[6], m[7], m[8], m[9]]);
    let mass_program = (mass_prog.0.uses != 0 || fuel.is_some()).then(|| (mass_prog.0.clone(), mass_registers));
    // With a fuel state: a rigid body from empty to full tanks.
    if let Some(f) = &fuel {
        for (what, kg) in [("empty", 0.0), ("full", f.capacity)] {
            let mut at = at_defaults.clone();
            at[n_inputs - 1] = kg;
            let (v, _) = mass_prog.0.eval(&at, &mass_prog.1);
            let mut q = [0.0; 10];
            for ((_, _, k), x) in mass_exprs.iter().zip(v) {
                if let Some(i) = MASS_KEYS.iter().position(|g| g == k) {
                    q[i] = x;
                }
            }
            let ok = q.iter().all(|x| x.is_finite())
                && dasmat_core::mass::MassProperties::new(
                    q[0],
                    Vec3::new(q[1], q[2], q[3]),
                    q[4],
                    q[5],
                    q[6],
                    q[7],
                    q[8],
                    q[9],
                )
                .is_ok();
            if !ok {
                problems.push(
                    &f.loc,
                    format!(
                        "[mass] with the tanks {what} ({} = {kg} kg): m = {}, I = ({}, {}, {}) is no rigid body (the mass must be positive, the inertia that of a rigid body)",
                        f.name, q[0], q[4], q[5], q[6]
                    ),
                );
            }
        }
    }
    let mass_src: Vec<(String, Expr)> = mass_exprs.iter().map(|m| (m.2.to_string(), m.0.clone())).collect();
    if let Err(e) = dasmat_core::mass::MassProperties::new(
        mass.0,
        Vec3::new(mass.1[0], mass.1[1], mass.1[2]),
        mass.2[0],
        mass.2[1],
        mass.2[2],
        mass.2[3],
        mass.2[4],
        mass.2[5],
    ) {
        problems.push(
            &Loc::new(label, 1, 1),
            format!("[mass]: {e:?}: the mass must be positive and the inertia that of a rigid body"),
        );
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let mut aero_out = [dasmat_core::calc::NONE; 18];
    aero_out.copy_from_slice(&aero.1);
    let mut prop_outputs = [dasmat_core::calc::NONE; 14];
    prop_outputs.copy_from_slice(&prop.1[..14]);
    let k = states.len();
    let state_derivatives = prop.1[14..14 + k].to_vec();
    let engines = engines_src
        .iter()
        .enumerate()
        .map(|(i, e)| EngineDef {
            position: e.position,
            toe: e.toe,
            tilt: e.tilt,
            thrust: prop.1[14 + k + 4 * i],
            power: prop.1[14 + k + 4 * i + 1],
            fuel_flow: prop.1[14 + k + 4 * i + 2],
            running: prop.1[14 + k + 4 * i + 3],
        })
        .collect();
    Ok(Definition {
        path: path.to_path_buf(),
        name,
        description,
        atmosphere,
        coupling,
        min_airspeed,
        geometry,
        mass,
        mass_program,
        envelope,
        controls,
        states,
        fuel,
        aero: (aero.0, aero_out),
        axes,
        aero_reference,
        prop: prop.0,
        prop_outputs,
        state_derivatives,
        engines,
        prop_reference,
        shots,
        source: Source {
            constants: {
                let mut c: Vec<(String, f64)> = bind.constants.iter().map(|(k, v)| (k.clone(), *v)).collect();
                c.sort_by(|a, b| a.0.cmp(&b.0));
                c
            },
            aliases: {
                let mut a: Vec<(String, Expr)> = bind.aliases.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
                a.sort_by(|a, b| a.0.cmp(&b.0));
                a
            },
            calcs,
            aero: aero_exprs,
            prop: prop_exprs,
            states: state_derivs,
            engines: engines_src,
            mass: mass_src,
        },
    })
}

fn control(doc: &mut Doc<'_>, v: &Val<'_>) -> Option<ControlDef> {
    let Some(t) = v.get_ref().as_table() else {
        doc.bad(v, "each [[controls]] entry must be a table");
        return None;
    };
    only_keys(
        doc,
        t,
        &[
            "name",
            "unit",
            "description",
            "role",
            "limits",
            "limits_deg",
            "default",
            "default_deg",
        ],
        "[[controls]]",
    );
    let name = get(t, "name").and_then(|x| doc.str(x, "name")).map(str::to_string);
    let Some(name) = name else {
        doc.bad(v, "a control needs a `name`");
        return None;
    };
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        doc.bad(v, format!("control name `{name}`: use letters, digits and `_`"));
    }
    let unit = get(t, "unit")
        .and_then(|x| doc.str(x, "unit"))
        .unwrap_or("-")
        .to_string();
    if units::parse(&unit).is_none() {
        let at = get(t, "unit").unwrap_or(v);
        doc.bad(at, format!("control `{name}`: unknown unit `{unit}`"));
    }
    let role = match get(t, "role") {
        Some(x) => match doc.str(x, "role").map(|s| (s, parse_role(s))) {
            Some((_, Some(r))) => r,
            Some((s, None)) => {
                doc.bad(
                    x,
                    format!("unknown role `{s}`; expected pitch, roll, yaw, throttle, flaps, engine-speed, failure or other"),
                );
                Role::Other
            }
            None => Role::Other,
        },
        None => Role::Other,
    };
    let deg = std::f64::consts::PI / 180.0;
    let limits = match (get(t, "limits"), get(t, "limits_deg")) {
        (Some(x), None) => doc.nums(x, "limits", Some(2)),
        (None, Some(x)) if unit == "rad" => doc.nums(x, "limits_deg", Some(2)).map(|l| vec![l[0] * deg, l[1] * deg]),
        (None, Some(x)) => {
            doc.bad(x, "limits_deg is for controls in rad");
            None
        }
        (Some(x), Some(_)) => {
            doc.bad(x, "give `limits` or `limits_deg`, not both");
            None
        }
        (None, None) => {
            doc.bad(
                v,
                format!("control `{name}` has no limits: give `limits = [min, max]` (or `limits_deg`)"),
            );
            None
        }
    }?;
    if !(limits[1] >= limits[0]) {
        doc.bad(
            v,
            format!("control `{name}`: the upper limit must not be below the lower"),
        );
    }
    let default = match (get(t, "default"), get(t, "default_deg")) {
        (Some(x), None) => doc.num(x, "default")?,
        (None, Some(x)) if unit == "rad" => doc.num(x, "default_deg")? * deg,
        (None, Some(x)) => {
            doc.bad(x, "default_deg is for controls in rad");
            return None;
        }
        (Some(x), Some(_)) => {
            doc.bad(x, "give `default` or `default_deg`, not both");
            return None;
        }
        (None, None) if limits[0] <= 0.0 && limits[1] >= 0.0 => 0.0,
        (None, None) => 0.5 * (limits[0] + limits[1]),
    };
    if !(default >= limits[0] && default <= limits[1]) {
        let at = get(t, "default").or(get(t, "default_deg")).unwrap_or(v);
        doc.bad(
            at,
            format!(
                "control `{name}`: the default {default} lies outside its limits [{}, {}]",
                limits[0], limits[1]
            ),
        );
    }
    let description = get(t, "description")
        .and_then(|x| doc.str(x, "description"))
        .unwrap_or("")
        .to_string();
    Some(ControlDef {
        name,
        unit,
        description,
        role,
        min: limits[0],
        max: limits[1],
        default,
    })
}

/// An engine as written: its mount, its thrust, power and fuel-flow expressions (before its
/// failure input and the fuel on board gate them: [`EngineSrc::gated`]) and its failure input.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSrc {
    /// Position (datum frame, m).
    pub position: [f64; 3],
    /// Toe (rad).
    pub toe: f64,
    /// Tilt (rad).
    pub tilt: f64,
    /// Thrust (N).
    pub thrust: Expr,
    /// Shaft power (W).
    pub power: Option<Expr>,
    /// Fuel flow (kg/s).
    pub fuel_flow: Option<Expr>,
    /// The failure input's name, where it is written.
    pub failure: Option<(String, Loc)>,
}

impl EngineSrc {
    /// The condition under which the engine is off: its failure input at 0.5 or more, or (with
    /// a fuel state `fuel`) no fuel left, m_f ≤ 0; `None` when it always runs.
    pub fn off(&self, fuel: Option<&FuelDef>) -> Option<Expr> {
        let failed = self
            .failure
            .as_ref()
            .map(|(n, l)| Expr::bin(Binary::Ge, Expr::Var(n.clone(), l.clone()), Expr::Num(0.5)));
        let dry = fuel.map(|f| Expr::bin(Binary::Le, Expr::Var(f.name.clone(), f.loc.clone()), Expr::Num(0.0)));
        match (failed, dry) {
            (Some(a), Some(b)) => Some(Expr::bin(Binary::Or, a, b)),
            (a, b) => a.or(b),
        }
    }
    /// `e`, or 0 while the engine is off: if(off, 0, e).
    pub fn gated(&self, e: &Expr, fuel: Option<&FuelDef>) -> Expr {
        match self.off(fuel) {
            Some(off) => Expr::Piecewise(vec![(Expr::Num(0.0), off)], Box::new(e.clone())),
            None => e.clone(),
        }
    }
}

/// The fuel state: its name (kg), the tank's capacity and the fuel on board at the start.
#[derive(Clone, Debug, PartialEq)]
pub struct FuelDef {
    /// The state's name (expressions read it, in kg).
    pub name: String,
    /// Usable capacity (kg).
    pub capacity: f64,
    /// Initial fuel on board (kg).
    pub initial: f64,
    /// Where `[fuel]` is written.
    pub loc: Loc,
}

fn engine(doc: &mut Doc<'_>, v: &Val<'_>) -> Option<EngineSrc> {
    let Some(t) = v.get_ref().as_table() else {
        doc.bad(v, "each [[propulsion.engines]] entry must be a table");
        return None;
    };
    only_keys(
        doc,
        t,
        &[
            "name",
            "position_m",
            "toe_deg",
            "tilt_deg",
            "toe_rad",
            "tilt_rad",
            "thrust_n",
            "power_w",
            "fuel_flow_kg_s",
            "failure",
        ],
        "[[propulsion.engines]]",
    );
    let pos = match get(t, "position_m") {
        Some(x) => doc.nums(x, "position_m", Some(3))?,
        None => vec![0.0; 3],
    };
    let deg = std::f64::consts::PI / 180.0;
    let angle = |doc: &mut Doc<'_>, k: &str| -> f64 {
        match (get(t, &format!("{k}_deg")), get(t, &format!("{k}_rad"))) {
            (Some(x), None) => doc.num(x, k).unwrap_or(0.0) * deg,
            (None, Some(x)) => doc.num(x, k).unwrap_or(0.0),
            (Some(x), Some(_)) => {
                doc.bad(x, format!("give {k}_deg or {k}_rad, not both"));
                0.0
            }
            (None, None) => 0.0,
        }
    };
    let (toe, tilt) = (angle(doc, "toe"), angle(doc, "tilt"));
    let Some(thrust) = get(t, "thrust_n").and_then(|x| doc.expr(x, "thrust_n")) else {
        doc.bad(v, "an engine needs `thrust_n` (an expression, N)");
        return None;
    };
    // A failure input: the engine gives no thrust, power or fuel flow while it is at 0.5 or more.
    let failure = match get(t, "failure") {
        Some(fv) => Some((doc.str(fv, "failure")?.to_string(), doc.loc(fv))),
        None => None,
    };
    let power = get(t, "power_w").and_then(|x| doc.expr(x, "power_w"));
    let fuel_flow = get(t, "fuel_flow_kg_s").and_then(|x| doc.expr(x, "fuel_flow_kg_s"));
    Some(EngineSrc {
        position: [pos[0], pos[1], pos[2]],
        toe,
        tilt,
        thrust,
        power,
        fuel_flow,
        failure,
    })
}

fn table(doc: &mut Doc<'_>, name: &str, v: &Val<'_>) -> Option<Table> {
    let Some(t) = v.get_ref().as_table() else {
        doc.bad(
            v,
            format!("table `{name}` must be a TOML table with breakpoints and values"),
        );
        return None;
    };
    only_keys(
        doc,
        t,
        &["breakpoints", "values", "extrapolate"],
        &format!("[tables.{name}]"),
    );
    let loc = doc.loc(v);
    let Some(bv) = get(t, "breakpoints") else {
        doc.bad(
            v,
            format!("table `{name}` needs `breakpoints` (one array per dimension)"),
        );
        return None;
    };
    let Some(barr) = bv.get_ref().as_array() else {
        doc.bad(bv, "breakpoints must be an array of arrays");
        return None;
    };
    let mut breakpoints = vec![];
    for b in barr.iter() {
        breakpoints.push(doc.nums(b, "breakpoints", None)?);
    }
    let Some(vv) = get(t, "values") else {
        doc.bad(v, format!("table `{name}` needs `values`"));
        return None;
    };
    let mut values = vec![];
    flatten(doc, vv, &mut values, 0)?;
    let dims = breakpoints.len();
    let extrapolate = match get(t, "extrapolate") {
        Some(x) => {
            let arr = x.get_ref().as_array();
            match arr {
                Some(a) if a.len() == dims => {
                    let mut out = vec![];
                    for e in a.iter() {
                        out.push(match doc.str(e, "extrapolate")? {
                            "neither" => Extrapolate::Neither,
                            "min" => Extrapolate::Min,
                            "max" => Extrapolate::Max,
                            "both" => Extrapolate::Both,
                            s => {
                                doc.bad(
                                    e,
                                    format!("unknown extrapolation `{s}`; expected neither, min, max or both"),
                                );
                                return None;
                            }
                        });
                    }
                    out
                }
                _ => {
                    doc.bad(x, format!("extrapolate must list one rule per dimension ({dims})"));
                    return None;
                }
            }
        }
        None => vec![Extrapolate::Neither; dims],
    };
    let size: usize = breakpoints
        .iter()
        .map(Vec::len)
        .fold(1usize, |a, b| a.saturating_mul(b));
    if size != values.len() {
        doc.bad(
            vv,
            format!(
                "table `{name}` has {} values but its breakpoints ({}) make {size}",
                values.len(),
                breakpoints
                    .iter()
                    .map(|b| b.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" × ")
            ),
        );
        return None;
    }
    for (k, b) in breakpoints.iter().enumerate() {
        if let Some(i) = b.windows(2).position(|w| !(w[1] > w[0])) {
            doc.bad(
                &barr[k],
                format!(
                    "table `{name}`: breakpoints of dimension {} are not strictly increasing ({} then {})",
                    k + 1,
                    b[i],
                    b[i + 1]
                ),
            );
            return None;
        }
    }
    Some(Table {
        name: name.to_string(),
        breakpoints,
        extrapolate,
        values,
        loc,
    })
}

fn flatten(doc: &mut Doc<'_>, v: &Val<'_>, out: &mut Vec<f64>, depth: usize) -> Option<()> {
    if depth > MAX_NESTING {
        doc.bad(v, "values nested too deeply");
        return None;
    }
    match v.get_ref().as_array() {
        Some(a) => {
            for x in a.iter() {
                flatten(doc, x, out, depth + 1)?;
            }
            if out.len() > super::compile::MAX_TABLE_POINTS {
                doc.bad(
                    v,
                    format!("more than {} values in one table", super::compile::MAX_TABLE_POINTS),
                );
                return None;
            }
            Some(())
        }
        None => {
            out.push(doc.num(v, "a table value")?);
            Some(())
        }
    }
}

fn import(
    doc: &mut Doc<'_>,
    path: &Path,
    name: &str,
    v: &Val<'_>,
    calcs: &mut Calculations,
    bind: &mut Bindings,
    shots: &mut Vec<ShotCheck>,
) {
    let Some(t) = v.get_ref().as_table() else {
        doc.bad(v, format!("import `{name}` must be a table with `file` and `bind`"));
        return;
    };
    only_keys(doc, t, &["file", "bind", "set"], &format!("[imports.{name}]"));
    let Some(fv) = get(t, "file") else {
        doc.bad(
            v,
            format!("import `{name}` needs `file` (a DAVE-ML file, relative to this one)"),
        );
        return;
    };
    let Some(file) = doc.str(fv, "file") else { return };
    // An aircraft is its folder: imports lie below the definition file, by relative paths
    // without `..`, and not through links.
    let rel = Path::new(file);
    if rel.is_absolute() || rel.components().any(|c| !matches!(c, std::path::Component::Normal(_))) {
        doc.bad(
            fv,
            format!("import `{name}`: `{file}` must be a relative path below this file's folder, without `..`"),
        );
        return;
    }
    let base = path.parent().unwrap_or(Path::new("."));
    if let Err(m) = crate::fileio::paths::readable(base, rel, file) {
        doc.bad(fv, format!("import `{name}`: {m}"));
        return;
    }
    let full = base.join(file);
    let model = match daveml::read_file(&full) {
        Ok(m) => m,
        Err(p) => {
            doc.problems.0.extend(p.0);
            return;
        }
    };
    let prefix = |id: &str| format!("{name}::{id}");
    // The file's own calculations, namespaced.
    let rename = |e: &Expr| -> Expr { e.renamed(&prefix) };
    for var in &model.calcs.variables {
        calcs.variables.push(Variable {
            name: prefix(&var.name),
            expr: rename(&var.expr),
            unit: var.unit.clone(),
            loc: var.loc.clone(),
        });
    }
    for tab in &model.calcs.tables {
        let mut tab = tab.clone();
        tab.name = prefix(&tab.name);
        calcs.tables.push(tab);
    }
    let units_of: HashMap<&str, &str> = model
        .vars
        .iter()
        .map(|v| (v.var_id.as_str(), v.units.as_str()))
        .collect();
    let var_of: HashMap<&str, &daveml::DaveVar> = model.vars.iter().map(|v| (v.var_id.as_str(), v)).collect();
    // Bound inputs: `varID = "expression in SI"`, converted to the variable's unit.
    let mut bound: HashMap<String, ()> = HashMap::new();
    if let Some(b) = get(t, "bind") {
        match b.get_ref().as_table() {
            Some(bt) => {
                for (k, e) in bt.iter() {
                    let id = k.get_ref().to_string();
                    let Some(u) = units_of.get(id.as_str()) else {
                        let ids: Vec<&str> = units_of.keys().copied().collect();
                        let l = doc.loc_at(k.span().start);
                        doc.problems.push(
                            &l,
                            format!("`{id}` is not a variable of {file}{}", crate::names::suggest(&id, &ids)),
                        );
                        continue;
                    };
                    let Some(ex) = doc.expr(e, &id) else { continue };
                    let si = si_unit(u);
                    match units::conversion(si, u) {
                        Ok(f) => {
                            let mut ex = if f == 1.0 {
                                ex
                            } else {
                                Expr::bin(Binary::Mul, ex, Expr::Num(f))
                            };
                            // The variable's own limits (DAVE-ML minValue, maxValue) apply to
                            // what is bound to it.
                            if let Some(v) = var_of.get(id.as_str()) {
                                if let Some(lo) = v.min_value {
                                    ex = Expr::bin(Binary::Max, ex, Expr::Num(lo));
                                }
                                if let Some(hi) = v.max_value {
                                    ex = Expr::bin(Binary::Min, ex, Expr::Num(hi));
                                }
                            }
                            bind.aliases.insert(prefix(&id), ex);
                            bound.insert(id, ());
                        }
                        Err(m) => doc.bad(e, format!("cannot bind `{id}` [{u}]: {m}")),
                    }
                }
            }
            None => doc.bad(b, "`bind` must be a table: varID = \"expression\""),
        }
    }
    // Set constants: `varID = number` in the variable's own unit (overrides initialValue).
    let mut set: HashMap<String, f64> = HashMap::new();
    if let Some(s) = get(t, "set") {
        match s.get_ref().as_table() {
            Some(st) => {
                for (k, x) in st.iter() {
                    let id = k.get_ref().to_string();
                    let settable = var_of.get(id.as_str()).is_some_and(|v| !v.computed);
                    if !settable {
                        let ids: Vec<&str> = model
                            .vars
                            .iter()
                            .filter(|v| !v.computed)
                            .map(|v| v.var_id.as_str())
                            .collect();
                        let l = doc.loc_at(k.span().start);
                        doc.problems.push(
                            &l,
                            format!(
                                "`{id}` is not an input or constant of {file}{}; `set` gives those a value",
                                crate::names::suggest(&id, &ids)
                            ),
                        );
                        continue;
                    }
                    if let Some(n) = doc.num(x, k.get_ref()) {
                        set.insert(id, n);
                    }
                }
            }
            None => doc.bad(s, "`set` must be a table: varID = number (in the variable's unit)"),
        }
    }
    let computed: HashMap<&str, ()> = model.calcs.variables.iter().map(|v| (v.name.as_str(), ())).collect();
    for var in &model.vars {
        if computed.contains_key(var.var_id.as_str()) || bound.contains_key(&var.var_id) {
            continue;
        }
        let value = set.get(&var.var_id).copied().or(var.initial).unwrap_or(0.0);
        bind.constants.insert(prefix(&var.var_id), var.limit(value));
    }
    // Every variable readable from the native file as `name.varID`, converted to SI.
    for var in &model.vars {
        let si = si_unit(&var.units);
        let f = match units::conversion(&var.units, si) {
            Ok(f) => f,
            Err(m) => {
                bind.unavailable.insert(
                    format!("{name}.{}", var.var_id),
                    format!("it cannot be converted to SI ({m})"),
                );
                continue;
            }
        };
        let raw = Expr::Var(prefix(&var.var_id), var.loc.clone());
        let e = if f == 1.0 {
            raw
        } else {
            Expr::bin(Binary::Mul, raw, Expr::Num(f))
        };
        bind.aliases.insert(format!("{name}.{}", var.var_id), e);
    }
    // The shots, checked against a program of the file alone.
    if !model.shots.is_empty() {
        let inputs: Vec<String> = model
            .vars
            .iter()
            .filter(|v| !computed.contains_key(v.var_id.as_str()))
            .map(|v| v.var_id.clone())
            .collect();
        let mut b = Bindings::default();
        for (i, id) in inputs.iter().enumerate() {
            b.inputs.insert(id.clone(), i as u16);
        }
        let mut c = Compiler::new(&model.calcs, &b, inputs.len() as u16);
        let mut regs = vec![];
        for var in &model.calcs.variables {
            regs.push(c.variable(&var.name, &var.loc));
        }
        if let Ok((prog, out)) = c.finish(&regs) {
            let mut registers: HashMap<String, u16> =
                model.calcs.variables.iter().map(|v| v.name.clone()).zip(out).collect();
            for (i, id) in inputs.iter().enumerate() {
                registers.insert(id.clone(), i as u16);
            }
            shots.push(ShotCheck {
                import: name.to_string(),
                program: Arc::new(prog),
                inputs,
                shots: model.shots.clone(),
                names: model.vars.iter().map(|v| (v.name.clone(), v.var_id.clone())).collect(),
                registers,
                initial: model
                    .vars
                    .iter()
                    .filter_map(|v| Some((v.var_id.clone(), v.initial?)))
                    .collect(),
            });
        }
    }
}

/// The SI unit of the quantity a unit measures (for conversions at an import's edge).
pub(crate) fn si_unit(u: &str) -> &'static str {
    match units::parse(u).map(|x| x.dim) {
        Some([1, 0, 0, 0, 0]) => "m",
        Some([2, 0, 0, 0, 0]) => "m^2",
        Some([1, 0, -1, 0, 0]) => "m/s",
        Some([1, 0, -2, 0, 0]) => "m/s^2",
        Some([0, 1, 0, 0, 0]) => "kg",
        Some([2, 1, 0, 0, 0]) => "kg*m^2",
        Some([1, 1, -2, 0, 0]) => "N",
        Some([2, 1, -2, 0, 0]) => "N*m",
        Some([-1, 1, -2, 0, 0]) => "Pa",
        Some([0, 0, 0, 1, 0]) => "rad",
        Some([0, 0, -1, 1, 0]) => "rad/s",
        Some([0, 0, 0, -1, 0]) => "_rad",
        Some([0, 0, 1, -1, 0]) => "s_rad",
        Some([0, 0, 1, 0, 0]) => "s",
        Some([0, 0, 0, 0, 1]) => "K",
        Some([2, 1, -3, 0, 0]) => "W",
        _ => "nd",
    }
}
