//! Environment files (TOML): parsing, validation with file/line/field errors, and writing back.
//!
//! The format is documented in `docs/environments.md`. Parsing happens in two stages: serde reads
//! the text into "raw" structures that keep each field's byte span (`toml::Spanned`), then
//! [`validate`] checks the meaning (shapes, ranges, overlaps) and reports the span of the field at
//! fault. Nothing here panics on bad input.

use crate::geometry::{Vec2, polygon_double_area, polygon_self_intersection};
use crate::palette::{Colour, OBSTACLE_HUE, TARGET_HUE};
use crate::shapes::Shape;
use crate::{CONTACT_EPS, Pose};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Thickness of the four wall rectangles placed just outside the room.
pub const WALL_THICKNESS: f64 = 10.0;

/// Names of the walls, in the order of their indices.
pub const WALL_NAMES: [&str; 4] = ["bottom", "right", "top", "left"];

/// Why an environment could not be loaded. The message always names the file; for content
/// errors also the line, the column and the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EnvironmentError {
    #[error("{source_name}: cannot read the file: {message}")]
    Io {
        source_name: String,
        message: String,
    },
    #[error("{source_name}:{line}:{column}: field `{field}`: {message}")]
    Invalid {
        source_name: String,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column (in characters) of the offending text.
        column: usize,
        /// Dotted path of the field, e.g. `object[3].radius` (objects and starts count from 0).
        field: String,
        message: String,
    },
}

/// Robot parameters shared by every robot of an environment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotParams {
    /// Radius R of the robot's disc.
    pub radius: f64,
    /// Speed at the start, in distance units per iteration (thesis: 0.28).
    pub speed: f64,
    /// Highest speed a velocity adjustment can reach; below `radius` so a move can never jump
    /// over a thin obstacle.
    pub max_speed: f64,
    /// Sensor range D beyond the robot's rim.
    pub range: f64,
    /// Standard deviation of the Gaussian noise added to each true range (0 = exact readings).
    pub noise_sigma: f64,
    /// Number of rays (and of distance, colour and contact sensors).
    pub rays: usize,
    /// Angle covered by the rays, centred on the heading.
    pub fov_deg: f64,
    /// If set, a direction adjustment is clamped to ±this many degrees per iteration.
    pub max_turn_deg: Option<f64>,
}

impl Default for RobotParams {
    fn default() -> Self {
        Self {
            radius: 3.0,
            speed: 0.28,
            max_speed: 1.0,
            range: 50.0,
            noise_sigma: 3.0,
            rays: 67,
            fov_deg: 180.0,
            max_turn_deg: None,
        }
    }
}

impl RobotParams {
    /// Ray angles relative to the heading, in degrees: ray 0 on the right (−fov/2).
    pub fn sensor_angles_deg(&self) -> Vec<f64> {
        let n = self.rays;
        if n == 1 {
            return vec![0.0];
        }
        (0..n)
            .map(|i| -self.fov_deg / 2.0 + i as f64 * self.fov_deg / (n - 1) as f64)
            .collect()
    }
}

/// A named start pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartPose {
    pub name: String,
    pub x: f64,
    pub y: f64,
    pub heading_deg: f64,
}

impl StartPose {
    pub fn pose(&self) -> Pose {
        Pose {
            x: self.x,
            y: self.y,
            heading_deg: self.heading_deg,
        }
    }
}

/// Whether touching an object punishes (an obstacle) or rewards (a target).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectClass {
    Repulsive,
    Attractive,
}

/// Linear motion of an object (ch. 6.5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motion {
    /// Translation per iteration.
    pub velocity: [f64; 2],
    /// On a blocked move: reverse the velocity (true) or stop for good (false).
    #[serde(default = "yes")]
    pub bounce: bool,
}

fn yes() -> bool {
    true
}

