//! The environment model: a validated environment and what it is made of (robot parameters,
//! start poses, objects and their shapes), as reading produces it and writing writes it.

use crate::geometry::Vec2;
use crate::palette::{Colour, OBSTACLE_HUE, TARGET_HUE};
use crate::pose::Pose;
use crate::shapes::Shape;
use sensorimotor::Readings;
use serde::{Deserialize, Serialize};

/// Thickness of the four wall rectangles placed just outside the room.
pub const WALL_THICKNESS: f64 = 10.0;

/// Names of the walls, in the order of their indices.
pub const WALL_NAMES: [&str; 4] = ["bottom", "right", "top", "left"];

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
        Self::for_readings(Readings::default())
    }
}

impl RobotParams {
    /// The robot under a reading set. The thesis gives neither the sensors' range nor the
    /// noise's σ beyond "σ ≅ size of the robot" (ch. 3.6): the study's set reads the size as
    /// the diameter (σ = 6) and reaches 70 units; the printed set, the radius (σ = 3) and 50.
    pub fn for_readings(readings: Readings) -> Self {
        let (range, noise_sigma) = match readings {
            Readings::Study => (70.0, 6.0),
            Readings::Printed => (50.0, 3.0),
        };
        Self {
            radius: 3.0,
            speed: 0.28,
            max_speed: 1.0,
            range,
            noise_sigma,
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
    /// The name a run picks the start by.
    pub name: String,
    /// x of the robot's centre, in world distance units.
    pub x: f64,
    /// y of the robot's centre, in world distance units (y up).
    pub y: f64,
    /// Heading in degrees counter-clockwise from +x.
    pub heading_deg: f64,
}

impl StartPose {
    /// The start as a [`Pose`].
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
    /// An obstacle: touching it is a collision (ch. 3.2).
    Repulsive,
    /// A target: touching it counts towards its capture (ch. 3.2).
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
    Polygon {
        /// The vertices, [x, y] each, without repeating the first.
        vertices: Vec<[f64; 2]>,
    },
    /// A rectangle of `size` = [width, height] centred on `centre`, rotated counter-clockwise.
    Rectangle {
        /// Centre, in world coordinates.
        centre: [f64; 2],
        /// Width along x and height along y before rotating, in distance units.
        size: [f64; 2],
        /// Counter-clockwise rotation about the centre, in degrees.
        #[serde(default, skip_serializing_if = "is_zero")]
        rotation_deg: f64,
    },
    /// A regular polygon inscribed in a circle of `radius`; at rotation 0 a vertex points to +x.
    Regular {
        /// Centre, in world coordinates.
        centre: [f64; 2],
        /// Radius of the circumscribed circle, in distance units.
        radius: f64,
        /// Number of sides (and of vertices).
        sides: usize,
        /// Counter-clockwise rotation about the centre, in degrees.
        #[serde(default, skip_serializing_if = "is_zero")]
        rotation_deg: f64,
    },
    /// An exact disc.
    Disc {
        /// Centre, in world coordinates.
        centre: [f64; 2],
        /// Radius, in distance units.
        radius: f64,
    },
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
    /// An optional name for the object (messages and editors).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The solid shape, as written in the file.
    #[serde(flatten)]
    pub shape: ShapeDef,
    /// Obstacle or target.
    pub class: ObjectClass,
    /// Hue in degrees, [0, 360).
    pub colour: Colour,
    /// Touches needed to capture (attractive objects only; 1 for obstacles).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub touches_to_capture: u32,
    /// Linear motion, if the object moves (ch. 6.5).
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

/// When a captured target leaves the world, relative to the frame of the iteration that
/// captured it (ch. 3.2: "When the robot reaches an attractive object ... this object is
/// removed"). The frame carries the capturing contact, and the contact's learning events read
/// the frame's colours: with `before_frame` its colour sensors see what lies behind the target
/// the robot is touching, and CI and AR learn that background as attractive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetRemoval {
    /// Removed as soon as it is captured, before the robots sense (the printed reading set).
    BeforeFrame,
    /// Removed after the robots have sensed: the capturing frame still shows it, and it is gone
    /// from the next iteration on (for sensing, touches and motion alike). The study's set.
    #[default]
    AfterFrame,
}

impl TargetRemoval {
    /// The removal a reading set prescribes: after the frame for the study's set, before it for
    /// the printed one.
    pub fn for_readings(readings: Readings) -> Self {
        match readings {
            Readings::Study => Self::AfterFrame,
            Readings::Printed => Self::BeforeFrame,
        }
    }

    pub(super) fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// A parsed, validated environment.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    pub(super) source_name: String,
    pub(super) name: String,
    pub(super) description: String,
    pub(super) size: [f64; 2],
    pub(super) walls: bool,
    pub(super) target_removal: TargetRemoval,
    pub(super) robot: RobotParams,
    pub(super) starts: Vec<StartPose>,
    pub(super) objects: Vec<ObjectDef>,
}

impl Environment {
    /// The name given in error messages (usually the file path).
    pub fn source_name(&self) -> &str {
        &self.source_name
    }

    /// The environment's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// A free-text description of the environment.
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

    /// Sets when captured targets leave, e.g. to give a drawn room the removal of the room it
    /// stands in for.
    pub fn set_target_removal(&mut self, removal: TargetRemoval) {
        self.target_removal = removal;
    }

    /// The objects in file order (walls are not among them).
    pub fn objects(&self) -> &[ObjectDef] {
        &self.objects
    }

    /// Mutable objects, for editors. Call [`Environment::check`] after changing them.
    pub fn objects_mut(&mut self) -> &mut Vec<ObjectDef> {
        &mut self.objects
    }

    /// The parameters every robot of the environment shares.
    pub fn robot_params(&self) -> &RobotParams {
        &self.robot
    }

    /// Mutable robot parameters (e.g. `noise_sigma = 0` for exact readings).
    pub fn robot_params_mut(&mut self) -> &mut RobotParams {
        &mut self.robot
    }

    /// The named start poses, in file order.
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
}

/// Whether a disc at `centre` of `radius` lies within a room of `size` (touching its edge
/// counts as inside; with walls, touching them is an overlap).
pub fn disc_inside_room(size: [f64; 2], centre: Vec2, radius: f64) -> bool {
    centre.x - radius >= 0.0
        && centre.y - radius >= 0.0
        && centre.x + radius <= size[0]
        && centre.y + radius <= size[1]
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
