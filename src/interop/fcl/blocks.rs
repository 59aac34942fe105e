//! The blocks of a function block: declarations, `FUZZIFY`/`DEFUZZIFY` and their settings,
//! `RULEBLOCK`s.

use super::*;

impl<'t> Parser<'t, '_> {
    pub(super) fn file_(&mut self) {
        let mut blocks = 0;
        while self.pos < self.toks.len() {
            if self.at_kw("FUNCTION_BLOCK") {
                blocks += 1;
                let at = self.here();
                self.pos += 1;
                if blocks > 1 {
                    let d = C::Unsupported.warning(
                        "only the first FUNCTION_BLOCK of a file is read",
                        self.span(at),
                        "this one is skipped",
                    );
                    self.diags.push(d);
                    while self.pos < self.toks.len() && !self.at_kw("END_FUNCTION_BLOCK") {
                        self.pos += 1;
                    }
                    self.pos += 1;
                    continue;
                }
                if let Some((Tok::Word(w), _)) = self.toks.get(self.pos) {
                    if !is_keyword(w) {
                        self.name = w.to_string();
                        self.pos += 1;
                    }
                }
                self.function_block();
            } else {
                self.expected("`FUNCTION_BLOCK`");
                self.pos += 1;
                while self.pos < self.toks.len() && !self.at_kw("FUNCTION_BLOCK") {
                    self.pos += 1;
                }
            }
        }
        if blocks == 0 && !self.diags.has_errors() {
            self.error(C::Syntax, "no FUNCTION_BLOCK in the file", 0..0, "expected `FUNCTION_BLOCK`");
        }
    }

    pub(super) fn function_block(&mut self) {
        loop {
            let Some(t) = self.peek() else {
                self.expected("`END_FUNCTION_BLOCK`");
                return;
            };
            let upper = Self::keyword(t);
            match upper.as_str() {
                "END_FUNCTION_BLOCK" => {
                    self.pos += 1;
                    return;
                }
                "VAR_INPUT" | "VAR_OUTPUT" => {
                    self.pos += 1;
                    self.declarations(upper == "VAR_OUTPUT");
                }
                "FUZZIFY" | "DEFUZZIFY" => {
                    self.pos += 1;
                    self.fuzzify(upper == "DEFUZZIFY");
                }
                "RULEBLOCK" => {
                    self.pos += 1;
                    self.rule_block();
                }
                "FUNCTION_BLOCK" => {
                    self.expected("`END_FUNCTION_BLOCK`");
                    return;
                }
                _ => {
                    self.expected("`VAR_INPUT`, `VAR_OUTPUT`, `FUZZIFY`, `DEFUZZIFY`, `RULEBLOCK` or `END_FUNCTION_BLOCK`");
                    self.pos += 1;
                    self.recover();
                }
            }
        }
    }

    pub(super) fn range(&mut self) -> Option<(f64, f64, Range<usize>)> {
        // RANGE := ( a .. b ) ;
        let start = self.here().start;
        self.pos += 1;
        let ok = (self.eat(&Tok::Assign) || self.eat(&Tok::Colon)) && self.eat(&Tok::Open);
        let lo = if ok { self.number() } else { None };
        let dots = lo.is_some() && self.eat(&Tok::Dots);
        let hi = if dots { self.number() } else { None };
        if hi.is_none() || !self.eat(&Tok::Close) {
            self.expected("`RANGE := (MIN .. MAX)`");
            self.recover();
            return None;
        }
        let end = self.toks[self.pos - 1].1.end;
        self.semi();
        let (lo, hi) = (lo?, hi?);
        // One point is checked by `variable`: weighted outputs (fuzzylite's Sugeno exports) may.
        if lo > hi || !lo.is_finite() || !hi.is_finite() {
            self.error(
                C::BadRange,
                format!("range ({lo} .. {hi}) is empty or not finite"),
                start..end,
                "min must be below max",
            );
            return None;
        }
        Some((lo, hi, start..end))
    }

    pub(super) fn declarations(&mut self, output: bool) {
        loop {
            if self.at_kw("END_VAR") {
                self.pos += 1;
                return;
            }
            if self.at_kw("RANGE") {
                let r = self.range();
                let list = if output { &mut self.outputs } else { &mut self.inputs };
                if let (Some(r), Some(last)) = (r, list.last_mut()) {
                    last.range = Some(r);
                }
                continue;
            }
            let Some((name, at)) = self.word() else {
                self.expected("a variable declaration `NAME : REAL;` or `END_VAR`");
                if self.peek().is_none() {
                    return;
                }
                self.pos += 1;
                self.recover();
                continue;
            };
            if !self.eat(&Tok::Colon) || self.word().is_none() {
                self.expected(&format!("`{name} : REAL;`"));
                self.recover();
                continue;
            }
            self.semi();
            let exists =
                self.inputs.iter().chain(&self.outputs).find(|d| d.name == name).map(|d| d.span.clone());
            if let Some(first) = exists {
                let d = C::Duplicate
                    .error(format!("variable `{name}` is declared twice"), self.span(at), "again here")
                    .with_label(self.span(first), "first here");
                self.diags.push(d);
                continue;
            }
            let list = if output { &mut self.outputs } else { &mut self.inputs };
            list.push(Decl::new(name, at));
        }
    }

    pub(super) fn fuzzify(&mut self, output: bool) {
        let (block, end) = if output { ("DEFUZZIFY", "END_DEFUZZIFY") } else { ("FUZZIFY", "END_FUZZIFY") };
        let Some((name, at)) = self.word() else {
            self.expected(&format!("the name of the variable after `{block}`"));
            self.skip_to(end);
            return;
        };
        let (list, other) =
            if output { (&self.outputs, &self.inputs) } else { (&self.inputs, &self.outputs) };
        let index = list.iter().position(|d| d.name == name);
        let Some(index) = index else {
            let message = if other.iter().any(|d| d.name == name) {
                format!(
                    "`{name}` is declared in {}, not {}",
                    if output { "VAR_INPUT" } else { "VAR_OUTPUT" },
                    if output { "VAR_OUTPUT" } else { "VAR_INPUT" }
                )
            } else {
                format!("`{name}` is not declared in {}", if output { "VAR_OUTPUT" } else { "VAR_INPUT" })
            };
            let mut d = C::UnknownVariable.error(message, self.span(at), "not declared");
            d.help = did_you_mean(name, list.iter().map(|d| d.name.as_str()));
            self.diags.push(d);
            self.skip_to(end);
            return;
        };
        let mut decl = std::mem::replace(
            if output { &mut self.outputs[index] } else { &mut self.inputs[index] },
            Decl::new(name, at.clone()),
        );
        if decl.defined {
            self.error(C::Duplicate, format!("`{name}` is defined twice"), at, "second definition");
        }
        decl.defined = true;
        loop {
            let Some(t) = self.peek().cloned() else {
                self.expected(&format!("`{end}`"));
                break;
            };
            if kw(&t, end) {
                self.pos += 1;
                break;
            }
            let upper = Self::keyword(&t);
            match upper.as_str() {
                "TERM" => {
                    self.pos += 1;
                    let name = match self.toks.get(self.pos) {
                        Some((Tok::Word(w), r)) => Some((w.to_string(), r.clone())),
                        _ => None,
                    };
                    match self.term(&decl) {
                        Some(term) => decl.terms.push(term),
                        None => {
                            decl.bad_terms += 1;
                            // Reported; the name stays known so rules naming it add no error.
                            if let Some((name, r)) = name {
                                let span = Some(self.span(r));
                                decl.terms.push(Term {
                                    name,
                                    span,
                                    shape: Shape::Singleton { x: 0.0 },
                                    height: 1.0,
                                });
                            }
                        }
                    }
                }
                "RANGE" => {
                    if let Some(r) = self.range() {
                        decl.range = Some(r);
                    }
                }
                "METHOD" if output => {
                    let m_at = self.here();
                    decl.method_given = true;
                    self.pos += 1;
                    let ok = self.eat(&Tok::Colon) || self.eat(&Tok::Assign);
                    match (ok, self.word()) {
                        (true, Some((m, r))) => {
                            decl.method = self.method(m, r.clone()).map(|k| (k, m_at.start..r.end));
                            self.semi();
                        }
                        _ => {
                            self.expected("`METHOD : COG;` (COG, COGS, COA, LM, RM or MM)");
                            self.recover();
                        }
                    }
                }
                "DEFAULT" if output => {
                    self.pos += 1;
                    let ok = self.eat(&Tok::Assign) || self.eat(&Tok::Eq) || self.eat(&Tok::Colon);
                    if ok && self.at_kw("NC") {
                        self.pos += 1;
                        decl.lock_previous = true;
                        self.semi();
                    } else if let (true, Some(x)) = (ok, self.number()) {
                        decl.default = Some(x);
                        // fuzzylite writes `DEFAULT := VALUE | NC;` for a default and
                        // lock-previous.
                        if self.peek() == Some(&Tok::Other("|")) {
                            self.pos += 1;
                            if self.at_kw("NC") {
                                self.pos += 1;
                                decl.lock_previous = true;
                            } else {
                                self.expected("`NC` after `|`");
                            }
                        }
                        self.semi();
                    } else {
                        self.expected("`DEFAULT := VALUE;`, `DEFAULT := NC;` or `DEFAULT := VALUE | NC;`");
                        self.recover();
                    }
                }
                "ACCU" if output => {
                    let a_at = self.here();
                    self.pos += 1;
                    if let Some(s) = self.accu_setting() {
                        decl.accu = Some((s, a_at.start..self.toks[self.pos.saturating_sub(1)].1.end));
                    }
                }
                _ => {
                    let what = if output {
                        format!("`TERM`, `RANGE`, `METHOD`, `DEFAULT`, `ACCU` or `{end}`")
                    } else {
                        format!("`TERM`, `RANGE` or `{end}`")
                    };
                    self.expected(&what);
                    self.pos += 1;
                    self.recover();
                }
            }
        }
        let slot = if output { &mut self.outputs[index] } else { &mut self.inputs[index] };
        *slot = decl;
    }

    pub(super) fn skip_to(&mut self, end: &str) {
        while self.pos < self.toks.len() && !self.at_kw(end) && !self.at_kw("END_FUNCTION_BLOCK") {
            self.pos += 1;
        }
        if self.at_kw(end) {
            self.pos += 1;
        }
    }

    pub(super) fn method(&mut self, m: &str, at: Range<usize>) -> Option<FlatDefuzzifier> {
        if let Some(k) = vocab::from_fcl(vocab::DEFUZZIFIERS, m) {
            return Some(k);
        }
        if m.eq_ignore_ascii_case("COGF") {
            self.error(
                C::Unsupported,
                "`COGF` (center of gravity of function terms) is not supported",
                at,
                "unsupported",
            );
            return None;
        }
        let mut d =
            C::BadOperator.error(format!("unknown defuzzification method `{m}`"), self.span(at), "unknown");
        let methods: Vec<&str> = vocab::fcl_names(vocab::DEFUZZIFIERS).collect();
        d.help = Some(format!(
            "the methods are {} and {}",
            methods[..methods.len() - 1].join(", "),
            methods[methods.len() - 1]
        ));
        self.diags.push(d);
        None
    }

    /// `: NAME ;` after ACCU.
    pub(super) fn accu_setting(&mut self) -> Option<SNorm> {
        let ok = self.eat(&Tok::Colon) || self.eat(&Tok::Assign);
        let Some((name, at)) = self.word().filter(|_| ok) else {
            self.expected("`: NAME;`");
            self.recover();
            return None;
        };
        self.semi();
        match snorm(name) {
            Some(s) => Some(s),
            None => {
                let mut d = C::BadOperator.error(
                    format!("unknown accumulation method `{name}`"),
                    self.span(at),
                    "unknown",
                );
                d.help = Some("the accumulation methods are MAX, BSUM, NSUM, PROBOR (ASUM) and SUM".into());
                self.diags.push(d);
                None
            }
        }
    }

    pub(super) fn tnorm_setting(&mut self, what: &str) -> Option<TNorm> {
        self.operator_setting(what, tnorm, "the t-norms are MIN, PROD, BDIF, DMIN, NIPMIN and HAMACHER")
    }

    pub(super) fn or_setting(&mut self) -> Option<SNorm> {
        self.operator_setting(
            "OR",
            snorm,
            "the s-norms are MAX, ASUM (PROBOR), BSUM, DMAX, NIPMAX and EINSTEIN",
        )
    }

    /// Reads `: NAME;` and looks the name up, reporting an unknown one with `help`.
    pub(super) fn operator_setting<T>(
        &mut self,
        what: &str,
        lookup: fn(&str) -> Option<T>,
        help: &str,
    ) -> Option<T> {
        let ok = self.eat(&Tok::Colon) || self.eat(&Tok::Assign);
        let Some((name, at)) = self.word().filter(|_| ok) else {
            self.expected("`: NAME;`");
            self.recover();
            return None;
        };
        self.semi();
        let found = lookup(name);
        if found.is_none() {
            let mut d =
                C::BadOperator.error(format!("unknown {what} method `{name}`"), self.span(at), "unknown");
            d.help = Some(help.into());
            self.diags.push(d);
        }
        found
    }

    pub(super) fn rule_block(&mut self) {
        let start = self.here();
        let mut b = RawBlock {
            name: String::new(),
            span: start.clone(),
            and: None,
            or: None,
            act: None,
            accu: None,
            rules: Vec::new(),
        };
        if let Some((Tok::Word(w), r)) = self.toks.get(self.pos).cloned() {
            if !is_keyword(w) {
                b.name = w.to_string();
                b.span = r;
                self.pos += 1;
            }
        }
        loop {
            let Some(t) = self.peek().cloned() else {
                self.expected("`END_RULEBLOCK`");
                break;
            };
            let upper = Self::keyword(&t);
            match upper.as_str() {
                "END_RULEBLOCK" => {
                    self.pos += 1;
                    break;
                }
                "AND" => {
                    self.pos += 1;
                    if let Some(t) = self.tnorm_setting("AND") {
                        b.and = Some(t);
                    }
                }
                "OR" => {
                    self.pos += 1;
                    if let Some(s) = self.or_setting() {
                        b.or = Some(s);
                    }
                }
                "ACT" => {
                    self.pos += 1;
                    if let Some(t) = self.tnorm_setting("ACT") {
                        b.act = Some(t);
                    }
                }
                "ACCU" => {
                    let a_at = self.here();
                    self.pos += 1;
                    if let Some(s) = self.accu_setting() {
                        b.accu = Some((s, a_at.start..self.toks[self.pos - 1].1.end));
                    }
                }
                "RULE" => {
                    let line_start = self.here().start;
                    self.pos += 1;
                    // RULE n :
                    if matches!(self.peek(), Some(Tok::Num(_)) | Some(Tok::Word(_))) && !self.at_kw("IF") {
                        self.pos += 1;
                    }
                    if !self.eat(&Tok::Colon) {
                        self.expected("`RULE N : IF …`");
                        self.recover();
                        continue;
                    }
                    let first = self.pos;
                    while let Some(t) = self.peek() {
                        if *t == Tok::Semi {
                            self.pos += 1;
                            break;
                        }
                        if kw(t, "RULE") || kw(t, "END_RULEBLOCK") || kw(t, "END_FUNCTION_BLOCK") {
                            break;
                        }
                        self.pos += 1;
                    }
                    if self.pos == first {
                        self.expected("a rule `IF … THEN …`");
                        continue;
                    }
                    let (s, e) = (self.toks[first].1.start, self.toks[self.pos - 1].1.end);
                    b.rules.push(Raw { text: &self.text[s..e], at: s, line: line_start..e });
                }
                _ => {
                    self.expected("`AND`, `OR`, `ACT`, `ACCU`, `RULE` or `END_RULEBLOCK`");
                    self.pos += 1;
                    self.recover();
                }
            }
        }
        self.blocks.push(b);
    }
}
