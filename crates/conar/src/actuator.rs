//! Actuator network: r first-layer neurons, each tied to a fixed direction adjustment, and one
//! output neuron (ch. 3.3, fig. 3.5).

use crate::derived::Derived;
use crate::elementary::{exp, tanh, tanh_in_place};
use crate::params::{ActuatorParams, OutputWeights};
use crate::wiring::uniform_weights;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The actuator network: r first-layer neurons (eq. 6) with learnable weights from all 2q AR and
/// RR outputs, and the output neuron (eq. 7) that turns their activations into Δ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorNetwork {
    neurons: usize,
    inputs: usize,
    /// w_ji: `[neuron j][input i]`, inputs being AR's q outputs then RR's q outputs.
    weights: Vec<f64>,
    /// The fixed direction w_j of each first-layer neuron (eq. 7), degrees.
    directions: Vec<f64>,
    /// y_j of the last reasoning (eq. 6), or the innate activation on a contact iteration.
    activation: Vec<f64>,
    /// What [`Self::reason_sparse`] derives from the weights.
    #[serde(skip)]
    derived: Derived<DerivedWeights>,
    /// The two partial sums of eq. (6) per neuron, AR's then RR's (reused buffers).
    #[serde(skip)]
    sums: Derived<Vec<f64>>,
}

/// Finite with its sign bit clear (1 with the sign of v is +1; NaN fails `<=`): the sparse
/// reasoning's condition on every weight and input.
#[inline(always)]
fn is_clear(v: f64) -> bool {
    (1.0f64.copysign(v) > 0.0) & (v <= f64::MAX)
}

/// Eq. (6)'s sums: `sums[j] += w_ji · x_i` for each input i of `indices` in order, all neurons j
/// together, from the transposed weights `by_input` (`[input][neuron]`).
#[inline(always)]
fn add_inputs(sums: &mut [f64], by_input: &[f64], indices: &[u16], x: impl Fn(usize) -> f64) {
    let neurons = sums.len();
    for &i in indices {
        let (row, x) = (&by_input[i as usize * neurons..][..neurons], x(i as usize));
        for (s, &w) in sums.iter_mut().zip(row) {
            *s += w * x;
        }
    }
}

/// Eq. (6)'s sums over one layer's non-zero inputs, as [`add_inputs`] adds them (input `i` of
/// the network being `x[i − first]`).
/// The thesis's 30 neurons get their sums in registers, in 4-wide AVX registers where the
/// processor has them: the same additions in the same order, so the same bits.
#[inline]
fn add_layer_inputs(sums: &mut [f64], by_input: &[f64], indices: &[u16], x: &[f64], first: usize) {
    let input = |i: usize| x[i - first];
    if let Ok(sums) = <&mut [f64; 30]>::try_from(&mut *sums) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the one requirement of calling an `avx` function is a processor with
            // AVX, checked just above.
            #[allow(unsafe_code)]
            return unsafe { add_inputs_30_avx(sums, by_input, indices, input) };
        }
        return add_inputs_in_registers(sums, by_input, indices, input);
    }
    add_inputs(sums, by_input, indices, input);
}

/// [`add_inputs`] with `R` sums kept in registers across the inputs rather than loaded and
/// stored for each.
#[inline(always)]
fn add_inputs_in_registers<const R: usize>(
    sums: &mut [f64; R],
    by_input: &[f64],
    indices: &[u16],
    x: impl Fn(usize) -> f64,
) {
    let mut acc = *sums;
    for &i in indices {
        let row: &[f64; R] = by_input[i as usize * R..][..R]
            .try_into()
            .expect("R weights");
        let x = x(i as usize);
        for j in 0..R {
            acc[j] += row[j] * x;
        }
    }
    *sums = acc;
}

/// [`add_inputs_in_registers`] of 30 sums, compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn add_inputs_30_avx(
    sums: &mut [f64; 30],
    by_input: &[f64],
    indices: &[u16],
    x: impl Fn(usize) -> f64,
) {
    add_inputs_in_registers(sums, by_input, indices, x)
}

