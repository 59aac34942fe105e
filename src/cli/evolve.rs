//! `fzb grammar` (derive a composite's BNF grammar) and `fzb evolve` (grammatical evolution in
//! the simulator, with checkpoints, a CSV and an SVG of the run, and the best ruleset as `.fzb`).

use std::process::ExitCode;

use fzb::ge::{self, Checkpoint, Config, Problem};

use super::diagnostics::{DiagnosticOutput, fail};
use super::files::{Disk, FoldEnvs, write_out};
use super::run_dir::{EvolveRun, Progress, RunArgs, RunDir, RunKind, RunSummary};

#[derive(clap::Args)]
pub struct GrammarArgs {
    /// The .fzb file declaring the composite.
    file: String,
    /// The composite whose ruleset is evolved.
    #[arg(long)]
    behavior: String,
    /// The abstraction level (its `reads` give the antecedent variables).
    #[arg(long, default_value = "full")]
    level: String,
    /// Motor consequents over the joint state of every primitive below (seed fig. 5.5).
    #[arg(long)]
    monolithic: bool,
    /// Bias toward more rules with a weight instead of the seed's duplicated alternative.
    #[arg(long)]
    weighted: bool,
    /// Write the grammar here instead of standard output.
    #[arg(short, long)]
    output: Option<String>,
}

pub fn grammar(args: &GrammarArgs) -> ExitCode {
    let checked = fzb::check(&args.file, &Disk);
    let Some(model) = checked.model else {
        DiagnosticOutput::SHORT.print(&checked.diagnostics, &checked.sources);
        return fail(format!("`{}` has errors", args.file));
    };
    if !args.monolithic {
        if let Err(e) = super::suggest::composite_level(&model, &args.behavior, &args.level) {
            return fail(e);
        }
    }
    let bias = if args.weighted { ge::derive::Bias::Weight } else { ge::derive::Bias::Duplicate };
    let g = if args.monolithic {
        ge::derive::monolithic_grammar(&model, &args.behavior, bias)
    } else {
        ge::derive::composite_grammar(&model, &args.behavior, &args.level, bias)
    };
    match g {
        Ok(g) => write_out(args.output.as_deref(), &fzb::bnf::print::print(&g)),
        Err(e) => fail(e),
    }
}

#[derive(clap::Args)]
pub struct EvolveArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Evolve from this grammar file instead of the derived one.
    #[arg(long)]
    grammar: Option<String>,
    /// Monolithic GE (seed fig. 5.5): evolve the motor rules of one primitive over the joint
    /// state of every primitive below --behavior (its hierarchy replaced; --level is ignored).
    #[arg(long)]
    monolithic: bool,
    /// A parameter file (TOML, docs/evolution.md): the settings below by name; options given on
    /// the command line override it, and both the seed's table 6.5.
    #[arg(long, value_name = "FILE")]
    params: Option<String>,
    #[command(flatten)]
    settings: GeSettings,
}

/// The GE settings as options (each also a key of `--params`); unset ones keep table 6.5's.
#[derive(clap::Args)]
struct GeSettings {
    /// Generations to run, numbered from 0 [default: 50].
    #[arg(long)]
    generations: Option<usize>,
    /// Individuals per generation [default: 50].
    #[arg(long)]
    population: Option<usize>,
    /// Tournament size [default: 7].
    #[arg(long)]
    tournament: Option<usize>,
    /// Crossover kind [default: one-point].
    #[arg(long, value_enum)]
    crossover: Option<ge::params::Crossover>,
    /// Probability that a pair of parents is crossed [default: 1].
    #[arg(long)]
    crossover_probability: Option<f64>,
    /// Probability that each bit of each codon flips [default: 0.01].
    #[arg(long)]
    mutation_per_bit: Option<f64>,
    /// Probability that each codon is replaced by a random one [default: 0].
    #[arg(long)]
    mutation_per_codon: Option<f64>,
    /// Best individuals copied unchanged into the next generation [default: 0].
    #[arg(long)]
    elitism: Option<usize>,
    /// Fewest codons of an initial genome [default: 50].
    #[arg(long)]
    min_codons: Option<usize>,
    /// Most codons of an initial genome [default: 200].
    #[arg(long)]
    max_codons: Option<usize>,
    /// Offspring with more codons are invalid [default: no limit].
    #[arg(long)]
    max_genome_length: Option<usize>,
    /// Wraps of the genome while mapping [default: 2].
    #[arg(long)]
    max_wraps: Option<usize>,
    /// How the first generation is made [default: random].
    #[arg(long, value_enum)]
    init: Option<ge::params::Init>,
    /// Deepest derivation tree of `sensible` and `pi-grow` initialisation [default: 10].
    #[arg(long)]
    max_init_depth: Option<usize>,
    /// Invalid individuals: penalised (fitness −1e6) or left out of tournaments [default: penalise].
    #[arg(long, value_enum)]
    invalid: Option<ge::params::Invalid>,
}

