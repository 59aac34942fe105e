//! A strip chart: one row per group, each value a dot along a shared horizontal axis, the group's
//! mean ± sd as a bar, and reference values as dashed vertical lines named in a legend. The
//! experiment report draws each condition's best-of-run test rewards with it, beside the
//! baselines (standing still, random, the best constant, the hand-written hierarchy), so a result
//! that a constant policy matches is seen as one. Dots within a row are spread vertically by
//! their index (a fixed low-discrepancy sequence, no randomness): the same values give the same
//! bytes.

use std::fmt::Write;

use super::{PALETTE, Widen, esc, label, nice_ticks, span, title};
use crate::stats::mean_sd;

/// One row: its name and its values (non-finite ones are left out).
#[derive(Clone, Debug)]
pub struct Row {
    pub name: String,
    pub values: Vec<f64>,
}

/// A named reference value, drawn as a dashed vertical line in its colour and dash pattern
/// (an SVG `stroke-dasharray`, e.g. `6 4`).
#[derive(Clone, Debug)]
pub struct Reference {
    pub name: String,
    pub value: f64,
    pub color: String,
    pub dash: String,
}

/// A strip chart: title, the axis's label, its rows (top to bottom) and references.
#[derive(Clone, Debug)]
pub struct Strip {
    pub title: String,
    pub x_label: String,
    pub rows: Vec<Row>,
    pub references: Vec<Reference>,
}

