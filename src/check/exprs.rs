//! Arithmetic expressions: constants and the lowering of sensor and `function(x)` expressions to
//! checked [`MathExpr`]s.

use super::*;

impl Checker<'_> {
    // ------------------------------------------------------------------ expressions

    pub(super) fn constant(&mut self, e: &ast::Expr) -> Option<f64> {
        let m = self.lower(e, ExprCtx::Constant, None)?;
        let v = m.eval(&|_| f64::NAN);
        if v.is_finite() {
            Some(v)
        } else {
            self.error(
                CheckCode::BadParameter,
                "this constant is not a finite number",
                e.span,
                format!("evaluates to {v}"),
            );
            None
        }
    }

    /// Lowers an expression for `ctx`; `sensor` is the sensor being defined (for messages).
    pub(super) fn lower(&mut self, e: &ast::Expr, ctx: ExprCtx, sensor: Option<VarId>) -> Option<MathExpr> {
        use ast::ExprKind as K;
        Some(match &e.kind {
            K::Invalid => return None,
            K::Number(n) if n.is_finite() => MathExpr::Const(*n),
            K::Number(_) => {
                self.error(CheckCode::BadParameter, "number out of range", e.span, "not a finite number");
                return None;
            }
            K::Name(n) if n == "pi" => MathExpr::Const(std::f64::consts::PI),
            K::Name(n) if n == "e" => MathExpr::Const(std::f64::consts::E),
            K::Name(n) if n == "x" && ctx == ExprCtx::Function => MathExpr::Leaf(Leaf::X),
            K::Name(n) => match ctx {
                // An output's function term may read inputs and sensors (first-order
                // Takagi-Sugeno; `weighted_average` only, checked with the hierarchy).
                ExprCtx::Function if self.output_terms => {
                    let ident = ast::Ident { name: n.clone(), span: e.span };
                    MathExpr::Leaf(Leaf::Var(self.state_var(&ident, None)?.0))
                }
                ExprCtx::Sensor => {
                    let ident = ast::Ident { name: n.clone(), span: e.span };
                    MathExpr::Leaf(Leaf::Var(self.state_var(&ident, sensor)?.0))
                }
                ExprCtx::Function => {
                    let d = Diagnostic::error(
                        CheckCode::BadParameter,
                        format!("`{n}` is not known in a function term"),
                        e.span,
                        "unknown name",
                    )
                    .with_help("a function term reads only `x`, numbers, `pi` and `e` (an output's own function terms may also read inputs)");
                    self.diags.push(d);
                    return None;
                }
                ExprCtx::Constant => {
                    let d = Diagnostic::error(
                        CheckCode::BadParameter,
                        format!("`{n}` is not a constant"),
                        e.span,
                        "expected a number",
                    )
                    .with_help("constants are numbers, `pi`, `e` and arithmetic on them");
                    self.diags.push(d);
                    return None;
                }
            },
            K::Neg(inner) => MathExpr::Neg(Box::new(self.lower(inner, ctx, sensor)?)),
            K::Binary(op, a, b) => {
                let (a, b) = (self.lower(a, ctx, sensor), self.lower(b, ctx, sensor));
                MathExpr::Binary(*op, Box::new(a?), Box::new(b?))
            }
            K::Call(f, args) if f.name == "priority" && ctx == ExprCtx::Sensor => {
                let [ast::Expr { kind: K::Name(b), span }] = args.as_slice() else {
                    self.error(
                        CheckCode::BadParameter,
                        "`priority` takes one behavior name",
                        e.span,
                        "expected `priority(BEHAVIOR)`",
                    );
                    return None;
                };
                let ident = ast::Ident { name: b.clone(), span: *span };
                let id = self.behavior_ref(&ident)?;
                if let Some(s) = sensor {
                    self.priority_reads.push((s, id));
                }
                MathExpr::Leaf(Leaf::Priority(id.0))
            }
            K::Call(f, args) => {
                let Some((func, arity)) = MathFn::lookup(&f.name) else {
                    let mut d = Diagnostic::error(
                        CheckCode::BadParameter,
                        format!("unknown function `{}`", f.name),
                        f.span,
                        "not a function",
                    );
                    let mut names: Vec<&str> = MathFn::NAMES.to_vec();
                    if ctx == ExprCtx::Sensor {
                        names.push("priority");
                    }
                    if let Some(s) = suggest::closest(&f.name, names) {
                        d = d.with_help(format!("did you mean `{s}`?"));
                    }
                    self.diags.push(d);
                    return None;
                };
                let ok_arity = match arity {
                    Some(n) => args.len() == n,
                    None => !args.is_empty(),
                };
                if !ok_arity {
                    let want = match arity {
                        Some(1) => "1 argument".to_string(),
                        Some(n) => format!("{n} arguments"),
                        None => "at least 1 argument".to_string(),
                    };
                    self.error(
                        CheckCode::BadParameter,
                        format!("`{}` takes {want}, found {}", f.name, args.len()),
                        e.span,
                        "wrong number of arguments",
                    );
                    return None;
                }
                let lowered: Vec<Option<MathExpr>> =
                    args.iter().map(|a| self.lower(a, ctx, sensor)).collect();
                MathExpr::Call(func, lowered.into_iter().collect::<Option<_>>()?)
            }
        })
    }
}
