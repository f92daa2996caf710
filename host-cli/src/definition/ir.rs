//! What an aircraft definition says, whichever file it came from: named variables defined by
//! expressions and tables, with the place in the file where each was written. The native
//! (TOML) and DAVE-ML readers produce it; [`super::compile`] turns it into the core's
//! programs.

use std::fmt;
use std::sync::Arc;

pub use dasmat_core::calc::Extrapolate;

/// A place in a definition file: path, line and column (1-based).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Loc {
    /// The file, as the user named it.
    pub file: Arc<str>,
    /// Line (1-based; 0 when unknown).
    pub line: u32,
    /// Column (1-based; 0 when unknown).
    pub col: u32,
}

impl Loc {
    /// A place in `file`.
    pub fn new(file: &Arc<str>, line: u32, col: u32) -> Self {
        Self {
            file: file.clone(),
            line,
            col,
        }
    }
    /// The place `offset` bytes into `text` (line and column counted in characters).
    pub fn at_offset(file: &Arc<str>, text: &str, offset: usize) -> Self {
        let before = text.get(..offset.min(text.len())).unwrap_or("");
        let line = before.matches('\n').count() as u32 + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) as u32 + 1;
        Self::new(file, line, col)
    }
}

/// A text's line starts and character counts, to turn byte offsets into line and column in
/// time that grows neither with the text nor with the line (a file may be one long line:
/// counting from its start for every place would take quadratic time).
pub struct LineIndex {
    /// Byte offset of each line's start.
    starts: Vec<usize>,
    /// Characters before each block of [`LineIndex::BLOCK`] bytes.
    chars: Vec<usize>,
}

impl LineIndex {
    const BLOCK: usize = 64;

    /// The index of `text`.
    pub fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let mut chars = Vec::with_capacity(text.len() / Self::BLOCK + 1);
        let mut n = 0;
        for block in text.as_bytes().chunks(Self::BLOCK) {
            chars.push(n);
            n += block.iter().filter(|&&b| !is_continuation(b)).count();
        }
        chars.push(n);
        Self { starts, chars }
    }
    /// Characters of `text` (the indexed text) before byte `offset`.
    fn chars_before(&self, text: &str, offset: usize) -> usize {
        let block = offset / Self::BLOCK;
        let rest = text.as_bytes().get(block * Self::BLOCK..offset).unwrap_or(&[]);
        self.chars.get(block).copied().unwrap_or(0) + rest.iter().filter(|&&b| !is_continuation(b)).count()
    }
    /// (line, column) of byte `offset` of `text` (the indexed text), 1-based, the column in
    /// characters.
    pub fn pos(&self, text: &str, offset: usize) -> (u32, u32) {
        let offset = offset.min(text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1);
        let start = self.starts[line - 1];
        let col = self.chars_before(text, offset) - self.chars_before(text, start);
        (line as u32, col as u32 + 1)
    }
}

/// A byte that continues a UTF-8 character (10xxxxxx).
fn is_continuation(b: u8) -> bool {
    b & 0xc0 == 0x80
}

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.file)
        } else {
            write!(f, "{}:{}:{}", self.file, self.line, self.col)
        }
    }
}

/// One problem found in a definition, with where it is and what is expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Where.
    pub loc: Loc,
    /// What is wrong and what to do.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

/// Every problem found; a definition with any is refused whole.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Problems(pub Vec<Problem>);

impl Problems {
    /// Adds a problem.
    pub fn push(&mut self, loc: &Loc, message: impl Into<String>) {
        self.0.push(Problem {
            loc: loc.clone(),
            message: message.into(),
        });
    }
    /// Removes repeated problems (the same place and message), keeping the first of each.
    pub fn dedup(&mut self) {
        let mut seen = std::collections::HashSet::new();
        // The same problem found by two compilations may carry different name suggestions.
        self.0.retain(|p| {
            let base = p.message.split(" (did you mean").next().unwrap_or(&p.message);
            seen.insert((p.loc.to_string(), base.to_string()))
        });
    }
    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    /// `Err(self)` when there are problems.
    pub fn into_result<T>(self, value: T) -> Result<T, Problems> {
        if self.0.is_empty() {
            Ok(value)
        } else {
            Err(self)
        }
    }
}

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.0.len();
        writeln!(
            f,
            "{n} problem{} in the aircraft definition:",
            if n == 1 { "" } else { "s" }
        )?;
        for p in &self.0 {
            writeln!(f, "  {p}")?;
        }
        Ok(())
    }
}