/// The weights as the sparse reasoning reads them, rebuilt in place after each learning.
#[derive(Clone, Debug, Default)]
struct DerivedWeights {
    /// Whether the fields below describe the current weights.
    valid: bool,
    /// Whether every weight is finite with its sign bit clear (the sparse path's condition).
    clear: bool,
    /// w_ji transposed, `[input i][neuron j]`: one input's weights to every neuron side by
    /// side, so that its terms are added to the r sums together.
    by_input: Vec<f64>,
}

/// Eq. (7)'s constant weights: w_j = 15(2j − r)/r as printed, or the symmetric reading
/// 15(2j − r − 1)/(r − 1), whose mean is 0, so a saturated network goes straight rather than
/// curving left for ever (docs/model.md section 7.3); for j = 1..r, scaled to `max_turn`.
pub fn direction_weights(neurons: usize, max_turn: f64, reading: OutputWeights) -> Vec<f64> {
    let r = neurons as f64;
    (1..=neurons)
        .map(|j| {
            let j = j as f64;
            match reading {
                OutputWeights::Printed => max_turn * (2.0 * j - r) / r,
                OutputWeights::Symmetric => max_turn * (2.0 * j - r - 1.0) / (r - 1.0),
            }
        })
        .collect()
}

/// Eq. (7): y = Σ w_j x̄_j with x̄_j = x_j / Σ_p x_p; zero when no neuron is active.
pub fn normalised_direction(activation: &[f64], directions: &[f64]) -> f64 {
    let total: f64 = activation.iter().sum();
    if total <= f64::MIN_POSITIVE {
        return 0.0;
    }
    activation
        .iter()
        .zip(directions)
        .map(|(x, w)| w * x)
        .sum::<f64>()
        / total
}

/// The innate activation y_j = h(j, v) = exp(−(j − v)²/(2σ²)), σ = r/5, j = 1..r (ch. 3.5).
pub fn innate_activation(v: f64, sigma: f64, out: &mut [f64]) {
    for (index, y) in out.iter_mut().enumerate() {
        let d = (index + 1) as f64 - v;
        *y = exp(-(d * d) / (2.0 * sigma * sigma));
    }
}

impl ActuatorNetwork {
    /// `params.neurons` first-layer neurons reading `inputs` (2q) values, their weights w_ji
    /// drawn uniformly in [0, `weight_init_max`], their directions w_j those of eq. (7).
    pub fn new(inputs: usize, params: &ActuatorParams, rng: &mut impl Rng) -> Self {
        let neurons = params.neurons;
        Self {
            neurons,
            inputs,
            weights: uniform_weights(neurons * inputs, [0.0, params.weight_init_max], rng),
            directions: direction_weights(neurons, params.max_turn_deg, params.output_weights),
            activation: vec![0.0; neurons],
            // Sized now, so that reasoning allocates nothing (after loading a state, the first
            // reasoning sizes them).
            derived: Derived(DerivedWeights {
                by_input: Vec::with_capacity(neurons * inputs),
                ..DerivedWeights::default()
            }),
            sums: Derived(Vec::with_capacity(2 * neurons)),
        }
    }

    /// Eq. (6): y_j = g(Σ_i x_ji w_ji) with g(a) = tanh(slope · a) (glibc's tanh, computed by
    /// [`crate::elementary`]); then eq. (7). `ar` and `rr`
    /// are the second layer's outputs. Returns the direction adjustment in degrees.
    pub fn reason(&mut self, ar: &[f64], rr: &[f64], slope: f64) -> f64 {
        let q = ar.len();
        if self.reason_sparse(ar, rr, slope) {
            return self.direction();
        }
        for j in 0..self.neurons {
            let w = &self.weights[j * self.inputs..(j + 1) * self.inputs];
            let a: f64 = w[..q].iter().zip(ar).map(|(w, x)| w * x).sum::<f64>()
                + w[q..].iter().zip(rr).map(|(w, x)| w * x).sum::<f64>();
            self.activation[j] = slope * a;
        }
        tanh_in_place(&mut self.activation);
        self.direction()
    }