/// An object's shape as written in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum ShapeDef {
    /// A simple polygon (convex or not), vertices in world coordinates in either winding.
    Polygon { vertices: Vec<[f64; 2]> },
    /// A rectangle of `size` = [width, height] centred on `centre`, rotated counter-clockwise.
    Rectangle {
        centre: [f64; 2],
        size: [f64; 2],
        #[serde(default, skip_serializing_if = "is_zero")]
        rotation_deg: f64,
    },
    /// A regular polygon inscribed in a circle of `radius`; at rotation 0 a vertex points to +x.
    Regular {
        centre: [f64; 2],
        radius: f64,
        sides: usize,
        #[serde(default, skip_serializing_if = "is_zero")]
        rotation_deg: f64,
    },
    /// An exact disc.
    Disc { centre: [f64; 2], radius: f64 },
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl ShapeDef {
    /// The solid shape in world coordinates.
    pub fn to_shape(&self) -> Shape {
        let v = |p: [f64; 2]| Vec2::new(p[0], p[1]);
        match self {
            ShapeDef::Polygon { vertices } => {
                Shape::polygon(vertices.iter().map(|&p| v(p)).collect())
            }
            ShapeDef::Rectangle {
                centre,
                size,
                rotation_deg,
            } => Shape::rectangle(v(*centre), *size, *rotation_deg),
            ShapeDef::Regular {
                centre,
                radius,
                sides,
                rotation_deg,
            } => Shape::regular(v(*centre), *radius, *sides, *rotation_deg),
            ShapeDef::Disc { centre, radius } => Shape::disc(v(*centre), *radius),
        }
    }

    /// Moves the definition by `d` (keeps its kind).
    pub fn translate(&mut self, d: [f64; 2]) {
        match self {
            ShapeDef::Polygon { vertices } => vertices.iter_mut().for_each(|p| {
                p[0] += d[0];
                p[1] += d[1];
            }),
            ShapeDef::Rectangle { centre, .. }
            | ShapeDef::Regular { centre, .. }
            | ShapeDef::Disc { centre, .. } => {
                centre[0] += d[0];
                centre[1] += d[1];
            }
        }
    }
}

/// One object of an environment file, resolved and valid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectDef {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(flatten)]
    pub shape: ShapeDef,
    pub class: ObjectClass,
    /// Hue in degrees, [0, 360).
    pub colour: Colour,
    /// Touches needed to capture (attractive objects only; 1 for obstacles).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub touches_to_capture: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<Motion>,
}

fn one() -> u32 {
    1
}

fn is_one(x: &u32) -> bool {
    *x == 1
}

impl ObjectDef {
    /// The hue in degrees (validated at load time).
    pub fn hue(&self) -> f64 {
        self.colour.hue().unwrap_or(match self.class {
            ObjectClass::Repulsive => OBSTACLE_HUE,
            ObjectClass::Attractive => TARGET_HUE,
        })
    }
}

/// A parsed, validated environment.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    source_name: String,
    name: String,
    description: String,
    size: [f64; 2],
    walls: bool,
    target_removal: TargetRemoval,
    robot: RobotParams,
    starts: Vec<StartPose>,
    objects: Vec<ObjectDef>,
}

/// When a captured target leaves the world, relative to the frame of the iteration that
/// captured it (ch. 3.2: "When the robot reaches an attractive object ... this object is
/// removed"). The frame carries the capturing contact, and the contact's learning events read
/// the frame's colours: with `before_frame` its colour sensors see what lies behind the target
/// the robot is touching, and CI and AR learn that background as attractive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetRemoval {
    /// Removed as soon as it is captured, before the robots sense.
    #[default]
    BeforeFrame,
    /// Removed after the robots have sensed: the capturing frame still shows it, and it is gone
    /// from the next iteration on (for sensing, touches and motion alike).
    AfterFrame,
}

impl TargetRemoval {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// The file layout, for writing back (`to_toml_string`).
#[derive(Serialize)]
struct FileOut<'a> {
    name: &'a str,
    #[serde(skip_serializing_if = "str::is_empty")]
    description: &'a str,
    size: [f64; 2],
    walls: bool,
    #[serde(skip_serializing_if = "TargetRemoval::is_default")]
    target_removal: TargetRemoval,
    robot: RobotOut<'a>,
    start: &'a [StartPose],
    object: &'a [ObjectDef],
}

