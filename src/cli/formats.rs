//! Which kind of file a command was given, from its extension (issue 18, item 5): a `.fzb`
//! source, an FLL, FCL or MATLAB FIS engine (which `check`, `compile`, `eval` and `convert` read
//! through the importers), or an unknown extension (the message names the formats). A path
//! without an extension is read as `.fzb`, as before.

use fzb::interop::Format;

/// What a path holds, by its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    Fzb,
    /// FLL, FCL or FIS.
    Engine(Format),
    Unknown,
}

/// The kind of `path`.
pub(super) fn kind(path: &str) -> Kind {
    if std::path::Path::new(path).extension().is_none() {
        return Kind::Fzb;
    }
    match Format::of_path(path) {
        Some(Format::Fzb) => Kind::Fzb,
        Some(f) => Kind::Engine(f),
        None => Kind::Unknown,
    }
}

/// The formats fzb reads, for messages.
pub(super) const FORMATS: &str = ".fzb (a hierarchy), .fll (fuzzylite's FLL), .fcl (IEC 61131-7 FCL) and .fis (MATLAB's Fuzzy Logic Toolbox); `fzb eval` also reads a compiled PLAN.json";

/// Why `path` cannot be read as source by `command`, or `None` when it can (a `.fzb` file, or
/// an engine when `engines` is true).
pub(super) fn refusal(path: &str, command: &str, engines: bool) -> Option<String> {
    match kind(path) {
        Kind::Fzb => None,
        Kind::Engine(_) if engines => None,
        Kind::Engine(f) => Some(format!(
            "`{path}` is an {} file; `fzb {command}` reads .fzb sources: use `fzb convert {path} OUT.fzb` \
             first, or `fzb eval {path}` / `fzb check {path}` to run or check it as it is",
            f.name()
        )),
        Kind::Unknown => Some(format!("`{path}`: unknown extension; fzb reads {FORMATS}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_come_from_the_extension() {
        assert_eq!(kind("a.fzb"), Kind::Fzb);
        assert_eq!(kind("/proc/self/status"), Kind::Fzb);
        assert_eq!(kind("a.FLL"), Kind::Engine(Format::Fll));
        assert_eq!(kind("a.fis"), Kind::Engine(Format::Fis));
        assert_eq!(kind("a.txt"), Kind::Unknown);
        assert!(refusal("a.fll", "lint", false).unwrap().contains("FLL file"));
        assert!(refusal("a.fll", "check", true).is_none());
        assert!(refusal("a.txt", "check", true).unwrap().contains(".fcl"));
    }
}
