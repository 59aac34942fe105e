//! An SVG picture of an episode: obstacles, hazards, the goal and every agent's path, seen from
//! above (3-D worlds are projected onto the ground plane; height is not drawn), with a legend
//! and a scale bar. Obstacles are drawn where they start (a moving one with an arrow of its
//! velocity over 10 steps). The episode replay (`fzb::replay`) draws its world with this picture
//! and moves the agents over it through the `data-view` transform of the root element.

use std::fmt::Write;

use super::TraceRow;
use super::constants::{GOAL_RADIUS, TEAM_GOAL_RADIUS};
use super::env::Environment;

/// One colour per agent (agent `i` has `COLORS[i % 8]`).
pub const COLORS: [&str; 8] =
    ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f"];

/// World units to picture pixels: `px = (x − x0 + margin) · scale`, `py = (y1 − y + margin) ·
/// scale` (world y grows north, SVG y down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub x0: f64,
    pub y1: f64,
    pub margin: f64,
    pub scale: f64,
    /// The world's size in pixels.
    pub width: f64,
    pub height: f64,
}

impl View {
    /// A square-pixel view of everything in `env` and on the paths, 800 px on its longer side.
    pub fn new(env: &Environment, paths: &[Vec<(f64, f64)>]) -> View {
        let mut pts: Vec<(f64, f64, f64)> = Vec::new();
        pts.extend(env.obstacles.iter().map(|o| (o.position[0], o.position[1], o.radius)));
        pts.extend(env.hazards.iter().map(|h| (h.position[0], h.position[1], hazard_radius(h.strength))));
        pts.extend(env.goal.iter().map(|g| (g[0], g[1], goal_radius(env))));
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
        let scale = 800.0 / w.max(h);
        View { x0, y1, margin, scale, width: w * scale, height: h * scale }
    }

    pub fn px(&self, x: f64) -> f64 {
        (x - self.x0 + self.margin) * self.scale
    }

    pub fn py(&self, y: f64) -> f64 {
        (self.y1 - y + self.margin) * self.scale
    }
}

/// The drawn radius of a hazard of `strength`.
pub fn hazard_radius(strength: f64) -> f64 {
    1.0 + strength.sqrt()
}

/// The radius within which the goal is reached: the agent's centre, or a team's mean position.
pub fn goal_radius(env: &Environment) -> f64 {
    if env.agents.len() > 1 { TEAM_GOAL_RADIUS } else { GOAL_RADIUS }
}

/// Every agent's path (x, y) in `trace`.
pub fn paths(env: &Environment, trace: &[TraceRow]) -> Vec<Vec<(f64, f64)>> {
    let agents = env.agents.len();
    let mut paths: Vec<Vec<(f64, f64)>> = vec![Vec::new(); agents];
    for r in trace {
        if r.agent < agents {
            paths[r.agent].push((r.position[0], r.position[1]));
        }
    }
    paths
}

/// The largest of 1, 2, 5 × 10ᵏ world units at most `most` long (a scale bar's length).
pub fn scale_length(most: f64) -> f64 {
    if !(most.is_finite() && most > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(most.log10().floor());
    [5.0, 2.0, 1.0].into_iter().map(|m| m * p).find(|l| *l <= most).unwrap_or(p)
}

/// The picture of `env` with the agents' paths from `trace`; `caption` goes under it.
pub fn render(env: &Environment, trace: &[TraceRow], caption: &str) -> String {
    let paths = paths(env, trace);
    let v = View::new(env, &paths);
    let mut foot = String::new();
    let last = footer(&mut foot, &v, env);
    let (w, h) = (v.width, last + 34.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" data-view="{} {} {} {}">"#,
        v.x0, v.y1, v.margin, v.scale
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#ffffff"/>"##);
    for o in &env.obstacles {
        let (cx, cy) = (v.px(o.position[0]), v.py(o.position[1]));
        let _ = writeln!(
            s,
            r##"<circle class="obstacle" cx="{cx:.2}" cy="{cy:.2}" r="{:.2}" fill="#d62728" fill-opacity="0.55"/>"##,
            o.radius * v.scale
        );
        if o.velocity[0] != 0.0 || o.velocity[1] != 0.0 {
            let _ = writeln!(
                s,
                r##"<line x1="{cx:.2}" y1="{cy:.2}" x2="{:.2}" y2="{:.2}" stroke="#8b0000" stroke-width="1.5"/>"##,
                v.px(o.position[0] + 10.0 * o.velocity[0]),
                v.py(o.position[1] + 10.0 * o.velocity[1])
            );
        }
    }
    for hz in &env.hazards {
        let _ = writeln!(
            s,
            r##"<circle class="hazard" cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#ffd700" fill-opacity="0.5" stroke="#b8860b"/>"##,
            v.px(hz.position[0]),
            v.py(hz.position[1]),
            hazard_radius(hz.strength) * v.scale
        );
    }
    if let Some(g) = env.goal {
        let _ = writeln!(
            s,
            r##"<circle class="goal" cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#2ca02c" fill-opacity="0.35" stroke="#1a661a"/>"##,
            v.px(g[0]),
            v.py(g[1]),
            goal_radius(env) * v.scale
        );
    }
    for (i, path) in paths.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let points: Vec<String> =
            path.iter().map(|&(x, y)| format!("{:.2},{:.2}", v.px(x), v.py(y))).collect();
        let _ = writeln!(
            s,
            r#"<polyline class="path" data-agent="{i}" points="{}" fill="none" stroke="{color}" stroke-width="2"/>"#,
            points.join(" ")
        );
        if let (Some(first), Some(last)) = (path.first(), path.last()) {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="4" fill="{color}"/>"#,
                v.px(first.0),
                v.py(first.1)
            );
            let _ = writeln!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="8" height="8" fill="{color}"/>"#,
                v.px(last.0) - 4.0,
                v.py(last.1) - 4.0
            );
        }
    }
    s.push_str(&foot);
    let _ = writeln!(
        s,
        r##"<text x="8" y="{:.0}" font-size="14" fill="#333">{}</text>"##,
        last + 26.0,
        caption.replace('&', "&amp;").replace('<', "&lt;")
    );
    s.push_str("</svg>\n");
    s
}

