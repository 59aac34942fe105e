//! What `fzb evolve` and `fzb learn` (and any later runner) share about a run: the arguments
//! that name it ([`RunArgs`]), its output directory ([`RunDir`]: an OS lock held for the run's
//! life, a fresh run refused in a directory that holds files, every file written atomically, the
//! checkpoint read for `--resume`), the typed `summary.json` ([`RunSummary`], written last: it
//! marks a finished run) and the progress bar on standard error.
//!
//! Rules (issue 13): a fresh run needs an empty or new directory (`--resume` continues, `--force`
//! starts over); a file is written to a temporary file in the same directory, synced and renamed
//! over its name, so a killed run never leaves half a file and a symlink planted there is
//! replaced, never followed; `seconds` in the summary is the sum of the `segments`, one per
//! process that worked on the run (each counted up to its last checkpoint or the end), and
//! `cpu_seconds` the sum of their CPU times (`cpu_segments`, counted the same way).

use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use fzb::rl::{Encoding, Method, MotorActions, TraceMode};
use fzb::sim::Task;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The arguments every runner takes: what runs, where, with which seed, and how the run
/// directory may be reused.
#[derive(clap::Args, Clone, Debug)]
pub(super) struct RunArgs {
    /// The .fzb file declaring the composite and a hierarchy that runs it.
    pub file: String,
    /// The composite evolved or learned (modular and monolithic RL: whose primitives are learned).
    #[arg(long)]
    pub behavior: String,
    /// The abstraction level: its `reads` are the composite's state.
    #[arg(long, default_value = "full")]
    pub level: String,
    /// The task, e.g. `ca-gs-2d`.
    #[arg(long)]
    pub task: String,
    /// The hierarchy that runs the composite (default: the first that runs it).
    #[arg(long)]
    pub hierarchy: Option<String>,
    /// The fold (0–9): tests on fold K, validates on fold K+1, trains on the others.
    #[arg(long, default_value_t = 0)]
    pub fold: usize,
    /// The seed of every random choice of the run (same seed, same run).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The run directory (default: a name under runs/ made of the arguments).
    #[arg(long)]
    pub out: Option<String>,
    /// Continue the run in --out from its checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// Start over in a run directory that holds files (its summary and checkpoint are removed).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// The environment sets' folder.
    #[arg(long, default_value = "data/envs")]
    pub envs: String,
}

impl RunArgs {
    /// The task, and an error for a fold that does not exist.
    pub fn task(&self) -> Result<Task, String> {
        let task = super::suggest::task(&self.task)?;
        if self.fold >= 10 {
            return Err(format!("fold {} does not exist: folds are 0 to 9", self.fold));
        }
        Ok(task)
    }

    /// Checks the file, that the composite, its level and the hierarchy (when named) exist
    /// (suggesting the nearest name when one does not), and warns when the hierarchy that runs
    /// the composite does not fit `task` (a 2-D hierarchy on a 3-D task, another task's sensors).
    pub fn check_target(&self, task: &Task) -> Result<(), String> {
        let checked = fzb::check(&self.file, &super::files::Disk);
        let Some(model) = &checked.model else {
            return Err(format!("`{}` has errors: run `fzb check {}`", self.file, self.file));
        };
        if let Some(h) = &self.hierarchy {
            super::suggest::hierarchy(model, h)?;
        }
        super::suggest::composite_level(model, &self.behavior, &self.level)?;
        let Some(b) = model.behavior_named(&self.behavior) else { return Ok(()) };
        let h = match &self.hierarchy {
            Some(n) => model.hierarchy_named(n),
            None => model.hierarchies().iter().find(|h| h.order.contains(&b)),
        };
        if let Some(h) = h {
            super::mismatch::warn(&fzb::plan::compile(model, &checked.sources, h), task);
        }
        Ok(())
    }

