//! `fzb lint` (issue 7).

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct LintArgs {
    /// Files to lint.
    #[arg(required = true)]
    files: Vec<String>,
}

pub fn run(args: &LintArgs) -> ExitCode {
    let _ = &args.files;
    super::fail("`fzb lint` is not implemented yet")
}
