//! The bottom panel: the selected robot's learning evolution graphic and its distance and
//! colour readings of the current frame (fig. B.3).

use crate::a11y;
use crate::robot_run::RobotRun;
use crate::sim::Sim;
use crate::view;
use egui::{Color32, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoint, PlotPoints, Points, VLine};

/// Height of the bottom panel's plots.
pub const PLOT_HEIGHT: f32 = 190.0;

/// Points drawn per learning-evolution curve: a few per horizontal pixel of the plot.
pub const EVOLUTION_POINTS: usize = 1024;

/// Monotonies marked on the learning evolution graphic: the newest.
const MONOTONIES_SHOWN: usize = 400;

/// At most about `max` points of a curve: every k-th, the first and the last. The learning
/// evolution curves are accumulated counts (monotone), so at the plot's resolution the thinned
/// curve is the same line; it costs the same to draw however long the run.
pub fn decimate(points: &[PlotPoint], max: usize) -> Vec<PlotPoint> {
    if points.len() <= max {
        return points.to_vec();
    }
    let step = points.len().div_ceil(max.max(2) - 1);
    let mut out: Vec<_> = points.iter().step_by(step).copied().collect();
    if let Some(&last) = points.last()
        && out.last() != Some(&last)
    {
        out.push(last);
    }
    out
}

/// The plots of robot `robot` of `sim` (a hint while editing).
pub fn show(ui: &mut Ui, sim: Option<&Sim>, robot: usize) {
    let Some(sim) = sim else {
        ui.label("Learning evolution and sensor readings appear here when the simulation runs.");
        return;
    };
    let Some(run) = sim.robots.get(robot) else {
        return;
    };
    let frame = sim.world().frames().get(robot);
    let w = (ui.available_width() / 3.0 - 8.0).max(100.0);
    ui.horizontal(|ui| {
        ui.vertical(|ui| {
            ui.set_width(w);
            evolution(ui, run, robot, sim.iteration() as f64, w);
        });
        if let Some(frame) = frame {
            let distance_blue = Color32::from_rgb(40, 60, 200);
            let colour_orange = Color32::from_rgb(200, 120, 0);
            readings(
                ui,
                "Distance readings",
                &frame.distances,
                distance_blue,
                "distances",
                w,
            );
            readings(
                ui,
                "Colour readings",
                &frame.colours,
                colour_orange,
                "colours",
                w,
            );
        }
    });
}

/// The learning evolution graphic: accumulated repulsive and attractive contacts up to
/// iteration `it`, a line at each monotony.
fn evolution(ui: &mut Ui, run: &RobotRun, robot: usize, it: f64, w: f32) {
    ui.label(format!(
        "Learning evolution, robot {robot}: {} collisions, {} attractive, {} captures, {} monotonies",
        run.collisions + run.rear_contacts,
        run.attractive,
        run.captures,
        run.monotonies
    ));
    let plot = Plot::new("evolution")
        .height(PLOT_HEIGHT - 20.0)
        .width(w)
        .legend(Legend::default())
        .include_x(0.0)
        .include_x(it.max(1.0))
        .include_y(0.0)
        .show(ui, |plot| {
            let skip = run
                .monotony_iterations
                .len()
                .saturating_sub(MONOTONIES_SHOWN);
            for &m in &run.monotony_iterations[skip..] {
                plot.vline(
                    VLine::new("monotony", m)
                        .color(view::EVOLUTION_MONOTONY)
                        .width(1.0),
                );
            }
            for (name, curve, colour) in [
                (
                    "repulsive",
                    &run.evolution_repulsive,
                    view::EVOLUTION_REPULSIVE,
                ),
                (
                    "attractive",
                    &run.evolution_attractive,
                    view::EVOLUTION_ATTRACTIVE,
                ),
            ] {
                plot.line(
                    Line::new(name, PlotPoints::Owned(up_to(curve, it)))
                        .color(colour)
                        .allow_band(false)
                        .width(2.0),
                );
            }
        });
    a11y::describe(
        &plot.response,
        egui::Role::Figure,
        "Learning evolution plot",
    );
}

/// A count's curve, thinned, held level up to iteration `it`.
fn up_to(curve: &[PlotPoint], it: f64) -> Vec<PlotPoint> {
    let mut points = decimate(curve, EVOLUTION_POINTS);
    points.push(PlotPoint::new(it, points.last().map_or(0.0, |p| p.y)));
    points
}

/// One reading per sensor, sensor 0 on the robot's right.
fn readings(ui: &mut Ui, title: &str, values: &[f64], colour: Color32, id: &str, w: f32) {
    ui.vertical(|ui| {
        ui.set_width(w);
        ui.label(format!("{title} (sensor 0 = right)"));
        let pts: Vec<[f64; 2]> = values
            .iter()
            .enumerate()
            .map(|(k, &v)| [k as f64, v])
            .collect();
        let plot = Plot::new(id)
            .height(PLOT_HEIGHT - 20.0)
            .width(w)
            .include_y(0.0)
            .include_y(1.0)
            .include_x(0.0)
            .include_x(values.len().saturating_sub(1) as f64)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(Line::new(title, PlotPoints::new(pts.clone())).color(colour));
                plot.points(
                    Points::new(title, PlotPoints::new(pts))
                        .color(colour)
                        .radius(1.5),
                );
            });
        a11y::describe(&plot.response, egui::Role::Figure, &format!("{title} plot"));
    });
}
