//! The evolutionary run (seed §6.5, table 6.5): a generational GA on variable-length genomes of
//! 8-bit codons with tournament selection, one-point crossover, bit-flip mutation and no
//! elitism; best-of-generation scored on validation, best-of-run on test. The operators and
//! their rates can be changed ([`super::params`]: two-point crossover, per-codon mutation,
//! elitism, a genome length limit, the mapping's wraps, invalid individuals left out of
//! tournaments, a first generation grown from derivation trees: [`super::init`]).
//!
//! Reproducible bit for bit: each generation's random numbers come from its own ChaCha8 stream,
//! seeded by the run's seed and the generation number, so a run resumed from a checkpoint takes
//! exactly the path an uninterrupted one takes; fitness is a pure function of the phenotype, so
//! evaluating in parallel (and caching by phenotype) changes nothing.

use std::collections::HashMap;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::params::{Crossover, Init, Invalid};
use super::{INVALID_FITNESS, Problem};
use crate::sim::Environment;

/// Run parameters; the defaults are the seed's table 6.5.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub population: usize,
    pub generations: usize,
    pub min_codons: usize,
    pub max_codons: usize,
    pub tournament: usize,
    /// Probability that a pair of parents is crossed (else copied).
    pub crossover: f64,
    /// Probability that each bit of each codon flips.
    pub mutation_per_bit: f64,
    /// Best individuals copied unchanged into the next generation (the seed: 0).
    pub elitism: usize,
    pub seed: u64,
    pub fold: usize,
    /// One- or two-point crossover (the settings below are absent from older checkpoints,
    /// which ran with their defaults).
    #[serde(default)]
    pub crossover_kind: Crossover,
    /// Probability that each codon is replaced by a random one (after the bit flips).
    #[serde(default)]
    pub mutation_per_codon: f64,
    /// Offspring longer than this many codons are invalid (PonyGE2's `max_genome_length`).
    #[serde(default)]
    pub max_genome_length: Option<usize>,
    /// Wraps of the genome while mapping.
    #[serde(default = "default_wraps")]
    pub max_wraps: usize,
    #[serde(default)]
    pub init: Init,
    /// The deepest derivation tree of a tree initialisation (PonyGE2's `MAX_INIT_TREE_DEPTH`).
    #[serde(default = "default_init_depth")]
    pub max_init_depth: usize,
    #[serde(default)]
    pub invalid: Invalid,
}

fn default_wraps() -> usize {
    2
}

fn default_init_depth() -> usize {
    10
}

impl Default for Config {
    fn default() -> Self {
        Config {
            population: 50,
            generations: 50,
            min_codons: 50,
            max_codons: 200,
            tournament: 7,
            crossover: 1.0,
            mutation_per_bit: 0.01,
            elitism: 0,
            seed: 1,
            fold: 0,
            crossover_kind: Crossover::OnePoint,
            mutation_per_codon: 0.0,
            max_genome_length: None,
            max_wraps: default_wraps(),
            init: Init::Random,
            max_init_depth: default_init_depth(),
            invalid: Invalid::Penalise,
        }
    }
}

/// One generation's record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Generation {
    pub index: usize,
    /// Best and mean training fitness (the mean over individuals whose ruleset is valid).
    pub best_train: f64,
    pub mean_train: f64,
    /// Share of individuals with a valid ruleset.
    pub valid: f64,
    /// The best-of-generation's validation fitness.
    pub validation: f64,
    pub best_phenotype: String,
}

/// Everything needed to resume a run after generation `next - 1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    pub format: u32,
    pub config: Config,
    pub next: usize,
    pub population: Vec<Vec<u8>>,
    pub history: Vec<Generation>,
    /// The best-of-run so far: its validation fitness, phenotype, generation.
    pub best: Option<(f64, String, usize)>,
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub history: Vec<Generation>,
    /// The best-of-run ruleset (highest validation fitness over the best-of-generations).
    pub best_phenotype: String,
    pub best_generation: usize,
    pub validation: f64,
    pub test: f64,
}

fn stream(seed: u64, generation: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ (generation as u64).wrapping_add(1).wrapping_mul(0x9e3779b97f4a7c15))
}

fn random_genome(rng: &mut ChaCha8Rng, c: &Config) -> Vec<u8> {
    let n = rng.random_range(c.min_codons.max(1)..=c.max_codons.max(c.min_codons.max(1)));
    (0..n).map(|_| rng.random_range(0..=255u8)).collect()
}

