//! The standard library: `.fzb` modules embedded in the binary, named `std::…`.
//!
//! The files live in `stdlib/`; diagnostics inside them name the module (`std::terms`), not a
//! path, so they read the same on every machine.

/// Every stdlib module: its name and its text.
pub const MODULES: &[(&str, &str)] = &[
    ("std::terms", include_str!("../stdlib/terms.fzb")),
    ("std::state2d", include_str!("../stdlib/state2d.fzb")),
    ("std::state3d", include_str!("../stdlib/state3d.fzb")),
    ("std::primitives2d", include_str!("../stdlib/primitives2d.fzb")),
    ("std::primitives3d", include_str!("../stdlib/primitives3d.fzb")),
];

/// The text of a module, by name (`std::terms`).
pub fn module(name: &str) -> Option<&'static str> {
    MODULES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
