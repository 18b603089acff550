//! What `sinar gui` was asked for on the command line.

use std::path::PathBuf;

/// Options from the command line.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// The environment file to open.
    pub environment: Option<PathBuf>,
    /// The experiment script to load.
    pub script: Option<PathBuf>,
    /// Start the simulation at once.
    pub run: bool,
    /// Close the window after this many seconds (for screenshots and measurements).
    pub exit_after: Option<f64>,
    /// Print frame statistics on exit.
    pub frame_stats: bool,
    /// Directory of the repository's environments (to resolve script phases).
    pub environments_dir: PathBuf,
    /// At `exit_after`, save a screenshot of the window here (PNG), then close.
    pub screenshot: Option<PathBuf>,
    /// Listen for remote controllers on this address from the start (`127.0.0.1:7878`).
    pub listen: Option<String>,
    /// The window's inner size in points (default 1400 × 900).
    pub window_size: Option<[f32; 2]>,
    /// Measure redraws per second at full speed for this many seconds (after a 2 s warm-up),
    /// print the figures and close (`sinar gui --measure-fps`).
    pub measure_fps: Option<f64>,
    /// The file the recent-files list is kept in (`recent::default_store()` for `sinar gui`);
    /// none: the list is not kept beyond the session.
    pub recent_files: Option<PathBuf>,
}
