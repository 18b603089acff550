//! Run diagnostics of in-process CONAR controllers: what their firings looked at, and their own
//! counts over a phase, as one flat map of named figures per phase in the run's `summary.json`
//! (and so in a sweep's `results.csv`).
//!
//! The controller counts what it can see itself (`conar::Diagnostics`). What needs the world,
//! and must stay hidden from the controller, is joined here: for each AR or RR neuron that fires,
//! the true distance to the nearest object its column's sensors see, and, when AR fires, the
//! distance to the nearest target.

use conar::{Conar, Diagnostics};
use sinar_world::World;
use std::collections::BTreeMap;

/// Distances in bins of [`DistanceHistogram::BIN`] units up to [`DistanceHistogram::FAR`], then
/// one bin for farther and one for "nothing in range".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DistanceHistogram {
    counts: Vec<u64>,
}

impl DistanceHistogram {
    /// Width of a bin, world units.
    pub const BIN: f64 = 2.0;
    /// Distances from here on, world units, share the bin for farther ones.
    pub const FAR: f64 = 100.0;
    const BINS: usize = (Self::FAR / Self::BIN) as usize;

    fn add(&mut self, distance: f64) {
        if self.counts.is_empty() {
            self.counts = vec![0; Self::BINS + 2];
        }
        let bin = if distance.is_infinite() {
            Self::BINS + 1
        } else {
            ((distance.max(0.0) / Self::BIN) as usize).min(Self::BINS)
        };
        self.counts[bin] += 1;
    }

    /// Distances counted.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The median, as the middle of the bin that holds it (`FAR` for the last two bins).
    pub fn median(&self) -> Option<f64> {
        let total = self.total();
        if total == 0 {
            return None;
        }
        let mut seen = 0;
        for (bin, &count) in self.counts.iter().enumerate() {
            seen += count;
            if 2 * seen >= total {
                return Some(if bin >= Self::BINS {
                    Self::FAR
                } else {
                    (bin as f64 + 0.5) * Self::BIN
                });
            }
        }
        None
    }

    /// The share of the counts below `distance` (a multiple of [`Self::BIN`]).
    pub fn share_below(&self, distance: f64) -> Option<f64> {
        let total = self.total();
        let bins = ((distance / Self::BIN) as usize).min(Self::BINS);
        (total > 0).then(|| self.counts[..bins].iter().sum::<u64>() as f64 / total as f64)
    }
}

/// The world-side half of one robot's diagnostics over a phase.
#[derive(Clone, Debug, Default)]
pub struct FiringProbe {
    /// True distance from the robot's rim to the nearest object in a firing RR column's view.
    pub repulsion: DistanceHistogram,
    /// The same for AR.
    pub attraction: DistanceHistogram,
    /// Distance from the robot's rim to the nearest present target, once per iteration in which
    /// AR fires.
    pub attraction_target: DistanceHistogram,
    /// The true ranges of the frame the controller is answering (the world has moved on by the
    /// time the firings can be read).
    ranges: Vec<f64>,
}

impl FiringProbe {
    /// Before the session steps: keeps the true ranges of the frame robot `slot` is about to
    /// answer.
    pub fn before_step(&mut self, world: &World, slot: usize) {
        self.ranges.clear();
        self.ranges.extend_from_slice(world.true_ranges(slot));
    }

    /// After the session stepped: records what robot `slot`'s firings looked at. The outputs are
    /// the controller's at the end of its step (on a contact iteration, recomputed after the
    /// contact's learning); the target distance is the robot's, where it now stands.
    pub fn after_step(&mut self, world: &World, slot: usize, brain: &Conar) {
        let kappa = brain.params().repulsion_activity.kappa;
        let radius = world.robot_params().radius;
        let mut ar_fired = false;
        for (k, &y) in brain.repulsion().outputs().iter().enumerate() {
            if y > kappa {
                self.repulsion
                    .add(nearest_in_view(brain, &self.ranges, radius, k));
            }
        }
        for (k, &y) in brain.attraction().outputs().iter().enumerate() {
            if y > kappa {
                ar_fired = true;
                self.attraction
                    .add(nearest_in_view(brain, &self.ranges, radius, k));
            }
        }
        if ar_fired {
            self.attraction_target.add(world.nearest_target_gap(slot));
        }
    }
}

/// The gap between the robot's rim and the nearest object that PI column `k`'s winner (its
/// sensor group) sees, from the true ranges of the frame the controller answered.
pub fn nearest_in_view(brain: &Conar, ranges: &[f64], radius: f64, k: usize) -> f64 {
    let neuron = brain.proximity().winners()[k].unwrap_or(0);
    brain
        .pi_wiring()
        .neuron_group(k, neuron)
        .iter()
        .map(|&s| ranges.get(s).copied().unwrap_or(f64::INFINITY) - radius)
        .fold(f64::INFINITY, f64::min)
}

