//! Writing an [`Engine`] as FCL text, as jFuzzyLogic reads it.
//!
//! Where FCL or jFuzzyLogic cannot say the same thing, the writer says so: an error when the
//! meaning would change (disabled variables, activation methods other than `General`, function
//! terms), a warning when it changes only in ways docs/interop.md describes (sampling of
//! fuzzylite's defuzzifiers, input clamping, hedges jFuzzyLogic does not read).

use std::fmt::Write;

use super::JFUZZYLOGIC_POINTS;
use crate::diagnostic::Diagnostic;
use crate::interop::codes::InteropCode as C;
use crate::interop::fll;
use crate::interop::ir::*;
use crate::interop::vocab::{self, SNORMS, TNORMS};
use crate::interop::write::{at, conclusions, engine_span, expr_text, num};
use crate::membership::Shape;
use crate::operators::{Hedge, SNorm, TNorm};
use crate::plan::{Activation, FlatDefuzzifier};
use crate::source::{SourceMap, Span};

fn fcl_tnorm(t: TNorm) -> &'static str {
    vocab::fcl(TNORMS, t).unwrap_or("MIN")
}

fn fcl_snorm(s: SNorm) -> &'static str {
    vocab::fcl(SNORMS, s).unwrap_or("MAX")
}

/// An FCL term definition, and whether jFuzzyLogic reads it (`false`: fuzzylite's dialect).
/// Functions are written (in fuzzylite's dialect) only as terms of weighted outputs (`names`:
/// the engine's variables, which they may read).
fn fcl_term(t: &Term, weighted: Option<&[String]>) -> Option<(String, bool)> {
    let p = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    let points = |pts: &[(f64, f64)], h: f64| {
        pts.iter().map(|(x, y)| format!("({}, {})", num(*x), num(y * h))).collect::<Vec<_>>().join(" ")
    };
    let h = t.height;
    let plain = h == 1.0;
    Some(match &t.shape {
        // A Tsukamoto term stays the monotonic shape it is (points would not be inverted).
        Shape::Ramp { .. } if weighted.is_some() => (fll::write::term(t, &[]), false),
        Shape::Singleton { x } if plain => (num(*x), true),
        Shape::Points { points: pts } => (points(pts, h), true),
        Shape::LeftShoulder { a, b } => (points(&[(*a, 1.0), (*b, 0.0)], h), true),
        Shape::RightShoulder { a, b } => (points(&[(*a, 0.0), (*b, 1.0)], h), true),
        Shape::Ramp { start, end } if start < end => (points(&[(*start, 0.0), (*end, 1.0)], h), true),
        Shape::Ramp { start, end } => (points(&[(*end, 1.0), (*start, 0.0)], h), true),
        Shape::Function { .. } if weighted.is_none() => return None,
        Shape::Constant { value } => (num(*value), true),
        s => match s.numeric() {
            Some((kind, params)) if plain && kind.fcl.is_some() => {
                let fcl = kind.fcl.as_ref().expect("checked in the guard");
                let jfl: Vec<f64> =
                    fcl.order.iter().zip(fcl.scale).map(|(&i, &scale)| scale * params[i]).collect();
                (format!("{} {}", fcl.name, p(&jfl)), true)
            }
            _ => (fll::write::term(t, weighted.unwrap_or(&[])), false),
        },
    })
}

pub(crate) fn write(e: &Engine, _sources: &SourceMap) -> (String, Vec<Diagnostic>) {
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
    let names = fll::write::variable_names(e);
    let term_lines = |w: &mut String, d: &mut Vec<Diagnostic>, v: &Variable, weighted: bool| {
        for t in &v.terms {
            match fcl_term(t, weighted.then_some(&names[..])) {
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
        term_lines(w, &mut diags, v, false);
        let _ = writeln!(w, "END_FUZZIFY\n");
    }
    // One accumulation for the whole engine goes in each RULEBLOCK (jFuzzyLogic); otherwise
    // each output's goes in its DEFUZZIFY (fuzzylite's dialect).
    // A weighted output aggregates only by its own DEFUZZIFY's ACCU (how fuzzylite writes it).
    let accus: Vec<SNorm> = e.outputs.iter().map(|o| o.aggregation.unwrap_or(SNorm::UnboundedSum)).collect();
    let integrated: Vec<SNorm> = e
        .outputs
        .iter()
        .zip(&accus)
        .filter(|(o, _)| o.defuzzifier.kind.weighted().is_none())
        .map(|(_, a)| *a)
        .collect();
    let one_accu = integrated.windows(2).all(|p| p[0] == p[1]);
    for (o, accu) in e.outputs.iter().zip(&accus) {
        let _ = writeln!(w, "DEFUZZIFY {}", o.var.name);
        let d = o.defuzzifier;
        let (min, max) = (o.var.min, o.var.max);
        let exact_cog =
            d.kind.integrates() && d.resolution == JFUZZYLOGIC_POINTS && d.sampling == Sampling::Midpoint;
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
        let weighted = d.kind.weighted();
        term_lines(w, &mut diags, &o.var, weighted.is_some());
        let method = match d.kind {
            // fuzzylite writes every weighted average as COGS; fzb reads it back by the terms.
            FlatDefuzzifier::WeightedAverage(_) => "COGS",
            FlatDefuzzifier::WeightedSum(_) => {
                error(
                    &mut diags,
                    o.var.span,
                    format!("`{}`: FCL has no weighted sum (`WeightedSum`)", o.var.name),
                );
                "COGS"
            }
            kind => vocab::fcl(vocab::DEFUZZIFIERS, kind).unwrap_or("COG"),
        };
        let sampled_like_jfl = d.sampling == Sampling::Left && d.resolution == JFUZZYLOGIC_POINTS;
        if d.kind.integrates() && !sampled_like_jfl && !exact_cog {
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
        match (weighted, o.aggregation) {
            (Some(_), Some(a)) => {
                let _ = writeln!(w, "    ACCU : {};", fcl_snorm(a));
            }
            (Some(_), None) => {}
            (None, _) if !one_accu => {
                let _ = writeln!(w, "    ACCU : {};", fcl_snorm(*accu));
            }
            (None, _) => {}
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
            if let Some(a) = integrated.first() {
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
