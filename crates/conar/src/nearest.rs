//! Winner searches of the competitive repertoires over *squared* distances: eq. (2)'s
//! argmin_j ||x − w_j|| and eq. (17)'s proud-then-free rule, with the square root taken for the
//! winner only.
//!
//! The searches are defined on the distances d_j = sqrt(s_j), in index order, the first of
//! equal minima winning ([`first_nearest_reference`]). Since `sqrt` is correctly rounded it is
//! monotone, so the least distance is sqrt(least s_j); but two different squares can round to
//! the same distance, and then the first of them wins even if its square is the larger. The
//! fast search therefore finds the least square, takes its root d, and returns the first
//! neuron of the group whose square is within the band that can round to d and whose root is d:
//! the same neuron and the same bits as the reference, for every input (tested below),
//! with one or two square roots instead of one per neuron.

mod scalar;

use crate::per_column::PerColumn;
#[cfg(test)]
use scalar::*;
pub(crate) use scalar::{first_nearest_of_all, group_mask, proud_or_free};

/// Eq. (17) for every column of `neurons` neurons at once: `winners[k]` is [`proud_or_free`] of
/// column k, and `distances[k]` its winner's distance (0 without a winner). The thesis's columns
/// of 12 are searched in 4-wide AVX registers where the processor has them: the same search
/// (the least square of the group, the band, the first candidate whose root is the distance),
/// so the same answer, without the scalar code's branches on the data.
pub(crate) fn proud_or_free_columns(
    squares: &[f64],
    proud: &[bool],
    masks: [&[f64]; 2],
    neurons: usize,
    acceptance: PerColumn,
    winners: &mut [Option<usize>],
    distances: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if neurons == 12 && std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the one requirement of calling an `avx` function is a processor with AVX,
        // checked just above.
        #[allow(unsafe_code)]
        return unsafe {
            avx::proud_or_free_columns_of_12(squares, proud, masks, acceptance, winners, distances)
        };
    }
    let [proud_mask, free_mask] = masks;
    for (k, (winner, distance)) in winners.iter_mut().zip(distances.iter_mut()).enumerate() {
        let cells = k * neurons..(k + 1) * neurons;
        let found = proud_or_free(
            &squares[cells.clone()],
            &proud[cells.clone()],
            [&proud_mask[cells.clone()], &free_mask[cells]],
            acceptance.at(k),
        );
        *winner = found.map(|(j, _)| j);
        *distance = found.map_or(0.0, |(_, d)| d);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use crate::nearest::scalar::{
        first_candidate_at, first_member, proud_or_free_reference, root_below, rounding_band,
    };
    use crate::per_column::PerColumn;
    use std::arch::x86_64::{
        __m256d, _CMP_LE_OQ, _CMP_UNORD_Q, _mm256_add_pd, _mm256_cmp_pd, _mm256_cvtsd_f64,
        _mm256_min_pd, _mm256_movemask_pd, _mm256_permute_pd, _mm256_permute2f128_pd,
        _mm256_set_pd, _mm256_set1_pd,
    };

    /// A column of 12 in three registers of four.
    type Column = [__m256d; 3];

    #[target_feature(enable = "avx")]
    pub(super) fn proud_or_free_columns_of_12(
        squares: &[f64],
        proud: &[bool],
        [proud_mask, free_mask]: [&[f64]; 2],
        acceptance: PerColumn,
        winners: &mut [Option<usize>],
        distances: &mut [f64],
    ) {
        let columns = squares
            .chunks_exact(12)
            .zip(proud.chunks_exact(12))
            .zip(proud_mask.chunks_exact(12).zip(free_mask.chunks_exact(12)));
        for (k, (((s, p), (pm, fm)), (winner, distance))) in columns
            .zip(winners.iter_mut().zip(distances.iter_mut()))
            .enumerate()
        {
            // References, not copies: a copy on the stack read back in pieces stalls.
            let as_12 = |v| <&[f64; 12]>::try_from(v).expect("chunks of 12");
            let found = column(as_12(s), p, as_12(pm), as_12(fm), acceptance.at(k));
            *winner = found.map(|(j, _)| j);
            *distance = found.map_or(0.0, |(_, d)| d);
        }
    }

    #[target_feature(enable = "avx")]
    #[inline]
    fn load(v: &[f64; 12]) -> Column {
        [
            _mm256_set_pd(v[3], v[2], v[1], v[0]),
            _mm256_set_pd(v[7], v[6], v[5], v[4]),
            _mm256_set_pd(v[11], v[10], v[9], v[8]),
        ]
    }

    #[target_feature(enable = "avx")]
    #[inline]
    fn add(a: Column, b: Column) -> Column {
        [
            _mm256_add_pd(a[0], b[0]),
            _mm256_add_pd(a[1], b[1]),
            _mm256_add_pd(a[2], b[2]),
        ]
    }

    /// The least of the twelve (no NaN among them: any order gives it).
    #[target_feature(enable = "avx")]
    #[inline]
    fn least(v: Column) -> f64 {
        let m = _mm256_min_pd(_mm256_min_pd(v[0], v[1]), v[2]);
        let m = _mm256_min_pd(m, _mm256_permute2f128_pd::<1>(m, m));
        _mm256_cvtsd_f64(_mm256_min_pd(m, _mm256_permute_pd::<0b0101>(m)))
    }

    /// Bit j set where lane j is at most `bound` (ordered compare).
    #[target_feature(enable = "avx")]
    #[inline]
    fn at_most(v: Column, bound: f64) -> u32 {
        let b = _mm256_set1_pd(bound);
        let m0 = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(v[0], b)) as u32;
        let m1 = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(v[1], b)) as u32;
        let m2 = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(v[2], b)) as u32;
        m0 | (m1 << 4) | (m2 << 8)
    }

    #[target_feature(enable = "avx")]
    #[inline]
    fn any_nan(v: Column) -> bool {
        let n0 = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_UNORD_Q>(v[0], v[0]));
        let n1 = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_UNORD_Q>(v[1], v[1]));
        let n2 = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_UNORD_Q>(v[2], v[2]));
        (n0 | n1 | n2) != 0
    }

    /// [`super::proud_or_free`] of one column of 12.
    #[target_feature(enable = "avx")]
    #[inline]
    fn column(
        squares: &[f64; 12],
        proud: &[bool],
        proud_mask: &[f64; 12],
        free_mask: &[f64; 12],
        acceptance: f64,
    ) -> Option<(usize, f64)> {
        let s = load(squares);
        if any_nan(s) {
            return proud_or_free_reference(squares, proud, acceptance);
        }
        let in_proud = add(s, load(proud_mask));
        let least_proud = least(in_proud);
        if root_below(least_proud, acceptance) {
            return first_at(squares, in_proud, proud_mask, least_proud);
        }
        let in_free = add(s, load(free_mask));
        first_at(squares, in_free, free_mask, least(in_free))
    }

    /// The first member whose distance is sqrt(`least`) (`masked`: squares plus the group's
    /// `mask`), as [`super::first_in_group_at`] finds it, with the band's candidates from one
    /// vector compare.
    #[target_feature(enable = "avx")]
    #[inline]
    fn first_at(
        squares: &[f64; 12],
        masked: Column,
        mask: &[f64; 12],
        least: f64,
    ) -> Option<(usize, f64)> {
        if least == f64::INFINITY {
            return first_member(mask);
        }
        let candidates = at_most(masked, rounding_band(least));
        first_candidate_at(squares, u64::from(candidates), least)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Squares built to collide: exact ties, neighbours a few ulps apart whose roots may round
    /// together, zeros, subnormals, infinities and NaN.
    fn square() -> impl Strategy<Value = f64> {
        prop_oneof![
            (0usize..6).prop_map(|i| [0.0, 0.25, 0.5, 1.0, 2.0, f64::INFINITY][i]),
            (0usize..4, 0u64..6).prop_map(|(base, ulps)| {
                let b = [0.3f64, 1.7, 4.0, 1e-300][base];
                f64::from_bits(b.to_bits() + ulps)
            }),
            (1u64..50).prop_map(f64::from_bits),
            0.0f64..3.0,
            Just(f64::NAN),
        ]
    }

    /// [`proud_or_free`] with the masks built from `proud`.
    fn masked(squares: &[f64], proud: &[bool], acceptance: f64) -> Option<(usize, f64)> {
        let (mut p, mut f) = (Vec::new(), Vec::new());
        group_mask(proud, true, &mut p);
        group_mask(proud, false, &mut f);
        proud_or_free(squares, proud, [&p, &f], acceptance)
    }

    fn bits(found: Option<(usize, f64)>) -> Option<(usize, u64)> {
        found.map(|(j, d)| (j, d.to_bits()))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        #[test]
        fn the_search_on_squares_is_the_search_on_distances(
            cells in proptest::collection::vec((square(), any::<bool>()), 0..20),
            acceptance in prop_oneof![
                Just(0.0), Just(0.5), Just(1.0), Just(f64::INFINITY), Just(f64::NAN),
                0.0f64..2.0,
            ],
        ) {
            let squares: Vec<f64> = cells.iter().map(|c| c.0).collect();
            let proud: Vec<bool> = cells.iter().map(|c| c.1).collect();
            prop_assert_eq!(
                bits(first_nearest_of_all(&squares)),
                bits(first_nearest_reference(&squares, |_| true))
            );
            prop_assert_eq!(
                bits(masked(&squares, &proud, acceptance)),
                bits(proud_or_free_reference(&squares, &proud, acceptance))
            );
        }

        /// The search of every column at once (AVX for columns of 12) is the search of each.
        #[test]
        fn the_search_of_all_columns_is_the_search_of_each(
            cells in proptest::collection::vec((square(), any::<bool>()), 36),
            neurons in prop_oneof![Just(12usize), Just(6), Just(4)],
            acceptance in prop_oneof![Just(0.0), Just(0.5), Just(f64::INFINITY), 0.0f64..2.0],
            forced in 0u8..4,
        ) {
            let mut squares: Vec<f64> = cells.iter().map(|c| c.0).collect();
            let mut proud: Vec<bool> = cells.iter().map(|c| c.1).collect();
            // Groups whose least square is +∞ (every neuron proud, or every square +∞), which
            // random cells seldom make.
            if forced & 1 != 0 {
                proud[..neurons].fill(true);
            }
            if forced & 2 != 0 {
                squares[neurons..2 * neurons].fill(f64::INFINITY);
            }
            let (mut p, mut f) = (Vec::new(), Vec::new());
            group_mask(&proud, true, &mut p);
            group_mask(&proud, false, &mut f);
            let columns = 36 / neurons;
            let (mut winners, mut distances) = (vec![None; columns], vec![0.0; columns]);
            proud_or_free_columns(&squares, &proud, [&p, &f], neurons, PerColumn::All(acceptance), &mut winners, &mut distances);
            for k in 0..columns {
                let cells = k * neurons..(k + 1) * neurons;
                let each = proud_or_free_reference(&squares[cells.clone()], &proud[cells], acceptance);
                prop_assert_eq!(winners[k], each.map(|(j, _)| j), "column {}", k);
                prop_assert_eq!(distances[k].to_bits(), each.map_or(0.0, |(_, d)| d).to_bits());
            }
        }
    }

    proptest! {
        #[test]
        fn root_below_is_the_comparison_of_the_root(
            square in prop_oneof![square(), 0.0f64..1e300],
            bound in prop_oneof![
                square().prop_map(f64::sqrt),
                any::<f64>(),
                0.0f64..3.0,
            ],
            nudge in -3i64..4,
        ) {
            prop_assert_eq!(root_below(square, bound), square.sqrt() < bound);
            // Squares a few ulps around the bound's square.
            let near = f64::from_bits((bound * bound).to_bits().wrapping_add_signed(nudge));
            prop_assert_eq!(root_below(near, bound), near.sqrt() < bound);
        }
    }

    /// Columns longer than the 64 neurons a candidate set holds take the plain scan, with the
    /// same answer: 70 neurons, the nearest at index 66 (square 0.25, distance 0.5), ties after
    /// it at index 69; half of them proud, the proud ones all beyond Θ = 0.1.
    #[test]
    fn columns_of_more_than_64_neurons_are_searched_whole() {
        let mut squares = vec![1.0; 70];
        squares[66] = 0.25;
        squares[69] = 0.25;
        assert_eq!(first_nearest_of_all(&squares), Some((66, 0.5)));
        let proud: Vec<bool> = (0..70).map(|j| j % 2 == 1).collect();
        assert_eq!(masked(&squares, &proud, 0.1), Some((66, 0.5)));
        assert_eq!(
            bits(masked(&squares, &proud, 0.1)),
            bits(proud_or_free_reference(&squares, &proud, 0.1))
        );
        // Θ = 0.6 admits proud neuron 69 (0.5 < 0.6), which then wins over free neuron 66.
        let proud: Vec<bool> = (0..70).map(|j| j == 69).collect();
        assert_eq!(masked(&squares, &proud, 0.6), Some((69, 0.5)));
    }

    #[test]
    fn a_larger_square_with_the_same_root_and_a_lower_index_wins() {
        // Two squares one ulp apart whose roots round to the same double.
        let small = 1.0f64;
        let large = f64::from_bits(small.to_bits() + 1);
        assert_eq!(small.sqrt(), large.sqrt());
        let squares = [large, small];
        assert_eq!(first_nearest_of_all(&squares), Some((0, small.sqrt())));
        assert_eq!(
            masked(&squares, &[true, true], 2.0),
            Some((0, small.sqrt()))
        );
    }

    #[test]
    fn nothing_allowed_is_no_winner_and_all_infinite_is_the_first() {
        let squares = [f64::INFINITY, f64::INFINITY, 1.0];
        assert_eq!(first_nearest_of_all(&[]), None);
        assert_eq!(
            first_nearest_of_all(&squares[..2]),
            Some((0, f64::INFINITY))
        );
        assert_eq!(masked(&squares, &[true, true, true], 0.5), None);
        assert_eq!(
            masked(&squares, &[false, false, true], 0.5),
            Some((0, f64::INFINITY))
        );
    }
}
