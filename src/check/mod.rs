//! Checking: ASTs of a compilation → the checked [`Model`] plus every diagnostic.
//!
//! Passes run in a fixed order — load and parse, collect declarations, term sets and variables,
//! sensors, behaviors and their rules, the behavior graph, hierarchies, the sensor graph — and each
//! reports all it finds. A pass never stops the next one; an item that failed is left out of
//! later passes so one mistake is reported once. The model is returned only when there is no
//! error (see [`model`] for its invariants).
//!
//! One file per pass, each an `impl Checker` block: `names.rs` (declarations, resolution),
//! `terms.rs` (term sets, terms, variables' terms; shapes in `shapes.rs`), `exprs.rs`
//! (constants, sensor and `function(x)` expressions), `settings.rs` (operator settings),
//! `behaviors.rs`, `rules.rs` (what rules read and assign), `graphs.rs` (behavior and sensor
//! cycles), `hierarchies.rs`. This file holds the checker's state and the order of the passes.

// Items are `pub(crate)` unless they are part of the library's API.
#![warn(unreachable_pub)]

mod behaviors;
mod exprs;
mod graphs;
mod hierarchies;
mod load;
pub mod model;
mod names;
pub(crate) mod numeric;
mod rules;
mod settings;
pub(crate) mod shapes;
pub(crate) mod suggest;
mod terms;
mod text;

use std::collections::HashMap;

pub(crate) use load::join as join_path;
pub use load::{FileProvider, MemoryFiles};
pub use model::Model;
use model::*;

use crate::diagnostic::{CheckCode, Diagnostic, Diagnostics};
use crate::math::{Leaf, MathExpr, MathFn};
use crate::operators::{Defuzzifier, Modulation, RuleActivation, SNorm, TNorm};
use crate::source::{SourceMap, Span};
use crate::syntax::ast;
use model::DEFAULT_RESOLUTION;

/// The result of checking: all sources, every diagnostic (sorted), and the model when clean.
pub struct Checked {
    pub sources: SourceMap,
    pub diagnostics: Vec<Diagnostic>,
    /// `Some` exactly when no diagnostic is an error.
    pub model: Option<Model>,
}

/// Checks the file at `root` and everything it uses.
pub fn check(root: &str, provider: &dyn FileProvider) -> Checked {
    let mut sources = SourceMap::new();
    let mut diags = Diagnostics::default();
    let loaded = load::load(root, provider, &mut sources, &mut diags);
    let files: Vec<&ast::File> = loaded.files.iter().map(|(_, f)| f).collect();
    let model = Checker::new(&mut diags).run(&files);
    numeric::check(&model, &mut diags);
    let model = (!diags.has_errors()).then_some(model);
    Checked { sources, diagnostics: diags.into_sorted(), model }
}

/// Checks one in-memory source (stdlib modules available; relative `use`s are not).
pub fn check_source(name: &str, text: &str) -> Checked {
    check(name, &MemoryFiles::default().with(name, text))
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Decl {
    Var(VarId),
    Behavior(BehaviorId),
}

impl Decl {
    fn describe(self) -> &'static str {
        match self {
            Decl::Var(_) => "a variable",
            Decl::Behavior(_) => "a behavior",
        }
    }
}

/// A checked universe and its terms; `set` names the term set they came from.
#[derive(Clone)]
struct TermList {
    min: f64,
    max: f64,
    terms: Vec<Term>,
    set: Option<String>,
}

/// Which expression leaves are allowed.
#[derive(Clone, Copy, PartialEq)]
enum ExprCtx {
    Constant,
    Function,
    Sensor,
}

/// What a ruleset may read.
struct Reads<'r> {
    /// `None`: any input or sensor.
    allowed: Option<&'r [VarId]>,
    code: CheckCode,
    /// "the inputs of `goal_seek`", "level `small`".
    owner: String,
    help: &'static str,
}

/// What a ruleset may assign.
enum Assigns<'r> {
    Outputs { behavior: &'r str, outputs: &'r [VarId] },
    Priority { behavior: &'r str, var: VarId },
    Children { behavior: &'r str, children: &'r [BehaviorId], doa: VarId },
}

