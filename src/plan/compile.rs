//! Compiling one hierarchy of a checked model into a [`Plan`].
//!
//! Picks what the hierarchy needs (its behaviors top-down, the rulesets at the chosen levels,
//! priority rulesets, the state they read, the sensors and priorities that state depends on),
//! renumbers it densely, resolves operators, flattens antecedents to postfix and samples output
//! terms. The checked model guarantees everything referenced exists, so compiling cannot fail.
//!
//! The model is closed: what GE and RL change about a hierarchy (the level a composite runs at,
//! a level's whole state computed) they ask of the compiler through [`Overrides`].

use std::collections::HashMap;

use super::*;
use crate::check::model::{self, BehaviorId, Model, OperatorSettings, VarId, VarKind};
use crate::math::Leaf;
use crate::source::{SourceMap, Span};

pub use crate::check::model::DEFAULT_RESOLUTION;

const DEFAULTS: OperatorSettings = OperatorSettings::DEFAULT;

/// Compiles the hierarchy called `name`, or the first one when `name` is `None`.
pub fn compile_named(model: &Model, sources: &SourceMap, name: Option<&str>) -> Result<Plan, String> {
    let names: Vec<&str> = model.hierarchies().iter().map(|h| h.name.as_str()).collect();
    let h = match name {
        Some(n) => model.hierarchy_named(n).ok_or_else(|| match names.is_empty() {
            true => format!("no hierarchy `{n}`: the file declares none"),
            false => format!("no hierarchy `{n}`; the file declares {}", names.join(", ")),
        })?,
        None => model.hierarchies().first().ok_or("the file declares no hierarchy")?,
    };
    Ok(compile(model, sources, h))
}

/// What a caller changes about one hierarchy when compiling it, instead of editing the checked
/// model: GE runs a composite at the level it evolves; RL at the level it learns, with that
/// level's whole state in the plan.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// Composites that run at another level than the hierarchy says: (composite, level name).
    pub levels: Vec<(BehaviorId, String)>,
    /// Composites whose running level's every state variable is computed, also those its rules
    /// do not read (a plan holds only the state its rules read): as if the ruleset had one more
    /// rule of weight 0 per variable, reading it (its first term) and assigning the first child's
    /// DOA its first term, so the ruleset's output is unchanged.
    pub expose_level_state: Vec<BehaviorId>,
}

struct Compiler<'m> {
    model: &'m Model,
    sources: &'m SourceMap,
    h: &'m model::Hierarchy,
    /// Every composite of the hierarchy: the level it runs at and that level's rules.
    levels: HashMap<BehaviorId, (&'m str, Option<&'m model::Ruleset>)>,
    var_ids: HashMap<VarId, u32>,
    behavior_ids: HashMap<BehaviorId, u32>,
    plan: Plan,
    /// Effective operator settings of every output variable's contributing rulesets.
    output_settings: HashMap<u32, OperatorSettings>,
    /// Per-behavior copies of priority variables: (plan id, model variable).
    copies: Vec<(u32, VarId)>,
}

/// Compiles one hierarchy of `model`.
pub fn compile(model: &Model, sources: &SourceMap, h: &model::Hierarchy) -> Plan {
    compile_with(model, sources, h, &Overrides::default())
}

/// The level rules of composite `b` with one weight-0 rule per state variable of the level
/// (see [`Overrides::expose_level_state`]).
fn exposed(model: &Model, b: BehaviorId, level: &str) -> Option<model::Ruleset> {
    let beh = model.behavior(b);
    let model::BehaviorKind::Composite { children, doa, .. } = &beh.kind else { return None };
    let level = beh.level(level)?;
    let span = level.span;
    let mut rs = level.rules.clone().unwrap_or(model::Ruleset {
        rules: Vec::new(),
        operators: OperatorSettings::default(),
        span,
    });
    rs.rules.extend(level.reads.iter().map(|v| model::Rule {
        antecedent: model::Antecedent::Is { var: *v, hedges: Vec::new(), term: model::TermId(0), span },
        consequents: vec![model::Consequent {
            target: model::Target::Child(children[0]),
            var: *doa,
            hedges: Vec::new(),
            term: model::TermId(0),
            span,
        }],
        weight: 0.0,
        span,
    }));
    Some(rs)
}

