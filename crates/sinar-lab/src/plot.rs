//! The learning evolution graphic (thesis fig. 3.9 c/d, ch. 3.7): accumulated collisions
//! (blue) and accumulated attractive contacts (yellow) over iterations, with a red vertical line
//! at each monotony (ch. 4.7, fig. 4.1). A run with several robots gets one panel per robot or
//! one combined panel.

use crate::font::{self, Align};
use crate::metrics::{EventKind, RunEvent};
use tiny_skia::{Color, LineCap, Paint, PathBuilder, Pixmap, Stroke, StrokeDash, Transform};

/// Colours of the thesis's graphic; the yellow is darkened so it reads on white.
pub const COLLISION_BLUE: (u8, u8, u8) = (20, 60, 220);
pub const ATTRACTIVE_YELLOW: (u8, u8, u8) = (215, 165, 0);
pub const MONOTONY_RED: (u8, u8, u8) = (220, 20, 20);

/// Why a plot could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("plot size {width}×{height} is not drawable")]
    Size { width: u32, height: u32 },
    #[error("iteration range {first}..={last} is empty")]
    Range { first: u64, last: u64 },
    #[error("PNG encoding failed: {0}")]
    Encode(String),
}

/// One robot per panel, or every robot summed in one panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    PerRobot,
    Combined,
}

