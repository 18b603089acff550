//! Ray casting, in one place: every distance and colour reading of ch. 3.2's sensors, and every
//! ray query of the tools, is answered here.
//!
//! - [`RayCast`] is the one query a shape answers: how far along a ray it is first met.
//!   [`Shape`](crate::Shape) implements it; [`primitives`] holds the segment and circle tests
//!   shapes are made of, one ray at a time or many rays from one origin at once.
//! - `grid` keeps the static polygon edges in a uniform grid traversed cell by cell (DDA).
//! - `space` casts one ray against everything in the world: the grid, then the discs, moving
//!   objects and robots one by one (and the brute-force reference the grid is tested against).
//! - `fan` casts a robot's whole fan of rays together, with the same answers as one `space`
//!   cast per ray, bit for bit (tested).

use crate::bodies::ObjectRef;
use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

pub(crate) mod fan;
pub(crate) mod grid;
pub mod primitives;
mod shape;
pub(crate) mod space;

/// The one ray query: where a ray from `origin` along the unit vector `dir` first meets the
/// thing, as the distance `t ≥ 0` along it (`origin + t·dir`), if it does.
pub trait RayCast {
    /// The distance along the ray to the first crossing of the thing's boundary.
    fn ray_hit(&self, origin: Vec2, dir: Vec2) -> Option<f64>;
}

/// The first thing a ray meets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayHit {
    /// Distance from the ray's origin (the robot's centre) to the hit.
    pub distance: f64,
    /// What the ray hit: an object, a wall or another robot.
    pub object: ObjectRef,
    /// Hue of what was hit, in degrees.
    pub hue: f64,
}

/// One ray of one robot, as `sinar sense` prints it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayReport {
    /// Ray index (0 on the robot's right).
    pub index: usize,
    /// Angle relative to the heading, degrees.
    pub angle_deg: f64,
    /// Absolute angle in the world, degrees.
    pub world_angle_deg: f64,
    /// True distance from the centre to the hit, if within radius + range.
    pub range: Option<f64>,
    /// What the ray hit within radius + range.
    pub object: Option<ObjectRef>,
    /// Hue of what was hit.
    pub hue: Option<f64>,
    /// Normalised distance reading of the last frame.
    pub distance_reading: f64,
    /// Colour reading of the last frame.
    pub colour_reading: f64,
}
