//! Rules: duplicates, contradictions, rules that never fire, and the share of a ruleset's input
//! space where no rule fires.
//!
//! Antecedents are compared in a canonical form ([`canonical`]): `and`/`or` chains flattened and
//! their operands sorted, `not x is T` written `x is not T`, double negations dropped. Firing is
//! decided by [`logic`](super::logic): exactly where the operators allow it, else on a stated
//! sample.

use crate::check::model::{Antecedent, Consequent, Model, Rule, Target};
use crate::operators::Hedge;

use super::logic::{Formula, SAMPLES, Sampled, Space, Witness, fires, sample};
use super::universe::{num, pct};
use super::{AddLabel, Ctx, LintId, RulesetRef, list, rulesets};

/// The antecedent as a canonical string (equal strings: equal antecedents, for any operators).
pub(crate) fn canonical(a: &Antecedent, model: &Model) -> String {
    fn prop(
        model: &Model,
        var: crate::check::model::VarId,
        hedges: &[Hedge],
        term: crate::check::model::TermId,
    ) -> String {
        let mut hs: Vec<&str> = Vec::new();
        for h in hedges {
            if *h == Hedge::Not && hs.last() == Some(&"not") {
                hs.pop();
            } else {
                hs.push(h.keyword());
            }
        }
        let v = model.var(var);
        let hs: String = hs.iter().map(|h| format!("{h} ")).collect();
        format!("{} is {hs}{}", v.name, v.term(term).name)
    }
    fn chain<'a>(a: &'a Antecedent, and: bool, out: &mut Vec<&'a Antecedent>) {
        match a {
            Antecedent::And(x, y) if and => {
                chain(x, and, out);
                chain(y, and, out);
            }
            Antecedent::Or(x, y) if !and => {
                chain(x, and, out);
                chain(y, and, out);
            }
            other => out.push(other),
        }
    }
    match a {
        Antecedent::Is { var, hedges, term, .. } => prop(model, *var, hedges, *term),
        Antecedent::Not(x) => match &**x {
            Antecedent::Is { var, hedges, term, .. } => {
                let mut hs = vec![Hedge::Not];
                hs.extend(hedges.iter().copied());
                prop(model, *var, &hs, *term)
            }
            Antecedent::Not(y) => canonical(y, model),
            other => format!("not({})", canonical(other, model)),
        },
        Antecedent::And(..) | Antecedent::Or(..) => {
            let and = matches!(a, Antecedent::And(..));
            let mut parts = Vec::new();
            chain(a, and, &mut parts);
            let mut texts: Vec<String> = parts.iter().map(|p| canonical(p, model)).collect();
            texts.sort();
            format!("{}({})", if and { "and" } else { "or" }, texts.join(", "))
        }
    }
}

fn target_name(c: &Consequent, model: &Model) -> String {
    match c.target {
        Target::Output(v) => model.var(v).name.clone(),
        Target::Child(b) => model.behavior(b).name.clone(),
    }
}

/// The consequents as a sorted list of canonical strings.
pub(crate) fn consequents(r: &Rule, model: &Model) -> Vec<String> {
    let mut v: Vec<String> = r
        .consequents
        .iter()
        .map(|c| {
            let hs: String = c.hedges.iter().map(|h| format!("{} ", h.keyword())).collect();
            format!("{} is {hs}{}", target_name(c, model), model.var(c.var).term(c.term).name)
        })
        .collect();
    v.sort();
    v
}

pub(super) fn run(ctx: &mut Ctx<'_>) {
    let model = ctx.model;
    for rs in rulesets(model) {
        pairs(ctx, &rs);
        firing(ctx, &rs);
    }
}

/// Duplicate and contradictory rules of one ruleset.
fn pairs(ctx: &mut Ctx<'_>, rs: &RulesetRef<'_>) {
    let model = ctx.model;
    let rules = &rs.rules.rules;
    let keys: Vec<(String, Vec<String>)> =
        rules.iter().map(|r| (canonical(&r.antecedent, model), consequents(r, model))).collect();
    for (j, r) in rules.iter().enumerate() {
        let same: Vec<usize> = (0..j).filter(|i| keys[*i].0 == keys[j].0).collect();
        if let Some(&i) = same.iter().find(|i| keys[**i].1 == keys[j].1) {
            let weights = if rules[i].weight != r.weight {
                format!(" (with weight {} here and {} there)", num(r.weight), num(rules[i].weight))
            } else {
                String::new()
            };
            ctx.report(
                LintId::DuplicateRule,
                format!("this rule of {} repeats an earlier one{weights}", rs.describe(model)),
                r.span,
                "the same antecedent and consequents",
            )
            .add_label(rules[i].span, "first written here")
            .help = Some("delete one, or edit it into the rule it was meant to be".into());
            continue;
        }
        for &i in &same {
            let clash = r.consequents.iter().find_map(|c| {
                rules[i].consequents.iter().find(|d| d.target == c.target && d.term != c.term).map(|d| {
                    (
                        target_name(c, model),
                        model.var(d.var).term(d.term).name.clone(),
                        model.var(c.var).term(c.term).name.clone(),
                    )
                })
            });
            if let Some((target, there, here)) = clash {
                ctx.report(
                    LintId::ContradictoryRules,
                    format!(
                        "this rule gives `{target}` {here}, an earlier one with the same antecedent {there}"
                    ),
                    r.span,
                    format!("`{target}` is {here} here"),
                )
                .add_label(rules[i].span, format!("`{target}` is {there} here"))
                .help = Some(format!(
                    "both always fire together, so the output averages {there} and {here}: make the antecedents differ, or keep one term"
                ));
                break;
            }
        }
    }
}

