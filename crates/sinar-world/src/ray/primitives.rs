//! A ray against the primitives every shape is made of: a segment (an edge of a polygon or a
//! wall) and a circle (a disc, a robot), one ray at a time or many rays from one origin at once.

use crate::geometry::Vec2;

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
    fn a_crossing_exactly_at_the_slack_beyond_an_end_still_hits() {
        // Ray along +x from the origin; a vertical edge a → a + (0, 2) at x = 5. Then
        // denom = dir × e = 1·2 − 0·0 = 2 (no flip, d = 2), tn = ao × e = 5·2 − a.y·0 = 10,
        // t = 10/2 = 5, and un = ao × dir = 5·0 − a.y·1 = −a.y: the crossing is at
        // u = un/d = −a.y/2 along the edge. The bounds are un ≥ −SEGMENT_SLACK·2 and
        // un ≤ (1 + SEGMENT_SLACK)·2 (doubling is exact), so a.y = 2·SEGMENT_SLACK
        // (u = −SEGMENT_SLACK) and a.y = −2·(1 + SEGMENT_SLACK) (u = 1 + SEGMENT_SLACK) are the
        // last crossings let through; d ≠ 1 tells the slack scaled by d from the slack alone.
        let dir = v(1.0, 0.0);
        let e = v(0.0, 2.0);
        for a_y in [2.0 * SEGMENT_SLACK, -2.0 * (1.0 + SEGMENT_SLACK)] {
            let a = v(5.0, a_y);
            assert_eq!(ray_edge(v(0.0, 0.0), dir, a, e), Some(5.0), "a.y = {a_y}");
            assert_eq!(
                EdgeFromOrigin::new(v(0.0, 0.0), a, e).hit(dir),
                (true, 5.0),
                "a.y = {a_y}"
            );
        }
        // Twice the slack beyond either end (u = −2·SEGMENT_SLACK, 1 + 2·SEGMENT_SLACK) misses.
        for a_y in [4.0 * SEGMENT_SLACK, -2.0 * (1.0 + 2.0 * SEGMENT_SLACK)] {
            let a = v(5.0, a_y);
            assert_eq!(ray_edge(v(0.0, 0.0), dir, a, e), None, "a.y = {a_y}");
            assert!(!EdgeFromOrigin::new(v(0.0, 0.0), a, e).hit(dir).0);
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
}
