//! Drawing helpers shared by the families: uniform draws from the family file's ranges, shapes
//! built in local coordinates then rotated and placed, and a layout that places objects one by
//! one where they keep the passage rule with everything placed before.

use crate::spec::{Count, Span};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use sinar_world::environment::wall_shapes;
use sinar_world::{CONTACT_EPS, Colour, ObjectClass, ObjectDef, Shape, ShapeDef, StartPose, Vec2};

/// Coordinates are written with two decimals: files stay readable and the check runs on what
/// the file says (the room is parsed back before it is checked).
pub fn round(x: f64) -> f64 {
    let r = (x * 100.0).round() / 100.0;
    if r == 0.0 { 0.0 } else { r }
}

pub fn uniform(rng: &mut ChaCha8Rng, s: Span) -> f64 {
    if s[0] >= s[1] {
        s[0]
    } else {
        rng.random_range(s[0]..=s[1])
    }
}

pub fn count(rng: &mut ChaCha8Rng, s: Count) -> usize {
    rng.random_range(s[0]..=s[1])
}

pub fn chance(rng: &mut ChaCha8Rng, p: f64) -> bool {
    p > 0.0 && rng.random::<f64>() < p
}

/// An axis-aligned or rotated rectangle.
pub fn rectangle(centre: [f64; 2], size: [f64; 2], rotation_deg: f64) -> ShapeDef {
    ShapeDef::Rectangle {
        centre: [round(centre[0]), round(centre[1])],
        size: [round(size[0]), round(size[1])],
        rotation_deg: round(rotation_deg.rem_euclid(360.0)),
    }
}

/// A rectangle from its corners. The corners are snapped to a grid of 0.02, so that the centre
/// and size written with two decimals put its edges back exactly where they were: a rectangle
/// drawn against a wall (the room's sides are multiples of 0.1) stays flush with it.
pub fn aligned(x0: f64, y0: f64, x1: f64, y1: f64) -> ShapeDef {
    let snap = |v: f64| (v * 50.0).round() / 50.0;
    let (x0, x1, y0, y1) = (snap(x0), snap(x1), snap(y0), snap(y1));
    ShapeDef::Rectangle {
        centre: [round((x0 + x1) / 2.0), round((y0 + y1) / 2.0)],
        size: [round(x1 - x0), round(y1 - y0)],
        rotation_deg: 0.0,
    }
}

pub fn disc(centre: [f64; 2], radius: f64) -> ShapeDef {
    ShapeDef::Disc {
        centre: [round(centre[0]), round(centre[1])],
        radius: round(radius),
    }
}

pub fn regular(centre: [f64; 2], radius: f64, sides: usize, rotation_deg: f64) -> ShapeDef {
    ShapeDef::Regular {
        centre: [round(centre[0]), round(centre[1])],
        radius: round(radius),
        sides,
        rotation_deg: round(rotation_deg.rem_euclid(360.0)),
    }
}

/// A polygon given in local coordinates about its centre, rotated and moved to `centre`.
pub fn polygon(local: &[[f64; 2]], centre: [f64; 2], rotation_deg: f64) -> ShapeDef {
    let c = Vec2::new(centre[0], centre[1]);
    ShapeDef::Polygon {
        vertices: local
            .iter()
            .map(|p| {
                let q = c + Vec2::new(p[0], p[1]).rotated_deg(rotation_deg);
                [round(q.x), round(q.y)]
            })
            .collect(),
    }
}

/// The vertices of a U about its centre: the base at −x, the opening towards +x (fig. 5.1,
/// right). `inner` is the opening's width, `depth` the outer length along the arms.
pub fn u_shape(inner: f64, depth: f64, t: f64) -> Vec<[f64; 2]> {
    let outer = inner + 2.0 * t;
    let (cx, cy) = (depth / 2.0, outer / 2.0);
    [
        [0.0, 0.0],
        [depth, 0.0],
        [depth, t],
        [t, t],
        [t, outer - t],
        [depth, outer - t],
        [depth, outer],
        [0.0, outer],
    ]
    .iter()
    .map(|p| [p[0] - cx, p[1] - cy])
    .collect()
}

/// The vertices of an L about its bounding box's centre: legs `a` along +x and `b` along +y
/// from the outer corner (fig. 5.1, left).
pub fn l_shape(a: f64, b: f64, t: f64) -> Vec<[f64; 2]> {
    let (cx, cy) = (a / 2.0, b / 2.0);
    [[0.0, 0.0], [a, 0.0], [a, t], [t, t], [t, b], [0.0, b]]
        .iter()
        .map(|p| [p[0] - cx, p[1] - cy])
        .collect()
}

pub fn obstacle(name: impl Into<String>, shape: ShapeDef) -> ObjectDef {
    ObjectDef {
        name: Some(name.into()),
        shape,
        class: ObjectClass::Repulsive,
        colour: Colour::Named("blue".into()),
        touches_to_capture: 1,
        motion: None,
    }
}

