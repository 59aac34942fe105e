//! The catalogue of lints: every lint's name, code, group, default level and documentation.
//!
//! This is the single source of `docs/lints.md` ([`docs`] renders it; a test keeps the file
//! current). Nothing here analyses a model; the passes live in the sibling modules.

use crate::diagnostic::Code;
use crate::syntax::ast::LintLevel;

/// A lint, as a stable index into [`LINTS`]; its code, name and summary are in the one
/// catalogue of codes (`diagnostic::codes`).
pub use crate::diagnostic::LintId;

impl LintId {
    pub fn lint(self) -> &'static Lint {
        &LINTS[self as usize]
    }

    /// The diagnostic code, e.g. `W0101` `unused-variable`.
    pub fn code(self) -> Code {
        Code::Lint(self)
    }
}

/// Lint groups: each lint belongs to one; a group name in `--deny`/`#[allow(…)]` sets them all.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Group {
    Attributes,
    Unused,
    Coverage,
    Rules,
    Hierarchy,
    Abstraction,
}

impl Group {
    pub const ALL: &'static [Group] = &[
        Group::Attributes,
        Group::Unused,
        Group::Coverage,
        Group::Rules,
        Group::Hierarchy,
        Group::Abstraction,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Group::Attributes => "attributes",
            Group::Unused => "unused",
            Group::Coverage => "coverage",
            Group::Rules => "rules",
            Group::Hierarchy => "hierarchy",
            Group::Abstraction => "abstraction",
        }
    }

    fn title(self) -> &'static str {
        match self {
            Group::Attributes => "Attributes",
            Group::Unused => "Unused declarations",
            Group::Coverage => "Coverage of universes",
            Group::Rules => "Rules",
            Group::Hierarchy => "Hierarchies",
            Group::Abstraction => "Abstraction levels",
        }
    }
}

/// One lint and its documentation (ruff-style: what it finds and why that matters, an example,
/// the fix).
#[derive(Debug)]
pub struct Lint {
    pub id: LintId,
    pub group: Group,
    pub default: LintLevel,
    /// What it finds, why it matters and how it is computed.
    pub doc: &'static str,
    /// A `.fzb` excerpt that triggers it.
    pub example: &'static str,
    /// How to fix it.
    pub fix: &'static str,
}

impl Lint {
    /// Kebab-case, as written in attributes and on the command line.
    pub fn name(&self) -> &'static str {
        self.id.name()
    }

    /// Stable code, `W` + group digits + number.
    pub fn code(&self) -> &'static str {
        self.id.as_str()
    }

    /// One line.
    pub fn summary(&self) -> &'static str {
        self.id.summary()
    }
}

/// The pseudo-group of every lint.
pub(crate) const ALL_GROUP: &str = "all";
/// The pseudo-group of every lint whose level is `warn` at that point (`--deny warnings`).
pub(crate) const WARNINGS_GROUP: &str = "warnings";

use Group::*;
use LintLevel::{Allow, Warn};

