//! Conformance with fuzzylite and jFuzzyLogic on the shared reference data, read in place.
//!
//! The data (GPL/LGPL test vectors, never copied into this repository) is found through
//! `FZB_REFERENCE` (default `../shared/reference` from the crate root). Where it is absent each
//! test says so and passes, unless `FZB_REQUIRE_REFERENCE=1` (set by `.ci/run`), which makes a
//! missing directory a failure. Each suite prints its table of examples × max error; see them
//! with `cargo test --test interop_conformance -- --nocapture --test-threads 1`.
//!
//! - every pyfuzzylite 8 example (Mamdani, hybrid engines with their Takagi-Sugeno outputs, `terms/`)
//!   within 1e-6 of its `.fld`, except `terms/discrete` (its `.fll` rounds the points to 3
//!   decimals; the reference README measures 7.6e-5): 1e-4;
//! - every fuzzylite 6 C++ example within 1e-6 under `Compat::Fuzzylite6`; without it the table
//!   shows how far fuzzylite 8's semantics are from those vectors;
//! - every fuzzylite 6 Takagi-Sugeno and Tsukamoto example (`fuzzylite-sugeno/`, 22 engines)
//!   within 1e-6 under `Compat::Fuzzylite6`. `tsukamoto.fld` (README caveat: not fuzzylite 6.0's
//!   own inverses beyond `Ramp`) is matched in every column: fzb inverts monotonic terms with the
//!   closed forms of fuzzylite 7 and pyfuzzylite 8, which agree with that file; fzb's own FLL
//!   and FCL of each (round trips) within 1e-6 too;
//! - every jFuzzyLogic FCL file parses; those fzb supports import; `tests/tipper.fcl` matches
//!   `tipper.txt` within 1e-3, the `junit_*` tables of memberships and of `junit_tipper` exactly
//!   (as jFuzzyLogic's tests compare them: round(100 x)).

use std::path::{Path, PathBuf};

use fzb::engine::Engine;
use fzb::interop::{self, Format, ImportOptions, fld};
use fzb::plan::{Compat, Plan};
use fzb::{Severity, SourceMap};

/// The reference directory, or `None` (after saying why) when the tests should skip.
fn reference() -> Option<PathBuf> {
    let dir = std::env::var("FZB_REFERENCE").unwrap_or_else(|_| "../shared/reference".into());
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    if path.is_dir() {
        return Some(path);
    }
    let required = std::env::var("FZB_REQUIRE_REFERENCE").is_ok_and(|v| v == "1");
    assert!(!required, "FZB_REQUIRE_REFERENCE=1 but the reference data is not at {}", path.display());
    eprintln!("skipping: no reference data at {} (set FZB_REFERENCE to its directory)", path.display());
    None
}

fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn plan_of(path: &Path, options: &ImportOptions) -> Result<Plan, String> {
    let format = Format::of_path(&path.to_string_lossy()).expect("an FLL or FCL file");
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let name = path.to_string_lossy();
    let imported = interop::import(&name, &bytes, format, options);
    match &imported.engine {
        Some(e) => Ok(interop::to_plan(e, &imported.sources, "engine")),
        None => Err(fzb::render::short(&imported.diagnostics, &imported.sources)),
    }
}

/// Per output of the plan that the table has: the largest |computed − expected| (nan = nan).
fn max_errors(plan: Plan, table: &fld::Table) -> Vec<(String, f64)> {
    max_errors_where(plan, table, true)
}

/// [`max_errors`]; without `nan_rows`, rows where the table has `nan` (nothing fired) are left
/// out and expected values are clamped into the output's universe (as `.fzb` outputs are).
fn max_errors_where(plan: Plan, table: &fld::Table, nan_rows: bool) -> Vec<(String, f64)> {
    let ranges: Vec<(f64, f64)> = plan.outputs.iter().map(|v| (plan.var(*v).min, plan.var(*v).max)).collect();
    let inputs: Vec<usize> =
        plan.inputs.iter().map(|v| table.column(&plan.var(*v).name).expect("an input column")).collect();
    let outputs: Vec<(String, Option<usize>)> =
        plan.outputs.iter().map(|v| (plan.var(*v).name.clone(), table.column(&plan.var(*v).name))).collect();
    let mut engine = Engine::new(plan.validated().unwrap());
    let mut worst = vec![0.0f64; outputs.len()];
    let mut x = vec![0.0; inputs.len()];
    for row in &table.rows {
        for (k, &c) in inputs.iter().enumerate() {
            x[k] = row[c];
        }
        engine.eval(&x).expect("evaluates");
        for (k, (_, col)) in outputs.iter().enumerate() {
            let Some(c) = col else { continue };
            let (a, mut b) = (engine.outputs()[k], row[*c]);
            if b.is_nan() && !nan_rows {
                continue;
            }
            if !nan_rows {
                b = b.clamp(ranges[k].0, ranges[k].1);
            }
            let e = match (a.is_nan(), b.is_nan()) {
                (true, true) => 0.0,
                (false, false) if a == b => 0.0, // equal infinities too
                (false, false) => (a - b).abs(),
                _ => f64::INFINITY,
            };
            worst[k] = worst[k].max(e);
        }
    }
    outputs.into_iter().zip(worst).filter(|((_, c), _)| c.is_some()).map(|((n, _), e)| (n, e)).collect()
}

