//! Reinforcement learning end to end: Sarsa(λ) learns a small known task (a corridor) to its
//! optimal return; composite RL on CA-GS runs, is a function of its seed, a run resumed from a
//! checkpoint ends exactly where an uninterrupted one does, and the exported `.fzb` rules act as
//! the crisp policy.

use std::sync::Arc;

use fzb::MemoryFiles;
use fzb::rl::{self, Checkpoint, Config, Encoding, Learner, Method, MotorActions, Options, Params, Problem};
use fzb::sim::{self, Subset, Task};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A corridor of 6 cells, start in 0, goal in 5; actions left/right; −1 per step. One-hot state.
/// The optimal return is −5; Sarsa(λ) with the seed's parameters (and a larger α, so the test is
/// fast) must learn a greedy policy that walks straight to the goal.
#[test]
fn sarsa_learns_a_corridor() {
    let n = 6;
    let one_hot = |s: usize| (0..n).map(|i| if i == s { 1.0 } else { 0.0 }).collect::<Vec<f64>>();
    let params = Params { alpha: 0.1, epsilon: 0.1, ..Params::default() };
    let mut l = Learner::new(n, 2, params, 7);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut scratch = l.scratch();
    for _ in 0..300 {
        let mut tr = l.traces();
        let mut s = 0;
        l.q_values(&one_hot(s), &mut scratch);
        let mut a = l.choose(&scratch.q, &mut rng);
        l.mark(&mut tr, &one_hot(s), a, &mut scratch);
        for _ in 0..200 {
            s = if a == 1 { s + 1 } else { s.saturating_sub(1) };
            if s == n - 1 {
                l.learn(&mut tr, -1.0, None, 1.0, &mut scratch);
                break;
            }
            l.q_values(&one_hot(s), &mut scratch);
            a = l.choose(&scratch.q, &mut rng);
            let next = scratch.q[a];
            l.learn(&mut tr, -1.0, Some(next), 1.0, &mut scratch);
            l.mark(&mut tr, &one_hot(s), a, &mut scratch);
        }
    }
    // Greedy return.
    let (mut s, mut ret) = (0, 0.0);
    for _ in 0..50 {
        l.q_values(&one_hot(s), &mut scratch);
        s = if Learner::greedy(&scratch.q) == 1 { s + 1 } else { s.saturating_sub(1) };
        ret -= 1.0;
        if s == n - 1 {
            break;
        }
    }
    assert_eq!(ret, -5.0, "the greedy policy walks straight to the goal");
}

fn problem(method: Method, level: &str) -> Arc<Problem> {
    problem_with(method, level, "ca_gs", MotorActions::Seed)
}

/// `examples/NAME.fzb`'s composite NAME on its task (`ca_gs_3d` → ca-gs-3d).
fn problem_with(method: Method, level: &str, name: &str, motor_actions: MotorActions) -> Arc<Problem> {
    let files = MemoryFiles::default();
    let text = std::fs::read_to_string(format!("examples/{name}.fzb")).unwrap();
    let file = format!("{name}.fzb");
    let files = files.with(&file, text);
    let options = Options {
        method,
        encoding: Encoding::Terms,
        prune: true,
        hierarchy: None,
        motor_actions,
        modulation: None,
    };
    let task = if name.ends_with("_3d") { "ca-gs-3d" } else { "ca-gs-2d" };
    Arc::new(Problem::new(&file, &files, name, level, Task::parse(task).unwrap(), &options).unwrap())
}

fn envs(subset: Subset) -> Vec<sim::Environment> {
    sim::fold_indices(0, subset)
        .into_iter()
        .take(2)
        .map(|i| {
            let text = std::fs::read_to_string(format!("data/envs/ca-gs-2d/ca-gs-2d-{i:02}.json")).unwrap();
            sim::Environment::from_json(&text).unwrap()
        })
        .collect()
}

#[test]
fn action_sets_follow_table_a1() {
    let p = problem(Method::Composite, "small");
    assert_eq!((p.all_actions, p.actions.len()), (25, 9), "CA-GS, two levels: 25 actions, 9 pruned");
    assert_eq!(p.modules[0].inputs(Encoding::Terms), 10, "two priorities × five terms");
    let m = problem(Method::Monolithic, "");
    assert_eq!((m.all_actions, m.actions.len()), (35, 35), "CA-GS, one level, 2-D: 7 yaw × 5 speed commands");
    let yaw = &m.targets.iter().find(|t| t.motor == Some(0)).unwrap().values;
    let expected = [-1.0, -2.0 / 3.0, -1.0 / 3.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
    assert!(yaw.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-12), "yaw commands {yaw:?}");
    let m3 = problem_with(Method::Monolithic, "", "ca_gs_3d", MotorActions::Seed);
    assert_eq!(m3.actions.len(), 175, "CA-GS, one level, 3-D: 7 yaw × 5 pitch × 5 speed commands");
    let terms = problem_with(Method::Monolithic, "", "ca_gs", MotorActions::Terms);
    assert_eq!(terms.actions.len(), 25, "the motor outputs' terms: 5 yaw × 5 speed");
    let terms3 = problem_with(Method::Monolithic, "", "ca_gs_3d", MotorActions::Terms);
    assert_eq!(terms3.actions.len(), 125, "5 yaw × 5 pitch × 5 speed terms");
    let modular = problem(Method::Modular, "");
    assert_eq!(modular.modules.len(), 2);
    assert_eq!(modular.actions.len(), 35, "modular RL shares the monolithic action set");
}

