//! Writing an [`Engine`] as `.fzb`: variables, one primitive per rule block, and a root
//! composite that always gives each primitive a DOA of exactly 1.
//!
//! The root's level rule is `if X is any T then p is FULL` with `FULL = singleton(1)` on a DOA
//! variable sampled at 0 and 1 only, so every primitive runs with α′ = 1 and its output sets
//! are fzb's sums of exactly one primitive each: the engine's semantics, not approximately.
//! What `.fzb` cannot express is an error (chaining, activation methods, an output concluded
//! by two blocks, COGS, disabled variables, parameters fzb's checker refuses); what it changes is
//! a warning and a comment in the text (a `default` other than 0 clamped into the universe,
//! inputs not clamped in the source, `lock-previous`). The text is checked by fzb's checker
//! before it is returned.

use std::fmt::Write;

use super::codes::InteropCode as C;
use super::expr;
use super::ir::*;
use super::write::{at, engine_span, num};
use crate::diagnostic::{Diagnostic, Severity};
use crate::membership::Shape;
use crate::operators::{SNorm, TNorm};
use crate::plan::{Activation, Compat, FlatDefuzzifier, Weighted};
use crate::source::{SourceMap, Span};

/// fzb's name of a shape and its arguments, or why fzb's checker would refuse it (the rules of
/// `membership::SHAPES`).
/// `names`: the engine's variables, inputs first (what Takagi-Sugeno terms read; `.fzb` lets an
/// output's function read inputs only).
fn shape(s: &Shape, names: &[String], inputs: usize) -> Result<String, String> {
    let args = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
    match s {
        Shape::Points { points } => {
            if points.iter().any(|(_, y)| !(0.0..=1.0).contains(y)) {
                return Err("points need memberships in [0, 1]".into());
            }
            let mut pts = points.clone();
            if pts.len() == 1 {
                pts.push(pts[0]); // one point is a constant, as two equal ones
            }
            let list: Vec<String> = pts.iter().map(|(x, y)| format!("({}, {})", num(*x), num(*y))).collect();
            Ok(format!("points({})", list.join(", ")))
        }
        Shape::Function { expr } => {
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            if leaves.iter().any(|l| matches!(l, crate::math::Leaf::Var(v) if *v as usize >= inputs)) {
                return Err("a function reading outputs has no .fzb form (it reads inputs only)".into());
            }
            Ok(format!("function({})", expr::to_text_reading(expr, names)))
        }
        Shape::Constant { value } => Ok(format!("constant({})", num(*value))),
        // `Σ c_i · input_i (+ k)`, as a function of the inputs.
        Shape::Linear { coefficients } => {
            let mut parts: Vec<String> = coefficients
                .iter()
                .zip(names)
                .take(inputs)
                .map(|(c, n)| format!("{} * {n}", paren(*c)))
                .collect();
            if coefficients.len() > inputs {
                parts.push(paren(coefficients[coefficients.len() - 1]));
            }
            if parts.is_empty() {
                parts.push("0".into());
            }
            Ok(format!("function({})", parts.join(" + ")))
        }
        numeric => {
            let (kind, p) = numeric.numeric().ok_or("not a numeric shape")?;
            kind.check(&p).map_err(|e| format!("`{}` is invalid ({})", kind.name, e.message))?;
            Ok(format!("{}({})", kind.name, args(&p)))
        }
    }
}

/// What a weighted defuzzifier makes of a system, for messages.
pub(super) fn weighted_system(kind: Weighted) -> &'static str {
    match kind {
        Weighted::TakagiSugeno => "Takagi-Sugeno",
        Weighted::Tsukamoto => "Tsukamoto",
    }
}

/// A number as an operand (negative ones in parentheses).
fn paren(x: f64) -> String {
    if x < 0.0 { format!("({})", num(x)) } else { num(x) }
}

fn tnorm_kw(t: TNorm) -> &'static str {
    t.keyword()
}

fn snorm_kw(s: SNorm) -> &'static str {
    s.keyword()
}

