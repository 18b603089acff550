//! The six families, one per lost figure. Each draws one candidate room from its ranges; the
//! caller parses it back, checks it (validation, then [`crate::check_playable`]) and draws again
//! from the same stream when it fails. A draw that cannot even place its objects fails early
//! with the reason.

use crate::draw::{
    Layout, WallRule, aligned, chance, count, disc, l_shape, obstacle, polygon, rectangle, regular,
    target, u_shape, uniform,
};
use crate::spec::{CorridorSpec, DynamicSpec, MazeSpec, MultiSpec, RichSpec, SimpleSpec};
use rand::Rng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use sinar_world::{Motion, ObjectClass, ObjectDef, ShapeDef, StartPose, Vec2};

/// A candidate room before it is written and checked.
pub struct Draft {
    pub size: [f64; 2],
    pub description: String,
    pub starts: Vec<StartPose>,
    pub objects: Vec<ObjectDef>,
    /// For the rich room: at least this many open gaps of at most this width.
    pub narrow: Option<(usize, f64)>,
}

/// Tries per object before a draw gives up.
const TRIES: usize = 300;

/// Places an object at least `margin` from everything, walls included, at the first spot that
/// fits.
fn place_apart(
    lay: &mut Layout,
    rng: &mut ChaCha8Rng,
    margin: f64,
    make: impl FnMut(&mut ChaCha8Rng, [f64; 2]) -> ObjectDef,
) -> Result<(), String> {
    lay.place(rng, TRIES, margin, WallRule::Apart, make, |_, _| true)
}

/// The robot's radius in every generated room (the default, ch. 3).
fn radius() -> f64 {
    sinar_world::RobotParams::default().radius
}

/// A heading towards `goal`, give or take `spread` degrees.
fn towards(rng: &mut ChaCha8Rng, from: Vec2, goal: Vec2, spread: f64) -> f64 {
    (goal - from).angle_deg() + uniform(rng, [-spread, spread])
}

fn size_of(rng: &mut ChaCha8Rng, w: [f64; 2], h: [f64; 2]) -> [f64; 2] {
    [
        (uniform(rng, w) * 10.0).round() / 10.0,
        (uniform(rng, h) * 10.0).round() / 10.0,
    ]
}

/// Fig. 3.8: obstacles of every kind over the inner area, among them a U and a corner (the
/// risky configurations of fig. 5.1), free-standing targets between them, narrow passages.
pub fn rich(s: &RichSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let size = size_of(rng, s.width, s.height);
    let mut lay = Layout::new(size, s.min_passage);
    place_u(&mut lay, s, rng)?;
    place_corner(&mut lay, s, rng)?;
    place_mixed_obstacles(&mut lay, s, rng)?;
    let targets = place_free_targets(&mut lay, s, rng)?;
    let starts = rich_starts(&lay, s, rng)?;
    let obstacles = lay.objects.len() - targets;
    Ok(Draft {
        size,
        description: format!(
            "Fig. 3.8 drawn from the text: {obstacles} obstacles (a U and a corner among them, fig. 5.1) and {targets} free-standing targets over the inner area, each captured after {} touches; narrow passages between them (ch. 5.3, 6.3).",
            s.touches_to_capture
        ),
        starts,
        objects: lay.objects,
        narrow: Some((s.narrow_passages, s.narrow_max)),
    })
}

/// A rotation along one of the room's axes, give or take `jitter` degrees: the U and the
/// corner stand square to the walls, as in fig. 5.1.
fn axis_rotation(rng: &mut ChaCha8Rng, jitter: f64) -> f64 {
    90.0 * rng.random_range(0..4) as f64 + uniform(rng, [-jitter, jitter])
}

/// The U of fig. 5.1 (right), a trap the robot can drive into.
fn place_u(lay: &mut Layout, s: &RichSpec, rng: &mut ChaCha8Rng) -> Result<(), String> {
    let (t, inner, depth) = (
        uniform(rng, s.thickness),
        uniform(rng, s.u_inner_width),
        uniform(rng, s.u_depth),
    );
    let u = u_shape(inner, depth, t);
    place_apart(lay, rng, s.min_passage, |rng, c| {
        obstacle(
            "U",
            polygon(&u, c, axis_rotation(rng, s.rotation_jitter_deg)),
        )
    })
}

/// The corner of fig. 5.1 (left), an L whose inside the robot can drive into.
fn place_corner(lay: &mut Layout, s: &RichSpec, rng: &mut ChaCha8Rng) -> Result<(), String> {
    let (t, a, b) = (
        uniform(rng, s.thickness),
        uniform(rng, s.corner_leg),
        uniform(rng, s.corner_leg),
    );
    let l = l_shape(a, b, t);
    place_apart(lay, rng, s.min_passage, |rng, c| {
        obstacle(
            "corner",
            polygon(&l, c, axis_rotation(rng, s.rotation_jitter_deg)),
        )
    })
}

/// The other obstacles, each of a kind drawn in turn: a rectangle (some of them barriers
/// standing on a wall), a pillar or a regular polygon, numbered by kind.
fn place_mixed_obstacles(
    lay: &mut Layout,
    s: &RichSpec,
    rng: &mut ChaCha8Rng,
) -> Result<(), String> {
    let n = count(rng, s.obstacles);
    let (mut bars, mut pillars, mut polys, mut barriers) = (0, 0, 0, 0);
    for _ in 0..n {
        match rng.random_range(0..3) {
            0 if chance(rng, s.barrier_probability) => {
                barriers += 1;
                place_barrier(lay, s, barriers, rng)?;
            }
            0 => {
                bars += 1;
                place_bar(lay, s, bars, rng)?;
            }
            1 => {
                pillars += 1;
                let name = format!("pillar {pillars}");
                let r = uniform(rng, s.disc_radius);
                place_apart(lay, rng, s.min_passage, |_, c| {
                    obstacle(name.clone(), disc(c, r))
                })?;
            }
            _ => {
                polys += 1;
                place_regular(lay, s, polys, rng)?;
            }
        }
    }
    Ok(())
}

