//! Episodes with learning: the simulator's one episode loop (`sim::run_episode_with`) with a
//! hook that hands every step's reward to the learner.
//!
//! A [`Brain`] holds the shared learners, each agent's traces and the rewards not yet learned
//! from. Composite RL reaches it from inside the engine: a [`LearnedPolicy`] attached to the
//! composite encodes the level's state, asks the brain for a joint DOA action and writes the terms'
//! centroids. Monolithic and modular RL ask the brain directly with the sensed state and apply the
//! motor terms' centroids. An episode is a pure function of (learners, task, environment, the
//! episode's random stream), so a run is a function of its seed.

use std::ops::ControlFlow;
use std::sync::{Arc, Mutex, PoisonError};

use rand_chacha::ChaCha8Rng;

use super::problem::{Method, Problem};
use super::sarsa::{Learner, Scratch, Traces};
use crate::engine::{Engine, Policy, State};
use crate::sim::{
    self, Actor, Controller, Environment, Outcome, PrimitiveTask, Sensors, Step, Task, Wiring, World,
    constants,
};

/// Learners plus per-agent learning state.
pub struct Brain {
    pub learners: Vec<Learner>,
    /// `[module][agent]`.
    traces: Vec<Vec<Traces>>,
    scratch: Vec<Scratch>,
    features: Vec<Vec<f64>>,
    sum: Vec<f64>,
    /// Reward received since each agent's last decision, `[module][agent]`.
    pending: Vec<Vec<f64>>,
    /// The agent whose decision comes next.
    pub agent: usize,
    /// Learn (and explore); else act greedily and leave the learners unchanged.
    pub learning: bool,
    rng: ChaCha8Rng,
    problem: Arc<Problem>,
    /// Actions chosen, per action (for the run's summary).
    pub chosen: Vec<u64>,
}

impl Brain {
    pub fn new(
        problem: Arc<Problem>,
        learners: Vec<Learner>,
        agents: usize,
        learning: bool,
        rng: ChaCha8Rng,
    ) -> Brain {
        let traces = learners.iter().map(|l| (0..agents).map(|_| l.traces()).collect()).collect();
        let scratch = learners.iter().map(Learner::scratch).collect();
        Brain {
            traces,
            scratch,
            features: vec![Vec::new(); learners.len()],
            sum: vec![0.0; problem.actions.len()],
            pending: vec![vec![0.0; agents]; learners.len()],
            agent: 0,
            learning,
            rng,
            chosen: vec![0; problem.actions.len()],
            learners,
            problem,
        }
    }

    /// Q-value updates so far (module 0's: every module updates once per decision).
    pub fn updates(&self) -> u64 {
        self.learners.first().map_or(0, |l| l.updates)
    }

    /// Decides the current agent's action from plan-variable `values`, learning from its previous
    /// decision first (Sarsa: the TD target needs the action just chosen).
    pub fn decide(&mut self, values: &[f64]) -> usize {
        let p = &self.problem;
        let i = self.agent;
        for (m, module) in p.modules.iter().enumerate() {
            module.encode(values, p.encoding, &mut self.features[m]);
            self.learners[m].q_values(&self.features[m], &mut self.scratch[m]);
        }
        // Greatest mass (eq. 2.2): the sum of the modules' Q-values (one module: its Q).
        self.sum.fill(0.0);
        for s in &self.scratch {
            for (t, q) in self.sum.iter_mut().zip(&s.q) {
                *t += q;
            }
        }
        let a = if self.learning {
            self.learners[0].choose(&self.sum, &mut self.rng)
        } else {
            Learner::greedy(&self.sum)
        };
        self.chosen[a] += 1;
        if self.learning {
            for m in 0..self.learners.len() {
                let tr = &mut self.traces[m][i];
                let r = std::mem::take(&mut self.pending[m][i]);
                let next = self.scratch[m].q[a];
                let share = 1.0 / self.pending[m].len() as f64;
                self.learners[m].learn(tr, r, Some(next), share, &mut self.scratch[m]);
                self.learners[m].mark(tr, &self.features[m], a, &mut self.scratch[m]);
            }
        }
        a
    }

    /// Adds a step's reward, split per module, to every agent's pending reward.
    fn reward(&mut self, parts: &[f64]) {
        for (pend, r) in self.pending.iter_mut().zip(parts) {
            for x in pend.iter_mut() {
                *x += r;
            }
        }
    }

