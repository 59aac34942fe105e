//! Moments of a behavior's fuzzy output set on a sample grid.
//!
//! A ruleset's output for one target is `β(u) = S_t I(A_t, μ_t(u))`: the aggregation `S` over
//! terms of each term scaled by its activation `A_t` (rules sharing a term share one scaled set,
//! exact under max aggregation). Center-of-sums and centroid only need `Σ_i β(u_i)` and
//! `Σ_i u_i β(u_i)`. These are computed in closed form where that is exact — a single term, a sum
//! of Larsen-scaled terms, or the upper envelope of Larsen-scaled piecewise-linear terms, whose
//! sums over the grid indices of each linear piece are arithmetic series — and by sampling
//! otherwise. A test checks the closed forms against sampling.

use crate::operators::{SNorm, TNorm};
use crate::plan::{Grid, Term};

/// `(Σ β(u_i), Σ u_i β(u_i))`.
pub type Moments = (f64, f64);

/// An active term of one target: its plan term and activation.
#[derive(Clone, Copy, Debug)]
pub struct Active {
    pub term: u32,
    pub degree: f64,
}

/// Samples `β` into `out` (length `grid.n`), overwriting it.
pub fn sample(terms: &[Term], active: &[Active], implication: TNorm, aggregation: SNorm, out: &mut [f64]) {
    out.fill(0.0);
    for (k, a) in active.iter().enumerate() {
        let samples = &terms[a.term as usize].samples;
        if k == 0 {
            for (o, &m) in out.iter_mut().zip(samples) {
                *o = implication.apply(a.degree, m);
            }
        } else {
            for (o, &m) in out.iter_mut().zip(samples) {
                *o = aggregation.apply(*o, implication.apply(a.degree, m));
            }
        }
    }
}

/// Moments of sampled values at `points` (the grid's points, [`Grid::points`]).
pub fn moments_of(samples: &[f64], points: &[f64]) -> Moments {
    let (mut s0, mut s1) = (0.0, 0.0);
    for (&b, &u) in samples.iter().zip(points) {
        s0 += b;
        s1 += u * b;
    }
    (s0, s1)
}

/// The piecewise-linear forms of all terms of one output variable on their merged breakpoints,
/// built once per engine, with prefix sums of the grid: the envelope then needs no sorting, no
/// search, and O(1) work per linear piece.
#[derive(Clone, Debug)]
pub struct LinearTable {
    /// Merged breakpoints, increasing, from the universe's min to its max.
    xs: Vec<f64>,
    /// Grid index of the first sample at or after each breakpoint (0 first, `n` last).
    bounds: Vec<usize>,
    /// `values[t * xs.len() + j]`: term `t` (local) at `xs[j]`, height included.
    values: Vec<f64>,
    /// Per interval `j`: the local terms not identically zero on it.
    nonzero: Vec<Vec<u8>>,
    /// The same as bit masks, when there are at most 64 terms (empty otherwise).
    masks: Vec<u64>,
    /// `p1[k] = Σ_{i<k} u_i`, `p2[k] = Σ_{i<k} u_i²`.
    p1: Vec<f64>,
    p2: Vec<f64>,
    /// The grid's points `u_i`, and the factor from `x − u_0` to a fractional index.
    points: Vec<f64>,
    per_step: f64,
}

impl LinearTable {
    /// `None` unless every term has a piecewise-linear form (and there are at most 255).
    pub fn new(terms: &[Term], grid: Grid) -> Option<LinearTable> {
        if terms.len() > u8::MAX as usize {
            return None;
        }
        let forms: Vec<&Vec<(f64, f64)>> = terms.iter().map(|t| t.linear.as_ref()).collect::<Option<_>>()?;
        let mut xs: Vec<f64> = forms.iter().flat_map(|f| f.iter().map(|p| p.0)).collect();
        xs.sort_unstable_by(f64::total_cmp);
        xs.dedup();
        let last = xs.len() - 1;
        let points = grid.points();
        let per_step = 1.0 / grid.step();
        let mut bounds = vec![0; xs.len()];
        let mut values = Vec::with_capacity(terms.len() * xs.len());
        for f in &forms {
            let mut cursor = 0;
            values.extend(xs.iter().map(|&x| pl_at(f, &mut cursor, x)));
        }
        let width = xs.len();
        let nonzero: Vec<Vec<u8>> = (0..last)
            .map(|j| {
                (0..terms.len())
                    .filter(|t| values[t * width + j] != 0.0 || values[t * width + j + 1] != 0.0)
                    .map(|t| t as u8)
                    .collect()
            })
            .collect();
        let masks = if terms.len() <= 64 {
            nonzero.iter().map(|ts: &Vec<u8>| ts.iter().fold(0u64, |m, &t| m | 1 << t)).collect()
        } else {
            Vec::new()
        };
        let (mut p1, mut p2) = (vec![0.0; grid.n as usize + 1], vec![0.0; grid.n as usize + 1]);
        for (i, &u) in points.iter().enumerate() {
            p1[i + 1] = p1[i] + u;
            p2[i + 1] = p2[i] + u * u;
        }
        let mut table =
            LinearTable { xs, bounds: Vec::new(), values, nonzero, masks, p1, p2, points, per_step };
        for (j, b) in bounds.iter_mut().enumerate() {
            *b = match j {
                0 => 0,
                _ if j == last => grid.n as usize,
                _ => table.boundary(table.xs[j]),
            };
        }
        table.bounds = bounds;
        Some(table)
    }

