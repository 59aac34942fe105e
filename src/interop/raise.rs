//! Raising a compiled `.fzb` hierarchy to an [`Engine`] for export to FLL or FCL.
//!
//! Only single-ruleset hierarchies export: one primitive (any composites above it only scale
//! its output sets, which no defuzzifier sees while its DOA is above 0), no sensors. fzb's
//! semantics carry over exactly: inputs clamp (`lock-range: true`); `centroid` is fuzzylite's
//! `Centroid`; `center_of_sums`, which samples both ends of the universe, becomes `Centroid`
//! over the universe widened by half a sample each side (whose midpoints are exactly fzb's
//! samples); the default is 0 clamped into the universe; `weighted_average` and `weighted_sum`
//! of Takagi-Sugeno or Tsukamoto outputs are fuzzylite's `WeightedAverage`/`WeightedSum` of that
//! type. What does not carry over is an error (several primitives, sensors, a weighted mean of
//! Mamdani terms' centroids) or a warning (a composite that can give the primitive no DOA, the
//! DOA a `weighted_sum` is weighed by, `bisector`'s definition, priority rulesets), at the
//! source's spans.

use super::codes::InteropCode as C;
use super::ir::*;
use crate::diagnostic::Diagnostic;
use crate::operators::{Defuzzifier as FzbDefuzzifier, Hedge};
use crate::plan::{Activation, BehaviorKind, Compat, FlatDefuzzifier, Op, Plan, Role, Target, Weighted};
use crate::source::{FileId, SourceMap, Span};

/// The span a plan location `file:line:column` points at (a zero-width span there).
pub(super) fn span_at(sources: &SourceMap, location: &str) -> Option<Span> {
    let mut parts = location.rsplitn(3, ':');
    let col: usize = parts.next()?.parse().ok()?;
    let line: usize = parts.next()?.parse().ok()?;
    let file = sources.find(parts.next()?)?;
    let text = &sources.get(file).text;
    let start = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum::<usize>();
    let offset =
        text[start..].char_indices().nth(col.saturating_sub(1)).map_or(text.len(), |(i, _)| start + i);
    let end = text[offset..].find(['\n', ';']).map_or(text.len(), |e| offset + e).max(offset);
    Some(Span::new(file, offset..end))
}

