//! The top bar's *View* menu: rays, trails (shown, length, clear), the camera (fit, follow,
//! zoom) and which panels are shown.

use crate::shortcuts::{self, tip};
use crate::view_state::{AUTOMATIC_FROM, AUTOMATIC_KEEP, TRAIL_LENGTHS, TrailLength, ViewState};
use egui::Ui;

/// What the menu asks of the others.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ViewRequest {
    /// Drop the trajectories and marks drawn so far.
    pub clear_trails: bool,
    /// Fit the room to the view.
    pub fit: bool,
    /// Follow the selected robot, or stop following it.
    pub toggle_follow: bool,
}

/// `length` as the menu says it.
pub fn trail_length_label(length: TrailLength) -> String {
    let short = |n: u64| crate::panels::plots::short_number(n as f64);
    match length {
        TrailLength::Automatic => format!(
            "whole run, the last {} after {}",
            short(AUTOMATIC_KEEP),
            short(AUTOMATIC_FROM)
        ),
        TrailLength::WholeRun => "whole run, however long".into(),
        TrailLength::Last(n) => format!("last {} iterations", short(n)),
    }
}

/// The *View* menu button.
pub fn show(ui: &mut Ui, view: &mut ViewState) -> ViewRequest {
    let mut request = ViewRequest::default();
    let ctx = ui.ctx().clone();
    ui.menu_button("View", |ui| {
        ui.checkbox(&mut view.show_rays, "Rays of the selected robot");
        ui.separator();
        ui.checkbox(&mut view.trails.shown, "Trails and contact marks")
            .on_hover_text(tip(
                &ctx,
                "Show the trajectories and contact marks",
                &shortcuts::TRAILS,
            ));
        trail_length(ui, &mut view.trails.length);
        request.clear_trails = ui
            .button("Clear trails")
            .on_hover_text("Drop the trajectories and contact marks drawn so far")
            .clicked();
        ui.separator();
        request.fit = ui
            .button("Fit the room")
            .on_hover_text(tip(&ctx, "Show the whole room", &shortcuts::FIT))
            .clicked();
        let mut follow = view.camera.follow;
        if ui
            .checkbox(&mut follow, "Follow the selected robot")
            .on_hover_text(tip(
                &ctx,
                "Keep the selected robot in view",
                &shortcuts::FOLLOW,
            ))
            .changed()
        {
            request.toggle_follow = true;
        }
        ui.label(format!("Zoom ×{:.1}: wheel, + and -", view.camera.zoom));
        ui.separator();
        panel_toggles(ui, view);
    });
    request
}

/// The trail length as radio buttons in the menu itself: a combo box inside a menu does not
/// open (its popup closes the menu).
fn trail_length(ui: &mut Ui, length: &mut TrailLength) {
    ui.label("Keep of the trails")
        .on_hover_text("How much of the trajectories and marks stays drawn in a long run");
    ui.indent("trail length", |ui| {
        for choice in TRAIL_LENGTHS {
            ui.radio_value(length, choice, trail_length_label(choice));
        }
    });
}

/// Each panel: shown as the window's size allows, or as chosen here.
fn panel_toggles(ui: &mut Ui, view: &mut ViewState) {
    let size = ui.ctx().content_rect().size();
    let (left, right, plots) = view.panels.shown(size, crate::panels::plots::PANEL_HEIGHT);
    for (choice, shown, label) in [
        (&mut view.panels.left, left, "Left panel"),
        (&mut view.panels.right, right, "Controller panel"),
        (&mut view.panels.plots, plots, "Plots"),
    ] {
        let mut on = shown;
        if ui.checkbox(&mut on, label).changed() {
            *choice = Some(on);
        }
    }
    if ui
        .button("Panels as the window allows")
        .on_hover_text(
            "Small windows collapse the controller panel, then the left panel and the plots",
        )
        .clicked()
    {
        view.panels = Default::default();
    }
}
