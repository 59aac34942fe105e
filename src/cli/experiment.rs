//! `fzb experiment plan|run|report SPEC`: the runs of an experiment spec (`experiments/*.toml`,
//! `fzb::experiment`), one at a time (`--index N`, `--id ID`, or `SLURM_ARRAY_TASK_ID`), all of
//! them locally (`--all --jobs J`), or fanned out by GNU parallel or a Slurm array — each run in
//! its own directory, `complete.json` written last, `--skip-completed` to pick a killed campaign
//! up where it stopped; how far a campaign has got (`status`); and the report of the finished
//! runs in the seed's table layout.

use std::collections::BTreeMap;
use std::collections::btree_map::Entry;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::{Parser, Subcommand, ValueEnum};
use fzb::experiment::report::{self, Record};
use fzb::experiment::status::{RunState, Status};
use fzb::experiment::{Run, Spec, shell_words};
use fzb::ge::Problem;

use fzb::sim::{Subset, baseline};

use super::diagnostics::{Color, DiagnosticOutput, Format, fail};
use super::files::{Disk, load_envs, load_plan};
use super::report::ReportFormat;
use super::run_dir::{RunKind, RunSummary, read_run_file};
use super::{Cli, Command};

/// The file a finished run writes last.
const COMPLETE: &str = "complete.json";

#[derive(Subcommand)]
pub enum ExperimentCommand {
    /// List the runs of a spec, one line each (index, id, run directory, command).
    Plan {
        /// The experiment spec (experiments/*.toml).
        spec: String,
        /// How the plan is printed.
        #[arg(long, value_enum, default_value_t = PlanFormat::Text)]
        format: PlanFormat,
        /// Only the ids, one per line (for `parallel fzb experiment run SPEC --id {}`).
        #[arg(long)]
        ids: bool,
    },
    /// Run one run of a spec (--index, --id, or the Slurm array index), or all of them (--all).
    Run(RunArgs),
    /// How far a campaign has got: per condition, runs complete, running, stopped midway and
    /// not started, the CPU time spent and an estimate of what is left (several specs: each,
    /// then their sums).
    Status {
        /// The experiment specs (experiments/*.toml).
        #[arg(required = true)]
        specs: Vec<String>,
        /// How the status is printed.
        #[arg(long, value_enum, default_value_t = PlanFormat::Text)]
        format: PlanFormat,
    },
    /// Compare the finished runs of specs (or of result directories holding a spec.toml).
    Report(ReportArgs),
}

#[derive(Clone, Copy, ValueEnum)]
pub enum PlanFormat {
    Text,
    Json,
}