/// The engine of a single-ruleset hierarchy and the warnings of the export, or the errors.
pub fn from_plan(plan: &Plan, sources: &SourceMap) -> Result<(Engine, Vec<Diagnostic>), Vec<Diagnostic>> {
    let mut diags = Vec::new();
    let fallback = Span::new(FileId(0), 0..0);
    let at = |loc: &str| span_at(sources, loc).unwrap_or(fallback);
    let primitives: Vec<usize> =
        (0..plan.behaviors.len()).filter(|b| plan.behaviors[*b].kind == BehaviorKind::Primitive).collect();
    if plan.flat.is_some() {
        diags.push(C::Inexpressible.error(
            "this plan is an imported engine: convert its FLL or FCL file",
            fallback,
            "here",
        ));
        return Err(diags);
    }
    if primitives.len() != 1 {
        let names: Vec<&str> = primitives.iter().map(|b| plan.behaviors[*b].name.as_str()).collect();
        let span = plan.spans.behaviors.first().map_or(fallback, |l| at(l));
        let mut d = C::Inexpressible.error(
            format!(
                "hierarchy `{}` has {} primitive behaviors ({}); FLL and FCL hold one rule base",
                plan.hierarchy,
                names.len(),
                names.join(", ")
            ),
            span,
            "this hierarchy",
        );
        d.help = Some("export a hierarchy with a single primitive (its outputs are summed across primitives in fzb, aggregated in fuzzylite)".into());
        diags.push(d);
        return Err(diags);
    }
    let p = primitives[0];
    let beh = &plan.behaviors[p];
    let rs = &plan.rulesets[beh.ruleset as usize];
    let beh_span = at(&plan.spans.behaviors[p]);
    // Inputs: the plan's crisp inputs; a sensor in a rule cannot be expressed.
    let mut reads_sensor = false;
    for r in &rs.rules {
        for op in &r.program {
            if let Op::Term { term } = op {
                reads_sensor |= plan.var(plan.terms[*term as usize].var).role == Role::Sensor;
            }
        }
    }
    if reads_sensor {
        diags.push(C::Inexpressible.error(
            format!("`{}` reads a sensor; FLL and FCL have only crisp inputs", beh.name),
            beh_span,
            "this behavior",
        ));
    }
    if beh.priority.is_some() {
        diags.push(C::Approximate.warning(
            format!("the priority ruleset of `{}` is not exported (it affects no motor output)", beh.name),
            beh_span,
            "has a priority ruleset",
        ));
    }
    // A parent that always gives FULL (`x is any T`) keeps the primitive running; others may not.
    for &parent in &beh.parents {
        let pr = &plan.rulesets[plan.behaviors[parent as usize].ruleset as usize];
        let slot = plan.behaviors[parent as usize]
            .targets
            .iter()
            .position(|t| *t == Target::Child { behavior: p as u32 });
        let always = pr.rules.iter().any(|r| {
            matches!(r.program.as_slice(), [Op::Term { .. }, Op::Hedge { hedge: Hedge::Any }])
                && r.weight > 0.0
                && r.consequents.iter().any(|c| Some(c.slot as usize) == slot && c.hedges.is_empty())
        });
        if !always {
            diags.push(C::Approximate.warning(
                format!(
                    "exported without `{}` above it: where it gives `{}` no DOA, fzb outputs the default and the exported engine does not",
                    plan.behaviors[parent as usize].name, beh.name
                ),
                at(&plan.spans.behaviors[parent as usize]),
                "this composite",
            ));
        }
    }
    let variable = |v: u32, lock: bool| {
        let var = plan.var(v);
        Variable {
            name: var.name.clone(),
            span: span_at(sources, &plan.spans.variables[v as usize]),
            description: None,
            enabled: true,
            min: var.min,
            max: var.max,
            lock_range: lock,
            terms: plan
                .terms_of(v)
                .iter()
                .map(|t| Term { name: t.name.clone(), span: None, shape: t.shape.clone(), height: t.height })
                .collect(),
        }
    };
    let inputs: Vec<Variable> = plan.inputs.iter().map(|v| variable(*v, true)).collect();
    // (A Takagi-Sugeno function reads inputs by plan variable; the engine numbers them in order.)
    let renumber = |shape: &mut crate::membership::Shape| {
        if let crate::membership::Shape::Function { expr } = shape {
            super::expr::renumber(expr, &mut |v| plan.inputs.iter().position(|x| *x == v).map(|i| i as u32));
        }
    };

    let mut outputs = Vec::new();
    for t in &beh.targets {
        let Target::Output { var } = *t else { continue };
        let spec = plan.var(var).output.as_ref().expect("outputs have a spec");
        let mut v = variable(var, true);
        for t in &mut v.terms {
            renumber(&mut t.shape);
        }
        let default = 0f64.clamp(v.min, v.max);
        let n = spec.grid.n;
        let kind = match spec.defuzzifier {
            FzbDefuzzifier::CenterOfSums | FzbDefuzzifier::Centroid => FlatDefuzzifier::Centroid,
            FzbDefuzzifier::Bisector => {
                diags.push(C::Approximate.warning(
                    format!(
                        "`{}`: fzb's bisector is fuzzylite 6's; fuzzylite 7/8 compute `Bisector` otherwise",
                        v.name
                    ),
                    v.span.unwrap_or(beh_span),
                    "bisector",
                ));
                FlatDefuzzifier::Bisector
            }
            FzbDefuzzifier::MeanOfMaximum => FlatDefuzzifier::MeanOfMaximum,
            FzbDefuzzifier::SmallestOfMaximum => FlatDefuzzifier::SmallestOfMaximum,
            FzbDefuzzifier::LargestOfMaximum => FlatDefuzzifier::LargestOfMaximum,
            d @ (FzbDefuzzifier::WeightedAverage | FzbDefuzzifier::WeightedSum) => {
                // Takagi-Sugeno (values) and Tsukamoto (monotonic) outputs are fuzzylite's; a
                // weighted mean of Mamdani terms' centroids is fzb's own.
                let terms = plan.terms_of(var);
                let kind = if plan.tsukamoto_output(var) {
                    Some(Weighted::Tsukamoto)
                } else if !terms.is_empty() && terms.iter().all(|t| t.shape.is_takagi_sugeno()) {
                    Some(Weighted::TakagiSugeno)
                } else {
                    None
                };
                match kind {
                    Some(kind) if d == FzbDefuzzifier::WeightedAverage => {
                        FlatDefuzzifier::WeightedAverage(kind)
                    }
                    Some(kind) => {
                        diags.push(C::Approximate.warning(
                            format!(
                                "`{}`: fzb weighs the sum by the DOA of `{}`; the exported engine sums as if it were 1",
                                v.name, beh.name
                            ),
                            v.span.unwrap_or(beh_span),
                            "weighted_sum",
                        ));
                        FlatDefuzzifier::WeightedSum(kind)
                    }
                    None => {
                        diags.push(C::Inexpressible.error(
                            format!(
                                "`{}`: fzb's {} of term centroids has no FLL or FCL equivalent (fuzzylite's weigh values or invert monotonic terms)",
                                v.name,
                                d.keyword()
                            ),
                            v.span.unwrap_or(beh_span),
                            d.keyword(),
                        ));
                        FlatDefuzzifier::Centroid
                    }
                }
            }
        };
        if spec.defuzzifier == FzbDefuzzifier::CenterOfSums {
            // Midpoints of [min - h/2, max + h/2] with n samples are min + i h, fzb's samples.
            let h = spec.grid.step();
            v.min -= h / 2.0;
            v.max += h / 2.0;
            v.description = Some(format!(
                "fzb center_of_sums over [{}, {}]: range widened by half a sample so that fuzzylite's midpoints are fzb's samples",
                super::write::num(v.min + h / 2.0),
                super::write::num(v.max - h / 2.0)
            ));
        }
        outputs.push(Output {
            var: v,
            aggregation: Some(rs.operators.aggregation),
            defuzzifier: Defuzzifier { kind, resolution: n, sampling: Sampling::Midpoint },
            default,
            lock_previous: false,
        });
    }
    let input_of = |v: u32| plan.inputs.iter().position(|x| *x == v);
    let mut rules = Vec::new();
    for (k, r) in rs.rules.iter().enumerate() {
        let span = span_at(sources, &plan.spans.rules[beh.ruleset as usize][k]);
        let mut stack: Vec<Expr> = Vec::new();
        for op in &r.program {
            match *op {
                Op::Term { term } => {
                    let t = &plan.terms[term as usize];
                    let Some(i) = input_of(t.var) else { continue };
                    let local = term - plan.var(t.var).first_term;
                    stack.push(Expr::Is {
                        var: VarRef::Input(i as u32),
                        hedges: Vec::new(),
                        term: Some(local),
                        span: None,
                    });
                }
                Op::Hedge { hedge } => {
                    let top = stack.pop();
                    stack.push(match top {
                        Some(Expr::Is { var, mut hedges, term, span }) => {
                            hedges.insert(0, hedge);
                            Expr::Is { var, hedges, term, span }
                        }
                        Some(e) => Expr::Not(Box::new(e)),
                        None => continue,
                    });
                }
                Op::And | Op::Or => {
                    let (Some(b), Some(a)) = (stack.pop(), stack.pop()) else { continue };
                    stack.push(if *op == Op::And {
                        Expr::And(Box::new(a), Box::new(b))
                    } else {
                        Expr::Or(Box::new(a), Box::new(b))
                    });
                }
            }
        }
        let Some(antecedent) = stack.pop() else { continue };
        let consequents = r
            .consequents
            .iter()
            .map(|c| {
                let var = rs.slot_vars[c.slot as usize];
                Conclusion {
                    output: c.slot,
                    hedges: c.hedges.clone(),
                    term: c.term - plan.var(var).first_term,
                    span: None,
                }
            })
            .collect();
        rules.push(Rule { span, antecedent, consequents, weight: r.weight });
    }
    let block = RuleBlock {
        name: beh.name.clone(),
        span: Some(beh_span),
        description: None,
        enabled: true,
        conjunction: Some(rs.operators.conjunction),
        disjunction: Some(rs.operators.disjunction),
        implication: Some(rs.operators.implication),
        activation: match rs.operators.activation {
            crate::operators::RuleActivation::All => Activation::General,
            crate::operators::RuleActivation::Highest => Activation::Highest { rules: 1 },
        },
        rules,
    };
    if diags.iter().any(|d| d.severity == crate::diagnostic::Severity::Error) {
        return Err(diags);
    }
    let engine = Engine {
        name: plan.hierarchy.clone(),
        description: Some(format!("exported by fzb from hierarchy `{}`", plan.hierarchy)),
        inputs,
        outputs,
        blocks: vec![block],
        compat: Compat::Fuzzylite8,
    };
    Ok((engine, diags))
}
