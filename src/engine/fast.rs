//! Rulesets prepared for the engine: each rule's antecedent in a shortcut form where it has
//! one (a term, two terms joined, a conjunction of disjunctions) and the stack program
//! otherwise, grouped by a guard term so rules that cannot fire are skipped, and packed for the
//! loop most evaluations run. The engine ([`super::Engine`]) fires them.

use super::eval_program;
use crate::operators::Hedge;
use crate::plan::{Op, Plan};

/// An antecedent in the shape most rules have, evaluated without the stack machine.
#[derive(Clone, Copy, Debug)]
pub(super) enum Fast {
    One(u32),
    And2(u32, u32),
    Or2(u32, u32),
    /// A left-deep conjunction of left-deep disjunctions of terms (`(a or b) and c and …`),
    /// as `FastRuleset::cnf[start..end]`: per clause its length, then its terms.
    Cnf(u32, u32),
    /// Any other program: run `plan.rulesets[r].rules[k].program`.
    Program,
}

/// A rule as the engine runs it.
#[derive(Clone, Debug)]
pub(super) struct FastRule {
    pub(super) fast: Fast,
    pub(super) weight: f64,
    /// Some consequent has a hedge (a rule that did not fire may still assign).
    pub(super) hedged: bool,
    /// Per consequent: the activation cell (`slot * width + local term`), slot and term.
    pub(super) cells: Vec<(u32, u32, u32)>,
    /// The guard term of the rule's group ([`FastRuleset::groups`]), if any.
    pub(super) group: Option<u32>,
    /// Zero clauses: sets of terms, as ranges of [`FastRuleset::clause_terms`]; when every
    /// membership lies in `[0, 1]` and a clause's terms are all zero, the activation is exactly
    /// zero (any t-norm with a zero is zero, any s-norm of zeros is zero, `very`, `somewhat`,
    /// `extremely` and `seldom` keep zero), so the rule is not evaluated.
    pub(super) clauses: Vec<(u32, u32)>,
}

/// A ruleset's rules, grouped by a guard term: a term whose zero membership makes the rule's
/// activation zero (the term of `x is T`, either term of `x is T and y is U`, for any t-norm).
/// Only groups whose guard is non-zero are evaluated: in a strong partition, most are not.
#[derive(Clone, Debug, Default)]
pub(super) struct FastRuleset {
    pub(super) rules: Vec<FastRule>,
    pub(super) groups: Vec<(u32, Vec<u32>)>,
    /// Rules without a guard (disjunctions, negations, hedges, consequent hedges).
    pub(super) always: Vec<u32>,
    /// The order rules fire in: each group's rules, groups in order, then `always` (the order
    /// of contributions to sums, kept so results do not move by an ulp).
    pub(super) order: Vec<u32>,
    /// The rules again, in `order`, packed for [`Engine::fire_plain`].
    pub(super) plain: Vec<PlainRule>,
    /// Activation cells of the plain rules' consequents (`PlainRule::cells` ranges over it).
    pub(super) plain_cells: Vec<u32>,
    /// Per entry of `plain_cells`: its consequent's hedges, a range of `plain_hedges`.
    pub(super) hedge_ranges: Vec<(u32, u32)>,
    /// The hedges of every consequent, in their order in the rule (applied last to first).
    pub(super) plain_hedges: Vec<Hedge>,
    /// The terms of every rule's zero clauses (`FastRule::clauses` ranges over it).
    pub(super) clause_terms: Vec<u32>,
    /// The clauses of every `Fast::Cnf` antecedent.
    pub(super) cnf: Vec<u32>,
}

/// A rule packed for the loop most evaluations run ([`Engine::fire_plain`]): no trace, every
/// rule fires, shareable aggregation.
#[derive(Clone, Copy, Debug)]
pub(super) struct PlainRule {
    pub(super) fast: Fast,
    /// Some consequent has a hedge (then the rule has no guard and no zero clauses).
    pub(super) hedged: bool,
    /// The group guard term, or `u32::MAX`.
    pub(super) guard: u32,
    pub(super) weight: f64,
    /// The rule's index in its ruleset (for `Fast::Program` and its zero clauses).
    pub(super) rule: u32,
    /// `plain_cells[cells.0..cells.1]`.
    pub(super) cells: (u32, u32),
}

