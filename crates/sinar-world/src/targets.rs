//! The thesis's target rules (ch. 3.6): a target is captured after `touches_to_capture` touches
//! and removed; when the last present target is captured, all the others reappear, but not the
//! one just captured, so with five targets at most four are present after the first round.
//!
//! A target that should reappear while a robot stands on its area waits ([`Presence::Waiting`])
//! and appears at the end of the first iteration its area is free.

use crate::bodies::{ObjectState, Presence};
use crate::environment::ObjectClass;

/// Counts a touch of target `index`; returns true when the touch captures it. The caller
/// removes a captured target with [`remove`], at once or after the robots have sensed.
pub(crate) fn touch(bodies: &mut [ObjectState], index: usize) -> bool {
    let body = &mut bodies[index];
    body.touches += 1;
    if body.touches < body.touches_to_capture {
        return false;
    }
    body.touches = 0;
    true
}

/// Removes captured target `index`; when it was the last present one, the others are due to
/// reappear (but not it, unless it is the only target).
pub(crate) fn remove(bodies: &mut [ObjectState], index: usize) {
    bodies[index].presence = Presence::Captured;
    let round_over = !bodies
        .iter()
        .any(|b| b.class == ObjectClass::Attractive && b.presence != Presence::Captured);
    if round_over {
        let others = bodies
            .iter()
            .enumerate()
            .filter(|(i, b)| *i != index && b.class == ObjectClass::Attractive)
            .count();
        for (i, b) in bodies.iter_mut().enumerate() {
            // With a single target there is no "other": it comes back itself.
            if b.class == ObjectClass::Attractive && (i != index || others == 0) {
                b.presence = Presence::Waiting;
            }
        }
    }
}
