//! `sinar gui [ENV]`: the desktop app (editor, live simulation, controller panel).

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Environment file (TOML) to open; an empty room without one.
    pub env: Option<PathBuf>,
    /// Experiment script to watch (replicate 0, phase by phase).
    #[arg(long)]
    pub script: Option<PathBuf>,
    /// Start the simulation at once, at full speed.
    #[arg(long)]
    pub run: bool,
    /// Close the window after this many seconds (screenshots, measurements).
    #[arg(long)]
    pub exit_after: Option<f64>,
    /// Print frame-time statistics of the running simulation on exit.
    #[arg(long)]
    pub frame_stats: bool,
    /// With --exit-after: save a screenshot of the window (PNG) just before closing.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Where script phases look for environments.
    #[arg(long, default_value = "environments")]
    pub environments_dir: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    sinar_gui::run_native(sinar_gui::Options {
        environment: args.env,
        script: args.script,
        run: args.run,
        exit_after: args.exit_after,
        frame_stats: args.frame_stats,
        environments_dir: args.environments_dir,
        screenshot: args.screenshot,
    })
}