/// Every lint, in [`LintId`] order.
pub static LINTS: &[Lint] = &[
    Lint {
        id: LintId::UnknownLint,
        group: Attributes,
        default: Warn,
        doc: "An attribute `#[allow(…)]`, `#[warn(…)]` or `#[deny(…)]` (or its `#![…]` file form) names a lint \
              or group that does not exist. The attribute then does nothing: the lint it meant to allow still \
              fires, the lint it meant to deny is not denied. It is usually a typo or a name from another tool.",
        example: "#![allow(unused-varible)]   // `unused-variable`",
        fix: "Correct the name (the message suggests the closest one) or delete the attribute.",
    },
    Lint {
        id: LintId::UnusedVariable,
        group: Unused,
        default: Warn,
        doc: "An `input` that no rule, sensor, `inputs` list or level `reads` names, or an `output` that no \
              `outputs` list, `doa`, `priority` ruleset or consequent names. A declared variable is part of the \
              controller's interface: whoever runs it must supply an unused input at every step, and expects \
              an unused output to be driven. Usually a rule was forgotten or the variable was renamed.",
        example: "input temperature in [0, 100] { COLD = left_shoulder(0, 50); HOT = right_shoulder(50, 100); }\n\
                  input humidity in [0, 1] { DRY = left_shoulder(0, 1); WET = right_shoulder(0, 1); }\n\
                  primitive heat { inputs temperature; outputs power; rules { if temperature is COLD then power is ON; } }",
        fix: "Write the rules that read (or assign) it, or delete it. A library file whose variables are read by \
              the files that use it says so once: `#![allow(unused)]`.",
    },
    Lint {
        id: LintId::UnusedSensor,
        group: Unused,
        default: Warn,
        doc: "A `sensor` that no rule, other sensor or level `reads` names. Sensors are computed at every \
              evaluation (seed §3.4, step 2) and document the state the hierarchy abstracts; one nothing reads is \
              wasted work and a misleading declaration, often the abstraction a level was meant to read.",
        example: "sensor goal_theta_abs = abs(goal_theta): abs_theta;   // no level reads it",
        fix: "Read it where it was meant to be read (e.g. a `large` level), or delete it.",
    },
    Lint {
        id: LintId::UnusedTerm,
        group: Unused,
        default: Warn,
        doc: "A term of a variable that no rule names, in an antecedent or a consequent; a term of a term set is \
              unused when no variable of the set names it. An input term no rule reads is a linguistic value \
              the controller never acts on — often the rule for that case is missing (no rule for `goal_theta \
              is BACK_LEFT`); an output term no rule assigns is a value the controller never produces.",
        example: "input temperature in [0, 100] {\n    COLD = left_shoulder(0, 50);\n    WARM = triangle(0, 50, 100);   // no rule reads WARM\n    HOT = right_shoulder(50, 100);\n}",
        fix: "Write the missing rule, or remove the term (keeping the others a partition of the universe).",
    },
    Lint {
        id: LintId::UnusedTermSet,
        group: Unused,
        default: Warn,
        doc: "A `terms` declaration that no variable or sensor takes its terms from (`input x: SET;`). It is \
              dead text that still has to be kept consistent, or the set a variable was meant to use.",
        example: "terms distance in [0, 1] { NEAR = left_shoulder(0, 1); FAR = right_shoulder(0, 1); }\n\
                  input range in [0, 1] { NEAR = left_shoulder(0, 1); FAR = right_shoulder(0, 1); }   // meant `: distance`",
        fix: "Use it (`input range: distance;`) or delete it.",
    },
    Lint {
        id: LintId::UnusedBehavior,
        group: Unused,
        default: Warn,
        doc: "A behavior that is not a child of any composite, not the root of any hierarchy and not read \
              through `priority(B)`. It is never executed, so its rules are never exercised or tested.",
        example: "primitive wander { inputs goal_theta; outputs steer_yaw; rules { … } }   // in no `children`",
        fix: "Add it to the `children` of the composite that should weight it, or delete it. A library of \
              behaviors for other files says so once: `#![allow(unused)]`.",
    },
    Lint {
        id: LintId::UnreadInput,
        group: Unused,
        default: Warn,
        doc: "An entry of a primitive's `inputs` that neither its motor rules nor its priority ruleset read. The \
              declaration says what the behavior depends on (its task's local state, table 4.1), and the sensor \
              hierarchy and `foreign-state` trust it; declared but unread, it usually means the rules for it were \
              forgotten. A composite's level `reads` is not linted: it is the level's state space (seed §6.2, \
              table 6.1), which a ruleset at that level may use only in part.",
        example: "primitive goal_seek {\n    inputs goal_time, goal_theta;   // no rule reads goal_time\n    outputs steer_yaw;\n    rules { if goal_theta is LEFT then steer_yaw is LEFT; }\n}",
        fix: "Write the rules that read it, or remove it from the list.",
    },
    Lint {
        id: LintId::ChildWithoutDoa,
        group: Unused,
        default: Warn,
        doc: "A child listed in a composite's `children` that no rule of one of the composite's levels (with \
              rules) gives a DOA. A child given no DOA gets 0 (seed §3.2): whenever the composite runs at that \
              level, the child is off, whatever the state.",
        example: "composite ca_gs {\n    children collision_avoidance, goal_seek;\n    level full reads goal_time {\n        if goal_time is NOW then goal_seek is FULL;   // collision_avoidance: never\n    }\n}",
        fix: "Write rules that give the child a DOA at that level, or remove it from `children`.",
    },
    Lint {
        id: LintId::CoverageGap,
        group: Coverage,
        default: Warn,
        doc: "Points of an input's or sensor's universe (or of a term set's) where the membership of every term \
              is 0. There the variable is none of its linguistic values: every proposition on it is 0, no rule \
              reading it fires, and the controller has no opinion — at a single point (two triangles that meet at \
              the bottom) as much as on an interval. Computed exactly for piecewise shapes (triangle, trapezoid, \
              shoulders, ramp, rectangle, singleton, binary, points, s/z/pi shapes, cosine, arc, semi-ellipse): \
              the universe is split at every breakpoint of every term and each breakpoint and each open interval \
              between two is decided on its own. Smooth shapes with tails (gaussian, bell, sigmoids, spike, \
              concave, function) are sampled on 1025 evenly spaced points plus the breakpoints, and the message \
              says so.",
        example: "input temperature in [0, 100] {\n    COLD = triangle(0, 0, 40);\n    HOT = triangle(60, 100, 100);   // nothing on [40, 60]\n}",
        fix: "Widen or add terms so that every point has a non-zero membership (a strong partition, where the \
              memberships sum to 1 everywhere, as std::terms uses, is the usual choice).",
    },
    Lint {
        id: LintId::TermNeverFull,
        group: Coverage,
        default: Warn,
        doc: "A term whose membership function stays below 1 (by more than 0.001) on the whole universe of its \
              variable — its `height` aside, since a height below 1 is written on purpose. A term clipped by the \
              universe (a triangle peaking outside it, a gaussian centred beyond a bound) is never fully true: \
              rules on it fire at most partially, and as an output term its centroid is pulled inward. Computed \
              exactly for piecewise shapes and for shapes whose peak is known (gaussian, bell, spike, cosine, …); \
              sampled as for `coverage-gap` otherwise.",
        example: "input distance in [0, 10] {\n    NEAR = left_shoulder(0, 5);\n    FAR = triangle(5, 12, 20);   // peaks at 12, outside [0, 10]\n}",
        fix: "Move the peak inside the universe, or widen the universe.",
    },
    Lint {
        id: LintId::FunctionMayBeNan,
        group: Coverage,
        default: Warn,
        doc: "A `function(…)` term whose expression applies a partial operation to an operand that depends on \
              `x`: a division or remainder by it, a power of it, `sqrt`, `log`, `log10`, `asin`, `acos` or `tan` \
              of it, `scale` with bounds in it. The checker evaluates every function term at the bounds of its \
              universe, at 1025 evenly spaced points and at the sample points of the default output grids, and a \
              term that is NaN or infinite at one of them is error `E0203`; between those points such an \
              operation may still give NaN or ±∞, which the engine reads as membership 0 (the term silently \
              drops out there).",
        example: "input x in [0, 1] {\n    SHARP = function(1 / (x - 0.3001));   // infinite at x = 0.3001\n}",
        fix: "Guard the operand so the function is finite on the whole universe (`sqrt(abs(x))`, `max(x, 1e-9)`, \
              `clamp(…)`), or narrow the universe to where it is defined.",
    },
    Lint {
        id: LintId::DuplicateRule,
        group: Rules,
        default: Warn,
        doc: "Two rules of one ruleset with the same antecedent and the same consequents. Antecedents are compared \
              up to the order of `and`/`or` operands and `not x is T` = `x is not T`; weights are not compared. \
              The copy adds nothing under `max` aggregation (the default) and doubles the rule under a summing \
              one; either way it is a copy-paste slip, often of a rule that was meant to be edited.",
        example: "if goal_theta is LEFT then steer_yaw is LEFT;\nif goal_theta is LEFT then steer_yaw is LEFT;",
        fix: "Delete one, or edit it into the rule it was meant to be.",
    },
    Lint {
        id: LintId::ContradictoryRules,
        group: Rules,
        default: Warn,
        doc: "Two rules of one ruleset with the same antecedent (compared as for `duplicate-rule`) that give the \
              same output or child different terms. Whenever one fires the other fires as much: the output set \
              has both terms and the defuzzifier averages them — LEFT and RIGHT become CENTER, which neither rule \
              meant.",
        example: "if goal_theta is LEFT then steer_yaw is LEFT;\nif goal_theta is LEFT then steer_yaw is RIGHT;",
        fix: "Make the antecedents say which situation each rule is for, or keep the one term you mean.",
    },
    Lint {
        id: LintId::RuleNeverFires,
        group: Rules,
        default: Warn,
        doc: "A rule that emits nothing for any input: its antecedent is unsatisfiable over the universes (`x is \
              LOW and x is HIGH` where LOW and HIGH do not overlap), its weight is 0, or it holds only on isolated \
              points. Decided exactly: every proposition reduces to `membership > 0` or `membership < 1` (hedges \
              keep them, `not` swaps them, `any` is true), which is exact for the conjunctions `min`, `product`, \
              `einstein_product`, `hamacher_product` and every disjunction (under `not`: `max`, `algebraic_sum`, \
              `einstein_sum`, `hamacher_sum`); each variable's universe is split at its terms' breakpoints and \
              every combination of regions is tried. With other operators the rule is evaluated on 65536 points \
              of the R2 low-discrepancy sequence over the universes instead, and the message says so.",
        example: "if temperature is COLD and temperature is HOT then power is HIGH;   // COLD and HOT never overlap",
        fix: "Correct the antecedent (usually `or` was meant, or another variable), or delete the rule.",
    },
    Lint {
        id: LintId::IncompleteRules,
        group: Rules,
        default: Warn,
        doc: "Reports, as a number, the share of a ruleset's input space on which no rule fires, when it is above \
              0. The space is the box of the universes of the variables its rules read, each taken as independent \
              and uniform (a sensor's real range may be smaller). Where no rule fires a composite gives every \
              child DOA 0 and nothing below it runs, a priority is 0, and a primitive emits nothing — by design \
              for a behavior with no opinion when its task is idle, otherwise a hole in the rule base. Computed \
              exactly by measure (the regions of `rule-never-fires`, their lengths multiplied), or, with \
              operators that are not exact or more than 1000000 combinations of regions, estimated on 65536 \
              points of the R2 low-discrepancy sequence; the message says which, and gives one input where \
              nothing fires.",
        example: "primitive heat {\n    inputs temperature;\n    outputs power;\n    rules { if temperature is COLD then power is HIGH; }   // nothing when warm\n}",
        fix: "Write rules for the uncovered region (the message names a point in it), or, where silence is the \
              intended answer, allow the lint on the item and say why.",
    },
    Lint {
        id: LintId::UnreachableThreshold,
        group: Hierarchy,
        default: Warn,
        doc: "A behavior of a hierarchy whose threshold (its own or the hierarchy's) is above the largest DOA it \
              can ever be given, so it never runs (seed §3.4 skips a behavior below its threshold). The bound is \
              proved, not sampled: a parent's DOA set for the child lies inside the support of the DOA terms its \
              running level assigns the child, so every defuzzifier returns at most the top of that support; under \
              `extended` modulation α′ = α·S with S at most the parents' own bound (eq. 3.25, 3.26), so bounds \
              multiply down the hierarchy. The lint never fires wrongly; it can miss a threshold that is \
              unreachable for subtler reasons.",
        example: "composite top { children heat; level full reads temperature { if temperature is COLD then heat is MEDIUM; } }\n\
                  hierarchy heating { root top; threshold 0.9; }   // MEDIUM ends at 0.75",
        fix: "Lower the threshold, or let a parent give the behavior a higher DOA term.",
    },
    Lint {
        id: LintId::DoaOutsideUnit,
        group: Hierarchy,
        default: Warn,
        doc: "A variable used as a composite's `doa` with a term that is non-zero at points of its universe \
              outside [0, 1]. Such a DOA can defuzzify above 1 or below 0: it then amplifies or inverts the \
              child's output sets (eq. 3.21) and its children's DOAs (eq. 3.26); the seed's DOAs are degrees in \
              [0, 1] (fig. E.1). Computed exactly as for `coverage-gap`.",
        example: "output doa in [0, 2] { LOW = triangle(0, 0.5, 1); HIGH = triangle(1, 1.5, 2); }",
        fix: "Use a DOA variable on [0, 1] (std::terms's `doa`).",
    },
    Lint {
        id: LintId::OriginalModulation,
        group: Hierarchy,
        default: Warn,
        doc: "A hierarchy with `modulation original` in which a behavior has a parent other than the root: a \
              composite below the root, or a child of several composites. Under Tunstel's original modulation a \
              parent's DOA scales only the memberships of its child's DOA sets, not the defuzzified DOA, so a \
              composite's own DOA does not reach its children: the children of a LOW-weighted composite run as \
              if it were FULL (seed §3.3, figs. 3.11a, 3.12a; §7.4.2 measures the harm). With composites only at \
              the root the two modes coincide.",
        example: "hierarchy flocking_ca {\n    root flocking_ca;   // flocking_ca → flocking → alignment, …\n    modulation original;\n}",
        fix: "Use `modulation extended` (the default). To reproduce the seed's comparison (fig. 7.11), allow the \
              lint on the hierarchy and say so.",
    },
    Lint {
        id: LintId::MembershipAboveOne,
        group: Hierarchy,
        default: Allow,
        doc: "A motor output of a hierarchy emitted by several primitives whose DOA bounds (as for \
              `unreachable-threshold`) times their terms' peaks add up to more than 1. Across primitives the \
              output sets are added (eq. 3.21), so the summed set can leave the membership range [0, 1]; the crisp \
              output cannot leave its universe (every defuzzifier returns a point of it, and the engine clamps). \
              Under center of sums that is the design — overlaps count more than once — so the lint is allowed by \
              default; warn on it for a controller exported to a tool that assumes memberships in [0, 1].",
        example: "#![warn(membership-above-one)]\nhierarchy ca_gs { root ca_gs; }   // both primitives emit steer_yaw at DOA up to 1",
        fix: "Nothing to fix under center of sums. Otherwise lower the children's DOA terms so the bounds add up \
              to at most 1.",
    },
    Lint {
        id: LintId::ForeignState,
        group: Abstraction,
        default: Warn,
        doc: "A composite's level `reads` (or its priority ruleset) names state that belongs to no behavior below \
              it: an input none of its descendant primitives declares, a sensor computed only from such state, or \
              the priority of a behavior outside its subtree. The sensor hierarchy mirrors the behavior hierarchy \
              so that each behavior gets only the state of its own task (seed §3.4, §6.2); a composite keyed on \
              another task's state weights its children on something they do not respond to — usually a level \
              copied from another composite, or a child missing from `children`.",
        example: "composite ca_gs {\n    children collision_avoidance, goal_seek;\n    level small reads ca_priority, ra_priority { … }   // runaway is not below ca_gs\n}",
        fix: "Read the state of the composite's own children, or add the missing child.",
    },
    Lint {
        id: LintId::IdenticalLevel,
        group: Abstraction,
        default: Warn,
        doc: "Two levels of one composite that read the same state (as sets) and have the same rules (up to their \
              order, compared as for `duplicate-rule`, weights included), or both no rules. Levels are the \
              abstraction levels a hierarchy or a learner chooses between (seed §6.2); two identical ones make the \
              choice meaningless and are often a copy that was never edited.",
        example: "level large reads goal_time, goal_theta_abs { … }\nlevel medium reads goal_time, goal_theta_abs { … }   // the same rules",
        fix: "Edit the copy into the level it was meant to be, or delete it. Where the two are the same by \
              definition (in 2-D the seed's Medium level is Large, §6.2) allow the lint on the composite and say so.",
    },
];

