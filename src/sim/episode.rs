//! The one episode loop. Each step every agent senses and an [`Actor`] chooses its motor
//! commands, then the world moves; a [`Step`] hook sees every decision and every step's reward.
//! Scoring uses [`NoStep`] (it does nothing); RL's hook hands rewards to its learners and stops
//! an episode when the update budget runs out. A [`Controller`] is the actor of a plain plan: it
//! decides for the whole team at once with [`Engine::eval_batch`]; [`run_observed`] has it decide
//! agent by agent instead, so an observer can read the engine (DOAs, priorities) after each
//! decision. Nothing is allocated per step.

use std::cell::RefCell;
use std::ops::ControlFlow;

use super::constants;
use super::env::Environment;
use super::task::Task;
use super::wiring::{Sensors, Wiring};
use super::world::{Outcome, World};
use crate::engine::Engine;
use crate::plan::Plan;

/// What [`Actor::act_all`] calls after each agent's decision.
pub type Decided<'a> = dyn FnMut(usize) -> ControlFlow<()> + 'a;

/// Chooses one agent's motor commands (yaw, pitch, speed) from its sensor readings.
pub trait Actor {
    fn act(&mut self, agent: usize, sensors: &Sensors) -> Result<[f64; 3], String>;

    /// Every agent's commands (`commands[i]` from `sensors[i]`), in agent order; `decided(i)`
    /// runs after agent `i` decided, and `Break` stops before the next agent. The default asks
    /// [`Actor::act`] agent by agent.
    fn act_all(
        &mut self,
        sensors: &[Sensors],
        commands: &mut [[f64; 3]],
        decided: &mut Decided<'_>,
    ) -> Result<ControlFlow<()>, String> {
        for (i, (s, c)) in sensors.iter().zip(commands.iter_mut()).enumerate() {
            *c = self.act(i, s)?;
            if decided(i).is_break() {
                return Ok(ControlFlow::Break(()));
            }
        }
        Ok(ControlFlow::Continue(()))
    }
}

impl<A: Actor + ?Sized> Actor for Box<A> {
    fn act(&mut self, agent: usize, sensors: &Sensors) -> Result<[f64; 3], String> {
        self.as_mut().act(agent, sensors)
    }

    fn act_all(
        &mut self,
        sensors: &[Sensors],
        commands: &mut [[f64; 3]],
        decided: &mut Decided<'_>,
    ) -> Result<ControlFlow<()>, String> {
        self.as_mut().act_all(sensors, commands, decided)
    }
}

/// What happens around the decisions of an episode (see the module doc).
pub trait Step {
    /// After agent `agent` decided; `Break` ends the episode before the world moves.
    fn decided(&mut self, _agent: usize) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    /// After the world moved: the team's reward of the step and the episode's end, if any.
    fn stepped(&mut self, _world: &World, _reward: f64, _end: Option<Outcome>) {}
}

/// The hook of plain scoring: nothing.
pub struct NoStep;

impl Step for NoStep {}

/// A hierarchy wired to the simulator's sensors and motors.
pub struct Controller {
    engine: Engine,
    wiring: Wiring,
    buffer: Vec<f64>,
    /// A team's plan inputs and outputs, row by row, for [`Engine::eval_batch`].
    rows: Vec<f64>,
    outs: Vec<f64>,
}

impl Controller {
    /// Fails when the hierarchy reads an input no simulator sensor provides.
    pub fn new(plan: Plan) -> Result<Controller, String> {
        Wiring::new(&plan)?; // before validation: its message comes first
        Controller::with_engine(Engine::new(plan.validated()?))
    }

    /// A controller running an engine already set up (e.g. with an attached policy).
    pub fn with_engine(engine: Engine) -> Result<Controller, String> {
        let wiring = Wiring::new(engine.plan())?;
        let buffer = vec![0.0; wiring.inputs()];
        Ok(Controller { engine, wiring, buffer, rows: Vec::new(), outs: Vec::new() })
    }

    pub fn engine(&mut self) -> &mut Engine {
        &mut self.engine
    }

    /// Motor commands (yaw, pitch, speed) for one agent's sensor readings.
    pub fn act(&mut self, sensors: &Sensors) -> Result<[f64; 3], String> {
        self.wiring.load(sensors, &mut self.buffer);
        self.engine.eval(&self.buffer).map_err(|e| e.to_string())?;
        Ok(self.wiring.commands(self.engine.outputs()))
    }
}

impl Actor for Controller {
    fn act(&mut self, _agent: usize, sensors: &Sensors) -> Result<[f64; 3], String> {
        Controller::act(self, sensors)
    }

