//! A room drawn from a family.

use sinar_world::Environment;

/// One drawn room: its name (`rich-s1-007`), its file's text and the environment it parses to.
#[derive(Clone, Debug)]
pub struct GeneratedRoom {
    pub name: String,
    pub toml: String,
    pub environment: Environment,
    /// How many draws it took (1 = the first was accepted).
    pub attempts: usize,
}
