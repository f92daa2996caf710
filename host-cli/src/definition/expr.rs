//! Infix expressions as the native format writes them:
//! `0.7355*(-326.5 + 0.00412*(pz + 7.4)*(n + 2010))`, `if(alpha > 0.2, a, b)`, `cx_table(alpha, de)`.
//!
//! Precedence, loosest first: `||`, `&&`, comparisons (`< <= > >= == !=`), `+ -`, `* / %`,
//! unary `- !`, `^` (right-associative, so `-x^2` is −(x²)). Functions: `abs sqrt sin cos tan
//! asin acos atan exp ln log10 floor ceil` (one argument), `atan2 min max` (two), `if(c, a, b)`;
//! any other name followed by `(` calls a table of that name.

use super::ir::{Binary, Expr, Loc, Unary};
use std::sync::Arc;

/// A parse error: byte offset into the expression and message.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// Byte offset in the expression text.
    pub offset: usize,
    /// What was expected.
    pub message: String,
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Op(&'static str),
}

fn lex(s: &str) -> Result<Vec<(Tok, usize)>, ParseError> {
    let b = s.as_bytes();
    let mut out = vec![];
    let mut i = 0;
    const OPS: [&str; 18] = [
        "<=", ">=", "==", "!=", "&&", "||", "+", "-", "*", "/", "^", "%", "(", ")", ",", "<", ">", "!",
    ];
    while i < b.len() {
        let c = b[i] as char;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        if c.is_ascii_digit() || (c == '.' && b.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text = &s[start..i];
            let v: f64 = text.parse().map_err(|_| ParseError {
                offset: start,
                message: format!("`{text}` is not a number"),
            })?;
            out.push((Tok::Num(v), start));
            continue;
        }
        if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                i += 1;
            }
            out.push((Tok::Ident(s[start..i].to_string()), start));
            continue;
        }
        match OPS.iter().find(|op| s[i..].starts_with(**op)) {
            Some(op) => {
                out.push((Tok::Op(op), i));
                i += op.len();
            }
            None => {
                return Err(ParseError {
                    offset: i,
                    message: format!("unexpected character `{}`", s[i..].chars().next().unwrap_or(' ')),
                })
            }
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    end: usize,
    file: &'a Arc<str>,
    /// Where the expression text starts in its file (line, column of its first character).
    origin: (u32, u32),
    depth: usize,
}

