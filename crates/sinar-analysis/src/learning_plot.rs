//! The learning evolution graphic (thesis fig. 3.9 c/d, ch. 3.7): accumulated collisions
//! (blue) and accumulated attractive contacts (yellow) over iterations, with a red vertical line
//! at each monotony (ch. 4.7, fig. 4.1). A run with several robots gets one panel per robot or
//! one combined panel. Drawn with plotters through [`crate::chart`], as PNG or SVG.

use crate::chart::{
    ATTRACTIVE, Area, COLLISIONS, FONT, GRID, MONOTONY, MUTED, drawing_error, render_png,
    render_svg,
};
use plotters::coord::types::RangedCoordu64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use sinar_session::{EventKind, RunEvent};

/// Colours of the thesis's graphic, as RGB triples: the collisions' blue.
pub const COLLISION_BLUE: (u8, u8, u8) = (COLLISIONS.0, COLLISIONS.1, COLLISIONS.2);
/// The attractive contacts' yellow, darkened to read on white.
pub const ATTRACTIVE_YELLOW: (u8, u8, u8) = (ATTRACTIVE.0, ATTRACTIVE.1, ATTRACTIVE.2);
/// The monotonies' red.
pub const MONOTONY_RED: (u8, u8, u8) = (MONOTONY.0, MONOTONY.1, MONOTONY.2);

/// Why a plot could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The picture is narrower than 300 pixels or its panels lower than 150.
    #[error("plot size {width}×{height} is not drawable")]
    Size {
        /// The picture's width, pixels.
        width: u32,
        /// The picture's height, pixels: the title and every panel.
        height: u32,
    },
    /// The last iteration shown is not after the first.
    #[error("iteration range {first}..={last} is empty")]
    Range {
        /// The first iteration shown.
        first: u64,
        /// The last iteration shown.
        last: u64,
    },
    /// The drawing library failed; its message.
    #[error("cannot draw the plot: {0}")]
    Draw(String),
}

/// One robot per panel, or every robot summed in one panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One panel per robot, in robot order.
    PerRobot,
    /// One panel of every robot's events together.
    Combined,
}

/// What to draw and how big.
#[derive(Clone, Debug, PartialEq)]
pub struct LearningPlotOptions {
    /// The picture's title.
    pub title: String,
    /// The first iteration shown (the whole run is shown, usually).
    pub first_iteration: u64,
    /// The last iteration shown.
    pub last_iteration: u64,
    /// Robots of the run; robots without events still get a panel in [`Layout::PerRobot`].
    pub robots: usize,
    /// One panel per robot or one for all.
    pub layout: Layout,
    /// Phase starts to mark with a dashed grey line and the phase's name, e.g. the test phase.
    pub phase_starts: Vec<(u64, String)>,
    /// Image width and the height of each panel, in pixels.
    pub width: u32,
    /// The height of each panel, in pixels.
    pub panel_height: u32,
}

impl LearningPlotOptions {
    /// Defaults for a run over `first..=last`: 900 × 420 per panel, one panel per robot.
    pub fn new(
        title: impl Into<String>,
        first_iteration: u64,
        last_iteration: u64,
        robots: usize,
    ) -> Self {
        Self {
            title: title.into(),
            first_iteration,
            last_iteration,
            robots: robots.max(1),
            layout: Layout::PerRobot,
            phase_starts: Vec::new(),
            width: 900,
            panel_height: 420,
        }
    }
}

/// The accumulated curves of one panel: sorted iterations of each event.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LearningSeries {
    /// The panel's label (`robot 0`, `2 robots together`), or empty for a lone robot.
    pub label: String,
    /// Iterations of collisions (repulsive and rear contacts), ascending.
    pub collisions: Vec<u64>,
    /// Iterations of attractive contacts, ascending.
    pub attractive: Vec<u64>,
    /// Iterations of monotonies, ascending.
    pub monotonies: Vec<u64>,
}

