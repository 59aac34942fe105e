//! `fzb learn`: Sarsa(λ) in the simulator (composite, modular or monolithic RL) on one fold,
//! with a progress line, checkpoints (`--resume` continues a killed run to the same result), the
//! learning curve as CSV and SVG, and the best-of-run policy as a crisp table and a `.fzb` file.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use fzb::rl::{self, Checkpoint, Config, Encoding, Method, Options, Params, Problem, TraceMode};
use fzb::sim::Task;

use super::run_dir::{FoldEnvs, Progress, RunDir, Summary, read_run_file};
use super::{Disk, fail};

#[derive(clap::Args)]
pub struct LearnArgs {
    /// The .fzb file declaring the composite and a hierarchy that runs it.
    file: String,
    /// The composite learned (composite RL) or whose primitives are learned (modular, monolithic).
    #[arg(long)]
    behavior: String,
    /// The abstraction level: the composite's state (composite RL).
    #[arg(long, default_value = "full")]
    level: String,
    /// The task, e.g. `ca-gs-2d`.
    #[arg(long)]
    task: String,
    /// composite, modular or monolithic.
    #[arg(long, default_value = "composite")]
    method: String,
    #[arg(long)]
    hierarchy: Option<String>,
    #[arg(long, default_value_t = 0)]
    fold: usize,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Total Q-value updates.
    #[arg(long, default_value_t = 20_000)]
    updates: u64,
    /// Save and score the Q-networks every this many updates.
    #[arg(long, default_value_t = 1_000)]
    every: u64,
    /// State encoding: terms (one-hot per term), memberships, crisp (one unit per variable).
    #[arg(long, default_value = "terms")]
    encoding: String,
    /// Eligibility traces: replacing, replacing-reset or accumulating (docs/rl.md).
    #[arg(long, default_value = "replacing")]
    traces: String,
    /// Composite RL: learn over all joint DOA actions, not only those giving some child FULL.
    #[arg(long)]
    no_prune: bool,
    /// The run directory (default: runs/rl-METHOD-BEHAVIOR-LEVEL-TASK-fFOLD-sSEED).
    #[arg(long)]
    out: Option<String>,
    /// Continue the run in --out from its checkpoint.
    #[arg(long)]
    resume: bool,
    /// The environment sets' folder.
    #[arg(long, default_value = "data/envs")]
    envs: String,
}

