//! Universes split at their terms' breakpoints: where memberships are 0, where they are 1.
//!
//! A [`Partition`] of `[min, max]` is a sorted list of *positions*: every breakpoint of every term
//! (and both bounds) as a point, and between two consecutive points the open interval, represented
//! by its midpoint. For the piecewise shapes of [`exact_shape`] each membership is monotone (or
//! constant) and continuous on every open interval, so whether it is 0, strictly between, or 1 is
//! the same on the whole interval as at its midpoint: deciding the positions decides the universe
//! exactly. Other shapes add an even grid of [`GRID`] intervals, and the partition says it is
//! sampled. Memberships come from [`Shape::eval`] (times the term's height), as the engine computes
//! them. Nothing here reports; the passes turn positions into diagnostics.

use crate::check::model::{Shape, Term};

/// Intervals of the even grid added for shapes that are not decided exactly.
pub(crate) const GRID: usize = 1024;

/// How a result was obtained; every message that depends on it says so.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Method {
    Exact,
    /// On the breakpoints plus an even grid of this many points.
    Sampled(usize),
}

impl Method {
    pub(crate) fn and(self, other: Method) -> Method {
        match (self, other) {
            (Method::Exact, m) | (m, Method::Exact) => m,
            (Method::Sampled(a), Method::Sampled(b)) => Method::Sampled(a.max(b)),
        }
    }

    /// `""` when exact, else ` (sampled on N points)`, for messages.
    pub(crate) fn note(self) -> String {
        match self {
            Method::Exact => String::new(),
            Method::Sampled(n) => format!(" (sampled on {n} points)"),
        }
    }
}

/// Whether a shape is decided exactly by its breakpoints (see the module doc).
pub(crate) fn exact_shape(shape: &Shape) -> bool {
    matches!(
        shape,
        Shape::Triangle { .. }
            | Shape::Trapezoid { .. }
            | Shape::LeftShoulder { .. }
            | Shape::RightShoulder { .. }
            | Shape::Ramp { .. }
            | Shape::Rectangle { .. }
            | Shape::Singleton { .. }
            | Shape::Binary { .. }
            | Shape::Points { .. }
            | Shape::SShape { .. }
            | Shape::ZShape { .. }
            | Shape::PiShape { .. }
            | Shape::Cosine { .. }
            | Shape::Arc { .. }
            | Shape::SemiEllipse { .. }
    )
}

/// Where a shape changes piece, peaks or is characteristic; exact shapes are monotone and
/// continuous between consecutive ones (their peaks are among them too).
pub(crate) fn breakpoints(shape: &Shape) -> Vec<f64> {
    match *shape {
        Shape::Triangle { a, b, c } => vec![a, b, c],
        Shape::Trapezoid { a, b, c, d } | Shape::PiShape { a, b, c, d } => {
            let mut v = vec![a, b, c, d];
            if matches!(shape, Shape::PiShape { .. }) {
                v.extend([0.5 * (a + b), 0.5 * (c + d)]);
            }
            v
        }
        Shape::LeftShoulder { a, b } | Shape::RightShoulder { a, b } | Shape::Rectangle { a, b } => {
            vec![a, b]
        }
        Shape::Ramp { start, end }
        | Shape::Arc { start, end }
        | Shape::Concave { inflection: start, end } => vec![start, end],
        Shape::SShape { start, end } | Shape::ZShape { start, end } | Shape::SemiEllipse { start, end } => {
            vec![start, 0.5 * (start + end), end]
        }
        Shape::Singleton { x } => vec![x],
        Shape::Binary { start, .. } => vec![start],
        Shape::Points { ref points } => points.iter().map(|p| p.0).collect(),
        Shape::Cosine { center, width } => vec![center - 0.5 * width, center, center + 0.5 * width],
        Shape::Gaussian { mean, .. } => vec![mean],
        Shape::GaussianProduct { mean_a, mean_b, .. } => vec![mean_a, mean_b],
        Shape::Bell { center, .. } | Shape::Spike { center, .. } => vec![center],
        Shape::Sigmoid { inflection, .. } => vec![inflection],
        Shape::SigmoidDifference { left, right, .. } | Shape::SigmoidProduct { left, right, .. } => {
            vec![left, right]
        }
        Shape::Function { .. } | Shape::Constant { .. } | Shape::Linear { .. } => vec![],
    }
}

