//! What happened in a step: contacts and captures, as [`crate::World::events`] lists them.

use crate::bodies::ObjectRef;
use serde::{Deserialize, Serialize};

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum EventKind {
    /// A collision; `sensor: None` is a rear contact (no contact sensor detects it).
    RepulsiveContact { sensor: Option<usize> },
    /// A touch of a target.
    AttractiveContact { sensor: Option<usize> },
    /// The touched target reached `touches_to_capture` and was removed.
    Capture,
}

/// One event of one step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    pub iteration: u64,
    pub robot: usize,
    pub kind: EventKind,
    pub object: ObjectRef,
    /// The robot's centre when it happened.
    pub position: (f64, f64),
}
