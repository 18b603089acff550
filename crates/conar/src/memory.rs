//! Monotony detected by a declarative memory (ch. 4.2's proposal), an extension: the frames seen
//! are stored as ±1 patterns in a Hopfield network (Hopfield 1982), each new frame is recalled
//! against them, and coming back again and again to places seen long before, without a
//! contact, is an endless cycle. The parameters, and every choice the text leaves open, are in
//! [`MonotonyMemoryParams`].
//!
//! Two learning rules (`learning_rule`). Hebb's, w_ij = Σ_μ ξ_i^μ ξ_j^μ for i ≠ j, is
//! Hopfield's; with patterns as alike as a room's views (most rays far, most colours none) a
//! stored pattern is often not a fixed point of it, and a frame seen before is not recognised
//! (the memory's tests show one). The projection rule (Personnaz, Guyon and Dreyfus 1986),
//! W = Ξ C⁻¹ Ξᵀ with C_μν = ξ^μ · ξ^ν, makes every stored pattern a fixed point whatever their
//! correlations. Neither matrix is formed: with m = Ξᵀ s, the state's overlaps with the P
//! patterns, the local field is h_i = Σ_μ ξ_i^μ c_μ with c = m (Hebb, less the self-coupling
//! P s_i) or c = C⁻¹ m (projection), so a recall costs N·P per sweep instead of N², and the
//! state needs no N × N matrix.

use crate::derived::Derived;
use crate::params::{MemoryRule, MonotonyMemoryParams};
use serde::{Deserialize, Serialize};

/// A stored pattern.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredPattern {
    /// Its number, in the order patterns were stored.
    pub id: u64,
    /// ξ, one ±1 unit per character (`+` or `-`): per ray, its distance units then its colour
    /// units.
    #[serde(with = "signs")]
    pub units: Vec<i8>,
    /// The controller's iteration when it was stored.
    pub stored_at: u64,
    /// How often a look recognised it.
    pub recognitions: u64,
}

/// What one look at a frame found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Look {
    /// Nothing stored was near enough: the pattern was stored as `id`.
    Stored {
        /// The new pattern's number.
        id: u64,
    },
    /// The recall settled nearest to pattern `id`, which the frame overlaps by `overlap`;
    /// `revisit` when the robot arrived there from elsewhere long after storing it.
    Recognised {
        /// The number of the pattern the recall settled nearest to.
        id: u64,
        /// The frame's overlap (1/N) Σ ξ_i s_i with that pattern, in [−1, 1].
        overlap: f64,
        /// The robot arrived at the pattern from elsewhere, at least `min_age` iterations
        /// after it was stored.
        revisit: bool,
    },
}

/// The memory's patterns and its count of revisits since the last contact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DeclarativeMemory {
    /// The patterns stored, oldest first, at most `capacity`.
    pub patterns: Vec<StoredPattern>,
    /// Revisits since the last contact or monotony.
    pub revisits: u32,
    /// What the last look found, if the memory has looked.
    pub last_look: Option<Look>,
    next_id: u64,
    /// Scratch: the frame's pattern, the recall's state and the overlaps m_μ.
    #[serde(skip)]
    scratch: Derived<Scratch>,
}

#[derive(Clone, Debug, Default)]
struct Scratch {
    probe: Vec<i8>,
    state: Vec<i8>,
    /// m_μ, the state's overlap with each pattern.
    overlaps: Vec<f64>,
    /// c = C⁻¹ m (projection) or m (Hebb).
    coefficients: Vec<f64>,
    /// C⁻¹ ξ_i of the unit that flipped.
    column: Vec<f64>,
    /// (C + εI)⁻¹, P × P, for the patterns stored now when `inverse_valid`.
    inverse: Vec<f64>,
    inverse_valid: bool,
    /// The Cholesky factor and the solution vector of the inversion.
    factor: Vec<f64>,
    solve: Vec<f64>,
    /// C, P × P, exact (sums of ±1), kept up to date as patterns come and go; empty when it
    /// must be rebuilt (after loading a state).
    gram: Vec<f64>,
    /// The next C while a store writes it, and the probe's dots with the patterns kept.
    gram_next: Vec<f64>,
    probe_dots: Vec<f64>,
    /// ξ_i^μ by unit, `[unit][pattern]`: one unit's P values side by side for its local field;
    /// empty when the patterns changed since.
    by_unit: Vec<f64>,
}

