//! The flat evaluation plan: one hierarchy, compiled for the engine.
//!
//! A [`Plan`] is a versioned serde document of dense arrays indexed by small integer ids:
//! variables, terms, rulesets, behaviors (in top-down evaluation order, seed §3.4) and the state
//! program (sensors and priorities in dependency order). Output terms are pre-sampled on their
//! variable's defuzzification grid (exact: the discrete defuzzifiers only ever read those
//! samples) and carry their piecewise-linear form where they have one. Operator choices are
//! resolved (ruleset → behavior → hierarchy → default). Spans live in a side table. No AST or
//! model type appears in it; it is the only serialisable stage output.
//!
//! A plan of an engine imported from FLL or FCL (`crate::interop`) carries a [`Flat`] section:
//! the engine then runs fuzzylite's semantics (rule blocks in order, outputs aggregated per
//! variable, chaining, `nan` defaults) instead of the hierarchy loop; such plans are format
//! [`FLAT_FORMAT_VERSION`], which an fzb without the section refuses to read.

// Items are `pub(crate)` unless they are part of the library's API.
#![warn(unreachable_pub)]

mod compile;
mod flat;
mod listing;
mod valid;

pub use compile::{DEFAULT_RESOLUTION, Overrides, compile, compile_named, compile_with};
pub use flat::{
    Activation, Block, Comparator, Compat, Flat, FlatDefuzzifier, FlatInput, FlatOutput, Weighted,
};
pub use listing::listing;
pub(crate) use listing::{num as listing_num, shape as listing_shape};
pub use valid::ValidPlan;

use serde::{Deserialize, Serialize};

use crate::math::MathExpr;
use crate::membership::Shape;
use crate::operators::{Defuzzifier, Hedge, Modulation, RuleActivation, SNorm, TNorm};

/// Bumped whenever the meaning or shape of a plan changes.
pub const FORMAT_VERSION: u32 = 1;

/// The format of plans with a [`Flat`] section (imported FLL/FCL engines): format 1 plus that
/// section, so that an fzb which would ignore it refuses the plan instead.
pub const FLAT_FORMAT_VERSION: u32 = 2;

/// The format of hierarchy plans where some ruleset fires only its strongest rule
/// (`activation = highest`): format 1 plus that setting, so that an fzb which would fire every
/// rule refuses the plan instead.
pub const HIGHEST_FORMAT_VERSION: u32 = 3;

/// The format of plans with Takagi-Sugeno or Tsukamoto outputs: flat plans with a weighted
/// defuzzifier (`constant`/`linear` terms, functions of the engine's variables), and hierarchy
/// plans with `constant` terms (formats 2 and 3 plus those), so that an fzb which cannot run them
/// refuses the plan instead.
pub const WEIGHTED_FORMAT_VERSION: u32 = 4;

/// Every plan format this fzb reads.
pub const READABLE_FORMATS: [u32; 4] =
    [FORMAT_VERSION, FLAT_FORMAT_VERSION, HIGHEST_FORMAT_VERSION, WEIGHTED_FORMAT_VERSION];

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub format_version: u32,
    /// The hierarchy's name.
    pub hierarchy: String,
    pub modulation: Modulation,
    pub variables: Vec<Variable>,
    pub terms: Vec<Term>,
    /// Crisp inputs, in the order `Engine::eval` takes them (variable ids).
    pub inputs: Vec<u32>,
    /// Motor outputs, in the order the engine reports them (variable ids).
    pub outputs: Vec<u32>,
    /// Sensors and priorities, each after everything it reads.
    pub steps: Vec<Step>,
    /// Behaviors in evaluation order: parents before children; `behaviors[0]` is the root.
    pub behaviors: Vec<Behavior>,
    pub rulesets: Vec<Ruleset>,
    pub spans: SpanTable,
    /// fuzzylite semantics for an imported engine; `None` for hierarchies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flat: Option<Flat>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    Input,
    Sensor,
    Output,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    pub name: String,
    pub role: Role,
    pub min: f64,
    pub max: f64,
    /// Its terms are `terms[first_term .. first_term + term_count]`.
    pub first_term: u32,
    pub term_count: u32,
    /// Outputs only: where the defuzzifier samples, and how.
    pub output: Option<OutputSpec>,
}

/// How an output variable (motor command, DOA or priority) becomes crisp.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputSpec {
    pub defuzzifier: Defuzzifier,
    pub grid: Grid,
    /// The value when nothing fired (0 clamped into the universe).
    pub default: f64,
}

