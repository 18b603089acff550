//! The trajectories and contact marks of the live run as one cached raster layer.
//!
//! A long run leaves tens of thousands of trajectory points and contact marks. Drawn as egui
//! shapes they were re-tessellated every frame (300,000 vertices after 100,000 iterations of
//! the diverse environment, 11 ms of tessellation, and far more than that for a software
//! rasteriser to set up). Here they are rasterised once, anti-aliased, into an image at the
//! screen's pixel resolution; each frame draws only what is new (the trail's last segments, the
//! new marks), uploads only the rectangles that changed, and the world view draws the layer
//! as a single textured quad. The layer is opaque: it is also the room's white floor, drawn
//! below the objects (trajectories and marks are robot centres, which never lie within an
//! object's robot radius, so nothing is hidden that was visible), so the room's pixels are
//! painted once rather than twice. A new run is drawn at once (its histories are short). When
//! the view's scale, size or place on the pixel grid changes (a zoom, a pan, a resize) or a
//! history is rewritten (Clear trails, a trail length), the layer is drawn anew behind the
//! one shown, at most [`REDRAW_PIXELS_PER_FRAME`] pixels a frame, and the one shown stands in
//! meanwhile, scaled and moved to the new view (coarse while the view moves, then refined):
//! a zoom on a long run no longer stalls a frame for the whole redraw. A trail halved at its
//! cap is a subset of what is drawn and needs nothing, and a layout shift by whole pixels just
//! moves the quad.
//!
//! The rasteriser is a few lines of its own (`Canvas`): line segments and rings with a
//! one-pixel coverage ramp, the trajectory composited by "darken" (its joints and crossings do
//! not pile up), written straight into egui's pixel type. A full redraw of 40,000 trail points
//! and 5,000 marks takes milliseconds, where a general 2D library's per-span pipeline took half
//! a second.

use crate::paint::{self, ViewTransform};
use crate::robot_history::RobotHistory;
use crate::sim::Sim;
use egui::{Color32, ColorImage, Rect, TextureHandle, TextureOptions, pos2};
use sinar_world::Vec2;

/// The largest layer side in pixels (the smallest maximum texture size GL guarantees is larger).
const MAX_SIDE: u32 = 4096;

/// What the pixels depend on: if any of it changes, the layer is repainted from scratch. Where
/// the layer is drawn is not part of it: a layout shift by whole pixels just moves the quad.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Geometry {
    size: [u32; 2],
    /// The view transform in pixels.
    transform: [f32; 3],
    ppp: f32,
    mark_radius: f32,
    sim: u64,
}

/// What of one robot's histories is in the pixmap.
#[derive(Clone, Copy, Debug, Default)]
struct Drawn {
    trail_generation: u64,
    trail_halvings: u64,
    trail_points: usize,
    marks_pushed: u64,
}

/// An integer pixel rectangle, `[x0, y0, x1, y1)`.
type PixelRect = [u32; 4];

/// Pixels a frame may rasterise while the layer is drawn anew behind the one shown: a zoom or
/// a pan on a long run costs a frame no more than that, however many points the trails hold.
/// A pixel looked at costs about 20 ns (a release build, one core of the 2-core development
/// machine, measured with `--frame-stats` under a zoom), so this is about 10 ms a frame: with
/// the display's share under llvmpipe, a frame of a zoom stays under 50 ms.
pub const REDRAW_PIXELS_PER_FRAME: u64 = 500_000;

/// A pixmap of the histories in one geometry, and how much of them is in it.
struct Drawing {
    pixmap: Canvas,
    geometry: Geometry,
    drawn: Vec<Drawn>,
}

impl Drawing {
    /// A white pixmap of `geometry`, nothing of `sim`'s histories drawn yet.
    fn new(sim: &Sim, geometry: Geometry) -> Self {
        let [w, h] = geometry.size;
        let drawn = sim
            .robots
            .iter()
            .map(|r| Drawn {
                trail_halvings: r.trail_halvings,
                ..Drawn::default()
            })
            .collect();
        Self {
            pixmap: Canvas::new(w, h),
            geometry,
            drawn,
        }
    }

    /// Whether `sim`'s histories lost what is drawn (cleared, cut to a length, another run).
    fn rewritten(&self, sim: &Sim) -> bool {
        self.geometry.sim != sim.id()
            || self.drawn.len() != sim.robots.len()
            || sim.robots.iter().zip(&self.drawn).any(|(r, d)| {
                r.trail_generation != d.trail_generation || r.trail.len() < d.trail_points
            })
    }

