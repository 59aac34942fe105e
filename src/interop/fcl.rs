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
//! several `FUNCTION_BLOCK`s gives its first.

use std::ops::Range;

use super::codes::InteropCode as C;
use super::fll::{self, numeric_shape};
use super::ir::*;
use super::text::did_you_mean;
use super::{ImportOptions, rules};
use crate::diagnostic::{Diagnostic, Diagnostics, Severity};
use crate::math::{BinOp, Leaf, MathExpr, MathFn};
use crate::membership::Shape;
use crate::operators::{SNorm, TNorm};
use crate::plan::{Activation, FlatDefuzzifier};
use crate::source::{FileId, Span};

/// jFuzzyLogic's number of samples for continuous defuzzifiers.
pub const JFUZZYLOGIC_POINTS: u32 = 1000;

#[derive(Clone, Debug, PartialEq)]
enum Tok<'t> {
    Word(&'t str),
    Num(f64),
    Assign,
    Colon,
    Semi,
    Comma,
    Open,
    Close,
    Dots,
    Eq,
    Other(&'t str),
}

struct Lexed<'t> {
    toks: Vec<(Tok<'t>, Range<usize>)>,
    /// A comment runs to the end of the file (reported): the file's end is not a second error.
    unterminated: bool,
}

fn lex<'t>(text: &'t str, file: FileId, diags: &mut Diagnostics) -> Lexed<'t> {
    let b = text.as_bytes();
    let mut toks = Vec::new();
    let mut unterminated = false;
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let comment_end = match (c, b.get(i + 1)) {
            (b'/', Some(b'/')) => Some(text[i..].find('\n').map_or(b.len(), |e| i + e)),
            (b'(', Some(b'*')) | (b'/', Some(b'*')) => {
                let close = if c == b'(' { "*)" } else { "*/" };
                match text[i + 2..].find(close) {
                    Some(e) => Some(i + 2 + e + 2),
                    None => {
                        let d = C::Syntax.error("unclosed comment", Span::new(file, i..i + 2), "opened here");
                        diags.push(d);
                        unterminated = true;
                        Some(b.len())
                    }
                }
            }
            _ => None,
        };
        if let Some(e) = comment_end {
            i = e;
            continue;
        }
        let signed =
            (c == b'-' || c == b'+') && b.get(i + 1).is_some_and(|n| n.is_ascii_digit() || *n == b'.');
        let tok =
            if c.is_ascii_digit() || signed || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
                i += 1;
                while i < b.len() && (b[i].is_ascii_digit() || (b[i] == b'.' && b.get(i + 1) != Some(&b'.')))
                {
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
                match text[start..i].parse::<f64>() {
                    Ok(x) => Tok::Num(x),
                    Err(_) => Tok::Other(&text[start..i]),
                }
            } else if c.is_ascii_alphabetic() || c == b'_' {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                Tok::Word(&text[start..i])
            } else {
                i += 1;
                match (c, b.get(i)) {
                    (b':', Some(b'=')) => {
                        i += 1;
                        Tok::Assign
                    }
                    (b'.', Some(b'.')) => {
                        i += 1;
                        Tok::Dots
                    }
                    (b':', _) => Tok::Colon,
                    (b';', _) => Tok::Semi,
                    (b',', _) => Tok::Comma,
                    (b'(', _) => Tok::Open,
                    (b')', _) => Tok::Close,
                    (b'=', _) => Tok::Eq,
                    _ => {
                        let end = text[start..].chars().next().map_or(start + 1, |ch| start + ch.len_utf8());
                        i = end;
                        Tok::Other(&text[start..end])
                    }
                }
            };
        toks.push((tok, start..i));
    }
    Lexed { toks, unterminated }
}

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
pub fn read(text: &str, file: FileId, options: &ImportOptions, diags: &mut Diagnostics) -> Option<Engine> {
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

    fn file_(&mut self) {
        let mut blocks = 0;
        while self.pos < self.toks.len() {
            if self.at_kw("FUNCTION_BLOCK") {
                blocks += 1;
                let at = self.here();
                self.pos += 1;
                if blocks > 1 {
                    let d = C::Unsupported.warning(
                        "only the first FUNCTION_BLOCK of a file is read",
                        self.span(at),
                        "this one is skipped",
                    );
                    self.diags.push(d);
                    while self.pos < self.toks.len() && !self.at_kw("END_FUNCTION_BLOCK") {
                        self.pos += 1;
                    }
                    self.pos += 1;
                    continue;
                }
                if let Some((Tok::Word(w), _)) = self.toks.get(self.pos) {
                    if !is_keyword(w) {
                        self.name = w.to_string();
                        self.pos += 1;
                    }
                }
                self.function_block();
            } else {
                self.expected("`FUNCTION_BLOCK`");
                self.pos += 1;
                while self.pos < self.toks.len() && !self.at_kw("FUNCTION_BLOCK") {
                    self.pos += 1;
                }
            }
        }
        if blocks == 0 && !self.diags.has_errors() {
            self.error(C::Syntax, "no FUNCTION_BLOCK in the file", 0..0, "expected `FUNCTION_BLOCK`");
        }
    }

    fn function_block(&mut self) {
        loop {
            let Some(t) = self.peek() else {
                self.expected("`END_FUNCTION_BLOCK`");
                return;
            };
            let upper = match t {
                Tok::Word(w) => w.to_ascii_uppercase(),
                _ => String::new(),
            };
            match upper.as_str() {
                "END_FUNCTION_BLOCK" => {
                    self.pos += 1;
                    return;
                }
                "VAR_INPUT" | "VAR_OUTPUT" => {
                    self.pos += 1;
                    self.declarations(upper == "VAR_OUTPUT");
                }
                "FUZZIFY" | "DEFUZZIFY" => {
                    self.pos += 1;
                    self.fuzzify(upper == "DEFUZZIFY");
                }
                "RULEBLOCK" => {
                    self.pos += 1;
                    self.rule_block();
                }
                "FUNCTION_BLOCK" => {
                    self.expected("`END_FUNCTION_BLOCK`");
                    return;
                }
                _ => {
                    self.expected("`VAR_INPUT`, `VAR_OUTPUT`, `FUZZIFY`, `DEFUZZIFY`, `RULEBLOCK` or `END_FUNCTION_BLOCK`");
                    self.pos += 1;
                    self.recover();
                }
            }
        }
    }

    fn range(&mut self) -> Option<(f64, f64, Range<usize>)> {
        // RANGE := ( a .. b ) ;
        let start = self.here().start;
        self.pos += 1;
        let ok = (self.eat(&Tok::Assign) || self.eat(&Tok::Colon)) && self.eat(&Tok::Open);
        let lo = if ok { self.number() } else { None };
        let dots = lo.is_some() && self.eat(&Tok::Dots);
        let hi = if dots { self.number() } else { None };
        if hi.is_none() || !self.eat(&Tok::Close) {
            self.expected("`RANGE := (MIN .. MAX)`");
            self.recover();
            return None;
        }
        let end = self.toks[self.pos - 1].1.end;
        self.semi();
        let (lo, hi) = (lo?, hi?);
        if lo >= hi || !lo.is_finite() || !hi.is_finite() {
            self.error(
                C::BadRange,
                format!("range ({lo} .. {hi}) is empty or not finite"),
                start..end,
                "min must be below max",
            );
            return None;
        }
        Some((lo, hi, start..end))
    }

    fn declarations(&mut self, output: bool) {
        loop {
            if self.at_kw("END_VAR") {
                self.pos += 1;
                return;
            }
            if self.at_kw("RANGE") {
                let r = self.range();
                let list = if output { &mut self.outputs } else { &mut self.inputs };
                if let (Some(r), Some(last)) = (r, list.last_mut()) {
                    last.range = Some(r);
                }
                continue;
            }
            let Some((name, at)) = self.word() else {
                self.expected("a variable declaration `NAME : REAL;` or `END_VAR`");
                if self.peek().is_none() {
                    return;
                }
                self.pos += 1;
                self.recover();
                continue;
            };
            if !self.eat(&Tok::Colon) || self.word().is_none() {
                self.expected(&format!("`{name} : REAL;`"));
                self.recover();
                continue;
            }
            self.semi();
            let exists =
                self.inputs.iter().chain(&self.outputs).find(|d| d.name == name).map(|d| d.span.clone());
            if let Some(first) = exists {
                let d = C::Duplicate
                    .error(format!("variable `{name}` is declared twice"), self.span(at), "again here")
                    .with_label(self.span(first), "first here");
                self.diags.push(d);
                continue;
            }
            let list = if output { &mut self.outputs } else { &mut self.inputs };
            list.push(Decl::new(name, at));
        }
    }

    fn fuzzify(&mut self, output: bool) {
        let (block, end) = if output { ("DEFUZZIFY", "END_DEFUZZIFY") } else { ("FUZZIFY", "END_FUZZIFY") };
        let Some((name, at)) = self.word() else {
            self.expected(&format!("the name of the variable after `{block}`"));
            self.skip_to(end);
            return;
        };
        let (list, other) =
            if output { (&self.outputs, &self.inputs) } else { (&self.inputs, &self.outputs) };
        let index = list.iter().position(|d| d.name == name);
        let Some(index) = index else {
            let message = if other.iter().any(|d| d.name == name) {
                format!(
                    "`{name}` is declared in {}, not {}",
                    if output { "VAR_INPUT" } else { "VAR_OUTPUT" },
                    if output { "VAR_OUTPUT" } else { "VAR_INPUT" }
                )
            } else {
                format!("`{name}` is not declared in {}", if output { "VAR_OUTPUT" } else { "VAR_INPUT" })
            };
            let mut d = C::UnknownVariable.error(message, self.span(at), "not declared");
            d.help = did_you_mean(name, list.iter().map(|d| d.name.as_str()));
            self.diags.push(d);
            self.skip_to(end);
            return;
        };
        let mut decl = std::mem::replace(
            if output { &mut self.outputs[index] } else { &mut self.inputs[index] },
            Decl::new(name, at.clone()),
        );
        if decl.defined {
            self.error(C::Duplicate, format!("`{name}` is defined twice"), at, "second definition");
        }
        decl.defined = true;
        loop {
            let Some(t) = self.peek().cloned() else {
                self.expected(&format!("`{end}`"));
                break;
            };
            if kw(&t, end) {
                self.pos += 1;
                break;
            }
            let upper = match t {
                Tok::Word(w) => w.to_ascii_uppercase(),
                _ => String::new(),
            };
            match upper.as_str() {
                "TERM" => {
                    self.pos += 1;
                    let name = match self.toks.get(self.pos) {
                        Some((Tok::Word(w), r)) => Some((w.to_string(), r.clone())),
                        _ => None,
                    };
                    match self.term(&decl) {
                        Some(term) => decl.terms.push(term),
                        None => {
                            decl.bad_terms += 1;
                            // Reported; the name stays known so rules naming it add no error.
                            if let Some((name, r)) = name {
                                let span = Some(self.span(r));
                                decl.terms.push(Term {
                                    name,
                                    span,
                                    shape: Shape::Singleton { x: 0.0 },
                                    height: 1.0,
                                });
                            }
                        }
                    }
                }
                "RANGE" => {
                    if let Some(r) = self.range() {
                        decl.range = Some(r);
                    }
                }
                "METHOD" if output => {
                    let m_at = self.here();
                    decl.method_given = true;
                    self.pos += 1;
                    let ok = self.eat(&Tok::Colon) || self.eat(&Tok::Assign);
                    match (ok, self.word()) {
                        (true, Some((m, r))) => {
                            decl.method = self.method(m, r.clone()).map(|k| (k, m_at.start..r.end));
                            self.semi();
                        }
                        _ => {
                            self.expected("`METHOD : COG;` (COG, COGS, COA, LM, RM or MM)");
                            self.recover();
                        }
                    }
                }
                "DEFAULT" if output => {
                    self.pos += 1;
                    let ok = self.eat(&Tok::Assign) || self.eat(&Tok::Eq) || self.eat(&Tok::Colon);
                    if ok && self.at_kw("NC") {
                        self.pos += 1;
                        decl.lock_previous = true;
                        self.semi();
                    } else if let (true, Some(x)) = (ok, self.number()) {
                        decl.default = Some(x);
                        self.semi();
                    } else {
                        self.expected("`DEFAULT := VALUE;` or `DEFAULT := NC;`");
                        self.recover();
                    }
                }
                "ACCU" if output => {
                    let a_at = self.here();
                    self.pos += 1;
                    if let Some(s) = self.accu_setting() {
                        decl.accu = Some((s, a_at.start..self.toks[self.pos.saturating_sub(1)].1.end));
                    }
                }
                _ => {
                    let what = if output {
                        format!("`TERM`, `RANGE`, `METHOD`, `DEFAULT`, `ACCU` or `{end}`")
                    } else {
                        format!("`TERM`, `RANGE` or `{end}`")
                    };
                    self.expected(&what);
                    self.pos += 1;
                    self.recover();
                }
            }
        }
        let slot = if output { &mut self.outputs[index] } else { &mut self.inputs[index] };
        *slot = decl;
    }

    fn skip_to(&mut self, end: &str) {
        while self.pos < self.toks.len() && !self.at_kw(end) && !self.at_kw("END_FUNCTION_BLOCK") {
            self.pos += 1;
        }
        if self.at_kw(end) {
            self.pos += 1;
        }
    }

    fn method(&mut self, m: &str, at: Range<usize>) -> Option<FlatDefuzzifier> {
        let k = match m.to_ascii_uppercase().as_str() {
            "COG" => FlatDefuzzifier::Centroid,
            "COGS" => FlatDefuzzifier::Singletons,
            "COA" => FlatDefuzzifier::Bisector,
            "LM" => FlatDefuzzifier::SmallestOfMaximum,
            "RM" => FlatDefuzzifier::LargestOfMaximum,
            "MM" => FlatDefuzzifier::MeanOfMaximum,
            "COGF" => {
                self.error(
                    C::Unsupported,
                    "`COGF` (center of gravity of function terms) is not supported",
                    at,
                    "unsupported",
                );
                return None;
            }
            _ => {
                let mut d = C::BadOperator.error(
                    format!("unknown defuzzification method `{m}`"),
                    self.span(at),
                    "unknown",
                );
                d.help = Some("the methods are COG, COGS, COA, LM, RM and MM".into());
                self.diags.push(d);
                return None;
            }
        };
        Some(k)
    }

    /// `: NAME ;` after ACCU.
    fn accu_setting(&mut self) -> Option<SNorm> {
        let ok = self.eat(&Tok::Colon) || self.eat(&Tok::Assign);
        let Some((name, at)) = self.word().filter(|_| ok) else {
            self.expected("`: NAME;`");
            self.recover();
            return None;
        };
        self.semi();
        match snorm(name) {
            Some(s) => Some(s),
            None => {
                let mut d = C::BadOperator.error(
                    format!("unknown accumulation method `{name}`"),
                    self.span(at),
                    "unknown",
                );
                d.help = Some("the accumulation methods are MAX, BSUM, NSUM, PROBOR (ASUM) and SUM".into());
                self.diags.push(d);
                None
            }
        }
    }

    fn tnorm_setting(&mut self, what: &str) -> Option<TNorm> {
        self.operator_setting(what, tnorm, "the t-norms are MIN, PROD, BDIF, DMIN, NIPMIN and HAMACHER")
    }

    fn or_setting(&mut self) -> Option<SNorm> {
        self.operator_setting(
            "OR",
            snorm,
            "the s-norms are MAX, ASUM (PROBOR), BSUM, DMAX, NIPMAX and EINSTEIN",
        )
    }

    /// Reads `: NAME;` and looks the name up, reporting an unknown one with `help`.
    fn operator_setting<T>(&mut self, what: &str, lookup: fn(&str) -> Option<T>, help: &str) -> Option<T> {
        let ok = self.eat(&Tok::Colon) || self.eat(&Tok::Assign);
        let Some((name, at)) = self.word().filter(|_| ok) else {
            self.expected("`: NAME;`");
            self.recover();
            return None;
        };
        self.semi();
        let found = lookup(name);
        if found.is_none() {
            let mut d =
                C::BadOperator.error(format!("unknown {what} method `{name}`"), self.span(at), "unknown");
            d.help = Some(help.into());
            self.diags.push(d);
        }
        found
    }

    fn rule_block(&mut self) {
        let start = self.here();
        let mut b = RawBlock {
            name: String::new(),
            span: start.clone(),
            and: None,
            or: None,
            act: None,
            accu: None,
            rules: Vec::new(),
        };
        if let Some((Tok::Word(w), r)) = self.toks.get(self.pos).cloned() {
            if !is_keyword(w) {
                b.name = w.to_string();
                b.span = r;
                self.pos += 1;
            }
        }
        loop {
            let Some(t) = self.peek().cloned() else {
                self.expected("`END_RULEBLOCK`");
                break;
            };
            let upper = match t {
                Tok::Word(w) => w.to_ascii_uppercase(),
                _ => String::new(),
            };
            match upper.as_str() {
                "END_RULEBLOCK" => {
                    self.pos += 1;
                    break;
                }
                "AND" => {
                    self.pos += 1;
                    if let Some(t) = self.tnorm_setting("AND") {
                        b.and = Some(t);
                    }
                }
                "OR" => {
                    self.pos += 1;
                    if let Some(s) = self.or_setting() {
                        b.or = Some(s);
                    }
                }
                "ACT" => {
                    self.pos += 1;
                    if let Some(t) = self.tnorm_setting("ACT") {
                        b.act = Some(t);
                    }
                }
                "ACCU" => {
                    let a_at = self.here();
                    self.pos += 1;
                    if let Some(s) = self.accu_setting() {
                        b.accu = Some((s, a_at.start..self.toks[self.pos - 1].1.end));
                    }
                }
                "RULE" => {
                    let line_start = self.here().start;
                    self.pos += 1;
                    // RULE n :
                    if matches!(self.peek(), Some(Tok::Num(_)) | Some(Tok::Word(_))) && !self.at_kw("IF") {
                        self.pos += 1;
                    }
                    if !self.eat(&Tok::Colon) {
                        self.expected("`RULE N : IF …`");
                        self.recover();
                        continue;
                    }
                    let first = self.pos;
                    while let Some(t) = self.peek() {
                        if *t == Tok::Semi {
                            self.pos += 1;
                            break;
                        }
                        if kw(t, "RULE") || kw(t, "END_RULEBLOCK") || kw(t, "END_FUNCTION_BLOCK") {
                            break;
                        }
                        self.pos += 1;
                    }
                    if self.pos == first {
                        self.expected("a rule `IF … THEN …`");
                        continue;
                    }
                    let (s, e) = (self.toks[first].1.start, self.toks[self.pos - 1].1.end);
                    b.rules.push(Raw { text: &self.text[s..e], at: s, line: line_start..e });
                }
                _ => {
                    self.expected("`AND`, `OR`, `ACT`, `ACCU`, `RULE` or `END_RULEBLOCK`");
                    self.pos += 1;
                    self.recover();
                }
            }
        }
        self.blocks.push(b);
    }

    /// `TERM name := definition ;`
    fn term(&mut self, decl: &Decl) -> Option<Term> {
        let Some((name, at)) = self.word() else {
            self.expected("a term name");
            self.recover();
            return None;
        };
        if let Some(first) = decl.terms.iter().find(|t| t.name == name).and_then(|t| t.span) {
            let d = C::Duplicate
                .error(
                    format!("`{}` has two terms named `{name}`", decl.name),
                    self.span(at.clone()),
                    "again here",
                )
                .with_label(first, "first here");
            self.diags.push(d);
        }
        if !self.eat(&Tok::Assign) {
            self.expected(&format!("`:=` after `TERM {name}`"));
            self.recover();
            return None;
        }
        let def_start = self.here().start;
        // The definition runs to the `;` (or to the next keyword of the block).
        let first = self.pos;
        while let Some(t) = self.peek() {
            if *t == Tok::Semi {
                break;
            }
            if let Tok::Word(w) = t {
                let u = w.to_ascii_uppercase();
                if self.pos > first
                    && (u.starts_with("END_")
                        || ["TERM", "METHOD", "DEFAULT", "RANGE", "ACCU"].contains(&u.as_str()))
                {
                    break;
                }
            }
            self.pos += 1;
        }
        let toks: Vec<(Tok<'t>, Range<usize>)> = self.toks[first..self.pos].to_vec();
        self.semi();
        let def_end = toks.last().map_or(def_start, |t| t.1.end);
        let def_at = def_start..def_end.max(def_start);
        let shape = self.shape(&toks, def_at)?;
        let (shape, height) = shape;
        Some(Term { name: name.to_string(), span: Some(self.span(at)), shape, height })
    }

    fn shape(&mut self, toks: &[(Tok<'t>, Range<usize>)], at: Range<usize>) -> Option<(Shape, f64)> {
        let Some((first, first_at)) = toks.first().cloned() else {
            self.error(C::BadTerm, "expected a term definition", at, "empty");
            return None;
        };
        match first {
            Tok::Num(x) if toks.len() == 1 => Some((Shape::Singleton { x }, 1.0)),
            Tok::Open => {
                let points = self.points(toks, at.clone())?;
                Some((Shape::Points { points }, 1.0))
            }
            Tok::Word(w) => {
                let upper = w.to_ascii_uppercase();
                let rest = &toks[1..];
                if upper == "FUNCTION" {
                    let message = "FUNCTION terms (values computed from variables) are not supported";
                    self.error(C::Unsupported, message, first_at, "FUNCTION term");
                    return None;
                }
                if upper == "SINGLETONS" {
                    let points = self.points(rest, at.clone())?;
                    // μ(x) = y_i at x = x_i, 0 elsewhere.
                    let mut sum: Option<MathExpr> = None;
                    for (x, y) in points {
                        let eq =
                            MathExpr::Call(MathFn::Eq, vec![MathExpr::Leaf(Leaf::X), MathExpr::Const(x)]);
                        let term = MathExpr::Binary(BinOp::Mul, Box::new(eq), Box::new(MathExpr::Const(y)));
                        sum = Some(match sum {
                            None => term,
                            Some(s) => MathExpr::Binary(BinOp::Add, Box::new(s), Box::new(term)),
                        });
                    }
                    return sum.map(|expr| (Shape::Function { expr }, 1.0));
                }
                let mut params = Vec::new();
                for (t, r) in rest {
                    match t {
                        Tok::Num(x) => params.push(*x),
                        Tok::Word(v) => {
                            let message =
                                format!("`{v}`: term parameters read from variables are not supported");
                            self.error(C::Unsupported, message, r.clone(), "a variable");
                            return None;
                        }
                        _ => {
                            self.error(
                                C::BadParameter,
                                format!("`{}` is not a number", &self.text[r.clone()]),
                                r.clone(),
                                "expected a number",
                            );
                            return None;
                        }
                    }
                }
                let p = &params;
                let want = |n: usize, s: &mut Self| -> bool {
                    if p.len() == n {
                        true
                    } else {
                        s.error(
                            C::BadTerm,
                            format!("`{w}` takes {n} parameters, found {}", p.len()),
                            at.clone(),
                            "parameters",
                        );
                        false
                    }
                };
                // fuzzylite's dialect writes its class names (`Cosine center width`); they
                // win over jFuzzyLogic's case-insensitive ones (`COSINE half_width center`).
                let fuzzylite = FUZZYLITE_TERMS.iter().any(|(t, _)| *t == w);
                let shape = match upper.as_str() {
                    _ if fuzzylite => None,
                    "TRIAN" => want(3, self).then(|| Shape::Triangle { a: p[0], b: p[1], c: p[2] }),
                    "TRAPE" => want(4, self).then(|| Shape::Trapezoid { a: p[0], b: p[1], c: p[2], d: p[3] }),
                    "GAUSS" => want(2, self).then(|| Shape::Gaussian { mean: p[0], sd: p[1] }),
                    "GAUSS2" => want(4, self).then(|| Shape::GaussianProduct {
                        mean_a: p[0],
                        sd_a: p[1],
                        mean_b: p[2],
                        sd_b: p[3],
                    }),
                    "GBELL" => want(3, self).then(|| Shape::Bell { center: p[2], width: p[0], slope: p[1] }),
                    "SIGM" => want(2, self).then(|| Shape::Sigmoid { inflection: p[1], slope: p[0] }),
                    "COSINE" => want(2, self).then(|| Shape::Cosine { center: p[1], width: 2.0 * p[0] }),
                    "DSIGM" => want(4, self).then(|| Shape::Function { expr: dsigm(p[0], p[1], p[2], p[3]) }),
                    _ => {
                        let known = [
                            "TRIAN",
                            "TRAPE",
                            "GAUSS",
                            "GAUSS2",
                            "GBELL",
                            "SIGM",
                            "DSIGM",
                            "COSINE",
                            "SINGLETONS",
                            "FUNCTION",
                        ];
                        let mut d = C::BadTerm.error(
                            format!("unknown membership function `{w}`"),
                            self.span(first_at),
                            "unknown",
                        );
                        d.help =
                            did_you_mean(w, known.iter().copied().chain(FUZZYLITE_TERMS.iter().map(|t| t.0)));
                        self.diags.push(d);
                        return None;
                    }
                };
                if fuzzylite {
                    // fuzzylite's FCL: its term names, with an optional height.
                    let n = FUZZYLITE_TERMS.iter().find(|(t, _)| *t == w).map_or(0, |t| t.1);
                    if p.len() == n || p.len() == n + 1 {
                        let h = if p.len() > n { p[n] } else { 1.0 };
                        return numeric_shape(w, &p[..n]).map(|s| (s, h));
                    }
                    let message =
                        format!("`{w}` takes {n} parameters (or {} with a height), found {}", n + 1, p.len());
                    self.error(C::BadTerm, message, at, "parameters");
                    return None;
                }
                shape.map(|s| (s, 1.0))
            }
            _ => {
                self.error(
                    C::BadTerm,
                    "expected points `(x, y) …`, a value or a membership function",
                    at,
                    "not a term definition",
                );
                None
            }
        }
    }

    /// `(x, y) (x, y) …`, sorted by x.
    fn points(&mut self, toks: &[(Tok<'t>, Range<usize>)], at: Range<usize>) -> Option<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut i = 0;
        while i < toks.len() {
            let ok = matches!(
                (toks.get(i), toks.get(i + 1), toks.get(i + 2), toks.get(i + 3), toks.get(i + 4)),
                (
                    Some((Tok::Open, _)),
                    Some((Tok::Num(_), _)),
                    Some((Tok::Comma, _)),
                    Some((Tok::Num(_), _)),
                    Some((Tok::Close, _))
                )
            );
            if !ok {
                if let Some((Tok::Word(w), r)) = toks.get(i + 1).or(toks.get(i + 3)) {
                    let message = format!("`{w}`: point coordinates read from variables are not supported");
                    self.error(C::Unsupported, message, r.clone(), "a variable");
                } else {
                    let r = toks.get(i).map_or(at.clone(), |t| t.1.clone());
                    self.error(C::BadTerm, "expected a point `(x, y)`", r, "not a point");
                }
                return None;
            }
            if let (Tok::Num(x), Tok::Num(y)) = (&toks[i + 1].0, &toks[i + 3].0) {
                out.push((*x, *y));
            }
            i += 5;
        }
        if out.is_empty() {
            self.error(C::BadTerm, "expected at least one point `(x, y)`", at, "no points");
            return None;
        }
        if out.windows(2).any(|w| w[0].0 > w[1].0 || w[0].0.is_nan() || w[1].0.is_nan()) {
            self.error(C::BadParameter, "points must be sorted by x", at, "not sorted");
            return None;
        }
        Some(out)
    }

    fn engine(&mut self) -> Engine {
        let mut engine = Engine {
            name: self.name.clone(),
            description: None,
            inputs: Vec::new(),
            outputs: Vec::new(),
            blocks: Vec::new(),
            compat: self.options.compat,
        };
        let inputs = std::mem::take(&mut self.inputs);
        let outputs = std::mem::take(&mut self.outputs);
        let used = |name: &str| {
            self.blocks
                .iter()
                .flat_map(|b| &b.rules)
                .any(|r| r.text.split(|c: char| !c.is_ascii_alphanumeric() && c != '_').any(|w| w == name))
        };
        let unused: Vec<bool> = inputs.iter().chain(&outputs).map(|d| !d.defined && !used(&d.name)).collect();
        let (unused_in, unused_out) = unused.split_at(inputs.len());
        for (d, skip) in inputs.iter().zip(unused_in) {
            if *skip {
                self.left_out(d, "FUZZIFY");
            } else if let Some(v) = self.variable(d, false) {
                engine.inputs.push(v);
            }
        }
        // Which accumulation each output gets: its own ACCU, else that of the blocks concluding it.
        let outputs: Vec<Decl> = outputs
            .into_iter()
            .zip(unused_out)
            .filter_map(|(d, skip)| {
                if *skip {
                    self.left_out(&d, "DEFUZZIFY");
                    None
                } else {
                    Some(d)
                }
            })
            .collect();
        let mut accus: Vec<Option<(SNorm, Range<usize>)>> = outputs.iter().map(|d| d.accu.clone()).collect();
        for d in &outputs {
            let Some(var) = self.variable(d, true) else { continue };
            let (kind, method_at) = match &d.method {
                Some((k, r)) => (*k, Some(r.clone())),
                None => {
                    if !d.method_given {
                        let w = C::MissingOperator.warning(
                            format!("`{}` has no METHOD; using COG", d.name),
                            self.span(d.span.clone()),
                            "no METHOD",
                        );
                        self.diags.push(w);
                    }
                    (FlatDefuzzifier::Centroid, None)
                }
            };
            if kind == FlatDefuzzifier::Singletons {
                if let Some(t) = var.terms.iter().find(|t| !matches!(t.shape, Shape::Singleton { .. })) {
                    let at = t.span.unwrap_or_else(|| self.span(method_at.clone().unwrap_or(0..0)));
                    let d = C::Unsupported.error(
                        format!("COGS defuzzifies singleton terms; `{}` is not one", t.name),
                        at,
                        "not a singleton",
                    );
                    self.diags.push(d);
                }
            }
            engine.outputs.push(Output {
                var,
                aggregation: None,
                defuzzifier: Defuzzifier { kind, resolution: JFUZZYLOGIC_POINTS, sampling: Sampling::Left },
                default: d.default.unwrap_or(f64::NAN),
                lock_previous: d.lock_previous,
            });
        }
        let blocks = std::mem::take(&mut self.blocks);
        for raw in &blocks {
            let (and, or) = match (raw.and, raw.or) {
                (Some(a), Some(o)) => (a, o),
                (Some(a), None) => (a, dual_of_t(a)),
                (None, Some(o)) => (dual_of_s(o), o),
                (None, None) => (TNorm::Min, SNorm::Max),
            };
            let mut b = RuleBlock {
                name: raw.name.clone(),
                span: Some(self.span(raw.span.clone())),
                description: None,
                enabled: true,
                conjunction: Some(and),
                disjunction: Some(or),
                implication: Some(raw.act.unwrap_or(TNorm::Min)),
                activation: Activation::General,
                rules: Vec::new(),
            };
            for r in &raw.rules {
                let ctx = rules::Context { file: self.file, engine: &engine, dropped: &[], fcl: true };
                if let Some(rules::Parsed::Rule(mut rule)) = rules::parse_rule(r.text, r.at, &ctx, self.diags)
                {
                    rule.span = Some(self.span(r.line.clone()));
                    for c in &rule.consequents {
                        let o = c.output as usize;
                        let block_accu = raw.accu.clone().unwrap_or((SNorm::UnboundedSum, raw.span.clone()));
                        match &accus[o] {
                            None => accus[o] = Some(block_accu),
                            Some((s, first)) if *s != block_accu.0 && outputs[o].accu.is_none() => {
                                let d = C::BadOperator
                                    .error(
                                        format!(
                                            "rule blocks accumulate `{}` differently",
                                            engine.outputs[o].var.name
                                        ),
                                        self.span(block_accu.1.clone()),
                                        "this block",
                                    )
                                    .with_label(self.span(first.clone()), "another block");
                                self.diags.push(d);
                            }
                            Some(_) => {}
                        }
                    }
                    b.rules.push(rule);
                }
            }
            engine.blocks.push(b);
        }
        for (o, accu) in engine.outputs.iter_mut().zip(&accus) {
            o.aggregation = Some(accu.as_ref().map_or(SNorm::UnboundedSum, |a| a.0));
        }
        engine
    }

    /// A declared variable no rule uses and no block defines: a warning, and it is left out.
    fn left_out(&mut self, d: &Decl, block: &str) {
        let message =
            format!("`{}` is declared but has no {block} block and no rule uses it; it is left out", d.name);
        let w = C::BadRange.warning(message, self.span(d.span.clone()), "no terms");
        self.diags.push(w);
    }

    /// A declared variable with its universe (from RANGE, or estimated from its terms).
    fn variable(&mut self, d: &Decl, output: bool) -> Option<Variable> {
        let block = if output { "DEFUZZIFY" } else { "FUZZIFY" };
        if !d.defined {
            let message = format!("`{}` is declared but has no {block} block", d.name);
            self.error(C::BadRange, message, d.span.clone(), "no terms");
            return None;
        }
        if d.terms.is_empty() {
            self.error(C::BadRange, format!("`{}` has no terms", d.name), d.span.clone(), "no TERM");
            return None;
        }
        // After a reported problem the variable is kept by name (so rules naming it add no
        // error); the engine is not returned anyway.
        let file = self.file;
        let placeholder = || Variable {
            name: d.name.clone(),
            span: Some(Span::new(file, d.span.clone())),
            description: None,
            enabled: true,
            min: 0.0,
            max: 1.0,
            lock_range: false,
            terms: d.terms.clone(),
        };
        if d.bad_terms > 0 {
            return Some(placeholder());
        }
        let (min, max) = match &d.range {
            Some((lo, hi, _)) => (*lo, *hi),
            None => {
                let mut lo = f64::INFINITY;
                let mut hi = f64::NEG_INFINITY;
                let mut unknown = Vec::new();
                for t in &d.terms {
                    match support(&t.shape) {
                        Some((a, b, exact)) => {
                            lo = lo.min(a);
                            hi = hi.max(b);
                            if !exact {
                                unknown.push(t.name.clone());
                            }
                        }
                        None => unknown.push(t.name.clone()),
                    }
                }
                if !unknown.is_empty() && output {
                    let message = format!(
                        "cannot tell the universe of `{}` from term{} {}; give it `RANGE := (MIN .. MAX);`",
                        d.name,
                        if unknown.len() == 1 { "" } else { "s" },
                        unknown.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                    );
                    self.error(C::BadRange, message, d.span.clone(), "no RANGE");
                    return Some(placeholder());
                }
                if lo >= hi && output {
                    let message = format!(
                        "the terms of `{}` span a single point; give it `RANGE := (MIN .. MAX);`",
                        d.name
                    );
                    self.error(C::BadRange, message, d.span.clone(), "empty universe");
                    return Some(placeholder());
                }
                if lo >= hi {
                    // An input's universe only bounds it for export (FCL does not clamp inputs).
                    let c = if lo.is_finite() { lo } else { 0.0 };
                    let d2 = Diagnostic {
                        severity: Severity::Note,
                        ..C::BadRange.warning(
                            format!("the terms of `{}` do not span an interval; its universe is taken as [{}, {}]", d.name, c - 1.0, c + 1.0),
                            self.span(d.span.clone()),
                            "no RANGE",
                        )
                    };
                    self.diags.push(d2);
                    (c - 1.0, c + 1.0)
                } else {
                    (lo, hi)
                }
            }
        };
        Some(Variable {
            name: d.name.clone(),
            span: Some(self.span(d.span.clone())),
            description: None,
            enabled: true,
            min,
            max,
            lock_range: false,
            terms: d.terms.clone(),
        })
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

/// fuzzylite's term names and parameter counts (its FCL export writes them).
const FUZZYLITE_TERMS: &[(&str, usize)] = &[
    ("Triangle", 3),
    ("Trapezoid", 4),
    ("Rectangle", 2),
    ("Ramp", 2),
    ("Gaussian", 2),
    ("GaussianProduct", 4),
    ("Bell", 3),
    ("Sigmoid", 2),
    ("SigmoidDifference", 4),
    ("SigmoidProduct", 4),
    ("SShape", 2),
    ("ZShape", 2),
    ("PiShape", 4),
    ("Cosine", 2),
    ("Concave", 2),
    ("Spike", 2),
    ("Binary", 2),
    ("Arc", 2),
    ("SemiEllipse", 2),
];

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

/// FCL t-norm names (IEC, jFuzzyLogic and fuzzylite's FCL export).
pub const FCL_TNORMS: &[(&str, TNorm)] = &[
    ("MIN", TNorm::Min),
    ("PROD", TNorm::Product),
    ("BDIF", TNorm::BoundedDifference),
    ("DMIN", TNorm::DrasticProduct),
    ("DPROD", TNorm::DrasticProduct),
    ("EPROD", TNorm::EinsteinProduct),
    ("HAMACHER", TNorm::HamacherProduct),
    ("HPROD", TNorm::HamacherProduct),
    ("NIPMIN", TNorm::NilpotentMinimum),
    ("NMIN", TNorm::NilpotentMinimum),
];

/// FCL s-norm names.
pub const FCL_SNORMS: &[(&str, SNorm)] = &[
    ("MAX", SNorm::Max),
    ("ASUM", SNorm::AlgebraicSum),
    ("PROBOR", SNorm::AlgebraicSum),
    ("BSUM", SNorm::BoundedSum),
    ("DMAX", SNorm::DrasticSum),
    ("DSUM", SNorm::DrasticSum),
    ("EINSTEIN", SNorm::EinsteinSum),
    ("ESUM", SNorm::EinsteinSum),
    ("HSUM", SNorm::HamacherSum),
    ("NIPMAX", SNorm::NilpotentMaximum),
    ("NMAX", SNorm::NilpotentMaximum),
    ("NSUM", SNorm::NormalizedSum),
    ("SUM", SNorm::UnboundedSum),
    ("USUM", SNorm::UnboundedSum),
];

fn tnorm(name: &str) -> Option<TNorm> {
    let u = name.to_ascii_uppercase();
    FCL_TNORMS
        .iter()
        .find(|(n, _)| *n == u)
        .map(|(_, t)| *t)
        .or_else(|| fll::TNORMS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t))
}

fn snorm(name: &str) -> Option<SNorm> {
    let u = name.to_ascii_uppercase();
    FCL_SNORMS
        .iter()
        .find(|(n, _)| *n == u)
        .map(|(_, s)| *s)
        .or_else(|| fll::SNORMS.iter().find(|(n, _)| *n == name).map(|(_, s)| *s))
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
