//! Summaries: a run's counts per phase (`<run>/summary.json`), an experiment's statistics over
//! runs beside the thesis's figures (`summary.md`, `summary.csv`, `summary.json`), and the
//! comparison of two experiments (`sinar compare`).

use crate::metrics::{Counts, PhaseMetrics};
use crate::stats::{self, Describe, format_p};
use atomic_file::write_atomic;
use serde::{Deserialize, Serialize};
use sinar_script::Metric;
use sinar_script::script::{Reference, ReferenceFigure, Script};
use std::fmt::Write as _;
use std::path::Path;

/// A metric's value in one phase's counts.
pub fn metric_value(counts: &Counts, metric: Metric) -> f64 {
    (match metric {
        Metric::Collisions => counts.collisions,
        Metric::CollisionEpisodes => counts.collision_episodes,
        Metric::RearContacts => counts.rear_contacts,
        Metric::AttractiveContacts => counts.attractive_contacts,
        Metric::Captures => counts.captures,
        Metric::Monotonies => counts.monotonies,
    }) as f64
}

/// Every numeric figure of one run in one phase, by name, in a fixed order: the counts of
/// [`Counts`] (every [`Metric`], then the tail counts) and the stabilisation flags as 0 or 1.
/// Empty when the run has no such phase. The sweep's `results.csv` has one row per entry, so a
/// new per-run figure reaches it by being added here.
pub fn run_metric_values(run: &RunSummary, phase: &str) -> Vec<(String, f64)> {
    let Some(metrics) = run.phases.iter().find(|p| p.phase == phase) else {
        return Vec::new();
    };
    let counts = &metrics.total;
    let mut values: Vec<(String, f64)> = Metric::ALL
        .into_iter()
        .map(|m| (m.name().to_string(), metric_value(counts, m)))
        .collect();
    values.extend([
        ("tail_collisions".to_string(), counts.tail_collisions as f64),
        ("tail_captures".to_string(), counts.tail_captures as f64),
        (
            "collisions_stabilised".to_string(),
            f64::from(u8::from(metrics.collisions_stabilised)),
        ),
        (
            "captures_continued".to_string(),
            f64::from(u8::from(metrics.captures_continued)),
        ),
    ]);
    values.extend(
        metrics
            .diagnostics
            .iter()
            .map(|(name, &value)| (format!("diagnostic.{name}"), value)),
    );
    values
}

/// Why a summary file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SummaryError {
    /// The summary file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The summary file.
        path: String,
        /// The error of the read.
        #[source]
        source: std::io::Error,
    },
    /// The file is not JSON of a summary.
    #[error("{path}:{line}:{column}: {message}")]
    Json {
        /// The summary file.
        path: String,
        /// The line of the error, from 1.
        line: usize,
        /// The column of the error, from 1.
        column: usize,
        /// The JSON reader's message.
        message: String,
    },
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, SummaryError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SummaryError::Io {
        path: shown.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| SummaryError::Json {
        path: shown,
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })
}

fn to_pretty_json<T: Serialize>(value: &T) -> String {
    let mut text = serde_json::to_string_pretty(value).expect("summaries serialise");
    text.push('\n');
    text
}

/// `<run>/summary.json`: one run's counts, phase by phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The experiment's name.
    pub experiment: String,
    /// The run's directory name (`run-007`).
    pub run: String,
    /// The replicate's index, from 0.
    pub replicate: usize,
    /// The experiment seed; each stream's seed is `derive_seed(seed, replicate, stream)`.
    pub seed: u64,
    /// The counts of each phase, in the script's order.
    pub phases: Vec<PhaseMetrics>,
}

impl RunSummary {
    /// The summary as `summary.json` holds it: pretty JSON.
    pub fn to_json(&self) -> String {
        to_pretty_json(self)
    }

    /// Writes `summary.json` atomically.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        write_atomic(path, self.to_json().as_bytes())
    }

    /// Reads a run's `summary.json`.
    pub fn read(path: &Path) -> Result<Self, SummaryError> {
        read_json(path)
    }
}

/// How many of how many runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Share {
    /// Runs that satisfy the condition.
    pub count: usize,
    /// Runs checked.
    pub of: usize,
}

