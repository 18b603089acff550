//! The thesis's central claims, each stated as a threshold on our runs, and whether the runs
//! of an experiment bear it out: [`verdicts`] over [`Reproduced`] experiments, computed, never
//! typed. `sinar reproduce` gives them for the bundled rooms and for every drawn room.

use crate::runner::ExperimentOutcome;
use crate::stats::mann_whitney;
use crate::summary::{MetricSummary, PhaseSummary};
use sinar_script::Metric;
use sinar_script::script::Script;

/// One experiment's outcome in the report.
pub struct Reproduced {
    /// The experiment's name; [`PRINTED`] appended for its run under the printed readings.
    pub name: String,
    /// The script as run (scaled, moved to another room, under other readings).
    pub script: Script,
    /// What running it produced.
    pub outcome: ExperimentOutcome,
}

/// The experiment `name`, or its studied reading when `done` holds that instead.
fn find<'a>(done: &[&'a Reproduced], name: &str) -> Option<&'a Reproduced> {
    done.iter()
        .find(|r| r.name == name || r.name.strip_suffix(PRINTED) == Some(name))
        .copied()
}

/// The suffix of the experiments run again under the printed readings, whose verdicts the
/// report also gives.
pub const PRINTED: &str = "-printed";

/// The experiments with each replaced by its `suffix` reading where `readings` has one.
pub fn under_reading<'a>(
    done: &'a [Reproduced],
    readings: &'a [Reproduced],
    suffix: &str,
) -> Vec<&'a Reproduced> {
    done.iter()
        .map(|r| {
            readings
                .iter()
                .find(|x| x.name == format!("{}{suffix}", r.name))
                .unwrap_or(r)
        })
        .collect()
}

pub(crate) fn main_phase(r: &Reproduced) -> Option<&PhaseSummary> {
    r.outcome.summary.main_phase()
}

/// `metric`'s figures over the runs of `r`'s reference phase.
pub(crate) fn metric(r: &Reproduced, metric: Metric) -> Option<&MetricSummary> {
    main_phase(r)?.metric(metric)
}

pub(crate) fn mean(r: &Reproduced, of: Metric) -> Option<f64> {
    metric(r, of)?.describe.mean
}

pub(crate) fn values(r: &Reproduced, of: Metric) -> Vec<f64> {
    metric(r, of).map(|m| m.values.clone()).unwrap_or_default()
}

fn total(r: &Reproduced, of: Metric) -> Option<f64> {
    metric(r, of).map(|m| m.values.iter().sum())
}

/// A claim of the thesis, as a threshold on our runs, and whether the runs bear it out.
pub struct Verdict {
    /// The claim, with the threshold it is checked against.
    pub claim: String,
    /// Whether the runs bear it out; `None` when an experiment it needs was not run.
    pub holds: Option<bool>,
    /// The figures the verdict rests on, for the report.
    pub evidence: String,
}

