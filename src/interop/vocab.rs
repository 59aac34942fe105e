//! The operator vocabulary of the interchange formats: one table per operator kind (t-norms,
//! s-norms — also FCL's accumulations —, defuzzifiers) holding each operator's fzb, FLL, FCL and
//! (t-norms and s-norms) MATLAB FIS spellings.
//!
//! The fzb spelling is the operator's own keyword (`TNorm::keyword`, …; the enums of
//! `crate::operators` and `crate::plan` are fzb's vocabulary). FLL spellings are fuzzylite's
//! class names. FCL spellings are IEC 61131-7's, jFuzzyLogic's and fuzzylite's FCL export's; an
//! operator with several is read under each and written under the first. Readers and writers of
//! both formats look spellings up here and nowhere else.

use crate::operators::{SNorm, TNorm};
use crate::plan::FlatDefuzzifier;

/// One operator and how each format spells it.
#[derive(Debug)]
pub(super) struct Spelling<T> {
    pub op: T,
    /// fuzzylite's class name (`None`: FLL has no such operator).
    pub fll: Option<&'static str>,
    /// FCL's names, the written one first (empty: FCL has no such operator).
    pub fcl: &'static [&'static str],
    /// The FIS name: MATLAB's where it has one, else fuzzylite's FIS export's (`None`: no FIS
    /// name here; FIS defuzzifiers have their own table in `fis`).
    pub fis: Option<&'static str>,
}

const fn row<T>(op: T, fll: &'static str, fcl: &'static [&'static str]) -> Spelling<T> {
    Spelling { op, fll: Some(fll), fcl, fis: None }
}

const fn op<T>(op: T, fll: &'static str, fcl: &'static [&'static str], fis: &'static str) -> Spelling<T> {
    Spelling { op, fll: Some(fll), fcl, fis: Some(fis) }
}

/// Every t-norm (conjunction, implication; FCL's `AND` and `ACT`).
pub(super) const TNORMS: &[Spelling<TNorm>] = &[
    op(TNorm::Min, "Minimum", &["MIN"], "min"),
    op(TNorm::Product, "AlgebraicProduct", &["PROD"], "prod"),
    op(TNorm::BoundedDifference, "BoundedDifference", &["BDIF"], "bounded_difference"),
    op(TNorm::DrasticProduct, "DrasticProduct", &["DMIN", "DPROD"], "drastic_product"),
    op(TNorm::EinsteinProduct, "EinsteinProduct", &["EPROD"], "einstein_product"),
    op(TNorm::HamacherProduct, "HamacherProduct", &["HAMACHER", "HPROD"], "hamacher_product"),
    op(TNorm::NilpotentMinimum, "NilpotentMinimum", &["NIPMIN", "NMIN"], "nilpotent_minimum"),
];

/// Every s-norm (disjunction, aggregation; FCL's `OR` and `ACCU`).
pub(super) const SNORMS: &[Spelling<SNorm>] = &[
    op(SNorm::Max, "Maximum", &["MAX"], "max"),
    op(SNorm::AlgebraicSum, "AlgebraicSum", &["ASUM", "PROBOR"], "probor"),
    op(SNorm::BoundedSum, "BoundedSum", &["BSUM"], "bounded_sum"),
    op(SNorm::DrasticSum, "DrasticSum", &["DMAX", "DSUM"], "drastic_sum"),
    op(SNorm::EinsteinSum, "EinsteinSum", &["EINSTEIN", "ESUM"], "einstein_sum"),
    op(SNorm::HamacherSum, "HamacherSum", &["HSUM"], "hamacher_sum"),
    op(SNorm::NilpotentMaximum, "NilpotentMaximum", &["NIPMAX", "NMAX"], "nilpotent_maximum"),
    op(SNorm::NormalizedSum, "NormalizedSum", &["NSUM"], "normalized_sum"),
    op(SNorm::UnboundedSum, "UnboundedSum", &["SUM", "USUM"], "sum"),
];

/// Every defuzzifier of a flat engine (FLL's `defuzzifier:`, FCL's `METHOD`), in the order FCL's
/// messages list them. FCL's `COGS` is
/// fuzzylite's `WeightedAverage` over `Constant` terms, which FLL spells only as Takagi-Sugeno.
pub(super) const DEFUZZIFIERS: &[Spelling<FlatDefuzzifier>] = &[
    row(FlatDefuzzifier::Centroid, "Centroid", &["COG"]),
    Spelling { op: FlatDefuzzifier::Singletons, fll: None, fcl: &["COGS"], fis: None },
    row(FlatDefuzzifier::Bisector, "Bisector", &["COA"]),
    row(FlatDefuzzifier::SmallestOfMaximum, "SmallestOfMaximum", &["LM"]),
    row(FlatDefuzzifier::LargestOfMaximum, "LargestOfMaximum", &["RM"]),
    row(FlatDefuzzifier::MeanOfMaximum, "MeanOfMaximum", &["MM"]),
];

/// The operator FLL spells `name` (exactly, as fuzzylite does).
pub(super) fn from_fll<T: Copy>(table: &[Spelling<T>], name: &str) -> Option<T> {
    table.iter().find(|s| s.fll == Some(name)).map(|s| s.op)
}

/// The operator FCL spells `name`, in any case.
pub(super) fn from_fcl<T: Copy>(table: &[Spelling<T>], name: &str) -> Option<T> {
    table.iter().find(|s| s.fcl.iter().any(|n| n.eq_ignore_ascii_case(name))).map(|s| s.op)
}

/// FLL's spelling of `op`.
pub(super) fn fll<T: PartialEq>(table: &[Spelling<T>], op: T) -> Option<&'static str> {
    table.iter().find(|s| s.op == op).and_then(|s| s.fll)
}

/// FCL's written spelling of `op`.
pub(super) fn fcl<T: PartialEq>(table: &[Spelling<T>], op: T) -> Option<&'static str> {
    table.iter().find(|s| s.op == op).and_then(|s| s.fcl.first().copied())
}

