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
    /// Print frame-time statistics: while running, a line every 250,000 iterations and the
    /// frames of each zoom; on exit, a summary of the running frames.
    #[arg(long)]
    pub frame_stats: bool,
    /// With --exit-after: save a screenshot of the window (PNG) just before closing.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Where script phases look for environments.
    #[arg(long, default_value = "environments")]
    pub environments_dir: PathBuf,
    /// Listen for remote controllers (`sinar connect ADDR`) on this address, e.g. 127.0.0.1:7878;
    /// each drives the first robot without a remote controller.
    #[arg(long, value_name = "ADDR")]
    pub listen: Option<String>,
    /// Run ENV (default environments/diverse.toml) at full speed, measure redraws per second
    /// and per-frame work for this many seconds after a 2 s warm-up, print them and close.
    #[arg(long, value_name = "SECONDS")]
    pub measure_fps: Option<f64>,
    /// The window's size in points, WIDTHxHEIGHT (default 1400x900).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub window_size: Option<[f32; 2]>,
}

fn parse_size(text: &str) -> Result<[f32; 2], String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}`: expected WIDTHxHEIGHT, e.g. 1400x900"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| (200.0..=10000.0).contains(v))
            .ok_or_else(|| format!("`{text}`: sizes are numbers from 200 to 10000"))
    };
    Ok([parse(w)?, parse(h)?])
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let environment = match (args.env, args.measure_fps) {
        (None, Some(_)) if args.script.is_none() => {
            Some(PathBuf::from("environments/diverse.toml"))
        }
        (env, _) => env,
    };
    // A file the editor cannot open at all is said here, before a window opens on an empty
    // room; one with problems of placement only opens, the problem shown in the editor.
    if let Some(path) = &environment {
        sinar_gui::doc::Doc::open(path).map_err(anyhow::Error::msg)?;
    }
    sinar_gui::run_native(sinar_gui::Options {
        environment,
        script: args.script,
        run: args.run,
        exit_after: args.exit_after,
        frame_stats: args.frame_stats,
        environments_dir: args.environments_dir,
        screenshot: args.screenshot,
        listen: args.listen,
        window_size: args.window_size,
        measure_fps: args.measure_fps,
        recent_files: sinar_gui::recent::default_store(),
    })
}
