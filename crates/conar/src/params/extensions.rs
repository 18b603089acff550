//! The mechanisms the thesis proposes and does not build (ch. 4.2, 4.5, 7.2), each off by
//! default so that the thesis's three generations are unchanged. Every choice the text leaves
//! open is a field with a stated default; docs/model.md ("Extensions") gives the lines each
//! rests on, and docs/extensions.md what each does to the results.

use serde::{Deserialize, Serialize};

/// The three extensions.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExtensionParams {
    /// Symmetric learning (ch. 4.5, 7.2): contacts also teach the mirrored column.
    pub symmetric_learning: SymmetricLearningParams,
    /// Monotony detected by a declarative memory (ch. 4.2) instead of, or beside, the timer λ.
    pub monotony_memory: MonotonyMemoryParams,
    /// The evolved PI Reasoning Control (ch. 7.2): per-column Θ_k, ϕ_k from a genetic algorithm.
    pub evolved_control: EvolvedControlParams,
}

impl ExtensionParams {
    /// Whether any extension is on.
    pub fn any(&self) -> bool {
        self.symmetric_learning.enabled
            || self.monotony_memory.enabled
            || self.evolved_control.enabled
    }
}

/// Symmetric learning (ch. 4.5: "each collision on one side generates learning events on both
/// sides of the neural network architecture"; ch. 7.2: "fires learning events on both parts
/// (left and right) of the neural architecture when a contact is detected").
///
/// A contact at sensor s also fires the learning events of a contact at the mirrored sensor
/// m − 1 − s: CI, PI, AR or RR and the actuator learn in that sensor's column, with the reflex
/// the innate repertoire gives there. The reflex sent to the robot is the real contact's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SymmetricLearningParams {
    /// Whether symmetric learning is on (off by default: not in the thesis's controllers).
    pub enabled: bool,
    /// Which contacts are mirrored: ch. 4.5 says "each collision", ch. 7.2 "when a contact is
    /// detected".
    pub contacts: MirroredContacts,
    /// What the mirrored column learns from: the text does not say.
    pub pattern: MirroredPattern,
}

impl Default for SymmetricLearningParams {
    fn default() -> Self {
        Self {
            enabled: false,
            contacts: MirroredContacts::All,
            pattern: MirroredPattern::MirroredFrame,
        }
    }
}

/// Which contacts fire a mirrored learning event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MirroredContacts {
    /// Repulsive and attractive contacts (ch. 7.2).
    All,
    /// Repulsive contacts only (ch. 4.5's "each collision").
    Repulsive,
}

/// The input pattern a mirrored learning event learns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MirroredPattern {
    /// The frame reflected left to right (ray i reads what ray m − 1 − i read): the mirrored
    /// column learns the situation it would have seen had the obstacle been on its side.
    MirroredFrame,
    /// The frame as it is: the mirrored column learns what it sees now.
    OwnView,
}

/// Monotony detected by a declarative memory (ch. 4.2: "The most suitable and natural way for
/// detecting this situation is with a declarative memory system. This memory system (possibly
/// composed of Hopfield neural networks \[31\]) should store visual patterns (e.g., distance and
/// color patterns) and then compare the current input pattern to the stored ones").
///
/// Every `period` iterations without a contact the frame is coded as a pattern of ±1 units and
/// recalled by a Hopfield network (Hopfield 1982) of the patterns stored so far. A recall that
/// settles within `match_overlap` of a stored pattern is a recognition; a pattern recognised
/// nowhere is stored. Arriving at a pattern stored at least `min_age` iterations before is a
/// revisit, and `revisits_for_cycle` revisits since the last contact (or monotony) are a
/// monotony, punished as the timer's are (ch. 4.6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MonotonyMemoryParams {
    /// Whether the declarative memory is on (off by default: not in the thesis's controllers).
    pub enabled: bool,
    /// Whether the timer λ (ch. 4.2) keeps running beside the memory (either fires a monotony).
    /// The thesis proposes the memory instead of the timer.
    pub keep_timer: bool,
    /// Iterations between two looks at the frame.
    pub period: u32,
    /// Units per ray coding its distance: a thermometer code, unit b on when the reading is
    /// below (b + 1)/(units + 1) of the range.
    pub distance_units: usize,
    /// Units per ray coding its colour (hue/360): unit b on when it is above (b + 1)/(units + 1).
    pub colour_units: usize,
    /// Patterns kept; when full, the oldest is forgotten. Hopfield's network recalls reliably up
    /// to about 0.14 patterns per unit.
    pub capacity: usize,
    /// How the patterns make the network's weights.
    pub learning_rule: MemoryRule,
    /// Asynchronous update sweeps of a recall, at most (a recall also ends when no unit changes).
    pub recall_sweeps: u32,
    /// The overlap (1/N) Σ ξ_i s_i with a stored pattern ξ that counts as recognising it.
    pub match_overlap: f64,
    /// Iterations a pattern must have been stored before arriving at it counts as a revisit, so
    /// that the patterns of a straight run along one wall are not a cycle.
    pub min_age: u64,
    /// Revisits since the last contact that make a monotony.
    pub revisits_for_cycle: u32,
}

