//! Why a family could not be read or a room not be drawn or written.

/// Why a family could not be read or a room not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum RoomsError {
    /// A family file could not be read, or a room or a contact sheet not written.
    #[error("{path}: {message}")]
    Io {
        /// The file read or written.
        path: String,
        /// What failed, with the system's error.
        message: String,
    },
    /// The family file says something wrong, at a place in it.
    #[error(transparent)]
    Spec(#[from] toml_locate::LocatedError),
    /// Every attempt at a room drew an invalid or unplayable one.
    #[error(
        "family {family:?}, seed {seed}, index {index}: no valid and playable room in {attempts} attempts (the last one: {last})"
    )]
    Exhausted {
        /// The family's name.
        family: String,
        /// The seed of the family's rooms.
        seed: u64,
        /// The room's index within the family.
        index: usize,
        /// Attempts made.
        attempts: usize,
        /// Why the last attempt was refused.
        last: String,
    },
    /// A family name that is none of the bundled families; the name given.
    #[error("unknown family {0:?}: use rich, corridor, simple, maze, dynamic or multi")]
    UnknownFamily(String),
    /// The contact sheet could not be drawn or encoded; why.
    #[error("cannot draw the contact sheet: {0}")]
    Render(String),
}
