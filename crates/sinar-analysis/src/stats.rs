//! Descriptive statistics and the Mann-Whitney U test used by summaries and `compare`.
//!
//! The thesis reports "standard deviation" without saying whether it divides by n or n − 1. We
//! use the **sample** standard deviation (divide by n − 1), and the thesis's own tables say it
//! did too: monotonies are whole numbers, and for Tables 5.1, 5.2, 6.1 and 6.5 no set of whole
//! numbers with the printed n and mean has the printed sd under the population formula, while
//! some set has it under the sample formula (e.g. Table 5.1: 22 runs, 8 monotonies, sd 0.66 =
//! four runs with 1 and two with 2, sample sd 0.658; the population sd would be 0.643). The test
//! `thesis_tables_use_the_sample_sd` checks Table 5.1. [`population_sd`] is kept for comparison.
//!
//! All functions take plain `f64` slices and never panic on empty input: they answer `None`.

use std::cmp::Ordering;

/// Arithmetic mean, `None` for an empty slice.
pub fn mean(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    Some(values.iter().sum::<f64>() / values.len() as f64)
}

/// Sample standard deviation (divides by n − 1); `None` for fewer than two values.
pub fn sample_sd(values: &[f64]) -> Option<f64> {
    if values.len() < 2 {
        return None;
    }
    Some((sum_of_squared_deviations(values) / (values.len() - 1) as f64).sqrt())
}

/// Population standard deviation (divides by n); `None` for an empty slice.
pub fn population_sd(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    Some((sum_of_squared_deviations(values) / values.len() as f64).sqrt())
}

fn sum_of_squared_deviations(values: &[f64]) -> f64 {
    let m = values.iter().sum::<f64>() / values.len() as f64;
    values.iter().map(|v| (v - m) * (v - m)).sum()
}

/// Smallest value, `None` for an empty slice (NaNs are ignored).
pub fn min(values: &[f64]) -> Option<f64> {
    values
        .iter()
        .copied()
        .filter(|v| !v.is_nan())
        .reduce(f64::min)
}

/// Largest value, `None` for an empty slice (NaNs are ignored).
pub fn max(values: &[f64]) -> Option<f64> {
    values
        .iter()
        .copied()
        .filter(|v| !v.is_nan())
        .reduce(f64::max)
}

/// Median (mean of the two middle values for an even count), `None` for an empty slice.
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    Some(if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    })
}

/// The `p`-quantile (0 ≤ p ≤ 1) by linear interpolation between order statistics: position
/// p·(n − 1) in the sorted values (Hyndman & Fan's type 7, the default of R and numpy), so the
/// 0.5-quantile is the median. `None` for an empty slice or a `p` outside 0..=1.
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    if values.is_empty() || !(0.0..=1.0).contains(&p) {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let position = p * (sorted.len() - 1) as f64;
    let below = position.floor() as usize;
    let above = (below + 1).min(sorted.len() - 1);
    let fraction = position - below as f64;
    Some(sorted[below] + (sorted[above] - sorted[below]) * fraction)
}

/// Mean, sample sd, min, max and median of one metric over runs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Describe {
    /// Number of values.
    pub n: usize,
    /// The mean (`None` without values).
    pub mean: Option<f64>,
    /// Sample standard deviation (n − 1); `None` with fewer than two values.
    pub sd: Option<f64>,
    /// The smallest value.
    pub min: Option<f64>,
    /// The largest value.
    pub max: Option<f64>,
    /// The median, the mean of the middle two for an even n.
    pub median: Option<f64>,
}

impl Describe {
    /// The description of `values`.
    pub fn of(values: &[f64]) -> Self {
        Self {
            n: values.len(),
            mean: mean(values),
            sd: sample_sd(values),
            min: min(values),
            max: max(values),
            median: median(values),
        }
    }
}