    /// The episode ended in a terminal state: learn from every agent's last decision.
    fn terminal(&mut self) {
        if !self.learning {
            return;
        }
        for m in 0..self.learners.len() {
            let share = 1.0 / self.traces[m].len() as f64;
            for i in 0..self.traces[m].len() {
                let r = std::mem::take(&mut self.pending[m][i]);
                self.learners[m].learn(&mut self.traces[m][i], r, None, share, &mut self.scratch[m]);
            }
        }
    }
}

fn lock(brain: &Mutex<Brain>) -> std::sync::MutexGuard<'_, Brain> {
    brain.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The policy composite RL attaches to the composite: one joint DOA action per evaluation.
pub struct LearnedPolicy {
    brain: Arc<Mutex<Brain>>,
}

impl Policy for LearnedPolicy {
    fn act(&mut self, state: &State<'_>, out: &mut [f64]) {
        let mut b = lock(&self.brain);
        let a = b.decide(state.values());
        let p = b.problem.clone();
        for (k, (t, term)) in p.targets.iter().zip(&p.actions[a]).enumerate() {
            if let Some(o) = out.get_mut(k) {
                *o = t.values[*term as usize];
            }
        }
    }
}

/// A learner wired to the simulator: composite RL runs the plan (its composite's policy asks the
/// brain), monolithic and modular RL ask the brain with the sensed state.
pub struct Agent {
    problem: Arc<Problem>,
    brain: Arc<Mutex<Brain>>,
    /// Composite RL: the plan with the learned policy attached.
    controller: Option<Controller>,
    values: Vec<f64>,
}

impl Agent {
    pub fn new(problem: Arc<Problem>, brain: Brain) -> Result<Agent, String> {
        let brain = Arc::new(Mutex::new(brain));
        let plan = &problem.plan;
        Wiring::new(plan)?; // every input is a sensor
        let controller = if problem.method == Method::Composite {
            let mut e = Engine::new(plan.clone().validated()?);
            e.attach(&problem.behavior, Box::new(LearnedPolicy { brain: brain.clone() }))?;
            Some(Controller::with_engine(e)?)
        } else {
            None
        };
        let values = vec![0.0; plan.variables.len()];
        Ok(Agent { problem, brain, controller, values })
    }

    pub fn brain(&self) -> std::sync::MutexGuard<'_, Brain> {
        lock(&self.brain)
    }
}

impl Actor for Agent {
    /// Motor commands (yaw, pitch, speed) for agent `i`'s sensor readings.
    fn act(&mut self, i: usize, sensors: &Sensors) -> Result<[f64; 3], String> {
        lock(&self.brain).agent = i;
        match &mut self.controller {
            Some(controller) => controller.act(sensors),
            None => {
                for m in &self.problem.modules {
                    for s in &m.state {
                        if let Some(k) = s.sensor {
                            self.values[s.var as usize] = sensors[k].clamp(s.min, s.max);
                        }
                    }
                }
                let a = lock(&self.brain).decide(&self.values);
                let mut c = [0.0; 3];
                for (t, term) in self.problem.targets.iter().zip(&self.problem.actions[a]) {
                    if let Some(m) = t.motor {
                        c[m] = t.values[*term as usize];
                    }
                }
                Ok(c)
            }
        }
    }
}

/// The result of one episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub reward: f64,
    pub steps: usize,
    pub outcome: Outcome,
    /// Whether the episode stopped because the update budget ran out.
    pub stopped: bool,
}