struct Checker<'d> {
    diags: &'d mut Diagnostics,
    names: HashMap<String, (Decl, Span)>,
    /// Term sets have their own namespace: `output doa: doa;` is fine.
    term_set_names: HashMap<String, (usize, Span)>,
    term_sets: Vec<Option<TermList>>,
    model: Model,
    /// Spans of the names in each composite's `children` list.
    child_spans: HashMap<BehaviorId, Vec<Span>>,
    /// Behaviors whose declaration had a `priority` block.
    has_priority: Vec<bool>,
    /// Behaviors that checked cleanly enough to take part in graph passes.
    behavior_ok: Vec<bool>,
    /// Sensors reading `priority(B)`: (sensor, behavior).
    priority_reads: Vec<(VarId, BehaviorId)>,
    /// Checking an output's own terms: a `function` may read state (a Takagi-Sugeno term).
    output_terms: bool,
    /// Takagi-Sugeno terms already reported for reading a sensor.
    reported_functions: Vec<Span>,
}

impl<'d> Checker<'d> {
    fn new(diags: &'d mut Diagnostics) -> Self {
        Checker {
            diags,
            names: HashMap::new(),
            term_set_names: HashMap::new(),
            term_sets: Vec::new(),
            model: Model::default(),
            child_spans: HashMap::new(),
            has_priority: Vec::new(),
            behavior_ok: Vec::new(),
            priority_reads: Vec::new(),
            output_terms: false,
            reported_functions: Vec::new(),
        }
    }

    fn error(&mut self, code: CheckCode, message: impl Into<String>, span: Span, label: impl Into<String>) {
        self.diags.push(Diagnostic::error(code, message, span, label));
    }

    fn run(mut self, files: &[&ast::File]) -> Model {
        let items: Vec<&ast::Item> = files.iter().flat_map(|f| f.items.iter()).collect();
        self.collect(&items);
        for item in &items {
            if let ast::Item::Terms(t) = item {
                let idx = match self.term_set_names.get(&t.name.name) {
                    Some((i, s)) if *s == t.name.span => *i,
                    _ => continue,
                };
                self.term_sets[idx] =
                    self.terms_body(&t.body).map(|list| TermList { set: Some(t.name.name.clone()), ..list });
            }
        }
        let mut vars = items.iter().filter_map(|i| match i {
            ast::Item::Variable(v) => Some((&v.name, &v.source, None)),
            ast::Item::Sensor(s) => Some((&s.name, &s.source, Some(&s.expr))),
            _ => None,
        });
        let mut var_index = 0;
        let sensor_exprs: Vec<(VarId, &ast::Expr)> = {
            let mut out = Vec::new();
            for (name, source, expr) in vars.by_ref() {
                let id = VarId(var_index);
                var_index += 1;
                if self.model.variables[id.0 as usize].span != name.span {
                    continue; // a duplicate, reported by `collect`
                }
                self.variable_terms(id, source);
                if let Some(e) = expr {
                    out.push((id, e));
                }
            }
            out
        };
        for (id, e) in sensor_exprs {
            if let Some(m) = self.lower(e, ExprCtx::Sensor, Some(id)) {
                self.model.variables[id.0 as usize].kind = VarKind::Sensor(m);
            }
        }
        let mut behavior_index = 0;
        for item in &items {
            if let ast::Item::Behavior(b) = item {
                let id = BehaviorId(behavior_index);
                behavior_index += 1;
                if self.model.behaviors[id.0 as usize].span == b.name.span {
                    self.behavior(id, b);
                }
            }
        }
        self.priority_sensors();
        self.behavior_cycles();
        for item in &items {
            if let ast::Item::Hierarchy(h) = item {
                self.hierarchy(h);
            }
        }
        self.sensor_cycles();
        let mut sets: Vec<(&String, &(usize, Span))> = self.term_set_names.iter().collect();
        sets.sort_by_key(|(_, (i, _))| *i);
        for (name, (i, span)) in sets {
            if let Some(list) = &self.term_sets[*i] {
                let (min, max, terms) = (list.min, list.max, list.terms.clone());
                self.model.term_sets.push(TermSet { name: name.clone(), span: *span, min, max, terms });
            }
        }
        self.model.attributes = files.iter().flat_map(|f| f.attributes.iter().cloned()).collect();
        self.model
    }
}

#[cfg(test)]
mod tests;
