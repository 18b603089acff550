//! Plain 2-D geometry: vectors, boxes, distances, polygon checks (rays are `crate::ray`'s).
//!
//! Everything is exact floating-point arithmetic with no tolerance, except where a function says
//! otherwise; the world decides what "touching" means (see [`crate::shapes::CONTACT_EPS`]).

use crate::math;
use serde::{Deserialize, Serialize};
use std::ops::{Add, Mul, Neg, Sub};

/// A point or a vector in world coordinates (y up).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    /// x coordinate, in world distance units.
    pub x: f64,
    /// y coordinate, in world distance units (y up).
    pub y: f64,
}

impl Vec2 {
    /// The origin, and the zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// The vector (`x`, `y`).
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector at `deg` degrees counter-clockwise from +x.
    pub fn from_angle_deg(deg: f64) -> Self {
        let (s, c) = math::sin_cos(deg.to_radians());
        Self { x: c, y: s }
    }

    /// The dot product.
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// The z component of the 3-D cross product (positive when `o` is counter-clockwise of self).
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// The squared length.
    pub fn length_sq(self) -> f64 {
        self.dot(self)
    }

    /// The Euclidean length.
    pub fn length(self) -> f64 {
        math::hypot(self.x, self.y)
    }

    /// Angle of the vector in degrees, in (−180, 180].
    pub fn angle_deg(self) -> f64 {
        math::atan2(self.y, self.x).to_degrees()
    }

    /// This vector rotated counter-clockwise by `deg` degrees.
    pub fn rotated_deg(self, deg: f64) -> Vec2 {
        let (s, c) = math::sin_cos(deg.to_radians());
        Vec2::new(self.x * c - self.y * s, self.x * s + self.y * c)
    }

    /// Whether both coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}

impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The lower-left corner (smallest x and y).
    pub min: Vec2,
    /// The upper-right corner (largest x and y).
    pub max: Vec2,
}

impl Aabb {
    /// The empty box (the identity for [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb {
        min: Vec2::new(f64::INFINITY, f64::INFINITY),
        max: Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    /// The smallest box holding all `points` ([`Aabb::EMPTY`] for none).
    pub fn of_points(points: &[Vec2]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| b.including(p))
    }

    /// The smallest box holding this box and `p`.
    pub fn including(self, p: Vec2) -> Aabb {
        Aabb {
            min: Vec2::new(self.min.x.min(p.x), self.min.y.min(p.y)),
            max: Vec2::new(self.max.x.max(p.x), self.max.y.max(p.y)),
        }
    }

    /// The smallest box holding both boxes.
    pub fn union(self, o: Aabb) -> Aabb {
        self.including(o.min).including(o.max)
    }

    /// Whether the boxes, each grown by `margin`, intersect (touching counts).
    pub fn overlaps(&self, o: &Aabb, margin: f64) -> bool {
        self.min.x - margin <= o.max.x
            && o.min.x - margin <= self.max.x
            && self.min.y - margin <= o.max.y
            && o.min.y - margin <= self.max.y
    }

    /// Whether a disc of radius `r` at `c` may touch the box (grown by `margin`).
    pub fn near_point(&self, c: Vec2, r: f64) -> bool {
        c.x + r >= self.min.x
            && c.x - r <= self.max.x
            && c.y + r >= self.min.y
            && c.y - r <= self.max.y
    }
}

/// The point of segment `a`–`b` nearest `p`.
pub fn closest_point_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let e = b - a;
    let len_sq = e.length_sq();
    if len_sq == 0.0 {
        return a;
    }
    let t = ((p - a).dot(e) / len_sq).clamp(0.0, 1.0);
    a + e * t
}

/// Orientation of the triangle (a, b, c): > 0 counter-clockwise, < 0 clockwise, 0 collinear.
fn orient(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b - a).cross(c - a)
}

