//! The settings of a grammatical-evolution run as a PonyGE2 user sets them: a parameter file
//! (`fzb evolve --params FILE`, TOML) and the same names as command-line options, over the
//! defaults of the seed's table 6.5 (issue 18, item 14).
//!
//! [`Params`] is what the file holds (every key optional, unknown keys refused); the run's
//! [`Config`] is made from it. The operator kinds chosen here are carried out by
//! [`super::evolve`].

use serde::{Deserialize, Serialize};

use super::evolve::Config;

/// How two parents are crossed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Crossover {
    /// A cut in each parent, the tails swapped (the seed's, table 6.5).
    #[default]
    OnePoint,
    /// Two cuts in each parent, the middle parts swapped.
    TwoPoint,
}

/// What happens to individuals whose genome does not map or whose ruleset does not check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Invalid {
    /// They get fitness −1,000,000 and stay in the population (tournaments rarely pick them).
    #[default]
    Penalise,
    /// Tournaments draw only valid individuals (as long as there is one), as PonyGE2 treats an
    /// invalid individual's NaN fitness.
    Exclude,
}

/// How the first generation is made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Init {
    /// Random genomes of `min_codons`–`max_codons` codons (the seed's).
    #[default]
    Random,
    /// PonyGE2's sensible initialisation (`rhh`): ramped half-and-half derivation trees, half
    /// grown and half full, at depths up to `max_init_depth` (`super::init`).
    #[serde(alias = "rhh", alias = "ramped-half-and-half")]
    #[value(alias = "rhh", alias = "ramped-half-and-half")]
    Sensible,
    /// PonyGE2's position-independent grow (`PI_grow`), ramped to `max_init_depth`.
    PiGrow,
}

/// A parameter file: every key is optional; a missing key keeps the default (table 6.5).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub struct Params {
    pub population: Option<usize>,
    pub generations: Option<usize>,
    pub tournament: Option<usize>,
    pub crossover: Option<Crossover>,
    pub crossover_probability: Option<f64>,
    pub mutation_per_bit: Option<f64>,
    pub mutation_per_codon: Option<f64>,
    pub elitism: Option<usize>,
    pub min_codons: Option<usize>,
    pub max_codons: Option<usize>,
    pub max_genome_length: Option<usize>,
    pub max_wraps: Option<usize>,
    pub init: Option<Init>,
    pub max_init_depth: Option<usize>,
    pub invalid: Option<Invalid>,
}

impl Params {
    /// Reads a parameter file's TOML text.
    pub fn from_toml(text: &str) -> Result<Params, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    /// `self`, with every key `over` sets replaced by its value (the command line over a file).
    pub fn overridden_by(&self, over: &Params) -> Params {
        macro_rules! pick {
            ($($f:ident),*) => { Params { $($f: over.$f.or(self.$f)),* } };
        }
        pick!(
            population,
            generations,
            tournament,
            crossover,
            crossover_probability,
            mutation_per_bit,
            mutation_per_codon,
            elitism,
            min_codons,
            max_codons,
            max_genome_length,
            max_wraps,
            init,
            max_init_depth,
            invalid
        )
    }

    /// The run's configuration: the defaults, with what `self` sets; checked.
    pub fn config(&self, seed: u64, fold: usize) -> Result<Config, String> {
        let d = Config::default();
        let c = Config {
            population: self.population.unwrap_or(d.population),
            generations: self.generations.unwrap_or(d.generations),
            min_codons: self.min_codons.unwrap_or(d.min_codons),
            max_codons: self.max_codons.unwrap_or(d.max_codons),
            tournament: self.tournament.unwrap_or(d.tournament),
            crossover: self.crossover_probability.unwrap_or(d.crossover),
            mutation_per_bit: self.mutation_per_bit.unwrap_or(d.mutation_per_bit),
            elitism: self.elitism.unwrap_or(d.elitism),
            seed,
            fold,
            crossover_kind: self.crossover.unwrap_or(d.crossover_kind),
            mutation_per_codon: self.mutation_per_codon.unwrap_or(d.mutation_per_codon),
            max_genome_length: self.max_genome_length.or(d.max_genome_length),
            max_wraps: self.max_wraps.unwrap_or(d.max_wraps),
            init: self.init.unwrap_or(d.init),
            max_init_depth: self.max_init_depth.unwrap_or(d.max_init_depth),
            invalid: self.invalid.unwrap_or(d.invalid),
        };
        validate(&c)?;
        Ok(c)
    }
}

