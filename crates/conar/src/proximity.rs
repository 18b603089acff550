//! Proximity Identifier repertoire (PI): q columns of l neurons reading distance sensors.
//!
//! Chapter 3 (eqs. 1-3, 8-10): the nearest neuron wins, outputs its activation potential, and
//! learning pulls the whole column towards the contact's pattern with a neighbourhood.
//! Chapter 4 (eqs. 15-20): neurons that have won a learning event become *proud*; they win again
//! only within an acceptance radius, their output is modulated by how well they match, and
//! each learns with its own decaying rate.

use crate::column_weights::ColumnWeights;
use crate::derived::Derived;
use crate::diagnostics::LearningOutcome;
use crate::elementary::{exp, exp_in_place};
use crate::nearest::{first_nearest_of_all, group_mask, proud_or_free, proud_or_free_columns};
use crate::params::{ProximityModel, ProximityParams};
use crate::per_column::PerColumn;
use crate::wiring::uniform_weights;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Eq. (16): the modulator f(ϕ, n, j) = exp(−||x − w_j||² / ϕ), where `dispersion` is the
/// divisor of the squared mismatch ([`crate::params::ModulatorForm::divisor`] of ϕ).
///
/// Printed as exp((0 − ||x − w||)² / ϕ), which exceeds 1 and grows with the mismatch, against the
/// text ("outputs high values (close to 1) if the input pattern is very close"): the sign is read
/// as negative (docs/model.md).
#[inline]
pub fn modulator(distance: f64, dispersion: f64) -> f64 {
    exp(modulator_exponent(distance, dispersion))
}

/// −||x − w||² / ϕ, the exponent of eq. (16).
#[inline]
fn modulator_exponent(distance: f64, dispersion: f64) -> f64 {
    -(distance * distance) / dispersion
}

/// (columns, neurons per column) of the distance kernel: the repertoire's own shape when a
/// column's neurons share one input vector, and one "column" per neuron when each neuron reads
/// a sensor group of its own.
pub(crate) fn kernel_shape(columns: usize, neurons: usize, own_inputs: bool) -> (usize, usize) {
    if own_inputs {
        (columns * neurons, 1)
    } else {
        (columns, neurons)
    }
}

/// The PI repertoire's weights, inner parameters and the result of the last reasoning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProximityIdentifier {
    columns: usize,
    neurons: usize,
    inputs: usize,
    /// Whether each neuron reads a sensor group of its own (`wiring.groups = "per_neuron"`):
    /// the inputs are then `[column][neuron][input]` rather than `[column][input]`.
    #[serde(default)]
    own_inputs: bool,
    /// w_j^k: `[column][neuron][input]` (serialised as that one list).
    weights: ColumnWeights,
    /// u_j^k, the activation potential: `[column][neuron]`.
    potential: Vec<f64>,
    /// e_j^k, the ch. 3 degree of activity.
    activity: Vec<f64>,
    /// η_j, the ch. 4 per-neuron learning rate.
    learning_rate: Vec<f64>,
    /// Membership of W^k, the proud neurons (ch. 4.3).
    proud: Vec<bool>,
    /// ||x^k − w_j^k||² of the last reasoning (the searches take the winner's root only).
    /// Rebuilt by the first reasoning after loading a state, which always comes before learning.
    #[serde(skip)]
    squared_distance: Derived<Vec<f64>>,
    /// W^k and its complement as additive masks ([`group_mask`]), for eq. (17)'s searches.
    #[serde(skip)]
    group_masks: Derived<[Vec<f64>; 2]>,
    /// i^k, the winner of each column, if any neuron could win.
    winner: Vec<Option<usize>>,
    /// y^k of the winner (0 when there is none).
    output: Vec<f64>,
}

