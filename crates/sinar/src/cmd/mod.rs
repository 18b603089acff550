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

/// `n` and the noun, plural unless `n` is 1 (`1 start pose`, `3 start poses`).
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn counts_are_singular_only_for_one() {
        assert_eq!(super::count(1, "start pose"), "1 start pose");
        assert_eq!(super::count(0, "target"), "0 targets");
        assert_eq!(super::count(3, "object"), "3 objects");
    }
}
