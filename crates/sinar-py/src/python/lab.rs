//! The Rust side of `sinar.lab`: an experiment run whole, or replicate by replicate (a Ray
//! task each) with the summaries written after, by the lab's runner.

use super::errors::sinar_error;
use crate::lab::{
    ScriptSpec, metric_rows, run_experiment, run_options, run_replicate, write_experiment,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sinar_lab::summary::RunSummary;
use std::path::PathBuf;

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_one, m)?)?;
    m.add_function(wrap_pyfunction!(kept_run, m)?)?;
    m.add_function(wrap_pyfunction!(write_summaries, m)?)?;
    m.add_function(wrap_pyfunction!(script_info, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_shard, m)?)?;
    m.add_function(wrap_pyfunction!(merge_shards, m)?)?;
    Ok(())
}

fn rows<'py>(py: Python<'py>, runs: &[RunSummary]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for row in metric_rows(runs) {
        let d = PyDict::new(py);
        d.set_item("experiment", row.experiment)?;
        d.set_item("run", row.run)?;
        d.set_item("replicate", row.replicate)?;
        d.set_item("seed", row.seed)?;
        d.set_item("phase", row.phase)?;
        for (name, value) in row.values {
            d.set_item(name, value)?;
        }
        list.append(d)?;
    }
    Ok(list)
}

fn spec(
    script: String,
    replicates: Option<usize>,
    iterations: Option<u64>,
    scale: Option<f64>,
) -> ScriptSpec {
    ScriptSpec {
        script,
        replicates,
        iterations,
        scale,
    }
}

/// The script's name and replicates after the overrides (the Ray executor plans from it).
#[pyfunction]
#[pyo3(signature = (script, replicates=None, iterations=None, scale=None))]
fn script_info(
    script: String,
    replicates: Option<usize>,
    iterations: Option<u64>,
    scale: Option<f64>,
) -> PyResult<(String, usize)> {
    let s = spec(script, replicates, iterations, scale)
        .load()
        .map_err(sinar_error)?;
    Ok((s.name, s.replicates))
}

/// Runs every replicate as `sinar run` does, writing every output into `out/<experiment>/`;
/// returns (metric rows, the experiment's directory).
#[pyfunction]
#[pyo3(signature = (script, out, environments, replicates=None, iterations=None, scale=None, jobs=0, resume=false, pictures=true))]
#[allow(clippy::too_many_arguments)]
fn run<'py>(
    py: Python<'py>,
    script: String,
    out: PathBuf,
    environments: PathBuf,
    replicates: Option<usize>,
    iterations: Option<u64>,
    scale: Option<f64>,
    jobs: usize,
    resume: bool,
    pictures: bool,
) -> PyResult<(Bound<'py, PyList>, String)> {
    let script = spec(script, replicates, iterations, scale)
        .load()
        .map_err(sinar_error)?;
    let options = run_options(out, environments, jobs, resume, pictures);
    let (runs, dir) = py
        .detach(|| run_experiment(&script, &options))
        .map_err(sinar_error)?;
    Ok((rows(py, &runs)?, dir.display().to_string()))
}

/// Runs replicate `replicate` alone into `out/<experiment>/run-NNN/`; returns its
/// `summary.json` text.
#[pyfunction]
#[pyo3(signature = (script, out, environments, replicate, replicates=None, iterations=None, scale=None, pictures=true))]
#[allow(clippy::too_many_arguments)]
fn run_one(
    py: Python<'_>,
    script: String,
    out: PathBuf,
    environments: PathBuf,
    replicate: usize,
    replicates: Option<usize>,
    iterations: Option<u64>,
    scale: Option<f64>,
    pictures: bool,
) -> PyResult<String> {
    let script = spec(script, replicates, iterations, scale)
        .load()
        .map_err(sinar_error)?;
    let options = run_options(out, environments, 1, false, pictures);
    let summary = py
        .detach(|| run_replicate(&script, &options, replicate))
        .map_err(sinar_error)?;
    Ok(summary.to_json())
}

