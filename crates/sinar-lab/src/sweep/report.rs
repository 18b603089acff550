//! A sweep's reports, from what its directory holds: `results.csv` (one row per run and metric),
//! `sweep.md` (per table, the conditions ranked by their distance to the thesis), one box-plot
//! picture per table, and each finished experiment's own summaries.
//!
//! Everything is computed from `design.json`, the materialised scripts and the runs'
//! `summary.json`, in a fixed order and with no clock or path in it, so a sweep and the merge of
//! its shards write the same bytes.

use super::design::{ConditionRecord, DesignRecord};
use super::error::{SweepError, io_error};
use super::materialise::script_path;
use crate::atomic::write_atomic;
use crate::stats::{format_p, mann_whitney, quantile};
use crate::summary::{ExperimentSummary, RunSummary, resolved_figure, run_metric_values};
use sinar_analysis::box_plot::{self as plot, ATTRACTIVE, COLLISIONS, Panel};
use sinar_script::Metric;
use sinar_script::script::{Reference, Script};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What the reports covered.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReportOutcome {
    /// Units of the design.
    pub units: usize,
    /// Of those, runs found finished.
    pub finished: usize,
}

/// One script under every condition: the runs found, by condition.
struct Table {
    script: String,
    reference: Option<Reference>,
    phase: String,
    iterations: u64,
    /// Per condition (design order), the finished runs (replicate order) and the replicates asked.
    runs: Vec<(Vec<RunSummary>, usize)>,
}

impl Table {
    fn label(&self) -> String {
        match &self.reference {
            Some(r) => format!("Table {}: `{}`", r.table, self.script),
            None => format!("`{}`", self.script),
        }
    }

    /// Each condition's values of a figure of `run_metric_values` (a [`Metric`]'s name, or
    /// another per-run figure such as `collisions_stabilised`) in the reference phase.
    fn values(&self, figure: &str) -> Vec<Vec<f64>> {
        self.runs
            .iter()
            .map(|(runs, _)| {
                runs.iter()
                    .filter_map(|r| {
                        run_metric_values(r, &self.phase)
                            .into_iter()
                            .find(|(name, _)| name == figure)
                            .map(|(_, v)| v)
                    })
                    .collect()
            })
            .collect()
    }

    /// The thesis's mean of a metric, from its figures or per-run values.
    fn thesis_mean(&self, metric: Metric) -> Option<f64> {
        let figure = self.reference.as_ref()?.figure(metric)?;
        resolved_figure(figure).mean
    }

    /// The metrics shown: collisions and attractive contacts always, and those the thesis gives.
    fn metrics(&self) -> Vec<Metric> {
        Metric::ALL
            .into_iter()
            .filter(|&m| {
                matches!(m, Metric::Collisions | Metric::AttractiveContacts)
                    || self.thesis_mean(m).is_some()
            })
            .collect()
    }
}

/// Writes every report of the sweep directory `dir`.
pub fn write_reports(dir: &Path, design: &DesignRecord) -> Result<ReportOutcome, SweepError> {
    let mut tables = Vec::new();
    let mut outcome = ReportOutcome {
        units: 0,
        finished: 0,
    };
    for script in &design.scripts {
        let table = load_table(dir, design, &script.name)?;
        for (runs, asked) in &table.runs {
            outcome.units += asked;
            outcome.finished += runs.len();
        }
        tables.push(table);
    }
    let csv = results_csv(design, &tables)?;
    write(&dir.join("results.csv"), &csv)?;
    write(
        &dir.join("sweep.md"),
        sweep_markdown(design, &tables, &outcome).as_bytes(),
    )?;
    for table in &tables {
        let png = table_plot(design, table)
            .map_err(|e| SweepError::Mismatch(format!("{}: plot: {e}", table.script)))?;
        write(&dir.join(plot::file_name(&table.script)), &png)?;
    }
    Ok(outcome)
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), SweepError> {
    write_atomic(path, bytes).map_err(io_error(path))
}

