//! fzb: a compiler, runtime and workbench for adaptive fuzzy behavior hierarchies.
//!
//! Pipeline (one module per stage, data flowing one way): [`syntax`] (text → AST) → [`check`]
//! (AST → the checked, closed [`Model`] + diagnostics) → [`plan`] (one hierarchy → a flat,
//! serialisable [`plan::Plan`]) → [`engine`] (runs a plan). The later stages consume the model or
//! the plan: [`lint`], [`interop`] (FLL, FCL), [`sim`] (the navigation simulator), [`ge`]
//! (grammatical evolution) and [`rl`] (reinforcement learning). The library does no I/O: files
//! reach it through a [`FileProvider`] ([`MemoryFiles`] in memory; the `fzb` binary reads the
//! disk). ARCHITECTURE.md maps the code, CONTRIBUTING.md says how to extend it.
//!
//! # Check a file
//!
//! [`check`] never fails: problems are [`Diagnostic`]s (with codes, spans and hints), rendered by
//! [`render`]; the model exists only when there is no error.
//!
//! ```
//! let files = fzb::MemoryFiles::default().with("bad.fzb", "input t in [0, 1] { low = triangle(0, 0); }");
//! let checked = fzb::check("bad.fzb", &files);
//! assert!(checked.model.is_none());
//! let text = fzb::render::short(&checked.diagnostics, &checked.sources);
//! assert!(text.contains("error[E"), "{text}");
//! ```
//!
//! # Compile and evaluate a hierarchy
//!
//! ```
//! const HEATER: &str = "
//! input temperature in [0, 100] {
//!     cold = trapezoid(0, 0, 20, 40); cool = trapezoid(20, 40, 60, 80); warm = trapezoid(60, 80, 100, 100);
//! }
//! output heater in [0, 10] { off = triangle(0, 0, 5); low = triangle(0, 5, 10); high = triangle(5, 10, 10); }
//! output doa in [0, 1] { FULL = right_shoulder(0.75, 1); }
//! primitive heat {
//!     inputs temperature; outputs heater;
//!     rules {
//!         if temperature is cold then heater is high;
//!         if temperature is cool then heater is low;
//!         if temperature is warm then heater is off;
//!     }
//! }
//! composite thermostat {
//!     children heat; doa doa;
//!     level full reads temperature {
//!         if temperature is cold or temperature is cool or temperature is warm then heat is FULL;
//!     }
//! }
//! hierarchy heating { root thermostat; level full; }
//! ";
//! let checked = fzb::check_source("heater.fzb", HEATER);
//! let model = checked.model.expect("no errors");
//! let plan = fzb::plan::compile_named(&model, &checked.sources, Some("heating")).unwrap();
//! let mut engine = fzb::engine::Engine::new(plan.validated().unwrap());
//! engine.eval(&[25.0]).unwrap(); // 0.75 cold, 0.25 cool (seed §3.1)
//! let heater = engine.outputs()[0];
//! assert!(heater > 5.0 && heater < 10.0, "{heater}");
//! ```
//!
//! # Lint
//!
//! ```
//! let files = fzb::MemoryFiles::default().with("u.fzb", "input t in [0, 1] { low = left_shoulder(0, 1); }");
//! let checked = fzb::check("u.fzb", &files);
//! let report = fzb::lint::lint_checked(&checked, &fzb::lint::Options::default()).unwrap();
//! assert!(report.diagnostics.iter().any(|d| d.code.as_str() == "W0101"));
//! ```
//!
//! # Import fuzzylite's FLL
//!
//! ```
//! use fzb::interop::{Format, ImportOptions, import, to_plan};
//! let fll = "Engine: e\nInputVariable: x\n  range: 0 1\n  term: t Triangle 0 0.5 1\n\
//!            OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid\n\
//!            term: t Triangle 0 0.5 1\nRuleBlock: r\n  implication: Minimum\n  rule: if x is t then y is t\n";
//! let imported = import("e.fll", fll.as_bytes(), Format::Fll, &ImportOptions::default());
//! let engine = imported.engine.as_ref().expect("no errors");
//! let plan = to_plan(engine, &imported.sources, "e");
//! assert_eq!(plan.inputs.len(), 1);
//! ```
//!
//! The simulator ([`sim::score`], [`sim::run_episode`]), GE ([`ge::run`]) and RL ([`rl::run`])
//! take a plan or a [`ge::Problem`] / [`rl::Problem`] and environments ([`sim::generate`]);
//! `tests/sim.rs`, `tests/ge.rs` and `tests/rl.rs` show them in use.

pub mod bnf;
pub mod chart;
pub mod check;
pub mod diagnostic;
pub mod engine;
pub mod experiment;
pub mod fmt;
pub mod ge;
pub mod graph;
pub mod interop;
pub mod limits;
pub mod lint;
pub mod lsp;
pub mod math;
pub mod membership;
pub mod operators;
pub mod plan;
pub mod plot;
pub mod render;
pub mod replay;
pub mod rl;
pub mod sim;
pub mod source;
pub mod stats;
pub mod stdlib;
pub mod syntax;

pub use check::{Checked, FileProvider, MemoryFiles, Model, check, check_source};
pub use diagnostic::{CheckCode, Code, Diagnostic, Severity};
pub use source::{FileId, SourceMap, Span};
