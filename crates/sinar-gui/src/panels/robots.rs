//! The robots of the run, one line each: their counters and whether they are trapped. Shown
//! in the left panel (a click selects the robot) and as the tooltip of the top bar's totals.

use crate::robot_history::{RobotHistory, TRAPPED_WINDOW};
use crate::sim::Sim;
use egui::{Color32, RichText, Ui};
use sinar_world::StartPose;

/// The colour of the "trapped" flag.
pub const TRAPPED: Color32 = Color32::from_rgb(200, 60, 0);

/// `0 "east"`, or `0` when the start has no name here.
pub fn robot_name(i: usize, names: &[StartPose]) -> String {
    match names.get(i) {
        Some(s) if !s.name.is_empty() => format!("{i} \"{}\"", s.name),
        _ => i.to_string(),
    }
}

/// The totals over every robot: collisions (rear contacts included), captures, monotonies.
pub fn totals(sim: &Sim) -> [u64; 3] {
    sim.robots.iter().fold([0; 3], |a, r| {
        [
            a[0] + r.collisions + r.rear_contacts,
            a[1] + r.captures,
            a[2] + r.monotonies,
        ]
    })
}

/// The table, robots named by `names`; a click on a robot's name sets `selected` (when
/// given).
pub fn table(ui: &mut Ui, sim: &Sim, names: &[StartPose], mut selected: Option<&mut usize>) {
    egui::Grid::new("robots")
        .num_columns(5)
        .striped(true)
        .show(ui, |ui| {
            // Short headers: the left panel is narrow.
            for (h, hint) in [
                ("robot", "The robot and the start pose it began at"),
                (
                    "coll.",
                    "Collisions: iterations in contact, rear contacts included",
                ),
                ("capt.", "Captures"),
                ("mono.", "Monotonies"),
                ("", ""),
            ] {
                let label = ui.label(RichText::new(h).small());
                if !hint.is_empty() {
                    label.on_hover_text(hint);
                }
            }
            ui.end_row();
            for (i, r) in sim.robots.iter().enumerate() {
                let name = robot_name(i, names);
                match selected.as_deref_mut() {
                    Some(sel) => {
                        let is = *sel == i;
                        if ui.selectable_label(is, name).clicked() {
                            *sel = i;
                        }
                    }
                    None => {
                        ui.label(name);
                    }
                }
                row(ui, r);
                ui.end_row();
            }
        });
}

fn row(ui: &mut Ui, r: &RobotHistory) {
    ui.label((r.collisions + r.rear_contacts).to_string());
    ui.label(r.captures.to_string());
    ui.label(r.monotonies.to_string());
    if r.is_trapped() {
        ui.colored_label(TRAPPED, "trapped").on_hover_text(format!(
            "Collided on {} of the last {TRAPPED_WINDOW} iterations",
            r.recent_collisions.collisions()
        ));
    } else {
        ui.label("");
    }
}

/// The left panel's *Robots* section while a simulation exists. It scrolls sideways rather
/// than widen the panel as the counts grow (a wider panel would narrow the world view and
/// have its trail layer redrawn).
pub fn section(ui: &mut Ui, sim: &Sim, names: &[StartPose], selected: &mut usize) {
    ui.heading("Robots");
    egui::ScrollArea::horizontal()
        .id_salt("robots")
        .show(ui, |ui| table(ui, sim, names, Some(selected)));
}
