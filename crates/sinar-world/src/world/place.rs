//! Where a robot may stand: the check of a pose that building a world and an editor's moves
//! share.

use super::error::WorldError;
use crate::bodies::{ObjectRef, ObjectState, RobotState, body_ref};
use crate::environment::disc_inside_room;
use crate::motion::{Blocker, deepest_overlap};
use crate::pose::Pose;

/// Where a robot could be put: the room and what stands in it.
pub(super) struct Place<'a> {
    pub(super) bodies: &'a [ObjectState],
    pub(super) robots: &'a [RobotState],
    pub(super) n_objects: usize,
    pub(super) size: [f64; 2],
}

impl Place<'_> {
    /// Whether robot `robot`, of `radius`, may stand at `pose`: finite, inside the room, and
    /// clear of every present body and of every robot but `me`.
    pub(super) fn check(
        &self,
        robot: usize,
        me: Option<usize>,
        pose: Pose,
        radius: f64,
    ) -> Result<(), WorldError> {
        let Pose { x, y, heading_deg } = pose;
        if !(x.is_finite() && y.is_finite() && heading_deg.is_finite()) {
            return Err(WorldError::PoseNotFinite {
                robot,
                x,
                y,
                heading_deg,
            });
        }
        if !disc_inside_room(self.size, pose.position(), radius) {
            return Err(WorldError::PoseOutsideRoom {
                robot,
                x,
                y,
                radius,
                width: self.size[0],
                height: self.size[1],
            });
        }
        let blocker = deepest_overlap(self.bodies, self.robots, None, me, pose.position(), radius);
        let what = match blocker {
            None => return Ok(()),
            Some(Blocker::Body(b)) => body_ref(b, self.n_objects),
            Some(Blocker::Robot(j)) => ObjectRef::Robot(j),
        };
        Err(WorldError::PoseOverlaps { robot, x, y, what })
    }
}
