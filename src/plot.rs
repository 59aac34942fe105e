//! Pictures of a plan (issue 18, item 3), drawn with `plotters`' SVG backend (its text is SVG
//! `<text>`, sized by an estimate: no system font is read): a variable's terms over its
//! universe ([`terms_svg`]) and a control surface, as MATLAB's `gensurf` draws one
//! ([`Surface`]: one output over a grid of two inputs, the others fixed; a heat map with axes,
//! a colour bar, optional contour lines (`contour.rs`) and the grid as CSV); the behavior DAG of a hierarchy is `hierarchy.rs`'s.

pub mod contour;
mod hierarchy;

use plotters::prelude::*;

pub use hierarchy::{Evaluation, hierarchy_svg};

use crate::engine::Engine;
use crate::plan::Plan;

/// Colour `k` of [`crate::chart::PALETTE`] (`#rrggbb`).
fn term_color(k: usize) -> RGBColor {
    let hex = crate::chart::PALETTE[k % crate::chart::PALETTE.len()];
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0);
    RGBColor(byte(1), byte(3), byte(5))
}

/// A value in `[0, 1]` as a colour of a perceptually ordered map (viridis' end points and three
/// stops between, linearly interpolated).
pub fn colormap(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let at = t * (STOPS.len() - 1) as f64;
    let i = (at.floor() as usize).min(STOPS.len() - 2);
    let f = at - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A value for a title: at most 4 decimals, trailing zeros dropped (`1.5708`, `0.5`).
pub(crate) fn short(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

fn err(e: impl std::fmt::Display) -> String {
    format!("cannot draw: {e}")
}

/// Sample points of a variable's terms: `points` x values over the universe, each term's
/// height-scaled membership at each.
pub fn term_curves(plan: &Plan, var: u32, points: usize) -> Vec<(String, Vec<(f64, f64)>)> {
    let v = plan.var(var);
    let n = points.max(2);
    let xs: Vec<f64> = (0..n).map(|i| v.min + (v.max - v.min) * i as f64 / (n - 1) as f64).collect();
    plan.terms_of(var)
        .iter()
        .map(|t| (t.name.clone(), xs.iter().map(|&x| (x, t.membership(x))).collect()))
        .collect()
}

/// The variable named `name`, or an error listing the variables that have terms.
pub fn variable(plan: &Plan, name: &str) -> Result<u32, String> {
    let with_terms: Vec<&str> = (0..plan.variables.len() as u32)
        .filter(|v| !plan.terms_of(*v).is_empty())
        .map(|v| plan.var(v).name.as_str())
        .collect();
    (0..plan.variables.len() as u32)
        .find(|v| plan.var(*v).name == name && !plan.terms_of(*v).is_empty())
        .ok_or_else(|| {
            format!("no variable `{name}` with terms in this plan; they are {}", with_terms.join(", "))
        })
}

/// An SVG of variable `var`'s terms over its universe, with a legend.
pub fn terms_svg(plan: &Plan, var: u32) -> Result<String, String> {
    let v = plan.var(var);
    let curves = term_curves(plan, var, 401);
    let top = curves.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)).fold(1.0f64, f64::max);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{} [{}, {}]", v.name, v.min, v.max), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(v.min..v.max, 0.0..top * 1.05)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(v.name.as_str())
            .y_desc("membership")
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .x_label_formatter(&|v| short(*v))
            .y_label_formatter(&|v| short(*v))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        for (k, (name, points)) in curves.iter().enumerate() {
            let color = term_color(k);
            chart
                .draw_series(LineSeries::new(points.iter().copied(), color.stroke_width(2)))
                .map_err(err)?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A control surface: `output` over an `n × n` grid of inputs `x` and `y`, the other inputs at
/// `fixed` (plan input order).
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub output: String,
    pub x: (String, Vec<f64>),
    pub y: (String, Vec<f64>),
    /// `values[j][i]`: the output at `y[j]`, `x[i]`.
    pub values: Vec<Vec<f64>>,
    /// Every input not on an axis and the value it was held at.
    pub fixed: Vec<(String, f64)>,
}

impl Surface {
    /// Evaluates `engine` over the grid. `fixed` holds a value for every input (those of `x`
    /// and `y` are replaced by the grid's).
    pub fn compute(
        engine: &mut Engine,
        output: usize,
        x: usize,
        y: usize,
        fixed: &[f64],
        n: usize,
    ) -> Result<Surface, String> {
        let plan = engine.plan().clone();
        let n = n.max(2);
        let axis = |k: usize| {
            let v = plan.var(plan.inputs[k]);
            (0..n).map(|i| v.min + (v.max - v.min) * i as f64 / (n - 1) as f64).collect::<Vec<f64>>()
        };
        let (xs, ys) = (axis(x), axis(y));
        let mut inputs = fixed.to_vec();
        let mut values = Vec::with_capacity(n);
        for &yv in &ys {
            let mut row = Vec::with_capacity(n);
            for &xv in &xs {
                inputs[x] = xv;
                inputs[y] = yv;
                engine.eval(&inputs).map_err(|e| e.to_string())?;
                row.push(engine.outputs()[output]);
            }
            values.push(row);
        }
        let name = |k: usize| plan.var(plan.inputs[k]).name.clone();
        let fixed =
            (0..plan.inputs.len()).filter(|k| *k != x && *k != y).map(|k| (name(k), fixed[k])).collect();
        Ok(Surface {
            output: plan.var(plan.outputs[output]).name.clone(),
            x: (name(x), xs),
            y: (name(y), ys),
            values,
            fixed,
        })
    }

    /// The grid as CSV: `X,Y,OUTPUT`, one row per point.
    pub fn csv(&self) -> String {
        let mut out = format!("{},{},{}\n", self.x.0, self.y.0, self.output);
        for (j, yv) in self.y.1.iter().enumerate() {
            for (i, xv) in self.x.1.iter().enumerate() {
                out.push_str(&format!("{xv},{yv},{}\n", self.values[j][i]));
            }
        }
        out
    }

    /// The finite range of the values (`(0, 1)` when there is none).
    pub fn range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .values
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        if lo > hi {
            (0.0, 1.0)
        } else if hi - lo < 1e-12 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    }

    /// A heat map with axes, a title naming the fixed inputs and a colour bar; with `contours`
    /// above 0, at most that many contour lines at round levels, each also marked on the bar.
    pub fn svg(&self, contours: usize) -> Result<String, String> {
        let (lo, hi) = self.range();
        let n = self.x.1.len();
        let (x0, x1) = (self.x.1[0], self.x.1[n - 1]);
        let (y0, y1) = (self.y.1[0], self.y.1[self.y.1.len() - 1]);
        let (dx, dy) = ((x1 - x0) / (n - 1) as f64, (y1 - y0) / (self.y.1.len() - 1) as f64);
        let fixed: Vec<String> = self.fixed.iter().map(|(k, v)| format!("{k}={}", short(*v))).collect();
        let title = if fixed.is_empty() {
            format!("{} over {} and {}", self.output, self.x.0, self.y.0)
        } else {
            format!("{} over {} and {} ({})", self.output, self.x.0, self.y.0, fixed.join(", "))
        };
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (820, 620)).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            let (left, right) = root.split_horizontally(700);
            let mut chart = ChartBuilder::on(&left)
                .caption(title, ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(x0 - dx / 2.0..x1 + dx / 2.0, y0 - dy / 2.0..y1 + dy / 2.0)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(self.x.0.as_str())
                .y_desc(self.y.0.as_str())
                .label_style(("sans-serif", 12))
                .axis_desc_style(("sans-serif", 13))
                .x_label_formatter(&|v| short(*v))
                .y_label_formatter(&|v| short(*v))
                .disable_mesh()
                .draw()
                .map_err(err)?;
            let cells = self.y.1.iter().enumerate().flat_map(|(j, yv)| {
                self.x.1.iter().enumerate().map(move |(i, xv)| {
                    let t = (self.values[j][i] - lo) / (hi - lo);
                    Rectangle::new(
                        [(xv - dx / 2.0, yv - dy / 2.0), (xv + dx / 2.0, yv + dy / 2.0)],
                        colormap(t).filled(),
                    )
                })
            });
            chart.draw_series(cells).map_err(err)?;
            let levels = contour::levels(lo, hi, contours);
            let line = BLACK.mix(0.8).stroke_width(1);
            for &level in &levels {
                let segments = contour::segments(&self.x.1, &self.y.1, &self.values, level);
                chart
                    .draw_series(segments.into_iter().map(|s| PathElement::new(s.to_vec(), line)))
                    .map_err(err)?;
            }
            let mut bar = ChartBuilder::on(&right)
                .margin_top(40)
                .margin_bottom(57)
                .margin_right(50)
                .y_label_area_size(0)
                .right_y_label_area_size(45)
                .build_cartesian_2d(0.0..1.0, lo..hi)
                .map_err(err)?;
            bar.configure_mesh()
                .disable_x_axis()
                .disable_mesh()
                .label_style(("sans-serif", 12))
                .axis_desc_style(("sans-serif", 13))
                .y_label_formatter(&|v| short(*v))
                .y_desc(self.output.as_str())
                .draw()
                .map_err(err)?;
            let steps = 64;
            bar.draw_series((0..steps).map(|k| {
                let a = lo + (hi - lo) * k as f64 / steps as f64;
                let b = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
                Rectangle::new([(0.0, a), (1.0, b)], colormap((k as f64 + 0.5) / steps as f64).filled())
            }))
            .map_err(err)?;
            bar.draw_series(levels.iter().map(|l| PathElement::new(vec![(0.0, *l), (1.0, *l)], line)))
                .map_err(err)?;
            root.present().map_err(err)?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::colormap;

    #[test]
    fn the_colour_map_runs_from_dark_to_light() {
        assert_eq!(colormap(0.0), plotters::style::RGBColor(68, 1, 84));
        assert_eq!(colormap(1.0), plotters::style::RGBColor(253, 231, 37));
        assert_eq!(colormap(f64::NAN), colormap(0.0));
        let lum = |c: plotters::style::RGBColor| 0.3 * c.0 as f64 + 0.59 * c.1 as f64 + 0.11 * c.2 as f64;
        let l: Vec<f64> = (0..=10).map(|k| lum(colormap(k as f64 / 10.0))).collect();
        assert!(l.windows(2).all(|w| w[0] < w[1]), "{l:?}");
    }
}
