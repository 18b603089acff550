//! Casting a robot's whole fan of rays at once.
//!
//! [`Space::cast`] traverses the grid once per ray. A robot's rays share their origin and their
//! reach, so the fan does the geometry once per robot instead: it gathers the static edges within
//! reach from the grid's coarse cells, finds for each edge (and each disc and robot) the
//! contiguous range of rays whose directions fall inside the angle it subtends, and runs the
//! exact ray test only for those rays.
//!
//! The answer is the one [`Space::cast`] gives, bit for bit: the exact test is the same function
//! on the same operands (the same world-frame direction, the same edge vector), and each ray
//! keeps the nearest hit by the same rule (`t ≤ max_t`, strictly nearer wins; edges, then discs
//! and moving bodies in index order, then robots in index order). The angular ranges only decide
//! which tests to skip: they are widened far more than any rounding in them and then rounded out
//! to whole bins of a lookup table, so a range may hold a ray more at either end, which costs a
//! test and changes no answer. The one difference the order could make is between two
//! *different* edges hit at exactly the same distance (a ray through the point where two bodies
//! touch), where the grid keeps the first in traversal order and the fan the first in index
//! order; the equivalence test (`tests/raycast.rs`) and the recorded fingerprints
//! (`sinar-lab/tests/equivalence.rs`) check that this does not happen in random worlds nor in
//! the bundled environments.

use super::primitives::{CircleFromOrigin, EdgeFromOrigin, mask, select};
use super::space::Space;
use super::{RayCast, RayHit};
use crate::bodies::{ObjectRef, RobotState, body_ref};
use crate::geometry::Vec2;
use std::ops::Range;

/// Bins of the lookup from a pseudo-angle to the rays around it (over (−2, 2]).
const BINS: usize = 1024;

/// Rays must stay this far (degrees) from straight behind, where the pseudo-angle wraps.
const WRAP_CLEARANCE_DEG: f64 = 1.0;

/// Widening of every angular range, in pseudo-angle units (about radians): covers the rounding
/// of the ranges (~1e-15) and the exact tests' own tolerance at a segment's ends
/// ([`crate::geometry::SEGMENT_SLACK`] of the segment's length, below 1e-9 here) many times
/// over, and is still far below the spacing of rays (0.047 for 67 over 180°).
const ARC_SLACK: f64 = 1e-7;

/// The rays of one robot, relative to its heading, with the lookup tables of their angles.
#[derive(Clone, Debug)]
pub(crate) struct RayFan {
    /// Unit directions relative to a heading of 0, ray 0 first.
    rel: Vec<Vec2>,
    /// Whether every ray looks ahead (|angle| ≤ 90°), so nothing wholly behind can be hit.
    front_only: bool,
    /// Whether the fan can be used: rays sorted by angle and clear of straight behind. When not
    /// (fields of view near 360°), every ray is cast on its own.
    usable: bool,
    /// For each bin, the first ray whose pseudo-angle is at least the bin's lower bound.
    first_at_or_above: Vec<u32>,
    /// For each bin, one past the last ray whose pseudo-angle is at most the bin's upper bound.
    end_at_or_below: Vec<u32>,
}

impl RayFan {
    pub fn new(angles_deg: &[f64], rel: Vec<Vec2>) -> RayFan {
        let pseudo: Vec<f64> = rel.iter().map(|&d| pseudo_angle(d)).collect();
        let sorted = pseudo.windows(2).all(|w| w[0] < w[1]);
        let clear = angles_deg
            .iter()
            .all(|a| a.abs() <= 180.0 - WRAP_CLEARANCE_DEG);
        let bin_lower = |b: usize| -2.0 + b as f64 * (4.0 / BINS as f64);
        let first_at_or_above = (0..BINS)
            .map(|b| pseudo.partition_point(|&r| r < bin_lower(b)) as u32)
            .collect();
        let end_at_or_below = (0..BINS)
            .map(|b| pseudo.partition_point(|&r| r <= bin_lower(b + 1)) as u32)
            .collect();
        RayFan {
            rel,
            usable: sorted && clear && !pseudo.is_empty(),
            front_only: angles_deg.iter().all(|a| a.abs() <= 90.0),
            first_at_or_above,
            end_at_or_below,
        }
    }

