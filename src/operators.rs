//! The vocabulary of fuzzy operators: hedges, t-norms, s-norms, defuzzifiers, modulation modes.
//!
//! Shared by every stage (the AST names hedges, the checked model and the plan store operator
//! choices). Only names, keywords and the pointwise maths live here; no stage's data types.

use serde::{Deserialize, Serialize};

macro_rules! keyword_enum {
    ($(#[$meta:meta])* $name:ident { $($variant:ident = $kw:literal,)* }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum $name { $($variant,)* }

        impl $name {
            pub const ALL: &'static [$name] = &[$($name::$variant,)*];

            pub fn keyword(self) -> &'static str {
                match self { $($name::$variant => $kw,)* }
            }

            pub fn from_keyword(word: &str) -> Option<Self> {
                match word { $($kw => Some($name::$variant),)* _ => None }
            }
        }
    };
}

keyword_enum! {
    /// A linguistic hedge, applied to a membership degree.
    Hedge {
        Not = "not",
        Very = "very",
        Somewhat = "somewhat",
        Extremely = "extremely",
        Seldom = "seldom",
        Any = "any",
    }
}

keyword_enum! {
    /// Which rules of a ruleset fire: every rule (`all`, the seed's eq. 3.12–3.13), or only the
    /// rule of highest activation (`highest`; ties: the earliest rule), fuzzylite's `Highest 1` —
    /// which makes a complete table of product-conjoined rules behave as its crisp lookup.
    RuleActivation {
        All = "all",
        Highest = "highest",
    }
}

// `keyword_enum!` cannot mark a `#[default]` variant, so this is written out.
#[allow(clippy::derivable_impls)]
impl Default for RuleActivation {
    fn default() -> Self {
        RuleActivation::All
    }
}

keyword_enum! {
    /// A t-norm: conjunction and implication.
    TNorm {
        Min = "min",
        Product = "product",
        BoundedDifference = "bounded_difference",
        DrasticProduct = "drastic_product",
        EinsteinProduct = "einstein_product",
        HamacherProduct = "hamacher_product",
        NilpotentMinimum = "nilpotent_minimum",
    }
}

keyword_enum! {
    /// An s-norm: disjunction and aggregation.
    SNorm {
        Max = "max",
        AlgebraicSum = "algebraic_sum",
        BoundedSum = "bounded_sum",
        DrasticSum = "drastic_sum",
        EinsteinSum = "einstein_sum",
        HamacherSum = "hamacher_sum",
        NilpotentMaximum = "nilpotent_maximum",
        NormalizedSum = "normalized_sum",
        UnboundedSum = "unbounded_sum",
    }
}

keyword_enum! {
    /// How a fuzzy output set becomes a crisp value.
    Defuzzifier {
        CenterOfSums = "center_of_sums",
        Centroid = "centroid",
        Bisector = "bisector",
        MeanOfMaximum = "mean_of_maximum",
        SmallestOfMaximum = "smallest_of_maximum",
        LargestOfMaximum = "largest_of_maximum",
        WeightedAverage = "weighted_average",
        WeightedSum = "weighted_sum",
    }
}

impl Defuzzifier {
    /// `weighted_average` and `weighted_sum`: they weigh each activated term's value (a
    /// Takagi-Sugeno term's, a Tsukamoto term's inverse, any other term's centroid) instead of
    /// defuzzifying a set.
    pub fn is_weighted(self) -> bool {
        matches!(self, Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum)
    }
}

keyword_enum! {
    /// How a composite's DOA reaches its children's (seed §3.3).
    Modulation {
        Extended = "extended",
        Original = "original",
    }
}

/// `--modulation extended|original`: the keywords are the values.
impl clap::ValueEnum for Modulation {
    fn value_variants<'a>() -> &'a [Self] {
        Modulation::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.keyword()))
    }
}

impl Hedge {
    /// The hedged degree (docs/language.md, "Hedges").
    pub fn apply(self, mu: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - mu,
            Hedge::Very => mu * mu,
            Hedge::Somewhat => mu.sqrt(),
            Hedge::Extremely => {
                if mu <= 0.5 {
                    2.0 * mu * mu
                } else {
                    1.0 - 2.0 * (1.0 - mu) * (1.0 - mu)
                }
            }
            Hedge::Seldom => {
                if mu <= 0.5 {
                    (mu / 2.0).sqrt()
                } else {
                    1.0 - ((1.0 - mu) / 2.0).sqrt()
                }
            }
            Hedge::Any => 1.0,
        }
    }
}

impl TNorm {
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Min => a.min(b),
            TNorm::Product => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::DrasticProduct => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b == 0.0 {
                    0.0
                } else {
                    (a * b) / (a + b - a * b)
                }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }
}

impl SNorm {
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Max => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b == 1.0 {
                    1.0
                } else {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / (1.0f64).max(a + b),
            SNorm::UnboundedSum => a + b,
        }
    }
}
