//! Errors that name where they are: the file, the line, the column and the field.

use std::ops::Range;
use toml_locate::{Indices, LocatedError, Locator};

/// Why an environment could not be loaded. The message always names the file; for content
/// errors also the line, the column and the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    /// The file could not be read.
    #[error("{source_name}: cannot read the file: {message}")]
    Io {
        /// The name the file goes by in messages (usually its path).
        source_name: String,
        /// Why reading failed, as the I/O error says.
        message: String,
    },
    /// The file says something wrong, at a place in it (objects and starts count from 0 in
    /// the field's path, `object[3].radius`, as the world's `object[i]` does).
    #[error(transparent)]
    Invalid(#[from] LocatedError),
}

/// The text being read and the name errors give it.
pub(super) struct Source<'a> {
    pub name: &'a str,
    locator: Locator<'a>,
}

impl<'a> Source<'a> {
    pub fn new(text: &'a str, name: &'a str) -> Source<'a> {
        Source {
            name,
            // Objects and starts count from 0, as the world's `object[i]` does.
            locator: Locator::new(text, Indices::FromZero).in_file(name),
        }
    }

    /// An error at `span` about `field`.
    pub fn err(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> EnvironmentError {
        self.locator.error_at(span, field, message)
    }

    /// A syntax or serde error of `toml`, with the field it is about.
    pub fn toml_error(&self, e: &toml::de::Error) -> EnvironmentError {
        self.locator.toml_error(e).into()
    }
}
