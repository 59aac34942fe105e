//! Writing grammars back as BNF text.

use super::{Grammar, Symbol};

/// BNF text that `parse` reads back to the same grammar.
pub fn print(g: &Grammar) -> String {
    let mut out = String::new();
    for r in &g.rules {
        out.push_str(&r.lhs);
        out.push_str(" ::=");
        for (k, c) in r.choices.iter().enumerate() {
            out.push_str(if k == 0 { " " } else { "\n    | " });
            for s in &c.symbols {
                match s {
                    Symbol::NT(n) => out.push_str(n),
                    Symbol::T(t) => {
                        out.push('"');
                        out.push_str(&t.replace('\\', "\\\\").replace('"', "\\\"").replace('\n', "\\n"));
                        out.push('"');
                    }
                }
            }
            if c.weight != 1 {
                out.push_str(&format!(" @weight({})", c.weight));
            }
        }
        out.push_str("\n\n");
    }
    out
}
