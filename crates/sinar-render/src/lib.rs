//! Pictures in the thesis's style (ch. 3.6): white background, obstacles blue,
//! targets yellow (captured ones outlined), robots as green semicircles showing their heading,
//! a black trajectory, repulsive contacts as green circles and attractive ones as red circles.
//!
//! World coordinates have y up; the picture flips them. Build a [`Scene`], draw into it, then
//! [`Scene::save_png`] (atomic: a temporary file in the same directory, then a rename).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use sinar_world::{Environment, ObjectClass, Pose, Shape, World};
use std::path::Path;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// Why a picture could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The room and margin at this scale give a picture with no pixels, or more than 16 384
    /// pixels on a side.
    #[error("a {width} x {height} pixel picture is too large or empty")]
    BadSize {
        /// The width asked for, in pixels (0 when not finite).
        width: u32,
        /// The height asked for, in pixels (0 when not finite).
        height: u32,
    },
    /// The PNG encoder failed; the encoder's message.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
    /// The PNG file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file being written.
        path: String,
        /// The error of the write, the fsync or the rename.
        #[source]
        source: std::io::Error,
    },
}

/// How to map the world to pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Pixels per world unit (default 3: a 300-unit room is about 900 pixels wide).
    pub pixels_per_unit: f64,
    /// Border around the room, in world units, where the walls show.
    pub margin: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            pixels_per_unit: 3.0,
            margin: 5.0,
        }
    }
}

/// The kind of a contact mark.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactMark {
    /// A collision: a green circle.
    Repulsive,
    /// A target touch: a red circle.
    Attractive,
}

/// A picture of a room being drawn.
pub struct Scene {
    pixmap: Pixmap,
    options: RenderOptions,
    room: [f64; 2],
    robot_radius: f64,
}

/// An RGB colour from a hue (degrees), saturation and value in [0, 1].
pub fn hsv(hue: f64, s: f64, v: f64) -> Color {
    let h = hue.rem_euclid(360.0) / 60.0;
    let c = v * s;
    let x = c * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    Color::from_rgba((r + m) as f32, (g + m) as f32, (b + m) as f32, 1.0).unwrap_or(Color::BLACK)
}

fn object_colour(class: ObjectClass, hue: f64) -> Color {
    match class {
        ObjectClass::Repulsive => hsv(hue, 0.9, 0.8),
        ObjectClass::Attractive => hsv(hue, 0.9, 0.95),
    }
}

fn paint(colour: Color) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(colour);
    p.anti_alias = true;
    p
}

impl Scene {
    /// A white picture of a room of `room` = [width, height] world units.
    pub fn new(room: [f64; 2], options: RenderOptions) -> Result<Scene, RenderError> {
        let width = ((room[0] + 2.0 * options.margin) * options.pixels_per_unit).ceil();
        let height = ((room[1] + 2.0 * options.margin) * options.pixels_per_unit).ceil();
        let (w, h) = (width.max(0.0) as u32, height.max(0.0) as u32);
        if !(width.is_finite() && height.is_finite())
            || w == 0
            || h == 0
            || w > 16_384
            || h > 16_384
        {
            return Err(RenderError::BadSize {
                width: w,
                height: h,
            });
        }
        let mut pixmap = Pixmap::new(w, h).ok_or(RenderError::BadSize {
            width: w,
            height: h,
        })?;
        pixmap.fill(Color::WHITE);
        Ok(Scene {
            pixmap,
            options,
            room,
            robot_radius: 3.0,
        })
    }

    /// A blank picture sized for `env`.
    pub fn for_environment(
        env: &Environment,
        options: RenderOptions,
    ) -> Result<Scene, RenderError> {
        let mut s = Scene::new(env.size(), options)?;
        s.robot_radius = env.robot_params().radius;
        Ok(s)
    }

    /// A blank picture sized for `world`.
    pub fn for_world(world: &World, options: RenderOptions) -> Result<Scene, RenderError> {
        let mut s = Scene::new(world.size(), options)?;
        s.robot_radius = world.robot_params().radius;
        Ok(s)
    }

    /// Pixel coordinates of a world point.
    pub fn to_pixel(&self, x: f64, y: f64) -> (f32, f32) {
        let k = self.options.pixels_per_unit;
        let m = self.options.margin;
        (((x + m) * k) as f32, ((self.room[1] + m - y) * k) as f32)
    }

