//! Simulator benchmarks (criterion): agent-steps per second with the controller included, for
//! `ca-gs-2d` and `flocking-ca-gs-ra-2d`, and a full `score` over all 40 committed environments
//! of `ca-gs-2d` (parallel over environments).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fzb::plan::Plan;
use fzb::sim::{self, Controller, Environment, Task};

fn plan(name: &str) -> Plan {
    let path = format!("examples/{name}.fzb");
    let bytes = std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let checked = fzb::check(&path, &fzb::MemoryFiles::default().with(&path, bytes));
    fzb::plan::compile_named(checked.model.as_ref().unwrap(), &checked.sources, None).unwrap()
}

fn envs(task: &Task) -> Vec<Environment> {
    let dir = format!("{}/data/envs/{}", env!("CARGO_MANIFEST_DIR"), task.name());
    (0..40)
        .map(|i| {
            let text = std::fs::read_to_string(format!("{dir}/{}-{i:02}.json", task.name())).unwrap();
            Environment::from_json(&text).unwrap()
        })
        .collect()
}

fn steps(c: &mut Criterion) {
    for (example, task) in [("ca_gs", "ca-gs-2d"), ("flocking_ca_gs_ra", "flocking-ca-gs-ra-2d")] {
        let task = Task::parse(task).unwrap();
        let env = envs(&task).swap_remove(0);
        let mut controller = Controller::new(plan(example)).unwrap();
        let e = sim::run_episode(&mut controller, task, &env, None).unwrap();
        let agent_steps = (e.steps * env.agents.len()) as u64;
        let mut group = c.benchmark_group("episode");
        group.throughput(Throughput::Elements(agent_steps));
        group.bench_function(task.name(), |b| {
            b.iter(|| sim::run_episode(&mut controller, task, black_box(&env), None).unwrap())
        });
        group.finish();
    }
}

fn score(c: &mut Criterion) {
    let task = Task::parse("ca-gs-2d").unwrap();
    let all = envs(&task);
    let p = plan("ca_gs");
    let mut group = c.benchmark_group("score");
    group.sample_size(10);
    group.bench_function("ca-gs-2d/40", |b| b.iter(|| sim::score(&p, task, black_box(&all)).unwrap()));
    group.finish();
}

criterion_group!(benches, steps, score);
criterion_main!(benches);
