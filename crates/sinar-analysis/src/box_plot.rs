//! A sweep's picture per table: box plots of two metrics by condition, side by side, with the
//! thesis's mean as a red line.
//!
//! Boxes span the quartiles (linear interpolation, as in `sweep.md`), the black bar is the
//! median, whiskers reach the most extreme run within 1.5 IQR of the box (Tukey), and runs
//! beyond them are drawn as circles.

use crate::chart::{Area, FONT, GRID, drawing_error, render_png, render_svg};
use crate::stats::quantile;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The picture's file name for a script, in the sweep's directory.
pub fn file_name(script: &str) -> String {
    format!("{script}.png")
}

/// One panel: a metric's runs per condition.
#[derive(Clone, Debug)]
pub struct Panel {
    /// The metric's name, the panel's title.
    pub metric: String,
    /// The thesis's mean, drawn as a red line.
    pub thesis: Option<f64>,
    /// The boxes' colour.
    pub colour: RGBColor,
    /// (label, values), drawn top to bottom.
    pub boxes: Vec<(String, Vec<f64>)>,
}

/// Blue for collisions and yellow for attractive contacts, as in `learning.png`.
pub use crate::chart::{ATTRACTIVE, COLLISIONS};

const WIDTH: u32 = 1400;
const ROW: u32 = 30;

/// The PNG of `panels` side by side under `title`.
pub fn box_plots_png(title: &str, panels: &[Panel]) -> Result<Vec<u8>, String> {
    render_png(WIDTH, height(panels), |root| {
        draw_box_plots(root, title, panels)
    })
}

/// The same picture as [`box_plots_png`], as SVG.
pub fn box_plots_svg(title: &str, panels: &[Panel]) -> Result<String, String> {
    render_svg(WIDTH, height(panels), |root| {
        draw_box_plots(root, title, panels)
    })
}

fn height(panels: &[Panel]) -> u32 {
    let rows = panels.iter().map(|p| p.boxes.len()).max().unwrap_or(0) as u32;
    (110 + ROW * rows).max(220)
}

fn draw_box_plots<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    panels: &[Panel],
) -> Result<(), String> {
    let body = root
        .titled(title, (FONT, 22).into_font().color(&BLACK))
        .map_err(drawing_error)?;
    let columns = body.split_evenly((1, panels.len().max(1)));
    for (panel, area) in panels.iter().zip(&columns) {
        draw_panel(root, area, panel)?;
    }
    Ok(())
}

/// The five numbers a box shows, and the runs beyond its whiskers.
struct BoxStats {
    q1: f64,
    median: f64,
    q3: f64,
    low: f64,
    high: f64,
    outliers: Vec<f64>,
}

impl BoxStats {
    fn of(values: &[f64]) -> Option<BoxStats> {
        let q1 = quantile(values, 0.25)?;
        let q3 = quantile(values, 0.75)?;
        let fence = 1.5 * (q3 - q1);
        let inside = |v: &&f64| **v >= q1 - fence && **v <= q3 + fence;
        let within: Vec<f64> = values.iter().filter(inside).copied().collect();
        Some(BoxStats {
            q1,
            median: quantile(values, 0.5)?,
            q3,
            low: within.iter().copied().fold(q1, f64::min),
            high: within.iter().copied().fold(q3, f64::max),
            outliers: values.iter().filter(|v| !inside(v)).copied().collect(),
        })
    }
}

/// The panel's chart: the metric's values across, one row per condition.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The conditions' labels' font.
fn label_font() -> TextStyle<'static> {
    (FONT, 13).into_font().color(&BLACK)
}

/// One panel: its axes, then per condition its label and box, then the thesis's mean over them.
fn draw_panel<DB: DrawingBackend>(
    root: &Area<DB>,
    area: &Area<DB>,
    panel: &Panel,
) -> Result<(), String> {
    let n = panel.boxes.len().max(1);
    let mut chart = draw_axes(area, panel, n)?;
    // Conditions top to bottom: the first at the top.
    let row = |k: usize| (n - 1 - k) as f64;
    for (k, (label, values)) in panel.boxes.iter().enumerate() {
        draw_label(root, &chart, label, row(k))?;
        if let Some(b) = BoxStats::of(values) {
            draw_box(&mut chart, &b, row(k), panel.colour)?;
        }
    }
    if let Some(mean) = panel.thesis {
        draw_thesis_mean(&mut chart, mean, n)?;
    }
    Ok(())
}

/// The label column's width: the widest label, at least 40 pixels and at most half the panel.
fn label_width<DB: DrawingBackend>(area: &Area<DB>, panel: &Panel) -> u32 {
    panel
        .boxes
        .iter()
        .map(|(label, _)| {
            area.estimate_text_size(label, &label_font())
                .map_or(0, |s| s.0)
        })
        .max()
        .unwrap_or(0)
        .clamp(40, area.dim_in_pixel().0 / 2)
}

