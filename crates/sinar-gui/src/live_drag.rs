//! Ordinary mode (B.2): dragging the objects and robots of the running world with the mouse.

use crate::naming::Names;
use crate::paint::ViewTransform;
use crate::sim::Sim;
use crate::status::Status;
use sinar_world::{Pose, StartPose, Vec2, World, WorldError};

/// A drag of the running world's object or robot.
#[derive(Clone, Copy, Debug)]
pub enum LiveDrag {
    /// An object, moved by the pointer's motion since `from` (a move the world refuses, into a
    /// robot, leaves `from` where it was).
    Object {
        /// The object's index.
        index: usize,
        /// Where the object was when the pointer last moved it, in world units.
        from: Vec2,
    },
    /// A robot, at its position when pressed plus the pointer's motion since `press`.
    Robot {
        /// The robot's index.
        index: usize,
        /// Where the pointer was pressed, in world units.
        press: Vec2,
        /// The robot's position then.
        origin: Vec2,
    },
}

impl LiveDrag {
    /// The drag a press at `press` begins: the robot there, else the topmost object there.
    fn at(world: &World, press: Vec2) -> Option<Self> {
        if let Some(index) = robot_at(world, press) {
            let origin = world.robots()[index].pose.position();
            return Some(LiveDrag::Robot {
                index,
                press,
                origin,
            });
        }
        world
            .objects()
            .iter()
            .rposition(|o| o.is_present() && o.shape().contains(press))
            .map(|index| LiveDrag::Object { index, from: press })
    }

    /// Follows the pointer to `p`; the world says why if it refuses the move.
    fn follow(&mut self, world: &mut World, p: Vec2) -> Result<(), WorldError> {
        match self {
            LiveDrag::Object { index, from } => {
                let d = p - *from;
                world.move_object(*index, d.x, d.y)?;
                *from = p;
                Ok(())
            }
            LiveDrag::Robot {
                index,
                press,
                origin,
            } => {
                let q = *origin + (p - *press);
                let heading = world.robots()[*index].pose.heading_deg;
                world.set_robot_pose(*index, Pose::new(q.x, q.y, heading))
            }
        }
    }
}

/// Whether a press at `p` takes hold of a robot or an object (else a left drag pans the view).
pub fn grabs(world: &World, p: Vec2) -> bool {
    LiveDrag::at(world, p).is_some()
}

/// The robot whose body is at `p`, if any.
fn robot_at(world: &World, p: Vec2) -> Option<usize> {
    world
        .robots()
        .iter()
        .position(|r| (r.pose.position() - p).length() <= r.radius + 0.5)
}

/// What the pointer does to the running world this frame: a press on a robot selects it and
/// drags it, a press on an object drags that, a click on a robot selects it. A move refused
/// is said in `status`, naming the robots by `names` (their start poses).
pub fn interact(
    drag: &mut Option<LiveDrag>,
    response: &egui::Response,
    t: &ViewTransform,
    sim: &mut Sim,
    selected_robot: &mut usize,
    names: &[StartPose],
    status: &mut Status,
) {
    let Some(screen) = response.interact_pointer_pos().or(response.hover_pos()) else {
        return;
    };
    let p = t.to_world(screen);
    if response.drag_started() {
        let press_screen = response
            .ctx
            .input(|i| i.pointer.press_origin())
            .unwrap_or(screen);
        *drag = LiveDrag::at(sim.world(), t.to_world(press_screen));
        if let Some(LiveDrag::Robot { index, .. }) = drag {
            *selected_robot = *index;
        }
    }
    if response.dragged()
        && let Some(d) = drag
        && let Err(e) = d.follow(sim.world_mut(), p)
    {
        let message = Names::of_world(sim.world(), names).world_error(&e);
        status.say_about(message.text, message.subjects);
    }
    if response.drag_stopped() {
        *drag = None;
    }
    if response.clicked()
        && let Some(i) = robot_at(sim.world(), p)
    {
        *selected_robot = i;
    }
}