#[derive(clap::Args)]
pub struct RunArgs {
    /// The experiment spec (experiments/*.toml).
    spec: String,
    /// The run's position in the plan (0-based); default: $SLURM_ARRAY_TASK_ID.
    #[arg(long, conflicts_with_all = ["id", "all"])]
    index: Option<usize>,
    /// The run's id (see `fzb experiment plan SPEC --ids`).
    #[arg(long, conflicts_with = "all")]
    id: Option<String>,
    /// Every run of the plan, --jobs at a time (each as its own fzb process, log in DIR.log).
    #[arg(long)]
    all: bool,
    /// With --all: how many runs at a time.
    #[arg(long, default_value_t = 1, requires = "all")]
    jobs: usize,
    /// Do nothing for runs already complete, in their run directory or in the spec's results
    /// copy (a run killed midway resumes from its checkpoint).
    #[arg(long)]
    skip_completed: bool,
    /// Threads per run (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(clap::Args)]
pub struct ReportArgs {
    /// Spec files, or result directories (each with spec.toml and one folder per run).
    #[arg(required = true)]
    sources: Vec<String>,
    /// Write each experiment's learning curves here as NAME.svg and NAME.csv, and every run's
    /// best-of-run test reward beside the baselines as NAME-test.svg.
    #[arg(long)]
    svg: Option<String>,
    /// How the report is printed: Markdown tables, or JSON.
    #[arg(long, value_enum, default_value_t = ReportFormat::Md)]
    format: ReportFormat,
    /// Permutations of the randomized ANOVA (default: the spec's, 10,000 unless it says).
    #[arg(long)]
    permutations: Option<usize>,
    /// Seed of the ANOVA's permutations (and of the random baseline).
    #[arg(long, default_value_t = 1)]
    anova_seed: u64,
    /// Leave out the baseline rows (the hand-written hierarchy, standing still, a random and the
    /// best constant root DOA policy, scored on every fold's test environments).
    #[arg(long)]
    no_baselines: bool,
    /// Leave out what GE's best-of-run rulesets weight (each child's mean DOA on the run's test
    /// environments; measuring it reruns every such ruleset there).
    #[arg(long)]
    no_weights: bool,
}

pub fn run(cmd: &ExperimentCommand) -> ExitCode {
    let result = match cmd {
        ExperimentCommand::Plan { spec, format, ids } => plan(spec, *format, *ids),
        ExperimentCommand::Run(args) => run_cmd(args),
        ExperimentCommand::Status { specs, format } => status(specs, *format),
        ExperimentCommand::Report(args) => report_cmd(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => fail(e),
    }
}

fn load(path: &str) -> Result<(Spec, String), String> {
    let text = super::read::text(path).map_err(|e| format!("cannot read `{path}`: {e}"))?;
    let spec = Spec::parse(&text).map_err(|e| format!("`{path}`: {e}"))?;
    Ok((spec, text))
}

fn plan(path: &str, format: PlanFormat, ids: bool) -> Result<ExitCode, String> {
    let (spec, _) = load(path)?;
    let runs = spec.plan();
    let mut out = String::new();
    if ids {
        for r in &runs {
            out.push_str(&r.id);
            out.push('\n');
        }
    } else {
        match format {
            PlanFormat::Text => {
                for r in &runs {
                    out.push_str(&format!(
                        "{:>4}  {:<28}  fzb {}\n",
                        r.index,
                        r.id,
                        shell_words(&spec.command(r, false))
                    ));
                }
            }
            PlanFormat::Json => {
                let rows: Vec<serde_json::Value> = runs
                    .iter()
                    .map(|r| {
                        let c = &spec.conditions[r.condition];
                        serde_json::json!({
                            "index": r.index, "id": r.id, "condition": c.name, "method": c.method,
                            "level": c.level, "task": c.task, "fold": r.fold, "seed": r.seed,
                            "dir": r.dir, "command": std::iter::once("fzb".to_string()).chain(spec.command(r, false)).collect::<Vec<_>>(),
                        })
                    })
                    .collect();
                out = format!("{:#}\n", serde_json::Value::Array(rows));
            }
        }
    }
    print!("{out}");
    Ok(ExitCode::SUCCESS)
}

/// Prints the status of each spec (text: each table, then, for several, their sums; JSON: one
/// object a line). A spec that cannot be read is reported and the others printed (exit 1).
fn status(paths: &[String], format: PlanFormat) -> Result<ExitCode, String> {
    let mut statuses = Vec::new();
    let mut failed = false;
    for path in paths {
        match status_of(path) {
            Ok(s) => statuses.push(s),
            Err(e) => {
                eprintln!("error: {e}");
                failed = true;
            }
        }
    }
    match format {
        PlanFormat::Text => print!("{}", Status::text_of_all(&statuses)),
        PlanFormat::Json => {
            for s in &statuses {
                println!("{}", serde_json::to_value(s).expect("statuses serialise"));
            }
        }
    }
    Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

/// One spec's status, from its run directories and results copies.
fn status_of(path: &str) -> Result<Status, String> {
    let (spec, planned) = sources(path)?;
    let states: Vec<RunState> = planned
        .iter()
        .map(|Planned { run, dirs }| {
            let dir = Path::new(&run.dir);
            if let Some(d) = complete_dirs(dirs).next() {
                return RunState::Complete { cpu_seconds: cpu_seconds(d).0, in_run_dir: d == dir };
            }
            let started = std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some());
            match (started, super::run_dir::is_locked(dir)) {
                (false, _) => RunState::NotStarted,
                (true, true) => RunState::Running,
                (true, false) => RunState::Stopped,
            }
        })
        .collect();
    let runs: Vec<Run> = planned.into_iter().map(|p| p.run).collect();
    Ok(Status::of(&spec, &runs, &states))
}

fn pick<'a>(runs: &'a [Run], args: &RunArgs) -> Result<&'a Run, String> {
    if let Some(id) = &args.id {
        return runs.iter().find(|r| &r.id == id).ok_or_else(|| {
            format!(
                "no run `{id}` in `{}`\nhint: `fzb experiment plan {} --ids` lists them",
                args.spec, args.spec
            )
        });
    }
    let index = match args.index {
        Some(i) => i,
        None => {
            let v = std::env::var("SLURM_ARRAY_TASK_ID").map_err(|_| {
                "which run? give --index N, --id ID or --all (or run inside a Slurm array job)".to_string()
            })?;
            v.trim().parse().map_err(|_| format!("SLURM_ARRAY_TASK_ID `{v}` is not a run index"))?
        }
    };
    runs.get(index).ok_or_else(|| {
        format!(
            "run index {index} does not exist: the plan has {} runs (0 to {})",
            runs.len(),
            runs.len().saturating_sub(1)
        )
    })
}

