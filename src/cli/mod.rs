//! Command-line interface: one subcommand per pipeline entry point.
//!
//! The only place that touches the disk, the terminal and the process exit code.
//!
//! Modules depend one way: the shared parts (`diagnostics`: the printer and its flags;
//! `run_dir`: run arguments, directories and summaries; `files`: what is read from the disk) are
//! used by one module per subcommand, and this file dispatches to those.

use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

#[macro_use]
mod output;

mod baseline;
mod convert;
mod diagnostics;
mod eval;
mod evolve;
mod experiment;
mod files;
mod fmt;
mod formats;
mod ge;
mod learn;
mod lint;
mod lsp;
mod mismatch;
mod plot;
mod provenance;
mod read;
mod report;
mod run_dir;
mod sim;
mod suggest;
mod values;

use diagnostics::{DiagnosticFlags, DiagnosticOutput, Format, errors, fail};
use files::{Disk, write_out};

/// Printed after `fzb --help`: where the documentation is, and what the exit codes mean.
const AFTER_HELP: &str = "\
Documentation: README.md and docs/ in the fzb repository (docs/language.md for the language,
docs/simulator.md, docs/evolution.md, docs/rl.md, docs/interop.md); `fzb man` prints a man page,
`fzb completions SHELL` shell completions.

Exit codes: 0 success; 1 the input has errors (or a denied lint, a failed check); 2 usage error
(the command line itself); 3 I/O or environment error (a result that cannot be written, missing
environment sets).";

#[derive(Parser)]
#[command(
    name = "fzb",
    version,
    about = "Compiler and workbench for adaptive fuzzy behavior hierarchies",
    after_help = AFTER_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check .fzb files: report every error of every file, exit 1 if there is one.
    Check {
        /// Files or directories (every `.fzb` file below them) to check.
        #[arg(required = true)]
        files: Vec<String>,
        #[command(flatten)]
        output: DiagnosticOutput,
    },
    /// Compile a hierarchy (or an imported .fll/.fcl engine) to its flat evaluation plan.
    Compile {
        /// The .fzb file, or an FLL (.fll) or FCL (.fcl) engine.
        file: String,
        /// The hierarchy to compile (default: the first the file itself declares).
        #[arg(long)]
        hierarchy: Option<String>,
        /// What to write: the plan as JSON, or its readable listing.
        #[arg(long, value_enum, default_value_t = Emit::Text)]
        emit: Emit,
        /// Write to this file instead of standard output.
        #[arg(short, long)]
        output: Option<String>,
        #[command(flatten)]
        import: convert::ImportFlags,
        #[command(flatten)]
        diagnostics: DiagnosticFlags,
    },
    /// Evaluate a hierarchy (a .fzb file or a compiled PLAN.json) on crisp inputs.
    Eval(eval::EvalArgs),
    /// Find what is valid but almost certainly wrong in .fzb files.
    Lint(lint::LintArgs),
    /// Convert a controller between .fzb, fuzzylite's FLL and IEC 61131-7 FCL.
    Convert(convert::ConvertArgs),
    /// Run one episode of a navigation task (a trace, a picture, or a replay page).
    Simulate(sim::SimulateArgs),
    /// Mean total reward of a hierarchy over a task's environments.
    Score(sim::ScoreArgs),
    /// A hierarchy's score beside standing still, a random and the best constant root DOA policy.
    Baseline(baseline::BaselineArgs),
    /// Generate or list the environment sets.
    #[command(subcommand)]
    Envs(sim::EnvsCommand),
    /// Grammatical-evolution tools on BNF grammar files.
    #[command(subcommand)]
    Ge(ge::GeCommand),
    /// Derive the BNF grammar for evolving a composite's ruleset at an abstraction level.
    Grammar(evolve::GrammarArgs),
    /// Evolve a composite's ruleset by grammatical evolution in the simulator.
    Evolve(Box<evolve::EvolveArgs>),
    /// Learn a behavior by Sarsa(λ) in the simulator (composite, modular or monolithic).
    Learn(learn::LearnArgs),
    /// Compare finished `fzb learn` runs: a table per method and level, and learning curves.
    Report(report::ReportArgs),
    /// Experiments from spec files: plan the runs, run them (one, all, or as array jobs), report.
    #[command(subcommand)]
    Experiment(experiment::ExperimentCommand),
    /// Plot the behavior hierarchy, a variable's terms, or a control surface of two inputs (SVG).
    Plot(plot::PlotArgs),
    /// Lay .fzb files out canonically (in place, or `--check` with a diff).
    Fmt(fmt::FmtArgs),
    /// Serve the language server protocol over standard input and output (for editors).
    Lsp,
    /// Print a shell completion script (e.g. `fzb completions bash > ~/.local/share/bash-completion/completions/fzb`).
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print fzb's man page (roff), e.g. `fzb man > fzb.1 && man ./fzb.1`.
    Man,
}

