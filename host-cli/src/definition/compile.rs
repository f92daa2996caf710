//! Compilation of [`Calculations`] into the core's [`Program`]: dependency order, cycle
//! detection, register allocation, shared breakpoint lookups, `a·b + c` fused into one
//! operation. Only what the requested outputs need is compiled.

use super::ir::{Binary, Calculations, Expr, Loc, Problems, Unary};
use dasmat_core::calc::{BreakpointSet, Extrapolate, Op, Program, TableDef, MAX_DIMS};
use std::collections::HashMap;

/// Largest register file a compiled program may use (inputs, temporaries and constants).
pub const MAX_REGISTERS: usize = 4096;
/// Largest number of values in one table.
pub const MAX_TABLE_POINTS: usize = 10_000_000;

/// Placeholder operands for constants during compilation: `CONST_TAG + k` is constant k.
const CONST_TAG: u32 = 1 << 20;

/// A compiled program that owns its data (the host's form; [`OwnedProgram::program`] borrows
/// it as the core's [`Program`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OwnedProgram {
    /// Operations.
    pub ops: Vec<Op>,
    /// Number of input registers.
    pub inputs: u16,
    /// Constants.
    pub constants: Vec<f64>,
    /// First constant register.
    pub first_constant: u16,
    /// Registers used.
    pub registers: u16,
    /// Breakpoints and table values.
    pub numbers: Vec<f64>,
    /// Breakpoint sets.
    pub breakpoints: Vec<BreakpointSet>,
    /// Tables.
    pub tables: Vec<TableDef>,
    /// Operand pairs of the [`Op::Dot`] operations.
    pub pairs: Vec<(u16, u16)>,
    /// Terms of the [`Op::DotK`] operations.
    pub terms: Vec<(u16, f64)>,
    /// The input registers (< 32) the program reads, as bits.
    pub uses: u32,
}

impl OwnedProgram {
    /// The core's view of it.
    pub fn program(&self) -> Program<'_, f64> {
        Program {
            ops: &self.ops,
            inputs: self.inputs,
            constants: &self.constants,
            first_constant: self.first_constant,
            registers: self.registers,
            numbers: &self.numbers,
            breakpoints: &self.breakpoints,
            tables: &self.tables,
            pairs: &self.pairs,
            terms: &self.terms,
            uses: self.uses,
            native: None,
        }
    }
    /// Evaluates it once: `inputs` into the input registers, the values of `outputs` back.
    pub fn eval(&self, inputs: &[f64], outputs: &[u16]) -> (Vec<f64>, bool) {
        let mut regs = vec![0.0; self.registers as usize];
        for (r, v) in regs.iter_mut().zip(inputs) {
            *r = *v;
        }
        let outside = self.program().run(&mut regs);
        (outputs.iter().map(|&o| Program::read(&regs, o)).collect(), outside)
    }
}

/// What a name means to the compiler besides the variables and tables of the calculations.
#[derive(Clone, Debug, Default)]
pub struct Bindings {
    /// Names bound to input registers.
    pub inputs: HashMap<String, u16>,
    /// Names bound to constants.
    pub constants: HashMap<String, f64>,
    /// Names bound to expressions over other names (mappings, unit conversions); compiled
    /// where they are used.
    pub aliases: HashMap<String, Expr>,
    /// Names that exist but may not be used in this program, with the reason (engine states
    /// in the aerodynamics, the flight condition in the mass, …).
    pub unavailable: HashMap<String, String>,
}

impl Bindings {
    /// The same bindings with the inputs `names` made unavailable for `reason`.
    pub fn without<'n>(&self, names: impl IntoIterator<Item = &'n str>, reason: &str) -> Bindings {
        let mut b = self.clone();
        for n in names {
            if b.inputs.remove(n).is_some() {
                b.unavailable.insert(n.to_string(), reason.to_string());
            }
        }
        b
    }
}

/// The compiler: one per program.
pub struct Compiler<'a> {
    calcs: &'a Calculations,
    bind: &'a Bindings,
    vars: HashMap<&'a str, usize>,
    tables: HashMap<&'a str, usize>,
    n_inputs: u32,
    ops: Vec<[u32; 5]>,
    kinds: Vec<fn(&[u16; 4]) -> Op>,
    cse: HashMap<(core::mem::Discriminant<Op>, [u32; 3]), u32>,
    pairs: Vec<(u32, u32)>,
    terms: Vec<(u32, f64)>,
    dot_of: HashMap<Vec<(u32, u32)>, u32>,
    tables_of: HashMap<(usize, [u32; MAX_DIMS]), u32>,
    uses: u32,
    cycles: std::collections::HashSet<Vec<String>>,
    consts: Vec<f64>,
    const_of: HashMap<u64, u32>,
    temps: u32,
    var_reg: HashMap<String, u32>,
    visiting: Vec<String>,
    /// Where each name of `visiting` is in it.
    visiting_at: HashMap<String, usize>,
    numbers: Vec<f64>,
    bp_of: HashMap<(Vec<u64>, u8), u16>,
    breakpoints: Vec<BreakpointSet>,
    values_of: HashMap<usize, u32>,
    located: HashMap<(u32, u16), u32>,
    tabledefs: Vec<TableDef>,
    /// Problems found so far.
    pub problems: Problems,
}

