//! What the robots sense at the end of an iteration (ch. 3.2), and the ray queries of the
//! tools on the same geometry.

use super::*;
use crate::math;

impl World {
    /// The nearest hit along a ray from `origin` at `angle_deg` (absolute) within `max_range`
    /// of the origin, ignoring robot `ignore_robot` (the caster). Uses the grid.
    pub fn cast_ray(
        &self,
        origin: Vec2,
        angle_deg: f64,
        max_range: f64,
        ignore_robot: Option<usize>,
    ) -> Option<RayHit> {
        self.space().cast(
            origin,
            Vec2::from_angle_deg(angle_deg),
            max_range,
            ignore_robot,
        )
    }

    /// [`World::cast_ray`] by testing every edge (the reference implementation; for tests and
    /// with the `reference` feature).
    #[cfg(any(test, feature = "reference"))]
    pub fn cast_brute_force(
        &self,
        origin: Vec2,
        angle_deg: f64,
        max_range: f64,
        ignore_robot: Option<usize>,
    ) -> Option<RayHit> {
        self.space().cast_brute_force(
            origin,
            Vec2::from_angle_deg(angle_deg),
            max_range,
            ignore_robot,
        )
    }

    /// The true (noise-free) hit of every ray of robot `robot`, cast together as sensing does
    /// (`ray::fan`).
    pub fn scan(&self, robot: usize) -> Result<Vec<Option<RayHit>>, WorldError> {
        let from = self.viewpoint(robot)?;
        let mut hits = vec![None; self.fan.len()];
        let (mut scratch, mut near) = (FanScratch::default(), NearEdges::default());
        self.fan.cast(
            &self.space(),
            &RobotColumns::new(&self.robots, from.max_t),
            &from,
            &mut scratch,
            &mut near,
            |k, hit| hits[k] = hit,
        );
        Ok(hits)
    }

    /// [`World::scan`] with one grid traversal per ray along the same directions: the
    /// reference the fan is tested against (for tests and with the `reference` feature).
    #[cfg(any(test, feature = "reference"))]
    pub fn scan_per_ray(&self, robot: usize) -> Result<Vec<Option<RayHit>>, WorldError> {
        let from = self.viewpoint(robot)?;
        // Every robot: the reference has no broad phase (the fan runs its own).
        let space = self.space();
        Ok((0..self.fan.len())
            .map(|k| {
                let dir = self.fan.direction(k, from.sin, from.cos);
                space.cast(from.origin, dir, from.max_t, from.ignore)
            })
            .collect())
    }

    /// Where robot `robot`'s rays are cast from, ignoring itself.
    pub(super) fn viewpoint(&self, robot: usize) -> Result<Viewpoint, WorldError> {
        let r = self
            .robots
            .get(robot)
            .ok_or(WorldError::NoSuchRobot(robot))?;
        let (sin, cos) = math::sin_cos(r.pose.heading_deg.to_radians());
        Ok(Viewpoint {
            origin: r.pose.position(),
            sin,
            cos,
            max_t: r.radius + self.params.range,
            ignore: Some(robot),
        })
    }

    /// Every ray of robot `robot`: true geometry plus the readings of the latest frame.
    pub fn ray_report(&self, robot: usize) -> Result<Vec<RayReport>, WorldError> {
        let r = self
            .robots
            .get(robot)
            .ok_or(WorldError::NoSuchRobot(robot))?;
        let frame = &self.frames[robot];
        // The same casts as sensing, so the report shows what the readings came from.
        let hits = self.scan(robot)?;
        Ok(self
            .angles_deg
            .iter()
            .zip(hits)
            .enumerate()
            .map(|(i, (&a, hit))| {
                let world_angle = r.pose.heading_deg + a;
                RayReport {
                    index: i,
                    angle_deg: a,
                    world_angle_deg: world_angle,
                    range: hit.map(|h| h.distance),
                    object: hit.map(|h| h.object),
                    hue: hit.map(|h| h.hue),
                    distance_reading: frame.distances[i],
                    colour_reading: frame.colours[i],
                }
            })
            .collect())
    }

    pub(super) fn sense_all(&mut self) {
        let max_t = self.params.radius + self.params.range;
        let (radius, range) = (self.params.radius, self.params.range);
        let Scratch {
            fan: scratch,
            robot_columns,
            near_edges,
            ..
        } = &mut self.scratch;
        robot_columns.fill(&self.robots, max_t);
        // A clone starts without the robots' edge lists.
        near_edges.resize_with(self.robots.len(), NearEdges::default);
        for (i, near) in near_edges.iter_mut().enumerate() {
            let r = self.robots[i];
            let origin = r.pose.position();
            // One sin/cos per robot: the fan rotates its precomputed relative directions.
            let (sin, cos) = math::sin_cos(r.pose.heading_deg.to_radians());
            let space = Space {
                grid: &self.grid,
                bodies: &self.bodies,
                dynamic: &self.dynamic,
                robots: &self.robots,
                // The fan runs the robots' broad phase itself.
                near_robots: None,
                n_objects: self.n_objects,
                robot_hue: ROBOT_HUE,
            };
            let frame = &mut self.frames[i];
            let rays = frame.distances.len();
            let true_ranges = &mut self.true_ranges[i * rays..(i + 1) * rays];
            let (noise, rng) = (self.noise, &mut self.rng);
            let from = Viewpoint {
                origin,
                sin,
                cos,
                max_t,
                ignore: Some(i),
            };
            self.fan
                .cast(&space, robot_columns, &from, scratch, near, |k, hit| {
                    // One noise draw per ray that hits, in ray order.
                    let (d, c, t) = match hit {
                        Some(h) => {
                            let noise = noise.map_or(0.0, |sd| normal(rng, 0.0, sd));
                            (
                                distance_reading(h.distance, noise, radius, range),
                                h.hue / 360.0,
                                h.distance,
                            )
                        }
                        None => (1.0, 0.0, f64::INFINITY),
                    };
                    frame.distances[k] = d;
                    frame.colours[k] = c;
                    true_ranges[k] = t;
                });
        }
    }
}
