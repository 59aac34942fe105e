//! Writing an [`Engine`] as FLL or FCL text.
//!
//! FLL expresses every engine fzb imports, so FLL output is exact; the one rewrite is a `not`
//! over a group (FCL's `NOT (a OR b)`), which FLL lacks: it is pushed down to the propositions
//! by De Morgan's laws, exact for `min`/`max` (a warning otherwise). FCL is written as
//! jFuzzyLogic reads it; where FCL or jFuzzyLogic cannot say the same thing, the writer says so:
//! an error when the meaning would change (disabled variables, activation methods other than
//! `General`, function terms), a warning when it changes only in ways docs/interop.md describes
//! (sampling of fuzzylite's defuzzifiers, input clamping, hedges jFuzzyLogic does not read).

use std::fmt::Write;

use super::codes::InteropCode as C;
use super::expr;
use super::fcl::{FCL_SNORMS, FCL_TNORMS, JFUZZYLOGIC_POINTS};
use super::fll::{snorm_name, tnorm_name};
use super::ir::*;
use crate::diagnostic::Diagnostic;
use crate::membership::Shape;
use crate::operators::{Hedge, SNorm, TNorm};
use crate::plan::{Activation, FlatDefuzzifier};
use crate::source::{FileId, SourceMap, Span};

/// A number that reads back to the same bits: shortest round-trip form, `nan`, `inf`.
pub fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else if x == 0.0 {
        "0".into()
    } else {
        let s = format!("{x:?}");
        s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
    }
}

/// Where a diagnostic about `span` goes; engines raised from a plan may lack spans.
pub fn at(span: Option<Span>, fallback: Span) -> Span {
    span.unwrap_or(fallback)
}

/// A span to report engine-wide problems at: the first one the engine has.
pub fn engine_span(e: &Engine) -> Span {
    e.inputs
        .iter()
        .chain(e.outputs.iter().map(|o| &o.var))
        .find_map(|v| v.span)
        .or_else(|| e.blocks.iter().find_map(|b| b.span))
        .unwrap_or(Span::new(FileId(0), 0..0))
}