    fn shape_path(&self, shape: &Shape) -> Option<tiny_skia::Path> {
        match shape {
            Shape::Polygon { vertices } => {
                let mut pb = PathBuilder::new();
                for (i, v) in vertices.iter().enumerate() {
                    let (x, y) = self.to_pixel(v.x, v.y);
                    if i == 0 {
                        pb.move_to(x, y);
                    } else {
                        pb.line_to(x, y);
                    }
                }
                pb.close();
                pb.finish()
            }
            Shape::Disc { centre, radius } => {
                let (x, y) = self.to_pixel(centre.x, centre.y);
                PathBuilder::from_circle(x, y, (*radius * self.options.pixels_per_unit) as f32)
            }
        }
    }

    fn fill_shape(&mut self, shape: &Shape, colour: Color) {
        if let Some(path) = self.shape_path(shape) {
            self.pixmap.fill_path(
                &path,
                &paint(colour),
                FillRule::EvenOdd,
                Transform::identity(),
                None,
            );
        }
    }

    fn stroke_shape(&mut self, shape: &Shape, colour: Color, width: f32) {
        if let Some(path) = self.shape_path(shape) {
            let stroke = Stroke {
                width,
                ..Stroke::default()
            };
            self.pixmap
                .stroke_path(&path, &paint(colour), &stroke, Transform::identity(), None);
        }
    }

    /// Draws the walls and every object of an environment file, at their start positions.
    pub fn draw_environment(&mut self, env: &Environment) -> &mut Self {
        for wall in env.wall_shapes() {
            self.fill_shape(&wall, hsv(240.0, 0.9, 0.8));
        }
        for o in env.objects() {
            self.fill_shape(&o.shape.to_shape(), object_colour(o.class, o.hue()));
        }
        self
    }

    /// Draws a world as it is now: walls, objects (captured targets as outlines), robots.
    pub fn draw_world(&mut self, world: &World) -> &mut Self {
        for wall in world.walls() {
            self.fill_shape(wall.shape(), object_colour(wall.class(), wall.hue()));
        }
        for o in world.objects() {
            let colour = object_colour(o.class(), o.hue());
            if o.is_present() {
                self.fill_shape(o.shape(), colour);
            } else {
                self.stroke_shape(o.shape(), colour, 1.5);
            }
        }
        for r in world.robots() {
            self.draw_robot(r.pose, r.radius);
        }
        self
    }

