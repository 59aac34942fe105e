//! Contour lines of a control surface (`fzb plot --surface … --contours N`): marching squares on
//! the grid, a line segment per cell the level crosses, its ends interpolated linearly along the
//! cell's edges; a saddle cell is split by the value at its centre (the mean of its corners).
//! Levels are round numbers (1, 2, 2.5 or 5 × 10ᵏ apart), at most the number asked for.

/// A segment of a contour line, in the grid's (x, y) coordinates.
pub type Segment = [(f64, f64); 2];

/// At most `most` round levels strictly inside `(lo, hi)`.
pub fn levels(lo: f64, hi: f64, most: usize) -> Vec<f64> {
    if most == 0 || !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    let least = (hi - lo) / (most as f64 + 1.0);
    let p = 10f64.powf(least.log10().floor());
    let m = [1.0, 2.0, 2.5, 5.0, 10.0].into_iter().find(|m| m * p >= least).unwrap_or(10.0);
    let step = m * p;
    // k·step as one correctly rounded operation on whole tenths of p (0.1·3 would be
    // 0.30000000000000004).
    let value = |k: i64| {
        let tenths = (k as f64 * m * 10.0).round();
        if p >= 1.0 { tenths * p / 10.0 } else { tenths / (10.0 / p).round() }
    };
    let first = (lo / step).floor() as i64 + 1;
    (first..).map(value).take_while(|v| *v < hi).filter(|v| *v > lo).take(most).collect()
}

/// The segments of the contour at `level` over `values[j][i]` at (`xs[i]`, `ys[j]`).
pub fn segments(xs: &[f64], ys: &[f64], values: &[Vec<f64>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..xs.len().saturating_sub(1) {
            // Corners counter-clockwise from the lower left: a, b, c, d.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v = corners.map(|(i, j)| values[j][i]);
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let p = corners.map(|(i, j)| (xs[i], ys[j]));
            let inside = v.map(|x| x >= level);
            // The crossing on edge k (from corner k to corner k + 1), if the level crosses it.
            let cross = |k: usize| {
                let l = (k + 1) % 4;
                (inside[k] != inside[l]).then(|| {
                    let t = (level - v[k]) / (v[l] - v[k]);
                    (p[k].0 + t * (p[l].0 - p[k].0), p[k].1 + t * (p[l].1 - p[k].1))
                })
            };
            let e: Vec<Option<(f64, f64)>> = (0..4).map(cross).collect();
            let crossed: Vec<(f64, f64)> = e.iter().flatten().copied().collect();
            match crossed.len() {
                2 => out.push([crossed[0], crossed[1]]),
                4 => {
                    let centre = v.iter().sum::<f64>() / 4.0 >= level;
                    let [b0, r, t, l] = [e[0], e[1], e[2], e[3]].map(|x| x.unwrap_or_default());
                    if centre == inside[0] {
                        // a and c joined through the centre: cut off b and d.
                        out.push([b0, r]);
                        out.push([t, l]);
                    } else {
                        out.push([l, b0]);
                        out.push([r, t]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{levels, segments};

    fn grid(n: usize, f: impl Fn(f64, f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
        let xs: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let values = xs.iter().map(|y| xs.iter().map(|x| f(*x, *y)).collect()).collect();
        (xs.clone(), xs, values)
    }

    #[test]
    fn levels_are_round_and_inside() {
        assert_eq!(levels(0.0, 1.0, 4), [0.2, 0.4, 0.6, 0.8]);
        assert_eq!(levels(-1.0, 1.0, 3), [-0.5, 0.0, 0.5]);
        assert_eq!(levels(0.0, 1.0, 9), [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]);
        assert_eq!(levels(0.0, 10.0, 3), [2.5, 5.0, 7.5]);
        assert!(levels(0.0, 1.0, 0).is_empty());
        assert!(levels(1.0, 1.0, 5).is_empty());
        for (lo, hi, n) in [(-0.37, 0.81, 6), (3.0, 1000.0, 8), (0.001, 0.0013, 5)] {
            let l = levels(lo, hi, n);
            assert!(!l.is_empty() && l.len() <= n, "{l:?}");
            assert!(l.iter().all(|v| *v > lo && *v < hi), "{l:?}");
        }
    }

    #[test]
    fn a_plane_gives_a_straight_line_on_the_level() {
        let (xs, ys, v) = grid(11, |x, y| x + y);
        let s = segments(&xs, &ys, &v, 0.75);
        assert!(s.len() >= 8, "{}", s.len());
        for p in s.iter().flatten() {
            assert!((p.0 + p.1 - 0.75).abs() < 1e-12, "{p:?}");
        }
    }

    #[test]
    fn a_bowl_gives_a_closed_circle() {
        let (xs, ys, v) = grid(41, |x, y| (x - 0.5).powi(2) + (y - 0.5).powi(2));
        let s = segments(&xs, &ys, &v, 0.09);
        for p in s.iter().flatten() {
            let r = ((p.0 - 0.5).powi(2) + (p.1 - 0.5).powi(2)).sqrt();
            assert!((r - 0.3).abs() < 0.01, "{r}");
        }
        // Closed: every end point is the end of exactly two segments.
        let key = |p: &(f64, f64)| ((p.0 * 1e9).round() as i64, (p.1 * 1e9).round() as i64);
        let mut count = std::collections::BTreeMap::new();
        for p in s.iter().flatten() {
            *count.entry(key(p)).or_insert(0) += 1;
        }
        assert!(count.values().all(|c| *c == 2), "{count:?}");
    }

    #[test]
    fn a_saddle_is_split_by_its_centre() {
        // Corners high at (0,0) and (1,1), low elsewhere; the centre is below the level.
        let v = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let s = segments(&[0.0, 1.0], &[0.0, 1.0], &v, 0.6);
        assert_eq!(s.len(), 2);
        // Each segment cuts off one high corner: its ends are 0.4 from that corner.
        for seg in &s {
            let near_origin = seg.iter().all(|p| p.0 + p.1 < 1.0);
            let corner = if near_origin { (0.0, 0.0) } else { (1.0, 1.0) };
            for p in seg {
                let d = (p.0 - corner.0).abs() + (p.1 - corner.1).abs();
                assert!((d - 0.4).abs() < 1e-12, "{seg:?}");
            }
        }
        assert!(segments(&[0.0, 1.0], &[0.0, 1.0], &[vec![f64::NAN, 0.0], vec![0.0, 1.0]], 0.5).is_empty());
    }
}
