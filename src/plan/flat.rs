//! The plan section of an engine imported from FLL or FCL: fuzzylite's evaluation semantics.
//!
//! With a [`Flat`] section the plan has one primitive behavior whose targets are every output,
//! and one ruleset per rule block. The engine runs the blocks in order, each with its activation
//! method; every fired rule adds one activated term per consequent to its output; an output's
//! terms are aggregated with the output's own s-norm; an output term read in an antecedent is
//! the aggregated degree of that term so far (fuzzylite's chaining). Defaults may be `nan`.
//! docs/interop.md states the semantics and how each field comes from FLL and FCL.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{Plan, Target};
use crate::operators::SNorm;

/// fuzzylite semantics of an imported engine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Flat {
    pub compat: Compat,
    /// Rule blocks in evaluation order (disabled blocks are left out).
    pub blocks: Vec<Block>,
    /// Per crisp input, in `Plan::inputs` order.
    pub inputs: Vec<FlatInput>,
    /// Per output, in `Plan::outputs` order.
    pub outputs: Vec<FlatOutput>,
}

/// Which fuzzylite's definitions the engine follows where they changed between versions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Compat {
    /// fuzzylite 7 and pyfuzzylite 8: every rule fires; `MeanOfMaximum` is the mean of all
    /// maximal samples; a defuzzified `nan` becomes the default.
    #[default]
    Fuzzylite8,
    /// fuzzylite 6 (C++): a rule fires only if its degree exceeds 0 by fuzzylite's `macheps`
    /// (1e-6); comparisons in activation methods and defuzzifiers use that tolerance;
    /// `MeanOfMaximum` is the middle of the first plateau; the default applies only when
    /// nothing fired.
    Fuzzylite6,
}

impl Compat {
    pub fn keyword(self) -> &'static str {
        match self {
            Compat::Fuzzylite8 => "fuzzylite8",
            Compat::Fuzzylite6 => "fuzzylite6",
        }
    }

    pub fn from_keyword(word: &str) -> Option<Compat> {
        match word {
            "fuzzylite8" => Some(Compat::Fuzzylite8),
            "fuzzylite6" => Some(Compat::Fuzzylite6),
            _ => None,
        }
    }
}

/// `--compat fuzzylite8|fuzzylite6`: the keywords are the values.
impl clap::ValueEnum for Compat {
    fn value_variants<'a>() -> &'a [Self] {
        &[Compat::Fuzzylite8, Compat::Fuzzylite6]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.keyword()))
    }
}

/// One rule block: its ruleset and how its rules are chosen to fire.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Block {
    pub ruleset: u32,
    pub activation: Activation,
}

/// fuzzylite's activation methods (which rules of a block fire, and with what degree).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Activation {
    /// Every rule, in order (each sees what the rules before it produced).
    General,
    /// The first `rules` rules (in order) whose degree is above 0 and at least `threshold`.
    First { rules: u32, threshold: f64 },
    /// The same, counting from the last rule backwards.
    Last { rules: u32, threshold: f64 },
    /// The `rules` rules of highest degree above 0 (ties: the earlier rule first).
    Highest { rules: u32 },
    /// The `rules` rules of lowest degree above 0.
    Lowest { rules: u32 },
    /// Every rule above 0, its degree divided by the sum of those degrees.
    Proportional,
    /// Every rule whose degree compares with `threshold` as `comparator` says.
    Threshold { comparator: Comparator, threshold: f64 },
}

