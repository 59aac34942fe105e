//! Lowering an imported [`Engine`] to a flat [`Plan`] (fuzzylite semantics, `plan::Flat`).
//!
//! Variables keep their order (inputs, then outputs); output terms are sampled on their
//! defuzzifier's grid; one primitive behavior, named after the engine, targets every output;
//! each rule block becomes a ruleset (disabled blocks too, for listings, but only enabled ones
//! run). A proposition on a disabled variable reads 0 without its hedges (fuzzylite), and a
//! conclusion on a disabled output is dropped. Lowering a checked engine cannot fail.

use super::ir::*;
use crate::operators::{Defuzzifier, Hedge, Modulation, SNorm, TNorm};
use crate::plan::{
    Behavior, BehaviorKind, Block, Consequent, FLAT_FORMAT_VERSION, Flat, FlatDefuzzifier, FlatInput,
    FlatOutput, Grid, GridKind, Op, Operators, OutputSpec, Plan, Purpose, Role, Rule as PlanRule, Ruleset,
    Target, Term, Variable as PlanVariable,
};
use crate::source::{SourceMap, Span};

/// `file:line:column` of a span, as plan span tables keep them.
pub(super) fn location(sources: &SourceMap, span: Option<Span>) -> String {
    match span {
        Some(s) => {
            let f = sources.get(s.file);
            let (line, col) = f.line_col(s.start as usize);
            format!("{}:{line}:{col}", f.name)
        }
        None => "-".into(),
    }
}

/// The grid an output's defuzzifier samples.
pub(super) fn grid(o: &Output) -> Grid {
    let (min, max) = (o.var.min, o.var.max);
    // Weighted defuzzifiers read degrees, not samples: two points suffice.
    let n = if o.defuzzifier.kind.integrates() { o.defuzzifier.resolution.max(2) } else { 2 };
    let kind = match o.defuzzifier.sampling {
        Sampling::Midpoint => GridKind::Midpoints,
        Sampling::Left => GridKind::Left,
    };
    Grid { min, max, n, kind }
}

/// The closest fzb defuzzifier (the plan's `OutputSpec` needs one; the flat section decides).
fn spec_defuzzifier(d: FlatDefuzzifier) -> Defuzzifier {
    match d {
        FlatDefuzzifier::Centroid => Defuzzifier::Centroid,
        FlatDefuzzifier::Bisector => Defuzzifier::Bisector,
        FlatDefuzzifier::MeanOfMaximum => Defuzzifier::MeanOfMaximum,
        FlatDefuzzifier::SmallestOfMaximum => Defuzzifier::SmallestOfMaximum,
        FlatDefuzzifier::LargestOfMaximum => Defuzzifier::LargestOfMaximum,
        FlatDefuzzifier::Singletons
        | FlatDefuzzifier::WeightedAverage(_)
        | FlatDefuzzifier::WeightedSum(_) => Defuzzifier::WeightedAverage,
    }
}

