//! Why a family could not be read or a room not be drawn or written.

/// Why a family could not be read or a room not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum RoomsError {
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// The family file says something wrong, at a place in it.
    #[error(transparent)]
    Spec(#[from] toml_locate::LocatedError),
    #[error(
        "family {family:?}, seed {seed}, index {index}: no valid and playable room in {attempts} attempts (the last one: {last})"
    )]
    Exhausted {
        family: String,
        seed: u64,
        index: usize,
        attempts: usize,
        last: String,
    },
    #[error("unknown family {0:?}: use rich, corridor, simple, maze, dynamic or multi")]
    UnknownFamily(String),
    #[error("cannot draw the contact sheet: {0}")]
    Render(String),
}
