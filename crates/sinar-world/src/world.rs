//! The simulation state machine: robots, objects, walls; one [`World::step`] per iteration.

use crate::environment::{Environment, Motion, ObjectClass, RobotParams, TargetRemoval};
use crate::fan::{FanScratch, NearEdges, RayFan, RobotColumns, Viewpoint};
use crate::geometry::{Aabb, Vec2, normalize_deg};
use crate::grid::{EdgeGrid, GridEdge};
use crate::motion::{Blocker, deepest_overlap};
use crate::normal::normal;
use crate::palette::{OBSTACLE_HUE, ROBOT_HUE};
use crate::robot_cells::{self, RobotCells};
use crate::sensors::{RayHit, RayReport, Space, body_ref, distance_reading, sensor_for_bearing};
use crate::shapes::Shape;
use crate::{CONTACT_EPS, Event, EventKind, ObjectRef, Pose, targets};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sinar_proto::{Contact, ContactKind, MotorCommand, SensorFrame};

/// Grid cell size in world units: a few robot diameters.
const GRID_CELL: f64 = 8.0;

/// Why a world could not be built or edited.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WorldError {
    #[error("robot {robot}: pose ({x}, {y}, {heading_deg}°) is not finite")]
    PoseNotFinite {
        robot: usize,
        x: f64,
        y: f64,
        heading_deg: f64,
    },
    #[error("robot {robot}: at ({x}, {y}) its disc overlaps or touches {what}")]
    PoseOverlaps {
        robot: usize,
        x: f64,
        y: f64,
        what: ObjectRef,
    },
    #[error("there is no object {0}")]
    NoSuchObject(usize),
    #[error("there is no robot {0}")]
    NoSuchRobot(usize),
    #[error("object {object} cannot go there: it would overlap robot {robot}")]
    ObjectOverlapsRobot { object: usize, robot: usize },
}

/// Whether an object is in the world right now (obstacles always are).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Presence {
    Present,
    /// Captured and gone until the round ends.
    Captured,
    /// Due to reappear, but a robot stands on its area.
    Waiting,
}

/// An object or wall as it is now.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectState {
    pub(crate) name: Option<String>,
    pub(crate) shape: Shape,
    pub(crate) aabb: Aabb,
    pub(crate) class: ObjectClass,
    pub(crate) hue: f64,
    pub(crate) touches_to_capture: u32,
    pub(crate) touches: u32,
    pub(crate) presence: Presence,
    pub(crate) motion: Option<Motion>,
    pub(crate) wall: bool,
}

impl ObjectState {
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    /// The current shape in world coordinates.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }
    pub fn class(&self) -> ObjectClass {
        self.class
    }
    /// Hue in degrees.
    pub fn hue(&self) -> f64 {
        self.hue
    }
    pub fn presence(&self) -> Presence {
        self.presence
    }
    /// Whether the object can be seen and touched now.
    pub fn is_present(&self) -> bool {
        self.presence == Presence::Present
    }
    /// Touches so far towards the next capture.
    pub fn touches(&self) -> u32 {
        self.touches
    }
    pub fn touches_to_capture(&self) -> u32 {
        self.touches_to_capture
    }
    /// Current motion (the velocity flips on each bounce), if the object moves.
    pub fn motion(&self) -> Option<Motion> {
        self.motion
    }
    pub fn is_wall(&self) -> bool {
        self.wall
    }

    fn set_shape(&mut self, shape: Shape) {
        self.aabb = shape.aabb();
        self.shape = shape;
    }
}

/// A robot as it is now.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    pub pose: Pose,
    pub speed: f64,
    pub radius: f64,
}

