//! Lints: valid but almost certainly wrong controllers (issue 7). Placeholder until implemented.
