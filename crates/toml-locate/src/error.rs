//! The one error of a reader of TOML files: where in which file, about which field, and why.

/// An error at a place in a TOML file, shown as `FILE:LINE:COLUMN: field `FIELD`: MESSAGE`
/// (the form compilers use, so that editors and terminals jump to it). Every reader of the
/// project's files (environments, scripts, parameter files, room families, sweeps) reports its
/// content errors as one of these.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}:{column}: field `{field}`: {message}")]
pub struct LocatedError {
    /// The file as shown to the user (the name given to the locator).
    pub file: String,
    /// 1-based line of the offending text.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// Dotted path of the field, e.g. `object[3].radius` or `phase[1].environment`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}
