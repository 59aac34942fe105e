//! Numeric hygiene of a checked file: function terms that are provably not finite, and
//! hierarchies whose plans would hold too many samples.
//!
//! *Function terms.* The engine reads a membership that is NaN or infinite as 0 (see
//! docs/language.md, "Evaluation semantics"), so a `function(…)` term that is not finite
//! somewhere in its universe silently drops out there. Where that can be proved — the function
//! is not finite at a bound of the universe, at one of 1025 evenly spaced points, or at a sample
//! point of the default output grids — it is error `E0203`. Where it cannot be proved but the
//! expression applies a partial operation to `x`, the lint `function-may-be-nan` warns.
//!
//! *Plan size.* Every output term of a hierarchy is sampled at its variable's resolution (and
//! priority variables once per behavior that uses them); more than
//! [`MAX_PLAN_SAMPLES`](crate::limits::MAX_PLAN_SAMPLES) samples in one hierarchy is `E0506`.

use super::model::{BehaviorKind, DEFAULT_RESOLUTION, Model, OperatorSettings, Shape, VarId};
use crate::diagnostic::{CheckCode, Diagnostic, Diagnostics};
use crate::limits::MAX_PLAN_SAMPLES;
use crate::math::{Leaf, MathExpr};
use crate::source::Span;

/// Evenly spaced points at which a function term is evaluated (as the coverage lints sample).
const EVEN_POINTS: usize = 1025;

/// Runs both checks on `model` (which may be partial when earlier passes found errors).
pub(super) fn check(model: &Model, diags: &mut Diagnostics) {
    functions(model, diags);
    if !diags.has_errors() {
        plan_sizes(model, diags);
    }
}

/// The points of `[min, max]` a function term is checked at.
pub(crate) fn probe_points(min: f64, max: f64) -> impl Iterator<Item = f64> {
    let even = (0..EVEN_POINTS).map(move |i| min + (max - min) * i as f64 / (EVEN_POINTS - 1) as f64);
    let n = DEFAULT_RESOLUTION as usize;
    let ends = (0..n).map(move |i| min + (max - min) * i as f64 / (n - 1) as f64);
    let mids = (0..n).map(move |i| min + (max - min) * (i as f64 + 0.5) / n as f64);
    even.chain(ends).chain(mids).chain([min, max])
}

/// The raw value of a function term's expression at `x` (before the engine's NaN → 0).
pub(crate) fn raw_function(expr: &MathExpr, x: f64) -> f64 {
    expr.eval(&|l| if l == Leaf::X { x } else { f64::NAN })
}

fn functions(model: &Model, diags: &mut Diagnostics) {
    for v in &model.variables {
        for t in &v.terms {
            let Shape::Function { expr } = &t.shape else { continue };
            if t.shape.is_takagi_sugeno() {
                continue; // a value of the state, not a membership of `x`
            }
            if let Some(x) = probe_points(v.min, v.max).find(|&x| !raw_function(expr, x).is_finite()) {
                let y = raw_function(expr, x);
                diags.push(
                    Diagnostic::error(
                        CheckCode::BadParameter,
                        format!("function term `{}` of `{}` is {y} at x = {x}, inside its universe [{}, {}]", t.name, v.name, v.min, v.max),
                        t.span,
                        "not finite there",
                    )
                    .with_help("the engine would read this membership as 0: guard the expression (e.g. `sqrt(abs(x))`, `max(x, 1e-9)`) or narrow the universe"),
                );
            }
        }
    }
}

