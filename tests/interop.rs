//! FLL, FCL and FLD interop: diagnostics (snapshots, one per problem, every `I…` code at least
//! once and documented), round trips between FLL, FCL and `.fzb` that preserve evaluation, the
//! `fzb eval --fld` / `fzb convert` commands end to end, and never panicking on any input.
//! Tests that use the shared reference engines skip when it is absent (see interop_conformance).

mod common;
use common::{fzb, stderr, stdout};

use std::path::{Path, PathBuf};

use fzb::engine::Engine;
use fzb::interop::{self, Format, ImportOptions, InteropCode};
use fzb::plan::{Compat, Plan};
use fzb::{Severity, SourceMap};
use proptest::prelude::*;

fn import(name: &str, text: &[u8], options: ImportOptions) -> interop::Imported {
    let format = Format::of_path(name).expect("an .fll or .fcl name");
    interop::import(name, text, format, &options)
}

fn plan(name: &str, text: &str) -> Plan {
    let i = import(name, text.as_bytes(), ImportOptions::default());
    let e = i.engine.unwrap_or_else(|| panic!("{name}:\n{}", fzb::render::short(&i.diagnostics, &i.sources)));
    interop::to_plan(&e, &i.sources, "engine")
}

// ---------------------------------------------------------------------------------------------
// Diagnostics

/// A problem per case: (snapshot name, file name, text, skip Takagi-Sugeno).
fn cases() -> Vec<(&'static str, &'static str, String, bool)> {
    let deep = format!(
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: t Triangle 0 0.5 1\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid\n  term: t Triangle 0 0.5 1\nRuleBlock: r\n  implication: Minimum\n  rule: if {}x is t{} then y is t\n",
        "(".repeat(70),
        ")".repeat(70)
    );
    let typos = BASE.replace(
        "{rules}",
        "  rule: if servise is poor then tip is cheep\n  rule: if service is pour then tip is cheap\n",
    );
    let mut v: Vec<(&'static str, &'static str, String, bool)> =
        CASES.iter().map(|(a, b, c, d)| (*a, *b, c.to_string(), *d)).collect();
    v.push(("fll_unknown_variable", "a.fll", typos, false));
    v.push(("fll_rule_too_deep", "a.fll", deep, false));
    v.push(("fll_takagi_sugeno_integrated", "a.fll", ts_centroid(), false));
    // The type named: the term Tsukamoto cannot invert.
    let tsukamoto = TSUKAMOTO_TRIANGLE.replace("WeightedAverage Automatic", "WeightedSum Tsukamoto");
    v.push(("fll_tsukamoto_not_monotonic", "a.fll", tsukamoto, false));
    v
}

