//! Plain 2-D geometry: vectors, rays against segments and circles, distances, polygon checks.
//!
//! Everything is exact floating-point arithmetic with no tolerance, except where a function says
//! otherwise; the world decides what "touching" means (see [`crate::shapes::CONTACT_EPS`]).

use serde::{Deserialize, Serialize};
use std::ops::{Add, Mul, Neg, Sub};

/// A point or a vector in world coordinates (y up).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl Vec2 {
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector at `deg` degrees counter-clockwise from +x.
    pub fn from_angle_deg(deg: f64) -> Self {
        let (s, c) = deg.to_radians().sin_cos();
        Self { x: c, y: s }
    }

    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// The z component of the 3-D cross product (positive when `o` is counter-clockwise of self).
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }

    pub fn length_sq(self) -> f64 {
        self.dot(self)
    }

    pub fn length(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Angle of the vector in degrees, in (−180, 180].
    pub fn angle_deg(self) -> f64 {
        self.y.atan2(self.x).to_degrees()
    }

    /// This vector rotated counter-clockwise by `deg` degrees.
    pub fn rotated_deg(self, deg: f64) -> Vec2 {
        let (s, c) = deg.to_radians().sin_cos();
        Vec2::new(self.x * c - self.y * s, self.x * s + self.y * c)
    }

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
    pub min: Vec2,
    pub max: Vec2,
}

impl Aabb {
    /// The empty box (the identity for [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb {
        min: Vec2::new(f64::INFINITY, f64::INFINITY),
        max: Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    pub fn of_points(points: &[Vec2]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| b.including(p))
    }

    pub fn including(self, p: Vec2) -> Aabb {
        Aabb {
            min: Vec2::new(self.min.x.min(p.x), self.min.y.min(p.y)),
            max: Vec2::new(self.max.x.max(p.x), self.max.y.max(p.y)),
        }
    }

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

/// Relative tolerance on where along a segment a ray may cross it (see [`ray_segment`]).
pub const SEGMENT_SLACK: f64 = 1e-12;

/// Distance `t ≥ 0` along the ray `origin + t·dir` to segment `a`–`b`, if it meets it.
///
/// `dir` need not be a unit vector (then `t` is in units of `|dir|`). A ray parallel to the segment
/// (even collinear with it) does not hit it: the neighbouring edges of a polygon catch the
/// endpoints, so a ray grazing along an edge still stops at the polygon.
pub fn ray_segment(origin: Vec2, dir: Vec2, a: Vec2, b: Vec2) -> Option<f64> {
    ray_edge(origin, dir, a, b - a)
}

/// [`ray_segment`] with the edge vector `e = b − a` precomputed (the grid stores it).
#[inline]
pub(crate) fn ray_edge(origin: Vec2, dir: Vec2, a: Vec2, e: Vec2) -> Option<f64> {
    let denom = dir.cross(e);
    if denom == 0.0 {
        return None;
    }
    let ao = a - origin;
    // t = tn/denom and u = un/denom; compare before dividing (most edges miss).
    let (mut tn, mut un, mut d) = (ao.cross(e), ao.cross(dir), denom);
    if d < 0.0 {
        (tn, un, d) = (-tn, -un, -d);
    }
    // A hair of tolerance on the segment parameter, so a ray through a shared vertex cannot slip
    // between its two edges by rounding.
    if tn < 0.0 || un < -SEGMENT_SLACK * d || un > (1.0 + SEGMENT_SLACK) * d {
        return None;
    }
    Some(tn / d)
}

/// [`ray_edge`] for many rays from one origin against one edge, without branches: the parts
/// that do not depend on the ray are computed once, and [`EdgeFromOrigin::hit`] returns what
/// `ray_edge` returns as a flag and a value (the same bits), so that a caller can select the
/// nearest hit without jumps that mispredict on such data.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EdgeFromOrigin {
    ao: Vec2,
    e: Vec2,
    tn: f64,
}

impl EdgeFromOrigin {
    #[inline]
    pub fn new(origin: Vec2, a: Vec2, e: Vec2) -> Self {
        let ao = a - origin;
        Self {
            ao,
            e,
            tn: ao.cross(e),
        }
    }

    /// `(hit, t)`: `hit` is whether [`ray_edge`] is `Some`, and then `t` is its value.
    #[inline(always)]
    pub fn hit(&self, dir: Vec2) -> (bool, f64) {
        let denom = dir.cross(self.e);
        let un = self.ao.cross(dir);
        // Negation is a flip of the sign bit: done by a mask, so that a loop over rays needs
        // no select (which SSE2 lacks) and can run on vector registers.
        let flip = mask(denom < 0.0) & SIGN_BIT;
        let negate_if_flipped = |x: f64| f64::from_bits(x.to_bits() ^ flip);
        let (tn, un, d) = (
            negate_if_flipped(self.tn),
            negate_if_flipped(un),
            negate_if_flipped(denom),
        );
        let outside = (tn < 0.0) | (un < -SEGMENT_SLACK * d) | (un > (1.0 + SEGMENT_SLACK) * d);
        ((denom != 0.0) & !outside, tn / d)
    }
}

/// [`ray_circle`] for many rays from one origin: the parts that do not depend on the ray are
/// computed once, and [`CircleFromOrigin::hit`] returns what `ray_circle` returns as a flag and
/// a value (the same bits), for callers that select the nearest hit without jumps.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CircleFromOrigin {
    oc: Vec2,
    c: f64,
}

impl CircleFromOrigin {
    #[inline]
    pub fn new(origin: Vec2, centre: Vec2, radius: f64) -> Self {
        let oc = origin - centre;
        Self {
            oc,
            c: oc.length_sq() - radius * radius,
        }
    }

