//! The bodies of a world as they are now: objects and walls ([`ObjectState`]) and robots
//! ([`RobotState`]), and how events and rays name them ([`ObjectRef`]). Sensing, motion, the
//! target rules and the world all read these; this module reads none of them.

use crate::environment::{Motion, ObjectClass, ObjectDef, WALL_NAMES};
use crate::geometry::Aabb;
use crate::palette::OBSTACLE_HUE;
use crate::pose::Pose;
use crate::shapes::Shape;
use serde::{Deserialize, Serialize};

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

/// How body `index` of a world is named, when the world's first `n_objects` bodies are the
/// environment's objects and the rest its walls.
pub(crate) fn body_ref(index: usize, n_objects: usize) -> ObjectRef {
    if index < n_objects {
        ObjectRef::Object(index)
    } else {
        ObjectRef::Wall(index - n_objects)
    }
}

/// Whether an object is in the world right now (obstacles always are).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Presence {
    /// In the world: seen by the rays and touchable.
    Present,
    /// Captured and gone until the round ends.
    Captured,
    /// Due to reappear, but a robot stands on its area.
    Waiting,
}

/// An object or wall as it is now.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectState {
    pub(crate) name: Option<String>,
    pub(crate) shape: Shape,
    pub(crate) aabb: Aabb,
    pub(crate) class: ObjectClass,
    pub(crate) hue: f64,
    pub(crate) touches_to_capture: u32,
    pub(crate) touches: u32,
    pub(crate) presence: Presence,
    pub(crate) motion: Option<Motion>,
    pub(crate) wall: bool,
}

impl ObjectState {
    /// An object of an environment file, present, untouched, where the file puts it.
    pub(crate) fn from_def(def: &ObjectDef) -> ObjectState {
        let shape = def.shape.to_shape();
        ObjectState {
            name: def.name.clone(),
            aabb: shape.aabb(),
            shape,
            class: def.class,
            hue: def.hue(),
            touches_to_capture: def.touches_to_capture.max(1),
            touches: 0,
            presence: Presence::Present,
            motion: def.motion,
            wall: false,
        }
    }

    /// A wall: a fixed obstacle of the obstacles' hue.
    pub(crate) fn wall(shape: Shape) -> ObjectState {
        ObjectState {
            name: None,
            aabb: shape.aabb(),
            shape,
            class: ObjectClass::Repulsive,
            hue: OBSTACLE_HUE,
            touches_to_capture: 1,
            touches: 0,
            presence: Presence::Present,
            motion: None,
            wall: true,
        }
    }

    /// The object's name from the environment file, if it has one (walls have none).
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    /// The current shape in world coordinates.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }
    /// The shape's axis-aligned bounding box, in world coordinates.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }
    /// Whether touching it punishes (an obstacle or a wall) or rewards (a target).
    pub fn class(&self) -> ObjectClass {
        self.class
    }
    /// Hue in degrees.
    pub fn hue(&self) -> f64 {
        self.hue
    }
    /// Whether the object is present, captured or waiting to reappear.
    pub fn presence(&self) -> Presence {
        self.presence
    }
    /// Whether the object can be seen and touched now.
    pub fn is_present(&self) -> bool {
        self.presence == Presence::Present
    }
    /// Touches so far towards the next capture.
    pub fn touches(&self) -> u32 {
        self.touches
    }
    /// Touches a capture takes (at least 1).
    pub fn touches_to_capture(&self) -> u32 {
        self.touches_to_capture
    }
    /// Current motion (the velocity flips on each bounce), if the object moves.
    pub fn motion(&self) -> Option<Motion> {
        self.motion
    }

    pub(crate) fn set_shape(&mut self, shape: Shape) {
        self.aabb = shape.aabb();
        self.shape = shape;
    }
}

/// A robot as it is now.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Centre and heading (degrees counter-clockwise from +x).
    pub pose: Pose,
    /// Current speed, in distance units per iteration (0 to `max_speed`).
    pub speed: f64,
    /// Radius of the robot's disc, in distance units.
    pub radius: f64,
}
