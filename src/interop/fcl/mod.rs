//! Reading IEC 61131-7 FCL into an [`Engine`], with jFuzzyLogic's and fuzzylite's dialects.
//!
//! Accepted: `(* *)`, `/* */` and `//` comments; keywords in any case; `VAR_INPUT`/`VAR_OUTPUT`
//! declarations (with an optional `RANGE := (a .. b);`), `FUZZIFY`/`DEFUZZIFY` blocks with
//! `TERM`s, `RANGE`, `METHOD`, `DEFAULT` (`:=` or `=`, a value or `NC`) and `ACCU` (fuzzylite
//! writes it there), `RULEBLOCK`s with `AND`, `OR`, `ACT`, `ACCU` and `RULE n : …` (the `;` after a
//! rule is optional). Terms: points `(x, y) …`, a singleton value, jFuzzyLogic's `TRIAN`,
//! `TRAPE`, `GAUSS`, `GAUSS2`, `GBELL`, `SIGM`, `DSIGM`, `COSINE`, `SINGLETONS`, and fuzzylite's
//! term names (`Triangle 0 1 2`). Semantics follow jFuzzyLogic (docs/interop.md): `COG` samples
//! 1000 points from the range's minimum (a left Riemann sum), `ACCU` defaults to a plain sum, a
//! universe without `RANGE` is estimated from the terms, inputs are not clamped. A file with
//! several `FUNCTION_BLOCK`s gives its first. Writing FCL: `write.rs`.

mod blocks;
mod build;
mod lex;
mod terms;
pub(super) mod write;

use std::ops::Range;

use super::codes::InteropCode as C;
use super::expr;
use super::fll::numeric_shape;
use super::ir::*;
use super::text::did_you_mean;
use super::vocab::{self, SNORMS, TNORMS};
use super::{ImportOptions, rules};
use crate::diagnostic::{Diagnostic, Diagnostics, Severity};
use crate::math::{BinOp, Leaf, MathExpr, MathFn};
use crate::membership::{SHAPES, Shape, ShapeKind};
use crate::operators::{SNorm, TNorm};
use crate::plan::{Activation, FlatDefuzzifier, Weighted};
use crate::source::{FileId, Span};

use lex::{Tok, lex};

/// jFuzzyLogic's number of samples for continuous defuzzifiers.
pub(super) const JFUZZYLOGIC_POINTS: u32 = 1000;

/// A variable as declared and as its FUZZIFY/DEFUZZIFY block defines it.
struct Decl {
    name: String,
    span: Range<usize>,
    range: Option<(f64, f64, Range<usize>)>,
    terms: Vec<Term>,
    /// The FUZZIFY/DEFUZZIFY block was seen.
    defined: bool,
    // Outputs:
    method: Option<(FlatDefuzzifier, Range<usize>)>,
    /// A METHOD was given (perhaps unreadable, then reported).
    method_given: bool,
    default: Option<f64>,
    lock_previous: bool,
    accu: Option<(SNorm, Range<usize>)>,
    /// Terms that failed to read (already reported).
    bad_terms: usize,
}

impl Decl {
    fn new(name: &str, span: Range<usize>) -> Decl {
        Decl {
            name: name.to_string(),
            span,
            range: None,
            terms: Vec::new(),
            defined: false,
            method: None,
            method_given: false,
            default: None,
            lock_previous: false,
            accu: None,
            bad_terms: 0,
        }
    }
}

struct Raw<'t> {
    /// The rule text (from `IF` to the end) and its first byte.
    text: &'t str,
    at: usize,
    line: Range<usize>,
}

struct RawBlock<'t> {
    name: String,
    span: Range<usize>,
    and: Option<TNorm>,
    or: Option<SNorm>,
    act: Option<TNorm>,
    accu: Option<(SNorm, Range<usize>)>,
    rules: Vec<Raw<'t>>,
}