    /// Eq. (6) over the non-zero inputs only, bit-identical to the dense sums: AR and RR outputs
    /// are mostly exactly 0. When every weight and input is finite with its sign bit clear (the
    /// model keeps them in [0, 1]), every term w·x is ≥ +0 and a skipped term (x = +0) is +0;
    /// adding +0 to the running sum changes nothing except turning the fold's initial −0 into
    /// +0, which the final `+ 0.0` restores. Returns false (nothing done) when the condition
    /// does not hold, and the caller takes the dense path.
    fn reason_sparse(&mut self, ar: &[f64], rr: &[f64], slope: f64) -> bool {
        const MAX_INPUTS: usize = 256;
        let q = ar.len();
        if rr.len() != q || self.inputs != 2 * q || self.inputs > MAX_INPUTS {
            return false;
        }
        // In a form the compiler vectorises.
        let clear = |v: &[f64]| v.iter().fold(true, |ok, &x| ok & is_clear(x));
        let (neurons, inputs) = (self.neurons, self.inputs);
        let derived = &mut self.derived.0;
        if !derived.valid {
            let weights = &self.weights;
            derived.clear = clear(weights);
            derived.by_input.clear();
            derived.by_input.extend(
                (0..inputs * neurons).map(|c| weights[(c % neurons) * inputs + c / neurons]),
            );
            derived.valid = true;
        }
        if !(derived.clear && clear(ar) && clear(rr)) {
            return false;
        }
        // The indices of the non-zero inputs, AR's then RR's, without a branch per input
        // (which inputs are zero is data): each index is written, and kept by advancing.
        let mut nz = [0u16; MAX_INPUTS + 1];
        let mut n = 0;
        for (i, &x) in ar.iter().chain(rr).enumerate() {
            nz[n] = i as u16;
            n += usize::from(x != 0.0);
        }
        // AR's inputs come first: they are the indices below q.
        let n_ar = nz[..n].partition_point(|&i| usize::from(i) < q);
        if n == 0 {
            // Every sum is +0: y_j = tanh(slope · (+0 + +0)) for all j.
            let y = tanh(slope * (0.0f64 + 0.0f64));
            self.activation.fill(y);
            return true;
        }
        // Each neuron's two sums run over its non-zero inputs in input order, as the dense
        // sums do; the neurons' sums advance together, one input at a time.
        let sums = &mut self.sums.0;
        sums.clear();
        sums.resize(2 * neurons, -0.0);
        let (s_ar, s_rr) = sums.split_at_mut(neurons);
        let by_input = &derived.by_input;
        add_layer_inputs(s_ar, by_input, &nz[..n_ar], ar, 0);
        add_layer_inputs(s_rr, by_input, &nz[n_ar..n], rr, q);
        for ((y, &a), &r) in self.activation.iter_mut().zip(&*s_ar).zip(&*s_rr) {
            *y = slope * ((a + 0.0) + (r + 0.0));
        }
        tanh_in_place(&mut self.activation);
        true
    }

    /// Eq. (7) on the current first-layer activation.
    pub fn direction(&self) -> f64 {
        normalised_direction(&self.activation, &self.directions)
    }

    /// Drives the first layer with the innate activation h(j, v) (a reflex) and returns the
    /// direction it produces through eq. (7).
    pub fn drive_innate(&mut self, v: f64, sigma: f64) -> f64 {
        innate_activation(v, sigma, &mut self.activation);
        self.direction()
    }

    /// Eq. (14): w_ji += η y_j x_i (1 − w_ji), with y_j the innate activation set by
    /// [`ActuatorNetwork::drive_innate`] and x_i the recomputed AR/RR outputs. With `only`,
    /// just that input (an index into AR's then RR's outputs) learns; the others count as zero.
    pub fn learn(&mut self, ar: &[f64], rr: &[f64], rate: f64, only: Option<usize>) {
        if !self.learn_sparse(ar, rr, rate, only) {
            self.learn_dense(ar, rr, rate, only);
        }
    }

