//! Input and output variables: their settings, terms and defuzzifiers.

use super::*;
use crate::interop::fzb_out::weighted_system;
use crate::math::Leaf;
use crate::plan::Weighted;

/// Where a weighted defuzzifier is written, whether it is `WeightedSum`, and its type (`None`:
/// `Automatic`).
pub(super) type WeightedAt = (Range<usize>, bool, Option<Weighted>);

impl Reader<'_, '_> {
    /// An input or output variable's common settings; returns also the output settings' entries.
    pub(super) fn variable(&mut self, s: &Section<'_>, output: bool) -> OutputParts {
        let name = self.name_of(&s.header, "a variable");
        let at = s.header.value_at..s.header.value_at + s.header.value.len().max(1);
        let mut var = Variable::new(name, Some(self.span(at.clone())));
        let mut parts = OutputParts { var: var.clone(), rest: Vec::new(), takagi_sugeno: Vec::new() };
        let mut seen = Vec::new();
        let mut range_seen = false;
        for (i, e) in s.entries.iter().enumerate() {
            self.once(&mut seen, e);
            match e.key {
                "description" => var.description = Some(e.value.to_string()),
                "enabled" => var.enabled = self.boolean(e),
                "lock-range" => var.lock_range = self.boolean(e),
                "range" => {
                    range_seen = true;
                    let w = words(e.value, e.value_at);
                    if w.len() != 2 {
                        self.error(
                            C::BadRange,
                            "expected `range: MIN MAX`",
                            self.value_range(e),
                            "two numbers",
                        );
                        continue;
                    }
                    let (lo, hi) = (self.num(w[0].0, w[0].1.clone()), self.num(w[1].0, w[1].1.clone()));
                    if let (Some(lo), Some(hi)) = (lo, hi) {
                        // An output's range may be one point (checked by `output`: only a
                        // weighted defuzzifier allows it, as MATLAB's Sugeno exports have it).
                        if lo > hi || (lo == hi && !output) || !lo.is_finite() || !hi.is_finite() {
                            self.error(
                                C::BadRange,
                                format!("range [{lo}, {hi}] is empty or not finite"),
                                self.value_range(e),
                                "min must be below max, both finite",
                            );
                        }
                        var.min = lo;
                        var.max = hi;
                    }
                }
                "term" => match self.term(e, output) {
                    Some((t, ts)) => {
                        if let (Some(ty), true) = (words(e.value, e.value_at).get(1), ts) {
                            parts.takagi_sugeno.push((self.span(ty.1.clone()), ty.0.to_string()));
                        }
                        var.terms.push(t);
                    }
                    // Reported; its name stays known so rules naming it add no second error.
                    None => var.terms.extend(placeholder(e.value, e.value_at, self.file)),
                },
                _ if output => parts.rest.push(i),
                _ => self.unknown_key(e, "InputVariable", &INPUT_KEYS),
            }
        }
        let broken = s.broken || self.unknown_keys(s, output);
        if !range_seen && !broken {
            self.error(
                C::BadRange,
                format!("`{}` has no `range:`", var.name),
                at.clone(),
                "declared without a range",
            );
        }
        // An input without terms is read by `Linear` and `Function` terms only (fuzzylite).
        if var.terms.is_empty() && output && !broken {
            self.error(C::BadRange, format!("`{}` has no terms", var.name), at, "declared without `term:`s");
        }
        parts.var = var;
        parts
    }

