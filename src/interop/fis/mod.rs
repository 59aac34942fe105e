//! Reading MATLAB Fuzzy Logic Toolbox files (`.fis`) into an [`Engine`], as fuzzylite reads them.
//!
//! A FIS file is line based: sections `[System]`, `[Input1]…`, `[Output1]…`, `[Rules]`; `key=value`
//! lines (strings quoted `'…'`, ranges `[min max]`, terms `MFk='name':'type',[params]`); `%` and
//! `#` start comment lines. One set of operators (`AndMethod`, `OrMethod`, `ImpMethod`,
//! `AggMethod`, `DefuzzMethod`) serves every rule and output. A rule is `in… , out… (weight) :
//! connective`: per variable the term number (0: not in the rule, negative: `not`), fuzzylite's
//! fractional codes for hedges (`.01` seldom, `.05` somewhat, `.2` very, `.3` extremely, `.4` very
//! very, `.99` any), connective 1 `and`, 2 `or`. Sugeno outputs (`wtaver`, `wtsum`) weigh every
//! rule's activation on its own (MATLAB's semantics; `AggMethod` is not used for them); their
//! type (Takagi-Sugeno or Tsukamoto) comes from the terms as fuzzylite's `Automatic`. What FIS
//! cannot say (defaults, locks, resolutions, chaining, several rule blocks) takes fuzzylite's
//! defaults. Every problem is a diagnostic on its line; an engine is returned only without
//! errors. Writing: `write.rs`. docs/interop.md, "FIS".

pub(super) mod write;

use std::ops::Range;

use super::ImportOptions;
use super::codes::InteropCode as C;
use super::expr;
use super::ir::*;
use super::text::{did_you_mean, linear_count, number, parameter_count};
use super::vocab;
use crate::diagnostic::Diagnostics;
use crate::math::MathExpr;
use crate::membership::{Shape, ShapeKind};
use crate::operators::{Hedge, SNorm, TNorm};
use crate::plan::{Activation, Compat, FlatDefuzzifier, Weighted};
use crate::source::{FileId, Span};

/// FIS membership function types: name, fuzzylite term type, and the FIS order of its
/// parameters as indices into the fuzzylite parameters.
const MFS: &[(&str, &str, &[usize])] = &[
    ("trimf", "Triangle", &[0, 1, 2]),
    ("trapmf", "Trapezoid", &[0, 1, 2, 3]),
    ("gaussmf", "Gaussian", &[1, 0]),
    ("gauss2mf", "GaussianProduct", &[1, 0, 3, 2]),
    ("gbellmf", "Bell", &[1, 2, 0]),
    ("sigmf", "Sigmoid", &[1, 0]),
    ("dsigmf", "SigmoidDifference", &[1, 0, 2, 3]),
    ("psigmf", "SigmoidProduct", &[1, 0, 2, 3]),
    ("pimf", "PiShape", &[0, 1, 2, 3]),
    ("smf", "SShape", &[0, 1]),
    ("zmf", "ZShape", &[0, 1]),
    ("cosinemf", "Cosine", &[0, 1]),
    ("concavemf", "Concave", &[0, 1]),
    ("rampmf", "Ramp", &[0, 1]),
    ("rectmf", "Rectangle", &[0, 1]),
    ("spikemf", "Spike", &[0, 1]),
    ("binarymf", "Binary", &[0, 1]),
];

/// The other types: points, and the terms of Sugeno outputs.
const OTHER_MFS: [&str; 4] = ["discretemf", "constant", "linear", "function"];

/// fuzzylite's codes of hedges in a rule's fractional part.
const HEDGE_CODES: [(f64, &[Hedge]); 6] = [
    (0.01, &[Hedge::Seldom]),
    (0.05, &[Hedge::Somewhat]),
    (0.2, &[Hedge::Very]),
    (0.3, &[Hedge::Extremely]),
    (0.4, &[Hedge::Very, Hedge::Very]),
    (0.99, &[Hedge::Any]),
];

/// FIS defuzzifiers (`None`: weighted, average or sum).
const DEFUZZ_NAMES: [(&str, Option<FlatDefuzzifier>); 7] = [
    ("centroid", Some(FlatDefuzzifier::Centroid)),
    ("bisector", Some(FlatDefuzzifier::Bisector)),
    ("mom", Some(FlatDefuzzifier::MeanOfMaximum)),
    ("som", Some(FlatDefuzzifier::SmallestOfMaximum)),
    ("lom", Some(FlatDefuzzifier::LargestOfMaximum)),
    ("wtaver", None),
    ("wtsum", None),
];