impl Default for MonotonyMemoryParams {
    fn default() -> Self {
        Self {
            enabled: false,
            keep_timer: false,
            period: 25,
            distance_units: 2,
            colour_units: 2,
            capacity: 24,
            learning_rule: MemoryRule::Projection,
            recall_sweeps: 5,
            match_overlap: 0.9,
            min_age: 500,
            revisits_for_cycle: 12,
        }
    }
}

impl MonotonyMemoryParams {
    /// N, the memory's units for `sensors` rays.
    pub fn units(&self, sensors: usize) -> usize {
        sensors * (self.distance_units + self.colour_units)
    }
}

/// The learning rule of the declarative memory's Hopfield network.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MemoryRule {
    /// w_ij = Σ_μ ξ_i^μ ξ_j^μ, i ≠ j (Hopfield 1982).
    Hebb,
    /// W = Ξ C⁻¹ Ξᵀ, C_μν = ξ^μ · ξ^ν (Personnaz, Guyon and Dreyfus 1986): every stored pattern
    /// a fixed point, however alike the patterns are.
    Projection,
}

/// An evolved PI Reasoning Control (ch. 7.2: "The evolutionary process would be fired when a
/// risky situation is detected by some innate mechanism. The population of individuals
/// corresponds to possible adjustments on the two specific parameters of PI neurons ...
/// acceptance parameter ... and the dispersion parameter ... each individual chromosome is
/// composed of a set of pairs of parameters, each pair being associated with a column of
/// neurons in PI neural network. The first generation is randomly created. The best
/// individuals (selected for reproduction) are those that cause the strongest adjustments on
/// the direction of the robot").
///
/// The risky situation is the reasoning control's own (ψ(n) > ψ̄, eq. 22 of ch. 5). There the
/// individual in force sets each column's Θ_k and draws its ϕ_k towards its gene, in place of
/// Θ̃ and ϕ̃; elsewhere eqs. (22) and (25) of ch. 5 bring every column back to Θ̂ and ϕ̂. Each
/// risky situation evaluates the next individual for `evaluation_iterations` iterations; its
/// fitness is the mean |Δ direction| of eq. (7) over them. When every individual has a fitness
/// the generation ends: the `elite` best are kept, the rest are children of two tournament
/// winners by uniform crossover of column pairs, then mutated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvolvedControlParams {
    /// Whether the evolved control is on (off by default: not in the thesis's controllers).
    pub enabled: bool,
    /// Individuals per generation.
    pub population: usize,
    /// Iterations over which an individual's fitness is measured.
    pub evaluation_iterations: u32,
    /// What measures "the strongest adjustments on the direction".
    pub fitness: Fitness,
    /// Individuals per tournament.
    pub tournament: usize,
    /// Best individuals copied unchanged into the next generation.
    pub elite: usize,
    /// Probability that a gene is mutated.
    pub mutation_rate: f64,
    /// Standard deviation of a mutation, as a fraction of the gene's range.
    pub mutation_scale: f64,
    /// Θ_k genes lie in this range.
    pub acceptance_range: [f64; 2],
    /// ϕ_k genes lie in this range (ϕ must be positive).
    pub dispersion_range: [f64; 2],
}

impl Default for EvolvedControlParams {
    fn default() -> Self {
        Self {
            enabled: false,
            population: 20,
            evaluation_iterations: 30,
            fitness: Fitness::MeanTurn,
            tournament: 2,
            elite: 1,
            mutation_rate: 0.1,
            mutation_scale: 0.1,
            acceptance_range: [0.05, 0.63],
            dispersion_range: [0.007, 0.4],
        }
    }
}

/// How an individual's direction adjustments are scored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fitness {
    /// The mean of |eq. (7)'s direction| over the evaluation.
    MeanTurn,
    /// The largest |eq. (7)'s direction| during the evaluation.
    LargestTurn,
}

