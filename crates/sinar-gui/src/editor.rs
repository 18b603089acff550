//! The environment editor: the document, the tools and the selection, and what the mouse and
//! the keyboard do to them in the world view.

use crate::doc::{self, Doc, Selection};
use crate::gesture::{self, Drag, Tool};
use crate::paint::{self, ViewTransform};
use crate::status::Status;
use egui::{Color32, Key, Pos2, Stroke, StrokeKind};
use sinar_world::{ObjectClass, ShapeDef, StartPose, Vec2};
use std::path::{Path, PathBuf};

/// The colour of the selection, its handles and the shape being drawn.
const SELECTION: Color32 = Color32::from_rgb(255, 120, 0);

/// How close to the polygon's first point, in points, a click closes it.
const CLOSE_REACH: f32 = 8.0;

/// The document and everything about editing it.
pub struct Editor {
    /// The environment under edit.
    pub doc: Doc,
    /// The file box: where Open reads and Save writes.
    pub file_path: String,
    /// What a click or drag in the world view does.
    pub tool: Tool,
    /// The class of the objects drawn next.
    pub insert_class: ObjectClass,
    /// Whether points snap to the grid.
    pub snap: bool,
    /// The grid's spacing, in world units.
    pub grid: f64,
    /// The selected object or robot.
    pub selection: Option<Selection>,
    /// The polygon being drawn, point by point.
    pub polygon_points: Vec<Vec2>,
    drag: Option<Drag>,
    /// A side-panel edit is under way (a drag of a number, typing): the whole gesture is one
    /// undo step.
    field_gesture: bool,
}

impl Editor {
    /// The environment at `path` (an empty room without one, or if it cannot be opened: the
    /// error goes to `status`).
    pub fn new(path: Option<&Path>, status: &mut Status) -> Self {
        let mut editor = Self {
            doc: Doc::empty(),
            file_path: String::new(),
            tool: Tool::Select,
            insert_class: ObjectClass::Repulsive,
            snap: true,
            grid: 5.0,
            selection: None,
            polygon_points: Vec::new(),
            drag: None,
            field_gesture: false,
        };
        editor.file_path = editor.document_file();
        if let Some(p) = path {
            editor.open(p, status);
        }
        editor
    }

