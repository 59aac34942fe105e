//! Sarsa(λ) over one network per action (seed §6.4, table 6.4), with the eligibility-trace rule
//! chosen by [`TraceMode`].
//!
//! One step of an agent, in the order of Sutton & Barto's gradient-descent Sarsa(λ): having
//! chosen `a'` in `s'` (ε-greedy on the current Q), the TD error of the previous pair is
//! `δ = r + γ Q(s', a') − Q(s, a)` (`γ Q(s', a')` dropped when `s'` is terminal), every weight
//! moves by `Δw = α δ e + μ Δw_prev` (μ the momentum), the traces decay by `γ λ`, and the pair
//! `(s', a')` is marked in the traces (see [`TraceMode`]). `Q(s, a)` is the value computed when the
//! pair was marked, with the weights whose gradient the trace holds.
//!
//! The networks (and their momentum) are shared by all agents of a team (seed §6.4); traces are
//! per agent ([`Traces`]), since each agent's trajectory is its own. Nothing here draws random
//! numbers except [`Learner::choose`], from the generator it is given.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::net::{Net, hidden_units};

/// A trace whose magnitude falls below this is set to 0 (docs/rl.md, "Speed"). Traces decay by
/// γλ ≈ 0.25 per step, so one is cut about 16 steps after its pair was marked; its share of a
/// weight change is then below α · |δ| · 1e-10. Without the cut every trace would decay for ~500
/// steps into subnormal numbers, and every network would be updated at every step.
pub const TRACE_CUTOFF: f64 = 1e-10;

/// A momentum term whose magnitude falls below this is set to 0 (it shrinks by μ = 0.01 per step
/// once its network's traces are cut, so this takes a few steps).
pub const VELOCITY_CUTOFF: f64 = 1e-15;

/// How a trace over network weights is "replaced" (the seed says replacing traces; for a
/// network the rule is ours — docs/rl.md, "Traces").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
pub enum TraceMode {
    /// `e ← γλ e + ∇Q` for the taken action's network (the textbook rule for approximators).
    Accumulating,
    /// The default. The taken action's network: per weight, `e_i ← ∇_i` where `|∇_i| ≥ |γλ e_i|`,
    /// else the decayed trace — with one-hot inputs the first layer's gradient is non-zero only for
    /// the active state's weights, so this is the tabular "set the visited pair's trace" rule,
    /// and a trace never grows past the largest recent gradient (it does not accumulate). The other actions' networks: the
    /// first-layer traces fed by the state's active inputs are cleared (Sutton & Barto's optional
    /// "clear the other actions of this state"); their other traces only decay.
    Replacing,
    /// As `Replacing` for the taken network, but the other networks' traces are cleared entirely.
    ReplacingReset,
}

impl TraceMode {
    pub fn parse(s: &str) -> Result<TraceMode, String> {
        match s {
            "accumulating" => Ok(TraceMode::Accumulating),
            "replacing" => Ok(TraceMode::Replacing),
            "replacing-reset" => Ok(TraceMode::ReplacingReset),
            _ => Err(format!("unknown trace mode `{s}`: accumulating, replacing or replacing-reset")),
        }
    }
}

/// Learning parameters; the defaults are the seed's table 6.4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub alpha: f64,
    pub gamma: f64,
    pub lambda: f64,
    pub epsilon: f64,
    pub weight_range: f64,
    pub momentum: f64,
    /// Hidden units = ⌈`hidden_factor` × inputs⌉.
    pub hidden_factor: f64,
    pub traces: TraceMode,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            alpha: 0.01,
            gamma: 0.99,
            lambda: 0.25,
            epsilon: 0.01,
            weight_range: 0.25,
            momentum: 0.01,
            hidden_factor: 1.5,
            traces: TraceMode::Replacing,
        }
    }
}

/// The shared Q-networks and their momentum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Learner {
    pub params: Params,
    pub nets: Vec<Net>,
    /// The last weight change of each network (momentum).
    pub velocity: Vec<Vec<f64>>,
    /// Q-value updates made so far.
    pub updates: u64,
    /// Per network: some momentum term is non-zero (else, with no trace either, an update
    /// leaves it unchanged and is skipped).
    #[serde(default)]
    pub moving: Vec<bool>,
}