impl ExtensionParams {
    /// The problems [`crate::ConarParams::validate`] reports for the extensions.
    pub(crate) fn problems(&self, reasoning_control: bool, monotony: bool) -> Vec<String> {
        let mut problems = Vec::new();
        let mut need = |ok: bool, what: &str| {
            if !ok {
                problems.push(what.to_string());
            }
        };
        let m = &self.monotony_memory;
        if m.enabled {
            need(
                monotony,
                "extensions.monotony_memory needs monotony.enabled (it replaces the timer's detection, not the punishment)",
            );
            need(
                m.period > 0,
                "extensions.monotony_memory.period must be at least 1",
            );
            need(
                m.distance_units + m.colour_units > 0,
                "extensions.monotony_memory needs distance_units or colour_units",
            );
            need(
                m.capacity > 0,
                "extensions.monotony_memory.capacity must be at least 1",
            );
            need(
                (0.0..=1.0).contains(&m.match_overlap),
                "extensions.monotony_memory.match_overlap must lie in [0, 1]",
            );
            need(
                m.revisits_for_cycle > 0,
                "extensions.monotony_memory.revisits_for_cycle must be at least 1",
            );
        }
        let e = &self.evolved_control;
        if e.enabled {
            need(
                reasoning_control,
                "extensions.evolved_control needs reasoning_control.enabled (it evolves that control's risky branch)",
            );
            need(
                e.population >= 2,
                "extensions.evolved_control.population must be at least 2",
            );
            need(
                e.evaluation_iterations > 0,
                "extensions.evolved_control.evaluation_iterations must be at least 1",
            );
            need(
                e.tournament >= 1 && e.tournament <= e.population,
                "extensions.evolved_control.tournament must be between 1 and population",
            );
            need(
                e.elite < e.population,
                "extensions.evolved_control.elite must be below population",
            );
            need(
                (0.0..=1.0).contains(&e.mutation_rate),
                "extensions.evolved_control.mutation_rate must lie in [0, 1]",
            );
            need(
                e.mutation_scale >= 0.0,
                "extensions.evolved_control.mutation_scale must not be negative",
            );
            need(
                e.acceptance_range[0] <= e.acceptance_range[1],
                "extensions.evolved_control.acceptance_range must be [low, high] with low <= high",
            );
            need(
                e.dispersion_range[0] > 0.0 && e.dispersion_range[0] <= e.dispersion_range[1],
                "extensions.evolved_control.dispersion_range must be [low, high] with 0 < low <= high",
            );
        }
        problems
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each check of the extensions refuses its value just outside the allowed ones, by its
    /// own message, and allows the value at the bound: the memory and the evolved control on
    /// (population 6), each change made alone. Counts of 0 where at least 1 is needed, an
    /// elite of the whole population (6 of 6; 5 is allowed), rates and overlaps outside [0, 1].
    #[test]
    fn each_check_of_the_extensions_sits_at_its_bound() {
        type Change = crate::params::Change<ExtensionParams>;
        let base = {
            let mut x = ExtensionParams::default();
            x.monotony_memory.enabled = true;
            x.evolved_control.enabled = true;
            x.evolved_control.population = 6;
            x
        };
        assert!(base.problems(true, false)[0].contains("needs monotony.enabled"));
        assert!(base.problems(false, true)[0].contains("needs reasoning_control.enabled"));
        let refused: [(Change, &str); 15] = [
            (
                |x| x.monotony_memory.period = 0,
                "period must be at least 1",
            ),
            (
                |x| x.monotony_memory.revisits_for_cycle = 0,
                "revisits_for_cycle must be at least 1",
            ),
            (
                |x| x.evolved_control.elite = 6,
                "elite must be below population",
            ),
            (
                |x| x.monotony_memory.capacity = 0,
                "capacity must be at least 1",
            ),
            (
                |x| x.monotony_memory.match_overlap = -0.01,
                "match_overlap must lie in [0, 1]",
            ),
            (
                |x| x.monotony_memory.match_overlap = 1.01,
                "match_overlap must lie in [0, 1]",
            ),
            (
                |x| x.evolved_control.population = 1,
                "population must be at least 2",
            ),
            (
                |x| x.evolved_control.evaluation_iterations = 0,
                "evaluation_iterations must be",
            ),
            (
                |x| x.evolved_control.tournament = 0,
                "tournament must be between",
            ),
            (
                |x| x.evolved_control.tournament = 7,
                "tournament must be between",
            ),
            (
                |x| x.evolved_control.mutation_rate = 1.01,
                "mutation_rate must lie in [0, 1]",
            ),
            (
                |x| x.evolved_control.mutation_scale = -0.01,
                "mutation_scale must not be",
            ),
            (
                |x| x.evolved_control.acceptance_range = [0.6, 0.5],
                "acceptance_range must be",
            ),
            (
                |x| x.evolved_control.dispersion_range = [0.0, 0.4],
                "dispersion_range must be",
            ),
            (
                |x| x.evolved_control.dispersion_range = [0.5, 0.4],
                "dispersion_range must be",
            ),
        ];
        let allowed: [Change; 13] = [
            |x| x.monotony_memory.period = 1,
            |x| x.monotony_memory.revisits_for_cycle = 1,
            |x| x.evolved_control.elite = 5,
            |x| x.monotony_memory.capacity = 1,
            |x| x.monotony_memory.match_overlap = 0.0,
            |x| x.monotony_memory.match_overlap = 1.0,
            |x| x.evolved_control.population = 2,
            |x| x.evolved_control.tournament = 1,
            |x| x.evolved_control.tournament = 6,
            |x| x.evolved_control.mutation_rate = 1.0,
            |x| x.evolved_control.mutation_scale = 0.0,
            |x| x.evolved_control.acceptance_range = [0.5, 0.5],
            |x| x.evolved_control.dispersion_range = [0.4, 0.4],
        ];
        let problems = |x: &ExtensionParams| x.problems(true, true);
        crate::params::assert_checks_at_their_bounds(&base, problems, &refused, &allowed);
    }
}
