//! Reading the FuzzyLite Language (FLL) into an [`Engine`].
//!
//! FLL is line based: `key: value`, `#` starts a comment; `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:` open sections whose settings follow. Reading never
//! stops at the first problem: every line is read, each problem is a diagnostic on its line,
//! and an engine is returned only when there is no error. Names and semantics follow fuzzylite
//! 6–8 and pyfuzzylite 8 (docs/interop.md); FLL 5's `accumulation:` is read as `aggregation:`.
//! Takagi-Sugeno outputs (`Constant`, `Linear` terms, `WeightedAverage`/`WeightedSum`) are errors,
//! or with [`ImportOptions::skip_takagi_sugeno`] warnings and left out.

use std::ops::Range;

use super::codes::InteropCode as C;
use super::expr;
use super::ir::*;
use super::text::{did_you_mean, number, words};
use super::{ImportOptions, rules};
use crate::diagnostic::{Diagnostic, Diagnostics, Severity};
use crate::math::MathExpr;
use crate::membership::Shape;
use crate::operators::{SNorm, TNorm};
use crate::plan::{Activation, Comparator, Compat, FlatDefuzzifier};
use crate::source::{FileId, Span};

/// One `key: value` line.
struct Entry<'t> {
    key: &'t str,
    key_span: Range<usize>,
    value: &'t str,
    /// Byte offset of `value` in the file.
    value_at: usize,
    line: Range<usize>,
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Engine,
    Input,
    Output,
    Block,
}

struct Section<'t> {
    kind: Kind,
    header: Entry<'t>,
    entries: Vec<Entry<'t>>,
    /// A line of the section was malformed or unknown: what it may have said is not missing.
    broken: bool,
}

const INPUT_KEYS: [&str; 5] = ["description", "enabled", "range", "lock-range", "term"];

/// The documented settings first (the help lists those), then FLL 5's names.
const OUTPUT_KEYS: [&str; 11] = [
    "description",
    "enabled",
    "range",
    "lock-range",
    "aggregation",
    "defuzzifier",
    "default",
    "lock-previous",
    "term",
    "accumulation",
    "lock-valid",
];

/// fuzzylite's t-norm class names.
pub const TNORMS: &[(&str, TNorm)] = &[
    ("Minimum", TNorm::Min),
    ("AlgebraicProduct", TNorm::Product),
    ("BoundedDifference", TNorm::BoundedDifference),
    ("DrasticProduct", TNorm::DrasticProduct),
    ("EinsteinProduct", TNorm::EinsteinProduct),
    ("HamacherProduct", TNorm::HamacherProduct),
    ("NilpotentMinimum", TNorm::NilpotentMinimum),
];

/// fuzzylite's s-norm class names.
pub const SNORMS: &[(&str, SNorm)] = &[
    ("Maximum", SNorm::Max),
    ("AlgebraicSum", SNorm::AlgebraicSum),
    ("BoundedSum", SNorm::BoundedSum),
    ("DrasticSum", SNorm::DrasticSum),
    ("EinsteinSum", SNorm::EinsteinSum),
    ("HamacherSum", SNorm::HamacherSum),
    ("NilpotentMaximum", SNorm::NilpotentMaximum),
    ("NormalizedSum", SNorm::NormalizedSum),
    ("UnboundedSum", SNorm::UnboundedSum),
];

pub fn tnorm_name(t: TNorm) -> &'static str {
    TNORMS.iter().find(|(_, x)| *x == t).map_or("Minimum", |(n, _)| n)
}

pub fn snorm_name(s: SNorm) -> &'static str {
    SNORMS.iter().find(|(_, x)| *x == s).map_or("Maximum", |(n, _)| n)
}

