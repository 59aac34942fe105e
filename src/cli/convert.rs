//! `fzb convert IN OUT` between .fzb, FLL and FCL (issue 4).

use std::process::ExitCode;

#[derive(clap::Args)]
pub struct ConvertArgs {
    /// The engine to convert (.fzb, .fll or .fcl).
    input: String,
    /// Where to write it; the extension chooses the format.
    output: String,
}

pub fn run(args: &ConvertArgs) -> ExitCode {
    let _ = (&args.input, &args.output);
    super::fail("`fzb convert` is not implemented yet")
}
