//! The engine: executes a [`Plan`] on crisp inputs (seed eq. 3.12–3.26).
//!
//! Per evaluation, in the order of seed §3.4: reset; read inputs (clamped into their universes;
//! NaN is an error) and fuzzify them; run the state program (sensors, adaptive priorities);
//! evaluate behaviors top-down — the root has DOA 1, each composite's ruleset gives its children
//! DOA sets that are combined across parents by eq. 3.24 and, in `extended` modulation, scaled by
//! S_p of eq. 3.25 (eq. 3.26); a behavior below its threshold, or given no DOA, is skipped; each
//! primitive's output sets are weighted by its DOA and summed across primitives (eq. 3.21); then
//! defuzzify (eq. 3.22). All buffers are allocated by [`Engine::new`]: evaluating allocates
//! nothing.

mod fast;
mod flat;
mod sets;

use fast::{Fast, FastRuleset};

use crate::math::Leaf;
use crate::operators::{Defuzzifier, Hedge, Modulation, RuleActivation, SNorm, TNorm};
use crate::plan::{BehaviorKind, Grid, Op, Plan, Purpose, Role, Step, Target, ValidPlan};
pub use sets::Active;

/// Why an evaluation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// Wrong number of inputs.
    Arity { expected: usize, found: usize },
    /// An input was NaN.
    NotANumber { input: String },
    /// A sensor or defuzzified value came out NaN or infinite.
    NotFinite { what: String },
}

impl std::fmt::Display for EvalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EvalError::Arity { expected, found } => write!(f, "expected {expected} inputs, found {found}"),
            EvalError::NotANumber { input } => write!(f, "input `{input}` is NaN"),
            EvalError::NotFinite { what } => write!(f, "`{what}` is not a finite number"),
        }
    }
}

impl std::error::Error for EvalError {}

/// What a non-fuzzy behavior sees: the crisp state of this evaluation.
pub struct State<'a> {
    plan: &'a Plan,
    values: &'a [f64],
    priorities: &'a [f64],
}

impl State<'_> {
    /// The crisp value of a state variable (input or sensor) by name.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.plan
            .variables
            .iter()
            .position(|v| v.name == name && v.role != Role::Output)
            .map(|i| self.values[i])
    }

    /// The adaptive priority of a behavior by name (NaN if it has none).
    pub fn priority(&self, name: &str) -> Option<f64> {
        self.plan.behavior_named(name).map(|b| self.priorities[b as usize])
    }

    /// Values of every plan variable, by plan variable id (outputs are 0).
    pub fn values(&self) -> &[f64] {
        self.values
    }
}

