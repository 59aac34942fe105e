//! Baselines a hierarchy's score is compared with (issue 15, seed §6.1's trap): standing still,
//! a seeded random DOA policy at the root, and every constant root DOA assignment. If the best
//! constant assignment scores as well as the hierarchy, the task does not reward using state.
//!
//! The root composite's ruleset is replaced by a [`Policy`] (the same mechanism composite RL
//! uses) that writes a DOA term's centroid for each child; the rest of the hierarchy runs
//! unchanged. Constant assignments: all `T^k` for `k ≤ 3` children (`T` DOA terms); beyond,
//! the documented subset [`constant_assignments`] (every child on one term, and every
//! assignment with one child on a different term from the rest).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use super::env::Environment;
use super::episode::{Actor, Controller, Episode, NoStep, run_episode_with};
use super::task::Task;
use super::wiring::{Sensors, Wiring};
use super::world::Outcome;
use crate::engine::{Engine, Policy, State};
use crate::plan::{BehaviorKind, Plan};

/// What a baseline row measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// The hierarchy as written.
    HandWritten,
    /// Braking, no turn.
    StandingStill,
    /// A seeded random root DOA policy.
    Random,
    /// The best constant root DOA assignment on the environments scored.
    BestConstant,
    /// One given constant root DOA assignment.
    Constant,
}

impl Kind {
    /// The row's name: `hand-written`, `standing still`, `random`, `best constant`, `constant`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::HandWritten => "hand-written",
            Kind::StandingStill => "standing still",
            Kind::Random => "random",
            Kind::BestConstant => "best constant",
            Kind::Constant => "constant",
        }
    }
}

/// One baseline's scores.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub kind: Kind,
    /// The kind's name ([`Kind::name`]).
    pub name: String,
    /// For constant rows, the assignment (`child TERM, …`).
    pub detail: String,
    pub mean: f64,
    pub goals: usize,
    pub collisions: usize,
    pub timeouts: usize,
}

impl Row {
    fn new(kind: Kind, detail: String, episodes: &[Episode]) -> Row {
        let n = |o: Outcome| episodes.iter().filter(|e| e.outcome == o).count();
        Row {
            kind,
            name: kind.name().into(),
            detail,
            mean: super::mean_reward(episodes),
            goals: n(Outcome::Goal),
            collisions: n(Outcome::Collision),
            timeouts: n(Outcome::Timeout),
        }
    }
}

/// Every baseline of one hierarchy on one set of environments.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Baselines {
    pub task: String,
    pub environments: usize,
    /// The root composite whose DOAs the constant and random policies set.
    pub root: String,
    pub children: Vec<String>,
    pub terms: Vec<String>,
    /// Hand-written, standing still, random, best constant, in this order.
    pub rows: Vec<Row>,
    /// Every constant assignment tried, best first (ties: enumeration order).
    pub constants: Vec<Row>,
}

impl Baselines {
    /// The row of this kind.
    pub fn row(&self, kind: Kind) -> Option<&Row> {
        self.rows.iter().find(|r| r.kind == kind)
    }
}

/// The root's children, and its DOA terms' names and centroids.
type RootDoa = (Vec<String>, Vec<String>, Vec<f64>);

/// The root's children and DOA terms; an error for a primitive root.
fn root_doa(plan: &Plan) -> Result<RootDoa, String> {
    let root = plan.behaviors.first().ok_or("the plan has no behavior")?;
    let BehaviorKind::Composite { doa, .. } = &root.kind else {
        return Err(format!(
            "the root `{}` is a primitive: baselines weight a composite's children",
            root.name
        ));
    };
    let children = root
        .targets
        .iter()
        .map(|t| match t {
            crate::plan::Target::Child { behavior } => plan.behaviors[*behavior as usize].name.clone(),
            crate::plan::Target::Output { var } => plan.var(*var).name.clone(),
        })
        .collect();
    let terms = plan.terms_of(*doa);
    let centroid = |t: &crate::plan::Term| if t.moments.0 > 0.0 { t.moments.1 / t.moments.0 } else { 0.0 };
    Ok((children, terms.iter().map(|t| t.name.clone()).collect(), terms.iter().map(centroid).collect()))
}

/// The constant assignments tried for `k` children over `t` terms (module doc), each a term
/// index per child.
pub fn constant_assignments(k: usize, t: usize) -> Vec<Vec<usize>> {
    if k <= 3 {
        let mut out = vec![Vec::new()];
        for _ in 0..k {
            out = out
                .into_iter()
                .flat_map(|p: Vec<usize>| (0..t).map(move |x| [p.clone(), vec![x]].concat()))
                .collect();
        }
        return out;
    }
    let mut out = Vec::new();
    for common in 0..t {
        out.push(vec![common; k]);
        for odd in 0..k {
            for x in (0..t).filter(|x| *x != common) {
                let mut a = vec![common; k];
                a[odd] = x;
                out.push(a);
            }
        }
    }
    out
}

/// A root policy writing fixed DOA values.
struct Constant(Vec<f64>);

impl Policy for Constant {
    fn act(&mut self, _state: &State<'_>, out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(&self.0) {
            *o = *v;
        }
    }
}

/// A root policy drawing each child's DOA term uniformly at every evaluation.
struct Random {
    values: Vec<f64>,
    rng: ChaCha8Rng,
}

impl Policy for Random {
    fn act(&mut self, _state: &State<'_>, out: &mut [f64]) {
        for o in out.iter_mut() {
            *o = self.values[self.rng.random_range(0..self.values.len())];
        }
    }
}

/// No steering, full brake: the agents stop as fast as they can (or slow to the task's minimum
/// speed) and keep their heading.
struct StandStill;

