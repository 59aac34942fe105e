//! Experiments as declarative files (`experiments/*.toml`, `fzb experiment`): a spec names the
//! conditions compared (method, level, task, hierarchy, budget), the folds and seeds, and the
//! seed tables it reruns; its plan is the list of runs, one per condition × seed × fold, each
//! with a stable id and its own run directory, run by `fzb learn` or `fzb evolve`'s runners.
//!
//! - `mod.rs` — the spec (TOML), its checks and the plan.
//! - `report.rs` — finished runs compared: the seed's table layout, t-tests, ANOVAs, curves.
//! - `seed.rs` — the seed's published numbers (tables C.1–C.21, `data/seed/appendix-c.toml`).
//! - `status.rs` — how far a campaign has got: runs finished, running, stopped, CPU time left.
//!
//! No I/O: the spec comes in as text; the CLI reads and writes run directories.

pub mod report;
pub mod seed;
pub mod status;

use serde::{Deserialize, Serialize};

use crate::sim::Task;

/// The default number of permutations of the randomized ANOVA.
pub const PERMUTATIONS: usize = 10_000;

/// A condition's fields as written (in `[defaults]` or one `[[condition]]`): each missing one is
/// taken from `[defaults]`, then from the method's default.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fields {
    pub name: Option<String>,
    /// composite, modular, monolithic (RL) or ge.
    pub method: Option<String>,
    pub file: Option<String>,
    pub behavior: Option<String>,
    pub level: Option<String>,
    pub hierarchy: Option<String>,
    pub task: Option<String>,
    /// RL: total Q-value updates and the snapshot interval.
    pub updates: Option<u64>,
    pub every: Option<u64>,
    pub encoding: Option<String>,
    pub traces: Option<String>,
    pub prune: Option<bool>,
    /// GE: generations, population and an optional grammar file.
    pub generations: Option<usize>,
    pub population: Option<usize>,
    pub grammar: Option<String>,
    /// GE: evolve the motor rules of one primitive over the joint state (seed fig. 5.5,
    /// `fzb evolve --monolithic`) instead of the composite's level.
    pub monolithic: Option<bool>,
    /// RL: run the hierarchy with this modulation (`original` or `extended`) instead of the one
    /// its file declares (`fzb learn --modulation`; seed fig. 7.11).
    pub modulation: Option<String>,
    /// The condition's row label in the seed's tables, when it differs from `name`.
    pub seed_label: Option<String>,
    /// The seeds this condition runs, a subset of the spec's (default: all of them) — for a
    /// costly condition run once per fold where the headline comparisons get four seeds.
    pub seeds: Option<Vec<u64>>,
}

/// A spec as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Written {
    name: String,
    title: Option<String>,
    /// The seed's tables this experiment reruns (`C.1`, `C.13`, …).
    #[serde(default)]
    tables: Vec<String>,
    folds: Option<Vec<usize>>,
    seeds: Option<Vec<u64>>,
    out: Option<String>,
    results: Option<String>,
    envs: Option<String>,
    effective: Option<f64>,
    permutations: Option<usize>,
    /// Pairs of condition names to compare (default: every pair).
    compare: Option<Vec<[String; 2]>>,
    #[serde(default)]
    defaults: Fields,
    #[serde(default, rename = "condition")]
    conditions: Vec<Fields>,
}

/// How a condition learns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    Composite,
    Modular,
    Monolithic,
    Ge,
}

impl Method {
    fn parse(s: &str) -> Result<Method, String> {
        Ok(match s {
            "composite" => Method::Composite,
            "modular" => Method::Modular,
            "monolithic" => Method::Monolithic,
            "ge" => Method::Ge,
            other => {
                return Err(format!("unknown method `{other}`: composite, modular, monolithic (RL) or ge"));
            }
        })
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Method::Composite => "composite",
            Method::Modular => "modular",
            Method::Monolithic => "monolithic",
            Method::Ge => "ge",
        }
    }

    /// RL (`fzb learn`) rather than GE (`fzb evolve`).
    pub fn learns(self) -> bool {
        self != Method::Ge
    }
}

