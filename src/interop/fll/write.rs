//! Writing an [`Engine`] as FLL text.
//!
//! FLL expresses every engine fzb imports (Takagi-Sugeno and Tsukamoto outputs too), so FLL
//! output is exact; the one rewrite is a `not`
//! over a group (FCL's `NOT (a OR b)`), which FLL lacks: it is pushed down to the propositions
//! by De Morgan's laws, exact for `min`/`max` (a warning otherwise).

use std::fmt::Write;

use crate::diagnostic::Diagnostic;
use crate::interop::codes::InteropCode as C;
use crate::interop::expr;
use crate::interop::ir::*;
use crate::interop::vocab::{self, SNORMS, TNORMS};
use crate::interop::write::{at, conclusions, engine_span, expr_text, num};
use crate::membership::Shape;
use crate::operators::{Hedge, SNorm, TNorm};
use crate::plan::{Activation, FlatDefuzzifier};

fn tnorm_name(t: TNorm) -> &'static str {
    vocab::fll(TNORMS, t).unwrap_or("Minimum")
}

fn snorm_name(s: SNorm) -> &'static str {
    vocab::fll(SNORMS, s).unwrap_or("Maximum")
}

/// The engine's variable names, inputs then outputs (what `Leaf::Var` numbers).
pub(in crate::interop) fn variable_names(e: &Engine) -> Vec<String> {
    e.inputs.iter().map(|v| v.name.clone()).chain(e.outputs.iter().map(|o| o.var.name.clone())).collect()
}

/// An FLL term: type and parameters (height appended when not 1); a function may read the
/// engine's variables, named by `names` ([`variable_names`]).
pub(in crate::interop) fn term(t: &Term, names: &[String]) -> String {
    let p = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    let body = match &t.shape {
        Shape::LeftShoulder { a, b } => format!("Ramp {}", p(&[*b, *a])),
        Shape::RightShoulder { a, b } => format!("Ramp {}", p(&[*a, *b])),
        Shape::Singleton { x } => format!("Rectangle {}", p(&[*x, *x])),
        Shape::Points { points } => {
            let flat: Vec<f64> = points.iter().flat_map(|(x, y)| [*x, *y]).collect();
            format!("Discrete {}", p(&flat))
        }
        Shape::Function { expr } => return format!("Function {}", expr::to_text_reading(expr, names)),
        Shape::Constant { value } => return format!("Constant {}", num(*value)),
        Shape::Linear { coefficients } => {
            return format!("Linear {}", p(coefficients)).trim_end().to_string();
        }
        numeric => match numeric.numeric() {
            // Every other shape has a fuzzylite term type with its parameters (`SHAPES`).
            Some((kind, params)) => format!("{} {}", kind.fll.unwrap_or(kind.name), p(&params)),
            None => String::new(),
        },
    };
    if t.height == 1.0 { body } else { format!("{body} {}", num(t.height)) }
}

/// Negations pushed to the propositions (`not` hedges); `exact` is cleared where De Morgan's
/// laws hold only up to rounding (norms other than `min`/`max`).
fn push_not(e: &Expr, negate: bool, exact: &mut bool, and: TNorm, or: SNorm) -> Expr {
    match e {
        Expr::Is { var, hedges, term, span } => {
            let mut h = hedges.clone();
            if negate {
                h.insert(0, Hedge::Not);
            }
            Expr::Is { var: *var, hedges: h, term: *term, span: *span }
        }
        Expr::Not(a) => push_not(a, !negate, exact, and, or),
        Expr::And(a, b) | Expr::Or(a, b) => {
            let is_and = matches!(e, Expr::And(..));
            if negate && !(and == TNorm::Min && or == SNorm::Max) {
                *exact = false;
            }
            let (a, b) = (push_not(a, negate, exact, and, or), push_not(b, negate, exact, and, or));
            if is_and != negate {
                Expr::And(Box::new(a), Box::new(b))
            } else {
                Expr::Or(Box::new(a), Box::new(b))
            }
        }
    }
}

fn activation_text(a: Activation) -> String {
    match a {
        Activation::General | Activation::Proportional => a.name().into(),
        Activation::First { rules, threshold } | Activation::Last { rules, threshold } => {
            format!("{} {rules} {}", a.name(), num(threshold))
        }
        Activation::Highest { rules } | Activation::Lowest { rules } => format!("{} {rules}", a.name()),
        Activation::Threshold { comparator, threshold } => {
            format!("Threshold {} {}", comparator.symbol(), num(threshold))
        }
    }
}