/// Ranks (1-based) with ties given the mean of the ranks they span, in input order.
pub fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len()
            && values[order[end]].total_cmp(&values[order[start]]) == Ordering::Equal
        {
            end += 1;
        }
        // Positions start..end hold equal values: ranks start+1 ..= end, mean (start+1+end)/2.
        let shared = (start + 1 + end) as f64 / 2.0;
        for &index in &order[start..end] {
            ranks[index] = shared;
        }
        start = end;
    }
    ranks
}

/// Which p-value the Mann-Whitney test reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PValueMethod {
    /// Exact distribution of U (no ties, both samples of at most [`EXACT_LIMIT`] values).
    Exact,
    /// Normal approximation with tie and continuity correction.
    Normal,
}

/// Largest sample size for which the exact p-value is computed.
pub const EXACT_LIMIT: usize = 20;

/// Result of a two-sided Mann-Whitney U test of `a` against `b`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MannWhitney {
    /// U of the first sample: the number of pairs (a_i, b_j) with a_i > b_j, plus half the ties
    /// (scipy's `mannwhitneyu(a, b).statistic`).
    pub u_a: f64,
    /// U of the second sample, `n_a·n_b − u_a`.
    pub u_b: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Whether the p-value is exact or the normal approximation.
    pub method: PValueMethod,
    /// Rank-biserial correlation `(u_a − u_b)/(n_a·n_b)` in [−1, 1]; positive when `a` tends to
    /// be larger.
    pub rank_biserial: f64,
    /// Common-language effect size (probability of superiority) `u_a/(n_a·n_b)`:
    /// P(A > B) + ½·P(A = B) for a random pair.
    pub common_language: f64,
}

/// Two-sided Mann-Whitney U test. Uses the exact distribution when there are no ties and both
/// samples have at most [`EXACT_LIMIT`] values (scipy's `method="auto"` rule, with its limit of 8
/// raised to 20), otherwise the normal approximation with tie and continuity correction.
/// `None` if either sample is empty.
pub fn mann_whitney(a: &[f64], b: &[f64]) -> Option<MannWhitney> {
    let has_ties = {
        let mut all: Vec<f64> = a.iter().chain(b).copied().collect();
        all.sort_by(f64::total_cmp);
        all.windows(2).any(|w| w[0] == w[1])
    };
    let method = if !has_ties && a.len() <= EXACT_LIMIT && b.len() <= EXACT_LIMIT {
        PValueMethod::Exact
    } else {
        PValueMethod::Normal
    };
    mann_whitney_with(a, b, method)
}

/// Two-sided Mann-Whitney U test with a chosen p-value method. The exact method ignores ties
/// (it assumes none), as scipy does. `None` if either sample is empty.
pub fn mann_whitney_with(a: &[f64], b: &[f64], method: PValueMethod) -> Option<MannWhitney> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let (n_a, n_b) = (a.len(), b.len());
    let all: Vec<f64> = a.iter().chain(b).copied().collect();
    let ranks = ranks(&all);
    let rank_sum_a: f64 = ranks[..n_a].iter().sum();
    let u_a = rank_sum_a - (n_a * (n_a + 1)) as f64 / 2.0;
    let pairs = (n_a * n_b) as f64;
    let u_b = pairs - u_a;
    let p_value = match method {
        PValueMethod::Exact => exact_two_sided_p(u_a.max(u_b), n_a, n_b),
        PValueMethod::Normal => normal_two_sided_p(u_a.max(u_b), n_a, n_b, &all),
    };
    Some(MannWhitney {
        u_a,
        u_b,
        p_value,
        method,
        rank_biserial: (u_a - u_b) / pairs,
        common_language: u_a / pairs,
    })
}