/// One step of compiling an expression (see [`Compiler::run`]).
enum Step<'s> {
    /// Compile the expression (its register goes on the value stack); the flag: it is known
    /// not to be a sum worth an [`Op::Dot`].
    Expr(&'s Expr, bool),
    /// The expression of the innermost variable being compiled is done: its register.
    EndVariable,
    /// The operation of the value on top.
    Unary(Unary),
    /// The operation of the two values on top (the first operand below).
    Binary(Binary),
    /// acc + x·y of the three values on top (acc lowest).
    MulAdd,
    /// xⁿ of the value on top, by repeated multiplication.
    Power(u32),
    /// The constant 1 (the second factor of a sum's term that is no product).
    One,
    /// The sum of the products of the 2n values on top, pairwise.
    Dot(usize),
    /// The pieces before this index are still to apply to the value on top.
    Piece(&'s [(Expr, Expr)], usize),
    /// The condition of this piece is on top (the value so far below it).
    PieceCondition(&'s [(Expr, Expr)], usize),
    /// The value of this piece is on top (its condition and the value so far below it).
    PieceSelect(&'s [(Expr, Expr)], usize),
    /// The value of a table lookup's argument `next` is on top.
    TableArgument(TableLookup<'s>),
}

/// A table lookup being compiled, one argument at a time.
struct TableLookup<'s> {
    /// The table's index in the calculations.
    table: usize,
    /// Its arguments.
    args: &'s [Expr],
    /// The argument being compiled.
    next: usize,
    /// The located registers of the arguments done.
    locs: [u32; MAX_DIMS],
    /// The breakpoint counts of the arguments done.
    lengths: [u16; MAX_DIMS],
}

/// The steps left and the values computed so far.
#[derive(Default)]
struct Walk<'s> {
    steps: Vec<Step<'s>>,
    values: Vec<Option<u32>>,
}

impl Walk<'_> {
    /// The value on top (`None` also when there is none, which the steps never leave).
    fn pop(&mut self) -> Option<u32> {
        self.values.pop().flatten()
    }
}

fn ext_code(e: Extrapolate) -> u8 {
    match e {
        Extrapolate::Neither => 0,
        Extrapolate::Min => 1,
        Extrapolate::Max => 2,
        Extrapolate::Both => 3,
    }
}

impl<'a> Compiler<'a> {
    /// A compiler over `calcs` with `n_inputs` input registers bound as `bind` says.
    pub fn new(calcs: &'a Calculations, bind: &'a Bindings, n_inputs: u16) -> Self {
        let vars = calcs
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.as_str(), i))
            .collect();
        let tables = calcs
            .tables
            .iter()
            .enumerate()
            .map(|(i, t)| (t.name.as_str(), i))
            .collect();
        Self {
            calcs,
            bind,
            vars,
            tables,
            n_inputs: n_inputs as u32,
            ops: vec![],
            kinds: vec![],
            cse: HashMap::new(),
            pairs: vec![],
            terms: vec![],
            dot_of: HashMap::new(),
            tables_of: HashMap::new(),
            uses: 0,
            cycles: Default::default(),
            consts: vec![],
            const_of: HashMap::new(),
            temps: 0,
            var_reg: HashMap::new(),
            visiting: vec![],
            visiting_at: HashMap::new(),
            numbers: vec![],
            bp_of: HashMap::new(),
            breakpoints: vec![],
            values_of: HashMap::new(),
            located: HashMap::new(),
            tabledefs: vec![],
            problems: Problems::default(),
        }
    }

    fn constant(&mut self, v: f64) -> u32 {
        let bits = v.to_bits();
        if let Some(&k) = self.const_of.get(&bits) {
            return CONST_TAG + k;
        }
        let k = self.consts.len() as u32;
        self.consts.push(v);
        self.const_of.insert(bits, k);
        CONST_TAG + k
    }
    fn temp(&mut self) -> u32 {
        let r = self.n_inputs + self.temps;
        self.temps += 1;
        r
    }
    fn emit(&mut self, kind: fn(&[u16; 4]) -> Op, dst: u32, srcs: [u32; 3]) {
        self.ops.push([dst, srcs[0], srcs[1], srcs[2], 0]);
        self.kinds.push(kind);
    }

    /// `dst ← kind(srcs)` into a new temporary, or the temporary that already holds the same
    /// operation of the same operands (every operation is pure: common subexpressions are
    /// computed once).
    fn op(&mut self, kind: fn(&[u16; 4]) -> Op, srcs: [u32; 3]) -> u32 {
        let key = (core::mem::discriminant(&kind(&[0; 4])), srcs);
        if let Some(&d) = self.cse.get(&key) {
            return d;
        }
        let d = self.temp();
        self.emit(kind, d, srcs);
        self.cse.insert(key, d);
        d
    }

    /// A sum of products Σ xₖ·yₖ, accumulated in order from the first product, as one
    /// operation ([`Op::Dot`]).
    fn dot(&mut self, pairs: Vec<(u32, u32)>) -> u32 {
        if let Some(&d) = self.dot_of.get(&pairs) {
            return d;
        }
        let first = self.pairs.len() as u32;
        self.pairs.extend(pairs.iter().copied());
        let d = self.temp();
        self.emit(
            |r| Op::Dot(r[0], r[1], r[2]),
            d,
            [first | 1 << 31, pairs.len() as u32 | 1 << 31, 0],
        );
        self.dot_of.insert(pairs, d);
        d
    }

    /// A sum of register × constant products, with a constant first term (`bias`, a term
    /// without a product, written `c` or `c·1`), as one [`Op::DotK`] whose constants stay in
    /// the number store instead of taking registers; `None` when the sum is not of that form
    /// (then [`Compiler::dot`] computes it, with the same bits).
    fn dot_k(&mut self, pairs: &[(u32, u32)]) -> Option<u32> {
        let is_const = |r: u32| (CONST_TAG..1 << 31).contains(&r);
        let value = |c: &Self, r: u32| c.consts[(r - CONST_TAG) as usize];
        let (mut bias, mut rest) = (None, pairs);
        if let Some((&(a, b), tail)) = pairs.split_first() {
            if is_const(a) && is_const(b) {
                // c·1 (or 1·c) is c exactly, in every precision.
                bias = match (value(self, a), value(self, b)) {
                    (x, 1.0) | (1.0, x) => Some(x),
                    _ => return None,
                };
                rest = tail;
            }
        }
        let mut terms = Vec::with_capacity(rest.len());
        for &(a, b) in rest {
            match (is_const(a), is_const(b)) {
                // x·c and c·x are the same product (multiplication commutes exactly).
                (false, true) => terms.push((a, value(self, b))),
                (true, false) => terms.push((b, value(self, a))),
                _ => return None,
            }
        }
        if terms.is_empty() {
            return None;
        }
        let key: Vec<(u32, u32)> = pairs.to_vec();
        if let Some(&d) = self.dot_of.get(&key) {
            return Some(d);
        }
        let first = self.terms.len() as u32;
        if let Some(c) = bias {
            // The bias term: its register is never read.
            self.terms.push((0, c));
        }
        self.terms.extend(terms.iter().copied());
        let count = self.terms.len() as u32 - first;
        let d = self.temp();
        self.emit(
            |r| Op::DotK(r[0], r[1], r[2], r[3]),
            d,
            [first | 1 << 31, count | 1 << 31, u32::from(bias.is_some()) | 1 << 31],
        );
        self.dot_of.insert(key, d);
        Some(d)
    }

    /// True for a sum of at least three terms of which at least two are products.
    fn dot_worthwhile(e: &Expr) -> bool {
        let mut terms = vec![];
        Self::sum_terms(e, &mut terms);
        terms.len() >= 3 && terms.iter().filter(|t| matches!(t, Expr::Bin(Binary::Mul, ..))).count() >= 2
    }

    /// The terms of a left-deep sum `((t₀ + t₁) + t₂) + …`, first term first.
    fn sum_terms<'e>(mut e: &'e Expr, out: &mut Vec<&'e Expr>) {
        let at = out.len();
        while let Expr::Bin(Binary::Add, a, b) = e {
            out.push(b);
            e = a;
        }
        out.push(e);
        out[at..].reverse();
    }

    /// Compiles the variable `name` (and what it needs); its register, or `None` (with a
    /// problem recorded) when it cannot be.
    pub fn variable(&mut self, name: &str, used_at: &Loc) -> Option<u32> {
        let mut walk = Walk::default();
        self.enter_variable(name, used_at, &mut walk);
        self.run(walk)
    }

    /// Compiles an expression; its register.
    pub fn expr(&mut self, e: &Expr) -> Option<u32> {
        let mut walk = Walk::default();
        walk.steps.push(Step::Expr(e, false));
        self.run(walk)
    }

    /// A variable met in an expression: its register on the value stack, or the steps that
    /// compile it.
    fn enter_variable<'s>(&mut self, name: &str, used_at: &Loc, walk: &mut Walk<'s>)
    where
        'a: 's,
    {
        if let Some(&r) = self.var_reg.get(name) {
            walk.values.push(Some(r));
            return;
        }
        if let Some(why) = self.bind.unavailable.get(name) {
            self.problems
                .push(used_at, format!("`{name}` cannot be used here: {why}"));
            walk.values.push(None);
            return;
        }
        if let Some(&r) = self.bind.inputs.get(name) {
            if r < 32 {
                self.uses |= 1 << r;
            }
            walk.values.push(Some(r as u32));
            return;
        }
        if let Some(&v) = self.bind.constants.get(name) {
            let c = self.constant(v);
            walk.values.push(Some(c));
            return;
        }
        let (calcs, bind): (&'a Calculations, &'a Bindings) = (self.calcs, self.bind);
        let alias = bind.aliases.get(name);
        let var = self.vars.get(name).map(|&i| &calcs.variables[i]);
        let expr: &'a Expr = match (alias, var) {
            (Some(e), _) => e,
            (None, Some(v)) => &v.expr,
            (None, None) => {
                let mut names: Vec<&str> = self.vars.keys().copied().collect();
                names.extend(self.bind.inputs.keys().map(String::as_str));
                names.extend(self.bind.constants.keys().map(String::as_str));
                names.extend(self.bind.aliases.keys().map(String::as_str));
                let hint = crate::names::suggest(name, &names);
                let what = if self.tables.contains_key(name) {
                    format!("`{name}` is a table: call it with its arguments, `{name}(...)`")
                } else {
                    format!("unknown variable `{name}`{hint}")
                };
                self.problems.push(used_at, what);
                walk.values.push(None);
                return;
            }
        };
        if let Some(&pos) = self.visiting_at.get(name) {
            let mut cycle: Vec<&str> = self.visiting[pos..].iter().map(String::as_str).collect();
            let mut members: Vec<String> = cycle.iter().map(|s| s.to_string()).collect();
            members.sort();
            cycle.push(name);
            // One report per cycle, whichever member it was entered by.
            if self.cycles.insert(members) {
                let loc = var.map_or(used_at, |v| &v.loc).clone();
                self.problems
                    .push(&loc, format!("circular calculation: {}", cycle.join(" → ")));
            }
            walk.values.push(None);
            return;
        }
        self.visiting_at.insert(name.to_string(), self.visiting.len());
        self.visiting.push(name.to_string());
        walk.steps.push(Step::EndVariable);
        walk.steps.push(Step::Expr(expr, false));
    }

    /// Runs the steps of `walk` until none is left; the one value they leave.
    ///
    /// Expressions are compiled with a stack of steps on the heap instead of recursion (a
    /// chain of thousands of variables, each defined by the one before, or a sum of thousands
    /// of terms, is as deep as it is long). The steps compile in the order the recursive
    /// definition would: each operand before its operation, left before right.
    fn run<'s>(&mut self, mut walk: Walk<'s>) -> Option<u32>
    where
        'a: 's,
    {
        use Op as O;
        while let Some(step) = walk.steps.pop() {
            let pushed = match step {
                Step::Expr(e, not_dot) => {
                    self.start(e, not_dot, &mut walk);
                    continue;
                }
                Step::EndVariable => {
                    let r = walk.pop();
                    if let Some(name) = self.visiting.pop() {
                        self.visiting_at.remove(&name);
                        if let Some(r) = r {
                            self.var_reg.insert(name, r);
                        }
                    }
                    r
                }
                Step::Unary(op) => walk.pop().map(|a| {
                    let k: fn(&[u16; 4]) -> Op = match op {
                        Unary::Neg => |r| O::Neg(r[0], r[1]),
                        Unary::Abs => |r| O::Abs(r[0], r[1]),
                        Unary::Sqrt => |r| O::Sqrt(r[0], r[1]),
                        Unary::Sin => |r| O::Sin(r[0], r[1]),
                        Unary::Cos => |r| O::Cos(r[0], r[1]),
                        Unary::Tan => |r| O::Tan(r[0], r[1]),
                        Unary::Asin => |r| O::Asin(r[0], r[1]),
                        Unary::Acos => |r| O::Acos(r[0], r[1]),
                        Unary::Atan => |r| O::Atan(r[0], r[1]),
                        Unary::Exp => |r| O::Exp(r[0], r[1]),
                        Unary::Ln => |r| O::Ln(r[0], r[1]),
                        Unary::Log10 => |r| O::Log10(r[0], r[1]),
                        Unary::Floor => |r| O::Floor(r[0], r[1]),
                        Unary::Ceil => |r| O::Ceil(r[0], r[1]),
                        Unary::Not => |r| O::Not(r[0], r[1]),
                    };
                    self.op(k, [a, 0, 0])
                }),
                Step::Binary(op) => {
                    let (b, a) = (walk.pop(), walk.pop());
                    match (a, b) {
                        (Some(a), Some(b)) => {
                            let k: fn(&[u16; 4]) -> Op = match op {
                                Binary::Add => |r| O::Add(r[0], r[1], r[2]),
                                Binary::Sub => |r| O::Sub(r[0], r[1], r[2]),
                                Binary::Mul => |r| O::Mul(r[0], r[1], r[2]),
                                Binary::Div => |r| O::Div(r[0], r[1], r[2]),
                                Binary::Pow => |r| O::Pow(r[0], r[1], r[2]),
                                Binary::Atan2 => |r| O::Atan2(r[0], r[1], r[2]),
                                Binary::Min => |r| O::Min(r[0], r[1], r[2]),
                                Binary::Max => |r| O::Max(r[0], r[1], r[2]),
                                Binary::Rem => |r| O::Rem(r[0], r[1], r[2]),
                                Binary::Lt => |r| O::Lt(r[0], r[1], r[2]),
                                Binary::Le => |r| O::Le(r[0], r[1], r[2]),
                                Binary::Gt => |r| O::Gt(r[0], r[1], r[2]),
                                Binary::Ge => |r| O::Ge(r[0], r[1], r[2]),
                                Binary::Eq => |r| O::Eq(r[0], r[1], r[2]),
                                Binary::Ne => |r| O::Ne(r[0], r[1], r[2]),
                                Binary::And => |r| O::And(r[0], r[1], r[2]),
                                Binary::Or => |r| O::Or(r[0], r[1], r[2]),
                            };
                            Some(self.op(k, [a, b, 0]))
                        }
                        _ => None,
                    }
                }
                Step::MulAdd => {
                    let (y, x, acc) = (walk.pop(), walk.pop(), walk.pop());
                    match (acc, x, y) {
                        (Some(acc), Some(x), Some(y)) => {
                            Some(self.op(|r| O::MulAdd(r[0], r[1], r[2], r[3]), [x, y, acc]))
                        }
                        _ => None,
                    }
                }
                Step::Power(n) => walk.pop().map(|x| {
                    let mut p = x;
                    for _ in 1..n {
                        p = self.op(|r| O::Mul(r[0], r[1], r[2]), [p, x, 0]);
                    }
                    p
                }),
                Step::One => Some(self.constant(1.0)),
                Step::Dot(n) => {
                    let from = walk.values.len().saturating_sub(2 * n);
                    let operands: Vec<Option<u32>> = walk.values.drain(from..).collect();
                    let pairs: Option<Vec<(u32, u32)>> = operands
                        .chunks(2)
                        .map(|p| Some((p.first().copied().flatten()?, p.get(1).copied().flatten()?)))
                        .collect();
                    pairs.map(|pairs| match self.dot_k(&pairs) {
                        Some(d) => d,
                        None => self.dot(pairs),
                    })
                }
                Step::Piece(pieces, left) => {
                    // The value so far (`otherwise`, then each later piece's selection) is on
                    // top; the pieces are applied from the last to the first.
                    match walk.values.last() {
                        Some(Some(_)) if left > 0 => {
                            walk.steps.push(Step::PieceCondition(pieces, left - 1));
                            walk.steps.push(Step::Expr(&pieces[left - 1].1, false));
                        }
                        _ => {}
                    }
                    continue;
                }
                Step::PieceCondition(pieces, i) => {
                    if walk.values.last() == Some(&None) {
                        // A condition that did not compile ends the piecewise.
                        walk.pop();
                        walk.pop();
                        None
                    } else {
                        walk.steps.push(Step::PieceSelect(pieces, i));
                        walk.steps.push(Step::Expr(&pieces[i].0, false));
                        continue;
                    }
                }
                Step::PieceSelect(pieces, i) => {
                    let (v, c, acc) = (walk.pop(), walk.pop(), walk.pop());
                    match (acc, c, v) {
                        (Some(acc), Some(c), Some(v)) => {
                            let acc = self.op(|r| O::Select(r[0], r[1], r[2], r[3]), [c, v, acc]);
                            walk.values.push(Some(acc));
                            walk.steps.push(Step::Piece(pieces, i));
                            continue;
                        }
                        _ => None,
                    }
                }
                Step::TableArgument(mut t) => match walk.pop() {
                    None => None,
                    Some(x) => {
                        self.locate(&mut t, x);
                        t.next += 1;
                        match t.args.get(t.next) {
                            Some(arg) => {
                                walk.steps.push(Step::TableArgument(t));
                                walk.steps.push(Step::Expr(arg, false));
                                continue;
                            }
                            None => Some(self.table_end(&t)),
                        }
                    }
                },
            };
            walk.values.push(pushed);
        }
        walk.values.pop().flatten()
    }

    /// The first step of compiling `e`: its value, or the steps that compute it. `not_dot`:
    /// `e` is known not to be a sum worth an [`Op::Dot`] (the first operand of a sum that
    /// was not: its terms are those of the sum but the last, so it is not either).
    fn start<'s>(&mut self, e: &'s Expr, not_dot: bool, walk: &mut Walk<'s>)
    where
        'a: 's,
    {
        let steps = &mut walk.steps;
        match e {
            Expr::Num(v) => {
                if !v.is_finite() {
                    self.problems
                        .push(&Loc::default(), format!("the number {v} is not finite"));
                    walk.values.push(None);
                } else {
                    let c = self.constant(*v);
                    walk.values.push(Some(c));
                }
            }
            Expr::Var(n, loc) => self.enter_variable(n, loc, walk),
            Expr::Un(op, a) => {
                steps.push(Step::Unary(*op));
                steps.push(Step::Expr(a, false));
            }
            Expr::Bin(Binary::Add, _, _) if !not_dot && Self::dot_worthwhile(e) => {
                // A sum of several products (a polynomial's column): one operation. Each term
                // a product x·y, or t·1.
                let mut terms = vec![];
                Self::sum_terms(e, &mut terms);
                steps.push(Step::Dot(terms.len()));
                for t in terms.into_iter().rev() {
                    match t {
                        Expr::Bin(Binary::Mul, x, y) => {
                            steps.push(Step::Expr(y, false));
                            steps.push(Step::Expr(x, false));
                        }
                        t => {
                            steps.push(Step::One);
                            steps.push(Step::Expr(t, false));
                        }
                    }
                }
            }
            Expr::Bin(Binary::Add, a, b) if matches!(**b, Expr::Bin(Binary::Mul, ..)) => {
                let Expr::Bin(_, x, y) = &**b else {
                    return;
                };
                steps.push(Step::MulAdd);
                steps.push(Step::Expr(y, false));
                steps.push(Step::Expr(x, false));
                steps.push(Step::Expr(a, true));
            }
            // A small whole power: repeated multiplication, as hand-written code computes it.
            Expr::Bin(Binary::Pow, a, b) if matches!(**b, Expr::Num(n) if n == n.trunc() && (1.0..=4.0).contains(&n)) =>
            {
                let n = match **b {
                    Expr::Num(n) => n as u32,
                    _ => 1,
                };
                steps.push(Step::Power(n));
                steps.push(Step::Expr(a, false));
            }
            Expr::Bin(op, a, b) => {
                // Both sides first, so that every problem in either is reported.
                steps.push(Step::Binary(*op));
                steps.push(Step::Expr(b, false));
                steps.push(Step::Expr(a, *op == Binary::Add));
            }
            Expr::Piecewise(pieces, otherwise) => {
                steps.push(Step::Piece(pieces, pieces.len()));
                steps.push(Step::Expr(otherwise, false));
            }
            Expr::Table(name, args, loc) => match self.table_start(name, args, loc) {
                // A table has one dimension at least (`table_start` checks).
                Some(t) => match t.args.first() {
                    Some(first) => {
                        steps.push(Step::TableArgument(t));
                        steps.push(Step::Expr(first, false));
                    }
                    None => walk.values.push(None),
                },
                None => walk.values.push(None),
            },
        }
    }

    fn breakpoint_set(&mut self, bp: &[f64], ext: Extrapolate) -> u16 {
        let key = (bp.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), ext_code(ext));
        if let Some(&s) = self.bp_of.get(&key) {
            return s;
        }
        let s = self.breakpoints.len() as u16;
        self.breakpoints.push(BreakpointSet {
            offset: self.numbers.len() as u32,
            len: bp.len() as u16,
            extrapolate: ext,
        });
        self.numbers.extend_from_slice(bp);
        self.bp_of.insert(key, s);
        s
    }

    /// A table lookup's checks: the lookup to compile (its arguments next), or `None` with a
    /// problem recorded.
    fn table_start<'s>(&mut self, name: &str, args: &'s [Expr], loc: &Loc) -> Option<TableLookup<'s>> {
        let Some(&ti) = self.tables.get(name) else {
            let names: Vec<&str> = self.tables.keys().copied().collect();
            let what = if self.vars.contains_key(name) {
                format!("`{name}` is a variable, not a table: write it without `(...)`")
            } else {
                format!("unknown table `{name}`{}", crate::names::suggest(name, &names))
            };
            self.problems.push(loc, what);
            return None;
        };
        let t = &self.calcs.tables[ti];
        let d = t.breakpoints.len();
        if args.len() != d {
            self.problems.push(
                loc,
                format!(
                    "table `{name}` has {d} dimension(s) but is called with {} argument(s)",
                    args.len()
                ),
            );
            return None;
        }
        if d == 0 || d > MAX_DIMS {
            self.problems.push(
                &t.loc,
                format!("table `{name}` has {d} dimensions; 1 to {MAX_DIMS} are supported"),
            );
            return None;
        }
        let size: usize = t.breakpoints.iter().map(Vec::len).product();
        if size != t.values.len()
            || size > MAX_TABLE_POINTS
            || t.breakpoints.iter().any(|b| b.len() > u16::MAX as usize)
        {
            self.problems.push(
                &t.loc,
                format!(
                    "table `{name}`: {} values for breakpoints of {} points ({size} expected, at most {MAX_TABLE_POINTS})",
                    t.values.len(),
                    t.breakpoints.iter().map(|b| b.len().to_string()).collect::<Vec<_>>().join(" × ")
                ),
            );
            return None;
        }
        Some(TableLookup {
            table: ti,
            args,
            next: 0,
            locs: [0; MAX_DIMS],
            lengths: [0; MAX_DIMS],
        })
    }

    /// The breakpoint lookup of argument `t.next` of a table lookup, whose value is in
    /// register `x`.
    fn locate(&mut self, t: &mut TableLookup<'_>, x: u32) {
        let k = t.next;
        let table = &self.calcs.tables[t.table];
        let ext = table.extrapolate.get(k).copied().unwrap_or_default();
        let set = self.breakpoint_set(&table.breakpoints[k], ext);
        let l = match self.located.get(&(x, set)) {
            Some(&l) => l,
            None => {
                let l = self.temp();
                self.temp();
                self.emit(|r| Op::Locate(r[0], r[1], r[2]), l, [x, set as u32 | 1 << 31, 0]);
                self.located.insert((x, set), l);
                l
            }
        };
        t.locs[k] = l;
        t.lengths[k] = self.calcs.tables[t.table].breakpoints[k].len() as u16;
    }

    /// A table lookup whose arguments are all located: its register.
    fn table_end(&mut self, t: &TableLookup<'_>) -> u32 {
        let (ti, locs, lengths) = (t.table, t.locs, t.lengths);
        let d = t.args.len();
        let values = match self.values_of.get(&ti) {
            Some(&v) => v,
            None => {
                let v = self.numbers.len() as u32;
                self.numbers.extend_from_slice(&self.calcs.tables[ti].values);
                self.values_of.insert(ti, v);
                v
            }
        };
        if let Some(&d) = self.tables_of.get(&(ti, locs)) {
            return d;
        }
        let tid = self.tabledefs.len() as u32;
        let mut located = [0u16; MAX_DIMS];
        // Located registers are final temporaries (no constants among them): map now.
        for k in 0..d {
            located[k] = locs[k] as u16;
        }
        self.tabledefs.push(TableDef {
            dims: d as u8,
            located,
            lengths,
            values,
        });
        let dst = self.temp();
        self.emit(|r| Op::Table(r[0], r[1]), dst, [tid | 1 << 31, 0, 0]);
        self.tables_of.insert((ti, locs), dst);
        dst
    }

    /// Registers for the temporaries, reused once a value is dead (its last reader has run):
    /// each temporary's register (from `n_inputs`), and how many there are. The results and
    /// the breakpoint lookups (read by the tables, and two registers wide) keep theirs.
    fn allocate_temps(&self, results: &[Option<u32>]) -> (Vec<u32>, u32) {
        const PINNED: usize = usize::MAX;
        let n = self.temps as usize;
        let temp = |r: u32| {
            (self.n_inputs..self.n_inputs + self.temps)
                .contains(&r)
                .then(|| (r - self.n_inputs) as usize)
        };
        let kind = |i: usize| core::mem::discriminant(&self.kinds[i](&[0; 4]));
        let (dot, dot_k, locate) = (
            core::mem::discriminant(&Op::Dot(0, 0, 0)),
            core::mem::discriminant(&Op::DotK(0, 0, 0, 0)),
            core::mem::discriminant(&Op::Locate(0, 0, 0)),
        );
        // The registers each operation reads.
        let reads = |i: usize| -> Vec<u32> {
            let o = &self.ops[i];
            let k = kind(i);
            let (first, count) = ((o[1] & !(1 << 31)) as usize, (o[2] & !(1 << 31)) as usize);
            if k == dot {
                self.pairs[first..first + count]
                    .iter()
                    .flat_map(|&(a, b)| [a, b])
                    .collect()
            } else if k == dot_k {
                let bias = usize::from(o[3] & !(1 << 31) != 0);
                self.terms[first + bias..first + count]
                    .iter()
                    .map(|&(a, _)| a)
                    .collect()
            } else {
                o[1..4].iter().copied().filter(|r| r & (1 << 31) == 0).collect()
            }
        };
        let mut last = vec![None::<usize>; n];
        for i in 0..self.ops.len() {
            for t in reads(i).into_iter().filter_map(temp) {
                if last[t] != Some(PINNED) {
                    last[t] = Some(i);
                }
            }
            if kind(i) == locate {
                for t in [self.ops[i][0], self.ops[i][0] + 1].into_iter().filter_map(temp) {
                    last[t] = Some(PINNED);
                }
            }
        }
        for t in results.iter().flatten().copied().filter_map(temp) {
            last[t] = Some(PINNED);
        }
        let mut reg = vec![u32::MAX; n];
        let (mut free, mut used) = (std::collections::BTreeSet::new(), 0u32);
        for i in 0..self.ops.len() {
            let d = self.ops[i][0];
            if let Some(t) = temp(d) {
                if kind(i) == locate {
                    // Two consecutive registers, never shared.
                    reg[t] = self.n_inputs + used;
                    if let Some(t1) = temp(d + 1) {
                        reg[t1] = self.n_inputs + used + 1;
                    }
                    used += 2;
                } else {
                    reg[t] = free.pop_first().unwrap_or_else(|| {
                        used += 1;
                        self.n_inputs + used - 1
                    });
                }
                if last[t].is_none() {
                    // Never read: its register is free again at once.
                    free.insert(reg[t]);
                }
            }
            // A register the operation reads twice is freed twice: the set holds it once.
            for t in reads(i).into_iter().filter_map(temp).filter(|&t| last[t] == Some(i)) {
                if reg[t] != u32::MAX {
                    free.insert(reg[t]);
                }
            }
        }
        (reg, used)
    }

    /// Finishes: the program, and the final registers of `results` (registers this compiler
    /// returned, or [`dasmat_core::calc::NONE`]).
    pub fn finish(self, results: &[Option<u32>]) -> Result<(OwnedProgram, Vec<u16>), Problems> {
        let (temp_reg, n_temps) = self.allocate_temps(results);
        let mut problems = self.problems;
        let first_constant = self.n_inputs + n_temps;
        // Only the constants a register operand names take a register (those of the
        // `DotK` sums live in the number store).
        let is_const = |r: u32| (CONST_TAG..1 << 31).contains(&r);
        let mut referenced = vec![false; self.consts.len()];
        let operands = self.ops.iter().flat_map(|o| o[1..4].iter().copied());
        let pair_operands = self.pairs.iter().flat_map(|&(a, b)| [a, b]);
        for r in operands.chain(pair_operands).chain(results.iter().flatten().copied()) {
            if is_const(r) {
                referenced[(r - CONST_TAG) as usize] = true;
            }
        }
        let mut const_reg = vec![0u32; self.consts.len()];
        let mut constants = vec![];
        for (k, &v) in self.consts.iter().enumerate() {
            if referenced[k] {
                const_reg[k] = first_constant + constants.len() as u32;
                constants.push(v);
            }
        }
        let registers = first_constant + constants.len() as u32;
        if registers as usize > MAX_REGISTERS {
            problems.push(
                &Loc::default(),
                format!("the calculations need {registers} registers; at most {MAX_REGISTERS} are supported"),
            );
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        // Operands: constants are tagged; table and breakpoint-set indices carry bit 31.
        let map = |r: u32| -> u16 {
            if r & (1 << 31) != 0 {
                (r & !(1 << 31)) as u16
            } else if r >= CONST_TAG {
                const_reg[(r - CONST_TAG) as usize] as u16
            } else if r >= self.n_inputs {
                temp_reg[(r - self.n_inputs) as usize] as u16
            } else {
                r as u16
            }
        };
        let mut tables = self.tabledefs;
        for t in &mut tables {
            for l in t.located.iter_mut().take(t.dims as usize) {
                *l = map(*l as u32);
            }
        }
        let ops = self
            .ops
            .iter()
            .zip(&self.kinds)
            .map(|(o, k)| k(&[map(o[0]), map(o[1]), map(o[2]), map(o[3])]))
            .collect();
        let out = results.iter().map(|r| r.map_or(dasmat_core::calc::NONE, map)).collect();
        Ok((
            OwnedProgram {
                ops,
                inputs: self.n_inputs as u16,
                constants,
                first_constant: first_constant as u16,
                registers: registers as u16,
                numbers: self.numbers,
                breakpoints: self.breakpoints,
                tables,
                pairs: self.pairs.iter().map(|&(a, b)| (map(a), map(b))).collect(),
                terms: self.terms.iter().map(|&(a, c)| (map(a), c)).collect(),
                uses: self.uses,
            },
            out,
        ))
    }
}

