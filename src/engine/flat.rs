//! Evaluation of flat plans (imported FLL/FCL engines) with fuzzylite's semantics.
//!
//! Per evaluation: inputs (clamped only with `lock-range`) are fuzzified; output terms start
//! with aggregated degree 0; each rule block runs its activation method over its rules in file
//! order — a rule's degree is its weight times its antecedent, where an output term reads its
//! aggregated degree so far (chaining); a fired rule adds one activation (term, degree after
//! the consequent's hedges, the block's implication) per consequent; each output's fuzzy set is
//! the aggregation, in order, of its activations; then each output is defuzzified on its grid and
//! its `lock-previous`, `default` and `lock-range` applied — weighted defuzzifiers (Takagi-Sugeno
//! and Tsukamoto outputs) read activation degrees instead of a set: the weighted mean (or sum)
//! of each activated term's value, a closed form. `Compat::Fuzzylite6` switches the
//! firing threshold and the defuzzifiers to fuzzylite 6's definitions.
//!
//! Exactness of the shortcuts (both give the same bits as the plain definition): under `max`
//! aggregation, activations of one term with one implication are merged into one (a t-norm is
//! monotone in the degree); a term's samples outside its support are skipped when
//! `S(y, I(d, 0)) = y` holds for the output's s-norm and the implication (see `skips_zeros`).
//! All buffers are allocated in [`FlatState::new`].

use super::fast::fast_form;
use super::sets::{self, MAX_MIXED};
use super::{Engine, EvalError, Fast, eval_program};
use crate::math::Leaf;
use crate::membership::Shape;
use crate::operators::{SNorm, TNorm};
use crate::plan::{Activation, Comparator, Compat, Flat, FlatDefuzzifier, Plan, Weighted};

/// fuzzylite 6's tolerance for comparing degrees (`fuzzylite::macheps`).
const MACHEPS: f64 = 1e-6;

/// Samples per linear piece above which the closed-form centroid is faster (measured: the
/// crossover for `tipper` is near resolution 400 with 6 pieces).
const SAMPLES_PER_PIECE: usize = 60;

/// One activated term of an output.
#[derive(Clone, Copy, Debug)]
struct Act {
    term: u32,
    degree: f64,
    implication: TNorm,
}

#[derive(Clone, Debug)]
struct FlatRule {
    fast: Fast,
    weight: f64,
    /// Some consequent has a hedge: a rule of degree 0 may still activate (`not`).
    hedged: bool,
}

/// The engine state of a flat plan.
#[derive(Clone, Debug)]
pub(super) struct FlatState {
    flat: Flat,
    /// Per term: it has an activation this evaluation (for its aggregated degree).
    seen: Vec<bool>,
    /// Per term of an output: the grid indices `lo..hi` where its samples are not 0.
    support: Vec<(u32, u32)>,
    /// Per output: its activations this evaluation.
    acts: Vec<Vec<Act>>,
    /// Per output: the s-norm grouping activation degrees (the aggregation, or a plain sum).
    grouping: Vec<SNorm>,
    /// Per output: zero samples may be skipped (see the module docs).
    skips_zeros: Vec<bool>,
    /// Per output: the closed-form centroid is cheaper than sampling (many samples per piece).
    closed: Vec<bool>,
    /// Per ruleset: its rules in engine form.
    rules: Vec<Vec<FlatRule>>,
    /// Degrees of the current block's rules, and an order over them.
    degrees: Vec<f64>,
    order: Vec<u32>,
    /// Per output: the value of the previous evaluation (`lock-previous`).
    previous: Vec<f64>,
    buf: Vec<f64>,
    /// Per output: its grid's sample points.
    xs: Vec<Vec<f64>>,
}