/// Shapes whose maximum over an interval is at a breakpoint or a bound (unimodal or monotone
/// between breakpoints), so [`Partition::max`] is exact for them even when they are sampled.
fn peak_known(shape: &Shape) -> bool {
    exact_shape(shape)
        || matches!(
            shape,
            Shape::Gaussian { .. }
                | Shape::GaussianProduct { .. }
                | Shape::Bell { .. }
                | Shape::Spike { .. }
                | Shape::Sigmoid { .. }
                | Shape::Concave { .. }
        )
}

/// A universe split at its terms' breakpoints, with every term's membership at every position.
#[derive(Clone, Debug)]
pub(crate) struct Partition {
    pub min: f64,
    pub max: f64,
    /// Positions in increasing order: points at even indices, interval midpoints at odd ones.
    pub xs: Vec<f64>,
    /// For each term, its membership (height applied) at each position.
    pub mu: Vec<Vec<f64>>,
    /// For each term, how its zeros and ones were found.
    pub methods: Vec<Method>,
    /// Positions standing for an interval with no float inside (between adjacent floats).
    empty: Vec<bool>,
}

impl Partition {
    /// Splits `[min, max]` (finite, `min < max`) for `terms`.
    pub(crate) fn new(min: f64, max: f64, terms: &[Term]) -> Partition {
        Partition::split(min, max, terms, &[])
    }

    /// As [`Partition::new`], also split at `extra` points.
    pub(crate) fn split(min: f64, max: f64, terms: &[Term], extra: &[f64]) -> Partition {
        let mut points = vec![min, max];
        points.extend(extra.iter().copied().filter(|x| *x > min && *x < max));
        let sampled = terms.iter().any(|t| !exact_shape(&t.shape));
        for t in terms {
            points
                .extend(breakpoints(&t.shape).into_iter().filter(|x| x.is_finite() && *x > min && *x < max));
        }
        if sampled {
            // As the engine's grids: one rounding per operation, so a representable point is exact.
            points.extend((1..GRID).map(|i| min + (i as f64 * (max - min)) / GRID as f64));
        }
        points.sort_by(f64::total_cmp);
        points.dedup();
        let mut xs = Vec::with_capacity(2 * points.len());
        let mut empty = Vec::with_capacity(2 * points.len());
        for w in points.windows(2) {
            xs.push(w[0]);
            let mid = w[0] / 2.0 + w[1] / 2.0;
            // Between adjacent floats the open interval holds no input: keep the index parity and
            // let the interval take after its ends.
            empty.extend([false, !(mid > w[0] && mid < w[1])]);
            xs.push(if mid > w[0] && mid < w[1] { mid } else { w[0] });
        }
        xs.push(max);
        empty.push(false);
        let mu = terms.iter().map(|t| xs.iter().map(|&x| t.height * t.shape.eval(x)).collect()).collect();
        let methods = terms
            .iter()
            .map(|t| if exact_shape(&t.shape) { Method::Exact } else { Method::Sampled(GRID + 1) })
            .collect();
        Partition { min, max, xs, empty, mu, methods }
    }

    /// How the positions of every term were found.
    pub(crate) fn method(&self) -> Method {
        self.methods.iter().fold(Method::Exact, |m, x| m.and(*x))
    }