/// `n` sample points over `[min, max]`, each the correctly rounded value of its exact position
/// wherever the bounds allow (see [`Grid::point`]): `35/50` is `0.7`, where `35 * 0.02` is
/// `0.7000000000000001`, so a breakpoint written at a grid point is met exactly. Center-of-sums
/// samples both ends of the universe (seed eq. 3.22); the other defuzzifiers use fuzzylite's
/// midpoints.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    pub min: f64,
    pub max: f64,
    pub n: u32,
    pub kind: GridKind,
}

/// Where a [`Grid`]'s points lie.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridKind {
    /// `min + i (max − min) / (n − 1)`: both ends (`n >= 2`).
    Ends,
    /// `min + (i + ½) (max − min) / n`: the midpoints of `n` equal cells.
    Midpoints,
    /// `min + i (max − min) / n`: the left ends of `n` equal cells (jFuzzyLogic).
    Left,
}

impl Grid {
    /// Point `i`, as the weighted mean `((c − j) min + j max) / c` of the bounds (`c` cells, `j`
    /// the point's position in cells: `i`, or `i + ½` counted in half cells): the numerator is
    /// exact whenever the bounds are short binary fractions (integers, halves, …), and then the
    /// point is one correctly rounded division — the exact value whenever that is representable,
    /// and the value a literal of it parses to. (`min + i (max − min)/c` rounds twice: over
    /// `[-1, 1]` with 51 points it puts point 20 at `-0.19999999999999996`, not `-0.2`.) The
    /// first and last points of `Ends` are the bounds themselves.
    pub fn point(&self, i: usize) -> f64 {
        let n = self.n as usize;
        let (j, c) = match self.kind {
            GridKind::Ends if i == 0 => return self.min,
            GridKind::Ends if i + 1 == n => return self.max,
            GridKind::Ends => (i, n - 1),
            GridKind::Midpoints => (2 * i + 1, 2 * n),
            GridKind::Left => (i, n),
        };
        let (j, c) = (j as f64, c as f64);
        let x = ((c - j) * self.min + j * self.max) / c;
        if x.is_finite() { x } else { self.min + (j * (self.max - self.min)) / c }
    }

    /// All points, in order.
    pub fn points(&self) -> Vec<f64> {
        (0..self.n as usize).map(|i| self.point(i)).collect()
    }

    /// The distance between neighbouring points (rounded).
    pub fn step(&self) -> f64 {
        let cells = if self.kind == GridKind::Ends { self.n - 1 } else { self.n };
        (self.max - self.min) / cells as f64
    }