impl FlatState {
    pub(super) fn new(plan: &Plan, flat: &Flat) -> FlatState {
        let mut support = vec![(0, 0); plan.terms.len()];
        for (t, term) in plan.terms.iter().enumerate() {
            let lo = term.samples.iter().position(|s| *s != 0.0);
            let hi = term.samples.iter().rposition(|s| *s != 0.0);
            if let (Some(lo), Some(hi)) = (lo, hi) {
                support[t] = (lo as u32, hi as u32 + 1);
            }
        }
        let mut capacity = vec![0usize; plan.outputs.len()];
        let mut implications: Vec<Vec<TNorm>> = vec![Vec::new(); plan.outputs.len()];
        for b in &flat.blocks {
            let rs = &plan.rulesets[b.ruleset as usize];
            for r in &rs.rules {
                for c in &r.consequents {
                    capacity[c.slot as usize] += 1;
                    implications[c.slot as usize].push(rs.operators.implication);
                }
            }
        }
        let safe_snorm = |s: Option<SNorm>| {
            matches!(
                s,
                Some(
                    SNorm::Max
                        | SNorm::AlgebraicSum
                        | SNorm::UnboundedSum
                        | SNorm::DrasticSum
                        | SNorm::EinsteinSum
                        | SNorm::HamacherSum
                )
            )
        };
        let skips_zeros = flat
            .outputs
            .iter()
            .zip(&implications)
            .map(|(o, imps)| safe_snorm(o.aggregation) && !imps.contains(&TNorm::BoundedDifference))
            .collect();
        let max_rules = plan.rulesets.iter().map(|r| r.rules.len()).max().unwrap_or(0);
        let max_n =
            plan.variables.iter().filter_map(|v| v.output.as_ref()).map(|o| o.grid.n).max().unwrap_or(0);
        // Sampling vectorizes; the closed form costs a few divisions per linear piece.
        let closed = plan
            .outputs
            .iter()
            .map(|v| {
                let grid = plan.var(*v).output.as_ref().expect("outputs have a spec").grid;
                sets::LinearTable::new(plan.terms_of(*v), grid)
                    .is_some_and(|t| grid.n as usize >= SAMPLES_PER_PIECE * t.intervals())
            })
            .collect();
        FlatState {
            closed,
            seen: vec![false; plan.terms.len()],
            support,
            acts: capacity.iter().map(|c| Vec::with_capacity(*c)).collect(),
            grouping: flat.outputs.iter().map(|o| o.aggregation.unwrap_or(SNorm::UnboundedSum)).collect(),
            skips_zeros,
            rules: plan
                .rulesets
                .iter()
                .map(|rs| {
                    rs.rules
                        .iter()
                        .map(|r| FlatRule {
                            fast: fast_form(&r.program),
                            weight: r.weight,
                            hedged: r.consequents.iter().any(|c| !c.hedges.is_empty()),
                        })
                        .collect()
                })
                .collect(),
            degrees: vec![0.0; max_rules],
            order: Vec::with_capacity(max_rules),
            previous: vec![f64::NAN; plan.outputs.len()],
            buf: vec![0.0; max_n as usize],
            xs: plan
                .outputs
                .iter()
                .map(|v| plan.var(*v).output.as_ref().expect("outputs have a spec").grid.points())
                .collect(),
            flat: flat.clone(),
        }
    }

    /// Forgets the previous evaluation (what `lock-previous` keeps).
    pub(super) fn reset(&mut self) {
        self.previous.fill(f64::NAN);
    }
}

fn is_eq(compat: Compat, a: f64, b: f64) -> bool {
    a == b || (compat == Compat::Fuzzylite6 && ((a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())))
}

fn is_gt(compat: Compat, a: f64, b: f64) -> bool {
    a > b && !is_eq(compat, a, b)
}

fn is_lt(compat: Compat, a: f64, b: f64) -> bool {
    a < b && !is_eq(compat, a, b)
}

fn compare(compat: Compat, c: Comparator, a: f64, b: f64) -> bool {
    match c {
        Comparator::Less => is_lt(compat, a, b),
        Comparator::LessOrEqual => a < b || is_eq(compat, a, b),
        Comparator::Equal => is_eq(compat, a, b),
        Comparator::NotEqual => !is_eq(compat, a, b),
        Comparator::GreaterOrEqual => a > b || is_eq(compat, a, b),
        Comparator::Greater => is_gt(compat, a, b),
    }
}

impl Engine {
    pub(super) fn eval_flat(&mut self, inputs: &[f64]) -> Result<(), EvalError> {
        let Some(mut st) = self.flat.take() else { return Ok(()) };
        let result = self.run_flat(&mut st, inputs);
        self.flat = Some(st);
        result
    }

