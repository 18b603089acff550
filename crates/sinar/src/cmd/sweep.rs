//! `sinar sweep`: a design of conditions over experiment scripts and replicates, in parallel,
//! resumable and shardable, with results.csv, sweep.md and box plots.

use anyhow::{Context, Result};
use sinar_lab::sweep::materialise::Lengths;
use sinar_lab::sweep::{Shard, Sweep, SweepOptions, run_sweep};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Sweep file (TOML, see docs/experiments.md, "Sweeps").
    pub sweep: PathBuf,
    /// Output directory; results go to DIR/<sweep>/.
    #[arg(short, long, default_value = "out")]
    pub out: PathBuf,
    /// Replicates of every script (over the sweep's and the scripts' own).
    #[arg(long)]
    pub replicates: Option<usize>,
    /// Multiply every phase's iterations by this factor (e.g. 0.1 for a quick look).
    #[arg(long)]
    pub scale: Option<f64>,
    /// Runs at once (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Keep the runs an interrupted invocation finished; compute only the rest.
    #[arg(long)]
    pub resume: bool,
    /// Run only the units whose index is I modulo N (0 <= I < N); join the shards with `sinar merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Where environment files are looked for after each script's folder.
    #[arg(long)]
    pub environments: Option<PathBuf>,
    /// Skip each run's final.png and learning.png (the sweep's box plots are still drawn).
    #[arg(long)]
    pub no_pictures: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn run(args: Args) -> Result<()> {
    if let Some(n) = args.replicates {
        anyhow::ensure!(n >= 1, "--replicates must be at least 1");
    }
    if let Some(f) = args.scale {
        anyhow::ensure!(
            f > 0.0 && f.is_finite(),
            "--scale must be a positive number"
        );
    }
    let sweep = Sweep::load(&args.sweep).context("invalid sweep file")?;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let options = SweepOptions {
        out_dir: args.out,
        environments_dir: args
            .environments
            .unwrap_or_else(super::run::default_environments),
        jobs: args.jobs,
        resume: args.resume,
        quiet: args.quiet,
        pictures: !args.no_pictures,
        lengths: Lengths {
            replicates: args.replicates,
            scale: args.scale,
        },
        shard,
    };
    if !args.quiet {
        eprintln!(
            "{}: {} conditions x {} scripts{}",
            sweep.name,
            sweep.conditions.len(),
            sweep.scripts.len(),
            if shard == Shard::ALL {
                String::new()
            } else {
                format!(", shard {shard}")
            }
        );
    }
    let outcome = run_sweep(&sweep, &options).with_context(|| format!("sweep {}", sweep.name))?;
    if !args.quiet {
        eprintln!(
            "done in {:.1} s: {} of {} runs in this shard{}; {}/sweep.md and results.csv cover {} of {} runs",
            outcome.wall_seconds,
            outcome.shard_units,
            outcome.units,
            if outcome.resumed > 0 {
                format!(" ({} resumed)", outcome.resumed)
            } else {
                String::new()
            },
            outcome.dir.display(),
            outcome.report.finished,
            outcome.report.units
        );
    }
    Ok(())
}
