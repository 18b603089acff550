//! The fan's coordinate for directions: a monotone stand-in for the angle, without
//! trigonometry.

use crate::geometry::Vec2;

/// A monotone stand-in for the angle of `p` (robot frame, +x ahead) in (−180°, 180°], without
/// trigonometry: (−2, 2], 0 ahead, ±1 abeam, 2 straight behind (the "diamond angle").
#[inline]
pub(super) fn pseudo_angle(p: Vec2) -> f64 {
    let q = p.y / (p.x.abs() + p.y.abs());
    // Selects, not jumps: which quadrant an edge's ends lie in is data.
    let behind = if p.y >= 0.0 { 2.0 - q } else { -2.0 - q };
    if p.x >= 0.0 { q } else { behind }
}