/// What a look counts, for the diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LookCounts {
    /// The frame was stored as a new pattern.
    pub stored: bool,
    /// The frame's recall recognised a stored pattern.
    pub recognised: bool,
    /// The recognition was a revisit.
    pub revisit: bool,
    /// The recall settled on a pattern other than the one the frame itself overlaps most.
    pub recall_moved: bool,
}

impl DeclarativeMemory {
    /// An empty memory with its scratch sized for `units` units and `params.capacity` patterns.
    pub fn new(units: usize, params: &MonotonyMemoryParams) -> Self {
        let mut memory = Self::default();
        memory.reserve(units, params.capacity);
        memory
    }

    fn reserve(&mut self, units: usize, capacity: usize) {
        let s = &mut self.scratch.0;
        s.probe.resize(units, -1);
        s.state.resize(units, -1);
        for v in [&mut s.overlaps, &mut s.coefficients, &mut s.column] {
            v.resize(capacity, 0.0);
        }
        s.inverse_valid = false;
        s.gram.clear();
        s.by_unit.clear();
        self.patterns
            .reserve(capacity.saturating_sub(self.patterns.len()));
    }

    /// A contact: the cycle, if there was one, is broken.
    pub fn contact(&mut self) {
        self.revisits = 0;
    }

    /// Looks at a frame at `iteration`: recalls it, recognises or stores it, and counts a
    /// revisit. Returns what it found and whether the revisits now make a cycle (which restarts
    /// their count).
    pub fn look(
        &mut self,
        distances: &[f64],
        colours: &[f64],
        iteration: u64,
        params: &MonotonyMemoryParams,
    ) -> (LookCounts, bool) {
        let units = params.units(distances.len());
        if self.scratch.0.probe.len() != units || self.scratch.0.overlaps.len() < params.capacity {
            self.reserve(units, params.capacity);
        }
        encode(distances, colours, params, &mut self.scratch.0.probe);
        let mut counts = LookCounts::default();
        let recognised = self.recall(params);
        let look = match recognised {
            Some((index, overlap, moved)) => {
                counts.recall_moved = moved;
                let pattern = &mut self.patterns[index];
                pattern.recognitions += 1;
                let arrived = current(self.last_look) != Some(pattern.id);
                let revisit =
                    arrived && iteration.saturating_sub(pattern.stored_at) >= params.min_age;
                counts.recognised = true;
                counts.revisit = revisit;
                self.revisits += u32::from(revisit);
                Look::Recognised {
                    id: pattern.id,
                    overlap,
                    revisit,
                }
            }
            None => {
                let id = self.store(iteration, params.capacity);
                counts.stored = true;
                Look::Stored { id }
            }
        };
        self.last_look = Some(look);
        let cycle = self.revisits >= params.revisits_for_cycle;
        if cycle {
            self.revisits = 0;
        }
        (counts, cycle)
    }

