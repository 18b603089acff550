//! A session: one world and the controllers of its robots, in lockstep (appendix B, fig. B.1).
//!
//! Every front end runs its worlds through [`Session::step`]: the batch runner, the desktop
//! app's live run, `sinar serve` and the benchmarks. One step is one iteration of the thesis's
//! loop: every controller answers its robot's latest frame (as a [`ControllerGroup`], so that
//! remote controllers can be asked all at once), the world moves the robots by the motor part
//! of the commands, and the iteration's contacts, captures and monotonies become [`RunEvent`]s,
//! their kinds decided here and nowhere else.
//!
//! The per-iteration path allocates nothing once the buffers have grown (the event log grows
//! with the events it keeps; [`Session::without_log`] turns it off).

use crate::events::{EventKind, RunEvent};
use crate::seeds::derive_seed;
use sensorimotor::{Command, ControllerGroup, MotorCommand};
use sinar_world::{Environment, EventKind as WorldEventKind, Pose, World, WorldError};

/// Why a session could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// The world could not be built.
    #[error(transparent)]
    World(#[from] WorldError),
    /// Not one controller per robot.
    #[error("{controllers} controllers for {robots} robots")]
    Controllers {
        /// Controllers given.
        controllers: usize,
        /// Robots in the world.
        robots: usize,
    },
    /// Not one run-wide number per robot.
    #[error("{robot_ids} robot numbers for {robots} robots")]
    RobotIds {
        /// Numbers given.
        robot_ids: usize,
        /// Robots in the world.
        robots: usize,
    },
}

/// The controllers ended the run before the iteration (a remote controller failed and the
/// policy ends the run): [`Session::step`] did not make it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the controllers ended the run")]
pub struct ControllersEndedRun;

/// One world and its robots' controllers, with the event log of the run so far.
pub struct Session<C> {
    world: World,
    controllers: C,
    /// The controllers' answers of the last iteration, monotony flags included.
    commands: Vec<Command>,
    /// What the world is told: the motor part of `commands`.
    motors: Vec<MotorCommand>,
    /// The last iteration's events.
    events: Vec<RunEvent>,
    log: Vec<RunEvent>,
    keep_log: bool,
    /// The run-wide number of each of the world's robots (a run may spread its controllers
    /// over several worlds, see `ScriptPlan::groups`).
    robot_ids: Vec<usize>,
    /// Iterations of the run before this world's first (script phases count on).
    iteration_offset: u64,
}

impl<C: ControllerGroup> Session<C> {
    /// A world of `env` with one robot per pose, driven by `controllers` (one per robot), its
    /// random stream seeded with `seed`; it has sensed the frames of iteration 0.
    pub fn new(
        env: &Environment,
        poses: &[Pose],
        controllers: C,
        seed: u64,
    ) -> Result<Self, SessionError> {
        Self::with_world(World::new(env, poses, seed)?, controllers)
    }

    /// `world` driven by `controllers` (one per robot).
    pub fn with_world(mut world: World, controllers: C) -> Result<Self, SessionError> {
        let robots = world.robots().len();
        if controllers.robots() != robots {
            return Err(SessionError::Controllers {
                controllers: controllers.robots(),
                robots,
            });
        }
        world.observe();
        Ok(Self {
            world,
            controllers,
            commands: vec![Command::default(); robots],
            motors: vec![MotorCommand::default(); robots],
            events: Vec::new(),
            log: Vec::new(),
            keep_log: true,
            robot_ids: (0..robots).collect(),
            iteration_offset: 0,
        })
    }

    /// Numbers iterations on from `offset` (the iterations of earlier phases) and the world's
    /// robots as `robot_ids` in the events (default: 0 and the slots).
    pub fn numbered(mut self, offset: u64, robot_ids: Vec<usize>) -> Result<Self, SessionError> {
        if robot_ids.len() != self.robot_ids.len() {
            return Err(SessionError::RobotIds {
                robot_ids: robot_ids.len(),
                robots: self.robot_ids.len(),
            });
        }
        self.iteration_offset = offset;
        self.robot_ids = robot_ids;
        Ok(self)
    }

    /// Keeps no event log ([`Session::step`] still returns each iteration's events): for a live
    /// run that may go on for ever and keeps its own, bounded, histories.
    pub fn without_log(mut self) -> Self {
        self.keep_log = false;
        self.log = Vec::new();
        self
    }