/// One condition, every field resolved.
#[derive(Clone, Debug, Serialize)]
pub struct Condition {
    pub name: String,
    /// The run-id prefix: the name in lowercase, words joined by `-`.
    pub slug: String,
    pub seed_label: String,
    pub method: Method,
    pub file: String,
    pub behavior: String,
    pub level: String,
    pub hierarchy: Option<String>,
    pub task: String,
    pub updates: u64,
    pub every: u64,
    pub encoding: String,
    pub traces: String,
    pub prune: bool,
    pub generations: usize,
    pub population: usize,
    pub grammar: Option<String>,
    pub monolithic: bool,
    pub modulation: Option<String>,
    /// The spec's seeds this condition runs (`None`: every one).
    pub seeds: Option<Vec<u64>>,
}

/// A checked spec.
#[derive(Clone, Debug, Serialize)]
pub struct Spec {
    pub name: String,
    pub title: String,
    pub tables: Vec<String>,
    pub folds: Vec<usize>,
    pub seeds: Vec<u64>,
    /// Run directories are `OUT/NAME/ID`.
    pub out: String,
    /// Completed runs' small files are copied to `RESULTS/NAME/ID` (if set).
    pub results: Option<String>,
    pub envs: String,
    pub effective: f64,
    pub permutations: usize,
    pub conditions: Vec<Condition>,
    /// Pairs of condition indices compared.
    pub comparisons: Vec<(usize, usize)>,
}

/// One run of the plan.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// Position in the plan (0-based; Slurm array indices and `--index`): changes when the spec
    /// does, unlike the id.
    pub index: usize,
    /// `SLUG-fFOLD-sSEED`: stable whatever else the spec lists.
    pub id: String,
    pub condition: usize,
    pub fold: usize,
    pub seed: u64,
    /// The run directory.
    pub dir: String,
}

/// `Full Original Alg.` → `full-original-alg`.
pub fn slug(name: &str) -> String {
    let mut s = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('-') && !s.is_empty() {
            s.push('-');
        }
    }
    s.trim_end_matches('-').to_string()
}

fn resolve(c: &Fields, d: &Fields, k: usize) -> Result<Condition, String> {
    macro_rules! pick {
        ($f:ident) => {
            c.$f.clone().or_else(|| d.$f.clone())
        };
    }
    let name = c.name.clone().ok_or_else(|| format!("condition {} has no `name`", k + 1))?;
    let need = |v: Option<String>, what: &str| v.ok_or_else(|| format!("condition `{name}` has no `{what}`"));
    let method =
        Method::parse(&need(pick!(method), "method")?).map_err(|e| format!("condition `{name}`: {e}"))?;
    let task = need(pick!(task), "task")?;
    Task::parse(&task).map_err(|e| format!("condition `{name}`: {e}"))?;
    let slug = slug(&name);
    if slug.is_empty() {
        return Err(format!("condition `{name}` needs a letter or digit in its name"));
    }
    let condition = Condition {
        seed_label: pick!(seed_label).unwrap_or_else(|| name.clone()),
        slug,
        method,
        file: need(pick!(file), "file")?,
        behavior: need(pick!(behavior), "behavior")?,
        level: pick!(level).unwrap_or_else(|| "full".into()),
        hierarchy: pick!(hierarchy),
        task,
        updates: pick!(updates).unwrap_or(20_000),
        every: pick!(every).unwrap_or(1_000),
        encoding: pick!(encoding).unwrap_or_else(|| "terms".into()),
        traces: pick!(traces).unwrap_or_else(|| "replacing".into()),
        prune: pick!(prune).unwrap_or(true),
        generations: pick!(generations).unwrap_or(50),
        population: pick!(population).unwrap_or(50),
        grammar: pick!(grammar),
        monolithic: pick!(monolithic).unwrap_or(false),
        modulation: pick!(modulation),
        seeds: pick!(seeds),
        name,
    };
    if let Some(m) = &condition.modulation {
        if crate::operators::Modulation::from_keyword(m).is_none() {
            return Err(format!(
                "condition `{}`: unknown modulation `{m}`: original or extended",
                condition.name
            ));
        }
        if !condition.method.learns() {
            return Err(format!("condition `{}`: `modulation` is for RL conditions", condition.name));
        }
    }
    if condition.monolithic && condition.method.learns() {
        return Err(format!(
            "condition `{}`: `monolithic = true` is for GE; monolithic RL is `method = \"monolithic\"`",
            condition.name
        ));
    }
    if condition.method.learns() && (condition.every == 0 || condition.updates < condition.every) {
        return Err(format!("condition `{}`: `every` must be between 1 and `updates`", condition.name));
    }
    if !condition.method.learns() && (condition.generations == 0 || condition.population < 2) {
        return Err(format!("condition `{}`: GE needs a generation and a population of two", condition.name));
    }
    Ok(condition)
}

