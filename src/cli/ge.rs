//! `fzb ge map`: map a genome through a BNF grammar file.

use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub enum GeCommand {
    /// Map a genome (comma-separated codons) through a grammar.
    Map {
        /// The grammar file (.bnf).
        grammar: String,
        /// Codons 0–255, comma-separated.
        #[arg(long)]
        genome: String,
        #[arg(long, default_value_t = 0)]
        max_wraps: usize,
        /// Values for `GE_RANGE:NAME` alternatives, `NAME=VALUE`.
        #[arg(long = "ge-range", value_name = "NAME=VALUE")]
        ge_range: Vec<String>,
        #[arg(long, value_parser = ["text", "json"], default_value = "text")]
        format: String,
    },
}

pub fn run(cmd: &GeCommand) -> ExitCode {
    match cmd {
        GeCommand::Map { .. } => super::fail("`fzb ge map` is not implemented yet"),
    }
}
