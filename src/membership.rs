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
    /// Any expression in `x` (only [`crate::math::Leaf::X`] leaves).
    Function {
        expr: MathExpr,
    },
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

impl Shape {
    /// The membership of `x` (height not applied). `x` is finite.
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
            Shape::Trapezoid { a, b, c, d } => {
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