    /// Hopfield recall of the probe, then the stored pattern the state settled nearest to.
    /// Returns its index, the probe's own overlap with it, and whether the recall moved away
    /// from the pattern the probe overlaps most; `None` if the probe is not within
    /// `match_overlap` of it.
    fn recall(&mut self, params: &MonotonyMemoryParams) -> Option<(usize, f64, bool)> {
        let count = self.patterns.len();
        if count == 0 {
            return None;
        }
        let projection = params.learning_rule == MemoryRule::Projection;
        self.refresh(projection);
        let Scratch {
            probe,
            state,
            overlaps,
            coefficients,
            column,
            inverse,
            by_unit,
            ..
        } = &mut self.scratch.0;
        let (m, c, column) = (
            &mut overlaps[..count],
            &mut coefficients[..count],
            &mut column[..count],
        );
        state.copy_from_slice(probe);
        for (m, p) in m.iter_mut().zip(&self.patterns) {
            *m = dot(&p.units, state) as f64;
        }
        let nearest_to_probe = argmax(m);
        if projection {
            multiply(inverse, m, c);
        } else {
            c.copy_from_slice(m);
        }
        let self_coupling = if projection { 0.0 } else { count as f64 };
        for _ in 0..params.recall_sweeps {
            let mut changed = false;
            for (unit, xi) in state.iter_mut().zip(by_unit.chunks_exact(count)) {
                let field = xi.iter().zip(c.iter()).map(|(x, c)| x * c).sum::<f64>()
                    - self_coupling * f64::from(*unit);
                let next = if field > 0.0 {
                    1
                } else if field < 0.0 {
                    -1
                } else {
                    *unit
                };
                if next == *unit {
                    continue;
                }
                *unit = next;
                changed = true;
                // The flip changes every overlap by 2 s_i ξ_i^μ, and c with it.
                let step = 2.0 * f64::from(next);
                column.copy_from_slice(xi);
                for (m, x) in m.iter_mut().zip(column.iter()) {
                    *m += step * x;
                }
                if projection {
                    for (c, row) in c.iter_mut().zip(inverse.chunks_exact(count)) {
                        *c += step
                            * row
                                .iter()
                                .zip(column.iter())
                                .map(|(a, x)| a * x)
                                .sum::<f64>();
                    }
                } else {
                    c.copy_from_slice(m);
                }
            }
            if !changed {
                break;
            }
        }
        let settled = argmax(m);
        let overlap = dot(&self.patterns[settled].units, probe) as f64 / probe.len() as f64;
        (overlap >= params.match_overlap).then_some((settled, overlap, settled != nearest_to_probe))
    }

    /// Rebuilds what the patterns changed: the by-unit layout, and for the projection rule C
    /// (in full only after loading a state) and its inverse.
    fn refresh(&mut self, projection: bool) {
        let count = self.patterns.len();
        let s = &mut self.scratch.0;
        if s.by_unit.len() != count * s.probe.len() {
            s.by_unit.clear();
            for i in 0..s.probe.len() {
                s.by_unit
                    .extend(self.patterns.iter().map(|p| f64::from(p.units[i])));
            }
        }
        if !projection {
            return;
        }
        if s.gram.len() != count * count {
            s.gram = gram(&self.patterns);
        }
        if !s.inverse_valid {
            let ridge = s.probe.len() as f64 / 100.0;
            let regularised = |i: usize, j: usize| {
                let g = s.gram[i * count + j];
                if i == j { g + ridge } else { g }
            };
            symmetric_inverse(
                regularised,
                count,
                &mut s.factor,
                &mut s.solve,
                &mut s.inverse,
            );
            s.inverse_valid = true;
        }
    }

    /// C after storing the probe: without the oldest pattern's row and column when it is
    /// forgotten, with the probe's dots with the others and itself appended (written beside C
    /// and swapped in, so that a store allocates nothing once the buffers have grown).
    fn grow_gram(&mut self, forgets_oldest: bool) {
        let s = &mut self.scratch.0;
        let old = self.patterns.len();
        if s.gram.len() != old * old {
            // Stale (after loading a state): rebuilt whole at the next recall.
            s.gram.clear();
            return;
        }
        let kept = usize::from(forgets_oldest)..old;
        s.probe_dots.clear();
        s.probe_dots.extend(
            self.patterns[kept.clone()]
                .iter()
                .map(|p| dot(&p.units, &s.probe) as f64),
        );
        s.gram_next.clear();
        for (row, a) in kept.clone().enumerate() {
            s.gram_next
                .extend_from_slice(&s.gram[a * old + kept.start..(a + 1) * old]);
            s.gram_next.push(s.probe_dots[row]);
        }
        s.gram_next.extend_from_slice(&s.probe_dots);
        s.gram_next.push(s.probe.len() as f64);
        std::mem::swap(&mut s.gram, &mut s.gram_next);
    }

    /// Stores the probe, forgetting the oldest pattern when the memory is full.
    fn store(&mut self, iteration: u64, capacity: usize) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        let full = self.patterns.len() >= capacity;
        self.grow_gram(full);
        self.scratch.0.inverse_valid = false;
        self.scratch.0.by_unit.clear();
        let probe = &self.scratch.0.probe;
        if full {
            // The oldest pattern's units are reused: a full memory stores without allocating.
            let mut oldest = self.patterns.remove(0);
            oldest.units.copy_from_slice(probe);
            oldest.id = id;
            oldest.stored_at = iteration;
            oldest.recognitions = 0;
            self.patterns.push(oldest);
        } else {
            self.patterns.push(StoredPattern {
                id,
                units: probe.clone(),
                stored_at: iteration,
                recognitions: 0,
            });
        }
        id
    }
}