fn read_table(path: &Path) -> fld::Table {
    let text = std::fs::read_to_string(path).unwrap();
    fld::read(&text, fzb::FileId(0)).unwrap_or_else(|_| panic!("{} is an FLD file", path.display()))
}

struct Row {
    example: String,
    compat: &'static str,
    errors: Vec<(String, f64)>,
    tolerance: Option<f64>,
}

impl Row {
    fn max(&self) -> f64 {
        self.errors.iter().map(|e| e.1).fold(0.0, f64::max)
    }
    fn ok(&self) -> bool {
        self.tolerance.is_none_or(|t| self.max() <= t)
    }
}

fn print_table(title: &str, rows: &[Row]) {
    let mut s = format!("\n{title}\n");
    s.push_str(&format!(
        "{:<44} {:<11} {:<26} {:>10} {:>10}  result\n",
        "example", "semantics", "outputs", "max error", "tolerance"
    ));
    for r in rows {
        let outputs: Vec<&str> = r.errors.iter().map(|e| e.0.as_str()).collect();
        let tol = r.tolerance.map_or("(info)".to_string(), |t| format!("{t:.0e}"));
        let verdict = if r.tolerance.is_none() {
            ""
        } else if r.ok() {
            "ok"
        } else {
            "FAIL"
        };
        s.push_str(&format!(
            "{:<44} {:<11} {:<26} {:>10.2e} {:>10}  {verdict}\n",
            r.example,
            r.compat,
            outputs.join(","),
            r.max(),
            tol
        ));
    }
    println!("{s}");
}

fn run_fll(dir: &Path, base: &Path, compat: Compat, tolerance: impl Fn(&str) -> Option<f64>) -> Vec<Row> {
    let options = ImportOptions { compat, skip_takagi_sugeno: false };
    files(dir, "fll")
        .into_iter()
        .map(|fll_path| {
            let example =
                fll_path.strip_prefix(base).unwrap().with_extension("").to_string_lossy().into_owned();
            let plan = plan_of(&fll_path, &options).unwrap_or_else(|e| panic!("{example} imports:\n{e}"));
            let table = read_table(&fll_path.with_extension("fld"));
            Row {
                tolerance: tolerance(&example),
                compat: compat.keyword(),
                errors: max_errors(plan, &table),
                example,
            }
        })
        .collect()
}

#[test]
fn pyfuzzylite_examples_match_their_fld() {
    let Some(r) = reference() else { return };
    let base = r.join("fuzzylite/pyfuzzylite/fuzzylite/examples");
    let rows = run_fll(&base, &base, Compat::Fuzzylite8, |e| {
        // README caveat 6: discrete.fll rounds its points to 3 decimals (7.6e-5 from its .fld).
        Some(if e == "terms/discrete" { 1e-4 } else { 1e-6 })
    });
    print_table("pyfuzzylite 8 examples vs their .fld (fzb --compat fuzzylite8)", &rows);
    assert!(rows.len() >= 31, "expected 11 engines and 20 term examples, found {}", rows.len());
    for kind in ["mamdani/", "hybrid/", "terms/"] {
        assert!(rows.iter().any(|r| r.example.starts_with(kind)), "no {kind} examples");
    }
    let failed: Vec<&str> = rows.iter().filter(|r| !r.ok()).map(|r| r.example.as_str()).collect();
    assert!(failed.is_empty(), "beyond tolerance: {failed:?}");
}