/// The thesis's central claims, checked on the outcomes (None when an experiment was not run).
pub fn verdicts(done: &[&Reproduced]) -> Vec<Verdict> {
    let mut out = Vec::new();
    let corridor = find(done, "ch3.7-corridor");
    let punished = find(done, "table-4.1");
    out.push(match (corridor, punished) {
        (Some(c), Some(p)) => {
            let both = values(c, Metric::Captures).iter().filter(|&&v| v >= 2.0).count();
            let runs = values(c, Metric::Captures).len();
            let phase = main_phase(p).expect("a phase");
            let good = good_runs(p);
            let share = good as f64 / phase.runs.max(1) as f64;
            let original_share = both as f64 / runs.max(1) as f64;
            Verdict {
                claim: "Punishment frees the robot from endless cycles: the original controller's corridor runs mostly end trapped, while with punishment at least 70% of runs end with captures continuing and collisions stabilised.".into(),
                holds: Some(original_share <= 0.5 && share >= 0.7),
                evidence: format!(
                    "original: {both} of {runs} runs captured both targets (thesis: 1 of 38); punishment: {good} of {} runs ({:.0}%) ended with collisions stabilised and captures continuing",
                    phase.runs,
                    share * 100.0
                ),
            }
        }
        _ => missing("Punishment frees the robot from endless cycles"),
    });
    out.push(match (find(done, "table-5.1"), find(done, "table-5.2")) {
        (Some(without), Some(with)) => {
            let (c0, c1) = (mean(without, Metric::Collisions).unwrap_or(0.0), mean(with, Metric::Collisions).unwrap_or(0.0));
            let (a0, a1) = (
                mean(without, Metric::AttractiveContacts).unwrap_or(0.0),
                mean(with, Metric::AttractiveContacts).unwrap_or(0.0),
            );
            let test = mann_whitney(&values(without, Metric::Collisions), &values(with, Metric::Collisions));
            let p = test.as_ref().map_or(1.0, |t| t.p_value);
            let ratio = if c1 > 0.0 { c0 / c1 } else { f64::INFINITY };
            Verdict {
                claim: "PI Reasoning Control cuts collisions in the diverse environment at least threefold (thesis: 445 → 72) without fewer attractive contacts, significant by Mann-Whitney at p < 0.01.".into(),
                holds: Some(ratio >= 3.0 && a1 >= a0 && p < 0.01),
                evidence: format!(
                    "collisions {c0:.1} → {c1:.1} ({ratio:.2}×, Mann-Whitney p = {p:.3}); attractive contacts {a0:.1} → {a1:.1}"
                ),
            }
        }
        _ => missing("PI Reasoning Control cuts collisions threefold"),
    });
    out.push(match (find(done, "table-6.3"), find(done, "table-6.4")) {
        (Some(full), Some(original)) => {
            let (cf, co) = (mean(full, Metric::Collisions).unwrap_or(0.0), mean(original, Metric::Collisions).unwrap_or(0.0));
            let (kf, ko) = (mean(full, Metric::Captures).unwrap_or(0.0), mean(original, Metric::Captures).unwrap_or(0.0));
            Verdict {
                claim: "In the maze, the full controller has fewer collisions and more captures than the original one (thesis: 70 vs 1222 collisions, 13.4 vs 3.8 captures).".into(),
                holds: Some(cf < co && kf > ko),
                evidence: format!("collisions {cf:.1} (full) vs {co:.1} (original); captures {kf:.1} vs {ko:.1}"),
            }
        }
        _ => missing("In the maze, the full controller beats the original"),
    });
    out.push(match (find(done, "table-6.6"), find(done, "table-6.7")) {
        (Some(two), Some(four)) => {
            let (k2, k4) = (total(two, Metric::Captures).unwrap_or(0.0), total(four, Metric::Captures).unwrap_or(0.0));
            let ratio = if k2 > 0.0 { k4 / k2 } else { f64::INFINITY };
            Verdict {
                claim: "Four robots capture at least 1.8 times as many targets in total as two (thesis: about 2.2).".into(),
                holds: Some(ratio >= 1.8),
                evidence: format!("captures over both simulations: {k2:.0} with 2 robots, {k4:.0} with 4 ({ratio:.2}×)"),
            }
        }
        _ => missing("Four robots capture 1.8 times as many targets as two"),
    });
    out.push(match find(done, "table-6.1") {
        Some(simple) => {
            let c = mean(simple, Metric::Collisions).unwrap_or(f64::INFINITY);
            let phase = main_phase(simple).expect("a phase");
            let continued = phase.captures_continued.count;
            Verdict {
                claim: "The simple environment: mean collisions below 15 and targets captured all along.".into(),
                holds: Some(c < 15.0 && continued == phase.runs),
                evidence: format!(
                    "mean collisions {c:.1} (thesis 8.33); captures continued to the end in {continued} of {} runs",
                    phase.runs
                ),
            }
        }
        None => missing("The simple environment"),
    });
    out
}

/// Runs whose collisions stabilised and whose captures continued in the final part.
fn good_runs(r: &Reproduced) -> usize {
    let dir = &r.outcome.dir;
    let phase = &main_phase(r).expect("a phase").phase;
    crate::runner::finished_runs(dir)
        .iter()
        .filter(|run| {
            run.phases
                .iter()
                .find(|p| &p.phase == phase)
                .is_some_and(|p| p.collisions_stabilised && p.captures_continued)
        })
        .count()
}

fn missing(claim: &str) -> Verdict {
    Verdict {
        claim: claim.into(),
        holds: None,
        evidence: "not run".into(),
    }
}