    /// A trail halved at its cap keeps the points at odd indices, all of them on the path
    /// already drawn: of `n` points drawn, the first `n / 2` are left, and drawing goes on from
    /// there (no repaint, which would stall a frame on a long run).
    fn follow_halvings(&mut self, sim: &Sim) {
        for (r, d) in sim.robots.iter().zip(&mut self.drawn) {
            while d.trail_halvings < r.trail_halvings {
                d.trail_points /= 2;
                d.trail_halvings += 1;
            }
        }
    }

    /// Draws what is new in `sim`'s histories until `work` (pixels looked at, added to) reaches
    /// `limit`; the rectangles touched.
    fn draw(&mut self, sim: &Sim, work: &mut u64, limit: u64) -> Vec<PixelRect> {
        let pen = Pen::new(self.geometry);
        let mut budget = Budget { work, limit };
        let mut touched = Touched::default();
        for (robot, drawn) in sim.robots.iter().zip(&mut self.drawn) {
            pen.update(&mut self.pixmap, robot, drawn, &mut budget, &mut touched);
        }
        touched.finish(self.pixmap.width, self.pixmap.height)
    }

    /// Whether everything of `sim`'s histories is drawn.
    fn complete(&self, sim: &Sim) -> bool {
        sim.robots.iter().zip(&self.drawn).all(|(r, d)| {
            (r.trail.len() < 2 || d.trail_points >= r.trail.len())
                && d.marks_pushed >= r.marks_pushed
        })
    }
}

/// The cached trajectory-and-marks layer of the world view.
#[derive(Default)]
pub struct TrailLayer {
    /// What the texture holds.
    shown: Option<Drawing>,
    /// The layer being drawn anew for the view's new geometry (a zoom, a pan, a resize) or
    /// for histories rewritten, a budget a frame, while the one shown stands in for it.
    redraw: Option<Drawing>,
    texture: Option<TextureHandle>,
    /// Layers begun from scratch so far, at once or a budget a frame (tests check that
    /// incremental frames stay incremental).
    pub full_repaints: u64,
    /// How long the last layer drawn at once took (painting and converting the whole pixmap).
    pub last_full_repaint: std::time::Duration,
    /// Pixels uploaded in the last frame.
    pub uploaded_pixels: usize,
    /// Pixels rasterised in the last frame.
    pub rasterised_pixels: u64,
}

impl TrailLayer {
    /// Brings the layer up to date with `sim` and draws it: the room's floor with the
    /// trajectories and marks (below the objects and the robots). A new run is drawn at once
    /// (its histories are short); a new view of the same run is drawn a budget a frame, the
    /// layer shown meanwhile scaled and moved to the new view.
    pub fn paint(
        &mut self,
        ctx: &egui::Context,
        painter: &egui::Painter,
        t: &ViewTransform,
        room: Rect,
        mark_radius: f32,
        sim: &Sim,
    ) {
        self.uploaded_pixels = 0;
        self.rasterised_pixels = 0;
        let ppp = ctx.pixels_per_point();
        let area = room.intersect(painter.clip_rect());
        let Some(placed) = Placed::on_pixels(area, t, ppp, mark_radius, sim.id()) else {
            return;
        };
        for d in self.shown.iter_mut().chain(self.redraw.iter_mut()) {
            d.follow_halvings(sim);
        }
        match &self.shown {
            Some(shown) if shown.geometry.sim == sim.id() && self.texture.is_some() => {
                self.bring_up_to_date(sim, placed.geometry);
            }
            _ => self.draw_at_once(ctx, sim, placed.geometry),
        }
        self.draw_texture(painter, t, &placed, area);
    }

    /// A new run, or the first frame: the layer drawn whole now.
    fn draw_at_once(&mut self, ctx: &egui::Context, sim: &Sim, geometry: Geometry) {
        let started = web_time::Instant::now();
        self.full_repaints += 1;
        self.redraw = None;
        let mut drawing = Drawing::new(sim, geometry);
        drawing.draw(sim, &mut self.rasterised_pixels, u64::MAX);
        self.shown = Some(drawing);
        self.upload_all(ctx);
        self.last_full_repaint = started.elapsed();
    }

