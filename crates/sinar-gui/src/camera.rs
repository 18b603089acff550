//! How the world view looks at the room: zoomed around the cursor, panned, fitted to the room,
//! or following a robot.
//!
//! The view's transform is the room fitted to the view ([`ViewTransform::fit`]) scaled by the
//! zoom about a world point kept at the view's centre. Origins stay on whole points, so a pan
//! by whole pixels only moves the trail layer's quad; a zoom redraws the layer once per frame
//! of the gesture. Following a robot recentres the view only when the robot leaves the view's
//! middle part: a recentring redraws the layer, a robot moving about the middle does not.

use crate::paint::ViewTransform;
use egui::{PointerButton, Pos2, Rect, Response, pos2};
use sinar_world::Vec2;

/// Points kept free around the room when it is fitted.
pub const MARGIN: f64 = 6.0;
/// The zoom range: from half the fitted size to 40 times it.
pub const ZOOM_MIN: f32 = 0.5;
/// The largest zoom: 40 times the fitted size.
pub const ZOOM_MAX: f32 = 40.0;
/// A wheel notch (50 points of scroll) zooms by this factor.
const WHEEL_ZOOM_PER_POINT: f32 = 0.004;
/// A followed robot is recentred when it leaves this share of the view (about its centre).
const FOLLOW_BOX: f32 = 0.5;

/// Zoom, pan and follow of the world view.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// 1: the whole room fits the view; 2: twice as close.
    pub zoom: f32,
    /// The world point at the view's centre; none: the room's centre.
    pub centre: Option<Vec2>,
    /// Keep the selected robot in view.
    pub follow: bool,
    /// A pan under way: the world point held under the pointer.
    grip: Option<Vec2>,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            zoom: 1.0,
            centre: None,
            follow: false,
            grip: None,
        }
    }
}

impl Camera {
    /// The transform of a room of `room` size shown in `rect`.
    pub fn transform(&self, rect: Rect, room: [f64; 2]) -> ViewTransform {
        let fit = ViewTransform::fit(rect, room, MARGIN);
        if self.zoom == 1.0 && self.centre.is_none() {
            return fit;
        }
        let scale = fit.scale * self.zoom;
        let c = self
            .centre
            .unwrap_or_else(|| Vec2::new(room[0] / 2.0, room[1] / 2.0));
        let mid = rect.center();
        ViewTransform {
            origin: pos2(
                (mid.x - c.x as f32 * scale).round(),
                (mid.y + c.y as f32 * scale).round(),
            ),
            scale,
        }
    }

    /// Whether the view shows the room as fitted (no zoom, no pan).
    pub fn is_fitted(&self) -> bool {
        self.zoom == 1.0 && self.centre.is_none()
    }

    /// Back to the whole room, following nothing.
    pub fn fit(&mut self) {
        *self = Self::default();
    }

    /// Zooms by `factor` keeping the world point under `screen` where it is.
    pub fn zoom_at(&mut self, rect: Rect, room: [f64; 2], screen: Pos2, factor: f32) {
        let held = self.transform(rect, room).to_world(screen);
        self.zoom = (self.zoom * factor).clamp(ZOOM_MIN, ZOOM_MAX);
        let scale = ViewTransform::fit(rect, room, MARGIN).scale * self.zoom;
        let mid = rect.center();
        self.centre = Some(Vec2::new(
            held.x - ((screen.x - mid.x) / scale) as f64,
            held.y + ((screen.y - mid.y) / scale) as f64,
        ));
    }

    /// Moves the view so that world point `held` is under `screen`.
    fn hold_under(&mut self, rect: Rect, room: [f64; 2], held: Vec2, screen: Pos2) {
        let t = self.transform(rect, room);
        let now = t.to_world(screen);
        let c = self
            .centre
            .unwrap_or_else(|| Vec2::new(room[0] / 2.0, room[1] / 2.0));
        self.centre = Some(c + (held - now));
    }