impl Share {
    /// `count / of`, in [0, 1]; `None` when no run was checked.
    pub fn fraction(&self) -> Option<f64> {
        (self.of > 0).then(|| self.count as f64 / self.of as f64)
    }
}

/// One metric over the runs of one phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricSummary {
    /// A [`Metric`]'s name, or a diagnostic's.
    pub metric: String,
    /// Per run, in replicate order (kept so `compare` can test them).
    pub values: Vec<f64>,
    /// Mean, sd, min, max and median of `values`.
    pub describe: Describe,
    /// The thesis's figure, on the reference phase only.
    pub reference: Option<ReferenceFigure>,
}

/// All metrics of one phase over runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseSummary {
    /// The phase's name.
    pub phase: String,
    /// The phase's first iteration, counted run-wide from 1.
    pub first_iteration: u64,
    /// The phase's last iteration (inclusive).
    pub last_iteration: u64,
    /// Runs that have the phase.
    pub runs: usize,
    /// Every [`Metric`] over the phase's runs, in table order.
    pub metrics: Vec<MetricSummary>,
    /// Runs with no collision in the phase's final part.
    pub stabilised: Share,
    /// Runs with a capture in the phase's final part.
    pub captures_continued: Share,
    /// The thesis's share of runs that stabilised, on the reference phase only.
    pub reference_stabilised_share: Option<f64>,
    /// The thesis's share of runs whose captures continued, on the reference phase only.
    pub reference_captures_continued_share: Option<f64>,
    /// Whether the thesis's figures describe this phase.
    pub is_reference_phase: bool,
    /// The controllers' run diagnostics over runs, by name (in-process CONAR runs only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub diagnostics: Vec<MetricSummary>,
}

impl PhaseSummary {
    /// The summary of `metric` over the phase's runs.
    pub fn metric(&self, metric: Metric) -> Option<&MetricSummary> {
        self.metrics.iter().find(|m| m.metric == metric.name())
    }
}

/// Each diagnostic that some run of the phase has, described over the runs that have it, in
/// name order.
fn diagnostics_over_runs(runs: &[&PhaseMetrics]) -> Vec<MetricSummary> {
    let names: std::collections::BTreeSet<&String> =
        runs.iter().flat_map(|m| m.diagnostics.keys()).collect();
    names
        .into_iter()
        .map(|name| {
            let values: Vec<f64> = runs
                .iter()
                .filter_map(|m| m.diagnostics.get(name).copied())
                .collect();
            MetricSummary {
                metric: name.clone(),
                describe: Describe::of(&values),
                values,
                reference: None,
            }
        })
        .collect()
}

/// An experiment's statistics over its runs (`summary.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperimentSummary {
    /// The experiment's name.
    pub experiment: String,
    /// The script's description.
    pub description: String,
    /// The controller's variant, by name.
    pub variant: String,
    /// The experiment seed.
    pub seed: u64,
    /// The runs' directory names, in replicate order.
    pub runs: Vec<String>,
    /// Each phase's statistics, in the script's order.
    pub phases: Vec<PhaseSummary>,
    /// The thesis's figures, if the script gives them.
    pub reference: Option<Reference>,
}

impl ExperimentSummary {
    /// Aggregates the runs of `script`. Runs are matched to phases by phase name; a run missing a
    /// phase (it cannot happen with runs of one script) simply does not count there.
    pub fn from_script(script: &Script, runs: &[RunSummary]) -> Self {
        let reference_phase = script.phases[script.reference_phase()].name.clone();
        Self::new(
            &script.name,
            &script.description,
            &script.variant.to_string(),
            script.seed,
            &script
                .phases
                .iter()
                .map(|p| p.name.clone())
                .collect::<Vec<_>>(),
            runs,
            script
                .reference
                .as_ref()
                .map(|r| (r, reference_phase.as_str())),
        )
    }