    pub fn len(&self) -> usize {
        self.rel.len()
    }

    /// The world-frame direction of ray `k` for a heading of sine `sin`, cosine `cos` (what
    /// the per-ray reference casts along; [`RayFan::cast`] computes all of them at once).
    #[cfg(any(test, feature = "reference"))]
    #[inline]
    pub fn direction(&self, k: usize, sin: f64, cos: f64) -> Vec2 {
        let r = self.rel[k];
        Vec2::new(r.x * cos - r.y * sin, r.x * sin + r.y * cos)
    }

    /// The bin holding pseudo-angle `v` (the first or last for values beyond (−2, 2]).
    #[inline]
    fn bin(v: f64) -> usize {
        (((v + 2.0) * (BINS as f64 / 4.0)) as i32).clamp(0, BINS as i32 - 1) as usize
    }

    /// A ray index at or below that of the first ray with pseudo-angle ≥ `v`: the first ray of
    /// `v`'s bin, so at most the rays of one bin (usually none) early.
    #[inline]
    fn first_ray_near(&self, v: f64) -> usize {
        self.first_at_or_above[Self::bin(v)] as usize
    }

    /// An index at or above one past the last ray with pseudo-angle ≤ `v`: one past the last
    /// ray of `v`'s bin.
    #[inline]
    fn end_of_rays_near(&self, v: f64) -> usize {
        self.end_at_or_below[Self::bin(v)] as usize
    }

    /// The index ranges (one or two, the second possibly empty) of the rays that may cross the
    /// arc of directions from robot-frame point `a` counter-clockwise to `b` (both seen from the
    /// origin; the arc is the shorter one), widened by [`ARC_SLACK`]. The ranges may hold a ray
    /// more at either end (they are rounded out to whole bins of the table, twice the slack
    /// beyond the arc, so that a bin boundary rounded the wrong way cannot cut them short): the
    /// exact test decides for those rays, so they cost a test and change no answer.
    #[inline]
    fn rays_between(&self, a: Vec2, b: Vec2) -> [Range<usize>; 2] {
        let n = self.rel.len();
        let every = [0..n, 0..0];
        let cross = a.cross(b);
        let (pa, pb) = (pseudo_angle(a), pseudo_angle(b));
        // Selects, not jumps: which way round an edge is seen is data.
        let counter_clockwise = cross > 0.0;
        let (mut lo, mut hi) = (
            select(counter_clockwise, pa, pb),
            select(counter_clockwise, pb, pa),
        );
        if !(counter_clockwise || cross < 0.0) {
            if a.dot(b) > 0.0 {
                // Collinear with the origin, on one side of it: one direction.
                (lo, hi) = (pa.min(pb), pa.max(pb));
            } else {
                // Through the origin (or degenerate): every ray.
                return every;
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return every;
        }
        let start = self.first_ray_near(lo - 2.0 * ARC_SLACK);
        let end = self.end_of_rays_near(hi + 2.0 * ARC_SLACK);
        if lo <= hi {
            [start..end.max(start), 0..0]
        } else {
            // The arc passes straight behind (the pseudo-angle wraps from 2 to −2).
            [start..n, 0..end]
        }
    }
}

/// Where a fan is cast from: a robot at `origin` whose heading has sine `sin` and cosine `cos`,
/// seeing up to `max_t`, ignoring robot `ignore` (itself).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Viewpoint {
    pub origin: Vec2,
    pub sin: f64,
    pub cos: f64,
    pub max_t: f64,
    pub ignore: Option<usize>,
}

impl Viewpoint {
    /// How far ahead of the robot (its frame's x) world-frame offset `p` lies.
    #[inline]
    fn ahead(&self, p: Vec2) -> f64 {
        p.x * self.cos + p.y * self.sin
    }

    /// World-frame offset `p` in the robot's frame (+x ahead).
    #[inline]
    fn in_robot_frame(&self, p: Vec2) -> Vec2 {
        Vec2::new(self.ahead(p), p.y * self.cos - p.x * self.sin)
    }
}