impl GeSettings {
    fn params(&self) -> ge::params::Params {
        ge::params::Params {
            population: self.population,
            generations: self.generations,
            tournament: self.tournament,
            crossover: self.crossover,
            crossover_probability: self.crossover_probability,
            mutation_per_bit: self.mutation_per_bit,
            mutation_per_codon: self.mutation_per_codon,
            elitism: self.elitism,
            min_codons: self.min_codons,
            max_codons: self.max_codons,
            max_genome_length: self.max_genome_length,
            max_wraps: self.max_wraps,
            init: self.init,
            max_init_depth: self.max_init_depth,
            invalid: self.invalid,
        }
    }
}

/// The run's configuration: table 6.5, then `--params FILE`, then the options.
fn config(args: &EvolveArgs) -> Result<Config, String> {
    let file = match &args.params {
        Some(path) => {
            let text = super::read::text(path).map_err(|e| format!("cannot read `{path}`: {e}"))?;
            ge::params::Params::from_toml(&text).map_err(|e| format!("`{path}`: {e}"))?
        }
        None => ge::params::Params::default(),
    };
    let params = file.overridden_by(&args.settings.params());
    params.config(args.run.seed, args.run.fold).map_err(|e| match &args.params {
        Some(path) => format!("GE settings (`{path}` and options): {e}"),
        None => format!("GE settings: {e}"),
    })
}

pub fn evolve(args: &EvolveArgs) -> ExitCode {
    args.run.exit_code(|| evolve_inner(args))
}