/// Whether `dir` holds a finished run's marker (`complete.json`, written last).
fn holds_complete(dir: &Path) -> bool {
    dir.join(COMPLETE).is_file()
}

/// Where `--skip-completed` finds a run finished: its run directory, else the spec's results
/// copy (a fresh clone, or run directories deleted after their small files were committed).
fn complete_copy(spec: &Spec, run: &Run) -> Option<PathBuf> {
    complete_dirs(&run_places(spec, run)).next().cloned()
}

/// Those of `dirs` holding a finished run's marker, in order.
fn complete_dirs(dirs: &[PathBuf]) -> impl Iterator<Item = &PathBuf> {
    dirs.iter().filter(|d| holds_complete(d))
}

/// The directories that may hold a run's finished files, in the order they are read: the run
/// directory, then `RESULTS/NAME/ID` when the spec has `results`.
fn run_places(spec: &Spec, run: &Run) -> Vec<PathBuf> {
    let results = spec.results.as_ref().map(|d| Path::new(d).join(&spec.name).join(&run.id));
    std::iter::once(PathBuf::from(&run.dir)).chain(results).collect()
}

/// Writes `text` to `path` atomically (the run directories' writer).
fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    super::run_dir::write_atomic(path, text.as_bytes())
        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

fn run_cmd(args: &RunArgs) -> Result<ExitCode, String> {
    let (spec, text) = load(&args.spec)?;
    let runs = spec.plan();
    if args.all {
        return run_all(args, &spec, &runs);
    }
    let run = pick(&runs, args)?;
    if let (true, Some(at)) = (args.skip_completed, complete_copy(&spec, run)) {
        eprintln!("{}: complete in `{}`, skipped", run.id, at.display());
        return Ok(ExitCode::SUCCESS);
    }
    if holds_complete(Path::new(&run.dir)) {
        return Err(format!(
            "run `{}` is complete in `{}`\nhint: --skip-completed skips finished runs; delete the directory to run it again",
            run.id, run.dir
        ));
    }
    if let Some(t) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t.max(1))
            .build_global()
            .map_err(|e| format!("cannot set {t} threads: {e}"))?;
    }
    let dir = PathBuf::from(&run.dir);
    let experiment_dir = dir.parent().expect("run directories have a parent");
    std::fs::create_dir_all(experiment_dir)
        .map_err(|e| format!("cannot create `{}`: {e}", experiment_dir.display()))?;
    write_atomic(&experiment_dir.join("spec.toml"), &text)?;
    let resume = dir.join("checkpoint.json").is_file();
    let mut argv = spec.command(run, resume);
    // Killed before its first checkpoint: nothing to continue, so start the run over.
    let started_before = std::fs::read_dir(&dir).is_ok_and(|mut d| d.next().is_some());
    if !resume && started_before {
        argv.push("--force".into());
    }
    eprintln!("{} ({} of {}): fzb {}", run.id, run.index + 1, runs.len(), shell_words(&argv));
    let started = std::time::Instant::now();
    let cpu = cpu_time::ProcessTime::now();
    let cli = Cli::try_parse_from(std::iter::once("fzb".to_string()).chain(argv.iter().cloned()))
        .map_err(|e| format!("the spec makes a command fzb does not accept: {e}"))?;
    let code = match &cli.command {
        Command::Learn(a) => super::learn::run(a),
        Command::Evolve(a) => super::evolve::evolve(a),
        _ => unreachable!("specs make learn and evolve commands only"),
    };
    if code != ExitCode::SUCCESS {
        return Err(format!("run `{}` failed (its directory `{}` keeps what it wrote)", run.id, run.dir));
    }
    // CPU time of the run (user + system, every thread): over all its processes, as its summary
    // sums them; this process's alone for a run resumed from before fzb recorded them.
    let all_segments = RunSummary::read(&dir).ok().and_then(|s| s.cpu_seconds);
    let marker = serde_json::json!({
        "experiment": spec.name, "id": run.id, "index": run.index,
        "command": std::iter::once("fzb".to_string()).chain(spec.command(run, false)).collect::<Vec<_>>(),
        "resumed": resume, "seconds": started.elapsed().as_secs_f64(),
        "cpu_seconds": all_segments.unwrap_or_else(|| cpu.elapsed().as_secs_f64()),
        "cpu_all_segments": all_segments.is_some(),
    });
    let marker = format!("{marker:#}\n");
    if let Some(results) = &spec.results {
        copy_results(&spec, run, results, &text, &marker)?;
    }
    write_atomic(&dir.join(COMPLETE), &marker)?;
    Ok(ExitCode::SUCCESS)
}

