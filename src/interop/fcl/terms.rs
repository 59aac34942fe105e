//! `TERM`s: points, singletons, jFuzzyLogic's and fuzzylite's shapes.

use super::*;

impl<'t> Parser<'t, '_> {
    /// `TERM name := definition ;`
    pub(super) fn term(&mut self, decl: &Decl) -> Option<Term> {
        let Some((name, at)) = self.word() else {
            self.expected("a term name");
            self.recover();
            return None;
        };
        // fuzzylite reads such files (its MATLAB exports have them): rules name the first.
        if let Some(first) = decl.terms.iter().find(|t| t.name == name).and_then(|t| t.span) {
            let mut d = C::Duplicate
                .warning(
                    format!("`{}` has two terms named `{name}`; rules name the first", decl.name),
                    self.span(at.clone()),
                    "again here",
                )
                .with_label(first, "first here");
            d.help = Some("fuzzylite does the same; rename the terms to use them all".into());
            self.diags.push(d);
        }
        if !self.eat(&Tok::Assign) {
            self.expected(&format!("`:=` after `TERM {name}`"));
            self.recover();
            return None;
        }
        let def_start = self.here().start;
        // The definition runs to the `;` (or to the next keyword of the block).
        let first = self.pos;
        while let Some(t) = self.peek() {
            if *t == Tok::Semi {
                break;
            }
            if let Tok::Word(w) = t {
                let u = w.to_ascii_uppercase();
                if self.pos > first
                    && (u.starts_with("END_")
                        || ["TERM", "METHOD", "DEFAULT", "RANGE", "ACCU"].contains(&u.as_str()))
                {
                    break;
                }
            }
            self.pos += 1;
        }
        let toks: Vec<(Tok<'t>, Range<usize>)> = self.toks[first..self.pos].to_vec();
        self.semi();
        let def_end = toks.last().map_or(def_start, |t| t.1.end);
        let def_at = def_start..def_end.max(def_start);
        let shape = self.shape(&toks, def_at)?;
        let (shape, height) = shape;
        Some(Term { name: name.to_string(), span: Some(self.span(at)), shape, height })
    }

    pub(super) fn shape(
        &mut self,
        toks: &[(Tok<'t>, Range<usize>)],
        at: Range<usize>,
    ) -> Option<(Shape, f64)> {
        let Some((first, first_at)) = toks.first().cloned() else {
            self.error(C::BadTerm, "expected a term definition", at, "empty");
            return None;
        };
        match first {
            Tok::Num(x) if toks.len() == 1 => Some((Shape::Singleton { x }, 1.0)),
            Tok::Open => {
                let points = self.points(toks, at.clone())?;
                Some((Shape::Points { points }, 1.0))
            }
            Tok::Word(w) => {
                let upper = w.to_ascii_uppercase();
                let rest = &toks[1..];
                if w == "Function" {
                    // fuzzylite's FCL: a formula of `x` and the engine's variables.
                    let start = rest.first().map_or(at.end, |t| t.1.start);
                    let names: Vec<String> =
                        self.inputs.iter().chain(&self.outputs).map(|d| d.name.clone()).collect();
                    return match expr::parse_reading(&self.text[start..at.end], start, false, &names) {
                        Ok(expr) => Some((Shape::Function { expr }, 1.0)),
                        Err((message, r)) => {
                            self.error(C::BadParameter, message, r, "in this formula");
                            None
                        }
                    };
                }
                if upper == "FUNCTION" {
                    let message = "FUNCTION terms (values computed from variables) are not supported";
                    self.error(C::Unsupported, message, first_at, "FUNCTION term");
                    return None;
                }
                if upper == "SINGLETONS" {
                    let points = self.points(rest, at.clone())?;
                    // μ(x) = y_i at x = x_i, 0 elsewhere.
                    let mut sum: Option<MathExpr> = None;
                    for (x, y) in points {
                        let eq =
                            MathExpr::Call(MathFn::Eq, vec![MathExpr::Leaf(Leaf::X), MathExpr::Const(x)]);
                        let term = MathExpr::Binary(BinOp::Mul, Box::new(eq), Box::new(MathExpr::Const(y)));
                        sum = Some(match sum {
                            None => term,
                            Some(s) => MathExpr::Binary(BinOp::Add, Box::new(s), Box::new(term)),
                        });
                    }
                    return sum.map(|expr| (Shape::Function { expr }, 1.0));
                }
                let mut params = Vec::new();
                for (t, r) in rest {
                    match t {
                        Tok::Num(x) => params.push(*x),
                        Tok::Word(v) => {
                            let message =
                                format!("`{v}`: term parameters read from variables are not supported");
                            self.error(C::Unsupported, message, r.clone(), "a variable");
                            return None;
                        }
                        _ => {
                            self.error(
                                C::BadParameter,
                                format!("`{}` is not a number", &self.text[r.clone()]),
                                r.clone(),
                                "expected a number",
                            );
                            return None;
                        }
                    }
                }
                let p = &params;
                let want = |n: usize, s: &mut Self| -> bool {
                    if p.len() == n {
                        true
                    } else {
                        s.error(
                            C::BadTerm,
                            format!("`{w}` takes {n} parameters, found {}", p.len()),
                            at.clone(),
                            "parameters",
                        );
                        false
                    }
                };
                // fuzzylite's dialect writes its class names (`Cosine center width`); they
                // win over jFuzzyLogic's case-insensitive ones (`COSINE half_width center`).
                let fuzzylite = ShapeKind::of_fll(w).is_some();
                let jfl = ShapeKind::of_fcl(w).and_then(|k| k.fcl.as_ref().map(|f| (k, f)));
                let shape = match upper.as_str() {
                    _ if fuzzylite => None,
                    // fuzzylite's Takagi-Sugeno terms (outputs only: checked when building).
                    "CONSTANT" => want(1, self).then(|| Shape::Constant { value: p[0] }),
                    "LINEAR" => Some(Shape::Linear { coefficients: p.clone() }),
                    _ if jfl.is_some() => jfl.and_then(|(kind, fcl)| {
                        want(fcl.order.len(), self).then(|| {
                            let mut q = vec![0.0; fcl.order.len()];
                            for (i, (&k, &scale)) in fcl.order.iter().zip(fcl.scale).enumerate() {
                                q[k] = p[i] / scale;
                            }
                            kind.make(&q)
                        })
                    }),
                    "DSIGM" => want(4, self).then(|| Shape::Function { expr: dsigm(p[0], p[1], p[2], p[3]) }),
                    _ => {
                        let known = SHAPES.iter().filter_map(|k| k.fcl.as_ref().map(|f| f.name));
                        let known = known.chain(["DSIGM", "SINGLETONS", "FUNCTION"]);
                        let mut d = C::BadTerm.error(
                            format!("unknown membership function `{w}`"),
                            self.span(first_at),
                            "unknown",
                        );
                        d.help = did_you_mean(w, known.chain(SHAPES.iter().filter_map(|k| k.fll)));
                        self.diags.push(d);
                        return None;
                    }
                };
                if fuzzylite {
                    // fuzzylite's FCL: its term names, with an optional height.
                    let n = ShapeKind::of_fll(w).map_or(0, |k| k.params.len());
                    if p.len() == n || p.len() == n + 1 {
                        let h = if p.len() > n { p[n] } else { 1.0 };
                        return numeric_shape(w, &p[..n]).map(|s| (s, h));
                    }
                    let message = super::super::text::parameter_count(w, n, p.len());
                    self.error(C::BadTerm, message, at, "parameters");
                    return None;
                }
                shape.map(|s| (s, 1.0))
            }
            _ => {
                self.error(
                    C::BadTerm,
                    "expected points `(x, y) …`, a value or a membership function",
                    at,
                    "not a term definition",
                );
                None
            }
        }
    }

    /// `(x, y) (x, y) …`, sorted by x.
    pub(super) fn points(
        &mut self,
        toks: &[(Tok<'t>, Range<usize>)],
        at: Range<usize>,
    ) -> Option<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut i = 0;
        while i < toks.len() {
            let ok = matches!(
                (toks.get(i), toks.get(i + 1), toks.get(i + 2), toks.get(i + 3), toks.get(i + 4)),
                (
                    Some((Tok::Open, _)),
                    Some((Tok::Num(_), _)),
                    Some((Tok::Comma, _)),
                    Some((Tok::Num(_), _)),
                    Some((Tok::Close, _))
                )
            );
            if !ok {
                if let Some((Tok::Word(w), r)) = toks.get(i + 1).or(toks.get(i + 3)) {
                    let message = format!("`{w}`: point coordinates read from variables are not supported");
                    self.error(C::Unsupported, message, r.clone(), "a variable");
                } else {
                    let r = toks.get(i).map_or(at.clone(), |t| t.1.clone());
                    self.error(C::BadTerm, "expected a point `(x, y)`", r, "not a point");
                }
                return None;
            }
            if let (Tok::Num(x), Tok::Num(y)) = (&toks[i + 1].0, &toks[i + 3].0) {
                out.push((*x, *y));
            }
            i += 5;
        }
        if out.is_empty() {
            self.error(C::BadTerm, "expected at least one point `(x, y)`", at, "no points");
            return None;
        }
        if out.windows(2).any(|w| w[0].0 > w[1].0 || w[0].0.is_nan() || w[1].0.is_nan()) {
            self.error(C::BadParameter, "points must be sorted by x", at, "not sorted");
            return None;
        }
        Some(out)
    }
}
