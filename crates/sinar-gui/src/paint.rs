//! Drawing the world: the room, objects, robots, trajectories and contact marks, in the thesis's
//! colours (ch. 3.6): black trajectory, blue obstacles, yellow targets, green robots, green
//! circles at repulsive contacts and red circles at attractive ones.

use egui::{Color32, Mesh, Painter, Pos2, Rect, Shape, Stroke, pos2};
use sinar_world::{Shape as WShape, Vec2};

/// World ↔ screen mapping of the last drawn frame (y up in the world, down on screen).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewTransform {
    /// Screen position of world (0, 0).
    pub origin: Pos2,
    /// Screen points per world unit.
    pub scale: f32,
}

impl Default for ViewTransform {
    fn default() -> Self {
        Self {
            origin: pos2(0.0, 0.0),
            scale: 1.0,
        }
    }
}

impl ViewTransform {
    /// Fits a room of `size` in `rect` with a margin of `margin` world units.
    pub fn fit(rect: Rect, size: [f64; 2], margin: f64) -> Self {
        let (w, h) = (
            (size[0] + 2.0 * margin) as f32,
            (size[1] + 2.0 * margin) as f32,
        );
        let scale = (rect.width() / w).min(rect.height() / h).max(0.01);
        let used = egui::vec2(size[0] as f32 * scale, size[1] as f32 * scale);
        let min = rect.center() - used / 2.0;
        // On whole points: when the layout shifts the view (a panel grows), the world moves by
        // whole pixels and the trail layer is moved rather than repainted.
        Self {
            origin: pos2(min.x.round(), (min.y + used.y).round()),
            scale,
        }
    }

    /// A world point on the screen.
    pub fn to_screen(&self, p: Vec2) -> Pos2 {
        pos2(
            self.origin.x + p.x as f32 * self.scale,
            self.origin.y - p.y as f32 * self.scale,
        )
    }

    /// A screen point in the world.
    pub fn to_world(&self, p: Pos2) -> Vec2 {
        Vec2::new(
            ((p.x - self.origin.x) / self.scale) as f64,
            ((self.origin.y - p.y) / self.scale) as f64,
        )
    }
}

/// The colour of a hue, as the thesis's pictures show objects.
pub fn hue_colour(hue_deg: f64) -> Color32 {
    let h = (hue_deg / 360.0).rem_euclid(1.0) as f32;
    egui::ecolor::Hsva::new(h, 0.85, 0.95, 1.0).into()
}

/// The trajectories' colour.
pub const TRAJECTORY: Color32 = Color32::BLACK;
/// The robots' colour.
pub const ROBOT: Color32 = Color32::from_rgb(20, 170, 40);
/// Repulsive contact marks (the thesis's green circles).
pub const REPULSIVE_MARK: Color32 = Color32::from_rgb(0, 160, 0);
/// Attractive contact marks (the thesis's red circles).
pub const ATTRACTIVE_MARK: Color32 = Color32::from_rgb(220, 0, 0);
/// The blue of obstacles.
pub const OBSTACLE_BLUE: Color32 = Color32::from_rgb(40, 60, 220);
/// Learning-evolution colours: repulsive blue, attractive yellow, monotony red.
pub const EVOLUTION_REPULSIVE: Color32 = Color32::from_rgb(30, 60, 230);
/// Attractive contacts in the learning-evolution plot.
pub const EVOLUTION_ATTRACTIVE: Color32 = Color32::from_rgb(225, 190, 0);
/// Monotonies in the learning-evolution plot.
pub const EVOLUTION_MONOTONY: Color32 = Color32::from_rgb(220, 0, 0);

/// Fills `outer` except `inner` (up to four bands), so that the pixels under `inner` are not
/// painted twice.
pub fn fill_around(painter: &Painter, outer: Rect, inner: Rect, fill: Color32) {
    let inner = inner.intersect(outer);
    if !inner.is_positive() {
        painter.rect_filled(outer, 0.0, fill);
        return;
    }
    for band in [
        Rect::from_min_max(outer.min, pos2(outer.max.x, inner.min.y)),
        Rect::from_min_max(pos2(outer.min.x, inner.max.y), outer.max),
        Rect::from_min_max(
            pos2(outer.min.x, inner.min.y),
            pos2(inner.min.x, inner.max.y),
        ),
        Rect::from_min_max(
            pos2(inner.max.x, inner.min.y),
            pos2(outer.max.x, inner.max.y),
        ),
    ] {
        if band.is_positive() {
            painter.rect_filled(band, 0.0, fill);
        }
    }
}

/// Paints a world shape, filled (with `fill`) and outlined.
pub fn paint_shape(
    painter: &Painter,
    t: &ViewTransform,
    shape: &WShape,
    fill: Color32,
    stroke: Stroke,
) {
    match shape {
        WShape::Disc { centre, radius } => {
            painter.circle(t.to_screen(*centre), *radius as f32 * t.scale, fill, stroke);
        }
        WShape::Polygon { vertices } => {
            let pts: Vec<Pos2> = vertices.iter().map(|&v| t.to_screen(v)).collect();
            paint_polygon(painter, &pts, fill, stroke);
        }
    }
}

