//! The left panel's *Environment* section (the room, the selected object or robot, whether the
//! environment is valid) and its *Experiment script* section.

use crate::doc::Selection;
use crate::editor::Editor;
use crate::field;
use crate::panels::object_editor;
use crate::run_control::RunControl;
use egui::{Color32, Ui};
use std::path::PathBuf;

const NOTHING_SELECTED: &str = "Nothing selected. Select tool: click an object or robot; drag its body to move it, the square handle to resize, the round handle to rotate. Delete removes it; Ctrl+Z / Ctrl+Y undo and redo.";

/// The environment being edited (read-only while a simulation runs: `editing` false).
/// Whether a robot was deleted.
pub fn environment(ui: &mut Ui, editor: &mut Editor, editing: bool) -> bool {
    ui.heading("Environment");
    ui.label(format!(
        "{}{}",
        editor.doc.name(),
        if editor.doc.is_modified() {
            " (modified)"
        } else {
            ""
        }
    ));
    if !editing {
        ui.label("Running: drag objects and robots in the world; edits to the file take effect on Reset.");
    }
    editor.settle_field_gesture(ui.ctx());
    room(ui, editor, editing);
    let (objects, robots) = (editor.doc.objects.len(), editor.doc.starts.len());
    ui.label(format!(
        "{}, {}",
        crate::naming::count(objects as u64, "object", "objects"),
        crate::naming::count(robots as u64, "robot", "robots")
    ));
    ui.separator();
    let robot_deleted = match editor.selection {
        Some(Selection::Object(i)) if i < editor.doc.objects.len() => {
            object(ui, editor, i, editing);
            false
        }
        Some(Selection::Start(i)) if i < editor.doc.starts.len() => robot(ui, editor, i, editing),
        _ => {
            ui.label(NOTHING_SELECTED);
            false
        }
    };
    if editing && let Some(problem) = crate::naming::document_problem(&editor.doc) {
        ui.separator();
        let text = format!("Not valid yet: {}", problem.text);
        ui.colored_label(Color32::from_rgb(200, 0, 0), text);
    }
    robot_deleted
}

fn room(ui: &mut Ui, editor: &mut Editor, editing: bool) {
    let mut size = editor.doc.size;
    ui.horizontal(|ui| {
        ui.label("Room");
        let width = egui::DragValue::new(&mut size[0]).range(10.0..=5000.0);
        field::add_named(ui, "Room width", width);
        ui.label("×");
        let height = egui::DragValue::new(&mut size[1]).range(10.0..=5000.0);
        field::add_named(ui, "Room height", height);
    });
    if size != editor.doc.size && editing {
        editor.begin_field_edit();
        editor.doc.size = size;
    }
}

fn object(ui: &mut Ui, editor: &mut Editor, i: usize, editing: bool) {
    let mut obj = editor.doc.objects[i].clone();
    ui.heading(format!("Object {i}"));
    ui.add_enabled_ui(editing, |ui| object_editor::show(ui, i, &mut obj));
    if obj != editor.doc.objects[i] && editing {
        editor.begin_field_edit();
        editor.doc.objects[i] = obj;
    }
    if editing && ui.button("Delete object").clicked() {
        editor.doc.delete(Selection::Object(i));
        editor.selection = None;
    }
}

/// Robot `i`'s start pose; whether it was deleted.
fn robot(ui: &mut Ui, editor: &mut Editor, i: usize, editing: bool) -> bool {
    let mut s = editor.doc.starts[i].clone();
    ui.heading(format!("Robot {i}"));
    ui.add_enabled_ui(editing, |ui| {
        ui.horizontal(|ui| {
            ui.label("Name");
            let name = egui::TextEdit::singleline(&mut s.name);
            field::add(ui, ("robot name", i), "Robot name", name);
        });
        ui.horizontal(|ui| {
            ui.label("x");
            let x = egui::DragValue::new(&mut s.x).speed(0.5);
            field::add(ui, ("robot x", i), "Robot x", x);
            ui.label("y");
            let y = egui::DragValue::new(&mut s.y).speed(0.5);
            field::add(ui, ("robot y", i), "Robot y", y);
        });
        ui.horizontal(|ui| {
            ui.label("Heading");
            let heading = egui::DragValue::new(&mut s.heading_deg)
                .speed(1.0)
                .suffix("°");
            field::add(ui, ("robot heading", i), "Robot heading", heading);
        });
    });
    if s != editor.doc.starts[i] && editing {
        editor.begin_field_edit();
        editor.doc.starts[i] = s;
    }
    let deleted = editing && ui.button("Delete robot").clicked();
    if deleted {
        editor.doc.delete(Selection::Start(i));
        editor.selection = None;
    }
    deleted
}

/// The script file box, Load and Close; the script Load asks for (the app loads it, asking
/// first if that would lose work).
pub fn script(ui: &mut Ui, run: &mut RunControl) -> Option<PathBuf> {
    ui.heading("Experiment script");
    let mut load = None;
    ui.horizontal(|ui| {
        let edit = egui::TextEdit::singleline(&mut run.script_path).desired_width(150.0);
        field::add_named(ui, "Script file", edit);
        if ui.button("Load script").clicked() {
            load = Some(PathBuf::from(run.script_path.trim()));
        }
    });
    if run.script.is_some() {
        ui.label("Start runs replicate 0 phase by phase in the live view.");
        if ui.button("Close script").clicked() {
            run.close_script();
        }
    }
    load
}