/// Reads one script's runs under every condition, and writes the experiment summaries of the
/// conditions whose runs are all finished.
fn load_table(dir: &Path, design: &DesignRecord, name: &str) -> Result<Table, SweepError> {
    let mut runs = Vec::new();
    let mut first: Option<Script> = None;
    for condition in &design.conditions {
        let script = Script::load(&dir.join(script_path(&condition.name, name)))?;
        let experiment: PathBuf = dir.join(&condition.name).join(name);
        let found: Vec<RunSummary> = (0..script.replicates)
            .filter_map(|r| {
                RunSummary::read(&experiment.join(Script::run_name(r)).join("summary.json")).ok()
            })
            .collect();
        if found.len() == script.replicates {
            ExperimentSummary::from_script(&script, &found)
                .write_all(&experiment)
                .map_err(io_error(&experiment))?;
        }
        runs.push((found, script.replicates));
        first.get_or_insert(script);
    }
    let script = first.ok_or_else(|| SweepError::Mismatch("a design without conditions".into()))?;
    Ok(Table {
        script: name.to_string(),
        phase: script.phases[script.reference_phase()].name.clone(),
        iterations: script.total_iterations(),
        reference: script.reference,
        runs,
    })
}

/// `results.csv`: sweep, condition, (listed), one column per axis, script, table, phase,
/// replicate, run, metric, value.
fn results_csv(design: &DesignRecord, tables: &[Table]) -> Result<Vec<u8>, SweepError> {
    let csv_error = |e: csv::Error| SweepError::Mismatch(format!("results.csv: {e}"));
    let mut out = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["sweep", "condition"];
    if design.listed_column {
        header.push("listed");
    }
    header.extend(design.axes.iter().map(String::as_str));
    header.extend([
        "script",
        "table",
        "phase",
        "replicate",
        "run",
        "metric",
        "value",
    ]);
    out.write_record(&header).map_err(csv_error)?;
    for (c, condition) in design.conditions.iter().enumerate() {
        let factors = factor_cells(design, condition);
        for table in tables {
            let reference = table.reference.as_ref().map_or("", |r| r.table.as_str());
            for run in &table.runs[c].0 {
                for (metric, value) in run_metric_values(run, &table.phase) {
                    let mut row = vec![design.sweep.clone(), condition.name.clone()];
                    row.extend(factors.iter().cloned());
                    row.extend([
                        table.script.clone(),
                        reference.to_string(),
                        table.phase.clone(),
                        run.replicate.to_string(),
                        run.run.clone(),
                        metric,
                        value.to_string(),
                    ]);
                    out.write_record(&row).map_err(csv_error)?;
                }
            }
        }
    }
    out.into_inner()
        .map_err(|e| SweepError::Mismatch(format!("results.csv: {e}")))
}

/// A condition's `listed` cell (if the design has the column) and its level of every axis
/// (empty for an axis it does not take part in).
fn factor_cells(design: &DesignRecord, condition: &ConditionRecord) -> Vec<String> {
    let mut cells = Vec::new();
    if design.listed_column {
        cells.push(condition.listed.clone().unwrap_or_default());
    }
    for axis in &design.axes {
        let level = condition.levels.iter().find(|(a, _)| a == axis);
        cells.push(level.map(|(_, l)| l.clone()).unwrap_or_default());
    }
    cells
}

/// d = Σ over the metrics with a thesis mean of |ln((median + 1)/(thesis mean + 1))|.
fn distance(table: &Table, c: usize) -> Option<f64> {
    let mut total = None;
    for metric in Metric::ALL {
        let Some(mean) = table.thesis_mean(metric) else {
            continue;
        };
        let median = quantile(&table.values(metric.name())[c], 0.5)?;
        *total.get_or_insert(0.0) += ((median + 1.0) / (mean + 1.0)).ln().abs();
    }
    total
}