    /// The layer shown, extended with what is new; or, if it is of another geometry or its
    /// histories were rewritten, the layer drawn anew, a budget a frame, shown once complete.
    fn bring_up_to_date(&mut self, sim: &Sim, geometry: Geometry) {
        let Some(shown) = &mut self.shown else {
            return;
        };
        let stale = shown.geometry != geometry || shown.rewritten(sim);
        if !stale {
            self.redraw = None;
            let dirty = shown.draw(sim, &mut self.rasterised_pixels, u64::MAX);
            self.upload_changes(dirty);
            return;
        }
        let restart = self
            .redraw
            .as_ref()
            .is_none_or(|r| r.geometry != geometry || r.rewritten(sim));
        if restart {
            self.full_repaints += 1;
            self.redraw = Some(Drawing::new(sim, geometry));
        }
        let Some(redraw) = &mut self.redraw else {
            return;
        };
        redraw.draw(sim, &mut self.rasterised_pixels, REDRAW_PIXELS_PER_FRAME);
        if redraw.complete(sim) {
            self.shown = self.redraw.take();
            self.replace_texture();
        } else if !shown.rewritten(sim) {
            // The layer standing in keeps up with the robots meanwhile (cheap: what is new).
            let dirty = shown.draw(sim, &mut self.rasterised_pixels, u64::MAX);
            self.upload_changes(dirty);
        }
    }

    /// The texture where the view shows it: in place, or, while a new one is drawn, the one
    /// shown scaled and moved to the new view over the bare floor.
    fn draw_texture(
        &self,
        painter: &egui::Painter,
        t: &ViewTransform,
        placed: &Placed,
        area: Rect,
    ) {
        let (Some(texture), Some(shown)) = (&self.texture, &self.shown) else {
            return;
        };
        if shown.geometry == placed.geometry {
            painter.image(texture.id(), placed.rect, FULL_UV, Color32::WHITE);
            return;
        }
        painter.rect_filled(area, 0.0, Color32::WHITE);
        let stand_in = stand_in_rect(shown.geometry, t);
        painter
            .with_clip_rect(area)
            .image(texture.id(), stand_in, FULL_UV, Color32::WHITE);
    }

    /// Uploads the whole pixmap shown as a new texture.
    fn upload_all(&mut self, ctx: &egui::Context) {
        let Some(shown) = &self.shown else {
            return;
        };
        let [w, h] = shown.geometry.size;
        self.uploaded_pixels = (w * h) as usize;
        let all = region(&shown.pixmap, [0, 0, w, h]);
        match &mut self.texture {
            Some(texture) => texture.set(all, OPTIONS),
            None => self.texture = Some(ctx.load_texture("trail layer", all, OPTIONS)),
        }
    }

    /// The texture takes the pixmap shown (a redraw just completed).
    fn replace_texture(&mut self) {
        let (Some(shown), Some(texture)) = (&self.shown, &mut self.texture) else {
            return;
        };
        let [w, h] = shown.geometry.size;
        self.uploaded_pixels = (w * h) as usize;
        texture.set(region(&shown.pixmap, [0, 0, w, h]), OPTIONS);
    }

    /// Uploads the rectangles that changed.
    fn upload_changes(&mut self, dirty: Vec<PixelRect>) {
        let (Some(shown), Some(texture)) = (&self.shown, &mut self.texture) else {
            return;
        };
        // Overlapping rectangles are uploaded as they are (the overlaps are a pad wide): merged,
        // a path's chain of them would become its whole bounding box again.
        let rects = if dirty.len() > MAX_UPLOADS {
            merge(dirty)
        } else {
            dirty
        };
        for r in rects {
            self.uploaded_pixels += ((r[2] - r[0]) * (r[3] - r[1])) as usize;
            let pixels = region(&shown.pixmap, r);
            texture.set_partial([r[0] as usize, r[1] as usize], pixels, OPTIONS);
        }
    }

    /// Whether a layer is being drawn anew behind the one shown.
    pub fn is_redrawing(&self) -> bool {
        self.redraw.is_some()
    }
}

/// Where a layer of `geometry` lies, in points, under the view transform `t`: its pixel
/// `(u, v)` is the world point `((u - ox) / s, (oy - v) / s)`.
fn stand_in_rect(geometry: Geometry, t: &ViewTransform) -> Rect {
    let [ox, oy, s] = geometry.transform;
    let k = t.scale / s;
    let min = pos2(t.origin.x - ox * k, t.origin.y - oy * k);
    let [w, h] = geometry.size;
    Rect::from_min_size(min, egui::vec2(w as f32 * k, h as f32 * k))
}

