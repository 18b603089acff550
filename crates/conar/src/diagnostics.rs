//! Running measurements of the controller's mechanisms, so that a run that fails explains
//! itself: how often AR and RR fire and on what, how PI and CI learn, what the PI Reasoning
//! Control reads, and how the actuator's weights saturate over time.
//!
//! Everything is counted from the controller's own state: it never sees the world. What needs
//! the world (how far the object a firing column sees really is) is joined by the simulation
//! loop from [`crate::Conar::repulsion`], [`crate::Conar::attraction`] and the wiring.
//!
//! Every buffer is allocated at construction (sized by the number of columns), so recording
//! allocates nothing. New fields read as empty from state files written before them.

use crate::actuator::ActuatorNetwork;
use serde::{Deserialize, Serialize};

/// Running counts; saved with the controller's state (`controller.json`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Iterations the controller has stepped.
    pub iterations: u64,
    /// Repulsive contacts a contact sensor detected.
    pub repulsive_contacts: u64,
    /// Attractive contacts a contact sensor detected.
    pub attractive_contacts: u64,
    /// Contacts behind the robot, which no contact sensor detects (either kind).
    pub rear_contacts: u64,
    /// Contact iterations that fired the reflex alone: the continuation of a run of contacts
    /// under `contact.learning = "first_iteration"`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub contacts_without_learning: u64,
    /// Monotonies detected (ch. 4.2), by the timer λ or by the declarative memory.
    pub monotonies: u64,
    /// Iterations in which at least one RR neuron output more than κ.
    pub rr_active_iterations: u64,
    /// Iterations in which at least one AR neuron output more than κ.
    pub ar_active_iterations: u64,
    /// How often each branch of the reasoning control ran: [ψ > ψ̄, v > v̄, otherwise].
    pub control_branches: [u64; 3],
    /// RR's firings (outputs above κ in an iteration's reasoning).
    #[serde(default)]
    pub repulsion_firings: Firings,
    /// AR's firings.
    #[serde(default)]
    pub attraction_firings: Firings,
    /// What the contacts with a sensor found in the network.
    #[serde(default)]
    pub contacts: ContactCounts,
    /// How PI's learning events went.
    #[serde(default)]
    pub proximity_learning: LearningCounts,
    /// How CI's learning events went (state files that spell it `color_learning` still load).
    #[serde(default, alias = "color_learning")]
    pub colour_learning: LearningCounts,
    /// ψ(n), v(n) and the PI winners' outputs, every reasoning-control period.
    #[serde(default)]
    pub pi_activity: PiActivity,
    /// The actuator's weights over time.
    #[serde(default)]
    pub actuator_saturation: SaturationSeries,
    /// The extensions' events, when one is on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extensions: Option<ExtensionCounts>,
}

/// What the extensions (docs/model.md, "Extensions") did.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExtensionCounts {
    /// Mirrored learning events fired by symmetric learning.
    pub symmetric_events: u64,
    /// Contacts at the frontal sensor, its own mirror image, which fire no mirrored event.
    pub frontal_contacts_not_mirrored: u64,
    /// Looks of the declarative memory at a frame.
    pub memory_looks: u64,
    /// Looks that stored the frame as a new pattern.
    pub memory_stored: u64,
    /// Looks that recognised a stored pattern.
    pub memory_recognitions: u64,
    /// Recognitions that were revisits (arriving at a pattern stored at least `min_age` before).
    pub memory_revisits: u64,
    /// Recognitions where the recall settled on a pattern other than the one the frame overlaps
    /// most.
    pub memory_recall_moved: u64,
    /// Monotonies the declarative memory detected.
    pub monotonies_by_memory: u64,
    /// Monotonies the timer λ detected.
    pub monotonies_by_timer: u64,
    /// Individuals of the evolved control evaluated.
    pub evaluations: u64,
    /// Generations of the evolved control completed.
    pub generations: u64,
}

/// Firings of one association repertoire (AR or RR).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Firings {
    /// Neuron-iterations with an output above κ.
    pub firings: u64,
    /// Of those, the firings whose PI winner was not proud (or the column had none): the
    /// neuron fired on its colour weight with at most u(0)·f from PI.
    pub colour_only: u64,
    /// Firings per column.
    pub per_column: Vec<u64>,
}

