//! The kinematic world: agents, obstacles, hazards and a goal; the egocentric sensors of table
//! 4.1; one synchronous time step; the rewards of table 6.2 and §6.3.
//!
//! Conventions (docs/stdlib.md, docs/simulator.md): world x east, y north, z up; an agent's yaw
//! is counter-clockwise from +x, pitch positive up; egocentric directions Θ are positive to the
//! agent's right, Φ positive up. 2-D worlds keep every z at 0.

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::constants::*;
use super::env::Environment;
use super::task::{Dim, PrimitiveTask, Task};
use super::wiring::{SENSOR_COUNT, Sensors, first_sensor};

type V = Vector3<f64>;

#[derive(Clone, Debug)]
pub struct Agent {
    pub position: V,
    pub yaw: f64,
    pub pitch: f64,
    pub speed: f64,
}

impl Agent {
    pub fn forward(&self) -> V {
        V::new(self.pitch.cos() * self.yaw.cos(), self.pitch.cos() * self.yaw.sin(), self.pitch.sin())
    }

    pub fn velocity(&self) -> V {
        self.forward() * self.speed
    }

    /// Egocentric (Θ, Φ) of a world vector: Θ to the right positive, Φ up positive.
    pub fn direction_of(&self, d: &V) -> (f64, f64) {
        self.frame().direction_of(d)
    }

    /// The agent's heading frame and velocity (the trigonometry of one step, done once).
    pub fn frame(&self) -> Frame {
        let forward = self.forward();
        let right = V::new(self.yaw.sin(), -self.yaw.cos(), 0.0);
        Frame { forward, right, up: right.cross(&forward), velocity: forward * self.speed }
    }
}

/// An agent's heading frame (forward, right, up) and velocity: what every sensor and reward
/// term reads of its heading, computed once per agent per step ([`Agent::frame`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub forward: V,
    pub right: V,
    pub up: V,
    pub velocity: V,
}

impl Frame {
    /// Egocentric (Θ, Φ) of a world vector: Θ to the right positive, Φ up positive.
    pub fn direction_of(&self, d: &V) -> (f64, f64) {
        let (x, y, z) = (d.dot(&self.forward), d.dot(&self.right), d.dot(&self.up));
        if x == 0.0 && y == 0.0 && z == 0.0 {
            return (0.0, 0.0);
        }
        (y.atan2(x), z.atan2((x * x + y * y).sqrt()))
    }
}

#[derive(Clone, Debug)]
struct Body {
    position: V,
    velocity: V,
    radius: f64,
    wander: bool,
}

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Goal,
    Collision,
    Timeout,
}

impl Outcome {
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Goal => "goal",
            Outcome::Collision => "collision",
            Outcome::Timeout => "timeout",
        }
    }
}

pub struct World {
    pub task: Task,
    agents: Vec<Agent>,
    obstacles: Vec<Body>,
    hazards: Vec<(V, f64)>,
    pub goal: Option<V>,
    min_speed: f64,
    rng: ChaCha8Rng,
    /// Every agent's [`Frame`]: `frames[i] == agents[i].frame()` at all times (set where the
    /// agents move).
    frames: Vec<Frame>,
}

fn v(p: [f64; 3]) -> V {
    V::new(p[0], p[1], p[2])
}

fn clamp01(x: f64) -> f64 {
    x.clamp(0.0, 1.0)
}

impl World {
    pub fn new(task: Task, env: &Environment) -> World {
        let flat = |p: [f64; 3]| if task.dim == Dim::D2 { V::new(p[0], p[1], 0.0) } else { v(p) };
        let mut world = World {
            task,
            agents: env
                .agents
                .iter()
                .map(|a| Agent {
                    position: flat(a.position),
                    yaw: a.yaw,
                    pitch: if task.dim == Dim::D3 { a.pitch.clamp(-MAX_PITCH, MAX_PITCH) } else { 0.0 },
                    speed: a.speed.clamp(env.min_speed, MAX_SPEED),
                })
                .collect(),
            obstacles: env
                .obstacles
                .iter()
                .map(|o| Body {
                    position: flat(o.position),
                    velocity: flat(o.velocity),
                    radius: o.radius,
                    wander: o.wander,
                })
                .collect(),
            hazards: env.hazards.iter().map(|h| (flat(h.position), h.strength)).collect(),
            goal: env.goal.map(flat),
            min_speed: env.min_speed,
            rng: ChaCha8Rng::seed_from_u64(env.seed),
            frames: Vec::new(),
        };
        world.frames = world.agents.iter().map(Agent::frame).collect();
        world
    }