/// A non-fuzzy behavior (a crisp table, a learned policy): it writes one crisp value per target
/// of the behavior it replaces — a motor command per output of a primitive, a DOA per child of a
/// composite. Each value enters the hierarchy as a singleton (seed §3.2, §6.4).
pub trait Policy: Send {
    fn act(&mut self, state: &State<'_>, out: &mut [f64]);
}

/// Accumulated contributions to one summed quantity (an output variable or a child's DOA).
#[derive(Clone, Debug, Default)]
struct Acc {
    /// `Σ w Σ_i β(u_i)` and `Σ w Σ_i u_i β(u_i)` over contributions of weight `w`.
    s0: f64,
    s1: f64,
    /// `Σ Σ_i u_i β(u_i)` unweighted (the denominator of S_p, eq. 3.25).
    m1: f64,
    /// Weighted-average defuzzifier: `Σ w A` and `Σ w A c`.
    w0: f64,
    w1: f64,
    /// `Σ w β(u_i)`, when the defuzzifier needs the whole set.
    samples: Vec<f64>,
}

impl Acc {
    fn reset(&mut self) {
        (self.s0, self.s1, self.m1, self.w0, self.w1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        self.samples.fill(0.0);
    }

    /// Adds one slot's set moments `(s0, s1)` at `weight`; a child's DOA set also counts
    /// unweighted toward S_p (eq. 3.25).
    fn add_moments(&mut self, weight: f64, (s0, s1): sets::Moments, child: bool) {
        self.s0 += weight * s0;
        self.s1 += weight * s1;
        if child {
            self.m1 += s1;
        }
    }
}

/// The accumulator a target sums into: an output variable's or a child behavior's DOA set.
fn acc_of<'a>(var_acc: &'a mut [Acc], child_acc: &'a mut [Acc], target: Target) -> &'a mut Acc {
    match target {
        Target::Output { var } => &mut var_acc[var as usize],
        Target::Child { behavior } => &mut child_acc[behavior as usize],
    }
}

/// One recorded evaluation (`Engine::eval_traced`).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Per ruleset, the activation of each rule (after weight); empty when not evaluated.
    pub activations: Vec<Vec<f64>>,
    /// Per motor output (plan order): the summed fuzzy set at each grid point.
    pub output_sets: Vec<Vec<(f64, f64)>>,
}

/// Executes one plan. Not `Sync`: give each thread its own engine (they are cheap to clone).
pub struct Engine {
    plan: ValidPlan,
    values: Vec<f64>,
    mu: Vec<f64>,
    /// Every membership of this evaluation lies in `[0, 1]`: zero clauses may skip rules.
    unit_memberships: bool,
    stack: Vec<f64>,
    /// Per-term activation of the ruleset being evaluated, indexed `slot * width + local term`.
    act: Vec<f64>,
    width: usize,
    /// Active terms of the current slot.
    active: Vec<Active>,
    /// Every (slot, activation) of the current ruleset, for non-shareable aggregations.
    pairs: Vec<(u32, Active)>,
    /// Accumulators per variable (outputs) and per behavior (child DOAs).
    var_acc: Vec<Acc>,
    child_acc: Vec<Acc>,
    doa: Vec<f64>,
    raw_doa: Vec<f64>,
    priorities: Vec<f64>,
    outputs: Vec<f64>,
    set_buf: Vec<f64>,
    /// Per ruleset, its rules in engine form.
    fast: Vec<FastRuleset>,
    /// Per variable: the merged piecewise-linear forms of its terms (outputs only).
    tables: Vec<Option<sets::LinearTable>>,
    /// Per variable: its grid's points (outputs only; empty otherwise).
    points: Vec<Vec<f64>>,
    crisp: Vec<f64>,
    policies: Vec<Option<Box<dyn Policy>>>,
    force_sampled: bool,
    /// Off only in [`Engine::without_shortcuts`]: the slot moments without the active-term list.
    shortcuts: bool,
    trace: Option<Trace>,
    /// Flat plans (imported FLL/FCL engines): their own state and evaluation (`flat.rs`).
    flat: Option<Box<flat::FlatState>>,
    /// Per variable: a Tsukamoto output (weighted, every term monotonic: `Plan::tsukamoto_output`).
    tsukamoto: Vec<bool>,
    /// Per term: its corners as a trapezoid and its height, when its shape is one
    /// ([`Shape::as_trapezoid`](crate::membership::Shape::as_trapezoid)): fuzzified without dispatch.
    corners: Vec<Option<([f64; 4], f64)>>,
}

fn needs_samples(d: Defuzzifier) -> bool {
    matches!(
        d,
        Defuzzifier::Bisector
            | Defuzzifier::MeanOfMaximum
            | Defuzzifier::SmallestOfMaximum
            | Defuzzifier::LargestOfMaximum
    )
}

impl Clone for Engine {
    /// A fresh engine on the same plan (attached policies are not cloned).
    fn clone(&self) -> Self {
        let mut e = Engine::new(self.plan.clone());
        e.force_sampled = self.force_sampled;
        e
    }
}

impl Engine {
    /// An engine for a validated plan ([`Plan::validated`], [`Plan::from_json`]).
    /// The same engine without its shortcuts — zero clauses, the packed rule loop
    /// ([`Engine::fire_plain`]), the clause form of antecedents, slot moments without the list of
    /// active terms — to test that they change no bit.
    #[cfg(test)]
    fn without_shortcuts(plan: ValidPlan) -> Engine {
        let mut e = Engine::new(plan);
        e.shortcuts = false;
        let width = e.width;
        e.fast = e.plan.rulesets.iter().map(|rs| FastRuleset::new(rs, &e.plan, width, false)).collect();
        e
    }

