//! SINAR's world: a pure, seeded state machine of coloured solid objects and disc robots with
//! ray sensors (Antonelo 2006, ch. 3.2, 3.6, 6.5, 6.6, appendix B).
//!
//! * [`Environment`]: a parsed and validated environment file (TOML, see `docs/environments.md`).
//! * [`World`]: the simulation. [`World::step`] takes one [`MotorCommand`] per robot and returns one
//!   [`SensorFrame`] per robot; [`World::events`] lists the contacts and captures of that step.
//!
//! Conventions: world coordinates with y up, angles in degrees counter-clockwise from +x, ray 0
//! on the robot's right. Two shapes closer than [`CONTACT_EPS`] count as touching, and touching
//! counts as overlapping: a robot's disc always ends an iteration at least `CONTACT_EPS` away
//! from every object and robot.

#![forbid(unsafe_code)]

mod cells;
pub mod environment;
mod fan;
pub mod geometry;
pub mod grid;
mod motion;
mod normal;
pub mod palette;
mod robot_cells;
pub mod sensors;
pub mod shapes;
mod targets;
#[cfg(test)]
mod test_rng;
pub mod world;

pub use environment::{
    Environment, EnvironmentError, Motion, ObjectClass, ObjectDef, RobotParams, ShapeDef,
    StartPose, TargetRemoval, WALL_NAMES,
};
pub use geometry::Vec2;
pub use palette::Colour;
pub use sensors::{RayHit, RayReport};
pub use shapes::Shape;
pub use sinar_proto::{Command, Contact, ContactKind, MotorCommand, SensorFrame};
pub use world::{ObjectState, Presence, RobotState, World, WorldError};

use serde::{Deserialize, Serialize};

/// Gap below which two shapes count as touching (and so as overlapping).
pub const CONTACT_EPS: f64 = 1e-9;

/// A robot's position and heading (degrees counter-clockwise from +x).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub heading_deg: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, heading_deg: f64) -> Self {
        Self { x, y, heading_deg }
    }

    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}

/// What a robot touched or a ray hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectRef {
    /// An object of the environment file, by index.
    Object(usize),
    /// A wall: 0 bottom, 1 right, 2 top, 3 left (see [`WALL_NAMES`]).
    Wall(usize),
    /// Another robot, by index.
    Robot(usize),
}

impl std::fmt::Display for ObjectRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ObjectRef::Object(i) => write!(f, "object[{i}]"),
            ObjectRef::Wall(i) => write!(f, "wall:{}", WALL_NAMES.get(*i).unwrap_or(&"?")),
            ObjectRef::Robot(i) => write!(f, "robot[{i}]"),
        }
    }
}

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