#[test]
fn fuzzylite6_examples_match_under_the_compatibility_option() {
    let Some(r) = reference() else { return };
    let base = r.join("fuzzylite/examples");
    let mut rows = run_fll(&base, &base, Compat::Fuzzylite6, |_| Some(1e-6));
    assert_eq!(rows.len(), 11, "the 11 C++ examples");
    let failed: Vec<String> = rows.iter().filter(|r| !r.ok()).map(|r| r.example.clone()).collect();
    // For comparison: the same vectors under fuzzylite 8's semantics (README caveats 2 and 3).
    rows.extend(run_fll(&base, &base, Compat::Fuzzylite8, |_| None));
    print_table("fuzzylite 6 (C++) examples vs their .fld", &rows);
    assert!(failed.is_empty(), "beyond 1e-6 with --compat fuzzylite6: {failed:?}");
}

/// A jFuzzyLogic table: tab-separated, optional header.
fn jfuzzylogic_table(path: &Path) -> (Option<Vec<String>>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut header = None;
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split_whitespace().collect();
        match cells.iter().map(|c| c.parse::<f64>()).collect::<Result<Vec<f64>, _>>() {
            Ok(v) => rows.push(v),
            Err(_) => header = Some(cells.iter().map(|c| c.to_string()).collect()),
        }
    }
    (header, rows)
}

/// What fzb says about each jFuzzyLogic file it does not import (it must still parse).
const NOT_IMPORTED: &[(&str, &str)] = &[
    ("testDeMorgan_1.fcl", "span a single point"),
    ("testDeMorgan_2.fcl", "span a single point"),
    ("junit_functions.fcl", "FUNCTION terms"),
];

#[test]
fn jfuzzylogic_files_parse_and_tipper_matches() {
    let Some(r) = reference() else { return };
    let base = r.join("fcl/jFuzzyLogic");
    let all = files(&base, "fcl");
    assert_eq!(all.len(), 21, "9 examples and 12 test engines");
    let mut rows = Vec::new();
    for path in &all {
        let name = path.to_string_lossy().into_owned();
        let bytes = std::fs::read(path).unwrap();
        let imported = interop::import(&name, &bytes, Format::Fcl, &ImportOptions::default());
        let syntax: Vec<_> = imported.diagnostics.iter().filter(|d| d.code.as_str() == "I0001").collect();
        assert!(
            syntax.is_empty(),
            "{name} does not parse:\n{}",
            fzb::render::short(&imported.diagnostics, &imported.sources)
        );
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        match NOT_IMPORTED.iter().find(|(f, _)| *f == file) {
            Some((_, why)) => {
                let text = fzb::render::short(&imported.diagnostics, &imported.sources);
                assert!(imported.engine.is_none() && text.contains(why), "{file}: expected `{why}`:\n{text}");
            }
            None => {
                let errors = imported.diagnostics.iter().filter(|d| d.severity == Severity::Error).count();
                assert!(
                    imported.engine.is_some() && errors == 0,
                    "{file} imports:\n{}",
                    fzb::render::short(&imported.diagnostics, &imported.sources)
                );
            }
        }
        let Some(engine) = &imported.engine else { continue };
        let txt = path.with_extension("txt");
        if !txt.exists() {
            continue;
        }
        let plan = interop::to_plan(engine, &imported.sources, "engine");
        let example = path.strip_prefix(&base).unwrap().with_extension("").to_string_lossy().into_owned();
        rows.push(check_jfuzzylogic_table(&example, plan, &txt));
    }
    print_table("jFuzzyLogic tests (FCL) vs their tables", &rows);
    let failed: Vec<&str> = rows.iter().filter(|r| !r.ok()).map(|r| r.example.as_str()).collect();
    assert!(failed.is_empty(), "beyond tolerance: {failed:?}");
    assert!(rows.iter().any(|r| r.example == "tests/tipper"), "tipper was checked");
}