/// The `summary.json` text of replicate `replicate` if an earlier invocation finished it in
/// `out/<experiment>/` (`None` if not), as `resume` keeps it: a run made with other settings is
/// refused with `sinar run --resume`'s message.
#[pyfunction]
#[pyo3(signature = (script, out, environments, replicate, replicates=None, iterations=None, scale=None))]
#[allow(clippy::too_many_arguments)]
fn kept_run(
    script: String,
    out: PathBuf,
    environments: PathBuf,
    replicate: usize,
    replicates: Option<usize>,
    iterations: Option<u64>,
    scale: Option<f64>,
) -> PyResult<Option<String>> {
    let script = spec(script, replicates, iterations, scale)
        .load()
        .map_err(sinar_error)?;
    let options = run_options(out, environments, 1, true, false);
    sinar_lab::runner::kept_run(&script, &options, replicate)
        .map(|kept| kept.map(|summary| summary.to_json()))
        .map_err(|e| sinar_error(sinar_lab::error_text::chain(&e)))
}

/// Writes the experiment's summaries from its runs' `summary.json` texts (in replicate order);
/// returns (metric rows, the experiment's directory).
#[pyfunction]
#[pyo3(signature = (script, out, summaries, replicates=None, iterations=None, scale=None))]
fn write_summaries<'py>(
    py: Python<'py>,
    script: String,
    out: PathBuf,
    summaries: Vec<String>,
    replicates: Option<usize>,
    iterations: Option<u64>,
    scale: Option<f64>,
) -> PyResult<(Bound<'py, PyList>, String)> {
    let script = spec(script, replicates, iterations, scale)
        .load()
        .map_err(sinar_error)?;
    let runs = summaries
        .iter()
        .map(|text| serde_json::from_str::<RunSummary>(text))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| sinar_error(format!("a run's summary.json: {e}")))?;
    let dir = write_experiment(&script, &runs, &out).map_err(sinar_error)?;
    Ok((rows(py, &runs)?, dir.display().to_string()))
}

#[allow(clippy::too_many_arguments)]
fn sweep_spec(
    sweep: PathBuf,
    out: PathBuf,
    environments: PathBuf,
    jobs: usize,
    resume: bool,
    pictures: bool,
    replicates: Option<usize>,
    scale: Option<f64>,
) -> crate::lab::SweepSpec {
    crate::lab::SweepSpec {
        sweep,
        out_dir: out,
        environments_dir: environments,
        jobs,
        resume,
        pictures,
        replicates,
        scale,
    }
}

/// Runs shard `index` of `count` of a sweep into `out/<sweep>/` (`sinar sweep --shard`);
/// returns that folder.
#[pyfunction]
#[pyo3(signature = (sweep, out, environments, index=0, count=1, jobs=0, resume=false, pictures=true, replicates=None, scale=None))]
#[allow(clippy::too_many_arguments)]
fn sweep_shard(
    py: Python<'_>,
    sweep: PathBuf,
    out: PathBuf,
    environments: PathBuf,
    index: usize,
    count: usize,
    jobs: usize,
    resume: bool,
    pictures: bool,
    replicates: Option<usize>,
    scale: Option<f64>,
) -> PyResult<String> {
    let spec = sweep_spec(
        sweep,
        out,
        environments,
        jobs,
        resume,
        pictures,
        replicates,
        scale,
    );
    let dir = py
        .detach(|| crate::lab::run_sweep_shard(&spec, index, count))
        .map_err(sinar_error)?;
    Ok(dir.display().to_string())
}

/// Joins shards' output folders into `out/<sweep>/` (`sinar merge`); returns the folders.
#[pyfunction]
fn merge_shards(py: Python<'_>, out: PathBuf, sources: Vec<PathBuf>) -> PyResult<Vec<String>> {
    let dirs = py
        .detach(|| crate::lab::merge_shards(&out, &sources))
        .map_err(sinar_error)?;
    Ok(dirs.iter().map(|d| d.display().to_string()).collect())
}