impl LearningSeries {
    /// Collects the events of `robot` (or of every robot for `None`) within the range.
    pub fn from_events(
        events: &[RunEvent],
        robot: Option<usize>,
        first: u64,
        last: u64,
        label: String,
    ) -> Self {
        let mut series = LearningSeries {
            label,
            ..Self::default()
        };
        for e in events {
            if robot.is_some_and(|r| r != e.robot) || !(first..=last).contains(&e.iteration) {
                continue;
            }
            match e.kind {
                k if k.is_collision() => series.collisions.push(e.iteration),
                EventKind::Attractive => series.attractive.push(e.iteration),
                EventKind::Monotony => series.monotonies.push(e.iteration),
                _ => {}
            }
        }
        // Per-iteration counting, as in the metrics: one collision per robot per iteration.
        // Combined panels keep every robot's, so dedup only applies to a single robot.
        series.collisions.sort_unstable();
        if robot.is_some() {
            series.collisions.dedup();
        }
        series.attractive.sort_unstable();
        series.monotonies.sort_unstable();
        series
    }
}

/// The panels the options ask for.
pub fn learning_series(events: &[RunEvent], options: &LearningPlotOptions) -> Vec<LearningSeries> {
    let (first, last) = (options.first_iteration, options.last_iteration);
    match options.layout {
        Layout::Combined => {
            let label = if options.robots > 1 {
                format!("{} robots together", options.robots)
            } else {
                String::new()
            };
            vec![LearningSeries::from_events(
                events, None, first, last, label,
            )]
        }
        Layout::PerRobot => {
            let robots = events
                .iter()
                .map(|e| e.robot + 1)
                .max()
                .unwrap_or(0)
                .max(options.robots);
            (0..robots)
                .map(|r| {
                    let label = if robots > 1 {
                        format!("robot {r}")
                    } else {
                        String::new()
                    };
                    LearningSeries::from_events(events, Some(r), first, last, label)
                })
                .collect()
        }
    }
}

/// Height of the title strip above the panels, in pixels.
const TITLE_HEIGHT: u32 = 44;