    /// Runs `body` unless the task's environment sets are missing from `--envs` (exit 3, with the
    /// way to make them; an unknown task is left to `body`'s own error), and maps its result to
    /// the exit code.
    pub fn exit_code(&self, body: impl FnOnce() -> Result<(), String>) -> std::process::ExitCode {
        if let Ok(task) = super::suggest::task(&self.task) {
            if let Err(code) = super::files::envs_present(&self.envs, &task) {
                return code;
            }
        }
        match body() {
            Ok(()) => std::process::ExitCode::SUCCESS,
            Err(e) => super::diagnostics::fail(e),
        }
    }

    /// How the run directory may be reused.
    pub fn reuse(&self) -> Reuse {
        match (self.resume, self.force) {
            (true, _) => Reuse::Resume,
            (false, true) => Reuse::Force,
            (false, false) => Reuse::Fresh,
        }
    }

    /// `--out`, or `runs/` + `default_name`.
    pub fn out_dir(&self, default_name: String) -> PathBuf {
        PathBuf::from(self.out.clone().unwrap_or_else(|| format!("runs/{default_name}")))
    }
}

/// How a run may use a directory that already holds files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Reuse {
    /// Only an empty or new directory.
    Fresh,
    /// Continue from the checkpoint in it.
    Resume,
    /// Start over: the old summary, checkpoint and segments are removed first.
    Force,
}

/// Files a run writes that say where it stands; `--force` removes them before starting over.
const STATE_FILES: [&str; 3] = [SUMMARY, CHECKPOINT, SEGMENTS];
const SUMMARY: &str = "summary.json";
const CHECKPOINT: &str = "checkpoint.json";
const SEGMENTS: &str = "segments.json";
const LOCK: &str = "lock";

/// A run's output directory, locked for as long as the value lives.
pub(super) struct RunDir {
    pub dir: PathBuf,
    /// `DIR/lock`, holding an OS advisory lock (released when the file is closed, also when the
    /// process is killed). The file stays: removing it would let a third run lock a new file
    /// while a second still waits on the old one.
    _lock: File,
    reuse: Reuse,
    started: Instant,
    /// This process's CPU time when it opened the run.
    cpu_started: cpu_time::ProcessTime,
    /// Seconds and CPU seconds of the processes that worked on the run before this one.
    earlier: Segments,
}

/// Whether a leftover in the directory is the lock or a temporary file of [`write_atomic`].
fn is_bookkeeping(name: &str) -> bool {
    name == LOCK || (name.starts_with('.') && name.contains(".tmp"))
}

#[derive(Default, Serialize, Deserialize)]
struct Segments {
    segments: Vec<f64>,
    /// CPU seconds of the same processes (fewer, or none, for runs begun before fzb recorded them).
    #[serde(default)]
    cpu: Vec<f64>,
}

impl Segments {
    /// These, and `(seconds, cpu_seconds)` of one more process.
    fn and(&self, (seconds, cpu): (f64, f64)) -> Segments {
        let with = |xs: &[f64], x: f64| xs.iter().copied().chain([x]).collect();
        Segments { segments: with(&self.segments, seconds), cpu: with(&self.cpu, cpu) }
    }
}