/// p = 2·P(U ≥ u_big) under H0, clipped to 1, with the continuity-corrected normal
/// approximation and the tie-corrected variance (as scipy's `method="asymptotic"`).
fn normal_two_sided_p(u_big: f64, n_a: usize, n_b: usize, all: &[f64]) -> f64 {
    let (n1, n2) = (n_a as f64, n_b as f64);
    let n = n1 + n2;
    let mut sorted = all.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut tie_term = 0.0;
    let mut start = 0;
    while start < sorted.len() {
        let mut end = start + 1;
        while end < sorted.len() && sorted[end] == sorted[start] {
            end += 1;
        }
        let t = (end - start) as f64;
        tie_term += t * t * t - t;
        start = end;
    }
    let variance = n1 * n2 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
    if variance <= 0.0 {
        // Every value equal: no evidence of any difference.
        return 1.0;
    }
    let z = (u_big - n1 * n2 / 2.0 - 0.5) / variance.sqrt();
    (2.0 * normal_sf(z)).min(1.0)
}

/// p = 2·P(U ≥ u_big) under H0 from the exact null distribution, clipped to 1.
fn exact_two_sided_p(u_big: f64, n_a: usize, n_b: usize) -> f64 {
    let counts = exact_u_counts(n_a, n_b);
    let total: f64 = counts.iter().sum();
    // U is an integer without ties; round guards against float noise in the rank sums.
    let threshold = u_big.round() as usize;
    let upper: f64 = counts.iter().skip(threshold).sum();
    (2.0 * upper / total).min(1.0)
}

/// Number of orderings of `n_a` and `n_b` distinct values giving each U = 0..=n_a·n_b, by the
/// recursion f(m, n; u) = f(m − 1, n; u − n) + f(m, n − 1; u) (the largest value is either in
/// the first sample, beating all n of the other, or in the second). Counts are kept as f64:
/// C(40, 20) ≈ 1.4e11 is exact in a double.
pub fn exact_u_counts(n_a: usize, n_b: usize) -> Vec<f64> {
    // table[m] holds f(m, n; ·) for the current n; start from n = 0 where f(m, 0; 0) = 1.
    let max_u = n_a * n_b;
    let mut table: Vec<Vec<f64>> = (0..=n_a)
        .map(|_| {
            let mut row = vec![0.0; max_u + 1];
            row[0] = 1.0;
            row
        })
        .collect();
    for n in 1..=n_b {
        // f(0, n; 0) = 1 stays; build m = 1..=n_a from f(m − 1, n) (new) and f(m, n − 1) (old).
        for m in 1..=n_a {
            let mut row = table[m].clone();
            for u in n..=max_u {
                row[u] += table[m - 1][u - n];
            }
            table[m] = row;
        }
    }
    table.pop().unwrap_or_default()
}

/// Upper tail of the standard normal distribution, P(Z > z).
pub fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// Complementary error function, accurate to about 1e-15 relative.
///
/// Series for |x| < 3 (all terms positive, so no cancellation), continued fraction beyond;
/// written out here so the crate needs no maths dependency.
pub fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 3.0 {
        // erf(x) = 2/√π · e^{−x²} · Σ 2ⁿ x^{2n+1} / (1·3·…·(2n+1))
        let mut term = x;
        let mut sum = x;
        let mut n = 0.0;
        while term > sum * 1e-17 {
            n += 1.0;
            term *= 2.0 * x * x / (2.0 * n + 1.0);
            sum += term;
        }
        1.0 - 2.0 / std::f64::consts::PI.sqrt() * (-x * x).exp() * sum
    } else {
        // erfc(x) = e^{−x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + 2/(x + …))))),
        // evaluated from the tail; 60 levels are far more than x ≥ 3 needs.
        let mut fraction = x;
        for k in (1..=60).rev() {
            fraction = x + (k as f64 / 2.0) / fraction;
        }
        (-x * x).exp() / std::f64::consts::PI.sqrt() / fraction
    }
}

