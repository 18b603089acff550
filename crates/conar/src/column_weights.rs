//! The weights of a competitive repertoire (PI, CI): q columns of l neurons of g inputs, and the
//! squared distances ||x^k − w_j^k||² every reasoning computes (eqs. 2, 4, 15-17).
//!
//! The square root is left to the repertoires: a winner search needs it for one neuron, not
//! twelve ([`crate::nearest`]), and `sqrt` is the slowest instruction of the kernel.
//!
//! The weights are kept in two layouts. `[column][neuron][input]` is the model's (and the state
//! file's): learning reads and writes one neuron's vector. `[column][input][neuron]` is derived
//! from it and serves the reasoning: with the l neurons of a column side by side, the l
//! distances are computed together, input by input, in loops the compiler vectorises. Each
//! neuron's sum still runs over its inputs in order, from the first term, with the same
//! operations: the sums are the same bits as [`squared_euclidean`]'s (tested below).
//!
//! A column whose input vector has the same bits as at its last reasoning, and whose weights
//! have not changed since, has the same distances: they are left as they are instead of
//! recomputed. Colour
//! readings only change when a ray's object changes, and a distance column in open space reads
//! 1 on every sensor, so most CI columns and some PI columns are skipped in a typical iteration.

use crate::derived::Derived;
use serde::{Deserialize, Serialize};

/// ||x − w||², the squared Euclidean distance between an input vector and a weight vector: the
/// terms (x_i − w_i)² summed in input order. (Its correctly rounded `sqrt` is the distance.)
#[inline]
pub(crate) fn squared_euclidean(x: &[f64], w: &[f64]) -> f64 {
    x.iter().zip(w).map(|(a, b)| (a - b) * (a - b)).sum::<f64>()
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
    /// Whether the last call computed the column (rather than leaving it).
    recomputed: Vec<bool>,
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
            memo: Derived(Memo::new(columns, inputs)),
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

    /// ||x^k − w_j^k||² of every neuron j of every column k into `out` (`[column][neuron]`),
    /// from the columns' input vectors `x` (`[column][input]`): the squares of eq. (2)'s
    /// distances.
    ///
    /// `out` must be the repertoire's own buffer, holding what the last call wrote: a
    /// column whose inputs have the same bits as then, and whose weights have not changed, is
    /// left as it is. [`ColumnWeights::recomputed`] tells which columns were computed.
    pub fn all_squared_distances(
        &mut self,
        neurons: usize,
        inputs: usize,
        x: &[f64],
        out: &mut [f64],
    ) {
        let columns = out.len() / neurons.max(1);
        let memo = &mut self.memo.0;
        if memo.valid.len() != columns || memo.inputs.len() != columns * inputs {
            // Only after loading a state: the caches are built with the weights otherwise.
            *memo = Memo::new(columns, inputs);
        }
        if inputs == 0 {
            out.fill(squared_euclidean(&[], &[]));
            memo.recomputed.fill(true);
            return;
        }
        self.transposed(neurons, inputs);
        let (by_input, memo) = (&self.by_input.0, &mut self.memo.0);
        // The thesis's columns of 12 neurons get a kernel with the accumulators in registers,
        // in 4-wide AVX registers where the processor has them.
        if neurons == 12 {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the one requirement of calling an `avx` function is a processor with
                // AVX, checked just above.
                #[allow(unsafe_code)]
                return unsafe { columns_of_12_avx(by_input, memo, inputs, x, out) };
            }
            return columns_of_12(by_input, memo, inputs, x, out);
        }
        each_changed_column::<0, 0>(by_input, memo, neurons, inputs, x, out);
    }

    /// Whether column `column`'s distances were computed by the last
    /// [`ColumnWeights::all_squared_distances`] (false: its inputs and weights were unchanged).
    pub fn recomputed(&self, column: usize) -> bool {
        self.memo.0.recomputed.get(column).copied().unwrap_or(true)
    }
}

impl Memo {
    fn new(columns: usize, inputs: usize) -> Memo {
        Memo {
            inputs: vec![0; columns * inputs],
            valid: vec![false; columns],
            recomputed: vec![true; columns],
        }
    }
}

/// Computes the distances of every column whose inputs changed, or whose weights did: with the
/// kernel for `L` neurons, or for any number when `L` is 0; with `G` inputs known at compile
/// time (the loops over them unrolled, the memo copied without a call), or any number when `G`
/// is 0. (No closure: everything here must inline into [`columns_of_12_avx`] to be compiled
/// for AVX.)
#[inline(always)]
fn each_changed_column<const L: usize, const G: usize>(
    by_input: &[f64],
    memo: &mut Memo,
    neurons: usize,
    inputs: usize,
    x: &[f64],
    out: &mut [f64],
) {
    debug_assert!(G == 0 || G == inputs);
    let inputs = if G > 0 { G } else { inputs };
    let columns = memo
        .inputs
        .chunks_exact_mut(inputs)
        .zip(memo.valid.iter_mut().zip(memo.recomputed.iter_mut()));
    let data = x
        .chunks_exact(inputs)
        .zip(out.chunks_exact_mut(neurons))
        .zip(by_input.chunks_exact(inputs * neurons));
    for ((last_x, (valid, recomputed)), ((x, out), block)) in columns.zip(data) {
        // Compared in full, without an early exit: one branch instead of one per input.
        let same = last_x
            .iter()
            .zip(x)
            .fold(true, |same, (&a, b)| same & (a == b.to_bits()));
        *recomputed = !(*valid && same);
        if !*recomputed {
            continue;
        }
        for (a, b) in last_x.iter_mut().zip(x) {
            *a = b.to_bits();
        }
        *valid = true;
        match <&mut [f64; L]>::try_from(&mut *out) {
            Ok(out) if L > 0 => column_distances::<L>(block, x, out),
            _ => column_distances_any(block, x, out),
        }
    }
}