/// Checks the options and gathers the panels; the picture's size follows from them.
fn layout(
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<(Vec<LearningSeries>, u32, u32), PlotError> {
    if options.last_iteration <= options.first_iteration {
        return Err(PlotError::Range {
            first: options.first_iteration,
            last: options.last_iteration,
        });
    }
    let panels = learning_series(events, options);
    let height = TITLE_HEIGHT + options.panel_height * panels.len() as u32;
    if options.width < 300 || options.panel_height < 150 {
        return Err(PlotError::Size {
            width: options.width,
            height,
        });
    }
    Ok((panels, options.width, height))
}

/// Renders the graphic as PNG bytes.
pub fn learning_png(
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<Vec<u8>, PlotError> {
    let (panels, width, height) = layout(events, options)?;
    render_png(width, height, |root| draw_learning(root, &panels, options)).map_err(PlotError::Draw)
}

/// Renders the graphic as an SVG document, for pictures that are scaled after drawing.
pub fn learning_svg(
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<String, PlotError> {
    let (panels, width, height) = layout(events, options)?;
    render_svg(width, height, |root| draw_learning(root, &panels, options)).map_err(PlotError::Draw)
}

/// Error of [`write_learning_png`] and [`write_learning_svg`].
#[derive(Debug, thiserror::Error)]
pub enum WritePlotError {
    /// The graphic could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The picture's file.
        path: String,
        /// The error of the write.
        #[source]
        source: std::io::Error,
    },
}

/// Renders the graphic and writes it to `path` (`learning.png`) atomically.
pub fn write_learning_png(
    path: &std::path::Path,
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<(), WritePlotError> {
    write(path, &learning_png(events, options)?)
}

/// Renders the graphic as SVG and writes it to `path` (`learning.svg`) atomically.
pub fn write_learning_svg(
    path: &std::path::Path,
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<(), WritePlotError> {
    write(path, learning_svg(events, options)?.as_bytes())
}

fn write(path: &std::path::Path, bytes: &[u8]) -> Result<(), WritePlotError> {
    atomic_file::write_atomic(path, bytes).map_err(|source| WritePlotError::Io {
        path: path.display().to_string(),
        source,
    })
}

fn draw_learning<DB: DrawingBackend>(
    root: &Area<DB>,
    panels: &[LearningSeries],
    options: &LearningPlotOptions,
) -> Result<(), String> {
    let (title, body) = root.split_vertically(TITLE_HEIGHT);
    let (width, height) = title.dim_in_pixel();
    title
        .draw_text(
            &options.title,
            &(FONT, 20)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (width as i32 / 2, height as i32 / 2 + 2),
        )
        .map_err(drawing_error)?;
    for (series, area) in panels.iter().zip(body.split_evenly((panels.len(), 1))) {
        draw_panel(&area, series, options)?;
    }
    Ok(())
}

/// Text sizes, in pixels.
const LABEL: u32 = 15;
const TICK: u32 = 13;
const LEGEND: u32 = 14;

/// The panel's chart: iterations across, accumulated events up.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordu64, RangedCoordu64>>;

/// One panel: its header (label and legend), the axes, the monotonies and phase starts, then the
/// two curves over them.
fn draw_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    series: &LearningSeries,
    options: &LearningPlotOptions,
) -> Result<(), String> {
    let y_max = y_axis_top(series);
    // The axis starts one before the first iteration, so a run from iteration 1 starts at 0.
    let (first, last) = (
        options.first_iteration.saturating_sub(1),
        options.last_iteration,
    );
    let plot = draw_header(area, series)?;
    let mut chart = draw_axes(&plot, first, last, y_max)?;
    draw_monotonies(&mut chart, series, y_max)?;
    draw_phase_starts(&mut chart, &plot, options, first, last, y_max)?;
    draw_curves(&mut chart, series, first, last)
}

/// The y axis's top: a round number, so the highest grid line is labelled and the curves never
/// touch the frame.
fn y_axis_top(series: &LearningSeries) -> u64 {
    let highest = series.collisions.len().max(series.attractive.len()).max(1) as f64;
    nice_ticks(0.0, highest, 5)
        .last()
        .copied()
        .unwrap_or(1.0)
        .max(highest) as u64
}

/// The plot's text at `size` pixels, in black.
fn legend_font(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// Draws the header above the plotting area, the panel's label and the legend, so that the
/// legend never hides a curve (the collision curve rises steeply in the top-left corner, where
/// legends usually go); returns the plotting area below it.
fn draw_header<DB: DrawingBackend>(
    area: &Area<DB>,
    series: &LearningSeries,
) -> Result<Area<DB>, String> {
    let legend = legend_entries(series);
    let (width, _) = area.dim_in_pixel();
    let label_width = if series.label.is_empty() {
        0
    } else {
        text_width(area, &series.label, &legend_font(LABEL + 1)) + 24
    };
    // Shrink the legend's text rather than overflow a narrow picture, and wrap it onto more
    // rows when even the smallest text does not fit beside the label.
    let fits = |size| legend_width(area, &legend, size) + label_width + 2 * MARGIN as u32 <= width;
    let size = [LEGEND, 12, 10]
        .into_iter()
        .find(|&s| fits(s))
        .unwrap_or(12);
    let rows = legend_rows(area, &legend, size, width, label_width);
    let (header, plot) = area.split_vertically(ROW_HEIGHT * rows.len() as u32 + 12);
    if !series.label.is_empty() {
        header
            .draw_text(
                &series.label,
                &legend_font(LABEL + 1).pos(Pos::new(HPos::Left, VPos::Center)),
                (14, 20),
            )
            .map_err(drawing_error)?;
    }
    let mut start = 0;
    for (row, count) in rows.iter().enumerate() {
        let entries = &legend[start..start + count];
        start += count;
        draw_legend(
            &header,
            entries,
            size,
            width as i32 - MARGIN - legend_width(&header, entries, size) as i32,
            20 + (ROW_HEIGHT * row as u32) as i32,
        )?;
    }
    Ok(plot)
}

/// The axes, their labels and the grid, over iterations `first..last` and counts `0..y_max`.
fn draw_axes<'a, DB: DrawingBackend>(
    plot: &'a Area<DB>,
    first: u64,
    last: u64,
    y_max: u64,
) -> Result<Chart<'a, DB>, String> {
    let y_label_width = text_width(plot, &format_count(y_max as f64), &legend_font(TICK));
    // The long description where the axis is tall enough for it.
    let (_, plot_height) = plot.dim_in_pixel();
    let y_desc = if text_width(plot, "accumulated events", &legend_font(LABEL)) + 80 <= plot_height
    {
        "accumulated events"
    } else {
        "events"
    };
    let mut chart = ChartBuilder::on(plot)
        .margin_top(8)
        .margin_right(MARGIN)
        .margin_left(10)
        .margin_bottom(6)
        .x_label_area_size(46)
        .y_label_area_size(y_label_width + 40)
        .build_cartesian_2d(first..last, 0..y_max)
        .map_err(drawing_error)?;
    chart
        .configure_mesh()
        .x_labels(7)
        .y_labels(6)
        .x_label_formatter(&|v| format_count(*v as f64))
        .y_label_formatter(&|v| format_count(*v as f64))
        .x_desc("iteration")
        .y_desc(y_desc)
        .label_style(legend_font(TICK))
        .axis_desc_style(legend_font(LABEL))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(drawing_error)?;
    Ok(chart)
}

/// A red vertical line at each monotony, under the curves.
fn draw_monotonies<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &LearningSeries,
    y_max: u64,
) -> Result<(), String> {
    chart
        .draw_series(
            series
                .monotonies
                .iter()
                .map(|&m| PathElement::new([(m, 0), (m, y_max)], MONOTONY.stroke_width(1))),
        )
        .map_err(drawing_error)?;
    Ok(())
}

/// A dashed line and the phase's name at each phase start within the axis, under the curves.
fn draw_phase_starts<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    plot: &Area<DB>,
    options: &LearningPlotOptions,
    first: u64,
    last: u64,
    y_max: u64,
) -> Result<(), String> {
    for (iteration, name) in &options.phase_starts {
        if *iteration > first && *iteration <= last {
            chart
                .draw_series([DashedPathElement::new(
                    [(*iteration, 0), (*iteration, y_max)],
                    6,
                    4,
                    MUTED.stroke_width(2),
                )])
                .map_err(drawing_error)?;
            let label = legend_font(TICK)
                .color(&MUTED)
                .pos(Pos::new(HPos::Left, VPos::Top));
            // On white, so a monotony line next to the phase start cannot cross its name out.
            let width = text_width(plot, name, &label) as i32;
            chart
                .draw_series([EmptyElement::at((*iteration, y_max))
                    + Rectangle::new([(3, 1), (width + 9, TICK as i32 + 6)], WHITE.filled())
                    + Text::new(name.clone(), (6, 4), label)])
                .map_err(drawing_error)?;
        }
    }
    Ok(())
}