pub fn run(args: &LearnArgs) -> ExitCode {
    match learn(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

fn learn(args: &LearnArgs) -> Result<(), String> {
    let task = Task::parse(&args.task)?;
    if args.fold >= 10 {
        return Err(format!("fold {} does not exist: folds are 0 to 9", args.fold));
    }
    let method = Method::parse(&args.method)?;
    let options = Options {
        method,
        encoding: Encoding::parse(&args.encoding)?,
        prune: !args.no_prune,
        hierarchy: args.hierarchy.clone(),
    };
    let problem = Arc::new(Problem::new(&args.file, &Disk, &args.behavior, &args.level, task, &options)?);
    let config = Config {
        params: Params { traces: TraceMode::parse(&args.traces)?, ..Params::default() },
        updates: args.updates,
        snapshot_every: args.every,
        seed: args.seed,
        fold: args.fold,
    };
    let level = if method == Method::Composite { format!("-{}", args.level) } else { String::new() };
    let out = PathBuf::from(args.out.clone().unwrap_or_else(|| {
        format!(
            "runs/rl-{}-{}{level}-{}-f{}-s{}",
            method.as_str(),
            args.behavior,
            task.name(),
            args.fold,
            args.seed
        )
    }));
    let out = RunDir::create(out)?;
    let resume: Option<Checkpoint> = out.resume(args.resume)?;
    let FoldEnvs { train, validation, test } = FoldEnvs::load(&args.envs, &task, args.fold)?;
    eprintln!(
        "{} RL of `{}` on {}: {} module(s), {} inputs, {} actions (of {}), {} updates",
        method.as_str(),
        args.behavior,
        task.name(),
        problem.modules.len(),
        problem.modules.iter().map(|m| m.inputs(problem.encoding)).sum::<usize>(),
        problem.actions.len(),
        problem.all_actions,
        config.updates
    );
    let progress = Progress::new(resume.as_ref().map_or(0, |c| c.learners[0].updates), config.updates);
    let mut save_error = None;
    let mut on_checkpoint = |c: &Checkpoint| {
        // Atomically: a run killed mid-write keeps the previous checkpoint.
        if let Err(e) = out.save(c) {
            save_error = Some(e);
        }
        let Some(p) = c.curve.last() else { return };
        let best = c.best.as_ref().map_or(f64::NAN, |(i, _)| c.curve[*i].validation);
        progress.show(
            p.updates,
            &format!(
                "updates {:>9}  episodes {:>5}  train {:>8.2}  validation {:>8.2}  best {:>8.2}",
                p.updates, p.episodes, p.train, p.validation, best
            ),
        );
    };
    let outcome = rl::run(&problem, &config, &train, &validation, &test, resume, &mut on_checkpoint)?;
    progress.finish();
    if let Some(e) = save_error {
        return Err(e);
    }
    let mut csv = String::from("updates,episodes,train,validation\n");
    for p in &outcome.curve {
        csv.push_str(&format!("{},{},{},{}\n", p.updates, p.episodes, p.train, p.validation));
    }
    write(&out.join("curve.csv"), &csv)?;
    let title = format!("{} RL, {} {} on {}", method.as_str(), args.behavior, args.level, task.name());
    write(&out.join("curve.svg"), &rl::export::svg(&outcome.curve, &title))?;
    write(
        &out.join("best-networks.json"),
        &serde_json::to_string(&outcome.best).expect("networks serialise"),
    )?;
    let mut exported = Vec::new();
    match rl::export::table(&problem, &outcome.best) {
        Ok(rows) => {
            write(&out.join("best-policy.csv"), &rl::export::csv(&problem, &rows))?;
            exported.push("best-policy.csv".to_string());
            if method == Method::Composite {
                let rules = rl::export::rules(&problem, &rows);
                let name = format!("best-{}.fzb", args.behavior);
                match fzb_file(args, task, &rules) {
                    Ok(text) => {
                        write(&out.join(&name), &text)?;
                        exported.push(name);
                    }
                    Err(e) => eprintln!("warning: no .fzb export: {e}"),
                }
            }
        }
        Err(e) => eprintln!("warning: no policy table: {e}"),
    }
    let summary = serde_json::json!({
        "file": args.file, "behavior": args.behavior, "level": args.level, "task": task.name(),
        "method": method.as_str(), "hierarchy": args.hierarchy, "prune": !args.no_prune,
        "fold": args.fold, "seed": args.seed, "updates": config.updates,
        "snapshot_every": config.snapshot_every, "encoding": args.encoding, "traces": args.traces,
        "actions": problem.actions.len(), "best_updates": outcome.curve[outcome.best_point].updates,
        "validation": outcome.validation, "test": outcome.test, "seconds": progress.seconds(),
    });
    write(&out.join("summary.json"), &format!("{summary:#}\n"))?;
    println!(
        "best of run: {} updates, validation {:.3}, test {:.3}; {} in {}",
        outcome.curve[outcome.best_point].updates,
        outcome.validation,
        outcome.test,
        if exported.is_empty() { "networks".to_string() } else { exported.join(", ") },
        out.dir.display()
    );
    Ok(())
}

/// The source with the composite's level replaced by the learned rules and the hierarchy set to
/// run that level (via the GE splicer, which does exactly this for evolved rulesets).
fn fzb_file(args: &LearnArgs, task: Task, rules: &str) -> Result<String, String> {
    let p = fzb::ge::Problem::new(
        &args.file,
        &Disk,
        args.hierarchy.as_deref(),
        &args.behavior,
        &args.level,
        task,
        None,
    )?;
    let text = p.best_source(rules)?;
    p.plan(&p.splice(rules)?)?;
    Ok(text)
}

/// The best-of-run policy of a finished run directory, rebuilt from its `summary.json` (file,
/// behavior, level, method, encoding) and `best-networks.json`: what `fzb score RUN_DIR` runs.
pub fn load_policy(
    dir: &Path,
    summary: &Summary,
    task: Task,
) -> Result<(Arc<Problem>, Vec<rl::Learner>), String> {
    let options = Options {
        method: Method::parse(&summary.text("method")?)?,
        encoding: Encoding::parse(&summary.text("encoding")?)?,
        prune: summary.get("prune").and_then(|v| v.as_bool()).unwrap_or(true),
        hierarchy: summary.get("hierarchy").and_then(|v| v.as_str()).map(str::to_string),
    };
    let problem = Problem::new(
        &summary.text("file")?,
        &Disk,
        &summary.text("behavior")?,
        &summary.text("level")?,
        task,
        &options,
    )?;
    let learners: Vec<rl::Learner> = serde_json::from_str(&read_run_file(dir, "best-networks.json")?)
        .map_err(|e| format!("`{}`: {e}", dir.join("best-networks.json").display()))?;
    if let Err(e) = rl::run::fit(&problem, &learners) {
        return Err(format!(
            "the networks in `{}` do not fit `{}` as it is now (was the file changed since the run?): {e}",
            dir.display(),
            summary.text("file")?
        ));
    }
    Ok((Arc::new(problem), learners))
}