/// What a ray has hit so far, as one word so that the nearest-hit rule can be a select over a
/// run of rays: [`NOTHING`], a body's index, or [`ROBOT`] plus a robot's index.
type Nearest = u64;
const NOTHING: Nearest = u64::MAX;
const ROBOT: Nearest = 1 << 32;

/// The robots as a fan's broad phase over every robot ([`RayFan::visible_robots`]) reads them:
/// centres and [`culling_bounds`] as columns (a structure of arrays), filled once per sensing pass
/// for the rays' reach `max_t`, so that the test is a loop over contiguous arrays that the
/// compiler turns into vector instructions, two robots per instruction.
#[derive(Clone, Debug, Default)]
pub(crate) struct RobotColumns {
    max_t: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    radius: Vec<f64>,
    far_sq: Vec<f64>,
    behind: Vec<f64>,
}

impl RobotColumns {
    pub fn new(robots: &[RobotState], max_t: f64) -> RobotColumns {
        let mut columns = RobotColumns::default();
        columns.fill(robots, max_t);
        columns
    }

    /// The columns of `robots` seen by rays of reach `max_t`, reusing the buffers.
    pub fn fill(&mut self, robots: &[RobotState], max_t: f64) {
        self.max_t = max_t;
        self.x.clear();
        self.y.clear();
        self.radius.clear();
        self.far_sq.clear();
        self.behind.clear();
        for r in robots {
            let (far_sq, behind) = culling_bounds(max_t, r.radius);
            self.x.push(r.pose.x);
            self.y.push(r.pose.y);
            self.radius.push(r.radius);
            self.far_sq.push(far_sq);
            self.behind.push(behind);
        }
    }
}

/// `(far², behind)` of a disc of `radius` for rays of reach `max_t`: no ray reaches the disc
/// when its centre lies farther than `far` from the origin, nor, in a fan that looks ahead,
/// when it lies less than `behind` (negative) ahead. One unit of margin in both, so that
/// rounding in the exact tests can never admit a disc these rule out.
#[inline(always)]
fn culling_bounds(max_t: f64, radius: f64) -> (f64, f64) {
    let far = max_t + radius + 1.0;
    (far * far, -(radius + 1.0))
}

/// Reused buffers of [`RayFan::cast`] (no allocation per step once sized). Each ray's values
/// are kept in separate arrays, so that a run of rays is tested as a loop the compiler turns
/// into vector instructions.
#[derive(Clone, Debug, Default)]
pub(crate) struct FanScratch {
    dir_x: Vec<f64>,
    dir_y: Vec<f64>,
    best_t: Vec<f64>,
    best: Vec<Nearest>,
    /// The cast in which each static edge was last seen (deduplicates the gathering cells).
    seen: Vec<u32>,
    epoch: u32,
    /// The robots a fan may hit (within reach, not wholly behind), in index order.
    visible: Vec<usize>,
    /// Per robot, whether [`RayFan::disc_missed`] rules it out (all ones) or not (0).
    missed: Vec<u64>,
    /// Per visible robot, [`RayFan::robot_arcs`]' results.
    arcs: RobotArcs,
}

/// The visible robots' offsets from the origin and [`DiscArc`]s, as columns.
#[derive(Clone, Debug, Default)]
struct RobotArcs {
    x: Vec<f64>,
    y: Vec<f64>,
    radius: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// All ones where the bounds do not apply: the origin inside or near the disc, or the
    /// disc across straight behind (then [`RayFan::disc_ranges`] decides).
    special: Vec<u64>,
}

impl FanScratch {
    /// `test` on the rays `range`, keeping each ray's nearest hit.
    ///
    /// A run of odd length is tested with the slot after it: whole pairs of rays, so that the
    /// loop has no one-ray remainder, whose branches on the data would mispredict. The extra
    /// slot changes no answer: a ray there gets the exact test, like every ray of the range,
    /// and the spare slot after the last ray is never read.
    #[inline]
    fn test_rays(
        &mut self,
        range: Range<usize>,
        test: impl Fn(Vec2) -> (bool, f64),
        max_t: f64,
        owner: Nearest,
    ) {
        let range = range.start..range.end + (range.len() & 1);
        nearest_hits(
            &self.dir_x[range.clone()],
            &self.dir_y[range.clone()],
            &mut self.best_t[range.clone()],
            &mut self.best[range],
            test,
            max_t,
            owner,
        );
    }
}