    /// Eq. (14) on every weight.
    fn learn_dense(&mut self, ar: &[f64], rr: &[f64], rate: f64, only: Option<usize>) {
        let q = ar.len();
        let (neurons, inputs) = (self.neurons, self.inputs);
        let derived = &mut self.derived.0;
        // The transposed copy follows the weights it is built from; the "all clear" flag stays
        // exact while every new weight is clear too, and is rebuilt otherwise.
        let mut still_clear = derived.valid && derived.clear;
        for j in 0..neurons {
            let y = self.activation[j];
            let w = &mut self.weights[j * inputs..(j + 1) * inputs];
            for (i, w) in w.iter_mut().enumerate() {
                if only.is_some_and(|k| k != i) {
                    continue;
                }
                let x = if i < q { ar[i] } else { rr[i - q] };
                *w += rate * y * x * (1.0 - *w);
                if still_clear {
                    derived.by_input[i * neurons + j] = *w;
                    still_clear = is_clear(*w);
                }
            }
        }
        derived.valid = still_clear;
    }

    /// Eq. (14) on the weights of the non-zero inputs only, bit-identical to updating every
    /// weight: when every weight is finite with its sign bit clear and every η·y_j is finite,
    /// an input x_i = ±0 adds (η·y_j·x_i)·(1 − w_ji) = ±0 to w_ji, which leaves it as it was.
    /// AR's and RR's outputs are mostly exactly 0. Returns false (nothing done) when the
    /// condition does not hold, and the caller updates every weight.
    fn learn_sparse(&mut self, ar: &[f64], rr: &[f64], rate: f64, only: Option<usize>) -> bool {
        let q = ar.len();
        let (neurons, inputs) = (self.neurons, self.inputs);
        let derived = &mut self.derived.0;
        let applies = derived.valid
            && derived.clear
            && rr.len() == q
            && inputs == 2 * q
            && self.activation.iter().all(|&y| (rate * y).is_finite());
        if !applies {
            return false;
        }
        let mut still_clear = true;
        for (i, &x) in ar.iter().chain(rr).enumerate() {
            if x == 0.0 || only.is_some_and(|k| k != i) {
                continue;
            }
            let to_every_neuron = &mut derived.by_input[i * neurons..][..neurons];
            for (j, (w_t, &y)) in to_every_neuron.iter_mut().zip(&self.activation).enumerate() {
                let w = &mut self.weights[j * inputs + i];
                *w += rate * y * x * (1.0 - *w);
                *w_t = *w;
                still_clear &= is_clear(*w);
            }
        }
        // A weight that is no longer clear also voids `clear`: the next reasoning rebuilds both.
        derived.valid = still_clear;
        true
    }

    /// Recomputes eq. (7)'s fixed directions after a parameter change.
    pub fn set_directions(&mut self, params: &ActuatorParams) {
        self.directions =
            direction_weights(params.neurons, params.max_turn_deg, params.output_weights);
    }

    /// y_j of every first-layer neuron: eq. (6) of the last reasoning, or h(j, v) on a contact
    /// iteration.
    pub fn activation(&self) -> &[f64] {
        &self.activation
    }

    /// The fixed direction w_j of each first-layer neuron (eq. 7), degrees, counter-clockwise
    /// positive.
    pub fn directions(&self) -> &[f64] {
        &self.directions
    }

    /// w_ji of first-layer neuron `neuron` (0-based): AR's q inputs, then RR's q.
    pub fn weights_of(&self, neuron: usize) -> &[f64] {
        &self.weights[neuron * self.inputs..(neuron + 1) * self.inputs]
    }

    /// The mean of all first-layer weights: a saturation diagnostic (rule (14) only ever
    /// strengthens, so a long run drives it towards 1).
    pub fn mean_weight(&self) -> f64 {
        self.weights.iter().sum::<f64>() / self.weights.len() as f64
    }