impl Firings {
    fn sized(columns: usize) -> Self {
        Self {
            per_column: vec![0; columns],
            ..Self::default()
        }
    }

    /// Counts the neurons of `outputs` above `kappa`; `proud_winner[k]` says whether column k's
    /// PI winner is proud.
    pub(crate) fn record(&mut self, outputs: &[f64], kappa: f64, proud_winner: &[bool]) {
        if self.per_column.len() != outputs.len() {
            self.per_column.resize(outputs.len(), 0);
        }
        for ((&y, &proud), count) in outputs.iter().zip(proud_winner).zip(&mut self.per_column) {
            let fired = y > kappa;
            self.firings += u64::from(fired);
            self.colour_only += u64::from(fired & !proud);
            *count += u64::from(fired);
        }
    }
}

/// What a contact with a sensor found in the network in the iteration's reasoning, before it
/// taught anything.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactCounts {
    /// Repulsive contacts whose column's RR neuron was firing: the obstacle was recognised.
    pub repulsive_with_rr_firing: u64,
    /// Repulsive contacts whose learned direction (eq. 7) already turned away from the contact
    /// side by more than a degree.
    pub repulsive_with_turn_away: u64,
    /// Repulsive contacts whose column's RR neuron was firing while the learned direction
    /// turned by at most a degree either way: recognised, and no adjustment (what ch. 7.2
    /// expects of a corner once both sides have learned alike).
    #[serde(default)]
    pub repulsive_recognised_without_turn: u64,
    /// Repulsive contacts while RR neurons fired in columns on both halves of the network
    /// (the left half and the right half of the columns): opposite turns asked at once, which
    /// eq. (7)'s weighted mean cancels (ch. 7.2's objection to symmetric learning).
    #[serde(default)]
    pub repulsive_with_rr_firing_both_sides: u64,
    /// Attractive contacts whose column's AR neuron was firing.
    pub attractive_with_ar_firing: u64,
    /// Attractive contacts whose learned direction already turned towards the contact side by
    /// more than a degree.
    pub attractive_with_turn_towards: u64,
}

/// The outcomes of a competitive repertoire's learning events (PI's eqs. 18-20, CI's 11-12).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LearningCounts {
    /// A neuron that had learned before moved towards the pattern (PI: a proud neuron within
    /// O; CI: a neuron whose acceptance had shrunk).
    pub refinements: u64,
    /// A neuron learned for the first time (PI: it became proud; CI: its acceptance was m(0)).
    pub recruitments: u64,
    /// PI only: every neuron of the column was proud and none within O, so the nearest proud
    /// neuron was refined (eq. 18's fallback).
    pub full_column: u64,
    /// The repertoire did not learn (CI: eq. 11's set was empty; PI: an attractive contact in
    /// chapter 4, or a chapter 3 neighbourhood event counts as a refinement).
    pub none: u64,
}

/// How one learning event of PI or CI went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LearningOutcome {
    /// A neuron that had learned before moved towards the pattern.
    Refined,
    /// A neuron learned for the first time (PI: it became proud).
    Recruited,
    /// PI only: every neuron was proud and none within O, so the nearest was refined.
    FullColumn,
}

impl LearningCounts {
    pub(crate) fn record(&mut self, outcome: Option<LearningOutcome>) {
        match outcome {
            Some(LearningOutcome::Refined) => self.refinements += 1,
            Some(LearningOutcome::Recruited) => self.recruitments += 1,
            Some(LearningOutcome::FullColumn) => self.full_column += 1,
            None => self.none += 1,
        }
    }
}

/// ψ(n) and v(n) as Eqs. (23)-(24, ch. 5) count them, and the PI winners' outputs, sampled
/// every `reasoning_control.period` iterations whether or not the control is enabled (without
/// it they are what the control would read).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PiActivity {
    /// `psi[c]`: samples with ψ = c, c = 0..=q.
    pub psi: Vec<u64>,
    /// `v[c]`: samples with v = c.
    pub v: Vec<u64>,
    /// Winner outputs (one per column per sample) in bins of [`PiActivity::OUTPUT_BIN`]; the
    /// last bin holds everything from its lower edge up.
    pub outputs: Vec<u64>,
}

