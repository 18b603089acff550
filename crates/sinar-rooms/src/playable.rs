//! Whether a room can be played: every robot starts free, no gap between two objects is a
//! trap narrower than the robot, and every target can be reached from every start.
//!
//! Results must hold in every room the text allows (the figures are lost), so a generated room
//! that a robot could not possibly solve would measure the room, not the controller. The
//! checks are about the robot's disc (radius R from the environment's robot parameters):
//!
//! - **starts**: the disc at each start pose keeps at least `start_clearance` from every object
//!   and wall (validation already refuses a start inside or against an object);
//! - **passages**: any two objects, and any object and a wall, are either at least
//!   `min_passage` apart or closed (gap ≤ 0: touching or overlapping, as a barrier standing on a
//!   wall). A gap in between would let the robot's sensors see a way through where its disc
//!   cannot go, or wedge it;
//! - **reachability**: a flood fill over a grid of cell `cell` (≤ 1 unit) of the positions where
//!   the disc is clear of every object and wall. A cell counts as free when its centre is at
//!   least R + cell/2 from everything, so that the straight move between two neighbouring free
//!   cells keeps the whole disc clear; a target is reachable when the disc at some reached cell
//!   comes within `reach` of it. Targets are solid during the fill (a target must not be the
//!   only way to another one).

use sinar_world::environment::WALL_NAMES;
use sinar_world::{CONTACT_EPS, Environment, ObjectClass, Shape, Vec2};

/// The thresholds of [`check_playable`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rules {
    /// The narrowest gap allowed between two objects that do not touch.
    pub min_passage: f64,
    /// The least room between a robot at a start pose and anything else.
    pub start_clearance: f64,
    /// Side of the reachability grid's cells.
    pub cell: f64,
    /// How close the disc must come to a target to touch it.
    pub reach: f64,
}

impl Rules {
    /// The rules for a robot of `radius`: passages 2 units wider than its disc (a guess: the
    /// thesis gives no size for its "narrow passages", ch. 5.3), a unit of room at the starts.
    pub fn for_radius(radius: f64) -> Rules {
        Rules {
            min_passage: 2.0 * radius + 2.0,
            start_clearance: 1.0,
            cell: 0.5,
            reach: 1.0,
        }
    }
}

/// Why a room cannot be played.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Unplayable {
    /// The robot's disc at a start pose is closer to something than `start_clearance`, or no
    /// free cell of the reachability grid is near the first start.
    #[error("start {start:?} is {gap:.2} from {what}: it needs {need} of room")]
    StartBlocked {
        /// The start pose's name.
        start: String,
        /// The object or wall it is too close to.
        what: String,
        /// The room between the disc and it, world units.
        gap: f64,
        /// The room it needs, world units.
        need: f64,
    },
    /// Two bodies are apart, but by less than `min_passage`: a trap or a way the disc cannot
    /// take.
    #[error(
        "the gap between {a} and {b} is {gap:.2}: narrower than the passage minimum {min} but not closed"
    )]
    NarrowGap {
        /// One body: an object's label.
        a: String,
        /// The other body: an object's label or a wall.
        b: String,
        /// The gap between them, world units.
        gap: f64,
        /// The passage minimum, world units.
        min: f64,
    },
    /// A start pose cannot be reached from the first one.
    #[error("start {other:?} cannot be reached from start {start:?}")]
    StartsApart {
        /// The first start pose's name.
        start: String,
        /// The start pose's name that cannot be reached.
        other: String,
    },
    /// A target cannot be touched from the first start pose.
    #[error("{target} cannot be reached by the robot from start {start:?}")]
    Unreachable {
        /// The target's label.
        target: String,
        /// The first start pose's name.
        start: String,
    },
    /// The environment has no start pose.
    #[error("the room has no start pose")]
    NoStart,
}

/// One gap between two bodies of a room (an object and an object, or an object and a wall).
#[derive(Clone, Debug, PartialEq)]
pub struct Gap {
    /// One body: an object's label (`object[i]` and its name, if any).
    pub a: String,
    /// The other body: an object's label or `the NAME wall`.
    pub b: String,
    /// Their distance, world units; 0 or less when they touch or overlap.
    pub gap: f64,
}

/// What a playable room looks like to the checker.
#[derive(Clone, Debug, PartialEq)]
pub struct Playability {
    /// Every gap between two objects and between an object and a wall.
    pub gaps: Vec<Gap>,
    /// Reachable grid cells, out of all cells.
    pub reachable_cells: usize,
    /// Cells of the reachability grid.
    pub cells: usize,
}

impl Playability {
    /// Gaps that are open but at most `max` wide: the "narrow passages" of ch. 5.3.
    pub fn narrow_passages(&self, max: f64) -> usize {
        self.gaps
            .iter()
            .filter(|g| g.gap > CONTACT_EPS && g.gap <= max)
            .count()
    }
}