impl RunDir {
    /// Creates `dir` (and its parents) if it is missing, takes its lock (so that two runs never
    /// write one directory: their checkpoints would race) and applies the reuse rule.
    pub fn open(dir: PathBuf, reuse: Reuse) -> Result<RunDir, String> {
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
        let lock = lock(&dir)?;
        let others = |dir: &Path| -> Result<Vec<String>, String> {
            let entries =
                std::fs::read_dir(dir).map_err(|e| format!("cannot read `{}`: {e}", dir.display()))?;
            let mut names: Vec<String> = entries
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| !is_bookkeeping(n))
                .collect();
            names.sort();
            Ok(names)
        };
        match reuse {
            Reuse::Fresh => {
                let names = others(&dir)?;
                if !names.is_empty() {
                    let shown = names.iter().take(4).map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
                    let more = if names.len() > 4 { ", …" } else { "" };
                    return Err(format!(
                        "`{}` is not empty ({shown}{more}): a fresh run would overwrite it\nhint: `--resume` \
                         continues the run from its checkpoint, `--force` starts it over, or choose another `--out`",
                        dir.display()
                    ));
                }
            }
            Reuse::Force => {
                for name in STATE_FILES {
                    match std::fs::remove_file(dir.join(name)) {
                        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                            return Err(format!("cannot remove `{}`: {e}", dir.join(name).display()));
                        }
                        _ => {}
                    }
                }
            }
            Reuse::Resume => {}
        }
        let earlier = match (reuse, super::read::text(dir.join(SEGMENTS))) {
            (Reuse::Resume, Ok(text)) => serde_json::from_str::<Segments>(&text)
                .map_err(|e| format!("`{}`: {e}", dir.join(SEGMENTS).display()))?,
            // A run from before segments were recorded counts this process only.
            _ => Segments::default(),
        };
        Ok(RunDir {
            dir,
            _lock: lock,
            reuse,
            started: Instant::now(),
            cpu_started: cpu_time::ProcessTime::now(),
            earlier,
        })
    }

    /// The checkpoint to continue from, when the run resumes.
    pub fn resume<T: DeserializeOwned>(&self) -> Result<Option<T>, String> {
        if self.reuse != Reuse::Resume {
            return Ok(None);
        }
        let path = self.join(CHECKPOINT);
        let text =
            super::read::text(&path).map_err(|e| format!("cannot resume: `{}`: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("`{}` is not a checkpoint: {e}", path.display()))
    }

    /// Saves the checkpoint, then the segments up to now (a run killed mid-write keeps the
    /// previous checkpoint).
    pub fn save<T: Serialize>(&self, checkpoint: &T) -> Result<(), String> {
        let json = serde_json::to_string(checkpoint).expect("checkpoints serialise");
        self.write(CHECKPOINT, &json).map_err(|e| format!("cannot save the checkpoint: {e}"))?;
        let segments = serde_json::to_string(&self.segments()).expect("numbers serialise");
        self.write(SEGMENTS, &segments)
    }

    /// Writes `DIR/name` atomically.
    pub fn write(&self, name: &str, text: &str) -> Result<(), String> {
        let path = self.join(name);
        write_atomic(&path, text.as_bytes()).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
    }

    /// Writes `summary.json`, the run's last file, with `seconds`, `segments`, `cpu_seconds`
    /// (when every segment's CPU time is known) and `cpu_segments` filled in.
    pub fn finish(&self, summary: &mut RunSummary) -> Result<(), String> {
        let Segments { segments, cpu } = self.segments();
        summary.seconds = segments.iter().sum();
        summary.cpu_seconds = (cpu.len() == segments.len()).then(|| cpu.iter().sum());
        (summary.segments, summary.cpu_segments) = (segments, cpu);
        self.write(SUMMARY, &(serde_json::to_string_pretty(summary).expect("summaries serialise") + "\n"))
    }

    pub fn join(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The earlier processes' seconds and CPU seconds, and this one's so far.
    fn segments(&self) -> Segments {
        self.earlier.and((self.started.elapsed().as_secs_f64(), self.cpu_started.elapsed().as_secs_f64()))
    }
}

/// Whether a process holds `DIR/lock` (a run is writing to the directory). Takes the lock for
/// a moment when it is free ([`lock`] retries briefly, so a run starting then does not fail); a
/// symlink there is not followed and reads as free.
pub(super) fn is_locked(dir: &Path) -> bool {
    let path = dir.join(LOCK);
    if std::fs::symlink_metadata(&path).map_or(true, |m| m.file_type().is_symlink()) {
        return false;
    }
    let Ok(file) = File::open(&path) else { return false };
    matches!(file.try_lock(), Err(std::fs::TryLockError::WouldBlock))
}

/// Opens `DIR/lock` (a symlink there is removed, not followed) and takes its OS lock.
fn lock(dir: &Path) -> Result<File, String> {
    let path = dir.join(LOCK);
    let cannot = |e: std::io::Error| format!("cannot lock `{}`: {e}", path.display());
    if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
        std::fs::remove_file(&path).map_err(cannot)?;
    }
    let mut file =
        OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path).map_err(cannot)?;
    // A few tries: `fzb experiment status` takes the lock for a moment to see whether a run holds it.
    let mut tries = 0;
    let taken = loop {
        match file.try_lock() {
            Err(std::fs::TryLockError::WouldBlock) if tries < 5 => {
                tries += 1;
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            other => break other,
        }
    };
    match taken {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let owner = super::read::text(&path).unwrap_or_default();
            let owner = owner.trim();
            let who = if owner.is_empty() { String::new() } else { format!(" (process {owner})") };
            return Err(format!(
                "another fzb{who} is writing to `{}`\nhint: wait for it to end, or choose another `--out`",
                dir.display()
            ));
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(cannot(e)),
    }
    // For people: who holds it. The lock itself is the OS's.
    let _ = file.set_len(0).and_then(|_| writeln!(file, "{}", std::process::id()));
    Ok(file)
}

/// Writes `path` atomically: a temporary file in the same directory, synced, renamed over `path`
/// (which replaces a symlink at `path` instead of writing through it), then the directory synced.
pub(super) fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    // A leftover of this process id (or anything planted there) goes; `create_new` never follows
    // a symlink.
    let _ = std::fs::remove_file(&tmp);
    let written = (|| {
        let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written?;
    // Makes the rename durable where directories can be synced (not on every system).
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// A file of a finished run directory, with an error that says what the directory should be.
pub(super) fn read_run_file(dir: &Path, name: &str) -> Result<String, String> {
    let p = dir.join(name);
    super::read::text(&p).map_err(|e| {
        format!("cannot read `{}`: {e} (is it a finished `fzb learn` or `fzb evolve` run?)", p.display())
    })
}

/// `summary.json` of a finished run: what ran, its result, and how long it took.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct RunSummary {
    pub file: String,
    pub behavior: String,
    pub level: String,
    pub task: String,
    #[serde(default)]
    pub hierarchy: Option<String>,
    pub fold: usize,
    pub seed: u64,
    /// The best-of-run's mean validation reward.
    pub validation: f64,
    /// The best-of-run's mean test reward (what `fzb score RUN_DIR --subset test` reproduces).
    pub test: f64,
    /// Wall-clock seconds of the run: the sum of `segments`.
    pub seconds: f64,
    /// Seconds of each process that worked on the run (the first, then one per `--resume`).
    #[serde(default)]
    pub segments: Vec<f64>,
    /// CPU seconds of the run (user + system, every thread): the sum of `cpu_segments`, when
    /// they cover every segment (not for runs resumed from before fzb recorded them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_seconds: Option<f64>,
    /// CPU seconds of each process that worked on the run, as `segments`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cpu_segments: Vec<f64>,
    /// What only one runner records.
    #[serde(flatten)]
    pub run: RunKind,
}

/// The runner's own part of a [`RunSummary`].
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
pub(super) enum RunKind {
    Learn(LearnRun),
    Evolve(EvolveRun),
}

/// What `fzb learn` records.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct LearnRun {
    #[serde(with = "value_name")]
    pub method: Method,
    #[serde(default = "yes")]
    pub prune: bool,
    /// Runs from before table A.1's motor commands learned over the motor terms.
    #[serde(with = "value_name", default = "motor_terms")]
    pub motor_actions: MotorActions,
    /// The modulation the run overrode its hierarchy's with (`--modulation`), if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modulation: Option<String>,
    pub updates: u64,
    pub snapshot_every: u64,
    #[serde(with = "value_name")]
    pub encoding: Encoding,
    #[serde(with = "value_name")]
    pub traces: TraceMode,
    /// The size of the action set learned over.
    pub actions: usize,
    /// Updates at the best-of-run point.
    pub best_updates: u64,
    /// The mean test reward of the networks at the end of the run (the last snapshot's), beside
    /// the best of run's `test`. `None` in summaries written before fzb recorded it (`fzb score
    /// RUN_DIR --last` measures it from the run's checkpoint).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_test: Option<f64>,
}

/// What `fzb evolve` records.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct EvolveRun {
    pub generations: usize,
    pub population: usize,
    pub best_generation: usize,
    pub best_rules: String,
    /// Monolithic GE (`--monolithic`): `best_rules` are motor rules of the generated primitive.
    /// `None` in summaries written before fzb recorded it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub monolithic: Option<bool>,
}

