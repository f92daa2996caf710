//! A definition written out as one native file (`dasmat aircraft export FILE --toml OUT`):
//! every calculation of the file and of its DAVE-ML imports, flattened, with the numbers in
//! full precision, so that reading it back computes the same bits.
//!
//! Imported names (`aero::cx`, the file's own variable; `aero.cx`, the same in SI) become
//! `aero__cx` and `aero.cx`.

use super::ir::{Binary, Expr, Unary};
use super::native::Definition;
use dasmat_core::aero::CoefficientAxes;
use dasmat_core::calc::Extrapolate;
use dasmat_core::model::RateTermCoupling;
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

/// The functions of the expression language: a table of one of these names could not be
/// called (`sin(x)` is the sine).
const FUNCTIONS: [&str; 17] = [
    "abs", "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "exp", "ln", "log10", "floor", "ceil", "atan2", "min",
    "max", "if",
];

/// True when `n` reads back as one name in an expression: a letter or `_`, then letters,
/// digits, `_` and `.` (ASCII), as the expression parser reads names.
fn readable(n: &str) -> bool {
    let mut chars = n.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
}

/// The names the written file gives the definition's variables, tables, constants and bound
/// names: each one the native format reads back as itself and no other.
///
/// A name that is readable stays as it is; an imported one (`aero::cx`) becomes `aero__cx`
/// when that is free. Any other (a DAVE-ML varID such as `c-k`, `1x`, `a b` or `α`, a table
/// named like a function) is spelled with its other characters as `_` (a `_` first when it
/// does not start with a letter, one after a function's name), with `_2`, `_3`, … added
/// until it is no other name's.
struct Names {
    /// (name, is a table) → the name written.
    written: HashMap<(String, bool), String>,
}

/// What the written file defines of a definition's names: the constants, the bound names and
/// the variables that the compiler sees (an input hides a constant, a bound name or a
/// variable of its name, a constant a bound name or a variable, a bound name a variable,
/// as [`super::compile::Compiler`] looks names up), and the tables.
struct Written<'d> {
    constants: Vec<&'d (String, f64)>,
    aliases: Vec<&'d (String, Expr)>,
    variables: Vec<&'d super::ir::Variable>,
    tables: Vec<&'d super::ir::Table>,
}

impl<'d> Written<'d> {
    fn new(d: &'d Definition, inputs: &HashSet<String>) -> Self {
        let src = &d.source;
        let constants: Vec<&(String, f64)> = src.constants.iter().filter(|c| !inputs.contains(&c.0)).collect();
        let hidden: HashSet<&str> = constants.iter().map(|c| c.0.as_str()).collect();
        let aliases: Vec<&(String, Expr)> = src
            .aliases
            .iter()
            .filter(|a| !inputs.contains(&a.0) && !hidden.contains(a.0.as_str()))
            .collect();
        let hidden: HashSet<&str> = hidden.into_iter().chain(aliases.iter().map(|a| a.0.as_str())).collect();
        let variables = src
            .calcs
            .variables
            .iter()
            .filter(|v| !inputs.contains(&v.name) && !hidden.contains(v.name.as_str()))
            .collect();
        Self {
            constants,
            aliases,
            variables,
            tables: src.calcs.tables.iter().collect(),
        }
    }
}

/// The names the file reads as inputs: the flight condition, the controls and the states.
fn inputs(d: &Definition) -> HashSet<String> {
    dasmat_core::calc::MODEL_INPUTS
        .iter()
        .map(|(_, n, _)| n.to_string())
        .chain(d.controls.iter().map(|c| c.name.clone()))
        .chain(d.states.iter().map(|s| s.name.clone()))
        .collect()
}

