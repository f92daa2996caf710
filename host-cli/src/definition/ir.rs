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
#[derive(Clone, Debug, PartialEq)]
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

impl Expr {
    /// `a op b`.
    pub fn bin(op: Binary, a: Expr, b: Expr) -> Expr {
        Expr::Bin(op, Box::new(a), Box::new(b))
    }
    /// `f(a)`.
    pub fn un(op: Unary, a: Expr) -> Expr {
        Expr::Un(op, Box::new(a))
    }
    /// The names of the variables and tables it reads, with where.
    pub fn references<'a>(&'a self, out: &mut Vec<(&'a str, &'a Loc, bool)>) {
        match self {
            Expr::Num(_) => {}
            Expr::Var(n, l) => out.push((n, l, false)),
            Expr::Un(_, a) => a.references(out),
            Expr::Bin(_, a, b) => {
                a.references(out);
                b.references(out);
            }
            Expr::Piecewise(p, o) => {
                for (v, c) in p {
                    v.references(out);
                    c.references(out);
                }
                o.references(out);
            }
            Expr::Table(n, args, l) => {
                out.push((n, l, true));
                for a in args {
                    a.references(out);
                }
            }
        }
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
}