struct Parser<'t, 'd> {
    text: &'t str,
    toks: Vec<(Tok<'t>, Range<usize>)>,
    pos: usize,
    file: FileId,
    diags: &'d mut Diagnostics,
    options: &'t ImportOptions,
    inputs: Vec<Decl>,
    outputs: Vec<Decl>,
    blocks: Vec<RawBlock<'t>>,
    name: String,
    unterminated: bool,
}

/// Reads an FCL engine (its first function block). `None` when there was an error.
pub(super) fn read(
    text: &str,
    file: FileId,
    options: &ImportOptions,
    diags: &mut Diagnostics,
) -> Option<Engine> {
    let had_errors = diags.has_errors();
    let lexed = lex(text, file, diags);
    let mut p = Parser {
        text,
        toks: lexed.toks,
        pos: 0,
        file,
        diags,
        options,
        inputs: Vec::new(),
        outputs: Vec::new(),
        blocks: Vec::new(),
        name: String::new(),
        unterminated: lexed.unterminated,
    };
    p.file_();
    let engine = p.engine();
    (!p.diags.has_errors() && !had_errors).then_some(engine)
}

fn kw(t: &Tok<'_>, k: &str) -> bool {
    matches!(t, Tok::Word(w) if w.eq_ignore_ascii_case(k))
}

impl<'t> Parser<'t, '_> {
    fn span(&self, r: Range<usize>) -> Span {
        Span::new(self.file, r)
    }

    fn peek(&self) -> Option<&Tok<'t>> {
        self.toks.get(self.pos).map(|t| &t.0)
    }

    /// A token as an upper-case keyword (FCL keywords ignore case); empty for a
    /// token that is not a word.
    fn keyword(t: &Tok<'_>) -> String {
        match t {
            Tok::Word(w) => w.to_ascii_uppercase(),
            _ => String::new(),
        }
    }

    fn here(&self) -> Range<usize> {
        match self.toks.get(self.pos) {
            Some(t) => t.1.clone(),
            None => self.text.len()..self.text.len(),
        }
    }

    fn at_kw(&self, k: &str) -> bool {
        self.peek().is_some_and(|t| kw(t, k))
    }

    fn error(&mut self, code: C, message: impl Into<String>, at: Range<usize>, label: &str) {
        let d = code.error(message, self.span(at), label);
        self.diags.push(d);
    }

    fn expected(&mut self, what: &str) {
        if self.pos >= self.toks.len() && self.unterminated {
            return; // the unclosed comment is the problem, already reported
        }
        let found = match self.toks.get(self.pos) {
            Some((_, r)) => format!("`{}`", &self.text[r.clone()]),
            None => "the end of the file".into(),
        };
        self.error(
            C::Syntax,
            format!("expected {what}, found {found}"),
            self.here(),
            &format!("expected {what}"),
        );
    }

    /// Skips to just after the next `;`, or to an `END_…` keyword or block start.
    fn recover(&mut self) {
        while let Some(t) = self.peek() {
            if *t == Tok::Semi {
                self.pos += 1;
                return;
            }
            if let Tok::Word(w) = t {
                let upper = w.to_ascii_uppercase();
                if upper.starts_with("END_")
                    || matches!(
                        upper.as_str(),
                        "TERM" | "RULE" | "METHOD" | "DEFAULT" | "RANGE" | "ACCU" | "ACT" | "AND" | "OR"
                    )
                {
                    return;
                }
            }
            self.pos += 1;
        }
    }

    fn eat(&mut self, t: &Tok<'_>) -> bool {
        if self.peek() == Some(t) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn semi(&mut self) {
        self.eat(&Tok::Semi);
    }

    fn word(&mut self) -> Option<(&'t str, Range<usize>)> {
        match self.toks.get(self.pos) {
            Some((Tok::Word(w), r)) => {
                let out = (*w, r.clone());
                self.pos += 1;
                Some(out)
            }
            _ => None,
        }
    }

    fn number(&mut self) -> Option<f64> {
        match self.peek() {
            Some(Tok::Num(x)) => {
                let x = *x;
                self.pos += 1;
                Some(x)
            }
            Some(Tok::Word(w)) if ["nan", "inf"].contains(&w.to_ascii_lowercase().as_str()) => {
                let x = if w.eq_ignore_ascii_case("nan") { f64::NAN } else { f64::INFINITY };
                self.pos += 1;
                Some(x)
            }
            _ => None,
        }
    }
}