    /// One iteration: the controllers answer every robot's frame, the world steps, and the
    /// iteration's events come back (contacts and captures in the world's order, then the
    /// monotonies in robot order). When the controllers end the run, the iteration is not
    /// made.
    pub fn step(&mut self) -> Result<&[RunEvent], ControllersEndedRun> {
        if self
            .controllers
            .answer_all(self.world.frames(), &mut self.commands)
            .is_break()
        {
            return Err(ControllersEndedRun);
        }
        for (motor, command) in self.motors.iter_mut().zip(&self.commands) {
            *motor = command.motors();
        }
        self.world.step(&self.motors);
        self.events.clear();
        let iteration = self.iteration();
        for event in self.world.events() {
            self.events.push(RunEvent {
                iteration,
                robot: self.robot_ids[event.robot],
                kind: event_kind(event.kind),
                x: event.position.0,
                y: event.position.1,
            });
        }
        for (slot, command) in self.commands.iter().enumerate() {
            if command.monotony {
                let pose = self.world.robots()[slot].pose;
                self.events.push(RunEvent {
                    iteration,
                    robot: self.robot_ids[slot],
                    kind: EventKind::Monotony,
                    x: pose.x,
                    y: pose.y,
                });
            }
        }
        if self.keep_log {
            self.log.extend_from_slice(&self.events);
        }
        Ok(&self.events)
    }
}

impl<C> Session<C> {
    /// The world as the last iteration left it.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, to move its objects and robots by hand (the desktop app's editor).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The robots' controllers.
    pub fn controllers(&self) -> &C {
        &self.controllers
    }

    /// The robots' controllers, to change or replace one between iterations.
    pub fn controllers_mut(&mut self) -> &mut C {
        &mut self.controllers
    }

    /// The controllers with the world whose frames they answer next (to ask remote controllers
    /// ahead of [`Session::step`]).
    pub fn controllers_and_world(&mut self) -> (&mut C, &World) {
        (&mut self.controllers, &self.world)
    }

    /// The controllers' answers of the last iteration (all defaults before the first).
    pub fn commands(&self) -> &[Command] {
        &self.commands
    }

    /// The last iteration's events.
    pub fn events(&self) -> &[RunEvent] {
        &self.events
    }

    /// Every event so far, in the order the iterations made them.
    pub fn log(&self) -> &[RunEvent] {
        &self.log
    }

    /// Takes the event log out (it goes on empty).
    pub fn take_log(&mut self) -> Vec<RunEvent> {
        std::mem::take(&mut self.log)
    }

    /// Room for `additional` more events in the log without allocating.
    pub fn reserve_log(&mut self, additional: usize) {
        self.log.reserve(additional);
    }

    /// The run-wide number of the last iteration made (the offset before the first).
    pub fn iteration(&self) -> u64 {
        self.iteration_offset + self.world.iteration()
    }

    /// Iterations of the run before this world's first.
    pub fn iteration_offset(&self) -> u64 {
        self.iteration_offset
    }

    /// The run-wide number of the world's robot `slot`.
    pub fn robot_id(&self, slot: usize) -> usize {
        self.robot_ids[slot]
    }

    /// The run-wide numbers of the world's robots, by slot.
    pub fn robot_ids(&self) -> &[usize] {
        &self.robot_ids
    }

    /// The world and the controllers, for the next phase or to be saved.
    pub fn into_parts(self) -> (World, C) {
        (self.world, self.controllers)
    }
}

/// What a world event counts as in the logs, the counters and the thesis's metrics. A repulsive
/// contact behind the robot (|bearing| > 90°), which no contact sensor detects, is a collision
/// all the same and is logged as its own kind, [`EventKind::Rear`]; a touch of a target is
/// attractive wherever it is felt.
fn event_kind(kind: WorldEventKind) -> EventKind {
    match kind {
        WorldEventKind::RepulsiveContact { sensor: Some(_) } => EventKind::Repulsive,
        WorldEventKind::RepulsiveContact { sensor: None } => EventKind::Rear,
        WorldEventKind::AttractiveContact { .. } => EventKind::Attractive,
        WorldEventKind::Capture => EventKind::Capture,
    }
}

/// The seeds of one replicate's random streams, whose names are spelt here only: the world of a
/// phase (named by the phase and the first robot of the world) and each robot's controller.
/// `sinar serve` takes replicate 0's, so that a networked run of a one-phase script's
/// environment reproduces `sinar run`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Seeds {
    experiment: u64,
    replicate: usize,
}

impl Seeds {
    /// The streams of replicate `replicate` of an experiment seeded with `experiment_seed`.
    pub fn new(experiment_seed: u64, replicate: usize) -> Self {
        Self {
            experiment: experiment_seed,
            replicate,
        }
    }