/// Splits a team reward over the modules by their reward roles (modular RL; docs/rl.md,
/// "Modular rewards"): a collision goes to collision avoidance, the goal to goal seeking, a
/// primitive task's survival bonus to that task, and goal seeking's distance penalty (computed
/// from the world) to it; the rest is shared equally by the other modules. One module gets the
/// whole reward.
fn split(problem: &Problem, world: &World, r: f64, end: Option<Outcome>, out: &mut [f64]) {
    out.fill(0.0);
    if out.len() == 1 {
        out[0] = r;
        return;
    }
    let find = |p: PrimitiveTask| problem.modules.iter().position(|m| m.role == Some(p));
    let (ca, gs) = (find(PrimitiveTask::CollisionAvoidance), find(PrimitiveTask::GoalSeek));
    let mut rest = r;
    let mut take = |k: Option<usize>, x: f64, out: &mut [f64]| {
        if let Some(k) = k {
            out[k] += x;
            rest -= x;
        }
    };
    match end {
        Some(Outcome::Collision) => take(ca.or(Some(0)), r, out),
        Some(Outcome::Goal) => take(gs.or(Some(0)), r, out),
        _ => {
            if let (Some(g), true) = (world.goal, world.task.parts().gs) {
                let n = world.agents().len() as f64;
                let pen: f64 = world
                    .agents()
                    .iter()
                    .map(|a| {
                        constants::GOAL_DISTANCE_PENALTY
                            * ((g - a.position).norm() / constants::GOAL_DISTANCE_MAX).clamp(0.0, 1.0)
                            / n
                    })
                    .sum();
                take(gs, -pen, out);
            }
            let def = world.task.def();
            if let (Some(p), true) = (def.primitive, def.survival_reward != 0.0) {
                take(find(p), def.survival_reward, out);
            }
        }
    }
    let others: Vec<usize> = (0..out.len()).filter(|k| Some(*k) != ca && Some(*k) != gs).collect();
    if rest.abs() > 1e-12 {
        let share = if others.is_empty() { (0..out.len()).collect() } else { others };
        for k in &share {
            out[*k] += rest / share.len() as f64;
        }
    }
}

/// The learning hook of the episode loop: after each decision, report it and stop at the
/// budget; after each step, hand the reward (split per module) to the brain.
struct Learning<'a> {
    problem: &'a Problem,
    brain: &'a Mutex<Brain>,
    learning: bool,
    budget: u64,
    parts: Vec<f64>,
    stopped: bool,
    on_update: &'a mut dyn FnMut(&Brain),
}

impl Step for Learning<'_> {
    fn decided(&mut self, _agent: usize) -> ControlFlow<()> {
        let b = lock(self.brain);
        (self.on_update)(&b);
        let done = if self.learning { b.updates() } else { b.chosen.iter().sum() };
        if done >= self.budget {
            self.stopped = true;
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }

    fn stepped(&mut self, world: &World, reward: f64, end: Option<Outcome>) {
        split(self.problem, world, reward, end, &mut self.parts);
        let mut b = lock(self.brain);
        b.reward(&self.parts);
        if end.is_some() {
            b.terminal();
            (self.on_update)(&b);
        }
    }
}

/// Runs one episode of `task` in `env`. Stops early once `budget` updates (while learning) or
/// decisions (greedy) are reached (`stopped`); `on_update` runs after every decision with the update count.
pub fn run(
    agent: &mut Agent,
    task: Task,
    env: &Environment,
    budget: u64,
    on_update: &mut dyn FnMut(&Brain),
) -> Result<Run, String> {
    let brain = agent.brain.clone();
    let problem = agent.problem.clone();
    let mut hook = Learning {
        problem: &problem,
        brain: &brain,
        learning: lock(&brain).learning,
        budget,
        parts: vec![0.0; problem.modules.len()],
        stopped: false,
        on_update,
    };
    let e = sim::run_episode_with(agent, task, env, None, &mut hook)?;
    Ok(Run { reward: e.reward, steps: e.steps, outcome: e.outcome, stopped: hook.stopped })
}
/// Greedy decisions of `learners`, episode after episode over `envs` (cycled), until `n` are made:
/// acting without learning, the baseline of the learning benchmark. Returns the total reward.
pub fn decisions(
    problem: &Arc<Problem>,
    learners: &[Learner],
    envs: &[Environment],
    n: u64,
) -> Result<f64, String> {
    let (mut left, mut total) = (n, 0.0);
    for env in envs.iter().cycle() {
        if left == 0 {
            break;
        }
        let brain = Brain::new(
            problem.clone(),
            learners.to_vec(),
            env.agents.len(),
            false,
            rand::SeedableRng::seed_from_u64(0),
        );
        let mut agent = Agent::new(problem.clone(), brain)?;
        total += run(&mut agent, problem.task, env, left, &mut |_| {})?.reward;
        let made: u64 = agent.brain().chosen.iter().sum();
        if made == 0 {
            return Err(format!("`{}` has no agent to decide", env.name));
        }
        left -= left.min(made);
    }
    Ok(total)
}