/// Barrier `number`: a rectangle standing on a wall drawn at random, as fig. 3.8's room is
/// read in diverse.toml.
fn place_barrier(
    lay: &mut Layout,
    s: &RichSpec,
    number: usize,
    rng: &mut ChaCha8Rng,
) -> Result<(), String> {
    let name = format!("barrier {number}");
    let (len, wid) = (
        uniform(rng, s.rectangle_length),
        uniform(rng, s.rectangle_width),
    );
    let wall = rng.random_range(0..4);
    let [w, h] = lay.size;
    lay.place(
        rng,
        TRIES,
        s.min_passage,
        WallRule::FlushOrApart,
        |_, c| {
            let shape = match wall {
                0 => aligned(c[0] - wid / 2.0, 0.0, c[0] + wid / 2.0, len),
                1 => aligned(w - len, c[1] - wid / 2.0, w, c[1] + wid / 2.0),
                2 => aligned(c[0] - wid / 2.0, h - len, c[0] + wid / 2.0, h),
                _ => aligned(0.0, c[1] - wid / 2.0, len, c[1] + wid / 2.0),
            };
            obstacle(name.clone(), shape)
        },
        |_, _| true,
    )
}

/// Bar `number`: a free-standing rectangle at any angle.
fn place_bar(
    lay: &mut Layout,
    s: &RichSpec,
    number: usize,
    rng: &mut ChaCha8Rng,
) -> Result<(), String> {
    let name = format!("bar {number}");
    let (len, wid) = (
        uniform(rng, s.rectangle_length),
        uniform(rng, s.rectangle_width),
    );
    place_apart(lay, rng, s.min_passage, |rng, c| {
        obstacle(
            name.clone(),
            rectangle(c, [len, wid], uniform(rng, [0.0, 180.0])),
        )
    })
}

/// Polygon `number`: a regular polygon at any angle.
fn place_regular(
    lay: &mut Layout,
    s: &RichSpec,
    number: usize,
    rng: &mut ChaCha8Rng,
) -> Result<(), String> {
    let name = format!("polygon {number}");
    let (r, sides) = (uniform(rng, s.regular_radius), count(rng, s.regular_sides));
    place_apart(lay, rng, s.min_passage, |rng, c| {
        obstacle(
            name.clone(),
            regular(c, r, sides, uniform(rng, [0.0, 360.0])),
        )
    })
}

/// Square targets standing free over the inner area (ch. 5.3), each at the family's target gap
/// from its nearest obstacle; returns how many.
fn place_free_targets(
    lay: &mut Layout,
    s: &RichSpec,
    rng: &mut ChaCha8Rng,
) -> Result<usize, String> {
    let k = count(rng, s.targets);
    let gap = s.target_gap;
    for i in 1..=k {
        let side = uniform(rng, s.target_size);
        let name = format!("target {i}");
        lay.place(
            rng,
            TRIES,
            s.min_passage,
            WallRule::Apart,
            |_, c| {
                target(
                    name.clone(),
                    rectangle(c, [side, side], 0.0),
                    s.touches_to_capture,
                )
            },
            |lay, sh| {
                let g = lay.nearest_gap(sh, ObjectClass::Repulsive);
                g >= gap[0] && g <= gap[1]
            },
        )?;
    }
    Ok(k)
}

/// Two starts: one in the east half heading west, one in the north-west quarter heading east.
fn rich_starts(lay: &Layout, s: &RichSpec, rng: &mut ChaCha8Rng) -> Result<Vec<StartPose>, String> {
    let [w, h] = lay.size;
    let (r, cl, sp) = (radius(), s.start_clearance, s.heading_spread_deg);
    let east = lay.start_in(rng, "east", [w / 2.0, 0.0, w, h], r, cl, |rng, _| {
        180.0 + uniform(rng, [-sp, sp])
    })?;
    let nw = lay.start_in(
        rng,
        "north-west",
        [0.0, h / 2.0, w / 2.0, h],
        r,
        cl,
        |rng, _| uniform(rng, [-sp, sp]),
    )?;
    Ok(vec![east, nw])
}

/// Fig. 3.6-3.7: an empty corridor, a target against each end wall, three starts.
pub fn corridor(s: &CorridorSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let size = size_of(rng, s.width, s.height);
    let [w, h] = size;
    let mut objects = Vec::new();
    for (name, west) in [("west target", true), ("east target", false)] {
        let (d, len) = (
            uniform(rng, s.target_depth),
            uniform(rng, s.target_length).min(h / 2.0),
        );
        let yc = uniform(rng, s.target_centre) * h;
        let yc = yc.clamp(len / 2.0 + s.min_passage, h - len / 2.0 - s.min_passage);
        let shape = if west {
            aligned(0.0, yc - len / 2.0, d, yc + len / 2.0)
        } else {
            aligned(w - d, yc - len / 2.0, w, yc + len / 2.0)
        };
        objects.push(target(name, shape, 1));
    }
    let mut lay = Layout::new(size, s.min_passage);
    objects.into_iter().for_each(|o| lay.push(o));
    let (r, cl) = (radius(), s.start_clearance);
    let mut starts = Vec::new();
    for (name, xs) in ["left", "centre", "right"].iter().zip(s.start_x) {
        let (y0, y1) = (s.start_y[0] * h, s.start_y[1] * h);
        starts.push(lay.start_in(
            rng,
            name,
            [xs[0] * w, y0, xs[1] * w, y1],
            r,
            cl,
            |rng, _| uniform(rng, [0.0, 360.0]),
        )?);
    }
    Ok(Draft {
        size,
        description: "Fig. 3.6-3.7 drawn from the text: a large corridor without obstacles inside, a target at each end, three start poses.".into(),
        starts,
        objects: lay.objects,
        narrow: None,
    })
}

