//! The lint harness: every file `tests/lint/W…_*.fzb` checks clean and fires the lint its name
//! starts with; `tests/lint/levels_*.fzb` and `clean_*.fzb` pin how levels resolve and what stays
//! silent. The rendered lint diagnostics of each are snapshot-tested (source at the top). Every lint
//! has a corpus file, `docs/lints.md` is the catalogue's current rendering, the examples and stdlib
//! modules lint clean (or carry a justified `allow`), the binary's levels and exit codes work, and
//! mutated inputs never make the linter panic.

use std::collections::BTreeSet;
use std::path::Path;

use fzb::FileProvider;
use fzb::lint::{LINTS, LintLevel, Options, Report};
use proptest::prelude::*;

mod common;
use common::{code, fzb, stderr};

/// Reads files relative to the crate root (where `cargo test` runs).
struct Disk;

impl FileProvider for Disk {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(path).map_err(|e| e.to_string())
    }
}

fn relative(path: &Path) -> String {
    path.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap_or(path).to_string_lossy().into_owned()
}

/// Checks and lints `path` (which must check clean); renders a snapshot: the source, then the
/// lint diagnostics (codespan, ASCII), then the counts.
fn lint(path: &Path, options: &Options) -> (Report, String) {
    let name = relative(path);
    let checked = fzb::check(&name, &Disk);
    let check = fzb::render::short(&checked.diagnostics, &checked.sources);
    let report = fzb::lint::lint_checked(&checked, options)
        .unwrap_or_else(|| panic!("{name} does not check:\n{check}"));
    let source = std::fs::read_to_string(path).unwrap();
    let rendered = fzb::render::short(&report.diagnostics, &checked.sources);
    let snapshot = format!(
        "----- SOURCE CODE\n{source}\n----- LINTS (denied: {}, warnings: {})\n{rendered}",
        report.denied, report.warnings
    );
    (report, snapshot)
}

#[test]
fn lint_corpus_reports_its_code() {
    insta::glob!("lint/W*.fzb", |path| {
        let (report, snapshot) = lint(path, &Options::default());
        let stem = path.file_stem().unwrap().to_string_lossy();
        let code = stem.split('_').next().unwrap();
        assert!(
            report.diagnostics.iter().any(|d| d.code.as_str() == code),
            "{} should report {code}:\n{snapshot}",
            path.display()
        );
        insta::assert_snapshot!(snapshot);
    });
}

#[test]
fn level_and_clean_corpus() {
    insta::glob!("lint/{levels,clean}_*.fzb", |path| {
        let (report, snapshot) = lint(path, &Options::default());
        if path.file_name().unwrap().to_string_lossy().starts_with("clean_") {
            assert!(report.diagnostics.is_empty(), "{snapshot}");
        }
        insta::assert_snapshot!(snapshot);
    });
}

#[test]
fn every_lint_has_a_corpus_file() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/lint");
    let covered: BTreeSet<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().split('_').next().unwrap().to_string())
        .collect();
    let missing: Vec<&str> = LINTS.iter().map(|l| l.code()).filter(|c| !covered.contains(*c)).collect();
    assert!(missing.is_empty(), "lints without a corpus file: {missing:?}");
}

/// `docs/lints.md` is generated; `FZB_UPDATE_DOCS=1 cargo test --test lint` rewrites it.
#[test]
fn lint_docs_are_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/lints.md");
    let generated = fzb::lint::docs();
    if std::env::var_os("FZB_UPDATE_DOCS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        current == generated,
        "docs/lints.md is not the catalogue's rendering: run `FZB_UPDATE_DOCS=1 cargo test --test lint`"
    );
}

fn assert_clean(name: &str, report: &Report, rendered: impl FnOnce() -> String) {
    assert!(report.diagnostics.is_empty(), "{name} is not lint-clean:\n{}", rendered());
}

#[test]
fn examples_lint_clean() {
    insta::glob!("../examples", "*.fzb", |path| {
        let name = relative(path);
        let checked = fzb::check(&name, &Disk);
        let report = fzb::lint::lint_checked(&checked, &Options::default()).expect("examples check clean");
        assert_clean(&name, &report, || fzb::render::short(&report.diagnostics, &checked.sources));
    });
}