/// A one-argument function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unary {
    /// −x.
    Neg,
    /// |x|.
    Abs,
    /// √x.
    Sqrt,
    /// sin x.
    Sin,
    /// cos x.
    Cos,
    /// tan x.
    Tan,
    /// asin x.
    Asin,
    /// acos x.
    Acos,
    /// atan x.
    Atan,
    /// eˣ.
    Exp,
    /// ln x.
    Ln,
    /// log₁₀ x.
    Log10,
    /// ⌊x⌋.
    Floor,
    /// ⌈x⌉.
    Ceil,
    /// Logical not.
    Not,
}

/// A two-argument function or operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binary {
    /// a + b.
    Add,
    /// a − b.
    Sub,
    /// a · b.
    Mul,
    /// a / b.
    Div,
    /// aᵇ.
    Pow,
    /// atan2(a, b).
    Atan2,
    /// min(a, b).
    Min,
    /// max(a, b).
    Max,
    /// Remainder.
    Rem,
    /// a < b.
    Lt,
    /// a ≤ b.
    Le,
    /// a > b.
    Gt,
    /// a ≥ b.
    Ge,
    /// a = b.
    Eq,
    /// a ≠ b.
    Ne,
    /// a ∧ b.
    And,
    /// a ∨ b.
    Or,
}

/// An expression.
///
/// Long sums and chains make deep trees (`a + b + c + …` is as deep as it has terms): every
/// walk of one, dropping, cloning, comparing and printing included, uses a stack on the heap
/// instead of recursion, so that no input can exhaust the thread's stack.
pub enum Expr {
    /// A number.
    Num(f64),
    /// A variable, by name, where it is used.
    Var(String, Loc),
    /// f(x).
    Un(Unary, Box<Expr>),
    /// f(a, b).
    Bin(Binary, Box<Expr>, Box<Expr>),
    /// Pieces (value, condition), the first whose condition holds, else `otherwise`
    /// (MathML `piecewise`).
    Piecewise(Vec<(Expr, Expr)>, Box<Expr>),
    /// A table lookup: the table's name and its arguments, one per dimension.
    Table(String, Vec<Expr>, Loc),
}

/// The children of an expression, in order: the operand of [`Expr::Un`], both of
/// [`Expr::Bin`], value and condition of each piece then `otherwise` of [`Expr::Piecewise`],
/// the arguments of [`Expr::Table`].
pub struct Children<'e> {
    of: &'e Expr,
    next: usize,
}

impl<'e> Iterator for Children<'e> {
    type Item = &'e Expr;
    fn next(&mut self) -> Option<&'e Expr> {
        let i = self.next;
        self.next += 1;
        match self.of {
            Expr::Num(_) | Expr::Var(..) => None,
            Expr::Un(_, a) => (i == 0).then_some(&**a),
            Expr::Bin(_, a, b) => match i {
                0 => Some(a),
                1 => Some(b),
                _ => None,
            },
            Expr::Piecewise(p, o) => match p.get(i / 2) {
                Some((v, _)) if i % 2 == 0 => Some(v),
                Some((_, c)) => Some(c),
                None => (i == 2 * p.len()).then_some(&**o),
            },
            Expr::Table(_, args, _) => args.get(i),
        }
    }
}

