//! The fuzz targets' bodies, shared by the cargo-fuzz binaries (`fuzz/fuzz_targets/*.rs`) and
//! the stable smoke test (`tests/fuzz_smoke.rs`).
//!
//! Each takes arbitrary bytes and runs one input path of fzb end to end, rendering every
//! diagnostic in all three formats. A target fails (panics) only where fzb breaks a promise:
//! a panic inside fzb, a compiled or imported plan that does not validate, an output of a
//! hierarchy plan that is not finite or leaves its universe.

#![allow(dead_code)] // each fuzz binary uses one target

use fzb::interop::{self, Format, ImportOptions};
use fzb::plan::Plan;
use fzb::{MemoryFiles, SourceMap};

/// A target's body.
pub type Target = fn(&[u8]);

/// Every target, by name (the names of `fuzz/fuzz_targets/*.rs`).
pub const TARGETS: &[(&str, Target)] = &[
    ("fzb_source", fzb_source),
    ("plan_json", plan_json),
    ("fll_import", fll_import),
    ("fcl_import", fcl_import),
    ("bnf_map", bnf_map),
    ("env_simulate", env_simulate),
];

fn render_all(diags: &[fzb::Diagnostic], sources: &SourceMap) {
    let _ = fzb::render::human(diags, sources, false);
    let _ = fzb::render::short(diags, sources);
    let _ = fzb::render::json(diags, sources);
}

/// Evaluates `plan` at a few points derived from `seed`; hierarchy plans' outputs stay finite
/// and inside their universes.
fn exercise(plan: Plan, seed: &[u8]) {
    let hierarchy = plan.flat.is_none();
    let Ok(valid) = plan.validated() else { return };
    let mut engine = fzb::engine::Engine::new(valid);
    let n = engine.plan().inputs.len();
    for round in 0..3usize {
        let inputs: Vec<f64> = (0..n)
            .map(|i| {
                let v = engine.plan().var(engine.plan().inputs[i]);
                let b = seed.get((round * n + i) % seed.len().max(1)).copied().unwrap_or(128);
                let t = match round {
                    0 => 0.5,
                    _ => b as f64 / 255.0,
                };
                let x = v.min + (v.max - v.min) * t;
                // Outside the universe too: inputs are clamped.
                if b == 255 { v.max + 1.0 } else { x }
            })
            .collect();
        if engine.eval(&inputs).is_ok() && hierarchy {
            let outputs = engine.outputs().to_vec();
            for (k, y) in outputs.iter().enumerate() {
                let v = engine.plan().var(engine.plan().outputs[k]);
                assert!(
                    y.is_finite() && *y >= v.min && *y <= v.max,
                    "output {} = {y} outside [{}, {}]",
                    v.name,
                    v.min,
                    v.max
                );
            }
        }
    }
}

/// Plans with more samples skip the listing and the JSON round trip.
const BIG_PLAN_SAMPLES: usize = 100_000;

/// `.fzb` source: check, render, lint, compile every hierarchy, validate, evaluate, and read
/// the plan back from JSON.
pub fn fzb_source(data: &[u8]) {
    let files = MemoryFiles::default().with("fuzz.fzb", data.to_vec());
    let checked = fzb::check("fuzz.fzb", &files);
    render_all(&checked.diagnostics, &checked.sources);
    let Some(model) = &checked.model else { return };
    if let Some(report) = fzb::lint::lint_checked(&checked, &fzb::lint::Options::default()) {
        render_all(&report.diagnostics, &checked.sources);
    }
    for h in model.hierarchies() {
        let plan = fzb::plan::compile(model, &checked.sources, h);
        // A plan near the sample limit (millions of samples) is valid but slow to print and
        // read back; the fuzzer's time is better spent on structure.
        let samples: usize = plan.terms.iter().map(|t| t.samples.len()).sum();
        if samples <= BIG_PLAN_SAMPLES {
            let _ = fzb::plan::listing(&plan);
            let json = serde_json::to_string(&plan).expect("a plan serialises");
            let back = Plan::from_json(&json).expect("a compiled plan reads back and validates");
            assert_eq!(*back, plan);
        } else {
            plan.clone().validated().expect("a compiled plan validates");
        }
        exercise(plan, data);
    }
}