/// Ch. 6.2: an empty room and two targets against walls.
pub fn simple(s: &SimpleSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let size = size_of(rng, s.width, s.height);
    let [w, h] = size;
    let first = rng.random_range(0..4usize);
    let second = if chance(rng, s.opposite_walls_probability) {
        (first + 2) % 4
    } else {
        (first + [1, 3][rng.random_range(0..2)]) % 4
    };
    let names = ["bottom target", "right target", "top target", "left target"];
    let mut lay = Layout::new(size, s.min_passage);
    let m = s.min_passage;
    for wall in [first, second] {
        let d = uniform(rng, s.target_depth);
        let along = if wall % 2 == 0 { w } else { h };
        let len = uniform(rng, s.target_length).min(along - 2.0 * m - 1.0);
        let c = uniform(rng, [m + len / 2.0, along - m - len / 2.0]);
        let (a, b) = (c - len / 2.0, c + len / 2.0);
        let shape = match wall {
            0 => aligned(a, 0.0, b, d),
            1 => aligned(w - d, a, w, b),
            2 => aligned(a, h - d, b, h),
            _ => aligned(0.0, a, d, b),
        };
        lay.push(target(names[wall], shape, 1));
    }
    let j = s.start_jitter;
    let area = [w * (0.5 - j), h * (0.5 - j), w * (0.5 + j), h * (0.5 + j)];
    let centre = lay.start_in(
        rng,
        "centre",
        area,
        radius(),
        s.start_clearance,
        |rng, _| uniform(rng, [0.0, 360.0]),
    )?;
    Ok(Draft {
        size,
        description: "Ch. 6.2 drawn from the text: a room without obstacles inside and two targets against its walls.".into(),
        starts: vec![centre],
        objects: lay.objects,
        narrow: None,
    })
}

/// Ch. 6.4: a grid of cells joined by a random spanning tree (a perfect maze) and a few extra
/// openings; walls with doors; pillars in some cells; five or six targets in cells far apart.
pub fn maze(s: &MazeSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let mut maze = Maze::draw_grid(s, rng);
    let t = uniform(rng, s.wall_thickness);
    maze.carve_spanning_tree(rng);
    let extra = maze.open_loops(s, rng);
    maze.remove_door_walls(s, rng);
    let mut lay = Layout::new(maze.size, s.min_passage);
    build_maze_walls(&mut lay, &maze, t, s, rng);
    place_pillars(&mut lay, s, rng)?;
    // The start's cell is drawn before the targets', so that none of them is in it.
    let start_cell = rng.random_range(0..maze.cells());
    let k = count(rng, s.targets);
    let chosen = far_apart_cells(&maze, start_cell, k, rng)?;
    let centres = place_cell_targets(&mut lay, &maze, &chosen, s, rng)?;
    check_target_separation(&centres, s.target_separation)?;
    let start = start_in_cell(&lay, &maze, start_cell, s, rng)?;
    let (cols, rows) = (maze.cols, maze.rows);
    Ok(Draft {
        size: maze.size,
        description: format!(
            "Ch. 6.4 drawn from the text: a {cols} x {rows} maze of places and passages (a random spanning tree, {extra} extra openings), {k} targets far from each other, one start pose."
        ),
        starts: vec![start],
        objects: lay.objects,
        narrow: None,
    })
}

/// The robot's start somewhere in cell `start_cell` (which holds no target), facing any way.
fn start_in_cell(
    lay: &Layout,
    maze: &Maze,
    start_cell: usize,
    s: &MazeSpec,
    rng: &mut ChaCha8Rng,
) -> Result<StartPose, String> {
    let (cw, ch) = maze.cell_size;
    let (i, j) = (
        (start_cell % maze.cols) as f64,
        (start_cell / maze.cols) as f64,
    );
    let area = [i * cw, j * ch, (i + 1.0) * cw, (j + 1.0) * ch];
    lay.start_in(rng, "start", area, radius(), s.start_clearance, |rng, _| {
        uniform(rng, [0.0, 360.0])
    })
}

/// What stands between two neighbouring cells of the maze.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Edge {
    Wall,
    Door,
    /// No wall at all: the two cells are one open place.
    Open,
}

/// The maze's cells and the edges between neighbours: `vertical[j * (cols - 1) + i]` between
/// (i, j) and (i + 1, j), `horizontal[j * cols + i]` between (i, j) and (i, j + 1).
struct Maze {
    cols: usize,
    rows: usize,
    size: [f64; 2],
    cell_size: (f64, f64),
    vertical: Vec<Edge>,
    horizontal: Vec<Edge>,
}