pub(crate) fn write(e: &Engine) -> (String, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "Engine: {}", e.name);
    if let Some(d) = &e.description {
        let _ = writeln!(w, "  description: {d}");
    }
    let var = |w: &mut String, kind: &str, v: &Variable, range: (f64, f64)| {
        let _ = writeln!(w, "{kind}: {}", v.name);
        if let Some(d) = &v.description {
            let _ = writeln!(w, "  description: {d}");
        }
        let _ = writeln!(w, "  enabled: {}", v.enabled);
        let _ = writeln!(w, "  range: {} {}", num(range.0), num(range.1));
        let _ = writeln!(w, "  lock-range: {}", v.lock_range);
    };
    let names = variable_names(e);
    for v in &e.inputs {
        var(w, "InputVariable", v, (v.min, v.max));
        for t in &v.terms {
            let _ = writeln!(w, "  term: {} {}", t.name, term(t, &names));
        }
    }
    for o in &e.outputs {
        let d = o.defuzzifier;
        let mut range = (o.var.min, o.var.max);
        if d.sampling == Sampling::Left && d.kind.integrates() {
            // jFuzzyLogic samples min + i h: fuzzylite's midpoints of the range shifted by -h/2.
            let h = (range.1 - range.0) / d.resolution as f64;
            range = (range.0 - h / 2.0, range.1 - h / 2.0);
            let _ = writeln!(
                w,
                "# {}: range shifted by half a sample so that fuzzylite's midpoints are the FCL samples",
                o.var.name
            );
        }
        var(w, "OutputVariable", &o.var, range);
        let _ = writeln!(w, "  aggregation: {}", o.aggregation.map_or("none", snorm_name));
        let singletons = d.kind == FlatDefuzzifier::Singletons;
        if singletons {
            // fuzzylite (and fzb) compute the same Σ x A / Σ A from Constant terms and
            // WeightedAverage over the aggregated degrees.
            let _ = writeln!(w, "  defuzzifier: WeightedAverage TakagiSugeno");
        } else if let Some(kind) = d.kind.weighted() {
            let _ = writeln!(w, "  defuzzifier: {} {}", d.kind.name(), kind.name());
        } else {
            let _ = writeln!(w, "  defuzzifier: {} {}", d.kind.name(), d.resolution);
        }
        let _ = writeln!(w, "  default: {}", num(o.default));
        let _ = writeln!(w, "  lock-previous: {}", o.lock_previous);
        for t in &o.var.terms {
            match t.shape {
                Shape::Singleton { x } if singletons => {
                    let _ = writeln!(w, "  term: {} Constant {}", t.name, num(x));
                }
                _ => {
                    let _ = writeln!(w, "  term: {} {}", t.name, term(t, &names));
                }
            }
        }
    }
    for b in &e.blocks {
        let _ = writeln!(w, "RuleBlock: {}", b.name);
        if let Some(d) = &b.description {
            let _ = writeln!(w, "  description: {d}");
        }
        let _ = writeln!(w, "  enabled: {}", b.enabled);
        let _ = writeln!(w, "  conjunction: {}", b.conjunction.map_or("none", tnorm_name));
        let _ = writeln!(w, "  disjunction: {}", b.disjunction.map_or("none", snorm_name));
        let _ = writeln!(w, "  implication: {}", b.implication.map_or("none", tnorm_name));
        let _ = writeln!(w, "  activation: {}", activation_text(b.activation));
        for r in &b.rules {
            let mut exact = true;
            let and = b.conjunction.unwrap_or(TNorm::Min);
            let or = b.disjunction.unwrap_or(SNorm::Max);
            let ant = push_not(&r.antecedent, false, &mut exact, and, or);
            if !exact {
                let span = at(r.span, engine_span(e));
                diags.push(C::Approximate.warning(
                    "FLL has no `not` over a group: rewritten by De Morgan's laws, exact only for Minimum/Maximum",
                    span,
                    "this rule",
                ));
            }
            let weight = if r.weight == 1.0 { String::new() } else { format!(" with {}", num(r.weight)) };
            let _ = writeln!(
                w,
                "  rule: if {} then {}{weight}",
                expr_text(e, &ant, false, true),
                conclusions(e, r, false)
            );
        }
    }
    (s, diags)
}