impl Spec {
    /// Reads and checks a spec; errors name the problem (TOML errors with line and column).
    pub fn parse(text: &str) -> Result<Spec, String> {
        let w: Written = toml::from_str(text).map_err(|e| e.to_string().trim_end().to_string())?;
        if slug(&w.name) != w.name {
            return Err(format!(
                "`name = \"{}\"` must be lowercase words joined by `-` (e.g. `{}`)",
                w.name,
                slug(&w.name)
            ));
        }
        if w.conditions.is_empty() {
            return Err("the spec has no `[[condition]]`".into());
        }
        let conditions = w
            .conditions
            .iter()
            .enumerate()
            .map(|(k, c)| resolve(c, &w.defaults, k))
            .collect::<Result<Vec<_>, _>>()?;
        if conditions.iter().any(|c| c.method.learns() != conditions[0].method.learns()) {
            return Err("a spec's conditions are all RL or all GE (their curves share one x axis)".into());
        }
        for (i, c) in conditions.iter().enumerate() {
            if let Some(o) = conditions[..i].iter().find(|o| o.slug == c.slug) {
                return Err(format!(
                    "conditions `{}` and `{}` have the same run-id prefix `{}`",
                    o.name, c.name, c.slug
                ));
            }
        }
        let folds = w.folds.unwrap_or_else(|| (0..10).collect());
        if let Some(f) = folds.iter().find(|f| **f >= 10) {
            return Err(format!("fold {f} does not exist: folds are 0 to 9"));
        }
        let seeds = w.seeds.unwrap_or_else(|| vec![1]);
        for (what, dup) in [("folds", has_duplicate(&folds)), ("seeds", has_duplicate(&seeds))] {
            if dup {
                return Err(format!("`{what}` lists a value twice"));
            }
        }
        if folds.is_empty() || seeds.is_empty() {
            return Err("`folds` and `seeds` need at least one value each".into());
        }
        for c in &conditions {
            if let Some(own) = &c.seeds {
                if own.is_empty() || has_duplicate(own) {
                    return Err(format!("condition `{}`: `seeds` needs distinct values", c.name));
                }
                if let Some(s) = own.iter().find(|s| !seeds.contains(s)) {
                    return Err(format!(
                        "condition `{}` runs seed {s}, which is not one of the spec's `seeds`",
                        c.name
                    ));
                }
            }
        }
        let index = |n: &str| {
            conditions.iter().position(|c| c.name == n).ok_or_else(|| {
                let names: Vec<&str> = conditions.iter().map(|c| c.name.as_str()).collect();
                format!("`compare` names `{n}`, which is not a condition ({})", names.join(", "))
            })
        };
        let comparisons = match &w.compare {
            Some(pairs) => {
                pairs.iter().map(|[a, b]| Ok((index(a)?, index(b)?))).collect::<Result<Vec<_>, String>>()?
            }
            None => {
                (0..conditions.len()).flat_map(|i| (i + 1..conditions.len()).map(move |j| (i, j))).collect()
            }
        };
        if let Some((a, _)) = comparisons.iter().find(|(a, b)| a == b) {
            return Err(format!("`compare` pairs `{}` with itself", conditions[*a].name));
        }
        for t in &w.tables {
            if seed::table(t).is_none() {
                return Err(format!(
                    "`tables` names `{t}`, which is not one of the seed's tables C.1 to C.21"
                ));
            }
        }
        Ok(Spec {
            title: w.title.unwrap_or_else(|| w.name.clone()),
            name: w.name,
            tables: w.tables,
            folds,
            seeds,
            out: w.out.unwrap_or_else(|| "runs/experiments".into()),
            results: w.results,
            envs: w.envs.unwrap_or_else(|| "data/envs".into()),
            effective: w.effective.unwrap_or(crate::rl::report::EFFECTIVE),
            permutations: w.permutations.unwrap_or(PERMUTATIONS),
            conditions,
            comparisons,
        })
    }

