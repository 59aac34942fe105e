//! The typed abstract syntax tree of one `.fzb` file.
//!
//! Produced by [`crate::syntax::parse`]; consumed only by `check`. Every node owns its strings
//! and carries a [`Span`]; nothing borrows the source text. Nodes say what was written, not what
//! it means: names are unresolved and numbers are unevaluated expressions.

pub use crate::math::BinOp;
pub use crate::operators::Hedge;
use crate::source::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct File {
    pub items: Vec<Item>,
    /// Lint attributes, file-level (`#![…]`) first, then item attributes in source order.
    pub attributes: Vec<Attribute>,
}

/// The level a lint attribute sets (docs/lints.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LintLevel {
    Allow,
    Warn,
    Deny,
}

impl LintLevel {
    pub const ALL: &'static [LintLevel] = &[LintLevel::Allow, LintLevel::Warn, LintLevel::Deny];

    pub fn keyword(self) -> &'static str {
        match self {
            LintLevel::Allow => "allow",
            LintLevel::Warn => "warn",
            LintLevel::Deny => "deny",
        }
    }

    pub fn from_keyword(word: &str) -> Option<Self> {
        LintLevel::ALL.iter().copied().find(|l| l.keyword() == word)
    }
}

/// `#[allow(a, b)]` before an item, or `#![warn(c)]` at the top of a file. Names are not
/// resolved here: the lint stage knows the catalogue.
#[derive(Clone, Debug, PartialEq)]
pub struct Attribute {
    pub level: LintLevel,
    pub lints: Vec<Ident>,
    /// The attribute itself.
    pub span: Span,
    /// What it applies to: the whole file (`#![…]`) or the item after it (`#[…]`).
    pub scope: Span,
    /// `#![…]` (file-level) rather than `#[…]`.
    pub inner: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Use(Use),
    Terms(TermSetDecl),
    Variable(VariableDecl),
    Sensor(SensorDecl),
    Behavior(BehaviorDecl),
    Hierarchy(HierarchyDecl),
}

#[derive(Clone, Debug, PartialEq)]
pub enum UseTarget {
    /// `use std::terms;` — the path segments after `std`.
    Std(Vec<Ident>),
    /// `use "relative/file.fzb";`
    Path(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Use {
    pub target: UseTarget,
    /// The span of the target (module path or string).
    pub target_span: Span,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Universe {
    pub min: Expr,
    pub max: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ShapeArg {
    Expr(Expr),
    Point { x: Expr, y: Expr, span: Span },
}

impl ShapeArg {
    pub fn span(&self) -> Span {
        match self {
            ShapeArg::Expr(e) => e.span,
            ShapeArg::Point { span, .. } => *span,
        }
    }
}

/// `NAME = shape(args) [height H];`
#[derive(Clone, Debug, PartialEq)]
pub struct TermDecl {
    pub name: Ident,
    pub shape: Ident,
    pub args: Vec<ShapeArg>,
    /// Span of the argument list, parentheses included.
    pub args_span: Span,
    pub height: Option<Expr>,
    pub span: Span,
}

/// A universe and its terms, written inline.
#[derive(Clone, Debug, PartialEq)]
pub struct TermsBody {
    pub universe: Universe,
    pub terms: Vec<TermDecl>,
    /// A term could not be parsed (already reported): an empty list is no news then.
    pub recovered: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub enum TermSource {
    /// `: termset;`
    Ref(Ident),
    Inline(TermsBody),
}

/// `terms NAME in [a, b] { … }`
#[derive(Clone, Debug, PartialEq)]
pub struct TermSetDecl {
    pub name: Ident,
    pub body: TermsBody,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Input,
    Output,
}

/// `input NAME …` / `output NAME …`
#[derive(Clone, Debug, PartialEq)]
pub struct VariableDecl {
    pub role: Role,
    pub name: Ident,
    pub source: TermSource,
    pub span: Span,
}

/// `sensor NAME = EXPR …`
#[derive(Clone, Debug, PartialEq)]
pub struct SensorDecl {
    pub name: Ident,
    pub expr: Expr,
    pub source: TermSource,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// Could not be read; already reported, so later passes stay silent.
    Invalid,
    Number(f64),
    Name(String),
    Call(Ident, Vec<Expr>),
    Neg(Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

/// `VAR is [hedge…] TERM`, in an antecedent or a consequent.
#[derive(Clone, Debug, PartialEq)]
pub struct Proposition {
    pub var: Ident,
    pub hedges: Vec<Hedge>,
    pub term: Ident,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Antecedent {
    Is(Proposition),
    Not(Box<Antecedent>, Span),
    And(Box<Antecedent>, Box<Antecedent>),
    Or(Box<Antecedent>, Box<Antecedent>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub antecedent: Antecedent,
    pub consequents: Vec<Proposition>,
    pub weight: Option<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Ruleset {
    pub operators: Option<Operators>,
    pub rules: Vec<Rule>,
    pub span: Span,
}

/// `NAME = VALUE;` inside `operators { … }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Operators {
    pub settings: Vec<Setting>,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BehaviorKind {
    Primitive,
    Composite,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LevelDecl {
    pub name: Ident,
    pub reads: Vec<Ident>,
    pub rules: Option<Ruleset>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Member {
    Inputs(Vec<Ident>, Span),
    Outputs(Vec<Ident>, Span),
    Children(Vec<Ident>, Span),
    Doa(Ident, Span),
    Threshold(Expr, Span),
    Operators(Operators),
    Rules(Ruleset, Span),
    Priority(Option<Ident>, Ruleset, Span),
    Level(LevelDecl),
}

#[derive(Clone, Debug, PartialEq)]
pub struct BehaviorDecl {
    pub kind: BehaviorKind,
    pub name: Ident,
    pub members: Vec<Member>,
    /// A member could not be parsed (already reported).
    pub recovered: bool,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum HierarchyMember {
    Root(Ident, Span),
    Modulation(Ident, Span),
    Threshold(Expr, Span),
    /// `level NAME;` (the default level) or `level COMPOSITE = NAME;` (an override).
    Level {
        composite: Option<Ident>,
        level: Ident,
        span: Span,
    },
    Operators(Operators),
}

#[derive(Clone, Debug, PartialEq)]
pub struct HierarchyDecl {
    pub name: Ident,
    pub members: Vec<HierarchyMember>,
    /// A member could not be parsed (already reported).
    pub recovered: bool,
    pub span: Span,
}