/// The accumulated attractive contacts (yellow), then collisions (blue) on top, as staircases.
fn draw_curves<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    series: &LearningSeries,
    first: u64,
    last: u64,
) -> Result<(), String> {
    for (iterations, colour) in [
        (&series.attractive, ATTRACTIVE),
        (&series.collisions, COLLISIONS),
    ] {
        let points = on_pixels(staircase(iterations, first, last), |p| {
            chart.backend_coord(p)
        });
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))
            .map_err(drawing_error)?;
    }
    Ok(())
}

/// The accumulated count as a staircase: it steps up by one at each event's iteration.
fn staircase(iterations: &[u64], first: u64, last: u64) -> Vec<(u64, u64)> {
    let mut points = Vec::with_capacity(2 * iterations.len() + 2);
    points.push((first, 0));
    for (count, &iteration) in iterations.iter().enumerate() {
        points.push((iteration, count as u64));
        points.push((iteration, count as u64 + 1));
    }
    points.push((last, iterations.len() as u64));
    points
}

/// The points of `path` that make a difference on screen: each lands on another pixel than the
/// one before, runs along one row or column keep only their ends, and a riser interrupted by a
/// tread narrower than the line is drawn as one slightly slanted riser. plotters outlines a
/// thick line from its pixel corners, and steps closer than the line is wide would leave a
/// ragged outline.
fn on_pixels(
    path: impl IntoIterator<Item = (u64, u64)>,
    pixel: impl Fn(&(u64, u64)) -> (i32, i32),
) -> Vec<(u64, u64)> {
    /// Treads narrower than this, in pixels, are folded into the risers around them.
    const NARROW: i32 = 3;
    let mut kept: Vec<((u64, u64), (i32, i32))> = Vec::new();
    for point in path {
        let at = pixel(&point);
        match kept.as_slice() {
            [.., (_, last)] if *last == at => continue,
            [.., (_, a), (_, b)] if (a.0 == b.0 && b.0 == at.0) || (a.1 == b.1 && b.1 == at.1) => {
                *kept.last_mut().expect("two points") = (point, at);
                continue;
            }
            [.., (_, a), (_, b), (_, c)]
                if a.0 == b.0 && b.1 == c.1 && c.0 == at.0 && (c.0 - b.0).abs() < NARROW =>
            {
                kept.truncate(kept.len() - 2);
            }
            _ => {}
        }
        kept.push((point, at));
    }
    kept.into_iter().map(|(point, _)| point).collect()
}