    /// The agents, in environment order.
    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }

    /// The sensor values of every agent (`out` has one slot per agent): [`World::sense`] of
    /// each, in order.
    pub fn sense_all(&self, out: &mut [Sensors]) {
        for (i, s) in out.iter_mut().enumerate().take(self.agents.len()) {
            self.sense(i, s);
        }
    }

    /// The sensor values of agent `i`, in [`super::SENSORS`] order.
    pub fn sense(&self, i: usize, out: &mut Sensors) {
        let (a, frames) = (&self.agents[i], &self.frames);
        let fa = &frames[i];
        let parts = self.task.parts();
        *out = [0.0; SENSOR_COUNT];
        const CA: usize = first_sensor(PrimitiveTask::CollisionAvoidance);
        const GS: usize = first_sensor(PrimitiveTask::GoalSeek);
        const RA: usize = first_sensor(PrimitiveTask::Runaway);
        const AL: usize = first_sensor(PrimitiveTask::Alignment);
        const CO: usize = first_sensor(PrimitiveTask::Cohesion);
        const SE: usize = first_sensor(PrimitiveTask::Separation);
        // Time until the earliest collision on the current course, and its direction.
        (out[CA], out[CA + 1], out[CA + 2]) = (1.0, 0.0, 0.0);
        if parts.ca {
            let va = fa.velocity;
            let mut best: Option<(f64, V)> = None;
            let mut consider = |d: V, w: V, r: f64| {
                if d.norm() - r > SENSOR_RANGE {
                    return;
                }
                if let Some(t) = time_to_contact(&d, &w, r) {
                    if best.as_ref().is_none_or(|(bt, _)| t < *bt) {
                        best = Some((t, d));
                    }
                }
            };
            for o in &self.obstacles {
                let (d, r) = (o.position - a.position, o.radius + AGENT_RADIUS + COLLISION_MARGIN);
                if beyond(&d, r, SENSOR_RANGE) {
                    continue; // `consider` would skip it: the same result without the square root
                }
                consider(d, va - o.velocity, r);
            }
            if parts.multi_agent() {
                for (j, b) in self.agents.iter().enumerate() {
                    if j != i {
                        consider(
                            b.position - a.position,
                            va - frames[j].velocity,
                            2.0 * AGENT_RADIUS + COLLISION_MARGIN,
                        );
                    }
                }
            }
            if let Some((t, d)) = best {
                let (th, ph) = fa.direction_of(&d);
                (out[CA], out[CA + 1], out[CA + 2]) = (clamp01(t / COLLISION_HORIZON), th, ph);
            }
        }
        // The goal: arrival time at the current speed and direction.
        (out[GS], out[GS + 1], out[GS + 2]) = (1.0, 0.0, 0.0);
        if let (true, Some(g)) = (parts.gs, self.goal) {
            let d = g - a.position;
            let t = if a.speed > MIN_SPEED { clamp01(d.norm() / a.speed / GOAL_HORIZON) } else { 1.0 };
            let (th, ph) = fa.direction_of(&d);
            (out[GS], out[GS + 1], out[GS + 2]) = (t, th, ph);
        }
        if parts.ra {
            let f = self.hazard_force(a);
            let s = clamp01(f.norm() / HAZARD_FORCE_MAX);
            let (th, ph) = if s > 0.0 { fa.direction_of(&f) } else { (0.0, 0.0) };
            (out[RA], out[RA + 1], out[RA + 2]) = (s, th, ph);
        }
        if parts.multi_agent() && self.agents.len() > 1 {
            let others = || self.agents.iter().enumerate().filter(move |(j, _)| *j != i).map(|(_, b)| b);
            let n = (self.agents.len() - 1) as f64;
            // Alignment: the team's mean speed and heading relative to ours.
            let mean_speed = others().map(|b| b.speed).sum::<f64>() / n;
            let mean_velocity: V =
                frames.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, f)| f.velocity).sum::<V>() / n;
            out[AL] = ((mean_speed - a.speed) / MAX_SPEED).clamp(-1.0, 1.0);
            if mean_velocity.norm() > MIN_SPEED {
                (out[AL + 1], out[AL + 2]) = fa.direction_of(&mean_velocity);
            }
            // Cohesion: arrival time at the team's mean position.
            let center: V = others().map(|b| b.position).sum::<V>() / n;
            let d = center - a.position;
            out[CO] = clamp01(d.norm() / a.speed.max(TEAM_ARRIVAL_SPEED) / TEAM_HORIZON);
            (out[CO + 1], out[CO + 2]) = fa.direction_of(&d);
            // Separation: teammates closer than the safe distance push us away.
            let f = self.separation_force(i);
            out[SE] = clamp01(f.norm());
            if out[SE] > 0.0 {
                (out[SE + 1], out[SE + 2]) = fa.direction_of(&f);
            }
        } else {
            out[CO] = 1.0;
        }
    }

    fn hazard_force(&self, a: &Agent) -> V {
        let mut f = V::zeros();
        for (h, s) in &self.hazards {
            let d = a.position - h;
            let n = d.norm();
            if n < HAZARD_RANGE && n > 0.0 {
                f += d / n * (s / n.max(1.0).powi(2));
            }
        }
        f
    }

    fn separation_force(&self, i: usize) -> V {
        let a = &self.agents[i];
        let mut f = V::zeros();
        for (j, b) in self.agents.iter().enumerate() {
            let d = a.position - b.position;
            let n = d.norm();
            if j != i && n < SAFE_DISTANCE && n > 0.0 {
                f += d / n * ((SAFE_DISTANCE - n) / SAFE_DISTANCE);
            }
        }
        f
    }

    /// Applies each agent's motor commands (yaw, pitch, speed, each in [-1, 1]), moves
    /// everything one step, and returns the team's reward and whether the episode ended.
    pub fn step(&mut self, commands: &[[f64; 3]]) -> (f64, Option<Outcome>) {
        let d3 = self.task.dim == Dim::D3;
        for ((a, f), c) in self.agents.iter_mut().zip(&mut self.frames).zip(commands) {
            let [yaw, pitch, speed] = c.map(|x| if x.is_finite() { x.clamp(-1.0, 1.0) } else { 0.0 });
            a.yaw -= yaw * MAX_TURN; // positive steer_yaw turns right (clockwise)
            a.yaw =
                (a.yaw + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
            if d3 {
                a.pitch = (a.pitch + pitch * MAX_TURN).clamp(-MAX_PITCH, MAX_PITCH);
            }
            a.speed = (a.speed + speed * MAX_ACCEL).clamp(self.min_speed, MAX_SPEED);
            *f = a.frame();
            a.position += f.velocity;
        }
        for o in &mut self.obstacles {
            let s = o.velocity.norm();
            if s > 0.0 && !o.wander {
                o.position += o.velocity;
            } else if s > 0.0 {
                let turn = self.rng.random_range(-WANDER_TURN..=WANDER_TURN);
                if d3 {
                    let axis = V::new(
                        self.rng.random_range(-1.0..=1.0),
                        self.rng.random_range(-1.0..=1.0),
                        self.rng.random_range(-1.0..=1.0),
                    );
                    let dir = (o.velocity / s + axis * turn).normalize();
                    o.velocity = dir * s;
                } else {
                    let (c, sn) = (turn.cos(), turn.sin());
                    o.velocity = V::new(
                        c * o.velocity.x - sn * o.velocity.y,
                        sn * o.velocity.x + c * o.velocity.y,
                        0.0,
                    );
                }
                o.position += o.velocity;
            }
        }
        self.reward()
    }

    /// The team's reward for the state just reached (table 6.2; the mean over agents of the
    /// per-step terms, plus one-time terminal events) and the episode's end, if any.
    fn reward(&self) -> (f64, Option<Outcome>) {
        let parts = self.task.parts();
        // Terminal: a collision with an obstacle or between agents.
        for (i, a) in self.agents.iter().enumerate() {
            let hit_obstacle = self.obstacles.iter().any(|o| {
                let (d, r) = (o.position - a.position, o.radius + AGENT_RADIUS);
                !beyond(&d, r, 0.0) && d.norm() < r
            });
            let hit_agent =
                self.agents[i + 1..].iter().any(|b| (b.position - a.position).norm() < 2.0 * AGENT_RADIUS);
            if hit_obstacle || hit_agent {
                return (COLLISION_REWARD, Some(Outcome::Collision));
            }
        }
        let n = self.agents.len() as f64;
        let mut r = 0.0;
        if parts.gs {
            if let Some(g) = self.goal {
                let reached = if parts.multi_agent() {
                    let mean: V = self.agents.iter().map(|a| a.position).sum::<V>() / n;
                    (mean - g).norm() < TEAM_GOAL_RADIUS
                } else {
                    (self.agents[0].position - g).norm() < GOAL_RADIUS
                };
                if reached {
                    return (GOAL_REWARD, Some(Outcome::Goal));
                }
                for a in &self.agents {
                    r -= GOAL_DISTANCE_PENALTY * clamp01((g - a.position).norm() / GOAL_DISTANCE_MAX) / n;
                }
            }
        }
        if parts.ra {
            for a in &self.agents {
                r -= RUNAWAY_PENALTY * clamp01(self.hazard_force(a).norm() / HAZARD_FORCE_MAX) / n;
            }
        }
        if parts.multi_agent() && self.agents.len() > 1 {
            let m = self.agents.len() - 1;
            for (i, a) in self.agents.iter().enumerate() {
                let others = self.agents.iter().zip(&self.frames).enumerate().filter(|(j, _)| *j != i);
                let (mut center, mut velocity) = (V::zeros(), V::zeros());
                for (_, (b, f)) in others {
                    center += b.position / m as f64;
                    velocity += f.velocity / m as f64;
                }
                if parts.alignment {
                    let own = self.frames[i].velocity;
                    let angle = if own.norm() > MIN_SPEED && velocity.norm() > MIN_SPEED {
                        own.angle(&velocity) / std::f64::consts::PI
                    } else {
                        0.0
                    };
                    r -= ALIGNMENT_PENALTY * angle / n;
                }
                if parts.cohesion {
                    r -= COHESION_PENALTY * clamp01((center - a.position).norm() / TEAM_DISTANCE_MAX) / n;
                }
                if parts.separation {
                    r -= SEPARATION_PENALTY * clamp01(self.separation_force(i).norm()) / n;
                }
            }
        }
        let survival = self.task.def().survival_reward;
        if survival != 0.0 {
            r += survival;
        }
        (r, None)
    }
}