/// The whole texture.
const FULL_UV: Rect = Rect {
    min: pos2(0.0, 0.0),
    max: pos2(1.0, 1.0),
};

/// Where the layer lies on the pixel grid this frame.
struct Placed {
    geometry: Geometry,
    /// Where the layer is drawn, in points: the room rounded out to whole pixels.
    rect: Rect,
}

impl Placed {
    /// The layer over `area` (the visible room), none if nothing of it is visible. The walls,
    /// painted next, cover the rounded-out pixel.
    fn on_pixels(
        area: Rect,
        t: &ViewTransform,
        ppp: f32,
        mark_radius: f32,
        sim: u64,
    ) -> Option<Self> {
        if area.width() < 1.0 || area.height() < 1.0 {
            return None;
        }
        let x0 = (area.min.x * ppp).floor();
        let y0 = (area.min.y * ppp).floor();
        let w = ((area.max.x * ppp).ceil() - x0).clamp(1.0, MAX_SIDE as f32) as u32;
        let h = ((area.max.y * ppp).ceil() - y0).clamp(1.0, MAX_SIDE as f32) as u32;
        let geometry = Geometry {
            size: [w, h],
            transform: [t.origin.x * ppp - x0, t.origin.y * ppp - y0, t.scale * ppp],
            ppp,
            mark_radius,
            sim,
        };
        let rect = Rect::from_min_size(
            pos2(x0 / ppp, y0 / ppp),
            egui::vec2(w as f32 / ppp, h as f32 / ppp),
        );
        Some(Self { geometry, rect })
    }
}

/// One layer pixel is one screen pixel.
const OPTIONS: TextureOptions = TextureOptions::NEAREST;

/// Draws histories into the canvas, in its pixel coordinates.
struct Pen {
    geometry: Geometry,
    /// Half the line width in pixels (lines are one point wide).
    half: f32,
}

const fn rgb(c: Color32) -> [u8; 3] {
    [c.r(), c.g(), c.b()]
}

impl Pen {
    fn new(geometry: Geometry) -> Self {
        Self {
            geometry,
            half: 0.5 * geometry.ppp,
        }
    }

    fn at(&self, p: [f32; 2]) -> (f32, f32) {
        let [ox, oy, s] = self.geometry.transform;
        (ox + p[0] * s, oy - p[1] * s)
    }

    /// Draws what is new in `robot`'s histories within `budget` (a segment or a mark at least,
    /// so that a redraw always advances); the pixels touched.
    fn update(
        &self,
        canvas: &mut Canvas,
        robot: &RobotHistory,
        drawn: &mut Drawn,
        budget: &mut Budget,
        touched: &mut Touched,
    ) {
        let pad = self.half + 1.5;
        drawn.trail_generation = robot.trail_generation;
        // The trail from the last point drawn (a segment joins old and new).
        if robot.trail.len() >= 2 && robot.trail.len() > drawn.trail_points {
            let from = drawn.trail_points.saturating_sub(1);
            let mut last = self.at(robot.trail[from]);
            for (k, &p) in robot.trail.iter().enumerate().skip(from + 1) {
                if budget.spent() {
                    return;
                }
                let next = self.at(p);
                touched.segment(last, next, pad, canvas);
                let cost = canvas.segment(last, next, self.half, rgb(paint::TRAJECTORY));
                budget.take(cost);
                drawn.trail_points = k + 1;
                last = next;
            }
        }
        // Marks pushed since (the deque holds the newest ones).
        let new = robot.marks_pushed.saturating_sub(drawn.marks_pushed) as usize;
        let skip = robot.marks.len().saturating_sub(new);
        let r = self.geometry.mark_radius * self.geometry.ppp;
        if new > robot.marks.len() {
            // Older ones left the deque before they were drawn: they are not to be drawn.
            drawn.marks_pushed = robot.marks_pushed - robot.marks.len() as u64;
        }
        for m in robot.marks.iter().skip(skip) {
            if budget.spent() {
                break;
            }
            let c = self.at(m.position);
            touched.mark(c, r + pad, canvas);
            let colour = if m.repulsive {
                paint::REPULSIVE_MARK
            } else {
                paint::ATTRACTIVE_MARK
            };
            let cost = canvas.ring(c, r, self.half, rgb(colour));
            budget.take(cost);
            drawn.marks_pushed += 1;
        }
    }
}