impl Activation {
    /// The FLL name.
    pub fn name(self) -> &'static str {
        match self {
            Activation::General => "General",
            Activation::First { .. } => "First",
            Activation::Last { .. } => "Last",
            Activation::Highest { .. } => "Highest",
            Activation::Lowest { .. } => "Lowest",
            Activation::Proportional => "Proportional",
            Activation::Threshold { .. } => "Threshold",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Comparator {
    Less,
    LessOrEqual,
    Equal,
    NotEqual,
    GreaterOrEqual,
    Greater,
}

impl Comparator {
    pub const ALL: [Comparator; 6] = [
        Comparator::Less,
        Comparator::LessOrEqual,
        Comparator::Equal,
        Comparator::NotEqual,
        Comparator::GreaterOrEqual,
        Comparator::Greater,
    ];

    /// As written in FLL: `<`, `<=`, `==`, `!=`, `>=`, `>`.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparator::Less => "<",
            Comparator::LessOrEqual => "<=",
            Comparator::Equal => "==",
            Comparator::NotEqual => "!=",
            Comparator::GreaterOrEqual => ">=",
            Comparator::Greater => ">",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FlatInput {
    /// Clamp the value into the range (`lock-range`); otherwise memberships see it as given.
    pub lock_range: bool,
    /// A disabled variable reads 0 in every proposition (hedges are not applied).
    pub enabled: bool,
}

/// How one output becomes crisp.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatOutput {
    /// A disabled output is never activated nor defuzzified: its value is `nan`.
    pub enabled: bool,
    /// Combines the activated terms; `None` (FLL `none`) sums activation degrees and leaves no
    /// fuzzy set to integrate (only `Singletons` can then defuzzify).
    pub aggregation: Option<SNorm>,
    pub defuzzifier: FlatDefuzzifier,
    /// The value when the defuzzifier gives `nan` (may itself be `nan`).
    #[serde(serialize_with = "ser_num", deserialize_with = "de_num")]
    pub default: f64,
    /// Clamp the result into the range.
    pub lock_range: bool,
    /// Keep the previous evaluation's value instead of `nan`.
    pub lock_previous: bool,
}

/// fuzzylite's integral defuzzifiers (on the output's grid), FCL's center of gravity for
/// singletons, and fuzzylite's weighted defuzzifiers of Takagi-Sugeno and Tsukamoto outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlatDefuzzifier {
    Centroid,
    Bisector,
    MeanOfMaximum,
    SmallestOfMaximum,
    LargestOfMaximum,
    /// FCL `COGS`: `Σ x_t A_t / Σ A_t` over singleton terms at `x_t`, `A_t` the aggregated
    /// degree of the term.
    Singletons,
    /// fuzzylite's `WeightedAverage`: `Σ w z / Σ w` over the activated terms (grouped per term
    /// by the aggregation when there is one), `w` the degree and `z` the term's value at `w`.
    WeightedAverage(Weighted),
    /// fuzzylite's `WeightedSum`: `Σ w z`.
    WeightedSum(Weighted),
}

/// What a weighted defuzzifier takes as a term's value `z` at degree `w` (fuzzylite's type;
/// `Automatic` is resolved from the terms when the engine is read).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weighted {
    /// The term's value (`Constant`, `Linear`, `Function` of the inputs and of `x` = `w`).
    TakagiSugeno,
    /// The monotonic term inverted at `w`: the `z` where its membership is `w`.
    Tsukamoto,
}

impl Weighted {
    /// The FLL name of the type.
    pub fn name(self) -> &'static str {
        match self {
            Weighted::TakagiSugeno => "TakagiSugeno",
            Weighted::Tsukamoto => "Tsukamoto",
        }
    }
}

impl FlatDefuzzifier {
    /// The FLL name (`Singletons` has none: FCL's `COGS`).
    pub fn name(self) -> &'static str {
        match self {
            FlatDefuzzifier::Centroid => "Centroid",
            FlatDefuzzifier::Bisector => "Bisector",
            FlatDefuzzifier::MeanOfMaximum => "MeanOfMaximum",
            FlatDefuzzifier::SmallestOfMaximum => "SmallestOfMaximum",
            FlatDefuzzifier::LargestOfMaximum => "LargestOfMaximum",
            FlatDefuzzifier::Singletons => "COGS",
            FlatDefuzzifier::WeightedAverage(_) => "WeightedAverage",
            FlatDefuzzifier::WeightedSum(_) => "WeightedSum",
        }
    }

    /// Whether it integrates the aggregated fuzzy set on the grid (else it reads degrees).
    pub fn integrates(self) -> bool {
        !matches!(
            self,
            FlatDefuzzifier::Singletons
                | FlatDefuzzifier::WeightedAverage(_)
                | FlatDefuzzifier::WeightedSum(_)
        )
    }

    /// The weighted type, for `WeightedAverage` and `WeightedSum`.
    pub fn weighted(self) -> Option<Weighted> {
        match self {
            FlatDefuzzifier::WeightedAverage(w) | FlatDefuzzifier::WeightedSum(w) => Some(w),
            _ => None,
        }
    }
}

/// Numbers that may be `nan` or infinite: JSON has no such numbers, so they are strings.
fn ser_num<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else if x.is_nan() {
        s.serialize_str("nan")
    } else if *x > 0.0 {
        s.serialize_str("inf")
    } else {
        s.serialize_str("-inf")
    }
}

fn de_num<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Num {
        F(f64),
        S(String),
    }
    match Num::deserialize(d)? {
        Num::F(x) => Ok(x),
        Num::S(s) => match s.as_str() {
            "nan" => Ok(f64::NAN),
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            _ => Err(serde::de::Error::custom(format!("`{s}` is not a number"))),
        },
    }
}

impl Flat {
    /// The checks `Plan::validate` adds for a flat plan (`Err` names what is wrong).
    pub(super) fn validate(&self, plan: &Plan) -> Result<(), String> {
        if self.inputs.len() != plan.inputs.len() || self.outputs.len() != plan.outputs.len() {
            return Err("flat section sizes".into());
        }
        let b = &plan.behaviors[0];
        let all_outputs: Vec<Target> = plan.outputs.iter().map(|&var| Target::Output { var }).collect();
        if plan.behaviors.len() != 1 || b.targets != all_outputs || !plan.steps.is_empty() {
            return Err("a flat plan has one behavior targeting every output".into());
        }
        for block in &self.blocks {
            if block.ruleset as usize >= plan.rulesets.len() {
                return Err("rule block".into());
            }
        }
        for (o, &var) in self.outputs.iter().zip(&plan.outputs) {
            if o.defuzzifier.integrates() && o.aggregation.is_none() {
                return Err(format!("output {var} has no aggregation to integrate"));
            }
        }
        Ok(())
    }
}