/// Whether `|d| − r > range` is certain from one coordinate alone: the computed norm is never
/// below a coordinate's magnitude (a sum of non-negative squares, rounded monotonically, and
/// √(x²) = |x|), and rounding `· − r` is monotonic, so `|d_k| − r > range` implies
/// `d.norm() − r > range` bit for bit. The exact, allocation-free cull that stands in for a
/// spatial index (docs/simulator.md, "Speed").
fn beyond(d: &V, r: f64, range: f64) -> bool {
    d.x.abs() - r > range || d.y.abs() - r > range || d.z.abs() - r > range
}

/// Earliest `t ≥ 0` with `|d − w t| ≤ r` (`d` the other body's position relative to ours, `w`
/// our velocity relative to it), if any.
fn time_to_contact(d: &V, w: &V, r: f64) -> Option<f64> {
    let dd = d.norm_squared();
    if dd <= r * r {
        return Some(0.0);
    }
    let ww = w.norm_squared();
    if ww < MIN_SPEED * MIN_SPEED {
        return None;
    }
    let dw = d.dot(w);
    let disc = dw * dw - ww * (dd - r * r);
    if disc < 0.0 {
        return None;
    }
    let t = (dw - disc.sqrt()) / ww;
    (t >= 0.0).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn egocentric_directions_follow_the_conventions() {
        let a = Agent { position: V::zeros(), yaw: 0.0, pitch: 0.0, speed: 1.0 };
        let (th, _) = a.direction_of(&V::new(0.0, -1.0, 0.0)); // south of an east-facing agent
        assert!((th - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "to the right is +π/2: {th}");
        let (th, ph) = a.direction_of(&V::new(1.0, 0.0, 1.0));
        assert!(th.abs() < 1e-12 && (ph - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let north = Agent { yaw: std::f64::consts::FRAC_PI_2, ..a };
        let (th, _) = north.direction_of(&V::new(-1.0, 0.0, 0.0)); // west of a north-facing agent
        assert!((th + std::f64::consts::FRAC_PI_2).abs() < 1e-12, "to the left is -π/2: {th}");
    }

    /// The cull never drops a body the full test keeps: over random offsets (many at the
    /// boundary), `beyond` implies `norm − r > range`.
    #[test]
    fn the_cull_implies_the_distance_test() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut culled = 0;
        for _ in 0..200_000 {
            let r = rng.random_range(0.0..8.0);
            let range = if rng.random_bool(0.5) { SENSOR_RANGE } else { 0.0 };
            let edge = range + r;
            let c = |rng: &mut ChaCha8Rng| edge * rng.random_range(-1.0..1.0) * rng.random_range(0.9..1.1);
            let d = V::new(c(&mut rng), c(&mut rng), if rng.random_bool(0.5) { 0.0 } else { c(&mut rng) });
            if beyond(&d, r, range) {
                culled += 1;
                assert!(d.norm() - r > range, "{d:?} {r} {range}");
            }
        }
        assert!(culled > 10_000, "the cull is exercised: {culled}");
    }

    #[test]
    fn time_to_contact_of_a_head_on_course() {
        // 10 units ahead, closing at 1 per step, contact radius 2: contact after 8 steps.
        let t = time_to_contact(&V::new(10.0, 0.0, 0.0), &V::new(1.0, 0.0, 0.0), 2.0).unwrap();
        assert!((t - 8.0).abs() < 1e-12);
        assert_eq!(
            time_to_contact(&V::new(10.0, 5.0, 0.0), &V::new(1.0, 0.0, 0.0), 2.0),
            None,
            "passes beside"
        );
        assert_eq!(time_to_contact(&V::new(-10.0, 0.0, 0.0), &V::new(1.0, 0.0, 0.0), 2.0), None, "behind");
    }
}
