//! A room drawn from a family.

use sinar_world::Environment;

/// One drawn room: its name (`rich-s1-007`), its file's text and the environment it parses to.
#[derive(Clone, Debug)]
pub struct GeneratedRoom {
    /// The room's name: family, seed and index (`rich-s1-007`).
    pub name: String,
    /// The environment file's text, as written.
    pub toml: String,
    /// The environment the text parses to.
    pub environment: Environment,
    /// How many draws it took (1 = the first was accepted).
    pub attempts: usize,
}