    /// The mean of all first-layer weights and the share of them above `saturated`.
    pub fn weight_summary(&self, saturated: f64) -> (f64, f64) {
        let n = self.weights.len() as f64;
        let above = self.weights.iter().filter(|&&w| w > saturated).count() as f64;
        (self.mean_weight(), above / n)
    }

    /// r, the number of first-layer neurons.
    pub fn neurons(&self) -> usize {
        self.neurons
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// A network of `neurons` first-layer neurons reading `inputs` values, its weights drawn
    /// from seed 0 (the tests that need known weights set them).
    fn network(inputs: usize, neurons: usize) -> ActuatorNetwork {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let params = ActuatorParams {
            neurons,
            ..ActuatorParams::default()
        };
        ActuatorNetwork::new(inputs, &params, &mut rng)
    }

    proptest::proptest! {
        /// The sparse path (transposed weights, zero inputs skipped, sums advanced together)
        /// gives the dense eq. (6)'s bits, before and after a learning event. Half the cases
        /// have the thesis's 30 neurons, whose sums are kept in (AVX) registers.
        #[test]
        fn sparse_reasoning_is_the_dense_sum(
            seed in proptest::prelude::any::<u64>(),
            q in 1usize..24,
            neurons in proptest::prop_oneof![proptest::strategy::Just(30usize), 2usize..40],
            zero_share in 0.0f64..1.0,
            only in proptest::option::of(0usize..48),
        ) {
            use rand::Rng;
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let params = ActuatorParams { neurons, ..ActuatorParams::default() };
            let mut net = ActuatorNetwork::new(2 * q, &params, &mut rng);
            let input = |rng: &mut ChaCha8Rng| -> Vec<f64> {
                (0..q)
                    .map(|_| match rng.random::<f64>() {
                        // Now and then −0, for which the sparse reasoning steps aside.
                        z if z < zero_share / 20.0 => -0.0,
                        z if z < zero_share => 0.0,
                        _ => rng.random(),
                    })
                    .collect()
            };
            for round in 0..3 {
                let (ar, rr) = (input(&mut rng), input(&mut rng));
                net.reason(&ar, &rr, 2.5);
                for j in 0..neurons {
                    let w = net.weights_of(j);
                    let a: f64 = w[..q].iter().zip(&ar).map(|(w, x)| w * x).sum::<f64>()
                        + w[q..].iter().zip(&rr).map(|(w, x)| w * x).sum::<f64>();
                    let dense = tanh(2.5 * a);
                    proptest::prop_assert_eq!(net.activation()[j].to_bits(), dense.to_bits(),
                        "round {} neuron {}", round, j);
                }
                net.drive_innate(3.0, neurons as f64 / 5.0);
                // Learning on the non-zero inputs only gives every weight's eq. (14) bits.
                let only = only.map(|k| k % (2 * q));
                let mut every_weight = net.clone();
                every_weight.learn_dense(&ar, &rr, 0.5, only);
                net.learn(&ar, &rr, 0.5, only);
                for j in 0..neurons {
                    let bits = |w: &[f64]| w.iter().map(|w| w.to_bits()).collect::<Vec<_>>();
                    proptest::prop_assert_eq!(bits(net.weights_of(j)),
                        bits(every_weight.weights_of(j)), "round {} neuron {}", round, j);
                }
                // The dense learning keeps the transposed copy up to date: the next reasoning
                // of the network that learnt by it (sparse, from that copy) has the same bits.
                let (ar, rr) = (input(&mut rng), input(&mut rng));
                net.reason(&ar, &rr, 2.5);
                every_weight.reason(&ar, &rr, 2.5);
                let bits = |y: &[f64]| y.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
                proptest::prop_assert_eq!(bits(net.activation()), bits(every_weight.activation()),
                    "round {}", round);
            }
        }
    }

    /// The sparse path at its largest, 256 inputs (q = 128), every one non-zero: it applies,
    /// and gives the dense eq. (6)'s sums (each y_j = tanh(Σ w_ji·0.5) with both halves
    /// summed in input order).
    #[test]
    fn the_sparse_reasoning_takes_up_to_256_inputs() {
        let mut net = network(256, 3);
        let (ar, rr) = (vec![0.5; 128], vec![0.5; 128]);
        assert!(net.reason_sparse(&ar, &rr, 1.0));
        for j in 0..3 {
            let w = net.weights_of(j);
            let sum = |w: &[f64]| w.iter().map(|w| w * 0.5).sum::<f64>();
            let dense = tanh(sum(&w[..128]) + sum(&w[128..]));
            assert_eq!(net.activation()[j].to_bits(), dense.to_bits(), "neuron {j}");
        }
        assert!(!network(258, 3).reason_sparse(&[0.5; 129], &[0.5; 129], 1.0));
    }

    /// The sparse reasoning takes only inputs and weights that are finite with the sign bit
    /// clear, and steps aside (false) otherwise; the dense eq. (6) then keeps its own bits.
    #[test]
    fn the_sparse_reasoning_takes_only_clear_inputs() {
        let mut net = network(4, 3);
        assert!(net.reason_sparse(&[0.0, 0.5], &[0.0, 1.0], 2.5));
        assert!(!net.reason_sparse(&[-0.0, 0.5], &[0.0, 1.0], 2.5));
        assert!(!net.reason_sparse(&[0.5, 0.5], &[0.5, f64::INFINITY], 2.5));
        // Every input −0: each dense sum is −0 (w · −0 = −0 for w ≥ 0, from the fold's −0, and
        // −0 + −0 = −0), so y_j = tanh(2.5 · −0) = −0. The sparse path skips every input
        // (−0 == 0) and would give tanh(+0) = +0.
        net.reason(&[-0.0, -0.0], &[-0.0, -0.0], 2.5);
        for y in net.activation() {
            assert_eq!(y.to_bits(), (-0.0f64).to_bits());
        }
    }

    /// The sparse reasoning steps aside when AR's and RR's outputs do not fill the 2q weights
    /// a neuron reads: one RR output too many (its index, 4, has no weights in a network of 4
    /// inputs), or outputs of one each for a network of 4 inputs (q = 1, 2q = 2 ≠ 4). The
    /// dense eq. (6) then reads w[..q] with AR and w[q..] with RR, as many as both have; the
    /// sparse learning steps aside for the same lengths.
    #[test]
    fn the_sparse_reasoning_steps_aside_when_the_lengths_do_not_match_the_weights() {
        let mut net = network(4, 3);
        net.weights = vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 0.5, 0.25];
        assert!(net.reason_sparse(&[0.5, 0.5], &[0.5, 0.5], 1.0));
        // Every q whose 2q inputs the network has, not only q = 2; and not q = 3 with 5 inputs
        // (2 + q = 5, but 2q = 6).
        assert!(network(6, 3).reason_sparse(&[0.5; 3], &[0.5; 3], 1.0));
        assert!(!network(5, 3).reason_sparse(&[0.5; 3], &[0.5; 3], 1.0));
        assert!(!net.reason_sparse(&[0.5, 0.5], &[0.5, 0.5, 0.5], 1.0));
        assert!(!net.reason_sparse(&[0.5], &[0.5], 1.0));
        // Neuron 0 with AR [1], RR [1] and q = 1: w[0]·1 + w[1]·1 = 0.1 + 0.2 = 0.3 (w[2] and
        // w[3] have no input to multiply).
        net.reason(&[1.0], &[1.0], 1.0);
        assert!((net.activation()[0] - 0.3f64.tanh()).abs() < 1e-15);
        // Neuron 2 with AR [1, 0], RR [0, 1, 1]: w[8]·1 + w[11]·1 = 0.9 + 0.25 (RR's third
        // output has no weight).
        net.reason(&[1.0, 0.0], &[0.0, 1.0, 1.0], 1.0);
        assert!((net.activation()[2] - 1.15f64.tanh()).abs() < 1e-15);
        // Learning steps aside the same way: RR's third output has no weight to teach, and
        // eq. (14) on every weight leaves it out.
        net.reason(&[0.5, 0.5], &[0.5, 0.5], 1.0);
        net.drive_innate(2.0, 1.0);
        let mut every_weight = net.clone();
        every_weight.learn_dense(&[0.5, 0.5], &[0.5, 0.5, 0.5], 0.5, None);
        net.learn(&[0.5, 0.5], &[0.5, 0.5, 0.5], 0.5, None);
        assert_eq!(net.weights, every_weight.weights);
        // A network of 6 inputs (q = 3) given outputs of 4 each: 2q = 8 inputs, two too many.
        let mut net = network(6, 3);
        net.reason(&[0.5; 3], &[0.5; 3], 1.0);
        net.drive_innate(2.0, 1.0);
        let mut every_weight = net.clone();
        every_weight.learn_dense(&[0.5; 4], &[0.5; 4], 0.5, None);
        net.learn(&[0.5; 4], &[0.5; 4], 0.5, None);
        assert_eq!(net.weights, every_weight.weights);
        // Given 3 + 3 outputs, which fill its 6 inputs, the sparse learning applies (the
        // reasoning before it has built the transposed copy).
        net.reason(&[0.5; 3], &[0.5; 3], 1.0);
        assert!(net.learn_sparse(&[0.5; 3], &[0.5; 3], 0.5, None));
    }

