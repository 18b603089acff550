//! The progress bar of a long command (`sinar run`, `sinar sweep`, `sinar serve`), one style for
//! all of them: hidden under `--quiet`, counting iterations or whole runs.

use indicatif::{ProgressBar, ProgressStyle};

/// What a bar counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Counting {
    /// Iterations of the world, with their rate.
    Iterations,
    /// Whole runs (a sweep's replicates).
    Runs,
}

/// A bar named `name` to `total`, or a hidden one when `quiet`.
pub fn bar(name: &str, total: u64, counting: Counting, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let template = match counting {
        Counting::Iterations => {
            "{prefix:>12} [{bar:30}] {percent:>3}% {human_pos}/{human_len} it · {per_sec} · ETA {eta}"
        }
        Counting::Runs => "{prefix:>12} [{bar:30}] {pos}/{len} runs · ETA {eta}",
    };
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(template)
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix(name.to_string());
    bar
}