    /// `(hit, t)`: `hit` is whether [`ray_circle`] is `Some`, and then `t` is its value.
    #[inline(always)]
    pub fn hit(&self, dir: Vec2) -> (bool, f64) {
        let b = self.oc.dot(dir);
        let disc = b * b - self.c;
        // `ray_circle` returns `None` for a negative `disc`; here its root is NaN, and so are
        // `near` and `far`, so that both comparisons below are false.
        let root = disc.sqrt();
        let near = -b - root;
        let far = -b + root;
        let from_outside = near >= 0.0;
        (from_outside | (far >= 0.0), select(from_outside, near, far))
    }
}

const SIGN_BIT: u64 = 1 << 63;

/// All ones when `b`, else all zeros.
#[inline(always)]
pub(crate) fn mask(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

/// `if b { x } else { y }` as bit operations: a loop over rays of these has no select, which
/// SSE2 (the x86-64 baseline) does not have, and can run on vector registers.
#[inline(always)]
pub(crate) fn select(b: bool, x: f64, y: f64) -> f64 {
    let m = mask(b);
    f64::from_bits((x.to_bits() & m) | (y.to_bits() & !m))
}

/// Distance `t ≥ 0` along the ray (unit `dir`) to the circle; from inside, the exit point.
pub fn ray_circle(origin: Vec2, dir: Vec2, centre: Vec2, radius: f64) -> Option<f64> {
    let oc = origin - centre;
    let b = oc.dot(dir);
    let c = oc.length_sq() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let near = -b - root;
    if near >= 0.0 {
        return Some(near);
    }
    let far = -b + root;
    (far >= 0.0).then_some(far)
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
    fn ray_meets_segment_at_hand_computed_distance() {
        // Ray along +x from the origin, vertical segment at x = 5.
        let t = ray_segment(v(0.0, 0.0), v(1.0, 0.0), v(5.0, -1.0), v(5.0, 1.0));
        assert_eq!(t, Some(5.0));
        // 45° ray to the line x = 3: distance 3·√2.
        let d = Vec2::from_angle_deg(45.0);
        let t = ray_segment(v(0.0, 0.0), d, v(3.0, -10.0), v(3.0, 10.0)).unwrap();
        assert!((t - 3.0 * 2f64.sqrt()).abs() < 1e-12);
        // Behind the origin: no hit.
        assert_eq!(
            ray_segment(v(0.0, 0.0), v(1.0, 0.0), v(-5.0, -1.0), v(-5.0, 1.0)),
            None
        );
        // Passing beside the segment: no hit.
        assert_eq!(
            ray_segment(v(0.0, 0.0), v(1.0, 0.0), v(5.0, 1.0), v(5.0, 2.0)),
            None
        );
        // Parallel: no hit.
        assert_eq!(
            ray_segment(v(0.0, 0.0), v(1.0, 0.0), v(1.0, 0.0), v(5.0, 0.0)),
            None
        );
    }

    #[test]
    fn branch_free_circle_test_is_ray_circle() {
        let mut rng = crate::test_rng::Xs(0x2545_F491_4F6C_DD1D);
        // Coarse values make tangents, centres on the ray and origins on the circle common.
        let mut next = move || rng.coarse(33, -4.0, 0.25);
        let mut hits = 0;
        for _ in 0..200_000 {
            let (o, c, r) = (v(next(), next()), v(next(), next()), next().abs());
            let dir = Vec2::from_angle_deg(next() * 45.0);
            let expected = ray_circle(o, dir, c, r);
            let (hit, t) = CircleFromOrigin::new(o, c, r).hit(dir);
            assert_eq!(hit, expected.is_some(), "{o:?} {c:?} {r} {dir:?}");
            if let Some(e) = expected {
                assert_eq!(t.to_bits(), e.to_bits());
                hits += 1;
            }
        }
        assert!(hits > 10_000, "{hits}");
    }

    #[test]
    fn branch_free_edge_test_is_ray_edge() {
        let mut rng = crate::test_rng::Xs(0x9E37_79B9_7F4A_7C15);
        let mut next = move || rng.coarse(41, -5.0, 0.25);
        for _ in 0..200_000 {
            let (o, a, b) = (v(next(), next()), v(next(), next()), v(next(), next()));
            let dir = v(next(), next());
            let expected = ray_edge(o, dir, a, b - a);
            let (hit, t) = EdgeFromOrigin::new(o, a, b - a).hit(dir);
            assert_eq!(hit, expected.is_some(), "{o:?} {a:?} {b:?} {dir:?}");
            if let Some(e) = expected {
                assert_eq!(t.to_bits(), e.to_bits());
            }
        }
    }

    #[test]
    fn ray_grazing_an_endpoint_hits_it() {
        let t = ray_segment(v(0.0, 0.0), v(1.0, 0.0), v(4.0, 0.0), v(4.0, 3.0));
        assert_eq!(t, Some(4.0));
    }

    #[test]
    fn ray_meets_circle_from_outside_and_inside() {
        assert_eq!(
            ray_circle(v(0.0, 0.0), v(1.0, 0.0), v(10.0, 0.0), 2.0),
            Some(8.0)
        );
        assert_eq!(
            ray_circle(v(10.0, 0.0), v(1.0, 0.0), v(10.0, 0.0), 2.0),
            Some(2.0)
        );
        assert_eq!(
            ray_circle(v(0.0, 0.0), v(-1.0, 0.0), v(10.0, 0.0), 2.0),
            None
        );
        // Tangent ray touches at the tangent point.
        let t = ray_circle(v(0.0, 2.0), v(1.0, 0.0), v(10.0, 0.0), 2.0).unwrap();
        assert!((t - 10.0).abs() < 1e-6);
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