#[derive(Serialize)]
struct RobotOut<'a> {
    radius: f64,
    speed: f64,
    max_speed: f64,
    range: f64,
    noise_sigma: f64,
    rays: usize,
    fov_deg: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_turn_deg: &'a Option<f64>,
}

impl Environment {
    /// Reads and validates an environment file.
    pub fn load(path: impl AsRef<Path>) -> Result<Environment, EnvironmentError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| EnvironmentError::Io {
            source_name: source_name.clone(),
            message: e.to_string(),
        })?;
        Environment::from_toml_str(&text, &source_name)
    }

    /// Parses and validates environment text; `source_name` names it in error messages.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Environment, EnvironmentError> {
        let ctx = Ctx { text, source_name };
        let raw: RawFile = toml::from_str(text).map_err(|e| ctx.toml_error(&e))?;
        validate(&ctx, raw)
    }

    /// The environment as TOML text; parsing it back gives an equal environment.
    pub fn to_toml_string(&self) -> String {
        let out = FileOut {
            name: &self.name,
            description: &self.description,
            size: self.size,
            walls: self.walls,
            target_removal: self.target_removal,
            robot: RobotOut {
                radius: self.robot.radius,
                speed: self.robot.speed,
                max_speed: self.robot.max_speed,
                range: self.robot.range,
                noise_sigma: self.robot.noise_sigma,
                rays: self.robot.rays,
                fov_deg: self.robot.fov_deg,
                max_turn_deg: &self.robot.max_turn_deg,
            },
            start: &self.starts,
            object: &self.objects,
        };
        toml::to_string(&out).unwrap_or_else(|e| format!("# cannot serialise: {e}\n"))
    }

    /// The name given in error messages (usually the file path).
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn description(&self) -> &str {
        &self.description
    }

    /// Room size [width, height]: the room spans (0, 0) to (width, height).
    pub fn size(&self) -> [f64; 2] {
        self.size
    }

    /// Whether the room is closed by walls.
    pub fn has_walls(&self) -> bool {
        self.walls
    }

    /// When captured targets leave the world.
    pub fn target_removal(&self) -> TargetRemoval {
        self.target_removal
    }

    pub fn objects(&self) -> &[ObjectDef] {
        &self.objects
    }

    /// Mutable objects, for editors. Call [`Environment::check`] after changing them.
    pub fn objects_mut(&mut self) -> &mut Vec<ObjectDef> {
        &mut self.objects
    }

    pub fn robot_params(&self) -> &RobotParams {
        &self.robot
    }

    /// Mutable robot parameters (e.g. `noise_sigma = 0` for exact readings).
    pub fn robot_params_mut(&mut self) -> &mut RobotParams {
        &mut self.robot
    }

    pub fn start_poses(&self) -> &[StartPose] {
        &self.starts
    }

    /// The start pose called `name`.
    pub fn start_pose(&self, name: &str) -> Option<Pose> {
        self.starts
            .iter()
            .find(|s| s.name == name)
            .map(StartPose::pose)
    }

    /// The four wall rectangles (bottom, right, top, left), or none without walls.
    pub fn wall_shapes(&self) -> Vec<Shape> {
        if !self.walls {
            return Vec::new();
        }
        wall_shapes(self.size).to_vec()
    }

    /// Re-validates after edits by writing the environment out and reading it back.
    pub fn check(&self) -> Result<(), EnvironmentError> {
        Environment::from_toml_str(&self.to_toml_string(), &self.source_name).map(|_| ())
    }
}

/// The wall rectangles just outside a room of `size`: bottom, right, top, left. The bottom and
/// top walls span the corners.
pub fn wall_shapes(size: [f64; 2]) -> [Shape; 4] {
    let [w, h] = size;
    let t = WALL_THICKNESS;
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
        Shape::polygon(vec![
            Vec2::new(x0, y0),
            Vec2::new(x1, y0),
            Vec2::new(x1, y1),
            Vec2::new(x0, y1),
        ])
    };
    [
        rect(-t, -t, w + t, 0.0),
        rect(w, 0.0, w + t, h),
        rect(-t, h, w + t, h + t),
        rect(-t, 0.0, 0.0, h),
    ]
}