    /// Aggregates `runs` over the named phases; `reference` gives the thesis's figures and the
    /// phase they describe.
    pub fn new(
        experiment: &str,
        description: &str,
        variant: &str,
        seed: u64,
        phase_names: &[String],
        runs: &[RunSummary],
        reference: Option<(&Reference, &str)>,
    ) -> Self {
        let mut sorted: Vec<&RunSummary> = runs.iter().collect();
        sorted.sort_by_key(|r| r.replicate);
        let phases = phase_names
            .iter()
            .map(|name| {
                let metrics_per_run: Vec<&PhaseMetrics> = sorted
                    .iter()
                    .filter_map(|r| r.phases.iter().find(|p| &p.phase == name))
                    .collect();
                let reference_here = reference.filter(|(_, phase)| phase == name).map(|(r, _)| r);
                let (first, last) = metrics_per_run
                    .first()
                    .map_or((0, 0), |m| (m.first_iteration, m.last_iteration));
                let share = |pick: fn(&PhaseMetrics) -> bool| Share {
                    count: metrics_per_run.iter().filter(|m| pick(m)).count(),
                    of: metrics_per_run.len(),
                };
                PhaseSummary {
                    phase: name.clone(),
                    first_iteration: first,
                    last_iteration: last,
                    runs: metrics_per_run.len(),
                    metrics: Metric::ALL
                        .into_iter()
                        .map(|metric| {
                            let values: Vec<f64> = metrics_per_run
                                .iter()
                                .map(|m| metric_value(&m.total, metric))
                                .collect();
                            MetricSummary {
                                metric: metric.name().to_string(),
                                describe: Describe::of(&values),
                                values,
                                reference: reference_here.and_then(|r| r.figure(metric)).cloned(),
                            }
                        })
                        .collect(),
                    stabilised: share(|m| m.collisions_stabilised),
                    captures_continued: share(|m| m.captures_continued),
                    reference_stabilised_share: reference_here.and_then(|r| r.stabilised_share),
                    reference_captures_continued_share: reference_here
                        .and_then(|r| r.captures_continued_share),
                    is_reference_phase: reference_here.is_some(),
                    diagnostics: diagnostics_over_runs(&metrics_per_run),
                }
            })
            .collect();
        Self {
            experiment: experiment.to_string(),
            description: description.to_string(),
            variant: variant.to_string(),
            seed,
            runs: sorted.iter().map(|r| r.run.clone()).collect(),
            phases,
            reference: reference.map(|(r, _)| r.clone()),
        }
    }

    /// The phase the thesis's figures describe, else the last one.
    pub fn main_phase(&self) -> Option<&PhaseSummary> {
        self.phases
            .iter()
            .find(|p| p.is_reference_phase)
            .or_else(|| self.phases.last())
    }

    /// `summary.md`: one table per phase; the reference phase has the thesis's columns.
    pub fn to_markdown(&self) -> String {
        let mut md = String::new();
        self.markdown_heading(&mut md);
        for phase in &self.phases {
            phase.markdown_table(&mut md);
            phase.markdown_diagnostics(&mut md);
        }
        if let Some(r) = &self.reference {
            reference_markdown(r, &mut md);
        }
        md.push_str(
            "Collisions count iterations with a repulsive or rear contact; an episode joins contacts \
             less than the episode gap apart; \"stabilised\" means no collision, \"continuing\" at least \
             one capture, in the final part of the phase (docs/experiments.md).\n",
        );
        md
    }

    /// The title, the description, the run's settings and the thesis table it is set beside.
    fn markdown_heading(&self, md: &mut String) {
        let _ = writeln!(md, "# {}\n", self.experiment);
        if !self.description.is_empty() {
            let _ = writeln!(md, "{}\n", self.description);
        }
        let _ = writeln!(
            md,
            "Variant `{}`, seed {}, {} runs. Standard deviations are sample sd (n − 1).\n",
            self.variant,
            self.seed,
            self.runs.len()
        );
        if let Some(r) = &self.reference {
            let mut line = format!("Thesis reference: Table {}", r.table);
            match (r.runs, r.iterations) {
                (Some(n), Some(it)) => line += &format!(" ({n} runs × {it} iterations)"),
                (Some(n), None) => line += &format!(" ({n} runs)"),
                (None, Some(it)) => line += &format!(" ({it} iterations per run)"),
                (None, None) => {}
            }
            let _ = writeln!(md, "{line}.\n");
        }
    }

