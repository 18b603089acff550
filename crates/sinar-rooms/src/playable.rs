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
    let r = env.robot_params().radius;
    let shapes: Vec<Shape> = env.objects().iter().map(|o| o.shape.to_shape()).collect();
    let walls = env.wall_shapes();
    let [w, h] = env.size();

    // Starts.
    if env.start_poses().is_empty() {
        return Err(Unplayable::NoStart);
    }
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

    // Passages.
    let all_gaps = gaps(env);
    if let Some(g) = all_gaps
        .iter()
        .find(|g| g.gap > CONTACT_EPS && g.gap < rules.min_passage)
    {
        return Err(Unplayable::NarrowGap {
            a: g.a.clone(),
            b: g.b.clone(),
            gap: g.gap,
            min: rules.min_passage,
        });
    }

    // Reachability.
    let cell = rules.cell.min(1.0);
    let nx = (w / cell).ceil() as usize;
    let ny = (h / cell).ceil() as usize;
    let need = r + cell / 2.0;
    let centre = |i: usize, j: usize| Vec2::new((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
    let mut free = vec![true; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            let p = centre(i, j);
            if env.has_walls() && (p.x < need || p.y < need || p.x > w - need || p.y > h - need) {
                free[j * nx + i] = false;
            }
        }
    }
    let cells_near = |sh: &Shape, margin: f64| {
        let b = sh.aabb();
        let i0 = ((b.min.x - margin) / cell).floor().max(0.0) as usize;
        let j0 = ((b.min.y - margin) / cell).floor().max(0.0) as usize;
        let i1 = (((b.max.x + margin) / cell).ceil().max(0.0) as usize).min(nx);
        let j1 = (((b.max.y + margin) / cell).ceil().max(0.0) as usize).min(ny);
        (i0.min(nx), j0.min(ny), i1, j1)
    };
    for sh in &shapes {
        let (i0, j0, i1, j1) = cells_near(sh, need);
        for j in j0..j1 {
            for i in i0..i1 {
                if free[j * nx + i] && sh.signed_distance(centre(i, j)) < need {
                    free[j * nx + i] = false;
                }
            }
        }
    }
    let cell_of = |x: f64, y: f64| {
        let i = ((x / cell).floor().max(0.0) as usize).min(nx - 1);
        let j = ((y / cell).floor().max(0.0) as usize).min(ny - 1);
        (i, j)
    };
    // The free cell nearest a start (a start with its clearance has one within a cell).
    let start_cell = |x: f64, y: f64| -> Option<usize> {
        let (ci, cj) = cell_of(x, y);
        let mut best: Option<(f64, usize)> = None;
        for j in cj.saturating_sub(2)..(cj + 3).min(ny) {
            for i in ci.saturating_sub(2)..(ci + 3).min(nx) {
                let d = (centre(i, j) - Vec2::new(x, y)).length_sq();
                if free[j * nx + i] && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, j * nx + i));
                }
            }
        }
        best.map(|(_, k)| k)
    };
    let first = &env.start_poses()[0];
    let Some(seed) = start_cell(first.x, first.y) else {
        return Err(Unplayable::StartBlocked {
            start: first.name.clone(),
            what: "the reachability grid (no free cell near it)".into(),
            gap: 0.0,
            need: rules.start_clearance,
        });
    };
    let mut reached = vec![false; nx * ny];
    let mut stack = vec![seed];
    reached[seed] = true;
    let mut count = 0usize;
    while let Some(k) = stack.pop() {
        count += 1;
        let (i, j) = (k % nx, k / nx);
        let mut visit = |k2: usize| {
            if free[k2] && !reached[k2] {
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
        if j + 1 < ny {
            visit(k + nx);
        }
    }
    for s in &env.start_poses()[1..] {
        if !start_cell(s.x, s.y).is_some_and(|k| reached[k]) {
            return Err(Unplayable::StartsApart {
                start: first.name.clone(),
                other: s.name.clone(),
            });
        }
    }
    for (t, o) in env.objects().iter().enumerate() {
        if o.class != ObjectClass::Attractive {
            continue;
        }
        let sh = &shapes[t];
        let (i0, j0, i1, j1) = cells_near(sh, r + rules.reach + cell);
        let touched = (j0..j1).any(|j| {
            (i0..i1).any(|i| reached[j * nx + i] && sh.disc_gap(centre(i, j), r) <= rules.reach)
        });
        if !touched {
            return Err(Unplayable::Unreachable {
                target: object_label(env, t),
                start: first.name.clone(),
            });
        }
    }
    Ok(Playability {
        gaps: all_gaps,
        reachable_cells: count,
        cells: nx * ny,
    })
}
