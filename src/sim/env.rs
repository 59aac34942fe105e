//! Environments: the serde file format and the generator of appendix B.
//!
//! An environment is one JSON document (docs/simulator.md, "Environment files"). The generator
//! is a pure function of (task, seed, index): the same inputs give the same bytes, so the
//! committed sets in `data/envs` can be regenerated and checked.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::constants::*;
use super::task::{Dim, Params, Task};

/// Format version of environment files. Format 2 added the seed's §6.1 changes to the
/// multi-agent tasks: `min_speed`, and obstacles that do not wander (`wander`).
pub const ENV_FORMAT: u32 = 2;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentStart {
    pub position: [f64; 3],
    /// Heading, radians, counter-clockwise from +x seen from above.
    pub yaw: f64,
    /// Radians, positive up (0 in 2-D).
    pub pitch: f64,
    pub speed: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    pub position: [f64; 3],
    pub radius: f64,
    /// Units per step; wandering obstacles change direction randomly (seed §6.1).
    pub velocity: [f64; 3],
    /// Whether it wanders; else it moves straight on (the FLOCKING tasks' obstacle moving
    /// towards the agents' initial position, seed §6.1).
    pub wander: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hazard {
    pub position: [f64; 3],
    pub strength: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    pub format: u32,
    /// e.g. `ca-gs-2d-07`.
    pub name: String,
    /// e.g. `ca-gs-2d` in the file.
    pub task: Task,
    /// Seeds the wandering of obstacles during an episode.
    pub seed: u64,
    pub agents: Vec<AgentStart>,
    pub obstacles: Vec<Obstacle>,
    pub hazards: Vec<Hazard>,
    pub goal: Option<[f64; 3]>,
    /// Agents never slow below this speed (seed §6.1: no full stop in the FLOCKING tasks).
    pub min_speed: f64,
}

impl Environment {
    /// Reads an environment from JSON, with a message saying what is wrong.
    pub fn from_json(text: &str) -> Result<Environment, String> {
        // The version first, so an old file gets this message rather than a missing field's.
        #[derive(Deserialize)]
        struct Header {
            format: u32,
            task: String,
        }
        let header: Header =
            serde_json::from_str(text).map_err(|e| format!("not an environment file: {e}"))?;
        if header.format != ENV_FORMAT {
            return Err(format!(
                "environment format {} (this fzb reads {ENV_FORMAT}: format 2 added the seed's §6.1 changes); \
                 regenerate it with `fzb envs generate --task {}`",
                header.format, header.task
            ));
        }
        let env: Environment =
            serde_json::from_str(text).map_err(|e| format!("not an environment file: {e}"))?;
        if env.agents.is_empty() {
            return Err("the environment has no agent".into());
        }
        crate::limits::env_size(env.agents.len(), env.obstacles.len() + env.hazards.len())?;
        let finite = |p: &[f64; 3]| p.iter().all(|x| x.is_finite());
        let ok =
            env.agents.iter().all(|a| {
                finite(&a.position) && a.yaw.is_finite() && a.pitch.is_finite() && a.speed.is_finite()
            }) && env.obstacles.iter().all(|o| {
                finite(&o.position) && finite(&o.velocity) && o.radius.is_finite() && o.radius > 0.0
            }) && env.hazards.iter().all(|h| finite(&h.position) && h.strength.is_finite())
                && env.goal.as_ref().is_none_or(finite)
                && env.min_speed.is_finite()
                && (0.0..=MAX_SPEED).contains(&env.min_speed);
        if !ok {
            return Err("the environment has a non-finite or invalid number".into());
        }
        Ok(env)
    }

    /// Compact JSON, one line (the committed sets are ~1,000 files).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("environments serialise") + "\n"
    }
}

/// The seed of environment `index` of `task` in a set generated from `seed`.
fn env_seed(seed: u64, task: &Task, index: usize) -> u64 {
    // FNV-1a over the task name, mixed with the set seed and the index: stable across versions.
    let mut h: u64 = 0xcbf29ce484222325;
    for b in task.name().bytes() {
        h = (h ^ b as u64).wrapping_mul(0x100000001b3);
    }
    h ^ seed.wrapping_mul(0x9e3779b97f4a7c15) ^ (index as u64).wrapping_mul(0xbf58476d1ce4e5b9)
}

fn uniform(rng: &mut ChaCha8Rng, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo { rng.random_range(lo..=hi) } else { lo }
}

fn count(rng: &mut ChaCha8Rng, (lo, hi): (usize, usize)) -> usize {
    if hi > lo { rng.random_range(lo..=hi) } else { lo }
}