/// Term types: name, number of parameters (without the optional height).
const TERM_TYPES: &[(&str, usize)] = &[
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

/// A shape from a numeric term type and its parameters (already counted).
pub fn numeric_shape(ty: &str, p: &[f64]) -> Option<Shape> {
    Some(match ty {
        "Triangle" => Shape::Triangle { a: p[0], b: p[1], c: p[2] },
        "Trapezoid" => Shape::Trapezoid { a: p[0], b: p[1], c: p[2], d: p[3] },
        "Rectangle" => Shape::Rectangle { a: p[0], b: p[1] },
        "Ramp" => Shape::Ramp { start: p[0], end: p[1] },
        "Gaussian" => Shape::Gaussian { mean: p[0], sd: p[1] },
        "GaussianProduct" => Shape::GaussianProduct { mean_a: p[0], sd_a: p[1], mean_b: p[2], sd_b: p[3] },
        "Bell" => Shape::Bell { center: p[0], width: p[1], slope: p[2] },
        "Sigmoid" => Shape::Sigmoid { inflection: p[0], slope: p[1] },
        "SigmoidDifference" => {
            Shape::SigmoidDifference { left: p[0], rising: p[1], falling: p[2], right: p[3] }
        }
        "SigmoidProduct" => Shape::SigmoidProduct { left: p[0], rising: p[1], falling: p[2], right: p[3] },
        "SShape" => Shape::SShape { start: p[0], end: p[1] },
        "ZShape" => Shape::ZShape { start: p[0], end: p[1] },
        "PiShape" => Shape::PiShape { a: p[0], b: p[1], c: p[2], d: p[3] },
        "Cosine" => Shape::Cosine { center: p[0], width: p[1] },
        "Concave" => Shape::Concave { inflection: p[0], end: p[1] },
        "Spike" => Shape::Spike { center: p[0], width: p[1] },
        "Binary" => Shape::Binary { start: p[0], direction: p[1] },
        "Arc" => Shape::Arc { start: p[0], end: p[1] },
        "SemiEllipse" => Shape::SemiEllipse { start: p[0], end: p[1] },
        _ => return None,
    })
}

fn all_term_types() -> impl Iterator<Item = &'static str> {
    TERM_TYPES.iter().map(|(n, _)| *n).chain(["Discrete", "Function", "Constant", "Linear"])
}

struct Reader<'t, 'd> {
    file: FileId,
    options: &'t ImportOptions,
    diags: &'d mut Diagnostics,
}

/// Reads an FLL engine. `None` when there was an error (all of them are in `diags`).
pub fn read(text: &str, file: FileId, options: &ImportOptions, diags: &mut Diagnostics) -> Option<Engine> {
    let had_errors = diags.has_errors();
    let mut r = Reader { file, options, diags };
    let sections = r.sections(text);
    let engine = r.engine(&sections);
    (!r.diags.has_errors() && !had_errors).then_some(engine)
}

impl Reader<'_, '_> {
    fn span(&self, r: Range<usize>) -> Span {
        Span::new(self.file, r)
    }

