//! The app's keys outside the editor's: the files (Ctrl+O, Ctrl+S), the run (start or pause,
//! one step) and the view (fit, follow, zoom, trails). Each has one shortcut, named in the
//! tooltip of the control it stands for. They are left to a focused widget (a text box being
//! typed in, a button reached with Tab); the plain keys do not fire with Ctrl, Alt or Cmd held
//! (the editor's Ctrl+Z and Ctrl+Y).

use egui::{Key, KeyboardShortcut, Modifiers};

/// File ▸ Open… (the dialog, or the file box where there is none).
pub const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
/// The Save button: the environment to the file box's path.
pub const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
/// Start or pause the run.
pub const START_PAUSE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Space);
/// One iteration (the period key: `S` would sit next to the Ctrl+S of the file menus).
pub const STEP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Period);
/// Fit the room to the view.
pub const FIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Home);
/// Follow the selected robot, or stop.
pub const FOLLOW: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F);
/// Zoom in.
pub const ZOOM_IN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Plus);
/// `=` is the unshifted `+` of most keyboards.
pub const ZOOM_IN_EQUALS: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Equals);
/// Zoom out.
pub const ZOOM_OUT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Minus);
/// Show or hide the trajectories and marks.
pub const TRAILS: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::T);

/// A key's zoom step.
pub const ZOOM_STEP: f32 = 1.25;

/// What a key asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyAction {
    /// File ▸ Open…
    Open,
    /// Save.
    Save,
    /// Start or pause the run.
    StartPause,
    /// One iteration.
    Step,
    /// Fit the room to the view.
    Fit,
    /// Follow the selected robot, or stop.
    Follow,
    /// Zoom in.
    ZoomIn,
    /// Zoom out.
    ZoomOut,
    /// Show or hide the trajectories and marks.
    Trails,
}

/// The keys pressed this frame, in a fixed order; none while a widget has the keyboard.
pub fn pressed(ctx: &egui::Context) -> Vec<KeyAction> {
    if ctx.memory(|m| m.focused().is_some()) {
        return Vec::new();
    }
    ctx.input_mut(|i| {
        [
            (OPEN, KeyAction::Open),
            (SAVE, KeyAction::Save),
            (START_PAUSE, KeyAction::StartPause),
            (STEP, KeyAction::Step),
            (FIT, KeyAction::Fit),
            (FOLLOW, KeyAction::Follow),
            (ZOOM_IN, KeyAction::ZoomIn),
            (ZOOM_IN_EQUALS, KeyAction::ZoomIn),
            (ZOOM_OUT, KeyAction::ZoomOut),
            (TRAILS, KeyAction::Trails),
        ]
        .into_iter()
        .filter(|(shortcut, _)| i.consume_shortcut(shortcut))
        .map(|(_, action)| action)
        .collect()
    })
}

/// A tooltip that names the key: "Start or resume the run (Space)".
pub fn tip(ctx: &egui::Context, what: &str, shortcut: &KeyboardShortcut) -> String {
    format!("{what} ({})", ctx.format_shortcut(shortcut))
}