/// Compiles one hierarchy of `model`, changed as `overrides` say.
pub fn compile_with(model: &Model, sources: &SourceMap, h: &model::Hierarchy, overrides: &Overrides) -> Plan {
    let level_of = |b: BehaviorId| {
        overrides.levels.iter().find(|(x, _)| *x == b).map(|(_, l)| l.as_str()).or_else(|| h.level_of(b))
    };
    let exposed: Vec<(BehaviorId, model::Ruleset)> = overrides
        .expose_level_state
        .iter()
        .filter_map(|b| Some((*b, exposed(model, *b, level_of(*b)?)?)))
        .collect();
    let mut levels = HashMap::new();
    for b in &h.order {
        let beh = model.behavior(*b);
        if let model::BehaviorKind::Composite { .. } = beh.kind {
            let name = level_of(*b);
            let rules = match exposed.iter().find(|(x, _)| x == b) {
                Some((_, rs)) => Some(rs),
                None => name.and_then(|l| beh.level(l)).and_then(|l| l.rules.as_ref()),
            };
            levels.insert(*b, (name.unwrap_or_default(), rules));
        }
    }
    let mut c = Compiler {
        model,
        sources,
        h,
        levels,
        var_ids: HashMap::new(),
        behavior_ids: HashMap::new(),
        plan: Plan::empty(FORMAT_VERSION, h.name.clone(), h.modulation),
        output_settings: HashMap::new(),
        copies: Vec::new(),
    };
    c.run();
    c.plan.format_version = c.plan.needed_format();
    c.plan
}

