//! Interoperability with the fuzzy-logic ecosystem: fuzzylite's FLL and FLD, IEC 61131-7 FCL,
//! MATLAB's FIS.
//!
//! Reading: [`import`] turns FLL, FCL or FIS text into an [`ir::Engine`] (every problem a diagnostic
//! with an `I…` code, see [`codes`]), and [`to_plan`] lowers it to a flat [`Plan`] that the
//! engine runs with fuzzylite's semantics (`plan::Flat`). Writing: an engine is written as FLL,
//! FCL, FIS or `.fzb` text, and [`from_plan`] raises a `.fzb` hierarchy's plan (a single-ruleset
//! engine) to an engine for export. [`fld`] reads and writes FuzzyLite Datasets. docs/interop.md
//! documents formats, semantics and what each conversion cannot express. No I/O here.

// Items are `pub(crate)` unless they are part of the library's API.
#![warn(unreachable_pub)]

mod budget;
pub(crate) mod codes;
mod expr;
mod fcl;
mod fis;
pub mod fld;
mod fll;
mod fzb_out;
pub(crate) mod ir;
mod lower;
mod raise;
mod rules;
mod text;
mod vocab;
mod write;

use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::plan::{Compat, Plan};
use crate::source::{SourceMap, Span};

pub use codes::InteropCode;
pub use raise::from_plan;

/// The formats fzb converts between.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Fzb,
    Fll,
    Fcl,
    /// MATLAB's Fuzzy Logic Toolbox `.fis`.
    Fis,
}

impl Format {
    /// By file extension (`.fzb`, `.fll`, `.fcl`, `.fis`, any case).
    pub fn of_path(path: &str) -> Option<Format> {
        let ext = std::path::Path::new(path).extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "fzb" => Some(Format::Fzb),
            "fll" => Some(Format::Fll),
            "fcl" => Some(Format::Fcl),
            "fis" => Some(Format::Fis),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Fzb => ".fzb",
            Format::Fll => "FLL",
            Format::Fcl => "FCL",
            Format::Fis => "FIS",
        }
    }
}

/// Choices an importer cannot read from the file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ImportOptions {
    /// Whose definitions to follow where fuzzylite versions differ (`Compat::Fuzzylite6`
    /// reproduces the C++ fuzzylite 6 `.fld` files).
    pub compat: Compat,
    /// Leave Takagi-Sugeno and Tsukamoto outputs out (with a warning each), so the Mamdani part
    /// of a hybrid engine runs alone (they are read and run otherwise).
    pub skip_takagi_sugeno: bool,
}

/// The result of reading an FLL, FCL or FIS file: its source, every diagnostic (sorted), and the
/// engine when there is no error.
#[derive(Debug)]
pub struct Imported {
    pub sources: SourceMap,
    pub diagnostics: Vec<Diagnostic>,
    pub engine: Option<ir::Engine>,
}

/// Reads `bytes` (the file `name`) as FLL, FCL or FIS. Never fails: problems are diagnostics.
pub fn import(name: &str, bytes: &[u8], format: Format, options: &ImportOptions) -> Imported {
    let mut sources = SourceMap::new();
    let mut diags = Diagnostics::default();
    let engine = match std::str::from_utf8(bytes) {
        Err(e) => {
            // Nothing of a file that is not text is shown: it may be anything.
            let file = sources.add(name, "");
            let at = e.valid_up_to();
            diags.push(InteropCode::NotText.error(
                format!("`{name}` is not UTF-8 text: invalid byte at offset {at}"),
                Span::new(file, 0..0),
                "",
            ));
            None
        }
        Ok(text) => {
            let file = sources.add(name, text);
            let engine = match format {
                Format::Fll => fll::read(text, file, options, &mut diags),
                Format::Fcl => fcl::read(text, file, options, &mut diags),
                Format::Fis => fis::read(text, file, options, &mut diags),
                Format::Fzb => None,
            };
            engine.and_then(|e| {
                rules::check_engine(&e, &mut diags);
                budget::check(&e, &mut diags);
                (!diags.has_errors()).then_some(e)
            })
        }
    };
    Imported { sources, diagnostics: diags.into_sorted(), engine }
}

/// The flat plan of an imported engine; `fallback_name` names it when the file does not.
pub fn to_plan(engine: &ir::Engine, sources: &SourceMap, fallback_name: &str) -> Plan {
    lower::lower(engine, sources, fallback_name)
}

/// FLL text of an engine, and what FLL expresses only approximately (warnings): FLL expresses
/// every engine fzb imports from FLL exactly.
pub fn to_fll(engine: &ir::Engine) -> (String, Vec<Diagnostic>) {
    fll::write::write(engine)
}

/// FCL text of an engine, and what FCL expresses only approximately or not at all (warnings
/// and errors at the engine's spans when it has them).
pub fn to_fcl(engine: &ir::Engine, sources: &SourceMap) -> (String, Vec<Diagnostic>) {
    fcl::write::write(engine, sources)
}

/// MATLAB FIS text of an engine, and what FIS expresses only approximately or not at all.
pub fn to_fis(engine: &ir::Engine) -> (String, Vec<Diagnostic>) {
    fis::write::write(engine)
}

/// `.fzb` text of an engine, and what `.fzb` cannot express (errors) or changes (warnings).
pub fn to_fzb(engine: &ir::Engine, sources: &SourceMap, source_name: &str) -> (String, Vec<Diagnostic>) {
    fzb_out::write(engine, sources, source_name)
}