/// `test` on each ray (its result as [`EdgeFromOrigin::hit`] gives it), then the nearest-hit rule
/// (`t ≤ max_t`, strictly nearer wins), as bit operations: which rays hit is data that jumps
/// would mispredict, and without jumps or selects the loop runs on vector registers, two rays
/// per instruction with the same operations per ray (the same bits). The slices are separate
/// arguments so that the compiler knows they do not overlap.
#[inline]
fn nearest_hits(
    dir_x: &[f64],
    dir_y: &[f64],
    best_t: &mut [f64],
    best: &mut [Nearest],
    test: impl Fn(Vec2) -> (bool, f64),
    max_t: f64,
    owner: Nearest,
) {
    // Whole pairs (see `FanScratch::test_rays`): the compiler then needs no remainder loop.
    debug_assert!(dir_x.len().is_multiple_of(2), "an odd run of rays");
    let n = dir_x.len() & !1;
    let (dir_x, dir_y, best_t, best) = (&dir_x[..n], &dir_y[..n], &mut best_t[..n], &mut best[..n]);
    for k in 0..n {
        let (hit, t) = test(Vec2::new(dir_x[k], dir_y[k]));
        let nearer = hit & (t <= max_t) & (t < best_t[k]);
        best_t[k] = select(nearer, t, best_t[k]);
        best[k] = (owner & mask(nearer)) | (best[k] & !mask(nearer));
    }
}

impl RayFan {
    /// The nearest hit of every ray cast `from` a robot: calls `out(k, hit)` for each ray in
    /// order. The same answers as [`Space::cast`] on each ray direction
    /// `(rel.x·cos − rel.y·sin, rel.x·sin + rel.y·cos)`.
    ///
    /// Inlined into its caller, so that `out` (called once a ray) is inlined in turn: a call a
    /// ray costs the world's sensing about a tenth more instructions (cachegrind, `sinar bench
    /// --smoke`).
    #[inline(always)]
    pub fn cast(
        &self,
        space: &Space<'_>,
        robots: &RobotColumns,
        from: &Viewpoint,
        scratch: &mut FanScratch,
        near: &mut NearEdges,
        mut out: impl FnMut(usize, Option<RayHit>),
    ) {
        let Viewpoint {
            origin,
            sin,
            cos,
            max_t,
            ignore,
        } = *from;
        let n = self.rel.len();
        // A spare slot after the rays, for runs of odd length ([`FanScratch::test_rays`]).
        if scratch.dir_x.len() != n + 1 {
            scratch.dir_x = vec![0.0; n + 1];
            scratch.dir_y = vec![0.0; n + 1];
            scratch.best_t = vec![f64::INFINITY; n + 1];
            scratch.best = vec![NOTHING; n + 1];
        }
        let (dir_x, dir_y) = (&mut scratch.dir_x[..n], &mut scratch.dir_y[..n]);
        for ((x, y), r) in dir_x.iter_mut().zip(dir_y).zip(&self.rel) {
            // `RayFan::direction`, over the slices.
            (*x, *y) = (r.x * cos - r.y * sin, r.x * sin + r.y * cos);
        }
        // The spare slot looks along the last ray (any direction would do).
        if n > 0 {
            (scratch.dir_x[n], scratch.dir_y[n]) = (scratch.dir_x[n - 1], scratch.dir_y[n - 1]);
        }
        // The robots any ray can hit: the broad phase of both paths below.
        let mut visible = std::mem::take(&mut scratch.visible);
        self.visible_robots(robots, from, &mut scratch.missed, &mut visible);
        if !self.usable {
            let space = Space {
                near_robots: Some(&visible),
                ..*space
            };
            for k in 0..n {
                let dir = Vec2::new(scratch.dir_x[k], scratch.dir_y[k]);
                out(k, space.cast(origin, dir, max_t, ignore));
            }
            scratch.visible = visible;
            return;
        }
        scratch.best_t.fill(f64::INFINITY);
        scratch.best.fill(NOTHING);
        self.cast_edges(space, from, scratch, near);

        // Discs and moving bodies, in index order (after every edge, as in `Space::cast`).
        for &b in space.dynamic {
            let body = &space.bodies[b];
            if !body.is_present() {
                continue;
            }
            let shape = body.shape();
            let owner = b as Nearest;
            let Some((centre, radius)) = shape.as_disc() else {
                // A moving polygon: every ray, through the shape's own test.
                for k in 0..n {
                    let dir = Vec2::new(scratch.dir_x[k], scratch.dir_y[k]);
                    if let Some(t) = shape.ray_hit(origin, dir)
                        && t <= max_t
                        && t < scratch.best_t[k]
                    {
                        scratch.best_t[k] = t;
                        scratch.best[k] = owner;
                    }
                }
                continue;
            };
            if !self.disc_missed(from, centre - origin, radius) {
                self.cast_circle(from, centre, radius, owner, scratch);
            }
        }

        // Robots, in index order.
        self.cast_robots(robots, &visible, from, scratch);
        scratch.visible = visible;

        for k in 0..n {
            let distance = scratch.best_t[k];
            let hit = match scratch.best[k] {
                NOTHING => None,
                j if j >= ROBOT => Some(RayHit {
                    distance,
                    object: ObjectRef::Robot((j - ROBOT) as usize),
                    hue: space.robot_hue,
                }),
                b => Some(RayHit {
                    distance,
                    object: body_ref(b as usize, space.n_objects),
                    hue: space.bodies[b as usize].hue(),
                }),
            };
            out(k, hit);
        }
    }