/// One agent's eligibility traces and its marked pair.
#[derive(Clone, Debug)]
pub struct Traces {
    pub e: Vec<Vec<f64>>,
    /// Per network: some trace is non-zero.
    pub live: Vec<bool>,
    /// `(action, Q(s, a))` of the marked pair, if any.
    pub marked: Option<(usize, f64)>,
    /// Per network, per first-layer column (input `i`, or `inputs` for the biases): some trace
    /// in the column may be non-zero. A column that is `false` holds only zeros (docs/rl.md,
    /// "Speed": with one-hot states the traces live in the few columns of recent states).
    cols: Vec<Vec<bool>>,
}

/// Scratch buffers, so that a step allocates nothing, and a cache of Q-values: the one-hot
/// states last for many steps while an update moves only the few networks with a trace, so
/// [`Learner::q_values`] recomputes only the networks [`Learner::learn`] moved or all of them
/// when the input changed. Pass a learner the same scratch for both calls.
#[derive(Clone, Debug)]
pub struct Scratch {
    act: Vec<f64>,
    grad: Vec<f64>,
    /// The input of the last [`Learner::q_values`] call and its non-zero entries.
    x: Vec<f64>,
    active: Vec<usize>,
    /// Per network: `q` holds its value at `x` with its current weights.
    fresh: Vec<bool>,
    /// Q of every action in the last [`Learner::q_values`] call.
    pub q: Vec<f64>,
    /// Per network, per first-layer column: some momentum term in the column may be non-zero
    /// (as [`Traces`]' columns; exact when the scratch is made, kept so by [`Learner::learn`]).
    vcols: Vec<Vec<bool>>,
    /// The columns [`Learner::learn`] visits in one network.
    visit: Vec<usize>,
}

impl Scratch {
    /// Makes `x` the current input (and its non-zero entries the active ones).
    fn set_input(&mut self, x: &[f64]) {
        if self.x != x {
            self.x.clear();
            self.x.extend_from_slice(x);
            self.active.clear();
            self.active.extend(x.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, _)| i));
            self.fresh.fill(false);
        }
    }
}

/// Whether some entry of first-layer column `c` of a network with `n` inputs is non-zero.
fn column_nonzero(values: &[f64], n: usize, h: usize, c: usize) -> bool {
    (0..h).any(|j| values[j * (n + 1) + c] != 0.0)
}

impl Learner {
    /// `actions` networks over `inputs` inputs, each seeded from its own stream of `seed`.
    pub fn new(inputs: usize, actions: usize, params: Params, seed: u64) -> Learner {
        let hidden = if params.hidden_factor == 1.5 {
            hidden_units(inputs)
        } else {
            ((inputs as f64 * params.hidden_factor).ceil() as usize).max(1)
        };
        let nets: Vec<Net> =
            (0..actions).map(|a| Net::seeded(inputs, hidden, params.weight_range, seed, a as u64)).collect();
        let velocity = nets.iter().map(|n| vec![0.0; n.weights.len()]).collect();
        let moving = vec![false; nets.len()];
        Learner { params, nets, velocity, updates: 0, moving }
    }

    /// Checks a learner read from a file fits `inputs` inputs and `actions` actions and is
    /// internally consistent (every network's shape, weight and momentum lengths), so that no
    /// evaluation can index out of range.
    pub fn validate(&self, inputs: usize, actions: usize) -> Result<(), String> {
        if self.nets.len() != actions || self.velocity.len() != actions {
            return Err(format!("{} networks for {actions} actions", self.nets.len()));
        }
        for (a, (n, v)) in self.nets.iter().zip(&self.velocity).enumerate() {
            let len = Net::len_for(n.inputs, n.hidden);
            if n.inputs != inputs || n.hidden == 0 || n.weights.len() != len || v.len() != len {
                return Err(format!(
                    "network {a} has {} inputs, {} hidden units and {} weights; {inputs} inputs expected",
                    n.inputs,
                    n.hidden,
                    n.weights.len()
                ));
            }
            if n.weights.iter().chain(v).any(|w| !w.is_finite()) {
                return Err(format!("network {a} has a weight that is not finite"));
            }
        }
        if !self.moving.is_empty() && self.moving.len() != actions {
            return Err("the momentum flags do not match the networks".into());
        }
        Ok(())
    }

    pub fn actions(&self) -> usize {
        self.nets.len()
    }

    pub fn inputs(&self) -> usize {
        self.nets.first().map_or(0, |n| n.inputs)
    }