    /// Whether the conditions learn by RL (x = updates) rather than GE (x = generations).
    pub fn learns(&self) -> bool {
        self.conditions[0].method.learns()
    }

    /// The runs: seeds in spec order, then conditions, then folds — so a campaign's first runs
    /// give every condition one seed on every fold.
    pub fn plan(&self) -> Vec<Run> {
        let mut runs = Vec::new();
        for &seed in &self.seeds {
            for (k, c) in self.conditions.iter().enumerate() {
                if c.seeds.as_ref().is_some_and(|own| !own.contains(&seed)) {
                    continue;
                }
                for &fold in &self.folds {
                    let id = format!("{}-f{fold}-s{seed}", c.slug);
                    let dir = format!("{}/{}/{id}", self.out.trim_end_matches('/'), self.name);
                    runs.push(Run { index: runs.len(), id, condition: k, fold, seed, dir });
                }
            }
        }
        runs
    }

    /// The `fzb` arguments that perform `run` (`learn …` or `evolve …`), continuing its
    /// checkpoint when `resume` is set.
    pub fn command(&self, run: &Run, resume: bool) -> Vec<String> {
        let c = &self.conditions[run.condition];
        let mut a: Vec<String> = Vec::new();
        let mut push = |k: &str, v: String| {
            a.push(k.to_string());
            a.push(v);
        };
        if c.method.learns() {
            push("learn", c.file.clone());
            push("--method", c.method.as_str().into());
            push("--updates", c.updates.to_string());
            push("--every", c.every.to_string());
            push("--encoding", c.encoding.clone());
            push("--traces", c.traces.clone());
        } else {
            push("evolve", c.file.clone());
            push("--generations", c.generations.to_string());
            push("--population", c.population.to_string());
            if let Some(g) = &c.grammar {
                push("--grammar", g.clone());
            }
        }
        push("--behavior", c.behavior.clone());
        push("--level", c.level.clone());
        push("--task", c.task.clone());
        if let Some(h) = &c.hierarchy {
            push("--hierarchy", h.clone());
        }
        push("--fold", run.fold.to_string());
        push("--seed", run.seed.to_string());
        push("--envs", self.envs.clone());
        push("--out", run.dir.clone());
        if c.method.learns() && !c.prune {
            a.push("--no-prune".into());
        }
        if c.monolithic {
            a.push("--monolithic".into());
        }
        if let Some(m) = &c.modulation {
            a.extend(["--modulation".to_string(), m.clone()]);
        }
        if resume {
            a.push("--resume".into());
        }
        a
    }
}

fn has_duplicate<T: PartialEq>(xs: &[T]) -> bool {
    xs.iter().enumerate().any(|(i, x)| xs[..i].contains(x))
}