/// The first, best of `tournament` individuals drawn with replacement from `pool` (indices
/// into `fitness`; every individual, or the valid ones).
fn select(rng: &mut ChaCha8Rng, fitness: &[f64], pool: &[usize], tournament: usize) -> usize {
    let mut best = pool[rng.random_range(0..pool.len())];
    for _ in 1..tournament.max(1) {
        let k = pool[rng.random_range(0..pool.len())];
        if fitness[k] > fitness[best] || (fitness[k] == fitness[best] && k < best) {
            best = k;
        }
    }
    best
}

fn mutate(rng: &mut ChaCha8Rng, g: &mut [u8], p: f64) {
    for codon in g.iter_mut() {
        for bit in 0..8 {
            if rng.random_bool(p.clamp(0.0, 1.0)) {
                *codon ^= 1 << bit;
            }
        }
    }
}

/// Each codon replaced by a random one with probability `p` (PonyGE2's int-flip per codon).
fn mutate_codons(rng: &mut ChaCha8Rng, g: &mut [u8], p: f64) {
    if p <= 0.0 {
        return;
    }
    for codon in g.iter_mut() {
        if rng.random_bool(p.min(1.0)) {
            *codon = rng.random_range(0..=255u8);
        }
    }
}

/// Two-point crossover of variable-length genomes: two cuts in each parent, the middles swapped.
fn crossover_two_point(rng: &mut ChaCha8Rng, a: &[u8], b: &[u8]) -> (Vec<u8>, Vec<u8>) {
    let cuts = |rng: &mut ChaCha8Rng, n: usize| {
        let (x, y) = (rng.random_range(0..=n), rng.random_range(0..=n));
        (x.min(y), x.max(y))
    };
    let (a1, a2) = cuts(rng, a.len());
    let (b1, b2) = cuts(rng, b.len());
    let x: Vec<u8> = a[..a1].iter().chain(&b[b1..b2]).chain(&a[a2..]).copied().collect();
    let y: Vec<u8> = b[..b1].iter().chain(&a[a1..a2]).chain(&b[b2..]).copied().collect();
    (x, y)
}

/// One-point crossover of variable-length genomes: a cut in each parent, tails swapped.
fn crossover(rng: &mut ChaCha8Rng, a: &[u8], b: &[u8]) -> (Vec<u8>, Vec<u8>) {
    let ca = rng.random_range(1..=a.len().max(1));
    let cb = rng.random_range(1..=b.len().max(1));
    let x: Vec<u8> = a[..ca.min(a.len())].iter().chain(&b[cb.min(b.len())..]).copied().collect();
    let y: Vec<u8> = b[..cb.min(b.len())].iter().chain(&a[ca.min(a.len())..]).copied().collect();
    (x, y)
}

/// Fitness of every genome: phenotypes first, each distinct phenotype evaluated once (in
/// parallel), results in population order.
fn evaluate_all(
    problem: &Problem<'_>,
    genomes: &[Vec<u8>],
    envs: &[Environment],
    cache: &mut HashMap<String, f64>,
    max_length: Option<usize>,
) -> Vec<f64> {
    let too_long = |g: &Vec<u8>| max_length.is_some_and(|m| g.len() > m);
    let phenotypes: Vec<Option<String>> =
        genomes.iter().map(|g| if too_long(g) { None } else { problem.phenotype(g) }).collect();
    let mut todo: Vec<String> =
        phenotypes.iter().flatten().filter(|p| !cache.contains_key(*p)).cloned().collect();
    todo.sort();
    todo.dedup();
    let results: Vec<f64> =
        todo.par_iter().map(|p| problem.fitness_of(p, envs).unwrap_or(INVALID_FITNESS)).collect();
    for (p, f) in todo.into_iter().zip(results) {
        cache.insert(p, f);
    }
    phenotypes.iter().map(|p| p.as_ref().map_or(INVALID_FITNESS, |p| cache[p])).collect()
}

