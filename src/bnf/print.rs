//! Writing grammars back as BNF text that `parse` reads back: `parse(&print(g))` is
//! `g.normalized()` (adjacent terminals joined, an empty alternative as `""`), in the compatible
//! and the strict mode, without warnings.
//!
//! One rule per paragraph, one alternative per line after the first (`| …`). A terminal is
//! written as it is where that reads back the same — `(<e>+<e>)`, `x[:, <idx>]` — and quoted
//! otherwise (delimiters, escapes, leading or trailing spaces of the alternative; see
//! `escape::encode_quoted`). A weight other than 1 follows its alternative as ` @weight(N)`.
//! Rule names are written as they are: they must be `<`, no whitespace, `|` or `>`, then `>`,
//! and a rule needs at least one alternative, for the text to read back.

use super::escape::encode_quoted;
use super::{Grammar, Symbol};

/// BNF text that `parse` reads back to `g.normalized()`.
pub fn print(g: &Grammar) -> String {
    let mut out = String::new();
    for r in &g.rules {
        out.push_str(&r.lhs);
        out.push_str(" ::=");
        for (k, c) in r.choices.iter().enumerate() {
            out.push_str(if k == 0 { " " } else { "\n    | " });
            if c.symbols.is_empty() {
                out.push_str("\"\"");
            }
            let last = c.symbols.len().saturating_sub(1);
            for (i, s) in c.symbols.iter().enumerate() {
                match s {
                    Symbol::NT(n) => out.push_str(n),
                    Symbol::T(t) if bare(t, i == 0, i == last) => out.push_str(t),
                    Symbol::T(t) => out.push_str(&encode_quoted(t)),
                }
            }
            if c.weight > 1 {
                out.push_str(&format!(" @weight({})", c.weight));
            }
        }
        out.push_str("\n\n");
    }
    out
}

/// Whether a terminal reads back the same unquoted at this place of its alternative.
fn bare(t: &str, first: bool, last: bool) -> bool {
    !t.is_empty()
        && t.chars().all(|c| {
            !matches!(c, '\'' | '"' | '<' | '|' | '#' | '\\')
                && (c == ' ' || !(c.is_whitespace() || c.is_control()))
        })
        && !t.contains("::=")
        && !t.contains("@weight(")
        && !(first && (t.starts_with(' ') || t.starts_with("GE_RANGE:")))
        && !(last && t.ends_with(' '))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bnf::{Choice, RuleDef, parse};

    #[test]
    fn prints_readably_and_reads_back() {
        let t = |s: &str| Symbol::T(s.into());
        let nt = |s: &str| Symbol::NT(s.into());
        let g = Grammar {
            rules: vec![
                RuleDef {
                    lhs: "<e>".into(),
                    choices: vec![
                        Choice { symbols: vec![t("("), nt("<e>"), t("+"), nt("<e>"), t(")")], weight: 1 },
                        Choice { symbols: vec![t("x[:, "), nt("<i>"), t("]")], weight: 3 },
                        Choice { symbols: vec![t(" if "), nt("<i>"), t(" :\n\t")], weight: 1 },
                        Choice {
                            symbols: vec![t("it's \"q\" # | \\ GE_RANGE:2 <a> ::= b @weight(2)")],
                            weight: 1,
                        },
                        Choice { symbols: vec![], weight: 1 },
                    ],
                },
                RuleDef {
                    lhs: "<i>".into(),
                    choices: vec![Choice { symbols: vec![t("GE_RANGE:3")], weight: 1 }],
                },
            ],
        };
        let text = print(&g);
        assert!(
            text.starts_with(
                "<e> ::= (<e>+<e>)\n    | x[:, <i>] @weight(3)\n    | \" if \"<i>\" :\\n\\t\"\n"
            ),
            "{text}"
        );
        assert_eq!(parse(&text).unwrap(), g.normalized(), "{text}");
    }
}
