//! Writing an [`Engine`] as a MATLAB `.fis` file, as fuzzylite writes it.
//!
//! FIS has one set of operators and one defuzzifier for the whole system and rules that are flat
//! conjunctions or disjunctions of at most one proposition per variable; what else an engine
//! says is an error (`I0501`: several or disabled rule blocks, activation methods other than
//! `General`, outputs that defuzzify or aggregate differently, chaining, nested or mixed
//! connectives, hedge combinations without a code, disabled variables, `WeightedSum` beside
//! `WeightedAverage`) or a warning where FIS keeps less (`I0502`: defaults, locks, resolutions,
//! heights and functions, which only fuzzylite reads).

use std::fmt::Write;

use super::super::vocab;
use super::{DEFUZZ_NAMES, HEDGE_CODES, MFS};
use crate::diagnostic::Diagnostic;
use crate::interop::codes::InteropCode as C;
use crate::interop::expr;
use crate::interop::fll::write::variable_names;
use crate::interop::ir::*;
use crate::interop::write::{at, engine_span, num};
use crate::membership::Shape;
use crate::operators::{Hedge, SNorm, TNorm};
use crate::plan::{Activation, FlatDefuzzifier, Weighted};
use crate::source::Span;

fn tnorm(t: TNorm) -> &'static str {
    vocab::fis(vocab::TNORMS, t).unwrap_or("min")
}

fn snorm(s: SNorm) -> &'static str {
    vocab::fis(vocab::SNORMS, s).unwrap_or("max")
}

/// `'type',[params]` of a term, and whether MATLAB reads it (`false`: fuzzylite's extension);
/// `singletons`: the term of a COGS output, a constant.
fn mf(t: &Term, names: &[String], singletons: bool) -> (String, bool) {
    let p = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    let with_height = |v: &[f64]| {
        let mut v = v.to_vec();
        if t.height != 1.0 {
            v.push(t.height);
        }
        p(&v)
    };
    let plain = t.height == 1.0;
    match &t.shape {
        Shape::Constant { value } => (format!("'constant',[{}]", num(*value)), true),
        Shape::Linear { coefficients } => (format!("'linear',[{}]", p(coefficients)), true),
        Shape::Function { expr } => (format!("'function',[{}]", expr::to_text_reading(expr, names)), false),
        Shape::Points { points } => {
            let flat: Vec<f64> = points.iter().flat_map(|(x, y)| [*x, *y]).collect();
            (format!("'discretemf',[{}]", with_height(&flat)), false)
        }
        Shape::LeftShoulder { a, b } => (format!("'rampmf',[{}]", with_height(&[*b, *a])), false),
        Shape::RightShoulder { a, b } => (format!("'rampmf',[{}]", with_height(&[*a, *b])), false),
        Shape::Singleton { x } if singletons => (format!("'constant',[{}]", num(*x)), true),
        Shape::Singleton { x } => (format!("'rectmf',[{}]", with_height(&[*x, *x])), false),
        shape => {
            let Some((kind, params)) = shape.numeric() else { return (String::new(), false) };
            let Some((name, _, order)) = MFS.iter().find(|(_, fll, _)| Some(*fll) == kind.fll) else {
                return (String::new(), false);
            };
            let fis: Vec<f64> = order.iter().map(|&k| params[k]).collect();
            let matlab = plain
                && [
                    "trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "pimf",
                    "smf", "zmf",
                ]
                .contains(name);
            (format!("'{name}',[{}]", with_height(&fis)), matlab)
        }
    }
}

/// The FIS code of a proposition: term number plus its hedges' code, negative for `not`.
fn code(term: Option<u32>, hedges: &[Hedge]) -> Option<String> {
    let (negated, rest) = match hedges.first() {
        Some(Hedge::Not) => (true, &hedges[1..]),
        _ => (false, hedges),
    };
    let plus = if rest.is_empty() { 0.0 } else { HEDGE_CODES.iter().find(|(_, h)| *h == rest)?.0 };
    let base = term.map_or(0.0, |t| (t + 1) as f64);
    let value = base + plus;
    Some(format!("{}{}", if negated { "-" } else { "" }, num(value)))
}

/// The propositions of a flat `and` (or `or`) chain, `None` when the antecedent is not one.
fn flat<'a>(e: &'a Expr, and: &mut Option<bool>, out: &mut Vec<&'a Expr>) -> bool {
    match e {
        Expr::Is { .. } => {
            out.push(e);
            true
        }
        Expr::And(a, b) | Expr::Or(a, b) => {
            let this = matches!(e, Expr::And(..));
            if and.is_some_and(|x| x != this) {
                return false;
            }
            *and = Some(this);
            flat(a, and, out) && flat(b, and, out)
        }
        Expr::Not(_) => false,
    }
}