/// A plan's JSON: read, validate, evaluate.
pub fn plan_json(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(plan) = Plan::from_json(text) {
        let _ = fzb::plan::listing(&plan);
        exercise(plan.into_plan(), data);
    }
}

fn import(data: &[u8], format: Format, name: &str) {
    let imported = interop::import(name, data, format, &ImportOptions::default());
    render_all(&imported.diagnostics, &imported.sources);
    let Some(engine) = &imported.engine else { return };
    let plan = interop::to_plan(engine, &imported.sources, "fuzz");
    plan.clone().validated().expect("an imported engine lowers to a valid plan");
    let _ = interop::to_fll(engine);
    let _ = interop::to_fcl(engine, &imported.sources);
    let (fzb_text, _) = interop::to_fzb(engine, &imported.sources, name);
    let checked = fzb::check::check_source("converted.fzb", &fzb_text);
    render_all(&checked.diagnostics, &checked.sources);
    exercise(plan, data);
}

/// fuzzylite's FLL: import, lower, validate, write back in every format, evaluate.
pub fn fll_import(data: &[u8]) {
    import(data, Format::Fll, "fuzz.fll");
}

/// IEC 61131-7 FCL: as for FLL.
pub fn fcl_import(data: &[u8]) {
    import(data, Format::Fcl, "fuzz.fcl");
}

/// A BNF grammar and a genome (after the last byte 0xFF, if any): parse, print, compile, map.
pub fn bnf_map(data: &[u8]) {
    let (grammar, genome) = match data.iter().rposition(|b| *b == 0xFF) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[7u8, 3, 250, 0, 1][..]),
    };
    let mut sources = SourceMap::new();
    let file = sources.add("fuzz.bnf", std::str::from_utf8(grammar).unwrap_or(""));
    let parsed = fzb::bnf::parse::parse_bytes(file, grammar, &fzb::bnf::ParseOptions::default());
    if std::str::from_utf8(grammar).is_ok() {
        render_all(&parsed.diagnostics, &sources);
    }
    let Some(g) = parsed.grammar else { return };
    let _ = fzb::bnf::print::print(&g);
    let Ok(compiled) = g.compile() else { return };
    for wraps in [0, 2, usize::MAX] {
        let options =
            fzb::bnf::MapOptions { max_wraps: wraps, max_expansions: 20_000, unit_rules_consume: wraps != 2 };
        let mapped = fzb::bnf::map(&compiled, genome, options);
        let pruned = fzb::bnf::prune(genome, &mapped);
        if mapped.valid() && wraps == 0 {
            assert_eq!(fzb::bnf::map(&compiled, &pruned, options), mapped, "pruning keeps the phenotype");
        }
    }
}

/// An environment's JSON: read it, then run a few steps of every task in it with commands taken
/// from the input.
pub fn env_simulate(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(env) = fzb::sim::env::Environment::from_json(text) else { return };
    for task in fzb::sim::task::Task::all() {
        let mut world = fzb::sim::world::World::new(task, &env);
        let mut sensors = [0.0; 18];
        for step in 0..4usize {
            let commands: Vec<[f64; 3]> = (0..world.agents().len())
                .map(|i| {
                    world.sense(i, &mut sensors);
                    assert!(sensors.iter().all(|s| s.is_finite()), "sensors of agent {i} are finite");
                    let b = |k: usize| data.get((step * 7 + i * 3 + k) % data.len()).copied().unwrap_or(0);
                    [b(0) as f64 / 127.5 - 1.0, b(1) as f64 / 127.5 - 1.0, b(2) as f64 / 255.0]
                })
                .collect();
            let (reward, end) = world.step(&commands);
            assert!(reward.is_finite(), "rewards are finite");
            if end.is_some() {
                break;
            }
        }
    }
}
