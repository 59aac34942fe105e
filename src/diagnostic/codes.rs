//! The one catalogue of diagnostic codes: the checker's `E…`, the linter's `W…`, interop's `I…`
//! and the BNF reader's `G…`, each with its stable string, a kebab-case name and a one-line
//! summary.
//!
//! [`Code`] is the one type every [`super::Diagnostic`] carries: an enum over the four families,
//! all defined by the one [`codes!`] invocation below. Each family's own behaviour lives with its
//! stage (the lints' documentation and levels in `lint::catalogue`, BNF severities in
//! `bnf::codes`, interop constructors in `interop::codes`); the generated tables
//! (`docs/language.md`'s error table, `docs/lints.md`, `docs/interop.md`, `docs/bnf.md`) are kept
//! current by tests.

/// Defines each family's enum (with `ALL`, `as_str`, `name`, `summary`) and [`Code`] over them.
macro_rules! codes {
    ($(
        $(#[$doc:meta])*
        $family:ident($ty:ident) {
            $($variant:ident = $code:literal : $name:literal : $summary:literal,)*
        }
    )*) => {
        $(
            $(#[$doc])*
            #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
            pub enum $ty { $($variant,)* }

            impl $ty {
                /// Every code of the family, in catalogue order.
                pub const ALL: &'static [$ty] = &[$($ty::$variant,)*];

                /// The code as written in messages and docs, e.g. `E0101`.
                pub fn as_str(self) -> &'static str {
                    match self { $($ty::$variant => $code,)* }
                }

                /// A short kebab-case name, e.g. `unknown-variable`.
                pub fn name(self) -> &'static str {
                    match self { $($ty::$variant => $name,)* }
                }

                /// One line saying what the code means.
                pub fn summary(self) -> &'static str {
                    match self { $($ty::$variant => $summary,)* }
                }
            }

            impl From<$ty> for Code {
                fn from(c: $ty) -> Code {
                    Code::$family(c)
                }
            }
        )*

        /// The stable code of a diagnostic, of one of the families.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Code {
            $($family($ty),)*
        }

        impl Code {
            /// The code as written in messages and docs, e.g. `E0101`, `W0101`.
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$family(c) => c.as_str(),)* }
            }

            /// Its kebab-case name, e.g. `unused-variable`.
            pub fn name(self) -> &'static str {
                match self { $(Code::$family(c) => c.name(),)* }
            }

            /// One line saying what the code means.
            pub fn summary(self) -> &'static str {
                match self { $(Code::$family(c) => c.summary(),)* }
            }

            /// Every code of every family, family by family in catalogue order.
            pub fn all() -> impl Iterator<Item = Code> {
                std::iter::empty()$(.chain($ty::ALL.iter().map(|c| Code::$family(*c))))*
            }
        }
    };
}

/// Codes order as their strings do (`E…` < `G…` < `I…` < `W…`, then by number): diagnostics
/// at one position are sorted by code.
impl Ord for Code {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.as_str().cmp(other.as_str())
    }
}