/// A p-value as the reports print it: three decimals, or two significant digits in scientific
/// notation below 0.001 (`0.042`, `3.2e-5`).
pub fn format_p(p: f64) -> String {
    if p >= 0.001 {
        format!("{p:.3}")
    } else {
        format!("{p:.1e}")
    }
}

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        // numpy.quantile([7, 15, 36, 39, 40, 41], [0, .25, .5, .75, 1]) = 7, 20.25, 37.5, 39.75, 41.
        let v = [41.0, 7.0, 39.0, 15.0, 40.0, 36.0];
        let q: Vec<f64> = [0.0, 0.25, 0.5, 0.75, 1.0]
            .iter()
            .map(|&p| quantile(&v, p).unwrap())
            .collect();
        assert_eq!(q, vec![7.0, 20.25, 37.5, 39.75, 41.0]);
        assert_eq!(quantile(&v, 0.5), super::median(&v));
        assert_eq!(quantile(&[3.0], 0.25), Some(3.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&v, 1.5), None);
    }

    use super::*;

    #[test]
    fn p_values_print_three_decimals_or_two_digits_below_a_thousandth() {
        assert_eq!(format_p(0.5), "0.500");
        assert_eq!(format_p(0.001), "0.001");
        assert_eq!(format_p(0.00002), "2.0e-5");
        assert_eq!(format_p(0.000012), "1.2e-5");
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn descriptive_statistics_by_hand() {
        let v = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert_eq!(mean(&v), Some(5.0));
        // Σ(x − 5)² = 9+1+1+1+0+0+4+16 = 32; population sd = √(32/8) = 2; sample √(32/7).
        assert_eq!(population_sd(&v), Some(2.0));
        assert!(close(sample_sd(&v).unwrap(), (32.0f64 / 7.0).sqrt(), 1e-15));
        assert_eq!(min(&v), Some(2.0));
        assert_eq!(max(&v), Some(9.0));
        assert_eq!(median(&v), Some(4.5));
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(mean(&[]), None);
        assert_eq!(sample_sd(&[1.0]), None);
        assert_eq!(median(&[]), None);
        let d = Describe::of(&[1.0, 3.0]);
        assert_eq!(d.n, 2);
        assert_eq!(d.mean, Some(2.0));
        assert!(close(d.sd.unwrap(), 2f64.sqrt(), 1e-15));
    }

    #[test]
    fn deviations_are_taken_from_the_mean_so_a_large_offset_does_not_cancel() {
        // 10⁹, 10⁹, 10⁹ + 1: deviations from the mean 10⁹ + 1/3 are −1/3, −1/3, 2/3, whose
        // squares sum to 1/9 + 1/9 + 4/9 = 2/3: population sd √(2/9), sample sd √(1/3). The
        // same sum as Σ(v² − m²) would lose all of it to rounding at this offset.
        let v = [1e9, 1e9, 1e9 + 1.0];
        assert!(close(
            population_sd(&v).unwrap(),
            (2.0f64 / 9.0).sqrt(),
            1e-12
        ));
        assert!(close(sample_sd(&v).unwrap(), (1.0f64 / 3.0).sqrt(), 1e-12));
    }

    #[test]
    fn thesis_tables_use_the_sample_sd() {
        // Table 5.1 monotonies: n = 22, mean 0.36 (8 in all), sd 0.66, max 2, min 0.
        // Every split of 8 into k twos and 8 − 2k ones (k ≥ 1 so the max is 2):
        let mut sample_hits = Vec::new();
        let mut population_hits = Vec::new();
        for twos in 1..=4usize {
            let ones = 8 - 2 * twos;
            let mut runs = vec![0.0; 22 - ones - twos];
            runs.extend(std::iter::repeat_n(1.0, ones));
            runs.extend(std::iter::repeat_n(2.0, twos));
            let rounded = |v: f64| (v * 100.0).round() / 100.0;
            if rounded(sample_sd(&runs).unwrap()) == 0.66 {
                sample_hits.push(twos);
            }
            if rounded(population_sd(&runs).unwrap()) == 0.66 {
                population_hits.push(twos);
            }
        }
        assert_eq!(sample_hits, vec![2]);
        assert!(population_hits.is_empty());
    }

    #[test]
    fn ranks_share_ties() {
        assert_eq!(ranks(&[10.0, 20.0, 10.0, 30.0]), vec![1.5, 3.0, 1.5, 4.0]);
        assert_eq!(ranks(&[5.0, 5.0, 5.0]), vec![2.0, 2.0, 2.0]);
    }

    #[test]
    fn erfc_matches_known_values() {
        // Values from Python's math.erfc.
        assert_eq!(erfc(0.0), 1.0);
        assert!(close(erfc(0.5), 0.4795001221869535, 1e-15));
        assert!(close(erfc(1.0), 0.15729920705028513, 1e-15));
        // Near 3 the series computes 1 − erf, so the error is absolute (~1e-16), not relative.
        assert!(close(erfc(2.5), 0.0004069520174449589, 1e-15));
        assert!(close(erfc(2.999), 2.2230168599834058e-05, 1e-15));
        assert!(close(erfc(3.001) / 2.19516609177373e-05, 1.0, 1e-12));
        // At 3 itself the continued fraction answers, with its relative accuracy: the series
        // would give 1 − erf(3), whose absolute error of ~1e-16 is ~5e-12 of erfc(3).
        assert!(close(erfc(3.0) / 2.2090496998585438e-05, 1.0, 1e-13));

        assert!(close(erfc(3.5) / 7.430983723414128e-07, 1.0, 1e-12));
        assert!(close(erfc(-1.0), 1.8427007929497148, 1e-15));
        assert!(close(normal_sf(1.959963984540054), 0.025, 1e-12));
    }

    #[test]
    fn exact_counts_by_hand() {
        // n_a = n_b = 2: the 6 orderings give U = 0,1,2,2,3,4.
        assert_eq!(exact_u_counts(2, 2), vec![1.0, 1.0, 2.0, 1.0, 1.0]);
        // n_a = 1, n_b = 3: U is the position of the single value, each once.
        assert_eq!(exact_u_counts(1, 3), vec![1.0; 4]);
        // Total is C(n_a + n_b, n_a).
        let total: f64 = exact_u_counts(20, 20).iter().sum();
        assert_eq!(total, 137_846_528_820.0);
        let total: f64 = exact_u_counts(3, 5).iter().sum();
        assert_eq!(total, 56.0);
    }

    #[test]
    fn exact_test_without_ties() {
        // a entirely above b: U_a = 9, P(U ≥ 9) = 1/C(6,3) = 1/20, two-sided 0.1
        // (scipy.stats.mannwhitneyu([4,5,6],[1,2,3]) → statistic 9.0, pvalue 0.1).
        let r = mann_whitney(&[4.0, 5.0, 6.0], &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(r.method, PValueMethod::Exact);
        assert_eq!(r.u_a, 9.0);
        assert_eq!(r.u_b, 0.0);
        assert!(close(r.p_value, 0.1, 1e-15));
        assert_eq!(r.rank_biserial, 1.0);
        assert_eq!(r.common_language, 1.0);

        // a = [1,4,6], b = [2,3,5,7]: pairs a>b: 1→0, 4→2, 6→3 ⇒ U_a = 5, U_b = 7.
        // Counts for (3,4), U = 0..12: 1 1 2 3 4 4 5 4 4 3 2 1 1 (total 35).
        // P(U ≥ 7) = (4+4+3+2+1+1)/35 = 15/35, two-sided 30/35.
        let r = mann_whitney(&[1.0, 4.0, 6.0], &[2.0, 3.0, 5.0, 7.0]).unwrap();
        assert_eq!((r.u_a, r.u_b), (5.0, 7.0));
        assert!(close(r.p_value, 30.0 / 35.0, 1e-15));
        assert!(close(r.rank_biserial, -2.0 / 12.0, 1e-15));
        assert!(close(r.common_language, 5.0 / 12.0, 1e-15));
    }

    #[test]
    fn normal_approximation_with_ties() {
        // a = [1,2,2,3], b = [2,3,4,5]. Pooled ranks: 1→1, 2→3 (×3), 3→5.5 (×2), 4→7, 5→8.
        // R_a = 1+3+3+5.5 = 12.5 ⇒ U_a = 2.5, U_b = 13.5. Ties: t=3 (24), t=2 (6): Σ = 30.
        // var = 16/12·(9 − 30/56); z = (13.5 − 8 − 0.5)/√var; p = erfc(z/√2).
        let r = mann_whitney(&[1.0, 2.0, 2.0, 3.0], &[2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(r.method, PValueMethod::Normal);
        assert_eq!((r.u_a, r.u_b), (2.5, 13.5));
        let var: f64 = 16.0 / 12.0 * (9.0 - 30.0 / 56.0);
        let z = 5.0 / var.sqrt();
        assert!(close(r.p_value, 2.0 * normal_sf(z), 1e-15));
        // Python: 2*0.5*math.erfc(z/math.sqrt(2)) = 0.13665824773814753 (scipy gives the same).
        assert!(close(r.p_value, 0.13665824773814753, 1e-12));
    }

    #[test]
    fn normal_approximation_matches_scipy_style_reference() {
        // No ties, forced normal: a = [1,4,6], b = [2,3,5,7]: U_big = 7, mean 6, var = 12·8/12 = 8.
        // z = (7 − 6 − 0.5)/√8; Python: math.erfc(z/math.sqrt(2)) = 0.8596837951986662.
        let r = mann_whitney_with(
            &[1.0, 4.0, 6.0],
            &[2.0, 3.0, 5.0, 7.0],
            PValueMethod::Normal,
        )
        .unwrap();
        assert!(close(r.p_value, 0.8596837951986662, 1e-12));
    }

    #[test]
    fn samples_above_the_exact_limit_use_the_normal_approximation() {
        // 25 evens against 25 odds: U_a = 0+1+…+24 = 300, U_b = 325, mean 312.5,
        // var = 625·51/12; z = (325 − 312.5 − 0.5)/√var. Python: math.erfc(z/√2).
        let a: Vec<f64> = (0..25).map(|i| (2 * i) as f64).collect();
        let b: Vec<f64> = (0..25).map(|i| (2 * i + 1) as f64).collect();
        let r = mann_whitney(&a, &b).unwrap();
        assert_eq!(r.method, PValueMethod::Normal);
        assert_eq!((r.u_a, r.u_b), (300.0, 325.0));
        assert!(close(r.p_value, 0.8158901548607471, 1e-12));
        assert!(close(r.rank_biserial, -25.0 / 625.0, 1e-15));
    }

    #[test]
    fn degenerate_inputs() {
        assert!(mann_whitney(&[], &[1.0]).is_none());
        let r = mann_whitney(&[3.0, 3.0], &[3.0, 3.0, 3.0]).unwrap();
        assert_eq!(r.p_value, 1.0);
        assert_eq!(r.rank_biserial, 0.0);
        assert_eq!(r.common_language, 0.5);
    }

    #[test]
    fn large_exact_samples_are_symmetric() {
        let a: Vec<f64> = (0..20).map(|i| (2 * i) as f64).collect();
        let b: Vec<f64> = (0..20).map(|i| (2 * i + 1) as f64).collect();
        let ab = mann_whitney(&a, &b).unwrap();
        let ba = mann_whitney(&b, &a).unwrap();
        assert_eq!(ab.method, PValueMethod::Exact);
        assert!(close(ab.p_value, ba.p_value, 1e-15));
        assert!(close(ab.rank_biserial, -ba.rank_biserial, 1e-15));
        // U_a = 0+1+…+19 = 190, U_b = 210; Python (same recursion, exact integers):
        // 2·Σ_{u≥210} f(20,20;u) / C(40,20) = 0.799407187161697.
        assert_eq!((ab.u_a, ab.u_b), (190.0, 210.0));
        assert!(close(ab.p_value, 0.799407187161697, 1e-12));
    }
}