/// One `key=value` line.
struct Line<'t> {
    key: &'t str,
    value: &'t str,
    /// Byte offset of `value`.
    at: usize,
    line: Range<usize>,
}

struct Section<'t> {
    name: &'t str,
    header: Range<usize>,
    lines: Vec<Line<'t>>,
}

struct Reader<'d> {
    file: FileId,
    diags: &'d mut Diagnostics,
}

/// A variable section read: the variable, and its declared number of terms.
struct Var {
    var: Variable,
    declared: Option<(usize, Range<usize>)>,
}

/// Reads a FIS file. `None` when there was an error (all of them are in `diags`).
pub(super) fn read(
    text: &str,
    file: FileId,
    options: &ImportOptions,
    diags: &mut Diagnostics,
) -> Option<Engine> {
    let had_errors = diags.has_errors();
    let mut r = Reader { file, diags };
    let sections = r.sections(text);
    let engine = r.engine(&sections, options);
    (!r.diags.has_errors() && !had_errors).then_some(engine)
}

/// A quoted string's content (`'name'`), or the text itself.
fn unquote(v: &str) -> &str {
    v.strip_prefix('\'').and_then(|s| s.strip_suffix('\'')).unwrap_or(v)
}

impl Reader<'_> {
    fn span(&self, r: Range<usize>) -> Span {
        Span::new(self.file, r)
    }

    fn error(&mut self, code: C, message: impl Into<String>, at: Range<usize>, label: impl Into<String>) {
        let d = code.error(message, self.span(at), label);
        self.diags.push(d);
    }

    fn sections<'t>(&mut self, text: &'t str) -> Vec<Section<'t>> {
        let mut out: Vec<Section<'t>> = Vec::new();
        let mut offset = 0;
        for raw in text.split_inclusive('\n') {
            let start = offset;
            offset += raw.len();
            let lead = raw.len() - raw.trim_start().len();
            let line = raw.trim();
            if line.is_empty() || line.starts_with('%') || line.starts_with('#') {
                continue;
            }
            let at = start + lead;
            let range = at..at + line.len();
            if line.starts_with('[') && line.ends_with(']') {
                out.push(Section { name: &line[1..line.len() - 1], header: range, lines: Vec::new() });
                continue;
            }
            let Some(section) = out.last_mut() else {
                self.error(C::Syntax, "expected a section such as `[System]`", range, "before any section");
                continue;
            };
            if section.name == "Rules" {
                section.lines.push(Line { key: "", value: line, at, line: range });
                continue;
            }
            let Some(eq) = line.find('=') else {
                self.error(C::Syntax, format!("expected `key=value`, found `{line}`"), range, "no `=`");
                continue;
            };
            let key = line[..eq].trim();
            let after = &line[eq + 1..];
            let value = after.trim();
            let value_at = at + eq + 1 + (after.len() - after.trim_start().len());
            section.lines.push(Line { key, value, at: value_at, line: range });
        }
        out
    }

    fn engine(&mut self, sections: &[Section<'_>], options: &ImportOptions) -> Engine {
        let mut engine = Engine {
            name: String::new(),
            description: None,
            inputs: Vec::new(),
            outputs: Vec::new(),
            blocks: Vec::new(),
            compat: options.compat,
        };
        let mut system: Vec<&Line<'_>> = Vec::new();
        let mut inputs = Vec::new();
        let mut outputs = Vec::new();
        let mut rules = None;
        for s in sections {
            let number = |prefix: &str| s.name.strip_prefix(prefix).and_then(|n| n.parse::<usize>().ok());
            match s.name {
                "System" => system.extend(&s.lines),
                "Rules" => rules = Some(s),
                _ if number("Input").is_some() => inputs.push((number("Input").unwrap_or(0), s)),
                _ if number("Output").is_some() => outputs.push((number("Output").unwrap_or(0), s)),
                other => {
                    let mut d = C::Syntax.error(
                        format!("unknown section `[{other}]`"),
                        self.span(s.header.clone()),
                        "unknown",
                    );
                    d.help = Some("the sections are [System], [Input1]…, [Output1]…, [Rules]".into());
                    self.diags.push(d);
                }
            }
        }
        for (list, what) in [(&mut inputs, "Input"), (&mut outputs, "Output")] {
            list.sort_by_key(|(n, _)| *n);
            for (k, (n, s)) in list.iter().enumerate() {
                if *n != k + 1 {
                    let message = format!("expected `[{what}{}]`, found `[{what}{n}]`", k + 1);
                    self.error(C::Syntax, message, s.header.clone(), "numbered out of order");
                }
            }
        }
        let end =
            sections.last().map_or(0..0, |s| s.lines.last().map_or(s.header.clone(), |l| l.line.clone()));
        if !sections.iter().any(|s| s.name == "System") {
            self.error(C::Syntax, "no `[System]` section: not a FIS file", 0..0, "expected `[System]`");
        } else if outputs.is_empty() {
            self.error(C::BadRange, "the system has no `[Output1]`", end, "no outputs");
        }
        let settings = self.system(&system, &mut engine);
        // Every variable's name first: output functions may read any of them.
        let names: Vec<String> = inputs
            .iter()
            .chain(&outputs)
            .map(|(_, s)| {
                s.lines.iter().find(|l| l.key == "Name").map_or(String::new(), |l| unquote(l.value).into())
            })
            .collect();
        let input_count = inputs.len();
        for (_, s) in &inputs {
            let v = self.variable(s, false, &names, input_count);
            engine.inputs.push(v.var);
        }
        let resolution = match options.compat {
            Compat::Fuzzylite6 => 100,
            Compat::Fuzzylite8 => 1000,
        };
        for (_, s) in &outputs {
            let v = self.variable(s, true, &names, input_count);
            let o = self.output(v.var, &settings, resolution, s);
            engine.outputs.push(o);
        }
        self.counts(&system, &engine, rules);
        let mut block = RuleBlock {
            name: String::new(),
            span: rules.map(|s| self.span(s.header.clone())),
            description: None,
            enabled: true,
            conjunction: Some(settings.and),
            disjunction: Some(settings.or),
            implication: Some(settings.imp),
            activation: Activation::General,
            rules: Vec::new(),
        };
        if let Some(s) = rules {
            for l in &s.lines {
                if let Some(rule) = self.rule(l, &engine) {
                    block.rules.push(rule);
                }
            }
        }
        engine.blocks.push(block);
        engine
    }

    /// The `[System]` settings (the engine's name into `engine`).
    fn system(&mut self, lines: &[&Line<'_>], engine: &mut Engine) -> Settings {
        let mut s = Settings {
            and: TNorm::Min,
            or: SNorm::Max,
            imp: TNorm::Min,
            agg: SNorm::Max,
            defuzz: ("centroid".into(), None),
        };
        for l in lines {
            let v = unquote(l.value);
            let at = l.at..l.at + l.value.len();
            let lookup = |names: &[&str]| did_you_mean(v, names.iter().copied());
            match l.key {
                "Name" => engine.name = v.to_string(),
                // The type is the defuzzifier's and the terms' (`Type` is informational).
                "Type" | "Version" | "NumInputs" | "NumOutputs" | "NumRules" => {}
                "AndMethod" | "ImpMethod" => match vocab::from_fis(vocab::TNORMS, v) {
                    Some(t) if l.key == "AndMethod" => s.and = t,
                    Some(t) => s.imp = t,
                    None => self.unknown(l, v, at, did_you_mean(v, vocab::fis_names(vocab::TNORMS))),
                },
                "OrMethod" | "AggMethod" => match vocab::from_fis(vocab::SNORMS, v) {
                    Some(o) if l.key == "OrMethod" => s.or = o,
                    Some(o) => s.agg = o,
                    None => self.unknown(l, v, at, did_you_mean(v, vocab::fis_names(vocab::SNORMS))),
                },
                "DefuzzMethod" => match DEFUZZ_NAMES.iter().find(|(n, _)| *n == v) {
                    Some((n, _)) => s.defuzz = (n.to_string(), Some(self.span(at))),
                    None => self.unknown(l, v, at, lookup(&DEFUZZ_NAMES.map(|t| t.0))),
                },
                _ => self.unknown_key(l, "System", &SYSTEM_KEYS),
            }
        }
        s
    }

    fn unknown(&mut self, l: &Line<'_>, v: &str, at: Range<usize>, help: Option<String>) {
        let mut d = C::BadOperator.error(format!("unknown `{}` `{v}`", l.key), self.span(at), "unknown");
        d.help = help;
        self.diags.push(d);
    }

    fn unknown_key(&mut self, l: &Line<'_>, section: &str, keys: &[&str]) {
        let at = l.line.start..l.line.start + l.key.len();
        let mut d = C::BadOperator.error(
            format!("`{}` is not a setting of `[{section}]`", l.key),
            self.span(at),
            "unknown setting",
        );
        d.help = did_you_mean(l.key, keys.iter().copied())
            .or_else(|| Some(format!("the settings of `[{section}]` are {}", keys.join(", "))));
        self.diags.push(d);
    }

    /// `NumInputs`, `NumOutputs`, `NumRules` agree with what the file holds.
    fn counts(&mut self, lines: &[&Line<'_>], engine: &Engine, rules: Option<&Section<'_>>) {
        let rule_count = rules.map_or(0, |s| s.lines.len());
        for (key, n) in [
            ("NumInputs", engine.inputs.len()),
            ("NumOutputs", engine.outputs.len()),
            ("NumRules", rule_count),
        ] {
            let Some(l) = lines.iter().find(|l| l.key == key) else { continue };
            if number(l.value) != Some(n as f64) {
                let message = format!("`{key}={}` but the file has {n}", l.value);
                self.error(C::BadParameter, message, l.at..l.at + l.value.len(), "does not match");
            }
        }
    }

    fn variable(&mut self, s: &Section<'_>, output: bool, names: &[String], inputs: usize) -> Var {
        let mut v = Var { var: Variable::new(String::new(), None), declared: None };
        let mut range_seen = false;
        for l in &s.lines {
            let at = l.at..l.at + l.value.len();
            match l.key {
                "Name" => {
                    let name = unquote(l.value);
                    if !super::text::is_identifier(name) {
                        self.error(
                            C::Syntax,
                            format!("`{name}` is not a name"),
                            at.clone(),
                            "letters, digits and `_` only",
                        );
                    }
                    v.var.name = name.to_string();
                    v.var.span = Some(self.span(at));
                }
                "Range" => {
                    range_seen = true;
                    match self.numbers(l.value, l.at).as_deref() {
                        Some(&[lo, hi]) if lo < hi || (output && lo == hi) => {
                            (v.var.min, v.var.max) = (lo, hi)
                        }
                        Some(&[lo, hi]) if lo.is_finite() && hi.is_finite() && lo <= hi => {
                            let message = format!("range [{lo}, {hi}] of an input is one point");
                            self.error(C::BadRange, message, at, "min must be below max");
                        }
                        _ => {
                            self.error(C::BadRange, "expected `Range=[MIN MAX]`, MIN below MAX", at, "range")
                        }
                    }
                }
                "NumMFs" => match number(l.value) {
                    Some(n) if n >= 0.0 && n.fract() == 0.0 => v.declared = Some((n as usize, at)),
                    _ => {
                        self.error(C::BadParameter, format!("`{}` is not a number of terms", l.value), at, "")
                    }
                },
                k if k.starts_with("MF") && k[2..].parse::<usize>().is_ok() => {
                    if let Some(t) = self.term(l, output, names, inputs) {
                        v.var.terms.push(t);
                    }
                }
                _ => self.unknown_key(l, s.name, &VARIABLE_KEYS),
            }
        }
        if v.var.name.is_empty() {
            self.error(C::Syntax, format!("`[{}]` has no `Name`", s.name), s.header.clone(), "no name");
            v.var.name = s.name.to_string();
        }
        if !range_seen {
            let message = format!("`{}` has no `Range`", v.var.name);
            self.error(C::BadRange, message, s.header.clone(), "declared without a range");
        }
        if let Some((n, at)) = v.declared.clone() {
            let mfs = s.lines.iter().filter(|l| l.key.starts_with("MF")).count();
            if n != mfs {
                self.error(C::BadParameter, format!("`NumMFs={n}` but `[{}]` has {mfs}", s.name), at, "");
            }
        }
        if output && v.var.terms.is_empty() {
            let message = format!("`{}` has no terms", v.var.name);
            self.error(C::BadRange, message, s.header.clone(), "declared without `MF`s");
        }
        for (k, t) in v.var.terms.iter().enumerate() {
            if let (Some(first), Some(here)) = (v.var.terms[..k].iter().find(|u| u.name == t.name), t.span) {
                let mut d = C::Duplicate.warning(
                    format!("`{}` has two terms named `{}`; rules name them by number", v.var.name, t.name),
                    here,
                    "again here",
                );
                if let Some(there) = first.span {
                    d = d.with_label(there, "first here");
                }
                self.diags.push(d);
            }
        }
        v
    }

    /// `[a b c]` (also comma-separated).
    fn numbers(&mut self, text: &str, at: usize) -> Option<Vec<f64>> {
        let inner = text.trim().strip_prefix('[').and_then(|t| t.strip_suffix(']'));
        let Some(inner) = inner else {
            self.error(C::Syntax, "expected `[…]`", at..at + text.len(), "no brackets");
            return None;
        };
        let mut out = Vec::new();
        for w in inner.split(|c: char| c.is_whitespace() || c == ',').filter(|w| !w.is_empty()) {
            match number(w) {
                Some(x) => out.push(x),
                None => {
                    let start = at + text.find(w).unwrap_or(0);
                    self.error(
                        C::BadParameter,
                        format!("`{w}` is not a number"),
                        start..start + w.len(),
                        "expected a number",
                    );
                    return None;
                }
            }
        }
        Some(out)
    }

    /// `MFk='name':'type',[params]`.
    fn term(&mut self, l: &Line<'_>, output: bool, names: &[String], inputs: usize) -> Option<Term> {
        let whole = l.at..l.at + l.value.len();
        let parts =
            l.value.split_once(':').and_then(|(n, rest)| rest.split_once(',').map(|(t, p)| (n, t, p)));
        let Some((name, ty, params)) = parts else {
            self.error(C::BadTerm, "expected `MFk='NAME':'TYPE',[PARAMETERS]`", whole, "not a term");
            return None;
        };
        let name_at = l.at..l.at + name.len();
        let (name, ty) = (unquote(name.trim()), unquote(ty.trim()));
        let ty_at = {
            let s = l.at + l.value.find(ty).unwrap_or(0);
            s..s + ty.len()
        };
        let params_at = l.at + (l.value.len() - params.len());
        if !super::text::is_identifier(name) {
            self.error(
                C::Syntax,
                format!("`{name}` is not a term name"),
                name_at.clone(),
                "letters, digits and `_` only",
            );
        }
        let span = Some(self.span(name_at));
        let term = |shape: Shape, height: f64| Term { name: name.to_string(), span, shape, height };
        if ty == "function" {
            // fuzzylite's extension: the formula between the brackets.
            let inner = params.trim().strip_prefix('[').and_then(|p| p.strip_suffix(']')).unwrap_or(params);
            let start = params_at + params.find(inner).unwrap_or(0);
            let variables = if output { names } else { &[] };
            return match expr::parse_reading(inner, start, false, variables) {
                Ok(expr) => Some(term(Shape::Function { expr }, 1.0)),
                Err((message, at)) => {
                    self.error(C::BadParameter, message, at, "in this formula");
                    None
                }
            };
        }
        let p = self.numbers(params, params_at)?;
        let p_at = params_at..params_at + params.len();
        let count = |n: usize, s: &mut Self| {
            let ok = p.len() == n || p.len() == n + 1;
            if !ok {
                let message = parameter_count(ty, n, p.len());
                s.error(C::BadTerm, message, p_at.clone(), "parameters");
            }
            ok
        };
        let height = |n: usize| if p.len() > n { p[n] } else { 1.0 };
        match ty {
            "constant" => {
                count(1, self).then_some(())?;
                let shape = if output {
                    Shape::Constant { value: p[0] }
                } else {
                    Shape::Function { expr: MathExpr::Const(p[0]) }
                };
                Some(term(shape, 1.0))
            }
            "linear" if output => {
                if p.len() > inputs + 1 {
                    let message = linear_count("linear", inputs, p.len());
                    self.error(C::BadTerm, message, p_at, "parameters");
                    return None;
                }
                Some(term(Shape::Linear { coefficients: p }, 1.0))
            }
            "linear" => {
                self.error(
                    C::Unsupported,
                    "`linear` terms of inputs read other inputs; not supported",
                    ty_at,
                    "linear term",
                );
                None
            }
            "discretemf" => {
                let (pairs, h) =
                    if p.len() % 2 == 1 { (&p[..p.len() - 1], p[p.len() - 1]) } else { (&p[..], 1.0) };
                let points: Vec<(f64, f64)> = pairs.chunks(2).map(|c| (c[0], c[1])).collect();
                if points.is_empty()
                    || points.windows(2).any(|w| w[0].0 > w[1].0 || w[0].0.is_nan() || w[1].0.is_nan())
                {
                    self.error(C::BadParameter, "`discretemf` needs `x y` pairs sorted by x", p_at, "points");
                    return None;
                }
                Some(term(Shape::Points { points }, h))
            }
            _ => {
                let Some((_, fll, order)) = MFS.iter().find(|(n, _, _)| *n == ty) else {
                    let known = MFS.iter().map(|m| m.0).chain(OTHER_MFS);
                    let mut d = C::BadTerm.error(
                        format!("unknown membership function `{ty}`"),
                        self.span(ty_at),
                        "unknown",
                    );
                    d.help = did_you_mean(ty, known);
                    self.diags.push(d);
                    return None;
                };
                let n = order.len();
                count(n, self).then_some(())?;
                let mut q = vec![0.0; n];
                for (i, &k) in order.iter().enumerate() {
                    q[k] = p[i];
                }
                let kind = ShapeKind::of_fll(fll)?;
                Some(term(kind.make(&q), height(n)))
            }
        }
    }

    /// An output with the system's aggregation and defuzzifier.
    fn output(&mut self, var: Variable, s: &Settings, resolution: u32, section: &Section<'_>) -> Output {
        let weighted = s.defuzz.0.starts_with("wt");
        let kind = match DEFUZZ_NAMES.iter().find(|(n, _)| *n == s.defuzz.0).and_then(|d| d.1) {
            Some(kind) => kind,
            None => {
                let ty = automatic(&var.terms).unwrap_or_else(|| {
                    let at = var.span.unwrap_or_else(|| self.span(section.header.clone()));
                    let mut d = C::TakagiSugeno.error(
                        format!("`{}`: a `{}` output's terms must all be Takagi-Sugeno (`constant`, `linear`, `function`) or all monotonic (Tsukamoto)", var.name, s.defuzz.0),
                        at,
                        "mixed terms",
                    );
                    if let Some(m) = s.defuzz.1 {
                        d = d.with_label(m, "");
                    }
                    self.diags.push(d);
                    Weighted::TakagiSugeno
                });
                if s.defuzz.0 == "wtsum" {
                    FlatDefuzzifier::WeightedSum(ty)
                } else {
                    FlatDefuzzifier::WeightedAverage(ty)
                }
            }
        };
        if !weighted {
            if let Some(t) = var.terms.iter().find(|t| reads_variables(&t.shape)) {
                let at = t.span.unwrap_or_else(|| self.span(section.header.clone()));
                let mut d = C::TakagiSugeno.error(
                    format!(
                        "output `{}` has the Sugeno term `{}` but `DefuzzMethod='{}'`",
                        var.name, t.name, s.defuzz.0
                    ),
                    at,
                    "Takagi-Sugeno",
                );
                d.help = Some("Sugeno systems use `DefuzzMethod='wtaver'` or `'wtsum'`".into());
                self.diags.push(d);
            }
            if var.min == var.max {
                let at = var.span.unwrap_or_else(|| self.span(section.header.clone()));
                let message = format!("range [{0}, {0}] of `{1}` is one point", var.min, var.name);
                self.diags.push(C::BadRange.error(message, at, "an integral defuzzifier needs a range"));
            }
        }
        Output {
            var,
            aggregation: if weighted { None } else { Some(s.agg) },
            defuzzifier: Defuzzifier { kind, resolution, sampling: Sampling::Midpoint },
            default: f64::NAN,
            lock_previous: false,
        }
    }

    /// One rule line: `in… , out… (weight) : connective`.
    fn rule(&mut self, l: &Line<'_>, engine: &Engine) -> Option<Rule> {
        let text = l.value;
        let whole = l.line.clone();
        let bad = |s: &mut Self, message: String| {
            s.error(C::Syntax, message, whole.clone(), "rule");
            None
        };
        let Some((codes, rest)) = text.split_once('(') else {
            return bad(self, "expected `INPUTS, OUTPUTS (WEIGHT) : CONNECTIVE`".into());
        };
        let Some((weight, connective)) = rest.split_once(')') else {
            return bad(self, "expected `)` after the weight".into());
        };
        let connective = connective.trim().strip_prefix(':').map(str::trim);
        let (ins, outs) = codes.split_once(',').unwrap_or((codes, ""));
        let parse = |s: &str| {
            s.split(|c: char| c.is_whitespace() || c == ',')
                .filter(|w| !w.is_empty())
                .map(number)
                .collect::<Option<Vec<f64>>>()
        };
        let (Some(ins), Some(outs), Some(weight)) = (parse(ins), parse(outs), number(weight.trim())) else {
            return bad(self, "the term codes and the weight must be numbers".into());
        };
        if ins.len() != engine.inputs.len() || outs.len() != engine.outputs.len() {
            let message = format!(
                "a rule has a code per input and per output ({} and {}), found {} and {}",
                engine.inputs.len(),
                engine.outputs.len(),
                ins.len(),
                outs.len()
            );
            return bad(self, message);
        }
        let and = match connective {
            Some("1") => true,
            Some("2") => false,
            _ => return bad(self, "the connective after `:` is 1 (and) or 2 (or)".into()),
        };
        let span = Some(self.span(whole.clone()));
        let mut antecedent: Option<Expr> = None;
        for (i, &code) in ins.iter().enumerate() {
            let Some((term, hedges)) = self.code(code, &engine.inputs[i], &whole)? else { continue };
            let is = Expr::Is { var: VarRef::Input(i as u32), hedges, term, span };
            antecedent = Some(match antecedent {
                None => is,
                Some(a) if and => Expr::And(Box::new(a), Box::new(is)),
                Some(a) => Expr::Or(Box::new(a), Box::new(is)),
            });
        }
        let Some(antecedent) = antecedent else {
            return bad(
                self,
                "the rule reads no input (fuzzylite's chaining, rules on outputs, has no FIS form)".into(),
            );
        };
        let mut consequents = Vec::new();
        for (k, &code) in outs.iter().enumerate() {
            match self.code(code, &engine.outputs[k].var, &whole)? {
                None => {}
                Some((None, _)) => {
                    return bad(self, "a conclusion needs a term (`any` is for conditions)".into());
                }
                Some((Some(term), hedges)) => {
                    consequents.push(Conclusion { output: k as u32, hedges, term, span })
                }
            }
        }
        if consequents.is_empty() {
            return bad(self, "the rule concludes no output".into());
        }
        Some(Rule { span, antecedent, consequents, weight })
    }

    /// A term code: `Some(None)` for 0 (not in the rule), else the term (`None` for `any`) and
    /// hedges; `None` after an error.
    fn code(&mut self, code: f64, v: &Variable, at: &Range<usize>) -> Option<Option<Proposition>> {
        if code == 0.0 {
            return Some(None);
        }
        let index = code.abs().floor() as i64 - 1;
        let frac = code.abs().fract();
        let mut hedges = if code < 0.0 { vec![Hedge::Not] } else { Vec::new() };
        if frac.abs() > 1e-6 {
            match HEDGE_CODES.iter().find(|(c, _)| (frac - c).abs() < 1e-6) {
                Some((_, h)) => hedges.extend_from_slice(h),
                None => {
                    let message = format!(
                        "`{code}`: no hedges have the code `{frac:.3}` (fuzzylite's: .01 .05 .2 .3 .4 .99)"
                    );
                    self.error(C::BadParameter, message, at.clone(), "rule");
                    return None;
                }
            }
        }
        let any = hedges.last() == Some(&Hedge::Any);
        if any {
            return Some(Some((None, hedges)));
        }
        if index < 0 || index as usize >= v.terms.len() {
            let message = format!("`{code}`: `{}` has {} terms", v.name, v.terms.len());
            self.error(C::UnknownTerm, message, at.clone(), "rule");
            return None;
        }
        Some(Some((Some(index as u32), hedges)))
    }
}

const SYSTEM_KEYS: [&str; 11] = [
    "Name",
    "Type",
    "Version",
    "NumInputs",
    "NumOutputs",
    "NumRules",
    "AndMethod",
    "OrMethod",
    "ImpMethod",
    "AggMethod",
    "DefuzzMethod",
];

const VARIABLE_KEYS: [&str; 4] = ["Name", "Range", "NumMFs", "MFk"];

/// A proposition's term (`None`: `any`) and hedges.
type Proposition = (Option<u32>, Vec<Hedge>);

/// The `[System]` operators.
struct Settings {
    and: TNorm,
    or: SNorm,
    imp: TNorm,
    agg: SNorm,
    /// `DefuzzMethod` and where it is written.
    defuzz: (String, Option<Span>),
}
