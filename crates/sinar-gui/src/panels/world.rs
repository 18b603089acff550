//! The world view: the room with the running world in it, or the document being edited.
//!
//! Each pixel is painted as few times as possible: grey only around the walls, the walls as a
//! stroke, the room's floor once (white, or the trail layer, which is white too).

use crate::a11y;
use crate::camera::Camera;
use crate::doc::Doc;
use crate::editor::Editor;
use crate::gesture::{Drag, Tool};
use crate::layer::TrailLayer;
use crate::paint::{self, ViewTransform};
use crate::panels::robots::TRAPPED;
use crate::sim::{Brain, Sim};
use crate::status::Subject;
use egui::{Color32, Pos2, Rect, Sense, Stroke, StrokeKind, Ui};
use sinar_world::Vec2;

/// The world view's area this frame, fitted to a room.
pub struct Canvas {
    /// The view's response to the pointer.
    pub response: egui::Response,
    /// The painter, clipped to the view.
    pub painter: egui::Painter,
    /// World units to screen points, fitted to the room.
    pub transform: ViewTransform,
    /// The room's floor on screen.
    room: Rect,
    room_size: [f64; 2],
    /// The walls' thickness on screen.
    wall: f32,
}

impl Canvas {
    /// Takes the rest of `ui` for a room of `room_size` seen by `camera`, and paints around
    /// the walls. The camera follows the wheel and pans (a left drag pans where `grabs` says
    /// the press, at a screen point under the last frame's transform, grabs nothing), and
    /// `followed`, the robot to keep in view.
    pub fn new(
        ui: &mut Ui,
        room_size: [f64; 2],
        camera: &mut Camera,
        followed: Option<Vec2>,
        grabs: impl Fn(&ViewTransform, Pos2) -> bool,
    ) -> Self {
        let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        a11y::describe(&response, egui::Role::Canvas, "World view");
        let before = camera.transform(response.rect, room_size);
        let press = response.ctx.input(|i| i.pointer.press_origin());
        let left_pans = press.is_some_and(|p| !grabs(&before, p));
        camera.navigate(&response, room_size, left_pans);
        if let Some(robot) = followed {
            camera.follow_robot(response.rect, room_size, robot);
        }
        let t = camera.transform(response.rect, room_size);
        let room = Rect::from_two_pos(
            t.to_screen(Vec2::new(0.0, 0.0)),
            t.to_screen(Vec2::new(room_size[0], room_size[1])),
        );
        let wall = 4.0 * t.scale;
        paint::fill_around(
            &painter,
            response.rect,
            room.expand(wall),
            Color32::from_gray(235),
        );
        Self {
            response,
            painter,
            transform: t,
            room,
            room_size,
            wall,
        }
    }

    /// The floor of a run: the trail layer, brought up to date with `sim`.
    pub fn paint_trails(&self, ctx: &egui::Context, layer: &mut TrailLayer, sim: &Sim) {
        let t = &self.transform;
        let mark_radius = (1.2 * t.scale).max(2.0);
        layer.paint(ctx, &self.painter, t, self.room, mark_radius, sim);
    }

    /// The floor while editing.
    pub fn paint_floor(&self) {
        self.painter.rect_filled(self.room, 0.0, Color32::WHITE);
    }

    /// The room's four walls.
    pub fn paint_walls(&self) {
        self.painter.rect_stroke(
            self.room.expand(self.wall / 2.0),
            0.0,
            Stroke::new(self.wall, paint::OBSTACLE_BLUE),
            StrokeKind::Middle,
        );
    }

    /// The snapping grid, every `grid` units (unless its lines would crowd together).
    pub fn paint_grid(&self, grid: f64) {
        let t = &self.transform;
        if grid * (t.scale as f64) < 4.0 {
            return;
        }
        let [w, h] = self.room_size;
        let stroke = Stroke::new(0.5, Color32::from_gray(225));
        let line = |a: Vec2, b: Vec2| {
            self.painter
                .line_segment([t.to_screen(a), t.to_screen(b)], stroke)
        };
        let mut x = 0.0;
        while x <= w {
            line(Vec2::new(x, 0.0), Vec2::new(x, h));
            x += grid;
        }
        let mut y = 0.0;
        while y <= h {
            line(Vec2::new(0.0, y), Vec2::new(w, y));
            y += grid;
        }
    }

    /// The running world's objects (a captured one as an outline) and robots, with the rays
    /// of `selected_robot` if `rays`.
    pub fn paint_run(&self, sim: &Sim, selected_robot: usize, rays: bool) {
        let (painter, t) = (&self.painter, &self.transform);
        for o in sim.world().objects() {
            let fill = paint::hue_colour(o.hue());
            if o.is_present() {
                paint::paint_shape(painter, t, o.shape(), fill, outline());
            } else {
                let ghost = Stroke::new(1.0, fill);
                paint::paint_shape(painter, t, o.shape(), Color32::TRANSPARENT, ghost);
            }
        }
        for (i, rs) in sim.world().robots().iter().enumerate() {
            if rays && i == selected_robot {
                self.paint_rays(sim, i);
            }
            let p = rs.pose;
            let selected = i == selected_robot;
            paint::paint_robot(painter, t, p.x, p.y, p.heading_deg, rs.radius, selected);
            let mut row = 0;
            if let Some(connected) = sim.brain(i).and_then(Brain::remote_connection) {
                paint::paint_remote_label(painter, t, p.position(), rs.radius, connected);
                row += 1;
            }
            if sim.robots.get(i).is_some_and(|r| r.is_trapped()) {
                paint::paint_tag(painter, t, p.position(), rs.radius, "trapped", TRAPPED, row);
            }
        }
    }

