//! DAVE-ML (ANSI/AIAA S-119, DAVE-ML 2.0) reader.
//!
//! A DAVE-ML file (`<DAVEfunc>`) declares variables (`<variableDef>`), breakpoint sets
//! (`<breakpointDef>`), gridded tables (`<griddedTableDef>`), functions that look tables up
//! (`<function>`) and check cases (`<checkData>`). [`read`] turns it into the definition IR:
//!
//! - every variable is named by its `varID` (what calculations and functions refer to);
//! - a `variableDef` with a MathML `<calculation>` becomes a [`Variable`] with that expression;
//! - the `dependentVarRef` of a `<function>` becomes a [`Variable`] whose expression is a
//!   [`Expr::Table`] lookup of the function's table, each argument clamped to its
//!   `independentVarRef`'s `min`/`max`; the table's extrapolation per dimension comes from the
//!   `independentVarRef`'s `extrapolate` attribute;
//! - a `variableDef` with neither is an input or a constant: it is listed in
//!   [`DaveModel::vars`] only, with its `initialValue`;
//! - a variable's `minValue`/`maxValue` limit the value computed for it (a limiter after its
//!   calculation or table lookup); for inputs and constants the caller applies them
//!   ([`DaveVar::limit`]).
//!
//! Every problem is collected ([`Problems`]), each with its file, line and column.
// Used by the aircraft loader (not every item yet).
#![allow(dead_code)]

mod checkdata;
mod mathml;
mod numbers;
mod tables;
#[cfg(test)]
mod tests;

use std::collections::{HashMap, HashSet};
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

use roxmltree::{Document, Node, ParsingOptions};

use super::ir::{Binary, Calculations, Expr, LineIndex, Loc, Problems, Table, Variable};
use crate::names::suggest;
use numbers::{constant, parse_number, tokens};
use tables::GridDef;

/// Largest DAVE-ML file [`read_file`] accepts, in bytes (64 MiB).
pub const MAX_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Largest table accepted, in points (the product of its breakpoint counts).
pub const MAX_TABLE_POINTS: u64 = 10_000_000;

/// Most dimensions of a table (the core's limit).
pub const MAX_TABLE_DIMS: usize = dasmat_core::calc::MAX_DIMS;

/// A `variableDef`: every variable of the file, computed or not.
#[derive(Clone, Debug, PartialEq)]
pub struct DaveVar {
    /// `varID`: the name calculations, functions and the IR use.
    pub var_id: String,
    /// `name`: the signal name (check cases use it); the `varID` when absent.
    pub name: String,
    /// `units`, as written ("" when absent).
    pub units: String,
    /// `initialValue`, if any: the value of a constant (a variable with neither a calculation
    /// nor a function), or the initial value of an input.
    pub initial: Option<f64>,
    /// Marked `<isInput/>` (or `<isControl/>`, `<isDisturbance/>`).
    pub is_input: bool,
    /// Marked `<isOutput/>`.
    pub is_output: bool,
    /// Marked `<isStdAIAA/>`: `name` is an AIAA standard variable name.
    pub is_std_aiaa: bool,
    /// `minValue`: the value is limited to at least this. Already applied in the expression of
    /// a computed variable; the caller applies it to inputs and constants.
    pub min_value: Option<f64>,
    /// `maxValue`: the value is limited to at most this (see `min_value`).
    pub max_value: Option<f64>,
    /// True when the variable is computed (a calculation or a function's output), i.e. it is a
    /// [`Variable`] of [`DaveModel::calcs`].
    pub computed: bool,
    /// Where the `variableDef` is.
    pub loc: Loc,
}

impl DaveVar {
    /// `x` limited to `[min_value, max_value]` (what DAVE-ML asks of an input or constant).
    pub fn limit(&self, x: f64) -> f64 {
        let x = self.min_value.map_or(x, |lo| x.max(lo));
        self.max_value.map_or(x, |hi| x.min(hi))
    }
}

