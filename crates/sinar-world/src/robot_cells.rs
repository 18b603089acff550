//! A uniform grid of robot centres, so that a moving robot tests the robots near it for
//! collisions instead of every robot.
//!
//! The grid is rebuilt from the centres at the start of each step's motion phase. During that
//! phase a robot moves at most `max_speed`, so a query that widens its reach by `max_speed`
//! finds every robot whose *current* centre is within the reach, whether it has already moved
//! in this step or not. The candidates come back in increasing index order, and the collision
//! test runs over them exactly as over every robot: robots it leaves out are ones the test's
//! own broad phase would have skipped, so the answer is the same.

use crate::geometry::Vec2;

/// Fewer robots than this are tested one by one: building the grid would cost more.
pub(crate) const MIN_ROBOTS: usize = 16;

/// At most this many cells along each side.
const MAX_CELLS_PER_SIDE: usize = 256;

/// Robot indices bucketed by uniform square cells, in compressed-row form.
#[derive(Clone, Debug, Default)]
pub(crate) struct RobotCells {
    origin: Vec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Where each cell's list starts in `items`; one more entry than cells.
    cell_start: Vec<u32>,
    /// Robot indices, increasing within each cell.
    items: Vec<u32>,
    /// Each robot's cell, and where the next robot of each cell goes (scratch of the rebuild,
    /// kept so that a step allocates nothing).
    cell_of: Vec<u32>,
    fill: Vec<u32>,
}

impl RobotCells {
    /// Sorts `centres` into square cells at least `cell` wide. `cell` must be positive and
    /// finite; the cells grow when more than [`MAX_CELLS_PER_SIDE`] would be needed.
    pub fn rebuild(&mut self, centres: &[Vec2], cell: f64) {
        let (mut min, mut max) = (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN));
        for c in centres {
            min = Vec2::new(min.x.min(c.x), min.y.min(c.y));
            max = Vec2::new(max.x.max(c.x), max.y.max(c.y));
        }
        let extent = (max.x - min.x).max(max.y - min.y).max(0.0);
        self.cell = cell.max(extent / MAX_CELLS_PER_SIDE as f64);
        self.origin = min;
        let side = |span: f64| ((span / self.cell) as usize + 1).min(MAX_CELLS_PER_SIDE);
        (self.nx, self.ny) = (side(max.x - min.x), side(max.y - min.y));
        let cells = self.nx * self.ny;
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        for &c in centres {
            let (cx, cy) = self.cell_coordinates(c);
            let k = cy * self.nx + cx;
            self.cell_of.push(k as u32);
            self.cell_start[k + 1] += 1;
        }
        for k in 0..cells {
            self.cell_start[k + 1] += self.cell_start[k];
        }
        // A counting sort that keeps the index order within each cell.
        self.items.clear();
        self.items.resize(centres.len(), 0);
        self.fill.clone_from(&self.cell_start);
        for (i, &k) in self.cell_of.iter().enumerate() {
            self.items[self.fill[k as usize] as usize] = i as u32;
            self.fill[k as usize] += 1;
        }
    }

    /// The cell holding `p`, clamped to the grid.
    fn cell_coordinates(&self, p: Vec2) -> (usize, usize) {
        let coordinate = |v: f64, from: f64, n: usize| {
            // Negative values and NaN become 0; the cast saturates large ones.
            (((v - from) / self.cell).max(0.0) as usize).min(n - 1)
        };
        (
            coordinate(p.x, self.origin.x, self.nx),
            coordinate(p.y, self.origin.y, self.ny),
        )
    }

    /// Fills `out` with the robots (increasing indices) whose centre, at the last rebuild, lay
    /// in a cell that meets the square of half-side `reach` around `p`; that includes every
    /// robot whose centre was within `reach` of `p`.
    pub fn near(&self, p: Vec2, reach: f64, out: &mut Vec<usize>) {
        out.clear();
        if self.cell_start.is_empty() {
            return;
        }
        let (x0, y0) = self.cell_coordinates(p - Vec2::new(reach, reach));
        let (x1, y1) = self.cell_coordinates(p + Vec2::new(reach, reach));
        for cy in y0..=y1 {
            let row = cy * self.nx;
            let (from, to) = (self.cell_start[row + x0], self.cell_start[row + x1 + 1]);
            out.extend(
                self.items[from as usize..to as usize]
                    .iter()
                    .map(|&i| i as usize),
            );
        }
        // Each cell's list is increasing; lists of several cells interleave.
        if x1 > x0 || y1 > y0 {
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
            cells.rebuild(&centres, cell);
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
        cells.rebuild(&[Vec2::new(3.0, 4.0)], 10.0);
        let mut out = Vec::new();
        cells.near(Vec2::new(3.0, 4.0), 0.0, &mut out);
        assert_eq!(out, [0]);
        // A query far from every centre clamps to the edge cells; the caller's own test
        // rejects what it returns there.
        cells.near(Vec2::new(1e300, -1e300), 1.0, &mut out);
        assert_eq!(out, [0]);
    }
}
