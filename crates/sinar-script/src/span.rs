//! What the metrics count over: the iterations of each phase and the counting's own knobs (a
//! script's `[metrics]` table).

use serde::{Deserialize, Serialize};

/// The iterations `first..=last` of the run that make up one phase.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PhaseSpan {
    /// The phase's name.
    pub name: String,
    /// The phase's first iteration, counted run-wide from 1.
    pub first: u64,
    /// The phase's last iteration (inclusive).
    pub last: u64,
}

impl PhaseSpan {
    /// Consecutive spans for phases of the given lengths, the first starting at iteration 1.
    pub fn sequence<'a>(phases: impl IntoIterator<Item = (&'a str, u64)>) -> Vec<PhaseSpan> {
        let mut next = 1;
        phases
            .into_iter()
            .map(|(name, iterations)| {
                let span = PhaseSpan {
                    name: name.to_string(),
                    first: next,
                    last: next + iterations.max(1) - 1,
                };
                next = span.last + 1;
                span
            })
            .collect()
    }

    /// Number of iterations in the phase.
    pub fn len(&self) -> u64 {
        self.last + 1 - self.first
    }

    /// Always false: a phase has at least one iteration.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether the run-wide `iteration` belongs to the phase.
    pub fn contains(&self, iteration: u64) -> bool {
        (self.first..=self.last).contains(&iteration)
    }

    /// First iteration of the final `fraction` of the phase: its last round(fraction·len)
    /// iterations (150,000 × 0.2 = the last 30,000).
    pub fn tail_start(&self, fraction: f64) -> u64 {
        let tail = (fraction.clamp(0.0, 1.0) * self.len() as f64).round() as u64;
        self.last + 1 - tail
    }
}

/// The knobs of counting, which the thesis does not give; a script's `[metrics]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MetricConfig {
    /// Contacts less than this many iterations apart belong to one collision episode (4).
    pub episode_gap: u64,
    /// Share of the phase, at its end, inspected for stabilisation (0.2).
    pub tail_fraction: f64,
}

impl Default for MetricConfig {
    fn default() -> Self {
        Self {
            episode_gap: 4,
            tail_fraction: 0.2,
        }
    }
}