impl Maze {
    /// The grid's columns and rows, and a room whose sides are whole tenths, every edge a wall.
    fn draw_grid(s: &MazeSpec, rng: &mut ChaCha8Rng) -> Maze {
        let (cols, rows) = (count(rng, s.columns), count(rng, s.rows));
        let tenth = |v: f64| (v * 10.0).round() / 10.0;
        let size = [
            tenth(cols as f64 * uniform(rng, s.cell_width)),
            tenth(rows as f64 * uniform(rng, s.cell_height)),
        ];
        Maze {
            cols,
            rows,
            size,
            cell_size: (size[0] / cols as f64, size[1] / rows as f64),
            vertical: vec![Edge::Wall; (cols - 1) * rows],
            horizontal: vec![Edge::Wall; cols * (rows - 1)],
        }
    }

    fn cells(&self) -> usize {
        self.cols * self.rows
    }

    fn cell(&self, i: usize, j: usize) -> usize {
        j * self.cols + i
    }

    /// The cells beside (i, j) within the grid: west, east, south, north.
    fn neighbours(&self, i: usize, j: usize) -> Vec<(usize, usize)> {
        let mut n = Vec::new();
        if i > 0 {
            n.push((i - 1, j));
        }
        if i + 1 < self.cols {
            n.push((i + 1, j));
        }
        if j > 0 {
            n.push((i, j - 1));
        }
        if j + 1 < self.rows {
            n.push((i, j + 1));
        }
        n
    }

    /// The edge between neighbouring cells `a` and `b`.
    fn edge_mut(&mut self, a: (usize, usize), b: (usize, usize)) -> &mut Edge {
        if a.1 == b.1 {
            &mut self.vertical[a.1 * (self.cols - 1) + a.0.min(b.0)]
        } else {
            &mut self.horizontal[a.1.min(b.1) * self.cols + a.0]
        }
    }

    /// Whether the robot can pass between neighbouring cells `a` and `b`.
    fn open(&self, a: (usize, usize), b: (usize, usize)) -> bool {
        if a.1 == b.1 {
            self.vertical[a.1 * (self.cols - 1) + a.0.min(b.0)] != Edge::Wall
        } else {
            self.horizontal[a.1.min(b.1) * self.cols + a.0] != Edge::Wall
        }
    }

    /// Doors along a randomised depth-first search from a random cell: long winding corridors,
    /// every cell reachable, one way between any two (a perfect maze).
    fn carve_spanning_tree(&mut self, rng: &mut ChaCha8Rng) {
        let mut seen = vec![false; self.cells()];
        let mut stack = vec![(
            rng.random_range(0..self.cols),
            rng.random_range(0..self.rows),
        )];
        seen[self.cell(stack[0].0, stack[0].1)] = true;
        while let Some(&(i, j)) = stack.last() {
            let next: Vec<(usize, usize)> = self
                .neighbours(i, j)
                .into_iter()
                .filter(|&(a, b)| !seen[self.cell(a, b)])
                .collect();
            if next.is_empty() {
                stack.pop();
                continue;
            }
            let (a, b) = next[rng.random_range(0..next.len())];
            *self.edge_mut((i, j), (a, b)) = Edge::Door;
            seen[self.cell(a, b)] = true;
            stack.push((a, b));
        }
    }

    /// Doors in walls drawn at random: loops, so that the maze has more than one way between
    /// places. Returns how many were asked for.
    fn open_loops(&mut self, s: &MazeSpec, rng: &mut ChaCha8Rng) -> usize {
        let extra = count(rng, s.extra_openings);
        for _ in 0..extra {
            let walls = |edges: &[Edge], vertical: bool| {
                let closed = edges.iter().enumerate().filter(|e| *e.1 == Edge::Wall);
                closed.map(move |e| (vertical, e.0)).collect::<Vec<_>>()
            };
            let mut closed = walls(&self.vertical, true);
            closed.extend(walls(&self.horizontal, false));
            if closed.is_empty() {
                break;
            }
            let (v, k) = closed[rng.random_range(0..closed.len())];
            if v {
                self.vertical[k] = Edge::Door;
            } else {
                self.horizontal[k] = Edge::Door;
            }
        }
        extra
    }

    /// Some doors lose their wall altogether, joining two cells into one larger place.
    fn remove_door_walls(&mut self, s: &MazeSpec, rng: &mut ChaCha8Rng) {
        for e in self.vertical.iter_mut().chain(self.horizontal.iter_mut()) {
            if *e == Edge::Door && chance(rng, s.removed_wall_probability) {
                *e = Edge::Open;
            }
        }
    }

    /// Steps through the maze from cell `from` to every cell (breadth first); `usize::MAX` for
    /// a cell it cannot reach.
    fn distances(&self, from: usize) -> Vec<usize> {
        let mut d = vec![usize::MAX; self.cells()];
        d[from] = 0;
        let mut queue = std::collections::VecDeque::from([from]);
        while let Some(k) = queue.pop_front() {
            let (i, j) = (k % self.cols, k / self.cols);
            for (a, b) in self.neighbours(i, j) {
                let k2 = self.cell(a, b);
                if self.open((i, j), (a, b)) && d[k2] == usize::MAX {
                    d[k2] = d[k] + 1;
                    queue.push_back(k2);
                }
            }
        }
        d
    }
}