/// The pixels a frame may look at while drawing: `work` counts them, up to `limit`.
struct Budget<'a> {
    work: &'a mut u64,
    limit: u64,
}

impl Budget<'_> {
    fn spent(&self) -> bool {
        *self.work >= self.limit
    }

    /// A segment or a mark off the canvas costs nothing to draw but still counts, so that
    /// a redraw of points all out of view ends too.
    fn take(&mut self, pixels: u64) {
        *self.work = self.work.saturating_add(pixels.max(1));
    }
}

/// An opaque image on a white floor, with anti-aliased segments and rings. A pixel's coverage
/// is a one-pixel ramp across the shape's edge: `clamp(half + 0.5 - d, 0, 1)` for a pixel
/// centre at distance `d` from the centre line.
struct Canvas {
    width: u32,
    height: u32,
    pixels: Vec<Color32>,
}

impl Canvas {
    fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![Color32::WHITE; (width * height) as usize],
        }
    }

    /// The pixels within `reach` of the box `[x0, x1] × [y0, y1]`, clipped to the canvas.
    fn span(&self, x0: f32, x1: f32, y0: f32, y1: f32, reach: f32) -> Option<[usize; 4]> {
        let lo = |v: f32| (v - reach).floor().max(0.0) as usize;
        let hi = |v: f32, n: u32| ((v + reach).ceil().max(0.0) as usize).min(n as usize);
        let r = [lo(x0), hi(x1, self.width), lo(y0), hi(y1, self.height)];
        (r[0] < r[1] && r[2] < r[3]).then_some(r)
    }

    /// A segment of the trajectory, composited by darken: each channel keeps the smaller of
    /// what it was and the colour at this pixel's coverage over white.
    /// Returns the pixels looked at.
    ///
    /// Row by row, only the pixels near the segment are looked at (the row's stretch of the
    /// capsule within `half + 0.5` of it, where the coverage can be positive, a pixel wider on
    /// each side): a long diagonal segment, as a long run's thinned trail or a close zoom gives,
    /// costs its length times its width, not the area of its bounding box.
    fn segment(&mut self, a: (f32, f32), b: (f32, f32), half: f32, colour: [u8; 3]) -> u64 {
        let Some([x0, x1, y0, y1]) = self.span(
            a.0.min(b.0),
            a.0.max(b.0),
            a.1.min(b.1),
            a.1.max(b.1),
            half + 1.0,
        ) else {
            return 0;
        };
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = (dx * dx + dy * dy).max(1e-12);
        let capsule = Capsule::new(a, b, half + 0.5);
        let w = self.width as usize;
        let mut looked = 0;
        for y in y0..y1 {
            let py = y as f32 + 0.5;
            let Some([lo, hi]) = capsule.row(py) else {
                continue;
            };
            // Pixel centres `x + 0.5` in `[lo, hi]`, a pixel of margin for rounding.
            let from = ((lo - 1.5).floor().max(0.0) as usize).max(x0);
            let to = ((hi + 0.5).ceil().max(0.0) as usize).min(x1);
            for x in from..to {
                let px = x as f32 + 0.5;
                let t = (((px - a.0) * dx + (py - a.1) * dy) / len2).clamp(0.0, 1.0);
                let (ex, ey) = (px - a.0 - t * dx, py - a.1 - t * dy);
                let cover = half + 0.5 - (ex * ex + ey * ey).sqrt();
                if cover <= 0.0 {
                    continue;
                }
                let cover = cover.min(1.0);
                let p = &mut self.pixels[y * w + x];
                let mix = |c: u8| (255.0 - (255.0 - c as f32) * cover).round() as u8;
                *p = Color32::from_rgb(
                    p.r().min(mix(colour[0])),
                    p.g().min(mix(colour[1])),
                    p.b().min(mix(colour[2])),
                );
            }
            looked += to.saturating_sub(from) as u64;
        }
        looked
    }

    /// A contact mark: a ring of radius `r`, blended over what is there. Returns the pixels
    /// looked at.
    fn ring(&mut self, c: (f32, f32), r: f32, half: f32, colour: [u8; 3]) -> u64 {
        let Some([x0, x1, y0, y1]) = self.span(c.0 - r, c.0 + r, c.1 - r, c.1 + r, half + 1.0)
        else {
            return 0;
        };
        let w = self.width as usize;
        for y in y0..y1 {
            let dy = y as f32 + 0.5 - c.1;
            for x in x0..x1 {
                let dx = x as f32 + 0.5 - c.0;
                let cover = half + 0.5 - ((dx * dx + dy * dy).sqrt() - r).abs();
                if cover <= 0.0 {
                    continue;
                }
                let cover = cover.min(1.0);
                let p = &mut self.pixels[y * w + x];
                let mix = |old: u8, new: u8| {
                    (old as f32 + (new as f32 - old as f32) * cover).round() as u8
                };
                *p = Color32::from_rgb(
                    mix(p.r(), colour[0]),
                    mix(p.g(), colour[1]),
                    mix(p.b(), colour[2]),
                );
            }
        }
        ((x1 - x0) * (y1 - y0)) as u64
    }

    fn pixel(&self, x: u32, y: u32) -> Option<Color32> {
        (x < self.width && y < self.height).then(|| self.pixels[(y * self.width + x) as usize])
    }
}