impl Strip {
    /// The chart as a standalone SVG document.
    pub fn svg(&self) -> String {
        // The legend is below the axis, a line per reference.
        // Row labels are right-aligned left of the plot: room for the longest (about 7 px a
        // character at 12 px).
        let longest = self.rows.iter().map(|r| r.name.chars().count() + 5).max().unwrap_or(0);
        let left = (7.0 * longest as f64 + 12.0).max(150.0);
        let (w, right, axis, row_h, entry) = (760.0, 20.0, 45.0, 30.0, 16.0);
        let (heading, below) = title(&self.title, 10.0, w - 20.0);
        let top = 35.0 + below;
        let yb = top + row_h * self.rows.len().max(1) as f64;
        let legend = yb + axis + 4.0;
        let h = legend + entry * (self.references.len() + 1) as f64 + 6.0;
        let finite = |v: &&f64| v.is_finite();
        let values: Vec<f64> = self
            .rows
            .iter()
            .flat_map(|r| r.values.iter())
            .chain(self.references.iter().map(|r| &r.value))
            .filter(finite)
            .copied()
            .collect();
        let (x0, x1) = span(values.iter().copied(), Widen::Centred);
        let pad = (x1 - x0) * 0.03;
        let (x0, x1) = (x0 - pad, x1 + pad);
        let xr = w - right;
        let px = |x: f64| left + (x - x0) / (x1 - x0) * (xr - left);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
        s.push_str(&heading);
        let _ = writeln!(s, r##"<line x1="{left}" y1="{yb}" x2="{xr}" y2="{yb}" stroke="#333"/>"##);
        let whole = values.iter().all(|v| *v == v.trunc());
        let (ticks, decimals) = nice_ticks(x0, x1, whole);
        for v in ticks {
            let x = px(v);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{yb}" stroke="#eee"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                yb + 16.0,
                label(v, decimals)
            );
        }
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            (left + xr) / 2.0,
            yb + 34.0,
            esc(&self.x_label)
        );
        for (k, r) in self.references.iter().enumerate() {
            let (c, dash) = (esc(&r.color), esc(&r.dash));
            if r.value.is_finite() {
                let x = px(r.value);
                let _ = writeln!(
                    s,
                    r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{yb}" stroke="{c}" stroke-width="1.5" stroke-dasharray="{dash}"/>"##
                );
            }
            let ly = legend + entry * k as f64;
            let _ = writeln!(
                s,
                r##"<line x1="{left}" y1="{ly}" x2="{:.1}" y2="{ly}" stroke="{c}" stroke-width="1.5" stroke-dasharray="{dash}"/><text x="{:.1}" y="{:.1}">{} ({})</text>"##,
                left + 30.0,
                left + 36.0,
                ly + 4.0,
                esc(&r.name),
                label(r.value, 1)
            );
        }
        for (k, row) in self.rows.iter().enumerate() {
            let mid = top + row_h * (k as f64 + 0.5);
            if k % 2 == 1 {
                let _ = writeln!(
                    s,
                    r##"<rect x="{left}" y="{:.1}" width="{:.1}" height="{row_h}" fill="#000" fill-opacity="0.03"/>"##,
                    mid - row_h / 2.0,
                    xr - left
                );
            }
            let vals: Vec<f64> = row.values.iter().filter(finite).copied().collect();
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{} ({})</text>"##,
                left - 6.0,
                mid + 4.0,
                esc(&row.name),
                vals.len()
            );
            for (i, v) in vals.iter().enumerate() {
                // Golden-ratio spread in (-0.35, 0.35) of the row's height.
                let jitter = ((i as f64 * 0.618_033_988_749_895).fract() - 0.5) * 0.7 * row_h;
                let _ = writeln!(
                    s,
                    r##"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{}" fill-opacity="0.45"/>"##,
                    px(*v),
                    mid + jitter,
                    PALETTE[0]
                );
            }
            if !vals.is_empty() {
                let (mean, sd) = mean_sd(&vals);
                let (a, b) = (px(mean - sd).max(left), px(mean + sd).min(xr));
                let _ = writeln!(
                    s,
                    r##"<line x1="{a:.1}" y1="{mid:.1}" x2="{b:.1}" y2="{mid:.1}" stroke="#000" stroke-width="2"/><rect x="{:.1}" y="{:.1}" width="4" height="14" fill="#000"/>"##,
                    px(mean) - 2.0,
                    mid - 7.0
                );
            }
        }
        let _ = writeln!(
            s,
            r##"<text x="{left}" y="{:.1}" fill="#555">dots: runs · bar: mean ± sd · dashed: references</text>"##,
            legend + entry * self.references.len() as f64 + 4.0
        );
        s.push_str("</svg>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strip() -> Strip {
        Strip {
            title: "a < b".into(),
            x_label: "best-of-run test reward".into(),
            rows: vec![
                Row { name: "Full".into(), values: vec![10.0, 20.0, 30.0, f64::NAN] },
                Row { name: "Small".into(), values: vec![-50.0] },
            ],
            references: vec![
                Reference {
                    name: "best constant".into(),
                    value: 25.0,
                    color: "#d55e00".into(),
                    dash: "6 4".into(),
                },
                Reference {
                    name: "standing still".into(),
                    value: -100.0,
                    color: "#999".into(),
                    dash: "2 3".into(),
                },
            ],
        }
    }

    #[test]
    fn every_finite_run_is_a_dot_and_every_reference_a_dashed_line() {
        let svg = strip().svg();
        assert_eq!(svg.matches("<circle").count(), 4, "three finite values of Full, one of Small");
        assert!(svg.contains("Full (3)") && svg.contains("Small (1)"), "runs counted without NaN");
        assert!(svg.contains("best constant (25.0)") && svg.contains("standing still (-100.0)"));
        assert_eq!(svg.matches(r#"stroke-dasharray="6 4""#).count(), 2, "a line and a legend entry");
        assert_eq!(svg.matches(r##"stroke="#999" stroke-width="1.5" stroke-dasharray="2 3""##).count(), 2);
        assert!(svg.contains("a &lt; b"));
        // The axis spans the references too: standing still (-100) is left of every dot, the
        // best constant (25) between the second and third of Full's.
        let attr = |t: &str, name: &str| -> f64 {
            t.split(&format!("{name}=\"")).nth(1).unwrap().split('"').next().unwrap().parse().unwrap()
        };
        let dots: Vec<f64> =
            svg.lines().filter(|l| l.starts_with("<circle")).map(|l| attr(l, "cx")).collect();
        let lines: Vec<f64> = svg
            .lines()
            .filter(|l| l.contains("stroke-dasharray") && attr(l, "y1") == 35.0)
            .map(|l| attr(l, "x1"))
            .collect();
        assert_eq!(lines.len(), 2, "{svg}");
        assert!(dots.iter().all(|&x| x > lines[1]), "{dots:?} {lines:?}");
        assert!(dots[1] < lines[0] && lines[0] < dots[2], "{dots:?} {lines:?}");
        // The dots' positions, pinned (a change in layout or spread shows here).
        assert_eq!(dots, [637.7, 680.5, 723.3, 380.8], "{svg}");
    }

    #[test]
    fn a_bar_per_row_with_values_and_no_panic_without() {
        let svg = strip().svg();
        assert_eq!(svg.matches(r#"width="4" height="14""#).count(), 2, "one mean marker per row");
        let empty = Strip { title: "t".into(), x_label: "x".into(), rows: vec![], references: vec![] };
        assert!(empty.svg().ends_with("</svg>\n"), "no rows, no panic");
        // Odd rows: no finite value, one value, equal values; a reference that is not finite.
        let odd = Strip {
            title: "t".into(),
            x_label: "x".into(),
            rows: vec![
                Row { name: "none".into(), values: vec![f64::NAN] },
                Row { name: "one".into(), values: vec![5.0] },
                Row { name: "equal".into(), values: vec![5.0, 5.0] },
            ],
            references: vec![Reference {
                name: "nan".into(),
                value: f64::NAN,
                color: "#000".into(),
                dash: "1 1".into(),
            }],
        };
        let svg = odd.svg();
        assert!(svg.contains("none (0)") && svg.contains("one (1)") && svg.contains("equal (2)"), "{svg}");
        assert_eq!(svg.matches("<circle").count(), 3, "{svg}");
        assert_eq!(svg.matches(r#"width="4" height="14""#).count(), 2, "no bar without values: {svg}");
        assert_eq!(svg.matches(r#"stroke-dasharray="1 1""#).count(), 1, "a legend entry, no line: {svg}");
        assert!(!svg.contains("NaN\""), "no NaN coordinate: {svg}");
    }
}
