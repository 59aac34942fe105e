//! The engine from what was read: variables with universes, defaults and terms; rule blocks.

use super::*;

impl<'t> Parser<'t, '_> {
    pub(super) fn engine(&mut self) -> Engine {
        let mut engine = Engine {
            name: self.name.clone(),
            description: None,
            inputs: Vec::new(),
            outputs: Vec::new(),
            blocks: Vec::new(),
            compat: self.options.compat,
        };
        let inputs = std::mem::take(&mut self.inputs);
        let outputs = std::mem::take(&mut self.outputs);
        // What output functions read, by declaration order (renumbered once some are left out).
        let declared: Vec<String> = inputs.iter().chain(&outputs).map(|d| d.name.clone()).collect();
        let used = |name: &str| {
            self.blocks
                .iter()
                .flat_map(|b| &b.rules)
                .any(|r| r.text.split(|c: char| !c.is_ascii_alphanumeric() && c != '_').any(|w| w == name))
        };
        let unused: Vec<bool> = inputs.iter().chain(&outputs).map(|d| !d.defined && !used(&d.name)).collect();
        let (unused_in, unused_out) = unused.split_at(inputs.len());
        for (d, skip) in inputs.iter().zip(unused_in) {
            if *skip {
                self.left_out(d, "FUZZIFY");
            } else if let Some(v) = self.variable(d, false) {
                if let Some(t) = v.terms.iter().find(|t| reads_variables(&t.shape)) {
                    let at = t.span.unwrap_or_else(|| self.span(d.span.clone()));
                    let message = format!(
                        "`{}` of input `{}` is a Takagi-Sugeno term; only outputs have them",
                        t.name, v.name
                    );
                    self.diags.push(C::Unsupported.error(message, at, "an input's term"));
                }
                engine.inputs.push(v);
            }
        }
        // Which accumulation each output gets: its own ACCU, else that of the blocks concluding it.
        let outputs: Vec<Decl> = outputs
            .into_iter()
            .zip(unused_out)
            .filter_map(|(d, skip)| {
                if *skip {
                    self.left_out(&d, "DEFUZZIFY");
                    None
                } else {
                    Some(d)
                }
            })
            .collect();
        let mut accus: Vec<Option<(SNorm, Range<usize>)>> = outputs.iter().map(|d| d.accu.clone()).collect();
        for d in &outputs {
            let Some(var) = self.variable(d, true) else { continue };
            let (kind, method_at) = match &d.method {
                Some((k, r)) => (*k, Some(r.clone())),
                None => {
                    if !d.method_given {
                        let w = C::MissingOperator.warning(
                            format!("`{}` has no METHOD; using COG", d.name),
                            self.span(d.span.clone()),
                            "no METHOD",
                        );
                        self.diags.push(w);
                    }
                    (FlatDefuzzifier::Centroid, None)
                }
            };
            let mut var = var;
            let kind = self.weighted_cogs(&mut var, kind, method_at);
            engine.outputs.push(Output {
                var,
                aggregation: None,
                defuzzifier: Defuzzifier { kind, resolution: JFUZZYLOGIC_POINTS, sampling: Sampling::Left },
                default: d.default.unwrap_or(f64::NAN),
                lock_previous: d.lock_previous,
            });
        }
        let blocks = std::mem::take(&mut self.blocks);
        for raw in &blocks {
            let (and, or) = match (raw.and, raw.or) {
                (Some(a), Some(o)) => (a, o),
                (Some(a), None) => (a, dual_of_t(a)),
                (None, Some(o)) => (dual_of_s(o), o),
                (None, None) => (TNorm::Min, SNorm::Max),
            };
            let mut b = RuleBlock {
                name: raw.name.clone(),
                span: Some(self.span(raw.span.clone())),
                description: None,
                enabled: true,
                conjunction: Some(and),
                disjunction: Some(or),
                implication: Some(raw.act.unwrap_or(TNorm::Min)),
                activation: Activation::General,
                rules: Vec::new(),
            };
            for r in &raw.rules {
                let ctx = rules::Context { file: self.file, engine: &engine, dropped: &[], fcl: true };
                if let Some(rules::Parsed::Rule(mut rule)) = rules::parse_rule(r.text, r.at, &ctx, self.diags)
                {
                    rule.span = Some(self.span(r.line.clone()));
                    for c in &rule.consequents {
                        let o = c.output as usize;
                        let block_accu = raw.accu.clone().unwrap_or((SNorm::UnboundedSum, raw.span.clone()));
                        match &accus[o] {
                            None => accus[o] = Some(block_accu),
                            Some((s, first)) if *s != block_accu.0 && outputs[o].accu.is_none() => {
                                let d = C::BadOperator
                                    .error(
                                        format!(
                                            "rule blocks accumulate `{}` differently",
                                            engine.outputs[o].var.name
                                        ),
                                        self.span(block_accu.1.clone()),
                                        "this block",
                                    )
                                    .with_label(self.span(first.clone()), "another block");
                                self.diags.push(d);
                            }
                            Some(_) => {}
                        }
                    }
                    b.rules.push(rule);
                }
            }
            engine.blocks.push(b);
        }
        for ((o, accu), d) in engine.outputs.iter_mut().zip(&accus).zip(&outputs) {
            // A weighted output aggregates by its own ACCU only; fuzzylite writes none for one
            // that does not aggregate.
            o.aggregation = match (o.defuzzifier.kind.weighted(), accu) {
                (Some(_), _) => d.accu.as_ref().map(|a| a.0),
                (None, Some(a)) => Some(a.0),
                (None, None) => Some(SNorm::UnboundedSum),
            };
        }
        let kept: Vec<String> = engine
            .inputs
            .iter()
            .map(|v| v.name.clone())
            .chain(engine.outputs.iter().map(|o| o.var.name.clone()))
            .collect();
        if kept != declared {
            for o in &mut engine.outputs {
                for t in &mut o.var.terms {
                    let Shape::Function { expr } = &mut t.shape else { continue };
                    expr::renumber(expr, &mut |v| {
                        let name = &declared[v as usize];
                        kept.iter().position(|k| k == name).map(|i| i as u32)
                    });
                }
            }
        }
        engine
    }

    /// FCL's COGS: the center of gravity of singletons, or — as fuzzylite writes any weighted
    /// defuzzifier — a weighted average of Takagi-Sugeno terms (`Constant`, `Linear`,
    /// `Function`, singletons read as constants) or of monotonic terms (Tsukamoto). Other
    /// methods defuzzify membership functions only, on a range that is more than a point.
    fn weighted_cogs(
        &mut self,
        var: &mut Variable,
        kind: FlatDefuzzifier,
        method_at: Option<Range<usize>>,
    ) -> FlatDefuzzifier {
        let fallback = self.span(method_at.unwrap_or(0..0));
        let singleton = |s: &Shape| matches!(s, Shape::Singleton { .. });
        let sugeno = |s: &Shape| singleton(s) || reads_variables(s) || matches!(s, Shape::Function { .. });
        let kind = if kind != FlatDefuzzifier::Singletons {
            if let Some(t) = var.terms.iter().find(|t| reads_variables(&t.shape)) {
                let message = format!(
                    "output `{}` has the Takagi-Sugeno term `{}` but the integral METHOD `{}`",
                    var.name,
                    t.name,
                    vocab::fcl(vocab::DEFUZZIFIERS, kind).unwrap_or("?")
                );
                let mut d = C::TakagiSugeno.error(message, t.span.unwrap_or(fallback), "Takagi-Sugeno");
                d.help = Some("Takagi-Sugeno outputs use `METHOD : COGS`".into());
                self.diags.push(d);
            }
            kind
        } else if var.terms.iter().all(|t| singleton(&t.shape)) {
            kind
        } else if var.terms.iter().all(|t| sugeno(&t.shape)) {
            for t in &mut var.terms {
                if let Shape::Singleton { x } = t.shape {
                    t.shape = Shape::Constant { value: x };
                }
            }
            FlatDefuzzifier::WeightedAverage(Weighted::TakagiSugeno)
        } else if var.terms.iter().all(|t| t.shape.is_monotonic()) {
            FlatDefuzzifier::WeightedAverage(Weighted::Tsukamoto)
        } else {
            if let Some(t) = var.terms.iter().find(|t| !sugeno(&t.shape) && !t.shape.is_monotonic()) {
                let d = C::Unsupported.error(
                    format!(
                        "COGS defuzzifies singletons, Takagi-Sugeno terms or monotonic (Tsukamoto) terms; `{}` is none of them",
                        t.name
                    ),
                    t.span.unwrap_or(fallback),
                    "not a singleton",
                );
                self.diags.push(d);
            }
            kind
        };
        if kind.weighted().is_none() && var.min == var.max {
            let message = format!("range [{0}, {0}] of `{1}` is one point", var.min, var.name);
            let d = C::BadRange.error(message, var.span.unwrap_or(fallback), "needs a range");
            self.diags.push(d);
        }
        kind
    }

    /// A declared variable no rule uses and no block defines: a warning, and it is left out.
    pub(super) fn left_out(&mut self, d: &Decl, block: &str) {
        let message =
            format!("`{}` is declared but has no {block} block and no rule uses it; it is left out", d.name);
        let w = C::BadRange.warning(message, self.span(d.span.clone()), "no terms");
        self.diags.push(w);
    }

    /// A declared variable with its universe (from RANGE, or estimated from its terms).
    pub(super) fn variable(&mut self, d: &Decl, output: bool) -> Option<Variable> {
        let block = if output { "DEFUZZIFY" } else { "FUZZIFY" };
        if !d.defined {
            let message = format!("`{}` is declared but has no {block} block", d.name);
            self.error(C::BadRange, message, d.span.clone(), "no terms");
            return None;
        }
        // An input without terms is read by Takagi-Sugeno terms only (fuzzylite writes such).
        if d.terms.is_empty() && output {
            self.error(C::BadRange, format!("`{}` has no terms", d.name), d.span.clone(), "no TERM");
            return None;
        }
        // After a reported problem the variable is kept by name (so rules naming it add no
        // error); the engine is not returned anyway.
        let file = self.file;
        let placeholder = || Variable {
            name: d.name.clone(),
            span: Some(Span::new(file, d.span.clone())),
            description: None,
            enabled: true,
            min: 0.0,
            max: 1.0,
            lock_range: false,
            terms: d.terms.clone(),
        };
        if d.bad_terms > 0 {
            return Some(placeholder());
        }
        let (min, max) = match &d.range {
            Some((lo, hi, at)) if lo == hi && !output => {
                let message = format!("range ({lo} .. {hi}) of input `{}` is one point", d.name);
                self.error(C::BadRange, message, at.clone(), "min must be below max");
                return Some(placeholder());
            }
            Some((lo, hi, _)) => (*lo, *hi),
            None => {
                let mut lo = f64::INFINITY;
                let mut hi = f64::NEG_INFINITY;
                let mut unknown = Vec::new();
                for t in &d.terms {
                    match support(&t.shape) {
                        Some((a, b, exact)) => {
                            lo = lo.min(a);
                            hi = hi.max(b);
                            if !exact {
                                unknown.push(t.name.clone());
                            }
                        }
                        None => unknown.push(t.name.clone()),
                    }
                }
                if !unknown.is_empty() && output {
                    let message = format!(
                        "cannot tell the universe of `{}` from term{} {}; give it `RANGE := (MIN .. MAX);`",
                        d.name,
                        if unknown.len() == 1 { "" } else { "s" },
                        unknown.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                    );
                    self.error(C::BadRange, message, d.span.clone(), "no RANGE");
                    return Some(placeholder());
                }
                if lo >= hi && output {
                    let message = format!(
                        "the terms of `{}` span a single point; give it `RANGE := (MIN .. MAX);`",
                        d.name
                    );
                    self.error(C::BadRange, message, d.span.clone(), "empty universe");
                    return Some(placeholder());
                }
                if lo >= hi {
                    // An input's universe only bounds it for export (FCL does not clamp inputs).
                    let c = if lo.is_finite() { lo } else { 0.0 };
                    let d2 = Diagnostic {
                        severity: Severity::Note,
                        ..C::BadRange.warning(
                            format!("the terms of `{}` do not span an interval; its universe is taken as [{}, {}]", d.name, c - 1.0, c + 1.0),
                            self.span(d.span.clone()),
                            "no RANGE",
                        )
                    };
                    self.diags.push(d2);
                    (c - 1.0, c + 1.0)
                } else {
                    (lo, hi)
                }
            }
        };
        Some(Variable {
            name: d.name.clone(),
            span: Some(self.span(d.span.clone())),
            description: None,
            enabled: true,
            min,
            max,
            lock_range: false,
            terms: d.terms.clone(),
        })
    }
}