/// The legend (what each mark is) in rows under the world, wrapped to its width, and a scale
/// bar in the world's lower right corner; returns the `y` of the legend's last row.
fn footer(s: &mut String, v: &View, env: &Environment) -> f64 {
    let mut y = v.height + 20.0;
    let _ = writeln!(s, r##"<g class="legend" font-size="12" fill="#333">"##);
    let mut x = 8.0;
    let mut item = |s: &mut String, glyph: &dyn Fn(f64, f64) -> String, text: &str| {
        let w = 24.0 + text.chars().count() as f64 * 6.3;
        if x > 8.0 && x + w > v.width {
            (x, y) = (8.0, y + 20.0);
        }
        s.push_str(&glyph(x, y));
        let _ = writeln!(s, r#"<text x="{:.1}" y="{:.1}">{text}</text>"#, x + 24.0, y + 4.0);
        x += w + 16.0;
    };
    let path = |x: f64, y: f64| {
        let c = COLORS[0];
        format!(
            r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{c}" stroke-width="2"/><circle cx="{x:.1}" cy="{y:.1}" r="3" fill="{c}"/><rect x="{:.1}" y="{:.1}" width="7" height="7" fill="{c}"/>"#,
            x + 14.0,
            x + 12.0,
            y - 3.5
        )
    };
    let agents = if env.agents.len() > 1 {
        "agent paths (a colour each): start ●, end ■"
    } else {
        "path: start ●, end ■"
    };
    item(s, &path, agents);
    let disc = |fill: &'static str, opacity: f64, stroke: &'static str| {
        move |x: f64, y: f64| {
            format!(
                r#"<circle cx="{:.1}" cy="{y:.1}" r="7" fill="{fill}" fill-opacity="{opacity}" stroke="{stroke}"/>"#,
                x + 8.0
            )
        }
    };
    if !env.obstacles.is_empty() {
        let moving = env.obstacles.iter().any(|o| o.velocity[0] != 0.0 || o.velocity[1] != 0.0);
        let text =
            if moving { "obstacle (where it starts; line: its motion over 10 steps)" } else { "obstacle" };
        item(s, &disc("#d62728", 0.55, "none"), text);
    }
    if !env.hazards.is_empty() {
        item(s, &disc("#ffd700", 0.5, "#b8860b"), "hazard");
    }
    if env.goal.is_some() {
        let text = if env.agents.len() > 1 { "goal (reached when the team's mean is in it)" } else { "goal" };
        item(s, &disc("#2ca02c", 0.35, "#1a661a"), text);
    }
    s.push_str("</g>\n");
    let len = scale_length(v.width / 5.0 / v.scale);
    let (bar, right, bottom) = (len * v.scale, v.width - 12.0, v.height - 10.0);
    let _ = writeln!(
        s,
        r##"<g class="scale" font-size="12" fill="#333"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="30" fill="#ffffff" fill-opacity="0.8"/><path d="M{:.1},{:.1} v6 h{bar:.1} v-6" fill="none" stroke="#333" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{} units</text></g>"##,
        right - bar - 8.0,
        bottom - 22.0,
        bar + 16.0,
        right - bar,
        bottom - 2.0,
        right - bar / 2.0,
        bottom - 8.0,
        crate::plot::short(len)
    );
    y
}

#[cfg(test)]
mod tests {
    use super::scale_length;

    #[test]
    fn scale_bars_are_round_and_fit() {
        assert_eq!(scale_length(37.0), 20.0);
        assert_eq!(scale_length(50.0), 50.0);
        assert_eq!(scale_length(9.99), 5.0);
        assert_eq!(scale_length(0.3), 0.2);
        assert_eq!(scale_length(f64::NAN), 1.0);
    }
}
