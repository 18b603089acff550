//! Why a sweep could not be loaded, run or merged: the one error type of every sweep module.

use std::path::PathBuf;

/// Why a sweep could not be loaded, run or merged.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The sweep file says something wrong, at a place in it.
    #[error(transparent)]
    Invalid(#[from] toml_locate::LocatedError),
    #[error(transparent)]
    Script(#[from] sinar_script::script::ScriptError),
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
