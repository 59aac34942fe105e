//! `fzb simulate`, `fzb score`, `fzb envs`: the navigation simulator from the command line.

use std::path::Path;
use std::process::ExitCode;

use fzb::sim::{self, Controller, Subset, Task, constants};

use super::diagnostics::{DiagnosticFlags, fail, fail_usage};
use super::files::{
    Networks, ResultFormat, env_path, load_plan, load_policy, load_ruleset, read_env, write_out,
};
use super::run_dir::{RunKind, RunSummary};

#[derive(clap::Args)]
pub struct SimulateArgs {
    /// The hierarchy's .fzb file.
    file: String,
    /// The hierarchy to run (default: the first the file itself declares).
    #[arg(long)]
    hierarchy: Option<String>,
    /// The task, e.g. `ca-gs-2d` (`fzb envs list` lists them).
    #[arg(long)]
    task: String,
    /// How the episode's result is printed.
    #[arg(long, value_enum, default_value_t = ResultFormat::Text)]
    format: ResultFormat,
    /// An environment file (e.g. data/envs/ca-gs-2d/ca-gs-2d-00.json).
    #[arg(long)]
    env: String,
    /// Write every agent's state at every step as CSV.
    #[arg(long, value_name = "OUT.csv")]
    trace: Option<String>,
    /// Draw the world and the paths (seen from above).
    #[arg(long, value_name = "OUT.svg")]
    svg: Option<String>,
    /// Write a self-contained HTML page that replays the episode: the world, a step slider, each
    /// behavior's DOA and priority over time, the selected agent's sensors (docs/simulator.md).
    #[arg(long, value_name = "OUT.html")]
    html: Option<String>,
    #[command(flatten)]
    diagnostics: DiagnosticFlags,
}

#[derive(clap::Args)]
pub struct ScoreArgs {
    /// The hierarchy's .fzb file, or a finished run directory: an `fzb learn` run's best-of-run
    /// policy (or with `--last` its last snapshot's), as learned (greedy on the networks), or an
    /// `fzb evolve` run's best-of-run ruleset (`best_rules` in its summary) in the hierarchy it
    /// evolved in.
    file: String,
    /// The hierarchy to run (default: the first the file itself declares).
    #[arg(long)]
    hierarchy: Option<String>,
    /// The task, e.g. `ca-gs-2d` (for a run directory: the run's task by default).
    #[arg(long)]
    task: Option<String>,
    /// The fold (0–9): it tests on fold K, validates on fold K+1, trains on the others (default
    /// 0; for a run directory, the run's fold).
    #[arg(long)]
    fold: Option<usize>,
    /// Which environments of the fold (`--set` is an old name of this option).
    #[arg(long = "subset", alias = "set", value_enum, default_value_t = Subset::All)]
    subset: Subset,
    /// How results are printed.
    #[arg(long, value_enum, default_value_t = ResultFormat::Text)]
    format: ResultFormat,
    /// Also measure which behaviors the hierarchy uses: each behavior's mean DOA over every
    /// agent's every decision, and the share of decisions in which it ran (a DOA above zero and
    /// not below its threshold).
    #[arg(long)]
    doa: bool,
    /// For an `fzb learn` run directory: score the networks at the end of the run (the last
    /// snapshot's, from its `checkpoint.json`) instead of the best of run.
    #[arg(long)]
    last: bool,
    /// The environment sets' folder.
    #[arg(long, default_value = "data/envs")]
    envs: String,
    #[command(flatten)]
    diagnostics: DiagnosticFlags,
}

#[derive(clap::Subcommand)]
pub enum EnvsCommand {
    /// Generate a task's 40 environments (appendix B) into DIR/TASK/.
    Generate {
        /// The task, e.g. `ca-gs-2d`, or `all`.
        #[arg(long)]
        task: String,
        /// The generator's seed (the committed sets use the default).
        #[arg(long, default_value_t = constants::DEFAULT_SEED)]
        seed: u64,
        /// The folder the sets are written to (one subfolder per task).
        #[arg(long, default_value = "data/envs")]
        out: String,
    },
    /// List the tasks and the environments present.
    List {
        /// The environment sets' folder.
        #[arg(long, default_value = "data/envs")]
        envs: String,
        /// How the list is printed.
        #[arg(long, value_enum, default_value_t = ResultFormat::Text)]
        format: ResultFormat,
    },
}