    /// The sparse learning skips the inputs that are 0, which leaves a clear weight as it was;
    /// a weight of −0 is not clear, and eq. (14) with x_i = +0 turns it into +0:
    /// −0 + (0.5 · y · 0)·(1 − (−0)) = −0 + (+0) = +0 for y > 0. The reasoning before it has
    /// built the transposed copy and found a weight that is not clear, so learning must take
    /// every weight.
    #[test]
    fn a_weight_that_is_not_clear_learns_by_the_dense_rule() {
        let mut net = network(2, 2);
        net.weights = vec![-0.0, 0.5, 0.5, 0.5];
        net.reason(&[0.0], &[0.5], 1.0);
        net.drive_innate(1.0, 1.0);
        assert!(net.activation().iter().all(|&y| y > 0.0));
        net.learn(&[0.0], &[0.5], 0.5, None);
        assert_eq!(net.weights_of(0)[0].to_bits(), 0.0f64.to_bits());
    }

    /// A weight the sparse learning makes negative (not clear) voids the transposed copy, so
    /// that the next reasoning rebuilds it and, finding the weight, takes the dense path. A
    /// negative activation does it: w = 0.1 + 1·(−1)·1·(1 − 0.1) = −0.8 (an activation the
    /// model does not reach, whose sums of clear weights and inputs are ≥ 0, but the network's
    /// API allows).
    #[test]
    fn a_weight_turned_negative_voids_the_transposed_copy() {
        let mut net = network(2, 1);
        net.weights = vec![0.1, 0.1];
        assert!(net.reason_sparse(&[1.0], &[1.0], 1.0));
        net.activation = vec![-1.0];
        assert!(net.learn_sparse(&[1.0], &[0.0], 1.0, None));
        assert!((net.weights[0] + 0.8).abs() < 1e-15);
        assert!(!net.derived.0.valid);
        assert!(!net.reason_sparse(&[1.0], &[1.0], 1.0));
    }