    pub fn new(plan: ValidPlan) -> Engine {
        let width = plan.variables.iter().map(|v| v.term_count as usize).max().unwrap_or(0);
        let slots = plan.rulesets.iter().map(|r| r.slot_vars.len()).max().unwrap_or(0).max(1);
        let depth = plan.rulesets.iter().map(|r| r.stack_depth as usize).max().unwrap_or(0).max(1);
        let max_n = plan
            .variables
            .iter()
            .filter_map(|v| v.output.as_ref())
            .map(|o| o.grid.n as usize)
            .max()
            .unwrap_or(0);
        let acc_for = |v: &crate::plan::Variable| Acc {
            samples: match &v.output {
                Some(o) if needs_samples(o.defuzzifier) => vec![0.0; o.grid.n as usize],
                _ => Vec::new(),
            },
            ..Acc::default()
        };
        let var_acc: Vec<Acc> = plan.variables.iter().map(acc_for).collect();
        let child_acc: Vec<Acc> = plan
            .behaviors
            .iter()
            .map(|b| {
                // A child's DOA set lives on its parents' DOA variable.
                let doa = b.parents.first().and_then(|p| match plan.behaviors[*p as usize].kind {
                    BehaviorKind::Composite { doa, .. } => Some(doa),
                    BehaviorKind::Primitive => None,
                });
                doa.map(|d| acc_for(plan.var(d))).unwrap_or_default()
            })
            .collect();
        let max_consequents = plan
            .rulesets
            .iter()
            .map(|r| r.rules.iter().map(|x| x.consequents.len()).sum::<usize>())
            .max()
            .unwrap_or(0);
        let max_targets = plan.behaviors.iter().map(|b| b.targets.len()).max().unwrap_or(0);
        let n_b = plan.behaviors.len();
        Engine {
            values: vec![0.0; plan.variables.len()],
            mu: vec![0.0; plan.terms.len()],
            unit_memberships: true,
            stack: vec![0.0; depth],
            act: vec![0.0; slots * width.max(1)],
            width: width.max(1),
            active: Vec::with_capacity(width.max(1).max(max_consequents)),
            pairs: Vec::with_capacity(max_consequents),
            var_acc,
            child_acc,
            doa: vec![0.0; n_b],
            raw_doa: vec![0.0; n_b],
            priorities: vec![f64::NAN; n_b],
            outputs: vec![0.0; plan.outputs.len()],
            set_buf: vec![0.0; max_n],
            fast: plan.rulesets.iter().map(|rs| FastRuleset::new(rs, &plan, width.max(1), true)).collect(),
            tables: (0..plan.variables.len() as u32)
                .map(|v| {
                    plan.var(v).output.as_ref().and_then(|o| sets::LinearTable::new(plan.terms_of(v), o.grid))
                })
                .collect(),
            points: plan
                .variables
                .iter()
                .map(|v| v.output.as_ref().map_or(Vec::new(), |o| o.grid.points()))
                .collect(),
            crisp: vec![0.0; max_targets],
            policies: (0..n_b).map(|_| None).collect(),
            force_sampled: false,
            shortcuts: true,
            trace: None,
            flat: plan.flat.as_ref().map(|f| Box::new(flat::FlatState::new(&plan, f))),
            tsukamoto: (0..plan.variables.len() as u32).map(|v| plan.tsukamoto_output(v)).collect(),
            corners: plan.terms.iter().map(|t| t.shape.as_trapezoid().map(|c| (c, t.height))).collect(),
            plan,
        }
    }