/// Fills a simple polygon (convex or not) by ear clipping, then outlines it.
pub fn paint_polygon(painter: &Painter, pts: &[Pos2], fill: Color32, stroke: Stroke) {
    if pts.len() < 3 {
        return;
    }
    if fill != Color32::TRANSPARENT {
        let mut mesh = Mesh::default();
        for &p in pts {
            mesh.colored_vertex(p, fill);
        }
        for [a, b, c] in triangulate(pts) {
            mesh.add_triangle(a, b, c);
        }
        painter.add(Shape::mesh(mesh));
    }
    if stroke.width > 0.0 {
        painter.add(Shape::closed_line(pts.to_vec(), stroke));
    }
}

/// Ear-clipping triangulation of a simple polygon (either winding).
pub fn triangulate(pts: &[Pos2]) -> Vec<[u32; 3]> {
    let n = pts.len();
    let area: f32 = (0..n)
        .map(|i| {
            let (p, q) = (pts[i], pts[(i + 1) % n]);
            p.x * q.y - q.x * p.y
        })
        .sum();
    // Screen y is down: work in a consistent orientation by the sign of the area.
    let sign = if area >= 0.0 { 1.0 } else { -1.0 };
    let cross =
        |a: Pos2, b: Pos2, c: Pos2| ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) * sign;
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n.saturating_sub(2));
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * n {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (pts[ia], pts[ib], pts[ic]);
            if cross(a, b, c) <= 0.0 {
                continue;
            }
            let inside = idx.iter().any(|&j| {
                j != ia
                    && j != ib
                    && j != ic
                    && cross(a, b, pts[j]) >= 0.0
                    && cross(b, c, pts[j]) >= 0.0
                    && cross(c, a, pts[j]) >= 0.0
            });
            if !inside {
                out.push([ia as u32, ib as u32, ic as u32]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            break;
        }
    }
    if idx.len() >= 3 {
        // Fan out whatever is left (degenerate input).
        for k in 1..idx.len() - 1 {
            out.push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
        }
    }
    out
}

/// A robot: a green disc whose front half is filled (the thesis's green semicircle).
pub fn paint_robot(
    painter: &Painter,
    t: &ViewTransform,
    x: f64,
    y: f64,
    heading: f64,
    radius: f64,
    highlight: bool,
) {
    let c = t.to_screen(Vec2::new(x, y));
    let r = radius as f32 * t.scale;
    painter.circle(
        c,
        r,
        Color32::from_rgb(200, 240, 200),
        Stroke::new(1.0, ROBOT),
    );
    let mut half = Vec::with_capacity(18);
    for k in 0..=16 {
        let a = heading - 90.0 + 180.0 * k as f64 / 16.0;
        half.push(t.to_screen(Vec2::new(x, y) + Vec2::from_angle_deg(a) * radius));
    }
    paint_polygon(painter, &half, ROBOT, Stroke::NONE);
    if highlight {
        painter.circle_stroke(c, r + 3.0, Stroke::new(1.5, Color32::from_rgb(255, 120, 0)));
    }
}

/// The tag over a robot driven by a remote controller: "remote", in red once it went away.
pub fn paint_remote_label(
    painter: &Painter,
    t: &ViewTransform,
    centre: Vec2,
    radius: f64,
    connected: bool,
) {
    let (text, colour) = if connected {
        ("remote", Color32::from_rgb(0, 90, 160))
    } else {
        ("remote: disconnected", Color32::from_rgb(200, 0, 0))
    };
    paint_tag(painter, t, centre, radius, text, colour, 0);
}

/// A tag over a robot, `row` lines up from just above it, on a white plate to stay legible
/// over the trajectories.
pub fn paint_tag(
    painter: &Painter,
    t: &ViewTransform,
    centre: Vec2,
    radius: f64,
    text: &str,
    colour: Color32,
    row: usize,
) {
    let up = radius as f32 * t.scale + 4.0 + 16.0 * row as f32;
    let at = t.to_screen(centre) - egui::vec2(0.0, up);
    let galley = painter.layout_no_wrap(text.into(), egui::FontId::proportional(12.0), colour);
    let rect = egui::Align2::CENTER_BOTTOM.anchor_size(at, galley.size());
    painter.rect_filled(
        rect.expand(1.0),
        2.0,
        Color32::from_rgba_unmultiplied(255, 255, 255, 220),
    );
    painter.galley(rect.min, galley, colour);
}

/// The colour of what a message is about (an object refused a move, a robot in the way...).
pub const PROBLEM: Color32 = Color32::from_rgb(230, 0, 40);

/// Rings a shape in [`PROBLEM`]'s colour, a few points outside its outline.
pub fn paint_problem_shape(painter: &Painter, t: &ViewTransform, shape: &WShape) {
    let stroke = Stroke::new(3.0, PROBLEM);
    match shape {
        WShape::Disc { centre, radius } => {
            painter.circle_stroke(t.to_screen(*centre), *radius as f32 * t.scale + 3.0, stroke);
        }
        WShape::Polygon { vertices } => {
            let pts: Vec<Pos2> = vertices.iter().map(|&v| t.to_screen(v)).collect();
            painter.add(Shape::closed_line(pts, stroke));
        }
    }
}

/// Rings a robot of `radius` at `centre` in [`PROBLEM`]'s colour.
pub fn paint_problem_robot(painter: &Painter, t: &ViewTransform, centre: Vec2, radius: f64) {
    let r = radius as f32 * t.scale + 5.0;
    painter.circle_stroke(t.to_screen(centre), r, Stroke::new(3.0, PROBLEM));
}
