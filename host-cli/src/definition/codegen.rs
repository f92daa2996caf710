//! A compiled definition as Rust source: constant data and a constructor for a flight computer
//! (no heap), the output of `dasmat aircraft compile FILE --rust OUT.rs`.
//!
//! The module holds the programs as `static` arrays in f32 (each number written in full f64
//! precision and converted with `as f32`, exactly as the host's f32 model converts it), so the
//! firmware's model computes the same bits as the host's f32 model of the same file.
//!
//! Text of the file reaches the module in two ways only, both safe whatever it holds: in doc
//! comments (`doc_lines`: a comment line for each of its lines, every character that could
//! end a comment or hide text escaped) and in string literals (written as Rust's `{:?}`
//! writes them, every quote, backslash and unprintable character escaped). No name of the
//! file becomes an identifier: the module's identifiers are its own.

use super::compile::OwnedProgram;
use super::native::{Definition, Role};
use dasmat_core::aero::CoefficientAxes;
use dasmat_core::calc::Extrapolate;
use dasmat_core::model::RateTermCoupling;
use std::fmt::Write;

fn f(x: f64) -> String {
    // Non-finite numbers never pass the checks of a load; written as Rust names them.
    match x {
        x if x.is_finite() => format!("{x:?}f64 as f32"),
        x if x.is_nan() => "f32::NAN".into(),
        x if x > 0.0 => "f32::INFINITY".into(),
        _ => "f32::NEG_INFINITY".into(),
    }
}

/// `text` with every character escaped (as `\u{…}`, or `\t`, `\r`, `\n`) that is not
/// printable: control characters (line ends included), the line and paragraph separators,
/// the bidirectional and other invisible format characters, combining marks. What is left
/// is one line of visible text: safe in a comment (of Rust or TOML).
pub(crate) fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        // `escape_debug` escapes exactly the unprintable characters, and quotes and the
        // backslash, which are kept as they are.
        if matches!(c, '\\' | '\'' | '"' | ' ') || c.escape_debug().len() == 1 {
            out.push(c);
        } else {
            out.extend(c.escape_debug());
        }
    }
    out
}

/// `text` as doc-comment lines, each starting with `marker` (`//!` or `///`): one for each
/// of its lines (split at `\n`), each line as [`one_line`] writes it, so that nothing of the
/// text can end the comment.
fn doc_lines(marker: &str, text: &str) -> String {
    let mut out = String::new();
    for line in text.split('\n') {
        let line = one_line(line);
        out.push_str(marker);
        if !line.is_empty() {
            out.push(' ');
            out.push_str(&line);
        }
        out.push('\n');
    }
    out
}

fn list<T>(items: &[T], each: impl Fn(&T) -> String) -> String {
    let mut s = String::new();
    for (i, x) in items.iter().enumerate() {
        if i % 4 == 0 {
            s.push_str("\n    ");
        } else {
            s.push(' ');
        }
        s.push_str(&each(x));
        s.push(',');
    }
    s.push('\n');
    s
}

fn program(out: &mut String, prefix: &str, p: &OwnedProgram) {
    let _ = writeln!(
        out,
        "static {prefix}_OPS: [Op; {}] = [{}];",
        p.ops.len(),
        list(&p.ops, |o| format!("Op::{o:?}"))
    );
    let _ = writeln!(
        out,
        "static {prefix}_CONSTANTS: [f32; {}] = [{}];",
        p.constants.len(),
        list(&p.constants, |x| f(*x))
    );
    let _ = writeln!(
        out,
        "static {prefix}_NUMBERS: [f32; {}] = [{}];",
        p.numbers.len(),
        list(&p.numbers, |x| f(*x))
    );
    let _ = writeln!(
        out,
        "static {prefix}_BREAKPOINTS: [BreakpointSet; {}] = [{}];",
        p.breakpoints.len(),
        list(&p.breakpoints, |b| format!(
            "BreakpointSet {{ offset: {}, len: {}, extrapolate: Extrapolate::{} }}",
            b.offset,
            b.len,
            match b.extrapolate {
                Extrapolate::Neither => "Neither",
                Extrapolate::Min => "Min",
                Extrapolate::Max => "Max",
                Extrapolate::Both => "Both",
            }
        ))
    );
    let _ = writeln!(
        out,
        "static {prefix}_TABLES: [TableDef; {}] = [{}];",
        p.tables.len(),
        list(&p.tables, |t| format!("{t:?}"))
    );
    let _ = writeln!(
        out,
        "static {prefix}_PAIRS: [(u16, u16); {}] = [{}];",
        p.pairs.len(),
        list(&p.pairs, |x| format!("{x:?}"))
    );
    let _ = writeln!(
        out,
        "static {prefix}_TERMS: [(u16, f32); {}] = [{}];",
        p.terms.len(),
        list(&p.terms, |&(r, c)| format!("({r}, {})", f(c)))
    );
    let _ = writeln!(
        out,
        "const {prefix}: Program<'static, f32> = Program {{\n    ops: &{prefix}_OPS,\n    inputs: {},\n    constants: &{prefix}_CONSTANTS,\n    first_constant: {},\n    registers: {},\n    numbers: &{prefix}_NUMBERS,\n    breakpoints: &{prefix}_BREAKPOINTS,\n    tables: &{prefix}_TABLES,\n    pairs: &{prefix}_PAIRS,\n    terms: &{prefix}_TERMS,\n    uses: {:#x},\n    native: None,\n}};\n",
        p.inputs, p.first_constant, p.registers, p.uses
    );
}

