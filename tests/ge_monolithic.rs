//! Monolithic GE (seed fig. 5.5): the motor rules of one primitive over the joint state of a
//! composite's primitives are evolved; a few generations run end to end, every mapped genome
//! is a ruleset that checks, the written file scores as the run reported, and the derived
//! grammar's motor rules (which E0303 refuses in a composite) run through `fzb evolve
//! --monolithic`.

use std::process::Command;

use fzb::ge::{self, Config, Problem};
use fzb::sim::{self, Environment, Task};

/// The example as a file in memory, under its path in the repository.
fn files(name: &str) -> fzb::MemoryFiles {
    let path = format!("examples/{name}.fzb");
    let text = std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    fzb::MemoryFiles::default().with(&path, text)
}

fn envs(task: &Task, n: usize, seed: u64) -> Vec<Environment> {
    (0..n).map(|i| sim::generate(task, seed, i)).collect()
}

#[test]
fn a_monolithic_run_evolves_motor_rules_over_the_joint_state() {
    let task = Task::parse("ca-gs-2d").unwrap();
    let files = files("ca_gs");
    let p = Problem::monolithic("examples/ca_gs.fzb", &files, "ca_gs", task, None).unwrap();
    let t = p.monolithic.as_ref().unwrap();
    assert_eq!(t.state, ["time_to_collision", "collision_theta", "goal_time", "goal_theta"]);
    assert_eq!(t.outputs, ["steer_yaw", "steer_speed"]);
    assert_eq!((p.space.hierarchy_levels, p.space.all), (1, 35), "table A.1's monolithic row");
    let (train, validation, test) = (envs(&task, 2, 1), envs(&task, 1, 2), envs(&task, 1, 3));
    let config = Config {
        population: 8,
        generations: 3,
        min_codons: 20,
        max_codons: 60,
        seed: 4,
        ..Config::default()
    };
    let out = ge::run(&p, &config, &train, &validation, &test, None, &mut |_, _| {}).unwrap();
    assert_eq!(out.history.len(), 3);
    assert!(out.history.iter().all(|g| g.valid > 0.5), "most genomes map to rulesets that check");
    let again = ge::run(&p, &config, &train, &validation, &test, None, &mut |_, _| {}).unwrap();
    assert_eq!(out, again, "same seed, same run");
    // The written file: the user's file plus the evolved primitive and its hierarchy, which
    // checks and runs (as `fzb score FILE --hierarchy ca_gs_monolithic`) to the reported test
    // reward.
    let best = p.best_source(&out.best_phenotype).unwrap();
    let checked = fzb::check_source("best.fzb", &best);
    let model = checked.model.expect("the written file checks");
    let plan = fzb::plan::compile_named(&model, &checked.sources, Some("ca_gs_monolithic")).unwrap();
    let mut controller = sim::Controller::new(plan).unwrap();
    let mut total = 0.0;
    for env in &test {
        total += sim::run_episode(&mut controller, task, env, None).unwrap().reward;
    }
    assert_eq!(total / test.len() as f64, out.test);
}

#[test]
fn monolithic_phenotypes_are_rulesets_of_the_primitive_in_3d() {
    let task = Task::parse("ca-gs-3d").unwrap();
    let files = files("ca_gs_3d");
    let p = Problem::monolithic("examples/ca_gs_3d.fzb", &files, "ca_gs_3d", task, None).unwrap();
    assert!(p.monolithic.as_ref().unwrap().outputs.contains(&"steer_pitch".to_string()));
    assert_eq!(p.space.all, 175);
    let mut seed = 7u64;
    let mut planned = 0;
    for _ in 0..40 {
        let genome: Vec<u8> = (0..100)
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (seed >> 56) as u8
            })
            .collect();
        if let Some(rules) = p.phenotype(&genome) {
            p.plan(&p.splice(&rules).unwrap()).unwrap_or_else(|e| panic!("{e}\n{rules}"));
            planned += 1;
        }
    }
    assert!(planned > 15, "only {planned} of 40 genomes mapped");
}

fn fzb() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fzb"))
}

#[test]
fn fzb_evolve_monolithic_runs_the_monolithic_grammar() {
    let dir = std::env::temp_dir().join(format!("fzb-ge-monolithic-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let grammar = dir.join("monolithic.bnf");
    let made = fzb()
        .args(["grammar", "examples/ca_gs.fzb", "--behavior", "ca_gs", "--monolithic", "-o"])
        .arg(&grammar)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(made.status.success(), "{}", String::from_utf8_lossy(&made.stderr));
    let evolve = |extra: &[&str], out: &str| {
        fzb()
            .args(["evolve", "examples/ca_gs.fzb", "--behavior", "ca_gs", "--task", "ca-gs-2d"])
            .args(["--generations", "2", "--population", "4", "--grammar"])
            .arg(&grammar)
            .arg("--out")
            .arg(dir.join(out))
            .args(extra)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap()
    };
    // In the composite the motor rules are refused; the error points to --monolithic.
    let refused = evolve(&[], "composite");
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(err.contains("E0303") && err.contains("--monolithic"), "{err}");
    let ran = evolve(&["--monolithic"], "monolithic");
    let err = String::from_utf8_lossy(&ran.stderr);
    assert!(ran.status.success(), "{err}");
    assert!(err.contains("table A.1: 1 hierarchy level (monolithic), 35 actions"), "{err}");
    let best = std::fs::read_to_string(dir.join("monolithic/best-ca_gs.fzb")).unwrap();
    assert!(best.contains("primitive ca_gs_monolithic {"), "{best}");
    // The run directory scores its motor rules in the generated primitive, as the run did,
    // whether its summary says it was monolithic or (as summaries before it did) not.
    let summary_path = dir.join("monolithic/summary.json");
    let text = std::fs::read_to_string(&summary_path).unwrap();
    let mut summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(summary["monolithic"], true, "{text}");
    let score = || {
        let out = fzb()
            .arg("score")
            .arg(dir.join("monolithic"))
            .args(["--subset", "test", "--format", "json"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()["mean"].clone()
    };
    assert_eq!(score(), summary["test"]);
    // --doa runs the generated root and primitive: the primitive runs in every decision, at
    // FULL's centroid.
    let doa = fzb()
        .arg("score")
        .arg(dir.join("monolithic"))
        .args(["--subset", "test", "--doa", "--format", "json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(doa.status.success(), "{}", String::from_utf8_lossy(&doa.stderr));
    let doa: serde_json::Value = serde_json::from_slice(&doa.stdout).unwrap();
    let behaviors = doa["doa"]["behaviors"].as_array().unwrap();
    let primitive = behaviors.iter().find(|b| b["behavior"] == "ca_gs_monolithic").unwrap();
    assert_eq!(primitive["ran"].as_f64(), Some(1.0), "{doa}");
    assert!(primitive["mean"].as_f64().unwrap() > 0.9, "{doa}");
    summary.as_object_mut().unwrap().remove("monolithic");
    std::fs::write(&summary_path, summary.to_string()).unwrap();
    assert_eq!(score(), summary["test"], "an older summary, without `monolithic`");
    let _ = std::fs::remove_dir_all(&dir);
}
