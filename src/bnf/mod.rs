//! BNF grammars for grammatical evolution: the grammar model, the mapper from genomes to
//! phenotypes, and (in `parse` and `print`) reading and writing grammar files.
//!
//! One machinery serves both directions of seed §5.2: grammar files written by users (the
//! PonyGE2 dialect, plus per-alternative weights; `docs/bnf.md`) and grammars derived from
//! `.fzb` composites (`crate::ge::derive`). `codes` is the catalogue of the `G…` diagnostics,
//! `escape` the decoding of escapes in terminal text.

// Items are `pub(crate)` unless they are part of the library's API.
#![warn(unreachable_pub)]

pub(crate) mod codes;
pub(crate) mod escape;
pub mod map;
pub mod parse;
pub mod print;

pub use codes::BnfCode;
pub use map::{DEFAULT_MAX_EXPANSIONS, MapOptions, Mapped, map, map_codons, prune};
pub use parse::{ParseError, ParseOptions, Parsed, parse, parse_with};

/// A symbol of an alternative.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Symbol {
    /// Literal text, escapes decoded.
    T(String),
    /// A non-terminal, by name including the angle brackets (`<rule>`).
    NT(String),
}

/// One alternative of a rule: its symbols and a selection weight (1 unless written).
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    pub symbols: Vec<Symbol>,
    /// Relative weight in the mapper's choice: a weight of 2 acts exactly as the choice written
    /// twice in a row (0 is read as 1).
    pub weight: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RuleDef {
    /// `<name>`.
    pub lhs: String,
    pub choices: Vec<Choice>,
}

/// A grammar: rules in file order; the first is the start symbol.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Grammar {
    pub rules: Vec<RuleDef>,
}

impl Grammar {
    pub fn start(&self) -> Option<&str> {
        self.rules.first().map(|r| r.lhs.as_str())
    }

    pub fn rule(&self, lhs: &str) -> Option<&RuleDef> {
        self.rules.iter().find(|r| r.lhs == lhs)
    }

    /// The same grammar in the form a parse gives: adjacent terminals joined into one (a
    /// terminal ends only at a non-terminal), an alternative without symbols written as the
    /// empty terminal `""`, weight 0 read as 1. It maps every genome to the same phenotype;
    /// `parse(&print(g))` is `g.normalized()`.
    pub fn normalized(&self) -> Grammar {
        let rules = self
            .rules
            .iter()
            .map(|r| RuleDef {
                lhs: r.lhs.clone(),
                choices: r
                    .choices
                    .iter()
                    .map(|c| {
                        let mut symbols: Vec<Symbol> = Vec::with_capacity(c.symbols.len());
                        for s in &c.symbols {
                            match (s, symbols.last_mut()) {
                                (Symbol::T(t), Some(Symbol::T(prev))) => prev.push_str(t),
                                _ => symbols.push(s.clone()),
                            }
                        }
                        if symbols.is_empty() {
                            symbols.push(Symbol::T(String::new()));
                        }
                        Choice { symbols, weight: c.weight.max(1) }
                    })
                    .collect(),
            })
            .collect();
        Grammar { rules }
    }

    /// Resolves non-terminal names to rule indices once, for fast mapping. Fails on an undefined
    /// non-terminal, a rule without alternatives, or a grammar without rules.
    pub fn compile(&self) -> Result<Compiled, String> {
        if self.rules.is_empty() {
            return Err("the grammar has no rules".into());
        }
        let mut index = std::collections::HashMap::with_capacity(self.rules.len());
        for (i, r) in self.rules.iter().enumerate() {
            index.entry(r.lhs.as_str()).or_insert(i);
        }
        let mut rules = Vec::with_capacity(self.rules.len());
        for r in &self.rules {
            if r.choices.is_empty() {
                return Err(format!("{} has no alternatives", r.lhs));
            }
            let mut choices = Vec::with_capacity(r.choices.len());
            let mut cumulative = Vec::with_capacity(r.choices.len());
            let mut total = 0u64;
            for c in &r.choices {
                let mut symbols = Vec::with_capacity(c.symbols.len());
                for s in &c.symbols {
                    symbols.push(match s {
                        Symbol::T(t) => CSymbol::T(t.clone()),
                        Symbol::NT(n) => CSymbol::NT(
                            *index
                                .get(n.as_str())
                                .ok_or_else(|| format!("{n} is used in {} but not defined", r.lhs))?,
                        ),
                    });
                }
                choices.push(symbols);
                total += u64::from(c.weight.max(1));
                cumulative.push(total);
            }
            let weighted = total != choices.len() as u64;
            rules.push(CRule {
                choices,
                cumulative: if weighted { cumulative } else { Vec::new() },
                total,
                unit_cycle: false,
            });
        }
        mark_unit_cycles(&mut rules);
        Ok(Compiled { rules })
    }
}