    /// Whether no ray can hit a disc of `radius` at offset `p` (world frame) from the origin:
    /// it is out of reach, or wholly behind a fan that looks ahead. Without a branch.
    #[inline(always)]
    fn disc_missed(&self, from: &Viewpoint, p: Vec2, radius: f64) -> bool {
        let (far_sq, behind) = culling_bounds(from.max_t, radius);
        self.missed_within(from, p, far_sq, behind)
    }

    /// [`RayFan::disc_missed`] from the disc's [`culling_bounds`].
    #[inline(always)]
    fn missed_within(&self, from: &Viewpoint, p: Vec2, far_sq: f64, behind: f64) -> bool {
        (p.length_sq() > far_sq) | (self.front_only & (from.ahead(p) < behind))
    }

    /// The ranges of rays (as [`RayFan::rays_between`] gives them) that may hit a disc of
    /// `radius` at offset `p` (world frame) from the origin, one that
    /// [`RayFan::disc_missed`] does not rule out; every ray when the origin is inside or very
    /// near the disc. From [`disc_pseudo_angles`] (one pseudo-angle and a half-width: fewer
    /// divisions and square roots than the two ends of the tangent segment), except across
    /// straight behind, where the pseudo-angle wraps: there from the tangent segment.
    #[inline]
    fn disc_ranges(&self, from: &Viewpoint, p: Vec2, radius: f64) -> [Range<usize>; 2] {
        let arc = DiscArc::new(from.in_robot_frame(p), p.length_sq(), radius);
        if arc.near {
            return [0..self.rel.len(), 0..0];
        }
        if arc.wraps() {
            let (a, b) = tangent_segment(from.in_robot_frame(p), p.length_sq(), radius);
            return self.rays_between(a, b);
        }
        [self.rays_within(arc.lo, arc.hi), 0..0]
    }

    /// The rays whose pseudo-angles may lie within [`lo`, `hi`] (no wrap), widened by the slack
    /// and rounded out to the table's bins.
    #[inline]
    fn rays_within(&self, lo: f64, hi: f64) -> Range<usize> {
        let start = self.first_ray_near(lo - 2.0 * ARC_SLACK);
        let end = self.end_of_rays_near(hi + 2.0 * ARC_SLACK);
        start..end.max(start)
    }

    /// A disc (a disc body or a robot) that [`RayFan::disc_missed`] does not rule out, tested
    /// against the rays of its angular range.
    #[inline]
    fn cast_circle(
        &self,
        from: &Viewpoint,
        centre: Vec2,
        radius: f64,
        owner: Nearest,
        scratch: &mut FanScratch,
    ) {
        let ranges = self.disc_ranges(from, centre - from.origin, radius);
        let circle = CircleFromOrigin::new(from.origin, centre, radius);
        for range in ranges {
            scratch.test_rays(range, |dir| circle.hit(dir), from.max_t, owner);
        }
    }