/// `tipper.txt` (service food tip, full precision) within 1e-3; the `junit_*` tables (× 100,
/// rounded) exactly: memberships of `poor good excellent` at `inVar`, or `junit_tipper`'s tip.
fn check_jfuzzylogic_table(example: &str, plan: Plan, txt: &Path) -> Row {
    let (header, rows) = jfuzzylogic_table(txt);
    let mut engine = Engine::new(plan.clone().validated().unwrap());
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut note = |name: &str, e: f64| match worst.iter_mut().find(|w| w.0 == name) {
        Some(w) => w.1 = w.1.max(e),
        None => worst.push((name.to_string(), e)),
    };
    if header.is_none() {
        // tipper.txt
        for row in &rows {
            engine.eval(&row[..2]).unwrap();
            note("tip", (engine.outputs()[0] - row[2]).abs());
        }
        return Row { example: example.into(), compat: "jfuzzylogic", errors: worst, tolerance: Some(1e-3) };
    }
    let header = header.unwrap();
    if example.ends_with("junit_tipper") {
        for row in &rows {
            engine.eval(&[row[0] / 100.0, row[1] / 100.0]).unwrap();
            note("round(100 tip)", ((100.0 * engine.outputs()[0]).round() - row[2]).abs());
        }
    } else {
        let input = plan.inputs[0];
        for row in &rows {
            let x = row[0] / 100.0;
            for (k, name) in header.iter().enumerate().skip(1) {
                let Some(t) = plan.terms_of(input).iter().find(|t| &t.name == name) else { continue };
                note(&format!("round(100 {name})"), ((100.0 * t.membership(x)).round() - row[k]).abs());
            }
        }
    }
    Row { example: example.into(), compat: "jfuzzylogic", errors: worst, tolerance: Some(0.0) }
}

#[test]
fn fuzzylite_fcl_exports_parse_and_evaluate() {
    // fuzzylite 6's FCL dialect (lower-case rules, no `;`, ACCU in DEFUZZIFY). FCL cannot carry
    // the resolution, and fzb reads FCL with jFuzzyLogic's sampling, so these are informational.
    let Some(r) = reference() else { return };
    let base = r.join("fuzzylite/examples");
    let options = ImportOptions { compat: Compat::Fuzzylite6, skip_takagi_sugeno: false };
    let mut rows = Vec::new();
    for path in files(&base, "fcl") {
        let example = path.strip_prefix(&base).unwrap().with_extension("").to_string_lossy().into_owned();
        let plan = plan_of(&path, &options).unwrap_or_else(|e| panic!("{example}.fcl imports:\n{e}"));
        let table = read_table(&path.with_extension("fld"));
        rows.push(Row { example, compat: "jfuzzylogic", errors: max_errors(plan, &table), tolerance: None });
    }
    print_table("fuzzylite 6's FCL exports vs the C++ .fld (informational)", &rows);
    assert_eq!(rows.len(), 11);
    let _ = SourceMap::new();
}

