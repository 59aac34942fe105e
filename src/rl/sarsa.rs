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

/// How a trace over network weights is "replaced" (the seed says replacing traces; for a
/// network the rule is ours — docs/rl.md, "Traces").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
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
}

/// One agent's eligibility traces and its marked pair.
#[derive(Clone, Debug)]
pub struct Traces {
    pub e: Vec<Vec<f64>>,
    /// `(action, Q(s, a))` of the marked pair, if any.
    pub marked: Option<(usize, f64)>,
}

/// Scratch buffers, so that a step allocates nothing.
#[derive(Clone, Debug)]
pub struct Scratch {
    act: Vec<f64>,
    grad: Vec<f64>,
    /// Q of every action in the last [`Learner::q_values`] call.
    pub q: Vec<f64>,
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
        Learner { params, nets, velocity, updates: 0 }
    }

    pub fn actions(&self) -> usize {
        self.nets.len()
    }

    pub fn inputs(&self) -> usize {
        self.nets.first().map_or(0, |n| n.inputs)
    }

    pub fn traces(&self) -> Traces {
        Traces { e: self.nets.iter().map(|n| vec![0.0; n.weights.len()]).collect(), marked: None }
    }

    pub fn scratch(&self) -> Scratch {
        let (h, w) = self.nets.first().map_or((0, 0), |n| (n.hidden, n.weights.len()));
        Scratch { act: vec![0.0; h], grad: vec![0.0; w], q: vec![0.0; self.nets.len()] }
    }

    /// Q(x, a) for every action, into `scratch.q`.
    pub fn q_values(&self, x: &[f64], scratch: &mut Scratch) {
        for (q, net) in scratch.q.iter_mut().zip(&self.nets) {
            *q = net.forward(x, &mut scratch.act);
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
    /// unless `s'` is terminal. Decays the traces. No-op when no pair is marked.
    pub fn learn(&mut self, traces: &mut Traces, r: f64, next: Option<f64>) {
        let Some((_, q_sa)) = traces.marked.take() else { return };
        let p = &self.params;
        let delta = r + next.map_or(0.0, |q| p.gamma * q) - q_sa;
        let (step, mu, decay) = (p.alpha * delta, p.momentum, p.gamma * p.lambda);
        for ((net, vel), e) in self.nets.iter_mut().zip(&mut self.velocity).zip(&mut traces.e) {
            for ((w, v), ei) in net.weights.iter_mut().zip(vel.iter_mut()).zip(e.iter_mut()) {
                let dw = step * *ei + mu * *v;
                *w += dw;
                *v = dw;
                *ei *= decay;
            }
        }
        self.updates += 1;
    }

    /// Marks `(x, a)` in `traces` by the trace rule; remembers Q(x, a) for the next TD error.
    pub fn mark(&self, traces: &mut Traces, x: &[f64], a: usize, scratch: &mut Scratch) {
        let net = &self.nets[a];
        let q = net.gradient(x, &mut scratch.act, &mut scratch.grad);
        let mode = self.params.traces;
        for (b, e) in traces.e.iter_mut().enumerate() {
            if b == a {
                match mode {
                    TraceMode::Accumulating => {
                        for (ei, g) in e.iter_mut().zip(&scratch.grad) {
                            *ei += g;
                        }
                    }
                    TraceMode::Replacing | TraceMode::ReplacingReset => {
                        for (ei, g) in e.iter_mut().zip(&scratch.grad) {
                            if g.abs() >= ei.abs() {
                                *ei = *g;
                            }
                        }
                    }
                }
            } else {
                match mode {
                    TraceMode::Accumulating => {}
                    TraceMode::Replacing => {
                        let other = &self.nets[b];
                        for (i, xi) in x.iter().enumerate() {
                            if *xi != 0.0 {
                                for j in 0..other.hidden {
                                    e[other.input_weight(j, i)] = 0.0;
                                }
                            }
                        }
                    }
                    TraceMode::ReplacingReset => e.fill(0.0),
                }
            }
        }
        traces.marked = Some((a, q));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        l.learn(&mut tr, 1.0, Some(0.5));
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
        l.learn(&mut tr, 5.0, None);
        assert_eq!(l.updates, 1);
        tr.marked = Some((0, 0.0));
        l.learn(&mut tr, 0.0, None);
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
            l.learn(&mut tr, 0.0, Some(0.0));
        }
        let mut g = vec![0.0; l.nets[0].weights.len()];
        let mut act = vec![0.0; l.nets[0].hidden];
        l.nets[0].gradient(&[1.0, 0.0], &mut act, &mut g);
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
}
