//! The picture of a behavior hierarchy (issue 18, item 4), drawn as the seed's figs. 4.1–4.6
//! are: one box per behavior — composites with the level they run at, primitives on the bottom
//! row — and a line from each composite to each child, ended by the half-filled circle of the
//! weight (DOA) the composite gives it. A shared child is one box with several parents (the
//! hierarchy is a DAG). Optionally every box shows the final DOA and priority of one evaluation
//! ([`Evaluation`]); a behavior the evaluation skipped is drawn faded and dashed.
//!
//! A layered layout: composites on the row of their longest path from the root, a dummy point
//! on every row a long edge crosses (so it runs between that row's boxes), rows ordered by the
//! mean position of their parents, then of their children (a few sweeps; the hierarchies of the
//! seed have at most a dozen boxes). Hand-written SVG, like `src/sim/svg.rs`: `plotters`
//! has no graph layout, and the output is a pure function of the plan (byte for byte).

use std::fmt::Write;

use crate::engine::Engine;
use crate::plan::Plan;

/// The DOAs and priorities of one evaluation, to annotate the picture with.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Every input and the value it was given (plan input order).
    pub inputs: Vec<(String, f64)>,
    /// Final DOA of every behavior (plan order).
    pub doas: Vec<f64>,
    /// Priority of every behavior (NaN where it has none).
    pub priorities: Vec<f64>,
}

impl Evaluation {
    /// Evaluates `engine` once on `inputs` (plan input order).
    pub fn run(engine: &mut Engine, inputs: &[f64]) -> Result<Evaluation, String> {
        engine.eval(inputs).map_err(|e| e.to_string())?;
        let plan = engine.plan();
        Ok(Evaluation {
            inputs: plan.inputs.iter().zip(inputs).map(|(v, x)| (plan.var(*v).name.clone(), *x)).collect(),
            doas: engine.doas().to_vec(),
            priorities: engine.priorities().to_vec(),
        })
    }
}

const CHAR: f64 = 7.4; // width of a character of the 13 px font, estimated (no font is read)
const ROW_GAP: f64 = 74.0;
const BOX_GAP: f64 = 30.0;
const MARGIN: f64 = 24.0;
const TITLE: f64 = 44.0;
const CIRCLE: f64 = 6.0;
const LEGEND_LINE: f64 = 22.0;