pub(crate) fn write(e: &Engine) -> (String, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let fallback = engine_span(e);
    let error = |d: &mut Vec<Diagnostic>, span: Option<Span>, message: String| {
        d.push(C::Inexpressible.error(message, at(span, fallback), "here"));
    };
    let warn = |d: &mut Vec<Diagnostic>, span: Option<Span>, message: String| {
        d.push(C::Approximate.warning(message, at(span, fallback), "here"));
    };
    let blocks: Vec<&RuleBlock> = e.blocks.iter().filter(|b| b.enabled).collect();
    if blocks.len() > 1 {
        error(
            &mut diags,
            blocks[1].span,
            "FIS has one set of rules; this engine has several rule blocks".into(),
        );
    }
    for b in e.blocks.iter().filter(|b| !b.enabled) {
        error(&mut diags, b.span, format!("rule block `{}` is disabled; FIS has no disabled rules", b.name));
    }
    let block = blocks.first().copied();
    if let Some(b) = block.filter(|b| b.activation != Activation::General) {
        error(&mut diags, b.span, format!("FIS has no activation method `{}`", b.activation.name()));
    }
    // One defuzzifier and aggregation for every output.
    let first = e.outputs.first();
    for o in &e.outputs[1.min(e.outputs.len())..] {
        let f = first.expect("outputs after the first");
        let same_kind = o.defuzzifier.kind == f.defuzzifier.kind
            || (o.defuzzifier.kind.weighted().is_some()
                && matches!(
                    (o.defuzzifier.kind, f.defuzzifier.kind),
                    (FlatDefuzzifier::WeightedAverage(_), FlatDefuzzifier::WeightedAverage(_))
                        | (FlatDefuzzifier::WeightedSum(_), FlatDefuzzifier::WeightedSum(_))
                ));
        if !same_kind || (o.defuzzifier.kind.integrates() && o.aggregation != f.aggregation) {
            error(
                &mut diags,
                o.var.span,
                format!(
                    "FIS has one defuzzifier and aggregation for all outputs; `{}` and `{}` differ",
                    f.var.name, o.var.name
                ),
            );
        }
    }
    let defuzz = first.map_or("centroid", |o| match o.defuzzifier.kind {
        FlatDefuzzifier::WeightedAverage(_) => "wtaver",
        FlatDefuzzifier::WeightedSum(_) => "wtsum",
        FlatDefuzzifier::Singletons => "wtaver",
        kind => DEFUZZ_NAMES.iter().find(|(_, k)| *k == Some(kind)).map_or("centroid", |(n, _)| n),
    });
    let kinds: Vec<Option<Weighted>> = e.outputs.iter().map(|o| o.defuzzifier.kind.weighted()).collect();
    let ty = if kinds.iter().all(|k| *k == Some(Weighted::TakagiSugeno)) && !kinds.is_empty() {
        "sugeno"
    } else if kinds.iter().all(|k| *k == Some(Weighted::Tsukamoto)) && !kinds.is_empty() {
        "tsukamoto"
    } else {
        "mamdani"
    };
    let names = variable_names(e);
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "[System]");
    let _ = writeln!(w, "Name='{}'", if e.name.is_empty() { "engine" } else { &e.name });
    let _ = writeln!(w, "Type='{ty}'");
    let _ = writeln!(w, "Version=2.0");
    let _ = writeln!(w, "NumInputs={}", e.inputs.len());
    let _ = writeln!(w, "NumOutputs={}", e.outputs.len());
    let rules: Vec<&Rule> = block.map_or(Vec::new(), |b| b.rules.iter().collect());
    let _ = writeln!(w, "NumRules={}", rules.len());
    let _ = writeln!(w, "AndMethod='{}'", tnorm(block.and_then(|b| b.conjunction).unwrap_or(TNorm::Min)));
    let _ = writeln!(w, "OrMethod='{}'", snorm(block.and_then(|b| b.disjunction).unwrap_or(SNorm::Max)));
    let _ = writeln!(w, "ImpMethod='{}'", tnorm(block.and_then(|b| b.implication).unwrap_or(TNorm::Min)));
    let _ = writeln!(w, "AggMethod='{}'", snorm(first.and_then(|o| o.aggregation).unwrap_or(SNorm::Max)));
    let _ = writeln!(w, "DefuzzMethod='{defuzz}'");
    let mut fuzzylite_only: Vec<(String, Option<Span>)> = Vec::new();
    let mut section =
        |w: &mut String, d: &mut Vec<Diagnostic>, title: String, v: &Variable, singletons: bool| {
            let _ = writeln!(w, "\n[{title}]");
            let _ = writeln!(w, "Name='{}'", v.name);
            let _ = writeln!(w, "Range=[{} {}]", num(v.min), num(v.max));
            let _ = writeln!(w, "NumMFs={}", v.terms.len());
            for (k, t) in v.terms.iter().enumerate() {
                let (text, matlab) = mf(t, &names, singletons);
                if !matlab {
                    fuzzylite_only.push((t.name.clone(), t.span));
                }
                let _ = writeln!(w, "MF{}='{}':{text}", k + 1, t.name);
            }
            if !v.enabled {
                d.push(C::Inexpressible.error(
                    format!("`{}` is disabled; FIS has no disabled variables", v.name),
                    at(v.span, fallback),
                    "here",
                ));
            }
        };
    for (i, v) in e.inputs.iter().enumerate() {
        section(w, &mut diags, format!("Input{}", i + 1), v, false);
        if v.lock_range {
            warn(
                &mut diags,
                v.span,
                format!(
                    "`{}`: FIS does not say `lock-range`; the input is not clamped when read back",
                    v.name
                ),
            );
        }
    }
    for (i, o) in e.outputs.iter().enumerate() {
        let singletons = o.defuzzifier.kind == FlatDefuzzifier::Singletons;
        section(w, &mut diags, format!("Output{}", i + 1), &o.var, singletons);
        if singletons && o.aggregation != Some(SNorm::UnboundedSum) {
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: COGS is written as `wtaver` over constants, which weighs each rule's activation (its aggregation is a sum)",
                    o.var.name
                ),
            );
        }
        let r = o.defuzzifier.resolution;
        if o.defuzzifier.kind.integrates() && r != 1000 && r != 100 {
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: FIS does not say the resolution {r}; read back it is 1000 (100 with `--compat fuzzylite6`)",
                    o.var.name
                ),
            );
        }
        if !o.default.is_nan() || o.lock_previous || o.var.lock_range {
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: FIS has no default, `lock-previous` or `lock-range`; read back they are nan, false, false",
                    o.var.name
                ),
            );
        }
        if o.defuzzifier.kind.integrates() && o.defuzzifier.sampling == Sampling::Left {
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: FCL's sampling from the range's minimum is read back as fuzzylite's midpoints",
                    o.var.name
                ),
            );
        }
    }
    if let Some((name, span)) = fuzzylite_only.first() {
        let list: Vec<String> = fuzzylite_only.iter().map(|(n, _)| format!("`{n}`")).collect();
        warn(
            &mut diags,
            *span,
            format!(
                "MATLAB does not read the terms {} (starting with `{name}`): written in fuzzylite's FIS dialect, which fzb and fuzzylite read",
                list.join(", ")
            ),
        );
    }
    let _ = writeln!(w, "\n[Rules]");
    for r in rules {
        let mut and = None;
        let mut props = Vec::new();
        let flat_ok = flat(&r.antecedent, &mut and, &mut props);
        let mut ins = vec!["0".to_string(); e.inputs.len()];
        let mut ok = flat_ok;
        for p in &props {
            let Expr::Is { var, hedges, term, .. } = p else { continue };
            match var {
                VarRef::Input(i) if ins[*i as usize] == "0" => match code(*term, hedges) {
                    Some(c) => ins[*i as usize] = c,
                    None => ok = false,
                },
                _ => ok = false,
            }
        }
        let mut outs = vec!["0".to_string(); e.outputs.len()];
        for c in &r.consequents {
            match code(Some(c.term), &c.hedges) {
                Some(text) if outs[c.output as usize] == "0" => outs[c.output as usize] = text,
                _ => ok = false,
            }
        }
        if !ok {
            error(
                &mut diags,
                r.span,
                "FIS rules are `and`s or `or`s of one proposition per input (no chaining, nesting or repeated variables) with fuzzylite's hedge codes".into(),
            );
        }
        let connective = if and == Some(false) { 2 } else { 1 };
        let _ = writeln!(w, "{} , {} ({}) : {connective}", ins.join(" "), outs.join(" "), num(r.weight));
    }
    (s, diags)
}