impl ProximityIdentifier {
    /// `own_inputs`: each neuron reads a sensor group of its own (inputs `[column][neuron][input]`).
    pub fn new(
        columns: usize,
        neurons: usize,
        inputs: usize,
        own_inputs: bool,
        params: &ProximityParams,
        rng: &mut impl Rng,
    ) -> Self {
        let cells = columns * neurons;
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
            potential: vec![params.initial_potential; cells],
            activity: vec![params.initial_activity; cells],
            learning_rate: vec![params.initial_learning_rate; cells],
            proud: vec![false; cells],
            squared_distance: Derived(vec![0.0; cells]),
            group_masks: Derived([vec![f64::INFINITY; cells], vec![0.0; cells]]),
            winner: vec![None; columns],
            output: vec![0.0; columns],
        }
    }

    /// Reasoning of every column on `inputs` (q·g values): eqs. (1)-(3) or (15)-(17).
    ///
    /// `acceptance` is Θ(n) and `dispersion` ϕ(n) (ch. 4; varied by the reasoning control).
    /// `update_activity` applies eq. (3) (once per iteration, not when re-evaluating after learning).
    pub fn reason(
        &mut self,
        inputs: &[f64],
        params: &ProximityParams,
        acceptance: f64,
        dispersion: f64,
        update_activity: bool,
    ) {
        self.reason_per_column(
            inputs,
            params,
            PerColumn::All(acceptance),
            PerColumn::All(dispersion),
            update_activity,
        );
    }

    /// [`ProximityIdentifier::reason`] with a Θ_k and a ϕ_k per column (the evolved reasoning
    /// control) or one for all.
    pub fn reason_per_column(
        &mut self,
        inputs: &[f64],
        params: &ProximityParams,
        acceptance: PerColumn,
        dispersion: PerColumn,
        update_activity: bool,
    ) {
        let (g, l) = (self.inputs, self.neurons);
        // After loading a state, the caches that are not saved are rebuilt (the memo then
        // recomputes every distance).
        if self.squared_distance.0.len() != self.proud.len() {
            self.squared_distance.0 = vec![0.0; self.proud.len()];
        }
        if self.group_masks.0[0].len() != self.proud.len() {
            let [proud_mask, free_mask] = &mut self.group_masks.0;
            group_mask(&self.proud, true, proud_mask);
            group_mask(&self.proud, false, free_mask);
        }
        let (kernel_columns, kernel_neurons) = kernel_shape(self.columns, l, self.own_inputs);
        self.weights.all_squared_distances(
            kernel_neurons,
            g,
            &inputs[..kernel_columns * g],
            &mut self.squared_distance.0,
        );
        match params.model {
            ProximityModel::Chapter3 => {
                for k in 0..self.columns {
                    let winner = self.nearest(k).map(|(j, _)| j);
                    self.winner[k] = winner;
                    self.output[k] = winner.map_or(0.0, |j| self.potential[k * l + j]);
                    if update_activity {
                        self.update_activity(k, params);
                    }
                }
            }
            ProximityModel::Chapter4 => {
                // Every column's winner and its distance first (the distances in `output`);
                // then the modulator's exponents, every exponential in one call (compiled for
                // FMA), and eq. (15)'s outputs.
                if params.proud_neurons {
                    let [proud_mask, free_mask] = &self.group_masks.0;
                    proud_or_free_columns(
                        &self.squared_distance.0,
                        &self.proud,
                        [proud_mask, free_mask],
                        l,
                        acceptance,
                        &mut self.winner,
                        &mut self.output,
                    );
                } else {
                    for k in 0..self.columns {
                        let winner = self.nearest(k);
                        self.winner[k] = winner.map(|(j, _)| j);
                        self.output[k] = winner.map_or(0.0, |(_, d)| d);
                    }
                }
                match dispersion {
                    PerColumn::All(phi) => {
                        let divisor = params.modulator.divisor(phi);
                        for y in &mut self.output {
                            *y = modulator_exponent(*y, divisor);
                        }
                    }
                    PerColumn::Each(_) => {
                        for (k, y) in self.output.iter_mut().enumerate() {
                            *y = modulator_exponent(*y, params.modulator.divisor(dispersion.at(k)));
                        }
                    }
                }
                exp_in_place(&mut self.output);
                for (k, (y, winner)) in self.output.iter_mut().zip(&self.winner).enumerate() {
                    *y = winner.map_or(0.0, |j| self.potential[k * l + j] * *y);
                }
            }
        }
    }

    /// Column `column`'s squared distances of the last reasoning.
    fn squares(&self, column: usize) -> &[f64] {
        &self.squared_distance.0[column * self.neurons..(column + 1) * self.neurons]
    }

    /// Eq. (2) / (8): i^k = argmin_j ||x^k − w_j^k|| (ties go to the lowest index), with its
    /// distance.
    fn nearest(&self, column: usize) -> Option<(usize, f64)> {
        first_nearest_of_all(self.squares(column))
    }

    /// Eq. (17) (reasoning, acceptance Θ) and eq. (18) (learning, acceptance O): the nearest
    /// proud neuron within the acceptance, or else the nearest neuron that is not proud, with
    /// its distance. Without proud neurons (an ablation) every neuron competes as in eq. (2).
    fn winner_with_acceptance(
        &self,
        column: usize,
        acceptance: f64,
        proud_neurons: bool,
    ) -> Option<(usize, f64)> {
        if !proud_neurons {
            return self.nearest(column);
        }
        let cells = column * self.neurons..(column + 1) * self.neurons;
        let [proud_mask, free_mask] = &self.group_masks.0;
        proud_or_free(
            self.squares(column),
            &self.proud[cells.clone()],
            [&proud_mask[cells.clone()], &free_mask[cells]],
            acceptance,
        )
    }

    /// Neuron `cell` joins W^k (or leaves it), in the set and in its masks.
    fn set_pride(&mut self, cell: usize, proud: bool) {
        self.proud[cell] = proud;
        let [proud_mask, free_mask] = &mut self.group_masks.0;
        let (member, other) = (0.0, f64::INFINITY);
        (proud_mask[cell], free_mask[cell]) = if proud {
            (member, other)
        } else {
            (other, member)
        };
    }

    /// Eq. (3): e_j(n+1) = e_j(n) + φ e_j(n) for the winner, e_j(n) − σ e_j(n) otherwise.
    fn update_activity(&mut self, column: usize, params: &ProximityParams) {
        let [lo, hi] = params.activity_bounds;
        let winner = self.winner[column].unwrap_or(usize::MAX);
        let cells = column * self.neurons..(column + 1) * self.neurons;
        for (j, e) in self.activity[cells].iter_mut().enumerate() {
            let grown = *e + params.activity_gain * *e;
            let decayed = *e - params.activity_loss * *e;
            *e = (if j == winner { grown } else { decayed }).clamp(lo, hi);
        }
    }

    /// A learning event on `column` (the column of the contact sensor): eqs. (8)-(10) or (18)-(20).
    /// Uses the distances of the last reasoning, which saw the same input. Returns the neuron
    /// that learned.
    pub fn learn(
        &mut self,
        column: usize,
        inputs: &[f64],
        params: &ProximityParams,
    ) -> Option<usize> {
        self.learn_outcome(column, inputs, params)
            .map(|(neuron, _)| neuron)
    }

    /// [`ProximityIdentifier::learn`], also saying whether the neuron was refined, recruited,
    /// or refined because the column was full (a chapter 3 neighbourhood event is a refinement).
    pub fn learn_outcome(
        &mut self,
        column: usize,
        inputs: &[f64],
        params: &ProximityParams,
    ) -> Option<(usize, LearningOutcome)> {
        match params.model {
            ProximityModel::Chapter3 => {
                let (winner, _) = self.nearest(column)?;
                self.learn_with_neighbourhood(column, winner, inputs, params);
                Some((winner, LearningOutcome::Refined))
            }
            ProximityModel::Chapter4 => {
                // Ambiguity: a full column (every neuron proud) with no proud neuron within O has
                // no candidate in eq. (18); the nearest proud neuron is refined (docs/model.md).
                let (winner, outcome) = match self.winner_with_acceptance(
                    column,
                    params.acceptance_learning,
                    params.proud_neurons,
                ) {
                    Some((j, _)) if self.proud[column * self.neurons + j] => {
                        (j, LearningOutcome::Refined)
                    }
                    Some((j, _)) => (j, LearningOutcome::Recruited),
                    None => (self.nearest(column)?.0, LearningOutcome::FullColumn),
                };
                self.learn_proud(column, winner, inputs, params);
                Some((winner, outcome))
            }
        }
    }

    /// Eq. (9): w_j += η h(i, j)(x − w_j), h(i, j) = exp(−(i − j)²/l);
    /// eq. (10): u_j += η h(i, j)(1 − u_j) e_j/3, then e_j = 1.
    fn learn_with_neighbourhood(
        &mut self,
        column: usize,
        winner: usize,
        inputs: &[f64],
        params: &ProximityParams,
    ) {
        let l = self.neurons as f64;
        let eta = params.learning_rate;
        let kernel_neurons = self.kernel_neurons();
        for j in 0..self.neurons {
            let cell = column * self.neurons + j;
            let x = self.input_of(inputs, cell);
            let offset = winner as f64 - j as f64;
            let h = exp(-(offset * offset) / l);
            self.weights
                .update_neuron(cell, kernel_neurons, self.inputs, |i, w| {
                    *w += eta * h * (x[i] - *w)
                });
            let u = self.potential[cell];
            self.potential[cell] =
                u + eta * h * (1.0 - u) * self.activity[cell] / params.activity_divisor;
            self.activity[cell] = params.initial_activity;
        }
    }

    /// Eq. (19): w_i += η_i (x − w_i), then η_i ← 0.6 η_i; eq. (20): u_i += η̂ (0.6 − u_i).
    /// The neuron joins W^k.
    fn learn_proud(
        &mut self,
        column: usize,
        winner: usize,
        inputs: &[f64],
        params: &ProximityParams,
    ) {
        let cell = column * self.neurons + winner;
        let x = self.input_of(inputs, cell);
        let eta = self.learning_rate[cell];
        self.weights
            .update_neuron(cell, self.kernel_neurons(), self.inputs, |i, w| {
                *w += eta * (x[i] - *w)
            });
        self.learning_rate[cell] = eta * params.learning_rate_decay;
        let u = self.potential[cell];
        self.potential[cell] = u + params.potential_rate * (params.potential_target - u);
        self.set_pride(cell, true);
    }

    /// The input vector neuron `cell` compares with its weights: its column's, or its own.
    fn input_of<'a>(&self, inputs: &'a [f64], cell: usize) -> &'a [f64] {
        let group = if self.own_inputs {
            cell
        } else {
            cell / self.neurons
        };
        &inputs[group * self.inputs..(group + 1) * self.inputs]
    }

    /// Neurons per column of the distance kernel: l when a column's neurons share one input
    /// vector, 1 when each has its own (every neuron is then a "column" of the kernel).
    fn kernel_neurons(&self) -> usize {
        kernel_shape(self.columns, self.neurons, self.own_inputs).1
    }

    /// Eq. (22, ch. 4): u_j^k += η (e_k/5)(0 − u_j^k) for every neuron of column k.
    pub fn punish_column(&mut self, column: usize, rate: f64) {
        for u in &mut self.potential[column * self.neurons..(column + 1) * self.neurons] {
            *u += rate * (0.0 - *u);
        }
    }

    fn weight(&self, cell: usize) -> &[f64] {
        self.weights.neuron(cell, self.inputs)
    }

    /// q, the number of columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// l, the number of neurons per column.
    pub fn neurons(&self) -> usize {
        self.neurons
    }

    /// Winner of each column in the last reasoning.
    pub fn winners(&self) -> &[Option<usize>] {
        &self.winner
    }

    /// Output of each column's winner in the last reasoning (eq. 1 or 15).
    pub fn outputs(&self) -> &[f64] {
        &self.output
    }

    /// Whether each neuron of `column` is proud (has won a learning event).
    pub fn proud(&self, column: usize) -> &[bool] {
        &self.proud[column * self.neurons..(column + 1) * self.neurons]
    }

    /// Activation potentials u_j of `column`.
    pub fn potentials(&self, column: usize) -> &[f64] {
        &self.potential[column * self.neurons..(column + 1) * self.neurons]
    }

    /// Ch. 3 degrees of activity e_j of `column`.
    pub fn activities(&self, column: usize) -> &[f64] {
        &self.activity[column * self.neurons..(column + 1) * self.neurons]
    }

    /// Ch. 4 learning rates η_j of `column`.
    pub fn learning_rates(&self, column: usize) -> &[f64] {
        &self.learning_rate[column * self.neurons..(column + 1) * self.neurons]
    }

    /// Weight vector of neuron `neuron` in `column`.
    pub fn weights_of(&self, column: usize, neuron: usize) -> &[f64] {
        self.weight(column * self.neurons + neuron)
    }

    /// Distances ||x − w_j|| of `column` in the last reasoning.
    pub fn distances(&self, column: usize) -> Vec<f64> {
        self.squares(column).iter().map(|s| s.sqrt()).collect()
    }

    /// Number of proud neurons over all columns.
    pub fn proud_count(&self) -> usize {
        self.proud.iter().filter(|&&p| p).count()
    }

    #[cfg(test)]
    pub(crate) fn set_weights(&mut self, column: usize, neuron: usize, w: &[f64]) {
        let cell = column * self.neurons + neuron;
        let kernel_neurons = self.kernel_neurons();
        self.weights
            .update_neuron(cell, kernel_neurons, self.inputs, |i, v| *v = w[i]);
    }

    #[cfg(test)]
    pub(crate) fn set_proud(&mut self, column: usize, neuron: usize, proud: bool) {
        self.set_pride(column * self.neurons + neuron, proud);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The default parameters with chapter 3's PI model.
    fn chapter3() -> ProximityParams {
        ProximityParams {
            model: ProximityModel::Chapter3,
            ..ProximityParams::default()
        }
    }

    fn column(params: &ProximityParams, weights: &[[f64; 2]]) -> ProximityIdentifier {
        alike_columns(params, 1, weights)
    }

    /// `columns` columns whose neuron j has the weights `weights[j]` in every column, each
    /// column reading its own group of G inputs.
    fn alike_columns<const G: usize>(
        params: &ProximityParams,
        columns: usize,
        weights: &[[f64; G]],
    ) -> ProximityIdentifier {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut pi = ProximityIdentifier::new(columns, weights.len(), G, false, params, &mut rng);
        for k in 0..columns {
            for (j, w) in weights.iter().enumerate() {
                pi.set_weights(k, j, w);
            }
        }
        pi
    }

    #[test]
    fn modulator_is_one_at_a_match_and_falls_with_distance() {
        assert_eq!(modulator(0.0, 0.5), 1.0);
        assert!((modulator(0.5, 0.5) - (-0.5f64).exp()).abs() < 1e-15);
        assert!((modulator(0.1, 0.007) - (-0.01f64 / 0.007).exp()).abs() < 1e-15);
        assert!(modulator(1.0, 0.007) < 1e-60);
    }

    #[test]
    fn the_gaussian_modulator_divides_by_two_phi_squared() {
        // One untaught neuron (u = 0.06) at distance 0.2 from the input, ϕ = 0.2:
        // printed form 0.06·exp(−0.04/0.2) = 0.06·exp(−0.2) = 0.0491238;
        // Gaussian form 0.06·exp(−0.04/(2·0.04)) = 0.06·exp(−0.5) = 0.0363918.
        for (form, expected) in [
            (crate::params::ModulatorForm::Exponential, 0.0491238),
            (crate::params::ModulatorForm::Gaussian, 0.0363918),
        ] {
            let params = ProximityParams {
                modulator: form,
                ..ProximityParams::default()
            };
            let mut pi = column(&params, &[[0.0, 0.0]]);
            pi.reason(&[0.2, 0.0], &params, 0.63, 0.2, true);
            assert!(
                (pi.outputs()[0] - expected).abs() < 1e-7,
                "{form:?}: {}",
                pi.outputs()[0]
            );
        }
        // At ϕ = 0.5 the two forms are the same function (2ϕ² = ϕ).
        let [a, b] = [
            crate::params::ModulatorForm::Exponential,
            crate::params::ModulatorForm::Gaussian,
        ]
        .map(|f| f.divisor(0.5));
        assert_eq!(a, b);
    }

    #[test]
    fn chapter3_winner_is_the_nearest_and_outputs_its_potential() {
        let params = chapter3();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        pi.reason(&[0.6, 0.6], &params, 0.63, 0.5, true);
        assert_eq!(pi.winners(), &[Some(1)]);
        assert_eq!(pi.outputs(), &[0.06]);
        // Eq. (3): winner gains φ = 0.028, the others lose σ = 0.013.
        assert!((pi.activities(0)[1] - 1.028).abs() < 1e-12);
        assert!((pi.activities(0)[0] - 0.987).abs() < 1e-12);
    }

    #[test]
    fn chapter3_learning_uses_the_neighbourhood_and_resets_activity() {
        let params = chapter3();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        let x = [0.6, 0.6];
        pi.reason(&x, &params, 0.63, 0.5, true);
        assert_eq!(pi.learn(0, &x, &params), Some(1));
        // Winner: h = 1; w = 0.5 + 0.4·(0.1) = 0.54; u = 0.06 + 0.4·0.94·1.028/3.
        assert!((pi.weights_of(0, 1)[0] - 0.54).abs() < 1e-12);
        assert!((pi.potentials(0)[1] - (0.06 + 0.4 * 0.94 * 1.028 / 3.0)).abs() < 1e-12);
        // Neighbour at distance 1 of l = 3 neurons: h = exp(−1/3).
        let h = (-1.0f64 / 3.0).exp();
        assert!((pi.weights_of(0, 0)[0] - 0.4 * h * 0.6).abs() < 1e-12);
        assert!((pi.potentials(0)[0] - (0.06 + 0.4 * h * 0.94 * 0.987 / 3.0)).abs() < 1e-12);
        assert!(pi.activities(0).iter().all(|&e| e == 1.0));
    }

    /// Chapter 3's learning and output in a column other than the first: two alike columns
    /// see x = (0.6, 0.6); column 1 learns as the column above does (its neuron 1 to
    /// w = 0.54, u = 0.06 + 0.4·0.94·1.028/3), column 0 keeps its weights and potentials, and
    /// the next reasoning outputs each column's own winner's potential.
    #[test]
    fn chapter3_learning_and_output_are_the_columns_own() {
        let params = chapter3();
        let mut pi = alike_columns(&params, 2, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        let x = [0.6, 0.6, 0.6, 0.6];
        pi.reason(&x, &params, 0.63, 0.5, true);
        assert_eq!(pi.columns(), 2);
        // ||x − w_j|| per neuron: √0.72, √0.02, √0.32.
        for (d, e) in pi.distances(1).iter().zip([0.72f64, 0.02, 0.32]) {
            assert!((d - e.sqrt()).abs() < 1e-12, "{d}");
        }
        assert_eq!(pi.distances(1).len(), 3);
        assert_eq!(pi.learn(1, &x, &params), Some(1));
        let learned = 0.06 + 0.4 * 0.94 * 1.028 / 3.0;
        assert_eq!(pi.weights_of(0, 1), &[0.5, 0.5]);
        assert_eq!(pi.potentials(0)[1], 0.06);
        assert!((pi.weights_of(1, 1)[0] - 0.54).abs() < 1e-12);
        assert!((pi.potentials(1)[1] - learned).abs() < 1e-12);
        pi.reason(&x, &params, 0.63, 0.5, true);
        assert_eq!(pi.winners(), &[Some(1), Some(1)]);
        assert_eq!(pi.outputs()[0], 0.06);
        assert!((pi.outputs()[1] - learned).abs() < 1e-12);
    }

    /// Eq. (2) / (8) in chapter 3: the nearest of the l = 3 neurons wins and learns, whichever
    /// it is. At x = (0.1, 0.1) neuron 0 is √0.02 away, neuron 1 √0.32, neuron 2 √1.62: neuron
    /// 0; at (0.9, 0.9), neuron 2.
    #[test]
    fn chapter3_the_nearest_neuron_wins_at_either_end() {
        let params = chapter3();
        for (x, nearest) in [([0.1, 0.1], 0), ([0.9, 0.9], 2)] {
            let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
            assert_eq!(pi.neurons(), 3, "l");
            pi.reason(&x, &params, 0.63, 0.5, true);
            assert_eq!(pi.winners(), &[Some(nearest)]);
            assert_eq!(pi.learn(0, &x, &params), Some(nearest));
        }
    }

    /// Eq. (18)'s outcomes: a neuron learning for the first time is recruited (it becomes
    /// proud); a proud neuron within O = 0.26 of the pattern is refined (0.6, 0.55 is √0.0074
    /// ≈ 0.086 from neuron 1's 0.57, 0.57).
    #[test]
    fn chapter4_a_proud_winner_is_refined_and_a_new_one_recruited() {
        let params = ProximityParams::default();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        let x = [0.6, 0.6];
        pi.reason(&x, &params, 0.63, 0.5, true);
        assert_eq!(
            pi.learn_outcome(0, &x, &params),
            Some((1, LearningOutcome::Recruited))
        );
        let near = [0.6, 0.55];
        pi.reason(&near, &params, 0.63, 0.5, true);
        assert_eq!(
            pi.learn_outcome(0, &near, &params),
            Some((1, LearningOutcome::Refined))
        );
    }

    /// Eq. (18)'s learning winner is chosen among column k's own proud neurons: in column 1,
    /// neuron 2 (w = (0.7, 0.7)) is proud and within O = 0.26 of x = (0.55, 0.55)
    /// (||x − w_2|| = √0.045 = 0.212), so it is refined although free neuron 1 (w = (0.5, 0.5),
    /// √0.005 = 0.071 away) is nearer; column 0, seeing the same input, has no proud neuron.
    #[test]
    fn chapter4_learning_reads_the_columns_own_proud_neurons() {
        let params = ProximityParams::default();
        let mut pi = alike_columns(&params, 2, &[[0.0, 0.0], [0.5, 0.5], [0.7, 0.7]]);
        pi.set_proud(1, 2, true);
        assert_eq!(pi.proud(0), &[false, false, false]);
        assert_eq!(pi.proud(1), &[false, false, true]);
        let x = [0.55, 0.55, 0.55, 0.55];
        pi.reason(&x, &params, 0.63, 0.5, true);
        assert_eq!(pi.winners(), &[Some(1), Some(2)]);
        assert_eq!(
            pi.learn_outcome(1, &x, &params),
            Some((2, LearningOutcome::Refined))
        );
        // Eq. (19): only the neuron that learned has its rate decayed, η_j ← 0.6·η_j from
        // η_j(0) = 0.7: 0.42 (0.7·0.6 rounds to the double nearest 0.42).
        assert_eq!(pi.learning_rates(0), &[0.7, 0.7, 0.7]);
        assert_eq!(pi.learning_rates(1), &[0.7, 0.7, 0.7 * 0.6]);
        assert!((pi.learning_rates(1)[2] - 0.42).abs() < 1e-15);
        // Only column 1's neuron 2 moved, towards x: 0.7 + 0.7·(0.55 − 0.7) = 0.595.
        assert_eq!(pi.weights_of(0, 2), &[0.7, 0.7]);
        for w in pi.weights_of(1, 2) {
            assert!((w - 0.595).abs() < 1e-12, "{w}");
        }
    }

    /// Eq. (3) in every column at once (ch. 3): each column's winner grows by φ = 0.028, the
    /// others decay by σ = 0.013, from e(0) = 1: 1.028 and 0.987 after one reasoning, 1.028² =
    /// 1.056784 and 0.987² = 0.974169 after two. Three columns of two neurons, w = 0 and 1, all
    /// seeing 0.2 (neuron 0 nearest) but column 2, seeing 0.9 (neuron 1).
    #[test]
    fn chapter3_activity_follows_eq3_in_every_column() {
        let params = chapter3();
        let mut pi = alike_columns(&params, 3, &[[0.0], [1.0]]);
        let x = [0.2, 0.2, 0.9];
        let expected = [(1.028, 0.987), (1.056784, 0.974169)];
        for (round, (grown, decayed)) in expected.into_iter().enumerate() {
            pi.reason(&x, &params, 0.63, 0.5, true);
            for (k, winner) in [(0, 0), (1, 0), (2, 1)] {
                let e = pi.activities(k);
                assert_eq!(e.len(), 2, "column {k}'s own neurons");
                assert!(
                    (e[winner] - grown).abs() < 1e-12,
                    "round {round} column {k}: {e:?}"
                );
                assert!(
                    (e[1 - winner] - decayed).abs() < 1e-12,
                    "round {round} column {k}: {e:?}"
                );
            }
        }
    }

    #[test]
    fn chapter4_winner_without_proud_neurons_is_the_nearest() {
        let params = ProximityParams::default();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        pi.reason(&[0.6, 0.6], &params, 0.63, 0.5, true);
        assert_eq!(pi.winners(), &[Some(1)]);
        let d2: f64 = 0.02;
        assert!((pi.outputs()[0] - 0.06 * (-d2 / 0.5).exp()).abs() < 1e-15);
    }

    #[test]
    fn chapter4_proud_neurons_win_only_within_acceptance() {
        let params = ProximityParams::default();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        pi.set_proud(0, 2, true);
        // ||x − w_2|| = 0.566 < Θ = 0.63: the proud neuron wins although neuron 1 is nearer.
        pi.reason(&[0.6, 0.6], &params, 0.63, 0.5, true);
        assert_eq!(pi.winners(), &[Some(2)]);
        // With Θ = 0.2 it is not accepted, and the nearest non-proud neuron wins.
        pi.reason(&[0.6, 0.6], &params, 0.2, 0.5, true);
        assert_eq!(pi.winners(), &[Some(1)]);
        // All neurons proud, none within Θ: no winner, the column outputs 0.
        pi.set_proud(0, 0, true);
        pi.set_proud(0, 1, true);
        pi.reason(&[0.6, 0.6], &params, 0.05, 0.5, true);
        assert_eq!(pi.winners(), &[None]);
        assert_eq!(pi.outputs(), &[0.0]);
        // Ablation: without proud neurons the nearest wins whatever Θ.
        let flat = ProximityParams {
            proud_neurons: false,
            ..params
        };
        pi.reason(&[0.6, 0.6], &flat, 0.05, 0.5, true);
        assert_eq!(pi.winners(), &[Some(1)]);
    }

    #[test]
    fn chapter4_learning_adds_a_proud_neuron_with_decaying_rate() {
        let params = ProximityParams::default();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]]);
        let x = [0.6, 0.6];
        pi.reason(&x, &params, 0.63, 0.5, true);
        assert_eq!(pi.learn(0, &x, &params), Some(1));
        // Eq. (19) with η_1 = 0.7: w = 0.5 + 0.7·0.1 = 0.57, then η_1 = 0.42.
        assert!((pi.weights_of(0, 1)[0] - 0.57).abs() < 1e-12);
        assert!((pi.learning_rates(0)[1] - 0.42).abs() < 1e-12);
        // Eq. (20): u = 0.06 + 0.7·(0.6 − 0.06) = 0.438.
        assert!((pi.potentials(0)[1] - 0.438).abs() < 1e-12);
        assert_eq!(pi.proud(0), &[false, true, false]);
        // Only the winner learns in chapter 4.
        assert_eq!(pi.weights_of(0, 0), &[0.0, 0.0]);

        // A second, far pattern (distance > O = 0.26 from the proud neuron) goes to a new neuron.
        let far = [0.05, 0.1];
        pi.reason(&far, &params, 0.63, 0.5, true);
        assert_eq!(pi.learn(0, &far, &params), Some(0));
        // A near pattern (within O) refines the proud neuron with its decayed rate.
        let near = [0.6, 0.55];
        pi.reason(&near, &params, 0.63, 0.5, true);
        assert_eq!(pi.learn(0, &near, &params), Some(1));
        assert!((pi.weights_of(0, 1)[0] - (0.57 + 0.42 * 0.03)).abs() < 1e-12);
        assert!((pi.potentials(0)[1] - (0.438 + 0.7 * (0.6 - 0.438))).abs() < 1e-12);
    }

    #[test]
    fn punishment_pulls_a_columns_potentials_towards_zero() {
        let params = ProximityParams::default();
        let mut pi = column(&params, &[[0.0, 0.0], [0.5, 0.5]]);
        pi.punish_column(0, 0.45 * 2.0 / 5.0);
        for &u in pi.potentials(0) {
            assert!((u - 0.06 * (1.0 - 0.18)).abs() < 1e-15);
        }
    }
}
