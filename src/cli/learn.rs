//! `fzb learn`: Sarsa(λ) in the simulator (composite, modular or monolithic RL) on one fold,
//! with a progress line, checkpoints (`--resume` continues a killed run to the same result), the
//! learning curve as CSV and SVG, and the best-of-run policy as a crisp table and a `.fzb` file.

use std::process::ExitCode;
use std::sync::Arc;

use fzb::operators::Modulation;
use fzb::rl::{
    self, Checkpoint, Config, Encoding, Method, MotorActions, Options, Params, Problem, TraceMode,
};
use fzb::sim::Task;

use super::files::{Disk, FoldEnvs};
use super::run_dir::{LearnRun, Progress, RunArgs, RunDir, RunKind, RunSummary};

#[derive(clap::Args)]
pub struct LearnArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Which learner: composite RL (the composite's level), modular or monolithic.
    #[arg(long, value_enum, default_value_t = Method::Composite)]
    method: Method,
    /// Total Q-value updates.
    #[arg(long, default_value_t = 20_000)]
    updates: u64,
    /// Save and score the Q-networks every this many updates.
    #[arg(long, default_value_t = 1_000)]
    every: u64,
    /// State encoding: terms (one-hot per term), memberships, crisp (one unit per variable).
    #[arg(long, value_enum, default_value_t = Encoding::Terms)]
    encoding: Encoding,
    /// Eligibility traces (docs/rl.md).
    #[arg(long, value_enum, default_value_t = TraceMode::Replacing)]
    traces: TraceMode,
    /// Composite RL: learn over all joint DOA actions, not only those giving some child FULL.
    #[arg(long)]
    no_prune: bool,
    /// Monolithic and modular RL: table A.1's motor commands (seed: 7 yaw × 5 speed [× 5 pitch])
    /// or one per motor-output term (terms).
    #[arg(long, value_enum, default_value_t = MotorActions::Seed)]
    motor_actions: MotorActions,
    /// Run the hierarchy with this modulation (original or extended) instead of the one its
    /// file declares (seed fig. 7.11).
    #[arg(long, value_parser = parse_modulation)]
    modulation: Option<Modulation>,
}

fn parse_modulation(s: &str) -> Result<Modulation, String> {
    Modulation::from_keyword(s).ok_or_else(|| format!("unknown modulation `{s}`: original or extended"))
}

pub fn run(args: &LearnArgs) -> ExitCode {
    args.run.exit_code(|| learn(args))
}

fn learn(args: &LearnArgs) -> Result<(), String> {
    let run = &args.run;
    let task = run.task()?;
    run.check_target(&task)?;
    let method = args.method;
    let options = Options {
        method,
        encoding: args.encoding,
        prune: !args.no_prune,
        hierarchy: run.hierarchy.clone(),
        motor_actions: args.motor_actions,
        modulation: args.modulation,
    };
    let problem = Arc::new(Problem::new(&run.file, &Disk, &run.behavior, &run.level, task, &options)?);
    if method != Method::Composite && args.motor_actions == MotorActions::Terms {
        eprintln!("note: --motor-actions terms: {} motor actions, not table A.1's", problem.actions.len());
    }
    let config = Config {
        params: Params { traces: args.traces, ..Params::default() },
        updates: args.updates,
        snapshot_every: args.every,
        seed: run.seed,
        fold: run.fold,
    };
    let level = if method == Method::Composite { format!("-{}", run.level) } else { String::new() };
    let out = run.out_dir(format!(
        "rl-{}-{}{level}-{}-f{}-s{}",
        method.as_str(),
        run.behavior,
        task.name(),
        run.fold,
        run.seed
    ));
    let out = RunDir::open(out, run.reuse())?;
    let resume: Option<Checkpoint> = out.resume()?;
    let FoldEnvs { train, validation, test } = FoldEnvs::load(&run.envs, &task, run.fold)?;
    eprintln!(
        "{} RL of `{}` on {}: {} module(s), {} inputs, {} actions (of {}), {} updates; {}",
        method.as_str(),
        run.behavior,
        task.name(),
        problem.modules.len(),
        problem.modules.iter().map(|m| m.inputs(problem.encoding)).sum::<usize>(),
        problem.actions.len(),
        problem.all_actions,
        config.updates,
        problem.space.describe()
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
    out.write("curve.csv", &csv)?;
    let title = format!("{} RL, {} {} on {}", method.as_str(), run.behavior, run.level, task.name());
    out.write("curve.svg", &rl::export::svg(&outcome.curve, &title))?;
    out.write("best-networks.json", &serde_json::to_string(&outcome.best).expect("networks serialise"))?;
    let mut exported = Vec::new();
    match rl::export::table(&problem, &outcome.best) {
        Ok(rows) => {
            out.write("best-policy.csv", &rl::export::csv(&problem, &rows))?;
            exported.push("best-policy.csv".to_string());
            if method == Method::Composite && args.modulation.is_some() {
                // The written file would run with its own hierarchy's modulation.
                eprintln!("note: no .fzb export under --modulation; `fzb score RUN_DIR` runs the policy");
            } else if method == Method::Composite {
                let rules = rl::export::rules(&problem, &rows);
                let name = format!("best-{}.fzb", run.behavior);
                let note = format!(
                    "learned by `fzb learn` (composite RL) on {} (fold {}, seed {}): {} updates, validation {:.3}",
                    task.name(),
                    run.fold,
                    run.seed,
                    outcome.curve[outcome.best_point].updates,
                    outcome.validation
                );
                match fzb_file(run, task, &rules, &note) {
                    Ok(text) => {
                        out.write(&name, &text)?;
                        exported.push(name);
                    }
                    Err(e) => eprintln!("warning: no .fzb export: {e}"),
                }
            }
        }
        Err(e) => eprintln!("warning: no policy table: {e}"),
    }
    let mut summary = RunSummary::new(
        run,
        &task,
        outcome.validation,
        outcome.test,
        RunKind::Learn(LearnRun {
            method,
            prune: !args.no_prune,
            motor_actions: args.motor_actions,
            modulation: args.modulation.map(|m| m.keyword().to_string()),
            updates: config.updates,
            snapshot_every: config.snapshot_every,
            encoding: args.encoding,
            traces: args.traces,
            actions: problem.actions.len(),
            best_updates: outcome.curve[outcome.best_point].updates,
            last_test: Some(outcome.last_test),
        }),
    );
    out.finish(&mut summary)?;
    println!(
        "best of run: {} updates, validation {:.3}, test {:.3} (the last snapshot's: test {:.3}); {} in {}",
        outcome.curve[outcome.best_point].updates,
        outcome.validation,
        outcome.test,
        outcome.last_test,
        if exported.is_empty() { "networks".to_string() } else { exported.join(", ") },
        out.dir.display()
    );
    Ok(())
}

/// The source with the composite's level replaced by the learned rules and the hierarchy set to
/// run that level (via the GE splicer, which does exactly this for evolved rulesets).
fn fzb_file(args: &RunArgs, task: Task, rules: &str, note: &str) -> Result<String, String> {
    let p = fzb::ge::Problem::new(
        &args.file,
        &Disk,
        args.hierarchy.as_deref(),
        &args.behavior,
        &args.level,
        task,
        None,
    )?;
    let text =
        super::provenance::mark(&p.best_source(rules)?, &args.behavior, &args.level, "fzb learn", note);
    p.plan(&p.splice(rules)?)?;
    Ok(text)
}