impl Expr {
    /// `a op b`.
    pub fn bin(op: Binary, a: Expr, b: Expr) -> Expr {
        Expr::Bin(op, Box::new(a), Box::new(b))
    }
    /// `f(a)`.
    pub fn un(op: Unary, a: Expr) -> Expr {
        Expr::Un(op, Box::new(a))
    }
    /// Its children, in order (see [`Children`]).
    pub fn children(&self) -> Children<'_> {
        Children { of: self, next: 0 }
    }
    /// How many children it has.
    fn child_count(&self) -> usize {
        match self {
            Expr::Num(_) | Expr::Var(..) => 0,
            Expr::Un(..) => 1,
            Expr::Bin(..) => 2,
            Expr::Piecewise(p, _) => 2 * p.len() + 1,
            Expr::Table(_, args, _) => args.len(),
        }
    }
    /// Folds the tree from its leaves up, without recursion: `f(node, the results of its
    /// children in order)`.
    pub fn fold<R>(&self, mut f: impl FnMut(&Expr, std::vec::Drain<'_, R>) -> R) -> R {
        // The root's children's subtrees, each folded with a stack; their results are then
        // exactly what is left for the root.
        let mut todo: Vec<(&Expr, bool)> = self.children().map(|c| (c, false)).collect();
        todo.reverse();
        let mut done: Vec<R> = Vec::new();
        while let Some((e, children_done)) = todo.pop() {
            if children_done || e.child_count() == 0 {
                let from = done.len().saturating_sub(e.child_count());
                let r = f(e, done.drain(from..));
                done.push(r);
            } else {
                todo.push((e, true));
                let at = todo.len();
                todo.extend(e.children().map(|c| (c, false)));
                todo[at..].reverse();
            }
        }
        f(self, done.drain(..))
    }
    /// The same tree with every variable and table name `n` replaced by `rename(n)`.
    pub fn renamed(&self, rename: &dyn Fn(&str) -> String) -> Expr {
        self.fold(|e, kids| e.rebuilt(kids, rename))
    }
    /// `self`'s node over the children `kids` (in the order of [`Expr::children`]), its
    /// names passed through `rename`.
    fn rebuilt(&self, mut kids: std::vec::Drain<'_, Expr>, rename: &dyn Fn(&str) -> String) -> Expr {
        let mut next = || kids.next().unwrap_or(Expr::Num(0.0));
        match self {
            Expr::Num(v) => Expr::Num(*v),
            Expr::Var(n, l) => Expr::Var(rename(n), l.clone()),
            Expr::Un(op, _) => Expr::un(*op, next()),
            Expr::Bin(op, _, _) => {
                let a = next();
                Expr::bin(*op, a, next())
            }
            Expr::Piecewise(p, _) => {
                let pieces = (0..p.len())
                    .map(|_| {
                        let v = next();
                        (v, next())
                    })
                    .collect();
                Expr::Piecewise(pieces, Box::new(next()))
            }
            Expr::Table(n, args, l) => Expr::Table(rename(n), (0..args.len()).map(|_| next()).collect(), l.clone()),
        }
    }
    /// The names of the variables and tables it reads, with where, in the order they are
    /// written.
    pub fn references<'a>(&'a self, out: &mut Vec<(&'a str, &'a Loc, bool)>) {
        let mut todo = vec![self];
        while let Some(e) = todo.pop() {
            match e {
                Expr::Var(n, l) => out.push((n, l, false)),
                Expr::Table(n, _, l) => out.push((n, l, true)),
                _ => {}
            }
            let at = todo.len();
            todo.extend(e.children());
            todo[at..].reverse();
        }
    }
}

impl Clone for Expr {
    fn clone(&self) -> Expr {
        self.fold(|e, kids| e.rebuilt(kids, &|n| n.to_string()))
    }
}

impl Drop for Expr {
    fn drop(&mut self) {
        // The children that have children of their own are moved to a list and dropped from
        // there one at a time (each leaving its own children on the list), so that dropping
        // a deep tree never recurses more than one level.
        fn take(e: &mut Expr, out: &mut Vec<Expr>) {
            let mut keep = |c: &mut Expr| {
                if c.child_count() > 0 {
                    out.push(std::mem::replace(c, Expr::Num(0.0)));
                }
            };
            match e {
                Expr::Num(_) | Expr::Var(..) => {}
                Expr::Un(_, a) => keep(a),
                Expr::Bin(_, a, b) => {
                    keep(a);
                    keep(b);
                }
                Expr::Piecewise(p, o) => {
                    for (v, c) in p.iter_mut() {
                        keep(v);
                        keep(c);
                    }
                    keep(o);
                }
                Expr::Table(_, args, _) => args.iter_mut().for_each(keep),
            }
        }
        if self.child_count() == 0 {
            return;
        }
        let mut list = Vec::new();
        take(self, &mut list);
        while let Some(mut e) = list.pop() {
            take(&mut e, &mut list);
        }
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        let mut todo = vec![(self, other)];
        while let Some((a, b)) = todo.pop() {
            let same_node = match (a, b) {
                (Expr::Num(x), Expr::Num(y)) => x == y,
                (Expr::Var(n, l), Expr::Var(m, k)) => n == m && l == k,
                (Expr::Un(f, _), Expr::Un(g, _)) => f == g,
                (Expr::Bin(f, ..), Expr::Bin(g, ..)) => f == g,
                (Expr::Piecewise(p, _), Expr::Piecewise(q, _)) => p.len() == q.len(),
                (Expr::Table(n, x, l), Expr::Table(m, y, k)) => n == m && l == k && x.len() == y.len(),
                _ => false,
            };
            if !same_node {
                return false;
            }
            todo.extend(a.children().zip(b.children()));
        }
        true
    }
}