    /// A term, and whether it is a Takagi-Sugeno one.
    pub(super) fn term(&mut self, e: &Entry<'_>, output: bool) -> Option<(Term, bool)> {
        let w = words(e.value, e.value_at);
        if w.len() < 2 {
            self.error(
                C::BadTerm,
                "expected `term: NAME TYPE PARAMETERS`",
                self.value_range(e),
                "incomplete term",
            );
            return None;
        }
        let (name, name_at) = (w[0].0, w[0].1.clone());
        let (ty, ty_at) = (w[1].0, w[1].1.clone());
        if !crate::interop::text::is_identifier(name) {
            self.error(
                C::Syntax,
                format!("`{name}` is not a term name"),
                name_at.clone(),
                "letters, digits and `_` only",
            );
        }
        let span = Some(self.span(name_at.clone()));
        let rest = &w[2..];
        let params_at = rest.first().map_or(ty_at.end..ty_at.end, |f| f.1.start..rest[rest.len() - 1].1.end);
        let term = |shape: Shape, height: f64| Term { name: name.to_string(), span, shape, height };
        match ty {
            "Function" => {
                let text_at = w[2..].first().map_or(ty_at.end, |f| f.1.start);
                let formula = &e.value[text_at - e.value_at..];
                // An output's function may be a Takagi-Sugeno term reading the engine's variables.
                let variables = if output { &self.variables[..] } else { &[] };
                match expr::parse_reading(formula, text_at, false, variables) {
                    Ok(expr) => Some((term(Shape::Function { expr }, 1.0), false)),
                    Err((message, at)) => {
                        let code =
                            if message.contains("read only `x`") { C::Unsupported } else { C::BadParameter };
                        self.error(code, message, at, "in this formula");
                        None
                    }
                }
            }
            "Constant" | "Linear" if output => {
                let p = self.params(rest)?;
                if ty == "Constant" && p.len() != 1 {
                    let message = format!("`Constant` takes 1 parameter, found {}", p.len());
                    self.error(C::BadTerm, message, params_at, "parameters");
                    return None;
                }
                if ty == "Linear" && p.len() > self.input_count + 1 {
                    let message = super::super::text::linear_count("Linear", self.input_count, p.len());
                    self.error(C::BadTerm, message, params_at, "parameters");
                    return None;
                }
                if p.iter().any(|c| !c.is_finite()) {
                    self.error(
                        C::BadParameter,
                        format!("the parameters of `{ty}` must be finite"),
                        params_at,
                        "",
                    );
                    return None;
                }
                let shape = match ty {
                    "Constant" => Shape::Constant { value: p[0] },
                    _ => Shape::Linear { coefficients: p },
                };
                Some((term(shape, 1.0), true))
            }
            "Constant" => {
                let p = self.params(rest)?;
                if p.len() != 1 {
                    self.error(
                        C::BadTerm,
                        format!("`Constant` takes 1 parameter, found {}", p.len()),
                        params_at,
                        "parameters",
                    );
                    return None;
                }
                Some((term(Shape::Function { expr: MathExpr::Const(p[0]) }, 1.0), false))
            }
            "Linear" => {
                self.error(
                    C::Unsupported,
                    "`Linear` terms of input variables read other inputs; not supported",
                    ty_at,
                    "Linear term",
                );
                None
            }
            "Discrete" => {
                let p = self.params(rest)?;
                let (pairs, height) =
                    if p.len() % 2 == 1 { (&p[..p.len() - 1], p[p.len() - 1]) } else { (&p[..], 1.0) };
                if pairs.is_empty() {
                    self.error(
                        C::BadTerm,
                        "`Discrete` needs at least one `x y` pair",
                        params_at,
                        "no points",
                    );
                    return None;
                }
                let points: Vec<(f64, f64)> = pairs.chunks(2).map(|c| (c[0], c[1])).collect();
                if points.windows(2).any(|w| w[0].0 > w[1].0 || w[0].0.is_nan() || w[1].0.is_nan()) {
                    self.error(
                        C::BadParameter,
                        "the points of a `Discrete` term must be sorted by x",
                        params_at,
                        "not sorted",
                    );
                    return None;
                }
                if points.iter().any(|(x, y)| !x.is_finite() || !y.is_finite()) {
                    self.error(
                        C::BadParameter,
                        "the points of a `Discrete` term must be finite",
                        params_at,
                        "not finite",
                    );
                    return None;
                }
                Some((term(Shape::Points { points }, height), false))
            }
            _ => {
                let Some(n) = ShapeKind::of_fll(ty).map(|k| k.params.len()) else {
                    let mut d =
                        C::BadTerm.error(format!("unknown term type `{ty}`"), self.span(ty_at), "unknown");
                    d.help = did_you_mean(ty, all_term_types());
                    self.push(d);
                    return None;
                };
                let p = self.params(rest)?;
                if p.len() != n && p.len() != n + 1 {
                    let message = super::super::text::parameter_count(ty, n, p.len());
                    self.error(C::BadTerm, message, params_at, "parameters");
                    return None;
                }
                let height = if p.len() == n + 1 { p[n] } else { 1.0 };
                let shape = numeric_shape(ty, &p[..n])?;
                Some((term(shape, height), false))
            }
        }
    }