pub(super) fn lower(engine: &Engine, sources: &SourceMap, fallback_name: &str) -> Plan {
    let name = if engine.name.is_empty() { fallback_name.to_string() } else { engine.name.clone() };
    let mut plan = Plan::empty(FLAT_FORMAT_VERSION, name.clone(), Modulation::Extended);
    let add = |plan: &mut Plan, v: &Variable, role: Role, out: Option<&Output>| {
        let id = plan.variables.len() as u32;
        let first = plan.terms.len() as u32;
        let spec = out.map(|o| OutputSpec {
            defuzzifier: spec_defuzzifier(o.defuzzifier.kind),
            grid: grid(o),
            default: 0f64.clamp(v.min, v.max),
        });
        for t in &v.terms {
            let g = spec.as_ref().map(|s| s.grid);
            plan.terms.push(Term::new(
                t.name.clone(),
                id,
                t.shape.clone(),
                t.height,
                (v.min, v.max),
                g,
                true, // piecewise-linear forms: the engine's closed-form centroid
            ));
        }
        plan.variables.push(PlanVariable {
            name: v.name.clone(),
            role,
            min: v.min,
            max: v.max,
            first_term: first,
            term_count: v.terms.len() as u32,
            output: spec,
        });
        plan.spans.variables.push(location(sources, v.span));
        id
    };
    for v in &engine.inputs {
        let id = add(&mut plan, v, Role::Input, None);
        plan.inputs.push(id);
    }
    for o in &engine.outputs {
        let id = add(&mut plan, &o.var, Role::Output, Some(o));
        plan.outputs.push(id);
    }
    let first_term = |plan: &Plan, v: VarRef| -> u32 {
        let id = match v {
            VarRef::Input(i) => plan.inputs[i as usize],
            VarRef::Output(i) => plan.outputs[i as usize],
        };
        plan.variables[id as usize].first_term
    };
    let mut blocks = Vec::new();
    for b in &engine.blocks {
        let mut rules = Vec::new();
        let mut spans = Vec::new();
        let mut depth = 0u32;
        for r in &b.rules {
            let mut program = Vec::new();
            let mut d = (0u32, 0u32);
            flatten(engine, &plan, &first_term, &r.antecedent, &mut program, &mut d);
            depth = depth.max(d.1);
            let consequents = r
                .consequents
                .iter()
                .filter(|c| engine.outputs[c.output as usize].var.enabled)
                .map(|c| Consequent {
                    slot: c.output,
                    term: first_term(&plan, VarRef::Output(c.output)) + c.term,
                    hedges: c.hedges.clone(),
                })
                .collect();
            rules.push(PlanRule { program, weight: r.weight, consequents });
            spans.push(location(sources, r.span));
        }
        let id = plan.rulesets.len() as u32;
        plan.rulesets.push(Ruleset {
            behavior: 0,
            purpose: Purpose::Behavior,
            operators: Operators {
                conjunction: b.conjunction.unwrap_or(TNorm::Min),
                disjunction: b.disjunction.unwrap_or(SNorm::Max),
                implication: b.implication.unwrap_or(TNorm::Min),
                aggregation: SNorm::Max,
                activation: Default::default(),
            },
            slot_vars: plan.outputs.clone(),
            rules,
            stack_depth: depth,
        });
        plan.spans.rules.push(spans);
        if b.enabled {
            blocks.push(Block { ruleset: id, activation: b.activation });
        }
    }
    if plan.rulesets.is_empty() {
        plan.rulesets.push(Ruleset {
            behavior: 0,
            purpose: Purpose::Behavior,
            operators: Operators {
                conjunction: TNorm::Min,
                disjunction: SNorm::Max,
                implication: TNorm::Min,
                aggregation: SNorm::Max,
                activation: Default::default(),
            },
            slot_vars: plan.outputs.clone(),
            rules: Vec::new(),
            stack_depth: 0,
        });
        plan.spans.rules.push(Vec::new());
    }
    plan.behaviors.push(Behavior {
        name,
        kind: BehaviorKind::Primitive,
        ruleset: 0,
        targets: plan.outputs.iter().map(|&var| Target::Output { var }).collect(),
        threshold: 0.0,
        priority: None,
        parents: Vec::new(),
    });
    plan.spans.behaviors.push(location(sources, engine.blocks.first().and_then(|b| b.span)));
    plan.flat = Some(Flat {
        compat: engine.compat,
        blocks,
        inputs: engine
            .inputs
            .iter()
            .map(|v| FlatInput { lock_range: v.lock_range, enabled: v.enabled })
            .collect(),
        outputs: engine
            .outputs
            .iter()
            .map(|o| FlatOutput {
                enabled: o.var.enabled,
                aggregation: o.aggregation,
                defuzzifier: o.defuzzifier.kind,
                default: o.default,
                lock_range: o.var.lock_range,
                lock_previous: o.lock_previous,
            })
            .collect(),
    });
    plan.format_version = plan.needed_format();
    plan
}

/// Postfix; `depth` = (current, deepest) stack height.
fn flatten(
    engine: &Engine,
    plan: &Plan,
    first_term: &dyn Fn(&Plan, VarRef) -> u32,
    e: &Expr,
    out: &mut Vec<Op>,
    depth: &mut (u32, u32),
) {
    match e {
        Expr::Is { var, hedges, term, .. } => {
            out.push(Op::Term { term: first_term(plan, *var) + term.unwrap_or(0) });
            depth.0 += 1;
            depth.1 = depth.1.max(depth.0);
            // A disabled variable reads 0, hedges not applied (fuzzylite).
            if engine.variable(*var).enabled {
                out.extend(hedges.iter().rev().map(|h| Op::Hedge { hedge: *h }));
            }
        }
        Expr::Not(a) => {
            flatten(engine, plan, first_term, a, out, depth);
            out.push(Op::Hedge { hedge: Hedge::Not });
        }
        Expr::And(a, b) | Expr::Or(a, b) => {
            flatten(engine, plan, first_term, a, out, depth);
            flatten(engine, plan, first_term, b, out, depth);
            out.push(if matches!(e, Expr::And(..)) { Op::And } else { Op::Or });
            depth.0 -= 1;
        }
    }
}