/// A uniform random point within `radius` of `center` (a disc in 2-D, a ball in 3-D).
fn in_ball(rng: &mut ChaCha8Rng, dim: Dim, center: [f64; 3], radius: f64) -> [f64; 3] {
    loop {
        let p = [
            rng.random_range(-1.0..=1.0),
            rng.random_range(-1.0..=1.0),
            if dim == Dim::D3 { rng.random_range(-1.0..=1.0) } else { 0.0 },
        ];
        if p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 1.0 {
            return [center[0] + radius * p[0], center[1] + radius * p[1], center[2] + radius * p[2]];
        }
    }
}

/// A uniform random unit vector (a circle in 2-D, a sphere in 3-D).
fn direction(rng: &mut ChaCha8Rng, dim: Dim) -> [f64; 3] {
    loop {
        let p = in_ball(rng, dim, [0.0; 3], 1.0);
        let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if n > 1e-3 {
            return [p[0] / n, p[1] / n, p[2] / n];
        }
    }
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Generates environment `index` of `task` from set seed `seed` (appendix B).
pub fn generate(task: &Task, seed: u64, index: usize) -> Environment {
    let p: Params = task.params();
    let dim = task.dim;
    let env_seed = env_seed(seed, task, index);
    let mut rng = ChaCha8Rng::seed_from_u64(env_seed);
    // Agents, at least `min_agent_separation` apart.
    let n_agents = count(&mut rng, p.agents);
    let mut agents: Vec<AgentStart> = Vec::new();
    for _ in 0..n_agents {
        for _ in 0..PLACEMENT_ATTEMPTS {
            let position = in_ball(&mut rng, dim, [0.0; 3], p.agent_radius);
            if agents.iter().all(|a| dist(a.position, position) >= p.min_agent_separation) {
                let yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                let speed =
                    if p.max_initial_speed > 0.0 { rng.random_range(0.0..=p.max_initial_speed) } else { 0.0 };
                agents.push(AgentStart { position, yaw, pitch: 0.0, speed });
                break;
            }
        }
    }
    let n = agents.len() as f64;
    let centroid = [0, 1, 2].map(|k| agents.iter().map(|a| a.position[k]).sum::<f64>() / n);
    let goal = p.goal_distance.map(|range| {
        let d = uniform(&mut rng, range);
        let u = direction(&mut rng, dim);
        [centroid[0] + d * u[0], centroid[1] + d * u[1], centroid[2] + d * u[2]]
    });
    // Obstacles and hazards surround the agents and the goal: centred between them.
    let center = match goal {
        Some(g) => [0, 1, 2].map(|k| (centroid[k] + g[k]) / 2.0),
        None => centroid,
    };
    let n_obstacles = count(&mut rng, p.obstacles);
    let mut obstacles: Vec<Obstacle> = Vec::new();
    for _ in 0..n_obstacles {
        for _ in 0..PLACEMENT_ATTEMPTS {
            let radius = uniform(&mut rng, p.obstacle_size) / 2.0;
            let position = in_ball(&mut rng, dim, center, p.obstacle_radius);
            let clear_of_agents =
                agents.iter().all(|a| dist(a.position, position) - radius >= p.min_obstacle_agent);
            let clear_of_others = obstacles
                .iter()
                .all(|o| dist(o.position, position) - radius - o.radius >= p.min_obstacle_separation);
            let clear_of_goal =
                goal.is_none_or(|g| dist(g, position) - radius >= GOAL_RADIUS + GOAL_CLEARANCE);
            if clear_of_agents && clear_of_others && clear_of_goal {
                let velocity = if p.obstacle_speed > 0.0 {
                    let s = rng.random_range(0.0..=p.obstacle_speed);
                    direction(&mut rng, dim).map(|c| c * s)
                } else {
                    [0.0; 3]
                };
                obstacles.push(Obstacle { position, radius, velocity, wander: true });
                break;
            }
        }
    }
    let n_hazards = count(&mut rng, p.hazards);
    let mut hazards: Vec<Hazard> = Vec::new();
    for _ in 0..n_hazards {
        for _ in 0..PLACEMENT_ATTEMPTS {
            let position = in_ball(&mut rng, dim, center, p.hazard_radius);
            let clear_of_agents = agents.iter().all(|a| dist(a.position, position) >= p.min_hazard_agent);
            let clear_of_others =
                hazards.iter().all(|h| dist(h.position, position) >= p.min_hazard_separation);
            if clear_of_agents && clear_of_others {
                let strength = uniform(&mut rng, p.hazard_strength);
                hazards.push(Hazard { position, strength });
                break;
            }
        }
    }
    // Calibration v2: obstacles crossing the way from the start to the goal.
    if let Some(g) = goal {
        let length = dist(centroid, g);
        for _ in 0..p.interceptors {
            for _ in 0..PLACEMENT_ATTEMPTS {
                let f = uniform(&mut rng, INTERCEPT_FRACTION);
                let target = [0, 1, 2].map(|k| centroid[k] + f * (g[k] - centroid[k]));
                let speed = uniform(&mut rng, p.interceptor_speed);
                let u = direction(&mut rng, dim);
                let travel = speed * (INTERCEPT_LEAD + f * length / MAX_SPEED);
                let position = [0, 1, 2].map(|k| target[k] + travel * u[k]);
                let radius = uniform(&mut rng, p.obstacle_size) / 2.0;
                let clear_of_agents =
                    agents.iter().all(|a| dist(a.position, position) - radius >= p.min_obstacle_agent);
                let clear_of_goal = dist(g, position) - radius >= GOAL_RADIUS + GOAL_CLEARANCE;
                if clear_of_agents && clear_of_goal {
                    let velocity = u.map(|c| -c * speed);
                    obstacles.push(Obstacle { position, radius, velocity, wander: false });
                    break;
                }
            }
        }
    } else {
        // Calibration v3: obstacles crossing the start of a team that has no goal.
        for _ in 0..p.interceptors {
            for _ in 0..PLACEMENT_ATTEMPTS {
                let target = in_ball(&mut rng, dim, centroid, TEAM_INTERCEPT_RADIUS);
                let steps = uniform(&mut rng, TEAM_INTERCEPT_STEPS);
                let speed = uniform(&mut rng, p.interceptor_speed);
                let u = direction(&mut rng, dim);
                let position = [0, 1, 2].map(|k| target[k] + speed * steps * u[k]);
                let radius = uniform(&mut rng, p.obstacle_size) / 2.0;
                if agents.iter().all(|a| dist(a.position, position) - radius >= p.min_obstacle_agent) {
                    let velocity = u.map(|c| -c * speed);
                    obstacles.push(Obstacle { position, radius, velocity, wander: false });
                    break;
                }
            }
        }
    }
    // Seed §6.1: an obstacle moving straight towards the agents' initial position.
    if p.chaser {
        let u = direction(&mut rng, dim);
        let position = [0, 1, 2].map(|k| centroid[k] + CHASER_DISTANCE * u[k]);
        let velocity = u.map(|c| -c * CHASER_SPEED);
        obstacles.push(Obstacle { position, radius: CHASER_RADIUS, velocity, wander: false });
    }
    // Stored to 1e-4 (a ten-thousandth of a unit): files stay small and reproduce exactly.
    let r = |x: f64| (x * 1e4).round() / 1e4;
    let rp = |p: [f64; 3]| p.map(r);
    for a in &mut agents {
        (a.position, a.yaw, a.speed) = (rp(a.position), r(a.yaw), r(a.speed));
    }
    for o in &mut obstacles {
        (o.position, o.radius, o.velocity) = (rp(o.position), r(o.radius), rp(o.velocity));
    }
    for h in &mut hazards {
        (h.position, h.strength) = (rp(h.position), r(h.strength));
    }
    Environment {
        format: ENV_FORMAT,
        name: format!("{}-{index:02}", task.name()),
        task: *task,
        seed: env_seed,
        agents,
        obstacles,
        hazards,
        goal: goal.map(rp),
        min_speed: p.min_speed,
    }
}

/// Which environments of a set of [`ENVIRONMENTS`] a fold uses (seed §6.1): fold `k` tests on
/// fold `k`, validates on fold `k + 1` (mod 10) and trains on the other eight.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Subset {
    Train,
    Validation,
    Test,
    All,
}

impl Subset {
    pub fn parse(s: &str) -> Result<Subset, String> {
        Ok(match s {
            "train" => Subset::Train,
            "validation" => Subset::Validation,
            "test" => Subset::Test,
            "all" => Subset::All,
            _ => return Err(format!("unknown set `{s}`: train, validation, test or all")),
        })
    }
}

/// Indices of the environments of `subset` in fold `fold`.
pub fn fold_indices(fold: usize, subset: Subset) -> Vec<usize> {
    let folds = ENVIRONMENTS / FOLD_SIZE;
    let test = fold % folds;
    let validation = (fold + 1) % folds;
    (0..ENVIRONMENTS)
        .filter(|i| {
            let f = i / FOLD_SIZE;
            match subset {
                Subset::All => true,
                Subset::Test => f == test,
                Subset::Validation => f == validation,
                Subset::Train => f != test && f != validation,
            }
        })
        .collect()
}
