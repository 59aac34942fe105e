//! Helpers shared by the integration tests (each test binary includes this module and uses
//! some of them).
#![allow(dead_code)]

use std::process::{Command, Output};

/// `examples/heater.fzb` with the heater's three terms `[off, low, high]` replaced and the
/// hierarchy defuzzifying by `defuzzifier`.
pub fn heater_with(terms: [&str; 3], defuzzifier: &str) -> String {
    let path = format!("{}/examples/heater.fzb", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    text.replace("    off  = triangle(0, 0, 5);", &format!("    off  = {};", terms[0]))
        .replace("    low  = triangle(0, 5, 10);", &format!("    low  = {};", terms[1]))
        .replace("    high = triangle(5, 10, 10);", &format!("    high = {};", terms[2]))
        .replace(
            "    level full;\n}",
            &format!("    level full;\n    operators {{ defuzzifier = {defuzzifier}; }}\n}}"),
        )
}

/// Runs the `fzb` binary with `args` from the crate root (so `examples/…` paths resolve),
/// without `RUST_BACKTRACE`; a panic (exit 101) fails the test with its standard error.
pub fn fzb<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let o = Command::new(env!("CARGO_BIN_EXE_fzb"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the fzb binary runs");
    assert_ne!(o.status.code(), Some(101), "fzb panicked:\n{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// Standard output, as text (invalid UTF-8 replaced).
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error, as text (invalid UTF-8 replaced).
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The exit code; a signal fails the test with the output shown.
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or_else(|| panic!("killed by a signal: {}", stderr(o)))
}