const RANKING: &str = "Conditions are ranked per table by their distance to the thesis, \
d = Σ_m |ln((median_m + 1) / (thesis mean_m + 1))|, summed over the metrics m for which the \
thesis gives a mean (the table's `[reference]`): d = 0 when every median equals the thesis's \
mean, and a metric off by a factor of two adds about ln 2 ≈ 0.69. The + 1 keeps counts of zero \
finite. Ties, and tables without a thesis mean, keep the design's order. Medians and quartiles \
(Q1–Q3, linear interpolation between order statistics) are over the runs' counts in the \
reference phase; p is the two-sided Mann-Whitney U test of the condition's runs against the \
baseline's (exact without ties and up to 20 runs a side, otherwise the normal approximation). \
Every condition runs each script with the script's own seed, so replicate r of every condition \
starts from the same seeds and poses; the test ignores that pairing, which makes it \
conservative. \"stabilised\" counts the runs with no collision in the final part of the phase.";

fn sweep_markdown(design: &DesignRecord, tables: &[Table], outcome: &ReportOutcome) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Sweep `{}`\n", design.sweep);
    if !design.description.is_empty() {
        let _ = writeln!(md, "{}\n", design.description);
    }
    let _ = writeln!(
        md,
        "{} conditions × {} scripts: {} runs, {} finished. Baseline: `{}`.\n",
        design.conditions.len(),
        design.scripts.len(),
        outcome.units,
        outcome.finished,
        design.baseline
    );
    if outcome.finished < outcome.units {
        md.push_str(
            "This directory holds part of the sweep (a shard, or an unfinished run): the figures \
             below are over the finished runs only. `sinar merge` joins the shards.\n\n",
        );
    }
    conditions_section(&mut md, design);
    let _ = writeln!(md, "## How conditions are ranked\n\n{RANKING}\n");
    let baseline = design
        .conditions
        .iter()
        .position(|c| c.name == design.baseline)
        .unwrap_or(0);
    for table in tables {
        table_section(&mut md, design, table, baseline);
    }
    md
}

fn conditions_section(md: &mut String, design: &DesignRecord) {
    md.push_str("## Conditions\n\n| condition |");
    let mut columns = Vec::new();
    if design.listed_column {
        columns.push("listed".to_string());
    }
    columns.extend(design.axes.iter().cloned());
    for column in &columns {
        let _ = write!(md, " {column} |");
    }
    md.push_str(" settings |\n|---|");
    md.push_str(&"---|".repeat(columns.len() + 1));
    md.push('\n');
    for condition in &design.conditions {
        let _ = write!(md, "| `{}` |", condition.name);
        for cell in factor_cells(design, condition) {
            let _ = write!(md, " {cell} |");
        }
        let settings = if condition.settings.is_empty() {
            "the scripts as they are".to_string()
        } else {
            condition.settings.replace('|', "\\|")
        };
        let _ = writeln!(md, " {settings} |");
    }
    md.push_str("\nScripts: ");
    let scripts: Vec<String> = design
        .scripts
        .iter()
        .map(|s| format!("`{}` ({})", s.name, s.source))
        .collect();
    let _ = writeln!(md, "{}.\n", scripts.join(", "));
}