#[test]
fn a_resumed_run_equals_an_uninterrupted_one() {
    let p = problem(Method::Composite, "small");
    let (train, validation, test) = (envs(Subset::Train), envs(Subset::Validation), envs(Subset::Test));
    let config = Config { updates: 300, snapshot_every: 100, ..Config::default() };
    let mut checkpoints: Vec<Checkpoint> = Vec::new();
    let whole =
        rl::run(&p, &config, &train, &validation, &test, None, &mut |c| checkpoints.push(c.clone())).unwrap();
    assert_eq!(whole.curve.len(), 3);
    assert!(whole.test > 100.0, "the reused children reach the goal: {}", whole.test);
    let middle = checkpoints[0].clone();
    // Through JSON, as the CLI stores it.
    let middle: Checkpoint = serde_json::from_str(&serde_json::to_string(&middle).unwrap()).unwrap();
    let resumed = rl::run(&p, &config, &train, &validation, &test, Some(middle), &mut |_| {}).unwrap();
    assert_eq!(resumed, whole);
}

#[test]
fn monolithic_and_modular_runs_score_and_export() {
    for method in [Method::Monolithic, Method::Modular] {
        let p = problem(method, "");
        let (train, validation, test) = (envs(Subset::Train), envs(Subset::Validation), envs(Subset::Test));
        let config = Config { updates: 200, snapshot_every: 100, ..Config::default() };
        let out = rl::run(&p, &config, &train, &validation, &test, None, &mut |_| {}).unwrap();
        assert!(out.validation.is_finite() && out.test.is_finite());
        let rows = rl::export::table(&p, &out.best).unwrap();
        assert_eq!(rows.len(), 7 * 5 * 7 * 5, "collision and goal direction × time terms");
        assert!(rl::export::csv(&p, &rows).starts_with("time_to_collision,"));
    }
}

/// A crisp table as composite RL's policy acts on it: each state variable's term of highest
/// membership picks the row, whose action's DOA terms' centroids go to the children.
struct Table {
    problem: Arc<Problem>,
    rows: Vec<rl::export::Row>,
}

impl fzb::engine::Policy for Table {
    fn act(&mut self, state: &fzb::engine::State<'_>, out: &mut [f64]) {
        let p = &self.problem;
        let idx: Vec<usize> =
            p.modules[0].state.iter().map(|v| v.term_of(state.values()[v.var as usize])).collect();
        let row = self.rows.iter().find(|r| r.state == idx).expect("the table is complete");
        for (k, (t, term)) in p.targets.iter().zip(&p.actions[row.action]).enumerate() {
            out[k] = t.values[*term as usize];
        }
    }
}

/// A table with varied actions (every action somewhere, neighbouring states differing), as
/// `.fzb` rules (`activation = highest`, product conjunction), must give the motor outputs the
/// crisp table gives, at random sensor readings, up to rounding (the DOA is a centroid computed
/// two ways).
#[test]
fn the_exported_rules_act_as_the_crisp_policy() {
    let text = std::fs::read_to_string("examples/ca_gs.fzb").unwrap();
    let files = MemoryFiles::default().with("ca_gs.fzb", text);
    let task = Task::parse("ca-gs-2d").unwrap();
    for level in ["small", "full"] {
        let p = problem(Method::Composite, level);
        let learners = rl::run::fresh_learners(&p, &Params::default(), 11);
        let mut rows = rl::export::table(&p, &learners).unwrap();
        for (i, r) in rows.iter_mut().enumerate() {
            r.action = (i * 7 + 3) % p.actions.len();
        }
        let rules = rl::export::rules(&p, &rows);
        let ge = fzb::ge::Problem::new("ca_gs.fzb", &files, None, "ca_gs", level, task, None).unwrap();
        let exported = ge.plan(&ge.splice(&rules).unwrap()).unwrap();
        let mut crisp = fzb::engine::Engine::new(p.plan.clone().validated().unwrap());
        crisp.attach("ca_gs", Box::new(Table { problem: p.clone(), rows: rows.clone() })).unwrap();
        let mut fuzzy = fzb::engine::Engine::new(exported.clone().validated().unwrap());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut worst = 0.0f64;
        for _ in 0..2_000 {
            let mut reading = std::collections::BTreeMap::new();
            for &v in &p.plan.inputs {
                let var = p.plan.var(v);
                reading.insert(var.name.clone(), rand::RngExt::random_range(&mut rng, var.min..=var.max));
            }
            let inputs = |plan: &fzb::plan::Plan| -> Vec<f64> {
                plan.inputs.iter().map(|v| reading[&plan.var(*v).name]).collect()
            };
            crisp.eval(&inputs(&p.plan)).unwrap();
            fuzzy.eval(&inputs(&exported)).unwrap();
            for (k, &o) in p.plan.outputs.iter().enumerate() {
                let name = &p.plan.var(o).name;
                let j = exported.outputs.iter().position(|x| &exported.var(*x).name == name).unwrap();
                worst = worst.max((crisp.outputs()[k] - fuzzy.outputs()[j]).abs());
            }
        }
        assert!(worst < 1e-9, "level {level}: exported rules differ from the crisp policy by {worst}");
    }
}
