//! `function-may-be-nan`: a function term that may be NaN or infinite between the points the
//! checker tried.
//!
//! The checker (`check::numeric`) makes a function term that is not finite at one of its probe
//! points an error; this lint covers the rest: a function that applies a partial operation
//! (division, remainder or power of `x`, `sqrt`, `log`, `asin`, `acos`, `tan` of `x`, …) to an
//! operand depending on `x` may still be NaN or infinite somewhere else, where the engine reads
//! its membership as 0. A term set is linted once, at its declaration.

use crate::check::model::{Shape, Term};
use crate::check::numeric::partial_in_x;

use super::universe::num;
use super::{Ctx, LintId};

pub(super) fn run(ctx: &mut Ctx<'_>) {
    let model = ctx.model;
    for set in model.term_sets() {
        terms(ctx, &set.terms, &format!("term set `{}`", set.name), (set.min, set.max));
    }
    for v in model.variables().iter().filter(|v| v.term_set.is_none()) {
        terms(ctx, &v.terms, &format!("`{}`", v.name), (v.min, v.max));
    }
}

fn terms(ctx: &mut Ctx<'_>, terms: &[Term], what: &str, (min, max): (f64, f64)) {
    for t in terms {
        let Shape::Function { expr } = &t.shape else { continue };
        if t.shape.is_takagi_sugeno() {
            continue; // a value of the state (Takagi-Sugeno), not a membership of `x`
        }
        let Some(why) = partial_in_x(expr) else { continue };
        let d = ctx.report(
            LintId::FunctionMayBeNan,
            format!(
                "function term `{}` of {what} may be NaN or infinite somewhere in [{}, {}]: it has {why}",
                t.name,
                num(min),
                num(max)
            ),
            t.span,
            "finite where the checker tried, maybe not everywhere",
        );
        d.help = Some(
            "the engine reads a NaN or infinite membership as 0; guard the operand (e.g. `sqrt(abs(x))`, \
             `max(x, 1e-9)`) so the function is finite on the whole universe"
                .into(),
        );
    }
}