    /// `summary.csv`: one row per phase and metric, shares as metrics `stabilised_share` and
    /// `captures_continued_share` (their `mean` is the fraction of runs). Empty cells: no value.
    pub fn to_csv(&self) -> String {
        let mut csv =
            String::from("phase,metric,n,mean,sd,max,min,median,ref_mean,ref_sd,ref_max,ref_min\n");
        let cell = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
        // n, mean, sd, max, min, median: the columns a metric and a diagnostic share.
        let described = |d: &Describe| {
            let cells = [d.mean, d.sd, d.max, d.min, d.median].map(cell);
            format!("{},{}", d.n, cells.join(","))
        };
        for phase in &self.phases {
            for m in &phase.metrics {
                let r = m.reference.clone().unwrap_or_default();
                let reference = [r.mean, r.sd, r.max, r.min].map(cell).join(",");
                let _ = writeln!(
                    csv,
                    "{},{},{},{reference}",
                    phase.phase,
                    m.metric,
                    described(&m.describe)
                );
            }
            for m in &phase.diagnostics {
                let _ = writeln!(
                    csv,
                    "{},diagnostic.{},{},,,,",
                    phase.phase,
                    m.metric,
                    described(&m.describe)
                );
            }
            for (name, share, reference) in [
                (
                    "stabilised_share",
                    phase.stabilised,
                    phase.reference_stabilised_share,
                ),
                (
                    "captures_continued_share",
                    phase.captures_continued,
                    phase.reference_captures_continued_share,
                ),
            ] {
                let _ = writeln!(
                    csv,
                    "{},{name},{},{},,,,,{},,,",
                    phase.phase,
                    share.of,
                    cell(share.fraction()),
                    cell(reference)
                );
            }
        }
        csv
    }

    /// The summary as the experiment's `summary.json` holds it: pretty JSON.
    pub fn to_json(&self) -> String {
        to_pretty_json(self)
    }

    /// Writes `summary.md`, `summary.csv` and `summary.json` into `dir`, each atomically.
    pub fn write_all(&self, dir: &Path) -> std::io::Result<()> {
        write_atomic(&dir.join("summary.md"), self.to_markdown().as_bytes())?;
        write_atomic(&dir.join("summary.csv"), self.to_csv().as_bytes())?;
        write_atomic(&dir.join("summary.json"), self.to_json().as_bytes())
    }

    /// Reads `summary.json` from an experiment directory (or the file itself).
    pub fn read(path: &Path) -> Result<Self, SummaryError> {
        if path.is_dir() {
            read_json(&path.join("summary.json"))
        } else {
            read_json(path)
        }
    }
}

/// Markdown comparing the main phases (see [`ExperimentSummary::main_phase`]) of two
/// experiments: each metric's mean ± sd and median side by side, with a two-sided Mann-Whitney
/// U test, the rank-biserial correlation and the probability of superiority P(A > B).
pub fn compare(a: &ExperimentSummary, b: &ExperimentSummary) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# {} (A) vs {} (B)\n", a.experiment, b.experiment);
    let (Some(pa), Some(pb)) = (a.main_phase(), b.main_phase()) else {
        md.push_str("One of the experiments has no phases: nothing to compare.\n");
        return md;
    };
    let _ = writeln!(
        md,
        "Phase `{}` of A ({} runs, variant `{}`) against phase `{}` of B ({} runs, variant `{}`).\n",
        pa.phase, pa.runs, a.variant, pb.phase, pb.runs, b.variant
    );
    md.push_str("| metric | A mean ± sd | B mean ± sd | A median | B median | U (A) | p | test | rank-biserial | P(A > B) |\n");
    md.push_str("|---|---:|---:|---:|---:|---:|---:|---|---:|---:|\n");
    for metric in Metric::ALL {
        let (Some(ma), Some(mb)) = (pa.metric(metric), pb.metric(metric)) else {
            continue;
        };
        let test = stats::mann_whitney(&ma.values, &mb.values);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            metric.label(),
            mean_sd(&ma.describe),
            mean_sd(&mb.describe),
            fmt_count(ma.describe.median),
            fmt_count(mb.describe.median),
            test.map_or("—".into(), |t| fmt_count(Some(t.u_a))),
            test.map_or("—".into(), |t| format_p(t.p_value)),
            test.map_or("—".into(), |t| match t.method {
                stats::PValueMethod::Exact => "exact".to_string(),
                stats::PValueMethod::Normal => "normal".to_string(),
            }),
            test.map_or("—".into(), |t| format!("{:+.2}", t.rank_biserial)),
            test.map_or("—".into(), |t| format!("{:.2}", t.common_language)),
        );
    }
    let _ = writeln!(
        md,
        "| runs with collisions stabilised | {} | {} | | | | | | | |",
        fmt_share(pa.stabilised),
        fmt_share(pb.stabilised)
    );
    let _ = writeln!(
        md,
        "| runs with captures continuing | {} | {} | | | | | | | |",
        fmt_share(pa.captures_continued),
        fmt_share(pb.captures_continued)
    );
    md.push_str(
        "\nTwo-sided Mann-Whitney U: exact null distribution when there are no ties and both samples \
         have at most 20 runs, otherwise the normal approximation with tie and continuity correction. \
         Rank-biserial = (U_A − U_B)/(n_A·n_B): positive when A tends to be larger. \
         P(A > B) counts ties as one half. Shares of runs are shown, not tested.\n",
    );
    md
}

