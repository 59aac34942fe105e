//! Formulas of function terms (fuzzylite `Function`) → [`MathExpr`] in `x`, and back to text.
//!
//! Operators `+ - * / % ^` (also `**`), unary `-`/`+`, parentheses, calls, the constants `pi`
//! and `e` and the variable `x`. Functions are fuzzylite's: those of `MathFn`, plus `fabs`,
//! `fmod`, `cosh`, `sinh`, `tanh`, `log1p`, `expm1`, `acosh`, `asinh`, `atanh`, rewritten into
//! them. A name that is neither (another engine variable, say) is an error: fzb's function
//! terms see only `x`. Nesting is limited so no input can overflow the stack.

use std::ops::Range;

use crate::math::{BinOp, Leaf, MathExpr, MathFn};

const MAX_DEPTH: usize = 64;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
    Pow,
    Open,
    Close,
    Comma,
}

/// An error and the byte range (absolute) it concerns.
pub(super) type ExprError = (String, Range<usize>);

fn lex(text: &str, base: usize) -> Result<Vec<(Tok, Range<usize>)>, ExprError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i] as char;
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let tok = if c.is_ascii_digit() || c == '.' {
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            match text[start..i].parse::<f64>() {
                Ok(x) => Tok::Num(x),
                Err(_) => {
                    return Err((format!("`{}` is not a number", &text[start..i]), base + start..base + i));
                }
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            Tok::Name(text[start..i].to_string())
        } else {
            i += 1;
            match c {
                '*' if i < bytes.len() && bytes[i] == b'*' => {
                    i += 1;
                    Tok::Pow
                }
                '^' => Tok::Pow,
                '+' | '-' | '*' | '/' | '%' => Tok::Op(c),
                '(' => Tok::Open,
                ')' => Tok::Close,
                ',' => Tok::Comma,
                _ => {
                    let end = text[start..].chars().next().map_or(start + 1, |ch| start + ch.len_utf8());
                    return Err((
                        format!("unexpected `{}` in a formula", &text[start..end]),
                        base + start..base + end,
                    ));
                }
            }
        };
        out.push((tok, base + start..base + i));
    }
    Ok(out)
}

struct Parser<'v> {
    toks: Vec<(Tok, Range<usize>)>,
    pos: usize,
    end: usize,
    depth: usize,
    case_insensitive: bool,
    /// Names a formula may read besides `x`: `Leaf::Var(i)` is `variables[i]`.
    variables: &'v [String],
}