    /// The `visible` robots, in their order, each tested against the rays of its angular
    /// range as [`RayFan::cast_circle`] tests a disc: the arcs of all of them first,
    /// in one pass over columns that the compiler turns into vector instructions
    /// ([`RayFan::robot_arcs`]), then each robot's rays.
    fn cast_robots(
        &self,
        robots: &RobotColumns,
        visible: &[usize],
        from: &Viewpoint,
        scratch: &mut FanScratch,
    ) {
        if visible.is_empty() {
            // One robot alone, or none in sight: nothing to set up.
            return;
        }
        let mut arcs = std::mem::take(&mut scratch.arcs);
        self.robot_arcs(robots, visible, from, &mut arcs);
        let ranges = arcs.lo.iter().zip(&arcs.hi).zip(&arcs.special);
        for ((&j, &radius), ((&lo, &hi), &special)) in visible.iter().zip(&arcs.radius).zip(ranges)
        {
            let owner = ROBOT | j as Nearest;
            // The centre itself, not origin + offset, which can differ in the last bit.
            let centre = Vec2::new(robots.x[j], robots.y[j]);
            if special != 0 {
                self.cast_circle(from, centre, radius, owner, scratch);
                continue;
            }
            let circle = CircleFromOrigin::new(from.origin, centre, radius);
            let rays = self.rays_within(lo, hi);
            scratch.test_rays(rays, |dir| circle.hit(dir), from.max_t, owner);
        }
        scratch.arcs = arcs;
    }

    /// For each of the `visible` robots: its offset from the origin, its radius, and the
    /// [`DiscArc`] that [`RayFan::disc_ranges`] would compute (the same function, so the same
    /// bits), marked `special` where `disc_ranges` takes another way than the arc's bounds.
    fn robot_arcs(
        &self,
        robots: &RobotColumns,
        visible: &[usize],
        from: &Viewpoint,
        arcs: &mut RobotArcs,
    ) {
        let m = visible.len();
        arcs.x.clear();
        arcs.y.clear();
        arcs.radius.clear();
        for &j in visible {
            arcs.x.push(robots.x[j] - from.origin.x);
            arcs.y.push(robots.y[j] - from.origin.y);
            arcs.radius.push(robots.radius[j]);
        }
        arcs.lo.resize(m, 0.0);
        arcs.hi.resize(m, 0.0);
        arcs.special.resize(m, 0);
        let (x, y, radius) = (&arcs.x[..m], &arcs.y[..m], &arcs.radius[..m]);
        let out = arcs.lo[..m]
            .iter_mut()
            .zip(&mut arcs.hi[..m])
            .zip(&mut arcs.special[..m]);
        for (i, ((lo, hi), special)) in out.enumerate() {
            let p = Vec2::new(x[i], y[i]);
            let arc = DiscArc::new(from.in_robot_frame(p), p.length_sq(), radius[i]);
            (*lo, *hi) = (arc.lo, arc.hi);
            *special = mask(arc.near | arc.wraps());
        }
    }

    /// Fills `out` with the robots, in index order, that a ray cast `from` can hit: not the
    /// robot itself, within reach, and not wholly behind a fan that looks ahead
    /// ([`RayFan::disc_missed`], with its [`culling_bounds`] read from the columns). Two passes, so that the first, the geometry, is a loop over `robots`' columns
    /// without a branch, which the compiler turns into vector instructions; the second keeps
    /// the robots it did not rule out, also without a branch.
    fn visible_robots(
        &self,
        robots: &RobotColumns,
        from: &Viewpoint,
        missed: &mut Vec<u64>,
        out: &mut Vec<usize>,
    ) {
        assert_eq!(
            robots.max_t.to_bits(),
            from.max_t.to_bits(),
            "the robots' columns are filled for another reach"
        );
        let n = robots.x.len();
        missed.resize(n, 0);
        let missed = &mut missed[..n];
        let (x, y) = (&robots.x[..n], &robots.y[..n]);
        let (far_sq, behind) = (&robots.far_sq[..n], &robots.behind[..n]);
        for (j, m) in missed.iter_mut().enumerate() {
            let offset = Vec2::new(x[j], y[j]) - from.origin;
            *m = mask(self.missed_within(from, offset, far_sq[j], behind[j]));
        }
        if let Some(m) = from.ignore.and_then(|i| missed.get_mut(i)) {
            *m = u64::MAX;
        }
        keep_without_branch(out, n, missed.iter().map(|&m| m == 0).enumerate());
    }

