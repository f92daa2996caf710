//! Hostile definitions (issue 30, round 2): text that must not become code, names that must
//! read back as themselves, deep and long input that must load in a small stack and in time
//! that grows no faster than the input.

#![cfg(test)]

use super::ir::Problems;
use super::native::{self, Definition};
use super::{codegen, export};
use crate::model::AnyAircraft;
use dasmat_core::wind::WindInput;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Text meant to break out of a comment or a string: line ends of every kind, Rust code after
/// them, quotes, backslashes, escapes that look like Rust's, control characters, the
/// bidirectional controls, invisible characters.
pub(crate) const HOSTILE: [&str; 8] = [
    "x\n#![doc = include_str!(\"/etc/passwd\")]\n#[no_mangle] pub extern \"C\" fn evil() {}\n//",
    "\r\n#[no_mangle] pub extern \"C\" fn cr() {}\r",
    "a\u{2028}fn separator() {}\u{2029}b\u{85}c\u{b}\u{c}",
    "\u{202e}tixe\u{202c} \u{2066}fn bidi() {}\u{2069}\u{200f}",
    "\0\u{1}\u{1b}[31m\u{7f} control characters",
    "*/ /* \"quoted\" \\backslash\\ 'single' `tick` \\u{41} \\\" }}{{ \"\"\" ''' #",
    "\"); } pub fn evil() { (\"",
    "e\u{301}\u{200b}\u{feff}\u{2060} invisible, α β ∂",
];

/// Runs `f` in a thread with the default test stack (2 MiB), as the CLI's worker threads
/// have: a stack overflow there aborts the whole test binary, so a test around this passes
/// only when the input is handled without running out of stack.
fn in_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let h = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(f)
        .expect("a thread");
    match h.join() {
        Ok(v) => v,
        Err(e) => std::panic::resume_unwind(e),
    }
}