    /// Index of the first grid point at or after `x` (exact: an estimate from the step, then
    /// corrected against the points themselves, so a point equal to `x` counts as after it).
    fn boundary(&self, x: f64) -> usize {
        let n = self.points.len();
        let k = (x - self.points[0]) * self.per_step;
        if k.is_nan() || k <= 0.0 {
            return 0;
        }
        // `k.ceil()` without a libm call (the default target has no rounding instruction).
        let t = (k.min(u32::MAX as f64) as u64) as usize;
        let mut c = if (t as f64) < k { t + 1 } else { t }.min(n);
        while c > 0 && self.points[c - 1] >= x {
            c -= 1;
        }
        while c < n && self.points[c] < x {
            c += 1;
        }
        c
    }

    /// Number of linear pieces (intervals between merged breakpoints).
    pub fn intervals(&self) -> usize {
        self.xs.len() - 1
    }

    /// Adds `Σ (a + b u_i)` and `Σ u_i (a + b u_i)` over grid indices `k0..k1`.
    fn add_line(&self, acc: &mut Moments, k0: usize, k1: usize, a: f64, b: f64) {
        if k1 > k0 {
            let (c0, c1, c2) = ((k1 - k0) as f64, self.p1[k1] - self.p1[k0], self.p2[k1] - self.p2[k0]);
            acc.0 += a * c0 + b * c1;
            acc.1 += a * c1 + b * c2;
        }
    }
}

/// Moments in closed form, if one is exact for these operators and terms. `degrees` holds the
/// activation of each local term of the variable (0 when inactive); `active` lists the active
/// ones; `table` holds the variable's linear forms, if any.
pub fn closed_form(
    terms: &[Term],
    table: Option<&LinearTable>,
    degrees: &[f64],
    active: &[Active],
    implication: TNorm,
    aggregation: SNorm,
) -> Option<Moments> {
    if implication != TNorm::Product {
        return None;
    }
    let scaled_sum = || {
        active.iter().fold((0.0, 0.0), |(s0, s1), a| {
            let m = terms[a.term as usize].moments;
            (s0 + a.degree * m.0, s1 + a.degree * m.1)
        })
    };
    match (aggregation, active.len()) {
        (_, 0) => Some((0.0, 0.0)),
        // One scaled set, or a sum of them: linear in the terms' own moments.
        (SNorm::Max, 1) | (SNorm::UnboundedSum, _) => Some(scaled_sum()),
        (SNorm::Max, k) if k <= MAX_ENVELOPE => table.map(|t| envelope(t, degrees)),
        _ => None,
    }
}

/// The value of a piecewise-linear form at `x`, with a cursor that only moves forward.
fn pl_at(points: &[(f64, f64)], cursor: &mut usize, x: f64) -> f64 {
    while *cursor + 2 < points.len() && points[*cursor + 1].0 <= x {
        *cursor += 1;
    }
    let (x0, y0) = points[*cursor];
    let (x1, y1) = points[*cursor + 1];
    if x1 == x0 { y1 } else { y0 + (y1 - y0) * (x - x0) / (x1 - x0) }
}

/// Most terms an envelope handles in closed form (more fall back to sampling).
pub const MAX_ENVELOPE: usize = 8;

