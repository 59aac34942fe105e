//! Conformance with PonyGE2 on the shared GE reference data, read in place.
//!
//! The data (GPL-3.0 test fixtures, never copied into this repository) is found through
//! `FZB_REFERENCE` (default `../shared/reference` from the crate root), in its `ge/` folder.
//! Where it is absent each test says so and passes, unless `FZB_REQUIRE_REFERENCE=1`, which makes
//! a missing directory a failure. See the tables with
//! `cargo test --test ge_conformance -- --nocapture --test-threads 1`.
//!
//! - every corpus grammar (`grammars/**`, 41 files) parses in the compatible mode to exactly
//!   PonyGE2's parse in `parsed-grammars.jsonl`: start symbol, rules in order, choices, symbols
//!   (and its unit rules), and the strict mode reads the same; the diagnostics each file gets
//!   are listed (none);
//! - every vector of `mapping-vectors.jsonl` (392) maps with `bnf::map` under the default options
//!   (single-alternative rules read a codon) and its `max_wraps` to the expected `invalid`,
//!   `phenotype` and `used_codons` (PonyGE2's canonical mapper; not its `linear_mapper`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fzb::bnf::{self, Grammar, MapOptions, ParseOptions, Symbol};
use fzb::{FileId, Severity};
use serde_json::Value;

/// The GE reference directory, or `None` (after saying why) when the tests should skip.
fn reference() -> Option<PathBuf> {
    let dir = std::env::var("FZB_REFERENCE").unwrap_or_else(|_| "../shared/reference".into());
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir).join("ge");
    if path.is_dir() {
        return Some(path);
    }
    let required = std::env::var("FZB_REQUIRE_REFERENCE").is_ok_and(|v| v == "1");
    assert!(!required, "FZB_REQUIRE_REFERENCE=1 but the GE reference data is not at {}", path.display());
    eprintln!(
        "skipping: no GE reference data at {} (set FZB_REFERENCE to the reference directory)",
        path.display()
    );
    None
}

fn records(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

/// The parse options of a record's `ge_range` (`null` or `{name: n}`).
fn options(record: &Value) -> ParseOptions {
    let mut ranges = BTreeMap::new();
    if let Some(map) = record["ge_range"].as_object() {
        for (k, v) in map {
            ranges.insert(k.clone(), v.as_u64().expect("a count") as usize);
        }
    }
    ParseOptions { ranges, strict: false }
}

/// Parses a corpus grammar; the diagnostics' codes come along.
fn read(dir: &Path, record: &Value) -> (Result<Grammar, String>, Vec<String>) {
    let name = record["grammar"].as_str().expect("a grammar path");
    let text = std::fs::read_to_string(dir.join("grammars").join(name)).expect("the grammar file");
    let parsed = bnf::parse_with(FileId(0), &text, &options(record));
    let codes = parsed.diagnostics.iter().map(|d| d.code.as_str().to_string()).collect();
    match parsed.grammar {
        Some(g) => (Ok(g), codes),
        None => {
            let mut sources = fzb::SourceMap::new();
            sources.add(name, text);
            (Err(fzb::render::short(&parsed.diagnostics, &sources)), codes)
        }
    }
}

/// The grammar as the reference writes it: `[{"lhs", "choices": [[["T"|"NT", text]]]}]`.
fn as_json(g: &Grammar) -> Value {
    Value::Array(
        g.rules
            .iter()
            .map(|r| {
                let choices: Vec<Value> = r
                    .choices
                    .iter()
                    .map(|c| {
                        assert_eq!(c.weight, 1, "no weights in the corpus");
                        Value::Array(
                            c.symbols
                                .iter()
                                .map(|s| match s {
                                    Symbol::T(t) => serde_json::json!(["T", t]),
                                    Symbol::NT(n) => serde_json::json!(["NT", n]),
                                })
                                .collect(),
                        )
                    })
                    .collect();
                serde_json::json!({"lhs": r.lhs, "choices": choices})
            })
            .collect(),
    )
}

#[test]
fn corpus_grammars_parse_as_ponyge2_parses_them() {
    let Some(dir) = reference() else { return };
    let expected = records(&dir.join("parsed-grammars.jsonl"));
    assert_eq!(expected.len(), 41, "41 corpus grammars");
    let mut failures = Vec::new();
    println!("{:<50} {:>5} {:>7}  diagnostics", "grammar", "rules", "choices");
    for record in &expected {
        let name = record["grammar"].as_str().unwrap();
        let (grammar, codes) = read(&dir, record);
        let g = match grammar {
            Ok(g) => g,
            Err(e) => {
                failures.push(format!("{name}: does not parse:\n{e}"));
                continue;
            }
        };
        let choices: usize = g.rules.iter().map(|r| r.choices.len()).sum();
        println!(
            "{name:<50} {:>5} {choices:>7}  {}",
            g.rules.len(),
            if codes.is_empty() { "-".into() } else { codes.join(" ") }
        );
        if g.start() != record["start"].as_str() {
            failures.push(format!("{name}: start {:?}, expected {}", g.start(), record["start"]));
        }
        let got = as_json(&g);
        if got != record["rules"] {
            let first = got
                .as_array()
                .unwrap()
                .iter()
                .zip(record["rules"].as_array().unwrap())
                .find(|(a, b)| a != b)
                .map(|(a, b)| format!("\n  got      {a}\n  expected {b}"))
                .unwrap_or_else(|| " (a different number of rules)".into());
            failures.push(format!("{name}: rules differ{first}"));
        }
        let units: Vec<&str> =
            g.rules.iter().filter(|r| r.choices.len() == 1).map(|r| r.lhs.as_str()).collect();
        let expected_units: Vec<&str> =
            record["unit_rules"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
        if units != expected_units {
            failures.push(format!("{name}: unit rules {units:?}, expected {expected_units:?}"));
        }
        assert_eq!(record["python_mode"].as_bool(), Some(name.ends_with("pybnf")));
        // The corpus has none of PonyGE2's silent cases: the strict mode reads the same grammar.
        let text = std::fs::read_to_string(dir.join("grammars").join(name)).unwrap();
        let strict = bnf::parse_with(FileId(0), &text, &ParseOptions { strict: true, ..options(record) });
        if strict.grammar.as_ref() != Some(&g) {
            failures.push(format!("{name}: the strict mode reads it differently: {:?}", strict.diagnostics));
        }
    }
    println!("{} of {} grammars as PonyGE2 parses them", expected.len() - failures.len(), expected.len());
    assert!(
        failures.is_empty(),
        "{} of {} grammars differ:\n{}",
        failures.len(),
        expected.len(),
        failures.join("\n")
    );
}

#[test]
fn every_corpus_file_has_an_expected_parse() {
    let Some(dir) = reference() else { return };
    let listed: Vec<String> = records(&dir.join("parsed-grammars.jsonl"))
        .iter()
        .map(|r| r["grammar"].as_str().unwrap().to_string())
        .collect();
    let mut found = Vec::new();
    let mut stack = vec![dir.join("grammars")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                found
                    .push(p.strip_prefix(dir.join("grammars")).unwrap().to_string_lossy().replace('\\', "/"));
            }
        }
    }
    found.sort();
    let mut listed_sorted = listed.clone();
    listed_sorted.sort();
    assert_eq!(found, listed_sorted);
}