/// Each stdlib module, linted as the root file (as `fzb lint stdlib/NAME.fzb` does).
#[test]
fn stdlib_modules_lint_clean() {
    for (module, text) in fzb::stdlib::MODULES {
        let name = format!("stdlib/{}.fzb", module.trim_start_matches("std::"));
        let files = fzb::MemoryFiles::default().with(&name, *text);
        let checked = fzb::check(&name, &files);
        let report = fzb::lint::lint_checked(&checked, &Options::default()).expect("stdlib checks clean");
        assert_clean(&name, &report, || fzb::render::short(&report.diagnostics, &checked.sources));
    }
}

#[test]
fn lints_are_deterministic() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/flocking_ca_gs_ra.fzb");
    let mut options = Options::default();
    options.set("all", LintLevel::Warn).unwrap();
    let (_, a) = lint(&path, &options);
    let (_, b) = lint(&path, &options);
    assert_eq!(a, b);
}

#[test]
fn unknown_names_are_refused_with_a_suggestion() {
    let mut options = Options::default();
    let err = options.set("unused-varible", LintLevel::Deny).unwrap_err();
    assert!(err.contains("did you mean `unused-variable`?"), "{err}");
    for name in ["all", "warnings", "unused", "coverage-gap"] {
        options.set(name, LintLevel::Allow).unwrap();
    }
}

/// Broken attributes are syntax errors of `fzb check`, with the rest of the file still read.
#[test]
fn attribute_syntax_errors() {
    let cases = [
        ("misplaced.fzb", "input t in [0, 1] { LOW = left_shoulder(0, 1); }\n#![allow(unused)]\n"),
        ("unclosed.fzb", "#[allow(unused\ninput t in [0, 1] { LOW = left_shoulder(0, 1); }\n"),
        ("level.fzb", "#[forbid(unused)]\ninput t in [0, 1] { LOW = left_shoulder(0, 1); }\n"),
        ("dangling.fzb", "input t in [0, 1] { LOW = left_shoulder(0, 1); }\n#[allow(unused)]\n"),
    ];
    let mut out = String::new();
    for (name, text) in cases {
        let checked = fzb::check_source(name, text);
        assert!(checked.model.is_none(), "{name} should not check");
        assert!(checked.diagnostics.iter().all(|d| d.code.as_str() == "E0001"), "{name}");
        out.push_str(&format!(
            "----- {name}\n{text}\n{}",
            fzb::render::short(&checked.diagnostics, &checked.sources)
        ));
    }
    insta::assert_snapshot!(out);
}

#[test]
fn attributes_reach_the_model() {
    let text = "#![deny(unused)]\n#[allow(unused-variable, coverage)] // why\ninput t in [0, 1] { LOW = left_shoulder(0, 1); }\n";
    let checked = fzb::check_source("a.fzb", text);
    let model = checked.model.expect("checks clean");
    let attrs: Vec<(LintLevel, Vec<&str>, bool)> = model
        .attributes()
        .iter()
        .map(|a| (a.level, a.lints.iter().map(|l| l.name.as_str()).collect(), a.inner))
        .collect();
    assert_eq!(
        attrs,
        [
            (LintLevel::Deny, vec!["unused"], true),
            (LintLevel::Allow, vec!["unused-variable", "coverage"], false)
        ]
    );
    let item = &model.attributes()[1];
    assert_eq!(&text[item.scope.range()], "input t in [0, 1] { LOW = left_shoulder(0, 1); }");
}

// ------------------------------------------------------------------------------------ the binary