/// Moments of `max_t A_t μ_t` for piecewise-linear `μ_t`, exact: on each interval between
/// breakpoints every line is linear; the upper envelope of the lines that are not zero there is
/// walked from left to right, and each of its linear pieces summed in closed form.
fn envelope(table: &LinearTable, degrees: &[f64]) -> Moments {
    if !table.masks.is_empty() {
        let active = degrees.iter().enumerate().fold(0u64, |m, (t, &d)| m | u64::from(d > 0.0) << t);
        return envelope_masked(table, degrees, active);
    }
    let width = table.xs.len();
    let mut acc: Moments = (0.0, 0.0);
    let mut y0 = [0.0; MAX_ENVELOPE];
    let mut slope = [0.0; MAX_ENVELOPE];
    for (j, terms) in table.nonzero.iter().enumerate() {
        let (x0, x1) = (table.xs[j], table.xs[j + 1]);
        let mut k = 0;
        for &t in terms {
            let d = degrees[t as usize];
            if d > 0.0 && k < MAX_ENVELOPE {
                let row = t as usize * width;
                let (v0, v1) = (table.values[row + j], table.values[row + j + 1]);
                y0[k] = d * v0;
                slope[k] = d * (v1 - v0) / (x1 - x0);
                k += 1;
            }
        }
        let (k_start, k_end) = (table.bounds[j], table.bounds[j + 1]);
        match k {
            0 => continue,
            1 => {
                let b = slope[0];
                table.add_line(&mut acc, k_start, k_end, y0[0] - b * x0, b);
                continue;
            }
            _ => {}
        }
        walk(table, &y0[..k], &slope[..k], x0, x1, k_start, k_end, &mut acc);
    }
    acc
}

/// [`envelope`] for a table with bit masks (at most 64 terms), given the mask of the terms
/// whose degree is above 0: the walk visits only the intervals some active term is not zero on.
pub fn envelope_masked(table: &LinearTable, degrees: &[f64], active: u64) -> Moments {
    debug_assert!(!table.masks.is_empty());
    let width = table.xs.len();
    let mut acc: Moments = (0.0, 0.0);
    let mut y0 = [0.0; MAX_ENVELOPE];
    let mut slope = [0.0; MAX_ENVELOPE];
    for (j, &mask) in table.masks.iter().enumerate() {
        let mut bits = mask & active;
        if bits == 0 {
            continue;
        }
        let (x0, x1) = (table.xs[j], table.xs[j + 1]);
        let mut k = 0;
        while bits != 0 && k < MAX_ENVELOPE {
            let t = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let row = t * width;
            let (v0, v1) = (table.values[row + j], table.values[row + j + 1]);
            let d = degrees[t];
            y0[k] = d * v0;
            slope[k] = d * (v1 - v0) / (x1 - x0);
            k += 1;
        }
        let (k_start, k_end) = (table.bounds[j], table.bounds[j + 1]);
        if k == 1 {
            let b = slope[0];
            table.add_line(&mut acc, k_start, k_end, y0[0] - b * x0, b);
        } else {
            walk(table, &y0[..k], &slope[..k], x0, x1, k_start, k_end, &mut acc);
        }
    }
    acc
}

/// One activation of a flat engine's output for [`envelope_mixed`]: local term, degree, and
/// whether the implication clips (`min`) rather than scales (`product`).
#[derive(Clone, Copy, Debug)]
pub struct Activation {
    pub term: u32,
    pub degree: f64,
    pub clip: bool,
}

/// Most activations [`envelope_mixed`] takes.
pub const MAX_MIXED: usize = MAX_ENVELOPE;

