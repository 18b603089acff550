//! Colour Identifier repertoire (CI; the thesis's "Color Identifier"): q columns of l neurons
//! reading colour sensors.
//!
//! Reasoning, eq. (4): the nearest neuron of each column outputs 1, the others 0.
//! Learning, eqs. (11), (12): among the neurons whose acceptance m_j admits the pattern, the
//! nearest moves towards it and its acceptance becomes the distance it had.

use crate::column_weights::{ColumnWeights, squared_euclidean};
use crate::derived::Derived;
use crate::diagnostics::LearningOutcome;
use crate::params::{AcceptanceDistance, ColourParams, LearningRate};
use crate::proximity::kernel_shape;
use crate::wiring::uniform_weights;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The CI repertoire's weights, acceptances and learning rates, and the winners of the last
/// reasoning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColourIdentifier {
    columns: usize,
    neurons: usize,
    inputs: usize,
    /// Whether each neuron reads a sensor group of its own (`wiring.groups = "per_neuron"`).
    #[serde(default)]
    own_inputs: bool,
    /// `[column][neuron][input]` (serialised as that one list).
    weights: ColumnWeights,
    /// m_j, each neuron's acceptance (eq. 11).
    acceptance: Vec<f64>,
    /// η_j, the per-neuron learning rate when it decays (ch. 4.7: "like in (19)").
    learning_rate: Vec<f64>,
    /// ||x − w_j||² of the last reasoning, kept by the kernel's memo; the distances of eqs. (2),
    /// (11) and (12) are their roots.
    #[serde(skip)]
    squared_distance: Derived<Vec<f64>>,
    /// The winner of each column: the neuron that outputs 1 in eq. (4).
    winner: Vec<usize>,
}

impl ColourIdentifier {
    /// `own_inputs`: each neuron reads a sensor group of its own (inputs `[column][neuron][input]`).
    pub fn new(
        columns: usize,
        neurons: usize,
        inputs: usize,
        own_inputs: bool,
        params: &ColourParams,
        rng: &mut impl Rng,
    ) -> Self {
        let cells = columns * neurons;
        let initial_rate = match params.learning_rate {
            LearningRate::Fixed { rate } => rate,
            LearningRate::Decaying { initial, .. } => initial,
        };
        let (kernel_columns, kernel_neurons) = kernel_shape(columns, neurons, own_inputs);
        Self {
            columns,
            neurons,
            inputs,
            own_inputs,
            weights: ColumnWeights::new(
                uniform_weights(cells * inputs, params.weight_init, rng),
                kernel_columns,
                kernel_neurons,
                inputs,
            ),
            acceptance: vec![params.initial_acceptance; cells],
            learning_rate: vec![initial_rate; cells],
            squared_distance: Derived(vec![0.0; cells]),
            winner: vec![0; columns],
        }
    }

    /// Eq. (4) with the winner of eq. (2): the nearest neuron of each column.
    pub fn reason(&mut self, inputs: &[f64]) {
        let (g, l) = (self.inputs, self.neurons);
        let squares = &mut self.squared_distance.0;
        if squares.len() != self.columns * l {
            // After loading a state (the memo recomputes every column).
            *squares = vec![0.0; self.columns * l];
        }
        let (kernel_columns, kernel_neurons) = kernel_shape(self.columns, l, self.own_inputs);
        self.weights.all_squared_distances(
            kernel_neurons,
            g,
            &inputs[..kernel_columns * g],
            squares,
        );
        for k in 0..self.columns {
            let recomputed = if self.own_inputs {
                (k * l..(k + 1) * l).any(|cell| self.weights.recomputed(cell))
            } else {
                self.weights.recomputed(k)
            };
            if !recomputed {
                // The same distances as last time: the same winner.
                continue;
            }
            let mut distances = squares[k * l..(k + 1) * l].iter().map(|s| s.sqrt());
            // Strictly nearer than the best so far (neuron 0 to start): ties keep the lowest.
            let mut best = 0;
            let mut best_d = distances.next().expect("a column has neurons");
            for (j, d) in distances.enumerate() {
                let j = j + 1;
                if d < best_d {
                    best = j;
                    best_d = d;
                }
            }
            self.winner[k] = best;
        }
    }

    /// Eqs. (11), (12) on `column`, with the distances of the last reasoning (same input).
    /// Returns the neuron that learned, or `None` when no neuron's acceptance admits the
    /// pattern (eq. 11's set is empty; docs/model.md).
    pub fn learn(&mut self, column: usize, inputs: &[f64], params: &ColourParams) -> Option<usize> {
        self.learn_outcome(column, inputs, params)
            .map(|(neuron, _)| neuron)
    }