/// One controller's diagnostics over a phase: its counts at the phase's start and end, and the
/// probe of its firings.
pub struct PhaseRecord<'a> {
    /// The controller's counts when the phase started.
    pub start: &'a Diagnostics,
    /// The controller as the phase ended.
    pub end: &'a Conar,
    /// What its firings looked at over the phase.
    pub probe: &'a FiringProbe,
}

/// The phase's figures, pooled over its controllers (counts are summed before any ratio; states
/// at the phase's end are averaged). Names are documented in docs/experiments.md.
pub fn phase_diagnostics(records: &[PhaseRecord]) -> BTreeMap<String, f64> {
    let mut sum = Pooled::default();
    for r in records {
        sum.add(r);
    }
    sum.figures(records.len())
}

/// Counts summed over controllers.
#[derive(Default)]
struct Pooled {
    iterations: u64,
    rr_firings: u64,
    rr_colour_only: u64,
    ar_firings: u64,
    ar_colour_only: u64,
    rr_active: u64,
    ar_active: u64,
    repulsive: u64,
    repulsive_recognised: u64,
    repulsive_turning: u64,
    attractive: u64,
    attractive_recognised: u64,
    attractive_turning: u64,
    pi: [u64; 4],
    ci: [u64; 4],
    branches: [u64; 3],
    psi: Vec<u64>,
    v: Vec<u64>,
    psi_bar: f64,
    mean_weight: f64,
    saturated: f64,
    repulsion: DistanceHistogram,
    attraction: DistanceHistogram,
    attraction_target: DistanceHistogram,
}

fn add_histogram(into: &mut DistanceHistogram, from: &DistanceHistogram) {
    if into.counts.len() < from.counts.len() {
        into.counts.resize(from.counts.len(), 0);
    }
    for (a, b) in into.counts.iter_mut().zip(&from.counts) {
        *a += b;
    }
}

fn add_difference(into: &mut Vec<u64>, end: &[u64], start: &[u64]) {
    if into.len() < end.len() {
        into.resize(end.len(), 0);
    }
    for (i, e) in end.iter().enumerate() {
        into[i] += e - start.get(i).copied().unwrap_or(0);
    }
}

impl Pooled {
    fn add(&mut self, r: &PhaseRecord) {
        let (s, e) = (r.start, r.end.diagnostics());
        self.iterations += e.iterations - s.iterations;
        let firings = |f: &conar::diagnostics::Firings| (f.firings, f.colour_only);
        let (rf, rc) = firings(&e.repulsion_firings);
        let (rf0, rc0) = firings(&s.repulsion_firings);
        self.rr_firings += rf - rf0;
        self.rr_colour_only += rc - rc0;
        let (af, ac) = firings(&e.attraction_firings);
        let (af0, ac0) = firings(&s.attraction_firings);
        self.ar_firings += af - af0;
        self.ar_colour_only += ac - ac0;
        self.rr_active += e.rr_active_iterations - s.rr_active_iterations;
        self.ar_active += e.ar_active_iterations - s.ar_active_iterations;
        self.repulsive += e.repulsive_contacts - s.repulsive_contacts;
        self.attractive += e.attractive_contacts - s.attractive_contacts;
        let (ce, cs) = (&e.contacts, &s.contacts);
        self.repulsive_recognised += ce.repulsive_with_rr_firing - cs.repulsive_with_rr_firing;
        self.repulsive_turning += ce.repulsive_with_turn_away - cs.repulsive_with_turn_away;
        self.attractive_recognised += ce.attractive_with_ar_firing - cs.attractive_with_ar_firing;
        self.attractive_turning +=
            ce.attractive_with_turn_towards - cs.attractive_with_turn_towards;
        let outcomes = |l: &conar::diagnostics::LearningCounts| {
            [l.refinements, l.recruitments, l.full_column, l.none]
        };
        for (i, (a, b)) in outcomes(&e.proximity_learning)
            .iter()
            .zip(outcomes(&s.proximity_learning))
            .enumerate()
        {
            self.pi[i] += a - b;
        }
        for (i, (a, b)) in outcomes(&e.colour_learning)
            .iter()
            .zip(outcomes(&s.colour_learning))
            .enumerate()
        {
            self.ci[i] += a - b;
        }
        for i in 0..3 {
            self.branches[i] += e.control_branches[i] - s.control_branches[i];
        }
        add_difference(&mut self.psi, &e.pi_activity.psi, &s.pi_activity.psi);
        add_difference(&mut self.v, &e.pi_activity.v, &s.pi_activity.v);
        let params = r.end.params();
        self.psi_bar = params.reasoning_control.psi_bar_fraction * params.columns as f64;
        let (mean, saturated) = r
            .end
            .actuator()
            .weight_summary(conar::diagnostics::SaturationSeries::SATURATED);
        self.mean_weight += mean;
        self.saturated += saturated;
        add_histogram(&mut self.repulsion, &r.probe.repulsion);
        add_histogram(&mut self.attraction, &r.probe.attraction);
        add_histogram(&mut self.attraction_target, &r.probe.attraction_target);
    }

