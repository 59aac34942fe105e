//! Properties of the BNF machinery (proptest): the parser never panics and keeps its spans inside
//! the file, whatever the bytes; printing reads back (`parse(print(g)) == g.normalized()`);
//! weights act as repeated alternatives; mapping stays within its codon budget and pruning keeps
//! the phenotype.

use fzb::bnf::{self, Choice, Grammar, MapOptions, ParseOptions, RuleDef, Symbol};
use fzb::{FileId, Severity, SourceMap};
use proptest::prelude::*;

/// Parses bytes in both modes and checks the invariants of the result.
fn parse_checked(bytes: &[u8]) {
    for strict in [false, true] {
        let options =
            ParseOptions { strict, ..ParseOptions::default() }.with_ranges(["dataset_n_vars=3"]).unwrap();
        let parsed = bnf::parse::parse_bytes(FileId(0), bytes, &options);
        let errors = parsed.diagnostics.iter().any(|d| d.severity == Severity::Error);
        assert_eq!(parsed.grammar.is_some(), !errors, "a grammar exactly when there is no error");
        let text = String::from_utf8_lossy(bytes).into_owned();
        for d in &parsed.diagnostics {
            assert!(bnf::BnfCode::of(d.code).is_some(), "{d:?}");
            for l in &d.labels {
                let (s, e) = (l.span.start as usize, l.span.end as usize);
                assert!(s <= e && e <= text.len(), "{d:?} in {text:?}");
                if std::str::from_utf8(bytes).is_ok() {
                    assert!(text.is_char_boundary(s) && text.is_char_boundary(e), "{d:?} in {text:?}");
                }
            }
        }
        if let Some(g) = &parsed.grammar {
            assert_eq!(parsed.spans.len(), g.rules.len());
            // Every grammar that parses compiles and maps.
            let c = g.compile().expect("a parsed grammar compiles");
            let _ = bnf::map(&c, &[7, 200, 3, 0, 255], MapOptions { max_wraps: 2, ..MapOptions::default() });
        }
        let mut sources = SourceMap::new();
        sources.add("fuzz.bnf", text);
        fzb::render::short(&parsed.diagnostics, &sources);
        fzb::render::human(&parsed.diagnostics, &sources, false);
        fzb::render::json(&parsed.diagnostics, &sources);
    }
}