fn on_segment_bbox(a: Vec2, b: Vec2, p: Vec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether closed segments `a`–`b` and `c`–`d` share at least one point (touching counts).
pub fn segments_intersect(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment_bbox(c, d, a))
        || (d2 == 0.0 && on_segment_bbox(c, d, b))
        || (d3 == 0.0 && on_segment_bbox(a, b, c))
        || (d4 == 0.0 && on_segment_bbox(a, b, d))
}

/// Smallest distance between two closed segments (0 when they intersect).
pub fn segment_distance(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    let candidates = [
        (a - closest_point_on_segment(a, c, d)).length_sq(),
        (b - closest_point_on_segment(b, c, d)).length_sq(),
        (c - closest_point_on_segment(c, a, b)).length_sq(),
        (d - closest_point_on_segment(d, a, b)).length_sq(),
    ];
    candidates.into_iter().fold(f64::INFINITY, f64::min).sqrt()
}

/// Twice the signed area of a polygon (positive when counter-clockwise).
pub fn polygon_double_area(vertices: &[Vec2]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| vertices[i].cross(vertices[(i + 1) % n]))
        .sum()
}

/// Whether `p` is inside the polygon (even-odd rule; points on the boundary may go either way).
pub fn point_in_polygon(p: Vec2, vertices: &[Vec2]) -> bool {
    let mut inside = false;
    let n = vertices.len();
    let mut j = n - 1;
    for i in 0..n {
        let (vi, vj) = (vertices[i], vertices[j]);
        if (vi.y > p.y) != (vj.y > p.y) {
            let x = vj.x + (p.y - vj.y) * (vi.x - vj.x) / (vi.y - vj.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// The first pair of polygon edges (by index) that intersect although they should not: two
/// non-adjacent edges that touch, or adjacent edges that fold back over each other. `None` for a
/// simple polygon. Edge `i` runs from vertex `i` to vertex `i + 1`.
pub fn polygon_self_intersection(vertices: &[Vec2]) -> Option<(usize, usize)> {
    let n = vertices.len();
    let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        for j in (i + 1)..n {
            let (c, d) = edge(j);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // Adjacent edges share one vertex; they are bad only if they overlap along a line
                // (a spike folding back on itself).
                let shared_is_b = j == i + 1;
                let (p, q) = if shared_is_b { (a, d) } else { (b, c) };
                let s = if shared_is_b { b } else { a };
                if orient(p, s, q) == 0.0 && (p - s).dot(q - s) > 0.0 {
                    return Some((i, j));
                }
            } else if segments_intersect(a, b, c, d) {
                return Some((i, j));
            }
        }
    }
    None
}

/// An angle in degrees folded into (−180, 180].
pub fn normalize_deg(deg: f64) -> f64 {
    let mut a = deg.rem_euclid(360.0);
    if a > 180.0 {
        a -= 360.0;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn segment_distances() {
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(1.0, -1.0), v(1.0, 1.0)),
            0.0
        );
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(0.0, 3.0), v(2.0, 3.0)),
            3.0
        );
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(2.0, 0.0), v(3.0, 5.0)),
            0.0
        );
    }

    #[test]
    fn self_intersection_is_found() {
        let square = [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)];
        assert_eq!(polygon_self_intersection(&square), None);
        let bowtie = [v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert!(polygon_self_intersection(&bowtie).is_some());
        let spike = [v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert!(polygon_self_intersection(&spike).is_some());
        let concave_l = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ];
        assert_eq!(polygon_self_intersection(&concave_l), None);
        assert!(point_in_polygon(v(0.5, 1.5), &concave_l));
        assert!(!point_in_polygon(v(1.5, 1.5), &concave_l));
    }

    #[test]
    fn angles_fold() {
        assert_eq!(normalize_deg(190.0), -170.0);
        assert_eq!(normalize_deg(-180.0), 180.0);
        assert_eq!(normalize_deg(720.0 + 45.0), 45.0);
    }
}
