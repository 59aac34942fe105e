//! A learning run (seed §6.4): learn on a fold's training environments, save the Q-networks every
//! `snapshot_every` updates, score each saved policy greedily on the validation environments
//! (the learning curve), and score the best of run (highest validation reward) on the test ones.
//!
//! Reproducible bit for bit: episode `k` draws its random numbers from ChaCha8 stream `k` of the
//! run's seed and trains on a fixed order of the training environments (reshuffled each pass from
//! its own stream), traces start empty each episode, and a [`Checkpoint`] is taken between
//! episodes, so a run resumed from one takes exactly the path an uninterrupted run takes.
//! Policies are scored in parallel, environment order kept.

use std::sync::Arc;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::episode::{self, Agent, Brain};
use super::problem::Problem;
use super::sarsa::{Learner, Params};
use crate::sim::Environment;

/// Format version of checkpoints.
pub const CHECKPOINT_FORMAT: u32 = 1;

/// Run parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub params: Params,
    /// Total Q-value updates.
    pub updates: u64,
    /// Save (and score) the Q-networks every this many updates.
    pub snapshot_every: u64,
    pub seed: u64,
    pub fold: usize,
}

impl Default for Config {
    fn default() -> Self {
        Config { params: Params::default(), updates: 20_000, snapshot_every: 1_000, seed: 1, fold: 0 }
    }
}

/// One saved policy and its scores.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub updates: u64,
    pub episodes: u64,
    /// Mean training reward of the episodes since the previous point (exploring, learning).
    pub train: f64,
    /// Mean reward of the greedy policy on the validation environments.
    pub validation: f64,
}

/// Everything needed to resume a run between episodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format: u32,
    pub config: Config,
    pub learners: Vec<Learner>,
    pub episodes: u64,
    pub next_snapshot: u64,
    pub curve: Vec<Point>,
    /// The best of run so far: (its point index, its networks).
    pub best: Option<(usize, Vec<Learner>)>,
    /// Training rewards since the last point.
    pub recent: Vec<f64>,
}

/// A finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub curve: Vec<Point>,
    pub best_point: usize,
    pub best: Vec<Learner>,
    pub validation: f64,
    pub test: f64,
    pub test_episodes: Vec<episode::Run>,
    /// The mean test reward of the networks at the end of the run (the last snapshot's: the
    /// budget stops the run at it), beside the best of run's: how much picking the best of run
    /// on the validation environments gains, or overfits, on the test ones.
    pub last_test: f64,
}

/// New networks for a problem: one learner per module, `actions` networks each.
pub fn fresh_learners(problem: &Problem, params: &Params, seed: u64) -> Vec<Learner> {
    problem
        .modules
        .iter()
        .enumerate()
        .map(|(m, module)| {
            // Module m's networks come from seed-derived streams of their own.
            let s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(m as u64);
            Learner::new(module.inputs(problem.encoding), problem.actions.len(), params.clone(), s)
        })
        .collect()
}

/// Checks learners read from a file fit `problem` (one per module, every network's shape):
/// what a checkpoint or a run's saved networks must pass before they are used.
pub fn fit(problem: &Problem, learners: &[Learner]) -> Result<(), String> {
    if learners.len() != problem.modules.len() {
        return Err(format!("{} learners for {} modules", learners.len(), problem.modules.len()));
    }
    learners
        .iter()
        .zip(&problem.modules)
        .try_for_each(|(l, m)| l.validate(m.inputs(problem.encoding), problem.actions.len()))
}

fn stream(seed: u64, k: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(k);
    rng
}

/// Greedy episodes of `learners` on `envs`, in parallel, in environment order.
pub fn evaluate(
    problem: &Arc<Problem>,
    learners: &[Learner],
    envs: &[Environment],
) -> Result<Vec<episode::Run>, String> {
    envs.par_iter()
        .map(|env| {
            let brain = Brain::new(problem.clone(), learners.to_vec(), env.agents.len(), false, stream(0, 0));
            let mut agent = Agent::new(problem.clone(), brain)?;
            episode::run(&mut agent, problem.task, env, u64::MAX, &mut |_| {})
        })
        .collect()
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (n, s) = xs.fold((0usize, 0.0), |(n, s), x| (n + 1, s + x));
    if n == 0 { 0.0 } else { s / n as f64 }
}