/// Inlined into [`columns_of_12_avx`], so compiled twice: for the baseline and for AVX. The
/// thesis's 7 inputs per column get their own copy of the loop.
#[inline(always)]
fn columns_of_12(by_input: &[f64], memo: &mut Memo, inputs: usize, x: &[f64], out: &mut [f64]) {
    if inputs == 7 {
        each_changed_column::<12, 7>(by_input, memo, 12, inputs, x, out);
    } else {
        each_changed_column::<12, 0>(by_input, memo, 12, inputs, x, out);
    }
}

/// [`columns_of_12`] compiled for AVX (the whole loop, so that the kernel is inlined into it).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn columns_of_12_avx(by_input: &[f64], memo: &mut Memo, inputs: usize, x: &[f64], out: &mut [f64]) {
    columns_of_12(by_input, memo, inputs, x, out)
}

/// The squared distances of one column of any size from its `[input][neuron]` block.
#[inline(always)]
fn column_distances_any(block: &[f64], x: &[f64], out: &mut [f64]) {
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
}

/// The squared distances of one column of `L` neurons, `L` known at compile time: the
/// accumulators stay in registers. Each neuron's sum runs over its inputs in order from the
/// first term, as in [`squared_euclidean`], so the same bits in any instruction set.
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
    *out = acc;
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
            let columns = 3;
            let block: Vec<f64> = (0..columns * 12 * inputs)
                .map(|_| rng.random::<f64>())
                .collect();
            let x: Vec<f64> = (0..columns * inputs).map(|_| rng.random::<f64>()).collect();
            let mut portable = vec![0.0; columns * 12];
            columns_of_12(
                &block,
                &mut Memo::new(columns, inputs),
                inputs,
                &x,
                &mut portable,
            );
            let mut generic = vec![0.0; columns * 12];
            each_changed_column::<0, 0>(
                &block,
                &mut Memo::new(columns, inputs),
                12,
                inputs,
                &x,
                &mut generic,
            );
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx") {
                let mut avx = vec![0.0; columns * 12];
                #[allow(unsafe_code)]
                // SAFETY: AVX is present (checked above).
                unsafe {
                    columns_of_12_avx(
                        &block,
                        &mut Memo::new(columns, inputs),
                        inputs,
                        &x,
                        &mut avx,
                    )
                };
                assert_eq!(bits(&avx), bits(&portable));
            }
            for k in 0..columns {
                for j in 0..12 {
                    let w: Vec<f64> = (0..inputs)
                        .map(|i| block[(k * inputs + i) * 12 + j])
                        .collect();
                    let plain = squared_euclidean(&x[k * inputs..(k + 1) * inputs], &w);
                    assert_eq!(portable[k * 12 + j].to_bits(), plain.to_bits());
                    assert_eq!(generic[k * 12 + j].to_bits(), plain.to_bits());
                }
            }
        }
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    proptest! {
        /// The squared distances are squared_euclidean()'s bits, for the thesis's 12 neurons and others, before
        /// and after a learning update; unchanged columns are left, changed ones recomputed.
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
            let mut x: Vec<f64> = (0..columns * inputs).map(|_| rng.random::<f64>()).collect();
            let mut out = vec![0.0; columns * neurons];
            for round in 0..3 {
                w.all_squared_distances(neurons, inputs, &x, &mut out);
                for k in 0..columns {
                    for j in 0..neurons {
                        let plain = squared_euclidean(
                            &x[k * inputs..(k + 1) * inputs],
                            w.neuron(k * neurons + j, inputs),
                        );
                        prop_assert_eq!(out[k * neurons + j].to_bits(), plain.to_bits(), "round {} column {} neuron {}", round, k, j);
                    }
                }
                if inputs > 0 {
                    // Round 1: column 1 learns; round 2: column 2's input changes.
                    let expected = [round == 0, round <= 1, round != 1];
                    for (k, &e) in expected.iter().enumerate() {
                        prop_assert_eq!(w.recomputed(k), e, "round {} column {}", round, k);
                    }
                    if round == 0 {
                        w.update_neuron(neurons + neurons / 2, neurons, inputs, |i, w| *w += 0.1 * (x[inputs + i] - *w));
                    } else {
                        x[2 * inputs] += 0.25;
                    }
                }
            }
        }
    }
}
