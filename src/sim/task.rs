//! The navigation tasks of seed ch. 4: which primitive tasks a composite task is made of, its
//! dimension, and the environment parameters of appendix B.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::constants::{
    CA_SURVIVAL_REWARD, FLOCKING_SURVIVAL_REWARD, INTERCEPTOR_SPEED, INTERCEPTORS, INTERCEPTORS_CA_GS_RA_3D,
    MIN_AGENT_SPEED, TEAM_INTERCEPTORS, TEAM_MAX_INITIAL_SPEED,
};

/// 2-D or 3-D world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dim {
    D2,
    D3,
}

impl Dim {
    pub fn suffix(self) -> &'static str {
        match self {
            Dim::D2 => "2d",
            Dim::D3 => "3d",
        }
    }
}

/// The six primitive tasks of seed ch. 4 (table 4.1). Each sensor belongs to one (the
/// [`SENSORS`](super::wiring::SENSORS) table), and each reward term of table 6.2 is one's: the
/// "reward role" of an RL module is the primitive task whose sensors it reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PrimitiveTask {
    CollisionAvoidance,
    GoalSeek,
    Runaway,
    Alignment,
    Cohesion,
    Separation,
}

/// The primitive tasks a task is made of (eq. 4.1: its reward is their sum).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Parts {
    pub ca: bool,
    pub gs: bool,
    pub ra: bool,
    pub alignment: bool,
    pub cohesion: bool,
    pub separation: bool,
}

impl Parts {
    /// Tasks with a team (any of the FLOCKING primitives).
    pub fn multi_agent(self) -> bool {
        self.alignment || self.cohesion || self.separation
    }

    /// Whether the task includes primitive task `p`.
    pub fn has(self, p: PrimitiveTask) -> bool {
        match p {
            PrimitiveTask::CollisionAvoidance => self.ca,
            PrimitiveTask::GoalSeek => self.gs,
            PrimitiveTask::Runaway => self.ra,
            PrimitiveTask::Alignment => self.alignment,
            PrimitiveTask::Cohesion => self.cohesion,
            PrimitiveTask::Separation => self.separation,
        }
    }
}

/// The twelve tasks of seed ch. 4, without their dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TaskKind {
    Ca,
    Gs,
    Ra,
    Alignment,
    Cohesion,
    Separation,
    CaGs,
    CaGsRa,
    Flocking,
    FlockingCa,
    FlockingCaGs,
    FlockingCaGsRa,
}

/// One row of the task table: a task's name, its parts, and the rewards it adds to its parts'.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskDef {
    pub kind: TaskKind,
    /// The base name, e.g. `ca-gs`.
    pub name: &'static str,
    pub parts: Parts,
    /// The primitive task a single-primitive task is (`None` for composite tasks).
    pub primitive: Option<PrimitiveTask>,
    /// Reward per step survived (seed §6.3: COLLISIONAVOIDANCE 0.1, FLOCKING 0.09; FLOCKING-CA
    /// too, which has no goal: table C.8's means are positive, so the seed gave it there).
    pub survival_reward: f64,
}

const fn parts(ca: bool, gs: bool, ra: bool, flock: (bool, bool, bool)) -> Parts {
    Parts { ca, gs, ra, alignment: flock.0, cohesion: flock.1, separation: flock.2 }
}

const NO_FLOCK: (bool, bool, bool) = (false, false, false);
const FLOCK: (bool, bool, bool) = (true, true, true);

const fn row(
    kind: TaskKind,
    name: &'static str,
    parts: Parts,
    primitive: Option<PrimitiveTask>,
    survival_reward: f64,
) -> TaskDef {
    TaskDef { kind, name, parts, primitive, survival_reward }
}

/// Every task, in the order of seed ch. 4.
pub const TASKS: &[TaskDef] = &[
    row(
        TaskKind::Ca,
        "ca",
        parts(true, false, false, NO_FLOCK),
        Some(PrimitiveTask::CollisionAvoidance),
        CA_SURVIVAL_REWARD,
    ),
    row(TaskKind::Gs, "gs", parts(false, true, false, NO_FLOCK), Some(PrimitiveTask::GoalSeek), 0.0),
    row(TaskKind::Ra, "ra", parts(false, false, true, NO_FLOCK), Some(PrimitiveTask::Runaway), 0.0),
    row(
        TaskKind::Alignment,
        "alignment",
        parts(false, false, false, (true, false, false)),
        Some(PrimitiveTask::Alignment),
        0.0,
    ),
    row(
        TaskKind::Cohesion,
        "cohesion",
        parts(false, false, false, (false, true, false)),
        Some(PrimitiveTask::Cohesion),
        0.0,
    ),
    row(
        TaskKind::Separation,
        "separation",
        parts(false, false, false, (false, false, true)),
        Some(PrimitiveTask::Separation),
        0.0,
    ),
    row(TaskKind::CaGs, "ca-gs", parts(true, true, false, NO_FLOCK), None, 0.0),
    row(TaskKind::CaGsRa, "ca-gs-ra", parts(true, true, true, NO_FLOCK), None, 0.0),
    row(TaskKind::Flocking, "flocking", parts(false, false, false, FLOCK), None, FLOCKING_SURVIVAL_REWARD),
    row(
        TaskKind::FlockingCa,
        "flocking-ca",
        parts(true, false, false, FLOCK),
        None,
        FLOCKING_SURVIVAL_REWARD,
    ),
    row(TaskKind::FlockingCaGs, "flocking-ca-gs", parts(true, true, false, FLOCK), None, 0.0),
    row(TaskKind::FlockingCaGsRa, "flocking-ca-gs-ra", parts(true, true, true, FLOCK), None, 0.0),
];

