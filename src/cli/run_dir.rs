//! What `fzb evolve` and `fzb learn` share about a run: its output directory, the checkpoint in
//! it (read for `--resume`, saved atomically after each step) and the three subsets of its fold.

use std::path::PathBuf;

use fzb::sim::{Environment, Subset, Task};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// A run's output directory and the checkpoint file inside it.
pub(super) struct RunDir {
    pub dir: PathBuf,
    pub checkpoint: PathBuf,
}

impl RunDir {
    /// Creates `dir` (and its parents) if it is missing.
    pub fn create(dir: PathBuf) -> Result<RunDir, String> {
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
        let checkpoint = dir.join("checkpoint.json");
        Ok(RunDir { dir, checkpoint })
    }

    /// The checkpoint to continue from when `resume` is set.
    pub fn resume<T: DeserializeOwned>(&self, resume: bool) -> Result<Option<T>, String> {
        if !resume {
            return Ok(None);
        }
        let path = &self.checkpoint;
        let text =
            std::fs::read_to_string(path).map_err(|e| format!("cannot resume: `{}`: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("`{}` is not a checkpoint: {e}", path.display()))
    }

    /// Saves atomically: a run killed mid-write keeps the previous checkpoint.
    pub fn save<T: Serialize>(&self, checkpoint: &T) -> Result<(), String> {
        let tmp = self.dir.join("checkpoint.json.tmp");
        let json = serde_json::to_string(checkpoint).expect("checkpoints serialise");
        std::fs::write(&tmp, json)
            .and_then(|_| std::fs::rename(&tmp, &self.checkpoint))
            .map_err(|e| format!("cannot save the checkpoint: {e}"))
    }

    pub fn join(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}

/// The training, validation and test environments of fold `fold` of `task`, from `dir`.
pub(super) struct FoldEnvs {
    pub train: Vec<Environment>,
    pub validation: Vec<Environment>,
    pub test: Vec<Environment>,
}

impl FoldEnvs {
    pub fn load(dir: &str, task: &Task, fold: usize) -> Result<FoldEnvs, String> {
        let load = |subset| super::sim::load_envs(dir, task, fold, subset);
        Ok(FoldEnvs {
            train: load(Subset::Train)?,
            validation: load(Subset::Validation)?,
            test: load(Subset::Test)?,
        })
    }
}