impl PartialOrd for Code {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

codes! {
    /// An error of loading, parsing or checking `.fzb` files (`docs/language.md`'s error table).
    Check(CheckCode) {
        Syntax = "E0001": "syntax": "syntax error",
        NotText = "E0002": "not-text": "file is not valid UTF-8 text",
        TooDeep = "E0003": "too-deep": "expression nested too deeply",
        UnknownVariable = "E0101": "unknown-variable": "unknown variable, sensor or term set",
        UnknownTerm = "E0102": "unknown-term": "unknown term",
        UnknownBehavior = "E0103": "unknown-behavior": "unknown behavior",
        UnknownModule = "E0104": "unknown-module": "unknown module or unreadable file in `use`",
        WrongKind = "E0105": "wrong-kind":
            "name is of the wrong kind here (e.g. a behavior where a variable is expected)",
        Duplicate = "E0106": "duplicate": "duplicate name",
        NoPriority = "E0107": "no-priority": "`priority(B)` of a behavior without a priority ruleset",
        BadUniverse = "E0201": "bad-universe": "invalid universe (empty, reversed) or variable without terms",
        BadShape = "E0202": "bad-shape": "unknown membership function or wrong number of parameters",
        BadParameter = "E0203": "bad-parameter":
            "invalid membership parameters or constant (order, sign, non-finite value, unknown function)",
        OutOfRange = "E0204": "out-of-range": "height, weight or threshold outside its range",
        OutputInAntecedent = "E0301": "output-in-antecedent": "output variable read in an antecedent",
        InputInConsequent = "E0302": "input-in-consequent": "input or sensor assigned in a consequent",
        WrongConsequent = "E0303": "wrong-consequent":
            "motor output in a composite, or DOA consequent in a primitive",
        NotAChild = "E0304": "not-a-child": "DOA consequent names a behavior that is not a child",
        UndeclaredInput = "E0305": "undeclared-input": "antecedent reads state the behavior does not declare",
        UndeclaredOutput = "E0306": "undeclared-output":
            "consequent assigns an output the behavior does not declare",
        OutsideLevel = "E0307": "outside-level": "level rule reads state outside the level",
        HierarchyCycle = "E0401": "hierarchy-cycle": "cycle in the behavior hierarchy",
        SensorCycle = "E0402": "sensor-cycle": "cycle in the sensor hierarchy",
        MissingLevel = "E0403": "missing-level": "composite in a hierarchy lacks the level it runs at",
        EmptyLevel = "E0404": "empty-level": "the level a composite runs at has no rules",
        BadOperator = "E0501": "bad-operator": "unknown operator, setting or value",
        DuplicateSetting = "E0502": "duplicate-setting": "setting or member given twice",
        MissingMember = "E0503": "missing-member":
            "required member missing (`root`, `inputs`, `rules`, `children`, a level, …)",
        MisplacedMember = "E0504": "misplaced-member": "member not allowed in this kind of behavior",
        ConflictingOutput = "E0505": "conflicting-output":
            "rulesets sharing an output (or a child's parents) disagree on its defuzzifier, resolution or DOA variable",
        PlanTooLarge = "E0506": "plan-too-large":
            "a hierarchy's output terms × resolution exceed the 4,000,000 samples a plan may hold",
    }

    /// A lint of `fzb lint`; its group, default level and documentation are its row in
    /// `lint::catalogue::LINTS` (`docs/lints.md`).
    Lint(LintId) {
        UnknownLint = "W0001": "unknown-lint": "an attribute names no lint or lint group",
        UnusedVariable = "W0101": "unused-variable": "an input nothing reads, or an output nothing produces",
        UnusedSensor = "W0102": "unused-sensor": "a sensor nothing reads",
        UnusedTerm = "W0103": "unused-term": "a term no rule names",
        UnusedTermSet = "W0104": "unused-term-set": "a term set no variable uses",
        UnusedBehavior = "W0105": "unused-behavior": "a behavior no composite, hierarchy or sensor refers to",
        UnreadInput = "W0106": "unread-input": "a primitive declares an input its rules never read",
        ChildWithoutDoa = "W0107": "child-without-doa":
            "a child that a level of its composite never gives a DOA",
        CoverageGap = "W0201": "coverage-gap": "points of a state universe where every term is 0",
        TermNeverFull = "W0202": "term-never-full": "a term whose membership never reaches 1 in its universe",
        FunctionMayBeNan = "W0203": "function-may-be-nan":
            "a function term that may be NaN or infinite somewhere in its universe",
        DuplicateRule = "W0301": "duplicate-rule": "two rules of one ruleset say the same thing",
        ContradictoryRules = "W0302": "contradictory-rules":
            "two rules with the same antecedent give one output different terms",
        RuleNeverFires = "W0303": "rule-never-fires": "a rule whose activation is 0 for every input",
        IncompleteRules = "W0304": "incomplete-rules":
            "the share of a ruleset's input space on which no rule fires",
        UnreachableThreshold = "W0401": "unreachable-threshold":
            "a behavior whose threshold is above any DOA it can be given",
        DoaOutsideUnit = "W0402": "doa-outside-unit":
            "a DOA variable with a term that is non-zero outside [0, 1]",
        OriginalModulation = "W0403": "original-modulation":
            "`modulation original` where a parent's DOA does not reach its children",
        MembershipAboveOne = "W0404": "membership-above-one":
            "a motor output whose sum across primitives can rise above membership 1",
        ForeignState = "W0501": "foreign-state": "a composite reads state of no behavior it coordinates",
        IdenticalLevel = "W0502": "identical-level":
            "two levels of a composite read the same state with the same rules",
    }

    /// A problem of an FLL, FCL or FLD file or of a conversion between formats
    /// (`docs/interop.md`).
    Interop(InteropCode) {
        Syntax = "I0001": "syntax": "syntax error in an FLL, FCL or FLD file",
        NotText = "I0002": "not-text": "file is not UTF-8 text",
        TooDeep = "I0003": "too-deep": "rule nested too deeply",
        UnknownVariable = "I0101": "unknown-variable": "unknown variable",
        UnknownTerm = "I0102": "unknown-term": "unknown term",
        Duplicate = "I0103": "duplicate": "name declared twice",
        BadRange = "I0201": "bad-range": "invalid range or universe",
        BadTerm = "I0202": "bad-term": "unknown term type or wrong number of parameters",
        BadParameter = "I0203": "bad-parameter": "invalid number, parameter or expression",
        BadOperator = "I0301": "bad-operator": "unknown operator, defuzzifier, activation method or setting",
        MissingOperator = "I0302": "missing-operator":
            "a rule or output needs an operator the engine does not give",
        RepeatedSetting = "I0303": "repeated-setting": "setting given twice (the last one wins)",
        TakagiSugeno = "I0401": "takagi-sugeno": "a Takagi-Sugeno or Tsukamoto output that cannot be read as written, or is left out",
        Unsupported = "I0402": "unsupported": "feature not supported by fzb's importer",
        Inexpressible = "I0501": "inexpressible": "the target format cannot express this",
        Approximate = "I0502": "approximate": "the target format expresses this only approximately",
    }

    /// A problem of a BNF grammar file; the class (`G00xx`–`G03xx`) decides its severity
    /// (`bnf::codes`, `docs/bnf.md`).
    Bnf(BnfCode) {
        NotText = "G0001": "not-text": "file is not valid UTF-8 text",
        TooLarge = "G0002": "too-large": "grammar too large to parse",
        NoRules = "G0101": "no-rules": "no rule in the file",
        Undefined = "G0102": "undefined-nonterminal": "non-terminal used but never defined",
        Duplicate = "G0103": "duplicate-rule": "two rules with the same name",
        NoAlternatives = "G0104": "no-alternatives": "rule without any alternative",
        BadEscape = "G0105": "bad-escape": "escape in terminal text that cannot be decoded",
        BadRange = "G0106": "bad-range": "`GE_RANGE` without a usable count",
        BadWeight = "G0107": "bad-weight": "`@weight(N)` with N not an integer from 1 to 65535",
        UnclosedQuote = "G0201": "unclosed-quote":
            "quote not closed on its line (PonyGE2 drops it and splits the alternative)",
        EmptyAlternative = "G0202": "empty-alternative": "empty alternative (PonyGE2 drops it)",
        CommentSplit = "G0203": "comment-splits-alternative":
            "a comment ended the alternative and the next line starts another without `|`",
        Preamble = "G0204": "text-before-first-rule": "text before the first rule (PonyGE2 ignores it)",
        RangeTail = "G0205": "range-trailing-text": "text after `GE_RANGE:N` (PonyGE2 ignores it)",
        WeightAsText = "G0206": "weight-as-text":
            "`@weight(` that is not at the end of an alternative is read as text",
        HeaderInComment = "G0207": "header-in-comment":
            "a comment before the first rule holds a rule header (PonyGE2 reads it as a rule)",
        Unreachable = "G0301": "unused-rule": "rule not reachable from the start symbol",
        Unproductive = "G0302": "never-finishes": "rule that can never derive a finite string",
        BeyondCodons = "G0303": "beyond-codon-range":
            "more than 256 alternatives: the rest cannot be chosen with 8-bit codons",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_of_their_family() {
        let mut strings = std::collections::BTreeSet::new();
        let mut names = std::collections::BTreeSet::new();
        for c in Code::all() {
            assert!(strings.insert(c.as_str()), "{} twice", c.as_str());
            let letter = match c {
                Code::Check(_) => 'E',
                Code::Lint(_) => 'W',
                Code::Interop(_) => 'I',
                Code::Bnf(_) => 'G',
            };
            let s = c.as_str();
            assert!(
                s.starts_with(letter) && s.len() == 5 && s[1..].bytes().all(|b| b.is_ascii_digit()),
                "{s}"
            );
            let kebab =
                c.name().split('-').all(|w| !w.is_empty() && w.bytes().all(|b| b.is_ascii_lowercase()));
            assert!(kebab, "{} is not kebab-case", c.name());
            assert!(names.insert((letter, c.name())), "{} named twice in its family", c.name());
            assert!(!c.summary().is_empty());
        }
    }

    #[test]
    fn codes_sort_as_their_strings() {
        let mut all: Vec<Code> = Code::all().collect();
        all.reverse();
        all.sort();
        let strings: Vec<&str> = all.iter().map(|c| c.as_str()).collect();
        let mut sorted = strings.clone();
        sorted.sort();
        assert_eq!(strings, sorted);
    }
}
