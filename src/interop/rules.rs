//! Rules of FLL and FCL: `if A then C [with W]`, read into [`Rule`]s, and the checks that need
//! the whole engine (operators a rule needs, outputs that must aggregate).
//!
//! FLL: `x is [hedge…] term`, `and`/`or` (and binds tighter), parentheses, conclusions joined by
//! `and`, keywords in lower case. FCL (`fcl`): keywords in any case, `NOT` also before a
//! proposition or a parenthesised group, `x IS NOT t`, conclusions separated by `,` (fuzzylite's
//! FCL export writes `and`), an optional trailing `;`. Nesting deeper than 64 is an error.

use std::ops::Range;

use super::codes::InteropCode as C;
use super::ir::*;
use super::text::{did_you_mean, number};
use crate::diagnostic::Diagnostics;
use crate::operators::Hedge;
use crate::source::{FileId, Span};

const MAX_DEPTH: usize = 64;

pub(super) struct Context<'a> {
    pub file: FileId,
    pub engine: &'a Engine,
    /// Outputs left out (Takagi-Sugeno): conclusions on them are dropped, reading them is an error.
    pub dropped: &'a [String],
    pub fcl: bool,
}

pub(super) enum Parsed {
    Rule(Rule),
    /// Every conclusion was on a left-out output.
    Dropped,
}

