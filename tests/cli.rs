//! End-to-end tests of the `fzb` binary: `check`, `compile` and `eval` run as a user runs them,
//! through `std::process::Command`, with exit codes, standard output and standard error checked.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;
use common::{code, fzb, stderr, stdout};

/// `374.85 / 53.5`: the heater at 25° by hand (see `tests/engine.rs`).
const HEATER_AT_25: f64 = 374.85 / 53.5;

/// Asserts a successful run and returns its standard output.
fn ok(o: &Output) -> String {
    assert_eq!(code(o), 0, "expected success\nstdout:\n{}\nstderr:\n{}", stdout(o), stderr(o));
    stdout(o)
}

/// Asserts a run that failed with exit code 1 and returns its standard error.
fn fails(o: &Output) -> String {
    assert_eq!(code(o), 1, "expected exit 1\nstdout:\n{}\nstderr:\n{}", stdout(o), stderr(o));
    stderr(o)
}

/// A scratch directory `fzb-cli-<test>-<pid>` under the system temp dir, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("fzb-cli-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("temp paths are UTF-8")
}

/// Parses `fzb eval --format json` output: one JSON object.
fn eval_json(o: &Output) -> Value {
    let text = ok(o);
    serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

fn num(v: &Value, section: &str, name: &str) -> f64 {
    v[section][name].as_f64().unwrap_or_else(|| panic!("no number {section}.{name} in {v}"))
}

/// `fzb eval FILE --list-inputs` as (name, min, max).
fn list_inputs(file: &str) -> Vec<(String, f64, f64)> {
    let text = ok(&fzb(["eval", file, "--list-inputs"]));
    text.lines()
        .map(|line| {
            let fields: Vec<&str> = line.split(' ').collect();
            assert_eq!(fields.len(), 3, "`NAME MIN MAX`, got {line:?}");
            let min: f64 = fields[1].parse().unwrap_or_else(|_| panic!("MIN of {line:?}"));
            let max: f64 = fields[2].parse().unwrap_or_else(|_| panic!("MAX of {line:?}"));
            (fields[0].to_string(), min, max)
        })
        .collect()
}

/// Checks one `--format json` diagnostic line and returns the object.
fn diagnostic(line: &str) -> Value {
    let d: Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("not JSON ({e}): {line}"));
    for key in ["code", "severity", "message", "file"] {
        assert!(d[key].is_string(), "`{key}` is not a string in {line}");
    }
    for key in ["line", "column"] {
        let n = d[key].as_u64().unwrap_or_else(|| panic!("`{key}` is not a number in {line}"));
        assert!(n >= 1, "`{key}` is 1-based in {line}");
    }
    assert!(!d["message"].as_str().unwrap().is_empty(), "empty message in {line}");
    d
}

fn json_diagnostics(o: &Output) -> Vec<Value> {
    stdout(o).lines().filter(|l| !l.trim().is_empty()).map(diagnostic).collect()
}

// ---------------------------------------------------------------------------------------------
// fzb check

#[test]
fn check_accepts_an_example() {
    let o = fzb(["check", "examples/ca_gs.fzb"]);
    ok(&o);
    assert!(stderr(&o).contains("examples/ca_gs.fzb: ok"), "{}", stderr(&o));
    // JSON output of a clean file: no diagnostic lines at all.
    let o = fzb(["check", "examples/ca_gs.fzb", "--format", "json"]);
    assert_eq!(ok(&o).trim(), "");
}

#[test]
fn check_accepts_every_example() {
    let mut args = vec!["check".to_string()];
    for e in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/examples")).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        args.push(format!("examples/{name}"));
    }
    assert!(args.len() >= 9, "the eight examples are there");
    ok(&fzb(&args));
}