/// The pattern a look recognised or stored: where the robot was at that look.
pub fn current(look: Option<Look>) -> Option<u64> {
    look.map(|look| match look {
        Look::Stored { id } | Look::Recognised { id, .. } => id,
    })
}

/// The frame as ±1 units: per ray, thermometer codes of its distance (unit b on below
/// (b + 1)/(d + 1)) and of its colour (unit b on above (b + 1)/(c + 1)).
pub fn encode(distances: &[f64], colours: &[f64], params: &MonotonyMemoryParams, out: &mut [i8]) {
    let (d, c) = (params.distance_units, params.colour_units);
    let sign = |on: bool| if on { 1 } else { -1 };
    for (ray, (&distance, &colour)) in distances.iter().zip(colours).enumerate() {
        let units = &mut out[ray * (d + c)..(ray + 1) * (d + c)];
        for (b, unit) in units[..d].iter_mut().enumerate() {
            *unit = sign(distance < (b + 1) as f64 / (d + 1) as f64);
        }
        for (b, unit) in units[d..].iter_mut().enumerate() {
            *unit = sign(colour > (b + 1) as f64 / (c + 1) as f64);
        }
    }
}

fn dot(a: &[i8], b: &[i8]) -> i64 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| i64::from(x) * i64::from(y))
        .sum()
}

/// The patterns' Gram matrix C_μν = ξ^μ · ξ^ν, row-major. The recall inverts C + εI: the ridge
/// ε = N/100 keeps it invertible when patterns are linearly dependent, and for independent
/// patterns leaves each one a fixed point of the recall (its field keeps every unit's sign).
fn gram(patterns: &[StoredPattern]) -> Vec<f64> {
    let p = patterns.len();
    let mut gram = vec![0.0; p * p];
    for a in 0..p {
        for b in 0..p {
            gram[a * p + b] = dot(&patterns[a].units, &patterns[b].units) as f64;
        }
    }
    gram
}

/// The inverse of the symmetric positive definite n × n matrix `a(i, j)` by its Cholesky factor
/// L (A = L Lᵀ): A⁻¹ = L⁻ᵀ L⁻¹, column by column, into `inverse` (`factor` and `solve` are the
/// working buffers).
fn symmetric_inverse(
    a: impl Fn(usize, usize) -> f64,
    n: usize,
    factor: &mut Vec<f64>,
    solve: &mut Vec<f64>,
    inverse: &mut Vec<f64>,
) {
    let (l, y) = (factor, solve);
    l.clear();
    l.resize(n * n, 0.0);
    for i in 0..n {
        for j in 0..=i {
            let sum: f64 = (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum();
            l[i * n + j] = if i == j {
                (a(i, i) - sum).max(f64::MIN_POSITIVE).sqrt()
            } else {
                (a(i, j) - sum) / l[j * n + j]
            };
        }
    }
    inverse.clear();
    inverse.resize(n * n, 0.0);
    y.clear();
    y.resize(n, 0.0);
    for col in 0..n {
        // L y = e_col, then Lᵀ x = y.
        for i in 0..n {
            let e = if i == col { 1.0 } else { 0.0 };
            let sum: f64 = (0..i).map(|k| l[i * n + k] * y[k]).sum();
            y[i] = (e - sum) / l[i * n + i];
        }
        for i in (0..n).rev() {
            let sum: f64 = (i + 1..n)
                .map(|k| l[k * n + i] * inverse[k * n + col])
                .sum();
            inverse[i * n + col] = (y[i] - sum) / l[i * n + i];
        }
    }
}

/// out = A x for a square row-major A.
fn multiply(a: &[f64], x: &[f64], out: &mut [f64]) {
    let n = x.len();
    for (i, o) in out.iter_mut().enumerate() {
        *o = a[i * n..(i + 1) * n]
            .iter()
            .zip(x)
            .map(|(a, x)| a * x)
            .sum();
    }
}

/// The index of the largest value, the first of equals.
fn argmax(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        if v > values[best] {
            best = i;
        }
    }
    best
}

