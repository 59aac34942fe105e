//! A small SVG line chart, the picture of fzb's run outputs over time: GE's fitness per
//! generation, RL's learning curve and `fzb report`'s comparison of runs. Linear or log₁₀ x axis,
//! a linear y axis fitted to the finite values, a legend; points that are not finite (or whose x
//! is not positive on a log axis) are left out of their line. Linear axes are ticked at round
//! values (1, 2, 2.5 or 5 × 10ᵏ apart) labelled with as many decimals as the step needs, and an axis
//! whose values are all whole numbers (generations, updates) gets whole-number ticks only.
//! [`strip`] draws values as dots by group, beside reference lines (the experiment report's
//! best-of-run test rewards beside the baselines).

use std::fmt::Write;

pub mod strip;

/// One line: legend, colour (any SVG colour) and `(x, y)` points in x order.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub color: String,
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (a reference level rather than a measured curve).
    pub dashed: bool,
}

impl Series {
    pub fn new(name: impl Into<String>, color: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series { name: name.into(), color: color.into(), points, dashed: false }
    }
}

/// A chart: title, axis labels, log x axis or not, its lines.
#[derive(Clone, Debug)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub series: Vec<Series>,
}

/// Colours for lines in order: Okabe and Ito's colour-blind-friendly eight, then four of Paul
/// Tol's muted palette, so that up to twelve lines differ in colour.
pub const PALETTE: [&str; 12] = [
    "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#f0e442", "#000000", "#882255",
    "#44aa99", "#999933", "#aa4499",
];

/// Pixels a legend entry takes.
const LEGEND_LINE: f64 = 16.0;

/// Pixels a title line takes (14 px text).
const TITLE_LINE: f64 = 17.0;

/// Where a degenerate axis (all its values within 1e-9) gets its unit width.
#[derive(Clone, Copy)]
enum Widen {
    /// From the value up.
    Up,
    /// Centred on it.
    Centred,
}

/// The least and greatest of `values` (all finite), as an axis's range: `(0, 1)` when there are
/// none, a unit width placed by `widen` when they (nearly) coincide.
fn span(values: impl Iterator<Item = f64>, widen: Widen) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        (0.0, 1.0)
    } else if hi - lo < 1e-9 {
        match widen {
            Widen::Up => (lo, lo + 1.0),
            Widen::Centred => (lo - 0.5, hi + 0.5),
        }
    } else {
        (lo, hi)
    }
}