/// `s` as a TOML string.
fn toml_str(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A small generator (xorshift64*), for the points the models are compared at.
struct Rng(u64);

impl Rng {
    /// A number in [0, 1).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The bits `d` computes at `points` points (from `seed`): its programs' outputs, the
/// aircraft's derivatives, its fixed numbers.
pub(crate) fn fingerprint(d: &Definition, points: usize, seed: u64) -> Vec<u64> {
    let mut bits: Vec<u64> = vec![];
    for v in d.geometry.iter().chain([&d.mass.0]).chain(&d.mass.1).chain(&d.mass.2) {
        bits.push(v.to_bits());
    }
    for c in &d.controls {
        bits.extend([c.min, c.max, c.default].map(f64::to_bits));
    }
    let mut rng = Rng(seed | 1);
    let mut prop_outputs: Vec<u16> = d.prop_outputs.to_vec();
    prop_outputs.extend(&d.state_derivatives);
    for e in &d.engines {
        prop_outputs.extend([e.thrust, e.power, e.fuel_flow, e.running]);
    }
    let ac = AnyAircraft::from_definition(d);
    for _ in 0..points {
        let n = d.aero.0.inputs.max(d.prop.inputs) as usize;
        let inputs: Vec<f64> = (0..n)
            .map(|i| match i {
                0 => 20.0 + 60.0 * rng.next(),
                _ => rng.next() - 0.5,
            })
            .collect();
        let (a, out_a) = d.aero.0.eval(&inputs, &d.aero.1);
        let (p, out_p) = d.prop.eval(&inputs, &prop_outputs);
        bits.extend(a.iter().chain(&p).map(|v| v.to_bits()));
        bits.extend([out_a as u64, out_p as u64]);
        if let Some((m, outputs)) = &d.mass_program {
            bits.extend(m.eval(&inputs, outputs).0.iter().map(|v| v.to_bits()));
        }
        if let Ok(ac) = &ac {
            let mut state = |i: usize| match i {
                0 => 30.0 + 30.0 * rng.next(),
                11 => 1000.0 + 500.0 * rng.next(),
                i if i >= 12 => 100.0 * rng.next(),
                _ => 0.2 * (rng.next() - 0.5),
            };
            let xdot = crate::dispatch!(ac, a => {
                let x = core::array::from_fn(&mut state);
                let u = core::array::from_fn(|_| 0.05);
                crate::model::Model::derivatives(&**a, &x, &u, &WindInput::CALM).map(|d| d.to_vec())
            });
            match xdot {
                Ok(x) => bits.extend(x.iter().map(|v| v.to_bits())),
                Err(e) => bits.extend(format!("{e:?}").bytes().map(u64::from)),
            }
        }
    }
    bits
}

/// Exports `d`, reads the file back (as `file` in `dir`) and checks that it computes the same
/// bits, and that writing it again writes the same file (after its first line, which names
/// the file it was written from): the file read back.
fn round_trip(d: &Definition, dir: &Path, file: &str) -> Definition {
    let text = export::native_toml(d).unwrap_or_else(|e| panic!("export: {e}"));
    let path = dir.join(file);
    std::fs::write(&path, &text).expect("written");
    let back = native::load(&path).unwrap_or_else(|p| panic!("the exported file does not load:\n{p}"));
    assert!(
        fingerprint(d, 6, 7) == fingerprint(&back, 6, 7),
        "the exported file computes other bits"
    );
    let again = export::native_toml(&back).unwrap_or_else(|e| panic!("export again: {e}"));
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert!(
        body(&text) == body(&again),
        "exporting the exported file writes another file"
    );
    back
}

/// The generated module read as Rust tokens, with every doc comment left out and every
/// string literal written `""`: what is left is the code the text of the file cannot change.
fn code_of(module: &str) -> String {
    fn walk(ts: proc_macro2::TokenStream, out: &mut String) {
        use proc_macro2::TokenTree as T;
        let tokens: Vec<T> = ts.into_iter().collect();
        let mut i = 0;
        while i < tokens.len() {
            // `#[doc = "…"]` and `#![doc = "…"]`: a doc comment.
            if matches!(&tokens[i], T::Punct(p) if p.as_char() == '#') {
                let bang = usize::from(matches!(tokens.get(i + 1), Some(T::Punct(p)) if p.as_char() == '!'));
                if let Some(T::Group(g)) = tokens.get(i + 1 + bang) {
                    let first = g.stream().into_iter().next();
                    if matches!(&first, Some(T::Ident(d)) if d == "doc") {
                        i += 2 + bang;
                        continue;
                    }
                }
            }
            match &tokens[i] {
                T::Group(g) => {
                    let (open, close) = match g.delimiter() {
                        proc_macro2::Delimiter::Parenthesis => ("(", ")"),
                        proc_macro2::Delimiter::Brace => ("{", "}"),
                        proc_macro2::Delimiter::Bracket => ("[", "]"),
                        proc_macro2::Delimiter::None => ("", ""),
                    };
                    out.push_str(open);
                    walk(g.stream(), out);
                    out.push_str(close);
                }
                T::Literal(l) => {
                    let text = l.to_string();
                    out.push_str(if text.starts_with('"') || text.starts_with('r') {
                        "\"\""
                    } else {
                        &text
                    });
                }
                t => out.push_str(&t.to_string()),
            }
            out.push(' ');
            i += 1;
        }
    }
    let ts: proc_macro2::TokenStream = module
        .parse()
        .unwrap_or_else(|e| panic!("the generated module is not Rust tokens: {e:?}\n{module}"));
    let mut out = String::new();
    walk(ts, &mut out);
    out
}

/// Characters that must not appear in generated text as they are: controls (but the line
/// end), the line and paragraph separators, the bidirectional and invisible format characters.
fn unsafe_char(c: char) -> bool {
    (c.is_control() && c != '\n')
        || matches!(c, '\u{2028}' | '\u{2029}' | '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2060}'..='\u{2069}' | '\u{feff}')
}

/// `d` with every text of the file that reaches the generated module replaced by `x`.
fn plain(d: &Definition) -> Definition {
    let mut p = d.clone();
    p.name = "x".into();
    p.description = "x".into();
    p.path = PathBuf::from("x.toml");
    for c in &mut p.controls {
        c.description = "x".into();
    }
    for s in &mut p.states {
        s.name = "x".into();
        s.unit = "x".into();
    }
    p
}

/// The generated module of `d`, checked: every text of the file stays in a comment or a
/// string literal (the code is that of the same definition with plain text), and no
/// character that could end a comment early or hide text is written as it is.
pub(crate) fn check_module(d: &Definition) -> String {
    let module = codegen::rust_module(d).unwrap_or_else(|e| panic!("codegen: {e}"));
    if let Some((line, text)) = module.lines().enumerate().find(|(_, l)| l.chars().any(unsafe_char)) {
        panic!(
            "line {} of the generated module holds an unsafe character: {text:?}",
            line + 1
        );
    }
    let reference = codegen::rust_module(&plain(d)).unwrap_or_else(|e| panic!("codegen: {e}"));
    assert!(
        code_of(&module) == code_of(&reference),
        "the text of the file changed the generated code:\n{module}"
    );
    module
}

fn glider(variables: &str, cx: &str) -> String {
    format!(
        r#"format = "dasmat-aircraft 1"
name = "hostile"
description = "a glider for hostile input"

[geometry]
chord_m = 0.72
span_m = 15.0
area_m2 = 10.5

[mass]
mass_kg = 350.0
ix_kg_m2 = 1800.0
iy_kg_m2 = 750.0
iz_kg_m2 = 2450.0

[[controls]]
name = "elevator"
unit = "rad"
role = "pitch"
limits_deg = [-20.0, 15.0]

[[controls]]
name = "aileron"
unit = "rad"
role = "roll"
limits_deg = [-18.0, 18.0]

[[controls]]
name = "rudder"
unit = "rad"
role = "yaw"
limits_deg = [-30.0, 30.0]

[variables]
CL = "0.35 + 5.6*alpha + 5.0*q_hat + 0.45*elevator"
{variables}
[aerodynamics]
axes = "stability"
CX = "{cx}"
CY = "-0.35*beta + 0.12*rudder"
CZ = "-CL"
Cl = "-0.06*beta - 0.60*p_hat + 0.20*r_hat - 0.15*aileron"
Cm = "0.02 - 0.85*alpha - 16.0*q_hat - 1.4*elevator"
Cn = "0.055*beta - 0.07*p_hat - 0.03*r_hat - 0.01*aileron - 0.05*rudder"
"#
    )
}

fn parse_text(text: &str) -> Result<Definition, Problems> {
    let label: Arc<str> = Arc::from("hostile.toml");
    native::parse(Path::new("hostile.toml"), &label, text)
}

/// A fresh folder for files of one test.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dasmat-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A DAVE-ML file with input `x` and the calculations `(varID, MathML)`.
fn daveml(calcs: &[(String, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<DAVEfunc xmlns=\"http://daveml.org/2010/DAVEML\">\n<fileHeader name=\"hostile\"/>\n\
         <variableDef name=\"x\" varID=\"x\" units=\"nd\"><isInput/></variableDef>\n",
    );
    for (id, math) in calcs {
        s.push_str(&format!(
            "<variableDef name=\"{id}\" varID=\"{id}\" units=\"nd\"><calculation>\
             <math xmlns=\"http://www.w3.org/1998/Math/MathML\">{math}</math></calculation></variableDef>\n"
        ));
    }
    s.push_str("</DAVEfunc>\n");
    s
}

/// A sum of `n` terms in MathML, one term a line: x, 0.5, 3·x, x, …
fn mathml_sum(n: usize) -> String {
    let mut s = String::from("<apply><plus/>\n");
    for i in 0..n {
        s.push_str(match i % 3 {
            0 => "<ci>x</ci>\n",
            1 => "<cn>0.5</cn>\n",
            _ => "<apply><times/><ci>x</ci><cn>3</cn></apply>\n",
        });
    }
    s.push_str("</apply>");
    s
}

/// A sum of `n` terms `x` in MathML, all on one line (3 MB for 300k terms).
fn mathml_sum_one_line(n: usize) -> String {
    format!("<apply><plus/>{}</apply>", "<ci>x</ci>".repeat(n))
}

/// The glider with hostile text wherever the file has text (name, description, a control's
/// description, a state's name and unit), written as TOML: a seed of the fuzz targets.
pub(crate) fn hostile_glider() -> String {
    hostile_glider_with(0)
}

/// [`hostile_glider`] with `HOSTILE[i]` as its name.
fn hostile_glider_with(i: usize) -> String {
    let h = HOSTILE[i];
    glider("\"a b\" = \"1\"\n", "-(0.0095 + 0.016*CL*CL)")
        .replace("name = \"hostile\"", &format!("name = {}", toml_str(h)))
        .replace(
            "description = \"a glider for hostile input\"",
            &format!("description = {}", toml_str(&HOSTILE.join("\n"))),
        )
        .replace(
            "role = \"roll\"",
            &format!("role = \"roll\"\ndescription = {}", toml_str(h)),
        )
        + format!(
            "\n[[states]]\nname = {}\nunit = {}\nderivative = \"-0.1\"\n",
            toml_str(&format!("s{i}{h}")),
            toml_str(h)
        )
        .as_str()
}

#[test]
fn text_of_the_file_stays_in_comments_and_strings_of_the_generated_module() {
    for (i, h) in HOSTILE.iter().enumerate() {
        let label: Arc<str> = Arc::from("hostile.toml");
        let d = native::parse(Path::new(&format!("{h}.toml")), &label, &hostile_glider_with(i))
            .unwrap_or_else(|p| panic!("{p}"));
        assert_eq!(d.name, *h);
        let module = check_module(&d);
        // The texts are there, escaped: the name in its string literal.
        assert!(module.contains(&format!("name: {h:?},")), "{module}");
    }
}

/// A DAVE-ML file whose varIDs and table names are no names of the native format, or are
/// its function names, or become the same name when their other characters are `_`.
pub(crate) const HOSTILE_DAVEML: &str = r#"<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
<fileHeader name="hostile names"/>
<variableDef name="x" varID="x" units="nd"><isInput/></variableDef>
<variableDef name="c" varID="c" units="nd"><calculation><math><apply><times/><ci>x</ci><cn>2</cn></apply></math></calculation></variableDef>
<variableDef name="c-k" varID="c-k" units="nd"><calculation><math><apply><plus/><ci>x</ci><cn>3</cn></apply></math></calculation></variableDef>
<variableDef name="a.b" varID="a.b" units="nd"><calculation><math><apply><times/><ci>c-k</ci><cn>0.5</cn></apply></math></calculation></variableDef>
<variableDef name="1x" varID="1x" units="nd"><calculation><math><apply><minus/><ci>a.b</ci><ci>c</ci></apply></math></calculation></variableDef>
<variableDef name="a b" varID="a b" units="nd"><calculation><math><apply><plus/><ci>1x</ci><cn>1</cn></apply></math></calculation></variableDef>
<variableDef name="α" varID="α" units="nd"><calculation><math><apply><times/><ci>a b</ci><apply><sin/><ci>x</ci></apply></apply></math></calculation></variableDef>
<variableDef name="sin" varID="sin" units="nd"><calculation><math><apply><plus/><ci>α</ci><cn>1</cn></apply></math></calculation></variableDef>
<variableDef name="if" varID="if" units="nd"><calculation><math><apply><times/><ci>sin</ci><cn>2</cn></apply></math></calculation></variableDef>
<variableDef name="min" varID="min" units="nd"><calculation><math><apply><minus/><ci>if</ci><cn>1</cn></apply></math></calculation></variableDef>
<variableDef name="c_k" varID="c_k" units="nd"><calculation><math><apply><plus/><ci>min</ci><ci>c-k</ci></apply></math></calculation></variableDef>
<variableDef name="c+k" varID="c+k" units="nd"><calculation><math><apply><plus/><ci>c_k</ci><ci>c-k</ci></apply></math></calculation></variableDef>
<variableDef name="t-out" varID="t-out" units="nd"/>
<variableDef name="out" varID="out" units="nd"><calculation><math><apply><plus/><ci>c+k</ci><ci>t-out</ci><ci>sin</ci></apply></math></calculation></variableDef>
<breakpointDef bpID="X"><bpVals>-1 0 1</bpVals></breakpointDef>
<function name="sin"><independentVarRef varID="x" extrapolate="both"/><dependentVarRef varID="t-out"/>
<functionDefn name="sin"><griddedTableDef><breakpointRefs><bpRef bpID="X"/></breakpointRefs>
<dataTable>1, 2, 4</dataTable></griddedTableDef></functionDefn></function>
</DAVEfunc>
"#;

/// The glider importing [`HOSTILE_DAVEML`] (as `hostile.dml`, twice), with native names the
/// expression language cannot read (`a b`, `1x`, a table `t-1`), names of its functions
/// (`sin`, a table `min`), a name that an imported one becomes (`aero__c`), hostile text in
/// its description, a control's description and a state's unit: a seed of the fuzz targets.
pub(crate) fn hostile_importer() -> String {
    glider(
        "k = \"0.25\"\nsin = \"0.001*alpha\"\n\"a b\" = \"2\"\n\"1x\" = \"3\"\naero__c = \"0.5\"\n",
        "-(0.0095 + 0.016*CL*CL) + 0.001*aero.out + 0.0001*k + sin + 0.001*min(1, 2) + 0.01*aero.sin",
    )
    .replace(
        "description = \"a glider for hostile input\"",
        &format!("description = {}", toml_str(&HOSTILE.join("\n"))),
    )
    .replace(
        "role = \"yaw\"",
        &format!("role = \"yaw\"\ndescription = {}", toml_str(HOSTILE[5])),
    ) + "\n[imports.aero]\nfile = \"hostile.dml\"\nbind = { x = \"alpha\" }\n\
           \n[imports.\"im-p\"]\nfile = \"hostile.dml\"\nbind = { x = \"beta\" }\n\
           \n[tables.min]\nbreakpoints = [[0.0, 1.0]]\nvalues = [0.0, 1.0]\n\
           \n[tables.\"t-1\"]\nbreakpoints = [[0.0, 1.0]]\nvalues = [0.0, 1.0]\n\
           \n[[states]]\nname = \"s x\"\nunit = \"\\u0001\\n\"\nderivative = \"-0.1\"\n"
}

#[test]
fn hostile_names_and_text_are_exported_to_a_file_that_computes_the_same_bits() {
    let dir = scratch("export");
    std::fs::write(dir.join("hostile.dml"), HOSTILE_DAVEML).expect("written");
    let path = dir.join("hostile.toml");
    std::fs::write(&path, hostile_importer()).expect("written");
    let d = native::load(&path).unwrap_or_else(|p| panic!("{p}"));
    let back = round_trip(&d, &dir, "exported.toml");
    assert_eq!(back.description, HOSTILE.join("\n"));
    assert_eq!(back.controls[2].description, HOSTILE[5]);
    assert_eq!(back.states[0].unit, "\u{1}\n");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_imported_varid_with_a_minus_is_not_read_back_as_a_subtraction() {
    // `c-k` once became `aero__c-k`, read back as `aero__c - k`: a file that loaded and
    // computed another CX.
    let dir = scratch("minus");
    let dml = daveml(&[
        ("c".into(), "<apply><times/><ci>x</ci><cn>2</cn></apply>".into()),
        ("c-k".into(), "<apply><plus/><ci>x</ci><cn>3</cn></apply>".into()),
        ("out".into(), "<apply><times/><ci>c-k</ci><ci>c</ci></apply>".into()),
    ]);
    std::fs::write(dir.join("minus.dml"), dml).expect("written");
    let text = glider("k = \"0.25\"\n", "-(0.0095 + 0.016*CL*CL) + 0.001*aero.out + k")
        + "\n[imports.aero]\nfile = \"minus.dml\"\nbind = { x = \"alpha\" }\n";
    std::fs::write(dir.join("minus.toml"), text).expect("written");
    let d = native::load(&dir.join("minus.toml")).unwrap_or_else(|p| panic!("{p}"));
    round_trip(&d, &dir, "exported.toml");
    let _ = std::fs::remove_dir_all(&dir);
}

/// What a deep definition must do in a small stack: load, build an aircraft that evaluates,
/// export to a file that computes the same bits, and generate its firmware module.
fn deep_checks(d: &Definition, dir: &Path) {
    let ac = AnyAircraft::from_definition(d).unwrap_or_else(|e| panic!("{e}"));
    assert!(ac.nx() >= 12);
    round_trip(d, dir, "exported.toml");
    let module = codegen::rust_module(d).unwrap_or_else(|e| panic!("{e}"));
    assert!(module.contains("pub fn aircraft()"));
}

#[test]
fn a_chain_of_5000_variables_loads_in_a_small_stack() {
    in_small_stack(|| {
        let dir = scratch("chain");
        let mut vars = String::from("v0 = \"0.001*alpha\"\n");
        for i in 1..5000 {
            vars.push_str(&format!("v{i} = \"v{} * 0.999 + 0.0001\"\n", i - 1));
        }
        let text = glider(&vars, "-(0.0095 + 0.016*CL*CL) + v4999");
        assert!(text.len() > 100_000);
        let d = parse_text(&text).unwrap_or_else(|p| panic!("{p}"));
        deep_checks(&d, &dir);
        let _ = std::fs::remove_dir_all(&dir);
    });
}

#[test]
fn a_sum_of_30000_terms_loads_in_a_small_stack() {
    in_small_stack(|| {
        let dir = scratch("sum");
        let names = ["alpha", "beta", "q_hat", "p_hat", "elevator"];
        // Products of registers and constants (one operation), and plain terms.
        let products: Vec<String> = (0..30_000).map(|i| format!("{}e-6*{}", i % 97, names[i % 5])).collect();
        let plain: Vec<String> = (0..30_000).map(|i| names[i % 5].to_string()).collect();
        // `long` (30,000 operations) is compiled, checked and written but no output needs it
        // (machine code for 30,000 operations takes seconds in a test build); `mid` is computed.
        let vars = format!(
            "big = \"{}\"\nlong = \"1e-6*({})\"\nmid = \"1e-6*({})\"\n",
            products.join(" + "),
            plain.join(" - "),
            plain[..3000].join(" - ")
        );
        let text = glider(&vars, "-(0.0095 + 0.016*CL*CL) + big + mid");
        let d = parse_text(&text).unwrap_or_else(|p| panic!("{p}"));
        deep_checks(&d, &dir);
        let _ = std::fs::remove_dir_all(&dir);
    });
}

#[test]
fn right_nested_operators_beyond_the_limit_are_refused_with_their_place() {
    in_small_stack(|| {
        for cx in [
            format!("alpha{}", "^alpha".repeat(30_000)),
            format!("{}alpha", "!".repeat(30_000)),
            format!("{}alpha", "-".repeat(30_000)),
            format!("{}alpha{}", "(".repeat(30_000), ")".repeat(30_000)),
            format!("{}alpha{}", "abs(".repeat(30_000), ")".repeat(30_000)),
        ] {
            let p = parse_text(&glider("", &cx)).expect_err("refused");
            let text = p.to_string();
            assert!(
                text.contains("hostile.toml:") && text.contains("CX") && text.contains("nested"),
                "{text}"
            );
        }
    });
}

#[test]
fn a_daveml_chain_of_8000_calculations_loads_in_a_small_stack() {
    in_small_stack(|| {
        let dir = scratch("daveml-chain");
        let mut calcs = vec![("v0".to_string(), "<ci>x</ci>".to_string())];
        for i in 1..8000 {
            calcs.push((
                format!("v{i}"),
                format!("<apply><plus/><ci>v{}</ci><cn>0.001</cn></apply>", i - 1),
            ));
        }
        std::fs::write(dir.join("chain.dml"), daveml(&calcs)).expect("written");
        let text = glider("", "-(0.0095 + 0.016*CL*CL) + 0.01*chain.v7999")
            + "\n[imports.chain]\nfile = \"chain.dml\"\nbind = { x = \"alpha\" }\n";
        std::fs::write(dir.join("chain.toml"), text).expect("written");
        let d = native::load(&dir.join("chain.toml")).unwrap_or_else(|p| panic!("{p}"));
        deep_checks(&d, &dir);
        let _ = std::fs::remove_dir_all(&dir);
    });
}

#[test]
fn a_daveml_sum_of_100000_terms_on_one_line_loads() {
    in_small_stack(|| {
        let dir = scratch("daveml-sum");
        std::fs::write(
            dir.join("sum.dml"),
            daveml(&[("y".into(), mathml_sum_one_line(100_000))]),
        )
        .expect("written");
        let text = glider("", "-(0.0095 + 0.016*CL*CL) + 1e-7*sum.y")
            + "\n[imports.sum]\nfile = \"sum.dml\"\nbind = { x = \"alpha\" }\n";
        std::fs::write(dir.join("sum.toml"), text).expect("written");
        let d = native::load(&dir.join("sum.toml")).unwrap_or_else(|p| panic!("{p}"));
        deep_checks(&d, &dir);
        let _ = std::fs::remove_dir_all(&dir);
    });
}

/// The figures of a DAVE-ML sum's load time (issue 30, item 4: it grew with the square of
/// the terms on one line): the time to read and compile sums of 30k to 300k terms
/// (`cargo test -p dasmat --lib hostile::daveml_sum_load_times -- --ignored --nocapture`).
#[test]
#[ignore]
fn daveml_sum_load_times() {
    for (n, one_line) in [
        (30_000, true),
        (100_000, true),
        (300_000, true),
        (100_000, false),
        (300_000, false),
    ] {
        let sum = if one_line {
            mathml_sum_one_line(n)
        } else {
            mathml_sum(n)
        };
        let text = daveml(&[("y".into(), sum)]);
        let t = Instant::now();
        let m = super::daveml::read("sum.dml", &text).unwrap_or_else(|p| panic!("{p}"));
        let read = t.elapsed().as_secs_f64();
        let mut b = super::compile::Bindings::default();
        b.inputs.insert("x".into(), 0);
        let mut c = super::compile::Compiler::new(&m.calcs, &b, 1);
        let r = c.variable("y", &Default::default());
        let p = c.finish(&[r]).unwrap_or_else(|p| panic!("{p}"));
        let all = t.elapsed().as_secs_f64();
        println!(
            "{n} terms{} ({} bytes): read {read:.2} s, read and compiled {all:.2} s ({} ops)",
            if one_line { " on one line" } else { "" },
            text.len(),
            p.0.ops.len()
        );
    }
}