/// Moments of `max_a L_a` where `L_a = min(d_a, μ_a)` (clip) or `d_a μ_a`, for piecewise-linear
/// `μ_a` and degrees in `[0, 1]`, exact: each interval between breakpoints is cut where a
/// clipped line crosses its degree, so every `L_a` is linear on each piece; the upper envelope
/// of those lines is walked and summed in closed form. `acts.len() <= MAX_MIXED`.
pub fn envelope_mixed(table: &LinearTable, acts: &[Activation]) -> Moments {
    let width = table.xs.len();
    let mut acc: Moments = (0.0, 0.0);
    let mut cuts = [0.0; MAX_MIXED + 2];
    // Per activation non-zero on the interval: its values at the interval's ends, degree, clip.
    let mut lines = [(0.0, 0.0, 0.0, false); MAX_MIXED];
    let mut y0 = [0.0; MAX_MIXED];
    let mut slope = [0.0; MAX_MIXED];
    for (j, nonzero) in table.nonzero.iter().enumerate() {
        let (b0, b1) = (table.bounds[j], table.bounds[j + 1]);
        if b1 <= b0 {
            continue;
        }
        let mut m = 0;
        for &t in nonzero {
            for a in acts.iter().filter(|a| a.term == t as u32) {
                let row = t as usize * width;
                lines[m] = (table.values[row + j], table.values[row + j + 1], a.degree, a.clip);
                m += 1;
            }
        }
        if m == 0 {
            continue;
        }
        let (x0, x1) = (table.xs[j], table.xs[j + 1]);
        let dx = x1 - x0;
        let mut n = 1;
        cuts[0] = x0;
        for &(v0, v1, d, clip) in &lines[..m] {
            if clip && (v0 - d) * (v1 - d) < 0.0 {
                let x = x0 + (d - v0) / (v1 - v0) * dx;
                if x > x0 && x < x1 {
                    // Insertion keeps the cuts sorted (few of them).
                    let mut k = n;
                    while k > 1 && cuts[k - 1] > x {
                        cuts[k] = cuts[k - 1];
                        k -= 1;
                    }
                    cuts[k] = x;
                    n += 1;
                }
            }
        }
        cuts[n] = x1;
        for s in 0..n {
            let (c0, c1) = (cuts[s], cuts[s + 1]);
            let k0 = if s == 0 { b0 } else { table.boundary(c0).clamp(b0, b1) };
            let k1 = if s + 1 == n { b1 } else { table.boundary(c1).clamp(b0, b1) };
            if k1 <= k0 || c1 <= c0 {
                continue;
            }
            let mut k = 0;
            for &(v0, v1, d, clip) in &lines[..m] {
                let at = |x: f64| v0 + (v1 - v0) * (x - x0) / dx;
                let (p, q) = if n == 1 { (v0, v1) } else { (at(c0), at(c1)) };
                let (p, q) = if clip { (p.min(d), q.min(d)) } else { (p * d, q * d) };
                if p == 0.0 && q == 0.0 {
                    continue;
                }
                y0[k] = p;
                slope[k] = (q - p) / (c1 - c0);
                k += 1;
            }
            if k == 1 {
                table.add_line(&mut acc, k0, k1, y0[0] - slope[0] * c0, slope[0]);
            } else {
                walk(table, &y0[..k], &slope[..k], c0, c1, k0, k1, &mut acc);
            }
        }
    }
    acc
}

/// Sums over grid indices `k0..k1` of the upper envelope of the lines `y0[t] + slope[t] (x - x0)`
/// on `[x0, x1]`. Walked from the line highest at `x0` (ties: the steeper); the next line is the
/// steeper one crossing the current line first, at or after the current position (ties: the
/// steepest). A crossing computed before the current position — two lines meeting at a
/// breakpoint, rounding putting the less steep one an ulp higher there — counts as at it: the
/// steeper line is on top from there on. Each switch is to a strictly steeper line, so the walk
/// ends after at most `k` pieces.
#[allow(clippy::too_many_arguments)]
fn walk(
    table: &LinearTable,
    y0: &[f64],
    slope: &[f64],
    x0: f64,
    x1: f64,
    k_start: usize,
    k_end: usize,
    acc: &mut Moments,
) {
    let k = y0.len();
    if k == 0 {
        return;
    }
    if k == 2 {
        // The same walk unrolled for two lines (the common case): at most one switch.
        let (c, o) = if y0[1] > y0[0] || (y0[1] == y0[0] && slope[1] > slope[0]) { (1, 0) } else { (0, 1) };
        if slope[o] > slope[c] {
            let at = (x0 + (y0[c] - y0[o]) / (slope[o] - slope[c])).max(x0);
            if at < x1 {
                let k1 = table.boundary(at).clamp(k_start, k_end);
                table.add_line(acc, k_start, k1, y0[c] - slope[c] * x0, slope[c]);
                table.add_line(acc, k1, k_end, y0[o] - slope[o] * x0, slope[o]);
                return;
            }
        }
        table.add_line(acc, k_start, k_end, y0[c] - slope[c] * x0, slope[c]);
        return;
    }
    let mut cur = 0;
    for t in 1..k {
        if y0[t] > y0[cur] || (y0[t] == y0[cur] && slope[t] > slope[cur]) {
            cur = t;
        }
    }
    let (mut pos, mut k0) = (x0, k_start);
    loop {
        let mut next: Option<usize> = None;
        let mut at = x1;
        for t in 0..k {
            if slope[t] > slope[cur] {
                let x = (x0 + (y0[cur] - y0[t]) / (slope[t] - slope[cur])).max(pos);
                if x < at || (x == at && next.is_some_and(|s| slope[t] > slope[s])) {
                    at = x;
                    next = Some(t);
                }
            }
        }
        let b = slope[cur];
        let a = y0[cur] - b * x0;
        let k1 = if next.is_some() { table.boundary(at).clamp(k0, k_end) } else { k_end };
        table.add_line(acc, k0, k1, a, b);
        match next {
            Some(t) => {
                cur = t;
                pos = at;
                k0 = k1;
            }
            None => break,
        }
    }
}