impl Names {
    fn new(inputs: &HashSet<String>, w: &Written<'_>) -> Names {
        // Names the file reads as inputs are never given to another.
        let mut taken = inputs.clone();
        // (name, is a table), in a fixed order.
        let mut all: Vec<(&str, bool)> = w
            .variables
            .iter()
            .map(|v| (v.name.as_str(), false))
            .chain(w.tables.iter().map(|t| (t.name.as_str(), true)))
            .chain(w.constants.iter().map(|c| (c.0.as_str(), false)))
            .chain(w.aliases.iter().map(|a| (a.0.as_str(), false)))
            .collect();
        all.sort();
        all.dedup();
        let as_is = |n: &str, table: bool| readable(n) && !(table && FUNCTIONS.contains(&n));
        let mut written = HashMap::new();
        // The file's own readable names first, then the imported ones with `__`, then the
        // rest, spelled out.
        for pass in 0..3 {
            for &(n, table) in &all {
                let k = (n.to_string(), table);
                if written.contains_key(&k) {
                    continue;
                }
                let plain = n.replace("::", "__");
                let w = match pass {
                    0 if plain == n && as_is(n, table) && !taken.contains(n) => plain,
                    1 if as_is(&plain, table) && !taken.contains(&plain) => plain,
                    2 => {
                        let mut w: String = plain
                            .chars()
                            .map(|c| {
                                if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
                                    c
                                } else {
                                    '_'
                                }
                            })
                            .collect();
                        if !w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
                            w.insert(0, '_');
                        }
                        if FUNCTIONS.contains(&w.as_str()) {
                            w.push('_');
                        }
                        let mut i = 2;
                        let mut unique = w.clone();
                        while taken.contains(&unique) {
                            unique = format!("{w}_{i}");
                            i += 1;
                        }
                        unique
                    }
                    _ => continue,
                };
                taken.insert(w.clone());
                written.insert(k, w);
            }
        }
        Names { written }
    }
    /// Names as they are.
    fn identity() -> Names {
        Names {
            written: HashMap::new(),
        }
    }
    /// The name the variable (or table, `table`) `n` is written as: inputs as they are.
    fn of<'n>(&'n self, n: &'n str, table: bool) -> &'n str {
        self.written.get(&(n.to_string(), table)).map_or(n, String::as_str)
    }
}

/// A number that reads back to the same bits.
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// A TOML string holding `s`, as the `toml` crate writes it (every character TOML needs
/// escaped, escaped).
fn quoted(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A TOML key: a name as written, quoted (names may hold `.`; written names are one line).
fn key(names: &Names, n: &str, table: bool) -> String {
    quoted(names.of(n, table))
}

fn prec(e: &Expr) -> u8 {
    match e {
        Expr::Bin(op, ..) => match op {
            Binary::Or => 1,
            Binary::And => 2,
            Binary::Lt | Binary::Le | Binary::Gt | Binary::Ge | Binary::Eq | Binary::Ne => 3,
            Binary::Add | Binary::Sub => 4,
            Binary::Mul | Binary::Div | Binary::Rem => 5,
            Binary::Pow => 7,
            Binary::Atan2 | Binary::Min | Binary::Max => 9,
        },
        Expr::Un(Unary::Neg | Unary::Not, _) => 6,
        Expr::Num(v) if *v < 0.0 || v.is_sign_negative() => 6,
        _ => 9,
    }
}

/// The expression as text the expression parser reads back to the same tree (up to a
/// negated literal, which reads back as the negative literal: the same value), its names as
/// they are (imported ones, `aero::cx`, as `aero__cx`).
pub fn expr(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e, &Names::identity());
    out.replace("::", "__")
}

