//! A uniform grid of robot centres, so that a moving robot tests the robots near it for
//! collisions instead of every robot.
//!
//! The grid is rebuilt from the centres at the start of each step's motion phase. During that
//! phase a robot moves at most `max_speed`, so a query that widens its reach by `max_speed`
//! finds every robot whose *current* centre is within the reach, whether it has already moved
//! in this step or not. The candidates come back in increasing index order, and the collision
//! test runs over them exactly as over every robot: robots it leaves out are ones the test's
//! own broad phase would have skipped, so the answer is the same.

use crate::cells::CellLists;
use crate::geometry::{Aabb, Vec2};

/// Fewer robots than this are tested one by one: building the grid would cost more.
pub(crate) const MIN_ROBOTS: usize = 16;

/// Robot indices bucketed by the cell of their centre.
#[derive(Clone, Debug, Default)]
pub(crate) struct RobotCells {
    cells: CellLists,
}

impl RobotCells {
    /// Sorts the `count` centres `centre(i)` into square cells at least `cell` wide over their
    /// bounding box. `cell` must be positive and finite.
    pub fn rebuild(&mut self, count: usize, centre: impl Fn(usize) -> Vec2, cell: f64) {
        let mut bounds = Aabb::EMPTY;
        for i in 0..count {
            bounds = bounds.including(centre(i));
        }
        if count == 0 {
            bounds = Aabb::EMPTY.including(Vec2::ZERO);
        }
        self.cells
            .rebuild(count, |i| (centre(i), centre(i)), bounds, cell);
    }

    /// Fills `out` with the robots (increasing indices) whose centre, at the last rebuild, lay
    /// in a cell that meets the square of half-side `reach` around `p`; that includes every
    /// robot whose centre was within `reach` of `p`.
    pub fn near(&self, p: Vec2, reach: f64, out: &mut Vec<usize>) {
        out.clear();
        let margin = Vec2::new(reach, reach);
        let mut cells = 0;
        self.cells.for_cells_in(p - margin, p + margin, |c| {
            out.extend(self.cells.items_of(c).iter().map(|&i| i as usize));
            cells += 1;
        });
        // Each cell's list is increasing; lists of several cells interleave.
        if cells > 1 {
            out.sort_unstable();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every centre within the reach is found, once, and the list is increasing.
        #[test]
        fn near_finds_every_centre_within_reach(
            centres in prop::collection::vec((-50.0..250.0f64, -50.0..200.0f64), 1..120),
            cell in 0.5..60.0f64,
            p in (-80.0..280.0f64, -80.0..230.0f64),
            reach in 0.0..80.0f64,
        ) {
            let centres: Vec<Vec2> = centres.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
            let p = Vec2::new(p.0, p.1);
            let mut cells = RobotCells::default();
            cells.rebuild(centres.len(), |i| centres[i], cell);
            let mut out = Vec::new();
            cells.near(p, reach, &mut out);
            prop_assert!(out.windows(2).all(|w| w[0] < w[1]), "{out:?}");
            for (i, c) in centres.iter().enumerate() {
                let within = (c.x - p.x).abs() <= reach && (c.y - p.y).abs() <= reach;
                if within {
                    prop_assert!(out.binary_search(&i).is_ok(), "robot {i} at {c:?} missed");
                }
            }
        }
    }

    #[test]
    fn one_robot_and_far_queries() {
        let mut cells = RobotCells::default();
        cells.rebuild(1, |_| Vec2::new(3.0, 4.0), 10.0);
        let mut out = Vec::new();
        cells.near(Vec2::new(3.0, 4.0), 0.0, &mut out);
        assert_eq!(out, [0]);
        // A query far from every centre clamps to the edge cells; the caller's own test
        // rejects what it returns there.
        cells.near(Vec2::new(1e300, -1e300), 1.0, &mut out);
        assert_eq!(out, [0]);
    }
}
