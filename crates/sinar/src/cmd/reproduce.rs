//! `sinar reproduce`: every experiment of the thesis, and the report beside its tables.

use anyhow::{Context, Result};
use sinar_lab::across_rooms::RoomOptions;
use sinar_lab::reproduce::{ReproduceOptions, reproduce};
use sinar_lab::runner::RunOptions;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Multiply every phase's iterations by this factor (F < 1 for a quick look).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Output directory for the runs.
    #[arg(short, long, default_value = "out/reproduce")]
    pub out: PathBuf,
    /// Where the report is written; its pictures go to a folder of the same name beside it.
    #[arg(long, default_value = "docs/reproduction.md")]
    pub report: PathBuf,
    /// The folder of experiment scripts.
    #[arg(long, default_value = "experiments")]
    pub experiments: PathBuf,
    /// Where environment files are looked for after each script's folder.
    #[arg(long)]
    pub environments: Option<PathBuf>,
    /// Replicates run at once (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Keep runs an interrupted invocation finished (refused if made with other settings).
    #[arg(long)]
    pub resume: bool,
    /// Only these experiments (names as in experiments/, e.g. table-4.1); all by default.
    #[arg(long)]
    pub only: Vec<String>,
    /// Also run every experiment in N rooms of each family drawn from the text (`sinar rooms`),
    /// and report each claim's share of rooms and each table's spread across them.
    #[arg(long, value_name = "N")]
    pub rooms: Option<usize>,
    /// The room families' seed for `--rooms` (the calibration study trains on seed 1).
    #[arg(long, default_value_t = 2, value_name = "S")]
    pub rooms_seed: u64,
    /// Runs per room and experiment for `--rooms`: the script's first R replicates.
    #[arg(long, default_value_t = 10, value_name = "R")]
    pub room_replicates: usize,
    /// Skip the second pass under the printed readings.
    #[arg(long)]
    pub no_printed: bool,
    /// A TOML file of controller parameter overrides (the keys of docs/model.md) merged into
    /// every script's `[controller]`: the thesis reproduced with a change of one's own.
    #[arg(long, value_name = "FILE")]
    pub controller: Option<PathBuf>,
    /// With `--rooms`: only the runs in the drawn rooms (no bundled-room or printed pass); the
    /// report holds the rooms' section alone.
    #[arg(long, requires = "rooms")]
    pub rooms_only: bool,
    /// No progress bars.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The overrides of `--controller`, checked by the controller's own parameter parser.
fn controller_overrides(path: &std::path::Path) -> Result<toml::Table> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the file", path.display()))?;
    conar::ConarParams::from_toml_str(&text, &path.display().to_string())
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    text.parse::<toml::Table>()
        .with_context(|| format!("{}: not a TOML table", path.display()))
}

pub fn run(args: Args) -> Result<()> {
    anyhow::ensure!(
        args.scale > 0.0 && args.scale.is_finite(),
        "--scale must be a positive number"
    );
    anyhow::ensure!(
        args.rooms != Some(0) && args.room_replicates > 0,
        "--rooms and --room-replicates must be at least 1"
    );
    let command = std::env::args()
        .map(|a| if a.contains(' ') { format!("{a:?}") } else { a })
        .collect::<Vec<_>>();
    let command = format!("sinar {}", command[1..].join(" "));
    let options = ReproduceOptions {
        run: RunOptions {
            out_dir: args.out,
            environments_dir: args
                .environments
                .unwrap_or_else(super::run::default_environments),
            jobs: args.jobs,
            resume: args.resume,
            quiet: args.quiet,
            pictures: true,
        },
        experiments_dir: args.experiments,
        scale: args.scale,
        report: args.report.clone(),
        command,
        only: args.only,
        rooms: args.rooms.map(|count| RoomOptions {
            count,
            seed: args.rooms_seed,
            replicates: args.room_replicates,
        }),
        printed: !args.no_printed,
        controller: match &args.controller {
            Some(path) => controller_overrides(path)?,
            None => toml::Table::new(),
        },
        rooms_only: args.rooms_only,
    };
    let done = reproduce(&options).context("reproducing the thesis")?;
    let defaults: Vec<_> = done.iter().collect();
    for v in sinar_lab::verdicts::verdicts(&defaults) {
        let mark = match v.holds {
            Some(true) => "holds",
            Some(false) => "DOES NOT HOLD",
            None => "not checked",
        };
        writeln!(std::io::stdout(), "{mark}: {} ({})", v.claim, v.evidence)?;
    }
    eprintln!("report written to {}", args.report.display());
    Ok(())
}
