//! Where a moved disc or shape would collide: the deepest overlap among present objects and
//! other robots.

use crate::bodies::{ObjectState, RobotState};
use crate::geometry::Vec2;
use crate::shapes::CONTACT_EPS;

/// What a blocked move ran into.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Blocker {
    Body(usize),
    Robot(usize),
}

/// The object or robot the disc (`centre`, `radius`) overlaps most deeply, if any; ties go to the
/// lowest index, bodies before robots. Robot `me` is skipped. `near_robots` (increasing
/// indices), when given, are the only robots tested: it must hold every robot whose centre lies
/// within `radius` + its radius + `CONTACT_EPS` + 1 of `centre` (see `robot_cells.rs`).
pub(crate) fn deepest_overlap(
    bodies: &[ObjectState],
    robots: &[RobotState],
    near_robots: Option<&[usize]>,
    me: Option<usize>,
    centre: Vec2,
    radius: f64,
) -> Option<Blocker> {
    let mut best: Option<(f64, Blocker)> = None;
    let reach = radius + CONTACT_EPS;
    for (b, body) in bodies.iter().enumerate() {
        if !body.is_present() || !body.aabb().near_point(centre, reach) {
            continue;
        }
        let gap = body.shape().disc_gap(centre, radius);
        if gap < CONTACT_EPS && best.is_none_or(|(d, _)| -gap > d) {
            best = Some((-gap, Blocker::Body(b)));
        }
    }
    let mut robot = |j: usize| {
        let r = &robots[j];
        if Some(j) == me {
            return;
        }
        // Broad phase: a centre farther than the radii plus a unit cannot give a gap below
        // CONTACT_EPS, so skipping it leaves the answer as it was (and saves the `hypot`).
        let offset = r.pose.position() - centre;
        let near = radius + r.radius + CONTACT_EPS + 1.0;
        if offset.length_sq() > near * near {
            return;
        }
        let gap = offset.length() - radius - r.radius;
        if gap < CONTACT_EPS && best.is_none_or(|(d, _)| -gap > d) {
            best = Some((-gap, Blocker::Robot(j)));
        }
    };
    match near_robots {
        Some(near) => near.iter().for_each(|&j| robot(j)),
        None => (0..robots.len()).for_each(robot),
    }
    best.map(|(_, b)| b)
}
