//! Solid shapes in world coordinates: simple polygons (convex or not) and exact discs.

use crate::geometry::{
    Aabb, Vec2, closest_point_on_segment, point_in_polygon, polygon_double_area, segment_distance,
};
use serde::{Deserialize, Serialize};

/// Gap below which two shapes count as touching (and so as overlapping).
pub const CONTACT_EPS: f64 = 1e-9;

/// A solid shape. Polygons are stored counter-clockwise, without repeating the first vertex.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Shape {
    /// A simple polygon (convex or not).
    Polygon {
        /// The vertices in world coordinates, counter-clockwise.
        vertices: Vec<Vec2>,
    },
    /// An exact disc.
    Disc {
        /// Centre, in world coordinates.
        centre: Vec2,
        /// Radius, in distance units.
        radius: f64,
    },
}

impl Shape {
    /// A polygon from vertices in either winding (reordered counter-clockwise).
    pub fn polygon(mut vertices: Vec<Vec2>) -> Shape {
        if polygon_double_area(&vertices) < 0.0 {
            vertices.reverse();
        }
        Shape::Polygon { vertices }
    }

    /// A rectangle of `size` centred on `centre`, rotated counter-clockwise by `rotation_deg`.
    pub fn rectangle(centre: Vec2, size: [f64; 2], rotation_deg: f64) -> Shape {
        let (hw, hh) = (size[0] / 2.0, size[1] / 2.0);
        let corners = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)];
        Shape::polygon(
            corners
                .iter()
                .map(|&(x, y)| centre + Vec2::new(x, y).rotated_deg(rotation_deg))
                .collect(),
        )
    }

    /// A regular polygon with `sides` vertices on a circle of `radius`; with rotation 0 the first
    /// vertex points along +x.
    pub fn regular(centre: Vec2, radius: f64, sides: usize, rotation_deg: f64) -> Shape {
        Shape::polygon(
            (0..sides)
                .map(|k| {
                    centre
                        + Vec2::from_angle_deg(rotation_deg + 360.0 * k as f64 / sides as f64)
                            * radius
                })
                .collect(),
        )
    }

    /// A disc of `radius` centred on `centre`.
    pub fn disc(centre: Vec2, radius: f64) -> Shape {
        Shape::Disc { centre, radius }
    }

    /// The shape's axis-aligned bounding box.
    pub fn aabb(&self) -> Aabb {
        match self {
            Shape::Polygon { vertices } => Aabb::of_points(vertices),
            Shape::Disc { centre, radius } => Aabb {
                min: *centre - Vec2::new(*radius, *radius),
                max: *centre + Vec2::new(*radius, *radius),
            },
        }
    }

    /// The shape's reference point: a disc's centre, a polygon's area centroid. Dragging an object
    /// moves this point.
    pub fn centre(&self) -> Vec2 {
        match self {
            Shape::Disc { centre, .. } => *centre,
            Shape::Polygon { vertices } => {
                let n = vertices.len();
                let a2 = polygon_double_area(vertices);
                if a2 == 0.0 {
                    return vertices.iter().fold(Vec2::ZERO, |s, &p| s + p) * (1.0 / n as f64);
                }
                let mut c = Vec2::ZERO;
                for i in 0..n {
                    let (p, q) = (vertices[i], vertices[(i + 1) % n]);
                    c = c + (p + q) * p.cross(q);
                }
                c * (1.0 / (3.0 * a2))
            }
        }
    }

    /// Moves the shape by `d`.
    pub fn translate(&mut self, d: Vec2) {
        match self {
            Shape::Polygon { vertices } => vertices.iter_mut().for_each(|v| *v = *v + d),
            Shape::Disc { centre, .. } => *centre = *centre + d,
        }
    }

    /// Copies this shape moved by `d` into `out`, reusing `out`'s storage.
    pub fn translated_into(&self, d: Vec2, out: &mut Shape) {
        match (self, &mut *out) {
            (Shape::Polygon { vertices }, Shape::Polygon { vertices: dst }) => {
                dst.clear();
                dst.extend(vertices.iter().map(|&v| v + d));
            }
            _ => {
                *out = self.clone();
                out.translate(d);
            }
        }
    }

    /// Whether `p` lies inside the shape.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            Shape::Polygon { vertices } => point_in_polygon(p, vertices),
            Shape::Disc { centre, radius } => (p - *centre).length_sq() < radius * radius,
        }
    }

    /// The point of the shape's boundary nearest `p`.
    pub fn closest_boundary_point(&self, p: Vec2) -> Vec2 {
        match self {
            Shape::Polygon { vertices } => {
                let n = vertices.len();
                let mut best = vertices[0];
                let mut best_d = f64::INFINITY;
                for i in 0..n {
                    let q = closest_point_on_segment(p, vertices[i], vertices[(i + 1) % n]);
                    let d = (q - p).length_sq();
                    if d < best_d {
                        best_d = d;
                        best = q;
                    }
                }
                best
            }
            Shape::Disc { centre, radius } => {
                let d = p - *centre;
                let len = d.length();
                if len == 0.0 {
                    *centre + Vec2::new(*radius, 0.0)
                } else {
                    *centre + d * (*radius / len)
                }
            }
        }
    }

    /// The point of the solid shape nearest `p` (`p` itself when inside).
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        if self.contains(p) {
            p
        } else {
            self.closest_boundary_point(p)
        }
    }

    /// Distance from `p` to the boundary, negative when `p` is inside.
    pub fn signed_distance(&self, p: Vec2) -> f64 {
        match self {
            Shape::Disc { centre, radius } => (p - *centre).length() - radius,
            Shape::Polygon { .. } => {
                let d = (self.closest_boundary_point(p) - p).length();
                if self.contains(p) { -d } else { d }
            }
        }
    }

    /// Gap between this shape and a disc: negative when they overlap.
    pub fn disc_gap(&self, centre: Vec2, radius: f64) -> f64 {
        self.signed_distance(centre) - radius
    }

    /// Gap between two shapes: positive when apart, zero when touching or overlapping polygons,
    /// negative for overlapping discs or a disc overlapping a polygon.
    pub fn gap(&self, other: &Shape) -> f64 {
        match (self, other) {
            (Shape::Disc { centre, radius }, o) | (o, Shape::Disc { centre, radius }) => {
                o.disc_gap(*centre, *radius)
            }
            (Shape::Polygon { vertices: a }, Shape::Polygon { vertices: b }) => {
                if point_in_polygon(a[0], b) || point_in_polygon(b[0], a) {
                    return 0.0;
                }
                let (na, nb) = (a.len(), b.len());
                let mut best = f64::INFINITY;
                for i in 0..na {
                    let (p, q) = (a[i], a[(i + 1) % na]);
                    for j in 0..nb {
                        best = best.min(segment_distance(p, q, b[j], b[(j + 1) % nb]));
                        if best == 0.0 {
                            return 0.0;
                        }
                    }
                }
                best
            }
        }
    }

    /// Centre and radius, if this is a disc.
    pub fn as_disc(&self) -> Option<(Vec2, f64)> {
        match self {
            Shape::Disc { centre, radius } => Some((*centre, *radius)),
            Shape::Polygon { .. } => None,
        }
    }

    /// Whether this is a polygon.
    pub fn is_polygon(&self) -> bool {
        matches!(self, Shape::Polygon { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::RayCast;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn rectangle_and_regular_shapes() {
        let r = Shape::rectangle(v(10.0, 5.0), [4.0, 2.0], 0.0);
        assert_eq!(r.aabb().min, v(8.0, 4.0));
        assert_eq!(r.aabb().max, v(12.0, 6.0));
        assert!((r.centre() - v(10.0, 5.0)).length() < 1e-12);
        let rot = Shape::rectangle(v(0.0, 0.0), [4.0, 2.0], 90.0);
        let b = rot.aabb();
        assert!((b.max.x - 1.0).abs() < 1e-12 && (b.max.y - 2.0).abs() < 1e-12);
        let hex = Shape::regular(v(0.0, 0.0), 2.0, 6, 0.0);
        let t = hex.ray_hit(v(-10.0, 0.0), v(1.0, 0.0)).unwrap();
        assert!((t - 8.0).abs() < 1e-12, "hits the vertex at (-2, 0): {t}");
    }

    #[test]
    fn ray_polygon_hits() {
        let square = Shape::rectangle(v(10.0, 0.0), [2.0, 2.0], 0.0);
        assert_eq!(square.ray_hit(v(0.0, 0.0), v(1.0, 0.0)), Some(9.0));
        // From inside: the exit edge.
        assert_eq!(square.ray_hit(v(10.0, 0.0), v(1.0, 0.0)), Some(1.0));
        // Grazing the corner (9, 1).
        let d = (v(9.0, 1.0) - v(0.0, 0.0)) * (1.0 / v(9.0, 1.0).length());
        let t = square.ray_hit(v(0.0, 0.0), d).unwrap();
        assert!((t - v(9.0, 1.0).length()).abs() < 1e-9);
        // Along the top edge's line: the ray touches the corners only.
        let t = square.ray_hit(v(0.0, 1.0), v(1.0, 0.0)).unwrap();
        assert_eq!(t, 9.0);
    }

    #[test]
    fn concave_polygon_ray_enters_the_notch() {
        // A U opening upwards: x 0..6, y 0..6, notch x 2..4, y 2..6.
        let u = Shape::polygon(vec![
            v(0.0, 0.0),
            v(6.0, 0.0),
            v(6.0, 6.0),
            v(4.0, 6.0),
            v(4.0, 2.0),
            v(2.0, 2.0),
            v(2.0, 6.0),
            v(0.0, 6.0),
        ]);
        // Straight down into the notch: the notch floor at y = 2.
        assert_eq!(u.ray_hit(v(3.0, 10.0), v(0.0, -1.0)), Some(8.0));
        // Down over an arm: the arm top at y = 6.
        assert_eq!(u.ray_hit(v(1.0, 10.0), v(0.0, -1.0)), Some(4.0));
        assert!(!u.contains(v(3.0, 4.0)));
        assert!(u.contains(v(1.0, 4.0)));
        assert!((u.signed_distance(v(3.0, 4.0)) - 1.0).abs() < 1e-12);
        assert!((u.signed_distance(v(1.0, 4.0)) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn gaps_between_shapes() {
        let a = Shape::rectangle(v(0.0, 0.0), [2.0, 2.0], 0.0);
        let b = Shape::rectangle(v(5.0, 0.0), [2.0, 2.0], 0.0);
        assert!((a.gap(&b) - 3.0).abs() < 1e-12);
        let touching = Shape::rectangle(v(2.0, 0.0), [2.0, 2.0], 0.0);
        assert_eq!(a.gap(&touching), 0.0);
        let inner = Shape::rectangle(v(0.0, 0.0), [0.5, 0.5], 0.0);
        assert_eq!(a.gap(&inner), 0.0);
        let disc = Shape::disc(v(4.0, 0.0), 1.0);
        assert!((a.gap(&disc) - 2.0).abs() < 1e-12);
        assert!((disc.gap(&Shape::disc(v(0.0, 0.0), 1.0)) - 2.0).abs() < 1e-12);
        assert!(disc.disc_gap(v(4.5, 0.0), 1.0) < 0.0);
    }
}
