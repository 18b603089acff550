//! The bottom panel: the selected robot's learning evolution graphic and its distance and
//! colour readings of the current frame (fig. B.3).

use crate::a11y;
use crate::naming::count;
use crate::paint;
use crate::robot_history::RobotHistory;
use crate::sim::Sim;
use egui::{Color32, Ui};
use egui_plot::{Line, Plot, PlotPoint, PlotPoints, Points, VLine};

/// Height of the bottom panel's plots.
pub const PLOT_HEIGHT: f32 = 190.0;
/// Height of the bottom panel: a title line over each plot.
pub const PANEL_HEIGHT: f32 = PLOT_HEIGHT + 20.0;

/// A count or an iteration in short form: `950`, `12k`, `1.5M`.
pub fn short_number(v: f64) -> String {
    let a = v.abs();
    let (scaled, suffix) = if a >= 1e9 {
        (v / 1e9, "G")
    } else if a >= 1e6 {
        (v / 1e6, "M")
    } else if a >= 1e3 {
        (v / 1e3, "k")
    } else {
        (v, "")
    };
    let text = if scaled.fract().abs() < 1e-9 || scaled.abs() >= 100.0 {
        format!("{scaled:.0}")
    } else if scaled.abs() >= 10.0 {
        format!("{scaled:.1}")
    } else {
        format!("{scaled:.2}")
    };
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    format!("{text}{suffix}")
}

/// An axis mark in short form.
fn short_mark(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    short_number(mark.value)
}

/// The plot's smallest grid spacing, in points (egui_plot's default, set explicitly: the
/// marks below are computed from it).
const GRID_SPACING_MIN: f32 = 8.0;
/// How far apart labelled marks are, at least, in points. egui_plot labels a mark only if
/// its step is wider than the axis's label spacing (fading it in up to the spacing's end):
/// 20 to 30 points on the y axis; on the x axis the plot's own 40 to 50 ([`x_axis`]), where a
/// short number (`2.25M`) fits, so that a narrow plot still has two numbers.
const X_LABEL_GAP: f64 = 50.0;
const Y_LABEL_GAP: f64 = 30.0;

/// The x axis: numbers in short form, labelled from 40 points apart.
fn x_axis<'a>() -> Vec<egui_plot::AxisHints<'a>> {
    vec![
        egui_plot::AxisHints::new_x()
            .formatter(short_mark)
            .label_spacing(40.0..=X_LABEL_GAP as f32),
    ]
}

/// The smallest step of 1, 2 or 5 × 10^k that is at least `at_least`.
fn nice_step(at_least: f64) -> f64 {
    let power = 10f64.powf(at_least.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&step| step >= at_least)
        .unwrap_or(10.0 * power)
}

/// Grid marks whose labelled step is a 1-2-5 step at least `label_gap` points wide, with
/// unlabelled lines at a fifth and a tenth of it. egui_plot's own marks are powers of ten in
/// three tiers, so a plot whose tenth of a power is too narrow for a label and whose power is
/// wider than the range shows no number at all (a learning plot past a few million
/// iterations); these always show two or more.
fn labelled_marks(input: egui_plot::GridInput, label_gap: f64) -> Vec<egui_plot::GridMark> {
    let per_point = input.base_step_size / GRID_SPACING_MIN as f64;
    if !per_point.is_finite() || per_point <= 0.0 {
        return Vec::new();
    }
    let major = nice_step(per_point * label_gap);
    let (lo, hi) = input.bounds;
    let mut marks: Vec<egui_plot::GridMark> = Vec::new();
    for step in [major, major / 5.0, major / 10.0] {
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        for k in first..=last {
            let value = k as f64 * step;
            // A coarser tier's mark is already there, with the coarser step.
            if !marks.iter().any(|m| (m.value - value).abs() < step * 1e-6) {
                marks.push(egui_plot::GridMark {
                    value,
                    step_size: step,
                });
            }
        }
    }
    marks
}

/// The learning evolution's title, its legend too: each count in its curve's colour, after a
/// swatch of it. A legend inside the plot would cover the newest end of the curves, which
/// rise towards the top right.
fn evolution_title(ui: &mut Ui, run: &RobotHistory, robot: usize) {
    let collisions = count(
        run.collisions + run.rear_contacts,
        "collision",
        "collisions",
    );
    let attractive = format!("{} attractive", run.attractive);
    let captures = count(run.captures, "capture", "captures");
    let monotonies = count(run.monotonies, "monotony", "monotonies");
    let font = egui::TextStyle::Body.resolve(ui.style());
    let text = ui.visuals().text_color();
    let mut job = egui::text::LayoutJob::default();
    let mut add = |s: &str, colour: Color32| {
        job.append(s, 0.0, egui::TextFormat::simple(font.clone(), colour));
    };
    // Short, so that the three swatches fit a third of a 1400-point window; the rest on hover.
    add(&format!("Robot {robot}: "), text);
    add("— ", paint::EVOLUTION_REPULSIVE);
    add(&format!("{collisions}, "), text);
    add("— ", paint::EVOLUTION_ATTRACTIVE);
    add(&format!("{attractive}, "), text);
    add("| ", paint::EVOLUTION_MONOTONY);
    add(&monotonies, text);
    ui.add(egui::Label::new(job).truncate()).on_hover_text(format!(
        "Learning evolution of robot {robot}: {collisions}, {attractive}, {captures}, {monotonies}.\nBlue: repulsive contacts (collisions), accumulated; yellow: attractive contacts; red lines: monotonies."
    ));
}

