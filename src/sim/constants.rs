//! Every constant of the simulator the seed leaves open, in one place (docs/simulator.md says
//! why each has its value). Distances are in world units, times in steps.

/// Episode length (seed §6.1).
pub const MAX_STEPS: usize = 1500;

/// Top speed, units per step.
pub const MAX_SPEED: f64 = 1.0;
/// Change of speed per step at `steer_speed = ±1`.
pub const MAX_ACCEL: f64 = 0.05;
/// Change of yaw (and of pitch) per step at `steer_yaw = ±1`, radians (15°).
pub const MAX_TURN: f64 = std::f64::consts::PI / 12.0;
/// Pitch is kept inside ±this, radians (80°), so the heading frame stays defined.
pub const MAX_PITCH: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// Agents are spheres of this radius.
pub const AGENT_RADIUS: f64 = 0.5;
/// A single agent reaches the goal within this distance of its centre.
pub const GOAL_RADIUS: f64 = 2.0;
/// A team reaches the goal when its mean position is within this distance (seed §6.3).
pub const TEAM_GOAL_RADIUS: f64 = 8.0;

/// Obstacles and agents farther than this are not sensed for collisions.
pub const SENSOR_RANGE: f64 = 30.0;
/// A "collision" is predicted when the course comes within this clearance of a body's surface:
/// without a margin a course that grazes an obstacle reads as no collision at all.
pub const COLLISION_MARGIN: f64 = 1.5;
/// `time_to_collision` = predicted steps / this, clamped to 1.
pub const COLLISION_HORIZON: f64 = 20.0;
/// `goal_time` = distance / speed / this, clamped to 1.
pub const GOAL_HORIZON: f64 = 100.0;
/// `team_time` = distance to the team's mean position / speed / this, clamped to 1.
pub const TEAM_HORIZON: f64 = 20.0;
/// `team_time` assumes at least this speed: a stopped agent next to its team is "there", not
/// "infinitely far" (with the raw speed, a slow agent would rush at its teammates).
pub const TEAM_ARRIVAL_SPEED: f64 = 0.25;
/// Below this speed no arrival or collision is predicted (times are 1).
pub const MIN_SPEED: f64 = 1e-6;

/// Hazards farther than this exert no force.
pub const HAZARD_RANGE: f64 = 25.0;
/// A hazard of strength `s` at distance `d` pushes with `s / max(d, 1)²`; the summed force's
/// magnitude is divided by this and clamped to 1 (`runaway_strength`).
pub const HAZARD_FORCE_MAX: f64 = 1.0;
/// Teammates closer than this push (`separation_strength`), linearly more the closer.
pub const SAFE_DISTANCE: f64 = 5.0;

/// Normalisation of distances in the rewards of table 6.2.
pub const GOAL_DISTANCE_MAX: f64 = 100.0;
pub const TEAM_DISTANCE_MAX: f64 = 20.0;

/// Rewards (seed table 6.2, §6.3).
pub const COLLISION_REWARD: f64 = -150.0;
pub const GOAL_REWARD: f64 = 150.0;
pub const GOAL_DISTANCE_PENALTY: f64 = 0.03;
pub const RUNAWAY_PENALTY: f64 = 0.06;
pub const ALIGNMENT_PENALTY: f64 = 0.02;
pub const COHESION_PENALTY: f64 = 0.04;
pub const SEPARATION_PENALTY: f64 = 0.02;
pub const CA_SURVIVAL_REWARD: f64 = 0.1;
pub const FLOCKING_SURVIVAL_REWARD: f64 = 0.09;

/// Wandering obstacles (COLLISIONAVOIDANCE task) turn by at most this per step, radians.
pub const WANDER_TURN: f64 = 0.1;
/// An obstacle keeps at least this free distance from the goal.
pub const GOAL_CLEARANCE: f64 = 4.0;
/// Attempts to place one object before it is left out.
pub const PLACEMENT_ATTEMPTS: usize = 200;

/// Seed §6.1's changes to the FLOCKING tasks (every task with a team): agents start with a
/// random speed up to appendix B's "max agent initial velocity" (0.2), never slow below
/// `MIN_AGENT_SPEED`, and one obstacle starts `CHASER_DISTANCE` from the agents' initial mean
/// position, moving straight towards it at `CHASER_SPEED`.
pub const TEAM_MAX_INITIAL_SPEED: f64 = 0.2;
pub const MIN_AGENT_SPEED: f64 = 0.1;
pub const CHASER_DISTANCE: f64 = 60.0;
pub const CHASER_SPEED: f64 = 0.3;
/// Radius of that obstacle (size 10: the largest of table B.1's 2-D obstacles).
pub const CHASER_RADIUS: f64 = 5.0;

/// Calibration v2 (docs/simulator.md): CA-GS and CA-GS-RA get this many obstacles crossing the
/// agent's way to the goal, moving straight at a speed in `INTERCEPTOR_SPEED`, each aimed at a
/// point a fraction in `INTERCEPT_FRACTION` of the way from the start to the goal and timed to
/// reach it when an agent would that accelerates for `INTERCEPT_LEAD` steps, then cruises at
/// full speed. Without them the obstacles stand still and collision avoidance is rarely needed.
pub const INTERCEPTORS: usize = 2;
/// Calibration v4: CA-GS-RA 3-D gets one more, so that a constant root policy is 10 points
/// below the hand-written hierarchy (with two, both reach the goal in 39–40 of 40).
pub const INTERCEPTORS_CA_GS_RA_3D: usize = 3;
pub const INTERCEPTOR_SPEED: (f64, f64) = (0.2, 0.4);
pub const INTERCEPT_FRACTION: (f64, f64) = (0.2, 0.8);
pub const INTERCEPT_LEAD: f64 = 12.0;

/// Calibration v3 (docs/simulator.md): FLOCKING-CA, which has no goal, gets this many
/// obstacles crossing the team's start: each moves straight at a speed in
/// `INTERCEPTOR_SPEED` towards a point within `TEAM_INTERCEPT_RADIUS` of the team's initial mean
/// position (table B.7's agent initial position radius), reaching it after a number of steps
/// uniform in `TEAM_INTERCEPT_STEPS`, while the team is still forming. Without them the team
/// leaves table B.7's sparse obstacle field having met few obstacles, and a constant root
/// policy that keeps collision avoidance high is as good as any.
pub const TEAM_INTERCEPTORS: usize = 3;
pub const TEAM_INTERCEPT_RADIUS: f64 = 15.0;
pub const TEAM_INTERCEPT_STEPS: (f64, f64) = (40.0, 200.0);

/// Seed of the committed environment sets (`data/envs`).
pub const DEFAULT_SEED: u64 = 2009;
/// Environments per task, in folds of [`FOLD_SIZE`] (seed §6.1).
pub const ENVIRONMENTS: usize = 40;
pub const FOLD_SIZE: usize = 4;
