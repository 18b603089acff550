//! Editable fields whose widget ids come from what they edit, not from where they are laid out.
//!
//! egui numbers a widget by its place among its siblings, so a line that appears above a field
//! (a draft's "not applied" note, a message) renumbers it: a field being typed in loses the
//! keyboard after the first key, and the rest of what is typed goes to the app's keys. A
//! field here lives in a scope of its own keyed by what it edits (`monotony.lambda_growth`
//! of robot 0, the room's width), so it keeps its id, its focus and its text wherever it is.

use crate::a11y::Named;
use egui::{AsIdSalt, Id, Response, Ui, UiBuilder, Widget};

/// Runs `add` in a scope whose ids derive from `key` alone.
pub fn keyed<R>(ui: &mut Ui, key: impl AsIdSalt, add: impl FnOnce(&mut Ui) -> R) -> R {
    let scope = UiBuilder::new().scope_id(Id::unique(("field", key)));
    ui.scope_builder(scope, add).inner
}

/// Adds `widget`, named `name` for assistive technology, with an id from `key`.
pub fn add(ui: &mut Ui, key: impl AsIdSalt, name: &str, widget: impl Widget) -> Response {
    keyed(ui, key, |ui| ui.add(widget)).named(name)
}

/// [`add`], enabled or not.
pub fn add_enabled(
    ui: &mut Ui,
    enabled: bool,
    key: impl AsIdSalt,
    name: &str,
    widget: impl Widget,
) -> Response {
    keyed(ui, key, |ui| ui.add_enabled(enabled, widget)).named(name)
}

/// [`add_enabled`] in a bar that wraps (`Ui::horizontal_wrapped`): a scope starts where the
/// row's cursor is and so never wraps before its widget, so the row is ended here when the
/// widget, as wide as it was last frame, does not fit in what is left of it.
pub fn add_wrapping(
    ui: &mut Ui,
    enabled: bool,
    key: impl AsIdSalt,
    name: &str,
    widget: impl Widget,
) -> Response {
    let width_id = Id::unique(("field width", &key));
    let last_width: Option<f32> = ui.data(|d| d.get_temp(width_id));
    let row_started = ui.cursor().left() > ui.max_rect().left();
    if let Some(width) = last_width
        && ui.layout().main_wrap()
        && row_started
        && ui.available_size_before_wrap().x < width
    {
        ui.end_row();
    }
    let scope = UiBuilder::new().scope_id(Id::unique(("field", key)));
    let scoped = ui.scope_builder(scope, |ui| ui.add_enabled(enabled, widget));
    // The whole scope: a slider's number box and label are beside the slider.
    let width = scoped.response.rect.width();
    ui.data_mut(|d| d.insert_temp(width_id, width));
    scoped.inner.named(name)
}

/// [`add`] keyed by the name: for fields of which the window has only one.
pub fn add_named(ui: &mut Ui, name: &str, widget: impl Widget) -> Response {
    add(ui, name, name, widget)
}
