//! Environment files (TOML): the model, reading with file/line/field errors, and writing back.
//!
//! The format is documented in `docs/environments.md`. Reading happens in two stages: serde reads
//! the text into "raw" structures that keep each field's byte span (`toml::Spanned`, `raw.rs`),
//! then validation (`validate.rs`, and `object.rs` for each object) checks the meaning (shapes,
//! ranges, overlaps) and reports the span of the field at fault, located by `toml-locate`.
//! Nothing here panics on bad input.

pub mod bounds;
mod error;
mod model;
mod object;
mod raw;
mod read;
mod validate;
mod write;

pub use error::EnvironmentError;
pub use model::{
    Environment, Motion, ObjectClass, ObjectDef, RobotParams, ShapeDef, StartPose, TargetRemoval,
    WALL_NAMES, WALL_THICKNESS, disc_inside_room, wall_shapes,
};