    /// [`ColourIdentifier::learn`], also saying whether the neuron had learned before (refined)
    /// or learned for the first time (recruited: its acceptance was still m(0)).
    pub fn learn_outcome(
        &mut self,
        column: usize,
        inputs: &[f64],
        params: &ColourParams,
    ) -> Option<(usize, LearningOutcome)> {
        let base = column * self.neurons;
        let distance = |j: usize| self.squared_distance.0[base + j].sqrt();
        let winner = (0..self.neurons)
            .filter(|&j| distance(j) < self.acceptance[base + j])
            .min_by(|&a, &b| distance(a).total_cmp(&distance(b)))?;
        let cell = base + winner;
        let outcome = if self.acceptance[cell] >= params.initial_acceptance {
            LearningOutcome::Recruited
        } else {
            LearningOutcome::Refined
        };
        let eta = self.learning_rate[cell];
        let group = if self.own_inputs { cell } else { column };
        let x = &inputs[group * self.inputs..(group + 1) * self.inputs];
        let (_, kernel_neurons) = kernel_shape(self.columns, self.neurons, self.own_inputs);
        self.weights
            .update_neuron(cell, kernel_neurons, self.inputs, |i, w| {
                *w += eta * (x[i] - *w)
            });
        // Eq. (12): m_i(n) = ||x(n) − w_i||, with the weights before or after the update.
        self.acceptance[cell] = match params.acceptance_distance {
            AcceptanceDistance::BeforeUpdate => self.squared_distance.0[cell].sqrt(),
            AcceptanceDistance::AfterUpdate => {
                squared_euclidean(x, self.weights.neuron(cell, self.inputs)).sqrt()
            }
        };
        if let LearningRate::Decaying { decay, .. } = params.learning_rate {
            self.learning_rate[cell] = eta * decay;
        }
        Some((winner, outcome))
    }

    /// The neuron of each column that outputs 1.
    pub fn winners(&self) -> &[usize] {
        &self.winner
    }

    /// m_j of every neuron of column `column`: the distance within which it may learn (eq. 11).
    pub fn acceptances(&self, column: usize) -> &[f64] {
        &self.acceptance[column * self.neurons..(column + 1) * self.neurons]
    }

    /// w_j of neuron `neuron` of column `column`: one value per colour sensor it reads.
    pub fn weights_of(&self, column: usize, neuron: usize) -> &[f64] {
        self.weights
            .neuron(column * self.neurons + neuron, self.inputs)
    }

    /// l, the number of neurons per column.
    pub fn neurons(&self) -> usize {
        self.neurons
    }

