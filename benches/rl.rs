//! Reinforcement-learning benchmark (criterion): Q-value updates per second on CA-GS 2-D, fold 0's
//! training environments, for composite RL (levels full and small), monolithic and modular RL.
//! Baseline in the same run: the same composite policy acting greedily (no learning) for the
//! same number of decisions, so the ratio is what learning adds to acting.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fzb::rl::{self, Config, Encoding, Method, Options, Problem};
use fzb::sim::{self, Environment, Subset, Task};

struct Disk;

impl fzb::FileProvider for Disk {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).map_err(|e| e.to_string())
    }
}

const UPDATES: u64 = 5_000;

fn updates(c: &mut Criterion) {
    let task = Task::parse("ca-gs-2d").unwrap();
    let train: Vec<Environment> = sim::fold_indices(0, Subset::Train)
        .into_iter()
        .map(|i| {
            let path = format!("{}/data/envs/ca-gs-2d/ca-gs-2d-{i:02}.json", env!("CARGO_MANIFEST_DIR"));
            Environment::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
        })
        .collect();
    let problem = |method, level: &str| {
        let options = Options { method, encoding: Encoding::Terms, prune: true, hierarchy: None };
        Arc::new(Problem::new("examples/ca_gs.fzb", &Disk, "ca_gs", level, task, &options).unwrap())
    };
    let config = Config { updates: UPDATES, snapshot_every: UPDATES, ..Config::default() };
    let mut group = c.benchmark_group("rl");
    group.sample_size(10);
    group.throughput(Throughput::Elements(UPDATES));
    let cases = [
        ("composite-full", Method::Composite, "full"),
        ("composite-small", Method::Composite, "small"),
        ("monolithic", Method::Monolithic, "full"),
        ("modular", Method::Modular, "full"),
    ];
    for (name, method, level) in cases {
        let p = problem(method, level);
        group.bench_function(format!("updates/ca-gs-2d/{name}"), |b| {
            b.iter(|| rl::run(&p, black_box(&config), &train, &[], &[], None, &mut |_| {}).unwrap())
        });
    }
    // Baseline: greedy decisions of composite RL at level full (acting without learning), the
    // same count as the learning runs' updates, from the networks a short run leaves.
    let p = problem(Method::Composite, "full");
    let learned = rl::run(&p, &config, &train, &[], &[], None, &mut |_| {}).unwrap().best;
    group.bench_function("greedy-decisions/ca-gs-2d/composite-full", |b| {
        b.iter(|| rl::episode::decisions(&p, black_box(&learned), &train, UPDATES).unwrap())
    });
    group.finish();
}

criterion_group!(benches, updates);
criterion_main!(benches);
