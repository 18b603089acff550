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
//! which tests to skip, and they are widened by one ray on each side, far more than any rounding
//! in them. The one difference the order could make is between two *different* edges hit at
//! exactly the same distance (a ray through the point where two bodies touch), where the grid
//! keeps the first in traversal order and the fan the first in gathering order; the equivalence
//! test (`tests/raycast.rs`) and the recorded fingerprints (`sinar-lab/tests/equivalence.rs`)
//! check that this does not happen in random worlds nor in the bundled environments.

use crate::ObjectRef;
use crate::geometry::{EdgeFromOrigin, Vec2, ray_circle};
use crate::sensors::{RayHit, Space, body_ref};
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

/// A monotone stand-in for the angle of `p` (robot frame, +x ahead) in (−180°, 180°], without
/// trigonometry: (−2, 2], 0 ahead, ±1 abeam, 2 straight behind (the "diamond angle").
#[inline]
fn pseudo_angle(p: Vec2) -> f64 {
    let q = p.y / (p.x.abs() + p.y.abs());
    if p.x >= 0.0 {
        q
    } else if p.y >= 0.0 {
        2.0 - q
    } else {
        -2.0 - q
    }
}

/// The rays of one robot, relative to its heading, with the lookup tables of their angles.
#[derive(Clone, Debug)]
pub(crate) struct RayFan {
    /// Unit directions relative to a heading of 0, ray 0 first.
    rel: Vec<Vec2>,
    /// Their pseudo-angles, increasing when `usable`.
    pseudo: Vec<f64>,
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
            pseudo,
            first_at_or_above,
            end_at_or_below,
        }
    }

    pub fn len(&self) -> usize {
        self.rel.len()
    }

    /// The world-frame direction of ray `k` for a heading of sine `sin`, cosine `cos`.
    #[inline]
    pub fn direction(&self, k: usize, sin: f64, cos: f64) -> Vec2 {
        let r = self.rel[k];
        Vec2::new(r.x * cos - r.y * sin, r.x * sin + r.y * cos)
    }

    #[inline]
    fn bin(v: f64) -> usize {
        (((v + 2.0) * (BINS as f64 / 4.0)) as usize).min(BINS - 1)
    }

    /// The first ray with pseudo-angle ≥ `v`: the table's guess, corrected.
    #[inline]
    fn first_ray_from(&self, v: f64) -> usize {
        let r = &self.pseudo;
        let mut k = self.first_at_or_above[Self::bin(v)] as usize;
        while k > 0 && r[k - 1] >= v {
            k -= 1;
        }
        while k < r.len() && r[k] < v {
            k += 1;
        }
        k
    }

    /// One past the last ray with pseudo-angle ≤ `v`.
    #[inline]
    fn end_of_rays_to(&self, v: f64) -> usize {
        let r = &self.pseudo;
        let mut k = self.end_at_or_below[Self::bin(v)] as usize;
        while k < r.len() && r[k] <= v {
            k += 1;
        }
        while k > 0 && r[k - 1] > v {
            k -= 1;
        }
        k
    }

    /// The index ranges (one or two, the second possibly empty) of the rays that may cross the
    /// arc of directions from robot-frame point `a` counter-clockwise to `b` (both seen from the
    /// origin; the arc is the shorter one), widened by [`ARC_SLACK`].
    #[inline]
    fn rays_between(&self, a: Vec2, b: Vec2) -> [Range<usize>; 2] {
        let n = self.rel.len();
        let every = [0..n, 0..0];
        let cross = a.cross(b);
        let (lo, hi) = if cross > 0.0 {
            (pseudo_angle(a), pseudo_angle(b))
        } else if cross < 0.0 {
            (pseudo_angle(b), pseudo_angle(a))
        } else if a.dot(b) > 0.0 {
            // Collinear with the origin, on one side of it: one direction.
            let (pa, pb) = (pseudo_angle(a), pseudo_angle(b));
            (pa.min(pb), pa.max(pb))
        } else {
            // Through the origin (or degenerate): every ray.
            return every;
        };
        if !(lo.is_finite() && hi.is_finite()) {
            return every;
        }
        let start = self.first_ray_from(lo - ARC_SLACK);
        let end = self.end_of_rays_to(hi + ARC_SLACK);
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

/// What a ray has hit so far.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Nearest {
    Nothing,
    Body(u32),
    Robot(u32),
}

