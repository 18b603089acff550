//! Saving and loading a controller's whole state (appendix B.2: "the script tells CONAR to save
//! its state when each simulation is finished").
//!
//! The file is JSON with a format tag and a version. Everything that influences future steps is
//! saved, the random generator's position included, and floats round-trip exactly, so a
//! controller saved and loaded continues bit-identically to one that never was.

use crate::controller::Conar;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The format tag written in every state file.
pub const STATE_FORMAT: &str = "conar-state";
/// The current state file version.
pub const STATE_VERSION: u32 = 1;

#[derive(Serialize)]
struct SavedRef<'a> {
    format: &'a str,
    version: u32,
    controller: &'a Conar,
}

#[derive(Deserialize)]
struct Header {
    format: String,
    version: u32,
}

#[derive(Deserialize)]
struct Saved {
    controller: Conar,
}

/// A state file that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum StateError {
    /// The text has no CONAR state header (`format` and `version`), or another format's.
    #[error("{source_name}: not a CONAR state file: {message}")]
    Format {
        /// The file or text the state came from.
        source_name: String,
        /// What is wrong with the header.
        message: String,
    },
    /// The state file was written in a version this build does not read.
    #[error(
        "{source_name}: state file version {found} is not supported (this build reads version {STATE_VERSION})"
    )]
    Version {
        /// The file or text the state came from.
        source_name: String,
        /// The version the file gives.
        found: u32,
    },
    /// The header is right but the controller's state is not valid JSON of a state.
    #[error("{source_name}:{line}:{column}: {message}")]
    Json {
        /// The file or text the state came from.
        source_name: String,
        /// The line of the error, from 1.
        line: usize,
        /// The column of the error, from 1.
        column: usize,
        /// The JSON reader's message.
        message: String,
    },
    /// The state file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The state file.
        path: String,
        /// The error of the read or the write.
        error: std::io::Error,
    },
}

impl Conar {
    /// The state as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(&SavedRef {
            format: STATE_FORMAT,
            version: STATE_VERSION,
            controller: self,
        })
        .expect("controller state serialises")
    }

    /// Reads a state written by [`Conar::to_json`]. `source_name` is used in error messages.
    pub fn from_json(text: &str, source_name: &str) -> Result<Self, StateError> {
        let json_error = |e: serde_json::Error| StateError::Json {
            source_name: source_name.into(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        };
        let header: Header = serde_json::from_str(text).map_err(|e| StateError::Format {
            source_name: source_name.into(),
            message: e.to_string(),
        })?;
        if header.format != STATE_FORMAT {
            return Err(StateError::Format {
                source_name: source_name.into(),
                message: format!("format is `{}`, expected `{STATE_FORMAT}`", header.format),
            });
        }
        if header.version != STATE_VERSION {
            return Err(StateError::Version {
                source_name: source_name.into(),
                found: header.version,
            });
        }
        let saved: Saved = serde_json::from_str(text).map_err(json_error)?;
        Ok(saved.controller)
    }

    /// Writes the state to `path` atomically (a temporary file in the same folder, fsynced, then
    /// renamed over it: a killed save leaves the previous file whole).
    pub fn save(&self, path: &Path) -> Result<(), StateError> {
        atomic_file::write_atomic(path, self.to_json().as_bytes()).map_err(|error| StateError::Io {
            path: path.display().to_string(),
            error,
        })
    }

    /// Reads a state file written by [`Conar::save`].
    pub fn load(path: &Path) -> Result<Self, StateError> {
        let text = std::fs::read_to_string(path).map_err(|error| StateError::Io {
            path: path.display().to_string(),
            error,
        })?;
        Self::from_json(&text, &path.display().to_string())
    }
}
