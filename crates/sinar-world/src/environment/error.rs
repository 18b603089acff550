//! Errors that name where they are: the file, the line, the column and the field.

use std::ops::Range;
use toml_locate::{Indices, Locator};

/// Why an environment could not be loaded. The message always names the file; for content
/// errors also the line, the column and the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    #[error("{source_name}: cannot read the file: {message}")]
    Io {
        source_name: String,
        message: String,
    },
    #[error("{source_name}:{line}:{column}: field `{field}`: {message}")]
    Invalid {
        source_name: String,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column (in characters) of the offending text.
        column: usize,
        /// Dotted path of the field, e.g. `object[3].radius` (objects and starts count from 0).
        field: String,
        message: String,
    },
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
            locator: Locator::new(text, Indices::FromZero),
        }
    }

    /// An error at `span` about `field`.
    pub fn err(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> EnvironmentError {
        let (line, column) = self.locator.line_column(span.start);
        EnvironmentError::Invalid {
            source_name: self.name.to_string(),
            line,
            column,
            field: field.into(),
            message: message.into(),
        }
    }

    /// A syntax or serde error of `toml`, with the field it is about.
    pub fn toml_error(&self, e: &toml::de::Error) -> EnvironmentError {
        let span = e.span().unwrap_or(0..0);
        self.err(span, self.locator.field_of_error(e), e.message().trim())
    }
}