/// Reused buffers of [`RayFan::cast`] (no allocation per step once sized).
#[derive(Clone, Debug, Default)]
pub(crate) struct FanScratch {
    dirs: Vec<Vec2>,
    best_t: Vec<f64>,
    best: Vec<Nearest>,
    /// The cast in which each static edge was last seen (deduplicates the gathering cells).
    seen: Vec<u32>,
    epoch: u32,
}

impl RayFan {
    /// The nearest hit of every ray cast `from` a robot: calls `out(k, hit)` for each ray in
    /// order. The same answers as [`Space::cast`] on each ray direction
    /// `(rel.x·cos − rel.y·sin, rel.x·sin + rel.y·cos)`.
    pub fn cast(
        &self,
        space: &Space<'_>,
        from: &Viewpoint,
        scratch: &mut FanScratch,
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
        if scratch.dirs.len() != n {
            scratch.dirs = vec![Vec2::ZERO; n];
            scratch.best_t = vec![f64::INFINITY; n];
            scratch.best = vec![Nearest::Nothing; n];
        }
        for (k, dir) in scratch.dirs.iter_mut().enumerate() {
            *dir = self.direction(k, sin, cos);
        }
        if !self.usable {
            for (k, &dir) in scratch.dirs.iter().enumerate() {
                out(k, space.cast(origin, dir, max_t, ignore));
            }
            return;
        }
        scratch.best_t.fill(f64::INFINITY);
        scratch.best.fill(Nearest::Nothing);
        let to_robot_frame = |p: Vec2| Vec2::new(p.x * cos + p.y * sin, p.y * cos - p.x * sin);

        self.cast_edges(space, origin, max_t, &to_robot_frame, scratch);
        let FanScratch {
            dirs, best_t, best, ..
        } = scratch;
        let mut consider = |k: usize, t: f64, what: Nearest| {
            if t <= max_t && t < best_t[k] {
                best_t[k] = t;
                best[k] = what;
            }
        };

        // Discs and moving bodies, in index order (after every edge, as in `Space::cast`).
        for &b in space.dynamic {
            let body = &space.bodies[b];
            if !body.is_present() {
                continue;
            }
            let shape = body.shape();
            let ranges = match shape.as_disc() {
                Some((centre, radius)) => disc_arc(
                    centre - origin,
                    radius,
                    max_t,
                    self.front_only,
                    &to_robot_frame,
                )
                .map_or([0..0, 0..0], |(a, b)| self.rays_between(a, b)),
                None => [0..n, 0..0],
            };
            for k in ranges.into_iter().flatten() {
                if let Some(t) = shape.ray_hit(origin, dirs[k]) {
                    consider(k, t, Nearest::Body(b as u32));
                }
            }
        }

        // Robots, in index order.
        let mut robot = |j: usize| {
            if Some(j) == ignore {
                return;
            }
            let r = &space.robots[j];
            let centre = r.pose.position();
            let Some((a, b)) = disc_arc(
                centre - origin,
                r.radius,
                max_t,
                self.front_only,
                &to_robot_frame,
            ) else {
                return;
            };
            for k in self.rays_between(a, b).into_iter().flatten() {
                if let Some(t) = ray_circle(origin, dirs[k], centre, r.radius) {
                    consider(k, t, Nearest::Robot(j as u32));
                }
            }
        };
        match space.near_robots {
            Some(near) => near.iter().for_each(|&j| robot(j)),
            None => (0..space.robots.len()).for_each(&mut robot),
        }

        for k in 0..n {
            let hit = match scratch.best[k] {
                Nearest::Nothing => None,
                Nearest::Body(b) => Some(RayHit {
                    distance: scratch.best_t[k],
                    object: body_ref(b as usize, space.n_objects),
                    hue: space.bodies[b as usize].hue(),
                }),
                Nearest::Robot(j) => Some(RayHit {
                    distance: scratch.best_t[k],
                    object: ObjectRef::Robot(j as usize),
                    hue: space.robot_hue,
                }),
            };
            out(k, hit);
        }
    }

