//! The simulation state machine: robots, objects, walls; one [`World::step`] per iteration.
//!
//! The world's state and what reads it are here; what changes it is split by what changes
//! together: `stepping` (an iteration's motion, contacts and captures), `sensing` (the frames,
//! and the ray queries of the tools) and `editing` (an editor's moves of objects and robots).
//! `place` checks where a robot may stand (for building and for editing alike), `error` says
//! why a world could not be built or edited.

use crate::bodies::{ObjectRef, ObjectState, Presence, RobotState, body_ref};
use crate::environment::{Environment, ObjectClass, RobotParams, TargetRemoval};
use crate::events::{Event, EventKind};
use crate::geometry::{Vec2, normalize_deg};
use crate::motion::{Blocker, deepest_overlap};
use crate::noise::normal;
use crate::palette::ROBOT_HUE;
use crate::pose::Pose;
use crate::ray::fan::{FanScratch, NearEdges, RayFan, RobotColumns, Viewpoint};
use crate::ray::grid::{EdgeGrid, GridEdge};
use crate::ray::space::Space;
use crate::ray::{RayHit, RayReport};
use crate::readings::{distance_reading, sensor_for_bearing};
use crate::robot_cells::{self, RobotCells};
use crate::shapes::{CONTACT_EPS, Shape};
use crate::targets;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sensorimotor::{Contact, ContactKind, MotorCommand, SensorFrame};

mod editing;
mod error;
mod place;
mod sensing;
mod stepping;

pub use error::WorldError;
use place::Place;

/// Grid cell size in world units: a few robot diameters.
const GRID_CELL: f64 = 8.0;

/// The simulation. See the crate documentation for the rules.
///
/// Cloning a world copies its state and starts the clone with empty scratch buffers (`Scratch`): the clone steps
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
    /// The rays relative to a heading of 0, cast together (`ray::fan`).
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

    /// The robots as they are now, by index.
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

    /// The robot parameters of the environment the world was built from.
    pub fn robot_params(&self) -> &RobotParams {
        &self.params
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