/// A thesis figure with the statistics it lacks computed from its per-run `values` (Tables 6.6
/// and 6.7 list runs, not means).
pub fn resolved_figure(figure: &ReferenceFigure) -> ReferenceFigure {
    let v = &figure.values;
    ReferenceFigure {
        mean: figure.mean.or_else(|| stats::mean(v)),
        sd: figure.sd.or_else(|| stats::sample_sd(v)),
        max: figure.max.or_else(|| stats::max(v)),
        min: figure.min.or_else(|| stats::min(v)),
        values: v.clone(),
    }
}

impl PhaseSummary {
    /// The phase's table: a row per metric, then the two shares; the thesis's columns beside
    /// them in the reference phase.
    fn markdown_table(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "## Phase `{}` (iterations {}–{}){}\n",
            self.phase,
            self.first_iteration,
            self.last_iteration,
            if self.is_reference_phase {
                ", beside the thesis"
            } else {
                ""
            }
        );
        if self.is_reference_phase {
            md.push_str("| metric | mean | sd | max | min | median | thesis mean | thesis sd | thesis max | thesis min |\n");
            md.push_str("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
        } else {
            md.push_str("| metric | mean | sd | max | min | median |\n");
            md.push_str("|---|---:|---:|---:|---:|---:|\n");
        }
        for m in &self.metrics {
            self.markdown_metric_row(m, md);
        }
        for (label, share, reference) in [
            (
                "runs with collisions stabilised",
                self.stabilised,
                self.reference_stabilised_share,
            ),
            (
                "runs with captures continuing",
                self.captures_continued,
                self.reference_captures_continued_share,
            ),
        ] {
            let _ = write!(md, "| {label} | {} | | | | |", fmt_share(share));
            if self.is_reference_phase {
                let _ = write!(
                    md,
                    " {} | | | |",
                    reference.map_or("—".to_string(), fmt_percent)
                );
            }
            md.push('\n');
        }
        md.push('\n');
    }

    fn markdown_metric_row(&self, m: &MetricSummary, md: &mut String) {
        let d = &m.describe;
        let _ = write!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            m.metric.replace('_', " "),
            fmt_stat(d.mean),
            fmt_stat(d.sd),
            fmt_count(d.max),
            fmt_count(d.min),
            fmt_count(d.median)
        );
        if self.is_reference_phase {
            let r = m
                .reference
                .as_ref()
                .map(resolved_figure)
                .unwrap_or_default();
            let _ = write!(
                md,
                " {} | {} | {} | {} |",
                fmt_stat(r.mean),
                fmt_stat(r.sd),
                fmt_count(r.max),
                fmt_count(r.min)
            );
        }
        md.push('\n');
    }

    /// The controller's diagnostics over the phase, when the runs recorded any.
    fn markdown_diagnostics(&self, md: &mut String) {
        if self.diagnostics.is_empty() {
            return;
        }
        md.push_str(
            "Controller diagnostics over the phase (docs/experiments.md, \"Run diagnostics\"):\n\n",
        );
        md.push_str("| diagnostic | mean | median | min | max |\n");
        md.push_str("|---|---:|---:|---:|---:|\n");
        for m in &self.diagnostics {
            let d = &m.describe;
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} |",
                m.metric.replace('_', " "),
                fmt_figure(d.mean),
                fmt_figure(d.median),
                fmt_figure(d.min),
                fmt_figure(d.max)
            );
        }
        md.push('\n');
    }
}

