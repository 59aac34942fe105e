//! Membership-function shapes as the checker sees them: names, parameter counts and validity.
//!
//! Turns the already-evaluated numeric parameters of a term into a [`Shape`], or says precisely
//! which parameter is wrong, by the registry `membership::SHAPES` (names, arities, rules).
//! Function terms (`function(expr)`) are built by the caller, which owns expression lowering;
//! points are checked here.

use crate::check::model::Shape;
pub(crate) use crate::membership::ParamError;
use crate::membership::{SHAPES, ShapeKind};

/// Every shape name, numeric or not.
pub(crate) fn all_names() -> impl Iterator<Item = &'static str> {
    SHAPES.iter().map(|k| k.name).chain(["points", "function", "constant"])
}

pub(crate) fn params_of(name: &str) -> Option<&'static [&'static str]> {
    ShapeKind::named(name).map(|k| k.params)
}

/// Builds a numeric shape (the rules are the registry's, `membership::SHAPES`). `p` has exactly
/// as many values as [`params_of`] says; all are finite.
pub(crate) fn build(name: &str, p: &[f64]) -> Result<Shape, ParamError> {
    match ShapeKind::named(name) {
        Some(kind) => kind.build(p),
        None => Err(ParamError { index: None, message: format!("unknown shape `{name}`") }),
    }
}

fn err(index: usize, message: impl Into<String>) -> ParamError {
    ParamError { index: Some(index), message: message.into() }
}

/// Validates the points of a piecewise-linear term.
pub(crate) fn points(pts: Vec<(f64, f64)>) -> Result<Shape, ParamError> {
    if pts.len() < 2 {
        return Err(ParamError { index: None, message: "`points` needs at least two points".into() });
    }
    for (i, (x, y)) in pts.iter().enumerate() {
        if !(0.0..=1.0).contains(y) {
            return Err(err(i, format!("membership {y} is outside [0, 1]")));
        }
        if i > 0 && *x < pts[i - 1].0 {
            return Err(err(i, "points must be ordered by x"));
        }
    }
    Ok(Shape::Points { points: pts })
}