    fn error(&mut self, code: C, message: impl Into<String>, at: Range<usize>, label: impl Into<String>) {
        let d = code.error(message, self.span(at), label);
        self.diags.push(d);
    }

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn sections<'t>(&mut self, text: &'t str) -> Vec<Section<'t>> {
        let mut sections: Vec<Section<'t>> = Vec::new();
        let mut offset = 0;
        for raw in text.split_inclusive('\n') {
            let start = offset;
            offset += raw.len();
            let content = raw.split('#').next().unwrap_or("");
            let trimmed_start = content.len() - content.trim_start().len();
            let line = content.trim();
            if line.is_empty() {
                continue;
            }
            let at = start + trimmed_start;
            let range = at..at + line.len();
            let Some(colon) = line.find(':') else {
                self.error(C::Syntax, format!("expected `key: value`, found `{line}`"), range, "no `:`");
                if let Some(s) = sections.last_mut() {
                    s.broken = true;
                }
                continue;
            };
            let key = line[..colon].trim_end();
            let after = &line[colon + 1..];
            let value = after.trim();
            let value_at = at + colon + 1 + (after.len() - after.trim_start().len());
            let entry = Entry { key, key_span: at..at + key.len(), value, value_at, line: range };
            let kind = match key {
                "Engine" => Some(Kind::Engine),
                "InputVariable" => Some(Kind::Input),
                "OutputVariable" => Some(Kind::Output),
                "RuleBlock" => Some(Kind::Block),
                _ => None,
            };
            match (kind, sections.last_mut()) {
                (Some(kind), _) => {
                    sections.push(Section { kind, header: entry, entries: Vec::new(), broken: false })
                }
                (None, Some(s)) => s.entries.push(entry),
                (None, None) => {
                    let message = format!(
                        "`{key}` before any `Engine:`, `InputVariable:`, `OutputVariable:` or `RuleBlock:`"
                    );
                    self.error(C::Syntax, message, entry.key_span, "outside a section");
                }
            }
        }
        sections
    }

    fn engine(&mut self, sections: &[Section<'_>]) -> Engine {
        let mut engine = Engine {
            name: String::new(),
            description: None,
            inputs: Vec::new(),
            outputs: Vec::new(),
            blocks: Vec::new(),
            compat: self.options.compat,
        };
        // Variables first: rules may name variables declared after their block.
        let mut outputs: Vec<(Output, bool)> = Vec::new();
        for s in sections {
            match s.kind {
                Kind::Engine => {
                    engine.name = s.header.value.to_string();
                    for e in &s.entries {
                        match e.key {
                            "description" => engine.description = Some(e.value.to_string()),
                            _ => self.unknown_key(e, "Engine", &["description"]),
                        }
                    }
                }
                Kind::Input => {
                    let v = self.variable(s, false);
                    engine.inputs.push(v.var);
                }
                Kind::Output => outputs.push(self.output(s)),
                Kind::Block => {}
            }
        }
        self.check_names(&engine.inputs, outputs.iter().map(|(o, _)| &o.var));
        let dropped: Vec<usize> =
            outputs.iter().enumerate().filter(|(_, (_, ts))| *ts).map(|(i, _)| i).collect();
        let dropped_names: Vec<String> = dropped.iter().map(|i| outputs[*i].0.var.name.clone()).collect();
        engine.outputs = outputs.into_iter().filter(|(_, ts)| !ts).map(|(o, _)| o).collect();
        for s in sections.iter().filter(|s| s.kind == Kind::Block) {
            if let Some(b) = self.block(s, &engine, &dropped_names) {
                engine.blocks.push(b);
            }
        }
        engine
    }

    fn check_names<'a>(&mut self, inputs: &'a [Variable], outputs: impl Iterator<Item = &'a Variable>) {
        let all: Vec<&Variable> = inputs.iter().chain(outputs).collect();
        for (i, v) in all.iter().enumerate() {
            if let Some(first) = all[..i].iter().find(|w| w.name == v.name) {
                if let (Some(here), Some(there)) = (v.span, first.span) {
                    let d = C::Duplicate
                        .error(
                            format!("variable `{}` is declared twice", v.name),
                            here,
                            "declared again here",
                        )
                        .with_label(there, "first declared here");
                    self.push(d);
                }
            }
            for (k, t) in v.terms.iter().enumerate() {
                if let Some(first) = v.terms[..k].iter().find(|u| u.name == t.name) {
                    if let (Some(here), Some(there)) = (t.span, first.span) {
                        let d = C::Duplicate
                            .error(
                                format!("`{}` has two terms named `{}`", v.name, t.name),
                                here,
                                "again here",
                            )
                            .with_label(there, "first here");
                        self.push(d);
                    }
                }
            }
        }
    }

    /// Whether a section has a setting that is not one of its kind's.
    fn unknown_keys(&self, s: &Section<'_>, output: bool) -> bool {
        let known: &[&str] = if output { &OUTPUT_KEYS } else { &INPUT_KEYS };
        s.entries.iter().any(|e| !known.contains(&e.key))
    }

    fn unknown_key(&mut self, e: &Entry<'_>, section: &str, keys: &[&str]) {
        let mut d = C::BadOperator.error(
            format!("`{}` is not a setting of `{section}`", e.key),
            self.span(e.key_span.clone()),
            "unknown setting",
        );
        d.help = did_you_mean(e.key, keys.iter().copied())
            .or_else(|| Some(format!("the settings of `{section}` are {}", keys.join(", "))));
        self.push(d);
    }

    /// Warns when a setting is given twice (fuzzylite keeps the last).
    fn once(&mut self, seen: &mut Vec<(String, Range<usize>)>, e: &Entry<'_>) {
        if let Some((_, first)) = seen.iter().find(|(k, _)| k == e.key) {
            let d = C::RepeatedSetting
                .warning(
                    format!("`{}` is given twice; the last one counts", e.key),
                    self.span(e.key_span.clone()),
                    "again here",
                )
                .with_label(self.span(first.clone()), "first here");
            self.push(d);
        } else if e.key != "term" && e.key != "rule" {
            seen.push((e.key.to_string(), e.key_span.clone()));
        }
    }

    fn name_of(&mut self, header: &Entry<'_>, what: &str) -> String {
        let name = header.value;
        if name.is_empty() || !super::text::is_identifier(name) {
            if name.is_empty() {
                self.error(
                    C::Syntax,
                    format!("{what} without a name"),
                    header.line.clone(),
                    "expected a name",
                );
            } else {
                let at = header.value_at..header.value_at + name.len();
                self.error(C::Syntax, format!("`{name}` is not a name"), at, "letters, digits and `_` only");
            }
        }
        name.to_string()
    }

    fn boolean(&mut self, e: &Entry<'_>) -> bool {
        match e.value {
            "true" => true,
            "false" => false,
            v => {
                self.error(
                    C::Syntax,
                    format!("expected `true` or `false`, found `{v}`"),
                    self.value_range(e),
                    "not a boolean",
                );
                false
            }
        }
    }

    fn value_range(&self, e: &Entry<'_>) -> Range<usize> {
        let end = e.value_at + e.value.len();
        if e.value.is_empty() { e.line.clone() } else { e.value_at..end }
    }

    fn num(&mut self, word: &str, at: Range<usize>) -> Option<f64> {
        let x = number(word);
        if x.is_none() {
            self.error(C::BadParameter, format!("`{word}` is not a number"), at, "expected a number");
        }
        x
    }

    /// An input or output variable's common settings; returns also the output settings' entries.
    fn variable(&mut self, s: &Section<'_>, output: bool) -> OutputParts {
        let name = self.name_of(&s.header, "a variable");
        let at = s.header.value_at..s.header.value_at + s.header.value.len().max(1);
        let mut var = Variable {
            name,
            span: Some(self.span(at.clone())),
            description: None,
            enabled: true,
            min: f64::NAN,
            max: f64::NAN,
            lock_range: false,
            terms: Vec::new(),
        };
        let mut parts = OutputParts { var: var.clone(), rest: Vec::new(), takagi_sugeno: Vec::new() };
        let mut seen = Vec::new();
        let mut range_seen = false;
        for (i, e) in s.entries.iter().enumerate() {
            self.once(&mut seen, e);
            match e.key {
                "description" => var.description = Some(e.value.to_string()),
                "enabled" => var.enabled = self.boolean(e),
                "lock-range" => var.lock_range = self.boolean(e),
                "range" => {
                    range_seen = true;
                    let w = words(e.value, e.value_at);
                    if w.len() != 2 {
                        self.error(
                            C::BadRange,
                            "expected `range: MIN MAX`",
                            self.value_range(e),
                            "two numbers",
                        );
                        continue;
                    }
                    let (lo, hi) = (self.num(w[0].0, w[0].1.clone()), self.num(w[1].0, w[1].1.clone()));
                    if let (Some(lo), Some(hi)) = (lo, hi) {
                        if lo >= hi || !lo.is_finite() || !hi.is_finite() {
                            self.error(
                                C::BadRange,
                                format!("range [{lo}, {hi}] is empty or not finite"),
                                self.value_range(e),
                                "min must be below max, both finite",
                            );
                        }
                        var.min = lo;
                        var.max = hi;
                    }
                }
                "term" => match self.term(e, output) {
                    Some((t, ts)) => {
                        if let (Some(ty), true) = (words(e.value, e.value_at).get(1), ts) {
                            parts.takagi_sugeno.push((self.span(ty.1.clone()), ty.0.to_string()));
                        }
                        var.terms.push(t);
                    }
                    // Reported; its name stays known so rules naming it add no second error.
                    None => var.terms.extend(placeholder(e.value, e.value_at, self.file)),
                },
                _ if output => parts.rest.push(i),
                _ => self.unknown_key(e, "InputVariable", &INPUT_KEYS),
            }
        }
        let broken = s.broken || self.unknown_keys(s, output);
        if !range_seen && !broken {
            self.error(
                C::BadRange,
                format!("`{}` has no `range:`", var.name),
                at.clone(),
                "declared without a range",
            );
        }
        if var.terms.is_empty() && !broken {
            self.error(C::BadRange, format!("`{}` has no terms", var.name), at, "declared without `term:`s");
        }
        parts.var = var;
        parts
    }

    /// A term, and whether it is a Takagi-Sugeno one.
    fn term(&mut self, e: &Entry<'_>, output: bool) -> Option<(Term, bool)> {
        let w = words(e.value, e.value_at);
        if w.len() < 2 {
            self.error(
                C::BadTerm,
                "expected `term: NAME TYPE PARAMETERS`",
                self.value_range(e),
                "incomplete term",
            );
            return None;
        }
        let (name, name_at) = (w[0].0, w[0].1.clone());
        let (ty, ty_at) = (w[1].0, w[1].1.clone());
        if !super::text::is_identifier(name) {
            self.error(
                C::Syntax,
                format!("`{name}` is not a term name"),
                name_at.clone(),
                "letters, digits and `_` only",
            );
        }
        let span = Some(self.span(name_at.clone()));
        let rest = &w[2..];
        let params_at = rest.first().map_or(ty_at.end..ty_at.end, |f| f.1.start..rest[rest.len() - 1].1.end);
        let term = |shape: Shape, height: f64| Term { name: name.to_string(), span, shape, height };
        match ty {
            "Function" => {
                let text_at = w[2..].first().map_or(ty_at.end, |f| f.1.start);
                let formula = &e.value[text_at - e.value_at..];
                match expr::parse(formula, text_at, false) {
                    Ok(expr) => Some((term(Shape::Function { expr }, 1.0), false)),
                    Err((message, at)) => {
                        let code =
                            if message.contains("read only `x`") { C::Unsupported } else { C::BadParameter };
                        self.error(code, message, at, "in this formula");
                        None
                    }
                }
            }
            // Reported once per output (`output`); a placeholder keeps the name known to rules.
            "Constant" | "Linear" if output => Some((term(Shape::Singleton { x: 0.0 }, 1.0), true)),
            "Constant" => {
                let p = self.params(rest)?;
                if p.len() != 1 {
                    self.error(
                        C::BadTerm,
                        format!("`Constant` takes 1 parameter, found {}", p.len()),
                        params_at,
                        "parameters",
                    );
                    return None;
                }
                Some((term(Shape::Function { expr: MathExpr::Const(p[0]) }, 1.0), false))
            }
            "Linear" => {
                self.error(
                    C::Unsupported,
                    "`Linear` terms of input variables read other inputs; not supported",
                    ty_at,
                    "Linear term",
                );
                None
            }
            "Discrete" => {
                let p = self.params(rest)?;
                let (pairs, height) =
                    if p.len() % 2 == 1 { (&p[..p.len() - 1], p[p.len() - 1]) } else { (&p[..], 1.0) };
                if pairs.is_empty() {
                    self.error(
                        C::BadTerm,
                        "`Discrete` needs at least one `x y` pair",
                        params_at,
                        "no points",
                    );
                    return None;
                }
                let points: Vec<(f64, f64)> = pairs.chunks(2).map(|c| (c[0], c[1])).collect();
                if points.windows(2).any(|w| w[0].0 > w[1].0 || w[0].0.is_nan() || w[1].0.is_nan()) {
                    self.error(
                        C::BadParameter,
                        "the points of a `Discrete` term must be sorted by x",
                        params_at,
                        "not sorted",
                    );
                    return None;
                }
                if points.iter().any(|(x, y)| !x.is_finite() || !y.is_finite()) {
                    self.error(
                        C::BadParameter,
                        "the points of a `Discrete` term must be finite",
                        params_at,
                        "not finite",
                    );
                    return None;
                }
                Some((term(Shape::Points { points }, height), false))
            }
            _ => {
                let Some(&(_, n)) = TERM_TYPES.iter().find(|(t, _)| *t == ty) else {
                    let mut d =
                        C::BadTerm.error(format!("unknown term type `{ty}`"), self.span(ty_at), "unknown");
                    d.help = did_you_mean(ty, all_term_types());
                    self.push(d);
                    return None;
                };
                let p = self.params(rest)?;
                if p.len() != n && p.len() != n + 1 {
                    let message = format!(
                        "`{ty}` takes {n} parameters (or {} with a height), found {}",
                        n + 1,
                        p.len()
                    );
                    self.error(C::BadTerm, message, params_at, "parameters");
                    return None;
                }
                let height = if p.len() == n + 1 { p[n] } else { 1.0 };
                let shape = numeric_shape(ty, &p[..n])?;
                Some((term(shape, height), false))
            }
        }
    }

    fn params(&mut self, rest: &[(&str, Range<usize>)]) -> Option<Vec<f64>> {
        let mut out = Vec::with_capacity(rest.len());
        let mut ok = true;
        for (w, at) in rest {
            match self.num(w, at.clone()) {
                Some(x) => out.push(x),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A Takagi-Sugeno problem: an error, or a warning when such outputs are skipped.
    fn takagi_sugeno(&mut self, mut d: Diagnostic) {
        if self.options.skip_takagi_sugeno {
            d.severity = Severity::Warning;
            d.message = d.message.replace("; fzb imports Mamdani outputs only", ": left out");
        } else {
            d.help = Some("evaluate the engine's Mamdani outputs alone with `--skip-takagi-sugeno`".into());
        }
        self.push(d);
    }

    /// An output variable, and whether it is left out as Takagi-Sugeno.
    fn output(&mut self, s: &Section<'_>) -> (Output, bool) {
        let parts = self.variable(s, true);
        let mut out = Output {
            var: parts.var,
            aggregation: None,
            defuzzifier: Defuzzifier {
                kind: FlatDefuzzifier::Centroid,
                resolution: self.default_resolution(),
                sampling: Sampling::Midpoint,
            },
            default: f64::NAN,
            lock_previous: false,
        };
        let mut ts = parts.takagi_sugeno;
        let mut defuzzifier_seen = false;
        for &i in &parts.rest {
            let e = &s.entries[i];
            match e.key {
                "aggregation" | "accumulation" => out.aggregation = self.snorm(e),
                "default" => {
                    if let Some(x) = self.num(e.value, self.value_range(e)) {
                        out.default = x;
                    }
                }
                "lock-previous" => out.lock_previous = self.boolean(e),
                "lock-valid" => {
                    let _ = self.boolean(e); // fuzzylite 5: the same as lock-previous
                    out.lock_previous = e.value == "true";
                }
                "defuzzifier" => {
                    defuzzifier_seen = true;
                    match self.defuzzifier(e) {
                        Some(Ok(d)) => out.defuzzifier = d,
                        Some(Err(at)) => ts.push((
                            self.span(at),
                            e.value.split_whitespace().next().unwrap_or("").to_string(),
                        )),
                        None => {}
                    }
                }
                _ => self.unknown_key(e, "OutputVariable", &OUTPUT_KEYS[..9]),
            }
        }
        let takagi_sugeno = !ts.is_empty();
        if takagi_sugeno {
            let what: Vec<String> = ts.iter().map(|(_, w)| format!("`{w}`")).collect();
            let mut what = what.clone();
            what.dedup();
            let message = format!(
                "output `{}` is Takagi-Sugeno ({}); fzb imports Mamdani outputs only",
                out.var.name,
                what.join(", ")
            );
            let mut d = C::TakagiSugeno.error(message, ts[0].0, "Takagi-Sugeno");
            for (span, _) in &ts[1..] {
                d = d.with_label(*span, "");
            }
            self.takagi_sugeno(d);
        }
        if !defuzzifier_seen && !takagi_sugeno && !s.broken && !self.unknown_keys(s, true) {
            let at = out.var.span.map_or(s.header.line.clone(), |sp| sp.range());
            self.error(
                C::MissingOperator,
                format!("`{}` has no `defuzzifier:`", out.var.name),
                at,
                "declared without a defuzzifier",
            );
        }
        (out, takagi_sugeno)
    }

    fn default_resolution(&self) -> u32 {
        match self.options.compat {
            Compat::Fuzzylite6 => 100,
            Compat::Fuzzylite8 => 1000,
        }
    }

    /// `Some(Err(at))`: a Takagi-Sugeno defuzzifier there.
    fn defuzzifier(&mut self, e: &Entry<'_>) -> Option<Result<Defuzzifier, Range<usize>>> {
        let w = words(e.value, e.value_at);
        let Some((name, at)) = w.first().cloned() else {
            self.error(C::MissingOperator, "expected a defuzzifier", e.line.clone(), "empty");
            return None;
        };
        let kind = match name {
            "Centroid" => FlatDefuzzifier::Centroid,
            "Bisector" => FlatDefuzzifier::Bisector,
            "MeanOfMaximum" => FlatDefuzzifier::MeanOfMaximum,
            "SmallestOfMaximum" => FlatDefuzzifier::SmallestOfMaximum,
            "LargestOfMaximum" => FlatDefuzzifier::LargestOfMaximum,
            "WeightedAverage" | "WeightedSum" => return Some(Err(at)),
            "none" => {
                self.error(C::MissingOperator, "a Mamdani output needs a defuzzifier", at, "`none`");
                return None;
            }
            _ => {
                let names = [
                    "Centroid",
                    "Bisector",
                    "MeanOfMaximum",
                    "SmallestOfMaximum",
                    "LargestOfMaximum",
                    "WeightedAverage",
                    "WeightedSum",
                ];
                let mut d =
                    C::BadOperator.error(format!("unknown defuzzifier `{name}`"), self.span(at), "unknown");
                d.help = did_you_mean(name, names);
                self.push(d);
                return None;
            }
        };
        let resolution = match w.get(1) {
            None => self.default_resolution(),
            Some((r, at)) => match r.parse::<u32>() {
                Ok(n) if (1..=10_000_000).contains(&n) => n,
                _ => {
                    self.error(
                        C::BadParameter,
                        format!("resolution `{r}` is not a whole number from 1 to 10000000"),
                        at.clone(),
                        "resolution",
                    );
                    return None;
                }
            },
        };
        if let Some((_, at)) = w.get(2) {
            self.error(
                C::Syntax,
                "expected `defuzzifier: NAME [RESOLUTION]`",
                at.start..w[w.len() - 1].1.end,
                "unexpected",
            );
        }
        Some(Ok(Defuzzifier { kind, resolution, sampling: Sampling::Midpoint }))
    }

    fn tnorm(&mut self, e: &Entry<'_>) -> Option<TNorm> {
        match e.value {
            "none" | "" => None,
            v => match TNORMS.iter().find(|(n, _)| *n == v) {
                Some((_, t)) => Some(*t),
                None => {
                    let mut d = C::BadOperator.error(
                        format!("unknown t-norm `{v}`"),
                        self.span(self.value_range(e)),
                        "unknown",
                    );
                    d.help = did_you_mean(v, TNORMS.iter().map(|(n, _)| *n)).or_else(|| {
                        Some(format!(
                            "the t-norms are {}",
                            TNORMS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
                        ))
                    });
                    self.push(d);
                    None
                }
            },
        }
    }

    fn snorm(&mut self, e: &Entry<'_>) -> Option<SNorm> {
        match e.value {
            "none" | "" => None,
            v => match SNORMS.iter().find(|(n, _)| *n == v) {
                Some((_, s)) => Some(*s),
                None => {
                    let mut d = C::BadOperator.error(
                        format!("unknown s-norm `{v}`"),
                        self.span(self.value_range(e)),
                        "unknown",
                    );
                    d.help = did_you_mean(v, SNORMS.iter().map(|(n, _)| *n)).or_else(|| {
                        Some(format!(
                            "the s-norms are {}",
                            SNORMS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
                        ))
                    });
                    self.push(d);
                    None
                }
            },
        }
    }

    fn activation(&mut self, e: &Entry<'_>) -> Activation {
        let w = words(e.value, e.value_at);
        let Some((name, at)) = w.first().cloned() else { return Activation::General };
        let args: Vec<(&str, Range<usize>)> = w[1..].to_vec();
        let whole = |w: &str| w.parse::<u32>().ok();
        let bad = |r: &mut Self, message: &str| {
            let at = args.first().map_or(at.clone(), |a| a.1.start..args[args.len() - 1].1.end);
            r.error(C::BadParameter, message.to_string(), at, "parameters");
        };
        match name {
            "none" | "General" => {
                if !args.is_empty() {
                    bad(self, "`General` takes no parameters");
                }
                Activation::General
            }
            "Proportional" => {
                if !args.is_empty() {
                    bad(self, "`Proportional` takes no parameters");
                }
                Activation::Proportional
            }
            "First" | "Last" => {
                let (rules, threshold) = match args.as_slice() {
                    [] => (Some(1), Some(0.0)),
                    [(n, _)] => (whole(n), Some(0.0)),
                    [(n, _), (t, _)] => (whole(n), number(t)),
                    _ => (None, None),
                };
                match (rules, threshold) {
                    (Some(rules), Some(threshold)) if name == "First" => {
                        Activation::First { rules, threshold }
                    }
                    (Some(rules), Some(threshold)) => Activation::Last { rules, threshold },
                    _ => {
                        bad(self, &format!("expected `{name} [RULES [THRESHOLD]]`"));
                        Activation::General
                    }
                }
            }
            "Highest" | "Lowest" => {
                let rules = match args.as_slice() {
                    [] => Some(1),
                    [(n, _)] => whole(n),
                    _ => None,
                };
                match rules {
                    Some(rules) if name == "Highest" => Activation::Highest { rules },
                    Some(rules) => Activation::Lowest { rules },
                    None => {
                        bad(self, &format!("expected `{name} [RULES]`"));
                        Activation::General
                    }
                }
            }
            "Threshold" => {
                let parsed = match args.as_slice() {
                    [] => Some((Comparator::Greater, 0.0)),
                    [(c, _), (t, _)] => {
                        Comparator::ALL.iter().find(|x| x.symbol() == *c).copied().zip(number(t))
                    }
                    _ => None,
                };
                match parsed {
                    Some((comparator, threshold)) => Activation::Threshold { comparator, threshold },
                    None => {
                        bad(
                            self,
                            "expected `Threshold COMPARATOR VALUE` (comparator `<`, `<=`, `==`, `!=`, `>=` or `>`)",
                        );
                        Activation::General
                    }
                }
            }
            _ => {
                let names = ["General", "First", "Last", "Highest", "Lowest", "Proportional", "Threshold"];
                let mut d = C::BadOperator.error(
                    format!("unknown activation method `{name}`"),
                    self.span(at),
                    "unknown",
                );
                d.help = did_you_mean(name, names)
                    .or_else(|| Some(format!("the activation methods are {}", names.join(", "))));
                self.push(d);
                Activation::General
            }
        }
    }

    fn block(&mut self, s: &Section<'_>, engine: &Engine, dropped: &[String]) -> Option<RuleBlock> {
        let at = if s.header.value.is_empty() {
            s.header.key_span.clone()
        } else {
            s.header.value_at..s.header.value_at + s.header.value.len()
        };
        let mut b = RuleBlock {
            name: s.header.value.to_string(),
            span: Some(self.span(at)),
            description: None,
            enabled: true,
            conjunction: None,
            disjunction: None,
            implication: None,
            activation: Activation::General,
            rules: Vec::new(),
        };
        let mut seen = Vec::new();
        let mut rule_entries = Vec::new();
        for e in &s.entries {
            self.once(&mut seen, e);
            match e.key {
                "description" => b.description = Some(e.value.to_string()),
                "enabled" => b.enabled = self.boolean(e),
                "conjunction" => b.conjunction = self.tnorm(e),
                "disjunction" => b.disjunction = self.snorm(e),
                "implication" => b.implication = self.tnorm(e),
                "activation" => {
                    // fuzzylite 5 named the implication `activation`.
                    match TNORMS.iter().find(|(n, _)| *n == e.value) {
                        Some((_, t)) if b.implication.is_none() => b.implication = Some(*t),
                        _ => b.activation = self.activation(e),
                    }
                }
                "rule" => rule_entries.push(e),
                _ => self.unknown_key(
                    e,
                    "RuleBlock",
                    &[
                        "description",
                        "enabled",
                        "conjunction",
                        "disjunction",
                        "implication",
                        "activation",
                        "rule",
                    ],
                ),
            }
        }
        for e in rule_entries {
            let ctx = rules::Context { file: self.file, engine, dropped, fcl: false };
            match rules::parse_rule(e.value, e.value_at, &ctx, self.diags) {
                Some(rules::Parsed::Rule(mut rule)) => {
                    rule.span = Some(self.span(e.line.clone()));
                    rules::check_operators(&rule, &b, engine, self.diags);
                    b.rules.push(rule);
                }
                Some(rules::Parsed::Dropped) | None => {}
            }
        }
        Some(b)
    }
}

/// A term that failed to read, kept by name (the engine is not returned anyway).
pub fn placeholder(value: &str, at: usize, file: FileId) -> Option<Term> {
    let (name, r) = words(value, at).into_iter().next()?;
    Some(Term {
        name: name.to_string(),
        span: Some(Span::new(file, r)),
        shape: Shape::Singleton { x: 0.0 },
        height: 1.0,
    })
}

/// What `variable` returns: the variable, the entries it left for the output settings, and its
/// Takagi-Sugeno terms (span of the type, the type).
struct OutputParts {
    var: Variable,
    rest: Vec<usize>,
    takagi_sugeno: Vec<(Span, String)>,
}
