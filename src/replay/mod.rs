//! The episode replay (issue 18, item 4; `fzb simulate … --html OUT.html`): one self-contained,
//! offline HTML page — inline CSS, JS and SVG, no network — that replays an episode: the world
//! and every agent's path (`sim::svg`'s picture, with the agents moved over it), a step slider
//! and a play button, each behavior's DOA and each priority over time as bars and lines (and in
//! `fzb plot`'s picture of the hierarchy), and the sensor values of the selected agent.
//!
//! [`record`] runs the one episode loop through `sim::run_observed`, copying the engine's DOAs and
//! priorities after every decision, so a recorded episode is the episode `fzb simulate` scores
//! (same steps, same reward). [`page`] writes the recording as
//! JSON into `page.html` (numbers to 4 significant digits, positions to 0.01 units). Step `t`
//! of the page is row `t` of `fzb simulate --trace`: the positions after step `t`, and the
//! sensors, DOAs and commands of the decision that led there (step 0 is the start, before any
//! decision). The page honours `#step=N&agent=K` through the same function the slider calls.

use serde_json::{Value, json};

use crate::plan::Plan;
use crate::plot::{Evaluation, hierarchy_svg};
use crate::sim::wiring::{MOTORS, sensor_index};
use crate::sim::{self, Controller, Environment, Episode, Task, TraceRow};

const TEMPLATE: &str = include_str!("page.html");

/// An episode with every decision's DOAs and priorities.
#[derive(Clone, Debug)]
pub struct Recording {
    pub task: Task,
    pub env: Environment,
    pub plan: Plan,
    pub episode: Episode,
    /// Every agent's state at every step (as `fzb simulate --trace` writes it).
    pub trace: Vec<TraceRow>,
    /// Final DOA of every behavior at every decision: `[(step · agents + agent) · behaviors + b]`.
    pub doas: Vec<f64>,
    /// Priority of every behavior at every decision (NaN where it has none), the same layout.
    pub priorities: Vec<f64>,
}

/// Runs `plan` on `task` in `env` and records the episode.
pub fn record(plan: &Plan, task: Task, env: &Environment) -> Result<Recording, String> {
    let mut controller = Controller::new(plan.clone())?;
    let (mut doas, mut priorities) = (Vec::new(), Vec::new());
    let mut trace = Vec::new();
    let episode = sim::run_observed(&mut controller, task, env, Some(&mut trace), &mut |engine| {
        doas.extend_from_slice(engine.doas());
        priorities.extend_from_slice(engine.priorities());
    })?;
    Ok(Recording { task, env: env.clone(), plan: plan.clone(), episode, trace, doas, priorities })
}

/// `v` to 4 significant digits (`null` when not finite), an integer when it is one.
fn sig4(v: f64) -> Value {
    if !v.is_finite() {
        return Value::Null;
    }
    let r: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    whole_or(r)
}

/// `v` to 0.01 (`null` when not finite).
fn hundredths(v: f64) -> Value {
    if !v.is_finite() {
        return Value::Null;
    }
    whole_or((v * 100.0).round() / 100.0)
}

fn whole_or(r: f64) -> Value {
    if r == r.trunc() && r.abs() < 1e15 { json!(r as i64) } else { json!(r) }
}

