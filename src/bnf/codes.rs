//! The catalogue of BNF diagnostics (`G…` codes) and how they become [`Diagnostic`]s.
//!
//! Problems of grammar files are ordinary diagnostics, rendered by `crate::render`; their codes
//! live here, not in `diagnostic::Code::ALL` (which lists the `.fzb` checker's). Three classes:
//!
//! - `G00xx`, `G01xx`: errors in every mode — PonyGE2 fails on these too, or gives no usable
//!   grammar (undefined non-terminals, duplicate rules, bad escapes, bad `GE_RANGE`, weights);
//! - `G02xx`: what PonyGE2 accepts silently but is almost certainly a mistake (unclosed quotes,
//!   empty alternatives, comments that split an alternative). Warnings in the compatible mode
//!   (the default, which reproduces PonyGE2's parse), errors in the strict mode;
//! - `G03xx`: warnings about a well-formed grammar (unused rules, rules that never finish).
//!
//! `docs/bnf.md` lists them all; a test keeps the two in step.

use crate::diagnostic::{Code, Diagnostic, Label, Severity};
use crate::source::Span;

macro_rules! codes {
    ($($variant:ident = $code:literal : $name:literal : $summary:literal,)*) => {
        /// The stable code of a BNF diagnostic.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum BnfCode { $($variant,)* }

        impl BnfCode {
            pub const ALL: &'static [BnfCode] = &[$(BnfCode::$variant,)*];

            /// As written in messages and docs, e.g. `G0101`.
            pub fn as_str(self) -> &'static str {
                match self { $(BnfCode::$variant => $code,)* }
            }

            /// A short kebab-case name, e.g. `undefined-nonterminal`.
            pub fn name(self) -> &'static str {
                match self { $(BnfCode::$variant => $name,)* }
            }

            /// One line saying what the code means.
            pub fn summary(self) -> &'static str {
                match self { $(BnfCode::$variant => $summary,)* }
            }
        }
    };
}

codes! {
    NotText = "G0001": "not-text": "file is not valid UTF-8 text",
    TooLarge = "G0002": "too-large": "grammar too large to parse",
    NoRules = "G0101": "no-rules": "no rule in the file",
    Undefined = "G0102": "undefined-nonterminal": "non-terminal used but never defined",
    Duplicate = "G0103": "duplicate-rule": "two rules with the same name",
    NoAlternatives = "G0104": "no-alternatives": "rule without any alternative",
    BadEscape = "G0105": "bad-escape": "escape in terminal text that cannot be decoded",
    BadRange = "G0106": "bad-range": "`GE_RANGE` without a usable count",
    BadWeight = "G0107": "bad-weight": "`@weight(N)` with N not an integer from 1 to 65535",
    UnclosedQuote = "G0201": "unclosed-quote": "quote not closed on its line (PonyGE2 drops it and splits the alternative)",
    EmptyAlternative = "G0202": "empty-alternative": "empty alternative (PonyGE2 drops it)",
    CommentSplit = "G0203": "comment-splits-alternative": "a comment ended the alternative and the next line starts another without `|`",
    Preamble = "G0204": "text-before-first-rule": "text before the first rule (PonyGE2 ignores it)",
    RangeTail = "G0205": "range-trailing-text": "text after `GE_RANGE:N` (PonyGE2 ignores it)",
    WeightAsText = "G0206": "weight-as-text": "`@weight(` that is not at the end of an alternative is read as text",
    HeaderInComment = "G0207": "header-in-comment": "a comment before the first rule holds a rule header (PonyGE2 reads it as a rule)",
    Unreachable = "G0301": "unused-rule": "rule not reachable from the start symbol",
    Unproductive = "G0302": "never-finishes": "rule that can never derive a finite string",
    BeyondCodons = "G0303": "beyond-codon-range": "more than 256 alternatives: the rest cannot be chosen with 8-bit codons",
}

impl BnfCode {
    /// The code a [`Diagnostic`] carries (BNF codes are not in `Code::ALL`).
    pub fn code(self) -> Code {
        Code::Lint { code: self.as_str(), name: self.name() }
    }

    /// The code whose `as_str` is `code`, if it is a BNF code.
    pub fn of(code: Code) -> Option<BnfCode> {
        BnfCode::ALL.iter().copied().find(|c| c.as_str() == code.as_str())
    }

    /// Errors in every mode, PonyGE2's silent cases only in strict mode, the rest warnings.
    pub fn severity(self, strict: bool) -> Severity {
        match self.as_str().as_bytes()[2] {
            b'0' | b'1' => Severity::Error,
            b'2' if strict => Severity::Error,
            _ => Severity::Warning,
        }
    }

    /// A diagnostic of this code at `span`.
    pub fn at(
        self,
        strict: bool,
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic {
            code: self.code(),
            severity: self.severity(strict),
            message: message.into(),
            labels: vec![Label { span, message: label.into() }],
            help: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_classed() {
        let mut seen = std::collections::BTreeSet::new();
        for c in BnfCode::ALL {
            assert!(seen.insert(c.as_str()), "{} twice", c.as_str());
            assert!(c.as_str().starts_with('G') && c.as_str().len() == 5);
            assert_eq!(BnfCode::of(c.code()), Some(*c));
        }
        assert_eq!(BnfCode::Undefined.severity(false), Severity::Error);
        assert_eq!(BnfCode::UnclosedQuote.severity(false), Severity::Warning);
        assert_eq!(BnfCode::UnclosedQuote.severity(true), Severity::Error);
        assert_eq!(BnfCode::Unreachable.severity(true), Severity::Warning);
    }
}
