//! [`ValidPlan`]: the only kind of plan an engine accepts, and the hierarchy and numeric half
//! of [`Plan::validate`].
//!
//! `Plan::validate` (in `mod.rs`) checks the indices and sizes; [`numbers`] then checks every
//! number the engine relies on: at most [`MAX_PLAN_SAMPLES`] samples, finite universes, grids,
//! weights, thresholds and defaults, term heights in [0, 1], shapes whose parameters are finite
//! (and, in hierarchy plans, obey the `.fzb` rules of order and sign) and whose functions read
//! only `x`, and — for output terms — samples, piecewise-linear forms
//! and moments equal to what the compiler derives from the shape (so a short `linear` table, a
//! sample above 1 or an infinite moment cannot reach the engine). A plan is wrapped in a
//! [`ValidPlan`] only by [`Plan::validated`] or [`Plan::from_json`].

use super::{BehaviorKind, Plan, Purpose, Target, Term, Weighted};
use crate::limits::{self, MAX_PLAN_SAMPLES};
use crate::math::Leaf;
use crate::membership::Shape;

/// A plan that passed [`Plan::validate`]: every index is in range and every number is one the
/// engine can use. Read it through `Deref`; change it only by unwrapping and validating again.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidPlan(Plan);

impl std::ops::Deref for ValidPlan {
    type Target = Plan;

    fn deref(&self) -> &Plan {
        &self.0
    }
}

impl ValidPlan {
    /// The plan itself (to change it; validate it again to run it).
    pub fn into_plan(self) -> Plan {
        self.0
    }
}

impl Plan {
    /// The plan as a [`ValidPlan`], or why it is not one.
    pub fn validated(self) -> Result<ValidPlan, String> {
        self.validate()?;
        Ok(ValidPlan(self))
    }

    /// Reads a plan from its JSON form and validates it.
    pub fn from_json(text: &str) -> Result<ValidPlan, String> {
        let plan: Plan = serde_json::from_str(text).map_err(|e| format!("not a plan: {e}"))?;
        plan.validated()
    }
}

/// The hierarchy invariants the engine relies on beyond index ranges: each behavior owns its
/// rulesets (of the right purpose); parents are composites sharing one DOA variable and list the
/// child among their targets; a slot's variable is its target's (the output itself, or the
/// owner's DOA variable).
fn structure(plan: &Plan) -> Result<(), String> {
    let doa_of = |b: u32| match plan.behaviors[b as usize].kind {
        BehaviorKind::Composite { doa, .. } => Some(doa),
        BehaviorKind::Primitive => None,
    };
    for (i, b) in plan.behaviors.iter().enumerate() {
        let own = |r: u32, purpose: Purpose| {
            let rs = &plan.rulesets[r as usize];
            rs.behavior as usize == i && rs.purpose == purpose
        };
        if !own(b.ruleset, Purpose::Behavior) || b.priority.is_some_and(|p| !own(p, Purpose::Priority)) {
            return Err(format!("rulesets of behavior {i}"));
        }
        let doas: Vec<Option<u32>> = b.parents.iter().map(|p| doa_of(*p)).collect();
        if doas.iter().any(|d| d.is_none() || *d != doas[0])
            || b.parents
                .iter()
                .any(|p| !plan.behaviors[*p as usize].targets.contains(&Target::Child { behavior: i as u32 }))
        {
            return Err(format!("parents of behavior {i}"));
        }
        let slots = &plan.rulesets[b.ruleset as usize].slot_vars;
        for (t, slot) in b.targets.iter().zip(slots) {
            let ok = match *t {
                Target::Output { var } => var == *slot,
                Target::Child { behavior } => {
                    doa_of(i as u32) == Some(*slot)
                        && plan.behaviors[behavior as usize].parents.contains(&(i as u32))
                }
            };
            if !ok {
                return Err(format!("targets of behavior {i}"));
            }
        }
    }
    Ok(())
}