    /// A robot as a green semicircle facing its heading, on a faint full disc.
    pub fn draw_robot(&mut self, pose: Pose, radius: f64) -> &mut Self {
        let k = self.options.pixels_per_unit;
        let (cx, cy) = self.to_pixel(pose.x, pose.y);
        let r = (radius * k) as f32;
        let green = hsv(120.0, 0.9, 0.7);
        if let Some(circle) = PathBuilder::from_circle(cx, cy, r) {
            let stroke = Stroke {
                width: 1.0,
                ..Stroke::default()
            };
            self.pixmap
                .stroke_path(&circle, &paint(green), &stroke, Transform::identity(), None);
        }
        // Front half: from heading − 90° to heading + 90° (screen y is flipped).
        let mut pb = PathBuilder::new();
        pb.move_to(cx, cy);
        let steps = 24;
        for s in 0..=steps {
            let a = (pose.heading_deg - 90.0 + 180.0 * s as f64 / steps as f64).to_radians();
            pb.line_to(cx + r * a.cos() as f32, cy - r * a.sin() as f32);
        }
        pb.close();
        if let Some(path) = pb.finish() {
            self.pixmap.fill_path(
                &path,
                &paint(green),
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
        self
    }

    /// A black polyline through world points.
    pub fn draw_trajectory(&mut self, points: &[(f64, f64)]) -> &mut Self {
        if points.len() < 2 {
            return self;
        }
        let mut pb = PathBuilder::new();
        for (i, &(x, y)) in points.iter().enumerate() {
            let (px, py) = self.to_pixel(x, y);
            if i == 0 {
                pb.move_to(px, py);
            } else {
                pb.line_to(px, py);
            }
        }
        if let Some(path) = pb.finish() {
            let stroke = Stroke {
                width: 1.0,
                ..Stroke::default()
            };
            self.pixmap.stroke_path(
                &path,
                &paint(Color::BLACK),
                &stroke,
                Transform::identity(),
                None,
            );
        }
        self
    }

    /// Circles of the robot's radius at contact positions: green for collisions, red for touches.
    pub fn draw_contacts(&mut self, marks: &[(f64, f64, ContactMark)]) -> &mut Self {
        let r = (self.robot_radius * self.options.pixels_per_unit) as f32;
        let stroke = Stroke {
            width: 1.5,
            ..Stroke::default()
        };
        for &(x, y, mark) in marks {
            let (px, py) = self.to_pixel(x, y);
            let colour = match mark {
                ContactMark::Repulsive => hsv(120.0, 0.8, 0.85),
                ContactMark::Attractive => hsv(0.0, 0.9, 0.9),
            };
            if let Some(circle) = PathBuilder::from_circle(px, py, r) {
                self.pixmap.stroke_path(
                    &circle,
                    &paint(colour),
                    &stroke,
                    Transform::identity(),
                    None,
                );
            }
        }
        self
    }

    /// The picture so far.
    pub fn pixmap(&self) -> &Pixmap {
        &self.pixmap
    }

    /// The picture as PNG bytes.
    pub fn encode_png(&self) -> Result<Vec<u8>, RenderError> {
        self.pixmap
            .encode_png()
            .map_err(|e| RenderError::Encode(e.to_string()))
    }

    /// Writes the picture to `path` atomically: a temporary file in the same directory, fsynced,
    /// then renamed over it, so readers never see half a PNG.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let bytes = self.encode_png()?;
        atomic_file::write_atomic(path, &bytes).map_err(|source| RenderError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

/// A picture of an environment file: walls, objects and the robot at each start pose.
pub fn render_environment(env: &Environment, options: RenderOptions) -> Result<Scene, RenderError> {
    let mut scene = Scene::for_environment(env, options)?;
    scene.draw_environment(env);
    for s in env.start_poses() {
        scene.draw_robot(s.pose(), env.robot_params().radius);
    }
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ENV: &str = r#"
size = [100, 50]
[[start]]
name = "a"
x = 20
y = 25
[[object]]
shape = "rectangle"
centre = [60, 25]
size = [10, 10]
[[object]]
shape = "disc"
centre = [85, 25]
radius = 5
class = "attractive"
"#;

    fn pixel(scene: &Scene, x: f64, y: f64) -> (u8, u8, u8) {
        let (px, py) = scene.to_pixel(x, y);
        let c = scene.pixmap().pixel(px as u32, py as u32).expect("inside");
        (c.red(), c.green(), c.blue())
    }

    #[test]
    fn draws_in_the_thesis_colours_with_y_up() {
        let env = Environment::from_toml_str(ENV, "test.toml").unwrap();
        let scene = render_environment(&env, RenderOptions::default()).unwrap();
        assert_eq!(scene.pixmap().width(), 330);
        let (r, g, b) = pixel(&scene, 60.0, 25.0);
        assert!(b > 150 && r < 60 && g < 60, "obstacle is blue: {r} {g} {b}");
        let (r, g, b) = pixel(&scene, 85.0, 25.0);
        assert!(
            r > 200 && g > 200 && b < 60,
            "target is yellow: {r} {g} {b}"
        );
        assert_eq!(pixel(&scene, 40.0, 40.0), (255, 255, 255));
        // y up: the bottom wall is at the bottom of the picture.
        let (_, _, b) = pixel(&scene, 50.0, -2.0);
        assert!(b > 150);
        let (px, py) = scene.to_pixel(0.0, 0.0);
        assert!(py > scene.pixmap().height() as f32 / 2.0 && px < 20.0);
    }

    #[test]
    fn save_png_writes_a_readable_file_atomically() {
        let env = Environment::from_toml_str(ENV, "test.toml").unwrap();
        let world = World::new(&env, &[env.start_pose("a").unwrap()], 1).unwrap();
        let mut scene = Scene::for_world(&world, RenderOptions::default()).unwrap();
        scene
            .draw_world(&world)
            .draw_trajectory(&[(10.0, 10.0), (30.0, 20.0), (40.0, 10.0)])
            .draw_contacts(&[
                (30.0, 20.0, ContactMark::Repulsive),
                (40.0, 10.0, ContactMark::Attractive),
            ]);
        let dir = std::env::temp_dir().join(format!("sinar-render-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("scene.png");
        scene.save_png(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
