//! Reading an environment: the text through serde into the raw file, then validation.

use super::error::{EnvironmentError, Source};
use super::model::Environment;
use super::raw::RawFile;
use super::validate::validate;
use std::path::Path;

impl Environment {
    /// Reads and validates an environment file.
    pub fn load(path: impl AsRef<Path>) -> Result<Environment, EnvironmentError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| EnvironmentError::Io {
            source_name: source_name.clone(),
            message: e.to_string(),
        })?;
        Environment::from_toml_str(&text, &source_name)
    }

    /// Parses and validates environment text; `source_name` names it in error messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Environment, EnvironmentError> {
        let source = Source::new(text, source_name);
        let raw: RawFile = toml::from_str(text).map_err(|e| source.toml_error(&e))?;
        validate(&source, raw)
    }

    /// Re-validates after edits by writing the environment out and reading it back.
    pub fn check(&self) -> Result<(), EnvironmentError> {
        Environment::from_toml_str(&self.to_toml_string(), &self.source_name).map(|_| ())
    }
}
