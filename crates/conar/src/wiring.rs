//! How PI and CI columns are wired to the sensors (ch. 3.3, fig. 3.3).
//!
//! "Each neuron of a column establishes connections with a group of sensors defined according to
//! a specific probability distribution." The figure is lost, so the distribution is ours
//! (docs/model.md section 2.3):
//! column k is centred at sensor c_k = (k + 0.5)·m/q − 0.5 and draws g distinct sensors with
//! probability ∝ exp(−(i − c_k)² / (2 s²)), s = spread·m/q, once, at construction. By default all
//! neurons of a column share the group, since eq. (2) compares one input vector x^k with every
//! neuron's weights; `wiring.groups = "per_neuron"` gives each neuron a draw of its own from the
//! column's distribution, as "each neuron of a column establishes connections with a group of
//! sensors" can also be read.

use crate::elementary::exp;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The sensor groups of one repertoire: `groups_per_column` groups of g sensors per column (one,
/// or one per neuron), `[column][group][sensor]`, each group sorted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnWiring {
    sensors: usize,
    columns: usize,
    per_column: usize,
    groups: Vec<usize>,
    #[serde(default = "one")]
    groups_per_column: usize,
}

fn one() -> usize {
    1
}

impl ColumnWiring {
    /// Draws one group of `per_column` sensors for each of `columns` columns over `sensors`
    /// sensors.
    pub fn draw(
        sensors: usize,
        columns: usize,
        per_column: usize,
        spread: f64,
        rng: &mut impl Rng,
    ) -> Self {
        Self::draw_groups(sensors, columns, per_column, spread, 1, rng)
    }

    /// Draws `groups_per_column` groups of `per_column` sensors for each column (one per neuron
    /// with `wiring.groups = "per_neuron"`), each from the column's distribution.
    pub fn draw_groups(
        sensors: usize,
        columns: usize,
        per_column: usize,
        spread: f64,
        groups_per_column: usize,
        rng: &mut impl Rng,
    ) -> Self {
        let per_column = per_column.min(sensors);
        let s = spread * sensors as f64 / columns as f64;
        let mut groups = Vec::with_capacity(columns * groups_per_column * per_column);
        let mut weights = vec![0.0; sensors];
        for k in 0..columns {
            let centre = column_centre(k, sensors, columns);
            for _ in 0..groups_per_column {
                for (i, w) in weights.iter_mut().enumerate() {
                    let d = i as f64 - centre;
                    *w = exp(-d * d / (2.0 * s * s));
                }
                let start = groups.len();
                for _ in 0..per_column {
                    let chosen = weighted_pick(&weights, rng);
                    weights[chosen] = 0.0;
                    groups.push(chosen);
                }
                groups[start..].sort_unstable();
            }
        }
        Self {
            sensors,
            columns,
            per_column,
            groups,
            groups_per_column,
        }
    }

    /// Column k's sensor indices (its first neuron's, when each neuron has a group of its own).
    pub fn group(&self, column: usize) -> &[usize] {
        self.neuron_group(column, 0)
    }

    /// The sensors that neuron `neuron` of column `column` reads.
    pub fn neuron_group(&self, column: usize, neuron: usize) -> &[usize] {
        let g = column * self.groups_per_column + neuron.min(self.groups_per_column - 1);
        &self.groups[g * self.per_column..(g + 1) * self.per_column]
    }

    /// 1 when a column's neurons share one group, l when each has its own.
    pub fn groups_per_column(&self) -> usize {
        self.groups_per_column
    }

    /// q, the number of columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// g, the length of each column's input vector.
    pub fn per_column(&self) -> usize {
        self.per_column
    }

    /// Gathers every group's input vector from a sensor field into `out` (q·g values, or q·l·g
    /// with a group per neuron).
    pub fn gather(&self, field: &[f64], out: &mut [f64]) {
        // The thesis's 7 sensors per column: a loop of known length, unrolled.
        if self.per_column == 7 {
            gather_columns::<7>(&self.groups, field, out);
        } else {
            for (slot, &sensor) in out.iter_mut().zip(&self.groups) {
                *slot = field[sensor];
            }
        }
    }

    /// The column that a contact sensor stimulates: floor(i·q/m) (ch. 3.5: "there is a spatial
    /// correspondence between positions of contact sensors and columns").
    pub fn contact_column(&self, sensor: usize) -> usize {
        (sensor * self.columns / self.sensors).min(self.columns - 1)
    }
}

