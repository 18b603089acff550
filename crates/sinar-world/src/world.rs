//! The simulation state machine: robots, objects, walls; one [`World::step`] per iteration.

use crate::bodies::{ObjectRef, ObjectState, Presence, RobotState, body_ref};
use crate::environment::{Environment, ObjectClass, RobotParams, TargetRemoval, disc_inside_room};
use crate::events::{Event, EventKind};
use crate::fan::{FanScratch, NearEdges, RayFan, RobotColumns, Viewpoint};
use crate::geometry::{Vec2, normalize_deg};
use crate::grid::{EdgeGrid, GridEdge};
use crate::motion::{Blocker, deepest_overlap};
use crate::normal::normal;
use crate::palette::ROBOT_HUE;
use crate::pose::Pose;
use crate::robot_cells::{self, RobotCells};
use crate::sensors::{RayHit, RayReport, Space, distance_reading, sensor_for_bearing};
use crate::shapes::{CONTACT_EPS, Shape};
use crate::targets;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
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
    #[error(
        "robot {robot}: at ({x}, {y}) its disc (radius {radius}) is not inside the {width}×{height} room"
    )]
    PoseOutsideRoom {
        robot: usize,
        x: f64,
        y: f64,
        radius: f64,
        width: f64,
        height: f64,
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

/// The simulation. See the crate documentation for the rules.
///
/// Cloning a world copies its state and starts the clone with empty [`Scratch`]: the clone steps
/// exactly as the original would.
#[derive(Clone, Debug)]
pub struct World {
    params: RobotParams,
    size: [f64; 2],
    n_objects: usize,
    /// Environment objects first, then the walls.
    bodies: Vec<ObjectState>,
    robots: Vec<RobotState>,
    frames: Vec<SensorFrame>,
    /// What the frames' distance readings came from: the true distance from each robot's centre
    /// to each ray's hit (infinite for no hit within range), `[robot][ray]`, from the latest
    /// sensing. Never shown to a controller; diagnostics read it.
    true_ranges: Vec<f64>,
    events: Vec<Event>,
    iteration: u64,
    angles_deg: Vec<f64>,
    /// The rays relative to a heading of 0, cast together (`fan.rs`).
    fan: RayFan,
    /// The static polygons' edges, rebuilt when one of them is moved.
    grid: EdgeGrid,
    /// The bodies not in the grid (discs and moving objects), in index order.
    dynamic: Vec<usize>,
    rng: ChaCha8Rng,
    /// The standard deviation of the sensor noise, when there is noise.
    noise: Option<f64>,
    /// From how many robots on the cells are used ([`robot_cells::MIN_ROBOTS`]; tests compare
    /// with a world that never uses them).
    min_robots_for_cells: usize,
    observed: bool,
    /// When captured targets leave the world.
    target_removal: TargetRemoval,
    scratch: Scratch,
}

/// Buffers a step reuses so that stepping does not allocate. Nothing in them outlives the phase
/// of the step that fills them or changes an answer (a robot's `near_edges` only saves
/// gathering its edges again), so a clone starts empty instead of copying them.
#[derive(Debug)]
struct Scratch {
    fan: FanScratch,
    /// The robots as [`RayFan::cast`] reads them, filled at the start of each sensing pass.
    robot_columns: RobotColumns,
    /// Each robot's static edges nearby, reused while it stays near where they were gathered.
    near_edges: Vec<NearEdges>,
    /// A moving polygon's trial position.
    polygon: Shape,
    /// The robots' centres at the start of the motion phase, sorted into cells
    /// (`robot_cells.rs`), when there are enough robots; with the reused buffer of a query.
    motion_cells: RobotCells,
    /// What a query of `motion_cells` adds to the moving robot's radius; `None` without them.
    motion_reach: Option<f64>,
    /// The robots a moving robot could touch.
    near_motion: Vec<usize>,
    /// Targets captured this step, removed once the robots have sensed
    /// ([`TargetRemoval::AfterFrame`]).
    captured: Vec<usize>,
}

impl Default for Scratch {
    fn default() -> Scratch {
        Scratch {
            fan: FanScratch::default(),
            robot_columns: RobotColumns::default(),
            near_edges: Vec::new(),
            polygon: Shape::Polygon {
                vertices: Vec::new(),
            },
            motion_cells: RobotCells::default(),
            motion_reach: None,
            near_motion: Vec::new(),
            captured: Vec::new(),
        }
    }
}

impl Clone for Scratch {
    fn clone(&self) -> Scratch {
        Scratch::default()
    }
}

impl World {
    /// A world of `env` with one robot per pose; `seed` drives the sensor noise.
    pub fn new(env: &Environment, poses: &[Pose], seed: u64) -> Result<World, WorldError> {
        let params = env.robot_params().clone();
        let mut bodies: Vec<ObjectState> =
            env.objects().iter().map(ObjectState::from_def).collect();
        let n_objects = bodies.len();
        bodies.extend(env.wall_shapes().into_iter().map(ObjectState::wall));
        let mut robots: Vec<RobotState> = Vec::with_capacity(poses.len());
        for (i, p) in poses.iter().enumerate() {
            let place = Place {
                bodies: &bodies,
                robots: &robots,
                n_objects,
                size: env.size(),
            };
            place.check(i, None, *p, params.radius)?;
            robots.push(RobotState {
                pose: Pose::new(p.x, p.y, p.heading_deg.rem_euclid(360.0)),
                speed: params.speed,
                radius: params.radius,
            });
        }
        let noise = (params.noise_sigma > 0.0).then_some(params.noise_sigma);
        let scratch = Scratch {
            near_edges: vec![NearEdges::default(); robots.len()],
            near_motion: Vec::with_capacity(robots.len()),
            captured: Vec::with_capacity(n_objects),
            ..Scratch::default()
        };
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
            frames: vec![SensorFrame::empty(params.rays); robots.len()],
            true_ranges: vec![f64::INFINITY; params.rays * robots.len()],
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
            min_robots_for_cells: robot_cells::MIN_ROBOTS,
            observed: false,
            target_removal: env.target_removal(),
            scratch,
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
        for i in 0..self.scratch.captured.len() {
            targets::remove(&mut self.bodies, self.scratch.captured[i]);
        }
        self.scratch.captured.clear();
        &self.frames
    }

    /// The latest frames, one per robot.
    pub fn frames(&self) -> &[SensorFrame] {
        &self.frames
    }

    /// The true distance from robot `robot`'s centre to what each of its rays hit in the latest
    /// sensing, before noise and clamping (infinite where nothing lies within range): what its
    /// frame's distance readings came from.
    pub fn true_ranges(&self, robot: usize) -> &[f64] {
        let rays = self.params.rays;
        &self.true_ranges[robot * rays..(robot + 1) * rays]
    }

    /// The gap between robot `robot`'s rim and the nearest present target (infinite when none
    /// is present). A diagnostic's measure; never shown to a controller.
    pub fn nearest_target_gap(&self, robot: usize) -> f64 {
        let position = self.robots[robot].pose.position();
        let radius = self.params.radius;
        self.objects()
            .iter()
            .filter(|o| o.class() == ObjectClass::Attractive && o.is_present())
            .map(|o| o.shape().disc_gap(position, radius))
            .fold(f64::INFINITY, f64::min)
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
        let place = Place {
            bodies: &self.bodies,
            robots: &self.robots,
            n_objects: self.n_objects,
            size: self.size,
        };
        place.check(index, Some(index), pose, self.robots[index].radius)?;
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

    /// [`World::cast_ray`] by testing every edge (the reference implementation; for tests and
    /// with the `reference` feature).
    #[cfg(any(test, feature = "reference"))]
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
        let from = self.viewpoint(robot)?;
        let mut hits = vec![None; self.fan.len()];
        let (mut scratch, mut near) = (FanScratch::default(), NearEdges::default());
        self.fan.cast(
            &self.space(),
            &RobotColumns::new(&self.robots, from.max_t),
            &from,
            &mut scratch,
            &mut near,
            |k, hit| hits[k] = hit,
        );
        Ok(hits)
    }

    /// [`World::scan`] with one grid traversal per ray along the same directions: the
    /// reference the fan is tested against (for tests and with the `reference` feature).
    #[cfg(any(test, feature = "reference"))]
    pub fn scan_per_ray(&self, robot: usize) -> Result<Vec<Option<RayHit>>, WorldError> {
        let from = self.viewpoint(robot)?;
        // Every robot: the reference has no broad phase (the fan runs its own).
        let space = self.space();
        Ok((0..self.fan.len())
            .map(|k| {
                let dir = self.fan.direction(k, from.sin, from.cos);
                space.cast(from.origin, dir, from.max_t, from.ignore)
            })
            .collect())
    }

    /// Where robot `robot`'s rays are cast from, ignoring itself.
    fn viewpoint(&self, robot: usize) -> Result<Viewpoint, WorldError> {
        let r = self
            .robots
            .get(robot)
            .ok_or(WorldError::NoSuchRobot(robot))?;
        let (sin, cos) = r.pose.heading_deg.to_radians().sin_cos();
        Ok(Viewpoint {
            origin: r.pose.position(),
            sin,
            cos,
            max_t: r.radius + self.params.range,
            ignore: Some(robot),
        })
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

    /// Robot `robot` touches body `b` at `bearing_deg` from its heading: the contact of the
    /// body's class, and, when it is a target and the robot had no contact yet this iteration,
    /// a touch towards its capture.
    fn touch_body(&mut self, robot: usize, b: usize, bearing_deg: f64) {
        let attractive = self.bodies[b].class == ObjectClass::Attractive;
        let kind = if attractive {
            ContactKind::Attractive
        } else {
            ContactKind::Repulsive
        };
        if self.register_contact(robot, kind, bearing_deg, body_ref(b, self.n_objects))
            && attractive
        {
            self.touch_target(robot, b);
        }
    }

    /// Counts a touch of body `b` by `robot` and handles a capture. A target captured earlier in
    /// the same step is still in place until the robots have sensed
    /// ([`TargetRemoval::AfterFrame`]): it blocks and registers contacts, but its touches no
    /// longer count.
    fn touch_target(&mut self, robot: usize, b: usize) {
        if self.scratch.captured.contains(&b) {
            return;
        }
        if targets::touch(&mut self.bodies, b) {
            match self.target_removal {
                TargetRemoval::BeforeFrame => targets::remove(&mut self.bodies, b),
                TargetRemoval::AfterFrame => self.scratch.captured.push(b),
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
        self.scratch.motion_reach = None;
        let max_speed = self.params.max_speed;
        if self.robots.len() < self.min_robots_for_cells || !max_speed.is_finite() {
            return;
        }
        let widest = self.robots.iter().map(|r| r.radius).fold(0.0, f64::max);
        let robots = &self.robots;
        self.scratch.motion_cells.rebuild(
            robots.len(),
            |i| robots[i].pose.position(),
            2.0 * widest + max_speed + 2.0,
        );
        // `deepest_overlap`'s broad phase for the widest robot, plus the motion of the phase.
        self.scratch.motion_reach =
            Some(widest + CONTACT_EPS + 1.0 + max_speed * (1.0 + 1e-9) + 1e-9);
    }

    /// Lists in `near_motion` the robots a disc at `centre` moving in this step's motion phase
    /// could touch; `false` (test every robot) without the grid. Every robot moves at most
    /// `max_speed` in the phase, so the query around the centres at its start is widened by
    /// that much (in `motion_reach`).
    fn find_robots_near_motion(&mut self, centre: Vec2, radius: f64) -> bool {
        let Scratch {
            motion_cells,
            motion_reach,
            near_motion,
            ..
        } = &mut self.scratch;
        let Some(extra) = *motion_reach else {
            return false;
        };
        motion_cells.near(centre, radius + extra, near_motion);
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
            .then_some(&self.scratch.near_motion[..]);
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
                self.touch_body(i, b, bearing);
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
                    &mut self.scratch.polygon,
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
                    self.touch_body(j, b, bearing);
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
                    self.scratch.polygon = trial;
                }
            } else {
                let body = &mut self.bodies[b];
                let old = std::mem::replace(&mut body.shape, trial);
                body.aabb = trial_box;
                if !is_disc {
                    self.scratch.polygon = old;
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
        let Scratch {
            fan: scratch,
            robot_columns,
            near_edges,
            ..
        } = &mut self.scratch;
        robot_columns.fill(&self.robots, max_t);
        // A clone starts without the robots' edge lists.
        near_edges.resize_with(self.robots.len(), NearEdges::default);
        for (i, near) in near_edges.iter_mut().enumerate() {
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
            let rays = frame.distances.len();
            let true_ranges = &mut self.true_ranges[i * rays..(i + 1) * rays];
            let (noise, rng) = (self.noise, &mut self.rng);
            let from = Viewpoint {
                origin,
                sin,
                cos,
                max_t,
                ignore: Some(i),
            };
            self.fan
                .cast(&space, robot_columns, &from, scratch, near, |k, hit| {
                    // One noise draw per ray that hits, in ray order.
                    let (d, c, t) = match hit {
                        Some(h) => {
                            let noise = noise.map_or(0.0, |sd| normal(rng, 0.0, sd));
                            (
                                distance_reading(h.distance, noise, radius, range),
                                h.hue / 360.0,
                                h.distance,
                            )
                        }
                        None => (1.0, 0.0, f64::INFINITY),
                    };
                    frame.distances[k] = d;
                    frame.colours[k] = c;
                    true_ranges[k] = t;
                });
        }
    }
}

/// Where a robot could be put: the room and what stands in it.
struct Place<'a> {
    bodies: &'a [ObjectState],
    robots: &'a [RobotState],
    n_objects: usize,
    size: [f64; 2],
}

impl Place<'_> {
    /// Whether robot `robot`, of `radius`, may stand at `pose`: finite, inside the room, and
    /// clear of every present body and of every robot but `me`.
    fn check(
        &self,
        robot: usize,
        me: Option<usize>,
        pose: Pose,
        radius: f64,
    ) -> Result<(), WorldError> {
        let Pose { x, y, heading_deg } = pose;
        if !(x.is_finite() && y.is_finite() && heading_deg.is_finite()) {
            return Err(WorldError::PoseNotFinite {
                robot,
                x,
                y,
                heading_deg,
            });
        }
        if !disc_inside_room(self.size, pose.position(), radius) {
            return Err(WorldError::PoseOutsideRoom {
                robot,
                x,
                y,
                radius,
                width: self.size[0],
                height: self.size[1],
            });
        }
        let blocker = deepest_overlap(self.bodies, self.robots, None, me, pose.position(), radius);
        let what = match blocker {
            None => return Ok(()),
            Some(Blocker::Body(b)) => body_ref(b, self.n_objects),
            Some(Blocker::Robot(j)) => ObjectRef::Robot(j),
        };
        Err(WorldError::PoseOverlaps { robot, x, y, what })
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

    /// A clone copies the state and none of the buffers, and steps as the original does, bit for
    /// bit, even when the original's buffers hold the previous steps' edges and cells.
    #[test]
    fn a_clone_starts_with_empty_buffers_and_steps_the_same() {
        let mut world = crowd();
        let turn = |step: usize, robot: usize| MotorCommand {
            direction_deg: ((step * 7 + robot * 13) % 21) as f64 - 10.0,
            velocity_delta: 0.05,
        };
        for step in 0..50 {
            let commands: Vec<MotorCommand> =
                (0..world.robots.len()).map(|r| turn(step, r)).collect();
            world.step(&commands);
        }
        assert!(!world.scratch.near_edges.is_empty() && world.scratch.motion_reach.is_some());
        let mut clone = world.clone();
        assert!(clone.scratch.near_edges.is_empty() && clone.scratch.motion_reach.is_none());
        assert!(clone.scratch.near_motion.capacity() == 0);
        for step in 50..300 {
            let commands: Vec<MotorCommand> =
                (0..world.robots.len()).map(|r| turn(step, r)).collect();
            let a = world.step(&commands).to_vec();
            let b = clone.step(&commands).to_vec();
            let bits = |frames: &[SensorFrame]| -> Vec<u64> {
                frames
                    .iter()
                    .flat_map(|f| f.distances.iter().chain(&f.colours).map(|v| v.to_bits()))
                    .collect()
            };
            assert_eq!(bits(&a), bits(&b), "step {step}");
            assert_eq!(a, b, "step {step}");
            assert_eq!(world.events(), clone.events(), "step {step}");
            assert_eq!(world.robots, clone.robots, "step {step}");
            assert_eq!(world.bodies, clone.bodies, "step {step}");
        }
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
            assert!(
                with_cells.scratch.motion_reach.is_some()
                    && every_robot.scratch.motion_reach.is_none()
            );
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