/// The page's data: the hierarchy, the sensors and motors with their universes, the step
/// rewards and every agent's series (positions, headings, DOAs, priorities, sensors, commands).
pub fn data(rec: &Recording, title: &str) -> Value {
    let plan = &rec.plan;
    let agents = rec.env.agents.len();
    let steps = rec.episode.steps;
    let nb = plan.behaviors.len();
    let behaviors: Vec<Value> = plan
        .behaviors
        .iter()
        .map(|b| {
            let (level, children) = (b.level(), b.children());
            json!({
                "name": b.name, "level": level, "children": children, "parents": b.parents,
                "threshold": b.threshold, "priority": b.priority.is_some(),
            })
        })
        .collect();
    // The sensors the hierarchy reads, then the motor commands it writes.
    let sensors: Vec<(String, usize, f64, f64)> = plan
        .inputs
        .iter()
        .filter_map(|v| {
            let var = plan.var(*v);
            sensor_index(&var.name).map(|i| (var.name.clone(), i, var.min, var.max))
        })
        .collect();
    let motors: Vec<(String, usize, f64, f64)> = MOTORS
        .iter()
        .enumerate()
        .filter_map(|(k, m)| {
            plan.outputs.iter().find(|v| plan.var(**v).name == *m).map(|v| {
                let var = plan.var(*v);
                (var.name.clone(), k, var.min, var.max)
            })
        })
        .collect();
    let rows = |a: usize| rec.trace.iter().filter(move |r| r.agent == a);
    let series: Vec<Value> = (0..agents)
        .map(|a| {
            let decision = |t: usize, b: usize, of: &[f64]| of.get((t * agents + a) * nb + b).copied();
            let per_behavior = |of: &[f64], only: &dyn Fn(usize) -> bool| -> Vec<Value> {
                (0..nb)
                    .map(|b| {
                        if !only(b) {
                            return Value::Null;
                        }
                        Value::Array((0..steps).map(|t| decision(t, b, of).map_or(Value::Null, sig4)).collect())
                    })
                    .collect()
            };
            let has_priority = |b: usize| plan.behaviors[b].priority.is_some();
            json!({
                "x": rows(a).map(|r| hundredths(r.position[0])).collect::<Vec<_>>(),
                "y": rows(a).map(|r| hundredths(r.position[1])).collect::<Vec<_>>(),
                "heading": rows(a).map(|r| sig4(r.yaw)).collect::<Vec<_>>(),
                "doa": per_behavior(&rec.doas, &|_| true),
                "priority": per_behavior(&rec.priorities, &has_priority),
                // Row 0 is the start: no decision yet, so no sensors or commands.
                "sensors": sensors.iter().map(|(_, i, _, _)| rows(a).skip(1).map(|r| sig4(r.sensors[*i])).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "commands": motors.iter().map(|(_, k, _, _)| rows(a).skip(1).map(|r| sig4(r.commands[*k])).collect::<Vec<_>>()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let reward: Vec<Value> =
        rec.trace.iter().filter(|r| r.agent == 0).skip(1).map(|r| sig4(r.reward)).collect();
    let named = |list: &[(String, usize, f64, f64)]| -> Vec<Value> {
        list.iter().map(|(n, _, lo, hi)| json!({"name": n, "min": sig4(*lo), "max": sig4(*hi)})).collect()
    };
    json!({
        "title": title,
        "task": rec.task.name(),
        "env": rec.env.name,
        "hierarchy": plan.hierarchy,
        "outcome": rec.episode.outcome.as_str(),
        "steps": steps,
        "reward": sig4(rec.episode.reward),
        "agents": agents,
        "colors": sim::svg::COLORS,
        "palette": crate::chart::PALETTE,
        "behaviors": behaviors,
        "sensors": named(&sensors),
        "motors": named(&motors),
        "rewards": reward,
        "series": series,
    })
}

/// The replay page of `rec`; `title` heads it.
pub fn page(rec: &Recording, title: &str) -> String {
    let world = sim::svg::render(&rec.env, &rec.trace, title);
    // The hierarchy's picture with room for DOAs; the page fills them in at every step.
    let blank = Evaluation {
        inputs: Vec::new(),
        doas: vec![0.0; rec.plan.behaviors.len()],
        priorities: rec
            .plan
            .behaviors
            .iter()
            .map(|b| if b.priority.is_some() { 0.0 } else { f64::NAN })
            .collect(),
    };
    let tree = hierarchy_svg(&rec.plan, Some(&blank)).unwrap_or_default();
    // Inside <script>, `</` would end the element; JSON allows `<\/` for it.
    let data = data(rec, title).to_string().replace("</", "<\\/");
    let title = title.replace('&', "&amp;").replace('<', "&lt;");
    fill(
        TEMPLATE,
        &[
            ("{{TITLE}}", &title),
            ("{{TITLE}}", &title),
            ("{{WORLD}}", &world),
            ("{{HIERARCHY}}", &tree),
            ("{{DATA}}", &data),
        ],
    )
}

/// `template` with each marker, in order, replaced by its text (markers inside the texts stay).
fn fill(template: &str, parts: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(template.len() + parts.iter().map(|p| p.1.len()).sum::<usize>());
    let mut rest = template;
    for (marker, text) in parts {
        if let Some(at) = rest.find(marker) {
            out.push_str(&rest[..at]);
            out.push_str(text);
            rest = &rest[at + marker.len()..];
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::{fill, hundredths, sig4};
    use serde_json::json;

    #[test]
    fn numbers_are_rounded_for_the_page() {
        assert_eq!(sig4(0.123456), json!(0.1235));
        assert_eq!(sig4(-1.23456), json!(-1.235));
        assert_eq!(sig4(1.0), json!(1));
        assert_eq!(sig4(12346.0), json!(12350));
        assert_eq!(sig4(f64::NAN), serde_json::Value::Null);
        assert_eq!(hundredths(12.3456), json!(12.35));
        assert_eq!(sig4(0.0).to_string(), "0");
    }

    #[test]
    fn markers_are_filled_in_order_and_once() {
        assert_eq!(fill("a{{X}}b{{Y}}c", &[("{{X}}", "{{Y}}"), ("{{Y}}", "2")]), "a{{Y}}b2c");
    }
}
