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
use sinar_world::{Motion, ObjectClass, ObjectDef, StartPose, Vec2};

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
    let [w, h] = size;
    let mut lay = Layout::new(size, s.min_passage);
    let m = s.min_passage;
    let jitter = s.rotation_jitter_deg;
    let axis_rotation = |rng: &mut ChaCha8Rng| {
        90.0 * rng.random_range(0..4) as f64 + uniform(rng, [-jitter, jitter])
    };

    let (t, inner, depth) = (
        uniform(rng, s.thickness),
        uniform(rng, s.u_inner_width),
        uniform(rng, s.u_depth),
    );
    let u = u_shape(inner, depth, t);
    place_apart(&mut lay, rng, m, |rng, c| {
        obstacle("U", polygon(&u, c, axis_rotation(rng)))
    })?;

    let (t, a, b) = (
        uniform(rng, s.thickness),
        uniform(rng, s.corner_leg),
        uniform(rng, s.corner_leg),
    );
    let l = l_shape(a, b, t);
    place_apart(&mut lay, rng, m, |rng, c| {
        obstacle("corner", polygon(&l, c, axis_rotation(rng)))
    })?;

    let n = count(rng, s.obstacles);
    let (mut bars, mut pillars, mut polys, mut barriers) = (0, 0, 0, 0);
    for _ in 0..n {
        match rng.random_range(0..3) {
            0 if chance(rng, s.barrier_probability) => {
                // A barrier standing on a wall, as fig. 3.8's room is read in diverse.toml.
                barriers += 1;
                let name = format!("barrier {barriers}");
                let (len, wid) = (
                    uniform(rng, s.rectangle_length),
                    uniform(rng, s.rectangle_width),
                );
                let wall = rng.random_range(0..4);
                let [w, h] = size;
                lay.place(
                    rng,
                    TRIES,
                    m,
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
                )?;
            }
            0 => {
                bars += 1;
                let name = format!("bar {bars}");
                let (len, wid) = (
                    uniform(rng, s.rectangle_length),
                    uniform(rng, s.rectangle_width),
                );
                place_apart(&mut lay, rng, m, |rng, c| {
                    obstacle(
                        name.clone(),
                        rectangle(c, [len, wid], uniform(rng, [0.0, 180.0])),
                    )
                })?;
            }
            1 => {
                pillars += 1;
                let name = format!("pillar {pillars}");
                let r = uniform(rng, s.disc_radius);
                place_apart(&mut lay, rng, m, |_, c| obstacle(name.clone(), disc(c, r)))?;
            }
            _ => {
                polys += 1;
                let name = format!("polygon {polys}");
                let (r, sides) = (uniform(rng, s.regular_radius), count(rng, s.regular_sides));
                place_apart(&mut lay, rng, m, |rng, c| {
                    obstacle(
                        name.clone(),
                        regular(c, r, sides, uniform(rng, [0.0, 360.0])),
                    )
                })?;
            }
        }
    }

    let k = count(rng, s.targets);
    let gap = s.target_gap;
    for i in 1..=k {
        let side = uniform(rng, s.target_size);
        let name = format!("target {i}");
        lay.place(
            rng,
            TRIES,
            m,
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
    let targets = k;
    let obstacles = lay.objects.len() - targets;
    Ok(Draft {
        size,
        description: format!(
            "Fig. 3.8 drawn from the text: {obstacles} obstacles (a U and a corner among them, fig. 5.1) and {targets} free-standing targets over the inner area, each captured after {} touches; narrow passages between them (ch. 5.3, 6.3).",
            s.touches_to_capture
        ),
        starts: vec![east, nw],
        objects: lay.objects,
        narrow: Some((s.narrow_passages, s.narrow_max)),
    })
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
    let (cols, rows) = (count(rng, s.columns), count(rng, s.rows));
    let tenth = |v: f64| (v * 10.0).round() / 10.0;
    let size = [
        tenth(cols as f64 * uniform(rng, s.cell_width)),
        tenth(rows as f64 * uniform(rng, s.cell_height)),
    ];
    let [w, h] = size;
    let (cw, ch) = (w / cols as f64, h / rows as f64);
    let t = uniform(rng, s.wall_thickness);
    let cell = |i: usize, j: usize| j * cols + i;

    // Edges: vertical ones between (i, j) and (i + 1, j), horizontal ones between (i, j) and
    // (i, j + 1). 0 = wall, 1 = door, 2 = no wall at all.
    let mut vertical = vec![0u8; (cols - 1) * rows];
    let mut horizontal = vec![0u8; cols * (rows - 1)];
    // Randomised depth-first search: long winding corridors, every cell reachable.
    let mut seen = vec![false; cols * rows];
    let mut stack = vec![(rng.random_range(0..cols), rng.random_range(0..rows))];
    seen[cell(stack[0].0, stack[0].1)] = true;
    while let Some(&(i, j)) = stack.last() {
        let mut next = Vec::new();
        if i > 0 && !seen[cell(i - 1, j)] {
            next.push((i - 1, j));
        }
        if i + 1 < cols && !seen[cell(i + 1, j)] {
            next.push((i + 1, j));
        }
        if j > 0 && !seen[cell(i, j - 1)] {
            next.push((i, j - 1));
        }
        if j + 1 < rows && !seen[cell(i, j + 1)] {
            next.push((i, j + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = next[rng.random_range(0..next.len())];
        if a != i {
            vertical[j * (cols - 1) + i.min(a)] = 1;
        } else {
            horizontal[j.min(b) * cols + i] = 1;
        }
        seen[cell(a, b)] = true;
        stack.push((a, b));
    }
    // Extra openings: loops, so that the maze has more than one way between places.
    let extra = count(rng, s.extra_openings);
    for _ in 0..extra {
        let closed: Vec<(bool, usize)> = vertical
            .iter()
            .enumerate()
            .filter(|e| *e.1 == 0)
            .map(|e| (true, e.0))
            .chain(
                horizontal
                    .iter()
                    .enumerate()
                    .filter(|e| *e.1 == 0)
                    .map(|e| (false, e.0)),
            )
            .collect();
        if closed.is_empty() {
            break;
        }
        let (v, k) = closed[rng.random_range(0..closed.len())];
        if v {
            vertical[k] = 1;
        } else {
            horizontal[k] = 1;
        }
    }
    for e in vertical.iter_mut().chain(horizontal.iter_mut()) {
        if *e == 1 && chance(rng, s.removed_wall_probability) {
            *e = 2;
        }
    }

    // Walls: along each inner grid line, the solid intervals, merged.
    let mut lay = Layout::new(size, s.min_passage);
    let door = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| -> (f64, f64) {
        let dw = uniform(rng, s.door_width);
        let a0 = lo + t / 2.0 + s.min_piece;
        let a1 = hi - t / 2.0 - s.min_piece - dw;
        let a = if a1 > a0 {
            uniform(rng, [a0, a1])
        } else {
            (lo + hi - dw) / 2.0
        };
        (a, a + dw)
    };
    let mut walls = 0;
    let mut add_line =
        |lay: &mut Layout, intervals: Vec<(f64, f64)>, vertical_line: bool, at: f64| {
            let mut merged: Vec<(f64, f64)> = Vec::new();
            for (a, b) in intervals {
                match merged.last_mut() {
                    Some(last) if a <= last.1 + 1e-9 => last.1 = last.1.max(b),
                    _ => merged.push((a, b)),
                }
            }
            for (a, b) in merged {
                walls += 1;
                let shape = if vertical_line {
                    aligned(at - t / 2.0, a, at + t / 2.0, b)
                } else {
                    aligned(a, at - t / 2.0, b, at + t / 2.0)
                };
                lay.push(obstacle(format!("wall {walls}"), shape));
            }
        };
    for i in 0..cols - 1 {
        let x = (i + 1) as f64 * cw;
        let mut iv = Vec::new();
        for j in 0..rows {
            let (lo, hi) = (j as f64 * ch, (j + 1) as f64 * ch);
            let (a, b) = ((lo - t / 2.0).max(0.0), (hi + t / 2.0).min(h));
            match vertical[j * (cols - 1) + i] {
                0 => iv.push((a, b)),
                1 => {
                    let (d0, d1) = door(rng, lo, hi);
                    iv.push((a, d0));
                    iv.push((d1, b));
                }
                _ => {}
            }
        }
        add_line(&mut lay, iv, true, x);
    }
    for j in 0..rows - 1 {
        let y = (j + 1) as f64 * ch;
        let mut iv = Vec::new();
        for i in 0..cols {
            let (lo, hi) = (i as f64 * cw, (i + 1) as f64 * cw);
            let (a, b) = ((lo - t / 2.0).max(0.0), (hi + t / 2.0).min(w));
            match horizontal[j * cols + i] {
                0 => iv.push((a, b)),
                1 => {
                    let (d0, d1) = door(rng, lo, hi);
                    iv.push((a, d0));
                    iv.push((d1, b));
                }
                _ => {}
            }
        }
        add_line(&mut lay, iv, false, y);
    }

    // Distances between cells through the maze (breadth first).
    let open = |a: (usize, usize), b: (usize, usize)| -> bool {
        if a.1 == b.1 {
            vertical[a.1 * (cols - 1) + a.0.min(b.0)] != 0
        } else {
            horizontal[a.1.min(b.1) * cols + a.0] != 0
        }
    };
    let distances = |from: usize| -> Vec<usize> {
        let mut d = vec![usize::MAX; cols * rows];
        d[from] = 0;
        let mut queue = std::collections::VecDeque::from([from]);
        while let Some(k) = queue.pop_front() {
            let (i, j) = (k % cols, k / cols);
            let mut n = Vec::new();
            if i > 0 {
                n.push((i - 1, j));
            }
            if i + 1 < cols {
                n.push((i + 1, j));
            }
            if j > 0 {
                n.push((i, j - 1));
            }
            if j + 1 < rows {
                n.push((i, j + 1));
            }
            for (a, b) in n {
                let k2 = cell(a, b);
                if open((i, j), (a, b)) && d[k2] == usize::MAX {
                    d[k2] = d[k] + 1;
                    queue.push_back(k2);
                }
            }
        }
        d
    };

    // Pillars: "particular places" inside some cells.
    let pillars = count(rng, s.pillars);
    for p in 1..=pillars {
        let r = uniform(rng, s.pillar_radius);
        let name = format!("pillar {p}");
        let sides = rng.random_range(0..5usize);
        place_apart(&mut lay, rng, s.min_passage, |rng, c| match sides {
            0 | 1 => obstacle(name.clone(), disc(c, r)),
            2 => obstacle(name.clone(), rectangle(c, [2.0 * r, 1.4 * r], 0.0)),
            n => obstacle(
                name.clone(),
                regular(c, r, n + 2, uniform(rng, [0.0, 360.0])),
            ),
        })?;
    }

    // The start in a random cell; targets by farthest-point choice over maze distances, ties
    // broken by a shuffled order.
    let start_cell = rng.random_range(0..cols * rows);
    let k = count(rng, s.targets);
    let mut order: Vec<usize> = (0..cols * rows).filter(|&c| c != start_cell).collect();
    order.shuffle(rng);
    let table: Vec<Vec<usize>> = (0..cols * rows).map(distances).collect();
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
    let mut centres = Vec::new();
    for (n, &c) in chosen.iter().enumerate() {
        let (i, j) = ((c % cols) as f64, (c / cols) as f64);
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
    for a in 0..centres.len() {
        for b in a + 1..centres.len() {
            let d = (centres[a] - centres[b]).length();
            if d < s.target_separation {
                return Err(format!(
                    "targets {} and {} are only {d:.1} apart",
                    a + 1,
                    b + 1
                ));
            }
        }
    }
    let (i, j) = ((start_cell % cols) as f64, (start_cell / cols) as f64);
    let area = [i * cw, j * ch, (i + 1.0) * cw, (j + 1.0) * ch];
    let start = lay.start_in(rng, "start", area, radius(), s.start_clearance, |rng, _| {
        uniform(rng, [0.0, 360.0])
    })?;
    Ok(Draft {
        size,
        description: format!(
            "Ch. 6.4 drawn from the text: a {cols} x {rows} maze of places and passages (a random spanning tree, {extra} extra openings), {k} targets far from each other, one start pose."
        ),
        starts: vec![start],
        objects: lay.objects,
        narrow: None,
    })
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
    let [w, h] = size;
    let x = wl + t / 2.0;
    let p = uniform(rng, s.passage_width);
    let pc = uniform(rng, s.passage_centre) * h;
    let (lo, hi) = (pc - p / 2.0, pc + p / 2.0);
    if lo < s.min_passage || hi > h - s.min_passage {
        return Err("the passage does not fit the divider".into());
    }
    let len = uniform(rng, s.obstacle_length);
    let mut lay = Layout::new(size, s.min_passage);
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

/// Ch. 6.6: a central obstacle and arms towards the walls, seven targets in special places
/// (room corners, against walls, along arms), four starts, one per quadrant.
pub fn multi(s: &MultiSpec, rng: &mut ChaCha8Rng) -> Result<Draft, String> {
    let size = size_of(rng, s.width, s.height);
    let [w, h] = size;
    let m = s.min_passage;
    let mut lay = Layout::new(size, m);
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
    // Arms along the axes: west, east, south, north.
    let mut dirs = [0usize, 1, 2, 3];
    dirs.shuffle(rng);
    let arms = count(rng, s.arms);
    let names = ["west arm", "east arm", "south arm", "north arm"];
    let mut arm_sides: Vec<(usize, [f64; 4])> = Vec::new();
    for &d in &dirs[..arms] {
        let (th, gap) = (uniform(rng, s.arm_thickness), uniform(rng, s.arm_gap));
        let mut len = uniform(rng, s.arm_length);
        let inner = cr + gap;
        // Out to the wall when the end would leave too narrow a gap.
        let room_left = match d {
            0 => c[0] - inner,
            1 => w - c[0] - inner,
            2 => c[1] - inner,
            _ => h - c[1] - inner,
        };
        if room_left < 2.0 * m {
            return Err(format!("no room for the {}", names[d]));
        }
        if room_left - len < m {
            len = room_left;
        }
        let (a, b) = (inner, inner + len);
        let r = match d {
            0 => [c[0] - b, c[1] - th / 2.0, c[0] - a, c[1] + th / 2.0],
            1 => [c[0] + a, c[1] - th / 2.0, c[0] + b, c[1] + th / 2.0],
            2 => [c[0] - th / 2.0, c[1] - b, c[0] + th / 2.0, c[1] - a],
            _ => [c[0] - th / 2.0, c[1] + a, c[0] + th / 2.0, c[1] + b],
        };
        let o = obstacle(names[d], aligned(r[0], r[1], r[2], r[3]));
        if !lay.fits(&o.shape.to_shape(), WallRule::FlushOrApart, false) {
            return Err(format!("the {} does not fit", names[d]));
        }
        lay.push(o);
        arm_sides.push((d, r));
    }
    let extra = count(rng, s.extra_obstacles);
    for e in 1..=extra {
        let r = uniform(rng, s.extra_radius);
        let name = format!("block {e}");
        let kind = rng.random_range(0..3);
        place_apart(&mut lay, rng, m, |rng, c| match kind {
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

    // Special places: the room's corners, the middle stretch of each wall, both sides of each arm.
    enum Place {
        Corner(usize),
        Wall(usize),
        Arm(usize, bool),
    }
    let corners = count(rng, s.corner_targets).min(s.targets);
    let mut corner_ids = [0usize, 1, 2, 3];
    corner_ids.shuffle(rng);
    let mut others: Vec<Place> = (0..4).map(Place::Wall).collect();
    for k in 0..arm_sides.len() {
        others.push(Place::Arm(k, false));
        others.push(Place::Arm(k, true));
    }
    others.shuffle(rng);
    let mut places: Vec<Place> = corner_ids[..corners]
        .iter()
        .map(|&k| Place::Corner(k))
        .collect();
    places.extend(others);
    let corner_names = ["south-west", "south-east", "north-east", "north-west"];
    let wall_names = ["south wall", "east wall", "north wall", "west wall"];
    let mut placed = 0;
    for place in places {
        if placed == s.targets {
            break;
        }
        let (len, d) = (uniform(rng, s.target_length), uniform(rng, s.target_depth));
        let (name, shape) = match place {
            Place::Corner(k) => {
                let (x0, y0) = (
                    if k == 1 || k == 2 { w - len } else { 0.0 },
                    if k >= 2 { h - d } else { 0.0 },
                );
                (
                    format!("{} target", corner_names[k]),
                    aligned(x0, y0, x0 + len, y0 + d),
                )
            }
            Place::Wall(k) => {
                let f = uniform(rng, [0.2, 0.8]);
                let shape = match k {
                    0 => aligned(f * w - len / 2.0, 0.0, f * w + len / 2.0, d),
                    1 => aligned(w - d, f * h - len / 2.0, w, f * h + len / 2.0),
                    2 => aligned(f * w - len / 2.0, h - d, f * w + len / 2.0, h),
                    _ => aligned(0.0, f * h - len / 2.0, d, f * h + len / 2.0),
                };
                (format!("{} target", wall_names[k]), shape)
            }
            Place::Arm(k, upper) => {
                let (dir, r) = arm_sides[k];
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
                (format!("{} target ({side} side)", names[dir]), shape)
            }
        };
        let o = target(name, shape, 1);
        let sh = o.shape.to_shape();
        if lay.fits(&sh, WallRule::FlushOrApart, true)
            && lay.nearest_gap(&sh, ObjectClass::Attractive) >= m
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
    let goal = Vec2::new(c[0], c[1]);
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
    Ok(Draft {
        size,
        description: format!(
            "Ch. 6.6 drawn from the text: a central obstacle with {arms} arms and {extra} blocks, {} targets in special places (room corners, walls, along the arms), four start poses.",
            s.targets
        ),
        starts,
        objects: lay.objects,
        narrow: None,
    })
}