/// Parses a formula starting at byte `base` of its file. `case_insensitive` for FCL (jFuzzyLogic
/// writes `SIN`, `EXP`).
/// The formula may also read `variables` (the terms of Takagi-Sugeno outputs: `Leaf::Var(i)` is
/// `variables[i]`, the engine's inputs then its outputs); with none it reads only `x`.
pub(super) fn parse_reading(
    text: &str,
    base: usize,
    case_insensitive: bool,
    variables: &[String],
) -> Result<MathExpr, ExprError> {
    let toks = lex(text, base)?;
    if toks.is_empty() {
        return Err(("expected a formula".into(), base..base + text.len()));
    }
    let mut p = Parser { toks, pos: 0, end: base + text.len(), depth: 0, case_insensitive, variables };
    let e = p.sum()?;
    match p.toks.get(p.pos) {
        None => Ok(e),
        Some((_, r)) => Err(("expected an operator or the end of the formula".into(), r.clone())),
    }
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }

    fn here(&self) -> Range<usize> {
        self.toks.get(self.pos).map_or(self.end..self.end, |t| t.1.clone())
    }

    fn enter(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(("formula nested too deeply".into(), self.here()));
        }
        Ok(())
    }

    fn sum(&mut self) -> Result<MathExpr, ExprError> {
        self.enter()?;
        let mut e = self.product()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            self.pos += 1;
            let r = self.product()?;
            let op = if c == '+' { BinOp::Add } else { BinOp::Sub };
            e = MathExpr::Binary(op, Box::new(e), Box::new(r));
        }
        self.depth -= 1;
        Ok(e)
    }

    fn product(&mut self) -> Result<MathExpr, ExprError> {
        let mut e = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/' | '%'))) = self.peek().cloned() {
            self.pos += 1;
            let r = self.unary()?;
            let op = match c {
                '*' => BinOp::Mul,
                '/' => BinOp::Div,
                _ => BinOp::Rem,
            };
            e = MathExpr::Binary(op, Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    /// Unary minus binds like `^` (right to left), so `-x^2` is `-(x^2)`.
    fn unary(&mut self) -> Result<MathExpr, ExprError> {
        self.enter()?;
        let e = match self.peek() {
            Some(Tok::Op('-')) => {
                self.pos += 1;
                MathExpr::Neg(Box::new(self.unary()?))
            }
            Some(Tok::Op('+')) => {
                self.pos += 1;
                self.unary()?
            }
            _ => {
                let base = self.atom()?;
                if self.peek() == Some(&Tok::Pow) {
                    self.pos += 1;
                    let exp = self.unary()?;
                    MathExpr::Binary(BinOp::Pow, Box::new(base), Box::new(exp))
                } else {
                    base
                }
            }
        };
        self.depth -= 1;
        Ok(e)
    }

    fn atom(&mut self) -> Result<MathExpr, ExprError> {
        let (tok, range) = match self.toks.get(self.pos) {
            Some(t) => t.clone(),
            None => return Err(("expected a number, `x` or `(`".into(), self.end..self.end)),
        };
        self.pos += 1;
        match tok {
            Tok::Num(x) => Ok(MathExpr::Const(x)),
            Tok::Open => {
                let e = self.sum()?;
                self.expect_close()?;
                Ok(e)
            }
            Tok::Name(name) => {
                let lower = if self.case_insensitive { name.to_lowercase() } else { name.clone() };
                if self.peek() == Some(&Tok::Open) {
                    self.pos += 1;
                    let mut args = Vec::new();
                    if self.peek() != Some(&Tok::Close) {
                        loop {
                            args.push(self.sum()?);
                            if self.peek() == Some(&Tok::Comma) {
                                self.pos += 1;
                            } else {
                                break;
                            }
                        }
                    }
                    self.expect_close()?;
                    return call(&lower, args).map_err(|m| (m, range));
                }
                match lower.as_str() {
                    "x" => Ok(MathExpr::Leaf(Leaf::X)),
                    "pi" => Ok(MathExpr::Const(std::f64::consts::PI)),
                    "e" => Ok(MathExpr::Const(std::f64::consts::E)),
                    _ => match self.variables.iter().position(|v| *v == name) {
                        Some(i) => Ok(MathExpr::Leaf(Leaf::Var(i as u32))),
                        None if self.variables.is_empty() => {
                            Err((format!("`{name}` is not `x`: function terms in fzb read only `x`"), range))
                        }
                        None => Err((format!("`{name}` is not `x` nor a variable of the engine"), range)),
                    },
                }
            }
            _ => Err(("expected a number, `x` or `(`".into(), range)),
        }
    }

    fn expect_close(&mut self) -> Result<(), ExprError> {
        if self.peek() == Some(&Tok::Close) {
            self.pos += 1;
            Ok(())
        } else {
            Err(("expected `)`".into(), self.here()))
        }
    }
}

fn c(x: f64) -> MathExpr {
    MathExpr::Const(x)
}

fn bin(op: BinOp, a: MathExpr, b: MathExpr) -> MathExpr {
    MathExpr::Binary(op, Box::new(a), Box::new(b))
}

fn f1(f: MathFn, a: MathExpr) -> MathExpr {
    MathExpr::Call(f, vec![a])
}

/// Builds a call's replacement from its arguments.
type Rewrite = fn(Vec<MathExpr>) -> MathExpr;

/// A call, with fuzzylite's extra functions rewritten into `MathFn`s.
fn call(name: &str, mut args: Vec<MathExpr>) -> Result<MathExpr, String> {
    let arity = |n: usize, args: &[MathExpr]| {
        if args.len() == n {
            Ok(())
        } else {
            Err(format!("`{name}` takes {n} argument{}, found {}", if n == 1 { "" } else { "s" }, args.len()))
        }
    };
    let extra: Option<(usize, Rewrite)> = match name {
        "fabs" => Some((1, |a| f1(MathFn::Abs, a[0].clone()))),
        "fmod" => Some((2, |a| bin(BinOp::Rem, a[0].clone(), a[1].clone()))),
        "ln" => Some((1, |a| f1(MathFn::Log, a[0].clone()))),
        "cosh" => Some((1, |a| {
            let x = a[0].clone();
            bin(
                BinOp::Div,
                bin(BinOp::Add, f1(MathFn::Exp, x.clone()), f1(MathFn::Exp, MathExpr::Neg(Box::new(x)))),
                c(2.0),
            )
        })),
        "sinh" => Some((1, |a| {
            let x = a[0].clone();
            bin(
                BinOp::Div,
                bin(BinOp::Sub, f1(MathFn::Exp, x.clone()), f1(MathFn::Exp, MathExpr::Neg(Box::new(x)))),
                c(2.0),
            )
        })),
        "tanh" => Some((1, |a| {
            // 1 - 2 / (exp(2x) + 1): finite for every x.
            let e2 = f1(MathFn::Exp, bin(BinOp::Mul, c(2.0), a[0].clone()));
            bin(BinOp::Sub, c(1.0), bin(BinOp::Div, c(2.0), bin(BinOp::Add, e2, c(1.0))))
        })),
        "log1p" => Some((1, |a| f1(MathFn::Log, bin(BinOp::Add, c(1.0), a[0].clone())))),
        "expm1" => Some((1, |a| bin(BinOp::Sub, f1(MathFn::Exp, a[0].clone()), c(1.0)))),
        "acosh" => Some((1, |a| {
            let x = a[0].clone();
            let r = f1(MathFn::Sqrt, bin(BinOp::Sub, bin(BinOp::Mul, x.clone(), x.clone()), c(1.0)));
            f1(MathFn::Log, bin(BinOp::Add, x, r))
        })),
        "asinh" => Some((1, |a| {
            let x = a[0].clone();
            let r = f1(MathFn::Sqrt, bin(BinOp::Add, bin(BinOp::Mul, x.clone(), x.clone()), c(1.0)));
            f1(MathFn::Log, bin(BinOp::Add, x, r))
        })),
        "atanh" => Some((1, |a| {
            let x = a[0].clone();
            let q = bin(BinOp::Div, bin(BinOp::Add, c(1.0), x.clone()), bin(BinOp::Sub, c(1.0), x));
            bin(BinOp::Mul, c(0.5), f1(MathFn::Log, q))
        })),
        _ => None,
    };
    if let Some((n, build)) = extra {
        arity(n, &args)?;
        return Ok(build(args));
    }
    let Some((f, n)) = MathFn::lookup(name) else {
        return Err(format!("unknown function `{name}`"));
    };
    match n {
        Some(n) => arity(n, &args)?,
        None if args.is_empty() => return Err(format!("`{name}` takes at least one argument")),
        None => {}
    }
    args.shrink_to_fit();
    Ok(MathExpr::Call(f, args))
}

/// A formula as fuzzylite and `.fzb` both read it (fully parenthesised binary operations).
#[cfg(test)]
pub(super) fn to_text(e: &MathExpr) -> String {
    to_text_reading(e, &[])
}

/// [`to_text`] of a formula that may read `variables` (`Leaf::Var(i)` is `variables[i]`).
pub(super) fn to_text_reading(e: &MathExpr, variables: &[String]) -> String {
    let to_text = |e: &MathExpr| to_text_reading(e, variables);
    match e {
        MathExpr::Const(x) => {
            if *x == std::f64::consts::PI {
                "pi".into()
            } else if *x == std::f64::consts::E {
                "e".into()
            } else if *x < 0.0 {
                format!("({x:?})")
            } else {
                format!("{x:?}")
            }
        }
        MathExpr::Leaf(Leaf::Var(i)) => variables.get(*i as usize).cloned().unwrap_or_else(|| "x".into()),
        MathExpr::Leaf(_) => "x".into(),
        MathExpr::Neg(a) => format!("(-{})", to_text(a)),
        MathExpr::Binary(op, a, b) => {
            let o = match op {
                BinOp::Add => "+",
                BinOp::Sub => "-",
                BinOp::Mul => "*",
                BinOp::Div => "/",
                BinOp::Rem => "%",
                BinOp::Pow => "^",
            };
            format!("({} {o} {})", to_text(a), to_text(b))
        }
        MathExpr::Call(f, args) => {
            let name = MathFn::NAMES
                .iter()
                .find(|n| MathFn::lookup(n).is_some_and(|(g, _)| g == *f))
                .copied()
                .unwrap_or("abs");
            format!("{name}({})", args.iter().map(to_text).collect::<Vec<_>>().join(", "))
        }
    }
}

/// Renumbers the `Leaf::Var`s of `e` (`None`: the variable is gone, the leaf is kept).
pub(super) fn renumber(e: &mut MathExpr, f: &mut dyn FnMut(u32) -> Option<u32>) {
    match e {
        MathExpr::Leaf(Leaf::Var(v)) => {
            if let Some(n) = f(*v) {
                *v = n;
            }
        }
        MathExpr::Const(_) | MathExpr::Leaf(_) => {}
        MathExpr::Neg(a) => renumber(a, f),
        MathExpr::Binary(_, a, b) => {
            renumber(a, f);
            renumber(b, f);
        }
        MathExpr::Call(_, args) => args.iter_mut().for_each(|a| renumber(a, f)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, base: usize, case_insensitive: bool) -> Result<MathExpr, ExprError> {
        parse_reading(text, base, case_insensitive, &[])
    }

    fn eval(text: &str, x: f64) -> f64 {
        parse(text, 0, false).unwrap().eval(&|_| x)
    }

    #[test]
    fn precedence_and_functions() {
        assert_eq!(eval("1 + 2 * x", 3.0), 7.0);
        assert_eq!(eval("-x^2", 3.0), -9.0);
        assert_eq!(eval("2^3^2", 0.0), 512.0);
        assert_eq!(eval("lt(x, 0.5) * 2 + eq(x, 0.5)", 0.5), 1.0);
        assert!((eval("cosh(x)", 1.0) - 1f64.cosh()).abs() < 1e-15);
        assert!((eval("tanh(x)", 0.3) - 0.3f64.tanh()).abs() < 1e-15);
        assert_eq!(eval("fmod(x, 2)", 5.0), 1.0);
        assert_eq!(eval("x ** 2", 3.0), 9.0);
        assert!((eval("pi", 0.0) - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn errors_point_at_the_problem() {
        assert_eq!(parse("x + y", 10, false).unwrap_err().1, 14..15);
        assert!(parse("foo(x)", 0, false).unwrap_err().0.contains("unknown function"));
        assert!(parse("(x", 0, false).is_err());
        assert!(parse("", 0, false).is_err());
        assert!(parse(&"(".repeat(500), 0, false).unwrap_err().0.contains("deeply"));
        assert!(parse("x $ 2", 0, false).is_err());
        assert_eq!(parse("SIN(x)", 0, true).unwrap().eval(&|_| 0.0), 0.0);
    }

    #[test]
    fn text_round_trips() {
        for f in ["lt(x, 0.333) * (x - 0) / (0.333 - 0) + -x", "max(x, 2) ^ 2 % 3", "exp(-x)"] {
            let e = parse(f, 0, false).unwrap();
            let back = parse(&to_text(&e), 0, false).unwrap();
            for x in [-1.0, 0.2, 0.5, 3.0] {
                assert_eq!(e.eval(&|_| x).to_bits(), back.eval(&|_| x).to_bits(), "{f}");
            }
        }
    }
}
