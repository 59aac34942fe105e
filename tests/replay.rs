//! `fzb simulate … --html OUT.html` (issue 18, item 4): the episode replay. The recording is the
//! scored episode; the page is one offline file, the same bytes for the same episode; and in a
//! real browser (Debian's headless Chromium) the page shows, at a step given by `#step=N` — the
//! path the slider takes — the DOAs that the plan gives the sensors of that step in the trace,
//! evaluated here independently of the recording, in its bars and in its picture of the
//! hierarchy. Screenshots at two steps are written to
//! `target/tmp/replay/` for a person to look at. The browser test is skipped (visibly) without
//! `chromium`, unless `FZB_REQUIRE_CHROMIUM=1`.

use std::path::{Path, PathBuf};
use std::process::Command;

use fzb::engine::Engine;
use fzb::plan::Plan;
use fzb::sim::{self, Controller, Environment, Task};

mod common;
use common::fzb;

const FILE: &str = "examples/flocking_ca_gs_ra.fzb";
const TASK: &str = "flocking-ca-gs-ra-2d";
const ENV: &str = "data/envs/flocking-ca-gs-ra-2d/flocking-ca-gs-ra-2d-05.json";

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn example(path: &str) -> Plan {
    let bytes = std::fs::read(root(path)).unwrap();
    let checked = fzb::check(path, &fzb::MemoryFiles::default().with(path, bytes));
    fzb::plan::compile_named(checked.model.as_ref().unwrap(), &checked.sources, None).unwrap()
}

fn env() -> Environment {
    Environment::from_json(&std::fs::read_to_string(root(ENV)).unwrap()).unwrap()
}

fn ok(args: &[&str]) -> String {
    let o = fzb(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !err.contains("panicked"), "fzb {args:?}: {err}");
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh scratch directory under cargo's per-target temp dir (kept for a person to look at).
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_recording_is_the_scored_episode() {
    let (plan, task, env) = (example(FILE), Task::parse(TASK).unwrap(), env());
    let rec = fzb::replay::record(&plan, task, &env).unwrap();
    let mut trace = Vec::new();
    let plain =
        sim::run_episode(&mut Controller::new(plan.clone()).unwrap(), task, &env, Some(&mut trace)).unwrap();
    assert_eq!(rec.episode, plain, "the hook changes nothing");
    assert_eq!(rec.trace, trace);
    let (agents, behaviors) = (env.agents.len(), plan.behaviors.len());
    assert_eq!(rec.doas.len(), plain.steps * agents * behaviors, "one DOA per behavior per decision");
    assert_eq!(rec.priorities.len(), rec.doas.len());
    assert!(rec.doas.iter().all(|d| (0.0..=1.0).contains(d)));
    assert!(rec.doas.chunks(behaviors).all(|c| c[0] == 1.0), "the root's DOA is 1");
    let distinct: std::collections::BTreeSet<u64> = rec.doas.iter().map(|d| d.to_bits()).collect();
    assert!(distinct.len() > 20, "the DOAs move over the episode");
}

#[test]
fn the_page_is_one_offline_file_and_the_same_bytes_each_time() {
    let dir = scratch("replay-offline");
    let (a, b) = (dir.join("a.html"), dir.join("b.html"));
    let line = ok(&["simulate", FILE, "--task", TASK, "--env", ENV, "--html", a.to_str().unwrap()]);
    ok(&["simulate", FILE, "--task", TASK, "--env", ENV, "--html", b.to_str().unwrap()]);
    let plain = ok(&["simulate", FILE, "--task", TASK, "--env", ENV]);
    assert_eq!(line, plain, "--html does not change the episode");
    let page = std::fs::read_to_string(&a).unwrap();
    assert_eq!(page, std::fs::read_to_string(&b).unwrap(), "deterministic");
    assert!(page.starts_with("<!doctype html>") && page.trim_end().ends_with("</html>"));
    // Nothing is fetched: no external scripts, styles, images or fonts; the only URL is the SVG
    // namespace (a name, never loaded).
    for bad in ["src=", "href=", "<link", "@import", "url(", "//cdn", "fetch(", "XMLHttpRequest"] {
        assert!(!page.contains(bad), "the page contains `{bad}`");
    }
    let urls: Vec<&str> =
        page.match_indices("http").map(|(i, _)| &page[i..(i + 26).min(page.len())]).collect();
    assert!(urls.iter().all(|u| u.starts_with("http://www.w3.org/2000/svg")), "{urls:?}");
    // The data: rounded (no long decimals), and it names every behavior and sensor.
    let data = &page[page.find("id=\"data\">").unwrap()..page.find("</script>").unwrap()];
    // Every number has at most 4 significant digits, or (positions) at most 2 decimals.
    let value: serde_json::Value = serde_json::from_str(&data["id=\"data\">".len()..]).unwrap();
    fn numbers(v: &serde_json::Value, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Number(n) => out.push(n.to_string()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
            _ => {}
        }
    }
    let mut all = Vec::new();
    numbers(&value, &mut all);
    assert!(all.len() > 10_000, "{} numbers", all.len());
    for n in all.iter().map(|n| n.split(['e', 'E']).next().unwrap()).filter(|n| n.contains('.')) {
        let significant = n.replace(['.', '-'], "").trim_start_matches('0').len();
        let decimals = n.len() - n.find('.').unwrap() - 1;
        assert!(significant <= 4 || decimals <= 2, "`{n}` is not rounded");
    }
    let plan = example(FILE);
    for b in &plan.behaviors {
        assert!(data.contains(&format!("\"name\":\"{}\"", b.name)), "{}", b.name);
    }
    // Size: a fixed part (the page, the world picture) and a few hundred bytes per agent-step.
    let rec = fzb::replay::record(&plan, Task::parse(TASK).unwrap(), &env()).unwrap();
    let agent_steps = rec.episode.steps * rec.env.agents.len();
    assert!(page.len() < 80_000 + 400 * agent_steps, "{} bytes for {agent_steps} agent-steps", page.len());
    // The world picture (with its legend and scale bar) is inline.
    assert!(
        page.contains("<svg xmlns=") && page.contains("class=\"scale\"") && page.contains("hazard</text>")
    );
}

/// Chromium, or `None` (and the test says it skipped) when it is not installed.
fn chromium() -> Option<&'static str> {
    let found = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|c| Command::new(c).arg("--version").output().is_ok_and(|o| o.status.success()));
    if found.is_none() {
        assert!(
            std::env::var("FZB_REQUIRE_CHROMIUM").is_err(),
            "FZB_REQUIRE_CHROMIUM is set but chromium is not installed"
        );
        eprintln!(
            "SKIPPED replay_in_a_real_browser: chromium is not installed (apt-get install -y chromium)"
        );
    }
    found
}