const CASES: &[(&str, &str, &str, bool)] = &[
    ("fll_not_key_value", "a.fll", "Engine: e\nInputVariable: x\n  range 0 1\n", false),
    ("fll_outside_section", "a.fll", "range: 0 1\nEngine: e\n", false),
    (
        "fll_unknown_term_type",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: low Triangel 0 0.5 1\n",
        false,
    ),
    (
        "fll_wrong_parameter_count",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: low Triangle 0 0.5\n",
        false,
    ),
    (
        "fll_not_a_number",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 one\n  term: low Triangle 0 0.5 1\n",
        false,
    ),
    (
        "fll_empty_range",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 1 0\n  term: low Triangle 0 0.5 1\n",
        false,
    ),
    (
        "fll_unsorted_discrete",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: low Discrete 0 1 0.8 0 0.5 0.5\n",
        false,
    ),
    (
        "fll_function_reads_a_variable",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: low Function x * y\n",
        false,
    ),
    (
        "fll_bad_formula",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: low Function (x + 1\n",
        false,
    ),
    ("fll_unknown_setting", "a.fll", ENGINE_WITH_TYPO, false),
    ("fll_repeated_setting", "a.fll", ENGINE_REPEATED, false),
    (
        "fll_duplicate_names",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: t Triangle 0 0.5 1\n  term: t Triangle 0 0.5 1\nInputVariable: x\n  range: 0 1\n  term: u Triangle 0 0.5 1\n",
        false,
    ),
    ("fll_rule_syntax", "a.fll", ENGINE_RULE_SYNTAX, false),
    ("fll_and_without_conjunction", "a.fll", ENGINE_NO_CONJUNCTION, false),
    ("fll_no_defuzzifier", "a.fll", ENGINE_NO_DEFUZZIFIER, false),
    ("fll_no_aggregation", "a.fll", ENGINE_NO_AGGREGATION, false),
    ("fll_weighted_automatic_mixed", "a.fll", TSUKAMOTO_TRIANGLE, false),
    ("fis_problems", "a.fis", FIS_PROBLEMS, false),
    ("fll_takagi_sugeno_skipped", "a.fll", ENGINE_HYBRID, true),
    ("fll_reads_skipped_output", "a.fll", ENGINE_HYBRID_READS_TS, true),
    (
        "fll_linear_input_term",
        "a.fll",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: t Linear 1 2\n",
        false,
    ),
    ("fcl_unclosed_comment", "a.fcl", "FUNCTION_BLOCK f (* never closed\n", false),
    ("fcl_unknown_method", "a.fcl", FCL_UNKNOWN_METHOD, false),
    (
        "fcl_undeclared_variable",
        "a.fcl",
        "FUNCTION_BLOCK f\nVAR_INPUT x : REAL; END_VAR\nFUZZIFY y\n  TERM t := (0, 0) (1, 1);\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n",
        false,
    ),
    ("fcl_function_term", "a.fcl", FCL_FUNCTION, false),
    (
        "fcl_term_parameter_is_a_variable",
        "a.fcl",
        "FUNCTION_BLOCK f\nVAR_INPUT x : REAL; END_VAR\nFUZZIFY x\n  TERM t := TRIAN 0 x 1;\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n",
        false,
    ),
    ("fcl_output_needs_a_range", "a.fcl", FCL_NO_RANGE, false),
    ("fcl_rule_syntax", "a.fcl", FCL_RULE_SYNTAX, false),
];

const ENGINE_WITH_TYPO: &str = "Engine: e
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  defuzifier: Centroid 100
  aggregation: Maximum
  term: t Triangle 0 0.5 1
";

const ENGINE_REPEATED: &str = "Engine: e
InputVariable: x
  range: 0 1
  range: 0 2
  term: t Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: t Triangle 0 0.5 1
RuleBlock: r
  implication: Minimum
  rule: if x is t then y is t
";

/// A working engine whose rules are the test's: `{rules}` is replaced.
const BASE: &str = "Engine: e
InputVariable: service
  range: 0 10
  term: poor Triangle 0 0 5
  term: good Triangle 0 5 10
OutputVariable: tip
  range: 0 30
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: cheap Triangle 0 5 10
  term: generous Triangle 20 25 30
RuleBlock: r
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
{rules}";

const ENGINE_RULE_SYNTAX: &str = "Engine: e
InputVariable: service
  range: 0 10
  term: poor Triangle 0 0 5
OutputVariable: tip
  range: 0 30
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: cheap Triangle 0 5 10
RuleBlock: r
  implication: Minimum
  rule: if service is poor tip is cheap
  rule: service is poor then tip is cheap
  rule: if (service is poor then tip is cheap
  rule: if service is poor then tip is cheap with much
  rule: if service is poor then tip is cheap junk
";

const ENGINE_NO_CONJUNCTION: &str = "Engine: e
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: t Triangle 0 0.5 1
RuleBlock: r
  conjunction: none
  implication: none
  rule: if x is t and x is t then y is t
";

const ENGINE_NO_DEFUZZIFIER: &str = "Engine: e
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  term: t Triangle 0 0.5 1
";

const ENGINE_NO_AGGREGATION: &str = "Engine: e
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  aggregation: none
  defuzzifier: Centroid 100
  term: t Triangle 0 0.5 1
RuleBlock: r
  implication: Minimum
  rule: if x is t then y is t
";

const ENGINE_HYBRID: &str = "Engine: hybrid
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: m
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: t Triangle 0 0.5 1
OutputVariable: ts
  range: 0 1
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: low Constant 0.2
  term: high Linear 0.5 0.1
RuleBlock: r
  implication: Minimum
  rule: if x is t then m is t and ts is low
  rule: if x is t then ts is high
";

/// Takagi-Sugeno terms under an integral defuzzifier (an error).
fn ts_centroid() -> String {
    ENGINE_HYBRID.replace(
        "aggregation: none\n  defuzzifier: WeightedAverage TakagiSugeno",
        "aggregation: Maximum\n  defuzzifier: Centroid",
    )
}

/// A Tsukamoto output with a term it cannot invert (an error).
const TSUKAMOTO_TRIANGLE: &str = "Engine: e
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: y
  range: 0 1
  defuzzifier: WeightedAverage Automatic
  term: up Ramp 0 1
  term: peak Triangle 0 0.5 1
RuleBlock: r
  rule: if x is t then y is up
";

/// A FIS file with a problem on most lines.
const FIS_PROBLEMS: &str = "[System]
Name='broken'
NumInputs=2
AndMethod='minimum'
DefuzzMethod='centroid'
Colour='blue'

[Input1]
Name='x'
Range=[1 0]
MF1='low':'trimff',[0 0 1]
MF2='high':'trimf',[0 1]

[Output1]
Name='y'
Range=[0 1]
MF1='a':'linear',[1 2]

[Rules]
1 , 1 (1) : 3
1.7 , 1 (1) : 1
0 , 1 (1) : 1
";

const ENGINE_HYBRID_READS_TS: &str = "Engine: hybrid
InputVariable: x
  range: 0 1
  term: t Triangle 0 0.5 1
OutputVariable: m
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: t Triangle 0 0.5 1
OutputVariable: ts
  range: 0 1
  defuzzifier: WeightedAverage
  term: low Constant 0.2
RuleBlock: r
  implication: Minimum
  rule: if ts is low then m is t
";

const FCL_UNKNOWN_METHOD: &str = "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x TERM t := (0, 0) (1, 1); END_FUZZIFY
DEFUZZIFY y
  TERM t := TRIAN 0 0.5 1;
  METHOD : CENTER;
END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS t THEN y IS t;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

const FCL_FUNCTION: &str = "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x TERM t := (0, 0) (1, 1); END_FUZZIFY
DEFUZZIFY y
  TERM t := FUNCTION x * 2;
  METHOD : COGS;
END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS t THEN y IS t;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

const FCL_NO_RANGE: &str = "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x TERM t := (0, 0) (1, 1); END_FUZZIFY
DEFUZZIFY y
  TERM t := GBELL 1 2 3;
  METHOD : COG;
END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS t THEN y IS t;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

const FCL_RULE_SYNTAX: &str = "FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x TERM t := (0, 0) (1, 1); END_FUZZIFY
DEFUZZIFY y
  RANGE := (0 .. 1);
  TERM t := TRIAN 0 0.5 1;
  METHOD : COG;
END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS t THEN y t;
  RULE 2 : IF x IS NOT u THEN y IS t;
  RULE 3 : IF x IS t THEN y IS t WITH;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

fn render(name: &str, text: &str, diags: &[fzb::Diagnostic], sources: &SourceMap) -> String {
    format!("----- {name}\n{text}\n----- DIAGNOSTICS\n{}", fzb::render::short(diags, sources))
}

#[test]
fn every_problem_is_a_diagnostic_with_its_line() {
    let mut seen: Vec<InteropCode> = Vec::new();
    for (snapshot, file, text, skip) in &cases() {
        let options = ImportOptions { skip_takagi_sugeno: *skip, ..ImportOptions::default() };
        let i = import(file, text.as_bytes(), options);
        assert!(!i.diagnostics.is_empty(), "{snapshot}: no diagnostic");
        let warning_only = snapshot.ends_with("skipped") || *snapshot == "fll_repeated_setting";
        assert_eq!(i.engine.is_some(), warning_only, "{snapshot}: engine despite errors (or none without)");
        for d in &i.diagnostics {
            let code =
                InteropCode::ALL.iter().find(|c| c.as_str() == d.code.as_str()).expect("an interop code");
            seen.push(*code);
        }
        insta::assert_snapshot!(
            format!("interop_{snapshot}"),
            render(file, text, &i.diagnostics, &i.sources)
        );
    }
    let not_utf8 = import("junk.fll", b"Engine: e\n\xff\xfe", ImportOptions::default());
    assert_eq!(not_utf8.diagnostics[0].code.as_str(), "I0002");
    seen.push(InteropCode::NotText);
    seen.extend(conversion_codes());
    for code in InteropCode::ALL {
        assert!(seen.contains(code), "no test shows {} ({})", code.as_str(), code.summary());
    }
}

/// The codes conversions report (see `conversions_say_what_they_cannot_express`).
fn conversion_codes() -> Vec<InteropCode> {
    let mut out = Vec::new();
    for (_, diags, _) in conversions() {
        for d in diags {
            out.extend(InteropCode::ALL.iter().filter(|c| c.as_str() == d.code.as_str()));
        }
    }
    out
}

#[test]
fn every_code_is_documented() {
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/interop.md")).unwrap();
    for code in InteropCode::ALL {
        assert!(
            docs.contains(&format!("| `{}` |", code.as_str())),
            "docs/interop.md lacks a row for {}",
            code.as_str()
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Conversions

const CHAINED: &str = "Engine: chained
InputVariable: x
  range: 0 1
  lock-range: true
  term: low Triangle 0 0 1
  term: high Triangle 0 1 1
OutputVariable: y
  range: 0 1
  lock-range: true
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0
  term: low Triangle 0 0 1
  term: high Triangle 0 1 1
OutputVariable: z
  range: 0 1
  lock-range: true
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0
  term: low Triangle 0 0 1
RuleBlock: r
  conjunction: Minimum
  implication: Minimum
  activation: Highest 1
  rule: if x is low then y is high
  rule: if y is high then z is low with 1.5
";

/// Each conversion that cannot be exact, what it reports, and the source it reports on.
fn conversions() -> Vec<(&'static str, Vec<fzb::Diagnostic>, SourceMap)> {
    let i = import("chained.fll", CHAINED.as_bytes(), ImportOptions::default());
    let e = i.engine.expect("imports");
    let (_, to_fzb) = interop::to_fzb(&e, &i.sources, "chained.fll");
    let (_, to_fcl) = interop::to_fcl(&e, &i.sources);
    let tipper = BASE.replace("{rules}", "  rule: if service is poor then tip is cheap\n");
    let i2 = import("tipper.fll", tipper.as_bytes(), ImportOptions::default());
    let e2 = i2.engine.expect("imports");
    let (_, tipper_fzb) = interop::to_fzb(&e2, &i2.sources, "tipper.fll");
    vec![
        ("chained.fll → .fzb", to_fzb, i.sources.clone()),
        ("chained.fll → FCL", to_fcl, i.sources),
        ("tipper.fll → .fzb", tipper_fzb, i2.sources),
    ]
}

#[test]
fn conversions_say_what_they_cannot_express() {
    let mut text = String::new();
    for (what, diags, sources) in conversions() {
        text.push_str(&format!("----- {what}\n{}", fzb::render::short(&diags, &sources)));
    }
    let codes: Vec<String> =
        conversions().into_iter().flat_map(|(_, d, _)| d).map(|d| d.code.as_str().to_string()).collect();
    assert!(codes.contains(&"I0501".to_string()) && codes.contains(&"I0502".to_string()), "{text}");
    insta::assert_snapshot!("interop_conversion_diagnostics", text);
}

/// Values of `plan` at `rows` (in order, one engine).
fn evaluate(plan: Plan, rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut e = Engine::new(plan.validated().unwrap());
    rows.iter()
        .map(|r| {
            e.eval(r).unwrap();
            e.outputs().to_vec()
        })
        .collect()
}

fn grid(plan: &Plan, n: usize) -> Vec<Vec<f64>> {
    let vars: Vec<(f64, f64)> = plan.inputs.iter().map(|v| (plan.var(*v).min, plan.var(*v).max)).collect();
    let mut rows = vec![Vec::new()];
    for (lo, hi) in vars {
        rows = rows
            .into_iter()
            .flat_map(|r| {
                (0..n).map(move |k| {
                    let mut r = r.clone();
                    r.push(lo + (hi - lo) * k as f64 / (n - 1) as f64);
                    r
                })
            })
            .collect();
    }
    rows
}

/// |a − b| ≤ tol, nan = nan; `default` stands in for nan in `b` (the .fzb side) where `a` is nan.
fn assert_close(what: &str, a: &[Vec<f64>], b: &[Vec<f64>], tol: f64, fzb_default: Option<&[f64]>) {
    for (r, (x, y)) in a.iter().zip(b).enumerate() {
        for (k, (p, q)) in x.iter().zip(y).enumerate() {
            let ok = if p.is_nan() {
                q.is_nan() || fzb_default.is_some_and(|d| d[k] == *q)
            } else {
                (p - q).abs() <= tol * p.abs().max(1.0)
            };
            assert!(ok, "{what}: row {r} output {k}: {p} vs {q}");
        }
    }
}

fn fzb_plan(text: &str) -> Plan {
    let checked = fzb::check_source("converted.fzb", text);
    let model = checked
        .model
        .unwrap_or_else(|| panic!("{text}\n{}", fzb::render::short(&checked.diagnostics, &checked.sources)));
    fzb::plan::compile_named(&model, &checked.sources, None).unwrap()
}

/// FLL → FLL (identical results), → FCL → fzb (exact at resolution 1000), → .fzb (exact but for
/// the default where nothing fires), and back to FLL from the .fzb.
fn round_trip_fll(name: &str, text: &str, rows_per_input: usize) {
    let original = plan(&format!("{name}.fll"), text);
    let rows = grid(&original, rows_per_input);
    let want = evaluate(original.clone(), &rows);
    let i = import(&format!("{name}.fll"), text.as_bytes(), ImportOptions::default());
    let engine = i.engine.unwrap();

    let (fll, _) = interop::to_fll(&engine);
    let again = evaluate(plan(&format!("{name}2.fll"), &fll), &rows);
    assert_close(&format!("{name}: FLL → FLL"), &want, &again, 0.0, None);

    let (fcl, fcl_diags) = interop::to_fcl(&engine, &i.sources);
    if !fcl_diags.iter().any(|d| d.severity == Severity::Error) {
        let back = evaluate(plan(&format!("{name}.fcl"), &fcl), &rows);
        let exact = engine.outputs.iter().all(|o| o.defuzzifier.resolution == 1000);
        let tol = if exact { 1e-9 } else { 1e-2 };
        assert_close(&format!("{name}: FLL → FCL\n{fcl}"), &want, &back, tol, None);
    }

    let (fzb_text, diags) = interop::to_fzb(&engine, &i.sources, name);
    if diags.iter().any(|d| d.severity == Severity::Error) {
        return;
    }
    let fzb = fzb_plan(&fzb_text);
    let defaults: Vec<f64> =
        fzb.outputs.iter().map(|v| fzb.var(*v).output.as_ref().unwrap().default).collect();
    let via_fzb = evaluate(fzb.clone(), &rows);
    assert_close(&format!("{name}: FLL → .fzb\n{fzb_text}"), &want, &via_fzb, 1e-9, Some(&defaults));

    let checked = fzb::check_source("converted.fzb", &fzb_text);
    let (raised, _) = interop::from_plan(&fzb, &checked.sources).expect("a converted engine exports");
    let (fll2, _) = interop::to_fll(&raised);
    let back = evaluate(plan(&format!("{name}3.fll"), &fll2), &rows);
    assert_close(&format!("{name}: .fzb → FLL\n{fll2}"), &via_fzb, &back, 1e-9, None);
}

#[test]
fn round_trips_preserve_evaluation_on_built_in_engines() {
    round_trip_fll("tipper", &BASE.replace("{rules}", "  rule: if service is poor then tip is cheap\n  rule: if service is good then tip is generous with 0.5\n"), 41);
    round_trip_fll(
        "larsen",
        &BASE.replace("implication: Minimum", "implication: AlgebraicProduct").replace("Centroid 100", "Centroid 1000").replace(
            "{rules}",
            "  rule: if service is very poor or service is not good then tip is cheap\n  rule: if service is somewhat good then tip is generous\n",
        ),
        33,
    );
    // The heater example: .fzb → FLL → fzb gives the same numbers.
    let source =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/heater.fzb")).unwrap();
    let heater = fzb_plan(&source);
    let checked = fzb::check_source("converted.fzb", &source);
    let (engine, warnings) = interop::from_plan(&heater, &checked.sources).unwrap();
    assert!(warnings.iter().all(|w| w.severity == Severity::Warning));
    let rows = grid(&heater, 101);
    let (fll, _) = interop::to_fll(&engine);
    assert_close(
        "heater → FLL",
        &evaluate(heater, &rows),
        &evaluate(plan("heater.fll", &fll), &rows),
        1e-12,
        None,
    );
}

/// `.fzb` Takagi-Sugeno and Tsukamoto outputs export to FLL as fuzzylite's weighted
/// defuzzifiers of that type and evaluate alike at every temperature (`weighted_average`: the
/// primitive's DOA cancels); `weighted_sum` exports with a warning (fzb weighs it by the DOA), and
/// a weighted mean of Mamdani centroids, fzb's own, is refused.
#[test]
fn weighted_outputs_export_to_fuzzylite_weighted_defuzzifiers() {
    for (terms, fll_kind) in [
        (["constant(0)", "constant(4)", "constant(9)"], "WeightedAverage TakagiSugeno"),
        (["constant(0)", "constant(4)", "function(0.05 * temperature + 5)"], "WeightedAverage TakagiSugeno"),
        (["ramp(5, 0)", "ramp(0, 10)", "ramp(5, 10)"], "WeightedAverage Tsukamoto"),
    ] {
        let source = common::heater_with(terms, "weighted_average");
        let heater = fzb_plan(&source);
        let checked = fzb::check_source("converted.fzb", &source);
        let (engine, warnings) = interop::from_plan(&heater, &checked.sources).unwrap();
        assert!(warnings.iter().all(|w| w.severity == Severity::Warning));
        let (fll, _) = interop::to_fll(&engine);
        assert!(fll.contains(fll_kind), "{fll}");
        let rows = grid(&heater, 101);
        let what = format!("{terms:?} → FLL");
        assert_close(
            &what,
            &evaluate(heater, &rows),
            &evaluate(plan("heater.fll", &fll), &rows),
            1e-12,
            None,
        );
    }
    let sum = common::heater_with(["constant(0)", "constant(4)", "constant(9)"], "weighted_sum");
    let checked = fzb::check_source("converted.fzb", &sum);
    let (engine, warnings) = interop::from_plan(&fzb_plan(&sum), &checked.sources).unwrap();
    assert!(warnings.iter().any(|w| w.message.contains("DOA of `heat`")), "{warnings:?}");
    assert!(interop::to_fll(&engine).0.contains("WeightedSum TakagiSugeno"));
    let mamdani = common::heater_with(
        ["triangle(0, 0, 5)", "triangle(0, 5, 10)", "triangle(5, 10, 10)"],
        "weighted_average",
    );
    let checked = fzb::check_source("converted.fzb", &mamdani);
    let errors = interop::from_plan(&fzb_plan(&mamdani), &checked.sources).unwrap_err();
    assert!(errors.iter().any(|e| e.message.contains("term centroids")), "{errors:?}");
}

#[test]
fn multi_primitive_hierarchies_do_not_export() {
    let source = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ca_gs.fzb")).unwrap();
    let checked = fzb::check_source("examples/ca_gs.fzb", &source);
    let model = checked.model.expect("the example checks");
    let plan = fzb::plan::compile_named(&model, &checked.sources, None).unwrap();
    let errors = interop::from_plan(&plan, &checked.sources).unwrap_err();
    assert_eq!(errors[0].code.as_str(), "I0501");
    assert!(errors[0].message.contains("primitive behaviors"), "{}", errors[0].message);
}

fn reference() -> Option<PathBuf> {
    let dir = std::env::var("FZB_REFERENCE").unwrap_or_else(|_| "../shared/reference".into());
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    if path.is_dir() {
        return Some(path);
    }
    assert!(
        std::env::var("FZB_REQUIRE_REFERENCE").as_deref() != Ok("1"),
        "FZB_REQUIRE_REFERENCE=1 but the reference data is not at {}",
        path.display()
    );
    eprintln!("skipping: no reference data at {} (set FZB_REFERENCE)", path.display());
    None
}

#[test]
fn round_trips_preserve_evaluation_on_the_reference_engines() {
    let Some(r) = reference() else { return };
    let base = r.join("fuzzylite/pyfuzzylite/fuzzylite/examples/mamdani");
    let mut names = Vec::new();
    for dir in [base.clone(), base.join("matlab")] {
        for e in std::fs::read_dir(&dir).unwrap().flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "fll") {
                names.push(p);
            }
        }
    }
    names.sort();
    assert!(names.len() >= 9);
    for p in names {
        let text = std::fs::read_to_string(&p).unwrap();
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        round_trip_fll(&name, &text, 12);
    }
    // jFuzzyLogic's tipper (FCL semantics) → .fzb and → FLL, exactly.
    let fcl = r.join("fcl/jFuzzyLogic/tests/tipper.fcl");
    let text = std::fs::read_to_string(&fcl).unwrap();
    let original = plan("tipper.fcl", &text);
    let rows = grid(&original, 11);
    let want = evaluate(original, &rows);
    let i = import("tipper.fcl", text.as_bytes(), ImportOptions::default());
    let engine = i.engine.unwrap();
    let (fll, _) = interop::to_fll(&engine);
    assert_close("jFuzzyLogic tipper → FLL", &want, &evaluate(plan("t.fll", &fll), &rows), 1e-9, None);
    let (fzb_text, _) = interop::to_fzb(&engine, &i.sources, "tipper.fcl");
    assert_close("jFuzzyLogic tipper → .fzb", &want, &evaluate(fzb_plan(&fzb_text), &rows), 1e-9, None);
    let (fcl2, _) = interop::to_fcl(&engine, &i.sources);
    assert_close("jFuzzyLogic tipper → FCL", &want, &evaluate(plan("t.fcl", &fcl2), &rows), 1e-12, None);
}

#[test]
fn imported_plans_list_their_semantics() {
    let text = CHAINED.replace("activation: Highest 1", "activation: General");
    insta::assert_snapshot!("interop_listing_chained", fzb::plan::listing(&plan("chained.fll", &text)));
}

#[test]
fn closed_form_centroids_equal_sampling() {
    let Some(r) = reference() else { return };
    let mut engines: Vec<PathBuf> = Vec::new();
    let mut stack = vec![r.join("fuzzylite")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "fll") {
                engines.push(p);
            }
        }
    }
    assert!(engines.len() >= 42);
    for p in engines {
        let text = std::fs::read(&p).unwrap();
        for compat in [Compat::Fuzzylite8, Compat::Fuzzylite6] {
            let i = import(&p.to_string_lossy(), &text, ImportOptions { compat, skip_takagi_sugeno: true });
            let plan = interop::to_plan(i.engine.as_ref().unwrap(), &i.sources, "e");
            let rows = grid(&plan, if plan.inputs.len() == 1 { 301 } else { 17 });
            let fast = evaluate(plan.clone(), &rows);
            let mut sampled = Engine::new(plan.validated().unwrap());
            sampled.set_force_sampled(true);
            let slow: Vec<Vec<f64>> = rows
                .iter()
                .map(|x| {
                    sampled.eval(x).unwrap();
                    sampled.outputs().to_vec()
                })
                .collect();
            assert_close(&format!("{} ({compat:?})", p.display()), &slow, &fast, 1e-9, None);
        }
    }
}

#[test]
fn chained_engines_stay_exact_in_fll_and_fcl() {
    let i = import("chained.fll", CHAINED.as_bytes(), ImportOptions::default());
    let e = i.engine.unwrap();
    let original = interop::to_plan(&e, &i.sources, "chained");
    let rows = grid(&original, 21);
    let want = evaluate(original, &rows);
    let (fll, _) = interop::to_fll(&e);
    assert_close("chained → FLL", &want, &evaluate(plan("c.fll", &fll), &rows), 0.0, None);
}

#[test]
fn compat_changes_the_firing_threshold() {
    // A rule of degree 5e-7 fires in fuzzylite 8, not in fuzzylite 6 (macheps 1e-6).
    let text = BASE.replace(
        "{rules}",
        "  rule: if service is poor then tip is cheap with 0.0000005\n  rule: if service is good then tip is generous\n",
    );
    let degree = |compat| {
        let i = import("t.fll", text.as_bytes(), ImportOptions { compat, skip_takagi_sugeno: false });
        let mut e =
            Engine::new(interop::to_plan(i.engine.as_ref().unwrap(), &i.sources, "t").validated().unwrap());
        e.eval(&[0.5]).unwrap();
        e.outputs()[0]
    };
    let (eight, six) = (degree(Compat::Fuzzylite8), degree(Compat::Fuzzylite6));
    assert!(eight < six, "{eight} {six}");
    assert!((six - 25.0).abs() < 0.5, "only `generous` fires under fuzzylite 6: {six}");
}

// ---------------------------------------------------------------------------------------------
// The binary

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("interop-{name}"));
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