    fn run_flat(&mut self, st: &mut FlatState, inputs: &[f64]) -> Result<(), EvalError> {
        let compat = st.flat.compat;
        for (k, &x) in inputs.iter().enumerate() {
            let v = self.plan.inputs[k];
            let var = self.plan.var(v);
            if x.is_nan() {
                return Err(EvalError::NotANumber { input: var.name.clone() });
            }
            let fi = st.flat.inputs[k];
            let x = if fi.lock_range { x.clamp(var.min, var.max) } else { x };
            self.values[v as usize] = x;
            if fi.enabled {
                self.fuzzify(v);
            } else {
                let first = var.first_term as usize;
                self.mu[first..first + var.term_count as usize].fill(0.0);
            }
        }
        for (k, &v) in self.plan.outputs.iter().enumerate() {
            st.acts[k].clear();
            let var = self.plan.var(v);
            let first = var.first_term as usize;
            let n = var.term_count as usize;
            self.mu[first..first + n].fill(0.0);
            st.seen[first..first + n].fill(false);
        }
        let tracing = self.trace.is_some();
        for b in 0..st.flat.blocks.len() {
            let block = st.flat.blocks[b].clone();
            let r = block.ruleset as usize;
            let ops = self.plan.rulesets[r].operators;
            let n_rules = st.rules[r].len();
            if tracing {
                if let Some(t) = &mut self.trace {
                    t.activations[r] = vec![0.0; n_rules];
                }
            }
            match block.activation {
                Activation::General | Activation::First { .. } | Activation::Last { .. } => {
                    // Each rule fires as soon as its degree is known: later rules see it.
                    let (limit, threshold, backwards) = match block.activation {
                        Activation::First { rules, threshold } => (rules as usize, Some(threshold), false),
                        Activation::Last { rules, threshold } => (rules as usize, Some(threshold), true),
                        _ => (usize::MAX, None, false),
                    };
                    let mut fired = 0;
                    for i in 0..n_rules {
                        let k = if backwards { n_rules - 1 - i } else { i };
                        let a = self.rule_degree(st, r, k);
                        self.record(r, k, a);
                        let fire = match threshold {
                            // Every rule fires (fuzzylite 8); one of degree 0 (or nan, read as
                            // 0) adds nothing unless a consequent hedge lifts it. fuzzylite 6
                            // checks its threshold in `trigger`.
                            None => (a != 0.0 && !a.is_nan()) || st.rules[r][k].hedged,
                            Some(t) => {
                                fired < limit && is_gt(compat, a, 0.0) && (a > t || is_eq(compat, a, t))
                            }
                        };
                        if fire {
                            fired += 1;
                            self.trigger(st, r, k, a, ops.implication);
                        }
                    }
                }
                Activation::Threshold { comparator, threshold } => {
                    for k in 0..n_rules {
                        let a = self.rule_degree(st, r, k);
                        self.record(r, k, a);
                        if compare(compat, comparator, a, threshold) {
                            self.trigger(st, r, k, a, ops.implication);
                        }
                    }
                }
                Activation::Highest { .. } | Activation::Lowest { .. } | Activation::Proportional => {
                    // Every degree first, then the chosen rules fire.
                    st.order.clear();
                    let mut sum = 0.0;
                    for k in 0..n_rules {
                        let a = self.rule_degree(st, r, k);
                        self.record(r, k, a);
                        st.degrees[k] = a;
                        if is_gt(compat, a, 0.0) {
                            st.order.push(k as u32);
                            sum += a;
                        }
                    }
                    let degrees = &st.degrees;
                    let limit = match block.activation {
                        Activation::Highest { rules } => {
                            // Stable: equal degrees keep rule order.
                            st.order.sort_by(|x, y| degrees[*y as usize].total_cmp(&degrees[*x as usize]));
                            rules as usize
                        }
                        Activation::Lowest { rules } => {
                            st.order.sort_by(|x, y| degrees[*x as usize].total_cmp(&degrees[*y as usize]));
                            rules as usize
                        }
                        _ => usize::MAX,
                    };
                    let proportional = block.activation == Activation::Proportional;
                    for i in 0..st.order.len().min(limit) {
                        let k = st.order[i] as usize;
                        let a = if proportional { st.degrees[k] / sum } else { st.degrees[k] };
                        self.trigger(st, r, k, a, ops.implication);
                    }
                }
            }
        }
        for k in 0..self.plan.outputs.len() {
            let v = self.plan.outputs[k];
            let fo = st.flat.outputs[k];
            let value = if !fo.enabled {
                f64::NAN
            } else {
                let raw = self.defuzzify_flat(st, k);
                let empty = st.acts[k].is_empty();
                let mut y = match compat {
                    Compat::Fuzzylite8 => {
                        let mut y = raw;
                        if y.is_nan() && fo.lock_previous {
                            y = st.previous[k];
                        }
                        if y.is_nan() && !fo.default.is_nan() {
                            y = fo.default;
                        }
                        st.previous[k] = y;
                        y
                    }
                    Compat::Fuzzylite6 => {
                        let y = if !empty {
                            raw
                        } else if fo.lock_previous && !st.previous[k].is_nan() {
                            st.previous[k]
                        } else {
                            fo.default
                        };
                        if y.is_finite() {
                            st.previous[k] = y;
                        }
                        y
                    }
                };
                if fo.lock_range && !y.is_nan() {
                    let var = self.plan.var(v);
                    y = y.clamp(var.min, var.max);
                }
                y
            };
            self.values[v as usize] = value;
            self.outputs[k] = value;
        }
        if let Some(trace) = &mut self.trace {
            trace.output_sets.clear();
            for k in 0..self.plan.outputs.len() {
                let v = self.plan.outputs[k];
                let grid = self.plan.var(v).output.as_ref().expect("outputs have a spec").grid;
                let n = grid.n as usize;
                let aggregation = st.flat.outputs[k].aggregation.unwrap_or(SNorm::UnboundedSum);
                sample_all(&self.plan, &st.acts[k], aggregation, None, &mut st.buf[..n]);
                trace.output_sets.push((0..n).map(|i| (grid.point(i), st.buf[i])).collect());
            }
        }
        Ok(())
    }

