//! Grammatical-evolution benchmark (criterion): one generation of the seed's defaults
//! (population 50) on CA-GS 2-D at the Small level, fitness over fold 0's 32 training
//! environments — the unit a full 50-generation run repeats.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fzb::ge::{self, Config, Problem};
use fzb::sim::{self, Environment, Subset, Task};

struct Disk;

impl fzb::FileProvider for Disk {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).map_err(|e| e.to_string())
    }
}

fn generation(c: &mut Criterion) {
    let task = Task::parse("ca-gs-2d").unwrap();
    let load = |subset| -> Vec<Environment> {
        sim::fold_indices(0, subset)
            .into_iter()
            .map(|i| {
                let path = format!("{}/data/envs/ca-gs-2d/ca-gs-2d-{i:02}.json", env!("CARGO_MANIFEST_DIR"));
                Environment::from_json(&std::fs::read_to_string(path).unwrap()).unwrap()
            })
            .collect()
    };
    let (train, validation, test) = (load(Subset::Train), load(Subset::Validation), load(Subset::Test));
    let problem = Problem::new("examples/ca_gs.fzb", &Disk, None, "ca_gs", "small", task, None).unwrap();
    let config = Config { generations: 1, ..Config::default() };
    let mut group = c.benchmark_group("ge");
    group.sample_size(10);
    group.bench_function("generation/ca-gs-2d/small/50", |b| {
        b.iter(|| {
            ge::run(&problem, black_box(&config), &train, &validation, &test, None, &mut |_, _| {}).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, generation);
criterion_main!(benches);
