//! `fzb convert IN OUT` between .fzb, FLL and FCL; and loading any engine file for `fzb eval`.
//!
//! The formats come from the extensions. FLL and FCL are read into an interop engine; a `.fzb`
//! file is checked and its hierarchy compiled, then raised to an engine (single-ruleset
//! hierarchies only). The engine is written in the target format; what the target cannot
//! express is an error, what it changes a warning, both as diagnostics of the input file.

use std::process::ExitCode;

use fzb::interop::{self, Format, ImportOptions};
use fzb::plan::{Compat, Plan};

use super::diagnostics::{DiagnosticFlags, DiagnosticOutput, errors, fail, has_errors};
use super::files::{Disk, compile_hierarchy, load_plan, write_out};

#[derive(clap::Args)]
pub struct ConvertArgs {
    /// The engine to convert (.fzb, .fll or .fcl).
    input: String,
    /// Where to write it; the extension chooses the format (.fzb, .fll or .fcl).
    output: String,
    /// The hierarchy of a .fzb input (default: the first the file itself declares).
    #[arg(long)]
    hierarchy: Option<String>,
    #[command(flatten)]
    import: ImportFlags,
    #[command(flatten)]
    diagnostics: DiagnosticFlags,
}

/// How FLL and FCL files are read (see docs/interop.md).
#[derive(clap::Args, Clone)]
pub struct ImportFlags {
    /// Whose definitions to follow where fuzzylite versions differ: fuzzylite 7/8 (default),
    /// or fuzzylite 6's C++ rule-firing threshold and MeanOfMaximum.
    #[arg(long, value_enum, default_value_t = Compat::Fuzzylite8)]
    compat: Compat,
    /// Leave Takagi-Sugeno outputs out (warning each) and run the Mamdani part of the engine.
    #[arg(long)]
    skip_takagi_sugeno: bool,
}

impl Default for ImportFlags {
    fn default() -> Self {
        ImportFlags { compat: Compat::Fuzzylite8, skip_takagi_sugeno: false }
    }
}

impl ImportFlags {
    fn options(&self) -> ImportOptions {
        ImportOptions { compat: self.compat, skip_takagi_sugeno: self.skip_takagi_sugeno }
    }
}

fn read(path: &str) -> Result<Vec<u8>, ExitCode> {
    super::read::bytes(path).map_err(|e| fail(format!("cannot read `{path}`: {e}")))
}

fn stem(path: &str) -> String {
    std::path::Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or("engine").to_string()
}

/// An imported FLL or FCL engine with its source.
pub(super) fn import(
    path: &str,
    format: Format,
    flags: &ImportFlags,
    out: &DiagnosticOutput,
) -> Result<interop::Imported, ExitCode> {
    let bytes = read(path)?;
    let imported = interop::import(path, &bytes, format, &flags.options());
    out.print(&imported.diagnostics, &imported.sources);
    if imported.engine.is_none() {
        return Err(has_errors(path, &imported.diagnostics));
    }
    Ok(imported)
}

/// The plan of any engine file `fzb eval` takes: .fzb (a hierarchy), .fll, .fcl.
pub(super) fn load_engine_plan(
    path: &str,
    hierarchy: Option<&str>,
    flags: &ImportFlags,
    out: &DiagnosticOutput,
) -> Result<Plan, ExitCode> {
    if let Some(why) = super::formats::refusal(path, "eval", true) {
        return Err(fail(why));
    }
    match Format::of_path(path) {
        Some(f @ (Format::Fll | Format::Fcl | Format::Fis)) => {
            if hierarchy.is_some() {
                return Err(fail(format!(
                    "`--hierarchy` selects a hierarchy of a .fzb file; `{path}` is {}",
                    f.name()
                )));
            }
            let imported = import(path, f, flags, out)?;
            let engine = imported.engine.as_ref().expect("import succeeded");
            Ok(interop::to_plan(engine, &imported.sources, &stem(path)))
        }
        _ => load_plan(path, hierarchy, out),
    }
}

pub fn run(args: &ConvertArgs) -> ExitCode {
    let out = args.diagnostics.output();
    let (Some(from), Some(to)) = (Format::of_path(&args.input), Format::of_path(&args.output)) else {
        let bad = if Format::of_path(&args.input).is_none() { &args.input } else { &args.output };
        return fail(format!("`{bad}`: the extension must be .fzb, .fll, .fcl or .fis"));
    };
    if from == to && from == Format::Fzb {
        return fail("both files are .fzb: nothing to convert");
    }
    let mut warnings = Vec::new();
    let (engine, sources) = match from {
        Format::Fll | Format::Fcl | Format::Fis => {
            if args.hierarchy.is_some() {
                return fail(format!(
                    "`--hierarchy` selects a hierarchy of a .fzb file; `{}` is {}",
                    args.input,
                    from.name()
                ));
            }
            match import(&args.input, from, &args.import, &out) {
                Ok(i) => (i.engine.expect("import succeeded"), i.sources),
                Err(code) => return code,
            }
        }
        Format::Fzb => {
            let checked = fzb::check(&args.input, &Disk);
            out.print(&checked.diagnostics, &checked.sources);
            let Some(model) = &checked.model else { return has_errors(&args.input, &checked.diagnostics) };
            let plan =
                match compile_hierarchy(model, &checked.sources, &args.input, args.hierarchy.as_deref()) {
                    Ok(p) => p,
                    Err(e) => return fail(e),
                };
            match interop::from_plan(&plan, &checked.sources) {
                Ok((e, w)) => {
                    warnings = w;
                    (e, checked.sources)
                }
                Err(diags) => {
                    out.print(&diags, &checked.sources);
                    return has_errors(&args.input, &diags);
                }
            }
        }
    };
    let (text, mut diags) = match to {
        Format::Fll => interop::to_fll(&engine),
        Format::Fcl => interop::to_fcl(&engine, &sources),
        Format::Fis => interop::to_fis(&engine),
        Format::Fzb => interop::to_fzb(&engine, &sources, &args.input),
    };
    warnings.append(&mut diags);
    let diags = warnings;
    out.print(&diags, &sources);
    if errors(&diags) > 0 {
        let n = errors(&diags);
        return fail(format!(
            "{} cannot express `{}` ({n} problem{}); nothing written",
            to.name(),
            args.input,
            if n == 1 { "" } else { "s" }
        ));
    }
    write_out(Some(&args.output), &text)
}
