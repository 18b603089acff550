//! Attraction (AR) and Repulsion (RR) repertoires: one neuron per column.
//!
//! Neuron k sees PI column k through fixed unit weights and CI column k through learnable ones
//! (ch. 3.5), so its inner product is s_k = y_PI^k + w_k\[c_k\], with c_k the CI winner.

use crate::params::{AssociationParams, RepulsionActivityParams};
use crate::wiring::uniform_weights;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Eq. (5): 0 if s ≤ β; α(s − β) if β < s < β + 1/α; 1 if s ≥ β + 1/α.
#[inline]
pub fn ramp(s: f64, alpha: f64, beta: f64) -> f64 {
    if s <= beta {
        0.0
    } else if s < beta + 1.0 / alpha {
        alpha * (s - beta)
    } else {
        1.0
    }
}

/// The Attraction (AR) or the Repulsion (RR) repertoire: q neurons, neuron k fed by PI column k
/// through a unit weight and by CI column k through learnable weights (eqs. 5, 13).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AssociationRepertoire {
    columns: usize,
    neurons_per_column: usize,
    /// `[neuron k][CI neuron j]`: the learnable weights from CI column k (state files that
    /// spell it `color_weights` still load).
    #[serde(alias = "color_weights")]
    colour_weights: Vec<f64>,
    /// s_k of the last reasoning.
    sum: Vec<f64>,
    /// y_k of the last reasoning (eq. 5).
    output: Vec<f64>,
}

impl AssociationRepertoire {
    /// `columns` neurons, each with `neurons_per_column` weights from its CI column, drawn
    /// uniformly in [0, `weight_init_max`].
    pub fn new(
        columns: usize,
        neurons_per_column: usize,
        params: &AssociationParams,
        rng: &mut impl Rng,
    ) -> Self {
        Self {
            columns,
            neurons_per_column,
            colour_weights: uniform_weights(
                columns * neurons_per_column,
                [0.0, params.weight_init_max],
                rng,
            ),
            sum: vec![0.0; columns],
            output: vec![0.0; columns],
        }
    }

    /// Eq. (5) for every neuron. `pi_outputs` and `ci_winners` are per column; `None` for a
    /// disabled repertoire, whose outputs are then zero.
    pub fn reason(
        &mut self,
        pi_outputs: Option<&[f64]>,
        ci_winners: Option<&[usize]>,
        alpha: f64,
        beta: f64,
    ) {
        let q = self.columns;
        // Absent inputs add +0.0, as they did column by column.
        let (pi, ci) = (pi_outputs.map(|y| &y[..q]), ci_winners.map(|c| &c[..q]));
        let weights = self
            .colour_weights
            .chunks_exact(self.neurons_per_column.max(1));
        let columns = self.sum.iter_mut().zip(&mut self.output).zip(weights);
        for (k, ((sum, output), weights)) in columns.enumerate() {
            let from_pi = pi.map_or(0.0, |y| y[k]);
            let from_ci = ci.map_or(0.0, |c| weights[c[k]]);
            *sum = from_pi + from_ci;
            *output = ramp(*sum, alpha, beta);
        }
    }

    /// Eq. (13): w_k += η x (1 − w_k), with x the one-hot output of CI column k whose winner is
    /// `ci_winner`: only that weight moves.
    pub fn learn(&mut self, column: usize, ci_winner: usize, rate: f64) {
        let w = &mut self.colour_weights[column * self.neurons_per_column + ci_winner];
        *w += rate * 1.0 * (1.0 - *w);
    }

    /// Eq. (23, ch. 4): w_k += η (e_k/5)(0 − w_k), every CI weight of neuron k.
    pub fn punish(&mut self, column: usize, rate: f64) {
        for w in &mut self.colour_weights
            [column * self.neurons_per_column..(column + 1) * self.neurons_per_column]
        {
            *w += rate * (0.0 - *w);
        }
    }

    /// y_k of each neuron in the last reasoning (eq. 5), in [0, 1].
    pub fn outputs(&self) -> &[f64] {
        &self.output
    }

    /// s_k = y_PI^k + w_k\[c_k\] of each neuron in the last reasoning.
    pub fn sums(&self) -> &[f64] {
        &self.sum
    }

    /// w_k: the weights of neuron `column` from each neuron of CI column `column` (eq. 13).
    pub fn colour_weights(&self, column: usize) -> &[f64] {
        &self.colour_weights
            [column * self.neurons_per_column..(column + 1) * self.neurons_per_column]
    }