/// The simulation. See the crate documentation for the rules.
#[derive(Clone, Debug)]
pub struct World {
    params: RobotParams,
    size: [f64; 2],
    n_objects: usize,
    /// Environment objects first, then the walls.
    bodies: Vec<ObjectState>,
    robots: Vec<RobotState>,
    frames: Vec<SensorFrame>,
    events: Vec<Event>,
    iteration: u64,
    angles_deg: Vec<f64>,
    /// The rays relative to a heading of 0, cast together (`fan.rs`).
    fan: RayFan,
    fan_scratch: FanScratch,
    /// The robots as [`RayFan::cast`] reads them, filled at the start of each sensing pass.
    robot_columns: RobotColumns,
    /// Each robot's static edges nearby, reused while it stays near where they were gathered.
    near_edges: Vec<NearEdges>,
    grid: EdgeGrid,
    dynamic: Vec<usize>,
    rng: ChaCha8Rng,
    /// The standard deviation of the sensor noise, when there is noise.
    noise: Option<f64>,
    scratch: Shape,
    /// The robots' centres at the start of the motion phase, sorted into cells
    /// (`robot_cells.rs`), when there are enough robots; with the reused buffer of a query.
    motion_cells: RobotCells,
    /// What a query of `motion_cells` adds to the moving robot's radius; `None` without them.
    motion_reach: Option<f64>,
    /// From how many robots on the cells are used ([`robot_cells::MIN_ROBOTS`]; tests compare
    /// with a world that never uses them).
    min_robots_for_cells: usize,
    /// Reused list of the robots a moving robot could touch (no allocation per step).
    near_motion: Vec<usize>,
    observed: bool,
    target_removal: TargetRemoval,
    /// Targets captured this iteration and still to be removed after sensing
    /// ([`TargetRemoval::AfterFrame`]).
    captured_this_iteration: Vec<usize>,
}