    fn record(&mut self, r: usize, k: usize, a: f64) {
        if let Some(t) = &mut self.trace {
            t.activations[r][k] = a;
        }
    }

    /// The weight times the antecedent of rule `k` of ruleset `r`.
    fn rule_degree(&mut self, st: &FlatState, r: usize, k: usize) -> f64 {
        let rule = &st.rules[r][k];
        let ops = self.plan.rulesets[r].operators;
        let mu = &self.mu;
        let value = match rule.fast {
            Fast::One(t) => mu[t as usize],
            Fast::And2(a, b) => ops.conjunction.apply(mu[a as usize], mu[b as usize]),
            Fast::Or2(a, b) => ops.disjunction.apply(mu[a as usize], mu[b as usize]),
            // (`fast_form` gives flat plans no `Cnf`: their programs run on the stack machine)
            Fast::Cnf(..) | Fast::Program => eval_program(
                &self.plan.rulesets[r].rules[k].program,
                mu,
                &mut self.stack,
                ops.conjunction,
                ops.disjunction,
            ),
        };
        rule.weight * value
    }

    /// Adds the activations of rule `k` of ruleset `r` fired with degree `a`.
    fn trigger(&mut self, st: &mut FlatState, r: usize, k: usize, a: f64, implication: TNorm) {
        let compat = st.flat.compat;
        if compat == Compat::Fuzzylite6 && !is_gt(compat, a, 0.0) {
            return; // fuzzylite 6's `Rule::trigger`
        }
        let rule = &self.plan.rulesets[r].rules[k];
        // fuzzylite 6's `Consequent::modify` hedges one degree in place: each conclusion's
        // hedges apply on top of the hedges of the conclusions before it.
        let mut carried = a;
        for c in &rule.consequents {
            let out = c.slot as usize;
            let mut d = if compat == Compat::Fuzzylite6 { carried } else { a };
            for h in c.hedges.iter().rev() {
                d = h.apply(d);
            }
            carried = d;
            if compat == Compat::Fuzzylite8 {
                // pyfuzzylite's `Activated.degree`: nan → 0, -inf → 0, inf → 1.
                d = if d.is_nan() || d == f64::NEG_INFINITY {
                    0.0
                } else if d == f64::INFINITY {
                    1.0
                } else {
                    d
                };
            }
            let merge = st.flat.outputs[out].aggregation == Some(SNorm::Max) && (0.0..=1.0).contains(&d);
            let acts = &mut st.acts[out];
            match acts.iter_mut().find(|x| {
                merge && x.term == c.term && x.implication == implication && (0.0..=1.0).contains(&x.degree)
            }) {
                Some(x) => x.degree = x.degree.max(d),
                None => acts.push(Act { term: c.term, degree: d, implication }),
            }
            let t = c.term as usize;
            let grouping = st.grouping[out];
            self.mu[t] =
                if st.seen[t] || compat == Compat::Fuzzylite6 { grouping.apply(self.mu[t], d) } else { d };
            st.seen[t] = true;
        }
    }

