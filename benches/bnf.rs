//! BNF benchmarks (criterion) on corpus grammars of the GE reference data, read in place
//! (`FZB_REFERENCE`, default `../shared/reference`; skipped with a message when absent).
//!
//! - `map/<grammar>`: genomes mapped per second — 1,000 fixed pseudo-random genomes of 50–200
//!   8-bit codons (the seed's initial lengths), `max_wraps` 2, the default options; the
//!   throughput is in genomes (criterion's "elem/s");
//! - `parse/<grammar>`: reading the grammar file's text into a `Grammar` (and compiling it).
//!
//! Run with `cargo bench --bench bnf`.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use fzb::FileId;
use fzb::bnf::{self, MapOptions, ParseOptions};

const GRAMMARS: [&str; 3] = [
    "supervised_learning/Vladislavleva4.bnf",
    "progsys/Median.bnf",
    "supervised_learning/supervised_learning.bnf",
];

fn reference() -> Option<PathBuf> {
    let dir = std::env::var("FZB_REFERENCE").unwrap_or_else(|_| "../shared/reference".into());
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(dir).join("ge/grammars");
    if path.is_dir() {
        Some(path)
    } else {
        eprintln!("skipping the BNF benchmarks: no GE reference data at {}", path.display());
        None
    }
}

fn genomes() -> Vec<Vec<u8>> {
    let mut seed = 0x5eed_u64;
    let mut next = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 33) as u32
    };
    (0..1000).map(|_| (0..50 + next() % 151).map(|_| (next() % 256) as u8).collect()).collect()
}

fn options() -> ParseOptions {
    ParseOptions::default().with_ranges(["dataset_n_vars=3"]).unwrap()
}

fn map(c: &mut Criterion) {
    let Some(dir) = reference() else { return };
    let genomes = genomes();
    let map_options = MapOptions { max_wraps: 2, ..MapOptions::default() };
    let mut group = c.benchmark_group("map");
    group.throughput(Throughput::Elements(genomes.len() as u64));
    for name in GRAMMARS {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let grammar = bnf::parse_with(FileId(0), &text, &options()).grammar.unwrap().compile().unwrap();
        let valid = genomes.iter().filter(|g| bnf::map(&grammar, g, map_options).valid()).count();
        eprintln!("{name}: {valid} of {} genomes valid", genomes.len());
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut codons = 0;
                for g in &genomes {
                    codons += bnf::map(&grammar, black_box(g), map_options).used_codons;
                }
                codons
            })
        });
    }
    group.finish();
}

fn parse(c: &mut Criterion) {
    let Some(dir) = reference() else { return };
    for name in ["progsys/String Lengths Backwards.bnf", "PCRE.bnf"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        c.bench_function(&format!("parse/{name}"), |b| {
            b.iter(|| {
                bnf::parse_with(FileId(0), black_box(&text), &options()).grammar.unwrap().compile().unwrap()
            })
        });
    }
}

criterion_group!(benches, map, parse);
criterion_main!(benches);