/// The object's name for messages: its own name or `object[i]`.
pub fn object_label(env: &Environment, i: usize) -> String {
    match &env.objects()[i].name {
        Some(n) => format!("object[{i}] ({n})"),
        None => format!("object[{i}]"),
    }
}

/// Every gap between objects and between objects and walls, in file order.
pub fn gaps(env: &Environment) -> Vec<Gap> {
    let shapes: Vec<Shape> = env.objects().iter().map(|o| o.shape.to_shape()).collect();
    let walls = env.wall_shapes();
    let mut out = Vec::new();
    for i in 0..shapes.len() {
        for j in i + 1..shapes.len() {
            out.push(Gap {
                a: object_label(env, i),
                b: object_label(env, j),
                gap: shapes[i].gap(&shapes[j]),
            });
        }
        for (w, wall) in walls.iter().enumerate() {
            out.push(Gap {
                a: object_label(env, i),
                b: format!("the {} wall", WALL_NAMES[w]),
                gap: shapes[i].gap(wall),
            });
        }
    }
    out
}

/// Checks a room against the rules; see the module's documentation.
pub fn check_playable(env: &Environment, rules: &Rules) -> Result<Playability, Unplayable> {
    let shapes: Vec<Shape> = env.objects().iter().map(|o| o.shape.to_shape()).collect();
    check_starts(env, &shapes, rules)?;
    let all_gaps = gaps(env);
    check_passages(&all_gaps, rules)?;
    let grid = FreeGrid::new(env, &shapes, rules.cell);
    let first = &env.start_poses()[0];
    let Some(seed) = grid.start_cell(first.x, first.y) else {
        return Err(Unplayable::StartBlocked {
            start: first.name.clone(),
            what: "the reachability grid (no free cell near it)".into(),
            gap: 0.0,
            need: rules.start_clearance,
        });
    };
    let (reached, count) = grid.flood_fill(seed);
    check_starts_joined(env, &grid, &reached)?;
    check_targets_reached(env, &shapes, &grid, &reached, rules)?;
    Ok(Playability {
        gaps: all_gaps,
        reachable_cells: count,
        cells: grid.nx * grid.ny,
    })
}

/// Refuses a room without a start, or with the robot's disc at a start closer than the
/// start clearance to an object or wall.
fn check_starts(env: &Environment, shapes: &[Shape], rules: &Rules) -> Result<(), Unplayable> {
    if env.start_poses().is_empty() {
        return Err(Unplayable::NoStart);
    }
    let r = env.robot_params().radius;
    let walls = env.wall_shapes();
    for s in env.start_poses() {
        let c = Vec2::new(s.x, s.y);
        let bodies = shapes
            .iter()
            .enumerate()
            .map(|(i, sh)| (object_label(env, i), sh))
            .chain(
                walls
                    .iter()
                    .enumerate()
                    .map(|(k, sh)| (format!("the {} wall", WALL_NAMES[k]), sh)),
            );
        for (what, sh) in bodies {
            let gap = sh.disc_gap(c, r);
            if gap < rules.start_clearance {
                return Err(Unplayable::StartBlocked {
                    start: s.name.clone(),
                    what,
                    gap,
                    need: rules.start_clearance,
                });
            }
        }
    }
    Ok(())
}

/// Refuses the first gap, in file order, that is open but narrower than the passage minimum.
fn check_passages(all_gaps: &[Gap], rules: &Rules) -> Result<(), Unplayable> {
    let Some(g) = all_gaps
        .iter()
        .find(|g| g.gap > CONTACT_EPS && g.gap < rules.min_passage)
    else {
        return Ok(());
    };
    Err(Unplayable::NarrowGap {
        a: g.a.clone(),
        b: g.b.clone(),
        gap: g.gap,
        min: rules.min_passage,
    })
}

/// The reachability grid: `nx × ny` cells of side `cell`, row by row, each free when the
/// robot's disc at its centre keeps `need` (its radius and half a cell) from every object and
/// wall.
struct FreeGrid {
    cell: f64,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
}

impl FreeGrid {
    /// The grid over `env`, with cells of side `cell` (at most one unit).
    fn new(env: &Environment, shapes: &[Shape], cell: f64) -> FreeGrid {
        let [w, h] = env.size();
        let cell = cell.min(1.0);
        let (nx, ny) = ((w / cell).ceil() as usize, (h / cell).ceil() as usize);
        let mut grid = FreeGrid {
            cell,
            nx,
            ny,
            free: vec![true; nx * ny],
        };
        // Half a cell more than the radius: the straight move between two neighbouring free
        // cells then keeps the whole disc clear.
        let need = env.robot_params().radius + cell / 2.0;
        if env.has_walls() {
            grid.block_near_walls(w, h, need);
        }
        for sh in shapes {
            grid.block_near(sh, need);
        }
        grid
    }