/// Marks the rules whose expansion, when a single-alternative rule reads no codon, never ends:
/// those on a cycle of single-alternative rules. (With the default option every expansion reads
/// a codon, so the codon budget ends any derivation.)
fn mark_unit_cycles(rules: &mut [CRule]) {
    let n = rules.len();
    // Single-alternative rules and the single-alternative rules their alternative uses.
    let edges: Vec<Vec<usize>> = rules
        .iter()
        .map(|r| {
            if r.total != 1 {
                return Vec::new();
            }
            r.choices[0]
                .iter()
                .filter_map(|s| if let CSymbol::NT(j) = s { Some(*j) } else { None })
                .filter(|&j| rules[j].total == 1)
                .collect()
        })
        .collect();
    // On a cycle, or reaching one (every rule of a cycle reaches the one its search found).
    let mut bad = vec![false; n];
    for cycle in crate::graph::cycles(&edges) {
        for v in cycle.path() {
            bad[v] = true;
        }
    }
    let mut changed = true;
    while changed {
        changed = false;
        for v in 0..n {
            if !bad[v] && edges[v].iter().any(|&w| bad[w]) {
                bad[v] = true;
                changed = true;
            }
        }
    }
    for (r, b) in rules.iter_mut().zip(bad) {
        r.unit_cycle = b;
    }
}

/// A symbol with its non-terminal resolved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CSymbol {
    T(String),
    NT(usize),
}

/// A rule ready for mapping.
#[derive(Clone, Debug, PartialEq)]
pub struct CRule {
    /// The alternatives, in order.
    pub choices: Vec<Vec<CSymbol>>,
    /// Running totals of the weights (`cumulative[k]` = weights of choices `0..=k`), or empty
    /// when every weight is 1.
    pub cumulative: Vec<u64>,
    /// The sum of the weights: the `k` of `codon mod k`.
    pub total: u64,
    /// Expanding this rule never ends when single-alternative rules read no codon.
    pub unit_cycle: bool,
}

impl CRule {
    /// The alternative a codon selects: `codon mod total`, the weighted choices laid out in order
    /// (as if each were written `weight` times).
    #[inline]
    pub fn select(&self, codon: impl Into<u64>) -> usize {
        let slot = codon.into() % self.total.max(1);
        if self.cumulative.is_empty() {
            slot as usize
        } else {
            self.cumulative.partition_point(|&c| c <= slot)
        }
    }
}

/// A grammar ready for mapping: rules by index (0 = start).
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    pub rules: Vec<CRule>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Symbol {
        Symbol::T(s.into())
    }
    fn nt(s: &str) -> Symbol {
        Symbol::NT(s.into())
    }
    fn rule(lhs: &str, choices: Vec<(Vec<Symbol>, u32)>) -> RuleDef {
        RuleDef {
            lhs: lhs.into(),
            choices: choices.into_iter().map(|(symbols, weight)| Choice { symbols, weight }).collect(),
        }
    }

    #[test]
    fn weights_select_as_duplicates() {
        let g = Grammar {
            rules: vec![rule("<a>", vec![(vec![t("x")], 2), (vec![t("y")], 1), (vec![t("z")], 3)])],
        };
        let c = g.compile().unwrap();
        let picks: Vec<usize> = (0..12u8).map(|k| c.rules[0].select(k)).collect();
        assert_eq!(picks, [0, 0, 1, 2, 2, 2, 0, 0, 1, 2, 2, 2]);
        assert_eq!(c.rules[0].total, 6);
    }

    #[test]
    fn compile_rejects_what_cannot_map() {
        assert!(Grammar::default().compile().is_err());
        assert!(Grammar { rules: vec![rule("<a>", vec![])] }.compile().is_err());
        assert!(Grammar { rules: vec![rule("<a>", vec![(vec![nt("<b>")], 1)])] }.compile().is_err());
    }

    #[test]
    fn unit_cycles_are_found() {
        let g = Grammar {
            rules: vec![
                rule("<s>", vec![(vec![nt("<a>")], 1), (vec![t("x")], 1)]),
                rule("<a>", vec![(vec![t("("), nt("<b>")], 1)]),
                rule("<b>", vec![(vec![nt("<a>")], 1)]),
                rule("<c>", vec![(vec![nt("<a>")], 1)]),
                rule("<d>", vec![(vec![nt("<s>")], 1)]),
            ],
        };
        let c = g.compile().unwrap();
        let marks: Vec<bool> = c.rules.iter().map(|r| r.unit_cycle).collect();
        assert_eq!(marks, [false, true, true, true, false]);
    }

    #[test]
    fn normalized_joins_terminals() {
        let g = Grammar {
            rules: vec![rule("<a>", vec![(vec![t("a"), t(""), t("b"), nt("<a>"), t("")], 0), (vec![], 1)])],
        };
        let n = g.normalized();
        assert_eq!(n.rules[0].choices[0].symbols, [t("ab"), nt("<a>"), t("")]);
        assert_eq!(n.rules[0].choices[0].weight, 1);
        assert_eq!(n.rules[0].choices[1].symbols, [t("")]);
    }
}