/// The points within `radius` of the segment `a`-`b`: its two end discs and the band between
/// them. It is convex, so a row meets it in one stretch.
struct Capsule {
    a: (f32, f32),
    b: (f32, f32),
    radius: f32,
    /// The segment's vector `b − a`.
    d: (f32, f32),
    /// Its squared length; a band only above `1e-12` (a shorter segment is its end discs).
    len2: f32,
    /// `radius · |b − a|`: the band's half-width in the units of the cross product.
    reach: f32,
}

impl Capsule {
    fn new(a: (f32, f32), b: (f32, f32), radius: f32) -> Self {
        let d = (b.0 - a.0, b.1 - a.1);
        let len2 = d.0 * d.0 + d.1 * d.1;
        Self {
            a,
            b,
            radius,
            d,
            len2,
            reach: radius * len2.sqrt(),
        }
    }

    /// The stretch `[lo, hi]` of the row at height `y` within the capsule, if any: the union
    /// of the row's stretches in the end discs and in the band (one stretch, by convexity).
    fn row(&self, y: f32) -> Option<[f32; 2]> {
        let pieces = [
            self.disc_row(self.a, y),
            self.disc_row(self.b, y),
            self.band_row(y),
        ];
        pieces
            .into_iter()
            .flatten()
            .reduce(|p, q| [p[0].min(q[0]), p[1].max(q[1])])
    }

    fn disc_row(&self, c: (f32, f32), y: f32) -> Option<[f32; 2]> {
        let h2 = self.radius * self.radius - (y - c.1) * (y - c.1);
        (h2 >= 0.0).then(|| {
            let h = h2.sqrt();
            [c.0 - h, c.0 + h]
        })
    }

    /// The row's stretch in the band: between the lines through the ends perpendicular to the
    /// segment, and within `radius` of its line. Each condition is linear in `x` along a row.
    fn band_row(&self, y: f32) -> Option<[f32; 2]> {
        if self.len2 < 1e-12 {
            return None;
        }
        let (dx, dy) = self.d;
        let ry = y - self.a.1;
        // 0 ≤ (x − a.x)·dx + ry·dy ≤ len²: the foot of the perpendicular on the segment.
        let along = linear_range(dx, -ry * dy, self.len2 - ry * dy)?;
        // |(x − a.x)·dy − ry·dx| ≤ radius·len: the distance from the segment's line.
        let across = linear_range(dy, ry * dx - self.reach, ry * dx + self.reach)?;
        let lo = along[0].max(across[0]);
        let hi = along[1].min(across[1]);
        (lo <= hi).then_some([self.a.0 + lo, self.a.0 + hi])
    }
}

/// The `u` with `lo ≤ u·k ≤ hi`: an interval, every `u` (`k` = 0 and `lo ≤ 0 ≤ hi`), or none.
fn linear_range(k: f32, lo: f32, hi: f32) -> Option<[f32; 2]> {
    if k == 0.0 {
        return (lo <= 0.0 && 0.0 <= hi).then_some([f32::NEG_INFINITY, f32::INFINITY]);
    }
    let (u0, u1) = (lo / k, hi / k);
    let (u0, u1) = if k > 0.0 { (u0, u1) } else { (u1, u0) };
    (u0 <= u1).then_some([u0, u1])
}