impl World {
    /// A world of `env` with one robot per pose; `seed` drives the sensor noise.
    pub fn new(env: &Environment, poses: &[Pose], seed: u64) -> Result<World, WorldError> {
        let params = env.robot_params().clone();
        let mut bodies: Vec<ObjectState> = env
            .objects()
            .iter()
            .map(|o| {
                let shape = o.shape.to_shape();
                ObjectState {
                    name: o.name.clone(),
                    aabb: shape.aabb(),
                    shape,
                    class: o.class,
                    hue: o.hue(),
                    touches_to_capture: o.touches_to_capture.max(1),
                    touches: 0,
                    presence: Presence::Present,
                    motion: o.motion,
                    wall: false,
                }
            })
            .collect();
        let n_objects = bodies.len();
        for shape in env.wall_shapes() {
            bodies.push(ObjectState {
                name: None,
                aabb: shape.aabb(),
                shape,
                class: ObjectClass::Repulsive,
                hue: OBSTACLE_HUE,
                touches_to_capture: 1,
                touches: 0,
                presence: Presence::Present,
                motion: None,
                wall: true,
            });
        }
        let mut robots: Vec<RobotState> = Vec::with_capacity(poses.len());
        for (i, p) in poses.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite() && p.heading_deg.is_finite()) {
                return Err(WorldError::PoseNotFinite {
                    robot: i,
                    x: p.x,
                    y: p.y,
                    heading_deg: p.heading_deg,
                });
            }
            if let Some(b) =
                deepest_overlap(&bodies, &robots, None, None, p.position(), params.radius)
            {
                let what = match b {
                    Blocker::Body(b) => body_ref(b, n_objects),
                    Blocker::Robot(j) => ObjectRef::Robot(j),
                };
                return Err(WorldError::PoseOverlaps {
                    robot: i,
                    x: p.x,
                    y: p.y,
                    what,
                });
            }
            robots.push(RobotState {
                pose: Pose::new(p.x, p.y, p.heading_deg.rem_euclid(360.0)),
                speed: params.speed,
                radius: params.radius,
            });
        }
        let robots_len = robots.len();
        let noise = (params.noise_sigma > 0.0).then_some(params.noise_sigma);
        let mut world = World {
            angles_deg: params.sensor_angles_deg(),
            fan: RayFan::new(
                &params.sensor_angles_deg(),
                params
                    .sensor_angles_deg()
                    .into_iter()
                    .map(Vec2::from_angle_deg)
                    .collect(),
            ),
            fan_scratch: FanScratch::default(),
            robot_columns: RobotColumns::default(),
            near_edges: vec![NearEdges::default(); robots.len()],
            frames: vec![SensorFrame::empty(params.rays); robots.len()],
            events: Vec::with_capacity(16 * robots.len().max(1)),
            params,
            size: env.size(),
            n_objects,
            bodies,
            robots,
            iteration: 0,
            grid: EdgeGrid::build(Vec::new(), GRID_CELL, GRID_CELL),
            dynamic: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            noise,
            scratch: Shape::Polygon {
                vertices: Vec::new(),
            },
            motion_cells: RobotCells::default(),
            motion_reach: None,
            min_robots_for_cells: robot_cells::MIN_ROBOTS,
            near_motion: Vec::with_capacity(robots_len),
            observed: false,
            target_removal: env.target_removal(),
            captured_this_iteration: Vec::with_capacity(n_objects),
        };
        world.rebuild_grid();
        Ok(world)
    }

    /// Puts every static polygon's edges in the grid; discs and moving objects go to the short
    /// list tested on every ray.
    fn rebuild_grid(&mut self) {
        let mut edges = Vec::new();
        self.dynamic.clear();
        for (b, body) in self.bodies.iter().enumerate() {
            match (&body.shape, body.motion) {
                (Shape::Polygon { vertices }, None) => {
                    let n = vertices.len();
                    for i in 0..n {
                        edges.push(GridEdge {
                            a: vertices[i],
                            b: vertices[(i + 1) % n],
                            owner: b as u32,
                        });
                    }
                }
                _ => self.dynamic.push(b),
            }
        }
        // Gathering cells about one sensing reach wide: a robot's reach box covers 2-3 per axis.
        let reach = self.params.radius + self.params.range;
        self.grid = EdgeGrid::build(edges, GRID_CELL, reach);
    }

    fn space(&self) -> Space<'_> {
        Space {
            grid: &self.grid,
            bodies: &self.bodies,
            dynamic: &self.dynamic,
            robots: &self.robots,
            near_robots: None,
            n_objects: self.n_objects,
            robot_hue: ROBOT_HUE,
        }
    }

    /// The frames before the first step (iteration 0). Later calls return the latest frames.
    pub fn observe(&mut self) -> &[SensorFrame] {
        if !self.observed {
            self.observed = true;
            self.sense_all();
        }
        &self.frames
    }

    /// Advances one iteration: robots turn and move in index order, then moving objects move,
    /// then waiting targets reappear, then every robot senses. A missing command counts as
    /// [`MotorCommand::default`]; extra commands are ignored.
    pub fn step(&mut self, commands: &[MotorCommand]) -> &[SensorFrame] {
        self.observed = true;
        self.iteration += 1;
        self.events.clear();
        for f in &mut self.frames {
            f.iteration = self.iteration;
            f.contact = None;
        }
        self.sort_robots_into_cells();
        for i in 0..self.robots.len() {
            let command = commands.get(i).copied().unwrap_or_default();
            self.move_robot(i, command);
        }
        self.move_objects();
        self.reappear_waiting_targets();
        self.sense_all();
        for i in 0..self.captured_this_iteration.len() {
            targets::remove(&mut self.bodies, self.captured_this_iteration[i]);
        }
        self.captured_this_iteration.clear();
        &self.frames
    }

    /// [`World::step`], returning owned frames.
    pub fn step_vec(&mut self, commands: &[MotorCommand]) -> Vec<SensorFrame> {
        self.step(commands).to_vec()
    }

    /// The latest frames, one per robot.
    pub fn frames(&self) -> &[SensorFrame] {
        &self.frames
    }

    /// The events of the last step.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Takes the events of the last step out of the world.
    pub fn drain_events(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    /// Iterations done so far.
    pub fn iteration(&self) -> u64 {
        self.iteration
    }

    pub fn robots(&self) -> &[RobotState] {
        &self.robots
    }

    /// The environment's objects as they are now (moved, captured), in file order.
    pub fn objects(&self) -> &[ObjectState] {
        &self.bodies[..self.n_objects]
    }

    /// The walls (bottom, right, top, left), or none.
    pub fn walls(&self) -> &[ObjectState] {
        &self.bodies[self.n_objects..]
    }

    /// Room size [width, height].
    pub fn size(&self) -> [f64; 2] {
        self.size
    }

    /// Ray angles relative to the heading, degrees (ray 0 on the right).
    pub fn sensor_angles_deg(&self) -> &[f64] {
        &self.angles_deg
    }

    pub fn robot_params(&self) -> &RobotParams {
        &self.params
    }

    /// Moves object `index` so that its reference point (disc centre, polygon centroid) is at
    /// (x, y). Refused if it would overlap a robot; overlapping other objects is allowed (an
    /// editor's choice).
    pub fn set_object_position(&mut self, index: usize, x: f64, y: f64) -> Result<(), WorldError> {
        let centre = self
            .objects()
            .get(index)
            .ok_or(WorldError::NoSuchObject(index))?
            .shape
            .centre();
        self.move_object(index, x - centre.x, y - centre.y)
    }

    /// Moves object `index` by (dx, dy); see [`World::set_object_position`].
    pub fn move_object(&mut self, index: usize, dx: f64, dy: f64) -> Result<(), WorldError> {
        if index >= self.n_objects || !(dx.is_finite() && dy.is_finite()) {
            return Err(WorldError::NoSuchObject(index));
        }
        let mut shape = self.bodies[index].shape.clone();
        shape.translate(Vec2::new(dx, dy));
        for (j, r) in self.robots.iter().enumerate() {
            if shape.disc_gap(r.pose.position(), r.radius) < CONTACT_EPS {
                return Err(WorldError::ObjectOverlapsRobot {
                    object: index,
                    robot: j,
                });
            }
        }
        self.bodies[index].set_shape(shape);
        if self.bodies[index].motion.is_none() && self.bodies[index].shape.is_polygon() {
            self.rebuild_grid();
        }
        Ok(())
    }

    /// Places robot `index` at `pose` (for editors); refused if its disc would overlap anything.
    pub fn set_robot_pose(&mut self, index: usize, pose: Pose) -> Result<(), WorldError> {
        if index >= self.robots.len() {
            return Err(WorldError::NoSuchRobot(index));
        }
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.heading_deg.is_finite()) {
            return Err(WorldError::PoseNotFinite {
                robot: index,
                x: pose.x,
                y: pose.y,
                heading_deg: pose.heading_deg,
            });
        }
        let r = self.robots[index].radius;
        if let Some(b) = deepest_overlap(
            &self.bodies,
            &self.robots,
            None,
            Some(index),
            pose.position(),
            r,
        ) {
            return Err(WorldError::PoseOverlaps {
                robot: index,
                x: pose.x,
                y: pose.y,
                what: self.blocker_ref(b),
            });
        }
        self.robots[index].pose = Pose::new(pose.x, pose.y, pose.heading_deg.rem_euclid(360.0));
        Ok(())
    }

    /// The nearest hit along a ray from `origin` at `angle_deg` (absolute) within `max_range`
    /// of the origin, ignoring robot `ignore_robot` (the caster). Uses the grid.
    pub fn cast_ray(
        &self,
        origin: Vec2,
        angle_deg: f64,
        max_range: f64,
        ignore_robot: Option<usize>,
    ) -> Option<RayHit> {
        self.space().cast(
            origin,
            Vec2::from_angle_deg(angle_deg),
            max_range,
            ignore_robot,
        )
    }

    /// [`World::cast_ray`] by testing every edge (the reference implementation).
    pub fn cast_brute_force(
        &self,
        origin: Vec2,
        angle_deg: f64,
        max_range: f64,
        ignore_robot: Option<usize>,
    ) -> Option<RayHit> {
        self.space().cast_brute_force(
            origin,
            Vec2::from_angle_deg(angle_deg),
            max_range,
            ignore_robot,
        )
    }

    /// The true (noise-free) hit of every ray of robot `robot`, cast together as sensing does
    /// (`fan.rs`).
    pub fn scan(&self, robot: usize) -> Result<Vec<Option<RayHit>>, WorldError> {
        self.scan_with(robot, false)
    }

    /// [`World::scan`] with one grid traversal per ray along the same directions: the
    /// reference the fan is tested against.
    pub fn scan_per_ray(&self, robot: usize) -> Result<Vec<Option<RayHit>>, WorldError> {
        self.scan_with(robot, true)
    }

    fn scan_with(&self, robot: usize, per_ray: bool) -> Result<Vec<Option<RayHit>>, WorldError> {
        let r = self
            .robots
            .get(robot)
            .ok_or(WorldError::NoSuchRobot(robot))?;
        let max_t = r.radius + self.params.range;
        let origin = r.pose.position();
        let (sin, cos) = r.pose.heading_deg.to_radians().sin_cos();
        // Every robot: the reference has no broad phase (the fan runs its own).
        let space = self.space();
        let mut hits = vec![None; self.fan.len()];
        if per_ray {
            for (k, hit) in hits.iter_mut().enumerate() {
                *hit = space.cast(origin, self.fan.direction(k, sin, cos), max_t, Some(robot));
            }
        } else {
            let from = Viewpoint {
                origin,
                sin,
                cos,
                max_t,
                ignore: Some(robot),
            };
            let (mut scratch, mut near) = (FanScratch::default(), NearEdges::default());
            self.fan.cast(
                &space,
                &RobotColumns::new(&self.robots, max_t),
                &from,
                &mut scratch,
                &mut near,
                |k, hit| hits[k] = hit,
            );
        }
        Ok(hits)
    }

    /// Every ray of robot `robot`: true geometry plus the readings of the latest frame.
    pub fn ray_report(&self, robot: usize) -> Result<Vec<RayReport>, WorldError> {
        let r = self
            .robots
            .get(robot)
            .ok_or(WorldError::NoSuchRobot(robot))?;
        let frame = &self.frames[robot];
        // The same casts as sensing, so the report shows what the readings came from.
        let hits = self.scan(robot)?;
        Ok(self
            .angles_deg
            .iter()
            .zip(hits)
            .enumerate()
            .map(|(i, (&a, hit))| {
                let world_angle = r.pose.heading_deg + a;
                RayReport {
                    index: i,
                    angle_deg: a,
                    world_angle_deg: world_angle,
                    range: hit.map(|h| h.distance),
                    object: hit.map(|h| h.object),
                    hue: hit.map(|h| h.hue),
                    distance_reading: frame.distances[i],
                    colour_reading: frame.colours[i],
                }
            })
            .collect())
    }

    fn blocker_ref(&self, b: Blocker) -> ObjectRef {
        match b {
            Blocker::Body(b) => body_ref(b, self.n_objects),
            Blocker::Robot(j) => ObjectRef::Robot(j),
        }
    }

    /// Registers a contact for `robot` unless it already has one this iteration (first wins).
    /// Returns whether it was registered.
    fn register_contact(
        &mut self,
        robot: usize,
        kind: ContactKind,
        bearing_deg: f64,
        object: ObjectRef,
    ) -> bool {
        if self.frames[robot].contact.is_some() {
            return false;
        }
        let sensor = sensor_for_bearing(bearing_deg, self.params.rays, self.params.fov_deg);
        self.frames[robot].contact = Some(Contact { kind, sensor });
        let p = self.robots[robot].pose;
        self.events.push(Event {
            iteration: self.iteration,
            robot,
            kind: match kind {
                ContactKind::Repulsive => EventKind::RepulsiveContact { sensor },
                ContactKind::Attractive => EventKind::AttractiveContact { sensor },
            },
            object,
            position: (p.x, p.y),
        });
        true
    }

    /// Counts a touch of body `b` by `robot` and handles a capture.
    /// A target captured earlier in the same iteration is still in place until the robots have
    /// sensed ([`TargetRemoval::AfterFrame`]): it blocks and registers contacts, but its
    /// touches no longer count.
    fn touch_target(&mut self, robot: usize, b: usize) {
        if self.captured_this_iteration.contains(&b) {
            return;
        }
        if targets::touch(&mut self.bodies, b) {
            match self.target_removal {
                TargetRemoval::BeforeFrame => targets::remove(&mut self.bodies, b),
                TargetRemoval::AfterFrame => self.captured_this_iteration.push(b),
            }
            let p = self.robots[robot].pose;
            self.events.push(Event {
                iteration: self.iteration,
                robot,
                kind: EventKind::Capture,
                object: body_ref(b, self.n_objects),
                position: (p.x, p.y),
            });
        }
    }

    /// Rebuilds the grid of robot centres for this step's motion, when there are enough robots
    /// for it to pay (`robot_cells.rs`).
    fn sort_robots_into_cells(&mut self) {
        self.motion_reach = None;
        let max_speed = self.params.max_speed;
        if self.robots.len() < self.min_robots_for_cells || !max_speed.is_finite() {
            return;
        }
        let widest = self.robots.iter().map(|r| r.radius).fold(0.0, f64::max);
        let robots = &self.robots;
        self.motion_cells.rebuild(
            robots.len(),
            |i| robots[i].pose.position(),
            2.0 * widest + max_speed + 2.0,
        );
        // `deepest_overlap`'s broad phase for the widest robot, plus the motion of the phase.
        self.motion_reach = Some(widest + CONTACT_EPS + 1.0 + max_speed * (1.0 + 1e-9) + 1e-9);
    }

    /// Lists in `near_motion` the robots a disc at `centre` moving in this step's motion phase
    /// could touch; `false` (test every robot) without the grid. Every robot moves at most
    /// `max_speed` in the phase, so the query around the centres at its start is widened by
    /// that much (in `motion_reach`).
    fn find_robots_near_motion(&mut self, centre: Vec2, radius: f64) -> bool {
        let Some(extra) = self.motion_reach else {
            return false;
        };
        self.motion_cells
            .near(centre, radius + extra, &mut self.near_motion);
        true
    }

    fn move_robot(&mut self, i: usize, command: MotorCommand) {
        let mut turn = if command.direction_deg.is_finite() {
            command.direction_deg
        } else {
            0.0
        };
        if let Some(m) = self.params.max_turn_deg {
            turn = turn.clamp(-m, m);
        }
        let dv = if command.velocity_delta.is_finite() {
            command.velocity_delta
        } else {
            0.0
        };
        let robot = &mut self.robots[i];
        robot.pose.heading_deg = (robot.pose.heading_deg + turn).rem_euclid(360.0);
        robot.speed = (robot.speed + dv).clamp(0.0, self.params.max_speed);
        if robot.speed == 0.0 {
            return;
        }
        let heading = robot.pose.heading_deg;
        let from = robot.pose.position();
        let attempted = from + Vec2::from_angle_deg(heading) * robot.speed;
        let radius = robot.radius;
        let near = self
            .find_robots_near_motion(attempted, radius)
            .then_some(&self.near_motion[..]);
        let blocker = deepest_overlap(&self.bodies, &self.robots, near, Some(i), attempted, radius);
        let Some(blocker) = blocker else {
            let robot = &mut self.robots[i];
            robot.pose.x = attempted.x;
            robot.pose.y = attempted.y;
            return;
        };
        // Blocked: the robot stays where it is and feels the contact.
        match blocker {
            Blocker::Body(b) => {
                // The touched point is where the attempted disc meets the object; its bearing
                // is taken from where the robot stays, since that is where its contact sensors
                // are. From there a point that blocked a forward move is always in front
                // (|bearing| < 90°): a static object can never make a rear contact. Measured
                // from the attempted centre, a vertex passed at a grazing angle could read just
                // over 90° and leave the robot pressing forward with no reflex, for ever.
                let point = self.bodies[b].shape.closest_point(attempted);
                let bearing = normalize_deg((point - from).angle_deg() - heading);
                let attractive = self.bodies[b].class == ObjectClass::Attractive;
                let kind = if attractive {
                    ContactKind::Attractive
                } else {
                    ContactKind::Repulsive
                };
                if self.register_contact(i, kind, bearing, body_ref(b, self.n_objects))
                    && attractive
                {
                    self.touch_target(i, b);
                }
            }
            Blocker::Robot(j) => {
                let other = self.robots[j];
                let towards = other.pose.position() - attempted;
                let len = towards.length().max(f64::MIN_POSITIVE);
                let bearing = normalize_deg((other.pose.position() - from).angle_deg() - heading);
                self.register_contact(i, ContactKind::Repulsive, bearing, ObjectRef::Robot(j));
                // The robot that was run into feels it too.
                let point = attempted + towards * (radius / len);
                let bearing_j = normalize_deg(
                    (point - other.pose.position()).angle_deg() - other.pose.heading_deg,
                );
                self.register_contact(j, ContactKind::Repulsive, bearing_j, ObjectRef::Robot(i));
            }
        }
    }

    /// Each present moving object tries to translate by its velocity; a move that would overlap
    /// anything is not made, and the velocity reverses (bounce) or drops to zero. Robots it
    /// would have hit feel a contact.
    fn move_objects(&mut self) {
        for b in 0..self.bodies.len() {
            let Some(motion) = self.bodies[b].motion else {
                continue;
            };
            if !self.bodies[b].is_present()
                || (motion.velocity[0] == 0.0 && motion.velocity[1] == 0.0)
            {
                continue;
            }
            let v = Vec2::new(motion.velocity[0], motion.velocity[1]);
            // Polygons are moved into a reused scratch shape so stepping does not allocate.
            let is_disc = !self.bodies[b].shape.is_polygon();
            let trial = if is_disc {
                let mut t = self.bodies[b].shape.clone();
                t.translate(v);
                t
            } else {
                let mut t = std::mem::replace(
                    &mut self.scratch,
                    Shape::Polygon {
                        vertices: Vec::new(),
                    },
                );
                self.bodies[b].shape.translated_into(v, &mut t);
                t
            };
            let trial_box = trial.aabb();
            let mut blocked = self.bodies.iter().enumerate().any(|(o, other)| {
                o != b
                    && other.is_present()
                    && other.aabb.overlaps(&trial_box, CONTACT_EPS)
                    && trial.gap(&other.shape) < CONTACT_EPS
            });
            for j in 0..self.robots.len() {
                let r = self.robots[j];
                if trial.disc_gap(r.pose.position(), r.radius) < CONTACT_EPS {
                    blocked = true;
                    let point = trial.closest_point(r.pose.position());
                    let bearing =
                        normalize_deg((point - r.pose.position()).angle_deg() - r.pose.heading_deg);
                    let attractive = self.bodies[b].class == ObjectClass::Attractive;
                    let kind = if attractive {
                        ContactKind::Attractive
                    } else {
                        ContactKind::Repulsive
                    };
                    if self.register_contact(j, kind, bearing, body_ref(b, self.n_objects))
                        && attractive
                    {
                        self.touch_target(j, b);
                    }
                }
            }
            if blocked {
                let m = self.bodies[b].motion.as_mut().expect("moving");
                m.velocity = if m.bounce {
                    [-m.velocity[0], -m.velocity[1]]
                } else {
                    [0.0, 0.0]
                };
                if !is_disc {
                    self.scratch = trial;
                }
            } else {
                let body = &mut self.bodies[b];
                let old = std::mem::replace(&mut body.shape, trial);
                body.aabb = trial_box;
                if !is_disc {
                    self.scratch = old;
                }
            }
        }
    }

    fn reappear_waiting_targets(&mut self) {
        for body in &mut self.bodies {
            if body.presence == Presence::Waiting
                && self
                    .robots
                    .iter()
                    .all(|r| body.shape.disc_gap(r.pose.position(), r.radius) >= CONTACT_EPS)
            {
                body.presence = Presence::Present;
            }
        }
    }

    fn sense_all(&mut self) {
        let max_t = self.params.radius + self.params.range;
        let (radius, range) = (self.params.radius, self.params.range);
        let mut scratch = std::mem::take(&mut self.fan_scratch);
        self.robot_columns.fill(&self.robots, max_t);
        for i in 0..self.robots.len() {
            let r = self.robots[i];
            let origin = r.pose.position();
            // One sin/cos per robot: the fan rotates its precomputed relative directions.
            let (sin, cos) = r.pose.heading_deg.to_radians().sin_cos();
            let space = Space {
                grid: &self.grid,
                bodies: &self.bodies,
                dynamic: &self.dynamic,
                robots: &self.robots,
                // The fan runs the robots' broad phase itself.
                near_robots: None,
                n_objects: self.n_objects,
                robot_hue: ROBOT_HUE,
            };
            let frame = &mut self.frames[i];
            let (noise, rng) = (self.noise, &mut self.rng);
            let from = Viewpoint {
                origin,
                sin,
                cos,
                max_t,
                ignore: Some(i),
            };
            let near_edges = &mut self.near_edges[i];
            self.fan.cast(
                &space,
                &self.robot_columns,
                &from,
                &mut scratch,
                near_edges,
                |k, hit| {
                    // One noise draw per ray that hits, in ray order.
                    let (d, c) = match hit {
                        Some(h) => {
                            let noise = noise.map_or(0.0, |sd| normal(rng, 0.0, sd));
                            (
                                distance_reading(h.distance, noise, radius, range),
                                h.hue / 360.0,
                            )
                        }
                        None => (1.0, 0.0),
                    };
                    frame.distances[k] = d;
                    frame.colours[k] = c;
                },
            );
        }
        self.fan_scratch = scratch;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crowded room: about 50 robots on a lattice among a few obstacles.
    fn crowd() -> World {
        let mut text = String::from(
            "size = [120, 100]\n[robot]\nnoise_sigma = 3\n\
             [[object]]\nshape = \"rectangle\"\ncentre = [60, 50]\nsize = [10, 30]\n\
             [[object]]\nshape = \"disc\"\ncentre = [25, 75]\nradius = 6\n",
        );
        text.push_str("[[start]]\nname = \"a\"\nx = 8\ny = 8\n");
        let env = Environment::from_toml_str(&text, "crowd.toml").unwrap();
        let mut poses = Vec::new();
        for i in 0..10 {
            for j in 0..6 {
                let (x, y) = (8.0 + 11.0 * i as f64, 7.0 + 16.0 * j as f64);
                let clear_of_disc = (x - 25.0).hypot(y - 75.0) > 11.0;
                if clear_of_disc && ((x - 60.0).abs() > 13.0 || (y - 50.0).abs() > 21.0) {
                    poses.push(Pose::new(x, y, (37 * (i + j)) as f64));
                }
            }
        }
        World::new(&env, &poses, 11).unwrap()
    }

    /// The grid of robot centres changes no collision: a crowd steps as it does when every robot
    /// is tested, frame for frame and event for event.
    #[test]
    fn motion_cells_change_no_step() {
        let mut with_cells = crowd();
        assert!(with_cells.robots.len() >= robot_cells::MIN_ROBOTS);
        let mut every_robot = with_cells.clone();
        every_robot.min_robots_for_cells = usize::MAX;
        let mut rng = crate::test_rng::Xs(0x2545_F491_4F6C_DD1D);
        let mut next = move || rng.next_f64();
        let mut robot_contacts = 0;
        for step in 0..1500 {
            let commands: Vec<MotorCommand> = (0..with_cells.robots.len())
                .map(|_| MotorCommand {
                    direction_deg: 60.0 * next() - 30.0,
                    velocity_delta: 0.4 * next() - 0.15,
                })
                .collect();
            let a = with_cells.step(&commands).to_vec();
            let b = every_robot.step(&commands).to_vec();
            assert!(with_cells.motion_reach.is_some() && every_robot.motion_reach.is_none());
            if let Some(r) = (0..a.len()).find(|&r| a[r] != b[r]) {
                panic!("step {step}: robot {r}'s frame differs");
            }
            assert_eq!(with_cells.events(), every_robot.events(), "step {step}");
            assert_eq!(with_cells.robots, every_robot.robots, "step {step}");
            robot_contacts += with_cells
                .events()
                .iter()
                .filter(|e| matches!(e.object, ObjectRef::Robot(_)))
                .count();
        }
        assert!(
            robot_contacts > 100,
            "robots should run into each other: {robot_contacts}"
        );
    }
}
