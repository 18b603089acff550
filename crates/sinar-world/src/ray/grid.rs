//! A uniform grid over the static polygon edges, traversed cell by cell along a ray (DDA).
//!
//! Rays are short (range + radius, about 53 units) and rooms hold a few hundred edges, so a flat
//! grid with cells of a few robot diameters touches only a handful of edges per ray.

use super::primitives::ray_edge;
use crate::cells::CellLists;
use crate::geometry::{Aabb, Vec2};

/// One polygon edge, remembering which body it belongs to.
#[derive(Clone, Copy, Debug)]
pub struct GridEdge {
    pub a: Vec2,
    pub b: Vec2,
    pub owner: u32,
}

/// How much an edge's box is grown on every side, relative to the largest coordinate of the
/// grid's box (plus one): far above the rounding of the traversal's boundary times and the
/// exact test's slack beyond a segment's ends ([`crate::geometry::SEGMENT_SLACK`] of its length),
/// far below a cell.
const BOX_GROWTH: f64 = 1e-9;

/// The box an edge covers, for the cells, grown by `pad` on every side. A hit can lie a hair
/// outside the edge's own box (the exact test's slack at its ends), the traversal's times are
/// rounded, and a ray through a corner of the cells visits only one of the two cells beside the
/// corner (which one depends on its direction); grown, an edge that reaches the corner lies in
/// all four cells around it, so the traversal meets it whichever it visits.
fn edge_box(e: &GridEdge, pad: f64) -> (Vec2, Vec2) {
    (
        Vec2::new(e.a.x.min(e.b.x) - pad, e.a.y.min(e.b.y) - pad),
        Vec2::new(e.a.x.max(e.b.x) + pad, e.a.y.max(e.b.y) + pad),
    )
}

/// Uniform grid over the static edges: fine cells for traversing one ray (DDA), coarse cells for
/// gathering every edge near a robot at once (the fan).
#[derive(Clone, Debug)]
pub struct EdgeGrid {
    fine: CellLists,
    coarse: CellLists,
    edges: Vec<GridEdge>,
    /// `b − a` of each edge, precomputed for [`ray_edge`].
    vectors: Vec<Vec2>,
    /// Different for every grid built in this process (a clone keeps it: same edges), so that
    /// what was derived from one grid can tell whether it still applies.
    generation: u64,
}

/// The source of [`EdgeGrid::generation`]s; 0 is never handed out.
static GENERATIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

impl EdgeGrid {
    /// Builds a grid over `edges`, with cells of about `cell_size` units (enlarged so that the
    /// grid has at most 256 × 256 cells), and gathering cells of about `gather_cell_size`.
    pub fn build(edges: Vec<GridEdge>, cell_size: f64, gather_cell_size: f64) -> EdgeGrid {
        let mut bounds = Aabb::EMPTY;
        for e in &edges {
            bounds = bounds.including(e.a).including(e.b);
        }
        if edges.is_empty() {
            bounds = Aabb {
                min: Vec2::ZERO,
                max: Vec2::new(1.0, 1.0),
            };
        }
        let largest = [bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y]
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let pad = BOX_GROWTH * (1.0 + largest);
        EdgeGrid {
            fine: CellLists::build(edges.len(), |i| edge_box(&edges[i], pad), bounds, cell_size),
            coarse: CellLists::build(
                edges.len(),
                |i| edge_box(&edges[i], pad),
                bounds,
                gather_cell_size.max(cell_size),
            ),
            vectors: edges.iter().map(|e| e.b - e.a).collect(),
            edges,
            generation: GENERATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        }
    }

    /// Which grid this is: two grids with the same generation have the same edges.
    pub(crate) fn generation(&self) -> u64 {
        self.generation
    }

    /// Edge `i` and its vector `b − a`.
    #[inline]
    pub(crate) fn edge(&self, i: usize) -> (&GridEdge, Vec2) {
        (&self.edges[i], self.vectors[i])
    }

    /// Calls `f(index, edge, b − a)` once or more for every edge whose bounding box meets the box
    /// from `lo` to `hi` (and possibly for others nearby). Edges listed in several gathering
    /// cells come once per cell: the caller deduplicates if it must.
    #[inline]
    pub(crate) fn for_edges_in(
        &self,
        lo: Vec2,
        hi: Vec2,
        mut f: impl FnMut(usize, &GridEdge, Vec2),
    ) {
        if self.edges.is_empty() {
            return;
        }
        self.coarse.for_cells_in(lo, hi, |c| {
            for &i in self.coarse.items_of(c) {
                let i = i as usize;
                f(i, &self.edges[i], self.vectors[i]);
            }
        });
    }

