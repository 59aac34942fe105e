//! Reading BNF grammar files (placeholder until implemented).

use super::Grammar;

/// Parses a grammar file's text.
pub fn parse(_text: &str) -> Result<Grammar, String> {
    Err("BNF parsing is not implemented yet".into())
}
