//! The neural views of the selected robot's CONAR controller (figs. B.5-B.7): the PI grid, the
//! AR, RR and actuator neurons, and the PI winners over time.

use crate::a11y;
use crate::robot_history::RobotHistory;
use crate::sim::Sim;
use egui::{Color32, Sense, Stroke, Ui};
use egui_plot::{Line, Plot, PlotPoints};

const NOT_YET: &str = "Start or step the simulation to see the networks.";

/// The views of robot `robot` of `sim` (none while editing).
pub fn show(ui: &mut Ui, sim: Option<&Sim>, robot: usize) {
    let Some((run, brain)) = sim.and_then(|s| Some((s.robots.get(robot)?, s.brain(robot)?))) else {
        ui.label(NOT_YET);
        return;
    };
    let Some(c) = brain.conar() else {
        ui.label("An external controller: no neural views.");
        return;
    };
    pi_grid(ui, c);
    ui.add_space(6.0);
    neuron_row(ui, "AR", c.attraction().outputs(), None);
    let bounds = c.params().repulsion_activity.bounds;
    neuron_row(
        ui,
        "RR",
        c.repulsion().outputs(),
        Some((c.repulsion_activity(), bounds)),
    );
    neuron_row(ui, "Actuator", c.actuator().activation(), None);
    ui.add_space(6.0);
    ui.strong("PI winner outputs per column over time (fig. B.7)");
    winners_plot(ui, run, c.proximity().columns());
    super::extension_views::show(ui, c);
}

/// A neuron's fill: darker for a stronger output.
fn grey(output: f64) -> Color32 {
    let g = (255.0 * (1.0 - output.clamp(0.0, 1.0))) as u8;
    Color32::from_gray(g)
}

/// The PI grid: a circle per neuron, columns across, the winner of each column filled with its
/// output, a red square on proud neurons.
fn pi_grid(ui: &mut Ui, c: &conar::Conar) {
    let pi = c.proximity();
    let (q, l) = (pi.columns(), pi.neurons());
    ui.strong(format!(
        "PI: {q} columns × {l} neurons (darker = stronger output, red = proud)"
    ));
    let cell = ((ui.available_width() - 8.0) / q as f32).clamp(6.0, 16.0);
    let (rect, grid) =
        ui.allocate_exact_size(egui::vec2(cell * q as f32, cell * l as f32), Sense::hover());
    a11y::describe(
        &grid,
        egui::Role::Image,
        &format!("PI grid: {q} columns of {l} neurons"),
    );
    let painter = ui.painter_at(rect);
    for k in 0..q {
        let winner = pi.winners()[k];
        let out = pi.outputs()[k];
        let proud = pi.proud(k);
        for j in 0..l {
            let centre = rect.min + egui::vec2((k as f32 + 0.5) * cell, (j as f32 + 0.5) * cell);
            let o = if winner == Some(j) { out } else { 0.0 };
            painter.circle(
                centre,
                cell * 0.42,
                grey(o),
                Stroke::new(0.5, Color32::DARK_GRAY),
            );
            if proud.get(j).copied().unwrap_or(false) {
                painter.rect_filled(
                    egui::Rect::from_center_size(centre, egui::vec2(cell * 0.3, cell * 0.3)),
                    0.0,
                    Color32::RED,
                );
            }
        }
    }
}

/// A row of neurons; with `activity`, a thick bar under each showing its degree of activity.
fn neuron_row(ui: &mut Ui, label: &str, outputs: &[f64], activity: Option<(&[f64], [f64; 2])>) {
    ui.label(label);
    let n = outputs.len().max(1);
    let cell = ((ui.available_width() - 8.0) / n as f32).clamp(5.0, 16.0);
    let h = cell + if activity.is_some() { 8.0 } else { 0.0 };
    let (rect, row) = ui.allocate_exact_size(egui::vec2(cell * n as f32, h), Sense::hover());
    a11y::describe(&row, egui::Role::Image, &format!("{label} neurons"));
    let painter = ui.painter_at(rect);
    for (k, &o) in outputs.iter().enumerate() {
        let centre = rect.min + egui::vec2((k as f32 + 0.5) * cell, cell * 0.5);
        painter.circle(
            centre,
            cell * 0.42,
            grey(o),
            Stroke::new(0.5, Color32::DARK_GRAY),
        );
        if let Some((act, [lo, hi])) = activity {
            let e = act.get(k).copied().unwrap_or(0.0);
            let f = if hi > lo {
                ((e - lo) / (hi - lo)).clamp(0.0, 1.0)
            } else {
                0.0
            } as f32;
            let y = rect.min.y + cell + 4.0;
            let x0 = centre.x - cell * 0.45;
            painter.line_segment(
                [egui::pos2(x0, y), egui::pos2(x0 + cell * 0.9 * f, y)],
                Stroke::new(3.0, Color32::from_rgb(200, 60, 0)),
            );
        }
    }
}

/// The winner output of each of the `q` PI columns over the last iterations, a line each.
fn winners_plot(ui: &mut Ui, robot: &RobotHistory, q: usize) {
    let history = &robot.winners;
    let plot = Plot::new("winners")
        .height(220.0)
        .show_axes([false, true])
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .include_y(0.0)
        .include_y(q as f64)
        .show(ui, |plot| {
            for k in 0..q {
                let pts: PlotPoints = history
                    .iter()
                    .enumerate()
                    .map(|(t, outs)| {
                        [
                            t as f64,
                            k as f64 + 0.9 * outs.get(k).copied().unwrap_or(0.0),
                        ]
                    })
                    .collect();
                plot.line(
                    Line::new(format!("column {k}"), pts)
                        .color(Color32::BLACK)
                        .width(1.0),
                );
            }
        });
    a11y::describe(
        &plot.response,
        egui::Role::Figure,
        "PI winner outputs over time",
    );
}
