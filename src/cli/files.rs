//! What the commands read from the disk besides their own arguments: `.fzb` files (through
//! [`Disk`], a directory on the command line standing for those below it: [`fzb_files`]) checked
//! and compiled to a plan, environment files and a fold's subsets, a finished
//! `fzb learn` run's best-of-run policy, a finished `fzb evolve` run's best-of-run ruleset; and
//! [`write_out`] for a command's result.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use fzb::FileProvider;
use fzb::rl::{self, Options, Problem};
use fzb::sim::{self, Environment, Subset, Task};

use super::diagnostics::{DiagnosticOutput, fail, fail_io, has_errors};
use super::run_dir::{RunSummary, read_run_file};

/// Reads files from the disk.
pub(super) struct Disk;

impl FileProvider for Disk {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        super::read::bytes(path)
    }

    fn allows_absolute_use(&self) -> bool {
        std::env::var_os("FZB_ALLOW_ABSOLUTE_USE").is_some_and(|v| v == "1")
    }
}

/// The files named on a command line, each directory standing for every `.fzb` file below it
/// (recursively, sorted), as `fzb check`, `fzb lint` and `fzb fmt` take them. An argument that is
/// not a directory is kept as it is (the command reports what is wrong with it). A directory
/// that cannot be read, or has no `.fzb` file below it, is an error printed to standard error;
/// the flag returned says whether there was one (the command goes on with the other files).
pub(super) fn fzb_files(args: &[String]) -> (Vec<String>, bool) {
    fn below(dir: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
        let mut entries: Vec<PathBuf> =
            std::fs::read_dir(dir)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>()?;
        entries.sort();
        for entry in entries {
            if entry.is_dir() {
                below(&entry, out)?;
            } else if entry.extension().is_some_and(|e| e == "fzb") {
                out.push(entry.display().to_string());
            }
        }
        Ok(())
    }
    let (mut files, mut failed) = (Vec::new(), false);
    for arg in args {
        if !Path::new(arg).is_dir() {
            files.push(arg.clone());
            continue;
        }
        let before = files.len();
        let error = match below(Path::new(arg), &mut files) {
            Err(e) => format!("cannot read `{arg}`: {e}"),
            Ok(()) if files.len() == before => format!("no `.fzb` file below `{arg}`"),
            Ok(()) => continue,
        };
        eprintln!("error: {error}");
        failed = true;
    }
    (files, failed)
}

/// Checks a file and compiles one of its hierarchies; diagnostics are printed on failure.
pub(super) fn load_plan(
    file: &str,
    hierarchy: Option<&str>,
    output: &DiagnosticOutput,
) -> Result<fzb::plan::Plan, ExitCode> {
    let checked = fzb::check(file, &Disk);
    output.print(&checked.diagnostics, &checked.sources);
    let Some(model) = &checked.model else {
        return Err(has_errors(file, &checked.diagnostics));
    };
    compile_hierarchy(model, &checked.sources, file, hierarchy).map_err(fail)
}

/// Compiles hierarchy `hierarchy` of a checked file, by default the first the file itself
/// declares ([`super::suggest::default_hierarchy`]); an unknown name gets a suggestion.
pub(super) fn compile_hierarchy(
    model: &fzb::Model,
    sources: &fzb::SourceMap,
    file: &str,
    hierarchy: Option<&str>,
) -> Result<fzb::plan::Plan, String> {
    let name = match hierarchy {
        Some(n) => {
            super::suggest::hierarchy(model, n)?;
            n.to_string()
        }
        None => super::suggest::default_hierarchy(model, sources, file)?,
    };
    fzb::plan::compile_named(model, sources, Some(&name))
}

/// How a command prints its result.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum ResultFormat {
    Text,
    Json,
}

/// Writes `text` to `path`, or to standard output.
pub(super) fn write_out(path: Option<&str>, text: &str) -> ExitCode {
    match path {
        Some(p) => match std::fs::write(p, text) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => fail_io(format!("cannot write `{p}`: {e}")),
        },
        None => {
            print!("{text}");
            ExitCode::SUCCESS
        }
    }
}

/// An environment file.
pub(super) fn read_env(path: &Path) -> Result<Environment, String> {
    let text = super::read::text(path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    Environment::from_json(&text).map_err(|e| format!("`{}`: {e}", path.display()))
}

/// Where environment `index` of `task` lives in the sets' folder `dir`.
pub(super) fn env_path(dir: &str, task: &Task, index: usize) -> PathBuf {
    Path::new(dir).join(task.name()).join(format!("{}-{index:02}.json", task.name()))
}

/// Whether the environment sets of `task` are in `dir`: a missing file is an environment error
/// (exit 3), with the way to make the sets.
pub(super) fn envs_present(dir: &str, task: &Task) -> Result<(), ExitCode> {
    let missing = (0..sim::constants::ENVIRONMENTS).filter(|i| !env_path(dir, task, *i).is_file()).count();
    if missing == 0 {
        return Ok(());
    }
    Err(super::diagnostics::fail_io(format!(
        "{missing} of the {} environments of `{}` are missing in `{}`\nhint: the committed sets live in \
         data/envs (run from the repository), or make them with `fzb envs generate --task {} --out {dir}`",
        sim::constants::ENVIRONMENTS,
        task.name(),
        Path::new(dir).join(task.name()).display(),
        task.name(),
    )))
}

/// The environments of `subset` of fold `fold` of `task`, from the sets in `dir`.
pub(super) fn load_envs(
    dir: &str,
    task: &Task,
    fold: usize,
    subset: Subset,
) -> Result<Vec<Environment>, String> {
    sim::fold_indices(fold, subset).into_iter().map(|i| read_env(&env_path(dir, task, i))).collect()
}

/// The training, validation and test environments of fold `fold` of `task`, from `dir`.
pub(super) struct FoldEnvs {
    pub train: Vec<Environment>,
    pub validation: Vec<Environment>,
    pub test: Vec<Environment>,
}

impl FoldEnvs {
    pub fn load(dir: &str, task: &Task, fold: usize) -> Result<FoldEnvs, String> {
        let load = |subset| load_envs(dir, task, fold, subset);
        Ok(FoldEnvs {
            train: load(Subset::Train)?,
            validation: load(Subset::Validation)?,
            test: load(Subset::Test)?,
        })
    }
}

/// Which of a finished `fzb learn` run's networks to load.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Networks {
    /// The best of run (`best-networks.json`).
    Best,
    /// The networks at the end of the run, the last snapshot's (the run directory's
    /// `checkpoint.json`; a `results/` copy keeps none).
    Last,
}

