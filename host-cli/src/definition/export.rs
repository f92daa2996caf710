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
use std::fmt::Write;

/// A name as the native format writes it.
fn name(n: &str) -> String {
    n.replace("::", "__")
}

/// A TOML key (quoted: names may hold `.`).
fn key(n: &str) -> String {
    format!("{:?}", name(n))
}

/// A number that reads back to the same bits.
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// A TOML string holding `s`.
fn quoted(s: &str) -> String {
    format!("{s:?}")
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
/// negated literal, which reads back as the negative literal: the same value).
pub fn expr(e: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, e);
    out
}

/// Writes `e` to `out`. Without recursion (a sum of many
/// terms is as deep as it is long), into one string (no text copied more than once).
fn write_expr(out: &mut String, e: &Expr) {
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
            Expr::Var(n, _) => out.push_str(&name(n)),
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
                out.push_str(&name(n));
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
    // Names written: flattened imports must not collide with the file's own names.
    let mut seen = std::collections::HashSet::new();
    let all = src
        .calcs
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .chain(src.calcs.tables.iter().map(|t| t.name.as_str()))
        .chain(src.constants.iter().map(|c| c.0.as_str()))
        .chain(src.aliases.iter().map(|a| a.0.as_str()));
    for n in all {
        if !seen.insert(name(n)) {
            return Err(format!("`{n}` and another name both become `{}` in one file", name(n)));
        }
    }
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "# {} — written by `dasmat aircraft export` from {} (imports flattened).",
        d.name,
        d.path.display()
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
    if !src.constants.is_empty() {
        let _ = writeln!(w, "\n[constants]");
        for (k, v) in &src.constants {
            let _ = writeln!(w, "{} = {}", key(k), num(*v));
        }
    }
    // Variables (the file's and the bound names) and tables in name order: a written file
    // written again is the same file.
    let mut vars: Vec<(String, String)> = src
        .calcs
        .variables
        .iter()
        .map(|v| (name(&v.name), expr(&v.expr)))
        .chain(src.aliases.iter().map(|(k, e)| (name(k), expr(e))))
        .collect();
    vars.sort();
    let _ = writeln!(w, "\n[variables]");
    for (k, e) in &vars {
        let _ = writeln!(w, "{} = {}", quoted(k), quoted(e));
    }
    let mut tables: Vec<&super::ir::Table> = src.calcs.tables.iter().collect();
    tables.sort_by_key(|t| name(&t.name));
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
            key(&t.name),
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