fn task(name: &str) -> Result<Task, ExitCode> {
    super::suggest::task(name).map_err(fail)
}

pub fn simulate(args: &SimulateArgs) -> ExitCode {
    let task = match task(&args.task) {
        Ok(t) => t,
        Err(c) => return c,
    };
    let env = match read_env(Path::new(&args.env)) {
        Ok(e) => e,
        Err(e) => return fail(e),
    };
    if env.task != task {
        eprintln!(
            "warning: `{}` was generated for task `{}`, running it as `{}`",
            args.env,
            env.task,
            task.name()
        );
    }
    let plan = match load_plan(&args.file, args.hierarchy.as_deref(), &args.diagnostics.output()) {
        Ok(p) => p,
        Err(c) => return c,
    };
    super::mismatch::warn(&plan, &task);
    // The replay records the same episode (the same loop, with a hook that copies the DOAs).
    let (episode, rows, recording) = if args.html.is_some() {
        match fzb::replay::record(&plan, task, &env) {
            Ok(r) => (r.episode.clone(), Vec::new(), Some(r)),
            Err(e) => return fail(e),
        }
    } else {
        let mut controller = match Controller::new(plan) {
            Ok(c) => c,
            Err(e) => return fail(e),
        };
        let mut rows = Vec::new();
        let want_rows = args.trace.is_some() || args.svg.is_some();
        match sim::run_episode(&mut controller, task, &env, want_rows.then_some(&mut rows)) {
            Ok(e) => (e, rows, None),
            Err(e) => return fail(e),
        }
    };
    let rows = recording.as_ref().map_or(&rows, |r| &r.trace);
    let summary = format!(
        "{}: {} after {} steps, total reward {:.3}",
        env.name,
        episode.outcome.as_str(),
        episode.steps,
        episode.reward
    );
    if let Some(path) = &args.trace {
        let mut csv =
            String::from("step,agent,x,y,z,yaw,pitch,speed,steer_yaw,steer_pitch,steer_speed,reward");
        for n in sim::SENSOR_NAMES {
            csv.push(',');
            csv.push_str(n);
        }
        csv.push('\n');
        for r in rows {
            csv.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                r.step,
                r.agent,
                r.position[0],
                r.position[1],
                r.position[2],
                r.yaw,
                r.pitch,
                r.speed,
                r.commands[0],
                r.commands[1],
                r.commands[2],
                r.reward
            ));
            for x in r.sensors {
                csv.push_str(&format!(",{x}"));
            }
            csv.push('\n');
        }
        if write_out(Some(path), &csv) != ExitCode::SUCCESS {
            return ExitCode::FAILURE;
        }
    }
    if let Some(path) = &args.svg {
        let picture = sim::svg::render(&env, rows, &format!("{} — {summary}", task.name()));
        if write_out(Some(path), &picture) != ExitCode::SUCCESS {
            return ExitCode::FAILURE;
        }
    }
    if let (Some(path), Some(rec)) = (&args.html, &recording) {
        let page = fzb::replay::page(rec, &format!("{} — {summary}", task.name()));
        if write_out(Some(path), &page) != ExitCode::SUCCESS {
            return ExitCode::FAILURE;
        }
    }
    if args.format == ResultFormat::Json {
        let value = serde_json::json!({
            "task": task.name(),
            "env": env.name,
            "outcome": episode.outcome.as_str(),
            "steps": episode.steps,
            "reward": episode.reward,
        });
        println!("{value}");
    } else {
        println!("{summary}");
    }
    ExitCode::SUCCESS
}