fn yes() -> bool {
    true
}

fn motor_terms() -> MotorActions {
    MotorActions::Terms
}

impl RunSummary {
    /// The summary of a run of `args`; `seconds` and `segments` are filled in by
    /// [`RunDir::finish`].
    pub fn new(args: &RunArgs, task: &Task, validation: f64, test: f64, run: RunKind) -> RunSummary {
        RunSummary {
            file: args.file.clone(),
            behavior: args.behavior.clone(),
            level: args.level.clone(),
            task: task.name(),
            hierarchy: args.hierarchy.clone(),
            fold: args.fold,
            seed: args.seed,
            validation,
            test,
            seconds: 0.0,
            segments: Vec::new(),
            cpu_seconds: None,
            cpu_segments: Vec::new(),
            run,
        }
    }

    /// `DIR/summary.json`.
    pub fn read(dir: &Path) -> Result<RunSummary, String> {
        let path = dir.join(SUMMARY);
        let text = read_run_file(dir, SUMMARY)?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| format!("`{}`: {e}", path.display()))?;
        serde_json::from_value(value).map_err(|e| {
            format!("`{}` is not the summary of an `fzb learn` or `fzb evolve` run: {e}", path.display())
        })
    }

    /// The `fzb learn` part, or an error naming the run.
    pub fn evolve(&self, dir: &Path) -> Result<&EvolveRun, String> {
        match &self.run {
            RunKind::Evolve(e) => Ok(e),
            RunKind::Learn(_) => {
                Err(format!("`{}` is an `fzb learn` run, not an `fzb evolve` run", dir.display()))
            }
        }
    }

    pub fn learn(&self, dir: &Path) -> Result<&LearnRun, String> {
        match &self.run {
            RunKind::Learn(l) => Ok(l),
            RunKind::Evolve(_) => {
                Err(format!("`{}` is an `fzb evolve` run, not an `fzb learn` run", dir.display()))
            }
        }
    }
}

