//! What happened in a step: contacts and captures, as [`crate::World::events`] lists them.

use crate::bodies::ObjectRef;
use serde::{Deserialize, Serialize};

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum EventKind {
    /// A collision; `sensor: None` is a rear contact (no contact sensor detects it).
    RepulsiveContact {
        /// The contact sensor that detected it (ch. 3.2; 0 on the robot's right), if any.
        sensor: Option<usize>,
    },
    /// A touch of a target; `sensor: None` is a rear contact.
    AttractiveContact {
        /// The contact sensor that detected it (ch. 3.2; 0 on the robot's right), if any.
        sensor: Option<usize>,
    },
    /// The touched target reached `touches_to_capture` and was removed.
    Capture,
}

/// One event of one step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// The iteration it happened in, counted from 1 as [`crate::World::iteration`] counts.
    pub iteration: u64,
    /// Index of the robot it happened to.
    pub robot: usize,
    /// What happened: a contact of either class, or a capture.
    pub kind: EventKind,
    /// What the robot touched or captured.
    pub object: ObjectRef,
    /// The robot's centre when it happened.
    pub position: (f64, f64),
}
