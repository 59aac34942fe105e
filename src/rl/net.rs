//! The Q-value approximator of seed §6.4 and table 6.4: a feed-forward network with one hidden
//! layer of logistic units (1.5 × inputs, rounded up) and one linear output, weights initialised
//! uniformly in ±0.25.
//!
//! Weights live in one flat vector so that eligibility traces and momentum are plain vectors of
//! the same length (see `sarsa.rs`). Layout: for each hidden unit `j`, its `n` input weights then
//! its bias; then the `h` output weights, then the output bias. No allocation per evaluation:
//! callers pass the hidden-activation buffer.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One network: `inputs → hidden (logistic) → 1 (linear)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Net {
    pub inputs: usize,
    pub hidden: usize,
    pub weights: Vec<f64>,
}

/// Hidden units for `inputs` inputs: ⌈1.5 n⌉, at least one (seed table 6.4).
pub fn hidden_units(inputs: usize) -> usize {
    (inputs * 3).div_ceil(2).max(1)
}

fn logistic(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Net {
    /// Number of weights (biases included) of a network of this shape.
    pub fn len_for(inputs: usize, hidden: usize) -> usize {
        hidden * (inputs + 1) + hidden + 1
    }

    /// A network with weights uniform in `[-range, range]`.
    pub fn new(inputs: usize, hidden: usize, range: f64, rng: &mut ChaCha8Rng) -> Net {
        let weights = (0..Net::len_for(inputs, hidden)).map(|_| rng.random_range(-range..=range)).collect();
        Net { inputs, hidden, weights }
    }

    /// A network with every weight drawn from its own stream (`seed`, `index`), so that adding
    /// actions does not change the other networks.
    pub fn seeded(inputs: usize, hidden: usize, range: f64, seed: u64, index: u64) -> Net {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        Net::new(inputs, hidden, range, &mut rng)
    }

    /// Q(x); `act` receives the hidden activations (length `hidden`).
    pub fn forward(&self, x: &[f64], act: &mut [f64]) -> f64 {
        let (n, h) = (self.inputs, self.hidden);
        let w = &self.weights;
        for (j, a) in act.iter_mut().enumerate().take(h) {
            let row = &w[j * (n + 1)..(j + 1) * (n + 1)];
            let mut s = row[n];
            for (wi, xi) in row[..n].iter().zip(x) {
                s += wi * xi;
            }
            *a = logistic(s);
        }
        self.output(act)
    }

    /// Q(x) reading only the inputs `active` (in increasing order; the others are 0): the
    /// one-hot state encodings have a few non-zero inputs of dozens. Same value as
    /// [`Net::forward`], since the skipped terms are zeros.
    pub fn forward_sparse(&self, x: &[f64], active: &[usize], act: &mut [f64]) -> f64 {
        let (n, h) = (self.inputs, self.hidden);
        let w = &self.weights;
        for (j, a) in act.iter_mut().enumerate().take(h) {
            let row = &w[j * (n + 1)..(j + 1) * (n + 1)];
            let mut s = row[n];
            for &i in active {
                s += row[i] * x[i];
            }
            *a = logistic(s);
        }
        self.output(act)
    }

    /// The linear output unit over the hidden activations.
    fn output(&self, act: &[f64]) -> f64 {
        let (n, h) = (self.inputs, self.hidden);
        let out = &self.weights[h * (n + 1)..];
        let mut y = out[h];
        for (wj, aj) in out[..h].iter().zip(act.iter()) {
            y += wj * aj;
        }
        y
    }

    /// ∂Q/∂w at `x` into `grad` (length [`Net::len_for`]); returns Q(x). `active` are the
    /// non-zero inputs, in increasing order, as for [`Net::forward_sparse`]: only the entries
    /// of their weights, the biases and the output layer are written, the others (whose
    /// gradient is 0) are left as they are.
    pub fn gradient(&self, x: &[f64], active: &[usize], act: &mut [f64], grad: &mut [f64]) -> f64 {
        let y = self.forward_sparse(x, active, act);
        let (n, h) = (self.inputs, self.hidden);
        let out = &self.weights[h * (n + 1)..];
        for j in 0..h {
            let a = act[j];
            let d = out[j] * a * (1.0 - a); // ∂Q/∂(net input of hidden unit j)
            let row = &mut grad[j * (n + 1)..(j + 1) * (n + 1)];
            for &i in active {
                row[i] = d * x[i];
            }
            row[n] = d;
        }
        let g_out = &mut grad[h * (n + 1)..];
        g_out[..h].copy_from_slice(&act[..h]);
        g_out[h] = 1.0;
        y
    }

    /// Indices of the first-layer weights fed by input `i` (for clearing traces of a state).
    pub fn input_weight(&self, j: usize, i: usize) -> usize {
        j * (self.inputs + 1) + i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_matches_finite_differences() {
        let net = Net::seeded(3, hidden_units(3), 0.25, 9, 0);
        assert_eq!(net.hidden, 5);
        let x = [1.0, 0.0, 0.5];
        let mut act = vec![0.0; net.hidden];
        let mut grad = vec![0.0; net.weights.len()];
        net.gradient(&x, &[0, 2], &mut act, &mut grad);
        for (k, g) in grad.iter().enumerate() {
            let (mut a, mut b) = (net.clone(), net.clone());
            a.weights[k] += 1e-6;
            b.weights[k] -= 1e-6;
            let fd = (a.forward(&x, &mut act) - b.forward(&x, &mut act)) / 2e-6;
            assert!((fd - g).abs() < 1e-8, "weight {k}: {fd} vs {g}");
        }
    }
}
