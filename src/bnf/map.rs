//! The genotype → phenotype mapper of grammatical evolution (seed §5.2, fig. 5.4).
//!
//! Leftmost non-terminal first; the choice is `codon mod (number of alternatives)`; when the
//! codons run out reading wraps to the first, at most `max_wraps` times; a derivation still
//! unfinished when the codon budget or the expansion cap is spent is invalid. By default a
//! single-alternative rule consumes a codon, as PonyGE2 does (its mapping vectors are the
//! reference, ../shared/reference/ge); `unit_rules_consume = false` gives GRAPE/libGE behaviour.

use super::{CSymbol, Compiled};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapOptions {
    pub max_wraps: usize,
    /// At most this many non-terminal expansions (the seed's "maximum number of rules").
    pub max_expansions: usize,
    /// Whether a rule with one alternative reads a codon.
    pub unit_rules_consume: bool,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions { max_wraps: 0, max_expansions: usize::MAX, unit_rules_consume: true }
    }
}

/// The result of mapping one genome.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mapped {
    /// `None` when the genome is invalid.
    pub phenotype: Option<String>,
    /// Codons read (counting re-reads after wrapping); meaningful when valid.
    pub used_codons: usize,
}

impl Mapped {
    pub fn valid(&self) -> bool {
        self.phenotype.is_some()
    }
}

/// Maps `genome` (codons 0–255) through `grammar`.
pub fn map(grammar: &Compiled, genome: &[u8], options: MapOptions) -> Mapped {
    let n = genome.len();
    let invalid = Mapped { phenotype: None, used_codons: 0 };
    if n == 0 {
        return invalid;
    }
    let budget = n.saturating_mul(options.max_wraps.saturating_add(1));
    let mut stack: Vec<&CSymbol> = Vec::with_capacity(64);
    let start = CSymbol::NT(0);
    stack.push(&start);
    let (mut i, mut expansions) = (0usize, 0usize);
    let mut out = String::new();
    while let Some(s) = stack.pop() {
        match s {
            CSymbol::T(t) => out.push_str(t),
            CSymbol::NT(r) => {
                let choices = &grammar.rules[*r];
                if expansions >= options.max_expansions {
                    return invalid;
                }
                expansions += 1;
                let k = choices.len();
                let choice = if k == 1 && !options.unit_rules_consume {
                    0
                } else {
                    if i >= budget {
                        return invalid;
                    }
                    let c = genome[i % n] as usize % k;
                    i += 1;
                    c
                };
                stack.extend(choices[choice].iter().rev());
            }
        }
    }
    Mapped { phenotype: Some(out), used_codons: i }
}