pub fn score(args: &ScoreArgs) -> ExitCode {
    let run_dir = Path::new(&args.file).is_dir();
    // A run directory's own task and fold are the defaults (its summary says them).
    let summary = if run_dir {
        match RunSummary::read(Path::new(&args.file)) {
            Ok(s) => Some(s),
            Err(e) => return fail(e),
        }
    } else {
        None
    };
    let run_task = summary.as_ref().map(|s| s.task.clone());
    let run_fold = summary.as_ref().map(|s| s.fold);
    let Some(task_name) = args.task.clone().or_else(|| run_task.clone()) else {
        return fail_usage("--task is required: the task to score in, e.g. `--task ca-gs-2d`");
    };
    if let (Some(own), true) = (&run_task, run_task.as_deref() != Some(task_name.as_str())) {
        eprintln!("warning: the run was on `{own}`; scoring it on `{task_name}`");
    }
    let task = match task(&task_name) {
        Ok(t) => t,
        Err(c) => return c,
    };
    let fold = args.fold.or(run_fold).unwrap_or(0);
    if run_dir && args.hierarchy.is_some() {
        eprintln!("warning: --hierarchy is ignored for a run directory (its summary names the hierarchy)");
    }
    if args.last && !matches!(summary.as_ref().map(|s| &s.run), Some(RunKind::Learn(_))) {
        return fail_usage("--last scores an `fzb learn` run directory's last networks; this is not one");
    }
    if let (Some(RunKind::Learn(_)), true) = (summary.as_ref().map(|s| &s.run), args.doa) {
        return fail_usage(
            "--doa measures a .fzb hierarchy's rulesets; a learned run's composites act through its networks",
        );
    }
    let subset = args.subset;
    if fold >= constants::ENVIRONMENTS / constants::FOLD_SIZE {
        return fail(format!("fold {fold} does not exist: folds are 0 to 9"));
    }
    if let Err(code) = super::files::envs_present(&args.envs, &task) {
        return code;
    }
    let mut envs = Vec::new();
    for i in sim::fold_indices(fold, subset) {
        match read_env(&env_path(&args.envs, &task, i)) {
            Ok(e) => envs.push(e),
            Err(e) => {
                return fail(format!(
                    "{e}\nhint: the committed sets live in data/envs (run from the repository), or make them with \
                     `fzb envs generate --task {} --out {}`",
                    task.name(),
                    args.envs
                ));
            }
        }
    }
    // (`usage`: each behavior's DOA under `--doa`, with the number of decisions.)
    let scored = match &summary {
        // A finished `fzb learn` run: its best-of-run (or last) policy, acting greedily.
        Some(summary @ RunSummary { run: RunKind::Learn(_), .. }) => {
            let networks = if args.last { Networks::Last } else { Networks::Best };
            score_learned(&args.file, summary, task, &envs, networks)
        }
        // A finished `fzb evolve` run: its best-of-run ruleset in its hierarchy.
        Some(summary) => load_ruleset(Path::new(&args.file), summary, task)
            .and_then(|plan| score_plan(&plan, task, &envs, args.doa)),
        None => match load_plan(&args.file, args.hierarchy.as_deref(), &args.diagnostics.output()) {
            Ok(plan) => score_plan(&plan, task, &envs, args.doa),
            Err(c) => return c,
        },
    };
    let (episodes, usage) = match scored {
        Ok(x) => x,
        Err(e) => return fail(e),
    };
    let mean = sim::mean_reward(&episodes);
    if args.format == ResultFormat::Json {
        let rows: Vec<serde_json::Value> = episodes
            .iter()
            .map(|e| {
                serde_json::json!({"env": e.env, "reward": e.reward, "steps": e.steps, "outcome": e.outcome.as_str()})
            })
            .collect();
        let mut value = serde_json::json!({"task": task.name(), "mean": mean, "environments": rows});
        if let Some((usage, decisions)) = &usage {
            value["doa"] = serde_json::json!({"decisions": decisions, "behaviors": usage});
        }
        println!("{value}");
        return ExitCode::SUCCESS;
    }
    println!("{:<24} {:>10} {:>6} outcome", "environment", "reward", "steps");
    for e in &episodes {
        println!("{:<24} {:>10.3} {:>6} {}", e.env, e.reward, e.steps, e.outcome.as_str());
    }
    let count = |o: sim::Outcome| episodes.iter().filter(|e| e.outcome == o).count();
    println!(
        "{}: mean reward {mean:.3} over {} environments ({} goal, {} collision, {} timeout)",
        task.name(),
        episodes.len(),
        count(sim::Outcome::Goal),
        count(sim::Outcome::Collision),
        count(sim::Outcome::Timeout)
    );
    if let Some((usage, decisions)) = &usage {
        println!("\n{:<24} {:>8} {:>9}  (over {decisions} decisions)", "behavior", "mean DOA", "ran");
        for u in usage {
            println!("{:<24} {:>8.4} {:>8.1}%", u.behavior, u.mean, 100.0 * u.ran);
        }
    }
    ExitCode::SUCCESS
}