    /// The saturation diagnostics: the mean of the r·2q weights, and the share strictly above
    /// the threshold.
    #[test]
    fn the_weight_summary_is_the_mean_and_the_share_above_the_threshold() {
        let mut net = network(2, 2);
        net.weights = vec![0.2, 0.4, 0.6, 0.8];
        // (0.2 + 0.4 + 0.6 + 0.8) / 4 = 0.5; above 0.7: 0.8 only, 1 of 4; above 0.6: still 0.8
        // only (0.6 is not above itself).
        assert!((net.mean_weight() - 0.5).abs() < 1e-15);
        let (mean, share) = net.weight_summary(0.7);
        assert!((mean - 0.5).abs() < 1e-15);
        assert_eq!(share, 0.25);
        assert_eq!(net.weight_summary(0.6).1, 0.25);
    }

    #[test]
    fn direction_weights_printed_and_symmetric() {
        let printed = direction_weights(30, 15.0, OutputWeights::Printed);
        assert_eq!(printed[0], -14.0);
        assert_eq!(printed[29], 15.0);
        assert!((printed.iter().sum::<f64>() / 30.0 - 0.5).abs() < 1e-12);
        let symmetric = direction_weights(30, 15.0, OutputWeights::Symmetric);
        assert_eq!(symmetric[0], -15.0);
        assert_eq!(symmetric[29], 15.0);
        assert!(symmetric.iter().sum::<f64>().abs() < 1e-12);
        // A network's own: 4 neurons turning at most 10°, the symmetric reading,
        // w_j = 10·(2j − 5)/3 for j = 1..4: −10, −10/3, 10/3, 10.
        let params = ActuatorParams {
            neurons: 4,
            max_turn_deg: 10.0,
            output_weights: OutputWeights::Symmetric,
            ..ActuatorParams::default()
        };
        let net = ActuatorNetwork::new(2, &params, &mut ChaCha8Rng::seed_from_u64(0));
        let expected = [-10.0, -10.0 / 3.0, 10.0 / 3.0, 10.0];
        assert_eq!((net.directions().len(), net.neurons()), (4, 4));
        for (w, e) in net.directions().iter().zip(expected) {
            assert!((w - e).abs() < 1e-12, "{w} {e}");
        }
    }

