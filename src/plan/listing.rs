//! The human-readable listing of a plan (`fzb compile --emit text`), what snapshot tests compare.
//!
//! Deterministic, one item per line, ids and names side by side; floats in shortest round-trip
//! form. Samples are summarised, not printed.

use std::fmt::Write;

use super::*;
use crate::math::{BinOp, Leaf};

/// Nine decimals at most, trailing zeros dropped: stable across harmless rounding noise.
pub(crate) fn num(x: f64) -> String {
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

pub(crate) fn shape(s: &Shape) -> String {
    // The serde form is stable and names every parameter.
    let v = serde_json::to_value(s).unwrap_or_default();
    let mut name = String::new();
    let mut args = Vec::new();
    if let serde_json::Value::Object(map) = v {
        for (k, v) in map {
            if k == "shape" {
                name = v.as_str().unwrap_or("").to_string();
            } else if let Some(f) = v.as_f64() {
                args.push(format!("{k}={}", num(f)));
            } else {
                args.push(format!("{k}={v}"));
            }
        }
    }
    format!("{name}({})", args.join(", "))
}

fn expr(plan: &Plan, e: &MathExpr) -> String {
    match e {
        MathExpr::Const(c) => num(*c),
        MathExpr::Leaf(Leaf::Var(v)) => plan.var(*v).name.clone(),
        MathExpr::Leaf(Leaf::Priority(b)) => format!("priority({})", plan.behaviors[*b as usize].name),
        MathExpr::Leaf(Leaf::X) => "x".to_string(),
        MathExpr::Neg(a) => format!("-({})", expr(plan, a)),
        MathExpr::Binary(op, a, b) => {
            let o = match op {
                BinOp::Add => "+",
                BinOp::Sub => "-",
                BinOp::Mul => "*",
                BinOp::Div => "/",
                BinOp::Rem => "%",
                BinOp::Pow => "^",
            };
            format!("({} {o} {})", expr(plan, a), expr(plan, b))
        }
        MathExpr::Call(f, args) => {
            let name = format!("{f:?}").to_lowercase();
            format!("{name}({})", args.iter().map(|a| expr(plan, a)).collect::<Vec<_>>().join(", "))
        }
    }
}

fn term_name(plan: &Plan, t: u32) -> String {
    let term = &plan.terms[t as usize];
    format!("{}.{}", plan.var(term.var).name, term.name)
}

/// The antecedent of a rule, back in infix with explicit parentheses.
fn antecedent(plan: &Plan, program: &[Op]) -> String {
    let mut stack: Vec<String> = Vec::new();
    for op in program {
        match op {
            Op::Term { term } => stack.push(term_name(plan, *term)),
            Op::Hedge { hedge } => {
                let top = stack.pop().unwrap_or_default();
                stack.push(format!("{}({top})", hedge.keyword()));
            }
            Op::And | Op::Or => {
                let b = stack.pop().unwrap_or_default();
                let a = stack.pop().unwrap_or_default();
                let word = if matches!(op, Op::And) { "and" } else { "or" };
                stack.push(format!("({a} {word} {b})"));
            }
        }
    }
    stack.pop().unwrap_or_default()
}

pub fn listing(plan: &Plan) -> String {
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "plan {} (format {})", plan.hierarchy, plan.format_version);
    let _ = writeln!(w, "modulation {}", plan.modulation.keyword());
    let names = |ids: &[u32]| ids.iter().map(|v| plan.var(*v).name.as_str()).collect::<Vec<_>>().join(", ");
    let _ = writeln!(w, "inputs {}", names(&plan.inputs));
    let _ = writeln!(w, "outputs {}", names(&plan.outputs));
    let _ = writeln!(w, "\nvariables");
    for (i, v) in plan.variables.iter().enumerate() {
        let role = format!("{:?}", v.role).to_lowercase();
        let _ = write!(w, "  v{i} {role} {} [{}, {}]", v.name, num(v.min), num(v.max));
        if let Some(o) = &v.output {
            let _ = write!(
                w,
                " {} over {} points from {} step {} default {}",
                o.defuzzifier.keyword(),
                o.grid.n,
                num(o.grid.point(0)),
                num(o.grid.step()),
                num(o.default)
            );
        }
        let _ = writeln!(w, "  @ {}", plan.spans.variables[i]);
        for (k, t) in plan.terms_of(i as u32).iter().enumerate() {
            let id = v.first_term as usize + k;
            let text = match &t.shape {
                Shape::Function { expr: e } => format!("function({})", expr(plan, e)),
                other => shape(other),
            };
            let _ = write!(w, "    t{id} {} = {text}", t.name);
            if t.height != 1.0 {
                let _ = write!(w, " height {}", num(t.height));
            }
            if let Some(l) = &t.linear {
                let _ = write!(w, " linear[{}]", l.len());
            }
            if !t.samples.is_empty() {
                let _ = write!(w, " moments({}, {})", num(t.moments.0), num(t.moments.1));
            }
            let _ = writeln!(w);
        }
    }
    let _ = writeln!(w, "\nsteps");
    for s in &plan.steps {
        match s {
            Step::Sensor { var, expr: e } => {
                let _ = writeln!(w, "  sensor v{var} {} = {}", plan.var(*var).name, expr(plan, e));
            }
            Step::Priority { behavior, ruleset } => {
                let _ = writeln!(
                    w,
                    "  priority of {} = ruleset r{ruleset}",
                    plan.behaviors[*behavior as usize].name
                );
            }
        }
    }
    let _ = writeln!(w, "\nbehaviors (top-down)");
    for (i, b) in plan.behaviors.iter().enumerate() {
        let kind = match &b.kind {
            BehaviorKind::Primitive => "primitive".to_string(),
            BehaviorKind::Composite { level, doa } => {
                format!("composite at level {level}, doa {}", plan.var(*doa).name)
            }
        };
        let targets: Vec<String> = b
            .targets
            .iter()
            .map(|t| match t {
                Target::Output { var } => plan.var(*var).name.clone(),
                Target::Child { behavior } => plan.behaviors[*behavior as usize].name.clone(),
            })
            .collect();
        let parents: Vec<&str> =
            b.parents.iter().map(|p| plan.behaviors[*p as usize].name.as_str()).collect();
        let _ = writeln!(w, "  b{i} {} {kind}  @ {}", b.name, plan.spans.behaviors[i]);
        let _ = writeln!(
            w,
            "     targets [{}] parents [{}] threshold {} ruleset r{} priority {}",
            targets.join(", "),
            parents.join(", "),
            num(b.threshold),
            b.ruleset,
            b.priority.map_or("-".to_string(), |p| format!("r{p}"))
        );
    }
    let _ = writeln!(w, "\nrulesets");
    for (i, rs) in plan.rulesets.iter().enumerate() {
        let o = rs.operators;
        let _ = writeln!(
            w,
            "  r{i} {} of {}: and={} or={} implication={} aggregation={}{} stack={}",
            format!("{:?}", rs.purpose).to_lowercase(),
            plan.behaviors[rs.behavior as usize].name,
            o.conjunction.keyword(),
            o.disjunction.keyword(),
            o.implication.keyword(),
            // A flat engine aggregates per output (its section below).
            if plan.flat.is_some() { "per-output" } else { o.aggregation.keyword() },
            // Shown only when not the default, so listings of earlier plans read the same.
            if o.activation == crate::operators::RuleActivation::All {
                String::new()
            } else {
                format!(" activation={}", o.activation.keyword())
            },
            rs.stack_depth
        );
        for (k, r) in rs.rules.iter().enumerate() {
            let cons: Vec<String> = r
                .consequents
                .iter()
                .map(|c| {
                    let hedges: String = c.hedges.iter().map(|h| format!("{} ", h.keyword())).collect();
                    let target = match rs.purpose {
                        Purpose::Priority => plan.var(rs.slot_vars[0]).name.clone(),
                        Purpose::Behavior => {
                            match plan.behaviors[rs.behavior as usize].targets[c.slot as usize] {
                                Target::Output { var } => plan.var(var).name.clone(),
                                Target::Child { behavior } => plan.behaviors[behavior as usize].name.clone(),
                            }
                        }
                    };
                    format!("{target} is {hedges}{}", plan.terms[c.term as usize].name)
                })
                .collect();
            let weight = if r.weight == 1.0 { String::new() } else { format!(" with {}", num(r.weight)) };
            let _ = writeln!(
                w,
                "    {k}: if {} then {}{weight}  @ {}",
                antecedent(plan, &r.program),
                cons.join(" and "),
                plan.spans.rules[i][k]
            );
        }
    }
    if let Some(flat) = &plan.flat {
        flat_section(w, plan, flat);
    }
    out
}

/// The semantics of an imported engine (`plan::Flat`).
fn flat_section(w: &mut String, plan: &Plan, flat: &Flat) {
    let _ = writeln!(w, "\nflat engine ({})", flat.compat.keyword());
    for b in &flat.blocks {
        let _ = writeln!(w, "  block r{} activation {:?}", b.ruleset, b.activation);
    }
    for (v, i) in plan.inputs.iter().zip(&flat.inputs) {
        let _ =
            writeln!(w, "  input {} lock_range {} enabled {}", plan.var(*v).name, i.lock_range, i.enabled);
    }
    for (v, o) in plan.outputs.iter().zip(&flat.outputs) {
        let _ = writeln!(
            w,
            "  output {} {} aggregation {} default {} lock_range {} lock_previous {} enabled {}",
            plan.var(*v).name,
            match o.defuzzifier.weighted() {
                Some(kind) => format!("{} {}", o.defuzzifier.name(), kind.name()),
                None => o.defuzzifier.name().to_string(),
            },
            o.aggregation.map_or("none", |a| a.keyword()),
            if o.default.is_nan() { "nan".to_string() } else { num(o.default) },
            o.lock_range,
            o.lock_previous,
            o.enabled
        );
    }
}