/// Deepest nesting accepted (keeps hostile input from exhausting the stack). Chains of
/// left-associative operators (`a + b + c …`, any length) do not nest: they are read in a loop.
pub const MAX_DEPTH: usize = 64;

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }
    fn offset(&self) -> usize {
        self.toks.get(self.pos).map_or(self.end, |t| t.1)
    }
    fn err<T>(&self, message: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError {
            offset: self.offset(),
            message: message.into(),
        })
    }
    fn eat(&mut self, op: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Op(o)) if *o == op) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn loc(&self, offset: usize) -> Loc {
        Loc::new(self.file, self.origin.0, self.origin.1 + offset as u32)
    }
    fn binary_level(&mut self, level: usize) -> Result<Expr, ParseError> {
        const LEVELS: [&[(&str, Binary)]; 5] = [
            &[("||", Binary::Or)],
            &[("&&", Binary::And)],
            &[
                ("<=", Binary::Le),
                (">=", Binary::Ge),
                ("==", Binary::Eq),
                ("!=", Binary::Ne),
                ("<", Binary::Lt),
                (">", Binary::Gt),
            ],
            &[("+", Binary::Add), ("-", Binary::Sub)],
            &[("*", Binary::Mul), ("/", Binary::Div), ("%", Binary::Rem)],
        ];
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary_level(level + 1)?;
        'outer: loop {
            for (op, b) in LEVELS[level] {
                if matches!(self.peek(), Some(Tok::Op(o)) if o == op) {
                    self.pos += 1;
                    let rhs = self.binary_level(level + 1)?;
                    lhs = Expr::bin(*b, lhs, rhs);
                    continue 'outer;
                }
            }
            return Ok(lhs);
        }
    }
    /// `f` one level deeper: parentheses, arguments, unary operators and exponents nest (the
    /// parser recurses for each), at most [`MAX_DEPTH`] levels.
    fn nested<T>(&mut self, f: impl FnOnce(&mut Self) -> Result<T, ParseError>) -> Result<T, ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.err(format!(
                "expression nested deeper than {MAX_DEPTH} levels (parentheses, function calls, \
                 unary operators and powers count): split it into variables"
            ));
        }
        let r = f(self);
        self.depth -= 1;
        r
    }
    fn expr(&mut self) -> Result<Expr, ParseError> {
        self.nested(|p| p.binary_level(0))
    }
    fn unary(&mut self) -> Result<Expr, ParseError> {
        if self.eat("-") {
            let e = self.nested(Self::unary)?;
            // A negative literal stays a literal (so `-326.5` is the constant −326.5).
            return Ok(match e {
                Expr::Num(v) => Expr::Num(-v),
                e => Expr::un(Unary::Neg, e),
            });
        }
        if self.eat("!") {
            let e = self.nested(Self::unary)?;
            return Ok(Expr::un(Unary::Not, e));
        }
        let base = self.primary()?;
        if self.eat("^") {
            let exp = self.nested(Self::unary)?;
            return Ok(Expr::bin(Binary::Pow, base, exp));
        }
        Ok(base)
    }
    fn args(&mut self) -> Result<Vec<Expr>, ParseError> {
        let mut args = vec![];
        if self.eat(")") {
            return Ok(args);
        }
        loop {
            args.push(self.expr()?);
            if self.eat(")") {
                return Ok(args);
            }
            if !self.eat(",") {
                return self.err("expected `,` or `)` in the argument list");
            }
        }
    }
    fn primary(&mut self) -> Result<Expr, ParseError> {
        let at = self.offset();
        match self.toks.get(self.pos).map(|t| t.0.clone()) {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok(Expr::Num(v))
            }
            Some(Tok::Op("(")) => {
                self.pos += 1;
                let e = self.expr()?;
                if !self.eat(")") {
                    return self.err("expected `)`");
                }
                Ok(e)
            }
            Some(Tok::Ident(name)) => {
                self.pos += 1;
                if !self.eat("(") {
                    return Ok(Expr::Var(name, self.loc(at)));
                }
                let args = self.args()?;
                let unary = match name.as_str() {
                    "abs" => Some(Unary::Abs),
                    "sqrt" => Some(Unary::Sqrt),
                    "sin" => Some(Unary::Sin),
                    "cos" => Some(Unary::Cos),
                    "tan" => Some(Unary::Tan),
                    "asin" => Some(Unary::Asin),
                    "acos" => Some(Unary::Acos),
                    "atan" => Some(Unary::Atan),
                    "exp" => Some(Unary::Exp),
                    "ln" => Some(Unary::Ln),
                    "log10" => Some(Unary::Log10),
                    "floor" => Some(Unary::Floor),
                    "ceil" => Some(Unary::Ceil),
                    _ => None,
                };
                let binary = match name.as_str() {
                    "atan2" => Some(Binary::Atan2),
                    "min" => Some(Binary::Min),
                    "max" => Some(Binary::Max),
                    _ => None,
                };
                let count = |n: usize| -> Result<(), ParseError> {
                    if args.len() == n {
                        Ok(())
                    } else {
                        Err(ParseError {
                            offset: at,
                            message: format!("`{name}` takes {n} argument(s), got {}", args.len()),
                        })
                    }
                };
                if let Some(u) = unary {
                    count(1)?;
                    let a = args.into_iter().next().unwrap_or(Expr::Num(0.0));
                    return Ok(Expr::un(u, a));
                }
                if let Some(b) = binary {
                    count(2)?;
                    let mut it = args.into_iter();
                    let (a, c) = (it.next().unwrap_or(Expr::Num(0.0)), it.next().unwrap_or(Expr::Num(0.0)));
                    return Ok(Expr::bin(b, a, c));
                }
                if name == "if" {
                    count(3)?;
                    let mut it = args.into_iter();
                    let c = it.next().unwrap_or(Expr::Num(0.0));
                    let a = it.next().unwrap_or(Expr::Num(0.0));
                    let b = it.next().unwrap_or(Expr::Num(0.0));
                    return Ok(Expr::Piecewise(vec![(a, c)], Box::new(b)));
                }
                Ok(Expr::Table(name, args, self.loc(at)))
            }
            Some(Tok::Op(o)) => self.err(format!("expected a number, a name or `(`, found `{o}`")),
            None => self.err("expected a number, a name or `(`, found the end of the expression"),
        }
    }
}

/// Parses `text`; names are located as if the text started at `origin` (line, column) of
/// `file`.
pub fn parse(text: &str, file: &Arc<str>, origin: (u32, u32)) -> Result<Expr, ParseError> {
    let toks = lex(text)?;
    let mut p = Parser {
        toks,
        pos: 0,
        end: text.len(),
        file,
        origin,
        depth: 0,
    };
    let e = p.expr()?;
    if p.pos != p.toks.len() {
        return p.err("unexpected text after the expression");
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Expr {
        parse(s, &Arc::from("t"), (1, 1)).unwrap()
    }

    #[test]
    fn precedence_and_associativity() {
        let v = |n: &str, c: u32| Expr::Var(n.into(), Loc::new(&Arc::from("t"), 1, c));
        assert_eq!(
            p("-x^2"),
            Expr::un(Unary::Neg, Expr::bin(Binary::Pow, v("x", 2), Expr::Num(2.0)))
        );
        assert_eq!(
            p("a-b-c"),
            Expr::bin(Binary::Sub, Expr::bin(Binary::Sub, v("a", 1), v("b", 3)), v("c", 5))
        );
        assert_eq!(
            p("2^3^2"),
            Expr::bin(
                Binary::Pow,
                Expr::Num(2.0),
                Expr::bin(Binary::Pow, Expr::Num(3.0), Expr::Num(2.0))
            )
        );
        assert_eq!(p("-326.5"), Expr::Num(-326.5));
        assert_eq!(p("1e-3"), Expr::Num(1e-3));
        assert!(matches!(&p("t(a, b)"), Expr::Table(n, a, _) if n == "t" && a.len() == 2));
    }

    #[test]
    fn errors_say_where() {
        let e = parse("1 + * 2", &Arc::from("t"), (1, 1)).unwrap_err();
        assert_eq!(e.offset, 4);
        assert!(parse("sin(1, 2)", &Arc::from("t"), (1, 1)).is_err());
        assert!(parse("(1 + 2", &Arc::from("t"), (1, 1)).is_err());
        assert!(parse("1 $ 2", &Arc::from("t"), (1, 1)).is_err());
        let deep = format!("{}1{}", "(".repeat(5000), ")".repeat(5000));
        assert!(parse(&deep, &Arc::from("t"), (1, 1)).is_err());
    }
}
