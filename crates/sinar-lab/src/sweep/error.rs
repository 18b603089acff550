//! Why a sweep could not be loaded, run or merged: the one error type of every sweep module.

use std::path::PathBuf;

/// Why a sweep could not be loaded, run or merged.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The sweep file says something wrong, at a place in it.
    #[error(transparent)]
    Invalid(#[from] toml_locate::LocatedError),
    /// An experiment script of the sweep, or a condition's materialised copy of one, could not
    /// be read or is wrong.
    #[error(transparent)]
    Script(#[from] sinar_script::script::ScriptError),
    /// A replicate of one condition could not be run.
    #[error("{context}: {error}")]
    Run {
        /// The sweep, the condition, the script and the run (`run-003`).
        context: String,
        /// Why the run failed.
        error: crate::runner::RunError,
    },
    /// A file of the sweep could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error of the read or the write.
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
