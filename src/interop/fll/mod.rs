//! Reading the FuzzyLite Language (FLL) into an [`Engine`].
//!
//! FLL is line based: `key: value`, `#` starts a comment; `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:` open sections whose settings follow. Reading never
//! stops at the first problem: every line is read, each problem is a diagnostic on its line,
//! and an engine is returned only when there is no error. Names and semantics follow fuzzylite
//! 6–8 and pyfuzzylite 8 (docs/interop.md); FLL 5's `accumulation:` is read as `aggregation:`.
//! Takagi-Sugeno and Tsukamoto outputs (`Constant`, `Linear`, `Function` terms,
//! `WeightedAverage`/`WeightedSum`, `Automatic` resolved from the terms) are read; with
//! [`ImportOptions::skip_takagi_sugeno`] they are left out with a warning each. Writing FLL:
//! `write.rs`.

mod rule_blocks;
mod variables;
pub(super) mod write;

use std::ops::Range;

use super::codes::InteropCode as C;
use super::expr;
use super::ir::*;
use super::text::{did_you_mean, number, words};
use super::vocab::{self, SNORMS, TNORMS};
use super::{ImportOptions, rules};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::math::MathExpr;
use crate::membership::{SHAPES, Shape, ShapeKind};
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

/// A shape from a numeric term type and its parameters (already counted).
pub(super) fn numeric_shape(ty: &str, p: &[f64]) -> Option<Shape> {
    ShapeKind::of_fll(ty).map(|k| k.make(p))
}

/// Every term type, for suggestions.
fn all_term_types() -> impl Iterator<Item = &'static str> {
    SHAPES.iter().filter_map(|k| k.fll).chain(["Discrete", "Function", "Constant", "Linear"])
}

struct Reader<'t, 'd> {
    file: FileId,
    options: &'t ImportOptions,
    diags: &'d mut Diagnostics,
    /// The engine's variable names, inputs then outputs (what output `Function`s may read).
    variables: Vec<String>,
    /// The number of inputs among them.
    input_count: usize,
}

/// Reads an FLL engine. `None` when there was an error (all of them are in `diags`).
pub(super) fn read(
    text: &str,
    file: FileId,
    options: &ImportOptions,
    diags: &mut Diagnostics,
) -> Option<Engine> {
    let had_errors = diags.has_errors();
    let mut r = Reader { file, options, diags, variables: Vec::new(), input_count: 0 };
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
        for kind in [Kind::Input, Kind::Output] {
            let names = sections.iter().filter(|s| s.kind == kind).map(|s| s.header.value.to_string());
            self.variables.extend(names);
            if kind == Kind::Input {
                self.input_count = self.variables.len();
            }
        }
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
        if !dropped.is_empty() {
            let first_output = engine.inputs.len();
            self.renumber_outputs(&mut engine, &dropped, first_output);
        }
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
                    // fuzzylite reads such files (MATLAB exports have them): rules name the first.
                    if let (Some(here), Some(there)) = (t.span, first.span) {
                        let mut d = C::Duplicate
                            .warning(
                                format!(
                                    "`{}` has two terms named `{}`; rules name the first",
                                    v.name, t.name
                                ),
                                here,
                                "again here",
                            )
                            .with_label(there, "first here");
                        d.help = Some("fuzzylite does the same; rename the terms to use them all".into());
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
}

/// A term that failed to read, kept by name (the engine is not returned anyway).
pub(super) fn placeholder(value: &str, at: usize, file: FileId) -> Option<Term> {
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