/// Refuses settings no run can use, naming the key.
fn validate(c: &Config) -> Result<(), String> {
    let probability = |name: &str, p: f64| {
        if (0.0..=1.0).contains(&p) {
            Ok(())
        } else {
            Err(format!("`{name}` is {p}; a probability is in [0, 1]"))
        }
    };
    probability("crossover_probability", c.crossover)?;
    probability("mutation_per_bit", c.mutation_per_bit)?;
    probability("mutation_per_codon", c.mutation_per_codon)?;
    if c.population < 2 {
        return Err(format!("`population` is {}; it needs at least 2 individuals", c.population));
    }
    if c.tournament < 1 {
        return Err("`tournament` must be at least 1".into());
    }
    if c.min_codons < 1 || c.min_codons > c.max_codons {
        return Err(format!(
            "`min_codons` ({}) must be at least 1 and at most `max_codons` ({})",
            c.min_codons, c.max_codons
        ));
    }
    if let Some(limit) = c.max_genome_length {
        if limit < c.max_codons {
            return Err(format!(
                "`max_genome_length` ({limit}) is below `max_codons` ({}): the first generation would \
                 already be too long",
                c.max_codons
            ));
        }
    }
    if c.max_init_depth < 1 {
        return Err("`max_init_depth` must be at least 1".into());
    }
    if c.elitism > c.population {
        return Err(format!("`elitism` ({}) is larger than the population ({})", c.elitism, c.population));
    }
    Ok(())
}

/// The settings of `config` as a parameter file (written beside a run: `params.toml`).
pub fn to_toml(config: &Config) -> String {
    let p = Params {
        population: Some(config.population),
        generations: Some(config.generations),
        tournament: Some(config.tournament),
        crossover: Some(config.crossover_kind),
        crossover_probability: Some(config.crossover),
        mutation_per_bit: Some(config.mutation_per_bit),
        mutation_per_codon: Some(config.mutation_per_codon),
        elitism: Some(config.elitism),
        min_codons: Some(config.min_codons),
        max_codons: Some(config.max_codons),
        max_genome_length: config.max_genome_length,
        max_wraps: Some(config.max_wraps),
        init: Some(config.init),
        max_init_depth: Some(config.max_init_depth),
        invalid: Some(config.invalid),
    };
    toml::to_string(&p).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_6_5() {
        let c = Params::default().config(1, 0).unwrap();
        assert_eq!(
            (c.population, c.generations, c.min_codons, c.max_codons, c.tournament),
            (50, 50, 50, 200, 7)
        );
        assert_eq!((c.crossover, c.mutation_per_bit, c.elitism), (1.0, 0.01, 0));
        assert_eq!((c.crossover_kind, c.mutation_per_codon, c.max_wraps), (Crossover::OnePoint, 0.0, 2));
        assert_eq!(c, Config::default());
    }

    #[test]
    fn files_and_options_override_in_order() {
        let file =
            Params::from_toml("population = 20\ncrossover = \"two-point\"\nmutation_per_codon = 0.02\n")
                .unwrap();
        let cli = Params { population: Some(30), ..Params::default() };
        let c = file.overridden_by(&cli).config(3, 1).unwrap();
        assert_eq!(
            (c.population, c.crossover_kind, c.mutation_per_codon, c.seed),
            (30, Crossover::TwoPoint, 0.02, 3)
        );
        let round = Params::from_toml(&to_toml(&c)).unwrap().config(3, 1).unwrap();
        assert_eq!(round, c);
    }

    #[test]
    fn bad_settings_are_named() {
        assert!(Params::from_toml("populaton = 3").unwrap_err().contains("populaton"));
        let e = Params::from_toml("crossover_probability = 1.5").unwrap().config(1, 0).unwrap_err();
        assert!(e.contains("crossover_probability"), "{e}");
        let e = Params::from_toml("min_codons = 300").unwrap().config(1, 0).unwrap_err();
        assert!(e.contains("min_codons"), "{e}");
        let e = Params::from_toml("max_genome_length = 100").unwrap().config(1, 0).unwrap_err();
        assert!(e.contains("max_genome_length"), "{e}");
    }
}
