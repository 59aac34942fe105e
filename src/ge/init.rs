//! The first generation (issue 18, item 14): random genomes (the seed's), or genomes read off
//! derivation trees of bounded depth, as PonyGE2's `rhh` (sensible initialisation: ramped
//! half-and-half) and `PI_grow` build them.
//!
//! Depth counts the non-terminal expansions on a tree's longest root-to-leaf path; a rule's
//! *minimum depth* is the smallest depth of a tree that finishes from it, and a choice's the
//! depth it needs (1 + the largest minimum depth of its non-terminals). A choice is *recursive*
//! when one of its non-terminals can derive that non-terminal again. With them:
//! - **grow** picks, at each node, among the choices that can still finish within the depth left;
//! - **full** picks recursive ones while they fit, else those that need the most depth, so every
//!   branch reaches the limit as far as the grammar lets it;
//! - **PI grow** expands the open nodes in random order, recursive choices only until one branch
//!   has reached the limit, then as grow.
//!
//! The ramp runs the depths from the start rule's minimum depth to `max_init_depth` and shares the
//! population out evenly over them (half grow, half full for ramped half-and-half), as PonyGE2's.
//! The genome is the tree's choices in the order the mapper reads them (leftmost first; a rule with
//! one alternative gets a codon only when unit rules read one), each as a random codon that selects
//! it, followed by a random tail half as long: so every initial genome maps to its tree. PonyGE2's
//! `PI_grow` writes its codons in expansion order instead, for its position-independent mapper;
//! fzb maps leftmost first, and a genome in expansion order would not map to the tree it came from.
//! Choices that no 8-bit codon selects (beyond the 256th slot of a rule) are never used.

use rand::seq::SliceRandom;
use rand::{Rng, RngExt};

use crate::bnf::{CSymbol, Compiled, MapOptions};

/// A depth no tree reaches: the rule cannot finish.
const UNFINISHED: usize = usize::MAX;

/// How trees are grown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Grow,
    Full,
    PiGrow,
}

/// The depth facts of a compiled grammar that tree initialisation needs.
#[derive(Clone, Debug)]
pub struct Depths {
    /// Minimum depth of each rule ([`UNFINISHED`] when it cannot finish).
    pub min_depth: Vec<usize>,
    /// Per rule, per choice: the depth the choice needs.
    choice_depth: Vec<Vec<usize>>,
    /// Per rule, per choice: whether it is recursive.
    recursive: Vec<Vec<bool>>,
    /// Per rule, per choice: whether an 8-bit codon selects it.
    encodable: Vec<Vec<bool>>,
}

fn nonterminals(symbols: &[CSymbol]) -> impl Iterator<Item = usize> + '_ {
    symbols.iter().filter_map(|s| if let CSymbol::NT(r) = s { Some(*r) } else { None })
}

/// The slots `start..end` of choice `k` of `rule` in `codon mod total` (weighted choices laid
/// out in order, as [`crate::bnf::CRule::select`] reads them).
fn slots(rule: &crate::bnf::CRule, k: usize) -> (u64, u64) {
    if rule.cumulative.is_empty() {
        (k as u64, k as u64 + 1)
    } else {
        (if k == 0 { 0 } else { rule.cumulative[k - 1] }, rule.cumulative[k])
    }
}