/// Walls of thickness `t` along each inner grid line, the vertical lines first: the solid
/// stretches of each line, merged, each a wall of its own.
fn build_maze_walls(lay: &mut Layout, maze: &Maze, t: f64, s: &MazeSpec, rng: &mut ChaCha8Rng) {
    let [w, h] = maze.size;
    let (cw, ch) = maze.cell_size;
    let (cols, rows) = (maze.cols, maze.rows);
    let mut walls = 0;
    for i in 0..cols - 1 {
        let edges = (0..rows).map(|j| maze.vertical[j * (cols - 1) + i]);
        let pieces = line_pieces(edges, ch, h, t, s, rng);
        push_wall_line(lay, pieces, true, (i + 1) as f64 * cw, t, &mut walls);
    }
    for j in 0..rows - 1 {
        let edges = (0..cols).map(|i| maze.horizontal[j * cols + i]);
        let pieces = line_pieces(edges, cw, w, t, s, rng);
        push_wall_line(lay, pieces, false, (j + 1) as f64 * ch, t, &mut walls);
    }
}

/// The solid stretches along one grid line, in order, from its `edges` (one per cell of
/// length `cell` along a line of length `extent`): a wall is solid across its cell and the
/// crossing walls' half thickness, a door leaves a gap, an open edge nothing.
fn line_pieces(
    edges: impl Iterator<Item = Edge>,
    cell: f64,
    extent: f64,
    t: f64,
    s: &MazeSpec,
    rng: &mut ChaCha8Rng,
) -> Vec<(f64, f64)> {
    let mut pieces = Vec::new();
    for (k, edge) in edges.enumerate() {
        let (lo, hi) = (k as f64 * cell, (k + 1) as f64 * cell);
        let (a, b) = ((lo - t / 2.0).max(0.0), (hi + t / 2.0).min(extent));
        match edge {
            Edge::Wall => pieces.push((a, b)),
            Edge::Door => {
                let (d0, d1) = door(rng, lo, hi, t, s);
                pieces.push((a, d0));
                pieces.push((d1, b));
            }
            Edge::Open => {}
        }
    }
    pieces
}

/// A door's span in the edge from `lo` to `hi`: at least `min_piece` of wall beside it past the
/// crossing walls (a shorter piece would leave a trap at the corner) where the edge is long
/// enough, centred where it is not.
fn door(rng: &mut ChaCha8Rng, lo: f64, hi: f64, t: f64, s: &MazeSpec) -> (f64, f64) {
    let dw = uniform(rng, s.door_width);
    let a0 = lo + t / 2.0 + s.min_piece;
    let a1 = hi - t / 2.0 - s.min_piece - dw;
    let a = if a1 > a0 {
        uniform(rng, [a0, a1])
    } else {
        (lo + hi - dw) / 2.0
    };
    (a, a + dw)
}

