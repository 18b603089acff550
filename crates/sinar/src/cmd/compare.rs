//! `sinar compare`: two experiments side by side, with a Mann-Whitney U test per metric.

use anyhow::{Context, Result};
use sinar_lab::summary::{ExperimentSummary, compare};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The first experiment's output directory (or its summary.json).
    pub a: PathBuf,
    /// The second experiment's output directory (or its summary.json).
    pub b: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let a = ExperimentSummary::read(&args.a)
        .with_context(|| format!("reading {}", args.a.display()))?;
    let b = ExperimentSummary::read(&args.b)
        .with_context(|| format!("reading {}", args.b.display()))?;
    writeln!(std::io::stdout(), "{}", compare(&a, &b))?;
    Ok(())
}
