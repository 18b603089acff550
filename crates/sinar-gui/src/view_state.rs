//! What the window shows and how: the robot looked at, the right panel's tab, the rays and the
//! redraw rate shown or not, the world view's camera, transform, trails and trail layer, the
//! panels shown, and a drag in a run.

use crate::camera::Camera;
use crate::layer::TrailLayer;
use crate::live_drag::LiveDrag;
use crate::paint::ViewTransform;

/// Which tab of the right panel is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RightTab {
    /// The selected robot's controller: parameters, counters, state files.
    Controller,
    /// The selected robot's neural views.
    Neural,
}

/// The view's state: nothing here changes the world or the document.
pub struct ViewState {
    /// The robot whose controller, plots and rays are shown.
    pub selected_robot: usize,
    /// Which tab of the right panel is shown.
    pub right_tab: RightTab,
    /// Draw the selected robot's rays.
    pub show_rays: bool,
    /// Show the redraw rate in the status bar (snapshot tests turn it off: it varies).
    pub show_frame_rate: bool,
    /// The world view's transform in the last frame (tests use it to aim the mouse).
    pub transform: ViewTransform,
    /// The world view's area in the last frame.
    pub world_rect: egui::Rect,
    /// The trajectories and contact marks, cached as a raster layer.
    pub layer: TrailLayer,
    /// An object or robot of the running world being dragged.
    pub live_drag: Option<LiveDrag>,
    /// Zoom, pan and follow of the world view.
    pub camera: Camera,
    /// How trajectories and marks are shown.
    pub trails: Trails,
    /// Which of the side and bottom panels are shown.
    pub panels: Panels,
    /// The room's size in the last frame (another size fits the view to it again).
    pub room: Option<[f64; 2]>,
}

/// How the trajectories and contact marks are shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Trails {
    /// Whether they are drawn.
    pub shown: bool,
    /// How much of them is kept.
    pub length: TrailLength,
}

impl Default for Trails {
    fn default() -> Self {
        Self {
            shown: true,
            length: TrailLength::Automatic,
        }
    }
}

/// How much of the trajectories and marks is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrailLength {
    /// The whole run (as the thesis's figures draw it) while it is short; the last
    /// [`AUTOMATIC_KEEP`] iterations once it passes [`AUTOMATIC_FROM`], before the trails
    /// cover the floor.
    Automatic,
    /// The whole run, however long.
    WholeRun,
    /// The last this many iterations.
    Last(u64),
}

/// Where [`TrailLength::Automatic`] stops keeping the whole run, and what it keeps then.
pub const AUTOMATIC_FROM: u64 = 100_000;
/// The iterations [`TrailLength::Automatic`] keeps past [`AUTOMATIC_FROM`].
pub const AUTOMATIC_KEEP: u64 = 20_000;

impl TrailLength {
    /// The iterations kept at iteration `now` (none: all of them).
    pub fn at(self, now: u64) -> Option<u64> {
        match self {
            TrailLength::Automatic => (now > AUTOMATIC_FROM).then_some(AUTOMATIC_KEEP),
            TrailLength::WholeRun => None,
            TrailLength::Last(n) => Some(n),
        }
    }
}

/// The trail lengths offered.
pub const TRAIL_LENGTHS: [TrailLength; 6] = [
    TrailLength::Automatic,
    TrailLength::WholeRun,
    TrailLength::Last(5_000),
    TrailLength::Last(20_000),
    TrailLength::Last(100_000),
    TrailLength::Last(500_000),
];

/// Whether the left, right and bottom panels are shown: none follows the window's size, `Some`
/// is the user's choice (the View menu).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Panels {
    /// The left panel (tools, objects, robots).
    pub left: Option<bool>,
    /// The right panel (controller, neural views).
    pub right: Option<bool>,
    /// The plots below the world view.
    pub plots: Option<bool>,
}

/// The smallest world view (points) the panels leave: in a smaller window they collapse, the
/// controller panel first, then the left panel; the plots below it.
pub const MIN_WORLD_VIEW: [f32; 2] = [400.0, 240.0];
/// The panels' default sizes, and the two bars' height, in points.
pub const LEFT_WIDTH: f32 = 250.0;
/// The right panel's default width.
pub const RIGHT_WIDTH: f32 = 330.0;
/// The height of the two bars (the toolbar and the simulation bar).
pub const BARS_HEIGHT: f32 = 80.0;

impl Panels {
    /// Which panels to show in a window of `size` with plots `plots_height` high: (left,
    /// right, plots).
    pub fn shown(&self, size: egui::Vec2, plots_height: f32) -> (bool, bool, bool) {
        let [min_w, min_h] = MIN_WORLD_VIEW;
        let right = self
            .right
            .unwrap_or(size.x - LEFT_WIDTH - RIGHT_WIDTH >= min_w);
        let left_room = size.x - if right { RIGHT_WIDTH } else { 0.0 };
        let left = self.left.unwrap_or(left_room - LEFT_WIDTH >= min_w);
        let plots = self
            .plots
            .unwrap_or(size.y - BARS_HEIGHT - plots_height >= min_h);
        (left, right, plots)
    }
}

impl Default for ViewState {
    fn default() -> Self {
        Self {
            selected_robot: 0,
            right_tab: RightTab::Controller,
            show_rays: false,
            show_frame_rate: true,
            transform: ViewTransform::default(),
            world_rect: egui::Rect::NOTHING,
            layer: TrailLayer::default(),
            live_drag: None,
            camera: Camera::default(),
            trails: Trails::default(),
            panels: Panels::default(),
            room: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_automatic_length_keeps_the_whole_run_until_it_grows_long() {
        let auto = TrailLength::Automatic;
        assert_eq!(auto.at(0), None);
        assert_eq!(auto.at(AUTOMATIC_FROM), None);
        assert_eq!(auto.at(AUTOMATIC_FROM + 1), Some(AUTOMATIC_KEEP));
        assert_eq!(TrailLength::WholeRun.at(10_000_000), None);
        assert_eq!(TrailLength::Last(5_000).at(1), Some(5_000));
    }
}