/// A box of the layout: a behavior, or a *dummy* — a point on an edge that spans rows, which
/// the ordering places like a box so that long edges pass between the boxes of the rows they
/// cross, not through them.
struct Node {
    name: String,
    /// The level a composite runs at; `None` for a primitive.
    level: Option<String>,
    children: Vec<usize>,
    parents: Vec<usize>,
    /// The dummies on the edge to each child (parallel to `children`).
    via: Vec<Vec<usize>>,
    /// Neighbours in the layout: the next box or dummy on each edge above and below.
    up: Vec<usize>,
    down: Vec<usize>,
    dummy: bool,
    row: usize,
    width: f64,
    /// Centre of the box.
    x: f64,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The SVG of `plan`'s hierarchy, annotated with `eval` when given.
pub fn hierarchy_svg(plan: &Plan, eval: Option<&Evaluation>) -> Result<String, String> {
    if plan.flat.is_some() || plan.behaviors.is_empty() {
        return Err("an imported engine has no behavior hierarchy to draw; plot one of its variables \
                    (--variable) or a control surface (--surface)"
            .to_string());
    }
    if let Some(e) = eval {
        if e.doas.len() != plan.behaviors.len() || e.priorities.len() != plan.behaviors.len() {
            return Err("the evaluation is not one of this plan".to_string());
        }
    }
    let mut nodes = nodes(plan, eval.is_some());
    let rows = order(&mut nodes);
    let annotated = eval.is_some();
    let box_h = if annotated { 68.0 } else { 44.0 };
    let row_y = |r: usize| TITLE + MARGIN + r as f64 * (box_h + ROW_GAP);
    let title = format!(
        "hierarchy {}: {}-level, {} behaviors (modulation {})",
        plan.hierarchy,
        rows.len(),
        plan.behaviors.len(),
        plan.modulation.keyword()
    );
    let mut width = place(&mut nodes, &rows) + 2.0 * MARGIN;
    let title_width = title.chars().count() as f64 * 9.0 + 2.0 * MARGIN;
    if title_width > width {
        nodes.iter_mut().for_each(|n| n.x += (title_width - width) / 2.0);
        width = title_width;
    }
    let legend_y = row_y(rows.len() - 1) + box_h + 40.0;
    // The inputs of the evaluation (none given: the replay page fills the boxes in itself).
    let caption = eval.filter(|e| !e.inputs.is_empty()).map(|e| caption_lines(e, width)).unwrap_or_default();
    let mut tail = String::new();
    let last = legend(&mut tail, legend_y, width, annotated);
    for (k, line) in caption.iter().enumerate() {
        let _ = writeln!(
            tail,
            r##"<text x="{MARGIN}" y="{:.0}" font-size="12" fill="#333">{}</text>"##,
            last + 34.0 + k as f64 * 18.0,
            escape(line)
        );
    }
    let height = last + 30.0 + caption.len() as f64 * 18.0 + 10.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    let _ = writeln!(
        s,
        r##"<text x="{MARGIN}" y="28" font-size="16" font-weight="bold" fill="#222">{}</text>"##,
        escape(&title)
    );
    // Edges first, so the boxes cover their ends.
    s.push_str("<g class=\"edges\" fill=\"none\" stroke=\"#555\" stroke-width=\"1.5\">\n");
    for (p, parent) in nodes.iter().enumerate() {
        // The x where an edge leaves a box (its first hop) and where it enters (its last).
        let first = |k: usize| nodes[*parent.via[k].first().unwrap_or(&parent.children[k])].x;
        let mut kids: Vec<usize> = (0..parent.children.len()).collect();
        kids.sort_by(|a, b| first(*a).total_cmp(&first(*b)));
        for (slot, &k) in kids.iter().enumerate() {
            let c = parent.children[k];
            let child = &nodes[c];
            let sx = parent.x + parent.width * 0.6 * ((slot as f64 + 1.0) / (kids.len() as f64 + 1.0) - 0.5);
            let last = |q: usize| {
                let from = &nodes[q];
                let k = from.children.iter().position(|x| *x == c).unwrap_or(0);
                nodes[*from.via[k].last().unwrap_or(&q)].x
            };
            let mut ins = child.parents.clone();
            ins.sort_by(|a, b| last(*a).total_cmp(&last(*b)));
            let j = ins.iter().position(|q| *q == p).unwrap_or(0);
            let ex = child.x + child.width * 0.6 * ((j as f64 + 1.0) / (ins.len() as f64 + 1.0) - 0.5);
            // Curves between rows, straight down through each dummy's row.
            let mut points = vec![(sx, row_y(parent.row) + box_h)];
            for d in &parent.via[k] {
                points.push((nodes[*d].x, row_y(nodes[*d].row)));
                points.push((nodes[*d].x, row_y(nodes[*d].row) + box_h));
            }
            points.push((ex, row_y(child.row) - 2.0 * CIRCLE));
            let mut d = format!("M{:.1},{:.1}", points[0].0, points[0].1);
            for (h, w) in points.windows(2).enumerate() {
                let ((ax, ay), (bx, by)) = (w[0], w[1]);
                if h % 2 == 0 {
                    let mid = (ay + by) / 2.0;
                    let _ = write!(d, " C{ax:.1},{mid:.1} {bx:.1},{mid:.1} {bx:.1},{by:.1}");
                } else {
                    let _ = write!(d, " L{bx:.1},{by:.1}");
                }
            }
            let _ = writeln!(
                s,
                r#"<path class="edge" data-from="{}" data-to="{}" d="{d}"/>"#,
                escape(&parent.name),
                escape(&child.name)
            );
            weight_circle(&mut s, ex, row_y(child.row) - CIRCLE);
        }
    }
    s.push_str("</g>\n");
    for (b, node) in nodes.iter().enumerate().filter(|(_, n)| !n.dummy) {
        let y = row_y(node.row);
        let x = node.x - node.width / 2.0;
        let behavior = &plan.behaviors[b];
        let doa = eval.map(|e| e.doas[b]);
        let skipped = doa.is_some_and(|d| !behavior.runs_at(d));
        let (fill, stroke, rx) = match node.level {
            Some(_) => ("#dbe9f6", "#1f4e79", 10.0),
            None => ("#fff1d0", "#8a5a00", 2.0),
        };
        let kind = if node.level.is_some() { "composite" } else { "primitive" };
        let _ = writeln!(
            s,
            r#"<g class="behavior {kind}{}" data-name="{}"{}>"#,
            if skipped { " skipped" } else { "" },
            escape(&node.name),
            if skipped { r#" opacity="0.5""# } else { "" }
        );
        let _ = writeln!(
            s,
            r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{box_h:.0}" rx="{rx}" fill="{fill}" stroke="{stroke}" stroke-width="{}"{}/>"#,
            node.width,
            if b == 0 { 2.5 } else { 1.5 },
            if skipped { r#" stroke-dasharray="5,3""# } else { "" }
        );
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-weight="bold" fill="#111">{}</text>"##,
            node.x,
            y + 18.0,
            escape(&node.name)
        );
        let second = match &node.level {
            Some(level) => format!("level {level}"),
            None => "primitive".to_string(),
        };
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12" fill="#444">{}</text>"##,
            node.x,
            y + 35.0,
            escape(&second)
        );
        if let (Some(e), Some(d)) = (eval, doa) {
            let bar_w = node.width - 20.0;
            let filled = bar_w * d.clamp(0.0, 1.0);
            let _ = writeln!(
                s,
                r##"<rect x="{:.1}" y="{:.1}" width="{bar_w:.1}" height="7" fill="#ffffff" stroke="#999" stroke-width="0.5"/><rect class="doa" data-doa="{}" data-full="{bar_w:.1}" x="{:.1}" y="{:.1}" width="{filled:.1}" height="7" fill="#2b7a3d"/>"##,
                x + 10.0,
                y + 44.0,
                super::short(d),
                x + 10.0,
                y + 44.0
            );
            let p = e.priorities[b];
            let label = if p.is_nan() {
                format!("DOA {}", super::short(d))
            } else {
                format!("DOA {} · priority {}", super::short(d), super::short(p))
            };
            let _ = writeln!(
                s,
                r##"<text class="doa-label" x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11" fill="#222">{label}</text>"##,
                node.x,
                y + 62.0
            );
        }
        s.push_str("</g>\n");
    }
    s.push_str(&tail);
    s.push_str("</svg>\n");
    Ok(s)
}

/// The behaviors as nodes: children (ruleset order), parents, and rows — a composite on the row
/// of its longest path from the root, every primitive on the bottom row.
fn nodes(plan: &Plan, annotated: bool) -> Vec<Node> {
    // "DOA 0.1234 · priority 0.1234" fits a box this wide.
    let least = if annotated { 190.0 } else { 120.0 };
    let mut nodes: Vec<Node> = plan
        .behaviors
        .iter()
        .map(|b| {
            let level = b.level().map(str::to_string);
            let children = b.children().into_iter().map(|c| c as usize).collect();
            let lines = [b.name.len() as f64 * 1.08, level.as_ref().map_or(9.0, |l| 6.0 + l.len() as f64)];
            let width = (lines[0].max(lines[1]) * CHAR + 24.0).max(least);
            Node {
                name: b.name.clone(),
                level,
                children,
                parents: b.parents.iter().map(|p| *p as usize).collect(),
                via: Vec::new(),
                up: Vec::new(),
                down: Vec::new(),
                dummy: false,
                row: 0,
                width,
                x: 0.0,
            }
        })
        .collect();
    // Parents come before children in plan order, so one pass finds the longest paths.
    for b in 0..nodes.len() {
        let row = nodes[b].parents.iter().map(|p| nodes[*p].row + 1).max().unwrap_or(0);
        nodes[b].row = row;
    }
    let bottom = nodes.iter().filter(|n| n.level.is_some()).map(|n| n.row + 1).max().unwrap_or(0);
    for n in nodes.iter_mut().filter(|n| n.level.is_none()) {
        n.row = bottom;
    }
    // A dummy on every row an edge crosses; the layout's neighbours along each edge.
    for p in 0..nodes.len() {
        for c in nodes[p].children.clone() {
            let mut hops = vec![p];
            for row in nodes[p].row + 1..nodes[c].row {
                hops.push(nodes.len());
                nodes.push(Node {
                    name: String::new(),
                    level: None,
                    children: Vec::new(),
                    parents: Vec::new(),
                    via: Vec::new(),
                    up: Vec::new(),
                    down: Vec::new(),
                    dummy: true,
                    row,
                    width: 12.0,
                    x: 0.0,
                });
            }
            hops.push(c);
            for w in hops.windows(2) {
                nodes[w[0]].down.push(w[1]);
                nodes[w[1]].up.push(w[0]);
            }
            nodes[p].via.push(hops[1..hops.len() - 1].to_vec());
        }
    }
    nodes
}

/// The rows, each ordered left to right: first as a depth-first walk from the root meets the
/// boxes and dummies, then by barycentre sweeps over the layout's neighbours (stable sorts:
/// ties keep their order).
fn order(nodes: &mut [Node]) -> Vec<Vec<usize>> {
    let count = nodes.iter().map(|n| n.row).max().unwrap_or(0) + 1;
    let mut rows: Vec<Vec<usize>> = vec![Vec::new(); count];
    let mut seen = vec![false; nodes.len()];
    let mut stack = vec![0usize];
    while let Some(b) = stack.pop() {
        if std::mem::replace(&mut seen[b], true) {
            continue;
        }
        rows[nodes[b].row].push(b);
        stack.extend(nodes[b].down.iter().rev().filter(|c| !seen[**c]));
    }
    for (b, s) in seen.iter().enumerate() {
        if !s {
            rows[nodes[b].row].push(b);
        }
    }
    let mean = |xs: Vec<f64>| (!xs.is_empty()).then(|| xs.iter().sum::<f64>() / xs.len() as f64);
    for _ in 0..4 {
        for r in (1..count).chain((0..count.saturating_sub(1)).rev()) {
            place(nodes, &rows);
            let key: Vec<f64> = rows[r]
                .iter()
                .map(|&b| {
                    let n = &nodes[b];
                    let up = mean(n.up.iter().map(|p| nodes[*p].x).collect());
                    let down = mean(n.down.iter().map(|c| nodes[*c].x).collect());
                    if r > 0 { up.or(down) } else { down }.unwrap_or(n.x)
                })
                .collect();
            let mut idx: Vec<usize> = (0..rows[r].len()).collect();
            idx.sort_by(|a, b| key[*a].total_cmp(&key[*b]));
            rows[r] = idx.iter().map(|i| rows[r][*i]).collect();
        }
    }
    place(nodes, &rows);
    rows
}

/// Sets every box's centre: rows centred on the widest. Returns the widest row's width.
fn place(nodes: &mut [Node], rows: &[Vec<usize>]) -> f64 {
    let widths: Vec<f64> = rows
        .iter()
        .map(|row| {
            row.iter().map(|b| nodes[*b].width).sum::<f64>() + BOX_GAP * row.len().saturating_sub(1) as f64
        })
        .collect();
    let widest = widths.iter().copied().fold(520.0, f64::max);
    for (row, w) in rows.iter().zip(&widths) {
        let mut x = MARGIN + (widest - w) / 2.0;
        for &b in row {
            nodes[b].x = x + nodes[b].width / 2.0;
            x += nodes[b].width + BOX_GAP;
        }
    }
    widest
}

/// The seed's weight glyph: a circle with its lower half filled, centred at (`x`, `y`).
fn weight_circle(s: &mut String, x: f64, y: f64) {
    let _ = writeln!(
        s,
        r##"<circle class="weight" cx="{x:.1}" cy="{y:.1}" r="{CIRCLE}" fill="#ffffff" stroke="#555"/><path d="M{:.1},{y:.1} A{CIRCLE},{CIRCLE} 0 0 0 {:.1},{y:.1} Z" fill="#555" stroke="none"/>"##,
        x - CIRCLE,
        x + CIRCLE
    );
}

/// Draws a legend's mark at (x, y).
type Glyph = Box<dyn Fn(f64, f64) -> String>;

/// The legend from `y` down, wrapped to `width`; returns the last line's `y`.
fn legend(s: &mut String, y: f64, width: f64, annotated: bool) -> f64 {
    let rect = |fill: &'static str, stroke: &'static str, rx: f64, dash: &'static str| {
        move |x: f64, y: f64| {
            format!(
                r#"<rect x="{x:.1}" y="{:.1}" width="20" height="13" rx="{rx}" fill="{fill}" stroke="{stroke}"{dash}/>"#,
                y - 7.0
            )
        }
    };
    let circle = |x: f64, y: f64| {
        let mut glyph = String::new();
        weight_circle(&mut glyph, x + 10.0, y - 1.0);
        glyph
    };
    let bar = |x: f64, y: f64| {
        format!(r##"<rect x="{x:.1}" y="{:.1}" width="20" height="7" fill="#2b7a3d"/>"##, y - 4.0)
    };
    let mut items: Vec<(Glyph, &str)> = vec![
        (Box::new(rect("#dbe9f6", "#1f4e79", 4.0, "")), "composite (the level it runs at)"),
        (Box::new(rect("#fff1d0", "#8a5a00", 1.0, "")), "primitive"),
        (Box::new(circle), "the weight (DOA) a composite gives a child"),
    ];
    if annotated {
        items.push((Box::new(bar), "final DOA"));
        items.push((
            Box::new(rect("#ffffff", "#777", 1.0, r#" stroke-dasharray="5,3""#)),
            "skipped (below its threshold)",
        ));
    }
    let _ = writeln!(s, r##"<g class="legend" font-size="12" fill="#333">"##);
    let (mut x, mut y) = (MARGIN, y);
    for (glyph, text) in items {
        let w = 26.0 + text.chars().count() as f64 * 6.2;
        if x > MARGIN && x + w > width - MARGIN {
            (x, y) = (MARGIN, y + LEGEND_LINE);
        }
        s.push_str(&glyph(x, y));
        let _ = writeln!(s, r#"<text x="{:.1}" y="{:.1}">{text}</text>"#, x + 26.0, y + 4.0);
        x += w + 22.0;
    }
    s.push_str("</g>\n");
    y
}

/// "at NAME=VALUE, …" wrapped to the picture's width.
fn caption_lines(eval: &Evaluation, width: f64) -> Vec<String> {
    let per_line = ((width - 2.0 * MARGIN) / 6.8).max(40.0) as usize;
    let mut lines = vec!["at".to_string()];
    for (k, (name, v)) in eval.inputs.iter().enumerate() {
        let item = format!("{name}={}{}", super::short(*v), if k + 1 < eval.inputs.len() { "," } else { "" });
        let last = lines.last_mut().unwrap();
        if last.len() + 1 + item.len() > per_line && last.len() > 2 {
            lines.push(item);
        } else {
            last.push(' ');
            last.push_str(&item);
        }
    }
    lines
}