impl<'m> Compiler<'m> {
    /// The level composite `b` runs at (empty for a behavior outside the hierarchy).
    fn level_name(&self, b: BehaviorId) -> &'m str {
        self.levels.get(&b).map_or("", |(l, _)| l)
    }

    /// The rules of the level composite `b` runs at, if it has rules there.
    fn level_rules(&self, b: BehaviorId) -> Option<&'m model::Ruleset> {
        self.levels.get(&b).and_then(|(_, rs)| *rs)
    }

    fn loc(&self, span: Span) -> String {
        let f = self.sources.get(span.file);
        let (line, col) = f.line_col(span.start as usize);
        format!("{}:{line}:{col}", f.name)
    }

    fn run(&mut self) {
        // 1. Behaviors: the hierarchy top-down, then any behavior whose priority a sensor reads.
        let mut order: Vec<BehaviorId> = self.h.order.clone();
        let needed_priorities = self.priority_closure(&order);
        for b in needed_priorities {
            if !order.contains(&b) {
                order.push(b);
            }
        }
        for (i, b) in order.iter().enumerate() {
            self.behavior_ids.insert(*b, i as u32);
        }
        // 2. Variables, in model order: everything any included ruleset or sensor touches.
        let needed = self.needed_variables(&order);
        for (i, v) in self.model.variables().iter().enumerate() {
            let id = VarId(i as u32);
            if needed.contains(&id) {
                let plan_id = self.plan.variables.len() as u32;
                self.var_ids.insert(id, plan_id);
                let role = match v.kind {
                    VarKind::Input => Role::Input,
                    VarKind::Sensor(_) => Role::Sensor,
                    VarKind::Output => Role::Output,
                };
                self.push_variable(v, v.name.clone(), role);
                if role == Role::Input {
                    self.plan.inputs.push(plan_id);
                }
            }
        }
        // 3. Behaviors and their rulesets.
        for (i, b) in order.iter().enumerate() {
            self.behavior(*b, i < self.h.order.len());
        }
        // 4. Output specs (now that the contributing rulesets are known) and terms.
        for i in 0..self.plan.variables.len() {
            self.finish_variable(i as u32);
        }
        // 5. Motor outputs: every output a primitive of the hierarchy produces, in variable order.
        let mut outputs: Vec<u32> = Vec::new();
        for b in &self.h.order {
            if let model::BehaviorKind::Primitive { outputs: outs, .. } = &self.model.behavior(*b).kind {
                outputs.extend(outs.iter().map(|v| self.var_ids[v]));
            }
        }
        outputs.sort();
        outputs.dedup();
        self.plan.outputs = outputs;
        // 6. The state program.
        self.steps(&order);
    }

    /// Behaviors whose priorities the included state depends on, transitively.
    fn priority_closure(&self, order: &[BehaviorId]) -> Vec<BehaviorId> {
        let mut out: Vec<BehaviorId> = Vec::new();
        let mut vars: Vec<VarId> = Vec::new();
        for b in order {
            for rs in self.rulesets_of(*b, true) {
                for r in &rs.rules {
                    r.antecedent.reads(&mut vars);
                }
            }
        }
        let mut i = 0;
        let mut seen_vars: Vec<VarId> = Vec::new();
        while i < vars.len() {
            let v = vars[i];
            i += 1;
            if seen_vars.contains(&v) {
                continue;
            }
            seen_vars.push(v);
            if let VarKind::Sensor(expr) = &self.model.var(v).kind {
                let mut leaves = Vec::new();
                expr.leaves(&mut leaves);
                for l in leaves {
                    match l {
                        Leaf::Var(x) => vars.push(VarId(x)),
                        Leaf::Priority(b) => {
                            let b = BehaviorId(b);
                            if !out.contains(&b) {
                                out.push(b);
                                if let Some(p) = &self.model.behavior(b).priority {
                                    for r in &p.rules.rules {
                                        r.antecedent.reads(&mut vars);
                                    }
                                }
                            }
                        }
                        Leaf::X => {}
                    }
                }
            }
        }
        out
    }

    /// The rulesets of a behavior: its main one (primitives; composites at their level, when
    /// `main`) and its priority ruleset.
    fn rulesets_of(&self, b: BehaviorId, main: bool) -> Vec<&model::Ruleset> {
        let beh = self.model.behavior(b);
        let mut out = Vec::new();
        if main {
            match &beh.kind {
                model::BehaviorKind::Primitive { rules, .. } => out.push(rules),
                model::BehaviorKind::Composite { .. } => out.extend(self.level_rules(b)),
            }
        }
        if let Some(p) = &beh.priority {
            out.push(&p.rules);
        }
        out
    }

    fn needed_variables(&self, order: &[BehaviorId]) -> Vec<VarId> {
        let mut vars: Vec<VarId> = Vec::new();
        for (i, b) in order.iter().enumerate() {
            let in_hierarchy = i < self.h.order.len();
            let beh = self.model.behavior(*b);
            if in_hierarchy {
                // The main ruleset's consequent variables; priority variables get a copy per
                // behavior (see `priority_variable`).
                for rs in self.rulesets_of(*b, true).into_iter().take(1) {
                    for r in &rs.rules {
                        vars.extend(r.consequents.iter().map(|c| c.var));
                    }
                }
            }
            for rs in self.rulesets_of(*b, in_hierarchy) {
                for r in &rs.rules {
                    r.antecedent.reads(&mut vars);
                }
            }
            if in_hierarchy {
                match &beh.kind {
                    model::BehaviorKind::Primitive { outputs, .. } => vars.extend(outputs),
                    model::BehaviorKind::Composite { doa, .. } => vars.push(*doa),
                }
            }
        }
        // An output's Takagi-Sugeno functions read inputs.
        let outputs: Vec<VarId> = vars.clone();
        for v in outputs {
            for t in &self.model.var(v).terms {
                if let (Shape::Function { expr }, true) = (&t.shape, t.shape.is_takagi_sugeno()) {
                    let mut leaves = Vec::new();
                    expr.leaves(&mut leaves);
                    vars.extend(leaves.into_iter().filter_map(|l| match l {
                        Leaf::Var(x) => Some(VarId(x)),
                        _ => None,
                    }));
                }
            }
        }
        // Sensors read what they read.
        let mut i = 0;
        while i < vars.len() {
            if let VarKind::Sensor(expr) = &self.model.var(vars[i]).kind {
                let mut leaves = Vec::new();
                expr.leaves(&mut leaves);
                vars.extend(leaves.into_iter().filter_map(|l| match l {
                    Leaf::Var(x) => Some(VarId(x)),
                    _ => None,
                }));
            }
            i += 1;
        }
        vars.sort();
        vars.dedup();
        vars
    }

    fn behavior(&mut self, b: BehaviorId, in_hierarchy: bool) {
        let beh = self.model.behavior(b);
        let plan_id = self.behavior_ids[&b];
        let parents: Vec<u32> = self
            .h
            .order
            .iter()
            .filter(|p| self.model.behavior(**p).children().contains(&b))
            .map(|p| self.behavior_ids[p])
            .collect();
        let (kind, targets): (BehaviorKind, Vec<Target>) = match &beh.kind {
            model::BehaviorKind::Primitive { outputs, .. } => (
                BehaviorKind::Primitive,
                outputs.iter().map(|v| Target::Output { var: self.var_ids[v] }).collect(),
            ),
            model::BehaviorKind::Composite { children, doa, .. } => {
                let level = self.level_name(b).to_string();
                let targets = children
                    .iter()
                    .filter_map(|c| self.behavior_ids.get(c))
                    .map(|c| Target::Child { behavior: *c })
                    .collect();
                let doa = self.var_ids[doa];
                (BehaviorKind::Composite { level, doa }, targets)
            }
        };
        let outer = beh.operators.or(self.h.operators).or(DEFAULTS);
        let main: Option<&model::Ruleset> = match &beh.kind {
            _ if !in_hierarchy => None,
            model::BehaviorKind::Primitive { rules, .. } => Some(rules),
            model::BehaviorKind::Composite { .. } => self.level_rules(b),
        };
        let doa_var = match &kind {
            BehaviorKind::Composite { doa, .. } => *doa,
            BehaviorKind::Primitive => u32::MAX,
        };
        let slot_vars: Vec<u32> = targets
            .iter()
            .map(|t| match *t {
                Target::Output { var } => var,
                Target::Child { .. } => doa_var,
            })
            .collect();
        let empty = model::Ruleset { rules: vec![], operators: OperatorSettings::default(), span: beh.span };
        let ruleset =
            self.ruleset(main.unwrap_or(&empty), plan_id, Purpose::Behavior, &targets, slot_vars, outer);
        let priority = beh.priority.as_ref().map(|p| {
            let var = self.priority_variable(p.var, &beh.name);
            self.ruleset(&p.rules, plan_id, Purpose::Priority, &[Target::Output { var }], vec![var], outer)
        });
        self.plan.spans.behaviors.push(self.loc(beh.span));
        self.plan.behaviors.push(Behavior {
            name: beh.name.clone(),
            kind,
            ruleset,
            targets,
            threshold: beh.threshold.unwrap_or(self.h.threshold),
            priority,
            parents,
        });
    }

    /// A behavior's priority is defuzzified on its own, with its own ruleset's operators: each
    /// priority ruleset gets its own copy of the priority variable, `priority@behavior`.
    fn priority_variable(&mut self, model_var: VarId, behavior: &str) -> u32 {
        let v = self.model.var(model_var);
        let id = self.push_variable(v, format!("{}@{behavior}", v.name), Role::Output);
        self.copies.push((id, model_var));
        id
    }

    /// Appends a plan variable for a model variable (terms and output spec come later).
    fn push_variable(&mut self, v: &model::Variable, name: String, role: Role) -> u32 {
        let id = self.plan.variables.len() as u32;
        self.plan.variables.push(Variable {
            name,
            role,
            min: v.min,
            max: v.max,
            first_term: 0,
            term_count: v.terms.len() as u32,
            output: None,
        });
        self.plan.spans.variables.push(self.loc(v.span));
        id
    }

    fn ruleset(
        &mut self,
        rs: &model::Ruleset,
        behavior: u32,
        purpose: Purpose,
        targets: &[Target],
        slot_vars: Vec<u32>,
        outer: OperatorSettings,
    ) -> u32 {
        let settings = rs.operators.or(outer);
        for v in &slot_vars {
            self.output_settings.entry(*v).or_insert(settings);
        }
        let mut rules = Vec::new();
        let mut spans = Vec::new();
        let mut depth = 0;
        for r in &rs.rules {
            let mut program = Vec::new();
            let mut d = (0, 0);
            self.flatten(&r.antecedent, &mut program, &mut d);
            depth = depth.max(d.1);
            let consequents = r
                .consequents
                .iter()
                .map(|c| {
                    let slot = match (purpose, c.target) {
                        (Purpose::Priority, _) => 0,
                        (_, model::Target::Output(v)) => {
                            let target = Target::Output { var: self.var_ids[&v] };
                            targets.iter().position(|t| *t == target).unwrap_or(0) as u32
                        }
                        (_, model::Target::Child(b)) => {
                            let target = Target::Child { behavior: self.behavior_ids[&b] };
                            targets.iter().position(|t| *t == target).unwrap_or(0) as u32
                        }
                    };
                    let var = match purpose {
                        Purpose::Priority => slot_vars[0],
                        Purpose::Behavior => self.var_ids[&c.var],
                    };
                    Consequent { slot, term: self.global_term(var, c.term.0), hedges: c.hedges.clone() }
                })
                .collect();
            rules.push(Rule { program, weight: r.weight, consequents });
            spans.push(self.loc(r.span));
        }
        let id = self.plan.rulesets.len() as u32;
        self.plan.rulesets.push(Ruleset {
            behavior,
            purpose,
            operators: Operators {
                conjunction: settings.conjunction.unwrap_or(TNorm::Min),
                disjunction: settings.disjunction.unwrap_or(SNorm::Max),
                implication: settings.implication.unwrap_or(TNorm::Product),
                aggregation: settings.aggregation.unwrap_or(SNorm::Max),
                activation: settings.activation.unwrap_or_default(),
            },
            slot_vars,
            rules,
            stack_depth: depth,
        });
        self.plan.spans.rules.push(spans);
        id
    }

    /// Global term ids are assigned per variable in plan variable order: computed on demand.
    fn global_term(&self, var: u32, local: u32) -> u32 {
        let before: u32 = self.plan.variables[..var as usize].iter().map(|v| v.term_count).sum();
        before + local
    }

    /// Postfix; `depth` = (current, deepest) stack height.
    fn flatten(&self, a: &model::Antecedent, out: &mut Vec<Op>, depth: &mut (u32, u32)) {
        match a {
            model::Antecedent::Is { var, hedges, term, .. } => {
                let v = self.var_ids[var];
                out.push(Op::Term { term: self.global_term(v, term.0) });
                depth.0 += 1;
                depth.1 = depth.1.max(depth.0);
                // `very not X` = very(not(X)): apply the innermost (rightmost) hedge first.
                out.extend(hedges.iter().rev().map(|h| Op::Hedge { hedge: *h }));
            }
            model::Antecedent::Not(inner) => {
                self.flatten(inner, out, depth);
                out.push(Op::Hedge { hedge: Hedge::Not });
            }
            model::Antecedent::And(x, y) | model::Antecedent::Or(x, y) => {
                self.flatten(x, out, depth);
                self.flatten(y, out, depth);
                out.push(if matches!(a, model::Antecedent::And(..)) { Op::And } else { Op::Or });
                depth.0 -= 1;
            }
        }
    }

    fn finish_variable(&mut self, id: u32) {
        let first_term: u32 = self.plan.variables[..id as usize].iter().map(|v| v.term_count).sum();
        let model_id = self
            .var_ids
            .iter()
            .find(|(_, v)| **v == id)
            .map(|(k, _)| *k)
            .or_else(|| self.copies.iter().find(|(c, _)| *c == id).map(|(_, m)| *m))
            .expect("every plan variable comes from a model variable");
        let mv = self.model.var(model_id);
        let v = &mut self.plan.variables[id as usize];
        v.first_term = first_term;
        let spec = (v.role == Role::Output).then(|| {
            let s =
                self.output_settings.get(&id).copied().unwrap_or_default().or(self.h.operators).or(DEFAULTS);
            let defuzzifier = s.defuzzifier.unwrap_or(Defuzzifier::CenterOfSums);
            let n = s.resolution.unwrap_or(DEFAULT_RESOLUTION);
            let kind = match defuzzifier {
                Defuzzifier::CenterOfSums => GridKind::Ends,
                _ => GridKind::Midpoints,
            };
            let grid = Grid { min: mv.min, max: mv.max, n, kind };
            OutputSpec { defuzzifier, grid, default: 0f64.clamp(mv.min, mv.max) }
        });
        v.output = spec.clone();
        for t in &mv.terms {
            let grid = spec.as_ref().map(|s| s.grid);
            // A Takagi-Sugeno function reads plan variables, renumbered as the plan's.
            let shape = match &t.shape {
                Shape::Function { expr } if t.shape.is_takagi_sugeno() => {
                    Shape::Function { expr: self.remap(expr) }
                }
                other => other.clone(),
            };
            let term = Term::new(t.name.clone(), id, shape, t.height, (mv.min, mv.max), grid, true);
            self.plan.terms.push(term);
        }
    }

    /// Sensors and priorities in dependency order (depth-first, post-order).
    fn steps(&mut self, order: &[BehaviorId]) {
        #[derive(Clone, Copy, PartialEq)]
        enum Node {
            Sensor(VarId),
            Priority(BehaviorId),
        }
        let mut roots: Vec<Node> = Vec::new();
        for (i, v) in self.model.variables().iter().enumerate() {
            if matches!(v.kind, VarKind::Sensor(_)) && self.var_ids.contains_key(&VarId(i as u32)) {
                roots.push(Node::Sensor(VarId(i as u32)));
            }
        }
        for b in order {
            if self.model.behavior(*b).priority.is_some() {
                roots.push(Node::Priority(*b));
            }
        }
        let deps = |n: Node| -> Vec<Node> {
            let mut vars = Vec::new();
            let mut out = Vec::new();
            match n {
                Node::Sensor(v) => {
                    if let VarKind::Sensor(expr) = &self.model.var(v).kind {
                        let mut leaves = Vec::new();
                        expr.leaves(&mut leaves);
                        for l in leaves {
                            match l {
                                Leaf::Var(x) => vars.push(VarId(x)),
                                Leaf::Priority(b) => out.push(Node::Priority(BehaviorId(b))),
                                Leaf::X => {}
                            }
                        }
                    }
                }
                Node::Priority(b) => {
                    if let Some(p) = &self.model.behavior(b).priority {
                        for r in &p.rules.rules {
                            r.antecedent.reads(&mut vars);
                        }
                    }
                }
            }
            out.extend(
                vars.into_iter()
                    .filter(|v| matches!(self.model.var(*v).kind, VarKind::Sensor(_)))
                    .map(Node::Sensor),
            );
            out
        };
        let mut done: Vec<Node> = Vec::new();
        for root in roots {
            // Iterative post-order DFS; the checker guarantees there is no cycle.
            let mut stack: Vec<(Node, bool)> = vec![(root, false)];
            while let Some((n, expanded)) = stack.pop() {
                if done.contains(&n) {
                    continue;
                }
                if expanded {
                    done.push(n);
                    continue;
                }
                stack.push((n, true));
                for d in deps(n).into_iter().rev() {
                    if !done.contains(&d) {
                        stack.push((d, false));
                    }
                }
            }
        }
        for n in done {
            let step = match n {
                Node::Sensor(v) => {
                    let VarKind::Sensor(expr) = &self.model.var(v).kind else { continue };
                    Step::Sensor { var: self.var_ids[&v], expr: self.remap(expr) }
                }
                Node::Priority(b) => {
                    let plan_b = self.behavior_ids[&b];
                    let Some(ruleset) = self.plan.behaviors[plan_b as usize].priority else { continue };
                    Step::Priority { behavior: plan_b, ruleset }
                }
            };
            self.plan.steps.push(step);
        }
    }

    /// A sensor expression with model ids replaced by plan ids.
    fn remap(&self, e: &MathExpr) -> MathExpr {
        match e {
            MathExpr::Leaf(Leaf::Var(v)) => MathExpr::Leaf(Leaf::Var(self.var_ids[&VarId(*v)])),
            MathExpr::Leaf(Leaf::Priority(b)) => {
                MathExpr::Leaf(Leaf::Priority(self.behavior_ids[&BehaviorId(*b)]))
            }
            MathExpr::Leaf(Leaf::X) | MathExpr::Const(_) => e.clone(),
            MathExpr::Neg(a) => MathExpr::Neg(Box::new(self.remap(a))),
            MathExpr::Binary(op, a, b) => {
                MathExpr::Binary(*op, Box::new(self.remap(a)), Box::new(self.remap(b)))
            }
            MathExpr::Call(f, args) => MathExpr::Call(*f, args.iter().map(|a| self.remap(a)).collect()),
        }
    }
}