/// What the thesis says beside its table: its per-run values, notes and claims.
fn reference_markdown(r: &Reference, md: &mut String) {
    let listed: Vec<String> = Metric::ALL
        .into_iter()
        .filter_map(|m| r.figure(m).filter(|f| !f.values.is_empty()).map(|f| (m, f)))
        .map(|(m, f)| {
            let values: Vec<String> = f.values.iter().map(|v| fmt_count(Some(*v))).collect();
            format!("{} {}", m.label(), values.join(", "))
        })
        .collect();
    if !listed.is_empty() {
        let _ = writeln!(
            md,
            "The thesis's per-run values (its statistics above are computed from them): {}.\n",
            listed.join("; ")
        );
    }
    if let Some(notes) = &r.notes {
        let _ = writeln!(md, "Notes: {notes}\n");
    }
    if !r.claims.is_empty() {
        md.push_str("Claims of the thesis for this table:\n\n");
        for claim in &r.claims {
            let _ = writeln!(md, "- {claim}");
        }
        md.push('\n');
    }
}

fn mean_sd(d: &Describe) -> String {
    match (d.mean, d.sd) {
        (Some(m), Some(s)) => format!("{m:.2} ± {s:.2}"),
        (Some(m), None) => format!("{m:.2}"),
        _ => "—".into(),
    }
}

/// Means and sds with two decimals, as the thesis prints them.
fn fmt_stat(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.2}"))
}

/// Diagnostics are shares and rates as often as distances: three significant decimals.
fn fmt_figure(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.3}"))
}

/// Counts as whole numbers; halves (medians of even counts) keep one decimal.
fn fmt_count(v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(v) if v.fract() == 0.0 => format!("{v:.0}"),
        Some(v) => format!("{v:.1}"),
    }
}

fn fmt_share(s: Share) -> String {
    match s.fraction() {
        Some(f) => format!("{}/{} ({})", s.count, s.of, fmt_percent(f)),
        None => "—".into(),
    }
}

