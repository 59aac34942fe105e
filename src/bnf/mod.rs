//! BNF grammars for grammatical evolution: the grammar model, the mapper from genomes to
//! phenotypes, and (in `parse` and `print`) reading and writing grammar files.
//!
//! One machinery serves both directions of seed §5.2: grammar files written by users (the
//! PonyGE2 dialect, plus per-alternative weights) and grammars derived from `.fzb` composites
//! (`crate::ge::derive`).

pub mod map;
pub mod parse;
pub mod print;

pub use map::{MapOptions, Mapped, map};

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
    /// Relative weight in the mapper's choice (a weight of 2 acts as the choice written twice).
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

    /// Resolves non-terminal names to rule indices once, for fast mapping; `None` names an
    /// undefined non-terminal.
    pub fn compile(&self) -> Result<Compiled, String> {
        let index = |name: &str| self.rules.iter().position(|r| r.lhs == name);
        let mut rules = Vec::with_capacity(self.rules.len());
        for r in &self.rules {
            let mut choices = Vec::new();
            for c in &r.choices {
                let mut symbols = Vec::new();
                for s in &c.symbols {
                    symbols.push(match s {
                        Symbol::T(t) => CSymbol::T(t.clone()),
                        Symbol::NT(n) => CSymbol::NT(
                            index(n).ok_or_else(|| format!("{n} is used in {} but not defined", r.lhs))?,
                        ),
                    });
                }
                for _ in 0..c.weight.max(1) {
                    choices.push(symbols.clone());
                }
            }
            rules.push(choices);
        }
        if rules.is_empty() {
            return Err("the grammar has no rules".into());
        }
        Ok(Compiled { rules })
    }
}

/// A symbol with its non-terminal resolved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CSymbol {
    T(String),
    NT(usize),
}

/// A grammar ready for mapping: rules by index (0 = start), each alternative repeated by its weight.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    pub rules: Vec<Vec<Vec<CSymbol>>>,
}
