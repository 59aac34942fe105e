//! Coverage of universes: gaps where every term is 0 (state only) and terms that never reach 1.
//!
//! A term set is linted once, at its declaration (its variables share its universe and terms);
//! a variable with inline terms at the variable. Both come from [`Partition`]s, exact for the
//! piecewise shapes and sampled for the others, as each message says.

use crate::check::model::{Term, VarKind};
use crate::source::Span;

use super::universe::{Method, Partition, num, pct};
use super::{Ctx, LintId, list};

/// A term "reaches 1" when its greatest membership is at least `1 - FULL_TOLERANCE`.
pub(crate) const FULL_TOLERANCE: f64 = 1e-3;

pub(super) fn run(ctx: &mut Ctx<'_>) {
    let model = ctx.model;
    for (s, set) in model.term_sets().iter().enumerate() {
        let users: Vec<&VarKind> = model
            .variables()
            .iter()
            .filter(|v| v.term_set.as_deref() == Some(set.name.as_str()))
            .map(|v| &v.kind)
            .collect();
        // A set only outputs use is never fuzzified; an unused set may be meant for state.
        let state = users.is_empty() || users.iter().any(|k| !matches!(k, VarKind::Output));
        let part = ctx.set_parts[s].clone();
        let what = format!("term set `{}`", set.name);
        if state {
            gaps(ctx, &part, &what, set.span);
        }
        never_full(ctx, &part, &set.terms, &what);
    }
    for (i, v) in model.variables().iter().enumerate() {
        if v.term_set.is_some() {
            continue;
        }
        let part = ctx.parts[i].clone();
        let what = format!("`{}`", v.name);
        if !matches!(v.kind, VarKind::Output) {
            gaps(ctx, &part, &what, v.span);
        }
        never_full(ctx, &part, &v.terms, &what);
    }
}

fn gaps(ctx: &mut Ctx<'_>, part: &Partition, what: &str, span: Span) {
    let gaps = part.gaps();
    if gaps.is_empty() {
        return;
    }
    let shown = &gaps[..gaps.len().min(4)];
    let intervals: Vec<String> = shown.iter().filter(|g| g.lo < g.hi).map(|g| g.to_string()).collect();
    let points: Vec<String> = shown.iter().filter(|g| g.lo == g.hi).map(|g| g.to_string()).collect();
    let mut place = Vec::new();
    if !intervals.is_empty() {
        place.push(format!("on {}", list(&intervals)));
    }
    if !points.is_empty() {
        place.push(format!("at {}", list(&points)));
    }
    let more = if gaps.len() > 4 { format!(" and {} more", gaps.len() - 4) } else { String::new() };
    let share: f64 = gaps.iter().map(|g| g.share).sum();
    let share = if share > 0.0 { format!(", {} of its universe", pct(share)) } else { String::new() };
    let method = part.method();
    let d = ctx.report(
        LintId::CoverageGap,
        format!("no term of {what} is above 0 {}{more}{share}{}", place.join(" and "), method.note()),
        span,
        "its terms leave a gap",
    );
    d.help = Some(format!(
        "no rule reading it fires there; widen or add terms so that every point of [{}, {}] has a non-zero membership",
        num(part.min),
        num(part.max)
    ));
}

fn never_full(ctx: &mut Ctx<'_>, part: &Partition, terms: &[Term], what: &str) {
    for (t, term) in terms.iter().enumerate() {
        // A Takagi-Sugeno term is a value, not a membership function.
        if term.shape.is_takagi_sugeno() {
            continue;
        }
        let (peak, at, _) = part.max(t, term.height);
        let method = part.max_method(t, &term.shape);
        if peak >= 1.0 - FULL_TOLERANCE {
            continue;
        }
        let note = if method == Method::Exact { String::new() } else { method.note() };
        let d = ctx.report(
            LintId::TermNeverFull,
            format!(
                "term `{}` of {what} never reaches membership 1 on [{}, {}]: at most {} (at x = {}){note}",
                term.name,
                num(part.min),
                num(part.max),
                num(peak.max(0.0)),
                num(at)
            ),
            term.span,
            "never fully true",
        );
        d.help = Some(
            "move its peak inside the universe, or widen the universe (a lower peak on purpose is written `height H`)"
                .into(),
        );
    }
}
