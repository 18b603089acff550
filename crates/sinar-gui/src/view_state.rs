//! What the window shows and how: the robot looked at, the right panel's tab, the rays and the
//! redraw rate shown or not, and the world view's transform, trail layer and drag in a run.

use crate::layer::TrailLayer;
use crate::live_drag::LiveDrag;
use crate::view::ViewTransform;

/// Which tab of the right panel is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RightTab {
    Controller,
    Neural,
}

/// The view's state: nothing here changes the world or the document.
pub struct ViewState {
    /// The robot whose controller, plots and rays are shown.
    pub selected_robot: usize,
    pub right_tab: RightTab,
    /// Draw the selected robot's rays.
    pub show_rays: bool,
    /// Show the redraw rate in the status bar (snapshot tests turn it off: it varies).
    pub show_frame_rate: bool,
    /// The world view's transform in the last frame (tests use it to aim the mouse).
    pub transform: ViewTransform,
    /// The trajectories and contact marks, cached as a raster layer.
    pub layer: TrailLayer,
    /// An object or robot of the running world being dragged.
    pub live_drag: Option<LiveDrag>,
}

impl Default for ViewState {
    fn default() -> Self {
        Self {
            selected_robot: 0,
            right_tab: RightTab::Controller,
            show_rays: false,
            show_frame_rate: true,
            transform: ViewTransform::default(),
            layer: TrailLayer::default(),
            live_drag: None,
        }
    }
}
