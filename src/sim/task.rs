//! The navigation tasks of seed ch. 4: which primitive tasks a composite task is made of, its
//! dimension, and the environment parameters of appendix B.

use std::fmt;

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
}

/// A task in a dimension, e.g. `ca-gs-2d`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Task {
    /// The base name, e.g. `ca-gs`.
    pub base: &'static str,
    pub dim: Dim,
    pub parts: Parts,
}

/// Every base task name with its parts, in the order of seed ch. 4.
pub const TASKS: &[(&str, Parts)] = &[
    ("ca", Parts { ca: true, gs: false, ra: false, alignment: false, cohesion: false, separation: false }),
    ("gs", Parts { ca: false, gs: true, ra: false, alignment: false, cohesion: false, separation: false }),
    ("ra", Parts { ca: false, gs: false, ra: true, alignment: false, cohesion: false, separation: false }),
    (
        "alignment",
        Parts { ca: false, gs: false, ra: false, alignment: true, cohesion: false, separation: false },
    ),
    (
        "cohesion",
        Parts { ca: false, gs: false, ra: false, alignment: false, cohesion: true, separation: false },
    ),
    (
        "separation",
        Parts { ca: false, gs: false, ra: false, alignment: false, cohesion: false, separation: true },
    ),
    ("ca-gs", Parts { ca: true, gs: true, ra: false, alignment: false, cohesion: false, separation: false }),
    (
        "ca-gs-ra",
        Parts { ca: true, gs: true, ra: true, alignment: false, cohesion: false, separation: false },
    ),
    (
        "flocking",
        Parts { ca: false, gs: false, ra: false, alignment: true, cohesion: true, separation: true },
    ),
    (
        "flocking-ca",
        Parts { ca: true, gs: false, ra: false, alignment: true, cohesion: true, separation: true },
    ),
    (
        "flocking-ca-gs",
        Parts { ca: true, gs: true, ra: false, alignment: true, cohesion: true, separation: true },
    ),
    (
        "flocking-ca-gs-ra",
        Parts { ca: true, gs: true, ra: true, alignment: true, cohesion: true, separation: true },
    ),
];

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
        TASKS
            .iter()
            .find(|(n, _)| *n == base)
            .map(|(n, parts)| Task { base: n, dim, parts: *parts })
            .ok_or_else(|| {
                let names: Vec<&str> = TASKS.iter().map(|(n, _)| *n).collect();
                format!("unknown task `{base}`; the tasks are {} (each with -2d or -3d)", names.join(", "))
            })
    }

    /// Every task in both dimensions.
    pub fn all() -> Vec<Task> {
        let mut out = Vec::new();
        for (base, parts) in TASKS {
            for dim in [Dim::D2, Dim::D3] {
                out.push(Task { base, dim, parts: *parts });
            }
        }
        out
    }

    pub fn name(&self) -> String {
        format!("{}-{}", self.base, self.dim.suffix())
    }

    /// Appendix B's generation parameters for this task and dimension.
    pub fn params(&self) -> Params {
        params(self.base, self.dim)
    }
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name())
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
}

fn params(base: &str, dim: Dim) -> Params {
    let d3 = dim == Dim::D3;
    let pick = |a: (usize, usize), b: (usize, usize)| if d3 { b } else { a };
    let one = Params { agents: (1, 1), agent_radius: 5.0, ..Params::default() };
    let team = |agents: (usize, usize), radius: f64| Params {
        agents,
        agent_radius: radius,
        min_agent_separation: 5.0,
        ..Params::default()
    };
    match base {
        // Table B.1.
        "ca" => Params {
            max_initial_speed: 0.2,
            obstacles: pick((100, 125), (200, 250)),
            obstacle_size: if d3 { (5.0, 15.0) } else { (5.0, 10.0) },
            obstacle_radius: if d3 { 125.0 } else { 150.0 },
            min_obstacle_agent: 8.0,
            min_obstacle_separation: if d3 { 2.0 } else { 3.0 },
            obstacle_speed: 0.1,
            ..one
        },
        // Table B.2.
        "gs" => Params { goal_distance: Some((40.0, 80.0)), ..one },
        // Table B.3.
        "ra" => Params {
            hazards: pick((1, 2), (1, 3)),
            hazard_strength: if d3 { (5.0, 15.0) } else { (10.0, 15.0) },
            hazard_radius: 25.0,
            min_hazard_agent: 4.0,
            min_hazard_separation: 10.0,
            ..one
        },
        // Table B.4, and B.5 adds hazards.
        "ca-gs" | "ca-gs-ra" => {
            let mut p = Params {
                goal_distance: Some((30.0, 60.0)),
                obstacles: pick((6, 12), (20, 40)),
                obstacle_size: (5.0, 10.0),
                obstacle_radius: 40.0,
                min_obstacle_agent: 8.0,
                min_obstacle_separation: 4.5,
                ..one
            };
            if base == "ca-gs-ra" {
                p.hazards = pick((2, 4), (4, 8));
                p.hazard_strength = (1.0, 5.0);
                p.hazard_radius = 40.0;
                p.min_hazard_agent = 4.0;
                p.min_hazard_separation = 4.0;
            }
            p
        }
        // Table B.6 (also used for the three flocking primitives, which appendix B omits).
        "flocking" | "alignment" | "cohesion" | "separation" => team((4, 8), 10.0),
        // Table B.7 (2-D only in the seed; 3-D takes B.8's 3-D obstacle count).
        "flocking-ca" => Params {
            obstacles: pick((100, 125), (150, 200)),
            obstacle_size: (3.0, 8.0),
            obstacle_radius: 200.0,
            min_obstacle_agent: 8.0,
            min_obstacle_separation: 12.0,
            ..team((5, 8), 15.0)
        },
        // Tables B.8 and B.9.
        _ => {
            let ra = base == "flocking-ca-gs-ra";
            let mut p = Params {
                goal_distance: Some((125.0, 150.0)),
                obstacles: match (ra, d3) {
                    (_, true) => (150, 200),
                    (false, false) => (50, 70),
                    (true, false) => (60, 80),
                },
                obstacle_size: (3.0, 8.0),
                obstacle_radius: 150.0,
                min_obstacle_agent: 8.0,
                min_obstacle_separation: 12.0,
                ..team(pick((4, 6), (4, 8)), 15.0)
            };
            if ra {
                p.hazards = pick((10, 14), (20, 30));
                p.hazard_strength = (1.0, 5.0);
                p.hazard_radius = 150.0;
                p.min_hazard_agent = 4.0;
                p.min_hazard_separation = 4.0;
            }
            p
        }
    }
}