impl PiActivity {
    /// Width of a bin of `outputs`.
    pub const OUTPUT_BIN: f64 = 0.02;
    /// Bins of `outputs`: up to 0.6, eq. (20)'s target, and one above.
    pub const OUTPUT_BINS: usize = 31;

    fn sized(columns: usize) -> Self {
        Self {
            psi: vec![0; columns + 1],
            v: vec![0; columns + 1],
            outputs: vec![0; Self::OUTPUT_BINS],
        }
    }

    pub(crate) fn record(&mut self, outputs: &[f64], psi: usize, v: usize) {
        let columns = outputs.len();
        if self.psi.len() != columns + 1 || self.outputs.len() != Self::OUTPUT_BINS {
            *self = Self::sized(columns);
        }
        self.psi[psi.min(columns)] += 1;
        self.v[v.min(columns)] += 1;
        for &y in outputs {
            let bin = (y / Self::OUTPUT_BIN).max(0.0) as usize;
            self.outputs[bin.min(Self::OUTPUT_BINS - 1)] += 1;
        }
    }
}

/// One sample of the actuator's weights.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SaturationSample {
    /// The iteration after which the weights were sampled.
    pub iteration: u64,
    /// Mean of every w_ji of the first layer.
    pub mean_weight: f64,
    /// Share of the w_ji above [`SaturationSeries::SATURATED`].
    pub saturated_share: f64,
}

/// The actuator's weights sampled every `interval` iterations. When `capacity` samples are
/// held, every second one is dropped and the interval doubles, so a run of any length keeps
/// between half and all of `capacity` samples, evenly spaced, with no allocation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SaturationSeries {
    /// Iterations between samples; doubles each time the series is thinned.
    pub interval: u64,
    /// The samples held, oldest first.
    pub samples: Vec<SaturationSample>,
}

impl SaturationSeries {
    /// A weight above this counts as saturated.
    pub const SATURATED: f64 = 0.9;
    /// The first sampling interval, iterations.
    pub const FIRST_INTERVAL: u64 = 1000;
    /// Samples kept at most.
    pub const CAPACITY: usize = 256;

    fn new() -> Self {
        Self {
            interval: Self::FIRST_INTERVAL,
            samples: Vec::with_capacity(Self::CAPACITY),
        }
    }

    /// Samples the weights at iteration `steps` when it is a multiple of the interval.
    pub(crate) fn record_if_due(&mut self, steps: u64, actuator: &ActuatorNetwork) {
        if self.interval == 0 {
            *self = Self::new();
        }
        if !steps.is_multiple_of(self.interval) {
            return;
        }
        if self.samples.len() >= Self::CAPACITY {
            let mut index = 0;
            self.samples.retain(|_| {
                index += 1;
                index % 2 == 0
            });
            self.interval *= 2;
            if !steps.is_multiple_of(self.interval) {
                return;
            }
        }
        let (mean_weight, saturated_share) = actuator.weight_summary(Self::SATURATED);
        self.samples.push(SaturationSample {
            iteration: steps,
            mean_weight,
            saturated_share,
        });
    }
}

impl Diagnostics {
    /// Empty counts with every buffer sized for `columns` columns.
    pub(crate) fn new(columns: usize) -> Self {
        Self {
            repulsion_firings: Firings::sized(columns),
            attraction_firings: Firings::sized(columns),
            pi_activity: PiActivity::sized(columns),
            actuator_saturation: SaturationSeries::new(),
            ..Self::default()
        }
    }

    /// The share of firings that were colour only, `None` before any firing.
    pub fn colour_only_share(firings: &Firings) -> Option<f64> {
        (firings.firings > 0).then(|| firings.colour_only as f64 / firings.firings as f64)
    }
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ActuatorParams;
    use rand::SeedableRng;