fn v3(a: [f64; 3]) -> String {
    format!("Vec3::new({}, {}, {})", f(a[0]), f(a[1]), f(a[2]))
}

/// The Rust module for definition `d`.
pub fn rust_module(d: &Definition) -> Result<String, String> {
    let k = d.states.len();
    let m = d.controls.len();
    let regs = d
        .aero
        .0
        .registers
        .max(d.prop.registers)
        .max(d.mass_program.as_ref().map_or(0, |m| m.0.registers));
    let mut s = doc_lines(
        "//!",
        &format!(
            "The aircraft `{}` ({}), compiled from `{}` by `dasmat aircraft compile`: generated, do\nnot edit. Constant data only (no heap); `aircraft()` builds the core's generic model in f32.",
            d.name,
            d.description,
            d.path.file_name().map(|p| p.to_string_lossy().into_owned()).unwrap_or_default()
        ),
    );
    s.push('\n');
    s.push_str(
        "#![allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]\n\n\
         use dasmat_core::aero::{CoefficientAxes, ProgramAero};\n\
         use dasmat_core::atmosphere::SelectableAtmosphere;\n\
         use dasmat_core::calc::{BreakpointSet, Extrapolate, Op, Program, TableDef};\n",
    );
    s.push_str(if d.mass_program.is_some() {
        "use dasmat_core::mass::ProgramMass;\n"
    } else {
        "use dasmat_core::mass::{MassProperties, ProgramMass};\n"
    });
    s.push_str(
        "use dasmat_core::math::Vec3;\n\
         use dasmat_core::model::{\n    Aircraft, ControlRole, ControlSpec, Envelope, Geometry, NavigationAids, RateTermCoupling, SensorLocations,\n    TrimControls,\n};\n",
    );
    s.push_str(if d.engines.is_empty() {
        "use dasmat_core::propulsion::{ProgramEngine, ProgramPropulsion};\n\n"
    } else {
        "use dasmat_core::propulsion::{EngineMount, ProgramEngine, ProgramPropulsion};\n\n"
    });
    let _ = writeln!(
        s,
        "/// Number of states (12 rigid-body + {k} engine states).\npub const NX: usize = {};",
        12 + k
    );
    let _ = writeln!(s, "/// Number of controls.\npub const NU: usize = {m};");
    let _ = writeln!(
        s,
        "/// Register-file capacity: the size class of the larger program ({regs} registers).\npub const REGISTERS: usize = dasmat_core::calc::register_class({regs});"
    );
    let _ = writeln!(
        s,
        "/// The aircraft's type.\npub type Model = Aircraft<\n    f32,\n    SelectableAtmosphere,\n    ProgramAero<'static, f32, REGISTERS>,\n    ProgramPropulsion<'static, f32, {k}, REGISTERS>,\n    ProgramMass<'static, f32, REGISTERS>,\n    NX,\n    NU,\n>;\n"
    );
    program(&mut s, "AERO", &d.aero.0);
    program(&mut s, "PROP", &d.prop);
    let mass_model = match &d.mass_program {
        Some((p, outputs)) => {
            program(&mut s, "MASS", p);
            format!(
                "ProgramMass {{ program: MASS, outputs: {outputs:?}, constant: None, first_state: {} }}",
                dasmat_core::calc::CONDITION_INPUTS + m
            )
        }
        None => format!(
            "ProgramMass {{ program: Program::empty(0), outputs: [u16::MAX; 10], constant: Some(mass), first_state: {} }}",
            dasmat_core::calc::CONDITION_INPUTS + m
        ),
    };
    // A constant mass is built once; a program's mass needs none.
    let mass_let = if d.mass_program.is_some() {
        String::new()
    } else {
        format!(
            "    let mass = MassProperties::new({}, {}, {}, {}, {}, {}, {}, {})
        // The file's mass was checked when it was compiled; this branch is never taken.
        .unwrap_or_default();\n",
            f(d.mass.0),
            v3(d.mass.1),
            f(d.mass.2[0]),
            f(d.mass.2[1]),
            f(d.mass.2[2]),
            f(d.mass.2[3]),
            f(d.mass.2[4]),
            f(d.mass.2[5])
        )
    };
    let fuel = match &d.fuel {
        Some(t) => format!(
            "Some(dasmat_core::propulsion::FuelTank {{ capacity: {}, initial: {} }})",
            f(t.capacity),
            f(t.initial)
        ),
        None => "None".to_string(),
    };
    let _ = writeln!(
        s,
        "static ENGINES: [ProgramEngine<f32>; {}] = [{}];",
        d.engines.len(),
        list(&d.engines, |e| {
            format!(
            "ProgramEngine {{ mount: EngineMount {{ position: {}, toe: {}, tilt: {}, failure_input: None }}, thrust: {}, power: {}, fuel_flow: {}, running: {} }}",
            v3(e.position),
            f(e.toe),
            f(e.tilt),
            e.thrust,
            e.power,
            e.fuel_flow,
            e.running
        )
        })
    );
    let states: Vec<String> = d
        .states
        .iter()
        .map(|x| format!("({:?}, {:?})", x.name, x.unit))
        .collect();
    let _ = writeln!(
        s,
        "static ENGINE_STATES: [(&str, &str); {k}] = [{}];\n",
        states.join(", ")
    );
    let controls: Vec<String> = d
        .controls
        .iter()
        .map(|c| {
            format!(
                "        ControlSpec {{\n            name: {:?},\n            unit: {:?},\n            description: {:?},\n            min: {},\n            max: {},\n            default: {},\n            role: ControlRole::{:?},\n        }},\n",
                c.name,
                c.unit,
                c.description,
                f(c.min),
                f(c.max),
                f(c.default),
                c.role
            )
        })
        .collect();
    let role = |r: Role| d.controls.iter().position(|c| c.role == r);
    let trim = match (role(Role::Pitch), role(Role::Roll), role(Role::Yaw)) {
        (Some(e), Some(a), Some(r)) => format!(
            "Some(TrimControls {{ elevator: {e}, aileron: {a}, rudder: {r}, power: {:?} }})",
            role(Role::Throttle)
        ),
        _ => "None".into(),
    };
    let (va, aa, bm, ha) = d.envelope;
    let po = d.prop_outputs;
    let [chord, span, area] = d.geometry;
    let axes = match d.axes {
        CoefficientAxes::Body => "Body",
        CoefficientAxes::Stability => "Stability",
        CoefficientAxes::AirPath => "AirPath",
    };
    s.push_str(&doc_lines(
        "///",
        &format!("`{}` as the core's generic model in f32.", d.name),
    ));
    let _ = writeln!(
        s,
        "pub fn aircraft() -> Model {{
{mass_let}    Aircraft {{
        name: {name:?},
        geometry: Geometry {{ chord: {}, span: {}, area: {} }},
        atmosphere: SelectableAtmosphere::{}(),
        aerodynamics: ProgramAero {{
            program: AERO,
            outputs: {:?},
            axes: CoefficientAxes::{axes},
            reference_point: {},
            span: {},
            chord: {},
        }},
        propulsion: ProgramPropulsion {{
            program: PROP,
            engines: &ENGINES,
            force: [{}, {}, {}],
            moment: [{}, {}, {}],
            reference_point: {},
            coefficients: {:?},
            thrust_coefficient: {},
            power: {},
            state_derivatives: {:?},
            first_state: {},
            fuel: {fuel},
        }},
        mass: {mass_model},
        controls: [
{}        ],
        engine_states: &ENGINE_STATES,
        envelope: Envelope {{
            airspeed: ({}, {}),
            alpha: ({}, {}),
            beta_max: {},
            altitude: ({}, {}),
        }},
        rate_term_coupling: RateTermCoupling::{},
        min_airspeed: {},
        trim_controls: {trim},
        sensors: SensorLocations {{
            accelerometer: Vec3::ZERO,
            alpha_vane: Vec3::ZERO,
            beta_vane: Vec3::ZERO,
            static_port: Vec3::ZERO,
        }},
        nav: NavigationAids::default(),
    }}
}}",
        f(chord),
        f(span),
        f(area),
        if d.atmosphere == "fdc" { "fdc" } else { "isa" },
        d.aero.1,
        v3(d.aero_reference),
        f(span),
        f(chord),
        po[0],
        po[1],
        po[2],
        po[3],
        po[4],
        po[5],
        v3(d.prop_reference),
        [po[6], po[7], po[8], po[9], po[10], po[11]],
        po[12],
        po[13],
        d.state_derivatives,
        dasmat_core::calc::CONDITION_INPUTS + m,
        controls.concat(),
        f(va[0]),
        f(va[1]),
        f(aa[0]),
        f(aa[1]),
        f(bm),
        f(ha[0]),
        f(ha[1]),
        match d.coupling {
            RateTermCoupling::Exact => "Exact",
            RateTermCoupling::FdcVdot => "FdcVdot",
        },
        f(d.min_airspeed),
        name = d.name,
        mass_model = mass_model,
        fuel = fuel,
        mass_let = mass_let,
    );
    Ok(s)
}