/// An FLL term: type and parameters (height appended when not 1).
fn fll_term(t: &Term) -> String {
    let p = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    let body = match &t.shape {
        Shape::Triangle { a, b, c } => format!("Triangle {}", p(&[*a, *b, *c])),
        Shape::Trapezoid { a, b, c, d } => format!("Trapezoid {}", p(&[*a, *b, *c, *d])),
        Shape::LeftShoulder { a, b } => format!("Ramp {}", p(&[*b, *a])),
        Shape::RightShoulder { a, b } | Shape::Ramp { start: a, end: b } => format!("Ramp {}", p(&[*a, *b])),
        Shape::Rectangle { a, b } => format!("Rectangle {}", p(&[*a, *b])),
        Shape::Singleton { x } => format!("Rectangle {}", p(&[*x, *x])),
        Shape::Gaussian { mean, sd } => format!("Gaussian {}", p(&[*mean, *sd])),
        Shape::GaussianProduct { mean_a, sd_a, mean_b, sd_b } => {
            format!("GaussianProduct {}", p(&[*mean_a, *sd_a, *mean_b, *sd_b]))
        }
        Shape::Bell { center, width, slope } => format!("Bell {}", p(&[*center, *width, *slope])),
        Shape::Sigmoid { inflection, slope } => format!("Sigmoid {}", p(&[*inflection, *slope])),
        Shape::SigmoidDifference { left, rising, falling, right } => {
            format!("SigmoidDifference {}", p(&[*left, *rising, *falling, *right]))
        }
        Shape::SigmoidProduct { left, rising, falling, right } => {
            format!("SigmoidProduct {}", p(&[*left, *rising, *falling, *right]))
        }
        Shape::SShape { start, end } => format!("SShape {}", p(&[*start, *end])),
        Shape::ZShape { start, end } => format!("ZShape {}", p(&[*start, *end])),
        Shape::PiShape { a, b, c, d } => format!("PiShape {}", p(&[*a, *b, *c, *d])),
        Shape::Cosine { center, width } => format!("Cosine {}", p(&[*center, *width])),
        Shape::Concave { inflection, end } => format!("Concave {}", p(&[*inflection, *end])),
        Shape::Spike { center, width } => format!("Spike {}", p(&[*center, *width])),
        Shape::Binary { start, direction } => format!("Binary {}", p(&[*start, *direction])),
        Shape::Arc { start, end } => format!("Arc {}", p(&[*start, *end])),
        Shape::SemiEllipse { start, end } => format!("SemiEllipse {}", p(&[*start, *end])),
        Shape::Points { points } => {
            let flat: Vec<f64> = points.iter().flat_map(|(x, y)| [*x, *y]).collect();
            format!("Discrete {}", p(&flat))
        }
        Shape::Function { expr } => return format!("Function {}", expr::to_text(expr)),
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

/// Rule text; `fcl` writes FCL keywords, `NOT` as FCL has it.
fn expr_text(e: &Engine, x: &Expr, fcl: bool, top: bool) -> String {
    let k = |w: &str| if fcl { w.to_uppercase() } else { w.to_string() };
    match x {
        Expr::Is { var, hedges, term, .. } => {
            let v = e.variable(*var);
            let mut s = format!("{} {}", v.name, k("is"));
            for h in hedges {
                s.push(' ');
                s.push_str(&k(h.keyword()));
            }
            if let Some(t) = term {
                s.push(' ');
                s.push_str(&v.terms[*t as usize].name);
            }
            s
        }
        Expr::Not(a) => format!("{} ({})", k("not"), expr_text(e, a, fcl, true)),
        Expr::And(a, b) | Expr::Or(a, b) => {
            let op = if matches!(x, Expr::And(..)) { k("and") } else { k("or") };
            let s = format!("{} {op} {}", expr_text(e, a, fcl, false), expr_text(e, b, fcl, false));
            if top { s } else { format!("({s})") }
        }
    }
}

fn conclusions(e: &Engine, r: &Rule, fcl: bool) -> String {
    let parts: Vec<String> = r
        .consequents
        .iter()
        .map(|c| {
            let o = &e.outputs[c.output as usize].var;
            let mut s = format!("{} {}", o.name, if fcl { "IS" } else { "is" });
            for h in &c.hedges {
                s.push(' ');
                s.push_str(&if fcl { h.keyword().to_uppercase() } else { h.keyword().to_string() });
            }
            s.push(' ');
            s.push_str(&o.terms[c.term as usize].name);
            s
        })
        .collect();
    parts.join(if fcl { ", " } else { " and " })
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

pub fn fll(e: &Engine) -> (String, Vec<Diagnostic>) {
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
    for v in &e.inputs {
        var(w, "InputVariable", v, (v.min, v.max));
        for t in &v.terms {
            let _ = writeln!(w, "  term: {} {}", t.name, fll_term(t));
        }
    }
    for o in &e.outputs {
        let d = o.defuzzifier;
        let mut range = (o.var.min, o.var.max);
        if d.sampling == Sampling::Left && d.kind != FlatDefuzzifier::Singletons {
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
        let span = at(o.var.span, engine_span(e));
        if singletons {
            // fuzzylite computes the same Σ x A / Σ A from Constant terms and WeightedAverage.
            diags.push(C::Approximate.warning(
                format!("`{}`: FCL's COGS is written as Constant terms with `WeightedAverage` (exact in fuzzylite), which fzb reads only as Takagi-Sugeno", o.var.name),
                span,
                "here",
            ));
            let _ = writeln!(w, "  defuzzifier: WeightedAverage TakagiSugeno");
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
                    let _ = writeln!(w, "  term: {} {}", t.name, fll_term(t));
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

fn fcl_tnorm(t: TNorm) -> &'static str {
    FCL_TNORMS.iter().find(|(_, x)| *x == t).map_or("MIN", |(n, _)| n)
}

fn fcl_snorm(s: SNorm) -> &'static str {
    // jFuzzyLogic's names first (PROBOR rather than ASUM for accumulation is read the same).
    FCL_SNORMS.iter().find(|(_, x)| *x == s).map_or("MAX", |(n, _)| n)
}

/// An FCL term definition, and whether jFuzzyLogic reads it (`false`: fuzzylite's dialect).
fn fcl_term(t: &Term) -> Option<(String, bool)> {
    let p = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    let points = |pts: &[(f64, f64)], h: f64| {
        pts.iter().map(|(x, y)| format!("({}, {})", num(*x), num(y * h))).collect::<Vec<_>>().join(" ")
    };
    let h = t.height;
    let plain = h == 1.0;
    Some(match &t.shape {
        Shape::Triangle { a, b, c } if plain => (format!("TRIAN {}", p(&[*a, *b, *c])), true),
        Shape::Trapezoid { a, b, c, d } if plain => (format!("TRAPE {}", p(&[*a, *b, *c, *d])), true),
        Shape::Gaussian { mean, sd } if plain => (format!("GAUSS {}", p(&[*mean, *sd])), true),
        Shape::GaussianProduct { mean_a, sd_a, mean_b, sd_b } if plain => {
            (format!("GAUSS2 {}", p(&[*mean_a, *sd_a, *mean_b, *sd_b])), true)
        }
        Shape::Bell { center, width, slope } if plain => {
            (format!("GBELL {}", p(&[*width, *slope, *center])), true)
        }
        Shape::Sigmoid { inflection, slope } if plain => {
            (format!("SIGM {}", p(&[*slope, *inflection])), true)
        }
        Shape::Cosine { center, width } if plain => (format!("COSINE {}", p(&[width / 2.0, *center])), true),
        Shape::Singleton { x } if plain => (num(*x), true),
        Shape::Points { points: pts } => (points(pts, h), true),
        Shape::LeftShoulder { a, b } => (points(&[(*a, 1.0), (*b, 0.0)], h), true),
        Shape::RightShoulder { a, b } => (points(&[(*a, 0.0), (*b, 1.0)], h), true),
        Shape::Ramp { start, end } if start < end => (points(&[(*start, 0.0), (*end, 1.0)], h), true),
        Shape::Ramp { start, end } => (points(&[(*end, 1.0), (*start, 0.0)], h), true),
        Shape::Function { .. } => return None,
        _ => (fll_term(t), false),
    })
}

pub fn fcl(e: &Engine, _sources: &SourceMap) -> (String, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let fallback = engine_span(e);
    let warn = |d: &mut Vec<Diagnostic>, span: Option<Span>, message: String| {
        d.push(C::Approximate.warning(message, at(span, fallback), "here"));
    };
    let error = |d: &mut Vec<Diagnostic>, span: Option<Span>, message: String| {
        d.push(C::Inexpressible.error(message, at(span, fallback), "here"));
    };
    let mut s = String::new();
    let w = &mut s;
    let name = if e.name.is_empty() { "engine" } else { e.name.as_str() };
    let _ = writeln!(w, "FUNCTION_BLOCK {name}\n");
    let _ = writeln!(w, "VAR_INPUT");
    for v in &e.inputs {
        let _ = writeln!(w, "    {} : REAL;", v.name);
        let _ = writeln!(w, "    RANGE := ({} .. {});", num(v.min), num(v.max));
        if !v.enabled {
            error(&mut diags, v.span, format!("`{}` is disabled; FCL has no disabled variables", v.name));
        }
    }
    let _ = writeln!(w, "END_VAR\n\nVAR_OUTPUT");
    for o in &e.outputs {
        let _ = writeln!(w, "    {} : REAL;", o.var.name);
        if !o.var.enabled {
            error(
                &mut diags,
                o.var.span,
                format!("`{}` is disabled; FCL has no disabled variables", o.var.name),
            );
        }
    }
    let _ = writeln!(w, "END_VAR\n");
    if e.inputs.iter().any(|v| v.lock_range) {
        let v = e.inputs.iter().find(|v| v.lock_range).expect("some input locks its range");
        warn(
            &mut diags,
            v.span,
            "FCL does not clamp inputs into their ranges (fuzzylite's `lock-range`): values outside them give other results".into(),
        );
    }
    let term_lines = |w: &mut String, d: &mut Vec<Diagnostic>, v: &Variable| {
        for t in &v.terms {
            match fcl_term(t) {
                Some((def, jfl)) => {
                    let _ = writeln!(w, "    TERM {} := {def};", t.name);
                    if !jfl {
                        d.push(C::Approximate.warning(
                            format!(
                                "jFuzzyLogic has no such term as `{}`; written in fuzzylite's FCL dialect",
                                t.name
                            ),
                            at(t.span, fallback),
                            "this term",
                        ));
                    }
                }
                None => d.push(C::Inexpressible.error(
                    format!("FCL has no function terms like `{}`", t.name),
                    at(t.span, fallback),
                    "this term",
                )),
            }
        }
    };
    for v in &e.inputs {
        let _ = writeln!(w, "FUZZIFY {}", v.name);
        term_lines(w, &mut diags, v);
        let _ = writeln!(w, "END_FUZZIFY\n");
    }
    // One accumulation for the whole engine goes in each RULEBLOCK (jFuzzyLogic); otherwise
    // each output's goes in its DEFUZZIFY (fuzzylite's dialect).
    let accus: Vec<SNorm> = e.outputs.iter().map(|o| o.aggregation.unwrap_or(SNorm::UnboundedSum)).collect();
    let one_accu = accus.windows(2).all(|p| p[0] == p[1]);
    for (o, accu) in e.outputs.iter().zip(&accus) {
        let _ = writeln!(w, "DEFUZZIFY {}", o.var.name);
        let d = o.defuzzifier;
        let (min, max) = (o.var.min, o.var.max);
        let exact_cog = d.kind != FlatDefuzzifier::Singletons
            && d.resolution == JFUZZYLOGIC_POINTS
            && d.sampling == Sampling::Midpoint;
        if exact_cog {
            // jFuzzyLogic samples min + i h: shifting the range by h/2 gives fuzzylite's midpoints.
            let h = (max - min) / JFUZZYLOGIC_POINTS as f64;
            let _ = writeln!(
                w,
                "    // range shifted by half a sample so that the method samples fuzzylite's midpoints"
            );
            let _ = writeln!(w, "    RANGE := ({} .. {});", num(min + h / 2.0), num(max + h / 2.0));
        } else {
            let _ = writeln!(w, "    RANGE := ({} .. {});", num(min), num(max));
        }
        term_lines(w, &mut diags, &o.var);
        let method = match d.kind {
            FlatDefuzzifier::Centroid => "COG",
            FlatDefuzzifier::Singletons => "COGS",
            FlatDefuzzifier::Bisector => "COA",
            FlatDefuzzifier::MeanOfMaximum => "MM",
            FlatDefuzzifier::SmallestOfMaximum => "LM",
            FlatDefuzzifier::LargestOfMaximum => "RM",
        };
        let sampled_like_jfl = d.sampling == Sampling::Left && d.resolution == JFUZZYLOGIC_POINTS;
        if d.kind != FlatDefuzzifier::Singletons && !sampled_like_jfl && !exact_cog {
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: FCL's {method} samples 1000 points from the range's minimum (jFuzzyLogic); fuzzylite's `{} {}` samples {} midpoints, so results differ slightly",
                    o.var.name,
                    d.kind.name(),
                    d.resolution,
                    d.resolution
                ),
            );
        }
        let _ = writeln!(w, "    METHOD : {method};");
        if o.lock_previous {
            let _ = writeln!(w, "    DEFAULT := NC;");
        } else if !o.default.is_nan() {
            let _ = writeln!(w, "    DEFAULT := {};", num(o.default));
        }
        if !one_accu {
            let _ = writeln!(w, "    ACCU : {};", fcl_snorm(*accu));
        }
        let _ = writeln!(w, "END_DEFUZZIFY\n");
    }
    if !one_accu {
        warn(&mut diags, e.outputs.first().and_then(|o| o.var.span), "outputs accumulate differently: ACCU is written in each DEFUZZIFY (fuzzylite's dialect), which jFuzzyLogic does not read".into());
    }
    for b in &e.blocks {
        if !b.enabled {
            warn(&mut diags, b.span, format!("rule block `{}` is disabled: left out", b.name));
            continue;
        }
        if b.activation != Activation::General {
            error(&mut diags, b.span, format!("FCL has no activation method `{}`", b.activation.name()));
        }
        let _ = writeln!(w, "RULEBLOCK {}", if b.name.is_empty() { "No1" } else { b.name.as_str() });
        let and = b.conjunction.unwrap_or(TNorm::Min);
        let or = b.disjunction.unwrap_or(SNorm::Max);
        let _ = writeln!(w, "    AND : {};", fcl_tnorm(and));
        let _ = writeln!(w, "    OR : {};", fcl_snorm(or));
        let paired = matches!(
            (and, or),
            (TNorm::Min, SNorm::Max)
                | (TNorm::Product, SNorm::AlgebraicSum)
                | (TNorm::BoundedDifference, SNorm::BoundedSum)
                | (TNorm::DrasticProduct, SNorm::DrasticSum)
                | (TNorm::NilpotentMinimum, SNorm::NilpotentMaximum)
                | (TNorm::HamacherProduct, SNorm::EinsteinSum)
        );
        let uses = |and: bool| b.rules.iter().any(|r| r.antecedent.uses(and));
        if !paired && uses(true) && uses(false) {
            warn(
                &mut diags,
                b.span,
                "jFuzzyLogic sets OR as the De Morgan dual of AND (and back); this block's pair is not dual"
                    .into(),
            );
        }
        let imp = b.implication.unwrap_or(TNorm::Min);
        if !matches!(imp, TNorm::Min | TNorm::Product) {
            warn(
                &mut diags,
                b.span,
                format!("jFuzzyLogic's ACT is MIN or PROD; `{}` is fuzzylite's dialect", fcl_tnorm(imp)),
            );
        }
        let _ = writeln!(w, "    ACT : {};", fcl_tnorm(imp));
        if one_accu {
            if let Some(a) = accus.first() {
                let _ = writeln!(w, "    ACCU : {};", fcl_snorm(*a));
            }
        }
        for (i, r) in b.rules.iter().enumerate() {
            let hedged = {
                let mut props = Vec::new();
                r.antecedent.propositions(&mut props);
                props
                    .iter()
                    .any(|p| matches!(p, Expr::Is { hedges, .. } if hedges.iter().any(|h| *h != Hedge::Not)))
                    || r.consequents.iter().any(|c| !c.hedges.is_empty())
            };
            if hedged {
                warn(
                    &mut diags,
                    r.span,
                    "FCL has no hedges but NOT: jFuzzyLogic does not read this rule".into(),
                );
            }
            if r.antecedent.reads_outputs() {
                warn(&mut diags, r.span, "this rule reads an output: fzb reads it as fuzzylite's chaining, jFuzzyLogic as its last crisp value".into());
            }
            let weight = if r.weight == 1.0 { String::new() } else { format!(" WITH {}", num(r.weight)) };
            let _ = writeln!(
                w,
                "    RULE {} : IF {} THEN {}{weight};",
                i + 1,
                expr_text(e, &r.antecedent, true, true),
                conclusions(e, r, true)
            );
        }
        let _ = writeln!(w, "END_RULEBLOCK\n");
    }
    let _ = writeln!(w, "END_FUNCTION_BLOCK");
    (s, diags)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_round_trip() {
        for x in [0.1, 1.0, -2.5, 1e-7, 1e300, 0.333, 1.0 / 3.0] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x, "{}", num(x));
        }
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(f64::NAN), "nan");
    }
}