#[test]
fn mapping_vectors_map_as_ponyge2_maps_them() {
    let Some(dir) = reference() else { return };
    let vectors = records(&dir.join("mapping-vectors.jsonl"));
    assert_eq!(vectors.len(), 392, "392 mapping vectors");
    let mut compiled = BTreeMap::new();
    // Per grammar: vectors, agreeing, valid, wrapped.
    let mut table: BTreeMap<String, [usize; 4]> = BTreeMap::new();
    let mut failures = Vec::new();
    for v in &vectors {
        let id = v["id"].as_str().unwrap();
        let name = v["grammar"].as_str().unwrap().to_string();
        let key = (name.clone(), v["ge_range"].to_string());
        let grammar = compiled.entry(key).or_insert_with(|| {
            let g = read(&dir, v).0.unwrap_or_else(|e| panic!("{name}: {e}"));
            g.compile().unwrap_or_else(|e| panic!("{name}: {e}"))
        });
        let genome: Vec<u8> = v["genome"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| u8::try_from(c.as_u64().unwrap()).unwrap())
            .collect();
        let options =
            MapOptions { max_wraps: v["max_wraps"].as_u64().unwrap() as usize, ..MapOptions::default() };
        assert!(v["max_tree_depth"].is_null());
        let m = bnf::map(grammar, &genome, options);
        let expected_used = v["used_codons"].as_u64().map(|u| u as usize);
        let got_used = m.valid().then_some(m.used_codons);
        let ok = m.valid() != v["invalid"].as_bool().unwrap()
            && m.phenotype.as_deref() == v["phenotype"].as_str()
            && got_used == expected_used;
        let row = table.entry(name).or_default();
        row[0] += 1;
        row[1] += usize::from(ok);
        row[2] += usize::from(m.valid());
        row[3] += usize::from(m.valid() && m.used_codons > genome.len());
        if !ok {
            failures.push(format!(
                "{id}: got valid={} {:?} used={got_used:?}, expected invalid={} {} used={expected_used:?}",
                m.valid(),
                m.phenotype,
                v["invalid"],
                v["phenotype"]
            ));
        }
        // Pruning keeps the phenotype.
        if m.valid() {
            let pruned = bnf::prune(&genome, &m);
            assert_eq!(bnf::map(grammar, &pruned, options), m, "{id}: pruned genome maps differently");
        }
    }
    println!("{:<50} {:>7} {:>6} {:>5} {:>7}", "grammar", "vectors", "agree", "valid", "wrapped");
    for (name, [n, ok, valid, wrapped]) in &table {
        println!("{name:<50} {n:>7} {ok:>6} {valid:>5} {wrapped:>7}");
    }
    println!("{} of {} vectors as PonyGE2 maps them", vectors.len() - failures.len(), vectors.len());
    assert!(
        failures.is_empty(),
        "{} of {} vectors differ:\n{}",
        failures.len(),
        vectors.len(),
        failures.join("\n")
    );
}

#[test]
fn corpus_grammars_print_and_read_back() {
    let Some(dir) = reference() else { return };
    for record in records(&dir.join("parsed-grammars.jsonl")) {
        let name = record["grammar"].as_str().unwrap();
        let g = read(&dir, &record).0.unwrap_or_else(|e| panic!("{name}: {e}"));
        let text = bnf::print::print(&g);
        let strict = ParseOptions { strict: true, ..ParseOptions::default() };
        let back = bnf::parse_with(FileId(0), &text, &strict);
        let errors: Vec<_> = back.diagnostics.iter().filter(|d| d.severity == Severity::Error).collect();
        assert!(errors.is_empty(), "{name}: printed grammar does not read back: {errors:?}\n{text}");
        assert_eq!(back.grammar.as_ref(), Some(&g.normalized()), "{name}:\n{text}");
    }
}
