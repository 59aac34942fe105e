//! `fzb simulate`, `fzb score`, `fzb envs` (issue 5).

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct SimulateArgs {
    file: String,
}

pub fn simulate(args: &SimulateArgs) -> ExitCode {
    let _ = &args.file;
    super::fail("`fzb simulate` is not implemented yet")
}