/// Which point of a set's maximum a defuzzifier takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Maximum {
    Smallest,
    Largest,
    Mean,
}

/// Lanes of the chunked scans in [`of_maximum`].
const LANES: usize = 8;

/// The smallest, largest or mean abscissa `x(i)` of the samples `y[i]` equal to the largest
/// sample (the mean summed in index order); `None` when no sample is above 0. The same bits as
/// a fold with `f64::max` and one filtered pass (`of_maximum_reference` in the tests), in
/// independent lanes: the maximum of numbers does not depend on their order, nan samples are
/// skipped by both, and a sample equal to a positive maximum is above 0. Only chunks holding a
/// maximal sample are walked one by one.
pub fn of_maximum(which: Maximum, y: &[f64], x: impl Fn(usize) -> f64) -> Option<f64> {
    let mut lanes = [f64::NEG_INFINITY; LANES];
    let chunks = y.chunks_exact(LANES);
    for &m in chunks.remainder() {
        lanes[0] = if m > lanes[0] { m } else { lanes[0] };
    }
    for c in chunks {
        for (l, &m) in lanes.iter_mut().zip(c) {
            *l = if m > *l { m } else { *l };
        }
    }
    let top = lanes.iter().fold(f64::NEG_INFINITY, |a, &b| if b > a { b } else { a });
    // (`top` is never nan: nan samples never win a comparison.)
    if top <= 0.0 {
        return None;
    }
    // The chunks (by first index) holding a sample equal to `top`, in order.
    let hits = y.chunks(LANES).enumerate().filter(|(_, c)| c.iter().fold(false, |h, &m| h | (m == top)));
    let mut at_top = hits
        .flat_map(|(k, c)| c.iter().enumerate().filter(|(_, m)| **m == top).map(move |(j, _)| k * LANES + j))
        .map(x);
    match which {
        Maximum::Smallest => at_top.next(),
        Maximum::Largest => at_top.next_back(),
        Maximum::Mean => {
            let (count, sum) = at_top.fold((0usize, 0.0), |(c, s), x| (c + 1, s + x));
            Some(sum / count as f64)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Maximum, of_maximum};

    /// The definition `of_maximum` keeps the bits of (pyfuzzylite 8's, as the flat engine had it;
    /// the hierarchy engine's folded from 0 instead of −∞, which only differs where no sample is
    /// above 0).
    fn of_maximum_reference(which: Maximum, y: &[f64], xs: &[f64]) -> f64 {
        let top = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let at_top = || y.iter().enumerate().filter(|(_, m)| **m > 0.0 && **m == top).map(|(i, _)| i);
        match which {
            Maximum::Smallest => at_top().next().map_or(f64::NAN, |i| xs[i]),
            Maximum::Largest => at_top().next_back().map_or(f64::NAN, |i| xs[i]),
            Maximum::Mean => {
                let (count, sum) = at_top().fold((0usize, 0.0), |(c, s), i| (c + 1, s + xs[i]));
                if count == 0 { f64::NAN } else { sum / count as f64 }
            }
        }
    }

    #[test]
    fn the_chunked_maximum_keeps_every_bit() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let levels = [0.0, -0.0, 0.25, 0.5, 0.5 + 1e-12, 1.0, -0.5, f64::NAN, f64::INFINITY];
        let mut cases = 0;
        for n in (0..40).chain([199, 200, 201, 500, 1000]) {
            for _ in 0..60 {
                // Few distinct values (plateaus and ties), random ones, or a triangle.
                let y: Vec<f64> = match rng.random_range(0..3) {
                    0 => (0..n).map(|_| levels[rng.random_range(0..levels.len())]).collect(),
                    1 => (0..n).map(|_| rng.random_range(-0.2..1.0)).collect(),
                    _ => (0..n).map(|i| 1.0 - (i as f64 / n.max(1) as f64 - 0.5).abs() * 2.0).collect(),
                };
                let xs: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + rng.random_range(0.0..0.01)).collect();
                for which in [Maximum::Smallest, Maximum::Largest, Maximum::Mean] {
                    let a = of_maximum(which, &y, |i| xs[i]).unwrap_or(f64::NAN);
                    let b = of_maximum_reference(which, &y, &xs);
                    assert_eq!(a.to_bits(), b.to_bits(), "{which:?} of {y:?}");
                    cases += 1;
                }
            }
        }
        assert!(cases > 7_000);
    }
}