    /// Every present static edge within reach, tested against the rays of its angular range.
    fn cast_edges(
        &self,
        space: &Space<'_>,
        from: &Viewpoint,
        scratch: &mut FanScratch,
        near: &mut NearEdges,
    ) {
        let (origin, max_t) = (from.origin, from.max_t);
        // A hit within `max_t` lies within `max_t` of the origin; the margin only absorbs the
        // rounding of the distance test below.
        let reach = max_t * (1.0 + 1e-9) + 1e-9;
        let margin = NEAR_EDGES_MARGIN * reach;
        let moved = origin - near.centre;
        if near.generation != space.grid.generation() || moved.length_sq() > margin * margin {
            gather_near_edges(space, origin, reach + margin, scratch, near);
        }
        for &i in &near.edges {
            let (edge, e) = space.grid.edge(i as usize);
            if !space.bodies[edge.owner as usize].is_present() {
                continue;
            }
            let a = edge.a - origin;
            if !within(a, e, reach) {
                continue;
            }
            let (ra, rb) = (from.in_robot_frame(a), from.in_robot_frame(a + e));
            if self.front_only && ra.x < -1e-6 && rb.x < -1e-6 {
                // Wholly behind a fan that looks ahead.
                continue;
            }
            let owner = edge.owner as Nearest;
            let test = EdgeFromOrigin::new(origin, edge.a, e);
            for range in self.rays_between(ra, rb) {
                scratch.test_rays(range, |dir| test.hit(dir), max_t, owner);
            }
        }
    }
}

/// Fills `out` with the indices of the `candidates` marked to keep (`(index, keep)`), in their
/// order, without a branch per candidate (which of a hundred robots are kept is data, different
/// for every robot, that jumps would mispredict): each is written, and kept by advancing the
/// count. There are at most `most` candidates.
fn keep_without_branch(
    out: &mut Vec<usize>,
    most: usize,
    candidates: impl IntoIterator<Item = (usize, bool)>,
) {
    out.clear();
    out.resize(most, 0);
    let mut count = 0;
    for (j, keep) in candidates {
        out[count] = j;
        count += usize::from(keep);
    }
    out.truncate(count);
}

mod discs;
mod near_edges;
mod pseudo_angle;
#[cfg(test)]
mod tests;

use discs::*;
pub(crate) use near_edges::NearEdges;
use near_edges::*;
use pseudo_angle::pseudo_angle;

/// Fills `near` with the static edges (present or not: presence changes) within `reach` of
/// `centre`, from the grid's gathering cells, each once, in index order.
fn gather_near_edges(
    space: &Space<'_>,
    centre: Vec2,
    reach: f64,
    scratch: &mut FanScratch,
    near: &mut NearEdges,
) {
    let edges = space.grid.edge_count();
    if scratch.seen.len() != edges || scratch.epoch == u32::MAX {
        scratch.seen.clear();
        scratch.seen.resize(edges, 0);
        scratch.epoch = 0;
    }
    scratch.epoch += 1;
    let epoch = scratch.epoch;
    near.edges.clear();
    // Room for every edge at once: the list never grows during a run.
    near.edges.reserve(edges);
    let margin = Vec2::new(reach, reach);
    space
        .grid
        .for_edges_in(centre - margin, centre + margin, |i, edge, e| {
            if scratch.seen[i] != epoch {
                scratch.seen[i] = epoch;
                if within(edge.a - centre, e, reach) {
                    near.edges.push(i as u32);
                }
            }
        });
    near.edges.sort_unstable();
    near.centre = centre;
    near.generation = space.grid.generation();
}