    fn centre(&self, i: usize, j: usize) -> Vec2 {
        Vec2::new((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell)
    }

    /// Cells whose centre is closer than `need` to a wall of a `w × h` room are not free.
    fn block_near_walls(&mut self, w: f64, h: f64, need: f64) {
        for j in 0..self.ny {
            for i in 0..self.nx {
                let p = self.centre(i, j);
                if p.x < need || p.y < need || p.x > w - need || p.y > h - need {
                    self.free[j * self.nx + i] = false;
                }
            }
        }
    }

    /// Cells whose centre is closer than `need` to `sh` are not free.
    fn block_near(&mut self, sh: &Shape, need: f64) {
        let (i0, j0, i1, j1) = self.cells_near(sh, need);
        for j in j0..j1 {
            for i in i0..i1 {
                if self.free[j * self.nx + i] && sh.signed_distance(self.centre(i, j)) < need {
                    self.free[j * self.nx + i] = false;
                }
            }
        }
    }

    /// The cells `i0..i1 × j0..j1` of `sh`'s bounding box grown by `margin`, within the grid.
    fn cells_near(&self, sh: &Shape, margin: f64) -> (usize, usize, usize, usize) {
        let (cell, nx, ny) = (self.cell, self.nx, self.ny);
        let b = sh.aabb();
        let i0 = ((b.min.x - margin) / cell).floor().max(0.0) as usize;
        let j0 = ((b.min.y - margin) / cell).floor().max(0.0) as usize;
        let i1 = (((b.max.x + margin) / cell).ceil().max(0.0) as usize).min(nx);
        let j1 = (((b.max.y + margin) / cell).ceil().max(0.0) as usize).min(ny);
        (i0.min(nx), j0.min(ny), i1, j1)
    }

    /// The free cell nearest a start at (x, y), within two cells of its own (a start with its
    /// clearance has one within a cell).
    fn start_cell(&self, x: f64, y: f64) -> Option<usize> {
        let ci = ((x / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let cj = ((y / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        let mut best: Option<(f64, usize)> = None;
        for j in cj.saturating_sub(2)..(cj + 3).min(self.ny) {
            for i in ci.saturating_sub(2)..(ci + 3).min(self.nx) {
                let d = (self.centre(i, j) - Vec2::new(x, y)).length_sq();
                if self.free[j * self.nx + i] && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, j * self.nx + i));
                }
            }
        }
        best.map(|(_, k)| k)
    }

    /// The free cells joined to `seed` through free neighbours (four-connected), and how many.
    fn flood_fill(&self, seed: usize) -> (Vec<bool>, usize) {
        let nx = self.nx;
        let mut reached = vec![false; nx * self.ny];
        let mut stack = vec![seed];
        reached[seed] = true;
        let mut count = 0usize;
        while let Some(k) = stack.pop() {
            count += 1;
            let (i, j) = (k % nx, k / nx);
            let mut visit = |k2: usize| {
                if self.free[k2] && !reached[k2] {
                    reached[k2] = true;
                    stack.push(k2);
                }
            };
            if i > 0 {
                visit(k - 1);
            }
            if i + 1 < nx {
                visit(k + 1);
            }
            if j > 0 {
                visit(k - nx);
            }
            if j + 1 < self.ny {
                visit(k + nx);
            }
        }
        (reached, count)
    }
}

/// Refuses a start that the robot cannot drive to from the first one.
fn check_starts_joined(
    env: &Environment,
    grid: &FreeGrid,
    reached: &[bool],
) -> Result<(), Unplayable> {
    let first = &env.start_poses()[0];
    for s in &env.start_poses()[1..] {
        if !grid.start_cell(s.x, s.y).is_some_and(|k| reached[k]) {
            return Err(Unplayable::StartsApart {
                start: first.name.clone(),
                other: s.name.clone(),
            });
        }
    }
    Ok(())
}

/// Refuses a target that the robot's disc comes within reach of from no reached cell.
fn check_targets_reached(
    env: &Environment,
    shapes: &[Shape],
    grid: &FreeGrid,
    reached: &[bool],
    rules: &Rules,
) -> Result<(), Unplayable> {
    let r = env.robot_params().radius;
    let nx = grid.nx;
    for (t, o) in env.objects().iter().enumerate() {
        if o.class != ObjectClass::Attractive {
            continue;
        }
        let sh = &shapes[t];
        let (i0, j0, i1, j1) = grid.cells_near(sh, r + rules.reach + grid.cell);
        let touched = (j0..j1).any(|j| {
            (i0..i1)
                .any(|i| reached[j * nx + i] && sh.disc_gap(grid.centre(i, j), r) <= rules.reach)
        });
        if !touched {
            return Err(Unplayable::Unreachable {
                target: object_label(env, t),
                start: env.start_poses()[0].name.clone(),
            });
        }
    }
    Ok(())
}