/// Runs (or resumes) evolution. `on_generation` sees each generation and the checkpoint to save.
pub fn run(
    problem: &Problem<'_>,
    config: &Config,
    train: &[Environment],
    validation: &[Environment],
    test: &[Environment],
    resume: Option<Checkpoint>,
    on_generation: &mut dyn FnMut(&Generation, &Checkpoint),
) -> Result<Outcome, String> {
    if config.population < 2 {
        return Err("the population needs at least 2 individuals".into());
    }
    let mut state = match resume {
        Some(c) => {
            if c.config != *config {
                return Err("the checkpoint was made with other settings; resume with the same ones".into());
            }
            c
        }
        None => {
            let mut rng = stream(config.seed, usize::MAX);
            let population = match config.init {
                Init::Random => (0..config.population).map(|_| random_genome(&mut rng, config)).collect(),
                Init::Sensible | Init::PiGrow => super::init::population(
                    &mut rng,
                    &problem.compiled,
                    problem.map_options,
                    config.population,
                    config.max_init_depth,
                    config.init == Init::Sensible,
                )?,
            };
            Checkpoint {
                format: 1,
                config: config.clone(),
                next: 0,
                population,
                history: Vec::new(),
                best: None,
            }
        }
    };
    let mut train_cache = HashMap::new();
    let mut validation_cache: HashMap<String, f64> = HashMap::new();
    while state.next < config.generations {
        let g = state.next;
        let fitness =
            evaluate_all(problem, &state.population, train, &mut train_cache, config.max_genome_length);
        let best = (0..fitness.len()).fold(0, |b, k| if fitness[k] > fitness[b] { k } else { b });
        let valid: Vec<f64> = fitness.iter().copied().filter(|f| *f > INVALID_FITNESS).collect();
        let phenotype = problem.phenotype(&state.population[best]).unwrap_or_default();
        let validation_fitness = if fitness[best] > INVALID_FITNESS {
            match validation_cache.get(&phenotype) {
                Some(v) => *v,
                None => {
                    let v = problem.fitness_of(&phenotype, validation).unwrap_or(INVALID_FITNESS);
                    validation_cache.insert(phenotype.clone(), v);
                    v
                }
            }
        } else {
            INVALID_FITNESS
        };
        let record = Generation {
            index: g,
            best_train: fitness[best],
            mean_train: if valid.is_empty() {
                INVALID_FITNESS
            } else {
                valid.iter().sum::<f64>() / valid.len() as f64
            },
            valid: valid.len() as f64 / fitness.len() as f64,
            validation: validation_fitness,
            best_phenotype: phenotype.clone(),
        };
        if validation_fitness > INVALID_FITNESS
            && state.best.as_ref().is_none_or(|(v, _, _)| validation_fitness > *v)
        {
            state.best = Some((validation_fitness, phenotype, g));
        }
        // Breed the next generation from this one's stream.
        let mut rng = stream(config.seed, g);
        let mut next: Vec<Vec<u8>> = Vec::with_capacity(config.population);
        let mut order: Vec<usize> = (0..fitness.len()).collect();
        order.sort_by(|a, b| fitness[*b].total_cmp(&fitness[*a]).then(a.cmp(b)));
        next.extend(
            order.iter().take(config.elitism.min(config.population)).map(|k| state.population[*k].clone()),
        );
        let everyone: Vec<usize> = (0..fitness.len()).collect();
        let valid_ones: Vec<usize> =
            everyone.iter().copied().filter(|k| fitness[*k] > INVALID_FITNESS).collect();
        let pool = match config.invalid {
            Invalid::Exclude if !valid_ones.is_empty() => &valid_ones,
            _ => &everyone,
        };
        while next.len() < config.population {
            let a = &state.population[select(&mut rng, &fitness, pool, config.tournament)];
            let b = &state.population[select(&mut rng, &fitness, pool, config.tournament)];
            let (mut x, mut y) = if rng.random_bool(config.crossover.clamp(0.0, 1.0)) {
                match config.crossover_kind {
                    Crossover::OnePoint => crossover(&mut rng, a, b),
                    Crossover::TwoPoint => crossover_two_point(&mut rng, a, b),
                }
            } else {
                (a.clone(), b.clone())
            };
            mutate(&mut rng, &mut x, config.mutation_per_bit);
            mutate(&mut rng, &mut y, config.mutation_per_bit);
            mutate_codons(&mut rng, &mut x, config.mutation_per_codon);
            mutate_codons(&mut rng, &mut y, config.mutation_per_codon);
            next.push(x);
            if next.len() < config.population {
                next.push(y);
            }
        }
        state.population = next;
        state.history.push(record);
        state.next = g + 1;
        on_generation(state.history.last().expect("just pushed"), &state);
    }
    let (validation, best_phenotype, best_generation) = state
        .best
        .clone()
        .ok_or("no generation produced a valid ruleset; try more generations or a larger population")?;
    let test_fitness = problem.fitness_of(&best_phenotype, test)?;
    Ok(Outcome { history: state.history, best_phenotype, best_generation, validation, test: test_fitness })
}
