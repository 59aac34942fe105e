//! The catalogue of interop diagnostics (`I…` codes) and how they become [`Diagnostic`]s.
//!
//! Problems of FLL, FCL and FLD files, and of conversions between formats, are reported as
//! ordinary diagnostics (rendered by `render`); their codes live here, not in
//! `diagnostic::Code::ALL`, which lists the `.fzb` checker's. docs/interop.md lists them all
//! (a test keeps the two in step).

use crate::diagnostic::{Code, Diagnostic, Label, Severity};
use crate::source::Span;

macro_rules! codes {
    ($($variant:ident = $code:literal : $name:literal : $summary:literal,)*) => {
        /// The stable code of an interop diagnostic.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum InteropCode { $($variant,)* }

        impl InteropCode {
            pub const ALL: &'static [InteropCode] = &[$(InteropCode::$variant,)*];

            /// As written in messages and docs, e.g. `I0401`.
            pub fn as_str(self) -> &'static str {
                match self { $(InteropCode::$variant => $code,)* }
            }

            /// A short kebab-case name, e.g. `takagi-sugeno`.
            pub fn name(self) -> &'static str {
                match self { $(InteropCode::$variant => $name,)* }
            }

            /// One line saying what the code means.
            pub fn summary(self) -> &'static str {
                match self { $(InteropCode::$variant => $summary,)* }
            }
        }
    };
}

codes! {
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
    MissingOperator = "I0302": "missing-operator": "a rule or output needs an operator the engine does not give",
    RepeatedSetting = "I0303": "repeated-setting": "setting given twice (the last one wins)",
    TakagiSugeno = "I0401": "takagi-sugeno": "Takagi-Sugeno terms and defuzzifiers are not supported",
    Unsupported = "I0402": "unsupported": "feature not supported by fzb's importer",
    Inexpressible = "I0501": "inexpressible": "the target format cannot express this",
    Approximate = "I0502": "approximate": "the target format expresses this only approximately",
}

impl InteropCode {
    /// The code a [`Diagnostic`] carries (interop codes are not in `Code::ALL`).
    pub fn code(self) -> Code {
        Code::Lint { code: self.as_str(), name: self.name() }
    }

    pub fn error(self, message: impl Into<String>, span: Span, label: impl Into<String>) -> Diagnostic {
        self.at(Severity::Error, message, span, label)
    }

    pub fn warning(self, message: impl Into<String>, span: Span, label: impl Into<String>) -> Diagnostic {
        self.at(Severity::Warning, message, span, label)
    }

    pub fn at(
        self,
        severity: Severity,
        message: impl Into<String>,
        span: Span,
        label: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic {
            code: self.code(),
            severity,
            message: message.into(),
            labels: vec![Label { span, message: label.into() }],
            help: None,
        }
    }
}