/// What to draw and how big.
#[derive(Clone, Debug, PartialEq)]
pub struct LearningPlotOptions {
    pub title: String,
    /// Iterations shown (the whole run, usually).
    pub first_iteration: u64,
    pub last_iteration: u64,
    /// Robots of the run; robots without events still get a panel in [`Layout::PerRobot`].
    pub robots: usize,
    pub layout: Layout,
    /// Phase starts to mark with a dashed grey line and the phase's name, e.g. the test phase.
    pub phase_starts: Vec<(u64, String)>,
    /// Image width and the height of each panel, in pixels.
    pub width: u32,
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
    pub label: String,
    pub collisions: Vec<u64>,
    pub attractive: Vec<u64>,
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

/// Renders the graphic.
pub fn render_learning(
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<Pixmap, PlotError> {
    if options.last_iteration <= options.first_iteration {
        return Err(PlotError::Range {
            first: options.first_iteration,
            last: options.last_iteration,
        });
    }
    let panels = learning_series(events, options);
    let title_height = 44;
    let height = title_height + options.panel_height * panels.len() as u32;
    let size_error = PlotError::Size {
        width: options.width,
        height,
    };
    if options.width < 300 || options.panel_height < 150 {
        return Err(size_error);
    }
    let mut pixmap = Pixmap::new(options.width, height).ok_or(size_error)?;
    pixmap.fill(Color::WHITE);
    font::draw_text_aligned(
        &mut pixmap,
        &options.title,
        options.width as f32 / 2.0,
        14.0,
        3,
        Color::BLACK,
        Align::Center,
    );
    for (index, series) in panels.iter().enumerate() {
        let top = (title_height + options.panel_height * index as u32) as f32;
        draw_panel(&mut pixmap, series, options, top);
    }
    Ok(pixmap)
}

/// Renders the graphic as PNG bytes.
pub fn learning_png(
    events: &[RunEvent],
    options: &LearningPlotOptions,
) -> Result<Vec<u8>, PlotError> {
    render_learning(events, options)?
        .encode_png()
        .map_err(|e| PlotError::Encode(e.to_string()))
}

/// Error of [`write_learning_png`].
#[derive(Debug, thiserror::Error)]
pub enum WritePlotError {
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("{path}: {source}")]
    Io {
        path: String,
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
    let png = learning_png(events, options)?;
    crate::atomic::write_atomic(path, &png).map_err(|source| WritePlotError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Pixel box of a panel's plotting area.
struct Frame {
    left: f32,
    right: f32,
    top: f32,
    bottom: f32,
    first: u64,
    last: u64,
    y_max: f64,
}

impl Frame {
    fn x(&self, iteration: u64) -> f32 {
        let t = (iteration.saturating_sub(self.first)) as f64 / (self.last - self.first) as f64;
        self.left + (t.min(1.0) as f32) * (self.right - self.left)
    }

    fn y(&self, count: f64) -> f32 {
        self.bottom - (count / self.y_max) as f32 * (self.bottom - self.top)
    }
}

fn draw_panel(
    pixmap: &mut Pixmap,
    series: &LearningSeries,
    options: &LearningPlotOptions,
    top: f32,
) {
    let highest = series.collisions.len().max(series.attractive.len()).max(1) as f64;
    let y_ticks = nice_ticks(0.0, highest, 5);
    let y_max = y_ticks.last().copied().unwrap_or(1.0).max(highest);
    let y_labels: Vec<String> = y_ticks.iter().map(|&v| format_count(v)).collect();
    let label_width = y_labels
        .iter()
        .map(|l| font::text_width(l, 2))
        .max()
        .unwrap_or(0) as f32;
    let header = if series.label.is_empty() { 30.0 } else { 52.0 };
    let frame = Frame {
        left: 30.0 + label_width + 14.0,
        right: options.width as f32 - 24.0,
        top: top + header,
        bottom: top + options.panel_height as f32 - 52.0,
        // The axis starts one before the first iteration, so a run from iteration 1 starts at 0.
        first: options.first_iteration.saturating_sub(1),
        last: options.last_iteration,
        y_max,
    };
    let grey = Color::from_rgba8(120, 120, 120, 255);
    let light = Color::from_rgba8(228, 228, 228, 255);

    // A panel label gets its own row above the legend's, so neither has to shrink.
    if !series.label.is_empty() {
        font::draw_text(pixmap, &series.label, 12.0, top + 6.0, 2, Color::BLACK);
    }

    // Grid and tick labels. Y: counts.
    for (value, label) in y_ticks.iter().zip(&y_labels) {
        let y = frame.y(*value);
        line(pixmap, frame.left, y, frame.right, y, light, 1.0, None);
        line(
            pixmap,
            frame.left - 5.0,
            y,
            frame.left,
            y,
            Color::BLACK,
            1.0,
            None,
        );
        font::draw_text_aligned(
            pixmap,
            label,
            frame.left - 9.0,
            y - 7.0,
            2,
            Color::BLACK,
            Align::Right,
        );
    }
    // X: iterations.
    let x_ticks = nice_ticks(frame.first as f64, frame.last as f64, 6);
    for value in x_ticks
        .iter()
        .filter(|v| **v >= frame.first as f64 && **v <= frame.last as f64)
    {
        let x = frame.x(*value as u64);
        line(pixmap, x, frame.top, x, frame.bottom, light, 1.0, None);
        line(
            pixmap,
            x,
            frame.bottom,
            x,
            frame.bottom + 5.0,
            Color::BLACK,
            1.0,
            None,
        );
        font::draw_text_aligned(
            pixmap,
            &format_count(*value),
            x,
            frame.bottom + 10.0,
            2,
            Color::BLACK,
            Align::Center,
        );
    }
    font::draw_text_aligned(
        pixmap,
        "iterations",
        (frame.left + frame.right) / 2.0,
        frame.bottom + 32.0,
        2,
        grey,
        Align::Center,
    );

    // Phase starts, then monotonies, under the curves.
    for (iteration, name) in &options.phase_starts {
        if *iteration > frame.first && *iteration <= frame.last {
            let x = frame.x(*iteration);
            line(
                pixmap,
                x,
                frame.top,
                x,
                frame.bottom,
                grey,
                1.5,
                Some([6.0, 4.0]),
            );
            font::draw_text(pixmap, name, x + 5.0, frame.top + 4.0, 2, grey);
        }
    }
    let red = rgb(MONOTONY_RED);
    for &iteration in &series.monotonies {
        let x = frame.x(iteration);
        line(pixmap, x, frame.top, x, frame.bottom, red, 1.5, None);
    }

    step_curve(pixmap, &frame, &series.attractive, rgb(ATTRACTIVE_YELLOW));
    step_curve(pixmap, &frame, &series.collisions, rgb(COLLISION_BLUE));

    // Axes on top of everything.
    line(
        pixmap,
        frame.left,
        frame.top,
        frame.left,
        frame.bottom,
        Color::BLACK,
        1.5,
        None,
    );
    line(
        pixmap,
        frame.left,
        frame.bottom,
        frame.right,
        frame.bottom,
        Color::BLACK,
        1.5,
        None,
    );

    draw_legend(pixmap, &frame, series, frame.left, frame.top - 22.0);
}

/// Legend in one row above the plotting area, right-aligned, so it never hides a curve (the
/// collision curve rises steeply in the top-left corner, where legends usually go).
fn draw_legend(pixmap: &mut Pixmap, frame: &Frame, series: &LearningSeries, left: f32, y: f32) {
    let entries = [
        (
            format!("collisions ({})", series.collisions.len()),
            rgb(COLLISION_BLUE),
        ),
        (
            format!("attractive contacts ({})", series.attractive.len()),
            rgb(ATTRACTIVE_YELLOW),
        ),
        (
            format!("monotonies ({})", series.monotonies.len()),
            rgb(MONOTONY_RED),
        ),
    ];
    let (swatch, gap, between) = (22.0, 6.0, 22.0);
    let width_at = |scale: u32| -> f32 {
        entries
            .iter()
            .map(|(t, _)| swatch + gap + font::text_width(t, scale) as f32)
            .sum::<f32>()
            + between * (entries.len() - 1) as f32
    };
    // Shrink the text rather than overflow a narrow image.
    let scale = if width_at(2) <= frame.right - left {
        2
    } else {
        1
    };
    let mut x = frame.right - width_at(scale);
    let text_top = y + (14.0 - font::text_height(scale) as f32) / 2.0;
    for (text, colour) in &entries {
        line(pixmap, x, y + 7.0, x + swatch, y + 7.0, *colour, 3.0, None);
        x += swatch + gap;
        font::draw_text(pixmap, text, x, text_top, scale, Color::BLACK);
        x += font::text_width(text, scale) as f32 + between;
    }
}

/// The accumulated count as a staircase: it steps up by one at each event's iteration.
fn step_curve(pixmap: &mut Pixmap, frame: &Frame, iterations: &[u64], colour: Color) {
    let mut path = PathBuilder::new();
    path.move_to(frame.x(frame.first), frame.y(0.0));
    let mut count = 0.0;
    for &iteration in iterations {
        let x = frame.x(iteration);
        path.line_to(x, frame.y(count));
        count += 1.0;
        path.line_to(x, frame.y(count));
    }
    path.line_to(frame.x(frame.last), frame.y(count));
    if let Some(path) = path.finish() {
        let mut paint = Paint::default();
        paint.set_color(colour);
        paint.anti_alias = true;
        let stroke = Stroke {
            width: 2.5,
            line_join: tiny_skia::LineJoin::Round,
            ..Stroke::default()
        };
        pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }
}

#[allow(clippy::too_many_arguments)] // a line is two points, a colour, a width and a dash
fn line(
    pixmap: &mut Pixmap,
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
    colour: Color,
    width: f32,
    dash: Option<[f32; 2]>,
) {
    let mut path = PathBuilder::new();
    path.move_to(x0, y0);
    path.line_to(x1, y1);
    let Some(path) = path.finish() else { return };
    let mut paint = Paint::default();
    paint.set_color(colour);
    let stroke = Stroke {
        width,
        line_cap: LineCap::Butt,
        dash: dash.and_then(|d| StrokeDash::new(d.to_vec(), 0.0)),
        ..Stroke::default()
    };
    pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
}

fn rgb((r, g, b): (u8, u8, u8)) -> Color {
    Color::from_rgba8(r, g, b, 255)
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

    #[test]
    fn renders_a_png_with_the_thesis_colours() {
        use EventKind::*;
        let mut events = Vec::new();
        for i in 0..40u64 {
            events.push(ev(10 + i * i * 5, 0, Repulsive));
            events.push(ev(100 + i * 240, 0, Attractive));
        }
        events.push(ev(4000, 0, Monotony));
        let options = LearningPlotOptions::new("learning", 1, 10_000, 1);
        let pixmap = render_learning(&events, &options).unwrap();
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
        let png = learning_png(&events, &options).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let dir = crate::atomic::tests::scratch_dir("plot-file");
        write_learning_png(&dir.join("learning.png"), &events, &options).unwrap();
        assert_eq!(std::fs::read(dir.join("learning.png")).unwrap(), png);
        std::fs::remove_dir_all(dir).unwrap();
        assert!(render_learning(&events, &LearningPlotOptions::new("x", 5, 5, 1)).is_err());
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
        std::fs::write(
            std::env::temp_dir().join("sinar-lab-learning-single.png"),
            png,
        )
        .unwrap();

        let mut events = thesis_like_events(0, 150_000);
        events.extend(thesis_like_events(1, 150_000));
        events.extend(thesis_like_events(0, 0));
        events.sort_by_key(|e| e.iteration);
        let mut options = LearningPlotOptions::new("Table 6.6 run 0", 1, 300_000, 2);
        options.phase_starts = vec![(150_001, "multi".into())];
        let png = learning_png(&events, &options).unwrap();
        std::fs::write(std::env::temp_dir().join("sinar-lab-learning-two.png"), png).unwrap();
        options.layout = Layout::Combined;
        let png = learning_png(&events, &options).unwrap();
        std::fs::write(
            std::env::temp_dir().join("sinar-lab-learning-combined.png"),
            png,
        )
        .unwrap();
    }
}
