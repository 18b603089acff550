//! What a run reports: one [`RunEvent`] per contact, capture or monotony, of an [`EventKind`]
//! the session decides (`events.csv` holds them, one a line).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// What happened to a robot in one iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    /// A contact with an obstacle, a wall or another robot that a contact sensor detected.
    Repulsive,
    /// A touch of a target.
    Attractive,
    /// A target removed after enough touches (`touches_to_capture`).
    Capture,
    /// The controller detected a monotony (and punished).
    Monotony,
    /// A repulsive contact behind the robot (|bearing| > 90°, outside the sensors' −90°..+90° of
    /// ch. 3.2): no contact sensor fires, but the robot was blocked all the same, so it counts as
    /// a collision. Logged as its own kind, never also as `Repulsive`.
    Rear,
}

impl EventKind {
    /// Every kind, in the order `events.csv` documents them.
    pub const ALL: [EventKind; 5] = [
        EventKind::Repulsive,
        EventKind::Attractive,
        EventKind::Capture,
        EventKind::Monotony,
        EventKind::Rear,
    ];

    /// The word used in `events.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            EventKind::Repulsive => "repulsive",
            EventKind::Attractive => "attractive",
            EventKind::Capture => "capture",
            EventKind::Monotony => "monotony",
            EventKind::Rear => "rear",
        }
    }

    /// Whether the thesis would count it as a collision ("No. Collisions").
    pub fn is_collision(self) -> bool {
        matches!(self, EventKind::Repulsive | EventKind::Rear)
    }
}

impl fmt::Display for EventKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for EventKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        EventKind::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| {
                format!("unknown event kind `{s}` (expected repulsive, attractive, capture, monotony or rear)")
            })
    }
}

/// One line of `events.csv`: what happened, to which robot, when and where (the robot's centre).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunEvent {
    /// The iteration, 1-based and counted over the whole run (script phases count on).
    pub iteration: u64,
    /// The run-wide number of the robot.
    pub robot: usize,
    /// What happened.
    pub kind: EventKind,
    /// The robot's centre when it happened.
    pub x: f64,
    /// See [`RunEvent::x`].
    pub y: f64,
}
