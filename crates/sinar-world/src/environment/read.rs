//! Reading an environment: the text through serde into the raw file, then validation.

use super::error::{EnvironmentError, Source};
use super::model::Environment;
use super::raw::RawFile;
use super::validate::validate;
use sinar_proto::Readings;
use std::path::Path;

impl Environment {
    /// Reads and validates an environment file; what it leaves out takes the default reading
    /// set's values.
    pub fn load(path: impl AsRef<Path>) -> Result<Environment, EnvironmentError> {
        Environment::load_with_readings(path, Readings::default())
    }

    /// Reads and validates an environment file; the robot's range and noise and the target
    /// removal it leaves out take the values of `readings`.
    pub fn load_with_readings(
        path: impl AsRef<Path>,
        readings: Readings,
    ) -> Result<Environment, EnvironmentError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| EnvironmentError::Io {
            source_name: source_name.clone(),
            message: e.to_string(),
        })?;
        Environment::from_toml_str_with_readings(&text, &source_name, readings)
    }

    /// Parses and validates environment text; `source_name` names it in error messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Environment, EnvironmentError> {
        Environment::from_toml_str_with_readings(text, source_name, Readings::default())
    }

    /// [`Environment::from_toml_str`] with what the text leaves out taken from `readings`.
    pub fn from_toml_str_with_readings(
        text: &str,
        source_name: &str,
        readings: Readings,
    ) -> Result<Environment, EnvironmentError> {
        let source = Source::new(text, source_name);
        let raw: RawFile = toml::from_str(text).map_err(|e| source.toml_error(&e))?;
        validate(&source, raw, readings)
    }

    /// Re-validates after edits by writing the environment out and reading it back.
    pub fn check(&self) -> Result<(), EnvironmentError> {
        Environment::from_toml_str(&self.to_toml_string(), &self.source_name).map(|_| ())
    }
}