/// The caption, the value axis from 0 past the largest run and the thesis's mean, and its grid,
/// over `n` rows; the rows' own labels are drawn beside them, not by the axis.
fn draw_axes<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    panel: &Panel,
    n: usize,
) -> Result<Chart<'a, DB>, String> {
    let largest = panel
        .boxes
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .chain(panel.thesis)
        .fold(0.0f64, f64::max);
    let caption = format!(
        "{}{}",
        panel.metric,
        if panel.thesis.is_some() {
            " (red: the thesis's mean)"
        } else {
            ""
        }
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 17).into_font().color(&BLACK))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(label_width(area, panel) + 14)
        .build_cartesian_2d(0f64..(largest * 1.08).max(1.0), -0.5f64..(n as f64 - 0.5))
        .map_err(drawing_error)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_label_formatter(&|_| String::new())
        .x_labels(8)
        .x_label_formatter(&|v| {
            if v.fract() == 0.0 {
                format!("{v:.0}")
            } else {
                format!("{v}")
            }
        })
        .x_label_style((FONT, 13).into_font().color(&BLACK))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(drawing_error)?;
    Ok(chart)
}

/// A condition's label, right-aligned left of the axis at row `y`: drawn on the whole picture,
/// since it lies outside the plotting area.
fn draw_label<DB: DrawingBackend>(
    root: &Area<DB>,
    chart: &Chart<'_, DB>,
    label: &str,
    y: f64,
) -> Result<(), String> {
    let (x, y) = chart.backend_coord(&(0.0, y));
    root.draw_text(
        label,
        &label_font().pos(Pos::new(HPos::Right, VPos::Center)),
        (x - 8, y),
    )
    .map_err(drawing_error)
}

/// One condition's box at row `y`: the quartiles' box, the whiskers, the median bar and the
/// runs beyond the whiskers.
fn draw_box<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    b: &BoxStats,
    y: f64,
    colour: RGBColor,
) -> Result<(), String> {
    let stroke = colour.stroke_width(1);
    chart
        .draw_series([
            Rectangle::new([(b.q1, y - 0.3), (b.q3, y + 0.3)], colour.mix(0.3).filled()),
            Rectangle::new([(b.q1, y - 0.3), (b.q3, y + 0.3)], stroke),
        ])
        .map_err(drawing_error)?;
    chart
        .draw_series([
            PathElement::new(vec![(b.low, y), (b.q1, y)], stroke),
            PathElement::new(vec![(b.q3, y), (b.high, y)], stroke),
            PathElement::new(vec![(b.low, y - 0.15), (b.low, y + 0.15)], stroke),
            PathElement::new(vec![(b.high, y - 0.15), (b.high, y + 0.15)], stroke),
            PathElement::new(
                vec![(b.median, y - 0.3), (b.median, y + 0.3)],
                BLACK.stroke_width(3),
            ),
        ])
        .map_err(drawing_error)?;
    chart
        .draw_series(b.outliers.iter().map(|&v| Circle::new((v, y), 3, stroke)))
        .map_err(drawing_error)?;
    Ok(())
}

/// The thesis's mean: a red line across all `n` rows.
fn draw_thesis_mean<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    mean: f64,
    n: usize,
) -> Result<(), String> {
    chart
        .draw_series([PathElement::new(
            vec![(mean, -0.5), (mean, n as f64 - 0.5)],
            RED.stroke_width(2),
        )])
        .map_err(drawing_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_statistics_follow_tukey() {
        let b = BoxStats::of(&[1.0, 2.0, 3.0, 4.0, 5.0, 100.0]).unwrap();
        // Quartiles 2.25 and 4.75: fences −1.5 and 8.5, so 100 is an outlier.
        assert_eq!((b.q1, b.median, b.q3), (2.25, 3.5, 4.75));
        assert_eq!((b.low, b.high), (1.0, 5.0));
        assert_eq!(b.outliers, vec![100.0]);
        assert!(BoxStats::of(&[]).is_none());
    }

    #[test]
    fn the_same_data_gives_the_same_bytes() {
        let panel = |colour| Panel {
            metric: "collisions".into(),
            thesis: Some(72.16),
            colour,
            boxes: vec![
                (
                    "printed (baseline)".into(),
                    vec![150.0, 160.0, 170.0, 400.0],
                ),
                (
                    "beta=1.1,inputs=contact_column".into(),
                    vec![40.0, 48.0, 60.0],
                ),
                ("not run yet".into(), vec![]),
            ],
        };
        let panels = [panel(COLLISIONS), panel(ATTRACTIVE)];
        let a = box_plots_png("table-4.1 (Table 4.1)", &panels).unwrap();
        let b = box_plots_png("table-4.1 (Table 4.1)", &panels).unwrap();
        assert_eq!(a, b);
        let mut other = panels.clone();
        other[0].boxes[0].1[0] = 10.0;
        assert_ne!(a, box_plots_png("table-4.1 (Table 4.1)", &other).unwrap());
        let svg = box_plots_svg("table-4.1 (Table 4.1)", &panels).unwrap();
        assert_eq!(
            svg,
            box_plots_svg("table-4.1 (Table 4.1)", &panels).unwrap()
        );
        assert!(svg.contains("beta=1.1,inputs=contact_column"));
    }
}