#[derive(Clone, Copy, ValueEnum)]
enum Emit {
    /// The versioned plan document.
    Json,
    /// The readable listing.
    Text,
}

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Check { files, output } => check(&files, &output),
        Command::Compile { file, hierarchy, emit, output, import, diagnostics } => {
            compile(&file, hierarchy.as_deref(), emit, output.as_deref(), &import, &diagnostics.output())
        }
        Command::Eval(args) => eval::run(&args),
        Command::Lint(args) => lint::run(&args),
        Command::Convert(args) => convert::run(&args),
        Command::Simulate(args) => sim::simulate(&args),
        Command::Score(args) => sim::score(&args),
        Command::Baseline(args) => baseline::run(&args),
        Command::Envs(cmd) => sim::envs(&cmd),
        Command::Ge(cmd) => ge::run(&cmd),
        Command::Grammar(args) => evolve::grammar(&args),
        Command::Evolve(args) => evolve::evolve(&args),
        Command::Learn(args) => learn::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Experiment(cmd) => experiment::run(&cmd),
        Command::Fmt(args) => fmt::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Lsp => lsp::run(),
        Command::Completions { shell } => completions(shell),
        Command::Man => man(),
    };
    output::flush();
    code
}

fn compile(
    file: &str,
    hierarchy: Option<&str>,
    emit: Emit,
    output: Option<&str>,
    import: &convert::ImportFlags,
    diags: &DiagnosticOutput,
) -> ExitCode {
    let plan = match convert::load_engine_plan(file, hierarchy, import, diags) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let text = match emit {
        Emit::Text => fzb::plan::listing(&plan),
        Emit::Json => match serde_json::to_string_pretty(&plan) {
            Ok(s) => s + "\n",
            Err(e) => return fail(format!("cannot serialise the plan: {e}")),
        },
    };
    write_out(output, &text)
}

/// `fzb completions SHELL`: the completion script clap_complete writes for this command line.
fn completions(shell: clap_complete::Shell) -> ExitCode {
    use clap::CommandFactory;
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "fzb", &mut script);
    write_out(None, &String::from_utf8_lossy(&script))
}

/// `fzb man`: the man page clap_mangen writes for this command line.
fn man() -> ExitCode {
    use clap::CommandFactory;
    let mut page = Vec::new();
    if let Err(e) = clap_mangen::Man::new(Cli::command()).render(&mut page) {
        return diagnostics::fail_io(format!("cannot render the man page: {e}"));
    }
    write_out(None, &String::from_utf8_lossy(&page))
}

fn check(args: &[String], output: &DiagnosticOutput) -> ExitCode {
    let (files, mut failed) = files::fzb_files(args);
    for path in &files {
        match formats::kind(path) {
            formats::Kind::Fzb => {}
            formats::Kind::Engine(f) => {
                // An FLL or FCL engine is checked by importing it: its diagnostics, or ok.
                match convert::import(path, f, &convert::ImportFlags::default(), output) {
                    Ok(_) if !matches!(output.format, Format::Json) => {
                        eprintln!("{path}: ok (an {} engine; `fzb eval` runs it)", f.name())
                    }
                    Ok(_) => {}
                    Err(_) => failed = true,
                }
                continue;
            }
            formats::Kind::Unknown => {
                eprintln!("error: {}", formats::refusal(path, "check", true).unwrap_or_default());
                failed = true;
                continue;
            }
        }
        let checked = fzb::check(path, &Disk);
        let errors = errors(&checked.diagnostics);
        failed |= errors > 0;
        output.print(&checked.diagnostics, &checked.sources);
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

#[cfg(test)]
mod tests {
    #[test]
    fn command_line_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }

    /// Issue 18, item 11: no empty help lines, in any subcommand.
    #[test]
    fn every_option_and_subcommand_has_a_help_line() {
        use clap::CommandFactory;
        fn walk(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for arg in cmd.get_arguments() {
                let id = arg.get_id().as_str();
                if arg.is_hide_set() || id == "help" || id == "version" {
                    continue;
                }
                if arg.get_help().is_none() && arg.get_long_help().is_none() {
                    missing.push(format!("{path} {id}"));
                }
            }
            for sub in cmd.get_subcommands() {
                let name = format!("{path} {}", sub.get_name());
                if sub.get_about().is_none() && sub.get_name() != "help" {
                    missing.push(name.clone());
                }
                walk(sub, &name, missing);
            }
        }
        let mut missing = Vec::new();
        walk(&super::Cli::command(), "fzb", &mut missing);
        assert!(missing.is_empty(), "without a help line: {missing:#?}");
    }
}