/// One signal of a check case.
#[derive(Clone, Debug, PartialEq)]
pub struct ShotSignal {
    /// `<signalName>` (a `variableDef`'s `name`) or, when the signal gives `<varID>`, the
    /// `varID`.
    pub name: String,
    /// The `varID` of the variable it refers to (resolved from the name).
    pub var_id: String,
    /// `<signalUnits>` ("" when absent).
    pub units: String,
    /// `<signalValue>`.
    pub value: f64,
    /// `<tol>`, if given.
    pub tol: Option<f64>,
    /// Where the `<signal>` is.
    pub loc: Loc,
}

/// A `<staticShot>` check case: inputs and the outputs expected of them.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticShot {
    /// Its `name` attribute.
    pub name: String,
    /// `<checkInputs>`.
    pub inputs: Vec<ShotSignal>,
    /// `<checkOutputs>`.
    pub outputs: Vec<ShotSignal>,
    /// `<internalValues>`, if present (values of intermediate variables, for debugging).
    pub internal: Vec<ShotSignal>,
    /// Where the `<staticShot>` is.
    pub loc: Loc,
}

/// A DAVE-ML model: its variables, calculations and check cases.
#[derive(Clone, Debug, PartialEq)]
pub struct DaveModel {
    /// The `fileHeader`'s `name` ("" when absent).
    pub title: String,
    /// Every `variableDef`, in file order.
    pub vars: Vec<DaveVar>,
    /// The computed variables (by `varID`) and the tables they look up.
    pub calcs: Calculations,
    /// The check cases.
    pub shots: Vec<StaticShot>,
}

/// Reads the DAVE-ML document `text`; `path_label` names it in problems.
pub fn read(path_label: &str, text: &str) -> Result<DaveModel, Problems> {
    let file: Arc<str> = Arc::from(path_label);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = match Document::parse_with_options(text, options) {
        Ok(doc) => doc,
        Err(e) => {
            let pos = e.pos();
            let mut message = e.to_string();
            let suffix = format!(" at {pos}");
            if let Some(m) = message.strip_suffix(&suffix) {
                message = m.to_string();
            }
            let mut problems = Problems::default();
            problems.push(&Loc::new(&file, pos.row, pos.col), format!("malformed XML: {message}"));
            return Err(problems);
        }
    };
    let mut ctx = Ctx::new(file, text);
    let root = doc.root_element();
    if local(root) != "DAVEfunc" {
        ctx.err(
            root,
            format!(
                "not a DAVE-ML file: root element is <{}>, expected <DAVEfunc>",
                local(root)
            ),
        );
        return Err(ctx.problems);
    }
    let model = Model::read(&mut ctx, root);
    ctx.problems.into_result(model)
}

/// Reads the DAVE-ML file at `path` (at most [`MAX_FILE_BYTES`], UTF-8).
pub fn read_file(path: &Path) -> Result<DaveModel, Problems> {
    let label: Arc<str> = Arc::from(path.display().to_string());
    let whole = Loc::new(&label, 0, 0);
    let fail = |message: String| {
        let mut problems = Problems::default();
        problems.push(&whole, message);
        Err(problems)
    };
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) => return fail(format!("cannot open the DAVE-ML file: {e}")),
    };
    let too_big = || {
        format!(
            "the file is larger than {} MiB, the most a DAVE-ML file may be",
            MAX_FILE_BYTES >> 20
        )
    };
    if file.metadata().is_ok_and(|m| m.len() > MAX_FILE_BYTES) {
        return fail(too_big());
    }
    let mut bytes = Vec::new();
    if let Err(e) = file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes) {
        return fail(format!("cannot read the DAVE-ML file: {e}"));
    }
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return fail(too_big());
    }
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let bytes = e.as_bytes();
            let good = e.utf8_error().valid_up_to();
            let hint = if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
                " (it looks like UTF-16; save it as UTF-8)"
            } else {
                ""
            };
            // The valid prefix is UTF-8 by construction.
            let prefix = std::str::from_utf8(&bytes[..good]).unwrap_or("");
            let mut problems = Problems::default();
            problems.push(
                &Loc::at_offset(&label, prefix, good),
                format!("the file is not UTF-8 text: invalid byte at offset {good}{hint}"),
            );
            return Err(problems);
        }
    };
    read(&label, &text)
}

