//! The shapes' answer to the one ray query.

use super::RayCast;
use super::primitives::{ray_circle, ray_segment};
use crate::geometry::Vec2;
use crate::shapes::Shape;

impl RayCast for Shape {
    /// The first boundary crossing, by testing every edge (a polygon) or the circle (a disc).
    fn ray_hit(&self, origin: Vec2, dir: Vec2) -> Option<f64> {
        match self {
            Shape::Disc { centre, radius } => ray_circle(origin, dir, *centre, *radius),
            Shape::Polygon { vertices } => {
                let n = vertices.len();
                (0..n)
                    .filter_map(|i| ray_segment(origin, dir, vertices[i], vertices[(i + 1) % n]))
                    .fold(None, |best: Option<f64>, t| {
                        Some(best.map_or(t, |b| b.min(t)))
                    })
            }
        }
    }
}