    /// The defuzzified value of output `k` before defaults and locks (`nan` when undefined).
    fn defuzzify_flat(&self, st: &mut FlatState, k: usize) -> f64 {
        let fo = st.flat.outputs[k];
        let v = self.plan.outputs[k];
        let var = self.plan.var(v);
        if let Some(kind) = fo.defuzzifier.weighted() {
            let average = matches!(fo.defuzzifier, FlatDefuzzifier::WeightedAverage(_));
            return self.weighted(st, k, kind, average);
        }
        if fo.defuzzifier == FlatDefuzzifier::Singletons {
            let (mut s0, mut s1) = (0.0, 0.0);
            for (i, t) in self.plan.terms_of(v).iter().enumerate() {
                let id = var.first_term as usize + i;
                if st.seen[id] {
                    if let Shape::Singleton { x } = t.shape {
                        s0 += self.mu[id];
                        s1 += self.mu[id] * x;
                    }
                }
            }
            return if s0 > 0.0 { s1 / s0 } else { f64::NAN };
        }
        let grid = var.output.as_ref().expect("outputs have a spec").grid;
        if fo.defuzzifier == FlatDefuzzifier::Centroid {
            if let Some((s0, s1)) = self.closed_moments(st, k) {
                return s1 / s0;
            }
        }
        let n = grid.n as usize;
        let mut buf = std::mem::take(&mut st.buf);
        let aggregation = fo.aggregation.unwrap_or(SNorm::UnboundedSum);
        let support = st.skips_zeros[k].then_some(st.support.as_slice());
        let (lo, hi) = sample_all(&self.plan, &st.acts[k], aggregation, support, &mut buf[..n]);
        let y = &buf[..n];
        let xs = &st.xs[k];
        let compat = st.flat.compat;
        let value = match (fo.defuzzifier, compat) {
            (FlatDefuzzifier::Centroid, _) => {
                let (s0, s1) = moments(&y[lo..hi], &xs[lo..hi]);
                s1 / s0
            }
            (FlatDefuzzifier::Bisector, Compat::Fuzzylite8) => bisector8(y, xs),
            (FlatDefuzzifier::Bisector, Compat::Fuzzylite6) => bisector6(y, xs, grid.step()),
            // Outside `lo..hi` the samples are 0, and 0 is never a maximum here.
            (d, Compat::Fuzzylite8) => {
                let which = match d {
                    FlatDefuzzifier::SmallestOfMaximum => sets::Maximum::Smallest,
                    FlatDefuzzifier::LargestOfMaximum => sets::Maximum::Largest,
                    _ => sets::Maximum::Mean,
                };
                sets::of_maximum(which, &y[lo..hi], |i| xs[lo + i]).unwrap_or(f64::NAN)
            }
            (d, Compat::Fuzzylite6) => maximum6(d, y, xs, grid.step()),
        };
        st.buf = buf;
        value
    }
}

impl Engine {
    /// fuzzylite's `WeightedAverage` (`average`) or `WeightedSum` of output `k`: over its
    /// activated terms — one per term with its aggregated degree when the output aggregates,
    /// else each activation — `Σ w z` (divided by `Σ w`), `z` the term's value at degree `w`.
    fn weighted(&self, st: &FlatState, k: usize, kind: Weighted, average: bool) -> f64 {
        if st.acts[k].is_empty() {
            return f64::NAN;
        }
        let (mut sw, mut swz) = (0.0, 0.0);
        let mut add = |term: u32, w: f64| {
            sw += w;
            swz += w * self.term_value(term, w, kind);
        };
        if st.flat.outputs[k].aggregation.is_some() {
            let var = self.plan.var(self.plan.outputs[k]);
            let first = var.first_term as usize;
            for t in first..first + var.term_count as usize {
                if st.seen[t] {
                    add(t as u32, self.mu[t]);
                }
            }
        } else {
            for a in &st.acts[k] {
                add(a.term, a.degree);
            }
        }
        if average { swz / sw } else { swz }
    }

