//! The static edges near one robot, gathered from the grid and kept while it moves little.

use crate::geometry::Vec2;

/// The static edges near one robot: gathered from the grid's cells when the robot has moved more
/// than a margin from where they were last gathered (or the grid changed), and reused until
/// then. They are the edges within the rays' reach plus the margin of that place, so they hold
/// every edge within reach of any point within the margin of it; in index order.
#[derive(Clone, Debug, Default)]
pub(crate) struct NearEdges {
    pub(super) centre: Vec2,
    /// The [`EdgeGrid::generation`](super::grid::EdgeGrid::generation) they come from; 0 before
    /// the first gathering.
    pub(super) generation: u64,
    pub(super) edges: Vec<u32>,
}

/// How far (a share of the rays' reach) a robot may move before its [`NearEdges`] are gathered
/// again: a robot moving at full speed gathers every few iterations instead of at every one.
pub(super) const NEAR_EDGES_MARGIN: f64 = 0.1;

/// Whether the segment from `a` to `a + e` passes within `reach` of the origin.
#[inline]
pub(super) fn within(a: Vec2, e: Vec2, reach: f64) -> bool {
    // The point of the edge nearest the origin.
    let len_sq = e.length_sq();
    let s = if len_sq > 0.0 {
        (-a.dot(e) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + e * s).length_sq() <= reach * reach
}
