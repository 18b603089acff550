//! The top bar: the file menu and the file box with Open and Save, Undo and Redo, the tools,
//! snapping, and what the caller adds at its end (the View menu).

use crate::a11y::Named;
use crate::editor::Editor;
use crate::field;
use crate::files::FileRequest;
use crate::gesture::Tool;
use crate::shortcuts;
use egui::Ui;
use sinar_world::ObjectClass;
use std::path::PathBuf;

/// What the bar did beyond the editor.
#[derive(Default)]
pub struct ToolbarOutcome {
    /// What the file menu or box asked for (the app carries it out).
    pub file: Option<FileRequest>,
    /// The document's robots may have changed (an undo or redo).
    pub robots_changed: bool,
}

/// The bar; `editing` while no simulation runs.
pub fn show(
    ui: &mut Ui,
    editor: &mut Editor,
    editing: bool,
    recent: &[PathBuf],
    end: impl FnOnce(&mut Ui),
) -> ToolbarOutcome {
    let mut outcome = ToolbarOutcome::default();
    ui.horizontal_wrapped(|ui| {
        // Tight spacing: the bar stays on one or two rows in a small window.
        ui.spacing_mut().item_spacing.x = 5.0;
        outcome.file = file_buttons(ui, editor, !editing, recent);
        ui.separator();
        outcome.robots_changed = undo_buttons(ui, editor, editing);
        ui.separator();
        tool_buttons(ui, editor, editing);
        ui.separator();
        ui.checkbox(&mut editor.snap, "Snap");
        let grid = egui::DragValue::new(&mut editor.grid)
            .range(0.5..=50.0)
            .speed(0.5)
            .suffix(" grid");
        field::add_wrapping(ui, true, "Grid size", "Grid size", grid);
        end(ui);
    });
    outcome
}

/// The file menu, the file box, Open and Save; what was asked of the files.
fn file_buttons(
    ui: &mut Ui,
    editor: &mut Editor,
    live_run: bool,
    recent: &[PathBuf],
) -> Option<FileRequest> {
    let mut request = file_menu(ui, live_run, recent);
    // An id of its own, not a scope (`field`): a scope would keep the bar from wrapping
    // before the box.
    let file_box = egui::TextEdit::singleline(&mut editor.file_path)
        .id(file_box_id())
        .desired_width(200.0);
    ui.add(file_box).named("Environment file");
    if ui.button("Open").clicked() {
        request = Some(FileRequest::Open(editor.file_box_path()));
    }
    let save_tip = shortcuts::tip(ui.ctx(), "Save to the file box's path", &shortcuts::SAVE);
    if ui.button("Save").on_hover_text(save_tip).clicked() {
        request = Some(FileRequest::Save);
    }
    request
}

/// The file box's id (a dialog that cannot open hands it the keyboard).
pub fn file_box_id() -> egui::Id {
    egui::Id::unique("Environment file")
}

/// File: Open…, Save as…, Save live world…, the recent files.
fn file_menu(ui: &mut Ui, live_run: bool, recent: &[PathBuf]) -> Option<FileRequest> {
    let mut request = None;
    ui.menu_button("File", |ui| {
        let mut ask = |r| request = Some(r);
        let open_tip = shortcuts::tip(ui.ctx(), "Choose a file to open", &shortcuts::OPEN);
        if ui.button("Open…").on_hover_text(open_tip).clicked() {
            ask(FileRequest::OpenDialog);
        }
        if ui.button("Save as…").clicked() {
            ask(FileRequest::SaveAsDialog);
        }
        if ui
            .add_enabled(live_run, egui::Button::new("Save live world…"))
            .on_hover_text("The running world, objects where they are now, as a new file")
            .clicked()
        {
            ask(FileRequest::SaveLive);
        }
        // The page has no folder to open them from: the repository's environments are built in.
        #[cfg(target_arch = "wasm32")]
        {
            ui.separator();
            ui.label("Bundled environments");
            for (path, _) in crate::bundled::BUNDLED {
                let name = path.trim_start_matches("environments/");
                if ui.button(name).clicked() {
                    ask(FileRequest::Open(PathBuf::from(path)));
                }
            }
        }
        ui.separator();
        ui.label("Recent files");
        if recent.is_empty() {
            ui.weak("none yet");
        }
        for path in recent {
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let hover = path.display().to_string();
            if ui.button(name).on_hover_text(hover).clicked() {
                ask(FileRequest::Open(path.clone()));
            }
        }
        if !recent.is_empty() && ui.button("Clear recent files").clicked() {
            ask(FileRequest::ClearRecent);
        }
    });
    request
}

/// Undo and Redo; whether either was used.
fn undo_buttons(ui: &mut Ui, editor: &mut Editor, editing: bool) -> bool {
    let mut used = false;
    if ui
        .add_enabled(editing && editor.doc.can_undo(), egui::Button::new("Undo"))
        .clicked()
    {
        editor.undo();
        used = true;
    }
    if ui
        .add_enabled(editing && editor.doc.can_redo(), egui::Button::new("Redo"))
        .clicked()
    {
        editor.redo();
        used = true;
    }
    used
}

/// The tools and the class of new objects, each a button of the bar (so that the bar wraps
/// between them, not around a group of them).
fn tool_buttons(ui: &mut Ui, editor: &mut Editor, editing: bool) {
    for (tool, label) in [
        (Tool::Select, "Select"),
        (Tool::Rectangle, "Rectangle"),
        (Tool::Polygon, "Polygon"),
        (Tool::Disc, "Disc"),
        (Tool::Robot, "Robot"),
    ] {
        let button = egui::Button::selectable(editor.tool == tool, label);
        if ui.add_enabled(editing, button).clicked() {
            editor.choose(tool);
        }
    }
    ui.add_enabled(editing, egui::Label::new("as"));
    for (class, label) in [
        (ObjectClass::Repulsive, "Obstacle"),
        (ObjectClass::Attractive, "Target"),
    ] {
        let button = egui::Button::selectable(editor.insert_class == class, label);
        if ui.add_enabled(editing, button).clicked() {
            editor.insert_class = class;
        }
    }
}