#[test]
fn check_lint_and_fmt_take_directories() {
    // A directory stands for every `.fzb` file below it, sorted, subdirectories included.
    let dir = Scratch::new("check_lint_and_fmt_take_directories");
    dir.write("b.fzb", "input x in [0, 1] {\n    A = triangle(0, 0, 1);\n}\n");
    std::fs::create_dir_all(dir.path("sub")).unwrap();
    dir.write("sub/a.fzb", "input y in [0, 1] { A = ; }\n");
    dir.write("notes.txt", "not fzb\n");
    let root = s(&dir.0).to_string();
    for command in ["check", "lint"] {
        let o = fzb([command, &root]);
        let err = fails(&o);
        let (good, bad) = (format!("{root}/b.fzb: "), format!("{root}/sub/a.fzb: 1 error"));
        let (g, b) = (err.find(&good), err.find(&bad));
        assert!(g.is_some() && b.is_some() && g < b, "{command}: both files, in order:\n{err}");
        assert!(!err.contains("notes.txt"), "{command} reads `.fzb` files only:\n{err}");
    }
    // A directory with no `.fzb` file is an error, reported with the rest.
    std::fs::create_dir_all(dir.path("empty")).unwrap();
    let empty = s(&dir.path("empty")).to_string();
    for command in [&["check"][..], &["lint"], &["fmt", "--check"]] {
        let o = fzb(command.iter().copied().chain([empty.as_str(), "examples/ca_gs.fzb"]));
        let err = fails(&o);
        assert!(err.contains(&format!("no `.fzb` file below `{empty}`")), "{command:?}:\n{err}");
        assert!(err.contains("examples/ca_gs.fzb") || command[0] == "fmt", "{command:?}:\n{err}");
    }
    // The examples, as a directory, check clean.
    let o = fzb(["check", "examples"]);
    ok(&o);
    let err = stderr(&o);
    let files = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/examples"))
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "fzb"))
        .count();
    assert_eq!(err.lines().filter(|l| l.ends_with(": ok")).count(), files, "{err}");
}

#[test]
fn check_reports_a_syntax_error_as_json() {
    let dir = Scratch::new("check_reports_a_syntax_error_as_json");
    let file = dir.write("garbage.fzb", "garbage here { ;; }\nhierarchy {{{\n");
    let o = fzb(["check", s(&file), "--format", "json"]);
    fails(&o);
    let ds = json_diagnostics(&o);
    assert!(!ds.is_empty(), "at least one diagnostic");
    assert!(ds.iter().all(|d| d["severity"] == "error"), "{ds:?}");
    assert!(ds.iter().any(|d| d["code"] == "E0001"), "{ds:?}");
    assert!(ds.iter().all(|d| d["file"] == s(&file)), "diagnostics name the file: {ds:?}");
    // JSON mode prints nothing else on standard error.
    assert_eq!(stderr(&o), "", "json mode adds no summary");
}

#[test]
fn check_reports_a_binary_file_as_e0002() {
    let dir = Scratch::new("check_reports_a_binary_file_as_e0002");
    // A PNG header and some high bytes: not UTF-8 from the first byte on.
    let mut bytes = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR".to_vec();
    bytes.extend((0u8..=255).rev());
    let file = dir.write("binary.fzb", &bytes);
    let o = fzb(["check", s(&file), "--format", "json"]);
    fails(&o);
    let ds = json_diagnostics(&o);
    assert_eq!(ds.len(), 1, "one diagnostic for the whole file: {ds:?}");
    assert_eq!(ds[0]["code"], "E0002");
    assert_eq!(ds[0]["severity"], "error");
    assert_eq!(ds[0]["file"], s(&file));
    assert_eq!((ds[0]["line"].as_u64(), ds[0]["column"].as_u64()), (Some(1), Some(1)));
}

#[test]
fn check_of_several_files_reports_each_and_fails_if_one_fails() {
    let dir = Scratch::new("check_of_several_files_reports_each_and_fails_if_one_fails");
    let bad = dir.write("bad.fzb", "input x in [0, 1] { A = triangle(0, 0.5, 1) }\n");
    let o = fzb(["check", "examples/heater.fzb", s(&bad), "--format", "short"]);
    let err = fails(&o);
    assert!(err.contains("examples/heater.fzb: ok"), "{err}");
    assert!(err.contains("E0001"), "{err}");
    assert!(err.contains(&format!("{}: 1 error", s(&bad))), "{err}");
}

#[test]
fn check_of_a_missing_file_is_an_error_not_a_crash() {
    let dir = Scratch::new("check_of_a_missing_file_is_an_error_not_a_crash");
    let missing = dir.path("does_not_exist.fzb");
    let o = fzb(["check", s(&missing), "--format", "json"]);
    fails(&o);
    let ds = json_diagnostics(&o);
    assert_eq!(ds.len(), 1, "{ds:?}");
    assert_eq!(ds[0]["code"], "E0104");
    // A directory is not a file either.
    let o = fzb(["check", s(&dir.0), "--format", "json"]);
    fails(&o);
}