impl Actor for StandStill {
    fn act(&mut self, _agent: usize, _sensors: &Sensors) -> Result<[f64; 3], String> {
        Ok([0.0, 0.0, -1.0])
    }
}

fn with_policy(plan: &Plan, policy: Box<dyn Policy>) -> Result<Controller, String> {
    let mut e = Engine::new(plan.clone().validated()?);
    let root = plan.behaviors[0].name.clone();
    e.attach(&root, policy)?;
    Controller::with_engine(e)
}

fn episodes(
    envs: &[Environment],
    task: Task,
    make: impl Fn(&Environment) -> Result<Box<dyn Actor + Send>, String> + Sync,
) -> Result<Vec<Episode>, String> {
    envs.par_iter()
        .map(|env| {
            let mut a = make(env)?;
            run_episode_with(&mut a, task, env, None, &mut NoStep)
        })
        .collect()
}

/// Scores `plan` and its baselines on `envs`. The random policy's stream for an environment
/// is seeded by `seed` and the environment's own seed.
pub fn baselines(plan: &Plan, task: Task, envs: &[Environment], seed: u64) -> Result<Baselines, String> {
    Wiring::new(plan)?;
    let (children, terms, values) = root_doa(plan)?;
    let mut rows = Vec::new();
    let hand = episodes(envs, task, |_| Ok(Box::new(Controller::new(plan.clone())?)))?;
    rows.push(Row::new(Kind::HandWritten, String::new(), &hand));
    rows.push(Row::new(
        Kind::StandingStill,
        "brake, no turn".into(),
        &episodes(envs, task, |_| Ok(Box::new(StandStill)))?,
    ));
    let random = episodes(envs, task, |env| {
        let rng = ChaCha8Rng::seed_from_u64(seed ^ env.seed);
        Ok(Box::new(with_policy(plan, Box::new(Random { values: values.clone(), rng }))?))
    })?;
    rows.push(Row::new(Kind::Random, format!("uniform DOA terms, seed {seed}"), &random));
    let constants = ranked_constants(plan, task, envs, &children, &terms, &values)?;
    if let Some((_, best)) = constants.first() {
        rows.push(Row { kind: Kind::BestConstant, name: Kind::BestConstant.name().into(), ..best.clone() });
    }
    let constants = constants.into_iter().map(|c| c.1).collect();
    Ok(Baselines {
        task: task.name(),
        environments: envs.len(),
        root: plan.behaviors[0].name.clone(),
        children,
        terms,
        rows,
        constants,
    })
}

/// Every constant assignment scored on `envs`, best first (ties: enumeration order).
fn ranked_constants(
    plan: &Plan,
    task: Task,
    envs: &[Environment],
    children: &[String],
    terms: &[String],
    values: &[f64],
) -> Result<Vec<(Vec<usize>, Row)>, String> {
    let mut constants = constant_assignments(children.len(), terms.len())
        .into_iter()
        .map(|a| {
            let row = score_constant(plan, task, envs, &a, children, terms, values)?;
            Ok((a, row))
        })
        .collect::<Result<Vec<_>, String>>()?;
    constants.sort_by(|a, b| b.1.mean.total_cmp(&a.1.mean));
    Ok(constants)
}

/// The best constant root policy on `envs` (a term index per child, for [`constant`] on
/// other environments), without scoring the other baselines.
pub fn best_constant(plan: &Plan, task: Task, envs: &[Environment]) -> Result<Vec<usize>, String> {
    Wiring::new(plan)?;
    let (children, terms, values) = root_doa(plan)?;
    let ranked = ranked_constants(plan, task, envs, &children, &terms, &values)?;
    Ok(ranked.into_iter().next().map(|c| c.0).unwrap_or_default())
}

/// The constant root policy `assignment` (a term index per child, as [`best_constant`] gives)
/// scored on `envs`: how a constant chosen on one set of
/// environments does on another.
pub fn constant(plan: &Plan, task: Task, envs: &[Environment], assignment: &[usize]) -> Result<Row, String> {
    let (children, terms, values) = root_doa(plan)?;
    if assignment.len() != children.len() || assignment.iter().any(|t| *t >= terms.len()) {
        return Err(format!(
            "a constant assignment needs one of {} terms per child of `{}`",
            terms.len(),
            plan.behaviors[0].name
        ));
    }
    score_constant(plan, task, envs, assignment, &children, &terms, &values)
}

fn score_constant(
    plan: &Plan,
    task: Task,
    envs: &[Environment],
    a: &[usize],
    children: &[String],
    terms: &[String],
    values: &[f64],
) -> Result<Row, String> {
    let detail =
        children.iter().zip(a).map(|(c, t)| format!("{c} {}", terms[*t])).collect::<Vec<_>>().join(", ");
    let fixed: Vec<f64> = a.iter().map(|t| values[*t]).collect();
    let eps = episodes(envs, task, |_| Ok(Box::new(with_policy(plan, Box::new(Constant(fixed.clone())))?)))?;
    Ok(Row::new(Kind::Constant, detail, &eps))
}

#[cfg(test)]
mod tests {
    use super::constant_assignments;

    #[test]
    fn every_assignment_up_to_three_children_and_the_documented_subset_beyond() {
        assert_eq!(constant_assignments(2, 5).len(), 25);
        assert_eq!(constant_assignments(3, 5).len(), 125);
        // 5 uniform assignments, and 4 children × 4 other terms for each common term.
        let four = constant_assignments(4, 5);
        assert_eq!(four.len(), 5 + 5 * 4 * 4);
        let mut sorted = four.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), four.len(), "no assignment twice");
        assert!(four.contains(&vec![4, 4, 4, 0]));
    }
}
