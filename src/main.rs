//! The `fzb` command-line tool: argument parsing, file I/O and printing. All the work is done by
//! the library; this binary only connects it to the disk and the terminal.

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
