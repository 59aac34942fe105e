//! Simulator tests: hand-built worlds with known rewards, sensors on hand-placed objects,
//! determinism, environment generation within appendix B's ranges, and the committed sets.

use fzb::plan::Plan;
use fzb::sim::baseline::Kind;
use fzb::sim::env::{AgentStart, Environment, Hazard, Obstacle};
use fzb::sim::{self, Controller, Outcome, Task, World, constants};

/// A hierarchy with one primitive that drives straight at full speed, whatever it senses.
const STRAIGHT: &str = "
    input goal_time in [0, 1] { ANY = rectangle(0, 1); }
    output steer_yaw in [-1, 1] { CENTER = triangle(-1, 0, 1); }
    output steer_speed in [-1, 1] { FASTER = right_shoulder(0, 1); }
    output doa in [0, 1] { FULL = right_shoulder(0.9, 1); }
    primitive go { inputs goal_time; outputs steer_yaw, steer_speed;
        rules { if goal_time is ANY then steer_yaw is CENTER and steer_speed is FASTER; } }
    composite top { children go; level full reads goal_time { if goal_time is ANY then go is FULL; } }
    hierarchy straight { root top; }
";

fn plan(src: &str) -> Plan {
    let checked = fzb::check_source("t.fzb", src);
    let model = checked
        .model
        .unwrap_or_else(|| panic!("{}", fzb::render::short(&checked.diagnostics, &checked.sources)));
    fzb::plan::compile_named(&model, &checked.sources, None).unwrap()
}

fn example(name: &str) -> Plan {
    let path = format!("examples/{name}.fzb");
    let bytes = std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let checked = fzb::check(&path, &fzb::MemoryFiles::default().with(&path, bytes));
    fzb::plan::compile_named(checked.model.as_ref().unwrap(), &checked.sources, None).unwrap()
}

/// Environments `indices` of `task`'s committed set (`data/envs`).
fn committed_envs(task: &str, indices: impl IntoIterator<Item = usize>) -> Vec<Environment> {
    let dir = format!("{}/data/envs/{task}", env!("CARGO_MANIFEST_DIR"));
    indices
        .into_iter()
        .map(|i| {
            Environment::from_json(&std::fs::read_to_string(format!("{dir}/{task}-{i:02}.json")).unwrap())
                .unwrap()
        })
        .collect()
}

fn lone_agent(speed: f64) -> Environment {
    Environment {
        format: fzb::sim::env::ENV_FORMAT,
        name: "hand".into(),
        task: Task::parse("gs-2d").unwrap(),
        seed: 1,
        agents: vec![AgentStart { position: [0.0; 3], yaw: 0.0, pitch: 0.0, speed }],
        obstacles: vec![],
        hazards: vec![],
        goal: None,
        min_speed: 0.0,
    }
}

#[test]
fn a_straight_run_to_the_goal_earns_the_goal_reward_minus_the_distance_penalty() {
    let task = Task::parse("gs-2d").unwrap();
    let env = Environment { goal: Some([50.0, 0.0, 0.0]), ..lone_agent(constants::MAX_SPEED) };
    let mut c = Controller::new(plan(STRAIGHT)).unwrap();
    let e = sim::run_episode(&mut c, task, &env, None).unwrap();
    assert_eq!(e.outcome, Outcome::Goal);
    // At 1 unit per step the agent is at x = k after step k; it is within 2 units of x = 50 at
    // k = 49 (distance 1). Steps 1..=48 each cost 0.03 · (50 − k)/100; the goal pays 150.
    assert_eq!(e.steps, 49);
    let penalty: f64 = (1..=48).map(|k| 0.03 * (50 - k) as f64 / 100.0).sum();
    assert!((e.reward - (150.0 - penalty)).abs() < 1e-9, "{} vs {}", e.reward, 150.0 - penalty);
}

#[test]
fn a_head_on_collision_ends_the_episode_with_the_collision_penalty() {
    let task = Task::parse("ca-2d").unwrap();
    let obstacle = Obstacle { position: [10.0, 0.0, 0.0], radius: 2.0, velocity: [0.0; 3], wander: true };
    let env = Environment {
        obstacles: vec![obstacle],
        task: Task::parse("ca-2d").unwrap(),
        ..lone_agent(constants::MAX_SPEED)
    };
    let mut c = Controller::new(plan(&STRAIGHT.replace("goal_time", "time_to_collision"))).unwrap();
    let e = sim::run_episode(&mut c, task, &env, None).unwrap();
    assert_eq!(e.outcome, Outcome::Collision);
    // Contact when x > 10 − 2.5 = 7.5: after step 8. Steps 1..=7 earn the 0.1 survival reward.
    assert_eq!(e.steps, 8);
    assert!((e.reward - (7.0 * 0.1 - 150.0)).abs() < 1e-9, "{}", e.reward);
}