    /// The share of the universe a position stands for (0 for a point or an empty interval).
    /// Halved before subtracting, so that even `[-1e308, 1e308]` does not overflow.
    pub(crate) fn share(&self, i: usize) -> f64 {
        if i % 2 == 0 || self.empty[i] {
            0.0
        } else {
            (self.xs[i + 1] / 2.0 - self.xs[i - 1] / 2.0) / (self.max / 2.0 - self.min / 2.0)
        }
    }

    /// The greatest membership of `term` over the universe, height not applied, and where.
    pub(crate) fn max(&self, term: usize, height: f64) -> (f64, f64, Method) {
        let (mut best, mut at) = (f64::NEG_INFINITY, self.min);
        for (i, &m) in self.mu[term].iter().enumerate() {
            if m > best {
                (best, at) = (m, self.xs[i]);
            }
        }
        (best / height, at, self.methods[term])
    }

    /// The maximal runs of positions where `zero(i)` holds, as intervals.
    pub(crate) fn runs(&self, zero: impl Fn(usize) -> bool) -> Vec<Interval> {
        let zero = |i: usize| if self.empty[i] { zero(i - 1) && zero(i + 1) } else { zero(i) };
        let mut out = Vec::new();
        let mut i = 0;
        while i < self.xs.len() {
            if !zero(i) {
                i += 1;
                continue;
            }
            let start = i;
            while i + 1 < self.xs.len() && zero(i + 1) {
                i += 1;
            }
            let lo = if start % 2 == 0 { self.xs[start] } else { self.xs[start - 1] };
            let hi = if i % 2 == 0 { self.xs[i] } else { self.xs[i + 1] };
            let share: f64 = (start..=i).map(|k| self.share(k)).sum();
            out.push(Interval { lo, hi, lo_closed: start % 2 == 0, hi_closed: i % 2 == 0, share });
            i += 1;
        }
        out
    }

    /// Where every term is 0.
    pub(crate) fn gaps(&self) -> Vec<Interval> {
        self.runs(|i| self.mu.iter().all(|m| m[i] == 0.0))
    }

    /// The greatest point where `term` is non-zero (the top of its support), if any.
    pub(crate) fn support_top(&self, term: usize) -> Option<f64> {
        let i = self.mu[term].iter().rposition(|m| *m > 0.0)?;
        Some(if i % 2 == 0 { self.xs[i] } else { self.xs[i + 1] })
    }

    /// Whether `term` is non-zero somewhere outside `[lo, hi]`, and where.
    pub(crate) fn nonzero_outside(&self, term: usize, lo: f64, hi: f64) -> Vec<Interval> {
        self.runs(|i| {
            let x = self.xs[i];
            let outside =
                if i % 2 == 0 { x < lo || x > hi } else { self.xs[i + 1] <= lo || self.xs[i - 1] >= hi };
            outside && self.mu[term][i] > 0.0
        })
    }

    /// Whether the maximum of every term is decided exactly.
    pub(crate) fn max_method(&self, term: usize, shape: &Shape) -> Method {
        if peak_known(shape) { Method::Exact } else { self.methods[term] }
    }
}

/// A run of positions: `[lo, hi]`, `(lo, hi)`, …, or a single point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Interval {
    pub lo: f64,
    pub hi: f64,
    pub lo_closed: bool,
    pub hi_closed: bool,
    /// Its share of the universe (0 for a point).
    pub share: f64,
}

impl std::fmt::Display for Interval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.lo == self.hi {
            return write!(f, "x = {}", num(self.lo));
        }
        let open = if self.lo_closed { '[' } else { '(' };
        let close = if self.hi_closed { ']' } else { ')' };
        write!(f, "{open}{}, {}{close}", num(self.lo), num(self.hi))
    }
}

/// The point a share `u` of the way from `a` to `b`, without overflow.
pub(crate) fn lerp(a: f64, b: f64, u: f64) -> f64 {
    a * (1.0 - u) + b * u
}