/// "e.g. at x = 1, y = 2".
fn at(w: &Witness, model: &Model) -> String {
    let parts: Vec<String> = w.iter().map(|(v, x)| format!("{} = {}", model.var(*v).name, num(*x))).collect();
    if parts.is_empty() { String::new() } else { format!("e.g. at {}", parts.join(", ")) }
}

/// Rules that never fire, and the share of the input space where none does.
fn firing(ctx: &mut Ctx<'_>, rs: &RulesetRef<'_>) {
    let model = ctx.model;
    let (conj, disj) = rs.operators(model);
    let rules = &rs.rules.rules;
    let formulas: Vec<Option<Formula>> = rules.iter().map(|r| fires(r, conj, disj)).collect();
    let sampled = |rules: Vec<&Rule>| {
        sample(model, &Sampled { rules: rules.into_iter().map(|r| (r, conj, disj)).collect() })
    };
    let on_sample = format!(" (on {SAMPLES} sample points)");
    for (k, r) in rules.iter().enumerate() {
        if r.weight == 0.0 {
            ctx.report(
                LintId::RuleNeverFires,
                "this rule never fires: its weight is 0",
                r.span,
                "`with 0`",
            )
            .help = Some("give it a weight above 0, or delete it".into());
            continue;
        }
        let exact = formulas[k].as_ref().and_then(|f| {
            let space = Space::new(std::slice::from_ref(f), &ctx.parts)?;
            space.satisfiable(0).ok().map(|s| (s, space.method()))
        });
        let (message, label) = match exact {
            Some((Some((true, _)), _)) => continue,
            Some((Some((false, w)), method)) => (
                format!("this rule fires only at isolated points, {}{}", at(&w, model), method.note()),
                "its antecedent is 0 almost everywhere",
            ),
            Some((None, method)) => {
                (format!("this rule never fires{}", method.note()), "its antecedent is 0 for every input")
            }
            None => {
                let (silent, _) = sampled(vec![r]);
                if silent < 1.0 {
                    continue;
                }
                (format!("this rule never fires{on_sample}"), "its antecedent is 0 at every sample point")
            }
        };
        ctx.report(LintId::RuleNeverFires, message, r.span, label).help = Some(
            "its propositions cannot hold at once over the universes (terms that do not overlap?): correct the antecedent, or delete the rule"
                .into(),
        );
    }
    // The share where nothing fires.
    let exact = formulas.iter().cloned().collect::<Option<Vec<Formula>>>().and_then(|fs| {
        let space = Space::new(&fs, &ctx.parts)?;
        space.silent_share().ok().map(|(s, w)| (s, w, space.method()))
    });
    let (share, witness, how) = match exact {
        Some((s, w, m)) => (s, w, m.note()),
        None => {
            let (s, w) = sampled(rules.iter().collect());
            (s, w, on_sample.clone())
        }
    };
    if share <= 1e-12 {
        return;
    }
    let mut vars = Vec::new();
    rules.iter().for_each(|r| r.antecedent.reads(&mut vars));
    let mut names: Vec<String> = Vec::new();
    for v in vars {
        let n = format!("`{}`", model.var(v).name);
        if !names.contains(&n) {
            names.push(n);
        }
    }
    let space = if names.is_empty() {
        "its input space".to_string()
    } else {
        format!("the universes of {}", list(&names))
    };
    let effect = match rs.kind {
        super::Kind::Motor => "the behavior then emits nothing",
        super::Kind::Priority => "the priority is then 0",
        super::Kind::Level(_) => "every child then gets DOA 0 and nothing below runs",
    };
    let example =
        witness.map(|w| at(&w, model)).filter(|s| !s.is_empty()).map_or(String::new(), |s| format!(" ({s})"));
    ctx.report(
        LintId::IncompleteRules,
        format!("no rule of {} fires on {} of {space}{how}", rs.describe(model), pct(share)),
        rs.head(model),
        format!("silent on {}{example}", pct(share)),
    )
    .help = Some(format!("{effect}; write rules for that region, or allow the lint where silence is meant"));
}
