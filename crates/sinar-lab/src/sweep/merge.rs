//! `sinar merge`: joins the directories of a sweep's shards into one, as if it had run whole.
//!
//! The shards must come from the same design: their `design.json`, materialised scripts and
//! environments must be byte-identical. Each finished run is copied (its `summary.json` last,
//! so an interrupted merge can be repeated); a run found in several shards must have the same
//! `summary.json` everywhere. The reports are then written from the joined runs with the code a
//! whole sweep uses, so the result is byte-identical to an unsharded run.

use super::design::{DesignRecord, ENVIRONMENTS_DIR};
use super::error::{SweepError, io_error};
use super::materialise::script_path;
use super::report::{ReportOutcome, write_reports};
use super::run::read_design;
use crate::atomic::write_atomic;
use sinar_script::script::Script;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a merge did, per sweep.
#[derive(Debug)]
pub struct MergeOutcome {
    /// The sweep's name.
    pub sweep: String,
    /// The joined sweep's directory, `out_dir/<sweep>/`.
    pub dir: PathBuf,
    /// Shard directories joined.
    pub shards: usize,
    /// What the reports of the joined sweep found.
    pub report: ReportOutcome,
}

/// Joins the sweeps found in `sources` (each a shard's `-o` directory, or a sweep directory
/// itself) into `out_dir/<sweep>/`. Fails, after merging what is there, if a run is missing.
pub fn merge(out_dir: &Path, sources: &[PathBuf]) -> Result<Vec<MergeOutcome>, SweepError> {
    let mut by_sweep: BTreeMap<String, Vec<PathBuf>> = BTreeMap::new();
    for source in sources {
        let found = sweep_dirs(source)?;
        if found.is_empty() {
            return Err(SweepError::Mismatch(format!(
                "{}: no sweep here (no design.json in it or in its folders)",
                source.display()
            )));
        }
        for dir in found {
            let design = read_design(&dir)?;
            by_sweep.entry(design.sweep).or_default().push(dir);
        }
    }
    let mut outcomes = Vec::new();
    let mut missing = Vec::new();
    for (sweep, dirs) in by_sweep {
        let dest = out_dir.join(&sweep);
        let design = read_design(&dirs[0])?;
        copy_design(&design, &dirs, &dest)?;
        missing.extend(copy_runs(&design, &dirs, &dest)?);
        let report = write_reports(&dest, &design)?;
        outcomes.push(MergeOutcome {
            sweep,
            dir: dest,
            shards: dirs.len(),
            report,
        });
    }
    if !missing.is_empty() {
        return Err(SweepError::Mismatch(format!(
            "{} runs are in none of the shards (a shard not given, or not finished), e.g. {}; the reports cover the others",
            missing.len(),
            missing
                .iter()
                .take(3)
                .map(|p: &PathBuf| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(outcomes)
}

/// `dir` itself if it is a sweep directory, otherwise its sweep subdirectories (sorted).
fn sweep_dirs(dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    if dir.join("design.json").is_file() {
        return Ok(vec![dir.to_path_buf()]);
    }
    let entries = std::fs::read_dir(dir).map_err(io_error(dir))?;
    let mut found: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("design.json").is_file())
        .collect();
    found.sort();
    Ok(found)
}

fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// The design's files (relative paths): design.json, and per condition its scripts and
/// environment files.
fn design_files(design: &DesignRecord, dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let mut files = vec![PathBuf::from("design.json")];
    for condition in &design.conditions {
        for script in &design.scripts {
            files.push(script_path(&condition.name, &script.name));
        }
        let environments = Path::new(&condition.name).join(ENVIRONMENTS_DIR);
        let listing = std::fs::read_dir(dir.join(&environments))
            .map_err(io_error(&dir.join(&environments)))?;
        let mut names: Vec<PathBuf> = listing
            .flatten()
            .map(|e| e.file_name())
            .filter(|n| !n.to_string_lossy().starts_with('.'))
            .map(|n| environments.join(n))
            .collect();
        names.sort();
        files.extend(names);
    }
    Ok(files)
}

/// Checks that every shard has the same design files and writes them to `dest`.
fn copy_design(design: &DesignRecord, dirs: &[PathBuf], dest: &Path) -> Result<(), SweepError> {
    let files = design_files(design, &dirs[0])?;
    for file in &files {
        let first = read(&dirs[0].join(file))?;
        for other in &dirs[1..] {
            if read(&other.join(file))? != first {
                return Err(SweepError::Mismatch(format!(
                    "{} and {} differ: these are shards of different designs (or different --replicates or --scale)",
                    dirs[0].join(file).display(),
                    other.join(file).display()
                )));
            }
        }
        if !dirs.iter().any(|d| same_dir(d, dest)) {
            let path = dest.join(file);
            write_atomic(&path, &first).map_err(io_error(&path))?;
        }
    }
    Ok(())
}

fn read(path: &Path) -> Result<Vec<u8>, SweepError> {
    std::fs::read(path).map_err(io_error(path))
}

/// Copies every finished run to `dest`; returns the runs no shard has.
fn copy_runs(
    design: &DesignRecord,
    dirs: &[PathBuf],
    dest: &Path,
) -> Result<Vec<PathBuf>, SweepError> {
    let mut missing = Vec::new();
    for condition in &design.conditions {
        for script in &design.scripts {
            let loaded = Script::load(&dest.join(script_path(&condition.name, &script.name)))?;
            for replicate in 0..loaded.replicates {
                let run = Path::new(&condition.name)
                    .join(&script.name)
                    .join(Script::run_name(replicate));
                let holders: Vec<&PathBuf> = dirs
                    .iter()
                    .filter(|d| d.join(&run).join("summary.json").is_file())
                    .collect();
                let Some(first) = holders.first() else {
                    missing.push(run);
                    continue;
                };
                let summary = read(&first.join(&run).join("summary.json"))?;
                for other in &holders[1..] {
                    if read(&other.join(&run).join("summary.json"))? != summary {
                        return Err(SweepError::Mismatch(format!(
                            "{} differs between {} and {}: the shards were not made by the same program",
                            run.display(),
                            first.display(),
                            other.display()
                        )));
                    }
                }
                if !same_dir(first, dest) {
                    copy_run(&first.join(&run), &dest.join(&run))?;
                }
            }
        }
    }
    Ok(missing)
}

/// Copies a run directory's files, `summary.json` last (it marks the run finished).
fn copy_run(from: &Path, to: &Path) -> Result<(), SweepError> {
    let entries = std::fs::read_dir(from).map_err(io_error(from))?;
    let mut names: Vec<std::ffi::OsString> = entries
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name())
        .filter(|n| !n.to_string_lossy().starts_with('.') && n != "summary.json")
        .collect();
    names.sort();
    names.push("summary.json".into());
    for name in names {
        let bytes = read(&from.join(&name))?;
        let path = to.join(&name);
        write_atomic(&path, &bytes).map_err(io_error(&path))?;
    }
    Ok(())
}