    pub fn traces(&self) -> Traces {
        Traces {
            e: self.nets.iter().map(|n| vec![0.0; n.weights.len()]).collect(),
            live: vec![false; self.nets.len()],
            marked: None,
            cols: self.nets.iter().map(|n| vec![false; n.inputs + 1]).collect(),
        }
    }

    pub fn scratch(&self) -> Scratch {
        let (h, w) = self.nets.first().map_or((0, 0), |n| (n.hidden, n.weights.len()));
        let a = self.nets.len();
        Scratch {
            act: vec![0.0; h],
            grad: vec![0.0; w],
            x: Vec::new(),
            active: Vec::new(),
            fresh: vec![false; a],
            q: vec![0.0; a],
            vcols: self
                .nets
                .iter()
                .zip(&self.velocity)
                .map(|(net, v)| {
                    (0..=net.inputs).map(|c| column_nonzero(v, net.inputs, net.hidden, c)).collect()
                })
                .collect(),
            visit: Vec::new(),
        }
    }

    /// Q(x, a) for every action, into `scratch.q`.
    pub fn q_values(&self, x: &[f64], scratch: &mut Scratch) {
        scratch.set_input(x);
        for ((q, net), fresh) in scratch.q.iter_mut().zip(&self.nets).zip(&mut scratch.fresh) {
            if !*fresh {
                *q = net.forward_sparse(x, &scratch.active, &mut scratch.act);
                *fresh = true;
            }
        }
    }

    /// The greedy action of `q` (the lowest index among ties).
    pub fn greedy(q: &[f64]) -> usize {
        let mut best = 0;
        for (a, v) in q.iter().enumerate() {
            if *v > q[best] {
                best = a;
            }
        }
        best
    }

    /// ε-greedy on `q`: with probability ε a uniformly random action, else the greedy one.
    pub fn choose(&self, q: &[f64], rng: &mut ChaCha8Rng) -> usize {
        if self.params.epsilon > 0.0 && rng.random::<f64>() < self.params.epsilon {
            rng.random_range(0..q.len())
        } else {
            Learner::greedy(q)
        }
    }

    /// Learns from the marked pair: `r` was received after it, and `next` is `Some(Q(s', a'))`
    /// unless `s'` is terminal. Decays the traces. No-op when no pair is marked. Marks the
    /// networks it moves as stale in `scratch`'s Q cache.
    ///
    /// `share` scales the step size: a team's agents all update the one shared set of networks
    /// at every step, so each update takes `1 / agents` of α and a team step moves the weights
    /// about as far as one agent's step would (1 for a single agent: the same bits as α alone).
    pub fn learn(
        &mut self,
        traces: &mut Traces,
        r: f64,
        next: Option<f64>,
        share: f64,
        scratch: &mut Scratch,
    ) {
        let Some((_, q_sa)) = traces.marked.take() else { return };
        let p = &self.params;
        let delta = r + next.map_or(0.0, |q| p.gamma * q) - q_sa;
        let (step, mu, decay) = (p.alpha * share * delta, p.momentum, p.gamma * p.lambda);
        if self.moving.len() != self.nets.len() {
            self.moving = vec![true; self.nets.len()];
        }
        // Only the columns whose traces or momentum may be non-zero move (the others would add
        // 0 to every weight there and keep 0): the same bits as sweeping every weight. A
        // non-finite step would turn those zeros into NaN, so it sweeps everything.
        let every = !step.is_finite();
        let nets = self.nets.iter_mut().zip(&mut self.velocity).zip(&mut traces.e);
        for (b, ((net, vel), e)) in nets.enumerate() {
            if !traces.live[b] && !self.moving[b] {
                continue; // every trace and momentum term is 0: the weights would not move
            }
            let (n, h) = (net.inputs, net.hidden);
            let (tcols, vcols) = (&mut traces.cols[b], &mut scratch.vcols[b]);
            scratch.visit.clear();
            scratch.visit.extend((0..=n).filter(|&c| every || tcols[c] || vcols[c]));
            let update = |w: &mut f64, v: &mut f64, e: &mut f64| {
                let dw = step * *e + mu * *v;
                *w += dw;
                *v = if dw.abs() < VELOCITY_CUTOFF { 0.0 } else { dw };
                *e = if (*e * decay).abs() < TRACE_CUTOFF { 0.0 } else { *e * decay };
            };
            let k = n + 1;
            let rows = net.weights[..h * k]
                .chunks_exact_mut(k)
                .zip(vel.chunks_exact_mut(k))
                .zip(e.chunks_exact_mut(k));
            for ((wr, vr), er) in rows {
                for &c in &scratch.visit {
                    update(&mut wr[c], &mut vr[c], &mut er[c]);
                }
            }
            let (mut live, mut moving) = (false, false);
            for &c in &scratch.visit {
                // Usually decided by the first row: a live column's traces are rarely 0.
                (tcols[c], vcols[c]) = (column_nonzero(e, n, h, c), column_nonzero(vel, n, h, c));
                (live, moving) = (live || tcols[c], moving || vcols[c]);
            }
            let out = h * k..Net::len_for(n, h);
            for ((w, v), e) in net.weights[out.clone()].iter_mut().zip(&mut vel[out.clone()]).zip(&mut e[out])
            {
                update(w, v, e);
                (live, moving) = (live || *e != 0.0, moving || *v != 0.0);
            }
            traces.live[b] = live;
            self.moving[b] = moving;
            if let Some(f) = scratch.fresh.get_mut(b) {
                *f = false;
            }
        }
        self.updates += 1;
    }

