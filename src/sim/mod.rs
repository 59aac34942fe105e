//! The navigation simulator of seed ch. 4 and §6.1–6.3: kinematic 2-D/3-D worlds, the sensors of
//! table 4.1, the tasks and rewards of table 6.2, episodes, environment sets and scoring.
//!
//! Deterministic: an episode is a pure function of (plan, task, environment); scoring runs
//! environments in parallel and returns them in order, so results do not depend on the number of
//! threads. No I/O: environments come in as values (the CLI reads `data/envs`).

pub mod baseline;
pub mod constants;
pub mod env;
pub mod episode;
pub mod svg;
pub mod task;
pub mod usage;
pub mod wiring;
pub mod world;

use rayon::prelude::*;

use crate::plan::Plan;
pub use env::{Environment, Subset, fold_indices, generate};
pub use episode::{
    Actor, Controller, Episode, NoStep, Step, TraceRow, run_episode, run_episode_with, run_observed,
};
pub use task::{Dim, PrimitiveTask, Task, TaskKind};
pub use usage::{Usage, doa_usage};
pub use wiring::{SENSOR_COUNT, SENSOR_NAMES, SENSORS, Sensors, Wiring};
pub use world::{Outcome, World};

/// Runs every environment (in parallel), in order; the first error stops the scoring.
pub fn score(plan: &Plan, task: Task, envs: &[Environment]) -> Result<Vec<Episode>, String> {
    Controller::new(plan.clone())?;
    envs.par_iter()
        .map(|env| {
            let mut c = Controller::new(plan.clone())?;
            run_episode(&mut c, task, env, None)
        })
        .collect()
}

/// The mean total reward of episodes (0 for none).
pub fn mean_reward(episodes: &[Episode]) -> f64 {
    if episodes.is_empty() {
        0.0
    } else {
        episodes.iter().map(|e| e.reward).sum::<f64>() / episodes.len() as f64
    }
}