#[test]
fn eval_fld_writes_inputs_then_outputs_and_checks() {
    let dir = Scratch::new("eval_fld");
    let engine = dir.write(
        "tipper.fll",
        &BASE.replace(
            "{rules}",
            "  rule: if service is poor then tip is cheap\n  rule: if service is good then tip is generous\n",
        ),
    );
    // Extra columns (`food`) are ignored; outputs of the file are compared by name.
    let data = dir.write("in.fld", "food service tip\n1 0 nan\n2 5 nan\n3 10 nan\n");
    let o = fzb(["eval", &engine, "--fld", &data]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<String> = stdout(&o).lines().map(str::to_string).collect();
    assert_eq!(lines[0], "service tip");
    assert!(lines[1].starts_with("0.000000000 "), "{}", lines[1]);
    assert_eq!(lines.len(), 4);
    let written = dir.path("out.fld");
    let o = fzb(["eval", &engine, "--fld", &data, "--output", &written]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&written).unwrap();
    assert_eq!(text, lines.join("\n") + "\n");
    // Its own output checks clean; a wrong value fails with the worst rows named.
    let o = fzb(["eval", &engine, "--fld", &written, "--check"]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("ok: 3 rows"), "{}", stdout(&o));
    let mut wrong_lines: Vec<String> = text.lines().map(str::to_string).collect();
    wrong_lines[2] = "5.000000000 99.000000000".into();
    let wrong = dir.write("wrong.fld", &(wrong_lines.join("\n") + "\n"));
    let o = fzb(["eval", &engine, "--fld", &wrong, "--check", "--tolerance", "1e-9"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("differ by more than") && stderr(&o).contains("line "), "{}", stderr(&o));
    // Rows where nothing fires are `nan`, as fuzzylite writes them.
    let data = dir.write("none.fld", "service\n10\n");
    let o = fzb(["eval", &engine, "--fld", &data]);
    assert!(stdout(&o).contains("nan"), "{}", stdout(&o));
}

#[test]
fn eval_fld_reports_bad_files() {
    let dir = Scratch::new("eval_fld_bad");
    let engine =
        dir.write("t.fll", &BASE.replace("{rules}", "  rule: if service is poor then tip is cheap\n"));
    let missing = dir.write("missing.fld", "food\n1\n");
    let o = fzb(["eval", &engine, "--fld", &missing]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no column `service`"), "{}", stderr(&o));
    let broken = dir.write("broken.fld", "service\n1 2\nx\n");
    let o = fzb(["eval", &engine, "--fld", &broken, "--diagnostics", "short"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("I0001") && stderr(&o).contains("I0203"), "{}", stderr(&o));
    let o = fzb(["eval", &engine, "--fld", &dir.write("n.fld", "service\n5\n"), "--check"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("nothing to check"), "{}", stderr(&o));
}

#[test]
fn eval_and_convert_report_import_diagnostics() {
    let dir = Scratch::new("eval_diagnostics");
    let bad = dir.write("bad.fll", &ts_centroid());
    let o = fzb(["eval", &bad, "--set", "x=0.5", "--diagnostics", "short"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("error[I0401]") && stderr(&o).contains("bad.fll:14"), "{}", stderr(&o));
    let hybrid = dir.write("hybrid.fll", ENGINE_HYBRID);
    let o = fzb(["eval", &hybrid, "--set", "x=0.5", "--skip-takagi-sugeno", "--diagnostics", "short"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning[I0401]") && stdout(&o).contains("m = "),
        "{}{}",
        stdout(&o),
        stderr(&o)
    );
    assert!(!stdout(&o).contains("ts = "), "{}", stdout(&o));
    // Without the option the Takagi-Sugeno output runs: (1 · 0.2 + 1 · (0.5 · 0.5 + 0.1)) / 2.
    let o = fzb(["eval", &hybrid, "--set", "x=0.5"]);
    assert!(o.status.success() && stdout(&o).contains("ts = 0.275"), "{}{}", stdout(&o), stderr(&o));
    let chained = dir.write("chained.fll", CHAINED);
    let o = fzb(["convert", &chained, &dir.path("chained.fzb"), "--diagnostics", "short"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("I0501") && stderr(&o).contains("nothing written"), "{}", stderr(&o));
    assert!(!Path::new(&dir.path("chained.fzb")).exists());
    let o = fzb(["convert", &chained, &dir.path("chained.txt")]);
    assert!(stderr(&o).contains("extension"), "{}", stderr(&o));
}

#[test]
fn convert_round_trips_through_the_binary() {
    let dir = Scratch::new("convert");
    let engine = dir.write(
        "t.fll",
        &BASE.replace(
            "{rules}",
            "  rule: if service is poor then tip is cheap\n  rule: if service is good then tip is generous\n",
        ),
    );
    let data = dir.write("in.fld", "service\n0\n1.5\n3\n4.5\n6\n");
    let reference = stdout(&fzb(["eval", &engine, "--fld", &data]));
    for ext in ["fzb", "fcl", "fll"] {
        let converted = dir.path(&format!("t2.{ext}"));
        let o = fzb(["convert", &engine, &converted, "--diagnostics", "short"]);
        assert!(o.status.success(), "{ext}: {}", stderr(&o));
        let again = stdout(&fzb(["eval", &converted, "--fld", &data]));
        if ext == "fll" {
            assert_eq!(again, reference);
        } else {
            let parse = |s: &str| -> Vec<f64> {
                s.lines()
                    .skip(1)
                    .flat_map(|l| l.split_whitespace().map(|x| x.parse::<f64>().unwrap()))
                    .collect()
            };
            for (a, b) in parse(&reference).iter().zip(parse(&again)) {
                assert!(a.is_nan() && (ext == "fzb" || b.is_nan()) || (a - b).abs() < 0.05, "{ext}: {a} {b}");
            }
        }
    }
    let o = fzb(["convert", "examples/heater.fzb", &dir.path("heater.fll")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(dir.path("heater.fll")).unwrap();
    assert!(text.starts_with("Engine: heating"), "{text}");
}

// ---------------------------------------------------------------------------------------------
// Robustness

const SEEDS: &[(&str, &str)] = &[
    ("a.fll", CHAINED),
    ("b.fll", ENGINE_HYBRID),
    ("c.fcl", FCL_RULE_SYNTAX),
    ("d.fcl", FCL_UNKNOWN_METHOD),
    ("e.fll", SUGENO),
    ("f.fis", FIS_PROBLEMS),
];

/// Imports, and when an engine comes out: lowers, validates, evaluates and writes it.
fn exercise(name: &str, bytes: &[u8]) {
    for skip in [false, true] {
        let i = import(name, bytes, ImportOptions { compat: Compat::Fuzzylite8, skip_takagi_sugeno: skip });
        let _ = fzb::render::short(&i.diagnostics, &i.sources);
        let _ = fzb::render::human(&i.diagnostics, &i.sources, false);
        let Some(e) = i.engine else { continue };
        let plan = interop::to_plan(&e, &i.sources, "x");
        plan.validate().expect("lowered plans are valid");
        let json = serde_json::to_string(&plan).unwrap();
        let back: Plan = serde_json::from_str(&json).unwrap();
        back.validate().unwrap();
        let rows = grid(&plan, 3);
        let mut engine = Engine::new(plan.validated().unwrap());
        for r in &rows {
            let _ = engine.eval(r);
            let _ = engine.eval_traced(r);
        }
        let _ = interop::to_fll(&e);
        let _ = interop::to_fcl(&e, &i.sources);
        let _ = interop::to_fzb(&e, &i.sources, name);
        let _ = interop::to_fis(&e);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400), format in 0..3usize) {
        exercise(["r.fll", "r.fcl", "r.fis"][format], &bytes);
    }

    #[test]
    fn mutated_engines_never_panic(seed in 0..SEEDS.len(), edits in proptest::collection::vec((any::<prop::sample::Index>(), 0u8..4, any::<u8>()), 1..6)) {
        let (name, text) = SEEDS[seed];
        let mut bytes = text.as_bytes().to_vec();
        for (at, kind, b) in edits {
            if bytes.is_empty() {
                break;
            }
            let i = at.index(bytes.len());
            match kind {
                0 => { bytes.remove(i); }
                1 => bytes.insert(i, b" ():;,.-e0123456789#*/\nxyzISNOTANDOR"[b as usize % 36]),
                2 => bytes[i] = b,
                _ => { let j = (i + (b as usize % 20)).min(bytes.len()); bytes.drain(i..j); }
            }
        }
        exercise(name, &bytes);
    }
}

#[test]
fn reference_files_mutated_never_panic() {
    let Some(r) = reference() else { return };
    let files = [
        "fuzzylite/examples/mamdani/Laundry.fll",
        "fuzzylite/examples/hybrid/tipper.fll",
        "fcl/jFuzzyLogic/fcl/robot.fcl",
        "fuzzylite/examples/mamdani/Laundry.fcl",
        "fuzzylite-sugeno/examples/takagi-sugeno/approximation.fll",
        "fuzzylite-sugeno/examples/takagi-sugeno/matlab/juggler.fis",
        "fuzzylite-sugeno/examples/tsukamoto/tsukamoto.fcl",
    ];
    for f in files {
        let text = std::fs::read(r.join(f)).unwrap();
        let name = Path::new(f).file_name().unwrap().to_string_lossy().into_owned();
        exercise(&name, &text);
        // Every prefix of the file (a truncated download) is handled too.
        for cut in (0..text.len()).step_by(97) {
            exercise(&name, &text[..cut]);
        }
    }
}

/// A Takagi-Sugeno output beside a Mamdani one, a Tsukamoto one and a formula of the inputs.
const SUGENO: &str = "Engine: sugeno
InputVariable: a
  range: 0 1
  term: low Ramp 1 0
  term: high Ramp 0 1
InputVariable: b
  range: 0 2
OutputVariable: ts
  range: 0 0
  defuzzifier: WeightedAverage
  term: flat Constant 0.5
  term: line Linear 2 -1 0.25
  term: curve Function a * b + x
OutputVariable: tsuk
  range: 0 1
  defuzzifier: WeightedSum Automatic
  term: up Ramp 0.2 0.8
RuleBlock: r
  rule: if a is low then ts is flat
  rule: if a is high then ts is line and tsuk is up
  rule: if a is high then ts is curve
";

#[test]
fn takagi_sugeno_and_tsukamoto_outputs_evaluate_and_round_trip() {
    let p = plan("sugeno.fll", SUGENO);
    assert_eq!(p.format_version, fzb::plan::WEIGHTED_FORMAT_VERSION);
    insta::assert_snapshot!("interop_listing_sugeno", fzb::plan::listing(&p));
    let json = serde_json::to_string(&p).unwrap();
    let back = Plan::from_json(&json).expect("the plan reads back");
    assert_eq!(serde_json::to_string(&*back).unwrap(), json);
    let mut engine = Engine::new(back);
    // a = 0.75, b = 2: low 0.25 (flat 0.5), high 0.75 twice: line 2·0.75 − 2 + 0.25 = −0.25,
    // curve 0.75·2 + 0.75 = 2.25; tsuk: 0.75 · (0.2 + 0.6·0.75).
    engine.eval(&[0.75, 2.0]).unwrap();
    let ts = (0.25 * 0.5 + 0.75 * -0.25 + 0.75 * 2.25) / (0.25 + 0.75 + 0.75);
    assert!((engine.outputs()[0] - ts).abs() < 1e-12, "{}", engine.outputs()[0]);
    assert!((engine.outputs()[1] - 0.75 * (0.2 + 0.6 * 0.75)).abs() < 1e-12, "{}", engine.outputs()[1]);
    // fzb's FLL and FCL of it read back to the same values; .fzb cannot express it (a one-point
    // range; a rule block whose outputs defuzzify differently), though its Tsukamoto output it can.
    let i = import("sugeno.fll", SUGENO.as_bytes(), ImportOptions::default());
    let e = i.engine.unwrap();
    for (name, (text, diags)) in [("a.fll", interop::to_fll(&e)), ("a.fcl", interop::to_fcl(&e, &i.sources))]
    {
        let wsum = diags.iter().any(|d| d.severity == Severity::Error);
        if name == "a.fcl" {
            assert!(wsum, "FCL has no WeightedSum: {diags:?}");
            continue;
        }
        assert!(!wsum, "{name}: {diags:?}");
        let mut again = Engine::new(plan(name, &text).validated().unwrap());
        again.eval(&[0.75, 2.0]).unwrap();
        assert_eq!(again.outputs(), engine.outputs(), "{name}:\n{text}");
    }
    let (_, diags) = interop::to_fzb(&e, &i.sources, "sugeno.fll");
    let errors: Vec<&str> =
        diags.iter().filter(|d| d.severity == Severity::Error).map(|d| d.message.as_str()).collect();
    assert!(!errors.iter().any(|m| m.contains("Tsukamoto")), "{errors:?}");
    assert!(errors.iter().any(|m| m.contains("defuzzify differently")), "{errors:?}");
    assert!(errors.iter().any(|m| m.contains("intervals, not the point 0")), "{errors:?}");
    // Without the WeightedSum output FCL expresses it: COGS over fuzzylite's terms.
    let text = SUGENO.replace("WeightedSum Automatic", "WeightedAverage Automatic");
    let i = import("sugeno.fll", text.as_bytes(), ImportOptions::default());
    let (fcl, diags) = interop::to_fcl(i.engine.as_ref().unwrap(), &i.sources);
    assert!(diags.iter().all(|d| d.severity != Severity::Error), "{diags:?}");
    assert!(fcl.contains("Linear 2 -1 0.25") && fcl.contains("Function ((a * b) + x)"), "{fcl}");
    let mut a = Engine::new(plan("a.fll", &text).validated().unwrap());
    let mut b = Engine::new(plan("a.fcl", &fcl).validated().unwrap());
    for x in [[0.1, 0.5], [0.75, 2.0], [1.0, 0.0]] {
        a.eval(&x).unwrap();
        b.eval(&x).unwrap();
        assert_eq!(a.outputs(), b.outputs(), "{x:?}\n{fcl}");
    }
}

/// A `WeightedSum` engine through `.fzb`: `weighted_sum` there too, `Σ w z` without the division
/// (none of the reference engines uses it). With `very high` the weights do not sum to 1, so an
/// average would differ; rows where no rule fires are fuzzylite's nan and fzb's 0.
#[test]
fn a_weighted_sum_engine_converts_to_weighted_sum() {
    let text = "Engine: ws\nInputVariable: a\n  enabled: true\n  range: 0.000 1.000\n  term: low Ramp 1.000 0.000\n  term: high Ramp 0.000 1.000\nOutputVariable: y\n  enabled: true\n  range: 0.000 10.000\n  lock-range: true\n  aggregation: none\n  defuzzifier: WeightedSum TakagiSugeno\n  default: nan\n  term: small Constant 2.000\n  term: big Constant 8.000\nRuleBlock: \n  enabled: true\n  conjunction: none\n  disjunction: none\n  implication: none\n  activation: General\n  rule: if a is low then y is small\n  rule: if a is very high then y is big\n";
    let original = plan("ws.fll", text);
    let rows = grid(&original, 11);
    let want = evaluate(original, &rows);
    assert_eq!(want[5], [0.5 * 2.0 + 0.25 * 8.0], "a sum, not an average");
    let i = import(
        "ws.fll",
        text.as_bytes(),
        ImportOptions { compat: Compat::Fuzzylite8, ..ImportOptions::default() },
    );
    let (fzb_text, diags) = interop::to_fzb(&i.engine.unwrap(), &i.sources, "ws.fll");
    assert!(diags.iter().all(|d| d.severity != Severity::Error), "{fzb_text}");
    assert!(fzb_text.contains("defuzzifier = weighted_sum;"), "{fzb_text}");
    let got = evaluate(fzb_plan(&fzb_text), &rows);
    assert_close("ws → .fzb", &want, &got, 1e-12, Some(&[0.0]));
}
