//! Grammatical evolution: derived grammars only produce valid rulesets, a run is reproducible
//! bit for bit (also across thread counts), and a resumed run ends as an uninterrupted one.

use fzb::ge::{self, Checkpoint, Config, Problem};
use fzb::sim::{self, Environment, Task};

struct Disk;

impl fzb::FileProvider for Disk {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).map_err(|e| e.to_string())
    }
}

fn envs(task: &Task, n: usize, seed: u64) -> Vec<Environment> {
    (0..n).map(|i| sim::generate(task, seed, i)).collect()
}

fn problem(level: &str) -> Problem<'static> {
    let task = Task::parse("ca-gs-2d").unwrap();
    Problem::new("examples/ca_gs.fzb", &Disk, None, "ca_gs", level, task, None).unwrap()
}

#[test]
fn derived_grammars_produce_valid_rulesets() {
    for level in ["full", "large", "small", "minimal"] {
        let p = problem(level);
        let mut seed = 99u64;
        let mut mapped = 0;
        for _ in 0..60 {
            let genome: Vec<u8> = (0..120)
                .map(|_| {
                    seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (seed >> 56) as u8
                })
                .collect();
            if let Some(rules) = p.phenotype(&genome) {
                mapped += 1;
                let source = p.best_source(&rules).unwrap();
                p.plan(&source).unwrap_or_else(|e| panic!("{level}: {e}\n{rules}"));
                let checked = fzb::check_source("best.fzb", &source);
                assert!(checked.model.is_some(), "{level}: the written file checks");
            }
        }
        assert!(mapped > 20, "{level}: only {mapped} of 60 genomes mapped");
    }
}

fn small_config(seed: u64) -> Config {
    Config { population: 10, generations: 4, min_codons: 20, max_codons: 60, seed, ..Config::default() }
}

#[test]
fn runs_are_reproducible_and_resume_exactly() {
    let p = problem("small");
    let task = p.task;
    let (train, validation, test) = (envs(&task, 2, 1), envs(&task, 1, 2), envs(&task, 1, 3));
    let config = small_config(5);
    let mut checkpoints: Vec<Checkpoint> = Vec::new();
    let full =
        ge::run(&p, &config, &train, &validation, &test, None, &mut |_, c| checkpoints.push(c.clone()))
            .unwrap();
    assert_eq!(full.history.len(), 4);
    let again = ge::run(&p, &config, &train, &validation, &test, None, &mut |_, _| {}).unwrap();
    assert_eq!(full, again, "same seed, same run");
    // Kill after generation 2 (index 1), resume from its checkpoint (through JSON, as on disk).
    let saved = serde_json::to_string(&checkpoints[1]).unwrap();
    let resumed_from: Checkpoint = serde_json::from_str(&saved).unwrap();
    let resumed =
        ge::run(&p, &config, &train, &validation, &test, Some(resumed_from), &mut |_, _| {}).unwrap();
    assert_eq!(full, resumed, "a resumed run ends as an uninterrupted one");
    // Threads do not matter.
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let serial =
        one.install(|| ge::run(&p, &config, &train, &validation, &test, None, &mut |_, _| {}).unwrap());
    assert_eq!(full, serial);
    // Another seed is another run.
    let other = ge::run(&p, &small_config(6), &train, &validation, &test, None, &mut |_, _| {}).unwrap();
    assert_ne!(full.history, other.history);
}

#[test]
fn a_checkpoint_with_other_settings_is_refused() {
    let p = problem("small");
    let task = p.task;
    let e = envs(&task, 1, 1);
    let mut last = None;
    ge::run(&p, &small_config(5), &e, &e, &e, None, &mut |_, c| last = Some(c.clone())).unwrap();
    let err = ge::run(&p, &small_config(7), &e, &e, &e, last, &mut |_, _| {}).unwrap_err();
    assert!(err.contains("other settings"), "{err}");
}