fn plan_sizes(model: &Model, diags: &mut Diagnostics) {
    for h in &model.hierarchies {
        // (variable, resolution, where the resolution comes from)
        let mut outputs: Vec<(VarId, u32, Span)> = Vec::new();
        let mut priorities: Vec<(VarId, u32, Span)> = Vec::new();
        for &b in &h.order {
            let beh = model.behavior(b);
            let outer = beh.operators.or(h.operators).or(OperatorSettings::DEFAULT);
            let resolution = |s: OperatorSettings| s.or(outer).resolution.unwrap_or(DEFAULT_RESOLUTION);
            match &beh.kind {
                BehaviorKind::Primitive { outputs: outs, rules, .. } => {
                    for v in outs {
                        outputs.push((*v, resolution(rules.operators), rules.span));
                    }
                }
                BehaviorKind::Composite { doa, levels, .. } => {
                    let level = h.levels.iter().find(|(x, _)| *x == b).map(|(_, l)| l.as_str());
                    if let Some(rs) =
                        levels.iter().find(|l| Some(l.name.as_str()) == level).and_then(|l| l.rules.as_ref())
                    {
                        outputs.push((*doa, resolution(rs.operators), rs.span));
                    }
                }
            }
            if let Some(p) = &beh.priority {
                priorities.push((p.var, resolution(p.rules.operators), p.rules.span));
            }
        }
        outputs.sort_by_key(|o| o.0);
        outputs.dedup_by_key(|o| o.0);
        let size = |(v, r, _): &(VarId, u32, Span)| model.var(*v).terms.len() as u64 * *r as u64;
        let total: u64 = outputs.iter().chain(&priorities).map(size).sum();
        if total <= MAX_PLAN_SAMPLES {
            continue;
        }
        let biggest = outputs.iter().chain(&priorities).max_by_key(|o| size(o)).copied();
        let Some((var, resolution, span)) = biggest else { continue };
        let v = model.var(var);
        diags.push(
            Diagnostic::error(
                CheckCode::PlanTooLarge,
                format!(
                    "hierarchy `{}` needs {total} output samples (terms × resolution), more than a plan may hold ({MAX_PLAN_SAMPLES})",
                    h.name
                ),
                span,
                format!("`{}` has {} terms at resolution {resolution} here", v.name, v.terms.len()),
            )
            .with_label(h.span, "in this hierarchy")
            .with_help(format!(
                "lower `resolution` (the default is {DEFAULT_RESOLUTION}) or use fewer output terms"
            )),
        );
    }
}

/// Whether `expr` applies a partial operation (one that can give NaN or ±∞) to an operand that
/// depends on `x`: division or remainder by it, a power of it, or sqrt, log, log10, asin, acos,
/// tan of it.
pub(crate) fn partial_in_x(expr: &MathExpr) -> Option<&'static str> {
    use crate::math::{BinOp, MathFn};
    let reads_x = |e: &MathExpr| {
        let mut leaves = Vec::new();
        e.leaves(&mut leaves);
        leaves.contains(&Leaf::X)
    };
    match expr {
        MathExpr::Const(_) | MathExpr::Leaf(_) => None,
        MathExpr::Neg(e) => partial_in_x(e),
        MathExpr::Binary(op, a, b) => {
            let here = match op {
                BinOp::Div if reads_x(b) => Some("a division by an expression in x"),
                BinOp::Rem if reads_x(b) => Some("a remainder by an expression in x"),
                BinOp::Pow if reads_x(a) || reads_x(b) => Some("a power of an expression in x"),
                _ => None,
            };
            here.or_else(|| partial_in_x(a)).or_else(|| partial_in_x(b))
        }
        MathExpr::Call(f, args) => {
            let name = match f {
                MathFn::Sqrt => Some("`sqrt` of an expression in x"),
                MathFn::Log | MathFn::Log10 => Some("a logarithm of an expression in x"),
                MathFn::Asin | MathFn::Acos => Some("`asin`/`acos` of an expression in x"),
                MathFn::Tan => Some("`tan` of an expression in x"),
                MathFn::Pow => Some("a power of an expression in x"),
                _ => None,
            };
            let here = match f {
                MathFn::Scale if args.iter().skip(1).take(2).any(reads_x) => Some("`scale` with bounds in x"),
                _ => name.filter(|_| args.iter().any(reads_x)),
            };
            here.or_else(|| args.iter().find_map(partial_in_x))
        }
    }
}