fn fmt_percent(f: f64) -> String {
    format!("{:.0}%", f * 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::run_metrics;
    use sinar_script::{MetricConfig, PhaseSpan};
    use sinar_session::{EventKind, RunEvent};

    const SCRIPT: &str = r#"
name = "table-4.1"
seed = 7
replicates = 3
variant = "punishment"
[[phase]]
name = "corridor"
environment = "corridor.toml"
iterations = 100
start_poses = ["a"]
[reference]
table = "4.1"
runs = 30
stabilised_share = 0.8
claims = ["punishment frees the robot"]
[reference.collisions]
mean = 72.16
sd = 40.14
max = 168
min = 15
"#;

    /// A run with `collisions` collisions spread over iterations 1.. (one every 4, so episodes =
    /// collisions) and `captures` captures at iterations 50.. (each also an attractive contact).
    fn run(replicate: usize, collisions: u64, captures: u64, spans: &[PhaseSpan]) -> RunSummary {
        let mut events = Vec::new();
        for i in 0..collisions {
            events.push(RunEvent {
                iteration: 1 + 4 * i,
                robot: 0,
                kind: EventKind::Repulsive,
                x: 0.0,
                y: 0.0,
            });
        }
        for i in 0..captures {
            for kind in [EventKind::Attractive, EventKind::Capture] {
                events.push(RunEvent {
                    iteration: 50 + 20 * i,
                    robot: 0,
                    kind,
                    x: 0.0,
                    y: 0.0,
                });
            }
        }
        RunSummary {
            experiment: "table-4.1".into(),
            run: Script::run_name(replicate),
            replicate,
            seed: 7,
            phases: run_metrics(&events, spans, 1, &MetricConfig::default()),
        }
    }

    fn summary() -> ExperimentSummary {
        let script = Script::from_str(SCRIPT, Path::new("t.toml")).unwrap();
        let spans = script.phase_spans();
        // Collisions 10, 20, 25 (iterations up to 97: the 25-collision run is not stabilised);
        // captures 0, 3, 2 (captures at 50, 70, 90: only the 3-capture run reaches the tail 81..).
        let runs = [
            run(2, 25, 2, &spans),
            run(0, 10, 0, &spans),
            run(1, 20, 3, &spans),
        ];
        ExperimentSummary::from_script(&script, &runs)
    }

    #[test]
    fn aggregates_by_hand() {
        let s = summary();
        assert_eq!(s.runs, ["run-000", "run-001", "run-002"]);
        let p = s.main_phase().unwrap();
        assert!(p.is_reference_phase);
        let c = p.metric(Metric::Collisions).unwrap();
        assert_eq!(c.values, vec![10.0, 20.0, 25.0]);
        // mean 55/3; deviations −25/3, 5/3, 20/3: Σ² = (625+25+400)/9 = 1050/9; sd = √(1050/18).
        assert!((c.describe.mean.unwrap() - 55.0 / 3.0).abs() < 1e-12);
        assert!((c.describe.sd.unwrap() - (1050.0f64 / 18.0).sqrt()).abs() < 1e-12);
        assert_eq!(
            (c.describe.max, c.describe.min, c.describe.median),
            (Some(25.0), Some(10.0), Some(20.0))
        );
        assert_eq!(c.reference.as_ref().unwrap().mean, Some(72.16));
        assert_eq!(
            p.metric(Metric::CollisionEpisodes).unwrap().values,
            vec![10.0, 20.0, 25.0]
        );
        assert_eq!(
            p.metric(Metric::AttractiveContacts).unwrap().values,
            vec![0.0, 3.0, 2.0]
        );
        // Tail = 81..=100. Last collisions at 37, 77, 97 → 2 of 3 stabilised.
        assert_eq!(p.stabilised, Share { count: 2, of: 3 });
        assert_eq!(p.captures_continued, Share { count: 1, of: 3 });
        assert_eq!(p.reference_stabilised_share, Some(0.8));
    }

    #[test]
    fn markdown_csv_and_json() {
        let s = summary();
        let md = s.to_markdown();
        assert!(
            md.contains("Thesis reference: Table 4.1 (30 runs)."),
            "{md}"
        );
        assert!(
            md.contains("| collisions | 18.33 | 7.64 | 25 | 10 | 20 | 72.16 | 40.14 | 168 | 15 |"),
            "{md}"
        );
        assert!(
            md.contains("| captures | 1.67 | 1.53 | 3 | 0 | 2 | — | — | — | — |"),
            "{md}"
        );
        assert!(
            md.contains("| runs with collisions stabilised | 2/3 (67%) | | | | | 80% | | | |"),
            "{md}"
        );
        assert!(md.contains("- punishment frees the robot"));
        let csv = s.to_csv();
        let mut lines = csv.lines();
        assert_eq!(
            lines.next(),
            Some("phase,metric,n,mean,sd,max,min,median,ref_mean,ref_sd,ref_max,ref_min")
        );
        assert!(
            csv.contains("\ncorridor,monotonies,3,0,0,0,0,0,,,,\n"),
            "{csv}"
        );
        assert!(
            csv.contains("\ncorridor,stabilised_share,3,0.6666666666666666,,,,,0.8,,,\n"),
            "{csv}"
        );
        assert_eq!(csv.lines().count(), 1 + 6 + 2);
        let back: ExperimentSummary = serde_json::from_str(&s.to_json()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn files_round_trip() {
        let dir = crate::test_dir::scratch_dir("summary-files");
        let s = summary();
        s.write_all(&dir).unwrap();
        assert_eq!(ExperimentSummary::read(&dir).unwrap(), s);
        assert!(
            std::fs::read_to_string(dir.join("summary.md"))
                .unwrap()
                .starts_with("# table-4.1")
        );
        let script = Script::from_str(SCRIPT, Path::new("t.toml")).unwrap();
        let r = run(0, 3, 1, &script.phase_spans());
        r.write(&dir.join("run-000/summary.json")).unwrap();
        assert_eq!(
            RunSummary::read(&dir.join("run-000/summary.json")).unwrap(),
            r
        );
        std::fs::write(dir.join("bad.json"), "{\n  \"experiment\": 3\n}").unwrap();
        let err = RunSummary::read(&dir.join("bad.json"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("bad.json:2:"), "{err}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn compare_tests_each_metric() {
        let script = Script::from_str(SCRIPT, Path::new("t.toml")).unwrap();
        let spans = script.phase_spans();
        let a = ExperimentSummary::from_script(
            &script,
            &[
                run(0, 1, 0, &spans),
                run(1, 2, 0, &spans),
                run(2, 3, 0, &spans),
            ],
        );
        let mut b = ExperimentSummary::from_script(
            &script,
            &[
                run(0, 4, 1, &spans),
                run(1, 5, 1, &spans),
                run(2, 6, 1, &spans),
            ],
        );
        b.experiment = "other".into();
        let md = compare(&a, &b);
        assert!(md.starts_with("# table-4.1 (A) vs other (B)"));
        // A's collisions all below B's: U_A = 0, exact p = 2/20 = 0.1, rank-biserial −1.
        assert!(
            md.contains("| collisions | 2.00 ± 1.00 | 5.00 ± 1.00 | 2 | 5 | 0 | 0.100 | exact | -1.00 | 0.00 |"),
            "{md}"
        );
        // Captures tie within each sample: normal approximation.
        assert!(
            md.contains("| captures | 0.00 ± 0.00 | 1.00 ± 0.00 |"),
            "{md}"
        );
        assert!(md.contains("| normal |"), "{md}");
        assert!(
            md.contains("| runs with collisions stabilised | 3/3 (100%) | 3/3 (100%) |"),
            "{md}"
        );
    }

    #[test]
    fn per_run_reference_values_fill_the_thesis_columns() {
        let text = SCRIPT.replace(
            "mean = 72.16\nsd = 40.14\nmax = 168\nmin = 15",
            "values = [121, 67]",
        );
        let script = Script::from_str(&text, Path::new("t.toml")).unwrap();
        let s = ExperimentSummary::from_script(&script, &[run(0, 3, 1, &script.phase_spans())]);
        let md = s.to_markdown();
        // mean 94, sd = √((27² + 27²)/1) = 38.18.
        assert!(md.contains("| 94.00 | 38.18 | 121 | 67 |"), "{md}");
        assert!(
            md.contains(
                "per-run values (its statistics above are computed from them): collisions 121, 67."
            ),
            "{md}"
        );
        // One run: no sd.
        assert!(md.contains("| collisions | 3.00 | — | 3 | 3 | 3 |"), "{md}");
    }

    #[test]
    fn run_metric_values_lists_every_count_of_the_phase() {
        let script = Script::from_str(SCRIPT, Path::new("t.toml")).unwrap();
        let r = run(0, 25, 3, &script.phase_spans());
        let values = run_metric_values(&r, "corridor");
        let names: Vec<&str> = values.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "collisions",
                "collision_episodes",
                "rear_contacts",
                "attractive_contacts",
                "captures",
                "monotonies",
                "tail_collisions",
                "tail_captures",
                "collisions_stabilised",
                "captures_continued"
            ]
        );
        let value = |name: &str| values.iter().find(|(n, _)| n == name).unwrap().1;
        // Collisions at 1, 5, ..., 97: the tail 81..=100 holds 81, 85, 89, 93, 97.
        assert_eq!(value("collisions"), 25.0);
        assert_eq!(value("tail_collisions"), 5.0);
        assert_eq!(value("collisions_stabilised"), 0.0);
        assert_eq!(value("captures"), 3.0);
        assert_eq!(value("captures_continued"), 1.0);
        assert!(run_metric_values(&r, "no-such-phase").is_empty());
    }

    #[test]
    fn formatting_helpers() {
        assert_eq!(fmt_count(Some(2.5)), "2.5");
        assert_eq!(fmt_count(None), "—");
        assert_eq!(fmt_share(Share { count: 0, of: 0 }), "—");
    }
}
