//! What the mouse means in the editor: the tools, and the drags that create, move, resize and
//! rotate the document's objects and robots.

use crate::doc::{self, Doc, Selection};
use crate::paint::ViewTransform;
use sinar_world::{Pose, ShapeDef, Vec2};

/// What a click or drag in the world view does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// Select, move (drag the body), resize (square handle) and rotate (round handle).
    Select,
    /// Drag a rectangle's corners.
    Rectangle,
    /// Click point by point; click the first point, double-click or press Enter to close.
    Polygon,
    /// Drag from the centre to the rim.
    Disc,
    /// Place a robot (a start pose); drag to set its heading.
    Robot,
}

impl Tool {
    /// The shape a drag from `a` to `b` draws with this tool (none for a drag too small, or
    /// for a tool that does not draw by dragging).
    pub fn shape_between(self, a: Vec2, b: Vec2) -> Option<ShapeDef> {
        match self {
            Tool::Rectangle => {
                let size = [(b.x - a.x).abs(), (b.y - a.y).abs()];
                (size[0] >= 0.5 && size[1] >= 0.5).then(|| ShapeDef::Rectangle {
                    centre: [doc::tidy((a.x + b.x) / 2.0), doc::tidy((a.y + b.y) / 2.0)],
                    size: [doc::tidy(size[0]), doc::tidy(size[1])],
                    rotation_deg: 0.0,
                })
            }
            Tool::Disc => {
                let r = (b - a).length();
                (r >= 0.5).then(|| ShapeDef::Disc {
                    centre: [a.x, a.y],
                    radius: doc::tidy(r),
                })
            }
            _ => None,
        }
    }
}

/// A drag in progress, with what it started from.
#[derive(Clone, Debug)]
pub enum Drag {
    /// Moving a body.
    Move {
        /// What moves.
        sel: Selection,
        /// Where the drag started, in world units.
        press: Vec2,
        /// The object's shape when the drag started.
        origin_shape: Option<ShapeDef>,
        /// The robot's start pose when the drag started.
        origin_pose: Option<Pose>,
    },
    /// Resizing an object by its handle.
    Resize {
        /// The object's index.
        index: usize,
        /// Where the drag started, in world units.
        press: Vec2,
        /// Its shape when the drag started.
        origin: ShapeDef,
    },
    /// Rotating a body by its round handle.
    Rotate {
        /// What turns.
        sel: Selection,
        /// Where the drag started, in world units.
        press: Vec2,
        /// The object's shape when the drag started.
        origin_shape: Option<ShapeDef>,
        /// The robot's start pose when the drag started.
        origin_pose: Option<Pose>,
    },
    /// Drawing a new object with a shape tool.
    Create {
        /// Where the drag started, in world units.
        press: Vec2,
    },
}

/// How close to a handle, in points, a press takes it.
const HANDLE_REACH: f32 = 8.0;

/// Rotations snap to this many degrees.
const ROTATION_STEP: f64 = 15.0;

impl Drag {
    /// Moving what `sel` picks, pressed at `press`.
    pub fn moving(doc: &Doc, sel: Selection, press: Vec2) -> Option<Self> {
        Some(match sel {
            Selection::Object(i) => Drag::Move {
                sel,
                press,
                origin_shape: Some(doc.objects.get(i)?.shape.clone()),
                origin_pose: None,
            },
            Selection::Start(i) => Drag::Move {
                sel,
                press,
                origin_shape: None,
                origin_pose: Some(doc.starts.get(i)?.pose()),
            },
        })
    }

    /// Aiming robot `i`, just placed at `at`.
    pub fn aiming_new_robot(i: usize, at: Vec2) -> Self {
        Drag::Rotate {
            sel: Selection::Start(i),
            press: at,
            origin_shape: None,
            origin_pose: Some(Pose::new(at.x, at.y, 0.0)),
        }
    }