/// Runs headless Chromium on `url` with `args` (a minute at most).
fn browse(chromium: &str, args: &[&str], url: &str) -> Vec<u8> {
    let profile = scratch(&format!("replay-profile-{}", args.len()));
    let o = Command::new("timeout")
        .arg("120")
        .arg(chromium)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--no-first-run"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .output()
        .unwrap();
    assert!(o.status.success(), "chromium {args:?} {url}: {}", String::from_utf8_lossy(&o.stderr));
    o.stdout
}

/// The DOA bars in a dumped page: `(behavior, data-value, width %)` per row, in page order.
fn doa_bars(dom: &str) -> Vec<(String, Option<f64>, f64)> {
    let attr = |tag: &str, name: &str| -> Option<String> {
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        Some(tag[at..at + tag[at..].find('"')?].to_string())
    };
    dom.match_indices("<div class=\"brow")
        .map(|(i, _)| {
            let row = &dom[i..];
            let head = &row[..row.find('>').unwrap()];
            let at = row.find("class=\"fill doa\"").unwrap();
            let start = row[..at].rfind('<').unwrap();
            let tag = &row[start..start + row[start..].find('>').unwrap()];
            let value = attr(tag, "data-value").unwrap();
            let style = attr(tag, "style").unwrap();
            let width = style.trim_start_matches("width:").trim().trim_end_matches(';').trim_end_matches('%');
            (attr(head, "data-behavior").unwrap(), value.parse().ok(), width.parse().unwrap())
        })
        .collect()
}