/// What the legend shows: a text and a colour, and whether the mark is a vertical line (the
/// monotonies) rather than a curve.
fn legend_entries(series: &LearningSeries) -> [(String, RGBColor, bool); 3] {
    [
        (
            format!("collisions ({})", series.collisions.len()),
            COLLISIONS,
            false,
        ),
        (
            format!("attractive contacts ({})", series.attractive.len()),
            ATTRACTIVE,
            false,
        ),
        (
            format!("monotonies ({})", series.monotonies.len()),
            MONOTONY,
            true,
        ),
    ]
}

/// Space right of the plotting area and the legend, and the height of a legend row, in pixels.
const MARGIN: i32 = 24;
const ROW_HEIGHT: u32 = 22;

/// How many of the legend's entries go on each row, right-aligned: the first row shares the
/// header with the panel's label (`label_width` wide), and an entry that does not fit starts a
/// new row.
fn legend_rows<DB: DrawingBackend>(
    area: &Area<DB>,
    entries: &[(String, RGBColor, bool)],
    size: u32,
    width: u32,
    label_width: u32,
) -> Vec<usize> {
    let mut rows = vec![0];
    let mut start = 0;
    let mut room = width.saturating_sub(label_width + 2 * MARGIN as u32);
    for k in 0..entries.len() {
        let wanted = legend_width(area, &entries[start..=k], size);
        let count = rows.last_mut().expect("a row");
        // An empty first row still holds the label, so it may stay empty.
        let movable = *count > 0 || (start == 0 && label_width > 0);
        if wanted > room && movable {
            rows.push(1);
            start = k;
            room = width.saturating_sub(2 * MARGIN as u32);
        } else {
            *count += 1;
        }
    }
    rows
}

const SWATCH: u32 = 24;
const SWATCH_GAP: u32 = 7;
const ENTRY_GAP: u32 = 22;

fn text_width<DB: DrawingBackend>(area: &Area<DB>, text: &str, style: &TextStyle) -> u32 {
    area.estimate_text_size(text, style).map_or(0, |(w, _)| w)
}