#[test]
fn check_never_panics_on_nasty_input() {
    let dir = Scratch::new("check_never_panics_on_nasty_input");
    let deep =
        format!("input x in [0, {}1{}] {{ A = triangle(0, 0.5, 1); }}\n", "(".repeat(5000), ")".repeat(5000));
    let rule_deep = format!(
        "use std::primitives2d;\nprimitive p {{ inputs goal_time; outputs steer_yaw; rules {{ if {} goal_time is NOW then steer_yaw is LEFT; }} }}\n",
        "not ".repeat(10_000)
    );
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty.fzb", Vec::new()),
        ("bom_only.fzb", "\u{feff}".into()),
        ("nul.fzb", vec![0; 64]),
        ("lone_brace.fzb", "}".into()),
        ("unclosed_comment.fzb", "/* never closed".into()),
        ("deep_parens.fzb", deep.into()),
        ("deep_nots.fzb", rule_deep.into()),
        ("huge_number.fzb", "input x in [0, 1e999999] { A = triangle(0, 0.5, 1); }".into()),
        ("truncated_utf8.fzb", b"input x in [0, 1] { A = triangle(0, 0.5, 1); } // \xe2\x82".to_vec()),
        ("use_self.fzb", "use \"use_self.fzb\";\n".into()),
        ("use_missing.fzb", "use \"nowhere/at/all.fzb\"; use std::nope;\n".into()),
        ("crlf.fzb", "hierarchy h {\r\n root;\r\n}\r\n".into()),
    ];
    for (name, bytes) in &cases {
        let file = dir.write(name, bytes);
        for format in ["human", "short", "json"] {
            let o = fzb(["check", s(&file), "--format", format, "--color", "always"]);
            let c = code(&o);
            assert!(c == 0 || c == 1, "{name} --format {format}: exit {c}\n{}", stderr(&o));
            if format == "json" {
                let ds = json_diagnostics(&o);
                assert_eq!(c == 1, ds.iter().any(|d| d["severity"] == "error"), "{name}: {ds:?}");
            }
        }
    }
}