/// [`ColumnWiring::gather`] with `G` sensors per column known at compile time.
#[inline(always)]
fn gather_columns<const G: usize>(groups: &[usize], field: &[f64], out: &mut [f64]) {
    for (slots, sensors) in out.chunks_exact_mut(G).zip(groups.chunks_exact(G)) {
        for (slot, &sensor) in slots.iter_mut().zip(sensors) {
            *slot = field[sensor];
        }
    }
}

/// c_k = (k + 0.5)·m/q − 0.5: the sensor index at the middle of column k's share.
pub fn column_centre(column: usize, sensors: usize, columns: usize) -> f64 {
    (column as f64 + 0.5) * sensors as f64 / columns as f64 - 0.5
}

/// `count` weights drawn uniformly from [lo, hi]: every repertoire's random initial weights
/// (§3.6: PI and CI "random", AR, RR and actuator within [0, 0.07]).
pub(crate) fn uniform_weights(count: usize, [lo, hi]: [f64; 2], rng: &mut impl Rng) -> Vec<f64> {
    (0..count)
        .map(|_| lo + (hi - lo) * rng.random::<f64>())
        .collect()
}

fn weighted_pick(weights: &[f64], rng: &mut impl Rng) -> usize {
    let total: f64 = weights.iter().sum();
    let mut target = rng.random::<f64>() * total;
    let mut last_positive = 0;
    for (i, &w) in weights.iter().enumerate() {
        if w > 0.0 {
            last_positive = i;
            if target < w {
                return i;
            }
            target -= w;
        }
    }
    last_positive
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// A generator that always gives the same 64 bits.
    struct Constant(u64);

    impl rand::RngCore for Constant {
        fn next_u32(&mut self) -> u32 {
            (self.0 >> 32) as u32
        }
        fn next_u64(&mut self) -> u64 {
            self.0
        }
        fn fill_bytes(&mut self, dest: &mut [u8]) {
            for (b, s) in dest.iter_mut().zip(self.0.to_le_bytes().iter().cycle()) {
                *b = *s;
            }
        }
    }

    /// A column's sensors are drawn with weights exp(−d²/(2s²)), d the distance to the column's
    /// centre and s = spread·m/q. Three sensors, one column (centre 1, s = 3, 2s² = 18): the
    /// weights are e^(−1/18), 1, e^(−1/18), so sensor 0's share is e^(−1/18)/(1 + 2e^(−1/18))
    /// = 0.32710. A draw u = 0.325 picks sensor 0, u = 0.33 sensor 1. (With 2s + s = 9 in the
    /// exponent's denominator the share would be 0.32077, and u = 0.325 would pick sensor 1.)
    #[test]
    fn sensors_are_drawn_by_their_gaussian_weights() {
        let draw = |u: f64| {
            let bits = ((u * (1u64 << 53) as f64) as u64) << 11;
            ColumnWiring::draw(3, 1, 1, 1.0, &mut Constant(bits))
                .group(0)
                .to_vec()
        };
        assert_eq!(draw(0.325), [0]);
        assert_eq!(draw(0.33), [1]);
    }

    /// Sensor i is picked when the draw u·Σw falls in [w_0 + … + w_(i−1), w_0 + … + w_i):
    /// with weights 1, 1 (Σ = 2), u = 1/2 (the top bit alone) lands exactly on the boundary 1,
    /// which belongs to the second; u = 0 picks the first, and a weight of 0 is never picked.
    #[test]
    fn a_draw_on_a_boundary_picks_the_next_sensor() {
        use rand::Rng;
        assert_eq!(Constant(1 << 63).random::<f64>(), 0.5);
        assert_eq!(weighted_pick(&[1.0, 1.0], &mut Constant(1 << 63)), 1);
        assert_eq!(weighted_pick(&[1.0, 1.0], &mut Constant(0)), 0);
        assert_eq!(weighted_pick(&[0.0, 1.0, 1.0], &mut Constant(0)), 1);
        // u just below 1 with a last weight of 0: the last sensor with a weight.
        assert_eq!(weighted_pick(&[1.0, 1.0, 0.0], &mut Constant(u64::MAX)), 1);
        // Also when rounding carries the draw past every weight: (1 − 2⁻⁵³)·1 − 0.3 rounds to
        // 0.7, not below the second weight, and the last sensor, of weight 0, is still not it.
        assert_eq!(weighted_pick(&[0.3, 0.7, 0.0], &mut Constant(u64::MAX)), 1);
    }

    #[test]
    fn centres_cover_the_field_symmetrically() {
        assert!((column_centre(0, 67, 22) - 1.022_727).abs() < 1e-5);
        assert!((column_centre(21, 67, 22) - 64.977_27).abs() < 1e-4);
        let mid = (column_centre(10, 67, 22) + column_centre(11, 67, 22)) / 2.0;
        assert!((mid - 33.0).abs() < 1e-9);
    }

    #[test]
    fn groups_are_distinct_sorted_and_near_their_centre() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let wiring = ColumnWiring::draw(67, 22, 7, 1.0, &mut rng);
        for k in 0..22 {
            let group = wiring.group(k);
            assert_eq!(group.len(), 7);
            assert!(group.windows(2).all(|w| w[0] < w[1]), "{group:?}");
            let centre = column_centre(k, 67, 22);
            let mean = group.iter().sum::<usize>() as f64 / 7.0;
            assert!((mean - centre).abs() < 4.0, "column {k}: {group:?}");
        }
    }

    #[test]
    fn per_neuron_groups_draw_one_group_per_neuron_near_the_column() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let wiring = ColumnWiring::draw_groups(67, 22, 7, 1.0, 12, &mut rng);
        assert_eq!(wiring.groups_per_column(), 12);
        let mut distinct = std::collections::BTreeSet::new();
        for j in 0..12 {
            let group = wiring.neuron_group(5, j);
            assert!(group.windows(2).all(|w| w[0] < w[1]), "{group:?}");
            let mean = group.iter().sum::<usize>() as f64 / 7.0;
            assert!((mean - column_centre(5, 67, 22)).abs() < 4.0, "{group:?}");
            distinct.insert(group.to_vec());
        }
        assert!(distinct.len() > 6, "neurons draw their own groups");
        let field: Vec<f64> = (0..67).map(|i| i as f64).collect();
        let mut out = vec![0.0; 22 * 12 * 7];
        wiring.gather(&field, &mut out);
        let neuron = 5 * 12 + 3;
        let expected: Vec<f64> = wiring
            .neuron_group(5, 3)
            .iter()
            .map(|&i| i as f64)
            .collect();
        assert_eq!(&out[neuron * 7..neuron * 7 + 7], &expected[..]);
        // One group per column draws exactly what `draw` draws.
        let a = ColumnWiring::draw(67, 22, 7, 1.0, &mut ChaCha8Rng::seed_from_u64(9));
        let b = ColumnWiring::draw_groups(67, 22, 7, 1.0, 1, &mut ChaCha8Rng::seed_from_u64(9));
        assert_eq!(a, b);
    }

    #[test]
    fn contact_sensors_map_to_columns() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let wiring = ColumnWiring::draw(67, 22, 7, 1.0, &mut rng);
        assert_eq!(wiring.columns(), 22);
        assert_eq!(wiring.contact_column(0), 0);
        assert_eq!(wiring.contact_column(33), 10);
        assert_eq!(wiring.contact_column(66), 21);
        let wiring = ColumnWiring::draw(67, 25, 7, 1.0, &mut rng);
        assert_eq!(wiring.contact_column(66), 24);
    }

    /// With one group per column, every neuron of a column reads the column's group; a state
    /// saved before groups could be per neuron (no `groups_per_column`) loads as one per
    /// column.
    #[test]
    fn a_shared_group_is_every_neurons() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let wiring = ColumnWiring::draw(67, 22, 7, 1.0, &mut rng);
        assert_eq!(wiring.groups_per_column(), 1);
        for k in [0, 5, 21] {
            for j in 0..3 {
                assert_eq!(
                    wiring.neuron_group(k, j),
                    wiring.group(k),
                    "column {k} neuron {j}"
                );
            }
        }
        let mut saved = serde_json::to_value(&wiring).unwrap();
        saved.as_object_mut().unwrap().remove("groups_per_column");
        let loaded: ColumnWiring = serde_json::from_value(saved).unwrap();
        assert_eq!(loaded, wiring);
    }

    #[test]
    fn gather_reads_each_group() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        // Any group size, and the thesis's 7 sensors per column (a loop of its own).
        for (sensors, columns, per_column) in [(10, 2, 3), (67, 22, 7)] {
            let wiring = ColumnWiring::draw(sensors, columns, per_column, 1.0, &mut rng);
            let field: Vec<f64> = (0..sensors).map(|i| i as f64).collect();
            let mut out = vec![0.0; columns * per_column];
            wiring.gather(&field, &mut out);
            let expected: Vec<f64> = (0..columns)
                .flat_map(|k| wiring.group(k).to_vec())
                .map(|i| i as f64)
                .collect();
            assert_eq!(out, expected);
        }
    }
}
