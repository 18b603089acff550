//! Running a sweep, or one shard of it: materialise every condition, check every script before
//! the first run, run the shard's units in parallel with the ordinary runner, write the reports.
//!
//! A unit is one (condition, script, replicate). Units are numbered conditions first, then
//! scripts, then replicates, and shard `I/N` runs the units whose number is I modulo N, so a
//! job array spreads a sweep over machines and `sinar merge` joins the shards.

use super::design::{DesignRecord, Sweep};
use super::error::{SweepError, io_error};
use super::materialise::{File, Lengths, materialise, script_path};
use super::report::{ReportOutcome, write_reports};
use crate::atomic::write_atomic;
use crate::progress::{self, Counting};
use crate::runner::{RunOptions, check_experiment, run_replicates};
use sinar_script::script::Script;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A slice of a sweep: the units whose index is `index` modulo `count` (0 ≤ index < count).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, from 0.
    pub index: usize,
    /// Slices the sweep is cut into, at least 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether unit `unit` (its index in [`units`]) belongs to this shard.
    pub fn contains(&self, unit: usize) -> bool {
        unit % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N` with 0 ≤ I < N, e.g. `0/3`, `1/3`, `2/3` (a Slurm array `--array=0-2`).
    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || format!("`{text}`: a shard is I/N with 0 <= I < N, e.g. 0/3");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Outputs go to `out_dir/<sweep>/`.
    pub out_dir: PathBuf,
    /// Where the scripts' environment files are looked for after each script's folder.
    pub environments_dir: PathBuf,
    /// Runs at once (0: one per core).
    pub jobs: usize,
    /// Keep finished runs; compute only the rest.
    pub resume: bool,
    /// No progress bar.
    pub quiet: bool,
    /// Each run's `final.png` and `learning.png` (the sweep's own plots are always drawn).
    pub pictures: bool,
    /// What the command line changes in every script (`--replicates`, `--scale`).
    pub lengths: Lengths,
    /// The slice of the design to run ([`Shard::ALL`] for all of it).
    pub shard: Shard,
}

/// One run of the design.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    /// The condition's index in the design.
    pub condition: usize,
    /// The script's index in the sweep.
    pub script: usize,
    /// The replicate, from 0.
    pub replicate: usize,
}

/// Every unit of a design, in the order shards slice: conditions, then scripts, then replicates.
pub fn units(replicates: &[Vec<usize>]) -> Vec<Unit> {
    let mut all = Vec::new();
    for (condition, per_script) in replicates.iter().enumerate() {
        for (script, &n) in per_script.iter().enumerate() {
            all.extend((0..n).map(|replicate| Unit {
                condition,
                script,
                replicate,
            }));
        }
    }
    all
}

/// What a sweep (or shard) did.
#[derive(Debug)]
pub struct SweepOutcome {
    /// The sweep's output directory, `out_dir/<sweep>/`.
    pub dir: PathBuf,
    /// Units of the whole design.
    pub units: usize,
    /// Units of this shard.
    pub shard_units: usize,
    /// Of those, runs kept from an earlier invocation.
    pub resumed: usize,
    /// What the reports found: the design's units and the runs finished.
    pub report: ReportOutcome,
    /// Wall time of the invocation, seconds.
    pub wall_seconds: f64,
}

/// Runs the shard of `sweep` that `options` names and writes the reports.
pub fn run_sweep(sweep: &Sweep, options: &SweepOptions) -> Result<SweepOutcome, SweepError> {
    let started = std::time::Instant::now();
    let dir = options.out_dir.join(&sweep.name);
    let record = sweep.record();
    let mut files = Vec::new();
    for condition in &sweep.conditions {
        files.extend(materialise(
            sweep,
            condition,
            &options.environments_dir,
            &options.lengths,
        )?);
    }
    files.push(File {
        path: PathBuf::from("design.json"),
        text: record.to_json(),
    });
    if options.resume {
        refuse_changes(&dir, &files)?;
    }
    for file in &files {
        let path = dir.join(&file.path);
        write_atomic(&path, file.text.as_bytes()).map_err(io_error(&path))?;
    }
    let scripts = check_all(sweep, &dir, options)?;
    let replicates: Vec<Vec<usize>> = scripts
        .iter()
        .map(|row| row.iter().map(|s| s.replicates).collect())
        .collect();
    let all = units(&replicates);
    let mine: Vec<Unit> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| options.shard.contains(*i))
        .map(|(_, u)| *u)
        .collect();
    let resumed = run_units(sweep, &dir, &scripts, &mine, options)?;
    let report = write_reports(&dir, &record)?;
    Ok(SweepOutcome {
        dir,
        units: all.len(),
        shard_units: mine.len(),
        resumed,
        report,
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

/// With `--resume`, the design must be the one the kept runs were made with.
fn refuse_changes(dir: &Path, files: &[File]) -> Result<(), SweepError> {
    for file in files {
        let path = dir.join(&file.path);
        if let Ok(old) = std::fs::read_to_string(&path)
            && old != file.text
        {
            return Err(SweepError::Mismatch(format!(
                "{}: the sweep changed since its runs were made (different scripts, settings, --replicates or --scale); run it without --resume or into another directory",
                path.display()
            )));
        }
    }
    Ok(())
}

fn run_options(dir: &Path, condition: &str, options: &SweepOptions, jobs: usize) -> RunOptions {
    RunOptions {
        out_dir: dir.join(condition),
        environments_dir: options.environments_dir.clone(),
        jobs,
        resume: options.resume,
        quiet: true,
        pictures: options.pictures,
    }
}

/// Loads every materialised script and checks it as the runner will, before any run.
fn check_all(
    sweep: &Sweep,
    dir: &Path,
    options: &SweepOptions,
) -> Result<Vec<Vec<Script>>, SweepError> {
    sweep
        .conditions
        .iter()
        .map(|condition| {
            sweep
                .scripts
                .iter()
                .map(|entry| {
                    let path = dir.join(script_path(&condition.name, &entry.script.name));
                    let script = Script::load(&path)?;
                    check_experiment(&script, &run_options(dir, &condition.name, options, 1))
                        .map_err(|e| {
                            sweep.condition_error(
                                condition,
                                format!("with script `{}`: {e}", entry.script.name),
                            )
                        })?;
                    Ok(script)
                })
                .collect()
        })
        .collect()
}

/// Runs the units (each on one thread, `jobs` at once) and returns how many were resumed.
///
/// Plain threads take the units in turn, each running one with the runner's own one-thread
/// pool: a rayon pool around the runner's would let a waiting worker start further units, and so
/// run more than `jobs` at once. After an error no further unit is started.
fn run_units(
    sweep: &Sweep,
    dir: &Path,
    scripts: &[Vec<Script>],
    units: &[Unit],
    options: &SweepOptions,
) -> Result<usize, SweepError> {
    let bar = progress::bar(
        &sweep.name,
        units.len() as u64,
        Counting::Runs,
        options.quiet,
    );
    let threads = match options.jobs {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
    .min(units.len().max(1));
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let run_one = |unit: &Unit| -> Result<bool, SweepError> {
        let condition = &sweep.conditions[unit.condition].name;
        let script = &scripts[unit.condition][unit.script];
        let done = run_replicates(
            script,
            &run_options(dir, condition, options, 1),
            &[unit.replicate],
        )
        .map_err(|error| SweepError::Run {
            context: format!(
                "{}: condition `{condition}`, {}/{}",
                sweep.name,
                script.name,
                Script::run_name(unit.replicate)
            ),
            error,
        })?;
        Ok(done.iter().all(|(_, resumed)| *resumed))
    };
    let outcomes: Vec<Vec<Result<bool, SweepError>>> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    while !failed.load(Ordering::Relaxed) {
                        let Some(unit) = units.get(next.fetch_add(1, Ordering::Relaxed)) else {
                            break;
                        };
                        let outcome = run_one(unit);
                        failed.fetch_or(outcome.is_err(), Ordering::Relaxed);
                        bar.inc(1);
                        mine.push(outcome);
                    }
                    mine
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("a sweep worker panicked"))
            .collect()
    });
    bar.finish_and_clear();
    let mut resumed = 0;
    for outcome in outcomes.into_iter().flatten() {
        resumed += usize::from(outcome?);
    }
    Ok(resumed)
}

/// The design a sweep directory was made with.
pub fn read_design(dir: &Path) -> Result<DesignRecord, SweepError> {
    DesignRecord::read(&dir.join("design.json"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_slice() {
        assert_eq!("1/3".parse::<Shard>(), Ok(Shard { index: 1, count: 3 }));
        for bad in ["3/3", "1", "a/3", "0/0", "-1/2"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        let all = units(&[vec![2, 1], vec![2, 1]]);
        assert_eq!(all.len(), 6);
        assert_eq!(
            all[2],
            Unit {
                condition: 0,
                script: 1,
                replicate: 0
            }
        );
        let shards: Vec<Vec<usize>> = (0..3)
            .map(|i| {
                let s = Shard { index: i, count: 3 };
                (0..all.len()).filter(|u| s.contains(*u)).collect()
            })
            .collect();
        assert_eq!(shards, vec![vec![0, 3], vec![1, 4], vec![2, 5]]);
        assert!((0..6).all(|u| Shard::ALL.contains(u)));
    }
}