#[test]
fn fuzzylite6_takagi_sugeno_and_tsukamoto_examples_match() {
    let Some(r) = reference() else { return };
    let base = r.join("fuzzylite-sugeno/examples");
    let options = ImportOptions { compat: Compat::Fuzzylite6, skip_takagi_sugeno: false };
    let row = |path: &Path, example: String| {
        let plan = plan_of(path, &options).unwrap_or_else(|e| panic!("{example} imports:\n{e}"));
        let table = read_table(&path.with_extension("fld"));
        Row { tolerance: Some(1e-6), compat: "fuzzylite6", errors: max_errors(plan, &table), example }
    };
    let example =
        |path: &Path| path.strip_prefix(&base).unwrap().with_extension("").to_string_lossy().into_owned();
    let mut rows: Vec<Row> = files(&base, "fll").iter().map(|p| row(p, example(p))).collect();
    assert_eq!(rows.len(), 22, "the 22 Takagi-Sugeno and Tsukamoto engines");
    // fuzzylite 6's FCL exports of the same engines: weighted defuzzifiers sample nothing, so
    // FCL's semantics (jFuzzyLogic's sampling) do not apply and the same tolerance holds.
    rows.extend(files(&base, "fcl").iter().map(|p| row(p, format!("{}.fcl", example(p)))));
    assert_eq!(rows.len(), 44, "an FCL export beside every FLL file");
    // Round trips: fzb's own FLL and FCL of each engine evaluate like the engine.
    for fll_path in files(&base, "fll") {
        let example = example(&fll_path);
        let bytes = std::fs::read(&fll_path).unwrap();
        let imported = interop::import(&example, &bytes, Format::Fll, &options);
        let engine = imported.engine.expect("imports");
        let table = read_table(&fll_path.with_extension("fld"));
        for (format, (text, diags)) in [
            (Format::Fll, interop::to_fll(&engine)),
            (Format::Fcl, interop::to_fcl(&engine, &imported.sources)),
        ] {
            assert!(diags.iter().all(|d| d.severity != Severity::Error), "{example} → {}", format.name());
            let again = interop::import("again", text.as_bytes(), format, &options);
            let Some(e) = &again.engine else {
                panic!(
                    "{example} → {}:\n{}",
                    format.name(),
                    fzb::render::short(&again.diagnostics, &again.sources)
                )
            };
            let plan = interop::to_plan(e, &again.sources, "engine");
            let example = format!("{example} → fzb's {}", format.name());
            rows.push(Row {
                tolerance: Some(1e-6),
                compat: "fuzzylite6",
                errors: max_errors(plan, &table),
                example,
            });
        }
    }
    assert_eq!(rows.len(), 88, "and two round trips each");
    // Takagi-Sugeno engines through .fzb: `weighted_average` over `constant` terms and functions
    // of the inputs. fzb's semantics are fuzzylite 8's (every rule fires, conclusions' hedges
    // do not accumulate) and `.fzb` clamps outputs into their universes and gives 0 where
    // nothing fires: compared with the engine under `Compat::Fuzzylite8` on the FLD's inputs,
    // clamped, where a rule fired.
    let mut to_fzb = 0;
    let fuzzylite8 = ImportOptions { compat: Compat::Fuzzylite8, skip_takagi_sugeno: false };
    for fll_path in files(&base, "fll") {
        let bytes = std::fs::read(&fll_path).unwrap();
        let imported = interop::import("x.fll", &bytes, Format::Fll, &fuzzylite8);
        let engine = imported.engine.expect("imports");
        let (text, diags) = interop::to_fzb(&engine, &imported.sources, "x.fll");
        if let Some(d) = diags.iter().find(|d| d.severity == Severity::Error) {
            println!("{}: no .fzb: {}", example(&fll_path), d.message);
            continue;
        }
        to_fzb += 1;
        let checked = fzb::check_source("x.fzb", &text);
        let model = checked.model.unwrap_or_else(|| panic!("{text}"));
        let plan = fzb::plan::compile_named(&model, &checked.sources, None).unwrap();
        let flat = interop::to_plan(&engine, &imported.sources, "x");
        let table = read_table(&fll_path.with_extension("fld"));
        let (mut a, mut b) = (Engine::new(plan.validated().unwrap()), Engine::new(flat.validated().unwrap()));
        let columns: Vec<usize> =
            a.plan().inputs.iter().map(|v| table.column(&a.plan().var(*v).name).unwrap()).collect();
        let mut worst = 0.0f64;
        for row in &table.rows {
            let x: Vec<f64> = columns.iter().map(|c| row[*c]).collect();
            a.eval(&x).unwrap();
            b.eval(&x).unwrap();
            for (k, &v) in a.plan().outputs.iter().enumerate() {
                let (lo, hi) = (a.plan().var(v).min, a.plan().var(v).max);
                // (fuzzylite's output is infinite where a sigmoid's inverse is; fzb's the bound)
                if b.outputs()[k].is_finite() {
                    worst = worst.max((a.outputs()[k] - b.outputs()[k].clamp(lo, hi)).abs());
                }
            }
        }
        let name = format!("{} → fzb's .fzb (fired rows, clamped)", example(&fll_path));
        rows.push(Row {
            tolerance: Some(1e-9),
            compat: "fuzzylite8",
            errors: vec![("all".into(), worst)],
            example: name,
        });
    }
    print_table("Takagi-Sugeno engines through .fzb", &rows[88..]);
    assert_eq!(to_fzb, 17, "every Takagi-Sugeno engine that .fzb expresses, and the Tsukamoto one");
    print_table("fuzzylite 6 Takagi-Sugeno and Tsukamoto examples (FLL, then FCL) vs their .fld", &rows);
    let failed: Vec<&str> = rows.iter().filter(|r| !r.ok()).map(|r| r.example.as_str()).collect();
    assert!(failed.is_empty(), "beyond tolerance: {failed:?}");
}

/// The reference engines whose FIS form cannot say what their FLL says, and why; the importer
/// refuses them (its diagnostics are printed).
const FIS_REFUSED: [(&str, &str); 5] = [
    ("fuzzylite/examples/hybrid/ObstacleAvoidance.fis", "one defuzzifier for every output (a hybrid engine)"),
    ("fuzzylite/examples/hybrid/tipper.fis", "one defuzzifier for every output (a hybrid engine)"),
    ("fuzzylite/examples/mamdani/Laundry.fis", "chaining: rules on outputs"),
    ("fuzzylite/examples/mamdani/SimpleDimmerChained.fis", "chaining: rules on outputs"),
    ("fuzzylite/examples/mamdani/SimpleDimmerInverse.fis", "chaining: rules on outputs"),
];