/// A title line that never wraps: cut with "…" where the plot is narrow, whole on hover.
fn title(ui: &mut Ui, text: String) {
    ui.add(egui::Label::new(text.clone()).truncate())
        .on_hover_text(text);
}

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
    // Three plots side by side, never wider than the panel (a small window narrows them).
    let spacing = ui.spacing().item_spacing.x;
    let w = ((ui.available_width() - 2.0 * spacing) / 3.0)
        .floor()
        .max(60.0);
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
fn evolution(ui: &mut Ui, run: &RobotHistory, robot: usize, it: f64, w: f32) {
    evolution_title(ui, run, robot);
    let plot = Plot::new("evolution")
        .height(PLOT_HEIGHT - 20.0)
        .width(w)
        .grid_spacing(GRID_SPACING_MIN..=300.0)
        .x_grid_spacer(|input| labelled_marks(input, X_LABEL_GAP))
        .y_grid_spacer(|input| labelled_marks(input, Y_LABEL_GAP))
        .custom_x_axes(x_axis())
        .y_axis_formatter(short_mark)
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
                        .color(paint::EVOLUTION_MONOTONY)
                        .width(1.0),
                );
            }
            for (name, curve, colour) in [
                (
                    "repulsive",
                    &run.evolution_repulsive,
                    paint::EVOLUTION_REPULSIVE,
                ),
                (
                    "attractive",
                    &run.evolution_attractive,
                    paint::EVOLUTION_ATTRACTIVE,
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
        self::title(ui, format!("{title} (sensor 0 = right)"));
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
            .grid_spacing(GRID_SPACING_MIN..=300.0)
            .x_grid_spacer(|input| labelled_marks(input, X_LABEL_GAP))
            .custom_x_axes(x_axis())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The marks egui_plot would label on an axis `points` long showing `0..=range`: those
    /// whose step is wider than `min_gap` points.
    fn labelled(
        spacer: impl Fn(egui_plot::GridInput) -> Vec<egui_plot::GridMark>,
        range: f64,
        points: f64,
        min_gap: f64,
    ) -> Vec<String> {
        let input = egui_plot::GridInput {
            bounds: (0.0, range),
            base_step_size: range / points * GRID_SPACING_MIN as f64,
        };
        let mut marks: Vec<_> = spacer(input)
            .into_iter()
            .filter(|m| m.step_size * points / range > min_gap)
            .collect();
        marks.sort_by(|a, b| a.value.total_cmp(&b.value));
        marks.into_iter().map(|m| short_number(m.value)).collect()
    }

    #[test]
    fn the_iteration_axis_has_numbers_at_any_length() {
        for range in [50.0, 900.0, 12_000.0, 2.2e6, 3.3e6, 7.5e6, 9.9e6, 4e7, 2e9] {
            for points in [110.0, 180.0, 300.0, 430.0] {
                let x = labelled(|i| labelled_marks(i, X_LABEL_GAP), range, points, 40.0);
                assert!(x.len() >= 2, "{range} over {points} points: {x:?}");
                // The plot is 170 points high, its y axis about 150 of them.
                let y = labelled(|i| labelled_marks(i, Y_LABEL_GAP), range, 150.0, 20.0);
                assert!(y.len() >= 2, "y {range}: {y:?}");
            }
        }
        let x = labelled(|i| labelled_marks(i, X_LABEL_GAP), 3.3e6, 430.0, 40.0);
        assert_eq!(x, ["0", "500k", "1M", "1.5M", "2M", "2.5M", "3M"]);
        let x = labelled(|i| labelled_marks(i, X_LABEL_GAP), 3.3e6, 110.0, 40.0);
        assert_eq!(x, ["0", "2M"]);
    }

    #[test]
    fn egui_plots_own_marks_lose_the_numbers_of_a_long_run() {
        // Why the plot has marks of its own: at 7.5M iterations over 300 points the powers of
        // ten leave only "0".
        let default = egui_plot::log_grid_spacer(10);
        assert_eq!(labelled(default, 7.5e6, 300.0, 60.0), ["0"]);
    }

    #[test]
    fn numbers_in_short_form() {
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(950.0), "950");
        assert_eq!(short_number(12_000.0), "12k");
        assert_eq!(short_number(1_500_000.0), "1.5M");
        assert_eq!(short_number(2_250_000.0), "2.25M");
        assert_eq!(short_number(250_000.0), "250k");
        assert_eq!(short_number(0.5), "0.5");
    }
}