// ---------------------------------------------------------------------------------------------
// Raw file structures

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: Option<String>,
    description: Option<String>,
    size: Spanned<Vec<f64>>,
    #[serde(default = "yes")]
    walls: bool,
    #[serde(default)]
    target_removal: TargetRemoval,
    robot: Option<RawRobot>,
    #[serde(default)]
    start: Vec<Spanned<RawStart>>,
    #[serde(default)]
    object: Vec<Spanned<RawObject>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    radius: Option<Spanned<f64>>,
    speed: Option<Spanned<f64>>,
    max_speed: Option<Spanned<f64>>,
    range: Option<Spanned<f64>>,
    noise_sigma: Option<Spanned<f64>>,
    rays: Option<Spanned<i64>>,
    fov_deg: Option<Spanned<f64>>,
    max_turn_deg: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStart {
    name: Spanned<String>,
    x: Spanned<f64>,
    y: Spanned<f64>,
    #[serde(default)]
    heading_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    name: Option<String>,
    shape: Spanned<String>,
    centre: Option<Spanned<Vec<f64>>>,
    size: Option<Spanned<Vec<f64>>>,
    radius: Option<Spanned<f64>>,
    sides: Option<Spanned<i64>>,
    vertices: Option<Spanned<Vec<Vec<f64>>>>,
    rotation_deg: Option<Spanned<f64>>,
    class: Option<Spanned<String>>,
    colour: Option<Spanned<Colour>>,
    touches_to_capture: Option<Spanned<i64>>,
    motion: Option<Spanned<Motion>>,
}

// ---------------------------------------------------------------------------------------------
// Errors with positions

struct Ctx<'a> {
    text: &'a str,
    source_name: &'a str,
}

