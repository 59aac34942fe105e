//! Membership functions: their shapes, exact evaluation and piecewise-linear forms.
//!
//! Shared vocabulary of `check` (which validates parameters), `plan` (which stores shapes and
//! samples them) and `engine`. Evaluation follows fuzzylite/pyfuzzylite 8 case by case (vertical
//! sides, shoulders, open ends), so imported FLL engines give the same memberships.

use serde::{Deserialize, Serialize};

use crate::math::{Leaf, MathExpr};

/// A membership function with validated parameters (docs/language.md, "Membership functions").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Shape {
    Triangle {
        a: f64,
        b: f64,
        c: f64,
    },
    Trapezoid {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
    },
    LeftShoulder {
        a: f64,
        b: f64,
    },
    RightShoulder {
        a: f64,
        b: f64,
    },
    Ramp {
        start: f64,
        end: f64,
    },
    Rectangle {
        a: f64,
        b: f64,
    },
    Singleton {
        x: f64,
    },
    Gaussian {
        mean: f64,
        sd: f64,
    },
    GaussianProduct {
        mean_a: f64,
        sd_a: f64,
        mean_b: f64,
        sd_b: f64,
    },
    Bell {
        center: f64,
        width: f64,
        slope: f64,
    },
    Sigmoid {
        inflection: f64,
        slope: f64,
    },
    SigmoidDifference {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    SigmoidProduct {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    SShape {
        start: f64,
        end: f64,
    },
    ZShape {
        start: f64,
        end: f64,
    },
    PiShape {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
    },
    Cosine {
        center: f64,
        width: f64,
    },
    Concave {
        inflection: f64,
        end: f64,
    },
    Spike {
        center: f64,
        width: f64,
    },
    Binary {
        start: f64,
        direction: f64,
    },
    Arc {
        start: f64,
        end: f64,
    },
    SemiEllipse {
        start: f64,
        end: f64,
    },
    /// Piecewise linear through `(x, y)` points with non-decreasing `x`.
    Points {
        points: Vec<(f64, f64)>,
    },
    /// Any expression in `x` (only [`crate::math::Leaf::X`] leaves), or — as a Takagi-Sugeno
    /// output term of an imported engine — in `x` and the engine's variables (`Leaf::Var`).
    Function {
        expr: MathExpr,
    },
    /// fuzzylite's `Constant`: `value` whatever `x` (a Takagi-Sugeno output term).
    Constant {
        value: f64,
    },
    /// fuzzylite's `Linear` (a Takagi-Sugeno output term): `Σ c_i · input_i` over the crisp
    /// inputs in order, plus the last coefficient when there is one more than inputs. Its value
    /// needs the inputs: [`Shape::eval`] gives 0.
    Linear {
        coefficients: Vec<f64>,
    },
}

/// A rule the parameters of a numeric shape obey; a broken one is a [`ParamError`] naming the
/// parameter.
#[derive(Clone, Copy, Debug)]
pub enum ParamRule {
    /// Every parameter is not below the one before it.
    Ordered,
    /// The first is below the second.
    Increasing,
    /// The first two differ; the note, if any, says what the second means.
    Distinct(Option<&'static str>),
    /// Parameter `i` is positive.
    Positive(usize),
    /// Parameter `i` is not zero.
    NonZero(usize),
    /// Parameter `i` is not below parameter `j`.
    NotBelow(usize, usize),
    /// The first and the last differ: the shape has a width.
    Width,
}

/// A problem with one parameter (by index) or with the whole list (`None`).
#[derive(Debug)]
pub struct ParamError {
    pub index: Option<usize>,
    pub message: String,
}

/// jFuzzyLogic's spelling of a shape in FCL: parameter `i` of the FCL term is `scale[i]` times
/// the shape's parameter `order[i]`.
#[derive(Debug)]
pub struct FclTerm {
    pub name: &'static str,
    pub order: &'static [usize],
    pub scale: &'static [f64],
}

/// One numeric membership shape: its `.fzb` name and parameter names (its arity), the rules
/// the parameters obey, its fuzzylite term type (same parameters, same order) and its
/// jFuzzyLogic FCL term, if any. Evaluation and the piecewise-linear form are [`Shape`]'s.
#[derive(Debug)]
pub struct ShapeKind {
    pub name: &'static str,
    pub params: &'static [&'static str],
    pub rules: &'static [ParamRule],
    pub fll: Option<&'static str>,
    pub fcl: Option<FclTerm>,
    make: fn(&[f64]) -> Shape,
}

macro_rules! shapes {
    ($($variant:ident($name:literal, [$($param:ident),*], [$($rule:expr),*], $fll:expr, $fcl:expr),)*) => {
        /// Every shape taking plain numbers, in the order docs/language.md lists them.
        pub static SHAPES: &[ShapeKind] = &[$(ShapeKind {
            name: $name,
            params: &[$(stringify!($param)),*],
            rules: &[$($rule),*],
            fll: $fll,
            fcl: $fcl,
            make: |p| {
                let mut p = p.iter().copied();
                Shape::$variant { $($param: p.next().unwrap_or(f64::NAN)),* }
            },
        },)*];

        impl Shape {
            /// The registry row of a numeric shape and its parameters in [`ShapeKind::params`]
            /// order; `None` for points and functions.
            pub fn numeric(&self) -> Option<(&'static ShapeKind, Vec<f64>)> {
                match self {
                    $(Shape::$variant { $($param),* } => {
                        ShapeKind::named($name).map(|k| (k, vec![$(*$param),*]))
                    })*
                    Shape::Points { .. }
                    | Shape::Function { .. }
                    | Shape::Constant { .. }
                    | Shape::Linear { .. } => None,
                }
            }
        }
    };
}

use ParamRule::*;

const fn fcl(name: &'static str, order: &'static [usize], scale: &'static [f64]) -> Option<FclTerm> {
    Some(FclTerm { name, order, scale })
}

shapes! {
    Triangle("triangle", [a, b, c], [Ordered, Width], Some("Triangle"), fcl("TRIAN", &[0, 1, 2], &[1.0; 3])),
    Trapezoid("trapezoid", [a, b, c, d], [Ordered, Width], Some("Trapezoid"), fcl("TRAPE", &[0, 1, 2, 3], &[1.0; 4])),
    LeftShoulder("left_shoulder", [a, b], [Increasing], None, None),
    RightShoulder("right_shoulder", [a, b], [Increasing], None, None),
    Ramp("ramp", [start, end], [Distinct(None)], Some("Ramp"), None),
    Rectangle("rectangle", [a, b], [Ordered], Some("Rectangle"), None),
    Singleton("singleton", [x], [], None, None),
    Gaussian("gaussian", [mean, sd], [Positive(1)], Some("Gaussian"), fcl("GAUSS", &[0, 1], &[1.0; 2])),
    GaussianProduct(
        "gaussian_product",
        [mean_a, sd_a, mean_b, sd_b],
        [Positive(1), Positive(3), NotBelow(2, 0)],
        Some("GaussianProduct"),
        fcl("GAUSS2", &[0, 1, 2, 3], &[1.0; 4])
    ),
    Bell("bell", [center, width, slope], [NonZero(1)], Some("Bell"), fcl("GBELL", &[1, 2, 0], &[1.0; 3])),
    Sigmoid("sigmoid", [inflection, slope], [], Some("Sigmoid"), fcl("SIGM", &[1, 0], &[1.0; 2])),
    SigmoidDifference("sigmoid_difference", [left, rising, falling, right], [], Some("SigmoidDifference"), None),
    SigmoidProduct("sigmoid_product", [left, rising, falling, right], [], Some("SigmoidProduct"), None),
    SShape("s_shape", [start, end], [Increasing], Some("SShape"), None),
    ZShape("z_shape", [start, end], [Increasing], Some("ZShape"), None),
    PiShape("pi_shape", [a, b, c, d], [Ordered], Some("PiShape"), None),
    Cosine("cosine", [center, width], [Positive(1)], Some("Cosine"), fcl("COSINE", &[1, 0], &[0.5, 1.0])),
    Concave("concave", [inflection, end], [Distinct(None)], Some("Concave"), None),
    Spike("spike", [center, width], [Positive(1)], Some("Spike"), None),
    Binary("binary", [start, direction], [Distinct(Some("above: true to the right"))], Some("Binary"), None),
    Arc("arc", [start, end], [Distinct(None)], Some("Arc"), None),
    SemiEllipse("semi_ellipse", [start, end], [Increasing], Some("SemiEllipse"), None),
}

impl ShapeKind {
    /// The numeric shape named `name` in `.fzb`.
    pub fn named(name: &str) -> Option<&'static ShapeKind> {
        SHAPES.iter().find(|k| k.name == name)
    }

    /// The numeric shape fuzzylite calls `term_type`.
    pub fn of_fll(term_type: &str) -> Option<&'static ShapeKind> {
        SHAPES.iter().find(|k| k.fll == Some(term_type))
    }

    /// The numeric shape jFuzzyLogic calls `name` (any case).
    pub fn of_fcl(name: &str) -> Option<&'static ShapeKind> {
        SHAPES.iter().find(|k| k.fcl.as_ref().is_some_and(|f| f.name.eq_ignore_ascii_case(name)))
    }

    /// The shape of these parameters, unchecked (fuzzylite's looser rules: importers). `p` has
    /// [`ShapeKind::params`]`.len()` values.
    pub fn make(&self, p: &[f64]) -> Shape {
        (self.make)(p)
    }

    /// The first rule `p` breaks, in [`ShapeKind::rules`] order.
    pub fn check(&self, p: &[f64]) -> Result<(), ParamError> {
        let names = self.params;
        let err = |i: usize, message: String| Err(ParamError { index: Some(i), message });
        for rule in self.rules {
            match *rule {
                Ordered => {
                    for i in 1..p.len() {
                        if p[i] < p[i - 1] {
                            return err(i, format!("`{}` must not be below `{}`", names[i], names[i - 1]));
                        }
                    }
                }
                Increasing if p[0] < p[1] => {}
                Increasing => return err(1, format!("`{}` must be above `{}`", names[1], names[0])),
                Distinct(note) if p[0] == p[1] => {
                    let note = note.map_or(String::new(), |n| format!(" ({n})"));
                    return err(1, format!("`{}` must differ from `{}`{note}", names[1], names[0]));
                }
                Positive(i) if p[i] > 0.0 => {}
                Positive(i) => return err(i, format!("`{}` must be positive", names[i])),
                NonZero(i) if p[i] == 0.0 => return err(i, format!("`{}` must not be zero", names[i])),
                NotBelow(i, j) if p[i] < p[j] => {
                    return err(i, format!("`{}` must not be below `{}`", names[i], names[j]));
                }
                Width if p[0] == p[p.len() - 1] => {
                    return Err(ParamError { index: None, message: format!("{} has zero width", self.name) });
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The shape of these parameters if they obey the rules (`.fzb`'s checker). `p` has
    /// [`ShapeKind::params`]`.len()` finite values.
    pub fn build(&self, p: &[f64]) -> Result<Shape, ParamError> {
        self.check(p)?;
        Ok(self.make(p))
    }
}

fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

fn gaussian(x: f64, mean: f64, sd: f64) -> f64 {
    (-(x - mean) * (x - mean) / (2.0 * sd * sd)).exp()
}

fn s_shape(x: f64, s: f64, e: f64) -> f64 {
    if x <= s {
        0.0
    } else if x <= 0.5 * (s + e) {
        2.0 * ((x - s) / (e - s)).powi(2)
    } else if x < e {
        1.0 - 2.0 * ((x - e) / (e - s)).powi(2)
    } else {
        1.0
    }
}

fn z_shape(x: f64, s: f64, e: f64) -> f64 {
    if x <= s {
        1.0
    } else if x < 0.5 * (s + e) {
        1.0 - 2.0 * ((x - s) / (e - s)).powi(2)
    } else if x < e {
        2.0 * ((x - e) / (e - s)).powi(2)
    } else {
        0.0
    }
}

fn truth(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// The trapezoid `[a, b, c, d]` at finite `x` (infinite corners allowed): the one formula of
/// [`Shape::eval`]'s trapezoid, and of every shape [`Shape::as_trapezoid`] rewrites.
#[inline]
pub fn trapezoid([a, b, c, d]: [f64; 4], x: f64) -> f64 {
    if x < a || x > d {
        0.0
    } else if b <= x && x <= c {
        1.0
    } else if x < b {
        (x - a) / (b - a)
    } else {
        (d - x) / (d - c)
    }
}

impl Shape {
    /// The shape as corners of [`trapezoid`] giving the same bits as [`Shape::eval`] at every
    /// finite `x`, if it is one: trapezoids, triangles (`[a, b, b, c]`), left shoulders
    /// (`[-∞, -∞, a, b]`) and right shoulders with `a < b` (`[a, b, ∞, ∞]`; at `a == b` the
    /// shoulder is 0 at `a`, the trapezoid 1). The engine fuzzifies these without dispatch.
    pub fn as_trapezoid(&self) -> Option<[f64; 4]> {
        const INF: f64 = f64::INFINITY;
        match *self {
            Shape::Trapezoid { a, b, c, d } => Some([a, b, c, d]),
            Shape::Triangle { a, b, c } => Some([a, b, b, c]),
            Shape::LeftShoulder { a, b } => Some([-INF, -INF, a, b]),
            Shape::RightShoulder { a, b } if a < b => Some([a, b, INF, INF]),
            _ => None,
        }
    }

    /// The membership of `x` (height not applied). `x` is finite.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => trapezoid([a, b, c, d], x),
            Shape::LeftShoulder { a, b } => {
                if x <= a {
                    1.0
                } else if x >= b {
                    0.0
                } else {
                    (b - x) / (b - a)
                }
            }
            Shape::RightShoulder { a, b } => {
                if x <= a {
                    0.0
                } else if x >= b {
                    1.0
                } else {
                    (x - a) / (b - a)
                }
            }
            Shape::Ramp { start, end } => {
                if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
            Shape::Rectangle { a, b } => truth(a <= x && x <= b),
            Shape::Singleton { x: v } => truth(x == v),
            Shape::Gaussian { mean, sd } => gaussian(x, mean, sd),
            Shape::GaussianProduct { mean_a, sd_a, mean_b, sd_b } => {
                let a = if x < mean_a { gaussian(x, mean_a, sd_a) } else { 1.0 };
                let b = if x > mean_b { gaussian(x, mean_b, sd_b) } else { 1.0 };
                a * b
            }
            Shape::Bell { center, width, slope } => {
                1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope))
            }
            Shape::Sigmoid { inflection, slope } => sigmoid(x, inflection, slope),
            Shape::SigmoidDifference { left, rising, falling, right } => {
                (sigmoid(x, left, rising) - sigmoid(x, right, falling)).abs()
            }
            Shape::SigmoidProduct { left, rising, falling, right } => {
                sigmoid(x, left, rising) * sigmoid(x, right, falling)
            }
            Shape::SShape { start, end } => s_shape(x, start, end),
            Shape::ZShape { start, end } => z_shape(x, start, end),
            Shape::PiShape { a, b, c, d } => s_shape(x, a, b) * z_shape(x, c, d),
            Shape::Cosine { center, width } => {
                if x < center - 0.5 * width || x > center + 0.5 * width {
                    0.0
                } else {
                    0.5 * (1.0 + (2.0 / width * std::f64::consts::PI * (x - center)).cos())
                }
            }
            Shape::Concave { inflection: i, end: e } => {
                if i <= e && x < e {
                    (e - i) / (2.0 * e - i - x)
                } else if i >= e && x > e {
                    (i - e) / (i - 2.0 * e + x)
                } else {
                    1.0
                }
            }
            Shape::Spike { center, width } => (-(10.0 / width * (x - center)).abs()).exp(),
            Shape::Binary { start, direction } => {
                truth((direction > start && x >= start) || (direction < start && x <= start))
            }
            Shape::Arc { start: s, end: e } => {
                let r = e - s;
                let c = s + r;
                let (left, right) = (s > e, s < e);
                if (left && c <= x && x <= s) || (right && s <= x && x <= c) {
                    (r * r - (x - c) * (x - c)).max(0.0).sqrt() / r.abs()
                } else {
                    truth((left && x < e) || (right && x > e))
                }
            }
            Shape::SemiEllipse { start, end } => {
                let (s, e) = (start.min(end), start.max(end));
                let r = (e - s) / 2.0;
                let c = s + r;
                if x >= s && x <= e { (r * r - (x - c) * (x - c)).max(0.0).sqrt() / r } else { 0.0 }
            }
            Shape::Points { ref points } => interpolate(points, x),
            Shape::Function { ref expr } => {
                let y = expr.eval(&|l| if l == Leaf::X { x } else { f64::NAN });
                if y.is_finite() { y } else { 0.0 }
            }
            Shape::Constant { value } => value,
            Shape::Linear { .. } => 0.0,
        }
    }

    /// A Takagi-Sugeno term: a value rather than a membership function (`constant`, `linear`, or
    /// a function reading variables besides `x`).
    pub fn is_takagi_sugeno(&self) -> bool {
        match self {
            Shape::Constant { .. } | Shape::Linear { .. } => true,
            Shape::Function { expr } => {
                let mut leaves = Vec::new();
                expr.leaves(&mut leaves);
                leaves.iter().any(|l| *l != Leaf::X)
            }
            _ => false,
        }
    }

    /// Whether the shape is monotonic, so that a Tsukamoto defuzzifier can invert it
    /// ([`Shape::tsukamoto`]): fuzzylite's `Ramp`, `Sigmoid`, `SShape`, `ZShape`, `Concave`
    /// and (pyfuzzylite 8) `Arc`.
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            Shape::Ramp { .. }
                | Shape::Sigmoid { .. }
                | Shape::SShape { .. }
                | Shape::ZShape { .. }
                | Shape::Concave { .. }
                | Shape::Arc { .. }
        )
    }

    /// fuzzylite's Tsukamoto inverse of a monotonic shape of height `h`: the `x` where the
    /// height-scaled membership is `y` (`nan` for shapes that are not monotonic). The inverses
    /// are fuzzylite 7's and pyfuzzylite 8's closed forms (fuzzylite 6.0 agrees on `Ramp`).
    pub fn tsukamoto(&self, y: f64, h: f64) -> f64 {
        match *self {
            Shape::Ramp { start: s, end: e } => s + (e - s) * y / h,
            Shape::Sigmoid { inflection: i, slope } => i + (h / y - 1.0).ln() / -slope,
            Shape::SShape { start: s, end: e } => {
                if y <= h / 2.0 {
                    s + (e - s) * (y / (2.0 * h)).sqrt()
                } else {
                    e - (e - s) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            Shape::ZShape { start: s, end: e } => {
                if y <= h / 2.0 {
                    e - (e - s) * (y / (2.0 * h)).sqrt()
                } else {
                    s + (e - s) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            Shape::Concave { inflection: i, end: e } => h * (i - e) / y + 2.0 * e - i,
            Shape::Arc { start: s, end: e } => {
                let r = e - s;
                let sign = if s < e { -1.0 } else { 1.0 };
                s + r + sign * (r * r - (y * r / h).powi(2)).sqrt()
            }
            _ => f64::NAN,
        }
    }

    /// The function as a continuous piecewise-linear curve over `[min, max]`: breakpoints
    /// `(x, y)` with increasing `x`, first at `min`, last at `max`, linear between. `None` when the
    /// shape is not piecewise linear there or jumps inside the interval (closed forms need a
    /// continuous curve; samples landing on a breakpoint then agree from both sides).
    pub fn piecewise_linear(&self, min: f64, max: f64) -> Option<Vec<(f64, f64)>> {
        let raw: Vec<(f64, f64)> = match *self {
            Shape::Triangle { a, b, c } => {
                // A vertical side is a jump unless it lies outside the universe.
                if (a == b && a > min) || (b == c && c < max) {
                    return None;
                }
                vec![(a, 0.0), (b, 1.0), (c, 0.0)]
            }
            Shape::Trapezoid { a, b, c, d } => {
                if (a == b && a > min) || (c == d && d < max) {
                    return None;
                }
                vec![(a, 0.0), (b, 1.0), (c, 1.0), (d, 0.0)]
            }
            Shape::LeftShoulder { a, b } => vec![(a, 1.0), (b, 0.0)],
            Shape::RightShoulder { a, b } => vec![(a, 0.0), (b, 1.0)],
            Shape::Ramp { start, end } if start < end => vec![(start, 0.0), (end, 1.0)],
            Shape::Ramp { start, end } => vec![(end, 1.0), (start, 0.0)],
            Shape::Points { ref points } => {
                if points
                    .windows(2)
                    .any(|w| w[0].0 == w[1].0 && w[0].1 != w[1].1 && w[0].0 > min && w[0].0 < max)
                {
                    return None;
                }
                points.clone()
            }
            _ => return None,
        };
        Some(clip(&raw, self, min, max))
    }
}

/// Linear interpolation through points, constant beyond the ends (fuzzylite `Discrete`).
fn interpolate(points: &[(f64, f64)], x: f64) -> f64 {
    let (first, last) = (points[0], points[points.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let i = points.partition_point(|p| p.0 <= x);
    let (x0, y0) = points[i - 1];
    let (x1, y1) = points[i];
    if x1 == x0 { y1 } else { y0 + (y1 - y0) * (x - x0) / (x1 - x0) }
}

/// Restricts a continuous piecewise-linear curve (constant beyond its ends) to `[min, max]`.
fn clip(raw: &[(f64, f64)], shape: &Shape, min: f64, max: f64) -> Vec<(f64, f64)> {
    let mut out = vec![(min, shape.eval(min))];
    for &(x, _) in raw {
        if x > min && x < max && out.last().is_some_and(|p| x > p.0) {
            out.push((x, shape.eval(x)));
        }
    }
    out.push((max, shape.eval(max)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_rewritten_as_trapezoids_give_the_same_bits() {
        let shapes = [
            Shape::Triangle { a: -1.0, b: 0.25, c: 2.0 },
            Shape::Triangle { a: 0.0, b: 0.0, c: 1.0 },
            Shape::Triangle { a: 0.0, b: 1.0, c: 1.0 },
            Shape::Trapezoid { a: -0.5, b: 0.0, c: 0.5, d: 3.0 },
            Shape::LeftShoulder { a: -2.25, b: -1.5 },
            Shape::LeftShoulder { a: 0.5, b: 0.5 },
            Shape::RightShoulder { a: 0.75, b: 1.0 },
            Shape::RightShoulder { a: 0.5, b: 0.5 },
        ];
        for shape in shapes {
            let Some(corners) = shape.as_trapezoid() else {
                assert!(matches!(shape, Shape::RightShoulder { a, b } if a == b), "{shape:?}");
                continue;
            };
            let mut xs: Vec<f64> = corners.iter().copied().filter(|c| c.is_finite()).collect();
            xs.extend((0..=4000).map(|k| -4.0 + k as f64 * 0.002));
            xs.extend(xs.clone().iter().flat_map(|&x| [x.next_down(), x.next_up()]));
            for x in xs {
                let (want, got) = (shape.eval(x), trapezoid(corners, x));
                assert_eq!(want.to_bits(), got.to_bits(), "{shape:?} at {x}: {want} vs {got}");
            }
        }
    }

    #[test]
    fn the_shape_registry_round_trips_and_its_names_are_unique() {
        let mut names = std::collections::BTreeSet::new();
        let mut fll = std::collections::BTreeSet::new();
        for kind in SHAPES {
            assert!(names.insert(kind.name), "{} twice", kind.name);
            if let Some(f) = kind.fll {
                assert!(fll.insert(f), "{f} twice");
                assert_eq!(ShapeKind::of_fll(f).map(|k| k.name), Some(kind.name));
            }
            if let Some(f) = &kind.fcl {
                assert_eq!(
                    (f.order.len(), f.scale.len()),
                    (kind.params.len(), kind.params.len()),
                    "{}",
                    kind.name
                );
                assert_eq!(ShapeKind::of_fcl(f.name).map(|k| k.name), Some(kind.name));
            }
            let p: Vec<f64> = (0..kind.params.len()).map(|i| i as f64 + 1.0).collect();
            let shape = kind.build(&p).unwrap_or_else(|e| panic!("{}: {}", kind.name, e.message));
            let (again, q) = shape.numeric().expect("a numeric shape");
            assert_eq!((again.name, q), (kind.name, p.clone()));
            // The serde tag is the `.fzb` name, so plans and source spell shapes alike.
            let json = serde_json::to_value(&shape).unwrap();
            assert_eq!(json["shape"], kind.name);
            for (name, value) in kind.params.iter().zip(&p) {
                assert_eq!(json[*name].as_f64(), Some(*value), "{}.{name}", kind.name);
            }
        }
    }

    #[test]
    fn parameter_rules_name_the_parameter() {
        let kind = |n: &str| ShapeKind::named(n).unwrap();
        let e = kind("triangle").build(&[0.0, 2.0, 1.0]).unwrap_err();
        assert_eq!((e.index, e.message.as_str()), (Some(2), "`c` must not be below `b`"));
        let e = kind("triangle").build(&[1.0, 1.0, 1.0]).unwrap_err();
        assert_eq!((e.index, e.message.as_str()), (None, "triangle has zero width"));
        let e = kind("gaussian_product").build(&[1.0, 1.0, 0.0, 1.0]).unwrap_err();
        assert_eq!((e.index, e.message.as_str()), (Some(2), "`mean_b` must not be below `mean_a`"));
        let e = kind("binary").build(&[1.0, 1.0]).unwrap_err();
        assert_eq!(e.message, "`direction` must differ from `start` (above: true to the right)");
        assert_eq!(kind("s_shape").build(&[1.0, 1.0]).unwrap_err().message, "`end` must be above `start`");
        assert_eq!(kind("bell").build(&[0.0, 0.0, 1.0]).unwrap_err().message, "`width` must not be zero");
        assert_eq!(kind("cosine").build(&[0.0, -1.0]).unwrap_err().message, "`width` must be positive");
    }

    #[test]
    fn heater_memberships_of_the_seed() {
        // Seed eq. 3.4–3.6 at 25°: cold 0.75, cool 0.25, warm 0.
        let cold = Shape::Trapezoid { a: 0.0, b: 0.0, c: 20.0, d: 40.0 };
        let cool = Shape::Trapezoid { a: 20.0, b: 40.0, c: 60.0, d: 80.0 };
        let warm = Shape::Trapezoid { a: 60.0, b: 80.0, c: 100.0, d: 100.0 };
        assert_eq!((cold.eval(25.0), cool.eval(25.0), warm.eval(25.0)), (0.75, 0.25, 0.0));
        assert_eq!((cold.eval(0.0), warm.eval(100.0)), (1.0, 1.0));
    }

    #[test]
    fn piecewise_linear_forms_agree_with_eval() {
        let shapes = [
            Shape::Triangle { a: -1.0, b: 0.0, c: 1.0 },
            Shape::Triangle { a: 0.0, b: 0.0, c: 1.0 },
            Shape::Trapezoid { a: 0.0, b: 0.0, c: 20.0, d: 40.0 },
            Shape::LeftShoulder { a: 0.2, b: 0.5 },
            Shape::RightShoulder { a: 0.2, b: 0.5 },
            Shape::Ramp { start: 0.8, end: 0.1 },
            Shape::Points { points: vec![(0.1, 0.0), (0.3, 1.0), (0.6, 0.2)] },
        ];
        for s in &shapes {
            let pl = s.piecewise_linear(0.0, 1.0).unwrap();
            for i in 0..=1000 {
                let x = i as f64 / 1000.0;
                let k = pl.partition_point(|p| p.0 <= x).clamp(1, pl.len() - 1);
                let ((x0, y0), (x1, y1)) = (pl[k - 1], pl[k]);
                let y = y0 + (y1 - y0) * (x - x0) / (x1 - x0);
                assert!((y - s.eval(x)).abs() < 1e-12, "{s:?} at {x}");
            }
        }
        assert!(Shape::Triangle { a: 0.5, b: 0.5, c: 1.0 }.piecewise_linear(0.0, 1.0).is_none());
        assert!(Shape::Gaussian { mean: 0.0, sd: 1.0 }.piecewise_linear(0.0, 1.0).is_none());
    }
}

#[cfg(test)]
mod tsukamoto_tests {
    use super::*;

    /// Each monotonic shape's inverse gives back the degree: `h μ(z(w)) = w`.
    #[test]
    fn tsukamoto_inverts_the_monotonic_shapes() {
        let shapes = [
            Shape::Ramp { start: 0.2, end: 0.8 },
            Shape::Ramp { start: 0.8, end: 0.2 },
            Shape::Sigmoid { inflection: 0.5, slope: -30.0 },
            Shape::SShape { start: 0.1, end: 0.7 },
            Shape::ZShape { start: 0.3, end: 0.6 },
            Shape::Concave { inflection: 0.24, end: 0.25 },
            Shape::Concave { inflection: 0.5, end: 0.4 },
            Shape::Arc { start: 0.0, end: 1.0 },
            Shape::Arc { start: 1.0, end: 0.0 },
        ];
        for s in &shapes {
            assert!(s.is_monotonic());
            for h in [1.0, 0.8] {
                for w in [0.05, 0.3, 0.5, 0.7, 0.79] {
                    let z = s.tsukamoto(w, h);
                    assert!((h * s.eval(z) - w).abs() < 1e-9, "{s:?} h={h} w={w}: z={z}");
                }
            }
        }
        let triangle = Shape::Triangle { a: 0.0, b: 0.5, c: 1.0 };
        assert!(!triangle.is_monotonic() && triangle.tsukamoto(0.5, 1.0).is_nan());
    }
}
