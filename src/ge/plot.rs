//! An SVG line chart of a run: best and mean training fitness and the best-of-generation's
//! validation fitness per generation.

use std::fmt::Write;

use super::{Generation, INVALID_FITNESS};

/// One plotted line: its legend, colour and value per generation.
type Series = (&'static str, &'static str, fn(&Generation) -> f64);

pub fn svg(history: &[Generation], title: &str) -> String {
    let (w, h, m) = (720.0, 400.0, 50.0);
    let series: [Series; 3] = [
        ("best (train)", "#1f77b4", |g| g.best_train),
        ("mean (train)", "#aec7e8", |g| g.mean_train),
        ("best-of-generation (validation)", "#d62728", |g| g.validation),
    ];
    let values: Vec<f64> = history
        .iter()
        .flat_map(|g| series.iter().map(move |s| (s.2)(g)))
        .filter(|v| *v > INVALID_FITNESS)
        .collect();
    let (mut lo, mut hi) = values.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    if values.is_empty() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        hi = lo + 1.0;
    }
    let n = history.len().max(2) as f64 - 1.0;
    let x = |i: f64| m + i / n * (w - 2.0 * m);
    let y = |v: f64| h - m - (v - lo) / (hi - lo) * (h - 2.0 * m);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
    let _ = writeln!(s, r##"<text x="{m}" y="20" font-size="14">{}</text>"##, title.replace('<', "&lt;"));
    let _ = writeln!(
        s,
        r##"<line x1="{m}" y1="{b}" x2="{r}" y2="{b}" stroke="#333"/><line x1="{m}" y1="{m}" x2="{m}" y2="{b}" stroke="#333"/>"##,
        b = h - m,
        r = w - m
    );
    for k in 0..=4 {
        let v = lo + (hi - lo) * k as f64 / 4.0;
        let _ = writeln!(s, r##"<text x="4" y="{:.1}">{v:.1}</text>"##, y(v) + 4.0);
    }
    let _ = writeln!(s, r##"<text x="{:.1}" y="{:.1}">generation</text>"##, w / 2.0 - 30.0, h - 15.0);
    for (k, (name, color, f)) in series.iter().enumerate() {
        let pts: Vec<String> = history
            .iter()
            .enumerate()
            .filter(|(_, g)| f(g) > INVALID_FITNESS)
            .map(|(i, g)| format!("{:.1},{:.1}", x(i as f64), y(f(g))))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="2"/>"#,
            pts.join(" ")
        );
        let ly = m + 15.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{:.1}" y1="{ly}" x2="{:.1}" y2="{ly}" stroke="{color}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{name}</text>"#,
            w - 260.0,
            w - 240.0,
            w - 235.0,
            ly + 4.0
        );
    }
    s.push_str("</svg>\n");
    s
}
