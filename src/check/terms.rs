//! Term sets, terms (membership shapes and their parameters) and the terms of variables.

use super::*;

impl Checker<'_> {
    // ------------------------------------------------------------------ terms and variables

    pub(super) fn terms_body(&mut self, body: &ast::TermsBody) -> Option<TermList> {
        let min = self.constant(&body.universe.min);
        let max = self.constant(&body.universe.max);
        let (min, max) = (min?, max?);
        let mut ok = true;
        if min >= max {
            let what = if min > max { "reversed" } else { "empty" };
            let d = Diagnostic::error(
                CheckCode::BadUniverse,
                format!("universe [{min}, {max}] is {what}"),
                body.universe.span,
                "the minimum must be below the maximum",
            );
            self.diags.push(d);
            ok = false;
        }
        if body.terms.is_empty() {
            if !body.recovered {
                self.error(
                    CheckCode::BadUniverse,
                    "no terms",
                    body.universe.span,
                    "a linguistic variable needs at least one term",
                );
            }
            ok = false;
        }
        let mut terms: Vec<Term> = Vec::new();
        for t in &body.terms {
            if let Some(first) = terms.iter().find(|x| x.name == t.name.name) {
                let d = Diagnostic::error(
                    CheckCode::Duplicate,
                    format!("term `{}` is declared twice", t.name.name),
                    t.name.span,
                    "declared again here",
                )
                .with_label(first.span, "first declared here");
                self.diags.push(d);
                continue;
            }
            match self.term(t) {
                Some(term) => terms.push(term),
                None => ok = false,
            }
        }
        ok.then_some(TermList { min, max, terms, set: None })
    }

    pub(super) fn term(&mut self, t: &ast::TermDecl) -> Option<Term> {
        let height = match &t.height {
            Some(h) => {
                let v = self.constant(h)?;
                if !(v > 0.0 && v <= 1.0) {
                    self.error(
                        CheckCode::OutOfRange,
                        format!("height {v} is outside (0, 1]"),
                        h.span,
                        "must be in (0, 1]",
                    );
                    return None;
                }
                v
            }
            None => 1.0,
        };
        let name = t.shape.name.as_str();
        let shape = match name {
            "function" => {
                let [ast::ShapeArg::Expr(e)] = t.args.as_slice() else {
                    self.error(
                        CheckCode::BadShape,
                        "`function` takes one expression in `x`",
                        t.args_span,
                        "expected one expression",
                    );
                    return None;
                };
                Shape::Function { expr: self.lower(e, ExprCtx::Function, None)? }
            }
            // A Takagi-Sugeno term (zero order): its value, for `weighted_average` outputs.
            "constant" => {
                let [ast::ShapeArg::Expr(e)] = t.args.as_slice() else {
                    self.error(
                        CheckCode::BadShape,
                        "`constant` takes one number",
                        t.args_span,
                        "expected `constant(VALUE)`",
                    );
                    return None;
                };
                Shape::Constant { value: self.constant(e)? }
            }
            "points" => {
                let mut pts = Vec::new();
                for a in &t.args {
                    match a {
                        ast::ShapeArg::Point { x, y, .. } => {
                            let (x, y) = (self.constant(x), self.constant(y));
                            pts.push((x?, y?));
                        }
                        ast::ShapeArg::Expr(e) => {
                            self.error(
                                CheckCode::BadShape,
                                "`points` takes points `(x, y)`",
                                e.span,
                                "expected `(x, y)`",
                            );
                            return None;
                        }
                    }
                }
                match shapes::points(pts) {
                    Ok(s) => s,
                    Err(e) => {
                        let span = e.index.and_then(|i| t.args.get(i)).map_or(t.args_span, |a| a.span());
                        self.error(CheckCode::BadParameter, e.message, span, "invalid point");
                        return None;
                    }
                }
            }
            _ => {
                let Some(params) = shapes::params_of(name) else {
                    let mut d = Diagnostic::error(
                        CheckCode::BadShape,
                        format!("unknown membership function `{name}`"),
                        t.shape.span,
                        "not a shape",
                    );
                    if let Some(s) = suggest::closest(name, shapes::all_names()) {
                        d = d.with_help(format!("did you mean `{s}`?"));
                    }
                    self.diags.push(d);
                    return None;
                };
                if t.args.len() != params.len() {
                    let d = Diagnostic::error(
                        CheckCode::BadShape,
                        format!("`{name}` takes {} parameters, found {}", params.len(), t.args.len()),
                        t.args_span,
                        format!("expected `{name}({})`", params.join(", ")),
                    );
                    self.diags.push(d);
                    return None;
                }
                let mut values = Vec::new();
                for a in &t.args {
                    match a {
                        ast::ShapeArg::Expr(e) => values.push(self.constant(e)),
                        ast::ShapeArg::Point { span, .. } => {
                            self.error(
                                CheckCode::BadShape,
                                format!("`{name}` takes numbers, not points"),
                                *span,
                                "expected a number",
                            );
                            values.push(None);
                        }
                    }
                }
                let values: Vec<f64> = values.into_iter().collect::<Option<_>>()?;
                match shapes::build(name, &values) {
                    Ok(s) => s,
                    Err(e) => {
                        let span = e.index.map_or(t.args_span, |i| t.args[i].span());
                        self.error(
                            CheckCode::BadParameter,
                            format!("invalid `{name}`: {}", e.message),
                            span,
                            "invalid parameter",
                        );
                        return None;
                    }
                }
            }
        };
        Some(Term { name: t.name.name.clone(), span: t.name.span, shape, height })
    }

    pub(super) fn variable_terms(&mut self, id: VarId, source: &ast::TermSource) {
        let resolved = match source {
            ast::TermSource::Inline(body) => {
                self.output_terms = matches!(self.model.var(id).kind, VarKind::Output);
                let list = self.terms_body(body);
                self.output_terms = false;
                list
            }
            ast::TermSource::Ref(name) => match self.term_set_names.get(&name.name) {
                Some((i, _)) => self.term_sets[*i].clone(),
                None => {
                    let mut c: Vec<String> = self.term_set_names.keys().cloned().collect();
                    c.sort();
                    self.unknown(CheckCode::UnknownVariable, "term set", name, c);
                    None
                }
            },
        };
        if let Some(list) = resolved {
            let v = &mut self.model.variables[id.0 as usize];
            (v.min, v.max, v.terms, v.term_set) = (list.min, list.max, list.terms, list.set);
        }
    }
}
