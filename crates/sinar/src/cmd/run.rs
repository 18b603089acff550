//! `sinar run`: an experiment script's replicates in parallel, with every output file.

use anyhow::{Context, Result};
use sinar_lab::runner::{RunOptions, run_experiment};
use sinar_script::script::{MAX_ITERATIONS, MAX_REPLICATES, Script};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The embedded default experiment: Table 4.1 (learning by punishment in the corridor).
const DEFAULT_SCRIPT: &str = include_str!("../../../../experiments/table-4.1.toml");
/// The default experiment's shortening, so that a newcomer sees a result in about a minute:
/// full-length runs, fewer of them.
const DEFAULT_REPLICATES: usize = 16;

#[derive(clap::Args)]
pub struct Args {
    /// Experiment script (TOML, see docs/experiments.md). Without one: the embedded default,
    /// Table 4.1 with 16 of its 30 runs of 150,000 iterations.
    pub script: Option<PathBuf>,
    /// Output directory; results go to DIR/<experiment>/.
    #[arg(short, long, default_value = "out")]
    pub out: PathBuf,
    /// Override the number of replicates.
    #[arg(long)]
    pub replicates: Option<usize>,
    /// Set every phase to this many iterations.
    #[arg(long)]
    pub iterations: Option<u64>,
    /// Multiply every phase's iterations by this factor (e.g. 0.1 for a quick look).
    #[arg(long)]
    pub scale: Option<f64>,
    /// Replicates run at once (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Keep the runs an interrupted invocation finished; compute only the rest. A run made with
    /// other settings (scale, iterations, seed, script...) is refused, not mixed in.
    #[arg(long)]
    pub resume: bool,
    /// Where environment files are looked for after the script's folder.
    #[arg(long)]
    pub environments: Option<PathBuf>,
    /// Skip final.png and learning.png.
    #[arg(long)]
    pub no_pictures: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The bundled `environments/` folder: the working directory's, or the one of this source tree.
pub fn default_environments() -> PathBuf {
    let here = Path::new("environments");
    if here.is_dir() {
        return here.to_path_buf();
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../environments")
}

/// Loads the script named on the command line (or the embedded default) with the CLI's overrides.
pub fn load_script(args: &Args) -> Result<Script> {
    let mut script = match &args.script {
        Some(path) => Script::load(path)?,
        None => Script::from_str(DEFAULT_SCRIPT, Path::new("<embedded table-4.1.toml>"))?
            .with_replicates(DEFAULT_REPLICATES),
    };
    if let Some(n) = args.replicates {
        anyhow::ensure!(
            (1..=MAX_REPLICATES).contains(&n),
            "--replicates must lie in [1, {MAX_REPLICATES}]"
        );
        script = script.with_replicates(n);
    }
    if let Some(n) = args.iterations {
        anyhow::ensure!(
            (1..=MAX_ITERATIONS).contains(&n),
            "--iterations must lie in [1, {MAX_ITERATIONS}]"
        );
        script = script.with_iterations(n);
    }
    if let Some(f) = args.scale {
        anyhow::ensure!(
            f > 0.0 && f.is_finite(),
            "--scale must be a positive number"
        );
        script = script.scaled(f);
    }
    Ok(script)
}

pub fn run(args: Args) -> Result<()> {
    let script = load_script(&args)?;
    let options = RunOptions {
        out_dir: args.out.clone(),
        environments_dir: args
            .environments
            .clone()
            .unwrap_or_else(default_environments),
        jobs: args.jobs,
        resume: args.resume,
        quiet: args.quiet,
        pictures: !args.no_pictures,
    };
    if !args.quiet {
        eprintln!(
            "{}: {} replicates x {} iterations ({} controller variant)",
            script.name,
            script.replicates,
            script.total_iterations(),
            script.variant
        );
    }
    let outcome =
        run_experiment(&script, &options).with_context(|| format!("running {}", script.name))?;
    writeln!(std::io::stdout(), "{}", outcome.summary.to_markdown())?;
    if !args.quiet {
        let first = outcome.dir.join(Script::run_name(0));
        eprintln!(
            "done in {:.1} s{}; summaries in {}/summary.md, pictures in {}/final.png and learning.png (one folder per run)",
            outcome.wall_seconds,
            if outcome.resumed > 0 {
                format!(" ({} runs resumed)", outcome.resumed)
            } else {
                String::new()
            },
            outcome.dir.display(),
            first.display()
        );
    }
    Ok(())
}
