//! Uniform square cells over a box, each listing the items (edges, robots) whose bounding box
//! covers it, in compressed-row form: the one bucketing mechanism behind the edge grid
//! (`ray::grid`) and the grid of robot centres (`robot_cells.rs`).

use crate::geometry::{Aabb, Vec2};

/// At most this many cells along each side: cells grow for a larger box.
const MAX_CELLS_PER_SIDE: f64 = 256.0;

/// Item indices bucketed by uniform cells. Within a cell the indices increase.
#[derive(Clone, Debug, Default)]
pub(crate) struct CellLists {
    pub origin: Vec2,
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
    /// Where each cell's list starts in `items`; one more entry than cells.
    cell_start: Vec<u32>,
    items: Vec<u32>,
    /// Where the next item of each cell goes (scratch of the rebuild, kept so that a rebuild
    /// of a grid already sized allocates nothing).
    fill: Vec<u32>,
}

impl CellLists {
    /// Cells of about `cell_size` units over `bounds` listing `count` items, item i in every
    /// cell its box `item_box(i)` = (lo, hi) covers.
    pub fn build(
        count: usize,
        item_box: impl Fn(usize) -> (Vec2, Vec2),
        bounds: Aabb,
        cell_size: f64,
    ) -> CellLists {
        let mut lists = CellLists::default();
        lists.rebuild(count, item_box, bounds, cell_size);
        lists
    }

    /// [`CellLists::build`] into the buffers already held.
    pub fn rebuild(
        &mut self,
        count: usize,
        item_box: impl Fn(usize) -> (Vec2, Vec2),
        bounds: Aabb,
        cell_size: f64,
    ) {
        let span = bounds.max - bounds.min;
        self.cell = cell_size
            .max(span.x.max(span.y) / MAX_CELLS_PER_SIDE)
            .max(1e-6);
        self.origin = bounds.min;
        let side = |span: f64| ((span / self.cell).floor() as usize + 1).max(1);
        (self.nx, self.ny) = (side(span.x), side(span.y));
        let cells = self.nx * self.ny;
        // A counting sort, items in index order: count each cell's items (one place to the
        // right), sum the counts into starts, then fill.
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        for i in 0..count {
            let (lo, hi) = item_box(i);
            let (from, to) = (self.coordinates(lo), self.coordinates(hi));
            let starts = &mut self.cell_start;
            for_cells_in(from, to, self.nx, |c| starts[c + 1] += 1);
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.items.clear();
        self.items.resize(self.cell_start[cells] as usize, 0);
        self.fill.clone_from(&self.cell_start);
        for i in 0..count {
            let (lo, hi) = item_box(i);
            let (from, to) = (self.coordinates(lo), self.coordinates(hi));
            let (items, fill) = (&mut self.items, &mut self.fill);
            for_cells_in(from, to, self.nx, |c| {
                items[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
    }

    /// The cell holding `p`, clamped to the grid.
    pub fn coordinates(&self, p: Vec2) -> (usize, usize) {
        // `floor(v).max(0) as usize` without the floor call: for v ≥ 0 truncation is the floor,
        // and every v < 0 (and NaN) clamps to 0 either way.
        let cx = (p.x - self.origin.x) / self.cell;
        let cy = (p.y - self.origin.y) / self.cell;
        (
            (cx.max(0.0) as usize).min(self.nx - 1),
            (cy.max(0.0) as usize).min(self.ny - 1),
        )
    }

    /// Calls `f` with every cell the box from `lo` to `hi` covers (conservative, never misses).
    pub fn for_cells_in(&self, lo: Vec2, hi: Vec2, f: impl FnMut(usize)) {
        if self.nx == 0 {
            // Never built: no cells.
            return;
        }
        for_cells_in(self.coordinates(lo), self.coordinates(hi), self.nx, f);
    }

    /// The items of cell `c`, increasing.
    pub fn items_of(&self, c: usize) -> &[u32] {
        &self.items[self.cell_start[c] as usize..self.cell_start[c + 1] as usize]
    }
}

fn for_cells_in(
    (x0, y0): (usize, usize),
    (x1, y1): (usize, usize),
    nx: usize,
    mut f: impl FnMut(usize),
) {
    for cy in y0..=y1 {
        for cx in x0..=x1 {
            f(cy * nx + cx);
        }
    }
}