    pub(super) fn params(&mut self, rest: &[(&str, Range<usize>)]) -> Option<Vec<f64>> {
        let mut out = Vec::with_capacity(rest.len());
        let mut ok = true;
        for (w, at) in rest {
            match self.num(w, at.clone()) {
                Some(x) => out.push(x),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// An output variable, and whether it is left out (a Takagi-Sugeno or Tsukamoto output
    /// under [`ImportOptions::skip_takagi_sugeno`]).
    pub(super) fn output(&mut self, s: &Section<'_>) -> (Output, bool) {
        let parts = self.variable(s, true);
        let mut out = Output {
            var: parts.var,
            aggregation: None,
            defuzzifier: Defuzzifier {
                kind: FlatDefuzzifier::Centroid,
                resolution: self.default_resolution(),
                sampling: Sampling::Midpoint,
            },
            default: f64::NAN,
            lock_previous: false,
        };
        let mut ts = parts.takagi_sugeno;
        let mut weighted = None;
        let mut defuzzifier_seen = false;
        for &i in &parts.rest {
            let e = &s.entries[i];
            match e.key {
                "aggregation" | "accumulation" => out.aggregation = self.snorm(e),
                "default" => {
                    if let Some(x) = self.num(e.value, self.value_range(e)) {
                        out.default = x;
                    }
                }
                "lock-previous" => out.lock_previous = self.boolean(e),
                "lock-valid" => {
                    let _ = self.boolean(e); // fuzzylite 5: the same as lock-previous
                    out.lock_previous = e.value == "true";
                }
                "defuzzifier" => {
                    defuzzifier_seen = true;
                    match self.defuzzifier(e) {
                        Some(Ok(d)) => out.defuzzifier = d,
                        Some(Err((at, sum, ty))) => {
                            let word = e.value.split_whitespace().next().unwrap_or("").to_string();
                            ts.push((self.span(at), word));
                            weighted = Some((sum, ty));
                        }
                        None => {}
                    }
                }
                _ => self.unknown_key(e, "OutputVariable", &OUTPUT_KEYS[..9]),
            }
        }
        let system = match weighted {
            Some((sum, ty)) => {
                let kind = self.weighted_kind(&out, ty);
                out.defuzzifier.kind = if sum {
                    FlatDefuzzifier::WeightedSum(kind)
                } else {
                    FlatDefuzzifier::WeightedAverage(kind)
                };
                Some(kind)
            }
            None => {
                self.mamdani_terms(&out, &ts);
                None
            }
        };
        if system.is_none() && out.var.min == out.var.max {
            let at = out.var.span.map_or(s.header.line.clone(), |sp| sp.range());
            let message = format!("range [{0}, {0}] of `{1}` is one point", out.var.min, out.var.name);
            self.error(C::BadRange, message, at, "an integral defuzzifier needs a range");
        }
        let left_out = system.is_some() && self.options.skip_takagi_sugeno;
        if left_out {
            let mut what: Vec<String> = ts.iter().map(|(_, w)| format!("`{w}`")).collect();
            what.dedup();
            let message = format!(
                "output `{}` is {} ({}): left out",
                out.var.name,
                weighted_system(system.expect("weighted")),
                what.join(", ")
            );
            let mut d = C::TakagiSugeno.warning(message, ts[0].0, weighted_system(system.expect("weighted")));
            for (span, _) in &ts[1..] {
                d = d.with_label(*span, "");
            }
            self.push(d);
        }
        if !defuzzifier_seen && !s.broken && !self.unknown_keys(s, true) {
            let at = out.var.span.map_or(s.header.line.clone(), |sp| sp.range());
            self.error(
                C::MissingOperator,
                format!("`{}` has no `defuzzifier:`", out.var.name),
                at,
                "declared without a defuzzifier",
            );
        }
        (out, left_out)
    }

    /// The type of a weighted defuzzifier: as written, or (`Automatic`, `None`) Takagi-Sugeno
    /// when every term is `Constant`, `Linear` or `Function`, Tsukamoto when every term is
    /// monotonic. A Tsukamoto output's terms must be monotonic.
    fn weighted_kind(&mut self, out: &Output, ty: Option<Weighted>) -> Weighted {
        let terms = &out.var.terms;
        let sugeno = |t: &Term| {
            matches!(t.shape, Shape::Function { .. } | Shape::Constant { .. } | Shape::Linear { .. })
        };
        let kind = match ty.or_else(|| automatic(terms)) {
            Some(k) => k,
            None => {
                let (a, b) = (
                    terms.iter().find(|t| sugeno(t)).or(terms.first()),
                    terms.iter().find(|t| !sugeno(t) && !t.shape.is_monotonic()),
                );
                if let (Some(a), Some(b), Some(at)) = (a, b, b.and_then(|b| b.span)) {
                    let mut d = C::TakagiSugeno.error(
                        format!(
                            "`{}`: `Automatic` finds neither a Takagi-Sugeno output (every term `Constant`, `Linear` or `Function`) nor a Tsukamoto one (every term monotonic)",
                            out.var.name
                        ),
                        at,
                        "neither",
                    );
                    if let Some(first) = a.span.filter(|_| a.name != b.name) {
                        d = d.with_label(first, "");
                    }
                    d.help = Some(
                        "name the type: `WeightedAverage TakagiSugeno` or `WeightedAverage Tsukamoto`".into(),
                    );
                    self.push(d);
                }
                Weighted::TakagiSugeno
            }
        };
        if kind == Weighted::Tsukamoto {
            for t in terms.iter().filter(|t| !t.shape.is_monotonic()) {
                if let Some(at) = t.span {
                    let mut d = C::TakagiSugeno.error(
                        format!(
                            "`{}` is a Tsukamoto output: its term `{}` is not monotonic",
                            out.var.name, t.name
                        ),
                        at,
                        "not monotonic",
                    );
                    d.help =
                        Some("Tsukamoto inverts Ramp, Sigmoid, SShape, ZShape, Concave and Arc terms".into());
                    self.push(d);
                }
            }
        }
        kind
    }

    /// An output with an integral defuzzifier: no `Constant` or `Linear` terms (`ts`), and
    /// functions of `x` only.
    fn mamdani_terms(&mut self, out: &Output, ts: &[(Span, String)]) {
        if let Some((at, _)) = ts.first() {
            let mut what: Vec<String> = ts.iter().map(|(_, w)| format!("`{w}`")).collect();
            what.dedup();
            let mut d = C::TakagiSugeno.error(
                format!(
                    "output `{}` has Takagi-Sugeno terms ({}) but the integral defuzzifier `{}`",
                    out.var.name,
                    what.join(", "),
                    out.defuzzifier.kind.name()
                ),
                *at,
                "Takagi-Sugeno",
            );
            d.help = Some("Takagi-Sugeno outputs use `defuzzifier: WeightedAverage` or `WeightedSum`".into());
            self.push(d);
        }
        for t in &out.var.terms {
            let Shape::Function { expr } = &t.shape else { continue };
            let mut leaves = Vec::new();
            expr.leaves(&mut leaves);
            if let (true, Some(at)) = (leaves.iter().any(|l| *l != Leaf::X), t.span) {
                self.error(
                    C::Unsupported,
                    format!(
                        "`{}` reads the engine's variables: a `Function` of an output with an integral defuzzifier reads only `x`",
                        t.name
                    ),
                    at.range(),
                    "reads variables",
                );
            }
        }
    }

    /// Renumbers the variables output functions read once the outputs `dropped` are left out;
    /// reading a left-out output is an error.
    pub(super) fn renumber_outputs(&mut self, engine: &mut Engine, dropped: &[usize], first_output: usize) {
        let names = self.variables.clone();
        for o in &mut engine.outputs {
            for t in &mut o.var.terms {
                let Shape::Function { expr } = &mut t.shape else { continue };
                let mut gone = None;
                expr::renumber(expr, &mut |v| {
                    let v = v as usize;
                    if v < first_output {
                        return Some(v as u32);
                    }
                    let k = v - first_output;
                    if dropped.contains(&k) {
                        gone = Some(v);
                        return None;
                    }
                    Some((v - dropped.iter().filter(|d| **d < k).count()) as u32)
                });
                if let (Some(v), Some(at)) = (gone, t.span) {
                    let message = format!("`{}` reads `{}`, an output that is left out", t.name, names[v]);
                    self.error(C::TakagiSugeno, message, at.range(), "left out");
                }
            }
        }
    }

    pub(super) fn default_resolution(&self) -> u32 {
        match self.options.compat {
            Compat::Fuzzylite6 => 100,
            Compat::Fuzzylite8 => 1000,
        }
    }

    /// `Some(Err((at, sum, type)))`: a weighted defuzzifier there, `WeightedSum` or not, its
    /// type (`None`: `Automatic`).
    pub(super) fn defuzzifier(&mut self, e: &Entry<'_>) -> Option<Result<Defuzzifier, WeightedAt>> {
        let w = words(e.value, e.value_at);
        let Some((name, at)) = w.first().cloned() else {
            self.error(C::MissingOperator, "expected a defuzzifier", e.line.clone(), "empty");
            return None;
        };
        let kind = match (vocab::from_fll(vocab::DEFUZZIFIERS, name), name) {
            (Some(kind), _) => kind,
            (None, "WeightedAverage" | "WeightedSum") => {
                let sum = name == "WeightedSum";
                let ty = match w.get(1).map(|t| (t.0, t.1.clone())) {
                    None | Some(("Automatic", _)) => None,
                    Some(("TakagiSugeno", _)) => Some(Weighted::TakagiSugeno),
                    Some(("Tsukamoto", _)) => Some(Weighted::Tsukamoto),
                    Some((t, t_at)) => {
                        let mut d = C::BadOperator.error(
                            format!("unknown type `{t}` of `{name}`"),
                            self.span(t_at),
                            "unknown",
                        );
                        d.help = did_you_mean(t, ["Automatic", "TakagiSugeno", "Tsukamoto"]);
                        self.push(d);
                        return None;
                    }
                };
                if let Some((_, extra)) = w.get(2) {
                    self.error(
                        C::Syntax,
                        format!("expected `defuzzifier: {name} [TYPE]`"),
                        extra.clone(),
                        "unexpected",
                    );
                }
                return Some(Err((at, sum, ty)));
            }
            (None, "none") => {
                self.error(C::MissingOperator, "a Mamdani output needs a defuzzifier", at, "`none`");
                return None;
            }
            (None, _) => {
                let names = vocab::fll_names(vocab::DEFUZZIFIERS).chain(["WeightedAverage", "WeightedSum"]);
                let mut d =
                    C::BadOperator.error(format!("unknown defuzzifier `{name}`"), self.span(at), "unknown");
                d.help = did_you_mean(name, names);
                self.push(d);
                return None;
            }
        };
        let resolution = match w.get(1) {
            None => self.default_resolution(),
            Some((r, at)) => match r.parse::<u32>() {
                Ok(n) if (1..=10_000_000).contains(&n) => n,
                _ => {
                    self.error(
                        C::BadParameter,
                        format!("resolution `{r}` is not a whole number from 1 to 10000000"),
                        at.clone(),
                        "resolution",
                    );
                    return None;
                }
            },
        };
        if let Some((_, at)) = w.get(2) {
            self.error(
                C::Syntax,
                "expected `defuzzifier: NAME [RESOLUTION]`",
                at.start..w[w.len() - 1].1.end,
                "unexpected",
            );
        }
        Some(Ok(Defuzzifier { kind, resolution, sampling: Sampling::Midpoint }))
    }
}