impl Ctx<'_> {
    fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..floor_char_boundary(self.text, offset)];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, column)
    }

    fn err(
        &self,
        span: Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> EnvironmentError {
        let (line, column) = self.line_col(span.start);
        EnvironmentError::Invalid {
            source_name: self.source_name.to_string(),
            line,
            column,
            field: field.into(),
            message: message.into(),
        }
    }

    /// Turns a serde/TOML error into one naming the field, found from the text around its span.
    fn toml_error(&self, e: &toml::de::Error) -> EnvironmentError {
        let message = e.message().trim().to_string();
        let span = e.span().unwrap_or(0..0);
        let mut field = field_path_at(self.text, span.start);
        // "missing field `x`" points at the table; name the missing field in the path.
        if let Some(missing) = backticked_after(&message, "missing field") {
            field = if field.is_empty() {
                missing
            } else {
                format!("{field}.{missing}")
            };
        }
        if field.is_empty() {
            field = "(document)".to_string();
        }
        self.err(span, field, message)
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn backticked_after(message: &str, prefix: &str) -> Option<String> {
    let rest = &message[message.find(prefix)? + prefix.len()..];
    let start = rest.find('`')? + 1;
    let end = start + rest[start..].find('`')?;
    Some(rest[start..end].to_string())
}

fn is_key_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

/// The dotted field path at byte `offset`: the current `[table]`/`[[array]]` header (with the
/// array element's index) and the key whose value contains the offset.
fn field_path_at(text: &str, offset: usize) -> String {
    let offset = floor_char_boundary(text, offset.min(text.len()));
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let line_end = line_start + line.len();
        let trimmed = line.trim();
        let is_last = offset < line_end || line_end == text.len();
        if trimmed.starts_with("[[") {
            let name = trimmed
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            let n = counts.entry(name.to_string()).or_insert(0);
            table = format!("{name}[{n}]");
            *n += 1;
            if is_last {
                return table;
            }
        } else if trimmed.starts_with('[') {
            table = trimmed
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
            if is_last {
                return table;
            }
        } else if is_last {
            let col = offset - line_start;
            let key = key_at(line, col);
            return match (table.is_empty(), key.is_empty()) {
                (_, true) => table,
                (true, false) => key,
                (false, false) => format!("{table}.{key}"),
            };
        }
        line_start = line_end;
    }
    table
}

/// The key whose value covers column `col` of `line`, with the keys of enclosing inline tables
/// (`motion = { velocity = ... }` gives `motion.velocity`), or the key itself when `col` points
/// at one (an unknown key).
fn key_at(line: &str, col: usize) -> String {
    let col = floor_char_boundary(line, col.min(line.len()));
    let mut stack: Vec<String> = Vec::new();
    let mut current: Option<String> = None;
    let mut brackets = 0usize;
    let mut in_string: Option<char> = None;
    let prefix = &line[..col];
    for (i, c) in prefix.char_indices() {
        if let Some(q) = in_string {
            if c == q {
                in_string = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => in_string = Some(c),
            '=' => {
                let before = prefix[..i].trim_end();
                let start = before.rfind(|c: char| !is_key_char(c)).map_or(0, |k| k + 1);
                current = Some(before[start..].to_string());
            }
            '{' => {
                if let Some(k) = current.take() {
                    stack.push(k);
                }
            }
            '}' => {
                stack.pop();
                current = None;
            }
            '[' => brackets += 1,
            ']' => brackets = brackets.saturating_sub(1),
            ',' if brackets == 0 => current = None,
            _ => {}
        }
    }
    let word_end = line[col..]
        .find(|c: char| !is_key_char(c))
        .map_or(line.len(), |i| col + i);
    let word_start = line[..col]
        .rfind(|c: char| !is_key_char(c))
        .map_or(0, |i| i + 1);
    if word_end > word_start && line[word_end..].trim_start().starts_with('=') {
        stack.push(line[word_start..word_end].to_string());
    } else if let Some(k) = current {
        stack.push(k);
    }
    stack.join(".")
}

// ---------------------------------------------------------------------------------------------
// Semantic validation

fn validate(ctx: &Ctx, raw: RawFile) -> Result<Environment, EnvironmentError> {
    let size = pair(ctx, &raw.size, "size")?;
    if !(size[0] > 0.0 && size[1] > 0.0 && size.iter().all(|v| v.is_finite())) {
        return Err(ctx.err(
            raw.size.span(),
            "size",
            "width and height must be positive numbers",
        ));
    }

    let robot = robot_params(ctx, raw.robot)?;

    let mut objects = Vec::with_capacity(raw.object.len());
    for (i, obj) in raw.object.iter().enumerate() {
        objects.push(object_def(ctx, i, obj)?);
    }
    let shapes: Vec<Shape> = objects.iter().map(|o| o.shape.to_shape()).collect();
    let walls = if raw.walls {
        wall_shapes(size).to_vec()
    } else {
        Vec::new()
    };

    // A moving object that starts overlapping something would never move: reject it.
    for (i, obj) in objects.iter().enumerate() {
        if obj.motion.is_none() {
            continue;
        }
        let span = raw.object[i]
            .get_ref()
            .motion
            .as_ref()
            .map_or(raw.object[i].span(), |m| m.span());
        for (j, other) in shapes.iter().enumerate() {
            if j != i && shapes[i].gap(other) < CONTACT_EPS {
                return Err(ctx.err(
                    span,
                    format!("object[{i}].motion"),
                    format!("a moving object must start clear of every other object, but it touches object[{j}]"),
                ));
            }
        }
        for (w, wall) in walls.iter().enumerate() {
            if shapes[i].gap(wall) < CONTACT_EPS {
                return Err(ctx.err(
                    span,
                    format!("object[{i}].motion"),
                    format!(
                        "a moving object must start clear of the walls, but it touches the {} wall",
                        WALL_NAMES[w]
                    ),
                ));
            }
        }
    }

    if raw.start.is_empty() {
        return Err(ctx.err(0..0, "start", "the file needs at least one [[start]] pose"));
    }
    let mut starts: Vec<StartPose> = Vec::with_capacity(raw.start.len());
    for (i, s) in raw.start.iter().enumerate() {
        let r = s.get_ref();
        let name = r.name.get_ref().clone();
        if starts.iter().any(|p| p.name == name) {
            return Err(ctx.err(
                r.name.span(),
                format!("start[{i}].name"),
                format!("a start pose called {name:?} already exists"),
            ));
        }
        let (x, y) = (*r.x.get_ref(), *r.y.get_ref());
        if !(x.is_finite() && y.is_finite() && r.heading_deg.is_finite()) {
            return Err(ctx.err(
                r.x.span(),
                format!("start[{i}]"),
                "x, y and heading_deg must be finite numbers",
            ));
        }
        let c = Vec2::new(x, y);
        let rr = robot.radius;
        if x - rr < 0.0 || y - rr < 0.0 || x + rr > size[0] || y + rr > size[1] {
            return Err(ctx.err(
                r.x.span(),
                format!("start[{i}]"),
                format!("start pose {name:?} at ({x}, {y}) puts the robot (radius {rr}) outside the {}×{} room", size[0], size[1]),
            ));
        }
        for (j, shape) in shapes.iter().enumerate() {
            if shape.disc_gap(c, rr) < CONTACT_EPS {
                return Err(ctx.err(
                    r.x.span(),
                    format!("start[{i}]"),
                    format!("start pose {name:?} at ({x}, {y}) puts the robot (radius {rr}) inside or against object[{j}]"),
                ));
            }
        }
        starts.push(StartPose {
            name,
            x,
            y,
            heading_deg: r.heading_deg,
        });
    }

    Ok(Environment {
        source_name: ctx.source_name.to_string(),
        name: raw.name.unwrap_or_else(|| {
            Path::new(ctx.source_name).file_stem().map_or_else(
                || "unnamed".to_string(),
                |s| s.to_string_lossy().into_owned(),
            )
        }),
        description: raw.description.unwrap_or_default(),
        size,
        walls: raw.walls,
        target_removal: raw.target_removal,
        robot,
        starts,
        objects,
    })
}

fn pair(ctx: &Ctx, v: &Spanned<Vec<f64>>, field: &str) -> Result<[f64; 2], EnvironmentError> {
    match v.get_ref().as_slice() {
        &[a, b] if a.is_finite() && b.is_finite() => Ok([a, b]),
        &[_, _] => Err(ctx.err(v.span(), field, "numbers must be finite")),
        other => Err(ctx.err(
            v.span(),
            field,
            format!("expected two numbers [x, y], found {}", other.len()),
        )),
    }
}

fn robot_params(ctx: &Ctx, raw: Option<RawRobot>) -> Result<RobotParams, EnvironmentError> {
    let mut p = RobotParams::default();
    let Some(raw) = raw else { return Ok(p) };
    let get = |v: &Option<Spanned<f64>>,
               field: &str,
               ok: &dyn Fn(f64) -> bool,
               why: &str,
               default: f64| {
        match v {
            None => Ok(default),
            Some(s) if s.get_ref().is_finite() && ok(*s.get_ref()) => Ok(*s.get_ref()),
            Some(s) => Err(ctx.err(
                s.span(),
                format!("robot.{field}"),
                format!("{} is not allowed: {why}", s.get_ref()),
            )),
        }
    };
    p.radius = get(
        &raw.radius,
        "radius",
        &|x| x > 0.0,
        "the radius must be positive",
        p.radius,
    )?;
    p.max_speed = get(
        &raw.max_speed,
        "max_speed",
        &|x| x > 0.0,
        "must be positive",
        p.max_speed,
    )?;
    if p.max_speed >= p.radius {
        let span = raw
            .max_speed
            .as_ref()
            .or(raw.radius.as_ref())
            .map_or(0..0, |s| s.span());
        return Err(ctx.err(span, "robot.max_speed", format!(
            "max_speed {} must be below the radius {} (a faster robot could jump through thin obstacles)",
            p.max_speed, p.radius
        )));
    }
    let max = p.max_speed;
    p.speed = get(
        &raw.speed,
        "speed",
        &|x| (0.0..=max).contains(&x),
        "the speed must lie in [0, max_speed]",
        p.speed.min(max),
    )?;
    p.range = get(
        &raw.range,
        "range",
        &|x| x > 0.0,
        "the range must be positive",
        p.range,
    )?;
    p.noise_sigma = get(
        &raw.noise_sigma,
        "noise_sigma",
        &|x| x >= 0.0,
        "sigma cannot be negative",
        p.noise_sigma,
    )?;
    p.fov_deg = get(
        &raw.fov_deg,
        "fov_deg",
        &|x| x > 0.0 && x <= 360.0,
        "the field of view must lie in (0, 360]",
        p.fov_deg,
    )?;
    if raw.max_turn_deg.is_some() {
        p.max_turn_deg = Some(get(
            &raw.max_turn_deg,
            "max_turn_deg",
            &|x| x > 0.0,
            "must be positive",
            0.0,
        )?);
    }
    if let Some(r) = &raw.rays {
        let n = *r.get_ref();
        if !(1..=4096).contains(&n) {
            return Err(ctx.err(
                r.span(),
                "robot.rays",
                format!("{n} rays is not allowed: use 1 to 4096"),
            ));
        }
        p.rays = n as usize;
    }
    Ok(p)
}

fn object_def(
    ctx: &Ctx,
    i: usize,
    spanned: &Spanned<RawObject>,
) -> Result<ObjectDef, EnvironmentError> {
    let o = spanned.get_ref();
    let f = |name: &str| format!("object[{i}].{name}");
    let kind = o.shape.get_ref().as_str();
    let allowed: &[&str] = match kind {
        "polygon" => &["vertices"],
        "rectangle" => &["centre", "size", "rotation_deg"],
        "regular" => &["centre", "radius", "sides", "rotation_deg"],
        "disc" => &["centre", "radius"],
        other => {
            return Err(ctx.err(
                o.shape.span(),
                f("shape"),
                format!("unknown shape {other:?}: use \"polygon\", \"rectangle\", \"regular\" or \"disc\""),
            ));
        }
    };
    let present: [(&str, Option<Range<usize>>); 6] = [
        ("centre", o.centre.as_ref().map(|s| s.span())),
        ("size", o.size.as_ref().map(|s| s.span())),
        ("radius", o.radius.as_ref().map(|s| s.span())),
        ("sides", o.sides.as_ref().map(|s| s.span())),
        ("vertices", o.vertices.as_ref().map(|s| s.span())),
        ("rotation_deg", o.rotation_deg.as_ref().map(|s| s.span())),
    ];
    for (name, span) in &present {
        if let Some(span) = span
            && !allowed.contains(name)
        {
            return Err(ctx.err(
                span.clone(),
                f(name),
                format!(
                    "a {kind} does not take `{name}` (it takes {})",
                    allowed.join(", ")
                ),
            ));
        }
    }
    let need = |name: &str, has: bool| {
        if has {
            Ok(())
        } else {
            Err(ctx.err(spanned.span(), f(name), format!("a {kind} needs `{name}`")))
        }
    };
    let centre = || -> Result<[f64; 2], EnvironmentError> {
        need("centre", o.centre.is_some())?;
        pair(ctx, o.centre.as_ref().expect("checked"), &f("centre"))
    };
    let radius = || -> Result<f64, EnvironmentError> {
        need("radius", o.radius.is_some())?;
        let r = o.radius.as_ref().expect("checked");
        let v = *r.get_ref();
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(ctx.err(
                r.span(),
                f("radius"),
                format!("radius {v} is not allowed: it must be positive"),
            ))
        }
    };
    let rotation = || -> Result<f64, EnvironmentError> {
        match &o.rotation_deg {
            Some(r) if !r.get_ref().is_finite() => {
                Err(ctx.err(r.span(), f("rotation_deg"), "must be a finite number"))
            }
            Some(r) => Ok(*r.get_ref()),
            None => Ok(0.0),
        }
    };
    let shape = match kind {
        "polygon" => {
            need("vertices", o.vertices.is_some())?;
            let sv = o.vertices.as_ref().expect("checked");
            let mut vertices = Vec::with_capacity(sv.get_ref().len());
            for (k, p) in sv.get_ref().iter().enumerate() {
                match p.as_slice() {
                    &[x, y] if x.is_finite() && y.is_finite() => vertices.push([x, y]),
                    _ => {
                        return Err(ctx.err(
                            sv.span(),
                            f("vertices"),
                            format!("vertex {k} must be two finite numbers [x, y]"),
                        ));
                    }
                }
            }
            if vertices.len() < 3 {
                return Err(ctx.err(
                    sv.span(),
                    f("vertices"),
                    format!(
                        "a polygon needs at least 3 vertices, found {}",
                        vertices.len()
                    ),
                ));
            }
            let pts: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
            if let Some((a, b)) = polygon_self_intersection(&pts) {
                return Err(ctx.err(sv.span(), f("vertices"), format!(
                    "the polygon is self-intersecting: edge {a} (vertex {a} to {}) meets edge {b} (vertex {b} to {})",
                    (a + 1) % pts.len(),
                    (b + 1) % pts.len()
                )));
            }
            if polygon_double_area(&pts).abs() < 1e-12 {
                return Err(ctx.err(sv.span(), f("vertices"), "the polygon has no area"));
            }
            ShapeDef::Polygon { vertices }
        }
        "rectangle" => {
            let c = centre()?;
            need("size", o.size.is_some())?;
            let s = o.size.as_ref().expect("checked");
            let size = pair(ctx, s, &f("size"))?;
            if !(size[0] > 0.0 && size[1] > 0.0) {
                return Err(ctx.err(s.span(), f("size"), "width and height must be positive"));
            }
            ShapeDef::Rectangle {
                centre: c,
                size,
                rotation_deg: rotation()?,
            }
        }
        "regular" => {
            let c = centre()?;
            let r = radius()?;
            need("sides", o.sides.is_some())?;
            let s = o.sides.as_ref().expect("checked");
            if !(3..=1000).contains(s.get_ref()) {
                return Err(ctx.err(
                    s.span(),
                    f("sides"),
                    format!("{} sides is not allowed: use 3 to 1000", s.get_ref()),
                ));
            }
            ShapeDef::Regular {
                centre: c,
                radius: r,
                sides: *s.get_ref() as usize,
                rotation_deg: rotation()?,
            }
        }
        _ => ShapeDef::Disc {
            centre: centre()?,
            radius: radius()?,
        },
    };

    let class = match &o.class {
        None => ObjectClass::Repulsive,
        Some(c) => match c.get_ref().as_str() {
            "repulsive" | "obstacle" => ObjectClass::Repulsive,
            "attractive" | "target" => ObjectClass::Attractive,
            other => {
                return Err(ctx.err(
                    c.span(),
                    f("class"),
                    format!("unknown class {other:?}: use \"repulsive\" or \"attractive\""),
                ));
            }
        },
    };
    let colour = match &o.colour {
        None => Colour::Named(match class {
            ObjectClass::Repulsive => "blue".into(),
            ObjectClass::Attractive => "yellow".into(),
        }),
        Some(c) => {
            if c.get_ref().hue().is_none() {
                let names: Vec<&str> = crate::palette::PALETTE.iter().map(|(n, _)| *n).collect();
                return Err(ctx.err(
                    c.span(),
                    f("colour"),
                    format!(
                        "{:?} is not a colour: give a hue in [0, 360) or one of {}",
                        c.get_ref(),
                        names.join(", ")
                    ),
                ));
            }
            c.get_ref().clone()
        }
    };
    let touches_to_capture = match &o.touches_to_capture {
        None => 1,
        Some(t) if class == ObjectClass::Repulsive => {
            return Err(ctx.err(
                t.span(),
                f("touches_to_capture"),
                "only attractive objects are captured",
            ));
        }
        Some(t) if (1..=1_000_000).contains(t.get_ref()) => *t.get_ref() as u32,
        Some(t) => {
            return Err(ctx.err(
                t.span(),
                f("touches_to_capture"),
                format!("{} is not allowed: it must be at least 1", t.get_ref()),
            ));
        }
    };
    let motion = match &o.motion {
        None => None,
        Some(m) => {
            let v = m.get_ref().velocity;
            if !(v[0].is_finite() && v[1].is_finite()) || v[0].hypot(v[1]) >= 3.0 {
                return Err(ctx.err(
                    m.span(),
                    f("motion.velocity"),
                    "the velocity must be finite and shorter than 3 units per iteration",
                ));
            }
            Some(*m.get_ref())
        }
    };
    Ok(ObjectDef {
        name: o.name.clone(),
        shape,
        class,
        colour,
        touches_to_capture,
        motion,
    })
}