fn evolve_inner(args: &EvolveArgs) -> Result<(), String> {
    let run = &args.run;
    let task = run.task()?;
    run.check_target(&task)?;
    let user_grammar = match &args.grammar {
        Some(path) => {
            let text = super::read::text(path).map_err(|e| format!("cannot read `{path}`: {e}"))?;
            Some(fzb::bnf::parse::parse(&text).map_err(|e| format!("`{path}`: {e}"))?)
        }
        None => None,
    };
    let from_file = user_grammar.is_some();
    let config = config(args)?;
    let mut problem = if args.monolithic {
        Problem::monolithic(&run.file, &Disk, &run.behavior, task, user_grammar)?
    } else {
        Problem::new(
            &run.file,
            &Disk,
            run.hierarchy.as_deref(),
            &run.behavior,
            &run.level,
            task,
            user_grammar,
        )?
    };
    problem.map_options.max_wraps = config.max_wraps;
    if from_file {
        probe_grammar(&problem)?;
    }
    match &problem.monolithic {
        Some(t) => eprintln!(
            "monolithic GE of `{}` on {}: one primitive over {} state variables, rules for {}; {}",
            run.behavior,
            task.name(),
            t.state.len(),
            t.outputs.join(", "),
            problem.space.describe()
        ),
        None => eprintln!(
            "GE of `{}` at level `{}` on {}: {}",
            run.behavior,
            run.level,
            task.name(),
            problem.space.describe()
        ),
    }
    let out = run.out_dir(format!(
        "{}-{}-{}-f{}-s{}",
        run.behavior,
        problem.level,
        task.name(),
        run.fold,
        run.seed
    ));
    let out = RunDir::open(out, run.reuse())?;
    let resume: Option<Checkpoint> = out.resume()?;
    let FoldEnvs { train, validation, test } = FoldEnvs::load(&run.envs, &task, run.fold)?;
    out.write("grammar.bnf", &fzb::bnf::print::print(&problem.grammar))?;
    out.write("params.toml", &ge::params::to_toml(&config))?;
    let progress = Progress::new(resume.as_ref().map_or(0, |c| c.next) as u64, config.generations as u64);
    let mut save_error = None;
    let mut on_generation = |g: &ge::Generation, c: &Checkpoint| {
        if let Err(e) = out.save(c) {
            save_error = Some(e);
        }
        // Generations are numbered from 0, as in generations.csv and the summary.
        progress.show(
            (g.index + 1) as u64,
            &format!(
                "gen {:>3} of 0–{}  best {:>8.2}  mean {:>8.2}  valid {:>3.0}%  validation {:>8.2}",
                g.index,
                config.generations.saturating_sub(1),
                g.best_train,
                g.mean_train,
                100.0 * g.valid,
                g.validation
            ),
        );
    };
    let outcome = ge::run(&problem, &config, &train, &validation, &test, resume, &mut on_generation)?;
    progress.finish();
    if let Some(e) = save_error {
        return Err(e);
    }
    let mut csv = String::from("generation,best_train,mean_train,valid,best_validation\n");
    for g in &outcome.history {
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            g.index, g.best_train, g.mean_train, g.valid, g.validation
        ));
    }
    out.write("generations.csv", &csv)?;
    out.write(
        "fitness.svg",
        &ge::plot::svg(&outcome.history, &format!("{} {} on {}", run.behavior, problem.level, task.name())),
    )?;
    // Monolithic GE's rules are in the generated primitive, run by the generated root.
    let (marked, marked_level) = match &problem.monolithic {
        Some(t) => (t.root.as_str(), "full"),
        None => (run.behavior.as_str(), run.level.as_str()),
    };
    let best = super::provenance::mark(
        &problem.best_source(&outcome.best_phenotype)?,
        marked,
        marked_level,
        "fzb evolve",
        &format!(
            "evolved by `fzb evolve` on {} (fold {}, seed {}): generation {}, validation {:.3}",
            task.name(),
            run.fold,
            run.seed,
            outcome.best_generation,
            outcome.validation
        ),
    );
    let best_name = format!("best-{}.fzb", run.behavior);
    out.write(&best_name, &best)?;
    let mut summary = RunSummary::new(
        run,
        &task,
        outcome.validation,
        outcome.test,
        RunKind::Evolve(EvolveRun {
            generations: config.generations,
            population: config.population,
            best_generation: outcome.best_generation,
            best_rules: outcome.best_phenotype.clone(),
            monolithic: Some(problem.monolithic.is_some()),
        }),
    );
    out.finish(&mut summary)?;
    println!(
        "best of run: generation {}, validation {:.3}, test {:.3}; ruleset in {}",
        outcome.best_generation,
        outcome.validation,
        outcome.test,
        out.join(&best_name).display()
    );
    if problem.monolithic.is_some() {
        println!("(score it with `fzb score FILE --hierarchy {} --task {}`)", problem.hierarchy, task.name());
    }
    Ok(())
}

/// A user's grammar must produce rulesets of this composite: map a few genomes and check.
fn probe_grammar(problem: &Problem<'_>) -> Result<(), String> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut last = String::from("no sampled genome maps to a phenotype");
    for _ in 0..30 {
        let n = rng.random_range(50..=200);
        let genome: Vec<u8> = (0..n).map(|_| rng.random_range(0..=255u8)).collect();
        if let Some(p) = problem.phenotype(&genome) {
            match problem.splice(&p).and_then(|s| problem.plan(&s)) {
                Ok(_) => return Ok(()),
                Err(e) => {
                    last =
                        format!("phenotype `{}` is not a ruleset of `{}`: {e}", p.trim(), problem.composite)
                }
            }
        }
    }
    let hint = if last.contains("E0303") && problem.monolithic.is_none() {
        "\nhint: motor rules (a `fzb grammar --monolithic` grammar) evolve with `fzb evolve --monolithic`"
    } else {
        ""
    };
    Err(format!(
        "the grammar does not produce rulesets of `{}` at level `{}`: {last}{hint}",
        problem.composite, problem.level
    ))
}