    /// Index of the sample point nearest to `x`.
    pub fn nearest(&self, x: f64) -> usize {
        let first = self.point(0);
        (((x - first) / self.step()).round().max(0.0) as usize).min(self.n as usize - 1)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Term {
    pub name: String,
    pub var: u32,
    pub shape: Shape,
    pub height: f64,
    /// Output terms: the height-scaled membership at every grid point.
    pub samples: Vec<f64>,
    /// Output terms: the height-scaled continuous piecewise-linear form over the universe.
    pub linear: Option<Vec<(f64, f64)>>,
    /// Output terms: `Σ μ(u_i)` and `Σ u_i μ(u_i)` over the grid.
    pub moments: (f64, f64),
}

impl Term {
    /// Height-scaled membership of a crisp value.
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        self.height * self.shape.eval(x)
    }

    /// A term of variable `var` on universe `[min, max]`; output terms (`grid` given) are
    /// sampled on the grid, with their moments and, when `linear`, their piecewise-linear form.
    pub fn new(
        name: String,
        var: u32,
        shape: Shape,
        height: f64,
        universe: (f64, f64),
        grid: Option<Grid>,
        linear: bool,
    ) -> Term {
        let (samples, linear, moments) = match grid {
            Some(g) => {
                let points = g.points();
                let samples: Vec<f64> = points.iter().map(|&u| height * shape.eval(u)).collect();
                let m0 = samples.iter().sum();
                let m1 = samples.iter().zip(&points).map(|(s, u)| u * s).sum();
                let linear = linear
                    .then(|| shape.piecewise_linear(universe.0, universe.1))
                    .flatten()
                    .map(|pts| pts.into_iter().map(|(x, y)| (x, y * height)).collect());
                (samples, linear, (m0, m1))
            }
            None => (Vec::new(), None, (0.0, 0.0)),
        };
        Term { name, var, shape, height, samples, linear, moments }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "step", rename_all = "snake_case")]
pub enum Step {
    /// `values[var] = expr` (leaves: plan variable ids and plan behavior ids), clamped.
    Sensor { var: u32, expr: MathExpr },
    /// `priorities[behavior] = defuzzified ruleset`.
    Priority { behavior: u32, ruleset: u32 },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BehaviorKind {
    Primitive,
    Composite {
        /// The level it runs at.
        level: String,
        /// The DOA variable its consequents use.
        doa: u32,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Behavior {
    pub name: String,
    pub kind: BehaviorKind,
    /// Its fuzzy ruleset. (A non-fuzzy policy attached to the engine replaces it.)
    pub ruleset: u32,
    /// Motor outputs (primitives) or children (composites) — the ruleset's target slots.
    pub targets: Vec<Target>,
    pub threshold: f64,
    /// Its priority ruleset, if it has one.
    pub priority: Option<u32>,
    pub parents: Vec<u32>,
}

impl Behavior {
    /// Whether the engine runs it at final DOA `doa`: given one, and not below its threshold
    /// (seed §3.4). A NaN DOA never runs (the engine rejects non-finite DOAs before this test).
    pub fn runs_at(&self, doa: f64) -> bool {
        doa > 0.0 && doa >= self.threshold
    }

    /// The abstraction level it runs at (a composite's; none for a primitive).
    pub fn level(&self) -> Option<&str> {
        match &self.kind {
            BehaviorKind::Composite { level, .. } => Some(level),
            BehaviorKind::Primitive => None,
        }
    }

    /// The behaviors it weights (a composite's children, in ruleset order; none for a primitive).
    pub fn children(&self) -> Vec<u32> {
        self.targets
            .iter()
            .filter_map(|t| match t {
                Target::Child { behavior } => Some(*behavior),
                Target::Output { .. } => None,
            })
            .collect()
    }
}

/// What a ruleset assigns: slot `i` of a ruleset is `targets[i]` of its owner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "target", rename_all = "snake_case")]
pub enum Target {
    /// An output variable (motor command or priority).
    Output { var: u32 },
    /// A child behavior's DOA.
    Child { behavior: u32 },
}

/// Operator choices after inheritance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Operators {
    pub conjunction: TNorm,
    pub disjunction: SNorm,
    pub implication: TNorm,
    pub aggregation: SNorm,
    /// Which rules fire (absent in format-1 plans: all; `highest` makes a plan format 3).
    #[serde(default)]
    pub activation: RuleActivation,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ruleset {
    /// The behavior it belongs to.
    pub behavior: u32,
    pub purpose: Purpose,
    pub operators: Operators,
    /// The variable of each target slot's terms (output var, DOA var or priority var).
    pub slot_vars: Vec<u32>,
    pub rules: Vec<Rule>,
    /// Deepest stack the antecedent programs need.
    pub stack_depth: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Purpose {
    /// Motor outputs of a primitive, or the DOAs a composite gives its children.
    Behavior,
    /// A behavior's adaptive priority (one slot).
    Priority,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// The antecedent in postfix.
    pub program: Vec<Op>,
    pub weight: f64,
    pub consequents: Vec<Consequent>,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum Op {
    /// Push the membership of a state term.
    Term {
        term: u32,
    },
    /// Apply a hedge to the top of the stack (`not` is the hedge `not`).
    Hedge {
        hedge: Hedge,
    },
    And,
    Or,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Consequent {
    /// Index into the ruleset's slots.
    pub slot: u32,
    /// Global term id (a term of `slot_vars[slot]`).
    pub term: u32,
    pub hedges: Vec<Hedge>,
}

/// Where plan items came from: `file:line:column` per item.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SpanTable {
    pub variables: Vec<String>,
    pub behaviors: Vec<String>,
    /// Per ruleset, per rule.
    pub rules: Vec<Vec<String>>,
}

impl Plan {
    /// A plan with nothing in it yet, for compilers to fill.
    pub fn empty(format_version: u32, hierarchy: String, modulation: Modulation) -> Plan {
        Plan {
            format_version,
            hierarchy,
            modulation,
            variables: Vec::new(),
            terms: Vec::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            steps: Vec::new(),
            behaviors: Vec::new(),
            rulesets: Vec::new(),
            spans: SpanTable::default(),
            flat: None,
        }
    }

    /// Whether variable `var` is an output of a flat plan with a weighted defuzzifier (a
    /// Takagi-Sugeno or Tsukamoto output: its terms are not sampled and its range may be a point).
    pub fn weighted_output(&self, var: u32) -> bool {
        let Some(flat) = &self.flat else { return false };
        let k = self.outputs.iter().position(|v| *v == var);
        k.and_then(|k| flat.outputs.get(k)).is_some_and(|o| o.defuzzifier.weighted().is_some())
    }

    /// Whether variable `var` of a hierarchy plan is a Tsukamoto output: defuzzified by
    /// `weighted_average` or `weighted_sum`, with terms that are all monotonic, so each
    /// activated term stands for its inverse at its activation (docs/language.md).
    pub fn tsukamoto_output(&self, var: u32) -> bool {
        let Some(v) = self.variables.get(var as usize) else { return false };
        let weighted = v.output.as_ref().is_some_and(|o| o.defuzzifier.is_weighted());
        // (`get`: a plan read from a file is asked before its indices are checked)
        let end = (v.first_term as usize).saturating_add(v.term_count as usize);
        let Some(terms) = self.terms.get(v.first_term as usize..end) else { return false };
        self.flat.is_none() && weighted && !terms.is_empty() && terms.iter().all(|t| t.shape.is_monotonic())
    }

    /// The format the plan's contents need: flat, with a `highest` ruleset, or the first.
    pub fn needed_format(&self) -> u32 {
        if let Some(flat) = &self.flat {
            if flat.outputs.iter().any(|o| o.defuzzifier.weighted().is_some()) {
                WEIGHTED_FORMAT_VERSION
            } else {
                FLAT_FORMAT_VERSION
            }
        } else if self.terms.iter().any(|t| matches!(t.shape, Shape::Constant { .. }))
            || self.variables.iter().enumerate().any(|(i, v)| {
                v.output.as_ref().is_some_and(|o| o.defuzzifier == Defuzzifier::WeightedSum)
                    || self.tsukamoto_output(i as u32)
            })
        {
            WEIGHTED_FORMAT_VERSION
        } else if self.rulesets.iter().any(|r| r.operators.activation == RuleActivation::Highest) {
            HIGHEST_FORMAT_VERSION
        } else {
            FORMAT_VERSION
        }
    }

    /// Checks every index and size a plan read from a file could get wrong, so the engine can
    /// trust it. Compiled plans always pass.
    pub fn validate(&self) -> Result<(), String> {
        if self.format_version != self.needed_format() {
            return Err(if READABLE_FORMATS.contains(&self.format_version) {
                format!(
                    "the plan is corrupt: format {} does not match its contents (format {})",
                    self.format_version,
                    self.needed_format()
                )
            } else {
                format!("plan format {} (this fzb reads {READABLE_FORMATS:?})", self.format_version)
            });
        }
        let (nv, nt, nb, nr) =
            (self.variables.len(), self.terms.len(), self.behaviors.len(), self.rulesets.len());
        let bad = |what: &str| Err(format!("the plan is corrupt: {what}"));
        let var_ok = |v: u32| (v as usize) < nv;
        let mut next_term = 0u32;
        for (i, v) in self.variables.iter().enumerate() {
            if v.first_term != next_term
                || v.first_term as u64 + v.term_count as u64 > nt as u64
                || (v.term_count == 0 && (self.flat.is_none() || v.role != Role::Input))
            {
                return bad(&format!("terms of variable {i}"));
            }
            next_term += v.term_count;
            // A weighted output reads no grid: fuzzylite lets its range be one point.
            let empty = v.min > v.max || (v.min == v.max && !self.weighted_output(i as u32));
            if empty || v.min.is_nan() || !v.min.is_finite() || !v.max.is_finite() {
                return bad(&format!("universe of variable {i}"));
            }
            if let Some(o) = &v.output {
                if o.grid.n < 2 || o.grid.min != v.min || o.grid.max != v.max {
                    return bad(&format!("grid of variable {i}"));
                }
                if self.terms_of(i as u32).iter().any(|t| t.samples.len() != o.grid.n as usize) {
                    return bad(&format!("samples of variable {i}"));
                }
            } else if v.role == Role::Output {
                return bad(&format!("output variable {i} has no output spec"));
            }
        }
        if next_term as usize != nt
            || self.terms.iter().enumerate().any(|(i, t)| {
                !var_ok(t.var) || {
                    let v = &self.variables[t.var as usize];
                    i < v.first_term as usize || i >= v.first_term as usize + v.term_count as usize
                }
            })
        {
            return bad("term table");
        }
        if self.inputs.iter().any(|v| !var_ok(*v) || self.variables[*v as usize].role != Role::Input)
            || self.outputs.iter().any(|v| !var_ok(*v) || self.variables[*v as usize].output.is_none())
        {
            return bad("inputs or outputs");
        }
        if self.behaviors.is_empty() {
            return bad("no behaviors");
        }
        for (i, b) in self.behaviors.iter().enumerate() {
            if b.ruleset as usize >= nr
                || b.priority.is_some_and(|p| p as usize >= nr)
                || b.parents.iter().any(|p| *p as usize >= i)
            {
                return bad(&format!("behavior {i}"));
            }
            for t in &b.targets {
                let ok = match *t {
                    Target::Output { var } => var_ok(var) && self.variables[var as usize].output.is_some(),
                    Target::Child { behavior } => (behavior as usize) < nb && behavior as usize > i,
                };
                if !ok {
                    return bad(&format!("targets of behavior {i}"));
                }
            }
            if let BehaviorKind::Composite { doa, .. } = b.kind {
                if !var_ok(doa) || self.variables[doa as usize].output.is_none() {
                    return bad(&format!("DOA variable of behavior {i}"));
                }
            }
        }
        for (i, r) in self.rulesets.iter().enumerate() {
            let owner = self
                .behaviors
                .get(r.behavior as usize)
                .ok_or(format!("the plan is corrupt: owner of ruleset {i}"))?;
            let slots = match r.purpose {
                Purpose::Priority => 1,
                Purpose::Behavior => owner.targets.len(),
            };
            if r.slot_vars.len() != slots
                || r.slot_vars.iter().any(|v| !var_ok(*v) || self.variables[*v as usize].output.is_none())
            {
                return bad(&format!("slots of ruleset {i}"));
            }
            for rule in &r.rules {
                let mut depth: i64 = 0;
                let mut deepest = 0;
                for op in &rule.program {
                    match op {
                        Op::Term { term } => {
                            // Flat engines read output terms (fuzzylite's chaining).
                            let ok = (*term as usize) < nt
                                && (self.flat.is_some()
                                    || self.variables[self.terms[*term as usize].var as usize]
                                        .output
                                        .is_none());
                            if !ok {
                                return bad(&format!("antecedent term in ruleset {i}"));
                            }
                            depth += 1;
                            deepest = deepest.max(depth);
                        }
                        Op::Hedge { .. } if depth < 1 => return bad(&format!("antecedent in ruleset {i}")),
                        Op::Hedge { .. } => {}
                        Op::And | Op::Or => {
                            if depth < 2 {
                                return bad(&format!("antecedent in ruleset {i}"));
                            }
                            depth -= 1;
                        }
                    }
                }
                if depth != 1 || deepest > r.stack_depth as i64 {
                    return bad(&format!("antecedent in ruleset {i}"));
                }
                for c in &rule.consequents {
                    let Some(&var) = r.slot_vars.get(c.slot as usize) else {
                        return bad(&format!("consequent slot in ruleset {i}"));
                    };
                    let v = &self.variables[var as usize];
                    if c.term < v.first_term || c.term >= v.first_term + v.term_count {
                        return bad(&format!("consequent term in ruleset {i}"));
                    }
                }
            }
        }
        for s in &self.steps {
            let ok = match s {
                Step::Sensor { var, expr } => {
                    let mut leaves = Vec::new();
                    expr.leaves(&mut leaves);
                    var_ok(*var)
                        && self.variables[*var as usize].role == Role::Sensor
                        && leaves.iter().all(|l| match l {
                            crate::math::Leaf::Var(v) => var_ok(*v),
                            crate::math::Leaf::Priority(b) => (*b as usize) < nb,
                            crate::math::Leaf::X => false,
                        })
                }
                Step::Priority { behavior, ruleset } => {
                    (*behavior as usize) < nb
                        && (*ruleset as usize) < nr
                        && self.rulesets[*ruleset as usize].purpose == Purpose::Priority
                }
            };
            if !ok {
                return bad("state program");
            }
        }
        if self.spans.rules.len() != nr
            || self.spans.behaviors.len() != nb
            || self.spans.variables.len() != nv
        {
            return bad("span table");
        }
        if self.spans.rules.iter().zip(&self.rulesets).any(|(s, r)| s.len() != r.rules.len()) {
            return bad("span table");
        }
        if let Some(flat) = &self.flat {
            flat.validate(self).map_err(|what| format!("the plan is corrupt: {what}"))?;
        }
        valid::numbers(self).map_err(|what| format!("the plan is corrupt: {what}"))
    }

    pub fn var(&self, id: u32) -> &Variable {
        &self.variables[id as usize]
    }

    pub fn terms_of(&self, var: u32) -> &[Term] {
        let v = self.var(var);
        &self.terms[v.first_term as usize..(v.first_term + v.term_count) as usize]
    }

    pub fn behavior_named(&self, name: &str) -> Option<u32> {
        self.behaviors.iter().position(|b| b.name == name).map(|i| i as u32)
    }

    pub fn input_named(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| self.var(*v).name == name)
    }
}