pub fn target(name: impl Into<String>, shape: ShapeDef, touches: u32) -> ObjectDef {
    ObjectDef {
        name: Some(name.into()),
        shape,
        class: ObjectClass::Attractive,
        colour: Colour::Named("yellow".into()),
        touches_to_capture: touches,
        motion: None,
    }
}

pub fn start(name: &str, p: Vec2, heading_deg: f64) -> StartPose {
    StartPose {
        name: name.to_string(),
        x: round(p.x),
        y: round(p.y),
        heading_deg: round(heading_deg.rem_euclid(360.0)),
    }
}

/// What a gap to a wall may be for an object being placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallRule {
    /// At least the passage minimum from every wall.
    Apart,
    /// Closed (touching) or at least the passage minimum, wall by wall.
    FlushOrApart,
}

/// Objects placed so far, with their shapes, in a room of `size`.
pub struct Layout {
    pub size: [f64; 2],
    pub min_passage: f64,
    pub objects: Vec<ObjectDef>,
    pub shapes: Vec<Shape>,
    walls: [Shape; 4],
}

impl Layout {
    pub fn new(size: [f64; 2], min_passage: f64) -> Layout {
        Layout {
            size,
            min_passage,
            objects: Vec::new(),
            shapes: Vec::new(),
            walls: wall_shapes(size),
        }
    }

    fn ok_gap(&self, g: f64, flush: bool) -> bool {
        g >= self.min_passage || (flush && g <= CONTACT_EPS)
    }

    /// Whether `shape` keeps the passage rule with the walls and every placed object; with
    /// `flush_objects` it may also touch them.
    pub fn fits(&self, shape: &Shape, walls: WallRule, flush_objects: bool) -> bool {
        let flush_walls = walls == WallRule::FlushOrApart;
        self.walls
            .iter()
            .all(|w| self.ok_gap(shape.gap(w), flush_walls))
            && self
                .shapes
                .iter()
                .all(|o| self.ok_gap(shape.gap(o), flush_objects))
    }

    /// The smallest gap from `shape` to a placed object.
    pub fn nearest_gap(&self, shape: &Shape, class: ObjectClass) -> f64 {
        self.objects
            .iter()
            .zip(&self.shapes)
            .filter(|(o, _)| o.class == class)
            .map(|(_, s)| shape.gap(s))
            .fold(f64::INFINITY, f64::min)
    }

    pub fn push(&mut self, object: ObjectDef) {
        self.shapes.push(object.shape.to_shape());
        self.objects.push(object);
    }

    /// Tries up to `tries` centres uniform over the room (kept `margin` from its edges) for the
    /// object `make` builds there, and places the first that fits and `accept` agrees to.
    pub fn place(
        &mut self,
        rng: &mut ChaCha8Rng,
        tries: usize,
        margin: f64,
        walls: WallRule,
        mut make: impl FnMut(&mut ChaCha8Rng, [f64; 2]) -> ObjectDef,
        accept: impl Fn(&Layout, &Shape) -> bool,
    ) -> Result<(), String> {
        let [w, h] = self.size;
        for _ in 0..tries {
            let c = [
                uniform(rng, [margin, (w - margin).max(margin)]),
                uniform(rng, [margin, (h - margin).max(margin)]),
            ];
            let o = make(rng, c);
            let s = o.shape.to_shape();
            if self.fits(&s, walls, false) && accept(self, &s) {
                self.push(o);
                return Ok(());
            }
        }
        Err("no room left for an object".into())
    }

    /// A start pose uniform over `[x0, x1] × [y0, y1]` whose disc of `radius` keeps `clearance`
    /// from everything.
    #[allow(clippy::too_many_arguments)]
    pub fn start_in(
        &self,
        rng: &mut ChaCha8Rng,
        name: &str,
        area: [f64; 4],
        radius: f64,
        clearance: f64,
        heading: impl Fn(&mut ChaCha8Rng, Vec2) -> f64,
    ) -> Result<StartPose, String> {
        let [x0, y0, x1, y1] = area;
        let m = radius + clearance + 0.01;
        for _ in 0..400 {
            let p = Vec2::new(
                uniform(rng, [x0.max(m), x1.min(self.size[0] - m).max(x0.max(m))]),
                uniform(rng, [y0.max(m), y1.min(self.size[1] - m).max(y0.max(m))]),
            );
            let p = Vec2::new(round(p.x), round(p.y));
            let clear = self
                .shapes
                .iter()
                .chain(self.walls.iter())
                .all(|s| s.disc_gap(p, radius) >= clearance + 0.01);
            if clear {
                let heading = heading(rng, p);
                return Ok(start(name, p, heading));
            }
        }
        Err(format!("no free place for start {name:?}"))
    }
}