impl Depths {
    pub fn of(grammar: &Compiled) -> Depths {
        let n = grammar.rules.len();
        let encodable: Vec<Vec<bool>> = grammar
            .rules
            .iter()
            .map(|r| (0..r.choices.len()).map(|k| slots(r, k).0 <= u64::from(u8::MAX)).collect())
            .collect();
        // Minimum depths: a fixpoint from "nothing finishes".
        let mut min_depth = vec![UNFINISHED; n];
        loop {
            let mut changed = false;
            for (i, r) in grammar.rules.iter().enumerate() {
                for (k, c) in r.choices.iter().enumerate() {
                    if !encodable[i][k] {
                        continue;
                    }
                    let need = choice_need(c, &min_depth);
                    if need < min_depth[i] {
                        min_depth[i] = need;
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        let choice_depth = grammar
            .rules
            .iter()
            .map(|r| r.choices.iter().map(|c| choice_need(c, &min_depth)).collect())
            .collect();
        // Reachability between rules, for recursion.
        let mut reach = vec![vec![false; n]; n];
        for (i, r) in grammar.rules.iter().enumerate() {
            for c in &r.choices {
                for j in nonterminals(c) {
                    reach[i][j] = true;
                }
            }
        }
        for k in 0..n {
            let through = reach[k].clone();
            for row in reach.iter_mut().filter(|row| row[k]) {
                for (to, &via) in row.iter_mut().zip(&through) {
                    *to |= via;
                }
            }
        }
        let recursive = grammar
            .rules
            .iter()
            .enumerate()
            .map(|(i, r)| r.choices.iter().map(|c| nonterminals(c).any(|j| j == i || reach[j][i])).collect())
            .collect();
        Depths { min_depth, choice_depth, recursive, encodable }
    }

    /// The choices of rule `r` that can finish within `depth`, by `method` (full and the first
    /// phase of PI grow: `prefer_deep`).
    fn available(&self, r: usize, depth: usize, prefer_deep: bool) -> Vec<usize> {
        let fits: Vec<usize> = (0..self.choice_depth[r].len())
            .filter(|&k| self.encodable[r][k] && self.choice_depth[r][k] <= depth)
            .collect();
        if !prefer_deep {
            return fits;
        }
        let recursive: Vec<usize> = fits.iter().copied().filter(|&k| self.recursive[r][k]).collect();
        if !recursive.is_empty() {
            return recursive;
        }
        let deepest = fits.iter().map(|&k| self.choice_depth[r][k]).max().unwrap_or(0);
        fits.into_iter().filter(|&k| self.choice_depth[r][k] == deepest).collect()
    }
}

fn choice_need(symbols: &[CSymbol], min_depth: &[usize]) -> usize {
    let mut need = 1usize;
    for j in nonterminals(symbols) {
        if min_depth[j] == UNFINISHED {
            return UNFINISHED;
        }
        need = need.max(min_depth[j] + 1);
    }
    need
}

/// A derivation tree: the choice made at each node and its children, in symbol order.
struct Node {
    rule: usize,
    choice: usize,
    children: Vec<Node>,
}

/// Picks one of `available` by the choices' weights (a weight of 2 counts as the choice written
/// twice, as in the mapper).
fn pick<R: Rng>(rng: &mut R, grammar: &Compiled, r: usize, available: &[usize]) -> usize {
    let rule = &grammar.rules[r];
    let weight = |k: usize| {
        let (a, b) = slots(rule, k);
        b.min(256).saturating_sub(a).max(1)
    };
    let total: u64 = available.iter().map(|&k| weight(k)).sum();
    let mut x = rng.random_range(0..total.max(1));
    for &k in available {
        if x < weight(k) {
            return k;
        }
        x -= weight(k);
    }
    available[available.len() - 1]
}

/// Grows a tree top-down, left to right (grow or full).
fn grow<R: Rng>(
    rng: &mut R,
    grammar: &Compiled,
    limits: &Depths,
    r: usize,
    depth: usize,
    full: bool,
) -> Node {
    let available = limits.available(r, depth, full);
    let choice = pick(rng, grammar, r, &available);
    let children = nonterminals(&grammar.rules[r].choices[choice])
        .map(|j| grow(rng, grammar, limits, j, depth - 1, full))
        .collect();
    Node { rule: r, choice, children }
}

/// Position-independent grow: open nodes expanded in random order.
fn pi_grow<R: Rng>(rng: &mut R, grammar: &Compiled, limits: &Depths, start: usize, max_depth: usize) -> Node {
    // Nodes live in an arena while the tree grows: (rule, depth of the node, choice, children).
    struct Open {
        rule: usize,
        level: usize,
        choice: usize,
        children: Vec<usize>,
    }
    let mut arena = vec![Open { rule: start, level: 1, choice: 0, children: Vec::new() }];
    let mut queue = vec![0usize];
    let mut reached = false;
    while !queue.is_empty() {
        let at = rng.random_range(0..queue.len());
        let id = queue.remove(at);
        let (r, level) = (arena[id].rule, arena[id].level);
        let left = max_depth + 1 - level;
        let available = limits.available(r, left, !reached);
        let choice = pick(rng, grammar, r, &available);
        arena[id].choice = choice;
        let kids: Vec<usize> = nonterminals(&grammar.rules[r].choices[choice]).collect();
        for (i, j) in kids.into_iter().enumerate() {
            let child = arena.len();
            arena.push(Open { rule: j, level: level + 1, choice: 0, children: Vec::new() });
            arena[id].children.push(child);
            queue.insert(at + i, child);
        }
        if level >= max_depth {
            reached = true;
        }
    }
    fn build(arena: &[Open], id: usize) -> Node {
        let o = &arena[id];
        Node {
            rule: o.rule,
            choice: o.choice,
            children: o.children.iter().map(|&c| build(arena, c)).collect(),
        }
    }
    build(&arena, 0)
}

/// A random codon that selects `choice` of rule `r`.
fn codon<R: Rng>(rng: &mut R, grammar: &Compiled, r: usize, choice: usize) -> u8 {
    let rule = &grammar.rules[r];
    let (a, b) = slots(rule, choice);
    let slot = rng.random_range(a..b.min(256).max(a + 1));
    let total = rule.total.max(1);
    let lifts = (u64::from(u8::MAX) - slot) / total;
    (slot + total * rng.random_range(0..=lifts)) as u8
}

/// The tree's codons in the mapper's order.
fn genome_of<R: Rng>(rng: &mut R, grammar: &Compiled, options: MapOptions, tree: &Node, out: &mut Vec<u8>) {
    if grammar.rules[tree.rule].total != 1 || options.unit_rules_consume {
        out.push(codon(rng, grammar, tree.rule, tree.choice));
    }
    for child in &tree.children {
        genome_of(rng, grammar, options, child, out);
    }
}

/// One genome from a tree grown by `method` to `depth`, with its random tail.
pub fn genome<R: Rng>(
    rng: &mut R,
    grammar: &Compiled,
    limits: &Depths,
    options: MapOptions,
    method: Method,
    depth: usize,
) -> Vec<u8> {
    let tree = match method {
        Method::Grow => grow(rng, grammar, limits, 0, depth, false),
        Method::Full => grow(rng, grammar, limits, 0, depth, true),
        Method::PiGrow => pi_grow(rng, grammar, limits, 0, depth),
    };
    let mut g = Vec::new();
    genome_of(rng, grammar, options, &tree, &mut g);
    if g.is_empty() {
        // Only unit rules that read no codon: any codon maps.
        g.push(rng.random_range(0..=u8::MAX));
    }
    let tail = g.len() / 2;
    g.extend((0..tail).map(|_| rng.random_range(0..=u8::MAX)));
    g
}

/// The depths a ramp to `max_depth` runs over, or why there are none.
pub fn ramp(limits: &Depths, max_depth: usize) -> Result<std::ops::RangeInclusive<usize>, String> {
    let least = limits.min_depth.first().copied().unwrap_or(UNFINISHED);
    if least == UNFINISHED {
        return Err("the grammar's start rule never finishes: no derivation tree can be grown".into());
    }
    if max_depth < least {
        return Err(format!(
            "`max_init_depth` is {max_depth}, but the grammar's smallest derivation tree is {least} deep"
        ));
    }
    Ok(least..=max_depth)
}

/// A first generation of `size` genomes: ramped half-and-half (`Grow` and `Full` in pairs) or
/// PI grow, the depths shared out evenly, the remainder at depths drawn without replacement.
pub fn population<R: Rng>(
    rng: &mut R,
    grammar: &Compiled,
    options: MapOptions,
    size: usize,
    max_depth: usize,
    half_and_half: bool,
) -> Result<Vec<Vec<u8>>, String> {
    let limits = Depths::of(grammar);
    let mut depths: Vec<usize> = ramp(&limits, max_depth)?.collect();
    let methods: &[Method] = if half_and_half { &[Method::Grow, Method::Full] } else { &[Method::PiGrow] };
    let slots = size.div_ceil(methods.len());
    depths.truncate(slots.max(1));
    let times = slots / depths.len();
    let mut plan: Vec<usize> = depths.iter().flat_map(|&d| std::iter::repeat_n(d, times)).collect();
    let mut rest = depths.clone();
    rest.shuffle(rng);
    plan.extend(rest.into_iter().take(slots - plan.len()));
    let mut out = Vec::with_capacity(size);
    for d in plan {
        for &m in methods {
            if out.len() < size {
                out.push(genome(rng, grammar, &limits, options, m, d));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bnf::{self, map};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    const EXPR: &str = "<e> ::= <e> \"+\" <e> | \"(\" <e> \")\" | <v>\n<v> ::= \"x\" | \"y\"\n";

    fn compiled(text: &str) -> Compiled {
        bnf::parse(text).expect("parses").compile().expect("compiles")
    }

    /// A tree's depth: the expansions on its longest root-to-leaf path.
    fn depth(tree: &Node) -> usize {
        1 + tree.children.iter().map(depth).max().unwrap_or(0)
    }

    #[test]
    fn shapes_follow_the_grammar() {
        let g = compiled(EXPR);
        let s = Depths::of(&g);
        assert_eq!(s.min_depth, vec![2, 1]);
        assert_eq!(s.choice_depth[0], vec![3, 3, 2]);
        assert_eq!(s.recursive[0], vec![true, true, false]);
        assert_eq!(s.recursive[1], vec![false, false]);
    }

    #[test]
    fn trees_keep_their_depth_and_full_trees_fill_it() {
        let g = compiled(EXPR);
        let s = Depths::of(&g);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for d in 2..=7 {
            for _ in 0..50 {
                let full = grow(&mut rng, &g, &s, 0, d, true);
                assert_eq!(depth(&full), d, "a full tree reaches its depth");
                assert!(depth(&grow(&mut rng, &g, &s, 0, d, false)) <= d);
                assert_eq!(depth(&pi_grow(&mut rng, &g, &s, 0, d)), d, "PI grow reaches its depth once");
            }
        }
    }

    #[test]
    fn genomes_map_to_their_trees() {
        let g = compiled(EXPR);
        let s = Depths::of(&g);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for unit in [true, false] {
            let options = MapOptions { max_wraps: 0, unit_rules_consume: unit, ..MapOptions::default() };
            for m in [Method::Grow, Method::Full, Method::PiGrow] {
                for _ in 0..100 {
                    let tree = match m {
                        Method::Grow => grow(&mut rng, &g, &s, 0, 6, false),
                        Method::Full => grow(&mut rng, &g, &s, 0, 6, true),
                        Method::PiGrow => pi_grow(&mut rng, &g, &s, 0, 6),
                    };
                    let mut codons = Vec::new();
                    genome_of(&mut rng, &g, options, &tree, &mut codons);
                    let mapped = map(&g, &codons, options);
                    assert_eq!(mapped.used_codons, codons.len(), "every codon is read, no wrap");
                    assert_eq!(mapped.phenotype.as_deref(), Some(text(&g, &tree).as_str()));
                }
            }
        }
    }

    fn text(g: &Compiled, tree: &Node) -> String {
        let mut out = String::new();
        let mut kids = tree.children.iter();
        for s in &g.rules[tree.rule].choices[tree.choice] {
            match s {
                CSymbol::T(t) => out.push_str(t),
                CSymbol::NT(_) => out.push_str(&text(g, kids.next().expect("a child per non-terminal"))),
            }
        }
        out
    }

    #[test]
    fn weighted_and_wide_rules_get_codons_that_select_the_choice() {
        let mut wide = String::from("<s> ::= <t> | <t> <s>\n<t> ::= ");
        wide.push_str(&(0..300).map(|i| format!("\"t{i}\"")).collect::<Vec<_>>().join(" | "));
        let g = compiled(&(wide + "\n"));
        let s = Depths::of(&g);
        assert!(s.encodable[1][255] && !s.encodable[1][256]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..200 {
            let c = codon(&mut rng, &g, 1, 255);
            assert_eq!(g.rules[1].select(c), 255);
        }
        let w = compiled("<a> ::= \"x\" @weight(3) | \"y\"\n");
        for _ in 0..200 {
            let c = codon(&mut rng, &w, 0, 0);
            assert_eq!(w.rules[0].select(c), 0);
            assert_eq!(w.rules[0].select(codon(&mut rng, &w, 0, 1)), 1);
        }
    }

    #[test]
    fn populations_ramp_and_refuse_shallow_limits() {
        let g = compiled(EXPR);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let options = MapOptions::default();
        for half in [true, false] {
            let p = population(&mut rng, &g, options, 51, 6, half).unwrap();
            assert_eq!(p.len(), 51);
            assert!(p.iter().all(|x| map(&g, x, options).valid()));
        }
        let e = population(&mut rng, &g, options, 10, 1, true).unwrap_err();
        assert!(e.contains("max_init_depth") && e.contains('2'), "{e}");
        let never = compiled("<a> ::= <a> \"x\"\n");
        assert!(population(&mut rng, &never, options, 4, 5, false).unwrap_err().contains("never finishes"));
    }
}
