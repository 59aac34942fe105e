//! Rulesets and rules: what an antecedent may read and a consequent may assign.

use super::*;

impl Checker<'_> {
    /// Checks a ruleset; `None` if any rule failed.
    pub(super) fn ruleset(
        &mut self,
        rs: &ast::Ruleset,
        reads: &Reads<'_>,
        assigns: &Assigns<'_>,
    ) -> Option<Ruleset> {
        let operators = rs.operators.as_ref().map(|o| self.operators(o)).unwrap_or_default();
        let mut rules = Vec::new();
        let mut ok = true;
        for r in &rs.rules {
            match self.rule(r, reads, assigns) {
                Some(rule) => rules.push(rule),
                None => ok = false,
            }
        }
        ok.then_some(Ruleset { rules, operators, span: rs.span })
    }

    pub(super) fn rule(&mut self, r: &ast::Rule, reads: &Reads<'_>, assigns: &Assigns<'_>) -> Option<Rule> {
        let antecedent = self.antecedent(&r.antecedent, reads);
        let consequents: Vec<Option<Consequent>> =
            r.consequents.iter().map(|c| self.consequent(c, assigns)).collect();
        let weight = match &r.weight {
            Some(w) => self.unit_constant(w, "rule weight"),
            None => Some(1.0),
        };
        Some(Rule {
            antecedent: antecedent?,
            consequents: consequents.into_iter().collect::<Option<_>>()?,
            weight: weight?,
            span: r.span,
        })
    }

    pub(super) fn antecedent(&mut self, a: &ast::Antecedent, reads: &Reads<'_>) -> Option<Antecedent> {
        Some(match a {
            ast::Antecedent::Is(p) => {
                let var = self.state_var(&p.var, None)?;
                if let Some(allowed) = reads.allowed {
                    if !allowed.contains(&var) {
                        let d = Diagnostic::error(
                            reads.code,
                            format!("`{}` is not among {}", p.var.name, reads.owner),
                            p.var.span,
                            "read here",
                        )
                        .with_help(reads.help);
                        self.diags.push(d);
                        return None;
                    }
                }
                let term = self.term_of(var, &p.term)?;
                let t = &self.model.var(var).terms[term.0 as usize];
                if matches!(t.shape, Shape::Constant { .. }) {
                    let d = Diagnostic::error(
                        CheckCode::BadShape,
                        format!("`{}` is a constant (Takagi-Sugeno) term, not a membership function", t.name),
                        p.term.span,
                        "read in a condition",
                    )
                    .with_label(t.span, "declared here")
                    .with_help("constant terms are the values of `weighted_average` outputs; conditions read membership functions");
                    self.diags.push(d);
                    return None;
                }
                Antecedent::Is { var, hedges: p.hedges.clone(), term, span: p.span }
            }
            ast::Antecedent::Not(inner, _) => Antecedent::Not(Box::new(self.antecedent(inner, reads)?)),
            ast::Antecedent::And(x, y) => {
                let (x, y) = (self.antecedent(x, reads), self.antecedent(y, reads));
                Antecedent::And(Box::new(x?), Box::new(y?))
            }
            ast::Antecedent::Or(x, y) => {
                let (x, y) = (self.antecedent(x, reads), self.antecedent(y, reads));
                Antecedent::Or(Box::new(x?), Box::new(y?))
            }
        })
    }

    pub(super) fn consequent(&mut self, c: &ast::Proposition, assigns: &Assigns<'_>) -> Option<Consequent> {
        let decl = self.lookup(&c.var.name);
        let (target, var) = match (decl, assigns) {
            (None, Assigns::Children { children, .. }) => {
                let names: Vec<&str> =
                    children.iter().map(|b| self.model.behavior(*b).name.as_str()).collect();
                let mut d = Diagnostic::error(
                    CheckCode::UnknownBehavior,
                    format!("unknown behavior `{}`", c.var.name),
                    c.var.span,
                    "not found",
                );
                if let Some(s) = suggest::closest(&c.var.name, names.iter().copied()) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                self.diags.push(d);
                return None;
            }
            (None, _) => {
                let cands = self.candidates(|d| matches!(d, Decl::Var(_)));
                self.unknown(CheckCode::UnknownVariable, "variable", &c.var, cands);
                return None;
            }
            (Some(Decl::Var(v)), _) if self.model.var(v).is_state() => {
                let d = Diagnostic::error(
                    CheckCode::InputInConsequent,
                    format!("`{}` is state and cannot be assigned", c.var.name),
                    c.var.span,
                    "assigned here",
                )
                .with_label(self.model.var(v).span, "declared as state here")
                .with_help("consequents assign output variables (or, in a composite, a child's DOA)");
                self.diags.push(d);
                return None;
            }
            (Some(Decl::Var(v)), Assigns::Children { behavior, .. }) => {
                let d = Diagnostic::error(
                    CheckCode::WrongConsequent,
                    format!("composite `{behavior}` assigns motor output `{}`", c.var.name),
                    c.var.span,
                    "a motor output",
                )
                .with_label(self.model.var(v).span, "declared here")
                .with_help("a composite only modulates its children: `then CHILD is HIGH`");
                self.diags.push(d);
                return None;
            }
            (Some(Decl::Var(v)), Assigns::Outputs { behavior, outputs }) => {
                if !outputs.contains(&v) {
                    let d = Diagnostic::error(
                        CheckCode::UndeclaredOutput,
                        format!("`{}` is not among the outputs of `{behavior}`", c.var.name),
                        c.var.span,
                        "assigned here",
                    )
                    .with_help("add it to the behavior's `outputs`");
                    self.diags.push(d);
                    return None;
                }
                (Target::Output(v), v)
            }
            (Some(Decl::Var(v)), Assigns::Priority { behavior, var }) => {
                if v != *var {
                    let d = Diagnostic::error(
                        CheckCode::UndeclaredOutput,
                        format!("the priority ruleset of `{behavior}` assigns `{}`", c.var.name),
                        c.var.span,
                        "assigned here",
                    )
                    .with_help(format!(
                        "a priority ruleset assigns only its priority variable `{}`",
                        self.model.var(*var).name
                    ));
                    self.diags.push(d);
                    return None;
                }
                (Target::Output(v), v)
            }
            (Some(Decl::Behavior(b)), Assigns::Children { behavior, children, doa }) => {
                if !children.contains(&b) {
                    let d = Diagnostic::error(
                        CheckCode::NotAChild,
                        format!("`{}` is not a child of `{behavior}`", c.var.name),
                        c.var.span,
                        "not a child",
                    )
                    .with_help(format!("add it to `children` of `{behavior}` to modulate it"));
                    self.diags.push(d);
                    return None;
                }
                (Target::Child(b), *doa)
            }
            (
                Some(Decl::Behavior(_)),
                Assigns::Outputs { behavior, .. } | Assigns::Priority { behavior, .. },
            ) => {
                let d = Diagnostic::error(
                    CheckCode::WrongConsequent,
                    format!(
                        "`{behavior}` gives behavior `{}` a DOA, but only composites modulate behaviors",
                        c.var.name
                    ),
                    c.var.span,
                    "a DOA consequent",
                )
                .with_help("assign an output variable here, or move the rule into a composite");
                self.diags.push(d);
                return None;
            }
        };
        let term = self.term_of(var, &c.term)?;
        Some(Consequent { target, var, hedges: c.hedges.clone(), term, span: c.span })
    }
}