/// A task in a dimension, e.g. `ca-gs-2d`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Task {
    pub kind: TaskKind,
    pub dim: Dim,
}

impl TaskKind {
    /// This task's row of [`TASKS`].
    pub fn def(self) -> &'static TaskDef {
        TASKS.iter().find(|d| d.kind == self).expect("every task kind has a row")
    }
}

impl Task {
    /// Parses `ca-gs-2d` and the like.
    pub fn parse(name: &str) -> Result<Task, String> {
        let (base, dim) = if let Some(b) = name.strip_suffix("-2d") {
            (b, Dim::D2)
        } else if let Some(b) = name.strip_suffix("-3d") {
            (b, Dim::D3)
        } else {
            return Err(format!("task `{name}` needs a dimension: `{name}-2d` or `{name}-3d`"));
        };
        TASKS.iter().find(|d| d.name == base).map(|d| Task { kind: d.kind, dim }).ok_or_else(|| {
            let names: Vec<&str> = TASKS.iter().map(|d| d.name).collect();
            format!("unknown task `{base}`; the tasks are {} (each with -2d or -3d)", names.join(", "))
        })
    }

    /// Every task in both dimensions.
    pub fn all() -> Vec<Task> {
        let mut out = Vec::new();
        for d in TASKS {
            for dim in [Dim::D2, Dim::D3] {
                out.push(Task { kind: d.kind, dim });
            }
        }
        out
    }

    pub fn def(&self) -> &'static TaskDef {
        self.kind.def()
    }

    /// The base name, e.g. `ca-gs`.
    pub fn base(&self) -> &'static str {
        self.def().name
    }

    pub fn parts(&self) -> Parts {
        self.def().parts
    }

    pub fn name(&self) -> String {
        format!("{}-{}", self.base(), self.dim.suffix())
    }

    /// Appendix B's generation parameters for this task and dimension.
    pub fn params(&self) -> Params {
        params(self.kind, self.dim)
    }
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())
    }
}

/// Environment files name their task (`"task": "ca-gs-2d"`).
impl Serialize for Task {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

impl<'de> Deserialize<'de> for Task {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Task, D::Error> {
        let name = String::deserialize(d)?;
        Task::parse(&name).map_err(serde::de::Error::custom)
    }
}

/// An inclusive range of counts or values.
pub type Range = (f64, f64);

/// How to generate one environment (seed appendix B). Object sizes are diameters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    pub agents: (usize, usize),
    /// Agents start uniformly within this radius of the origin.
    pub agent_radius: f64,
    pub min_agent_separation: f64,
    /// Each agent's initial speed is uniform in `[0, this]`.
    pub max_initial_speed: f64,
    pub goal_distance: Option<Range>,
    pub obstacles: (usize, usize),
    pub obstacle_size: Range,
    /// Obstacles lie within this radius of the middle of start and goal.
    pub obstacle_radius: f64,
    pub min_obstacle_agent: f64,
    pub min_obstacle_separation: f64,
    /// Obstacles wander, initial speed uniform in `[0, this]` (COLLISIONAVOIDANCE).
    pub obstacle_speed: f64,
    pub hazards: (usize, usize),
    pub hazard_strength: Range,
    pub hazard_radius: f64,
    pub min_hazard_agent: f64,
    pub min_hazard_separation: f64,
    /// Agents never slow below this (seed §6.1, FLOCKING tasks).
    pub min_speed: f64,
    /// Add an obstacle moving towards the agents' initial position (seed §6.1).
    pub chaser: bool,
    /// Obstacles crossing the way to the goal (calibration v2, docs/simulator.md): each moves
    /// straight at a speed in `interceptor_speed` towards a point of the start–goal segment,
    /// timed to get there when an agent cruising at full speed would; in a task without a goal
    /// (FLOCKING-CA, calibration v3) towards a point near the team's start (`TEAM_INTERCEPT_*`).
    pub interceptors: usize,
    pub interceptor_speed: Range,
}

/// A single agent starting within 5 units of the origin.
fn one() -> Params {
    Params { agents: (1, 1), agent_radius: 5.0, ..Params::default() }
}

