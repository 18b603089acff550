//! Why a world could not be built or edited.

use crate::bodies::ObjectRef;

/// Why a world could not be built or edited.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// A robot's pose (at the start or in an edit) has a coordinate or heading that is not finite.
    #[error("robot {robot}: pose ({x}, {y}, {heading_deg}°) is not finite")]
    PoseNotFinite {
        /// Index of the robot.
        robot: usize,
        /// The x given.
        x: f64,
        /// The y given.
        y: f64,
        /// The heading given, in degrees.
        heading_deg: f64,
    },
    /// A robot's pose would put its disc not wholly inside the room.
    #[error(
        "robot {robot}: at ({x}, {y}) its disc (radius {radius}) is not inside the {width}×{height} room"
    )]
    PoseOutsideRoom {
        /// Index of the robot.
        robot: usize,
        /// x of its centre.
        x: f64,
        /// y of its centre.
        y: f64,
        /// Radius of its disc.
        radius: f64,
        /// The room's width.
        width: f64,
        /// The room's height.
        height: f64,
    },
    /// A robot's pose would make its disc overlap or touch an object, a wall or another robot.
    #[error("robot {robot}: at ({x}, {y}) its disc overlaps or touches {what}")]
    PoseOverlaps {
        /// Index of the robot.
        robot: usize,
        /// x of its centre.
        x: f64,
        /// y of its centre.
        y: f64,
        /// What it overlaps or touches.
        what: ObjectRef,
    },
    /// No object has this index.
    #[error("there is no object {0}")]
    NoSuchObject(usize),
    /// No robot has this index.
    #[error("there is no robot {0}")]
    NoSuchRobot(usize),
    /// An edit would put an object where it overlaps a robot.
    #[error("object {object} cannot go there: it would overlap robot {robot}")]
    ObjectOverlapsRobot {
        /// Index of the object.
        object: usize,
        /// Index of the robot.
        robot: usize,
    },
}