/// The hierarchy picture's boxes in a dumped page: `(behavior, data-doa, bar width, full width)`.
fn tree_bars(dom: &str) -> Vec<(String, Option<f64>, f64, f64)> {
    let tree = &dom[dom.find("<section id=\"tree\"").unwrap()..];
    tree.match_indices("<g class=\"behavior")
        .map(|(i, _)| {
            let group = &tree[i..i + tree[i..].find("</g>").unwrap()];
            let at = group.find("<rect class=\"doa\"").unwrap();
            let bar = &group[at..at + group[at..].find('>').unwrap()];
            let get = |tag: &str, name: &str| {
                let key = format!(" {name}=\"");
                let from = tag.find(&key).unwrap() + key.len();
                tag[from..from + tag[from..].find('"').unwrap()].to_string()
            };
            (
                get(group, "data-name"),
                get(bar, "data-doa").parse().ok(),
                get(bar, "width").parse().unwrap(),
                get(bar, "data-full").parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn replay_in_a_real_browser() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("replay");
    let (html, csv) = (dir.join("episode.html"), dir.join("episode.csv"));
    ok(&[
        "simulate",
        FILE,
        "--task",
        TASK,
        "--env",
        ENV,
        "--html",
        html.to_str().unwrap(),
        "--trace",
        csv.to_str().unwrap(),
    ]);
    // The DOAs the plan gives each step's sensors in the trace, through a fresh engine.
    let plan = example(FILE);
    let mut engine = Engine::new(plan.clone().validated().unwrap());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    // The DOAs of every agent at every step (step 0: no decision yet).
    let agents = env().agents.len();
    let mut by_agent: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new()]; agents];
    for line in lines {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        if f[col("step")] == 0.0 {
            continue;
        }
        let inputs: Vec<f64> = plan.inputs.iter().map(|v| f[col(&plan.var(*v).name)]).collect();
        engine.eval(&inputs).unwrap();
        by_agent[f[col("agent")] as usize].push(engine.doas().to_vec());
    }
    // The agent (not the first: `#agent=` is tested too) and step whose DOAs differ the most
    // from its first decision's.
    let distance = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f64>();
    let first = 1;
    let spread = |a: usize, t: usize| distance(&by_agent[a][t], &by_agent[a][first]);
    let (agent, second) = (1..agents)
        .flat_map(|a| (2..by_agent[a].len()).map(move |t| (a, t)))
        .max_by(|x, y| spread(x.0, x.1).total_cmp(&spread(y.0, y.1)))
        .unwrap();
    let expected = &by_agent[agent];
    assert!(distance(&expected[first], &expected[second]) > 0.2, "a test of two steps that differ");
    let url = |t: usize| format!("file://{}#step={t}&agent={agent}", html.display());
    let mut dumps = Vec::new();
    for t in [first, second] {
        let dom = String::from_utf8(browse(chromium, &["--dump-dom"], &url(t))).unwrap();
        assert!(dom.contains(&format!("<output id=\"step\">{t}</output>")), "the page is at step {t}");
        let bars = doa_bars(&dom);
        assert!(bars.len() >= plan.behaviors.len(), "{bars:?}");
        for (name, value, width) in &bars {
            let b = plan.behavior_named(name).unwrap() as usize;
            let want = expected[t][b];
            let value = value.unwrap_or_else(|| panic!("{name} has no DOA at step {t}"));
            assert!(
                (value - want).abs() <= 5e-4 * want.abs().max(1e-3),
                "{name} at step {t}: page {value}, engine {want}"
            );
            assert!((width - 100.0 * value).abs() < 1e-6, "{name}: the bar is {width}% for DOA {value}");
        }
        // The hierarchy's picture shows the same DOAs.
        let tree = tree_bars(&dom);
        assert_eq!(tree.len(), plan.behaviors.len(), "{tree:?}");
        for (name, value, width, full) in &tree {
            let want = expected[t][plan.behavior_named(name).unwrap() as usize];
            let value = value.unwrap_or_else(|| panic!("{name} has no DOA in the picture at step {t}"));
            assert!(
                (value - want).abs() <= 5e-4 * want.abs().max(1e-3),
                "{name} at step {t}: picture {value}, engine {want}"
            );
            assert!((width - full * value).abs() <= 0.051, "{name}: bar {width} of {full} for DOA {value}");
        }
        dumps.push(bars);
    }
    assert_ne!(dumps[0], dumps[1], "the DOA bars change with the step");
    // Step 0 is the start: no decision, empty bars.
    let start = doa_bars(&String::from_utf8(browse(chromium, &["--dump-dom"], &url(0))).unwrap());
    assert!(start.iter().all(|(_, v, w)| v.is_none() && *w == 0.0), "{start:?}");
    // Screenshots, for a person to look at (and not blank).
    let mut shots = Vec::new();
    for t in [first, second] {
        let png = dir.join(format!("step-{t}.png"));
        browse(chromium, &[&format!("--screenshot={}", png.display()), "--window-size=1400,1000"], &url(t));
        let bytes = std::fs::read(&png).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 20_000, "{} is a picture", png.display());
        eprintln!("replay screenshot: {}", png.display());
        shots.push(bytes);
    }
    assert_ne!(shots[0], shots[1], "the two steps look different");
}