/// A policy of a finished `fzb learn` run directory, rebuilt from its summary (file, behavior,
/// level, method, encoding) and its `networks`: what `fzb score RUN_DIR [--last]` runs.
pub(super) fn load_policy(
    dir: &Path,
    summary: &RunSummary,
    task: Task,
    networks: Networks,
) -> Result<(Arc<Problem>, Vec<rl::Learner>), String> {
    let run = summary.learn(dir)?;
    let options = Options {
        method: run.method,
        encoding: run.encoding,
        prune: run.prune,
        hierarchy: summary.hierarchy.clone(),
        motor_actions: run.motor_actions,
        modulation: match &run.modulation {
            Some(m) => Some(
                fzb::operators::Modulation::from_keyword(m)
                    .ok_or_else(|| format!("`{}`: unknown modulation `{m}`", dir.display()))?,
            ),
            None => None,
        },
    };
    let problem = Problem::new(&summary.file, &Disk, &summary.behavior, &summary.level, task, &options)?;
    let learners: Vec<rl::Learner> = match networks {
        Networks::Best => serde_json::from_str(&read_run_file(dir, "best-networks.json")?)
            .map_err(|e| format!("`{}`: {e}", dir.join("best-networks.json").display()))?,
        Networks::Last => {
            let path = dir.join("checkpoint.json");
            let text = super::read::text(&path).map_err(|e| {
                format!(
                    "cannot read `{}`: {e} (the last networks are in a run directory's checkpoint; \
                     a copy under results/ keeps none: its summary's `last_test`, where recorded, is their score)",
                    path.display()
                )
            })?;
            let cp = serde_json::from_str::<rl::run::Checkpoint>(&text)
                .map_err(|e| format!("`{}` is not a checkpoint: {e}", path.display()))?;
            // The checkpoint must be this run's, at its end.
            let done = cp.learners.first().is_some_and(|l| l.updates >= cp.config.updates);
            if cp.config.seed != summary.seed || cp.config.updates != run.updates || !done {
                return Err(format!(
                    "`{}` is not the checkpoint of the finished run its summary describes (seed {}, {} updates)",
                    path.display(),
                    summary.seed,
                    run.updates
                ));
            }
            cp.learners
        }
    };
    if let Err(e) = rl::run::fit(&problem, &learners) {
        return Err(format!(
            "the networks in `{}` do not fit `{}` as it is now (was the file changed since the run?): {e}",
            dir.display(),
            summary.file
        ));
    }
    Ok((Arc::new(problem), learners))
}

/// A finished `fzb evolve` run's best-of-run ruleset (its summary's `best_rules`) spliced into
/// the hierarchy it evolved in, compiled. Monolithic GE's motor rules go into the generated
/// primitive. Summaries from before fzb recorded which it was are read as a composite's ruleset,
/// then as monolithic motor rules: the two name disjoint outputs (the composite's children, the
/// motor commands), so at most one of them compiles.
pub(super) fn load_ruleset(dir: &Path, summary: &RunSummary, task: Task) -> Result<fzb::plan::Plan, String> {
    let run = summary.evolve(dir)?;
    if !Path::new(&summary.file).is_file() {
        return Err(format!(
            "the run's file `{}` is not found (its path is relative to where the run was started: \
             run fzb from there, e.g. the repository for `results/`)",
            summary.file
        ));
    }
    let composite = || {
        fzb::ge::Problem::new(
            &summary.file,
            &Disk,
            summary.hierarchy.as_deref(),
            &summary.behavior,
            &summary.level,
            task,
            None,
        )?
        .plan_of(&run.best_rules)
    };
    let monolithic = || {
        fzb::ge::Problem::monolithic(&summary.file, &Disk, &summary.behavior, task, None)?
            .plan_of(&run.best_rules)
    };
    let planned = match run.monolithic {
        Some(true) => monolithic(),
        Some(false) => composite(),
        None => composite().or_else(|e| monolithic().map_err(|_| e)),
    };
    planned.map_err(|e| {
        format!(
            "the best ruleset of `{}` does not fit `{}` as it is now (was the file changed since the run?): {e}",
            dir.display(),
            summary.file
        )
    })
}