/// The small files of a finished run (summary, curve, marker — not the networks) into
/// `RESULTS/NAME/ID`, with the spec beside them.
fn copy_results(spec: &Spec, run: &Run, results: &str, text: &str, marker: &str) -> Result<(), String> {
    let to = Path::new(results).join(&spec.name);
    let run_to = to.join(&run.id);
    std::fs::create_dir_all(&run_to).map_err(|e| format!("cannot create `{}`: {e}", run_to.display()))?;
    write_atomic(&to.join("spec.toml"), text)?;
    for name in ["summary.json", "curve.csv", "generations.csv"] {
        let from = Path::new(&run.dir).join(name);
        if from.is_file() {
            let body = read_run_file(Path::new(&run.dir), name)?;
            write_atomic(&run_to.join(name), &body)?;
        }
    }
    write_atomic(&run_to.join(COMPLETE), marker)
}

fn run_all(args: &RunArgs, spec: &Spec, runs: &[Run]) -> Result<ExitCode, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the fzb binary: {e}"))?;
    let todo: Vec<&Run> =
        runs.iter().filter(|r| !(args.skip_completed && complete_copy(spec, r).is_some())).collect();
    eprintln!("{}: {} runs, {} to do, {} at a time", spec.name, runs.len(), todo.len(), args.jobs.max(1));
    let next = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..args.jobs.max(1) {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(run) = todo.get(i) else { break };
                    let ok = run_child(&exe, args, run);
                    match &ok {
                        Ok(()) => eprintln!("{}: done", run.id),
                        Err(e) => eprintln!("{}: failed: {e}", run.id),
                    }
                    failed.fetch_add(ok.is_err() as usize, Ordering::SeqCst);
                }
            });
        }
    });
    let failed = failed.into_inner();
    if failed > 0 {
        return Err(format!("{failed} of {} runs failed (see their DIR.log)", todo.len()));
    }
    Ok(ExitCode::SUCCESS)
}

