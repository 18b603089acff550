//! Where a robot is and which way it faces.

use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// A robot's position and heading (degrees counter-clockwise from +x).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// x of the centre, in world distance units.
    pub x: f64,
    /// y of the centre, in world distance units (y up).
    pub y: f64,
    /// Heading in degrees counter-clockwise from +x.
    pub heading_deg: f64,
}

impl Pose {
    /// A pose at (`x`, `y`) facing `heading_deg` degrees counter-clockwise from +x.
    pub fn new(x: f64, y: f64, heading_deg: f64) -> Self {
        Self { x, y, heading_deg }
    }

    /// The centre as a vector.
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}