    /// Number of edges in the grid.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The nearest edge hit along `origin + t·dir` (unit `dir`) with `t ≤ max_t`, skipping edges
    /// whose owner `accept` rejects. Returns `(t, owner)`.
    pub fn cast(
        &self,
        origin: Vec2,
        dir: Vec2,
        max_t: f64,
        accept: impl Fn(u32) -> bool,
    ) -> Option<(f64, u32)> {
        if self.edges.is_empty() {
            return None;
        }
        // Clip the ray to the grid's box (slab method).
        let g = &self.fine;
        let lo = g.origin;
        let hi = g.origin + Vec2::new(g.nx as f64 * g.cell, g.ny as f64 * g.cell);
        let mut t0 = 0.0f64;
        let mut t1 = max_t;
        for (o, d, l, h) in [(origin.x, dir.x, lo.x, hi.x), (origin.y, dir.y, lo.y, hi.y)] {
            if d == 0.0 {
                if o < l || o > h {
                    return None;
                }
            } else {
                let (mut a, mut b) = ((l - o) / d, (h - o) / d);
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                t0 = t0.max(a);
                t1 = t1.min(b);
            }
        }
        if t0 > t1 {
            return None;
        }
        let start = origin + dir * t0;
        let (mut cx, mut cy) = g.coordinates(start);
        let step_x: isize = if dir.x > 0.0 { 1 } else { -1 };
        let step_y: isize = if dir.y > 0.0 { 1 } else { -1 };
        let next_boundary = |c: usize, step: isize, o: f64, d: f64, base: f64| -> f64 {
            if d == 0.0 {
                return f64::INFINITY;
            }
            let edge = base + (c as f64 + if step > 0 { 1.0 } else { 0.0 }) * g.cell;
            (edge - o) / d
        };
        let mut t_max_x = next_boundary(cx, step_x, origin.x, dir.x, lo.x);
        let mut t_max_y = next_boundary(cy, step_y, origin.y, dir.y, lo.y);
        let t_delta_x = if dir.x == 0.0 {
            f64::INFINITY
        } else {
            g.cell / dir.x.abs()
        };
        let t_delta_y = if dir.y == 0.0 {
            f64::INFINITY
        } else {
            g.cell / dir.y.abs()
        };
        let mut best: Option<(f64, u32)> = None;
        loop {
            for &i in g.items_of(cy * g.nx + cx) {
                let edge = &self.edges[i as usize];
                if !accept(edge.owner) {
                    continue;
                }
                if let Some(t) = ray_edge(origin, dir, edge.a, self.vectors[i as usize])
                    && t <= max_t
                    && best.is_none_or(|(b, _)| t < b)
                {
                    best = Some((t, edge.owner));
                }
            }
            // Every edge crossing the ray before this cell's exit lies in a visited cell.
            let cell_exit = t_max_x.min(t_max_y);
            if let Some((b, _)) = best
                && b <= cell_exit
            {
                return best;
            }
            if cell_exit > t1 {
                return best;
            }
            if t_max_x < t_max_y {
                let nx = cx as isize + step_x;
                if nx < 0 || nx >= g.nx as isize {
                    return best;
                }
                cx = nx as usize;
                t_max_x += t_delta_x;
            } else {
                let ny = cy as isize + step_y;
                if ny < 0 || ny >= g.ny as isize {
                    return best;
                }
                cy = ny as usize;
                t_max_y += t_delta_y;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge(a: (f64, f64), b: (f64, f64), owner: u32) -> GridEdge {
        GridEdge {
            a: Vec2::new(a.0, a.1),
            b: Vec2::new(b.0, b.1),
            owner,
        }
    }

    /// A ray through a corner of the cells meets an edge that starts at that corner, from
    /// whichever side it comes. Cells of 8 from (0, 0) (an edge from the origin sets the grid's
    /// box); the edge from (56, 48) to (60, 49) lies in the one cell whose lower left corner is
    /// (56, 48). Each ray starts 6 along both axes from the corner and heads for it, along
    /// (±s, ±s) with the same s in both components, so it reaches the corner's x and y lines at
    /// the same t = 6/s (the same operands on both axes): a tie of the traversal's two next
    /// boundaries. The edge is met at its first end: a − o = (±6, ±6) is parallel to the
    /// direction, so its cross product with it (the edge parameter's numerator) is 0 exactly,
    /// and the hit is at t = 6/s = 6·√2.
    #[test]
    fn a_ray_through_a_cells_corner_meets_an_edge_that_starts_there() {
        let grid = EdgeGrid::build(
            vec![
                edge((0.0, 0.0), (0.0, 1.0), 0),
                edge((56.0, 48.0), (60.0, 49.0), 1),
            ],
            8.0,
            8.0,
        );
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            let origin = Vec2::new(56.0 - 6.0 * sx, 48.0 - 6.0 * sy);
            let dir = Vec2::new(sx * s, sy * s);
            let hit = grid.cast(origin, dir, 20.0, |_| true);
            let (t, owner) = hit.unwrap_or_else(|| panic!("from {origin:?} along {dir:?}"));
            assert!(
                (t - 6.0 * 2f64.sqrt()).abs() < 1e-12 && owner == 1,
                "{t} {owner}"
            );
        }
    }
}