/// A bounding box being grown, in float pixels.
#[derive(Default)]
struct Bounds(Option<[f32; 4]>);

impl Bounds {
    fn add(&mut self, x: f32, y: f32, pad: f32) {
        let b = [x - pad, y - pad, x + pad, y + pad];
        self.0 = Some(match self.0 {
            None => b,
            Some(a) => [
                a[0].min(b[0]),
                a[1].min(b[1]),
                a[2].max(b[2]),
                a[3].max(b[3]),
            ],
        });
    }

    fn clip(&self, w: u32, h: u32) -> Option<PixelRect> {
        let [x0, y0, x1, y1] = self.0?;
        let c = |v: f32, hi: u32| (v.max(0.0) as u32).min(hi);
        let r = [
            c(x0.floor(), w),
            c(y0.floor(), h),
            c(x1.ceil(), w),
            c(y1.ceil(), h),
        ];
        (r[2] > r[0] && r[3] > r[1]).then_some(r)
    }
}

/// The pixels a frame's drawing touched, as a few rectangles hugging the new segments and
/// marks: a box around a whole frame's path (hundreds of points at full speed) would upload a
/// third of the layer every frame, most of it unchanged, and a software renderer pays for each
/// pixel uploaded.
#[derive(Default)]
struct Touched {
    done: Vec<PixelRect>,
    open: Bounds,
    /// Segments in the open box.
    segments: usize,
}

/// Uploads a frame makes at most, before the rectangles are merged.
const MAX_UPLOADS: usize = 64;

/// Segments a rectangle gathers at most.
const SEGMENTS_PER_RECT: usize = 8;

impl Touched {
    fn segment(&mut self, a: (f32, f32), b: (f32, f32), pad: f32, canvas: &Canvas) {
        self.open.add(a.0, a.1, pad);
        self.open.add(b.0, b.1, pad);
        self.segments += 1;
        if self.segments >= SEGMENTS_PER_RECT {
            self.close(canvas);
        }
    }

    fn mark(&mut self, c: (f32, f32), reach: f32, canvas: &Canvas) {
        let mut one = Bounds::default();
        one.add(c.0, c.1, reach);
        self.done.extend(one.clip(canvas.width, canvas.height));
    }

    fn close(&mut self, canvas: &Canvas) {
        let open = std::mem::take(&mut self.open);
        self.done.extend(open.clip(canvas.width, canvas.height));
        self.segments = 0;
    }

    fn finish(mut self, w: u32, h: u32) -> Vec<PixelRect> {
        let open = std::mem::take(&mut self.open);
        self.done.extend(open.clip(w, h));
        self.done
    }
}

/// Merges overlapping rectangles.
fn merge(mut rects: Vec<PixelRect>) -> Vec<PixelRect> {
    let overlaps =
        |a: &PixelRect, b: &PixelRect| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    let mut out: Vec<PixelRect> = Vec::new();
    while let Some(mut r) = rects.pop() {
        while let Some(k) = out.iter().position(|o| overlaps(o, &r)) {
            let o = out.swap_remove(k);
            r = [
                r[0].min(o[0]),
                r[1].min(o[1]),
                r[2].max(o[2]),
                r[3].max(o[3]),
            ];
        }
        out.push(r);
    }
    out
}

/// A region of the canvas as an egui image.
fn region(canvas: &Canvas, r: PixelRect) -> ColorImage {
    let [x0, y0, x1, y1] = r.map(|v| v as usize);
    let width = canvas.width as usize;
    let mut pixels = Vec::with_capacity((x1 - x0) * (y1 - y0));
    for y in y0..y1 {
        pixels.extend_from_slice(&canvas.pixels[y * width + x0..y * width + x1]);
    }
    ColorImage::new([x1 - x0, y1 - y0], pixels)
}

/// World → pixmap pixel position (tests use it to probe the layer).
pub fn pixel_of(layer: &TrailLayer, p: Vec2) -> Option<(u32, u32)> {
    let g = layer.shown.as_ref()?.geometry;
    let [ox, oy, s] = g.transform;
    let (x, y) = (ox + p.x as f32 * s, oy - p.y as f32 * s);
    (x >= 0.0 && y >= 0.0 && (x as u32) < g.size[0] && (y as u32) < g.size[1])
        .then_some((x as u32, y as u32))
}