#[test]
fn command_line_levels_and_exit_codes() {
    const FILE: &str = "tests/lint/W0101_unused_variable.fzb";
    // Warnings alone succeed.
    let o = fzb(["lint", "--format", "short", FILE]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).contains("warning[W0101]") && stderr(&o).contains(": 2 warnings"), "{}", stderr(&o));
    // A denied lint fails, and says where it was denied.
    let o = fzb(["lint", "--format", "short", "--deny", "unused", FILE]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.contains("error[W0101]") && err.contains("denied on the command line (`--deny unused`)"),
        "{err}"
    );
    // A lint's code selects it as its name does.
    let o = fzb(["lint", "--format", "short", "--deny", "W0101", FILE]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("error[W0101]") && stderr(&o).contains("(`--deny W0101`)"), "{}", stderr(&o));
    let o = fzb(["lint", "--allow", "w0101", "--deny", "warnings", FILE]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // `--deny warnings` turns every warning into an error; `--allow` silences.
    assert_eq!(code(&fzb(["lint", "--deny", "warnings", FILE])), 1);
    let o = fzb(["lint", "--allow", "unused-variable", "--deny", "warnings", FILE]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).ends_with(": ok\n"), "{}", stderr(&o));
    // Later, more specific settings win over the command line: the file's own attributes.
    let o = fzb(["lint", "--format", "short", "--allow", "all", "tests/lint/levels_attributes.fzb"]);
    assert_eq!(code(&o), 1, "the file denies `unused` itself:\n{}", stderr(&o));
    // Unknown names are a command error.
    let o = fzb(["lint", "--deny", "unused-varible", FILE]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("did you mean `unused-variable`?"), "{}", stderr(&o));
    // A file with errors is reported, not linted, and fails.
    let o = fzb(["lint", "tests/corpus/err/E0101_many_errors_at_once.fzb"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("not linted"), "{}", stderr(&o));
}

#[test]
fn json_lines_carry_the_lint_code() {
    let o = fzb(["lint", "--format", "json", "tests/lint/W0302_contradictory_rules.fzb"]);
    assert_eq!(code(&o), 0);
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 1, "{out}");
    assert_eq!(lines[0]["code"], "W0302");
    assert_eq!(lines[0]["severity"], "warning");
}

#[test]
fn no_orphaned_snapshots() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for entry in std::fs::read_dir(root.join("tests/snapshots")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        let corpus = name.strip_prefix("lint__").and_then(|n| n.split_once('@')).map(|(_, f)| f);
        let Some(file) = corpus.and_then(|f| f.strip_suffix(".snap")) else {
            continue;
        };
        assert!(root.join("tests/lint").join(file).exists(), "snapshot {name} has no corpus file");
    }
}

// ------------------------------------------------------------------------------------ robustness

fn corpus() -> Vec<String> {
    let mut texts = Vec::new();
    for dir in ["tests/lint", "examples"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        let mut paths: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
        paths.sort();
        texts.extend(
            paths
                .iter()
                .filter(|p| p.extension().is_some_and(|e| e == "fzb"))
                .map(|p| std::fs::read_to_string(p).unwrap()),
        );
    }
    texts
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Lines deleted or swapped, numbers changed: whatever still checks lints without panicking,
    /// with every label inside its file.
    #[test]
    fn mutated_files_lint_without_panicking(
        file in any::<prop::sample::Index>(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4, -3.0f64..3.0), 1..6),
    ) {
        let texts = corpus();
        let mut lines: Vec<String> = texts[file.index(texts.len())].lines().map(str::to_string).collect();
        for (at, kind, x) in edits {
            if lines.is_empty() {
                break;
            }
            let i = at.index(lines.len());
            match kind {
                0 => { lines.remove(i); }
                1 => { let l = lines[i].clone(); lines.insert(i, l); }
                2 => lines[i] = lines[i].replacen('1', &format!("{x:.2}"), 1),
                _ => lines[i] = lines[i].replacen(" and ", " or ", 1),
            }
        }
        let text = lines.join("\n");
        let checked = fzb::check_source("mutant.fzb", &text);
        let mut options = Options::default();
        options.set("all", LintLevel::Warn).unwrap();
        if let Some(report) = fzb::lint::lint_checked(&checked, &options) {
            for d in &report.diagnostics {
                for l in &d.labels {
                    let len = checked.sources.get(l.span.file).text.len();
                    prop_assert!(l.span.start <= l.span.end && l.span.end as usize <= len);
                }
            }
            fzb::render::short(&report.diagnostics, &checked.sources);
            fzb::render::json(&report.diagnostics, &checked.sources);
        }
    }
}