/// A title as `<text>` lines from `(x, 20)` down, wrapped at spaces to fit `width` pixels (about
/// 7.5 px a character at 14 px), and the height the lines below the first take.
fn title(text: &str, x: f64, width: f64) -> (String, f64) {
    let fits = (width / 7.5) as usize;
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if line.chars().count() + 1 + word.chars().count() <= fits => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    let mut s = String::new();
    for (k, line) in lines.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<text x="{x}" y="{}" font-size="14">{}</text>"##,
            20.0 + TITLE_LINE * k as f64,
            esc(line)
        );
    }
    (s, TITLE_LINE * lines.len().saturating_sub(1) as f64)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Round tick values in `[lo, hi]` about `hi - lo` / 5 apart (1, 2, 2.5 or 5 × 10ᵏ; at least 1
/// when `whole`), and the decimals their labels need (2 for a step of 0.25: never "0.2").
fn nice_ticks(lo: f64, hi: f64, whole: bool) -> (Vec<f64>, usize) {
    let raw = (hi - lo) / 5.0;
    if !(raw.is_finite() && raw > 0.0) {
        return (vec![lo], 0);
    }
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let step = if whole { step.max(1.0).round() } else { step };
    let decimals = (0..12).find(|d| {
        let scaled = step * 10f64.powi(*d);
        (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
    });
    let decimals = decimals.unwrap_or(12) as usize;
    let first = (lo / step - 1e-9).ceil();
    let ticks = (0..)
        .map(|k| (first + k as f64) * step)
        .take_while(|v| *v <= hi + step * 1e-9)
        .take(50)
        .map(|v| {
            let scale = 10f64.powi(decimals as i32);
            let v = (v * scale).round() / scale;
            if v == 0.0 { 0.0 } else { v }
        })
        .collect();
    (ticks, decimals)
}

fn tick(v: f64) -> String {
    if v.abs() >= 1e4 && v == v.trunc() {
        let e = v.abs().log10().floor();
        let m = v / 10f64.powf(e);
        if (m - m.round()).abs() < 1e-9 { format!("{}e{}", m.round(), e) } else { format!("{v:.0}") }
    } else if v == v.trunc() {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// A linear axis label: `decimals` places, or the compact form of [`tick`] for large whole numbers.
fn label(v: f64, decimals: usize) -> String {
    if decimals == 0 { tick(v.round()) } else { format!("{v:.decimals$}") }
}

impl Chart {
    /// The chart as a standalone SVG document.
    pub fn svg(&self) -> String {
        let (w, left, right, bottom) = (760.0, 60.0, 220.0, 45.0);
        let (heading, below) = title(&self.title, left, w - left - 10.0);
        let (h, top) = (420.0 + below, 35.0 + below);
        // Lines without a name (the second line of a band) get no legend entry; the canvas grows
        // below the plot when the legend is longer than it.
        let named = self.series.iter().filter(|l| !l.name.is_empty()).count();
        let canvas = h.max(top + 10.0 + LEGEND_LINE * named as f64 + 10.0);
        let fx = |x: f64| if self.log_x { x.log10() } else { x };
        let keep = |&(x, y): &(f64, f64)| y.is_finite() && x.is_finite() && (!self.log_x || x > 0.0);
        let pts: Vec<(f64, f64)> =
            self.series.iter().flat_map(|s| s.points.iter().copied().filter(keep)).collect();
        let (x0, x1) = span(pts.iter().map(|p| fx(p.0)), Widen::Up);
        let (y0, y1) = span(pts.iter().map(|p| p.1), Widen::Up);
        let px = |x: f64| left + (fx(x) - x0) / (x1 - x0) * (w - left - right);
        let py = |y: f64| h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{canvas}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
        s.push_str(&heading);
        let (xr, yb) = (w - right, h - bottom);
        let _ = writeln!(
            s,
            r##"<line x1="{left}" y1="{yb}" x2="{xr}" y2="{yb}" stroke="#333"/><line x1="{left}" y1="{top}" x2="{left}" y2="{yb}" stroke="#333"/>"##
        );
        let whole = |of: fn(&(f64, f64)) -> f64| pts.iter().map(of).all(|v| v == v.trunc());
        let (yticks, y_decimals) = nice_ticks(y0, y1, whole(|p| p.1));
        for v in yticks {
            let _ = writeln!(
                s,
                r##"<line x1="{left}" y1="{y:.1}" x2="{xr}" y2="{y:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                left - 4.0,
                py(v) + 4.0,
                label(v, y_decimals),
                y = py(v)
            );
        }
        let (xticks, x_decimals): (Vec<f64>, usize) = if self.log_x {
            let decades = (x0.floor() as i32..=x1.ceil() as i32)
                .map(|e| 10f64.powi(e))
                .filter(|x| fx(*x) >= x0 - 1e-9)
                .collect();
            (decades, 0)
        } else {
            nice_ticks(x0, x1, whole(|p| p.0))
        };
        for x in xticks.into_iter().filter(|x| fx(*x) <= x1 + 1e-9) {
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                px(x),
                yb + 16.0,
                if self.log_x { tick(x) } else { label(x, x_decimals) }
            );
        }
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            (left + xr) / 2.0,
            h - 10.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r##"<text transform="translate(14,{:.1}) rotate(-90)" text-anchor="middle">{}</text>"##,
            (top + yb) / 2.0,
            esc(&self.y_label)
        );
        let mut entry = 0;
        for line in &self.series {
            let p: Vec<String> = line
                .points
                .iter()
                .filter(|p| keep(p))
                .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                .collect();
            let dash = if line.dashed { r#" stroke-dasharray="6 4""# } else { "" };
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="2"{dash}/>"#,
                p.join(" "),
                c = esc(&line.color)
            );
            if line.name.is_empty() {
                continue;
            }
            let ly = top + 10.0 + LEGEND_LINE * entry as f64;
            entry += 1;
            let _ = writeln!(
                s,
                r#"<line x1="{:.1}" y1="{ly}" x2="{:.1}" y2="{ly}" stroke="{c}" stroke-width="2"{dash}/><text x="{:.1}" y="{:.1}">{}</text>"#,
                xr + 12.0,
                xr + 32.0,
                xr + 37.0,
                ly + 4.0,
                esc(&line.name),
                c = esc(&line.color)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| Some(t.split_once('>')?.1.split('<').next()?.to_string()))
            .collect()
    }

    #[test]
    fn linear_ticks_are_round_and_labelled_as_they_are() {
        // y from 0 to 1: ticks 0, 0.2, …, 1 labelled so; never 0.25 shown as "0.2".
        let chart = Chart {
            title: "t".into(),
            x_label: "generation".into(),
            y_label: "share".into(),
            log_x: false,
            series: vec![Series::new("s", "#000", vec![(0.0, 0.0), (1.0, 0.25), (2.0, 1.0)])],
        };
        let all = labels(&chart.svg());
        for want in ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"] {
            assert!(all.iter().any(|l| l == want), "{want} in {all:?}");
        }
        // x: generations 0, 1, 2 are whole numbers: no tick at 0.5.
        assert!(!all.iter().any(|l| l == "0.5" || l == "1.5"), "{all:?}");
        assert!(["0", "1", "2"].iter().all(|w| all.iter().any(|l| l == w)), "{all:?}");
        assert_eq!(nice_ticks(0.0, 0.75, false), (vec![0.0, 0.2, 0.4, 0.6], 1));
        assert_eq!(nice_ticks(-1.0, 1.0, false).0, vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_eq!(nice_ticks(0.0, 49.0, true).0, vec![0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(
            nice_ticks(0.0, 1.2, false),
            (vec![0.0, 0.25, 0.5, 0.75, 1.0], 2),
            "0.25 is labelled 0.25"
        );
        assert_eq!(nice_ticks(0.0, 1.0, true).0, vec![0.0, 1.0], "whole numbers: no tick at 0.5");
    }

    #[test]
    fn the_legend_names_named_lines_only_and_the_canvas_fits_it() {
        let line = |name: &str, k: usize| {
            Series::new(name, PALETTE[k % PALETTE.len()], vec![(0.0, 0.0), (1.0, k as f64)])
        };
        // Conditions as the report draws them: a mean line, a named and an unnamed band line.
        let chart = |n: usize| {
            let series: Vec<Series> = (0..n)
                .flat_map(|k| [line(&format!("condition {k}"), k), line("95 % band", k), line("", k)])
                .collect();
            Chart { title: "t".into(), x_label: "x".into(), y_label: "y".into(), log_x: false, series }.svg()
        };
        let attr = |tag: &str, name: &str| -> f64 {
            tag.split(&format!("{name}=\"")).nth(1).unwrap().split('"').next().unwrap().parse().unwrap()
        };
        for (n, taller) in [(9, false), (30, true)] {
            let svg = chart(n);
            let all = labels(&svg);
            assert_eq!(all.iter().filter(|l| l.starts_with("condition ")).count(), n);
            assert_eq!(all.iter().filter(|l| *l == "95 % band").count(), n);
            assert!(!all.iter().any(|l| l.is_empty()), "no entry for unnamed lines: {all:?}");
            let height = attr(&svg, "height");
            let last = svg.split("<text x=").find(|t| t.contains(&format!(">condition {}<", n - 1))).unwrap();
            let last_y = attr(last, "y");
            assert!(
                last_y + 4.0 <= height,
                "{n}: the last legend entry at {last_y} is inside the canvas of {height}"
            );
            assert_eq!(height > 420.0, taller, "{n} conditions: height {height}");
        }
        let distinct: std::collections::BTreeSet<&str> = PALETTE.iter().copied().collect();
        assert_eq!(distinct.len(), PALETTE.len(), "no colour twice");
    }

    #[test]
    fn a_long_title_wraps_at_spaces_and_moves_the_plot_down() {
        let short = title("CA-GS 2-D", 60.0, 690.0);
        assert_eq!(short, ("<text x=\"60\" y=\"20\" font-size=\"14\">CA-GS 2-D</text>\n".to_string(), 0.0));
        let words = "FLOCKING-CA 2-D, reinforcement learning, 1,000,000 updates: modulation extension against the original algorithm (the finding of seed fig. 7.11)";
        let (text, below) = title(words, 60.0, 690.0);
        let lines = labels(&text);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert_eq!(lines.join(" "), words, "every word, in order");
        assert!(lines.iter().all(|l| l.chars().count() as f64 * 7.5 <= 690.0), "{lines:?}");
        assert_eq!(below, TITLE_LINE);
        let chart = Chart {
            title: words.into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: false,
            series: vec![],
        };
        assert!(chart.svg().starts_with(&format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"{}\"",
            420.0 + TITLE_LINE
        )));
    }

    #[test]
    fn log_axis_drops_non_positive_x_and_escapes_text() {
        let chart = Chart {
            title: "a < b & c".into(),
            x_label: "updates".into(),
            y_label: "reward".into(),
            log_x: true,
            series: vec![Series::new(
                "s",
                "#000",
                vec![(0.0, 1.0), (10.0, 2.0), (1000.0, f64::NAN), (1e4, 3.0)],
            )],
        };
        let svg = chart.svg();
        assert!(svg.contains("a &lt; b &amp; c"));
        let line = svg.lines().find(|l| l.starts_with("<polyline")).unwrap();
        assert_eq!(line.matches(',').count(), 2, "two finite points with x > 0: {line}");
        assert!(svg.contains(">1e4<") && svg.contains(">10<"), "decade ticks");
    }
}