/// ±1 units as a string of `+` and `-`.
mod signs {
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    pub fn serialize<S: Serializer>(units: &[i8], s: S) -> Result<S::Ok, S::Error> {
        let text: String = units
            .iter()
            .map(|&u| if u > 0 { '+' } else { '-' })
            .collect();
        s.serialize_str(&text)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<i8>, D::Error> {
        let text = String::deserialize(d)?;
        text.chars()
            .map(|c| match c {
                '+' => Ok(1),
                '-' => Ok(-1),
                other => Err(D::Error::custom(format!(
                    "a pattern unit is `+` or `-`, not `{other}`"
                ))),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const RAYS: usize = 67;

    fn params() -> MonotonyMemoryParams {
        MonotonyMemoryParams {
            enabled: true,
            ..MonotonyMemoryParams::default()
        }
    }

    /// A frame of random walls: runs of rays at one distance and one colour.
    fn random_frame(rng: &mut impl Rng) -> (Vec<f64>, Vec<f64>) {
        let mut distances = Vec::with_capacity(RAYS);
        let mut colours = Vec::with_capacity(RAYS);
        while distances.len() < RAYS {
            let run = rng.random_range(3..15);
            let d: f64 = rng.random();
            let c: f64 = if d < 0.9 { rng.random() } else { 0.0 };
            for _ in 0..run {
                distances.push(d);
                colours.push(c);
            }
        }
        distances.truncate(RAYS);
        colours.truncate(RAYS);
        (distances, colours)
    }

    #[test]
    fn frames_are_thermometer_coded() {
        let p = params();
        let mut out = vec![0; 2 * p.units(1)];
        // Distance 0.2 is below 1/3 and 2/3: both on; colour 0.5 is above 1/3, not 2/3.
        // Distance 0.9: neither; colour 0 (nothing seen): neither.
        encode(&[0.2, 0.9], &[0.5, 0.0], &p, &mut out);
        assert_eq!(out, [1, 1, 1, -1, -1, -1, -1, -1]);
    }

    /// Other unit counts: 3 distance units (on below 1/4, 2/4, 3/4) and 1 colour unit (on
    /// above 1/2), 4 units a ray. Ray 0, distance 0.3 and colour 0.6: off, on, on; on. Ray 1,
    /// 0.8 and 0.2: every unit off. Ray 2, distance 0.5, exactly the second threshold (2/4 is
    /// exact in binary), is not below it: off, off, on; colour 0.5 is not above 1/2: off.
    #[test]
    fn each_ray_gets_its_own_distance_and_colour_units() {
        let p = MonotonyMemoryParams {
            distance_units: 3,
            colour_units: 1,
            ..params()
        };
        let mut out = vec![0; p.units(3)];
        encode(&[0.3, 0.8, 0.5], &[0.6, 0.2, 0.5], &p, &mut out);
        assert_eq!(out, [-1, 1, 1, 1, -1, -1, -1, -1, -1, -1, 1, -1]);
    }

    /// The Gram matrix grown a store at a time, the oldest pattern's row and column dropped once
    /// the memory is full, is the matrix of the patterns kept: C_μν = ξ^μ · ξ^ν, rebuilt here
    /// from the patterns after every look (capacity 4, seven different frames).
    #[test]
    fn the_grown_gram_matrix_is_that_of_the_patterns_kept() {
        let p = MonotonyMemoryParams {
            capacity: 4,
            ..params()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        for i in 0..7u64 {
            let (d, c) = random_frame(&mut rng);
            memory.look(&d, &c, 25 * i, &p);
            assert_eq!(memory.patterns.len(), (i as usize + 1).min(4));
            assert_eq!(
                memory.scratch.0.gram,
                gram(&memory.patterns),
                "after look {i}"
            );
        }
    }

    /// Hebb's rule, h_i = Σ_μ ξ_i^μ m_μ − P·s_i: a unit whose local field is exactly 0 keeps
    /// its sign. With the patterns
    /// ξ¹ = (+, +, +, −) and ξ² = (+, +, +, +) and the probe ξ¹, the overlaps are m = (4, 2);
    /// the fourth unit's field is ξ¹₄m₁ + ξ²₄m₂ − P·s₄ = −4 + 2 + 2 = 0, the others'
    /// 4 + 2 − 2 = 4. So ξ¹ is a fixed point, recalled as itself: pattern 0, overlap 1, the
    /// recall not moved. (Were a zero field to set the unit on, the state would become ξ².)
    #[test]
    fn a_unit_at_zero_field_keeps_its_sign_and_a_wrong_one_is_corrected() {
        let p = MonotonyMemoryParams {
            learning_rule: MemoryRule::Hebb,
            ..params()
        };
        let mut memory = DeclarativeMemory::new(4, &p);
        for (id, units) in [vec![1, 1, 1, -1], vec![1, 1, 1, 1]]
            .into_iter()
            .enumerate()
        {
            memory.patterns.push(StoredPattern {
                id: id as u64,
                units,
                stored_at: 0,
                recognitions: 0,
            });
        }
        memory.scratch.0.probe = vec![1, 1, 1, -1];
        assert_eq!(memory.recall(&p), Some((0, 1.0, false)));
        assert_eq!(memory.scratch.0.state, [1, 1, 1, -1]);
        // ξ² with its third unit wrong, (+, +, −, +): m = (0, 2). The first two units' fields
        // are 0 + 2 − 2 = 0 (kept); the third's 0 + 2 − 2·(−1) = 4, so it turns on (m becomes
        // (2, 4)); the fourth's −2 + 4 − 2 = 0 (kept). The recall corrects the probe to ξ²,
        // which the self-coupling −P·s_i leaves stable; a self-coupling of the other sign
        // would hold the wrong unit (field 0 + 2 + 2·(−1) = 0).
        memory.scratch.0.probe = vec![1, 1, -1, 1];
        memory.recall(&p);
        assert_eq!(memory.scratch.0.state, [1, 1, 1, 1]);
    }

    /// Of equal overlaps the first wins.
    #[test]
    fn argmax_takes_the_first_of_equals() {
        assert_eq!(argmax(&[1.0, 3.0, 3.0, 2.0]), 1);
        assert_eq!(argmax(&[2.0, 2.0]), 0);
        assert_eq!(argmax(&[-1.0, 4.0]), 1);
    }

    /// A colour exactly at a threshold is not above it: with 2 colour units the thresholds are
    /// 1/3 and 2/3, and blue's hue, 240/360, is the double nearest 2/3, as 2/3 is: its second
    /// unit stays off, as for any colour not above 2/3.
    #[test]
    fn a_colour_at_a_threshold_is_not_above_it() {
        let p = params();
        let mut out = vec![0; p.units(1)];
        assert_eq!(240.0f64 / 360.0, 2.0 / 3.0);
        encode(&[0.9], &[240.0 / 360.0], &p, &mut out);
        assert_eq!(out, [-1, -1, 1, -1]);
        encode(&[0.9], &[(2.0f64 / 3.0).next_up()], &p, &mut out);
        assert_eq!(out, [-1, -1, 1, 1]);
    }

    /// The inverse of A = [[4, 2], [2, 3]] (det 4·3 − 2·2 = 8) is [[3, −2], [−2, 4]]/8, and the
    /// Cholesky route gives it to rounding: L = [[2, 0], [1, √2]].
    #[test]
    fn the_inverse_of_a_2x2_matrix_is_its_adjugate_over_its_determinant() {
        let a = [4.0, 2.0, 2.0, 3.0];
        let (mut factor, mut solve, mut inverse) = (Vec::new(), Vec::new(), Vec::new());
        symmetric_inverse(
            |i, j| a[i * 2 + j],
            2,
            &mut factor,
            &mut solve,
            &mut inverse,
        );
        for (got, want) in inverse.iter().zip([0.375, -0.25, -0.25, 0.5]) {
            assert!((got - want).abs() < 1e-15, "{inverse:?}");
        }
    }

    /// A memory made for 2 patterns and then looked with room for 4 grows its buffers: four
    /// different frames are four patterns.
    #[test]
    fn a_larger_capacity_takes_effect_on_the_next_look() {
        let small = MonotonyMemoryParams {
            capacity: 2,
            ..params()
        };
        let large = MonotonyMemoryParams {
            capacity: 4,
            ..params()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut memory = DeclarativeMemory::new(small.units(RAYS), &small);
        for i in 0..4 {
            let (d, c) = random_frame(&mut rng);
            memory.look(&d, &c, i, &large);
        }
        assert_eq!(memory.patterns.len(), 4);
    }

    #[test]
    fn a_recall_corrects_flipped_units() {
        let p = params();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        let frames: Vec<_> = (0..10).map(|_| random_frame(&mut rng)).collect();
        for (i, (d, c)) in frames.iter().enumerate() {
            memory.look(d, c, i as u64, &p);
        }
        assert_eq!(
            memory.patterns.len(),
            10,
            "ten different frames, ten patterns"
        );
        // Frame 3 with a few rays misread is recognised as frame 3.
        let (mut d, c) = frames[3].clone();
        for ray in [5, 30, 60] {
            d[ray] = 1.0 - d[ray];
        }
        let (counts, _) = memory.look(&d, &c, 10, &p);
        assert!(counts.recognised && !counts.stored, "{counts:?}");
        assert!(matches!(
            memory.last_look,
            Some(Look::Recognised { id: 3, .. })
        ));
    }

    /// The projection rule's coefficients are c = (C + rI)⁻¹ m (C the patterns' Gram matrix,
    /// C_μν = ξ^μ·ξ^ν, r = N/100 its ridge, m the overlaps ξ^μ·s), and a recall keeps them so
    /// as it flips units: each flip of s_i by 2s_i changes m by 2s_i ξ_i and c by
    /// 2s_i (C + rI)⁻¹ ξ_i. So after a recall that flipped units, (C + rI)·c equals m to
    /// rounding (m, c and the entries of C are sums of ±1 over N = 268 units, whole numbers of
    /// at most N), and the inverse times (C + rI) is the identity.
    #[test]
    fn the_projection_rules_coefficients_stay_the_inverse_gram_times_the_overlaps() {
        let p = params();
        assert_eq!(p.learning_rule, MemoryRule::Projection);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let units = p.units(RAYS);
        let mut memory = DeclarativeMemory::new(units, &p);
        let frames: Vec<_> = (0..6).map(|_| random_frame(&mut rng)).collect();
        for (i, (d, c)) in frames.iter().enumerate() {
            memory.look(d, c, i as u64, &p);
        }
        let count = memory.patterns.len();
        assert_eq!(count, 6, "six different frames, six patterns");
        // Frame 2 with a few rays misread, so that the recall flips units back.
        let (mut d, c) = frames[2].clone();
        for ray in [5, 30, 60] {
            d[ray] = 1.0 - d[ray];
        }
        encode(&d, &c, &p, &mut memory.scratch.0.probe);
        memory.recall(&p).expect("recognised");
        let s = &memory.scratch.0;
        assert_ne!(s.state, s.probe, "the recall flipped units");
        let ridge = units as f64 / 100.0;
        let units_of = |i: usize| &memory.patterns[i].units;
        let regularised = |i: usize, j: usize| {
            let g = dot(units_of(i), units_of(j)) as f64;
            if i == j { g + ridge } else { g }
        };
        for i in 0..count {
            let m_i = dot(units_of(i), &s.state) as f64;
            let c_times: f64 = (0..count)
                .map(|j| regularised(i, j) * s.coefficients[j])
                .sum();
            assert!(
                (c_times - m_i).abs() < 1e-6,
                "row {i}: (C + rI)c = {c_times}, m = {m_i}"
            );
            for j in 0..count {
                let unit: f64 = (0..count)
                    .map(|k| s.inverse[i * count + k] * regularised(k, j))
                    .sum();
                let identity = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (unit - identity).abs() < 1e-9,
                    "(C + rI)⁻¹(C + rI) at ({i}, {j}) is {unit}"
                );
            }
        }
    }

    /// A scripted cycle: eight places visited in turn, each seen for 100 iterations, looked at
    /// every 25 as the controller does. A lap takes 800 iterations.
    #[test]
    fn a_cycle_of_places_is_detected() {
        let p = params();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let places: Vec<_> = (0..8).map(|_| random_frame(&mut rng)).collect();
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        let mut fired_at = None;
        for iteration in (25..4000).step_by(25) {
            let (d, c) = &places[(iteration as usize / 100) % 8];
            if memory.look(d, c, iteration, &p).1 {
                fired_at = Some(iteration);
                break;
            }
        }
        // Lap 1 stores the eight places; from lap 2 every arrival is a revisit (each place was
        // stored 800 iterations before, more than min_age = 500), one per 100 iterations: the
        // 12th revisit is at 800 + 11·100 = 1900.
        assert_eq!(fired_at, Some(1900));
        assert_eq!(memory.patterns.len(), 8);
        assert_eq!(memory.revisits, 0, "a cycle restarts the count");
    }

    /// Hebb's rule on views as alike as these fails to recognise a place seen exactly before
    /// (its pattern is not a fixed point), and stores it again; the projection rule does not.
    #[test]
    fn hebbs_rule_forgets_alike_patterns_the_projection_rule_keeps() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let places: Vec<_> = (0..8).map(|_| random_frame(&mut rng)).collect();
        let stored = |learning_rule| {
            let p = MonotonyMemoryParams {
                learning_rule,
                revisits_for_cycle: u32::MAX,
                ..params()
            };
            let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
            for iteration in (25..4000).step_by(25) {
                let (d, c) = &places[(iteration as usize / 100) % 8];
                memory.look(d, c, iteration, &p);
            }
            memory.patterns.len()
        };
        assert_eq!(stored(MemoryRule::Projection), 8);
        assert!(stored(MemoryRule::Hebb) > 8);
    }

    #[test]
    fn a_contact_breaks_the_count() {
        let p = params();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let places: Vec<_> = (0..8).map(|_| random_frame(&mut rng)).collect();
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        for iteration in (25..4000).step_by(25) {
            if iteration % 1000 == 0 {
                memory.contact();
            }
            let (d, c) = &places[(iteration as usize / 100) % 8];
            assert!(!memory.look(d, c, iteration, &p).1, "at {iteration}");
        }
    }

    #[test]
    fn an_exploring_path_never_makes_a_cycle() {
        // New places all the time: each is stored, none is revisited, nothing fires, and the
        // memory keeps its capacity's newest patterns.
        let p = params();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        let mut place = random_frame(&mut rng);
        for iteration in (25..40_000).step_by(25) {
            if iteration % 100 == 0 {
                place = random_frame(&mut rng);
            }
            let (counts, cycle) = memory.look(&place.0, &place.1, iteration, &p);
            assert!(!cycle && !counts.revisit, "at {iteration}");
        }
        assert_eq!(memory.patterns.len(), p.capacity);
        // C kept up to date store by store, the oldest forgotten each time, is C rebuilt.
        assert_eq!(memory.scratch.0.gram, gram(&memory.patterns));
        let ids: Vec<u64> = memory.patterns.iter().map(|p| p.id).collect();
        let newest = *ids.last().unwrap();
        assert_eq!(
            ids,
            ((newest + 1 - p.capacity as u64)..=newest).collect::<Vec<_>>()
        );
    }

    #[test]
    fn staying_in_one_place_is_not_a_revisit() {
        let p = params();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (d, c) = random_frame(&mut rng);
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        for iteration in (25..10_000).step_by(25) {
            let (counts, cycle) = memory.look(&d, &c, iteration, &p);
            assert!(!cycle && !counts.revisit);
        }
        assert_eq!(memory.patterns.len(), 1);
        assert_eq!(memory.patterns[0].recognitions, 10_000 / 25 - 2);
    }

    #[test]
    fn patterns_save_as_signs_and_load_back() {
        let p = params();
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut memory = DeclarativeMemory::new(p.units(RAYS), &p);
        for i in 0..3 {
            let (d, c) = random_frame(&mut rng);
            memory.look(&d, &c, i, &p);
        }
        let json = serde_json::to_string(&memory).unwrap();
        assert!(
            json.contains("\"units\":\"+") || json.contains("\"units\":\"-"),
            "{json}"
        );
        let back: DeclarativeMemory = serde_json::from_str(&json).unwrap();
        assert_eq!(back.patterns, memory.patterns);
        let bad = json.replacen("\"units\":\"", "\"units\":\"x", 1);
        let err = serde_json::from_str::<DeclarativeMemory>(&bad).unwrap_err();
        assert!(err.to_string().contains("not `x`"), "{err}");
    }
}