/// Text made of the dialect's delimiters and a few words, so that most of it is nearly a grammar.
fn bnf_like() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("<a>"),
        Just("<b>"),
        Just("<"),
        Just(">"),
        Just(" ::= "),
        Just("::="),
        Just(" "),
        Just("\n"),
        Just("\r\n"),
        Just("\r"),
        Just("\t"),
        Just("|"),
        Just("#"),
        Just("'"),
        Just("\""),
        Just("x"),
        Just("y z"),
        Just("\\"),
        Just("\\n"),
        Just("\\x4"),
        Just("\\x41"),
        Just("\\u00e9"),
        Just("\\U00110000"),
        Just("\\ud800"),
        Just("\\N{A}"),
        Just("GE_RANGE:"),
        Just("GE_RANGE:3"),
        Just("GE_RANGE:dataset_n_vars"),
        Just("GE_RANGE:xyz"),
        Just("GE_RANGE:99999999999999999999"),
        Just("@weight("),
        Just("@weight(2)"),
        Just("@weight(0)"),
        Just(")"),
        Just("''"),
        Just("é"),
        Just("\u{2028}"),
        Just("\u{feff}"),
        Just("<a> ::= "),
        Just("\n<b> ::= "),
    ];
    prop::collection::vec(piece, 0..40).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        parse_checked(&bytes);
    }

    #[test]
    fn grammar_like_text_never_panics(text in bnf_like()) {
        parse_checked(text.as_bytes());
    }

    #[test]
    fn printed_grammars_read_back(g in grammar()) {
        let text = bnf::print::print(&g);
        for strict in [false, true] {
            let parsed = bnf::parse_with(FileId(0), &text, &ParseOptions { strict, ..ParseOptions::default() });
            let errors: Vec<_> = parsed.diagnostics.iter().filter(|d| d.severity == Severity::Error).collect();
            prop_assert!(errors.is_empty(), "{errors:?}\n{text}");
            prop_assert_eq!(parsed.grammar.as_ref(), Some(&g.normalized()), "{}", text);
        }
    }

    #[test]
    fn weights_map_as_repeated_alternatives(
        g in grammar(),
        genome in prop::collection::vec(any::<u8>(), 1..60),
        wraps in 0usize..3,
    ) {
        let expanded = Grammar {
            rules: g.rules.iter().map(|r| RuleDef {
                lhs: r.lhs.clone(),
                choices: r.choices.iter()
                    .flat_map(|c| std::iter::repeat_n(Choice { symbols: c.symbols.clone(), weight: 1 }, c.weight.max(1) as usize))
                    .collect(),
            }).collect(),
        };
        let options = MapOptions { max_wraps: wraps, ..MapOptions::default() };
        let a = bnf::map(&g.compile().unwrap(), &genome, options);
        let b = bnf::map(&expanded.compile().unwrap(), &genome, options);
        prop_assert_eq!(a, b);
    }

    #[test]
    fn mapping_keeps_its_budget_and_pruning_keeps_the_phenotype(
        g in grammar(),
        genome in prop::collection::vec(any::<u8>(), 1..60),
        wraps in 0usize..3,
        consume in any::<bool>(),
    ) {
        let options = MapOptions { max_wraps: wraps, unit_rules_consume: consume, ..MapOptions::default() };
        let c = g.compile().unwrap();
        let m = bnf::map(&c, &genome, options);
        if m.valid() {
            prop_assert!(m.used_codons <= genome.len() * (wraps + 1));
            let pruned = bnf::prune(&genome, &m);
            prop_assert!(!pruned.is_empty() && pruned.len() <= genome.len());
            prop_assert_eq!(&bnf::map(&c, &pruned, options), &m);
        }
        // Phenotypes are the same through the printed and re-read grammar.
        let back = bnf::parse(&bnf::print::print(&g)).unwrap().compile().unwrap();
        prop_assert_eq!(bnf::map(&back, &genome, options).phenotype, m.phenotype);
    }
}

/// Terminal text, including every delimiter and escape-looking sequence of the dialect.
fn terminal() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("x"),
        Just(" "),
        Just("  "),
        Just("\t"),
        Just("\n"),
        Just("\r"),
        Just("'"),
        Just("\""),
        Just("<"),
        Just(">"),
        Just("<a>"),
        Just("|"),
        Just("#"),
        Just("\\"),
        Just("\\n"),
        Just("::="),
        Just(" ::= "),
        Just("GE_RANGE:2"),
        Just("@weight(3)"),
        Just("é"),
        Just("\u{1}"),
        Just("\u{7f}"),
        Just("\u{a0}"),
        Just("\u{2028}"),
        Just("("),
        Just(")"),
        Just(":"),
    ];
    prop::collection::vec(piece, 0..5).prop_map(|v| v.concat())
}

/// Grammars of up to five rules `<r0>`…`<r4>` whose references are all defined; rule 0 always
/// has a terminal-only alternative so that some genomes map.
fn grammar() -> impl Strategy<Value = Grammar> {
    (1usize..5).prop_flat_map(|n| {
        let symbol =
            prop_oneof![terminal().prop_map(Symbol::T), (0..n).prop_map(|k| Symbol::NT(format!("<r{k}>")))];
        let choice = (prop::collection::vec(symbol, 0..5), prop_oneof![Just(1u32), 0u32..5])
            .prop_map(|(symbols, weight)| Choice { symbols, weight });
        let rule = prop::collection::vec(choice, 1..5);
        (prop::collection::vec(rule, n), terminal()).prop_map(|(rules, t)| {
            let mut rules: Vec<RuleDef> = rules
                .into_iter()
                .enumerate()
                .map(|(k, choices)| RuleDef { lhs: format!("<r{k}>"), choices })
                .collect();
            rules[0].choices.push(Choice { symbols: vec![Symbol::T(t)], weight: 1 });
            Grammar { rules }
        })
    })
}