/// Episodes, and each behavior's DOA use with the number of decisions (under `--doa`).
type Scored = (Vec<sim::Episode>, Option<(Vec<sim::usage::Usage>, u64)>);

/// A finished `fzb learn` run's best-of-run (or last) policy, acting greedily, on `envs`.
fn score_learned(
    dir: &str,
    summary: &RunSummary,
    task: Task,
    envs: &[sim::env::Environment],
    networks: Networks,
) -> Result<Scored, String> {
    let (problem, learners) = load_policy(Path::new(dir), summary, task, networks)?;
    let runs = fzb::rl::evaluate(&problem, &learners, envs)?;
    let episodes = envs
        .iter()
        .zip(runs)
        .map(|(env, r)| sim::Episode {
            env: env.name.clone(),
            reward: r.reward,
            steps: r.steps,
            outcome: r.outcome,
        })
        .collect();
    Ok((episodes, None))
}

/// A hierarchy's episodes on `envs`, with its DOA use when `doa`.
fn score_plan(
    plan: &fzb::plan::Plan,
    task: Task,
    envs: &[sim::env::Environment],
    doa: bool,
) -> Result<Scored, String> {
    super::mismatch::warn(plan, &task);
    if doa {
        sim::doa_usage(plan, task, envs).map(|s| (s.episodes, Some((s.usage, s.decisions))))
    } else {
        sim::score(plan, task, envs).map(|e| (e, None))
    }
}

pub fn envs(cmd: &EnvsCommand) -> ExitCode {
    match cmd {
        EnvsCommand::Generate { task: name, seed, out } => {
            let tasks = if name == "all" {
                Task::all()
            } else {
                match task(name) {
                    Ok(t) => vec![t],
                    Err(c) => return c,
                }
            };
            for t in tasks {
                let dir = Path::new(out).join(t.name());
                if let Err(e) = std::fs::create_dir_all(&dir) {
                    return fail(format!("cannot create `{}`: {e}", dir.display()));
                }
                for i in 0..constants::ENVIRONMENTS {
                    let env = sim::generate(&t, *seed, i);
                    let path = env_path(out, &t, i);
                    if let Err(e) = std::fs::write(&path, env.to_json()) {
                        return fail(format!("cannot write `{}`: {e}", path.display()));
                    }
                }
                eprintln!("{}: {} environments in {}", t.name(), constants::ENVIRONMENTS, dir.display());
            }
            ExitCode::SUCCESS
        }
        EnvsCommand::List { envs, format } => {
            let mut rows = Vec::new();
            for t in Task::all() {
                let present =
                    (0..constants::ENVIRONMENTS).filter(|i| env_path(envs, &t, *i).exists()).count();
                let p = t.params();
                let range = |r: (usize, usize)| {
                    if r.0 == r.1 { r.0.to_string() } else { format!("{}–{}", r.0, r.1) }
                };
                rows.push((
                    t.name(),
                    range(p.agents),
                    range(p.obstacles),
                    range(p.hazards),
                    p.goal_distance,
                    present,
                ));
            }
            if *format == ResultFormat::Json {
                let list: Vec<serde_json::Value> = rows
                    .iter()
                    .map(|(name, agents, obstacles, hazards, goal, present)| {
                        serde_json::json!({
                            "task": name, "agents": agents, "obstacles": obstacles, "hazards": hazards,
                            "goal_distance": goal, "present": present, "of": constants::ENVIRONMENTS,
                        })
                    })
                    .collect();
                println!("{}", serde_json::json!({"envs": envs, "tasks": list}));
                return ExitCode::SUCCESS;
            }
            println!(
                "{:<22} {:>6} {:>9} {:>7} {:>13} {:>7}",
                "task", "agents", "obstacles", "hazards", "goal distance", "present"
            );
            for (name, agents, obstacles, hazards, goal, present) in &rows {
                let goal = goal.map_or("none".to_string(), |g| format!("{}–{}", g.0, g.1));
                let present = format!("{present}/{}", constants::ENVIRONMENTS);
                println!("{name:<22} {agents:>6} {obstacles:>9} {hazards:>7} {goal:>13} {present:>7}");
            }
            println!("(environment files in {envs})");
            ExitCode::SUCCESS
        }
    }
}