/// The lint named `name`, or whose code is `name` (`W0101`, in any case).
pub fn find(name: &str) -> Option<&'static Lint> {
    LINTS.iter().find(|l| l.name() == name || l.code().eq_ignore_ascii_case(name))
}

/// Every name an attribute or `--deny` accepts: lints, groups, `all`, `warnings`.
pub(crate) fn all_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = LINTS.iter().map(|l| l.name()).collect();
    names.extend(Group::ALL.iter().map(|g| g.name()));
    names.extend([ALL_GROUP, WARNINGS_GROUP]);
    names
}

/// `docs/lints.md`, generated from [`LINTS`].
pub fn docs() -> String {
    let mut out = String::new();
    out.push_str(
        "# Lints\n\n\
         <!-- Generated from src/lint/catalogue.rs by `FZB_UPDATE_DOCS=1 cargo test --test lint`; do not edit. -->\n\n\
         `fzb check` rejects what is invalid; `fzb lint FILE…` finds what is valid but almost certainly wrong. \
         It reports only on the files it is given (a directory: every `.fzb` file below it; a `use`d file is linted when it is given itself), with the \
         diagnostics of `fzb check` (`--format human|short|json`), and exits with 1 when a file has errors or a \
         denied lint fires.\n\n\
         **Levels.** Every lint is `allow` (silent), `warn` or `deny` (an error). The command line sets them for \
         every file (`--allow NAME`, `--warn NAME`, `--deny NAME`, applied in that order); attributes in a file \
         override it: `#![deny(NAME, …)]` before every item for the whole file, `#[allow(NAME, …)]` before an item \
         for that item (docs/language.md, \"Lint attributes\"); the innermost and, among equals, the last setting \
         wins. A NAME is a lint (its name or its code: `--deny W0101`), a group (the headings below: `unused`, `coverage`, `rules`, `hierarchy`, \
         `abstraction`, `attributes`), `all`, or `warnings` (every lint that would warn: `--deny warnings`). An \
         `allow` in a file should say why in a comment.\n\n\
         **Exactness.** Coverage and firing lints are computed exactly where the shapes and operators allow it \
         and otherwise on a stated sample; each lint says how below, and each message says which was used.\n\n",
    );
    out.push_str("| code | name | default | summary |\n| --- | --- | --- | --- |\n");
    for l in LINTS {
        out.push_str(&format!(
            "| `{}` | [`{}`](#{}) | {} | {} |\n",
            l.code(),
            l.name(),
            l.name(),
            l.default.keyword(),
            l.summary()
        ));
    }
    for g in Group::ALL {
        out.push_str(&format!("\n## {} (`{}`)\n", g.title(), g.name()));
        for l in LINTS.iter().filter(|l| l.group == *g) {
            out.push_str(&format!(
                "\n### `{}`\n\n`{}` · {} by default · tested by `tests/lint/{}_*.fzb`\n\n{}\n\n```fzb\n{}\n```\n\n**Fix:** {}\n",
                l.name(),
                l.code(),
                l.default.keyword(),
                l.code(),
                l.doc,
                l.example,
                l.fix
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalogue_is_consistent() {
        let mut codes = std::collections::BTreeSet::new();
        for (i, l) in LINTS.iter().enumerate() {
            assert_eq!(l.id as usize, i, "{} is out of order", l.name());
            assert!(codes.insert(l.code()), "code {} twice", l.code());
            assert!(l.code().starts_with('W') && l.code().len() == 5, "{}", l.code());
            let kebab =
                l.name().split('-').all(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_lowercase()));
            assert!(kebab, "{} is not kebab-case", l.name());
            assert!(Group::ALL.iter().all(|g| g.name() != l.name()));
            assert!(!l.doc.is_empty() && !l.example.is_empty() && !l.fix.is_empty());
        }
        let names = all_names();
        let unique: std::collections::BTreeSet<_> = names.iter().collect();
        assert_eq!(unique.len(), names.len(), "a name is used twice");
    }
}