/// A team of `agents` starting within `radius`, at least 5 apart.
/// Seed §6.1's changes for the FLOCKING tasks are part of every team's parameters.
fn team(agents: (usize, usize), radius: f64) -> Params {
    Params {
        agents,
        agent_radius: radius,
        min_agent_separation: 5.0,
        max_initial_speed: TEAM_MAX_INITIAL_SPEED,
        min_speed: MIN_AGENT_SPEED,
        chaser: true,
        ..Params::default()
    }
}

/// Table B.4 (CA-GS), which B.5 (CA-GS-RA) extends with hazards.
fn ca_gs(dim: Dim) -> Params {
    Params {
        goal_distance: Some((30.0, 60.0)),
        obstacles: dim.pick((6, 12), (20, 40)),
        obstacle_size: (5.0, 10.0),
        obstacle_radius: 40.0,
        min_obstacle_agent: 8.0,
        min_obstacle_separation: 4.5,
        interceptors: INTERCEPTORS,
        interceptor_speed: INTERCEPTOR_SPEED,
        ..one()
    }
}

/// Table B.8 (FLOCKING-CA-GS), which B.9 (FLOCKING-CA-GS-RA) extends; `obstacles` differs.
fn flocking_ca_gs(dim: Dim, obstacles: (usize, usize)) -> Params {
    Params {
        goal_distance: Some((125.0, 150.0)),
        obstacles,
        obstacle_size: (3.0, 8.0),
        obstacle_radius: 150.0,
        min_obstacle_agent: 8.0,
        min_obstacle_separation: 12.0,
        ..team(dim.pick((4, 6), (4, 8)), 15.0)
    }
}

impl Dim {
    /// `d2` in 2-D, `d3` in 3-D.
    pub fn pick<T>(self, d2: T, d3: T) -> T {
        match self {
            Dim::D2 => d2,
            Dim::D3 => d3,
        }
    }
}

/// Appendix B, one row per task.
fn params(kind: TaskKind, dim: Dim) -> Params {
    match kind {
        // Table B.1.
        TaskKind::Ca => Params {
            max_initial_speed: 0.2,
            obstacles: dim.pick((100, 125), (200, 250)),
            obstacle_size: dim.pick((5.0, 10.0), (5.0, 15.0)),
            obstacle_radius: dim.pick(150.0, 125.0),
            min_obstacle_agent: 8.0,
            min_obstacle_separation: dim.pick(3.0, 2.0),
            obstacle_speed: 0.1,
            ..one()
        },
        // Table B.2.
        TaskKind::Gs => Params { goal_distance: Some((40.0, 80.0)), ..one() },
        // Table B.3.
        TaskKind::Ra => Params {
            hazards: dim.pick((1, 2), (1, 3)),
            hazard_strength: dim.pick((10.0, 15.0), (5.0, 15.0)),
            hazard_radius: 25.0,
            min_hazard_agent: 4.0,
            min_hazard_separation: 10.0,
            ..one()
        },
        // Table B.4.
        TaskKind::CaGs => ca_gs(dim),
        // Table B.5.
        TaskKind::CaGsRa => Params {
            hazards: dim.pick((2, 4), (4, 8)),
            hazard_strength: (1.0, 5.0),
            hazard_radius: 40.0,
            min_hazard_agent: 4.0,
            min_hazard_separation: 4.0,
            interceptors: dim.pick(INTERCEPTORS, INTERCEPTORS_CA_GS_RA_3D),
            ..ca_gs(dim)
        },
        // Table B.6; appendix B has no tables for the three flocking primitives: they use B.6.
        TaskKind::Flocking | TaskKind::Alignment | TaskKind::Cohesion | TaskKind::Separation => {
            team((4, 8), 10.0)
        }
        // Table B.7 (2-D only in the seed; 3-D takes B.8's 3-D obstacle count).
        TaskKind::FlockingCa => Params {
            obstacles: dim.pick((100, 125), (150, 200)),
            obstacle_size: (3.0, 8.0),
            obstacle_radius: 200.0,
            min_obstacle_agent: 8.0,
            min_obstacle_separation: 12.0,
            interceptors: TEAM_INTERCEPTORS,
            interceptor_speed: INTERCEPTOR_SPEED,
            ..team((5, 8), 15.0)
        },
        // Table B.8.
        TaskKind::FlockingCaGs => flocking_ca_gs(dim, dim.pick((50, 70), (150, 200))),
        // Table B.9.
        TaskKind::FlockingCaGsRa => Params {
            hazards: dim.pick((10, 14), (20, 30)),
            hazard_strength: (1.0, 5.0),
            hazard_radius: 150.0,
            min_hazard_agent: 4.0,
            min_hazard_separation: 4.0,
            ..flocking_ca_gs(dim, dim.pick((60, 80), (150, 200)))
        },
    }
}
