//! `fzb grammar` and `fzb evolve` (placeholder until implemented).

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct GrammarArgs {
    file: String,
}

pub fn grammar(args: &GrammarArgs) -> ExitCode {
    let _ = &args.file;
    super::fail("`fzb grammar` is not implemented yet")
}