fn run_child(exe: &Path, args: &RunArgs, run: &Run) -> Result<(), String> {
    let log = PathBuf::from(format!("{}.log", run.dir));
    if let Some(p) = log.parent() {
        std::fs::create_dir_all(p).map_err(|e| format!("cannot create `{}`: {e}", p.display()))?;
    }
    let out = std::fs::File::create(&log).map_err(|e| format!("cannot write `{}`: {e}", log.display()))?;
    let err = out.try_clone().map_err(|e| e.to_string())?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["experiment", "run", &args.spec, "--id", &run.id]);
    if args.skip_completed {
        cmd.arg("--skip-completed");
    }
    if let Some(t) = args.threads {
        cmd.args(["--threads", &t.to_string()]);
    }
    let status = cmd.stdout(out).stderr(err).status().map_err(|e| format!("cannot start fzb: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("exit {status}; log in `{}`", log.display())) }
}

/// A planned run and the directories where its finished files may be (run directory, results).
struct Planned {
    run: Run,
    dirs: Vec<PathBuf>,
}

/// Where a report reads one experiment: a spec file (runs in its run directories, else in its
/// results), or a results directory holding `spec.toml` and a folder per run.
fn sources(arg: &str) -> Result<(Spec, Vec<Planned>), String> {
    let path = Path::new(arg);
    let from_dir = path.is_dir();
    let spec_path = if from_dir { path.join("spec.toml").display().to_string() } else { arg.to_string() };
    let (spec, _) = load(&spec_path)?;
    let planned = spec
        .plan()
        .into_iter()
        .map(|run| {
            let dirs = if from_dir { vec![path.join(&run.id)] } else { run_places(&spec, &run) };
            Planned { run, dirs }
        })
        .collect();
    Ok((spec, planned))
}

fn record(run: &Run, dir: &Path, learns: bool) -> Result<Record, String> {
    let s = RunSummary::read(dir)?;
    let (cpu_seconds, cpu_last_process_only) = cpu_seconds(dir);
    let (rules, last_test) = match &s.run {
        RunKind::Evolve(e) => (Some(e.best_rules.clone()), None),
        RunKind::Learn(l) => (None, l.last_test),
    };
    let (file, x, y) = if learns { ("curve.csv", 0, 3) } else { ("generations.csv", 0, 4) };
    let mut curve = Vec::new();
    for (n, line) in read_run_file(dir, file)?.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok());
        match (num(x), num(y)) {
            (Some(a), Some(b)) => curve.push((a, b)),
            _ => return Err(format!("`{}` line {}: not a curve row", dir.join(file).display(), n + 1)),
        }
    }
    Ok(Record {
        condition: run.condition,
        fold: run.fold,
        seed: run.seed,
        validation: s.validation,
        test: s.test,
        seconds: s.seconds,
        cpu_seconds,
        cpu_last_process_only,
        curve,
        rules,
        weights: None,
        last_test,
    })
}