#[test]
fn pathological_inputs_are_diagnostics() {
    parse_checked("<a> ::= ".repeat(50).as_bytes());
    parse_checked(format!("<a> ::= x{}", " |".repeat(50)).as_bytes());
    parse_checked(b"<a> ::= GE_RANGE:65537");
    let p = bnf::parse_with(FileId(0), "<a> ::= GE_RANGE:65536", &ParseOptions::default());
    assert_eq!(p.grammar.unwrap().rules[0].choices.len(), 65_536);
    // Long runs of `<` and long names cost linear time in the rule splitting (PonyGE2's regular
    // expression is quadratic there); these take milliseconds.
    for text in [
        format!("<a> ::= {}", "<".repeat(100_000)),
        format!("<a> ::= {}", "<a".repeat(50_000)),
        format!("<{}> ::= x", "a>::=".repeat(20_000)),
        format!("{}<a> ::= x", "<".repeat(100_000)),
    ] {
        let p = bnf::parse_with(FileId(0), &text, &ParseOptions::default());
        assert!(!p.has_errors(), "{:?}", p.diagnostics.first());
    }
}

#[test]
fn docs_list_every_code() {
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/bnf.md")).unwrap();
    let rows: Vec<(String, String)> = docs
        .lines()
        .filter_map(|l| l.strip_prefix("| `G"))
        .map(|l| {
            let cells: Vec<&str> = l.split(" | ").collect();
            (format!("G{}", cells[0].trim_end_matches('`')), cells[1].trim_matches('`').to_string())
        })
        .collect();
    let catalogue: Vec<(String, String)> =
        bnf::BnfCode::ALL.iter().map(|c| (c.as_str().to_string(), c.name().to_string())).collect();
    assert_eq!(rows, catalogue, "docs/bnf.md's table of codes and src/bnf/codes.rs differ");
}

#[test]
fn every_code_has_an_example() {
    let examples: &[(&str, &[u8])] = &[
        ("G0001", b"<a> ::= \xff"),
        ("G0101", b"# nothing but a comment\n"),
        ("G0102", b"<a> ::= <b>"),
        ("G0103", b"<a> ::= x\n<a> ::= y"),
        ("G0104", b"<a> ::=\n<b> ::= x"),
        ("G0105", b"<a> ::= '\\x4'"),
        ("G0106", b"<a> ::= GE_RANGE:n_cols"),
        ("G0107", b"<a> ::= x @weight(0)"),
        ("G0201", b"<a> ::= don't"),
        ("G0202", b"<a> ::= x |"),
        ("G0203", b"<a> ::= x # c\n  y"),
        ("G0204", b"grammar:\n<a> ::= x"),
        ("G0205", b"<a> ::= GE_RANGE:2 more"),
        ("G0206", b"<a> ::= @weight(2) x"),
        ("G0207", b"# <b> ::= y\n<a> ::= x"),
        ("G0301", b"<a> ::= x\n<b> ::= y"),
        ("G0302", b"<a> ::= <a>x"),
        ("G0303", b"<a> ::= x @weight(300)"),
    ];
    for code in bnf::BnfCode::ALL {
        if *code == bnf::BnfCode::TooLarge {
            continue; // pest's call limit: not reachable with a small file
        }
        let (_, text) = examples
            .iter()
            .find(|(c, _)| *c == code.as_str())
            .unwrap_or_else(|| panic!("no example of {}", code.as_str()));
        let parsed = bnf::parse::parse_bytes(FileId(0), text, &ParseOptions::default());
        let codes: Vec<&str> = parsed.diagnostics.iter().map(|d| d.code.as_str()).collect();
        assert!(codes.contains(&code.as_str()), "{}: {codes:?}", code.as_str());
    }
}