#[test]
fn check_never_panics_on_the_error_corpus() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut files: Vec<String> = std::fs::read_dir(format!("{root}/tests/corpus/err"))
        .unwrap()
        .map(|e| format!("tests/corpus/err/{}", e.unwrap().file_name().into_string().unwrap()))
        .collect();
    files.sort();
    assert!(files.len() > 100);
    let mut args = vec!["check".to_string(), "--format".to_string(), "json".to_string()];
    args.extend(files.iter().cloned());
    let o = fzb(&args);
    fails(&o);
    let ds = json_diagnostics(&o);
    // Every file of the error corpus reports the code its name starts with.
    for f in &files {
        let name = f.rsplit('/').next().unwrap();
        let code = &name[..5];
        assert!(
            ds.iter().any(|d| d["code"] == code && d["file"].as_str().is_some_and(|p| p.ends_with(name))),
            "{f}: no {code} among its diagnostics"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// fzb compile

#[test]
fn compile_text_listing_starts_with_the_plan_line() {
    let text = ok(&fzb(["compile", "examples/heater.fzb", "--emit", "text"]));
    assert!(text.starts_with("plan heating (format 1)\n"), "{text}");
    assert!(text.lines().any(|l| l == "inputs temperature"), "{text}");
    assert!(text.lines().any(|l| l == "outputs heater"), "{text}");
    // text is the default
    assert_eq!(ok(&fzb(["compile", "examples/heater.fzb"])), text);
}

#[test]
fn compile_writes_to_the_output_file() {
    let dir = Scratch::new("compile_writes_to_the_output_file");
    let out = dir.path("heater.txt");
    let o = fzb(["compile", "examples/heater.fzb", "--emit", "text", "-o", s(&out)]);
    assert_eq!(ok(&o), "", "nothing on stdout when -o is given");
    let written = std::fs::read_to_string(&out).unwrap();
    assert_eq!(written, ok(&fzb(["compile", "examples/heater.fzb", "--emit", "text"])));
}

#[test]
fn compile_of_a_broken_file_fails_with_its_diagnostics() {
    let dir = Scratch::new("compile_of_a_broken_file_fails_with_its_diagnostics");
    let bad = dir.write("bad.fzb", "hierarchy h { root nowhere; }\n");
    let o = fzb(["compile", s(&bad), "--diagnostics", "json"]);
    let err = fails(&o);
    let ds = json_diagnostics(&o);
    assert!(ds.iter().any(|d| d["code"] == "E0103"), "{ds:?}");
    assert!(err.contains("1 error"), "{err}");
    assert!(!dir.path("bad.json").exists());
}

#[test]
fn compile_unknown_hierarchy_lists_the_hierarchies() {
    let err = fails(&fzb(["compile", "examples/heater.fzb", "--hierarchy", "nope"]));
    assert!(err.contains("nope") && err.contains("heating"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// fzb eval: single evaluations

#[test]
fn eval_json_has_exactly_outputs_doa_priorities() {
    let v = eval_json(&fzb(["eval", "examples/heater.fzb", "--set", "temperature=25", "--format", "json"]));
    let obj = v.as_object().expect("an object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["doa", "outputs", "priorities"]);
    let heater = num(&v, "outputs", "heater");
    assert!((heater - HEATER_AT_25).abs() < 1e-9, "heater = {heater}, by hand {HEATER_AT_25}");
    assert_eq!(v["outputs"].as_object().unwrap().len(), 1, "one output: {v}");
    assert_eq!(num(&v, "doa", "thermostat"), 1.0, "the root's DOA is 1");
    let heat = num(&v, "doa", "heat");
    assert!(heat > 0.0 && heat <= 1.0, "{heat}");
    assert!(v["priorities"].as_object().unwrap().is_empty(), "the heater has no priorities: {v}");
}

#[test]
fn eval_text_prints_the_same_numbers_as_json() {
    let text = ok(&fzb(["eval", "examples/heater.fzb", "--set", "temperature=25"]));
    let v = eval_json(&fzb(["eval", "examples/heater.fzb", "--set", "temperature=25", "--format", "json"]));
    assert!(text.starts_with("outputs\n"), "{text}");
    let line = text.lines().find(|l| l.trim_start().starts_with("heater = ")).expect("a heater line");
    let x: f64 = line.trim().trim_start_matches("heater = ").parse().unwrap();
    assert_eq!(x, num(&v, "outputs", "heater"));
    assert!(text.lines().any(|l| l == "doa"), "{text}");
    assert!(!text.contains("priorities"), "no empty priorities section: {text}");
}

#[test]
fn compiled_plan_evaluates_like_the_source() {
    let dir = Scratch::new("compiled_plan_evaluates_like_the_source");
    let plan = dir.path("X.json");
    let o = fzb(["compile", "examples/heater.fzb", "--emit", "json", "-o", s(&plan)]);
    assert_eq!(ok(&o), "");
    let text = std::fs::read_to_string(&plan).unwrap();
    let parsed: Value = serde_json::from_str(&text).expect("the plan is JSON");
    assert_eq!(parsed["format_version"], 1);
    assert_eq!(parsed["hierarchy"], "heating");

    for t in ["0", "25", "33.3", "100"] {
        let set = format!("temperature={t}");
        let from_plan = eval_json(&fzb(["eval", s(&plan), "--set", &set, "--format", "json"]));
        let from_source = eval_json(&fzb(["eval", "examples/heater.fzb", "--set", &set, "--format", "json"]));
        assert_eq!(from_plan, from_source, "at temperature {t}");
    }
    let v = eval_json(&fzb(["eval", s(&plan), "--set", "temperature=25", "--format", "json"]));
    assert!((num(&v, "outputs", "heater") - HEATER_AT_25).abs() < 1e-9, "{v}");
}

#[test]
fn compiled_plan_of_a_stdlib_hierarchy_evaluates_like_the_source() {
    let dir = Scratch::new("compiled_plan_of_a_stdlib_hierarchy_evaluates_like_the_source");
    let plan = dir.path("flocking_ca.json");
    ok(&fzb(["compile", "examples/flocking_ca.fzb", "--emit", "json", "-o", s(&plan)]));
    let mut args: Vec<String> = Vec::new();
    for (i, (name, min, max)) in list_inputs("examples/flocking_ca.fzb").into_iter().enumerate() {
        let x = min + (max - min) * ((i as f64 * 0.37 + 0.1) % 1.0);
        args.push("--set".into());
        args.push(format!("{name}={x}"));
    }
    for m in ["extended", "original"] {
        let run = |file: &str| {
            let mut a = vec!["eval".to_string(), file.to_string(), "--format".into(), "json".into()];
            a.extend(["--modulation".into(), m.to_string()]);
            a.extend(args.iter().cloned());
            eval_json(&fzb(&a))
        };
        assert_eq!(run(s(&plan)), run("examples/flocking_ca.fzb"), "--modulation {m}");
    }
}

#[test]
fn list_inputs_prints_name_min_max() {
    let inputs = list_inputs("examples/ca_gs.fzb");
    assert_eq!(inputs.len(), 4, "{inputs:?}");
    let names: Vec<&str> = inputs.iter().map(|(n, _, _)| n.as_str()).collect();
    for want in ["time_to_collision", "collision_theta", "goal_time", "goal_theta"] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
    for (name, min, max) in &inputs {
        assert!(min < max, "{name}: [{min}, {max}]");
    }
    let theta = inputs.iter().find(|i| i.0 == "goal_theta").unwrap();
    assert!((theta.1 + std::f64::consts::PI).abs() < 1e-12 && (theta.2 - std::f64::consts::PI).abs() < 1e-12);
    let heater = list_inputs("examples/heater.fzb");
    assert_eq!(heater, [("temperature".to_string(), 0.0, 100.0)]);
}

#[test]
fn modulation_original_and_extended_differ_on_flocking_ca() {
    let inputs = list_inputs("examples/flocking_ca.fzb");
    assert_eq!(inputs.len(), 8, "{inputs:?}");
    // Varied values inside each universe, with no collision looming (time_to_collision first):
    // then the root runs flocking, and any point where flocking's DOA is below 1 will do.
    let fractions = [0.95, 0.58, 0.9, 0.74, 0.2, 0.34, 0.3, 0.82];
    let mut sets = Vec::new();
    for ((name, min, max), f) in inputs.iter().zip(fractions) {
        sets.push("--set".to_string());
        sets.push(format!("{name}={}", min + (max - min) * f));
    }
    let run = |m: &str| {
        let mut a: Vec<String> = ["eval", "examples/flocking_ca.fzb", "--format", "json", "--modulation", m]
            .map(String::from)
            .to_vec();
        a.extend(sets.iter().cloned());
        eval_json(&fzb(&a))
    };
    let ext = run("extended");
    let orig = run("original");
    let (a_ext, a_orig) = (num(&ext, "doa", "alignment"), num(&orig, "doa", "alignment"));
    assert!((a_ext - a_orig).abs() > 1e-3, "alignment: extended {a_ext}, original {a_orig}");
    // Extended modulation scales the grandchild by its parent's DOA (eq. 3.26); flocking's own
    // DOA comes from the root, whose DOA is 1, so it is the same in both modes.
    let flocking = num(&ext, "doa", "flocking");
    assert_eq!(flocking, num(&orig, "doa", "flocking"));
    assert!(flocking > 0.0 && flocking < 1.0, "{flocking}");
    assert!((a_ext - a_orig * flocking).abs() < 1e-9, "{a_ext} != {a_orig} × {flocking}");
    // The hierarchy declares `modulation extended`: no flag means extended.
    let mut a: Vec<String> =
        ["eval", "examples/flocking_ca.fzb", "--format", "json"].map(String::from).to_vec();
    a.extend(sets.iter().cloned());
    assert_eq!(eval_json(&fzb(&a)), ext);
    // Priorities do not depend on the modulation.
    assert_eq!(ext["priorities"], orig["priorities"]);
}

#[test]
fn unknown_modulation_is_a_usage_error() {
    let o = fzb(["eval", "examples/heater.fzb", "--set", "temperature=1", "--modulation", "tunstel"]);
    let c = code(&o);
    assert_ne!(c, 0, "{}", stdout(&o));
    assert!(stderr(&o).contains("tunstel"), "{}", stderr(&o));
}

#[test]
fn missing_set_names_every_missing_input() {
    let err = fails(&fzb(["eval", "examples/ca_gs.fzb", "--set", "goal_time=0.5"]));
    assert!(err.contains("missing input"), "{err}");
    for name in ["time_to_collision", "collision_theta", "goal_theta"] {
        assert!(err.contains(name), "{name} not named: {err}");
    }
    assert!(!err.contains("goal_time"), "goal_time was given: {err}");
    // And with no --set at all, all eight inputs of flocking_ca.
    let err = fails(&fzb(["eval", "examples/flocking_ca.fzb"]));
    for (name, _, _) in list_inputs("examples/flocking_ca.fzb") {
        assert!(err.contains(&name), "{name} not named: {err}");
    }
}

#[test]
fn unknown_set_name_is_an_error() {
    let o = fzb(["eval", "examples/heater.fzb", "--set", "temperature=20", "--set", "humidity=3"]);
    let err = fails(&o);
    assert!(err.contains("humidity"), "{err}");
    assert!(err.contains("temperature"), "the known inputs are listed: {err}");
    assert_eq!(stdout(&o), "", "no result is printed");
}

#[test]
fn malformed_set_is_an_error() {
    for bad in ["temperature", "temperature=", "temperature=warm", "temperature=1,5"] {
        let o = fzb(["eval", "examples/heater.fzb", "--set", bad]);
        let err = fails(&o);
        assert!(err.contains("temperature"), "--set {bad}: {err}");
        assert_eq!(stdout(&o), "", "--set {bad}");
    }
}

#[test]
fn nan_input_is_an_error_not_a_nan_output() {
    for nan in ["NaN", "nan", "-NaN"] {
        for format in ["text", "json"] {
            let set = format!("temperature={nan}");
            let o = fzb(["eval", "examples/heater.fzb", "--set", &set, "--format", format]);
            let err = fails(&o);
            assert!(err.contains("temperature") && err.contains("NaN"), "{err}");
            assert!(!stdout(&o).to_lowercase().contains("nan"), "{}", stdout(&o));
        }
    }
}

#[test]
fn out_of_universe_inputs_are_clamped() {
    let at = |t: &str| {
        let set = format!("temperature={t}");
        num(
            &eval_json(&fzb(["eval", "examples/heater.fzb", "--set", &set, "--format", "json"])),
            "outputs",
            "heater",
        )
    };
    assert_eq!(at("-40"), at("0"));
    assert_eq!(at("1000"), at("100"));
    assert_eq!(at("inf"), at("100"));
    assert!(at("0") > at("100"), "cold heats more than warm");
}

#[test]
fn unknown_hierarchy_lists_the_hierarchies() {
    let err = fails(&fzb(["eval", "examples/heater.fzb", "--hierarchy", "nope", "--set", "temperature=1"]));
    assert!(err.contains("nope") && err.contains("heating"), "{err}");
    let file = "tests/corpus/ok/hierarchy_dag_levels_overrides.fzb";
    let err = fails(&fzb(["eval", file, "--hierarchy", "nope"]));
    for h in ["dag_full", "dag_overrides", "dag_all_overridden", "left_only", "medium_default"] {
        assert!(err.contains(h), "{h} not listed: {err}");
    }
    // A named hierarchy other than the first is picked.
    let first = ok(&fzb(["eval", file, "--list-inputs"]));
    let named = ok(&fzb(["eval", file, "--hierarchy", "dag_full", "--list-inputs"]));
    assert_eq!(first, named, "dag_full is the first");
}

#[test]

fn unknown_hierarchy_with_a_plan_file_is_an_error() {
    let dir = Scratch::new("unknown_hierarchy_with_a_plan_file_is_an_error");
    let plan = dir.path("heater.json");
    ok(&fzb(["compile", "examples/heater.fzb", "--emit", "json", "-o", s(&plan)]));
    let err = fails(&fzb(["eval", s(&plan), "--hierarchy", "nope", "--set", "temperature=1"]));
    assert!(err.contains("nope") && err.contains("heating"), "{err}");
}

#[test]
fn eval_of_a_file_without_hierarchy_is_an_error() {
    let err = fails(&fzb(["eval", "tests/corpus/ok/hedge_named_term.fzb", "--set", "x=1"]));
    assert!(err.contains("no hierarchy"), "{err}");
}

#[test]
fn eval_of_a_broken_source_prints_its_diagnostics() {
    let dir = Scratch::new("eval_of_a_broken_source_prints_its_diagnostics");
    let bad = dir.write("bad.fzb", "hierarchy h { root r }\n");
    let o = fzb(["eval", s(&bad), "--set", "x=1", "--diagnostics", "json"]);
    let err = fails(&o);
    assert!(json_diagnostics(&o).iter().any(|d| d["code"] == "E0001"));
    assert!(err.contains("error"), "{err}");
}

#[test]
fn bad_plan_files_are_errors() {
    let dir = Scratch::new("bad_plan_files_are_errors");
    let not_json = dir.write("not.json", "plan heating (format 1)\n");
    let err = fails(&fzb(["eval", s(&not_json), "--set", "temperature=1"]));
    assert!(err.contains("is not a plan"), "{err}");
    let empty_obj = dir.write("empty.json", "{}");
    let err = fails(&fzb(["eval", s(&empty_obj), "--set", "temperature=1"]));
    assert!(err.contains("is not a plan"), "{err}");
    let missing = dir.path("missing.json");
    let err = fails(&fzb(["eval", s(&missing), "--set", "temperature=1"]));
    assert!(err.contains("cannot read"), "{err}");

    // A plan from a future fzb: the version is named and the user told to recompile.
    let plan = dir.path("heater.json");
    ok(&fzb(["compile", "examples/heater.fzb", "--emit", "json", "-o", s(&plan)]));
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    v["format_version"] = 99.into();
    let future = dir.write("future.json", v.to_string());
    let err = fails(&fzb(["eval", s(&future), "--set", "temperature=1"]));
    assert!(err.contains("99") && err.contains("recompile"), "{err}");
}

#[test]

fn corrupt_plan_indices_are_errors_not_panics() {
    let dir = Scratch::new("corrupt_plan_indices_are_errors_not_panics");
    let plan = dir.path("heater.json");
    ok(&fzb(["compile", "examples/heater.fzb", "--emit", "json", "-o", s(&plan)]));
    let good: Value = serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    type Mutation = fn(&mut Value);
    let mutations: [(&str, Mutation); 4] = [
        ("first_term", |v| v["variables"][0]["first_term"] = 9999.into()),
        ("term_count", |v| v["variables"][0]["term_count"] = 9999.into()),
        ("outputs", |v| v["outputs"] = serde_json::json!([42])),
        ("inputs", |v| v["inputs"] = serde_json::json!([42])),
    ];
    for (what, mutate) in &mutations {
        let mut v = good.clone();
        mutate(&mut v);
        let file = dir.write(&format!("{what}.json"), v.to_string());
        let o = fzb(["eval", s(&file), "--set", "temperature=25"]);
        assert_eq!(o.status.code(), Some(1), "{what}: {}", stderr(&o));
    }
}

// ---------------------------------------------------------------------------------------------
// fzb eval --trace

#[test]
fn trace_text_shows_rules_and_a_sparkline() {
    let text = ok(&fzb(["eval", "examples/heater.fzb", "--set", "temperature=25", "--trace"]));
    assert!(text.lines().any(|l| l == "trace"), "{text}");
    let rules: Vec<&str> = text.lines().filter(|l| l.trim_start().starts_with("rule ")).collect();
    // At 25°: the thermostat's rule, and heat's cold (0.75) and cool (0.25) rules; warm is 0.
    assert_eq!(rules.len(), 3, "{text}");
    assert!(
        rules.iter().any(|l| l.contains("fired 0.750000") && l.contains("examples/heater.fzb:39:")),
        "{text}"
    );
    assert!(
        rules.iter().any(|l| l.contains("fired 0.250000") && l.contains("examples/heater.fzb:40:")),
        "{text}"
    );
    assert!(!text.contains("heater.fzb:41:"), "the warm rule did not fire: {text}");
    let spark = text
        .lines()
        .find(|l| l.trim_start().starts_with("heater [0, 10] |"))
        .expect("a sparkline for heater");
    let inner = spark.trim().trim_start_matches("heater [0, 10] |").strip_suffix('|').expect("closed by |");
    assert_eq!(inner.chars().count(), 60, "{spark:?}");
    assert!(inner.chars().all(|c| " ▁▂▃▄▅▆▇█".contains(c)), "{spark:?}");
    assert!(inner.contains('█'), "the maximum is drawn full: {spark:?}");
    assert!(inner.starts_with(' '), "β(0) = 0: {spark:?}");
    // The results are printed too, and agree with the untraced run.
    let plain = ok(&fzb(["eval", "examples/heater.fzb", "--set", "temperature=25"]));
    let heater = |t: &str| -> f64 {
        t.lines().find_map(|l| l.trim().strip_prefix("heater = ")).unwrap().parse().unwrap()
    };
    assert!((heater(&text) - heater(&plain)).abs() < 1e-12);
}

#[test]
fn trace_json_adds_a_trace_key() {
    let v = eval_json(&fzb([
        "eval",
        "examples/heater.fzb",
        "--set",
        "temperature=25",
        "--trace",
        "--format",
        "json",
    ]));
    let trace = &v["trace"];
    assert!(trace["rulesets"].is_array(), "{v}");
    let set = trace["output_sets"]["heater"].as_array().expect("heater's output set");
    assert_eq!(set.len(), 201, "the default resolution");
    assert!((num(&v, "outputs", "heater") - HEATER_AT_25).abs() < 1e-9);
}

// ---------------------------------------------------------------------------------------------
// fzb eval --csv

#[test]
fn csv_batch_evaluates_every_row() {
    let dir = Scratch::new("csv_batch_evaluates_every_row");
    let input = dir.write("in.csv", "temperature\n0\n25\n100\n");
    let out = dir.path("out.csv");
    let o = fzb(["eval", "examples/heater.fzb", "--csv", s(&input), "-o", s(&out)]);
    assert_eq!(ok(&o), "");
    let csv = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "temperature,heater", "{csv}");
    assert_eq!(lines.len(), 4, "a header and 3 rows: {csv}");
    let rows: Vec<(f64, f64)> = lines[1..]
        .iter()
        .map(|l| {
            let (t, h) = l.split_once(',').expect("two columns");
            (t.parse().unwrap(), h.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.iter().map(|r| r.0).collect::<Vec<_>>(), [0.0, 25.0, 100.0]);
    let single =
        eval_json(&fzb(["eval", "examples/heater.fzb", "--set", "temperature=25", "--format", "json"]));
    assert_eq!(rows[1].1, num(&single, "outputs", "heater"), "the 25 row is the single eval");
    assert!((rows[1].1 - HEATER_AT_25).abs() < 1e-9);
    for (t, h) in &rows {
        assert!((0.0..=10.0).contains(h), "heater({t}) = {h}");
    }
    // Without -o the same CSV goes to standard output.
    let o = fzb(["eval", "examples/heater.fzb", "--csv", s(&input)]);
    assert_eq!(ok(&o), csv);
}

#[test]
fn csv_columns_may_be_in_any_order_with_extras_and_blank_lines() {
    let dir = Scratch::new("csv_columns_may_be_in_any_order_with_extras_and_blank_lines");
    let plan_inputs = list_inputs("examples/ca_gs.fzb");
    let mut header: Vec<&str> = plan_inputs.iter().map(|i| i.0.as_str()).rev().collect();
    header.insert(1, "comment");
    let row: Vec<String> =
        header.iter().enumerate().map(|(i, _)| format!("{}", 0.1 * (i as f64 + 1.0))).collect();
    let csv = format!("{}\r\n\r\n{}\r\n", header.join(", "), row.join(" ,"));
    let input = dir.write("in.csv", csv);
    let text = ok(&fzb(["eval", "examples/ca_gs.fzb", "--csv", s(&input)]));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    let out_header: Vec<&str> = lines[0].split(',').collect();
    // Inputs in plan order, then the outputs.
    let names: Vec<&str> = plan_inputs.iter().map(|i| i.0.as_str()).collect();
    assert_eq!(&out_header[..names.len()], &names[..], "{text}");
    assert!(out_header.len() > names.len(), "outputs follow: {text}");

    // The row matches a single evaluation with the same values.
    let mut args: Vec<String> = ["eval", "examples/ca_gs.fzb", "--format", "json"].map(String::from).to_vec();
    for (h, x) in header.iter().zip(&row) {
        if *h != "comment" {
            args.push("--set".into());
            args.push(format!("{h}={x}"));
        }
    }
    let single = eval_json(&fzb(&args));
    let cells: Vec<f64> = lines[1].split(',').map(|c| c.parse().unwrap()).collect();
    for (name, value) in out_header.iter().zip(&cells).skip(names.len()) {
        assert_eq!(*value, num(&single, "outputs", name), "{name}");
    }
}

#[test]
fn csv_missing_header_column_is_an_error() {
    let dir = Scratch::new("csv_missing_header_column_is_an_error");
    let input = dir.write("in.csv", "temp\n20\n");
    let o = fzb(["eval", "examples/heater.fzb", "--csv", s(&input)]);
    let err = fails(&o);
    assert!(err.contains("temperature"), "the missing column is named: {err}");
    assert_eq!(stdout(&o), "", "no partial CSV");
}

#[test]
fn csv_row_missing_a_cell_names_the_line() {
    let dir = Scratch::new("csv_row_missing_a_cell_names_the_line");
    let input = dir.write("in.csv", "comment,temperature\na,10\nb\nc,30\n");
    let out = dir.path("out.csv");
    let o = fzb(["eval", "examples/heater.fzb", "--csv", s(&input), "-o", s(&out)]);
    let err = fails(&o);
    assert!(err.contains("line 3"), "{err}");
    assert!(err.contains(s(&input)), "the file is named: {err}");
    assert!(!out.exists(), "no partial output file");
}

#[test]
fn csv_non_number_names_the_line() {
    let dir = Scratch::new("csv_non_number_names_the_line");
    let input = dir.write("in.csv", "temperature\n10\n\n20\nwarm\n");
    let o = fzb(["eval", "examples/heater.fzb", "--csv", s(&input)]);
    let err = fails(&o);
    assert!(err.contains("line 5"), "blank lines still count: {err}");
    assert!(err.contains("warm"), "{err}");
    assert_eq!(stdout(&o), "");
}

#[test]
fn csv_nan_cell_is_an_error() {
    let dir = Scratch::new("csv_nan_cell_is_an_error");
    let input = dir.write("in.csv", "temperature\n10\nNaN\n");
    let o = fzb(["eval", "examples/heater.fzb", "--csv", s(&input)]);
    let err = fails(&o);
    assert!(err.contains("line 3") && err.contains("NaN"), "{err}");
    assert!(!stdout(&o).to_lowercase().contains("nan"));
}

#[test]
fn csv_empty_or_missing_file_is_an_error() {
    let dir = Scratch::new("csv_empty_or_missing_file_is_an_error");
    let empty = dir.write("empty.csv", "\n\n");
    let err = fails(&fzb(["eval", "examples/heater.fzb", "--csv", s(&empty)]));
    assert!(err.contains("empty"), "{err}");
    let missing = dir.path("missing.csv");
    let err = fails(&fzb(["eval", "examples/heater.fzb", "--csv", s(&missing)]));
    assert!(err.contains("cannot read"), "{err}");
    // A header only: just the output header.
    let header = dir.write("header.csv", "temperature\n");
    assert_eq!(ok(&fzb(["eval", "examples/heater.fzb", "--csv", s(&header)])), "temperature,heater\n");
}
