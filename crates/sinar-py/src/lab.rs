//! The lab from Python: an experiment script run as `sinar run` runs it, by the same runner,
//! whole ([`run_experiment`]) or one replicate at a time ([`run_replicate`], what each Ray task
//! does), with the experiment's summaries written from the runs' summaries
//! ([`write_experiment`]) exactly as a whole run writes them.

use sinar_lab::error_text::chain;
use sinar_lab::runner::{RunOptions, run_replicates};
use sinar_lab::summary::{ExperimentSummary, RunSummary, run_metric_values};
use sinar_script::script::{MAX_ITERATIONS, MAX_REPLICATES, Script};
use std::path::{Path, PathBuf};

/// The name errors give a script passed as TOML text.
pub const TEXT_SOURCE: &str = "<string>";

/// A script to run, with `sinar run`'s overrides, as plain data (a Ray task receives it).
#[derive(Clone, Debug, Default)]
pub struct ScriptSpec {
    /// A script file, or TOML text when it holds a line break or an `=`.
    pub script: String,
    /// `--replicates`: replicates in place of the script's, in [1, `MAX_REPLICATES`].
    pub replicates: Option<usize>,
    /// `--iterations`: every phase's length, in [1, `MAX_ITERATIONS`].
    pub iterations: Option<u64>,
    /// `--scale`: a positive factor on every phase's length.
    pub scale: Option<f64>,
}

impl ScriptSpec {
    /// The script with the overrides laid on in `sinar run`'s order (replicates, iterations,
    /// scale); errors read as the CLI's.
    pub fn load(&self) -> Result<Script, String> {
        let mut script = if self.script.contains('\n') || self.script.contains('=') {
            Script::from_str(&self.script, Path::new(TEXT_SOURCE))
        } else {
            Script::load(Path::new(&self.script))
        }
        .map_err(|e| chain(&e))?;
        if let Some(n) = self.replicates {
            if !(1..=MAX_REPLICATES).contains(&n) {
                return Err(format!("replicates must lie in [1, {MAX_REPLICATES}]"));
            }
            script = script.with_replicates(n);
        }
        if let Some(n) = self.iterations {
            if !(1..=MAX_ITERATIONS).contains(&n) {
                return Err(format!("iterations must lie in [1, {MAX_ITERATIONS}]"));
            }
            script = script.with_iterations(n);
        }
        if let Some(f) = self.scale {
            if !(f > 0.0 && f.is_finite()) {
                return Err("scale must be a positive number".into());
            }
            script = script.scaled(f);
        }
        Ok(script)
    }
}

/// Where and how to run: `sinar run`'s `-o`, `--environments`, `--jobs`, `--resume` and
/// `--no-pictures`.
pub fn run_options(
    out_dir: PathBuf,
    environments_dir: PathBuf,
    jobs: usize,
    resume: bool,
    pictures: bool,
) -> RunOptions {
    RunOptions {
        out_dir,
        environments_dir,
        jobs,
        resume,
        quiet: true,
        pictures,
    }
}

/// Runs every replicate and writes every output, as `sinar run` does; returns the runs'
/// summaries and the experiment's directory.
pub fn run_experiment(
    script: &Script,
    options: &RunOptions,
) -> Result<(Vec<RunSummary>, PathBuf), String> {
    let all: Vec<usize> = (0..script.replicates).collect();
    let runs = run_some(script, options, &all)?;
    let dir = write_experiment(script, &runs, &options.out_dir)?;
    Ok((runs, dir))
}

/// Runs one replicate into `options.out_dir/<experiment>/run-NNN/`; writes no experiment
/// summary.
pub fn run_replicate(
    script: &Script,
    options: &RunOptions,
    replicate: usize,
) -> Result<RunSummary, String> {
    if replicate >= script.replicates {
        return Err(format!(
            "replicate {replicate} is not in {} (it has {})",
            script.name, script.replicates
        ));
    }
    Ok(run_some(script, options, &[replicate])?.remove(0))
}

fn run_some(
    script: &Script,
    options: &RunOptions,
    replicates: &[usize],
) -> Result<Vec<RunSummary>, String> {
    let results = run_replicates(script, options, replicates)
        .map_err(|e| format!("running {}: {}", script.name, chain(&e)))?;
    Ok(results.into_iter().map(|(summary, _)| summary).collect())
}

/// Writes the experiment's `summary.md`, `summary.csv` and `summary.json` from its runs'
/// summaries (in replicate order) into `out_dir/<experiment>/`, which it returns.
pub fn write_experiment(
    script: &Script,
    runs: &[RunSummary],
    out_dir: &Path,
) -> Result<PathBuf, String> {
    let dir = out_dir.join(&script.name);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    ExperimentSummary::from_script(script, runs)
        .write_all(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?;
    Ok(dir)
}

/// One row of the metrics table: a run's figures in one phase.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricRow {
    /// The experiment's name.
    pub experiment: String,
    /// The run's directory name (`run-007`).
    pub run: String,
    /// The replicate's index, from 0.
    pub replicate: usize,
    /// The experiment seed.
    pub seed: u64,
    /// The phase's name.
    pub phase: String,
    /// The figures of `sinar sweep`'s `results.csv`, by name, in its order.
    pub values: Vec<(String, f64)>,
}