    /// Marks `(x, a)` in `traces` by the trace rule; remembers Q(x, a) for the next TD error.
    pub fn mark(&self, traces: &mut Traces, x: &[f64], a: usize, scratch: &mut Scratch) {
        scratch.set_input(x);
        let net = &self.nets[a];
        let q = net.gradient(x, &scratch.active, &mut scratch.act, &mut scratch.grad);
        let mode = self.params.traces;
        let (n, h) = (net.inputs, net.hidden);
        // The gradient is 0 outside the active columns, the biases and the output layer, and a 0
        // leaves a trace as it is under both rules: only those entries change.
        let active = &scratch.active;
        for (b, e) in traces.e.iter_mut().enumerate() {
            if b == a {
                let grad = &scratch.grad;
                let mut set = |k: usize| match mode {
                    TraceMode::Accumulating => e[k] += grad[k],
                    TraceMode::Replacing | TraceMode::ReplacingReset => {
                        if grad[k].abs() >= e[k].abs() {
                            e[k] = grad[k];
                        }
                    }
                };
                for j in 0..h {
                    for &i in active.iter().chain(&[n]) {
                        set(j * (n + 1) + i);
                    }
                }
                for k in h * (n + 1)..Net::len_for(n, h) {
                    set(k);
                }
                for &i in active.iter().chain(&[n]) {
                    traces.cols[b][i] = true;
                }
                traces.live[b] = true;
            } else if traces.live[b] {
                match mode {
                    TraceMode::Accumulating => {}
                    TraceMode::Replacing => {
                        let other = &self.nets[b];
                        for &i in active {
                            for j in 0..other.hidden {
                                e[other.input_weight(j, i)] = 0.0;
                            }
                            traces.cols[b][i] = false;
                        }
                    }
                    TraceMode::ReplacingReset => {
                        e.fill(0.0);
                        traces.cols[b].fill(false);
                        traces.live[b] = false;
                    }
                }
            }
        }
        traces.marked = Some((a, q));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// One update by hand: a 1-input network (2 hidden units), two actions, accumulating traces.
    #[test]
    fn one_update_matches_a_hand_computed_step() {
        let params = Params { traces: TraceMode::Accumulating, momentum: 0.5, ..Params::default() };
        let mut l = Learner::new(1, 2, params, 3);
        // Fix the weights: hidden j = σ(w_j x + b_j), Q = v·h + c.
        l.nets[0].weights = vec![0.5, 0.0, -0.5, 0.0, 1.0, 2.0, 0.25];
        assert_eq!(l.nets[0].hidden, 2);
        let before1 = l.nets[1].weights.clone();
        let mut tr = l.traces();
        let mut s = l.scratch();
        l.mark(&mut tr, &[2.0], 0, &mut s);
        // h1 = σ(1) = 0.7310585786, h2 = σ(-1) = 0.2689414214; Q = 0.7310585786 + 2·0.2689414214
        // + 0.25 = 1.5189414214.
        let (h1, h2) = (1.0 / (1.0 + (-1.0f64).exp()), 1.0 / (1.0 + 1.0f64.exp()));
        let q = h1 + 2.0 * h2 + 0.25;
        assert!((tr.marked.unwrap().1 - q).abs() < 1e-12);
        // r = 1, Q(s', a') = 0.5: δ = 1 + 0.99·0.5 − Q.
        let delta = 1.0 + 0.99 * 0.5 - q;
        l.learn(&mut tr, 1.0, Some(0.5), 1.0, &mut s);
        // ∂Q/∂w1 = v1 h1 (1 − h1) x, ∂Q/∂b1 = v1 h1 (1 − h1), ∂Q/∂v1 = h1, ∂Q/∂c = 1.
        let g = [
            h1 * (1.0 - h1) * 2.0,
            h1 * (1.0 - h1),
            2.0 * h2 * (1.0 - h2) * 2.0,
            2.0 * h2 * (1.0 - h2),
            h1,
            h2,
            1.0,
        ];
        let start = [0.5, 0.0, -0.5, 0.0, 1.0, 2.0, 0.25];
        for k in 0..7 {
            let want = start[k] + 0.01 * delta * g[k];
            assert!((l.nets[0].weights[k] - want).abs() < 1e-12, "weight {k}");
            assert!((l.velocity[0][k] - 0.01 * delta * g[k]).abs() < 1e-12);
            assert!((tr.e[0][k] - 0.99 * 0.25 * g[k]).abs() < 1e-12, "trace {k} decays by γλ");
        }
        assert_eq!(l.nets[1].weights, before1, "a network without trace does not move");
        assert_eq!(l.updates, 1);
        // A second update with no marked pair is a no-op; momentum carries the next change.
        l.learn(&mut tr, 5.0, None, 1.0, &mut s);
        assert_eq!(l.updates, 1);
        tr.marked = Some((0, 0.0));
        l.learn(&mut tr, 0.0, None, 1.0, &mut s);
        let dw0 = 0.01 * delta * g[6];
        assert!((l.velocity[0][6] - 0.5 * dw0).abs() < 1e-12, "δ = 0: only momentum moves");
    }

    #[test]
    fn replacing_traces_do_not_accumulate() {
        // α = 0 keeps the network fixed; γλ = 1 keeps traces undecayed: revisiting a pair five
        // times leaves its trace at the gradient (accumulating traces would hold five times it).
        let params = Params { alpha: 0.0, gamma: 1.0, lambda: 1.0, ..Params::default() };
        let mut l = Learner::new(2, 2, params, 1);
        let (mut tr, mut s) = (l.traces(), l.scratch());
        for _ in 0..5 {
            l.mark(&mut tr, &[1.0, 0.0], 0, &mut s);
            l.learn(&mut tr, 0.0, Some(0.0), 1.0, &mut s);
        }
        let mut g = vec![0.0; l.nets[0].weights.len()];
        let mut act = vec![0.0; l.nets[0].hidden];
        l.nets[0].gradient(&[1.0, 0.0], &[0], &mut act, &mut g);
        for (e, g) in tr.e[0].iter().zip(&g) {
            assert!((e - g).abs() < 1e-15, "{e} vs {g}");
        }
        // Marking action 1 in the same state clears action 0's traces from input 0.
        l.mark(&mut tr, &[1.0, 0.0], 1, &mut s);
        let n = &l.nets[0];
        for j in 0..n.hidden {
            assert_eq!(tr.e[0][n.input_weight(j, 0)], 0.0);
        }
    }

    /// The dense rule of the module doc, every weight every time (the reference the sparse
    /// `learn` and `mark` must equal bit for bit).
    fn dense_step(
        l: &mut Learner,
        e: &mut [Vec<f64>],
        marked: &mut Option<(usize, f64)>,
        r: f64,
        next: Option<f64>,
    ) {
        let Some((_, q_sa)) = marked.take() else { return };
        let p = l.params.clone();
        let delta = r + next.map_or(0.0, |q| p.gamma * q) - q_sa;
        for ((net, vel), e) in l.nets.iter_mut().zip(&mut l.velocity).zip(e.iter_mut()) {
            for ((w, v), ei) in net.weights.iter_mut().zip(vel.iter_mut()).zip(e.iter_mut()) {
                let dw = p.alpha * delta * *ei + p.momentum * *v;
                *w += dw;
                *v = if dw.abs() < VELOCITY_CUTOFF { 0.0 } else { dw };
                *ei = if (*ei * p.gamma * p.lambda).abs() < TRACE_CUTOFF {
                    0.0
                } else {
                    *ei * p.gamma * p.lambda
                };
            }
        }
    }

    fn dense_mark(l: &Learner, e: &mut [Vec<f64>], x: &[f64], a: usize) -> f64 {
        let net = &l.nets[a];
        let (mut act, mut g) = (vec![0.0; net.hidden], vec![0.0; net.weights.len()]);
        let all: Vec<usize> = (0..x.len()).collect();
        let q = net.gradient(x, &all, &mut act, &mut g);
        for (ei, g) in e[a].iter_mut().zip(&g) {
            if g.abs() >= ei.abs() {
                *ei = *g;
            }
        }
        for (b, eb) in e.iter_mut().enumerate().filter(|(b, _)| *b != a) {
            for (i, _) in x.iter().enumerate().filter(|(_, xi)| **xi != 0.0) {
                for j in 0..l.nets[b].hidden {
                    eb[l.nets[b].input_weight(j, i)] = 0.0;
                }
            }
        }
        q
    }

    /// Sparse `learn`/`mark` (only the columns with live traces or momentum) against the dense
    /// rule: three agents sharing the networks, one-hot states of two variables, random actions
    /// and rewards; weights and momentum agree bit for bit at every step, traces in value.
    #[test]
    fn sparse_updates_equal_dense_ones() {
        let mut sparse = Learner::new(8, 3, Params::default(), 11);
        let mut dense = sparse.clone();
        let mut s = sparse.scratch();
        let mut tr: Vec<Traces> = (0..3).map(|_| sparse.traces()).collect();
        type Dense = (Vec<Vec<f64>>, Option<(usize, f64)>); // traces, marked pair
        let mut de: Vec<Dense> = (0..3).map(|_| (sparse.traces().e, None)).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for step in 0..600 {
            let i = step % 3;
            let x: Vec<f64> =
                (0..8)
                    .map(|k| {
                        if k == rng.random_range(0..4) || k == 4 + rng.random_range(0..4) { 1.0 } else { 0.0 }
                    })
                    .collect();
            let (a, r, next) =
                (rng.random_range(0..3), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            sparse.learn(&mut tr[i], r, Some(next), 1.0, &mut s);
            sparse.mark(&mut tr[i], &x, a, &mut s);
            let (e, marked) = &mut de[i];
            dense_step(&mut dense, e, marked, r, Some(next));
            *marked = Some((a, dense_mark(&dense, e, &x, a)));
            for b in 0..3 {
                let bits = |v: &[f64]| v.iter().map(|w| w.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&sparse.nets[b].weights), bits(&dense.nets[b].weights), "step {step}");
                assert_eq!(bits(&sparse.velocity[b]), bits(&dense.velocity[b]), "step {step}");
                // Traces by value: the dense rule writes −0 where the gradient is −0; the next
                // update turns either zero into +0 and moves no weight by it (the bits above).
                assert_eq!(tr[i].e[b], de[i].0[b], "step {step}");
            }
            assert_eq!(tr[i].marked, de[i].1);
        }
    }

    /// The Q cache and the sparse forward pass change nothing: over a random walk of states,
    /// actions and rewards, the cached Q-values equal a fresh dense computation bit for bit.
    #[test]
    fn cached_q_values_equal_fresh_ones() {
        let mut l = Learner::new(6, 4, Params::default(), 5);
        let (mut tr, mut s) = (l.traces(), l.scratch());
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut act = vec![0.0; l.nets[0].hidden];
        for step in 0..400 {
            let k = if step % 7 < 4 { 1 } else { rng.random_range(0..6) }; // states repeat
            let x: Vec<f64> = (0..6).map(|i| if i == k || i == 5 { 1.0 } else { 0.0 }).collect();
            l.q_values(&x, &mut s);
            for (a, q) in s.q.iter().enumerate() {
                assert_eq!(q.to_bits(), l.nets[a].forward(&x, &mut act).to_bits(), "step {step}");
            }
            let a = l.choose(&s.q, &mut rng);
            let next = s.q[a];
            l.learn(&mut tr, rng.random_range(-1.0..1.0), Some(next), 1.0, &mut s);
            l.mark(&mut tr, &x, a, &mut s);
        }
    }
}