fn legend_width<DB: DrawingBackend>(
    area: &Area<DB>,
    entries: &[(String, RGBColor, bool)],
    size: u32,
) -> u32 {
    let style = (FONT, size).into_font().into();
    entries
        .iter()
        .map(|(text, _, _)| SWATCH + SWATCH_GAP + text_width(area, text, &style))
        .sum::<u32>()
        + ENTRY_GAP * (entries.len() as u32).saturating_sub(1)
}

/// The legend in one row from `left`, centred on `y`.
fn draw_legend<DB: DrawingBackend>(
    area: &Area<DB>,
    entries: &[(String, RGBColor, bool)],
    size: u32,
    left: i32,
    y: i32,
) -> Result<(), String> {
    let style = (FONT, size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let mut x = left;
    for (text, colour, vertical) in entries {
        let mark = if *vertical {
            let middle = x + SWATCH as i32 / 2;
            PathElement::new([(middle, y - 8), (middle, y + 8)], colour.stroke_width(2))
        } else {
            PathElement::new([(x, y), (x + SWATCH as i32, y)], colour.stroke_width(3))
        };
        area.draw(&mark).map_err(drawing_error)?;
        x += (SWATCH + SWATCH_GAP) as i32;
        area.draw_text(text, &style, (x, y))
            .map_err(drawing_error)?;
        x += (text_width(area, text, &style) + ENTRY_GAP) as i32;
    }
    Ok(())
}

/// Round tick values covering `low..=high` with about `target` steps of 1, 2 or 5 × 10^k.
/// The last tick is at or above `high`.
pub fn nice_ticks(low: f64, high: f64, target: usize) -> Vec<f64> {
    let span = (high - low).max(1.0);
    let raw = span / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude)
        .max(1.0);
    let start = (low / step).floor() * step;
    let mut ticks = Vec::new();
    let mut k = 0.0;
    loop {
        let value = start + k * step;
        ticks.push(value);
        if value >= high {
            break;
        }
        k += 1.0;
    }
    ticks
}