/// Serde for an option's value as the command line spells it (`replacing-reset`).
mod value_name {
    use clap::ValueEnum;
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<T: ValueEnum, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(value.to_possible_value().expect("no value is skipped").get_name())
    }

    pub fn deserialize<'de, T: ValueEnum, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        let text = String::deserialize(d)?;
        T::from_str(&text, false).map_err(D::Error::custom)
    }
}

/// A progress bar on standard error: redrawn in place on a terminal, one line per update
/// otherwise (logs). The ETA extrapolates from the work done in this process (a resumed run
/// does not count the work before it).
pub(super) struct Progress {
    started: Instant,
    first: u64,
    total: u64,
    tty: bool,
    /// The last count shown (a final checkpoint repeats the last point: shown once).
    last: std::cell::Cell<Option<u64>>,
}

fn clock(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    format!("{}:{:02}", s / 60, s % 60)
}

impl Progress {
    /// `first` units were done before this process started, of `total`.
    pub fn new(first: u64, total: u64) -> Progress {
        Progress {
            started: Instant::now(),
            first,
            total: total.max(1),
            tty: std::io::stderr().is_terminal(),
            last: std::cell::Cell::new(None),
        }
    }

    /// Shows `done` of the total with `text` after the bar.
    pub fn show(&self, done: u64, text: &str) {
        if self.last.replace(Some(done)) == Some(done) {
            return;
        }
        let frac = (done as f64 / self.total as f64).clamp(0.0, 1.0);
        let width = 24;
        let full = (frac * width as f64).round() as usize;
        let here = done.saturating_sub(self.first).max(1) as f64;
        let eta = self.started.elapsed().as_secs_f64() / here * self.total.saturating_sub(done) as f64;
        let line = format!(
            "[{}{}] {:>3.0}%  {text}  ETA {}",
            "#".repeat(full),
            "-".repeat(width - full),
            100.0 * frac,
            clock(eta)
        );
        if self.tty {
            eprint!("\r{line}");
        } else {
            eprintln!("{line}");
        }
    }

    /// Ends the bar's line on a terminal.
    pub fn finish(&self) {
        if self.tty {
            eprintln!();
        }
    }
}