    /// The value `z` a weighted defuzzifier takes for `term` activated to degree `w`.
    fn term_value(&self, term: u32, w: f64, kind: Weighted) -> f64 {
        let t = &self.plan.terms[term as usize];
        if kind == Weighted::Tsukamoto {
            return t.shape.tsukamoto(w, t.height);
        }
        match &t.shape {
            Shape::Constant { value } => *value,
            Shape::Linear { coefficients } => {
                let inputs = &self.plan.inputs;
                let mut z: f64 =
                    coefficients.iter().zip(inputs).map(|(c, v)| c * self.values[*v as usize]).sum();
                if coefficients.len() > inputs.len() {
                    z += coefficients[coefficients.len() - 1];
                }
                z
            }
            Shape::Function { expr } => expr.eval(&|l| match l {
                Leaf::X => w,
                Leaf::Var(v) => self.values[v as usize],
                Leaf::Priority(_) => f64::NAN,
            }),
            // fuzzylite: any other term's membership at the degree.
            _ => t.membership(w),
        }
    }

    /// The centroid's sums in closed form (`sets::envelope_mixed`), where that is exact: `max`
    /// aggregation, `min` or `product` implications, degrees in `[0, 1]`, piecewise-linear terms,
    /// and a universe not so far from 0 that prefix sums would lose digits.
    fn closed_moments(&self, st: &FlatState, k: usize) -> Option<(f64, f64)> {
        let acts = &st.acts[k];
        if self.force_sampled
            || !st.closed[k]
            || st.flat.outputs[k].aggregation != Some(SNorm::Max)
            || acts.len() > MAX_MIXED
        {
            return None;
        }
        let v = self.plan.outputs[k];
        let var = self.plan.var(v);
        if var.min.abs().max(var.max.abs()) > 4.0 * (var.max - var.min) {
            return None;
        }
        let table = self.tables[v as usize].as_ref()?;
        let mut mixed = [sets::Activation { term: 0, degree: 0.0, clip: true }; MAX_MIXED];
        for (m, a) in mixed.iter_mut().zip(acts) {
            let clip = match a.implication {
                TNorm::Min => true,
                TNorm::Product => false,
                _ => return None,
            };
            if !(0.0..=1.0).contains(&a.degree) {
                return None;
            }
            *m = sets::Activation { term: a.term - var.first_term, degree: a.degree, clip };
        }
        Some(sets::envelope_mixed(table, &mixed[..acts.len()]))
    }
}

/// Samples an output's aggregated set into `out`; returns the index range outside which it is
/// 0. With `support` (per term, where its samples are not 0), zero samples of activations of
/// degree in `[0, 1]` are skipped (exact: see the module docs).
fn sample_all(
    plan: &Plan,
    acts: &[Act],
    aggregation: SNorm,
    support: Option<&[(u32, u32)]>,
    out: &mut [f64],
) -> (usize, usize) {
    out.fill(0.0);
    let n = out.len();
    let (mut lo, mut hi) = (n, 0);
    for a in acts {
        let samples = &plan.terms[a.term as usize].samples;
        let (s, e) = match support {
            Some(sup) if (0.0..=1.0).contains(&a.degree) => {
                let (s, e) = sup[a.term as usize];
                (s as usize, e as usize)
            }
            _ => (0, n),
        };
        if s >= e {
            continue;
        }
        lo = lo.min(s);
        hi = hi.max(e);
        let imp = a.implication;
        let d = a.degree;
        match (imp, aggregation) {
            // Comparisons rather than `f64::min`/`max` so the loops vectorize; samples and
            // degrees here are not nan (nan degrees are 0, samples of nan are 0).
            (TNorm::Min, SNorm::Max) => {
                for (o, &m) in out[s..e].iter_mut().zip(&samples[s..e]) {
                    let c = if m < d { m } else { d };
                    *o = if *o > c { *o } else { c };
                }
            }
            (TNorm::Product, SNorm::Max) => {
                for (o, &m) in out[s..e].iter_mut().zip(&samples[s..e]) {
                    let c = d * m;
                    *o = if *o > c { *o } else { c };
                }
            }
            _ => {
                for (o, &m) in out[s..e].iter_mut().zip(&samples[s..e]) {
                    *o = aggregation.apply(*o, imp.apply(d, m));
                }
            }
        }
    }
    if lo >= hi { (0, 0) } else { (lo, hi) }
}