// ---------------------------------------------------------------------------------------------
// Shared helpers.

/// The reading context: where the text is, and the problems found so far.
pub(crate) struct Ctx<'t> {
    file: Arc<str>,
    text: &'t str,
    lines: LineIndex,
    problems: Problems,
    /// Nesting of the MathML being read.
    math_depth: usize,
    /// Whether the `<math>` being read was reported as nested too deeply.
    math_too_deep: bool,
}

impl<'t> Ctx<'t> {
    fn new(file: Arc<str>, text: &'t str) -> Self {
        Self {
            file,
            text,
            lines: LineIndex::new(text),
            problems: Problems::default(),
            math_depth: 0,
            math_too_deep: false,
        }
    }
    /// The place `offset` bytes into the text.
    fn loc_at(&self, offset: usize) -> Loc {
        let (line, col) = self.lines.pos(self.text, offset);
        Loc::new(&self.file, line, col)
    }
    /// Where `node` starts.
    fn loc(&self, node: Node) -> Loc {
        self.loc_at(node.range().start)
    }
    /// A problem at `node`.
    fn err(&mut self, node: Node, message: impl Into<String>) {
        let loc = self.loc(node);
        self.problems.push(&loc, message);
    }
    /// A problem at `loc`.
    fn err_at(&mut self, loc: &Loc, message: impl Into<String>) {
        self.problems.push(loc, message);
    }
    /// The number in attribute `name` of `node`, if present; a problem when it is not a finite
    /// number.
    fn attr_f64(&mut self, node: Node, name: &str) -> Option<f64> {
        let raw = node.attribute(name)?;
        match parse_number(raw).or_else(|| constant(raw)) {
            Some(v) => Some(v),
            None => {
                self.err(
                    node,
                    format!("attribute {name}=\"{raw}\" of <{}> is not a finite number", local(node)),
                );
                None
            }
        }
    }
    /// The numbers in the text of `node` (separated by commas and/or white space; comments
    /// between them are allowed). `what` names them in problems. None when any is not a
    /// finite number (each reported, up to a few).
    fn numbers(&mut self, node: Node, what: &str) -> Option<Vec<f64>> {
        const SHOWN: usize = 5;
        let mut out = Vec::new();
        let mut bad = 0usize;
        for t in node.descendants().filter(|n| n.is_text()) {
            let Some(s) = t.text() else { continue };
            let range = t.range();
            // Offsets inside the node are exact when the text is written as is (no entities).
            let exact = self.text.get(range.clone()) == Some(s);
            for (off, token) in tokens(s) {
                match token.parse::<f64>() {
                    Ok(v) if v.is_finite() => out.push(v),
                    parsed => {
                        bad += 1;
                        if bad <= SHOWN {
                            let loc = if exact {
                                self.loc_at(range.start + off)
                            } else {
                                self.loc(node)
                            };
                            let why = if parsed.is_ok() {
                                "is not finite"
                            } else {
                                "is not a number"
                            };
                            self.err_at(&loc, format!("value {} of {what}, `{token}`, {why}", out.len() + bad));
                        }
                    }
                }
            }
        }
        if bad > SHOWN {
            self.err(
                node,
                format!("{what}: {} more values are not finite numbers", bad - SHOWN),
            );
        }
        (bad == 0).then_some(out)
    }
}