impl TrailLayer {
    /// The layer's colour at world position `p` (white: the bare floor), as RGBA.
    pub fn pixel_at(&self, p: Vec2) -> Option<[u8; 4]> {
        let (x, y) = pixel_of(self, p)?;
        Some(self.shown.as_ref()?.pixmap.pixel(x, y)?.to_array())
    }

    /// The layer's size in pixels (0 × 0 before the first run is drawn).
    pub fn size(&self) -> [u32; 2] {
        self.shown.as_ref().map_or([0, 0], |d| d.geometry.size)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The segment as the coverage rule defines it, every pixel of its padded bounding box
    /// looked at: what [`Canvas::segment`]'s rows must reproduce bit for bit.
    fn segment_everywhere(
        canvas: &mut Canvas,
        a: (f32, f32),
        b: (f32, f32),
        half: f32,
        colour: [u8; 3],
    ) {
        let Some([x0, x1, y0, y1]) = canvas.span(
            a.0.min(b.0),
            a.0.max(b.0),
            a.1.min(b.1),
            a.1.max(b.1),
            half + 1.0,
        ) else {
            return;
        };
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = (dx * dx + dy * dy).max(1e-12);
        let w = canvas.width as usize;
        for y in y0..y1 {
            for x in x0..x1 {
                let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                let t = (((px - a.0) * dx + (py - a.1) * dy) / len2).clamp(0.0, 1.0);
                let (ex, ey) = (px - a.0 - t * dx, py - a.1 - t * dy);
                let cover = (half + 0.5 - (ex * ex + ey * ey).sqrt()).min(1.0);
                if cover > 0.0 {
                    let p = &mut canvas.pixels[y * w + x];
                    let mix = |c: u8| (255.0 - (255.0 - c as f32) * cover).round() as u8;
                    *p = Color32::from_rgb(
                        p.r().min(mix(colour[0])),
                        p.g().min(mix(colour[1])),
                        p.b().min(mix(colour[2])),
                    );
                }
            }
        }
    }

    proptest! {
        #[test]
        fn a_segment_drawn_row_by_row_is_the_segment_everywhere(
            ends in prop::array::uniform4(-60.0f32..180.0),
            half in prop::sample::select(vec![0.5f32, 1.0, 1.5, 3.25]),
            colour in prop::array::uniform3(0u8..=255),
        ) {
            let (a, b) = ((ends[0], ends[1]), (ends[2], ends[3]));
            let (mut rows, mut everywhere) = (Canvas::new(120, 90), Canvas::new(120, 90));
            rows.segment(a, b, half, colour);
            segment_everywhere(&mut everywhere, a, b, half, colour);
            prop_assert!(rows.pixels == everywhere.pixels);
        }

        #[test]
        fn a_point_like_or_axis_parallel_segment_is_the_segment_everywhere(
            x in -5.0f32..125.0,
            y in -5.0f32..95.0,
            length in prop::sample::select(vec![0.0f32, 1e-7, 0.3, 40.0]),
            vertical in any::<bool>(),
        ) {
            let b = if vertical { (x, y + length) } else { (x + length, y) };
            let (mut rows, mut everywhere) = (Canvas::new(120, 90), Canvas::new(120, 90));
            rows.segment((x, y), b, 0.5, [10, 20, 30]);
            segment_everywhere(&mut everywhere, (x, y), b, 0.5, [10, 20, 30]);
            prop_assert!(rows.pixels == everywhere.pixels);
        }
    }

    #[test]
    fn a_long_diagonal_costs_its_length_times_its_width() {
        // From (0, 0) to (1000, 1000): a bounding box of about 1,003² ≈ 1.0M pixels. Each row
        // meets the one-pixel-wide line (half = 0.5, coverage within 1.0 of the line) over
        // 2·√2 ≈ 2.8 pixels, plus the pixel of margin on each side: about 5 pixels a row.
        let mut canvas = Canvas::new(1000, 1000);
        let looked = canvas.segment((0.0, 0.0), (1000.0, 1000.0), 0.5, [0, 0, 0]);
        assert!(
            (3_000..=6_000).contains(&looked),
            "{looked} pixels looked at"
        );
        assert_eq!(canvas.pixel(500, 500), Some(Color32::BLACK));
        assert_eq!(canvas.pixel(520, 480), Some(Color32::WHITE));
    }
}