    /// The world of phase `phase` whose first robot is the run's robot `first_robot`.
    pub fn world(&self, phase: &str, first_robot: usize) -> u64 {
        self.stream(&format!("world/{phase}/{first_robot}"))
    }

    /// The controller of the run's robot `robot`.
    pub fn controller(&self, robot: usize) -> u64 {
        self.stream(&format!("controller/{robot}"))
    }

    fn stream(&self, name: &str) -> u64 {
        derive_seed(self.experiment, self.replicate as u64, name)
    }
}

/// One phase in one environment without a script (`sinar serve`): the start poses by name,
/// robot i taking the (i mod count)-th, and the seeds of replicate 0.
#[derive(Clone, Debug)]
pub struct EnvironmentRun {
    /// The phase's name, which names the world's random stream.
    pub phase: String,
    /// Replicate 0's seeds of the experiment seed.
    pub seeds: Seeds,
    /// Robot i's start pose.
    pub poses: Vec<Pose>,
}

impl EnvironmentRun {
    /// The phase name a run of the environment file `source` gets without a script: the file's
    /// stem (`diverse` for `environments/diverse.toml`). It names the world's random stream, so
    /// `sinar serve` and Python's worlds of one file draw the same world.
    pub fn default_phase(source: &str) -> String {
        std::path::Path::new(source)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// `robots` robots at the poses named `names` (the environment's own, in order, when
    /// empty); `source` names the environment in errors.
    pub fn new(
        env: &Environment,
        source: &str,
        phase: &str,
        seed: u64,
        names: &[String],
        robots: usize,
    ) -> Result<Self, String> {
        let names: Vec<&str> = if names.is_empty() {
            env.start_poses().iter().map(|s| s.name.as_str()).collect()
        } else {
            names.iter().map(String::as_str).collect()
        };
        if names.is_empty() {
            return Err(format!(
                "{source} has no start poses; name one with --start-pose"
            ));
        }
        let poses = (0..robots)
            .map(|i| {
                let name = names[i % names.len()];
                env.start_pose(name)
                    .ok_or_else(|| format!("start pose `{name}` is not in {source}"))
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            phase: phase.to_string(),
            seeds: Seeds::new(seed, 0),
            poses,
        })
    }

    /// The seed each robot's controller is offered.
    pub fn controller_seeds(&self) -> Vec<u64> {
        (0..self.poses.len())
            .map(|i| self.seeds.controller(i))
            .collect()
    }

    /// The world of the run in `env`, with its robots at [`EnvironmentRun::poses`]; a
    /// [`Session::with_world`] of it and one controller per robot is the run.
    pub fn world(&self, env: &Environment) -> Result<World, WorldError> {
        World::new(env, &self.poses, self.seeds.world(&self.phase, 0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sensorimotor::{Constant, Controller, SensorFrame};

    const ROOM: &str = r#"
size = [60, 40]
[[start]]
name = "west"
x = 8
y = 20
heading_deg = 180
[[start]]
name = "east"
x = 50
y = 20
heading_deg = 0
"#;

    fn room() -> Environment {
        Environment::from_toml_str(ROOM, "room.toml").unwrap()
    }

    /// Straight ahead, and a monotony every `every` iterations.
    struct Bored {
        every: u64,
    }

    impl Controller for Bored {
        fn step(&mut self, frame: &SensorFrame) -> Command {
            Command {
                monotony: (frame.iteration + 1).is_multiple_of(self.every),
                ..Command::default()
            }
        }
    }

    #[test]
    fn a_run_without_a_script_is_named_by_its_file() {
        assert_eq!(
            EnvironmentRun::default_phase("environments/diverse.toml"),
            "diverse"
        );
        assert_eq!(EnvironmentRun::default_phase("room"), "room");
        assert_eq!(EnvironmentRun::default_phase(""), "");
    }

    #[test]
    fn walls_in_front_are_repulsive_and_monotonies_come_from_the_commands() {
        let env = room();
        let poses = [env.start_pose("west").unwrap()];
        let mut session = Session::new(&env, &poses, vec![Bored { every: 7 }], 1).unwrap();
        let mut kinds = Vec::new();
        for _ in 0..60 {
            let events = session.step().unwrap();
            kinds.extend(events.iter().map(|e| (e.iteration, e.kind)));
        }
        assert!(kinds.contains(&(7, EventKind::Monotony)));
        assert!(kinds.contains(&(14, EventKind::Monotony)));
        let first_contact = kinds
            .iter()
            .find(|(_, k)| *k != EventKind::Monotony)
            .expect("the robot reaches the wall");
        assert_eq!(first_contact.1, EventKind::Repulsive, "head-on, not rear");
        assert_eq!(
            session.log().len(),
            kinds.len(),
            "the log keeps every event"
        );
        assert_eq!(
            session.commands()[0].monotony,
            session.iteration().is_multiple_of(7)
        );
    }

    #[test]
    fn a_contact_behind_the_robot_is_rear() {
        // Robot 1 drives into robot 0's back: robot 0 feels a rear contact, robot 1 a
        // repulsive one in front.
        let env = room();
        let poses = [Pose::new(30.0, 20.0, 0.0), Pose::new(20.0, 20.0, 0.0)];
        let stop = Command {
            velocity_delta: -1.0,
            ..Command::default()
        };
        let controllers: Vec<Box<dyn Controller>> = vec![
            Box::new(Constant(stop)),
            Box::new(Constant(Command::default())),
        ];
        let mut session = Session::new(&env, &poses, controllers, 1).unwrap();
        let mut seen = Vec::new();
        for _ in 0..60 {
            seen.extend_from_slice(session.step().unwrap());
            if !seen.is_empty() {
                break;
            }
        }
        let kind_of = |robot| seen.iter().find(|e| e.robot == robot).map(|e| e.kind);
        assert_eq!(kind_of(0), Some(EventKind::Rear), "{seen:?}");
        assert_eq!(kind_of(1), Some(EventKind::Repulsive), "{seen:?}");
    }

    #[test]
    fn numbering_offsets_iterations_and_renames_robots() {
        let env = room();
        let poses = [env.start_pose("west").unwrap()];
        let mut session = Session::new(&env, &poses, vec![Bored { every: 1 }], 1)
            .unwrap()
            .numbered(100, vec![3])
            .unwrap()
            .without_log();
        let events = session.step().unwrap().to_vec();
        assert_eq!(events.len(), 1);
        assert_eq!((events[0].iteration, events[0].robot), (101, 3));
        assert!(session.log().is_empty(), "no log kept");
        assert!(
            Session::new(&env, &poses, vec![Bored { every: 1 }], 1)
                .unwrap()
                .numbered(0, vec![0, 1])
                .is_err()
        );
    }

    #[test]
    fn controllers_must_match_the_robots() {
        let env = room();
        let poses = [env.start_pose("west").unwrap()];
        let none: Vec<Constant> = Vec::new();
        assert!(matches!(
            Session::new(&env, &poses, none, 1),
            Err(SessionError::Controllers {
                controllers: 0,
                robots: 1
            })
        ));
    }

    #[test]
    fn a_group_that_breaks_ends_the_run_before_the_iteration() {
        struct Quits;
        impl ControllerGroup for Quits {
            fn robots(&self) -> usize {
                1
            }
            fn answer_all(
                &mut self,
                _: &[SensorFrame],
                _: &mut [Command],
            ) -> std::ops::ControlFlow<()> {
                std::ops::ControlFlow::Break(())
            }
        }
        let env = room();
        let poses = [env.start_pose("west").unwrap()];
        let mut session = Session::new(&env, &poses, Quits, 1).unwrap();
        assert_eq!(session.step().err(), Some(ControllersEndedRun));
        assert_eq!(session.world().iteration(), 0, "no iteration made");
    }

    #[test]
    fn seeds_are_the_named_streams() {
        let seeds = Seeds::new(41, 2);
        assert_eq!(seeds.world("train", 0), derive_seed(41, 2, "world/train/0"));
        assert_eq!(seeds.controller(3), derive_seed(41, 2, "controller/3"));
    }

    #[test]
    fn environment_runs_cycle_the_named_poses() {
        let env = room();
        let run = EnvironmentRun::new(&env, "room.toml", "p", 5, &[], 3).unwrap();
        assert_eq!(
            run.poses,
            vec![
                env.start_pose("west").unwrap(),
                env.start_pose("east").unwrap(),
                env.start_pose("west").unwrap()
            ]
        );
        assert_eq!(run.controller_seeds()[1], Seeds::new(5, 0).controller(1));
        assert!(run.world(&env).is_err(), "two robots on one pose");
        let two = EnvironmentRun::new(&env, "room.toml", "p", 5, &[], 2).unwrap();
        assert_eq!(two.world(&env).unwrap().robots().len(), 2);
        let err = EnvironmentRun::new(&env, "room.toml", "p", 5, &["north".into()], 1);
        assert_eq!(err.unwrap_err(), "start pose `north` is not in room.toml");
    }
}