/// Every problem of the calculations as a whole: each variable compiled (unknown names,
/// circular calculations, bad tables), whether or not an output needs it.
pub fn check_all(calcs: &Calculations, bind: &Bindings, n_inputs: u16) -> Problems {
    let mut c = Compiler::new(calcs, bind, n_inputs);
    for v in &calcs.variables {
        c.variable(&v.name, &v.loc);
    }
    for t in &calcs.tables {
        if t.values.iter().any(|v| !v.is_finite()) {
            c.problems.push(
                &t.loc,
                format!("table `{}` holds a value that is not a finite number", t.name),
            );
        }
        for (k, bp) in t.breakpoints.iter().enumerate() {
            if bp.iter().any(|v| !v.is_finite()) || bp.windows(2).any(|w| !(w[1] > w[0])) {
                c.problems.push(
                    &t.loc,
                    format!(
                        "table `{}`: breakpoints of dimension {} must be finite and strictly increasing",
                        t.name,
                        k + 1
                    ),
                );
            }
            if bp.is_empty() {
                c.problems.push(
                    &t.loc,
                    format!("table `{}`: dimension {} has no breakpoints", t.name, k + 1),
                );
            }
        }
    }
    let mut p = c.problems;
    p.dedup();
    p
}

#[cfg(test)]
mod tests {
    use super::super::expr::parse;
    use super::super::ir::{Table, Variable};
    use super::*;
    use std::sync::Arc;

