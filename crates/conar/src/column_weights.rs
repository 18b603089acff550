//! The weights of a competitive repertoire (PI, CI): q columns of l neurons of g inputs, and the
//! distances ||x^k − w_j^k|| every reasoning computes (eqs. 2, 4, 15-17).
//!
//! The weights are kept in two layouts. `[column][neuron][input]` is the model's (and the state
//! file's): learning reads and writes one neuron's vector. `[column][input][neuron]` is derived
//! from it and serves the reasoning: with the l neurons of a column side by side, the l
//! distances are computed together, input by input, in loops the compiler vectorises. Each
//! neuron's sum still runs over its inputs in order, from the first term, with the same
//! operations, and `sqrt` is correctly rounded in either form: the distances are the same bits
//! as [`euclidean`]'s (tested below).
//!
//! A column whose input vector has the same bits as at its last reasoning, and whose weights
//! have not changed since, has the same distances: they are left as they are instead of
//! recomputed. Colour
//! readings only change when a ray's object changes, and a distance column in open space reads
//! 1 on every sensor, so most CI columns and some PI columns are skipped in a typical iteration.

use crate::derived::Derived;
use serde::{Deserialize, Serialize};

/// ||x − w||, the Euclidean distance between an input vector and a weight vector: the terms
/// (x_i − w_i)² summed in input order.
#[inline]
pub(crate) fn euclidean(x: &[f64], w: &[f64]) -> f64 {
    x.iter()
        .zip(w)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt()
}

/// w_j^k of one repertoire.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub(crate) struct ColumnWeights {
    /// `[column][neuron][input]`.
    by_neuron: Vec<f64>,
    /// `[column][input][neuron]`, rebuilt from `by_neuron` when empty (after loading a state).
    #[serde(skip)]
    by_input: Derived<Vec<f64>>,
    #[serde(skip)]
    memo: Derived<Memo>,
}

/// The last input vector of each column.
#[derive(Clone, Debug, Default)]
struct Memo {
    /// `[column][input]`, as bits.
    inputs: Vec<u64>,
    /// Whether the column's distances were computed from these inputs and its current weights.
    valid: Vec<bool>,
}

impl ColumnWeights {
    /// The weights `[column][neuron][input]` of `columns` columns of `neurons` neurons, with the
    /// caches built at once, so that reasoning allocates nothing. (After loading a state they
    /// are rebuilt by the first reasoning.)
    pub fn new(by_neuron: Vec<f64>, columns: usize, neurons: usize, inputs: usize) -> Self {
        debug_assert_eq!(by_neuron.len(), columns * neurons * inputs);
        let mut weights = Self {
            by_neuron,
            by_input: Derived(Vec::new()),
            memo: Derived(Memo {
                inputs: vec![0; columns * inputs],
                valid: vec![false; columns],
            }),
        };
        weights.transposed(neurons, inputs);
        weights
    }

    /// The weight vector of neuron `cell` (= column · l + neuron).
    pub fn neuron(&self, cell: usize, inputs: usize) -> &[f64] {
        &self.by_neuron[cell * inputs..(cell + 1) * inputs]
    }

    /// Changes neuron `cell`'s weights: `update(i, w_i)` for each input i in order.
    pub fn update_neuron(
        &mut self,
        cell: usize,
        neurons: usize,
        inputs: usize,
        mut update: impl FnMut(usize, &mut f64),
    ) {
        let w = &mut self.by_neuron[cell * inputs..(cell + 1) * inputs];
        for (i, w) in w.iter_mut().enumerate() {
            update(i, w);
        }
        let (column, j) = (cell / neurons, cell % neurons);
        if let Some(valid) = self.memo.0.valid.get_mut(column) {
            *valid = false;
        }
        let t = &mut self.by_input.0;
        if !t.is_empty() {
            for (i, &w) in w.iter().enumerate() {
                t[(column * inputs + i) * neurons + j] = w;
            }
        }
    }

    fn transposed(&mut self, neurons: usize, inputs: usize) -> &[f64] {
        if self.by_input.0.len() != self.by_neuron.len() {
            let cells = self.by_neuron.len() / inputs.max(1);
            let mut t = vec![0.0; self.by_neuron.len()];
            for cell in 0..cells {
                let (column, j) = (cell / neurons, cell % neurons);
                for i in 0..inputs {
                    t[(column * inputs + i) * neurons + j] = self.by_neuron[cell * inputs + i];
                }
            }
            self.by_input.0 = t;
        }
        &self.by_input.0
    }

    /// ||x − w_j^k|| of every neuron j of `column` into `out` (l values): eq. (2)'s distances.
    ///
    /// `out` must be the column's slot of the repertoire's own distance buffer, holding what the
    /// last call for the column wrote: when the inputs have the same bits as then and the
    /// weights have not changed, it is left as it is and the call returns false. Returns true
    /// when the distances were computed.
    pub fn distances(
        &mut self,
        column: usize,
        neurons: usize,
        inputs: usize,
        x: &[f64],
        out: &mut [f64],
    ) -> bool {
        debug_assert_eq!(out.len(), neurons);
        let memo = &mut self.memo.0;
        if memo.valid.len() <= column {
            memo.inputs.resize((column + 1) * inputs, 0);
            memo.valid.resize(column + 1, false);
        }
        let last_x = &mut memo.inputs[column * inputs..(column + 1) * inputs];
        // Compared in full, without an early exit: one branch instead of one per input.
        let same = last_x
            .iter()
            .zip(x)
            .fold(true, |same, (&a, b)| same & (a == b.to_bits()));
        if memo.valid[column] && same {
            return false;
        }
        for (a, b) in last_x.iter_mut().zip(x) {
            *a = b.to_bits();
        }
        memo.valid[column] = true;
        if inputs == 0 {
            out.fill(euclidean(&[], &[]));
        } else {
            let block =
                &self.transposed(neurons, inputs)[column * inputs * neurons..][..inputs * neurons];
            compute_distances(block, x, out);
        }
        true
    }
}

