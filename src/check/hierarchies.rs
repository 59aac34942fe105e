//! Hierarchies: root, modulation, threshold, the level each composite runs at, and the outputs
//! their behaviors share.

use super::*;

impl Checker<'_> {
    // ------------------------------------------------------------------ hierarchies

    pub(super) fn hierarchy(&mut self, h: &ast::HierarchyDecl) {
        if h.recovered {
            return;
        }
        let mut seen: HashMap<&'static str, Span> = HashMap::new();
        let (mut root, mut modulation, mut threshold) = (None, Modulation::Extended, 0.0);
        let mut operators = OperatorSettings::default();
        let mut default_level: Option<&ast::Ident> = None;
        let mut overrides: Vec<(BehaviorId, &ast::Ident, Span)> = Vec::new();
        let mut ok = true;
        for m in &h.members {
            let (key, span) = match m {
                ast::HierarchyMember::Root(_, s) => ("root", *s),
                ast::HierarchyMember::Modulation(_, s) => ("modulation", *s),
                ast::HierarchyMember::Threshold(_, s) => ("threshold", *s),
                ast::HierarchyMember::Level { composite: None, span, .. } => ("level", *span),
                ast::HierarchyMember::Level { span, .. } => ("", *span),
                ast::HierarchyMember::Operators(o) => ("operators", o.span),
            };
            if !key.is_empty()
                && self.setting_given_twice(&mut seen, key, span, || format!("hierarchy `{}`", h.name.name))
            {
                ok = false;
                continue;
            }
            match m {
                ast::HierarchyMember::Root(r, _) => match self.behavior_ref(r) {
                    Some(b)
                        if matches!(self.model.behavior(b).kind, BehaviorKind::Composite { .. })
                            || !self.behavior_ok[b.0 as usize] =>
                    {
                        root = Some(b)
                    }
                    Some(_) => {
                        let d = Diagnostic::error(
                            CheckCode::WrongKind,
                            format!("root `{}` is a primitive behavior", r.name),
                            r.span,
                            "expected a composite",
                        )
                        .with_help("the root of a hierarchy is the composite that modulates the rest");
                        self.diags.push(d);
                        ok = false;
                    }
                    None => ok = false,
                },
                ast::HierarchyMember::Modulation(m, _) => match Modulation::from_keyword(&m.name) {
                    Some(x) => modulation = x,
                    None => {
                        let d = Diagnostic::error(CheckCode::BadOperator, format!("unknown modulation `{}`", m.name), m.span, "expected `extended` or `original`")
                            .with_help("`extended` scales children by their parents' DOA (seed eq. 3.24–3.26); `original` is Tunstel's");
                        self.diags.push(d);
                        ok = false;
                    }
                },
                ast::HierarchyMember::Threshold(e, _) => match self.unit_constant(e, "threshold") {
                    Some(t) => threshold = t,
                    None => ok = false,
                },
                ast::HierarchyMember::Level { composite: None, level, .. } => default_level = Some(level),
                ast::HierarchyMember::Level { composite: Some(c), level, span } => match self.behavior_ref(c)
                {
                    Some(b) => overrides.push((b, level, *span)),
                    None => ok = false,
                },
                ast::HierarchyMember::Operators(o) => operators = self.operators(o),
            }
        }
        let Some(root) = root else {
            if !seen.contains_key("root") {
                let d = Diagnostic::error(
                    CheckCode::MissingMember,
                    format!("hierarchy `{}` has no root", h.name.name),
                    h.name.span,
                    "no `root`",
                )
                .with_help("add `root COMPOSITE;`");
                self.diags.push(d);
            }
            return;
        };
        // Top-down order over the reachable sub-graph (Kahn's algorithm), if every member is sound.
        let mut reachable = vec![root];
        let mut i = 0;
        while i < reachable.len() {
            for c in self.model.behavior(reachable[i]).children() {
                if !reachable.contains(c) {
                    reachable.push(*c);
                }
            }
            i += 1;
        }
        if !ok || reachable.iter().any(|b| !self.behavior_ok[b.0 as usize]) {
            return;
        }
        let mut indegree: HashMap<BehaviorId, usize> = reachable.iter().map(|b| (*b, 0)).collect();
        for b in &reachable {
            for c in self.model.behavior(*b).children() {
                *indegree.get_mut(c).expect("reachable") += 1;
            }
        }
        let mut order = Vec::new();
        let mut ready: Vec<BehaviorId> = vec![root];
        while let Some(b) = ready.pop() {
            order.push(b);
            for c in self.model.behavior(b).children().iter().rev() {
                let d = indegree.get_mut(c).expect("reachable");
                *d -= 1;
                if *d == 0 {
                    ready.push(*c);
                }
            }
        }
        for (b, level, span) in &overrides {
            if !reachable.contains(b) {
                let d = Diagnostic::error(
                    CheckCode::WrongKind,
                    format!("`{}` is not part of hierarchy `{}`", self.model.behavior(*b).name, h.name.name),
                    *span,
                    "level override for a behavior outside the hierarchy",
                );
                self.diags.push(d);
            } else if !matches!(self.model.behavior(*b).kind, BehaviorKind::Composite { .. }) {
                let d = Diagnostic::error(
                    CheckCode::WrongKind,
                    format!("`{}` is a primitive; only composites have levels", self.model.behavior(*b).name),
                    *span,
                    "not a composite",
                );
                self.diags.push(d);
            }
            let _ = level;
        }
        let mut levels = Vec::new();
        for b in order.iter().copied() {
            let beh = self.model.behavior(b);
            let BehaviorKind::Composite { levels: declared, .. } = &beh.kind else { continue };
            let chosen = overrides.iter().find(|(x, _, _)| *x == b).map(|(_, l, s)| (l.name.clone(), *s));
            let chosen = chosen.or_else(|| default_level.map(|l| (l.name.clone(), l.span)));
            let (name, span) = match chosen {
                Some(c) => c,
                None => match declared.iter().find(|l| l.rules.is_some()) {
                    Some(l) => (l.name.clone(), h.name.span),
                    None => {
                        let d = Diagnostic::error(
                            CheckCode::EmptyLevel,
                            format!("composite `{}` has no level with rules", beh.name),
                            beh.span,
                            "no rules at any level",
                        )
                        .with_label(h.name.span, "used in this hierarchy");
                        self.diags.push(d);
                        continue;
                    }
                },
            };
            match declared.iter().find(|l| l.name == name) {
                None => {
                    let names: Vec<&str> = declared.iter().map(|l| l.name.as_str()).collect();
                    let mut d = Diagnostic::error(
                        CheckCode::MissingLevel,
                        format!("composite `{}` has no level `{name}`", beh.name),
                        span,
                        format!("`{}` runs at level `{name}` here", beh.name),
                    )
                    .with_label(beh.span, "composite declared here");
                    d = match suggest::closest(&name, names.iter().copied()) {
                        Some(s) => d.with_help(format!("did you mean `{s}`?")),
                        None => d.with_help(format!(
                            "its levels are {}; pick one with `level {} = LEVEL;`",
                            names.join(", "),
                            beh.name
                        )),
                    };
                    self.diags.push(d);
                }
                Some(l) if l.rules.is_none() => {
                    let d = Diagnostic::error(
                        CheckCode::EmptyLevel,
                        format!("level `{name}` of `{}` has no rules", beh.name),
                        span,
                        "chosen here",
                    )
                    .with_label(l.span, "declared without rules here")
                    .with_help("write its rules, or run the composite at another level");
                    self.diags.push(d);
                }
                Some(_) => levels.push((b, name)),
            }
        }
        if !self.shared_outputs_agree(operators, &order, &levels) {
            return;
        }
        self.model.hierarchies.push(Hierarchy {
            name: h.name.name.clone(),
            span: h.name.span,
            root,
            modulation,
            threshold,
            operators,
            order,
            levels,
        });
    }

    /// The Takagi-Sugeno functions of output `var` read inputs only (sensors are not computed
    /// for them); reported once per term.
    fn functions_read_inputs(&mut self, var: VarId) -> bool {
        let mut ok = true;
        let terms = self.model.var(var).terms.clone();
        for t in terms.iter().filter(|t| t.shape.is_takagi_sugeno()) {
            let Shape::Function { expr } = &t.shape else { continue };
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            for l in leaves {
                let Leaf::Var(v) = l else { continue };
                let read = self.model.var(VarId(v));
                if !matches!(read.kind, VarKind::Input) && !self.reported_functions.contains(&t.span) {
                    self.reported_functions.push(t.span);
                    let d = Diagnostic::error(
                        CheckCode::BadParameter,
                        format!(
                            "the Takagi-Sugeno term `{}` reads `{}`, which is not an input",
                            t.name, read.name
                        ),
                        t.span,
                        "reads a sensor",
                    )
                    .with_help(
                        "an output's function terms read inputs (sensors are computed for conditions only)",
                    );
                    self.diags.push(d);
                    ok = false;
                }
            }
        }
        ok
    }

    /// Every summed output — a motor output (eq. 3.21) or a DOA (eq. 3.24) — has one defuzzifier
    /// and resolution per hierarchy; the parents of a child share a DOA variable.
    pub(super) fn shared_outputs_agree(
        &mut self,
        hier_ops: OperatorSettings,
        order: &[BehaviorId],
        levels: &[(BehaviorId, String)],
    ) -> bool {
        let mut ok = true;
        // (variable, defuzzifier, resolution, ruleset span, behavior name)
        let mut seen: Vec<(VarId, Defuzzifier, u32, Span, String)> = Vec::new();
        let mut doa_of: HashMap<BehaviorId, (VarId, Span)> = HashMap::new();
        for &b in order {
            let beh = self.model.behavior(b).clone();
            let outer = beh.operators.or(hier_ops).or(OperatorSettings::DEFAULT);
            let mut uses: Vec<(VarId, &Ruleset)> = Vec::new();
            match &beh.kind {
                BehaviorKind::Primitive { outputs, rules, .. } => {
                    uses.extend(outputs.iter().map(|v| (*v, rules)))
                }
                BehaviorKind::Composite { doa, levels: ls, children } => {
                    let level = levels.iter().find(|(x, _)| *x == b).map(|(_, l)| l.as_str());
                    if let Some(rs) =
                        level.and_then(|l| ls.iter().find(|x| x.name == l)).and_then(|l| l.rules.as_ref())
                    {
                        uses.push((*doa, rs));
                        for c in children {
                            if let Some((other, first)) = doa_of.get(c) {
                                if other != doa {
                                    let d = Diagnostic::error(
                                        CheckCode::ConflictingOutput,
                                        format!(
                                            "the parents of `{}` use different DOA variables, `{}` and `{}`",
                                            self.model.behavior(*c).name,
                                            self.model.var(*other).name,
                                            self.model.var(*doa).name
                                        ),
                                        rs.span,
                                        format!("`{}` gives DOAs on `{}`", beh.name, self.model.var(*doa).name),
                                    )
                                    .with_label(*first, "another parent uses this one")
                                    .with_help("a child's DOA sets are summed across its parents (eq. 3.24): use one DOA variable");
                                    self.diags.push(d);
                                    ok = false;
                                }
                            } else {
                                doa_of.insert(*c, (*doa, rs.span));
                            }
                        }
                    }
                }
            }
            // (Priorities are defuzzified one behavior at a time: each may choose its own.)
            for (var, rs) in uses {
                let s = rs.operators.or(outer);
                let (d, r) = (
                    s.defuzzifier.unwrap_or(Defuzzifier::CenterOfSums),
                    s.resolution.unwrap_or(DEFAULT_RESOLUTION),
                );
                ok &= self.functions_read_inputs(var);
                let constant = self.model.var(var).terms.iter().find(|t| t.shape.is_takagi_sugeno());
                if let (Some(t), false) = (constant, d.is_weighted()) {
                    let d = Diagnostic::error(
                        CheckCode::ConflictingOutput,
                        format!(
                            "`{}` has the Takagi-Sugeno term `{}` but is defuzzified by {} in `{}`",
                            self.model.var(var).name,
                            t.name,
                            d.keyword(),
                            beh.name
                        ),
                        rs.span,
                        "this ruleset",
                    )
                    .with_label(t.span, "a Takagi-Sugeno term")
                    .with_help("constant terms and functions of inputs are values, not membership functions: set `defuzzifier = weighted_average;` (or `weighted_sum`)");
                    self.diags.push(d);
                    ok = false;
                }
                match seen.iter().find(|x| x.0 == var) {
                    Some((_, d0, r0, span0, who)) if (*d0, *r0) != (d, r) => {
                        let d = Diagnostic::error(
                            CheckCode::ConflictingOutput,
                            format!(
                                "`{}` is defuzzified by {} at {} points in `{who}` but by {} at {} points in `{}`",
                                self.model.var(var).name,
                                d0.keyword(),
                                r0,
                                d.keyword(),
                                r,
                                beh.name
                            ),
                            rs.span,
                            "this ruleset",
                        )
                        .with_label(*span0, "the other one")
                        .with_help("an output has one defuzzifier and resolution per hierarchy: set them in the hierarchy's `operators`");
                        self.diags.push(d);
                        ok = false;
                    }
                    Some(_) => {}
                    None => seen.push((var, d, r, rs.span, beh.name.clone())),
                }
            }
        }
        ok
    }
}