    fn figures(&self, controllers: usize) -> BTreeMap<String, f64> {
        let mut out = BTreeMap::new();
        let mut put = |name: &str, value: Option<f64>| {
            if let Some(v) = value.filter(|v| v.is_finite()) {
                out.insert(name.to_string(), v);
            }
        };
        let ratio = |a: u64, b: u64| (b > 0).then(|| a as f64 / b as f64);
        put(
            "rr_firings_per_iteration",
            ratio(self.rr_firings, self.iterations),
        );
        put(
            "rr_colour_only_share",
            ratio(self.rr_colour_only, self.rr_firings),
        );
        put("rr_active_share", ratio(self.rr_active, self.iterations));
        put(
            "ar_firings_per_iteration",
            ratio(self.ar_firings, self.iterations),
        );
        put(
            "ar_colour_only_share",
            ratio(self.ar_colour_only, self.ar_firings),
        );
        put("ar_active_share", ratio(self.ar_active, self.iterations));
        put(
            "repulsive_recognised_share",
            ratio(self.repulsive_recognised, self.repulsive),
        );
        put(
            "repulsive_turning_away_share",
            ratio(self.repulsive_turning, self.repulsive),
        );
        put(
            "attractive_recognised_share",
            ratio(self.attractive_recognised, self.attractive),
        );
        put(
            "attractive_turning_towards_share",
            ratio(self.attractive_turning, self.attractive),
        );
        let pi_events: u64 = self.pi[..3].iter().sum();
        put("pi_refinement_share", ratio(self.pi[0], pi_events));
        put("pi_recruitment_share", ratio(self.pi[1], pi_events));
        put("pi_full_column_share", ratio(self.pi[2], pi_events));
        let ci_events: u64 = self.ci.iter().sum();
        put("ci_recruitment_share", ratio(self.ci[1], ci_events));
        put("ci_unmatched_share", ratio(self.ci[3], ci_events));
        let control: u64 = self.branches.iter().sum();
        put(
            "control_many_active_share",
            ratio(self.branches[0], control),
        );
        put("control_few_active_share", ratio(self.branches[1], control));
        let samples: u64 = self.psi.iter().sum();
        let weighted = |h: &[u64]| h.iter().enumerate().map(|(c, n)| c as u64 * n).sum::<u64>();
        put("psi_mean", ratio(weighted(&self.psi), samples));
        put("v_mean", ratio(weighted(&self.v), samples));
        let above: u64 = self
            .psi
            .iter()
            .enumerate()
            .filter(|(c, _)| *c as f64 > self.psi_bar)
            .map(|(_, n)| n)
            .sum();
        put("psi_above_bar_share", ratio(above, samples));
        let n = controllers.max(1) as f64;
        put("actuator_mean_weight", Some(self.mean_weight / n));
        put("actuator_saturated_share", Some(self.saturated / n));
        put("rr_firing_distance_median", self.repulsion.median());
        put(
            "rr_firing_within_10_share",
            self.repulsion.share_below(10.0),
        );
        put("ar_firing_distance_median", self.attraction.median());
        put("ar_target_distance_median", self.attraction_target.median());
        put(
            "ar_target_within_10_share",
            self.attraction_target.share_below(10.0),
        );
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_median_and_shares() {
        let mut h = DistanceHistogram::default();
        for d in [0.5, 1.0, 3.0, 9.9, 60.0, f64::INFINITY] {
            h.add(d);
        }
        assert_eq!(h.total(), 6);
        // Sorted bins: [0, 2) twice, [2, 4), [8, 10), far, nothing: the third of six is in [2, 4).
        assert_eq!(h.median(), Some(3.0));
        assert_eq!(h.share_below(10.0), Some(4.0 / 6.0));
        assert_eq!(h.share_below(2.0), Some(2.0 / 6.0));
        assert_eq!(DistanceHistogram::default().median(), None);
    }
}
