//! An editor's changes to a world between iterations: objects moved, robots placed.

use super::*;

impl World {
    /// Moves object `index` so that its reference point (disc centre, polygon centroid) is at
    /// (x, y). Refused if it would overlap a robot; overlapping other objects is allowed (an
    /// editor's choice).
    pub fn set_object_position(&mut self, index: usize, x: f64, y: f64) -> Result<(), WorldError> {
        let centre = self
            .objects()
            .get(index)
            .ok_or(WorldError::NoSuchObject(index))?
            .shape
            .centre();
        self.move_object(index, x - centre.x, y - centre.y)
    }

    /// Moves object `index` by (dx, dy); see [`World::set_object_position`].
    pub fn move_object(&mut self, index: usize, dx: f64, dy: f64) -> Result<(), WorldError> {
        if index >= self.n_objects || !(dx.is_finite() && dy.is_finite()) {
            return Err(WorldError::NoSuchObject(index));
        }
        let mut shape = self.bodies[index].shape.clone();
        shape.translate(Vec2::new(dx, dy));
        for (j, r) in self.robots.iter().enumerate() {
            if shape.disc_gap(r.pose.position(), r.radius) < CONTACT_EPS {
                return Err(WorldError::ObjectOverlapsRobot {
                    object: index,
                    robot: j,
                });
            }
        }
        self.bodies[index].set_shape(shape);
        if self.bodies[index].motion.is_none() && self.bodies[index].shape.is_polygon() {
            self.rebuild_grid();
        }
        Ok(())
    }

    /// Places robot `index` at `pose` (for editors); refused if its disc would overlap anything.
    pub fn set_robot_pose(&mut self, index: usize, pose: Pose) -> Result<(), WorldError> {
        if index >= self.robots.len() {
            return Err(WorldError::NoSuchRobot(index));
        }
        let place = Place {
            bodies: &self.bodies,
            robots: &self.robots,
            n_objects: self.n_objects,
            size: self.size,
        };
        place.check(index, Some(index), pose, self.robots[index].radius)?;
        self.robots[index].pose = Pose::new(pose.x, pose.y, pose.heading_deg.rem_euclid(360.0));
        Ok(())
    }
}