impl FastRuleset {
    /// The antecedent's degree of rule `k` (before the rule's weight), as the stack machine
    /// computes it: the same operations in the same order.
    pub(super) fn degree(&self, rs: &crate::plan::Ruleset, k: usize, mu: &[f64], stack: &mut [f64]) -> f64 {
        let ops = rs.operators;
        match self.rules[k].fast {
            Fast::One(t) => mu[t as usize],
            Fast::And2(a, b) => ops.conjunction.apply(mu[a as usize], mu[b as usize]),
            Fast::Or2(a, b) => ops.disjunction.apply(mu[a as usize], mu[b as usize]),
            Fast::Cnf(start, end) => {
                let code = &self.cnf[start as usize..end as usize];
                let mut total = f64::NAN;
                let mut i = 0;
                while i < code.len() {
                    let n = code[i] as usize;
                    let terms = &code[i + 1..i + 1 + n];
                    let clause = terms[1..]
                        .iter()
                        .fold(mu[terms[0] as usize], |c, &t| ops.disjunction.apply(c, mu[t as usize]));
                    total = if i == 0 { clause } else { ops.conjunction.apply(total, clause) };
                    i += 1 + n;
                }
                total
            }
            Fast::Program => eval_program(&rs.rules[k].program, mu, stack, ops.conjunction, ops.disjunction),
        }
    }

    /// Some zero clause of rule `k` has only zero memberships (memberships in `[0, 1]`).
    pub(super) fn provably_zero(&self, k: usize, mu: &[f64]) -> bool {
        self.rules[k].clauses.iter().any(|&(start, end)| {
            self.clause_terms[start as usize..end as usize].iter().all(|&t| mu[t as usize] == 0.0)
        })
    }

    /// The engine form of `rs`; without `shortcuts`, no zero clauses, clause forms or packed
    /// rules (the reference the shortcuts are tested against).
    pub(super) fn new(rs: &crate::plan::Ruleset, plan: &Plan, width: usize, shortcuts: bool) -> FastRuleset {
        let mut out = FastRuleset::default();
        for (k, r) in rs.rules.iter().enumerate() {
            let fast = match fast_form(&r.program) {
                Fast::Program if !shortcuts => Fast::Program,
                Fast::Program => match cnf_form(&r.program) {
                    Some(code) => {
                        let start = out.cnf.len() as u32;
                        out.cnf.extend(code);
                        Fast::Cnf(start, out.cnf.len() as u32)
                    }
                    None => Fast::Program,
                },
                fast => fast,
            };
            let rule = FastRule {
                fast,
                weight: r.weight,
                hedged: r.consequents.iter().any(|c| !c.hedges.is_empty()),
                cells: r
                    .consequents
                    .iter()
                    .map(|c| {
                        let local = c.term - plan.var(rs.slot_vars[c.slot as usize]).first_term;
                        (c.slot * width as u32 + local, c.slot, c.term)
                    })
                    .collect(),
                group: None,
                clauses: Vec::new(),
            };
            let mut rule = rule;
            if !rule.hedged && shortcuts {
                for clause in zero_clauses(&r.program) {
                    let start = out.clause_terms.len() as u32;
                    out.clause_terms.extend(clause);
                    rule.clauses.push((start, out.clause_terms.len() as u32));
                }
            }
            let guard = match rule.fast {
                _ if rule.hedged => None,
                Fast::One(t) | Fast::And2(t, _) => Some(t),
                _ => None,
            };
            match guard {
                Some(t) => match out.groups.iter_mut().find(|(g, _)| *g == t) {
                    Some((_, ks)) => ks.push(k as u32),
                    None => out.groups.push((t, vec![k as u32])),
                },
                None => out.always.push(k as u32),
            }
            rule.group = guard;
            out.rules.push(rule);
        }
        out.order = out
            .groups
            .iter()
            .flat_map(|(_, ks)| ks.iter().copied())
            .chain(out.always.iter().copied())
            .collect();
        if shortcuts {
            for &k in &out.order {
                let rule = &out.rules[k as usize];
                let start = out.plain_cells.len() as u32;
                out.plain_cells.extend(rule.cells.iter().map(|c| c.0));
                for c in &rs.rules[k as usize].consequents {
                    let from = out.plain_hedges.len() as u32;
                    out.plain_hedges.extend(c.hedges.iter().copied());
                    out.hedge_ranges.push((from, out.plain_hedges.len() as u32));
                }
                out.plain.push(PlainRule {
                    fast: rule.fast,
                    hedged: rule.hedged,
                    guard: rule.group.unwrap_or(u32::MAX),
                    weight: rule.weight,
                    rule: k,
                    cells: (start, out.plain_cells.len() as u32),
                });
            }
        }
        out
    }
}