    #[test]
    fn eq7_is_a_normalised_sum_and_zero_without_input() {
        let w = [-15.0, 0.0, 15.0];
        assert_eq!(normalised_direction(&[0.0, 0.0, 0.0], &w), 0.0);
        assert_eq!(normalised_direction(&[1.0, 0.0, 0.0], &w), -15.0);
        assert!((normalised_direction(&[0.5, 0.5, 1.0], &w) - 3.75).abs() < 1e-12);
        // Saturation: every neuron at 1 gives the mean of the w_j.
        assert_eq!(normalised_direction(&[1.0, 1.0, 1.0], &w), 0.0);
    }

    #[test]
    fn eq6_is_tanh_with_slope() {
        let mut net = network(4, 3);
        assert_eq!(net.reason(&[0.0, 0.0], &[0.0, 0.0], 2.5), 0.0);
        let a: f64 = net.weights_of(1)[1] * 0.5 + net.weights_of(1)[3] * 1.0;
        net.reason(&[0.0, 0.5], &[0.0, 1.0], 2.5);
        assert!((net.activation()[1] - (2.5 * a).tanh()).abs() < 1e-15);
    }

    #[test]
    fn learning_can_be_limited_to_the_contact_columns_input() {
        let mut net = network(4, ActuatorParams::default().neurons);
        net.drive_innate(10.0, 6.0);
        let before: Vec<Vec<f64>> = (0..30).map(|j| net.weights_of(j).to_vec()).collect();
        // AR outputs [0.5, 0.5], RR outputs [0.5, 0.5]; only RR neuron 1 (input 3) learns.
        net.learn(&[0.5, 0.5], &[0.5, 0.5], 0.4, Some(3));
        for (j, old) in before.iter().enumerate() {
            let new = net.weights_of(j);
            assert_eq!(&new[..3], &old[..3]);
            assert!(new[3] > old[3]);
        }
    }

    #[test]
    fn innate_activation_peaks_at_v_and_learning_follows_eq14() {
        let mut net = network(2, ActuatorParams::default().neurons);
        let turn = net.drive_innate(30.0, 6.0);
        assert_eq!(net.activation()[29], 1.0);
        assert!((net.activation()[23] - (-36.0f64 / 72.0).exp()).abs() < 1e-15);
        assert!(turn > 5.0 && turn <= 15.0, "{turn}");
        let before = net.weights_of(29).to_vec();
        net.learn(&[0.0], &[0.5], 0.4, None);
        let after = net.weights_of(29);
        assert_eq!(after[0], before[0]);
        assert!((after[1] - (before[1] + 0.4 * 1.0 * 0.5 * (1.0 - before[1]))).abs() < 1e-15);
    }
}
