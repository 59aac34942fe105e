//! Membership-function shapes: names, parameter counts and parameter validity.
//!
//! Turns the already-evaluated numeric parameters of a term into a [`Shape`], or says precisely
//! which parameter is wrong. Function terms (`function(expr)`) and points are built by the
//! caller, which owns expression lowering.

use crate::check::model::Shape;

/// Every shape taking plain numbers: its name and parameter names.
pub const NUMERIC_SHAPES: &[(&str, &[&str])] = &[
    ("triangle", &["a", "b", "c"]),
    ("trapezoid", &["a", "b", "c", "d"]),
    ("left_shoulder", &["a", "b"]),
    ("right_shoulder", &["a", "b"]),
    ("ramp", &["start", "end"]),
    ("rectangle", &["a", "b"]),
    ("singleton", &["x"]),
    ("gaussian", &["mean", "sd"]),
    ("gaussian_product", &["mean_a", "sd_a", "mean_b", "sd_b"]),
    ("bell", &["center", "width", "slope"]),
    ("sigmoid", &["inflection", "slope"]),
    ("sigmoid_difference", &["left", "rising", "falling", "right"]),
    ("sigmoid_product", &["left", "rising", "falling", "right"]),
    ("s_shape", &["start", "end"]),
    ("z_shape", &["start", "end"]),
    ("pi_shape", &["a", "b", "c", "d"]),
    ("cosine", &["center", "width"]),
    ("concave", &["inflection", "end"]),
    ("spike", &["center", "width"]),
    ("binary", &["start", "direction"]),
    ("arc", &["start", "end"]),
    ("semi_ellipse", &["start", "end"]),
];

/// Every shape name, numeric or not.
pub fn all_names() -> impl Iterator<Item = &'static str> {
    NUMERIC_SHAPES.iter().map(|(n, _)| *n).chain(["points", "function"])
}

pub fn params_of(name: &str) -> Option<&'static [&'static str]> {
    NUMERIC_SHAPES.iter().find(|(n, _)| *n == name).map(|(_, p)| *p)
}

/// A problem with one parameter (by index) or with the whole list (`None`).
pub struct ParamError {
    pub index: Option<usize>,
    pub message: String,
}

fn err(index: usize, message: impl Into<String>) -> ParamError {
    ParamError { index: Some(index), message: message.into() }
}

fn ordered(p: &[f64], names: &[&str]) -> Result<(), ParamError> {
    for i in 1..p.len() {
        if p[i] < p[i - 1] {
            return Err(err(i, format!("`{}` must not be below `{}`", names[i], names[i - 1])));
        }
    }
    Ok(())
}

fn positive(p: &[f64], i: usize, names: &[&str]) -> Result<(), ParamError> {
    if p[i] > 0.0 { Ok(()) } else { Err(err(i, format!("`{}` must be positive", names[i]))) }
}

fn distinct(p: &[f64], names: &[&str]) -> Result<(), ParamError> {
    if p[0] != p[1] { Ok(()) } else { Err(err(1, format!("`{}` must differ from `{}`", names[1], names[0]))) }
}

fn increasing(p: &[f64], names: &[&str]) -> Result<(), ParamError> {
    if p[0] < p[1] { Ok(()) } else { Err(err(1, format!("`{}` must be above `{}`", names[1], names[0]))) }
}

/// Builds a numeric shape. `p` has exactly as many values as [`params_of`] says; all are finite.
pub fn build(name: &str, p: &[f64]) -> Result<Shape, ParamError> {
    let names = params_of(name).unwrap_or(&[]);
    Ok(match name {
        "triangle" => {
            ordered(p, names)?;
            if p[0] == p[2] {
                return Err(ParamError { index: None, message: "triangle has zero width".into() });
            }
            Shape::Triangle { a: p[0], b: p[1], c: p[2] }
        }
        "trapezoid" => {
            ordered(p, names)?;
            if p[0] == p[3] {
                return Err(ParamError { index: None, message: "trapezoid has zero width".into() });
            }
            Shape::Trapezoid { a: p[0], b: p[1], c: p[2], d: p[3] }
        }
        "left_shoulder" => {
            increasing(p, names)?;
            Shape::LeftShoulder { a: p[0], b: p[1] }
        }
        "right_shoulder" => {
            increasing(p, names)?;
            Shape::RightShoulder { a: p[0], b: p[1] }
        }
        "ramp" => {
            distinct(p, names)?;
            Shape::Ramp { start: p[0], end: p[1] }
        }
        "rectangle" => {
            ordered(p, names)?;
            Shape::Rectangle { a: p[0], b: p[1] }
        }
        "singleton" => Shape::Singleton { x: p[0] },
        "gaussian" => {
            positive(p, 1, names)?;
            Shape::Gaussian { mean: p[0], sd: p[1] }
        }
        "gaussian_product" => {
            positive(p, 1, names)?;
            positive(p, 3, names)?;
            if p[2] < p[0] {
                return Err(err(2, "`mean_b` must not be below `mean_a`"));
            }
            Shape::GaussianProduct { mean_a: p[0], sd_a: p[1], mean_b: p[2], sd_b: p[3] }
        }
        "bell" => {
            if p[1] == 0.0 {
                return Err(err(1, "`width` must not be zero"));
            }
            Shape::Bell { center: p[0], width: p[1], slope: p[2] }
        }
        "sigmoid" => Shape::Sigmoid { inflection: p[0], slope: p[1] },
        "sigmoid_difference" => {
            Shape::SigmoidDifference { left: p[0], rising: p[1], falling: p[2], right: p[3] }
        }
        "sigmoid_product" => Shape::SigmoidProduct { left: p[0], rising: p[1], falling: p[2], right: p[3] },
        "s_shape" => {
            increasing(p, names)?;
            Shape::SShape { start: p[0], end: p[1] }
        }
        "z_shape" => {
            increasing(p, names)?;
            Shape::ZShape { start: p[0], end: p[1] }
        }
        "pi_shape" => {
            ordered(p, names)?;
            Shape::PiShape { a: p[0], b: p[1], c: p[2], d: p[3] }
        }
        "cosine" => {
            positive(p, 1, names)?;
            Shape::Cosine { center: p[0], width: p[1] }
        }
        "concave" => {
            distinct(p, names)?;
            Shape::Concave { inflection: p[0], end: p[1] }
        }
        "spike" => {
            positive(p, 1, names)?;
            Shape::Spike { center: p[0], width: p[1] }
        }
        "binary" => {
            if p[1] == p[0] {
                return Err(err(1, "`direction` must differ from `start` (above: true to the right)"));
            }
            Shape::Binary { start: p[0], direction: p[1] }
        }
        "arc" => {
            distinct(p, names)?;
            Shape::Arc { start: p[0], end: p[1] }
        }
        "semi_ellipse" => {
            increasing(p, names)?;
            Shape::SemiEllipse { start: p[0], end: p[1] }
        }
        _ => return Err(ParamError { index: None, message: format!("unknown shape `{name}`") }),
    })
}

/// Validates the points of a piecewise-linear term.
pub fn points(pts: Vec<(f64, f64)>) -> Result<Shape, ParamError> {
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
