//! `fzb learn` (issue 8).

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct LearnArgs {
    /// The .fzb file.
    file: String,
}

pub fn run(args: &LearnArgs) -> ExitCode {
    let _ = &args.file;
    super::fail("`fzb learn` is not implemented yet")
}
