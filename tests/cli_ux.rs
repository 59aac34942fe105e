//! The command line as a new user meets it (issue 18, items 5–13): defaults that do what the
//! help says, names that do not exist answered with the names that do, mismatches warned
//! about, options that mean one thing everywhere, distinct exit codes, completions and a man
//! page, and reference suites that say when they were skipped.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

mod common;
use common::{fzb, stderr, stdout};

/// Asserts exit code `want` and returns standard output and standard error.
fn exits(o: &Output, want: i32) -> (String, String) {
    let code = o.status.code().unwrap_or_else(|| panic!("killed by a signal:\n{}", stderr(o)));
    assert_eq!(code, want, "exit code\nstdout:\n{}\nstderr:\n{}", stdout(o), stderr(o));
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
    (stdout(o), stderr(o))
}

/// A scratch directory under the system temp dir, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("fzb-cli-ux-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn write(&self, name: &str, text: &str) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    }

    fn path(&self, name: &str) -> String {
        self.0.join(name).to_string_lossy().into_owned()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const CA_GS_INPUTS: [&str; 8] = [
    "--set",
    "time_to_collision=0.3",
    "--set",
    "collision_theta=-0.4",
    "--set",
    "goal_time=0.6",
    "--set",
    "goal_theta=1.0",
];

/// `ca_gs` of examples/ca_gs.fzb at level `small` on ca-gs-2d, for `learn` and `evolve`.
const CA_GS_SMALL: [&str; 7] =
    ["examples/ca_gs.fzb", "--behavior", "ca_gs", "--level", "small", "--task", "ca-gs-2d"];

/// `fzb eval examples/ca_gs.fzb` with the first `given` of the four inputs and `extra`.
fn eval_ca_gs(given: usize, extra: &[&str]) -> Output {
    let mut args = vec!["eval", "examples/ca_gs.fzb"];
    args.extend(&CA_GS_INPUTS[..2 * given]);
    args.extend(extra);
    fzb(&args)
}

// ------------------------------------------------------------------ item 7: default hierarchy

#[test]
fn the_default_hierarchy_is_the_root_files_own() {
    let dir = Scratch::new("default-hierarchy");
    let heater = std::fs::read_to_string("examples/heater.fzb").unwrap();
    dir.write("lib.fzb", &heater);
    let own = dir
        .write("own.fzb", "use \"lib.fzb\";\n\nhierarchy mine {\n    root thermostat;\n    level full;\n}\n");
    let (plan, _) = exits(&fzb(["compile", &own, "--emit", "json"]), 0);
    let plan: Value = serde_json::from_str(&plan).unwrap();
    assert_eq!(plan["hierarchy"], "mine", "the root file's hierarchy, not the used file's `heating`");

    let none = dir.write("none.fzb", "use \"lib.fzb\";\n");
    let (_, err) = exits(&fzb(["eval", &none, "--set", "temperature=25"]), 1);
    assert!(err.contains("declares no hierarchy of its own") && err.contains("heating"), "{err}");
    let (out, _) = exits(&fzb(["eval", &none, "--hierarchy", "heating", "--set", "temperature=25"]), 0);
    assert!(out.contains("heater = "), "{out}");
    let (_, err) = exits(&fzb(["eval", &none, "--hierarchy", "heatin", "--set", "temperature=25"]), 1);
    assert!(err.contains("did you mean `heating`?"), "{err}");
}

// ------------------------------------------------------------------ item 8: did you mean

#[test]
fn unknown_names_suggest_real_ones() {
    let (_, err) = exits(
        &fzb([
            "simulate",
            "examples/ca_gs.fzb",
            "--task",
            "ca_gs_2d",
            "--env",
            "data/envs/ca-gs-2d/ca-gs-2d-00.json",
        ]),
        1,
    );
    assert!(err.contains("did you mean `ca-gs-2d`?"), "{err}");
    assert!(!err.contains("ca_gs_2d-2d"), "no made-up task names: {err}");
    let (_, err) = exits(&fzb(["score", "examples/ca_gs.fzb", "--task", "flocking_2d"]), 1);
    assert!(err.contains("did you mean `flocking-2d`?"), "{err}");

    let (_, err) =
        exits(&fzb(["grammar", "examples/ca_gs.fzb", "--behavior", "ca_g", "--level", "small"]), 1);
    assert!(err.contains("unknown composite `ca_g`; did you mean `ca_gs`?"), "{err}");
    let (_, err) =
        exits(&fzb(["grammar", "examples/ca_gs.fzb", "--behavior", "ca_gs", "--level", "smal"]), 1);
    assert!(err.contains("no level `smal`; did you mean `small`?") && err.contains("minimal"), "{err}");
    let (_, err) = exits(
        &fzb([
            "evolve",
            "examples/ca_gs.fzb",
            "--behavior",
            "ca_gs",
            "--level",
            "larg",
            "--task",
            "ca-gs-2d",
        ]),
        1,
    );
    assert!(err.contains("did you mean `large`?"), "{err}");

    let (_, err) = exits(&eval_ca_gs(4, &["--set", "goal_tim=1"]), 1);
    assert!(err.contains("unknown input `goal_tim`; did you mean `goal_time`?"), "{err}");
    assert!(
        err.contains("time_to_collision, collision_theta, goal_time, goal_theta"),
        "lists the inputs: {err}"
    );
}

// ------------------------------------------------------------------ item 9: progress, comments

#[test]
fn evolve_counts_from_zero_and_its_file_says_where_the_rules_come_from() {
    let dir = Scratch::new("evolve");
    let out = dir.path("run");
    let o = fzb([
        "evolve",
        "examples/ca_gs.fzb",
        "--behavior",
        "ca_gs",
        "--level",
        "large",
        "--task",
        "ca-gs-2d",
        "--generations",
        "2",
        "--population",
        "4",
        "--out",
        &out,
    ]);
    let (_, err) = exits(&o, 0);
    assert!(err.contains("gen   0 of 0–1") && err.contains("gen   1 of 0–1"), "{err}");
    assert!(!err.contains("gen   2"), "{err}");
    let best = std::fs::read_to_string(Path::new(&out).join("best-ca_gs.fzb")).unwrap();
    let csv = std::fs::read_to_string(Path::new(&out).join("generations.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().starts_with("0,"), "{csv}");
    assert!(best.contains("// evolved by `fzb evolve` on ca-gs-2d (fold 0, seed 1)"), "{best}");
    assert!(best.contains("level ca_gs = large;   // set by `fzb evolve`"), "{best}");
    // The hand-written comment that described the replaced level is gone; others stay.
    assert!(!best.contains("The full rules with |Θ|"), "{best}");
    assert!(best.contains("// 2-D: Medium is Large (§6.2); the same rules."), "{best}");
}

#[test]
fn learn_exports_say_fzb_learn() {
    let dir = Scratch::new("learn");
    let out = dir.path("run");
    let mut args = vec!["learn"];
    args.extend(CA_GS_SMALL);
    args.extend(["--updates", "1000", "--every", "1000", "--out", &out]);
    let o = fzb(&args);
    exits(&o, 0);
    let best = std::fs::read_to_string(Path::new(&out).join("best-ca_gs.fzb")).unwrap();
    assert!(best.contains("level ca_gs = small;   // set by `fzb learn`"), "{best}");
    assert!(best.contains("// learned by `fzb learn` (composite RL) on ca-gs-2d"), "{best}");
    assert!(!best.contains("fzb evolve"), "{best}");
}

// ------------------------------------------------------------------ item 10: mismatches

#[test]
fn mismatches_are_refused_or_warned_about() {
    let (_, err) = exits(
        &fzb([
            "simulate",
            "examples/ca_gs.fzb",
            "--task",
            "ca-gs-3d",
            "--env",
            "data/envs/ca-gs-3d/ca-gs-3d-00.json",
        ]),
        0,
    );
    assert!(err.contains("warning: hierarchy `ca_gs` is 2-D") && err.contains("`ca-gs-3d` is 3-D"), "{err}");
    let (_, err) = exits(
        &fzb([
            "simulate",
            "examples/ca_gs.fzb",
            "--task",
            "flocking-2d",
            "--env",
            "data/envs/flocking-2d/flocking-2d-00.json",
        ]),
        0,
    );
    assert!(err.contains("reads no sensor of alignment, cohesion, separation"), "{err}");
    let (_, err) = exits(
        &fzb([
            "simulate",
            "examples/ca_gs.fzb",
            "--task",
            "ca-gs-2d",
            "--env",
            "data/envs/ca-gs-2d/ca-gs-2d-00.json",
        ]),
        0,
    );
    assert!(!err.contains("warning"), "a hierarchy on its own task: {err}");

    let (_, err) = exits(
        &fzb([
            "learn",
            "examples/ca_gs.fzb",
            "--behavior",
            "ca_gs",
            "--method",
            "modular",
            "--level",
            "nonexistent",
            "--task",
            "ca-gs-2d",
        ]),
        1,
    );
    assert!(err.contains("`ca_gs` has no level `nonexistent`"), "{err}");

    let (_, err) = exits(&eval_ca_gs(4, &["--set", "goal_time=0.7"]), 1);
    assert!(err.contains("`goal_time` is set twice"), "{err}");
    let (out, err) = exits(&eval_ca_gs(3, &["--format", "json", "--set", "goal_theta=7"]), 0);
    assert!(
        err.contains("warning: `goal_theta` = 7 is outside its universe") && err.contains("clamped"),
        "{err}"
    );
    let clamped: Value = serde_json::from_str(&out).unwrap();
    let (out, err) = exits(&eval_ca_gs(3, &["--format", "json", "--set", "goal_theta=pi"]), 0);
    assert!(!err.contains("warning"), "pi is inside: {err}");
    let at_pi: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(clamped["outputs"], at_pi["outputs"], "7 is clamped to pi");
}

// ------------------------------------------------------------------ item 11: options

#[test]
fn options_mean_one_thing_everywhere() {
    // --diagnostics for diagnostics (the old --format still works), --format for results.
    let (out, _) = exits(&fzb(["check", "examples/ca_gs.fzb", "--diagnostics", "json"]), 0);
    assert!(out.is_empty(), "{out}");
    exits(&fzb(["check", "examples/ca_gs.fzb", "--format", "short"]), 0);
    exits(&fzb(["lint", "examples/heater.fzb", "--diagnostics", "short"]), 0);

    let (out, _) = exits(
        &fzb([
            "simulate",
            "examples/ca_gs.fzb",
            "--task",
            "ca-gs-2d",
            "--env",
            "data/envs/ca-gs-2d/ca-gs-2d-00.json",
            "--format",
            "json",
        ]),
        0,
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["task"], "ca-gs-2d");
    assert!(v["reward"].is_f64() && v["steps"].is_u64() && v["outcome"].is_string(), "{v}");

    let (out, _) = exits(&fzb(["envs", "list"]), 0);
    let first = out.lines().next().unwrap();
    assert!(first.starts_with("task") && first.contains("agents") && first.contains("present"), "{out}");
    assert!(!out.contains("Some(") && !out.contains("(1, 1)"), "no Debug text: {out}");
    assert!(out.contains("ca-gs-2d") && out.contains("40/40"), "{out}");
    let (out, _) = exits(&fzb(["envs", "list", "--format", "json"]), 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["tasks"].as_array().unwrap().len(), 24);

    // score: a header, and --subset (the old --set still accepted).
    let (out, _) = exits(
        &fzb(["score", "examples/ca_gs.fzb", "--task", "ca-gs-2d", "--fold", "3", "--subset", "test"]),
        0,
    );
    let header = out.lines().next().unwrap();
    assert!(
        header.starts_with("environment") && header.contains("reward") && header.contains("steps"),
        "{out}"
    );
    assert_eq!(out.lines().filter(|l| l.starts_with("ca-gs-2d-")).count(), 4, "{out}");
    exits(&fzb(["score", "examples/ca_gs.fzb", "--task", "ca-gs-2d", "--fold", "3", "--set", "test"]), 0);

    // eval --csv refuses the options it would ignore (a usage error).
    let dir = Scratch::new("csv-options");
    let csv = dir.write("in.csv", "temperature\n25\n");
    let (_, err) = exits(&fzb(["eval", "examples/heater.fzb", "--csv", &csv, "--set", "temperature=1"]), 2);
    assert!(err.contains("--set"), "{err}");
    exits(&fzb(["eval", "examples/heater.fzb", "--csv", &csv, "--trace"]), 2);
    exits(&fzb(["eval", "examples/heater.fzb", "--csv", &csv, "--format", "json"]), 2);
    exits(&fzb(["eval", "examples/heater.fzb", "--csv", &csv]), 0);

    // Help: every option and subcommand says what it is; the top level points to the docs.
    let (help, _) = exits(&fzb(["--help"]), 0);
    assert!(help.contains("docs/") && help.contains("Exit codes"), "{help}");
    // Every option's help line: `every_option_and_subcommand_has_a_help_line` in src/cli/mod.rs.
}

// ------------------------------------------------------------------ item 12: exit codes, completions, man

#[test]
fn exit_codes_are_distinct_and_documented() {
    exits(&fzb(["check", "examples/ca_gs.fzb"]), 0);
    let dir = Scratch::new("exit-codes");
    let bad = dir.write("bad.fzb", "input x in [0, 1] { A = triangle(0, 0.5, 1) }\n");
    exits(&fzb(["check", &bad]), 1);
    exits(&fzb(["check", "--no-such-option"]), 2);
    exits(&fzb(["score", "examples/ca_gs.fzb"]), 2);
    let unwritable = dir.path("missing-dir/plan.json");
    let (_, err) = exits(&fzb(["compile", "examples/heater.fzb", "-o", &unwritable]), 3);
    assert!(err.contains("cannot write"), "{err}");
    let (_, err) =
        exits(&fzb(["score", "examples/ca_gs.fzb", "--task", "ca-gs-2d", "--envs", &dir.path("none")]), 3);
    assert!(err.contains("fzb envs generate"), "{err}");
    // The runners check for the sets before any work, and start no run directory.
    for runner in ["learn", "evolve"] {
        let out = dir.path(runner);
        let (_, err) = exits(
            &fzb([
                runner,
                "examples/ca_gs.fzb",
                "--behavior",
                "ca_gs",
                "--task",
                "ca-gs-2d",
                "--envs",
                &dir.path("none"),
                "--out",
                &out,
            ]),
            3,
        );
        assert!(err.contains("environments of `ca-gs-2d` are missing"), "{runner}: {err}");
        assert!(!Path::new(&out).exists(), "{runner} made its run directory");
    }
    let readme = std::fs::read_to_string("README.md").unwrap();
    assert!(readme.contains("| 3 |") && readme.contains("I/O"), "README documents the exit codes");
}

#[test]
fn completions_and_man_page() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let (script, _) = exits(&fzb(["completions", shell]), 0);
        assert!(script.contains("simulate") && script.contains("evolve"), "{shell}: {script}");
    }
    exits(&fzb(["completions", "tcsh"]), 2);
    let (page, _) = exits(&fzb(["man"]), 0);
    assert!(page.starts_with(".ie") || page.contains(".TH fzb"), "{page}");
    assert!(page.contains("simulate"), "{page}");
}

// ------------------------------------------------------------------ item 5: file kinds

#[test]
fn every_command_says_which_format_a_file_is() {
    let dir = Scratch::new("formats");
    let engine =
        dir.write("heater.fll", &std::fs::read_to_string("fuzz/seeds/fll_import/heater.fll").unwrap());
    let (_, err) = exits(&fzb(["check", &engine]), 0);
    assert!(err.contains("ok (an FLL engine"), "{err}");
    let (plan, _) = exits(&fzb(["compile", &engine, "--emit", "json"]), 0);
    let plan: Value = serde_json::from_str(&plan).unwrap();
    assert!(plan["flat"].is_object(), "an imported engine compiles to a flat plan");
    let (_, err) = exits(&fzb(["lint", &engine]), 1);
    assert!(err.contains("is an FLL file") && err.contains("fzb convert"), "{err}");
    assert!(!err.contains("E0"), "no .fzb syntax error: {err}");

    // MATLAB FIS: read like FLL (a broken one gives FIS diagnostics, never a .fzb syntax error).
    let fis = dir.write("tipper.fis", TIPPER_FIS);
    let (_, err) = exits(&fzb(["check", &fis]), 0);
    assert!(err.contains("ok (an FIS engine"), "{err}");
    let (plan, _) = exits(&fzb(["compile", &fis, "--emit", "json"]), 0);
    let plan: Value = serde_json::from_str(&plan).unwrap();
    assert!(plan["flat"].is_object(), "a FIS engine compiles to a flat plan");
    let (_, err) = exits(&fzb(["lint", &fis]), 1);
    assert!(err.contains("is an FIS file") && err.contains("fzb convert"), "{err}");
    let (out, _) = exits(&fzb(["eval", &fis, "--set", "service=5"]), 0);
    assert!(out.contains("tip = "), "{out}");
    // FIS → FLL → FIS: each evaluates as the first.
    let (fll, fis2) = (dir.path("tipper.fll"), dir.path("tipper2.fis"));
    exits(&fzb(["convert", &fis, &fll]), 0);
    exits(&fzb(["convert", &fll, &fis2]), 0);
    for f in [&fll, &fis2] {
        let (again, _) = exits(&fzb(["eval", f, "--set", "service=5"]), 0);
        assert_eq!(again, out, "{f}");
    }
    let broken = dir.write("broken.fis", "[System]\nName='tipper'\nType='mamdani'\n");
    for cmd in ["check", "compile", "eval"] {
        let (_, err) = exits(&fzb([cmd, &broken]), 1);
        assert!(err.contains("I0"), "{cmd}: {err}");
        assert!(!err.contains("E0"), "{cmd}: no .fzb syntax error: {err}");
    }
    let txt = dir.write("notes.txt", "hello\n");
    for cmd in ["check", "lint", "compile", "eval"] {
        let (_, err) = exits(&fzb([cmd, &txt]), 1);
        assert!(
            err.contains("unknown extension") && err.contains(".fll") && err.contains(".fcl"),
            "{cmd}: {err}"
        );
    }
}

const TIPPER_FIS: &str = "[System]
Name='tipper'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=2
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=2
MF1='cheap':'trimf',[0 5 10]
MF2='generous':'trimf',[20 25 30]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
";

// ------------------------------------------------------------------ item 13: reference data

/// The reference suites and the tests that read them.
const SUITES: [(&str, &str); 3] = [
    ("fuzzylite", "tests/interop_conformance.rs"),
    ("fcl", "tests/interop_conformance.rs"),
    ("ge", "tests/ge_conformance.rs"),
];

/// One visible line per reference suite that is not there: written straight to the process's
/// standard error, which the test harness does not capture (its capture covers only the
/// `print!` family), so a clean-clone `cargo test` shows what it skipped. Fails only under
/// `FZB_REQUIRE_REFERENCE=1` (as `.ci/run` sets).
#[test]
fn reference_data_present() {
    let dir = std::env::var("FZB_REFERENCE").unwrap_or_else(|_| "../shared/reference".into());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let required = std::env::var("FZB_REQUIRE_REFERENCE").is_ok_and(|v| v == "1");
    let mut missing = Vec::new();
    for (suite, test) in SUITES {
        let path = root.join(suite);
        if !path.is_dir() {
            let line = format!(
                "reference_data_present: SKIPPED the `{suite}` suite of {test}: no reference data at {} \
                 (set FZB_REFERENCE to its directory)\n",
                path.display()
            );
            let _ = std::io::stderr().write_all(line.as_bytes());
            missing.push(suite);
        }
    }
    assert!(
        !required || missing.is_empty(),
        "FZB_REQUIRE_REFERENCE=1 but reference suites are missing under {}: {missing:?}",
        root.display()
    );
}

// ------------------------------------------------------------------ item 6: CSV

#[test]
fn csv_with_a_byte_order_mark_and_quoted_headers_reads_as_meant() {
    let dir = Scratch::new("csv");
    let plain = dir.write("plain.csv", "temperature\n25\n");
    let (expected, _) = exits(&fzb(["eval", "examples/heater.fzb", "--csv", &plain]), 0);
    // What Excel writes: a BOM, quoted header cells, CRLF; and a quoted extra column with a comma.
    let excel = dir.write("excel.csv", "\u{feff}\"note, free text\",\"temperature\"\r\n\"a, b\",25\r\n");
    let (out, _) = exits(&fzb(["eval", "examples/heater.fzb", "--csv", &excel]), 0);
    assert_eq!(out, expected);
    assert!(out.starts_with("temperature,heater\n"), "{out}");
    let (_, err) =
        exits(&fzb(["eval", "examples/heater.fzb", "--csv", &dir.write("bad.csv", "temp\n1\n")]), 1);
    assert!(err.contains("no column `temperature`") && err.contains("temp"), "{err}");
}

// ------------------------------------------------------------------ item 14: GE settings

/// `fzb evolve` of `ca_gs` at level `small` on ca-gs-2d for 2 generations of 4, with `extra`.
fn evolve_small(out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["evolve"];
    args.extend(CA_GS_SMALL);
    args.extend(["--generations", "2", "--population", "4", "--out", out]);
    args.extend(extra);
    fzb(&args)
}

#[test]
fn ge_settings_come_from_a_parameter_file_and_options() {
    let dir = Scratch::new("ge-params");
    let params = dir.write(
        "params.toml",
        "population = 6\ntournament = 2\ncrossover = \"two-point\"\nmutation_per_codon = 0.05\nelitism = 1\n\
         max_genome_length = 400\nmax_wraps = 1\ninvalid = \"exclude\"\n",
    );
    let out = dir.path("run");
    // --population 4 on the command line wins over the file's 6.
    exits(&evolve_small(&out, &["--params", &params]), 0);
    let written = std::fs::read_to_string(Path::new(&out).join("params.toml")).unwrap();
    for line in [
        "population = 4",
        "generations = 2",
        "tournament = 2",
        "crossover = \"two-point\"",
        "mutation_per_codon = 0.05",
        "elitism = 1",
        "max_genome_length = 400",
        "max_wraps = 1",
        "invalid = \"exclude\"",
        "mutation_per_bit = 0.01",
        "min_codons = 50",
    ] {
        assert!(written.lines().any(|l| l == line), "`{line}` in:\n{written}");
    }
    // The same settings as options: the same run, byte for byte.
    let again = dir.path("again");
    let o = evolve_small(
        &again,
        &[
            "--tournament",
            "2",
            "--crossover",
            "two-point",
            "--mutation-per-codon",
            "0.05",
            "--elitism",
            "1",
            "--max-genome-length",
            "400",
            "--max-wraps",
            "1",
            "--invalid",
            "exclude",
        ],
    );
    exits(&o, 0);
    let csv = |d: &str| std::fs::read_to_string(Path::new(d).join("generations.csv")).unwrap();
    assert_eq!(csv(&out), csv(&again));
    // Other settings, another run (the options are carried out, not only recorded).
    let default = dir.path("default");
    exits(&evolve_small(&default, &[]), 0);
    assert_ne!(csv(&out), csv(&default));

    let bad = dir.write("bad.toml", "populaton = 6\n");
    let (_, err) = exits(&evolve_small(&dir.path("bad"), &["--params", &bad]), 1);
    assert!(err.contains("populaton"), "{err}");
    let (_, err) = exits(&evolve_small(&dir.path("bad2"), &["--crossover-probability", "2"]), 1);
    assert!(err.contains("crossover_probability"), "{err}");
}

/// Sensible (ramped half-and-half) and PI-grow initialisation read each genome off a derivation
/// tree of the derived grammar, so every individual of generation 0 maps to a valid ruleset,
/// which random genomes do not promise; the same seed gives the same run; a depth limit below the
/// grammar's smallest tree is refused with its name.
#[test]
fn tree_initialisations_start_from_valid_rulesets() {
    let dir = Scratch::new("ge-init");
    let csv = |d: &str| std::fs::read_to_string(Path::new(d).join("generations.csv")).unwrap();
    let first_valid = |d: &str| -> f64 {
        let text = csv(d);
        let row = text.lines().nth(1).unwrap().to_string();
        row.split(',').nth(3).unwrap().parse().unwrap()
    };
    let mut runs = Vec::new();
    for (name, init) in [("sensible", "sensible"), ("rhh", "rhh"), ("pi", "pi-grow")] {
        let out = dir.path(name);
        exits(&evolve_small(&out, &["--init", init, "--max-init-depth", "7"]), 0);
        assert_eq!(first_valid(&out), 1.0, "{init}: generation 0 all valid\n{}", csv(&out));
        let written = std::fs::read_to_string(Path::new(&out).join("params.toml")).unwrap();
        assert!(written.contains("max_init_depth = 7"), "{written}");
        runs.push(csv(&out));
    }
    assert_eq!(runs[0], runs[1], "`rhh` is another name of `sensible`");
    assert_ne!(runs[0], runs[2], "PI grow grows other trees");
    let toml = dir.write("pi.toml", "init = \"pi-grow\"\nmax_init_depth = 7\npopulation = 9\n");
    let from_file = dir.path("pi-file");
    exits(&evolve_small(&from_file, &["--params", &toml]), 0);
    assert_eq!(csv(&from_file), runs[2], "the same settings from a file: the same run");
    let (_, err) =
        exits(&evolve_small(&dir.path("shallow"), &["--init", "sensible", "--max-init-depth", "3"]), 1);
    assert!(err.contains("max_init_depth") && err.contains("5 deep"), "{err}");
}

/// docs/evolution.md's worked example, from the files in the page itself (`<!-- file: NAME -->`
/// before a fenced block), with its commands as written there but 2 generations.
#[test]
fn the_worked_example_of_docs_evolution_runs() {
    let doc = std::fs::read_to_string("docs/evolution.md").unwrap();
    let dir = Scratch::new("worked-example");
    let mut files = Vec::new();
    for part in doc.split("<!-- file: ").skip(1) {
        let (name, rest) = part.split_once(" -->").unwrap();
        let body = rest.split_once("```").unwrap().1.split_once('\n').unwrap().1;
        let body = body.split_once("```").unwrap().0;
        files.push(name.to_string());
        dir.write(name, body);
    }
    assert_eq!(files, ["seek.fzb", "seek.bnf", "ge.toml"]);
    let commands: Vec<&str> = doc.lines().filter(|l| l.starts_with("fzb ") && l.contains("seek")).collect();
    assert_eq!(commands.len(), 3, "{commands:?}");
    let envs = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/envs");
    for command in commands {
        let mut args: Vec<String> = command.split_whitespace().skip(1).map(String::from).collect();
        if args[0] != "check" {
            args.extend(["--envs".to_string(), envs.to_string_lossy().into_owned()]);
        }
        if args[0] == "evolve" {
            args.extend(["--generations", "2", "--population", "6"].map(String::from));
        }
        let o = Command::new(env!("CARGO_BIN_EXE_fzb")).args(&args).current_dir(&dir.0).output().unwrap();
        let (out, err) = exits(&o, 0);
        if args[0] == "score" {
            assert!(out.contains("ca-gs-2d: mean reward"), "{out}\n{err}");
        }
    }
    let best = std::fs::read_to_string(dir.0.join("runs/seek/best-seek.fzb")).unwrap();
    assert!(best.contains("// evolved by `fzb evolve`"), "{best}");
}

// ------------------------------------------------------------------ item 3: plots

#[test]
fn plots_of_terms_and_of_a_control_surface() {
    let dir = Scratch::new("plot");
    let (svg, _) = exits(&fzb(["plot", "examples/heater.fzb", "--variable", "temperature"]), 0);
    assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{svg}");
    let texts: Vec<&str> = svg
        .split("<text")
        .skip(1)
        .map(|t| t.split_once('>').unwrap().1.split('<').next().unwrap().trim())
        .collect();
    for term in ["cold", "cool", "warm", "membership", "temperature [0, 100]"] {
        assert!(texts.contains(&term), "{term} in the picture: {texts:?}");
    }
    let (_, err) = exits(&fzb(["plot", "examples/heater.fzb", "--variable", "temperatur"]), 1);
    assert!(err.contains("temperature"), "{err}");

    let out = dir.path("surface.svg");
    let o = fzb([
        "plot",
        "examples/ca_gs.fzb",
        "--surface",
        "steer_yaw",
        "--x",
        "collision_theta",
        "--y",
        "time_to_collision",
        "--fix",
        "goal_time=0.5",
        "--fix",
        "goal_theta=pi/2",
        "--points",
        "11",
        "-o",
        &out,
    ]);
    exits(&o, 0);
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("steer_yaw over collision_theta and time_to_collision"), "title");
    assert!(svg.contains("(goal_time=0.5, goal_theta=1.5708)"), "the fixed inputs are named");
    let csv = std::fs::read_to_string(dir.path("surface.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "collision_theta,time_to_collision,steer_yaw");
    assert_eq!(lines.len(), 1 + 11 * 11);
    // Each grid point is what `fzb eval` gives for it.
    let row: Vec<f64> = lines[60].split(',').map(|c| c.parse().unwrap()).collect();
    let (o, _) = exits(
        &fzb([
            "eval",
            "examples/ca_gs.fzb",
            "--format",
            "json",
            "--set",
            &format!("collision_theta={}", row[0]),
            "--set",
            &format!("time_to_collision={}", row[1]),
            "--set",
            "goal_time=0.5",
            "--set",
            "goal_theta=pi/2",
        ]),
        0,
    );
    let v: Value = serde_json::from_str(&o).unwrap();
    assert_eq!(v["outputs"]["steer_yaw"].as_f64().unwrap(), row[2]);
    let (_, err) = exits(
        &fzb([
            "plot",
            "examples/ca_gs.fzb",
            "--surface",
            "steer_yaw",
            "--x",
            "goal_time",
            "--y",
            "goal_time",
            "-o",
            &out,
        ]),
        1,
    );
    assert!(err.contains("two inputs"), "{err}");
    exits(&fzb(["plot", "examples/ca_gs.fzb", "--surface", "steer_yaw", "--x", "goal_time"]), 2);
}