/// The local name of an element (namespaces are ignored: DAVE-ML and MathML elements are
/// matched by name).
fn local<'a>(node: Node<'a, '_>) -> &'a str {
    node.tag_name().name()
}

/// The element children of `node`.
fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|n| n.is_element())
}

/// The first element child of `node` called `name`.
fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    elements(node).find(|n| local(*n) == name)
}

/// All the text inside `node`, trimmed.
fn text_of(node: Node) -> String {
    let mut s = String::new();
    for t in node.descendants().filter(|n| n.is_text()) {
        s.push_str(t.text().unwrap_or(""));
    }
    s.trim().to_string()
}

/// Problems after which names are no longer suggested (each suggestion compares with every
/// name: a file full of bad names would take quadratic time).
const SUGGESTIONS: usize = 100;

/// " (did you mean `x`?)" for the nearest of `names`, while `problems` are few.
fn hint<'a>(problems: &Problems, name: &str, names: impl Iterator<Item = &'a str>) -> String {
    if problems.0.len() > SUGGESTIONS {
        return String::new();
    }
    let names: Vec<&str> = names.collect();
    suggest(name, &names)
}

// ---------------------------------------------------------------------------------------------
// The model.

/// What is being read, in the order it is needed.
struct Model {
    title: String,
    vars: Vec<DaveVar>,
    /// varID → index in `vars`.
    by_id: HashMap<String, usize>,
    /// Index in `vars` → its expression (a calculation or a function's lookup), before limits.
    defined: HashMap<usize, (Expr, Loc)>,
    /// bpID → breakpoints (None when they have problems).
    breakpoints: HashMap<String, Option<Vec<f64>>>,
    /// gtID → table.
    grids: HashMap<String, GridDef>,
    /// gtID of tables defined inside functions → where.
    inline_ids: HashMap<String, Loc>,
    /// (gtID, extrapolation codes) → the name of the IR table made of it.
    shared: HashMap<(String, Vec<u8>), String>,
    /// Names taken (varIDs and table names).
    taken: HashSet<String>,
    tables: Vec<Table>,
}

impl Model {
    fn read(ctx: &mut Ctx, root: Node) -> DaveModel {
        let mut m = Model {
            title: String::new(),
            vars: Vec::new(),
            by_id: HashMap::new(),
            defined: HashMap::new(),
            breakpoints: HashMap::new(),
            grids: HashMap::new(),
            inline_ids: HashMap::new(),
            shared: HashMap::new(),
            taken: HashSet::new(),
            tables: Vec::new(),
        };
        let mut functions = Vec::new();
        let mut checks = Vec::new();
        let mut grid_nodes = Vec::new();
        for node in elements(root) {
            match local(node) {
                "fileHeader" => m.title = node.attribute("name").unwrap_or("").trim().to_string(),
                "variableDef" => m.read_variable(ctx, node),
                "breakpointDef" => m.read_breakpoints(ctx, node),
                "griddedTableDef" | "griddedTable" => grid_nodes.push(node),
                // Refused where a function uses one (an unused one does no harm).
                "ungriddedTableDef" | "ungriddedTable" => {}
                "function" => functions.push(node),
                "checkData" => checks.push(node),
                other => ctx.err(
                    node,
                    format!(
                        "unexpected element <{other}> in <DAVEfunc>: expected <fileHeader>, \
                         <variableDef>, <breakpointDef>, <griddedTableDef>, <function> or \
                         <checkData>"
                    ),
                ),
            }
        }
        // Tables after all breakpoint sets (a file may define them in any order).
        for node in grid_nodes {
            m.read_grid_def(ctx, node);
        }
        for node in functions {
            m.read_function(ctx, node);
        }
        let variables = m.variables();
        let calcs = Calculations {
            variables,
            tables: std::mem::take(&mut m.tables),
        };
        m.check_references(ctx, &calcs);
        let mut shots = Vec::new();
        for node in checks {
            shots.extend(checkdata::read_check_data(ctx, node, &m.vars));
        }
        DaveModel {
            title: m.title,
            vars: m.vars,
            calcs,
            shots,
        }
    }