/// The universe a term suggests: jFuzzyLogic's estimate where fzb knows it (`true`), a rough
/// one otherwise (`false`, good enough for an input, which FCL does not clamp).
fn support(s: &Shape) -> Option<(f64, f64, bool)> {
    let (lo, hi, exact) = match *s {
        Shape::Triangle { a, c, .. } => (a, c, true),
        Shape::Trapezoid { a, d, .. } => (a, d, true),
        Shape::Rectangle { a, b } => (a, b, true),
        Shape::Singleton { x } => (x, x, true),
        Shape::Gaussian { mean, sd } => (mean - 4.0 * sd, mean + 4.0 * sd, true),
        Shape::GaussianProduct { mean_a, sd_a, mean_b, sd_b } => {
            (mean_a - 4.0 * sd_a, mean_b + 4.0 * sd_b, true)
        }
        Shape::Cosine { center, width } => (center - width / 2.0, center + width / 2.0, true),
        Shape::Points { ref points } => (points[0].0, points[points.len() - 1].0, true),
        Shape::Ramp { start, end } => (start.min(end), start.max(end), true),
        Shape::Bell { center, width, .. } => (center - 3.0 * width.abs(), center + 3.0 * width.abs(), false),
        Shape::Sigmoid { inflection, slope } => {
            let w = 5.0 / slope.abs().max(1e-12);
            (inflection - w, inflection + w, false)
        }
        _ => return None,
    };
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi, exact))
}

/// jFuzzyLogic's `DSIGM a1 c1 a2 c2`: `max(0, s(a1, c1) − s(a2, c2))`.
fn dsigm(a1: f64, c1: f64, a2: f64, c2: f64) -> MathExpr {
    let s = |a: f64, c: f64| {
        // 1 / (1 + exp(-a (x - c)))
        let arg = MathExpr::Binary(
            BinOp::Mul,
            Box::new(MathExpr::Const(-a)),
            Box::new(MathExpr::Binary(
                BinOp::Sub,
                Box::new(MathExpr::Leaf(Leaf::X)),
                Box::new(MathExpr::Const(c)),
            )),
        );
        let den = MathExpr::Binary(
            BinOp::Add,
            Box::new(MathExpr::Const(1.0)),
            Box::new(MathExpr::Call(MathFn::Exp, vec![arg])),
        );
        MathExpr::Binary(BinOp::Div, Box::new(MathExpr::Const(1.0)), Box::new(den))
    };
    let diff = MathExpr::Binary(BinOp::Sub, Box::new(s(a1, c1)), Box::new(s(a2, c2)));
    MathExpr::Call(MathFn::Max, vec![MathExpr::Const(0.0), diff])
}

fn is_keyword(w: &str) -> bool {
    let u = w.to_ascii_uppercase();
    matches!(
        u.as_str(),
        "VAR_INPUT"
            | "VAR_OUTPUT"
            | "FUZZIFY"
            | "DEFUZZIFY"
            | "RULEBLOCK"
            | "END_FUNCTION_BLOCK"
            | "END_RULEBLOCK"
            | "AND"
            | "OR"
            | "ACT"
            | "ACCU"
            | "RULE"
    )
}

/// A t-norm by its FCL name (any case) or fuzzylite's class name.
fn tnorm(name: &str) -> Option<TNorm> {
    vocab::from_fcl(TNORMS, name).or_else(|| vocab::from_fll(TNORMS, name))
}

/// An s-norm by its FCL name (any case) or fuzzylite's class name.
fn snorm(name: &str) -> Option<SNorm> {
    vocab::from_fcl(SNORMS, name).or_else(|| vocab::from_fll(SNORMS, name))
}

/// The s-norm jFuzzyLogic pairs with a t-norm (De Morgan duals).
fn dual_of_t(t: TNorm) -> SNorm {
    match t {
        TNorm::Min => SNorm::Max,
        TNorm::Product => SNorm::AlgebraicSum,
        TNorm::BoundedDifference => SNorm::BoundedSum,
        TNorm::DrasticProduct => SNorm::DrasticSum,
        TNorm::NilpotentMinimum => SNorm::NilpotentMaximum,
        TNorm::HamacherProduct => SNorm::EinsteinSum,
        TNorm::EinsteinProduct => SNorm::EinsteinSum,
    }
}

fn dual_of_s(s: SNorm) -> TNorm {
    match s {
        SNorm::Max => TNorm::Min,
        SNorm::AlgebraicSum => TNorm::Product,
        SNorm::BoundedSum => TNorm::BoundedDifference,
        SNorm::DrasticSum => TNorm::DrasticProduct,
        SNorm::NilpotentMaximum => TNorm::NilpotentMinimum,
        SNorm::EinsteinSum => TNorm::HamacherProduct,
        _ => TNorm::Min,
    }
}