/// The walls along the line at `at` (x for a vertical line, y for a horizontal one): touching
/// stretches merged into one, each named by the running count `walls`.
fn push_wall_line(
    lay: &mut Layout,
    pieces: Vec<(f64, f64)>,
    vertical_line: bool,
    at: f64,
    t: f64,
    walls: &mut usize,
) {
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in pieces {
        match merged.last_mut() {
            Some(last) if a <= last.1 + 1e-9 => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    for (a, b) in merged {
        *walls += 1;
        let shape = if vertical_line {
            aligned(at - t / 2.0, a, at + t / 2.0, b)
        } else {
            aligned(a, at - t / 2.0, b, at + t / 2.0)
        };
        lay.push(obstacle(format!("wall {walls}"), shape));
    }
}

/// Pillars, the "particular places" inside some cells: discs, rectangles or regular polygons.
fn place_pillars(lay: &mut Layout, s: &MazeSpec, rng: &mut ChaCha8Rng) -> Result<(), String> {
    let pillars = count(rng, s.pillars);
    for p in 1..=pillars {
        let r = uniform(rng, s.pillar_radius);
        let name = format!("pillar {p}");
        let sides = rng.random_range(0..5usize);
        place_apart(lay, rng, s.min_passage, |rng, c| match sides {
            0 | 1 => obstacle(name.clone(), disc(c, r)),
            2 => obstacle(name.clone(), rectangle(c, [2.0 * r, 1.4 * r], 0.0)),
            n => obstacle(
                name.clone(),
                regular(c, r, n + 2, uniform(rng, [0.0, 360.0])),
            ),
        })?;
    }
    Ok(())
}

/// `k` cells other than the start's, by farthest-point choice over maze distances: each next
/// cell is the one farthest through the maze from those chosen, ties broken by a shuffled
/// order whose first cell is chosen first.
fn far_apart_cells(
    maze: &Maze,
    start_cell: usize,
    k: usize,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<usize>, String> {
    let mut order: Vec<usize> = (0..maze.cells()).filter(|&c| c != start_cell).collect();
    order.shuffle(rng);
    let table: Vec<Vec<usize>> = (0..maze.cells()).map(|c| maze.distances(c)).collect();
    let mut chosen: Vec<usize> = vec![order[0]];
    while chosen.len() < k {
        let best = order
            .iter()
            .filter(|c| !chosen.contains(c))
            .max_by_key(|&&c| {
                (
                    chosen.iter().map(|&t| table[t][c]).min().unwrap_or(0),
                    std::cmp::Reverse(order.iter().position(|&o| o == c)),
                )
            })
            .copied()
            .ok_or("not enough cells for the targets")?;
        chosen.push(best);
    }
    Ok(chosen)
}

/// A square target somewhere inside each chosen cell, clear of the walls and pillars; returns
/// their centres.
fn place_cell_targets(
    lay: &mut Layout,
    maze: &Maze,
    chosen: &[usize],
    s: &MazeSpec,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Vec2>, String> {
    let (cw, ch) = maze.cell_size;
    let mut centres = Vec::new();
    for (n, &c) in chosen.iter().enumerate() {
        let (i, j) = ((c % maze.cols) as f64, (c / maze.cols) as f64);
        let side = uniform(rng, s.target_size);
        let name = format!("target {}", n + 1);
        let [x0, y0] = [i * cw, j * ch];
        let mut placed = false;
        for _ in 0..TRIES {
            let p = [uniform(rng, [x0, x0 + cw]), uniform(rng, [y0, y0 + ch])];
            let o = target(name.clone(), rectangle(p, [side, side], 0.0), 1);
            if lay.fits(&o.shape.to_shape(), WallRule::Apart, false) {
                centres.push(Vec2::new(p[0], p[1]));
                lay.push(o);
                placed = true;
                break;
            }
        }
        if !placed {
            return Err(format!("no room for {name} in its cell"));
        }
    }
    Ok(centres)
}

/// Refuses targets closer than `separation`, centre to centre (ch. 6.4: "distant located from
/// each other"): cells far apart through the maze can still lie side by side across a wall.
fn check_target_separation(centres: &[Vec2], separation: f64) -> Result<(), String> {
    for a in 0..centres.len() {
        for b in a + 1..centres.len() {
            let d = (centres[a] - centres[b]).length();
            if d < separation {
                return Err(format!(
                    "targets {} and {} are only {d:.1} apart",
                    a + 1,
                    b + 1
                ));
            }
        }
    }
    Ok(())
}

/// Ch. 6.5: two compartments side by side, a passage in the divider, an obstacle moving up and
/// down in it, a long target in each compartment.
pub fn dynamic(s: &DynamicSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let (wl, wr) = (
        uniform(rng, s.compartment_width),
        uniform(rng, s.compartment_width),
    );
    let t = uniform(rng, s.divider_thickness);
    let size = [
        ((wl + t + wr) * 10.0).round() / 10.0,
        (uniform(rng, s.height) * 10.0).round() / 10.0,
    ];
    let h = size[1];
    let x = wl + t / 2.0;
    let p = uniform(rng, s.passage_width);
    let pc = uniform(rng, s.passage_centre) * h;
    let (lo, hi) = (pc - p / 2.0, pc + p / 2.0);
    if lo < s.min_passage || hi > h - s.min_passage {
        return Err("the passage does not fit the divider".into());
    }
    let mut lay = Layout::new(size, s.min_passage);
    place_divider(&mut lay, s, x, t, pc, (lo, hi), rng);
    place_compartment_targets(&mut lay, s, rng);
    let goal = Vec2::new(x, pc);
    let sp = s.heading_spread_deg;
    let west = lay.start_in(
        rng,
        "west",
        [0.0, 0.0, wl, h],
        radius(),
        s.start_clearance,
        |rng, from| towards(rng, from, goal, sp),
    )?;
    Ok(Draft {
        size,
        description: format!(
            "Ch. 6.5 drawn from the text: two compartments ({:.0} and {:.0} wide) joined by a {p:.0}-wide passage that an obstacle moving vertically at {} per iteration partly blocks; a long target in each compartment.",
            wl, wr, s.obstacle_speed
        ),
        starts: vec![west],
        objects: lay.objects,
        narrow: None,
    })
}

/// The divider of thickness `t` along x = `x`, open from `lo` to `hi` around `pc`, and the
/// obstacle moving up and down in the passage, starting at its middle.
fn place_divider(
    lay: &mut Layout,
    s: &DynamicSpec,
    x: f64,
    t: f64,
    pc: f64,
    (lo, hi): (f64, f64),
    rng: &mut ChaCha8Rng,
) {
    let h = lay.size[1];
    let len = uniform(rng, s.obstacle_length);
    lay.push(obstacle(
        "lower divider",
        aligned(x - t / 2.0, 0.0, x + t / 2.0, lo),
    ));
    lay.push(obstacle(
        "upper divider",
        aligned(x - t / 2.0, hi, x + t / 2.0, h),
    ));
    let mut moving = obstacle(
        "moving obstacle",
        aligned(x - t / 2.0, pc - len / 2.0, x + t / 2.0, pc + len / 2.0),
    );
    moving.motion = Some(Motion {
        velocity: [0.0, s.obstacle_speed],
        bounce: true,
    });
    lay.push(moving);
}

/// A long target along the outer wall of each compartment, against it or a passage away from
/// it (a narrower gap would be a trap).
fn place_compartment_targets(lay: &mut Layout, s: &DynamicSpec, rng: &mut ChaCha8Rng) {
    let [w, h] = lay.size;
    for (name, west) in [("west target", true), ("east target", false)] {
        let d = uniform(rng, s.target_depth);
        let tl = uniform(rng, s.target_length) * h;
        let mut g = uniform(rng, s.target_wall_gap);
        if g < s.min_passage {
            g = 0.0;
        }
        let yc = uniform(rng, s.target_centre) * h;
        let shape = if west {
            aligned(g, yc - tl / 2.0, g + d, yc + tl / 2.0)
        } else {
            aligned(w - g - d, yc - tl / 2.0, w - g, yc + tl / 2.0)
        };
        lay.push(target(name, shape, 1));
    }
}

/// Ch. 6.6: a central obstacle and arms towards the walls, seven targets in special places
/// (room corners, against walls, along arms), four starts, one per quadrant.
pub fn multi(s: &MultiSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let size = size_of(rng, s.width, s.height);
    let mut lay = Layout::new(size, s.min_passage);
    let (c, cr) = place_centre(&mut lay, s, rng);
    let arms = place_arms(&mut lay, s, c, cr, rng)?;
    let extra = place_blocks(&mut lay, s, rng)?;
    let places = special_places(s, arms.len(), rng);
    place_special_targets(&mut lay, s, places, &arms, rng)?;
    let starts = quadrant_starts(&lay, s, Vec2::new(c[0], c[1]), rng)?;
    Ok(Draft {
        size,
        description: format!(
            "Ch. 6.6 drawn from the text: a central obstacle with {} arms and {extra} blocks, {} targets in special places (room corners, walls, along the arms), four start poses.",
            arms.len(),
            s.targets
        ),
        starts,
        objects: lay.objects,
        narrow: None,
    })
}

/// The arms' names, by direction from the centre: west, east, south, north.
const ARM_NAMES: [&str; 4] = ["west arm", "east arm", "south arm", "north arm"];

/// One arm: its direction (an index of [`ARM_NAMES`]) and its rectangle `[x0, y0, x1, y1]`.
type Arm = (usize, [f64; 4]);

/// The central obstacle, a disc or a regular polygon near the room's middle; returns its
/// centre and radius, from which the arms start.
fn place_centre(lay: &mut Layout, s: &MultiSpec, rng: &mut ChaCha8Rng) -> ([f64; 2], f64) {
    let [w, h] = lay.size;
    let cj = s.centre_jitter;
    let c = [
        w / 2.0 + uniform(rng, [-cj, cj]),
        h / 2.0 + uniform(rng, [-cj, cj]),
    ];
    let cr = uniform(rng, s.centre_radius);
    let centre = if chance(rng, 0.5) {
        disc(c, cr)
    } else {
        regular(c, cr, rng.random_range(5..=8), uniform(rng, [0.0, 360.0]))
    };
    lay.push(obstacle("centre", centre));
    (c, cr)
}

/// Arms along the axes in a shuffled choice of directions, each a gap away from the central
/// obstacle of centre `c` and radius `cr`, reaching out to the wall when its end would leave
/// too narrow a gap there.
fn place_arms(
    lay: &mut Layout,
    s: &MultiSpec,
    c: [f64; 2],
    cr: f64,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Arm>, String> {
    let [w, h] = lay.size;
    let m = s.min_passage;
    let mut dirs = [0usize, 1, 2, 3];
    dirs.shuffle(rng);
    let arms = count(rng, s.arms);
    let mut placed: Vec<Arm> = Vec::new();
    for &d in &dirs[..arms] {
        let (th, gap) = (uniform(rng, s.arm_thickness), uniform(rng, s.arm_gap));
        let mut len = uniform(rng, s.arm_length);
        let inner = cr + gap;
        let room_left = match d {
            0 => c[0] - inner,
            1 => w - c[0] - inner,
            2 => c[1] - inner,
            _ => h - c[1] - inner,
        };
        if room_left < 2.0 * m {
            return Err(format!("no room for the {}", ARM_NAMES[d]));
        }
        if room_left - len < m {
            len = room_left;
        }
        let r = arm_rectangle(d, c, th, inner, inner + len);
        let o = obstacle(ARM_NAMES[d], aligned(r[0], r[1], r[2], r[3]));
        if !lay.fits(&o.shape.to_shape(), WallRule::FlushOrApart, false) {
            return Err(format!("the {} does not fit", ARM_NAMES[d]));
        }
        lay.push(o);
        placed.push((d, r));
    }
    Ok(placed)
}

/// The rectangle of an arm of thickness `th` in direction `d` from `c`, from `a` to `b` away
/// from it.
fn arm_rectangle(d: usize, c: [f64; 2], th: f64, a: f64, b: f64) -> [f64; 4] {
    match d {
        0 => [c[0] - b, c[1] - th / 2.0, c[0] - a, c[1] + th / 2.0],
        1 => [c[0] + a, c[1] - th / 2.0, c[0] + b, c[1] + th / 2.0],
        2 => [c[0] - th / 2.0, c[1] - b, c[0] + th / 2.0, c[1] - a],
        _ => [c[0] - th / 2.0, c[1] + a, c[0] + th / 2.0, c[1] + b],
    }
}

/// Free-standing blocks between the arms (discs, rectangles, regular polygons); returns how
/// many.
fn place_blocks(lay: &mut Layout, s: &MultiSpec, rng: &mut ChaCha8Rng) -> Result<usize, String> {
    let extra = count(rng, s.extra_obstacles);
    for e in 1..=extra {
        let r = uniform(rng, s.extra_radius);
        let name = format!("block {e}");
        let kind = rng.random_range(0..3);
        place_apart(lay, rng, s.min_passage, |rng, c| match kind {
            0 => obstacle(name.clone(), disc(c, r)),
            1 => obstacle(
                name.clone(),
                rectangle(c, [2.0 * r, r], uniform(rng, [0.0, 180.0])),
            ),
            _ => obstacle(
                name.clone(),
                regular(c, r, rng.random_range(3..=6), uniform(rng, [0.0, 360.0])),
            ),
        })?;
    }
    Ok(extra)
}

/// A special place for a target: a room corner (south-west, south-east, north-east,
/// north-west), the middle stretch of a wall (south, east, north, west), or one side of an arm
/// (the arm's index, and whether the side faces north or east).
enum Place {
    Corner(usize),
    Wall(usize),
    Arm(usize, bool),
}

/// The places to try in order: a few room corners first, then the walls and both sides of
/// each of the `arms` arms, shuffled.
fn special_places(s: &MultiSpec, arms: usize, rng: &mut ChaCha8Rng) -> Vec<Place> {
    let corners = count(rng, s.corner_targets).min(s.targets);
    let mut corner_ids = [0usize, 1, 2, 3];
    corner_ids.shuffle(rng);
    let mut others: Vec<Place> = (0..4).map(Place::Wall).collect();
    for k in 0..arms {
        others.push(Place::Arm(k, false));
        others.push(Place::Arm(k, true));
    }
    others.shuffle(rng);
    let mut places: Vec<Place> = corner_ids[..corners]
        .iter()
        .map(|&k| Place::Corner(k))
        .collect();
    places.extend(others);
    places
}

/// A target at each place in turn that takes one (flush with what it stands against, apart
/// from the other targets), until the family's count is placed; an error if the places run out
/// first.
fn place_special_targets(
    lay: &mut Layout,
    s: &MultiSpec,
    places: Vec<Place>,
    arms: &[Arm],
    rng: &mut ChaCha8Rng,
) -> Result<(), String> {
    let mut placed = 0;
    for place in places {
        if placed == s.targets {
            break;
        }
        let (len, d) = (uniform(rng, s.target_length), uniform(rng, s.target_depth));
        let (name, shape) = match place {
            Place::Corner(k) => corner_target(lay.size, k, len, d),
            Place::Wall(k) => wall_target(lay.size, k, len, d, rng),
            Place::Arm(k, upper) => arm_target(arms[k], upper, len, d, rng),
        };
        let o = target(name, shape, 1);
        let sh = o.shape.to_shape();
        if lay.fits(&sh, WallRule::FlushOrApart, true)
            && lay.nearest_gap(&sh, ObjectClass::Attractive) >= s.min_passage
        {
            lay.push(o);
            placed += 1;
        }
    }
    if placed < s.targets {
        return Err(format!(
            "only {placed} of {} targets found a special place",
            s.targets
        ));
    }
    Ok(())
}

/// A target `len` long and `d` deep in room corner `k`, along the south or north wall.
fn corner_target(size: [f64; 2], k: usize, len: f64, d: f64) -> (String, ShapeDef) {
    let corner_names = ["south-west", "south-east", "north-east", "north-west"];
    let [w, h] = size;
    let (x0, y0) = (
        if k == 1 || k == 2 { w - len } else { 0.0 },
        if k >= 2 { h - d } else { 0.0 },
    );
    (
        format!("{} target", corner_names[k]),
        aligned(x0, y0, x0 + len, y0 + d),
    )
}

/// A target `len` long and `d` deep against wall `k`, somewhere along its middle stretch.
fn wall_target(
    size: [f64; 2],
    k: usize,
    len: f64,
    d: f64,
    rng: &mut ChaCha8Rng,
) -> (String, ShapeDef) {
    let wall_names = ["south wall", "east wall", "north wall", "west wall"];
    let [w, h] = size;
    let f = uniform(rng, [0.2, 0.8]);
    let shape = match k {
        0 => aligned(f * w - len / 2.0, 0.0, f * w + len / 2.0, d),
        1 => aligned(w - d, f * h - len / 2.0, w, f * h + len / 2.0),
        2 => aligned(f * w - len / 2.0, h - d, f * w + len / 2.0, h),
        _ => aligned(0.0, f * h - len / 2.0, d, f * h + len / 2.0),
    };
    (format!("{} target", wall_names[k]), shape)
}

/// A target `len` long and `d` deep against one long side of an arm (the north or east side
/// when `upper`), somewhere along its middle half.
fn arm_target(
    (dir, r): Arm,
    upper: bool,
    len: f64,
    d: f64,
    rng: &mut ChaCha8Rng,
) -> (String, ShapeDef) {
    let f = uniform(rng, [0.25, 0.75]);
    let horizontal = dir < 2;
    let shape = if horizontal {
        let xm = r[0] + f * (r[2] - r[0]);
        if upper {
            aligned(xm - len / 2.0, r[3], xm + len / 2.0, r[3] + d)
        } else {
            aligned(xm - len / 2.0, r[1] - d, xm + len / 2.0, r[1])
        }
    } else {
        let ym = r[1] + f * (r[3] - r[1]);
        if upper {
            aligned(r[2], ym - len / 2.0, r[2] + d, ym + len / 2.0)
        } else {
            aligned(r[0] - d, ym - len / 2.0, r[0], ym + len / 2.0)
        }
    };
    let side = match (horizontal, upper) {
        (true, true) => "north",
        (true, false) => "south",
        (false, true) => "east",
        (false, false) => "west",
    };
    (format!("{} target ({side} side)", ARM_NAMES[dir]), shape)
}

/// One start per quadrant, each heading roughly towards the central obstacle at `goal`.
fn quadrant_starts(
    lay: &Layout,
    s: &MultiSpec,
    goal: Vec2,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<StartPose>, String> {
    let [w, h] = lay.size;
    let sp = s.heading_spread_deg;
    let (r, cl) = (radius(), s.start_clearance);
    let mut starts = Vec::new();
    for (name, area) in [
        ("south-west", [0.0, 0.0, w / 2.0, h / 2.0]),
        ("south-east", [w / 2.0, 0.0, w, h / 2.0]),
        ("north-east", [w / 2.0, h / 2.0, w, h]),
        ("north-west", [0.0, h / 2.0, w / 2.0, h]),
    ] {
        starts.push(lay.start_in(rng, name, area, r, cl, |rng, from| {
            towards(rng, from, goal, sp)
        })?);
    }
    Ok(starts)
}