/// `(Σ y_i, Σ x_i y_i)` with four independent sums (the serial sum is latency-bound).
fn moments(y: &[f64], x: &[f64]) -> (f64, f64) {
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    let (yc, xc) = (y.chunks_exact(4), x.chunks_exact(4));
    let (yr, xr) = (yc.remainder(), xc.remainder());
    for (yy, xx) in yc.zip(xc) {
        for j in 0..4 {
            a[j] += yy[j];
            b[j] += xx[j] * yy[j];
        }
    }
    for (yy, xx) in yr.iter().zip(xr) {
        a[0] += yy;
        b[0] += xx * yy;
    }
    ((a[0] + a[1]) + (a[2] + a[3]), (b[0] + b[1]) + (b[2] + b[3]))
}

/// pyfuzzylite 8: the sample(s) where the cumulative area is closest to half (mean of ties).
fn bisector8(y: &[f64], xs: &[f64]) -> f64 {
    let total: f64 = y.iter().filter(|m| !m.is_nan()).sum();
    let mut cum = 0.0;
    let mut best = f64::INFINITY;
    let (mut count, mut sum) = (0usize, 0.0);
    for (i, m) in y.iter().enumerate() {
        if !m.is_nan() {
            cum += m;
        }
        let d = (cum / total - 0.5).abs();
        if d < best {
            best = d;
            count = 1;
            sum = xs[i];
        } else if d == best {
            count += 1;
            sum += xs[i];
        }
    }
    if count == 0 { f64::NAN } else { sum / count as f64 }
}

/// fuzzylite 6: areas grown from both ends until they meet, then interpolated.
fn bisector6(y: &[f64], xs: &[f64], step: f64) -> f64 {
    let n = y.len();
    let (mut left, mut right) = (0usize, 0usize);
    let (mut la, mut ra) = (0.0, 0.0);
    let (mut xl, mut xr) = (xs[0] - step / 2.0, xs[n - 1] + step / 2.0);
    for _ in 0..n {
        if la < ra || is_eq(Compat::Fuzzylite6, la, ra) {
            xl = xs[left];
            la += y[left];
            left += 1;
        } else {
            xr = xs[n - 1 - right];
            ra += y[n - 1 - right];
            right += 1;
        }
    }
    (la * xr + ra * xl) / (la + ra)
}

/// fuzzylite 6's mean (middle of the first plateau), smallest and largest of maximum.
fn maximum6(d: FlatDefuzzifier, y: &[f64], points: &[f64], step: f64) -> f64 {
    let c = Compat::Fuzzylite6;
    let mut ymax = -1.0;
    let n = y.len();
    let (mut xs, mut xl) = (points[0] - step / 2.0, points[n - 1] + step / 2.0);
    match d {
        FlatDefuzzifier::SmallestOfMaximum => {
            for (i, &m) in y.iter().enumerate() {
                if is_gt(c, m, ymax) {
                    ymax = m;
                    xs = points[i];
                }
            }
            xs
        }
        FlatDefuzzifier::LargestOfMaximum => {
            for (i, &m) in y.iter().enumerate() {
                if m > ymax || is_eq(c, m, ymax) {
                    ymax = m;
                    xl = points[i];
                }
            }
            xl
        }
        _ => {
            let mut same_plateau = false;
            for (i, &m) in y.iter().enumerate() {
                let x = points[i];
                if is_gt(c, m, ymax) {
                    ymax = m;
                    xs = x;
                    xl = x;
                    same_plateau = true;
                } else if is_eq(c, m, ymax) && same_plateau {
                    xl = x;
                } else if is_lt(c, m, ymax) {
                    same_plateau = false;
                }
            }
            (xl + xs) / 2.0
        }
    }
}
