//! Which rays of a fan can meet a disc (a robot, a disc body): its arc of pseudo-angles.

use super::pseudo_angle::pseudo_angle;
use crate::geometry::Vec2;

/// What [`RayFan::disc_ranges`] decides a disc's rays from, computed without a branch (so that a
/// loop of these, [`RayFan::robot_arcs`], runs on vector registers).
pub(super) struct DiscArc {
    /// The origin is inside or near the disc (within 1.5 radii of its centre): every ray.
    pub(super) near: bool,
    /// [`disc_pseudo_angles`], meaningful when not `near`.
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl DiscArc {
    /// The arc of a disc of `radius` at robot-frame offset `pr`, `d_sq` its squared distance
    /// (computed in the world frame, as the exact tests do).
    #[inline(always)]
    pub(super) fn new(pr: Vec2, d_sq: f64, radius: f64) -> DiscArc {
        let (lo, hi) = disc_pseudo_angles(pr, d_sq, radius);
        DiscArc {
            near: d_sq <= 2.25 * radius * radius,
            lo,
            hi,
        }
    }

    /// Whether the bounds pass ±2, where the pseudo-angle wraps (the disc across straight
    /// behind): then the tangent segment gives the rays.
    #[inline(always)]
    pub(super) fn wraps(&self) -> bool {
        !((self.lo > -2.0) & (self.hi < 2.0))
    }
}

/// The tangent segment of a disc at robot-frame offset `pr` (squared length `d_sq`) from the
/// origin: the segment through the centre, perpendicular to `pr`, that subtends the same angle
/// as the disc, widened a little for rounding.
#[inline]
pub(super) fn tangent_segment(pr: Vec2, d_sq: f64, radius: f64) -> (Vec2, Vec2) {
    let d = d_sq.sqrt();
    // D·tan(asin(r/D)), widened a little for rounding.
    let half = radius * d / (d_sq - radius * radius).sqrt() * (1.0 + 1e-6) + 1e-9;
    let normal = Vec2::new(-pr.y, pr.x) * (half / d);
    (pr - normal, pr + normal)
}

/// The pseudo-angles `(lo, hi)` between which lie the directions of every ray that meets a disc
/// of `radius` at robot-frame offset `pr` (squared length `d_sq`, more than (1.5 r)²); `lo` may
/// be below −2 or `hi` above 2 when the disc straddles straight behind.
///
/// The disc subtends the directions within α = asin(r/D) of its centre's. The pseudo-angle
/// changes with the angle θ at the rate 1/(1 + |sin 2θ|) ≤ 1, and |sin 2θ| falls by at most 2α
/// within the disc's directions, so over them the pseudo-angle lies within
/// α / (1 + max(0, |sin 2θ_c| − 2α)) of the centre's; tan α = r/√(D² − r²) bounds α. The
/// half-width is widened as the tangent segment ([`tangent_segment`]) is, against rounding.
#[inline(always)]
pub(super) fn disc_pseudo_angles(pr: Vec2, d_sq: f64, radius: f64) -> (f64, f64) {
    let tan = radius / (d_sq - radius * radius).sqrt();
    let sin_2 = 2.0 * (pr.x * pr.y).abs() / d_sq;
    let half = tan / (1.0 + (sin_2 - 2.0 * tan).max(0.0)) * (1.0 + 1e-6) + 1e-9;
    let centre = pseudo_angle(pr);
    (centre - half, centre + half)
}