/// Fills in [`Record::weights`] for the runs of GE at a level: the best-of-run ruleset spliced
/// into the condition's hierarchy, run on the fold's test environments (`sim::usage`), each
/// child of the evolved composite with its mean DOA and the share of decisions it ran in. Warns
/// if a rerun's test reward is not the one the run recorded (it is the same computation, so it
/// should be bit for bit). A condition or run that cannot be rerun (its file changed since, say)
/// is left out of the weights table with a warning; the rest of the report does not need it.
fn weights(spec: &Spec, records: &mut [Record]) {
    for (k, c) in spec.conditions.iter().enumerate() {
        if c.method != fzb::experiment::Method::Ge || c.monolithic {
            continue;
        }
        let problem = super::suggest::task(&c.task).and_then(|task| {
            Problem::new(&c.file, &Disk, c.hierarchy.as_deref(), &c.behavior, &c.level, task, None)
        });
        let problem = match problem {
            Ok(p) => p,
            Err(e) => {
                eprintln!("warning: {}: no weights ({e})", c.name);
                continue;
            }
        };
        let mut test_of_fold = BTreeMap::new();
        for r in records.iter_mut().filter(|r| r.condition == k) {
            let Some(rules) = &r.rules else { continue };
            let test = match test_of_fold.entry(r.fold) {
                Entry::Occupied(e) => e.into_mut(),
                Entry::Vacant(e) => e.insert(load_envs(&spec.envs, &problem.task, r.fold, Subset::Test)),
            };
            let measured = test.as_ref().map_err(Clone::clone).and_then(|test| {
                let plan = problem.plan_of(rules)?;
                let composite = plan
                    .behavior_named(&c.behavior)
                    .ok_or_else(|| format!("`{}` is not in the compiled hierarchy", c.behavior))?;
                let scored = fzb::sim::doa_usage(&plan, problem.task, test)?;
                let uses = plan.behaviors[composite as usize]
                    .children()
                    .iter()
                    .map(|&b| {
                        let u = &scored.usage[b as usize];
                        report::ChildUse { child: u.behavior.clone(), doa: u.mean, ran: u.ran }
                    })
                    .collect();
                Ok((fzb::sim::mean_reward(&scored.episodes), uses))
            });
            match measured {
                Ok((mean, uses)) => {
                    if mean != r.test {
                        eprintln!(
                            "warning: {} fold {} seed {}: its ruleset scores {mean} on test now, the run recorded {}",
                            c.name, r.fold, r.seed, r.test
                        );
                    }
                    r.weights = Some(uses);
                }
                Err(e) => eprintln!("warning: {} fold {} seed {}: no weights ({e})", c.name, r.fold, r.seed),
            }
        }
    }
}

/// The CPU seconds `complete.json` recorded for a run, when it has them (older markers do not),
/// and whether they are its last process's only: a run resumed before fzb summed them over
/// processes.
fn cpu_seconds(dir: &Path) -> (Option<f64>, bool) {
    let Some(v) =
        read_run_file(dir, COMPLETE).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
    else {
        return (None, false);
    };
    let resumed = v.get("resumed").and_then(|r| r.as_bool()).unwrap_or(false);
    let all = v.get("cpu_all_segments").and_then(|r| r.as_bool()).unwrap_or(false);
    (v.get("cpu_seconds").and_then(|c| c.as_f64()), resumed && !all)
}

