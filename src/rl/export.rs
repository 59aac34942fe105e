//! A learned policy made readable: the greedy action in every discrete state, as the crisp tables
//! of seed appendix D, and (composite RL) as `.fzb` rules — one rule per state, `if` the level's
//! variables are the state's terms `then` the children get the chosen DOA terms — that replace
//! the composite's level ruleset and run in `fzb score`.
//!
//! A discrete state is one term per state variable (the [`Encoding::Terms`] view); with the other
//! encodings the state is the terms' peak points. The rules keep the table crisp with the
//! ruleset's operators: `activation = highest` fires only the rule of highest activation, and under
//! the `product` conjunction that is the rule of each variable's highest-membership term (the
//! product of the maxima is the largest product; ties go to the earliest rule, i.e. the first
//! term, as [`StateVar::term_of`] breaks them); the one firing rule's Larsen-scaled term
//! defuzzifies by `center_of_sums` (exact from the term's moments) to its centroid, the DOA the
//! learner writes. So the `.fzb` behavior is the crisp policy, up to rounding of that centroid
//! (tests/rl.rs compares motor outputs at random readings, tests/rl_cli.rs the outcomes of a
//! run's episodes).

use super::problem::{Encoding, Problem, StateVar};
use super::sarsa::Learner;
use crate::chart::{Chart, Series};

/// Tables beyond this many rows are refused.
pub const MAX_ROWS: usize = 200_000;

/// One row: the term of each state variable and the chosen term of each target.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub state: Vec<usize>,
    pub action: usize,
}

/// A point where term `k` of `s` is (nearly) maximal: its centroid-free peak, found by sampling.
fn representative(s: &StateVar, k: usize) -> f64 {
    let n = 400;
    let mut best = (s.min, f64::NEG_INFINITY);
    for i in 0..=n {
        let x = s.min + (s.max - s.min) * i as f64 / n as f64;
        let m = s.terms[k].membership(x);
        if m > best.1 + 1e-12 {
            best = (x, m);
        }
    }
    best.0
}

/// The greedy action in every discrete state of a single-state-space problem (composite or
/// monolithic RL; modular RL sums its modules, whose states are all sub-states of the joint one).
pub fn table(problem: &Problem, learners: &[Learner]) -> Result<Vec<Row>, String> {
    // The joint state: every module's variables, once.
    let mut vars: Vec<&StateVar> = Vec::new();
    for m in &problem.modules {
        for s in &m.state {
            if !vars.iter().any(|v| v.var == s.var) {
                vars.push(s);
            }
        }
    }
    let rows = vars.iter().try_fold(1usize, |n, v| n.checked_mul(v.terms.len().max(1)));
    if rows.is_none_or(|r| r > MAX_ROWS) {
        return Err(format!("the state space has more than {MAX_ROWS} states; no table"));
    }
    let points: Vec<Vec<f64>> =
        vars.iter().map(|v| (0..v.terms.len()).map(|k| representative(v, k)).collect()).collect();
    let nvars = problem.plan.variables.len();
    let mut values = vec![0.0; nvars];
    let mut out = Vec::new();
    let mut idx = vec![0usize; vars.len()];
    let mut features = Vec::new();
    let mut sum = vec![0.0; problem.actions.len()];
    let mut scratch: Vec<_> = learners.iter().map(Learner::scratch).collect();
    loop {
        for (v, (&k, p)) in vars.iter().zip(idx.iter().zip(&points)) {
            values[v.var as usize] = p[k];
        }
        sum.fill(0.0);
        for ((m, l), s) in problem.modules.iter().zip(learners).zip(&mut scratch) {
            m.encode(&values, problem.encoding, &mut features);
            if problem.encoding == Encoding::Terms {
                // Exactly the state's one-hot terms (a peak may tie with a neighbour).
                features.clear();
                for st in &m.state {
                    let k = idx[vars.iter().position(|v| v.var == st.var).expect("collected above")];
                    features.extend((0..st.terms.len()).map(|i| if i == k { 1.0 } else { 0.0 }));
                }
            }
            l.q_values(&features, s);
            for (t, q) in sum.iter_mut().zip(&s.q) {
                *t += q;
            }
        }
        out.push(Row { state: idx.clone(), action: Learner::greedy(&sum) });
        // Next state: the last variable varies fastest.
        let mut d = vars.len();
        loop {
            if d == 0 {
                return Ok(out);
            }
            d -= 1;
            idx[d] += 1;
            if idx[d] < vars[d].terms.len() {
                break;
            }
            idx[d] = 0;
        }
    }
}

fn joint_vars(problem: &Problem) -> Vec<&StateVar> {
    let mut vars: Vec<&StateVar> = Vec::new();
    for m in &problem.modules {
        for s in &m.state {
            if !vars.iter().any(|v| v.var == s.var) {
                vars.push(s);
            }
        }
    }
    vars
}

/// The table as CSV: a column per state variable, then per target (term names).
pub fn csv(problem: &Problem, rows: &[Row]) -> String {
    let vars = joint_vars(problem);
    let mut head: Vec<String> = vars.iter().map(|v| v.name.clone()).collect();
    head.extend(problem.targets.iter().map(|t| t.name.clone()));
    let mut s = head.join(",") + "\n";
    for r in rows {
        let mut cells: Vec<&str> =
            vars.iter().zip(&r.state).map(|(v, k)| v.terms[*k].name.as_str()).collect();
        for (t, term) in problem.targets.iter().zip(&problem.actions[r.action]) {
            cells.push(&t.terms[*term as usize]);
        }
        s += &(cells.join(",") + "\n");
    }
    s
}

/// The table as `.fzb` rule text for the composite's level (composite RL).
pub fn rules(problem: &Problem, rows: &[Row]) -> String {
    let vars = joint_vars(problem);
    // The operators that make the table crisp (module doc).
    let mut s = String::from(
        "operators {\n    conjunction = product;\n    implication = product;\n    defuzzifier = center_of_sums;\n    activation = highest;\n}\n",
    );
    for r in rows {
        let ante: Vec<String> =
            vars.iter().zip(&r.state).map(|(v, k)| format!("{} is {}", v.name, v.terms[*k].name)).collect();
        let cons: Vec<String> = problem
            .targets
            .iter()
            .zip(&problem.actions[r.action])
            .map(|(t, term)| format!("{} is {}", t.name, t.terms[*term as usize]))
            .collect();
        s += &format!("if {} then {};\n", ante.join(" and "), cons.join(" and "));
    }
    s
}

/// The learning curve (updates → mean reward) as an SVG: validation and training.
pub fn svg(curve: &[super::Point], title: &str) -> String {
    let line = |f: fn(&super::Point) -> f64| curve.iter().map(|p| (p.updates as f64, f(p))).collect();
    Chart {
        title: title.into(),
        x_label: "Q-value updates".into(),
        y_label: "mean reward per episode".into(),
        log_x: false,
        series: vec![
            Series::new("training (exploring)", "#aec7e8", line(|p| p.train)),
            Series::new("validation (greedy)", "#d62728", line(|p| p.validation)),
        ],
    }
    .svg()
}