    /// A `variableDef`.
    fn read_variable(&mut self, ctx: &mut Ctx, node: Node) {
        let loc = ctx.loc(node);
        let Some(var_id) = node.attribute("varID").map(str::trim) else {
            ctx.err(node, "<variableDef> without a varID attribute");
            return;
        };
        if var_id.is_empty() {
            ctx.err(node, "<variableDef> with an empty varID");
            return;
        }
        if let Some(&first) = self.by_id.get(var_id) {
            let at = self.vars[first].loc.clone();
            ctx.err(node, format!("duplicate varID `{var_id}` (first defined at {at})"));
            return;
        }
        let initial = ctx.attr_f64(node, "initialValue");
        let min_value = ctx.attr_f64(node, "minValue");
        let max_value = ctx.attr_f64(node, "maxValue");
        if let (Some(lo), Some(hi)) = (min_value, max_value) {
            if lo > hi {
                ctx.err(
                    node,
                    format!("variable `{var_id}`: minValue {lo} is above maxValue {hi}"),
                );
            }
        }
        let has = |name: &str| child(node, name).is_some();
        let index = self.vars.len();
        if let Some(calc) = child(node, "calculation") {
            match elements(calc).collect::<Vec<_>>().as_slice() {
                [math] if local(*math) == "math" => {
                    if let Some(e) = mathml::read_math(ctx, *math) {
                        self.defined.insert(index, (e, ctx.loc(calc)));
                    }
                }
                _ => ctx.err(
                    calc,
                    format!(
                        "the <calculation> of `{var_id}` must hold one <math> element \
                         (MathML content markup)"
                    ),
                ),
            }
        }
        self.vars.push(DaveVar {
            var_id: var_id.to_string(),
            name: node
                .attribute("name")
                .map(str::trim)
                .filter(|n| !n.is_empty())
                .unwrap_or(var_id)
                .to_string(),
            units: node.attribute("units").unwrap_or("").trim().to_string(),
            initial,
            is_input: has("isInput") || has("isControl") || has("isDisturbance"),
            is_output: has("isOutput"),
            is_std_aiaa: has("isStdAIAA"),
            min_value,
            max_value,
            computed: false,
            loc,
        });
        self.by_id.insert(var_id.to_string(), index);
        self.taken.insert(var_id.to_string());
    }

    /// The computed variables, limited by their minValue/maxValue.
    fn variables(&mut self) -> Vec<Variable> {
        let mut defined: Vec<(usize, (Expr, Loc))> = self.defined.drain().collect();
        defined.sort_by_key(|(i, _)| *i);
        defined
            .into_iter()
            .map(|(i, (mut expr, loc))| {
                let v = &mut self.vars[i];
                v.computed = true;
                if let Some(lo) = v.min_value {
                    expr = Expr::bin(Binary::Max, expr, Expr::Num(lo));
                }
                if let Some(hi) = v.max_value {
                    expr = Expr::bin(Binary::Min, expr, Expr::Num(hi));
                }
                Variable {
                    name: v.var_id.clone(),
                    expr,
                    unit: (!v.units.is_empty()).then(|| v.units.clone()),
                    loc,
                }
            })
            .collect()
    }

    /// Every variable an expression reads must be defined.
    fn check_references(&self, ctx: &mut Ctx, calcs: &Calculations) {
        let mut refs = Vec::new();
        for v in &calcs.variables {
            refs.clear();
            v.expr.references(&mut refs);
            for (name, loc, is_table) in &refs {
                if !is_table && !self.by_id.contains_key(*name) {
                    let h = hint(&ctx.problems, name, self.by_id.keys().map(String::as_str));
                    ctx.err_at(loc, format!("undefined variable varID `{name}`{h}"));
                }
            }
        }
    }
}