#[test]
fn sensors_on_hand_placed_objects() {
    let task = Task::parse("ca-gs-ra-2d").unwrap();
    let env = Environment {
        task: Task::parse("ca-gs-ra-2d").unwrap(),
        obstacles: vec![Obstacle {
            position: [10.0, -1.0, 0.0],
            radius: 1.5,
            velocity: [0.0; 3],
            wander: true,
        }],
        hazards: vec![Hazard { position: [0.0, 5.0, 0.0], strength: 10.0 }],
        goal: Some([0.0, -40.0, 0.0]),
        ..lone_agent(0.5)
    };
    let world = World::new(task, &env);
    let mut s = [0.0; 18];
    world.sense(0, &mut s);
    // Facing +x at 0.5/step: the obstacle (centre 10 ahead, 1 to the right) counts as hit when
    // the agent comes within the 1.5 clearance of its surface, |(10 − t/2, −1)| = 1.5 + 0.5 +
    // 1.5 = 3.5: t = 2 (10 − √11.25) steps; normalised by the 20-step horizon.
    let t = 2.0 * (10.0 - 11.25f64.sqrt());
    assert!((s[0] - t / 20.0).abs() < 1e-12, "time to collision {}", s[0]);
    assert!((s[1] - (1.0f64).atan2(10.0)).abs() < 1e-12, "collision Θ {}", s[1]);
    // The goal is straight to the right, 40 away: Θ = +π/2, time 40 / 0.5 / 100 = 0.8.
    assert!((s[3] - 0.8).abs() < 1e-12 && (s[4] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // The hazard 5 to the left pushes right (Θ = +π/2) with 10 / 25 = 0.4.
    assert!((s[6] - 0.4).abs() < 1e-12 && (s[7] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn the_same_environment_gives_the_same_bits() {
    let task = Task::parse("flocking-ca-gs-ra-2d").unwrap();
    let env = sim::generate(&task, 7, 3);
    let p = example("flocking_ca_gs_ra");
    let run = || {
        let mut trace = Vec::new();
        let mut c = Controller::new(p.clone()).unwrap();
        let e = sim::run_episode(&mut c, task, &env, Some(&mut trace)).unwrap();
        (e.reward.to_bits(), e.steps, trace)
    };
    let (a, b) = (run(), run());
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    assert_eq!(a.2, b.2);
    // Wandering obstacles are seeded by the environment too.
    let ca = Task::parse("ca-2d").unwrap();
    let env = sim::generate(&ca, 7, 0);
    let mut c = Controller::new(example("ca_gs")).unwrap();
    let x = sim::run_episode(&mut c, ca, &env, None).unwrap();
    let y = sim::run_episode(&mut c, ca, &env, None).unwrap();
    assert_eq!(x, y);
}

#[test]
fn scores_do_not_depend_on_the_thread_count() {
    let task = Task::parse("ca-gs-2d").unwrap();
    let envs: Vec<Environment> = (0..8).map(|i| sim::generate(&task, 11, i)).collect();
    let p = example("ca_gs");
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let a = one.install(|| sim::score(&p, task, &envs).unwrap());
    let b = many.install(|| sim::score(&p, task, &envs).unwrap());
    assert_eq!(a, b);
}

#[test]
fn generated_environments_obey_appendix_b() {
    for task in Task::all() {
        let p = task.params();
        for i in 0..6 {
            let mut env = sim::generate(&task, 99, i);
            // Seed §6.1's chaser and calibration v2's interceptors are outside appendix B's
            // placement rules; the rest obey them.
            assert_eq!(
                env.obstacles.iter().filter(|o| !o.wander).count(),
                usize::from(p.chaser) + p.interceptors,
                "{}",
                env.name
            );
            env.obstacles.retain(|o| o.wander);
            assert!(p.agents.0 <= env.agents.len() && env.agents.len() <= p.agents.1, "{}", env.name);
            assert!(env.obstacles.len() <= p.obstacles.1 && env.hazards.len() <= p.hazards.1);
            let d = |a: [f64; 3], b: [f64; 3]| {
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            };
            for a in &env.agents {
                assert!(d(a.position, [0.0; 3]) <= p.agent_radius + 1e-3, "{}", env.name);
                assert!(a.speed <= p.max_initial_speed + 1e-9);
                if task.dim == fzb::sim::Dim::D2 {
                    assert_eq!(a.position[2], 0.0);
                }
                for o in &env.obstacles {
                    assert!(
                        d(a.position, o.position) - o.radius >= p.min_obstacle_agent - 1e-3,
                        "{}",
                        env.name
                    );
                }
            }
            for (k, o) in env.obstacles.iter().enumerate() {
                assert!(
                    2.0 * o.radius >= p.obstacle_size.0 - 1e-3 && 2.0 * o.radius <= p.obstacle_size.1 + 1e-3
                );
                for q in &env.obstacles[k + 1..] {
                    assert!(
                        d(o.position, q.position) - o.radius - q.radius >= p.min_obstacle_separation - 1e-3
                    );
                }
            }
            for h in &env.hazards {
                assert!(h.strength >= p.hazard_strength.0 - 1e-3 && h.strength <= p.hazard_strength.1 + 1e-3);
            }
            if let (Some(g), Some((lo, hi))) = (env.goal, p.goal_distance) {
                let n = env.agents.len() as f64;
                let c = [0, 1, 2].map(|k| env.agents.iter().map(|a| a.position[k]).sum::<f64>() / n);
                let dist = d(g, c);
                assert!(dist >= lo - 1e-2 && dist <= hi + 1e-2, "{}: goal at {dist}", env.name);
            }
        }
    }
}

#[test]
fn the_committed_sets_are_the_generators_output() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/envs");
    for task in Task::all() {
        for i in [0, 17, 39] {
            let path = dir.join(task.name()).join(format!("{}-{i:02}.json", task.name()));
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(
                text,
                sim::generate(&task, constants::DEFAULT_SEED, i).to_json(),
                "{}",
                path.display()
            );
        }
    }
}

#[test]
fn folds_partition_the_environments() {
    for k in 0..10 {
        let (tr, va, te) = (
            sim::fold_indices(k, sim::Subset::Train),
            sim::fold_indices(k, sim::Subset::Validation),
            sim::fold_indices(k, sim::Subset::Test),
        );
        assert_eq!((tr.len(), va.len(), te.len()), (32, 4, 4));
        let mut all: Vec<usize> = tr.into_iter().chain(va).chain(te).collect();
        all.sort();
        assert_eq!(all, (0..40).collect::<Vec<_>>());
    }
}

#[test]
fn an_unknown_input_is_reported() {
    let src = STRAIGHT.replace("goal_time", "altitude");
    let err = Controller::new(plan(&src)).err().unwrap();
    assert!(err.contains("`altitude`"), "{err}");
}

#[test]
fn baselines_score_the_hierarchy_itself_and_every_constant_root_assignment() {
    let task = Task::parse("ca-gs-2d").unwrap();
    let envs = committed_envs("ca-gs-2d", sim::fold_indices(0, sim::Subset::Test));
    let p = example("ca_gs");
    let b = sim::baseline::baselines(&p, task, &envs, 1).unwrap();
    let names: Vec<&str> = b.rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["hand-written", "standing still", "random", "best constant"]);
    let own = sim::mean_reward(&sim::score(&p, task, &envs).unwrap());
    assert_eq!(b.row(Kind::HandWritten).unwrap().mean, own);
    assert_eq!(b.constants.len(), 25, "two children, five DOA terms");
    assert!(b.constants.windows(2).all(|w| w[0].mean >= w[1].mean), "best first");
    assert_eq!(b.row(Kind::BestConstant).unwrap().mean, b.constants[0].mean);
    // Standing still reaches no goal.
    assert_eq!(b.row(Kind::StandingStill).unwrap().goals, 0);
    // The same seed gives the same random row.
    assert_eq!(sim::baseline::baselines(&p, task, &envs, 1).unwrap().rows[2], b.rows[2]);
}

#[test]
fn team_environments_have_the_seeds_section_6_1_changes_and_format_1_is_refused() {
    let task = Task::parse("flocking-2d").unwrap();
    let env = sim::generate(&task, constants::DEFAULT_SEED, 3);
    assert_eq!(env.min_speed, constants::MIN_AGENT_SPEED);
    assert!(env.agents.iter().all(|a| a.speed <= constants::TEAM_MAX_INITIAL_SPEED));
    assert!(env.agents.iter().any(|a| a.speed > 0.0), "random initial velocities");
    // One obstacle moves straight at the agents' initial mean position.
    let chaser = env.obstacles.iter().find(|o| !o.wander).expect("a chaser");
    let n = env.agents.len() as f64;
    let c = [0, 1].map(|k| env.agents.iter().map(|a| a.position[k]).sum::<f64>() / n);
    let to = [c[0] - chaser.position[0], c[1] - chaser.position[1]];
    let cross = to[0] * chaser.velocity[1] - to[1] * chaser.velocity[0];
    let dot = to[0] * chaser.velocity[0] + to[1] * chaser.velocity[1];
    assert!(cross.abs() < 1e-2 && dot > 0.0, "aimed at the start: {to:?} {:?}", chaser.velocity);
    // Braking never brings a team to a full stop.
    let mut world = World::new(task, &env);
    for _ in 0..100 {
        world.step(&vec![[0.0, 0.0, -1.0]; env.agents.len()]);
    }
    assert!(world.agents().iter().all(|a| (a.speed - constants::MIN_AGENT_SPEED).abs() < 1e-12));
    // Single-agent tasks keep a full stop; their moving obstacles are calibration v2's.
    let ca_gs = sim::generate(&Task::parse("ca-gs-2d").unwrap(), constants::DEFAULT_SEED, 3);
    assert_eq!(ca_gs.min_speed, 0.0);
    assert_eq!(ca_gs.obstacles.iter().filter(|o| !o.wander).count(), constants::INTERCEPTORS);
    let old = env.to_json().replace("\"format\":2", "\"format\":1");
    let err = Environment::from_json(&old).unwrap_err();
    assert!(err.contains("format 1") && err.contains("fzb envs generate --task flocking-2d"), "{err}");
}

#[test]
fn ca_gs_interceptors_cross_the_way_to_the_goal() {
    for i in 0..6 {
        let env = sim::generate(&Task::parse("ca-gs-2d").unwrap(), constants::DEFAULT_SEED, i);
        let (a, g) = (env.agents[0].position, env.goal.unwrap());
        for o in env.obstacles.iter().filter(|o| !o.wander) {
            let speed = o.velocity.iter().map(|v| v * v).sum::<f64>().sqrt();
            let (lo, hi) = constants::INTERCEPTOR_SPEED;
            assert!(lo - 1e-3 <= speed && speed <= hi + 1e-3, "{}: speed {speed}", env.name);
            // The obstacle's straight course passes (to the files' 1e-4 rounding) through a
            // point of the start–goal segment.
            let closest = (0..=1000)
                .map(|k| {
                    let f = k as f64 / 1000.0;
                    let p = [0, 1].map(|j| a[j] + f * (g[j] - a[j]) - o.position[j]);
                    let t = (p[0] * o.velocity[0] + p[1] * o.velocity[1]) / (speed * speed);
                    let m = [0, 1].map(|j| p[j] - t * o.velocity[j]);
                    if t > 0.0 { (m[0] * m[0] + m[1] * m[1]).sqrt() } else { f64::INFINITY }
                })
                .fold(f64::INFINITY, f64::min);
            assert!(closest < 0.2, "{}: misses the way to the goal by {closest}", env.name);
        }
    }
}

/// Calibrations v2 and v4 (docs/simulator.md): on the committed CA-GS and CA-GS-RA environments,
/// 2-D and 3-D, the hand-written hierarchy beats every constant root DOA assignment by at least
/// 10 reward points (issue 15, item 3), and standing still scores far below it.
fn assert_hand_written_beats_constants(file: &str, task: &str) {
    let envs = committed_envs(task, 0..40);
    let b = sim::baseline::baselines(&example(file), Task::parse(task).unwrap(), &envs, 1).unwrap();
    let own = b.row(Kind::HandWritten).unwrap().mean;
    let best = b.row(Kind::BestConstant).unwrap().mean;
    assert!(own >= best + 10.0, "{task}: hand-written {own} vs best constant {best}");
    assert!(b.row(Kind::StandingStill).unwrap().mean < own - 100.0, "{task}");
}

#[test]
fn ca_gs_2d_rewards_the_state_dependent_hierarchy() {
    assert_hand_written_beats_constants("ca_gs", "ca-gs-2d");
}

#[test]
fn ca_gs_3d_rewards_the_state_dependent_hierarchy() {
    assert_hand_written_beats_constants("ca_gs_3d", "ca-gs-3d");
}

#[test]
fn ca_gs_ra_2d_rewards_the_state_dependent_hierarchy() {
    assert_hand_written_beats_constants("ca_gs_ra", "ca-gs-ra-2d");
}

#[test]
fn ca_gs_ra_3d_rewards_the_state_dependent_hierarchy() {
    assert_hand_written_beats_constants("ca_gs_ra_3d", "ca-gs-ra-3d");
}

#[test]
fn doa_usage_measures_what_each_behavior_is_weighted_and_scores_as_score_does() {
    // `go` is always weighted FULL; `faint` always LOW, below the threshold, so it never runs;
    // `idle` has no rule giving it a DOA.
    let src = STRAIGHT
        .replace(
            "output doa in [0, 1] { FULL = right_shoulder(0.9, 1); }",
            "output doa in [0, 1] { FULL = right_shoulder(0.9, 1); LOW = triangle(0, 0.05, 0.1); }",
        )
        .replace("composite top { children go;", "composite top { children go, faint, idle;")
        .replace("then go is FULL;", "then go is FULL and faint is LOW;")
        .replace(
            "hierarchy straight { root top; }",
            "primitive faint { inputs goal_time; outputs steer_speed;
                rules { if goal_time is ANY then steer_speed is FASTER; } }
             primitive idle { inputs goal_time; outputs steer_speed;
                rules { if goal_time is ANY then steer_speed is FASTER; } }
             hierarchy straight { root top; threshold 0.1; }",
        );
    let p = plan(&src);
    let task = Task::parse("gs-2d").unwrap();
    let envs = vec![lone_agent(0.5), lone_agent(1.0)];
    let scored = sim::doa_usage(&p, task, &envs).unwrap();
    assert_eq!(scored.episodes, sim::score(&p, task, &envs).unwrap());
    assert_eq!(scored.decisions, scored.episodes.iter().map(|e| e.steps as u64).sum::<u64>(), "one agent");
    let by = |name: &str| scored.usage.iter().find(|u| u.behavior == name).unwrap().clone();
    assert_eq!((by("top").mean, by("top").ran), (1.0, 1.0), "the root's DOA is 1");
    assert_eq!((by("idle").mean, by("idle").ran), (0.0, 0.0));
    // The engine's DOAs, the same at every decision: FULL's centroid, LOW's below the threshold.
    let mut engine = fzb::engine::Engine::new(p.clone().validated().unwrap());
    engine.eval(&[0.5]).unwrap();
    let doa = |name: &str| engine.doas()[p.behaviors.iter().position(|b| b.name == name).unwrap()];
    assert!(doa("go") > 0.9 && doa("faint") > 0.0 && doa("faint") < 0.1);
    assert!((by("go").mean - doa("go")).abs() < 1e-12 && by("go").ran == 1.0);
    assert!((by("faint").mean - doa("faint")).abs() < 1e-12 && by("faint").ran == 0.0, "below its threshold");
}

#[test]
fn doa_usage_does_not_depend_on_the_thread_count() {
    let task = Task::parse("ca-gs-2d").unwrap();
    let envs = committed_envs("ca-gs-2d", sim::fold_indices(0, sim::Subset::Test));
    let p = example("ca_gs");
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let a = one.install(|| sim::doa_usage(&p, task, &envs).unwrap());
    let b = many.install(|| sim::doa_usage(&p, task, &envs).unwrap());
    assert_eq!((a.usage, a.episodes), (b.usage.clone(), b.episodes.clone()));
    assert_eq!(b.episodes, sim::score(&p, task, &envs).unwrap());
    // Both children get a DOA that moves with the state: neither 0 nor FULL throughout.
    assert!(b.usage.iter().skip(1).all(|u| u.mean > 0.1 && u.mean < 0.9 && u.ran > 0.5), "{:?}", b.usage);
}

#[test]
fn doa_usage_of_a_team_decides_agent_by_agent_as_the_batch_does() {
    let task = Task::parse("flocking-2d").unwrap();
    let envs = committed_envs("flocking-2d", sim::fold_indices(0, sim::Subset::Test));
    let p = example("flocking");
    let scored = sim::doa_usage(&p, task, &envs).unwrap();
    assert_eq!(
        scored.episodes,
        sim::score(&p, task, &envs).unwrap(),
        "agent by agent scores as the batch does"
    );
    let decisions: u64 =
        scored.episodes.iter().zip(&envs).map(|(e, env)| (e.steps * env.agents.len()) as u64).sum();
    assert_eq!(scored.decisions, decisions, "every agent's every decision");
}