    /// Zeroes the outputs (a repertoire disabled at run time outputs null, appendix B.3).
    pub fn silence(&mut self) {
        self.output.fill(0.0);
    }
}

/// Eq. (21): the degree of activity of RR neurons, e_k(n+1) = e_k + φ e_k if y_k > κ, else
/// e_k − σ e_k, within its bounds.
pub fn update_repulsion_activity(
    activity: &mut [f64],
    outputs: &[f64],
    params: &RepulsionActivityParams,
) {
    let [lo, hi] = params.bounds;
    for (e, &y) in activity.iter_mut().zip(outputs) {
        let next = if y > params.kappa {
            *e + params.gain * *e
        } else {
            *e - params.loss * *e
        };
        *e = next.clamp(lo, hi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn ramp_has_three_regions() {
        let (alpha, beta) = (1.3, 1.1);
        assert_eq!(ramp(1.1, alpha, beta), 0.0);
        assert_eq!(ramp(0.5, alpha, beta), 0.0);
        assert!((ramp(1.5, alpha, beta) - 1.3 * 0.4).abs() < 1e-12);
        let top = beta + 1.0 / alpha;
        assert_eq!(ramp(top, alpha, beta), 1.0);
        assert_eq!(ramp(3.0, alpha, beta), 1.0);
        assert!((ramp(top - 1e-9, alpha, beta) - 1.0).abs() < 1e-8);
        // At s = β + 1/α exactly the third case holds: 1, where the middle case's α(s − β)
        // rounds to 1 − 2⁻⁵² for α = 1.3, β = 0.9 (0.9 + 1/1.3 − 0.9 is not 1/1.3 to the bit).
        let (alpha, beta) = (1.3, 0.9);
        let top = beta + 1.0 / alpha;
        assert_ne!(alpha * (top - beta), 1.0);
        assert_eq!(ramp(top, alpha, beta), 1.0);
    }

    #[test]
    fn inner_product_adds_the_pi_winner_and_the_ci_weight() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let params = AssociationParams::default();
        let mut rr = AssociationRepertoire::new(2, 3, &params, &mut rng);
        rr.learn(1, 2, 0.65);
        let w = rr.colour_weights(1)[2];
        assert!(w > 0.65 && w < 0.7);
        rr.reason(Some(&[0.0, 0.5]), Some(&[0, 2]), 1.3, 1.01);
        assert!((rr.sums()[1] - (0.5 + w)).abs() < 1e-15);
        assert!((rr.outputs()[1] - 1.3 * (0.5 + w - 1.01)).abs() < 1e-12);
        assert_eq!(rr.outputs()[0], 0.0);
        // Disabled inputs contribute nothing.
        rr.reason(None, Some(&[0, 2]), 1.3, 1.01);
        assert!((rr.sums()[1] - w).abs() < 1e-15);
    }

    #[test]
    fn learning_and_punishment_move_only_their_neuron() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut ar = AssociationRepertoire::new(2, 2, &AssociationParams::default(), &mut rng);
        let before = ar.colour_weights(0).to_vec();
        let w = ar.colour_weights(1)[0];
        ar.learn(1, 0, 0.8);
        assert!((ar.colour_weights(1)[0] - (w + 0.8 * (1.0 - w))).abs() < 1e-15);
        ar.punish(1, 0.45 * 2.5 / 5.0);
        assert!((ar.colour_weights(1)[0] - (w + 0.8 * (1.0 - w)) * (1.0 - 0.225)).abs() < 1e-15);
        assert_eq!(ar.colour_weights(0), &before[..]);
    }

    #[test]
    fn repulsion_activity_grows_when_active_and_decays_otherwise() {
        let params = RepulsionActivityParams::default();
        let mut e = vec![1.0, 1.0, 4.99, 0.1];
        update_repulsion_activity(&mut e, &[0.5, 0.0005, 1.0, 0.0], &params);
        assert!((e[0] - 1.02).abs() < 1e-15);
        assert!((e[1] - 0.9995).abs() < 1e-15);
        assert_eq!(e[2], 5.0);
        assert_eq!(e[3], 0.1);
        // An output of exactly κ is not above it: the activity decays, 1 − σ·1 = 0.9995.
        let mut e = vec![1.0];
        update_repulsion_activity(&mut e, &[params.kappa], &params);
        assert!((e[0] - 0.9995).abs() < 1e-15);
    }
}