    /// Wheel zoom (about the pointer) and pans: a drag with the middle button, or with the
    /// left one when `left_pans` (the press landed on nothing the tool would grab).
    /// Whether the camera moved.
    pub fn navigate(&mut self, response: &Response, room: [f64; 2], left_pans: bool) -> bool {
        let rect = response.rect;
        let before = self.clone();
        if let Some(at) = response.hover_pos() {
            let (scroll, pinch) = response
                .ctx
                .input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = pinch * (scroll * WHEEL_ZOOM_PER_POINT).exp();
            if factor != 1.0 {
                self.zoom_at(rect, room, at, factor);
            }
        }
        // The right button is left alone: egui does not report its drags to a widget.
        let pans = response.dragged_by(PointerButton::Middle)
            || (left_pans && response.dragged_by(PointerButton::Primary));
        let t = self.transform(rect, room);
        if response.drag_started() && pans {
            let press = response.ctx.input(|i| i.pointer.press_origin());
            self.grip = press.map(|p| t.to_world(p));
        }
        match (self.grip, response.interact_pointer_pos()) {
            (Some(held), Some(at)) if pans => self.hold_under(rect, room, held, at),
            _ => self.grip = None,
        }
        if response.drag_stopped() {
            self.grip = None;
        }
        *self != before
    }

    /// Whether a pan is under way (the tools leave the pointer alone meanwhile).
    pub fn is_panning(&self) -> bool {
        self.grip.is_some()
    }

    /// Following: recentres on `robot` once it leaves the middle of the view.
    pub fn follow_robot(&mut self, rect: Rect, room: [f64; 2], robot: Vec2) {
        if !self.follow {
            return;
        }
        let at = self.transform(rect, room).to_screen(robot);
        let middle = Rect::from_center_size(rect.center(), rect.size() * FOLLOW_BOX);
        if !middle.contains(at) {
            self.centre = Some(robot);
        }
    }

    /// Zooms by `factor` about the view's centre (the keys).
    pub fn zoom_centre(&mut self, rect: Rect, room: [f64; 2], factor: f32) {
        self.zoom_at(rect, room, rect.center(), factor);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect() -> Rect {
        Rect::from_min_size(pos2(100.0, 50.0), egui::vec2(800.0, 500.0))
    }

    #[test]
    fn a_fitted_camera_is_the_fit() {
        let c = Camera::default();
        assert_eq!(
            c.transform(rect(), [200.0, 150.0]),
            ViewTransform::fit(rect(), [200.0, 150.0], MARGIN)
        );
    }

    #[test]
    fn zoom_keeps_the_point_under_the_cursor() {
        let room = [200.0, 150.0];
        let mut c = Camera::default();
        let cursor = pos2(300.0, 200.0);
        for factor in [1.5, 2.0, 0.7, 3.0] {
            let held = c.transform(rect(), room).to_world(cursor);
            c.zoom_at(rect(), room, cursor, factor);
            let now = c.transform(rect(), room).to_world(cursor);
            // Origins are rounded to whole points, before and after.
            let scale = c.transform(rect(), room).scale as f64;
            assert!((now - held).length() * scale < 1.5, "{held:?} {now:?}");
        }
        assert!((c.zoom - 6.3).abs() < 1e-4);
    }

    #[test]
    fn zoom_stays_in_range_and_fit_resets() {
        let room = [200.0, 150.0];
        let mut c = Camera::default();
        c.zoom_at(rect(), room, rect().center(), 1000.0);
        assert_eq!(c.zoom, ZOOM_MAX);
        c.zoom_at(rect(), room, rect().center(), 1e-6);
        assert_eq!(c.zoom, ZOOM_MIN);
        c.follow = true;
        c.fit();
        assert!(c.is_fitted() && !c.follow);
    }

    #[test]
    fn a_followed_robot_is_recentred_only_when_it_leaves_the_middle() {
        let room = [200.0, 150.0];
        let mut c = Camera {
            zoom: 4.0,
            centre: Some(Vec2::new(100.0, 75.0)),
            follow: true,
            grip: None,
        };
        c.follow_robot(rect(), room, Vec2::new(102.0, 76.0));
        assert_eq!(
            c.centre,
            Some(Vec2::new(100.0, 75.0)),
            "still in the middle"
        );
        c.follow_robot(rect(), room, Vec2::new(160.0, 76.0));
        assert_eq!(c.centre, Some(Vec2::new(160.0, 76.0)), "recentred");
    }
}
