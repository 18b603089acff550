//! One module per subcommand.

pub mod bench;
pub mod compare;
pub mod connect;
pub mod gui;
pub mod merge;
pub mod render;
pub mod reproduce;
pub mod rooms;
pub mod run;
pub mod sense;
pub mod serve;
pub mod sweep;
pub mod validate;

use anyhow::Context;
use sinar_world::Environment;
use std::path::Path;

/// Loads an environment file; the error names the file, line and field.
pub fn load_environment(path: &Path) -> anyhow::Result<Environment> {
    Environment::load(path).context("invalid environment file")
}