    #[cfg(test)]
    pub(crate) fn set_weights(&mut self, column: usize, neuron: usize, w: &[f64]) {
        let cell = column * self.neurons + neuron;
        let (_, kernel_neurons) = kernel_shape(self.columns, self.neurons, self.own_inputs);
        self.weights
            .update_neuron(cell, kernel_neurons, self.inputs, |i, v| *v = w[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn ci(params: &ColourParams) -> ColourIdentifier {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut ci = ColourIdentifier::new(1, 3, 1, false, params, &mut rng);
        ci.set_weights(0, 0, &[0.1]);
        ci.set_weights(0, 1, &[0.5]);
        ci.set_weights(0, 2, &[0.9]);
        ci
    }

    /// With a sensor group per neuron (`own_inputs`), column k's winner is still the nearest
    /// of its l neurons, and it changes when the inputs do: neuron j reads input j here, the
    /// weights 0.1, 0.5, 0.9 are nearest to 0.66 at neuron 1 (0.16 away) and to 0.8 at neuron 2
    /// (0.1 away), in each of the two columns; a change of one neuron's input alone is seen.
    #[test]
    fn a_column_of_own_inputs_finds_its_nearest_neuron() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let params = ColourParams::default();
        let mut ci = ColourIdentifier::new(2, 3, 1, true, &params, &mut rng);
        assert_eq!(ci.neurons(), 3, "l");
        for column in 0..2 {
            ci.set_weights(column, 0, &[0.1]);
            ci.set_weights(column, 1, &[0.5]);
            ci.set_weights(column, 2, &[0.9]);
        }
        ci.reason(&[0.66; 6]);
        assert_eq!(ci.winners(), &[1, 1]);
        ci.reason(&[0.8, 0.8, 0.8, 0.66, 0.66, 0.66]);
        assert_eq!(ci.winners(), &[2, 1]);
        // Only the last neuron's own input changes: neuron 2 of column 1 reads 0.9, its own
        // weight (0 away), while neurons 0 and 1 still read 0.66 (0.56 and 0.16 away).
        ci.reason(&[0.8, 0.8, 0.8, 0.66, 0.66, 0.9]);
        assert_eq!(ci.winners(), &[2, 2]);
        ci.reason(&[0.8; 6]);
        assert_eq!(ci.winners(), &[2, 2]);
    }

    /// Eq. (11)'s set is the neurons strictly within their acceptance: ||x − w_k|| < m_k. At
    /// x = 0.75, neuron 1 (w = 0.5) is 0.25 away, exactly its acceptance of 0.25 (both exact
    /// in binary), so it is not in the set; the others' acceptances of 0.01 leave it empty.
    #[test]
    fn a_pattern_at_exactly_the_acceptance_is_not_admitted() {
        let params = ColourParams::default();
        let mut ci = ci(&params);
        ci.acceptance = vec![0.01, 0.25, 0.01];
        ci.reason(&[0.75]);
        assert_eq!(ci.learn(0, &[0.75], &params), None);
        ci.acceptance[1] = 0.25f64.next_up();
        assert_eq!(ci.learn(0, &[0.75], &params), Some(1));
    }

    /// Neuron j of column k is cell k·l + j: with l = 3, neuron 0 of column 1 is cell 3, not
    /// column 0's neuron 0.
    /// Of two neurons equally near the input the lower wins: weights 0.25 and 0.75 are both
    /// 0.25 from 0.5 (all exact in binary).
    #[test]
    fn of_equally_near_neurons_the_first_wins() {
        let mut ci = ci(&ColourParams::default());
        ci.set_weights(0, 0, &[0.25]);
        ci.set_weights(0, 1, &[0.75]);
        ci.reason(&[0.5]);
        assert_eq!(ci.winners(), &[0]);
    }

    #[test]
    fn weights_are_read_per_column_and_neuron() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut ci = ColourIdentifier::new(2, 3, 1, false, &ColourParams::default(), &mut rng);
        for (cell, w) in [0.1, 0.2, 0.3, 0.4, 0.5, 0.6].into_iter().enumerate() {
            ci.set_weights(cell / 3, cell % 3, &[w]);
        }
        assert_eq!(ci.weights_of(0, 0), &[0.1]);
        assert_eq!(ci.weights_of(1, 0), &[0.4]);
        assert_eq!(ci.weights_of(1, 2), &[0.6]);
        // Column 1's acceptances are its own: a pattern learnt there (0.45, nearest to neuron
        // 0's 0.4, 0.05 away) sets neuron 0's of column 1, not column 0's.
        let params = ColourParams::default();
        ci.reason(&[0.0, 0.45]);
        assert_eq!(ci.learn(1, &[0.0, 0.45], &params), Some(0));
        assert!((ci.acceptances(1)[0] - 0.05).abs() < 1e-12);
        assert_eq!(ci.acceptances(0)[0], params.initial_acceptance);
        assert_eq!(ci.acceptances(1).len(), 3);
    }

    #[test]
    fn the_nearest_neuron_outputs_one() {
        let mut ci = ci(&ColourParams::default());
        ci.reason(&[0.66]);
        assert_eq!(ci.winners(), &[1]);
        ci.reason(&[0.8]);
        assert_eq!(ci.winners(), &[2]);
    }

    #[test]
    fn learning_moves_the_winner_and_sets_its_acceptance() {
        let params = ColourParams {
            learning_rate: LearningRate::Fixed { rate: 0.4 },
            ..ColourParams::default()
        };
        let mut ci = ci(&params);
        ci.reason(&[0.66]);
        assert_eq!(ci.learn(0, &[0.66], &params), Some(1));
        assert!((ci.weights_of(0, 1)[0] - (0.5 + 0.4 * 0.16)).abs() < 1e-12);
        assert!((ci.acceptances(0)[1] - 0.16).abs() < 1e-12);
        // A pattern outside neuron 1's new acceptance goes to another neuron (eq. 11).
        ci.reason(&[0.36]);
        assert_eq!(ci.winners(), &[1]);
        assert_eq!(ci.learn(0, &[0.36], &params), Some(0));
        // Neuron 0 had never learnt (its acceptance was the initial one): a recruitment. The
        // same pattern again goes to it, now with an acceptance of its own: a refinement.
        let mut again = ci.clone();
        again.reason(&[0.36]);
        assert_eq!(
            again.learn_outcome(0, &[0.36], &params),
            Some((0, LearningOutcome::Refined))
        );
        let mut fresh = self::ci(&params);
        fresh.reason(&[0.66]);
        assert_eq!(
            fresh.learn_outcome(0, &[0.66], &params),
            Some((1, LearningOutcome::Recruited))
        );
    }

    #[test]
    fn acceptance_after_the_update_is_what_is_left_of_the_distance() {
        let params = ColourParams {
            learning_rate: LearningRate::Fixed { rate: 0.4 },
            acceptance_distance: AcceptanceDistance::AfterUpdate,
            ..ColourParams::default()
        };
        let mut ci = ci(&params);
        ci.reason(&[0.66]);
        assert_eq!(ci.learn(0, &[0.66], &params), Some(1));
        // Distance 0.16 before the move, 0.6 · 0.16 after it.
        assert!((ci.acceptances(0)[1] - 0.096).abs() < 1e-12);
    }

    #[test]
    fn decaying_rate_follows_eq_19_and_an_empty_set_learns_nothing() {
        let params = ColourParams::default();
        let mut ci = ci(&params);
        for c in 0..3 {
            ci.acceptance[c] = 0.01;
        }
        ci.reason(&[0.3]);
        assert_eq!(ci.learn(0, &[0.3], &params), None);
        ci.acceptance[1] = 50.0;
        ci.reason(&[0.3]);
        assert_eq!(ci.learn(0, &[0.3], &params), Some(1));
        assert!((ci.weights_of(0, 1)[0] - (0.5 - 0.9 * 0.2)).abs() < 1e-12);
        assert!((ci.learning_rate[1] - 0.54).abs() < 1e-12);
    }
}
