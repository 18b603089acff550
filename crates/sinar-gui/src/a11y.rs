//! Accessible names (AccessKit) for widgets that have no visible label of their own: text boxes
//! and number fields beside a caption, combo boxes showing only their value, checkboxes of the
//! parameter tree, and the custom-painted views (the world, the networks, the plots).
//!
//! A tooltip is not a name: a screen reader (and kittest's `get_by_label`) reads the AccessKit
//! node's label, which these helpers set.

use egui::{Response, Role, WidgetInfo};

/// Names a widget for assistive technology.
pub trait Named: Sized {
    /// Gives the widget `name` as its accessible name (what a screen reader says, what
    /// kittest's `get_by_label` finds), keeping its role and value.
    fn named(self, name: &str) -> Self;
}

impl Named for Response {
    fn named(self, name: &str) -> Self {
        self.ctx.accesskit_node_builder(self.id, |node| {
            node.clear_labelled_by();
            node.set_label(name);
        });
        self
    }
}

/// Gives a custom-painted area (a view, not a widget of egui's) an AccessKit node with `role`
/// and `name`.
pub fn describe(response: &Response, role: Role, name: &str) {
    response.widget_info(|| WidgetInfo::labeled(role, true, name));
}
