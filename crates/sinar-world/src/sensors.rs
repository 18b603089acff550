//! Ray casting and sensor readings.
//!
//! Static polygon edges live in a uniform grid ([`crate::grid::EdgeGrid`]); discs, moving objects
//! and robots are few and tested one by one. `Space::cast` casts one ray through the grid;
//! sensing casts a robot's rays together (`fan.rs`), with the same answers.
//! `Space::cast_brute_force` tests everything and is the reference the grid is checked against
//! (built for tests and with the `reference` feature).

use crate::bodies::{ObjectRef, ObjectState, RobotState, body_ref};
use crate::geometry::{Vec2, ray_circle};
use crate::grid::EdgeGrid;
use serde::{Deserialize, Serialize};

/// The first thing a ray meets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayHit {
    /// Distance from the ray's origin (the robot's centre) to the hit.
    pub distance: f64,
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

/// Distance reading of a ray whose true hit is at `hit` (from the centre) plus `noise`:
/// clamp((hit + noise − radius)/range, 0, 1).
pub fn distance_reading(hit: f64, noise: f64, radius: f64, range: f64) -> f64 {
    ((hit + noise - radius) / range).clamp(0.0, 1.0)
}

/// The contact sensor nearest a bearing (degrees from the heading), or `None` when the bearing
/// lies outside the field of view (a rear contact).
pub fn sensor_for_bearing(bearing_deg: f64, rays: usize, fov_deg: f64) -> Option<usize> {
    let half = fov_deg / 2.0;
    if bearing_deg.abs() > half + 1e-12 {
        return None;
    }
    if rays <= 1 {
        return Some(0);
    }
    let step = fov_deg / (rays - 1) as f64;
    Some((((bearing_deg + half) / step).round().max(0.0) as usize).min(rays - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_map_to_the_nearest_sensor() {
        assert_eq!(sensor_for_bearing(-90.0, 67, 180.0), Some(0));
        assert_eq!(sensor_for_bearing(0.0, 67, 180.0), Some(33));
        assert_eq!(sensor_for_bearing(90.0, 67, 180.0), Some(66));
        assert_eq!(sensor_for_bearing(1.0, 67, 180.0), Some(33));
        assert_eq!(sensor_for_bearing(2.0, 67, 180.0), Some(34));
        assert_eq!(sensor_for_bearing(90.5, 67, 180.0), None);
        assert_eq!(sensor_for_bearing(-135.0, 67, 180.0), None);
    }

    #[test]
    fn readings_clamp() {
        assert_eq!(distance_reading(53.0, 0.0, 3.0, 50.0), 1.0);
        assert_eq!(distance_reading(28.0, 0.0, 3.0, 50.0), 0.5);
        assert_eq!(distance_reading(3.5, -5.0, 3.0, 50.0), 0.0);
        assert_eq!(distance_reading(52.0, 5.0, 3.0, 50.0), 1.0);
    }
}