    fn var(name: &str, text: &str) -> Variable {
        let f: Arc<str> = Arc::from("t.toml");
        Variable {
            name: name.into(),
            expr: parse(text, &f, (1, 1)).unwrap(),
            unit: None,
            loc: Loc::new(&f, 1, 1),
        }
    }

    fn run(calcs: &Calculations, inputs: &[(&str, f64)], out: &str) -> Result<f64, Problems> {
        let mut bind = Bindings::default();
        for (i, (n, _)) in inputs.iter().enumerate() {
            bind.inputs.insert(n.to_string(), i as u16);
        }
        let mut c = Compiler::new(calcs, &bind, inputs.len() as u16);
        let r = c.variable(out, &Loc::default());
        let (p, regs) = c.finish(&[r])?;
        p.program().validate::<MAX_REGISTERS>().unwrap();
        let vals: Vec<f64> = inputs.iter().map(|x| x.1).collect();
        Ok(p.eval(&vals, &regs).0[0])
    }

    #[test]
    fn expressions_tables_and_piecewise() {
        let calcs = Calculations {
            variables: vec![var("y", "2*x + t(x, z)"), var("w", "if(x > 1, 10, -10) + max(x, 3)^2")],
            tables: vec![Table {
                name: "t".into(),
                breakpoints: vec![vec![0.0, 1.0, 2.0], vec![0.0, 10.0]],
                extrapolate: vec![Extrapolate::Neither, Extrapolate::Both],
                values: vec![0.0, 1.0, 10.0, 11.0, 20.0, 21.0],
                loc: Loc::default(),
            }],
        };
        let y = run(&calcs, &[("x", 1.5), ("z", 5.0)], "y").unwrap();
        assert!((y - (3.0 + 15.5)).abs() < 1e-12, "{y}");
        // Held beyond x's ends, extrapolated in z.
        let y = run(&calcs, &[("x", 3.0), ("z", 20.0)], "y").unwrap();
        assert!((y - (6.0 + 22.0)).abs() < 1e-12, "{y}");
        assert_eq!(run(&calcs, &[("x", 2.0)], "w").unwrap(), 19.0);
        assert_eq!(run(&calcs, &[("x", 0.0)], "w").unwrap(), -1.0);
    }

    #[test]
    fn cycles_and_unknown_names_are_reported_together() {
        let calcs = Calculations {
            variables: vec![var("a", "b + 1"), var("b", "a * 2"), var("c", "alpah + 1")],
            tables: vec![],
        };
        let mut bind = Bindings::default();
        bind.inputs.insert("alpha".into(), 0);
        let p = check_all(&calcs, &bind, 1);
        let text = p.to_string();
        assert!(text.contains("circular calculation: a → b → a"), "{text}");
        assert!(
            text.contains("unknown variable `alpah` (did you mean `alpha`?)"),
            "{text}"
        );
    }
}
