//! `sinar merge`: joins the output directories of a sweep's shards, byte-identical to a whole run.

use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Where the joined sweep goes (OUT/<sweep>/).
    pub out: PathBuf,
    /// The shards' output directories (their `-o`), or their sweep directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn run(args: Args) -> Result<()> {
    let outcomes =
        sinar_lab::sweep::merge(&args.out, &args.dirs).context("merging sweep shards")?;
    if !args.quiet {
        for o in outcomes {
            eprintln!(
                "{}: {} directories joined into {}, {} of {} runs",
                o.sweep,
                o.shards,
                o.dir.display(),
                o.report.finished,
                o.report.units
            );
        }
    }
    Ok(())
}