    #[test]
    fn firings_count_neurons_above_kappa_and_colour_only_ones() {
        let mut f = Firings::sized(4);
        f.record(&[0.0, 0.5, 0.001, 1.0], 0.001, &[true, false, false, true]);
        assert_eq!(f.firings, 2);
        assert_eq!(f.colour_only, 1);
        assert_eq!(f.per_column, vec![0, 1, 0, 1]);
        assert_eq!(Diagnostics::colour_only_share(&f), Some(0.5));
        // Counts start from nothing and size themselves to the outputs: three neurons above κ,
        // two of them without a proud PI winner.
        let mut g = Firings::default();
        g.record(&[0.5, 0.5, 0.5], 0.001, &[false, false, true]);
        assert_eq!((g.firings, g.colour_only), (3, 2));
        assert_eq!(g.per_column, vec![1, 1, 1]);
        // Before any firing there is no share (not 0/0).
        assert_eq!(Diagnostics::colour_only_share(&Firings::default()), None);
    }

    /// The count of contacts without learning is saved when there are some, and left out of
    /// the state when there are none (a controller without that reading saves what it saved
    /// before the count existed); either way it loads back as it was.
    #[test]
    fn contacts_without_learning_are_saved_only_when_there_are_some() {
        let mut d = Diagnostics::default();
        let saved = serde_json::to_value(&d).unwrap();
        assert!(saved.get("contacts_without_learning").is_none());
        assert_eq!(serde_json::from_value::<Diagnostics>(saved).unwrap(), d);
        d.contacts_without_learning = 3;
        let saved = serde_json::to_value(&d).unwrap();
        assert_eq!(saved["contacts_without_learning"], 3);
        assert_eq!(serde_json::from_value::<Diagnostics>(saved).unwrap(), d);
    }

    /// Each learning event adds one to its outcome's count: 1 refinement, 2 recruitments, 3
    /// full-column fallbacks and 1 event that learned nothing give (1, 2, 3, 1).
    #[test]
    fn learning_counts_add_one_per_outcome() {
        use LearningOutcome::{FullColumn, Recruited, Refined};
        let mut c = LearningCounts::default();
        for outcome in [
            Some(FullColumn),
            Some(Recruited),
            Some(Refined),
            Some(FullColumn),
            None,
            Some(Recruited),
            Some(FullColumn),
        ] {
            c.record(outcome);
        }
        assert_eq!(
            (c.refinements, c.recruitments, c.full_column, c.none),
            (1, 2, 3, 1)
        );
    }

    #[test]
    fn pi_activity_bins_outputs_and_counts() {
        let mut a = PiActivity::sized(3);
        a.record(&[0.0, 0.019, 0.7], 1, 2);
        assert_eq!(a.psi, vec![0, 1, 0, 0]);
        assert_eq!(a.v, vec![0, 0, 1, 0]);
        assert_eq!(a.outputs[0], 2);
        assert_eq!(a.outputs[PiActivity::OUTPUT_BINS - 1], 1);
        // Four columns where there were three: the counts start again in the new shape (the
        // output bins, whose number does not change, start again too).
        a.record(&[0.0; 4], 4, 3);
        assert_eq!(a.psi, vec![0, 0, 0, 0, 1]);
        assert_eq!(a.v, vec![0, 0, 0, 1, 0]);
        assert_eq!(a.outputs[0], 4);
        assert_eq!(a.outputs.iter().sum::<u64>(), 4);
    }

    #[test]
    fn saturation_series_decimates_and_keeps_even_spacing() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let actuator = ActuatorNetwork::new(4, &ActuatorParams::default(), &mut rng);
        let mut s = SaturationSeries::new();
        let capacity = s.samples.capacity();
        let last = 1000 * (SaturationSeries::CAPACITY as u64 * 3);
        for step in 1..=last {
            s.record_if_due(step, &actuator);
        }
        assert!(s.samples.len() <= SaturationSeries::CAPACITY);
        assert!(s.samples.len() >= SaturationSeries::CAPACITY / 2);
        assert_eq!(s.samples.capacity(), capacity, "no reallocation");
        assert_eq!(s.interval, 4000);
        let gaps: Vec<u64> = s
            .samples
            .windows(2)
            .map(|w| w[1].iteration - w[0].iteration)
            .collect();
        assert!(gaps.iter().all(|&g| g == s.interval), "{gaps:?}");
        assert_eq!(s.samples.last().unwrap().iteration, last);
        assert!(s.samples[0].mean_weight < 0.07);
    }
}
