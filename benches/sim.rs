//! Simulator benchmarks (criterion): agent-steps per second with the controller included, one
//! episode (environment 00) of every task, each run by its example hierarchy (the primitive
//! tasks by `primitive_tasks_2d`/`_3d`); and a full `score` over all 40 committed environments
//! of `ca-gs-2d` and of `flocking-ca-2d` (parallel over environments; `RAYON_NUM_THREADS=1` for
//! one core).
//!
//!   cargo bench --bench sim -- --warm-up-time 1 --measurement-time 3

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fzb::plan::Plan;
use fzb::sim::{self, Controller, Dim, Environment, Task, TaskKind};

fn plan(name: &str, hierarchy: Option<&str>) -> Plan {
    let path = format!("examples/{name}.fzb");
    let bytes = std::fs::read(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let checked = fzb::check(&path, &fzb::MemoryFiles::default().with(&path, bytes));
    fzb::plan::compile_named(checked.model.as_ref().unwrap(), &checked.sources, hierarchy).unwrap()
}

/// The example hierarchy that runs `task`: `ca-gs-ra-3d` → `ca_gs_ra_3d`, a primitive task →
/// its hierarchy in `primitive_tasks_2d`/`_3d`.
fn example(task: &Task) -> Plan {
    let (base, dim) = (task.base(), task.dim.suffix());
    let suffix = if task.dim == Dim::D3 { "_3d" } else { "" };
    use TaskKind::*;
    match task.kind {
        Ca | Gs | Ra | Alignment | Cohesion | Separation => {
            plan(&format!("primitive_tasks_{dim}"), Some(base))
        }
        _ => plan(&format!("{}{suffix}", base.replace('-', "_")), None),
    }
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
    let mut group = c.benchmark_group("episode");
    for task in Task::all() {
        let env = envs(&task).swap_remove(0);
        let mut controller = Controller::new(example(&task)).unwrap();
        let e = sim::run_episode(&mut controller, task, &env, None).unwrap();
        group.throughput(Throughput::Elements((e.steps * env.agents.len()) as u64));
        group.bench_function(task.name(), |b| {
            b.iter(|| sim::run_episode(&mut controller, task, black_box(&env), None).unwrap())
        });
    }
    group.finish();
}

fn score(c: &mut Criterion) {
    let mut group = c.benchmark_group("score");
    group.sample_size(10);
    for name in ["ca-gs-2d", "flocking-ca-2d"] {
        let task = Task::parse(name).unwrap();
        let (all, p) = (envs(&task), example(&task));
        group.bench_function(format!("{name}/40"), |b| {
            b.iter(|| sim::score(&p, task, black_box(&all)).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, steps, score);
criterion_main!(benches);