/// A share as a percentage for messages: `12.5%`, or `3.1e-5%` when tiny.
pub(crate) fn pct(share: f64) -> String {
    let p = 100.0 * share;
    if p >= 0.01 { format!("{}%", num(p)) } else { format!("{p:.2e}%") }
}

/// A number for messages: at most 4 decimals, no trailing zeros; scientific when very large or
/// very small.
pub(crate) fn num(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
        let s = format!("{x:.4e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let s = format!("{x:.4}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn term(shape: Shape) -> Term {
        Term {
            name: "T".into(),
            span: crate::source::Span::new(crate::source::FileId(0), 0..0),
            shape,
            height: 1.0,
        }
    }

    /// Brute force on a fine grid agrees with the exact partition for piecewise shapes.
    #[test]
    fn gaps_are_exact_for_piecewise_shapes() {
        let terms = vec![
            term(Shape::Triangle { a: 0.0, b: 0.0, c: 40.0 }),
            term(Shape::Triangle { a: 60.0, b: 80.0, c: 90.0 }),
            term(Shape::Rectangle { a: 90.0, b: 95.0 }),
            term(Shape::Singleton { x: 97.0 }),
        ];
        let p = Partition::new(0.0, 100.0, &terms);
        let gaps: Vec<String> = p.gaps().iter().map(|g| g.to_string()).collect();
        assert_eq!(gaps, ["[40, 60]", "(95, 97)", "(97, 100]"]);
        assert_eq!(p.method(), Method::Exact);
        let total: f64 = p.gaps().iter().map(|g| g.share).sum();
        assert!((total - 0.25).abs() < 1e-12);
        for i in 0..=100_000 {
            let x = i as f64 / 1000.0;
            let zero = terms.iter().all(|t| t.shape.eval(x) == 0.0);
            let inside = p.gaps().iter().any(|g| {
                (g.lo < x || (g.lo_closed && g.lo == x)) && (x < g.hi || (g.hi_closed && g.hi == x))
            });
            assert_eq!(zero, inside, "at {x}");
        }
    }

    #[test]
    fn huge_universes_do_not_overflow() {
        let terms = vec![
            term(Shape::Triangle { a: -1e308, b: 0.0, c: 0.0 }),
            term(Shape::Gaussian { mean: 0.0, sd: 1.0 }),
        ];
        let p = Partition::new(-1e308, 1e308, &terms);
        assert!(p.xs.iter().all(|x| x.is_finite()));
        let total: f64 = (0..p.xs.len()).map(|i| p.share(i)).sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        assert!(p.gaps().iter().all(|g| g.share.is_finite()));
    }

    #[test]
    fn touching_triangles_leave_a_point() {
        let terms = vec![
            term(Shape::Triangle { a: 0.0, b: 1.0, c: 2.0 }),
            term(Shape::Triangle { a: 2.0, b: 3.0, c: 4.0 }),
        ];
        let p = Partition::new(0.0, 4.0, &terms);
        let gaps: Vec<String> = p.gaps().iter().map(|g| g.to_string()).collect();
        assert_eq!(gaps, ["x = 0", "x = 2", "x = 4"]);
    }

    #[test]
    fn maxima_and_support() {
        let terms = vec![
            term(Shape::Triangle { a: 5.0, b: 12.0, c: 20.0 }),
            term(Shape::Gaussian { mean: 3.0, sd: 1.0 }),
        ];
        let p = Partition::new(0.0, 10.0, &terms);
        let (m, at, _) = p.max(0, 1.0);
        assert!((m - 5.0 / 7.0).abs() < 1e-12 && at == 10.0);
        assert_eq!(p.max(1, 1.0).0, 1.0);
        assert_eq!(p.support_top(0), Some(10.0));
        assert_eq!(p.method(), Method::Sampled(GRID + 1));
        assert_eq!(num(std::f64::consts::FRAC_PI_4), "0.7854");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(-1e308), "-1e308");
        assert_eq!(num(1.5e-7), "1.5e-7");
    }
}