/// Writes `e` to `out`, its names as `names` writes them. Without recursion (a sum of many
/// terms is as deep as it is long), into one string (no text copied more than once).
fn write_expr(out: &mut String, e: &Expr, names: &Names) {
    enum Part<'e> {
        Expr(&'e Expr, bool),
        Text(&'static str),
    }
    let mut todo = vec![Part::Expr(e, false)];
    while let Some(part) = todo.pop() {
        let (e, parens) = match part {
            Part::Text(t) => {
                out.push_str(t);
                continue;
            }
            Part::Expr(e, parens) => (e, parens),
        };
        if parens {
            out.push('(');
            todo.push(Part::Text(")"));
        }
        match e {
            Expr::Num(v) => out.push_str(&num(*v)),
            Expr::Var(n, _) => out.push_str(names.of(n, false)),
            Expr::Un(op @ (Unary::Neg | Unary::Not), a) => {
                out.push(if *op == Unary::Neg { '-' } else { '!' });
                todo.push(Part::Expr(a, prec(a) < 7));
            }
            Expr::Un(op, a) => {
                let f = match op {
                    Unary::Abs => "abs",
                    Unary::Sqrt => "sqrt",
                    Unary::Sin => "sin",
                    Unary::Cos => "cos",
                    Unary::Tan => "tan",
                    Unary::Asin => "asin",
                    Unary::Acos => "acos",
                    Unary::Atan => "atan",
                    Unary::Exp => "exp",
                    Unary::Ln => "ln",
                    Unary::Log10 => "log10",
                    Unary::Floor => "floor",
                    Unary::Ceil => "ceil",
                    Unary::Neg | Unary::Not => "",
                };
                out.push_str(f);
                out.push('(');
                todo.extend([Part::Text(")"), Part::Expr(a, false)]);
            }
            Expr::Bin(op @ (Binary::Atan2 | Binary::Min | Binary::Max), a, b) => {
                out.push_str(match op {
                    Binary::Atan2 => "atan2(",
                    Binary::Min => "min(",
                    _ => "max(",
                });
                todo.extend([
                    Part::Text(")"),
                    Part::Expr(b, false),
                    Part::Text(", "),
                    Part::Expr(a, false),
                ]);
            }
            Expr::Bin(Binary::Pow, a, b) => {
                // Right-associative, above the unary operators: -x^2 is -(x²).
                todo.extend([
                    Part::Expr(b, prec(b) < 6),
                    Part::Text(" ^ "),
                    Part::Expr(a, prec(a) <= 7),
                ]);
            }
            Expr::Bin(op, a, b) => {
                let s = match op {
                    Binary::Add => " + ",
                    Binary::Sub => " - ",
                    Binary::Mul => " * ",
                    Binary::Div => " / ",
                    Binary::Rem => " % ",
                    Binary::Lt => " < ",
                    Binary::Le => " <= ",
                    Binary::Gt => " > ",
                    Binary::Ge => " >= ",
                    Binary::Eq => " == ",
                    Binary::Ne => " != ",
                    Binary::And => " && ",
                    _ => " || ",
                };
                // Left-associative: the left operand needs parentheses only when it binds more
                // loosely, the right one also when it binds the same.
                let p = prec(e);
                todo.extend([Part::Expr(b, prec(b) <= p), Part::Text(s), Part::Expr(a, prec(a) < p)]);
            }
            Expr::Piecewise(pieces, otherwise) => {
                // if(c₀, v₀, if(c₁, v₁, … otherwise)).
                for _ in pieces {
                    todo.push(Part::Text(")"));
                }
                todo.push(Part::Expr(otherwise, false));
                for (v, c) in pieces.iter().rev() {
                    todo.extend([
                        Part::Text(", "),
                        Part::Expr(v, false),
                        Part::Text(", "),
                        Part::Expr(c, false),
                        Part::Text("if("),
                    ]);
                }
            }
            Expr::Table(n, args, _) => {
                out.push_str(names.of(n, true));
                out.push('(');
                todo.push(Part::Text(")"));
                for (i, a) in args.iter().enumerate().rev() {
                    todo.push(Part::Expr(a, false));
                    if i > 0 {
                        todo.push(Part::Text(", "));
                    }
                }
            }
        }
    }
}

fn arr(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", s.join(", "))
}

const COEFFS: [&str; 6] = ["CX", "CY", "CZ", "Cl", "Cm", "Cn"];

/// The native file for definition `d`.
pub fn native_toml(d: &Definition) -> Result<String, String> {
    let src = &d.source;
    let inputs = inputs(d);
    let written = Written::new(d, &inputs);
    let names = Names::new(&inputs, &written);
    let expr = |e: &Expr| -> String {
        let mut out = String::new();
        write_expr(&mut out, e, &names);
        out
    };
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "# {} — written by `dasmat aircraft export` from {} (imports flattened).",
        super::codegen::one_line(&d.name),
        super::codegen::one_line(&d.path.display().to_string())
    );
    let _ = writeln!(w, "format = \"dasmat-aircraft 1\"");
    let _ = writeln!(w, "name = {}", quoted(&d.name));
    let _ = writeln!(w, "description = {}", quoted(&d.description));
    let _ = writeln!(w, "atmosphere = {}", quoted(&d.atmosphere));
    let coupling = match d.coupling {
        RateTermCoupling::Exact => "exact",
        RateTermCoupling::FdcVdot => "fdc",
    };
    let _ = writeln!(w, "rate_term_coupling = \"{coupling}\"");
    let _ = writeln!(w, "min_airspeed_m_s = {}", num(d.min_airspeed));
    let [c, b, a] = d.geometry;
    let _ = writeln!(
        w,
        "\n[geometry]\nchord_m = {}\nspan_m = {}\narea_m2 = {}",
        num(c),
        num(b),
        num(a)
    );
    let (m, cg, i) = d.mass;
    if d.mass_program.is_some() {
        // The mass depends on controls: its expressions.
        let get = |k: &str| {
            src.mass
                .iter()
                .find(|(n, _)| n == k)
                .map_or("0.0".to_string(), |(_, e)| expr(e))
        };
        let _ = writeln!(
            w,
            "\n[mass]\nmass_kg = {}\ncg_m = [{}, {}, {}]",
            quoted(&get("mass_kg")),
            quoted(&get("cg_x")),
            quoted(&get("cg_y")),
            quoted(&get("cg_z"))
        );
        for k in ["ix", "iy", "iz", "jxy", "jxz", "jyz"] {
            let _ = writeln!(w, "{k}_kg_m2 = {}", quoted(&get(&format!("{k}_kg_m2"))));
        }
    } else {
        let _ = writeln!(w, "\n[mass]\nmass_kg = {}\ncg_m = {}", num(m), arr(&cg));
        for (k, v) in ["ix", "iy", "iz", "jxy", "jxz", "jyz"].iter().zip(i) {
            let _ = writeln!(w, "{k}_kg_m2 = {}", num(v));
        }
    }
    let (va, aa, bm, ha) = d.envelope;
    let big = |x: f64| x.abs() >= 1e29;
    let _ = writeln!(w, "\n[envelope]\nairspeed_m_s = {}", arr(&va));
    let deg = 180.0 / std::f64::consts::PI;
    if !big(aa[0]) || !big(aa[1]) {
        let _ = writeln!(w, "alpha_deg = {}", arr(&[aa[0] * deg, aa[1] * deg]));
    }
    if !big(bm) {
        let _ = writeln!(w, "beta_max_deg = {}", num(bm * deg));
    }
    if !big(ha[0]) || !big(ha[1]) {
        let _ = writeln!(w, "altitude_m = {}", arr(&ha));
    }
    for ctl in &d.controls {
        let _ = writeln!(
            w,
            "\n[[controls]]\nname = {}\nunit = {}\nrole = \"{}\"\ndescription = {}\nlimits = {}\ndefault = {}",
            quoted(&ctl.name),
            quoted(&ctl.unit),
            ctl.role.name(),
            quoted(&ctl.description),
            arr(&[ctl.min, ctl.max]),
            num(ctl.default)
        );
    }
    if !written.constants.is_empty() {
        let _ = writeln!(w, "\n[constants]");
        for (k, v) in &written.constants {
            let _ = writeln!(w, "{} = {}", key(&names, k, false), num(*v));
        }
    }
    // Variables (the file's and the bound names) and tables in name order: a written file
    // written again is the same file.
    let mut vars: Vec<(String, String)> = written
        .variables
        .iter()
        .map(|v| (names.of(&v.name, false).to_string(), expr(&v.expr)))
        .chain(
            written
                .aliases
                .iter()
                .map(|(k, e)| (names.of(k, false).to_string(), expr(e))),
        )
        .collect();
    vars.sort();
    let _ = writeln!(w, "\n[variables]");
    for (k, e) in &vars {
        let _ = writeln!(w, "{} = {}", quoted(k), quoted(e));
    }
    let mut tables = written.tables.clone();
    tables.sort_by_key(|t| names.of(&t.name, true));
    for t in tables {
        let bps: Vec<String> = t.breakpoints.iter().map(|b| arr(b)).collect();
        let ext: Vec<&str> = t
            .extrapolate
            .iter()
            .map(|e| match e {
                Extrapolate::Neither => "\"neither\"",
                Extrapolate::Min => "\"min\"",
                Extrapolate::Max => "\"max\"",
                Extrapolate::Both => "\"both\"",
            })
            .collect();
        let _ = writeln!(
            w,
            "\n[tables.{}]\nbreakpoints = [{}]\nextrapolate = [{}]\nvalues = {}",
            key(&names, &t.name, true),
            bps.join(", "),
            ext.join(", "),
            arr(&t.values)
        );
    }
    for (st, e) in d.states.iter().zip(&src.states) {
        let _ = writeln!(
            w,
            "\n[[states]]\nname = {}\nunit = {}\nderivative = {}",
            quoted(&st.name),
            quoted(&st.unit),
            quoted(&expr(e))
        );
    }
    let axes = match d.axes {
        CoefficientAxes::Body => "body",
        CoefficientAxes::Stability => "stability",
        CoefficientAxes::AirPath => "air-path",
    };
    let _ = writeln!(
        w,
        "\n[aerodynamics]\naxes = \"{axes}\"\nreference_point_m = {}",
        arr(&d.aero_reference)
    );
    let table_of = |exprs: &[Option<Expr>]| -> String {
        let items: Vec<String> = COEFFS
            .iter()
            .zip(exprs)
            .filter_map(|(c, e)| Some(format!("{c} = {}", quoted(&expr(e.as_ref()?)))))
            .collect();
        format!("{{ {} }}", items.join(", "))
    };
    for (k, e) in COEFFS.iter().zip(&src.aero) {
        if let Some(e) = e {
            let _ = writeln!(w, "{k} = {}", quoted(&expr(e)));
        }
    }
    for (part, from) in [("alpha_dot", 6), ("beta_dot", 12)] {
        if src.aero[from..from + 6].iter().any(Option::is_some) {
            let _ = writeln!(w, "{part} = {}", table_of(&src.aero[from..from + 6]));
        }
    }
    let _ = writeln!(w, "\n[propulsion]\nreference_point_m = {}", arr(&d.prop_reference));
    let three = |es: &[Option<Expr>]| -> String {
        let v: Vec<String> = es
            .iter()
            .map(|e| quoted(&e.as_ref().map_or("0".into(), expr)))
            .collect();
        format!("[{}]", v.join(", "))
    };
    if src.prop[0..3].iter().any(Option::is_some) {
        let _ = writeln!(w, "force_n = {}", three(&src.prop[0..3]));
    }
    if src.prop[3..6].iter().any(Option::is_some) {
        let _ = writeln!(w, "moment_n_m = {}", three(&src.prop[3..6]));
    }
    if src.prop[6..12].iter().any(Option::is_some) {
        let _ = writeln!(w, "coefficients = {}", table_of(&src.prop[6..12]));
    }
    if let Some(e) = &src.prop[12] {
        let _ = writeln!(w, "thrust_coefficient = {}", quoted(&expr(e)));
    }
    if let Some(e) = &src.prop[13] {
        let _ = writeln!(w, "power_w = {}", quoted(&expr(e)));
    }
    for e in &src.engines {
        let _ = writeln!(
            w,
            "\n[[propulsion.engines]]\nposition_m = {}\ntoe_rad = {}\ntilt_rad = {}\nthrust_n = {}",
            arr(&e.position),
            num(e.toe),
            num(e.tilt),
            quoted(&expr(&e.thrust))
        );
        if let Some(p) = &e.power {
            let _ = writeln!(w, "power_w = {}", quoted(&expr(p)));
        }
        if let Some(p) = &e.fuel_flow {
            let _ = writeln!(w, "fuel_flow_kg_s = {}", quoted(&expr(p)));
        }
        if let Some((n, _)) = &e.failure {
            let _ = writeln!(w, "failure = {}", quoted(n));
        }
    }
    if let Some(f) = &d.fuel {
        let _ = writeln!(
            w,
            "\n[fuel]\nname = {}\ncapacity_kg = {}\ninitial_kg = {}",
            quoted(&f.name),
            num(f.capacity),
            num(f.initial)
        );
    }
    Ok(s)
}