/// The numeric invariants (called by `Plan::validate` once the indices are known to be good).
pub(super) fn numbers(plan: &Plan) -> Result<(), String> {
    if plan.flat.is_none() {
        structure(plan)?;
    }
    let samples: u64 = plan.terms.iter().map(|t| t.samples.len() as u64).sum();
    let grids: u64 = plan.variables.iter().filter_map(|v| v.output.as_ref()).map(|o| o.grid.n as u64).sum();
    limits::plan_samples(samples.max(grids))?;
    debug_assert!(MAX_PLAN_SAMPLES < u32::MAX as u64);
    for (i, v) in plan.variables.iter().enumerate() {
        let Some(o) = &v.output else { continue };
        let g = o.grid;
        let last = g.point(g.n as usize - 1);
        let finite = g.min.is_finite() && g.max.is_finite() && last.is_finite() && o.default.is_finite();
        if !finite || g.min > g.max || (g.min == g.max && !plan.weighted_output(i as u32)) {
            return Err(format!("grid of variable {i}"));
        }
        if !(v.min..=v.max).contains(&o.default) {
            return Err(format!("default of variable {i}"));
        }
    }
    for (i, t) in plan.terms.iter().enumerate() {
        if !(0.0..=1.0).contains(&t.height) {
            return Err(format!("height of term {i}"));
        }
        // Imported (flat) plans keep fuzzylite's terms, whose parameters may be infinite.
        let shape_fits = match &plan.flat {
            // Constant terms value `weighted_average` outputs (`linear` is flat plans' only).
            None => match &t.shape {
                Shape::Constant { .. } | Shape::Function { .. } if t.shape.is_takagi_sugeno() => {
                    let spec = plan.variables[t.var as usize].output.as_ref();
                    let weighted = spec.is_some_and(|o| o.defuzzifier.is_weighted());
                    weighted && hierarchy_sugeno_term(plan, &t.shape)
                }
                shape => shape_ok(shape) && fzb_rules_hold(shape) && !sugeno_only(shape),
            },
            Some(flat) => {
                let k = plan.outputs.iter().position(|v| *v == t.var);
                let weighted = k.and_then(|k| flat.outputs[k].defuzzifier.weighted());
                match weighted {
                    None => reads_only_x(&t.shape) && !sugeno_only(&t.shape),
                    Some(Weighted::TakagiSugeno) => takagi_sugeno_term(plan, &t.shape),
                    Some(Weighted::Tsukamoto) => t.shape.is_monotonic(),
                }
            }
        };
        if !shape_fits {
            return Err(format!("shape of term {i}"));
        }
        let v = &plan.variables[t.var as usize];
        let derived = match &v.output {
            Some(o) => Term::new(
                t.name.clone(),
                t.var,
                t.shape.clone(),
                t.height,
                (v.min, v.max),
                Some(o.grid),
                true,
            ),
            None => Term::new(t.name.clone(), t.var, t.shape.clone(), t.height, (v.min, v.max), None, true),
        };
        let moments_ok = t.moments.0.is_finite() && t.moments.1.is_finite();
        if derived != *t || !moments_ok || t.samples.iter().any(|s| !s.is_finite()) {
            return Err(format!("samples, linear form or moments of term {i} (`{}`)", t.name));
        }
    }
    for (i, b) in plan.behaviors.iter().enumerate() {
        if !b.threshold.is_finite() {
            return Err(format!("threshold of behavior {i}"));
        }
    }
    for (i, r) in plan.rulesets.iter().enumerate() {
        let weight_ok = |w: f64| if plan.flat.is_none() { (0.0..=1.0).contains(&w) } else { w.is_finite() };
        if r.rules.iter().any(|rule| !weight_ok(rule.weight)) {
            return Err(format!("rule weight in ruleset {i}"));
        }
    }
    Ok(())
}

/// A function term reads only `x` (any other leaf would index the engine's state).
fn reads_only_x(shape: &Shape) -> bool {
    match shape {
        Shape::Function { expr } => {
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            leaves.iter().all(|l| *l == Leaf::X)
        }
        _ => true,
    }
}

/// A Takagi-Sugeno term of a hierarchy plan: a finite constant, or a function of `x` and inputs.
fn hierarchy_sugeno_term(plan: &Plan, shape: &Shape) -> bool {
    match shape {
        Shape::Constant { value } => value.is_finite(),
        Shape::Function { expr } => {
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            leaves.iter().all(|l| match l {
                Leaf::X => true,
                Leaf::Var(v) => plan.inputs.contains(v),
                Leaf::Priority(_) => false,
            })
        }
        _ => false,
    }
}

/// `constant` and `linear` terms exist only as the terms of Takagi-Sugeno outputs.
fn sugeno_only(shape: &Shape) -> bool {
    matches!(shape, Shape::Constant { .. } | Shape::Linear { .. })
}

/// A term of a Takagi-Sugeno output: a constant, linear coefficients (finite, at most one more
/// than inputs), or a function of `x` and the plan's variables.
fn takagi_sugeno_term(plan: &Plan, shape: &Shape) -> bool {
    match shape {
        Shape::Constant { value } => value.is_finite(),
        Shape::Linear { coefficients } => {
            coefficients.len() <= plan.inputs.len() + 1 && coefficients.iter().all(|c| c.is_finite())
        }
        Shape::Function { expr } => {
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            leaves.iter().all(|l| match l {
                Leaf::X => true,
                Leaf::Var(v) => (*v as usize) < plan.variables.len(),
                Leaf::Priority(_) => false,
            })
        }
        _ => false,
    }
}

/// Finite parameters; a function reads only `x`; points are ordered by `x` with `y` in [0, 1].
fn shape_ok(shape: &Shape) -> bool {
    match shape {
        Shape::Function { .. } => reads_only_x(shape),
        Shape::Points { points } => {
            !points.is_empty()
                && points.iter().all(|(x, y)| x.is_finite() && (0.0..=1.0).contains(y))
                && points.windows(2).all(|w| w[0].0 <= w[1].0)
        }
        other => {
            let json = serde_json::to_value(other).unwrap_or_default();
            json.as_object().is_some_and(|o| {
                o.values().all(|v| match v {
                    serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
                    serde_json::Value::String(_) => true,
                    _ => false,
                })
            })
        }
    }
}

/// A numeric shape of a hierarchy plan obeys the `.fzb` parameter rules (order, signs, widths:
/// `membership::SHAPES`). Imported plans keep fuzzylite's looser rules.
fn fzb_rules_hold(shape: &Shape) -> bool {
    match shape.numeric() {
        Some((kind, p)) => kind.build(&p).is_ok_and(|built| built == *shape),
        None => true,
    }
}