    /// Forgets what one evaluation passes to the next (fuzzylite's `lock-previous`).
    pub fn reset(&mut self) {
        if let Some(f) = &mut self.flat {
            f.reset();
        }
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Always sample output sets instead of using closed forms (for testing the fast path).
    pub fn set_force_sampled(&mut self, on: bool) {
        self.force_sampled = on;
    }

    /// Replaces a behavior's fuzzy ruleset by a non-fuzzy policy.
    pub fn attach(&mut self, behavior: &str, policy: Box<dyn Policy>) -> Result<(), String> {
        let b = self
            .plan
            .behavior_named(behavior)
            .ok_or_else(|| format!("no behavior `{behavior}` in the plan"))?;
        self.policies[b as usize] = Some(policy);
        Ok(())
    }

    /// Motor outputs of the last evaluation, in `plan().outputs` order.
    pub fn outputs(&self) -> &[f64] {
        &self.outputs
    }

    /// Final DOA (α′, eq. 3.26) of every behavior of the last evaluation, plan order.
    pub fn doas(&self) -> &[f64] {
        &self.doa
    }

    /// Adaptive priority of every behavior (NaN where it has no priority ruleset).
    pub fn priorities(&self) -> &[f64] {
        &self.priorities
    }

    /// Crisp value of every plan variable in the last evaluation (outputs: their defuzzified value).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Evaluates and records rule activations and output sets (allocates; for `--trace`).
    pub fn eval_traced(&mut self, inputs: &[f64]) -> Result<Trace, EvalError> {
        if self.flat.is_some() {
            self.trace = Some(Trace {
                activations: vec![Vec::new(); self.plan.rulesets.len()],
                output_sets: Vec::new(),
            });
            let result = self.eval(inputs);
            let trace = self.trace.take().unwrap_or_default();
            return result.map(|_| trace);
        }
        let saved = self.force_sampled;
        self.force_sampled = true;
        let mut trace =
            Trace { activations: vec![Vec::new(); self.plan.rulesets.len()], output_sets: Vec::new() };
        let sample_all: Vec<Vec<f64>> = self
            .plan
            .variables
            .iter()
            .map(|v| v.output.as_ref().map_or(Vec::new(), |o| vec![0.0; o.grid.n as usize]))
            .collect();
        let kept: Vec<Vec<f64>> = self
            .var_acc
            .iter_mut()
            .zip(sample_all)
            .map(|(a, s)| std::mem::replace(&mut a.samples, s))
            .collect();
        self.trace = Some(std::mem::take(&mut trace));
        let result = self.eval(inputs);
        let mut trace = self.trace.take().unwrap_or_default();
        for &o in &self.plan.outputs {
            let spec = self.plan.var(o).output.as_ref().expect("outputs have a spec");
            let acc = &self.var_acc[o as usize];
            trace
                .output_sets
                .push(acc.samples.iter().enumerate().map(|(i, m)| (spec.grid.point(i), *m)).collect());
        }
        for (a, s) in self.var_acc.iter_mut().zip(kept) {
            a.samples = s;
        }
        // The recorded sets come from sampling; the results reported are those of a plain
        // evaluation (closed forms may differ from sampling in the last bit).
        self.force_sampled = saved;
        result.and_then(|_| self.eval(inputs)).map(|_| trace)
    }

    /// Evaluates a batch: `rows` holds `plan().inputs.len()` values per row, row after row;
    /// each row's motor outputs (`plan().outputs.len()` values, `plan().outputs` order) are
    /// written to the same row of `out`. Rows run in order through one engine (fuzzylite's
    /// `lock-previous` carries from row to row, as with [`Engine::eval`]), allocating nothing.
    /// Stops at the first row that fails, with its index; an `out` of the wrong length is an
    /// arity error at row 0. After it, [`Engine::outputs`] and the others describe the last row.
    pub fn eval_batch(&mut self, rows: &[f64], out: &mut [f64]) -> Result<(), (usize, EvalError)> {
        let (width, outs) = (self.plan.inputs.len(), self.plan.outputs.len());
        let n = rows.len().checked_div(width).unwrap_or_else(|| out.len().checked_div(outs).unwrap_or(0));
        if n * width != rows.len() {
            return Err((n, EvalError::Arity { expected: width, found: rows.len() - n * width }));
        }
        if out.len() != n * outs {
            return Err((0, EvalError::Arity { expected: n * outs, found: out.len() }));
        }
        for k in 0..n {
            self.eval(&rows[k * width..(k + 1) * width]).map_err(|e| (k, e))?;
            out[k * outs..(k + 1) * outs].copy_from_slice(&self.outputs);
        }
        Ok(())
    }

    /// Evaluates the plan on `inputs` (in `plan().inputs` order).
    pub fn eval(&mut self, inputs: &[f64]) -> Result<(), EvalError> {
        if inputs.len() != self.plan.inputs.len() {
            return Err(EvalError::Arity { expected: self.plan.inputs.len(), found: inputs.len() });
        }
        if self.flat.is_some() {
            return self.eval_flat(inputs);
        }
        self.unit_memberships = true;
        for (k, &x) in inputs.iter().enumerate() {
            let v = self.plan.inputs[k];
            let var = self.plan.var(v);
            if x.is_nan() {
                return Err(EvalError::NotANumber { input: var.name.clone() });
            }
            self.values[v as usize] = x.clamp(var.min, var.max);
            self.fuzzify(v);
        }
        self.priorities.fill(f64::NAN);
        for s in 0..self.plan.steps.len() {
            match &self.plan.steps[s] {
                Step::Sensor { var, expr } => {
                    let (values, priorities) = (&self.values, &self.priorities);
                    let x = expr.eval(&|l| match l {
                        Leaf::Var(v) => values[v as usize],
                        Leaf::Priority(b) => priorities[b as usize],
                        Leaf::X => f64::NAN,
                    });
                    let v = self.plan.var(*var);
                    if !x.is_finite() {
                        return Err(EvalError::NotFinite { what: v.name.clone() });
                    }
                    self.values[*var as usize] = x.clamp(v.min, v.max);
                    self.fuzzify(*var);
                }
                &Step::Priority { behavior, ruleset } => {
                    let var = self.plan.rulesets[ruleset as usize].slot_vars[0];
                    self.var_acc[var as usize].reset();
                    self.run_ruleset(ruleset, 1.0);
                    let p = self.defuzzify_var(var)?;
                    self.priorities[behavior as usize] = p;
                }
            }
        }
        self.hierarchy()
    }

    fn fuzzify(&mut self, v: u32) {
        let var = self.plan.var(v);
        let x = self.values[v as usize];
        let first = var.first_term as usize;
        let terms = self.plan.terms_of(v);
        let corners = &self.corners[first..first + terms.len()];
        let mut unit = true;
        for (k, (m, t)) in self.mu[first..first + terms.len()].iter_mut().zip(terms).enumerate() {
            *m = match corners[k] {
                Some((c, height)) => height * crate::membership::trapezoid(c, x),
                None => t.membership(x),
            };
            unit &= (0.0..=1.0).contains(m);
        }
        self.unit_memberships &= unit;
    }

    fn hierarchy(&mut self) -> Result<(), EvalError> {
        for &o in &self.plan.outputs {
            self.var_acc[o as usize].reset();
        }
        for a in &mut self.child_acc {
            a.reset();
        }
        self.doa.fill(0.0);
        self.raw_doa.fill(0.0);
        let extended = self.plan.modulation == Modulation::Extended;
        for b in 0..self.plan.behaviors.len() {
            let beh = &self.plan.behaviors[b];
            if b == 0 {
                self.doa[0] = 1.0;
                self.raw_doa[0] = 1.0;
            } else if !beh.parents.is_empty() {
                // Eq. 3.24: α_p = CoS of Σ_c α_c B_c→p; eq. 3.25/3.26: α′_p = α_p S_p.
                let doa_var = match self.plan.behaviors[beh.parents[0] as usize].kind {
                    BehaviorKind::Composite { doa, .. } => doa,
                    BehaviorKind::Primitive => unreachable!("parents are composites"),
                };
                let acc = &self.child_acc[b];
                let spec = self.plan.var(doa_var).output.as_ref().expect("DOA variables are outputs");
                let alpha = if acc.s0 > 0.0 || acc.w0 > 0.0 || acc.samples.iter().any(|s| *s > 0.0) {
                    defuzzify(spec.defuzzifier, spec.grid, acc, spec.default)
                } else {
                    0.0
                };
                let scale = if !extended {
                    1.0
                } else if acc.m1 != 0.0 {
                    acc.s1 / acc.m1
                } else {
                    0.0
                };
                let v = alpha * scale;
                if !v.is_finite() {
                    return Err(EvalError::NotFinite { what: format!("DOA of {}", beh.name) });
                }
                self.raw_doa[b] = alpha;
                self.doa[b] = v;
            }
            let beh = &self.plan.behaviors[b];
            let weight = self.doa[b];
            if !beh.runs_at(weight) {
                continue;
            }
            if self.policies[b].is_some() {
                self.run_policy(b, weight);
            } else {
                self.run_ruleset(beh.ruleset, weight);
            }
        }
        for k in 0..self.plan.outputs.len() {
            let o = self.plan.outputs[k];
            let v = self.defuzzify_var(o)?;
            self.values[o as usize] = v;
            self.outputs[k] = v;
        }
        Ok(())
    }

    fn defuzzify_var(&self, var: u32) -> Result<f64, EvalError> {
        let v = self.plan.var(var);
        let spec = v.output.as_ref().expect("outputs have a spec");
        let value = defuzzify(spec.defuzzifier, spec.grid, &self.var_acc[var as usize], spec.default);
        if value.is_finite() {
            Ok(value.clamp(v.min, v.max))
        } else {
            Err(EvalError::NotFinite { what: v.name.clone() })
        }
    }

    /// Evaluates a ruleset and adds its output sets, weighted by `weight`, to its targets.
    fn run_ruleset(&mut self, r: u32, weight: f64) {
        let rs = &self.plan.rulesets[r as usize];
        let ops = rs.operators;
        let slots = rs.slot_vars.len();
        let width = self.width;
        self.act[..slots * width].fill(0.0);
        self.pairs.clear();
        let general = ops.aggregation != SNorm::Max
            && !(ops.aggregation == SNorm::UnboundedSum && ops.implication == TNorm::Product);
        let fast = &self.fast[r as usize];
        if let Some(t) = &mut self.trace {
            t.activations[r as usize] = vec![0.0; rs.rules.len()];
        }
        let highest = ops.activation == RuleActivation::Highest;
        let plain = !highest && !general && self.trace.is_none() && !fast.plain.is_empty();
        let (purpose, owner) = (rs.purpose, rs.behavior as usize);
        if plain {
            self.fire_plain(r);
        } else {
            self.fire_general(r, general);
        }
        for slot in 0..slots {
            let var = self.plan.rulesets[r as usize].slot_vars[slot];
            let target = match purpose {
                Purpose::Priority => Target::Output { var },
                Purpose::Behavior => self.plan.behaviors[owner].targets[slot],
            };
            self.slot_set(r, slot, var, target, weight, general);
        }
    }

    /// Fires every rule of ruleset `r` into the activation cells, the common case packed:
    /// no trace, no consequent hedges, and an aggregation whose scaled sets are shared (max,
    /// or sums under Larsen's product). Contributions land in the same order as in
    /// [`Engine::fire_general`], so results are the same to the bit.
    fn fire_plain(&mut self, r: u32) {
        let rs = &self.plan.rulesets[r as usize];
        let ops = rs.operators;
        let fast = &self.fast[r as usize];
        let clauses = self.unit_memberships;
        let max = ops.aggregation == SNorm::Max;
        let (mu, act) = (&self.mu, &mut self.act);
        for p in &fast.plain {
            if p.guard != u32::MAX {
                let g = mu[p.guard as usize];
                if g.is_nan() || g <= 0.0 {
                    continue; // the group's guard is zero
                }
            } else if clauses && fast.provably_zero(p.rule as usize, mu) {
                continue; // the activation is exactly zero
            }
            // `FastRuleset::degree`'s three cheapest forms inline (measured for `Or2`: through
            // `degree`, ca_gs took 11,451 instructions per evaluation against 11,230).
            let value = match p.fast {
                Fast::One(t) => mu[t as usize],
                Fast::And2(a, b) => ops.conjunction.apply(mu[a as usize], mu[b as usize]),
                Fast::Or2(a, b) => ops.disjunction.apply(mu[a as usize], mu[b as usize]),
                _ => fast.degree(rs, p.rule as usize, mu, &mut self.stack),
            };
            let a = p.weight * value;
            let (from, to) = (p.cells.0 as usize, p.cells.1 as usize);
            if p.hedged {
                // A hedged consequent may assign though the rule did not fire (`is not T`).
                for (&cell, &(h0, h1)) in fast.plain_cells[from..to].iter().zip(&fast.hedge_ranges[from..to])
                {
                    let d =
                        fast.plain_hedges[h0 as usize..h1 as usize].iter().rev().fold(a, |d, h| h.apply(d));
                    if d <= 0.0 {
                        continue;
                    }
                    let cell = &mut act[cell as usize];
                    *cell = if max { cell.max(d) } else { *cell + d };
                }
                continue;
            }
            if a <= 0.0 {
                continue; // a rule that did not fire adds nothing (NaN goes on, as in the general loop)
            }
            for &cell in &fast.plain_cells[from..to] {
                let cell = &mut act[cell as usize];
                *cell = if max { cell.max(a) } else { *cell + a };
            }
        }
    }

    /// Fires the rules of ruleset `r` in every other case: traced, `activation = highest`,
    /// consequent hedges, or aggregations that keep every activation (into `pairs`).
    fn fire_general(&mut self, r: u32, general: bool) {
        let rs = &self.plan.rulesets[r as usize];
        let ops = rs.operators;
        let fast = &self.fast[r as usize];
        let activation =
            |k: usize, mu: &[f64], stack: &mut Vec<f64>| fast.rules[k].weight * fast.degree(rs, k, mu, stack);
        // `activation = highest`: only the rule of highest activation above 0 fires (ties: the
        // earliest rule), found first with its activation; otherwise every rule whose guard holds.
        let highest = ops.activation == RuleActivation::Highest;
        let mut winner: Option<(usize, f64)> = None;
        if highest {
            for k in 0..fast.rules.len() {
                let a = activation(k, &self.mu, &mut self.stack);
                if let Some(t) = &mut self.trace {
                    t.activations[r as usize][k] = a; // every rule's degree, as fuzzylite traces
                }
                if a > 0.0 && winner.is_none_or(|(_, b)| a > b) {
                    winner = Some((k, a));
                }
            }
        }
        let clauses = self.unit_memberships && self.trace.is_none();
        let every: &[u32] = if highest { &[] } else { &fast.order };
        let fired =
            winner.map(|(k, a)| (k, Some(a))).into_iter().chain(every.iter().map(|&k| (k as usize, None)));
        for (k, known) in fired {
            let rule = &fast.rules[k];
            let a = match known {
                Some(a) => a,
                None => {
                    if let Some(g) = rule.group {
                        if self.mu[g as usize].is_nan() || self.mu[g as usize] <= 0.0 {
                            continue; // the group's guard is zero
                        }
                    }
                    if clauses && fast.provably_zero(k, &self.mu) {
                        continue; // the activation is exactly zero
                    }
                    let a = activation(k, &self.mu, &mut self.stack);
                    if let Some(t) = &mut self.trace {
                        t.activations[r as usize][k] = a;
                    }
                    a
                }
            };
            if a <= 0.0 && !rule.hedged {
                continue; // hedges aside, a rule that did not fire adds nothing
            }
            for (i, &(cell, slot, term)) in rule.cells.iter().enumerate() {
                let mut d = a;
                if rule.hedged {
                    for h in rs.rules[k].consequents[i].hedges.iter().rev() {
                        d = h.apply(d);
                    }
                }
                if d <= 0.0 {
                    continue;
                }
                if general {
                    // Other s-norms do not distribute over scaled sets: keep every activation.
                    self.pairs.push((slot, Active { term, degree: d }));
                    continue;
                }
                // Rules sharing a term share one scaled set: exact for max aggregation (any
                // t-norm implication is monotone) and for sums under Larsen's product.
                let cell = &mut self.act[cell as usize];
                *cell = if ops.aggregation == SNorm::Max { cell.max(d) } else { *cell + d };
            }
        }
    }

    /// Adds one slot's output set to its target.
    fn slot_set(&mut self, r: u32, slot: usize, var: u32, target: Target, weight: f64, general: bool) {
        let v = self.plan.var(var);
        let spec = v.output.as_ref().expect("slot variables are outputs");
        let grid = spec.grid;
        let first = v.first_term;
        let ops = self.plan.rulesets[r as usize].operators;
        // The common case without the list of active terms: Larsen implication, max
        // aggregation, centroid-like defuzzification (the same arithmetic as `closed_form`).
        if self.shortcuts
            && !general
            && !self.force_sampled
            && !spec.defuzzifier.is_weighted()
            && ops.implication == TNorm::Product
            && ops.aggregation == SNorm::Max
        {
            let acc = acc_of(&mut self.var_acc, &mut self.child_acc, target);
            let degrees = &self.act[slot * self.width..slot * self.width + v.term_count as usize];
            let table = self.tables[var as usize].as_ref();
            if acc.samples.is_empty() && degrees.len() <= 64 {
                let (mut mask, mut count, mut only) = (0u64, 0, 0);
                for (t, &d) in degrees.iter().enumerate() {
                    if d > 0.0 {
                        (mask, count, only) = (mask | 1 << t, count + 1, t);
                    }
                }
                let moments = match (count, table) {
                    (0, _) => return,
                    (1, _) => {
                        let (m, d) = (self.plan.terms[first as usize + only].moments, degrees[only]);
                        Some((0.0 + d * m.0, 0.0 + d * m.1))
                    }
                    (k, Some(table)) if k <= sets::MAX_ENVELOPE => {
                        Some(sets::envelope_masked(table, degrees, mask))
                    }
                    _ => None,
                };
                if let Some(m) = moments {
                    acc.add_moments(weight, m, matches!(target, Target::Child { .. }));
                    return;
                }
            }
        }
        self.active.clear();
        if general {
            self.active.extend(self.pairs.iter().filter(|(s, _)| *s as usize == slot).map(|(_, a)| *a));
        } else {
            for local in 0..v.term_count as usize {
                let d = self.act[slot * self.width + local];
                if d > 0.0 {
                    self.active.push(Active { term: first + local as u32, degree: d });
                }
            }
        }
        if self.active.is_empty() {
            return;
        }
        let acc = acc_of(&mut self.var_acc, &mut self.child_acc, target);
        let is_child = matches!(target, Target::Child { .. });
        if spec.defuzzifier.is_weighted() {
            let tsukamoto = self.tsukamoto[var as usize];
            for a in &self.active {
                let t = &self.plan.terms[a.term as usize];
                // A constant (Takagi-Sugeno) term's value, a Tsukamoto term's inverse at its
                // activation; any other term's sampled centroid.
                let centroid = match &t.shape {
                    // (an infinite inverse, a sigmoid's at its height, is the universe's bound)
                    _ if tsukamoto => {
                        let z = t.shape.tsukamoto(a.degree.min(t.height), t.height);
                        if z.is_finite() {
                            z
                        } else if z.is_nan() {
                            continue;
                        } else {
                            z.clamp(v.min, v.max)
                        }
                    }
                    crate::membership::Shape::Constant { value } => *value,
                    crate::membership::Shape::Function { expr } if t.shape.is_takagi_sugeno() => {
                        let values = &self.values;
                        expr.eval(&|l| match l {
                            crate::math::Leaf::Var(v) => values[v as usize],
                            crate::math::Leaf::X => a.degree,
                            crate::math::Leaf::Priority(_) => f64::NAN,
                        })
                    }
                    _ if t.moments.0 > 0.0 => t.moments.1 / t.moments.0,
                    _ => 0.0,
                };
                acc.w0 += weight * a.degree;
                acc.w1 += weight * a.degree * centroid;
            }
        }
        let need_samples = !acc.samples.is_empty();
        let closed = if need_samples || self.force_sampled || general {
            None
        } else {
            let table = self.tables[var as usize].as_ref();
            let degrees = &self.act[slot * self.width..slot * self.width + v.term_count as usize];
            sets::closed_form(
                &self.plan.terms,
                table,
                degrees,
                &self.active,
                ops.implication,
                ops.aggregation,
            )
        };
        let (s0, s1) = match closed {
            Some(m) => m,
            None => {
                let buf = &mut self.set_buf[..grid.n as usize];
                sets::sample(&self.plan.terms, &self.active, ops.implication, ops.aggregation, buf);
                if need_samples {
                    for (s, b) in acc.samples.iter_mut().zip(buf.iter()) {
                        *s += weight * b;
                    }
                }
                sets::moments_of(buf, &self.points[var as usize])
            }
        };
        acc.add_moments(weight, (s0, s1), is_child);
    }

    fn run_policy(&mut self, b: usize, weight: f64) {
        let n = self.plan.behaviors[b].targets.len();
        if let Some(mut policy) = self.policies[b].take() {
            let state = State { plan: &self.plan, values: &self.values, priorities: &self.priorities };
            policy.act(&state, &mut self.crisp[..n]);
            self.policies[b] = Some(policy);
        }
        let doa_var = match self.plan.behaviors[b].kind {
            BehaviorKind::Composite { doa, .. } => Some(doa),
            BehaviorKind::Primitive => None,
        };
        for slot in 0..n {
            let target = self.plan.behaviors[b].targets[slot];
            let var = match target {
                Target::Output { var } => var,
                Target::Child { .. } => doa_var.expect("composites have a DOA variable"),
            };
            let v = self.plan.var(var);
            let y = self.crisp[slot];
            if !y.is_finite() {
                continue;
            }
            let y = y.clamp(v.min, v.max);
            let grid = v.output.as_ref().expect("outputs have a spec").grid;
            let acc = acc_of(&mut self.var_acc, &mut self.child_acc, target);
            // A singleton of mass 1 at y (`weight * 1.0` is `weight`, bit for bit).
            acc.add_moments(weight, (1.0, y), matches!(target, Target::Child { .. }));
            acc.w0 += weight;
            acc.w1 += weight * y;
            if !acc.samples.is_empty() {
                acc.samples[grid.nearest(y)] += weight;
            }
        }
    }
}

/// Evaluates a postfix antecedent on memberships `mu`.
fn eval_program(program: &[Op], mu: &[f64], stack: &mut [f64], and: TNorm, or: SNorm) -> f64 {
    let mut top = 0;
    for op in program {
        match *op {
            Op::Term { term } => {
                stack[top] = mu[term as usize];
                top += 1;
            }
            Op::Hedge { hedge } => {
                stack[top - 1] =
                    if hedge == Hedge::Not { 1.0 - stack[top - 1] } else { hedge.apply(stack[top - 1]) };
            }
            Op::And => {
                top -= 1;
                stack[top - 1] = and.apply(stack[top - 1], stack[top]);
            }
            Op::Or => {
                top -= 1;
                stack[top - 1] = or.apply(stack[top - 1], stack[top]);
            }
        }
    }
    if top == 0 { 0.0 } else { stack[0] }
}

/// A crisp value from accumulated contributions; `default` when nothing contributed.
fn defuzzify(d: Defuzzifier, grid: Grid, acc: &Acc, default: f64) -> f64 {
    match d {
        Defuzzifier::CenterOfSums | Defuzzifier::Centroid => {
            if acc.s0 > 0.0 {
                acc.s1 / acc.s0
            } else {
                default
            }
        }
        Defuzzifier::WeightedAverage => {
            if acc.w0 > 0.0 {
                acc.w1 / acc.w0
            } else {
                default
            }
        }
        Defuzzifier::WeightedSum => {
            if acc.w0 > 0.0 {
                acc.w1
            } else {
                default
            }
        }
        Defuzzifier::Bisector => {
            // fuzzylite: grow areas from both ends until they meet.
            let s = &acc.samples;
            let (mut left, mut right) = (0usize, s.len());
            let (mut la, mut ra) = (0.0, 0.0);
            while left < right {
                if la <= ra {
                    la += s[left];
                    left += 1;
                } else {
                    right -= 1;
                    ra += s[right];
                }
            }
            if la + ra <= 0.0 {
                return default;
            }
            let (xl, xr) = (grid.point(left.saturating_sub(1)), grid.point(right.min(s.len() - 1)));
            (la * xr + ra * xl) / (la + ra)
        }
        Defuzzifier::MeanOfMaximum | Defuzzifier::SmallestOfMaximum | Defuzzifier::LargestOfMaximum => {
            let which = match d {
                Defuzzifier::SmallestOfMaximum => sets::Maximum::Smallest,
                Defuzzifier::LargestOfMaximum => sets::Maximum::Largest,
                _ => sets::Maximum::Mean,
            };
            sets::of_maximum(which, &acc.samples, |i| grid.point(i)).unwrap_or(default)
        }
    }
}

#[cfg(test)]
mod tests;