/// The metrics table of some runs: one row per run and phase.
pub fn metric_rows(runs: &[RunSummary]) -> Vec<MetricRow> {
    runs.iter()
        .flat_map(|run| {
            run.phases.iter().map(move |phase| MetricRow {
                experiment: run.experiment.clone(),
                run: run.run.clone(),
                replicate: run.replicate,
                seed: run.seed,
                phase: phase.phase.clone(),
                values: run_metric_values(run, &phase.phase),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn environments() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments")
    }

    const SCRIPT: &str = r#"
name = "tiny"
seed = 5
replicates = 2
variant = "full"
[[phase]]
name = "train"
environment = "simple.toml"
iterations = 300
start_poses = ["centre"]
"#;

    #[test]
    fn replicates_one_at_a_time_write_what_a_whole_run_writes() {
        let root = std::env::temp_dir().join(format!("sinar-py-lab-{}", std::process::id()));
        let spec = ScriptSpec {
            script: SCRIPT.into(),
            ..ScriptSpec::default()
        };
        let script = spec.load().unwrap();
        let whole = run_options(root.join("whole"), environments(), 2, false, false);
        let (runs, dir) = run_experiment(&script, &whole).unwrap();
        assert_eq!(runs.len(), 2);
        let apart = run_options(root.join("apart"), environments(), 1, false, false);
        let mut pieces = Vec::new();
        for r in [1, 0] {
            pieces.push(run_replicate(&script, &apart, r).unwrap());
        }
        pieces.reverse();
        let apart_dir = write_experiment(&script, &pieces, &apart.out_dir).unwrap();
        for file in [
            "summary.json",
            "summary.csv",
            "summary.md",
            "run-001/events.csv",
        ] {
            assert_eq!(
                std::fs::read(dir.join(file)).unwrap(),
                std::fs::read(apart_dir.join(file)).unwrap(),
                "{file}"
            );
        }
        let rows = metric_rows(&runs);
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1].run, "run-001");
        assert_eq!(rows[0].values[0].0, "collisions");
        assert!(run_replicate(&script, &apart, 2).is_err());
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn bad_scripts_are_reported_as_the_cli_reports_them() {
        let spec = ScriptSpec {
            script: "name = \"x\"\nseed = \"one\"\n".into(),
            ..ScriptSpec::default()
        };
        let err = spec.load().unwrap_err();
        assert!(err.contains("<string>:2"), "{err}");
        let spec = ScriptSpec {
            script: SCRIPT.into(),
            replicates: Some(0),
            ..ScriptSpec::default()
        };
        assert_eq!(
            spec.load().unwrap_err(),
            "replicates must lie in [1, 100000]"
        );
        let spec = ScriptSpec {
            script: SCRIPT.into(),
            iterations: Some(u64::MAX),
            ..ScriptSpec::default()
        };
        assert_eq!(
            spec.load().unwrap_err(),
            "iterations must lie in [1, 1000000000000]"
        );
    }
}

/// `sinar sweep`'s options, as plain data (a Ray task receives them).
#[derive(Clone, Debug)]
pub struct SweepSpec {
    /// The sweep file.
    pub sweep: PathBuf,
    /// Outputs go to `out_dir/<sweep>/` (`-o`).
    pub out_dir: PathBuf,
    /// Where environment files named by scripts are looked for after the script's own folder.
    pub environments_dir: PathBuf,
    /// Replicates run at once (0: one per core).
    pub jobs: usize,
    /// Keep the runs an earlier invocation finished, after checking their settings.
    pub resume: bool,
    /// Draw each run's pictures.
    pub pictures: bool,
    /// `--replicates`: replicates per condition in place of the sweep's, at least 1.
    pub replicates: Option<usize>,
    /// `--scale`: a positive factor on every phase's length.
    pub scale: Option<f64>,
}

/// Runs shard `index` of `count` of a sweep (the whole of it with 0 of 1) into
/// `out_dir/<sweep>/`, as `sinar sweep --shard index/count` does; returns that folder.
pub fn run_sweep_shard(spec: &SweepSpec, index: usize, count: usize) -> Result<PathBuf, String> {
    use sinar_lab::sweep::materialise::Lengths;
    use sinar_lab::sweep::{Shard, Sweep, SweepOptions, run_sweep};
    if count == 0 || index >= count {
        return Err(format!(
            "shard {index}/{count}: a shard is I/N with 0 <= I < N"
        ));
    }
    if spec.replicates == Some(0) {
        return Err("replicates must be at least 1".into());
    }
    if let Some(f) = spec.scale
        && !(f > 0.0 && f.is_finite())
    {
        return Err("scale must be a positive number".into());
    }
    let sweep =
        Sweep::load(&spec.sweep).map_err(|e| format!("invalid sweep file: {}", chain(&e)))?;
    let options = SweepOptions {
        out_dir: spec.out_dir.clone(),
        environments_dir: spec.environments_dir.clone(),
        jobs: spec.jobs,
        resume: spec.resume,
        quiet: true,
        pictures: spec.pictures,
        lengths: Lengths {
            replicates: spec.replicates,
            scale: spec.scale,
        },
        shard: Shard { index, count },
    };
    run_sweep(&sweep, &options)
        .map(|outcome| outcome.dir)
        .map_err(|e| format!("running {}: {}", sweep.name, chain(&e)))
}

/// Joins shards' output folders into `out_dir/<sweep>/` as `sinar merge` does; returns the
/// joined sweeps' folders.
pub fn merge_shards(out_dir: &Path, sources: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    sinar_lab::sweep::merge(out_dir, sources)
        .map(|merged| merged.into_iter().map(|m| m.dir).collect())
        .map_err(|e| format!("merging sweep shards: {}", chain(&e)))
}
