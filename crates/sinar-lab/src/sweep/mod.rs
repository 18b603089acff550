//! Sweeps: one design of conditions (controller parameters, readings, environments) run over
//! experiment scripts and replicates, with one tidy table, a ranked report and box plots.
//!
//! A sweep file (docs/experiments.md, "Sweeps") lists conditions and factorial axes. Each
//! condition is *materialised* as concrete experiment scripts and environment files in the
//! output directory, which the ordinary runner then runs: `sinar run` on a materialised script
//! gives the same runs. Every condition keeps each script's seed, so replicate r of every
//! condition starts from the same seeds and poses (a paired design).
//!
//! Modules by job: [`design`] parses and expands the sweep file, [`materialise`] writes the
//! conditions' scripts and environments, [`run`] runs a sweep or a shard of it, [`merge`] joins
//! shards, [`report`] writes `results.csv` and `sweep.md`, [`plot`] the box plots.

pub mod design;
mod locate;
pub mod materialise;
pub mod merge;
pub mod plot;
pub mod report;
pub mod run;

pub use design::{Condition, Settings, Sweep};
pub use merge::merge;
pub use run::{Shard, SweepOptions, run_sweep};

use std::path::PathBuf;

/// Why a sweep could not be loaded, run or merged.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{}:{line}:{column}: field `{field}`: {message}", file.display())]
    Invalid {
        file: PathBuf,
        line: usize,
        column: usize,
        field: String,
        message: String,
    },
    #[error(transparent)]
    Script(#[from] crate::script::ScriptError),
    #[error("{context}: {error}")]
    Run {
        context: String,
        error: crate::runner::RunError,
    },
    #[error("{}: {error}", path.display())]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    /// Output directories that do not fit together (a changed design, shards of other sweeps).
    #[error("{0}")]
    Mismatch(String),
}

/// An I/O error naming its path.
pub(crate) fn io_error(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> SweepError + '_ {
    move |error| SweepError::Io {
        path: path.to_path_buf(),
        error,
    }
}
