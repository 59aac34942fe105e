//! The statistics of the seed's appendix C, used by `fzb report` and `fzb experiment report`:
//!
//! - the paired Student's t-test of best-of-run test rewards with the Bonferroni adjustment
//!   (tables C.1–C.12), with the Student t distribution from the regularised incomplete beta
//!   function (Lentz's continued fraction, as in Numerical Recipes §6.4) and `ln Γ` by the
//!   Lanczos approximation;
//! - the randomized two-way ANOVA of learning curves (tables C.13–C.21; Piater, Cohen, Zhang and
//!   Atighetchi 1998, after Cohen 1995): factor A = condition (method or level), factor B = the
//!   snapshot (updates or generations), F statistics of the ordinary two-way ANOVA and p values
//!   from seeded permutations instead of the F distribution, since the points of one curve are
//!   not independent ([`randomized_two_way`] says how each effect is permuted).

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, 9 terms; relative error below 1e-14).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(π x).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let mut a = C[0];
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let tiny = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function `I_x(a, b)`.
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// Two-sided p-value of Student's t with `df` degrees of freedom.
pub fn t_two_sided(t: f64, df: f64) -> f64 {
    if t.is_nan() {
        return f64::NAN;
    }
    if t.is_infinite() {
        return 0.0;
    }
    inc_beta(df / 2.0, 0.5, df / (df + t * t))
}

/// A paired t-test's result: the t statistic (mean difference over its standard error, NaN when
/// every difference is the same), degrees of freedom and two-sided p value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairedT {
    pub t: f64,
    pub df: f64,
    pub p: f64,
}

/// The paired t-test of `a` against `b` (same length, at least two pairs), as SciPy's
/// `ttest_rel(a, b)`: `t` is positive when `a` is larger. Identical differences have no variance:
/// p is then 1 (all differences 0) or 0 (all the same non-zero difference).
pub fn paired_t_test(a: &[f64], b: &[f64]) -> Option<PairedT> {
    if a.len() != b.len() || a.len() < 2 {
        return None;
    }
    let n = a.len() as f64;
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    if var == 0.0 {
        return Some(PairedT { t: f64::NAN, df: n - 1.0, p: if mean == 0.0 { 1.0 } else { 0.0 } });
    }
    let t = mean / (var / n).sqrt();
    Some(PairedT { t, df: n - 1.0, p: t_two_sided(t, n - 1.0) })
}

/// The two-sided p value of [`paired_t_test`].
pub fn paired_t(a: &[f64], b: &[f64]) -> Option<f64> {
    paired_t_test(a, b).map(|r| r.p)
}

/// The Bonferroni adjustment: `p` times the number of comparisons, capped at 1.
pub fn bonferroni(p: f64, comparisons: usize) -> f64 {
    (p * comparisons.max(1) as f64).min(1.0)
}

/// Mean and sample standard deviation (n − 1; 0 for one value, NaN for none).
pub fn mean_sd(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    let var = if xs.len() > 1 { xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (m, var.sqrt())
}

/// The median (the mean of the middle two for an even count; `None` for no values). Sorts `xs`.
pub fn median(xs: &mut [f64]) -> Option<f64> {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    (n > 0).then(|| if n % 2 == 1 { xs[n / 2] } else { (xs[n / 2 - 1] + xs[n / 2]) / 2.0 })
}

mod anova;
pub use anova::{Anova, Effect, FStats, randomized_two_way, two_way};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_t_matches_tables() {
        // Critical values from standard t tables: P(|T| > t) for df degrees of freedom.
        for (t, df, p) in [(2.262, 9.0, 0.05), (3.250, 9.0, 0.01), (1.96, 1e6, 0.05), (12.706, 1.0, 0.05)] {
            let got = t_two_sided(t, df);
            assert!((got - p).abs() < 2e-4, "t {t}, df {df}: {got} vs {p}");
        }
        assert!((t_two_sided(0.0, 5.0) - 1.0).abs() < 1e-12);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
    }

    #[test]
    fn paired_t_by_hand() {
        // Differences 1, 2, 3, 4: mean 2.5, sd √(5/3), t = 2.5 / (sd / 2) = 3.873, df 3 → p 0.0305.
        let p = paired_t(&[2.0, 4.0, 6.0, 8.0], &[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert!((p - 0.030_466).abs() < 1e-4, "{p}");
        assert_eq!(paired_t(&[1.0, 2.0], &[1.0, 2.0]), Some(1.0));
        assert_eq!(paired_t(&[1.0], &[2.0]), None);
    }
}