/// Runs (or resumes) a learning run. `on_checkpoint` gets every checkpoint (taken after each
/// episode that added a point, and at the end) and the latest point.
pub fn run(
    problem: &Arc<Problem>,
    config: &Config,
    train: &[Environment],
    validation: &[Environment],
    test: &[Environment],
    resume: Option<Checkpoint>,
    on_checkpoint: &mut dyn FnMut(&Checkpoint),
) -> Result<Outcome, String> {
    if train.is_empty() {
        return Err("no training environments".into());
    }
    if config.snapshot_every == 0 || config.updates == 0 {
        return Err("--updates and the snapshot interval must be positive".into());
    }
    let mut cp = match resume {
        Some(c) => {
            if c.format != CHECKPOINT_FORMAT {
                return Err(format!("checkpoint format {} (this fzb reads {CHECKPOINT_FORMAT})", c.format));
            }
            if c.config != *config {
                return Err("the checkpoint was written by a run with other parameters".into());
            }
            fit(problem, &c.learners)
                .and_then(|()| c.best.as_ref().map_or(Ok(()), |(_, b)| fit(problem, b)))
                .map_err(|e| format!("the checkpoint's networks do not fit this problem: {e}"))?;
            if c.best.as_ref().is_some_and(|(i, _)| *i >= c.curve.len()) {
                return Err("the checkpoint's best of run points past its curve".into());
            }
            c
        }
        None => Checkpoint {
            format: CHECKPOINT_FORMAT,
            config: config.clone(),
            learners: fresh_learners(problem, &config.params, config.seed),
            episodes: 0,
            next_snapshot: config.snapshot_every.min(config.updates),
            curve: Vec::new(),
            best: None,
            recent: Vec::new(),
        },
    };
    let mut order: Vec<usize> = Vec::new();
    let mut order_pass = u64::MAX;
    while cp.learners[0].updates < config.updates {
        let k = cp.episodes;
        let pass = k / train.len() as u64;
        if pass != order_pass {
            order = (0..train.len()).collect();
            order.shuffle(&mut stream(config.seed, (1 << 40) + pass));
            order_pass = pass;
        }
        let env = &train[order[(k % train.len() as u64) as usize]];
        let learners = std::mem::take(&mut cp.learners);
        let brain = Brain::new(problem.clone(), learners, env.agents.len(), true, stream(config.seed, k));
        let mut agent = Agent::new(problem.clone(), brain)?;
        let mut snaps: Vec<(u64, Vec<Learner>)> = Vec::new();
        let mut next = cp.next_snapshot;
        let result = episode::run(&mut agent, problem.task, env, config.updates, &mut |b| {
            if b.updates() >= next {
                snaps.push((next, b.learners.clone()));
                next = (next + config.snapshot_every).min(config.updates.max(next + 1));
            }
        })?;
        cp.learners = std::mem::take(&mut agent.brain().learners);
        // A diverged network (non-finite weights) acts as some constant policy and could still
        // be picked as the best of run: stop instead (docs/rl.md, "Known problem").
        if let Some(l) =
            cp.learners.iter().find(|l| l.nets.iter().any(|n| n.weights.iter().any(|w| !w.is_finite())))
        {
            return Err(format!(
                "the Q-networks diverged: non-finite weights after {} updates (episode {}); \
                 docs/rl.md, \"Known problem\"",
                l.updates,
                cp.episodes + 1
            ));
        }
        cp.episodes += 1;
        cp.recent.push(result.reward);
        cp.next_snapshot = next;
        let added = !snaps.is_empty();
        for (u, learners) in snaps {
            let runs = evaluate(problem, &learners, validation)?;
            let v = mean(runs.iter().map(|r| r.reward));
            cp.curve.push(Point {
                updates: u,
                episodes: cp.episodes,
                train: mean(cp.recent.iter().copied()),
                validation: v,
            });
            let better = cp.best.as_ref().is_none_or(|(i, _)| v > cp.curve[*i].validation);
            if better {
                cp.best = Some((cp.curve.len() - 1, learners));
            }
        }
        if added {
            cp.recent.clear();
            on_checkpoint(&cp);
        }
    }
    on_checkpoint(&cp);
    let (best_point, best) = cp.best.clone().ok_or("the run saved no policy")?;
    let test_episodes = evaluate(problem, &best, test)?;
    let last_test = mean(evaluate(problem, &cp.learners, test)?.iter().map(|r| r.reward));
    Ok(Outcome {
        curve: cp.curve.clone(),
        best_point,
        validation: cp.curve[best_point].validation,
        test: mean(test_episodes.iter().map(|r| r.reward)),
        best,
        test_episodes,
        last_test,
    })
}