    /// The drag of the selection's handle under `screen`, if the press is on one: an object's
    /// resize or rotate handle, a robot's heading handle.
    pub fn on_handle(
        doc: &Doc,
        selection: Selection,
        screen: egui::Pos2,
        t: &ViewTransform,
        robot_radius: f64,
    ) -> Option<Self> {
        let near = |p: Vec2| (t.to_screen(p) - screen).length() <= HANDLE_REACH;
        let press = t.to_world(screen);
        match selection {
            Selection::Object(i) => {
                let o = doc.objects.get(i)?;
                if near(doc::resize_handle(&o.shape)) {
                    return Some(Drag::Resize {
                        index: i,
                        press,
                        origin: o.shape.clone(),
                    });
                }
                doc::rotate_handle(&o.shape)
                    .is_some_and(near)
                    .then(|| Drag::Rotate {
                        sel: selection,
                        press,
                        origin_shape: Some(o.shape.clone()),
                        origin_pose: None,
                    })
            }
            Selection::Start(i) => {
                let s = doc.starts.get(i)?;
                near(heading_handle(s.pose(), robot_radius)).then(|| Drag::Rotate {
                    sel: selection,
                    press,
                    origin_shape: None,
                    origin_pose: Some(s.pose()),
                })
            }
        }
    }

    /// Follows the pointer to `p`, on a grid of `grid` units (0: no snapping).
    pub fn apply(&self, doc: &mut Doc, p: Vec2, grid: f64) {
        match self {
            Drag::Move {
                sel,
                press,
                origin_shape,
                origin_pose,
            } => move_to(doc, *sel, *press, origin_shape, origin_pose, p, grid),
            Drag::Resize {
                index,
                press,
                origin,
            } => {
                if let Some(obj) = doc.objects.get_mut(*index) {
                    let q = if grid > 0.0 {
                        doc::snap_point(p, grid / 2.0)
                    } else {
                        p
                    };
                    obj.shape = doc::resized(origin, q, *press);
                }
            }
            Drag::Rotate {
                sel,
                press,
                origin_shape,
                origin_pose,
            } => rotate_to(doc, *sel, *press, origin_shape, origin_pose, p, grid),
            Drag::Create { .. } => {}
        }
    }
}

/// Where the handle that turns a robot at `pose` is drawn.
pub fn heading_handle(pose: Pose, robot_radius: f64) -> Vec2 {
    pose.position() + Vec2::from_angle_deg(pose.heading_deg) * (robot_radius + 6.0)
}

fn move_to(
    doc: &mut Doc,
    sel: Selection,
    press: Vec2,
    origin_shape: &Option<ShapeDef>,
    origin_pose: &Option<Pose>,
    p: Vec2,
    grid: f64,
) {
    match sel {
        Selection::Object(i) => {
            if let (Some(o), Some(obj)) = (origin_shape, doc.objects.get_mut(i)) {
                obj.shape = doc::moved(o, p - press, grid);
            }
        }
        Selection::Start(i) => {
            if let (Some(o), Some(s)) = (origin_pose, doc.starts.get_mut(i)) {
                let q = doc::snap_point(o.position() + (p - press), grid);
                s.x = q.x;
                s.y = q.y;
            }
        }
    }
}

fn rotate_to(
    doc: &mut Doc,
    sel: Selection,
    press: Vec2,
    origin_shape: &Option<ShapeDef>,
    origin_pose: &Option<Pose>,
    p: Vec2,
    grid: f64,
) {
    let snapped = |a: f64| {
        if grid > 0.0 {
            (a / ROTATION_STEP).round() * ROTATION_STEP
        } else {
            a
        }
    };
    match sel {
        Selection::Object(i) => {
            if let (Some(o), Some(obj)) = (origin_shape, doc.objects.get_mut(i)) {
                let c = doc::centre(o);
                let a = (p - c).angle_deg() - (press - c).angle_deg();
                obj.shape = doc::rotated(o, snapped(a));
            }
        }
        Selection::Start(i) => {
            if let (Some(o), Some(s)) = (origin_pose, doc.starts.get_mut(i)) {
                let v = p - o.position();
                if v.length() > 0.5 {
                    s.heading_deg = doc::tidy(snapped(v.angle_deg()).rem_euclid(360.0));
                }
            }
        }
    }
}