/// Every `.fis` beside an `.fll` (fuzzylite 6's exports) evaluates like the `.fll`: as read,
/// within 1e-6 of the `.fld` where FIS expresses the whole engine; where the FLL has settings FIS
/// has no place for (a resolution, `lock-previous`, a default), the table says so and the
/// engine read from FIS, given those settings of the FLL, is within 1e-6. The rest are refused
/// with a diagnostic ([`FIS_REFUSED`]).
#[test]
fn fis_files_evaluate_like_their_fll() {
    let Some(r) = reference() else { return };
    let options = ImportOptions { compat: Compat::Fuzzylite6, skip_takagi_sugeno: false };
    let mut rows = Vec::new();
    let mut refused = Vec::new();
    let mut count = 0;
    for dir in ["fuzzylite/examples", "fuzzylite-sugeno/examples"] {
        let base = r.join(dir);
        for fis in files(&base, "fis").into_iter().filter(|f| f.with_extension("fll").exists()) {
            count += 1;
            let example = format!("{dir}/{}", fis.strip_prefix(&base).unwrap().display());
            let read = |bytes: &[u8], format| interop::import(&example, bytes, format, &options);
            let fll = read(&std::fs::read(fis.with_extension("fll")).unwrap(), Format::Fll);
            let fll = fll.engine.expect("the .fll imports");
            let table = read_table(&fis.with_extension("fld"));
            // fuzzylite's FIS export, then fzb's own FIS of the FLL.
            let (ours, diags) = interop::to_fis(&fll);
            let writer_refuses = diags.iter().any(|d| d.severity == Severity::Error);
            let expected = FIS_REFUSED.iter().any(|(e, _)| *e == example);
            assert_eq!(writer_refuses, expected, "{example}: fzb's FIS writer says it cannot express it");
            for (whose, bytes) in [("", std::fs::read(&fis).unwrap()), (" → fzb's FIS", ours.into_bytes())]
            {
                let imported = read(&bytes, Format::Fis);
                let Some(mut engine) = imported.engine.clone() else {
                    let why = fzb::render::short(&imported.diagnostics, &imported.sources);
                    refused.push((format!("{example}{whose}"), why));
                    continue;
                };
                let mut unsaid = Vec::new();
                for (o, f) in engine.outputs.iter_mut().zip(&fll.outputs) {
                    let d = &mut o.defuzzifier;
                    if d.kind.weighted().is_none() && d.resolution != f.defuzzifier.resolution {
                        unsaid.push(format!("resolution {}", f.defuzzifier.resolution));
                        d.resolution = f.defuzzifier.resolution;
                    }
                    if o.lock_previous != f.lock_previous {
                        unsaid.push("lock-previous".to_string());
                        o.lock_previous = f.lock_previous;
                    }
                    if o.default.to_bits() != f.default.to_bits() {
                        unsaid.push(format!("default {}", f.default));
                        o.default = f.default;
                    }
                }
                unsaid.dedup();
                let plan = interop::to_plan(&engine, &imported.sources, "engine");
                let example = match unsaid.is_empty() {
                    true => format!("{example}{whose}"),
                    false => format!("{example}{whose} + the FLL's {}", unsaid.join(", ")),
                };
                rows.push(Row {
                    tolerance: Some(1e-6),
                    compat: "fuzzylite6",
                    errors: max_errors(plan, &table),
                    example,
                });
            }
        }
    }
    print_table("MATLAB FIS (fuzzylite 6's exports) vs the .fld of their .fll", &rows);
    for (example, why) in &refused {
        let reason =
            FIS_REFUSED.iter().find(|(e, _)| example.starts_with(e)).map_or("UNEXPECTED", |(_, r)| r);
        println!("{example}: not read, FIS cannot express it ({reason}):\n{why}");
    }
    assert_eq!(count, 33, "a .fis beside 33 .fll files");
    let failed: Vec<&str> = rows.iter().filter(|r| !r.ok()).map(|r| r.example.as_str()).collect();
    assert!(failed.is_empty(), "beyond tolerance: {failed:?}");
    let names: Vec<&str> = refused.iter().map(|(e, _)| e.as_str()).filter(|e| !e.ends_with("FIS")).collect();
    assert_eq!(names, FIS_REFUSED.map(|(e, _)| e), "refused");
    let ours: Vec<&str> = refused.iter().map(|(e, _)| e.as_str()).filter(|e| e.ends_with("FIS")).collect();
    let expected: Vec<String> = FIS_REFUSED.iter().map(|(e, _)| format!("{e} → fzb's FIS")).collect();
    assert_eq!(ours, expected, "fzb's FIS of the same engines is refused as fuzzylite's is");
}