impl fmt::Debug for Expr {
    /// As `#[derive(Debug)]` writes it (on one line, whatever the flags), without recursion.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        enum Part<'e> {
            Expr(&'e Expr),
            Text(&'static str),
            Loc(&'e Loc),
        }
        let mut todo = vec![Part::Expr(self)];
        while let Some(p) = todo.pop() {
            let e = match p {
                Part::Text(t) => {
                    f.write_str(t)?;
                    continue;
                }
                Part::Loc(l) => {
                    write!(f, "], {l:?})")?;
                    continue;
                }
                Part::Expr(e) => e,
            };
            match e {
                Expr::Num(v) => write!(f, "Num({v:?})")?,
                Expr::Var(n, l) => write!(f, "Var({n:?}, {l:?})")?,
                Expr::Un(op, a) => {
                    write!(f, "Un({op:?}, ")?;
                    todo.extend([Part::Text(")"), Part::Expr(a)]);
                }
                Expr::Bin(op, a, b) => {
                    write!(f, "Bin({op:?}, ")?;
                    todo.extend([Part::Text(")"), Part::Expr(b), Part::Text(", "), Part::Expr(a)]);
                }
                Expr::Piecewise(pieces, o) => {
                    f.write_str("Piecewise([")?;
                    todo.extend([Part::Text(")"), Part::Expr(o), Part::Text("], ")]);
                    for (i, (v, c)) in pieces.iter().enumerate().rev() {
                        todo.extend([Part::Text(")"), Part::Expr(c), Part::Text(", "), Part::Expr(v)]);
                        todo.push(Part::Text(if i == 0 { "(" } else { ", (" }));
                    }
                }
                Expr::Table(n, args, l) => {
                    write!(f, "Table({n:?}, [")?;
                    // The location after the arguments.
                    todo.push(Part::Loc(l));
                    for (i, a) in args.iter().enumerate().rev() {
                        todo.push(Part::Expr(a));
                        if i > 0 {
                            todo.push(Part::Text(", "));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// A gridded table: breakpoints per dimension and values in row-major order (last dimension
/// fastest).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Its name (what expressions call it by).
    pub name: String,
    /// Breakpoints, per dimension.
    pub breakpoints: Vec<Vec<f64>>,
    /// Extrapolation rule, per dimension.
    pub extrapolate: Vec<Extrapolate>,
    /// Values, Π nₖ of them.
    pub values: Vec<f64>,
    /// Where it is defined.
    pub loc: Loc,
}

/// A named variable: an expression of inputs, constants, other variables and tables.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name.
    pub name: String,
    /// Definition.
    pub expr: Expr,
    /// Unit as written (informational), if any.
    pub unit: Option<String>,
    /// Where it is defined.
    pub loc: Loc,
}

/// The calculations of a definition: variables and tables. Names are unique across both.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Calculations {
    /// Variables, in any order (compilation sorts them by dependency).
    pub variables: Vec<Variable>,
    /// Tables.
    pub tables: Vec<Table>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_index_gives_the_places_counting_gives() {
        // Lines longer than a block, characters of 1 to 4 bytes across block boundaries.
        let text = format!("{}\nα{}β\n\n{}", "x".repeat(100), "é😀".repeat(40), "∂".repeat(70));
        let file: Arc<str> = Arc::from("t");
        let index = LineIndex::new(&text);
        for offset in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
            let l = Loc::at_offset(&file, &text, offset);
            assert_eq!(index.pos(&text, offset), (l.line, l.col), "at byte {offset}");
        }
    }

    #[test]
    fn expressions_compare_clone_and_print_as_derived() {
        let file: Arc<str> = Arc::from("t");
        let x = Expr::Var("x".into(), Loc::new(&file, 1, 2));
        let e = Expr::Piecewise(
            vec![(
                Expr::un(Unary::Neg, x.clone()),
                Expr::bin(Binary::Lt, x.clone(), Expr::Num(1.0)),
            )],
            Box::new(Expr::Table("t".into(), vec![x.clone(), Expr::Num(2.5)], Loc::default())),
        );
        assert_eq!(
            format!("{e:?}"),
            "Piecewise([(Un(Neg, Var(\"x\", Loc { file: \"t\", line: 1, col: 2 })), Bin(Lt, Var(\"x\", \
             Loc { file: \"t\", line: 1, col: 2 }), Num(1.0)))], Table(\"t\", [Var(\"x\", Loc { file: \
             \"t\", line: 1, col: 2 }), Num(2.5)], Loc { file: \"\", line: 0, col: 0 }))"
        );
        assert_eq!(e.clone(), e);
        assert_ne!(e.renamed(&|n| format!("{n}2")), e);
        let mut refs = vec![];
        e.references(&mut refs);
        let names: Vec<&str> = refs.iter().map(|r| r.0).collect();
        assert_eq!(names, ["x", "x", "t", "x"]);
        // A sum as deep as it is long is cloned, compared, printed and dropped in a small stack.
        std::thread::Builder::new()
            .stack_size(64 << 10)
            .spawn(|| {
                let mut sum = Expr::Num(0.0);
                for i in 0..200_000 {
                    sum = Expr::bin(Binary::Add, sum, Expr::Num(i as f64));
                }
                let copy = sum.clone();
                assert!(copy == sum);
                assert!(format!("{copy:?}").len() > 200_000);
            })
            .expect("a thread")
            .join()
            .expect("no overflow");
    }
}
