//! `fzb fmt FILE… [--check] [--stdin]`: lay `.fzb` files out canonically (issue 19).
//!
//! A directory stands for every `.fzb` file below it (sorted). Files are rewritten in place;
//! `--check` rewrites nothing and prints a unified diff of each file that is not formatted;
//! `--stdin` formats standard input to standard output. A file with a syntax error is left as it
//! is and its diagnostics are printed. Exit 1 when a file is not formatted (`--check`) or could
//! not be formatted; 0 otherwise.

use std::io::{IsTerminal, Read};
use std::path::Path;
use std::process::ExitCode;

use super::diagnostics::{Color, fail};

#[derive(clap::Args)]
pub struct FmtArgs {
    /// Files or directories (every `.fzb` file below them).
    #[arg(required_unless_present = "stdin", conflicts_with = "stdin")]
    files: Vec<String>,
    /// Change nothing: print a diff of every file that is not formatted and exit 1 if there is one.
    #[arg(long)]
    check: bool,
    /// Format standard input and write the result to standard output.
    #[arg(long)]
    stdin: bool,
    /// The width lines are laid out to.
    #[arg(long, default_value_t = fzb::fmt::DEFAULT_WIDTH)]
    width: usize,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

pub fn run(args: &FmtArgs) -> ExitCode {
    let color = match args.color {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => std::io::stderr().is_terminal(),
    };
    if args.stdin {
        let mut text = String::new();
        // At most the input limit (docs/reliability.md), as for every file.
        let limit = fzb::limits::MAX_INPUT_BYTES;
        if let Err(e) = std::io::stdin().take(limit + 1).read_to_string(&mut text) {
            return fail(format!("cannot read standard input: {e}"));
        }
        if text.len() as u64 > limit {
            return fail(format!("standard input is larger than the limit of {limit} bytes"));
        }
        return match fzb::fmt::format("<stdin>", &text, args.width) {
            Ok(out) if args.check && out != text => {
                print!("{}", diff("<stdin>", &text, &out));
                ExitCode::FAILURE
            }
            Ok(_) if args.check => ExitCode::SUCCESS,
            Ok(out) => {
                print!("{out}");
                ExitCode::SUCCESS
            }
            Err(refused) => {
                report(&refused, color);
                print!("{text}");
                ExitCode::FAILURE
            }
        };
    }
    let (files, mut failed) = super::files::fzb_files(&args.files);
    for name in files {
        let path = Path::new(&name);
        let text = match super::read::bytes(path).map(String::from_utf8) {
            Ok(Ok(text)) => text,
            Ok(Err(_)) => {
                eprintln!("error: `{name}` is not valid UTF-8 text; left as it is");
                failed = true;
                continue;
            }
            Err(e) => {
                eprintln!("error: cannot read `{name}`: {e}");
                failed = true;
                continue;
            }
        };
        match fzb::fmt::format(&name, &text, args.width) {
            Ok(out) if out == text => {}
            Ok(out) if args.check => {
                print!("{}", diff(&name, &text, &out));
                failed = true;
            }
            Ok(out) => {
                if let Err(e) = std::fs::write(path, out) {
                    eprintln!("error: cannot write `{name}`: {e}");
                    failed = true;
                }
            }
            Err(refused) => {
                report(&refused, color);
                eprintln!("{name}: {refused}");
                failed = true;
            }
        }
    }
    if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS }
}

fn report(refused: &fzb::fmt::Refused, color: bool) {
    match refused {
        fzb::fmt::Refused::Syntax { sources, diagnostics } => {
            eprint!("{}", fzb::render::human(diagnostics, sources, color));
        }
        fzb::fmt::Refused::Internal(_) => {}
    }
}

/// A unified diff from the file as it is to the file formatted.
fn diff(name: &str, old: &str, new: &str) -> String {
    similar::TextDiff::from_lines(old, new)
        .unified_diff()
        .context_radius(2)
        .header(name, &format!("{name} (formatted)"))
        .to_string()
}
