//! One ray against everything in the world: the static edges through the grid, the discs,
//! moving objects and robots one by one. `Space::cast_brute_force` tests everything and is the
//! reference the grid is checked against (built for tests and with the `reference` feature).

use super::grid::EdgeGrid;
use super::primitives::ray_circle;
use super::{RayCast, RayHit};
use crate::bodies::{ObjectRef, ObjectState, RobotState, body_ref};
use crate::geometry::Vec2;

/// A borrowed view of what rays can hit.
pub(crate) struct Space<'a> {
    pub grid: &'a EdgeGrid,
    pub bodies: &'a [ObjectState],
    /// Bodies not in the grid: discs and moving objects.
    pub dynamic: &'a [usize],
    pub robots: &'a [RobotState],
    /// If set, the only robots [`Space::cast`] tests, in increasing index order: a broad phase
    /// that must contain every robot a ray could hit within its range (the fan's visible
    /// robots, for its per-ray path). `None` tests every robot.
    pub near_robots: Option<&'a [usize]>,
    pub n_objects: usize,
    pub robot_hue: f64,
}

impl Space<'_> {
    /// The nearest hit within `max_t` along unit `dir`, ignoring robot `ignore` (the caster).
    pub fn cast(
        &self,
        origin: Vec2,
        dir: Vec2,
        max_t: f64,
        ignore: Option<usize>,
    ) -> Option<RayHit> {
        let bodies = self.bodies;
        let mut best: Option<(f64, ObjectRef, f64)> = self
            .grid
            .cast(origin, dir, max_t, |owner| {
                bodies[owner as usize].is_present()
            })
            .map(|(t, owner)| {
                let o = owner as usize;
                (t, body_ref(o, self.n_objects), bodies[o].hue())
            });
        let mut consider = |t: f64, what: ObjectRef, hue: f64| {
            if t <= max_t && best.is_none_or(|(b, _, _)| t < b) {
                best = Some((t, what, hue));
            }
        };
        for &b in self.dynamic {
            let body = &bodies[b];
            if body.is_present()
                && let Some(t) = body.shape().ray_hit(origin, dir)
            {
                consider(t, body_ref(b, self.n_objects), body.hue());
            }
        }
        let mut robot = |j: usize, r: &RobotState| {
            if Some(j) != ignore
                && let Some(t) = ray_circle(origin, dir, r.pose.position(), r.radius)
            {
                consider(t, ObjectRef::Robot(j), self.robot_hue);
            }
        };
        match self.near_robots {
            // Same robots in the same order as the full loop, minus those out of reach: the
            // answer is bit-identical.
            Some(near) => near.iter().for_each(|&j| robot(j, &self.robots[j])),
            None => self
                .robots
                .iter()
                .enumerate()
                .for_each(|(j, r)| robot(j, r)),
        }
        best.map(|(distance, object, hue)| RayHit {
            distance,
            object,
            hue,
        })
    }

    /// The same answer as [`Space::cast`], by testing every edge of every present body.
    #[cfg(any(test, feature = "reference"))]
    pub fn cast_brute_force(
        &self,
        origin: Vec2,
        dir: Vec2,
        max_t: f64,
        ignore: Option<usize>,
    ) -> Option<RayHit> {
        let mut best: Option<RayHit> = None;
        let mut consider = |t: f64, object: ObjectRef, hue: f64| {
            if t <= max_t && best.is_none_or(|b| t < b.distance) {
                best = Some(RayHit {
                    distance: t,
                    object,
                    hue,
                });
            }
        };
        for (b, body) in self.bodies.iter().enumerate() {
            if body.is_present()
                && let Some(t) = body.shape().ray_hit(origin, dir)
            {
                consider(t, body_ref(b, self.n_objects), body.hue());
            }
        }
        for (j, r) in self.robots.iter().enumerate() {
            if Some(j) != ignore
                && let Some(t) = ray_circle(origin, dir, r.pose.position(), r.radius)
            {
                consider(t, ObjectRef::Robot(j), self.robot_hue);
            }
        }
        best
    }
}
