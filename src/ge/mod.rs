//! Grammatical evolution of composite rulesets (seed §5.2, §6.5).
//!
//! A [`Problem`] ties a composite at an abstraction level to a task: a genome maps (through the
//! derived or a user's grammar) to rule text, which is spliced into the composite's level in the
//! source, checked and compiled like any `.fzb` file, and scored in the simulator. Fitness is a
//! pure function of the genome, so evaluation runs in parallel without changing any result.
//! [`Problem::monolithic`] evolves instead the motor rules of one primitive over the joint state
//! (seed fig. 5.5; `monolithic.rs`).

pub mod derive;
pub mod evolve;
pub mod init;
pub mod monolithic;
pub mod params;
pub mod plot;

use crate::bnf::{self, Compiled, Grammar, MapOptions};
use crate::check::{self, FileProvider};
use crate::plan::{self, Overrides};
use crate::rl::actions::ActionSpace;
use crate::sim::{self, Controller, Environment, Task};
use crate::syntax::edit;

pub use evolve::{Checkpoint, Config, Generation, Outcome as RunOutcome, run};

/// The fitness of a genome that does not map, or whose ruleset does not check (below any reward
/// an episode can give: at most −150 plus 1,500 steps of small penalties).
pub const INVALID_FITNESS: f64 = -1.0e6;

/// The file's text and its check.
fn load(path: &str, provider: &dyn FileProvider) -> Result<(String, check::Checked), String> {
    let bytes = provider.read(path)?;
    let source = String::from_utf8(bytes).map_err(|_| format!("`{path}` is not UTF-8"))?;
    Ok((source, check::check(path, provider)))
}

/// How genomes map to phenotypes.
const MAP_OPTIONS: MapOptions = MapOptions { max_wraps: 2, max_expansions: 2_000, unit_rules_consume: true };

/// Files as the provider has them, except the root, which is the spliced candidate.
struct Overlay<'a> {
    base: &'a dyn FileProvider,
    path: &'a str,
    text: &'a str,
}

impl FileProvider for Overlay<'_> {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        if path == self.path { Ok(self.text.as_bytes().to_vec()) } else { self.base.read(path) }
    }

    fn allows_absolute_use(&self) -> bool {
        self.base.allows_absolute_use()
    }
}

/// Everything an evolutionary run evaluates against.
pub struct Problem<'a> {
    pub path: String,
    pub source: String,
    pub provider: &'a (dyn FileProvider + Sync),
    pub hierarchy: String,
    pub composite: String,
    pub level: String,
    pub task: Task,
    pub grammar: Grammar,
    compiled: Compiled,
    pub map_options: MapOptions,
    /// Monolithic GE: the generated primitive, root and hierarchy the rules go into (`level` is
    /// then `monolithic`).
    pub monolithic: Option<monolithic::Template>,
    /// Table A.1's row: the composite's joint DOA actions, or the monolithic motor commands.
    pub space: ActionSpace,
}

/// A genome's evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated {
    pub fitness: f64,
    /// The rule text, when the genome maps.
    pub phenotype: Option<String>,
    /// Why it has [`INVALID_FITNESS`], if it does.
    pub invalid: Option<String>,
}

