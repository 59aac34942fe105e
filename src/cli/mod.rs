//! Command-line interface: one subcommand per pipeline entry point.
//!
//! The only place that touches the disk, the terminal and the process exit code.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use fzb::FileProvider;

#[derive(Parser)]
#[command(name = "fzb", version, about = "Compiler and workbench for adaptive fuzzy behavior hierarchies")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check .fzb files: report every error of every file, exit 1 if there is one.
    Check {
        /// Files to check.
        #[arg(required = true)]
        files: Vec<String>,
        #[command(flatten)]
        output: DiagnosticOutput,
    },
}

#[derive(clap::Args)]
struct DiagnosticOutput {
    /// How diagnostics are printed.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    format: Format,
    /// When to colour human output.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    /// miette's graphical report.
    Human,
    /// rustc-style (codespan-reporting), plain ASCII.
    Short,
    /// One JSON object per diagnostic, one per line.
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum Color {
    Auto,
    Always,
    Never,
}

/// Reads files from the disk.
struct Disk;

impl FileProvider for Disk {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(path).map_err(|e| e.to_string())
    }
}

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { files, output } => check(&files, &output),
    }
}

fn check(files: &[String], output: &DiagnosticOutput) -> ExitCode {
    let mut failed = false;
    let color = match output.color {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => std::io::stderr().is_terminal(),
    };
    for path in files {
        let checked = fzb::check(path, &Disk);
        let errors = checked.diagnostics.iter().filter(|d| d.severity == fzb::Severity::Error).count();
        failed |= errors > 0;
        match output.format {
            Format::Json => print!("{}", fzb::render::json(&checked.diagnostics, &checked.sources)),
            Format::Short => eprint!("{}", fzb::render::short(&checked.diagnostics, &checked.sources)),
            Format::Human => eprint!("{}", fzb::render::human(&checked.diagnostics, &checked.sources, color)),
        }
        if !matches!(output.format, Format::Json) {
            match errors {
                0 => eprintln!("{path}: ok"),
                1 => eprintln!("{path}: 1 error"),
                n => eprintln!("{path}: {n} errors"),
            }
        }
    }
    if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS }
}