    /// The document's file as the file box writes it.
    pub fn document_file(&self) -> String {
        self.doc
            .path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "untitled.toml".into())
    }

    /// The path in the file box.
    pub fn file_box_path(&self) -> PathBuf {
        PathBuf::from(self.file_path.trim())
    }

    /// Opens the environment at `path`; whether it was opened. A file that cannot be opened
    /// leaves the document and the file box as they were, so that the next Save still goes to
    /// the document's own file. A file whose only problems are of placement opens with the
    /// object or robot at fault selected and the problem said.
    pub fn open(&mut self, path: &Path, status: &mut Status) -> bool {
        match Doc::open(path) {
            Ok((doc, problems)) => {
                self.doc = doc;
                self.cancel_gesture();
                self.file_path = self.document_file();
                self.selection = self.doc.problem().and_then(|p| p.at);
                match problems.first() {
                    None => status.done(format!("opened {}", path.display())),
                    Some(first) => status.fail(format!(
                        "opened, but not valid yet ({} to fix here): {first}",
                        match problems.len() {
                            1 => "1 problem".to_string(),
                            n => format!("{n} problems"),
                        }
                    )),
                }
                true
            }
            Err(e) => {
                self.file_path = self.document_file();
                status.fail(format!("not opened: {e}"));
                false
            }
        }
    }

    /// Saves the document at `path`, which becomes its file; whether it was saved.
    pub fn save_to(&mut self, path: &Path, status: &mut Status) -> bool {
        match self.doc.save(path) {
            Ok(kept_layout) => {
                self.file_path = self.document_file();
                status.done(if kept_layout {
                    format!("saved {}", path.display())
                } else {
                    format!(
                        "saved {} in the canonical layout (the file's own could not hold the edits)",
                        path.display()
                    )
                });
                true
            }
            Err(e) => {
                status.fail(format!("not saved: {e}"));
                false
            }
        }
    }

    /// Undoes the last edit (the selection is dropped: it may name what is gone).
    pub fn undo(&mut self) {
        self.doc.undo();
        self.selection = None;
    }

    /// Redoes the last undone edit (the selection is dropped).
    pub fn redo(&mut self) {
        self.doc.redo();
        self.selection = None;
    }

    /// Another tool (a polygon half drawn is dropped).
    pub fn choose(&mut self, tool: Tool) {
        self.tool = tool;
        self.polygon_points.clear();
    }

    /// Drops the drag and the polygon under way (the world view is about to show a run).
    pub fn cancel_gesture(&mut self) {
        self.polygon_points.clear();
        self.drag = None;
    }

    /// The editing keys, unless a text field has them: Ctrl+Z, Ctrl+Y (Ctrl+Shift+Z), Delete,
    /// Enter (close the polygon) and Escape (drop it). Whether the selection was deleted (the
    /// robots' controller set-ups follow the document's robots).
    pub fn keyboard(&mut self, ctx: &egui::Context, editing: bool) -> bool {
        if ctx.memory(|m| m.focused().is_some()) {
            return false;
        }
        let (undo, redo, delete, enter, escape) = ctx.input(|i| {
            let cmd = i.modifiers.command;
            (
                cmd && !i.modifiers.shift && i.key_pressed(Key::Z),
                cmd && (i.key_pressed(Key::Y) || (i.modifiers.shift && i.key_pressed(Key::Z))),
                i.key_pressed(Key::Delete) || i.key_pressed(Key::Backspace),
                i.key_pressed(Key::Enter),
                i.key_pressed(Key::Escape),
            )
        });
        if !editing {
            return false;
        }
        if undo {
            self.undo();
        }
        if redo {
            self.redo();
        }
        let mut deleted = false;
        if delete && let Some(sel) = self.selection.take() {
            self.doc.delete(sel);
            deleted = true;
        }
        if enter {
            self.close_polygon();
        }
        if escape {
            self.cancel_gesture();
        }
        deleted
    }

    /// A side-panel gesture is over once no button is down and no field has the focus.
    pub fn settle_field_gesture(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| !i.pointer.any_down()) && ctx.memory(|m| m.focused().is_none()) {
            self.field_gesture = false;
        }
    }

    /// Before a side-panel edit: its gesture's first change opens an undo step.
    pub fn begin_field_edit(&mut self) {
        if !self.field_gesture {
            self.doc.checkpoint();
            self.field_gesture = true;
        }
    }

    /// Finishes the polygon being drawn.
    pub fn close_polygon(&mut self) {
        if self.polygon_points.len() >= 3 {
            let vertices = self.polygon_points.iter().map(|p| [p.x, p.y]).collect();
            self.add_object(ShapeDef::Polygon { vertices });
        }
        self.polygon_points.clear();
    }

    fn add_object(&mut self, shape: ShapeDef) {
        self.doc.checkpoint();
        self.doc
            .objects
            .push(doc::new_object(shape, self.insert_class));
        self.selection = Some(Selection::Object(self.doc.objects.len() - 1));
    }

    /// The robots' radius as the document says (3 until it is valid).
    pub fn robot_radius(&self) -> f64 {
        self.doc.build().map_or(3.0, |e| e.robot_params().radius)
    }

    fn grid_step(&self) -> f64 {
        if self.snap { self.grid } else { 0.0 }
    }

    /// What the pointer does in the world view with the current tool. Sets `selected_robot`
    /// when a robot is picked or placed; whether one was placed.
    pub fn interact(
        &mut self,
        response: &egui::Response,
        painter: &egui::Painter,
        t: &ViewTransform,
        selected_robot: &mut usize,
    ) -> bool {
        let Some(screen) = response.interact_pointer_pos().or(response.hover_pos()) else {
            return false;
        };
        let pointer = Pointer {
            at: t.to_world(screen),
            screen,
            press_screen: response
                .ctx
                .input(|i| i.pointer.press_origin())
                .unwrap_or(screen),
        };
        match self.tool {
            Tool::Select => self.select_gesture(response, t, &pointer, selected_robot),
            Tool::Rectangle | Tool::Disc => self.shape_gesture(response, painter, t, &pointer),
            Tool::Polygon => self.polygon_gesture(response, painter, t, &pointer),
            Tool::Robot => return self.robot_gesture(response, t, &pointer, selected_robot),
        }
        false
    }

    /// Select: a press on a handle resizes or rotates, on a body moves it; a click selects.
    fn select_gesture(
        &mut self,
        response: &egui::Response,
        t: &ViewTransform,
        pointer: &Pointer,
        selected_robot: &mut usize,
    ) {
        if response.drag_started() {
            let press = t.to_world(pointer.press_screen);
            let radius = self.robot_radius();
            self.drag = self
                .selection
                .and_then(|sel| Drag::on_handle(&self.doc, sel, pointer.press_screen, t, radius))
                .or_else(|| {
                    let sel = self.doc.pick(press, radius)?;
                    self.selection = Some(sel);
                    Drag::moving(&self.doc, sel, press)
                });
            if self.drag.is_some() {
                self.doc.checkpoint();
            }
        }
        self.follow_drag(response, pointer.at);
        if response.drag_stopped() && self.drag.take().is_some() {
            self.doc.discard_unchanged_checkpoint();
        }
        if response.clicked() {
            self.selection = self.doc.pick(pointer.at, self.robot_radius());
            if let Some(Selection::Start(i)) = self.selection {
                *selected_robot = i;
            }
        }
    }

    /// Rectangle and disc: drag from corner to corner, or from the centre out.
    fn shape_gesture(
        &mut self,
        response: &egui::Response,
        painter: &egui::Painter,
        t: &ViewTransform,
        pointer: &Pointer,
    ) {
        let grid = self.grid_step();
        if response.drag_started() {
            let press = doc::snap_point(t.to_world(pointer.press_screen), grid);
            self.drag = Some(Drag::Create { press });
        }
        let Some(Drag::Create { press }) = self.drag else {
            return;
        };
        let shape = self
            .tool
            .shape_between(press, doc::snap_point(pointer.at, grid));
        if response.drag_stopped() {
            self.drag = None;
            if let Some(shape) = shape {
                self.add_object(shape);
            }
        } else if let Some(shape) = shape {
            let fill = match self.insert_class {
                ObjectClass::Repulsive => Color32::from_rgba_unmultiplied(40, 60, 220, 120),
                ObjectClass::Attractive => Color32::from_rgba_unmultiplied(230, 200, 0, 120),
            };
            let outline = Stroke::new(1.0, Color32::BLACK);
            paint::paint_shape(painter, t, &shape.to_shape(), fill, outline);
        }
    }

    /// Polygon: a click adds a point; a click on the first point or a double-click closes it.
    fn polygon_gesture(
        &mut self,
        response: &egui::Response,
        painter: &egui::Painter,
        t: &ViewTransform,
        pointer: &Pointer,
    ) {
        if response.double_clicked() {
            self.close_polygon();
        } else if response.clicked() {
            let q = doc::snap_point(pointer.at, self.grid_step());
            let closes = self.polygon_points.len() >= 3
                && (t.to_screen(self.polygon_points[0]) - t.to_screen(q)).length() <= CLOSE_REACH;
            if closes {
                self.close_polygon();
            } else if self.polygon_points.last() != Some(&q) {
                self.polygon_points.push(q);
            }
        }
        if let Some(&last) = self.polygon_points.last() {
            let rubber_band = [t.to_screen(last), pointer.screen];
            painter.line_segment(rubber_band, Stroke::new(1.0, Color32::GRAY));
        }
    }

    /// Robot: a click places a start pose, a drag from there aims it. Whether one was placed.
    fn robot_gesture(
        &mut self,
        response: &egui::Response,
        t: &ViewTransform,
        pointer: &Pointer,
        selected_robot: &mut usize,
    ) -> bool {
        let mut placed = false;
        if response.clicked() || response.drag_started() {
            let at = doc::snap_point(t.to_world(pointer.press_screen), self.grid_step());
            self.doc.checkpoint();
            let name = self.doc.fresh_start_name();
            self.doc.starts.push(StartPose {
                name,
                x: at.x,
                y: at.y,
                heading_deg: 0.0,
            });
            let i = self.doc.starts.len() - 1;
            self.selection = Some(Selection::Start(i));
            *selected_robot = i;
            placed = true;
            if response.drag_started() {
                self.drag = Some(Drag::aiming_new_robot(i, at));
            }
        }
        self.follow_drag(response, pointer.at);
        if response.drag_stopped() {
            self.drag = None;
        }
        placed
    }

    fn follow_drag(&mut self, response: &egui::Response, p: Vec2) {
        let grid = self.grid_step();
        if response.dragged()
            && let Some(d) = &self.drag
        {
            d.apply(&mut self.doc, p, grid);
        }
    }

    /// The selection with its handles, and the polygon being drawn.
    pub fn paint_overlay(&self, painter: &egui::Painter, t: &ViewTransform) {
        let stroke = Stroke::new(2.0, SELECTION);
        match self.selection {
            Some(Selection::Object(i)) if i < self.doc.objects.len() => {
                let shape = &self.doc.objects[i].shape;
                paint::paint_shape(painter, t, &shape.to_shape(), Color32::TRANSPARENT, stroke);
                let h = t.to_screen(doc::resize_handle(shape));
                let square = egui::Rect::from_center_size(h, egui::vec2(8.0, 8.0));
                painter.rect(square, 0.0, Color32::WHITE, stroke, StrokeKind::Middle);
                if let Some(r) = doc::rotate_handle(shape) {
                    let r = t.to_screen(r);
                    let arm = [t.to_screen(doc::centre(shape)), r];
                    painter.line_segment(arm, Stroke::new(1.0, SELECTION));
                    painter.circle(r, 5.0, Color32::WHITE, stroke);
                }
            }
            Some(Selection::Start(i)) if i < self.doc.starts.len() => {
                let pose = self.doc.starts[i].pose();
                let h = gesture::heading_handle(pose, self.robot_radius());
                painter.line_segment([t.to_screen(pose.position()), t.to_screen(h)], stroke);
                painter.circle(t.to_screen(h), 5.0, Color32::WHITE, stroke);
            }
            _ => {}
        }
        if !self.polygon_points.is_empty() {
            let pts: Vec<Pos2> = self
                .polygon_points
                .iter()
                .map(|&p| t.to_screen(p))
                .collect();
            painter.add(egui::Shape::line(pts.clone(), stroke));
            for p in pts {
                painter.circle_filled(p, 3.0, SELECTION);
            }
        }
    }
}

/// Where the pointer is this frame, and where the button went down.
struct Pointer {
    /// In world units.
    at: Vec2,
    screen: Pos2,
    press_screen: Pos2,
}