    /// Rings what the status message is about, in the running world.
    pub fn paint_run_highlights(&self, sim: &Sim, subjects: &[Subject]) {
        let (painter, t) = (&self.painter, &self.transform);
        let world = sim.world();
        for s in subjects {
            match *s {
                Subject::Object(i) => {
                    if let Some(o) = world.objects().get(i) {
                        paint::paint_problem_shape(painter, t, o.shape());
                    }
                }
                Subject::Robot(i) => {
                    if let Some(r) = world.robots().get(i) {
                        paint::paint_problem_robot(painter, t, r.pose.position(), r.radius);
                    }
                }
            }
        }
    }

    /// Rings what a message or the document's problem is about, in the document (robots
    /// `robot_radius` big).
    pub fn paint_document_highlights<'a>(
        &self,
        doc: &Doc,
        robot_radius: f64,
        subjects: impl Iterator<Item = &'a Subject>,
    ) {
        let (painter, t) = (&self.painter, &self.transform);
        for s in subjects {
            match *s {
                Subject::Object(i) => {
                    if let Some(o) = doc.objects.get(i) {
                        paint::paint_problem_shape(painter, t, &o.shape.to_shape());
                    }
                }
                Subject::Robot(i) => {
                    if let Some(s) = doc.starts.get(i) {
                        let at = Vec2::new(s.x, s.y);
                        paint::paint_problem_robot(painter, t, at, robot_radius);
                    }
                }
            }
        }
    }

    /// The zoom and the robot followed, in the view's corner, when the room is not fitted.
    pub fn paint_camera_note(&self, camera: &Camera) {
        if camera.is_fitted() && !camera.follow {
            return;
        }
        let follow = if camera.follow { ", following" } else { "" };
        let text = format!("×{:.1}{follow} (Home: whole room)", camera.zoom);
        let at = self.response.rect.left_top() + egui::vec2(6.0, 4.0);
        let colour = Color32::from_gray(60);
        let galley = self
            .painter
            .layout_no_wrap(text, egui::FontId::proportional(12.0), colour);
        let rect = egui::Rect::from_min_size(at, galley.size());
        let plate = Color32::from_rgba_unmultiplied(255, 255, 255, 200);
        self.painter.rect_filled(rect.expand(2.0), 2.0, plate);
        self.painter.galley(at, galley, colour);
    }

    /// Robot `i`'s rays: orange up to what each one sees, grey where it sees nothing.
    fn paint_rays(&self, sim: &Sim, i: usize) {
        let world = sim.world();
        let rs = &world.robots()[i];
        let frame = &world.frames()[i];
        let range = world.robot_params().range;
        for (k, a) in world.sensor_angles_deg().iter().enumerate() {
            let d = frame.distances.get(k).copied().unwrap_or(1.0);
            let len = rs.radius + d * range;
            let dir = Vec2::from_angle_deg(rs.pose.heading_deg + a);
            let col = if d < 1.0 {
                Color32::from_rgba_unmultiplied(255, 80, 0, 90)
            } else {
                Color32::from_rgba_unmultiplied(120, 120, 120, 40)
            };
            let from = rs.pose.position();
            self.painter.line_segment(
                [
                    self.transform.to_screen(from),
                    self.transform.to_screen(from + dir * len),
                ],
                Stroke::new(1.0, col),
            );
        }
    }

    /// The document's objects and robots (`robot_radius` big), tagging the robots whose
    /// remote controllers wait for the start (`waiting`: `Some(whether it is connected)` by
    /// robot).
    pub fn paint_document(
        &self,
        doc: &Doc,
        robot_radius: f64,
        selected_robot: usize,
        waiting: impl Fn(usize) -> Option<bool>,
    ) {
        let (painter, t) = (&self.painter, &self.transform);
        for o in &doc.objects {
            let fill = paint::hue_colour(o.hue());
            paint::paint_shape(painter, t, &o.shape.to_shape(), fill, outline());
        }
        for (i, s) in doc.starts.iter().enumerate() {
            let selected = i == selected_robot;
            paint::paint_robot(painter, t, s.x, s.y, s.heading_deg, robot_radius, selected);
            if let Some(connected) = waiting(i) {
                let at = Vec2::new(s.x, s.y);
                paint::paint_remote_label(painter, t, at, robot_radius, connected);
            }
        }
    }
}

/// The objects' outline.
fn outline() -> Stroke {
    Stroke::new(1.0, Color32::from_gray(40))
}

/// Whether a press at `screen` takes hold of something for the editor's tool: any press for
/// the drawing tools; for Select, a handle of the selection, an object or a robot (a press on
/// the empty floor pans the view instead).
pub fn editor_grabs(editor: &Editor, t: &ViewTransform, screen: Pos2) -> bool {
    if editor.tool != Tool::Select {
        return true;
    }
    let radius = editor.robot_radius();
    let on_handle = editor
        .selection
        .and_then(|sel| Drag::on_handle(&editor.doc, sel, screen, t, radius))
        .is_some();
    on_handle || editor.doc.pick(t.to_world(screen), radius).is_some()
}