/// Tick label: whole numbers, thousands as `k` once they are round (150000 → 150k).
pub fn format_count(value: f64) -> String {
    let v = value.round() as i64;
    if v.abs() >= 10_000 && v % 1000 == 0 {
        format!("{}k", v / 1000)
    } else {
        v.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(iteration: u64, robot: usize, kind: EventKind) -> RunEvent {
        RunEvent {
            iteration,
            robot,
            kind,
            x: 0.0,
            y: 0.0,
        }
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(
            nice_ticks(0.0, 150_000.0, 6),
            vec![0.0, 50_000.0, 100_000.0, 150_000.0]
        );
        assert_eq!(nice_ticks(0.0, 72.0, 5), vec![0.0, 20.0, 40.0, 60.0, 80.0]);
        assert_eq!(nice_ticks(0.0, 1.0, 5), vec![0.0, 1.0]);
        assert_eq!(
            nice_ticks(1.0, 30_000.0, 6),
            vec![0.0, 5000.0, 10000.0, 15000.0, 20000.0, 25000.0, 30000.0]
        );
        assert_eq!(format_count(150_000.0), "150k");
        assert_eq!(format_count(5000.0), "5000");
        assert_eq!(format_count(25_500.0), "25500");
    }

    #[test]
    fn series_split_by_robot_or_combined() {
        use EventKind::*;
        let events = [
            ev(5, 0, Repulsive),
            ev(5, 0, Rear),
            ev(6, 1, Repulsive),
            ev(7, 1, Attractive),
            ev(8, 0, Monotony),
            ev(9, 0, Capture),
            ev(500, 0, Repulsive), // outside the range
        ];
        let mut options = LearningPlotOptions::new("t", 1, 100, 2);
        let panels = learning_series(&events, &options);
        assert_eq!(panels.len(), 2);
        assert_eq!(panels[0].collisions, vec![5]);
        assert_eq!(panels[0].monotonies, vec![8]);
        assert_eq!(panels[1].label, "robot 1");
        assert_eq!(panels[1].attractive, vec![7]);
        options.layout = Layout::Combined;
        let panels = learning_series(&events, &options);
        assert_eq!(panels.len(), 1);
        assert_eq!(panels[0].collisions, vec![5, 5, 6]);
    }

    fn sample_events() -> Vec<RunEvent> {
        use EventKind::*;
        let mut events = Vec::new();
        for i in 0..40u64 {
            events.push(ev(10 + i * i * 5, 0, Repulsive));
            events.push(ev(100 + i * 240, 0, Attractive));
        }
        events.push(ev(4000, 0, Monotony));
        events
    }

    #[test]
    fn renders_a_png_of_the_expected_size_with_the_thesis_colours() {
        let events = sample_events();
        let options = LearningPlotOptions::new("learning", 1, 10_000, 1);
        let png = learning_png(&events, &options).unwrap();
        let pixmap = tiny_skia::Pixmap::decode_png(&png).expect("a valid PNG");
        assert_eq!((pixmap.width(), pixmap.height()), (900, 464));
        let has = |(r, g, b): (u8, u8, u8)| {
            pixmap
                .pixels()
                .iter()
                .any(|p| p.alpha() == 255 && (p.red(), p.green(), p.blue()) == (r, g, b))
        };
        assert!(has(COLLISION_BLUE));
        assert!(has(ATTRACTIVE_YELLOW));
        assert!(has(MONOTONY_RED));

        let mut two = LearningPlotOptions::new("two robots", 1, 10_000, 2);
        two.width = 640;
        let pixmap = tiny_skia::Pixmap::decode_png(&learning_png(&events, &two).unwrap()).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), (640, 44 + 2 * 420));
        // The narrowest picture allowed still draws, with a smaller legend.
        two.width = 300;
        two.panel_height = 150;
        let narrow = learning_png(&events, &two).unwrap();
        let pixmap = tiny_skia::Pixmap::decode_png(&narrow).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), (300, 44 + 2 * 150));
        std::fs::write(
            std::env::temp_dir().join("sinar-lab-learning-narrow.png"),
            narrow,
        )
        .unwrap();

        let dir = crate::test_dir::scratch_dir("plot-file");
        write_learning_png(&dir.join("learning.png"), &events, &options).unwrap();
        assert_eq!(std::fs::read(dir.join("learning.png")).unwrap(), png);
        write_learning_svg(&dir.join("learning.svg"), &events, &options).unwrap();
        let svg = std::fs::read_to_string(dir.join("learning.svg")).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("accumulated events"));
        std::fs::remove_dir_all(dir).unwrap();
        assert!(learning_png(&events, &LearningPlotOptions::new("x", 5, 5, 1)).is_err());
        let mut tiny = options.clone();
        tiny.panel_height = 100;
        assert!(learning_png(&events, &tiny).is_err());
    }

    #[test]
    fn the_same_run_gives_the_same_bytes_and_another_run_others() {
        let events = sample_events();
        let mut options = LearningPlotOptions::new("learning", 1, 10_000, 2);
        options.phase_starts = vec![(5_001, "test".into())];
        let png = learning_png(&events, &options).unwrap();
        assert_eq!(png, learning_png(&events, &options).unwrap());
        let svg = learning_svg(&events, &options).unwrap();
        assert_eq!(svg, learning_svg(&events, &options).unwrap());

        let mut other = events.clone();
        other[0].iteration += 1_000;
        assert_ne!(png, learning_png(&other, &options).unwrap());
        assert_ne!(svg, learning_svg(&other, &options).unwrap());
        let mut retitled = options.clone();
        retitled.title = "learning, again".into();
        assert_ne!(png, learning_png(&events, &retitled).unwrap());
    }

    #[test]
    fn staircases_step_up_at_each_event() {
        assert_eq!(
            staircase(&[3, 3, 7], 0, 10),
            vec![
                (0, 0),
                (3, 0),
                (3, 1),
                (3, 1),
                (3, 2),
                (7, 2),
                (7, 3),
                (10, 3)
            ]
        );
        assert_eq!(staircase(&[], 0, 10), vec![(0, 0), (10, 0)]);
    }

    #[test]
    fn a_staircase_keeps_one_point_per_pixel_and_corner() {
        // Ten iterations and one event to a pixel.
        let pixel = |&(x, y): &(u64, u64)| ((x / 10) as i32, -(y as i32));
        let path = staircase(&[13, 13, 17, 55, 56], 0, 100);
        assert_eq!(
            on_pixels(path, pixel),
            vec![(0, 0), (13, 0), (17, 3), (55, 3), (56, 5), (100, 5)]
        );
        // Risers at pixels 40 and 41 become one, from the foot of the first to the top of the
        // second; the tread between risers at 60 and 65 is wide enough to stay.
        let path = staircase(&[400, 410, 600, 650], 0, 1000);
        assert_eq!(
            on_pixels(path, pixel),
            vec![
                (0, 0),
                (400, 0),
                (410, 2),
                (600, 2),
                (600, 3),
                (650, 3),
                (650, 4),
                (1000, 4)
            ]
        );
    }

    /// A run shaped like the thesis's fig. 4.2: collisions early, then steady captures. Written
    /// to the temp dir so a person can look at it (`sinar-lab-learning-*.png`).
    fn thesis_like_events(robot: usize, phase_offset: u64) -> Vec<RunEvent> {
        use EventKind::*;
        let mut events = Vec::new();
        let mut state = 12345u64 + robot as u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) % 1000
        };
        let mut t = phase_offset + 50;
        while t < phase_offset + 150_000 {
            events.push(ev(t, robot, Repulsive));
            t += 20 + (t - phase_offset) / 40 + next() * (t - phase_offset) / 4000;
        }
        let mut t = phase_offset + 20_000;
        while t < phase_offset + 150_000 {
            events.push(ev(t, robot, Attractive));
            t += 2_000 + next() * 2;
        }
        for m in [3_000, 9_000, 17_000, 60_000] {
            events.push(ev(phase_offset + m, robot, Monotony));
        }
        events.sort_by_key(|e| e.iteration);
        events
    }

    #[test]
    fn example_pictures_for_people() {
        let events = thesis_like_events(0, 0);
        let options =
            LearningPlotOptions::new("Table 4.1 run 3: learning evolution", 1, 150_000, 1);
        let png = learning_png(&events, &options).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "a PNG file");
        std::fs::write(
            std::env::temp_dir().join("sinar-lab-learning-single.png"),
            png,
        )
        .unwrap();
        let svg = learning_svg(&events, &options).unwrap();
        assert!(
            svg.contains("Table 4.1 run 3: learning evolution"),
            "the title"
        );
        std::fs::write(
            std::env::temp_dir().join("sinar-lab-learning-single.svg"),
            svg,
        )
        .unwrap();

        let mut events = thesis_like_events(0, 150_000);
        events.extend(thesis_like_events(1, 150_000));
        events.extend(thesis_like_events(0, 0));
        events.sort_by_key(|e| e.iteration);
        let mut options = LearningPlotOptions::new("Table 6.6 run 0", 1, 300_000, 2);
        options.phase_starts = vec![(150_001, "multi".into())];
        let two = learning_png(&events, &options).unwrap();
        options.layout = Layout::Combined;
        let combined = learning_png(&events, &options).unwrap();
        assert_ne!(two, combined, "the layouts draw different pictures");
        std::fs::write(std::env::temp_dir().join("sinar-lab-learning-two.png"), two).unwrap();
        std::fs::write(
            std::env::temp_dir().join("sinar-lab-learning-combined.png"),
            combined,
        )
        .unwrap();
    }
}