/// A fresh name: `base`, else `base_2`, `base_3`… (not in `taken`).
fn fresh(base: &str, taken: &mut Vec<String>) -> String {
    let base = if super::text::is_identifier(base) { base.to_string() } else { "rules".to_string() };
    let mut name = base.clone();
    let mut k = 2;
    while taken.contains(&name) || name == "pi" || name == "e" {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.push(name.clone());
    name
}

fn expr_text(e: &Engine, x: &Expr, top: bool) -> String {
    match x {
        Expr::Is { var, hedges, term, .. } => {
            let v = e.variable(*var);
            let mut s = format!("{} is", v.name);
            for h in hedges {
                s.push(' ');
                s.push_str(h.keyword());
            }
            // `x is any` names a term in .fzb (the proposition is 1 whatever it is).
            let t = term.unwrap_or(0) as usize;
            s.push(' ');
            s.push_str(&v.terms[t].name);
            s
        }
        Expr::Not(a) => format!("not ({})", expr_text(e, a, true)),
        Expr::And(a, b) | Expr::Or(a, b) => {
            let op = if matches!(x, Expr::And(..)) { "and" } else { "or" };
            let s = format!("{} {op} {}", expr_text(e, a, false), expr_text(e, b, false));
            if top { s } else { format!("({s})") }
        }
    }
}

pub(super) fn write(e: &Engine, _sources: &SourceMap, source_name: &str) -> (String, Vec<Diagnostic>) {
    let mut diags: Vec<Diagnostic> = Vec::new();
    let fallback = engine_span(e);
    let err = |d: &mut Vec<Diagnostic>, span: Option<Span>, m: String| {
        d.push(C::Inexpressible.error(m, at(span, fallback), "here"))
    };
    let warn = |d: &mut Vec<Diagnostic>, span: Option<Span>, m: String| {
        d.push(C::Approximate.warning(m, at(span, fallback), "here"))
    };

    if e.inputs.is_empty() {
        err(&mut diags, None, "an engine without inputs cannot be a .fzb hierarchy".into());
        return (String::new(), diags);
    }
    if e.compat == Compat::Fuzzylite6 {
        warn(&mut diags, None, "fzb's .fzb semantics are fuzzylite 8's: rules fire at any degree above 0 (fuzzylite 6: 1e-6), mean_of_maximum is the mean of all maxima".into());
    }
    for v in e.inputs.iter().chain(e.outputs.iter().map(|o| &o.var)) {
        if !v.enabled {
            err(&mut diags, v.span, format!("`{}` is disabled; .fzb has no disabled variables", v.name));
        }
        for name in std::iter::once(&v.name).chain(v.terms.iter().map(|t| &t.name)) {
            if !super::text::is_identifier(name) || (name == &v.name && (name == "pi" || name == "e")) {
                err(&mut diags, v.span, format!("`{name}` cannot be a .fzb name"));
            }
        }
    }
    let unclamped: Vec<&str> = e.inputs.iter().filter(|v| !v.lock_range).map(|v| v.name.as_str()).collect();
    if !unclamped.is_empty() {
        let span = e.inputs.iter().find(|v| !v.lock_range).and_then(|v| v.span);
        warn(
            &mut diags,
            span,
            format!(
                "fzb clamps inputs into their universes; the source does not ({}), so values outside differ",
                unclamped.join(", ")
            ),
        );
    }
    // One block per output: fzb sums across primitives where fuzzylite aggregates.
    let mut owner: Vec<Option<usize>> = vec![None; e.outputs.len()];
    for (b, block) in e.blocks.iter().enumerate().filter(|(_, b)| b.enabled) {
        if !matches!(block.activation, Activation::General | Activation::Highest { rules: 1 }) {
            err(
                &mut diags,
                block.span,
                format!(
                    "activation method `{}` has no .fzb equivalent (.fzb fires all rules or only the highest one)",
                    block.activation.name()
                ),
            );
        }
        if block.activation == (Activation::Highest { rules: 1 }) {
            warn(
                &mut diags,
                block.span,
                "`Highest 1` is written as `activation = highest`; where rules tie, fzb fires the earliest"
                    .into(),
            );
        }
        for r in &block.rules {
            if r.antecedent.reads_outputs() {
                err(
                    &mut diags,
                    r.span,
                    "this rule reads an output variable (fuzzylite's chaining); .fzb rules read only inputs"
                        .into(),
                );
            }
            if !(0.0..=1.0).contains(&r.weight) {
                err(
                    &mut diags,
                    r.span,
                    format!("weight {} is outside [0, 1], which .fzb requires", num(r.weight)),
                );
            }
            for c in &r.consequents {
                let o = c.output as usize;
                match owner[o] {
                    None => owner[o] = Some(b),
                    Some(x) if x != b => {
                        err(
                            &mut diags,
                            c.span.or(r.span),
                            format!(
                                "`{}` is concluded by two rule blocks: fuzzylite aggregates them, fzb would sum them",
                                e.outputs[o].var.name
                            ),
                        );
                        owner[o] = Some(b);
                    }
                    _ => {}
                }
            }
        }
    }
    for b in e.blocks.iter().filter(|b| !b.enabled) {
        warn(&mut diags, b.span, format!("rule block `{}` is disabled: left out", b.name));
    }

    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "// `{}`, converted from `{source_name}` by `fzb convert`.",
        if e.name.is_empty() { "engine" } else { &e.name }
    );
    if let Some(d) = &e.description {
        let _ = writeln!(w, "// {d}");
    }
    let _ = writeln!(
        w,
        "// One primitive per rule block under a root composite that gives each a DOA of exactly 1,"
    );
    let _ = writeln!(w, "// so the outputs are those of the source engine (docs/interop.md).\n");
    let mut taken: Vec<String> =
        e.inputs.iter().map(|v| v.name.clone()).chain(e.outputs.iter().map(|o| o.var.name.clone())).collect();
    let names = super::fll::write::variable_names(e);
    let terms = |w: &mut String, d: &mut Vec<Diagnostic>, v: &Variable| {
        for t in &v.terms {
            match shape(&t.shape, &names, e.inputs.len()) {
                Ok(call) => {
                    let height =
                        if t.height == 1.0 { String::new() } else { format!(" height {}", num(t.height)) };
                    if !(t.height > 0.0 && t.height <= 1.0) {
                        d.push(C::Inexpressible.error(
                            format!(
                                "height {} of `{}` is outside (0, 1], which .fzb requires",
                                num(t.height),
                                t.name
                            ),
                            at(t.span.or(v.span), fallback),
                            "here",
                        ));
                    }
                    let _ = writeln!(w, "    {} = {call}{height};", t.name);
                }
                Err(why) => d.push(C::Inexpressible.error(
                    format!("term `{}` of `{}`: {why} in .fzb", t.name, v.name),
                    at(t.span.or(v.span), fallback),
                    "here",
                )),
            }
        }
    };
    for v in &e.inputs {
        if v.terms.is_empty() {
            err(&mut diags, v.span, format!("input `{}` has no terms, which a .fzb variable needs", v.name));
        }
        let _ = writeln!(w, "input {} in [{}, {}] {{", v.name, num(v.min), num(v.max));
        terms(w, &mut diags, v);
        let _ = writeln!(w, "}}\n");
    }
    // Per output: the universe fzb samples like the source, and its operators.
    for o in &e.outputs {
        let d = o.defuzzifier;
        let (mut min, mut max) = (o.var.min, o.var.max);
        if d.sampling == Sampling::Left {
            // jFuzzyLogic samples min + i h; fzb's centroid samples midpoints: shift by h/2.
            let h = (max - min) / d.resolution as f64;
            min -= h / 2.0;
            max -= h / 2.0;
            let _ = writeln!(
                w,
                "// universe shifted by half a sample: fzb's midpoints are the source's samples min + i (max - min)/{}",
                d.resolution
            );
        }
        if d.kind == FlatDefuzzifier::Singletons {
            err(
                &mut diags,
                o.var.span,
                format!("`{}`: COGS (center of gravity of singletons) has no .fzb defuzzifier", o.var.name),
            );
        }
        // A Takagi-Sugeno weighted average or sum is .fzb's `weighted_average` or `weighted_sum`
        // over `constant` terms and functions of the inputs, a Tsukamoto one the same over
        // monotonic terms; the terms say what else cannot be written.
        let expressible = d.kind.weighted().filter(|k| super::ir::automatic(&o.var.terms) == Some(*k));
        let takagi_sugeno = expressible == Some(Weighted::TakagiSugeno);
        if takagi_sugeno && !o.var.lock_range {
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: fzb clamps outputs into [{}, {}]; the source's Takagi-Sugeno values may leave that range",
                    o.var.name,
                    num(o.var.min),
                    num(o.var.max)
                ),
            );
        }
        if o.var.min == o.var.max {
            err(
                &mut diags,
                o.var.span,
                format!("`{}`: .fzb universes are intervals, not the point {}", o.var.name, num(o.var.min)),
            );
        }
        if let (Some(kind), None) = (d.kind.weighted(), expressible) {
            err(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: .fzb has no {} outputs (`{} {}`)",
                    o.var.name,
                    weighted_system(kind),
                    d.kind.name(),
                    kind.name()
                ),
            );
        }
        let fzb_default = 0f64.clamp(min, max);
        if o.default != fzb_default {
            let _ = writeln!(
                w,
                "// default {} in the source: where no rule fires fzb gives {} (0 clamped into the universe)",
                num(o.default),
                num(fzb_default)
            );
            warn(
                &mut diags,
                o.var.span,
                format!(
                    "`{}`: .fzb cannot express `default: {}`; where no rule fires fzb gives {}",
                    o.var.name,
                    num(o.default),
                    num(fzb_default)
                ),
            );
        }
        if o.lock_previous {
            let _ = writeln!(w, "// lock-previous in the source: fzb does not keep the previous value");
            warn(&mut diags, o.var.span, format!("`{}`: .fzb cannot express `lock-previous`", o.var.name));
        }
        let _ = writeln!(w, "output {} in [{}, {}] {{", o.var.name, num(min), num(max));
        terms(w, &mut diags, &o.var);
        let _ = writeln!(w, "}}\n");
    }
    // DOA variable, primitives, composite, hierarchy.
    let doa = fresh("doa", &mut taken);
    let _ = writeln!(w, "// Sampled at 0 and 1 only: a rule firing FULL gives a DOA of exactly 1.");
    let _ = writeln!(w, "output {doa} in [0, 1] {{\n    FULL = singleton(1);\n}}\n");
    let root = fresh(if e.name.is_empty() { "engine" } else { &e.name }, &mut taken);
    let mut children = Vec::new();
    for (b, block) in e.blocks.iter().enumerate().filter(|(_, b)| b.enabled) {
        let outs: Vec<usize> = (0..e.outputs.len()).filter(|o| owner[*o] == Some(b)).collect();
        if outs.is_empty() {
            continue;
        }
        // Outputs of one primitive share its operators: aggregation, defuzzifier, resolution.
        let first = &e.outputs[outs[0]];
        for &o in &outs[1..] {
            let x = &e.outputs[o];
            if x.aggregation != first.aggregation
                || x.defuzzifier.kind != first.defuzzifier.kind
                || x.defuzzifier.resolution != first.defuzzifier.resolution
            {
                err(
                    &mut diags,
                    x.var.span,
                    format!(
                        "`{}` and `{}` are concluded by one rule block but aggregate or defuzzify differently; .fzb sets these per behavior",
                        first.var.name, x.var.name
                    ),
                );
            }
        }
        let name = fresh(if block.name.is_empty() { "rules" } else { &block.name }, &mut taken);
        children.push(name.clone());
        let mut reads: Vec<&str> = Vec::new();
        for r in &block.rules {
            let mut props = Vec::new();
            r.antecedent.propositions(&mut props);
            for p in props {
                if let Expr::Is { var: VarRef::Input(i), .. } = p {
                    let n = e.inputs[*i as usize].name.as_str();
                    if !reads.contains(&n) {
                        reads.push(n);
                    }
                }
            }
        }
        if reads.is_empty() {
            reads.extend(e.inputs.first().map(|v| v.name.as_str()));
        }
        let outputs: Vec<&str> = outs.iter().map(|o| e.outputs[*o].var.name.as_str()).collect();
        let _ = writeln!(w, "primitive {name} {{");
        let _ = writeln!(w, "    inputs {};", reads.join(", "));
        let _ = writeln!(w, "    outputs {};", outputs.join(", "));
        let defuzzifier = match first.defuzzifier.kind {
            FlatDefuzzifier::Centroid | FlatDefuzzifier::Singletons => "centroid",
            FlatDefuzzifier::WeightedSum(_) => "weighted_sum",
            FlatDefuzzifier::WeightedAverage(_) => "weighted_average",
            FlatDefuzzifier::Bisector => {
                warn(
                    &mut diags,
                    first.var.span,
                    format!("`{}`: fzb's bisector is fuzzylite 6's, not fuzzylite 7/8's", first.var.name),
                );
                "bisector"
            }
            FlatDefuzzifier::MeanOfMaximum => "mean_of_maximum",
            FlatDefuzzifier::SmallestOfMaximum => "smallest_of_maximum",
            FlatDefuzzifier::LargestOfMaximum => "largest_of_maximum",
        };
        let _ = writeln!(w, "    operators {{");
        if let Some(c) = block.conjunction {
            let _ = writeln!(w, "        conjunction = {};", tnorm_kw(c));
        }
        if let Some(d) = block.disjunction {
            let _ = writeln!(w, "        disjunction = {};", snorm_kw(d));
        }
        let _ = writeln!(w, "        implication = {};", tnorm_kw(block.implication.unwrap_or(TNorm::Min)));
        let _ = writeln!(
            w,
            "        aggregation = {};",
            snorm_kw(first.aggregation.unwrap_or(SNorm::UnboundedSum))
        );
        let _ = writeln!(w, "        defuzzifier = {defuzzifier};");
        let _ = writeln!(w, "        resolution = {};", first.defuzzifier.resolution.max(2));
        if block.activation == (Activation::Highest { rules: 1 }) {
            let _ = writeln!(w, "        activation = highest;");
        }
        let _ = writeln!(w, "    }}");
        let _ = writeln!(w, "    rules {{");
        for r in &block.rules {
            let cons: Vec<String> = r
                .consequents
                .iter()
                .map(|c| {
                    let o = &e.outputs[c.output as usize].var;
                    let hedges: String = c.hedges.iter().map(|h| format!("{} ", h.keyword())).collect();
                    format!("{} is {hedges}{}", o.name, o.terms[c.term as usize].name)
                })
                .collect();
            if cons.is_empty() {
                continue;
            }
            let weight = if r.weight == 1.0 { String::new() } else { format!(" with {}", num(r.weight)) };
            let _ = writeln!(
                w,
                "        if {} then {}{weight};",
                expr_text(e, &r.antecedent, true),
                cons.join(" and ")
            );
        }
        let _ = writeln!(w, "    }}\n}}\n");
    }
    // The level rule reads an input with a term (inputs read only by Takagi-Sugeno terms have
    // none).
    let Some(input) = e.inputs.iter().find(|v| !v.terms.is_empty()) else {
        err(&mut diags, None, "no input has a term for the root composite's level rule to read".into());
        return (s, diags);
    };
    let _ = writeln!(w, "composite {root} {{");
    if children.is_empty() {
        err(
            &mut diags,
            None,
            "the engine has no rules concluding an output; a .fzb hierarchy needs a primitive".into(),
        );
    }
    let _ = writeln!(w, "    children {};", children.join(", "));
    let _ = writeln!(w, "    doa {doa};");
    let _ = writeln!(w, "    operators {{ defuzzifier = center_of_sums; resolution = 2; }}");
    let fulls: Vec<String> = children.iter().map(|c| format!("{c} is FULL")).collect();
    let _ = writeln!(w, "    level full reads {} {{", input.name);
    let _ =
        writeln!(w, "        if {} is any {} then {};", input.name, input.terms[0].name, fulls.join(" and "));
    let _ = writeln!(w, "    }}\n}}\n");
    let _ = writeln!(w, "hierarchy {root} {{\n    root {root};\n    level full;\n}}");
    if !diags.iter().any(|d| d.severity == Severity::Error) {
        // The text must be .fzb that fzb accepts; say so plainly if it is not.
        let checked = crate::check::check_source("converted.fzb", &s);
        if let Some(d) = checked.diagnostics.iter().find(|d| d.severity == Severity::Error) {
            let text = crate::render::short(std::slice::from_ref(d), &checked.sources);
            err(
                &mut diags,
                None,
                format!("the converted text does not check (a bug in fzb convert):\n{text}"),
            );
        }
    }
    (s, diags)
}
