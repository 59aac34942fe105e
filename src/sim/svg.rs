//! An SVG picture of an episode: obstacles, hazards, the goal and every agent's path, seen from
//! above (3-D worlds are projected onto the ground plane; height is not drawn).

use std::fmt::Write;

use super::TraceRow;
use super::env::Environment;

const COLORS: [&str; 8] =
    ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f"];

/// The picture of `env` with the agents' paths from `trace`; `caption` goes under it.
pub fn render(env: &Environment, trace: &[TraceRow], caption: &str) -> String {
    let agents = env.agents.len();
    let mut paths: Vec<Vec<(f64, f64)>> = vec![Vec::new(); agents];
    for r in trace {
        if r.agent < agents {
            paths[r.agent].push((r.position[0], r.position[1]));
        }
    }
    // Bounds over everything drawn, with a margin.
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    pts.extend(env.obstacles.iter().map(|o| (o.position[0], o.position[1], o.radius)));
    pts.extend(env.hazards.iter().map(|h| (h.position[0], h.position[1], 2.0)));
    pts.extend(env.goal.iter().map(|g| (g[0], g[1], 3.0)));
    pts.extend(paths.iter().flatten().map(|&(x, y)| (x, y, 1.0)));
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for (x, y, r) in &pts {
        x0 = x0.min(x - r);
        y0 = y0.min(y - r);
        x1 = x1.max(x + r);
        y1 = y1.max(y + r);
    }
    if pts.is_empty() {
        (x0, y0, x1, y1) = (-10.0, -10.0, 10.0, 10.0);
    }
    let margin = 5.0;
    let (w, h) = (x1 - x0 + 2.0 * margin, y1 - y0 + 2.0 * margin);
    let size = 800.0;
    let scale = size / w.max(h);
    // World y grows north; SVG y grows down.
    let px = |x: f64| (x - x0 + margin) * scale;
    let py = |y: f64| (y1 - y + margin) * scale;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.0} {:.0}" font-family="sans-serif">"#,
        w * scale,
        h * scale + 30.0,
        w * scale,
        h * scale + 30.0
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    for o in &env.obstacles {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#d62728" fill-opacity="0.55"/>"##,
            px(o.position[0]),
            py(o.position[1]),
            o.radius * scale
        );
    }
    for hz in &env.hazards {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#ffd700" fill-opacity="0.5" stroke="#b8860b"/>"##,
            px(hz.position[0]),
            py(hz.position[1]),
            (1.0 + hz.strength.sqrt()) * scale
        );
    }
    if let Some(g) = env.goal {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#2ca02c" fill-opacity="0.7"/>"##,
            px(g[0]),
            py(g[1]),
            super::constants::GOAL_RADIUS * scale
        );
    }
    for (i, path) in paths.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let points: Vec<String> = path.iter().map(|&(x, y)| format!("{:.2},{:.2}", px(x), py(y))).collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="2"/>"#,
            points.join(" ")
        );
        if let (Some(first), Some(last)) = (path.first(), path.last()) {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="4" fill="{color}"/>"#,
                px(first.0),
                py(first.1)
            );
            let _ = writeln!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="8" height="8" fill="{color}"/>"#,
                px(last.0) - 4.0,
                py(last.1) - 4.0
            );
        }
    }
    let _ = writeln!(
        s,
        r##"<text x="8" y="{:.0}" font-size="14" fill="#333">{}</text>"##,
        h * scale + 20.0,
        caption.replace('&', "&amp;").replace('<', "&lt;")
    );
    s.push_str("</svg>\n");
    s
}
