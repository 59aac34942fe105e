//! The interchange form of one fuzzy engine: what FLL and FCL describe, with names resolved.
//!
//! Both importers produce an [`Engine`]; it is lowered to a flat plan (`lower`), written as FLL,
//! FCL or `.fzb` (`fll`, `fcl`, `fzb_out`), and raised back from a plan (`raise`) for export.
//! Invariant once an importer returns it without errors: every variable and term index is
//! valid, ranges are finite with `min < max` (`min == max` for weighted outputs), and an
//! output's terms fit its defuzzifier (membership functions of `x` for integral ones; for
//! weighted ones Takagi-Sugeno terms or monotonic terms, as its type says). Spans point into the source for later diagnostics
//! (`None` for engines raised from a plan).

use crate::membership::Shape;
use crate::operators::{Hedge, SNorm, TNorm};
use crate::plan::{Activation, Compat, FlatDefuzzifier, Weighted};
use crate::source::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct Engine {
    pub name: String,
    pub description: Option<String>,
    pub inputs: Vec<Variable>,
    pub outputs: Vec<Output>,
    pub blocks: Vec<RuleBlock>,
    /// Which fuzzylite's definitions apply where they changed between versions.
    pub compat: Compat,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub span: Option<Span>,
    pub description: Option<String>,
    pub enabled: bool,
    pub min: f64,
    pub max: f64,
    pub lock_range: bool,
    pub terms: Vec<Term>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    pub name: String,
    pub span: Option<Span>,
    pub shape: Shape,
    pub height: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub var: Variable,
    /// `None`: FLL `aggregation: none` (activation degrees are summed; nothing to integrate).
    pub aggregation: Option<SNorm>,
    pub defuzzifier: Defuzzifier,
    /// May be `nan`.
    pub default: f64,
    pub lock_previous: bool,
}

/// A defuzzifier and where it samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Defuzzifier {
    pub kind: FlatDefuzzifier,
    /// Number of samples over the range.
    pub resolution: u32,
    pub sampling: Sampling,
}

/// Where integral defuzzifiers sample `[min, max]` with `n` samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// fuzzylite: `min + (i + ½)(max − min)/n`.
    Midpoint,
    /// jFuzzyLogic: `min + i (max − min)/n` (a left Riemann sum; `max` itself is not sampled).
    Left,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RuleBlock {
    pub name: String,
    pub span: Option<Span>,
    pub description: Option<String>,
    pub enabled: bool,
    /// `None`: `and` is not allowed in its rules (checked by the importers).
    pub conjunction: Option<TNorm>,
    pub disjunction: Option<SNorm>,
    /// `None` only when no rule concludes an integrated output (checked by the importers).
    pub implication: Option<TNorm>,
    pub activation: Activation,
    pub rules: Vec<Rule>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub span: Option<Span>,
    pub antecedent: Expr,
    pub consequents: Vec<Conclusion>,
    pub weight: f64,
}

/// A variable of the engine: input `i` or output `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarRef {
    Input(u32),
    Output(u32),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `var is [hedges] term`; `term` is `None` only when the last hedge is `any`.
    Is {
        var: VarRef,
        hedges: Vec<Hedge>,
        term: Option<u32>,
        span: Option<Span>,
    },
    Not(Box<Expr>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
}

impl Expr {
    /// Every proposition, left to right.
    pub fn propositions<'a>(&'a self, out: &mut Vec<&'a Expr>) {
        match self {
            Expr::Is { .. } => out.push(self),
            Expr::Not(a) => a.propositions(out),
            Expr::And(a, b) | Expr::Or(a, b) => {
                a.propositions(out);
                b.propositions(out);
            }
        }
    }

    /// Whether `and` (or `or`) occurs.
    pub fn uses(&self, and: bool) -> bool {
        match self {
            Expr::Is { .. } => false,
            Expr::Not(a) => a.uses(and),
            Expr::And(a, b) => and || a.uses(and) || b.uses(and),
            Expr::Or(a, b) => !and || a.uses(and) || b.uses(and),
        }
    }

    /// Whether some output variable is read (fuzzylite's chaining).
    pub fn reads_outputs(&self) -> bool {
        let mut props = Vec::new();
        self.propositions(&mut props);
        props.iter().any(|p| matches!(p, Expr::Is { var: VarRef::Output(_), .. }))
    }
}

/// `output is [hedges] term`.
#[derive(Clone, Debug, PartialEq)]
pub struct Conclusion {
    pub output: u32,
    pub hedges: Vec<Hedge>,
    pub term: u32,
    pub span: Option<Span>,
}

impl Variable {
    /// An enabled variable without range (`nan`), lock or terms yet.
    pub(super) fn new(name: String, span: Option<Span>) -> Variable {
        Variable {
            name,
            span,
            description: None,
            enabled: true,
            min: f64::NAN,
            max: f64::NAN,
            lock_range: false,
            terms: Vec::new(),
        }
    }
}

impl Engine {
    pub fn variable(&self, v: VarRef) -> &Variable {
        match v {
            VarRef::Input(i) => &self.inputs[i as usize],
            VarRef::Output(i) => &self.outputs[i as usize].var,
        }
    }
}

/// A Takagi-Sugeno term: a constant, linear, or a function reading the engine's variables.
pub(super) fn reads_variables(shape: &Shape) -> bool {
    match shape {
        Shape::Constant { .. } | Shape::Linear { .. } => true,
        Shape::Function { expr } => {
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            leaves.iter().any(|l| *l != crate::math::Leaf::X)
        }
        _ => false,
    }
}

/// fuzzylite's `Automatic` type of a weighted output: Takagi-Sugeno when every term is
/// `Constant`, `Linear` or `Function`, Tsukamoto when every term is monotonic.
pub(super) fn automatic(terms: &[Term]) -> Option<Weighted> {
    let sugeno =
        |t: &Term| matches!(t.shape, Shape::Function { .. } | Shape::Constant { .. } | Shape::Linear { .. });
    if terms.iter().all(sugeno) {
        Some(Weighted::TakagiSugeno)
    } else if terms.iter().all(|t| t.shape.is_monotonic()) {
        Some(Weighted::Tsukamoto)
    } else {
        None
    }
}
