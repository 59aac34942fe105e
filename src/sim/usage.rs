//! Which behaviors a hierarchy actually uses on a task: each behavior's DOA over every decision
//! of every agent in every episode — its mean, and the share of decisions in which it ran (a
//! DOA above zero and not below its threshold: `plan::Behavior::runs_at`, the engine's test).
//! The seed judged its evolved rulesets by what they weight, reading the rules by eye (§7.3.2:
//! the FLOCKING rulesets gave "only ALIGNMENT a non-zero weight", the FLOCKING-CA-GS ones only
//! the CA-GS composite); `fzb score --doa` and `fzb experiment report` measure it.
//!
//! The DOA is the one the engine runs a behavior at (after modulation: `Engine::doas`), read
//! after each agent's decision through [`super::run_observed`]. Episodes run in parallel; each
//! one's sums are added in environment order, so the numbers do not depend on the thread count.

use rayon::prelude::*;

use super::env::Environment;
use super::episode::{Controller, Episode, run_observed};
use super::task::Task;
use crate::plan::Plan;

/// One behavior's DOA over a set of episodes.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Usage {
    pub behavior: String,
    /// Mean DOA over every decision.
    pub mean: f64,
    /// Share of decisions in which it ran.
    pub ran: f64,
}

/// The episodes of `plan` on `envs`, in order, and every behavior's [`Usage`] over them (plan
/// order; the root's DOA is always 1). `decisions` counts agent decisions.
#[derive(Clone, Debug)]
pub struct Scored {
    pub episodes: Vec<Episode>,
    pub usage: Vec<Usage>,
    pub decisions: u64,
}

/// Per-behavior sums of DOAs and of decisions run, over `decisions` agent decisions.
struct Tally {
    sum: Vec<f64>,
    ran: Vec<u64>,
    decisions: u64,
}

impl Tally {
    fn new(behaviors: usize) -> Tally {
        Tally { sum: vec![0.0; behaviors], ran: vec![0; behaviors], decisions: 0 }
    }

    /// One decision, given the DOA each behavior ran at.
    fn decision(&mut self, doas: &[f64], plan: &Plan) {
        self.decisions += 1;
        for ((b, &d), beh) in doas.iter().enumerate().zip(&plan.behaviors) {
            self.sum[b] += d;
            self.ran[b] += u64::from(beh.runs_at(d));
        }
    }

    /// Adds another tally's sums (an episode's, in environment order).
    fn add(&mut self, other: &Tally) {
        self.decisions += other.decisions;
        for (s, o) in self.sum.iter_mut().zip(&other.sum) {
            *s += o;
        }
        for (r, o) in self.ran.iter_mut().zip(&other.ran) {
            *r += o;
        }
    }
}

/// Scores `plan` on `envs` and measures its behaviors' DOAs (module doc).
pub fn doa_usage(plan: &Plan, task: Task, envs: &[Environment]) -> Result<Scored, String> {
    Controller::new(plan.clone())?;
    let n = plan.behaviors.len();
    let runs: Vec<(Episode, Tally)> = envs
        .par_iter()
        .map(|env| {
            let mut controller = Controller::new(plan.clone())?;
            let mut tally = Tally::new(n);
            let episode = run_observed(&mut controller, task, env, None, &mut |engine| {
                tally.decision(engine.doas(), plan)
            })?;
            Ok((episode, tally))
        })
        .collect::<Result<_, String>>()?;
    let mut total = Tally::new(n);
    let mut episodes = Vec::with_capacity(runs.len());
    for (episode, tally) in runs {
        episodes.push(episode);
        total.add(&tally);
    }
    let decisions = total.decisions;
    let per = |x: f64| if decisions == 0 { 0.0 } else { x / decisions as f64 };
    let usage = plan
        .behaviors
        .iter()
        .zip(total.sum.iter().zip(&total.ran))
        .map(|(beh, (&sum, &ran))| Usage { behavior: beh.name.clone(), mean: per(sum), ran: per(ran as f64) })
        .collect();
    Ok(Scored { episodes, usage, decisions })
}