fn table_section(md: &mut String, design: &DesignRecord, table: &Table, baseline: usize) {
    let _ = writeln!(
        md,
        "## {} (phase `{}`, {} iterations per run)\n",
        table.label(),
        table.phase,
        table.iterations
    );
    let _ = writeln!(
        md,
        "![collisions and attractive contacts by condition]({})\n",
        plot::file_name(&table.script)
    );
    let metrics = table.metrics();
    md.push_str("| rank | condition | n | d |");
    for m in &metrics {
        let _ = write!(md, " {} median (Q1–Q3) | p |", m.label());
    }
    md.push_str(" stabilised |\n|---:|---|---:|---:|");
    md.push_str(&"---:|---:|".repeat(metrics.len()));
    md.push_str("---:|\n");
    if let Some(reference) = &table.reference {
        let runs = reference.runs.map_or("—".to_string(), |n| n.to_string());
        let _ = write!(md, "| | thesis (mean) | {runs} | |");
        for m in &metrics {
            let mean = table.thesis_mean(*m);
            let _ = write!(md, " {} | |", mean.map_or("—".to_string(), number));
        }
        let share = reference
            .stabilised_share
            .map_or("—".to_string(), |s| format!("{:.0}%", s * 100.0));
        let _ = writeln!(md, " {share} |");
    }
    let values: Vec<Vec<Vec<f64>>> = metrics.iter().map(|m| table.values(m.name())).collect();
    let stabilised = table.values("collisions_stabilised");
    let mut order: Vec<(usize, Option<f64>)> = (0..design.conditions.len())
        .map(|c| (c, distance(table, c)))
        .collect();
    // Stable: equal distances (and none) keep the design's order, conditions without runs last.
    order.sort_by(|a, b| match (a.1, b.1) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => std::cmp::Ordering::Equal,
    });
    for (rank, (c, d)) in order.into_iter().enumerate() {
        let condition = &design.conditions[c];
        let marker = if c == baseline { " (baseline)" } else { "" };
        let _ = write!(
            md,
            "| {} | `{}`{marker} | {} | {} |",
            rank + 1,
            condition.name,
            table.runs[c].0.len(),
            d.map_or("—".to_string(), |d| format!("{d:.2}"))
        );
        for per_condition in &values {
            let v = &per_condition[c];
            let p = if c == baseline {
                None
            } else {
                mann_whitney(v, &per_condition[baseline]).map(|t| t.p_value)
            };
            let _ = write!(
                md,
                " {} | {} |",
                median_iqr(v),
                p.map_or("—".into(), format_p)
            );
        }
        let s = &stabilised[c];
        let _ = writeln!(
            md,
            " {} |",
            if s.is_empty() {
                "—".to_string()
            } else {
                format!("{}/{}", s.iter().filter(|v| **v > 0.0).count(), s.len())
            }
        );
    }
    md.push('\n');
}

fn median_iqr(values: &[f64]) -> String {
    match (
        quantile(values, 0.5),
        quantile(values, 0.25),
        quantile(values, 0.75),
    ) {
        (Some(m), Some(q1), Some(q3)) => format!("{} ({}–{})", number(m), number(q1), number(q3)),
        _ => "—".into(),
    }
}

/// Whole numbers as they are, others with up to two decimals.
fn number(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        let text = format!("{v:.2}");
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The picture of one table: collisions and attractive contacts by condition.
fn table_plot(design: &DesignRecord, table: &Table) -> Result<Vec<u8>, String> {
    let labels: Vec<String> = design
        .conditions
        .iter()
        .map(|c| {
            if c.name == design.baseline {
                format!("{} (baseline)", c.name)
            } else {
                c.name.clone()
            }
        })
        .collect();
    let panel = |metric: Metric, colour| Panel {
        metric: metric.label(),
        thesis: table.thesis_mean(metric),
        colour,
        boxes: labels
            .iter()
            .cloned()
            .zip(table.values(metric.name()))
            .collect(),
    };
    let reference = table
        .reference
        .as_ref()
        .map_or(String::new(), |r| format!(" (Table {})", r.table));
    plot::box_plots_png(
        &format!(
            "{}{reference}: sweep {}, phase {}",
            table.script, design.sweep, table.phase
        ),
        &[
            panel(Metric::Collisions, COLLISIONS),
            panel(Metric::AttractiveContacts, ATTRACTIVE),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_medians() {
        assert_eq!(number(48.0), "48");
        assert_eq!(number(20.25), "20.25");
        assert_eq!(number(12.5), "12.5");
        assert_eq!(median_iqr(&[]), "—");
        assert_eq!(median_iqr(&[1.0, 2.0, 3.0, 4.0]), "2.5 (1.75–3.25)");
    }
}