/// The baselines of `fzb::sim::baseline` for each distinct file, hierarchy and task of the
/// spec's conditions, on the test environments of each of the spec's folds: mean ± sd over folds
/// of each baseline's mean test reward (what a best-of-run test reward is compared with).
fn baselines(spec: &Spec, seed: u64) -> Result<Vec<report::Baseline>, String> {
    let mut groups: Vec<(&str, Option<&str>, &str)> = Vec::new();
    for c in &spec.conditions {
        let key = (c.file.as_str(), c.hierarchy.as_deref(), c.task.as_str());
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    let quiet = DiagnosticOutput { format: Format::Short, color: Color::Never };
    let mut out = Vec::new();
    for &(file, hierarchy, task_name) in &groups {
        let task = super::suggest::task(task_name)?;
        let plan = load_plan(file, hierarchy, &quiet).map_err(|_| format!("`{file}` does not compile"))?;
        // Each kind's test mean on every fold, kinds in the order first seen.
        let mut by_kind: Vec<(report::BaselineKind, Vec<f64>)> = Vec::new();
        for &fold in &spec.folds {
            let test = load_envs(&spec.envs, &task, fold, Subset::Test)?;
            let mut rows: Vec<(report::BaselineKind, f64)> = Vec::new();
            for row in baseline::baselines(&plan, task, &test, seed)?.rows {
                let kind = report::BaselineKind::of_test_row(row.kind)
                    .ok_or("a baseline row of one given constant has no report kind")?;
                rows.push((kind, row.mean));
            }
            // The best constant as a learner would pick it: on the fold's training
            // environments, then scored on its test ones.
            let train = load_envs(&spec.envs, &task, fold, Subset::Train)?;
            let picked = baseline::best_constant(&plan, task, &train)?;
            let on_test = baseline::constant(&plan, task, &test, &picked)?;
            rows.push((report::BaselineKind::BestConstantOnTraining, on_test.mean));
            for (kind, mean) in rows {
                match by_kind.iter_mut().find(|(k, _)| *k == kind) {
                    Some((_, v)) => v.push(mean),
                    None => by_kind.push((kind, vec![mean])),
                }
            }
        }
        // Where the spec's conditions use several files or tasks, say which one a row is of.
        let several_files = groups.iter().any(|g| g.0 != file || g.1 != hierarchy);
        let several_tasks = groups.iter().any(|g| g.2 != task_name);
        let of_file = std::path::Path::new(file).file_name().map_or(file.into(), |f| f.to_string_lossy());
        let of = match (several_files, several_tasks, hierarchy) {
            (true, true, _) => format!("{of_file} on {task_name}"),
            (true, false, Some(h)) => format!("{of_file} ({h})"),
            (true, false, None) => of_file.to_string(),
            (false, true, _) => task_name.to_string(),
            (false, false, _) => String::new(),
        };
        for (kind, means) in by_kind {
            let name = if of.is_empty() { kind.name().to_string() } else { format!("{}, {of}", kind.name()) };
            out.push(report::Baseline { name, kind, of: of.clone(), test: fzb::stats::mean_sd(&means) });
        }
    }
    Ok(out)
}

fn report_cmd(args: &ReportArgs) -> Result<ExitCode, String> {
    let mut json = Vec::new();
    for (k, source) in args.sources.iter().enumerate() {
        let (mut spec, runs) = sources(source)?;
        if let Some(p) = args.permutations {
            spec.permutations = p;
        }
        let mut records = Vec::new();
        let mut missing = 0;
        for Planned { run, dirs } in &runs {
            // The first complete copy that reads: a runs directory that holds only the marker
            // (seeded to skip a rerun) falls back to the copy under `results/`.
            let mut first_error = None;
            let found = complete_dirs(dirs).find_map(|d| {
                record(run, d, spec.learns()).map_err(|e| first_error.get_or_insert(e).clone()).ok()
            });
            match (found, first_error) {
                (Some(r), _) => records.push(r),
                (None, Some(e)) => return Err(e),
                (None, None) => missing += 1,
            }
        }
        eprintln!("{}: {} of {} runs complete", spec.name, records.len(), runs.len());
        if !args.no_weights {
            weights(&spec, &mut records);
        }
        let baselines = if args.no_baselines { Vec::new() } else { baselines(&spec, args.anova_seed)? };
        let r = report::build(&spec, &records, baselines, args.anova_seed);
        if let Some(dir) = &args.svg {
            std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{dir}`: {e}"))?;
            for (suffix, body) in [
                (".svg", report::chart(&spec, &records)),
                (".csv", report::curves_csv(&spec, &records)),
                ("-test.svg", report::test_chart(&spec, &records, &r.baselines)),
            ] {
                let p = Path::new(dir).join(format!("{}{suffix}", spec.name));
                write_atomic(&p, &body)?;
                eprintln!("wrote {}", p.display());
            }
        }
        match args.format {
            ReportFormat::Md => {
                if k > 0 {
                    println!();
                }
                print!("{}", report::markdown(&r));
                if missing > 0 {
                    println!("\n{missing} of {} planned runs are not complete yet.", runs.len());
                }
            }
            ReportFormat::Json => json.push(serde_json::to_value(&r).map_err(|e| e.to_string())?),
        }
    }
    if let ReportFormat::Json = args.format {
        println!("{:#}", serde_json::Value::Array(json));
    }
    Ok(ExitCode::SUCCESS)
}