/// The operator FIS spells `name` (exactly).
pub(super) fn from_fis<T: Copy>(table: &[Spelling<T>], name: &str) -> Option<T> {
    table.iter().find(|s| s.fis == Some(name)).map(|s| s.op)
}

/// FIS's spelling of `op`.
pub(super) fn fis<T: PartialEq>(table: &[Spelling<T>], op: T) -> Option<&'static str> {
    table.iter().find(|s| s.op == op).and_then(|s| s.fis)
}

/// FIS names of the table, in order.
pub(super) fn fis_names<T>(table: &[Spelling<T>]) -> impl Iterator<Item = &'static str> + '_ {
    table.iter().filter_map(|s| s.fis)
}

/// FLL's names of the table, in order (for messages and suggestions).
pub(super) fn fll_names<T>(table: &[Spelling<T>]) -> impl Iterator<Item = &'static str> + '_ {
    table.iter().filter_map(|s| s.fll)
}

/// Every FCL name of the table, in order.
pub(super) fn fcl_names<T>(table: &[Spelling<T>]) -> impl Iterator<Item = &'static str> + '_ {
    table.iter().flat_map(|s| s.fcl.iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unique<'a>(names: impl Iterator<Item = &'a str>) -> bool {
        let names: Vec<&str> = names.collect();
        let set: std::collections::BTreeSet<String> = names.iter().map(|n| n.to_ascii_uppercase()).collect();
        set.len() == names.len()
    }

    #[test]
    fn every_operator_has_one_row_and_round_trips() {
        for t in TNorm::ALL {
            assert_eq!(TNORMS.iter().filter(|s| s.op == *t).count(), 1, "{}", t.keyword());
            assert_eq!(from_fll(TNORMS, fll(TNORMS, *t).unwrap()), Some(*t));
            assert_eq!(from_fcl(TNORMS, fcl(TNORMS, *t).unwrap()), Some(*t));
            assert_eq!(from_fis(TNORMS, fis(TNORMS, *t).unwrap()), Some(*t));
        }
        for s in SNorm::ALL {
            assert_eq!(SNORMS.iter().filter(|r| r.op == *s).count(), 1, "{}", s.keyword());
            assert_eq!(from_fll(SNORMS, fll(SNORMS, *s).unwrap()), Some(*s));
            assert_eq!(from_fcl(SNORMS, fcl(SNORMS, *s).unwrap()), Some(*s));
            assert_eq!(from_fis(SNORMS, fis(SNORMS, *s).unwrap()), Some(*s));
        }
        for d in DEFUZZIFIERS {
            assert_eq!(from_fcl(DEFUZZIFIERS, d.fcl[0]), Some(d.op));
            if let Some(n) = d.fll {
                assert_eq!(n, d.op.name());
            }
        }
        assert!(unique(fcl_names(TNORMS)) && unique(fcl_names(SNORMS)) && unique(fcl_names(DEFUZZIFIERS)));
        assert!(unique(fll_names(TNORMS)) && unique(fll_names(SNORMS)) && unique(fll_names(DEFUZZIFIERS)));
        assert!(unique(fis_names(TNORMS)) && unique(fis_names(SNORMS)));
    }
}