/// A command line for people: arguments with spaces or quotes are single-quoted.
pub fn shell_words(args: &[String]) -> String {
    args.iter()
        .map(|a| {
            if !a.is_empty() && a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=:,".contains(c)) {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-condition spec, two folds × two seeds (also used by `status.rs`'s tests).
    pub(super) const SPEC: &str = r#"
name = "tiny"
folds = [0, 1]
seeds = [1, 2]
[defaults]
file = "examples/ca_gs.fzb"
behavior = "ca_gs"
task = "ca-gs-2d"
[[condition]]
name = "Full"
method = "composite"
updates = 200
every = 100
[[condition]]
name = "Modified Small"
method = "composite"
level = "small"
"#;

    #[test]
    fn plan_lists_condition_seed_fold_with_stable_ids() {
        let spec = Spec::parse(SPEC).unwrap();
        let plan = spec.plan();
        assert_eq!(plan.len(), 8);
        assert_eq!(plan[0].id, "full-f0-s1");
        assert_eq!(plan[2].id, "modified-small-f0-s1");
        assert_eq!(plan[4].id, "full-f0-s2");
        assert_eq!(plan[7].dir, "runs/experiments/tiny/modified-small-f1-s2");
        assert_eq!(plan[3].condition, 1);
        assert_eq!(spec.comparisons, vec![(0, 1)]);
        let learn = shell_words(&spec.command(&plan[0], false));
        assert_eq!(
            learn,
            "learn examples/ca_gs.fzb --method composite --updates 200 --every 100 --encoding terms --traces replacing --behavior ca_gs --level full --task ca-gs-2d --fold 0 --seed 1 --envs data/envs --out runs/experiments/tiny/full-f0-s1"
        );
        let ge_text = SPEC.replace("\"composite\"", "\"ge\"").replace("every = 100", "population = 4");
        let ge = Spec::parse(&ge_text).unwrap();
        let evolve = ge.command(&ge.plan()[0], true);
        assert_eq!(evolve[0], "evolve");
        assert!(evolve.ends_with(&["--resume".to_string()]));
        assert!(evolve.windows(2).any(|w| w == ["--population", "4"]));
        assert!(!evolve.contains(&"--monolithic".to_string()));
        let mono =
            Spec::parse(&ge_text.replace("population = 4", "population = 4\nmonolithic = true")).unwrap();
        assert!(mono.command(&mono.plan()[0], false).contains(&"--monolithic".to_string()));
    }

    #[test]
    fn a_condition_may_run_a_subset_of_the_seeds() {
        let spec = Spec::parse(&SPEC.replace("level = \"small\"", "level = \"small\"\nseeds = [2]")).unwrap();
        let ids: Vec<String> = spec.plan().into_iter().map(|r| r.id).collect();
        assert_eq!(
            ids,
            [
                "full-f0-s1",
                "full-f1-s1",
                "full-f0-s2",
                "full-f1-s2",
                "modified-small-f0-s2",
                "modified-small-f1-s2"
            ]
        );
        let e = Spec::parse(&SPEC.replace("level = \"small\"", "seeds = [3]")).unwrap_err();
        assert!(e.contains("seed 3, which is not one of the spec's"), "{e}");
    }

    #[test]
    fn bad_specs_say_what_is_wrong() {
        let bad = |edit: &str, expect: &str| {
            let e = Spec::parse(&format!("{SPEC}{edit}")).unwrap_err();
            assert!(e.contains(expect), "{edit}: {e}");
        };
        let e = Spec::parse(&format!("compare = [[\"Full\", \"Nope\"]]\n{SPEC}")).unwrap_err();
        assert!(e.contains("`Nope`, which is not a condition"), "{e}");
        bad("[[condition]]\nname = \"full\"\nmethod = \"modular\"", "same run-id prefix");
        bad("[[condition]]\nname = \"GE\"\nmethod = \"ge\"", "all RL or all GE");
        bad("[[condition]]\nname = \"X\"\nmethod = \"sarsa\"", "unknown method");
        bad("[[condition]]\nname = \"X\"\nmethod = \"ge\"\ntask = \"ca-gs\"", "needs a dimension");
        bad("[[condition]]\nname = \"X\"\nmethod = \"ge\"\ncolour = 1", "colour");
        bad("[[condition]]\nname = \"X\"\nmethod = \"composite\"\nmonolithic = true", "is for GE");
        bad(
            "[[condition]]\nname = \"X\"\nmethod = \"composite\"\nmodulation = \"both\"",
            "unknown modulation",
        );
        let original =
            Spec::parse(&SPEC.replace("every = 100", "every = 100\nmodulation = \"original\"")).unwrap();
        let argv = original.command(&original.plan()[0], false);
        assert!(argv.windows(2).any(|w| w == ["--modulation", "original"]), "{argv:?}");
        assert!(Spec::parse("name = \"Tiny\"\n").unwrap_err().contains("lowercase"));
        assert!(Spec::parse(&SPEC.replace("[0, 1]", "[0, 10]")).unwrap_err().contains("fold 10"));
        assert!(
            Spec::parse(&SPEC.replace("folds", "tables = [\"C.99\"]\nfolds")).unwrap_err().contains("C.99")
        );
    }
}