/// The zero clauses of a postfix antecedent (see [`FastRule::clauses`]): sets of terms such
/// that the antecedent is zero when all terms of one set are zero, at most 4, fewest terms first.
pub(super) fn zero_clauses(program: &[Op]) -> Vec<Vec<u32>> {
    const MOST: usize = 8;
    let mut stack: Vec<Vec<Vec<u32>>> = Vec::new();
    for op in program {
        match *op {
            Op::Term { term } => stack.push(vec![vec![term]]),
            Op::Hedge { hedge: Hedge::Not | Hedge::Any } => {
                if let Some(top) = stack.last_mut() {
                    top.clear();
                }
            }
            Op::Hedge { .. } => {}
            Op::And | Op::Or => {
                let (Some(b), Some(a)) = (stack.pop(), stack.pop()) else { return Vec::new() };
                let joined = if *op == Op::And {
                    a.into_iter().chain(b).take(MOST).collect()
                } else {
                    a.iter()
                        .flat_map(|x| b.iter().map(move |y| x.iter().chain(y).copied().collect::<Vec<u32>>()))
                        .take(MOST)
                        .collect()
                };
                stack.push(joined);
            }
        }
    }
    let mut clauses: Vec<Vec<u32>> = stack
        .pop()
        .unwrap_or_default()
        .into_iter()
        .filter(|c| !c.is_empty())
        .map(|mut c| {
            c.sort_unstable();
            c.dedup();
            c
        })
        .collect();
    // Fewest terms first: the clause most likely to be all zero.
    clauses.sort_by(|a, b| (a.len(), a).cmp(&(b.len(), b)));
    clauses.dedup();
    clauses.truncate(4);
    clauses
}

/// The clauses of a program of the shape `Fast::Cnf` stands for, or `None`: a clause is a
/// term followed by `(term, or)` pairs (left-deep); clauses after the first end in `and`.
pub(super) fn cnf_form(program: &[Op]) -> Option<Vec<u32>> {
    let mut code = Vec::new();
    let (mut i, mut clauses) = (0, 0);
    loop {
        let Some(&Op::Term { term }) = program.get(i) else { return None };
        let head = code.len();
        code.extend([1, term]);
        i += 1;
        while let (Some(&Op::Term { term }), Some(Op::Or)) = (program.get(i), program.get(i + 1)) {
            code.push(term);
            code[head] += 1;
            i += 2;
        }
        clauses += 1;
        if clauses > 1 {
            if program.get(i) != Some(&Op::And) {
                return None;
            }
            i += 1;
        }
        if i == program.len() {
            return Some(code);
        }
    }
}

pub(super) fn fast_form(program: &[Op]) -> Fast {
    match *program {
        [Op::Term { term }] => Fast::One(term),
        [Op::Term { term: a }, Op::Term { term: b }, Op::And] => Fast::And2(a, b),
        [Op::Term { term: a }, Op::Term { term: b }, Op::Or] => Fast::Or2(a, b),
        _ => Fast::Program,
    }
}