    /// Every present static edge within reach, tested against the rays of its angular range.
    fn cast_edges(
        &self,
        space: &Space<'_>,
        origin: Vec2,
        max_t: f64,
        to_robot_frame: &impl Fn(Vec2) -> Vec2,
        scratch: &mut FanScratch,
    ) {
        let edges = space.grid.edge_count();
        if scratch.seen.len() != edges || scratch.epoch == u32::MAX {
            scratch.seen.clear();
            scratch.seen.resize(edges, 0);
            scratch.epoch = 0;
        }
        scratch.epoch += 1;
        let epoch = scratch.epoch;
        let FanScratch {
            dirs,
            best_t,
            best,
            seen,
            ..
        } = scratch;
        // A hit within `max_t` lies within `max_t` of the origin; the margin only absorbs the
        // rounding of the distance test below.
        let reach = max_t * (1.0 + 1e-9) + 1e-9;
        let margin = Vec2::new(reach, reach);
        space
            .grid
            .for_edges_in(origin - margin, origin + margin, |i, edge, e| {
                if seen[i] == epoch {
                    return;
                }
                seen[i] = epoch;
                if !space.bodies[edge.owner as usize].is_present() {
                    return;
                }
                let a = edge.a - origin;
                // The point of the edge nearest the origin.
                let len_sq = e.length_sq();
                let s = if len_sq > 0.0 {
                    (-a.dot(e) / len_sq).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                if (a + e * s).length_sq() > reach * reach {
                    return;
                }
                let (ra, rb) = (to_robot_frame(a), to_robot_frame(a + e));
                if self.front_only && ra.x < -1e-6 && rb.x < -1e-6 {
                    // Wholly behind a fan that looks ahead.
                    return;
                }
                let owner = Nearest::Body(edge.owner);
                let test = EdgeFromOrigin::new(origin, edge.a, e);
                for range in self.rays_between(ra, rb) {
                    let rays = dirs[range.clone()]
                        .iter()
                        .zip(&mut best_t[range.clone()])
                        .zip(&mut best[range]);
                    for ((&dir, best_t), best) in rays {
                        // `ray_edge` then the nearest-hit rule, as selects: which rays hit
                        // is data that branches would mispredict.
                        let (hit, t) = test.hit(dir);
                        let nearer = hit & (t <= max_t) & (t < *best_t);
                        *best_t = if nearer { t } else { *best_t };
                        *best = if nearer { owner } else { *best };
                    }
                }
            });
    }
}

/// The tangent segment of a disc at offset `p` (world frame) from the origin, in the robot frame:
/// the segment through the centre, perpendicular to `p`, that subtends the same angle as the disc.
/// `None` when the disc is out of reach; a segment through the origin (every ray) when the origin
/// is inside or very near the disc.
#[inline]
fn disc_arc(
    p: Vec2,
    radius: f64,
    max_t: f64,
    front_only: bool,
    to_robot_frame: &impl Fn(Vec2) -> Vec2,
) -> Option<(Vec2, Vec2)> {
    let d_sq = p.length_sq();
    let far = max_t + radius + 1.0;
    if d_sq > far * far {
        return None;
    }
    let pr = to_robot_frame(p);
    if front_only && pr.x < -(radius + 1.0) {
        // Wholly behind a fan that looks ahead.
        return None;
    }
    if d_sq <= 2.25 * radius * radius {
        return Some((Vec2::new(1.0, 0.0), Vec2::new(-1.0, 0.0)));
    }
    let d = d_sq.sqrt();
    // D·tan(asin(r/D)), widened a little for rounding.
    let half = radius * d / (d_sq - radius * radius).sqrt() * (1.0 + 1e-6) + 1e-9;
    let normal = Vec2::new(-pr.y, pr.x) * (half / d);
    Some((pr - normal, pr + normal))
}
