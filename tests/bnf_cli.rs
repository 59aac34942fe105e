//! End-to-end tests of `fzb ge map`: the binary run as a user runs it, on grammar files written
//! to a temporary directory (and on two corpus grammars of the GE reference data when present),
//! with exit codes, standard output and standard error checked.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{code, fzb, stderr, stdout};

/// Writes `text` to a fresh file of this test process's temporary directory.
fn grammar(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("fzb-bnf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

const LETTERS: &str = "# letters\n<s> ::= <l> | <l><s>\n<l> ::= a | b | c\n";

#[test]
fn maps_to_text_and_json() {
    let g = grammar("letters.bnf", LETTERS);
    let o = fzb(["ge", "map", &g, "--genome", "1,2,0,1,7,9"]);
    assert_eq!((code(&o), stdout(&o).as_str(), stderr(&o).as_str()), (0, "cb\n", ""));
    let o = fzb(["ge", "map", &g, "--genome", "1, 2, 0, 1", "--format", "json"]);
    assert_eq!(code(&o), 0);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v, serde_json::json!({"valid": true, "phenotype": "cb", "used_codons": 4}));
    // Needs a fourth codon: invalid without wrapping, valid with one wrap.
    let o = fzb(["ge", "map", &g, "--genome", "1,2,1"]);
    assert_eq!((code(&o), stdout(&o).as_str()), (0, "INVALID\n"));
    let o = fzb(["ge", "map", &g, "--genome", "1,2,1", "--format", "json"]);
    assert_eq!(stdout(&o), "{\"valid\": false, \"phenotype\": null, \"used_codons\": null}\n");
    let o = fzb(["ge", "map", &g, "--genome", "1,2,1", "--max-wraps", "1", "--format", "json"]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v, serde_json::json!({"valid": true, "phenotype": "cbb", "used_codons": 6}));
}

#[test]
fn options_ranges_weights_and_unit_rules() {
    let g = grammar("ranges.bnf", "<e> ::= x[<i>] @weight(2) | <u>\n<i> ::= GE_RANGE:n\n<u> ::= y\n");
    let o = fzb(["ge", "map", &g, "--genome", "0,1"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("G0106") && stderr(&o).contains("--ge-range n=N"), "{}", stderr(&o));
    let o = fzb(["ge", "map", &g, "--genome", "1,5", "--ge-range", "n=3"]);
    assert_eq!((code(&o), stdout(&o).as_str()), (0, "x[2]\n"));
    // Codon 2: mod 3 (weights counted) selects `<u>`, a unit rule that reads a codon or not.
    let o = fzb(["ge", "map", &g, "--genome", "2", "--ge-range", "n=3", "--format", "json"]);
    assert_eq!(stdout(&o), "{\"valid\": false, \"phenotype\": null, \"used_codons\": null}\n");
    let args =
        ["ge", "map", &g, "--genome", "2", "--ge-range", "n=3", "--unit-rules", "skip", "--format", "json"];
    let o = fzb(args);
    assert_eq!(stdout(&o), "{\"valid\": true, \"phenotype\": \"y\", \"used_codons\": 1}\n");
    let o = fzb(["ge", "map", &g, "--genome", "0,0,0", "--ge-range", "n=3", "--max-expansions", "1"]);
    assert_eq!(stdout(&o), "INVALID\n");
    let o = fzb(["ge", "map", &g, "--genome", "1", "--ge-range", "n"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("NAME=VALUE"), "{}", stderr(&o));
}

#[test]
fn grammar_errors_are_diagnostics_with_positions() {
    let g = grammar("broken.bnf", "<a> ::= <b> | x\n<a> ::= y\n");
    let o = fzb(["ge", "map", &g, "--genome", "1", "--diagnostics", "short"]);
    assert_eq!((code(&o), stdout(&o).as_str()), (1, ""));
    let err = stderr(&o);
    assert!(err.contains("error[G0102]: undefined non-terminal `<b>`"), "{err}");
    assert!(err.contains("broken.bnf:1:9"), "{err}");
    assert!(err.contains("error[G0103]: rule `<a>` is defined twice"), "{err}");
    assert!(err.contains("has 2 errors"), "{err}");
    let o = fzb(["ge", "map", &g, "--genome", "1", "--diagnostics", "json"]);
    let first: Value = serde_json::from_str(stderr(&o).lines().next().unwrap()).unwrap();
    assert_eq!(
        (first["code"].as_str(), first["line"].as_u64(), first["column"].as_u64()),
        (Some("G0102"), Some(1), Some(9))
    );
    // PonyGE2's silent cases: a warning, or an error with --strict.
    let g = grammar("quirks.bnf", "<a> ::= don't | x ||\n");
    let o = fzb(["ge", "map", &g, "--genome", "1", "--diagnostics", "short"]);
    assert_eq!((code(&o), stdout(&o).as_str()), (0, "t\n"));
    assert!(stderr(&o).contains("warning[G0201]") && stderr(&o).contains("warning[G0202]"), "{}", stderr(&o));
    let o = fzb(["ge", "map", &g, "--genome", "1", "--strict", "--diagnostics", "short"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("error[G0201]"), "{}", stderr(&o));
    let g = grammar("latin1.bnf", "");
    std::fs::write(&g, b"<a> ::= \xe9").unwrap();
    let o = fzb(["ge", "map", &g, "--genome", "1", "--diagnostics", "short"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("G0001"), "{}", stderr(&o));
}

#[test]
fn bad_arguments_fail_clearly() {
    let g = grammar("ok.bnf", LETTERS);
    for (genome, message) in [("1,300", "codon `300`"), ("1,,2", "codon ``"), ("x", "codon `x`")] {
        let o = fzb(["ge", "map", &g, "--genome", genome]);
        assert_eq!(code(&o), 1, "{genome}");
        assert!(stderr(&o).contains(message), "{genome}: {}", stderr(&o));
    }
    let o = fzb(["ge", "map", "/nonexistent/g.bnf", "--genome", "1"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("cannot read"), "{}", stderr(&o));
}

/// The GE reference grammars, when present (`FZB_REFERENCE`, as in `tests/ge_conformance.rs`).
fn corpus() -> Option<PathBuf> {
    let dir = std::env::var("FZB_REFERENCE").unwrap_or_else(|_| "../shared/reference".into());
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(dir).join("ge/grammars");
    if path.is_dir() {
        return Some(path);
    }
    let required = std::env::var("FZB_REQUIRE_REFERENCE").is_ok_and(|v| v == "1");
    assert!(!required, "FZB_REQUIRE_REFERENCE=1 but the GE reference data is not at {}", path.display());
    eprintln!("skipping: no GE reference data at {}", path.display());
    None
}

#[test]
fn reference_examples_map_as_documented() {
    let Some(dir) = corpus() else { return };
    // The reference README's unit-rule example and its worked example with a wrap.
    let banknote = dir.join("supervised_learning/Banknote.bnf");
    let o = fzb(["ge", "map", banknote.to_str().unwrap(), "--genome", "3,0,7", "--format", "json"]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v, serde_json::json!({"valid": true, "phenotype": "x[:, 3]", "used_codons": 3}));
    let letter = dir.join("letter.bnf");
    let genome = "253,8,69,209,9,29,239,82,91,86";
    let o = fzb([
        "ge",
        "map",
        letter.to_str().unwrap(),
        "--genome",
        genome,
        "--max-wraps",
        "1",
        "--format",
        "json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v, serde_json::json!({"valid": true, "phenotype": ".Uc", "used_codons": 11}));
    let o = fzb(["ge", "map", letter.to_str().unwrap(), "--genome", genome]);
    assert_eq!(stdout(&o), "INVALID\n");
}

#[test]
fn maps_a_file_of_genomes_one_result_per_line() {
    let g = grammar("letters-many.bnf", LETTERS);
    let dir = std::env::temp_dir().join(format!("fzb-bnf-cli-{}", std::process::id()));
    let file = dir.join("genomes.txt");
    std::fs::write(&file, "1,2,0,1,7,9\n1,2,1\n[1, 2, 0, 1]\n").unwrap();
    let f = file.to_str().unwrap();
    let o = fzb(["ge", "map", &g, "--genomes", f]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), "cb\nINVALID\ncb\n");
    let o = fzb(["ge", "map", &g, "--genomes", f, "--format", "json"]);
    let lines: Vec<Value> = stdout(&o).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 3);
    assert_eq!((lines[0]["phenotype"].as_str(), lines[0]["used_codons"].as_u64()), (Some("cb"), Some(4)));
    assert_eq!(lines[1]["valid"], Value::Bool(false));
    // Each line maps as `--genome` maps it alone.
    let one = fzb(["ge", "map", &g, "--genome", "1,2,0,1", "--format", "json"]);
    assert_eq!(serde_json::from_str::<Value>(stdout(&one).trim()).unwrap(), lines[2]);
    // A bad line names its line; --genome and --genomes exclude each other.
    std::fs::write(&file, "1,2\n1,x\n").unwrap();
    let o = fzb(["ge", "map", &g, "--genomes", f]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("line 2: codon `x`"), "{}", stderr(&o));
    let o = fzb(["ge", "map", &g, "--genomes", f, "--genome", "1"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}

#[test]
fn codons_wider_than_8_bits() {
    // 300 alternatives: only a codon of more than 8 bits reaches `t299`.
    let rule: Vec<String> = (0..300).map(|k| format!("t{k}")).collect();
    let g = grammar("wide.bnf", &format!("<a> ::= {}\n", rule.join(" | ")));
    let o = fzb(["ge", "map", &g, "--genome", "299", "--codon-size", "100000"]);
    assert_eq!((code(&o), stdout(&o).as_str()), (0, "t299\n"), "{}", stderr(&o));
    let o = fzb(["ge", "map", &g, "--genome", "100000", "--codon-size", "100000"]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("from 0 to 99999"), "{}", stderr(&o));
    // The default codon size is 256 (fzb's own runs).
    let o = fzb(["ge", "map", &g, "--genome", "299"]);
    assert_eq!(code(&o), 1);
}