impl<'a> Problem<'a> {
    /// Checks the file, finds the hierarchy (the first whose behaviors include the composite,
    /// unless named) and prepares the grammar (derived unless one is given).
    pub fn new(
        path: &str,
        provider: &'a (dyn FileProvider + Sync),
        hierarchy: Option<&str>,
        composite: &str,
        level: &str,
        task: Task,
        grammar: Option<Grammar>,
    ) -> Result<Problem<'a>, String> {
        let (source, checked) = load(path, provider)?;
        let model = checked.model.ok_or_else(|| format!("`{path}` has errors: run `fzb check {path}`"))?;
        let b = model
            .behavior_named(composite)
            .ok_or_else(|| format!("no behavior `{composite}` in `{path}`"))?;
        if checked.sources.get(model.behavior(b).span.file).name != path {
            return Err(format!("`{composite}` is declared in another file; evolve it where it is declared"));
        }
        let h = match hierarchy {
            Some(n) => model.hierarchy_named(n).ok_or_else(|| format!("no hierarchy `{n}`"))?,
            None => model
                .hierarchies()
                .iter()
                .find(|h| h.order.contains(&b))
                .ok_or_else(|| format!("no hierarchy runs `{composite}`"))?,
        };
        if !h.order.contains(&b) {
            return Err(format!("hierarchy `{}` does not run `{composite}`", h.name));
        }
        let grammar = match grammar {
            Some(g) => g,
            None => derive::composite_grammar(&model, composite, level, derive::Bias::Duplicate)?,
        };
        let compiled = grammar.compile()?;
        Ok(Problem {
            path: path.to_string(),
            source,
            provider,
            hierarchy: h.name.clone(),
            composite: composite.to_string(),
            level: level.to_string(),
            task,
            grammar,
            compiled,
            map_options: MAP_OPTIONS,
            monolithic: None,
            space: ActionSpace::composite(&model, b)?,
        })
    }

    /// Monolithic GE of composite `composite`'s task (module doc): the motor rules of one
    /// primitive over the joint state of the primitives below it, with the monolithic grammar
    /// of fig. 5.5 (derived unless one is given).
    pub fn monolithic(
        path: &str,
        provider: &'a (dyn FileProvider + Sync),
        composite: &str,
        task: Task,
        grammar: Option<Grammar>,
    ) -> Result<Problem<'a>, String> {
        let (source, checked) = load(path, provider)?;
        let model = checked.model.ok_or_else(|| format!("`{path}` has errors: run `fzb check {path}`"))?;
        let template = monolithic::Template::new(&source, &model, composite)?;
        let grammar = match grammar {
            Some(g) => g,
            None => derive::monolithic_grammar(&model, composite, derive::Bias::Duplicate)?,
        };
        let compiled = grammar.compile()?;
        Ok(Problem {
            path: path.to_string(),
            source,
            provider,
            hierarchy: template.hierarchy.clone(),
            composite: composite.to_string(),
            level: "monolithic".to_string(),
            task,
            grammar,
            compiled,
            map_options: MAP_OPTIONS,
            monolithic: Some(template),
            space: ActionSpace::monolithic(task.dim),
        })
    }

    /// The source with the composite's level ruleset replaced by `rules` (monolithic GE: the
    /// source with the generated primitive holding `rules`).
    pub fn splice(&self, rules: &str) -> Result<String, String> {
        match &self.monolithic {
            Some(t) => Ok(t.source(rules)),
            None => edit::replace_level(&self.source, &self.composite, &self.level, rules),
        }
    }

    /// [`Problem::splice`], and the hierarchy set to run the composite at the evolved level: the
    /// file `fzb evolve` writes, which `fzb score` runs as evolved (monolithic GE: its
    /// generated hierarchy, `--hierarchy COMPOSITE_monolithic`).
    pub fn best_source(&self, rules: &str) -> Result<String, String> {
        if self.monolithic.is_some() {
            return self.splice(rules);
        }
        edit::set_hierarchy_level(&self.splice(rules)?, &self.hierarchy, &self.composite, &self.level)
    }

    /// Checks and compiles a candidate source; the composite runs at the evolved level.
    pub fn plan(&self, candidate: &str) -> Result<crate::plan::Plan, String> {
        let overlay = Overlay { base: self.provider, path: &self.path, text: candidate };
        let checked = check::check(&self.path, &overlay);
        let Some(model) = checked.model else {
            let first = checked
                .diagnostics
                .first()
                .map_or(String::new(), |d| format!("{}: {}", d.code.as_str(), d.message));
            return Err(format!("the evolved ruleset does not check: {first}"));
        };
        let h = model.hierarchy_named(&self.hierarchy).ok_or("the hierarchy disappeared")?;
        if self.monolithic.is_some() {
            return Ok(plan::compile_with(&model, &checked.sources, h, &Overrides::default()));
        }
        let b = model.behavior_named(&self.composite).ok_or("the composite disappeared")?;
        let overrides = Overrides { levels: vec![(b, self.level.clone())], ..Overrides::default() };
        Ok(plan::compile_with(&model, &checked.sources, h, &overrides))
    }

    /// The plan of the hierarchy running `rules` as the evolved ruleset (what a phenotype is scored as).
    pub fn plan_of(&self, rules: &str) -> Result<crate::plan::Plan, String> {
        self.plan(&self.splice(rules)?)
    }

    /// The phenotype of a genome, if it maps.
    pub fn phenotype(&self, genome: &[u8]) -> Option<String> {
        bnf::map(&self.compiled, genome, self.map_options).phenotype
    }

    /// Mean total reward of a phenotype over `envs`.
    pub fn fitness_of(&self, phenotype: &str, envs: &[Environment]) -> Result<f64, String> {
        let mut controller = Controller::new(self.plan_of(phenotype)?)?;
        let mut total = 0.0;
        for env in envs {
            total += sim::run_episode(&mut controller, self.task, env, None)?.reward;
        }
        Ok(if envs.is_empty() { 0.0 } else { total / envs.len() as f64 })
    }

    /// Evaluates a genome on `envs`.
    pub fn evaluate(&self, genome: &[u8], envs: &[Environment]) -> Evaluated {
        let Some(phenotype) = self.phenotype(genome) else {
            return Evaluated {
                fitness: INVALID_FITNESS,
                phenotype: None,
                invalid: Some("the genome does not map".into()),
            };
        };
        match self.fitness_of(&phenotype, envs) {
            Ok(f) => Evaluated { fitness: f, phenotype: Some(phenotype), invalid: None },
            Err(e) => Evaluated { fitness: INVALID_FITNESS, phenotype: Some(phenotype), invalid: Some(e) },
        }
    }
}