/// Splits a rule into words and `(`, `)`, `,`, `;` (byte ranges absolute).
fn tokens(text: &str, base: usize) -> Vec<(&str, Range<usize>)> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for (i, c) in text.char_indices() {
        let single = matches!(c, '(' | ')' | ',' | ';');
        if c.is_whitespace() || single {
            if let Some(s) = start.take() {
                out.push((&text[s..i], base + s..base + i));
            }
            if single {
                out.push((&text[i..i + 1], base + i..base + i + 1));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push((&text[s..], base + s..base + text.len()));
    }
    out
}

struct P<'c, 't, 'd> {
    ctx: &'c Context<'c>,
    toks: Vec<(&'t str, Range<usize>)>,
    pos: usize,
    end: usize,
    depth: usize,
    diags: &'d mut Diagnostics,
}

/// `Err(())`: a diagnostic was pushed.
type R<T> = Result<T, ()>;

pub(super) fn parse_rule(
    text: &str,
    base: usize,
    ctx: &Context<'_>,
    diags: &mut Diagnostics,
) -> Option<Parsed> {
    let toks = tokens(text, base);
    let mut p = P { ctx, toks, pos: 0, end: base + text.len(), depth: 0, diags };
    p.rule().ok()
}

impl<'t> P<'_, 't, '_> {
    fn span(&self, r: Range<usize>) -> Span {
        Span::new(self.ctx.file, r)
    }

    fn is(&self, word: &str, keyword: &str) -> bool {
        if self.ctx.fcl { word.eq_ignore_ascii_case(keyword) } else { word == keyword }
    }

    fn peek(&self) -> Option<&'t str> {
        self.toks.get(self.pos).map(|t| t.0)
    }

    fn peek_is(&self, keyword: &str) -> bool {
        self.peek().is_some_and(|w| self.is(w, keyword))
    }

    fn here(&self) -> Range<usize> {
        self.toks.get(self.pos).map_or(self.end..self.end, |t| t.1.clone())
    }

    fn fail<T>(&mut self, code: C, message: impl Into<String>, at: Range<usize>, label: &str) -> R<T> {
        let d = code.error(message, self.span(at), label);
        self.diags.push(d);
        Err(())
    }

    fn expected<T>(&mut self, what: &str) -> R<T> {
        let found = match self.peek() {
            Some(w) => format!("`{w}`"),
            None => "the end of the rule".into(),
        };
        self.fail(
            C::Syntax,
            format!("expected {what}, found {found}"),
            self.here(),
            &format!("expected {what}"),
        )
    }

    fn keyword(&self, k: &str) -> String {
        if self.ctx.fcl { k.to_uppercase() } else { k.to_string() }
    }

    fn rule(&mut self) -> R<Parsed> {
        if !self.peek_is("if") {
            return self.expected(&format!("`{}`", self.keyword("if")));
        }
        self.pos += 1;
        let antecedent = self.or()?;
        if !self.peek_is("then") {
            return self.expected(&format!(
                "`{}`, `{}` or `{}`",
                self.keyword("and"),
                self.keyword("or"),
                self.keyword("then")
            ));
        }
        self.pos += 1;
        let mut consequents = Vec::new();
        let mut dropped_any = false;
        loop {
            match self.conclusion()? {
                Some(c) => consequents.push(c),
                None => dropped_any = true,
            }
            let sep = self.peek_is("and") || (self.ctx.fcl && self.peek() == Some(","));
            if !sep {
                break;
            }
            self.pos += 1;
        }
        let mut weight = 1.0;
        if self.peek_is("with") {
            self.pos += 1;
            let at = self.here();
            match self.peek().and_then(number) {
                Some(w) if w.is_finite() => {
                    weight = w;
                    self.pos += 1;
                }
                _ => {
                    return self.fail(C::BadParameter, "expected a finite weight after `with`", at, "weight");
                }
            }
        }
        if self.ctx.fcl && self.peek() == Some(";") {
            self.pos += 1;
        }
        if self.pos < self.toks.len() {
            let what = if self.ctx.fcl { "`,`, `WITH` or `;`" } else { "`and` or `with`" };
            return self.expected(what);
        }
        if consequents.is_empty() && dropped_any {
            return Ok(Parsed::Dropped);
        }
        Ok(Parsed::Rule(Rule { span: None, antecedent, consequents, weight }))
    }

    fn enter(&mut self) -> R<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.fail(
                C::TooDeep,
                "rule nested too deeply (more than 64 levels)",
                self.here(),
                "too deep",
            );
        }
        Ok(())
    }

    fn or(&mut self) -> R<Expr> {
        self.enter()?;
        let mut e = self.and()?;
        while self.peek_is("or") {
            self.pos += 1;
            let r = self.and()?;
            e = Expr::Or(Box::new(e), Box::new(r));
        }
        self.depth -= 1;
        Ok(e)
    }

    fn and(&mut self) -> R<Expr> {
        let mut e = self.atom()?;
        while self.peek_is("and") {
            self.pos += 1;
            let r = self.atom()?;
            e = Expr::And(Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    fn atom(&mut self) -> R<Expr> {
        self.enter()?;
        let e = if self.peek() == Some("(") {
            self.pos += 1;
            let e = self.or()?;
            if self.peek() != Some(")") {
                return self.expected("`)`");
            }
            self.pos += 1;
            e
        } else if self.ctx.fcl && self.peek_is("not") {
            self.pos += 1;
            Expr::Not(Box::new(self.atom()?))
        } else {
            self.proposition()?
        };
        self.depth -= 1;
        Ok(e)
    }

    fn variable(&mut self, conclusion: bool) -> R<(Option<VarRef>, String, Range<usize>)> {
        let Some(name) = self.peek() else { return self.expected("a variable") };
        let at = self.here();
        if matches!(name, "(" | ")" | "," | ";") {
            return self.expected("a variable");
        }
        self.pos += 1;
        let e = self.ctx.engine;
        let found =
            e.inputs.iter().position(|v| v.name == name).map(|i| VarRef::Input(i as u32)).or_else(|| {
                e.outputs.iter().position(|o| o.var.name == name).map(|i| VarRef::Output(i as u32))
            });
        if found.is_none() && self.ctx.dropped.iter().any(|d| d == name) {
            if !conclusion {
                let message =
                    format!("`{name}` is a Takagi-Sugeno output that is left out; this rule cannot read it");
                return self.fail(C::TakagiSugeno, message, at, "left out");
            }
            return Ok((None, name.to_string(), at));
        }
        let Some(v) = found else {
            let names =
                e.inputs.iter().map(|v| v.name.as_str()).chain(e.outputs.iter().map(|o| o.var.name.as_str()));
            let mut d =
                C::UnknownVariable.error(format!("unknown variable `{name}`"), self.span(at), "not declared");
            d.help = did_you_mean(name, names);
            self.diags.push(d);
            return Err(());
        };
        if conclusion && matches!(v, VarRef::Input(_)) {
            return self.fail(
                C::UnknownVariable,
                format!("`{name}` is an input; a conclusion names an output"),
                at,
                "an input",
            );
        }
        Ok((Some(v), name.to_string(), at))
    }

    fn hedges(&mut self) -> Vec<Hedge> {
        let mut out = Vec::new();
        while let Some(w) = self.peek() {
            let word = if self.ctx.fcl { w.to_lowercase() } else { w.to_string() };
            match Hedge::from_keyword(&word) {
                Some(h) => {
                    out.push(h);
                    self.pos += 1;
                }
                None => break,
            }
        }
        out
    }

    fn term(&mut self, v: VarRef) -> R<(u32, Range<usize>)> {
        let var = self.ctx.engine.variable(v);
        let Some(name) = self.peek().filter(|w| !matches!(*w, "(" | ")" | "," | ";")) else {
            return self.expected(&format!("a term of `{}`", var.name));
        };
        let at = self.here();
        self.pos += 1;
        match var.terms.iter().position(|t| t.name == name) {
            Some(t) => Ok((t as u32, at)),
            None => {
                let mut d = C::UnknownTerm.error(
                    format!("`{}` has no term `{name}`", var.name),
                    self.span(at),
                    "unknown term",
                );
                d.help = did_you_mean(name, var.terms.iter().map(|t| t.name.as_str()))
                    .or_else(|| Some(format!("its terms are {}", names(var))));
                self.diags.push(d);
                Err(())
            }
        }
    }

    fn proposition(&mut self) -> R<Expr> {
        let (v, _, at) = self.variable(false)?;
        let Some(v) = v else { return Err(()) };
        if !self.peek_is("is") {
            return self.expected(&format!("`{}`", self.keyword("is")));
        }
        self.pos += 1;
        let hedges = self.hedges();
        // `x is any` needs no term (fuzzylite).
        let ends = self.peek().is_none_or(|w| {
            matches!(w, ")" | "," | ";") || self.is(w, "and") || self.is(w, "or") || self.is(w, "then")
        });
        let (term, end) = if hedges.last() == Some(&Hedge::Any) && ends {
            (None, at.end)
        } else {
            let (t, r) = self.term(v)?;
            (Some(t), r.end)
        };
        Ok(Expr::Is { var: v, hedges, term, span: Some(self.span(at.start..end)) })
    }

    /// `None`: a conclusion on a left-out output.
    fn conclusion(&mut self) -> R<Option<Conclusion>> {
        let (v, _, at) = self.variable(true)?;
        if !self.peek_is("is") {
            return self.expected(&format!("`{}`", self.keyword("is")));
        }
        self.pos += 1;
        let hedges = self.hedges();
        let Some(VarRef::Output(o)) = v else {
            // Left out: skip its term.
            if self.peek().is_some() {
                self.pos += 1;
            }
            return Ok(None);
        };
        let (term, r) = self.term(VarRef::Output(o))?;
        Ok(Some(Conclusion { output: o, hedges, term, span: Some(self.span(at.start..r.end)) }))
    }
}

fn names(v: &Variable) -> String {
    v.terms.iter().map(|t| format!("`{}`", t.name)).collect::<Vec<_>>().join(", ")
}

/// The operators a rule needs must exist in its block.
pub(super) fn check_operators(rule: &Rule, block: &RuleBlock, engine: &Engine, diags: &mut Diagnostics) {
    let Some(span) = rule.span else { return };
    let mut missing = |what: &str, setting: &str, example: &str| {
        let message = format!("this rule uses {what} but the rule block has no `{setting}`");
        let mut d = C::MissingOperator.error(message, span, format!("needs `{setting}`"));
        d.help = Some(format!("give the block one, e.g. `{setting}: {example}`"));
        diags.push(d);
    };
    if block.conjunction.is_none() && rule.antecedent.uses(true) {
        missing("`and`", "conjunction", "Minimum");
    }
    if block.disjunction.is_none() && rule.antecedent.uses(false) {
        missing("`or`", "disjunction", "Maximum");
    }
    let integrates =
        rule.consequents.iter().any(|c| engine.outputs[c.output as usize].defuzzifier.kind.integrates());
    if block.implication.is_none() && integrates {
        missing("a Mamdani output", "implication", "Minimum");
    }
}

/// Checks needing every block: an output concluded by a rule and integrated must aggregate.
pub(super) fn check_engine(engine: &Engine, diags: &mut Diagnostics) {
    for (i, o) in engine.outputs.iter().enumerate() {
        let concluded = engine
            .blocks
            .iter()
            .flat_map(|b| &b.rules)
            .flat_map(|r| &r.consequents)
            .any(|c| c.output as usize == i);
        if concluded && o.aggregation.is_none() && o.defuzzifier.kind.integrates() {
            if let Some(span) = o.var.span {
                let mut d = C::MissingOperator.error(
                    format!(
                        "output `{}` has no aggregation, so its activated terms cannot be combined",
                        o.var.name
                    ),
                    span,
                    "no aggregation",
                );
                d.help = Some("give it an aggregation, e.g. `aggregation: Maximum`".into());
                diags.push(d);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::tokens;

    #[test]
    fn tokens_split_brackets_and_commas() {
        let t: Vec<&str> = tokens("if (a is B) then c is D,e is F;", 0).into_iter().map(|t| t.0).collect();
        assert_eq!(t, ["if", "(", "a", "is", "B", ")", "then", "c", "is", "D", ",", "e", "is", "F", ";"]);
    }
}
