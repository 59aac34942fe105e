//! `fzb lint FILE…`: check each file, lint it, print the diagnostics (issue 7). A directory
//! stands for every `.fzb` file below it.
//!
//! Levels given on the command line apply to every file (`--allow`, then `--warn`, then `--deny`);
//! attributes in a file override them. Exit 1 when a file has errors or a denied lint fires, or
//! when a lint name is unknown; 0 otherwise (warnings alone do not fail).

use std::process::ExitCode;

use fzb::lint::{LintLevel, Options};

use super::diagnostics::{Color, DiagnosticOutput, Format, fail};
use super::files::Disk;

#[derive(clap::Args)]
pub struct LintArgs {
    /// Files or directories (every `.fzb` file below them) to lint.
    #[arg(required = true)]
    files: Vec<String>,
    /// How diagnostics are printed (`--format` is an old name of this option).
    #[arg(long = "diagnostics", alias = "format", value_enum, default_value_t = Format::Human)]
    format: Format,
    /// When to colour human output.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// Silence a lint or group (`unused`, `coverage`, `rules`, `hierarchy`, `abstraction`, `all`).
    #[arg(long, value_name = "LINT")]
    allow: Vec<String>,
    /// Report a lint or group as a warning (turns on lints that are allowed by default).
    #[arg(long, value_name = "LINT")]
    warn: Vec<String>,
    /// Report a lint (name or code) or group as an error and exit 1 when it fires (`--deny
    /// warnings`: every warning).
    #[arg(long, value_name = "LINT")]
    deny: Vec<String>,
}

pub fn run(args: &LintArgs) -> ExitCode {
    let mut options = Options::default();
    for (names, level) in
        [(&args.allow, LintLevel::Allow), (&args.warn, LintLevel::Warn), (&args.deny, LintLevel::Deny)]
    {
        for name in names {
            if let Err(e) = options.set(name, level) {
                return fail(e);
            }
        }
    }
    let output = DiagnosticOutput { format: args.format, color: args.color };
    let (files, mut failed) = super::files::fzb_files(&args.files);
    for path in &files {
        if let Some(why) = super::formats::refusal(path, "lint", false) {
            eprintln!("error: {why}");
            failed = true;
            continue;
        }
        let checked = fzb::check(path, &Disk);
        let (diagnostics, summary) = match fzb::lint::lint_checked(&checked, &options) {
            Some(report) => {
                failed |= report.denied > 0;
                let summary = match (report.denied, report.warnings) {
                    (0, 0) => "ok".to_string(),
                    (d, w) => {
                        let mut parts = Vec::new();
                        if d > 0 {
                            parts.push(format!("{d} denied lint{}", if d == 1 { "" } else { "s" }));
                        }
                        if w > 0 {
                            parts.push(format!("{w} warning{}", if w == 1 { "" } else { "s" }));
                        }
                        parts.join(", ")
                    }
                };
                (report.diagnostics, summary)
            }
            None => {
                failed = true;
                let errors =
                    checked.diagnostics.iter().filter(|d| d.severity == fzb::Severity::Error).count();
                (
                    checked.diagnostics.clone(),
                    format!("{errors} error{}, not linted", if errors == 1 { "" } else { "s" }),
                )
            }
        };
        output.print(&diagnostics, &checked.sources);
        if !matches!(args.format, Format::Json) {
            eprintln!("{path}: {summary}");
        }
    }
    if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS }
}
