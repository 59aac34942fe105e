//! `fzb experiment plan|run|report` as a campaign uses them: a tiny spec end to end, a killed
//! campaign resumed with `--skip-completed` to the same bytes as an uninterrupted one, fan-out by
//! GNU parallel (skipped, visibly, when `parallel` is not installed, unless
//! FZB_REQUIRE_PARALLEL=1) and a run picked by a Slurm array index (`SLURM_ARRAY_TASK_ID`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn fzb_cmd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_fzb"));
    c.current_dir(env!("CARGO_MANIFEST_DIR")).env_remove("SLURM_ARRAY_TASK_ID");
    c
}

fn fzb(args: &[&str]) -> Output {
    let o = fzb_cmd().args(args).output().expect("the fzb binary runs");
    assert_ne!(o.status.code(), Some(101), "fzb panicked:\n{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "fzb failed:\n{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fzb-experiment-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A spec of two conditions × two folds, run directories and results under `dir`.
fn tiny_spec(dir: &Path, updates: u64) -> PathBuf {
    let spec = format!(
        r#"name = "tiny"
title = "CA-GS 2-D, a tiny test campaign"
tables = ["C.1", "C.13"]
folds = [0, 1]
seeds = [1]
out = "{out}"
results = "{results}"
permutations = 200

[defaults]
file = "examples/ca_gs.fzb"
behavior = "ca_gs"
task = "ca-gs-2d"
updates = {updates}
every = 100

[[condition]]
name = "Full"
method = "composite"
level = "full"

[[condition]]
name = "Small"
method = "composite"
level = "small"
"#,
        out = dir.join("runs").display(),
        results = dir.join("results").display(),
    );
    let path = dir.join("tiny.toml");
    std::fs::write(&path, spec).unwrap();
    path
}

fn run_dir(dir: &Path, id: &str) -> PathBuf {
    dir.join("runs").join("tiny").join(id)
}

/// A run file's JSON without the fields that differ between two identical runs: wall-clock and
/// CPU seconds, their segments, and whether the run was resumed.
fn without_clocks(text: &str) -> Value {
    let mut v: Value = serde_json::from_str(text).unwrap();
    for k in ["seconds", "cpu_seconds", "segments", "cpu_segments", "resumed"] {
        v.as_object_mut().unwrap().remove(k);
    }
    v
}

/// A finished run's files as bytes, the wall-clock and CPU seconds, their segments and whether it was
/// resumed (the fields that differ between two identical runs) taken out of the JSON files, and the campaign's own
/// directory `base` (in the marker's command) written as `BASE`.
fn fingerprint(base: &Path, run: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for name in [
        "curve.csv",
        "best-networks.json",
        "best-policy.csv",
        "best-ca_gs.fzb",
        "summary.json",
        "complete.json",
    ] {
        let text = std::fs::read_to_string(run.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let text = text.replace(base.to_str().unwrap(), "BASE");
        let text = if name.ends_with(".json") && name != "best-networks.json" {
            without_clocks(&text).to_string()
        } else {
            text
        };
        out.push((name.to_string(), text));
    }
    out
}

#[test]
fn a_tiny_spec_end_to_end() {
    let dir = temp("e2e");
    let spec = tiny_spec(&dir, 300);
    let spec = spec.to_str().unwrap();
    let ids = ok(&fzb(&["experiment", "plan", spec, "--ids"]));
    assert_eq!(ids, "full-f0-s1\nfull-f1-s1\nsmall-f0-s1\nsmall-f1-s1\n");
    let plan: Value =
        serde_json::from_str(&ok(&fzb(&["experiment", "plan", spec, "--format", "json"]))).unwrap();
    assert_eq!(plan[2]["id"], "small-f0-s1");
    assert_eq!(plan[2]["level"], "small");
    assert_eq!(plan[2]["command"][1], "learn");
    let text = ok(&fzb(&["experiment", "plan", spec]));
    assert!(
        text.lines().nth(1).unwrap().contains("full-f1-s1") && text.contains("fzb learn examples/ca_gs.fzb")
    );

    let o = fzb(&["experiment", "run", spec, "--all", "--jobs", "2", "--threads", "1"]);
    ok(&o);
    for id in ids.lines() {
        assert!(run_dir(&dir, id).join("complete.json").is_file(), "{id} complete");
        let kept = dir.join("results").join("tiny").join(id);
        for f in ["summary.json", "curve.csv", "complete.json"] {
            assert!(kept.join(f).is_file(), "{id}: {f} in results");
        }
        assert!(!kept.join("best-networks.json").exists(), "networks stay out of results/");
    }
    // Complete runs are not run again: an error without --skip-completed, nothing with it.
    let again = fzb(&["experiment", "run", spec, "--index", "0"]);
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("is complete"));
    let skip = fzb(&["experiment", "run", spec, "--all", "--skip-completed"]);
    assert!(
        String::from_utf8_lossy(&skip.stderr).contains("0 to do"),
        "{}",
        String::from_utf8_lossy(&skip.stderr)
    );

    let svg = dir.join("svg");
    let md = ok(&fzb(&["experiment", "report", spec, "--svg", svg.to_str().unwrap()]));
    assert!(md.contains("## CA-GS 2-D, a tiny test campaign"), "{md}");
    assert!(md.contains("| Full | 2 |") && md.contains("| Small | 2 |"), "{md}");
    assert!(
        md.contains("seed (table C.1)") && md.contains("140.7 ± 33.0") && md.contains("135.0 ± 27.0"),
        "{md}"
    );
    assert!(md.contains("| Full |") && md.contains("| 0.95 |"), "the seed's p for Full vs Small: {md}");
    assert!(md.contains("seed (table C.13)") && md.contains("| X X X |"), "{md}");
    assert!(md.contains("200 permutations"), "{md}");
    assert!(md.contains("CPU-hours over 4 of 4 runs"), "the campaign's cost: {md}");
    // Each condition's last snapshot's test reward, beside its best of run's.
    let summaries: Vec<Value> = ids
        .lines()
        .map(|id| {
            serde_json::from_str(&std::fs::read_to_string(run_dir(&dir, id).join("summary.json")).unwrap())
                .unwrap()
        })
        .collect();
    assert!(summaries.iter().all(|s| s["last_test"].is_f64()), "every RL run records it");
    assert!(md.contains("| its validation | last snapshot's test (p against best of run) |"), "{md}");
    assert_eq!(
        md.matches(" (p ").count(),
        1 + 2,
        "the header, and each condition's p against its best of run: {md}"
    );
    assert!(
        md.contains("fold means against the best of run's, Bonferroni × 2 (the conditions tested)"),
        "{md}"
    );
    for row in [
        "hand-written",
        "standing still",
        "random",
        "best constant on training",
        "best constant on test (upper bound)",
    ] {
        assert!(md.contains(&format!("| {row} (baseline) | — |")), "baseline row {row}: {md}");
    }
    let chart = std::fs::read_to_string(svg.join("tiny.svg")).unwrap();
    assert!(chart.contains("Full (2 runs)") && chart.contains("95 % band"));
    let csv = std::fs::read_to_string(svg.join("tiny.csv")).unwrap();
    assert!(csv.starts_with("condition,x,mean,low,high,runs\nfull,100,"), "{csv}");
    // Each run's best-of-run test reward is a dot, beside a line per baseline row of the report.
    let test_chart = std::fs::read_to_string(svg.join("tiny-test.svg")).unwrap();
    assert!(test_chart.contains("Full (2)") && test_chart.contains("Small (2)"), "{test_chart}");
    assert_eq!(test_chart.matches("<circle").count(), 4, "{test_chart}");
    assert!(test_chart.contains("best constant on training ("), "{test_chart}");
    assert_eq!(
        test_chart.matches("stroke-dasharray").count(),
        2 * 5,
        "a line and a legend entry per baseline"
    );
    // Each kind of baseline has its own colour (`report::BaselineKind`).
    let mut colours: Vec<&str> = test_chart
        .lines()
        .filter(|l| l.contains("stroke-dasharray"))
        .map(|l| l.split("stroke=\"").nth(1).unwrap().split('"').next().unwrap())
        .collect();
    colours.sort_unstable();
    colours.dedup();
    assert_eq!(
        colours,
        ["#000000", "#999999", "#cc79a7", "#d55e00", "#e69f00"],
        "none falls back to the palette"
    );

    // The results directory alone reports the same numbers (it holds the spec and the runs).
    let from_results =
        ok(&fzb(&["experiment", "report", dir.join("results").join("tiny").to_str().unwrap()]));
    assert_eq!(from_results, md);
    // A runs directory that lost a file but kept its marker reads the copy under results/.
    std::fs::remove_file(run_dir(&dir, "full-f0-s1").join("curve.csv")).unwrap();
    assert_eq!(ok(&fzb(&["experiment", "report", spec])), md, "falls back to results/");
    let json: Value =
        serde_json::from_str(&ok(&fzb(&["experiment", "report", spec, "--format", "json"]))).unwrap();
    let cmp = &json[0]["comparisons"][0];
    assert_eq!(
        (cmp["a"].as_str(), cmp["b"].as_str(), cmp["folds"].as_u64()),
        (Some("Full"), Some("Small"), Some(2))
    );
    assert_eq!(cmp["anova"]["Ok"]["permutations"], 200);
    // A run directory gone altogether (a fresh clone of committed results): `--skip-completed`
    // finds the run complete in results/ and does not run it again; status says where it is.
    std::fs::remove_dir_all(run_dir(&dir, "small-f1-s1")).unwrap();
    let skip = fzb(&["experiment", "run", spec, "--all", "--skip-completed"]);
    assert!(
        String::from_utf8_lossy(&skip.stderr).contains("0 to do"),
        "{}",
        String::from_utf8_lossy(&skip.stderr)
    );
    let one = fzb(&["experiment", "run", spec, "--id", "small-f1-s1", "--skip-completed"]);
    assert!(String::from_utf8_lossy(&one.stderr).contains("small-f1-s1: complete in `"), "{one:?}");
    assert!(!run_dir(&dir, "small-f1-s1").exists(), "nothing was run");
    let status = ok(&fzb(&["experiment", "status", spec]));
    assert!(status.contains("1 run is complete in the results directory only"), "{status}");
    // Several specs: each one's table, then their sums; one that cannot be read fails the
    // command, not the others' tables. JSON: one object a line.
    let missing = dir.join("missing.toml");
    let o = fzb(&["experiment", "status", spec, spec, missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(out.matches("tiny: 4 of 4 runs complete").count(), 2, "{out}");
    assert!(
        out.contains("all 2 specs: 8 of 8 runs complete, 0 running, 0 stopped midway, 0 not started; "),
        "{out}"
    );
    assert!(err.contains("missing.toml"), "{err}");
    let lines = ok(&fzb(&["experiment", "status", spec, spec, "--format", "json"]));
    let objects: Vec<Value> = lines.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(objects.len(), 2, "{lines}");
    assert_eq!(objects[0]["experiment"], "tiny");
    // Without --skip-completed the run is run again, to the same summary.
    let kept = std::fs::read_to_string(dir.join("results/tiny/small-f1-s1/summary.json")).unwrap();
    ok(&fzb(&["experiment", "run", spec, "--id", "small-f1-s1", "--threads", "1"]));
    let rerun = std::fs::read_to_string(run_dir(&dir, "small-f1-s1").join("summary.json")).unwrap();
    assert_eq!(without_clocks(&rerun), without_clocks(&kept), "the same run, bit for bit but its clocks");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_killed_campaign_resumes_to_the_same_bytes() {
    let dir = temp("resume");
    let whole = temp("whole");
    let (spec, spec_whole) = (tiny_spec(&dir, 6_000), tiny_spec(&whole, 6_000));
    ok(&fzb(&["experiment", "run", spec_whole.to_str().unwrap(), "--all", "--jobs", "2"]));

    // Kill the first run once it has saved a checkpoint, before it finishes.
    let mut child = fzb_cmd()
        .args(["experiment", "run", spec.to_str().unwrap(), "--index", "0"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let first = run_dir(&dir, "full-f0-s1");
    let started = std::time::Instant::now();
    while !first.join("checkpoint.json").is_file() {
        assert!(started.elapsed().as_secs() < 120, "no checkpoint after two minutes");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let status = || ok(&fzb(&["experiment", "status", spec.to_str().unwrap()]));
    let running = status();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !first.join("complete.json").exists(),
        "the run finished before it was killed: give it more updates"
    );
    assert!(
        running.starts_with("tiny: 0 of 4 runs complete, 1 running, 0 stopped midway, 3 not started"),
        "{running}"
    );
    assert!(running.contains("running: full-f0-s1"), "{running}");
    let stopped = status();
    assert!(
        stopped.starts_with("tiny: 0 of 4 runs complete, 0 running, 1 stopped midway, 3 not started"),
        "{stopped}"
    );
    assert!(stopped.contains("resumes them): full-f0-s1"), "{stopped}");
    assert!(stopped.contains("leaves out 4 unfinished runs"), "no run finished, so no estimate: {stopped}");

    let o = fzb(&["experiment", "run", spec.to_str().unwrap(), "--all", "--jobs", "2", "--skip-completed"]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("4 to do"));
    let done: Value = serde_json::from_str(&ok(&fzb(&[
        "experiment",
        "status",
        spec.to_str().unwrap(),
        "--format",
        "json",
    ])))
    .unwrap();
    for c in done["conditions"].as_array().unwrap() {
        assert_eq!((c["runs"].as_u64(), c["complete"].as_u64()), (Some(2), Some(2)), "{done}");
        assert_eq!(c["cpu_seconds_left"].as_f64(), Some(0.0), "{done}");
        assert!(c["cpu_seconds"].as_f64().unwrap() > 0.0, "{done}");
    }
    let marker: Value =
        serde_json::from_str(&std::fs::read_to_string(first.join("complete.json")).unwrap()).unwrap();
    assert_eq!(marker["resumed"], true, "the killed run continued from its checkpoint");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(first.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["cpu_segments"].as_array().map(Vec::len), Some(2), "{summary}");
    assert_eq!(marker["cpu_seconds"], summary["cpu_seconds"], "the marker counts both processes' CPU time");
    assert_eq!(marker["cpu_all_segments"], true);
    for id in ["full-f0-s1", "full-f1-s1", "small-f0-s1", "small-f1-s1"] {
        let (a, b) = (fingerprint(&dir, &run_dir(&dir, id)), fingerprint(&whole, &run_dir(&whole, id)));
        for ((name, x), (_, y)) in a.iter().zip(&b) {
            assert!(x == y, "{id}/{name} differs between the resumed and the uninterrupted campaign");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&whole);
}

#[test]
fn gnu_parallel_runs_the_plan_unchanged() {
    let have = Command::new("parallel").arg("--version").output().is_ok_and(|o| o.status.success());
    if !have {
        assert!(
            std::env::var("FZB_REQUIRE_PARALLEL").as_deref() != Ok("1"),
            "GNU parallel is required (FZB_REQUIRE_PARALLEL=1) but not installed"
        );
        eprintln!(
            "SKIPPED gnu_parallel_runs_the_plan_unchanged: GNU parallel is not installed (apt-get install parallel)"
        );
        return;
    }
    let dir = temp("parallel");
    let spec = tiny_spec(&dir, 200);
    let fzb_bin = env!("CARGO_BIN_EXE_fzb");
    let script = format!(
        "'{fzb_bin}' experiment plan '{s}' --ids | parallel --will-cite -j 2 '{fzb_bin}' experiment run '{s}' --id {{}} --threads 1",
        s = spec.display()
    );
    let o =
        Command::new("bash").args(["-c", &script]).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(o.status.success(), "parallel failed:\n{}", String::from_utf8_lossy(&o.stderr));
    for id in ["full-f0-s1", "full-f1-s1", "small-f0-s1", "small-f1-s1"] {
        assert!(run_dir(&dir, id).join("complete.json").is_file(), "{id} complete under GNU parallel");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_slurm_array_index_picks_its_run() {
    let dir = temp("slurm");
    let spec = tiny_spec(&dir, 200);
    let o = fzb_cmd()
        .args(["experiment", "run", spec.to_str().unwrap(), "--threads", "1"])
        .env("SLURM_ARRAY_TASK_ID", "2")
        .output()
        .unwrap();
    ok(&o);
    assert!(run_dir(&dir, "small-f0-s1").join("complete.json").is_file(), "index 2 is small-f0-s1");
    for id in ["full-f0-s1", "full-f1-s1", "small-f1-s1"] {
        assert!(!run_dir(&dir, id).exists(), "{id} is another task's run");
    }
    let o = fzb_cmd()
        .args(["experiment", "run", spec.to_str().unwrap()])
        .env("SLURM_ARRAY_TASK_ID", "4")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the plan has 4 runs"));
    let o = fzb(&["experiment", "run", spec.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("which run?"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_ge_spec_runs_and_reports_its_generations() {
    let dir = temp("ge");
    let spec = format!(
        r#"name = "tiny-ge"
tables = ["C.7"]
folds = [0, 1]
out = "{out}"
permutations = 100

[defaults]
file = "examples/ca_gs.fzb"
behavior = "ca_gs"
task = "ca-gs-2d"
method = "ge"
generations = 2
population = 4

[[condition]]
name = "Full"
level = "full"

[[condition]]
name = "Small"
level = "small"
"#,
        out = dir.join("runs").display()
    );
    let path = dir.join("ge.toml");
    std::fs::write(&path, spec).unwrap();
    let path = path.to_str().unwrap();
    let plan: Value =
        serde_json::from_str(&ok(&fzb(&["experiment", "plan", path, "--format", "json"]))).unwrap();
    assert_eq!(plan[0]["command"][1], "evolve");
    ok(&fzb(&["experiment", "run", path, "--all", "--jobs", "2", "--threads", "1"]));
    let md = ok(&fzb(&["experiment", "report", path]));
    assert!(md.contains("| Full | 2 |") && md.contains("| Small | 2 |"), "{md}");
    assert!(md.contains("seed (table C.7)") && md.contains("49.7 ± 4.5") && md.contains("| 0.12 |"), "{md}");
    assert!(md.contains("B = generations"), "{md}");
    let report = fzb(&["experiment", "report", path, "--format", "json"]);
    let stderr = String::from_utf8_lossy(&report.stderr);
    assert!(!stderr.contains("warning"), "every rerun scores as its run did: {stderr}");
    let json: Value = serde_json::from_str(&ok(&report)).unwrap();
    assert_eq!(json[0]["comparisons"][0]["anova"]["Ok"]["points"], 2, "one point per generation");
    // What the best rulesets weight: the report's mean over runs is the mean of what
    // `fzb score --doa` measures on each run's best file and test environments, whose reward
    // is the one the run recorded.
    assert!(md.contains("| condition | runs | collision_avoidance | goal_seek |"), "{md}");
    let weights = &json[0]["weights"];
    assert_eq!(weights[0]["condition"], "Full");
    assert_eq!(weights[1]["children"][1]["child"], "goal_seek");
    let mut seen = [0.0, 0.0];
    for fold in 0..2 {
        let run = dir.join("runs").join("tiny-ge").join(format!("full-f{fold}-s1"));
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
        let best = run.join("best-ca_gs.fzb");
        let fold = fold.to_string();
        let args = ["score", best.to_str().unwrap(), "--task", "ca-gs-2d", "--fold", &fold];
        let scored: Value =
            serde_json::from_str(&ok(&fzb(
                &[&args[..], &["--subset", "test", "--doa", "--format", "json"]].concat()
            )))
            .unwrap();
        assert_eq!(scored["mean"], summary["test"], "the best file scores as the run did");
        // The run directory scores its `best_rules` in its hierarchy: the same episodes and DOAs.
        let dir_args = ["score", run.to_str().unwrap(), "--subset", "test", "--doa", "--format", "json"];
        let from_dir: Value = serde_json::from_str(&ok(&fzb(&dir_args))).unwrap();
        assert_eq!(from_dir, scored, "the run directory scores as its best file");
        for (k, child) in ["collision_avoidance", "goal_seek"].iter().enumerate() {
            let u = scored["doa"]["behaviors"].as_array().unwrap().iter().find(|u| u["behavior"] == *child);
            seen[k] += u.unwrap()["mean"].as_f64().unwrap() / 2.0;
        }
    }
    for (k, want) in seen.iter().enumerate() {
        let got = weights[0]["children"][k]["doa"][0].as_f64().unwrap();
        assert!((got - want).abs() < 1e-12, "child {k}: report {got}, fzb score {want}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