/// The distances of one column from its `[input][neuron]` block.
fn compute_distances(block: &[f64], x: &[f64], out: &mut [f64]) {
    // The thesis's column of 12 neurons gets a copy with the accumulators in registers, in
    // 4-wide AVX registers where the processor has them.
    if let Ok(out) = <&mut [f64; 12]>::try_from(&mut *out) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the one requirement of calling an `avx` function is a processor with
            // AVX, checked just above.
            #[allow(unsafe_code)]
            return unsafe { column_distances_avx::<12>(block, x, out) };
        }
        return column_distances::<12>(block, x, out);
    }
    let neurons = out.len();
    let mut rows = block.chunks_exact(neurons);
    let first = rows.next().expect("inputs > 0");
    for (d, &w) in out.iter_mut().zip(first) {
        *d = (x[0] - w) * (x[0] - w);
    }
    for (row, &xi) in rows.zip(&x[1..]) {
        for (d, &w) in out.iter_mut().zip(row) {
            *d += (xi - w) * (xi - w);
        }
    }
    for d in out.iter_mut() {
        *d = d.sqrt();
    }
}

/// [`column_distances`] compiled for AVX: the same operations in the same order on each lane
/// (Rust never fuses a multiply and an add, and `vsqrtpd` rounds as `sqrtsd` does), so the same
/// bits, four neurons per instruction instead of two.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn column_distances_avx<const L: usize>(block: &[f64], x: &[f64], out: &mut [f64; L]) {
    column_distances::<L>(block, x, out)
}

/// [`ColumnWeights::distances`] for `L` neurons known at compile time.
#[inline(always)]
fn column_distances<const L: usize>(block: &[f64], x: &[f64], out: &mut [f64; L]) {
    let mut acc = [0.0f64; L];
    let mut rows = block.chunks_exact(L);
    let first: &[f64; L] = rows.next().expect("inputs > 0").try_into().expect("L");
    for j in 0..L {
        acc[j] = (x[0] - first[j]) * (x[0] - first[j]);
    }
    for (row, &xi) in rows.zip(&x[1..]) {
        let row: &[f64; L] = row.try_into().expect("L");
        for j in 0..L {
            acc[j] += (xi - row[j]) * (xi - row[j]);
        }
    }
    for j in 0..L {
        out[j] = acc[j].sqrt();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn portable_and_avx_kernels_agree_with_the_plain_sum() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for inputs in 1..10 {
            let block: Vec<f64> = (0..12 * inputs).map(|_| rng.random::<f64>()).collect();
            let x: Vec<f64> = (0..inputs).map(|_| rng.random::<f64>()).collect();
            let mut portable = [0.0; 12];
            column_distances::<12>(&block, &x, &mut portable);
            let mut dispatched = [0.0; 12];
            compute_distances(&block, &x, &mut dispatched);
            for j in 0..12 {
                let w: Vec<f64> = (0..inputs).map(|i| block[i * 12 + j]).collect();
                let plain = euclidean(&x, &w);
                assert_eq!(portable[j].to_bits(), plain.to_bits());
                assert_eq!(dispatched[j].to_bits(), plain.to_bits());
            }
        }
    }

    proptest! {
        /// The column kernel gives euclidean()'s bits, for the thesis's 12 neurons and others,
        /// before and after a learning update.
        #[test]
        fn column_distances_equal_the_plain_sum(
            seed in any::<u64>(),
            neurons in 1usize..16,
            inputs in 0usize..9,
        ) {
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let columns = 3;
            let n = columns * neurons * inputs;
            let mut w = ColumnWeights::new(
                (0..n).map(|_| rng.random::<f64>()).collect(),
                columns,
                neurons,
                inputs,
            );
            let x: Vec<f64> = (0..columns * inputs).map(|_| rng.random::<f64>()).collect();
            // One buffer per column, as the repertoires keep them.
            let mut out = vec![vec![0.0; neurons]; columns];
            for round in 0..2 {
                for k in 0..columns {
                    w.distances(k, neurons, inputs, &x[k * inputs..(k + 1) * inputs], &mut out[k]);
                    for (j, d) in out[k].iter().enumerate() {
                        let plain = euclidean(
                            &x[k * inputs..(k + 1) * inputs],
                            w.neuron(k * neurons + j, inputs),
                        );
                        prop_assert_eq!(d.to_bits(), plain.to_bits(), "round {} column {} neuron {}", round, k, j);
                    }
                }
                // The same inputs again: left as they are, not recomputed.
                let again = w.distances(0, neurons, inputs, &x[..inputs], &mut out[0]);
                prop_assert!(!again);
                if inputs > 0 {
                    w.update_neuron(neurons + neurons / 2, neurons, inputs, |i, w| *w += 0.1 * (x[i] - *w));
                }
            }
        }
    }
}