    /// The team in one [`Engine::eval_batch`] (rows in agent order through the one engine, as
    /// agent-by-agent [`Controller::act`] would), then the `decided` calls.
    fn act_all(
        &mut self,
        sensors: &[Sensors],
        commands: &mut [[f64; 3]],
        decided: &mut Decided<'_>,
    ) -> Result<ControlFlow<()>, String> {
        let (width, outs) = (self.wiring.inputs(), self.engine.plan().outputs.len());
        let n = sensors.len().min(commands.len());
        self.rows.resize(n * width, 0.0);
        self.outs.resize(n * outs, 0.0);
        for (s, row) in sensors.iter().zip(self.rows.chunks_exact_mut(width.max(1))) {
            self.wiring.load(s, row);
        }
        self.engine.eval_batch(&self.rows, &mut self.outs).map_err(|(_, e)| e.to_string())?;
        for (i, c) in commands.iter_mut().take(n).enumerate() {
            *c = self.wiring.commands(&self.outs[i * outs..(i + 1) * outs]);
            if decided(i).is_break() {
                return Ok(ControlFlow::Break(()));
            }
        }
        Ok(ControlFlow::Continue(()))
    }
}

/// The result of one episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Episode {
    pub env: String,
    pub reward: f64,
    pub steps: usize,
    pub outcome: Outcome,
}

/// One row of an episode trace: the state of one agent after a step.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceRow {
    pub step: usize,
    pub agent: usize,
    pub position: [f64; 3],
    pub yaw: f64,
    pub pitch: f64,
    pub speed: f64,
    pub commands: [f64; 3],
    /// What the agent sensed before choosing `commands` ([`super::SENSORS`] order).
    pub sensors: Sensors,
    /// The team's reward of this step.
    pub reward: f64,
}

/// Runs one episode of `task` in `env` (at most [`constants::MAX_STEPS`] steps).
pub fn run_episode(
    controller: &mut Controller,
    task: Task,
    env: &Environment,
    trace: Option<&mut Vec<TraceRow>>,
) -> Result<Episode, String> {
    run_episode_with(controller, task, env, trace, &mut NoStep)
}

/// [`run_episode`] with any actor and a hook. An episode the hook stops ends as a timeout with
/// the reward and steps so far.
pub fn run_episode_with(
    actor: &mut impl Actor,
    task: Task,
    env: &Environment,
    mut trace: Option<&mut Vec<TraceRow>>,
    hook: &mut impl Step,
) -> Result<Episode, String> {
    let mut world = World::new(task, env);
    let mut commands = vec![[0.0; 3]; world.agents().len()];
    let mut sensed = vec![[0.0; super::SENSOR_COUNT]; world.agents().len()];
    let mut total = 0.0;
    let mut outcome = Outcome::Timeout;
    let mut steps = 0;
    if let Some(t) = trace.as_deref_mut() {
        record(t, &world, 0, &commands, &sensed, 0.0);
    }
    let episode = |reward, steps, outcome| Episode { env: env.name.clone(), reward, steps, outcome };
    while steps < constants::MAX_STEPS {
        // Sensing reads the world, which moves only after every agent decided.
        world.sense_all(&mut sensed);
        let flow = actor
            .act_all(&sensed, &mut commands, &mut |i| hook.decided(i))
            .map_err(|e| format!("{}, step {steps}: {e}", env.name))?;
        if flow.is_break() {
            return Ok(episode(total, steps, outcome));
        }
        let (r, end) = world.step(&commands);
        total += r;
        steps += 1;
        hook.stepped(&world, r, end);
        if let Some(t) = trace.as_deref_mut() {
            record(t, &world, steps, &commands, &sensed, r);
        }
        if let Some(o) = end {
            outcome = o;
            break;
        }
    }
    Ok(episode(total, steps, outcome))
}

/// [`run_episode`] deciding agent by agent (the same commands as the team's batch), with
/// `observe` reading the engine after every decision: its DOAs and priorities are that agent's.
pub fn run_observed(
    controller: &mut Controller,
    task: Task,
    env: &Environment,
    trace: Option<&mut Vec<TraceRow>>,
    observe: &mut dyn FnMut(&Engine),
) -> Result<Episode, String> {
    /// The actor: the controller, shared with the hook that reads its engine.
    struct OneByOne<'a, 'c>(&'a RefCell<&'c mut Controller>);
    impl Actor for OneByOne<'_, '_> {
        fn act(&mut self, _agent: usize, sensors: &Sensors) -> Result<[f64; 3], String> {
            self.0.borrow_mut().act(sensors)
        }
    }
    struct Observer<'a, 'c, 'o> {
        controller: &'a RefCell<&'c mut Controller>,
        observe: &'o mut dyn FnMut(&Engine),
    }
    impl Step for Observer<'_, '_, '_> {
        fn decided(&mut self, _agent: usize) -> ControlFlow<()> {
            (self.observe)(self.controller.borrow_mut().engine());
            ControlFlow::Continue(())
        }
    }
    let controller = RefCell::new(controller);
    let mut hook = Observer { controller: &controller, observe };
    run_episode_with(&mut OneByOne(&controller), task, env, trace, &mut hook)
}

fn record(
    trace: &mut Vec<TraceRow>,
    world: &World,
    step: usize,
    commands: &[[f64; 3]],
    sensed: &[Sensors],
    reward: f64,
) {
    for (i, a) in world.agents().iter().enumerate() {
        trace.push(TraceRow {
            step,
            agent: i,
            position: [a.position.x, a.position.y, a.position.z],
            yaw: a.yaw,
            pitch: a.pitch,
            speed: a.speed,
            commands: commands[i],
            sensors: sensed[i],
            reward,
        });
    }
}
