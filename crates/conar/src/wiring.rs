//! How PI and CI columns are wired to the sensors (ch. 3.3, fig. 3.3).
//!
//! "Each neuron of a column establishes connections with a group of sensors defined according to
//! a specific probability distribution." The figure is lost; design §2 fixes the distribution:
//! column k is centred at sensor c_k = (k + 0.5)·m/q − 0.5 and draws g distinct sensors with
//! probability ∝ exp(−(i − c_k)² / (2 s²)), s = spread·m/q, once, at construction. All neurons of
//! a column share the group, since eq. (2) compares one input vector with every neuron's weights.

use crate::elementary::exp;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The sensor groups of one repertoire: `groups[k·g .. (k+1)·g]` are column k's sensors, sorted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnWiring {
    sensors: usize,
    columns: usize,
    per_column: usize,
    groups: Vec<usize>,
}

impl ColumnWiring {
    /// Draws the groups of `columns` columns over `sensors` sensors, `per_column` each.
    pub fn draw(
        sensors: usize,
        columns: usize,
        per_column: usize,
        spread: f64,
        rng: &mut impl Rng,
    ) -> Self {
        let per_column = per_column.min(sensors);
        let s = spread * sensors as f64 / columns as f64;
        let mut groups = Vec::with_capacity(columns * per_column);
        let mut weights = vec![0.0; sensors];
        for k in 0..columns {
            let centre = column_centre(k, sensors, columns);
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
        Self {
            sensors,
            columns,
            per_column,
            groups,
        }
    }

    /// Column k's sensor indices.
    pub fn group(&self, column: usize) -> &[usize] {
        &self.groups[column * self.per_column..(column + 1) * self.per_column]
    }

    pub fn columns(&self) -> usize {
        self.columns
    }

    /// g, the length of each column's input vector.
    pub fn per_column(&self) -> usize {
        self.per_column
    }

    /// Gathers every column's input vector from a sensor field into `out` (q·g values).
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
    fn contact_sensors_map_to_columns() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let wiring = ColumnWiring::draw(67, 22, 7, 1.0, &mut rng);
        assert_eq!(wiring.contact_column(0), 0);
        assert_eq!(wiring.contact_column(33), 10);
        assert_eq!(wiring.contact_column(66), 21);
        let wiring = ColumnWiring::draw(67, 25, 7, 1.0, &mut rng);
        assert_eq!(wiring.contact_column(66), 24);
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
